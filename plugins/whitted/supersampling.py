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
   flat parts of the pixel keep n x n. Measured on scenes/brief.xml at 1024x1024, 4 x 4: one
   level at T = 0.03 comes within 10 % of uniform 4 x 4's FLIP error in 52 % of its time; with
   T2 = 0.3 it beats it (0.0041 against 0.0044) in 69 %. What neither level can see: a pixel
   whose one ray matches its neighbours while its area does not (a far, aliased checker).

Every pass casts its rays through the same code: the sensor's `sample_ray` at the film positions
(computed inside the kernel), the scene's integrator's ``sample``, and the mean of each pixel's
rays (``dr.block_sum``), in chunks of at most `CHUNK` rays: the cost is what the rays cost, and a
16 x 16 ground truth fits in memory. It matches ``mi.render`` with the stratified sampler (jitter
off) and box filter: the film positions are computed in float32 as Mitsuba computes them; only the
order of the n x n additions differs (float rounding, < 1e-6).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import WhittedError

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


def film_positions(xs, ys, kx, ky, m: int, width: int, height: int):
    """Film positions in [0, 1]^2 of the sub-cell centres (kx, ky) of an m x m grid in pixels
    (xs, ys), float32 numpy arrays (the scalar variants' path; `_trace_units` is the same sum).

    The arithmetic is Mitsuba's: the stratified sampler's offset (k + 0.5) * (1 / m), added to the
    pixel's integer corner, then times 1 / width, all in float32, so that the rays are the ones
    ``mi.render`` casts.
    """
    f32 = np.float32
    inv_m = f32(1) / f32(m)
    fx = (np.asarray(xs).astype(f32) + (np.asarray(kx).astype(f32) + f32(0.5)) * inv_m)
    fy = (np.asarray(ys).astype(f32) + (np.asarray(ky).astype(f32) + f32(0.5)) * inv_m)
    return fx * (f32(1) / f32(width)), fy * (f32(1) / f32(height))


def _trace_units(scene, xs, ys, kx, ky, m: int, g: int, width: int, height: int, *,
                 seed: int, samples: bool = False, recurse: float | None = None):
    """Trace g x g rays in each unit k: the sub-cells (kx[k] + a, ky[k] + b), a, b < g, of an
    m x m grid in pixel (xs[k], ys[k]).

    Returns (the mean radiance per unit (K, 3) -- or with ``samples`` every ray's (K, g, g, 3)
    [unit, b, a] --, sub-cells split). ``recurse`` (llvm / cuda, whole pixels g = m): the second
    level of adaptive supersampling on the device, as `split_cells` + `render_split_cells` do it.
    """
    import drjit as dr
    import mitsuba as mi

    sensor = scene.sensors()[0]
    integrator = scene.integrator()
    sampler = sensor.sampler().fork()
    per_unit = g * g
    out = np.zeros((len(xs), g, g, 3), dtype=np.float32) if samples else np.zeros((len(xs), 3))
    step = max(1, CHUNK // (per_unit if recurse is None else 4 * per_unit))
    split_total = 0

    def trace(x, y, sub_x, sub_y, grid, first):
        """Radiance (three evaluated full-width Floats) of the rays at the sub-cell centres
        (sub_x, sub_y) of a grid x grid division of pixels (x, y)."""
        # Opaque constants: one kernel serves every grid, size and chunk (no recompiling).
        scale_m = dr.opaque(mi.Float, float(np.float32(1) / np.float32(grid)))
        scale_w = dr.opaque(mi.Float, float(np.float32(1) / np.float32(width)))
        scale_h = dr.opaque(mi.Float, float(np.float32(1) / np.float32(height)))
        fx = (mi.Float(x) + (mi.Float(sub_x) + 0.5) * scale_m) * scale_w  # Mitsuba's float32 sums
        fy = (mi.Float(y) + (mi.Float(sub_y) + 0.5) * scale_m) * scale_h
        count = dr.width(fx)
        sampler.seed(first, count)  # unused by `whitted`; stock integrators draw from it
        rays, weight = sensor.sample_ray(mi.Float(sensor.shutter_open()), mi.Float(0.0),
                                         mi.Point2f(fx, fy), mi.Point2f(0.5))
        radiance, _, _ = integrator.sample(scene, sampler, rays, None, mi.Bool(True))
        radiance = mi.Color3f(radiance) * mi.Color3f(weight)
        channels = [radiance[c] + dr.zeros(mi.Float, count) for c in range(3)]  # full width
        dr.eval(channels)  # one tracing kernel for the three channels, before any reduction
        return channels

    for start in range(0, len(xs), step):
        stop = min(len(xs), start + step)
        count = (stop - start) * per_unit
        if not dr.is_jit_v(mi.Float):  # scalar variants: one ray at a time (slow; small checks)
            rays_out = np.zeros((stop - start, g, g, 3))
            for unit in range(start, stop):
                for b in range(g):
                    for a in range(g):
                        fx, fy = film_positions(xs[unit], ys[unit], kx[unit] + a, ky[unit] + b, m,
                                                width, height)
                        sampler.seed(seed + unit * per_unit + b * g + a)
                        ray, weight = sensor.sample_ray(sensor.shutter_open(), 0.0,
                                                        mi.Point2f(float(fx), float(fy)), mi.Point2f(0.5))
                        radiance, _, _ = integrator.sample(scene, sampler, ray, None, True)
                        rays_out[unit - start, b, a] = np.array(mi.Color3f(radiance) * mi.Color3f(weight))
            out[start:stop] = rays_out if samples else rays_out.mean(axis=(1, 2))
            continue
        group, side = dr.opaque(mi.UInt32, per_unit), dr.opaque(mi.UInt32, g)
        lane = dr.arange(mi.UInt32, count)
        unit, within = lane // group, lane % group

        def pick(values):
            return dr.gather(mi.UInt32, mi.UInt32(np.ascontiguousarray(values[start:stop], dtype=np.uint32)), unit)

        x, y = pick(xs), pick(ys)
        sub_x, sub_y = pick(kx) + within % side, pick(ky) + within // side
        channels = trace(x, y, sub_x, sub_y, m, seed + start * per_unit)
        if recurse is not None:
            split = _differs_from_a_neighbour(channels, within % side, within // side, side, recurse)
            chosen = dr.compress(split)  # the lanes (sub-cells) to split, in order
            split_count = dr.width(chosen)
            split_total += split_count
            if split_count:
                quarter = dr.arange(mi.UInt32, 4 * split_count)
                parent = dr.gather(mi.UInt32, chosen, quarter // 4)
                quarter = quarter % 4
                quarters = trace(dr.gather(mi.UInt32, x, parent), dr.gather(mi.UInt32, y, parent),
                                 2 * dr.gather(mi.UInt32, sub_x, parent) + quarter % 2,
                                 2 * dr.gather(mi.UInt32, sub_y, parent) + quarter // 2, 2 * m,
                                 seed + len(xs) * per_unit + 4 * split_total)
                for c in range(3):  # each split sub-cell: the mean of its four quarters
                    dr.scatter(channels[c], dr.block_sum(quarters[c], 4) * 0.25, chosen)
                dr.eval(channels)
        if samples:
            values = np.stack([np.array(c) for c in channels], axis=-1)  # float32, as traced
            out[start:stop] = values.reshape(stop - start, g, g, 3)
        else:
            sums = [dr.block_sum(c, per_unit) for c in channels]
            dr.eval(sums)
            out[start:stop] = np.stack([np.array(c, dtype=np.float64) for c in sums], axis=-1) / per_unit
    return out, split_total


def _differs_from_a_neighbour(channels, i, j, side, threshold: float):
    """Per lane of a pixel's g x g sub-cells (i, j): does its sRGB colour differ from a
    4-neighbour's in the same pixel by more than threshold? (`split_cells` on the device.)"""
    import drjit as dr
    import mitsuba as mi

    count = dr.width(channels[0])
    if threshold <= 0:
        return dr.full(mi.Bool, True, count)
    encoded = []
    for c in channels:
        c = dr.clip(c, 0.0, 1.0)
        encoded.append(dr.select(c <= 0.0031308, 12.92 * c, 1.055 * dr.power(c, 1 / 2.4) - 0.055))
    dr.eval(encoded)
    lane = dr.arange(mi.UInt32, count)
    split = dr.full(mi.Bool, False, count)
    for has, other in ((i > 0, lane - 1), (i + 1 < side, lane + 1),
                       (j > 0, lane - side), (j + 1 < side, lane + side)):
        difference = mi.Float(0.0)
        for e in encoded:
            difference = dr.maximum(difference, dr.abs(e - dr.gather(mi.Float, e, other, has)))
        split |= has & (difference > threshold)
    return split


def render_pixels(scene, xs: np.ndarray, ys: np.ndarray, n: int, width: int, height: int,
                  *, seed: int = 0, samples: bool = False) -> np.ndarray:
    """Mean radiance of n x n rays at the sub-cell centres of each pixel (xs[k], ys[k]): (K, 3).

    The image has ``width`` x ``height`` pixels over the sensor's whole film (same aspect ratio).
    ``samples``: return every ray's radiance instead, (K, n, n, 3) indexed [pixel, row, column].
    The integrator's ray counters keep counting: call its ``prepare`` once before a render.
    """
    zeros = np.zeros(len(xs), dtype=np.uint32)
    return _trace_units(scene, xs, ys, zeros, zeros, n, n, width, height, seed=seed, samples=samples)[0]


def seen(linear: np.ndarray) -> np.ndarray:
    """sRGB-encoded values clamped to [0, 1], float32 (what a viewer sees; NaN stays NaN and so
    never counts as a difference)."""
    c = np.clip(np.asarray(linear, dtype=np.float32), np.float32(0), np.float32(1))
    return np.where(c <= np.float32(0.0031308), np.float32(12.92) * c,
                    np.float32(1.055) * c ** np.float32(1 / 2.4) - np.float32(0.055))


def differs(a: np.ndarray, b: np.ndarray, threshold: float) -> np.ndarray:
    """Where the largest channel difference of two arrays of sRGB colours exceeds threshold."""
    d = np.abs(a - b)
    return np.maximum(np.maximum(d[..., 0], d[..., 1]), d[..., 2]) > threshold


def split_cells(cells: np.ndarray, threshold: float) -> np.ndarray:
    """(K, n, n) bool: sub-cells whose sRGB colour differs from a 4-neighbour's in its pixel by
    more than ``threshold`` (the same test as `refine_mask`, one level down; 0 splits all)."""
    if threshold <= 0:
        return np.ones(cells.shape[:3], dtype=bool)
    colours = seen(cells)
    split = np.zeros(cells.shape[:3], dtype=bool)
    across = differs(colours[:, :, 1:], colours[:, :, :-1], threshold)
    split[:, :, 1:] |= across
    split[:, :, :-1] |= across
    down = differs(colours[:, 1:], colours[:, :-1], threshold)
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
    quarters, _ = _trace_units(scene, xs[k], ys[k], 2 * col, 2 * row, 2 * n, 2, width, height,
                               seed=seed)
    cells = cells.copy()
    cells[k, row, col] = quarters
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
    colours = seen(image)
    mask = np.zeros(image.shape[:2], dtype=bool)
    across = differs(colours[:, 1:], colours[:, :-1], threshold)
    mask[:, 1:] |= across
    mask[:, :-1] |= across
    down = differs(colours[1:], colours[:-1], threshold)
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
        if recurse is None:
            image[ry, rx] = render_pixels(scene, rx, ry, n, width, height, seed=width * height)
        elif _jit():  # the second level on the device, pixel by pixel in the same kernels
            zeros = np.zeros(len(rx), dtype=np.uint32)
            image[ry, rx], split_count = _trace_units(scene, rx, ry, zeros, zeros, n, n, width, height,
                                                      seed=width * height, recurse=recurse)
        else:  # scalar: every ray's value to numpy, then the split sub-cells
            cells = render_pixels(scene, rx, ry, n, width, height, seed=width * height, samples=True)
            split = split_cells(cells, recurse)
            split_count = int(split.sum())
            cells = render_split_cells(scene, rx, ry, cells, split, width, height,
                                       seed=width * height * (1 + n * n))
            image[ry, rx] = cells.mean(axis=(1, 2), dtype=np.float64)
    return AdaptiveResult(image.astype(np.float32), refined, width * height, n, threshold,
                          recurse, split_count)


def _prepare(scene, n: int) -> None:
    """Reset the whitted integrator's counters and effects for a render of n x n samples."""
    from .registry import is_plugin

    integrator = scene.integrator()
    if not is_plugin(integrator, "whitted"):
        raise WhittedError(f"adaptive and study renders need the whitted integrator, not "
                           f"{integrator.class_name()} (render with --spp or --aa instead)")
    integrator.prepare(scene, 0, n * n)


def _jit() -> bool:
    import drjit as dr
    import mitsuba as mi

    return dr.is_jit_v(mi.Float)

