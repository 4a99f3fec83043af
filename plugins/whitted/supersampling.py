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

Every pass casts its rays through one `CameraRays`: film positions computed as Mitsuba computes
them (`film_positions`), the sensor's ``sample_ray``, the integrator's ``sample``, in chunks of at
most `CHUNK` rays, each pixel's mean taken on the device (``dr.block_sum``): the cost is what the
rays cost, and a 16 x 16 ground truth fits in memory. It matches ``mi.render`` with the
stratified sampler (jitter off) and box filter; only the order of the n x n additions differs
(float rounding, < 1e-6). Both levels' masks are one function, `differs_from_a_neighbour`.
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
    split: int = 0      # sub-cells given 2 x 2 rays by the second level


def film_positions(xs, ys, kx, ky, m: int, width: int, height: int):
    """Film positions in [0, 1]^2 of the sub-cell centres (kx, ky) of an m x m grid in pixels
    (xs, ys), as float32 numpy arrays.

    The arithmetic is Mitsuba's: the stratified sampler's offset (k + 0.5) * (1 / m), added to the
    pixel's integer corner, then times 1 / width, all in float32, so that the rays are the ones
    ``mi.render`` casts.
    """
    f32 = np.float32
    inv_m = f32(1) / f32(m)
    fx = (np.asarray(xs).astype(f32) + (np.asarray(kx).astype(f32) + f32(0.5)) * inv_m)
    fy = (np.asarray(ys).astype(f32) + (np.asarray(ky).astype(f32) + f32(0.5)) * inv_m)
    return fx * (f32(1) / f32(width)), fy * (f32(1) / f32(height))


class CameraRays:
    """Casts camera rays at film positions through the scene's integrator (or ``integrator``)."""

    def __init__(self, scene, integrator=None):
        import drjit as dr
        import mitsuba as mi

        self.scene = scene
        self.sensor = scene.sensors()[0]
        self.integrator = integrator if integrator is not None else scene.integrator()
        self.sampler = self.sensor.sampler().fork()
        self.jit = dr.is_jit_v(mi.Float)

    def radiance(self, fx: np.ndarray, fy: np.ndarray, group: int = 1, seed: int = 0) -> np.ndarray:
        """The radiance of the rays at film positions (fx, fy): every ray's (K, 3) float32 for
        ``group`` 1, else the mean of each run of ``group`` consecutive rays, (K / group, 3)."""
        step = max(group, CHUNK // group * group)
        out = []
        for start in range(0, len(fx), step):
            stop = min(len(fx), start + step)
            trace = self._trace_jit if self.jit else self._trace_scalar
            out.append(trace(fx[start:stop], fy[start:stop], group, seed + start))
        return np.concatenate(out) if out else np.zeros((0, 3), np.float32 if group == 1 else np.float64)

    def radiance_and_seen(self, fx: np.ndarray, fy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Every ray's radiance (K, 3) and its sRGB colour (`seen`)."""
        linear = self.radiance(fx, fy)
        return linear, seen(linear)

    def _trace_jit(self, fx, fy, group, seed):
        import drjit as dr
        import mitsuba as mi

        count = len(fx)
        self.sampler.seed(seed, count)  # unused by `whitted`; stock integrators draw from it
        rays, weight = self.sensor.sample_ray(mi.Float(self.sensor.shutter_open()), mi.Float(0.0),
                                              mi.Point2f(mi.Float(fx), mi.Float(fy)), mi.Point2f(0.5))
        radiance, _, _ = self.integrator.sample(self.scene, self.sampler, rays, None, mi.Bool(True))
        radiance = mi.Color3f(radiance) * mi.Color3f(weight)
        channels = [radiance[c] + dr.zeros(mi.Float, count) for c in range(3)]  # full width
        dr.eval(channels)  # one tracing kernel for the three channels, before any reduction
        if group == 1:
            return np.stack([np.array(c) for c in channels], axis=-1)  # float32, as traced
        sums = [dr.block_sum(c, group) for c in channels]
        dr.eval(sums)
        return np.stack([np.array(c, dtype=np.float64) for c in sums], axis=-1) / group

    def _trace_scalar(self, fx, fy, group, seed):
        """Scalar variants: one ray at a time (slow; small checks)."""
        import mitsuba as mi

        values = np.zeros((len(fx), 3))
        for i, (x, y) in enumerate(zip(fx, fy)):
            self.sampler.seed(seed + i)
            ray, weight = self.sensor.sample_ray(self.sensor.shutter_open(), 0.0,
                                                 mi.Point2f(float(x), float(y)), mi.Point2f(0.5))
            radiance, _, _ = self.integrator.sample(self.scene, self.sampler, ray, None, True)
            values[i] = np.array(mi.Color3f(radiance) * mi.Color3f(weight))
        if group == 1:
            return values.astype(np.float32)
        return values.reshape(-1, group, 3).mean(axis=1)


def render_pixels(rays: CameraRays, xs: np.ndarray, ys: np.ndarray, n: int, width: int, height: int,
                  *, seed: int = 0, samples: bool = False) -> np.ndarray:
    """Mean radiance of n x n rays at the sub-cell centres of each pixel (xs[k], ys[k]): (K, 3).

    The image has ``width`` x ``height`` pixels over the sensor's whole film (same aspect ratio).
    ``samples``: return every ray's radiance instead, (K, n, n, 3) indexed [pixel, row, column].
    The integrator's ray counters keep counting: call its ``prepare`` once before a render.
    """
    b, a = np.divmod(np.arange(n * n), n)  # the sub-cells of a pixel, row by row
    fx, fy = film_positions(np.repeat(xs, n * n), np.repeat(ys, n * n), np.tile(a, len(xs)),
                            np.tile(b, len(xs)), n, width, height)
    if samples:
        return rays.radiance(fx, fy, 1, seed).reshape(len(xs), n, n, 3)
    return rays.radiance(fx, fy, n * n, seed)


def render_uniform(scene, n: int, width: int, height: int) -> np.ndarray:
    """n x n rays at the sub-cell centres of every pixel: (H, W, 3) float32."""
    ys, xs = np.mgrid[0:height, 0:width]
    rays = prepared(scene, n)
    values = render_pixels(rays, xs.ravel(), ys.ravel(), n, width, height)
    return values.reshape(height, width, 3).astype(np.float32)


# ---- Where colours differ ------------------------------------------------------------------------

def seen(linear: np.ndarray) -> np.ndarray:
    """sRGB-encoded values clamped to [0, 1]: what a viewer sees. Dr.Jit's curve in the JIT
    variants (on the device, float32, fast), colour-science's otherwise (the same curve)."""
    import drjit as dr
    import mitsuba as mi

    if dr.is_jit_v(mi.Float):
        values = np.nan_to_num(np.asarray(linear, dtype=np.float32), nan=0.0)
        return np.array(dr.linear_to_srgb(mi.TensorXf(values)), dtype=np.float32)
    from .images import linear_to_srgb

    return linear_to_srgb(linear).astype(np.float32)


def differs_from_a_neighbour(colours: np.ndarray, threshold: float) -> np.ndarray:
    """(..., H, W) bool: the cells of an (..., H, W, 3) grid of sRGB colours whose largest channel
    difference from one of their 4 neighbours exceeds ``threshold`` (both cells of such a pair);
    every cell for a threshold of 0 or less."""
    if threshold <= 0:
        return np.ones(colours.shape[:-1], dtype=bool)
    mask = np.zeros(colours.shape[:-1], dtype=bool)
    for axis in (-3, -2):  # rows, columns
        count = colours.shape[axis]
        ahead = np.take(colours, range(1, count), axis=axis)
        behind = np.take(colours, range(count - 1), axis=axis)
        edge = np.abs(ahead - behind).max(axis=-1) > threshold
        mask_axis = axis + 1  # the mask has no channel axis
        index = [slice(None)] * mask.ndim
        index[mask_axis] = slice(1, None)
        mask[tuple(index)] |= edge
        index[mask_axis] = slice(None, -1)
        mask[tuple(index)] |= edge
    return mask


def refine_mask(image: np.ndarray, threshold: float) -> np.ndarray:
    """(H, W) bool: pixels whose sRGB colour differs from a 4-neighbour's by more than threshold."""
    return differs_from_a_neighbour(seen(image), threshold)


def split_cells(cells: np.ndarray, threshold: float) -> np.ndarray:
    """(K, n, n) bool: sub-cells whose sRGB colour differs from a 4-neighbour's in its pixel by
    more than ``threshold`` (the same test as `refine_mask`, one level down; 0 splits all)."""
    return differs_from_a_neighbour(seen(cells), threshold)


def render_split_cells(rays: CameraRays, xs, ys, cells: np.ndarray, split: np.ndarray, width: int,
                       height: int, *, seed: int = 0) -> np.ndarray:
    """``cells`` (K, n, n, 3) with each split sub-cell replaced by the mean of 2 x 2 rays at the
    centres of its quarters (which are sub-cell centres of a 2n x 2n grid)."""
    k, row, col = np.nonzero(split)
    if len(k) == 0:
        return cells
    n = cells.shape[1]
    qy, qx = np.divmod(np.tile(np.arange(4), len(k)), 2)  # the quarters, row by row
    fx, fy = film_positions(np.repeat(xs[k], 4), np.repeat(ys[k], 4), np.repeat(2 * col, 4) + qx,
                            np.repeat(2 * row, 4) + qy, 2 * n, width, height)
    cells = cells.copy()
    cells[k, row, col] = rays.radiance(fx, fy, 4, seed)
    return cells


# ---- Adaptive supersampling ----------------------------------------------------------------------

def render_adaptive(scene, threshold: float, n: int, width: int, height: int,
                    recurse: float | None = None, integrator=None) -> AdaptiveResult:
    """One ray per pixel, then n x n where `refine_mask` says (see the module's manual).

    ``recurse``: once more inside refined pixels: a sub-cell whose ray differs from a
    neighbouring sub-cell's by more than ``recurse`` gets 2 x 2 rays instead (`split_cells`).
    ``integrator``: a whitted integrator to render with instead of the scene's own.
    """
    if not threshold >= 0:  # also refuses NaN
        raise WhittedError(f"--adaptive {threshold}: the threshold must be a number >= 0")
    if recurse is not None and not recurse >= 0:
        raise WhittedError(f"--recurse {recurse}: the threshold must be a number >= 0")
    if n < 1:
        raise WhittedError(f"--aa {n}: must be at least 1 (n x n rays per refined pixel)")
    rays = prepared(scene, n, integrator)

    # ---- One ray per pixel ----
    ys, xs = np.mgrid[0:height, 0:width]
    image = render_pixels(rays, xs.ravel(), ys.ravel(), 1, width, height).reshape(height, width, 3)

    # ---- n x n where a neighbour differs ----
    mask = refine_mask(image, threshold)
    refined, split_count = int(mask.sum()), 0
    if refined and n > 1:
        ry, rx = np.nonzero(mask)
        seed = width * height
        if recurse is None:
            image[ry, rx] = render_pixels(rays, rx, ry, n, width, height, seed=seed)
        else:
            # ---- 2 x 2 in the sub-cells where a neighbouring sub-cell differs ----
            cells = render_pixels(rays, rx, ry, n, width, height, seed=seed, samples=True)
            split = split_cells(cells, recurse)
            split_count = int(split.sum())
            cells = render_split_cells(rays, rx, ry, cells, split, width, height,
                                       seed=seed * (1 + n * n))
            image[ry, rx] = cells.mean(axis=(1, 2), dtype=np.float64)
    return AdaptiveResult(image.astype(np.float32), refined, split_count)


def prepared(scene, n: int, integrator=None) -> CameraRays:
    """The camera rays of a render of n x n samples, the whitted integrator's counters and
    effects reset for it (``n`` is for the message's sake: the rays ask for what they need)."""
    from .registry import is_plugin

    integrator = integrator if integrator is not None else scene.integrator()
    if not is_plugin(integrator, "whitted"):
        raise WhittedError(f"adaptive and study renders need the whitted integrator, not "
                           f"{integrator.class_name()} (render with --spp or --aa instead)")
    integrator.prepare(scene)
    return CameraRays(scene, integrator)
