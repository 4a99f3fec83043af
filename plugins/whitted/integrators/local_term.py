"""The local term of the whitted integrator at a hit: ambient plus every light's share.

Each light's share is E S f(l): the emitter's sample (`toward_light`), the material's local
response f toward it, and S the shadow transmittance of the shadow ray cast to it
(`shadow_transmittance`: one ray test, or with tinted shadows a walk through what the light
passes through). Delta lights (point, spot, directional, projector) give one deterministic shadow
ray each; the others (area, constant, envmap) are sampled ``emitter_samples`` times, one of them
chosen by its sampling weight, as Mitsuba's ``direct`` does. A `LocalTerm` is made for each scene
the integrator inspects: it holds the scene's lights as the kernel looks them up.
"""

from __future__ import annotations

import drjit as dr
import mitsuba as mi

from ..bsdfs.response import BRIEF, dispatch_to_bsdf, local_eval_of, shadow_filter_of
from .effects import DELTA_LIGHT
from .recording import floats
from .tree import LightSum, ShadowWalk, full_width, is_jit, negate, one_if, spawn_to

MAX_SHADOW_LAYERS = 16  # surfaces a tinted shadow ray may cross before the light counts as blocked


def lights_of(scene, kind: str) -> list[int]:
    """Indices into scene.emitters() of the delta lights ("delta") or the sampled ones."""
    return [
        index
        for index, emitter in enumerate(scene.emitters())
        if mi.has_flag(emitter.flags(), DELTA_LIGHT) == (kind == "delta")
    ]


class LocalTerm:
    """The local term at the hits of ``scene`` for ``integrator`` (its settings: units, falloff,
    emitter_samples, ambient; its `Effects`)."""

    def __init__(self, integrator, scene):
        self.integrator = integrator
        self.delta_indices, self.sampled_indices = lights_of(scene, "delta"), lights_of(scene, "sampled")
        table = mi.UInt32 if is_jit() else list
        self.delta_lights, self.sampled_lights = table(self.delta_indices), table(self.sampled_indices)
        self.light_choice = (
            mi.DiscreteDistribution([scene.emitters()[i].sampling_weight() for i in self.sampled_indices])
            if self.sampled_indices
            else None
        )

    # ---- Shadow rays ----
    def shadow_transmittance(self, scene, si, light, active):
        """(transmittance toward the point ``light``, shadow rays cast) for lanes ``active``."""
        floor = self.integrator.offset_floor
        if not self.integrator.effects.tinted_shadows:
            blocked = scene.ray_test(spawn_to(si, light, floor), active)
            return dr.select(blocked, mi.Spectrum(0.0), mi.Spectrum(1.0)), one_if(active)

        def cross_one_surface(walk: ShadowWalk):
            hit = scene.ray_intersect(walk.segment, walk.active)
            walk.cast += one_if(walk.active)
            crossing = walk.active & hit.is_valid()
            through = dispatch_to_bsdf(shadow_filter_of, hit, walk.segment, crossing, self.integrator.units)
            if through is not None:
                walk.transmittance = dr.select(crossing, walk.transmittance * through, walk.transmittance)
            walk.layers += one_if(crossing)
            # A shadow ray crosses up to MAX_SHADOW_LAYERS surfaces; the next one blocks it.
            walk.transmittance = dr.select(crossing & (walk.layers > MAX_SHADOW_LAYERS), 0.0, walk.transmittance)
            walk.active = crossing & dr.any(walk.transmittance > 0)
            walk.segment = dr.select(walk.active, spawn_to(hit, walk.light, floor), walk.segment)
            return (walk,)

        # Most shadow rays meet nothing: a test (which stops at any hit and computes no surface)
        # settles them; only the blocked ones walk on through what blocks them.
        segment = spawn_to(si, light, floor)
        blocked = scene.ray_test(segment, active)
        width = dr.width(segment.o)
        start = ShadowWalk(
            segment=full_width(segment, width),
            transmittance=full_width(mi.Spectrum(1.0), width),
            active=full_width(mi.Bool(active) & blocked, width),
            layers=full_width(mi.UInt32(0), width),
            cast=full_width(mi.UInt32(0), width),
            light=full_width(mi.Point3f(light), width),
        )
        (walk,) = dr.while_loop(
            (start,), lambda walk: walk.active, cross_one_surface, labels=("walk",), label="whitted_shadow"
        )
        # The test was the walk's first segment: each shadow ray is counted once.
        return walk.transmittance, walk.cast + one_if(active & negate(blocked))

    # ---- One light's share of the local term ----
    def toward_light(self, scene, si, ray, response, ds, emitted, sampled, active, emitter=None, listen=None):
        """(radiance E S f(l) from the emitter sample ``ds`` / ``emitted``, shadow rays cast).

        f is the material's local response (the brief's Phong formula, or its BSDF's eval();
        times pi in the brief's units for a delta light, whose E is then the light's
        intensity), S the shadow transmittance toward ds.p. ``listen`` (or None) is told the
        light's share: its record, radiance and shadow ray (`whitted.integrators.passengers.Recording`)."""
        effects, brief = self.integrator.effects, self.integrator.units == BRIEF
        response_value, lit = mi.Spectrum(0.0), dr.zeros(mi.Bool, dr.width(active)) if is_jit() else False
        record = {} if listen is not None else None  # what explain shows of this light
        if effects.phong:
            # The brief's Phong formula: kd max(0, n.l) + ks max(0, r.v)^e
            to_viewer = si.to_world(si.wi)
            normal = si.sh_frame.n * dr.select(mi.Frame3f.cos_theta(si.wi) < 0, -1.0, 1.0)
            n_dot_l = dr.dot(normal, ds.d)
            term = response.albedo * n_dot_l
            if record is not None and response.phong:
                record.update(n_dot_l=float(n_dot_l), diffuse=floats(term))
            if effects.specular:
                mirror_l = 2.0 * n_dot_l * normal - ds.d
                r_dot_v = dr.maximum(dr.dot(mirror_l, to_viewer), 0.0)
                specular = response.ks * dr.power(r_dot_v, response.exponent)
                term += specular
                if record is not None and response.phong:
                    record.update(r_dot_v=float(r_dot_v), specular=floats(specular))
            if sampled:  # E = radiance / (pi pdf): the Lambert term kd/pi, as Mitsuba's
                term *= dr.inv_pi
            response_value, lit = term, response.phong & (n_dot_l > 0)
        if effects.evaluated:
            evaluates = active & negate(response.phong) if effects.phong else active
            value = dispatch_to_bsdf(local_eval_of, si, ray, evaluates, ds.d)
            if value is not None:
                if brief and not sampled:
                    value = value * dr.pi
                response_value = dr.select(evaluates, value, response_value)
                lit = dr.select(evaluates, dr.any(value > 0), lit)
                if record is not None and evaluates:
                    record.update(n_dot_l=float(dr.dot(si.sh_frame.n, ds.d)), f=floats(value))
        lit = active & lit
        cast = mi.UInt32(0)
        if effects.shadows:
            visible, cast = self.shadow_transmittance(scene, si, ds.p, lit)
            response_value = response_value * visible
            if record is not None and lit:
                record["shadow"] = floats(visible)
        radiance = dr.select(lit, emitted * response_value, 0.0)
        if record is not None and (active or lit):
            record.update(sampled=bool(sampled), E=floats(emitted), lit=bool(lit))
            shadow_ray = spawn_to(si, ds.p, self.integrator.offset_floor) if (effects.shadows and lit) else None
            listen(emitter, record, radiance, shadow_ray)
        return radiance, cast

    # ---- Delta lights: each one, one shadow ray ----
    def from_delta_lights(self, scene, si, ray, response, active, total: LightSum, listen=None):
        positional_brief = self.integrator.units == BRIEF and self.integrator.falloff == "none"

        def add_one(state: LightSum, response):
            emitter = self.light_at(scene, self.delta_lights, self.delta_indices, state.index)
            ds, emitted = emitter.sample_direction(si, mi.Point2f(0.5), active)
            if positional_brief:  # the brief's light: its intensity at any distance
                positional = mi.has_flag(emitter.flags(), mi.EmitterFlags.DeltaPosition)
                emitted = dr.select(positional, emitted * dr.square(ds.dist), emitted)
            radiance, cast = self.toward_light(
                scene, si, ray, response, ds, emitted, False, active & (ds.pdf > 0), emitter, listen
            )
            state.radiance += radiance
            state.cast += cast
            state.index += 1
            return state, response

        return self.over_lights(
            total, response, self.integrator.effects.delta_lights, add_one, (), "whitted_delta_lights"
        )

    # ---- Sampled lights (area, environment): emitter_samples samples ----
    def from_sampled_lights(self, scene, sampler, si, ray, response, active, total: LightSum, listen=None):
        share = 1.0 / self.integrator.emitter_samples

        def add_one(state: LightSum, response, sampler):
            sample = sampler.next_2d(active)
            if len(self.sampled_indices) == 1:  # the one light: nothing to choose
                index, weight = 0, share
            else:  # one light by its sampling weight, the sample's x reused (as Mitsuba does)
                index, reused, chosen = self.light_choice.sample_reuse_pmf(sample.x, active)
                sample = mi.Point2f(reused, sample.y)
                weight = share / dr.maximum(chosen, 1e-30)
            emitter = self.light_at(scene, self.sampled_lights, self.sampled_indices, index)
            ds, emitted = emitter.sample_direction(si, sample, active)
            radiance, cast = self.toward_light(
                scene, si, ray, response, ds, emitted * weight, True, active & (ds.pdf > 0), emitter, listen
            )
            state.radiance += radiance
            state.cast += cast
            state.index += 1
            return state, response, sampler

        total.index = dr.zeros(mi.UInt32, dr.width(active)) if is_jit() else 0
        return self.over_lights(
            total, response, self.integrator.emitter_samples, add_one, (sampler,), "whitted_sampled_lights"
        )

    def light_at(self, scene, table, indices: list, index):
        """The emitter whose scene index is ``indices[index]``: the emitter itself where there
        is one (a plain call), else an EmitterPtr gathered through ``table`` (a virtual call)."""
        if len(indices) == 1 or not is_jit():
            return scene.emitters()[indices[0 if len(indices) == 1 else int(index)]]
        return dr.gather(mi.EmitterPtr, scene.emitters_dr(), dr.gather(mi.UInt32, table, index))

    def over_lights(self, total: LightSum, response, count: int, add_one, extra: tuple, label: str):
        """``add_one`` for state.index = 0 .. count - 1: a symbolic loop (one copy of its body,
        however many lights), or one plain call where count is 1 (the common case: one light,
        one sample; a loop there costs its overhead for nothing). The material's response is
        loop state too, though the loop only reads it: forward-mode derivatives of what the
        loop reads from outside are lost (Dr.Jit 1.5); ``extra`` (the sampler) is carried as
        loop state."""
        if count == 1:
            return add_one(total, response, *extra)[0]
        state = dr.while_loop(
            (total, response, *extra),
            lambda state, *rest: state.index < count,
            add_one,
            labels=("state", "response", *("extra",) * len(extra)),
            label=label,
        )
        return state[0]

    # ---- The local term: ambient + light from every emitter ----
    def at(self, scene, sampler, si, ray, response, active, listen=None):
        """(ambient term, the local term: ambient + every light's, shadow rays cast) at si."""
        effects = self.integrator.effects
        width = dr.width(active) if is_jit() else 1
        ambient = (
            self.integrator._ambient.of(self.integrator.ambient, si) * response.albedo
            if any(self.integrator.ambient)
            else full_width(mi.Spectrum(0.0), width)
        )  # no ambient (Mitsuba's units): no albedo asked
        total = LightSum(
            index=full_width(mi.UInt32(0), width),
            radiance=mi.Spectrum(ambient),
            cast=full_width(mi.UInt32(0), width),
        )  # (a copy: the sum is added to in place)
        if effects.delta_lights:
            total = self.from_delta_lights(scene, si, ray, response, active, total, listen)
        if effects.sampled_lights:
            total = self.from_sampled_lights(scene, sampler, si, ray, response, active, total, listen)
        return ambient, total.radiance, total.cast
