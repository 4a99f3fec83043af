"""What a scene calls for: the `Effects` record and `effects_of()`, the one place that decides it.

The ``whitted`` integrator reads the scene into an `Effects` record once per render and traces
only the sections of its kernel whose effect is present (a scene without mirrors compiles no
reflection code, one without area lights no light sampling). ``whitted effects SCENE`` prints the
same record.

The record is read from the scene's emitters (by their flags: delta lights, lights that are
sampled, emitting shapes, an environment), its BSDFs (by their lobes, or, for ours in the brief's
units, by what they say of themselves) and its sampler. Any emitter and any BSDF has a meaning in
Whitted's model; what has none is refused here, in one line that names the element as the user
wrote it and the way out: participating media (render with ``volpath``), emitters that no
Whitted path can reach (``directionalarea``: ``ptracer``), polarised variants. The refusal is a
`Refusal`, a `WhittedError` that is also a RuntimeError, its message the reason; its way out is
in the caller's words (`whitted.plugin.variant.speaking_to`): ``--integrator volpath`` for the
command line, ``mi.render(scene, integrator=mi.load_dict({'type': 'volpath'}))`` for Python.

How a refusal reaches a Python caller: `whitted.load_file` and the integrator's
``prepare(scene)`` raise it as it is. Inside ``mi.render`` (which calls ``prepare``) a JIT
variant's Dr.Jit wraps whatever the integrator raises, whatever its type, in its own
RuntimeError ("drjit.custom(...): error while performing a custom differentiable operation"),
the refusal its ``__cause__`` (printed above it when uncaught); a scalar variant's ``mi.render``
raises the refusal itself. ``except RuntimeError`` catches both.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import drjit as dr
import mitsuba as mi

from ..bsdfs.response import BRIEF, SMOOTH, holds_a_mask, is_ours, nested_bsdfs
from ..errors import WhittedError
from ..plugin.variant import unpolarised, use_integrator, use_variant


class Refusal(WhittedError, RuntimeError):
    """What the whitted integrator will not render, and why, in one line (see the module's manual)."""


# Mitsuba's class names -> the XML plugin names a user writes (for the messages).
XML_NAMES = {
    "SmoothDiffuse": "diffuse",
    "SmoothDielectric": "dielectric",
    "ThinDielectric": "thindielectric",
    "RoughDielectric": "roughdielectric",
    "SmoothConductor": "conductor",
    "RoughConductor": "roughconductor",
    "Hair": "hair",
    "SmoothPlastic": "plastic",
    "RoughPlastic": "roughplastic",
    "BlendBSDF": "blendbsdf",
    "MaskBSDF": "mask",
    "TwoSidedBRDF": "twosided",
    "Principled": "principled",
    "PrincipledThin": "principledthin",
    "PolarizedPlastic": "pplastic",
    "Null": "null",
    "MeasuredBSDF": "measured",
    "BumpMap": "bumpmap",
    "NormalMap": "normalmap",
    "PointLight": "point",
    "AreaLight": "area",
    "ConstantBackgroundEmitter": "constant",
    "EnvironmentMapEmitter": "envmap",
    "SpotLight": "spot",
    "DirectionalEmitter": "directional",
    "DirectionalArea": "directionalarea",
    "Projector": "projector",
}
DELTA_LIGHT = mi.EmitterFlags.DeltaPosition | mi.EmitterFlags.DeltaDirection


@dataclass(frozen=True)
class Effects:
    lights: int  # emitters in the scene, of every kind
    delta_lights: int  # point, spot, directional, projector: one shadow ray each, no sampling
    sampled_lights: int  # area, constant, envmap: sampled, emitter_samples times a hit
    emitters_hit: bool  # some shape emits: a ray that hits it sees its radiance
    environment: bool  # an environment emitter: a ray that leaves the scene sees it
    local: bool  # some surface has a local term (ambient, and light from the emitters)
    phong: bool  # ... in the brief's Phong form (our BSDFs, in the brief's units)
    evaluated: bool  # ... through its BSDF's eval() (Mitsuba's; every BSDF in Mitsuba's units)
    specular: bool  # some surface has a Phong highlight (ks > 0), in the brief's form
    shadows: bool  # shadow rays are traced (integrator shadows=true, lights, local terms)
    tinted_shadows: bool  # shadow rays go on through see-through surfaces
    reflection: bool  # some surface spawns a mirror branch
    refraction: bool  # some surface refracts (dielectric and what nests one)
    passthrough: bool  # some surface lets rays pass straight through (passthrough, mask, ...)
    branches: int  # the most branches one surface spawns (0 to 3)
    textures: bool  # some parameter varies over the surface (a texture)
    supersampling: bool  # the sampler takes more than one sample per pixel

    def present(self) -> list[str]:
        """Names of the effects that are on, in a fixed order (for printing)."""
        return [name for name, value in asdict(self).items() if value is True]


def element(kind: str, obj) -> str:
    """The XML element of a loaded object, as the user wrote it: <bsdf type="roughconductor" id="gold">."""
    name = XML_NAMES.get(obj.class_name(), obj.class_name())
    ident = obj.id()
    named = f' id="{ident}"' if ident and not ident.startswith("_unnamed") else ""
    return f'<{kind} type="{name}"{named}>'


def shape_name(shape) -> str:
    ident = shape.id()
    if ident and not ident.startswith("_unnamed"):
        return f"shape '{ident}'"
    return f'a <shape type="{str(shape).split("[", 1)[0].lower()}">'


def _textured(bsdf) -> bool:
    """Some texture under ``bsdf`` varies over the surface (ours, bitmap, checkerboard, ...)."""
    return any(isinstance(node, mi.Texture) and node.is_spatially_varying() for node in mi.traverse(bsdf).hierarchy)


def lobe_effects(bsdf) -> set[str]:
    """The effects of a BSDF that answers through Mitsuba's interface, read from its lobes."""
    flags, effects = bsdf.flags(), set()
    if mi.has_flag(flags, SMOOTH):
        effects |= {"local", "evaluated"}
    if mi.has_flag(flags, mi.BSDFFlags.DeltaReflection):
        effects.add("reflection")
    if mi.has_flag(flags, mi.BSDFFlags.DeltaTransmission):
        effects |= {"refraction", "glass_filter"}
    if mi.has_flag(flags, mi.BSDFFlags.Null):
        effects |= {"passthrough", "shadow_filter"}
    return effects


def check_composition(bsdf) -> None:
    """Refuse a bumpmap or normalmap around a mask: Mitsuba 3.9's mask samples one component
    wrongly, and a bumped frame cannot be taken apart to ask the mask alone."""
    for node in mi.traverse(bsdf).hierarchy:  # bsdf itself and everything inside it
        if isinstance(node, mi.BSDF) and node.class_name() in ("BumpMap", "NormalMap") and holds_a_mask(node):
            raise Refusal(
                f'{element("bsdf", node)} holds a <bsdf type="mask">, whose branches Mitsuba 3.9 '
                f"cannot give one lobe at a time through a {XML_NAMES[node.class_name()]}: put the "
                f'mask outside it (<bsdf type="mask"><bsdf type="{XML_NAMES[node.class_name()]}">'
                f"...), or render this scene with {use_integrator('path')}"
            )


def bsdf_effects(bsdf, units: str = BRIEF) -> set[str]:
    """The effects one BSDF calls for: names of Effects fields, plus 'shadow_filter' (a shadow ray
    sees through it) and 'glass_filter' (it does in the brief's units only)."""
    check_composition(bsdf)
    effects = {"textures"} if _textured(bsdf) else set()
    if units == BRIEF:
        ours = [bsdf] if is_ours(bsdf) else []
        if bsdf.class_name() == "TwoSidedBRDF" and all(is_ours(side) for side in nested_bsdfs(bsdf)):
            ours = nested_bsdfs(bsdf)  # a twosided around ours answers as the ones inside
        if ours:
            for inner in ours:
                effects |= inner.whitted_effects(lambda nested: bsdf_effects(nested, units))
            return effects
    return effects | lobe_effects(bsdf)


def check_media(scene) -> None:
    """Refuse participating media: Whitted's rays cross empty space."""
    for sensor in scene.sensors():
        if sensor.get_medium() is not None:
            raise Refusal(
                "the sensor sits in a <medium>: the whitted integrator renders no "
                f"participating media; render this scene with {use_integrator('volpath')}"
            )
    for shape in scene.shapes():
        for side, medium in (("interior", shape.interior_medium()), ("exterior", shape.exterior_medium())):
            if medium is not None:
                raise Refusal(
                    f"{shape_name(shape)} has an {side} <medium>: the whitted integrator renders no "
                    f"participating media; render this scene with {use_integrator('volpath')}"
                )


def check_variant() -> None:
    if mi.is_polarized:
        raise Refusal(
            f"variant '{mi.variant()}' is polarised: the whitted integrator renders "
            f"unpolarised light; use {use_variant(unpolarised(mi.variant()))}"
        )


def emitter_kind(emitter) -> str:
    """'delta' (point, spot, directional, projector), 'sampled' (area, constant, envmap), or a
    refusal for an emitter no Whitted path can reach."""
    flags = emitter.flags()
    if mi.has_flag(flags, DELTA_LIGHT) and mi.has_flag(flags, mi.EmitterFlags.Surface):
        raise Refusal(
            f"{element('emitter', emitter)} emits in one direction from a surface, "
            f"which no ray of the whitted integrator can meet: render this scene "
            f"with {use_integrator('ptracer')}"
        )
    return "delta" if mi.has_flag(flags, DELTA_LIGHT) else "sampled"


def effects_of(scene, *, shadows: bool = True, shadow_mode: str = "tinted", units: str = BRIEF) -> Effects:
    """Inspect ``scene`` (a loaded mi.Scene) and return what the whitted integrator must simulate.

    ``shadows`` / ``shadow_mode`` / ``units``: the integrator's settings. Raises WhittedError for
    what has no meaning in Whitted's model (see the module's manual).
    """
    check_variant()
    check_media(scene)
    kinds = [emitter_kind(emitter) for emitter in scene.emitters()]
    found: set[str] = set()
    branches = 0
    for shape in scene.shapes():
        effects = bsdf_effects(shape.bsdf(), units)
        branches = max(branches, len(effects & {"reflection", "refraction", "passthrough"}))
        found |= effects
    lights = len(kinds)
    local = "local" in found
    has_shadows = bool(shadows) and lights > 0 and local
    see_through = "shadow_filter" in found or (units == BRIEF and "glass_filter" in found)
    sampler = scene.sensors()[0].sampler() if scene.sensors() else None
    return Effects(
        lights=lights,
        delta_lights=kinds.count("delta"),
        sampled_lights=kinds.count("sampled"),
        emitters_hit=any(shape.is_emitter() for shape in scene.shapes()),
        environment=scene.environment() is not None,
        local=local,
        phong="phong" in found,
        evaluated="evaluated" in found,
        specular="specular" in found and lights > 0,
        shadows=has_shadows,
        tinted_shadows=has_shadows and shadow_mode == "tinted" and see_through,
        reflection="reflection" in found,
        refraction="refraction" in found,
        passthrough="passthrough" in found,
        branches=branches,
        textures="textures" in found,
        supersampling=sampler is not None and sampler.sample_count() > 1,
    )


def everything(found: Effects, *, shadows: bool = True, shadow_mode: str = "tinted") -> Effects:
    """An Effects record with every section on (the integrator's ``specialize`` false): what the
    kernel would be if it were not specialised to the scene. Only the integrator's own settings
    (shadows off, opaque shadows) still switch sections off, as they change the image; the
    lights are the scene's (a section for a kind of light the scene lacks would loop over none)."""
    return Effects(
        lights=found.lights,
        delta_lights=found.delta_lights,
        sampled_lights=found.sampled_lights,
        emitters_hit=True,
        environment=True,
        local=True,
        phong=True,
        evaluated=True,
        specular=True,
        shadows=shadows,
        tinted_shadows=shadows and shadow_mode == "tinted",
        reflection=True,
        refraction=True,
        passthrough=True,
        branches=3,
        textures=True,
        supersampling=found.supersampling,
    )


# ---- A spectral render's wavelengths --------------------------------------------------------------

FEW_WAVELENGTHS = 64  # unjittered samples per pixel below which a spectral render's colours shift


def fixed_wavelengths_warning(scene) -> str | None:
    """The warning that a spectral render of ``scene`` shifts its colours, or None.

    Mitsuba's SamplingIntegrator takes each camera ray's wavelengths from the sampler's next 1D
    sample; unjittered (stratified, multijitter, orthogonal with jitter false: the brief's
    scenes), that sample is one of the spp stratum centres in every pixel, so the whole image sees
    the same few wavelengths and takes their colour cast (measured: stage 1's grey 0.6 floor
    renders (0.52, 0.58, 0.95) at 4 spp; brief.xml is CIEDE2000 7.5 from its rgb render at 4 spp,
    1.2 at 16, 0.6 at 64 -- as with jitter on, the difference of spectral rendering itself: no
    warning from 64 spp on)."""
    sensor = scene.sensors()[0] if scene.sensors() else None
    if not mi.is_spectral or sensor is None:
        return None
    sampler = sensor.sampler()
    spp = int(sampler.sample_count())
    if spp >= FEW_WAVELENGTHS or not samples_at_stratum_centres(sampler):
        return None
    return (
        f"a spectral render with the {sampler.class_name()}'s jitter off gives every pixel the same "
        f"{spp} wavelength samples: its colours come out shifted (CIEDE2000 7.5 at 4 spp on brief.xml); "
        f'give the sampler <boolean name="jitter" value="true"/>, or 64 spp or more'
    )


def samples_at_stratum_centres(sampler) -> bool:
    """Whether the 1D samples of two pixels of ``sampler`` (a clone of it: the scene's is left
    as it was) all sit at the centres of its spp strata, as an unjittered sampler's do. Mitsuba
    exposes no sampler's ``jitter`` (``mi.traverse`` lists none), so the samples are asked."""
    probe = sampler.clone()
    spp = int(probe.sample_count())
    if dr.is_jit_v(mi.Float):
        probe.seed(0, 2 * spp)
        values = [float(value) for value in dr.ravel(probe.next_1d())]
    else:
        values = []
        for pixel in range(2):
            probe.seed(pixel)
            for _ in range(spp):
                values.append(float(probe.next_1d()))
                probe.advance()
    return all(abs(value * spp - (math.floor(value * spp) + 0.5)) < 1e-4 for value in values)
