"""
Whitted-style ray tracer (:monosp:`whitted`)
--------------------------------------------

.. list-table::
 * - Parameter
   - Type
   - Description
   - Default
 * - max_depth
   - integer
   - Surface interactions along any branch, the camera ray's first hit counting 1 (1 to 32):
     1 shades the first hit only, 2 adds one bounce of mirror / refraction / pass-through, ...
   - 6
 * - ambient
   - rgb
   - Ambient light; a hit adds ambient * kd, never shadowed.
   - 0.2
 * - falloff
   - string
   - "none": a point light gives its intensity I at any distance (the brief); "inverse_square":
     I / d^2 (physically based).
   - "none"
 * - shadows
   - boolean
   - Trace shadow rays toward each light (false: every light is always visible).
   - true
 * - shadow_mode
   - string
   - "tinted": a shadow ray goes on through pass-through surfaces (keeping their transmittance)
     and glass (keeping specular_transmittance * (1 - F0), unbent), up to 16 layers, so such
     objects cast dimmer, coloured shadows. "opaque": any surface blocks the light (the brief).
   - "tinted"
 * - background
   - rgb
   - Radiance of rays that leave the scene.
   - 0
 * - min_weight
   - float
   - A branch whose weight is at most this in every channel is not traced (0: every non-zero
     branch is).
   - 0

Whitted's recursive ray tracer (1980), as in a graphics course: at every hit, the local Phong
response to each point light (with a hard shadow ray), plus perfect-mirror, refracted and
pass-through branches, each traced on recursively up to ``max_depth``. There is no indirect
diffuse light, no area light, no glossy lobe: only these deterministic branches. Materials are
asked, not read: one virtual call per hit returns their Whitted response
(`whitted.bsdfs.response`): ``phong`` and ``passthrough``, and Mitsuba's ``diffuse``,
``conductor``, ``dielectric``, ``thindielectric`` and ``twosided``. Anything else, or a light
other than ``point``, is refused when the scene is loaded through `whitted.loading`.

Per hit (n: the normal turned toward the viewer, l: toward the light, v: toward the viewer,
r = 2 (n.l) n - l, E: the light's intensity after ``falloff``, S: shadow transmittance)::

    L = ambient * kd + sum_lights S * E * (kd max(0, n.l) + ks max(0, r.v)^exponent)
        + reflect_weight * L(mirror ray) + transmit_weight * L(transmitted ray)

Glass (dielectric) has no local term; its weights are the Fresnel split F / (1 - F) (F = 1 at
total internal reflection), with no eta^2 radiance factor. Before rendering, the integrator reads
the scene into an `Effects` record and traces only the kernel sections that record names.
Rays are counted by kind (camera, shadow, reflected, refracted, pass-through): `ray_counts`.
Secondary rays start off the surface by 8.9e-5 * (max|p| + 1e-3 * the scene's extent) along the
normal: in proportion to the scene, so that its size does not change the image.

The tree of branches is traced depth first inside one loop: a lane follows one child and keeps
its other child (a hit has at most two: mirror and transmitted) in a pending slot for that depth;
when a branch ends, the deepest pending child is resumed. The slots are fixed loop variables, one
per depth, plus a bitmask of those in use.

It is differentiable in forward mode, as Mitsuba's integrators are used: enable the gradient of
a scene parameter (``mi.traverse``), render with ``mi.render(scene, params)``, then
``dr.forward(params[key])`` and ``dr.grad(image)`` is the image's derivative (its render is
deterministic: the derivative is exact, not an estimate). Reverse mode (``dr.backward``) is not:
Dr.Jit 1.5 differentiates a symbolic loop in reverse only when given a bound on its iterations,
and with one (2^max_depth here) it generates invalid LLVM code for this loop; use ``prb`` for
reverse-mode gradients (our BSDFs and textures are differentiable there).

.. code-block:: xml

    <integrator type="whitted">
        <integer name="max_depth" value="6"/>
        <rgb name="ambient" value="0.2"/>
        <string name="shadow_mode" value="tinted"/>
    </integrator>
"""

import math

import drjit as dr
import mitsuba as mi

from .. import params
from ..bsdfs.response import WhittedResponse, response_of, shadow_filter_of
from ..effects import effects_of

RAY_KINDS = ("camera", "shadow", "reflected", "refracted", "passthrough")
MAX_DEPTH = 32  # pending branches are bits of one UInt32 mask, one per depth
MAX_SHADOW_LAYERS = 16  # surfaces a tinted shadow ray may cross before the light counts as blocked
RAY_EPSILON = 8.940696716308594e-05  # Mitsuba's math::RayEpsilon: 1500 float32 epsilons
SHADOW_EPSILON = 10 * RAY_EPSILON     # a shadow segment stops this fraction short of the light
OFFSET_FLOOR = 1e-3                   # of the scene's extent, in the spawned-ray offset


def define():
    jit = dr.is_jit_v(mi.Float)

    def ask(function, si, ray, active):
        """One virtual call of ``function(bsdf, si, active)`` over the BSDFs hit by ``ray``."""
        if jit:
            return dr.dispatch(si.bsdf(ray), function, si, active)
        if not active:  # scalar: no BSDF behind a miss (si.bsdf() would crash)
            return None
        return function(si.bsdf(ray), si, active)

    def negate(mask):
        """Logical not of a mask (a Python bool in scalar variants, where ~True is -2)."""
        return ~mask if jit else not mask

    def full_width(value, width):
        """``value`` widened to ``width`` lanes. Every variable of a loop's state must be: one
        of width 1 (a literal, a ray's time) breaks the loop's derivatives (Dr.Jit 1.5)."""
        if not jit:
            return value
        zeros = dr.zeros(type(value), width)
        return value | zeros if type(value) is mi.Bool else value + zeros

    def one_if(mask):
        """1 where ``mask`` holds, else 0: a per-lane ray counter increment."""
        return dr.select(mask, mi.UInt32(1), mi.UInt32(0))

    def leave(si, direction, floor):
        """si.p moved off its surface along the geometric normal, to the side ``direction`` takes.

        The move is RAY_EPSILON * (max|p| + floor), floor = 1e-3 of the scene's extent: in
        proportion to the scene, so that a scene scaled by 1e-3 or 1e4 renders the same image.
        (Mitsuba's spawn_ray moves by RAY_EPSILON * (1 + max|p|): its fixed 1 is 9e-5 world units
        at any scale, a tenth of a 1e-3 sphere's radius: shadows and pass-through go wrong there.)
        """
        p = si.p
        size = dr.maximum(dr.maximum(dr.abs(p.x), dr.abs(p.y)), dr.abs(p.z)) + floor
        move = RAY_EPSILON * size
        return p + si.n * dr.select(dr.dot(si.n, direction) >= 0, move, -move)

    def spawn(si, direction, floor):
        """The ray leaving si along ``direction`` (see `leave`)."""
        return mi.Ray3f(leave(si, direction, floor), direction, si.time, si.wavelengths)

    def spawn_to(si, target, floor):
        """The segment from si to ``target``, stopping just short of it (a shadow ray)."""
        origin = leave(si, target - si.p, floor)
        to_target = target - origin
        distance = dr.norm(to_target)  # a unit direction: intersection tests lose float32
        return mi.Ray3f(origin, to_target / distance, distance * (1.0 - SHADOW_EPSILON),  # digits
                        si.time, si.wavelengths)                                         # on long ones

    class Whitted(mi.SamplingIntegrator):
        __doc__ = __doc__

        def __init__(self, props):
            super().__init__(props)
            self.max_depth = int(params.number(props, "whitted", "max_depth", 6, minimum=1,
                                               maximum=MAX_DEPTH))
            if "max_depth" in props and props.get("max_depth") != self.max_depth:
                params.fail("whitted", "max_depth", "must be an integer")
            self.ambient = params.colour(props, "whitted", "ambient", 0.2)
            self.falloff = params.choice(props, "whitted", "falloff", "none", ("none", "inverse_square"))
            self.shadows = bool(props.get("shadows", True)) if "shadows" in props else True
            self.shadow_mode = params.choice(props, "whitted", "shadow_mode", "tinted", ("tinted", "opaque"))
            self.background = params.colour(props, "whitted", "background", 0.0)
            self.min_weight = params.number(props, "whitted", "min_weight", 0.0, minimum=0.0)
            params.reject_unknown(props, "whitted")
            self.effects = None
            self._counts = None
            self.offset_floor = 0.0

        # ---- Once per render: read the scene, reset the counters (idempotent) ----
        def prepare(self, scene, sensor=0, spp=0):
            if isinstance(sensor, int):
                sensor = scene.sensors()[sensor]
            samples = spp or sensor.sampler().sample_count()
            self.effects = effects_of(scene, shadows=self.shadows, shadow_mode=self.shadow_mode,
                                      spp=samples)
            self._counts = dr.zeros(mi.UInt32, len(RAY_KINDS)) if jit else [0] * len(RAY_KINDS)
            extents = [float(v) for v in scene.bbox().extents()]
            extent = max(extents) if extents and all(math.isfinite(v) for v in extents) else 0.0
            self.offset_floor = OFFSET_FLOOR * max(0.0, extent)
            return self.effects

        def render(self, scene, sensor=0, seed=0, spp=0, develop=True, evaluate=True):
            self.prepare(scene, sensor, spp)
            return super().render(scene, sensor, seed, spp, develop, evaluate)

        def render_forward(self, scene, params, sensor=0, seed=0, spp=0):
            """The image's derivative along the gradients set on ``params`` (forward mode)."""
            with dr.resume_grad():
                image = self.render(scene, sensor, seed, spp, True, False)
                return dr.forward_to(image)

        def render_backward(self, scene, params, grad_in, sensor=0, seed=0, spp=0):
            raise NotImplementedError(
                "the whitted integrator is differentiable in forward mode only (dr.forward); "
                "for reverse mode render with prb")

        def ray_counts(self) -> dict:
            """Rays cast by kind during the last render."""
            if self._counts is None:
                return {kind: 0 for kind in RAY_KINDS}
            values = self._counts.numpy().tolist() if jit else self._counts
            return {kind: int(value) for kind, value in zip(RAY_KINDS, values)}

        # ---- Shadow rays ----
        def shadow_transmittance(self, scene, si, light_pos, active):
            """(transmittance toward light_pos, shadow rays cast) for lanes ``active``."""
            floor = self.offset_floor
            if not self.effects.tinted_shadows:
                blocked = scene.ray_test(spawn_to(si, light_pos, floor), active)
                return dr.select(blocked, mi.Color3f(0.0), mi.Color3f(1.0)), one_if(active)

            def cond(ray, transmittance, alive, layers, cast):
                return alive

            def body(ray, transmittance, alive, layers, cast):
                hit_si = scene.ray_intersect(ray, alive)
                cast += one_if(alive)
                crossing = alive & hit_si.is_valid()
                through = ask(shadow_filter_of, hit_si, ray, crossing)
                if through is not None:
                    transmittance = dr.select(crossing, transmittance * through, transmittance)
                layers += one_if(crossing)
                # Past MAX_SHADOW_LAYERS surfaces the light counts as blocked.
                transmittance = dr.select(crossing & (layers >= MAX_SHADOW_LAYERS), 0.0, transmittance)
                alive = crossing & dr.any(transmittance > 0)
                ray = dr.select(alive, spawn_to(hit_si, light_pos, floor), ray)
                return ray, transmittance, alive, layers, cast

            segment = spawn_to(si, light_pos, floor)
            width = dr.width(segment.o)
            segment.time = full_width(segment.time, width)
            state = (segment,                              # shadow segment still to test
                     full_width(mi.Color3f(1.0), width),   # what the crossed surfaces let through
                     full_width(mi.Bool(active), width),   # still walking toward the light
                     full_width(mi.UInt32(0), width),      # surfaces crossed
                     full_width(mi.UInt32(0), width))      # shadow rays cast
            _, transmittance, _, _, cast = dr.while_loop(
                state, cond, body, labels=("ray", "transmittance", "alive", "layers", "cast"),
                label="whitted_shadow")
            return transmittance, cast

        # ---- Local shading: ambient + point lights ----
        def local_light(self, scene, si, response, active):
            """(radiance of the local Phong term, shadow rays cast)."""
            fx = self.effects
            to_viewer = si.to_world(si.wi)
            normal = si.sh_frame.n * dr.select(mi.Frame3f.cos_theta(si.wi) < 0, -1.0, 1.0)
            radiance = mi.Color3f(self.ambient) * response.kd
            cast = mi.UInt32(0)
            for emitter in scene.emitters():
                ds, emitted = emitter.sample_direction(si, mi.Point2f(0.5), active)
                # Point lights give I / d^2; "none" is the brief's light without falloff.
                intensity = emitted * dr.square(ds.dist) if self.falloff == "none" else emitted
                n_dot_l = dr.dot(normal, ds.d)
                lit = active & (n_dot_l > 0)
                term = response.kd * n_dot_l
                if fx.specular:
                    mirror_l = 2.0 * n_dot_l * normal - ds.d
                    r_dot_v = dr.maximum(dr.dot(mirror_l, to_viewer), 0.0)
                    term += response.ks * dr.power(r_dot_v, response.exponent)
                if fx.shadows:
                    visible, shadow_rays = self.shadow_transmittance(scene, si, ds.p, lit)
                    term *= visible
                    cast += shadow_rays
                radiance += dr.select(lit, intensity * term, 0.0)
            return radiance, cast

        # ---- The Whitted tree, depth first in one loop ----
        def sample(self, scene, sampler, ray, medium=None, active=True):
            fx = self.effects if self.effects is not None else self.prepare(scene)
            slots = self.max_depth - 1  # pending children spawned at depths 1 .. max_depth - 1
            spawn_transmitted = fx.refraction or fx.passthrough

            def cond(ray, weight, depth, radiance, alive, pending, pending_mask, counts):
                return alive

            def body(ray, weight, depth, radiance, alive, pending, pending_mask, counts):
                si = scene.ray_intersect(ray, alive)
                hit = alive & si.is_valid()

                # ---- Rays that leave the scene ----
                radiance += dr.select(alive & negate(hit), weight * mi.Color3f(self.background), 0.0)

                # ---- Ask the material (one virtual call) ----
                response = ask(response_of, si, ray, hit)
                if response is None:  # scalar variant, a miss
                    response = WhittedResponse.none(si)

                # ---- Local shading ----
                if fx.local:
                    shaded = hit & response.shaded
                    local, shadow_rays = self.local_light(scene, si, response, shaded)
                    radiance += dr.select(shaded, weight * local, 0.0)
                    counts[1] += shadow_rays

                # ---- Children: mirror and transmitted branches ----
                deeper = hit & (depth < self.max_depth)
                reflected = dr.zeros(mi.Bool, dr.width(hit)) if jit else False
                transmitted = reflected
                if fx.reflection:
                    reflect_weight = weight * response.reflect_weight
                    reflected = deeper & dr.any(reflect_weight > self.min_weight)
                    reflect_ray = spawn(si, response.reflect_dir, self.offset_floor)
                    counts[2] += one_if(reflected)
                if spawn_transmitted:
                    transmit_weight = weight * response.transmit_weight
                    transmitted = deeper & dr.any(transmit_weight > self.min_weight)
                    transmit_ray = spawn(si, response.transmit_dir, self.offset_floor)
                    counts[3] += one_if(transmitted & response.refracts)
                    counts[4] += one_if(transmitted & negate(response.refracts))

                # Follow the transmitted child; keep the mirror child pending if there are both.
                if fx.reflection and spawn_transmitted:
                    keep = reflected & transmitted
                    for k in range(slots):
                        here = keep & (depth == k + 1)
                        pending[k] = dr.select(here, (reflect_ray.o, reflect_ray.d, reflect_weight),
                                               pending[k])
                    pending_mask = pending_mask | dr.select(keep, mi.UInt32(1) << (depth - 1), 0)
                if spawn_transmitted:
                    ray = dr.select(transmitted, transmit_ray, ray)
                    weight = dr.select(transmitted, transmit_weight, weight)
                if fx.reflection:
                    follow = reflected & negate(transmitted)
                    ray = dr.select(follow, reflect_ray, ray)
                    weight = dr.select(follow, reflect_weight, weight)
                going_on = reflected | transmitted
                depth = dr.select(going_on, depth + 1, depth)

                # ---- A branch ended: resume the deepest pending child ----
                if fx.reflection and spawn_transmitted:
                    resume = alive & negate(going_on) & (pending_mask != 0)
                    top = mi.UInt32(0)
                    for k in range(slots):  # later (deeper) slots win
                        take = resume & (((pending_mask >> k) & 1) != 0)
                        origin, direction, branch_weight = pending[k]
                        ray = dr.select(take, mi.Ray3f(origin, direction), ray)
                        weight = dr.select(take, branch_weight, weight)
                        depth = dr.select(take, k + 2, depth)
                        top = dr.select(take, k, top)
                    pending_mask = dr.select(resume, pending_mask & ~(mi.UInt32(1) << top), pending_mask)
                    going_on |= resume
                alive = going_on
                return ray, weight, depth, radiance, alive, pending, pending_mask, counts

            zero3 = mi.Vector3f(0.0)
            state = (
                mi.Ray3f(ray),                                   # the ray being followed
                mi.Color3f(1.0),                                 # its weight from the camera
                mi.UInt32(1),                                    # depth of the hit it will find
                mi.Color3f(0.0),                                 # radiance gathered so far
                mi.Bool(active),                                 # the lane still has work
                [(mi.Point3f(zero3), zero3, mi.Color3f(0.0))     # pending child per depth:
                 for _ in range(slots)],                         #   origin, direction, weight
                mi.UInt32(0),                                    # bit k: pending slot k in use
                [mi.UInt32(0) for _ in RAY_KINDS],               # rays cast, by kind
            )
            camera_rays = one_if(mi.Bool(active))
            if jit:  # widen a literal mask to one counter per lane
                camera_rays = dr.zeros(mi.UInt32, dr.width(ray.d.x)) + camera_rays
            state[7][0] = camera_rays
            result = dr.while_loop(state, cond, body, label="whitted",
                                   labels=("ray", "weight", "depth", "radiance", "alive",
                                           "pending", "pending_mask", "counts"))
            radiance, counts = result[3], result[7]

            # ---- Ray statistics (per-lane counters summed once) ----
            if jit:
                for kind, count in enumerate(counts):
                    dr.scatter_reduce(dr.ReduceOp.Add, self._counts, count, mi.UInt32(kind))
            else:
                for kind, count in enumerate(counts):
                    self._counts[kind] += int(count)
            return radiance, mi.Bool(True), []

        def aov_names(self):
            return []

        def traverse(self, callback):
            """Nothing to expose: the Whitted parameters are not differentiable scene data."""

        def to_string(self):
            return (f"Whitted[max_depth={self.max_depth}, ambient={list(self.ambient)}, "
                    f"falloff={self.falloff}, shadows={self.shadows}, shadow_mode={self.shadow_mode}, "
                    f"background={list(self.background)}, min_weight={self.min_weight}]")

    return Whitted
