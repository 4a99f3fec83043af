"""What a material tells the Whitted integrator: `WhittedResponse` and `shadow_filter`.

The integrator never reads a BSDF's parameters. At each hit it makes one virtual call (a dispatch
over the hit BSDF) to `response_of(bsdf, si)`, which returns a `WhittedResponse`:

==================  ============================================================================
``shaded``          Bool: the surface has a local Phong term (lights are looked up for it)
``kd``              Color3f: diffuse colour (used for ambient and Lambert)
``ks``              Color3f: Phong specular colour
``exponent``        Float: Phong exponent
``reflect_weight``  Color3f: weight of the perfect-mirror branch (0: none)
``reflect_dir``     Vector3f: its world direction
``transmit_weight`` Color3f: weight of the transmitted branch (0: none)
``transmit_dir``    Vector3f: its world direction (= the ray's for pass-through and thin glass)
``refracts``        Bool: the transmitted branch is refraction (else pass-through), for counting
==================  ============================================================================

Our plugins (`phong`, `passthrough`) answer through their ``whitted_response(si, active)``
method. Mitsuba's own BSDFs are answered here by `stock_response`, from their flags and their own
``eval_diffuse_reflectance`` / ``sample`` (restricted to one specular lobe at a time, in Importance
mode so that refraction carries no eta^2 radiance factor): diffuse, conductor (any eta/k: the
sampled weight is its Fresnel reflectance times specular_reflectance), dielectric and
thindielectric (the Fresnel split, total internal reflection included), and twosided of those.

`shadow_filter_of(bsdf, si)` is the colour a shadow ray keeps when it crosses the surface in the
"tinted" shadow mode: the plugin's ``shadow_filter`` for ours; for glass, its transmission at
normal incidence, the ray going on unbent (as POV-Ray's filter): specular_transmittance * (1 - F0)
for dielectric, specular_transmittance * (1 - R0) with R0 = 2 F0 / (1 + F0) for thindielectric
(a sheet's two faces); 0 for everything else.
"""

from __future__ import annotations

from dataclasses import dataclass

import drjit as dr
import mitsuba as mi

from .. import registry

# Mitsuba BSDF classes the integrator understands (class_name() -> what they are).
STOCK_BSDFS = {
    "SmoothDiffuse": "diffuse",
    "SmoothConductor": "conductor",
    "SmoothDielectric": "dielectric",
    "ThinDielectric": "thindielectric",
    "TwoSidedBRDF": "twosided",
}
GLASS_CLASSES = ("SmoothDielectric", "ThinDielectric")


@dataclass
class WhittedResponse:
    shaded: object
    kd: object
    ks: object
    exponent: object
    reflect_weight: object
    reflect_dir: object
    transmit_weight: object
    transmit_dir: object
    refracts: object

    @staticmethod
    def none(si):
        """A surface that adds nothing and spawns nothing."""
        zero = mi.Color3f(0.0)
        d = -si.to_world(si.wi)
        return WhittedResponse(shaded=mi.Bool(False), kd=zero, ks=zero, exponent=mi.Float(1.0),
                               reflect_weight=zero, reflect_dir=d, transmit_weight=zero,
                               transmit_dir=d, refracts=mi.Bool(False))


def ask(function, si, ray, active, *args):
    """One virtual call of ``function(bsdf, si, active, *args)`` over the BSDFs ``ray`` hit at
    ``si`` (in scalar variants a plain call; None at a miss, where si.bsdf() would crash)."""
    if dr.is_jit_v(mi.Float):
        return dr.dispatch(si.bsdf(ray), function, si, active, *args)
    if not active:
        return None
    return function(si.bsdf(ray), si, active, *args)


def is_ours(bsdf) -> bool:
    """A BSDF of this package (``phong``, ``passthrough``): it answers for itself."""
    return registry.is_plugin(bsdf, "phong", "passthrough")


def _delta_lobe(bsdf, si, lobe, active):
    """(weight, world direction) of one delta lobe of a Mitsuba BSDF, sampled deterministically."""
    ctx = mi.BSDFContext(mi.TransportMode.Importance, int(lobe), 0xFFFFFFFF)
    sample, weight = bsdf.sample(ctx, si, 0.5, mi.Point2f(0.5), active)
    ok = active & (sample.pdf > 0) & mi.has_flag(sample.sampled_type, lobe)
    return dr.select(ok, weight, 0.0), si.to_world(sample.wo)


def stock_response(bsdf, si, active=True) -> WhittedResponse:
    """The Whitted response of a Mitsuba BSDF (see STOCK_BSDFS), decided by its flags."""
    response = WhittedResponse.none(si)
    flags = bsdf.flags()
    if mi.has_flag(flags, mi.BSDFFlags.DiffuseReflection):
        response.shaded = mi.Bool(True)
        response.kd = bsdf.eval_diffuse_reflectance(si, active)
    if mi.has_flag(flags, mi.BSDFFlags.DeltaReflection):
        response.reflect_weight, response.reflect_dir = _delta_lobe(
            bsdf, si, mi.BSDFFlags.DeltaReflection, active)
    lobe = transmission_lobe(flags)
    if lobe is not None:
        response.transmit_weight, response.transmit_dir = _delta_lobe(bsdf, si, lobe, active)
        response.refracts = mi.Bool(True)
    return response


def transmission_lobe(flags):
    """The flag of a Mitsuba BSDF's specular transmission, or None.

    dielectric refracts through a DeltaTransmission lobe; thindielectric lets light through
    unbent through a Null lobe (its straight-on transmission).
    """
    if mi.has_flag(flags, mi.BSDFFlags.DeltaTransmission):
        return mi.BSDFFlags.DeltaTransmission
    if mi.has_flag(flags, mi.BSDFFlags.Null):
        return mi.BSDFFlags.Null
    return None


def response_of(bsdf, si, active=True) -> WhittedResponse:
    """The Whitted response of any supported BSDF instance (ours or Mitsuba's)."""
    if is_ours(bsdf):
        return bsdf.whitted_response(si, active)
    return stock_response(bsdf, si, active)


def shadow_filter_of(bsdf, si, active=True):
    """The colour a "tinted" shadow ray keeps crossing this surface (0: it is opaque)."""
    if is_ours(bsdf):
        return bsdf.shadow_filter(si, active)
    if bsdf.class_name() in GLASS_CLASSES:
        head_on = mi.SurfaceInteraction3f(si)
        head_on.wi = mi.Vector3f(0.0, 0.0, 1.0)  # normal incidence: F0, whatever the ray's angle
        weight, _ = _delta_lobe(bsdf, head_on, transmission_lobe(bsdf.flags()), active)
        return weight
    return mi.Color3f(0.0)
