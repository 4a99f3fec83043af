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
     and glass (keeping its transmission at normal incidence, unbent: specular_transmittance *
     (1 - F0), or (1 - 2 F0 / (1 + F0)) for thindielectric), up to 16 surfaces (a 17th blocks
     the light), so such objects cast dimmer, coloured shadows. "opaque": any surface blocks the
     light (the brief).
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
 * - specialize
   - boolean
   - Compile only the kernel sections the scene calls for (its `Effects`). false compiles every
     section whatever the scene (the same image, a larger kernel): for measuring what
     specialising saves. Dr.Jit itself folds away a section whose switch is a literal the
     materials all answer (a mirror branch where every reflectivity is 0), so what false adds
     is the rest.
   - true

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
from dataclasses import dataclass

import drjit as dr
import mitsuba as mi

from .. import footprint, params
from ..bsdfs.response import WhittedResponse, ask, response_of, shadow_filter_of
from ..effects import effects_of, everything
from ..raykinds import RAY_KINDS, RayKind

MAX_DEPTH = 32  # pending branches are bits of one UInt32 mask, one per depth
MAX_SHADOW_LAYERS = 16  # surfaces a tinted shadow ray may cross before the light counts as blocked
RAY_EPSILON = 8.940696716308594e-05  # Mitsuba's math::RayEpsilon: 1500 float32 epsilons
SHADOW_EPSILON = 10 * RAY_EPSILON     # a shadow segment stops this fraction short of the light
OFFSET_FLOOR = 1e-3                   # of the scene's extent, in the spawned-ray offset
VISIBLE = 0.1  # a branch this heavy or more counts for the footprint rule (its texture shows)


# ---- Masks and counters that read the same in the scalar and the JIT variants -------------------

def is_jit() -> bool:
    return dr.is_jit_v(mi.Float)


def negate(mask):
    """Logical not of a mask (a Python bool in scalar variants, where ~True is -2)."""
    return ~mask if is_jit() else not mask


def one_if(mask):
    """1 where ``mask`` holds, else 0: a per-lane ray counter increment."""
    return dr.select(mask, mi.UInt32(1), mi.UInt32(0))


def full_width(value, width: int):
    """``value`` widened to ``width`` lanes. Every variable of a loop's state must be: one of
    width 1 (a literal, a ray's time) breaks the loop's derivatives (Dr.Jit 1.5)."""
    if not is_jit():
        return value
    if isinstance(value, mi.Ray3f):
        return mi.Ray3f(full_width(value.o, width), full_width(value.d, width),
                        full_width(value.maxt, width), full_width(value.time, width), value.wavelengths)
    zeros = dr.zeros(type(value), width)
    return value | zeros if type(value) is mi.Bool else value + zeros


# ---- Where secondary rays start ------------------------------------------------------------------

def offset_origin(si, direction, floor: float):
    """si.p moved off its surface along the geometric normal, to the side ``direction`` takes.

    The move is RAY_EPSILON * (max|p| + floor), floor = 1e-3 of the scene's extent: in proportion
    to the scene, so that a scene scaled by 1e-3 or 1e4 renders the same image. (Mitsuba's
    spawn_ray moves by RAY_EPSILON * (1 + max|p|): its fixed 1 is 9e-5 world units at any scale,
    a tenth of a 1e-3 sphere's radius: shadows and pass-through go wrong there.)
    """
    p = si.p
    size = dr.maximum(dr.maximum(dr.abs(p.x), dr.abs(p.y)), dr.abs(p.z)) + floor
    move = RAY_EPSILON * size
    return p + si.n * dr.select(dr.dot(si.n, direction) >= 0, move, -move)


def spawn(si, direction, floor: float):
    """The ray leaving si along ``direction`` (see `offset_origin`), with si's time and wavelengths."""
    return mi.Ray3f(offset_origin(si, direction, floor), direction, si.time, si.wavelengths)


def spawn_to(si, target, floor: float):
    """The segment from si to ``target``, stopping just short of it (a shadow ray)."""
    origin = offset_origin(si, target - si.p, floor)
    to_target = target - origin
    distance = dr.norm(to_target)  # a unit direction: intersection tests lose float32 digits on long ones
    return mi.Ray3f(origin, to_target / distance, distance * (1.0 - SHADOW_EPSILON), si.time,
                    si.wavelengths)


# ---- The loop states -----------------------------------------------------------------------------

@dataclass
class Branch:
    """A child branch waiting in a pending slot."""
    ray: mi.Ray3f            # where it goes (origin, direction, time, wavelengths)
    throughput: mi.Color3f   # beta: the product of the branch weights from the camera
    cone: footprint.Cone | None = None  # its footprint (only when footprints are measured)


@dataclass
class TreeWalk:
    """One lane's walk through its tree of branches, depth first (the main loop's state)."""
    ray: mi.Ray3f            # the ray being followed
    throughput: mi.Color3f   # beta of its branch
    depth: mi.UInt32         # depth of the hit it will find (a camera ray's first hit: 1)
    radiance: mi.Color3f     # L gathered so far
    active: mi.Bool          # the lane still has a branch to follow
    pending: list            # Branch per depth 1 .. max_depth - 1: the child kept for later
    pending_mask: mi.UInt32  # bit k: pending[k] holds a child
    rays: list               # mi.UInt32 per RayKind: rays cast so far
    cone: footprint.Cone | None = None  # the followed ray's footprint (when measured)
    rate: mi.Float | None = None        # the largest texture rate its visible hits had


@dataclass
class ShadowWalk:
    """A tinted shadow ray's walk toward its light through see-through surfaces."""
    segment: mi.Ray3f           # the part of the way still to test
    transmittance: mi.Color3f   # what the surfaces crossed so far let through
    active: mi.Bool             # still walking toward the light
    layers: mi.UInt32           # surfaces crossed
    cast: mi.UInt32             # shadow rays cast
    light: mi.Point3f           # where the light is


def keep_pending(walk: TreeWalk, branch: Branch, keep) -> None:
    """Store ``branch`` in the pending slot of the walk's depth, in lanes ``keep``."""
    for k, slot in enumerate(walk.pending):
        here = keep & (walk.depth == k + 1)
        slot.ray = dr.select(here, branch.ray, slot.ray)
        slot.throughput = dr.select(here, branch.throughput, slot.throughput)
        if slot.cone is not None:
            slot.cone = dr.select(here, branch.cone, slot.cone)
    walk.pending_mask = walk.pending_mask | dr.select(keep, mi.UInt32(1) << (walk.depth - 1), 0)


def resume_deepest(walk: TreeWalk, resume) -> None:
    """In lanes ``resume``, follow the deepest pending child instead, and free its slot."""
    deepest = mi.UInt32(0)
    for k, slot in enumerate(walk.pending):  # later (deeper) slots win
        take = resume & (((walk.pending_mask >> k) & 1) != 0)
        walk.ray = dr.select(take, slot.ray, walk.ray)
        walk.throughput = dr.select(take, slot.throughput, walk.throughput)
        if slot.cone is not None:
            walk.cone = dr.select(take, slot.cone, walk.cone)
        walk.depth = dr.select(take, k + 2, walk.depth)
        deepest = dr.select(take, k, deepest)
    walk.pending_mask = dr.select(resume, walk.pending_mask & ~(mi.UInt32(1) << deepest),
                                  walk.pending_mask)


def define():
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
            self.shadows = params.boolean(props, "whitted", "shadows", True)
            self.shadow_mode = params.choice(props, "whitted", "shadow_mode", "tinted", ("tinted", "opaque"))
            self.background = params.colour(props, "whitted", "background", 0.0)
            self.min_weight = params.number(props, "whitted", "min_weight", 0.0, minimum=0.0)
            self.specialize = params.boolean(props, "whitted", "specialize", True)
            params.reject_unknown(props, "whitted")
            self.effects = None
            self._counts = None
            self.offset_floor = 0.0
            self.measure_footprints = False  # set by `whitted.corners` for its first pass

        # ---- Once per render: read the scene, reset the counters (idempotent) ----
        def prepare(self, scene):
            self.effects = effects_of(scene, shadows=self.shadows, shadow_mode=self.shadow_mode)
            if not self.specialize:  # every section compiled in, whatever the scene calls for
                self.effects = everything(self.effects, shadows=self.shadows,
                                          shadow_mode=self.shadow_mode)
            self._counts = dr.zeros(mi.UInt32, len(RayKind)) if is_jit() else [0] * len(RayKind)
            extents = [float(v) for v in scene.bbox().extents()]
            extent = max(extents) if extents and all(math.isfinite(v) for v in extents) else 0.0
            self.offset_floor = OFFSET_FLOOR * max(0.0, extent)
            return self.effects

        def render(self, scene, sensor=0, seed=0, spp=0, develop=True, evaluate=True):
            self.prepare(scene)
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
            values = self._counts.numpy().tolist() if is_jit() else self._counts
            return {kind.key: int(values[kind]) for kind in RayKind}

        # ---- Shadow rays ----
        def shadow_transmittance(self, scene, si, light, active):
            """(transmittance toward the point ``light``, shadow rays cast) for lanes ``active``."""
            floor = self.offset_floor
            if not self.effects.tinted_shadows:
                blocked = scene.ray_test(spawn_to(si, light, floor), active)
                return dr.select(blocked, mi.Color3f(0.0), mi.Color3f(1.0)), one_if(active)

            def cross_one_surface(walk: ShadowWalk):
                hit = scene.ray_intersect(walk.segment, walk.active)
                walk.cast += one_if(walk.active)
                crossing = walk.active & hit.is_valid()
                through = ask(shadow_filter_of, hit, walk.segment, crossing)
                if through is not None:
                    walk.transmittance = dr.select(crossing, walk.transmittance * through,
                                                   walk.transmittance)
                walk.layers += one_if(crossing)
                # A shadow ray crosses up to MAX_SHADOW_LAYERS surfaces; the next one blocks it.
                walk.transmittance = dr.select(crossing & (walk.layers > MAX_SHADOW_LAYERS), 0.0,
                                               walk.transmittance)
                walk.active = crossing & dr.any(walk.transmittance > 0)
                walk.segment = dr.select(walk.active, spawn_to(hit, walk.light, floor), walk.segment)
                return (walk,)

            # Most shadow rays meet nothing: a test (which stops at any hit and computes no surface)
            # settles them; only the blocked ones walk on through what blocks them.
            segment = spawn_to(si, light, floor)
            blocked = scene.ray_test(segment, active)
            width = dr.width(segment.o)
            start = ShadowWalk(segment=full_width(segment, width),
                               transmittance=full_width(mi.Color3f(1.0), width),
                               active=full_width(mi.Bool(active) & blocked, width),
                               layers=full_width(mi.UInt32(0), width),
                               cast=full_width(mi.UInt32(0), width),
                               light=full_width(mi.Point3f(light), width))
            (walk,) = dr.while_loop((start,), lambda walk: walk.active, cross_one_surface,
                                    labels=("walk",), label="whitted_shadow")
            # The test was the walk's first segment: each shadow ray is counted once.
            return walk.transmittance, walk.cast + one_if(active & negate(blocked))

        # ---- Direct light: ambient + point lights, each behind its shadow ray ----
        def direct_light(self, scene, si, response, active):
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
            transmits = fx.refraction or fx.passthrough
            two_children = fx.reflection and transmits  # only then is a child ever kept pending
            floor = self.offset_floor
            # The footprint rule's measure (`whitted.footprint`), on camera rays with differentials
            measuring = self.measure_footprints and fx.textures and isinstance(ray, mi.RayDifferential3f)

            def one_hit(walk: TreeWalk):
                if measuring:  # the shading normal's derivatives give the surface's curvature
                    si = scene.ray_intersect(walk.ray, mi.RayFlags.All | mi.RayFlags.dNSdUV, False,
                                             walk.active)
                else:
                    si = scene.ray_intersect(walk.ray, walk.active)
                hit = walk.active & si.is_valid()

                # ---- Rays that leave the scene ----
                walk.radiance += dr.select(walk.active & negate(hit),
                                           walk.throughput * mi.Color3f(self.background), 0.0)

                # ---- Ask the material (one virtual call) ----
                response = ask(response_of, si, walk.ray, hit)
                if response is None:  # scalar variant, a miss
                    response = WhittedResponse.none(si)

                # ---- Direct light ----
                if fx.local:
                    shaded = hit & response.shaded
                    local, shadow_rays = self.direct_light(scene, si, response, shaded)
                    walk.radiance += dr.select(shaded, walk.throughput * local, 0.0)
                    walk.rays[RayKind.SHADOW] += shadow_rays

                # ---- The footprint rule: how many texture cells this pixel covers here ----
                mirror_cone = through_cone = None
                if measuring:
                    reach, width_here = footprint.on_surface(walk.cone, si)
                    visible = hit & (dr.max(walk.throughput) >= VISIBLE)
                    walk.rate = dr.maximum(walk.rate, ask(footprint.bsdf_rate, si, walk.ray, visible, reach))
                    mirror_cone = footprint.bent(width_here, walk.cone.spread, si, True)
                    through_cone = footprint.bent(width_here, walk.cone.spread, si, response.refracts)

                # ---- Children: the mirror and the transmitted branch ----
                deeper = hit & (walk.depth < self.max_depth)
                reflected = dr.zeros(mi.Bool, dr.width(hit)) if is_jit() else False
                transmitted = reflected
                if fx.reflection:
                    mirror = Branch(spawn(si, response.reflect_dir, floor),
                                    walk.throughput * response.reflect_weight, mirror_cone)
                    reflected = deeper & dr.any(mirror.throughput > self.min_weight)
                    walk.rays[RayKind.REFLECTED] += one_if(reflected)
                if transmits:
                    through = Branch(spawn(si, response.transmit_dir, floor),
                                     walk.throughput * response.transmit_weight, through_cone)
                    transmitted = deeper & dr.any(through.throughput > self.min_weight)
                    walk.rays[RayKind.REFRACTED] += one_if(transmitted & response.refracts)
                    walk.rays[RayKind.PASSTHROUGH] += one_if(transmitted & negate(response.refracts))

                # ---- Follow the transmitted child; keep the mirror child pending if both ----
                if two_children:
                    keep_pending(walk, mirror, reflected & transmitted)
                if transmits:
                    walk.ray = dr.select(transmitted, through.ray, walk.ray)
                    walk.throughput = dr.select(transmitted, through.throughput, walk.throughput)
                    if measuring:
                        walk.cone = dr.select(transmitted, through.cone, walk.cone)
                if fx.reflection:
                    follow = reflected & negate(transmitted)
                    walk.ray = dr.select(follow, mirror.ray, walk.ray)
                    walk.throughput = dr.select(follow, mirror.throughput, walk.throughput)
                    if measuring:
                        walk.cone = dr.select(follow, mirror.cone, walk.cone)
                going_on = reflected | transmitted
                walk.depth = dr.select(going_on, walk.depth + 1, walk.depth)

                # ---- A branch ended: resume the deepest pending child ----
                if two_children:
                    resume = walk.active & negate(going_on) & (walk.pending_mask != 0)
                    resume_deepest(walk, resume)
                    going_on |= resume
                walk.active = going_on
                return (walk,)

            width = dr.width(ray.d.x) if is_jit() else 1
            slots = self.max_depth - 1 if two_children else 0  # children kept at depths 1 .. max_depth - 1
            cone = None
            if measuring:  # a pinhole's cone: width 0, the angle to the next pixel's ray
                spread = dr.maximum(dr.norm(ray.d_x - ray.d), dr.norm(ray.d_y - ray.d))
                cone = footprint.Cone(full_width(mi.Float(0.0), width), full_width(spread, width))
            empty = Branch(full_width(dr.zeros(mi.Ray3f), width), full_width(mi.Color3f(0.0), width),
                           footprint.Cone(cone.width, cone.spread) if measuring else None)
            rays = [full_width(mi.UInt32(0), width) for _ in RayKind]
            rays[RayKind.CAMERA] = full_width(one_if(mi.Bool(active)), width)
            start = TreeWalk(ray=full_width(mi.Ray3f(ray), width),
                             throughput=full_width(mi.Color3f(1.0), width),
                             depth=full_width(mi.UInt32(1), width),
                             radiance=full_width(mi.Color3f(0.0), width),
                             active=full_width(mi.Bool(active), width),
                             pending=[Branch(empty.ray, empty.throughput, empty.cone) for _ in range(slots)],
                             pending_mask=full_width(mi.UInt32(0), width),
                             rays=rays, cone=cone,
                             rate=full_width(mi.Float(0.0), width) if measuring else None)
            (walk,) = dr.while_loop((start,), lambda walk: walk.active, one_hit,
                                    labels=("walk",), label="whitted")

            # ---- Ray statistics (per-lane counters summed once) ----
            for kind in RayKind:
                if is_jit():
                    dr.scatter_reduce(dr.ReduceOp.Add, self._counts, walk.rays[kind], mi.UInt32(int(kind)))
                else:
                    self._counts[kind] += int(walk.rays[kind])
            return walk.radiance, mi.Bool(True), [walk.rate] if measuring else []

        def aov_names(self):
            return []

        def traverse(self, callback):
            """Nothing to expose: the Whitted parameters are not differentiable scene data."""

        def to_string(self):
            return (f"Whitted[max_depth={self.max_depth}, ambient={list(self.ambient)}, "
                    f"falloff={self.falloff}, shadows={self.shadows}, shadow_mode={self.shadow_mode}, "
                    f"background={list(self.background)}, min_weight={self.min_weight}]")

    return Whitted
