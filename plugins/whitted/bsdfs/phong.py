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
   - Phong exponent (> 0): larger is a smaller, sharper highlight.
   - 50
 * - reflectivity
   - rgb
   - Weight of the perfect-mirror branch, each channel in [0, 1] (0: not a mirror).
   - 0

Under the ``whitted`` integrator, the light leaving a hit point toward the viewer is::

    ambient * kd
      + sum over point lights:  S * E * (kd * max(0, n.l) + ks * max(0, r.v)^exponent)
      + reflectivity * (radiance traced along the mirror direction)

with n the unit normal turned toward the viewer (both sides of a surface are shaded), l the unit
direction to the light, v the direction to the viewer, r = 2 (n.l) n - l, E the light's intensity
(see the integrator's ``falloff``) and S its shadow transmittance. The highlight is 0 where
n.l <= 0. Nothing is normalised for energy: the terms add, as in the brief and in Whitted's paper.

Under Mitsuba's stock integrators (``path``, ``direct``) it is a two-sided Lambertian BSDF with
albedo kd, so a scene can be compared with a physically based render; the highlight and the
mirror branch are Whitted-only.

.. code-block:: xml

    <bsdf type="phong" id="grey_mirror">
        <rgb name="diffuse_reflectance" value="0.3, 0.3, 0.3"/>
        <float name="exponent" value="60"/>
        <rgb name="reflectivity" value="0.8"/>
    </bsdf>
"""

import drjit as dr
import mitsuba as mi

from .. import params
from .response import WhittedResponse


def define():
    class Phong(mi.BSDF):
        __doc__ = __doc__

        def __init__(self, props):
            super().__init__(props)
            self.diffuse = params.texture(props, "phong", "diffuse_reflectance", 0.5)
            self.specular = params.colour(props, "phong", "specular_reflectance", 1.0)
            self.exponent = params.number(props, "phong", "exponent", 50.0, minimum=0.0, exclusive=True)
            self.reflectivity = params.colour(props, "phong", "reflectivity", 0.0, unit=True)
            params.reject_unknown(props, "phong")
            self.m_flags = (mi.BSDFFlags.DiffuseReflection | mi.BSDFFlags.FrontSide
                            | mi.BSDFFlags.BackSide)
            self.m_components = [self.m_flags]

        # ---- What the scene inspection asks (plain Python, decided once per render) ----
        def whitted_effects(self):
            effects = {"local"}
            if dr.any(self.specular > 0):
                effects.add("specular")
            if dr.any(self.reflectivity > 0):
                effects.add("reflection")
            if self.diffuse.is_spatially_varying():
                effects.add("textures")
            return effects

        # ---- The Whitted integrator's view ----
        def whitted_response(self, si, active=True):
            response = WhittedResponse.none(si)
            response.shaded = mi.Bool(True)
            response.kd = self.diffuse.eval(si, active)
            response.ks = mi.Color3f(self.specular)
            response.exponent = mi.Float(self.exponent)
            if dr.any(self.reflectivity > 0):
                response.reflect_weight = mi.Color3f(self.reflectivity)
                response.reflect_dir = si.to_world(mi.reflect(si.wi))  # mirror about the normal
            return response

        def shadow_filter(self, si, active=True):
            return mi.Color3f(0.0)  # opaque

        # ---- Stock integrators: a two-sided Lambertian with albedo kd ----
        def _same_side(self, si, wo):
            return mi.Frame3f.cos_theta(si.wi) * mi.Frame3f.cos_theta(wo) > 0

        def sample(self, ctx, si, sample1, sample2, active=True):
            side = dr.sign(mi.Frame3f.cos_theta(si.wi))
            wo = mi.warp.square_to_cosine_hemisphere(sample2)
            wo = mi.Vector3f(wo.x, wo.y, wo.z * side)
            bs = dr.zeros(mi.BSDFSample3f)
            bs.wo = wo
            bs.pdf = mi.warp.square_to_cosine_hemisphere_pdf(mi.Vector3f(wo.x, wo.y, dr.abs(wo.z)))
            bs.eta = 1.0
            bs.sampled_type = mi.UInt32(+mi.BSDFFlags.DiffuseReflection)
            bs.sampled_component = mi.UInt32(0)
            enabled = ctx.is_enabled(mi.BSDFFlags.DiffuseReflection)
            ok = active & enabled & (bs.pdf > 0) & (mi.Frame3f.cos_theta(si.wi) != 0)
            return bs, dr.select(ok, self.diffuse.eval(si, active), 0.0)

        def eval(self, ctx, si, wo, active=True):
            ok = active & ctx.is_enabled(mi.BSDFFlags.DiffuseReflection) & self._same_side(si, wo)
            value = self.diffuse.eval(si, active) * dr.inv_pi * dr.abs(mi.Frame3f.cos_theta(wo))
            return dr.select(ok, value, 0.0)

        def pdf(self, ctx, si, wo, active=True):
            ok = active & ctx.is_enabled(mi.BSDFFlags.DiffuseReflection) & self._same_side(si, wo)
            return dr.select(ok, dr.inv_pi * dr.abs(mi.Frame3f.cos_theta(wo)), 0.0)

        def eval_pdf(self, ctx, si, wo, active=True):
            return self.eval(ctx, si, wo, active), self.pdf(ctx, si, wo, active)

        def eval_diffuse_reflectance(self, si, active=True):
            return self.diffuse.eval(si, active)

        def traverse(self, callback):
            callback.put("diffuse_reflectance", self.diffuse, mi.ParamFlags.Differentiable)

        def to_string(self):
            return (f"Phong[diffuse_reflectance={self.diffuse}, specular_reflectance="
                    f"{list(self.specular)}, exponent={self.exponent}, "
                    f"reflectivity={list(self.reflectivity)}]")

    return Phong
