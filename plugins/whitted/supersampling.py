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

Every pass casts its rays through one `CameraRays`: film positions computed in the kernel as
Mitsuba computes them (`film_position`), the sensor's ``sample_ray``, the integrator's
``sample``, in chunks of at most `CHUNK` rays, each pixel's mean taken on the device
(``dr.block_sum``): the cost is what the rays cost, and a 16 x 16 ground truth fits in memory. It matches ``mi.render`` with the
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
    for_texture: int = 0  # pixels refined by the footprint rule alone


def film_position(cell, sub, centre, inv_grid, inv_size):
    """The film coordinate in [0, 1] of point ``sub`` of an m x m grid over pixel ``cell``:
    (cell + (sub + centre) / m) / size, ``centre`` 0.5 for a sub-cell's centre, 0 for its corner.

    Written once for numpy float32 arrays (scalar variants) and Dr.Jit Floats (in the kernel):
    the arithmetic is Mitsuba's stratified sampler's, float32, so that the rays are the ones
    ``mi.render`` casts.
    """
    return (cell + (sub + centre) * inv_grid) * inv_size


class CameraRays:
    """Casts camera rays at film positions through the scene's integrator (or ``integrator``).

    Rays come in *units*: unit k is g x g rays at the sub-cells (kx[k] + a, ky[k] + b), a, b < g,
    of an m x m grid over pixel (xs[k], ys[k]) (`trace`). n x n supersampling is one unit per
    pixel (kx = ky = 0, g = m = n); the second adaptive level's quarters units of 2 x 2 of a
    2n x 2n grid; Whitted's corners (`whitted.corners`) units of one ray at the corner
    (``centre`` 0) of point (i, j) of a grid of m = 2^depth over pixel 0. The film positions are
    computed in the kernel: only the units' indices are uploaded.
    """

    def __init__(self, scene, integrator=None, width: int | None = None, height: int | None = None):
        import drjit as dr
        import mitsuba as mi

        self.scene = scene
        self.sensor = scene.sensors()[0]
        self.integrator = integrator if integrator is not None else scene.integrator()
        self.sampler = self.sensor.sampler().fork()
        self.jit = dr.is_jit_v(mi.Float)
        film = tuple(int(v) for v in self.sensor.film().size())
        self.width, self.height = (width, height) if width is not None else film

    def trace(self, xs, ys, kx, ky, m: int, g: int = 1, *, centre: float = 0.5, mean: bool = True,
              footprints: bool = False, seed: int = 0):
        """The radiance of the units' rays: each unit's mean (K, 3) float64 with ``mean``, else
        every ray's (K, g, g, 3) float32 [unit, b, a]. ``footprints``: also every ray's texture
        rate (`whitted.footprint`), (K, g, g): (radiance, rates)."""
        if footprints and not self.jit:
            raise WhittedError("the footprint rule runs on the device: use an llvm or cuda variant")
        count = max(np.size(v) for v in (xs, ys, kx, ky))
        units = [np.ascontiguousarray(v, dtype=np.uint32) if np.ndim(v) else np.full(count, v, np.uint32)
                 for v in (xs, ys, kx, ky)]
        per_unit = g * g
        step = max(1, CHUNK // per_unit)
        values, rates = [], []
        for start in range(0, count, step):
            chunk = [v[start:start + step] for v in units]
            trace = self._trace_jit if self.jit else self._trace_scalar
            linear, rate = trace(*chunk, m, g, centre, seed + start * per_unit, mean, footprints)
            values.append(linear)
            rates.append(rate)
        out = np.concatenate(values) if values else np.zeros((0, 3))
        if not mean:
            out = out.reshape(-1, g, g, 3)
        if footprints:
            return out, (np.concatenate(rates) if rates else np.zeros(0)).reshape(-1, g, g)
        return out

    def radiance(self, fx, fy, seed: int = 0, footprints: bool = False):
        """(radiance, texture rate or None) of the rays at film positions (fx, fy), Dr.Jit
        Floats, not yet evaluated. ``footprints``: the integrator measures each ray's texture
        rate too (`whitted.footprint`), from the sensor's ray differentials."""
        import drjit as dr
        import mitsuba as mi

        count = dr.width(fx)
        self.sampler.seed(seed, count)  # unused by `whitted`; stock integrators draw from it
        time, film = mi.Float(self.sensor.shutter_open()), mi.Point2f(fx, fy)
        if not footprints:
            rays, weight = self.sensor.sample_ray(time, mi.Float(0.0), film, mi.Point2f(0.5))
            radiance, _, _ = self.integrator.sample(self.scene, self.sampler, rays, None, mi.Bool(True))
            return mi.Color3f(radiance) * mi.Color3f(weight), None
        rays, weight = self.sensor.sample_ray_differential(time, mi.Float(0.0), film, mi.Point2f(0.5))
        film_width = int(self.sensor.film().size()[0])
        rays.scale_differential(film_width / self.width)  # per pixel of this render, not of the film
        self.integrator.measure_footprints = True
        try:
            radiance, _, aovs = self.integrator.sample(self.scene, self.sampler, rays, None, mi.Bool(True))
        finally:
            self.integrator.measure_footprints = False
        rate = aovs[0] if aovs else dr.zeros(mi.Float, count)  # no textures: nothing to alias
        return mi.Color3f(radiance) * mi.Color3f(weight), rate

    def trace_points(self, i, j, m: int, footprints: bool = False):
        """Rays at the corners of points (i, j) (UInt32 Dr.Jit arrays) of a grid of m per pixel
        over pixel 0 (film position i / (width m)): (radiance Color3f, sRGB colours Color3f,
        texture rates Float or None), evaluated, on the device, in launches of `CHUNK`."""
        import drjit as dr
        import mitsuba as mi

        count = dr.width(i)
        values, colours = dr.zeros(mi.Color3f, count), dr.zeros(mi.Color3f, count)
        rates = dr.zeros(mi.Float, count) if footprints else None
        inv_m = dr.opaque(mi.Float, float(np.float32(1) / np.float32(m)))
        inv_w = dr.opaque(mi.Float, float(np.float32(1) / np.float32(self.width)))
        inv_h = dr.opaque(mi.Float, float(np.float32(1) / np.float32(self.height)))
        for start in range(0, count, CHUNK):
            lanes = dr.arange(mi.UInt32, start, min(count, start + CHUNK))
            fx = film_position(0.0, mi.Float(dr.gather(mi.UInt32, i, lanes)), 0.0, inv_m, inv_w)
            fy = film_position(0.0, mi.Float(dr.gather(mi.UInt32, j, lanes)), 0.0, inv_m, inv_h)
            radiance, rate = self.radiance(fx, fy, start, footprints)
            dr.scatter(values, radiance, lanes)
            dr.scatter(colours, mi.Color3f([dr.linear_to_srgb(radiance[c]) for c in range(3)]), lanes)
            if footprints:
                dr.scatter(rates, rate, lanes)
            dr.eval(values, colours, rates)
        return values, colours, rates

    def _trace_jit(self, xs, ys, kx, ky, m, g, centre, seed, mean, footprints):
        """One kernel for a chunk of units; (means or rays, texture rates or None) as numpy."""
        import drjit as dr
        import mitsuba as mi

        per_unit = g * g
        count = len(xs) * per_unit
        lane = dr.arange(mi.UInt32, count)
        group, side = dr.opaque(mi.UInt32, per_unit), dr.opaque(mi.UInt32, g)
        unit, within = lane // group, lane % group

        def pick(values):
            return dr.gather(mi.UInt32, mi.UInt32(values), unit)

        # Opaque constants: one kernel serves every grid, size and chunk (no recompiling).
        inv_m = dr.opaque(mi.Float, float(np.float32(1) / np.float32(m)))
        inv_w = dr.opaque(mi.Float, float(np.float32(1) / np.float32(self.width)))
        inv_h = dr.opaque(mi.Float, float(np.float32(1) / np.float32(self.height)))
        half = dr.opaque(mi.Float, centre)
        fx = film_position(mi.Float(pick(xs)), mi.Float(pick(kx) + within % side), half, inv_m, inv_w)
        fy = film_position(mi.Float(pick(ys)), mi.Float(pick(ky) + within // side), half, inv_m, inv_h)
        radiance, rate = self.radiance(fx, fy, seed, footprints)
        channels = [radiance[c] + dr.zeros(mi.Float, count) for c in range(3)]  # full width
        dr.eval(channels, rate)  # one tracing kernel, before any reduction
        rates = np.array(rate) if footprints else None
        if not mean or per_unit == 1:
            return np.stack([np.array(c) for c in channels], axis=-1), rates  # float32, as traced
        sums = [dr.block_sum(c, per_unit) for c in channels]
        dr.eval(sums)
        return np.stack([np.array(c, dtype=np.float64) for c in sums], axis=-1) / per_unit, rates

    def _trace_scalar(self, xs, ys, kx, ky, m, g, centre, seed, mean, footprints):
        """Scalar variants: one ray at a time (slow; small checks)."""
        import mitsuba as mi

        f32 = np.float32
        b, a = np.divmod(np.arange(g * g), g)
        sub_x = (kx[:, None] + a[None, :]).astype(f32)
        sub_y = (ky[:, None] + b[None, :]).astype(f32)
        fx = film_position(xs[:, None].astype(f32), sub_x, f32(centre), f32(1) / f32(m), f32(1) / f32(self.width))
        fy = film_position(ys[:, None].astype(f32), sub_y, f32(centre), f32(1) / f32(m), f32(1) / f32(self.height))
        values = np.zeros(fx.shape + (3,))
        for index in np.ndindex(fx.shape):
            self.sampler.seed(seed + index[0] * g * g + index[1])
            ray, weight = self.sensor.sample_ray(self.sensor.shutter_open(), 0.0,
                                                 mi.Point2f(float(fx[index]), float(fy[index])),
                                                 mi.Point2f(0.5))
            radiance, _, _ = self.integrator.sample(self.scene, self.sampler, ray, None, True)
            values[index] = np.array(mi.Color3f(radiance) * mi.Color3f(weight))
        if not mean or g == 1:
            return values.reshape(-1, 3).astype(np.float32), None
        return values.mean(axis=1), None


def render_pixels(rays: CameraRays, xs: np.ndarray, ys: np.ndarray, n: int, *, seed: int = 0,
                  samples: bool = False) -> np.ndarray:
    """Mean radiance of n x n rays at the sub-cell centres of each pixel (xs[k], ys[k]): (K, 3).

    ``samples``: return every ray's radiance instead, (K, n, n, 3) indexed [pixel, row, column].
    The integrator's ray counters keep counting: call its ``prepare`` once before a render.
    """
    return rays.trace(xs, ys, 0, 0, n, n, mean=not samples, seed=seed)


def render_uniform(scene, n: int, width: int, height: int, integrator=None) -> np.ndarray:
    """n x n rays at the sub-cell centres of every pixel: (H, W, 3) float32 (by the scene's
    whitted integrator, or ``integrator``)."""
    ys, xs = np.mgrid[0:height, 0:width]
    rays = prepared(scene, n, integrator, width, height)
    values = render_pixels(rays, xs.ravel(), ys.ravel(), n)
    return values.reshape(height, width, 3).astype(np.float32)


# ---- Where colours differ ------------------------------------------------------------------------

def seen(linear: np.ndarray) -> np.ndarray:
    """sRGB-encoded values clamped to [0, 1]: what a viewer sees. Dr.Jit's curve in the JIT
    variants (on the device, float32, fast), colour-science's otherwise (the same curve; NaN
    shown as 0)."""
    import drjit as dr
    import mitsuba as mi

    if dr.is_jit_v(mi.Float):  # (NaN stays NaN: it never counts as a difference)
        return np.array(dr.linear_to_srgb(mi.TensorXf(np.asarray(linear, dtype=np.float32))),
                        dtype=np.float32)
    from .images import linear_to_srgb

    return linear_to_srgb(linear).astype(np.float32)


def differs_from_a_neighbour(colours: np.ndarray, threshold: float) -> np.ndarray:
    """(..., H, W) bool: the cells of an (..., H, W, 3) grid of sRGB colours whose largest channel
    difference from one of their 4 neighbours exceeds ``threshold`` (both cells of such a pair);
    every cell for a threshold of 0 or less."""
    if threshold <= 0:
        return np.ones(colours.shape[:-1], dtype=bool)
    planes = np.moveaxis(np.asarray(colours), -1, 0)  # channel first: each comparison is elementwise
    mask = np.zeros(colours.shape[:-1], dtype=bool)
    for axis in (-2, -1):  # rows, columns
        count = planes.shape[axis]
        behind, ahead = [slice(None)] * planes.ndim, [slice(None)] * planes.ndim
        behind[axis], ahead[axis] = slice(0, count - 1), slice(1, count)
        step = np.abs(planes[tuple(ahead)] - planes[tuple(behind)])
        edge = (step[0] > threshold) | (step[1] > threshold) | (step[2] > threshold)
        mask[tuple(ahead[1:])] |= edge
        mask[tuple(behind[1:])] |= edge
    return mask


def refine_mask(image: np.ndarray, threshold: float) -> np.ndarray:
    """(H, W) bool: pixels whose sRGB colour differs from a 4-neighbour's by more than threshold."""
    return differs_from_a_neighbour(seen(image), threshold)


def split_cells(cells: np.ndarray, threshold: float) -> np.ndarray:
    """(K, n, n) bool: sub-cells whose sRGB colour differs from a 4-neighbour's in its pixel by
    more than ``threshold`` (the same test as `refine_mask`, one level down; 0 splits all)."""
    return differs_from_a_neighbour(seen(cells), threshold)


def render_split_cells(rays: CameraRays, xs, ys, cells: np.ndarray, split: np.ndarray, *,
                       seed: int = 0) -> np.ndarray:
    """``cells`` (K, n, n, 3) with each split sub-cell replaced by the mean of 2 x 2 rays at the
    centres of its quarters (which are sub-cell centres of a 2n x 2n grid)."""
    k, row, col = np.nonzero(split)
    if len(k) == 0:
        return cells
    cells = cells.copy()
    cells[k, row, col] = rays.trace(xs[k], ys[k], 2 * col, 2 * row, 2 * cells.shape[1], 2, seed=seed)
    return cells


# ---- Adaptive supersampling ----------------------------------------------------------------------

def render_adaptive(scene, threshold: float, n: int, width: int, height: int,
                    recurse: float | None = None, integrator=None,
                    footprints: bool = False) -> AdaptiveResult:
    """One ray per pixel, then n x n where `refine_mask` says (see the module's manual).

    ``recurse``: once more inside refined pixels: a sub-cell whose ray differs from a
    neighbouring sub-cell's by more than ``recurse`` gets 2 x 2 rays instead (`split_cells`).
    ``integrator``: a whitted integrator to render with instead of the scene's own.
    ``footprints``: the footprint rule as well: a pixel whose centre ray's footprint covers
    more than one texture cell or texel (`whitted.footprint`) is refined however its
    neighbours compare.
    """
    if not threshold >= 0:  # also refuses NaN
        raise WhittedError(f"--adaptive {threshold}: the threshold must be a number >= 0")
    if recurse is not None and not recurse >= 0:
        raise WhittedError(f"--recurse {recurse}: the threshold must be a number >= 0")
    if n < 1:
        raise WhittedError(f"--aa {n}: must be at least 1 (n x n rays per refined pixel)")
    rays = prepared(scene, n, integrator, width, height)

    # ---- One ray per pixel ----
    ys, xs = np.mgrid[0:height, 0:width]
    first = rays.trace(xs.ravel(), ys.ravel(), 0, 0, 1, 1, footprints=footprints)
    image = (first[0] if footprints else first).reshape(height, width, 3)

    # ---- n x n where a neighbour differs (or the footprint rule says) ----
    mask = refine_mask(image, threshold)
    for_texture = 0
    if footprints:
        by_texture = first[1].reshape(height, width) > 1.0
        for_texture = int((by_texture & ~mask).sum())
        mask |= by_texture
    refined, split_count = int(mask.sum()), 0
    if refined and n > 1:
        ry, rx = np.nonzero(mask)
        seed = width * height
        if recurse is None:
            image[ry, rx] = render_pixels(rays, rx, ry, n, seed=seed)
        else:
            # ---- 2 x 2 in the sub-cells where a neighbouring sub-cell differs ----
            cells = render_pixels(rays, rx, ry, n, seed=seed, samples=True)
            split = split_cells(cells, recurse)
            split_count = int(split.sum())
            cells = render_split_cells(rays, rx, ry, cells, split, seed=seed * (1 + n * n))
            image[ry, rx] = cells.mean(axis=(1, 2), dtype=np.float64)
    return AdaptiveResult(image.astype(np.float32), refined, split_count, for_texture)


def prepared(scene, n: int, integrator=None, width: int | None = None,
             height: int | None = None) -> CameraRays:
    """The camera rays of a ``width`` x ``height`` render (the film's by default) of n x n
    samples, the whitted integrator's counters and effects reset for it (``n`` is for the
    message's sake: the rays ask for what they need)."""
    from .registry import is_plugin

    integrator = integrator if integrator is not None else scene.integrator()
    if not is_plugin(integrator, "whitted"):
        raise WhittedError(f"adaptive and study renders need the whitted integrator, not "
                           f"{integrator.class_name()} (render with --spp or --aa instead)")
    integrator.prepare(scene)
    return CameraRays(scene, integrator, width, height)
