"""A large film in strips: the memory of a render is the image's and one strip's, however large.

``mi.render`` of the whole film, in strips of rows of at most `STRIP_RAYS` camera rays each, into
one float32 image. A strip is a film crop window, except where the whitted integrator renders
n x n samples at the sub-cell centres through a box filter (the scenes' own set-up) in an rgb
variant: a crop window's offset is a constant of Mitsuba's kernel, so every strip would compile
its own, while `whitted.sampling.camera_rays`'s rays, the same rays with the pixels as data,
serve every strip with one kernel (docs/performance.md has what that saves). Scalar
variants render in one piece: they trace a sample at a time, block by block, and hold no
wavefront.
"""

from __future__ import annotations

import math

import drjit as dr
import mitsuba as mi
import numpy as np

from ..sampling.camera_rays import camera_rays_for, render_pixels
from ..sampling.result import Sampled
from .stock import channel_names

STRIP_RAYS = 1 << 23  # camera rays of one strip: a larger render goes in strips of the film


def render_in_strips(scene, integrator, spp: int, spp_asked: int, ours: bool, progress=None) -> Sampled:
    """The whole film by ``integrator`` at ``spp`` samples per pixel (``spp_asked``: as
    ``mi.render(spp=...)`` takes it, 0 for the sampler's own), in strips (see the module's
    manual); its rays the whitted integrator's counts summed over the strips (None for a stock
    integrator: it counts none)."""
    film = scene.sensors()[0].film()
    width, height = (int(v) for v in film.crop_size())
    side = max(1, math.isqrt(spp))
    rows = max(1, STRIP_RAYS // (width * spp))
    if rows >= height or not dr.is_jit_v(mi.Float):  # one piece (a scalar render holds no wavefront)
        image = np.array(mi.render(scene, integrator=integrator, spp=spp_asked), dtype=np.float32)
        return sampled(image, side, scene, integrator, integrator.ray_counts() if ours else None)
    strips = (height + rows - 1) // rows
    if ours and mi.is_rgb and at_sub_cell_centres(scene.sensors()[0], spp):  # (their rays develop RGB)
        return strips_of_camera_rays(scene, integrator, spp, rows, strips, progress)
    # The crop window is set through the sensor, so that its camera transforms follow the film.
    params = mi.traverse(scene.sensors()[0])
    offset = mi.ScalarPoint2u(params["film.crop_offset"])
    size = mi.ScalarVector2u(params["film.crop_size"])
    image = None  # as many channels as the first strip has
    counts: dict[str, int] = {}
    try:
        for k, top in enumerate(range(0, height, rows)):
            params["film.crop_offset"] = mi.ScalarPoint2u(offset[0], offset[1] + top)
            params["film.crop_size"] = mi.ScalarVector2u(width, min(rows, height - top))
            params.update()
            strip = np.array(mi.render(scene, integrator=integrator, spp=spp_asked), dtype=np.float32)
            if image is None:
                image = np.zeros((height, width, strip.shape[2]), dtype=np.float32)
            image[top : top + rows] = strip
            del strip
            if ours:
                for kind, count in integrator.ray_counts().items():
                    counts[kind] = counts.get(kind, 0) + count
            if integrator.should_stop():
                break
            if progress:
                progress(f"strip {k + 1} of {strips}", count=False)
    finally:
        params["film.crop_offset"], params["film.crop_size"] = offset, size
        params.update()
        dr.flush_malloc_cache()
    return sampled(image, side, scene, integrator, counts if ours else None)


def sampled(image, side: int, scene, integrator, rays) -> Sampled:
    """The render as a `Sampled`, its channels named as Mitsuba names them (R, G, B; A for an
    rgba film; an AOV integrator's)."""
    channels = ("R", "G", "B")
    if image.shape[2] != 3:
        alpha = mi.has_flag(scene.sensors()[0].film().flags(), mi.FilmFlags.Alpha)
        channels = channel_names(integrator, image.shape[2], alpha=alpha)
    return Sampled(image, side, channels=tuple(channels), rays=rays)


def at_sub_cell_centres(sensor, spp: int) -> bool:
    """Whether ``mi.render``'s samples are the n x n sub-cell centres of each pixel of the whole
    film, box-filtered: a stratified sampler without jitter, a box filter, no crop window."""
    film, sampler = sensor.film(), sensor.sampler()
    side = math.isqrt(spp)
    # The stratified sampler exposes its jitter only in its description ("jitter = 0"); where
    # that text ever changes, this answers False and the strips are crop windows: slower, right.
    return (
        side * side == spp
        and sampler.class_name() == "StratifiedSampler"
        and "jitter = 0" in str(sampler)
        and film.rfilter().class_name() == "BoxFilter"
        and tuple(film.crop_offset()) == (0, 0)
        and tuple(film.crop_size()) == tuple(film.size())
    )


def strips_of_camera_rays(scene, integrator, spp: int, rows: int, strips: int, progress=None) -> Sampled:
    """`render_in_strips` for the whitted integrator at the sub-cell centres: each strip's pixels
    are traced by `whitted.sampling.camera_rays.CameraRays` (one kernel for all strips)."""
    width, height = (int(v) for v in scene.sensors()[0].film().size())
    side = math.isqrt(spp)
    rays = camera_rays_for(scene, integrator)
    image = np.empty((height, width, 3), dtype=np.float32)
    for k, top in enumerate(range(0, height, rows)):
        ys, xs = np.mgrid[top : min(height, top + rows), 0:width]
        image[top : top + rows] = render_pixels(rays, xs.ravel(), ys.ravel(), side, seed=top * width * spp).reshape(
            -1, width, 3
        )
        if integrator.should_stop():
            break
        if progress:
            progress(f"strip {k + 1} of {strips}", count=False)
    return Sampled(image, side, rays=integrator.ray_counts())
