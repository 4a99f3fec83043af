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
   - The surface's own look, a ``phong`` or ``diffuse``, weighted by 1 - T.
   - a ``phong`` with diffuse_reflectance 1.0

The brief's transparent object: not refraction -- a ray that hits the surface goes on with its
direction unchanged, picking up whatever lies behind. Under the ``whitted`` integrator::

    radiance = (1 - T) * (the nested material's own response: ambient, diffuse, highlight and its
                          mirror branch)
             + T * (radiance traced straight on, same direction)

A sphere has two surfaces, so a camera ray through it is weighted T twice (and each side shows
the nested material's (1 - T) share). With the integrator's ``shadow_mode`` "tinted", a shadow ray
crossing the surface keeps T, so the object casts a dimmer shadow tinted by T; with "opaque" it
blocks the light as a solid object does (the brief's behaviour).

Under Mitsuba's stock integrators it acts like a coloured ``mask``: a null lobe (straight on) of
weight T and the nested BSDF of weight 1 - T.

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

from .. import params
from .response import response_of


def define():
    class Passthrough(mi.BSDF):
        __doc__ = __doc__

        def __init__(self, props):
            super().__init__(props)
            self.transmittance = params.texture(props, "passthrough", "transmittance", 0.5, unit=True)
            nested = [props.get(name) for name in props.keys() if isinstance(props.get(name), mi.BSDF)]
            if len(nested) > 1:
                params.fail("passthrough", "bsdf", "takes at most one nested bsdf")
            self.nested = nested[0] if nested else mi.load_dict(
                {"type": "phong", "diffuse_reflectance": 1.0}, parallel=False)
            if not (type(self.nested).__name__ == "Phong" or self.nested.class_name() == "SmoothDiffuse"):
                params.fail("passthrough", "bsdf", "must be a phong or a diffuse (the surface's own look)")
            params.reject_unknown(props, "passthrough")
            self.m_components = [mi.BSDFFlags.Null | mi.BSDFFlags.FrontSide | mi.BSDFFlags.BackSide]
            self.m_components += list(self.nested.m_components) if hasattr(self.nested, "m_components") \
                else [self.nested.flags(i) for i in range(self.nested.component_count())]
            flags = 0
            for component in self.m_components:
                flags |= int(component)
            self.m_flags = flags

        # ---- What the scene inspection asks ----
        def whitted_effects(self):
            nested = self.nested.whitted_effects() if hasattr(self.nested, "whitted_effects") \
                else {"local"}
            effects = {"passthrough", "shadow_filter"} | nested
            if self.transmittance.is_spatially_varying():
                effects.add("textures")
            return effects

        # ---- The Whitted integrator's view ----
        def whitted_response(self, si, active=True):
            transmittance = self.transmittance.eval(si, active)
            surface = 1.0 - transmittance
            response = response_of(self.nested, si, active)
            response.kd = response.kd * surface
            response.ks = response.ks * surface
            response.reflect_weight = response.reflect_weight * surface
            response.transmit_weight = transmittance
            response.transmit_dir = -si.to_world(si.wi)  # straight on: the ray's own direction
            response.refracts = mi.Bool(False)
            return response

        def shadow_filter(self, si, active=True):
            return self.transmittance.eval(si, active)

        # ---- Stock integrators: a coloured mask over the nested BSDF ----
        def _null_probability(self, si, active):
            return dr.clip(dr.mean(self.transmittance.eval(si, active)), 0.0, 1.0)

        def sample(self, ctx, si, sample1, sample2, active=True):
            transmittance = self.transmittance.eval(si, active)
            p_null = self._null_probability(si, active)
            null_enabled = ctx.is_enabled(mi.BSDFFlags.Null, 0)
            p_null = dr.select(null_enabled, p_null, 0.0)
            choose_null = active & (sample1 < p_null)
            rescaled = dr.select(p_null < 1.0, (sample1 - p_null) / dr.maximum(1.0 - p_null, 1e-8), 0.5)
            nested_ctx = mi.BSDFContext(ctx)
            nested_ctx.component = ctx.component - 1 if ctx.component != 0xFFFFFFFF else ctx.component
            bs, weight = self.nested.sample(nested_ctx, si, rescaled, sample2, active & ~choose_null)
            weight = weight * (1.0 - transmittance) / dr.maximum(1.0 - p_null, 1e-8)
            bs.pdf = bs.pdf * (1.0 - p_null)
            bs.sampled_component = bs.sampled_component + 1
            bs.wo = dr.select(choose_null, -si.wi, bs.wo)
            bs.pdf = dr.select(choose_null, p_null, bs.pdf)
            bs.eta = dr.select(choose_null, 1.0, bs.eta)
            bs.sampled_type = dr.select(choose_null, mi.UInt32(+mi.BSDFFlags.Null), bs.sampled_type)
            bs.sampled_component = dr.select(choose_null, mi.UInt32(0), bs.sampled_component)
            weight = dr.select(choose_null, transmittance / dr.maximum(p_null, 1e-8), weight)
            return bs, weight

        def eval(self, ctx, si, wo, active=True):
            return (1.0 - self.transmittance.eval(si, active)) * self.nested.eval(ctx, si, wo, active)

        def pdf(self, ctx, si, wo, active=True):
            return (1.0 - self._null_probability(si, active)) * self.nested.pdf(ctx, si, wo, active)

        def eval_pdf(self, ctx, si, wo, active=True):
            return self.eval(ctx, si, wo, active), self.pdf(ctx, si, wo, active)

        def eval_null_transmission(self, si, active=True):
            return self.transmittance.eval(si, active)

        def traverse(self, callback):
            callback.put("transmittance", self.transmittance, mi.ParamFlags.Differentiable)
            callback.put("nested", self.nested, mi.ParamFlags.NonDifferentiable)

        def to_string(self):
            return f"Passthrough[transmittance={self.transmittance}, nested={self.nested}]"

    return Passthrough
