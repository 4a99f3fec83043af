"""The sampling strategies of the Mitsuba engine, one table: how a render chooses its camera rays.

==============  ==============================================================================
``uniform``     the scene's own sampler through ``mi.render``, in strips of a large film
                (`whitted.render.strips`): any integrator, any variant
``adaptive``    one ray per pixel, then n x n where a neighbour differs (and a second level;
                the footprint rule): `whitted.sampling.adaptive`
``corners``     Whitted's own scheme, rays at shared pixel corners: `whitted.sampling.corners`
==============  ==============================================================================

Each takes the loaded scene, the integrator that renders it and the `RenderOptions`, and
returns a `whitted.sampling.result.Sampled`.
"""

from __future__ import annotations

import math

import mitsuba as mi

from ..errors import WhittedError
from ..sampling.adaptive import render_adaptive
from ..sampling.camera_rays import camera_rays_for
from ..sampling.corners import render_corners
from ..sampling.result import Sampled
from .options import RenderOptions
from .strips import render_in_strips


def uniform(scene, integrator, options: RenderOptions, ours: bool, spp: int, progress=None) -> Sampled:
    return render_in_strips(scene, integrator, spp, options.spp or 0, ours, progress)


def refined_side(scene, options: RenderOptions) -> int:
    """n of the n x n rays of a refined pixel: --aa, else the scene's own, else 4."""
    scene_side = math.isqrt(int(scene.sensors()[0].sampler().sample_count()))
    return options.aa if options.aa is not None else (scene_side if scene_side > 1 else 4)


def adaptive(scene, integrator, options: RenderOptions, ours: bool, spp: int, progress=None) -> Sampled:
    width, height = whole_film(scene, options)
    return render_adaptive(
        scene,
        options.adaptive,
        refined_side(scene, options),
        width,
        height,
        options.recurse,
        integrator,
        options.footprints,
    )


def corners(scene, integrator, options: RenderOptions, ours: bool, spp: int, progress=None) -> Sampled:
    width, height = whole_film(scene, options)
    rays = camera_rays_for(scene, integrator, width, height)
    return render_corners(rays, options.adaptive, options.corners, width, height, options.footprints)


def whole_film(scene, options: RenderOptions) -> tuple[int, int]:
    """(width, height) of a film the adaptive strategies can render: whole, in an rgb variant."""
    film = scene.sensors()[0].film()
    if tuple(int(v) for v in film.size()) != tuple(int(v) for v in film.crop_size()):
        raise WhittedError(f"{options.path}: --adaptive renders whole films, and this one has a crop window")
    if not mi.is_rgb:
        raise WhittedError(
            f"{options.path}: --adaptive renders in the rgb variants only (its camera "
            f"rays develop their own RGB), not {mi.variant()}: use --spp or --aa there"
        )
    return tuple(int(v) for v in film.size())


STRATEGIES = {"uniform": uniform, "adaptive": adaptive, "corners": corners}
