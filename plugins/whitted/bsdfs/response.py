"""What a material tells the Whitted integrator: `WhittedResponse`, its local term and its shadow.

The integrator never reads a BSDF's parameters. At each hit it makes one virtual call (a dispatch
over the hit BSDF) to `response_of(bsdf, si, units)`, which returns a `WhittedResponse`:

===================  ===========================================================================
``shaded``           Bool: the surface has a local term (lights are looked up for it)
``phong``            Bool: the local term is the brief's Phong formula with ``albedo``, ``ks``,
                     ``exponent`` (else it is the BSDF's own ``eval()``, see `local_eval_of`)
``albedo``           Spectrum: kd, the colour the ambient term lights (and Phong's Lambert colour)
``ks``, ``exponent`` Spectrum, Float: the Phong highlight (when ``phong``)
``reflect_weight``   Spectrum: weight of the perfect-mirror branch (0: none) ...
``reflect_dir``      ... and its world direction
``refract_weight``   Spectrum: weight of the refracted branch (0: none) ...
``refract_dir``      ... and its world direction
``pass_weight``      Spectrum: weight of the branch that goes straight on, unbent (pass-through)
===================  ===========================================================================

Two sets of units (the integrator's ``units``):

- ``"brief"``: our plugins (`phong`, `passthrough`) answer through their ``whitted_response`` and
  ``shadow_filter``: the brief's Phong model. A ``twosided`` around one of ours answers as the one
  inside (ours shade both sides already).
- ``"mitsuba"``: every BSDF, ours included, answers through Mitsuba's BSDF interface as below.

Every other BSDF answers through its own methods (`stock_response`), whatever it is and however
it is composed (twosided, blendbsdf, mask, bumpmap, normalmap, ...):

- its smooth lobes (diffuse, glossy) are its local term, ``eval()`` toward each light
  (`local_eval_of`); ``albedo`` is its ``eval_diffuse_reflectance`` (what the ambient lights);
- its delta lobes are the branches, each weight from ``sample()`` restricted to one component
  (``BSDFContext.component``), summed over the components of a kind: DeltaReflection (mirror,
  the coat of plastic), DeltaTransmission (refraction); in the brief's units in Importance mode
  (no 1/eta^2 radiance factor, as the brief), in Mitsuba's in Radiance mode (as ``path``);
- its Null lobe (straight on: mask, thindielectric, null, passthrough) is ``pass_weight``, its
  ``eval_null_transmission``.

Mitsuba's ``mask`` samples one component wrongly (3.9: restricted to a nested component it
returns the null lobe), so a mask answers as opacity x its nested BSDF plus its null lobe, the
opacity read back from the two ``eval_null_transmission``.

`shadow_filter_of(bsdf, si, units)` is the colour a shadow ray keeps when it crosses the surface
in the "tinted" shadow mode. Brief units: our plugin's ``shadow_filter``; for Mitsuba's BSDFs the
straight-on and refracted weights at normal incidence, the ray going on unbent (as POV-Ray's
filter): specular_transmittance (1 - F0) for dielectric, (1 - 2 F0 / (1 + F0)) for
thindielectric. Mitsuba's units: ``eval_null_transmission`` for every BSDF (what ``volpath``
sees through); glass is then opaque, as no Mitsuba integrator's shadow ray bends.
"""

from __future__ import annotations

from dataclasses import dataclass

import drjit as dr
import mitsuba as mi

from .. import registry

BRIEF, MITSUBA = "brief", "mitsuba"  # the integrator's units
SMOOTH = mi.BSDFFlags.Diffuse | mi.BSDFFlags.Glossy  # the lobes of a local term


@dataclass
class WhittedResponse:
    shaded: object
    phong: object
    albedo: object
    ks: object
    exponent: object
    reflect_weight: object
    reflect_dir: object
    refract_weight: object
    refract_dir: object
    pass_weight: object

    @staticmethod
    def none(si):
        """A surface that adds nothing and spawns nothing."""
        zero = mi.Spectrum(0.0)
        d = -si.to_world(si.wi)
        return WhittedResponse(shaded=mi.Bool(False), phong=mi.Bool(False), albedo=zero, ks=zero,
                               exponent=mi.Float(1.0), reflect_weight=zero, reflect_dir=d,
                               refract_weight=zero, refract_dir=d, pass_weight=zero)

    def scaled(self, factor) -> WhittedResponse:
        """This response with every term and branch weighted by ``factor`` (a coverage)."""
        return WhittedResponse(self.shaded, self.phong, self.albedo * factor, self.ks * factor,
                               self.exponent, self.reflect_weight * factor, self.reflect_dir,
                               self.refract_weight * factor, self.refract_dir,
                               self.pass_weight * factor)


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


def nested_bsdfs(bsdf) -> list:
    """The BSDFs directly inside a Mitsuba BSDF (twosided's sides, mask's, blendbsdf's ...), in
    the order it holds them."""
    return [node for node, (parent, _) in mi.traverse(bsdf).hierarchy.items()
            if parent is bsdf and isinstance(node, mi.BSDF)]


def transport_mode(units: str):
    """Importance in the brief's units (no eta^2 factor on refraction), Radiance in Mitsuba's."""
    return mi.TransportMode.Importance if units == BRIEF else mi.TransportMode.Radiance


def response_of(bsdf, si, active=True, units: str = BRIEF) -> WhittedResponse:
    """The Whitted response of any BSDF instance (ours or Mitsuba's) in ``units``."""
    if units == BRIEF:
        if is_ours(bsdf):
            return bsdf.whitted_response(si, active)
        sides = nested_bsdfs(bsdf) if bsdf.class_name() == "TwoSidedBRDF" else []
        if sides and all(is_ours(side) for side in sides):
            front = sides[0].whitted_response(si, active)
            if len(sides) == 1:
                return front
            back = sides[1].whitted_response(si, active)
            return dr.select(mi.Frame3f.cos_theta(si.wi) >= 0, front, back)
    return stock_response(bsdf, si, active, transport_mode(units))


def _delta_lobes(bsdf, si, flag, mode, active):
    """(summed weight, world direction) of the components of ``bsdf`` whose lobe is ``flag``
    (DeltaReflection or DeltaTransmission), each sampled deterministically on its own."""
    weight, direction = mi.Spectrum(0.0), -si.to_world(si.wi)
    for component in range(bsdf.component_count()):
        if not mi.has_flag(bsdf.flags(component), flag):
            continue
        ctx = mi.BSDFContext(mode)
        ctx.component = component
        sample, value = bsdf.sample(ctx, si, 0.5, mi.Point2f(0.5), active)
        ok = active & (sample.pdf > 0) & mi.has_flag(sample.sampled_type, flag)
        weight += dr.select(ok, value, 0.0)
        direction = dr.select(ok, si.to_world(sample.wo), direction)
    return weight, direction


def stock_response(bsdf, si, active=True, mode=mi.TransportMode.Importance) -> WhittedResponse:
    """The Whitted response of a BSDF through Mitsuba's BSDF interface (see the module's manual)."""
    response = WhittedResponse.none(si)
    flags = bsdf.flags()
    if bsdf.class_name() == "MaskBSDF":
        (nested,) = nested_bsdfs(bsdf)
        inner = stock_response(nested, si, active, mode)
        through, inner_through = bsdf.eval_null_transmission(si, active), inner.pass_weight
        # null = 1 - opacity (1 - nested null): the opacity, read back through Mitsuba's methods
        opacity = dr.select(inner_through < 1, (1.0 - through) / dr.maximum(1.0 - inner_through, 1e-30), 0.0)
        response = inner.scaled(opacity)
        response.pass_weight = through
        return response
    if mi.has_flag(flags, SMOOTH):
        response.shaded = mi.Bool(True)
        response.albedo = bsdf.eval_diffuse_reflectance(si, active)
    if mi.has_flag(flags, mi.BSDFFlags.DeltaReflection):
        response.reflect_weight, response.reflect_dir = _delta_lobes(
            bsdf, si, mi.BSDFFlags.DeltaReflection, mode, active)
    if mi.has_flag(flags, mi.BSDFFlags.DeltaTransmission):
        response.refract_weight, response.refract_dir = _delta_lobes(
            bsdf, si, mi.BSDFFlags.DeltaTransmission, mode, active)
    if mi.has_flag(flags, mi.BSDFFlags.Null):
        response.pass_weight = bsdf.eval_null_transmission(si, active)
    return response


def local_eval_of(bsdf, si, active, wo):
    """The BSDF's ``eval()`` toward the world direction ``wo`` (its smooth lobes: f cos)."""
    return bsdf.eval(mi.BSDFContext(), si, si.to_local(wo), active)


def shadow_filter_of(bsdf, si, active=True, units: str = BRIEF):
    """The colour a "tinted" shadow ray keeps crossing this surface (0: it is opaque)."""
    if units == MITSUBA:
        return bsdf.eval_null_transmission(si, active)
    if is_ours(bsdf):
        return bsdf.shadow_filter(si, active)
    head_on = mi.SurfaceInteraction3f(si)
    head_on.wi = mi.Vector3f(0.0, 0.0, 1.0)  # normal incidence: F0, whatever the ray's angle
    response = stock_response(bsdf, head_on, active, mi.TransportMode.Importance)
    return response.pass_weight + response.refract_weight
