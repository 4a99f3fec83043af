"""What a scene calls for: the `Effects` record and `effects_of()`, the one place that decides it.

The ``whitted`` integrator reads the scene into an `Effects` record once per render and traces
only the sections of its kernel whose effect is present (a scene without mirrors compiles no
reflection code). ``whitted effects SCENE`` prints the same record.

It is also where a scene the integrator cannot render is refused, in one line that names the XML
element as the user wrote it (``<bsdf type="roughconductor" id="gold">``), says what the whitted
integrator renders, and points to the way out: only point lights, and only the BSDFs listed in
`whitted.bsdfs.response.STOCK_BSDFS` plus ours.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import mitsuba as mi

from .bsdfs.response import STOCK_BSDFS, is_ours, transmission_lobe
from .errors import WhittedError

# Mitsuba's class names -> the XML plugin names a user writes (for the messages).
XML_NAMES = {
    "SmoothDiffuse": "diffuse", "SmoothDielectric": "dielectric", "ThinDielectric": "thindielectric",
    "RoughDielectric": "roughdielectric", "SmoothConductor": "conductor",
    "RoughConductor": "roughconductor", "Hair": "hair", "SmoothPlastic": "plastic",
    "RoughPlastic": "roughplastic", "BlendBSDF": "blendbsdf", "MaskBSDF": "mask",
    "TwoSidedBRDF": "twosided", "Principled": "principled", "PrincipledThin": "principledthin",
    "PolarizedPlastic": "pplastic", "Null": "null", "MeasuredBSDF": "measured",
    "BumpMap": "bumpmap", "NormalMap": "normalmap",
    "PointLight": "point", "AreaLight": "area", "ConstantBackgroundEmitter": "constant",
    "EnvironmentMapEmitter": "envmap", "SpotLight": "spot", "DirectionalEmitter": "directional",
    "DirectionalArea": "directionalarea", "Projector": "projector",
}
SUPPORTED_BSDFS = "phong, passthrough, diffuse, conductor, dielectric, thindielectric and twosided"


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
    textures: bool         # some parameter varies over the surface (a texture)

    def present(self) -> list[str]:
        """Names of the effects that are on, in a fixed order (for printing)."""
        return [name for name, value in asdict(self).items() if value is True]


def element(kind: str, obj) -> str:
    """The XML element of a loaded object, as the user wrote it: <bsdf type="roughconductor" id="gold">."""
    name = XML_NAMES.get(obj.class_name(), obj.class_name())
    ident = obj.id()
    named = f' id="{ident}"' if ident and not ident.startswith("_unnamed") else ""
    return f'<{kind} type="{name}"{named}>'


def _shape_name(shape) -> str:
    ident = shape.id()
    if ident and not ident.startswith("_unnamed"):
        return f"shape '{ident}'"
    return f'a <shape type="{str(shape).split("[", 1)[0].lower()}">'


def _twosided_nested_is_ours(bsdf) -> bool:
    """A `twosided` around one of our Python BSDFs hides it from the Whitted response."""
    return any(is_ours(node) for node in mi.traverse(bsdf).hierarchy if node is not bsdf)


def _textured(bsdf) -> bool:
    """Some texture under ``bsdf`` varies over the surface (ours, bitmap, checkerboard, ...)."""
    return any(isinstance(node, mi.Texture) and node.is_spatially_varying()
               for node in mi.traverse(bsdf).hierarchy)


def bsdf_effects(bsdf, shape) -> set[str]:
    """The effects one BSDF calls for (names of Effects fields, plus 'shadow_filter')."""
    effects = {"textures"} if _textured(bsdf) else set()
    if is_ours(bsdf):
        return effects | bsdf.whitted_effects()
    kind = STOCK_BSDFS.get(bsdf.class_name())
    if kind is None:
        raise WhittedError(
            f"{element('bsdf', bsdf)} (on {_shape_name(shape)}) is not supported by the whitted "
            f"integrator, which renders {SUPPORTED_BSDFS}: render this scene with "
            f"--integrator path (or volpath)")
    flags = bsdf.flags()
    if kind == "twosided":
        supported = (mi.BSDFFlags.DiffuseReflection | mi.BSDFFlags.DeltaReflection
                     | mi.BSDFFlags.FrontSide | mi.BSDFFlags.BackSide)
        if int(flags) & ~int(supported) or _twosided_nested_is_ours(bsdf):
            raise WhittedError(
                f"{element('bsdf', bsdf)} (on {_shape_name(shape)}): twosided may wrap only diffuse or "
                f"conductor under the whitted integrator (phong and passthrough already shade both "
                f"sides: drop the wrapper)")
    if mi.has_flag(flags, mi.BSDFFlags.DiffuseReflection):
        effects.add("local")
    if mi.has_flag(flags, mi.BSDFFlags.DeltaReflection):
        effects.add("reflection")
    if transmission_lobe(flags) is not None:
        effects |= {"refraction", "shadow_filter"}
    return effects


def emitter_problem(emitter) -> str:
    """Why the whitted integrator cannot render ``emitter``, and the way out."""
    name = XML_NAMES.get(emitter.class_name(), emitter.class_name())
    way_out = ("for a constant background give the integrator <rgb name=\"background\" value=\"...\"/>, "
               "or render this scene with --integrator path" if name == "constant" else
               "render this scene with --integrator path (or volpath)")
    return (f"{element('emitter', emitter)} is not supported by the whitted integrator, which "
            f"renders point lights only: {way_out}")


def effects_of(scene, *, shadows: bool = True, shadow_mode: str = "tinted") -> Effects:
    """Inspect ``scene`` (a loaded mi.Scene) and return what the whitted integrator must simulate.

    ``shadows`` / ``shadow_mode``: the integrator's settings. Raises WhittedError for emitters or
    BSDFs the integrator does not support.
    """
    lights = 0
    for emitter in scene.emitters():
        if emitter.class_name() != "PointLight":
            raise WhittedError(emitter_problem(emitter))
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
    )


def everything(found: Effects, *, shadows: bool = True, shadow_mode: str = "tinted") -> Effects:
    """An Effects record with every section on (the integrator's ``specialize`` false): what the
    kernel would be if it were not specialised to the scene. Only the integrator's own settings
    (shadows off, opaque shadows) still switch sections off, as they change the image."""
    return Effects(lights=found.lights, local=True, specular=True, shadows=shadows,
                   tinted_shadows=shadows and shadow_mode == "tinted", reflection=True,
                   refraction=True, passthrough=True, textures=True)
