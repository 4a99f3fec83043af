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

Both passes cast rays through the same code, `render_pixels`: the sensor's `sample_ray` at the film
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


def render_pixels(scene, xs: np.ndarray, ys: np.ndarray, n: int, width: int, height: int,
                  *, seed: int = 0) -> np.ndarray:
    """Mean radiance of n x n rays at the sub-cell centres of each pixel (xs[k], ys[k]): (K, 3).

    The image has ``width`` x ``height`` pixels over the sensor's whole film (same aspect ratio).
    The integrator's ray counters keep counting: call its ``prepare`` once before a render.
    """
    import drjit as dr
    import mitsuba as mi

    sensor = scene.sensors()[0]
    integrator = scene.integrator()
    sampler = sensor.sampler().fork()
    per_pixel = n * n
    out = np.zeros((len(xs), 3), dtype=np.float64)
    step = max(1, CHUNK // per_pixel)
    for start in range(0, len(xs), step):
        stop = min(len(xs), start + step)
        fx, fy = film_positions(xs[start:stop], ys[start:stop], n, width, height)
        if dr.is_jit_v(mi.Float):
            sampler.seed(seed + start, len(fx))  # unused by `whitted`; stock integrators draw from it
            rays, ray_weight = sensor.sample_ray(mi.Float(sensor.shutter_open()), mi.Float(0.0),
                                                 mi.Point2f(fx, fy), mi.Point2f(0.5))
            radiance, _, _ = integrator.sample(scene, sampler, rays, None, mi.Bool(True))
            radiance = mi.Color3f(radiance) * mi.Color3f(ray_weight)
            dr.eval(radiance)
            values = np.array(radiance, dtype=np.float64).reshape(3, -1).T
        else:  # scalar variants: one ray at a time (slow; for small checks)
            values = np.zeros((len(fx), 3))
            for k, (x, y) in enumerate(zip(fx, fy)):
                sampler.seed(seed + start * per_pixel + k)
                ray, ray_weight = sensor.sample_ray(sensor.shutter_open(), 0.0,
                                                    mi.Point2f(float(x), float(y)), mi.Point2f(0.5))
                radiance, _, _ = integrator.sample(scene, sampler, ray, None, True)
                values[k] = np.array(mi.Color3f(radiance) * mi.Color3f(ray_weight))
        out[start:stop] = values.reshape(stop - start, per_pixel, 3).mean(axis=1)
    return out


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


def render_adaptive(scene, threshold: float, n: int, width: int, height: int) -> AdaptiveResult:
    """One ray per pixel, then n x n where `refine_mask` says (see the module's manual)."""
    if not threshold >= 0:  # also refuses NaN
        raise WhittedError(f"--adaptive {threshold}: the threshold must be a number >= 0")
    if n < 1:
        raise WhittedError(f"--aa {n}: must be at least 1 (n x n rays per refined pixel)")
    _prepare(scene, n)
    ys, xs = np.mgrid[0:height, 0:width]
    first = render_pixels(scene, xs.ravel(), ys.ravel(), 1, width, height)
    image = first.reshape(height, width, 3)
    mask = refine_mask(image, threshold)
    refined = int(mask.sum())
    if refined and n > 1:
        ry, rx = np.nonzero(mask)
        image[ry, rx] = render_pixels(scene, rx, ry, n, width, height, seed=width * height)
    return AdaptiveResult(image.astype(np.float32), refined, width * height, n, threshold)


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
