"""Supersampling at the sub-cell centres, uniform or adaptive, with camera rays of our own.

Uniform n x n supersampling needs nothing of ours: the stratified sampler with jitter off and a box
filter puts Mitsuba's samples at the sub-cell centres (``--aa N``). Adaptive supersampling does
(POV-Ray's method 1; Mitsuba has none):

1. one ray through every pixel centre;
2. a pixel is *refined* when its colour differs from one of its four neighbours by more than the
   threshold T (both pixels of such a pair are refined): its value is replaced by the mean of n x n
   rays through its sub-cell centres ((i + 0.5) / n, (j + 0.5) / n).

The difference of two colours is the largest channel difference of their sRGB-encoded values,
clamped to [0, 1]: what a viewer sees, so dark and bright edges count alike. T = 0 refines every
pixel (uniform n x n); a T above every difference (1 or more) refines none (one ray per pixel).

3. optionally (``recurse=T2``) once more inside refined pixels: a sub-cell whose ray differs from
   a neighbouring sub-cell's (same pixel) by more than T2 gets the mean of 2 x 2 rays at the
   centres of its quarters instead. Edges crossing a pixel get 2n x 2n density where they run,
   flat parts of the pixel keep n x n. Measured on scenes/brief.xml at 1024x1024: T = 0.03 with
   T2 = 0.3 beats uniform 4 x 4's FLIP error in about 40 % of its rays.

Every pass casts its rays through the same code, `render_positions`: the sensor's `sample_ray` at the film
positions, then the scene's integrator's ``sample``, in chunks of at most `CHUNK` rays, so the
cost is what the rays cost and a 16 x 16 ground truth fits in memory. It matches ``mi.render``
with the stratified sampler (jitter off) and box filter: the film positions are computed in float32
as Mitsuba computes them; only the order of the n x n additions differs (float rounding, < 1e-6).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import WhittedError
from .images import linear_to_srgb

CHUNK = 1 << 22  # rays per kernel launch: ~4 M lanes bound the memory of the outputs


@dataclass
class AdaptiveResult:
    image: np.ndarray   # (H, W, 3) float32 linear RGB
    refined: int        # pixels given n x n rays
    pixels: int         # all pixels
    n: int              # n of the refined pixels
    threshold: float
    recurse: float | None = None  # threshold of the second level (None: no second level)
    split: int = 0                # sub-cells given 2 x 2 rays by the second level


def film_positions(xs: np.ndarray, ys: np.ndarray, n: int, width: int, height: int):
    """Film positions in [0, 1]^2 of the n x n sub-cell centres of pixels (xs, ys), float32.

    Pixel-major: the n * n samples of one pixel are consecutive. The arithmetic is Mitsuba's:
    the stratified sampler's offset (i + 0.5) * (1 / n), added to the pixel's integer corner, then
    times 1 / width (all float32), so that the rays are the ones ``mi.render`` casts.
    """
    f32 = np.float32
    inv_n = f32(1) / f32(n)
    offsets = (np.arange(n, dtype=f32) + f32(0.5)) * inv_n
    fx = xs.astype(f32)[:, None, None] + offsets[None, None, :]  # (K, j, i)
    fy = ys.astype(f32)[:, None, None] + offsets[None, :, None]
    fx, fy = np.broadcast_arrays(fx, fy)
    return ((fx * (f32(1) / f32(width))).ravel().astype(f32),
            (fy * (f32(1) / f32(height))).ravel().astype(f32))


def render_positions(scene, fx: np.ndarray, fy: np.ndarray, *, seed: int = 0) -> np.ndarray:
    """Radiance of one camera ray through each film position (fx[k], fy[k]) in [0, 1]^2: (N, 3).

    In chunks of at most `CHUNK` rays. The integrator's ray counters keep counting: call its
    ``prepare`` once before a render.
    """
    import drjit as dr
    import mitsuba as mi

    sensor = scene.sensors()[0]
    integrator = scene.integrator()
    sampler = sensor.sampler().fork()
    out = np.zeros((len(fx), 3), dtype=np.float64)
    for start in range(0, len(fx), CHUNK):
        stop = min(len(fx), start + CHUNK)
        if dr.is_jit_v(mi.Float):
            sampler.seed(seed + start, stop - start)  # unused by `whitted`; stock integrators draw from it
            rays, ray_weight = sensor.sample_ray(mi.Float(sensor.shutter_open()), mi.Float(0.0),
                                                 mi.Point2f(fx[start:stop], fy[start:stop]),
                                                 mi.Point2f(0.5))
            radiance, _, _ = integrator.sample(scene, sampler, rays, None, mi.Bool(True))
            radiance = mi.Color3f(radiance) * mi.Color3f(ray_weight)
            dr.eval(radiance)
            out[start:stop] = np.array(radiance, dtype=np.float64).reshape(3, -1).T
        else:  # scalar variants: one ray at a time (slow; for small checks)
            for k in range(start, stop):
                sampler.seed(seed + k)
                ray, ray_weight = sensor.sample_ray(sensor.shutter_open(), 0.0,
                                                    mi.Point2f(float(fx[k]), float(fy[k])), mi.Point2f(0.5))
                radiance, _, _ = integrator.sample(scene, sampler, ray, None, True)
                out[k] = np.array(mi.Color3f(radiance) * mi.Color3f(ray_weight))
    return out


def render_pixels(scene, xs: np.ndarray, ys: np.ndarray, n: int, width: int, height: int,
                  *, seed: int = 0, samples: bool = False) -> np.ndarray:
    """Mean radiance of n x n rays at the sub-cell centres of each pixel (xs[k], ys[k]): (K, 3).

    The image has ``width`` x ``height`` pixels over the sensor's whole film (same aspect ratio).
    ``samples``: return every ray's radiance instead, (K, n, n, 3) indexed [pixel, row, column].
    """
    values = np.zeros((len(xs), n, n, 3))
    step = max(1, CHUNK // (n * n))  # pixels per batch: the positions stay small too
    for start in range(0, len(xs), step):
        stop = min(len(xs), start + step)
        fx, fy = film_positions(xs[start:stop], ys[start:stop], n, width, height)
        values[start:stop] = render_positions(scene, fx, fy, seed=seed + start * n * n).reshape(
            stop - start, n, n, 3)
    return values if samples else values.mean(axis=(1, 2))


def split_cells(cells: np.ndarray, threshold: float) -> np.ndarray:
    """(K, n, n) bool: sub-cells whose sRGB colour differs from a 4-neighbour's in its pixel by
    more than ``threshold`` (the same test as `refine_mask`, one level down; 0 splits all)."""
    if threshold <= 0:
        return np.ones(cells.shape[:3], dtype=bool)
    seen = linear_to_srgb(np.clip(np.nan_to_num(cells, nan=0.0), 0.0, 1.0))
    split = np.zeros(cells.shape[:3], dtype=bool)
    across = np.abs(seen[:, :, 1:] - seen[:, :, :-1]).max(axis=-1) > threshold
    split[:, :, 1:] |= across
    split[:, :, :-1] |= across
    down = np.abs(seen[:, 1:] - seen[:, :-1]).max(axis=-1) > threshold
    split[:, 1:] |= down
    split[:, :-1] |= down
    return split


def render_split_cells(scene, xs, ys, cells: np.ndarray, split: np.ndarray, width: int,
                       height: int, *, seed: int = 0) -> np.ndarray:
    """``cells`` (K, n, n, 3) with each split sub-cell replaced by the mean of 2 x 2 rays at the
    centres of its quarters (which are sub-cell centres of a 2n x 2n grid)."""
    k, row, col = np.nonzero(split)
    if len(k) == 0:
        return cells
    n = cells.shape[1]
    f32 = np.float32
    inv = f32(1) / f32(2 * n)
    quarter = np.arange(2, dtype=f32)
    gx = (f32(2) * col.astype(f32))[:, None, None] + quarter[None, None, :]  # (S, dy, dx)
    gy = (f32(2) * row.astype(f32))[:, None, None] + quarter[None, :, None]
    fx = xs[k].astype(f32)[:, None, None] + (gx + f32(0.5)) * inv
    fy = ys[k].astype(f32)[:, None, None] + (gy + f32(0.5)) * inv
    fx, fy = np.broadcast_arrays(fx, fy)
    fx = (fx * (f32(1) / f32(width))).ravel().astype(f32)
    fy = (fy * (f32(1) / f32(height))).ravel().astype(f32)
    quarters = render_positions(scene, fx, fy, seed=seed).reshape(len(k), 4, 3)
    cells = cells.copy()
    cells[k, row, col] = quarters.mean(axis=1)
    return cells


def render_uniform(scene, n: int, width: int, height: int) -> np.ndarray:
    """n x n rays at the sub-cell centres of every pixel: (H, W, 3) float32."""
    ys, xs = np.mgrid[0:height, 0:width]
    _prepare(scene, n)
    values = render_pixels(scene, xs.ravel(), ys.ravel(), n, width, height)
    return values.reshape(height, width, 3).astype(np.float32)


def refine_mask(image: np.ndarray, threshold: float) -> np.ndarray:
    """(H, W) bool: pixels whose sRGB colour differs from a 4-neighbour's by more than threshold."""
    if threshold <= 0:
        return np.ones(image.shape[:2], dtype=bool)
    seen = linear_to_srgb(np.clip(np.nan_to_num(image, nan=0.0), 0.0, 1.0))
    mask = np.zeros(image.shape[:2], dtype=bool)
    across = np.abs(seen[:, 1:] - seen[:, :-1]).max(axis=-1) > threshold
    mask[:, 1:] |= across
    mask[:, :-1] |= across
    down = np.abs(seen[1:] - seen[:-1]).max(axis=-1) > threshold
    mask[1:] |= down
    mask[:-1] |= down
    return mask


def render_adaptive(scene, threshold: float, n: int, width: int, height: int,
                    recurse: float | None = None) -> AdaptiveResult:
    """One ray per pixel, then n x n where `refine_mask` says (see the module's manual).

    ``recurse``: once more inside refined pixels: a sub-cell whose ray differs from a
    neighbouring sub-cell's by more than ``recurse`` gets 2 x 2 rays instead (`split_cells`).
    """
    if not threshold >= 0:  # also refuses NaN
        raise WhittedError(f"--adaptive {threshold}: the threshold must be a number >= 0")
    if recurse is not None and not recurse >= 0:
        raise WhittedError(f"--recurse {recurse}: the threshold must be a number >= 0")
    if n < 1:
        raise WhittedError(f"--aa {n}: must be at least 1 (n x n rays per refined pixel)")
    _prepare(scene, n)
    ys, xs = np.mgrid[0:height, 0:width]
    first = render_pixels(scene, xs.ravel(), ys.ravel(), 1, width, height)
    image = first.reshape(height, width, 3)
    mask = refine_mask(image, threshold)
    refined, split_count = int(mask.sum()), 0
    if refined and n > 1:
        ry, rx = np.nonzero(mask)
        cells = render_pixels(scene, rx, ry, n, width, height, seed=width * height, samples=True)
        if recurse is not None:
            split = split_cells(cells, recurse)
            split_count = int(split.sum())
            cells = render_split_cells(scene, rx, ry, cells, split, width, height,
                                       seed=width * height * (1 + n * n))
        image[ry, rx] = cells.mean(axis=(1, 2))
    return AdaptiveResult(image.astype(np.float32), refined, width * height, n, threshold,
                          recurse, split_count)


def _prepare(scene, n: int) -> None:
    """Reset the whitted integrator's counters and effects for a render of n x n samples."""
    integrator = scene.integrator()
    if not isinstance(integrator, _sampling_integrator()):
        raise WhittedError(f"adaptive and study renders need a sampling integrator, not "
                           f"{type(integrator).__name__}")
    if hasattr(integrator, "prepare"):
        integrator.prepare(scene, 0, n * n)


def _sampling_integrator():
    import mitsuba as mi

    return mi.SamplingIntegrator
