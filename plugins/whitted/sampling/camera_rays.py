"""Camera rays of our own, at any film positions: the passes of adaptive supersampling, Whitted's
corners, the strips of a large film and the study's ground truth all cast theirs through one
`CameraRays`.

Film positions are computed in the kernel as Mitsuba computes them (`film_position`), then the
sensor's ``sample_ray`` and the integrator's ``sample``, in chunks of at most `CHUNK` rays, each
pixel's mean taken on the device (``dr.block_sum``): the cost is what the rays cost, and a 16 x 16
ground truth fits in memory. n x n rays at the sub-cell centres match ``mi.render`` with the
stratified sampler (jitter off) and a box filter; only the order of the n x n additions differs
(float rounding, < 1e-6).
"""

from __future__ import annotations

import drjit as dr
import mitsuba as mi
import numpy as np

from ..errors import WhittedError
from ..plugin.classes import is_plugin
from .result import Sampled
from .seen import device_srgb

CHUNK = 1 << 22  # rays per kernel launch: ~4 M lanes bound the memory of the outputs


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
    2n x 2n grid; Whitted's corners (`whitted.sampling.corners`) units of one ray at the corner
    (``centre`` 0) of point (i, j) of a grid of m = 2^depth over pixel 0. The film positions are
    computed in the kernel: only the units' indices are uploaded.
    """

    def __init__(self, scene, integrator=None, width: int | None = None, height: int | None = None):
        self.scene = scene
        self.sensor = scene.sensors()[0]
        self.integrator = integrator if integrator is not None else scene.integrator()
        self.sampler = self.sensor.sampler().fork()
        self.jit = dr.is_jit_v(mi.Float)
        film = tuple(int(v) for v in self.sensor.film().size())
        self.width, self.height = (width, height) if width is not None else film

    def counted_since(self, before: dict) -> dict:
        """Rays cast by kind since the integrator's counts were ``before`` (its ``ray_counts()``)."""
        return {kind: count - before.get(kind, 0) for kind, count in self.integrator.ray_counts().items()}

    def trace(
        self,
        xs,
        ys,
        kx,
        ky,
        m: int,
        g: int = 1,
        *,
        centre: float = 0.5,
        mean: bool = True,
        footprints: bool = False,
        seed: int = 0,
    ):
        """The radiance of the units' rays: each unit's mean (K, 3) float64 with ``mean``, else
        every ray's (K, g, g, 3) float32 [unit, b, a]. ``footprints``: also every ray's texture
        rate (`whitted.plugin.footprint`), (K, g, g): (radiance, rates)."""
        if footprints and not self.jit:
            raise WhittedError("the footprint rule runs on the device: use an llvm or cuda variant")
        count = max(np.size(v) for v in (xs, ys, kx, ky))
        units = [
            np.ascontiguousarray(v, dtype=np.uint32) if np.ndim(v) else np.full(count, v, np.uint32)
            for v in (xs, ys, kx, ky)
        ]
        per_unit = g * g
        step = max(1, CHUNK // per_unit)
        values, rates = [], []
        for start in range(0, count, step):
            chunk = [v[start : start + step] for v in units]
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
        rate too (`whitted.plugin.footprint`), from the sensor's ray differentials."""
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
        radiance, rate = self.integrator.sample_with_footprint(self.scene, self.sampler, rays, mi.Bool(True))
        return mi.Color3f(radiance) * mi.Color3f(weight), rate

    def trace_points(self, i, j, m: int, footprints: bool = False):
        """Rays at the corners of points (i, j) (UInt32 Dr.Jit arrays) of a grid of m per pixel
        over pixel 0 (film position i / (width m)): (radiance Color3f, sRGB colours Color3f,
        texture rates Float or None), evaluated, on the device, in launches of `CHUNK`."""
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
            dr.scatter(colours, mi.Color3f([device_srgb(radiance[c]) for c in range(3)]), lanes)
            if footprints:
                dr.scatter(rates, rate, lanes)
            dr.eval(values, colours, rates)
        return values, colours, rates

    def _trace_jit(self, xs, ys, kx, ky, m, g, centre, seed, mean, footprints):
        """One kernel for a chunk of units; (means or rays, texture rates or None) as numpy."""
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
        f32 = np.float32
        b, a = np.divmod(np.arange(g * g), g)
        sub_x = (kx[:, None] + a[None, :]).astype(f32)
        sub_y = (ky[:, None] + b[None, :]).astype(f32)
        fx = film_position(xs[:, None].astype(f32), sub_x, f32(centre), f32(1) / f32(m), f32(1) / f32(self.width))
        fy = film_position(ys[:, None].astype(f32), sub_y, f32(centre), f32(1) / f32(m), f32(1) / f32(self.height))
        values = np.zeros(fx.shape + (3,))
        for index in np.ndindex(fx.shape):
            self.sampler.seed(seed + index[0] * g * g + index[1])
            ray, weight = self.sensor.sample_ray(
                self.sensor.shutter_open(), 0.0, mi.Point2f(float(fx[index]), float(fy[index])), mi.Point2f(0.5)
            )
            radiance, _, _ = self.integrator.sample(self.scene, self.sampler, ray, None, True)
            values[index] = np.array(mi.Color3f(radiance) * mi.Color3f(weight))
        if not mean or g == 1:
            return values.reshape(-1, 3).astype(np.float32), None
        return values.mean(axis=1), None


def render_pixels(
    rays: CameraRays, xs: np.ndarray, ys: np.ndarray, n: int, *, seed: int = 0, samples: bool = False
) -> np.ndarray:
    """Mean radiance of n x n rays at the sub-cell centres of each pixel (xs[k], ys[k]): (K, 3).

    ``samples``: return every ray's radiance instead, (K, n, n, 3) indexed [pixel, row, column].
    The integrator's ray counters keep counting: call its ``prepare`` once before a render.
    """
    return rays.trace(xs, ys, 0, 0, n, n, mean=not samples, seed=seed)


def render_uniform(scene, n: int, width: int, height: int, integrator=None) -> Sampled:
    """n x n rays at the sub-cell centres of every pixel (by the scene's whitted integrator, or
    ``integrator``)."""
    ys, xs = np.mgrid[0:height, 0:width]
    rays = camera_rays_for(scene, integrator, width, height)
    values = render_pixels(rays, xs.ravel(), ys.ravel(), n)
    return Sampled(values.reshape(height, width, 3).astype(np.float32), n, rays=rays.integrator.ray_counts())


def camera_rays_for(scene, integrator=None, width: int | None = None, height: int | None = None) -> CameraRays:
    """The camera rays of a ``width`` x ``height`` render (the film's by default) through the
    scene's whitted integrator (or ``integrator``), its counters and effects reset for it."""
    integrator = integrator if integrator is not None else scene.integrator()
    if not is_plugin(integrator, "whitted"):
        raise WhittedError(
            f"adaptive and study renders need the whitted integrator, not "
            f"{integrator.class_name()} (render with --spp or --aa instead)"
        )
    integrator.prepare(scene)
    return CameraRays(scene, integrator, width, height)
