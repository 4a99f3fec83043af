"""The brief's point lights under Mitsuba's radiometry: how far they are, and scaling them.

The brief's point light shines with its intensity at any distance; Mitsuba's falls off as 1 / d^2,
and Whitted's kd I (n.l) is a Lambertian surface's kd / pi under pi I (n.l). So a scene of the
brief's units rendered by a stock integrator (or by whitted in Mitsuba's units) is dark, and the
render says so (`light_scale`); with ``--physical-light`` the point lights are scaled for that
render by pi d0^2 (by pi with the brief's falloff "inverse_square"), d0 the median distance from
the light to what the camera sees (`typical_distance`): the same brightness there in Mitsuba's
units. `scaled_lights` scales them and puts them back however the block ends.
"""

from __future__ import annotations

import math
import warnings

import drjit as dr
import mitsuba as mi
import numpy as np

from ..errors import WhittedError
from ..plugin.classes import is_plugin
from .stock import plugin_name


def typical_distance(scene) -> float:
    """d0: the median distance from the first point light to the surface points that the
    camera's pixel-centre rays hit."""
    lights = [e for e in scene.emitters() if e.class_name() == "PointLight"]
    if not lights:
        raise WhittedError("the comparison needs a point light in the scene")
    position = mi.traverse(lights[0])["position"]
    sensor = scene.sensors()[0]
    width, height = (int(v) for v in sensor.film().size())
    index = dr.arange(mi.UInt32, width * height)
    film = mi.Point2f((mi.Float(index % width) + 0.5) / width, (mi.Float(index // width) + 0.5) / height)
    rays, _ = sensor.sample_ray(0.0, 0.0, film, mi.Point2f(0.5))
    si = scene.ray_intersect(rays)
    distances = np.array(dr.norm(si.p - position))[np.array(si.is_valid())]
    if len(distances) == 0:
        raise WhittedError("the camera sees no surface: nothing to compare")
    return float(np.median(distances))


class scaled_lights:
    """``with scaled_lights(scene) as scale: scale(f)`` sets every point light's intensity to
    f times its own (through mi.traverse / params.update), and restores it however the block
    ends."""

    def __init__(self, scene):
        self.params = mi.traverse(scene)
        self.keys = [k for k in self.params.keys() if k.endswith("intensity.value")]
        self.original = {key: type(self.params[key])(self.params[key]) for key in self.keys}

    def __call__(self, factor: float) -> None:
        for key in self.keys:
            self.params[key] = self.original[key] * factor
        self.params.update()

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        self(1.0)
        return False


def light_scale(scene, scene_path, integrator, ours: bool, asked: bool) -> float | None:
    """The factor of `physical_light` for this render (None: leave the light as it is), or the
    warning that the render will be dark without it."""
    own = scene.integrator()
    brief = own is not None and is_plugin(own, "whitted") and own.units == "brief"
    mitsuba_units = not ours or getattr(integrator, "units", "brief") == "mitsuba"
    points = [e for e in scene.emitters() if e.class_name() == "PointLight"]
    colour = (
        ours or plugin_name(integrator) != "aov" or any(str(name).endswith(".R") for name in integrator.aov_names())
    )  # an aov of AOVs only has none
    if not (brief and mitsuba_units and points and colour):
        if asked:
            raise WhittedError(
                f"{scene_path}: --physical-light scales point lights of the brief's "
                f'units (a scene whose integrator is whitted with units "brief") for '
                f"an integrator in Mitsuba's units: this render has none to scale"
            )
        return None
    name = "whitted:units=mitsuba" if ours else plugin_name(integrator)
    if not asked:
        falls = "falls off" if own.falloff == "none" else "is divided by pi"
        warnings.warn(
            f"{scene_path}: the scene's point light is in the brief's units (its "
            f"intensity at any distance), and under {name} it {falls} as Mitsuba's "
            f"does: the image will be darker than the brief's; --physical-light scales "
            f"it by pi d0^2 for this render",
            RuntimeWarning,
            stacklevel=3,
        )
        return None
    if own.falloff != "none":  # the brief's I / d^2 is Mitsuba's, but for the pi of its radiance
        return math.pi
    try:
        d0 = typical_distance(scene)
    except WhittedError as exc:
        raise WhittedError(f"{scene_path}: --physical-light: {exc}") from None
    return math.pi * d0 * d0


class scaled:
    """``with scaled(scene, factor)``: the scene's point lights times ``factor`` for the block
    (`whitted.tools.physical.scaled_lights`), restored however it ends; None: as they are."""

    def __init__(self, scene, factor: float | None):
        self.scene, self.factor, self.lights = scene, factor, None

    def __enter__(self):
        if self.factor is not None:
            self.lights = scaled_lights(self.scene)
            self.lights.__enter__()
            self.lights(self.factor)
        return self

    def __exit__(self, *exc_info):
        if self.lights is not None:
            self.lights.__exit__(*exc_info)
        return False
