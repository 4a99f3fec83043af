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
  (`local_eval_of`); ``albedo``, what the ambient lights, is its ``eval_diffuse_reflectance``
  where it has no glossy lobe, and otherwise its smooth lobes' directional albedo at wi, a fixed
  4 x 4 quadrature of its own ``sample()`` (Mitsuba's default eval_diffuse_reflectance, pi eval
  toward the normal, is no reflectance for a glossy lobe: 5.9 for rough copper);
- its delta and null lobes are the branches, each weight from ``sample()`` restricted to one
  component (``BSDFContext.component``) on the side wi lies, summed over the components of a
  kind: DeltaReflection (mirror, the coat of plastic), DeltaTransmission (refraction), Null
  (straight on: mask, thindielectric, null, passthrough); in the brief's units in Importance mode
  (no 1/eta^2 radiance factor, as the brief), in Mitsuba's in Radiance mode (as ``path``).

Mitsuba's ``mask`` samples one component wrongly (3.9: restricted to a nested component it
returns its null lobe, restricted to the null lobe nothing), and so does every BSDF that
forwards a component to a mask inside it. So a mask answers as opacity x its nested BSDF plus
(1 - opacity) straight on, the opacity read back from the two ``eval_null_transmission``; a
``blendbsdf`` with a mask inside answers as the mix of its nested BSDFs' answers (its weight as
blendbsdf reads it), and ``passthrough`` always does (1 - T, T). A ``bumpmap`` or ``normalmap`` around a
mask cannot be taken apart (its frame is its own) and is refused when the scene is read.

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

from ..plugin.classes import is_plugin
from ..scene.integrator_parameters import UNITS

BRIEF, MITSUBA = UNITS  # the integrator's units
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
        return WhittedResponse(
            shaded=mi.Bool(False),
            phong=mi.Bool(False),
            albedo=zero,
            ks=zero,
            exponent=mi.Float(1.0),
            reflect_weight=zero,
            reflect_dir=d,
            refract_weight=zero,
            refract_dir=d,
            pass_weight=zero,
        )

    def as_spectra(self) -> WhittedResponse:
        """This response with every colour a mi.Spectrum: the one type every BSDF's answer must
        have in a virtual call (a spectral variant's arithmetic on a Spectrum and a float can
        give a plain Array4f: mask's opacity). The same values; in rgb the same variables."""
        spectrum = mi.Spectrum
        return WhittedResponse(
            self.shaded,
            self.phong,
            spectrum(self.albedo),
            spectrum(self.ks),
            self.exponent,
            spectrum(self.reflect_weight),
            self.reflect_dir,
            spectrum(self.refract_weight),
            self.refract_dir,
            spectrum(self.pass_weight),
        )

    def scaled(self, factor) -> WhittedResponse:
        """This response with every term and branch weighted by ``factor`` (a coverage)."""
        return WhittedResponse(
            self.shaded,
            self.phong,
            self.albedo * factor,
            self.ks * factor,
            self.exponent,
            self.reflect_weight * factor,
            self.reflect_dir,
            self.refract_weight * factor,
            self.refract_dir,
            self.pass_weight * factor,
        )


def dispatch_to_bsdf(function, si, ray, active, *args):
    """One virtual call of ``function(bsdf, si, active, *args)`` over the BSDFs ``ray`` hit at
    ``si`` (in scalar variants a plain call; None at a miss, where si.bsdf() would crash)."""
    if dr.is_jit_v(mi.Float):
        return dr.dispatch(si.bsdf(ray), function, si, active, *args)
    if not active:
        return None
    return function(si.bsdf(ray), si, active, *args)


def is_ours(bsdf) -> bool:
    """A BSDF of this package (``phong``, ``passthrough``): it answers for itself."""
    return is_plugin(bsdf, "phong", "passthrough")


def nested_bsdfs(bsdf) -> list:
    """The BSDFs directly inside a Mitsuba BSDF (twosided's sides, mask's, blendbsdf's ...), in
    the order it holds them."""
    return [
        node
        for node, (parent, _) in mi.traverse(bsdf).hierarchy.items()
        if parent is bsdf and isinstance(node, mi.BSDF)
    ]


def transport_mode(units: str):
    """Importance in the brief's units (no eta^2 factor on refraction), Radiance in Mitsuba's."""
    return mi.TransportMode.Importance if units == BRIEF else mi.TransportMode.Radiance


def response_of(bsdf, si, active=True, units: str = BRIEF) -> WhittedResponse:
    """The Whitted response of any BSDF instance (ours or Mitsuba's) in ``units``."""
    return _response_of(bsdf, si, active, units).as_spectra()


def _response_of(bsdf, si, active, units):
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


def component_sides(bsdf) -> list[tuple[bool, bool]]:
    """For each component of ``bsdf``: (answers when wi is on the front, ... on the back) when
    sampled alone. Mitsuba's twosided numbers its components front then back, but with one
    nested BSDF it passes an index on to it unchanged on both sides (its back half answers
    nothing), and with two it subtracts the front's count on the back side (a front index wraps
    to "every component"); compositions pass their nested ones' on."""
    name = bsdf.class_name()
    inner = nested_bsdfs(bsdf) if name in ("TwoSidedBRDF", "BlendBSDF", "BumpMap", "NormalMap") else []
    if name == "TwoSidedBRDF" and len(inner) == 1:
        count = inner[0].component_count()
        return [(True, True)] * count + [(False, False)] * count
    if name == "TwoSidedBRDF":
        return [(True, False)] * inner[0].component_count() + [(False, True)] * inner[1].component_count()
    if inner:  # blendbsdf (its two, in order), bumpmap, normalmap (the one inside)
        return [sides for nested in inner for sides in component_sides(nested)]
    if is_plugin(bsdf, "passthrough"):
        return component_sides(bsdf.nested) + [(True, True)]
    return [(True, True)] * bsdf.component_count()


def _lobes(bsdf, si, flag, mode, active):
    """(summed weight, world direction) of the components of ``bsdf`` whose lobe is ``flag``
    (DeltaReflection, DeltaTransmission or Null), each sampled deterministically on its own,
    where it answers for the side wi lies on (`component_sides`)."""
    weight, direction = mi.Spectrum(0.0), -si.to_world(si.wi)
    front = mi.Frame3f.cos_theta(si.wi) >= 0
    for component, (on_front, on_back) in enumerate(component_sides(bsdf)):
        if not mi.has_flag(bsdf.flags(component), flag) or not (on_front or on_back):
            continue
        on_its_side = True if on_front and on_back else dr.select(front, on_front, on_back)
        ctx = mi.BSDFContext(mode)
        ctx.component = component
        sample, value = bsdf.sample(ctx, si, 0.5, mi.Point2f(0.5), active & on_its_side)
        ok = active & on_its_side & (sample.pdf > 0) & mi.has_flag(sample.sampled_type, flag)
        weight += dr.select(ok, value, 0.0)
        direction = dr.select(ok, si.to_world(sample.wo), direction)
    return weight, direction


QUADRATURE = 4  # the albedo of a glossy lobe: QUADRATURE x QUADRATURE stratified samples
LATTICE = 5  # the lobe choice of sample k: (5 k mod 16 + 0.5) / 16, unrelated to the grid


def smooth_albedo(bsdf, si, mode, active):
    """What a uniform light of radiance 1 reflects toward wi through the smooth lobes: the
    BSDF's eval_diffuse_reflectance where it has no glossy lobe, else its directional albedo,
    the mean of its own sample() weights over a fixed stratified grid (a quadrature)."""
    if not mi.has_flag(bsdf.flags(), mi.BSDFFlags.Glossy):
        return bsdf.eval_diffuse_reflectance(si, active)
    ctx = mi.BSDFContext(mode, int(SMOOTH))
    total = mi.Spectrum(0.0)
    count = QUADRATURE * QUADRATURE
    for k in range(count):
        i, j = divmod(k, QUADRATURE)
        at = mi.Point2f((i + 0.5) / QUADRATURE, (j + 0.5) / QUADRATURE)
        # the lobe choice stratified too, in an order unrelated to the grid's (a lattice)
        choice = ((k * LATTICE) % count + 0.5) / count
        sample, value = bsdf.sample(ctx, si, choice, at, active)
        total += dr.select(active & (sample.pdf > 0), value, 0.0)
    return total / QUADRATURE**2


def holds_a_mask(bsdf) -> bool:
    """A Mitsuba mask somewhere inside ``bsdf`` (not ``bsdf`` itself)."""
    return any(node.class_name() == "MaskBSDF" for node in mi.traverse(bsdf).hierarchy if node is not bsdf)


def mixed(first: WhittedResponse, second: WhittedResponse, weight) -> WhittedResponse:
    """(1 - weight) first + weight second: the response of a mix of two surfaces."""
    a, b = first.scaled(1.0 - weight), second.scaled(weight)
    return WhittedResponse(
        shaded=a.shaded | b.shaded,
        phong=mi.Bool(False),
        albedo=a.albedo + b.albedo,
        ks=a.ks + b.ks,
        exponent=a.exponent,
        reflect_weight=a.reflect_weight + b.reflect_weight,
        reflect_dir=dr.select(dr.any(b.reflect_weight > 0), b.reflect_dir, a.reflect_dir),
        refract_weight=a.refract_weight + b.refract_weight,
        refract_dir=dr.select(dr.any(b.refract_weight > 0), b.refract_dir, a.refract_dir),
        pass_weight=a.pass_weight + b.pass_weight,
    )


def composed_response(bsdf, si, active, mode):
    """The response of a composition as the mix of its parts' (see the module's manual), or
    None where Mitsuba's own component sampling answers right."""
    name = bsdf.class_name()
    if name == "MaskBSDF":
        (nested,) = nested_bsdfs(bsdf)
        inner = stock_response(nested, si, active, mode)
        through = bsdf.eval_null_transmission(si, active)
        nested_through = nested.eval_null_transmission(si, active)
        # null = 1 - opacity (1 - nested null): the opacity, read back through Mitsuba's methods
        opacity = dr.select(nested_through < 1, (1.0 - through) / dr.maximum(1.0 - nested_through, 1e-30), 0.0)
        response = inner.scaled(opacity)
        response.pass_weight = (1.0 - opacity) + response.pass_weight
        return response
    if is_plugin(bsdf, "passthrough"):  # ours: its nested surface, and T straight on
        return bsdf.composed_response(si, active, mode)
    if not holds_a_mask(bsdf):
        return None
    if name == "BlendBSDF":
        first, second = nested_bsdfs(bsdf)
        (weight,) = [
            node
            for node, (parent, _) in mi.traverse(bsdf).hierarchy.items()
            if parent is bsdf and isinstance(node, mi.Texture)
        ]
        share = dr.clip(weight.eval_1(si, active), 0.0, 1.0)  # as Mitsuba's blendbsdf reads it
        return mixed(stock_response(first, si, active, mode), stock_response(second, si, active, mode), share)
    return None  # a bumpmap or normalmap around a mask: refused when the scene is read (effects);
    # a twosided holds no mask (Mitsuba refuses a nested null lobe there)


def stock_response(bsdf, si, active=True, mode=mi.TransportMode.Importance) -> WhittedResponse:
    """The Whitted response of a BSDF through Mitsuba's BSDF interface (see the module's manual)."""
    composed = composed_response(bsdf, si, active, mode)
    if composed is not None:
        return composed
    response = WhittedResponse.none(si)
    flags = bsdf.flags()
    if mi.has_flag(flags, SMOOTH):
        response.shaded = mi.Bool(True)
        response.albedo = smooth_albedo(bsdf, si, mode, active)
    if mi.has_flag(flags, mi.BSDFFlags.DeltaReflection):
        response.reflect_weight, response.reflect_dir = _lobes(bsdf, si, mi.BSDFFlags.DeltaReflection, mode, active)
    if mi.has_flag(flags, mi.BSDFFlags.DeltaTransmission):
        response.refract_weight, response.refract_dir = _lobes(bsdf, si, mi.BSDFFlags.DeltaTransmission, mode, active)
    if mi.has_flag(flags, mi.BSDFFlags.Null):
        response.pass_weight, _ = _lobes(bsdf, si, mi.BSDFFlags.Null, mode, active)
    return response


def local_eval_of(bsdf, si, active, wo):
    """The BSDF's ``eval()`` toward the world direction ``wo`` (its smooth lobes: f cos)."""
    return bsdf.eval(mi.BSDFContext(), si, si.to_local(wo), active)


def shadow_filter_of(bsdf, si, active=True, units: str = BRIEF):
    """The colour a "tinted" shadow ray keeps crossing this surface (0: it is opaque)."""
    if units == MITSUBA:
        return mi.Spectrum(bsdf.eval_null_transmission(si, active))
    if is_ours(bsdf):
        return mi.Spectrum(bsdf.shadow_filter(si, active))
    head_on = mi.SurfaceInteraction3f(si)
    head_on.wi = mi.Vector3f(0.0, 0.0, 1.0)  # normal incidence: F0, whatever the ray's angle
    response = stock_response(bsdf, head_on, active, mi.TransportMode.Importance).as_spectra()
    return response.pass_weight + response.refract_weight
