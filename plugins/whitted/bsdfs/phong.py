"""
Phong material with mirror reflectivity (:monosp:`phong`)
---------------------------------------------------------

.. list-table::
 * - Parameter
   - Type
   - Description
   - Default
 * - diffuse_reflectance
   - rgb or texture
   - kd: the object's colour, used for the ambient and the Lambert term.
   - 0.5
 * - specular_reflectance
   - rgb
   - ks: colour of the Phong highlight (0 for none).
   - 1.0
 * - exponent
   - float
   - Phong exponent e (> 0): larger is a smaller, sharper highlight.
   - 50
 * - reflectivity
   - rgb
   - Weight of the perfect-mirror lobe, each channel in [0, 1] (0: not a mirror).
   - 0

Every parameter is exposed to ``mi.traverse`` (``diffuse_reflectance`` through its texture, e.g.
``diffuse_reflectance.value``); ``params.update()`` checks each as the XML loader does (a value
refused raises `whitted.plugin.params.PluginParameterError` and the material keeps the values it had)
and re-reads which lobes are present.

In every variant: the colours are RGB as written (what ``mi.traverse`` shows); a spectral
variant renders the smooth spectrum Mitsuba's ``srgb`` texture upsamples each to, a mono one its
luminance (`whitted.plugin.params.Upsampled`). There the energy scaling below takes the largest of
kd + ks + reflectivity over the wavelengths a ray carries.

**Under the** ``whitted`` **integrator** (the brief's model), the light leaving a hit point toward
the viewer is::

    ambient * kd
      + sum over point lights:  S * E * (kd * max(0, n.l) + ks * max(0, r.v)^e)
      + reflectivity * (radiance traced along the mirror direction)

with n the unit normal turned toward the viewer (both sides of a surface are shaded), l the unit
direction to the light, v the direction to the viewer, r = 2 (n.l) n - l, E the light's intensity
(see the integrator's ``falloff``) and S its shadow transmittance. The highlight is 0 where
n.l <= 0. Nothing is normalised for energy: the terms add, as in the brief and in Whitted's paper.

**Under Mitsuba's other integrators** (``path``, ``direct``, ``volpath``, ``prb``, ...) it is a
physically based, two-sided BSDF with three lobes, the normalised modified Phong model of
Lafortune and Willems (1994)::

    f(wi, wo) = kd / pi  +  ks * (e + 2) / (2 pi) * max(0, cos a)^e  +  reflectivity * delta(wo = mirror(wi))

with a the angle between wo and the mirror direction of wi. Its albedo is at most
kd + ks + reflectivity per channel (largest at normal incidence), so it conserves energy whenever
that sum is at most 1. Where it is more (the brief's materials add a highlight and a mirror on top
of a full diffuse colour: kd + ks + reflectivity = 1.95 for its mirror sphere), all three lobes
are scaled by 1 / max over the channels of (kd + ks + reflectivity), which keeps their colours and
proportions: a physically based BSDF never creates light, and a path tracer's paths between two
such surfaces would otherwise gain energy at every bounce (fireflies of 1e5 after 20 bounces).
Sampling picks a lobe with probability proportional to the channel means
of kd, ks and reflectivity (at the hit point), then a cosine-weighted direction (Lambert), the
cos^e warp around the mirror direction, with density (e + 1) / (2 pi) cos^e a (Phong), or the
mirror direction itself; ``pdf`` is exactly that density for the two smooth lobes. Flags:
DiffuseReflection (kd not a constant 0), GlossyReflection (ks > 0), DeltaReflection
(reflectivity > 0).

How the two models' parameters map: kd and reflectivity mean the same in both. Whitted's ks is
the highlight's peak value relative to the light; the physical lobe's ks is the share of energy
the highlight reflects, so the same ks gives a highlight (e + 2) / (2 pi) times as bright at its
peak (about 8.3 for e = 50) before the light's falloff. Whitted's ambient term has no
counterpart: a path tracer finds that light by tracing it (indirect illumination).

.. code-block:: xml

    <bsdf type="phong" id="grey_mirror">
        <rgb name="diffuse_reflectance" value="0.3, 0.3, 0.3"/>
        <float name="exponent" value="60"/>
        <rgb name="reflectivity" value="0.8"/>
    </bsdf>
"""

import drjit as dr
import mitsuba as mi

from ..plugin import params
from .response import WhittedResponse

DIFFUSE, GLOSSY, MIRROR = 0, 1, 2  # component indices (fixed, whichever lobes are present)


sides = mi.BSDFFlags.FrontSide | mi.BSDFFlags.BackSide
lobe_flags = (mi.BSDFFlags.DiffuseReflection, mi.BSDFFlags.GlossyReflection, mi.BSDFFlags.DeltaReflection)


class Phong(mi.BSDF):
    __doc__ = __doc__

    def __init__(self, props):
        super().__init__(props)
        self.diffuse = params.texture(props, "phong", "diffuse_reflectance", 0.5)
        self.specular = params.opaque(mi.Color3f(params.colour(props, "phong", "specular_reflectance", 1.0)))
        self.exponent = params.opaque(
            mi.Float(params.number(props, "phong", "exponent", 50.0, minimum=0.0, exclusive=True))
        )
        self.reflectivity = params.opaque(mi.Color3f(params.colour(props, "phong", "reflectivity", 0.0, unit=True)))
        params.reject_unknown(props, "phong")
        self.m_components = [flag | sides for flag in lobe_flags]
        self._specular_spectrum = params.Upsampled(self.specular)
        self._reflectivity_spectrum = params.Upsampled(self.reflectivity)
        self._accepted = params.Accepted(self, ("specular", "exponent", "reflectivity"), (("diffuse", "value"),))
        self._read_lobes()

    def _read_lobes(self):
        """Which lobes the parameters switch on: plain Python booleans that shape the kernels."""
        self.has_diffuse = bool(self.diffuse.is_spatially_varying() or self.diffuse.mean() > 0)
        self.has_glossy = bool(dr.any(self.specular > 0))
        self.has_mirror = bool(dr.any(self.reflectivity > 0))
        flags = 0
        for present, flag in zip((self.has_diffuse, self.has_glossy, self.has_mirror), lobe_flags):
            if present:
                flags |= int(flag)
        self.m_flags = (flags or int(mi.BSDFFlags.DiffuseReflection)) | int(sides)

    def parameters_changed(self, keys=[]):  # noqa: B006  (Mitsuba's signature)
        named = params.who(self, "phong")

        def check():  # the constructor's rules
            params.check_texture(named, "diffuse_reflectance", self.diffuse)
            params.check_colour(named, "specular_reflectance", self.specular)
            params.check_number(named, "exponent", self.exponent, minimum=0.0, exclusive=True)
            params.check_colour(named, "reflectivity", self.reflectivity, unit=True)

        self._accepted.update(named, check)
        for value in (self.specular, self.reflectivity, self.exponent):
            params.opaque(value)
        self._specular_spectrum.refresh(self.specular)
        self._reflectivity_spectrum.refresh(self.reflectivity)
        self._read_lobes()

    def ks(self, si):
        """ks as the variant's spectrum at si's wavelengths."""
        return self._specular_spectrum.of(self.specular, si)

    def mirror(self, si):
        """reflectivity as the variant's spectrum at si's wavelengths."""
        return self._reflectivity_spectrum.of(self.reflectivity, si)

    # ---- What the scene inspection asks (plain Python, decided once per render) ----
    def whitted_effects(self, effects_of=None):
        effects = {"local", "phong"}
        if self.has_glossy:
            effects.add("specular")
        if self.has_mirror:
            effects.add("reflection")
        return effects

    # ---- The Whitted integrator's view (the brief's units) ----
    def whitted_response(self, si, active=True):
        response = WhittedResponse.none(si)
        response.shaded = mi.Bool(True)
        response.phong = mi.Bool(True)
        response.albedo = self.diffuse.eval(si, active)
        response.ks = self.ks(si)
        response.exponent = mi.Float(self.exponent)
        if self.has_mirror:
            response.reflect_weight = self.mirror(si)
            response.reflect_dir = si.to_world(mi.reflect(si.wi))  # mirror about the normal
        return response

    def shadow_filter(self, si, active=True):
        return mi.Spectrum(0.0)  # opaque

    # ---- Stock integrators: the physically based three-lobe model ----
    def lobe_probabilities(self, ctx, si, active):
        """(diffuse, glossy, mirror) probabilities of choosing each lobe when sampling: in
        proportion to the channel means of kd (at si), ks and reflectivity, over the lobes
        that are present and that ``ctx`` enables."""
        zero = mi.Float(0.0)
        diffuse = (
            dr.mean(self.diffuse.eval(si, active))
            if self.has_diffuse and ctx.is_enabled(mi.BSDFFlags.DiffuseReflection, DIFFUSE)
            else zero
        )
        glossy = (
            dr.mean(self.specular)
            if self.has_glossy and ctx.is_enabled(mi.BSDFFlags.GlossyReflection, GLOSSY)
            else zero
        )
        mirror = (
            dr.mean(self.reflectivity)
            if self.has_mirror and ctx.is_enabled(mi.BSDFFlags.DeltaReflection, MIRROR)
            else zero
        )
        total = diffuse + glossy + mirror
        scale = dr.select(total > 0, dr.rcp(dr.maximum(total, 1e-30)), 0.0)
        return diffuse * scale, glossy * scale, mirror * scale

    def glossy_pdf(self, cos_alpha):
        """Density of the cos^e warp around the mirror direction: (e + 1) / (2 pi) cos^e a."""
        return (self.exponent + 1.0) * dr.inv_two_pi * dr.power(dr.maximum(cos_alpha, 0.0), self.exponent)

    def _upper(self, si):
        """(side of wi: +-1, wi turned into the upper hemisphere): both sides are alike."""
        side = dr.select(mi.Frame3f.cos_theta(si.wi) < 0, -1.0, 1.0)
        return side, mi.Vector3f(si.wi.x, si.wi.y, dr.abs(si.wi.z))

    def _smooth(self, ctx, si, wi, wo, probabilities, active):
        """(f * cos, pdf) of the diffuse and glossy lobes for wi, wo in the upper hemisphere."""
        p_diffuse, p_glossy, _ = probabilities
        cos_o = mi.Frame3f.cos_theta(wo)
        valid = active & (cos_o > 0) & (mi.Frame3f.cos_theta(wi) > 0)
        kd = self.diffuse.eval(si, active)
        value, pdf = mi.UnpolarizedSpectrum(0.0), mi.Float(0.0)
        if self.has_diffuse and ctx.is_enabled(mi.BSDFFlags.DiffuseReflection, DIFFUSE):
            value += kd * dr.inv_pi * cos_o
            pdf += p_diffuse * dr.inv_pi * cos_o
        if self.has_glossy and ctx.is_enabled(mi.BSDFFlags.GlossyReflection, GLOSSY):
            cos_alpha = dr.dot(wo, mi.Vector3f(-wi.x, -wi.y, wi.z))  # wo . mirror(wi)
            lobe = dr.power(dr.maximum(cos_alpha, 0.0), self.exponent)
            value += self.ks(si) * ((self.exponent + 2.0) * dr.inv_two_pi) * lobe * cos_o
            pdf += p_glossy * self.glossy_pdf(cos_alpha)
        value *= self.energy_scale(si, kd)
        return dr.select(valid, value, 0.0), dr.select(valid, pdf, 0.0)

    def energy_scale(self, si, kd):
        """1, or less where kd + ks + reflectivity exceeds 1 in some channel (wavelength): the
        factor that keeps the physically based model's albedo at most 1 (the same for every
        channel)."""
        return dr.rcp(dr.maximum(1.0, dr.max(kd + self.ks(si) + self.mirror(si))))

    def sample(self, ctx, si, sample1, sample2, active=True):
        side, wi = self._upper(si)
        probabilities = self.lobe_probabilities(ctx, si, active)
        p_diffuse, p_glossy, p_mirror = probabilities
        choose_mirror = sample1 < p_mirror
        choose_diffuse = (sample1 >= p_mirror) & (sample1 < p_mirror + p_diffuse)
        mirror_dir = mi.Vector3f(-wi.x, -wi.y, wi.z)

        # ---- A direction for the chosen lobe, in the upper hemisphere ----
        wo = mi.warp.square_to_cosine_hemisphere(sample2)
        if self.has_glossy:
            cos_alpha = dr.power(sample2.x, dr.rcp(self.exponent + 1.0))
            sin_alpha = dr.safe_sqrt(1.0 - dr.square(cos_alpha))
            sin_phi, cos_phi = dr.sincos(dr.two_pi * sample2.y)
            around_mirror = mi.Frame3f(mirror_dir).to_world(
                mi.Vector3f(sin_alpha * cos_phi, sin_alpha * sin_phi, cos_alpha)
            )
            wo = dr.select(choose_diffuse, wo, around_mirror)
        wo = dr.select(choose_mirror, mirror_dir, wo)

        # ---- Its weight: the smooth lobes' mixture, or the mirror's ----
        value, pdf = self._smooth(ctx, si, wi, wo, probabilities, active)
        weight = dr.select(pdf > 0, value / dr.maximum(pdf, 1e-30), 0.0)
        mirror_weight = (
            self.mirror(si) * self.energy_scale(si, self.diffuse.eval(si, active)) / dr.maximum(p_mirror, 1e-30)
        )
        valid = active & (mi.Frame3f.cos_theta(wi) > 0) & (p_diffuse + p_glossy + p_mirror > 0)

        bs = dr.zeros(mi.BSDFSample3f)
        bs.wo = mi.Vector3f(wo.x, wo.y, wo.z * side)
        bs.eta = 1.0
        bs.pdf = dr.select(valid, dr.select(choose_mirror, p_mirror, pdf), 0.0)
        bs.sampled_component = dr.select(
            choose_mirror, mi.UInt32(MIRROR), dr.select(choose_diffuse, mi.UInt32(DIFFUSE), mi.UInt32(GLOSSY))
        )
        bs.sampled_type = dr.select(
            choose_mirror,
            mi.UInt32(+mi.BSDFFlags.DeltaReflection),
            dr.select(
                choose_diffuse,
                mi.UInt32(+mi.BSDFFlags.DiffuseReflection),
                mi.UInt32(+mi.BSDFFlags.GlossyReflection),
            ),
        )
        weight = dr.select(choose_mirror, mirror_weight, weight)
        return bs, dr.select(valid & (bs.pdf > 0), weight, 0.0)

    def _eval_pdf(self, ctx, si, wo, active):
        side, wi = self._upper(si)
        same_side = mi.Frame3f.cos_theta(si.wi) * mi.Frame3f.cos_theta(wo) > 0
        wo_up = mi.Vector3f(wo.x, wo.y, wo.z * side)
        return self._smooth(ctx, si, wi, wo_up, self.lobe_probabilities(ctx, si, active), active & same_side)

    def eval(self, ctx, si, wo, active=True):
        return self._eval_pdf(ctx, si, wo, active)[0]

    def pdf(self, ctx, si, wo, active=True):
        return self._eval_pdf(ctx, si, wo, active)[1]

    def eval_pdf(self, ctx, si, wo, active=True):
        return self._eval_pdf(ctx, si, wo, active)

    def eval_diffuse_reflectance(self, si, active=True):
        return self.diffuse.eval(si, active)

    def traverse(self, callback):
        callback.put("diffuse_reflectance", self.diffuse, mi.ParamFlags.Differentiable)
        callback.put("specular_reflectance", self.specular, mi.ParamFlags.Differentiable)
        callback.put("exponent", self.exponent, mi.ParamFlags.Differentiable)
        callback.put("reflectivity", self.reflectivity, mi.ParamFlags.Differentiable)

    def to_string(self):
        return (
            f"Phong[diffuse_reflectance={self.diffuse}, specular_reflectance="
            f"{self.specular}, exponent={self.exponent}, reflectivity={self.reflectivity}]"
        )
