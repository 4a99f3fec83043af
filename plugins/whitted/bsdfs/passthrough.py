"""
Pass-through transparency (:monosp:`passthrough`)
-------------------------------------------------

.. list-table::
 * - Parameter
   - Type
   - Description
   - Default
 * - transmittance
   - rgb or texture
   - T: the fraction of light that passes straight through, per channel, in [0, 1].
   - 0.5
 * - (nested bsdf)
   - bsdf
   - The surface's own look, any BSDF (``phong``, ``diffuse``, ``dielectric``, ...), weighted by
     1 - T.
   - a ``phong`` with diffuse_reflectance 1.0

The brief's transparent object: not refraction -- a ray that hits the surface goes on with its
direction unchanged, picking up whatever lies behind. Under the ``whitted`` integrator::

    radiance = (1 - T) * (the nested material's own response: its local term and its branches,
                          the mirror of a phong, the refraction of a dielectric, ...)
             + T * (radiance traced straight on, same direction)

(a nested material that is itself see-through adds its own straight-on share, times 1 - T).

A sphere has two surfaces, so a camera ray through it is weighted T twice (and each side shows
the nested material's (1 - T) share). With the integrator's ``shadow_mode`` "tinted", a shadow ray
crossing the surface keeps T, so the object casts a dimmer shadow tinted by T; with "opaque" it
blocks the light as a solid object does (the brief's behaviour).

Under Mitsuba's other integrators (``path``, ``direct``, ``volpath``, ``prb``, ...) it is a
coloured ``mask``: the nested BSDF weighted by 1 - T, plus a null lobe of weight T (the light goes
on straight, unbent, as through no surface at all). Sampling takes the null lobe with probability
mean(T) and the nested BSDF otherwise; its components are the nested BSDF's, then the null lobe
last (as Mitsuba's ``mask`` numbers them). ``eval_null_transmission`` is T, so ``volpath`` and
any integrator that walks its shadow rays through null surfaces sees the object as see-through
and tinted; ``path`` and ``direct`` test shadow rays for any hit, so there it casts a full shadow
(as ``mask`` does). ``transmittance`` is exposed to ``mi.traverse`` (e.g. ``transmittance.value``),
and so is the nested BSDF's every parameter (``nested.*``); ``params.update()`` checks
``transmittance`` as the XML loader does (each channel in [0, 1]: a value refused raises
`whitted.plugin.params.PluginParameterError`, and the surface keeps the value it had). In a spectral
variant T is the spectrum Mitsuba's ``srgb`` upsamples it to, in a mono one its luminance.

.. code-block:: xml

    <bsdf type="passthrough">
        <rgb name="transmittance" value="0.2, 0.8, 0.2"/>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.1, 0.6, 0.1"/>
        </bsdf>
    </bsdf>
"""

import drjit as dr
import mitsuba as mi

from ..plugin import params
from .response import BRIEF, response_of, shadow_filter_of, stock_response

ONE_MINUS_EPSILON = 0.99999994039535522  # the largest float32 below 1 (dr.one_minus_epsilon(Float32))


class Passthrough(mi.BSDF):
    __doc__ = __doc__

    def __init__(self, props):
        super().__init__(props)
        self.transmittance = params.texture(props, "passthrough", "transmittance", 0.5, unit=True)
        nested = [(name, obj) for name, obj in props.objects(False) if isinstance(obj, mi.BSDF)]
        if len(nested) > 1:
            params.fail("passthrough", "bsdf", "takes at most one nested bsdf")
        for name, _ in nested:
            props.mark_queried(name)
        self.nested = (
            nested[0][1] if nested else mi.load_dict({"type": "phong", "diffuse_reflectance": 1.0}, parallel=False)
        )
        params.reject_unknown(props, "passthrough")
        self._accepted = params.Accepted(self, (), (("transmittance", "value"),))
        self._read_lobes()

    def _read_lobes(self):
        """The components: the nested BSDF's, then the null lobe (straight on) last."""
        nested = [self.nested.flags(i) for i in range(self.nested.component_count())]
        self.null_index = len(nested)
        null = mi.BSDFFlags.Null | mi.BSDFFlags.FrontSide | mi.BSDFFlags.BackSide
        self.m_components = nested + [null]
        self.m_flags = int(self.nested.flags()) | int(null)

    def parameters_changed(self, keys=[]):  # noqa: B006  (Mitsuba's signature)
        named = params.who(self, "passthrough")
        self._accepted.update(
            named, lambda: params.check_texture(named, "transmittance", self.transmittance, unit=True)
        )
        self._read_lobes()  # the nested BSDF's lobes may have changed

    # ---- What the scene inspection asks ----
    def whitted_effects(self, effects_of):
        """The effects of the surface: its nested BSDF's (``effects_of(nested)``), seen through."""
        return {"passthrough", "shadow_filter"} | effects_of(self.nested)

    # ---- The Whitted integrator's view (the brief's units) ----
    def whitted_response(self, si, active=True):
        transmittance = self.transmittance.eval(si, active)
        response = response_of(self.nested, si, active, BRIEF).scaled(1.0 - transmittance)
        response.pass_weight = transmittance + response.pass_weight
        return response

    def composed_response(self, si, active=True, mode=mi.TransportMode.Radiance):
        """Its response through Mitsuba's interface (Mitsuba's units, or inside one of
        Mitsuba's compositions): its nested BSDF's, times 1 - T, and T straight on."""
        transmittance = self.transmittance.eval(si, active)
        response = stock_response(self.nested, si, active, mode).scaled(1.0 - transmittance)
        response.pass_weight = transmittance + response.pass_weight
        return response

    def shadow_filter(self, si, active=True):
        transmittance = self.transmittance.eval(si, active)
        return transmittance + (1.0 - transmittance) * shadow_filter_of(self.nested, si, active, BRIEF)

    # ---- Stock integrators: a coloured mask over the nested BSDF ----
    def _choices(self, ctx, si, active):
        """(T, probability of the null lobe, whether the nested BSDF may be sampled)."""
        transmittance = self.transmittance.eval(si, active)
        null_enabled = ctx.is_enabled(mi.BSDFFlags.Null, self.null_index)
        nested_enabled = ctx.component == 0xFFFFFFFF or ctx.component < self.null_index
        if null_enabled and nested_enabled:
            p_null = dr.clip(dr.mean(transmittance), 0.0, 1.0)
        else:
            p_null = mi.Float(1.0 if null_enabled else 0.0)
        return transmittance, p_null, nested_enabled

    def sample(self, ctx, si, sample1, sample2, active=True):
        transmittance, p_null, nested_enabled = self._choices(ctx, si, active)
        choose_null = sample1 < p_null
        p_nested = 1.0 - p_null
        bs, weight = dr.zeros(mi.BSDFSample3f), mi.Spectrum(0.0)
        if nested_enabled:
            # (a literal: dr.one_minus_epsilon() takes no Python float, scalar variants' Float)
            rescaled = dr.clip((sample1 - p_null) / dr.maximum(p_nested, 1e-30), 0.0, ONE_MINUS_EPSILON)
            bs, weight = self.nested.sample(ctx, si, rescaled, sample2, active & (sample1 >= p_null))
            weight = weight * (1.0 - transmittance) / dr.maximum(p_nested, 1e-30)
            bs.pdf = bs.pdf * p_nested
        bs.wo = dr.select(choose_null, -si.wi, bs.wo)
        bs.pdf = dr.select(choose_null, p_null, bs.pdf)
        bs.eta = dr.select(choose_null, 1.0, bs.eta)
        bs.sampled_type = dr.select(choose_null, mi.UInt32(+mi.BSDFFlags.Null), bs.sampled_type)
        bs.sampled_component = dr.select(choose_null, mi.UInt32(self.null_index), bs.sampled_component)
        weight = dr.select(choose_null, transmittance / dr.maximum(p_null, 1e-30), weight)
        return bs, dr.select(active & (bs.pdf > 0), weight, 0.0)

    def eval(self, ctx, si, wo, active=True):
        return (1.0 - self.transmittance.eval(si, active)) * self.nested.eval(ctx, si, wo, active)

    def pdf(self, ctx, si, wo, active=True):
        _, p_null, nested_enabled = self._choices(ctx, si, active)
        if not nested_enabled:
            return mi.Float(0.0)
        return (1.0 - p_null) * self.nested.pdf(ctx, si, wo, active)

    def eval_pdf(self, ctx, si, wo, active=True):
        return self.eval(ctx, si, wo, active), self.pdf(ctx, si, wo, active)

    def eval_null_transmission(self, si, active=True):
        transmittance = self.transmittance.eval(si, active)
        return transmittance + (1.0 - transmittance) * self.nested.eval_null_transmission(si, active)

    def eval_diffuse_reflectance(self, si, active=True):
        return (1.0 - self.transmittance.eval(si, active)) * self.nested.eval_diffuse_reflectance(si, active)

    def traverse(self, callback):
        callback.put("transmittance", self.transmittance, mi.ParamFlags.Differentiable)
        callback.put("nested", self.nested, mi.ParamFlags.Differentiable)

    def to_string(self):
        return f"Passthrough[transmittance={self.transmittance}, nested={self.nested}]"
