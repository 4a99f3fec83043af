"""What a scene calls for: the `Effects` record and `effects_of()`, the one place that decides it.

The ``whitted`` integrator reads the scene into an `Effects` record once per render and traces
only the sections of its kernel whose effect is present (a scene without mirrors compiles no
reflection code). ``whitted effects SCENE`` prints the same record.

It is also where a scene the integrator cannot render is refused, with the shape and BSDF named:
only point lights, and only the BSDFs listed in `whitted.bsdfs.response.STOCK_BSDFS` plus ours.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import mitsuba as mi

from .bsdfs.response import STOCK_BSDFS, is_ours, transmission_lobe
from .errors import WhittedError


@dataclass(frozen=True)
class Effects:
    lights: int            # point lights in the scene
    local: bool            # some surface has a local (ambient / Lambert / Phong) term
    specular: bool         # some surface has a Phong highlight (ks > 0)
    shadows: bool          # shadow rays are traced (integrator shadows=true, lights, local terms)
    tinted_shadows: bool   # shadow rays go on through pass-through surfaces and glass
    reflection: bool       # some surface spawns a mirror branch
    refraction: bool       # some surface refracts (dielectric, thindielectric)
    passthrough: bool      # some surface lets rays pass straight through (passthrough)
    textures: bool         # some parameter is a texture
    supersampling: bool    # more than one camera ray per pixel

    def present(self) -> list[str]:
        """Names of the effects that are on, in a fixed order (for printing)."""
        return [name for name, value in asdict(self).items() if value is True]


def _shape_name(shape) -> str:
    return shape.id() or str(shape).split("[", 1)[0]


def _twosided_nested_is_ours(bsdf) -> bool:
    """A `twosided` around one of our Python BSDFs hides it from the Whitted response."""
    return any(is_ours(node) for node in mi.traverse(bsdf).hierarchy if node is not bsdf)


def bsdf_effects(bsdf, shape) -> set[str]:
    """The effects one BSDF calls for (names of Effects fields, plus 'shadow_filter')."""
    if is_ours(bsdf):
        return bsdf.whitted_effects()
    kind = STOCK_BSDFS.get(bsdf.class_name())
    if kind is None:
        raise WhittedError(
            f"shape '{_shape_name(shape)}': BSDF '{bsdf.class_name()}' is not supported by the whitted "
            f"integrator (use phong, passthrough, diffuse, conductor, dielectric, thindielectric, "
            f"twosided)")
    flags = bsdf.flags()
    if kind == "twosided":
        supported = (mi.BSDFFlags.DiffuseReflection | mi.BSDFFlags.DeltaReflection
                     | mi.BSDFFlags.FrontSide | mi.BSDFFlags.BackSide)
        if int(flags) & ~int(supported) or _twosided_nested_is_ours(bsdf):
            raise WhittedError(
                f"shape '{_shape_name(shape)}': twosided may wrap only diffuse or conductor under the "
                f"whitted integrator (phong and passthrough already shade both sides: drop the wrapper)")
    effects = set()
    if mi.has_flag(flags, mi.BSDFFlags.DiffuseReflection):
        effects.add("local")
    if mi.has_flag(flags, mi.BSDFFlags.DeltaReflection):
        effects.add("reflection")
    if transmission_lobe(flags) is not None:
        effects |= {"refraction", "shadow_filter"}
    if any(key.endswith(".data") for key in mi.traverse(bsdf).keys()):
        effects.add("textures")
    return effects


def effects_of(scene, *, shadows: bool = True, shadow_mode: str = "tinted", spp: int = 1) -> Effects:
    """Inspect ``scene`` (a loaded mi.Scene) and return what the whitted integrator must simulate.

    ``shadows`` / ``shadow_mode``: the integrator's settings; ``spp``: camera rays per pixel.
    Raises WhittedError for emitters or BSDFs the integrator does not support.
    """
    lights = 0
    for emitter in scene.emitters():
        if emitter.class_name() != "PointLight":
            raise WhittedError(f"emitter '{emitter.id()}' of type '{emitter.class_name()}' is not supported "
                               f"by the whitted integrator: use point emitters")
        lights += 1
    found: set[str] = set()
    for shape in scene.shapes():
        found |= bsdf_effects(shape.bsdf(), shape)
    local = "local" in found
    has_shadows = bool(shadows) and lights > 0 and local
    return Effects(
        lights=lights,
        local=local,
        specular="specular" in found and lights > 0,
        shadows=has_shadows,
        tinted_shadows=has_shadows and shadow_mode == "tinted" and "shadow_filter" in found,
        reflection="reflection" in found,
        refraction="refraction" in found,
        passthrough="passthrough" in found,
        textures="textures" in found,
        supersampling=spp > 1,
    )
