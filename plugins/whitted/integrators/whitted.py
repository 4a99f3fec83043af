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
 * - units
   - string
   - "brief": the brief's model of light (see below). "mitsuba": Mitsuba's radiometry, every
     emitter and every BSDF as Mitsuba defines them.
   - "brief"
 * - emitter_samples
   - integer
   - Samples of the lights that are sampled (area, constant, envmap) at every hit, as in
     Mitsuba's ``direct``: their soft shadows converge with spp x emitter_samples. Delta lights
     (point, spot, directional) take one shadow ray each, always.
   - 1
 * - ambient
   - rgb
   - Ambient light; a hit adds ambient * its albedo, never shadowed.
   - 0.2 ("brief"), 0 ("mitsuba")
 * - falloff
   - string
   - "brief" units only. "none": a point or spot light gives its intensity I at any distance
     (the brief); "inverse_square": I / d^2.
   - "none"
 * - shadows
   - boolean
   - Trace shadow rays toward each light (false: every light is always visible).
   - true
 * - shadow_mode
   - string
   - "tinted": a shadow ray goes on through what a light passes through, up to 16 surfaces (a
     17th blocks the light), so such objects cast dimmer, coloured shadows: in "brief" units
     pass-through surfaces (their transmittance) and glass (its transmission at normal
     incidence, unbent); in "mitsuba" units only null lobes (``eval_null_transmission``: mask,
     passthrough, thindielectric, as ``volpath`` sees them; glass blocks, as no shadow ray of a
     Mitsuba integrator bends). "opaque": any surface blocks the light (the brief).
   - "tinted"
 * - hide_emitters
   - boolean
   - Camera rays do not see emitters directly (as in ``path`` and ``direct``).
   - false
 * - background
   - rgb
   - Radiance of rays that leave the scene, added to the environment emitter's if there is one.
   - 0
 * - min_weight
   - float
   - A branch whose weight is at most this in every channel is not traced (0: every non-zero
     branch is).
   - 0
 * - layers
   - boolean
   - Also return the image split by effect, as AOVs (`aov_names`): one RGB layer per effect the
     scene has -- ``emitted`` (emitters and background seen by camera rays), ``ambient`` and
     ``direct`` (the first hit's local term), ``reflection``, ``refraction``, ``passthrough``
     (what reached the pixel through a path whose first branch is of that kind). They sum to
     the image. Only the layers the scene calls for are kept, and with false nothing is.
   - false
 * - specialize
   - boolean
   - Compile only the kernel sections the scene calls for (its `Effects`). false compiles every
     section whatever the scene (the same image, a larger kernel): for measuring what
     specialising saves.
   - true

Whitted's recursive ray tracer (1980), for any Mitsuba scene: at every hit, the local term of
its BSDF toward every light, each behind a shadow ray, plus the branches of its delta lobes --
perfect mirror, refraction, straight on -- each traced on recursively up to ``max_depth``. Only
those paths: there is no indirect diffuse or glossy light (a rough dielectric, for one, has a
local term and no branch: Whitted follows no glossy direction), which is what ``path`` adds.

- Lights, through Mitsuba's emitter interface: a delta light (``point``, ``spot``,
  ``directional``, ``projector``) gives one deterministic shadow ray a hit; the others
  (``area`` on any shape, ``constant``, ``envmap``) are sampled, ``emitter_samples`` times a
  hit, one of them chosen by its sampling weight (Cook's distributed ray tracing, 1984: soft
  shadows that converge with spp). A ray that hits an emitting shape sees its radiance; a ray
  that leaves the scene sees the environment's (the lamp in the mirror, the sky through glass).
- Materials are asked, not read: one virtual call per hit returns their Whitted response
  (`whitted.bsdfs.response`), and the local term toward a light is the BSDF's own ``eval()``
  (or, for ours in the brief's units, the brief's Phong formula).

Per hit (n: the normal turned toward the viewer, l: toward the light, v: toward the viewer,
r = 2 (n.l) n - l, S: shadow transmittance, L_e: radiance of an emitter seen)::

    L = L_e + ambient * albedo + sum_lights S * E * f(l)
        + reflect_weight * L(mirror ray) + refract_weight * L(refracted ray)
        + pass_weight * L(the ray straight on)

**The brief's units** (``units`` "brief"): for our ``phong``, f(l) = kd max(0, n.l) +
ks max(0, r.v)^exponent; for any other BSDF f(l) = pi * eval(l) (so a ``diffuse`` gives
kd n.l). A delta light gives E = its intensity at any distance (``falloff`` "none"; its
``intensity`` over d^2 with "inverse_square"; a ``directional`` its ``irradiance``): the
brief's and OpenGL's lights. The lights a 1980 tracer did not have (area, constant, envmap) and
every emitter seen are Mitsuba's: E = radiance / (pi pdf), so a Mitsuba BSDF under them gives
exactly what Mitsuba's ``direct`` does. Glass has no local term; its branches are the Fresnel
split F / (1 - F) (F = 1 at total internal reflection), with no eta^2 radiance factor.

**Mitsuba's units** (``units`` "mitsuba"): f(l) E is Mitsuba's BSDF eval() times the emitter's
sampled radiance for every BSDF, ours included, and every branch weight is its BSDF's in
Radiance mode. Then, with ambient 0 (its default there), this integrator is exactly the part of
the path space that ``path`` samples which Whitted's paths span: ``path - whitted`` is the light
Whitted leaves out (indirect light, caustics). Depths: ``path`` at max_depth D + 1 holds every
path of ``whitted`` at D (both count the hit that sees an emitter, but ``path`` samples lights
at hits 1 .. D only); at max_depth 1 and shadow_mode "opaque", ``whitted`` equals ``direct``
with emitter sampling only (``bsdf_samples`` 0; with delta lights ``emitter_samples`` 1, as
Mitsuba 3.9's ``direct`` adds a delta light once per emitter sample).

Before rendering, the integrator reads the scene into an `Effects` record and traces only the
kernel sections that record names (delta lights, sampled lights, emitters hit, the environment,
the Phong and the eval() local term, each kind of branch, tinted shadows). Participating media,
polarised variants and emitters no ray can meet (``directionalarea``) are refused in one line
(`whitted.integrators.effects.Refusal`, a RuntimeError, its way out in the caller's words). From Python,
``integrator.prepare(scene)`` (which every render calls) raises it as it is; inside
``mi.render`` a JIT variant's Dr.Jit raises its own RuntimeError ("drjit.custom(...): error
while performing a custom differentiable operation") with the refusal as its ``__cause__``,
whatever the integrator raises; a scalar variant's ``mi.render`` raises the refusal itself.

**Variants**: every one Mitsuba ships but the polarised ones. In a spectral variant each camera
ray carries the wavelengths Mitsuba's SamplingIntegrator samples for it and the film develops
RGB; ``ambient`` and ``background`` are light, upsampled as Mitsuba's ``d65`` does an emitter's
<rgb> (grey light develops to grey), and our materials' colours are upsampled as Mitsuba's
``srgb`` texture does an <rgb> reflectance. A mono variant renders luminance. (Unjittered
samplers give every pixel the same wavelengths: below 64 spp the colours shift, and `prepare`
warns once.)
Rays are counted by kind (camera, shadow, reflected, refracted, passthrough): `ray_counts`.
In a scalar variant the walk can be written down: give the integrator a recorder
(``integrator.recorder = whitted.integrators.recording.RayTree()``) and each camera ray's tree
-- every ray, what it hit, the terms it added and their contributions -- is recorded as it is
traced (``whitted explain``).
Secondary rays start off the surface by 8.9e-5 * (max|p| + 1e-3 * the scene's extent) along the
normal: in proportion to the scene, so that its size does not change the image.

The tree of branches is traced depth first inside one loop: a lane follows one child and keeps
the others (a hit has at most three) on a stack of pending branches; when a branch ends, the
last child kept is resumed. The stack holds what the deepest walk can keep: (branches one
surface spawns - 1) x (max_depth - 1) entries, fixed loop variables.

It is differentiable in forward mode, as Mitsuba's integrators are used: enable the gradient of
a scene parameter (``mi.traverse``), render with ``mi.render(scene, params)``, then
``dr.forward(params[key])`` and ``dr.grad(image)`` is the image's derivative (with delta lights
only its render is deterministic: the derivative is exact, not an estimate). Reverse mode
(``dr.backward``) is not: Dr.Jit 1.5 differentiates a symbolic loop in reverse only when given
a bound on its iterations, and with one it generates invalid LLVM code for this loop; use
``prb`` for reverse-mode gradients (our BSDFs and textures are differentiable there).

.. code-block:: xml

    <integrator type="whitted">
        <integer name="max_depth" value="6"/>
        <rgb name="ambient" value="0.2"/>
        <string name="shadow_mode" value="tinted"/>
    </integrator>

    <integrator type="whitted">   <!-- any Mitsuba scene, in Mitsuba's radiometry -->
        <string name="units" value="mitsuba"/>
        <integer name="emitter_samples" value="4"/>
    </integrator>
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass

import drjit as dr
import mitsuba as mi

from ..bsdfs.response import (
    BRIEF,
    MITSUBA,
    WhittedResponse,
    dispatch_to_bsdf,
    local_eval_of,
    response_of,
    shadow_filter_of,
)
from ..interrupts import moment, python_sigint_handler_back
from ..layers import LAYERS
from ..plugin import footprint, params
from ..raykinds import RAY_KINDS, RayKind
from ..scene.integrator_parameters import PARAMETERS, Parameter
from .effects import DELTA_LIGHT, effects_of, everything, fixed_wavelengths_warning
from .recording import floats

MAX_SHADOW_LAYERS = 16  # surfaces a tinted shadow ray may cross before the light counts as blocked
RAY_EPSILON = 8.940696716308594e-05  # Mitsuba's math::RayEpsilon: 1500 float32 epsilons
SHADOW_EPSILON = 10 * RAY_EPSILON  # a shadow segment stops this fraction short of the light
OFFSET_FLOOR = 1e-3  # of the scene's extent, in the spawned-ray offset
VISIBLE = 0.1  # a branch this heavy or more counts for the footprint rule (its texture shows)

# The layers of the image split by effect (parameter ``layers``), indices into LAYERS
EMITTED, AMBIENT, DIRECT, REFLECTION, REFRACTION, PASSTHROUGH_LAYER = range(len(LAYERS))
LAYER_OF_BRANCH = {RayKind.REFLECTED: REFLECTION, RayKind.REFRACTED: REFRACTION, RayKind.PASSTHROUGH: PASSTHROUGH_LAYER}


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
    if isinstance(value, mi.Ray3f):  # (wavelengths: none in the rgb and mono variants)
        wavelengths = full_width(value.wavelengths, width) if mi.is_spectral else value.wavelengths
        return mi.Ray3f(
            full_width(value.o, width),
            full_width(value.d, width),
            full_width(value.maxt, width),
            full_width(value.time, width),
            wavelengths,
        )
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
    return mi.Ray3f(origin, to_target / distance, distance * (1.0 - SHADOW_EPSILON), si.time, si.wavelengths)


# ---- The loop states -----------------------------------------------------------------------------


@dataclass
class Branch:
    """A child branch: where it goes and what it carries."""

    ray: mi.Ray3f  # where it goes (origin, direction, time, wavelengths)
    throughput: mi.Spectrum  # beta: the product of the branch weights from the camera
    depth: mi.UInt32  # depth of the hit it will find
    cone: footprint.Cone | None = None  # its footprint (only when footprints are measured)
    layer: mi.UInt32 | None = None  # the kind of its path's first branch (with ``layers``)
    node: object = None  # its node of the ray tree (a recorder, scalar variants)


@dataclass
class TreeWalk:
    """One lane's walk through its tree of branches, depth first (the main loop's state)."""

    ray: mi.Ray3f  # the ray being followed
    throughput: mi.Spectrum  # beta of its branch
    depth: mi.UInt32  # depth of the hit it will find (a camera ray's first hit: 1)
    radiance: mi.Spectrum  # L gathered so far
    active: mi.Bool  # the lane still has a branch to follow
    pending: list  # Branch per stack entry: the children kept for later
    kept: mi.UInt32  # entries of ``pending`` in use (the stack's height)
    rays: list  # mi.UInt32 per RayKind: rays cast so far
    cone: footprint.Cone | None = None  # the followed ray's footprint (when measured)
    rate: mi.Float | None = None  # the largest texture rate its visible hits had
    layer: mi.UInt32 | None = None  # the followed ray's path's first branch (with ``layers``)
    layers: list | None = None  # mi.Spectrum per layer the scene has: L split by effect
    node: object = None  # the followed ray's node of the ray tree (when recorded)


@dataclass
class LightSum:
    """The local term's sum over lights (the state of the loop over them)."""

    index: mi.UInt32  # the light (or sample) being added
    radiance: mi.Spectrum  # sum so far
    cast: mi.UInt32  # shadow rays cast


@dataclass
class ShadowWalk:
    """A tinted shadow ray's walk toward its light through see-through surfaces."""

    segment: mi.Ray3f  # the part of the way still to test
    transmittance: mi.Spectrum  # what the surfaces crossed so far let through
    active: mi.Bool  # still walking toward the light
    layers: mi.UInt32  # surfaces crossed
    cast: mi.UInt32  # shadow rays cast
    light: mi.Point3f  # where the light is


CARRIED = ("ray", "throughput", "depth", "cone", "layer")  # what a branch carries, lane by lane


def carry(mask, source, target) -> None:
    """Set every field a branch carries (`CARRIED`, and its ray-tree node) of ``target`` to
    ``source``'s in lanes ``mask``: a Branch or a TreeWalk either side. A field that ``source``
    does not carry (None: no footprints, no layers) is left as it is; the node (recorded walks
    only: scalar, ``mask`` a bool) is taken where ``mask`` holds."""
    for name in CARRIED:
        value = getattr(source, name)
        if value is not None:
            setattr(target, name, dr.select(mask, value, getattr(target, name)))
    if source.node is not None and mask:
        target.node = source.node


def keep(walk: TreeWalk, branch: Branch, where) -> None:
    """Push ``branch`` on the walk's stack of pending children, in lanes ``where``."""
    for k, slot in enumerate(walk.pending):
        carry(where & (walk.kept == k), branch, slot)
    walk.kept += one_if(where)


def resume(walk: TreeWalk, where) -> None:
    """In lanes ``where``, follow the last child kept instead, and pop it from the stack."""
    for k, slot in enumerate(walk.pending):
        carry(where & (walk.kept == k + 1), slot, walk)
    walk.kept -= one_if(where)


def parameter_value(props, parameter: Parameter, units: str):
    """The value of one parameter of the table (`whitted.scene.integrator_parameters`) in ``props``,
    checked as its type and range say; its default where ``props`` has none."""
    name, default = parameter.name, parameter.default_for(units)
    if parameter.brief_only and units == MITSUBA and name in props:
        params.fail("whitted", name, parameter.brief_only)
    if parameter.type == "rgb":
        return params.colour(props, "whitted", name, default)
    if parameter.type == "boolean":
        return params.boolean(props, "whitted", name, default)
    if parameter.type == "string":
        return params.choice(props, "whitted", name, default, parameter.choices)
    value = params.number(props, "whitted", name, default, minimum=parameter.minimum, maximum=parameter.maximum)
    if parameter.type == "integer":
        if name in props and props.get(name) != int(value):
            params.fail("whitted", name, "must be an integer")
        return int(value)
    return value


def lights_of(scene, kind: str) -> list[int]:
    """Indices into scene.emitters() of the delta lights ("delta") or the sampled ones."""
    return [
        index
        for index, emitter in enumerate(scene.emitters())
        if mi.has_flag(emitter.flags(), DELTA_LIGHT) == (kind == "delta")
    ]


def define():
    class Whitted(mi.SamplingIntegrator):
        __doc__ = __doc__

        def __init__(self, props):
            super().__init__(props)
            self.units = MITSUBA  # until the table's "units" is read (it comes before what depends on it)
            for parameter in PARAMETERS:
                setattr(self, parameter.name, parameter_value(props, parameter, self.units))
            params.reject_unknown(props, "whitted")
            # the ambient and background light as the variant's spectra (rgb: the colours)
            self._ambient = params.Upsampled(self.ambient, illuminant=True)
            self._background = params.Upsampled(self.background, illuminant=True)
            self.effects = None
            self._inspected = None  # what the last inspection was of (see `inspect`)
            self._counts = None
            self.offset_floor = 0.0
            self.recorder = None  # a RayTree (`whitted.integrators.recording`), scalar variants only
            self._rendering = 0  # render calls in progress (see `render`)

        # ---- Once per render: read the scene, reset the counters (idempotent) ----
        def inspect(self, scene):
            """What ``scene`` calls for (its `Effects`), read once and kept: read again only
            when the scene, its BSDFs' lobes (``params.update()`` may switch one on or off) or
            this integrator's settings are not those of the last inspection. Raises the
            `whitted.integrators.effects.Refusal` of what has no meaning in Whitted's model."""
            settings = dict(shadows=self.shadows, shadow_mode=self.shadow_mode)
            key = (
                id(scene),
                tuple(scene.bbox().min),
                tuple(scene.bbox().max),
                self.units,
                self.specialize,
                tuple(sorted(settings.items())),
                tuple(int(shape.bsdf().flags()) for shape in scene.shapes()),
                tuple(emitter.class_name() for emitter in scene.emitters()),
            )
            if key == self._inspected:
                return self.effects
            self.effects = effects_of(scene, units=self.units, **settings)
            if not self.specialize:  # every section compiled in, whatever the scene calls for
                self.effects = everything(self.effects, **settings)
            extents = [float(v) for v in scene.bbox().extents()]
            extent = max(extents) if extents and all(math.isfinite(v) for v in extents) else 0.0
            self.offset_floor = OFFSET_FLOOR * max(0.0, extent)
            self.delta_indices, self.sampled_indices = lights_of(scene, "delta"), lights_of(scene, "sampled")
            table = mi.UInt32 if is_jit() else list
            self.delta_lights, self.sampled_lights = table(self.delta_indices), table(self.sampled_indices)
            self.light_choice = (
                mi.DiscreteDistribution([scene.emitters()[i].sampling_weight() for i in self.sampled_indices])
                if self.sampled_indices
                else None
            )
            self.warn_of_fixed_wavelengths(scene)
            self._inspected = key
            return self.effects

        def prepare(self, scene):
            """Before a render: the scene inspected (`inspect`: at load already, as a rule), the
            ray counters at 0. Returns the Effects."""
            effects = self.inspect(scene)
            self._counts = dr.zeros(mi.UInt32, len(RayKind)) if is_jit() else [0] * len(RayKind)
            return effects

        def warn_of_fixed_wavelengths(self, scene):
            """Say once a scene that its spectral render shifts its colours
            (`whitted.integrators.effects.fixed_wavelengths_warning`); the sampler is asked once a
            scene, whatever the answer (its probe evaluates a small kernel)."""
            if getattr(self, "_sampler_asked_of", None) == id(scene):
                return
            self._sampler_asked_of = id(scene)  # (not the scene: it holds this integrator)
            message = fixed_wavelengths_warning(scene)
            if message:
                warnings.warn(message, RuntimeWarning, stacklevel=2)

        def render(self, scene, sensor=0, seed=0, spp=0, develop=True, evaluate=True):
            # Mitsuba's binding of Integrator.render enters this method a second time, from
            # inside super().render: the render is prepared once, in the outer call.
            if not self._rendering:
                self.prepare(scene)
            python_sigint_handler_back()
            if self._rendering:
                moment("integrator")  # inside Mitsuba's render call (where the tests interrupt it)
            self._rendering += 1
            try:
                return super().render(scene, sensor, seed, spp, develop, evaluate)
            finally:
                self._rendering -= 1

        def render_forward(self, scene, params, sensor=0, seed=0, spp=0):
            """The image's derivative along the gradients set on ``params`` (forward mode)."""
            with dr.resume_grad():
                image = self.render(scene, sensor, seed, spp, True, False)
                return dr.forward_to(image)

        def render_backward(self, scene, params, grad_in, sensor=0, seed=0, spp=0):
            raise NotImplementedError(
                "the whitted integrator is differentiable in forward mode only (dr.forward); "
                "for reverse mode render with prb"
            )

        def settings(self, **changes) -> dict:
            """This integrator's parameters as a Mitsuba plugin dict, ``changes`` applied:
            ``mi.load_dict(integrator.settings(units="mitsuba"))`` is such an integrator in
            Mitsuba's units (the brief's ``falloff`` is left out there)."""
            settings = {
                "type": "whitted",
                **{parameter.name: getattr(self, parameter.name) for parameter in PARAMETERS},
            }
            settings.update(changes)
            for parameter in PARAMETERS:
                if parameter.type == "rgb":
                    settings[parameter.name] = mi.ScalarColor3f(settings[parameter.name])
                elif parameter.brief_only and settings["units"] == MITSUBA:
                    settings.pop(parameter.name)
            return settings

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
                return dr.select(blocked, mi.Spectrum(0.0), mi.Spectrum(1.0)), one_if(active)

            def cross_one_surface(walk: ShadowWalk):
                hit = scene.ray_intersect(walk.segment, walk.active)
                walk.cast += one_if(walk.active)
                crossing = walk.active & hit.is_valid()
                through = dispatch_to_bsdf(shadow_filter_of, hit, walk.segment, crossing, self.units)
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
        def toward_light(self, scene, si, ray, response, ds, emitted, sampled, active, emitter=None):
            """(radiance E S f(l) from the emitter sample ``ds`` / ``emitted``, shadow rays cast).

            f is the material's local response (the brief's Phong formula, or its BSDF's eval();
            times pi in the brief's units for a delta light, whose E is then the light's
            intensity), S the shadow transmittance toward ds.p."""
            effects, brief = self.effects, self.units == BRIEF
            response_value, lit = mi.Spectrum(0.0), dr.zeros(mi.Bool, dr.width(active)) if is_jit() else False
            record = {} if self.recorder is not None else None  # what explain shows of this light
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
                shadow_ray = spawn_to(si, ds.p, self.offset_floor) if (effects.shadows and lit) else None
                self.recorder.light(self._node, emitter, record, radiance, shadow_ray)
            return radiance, cast

        # ---- Delta lights: each one, one shadow ray ----
        def from_delta_lights(self, scene, si, ray, response, active, total: LightSum):
            positional_brief = self.units == BRIEF and self.falloff == "none"

            def add_one(state: LightSum, response):
                emitter = self.light_at(scene, self.delta_lights, self.delta_indices, state.index)
                ds, emitted = emitter.sample_direction(si, mi.Point2f(0.5), active)
                if positional_brief:  # the brief's light: its intensity at any distance
                    positional = mi.has_flag(emitter.flags(), mi.EmitterFlags.DeltaPosition)
                    emitted = dr.select(positional, emitted * dr.square(ds.dist), emitted)
                radiance, cast = self.toward_light(
                    scene, si, ray, response, ds, emitted, False, active & (ds.pdf > 0), emitter
                )
                state.radiance += radiance
                state.cast += cast
                state.index += 1
                return state, response

            return self.over_lights(total, response, self.effects.delta_lights, add_one, (), "whitted_delta_lights")

        # ---- Sampled lights (area, environment): emitter_samples samples ----
        def from_sampled_lights(self, scene, sampler, si, ray, response, active, total: LightSum):
            share = 1.0 / self.emitter_samples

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
                    scene, si, ray, response, ds, emitted * weight, True, active & (ds.pdf > 0), emitter
                )
                state.radiance += radiance
                state.cast += cast
                state.index += 1
                return state, response, sampler

            total.index = dr.zeros(mi.UInt32, dr.width(active)) if is_jit() else 0
            return self.over_lights(
                total, response, self.emitter_samples, add_one, (sampler,), "whitted_sampled_lights"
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
        def local_term(self, scene, sampler, si, ray, response, active):
            """(ambient term, the local term: ambient + every light's, shadow rays cast) at si."""
            effects = self.effects
            width = dr.width(active) if is_jit() else 1
            ambient = (
                self._ambient.of(self.ambient, si) * response.albedo
                if any(self.ambient)
                else full_width(mi.Spectrum(0.0), width)
            )  # no ambient (Mitsuba's units): no albedo asked
            total = LightSum(
                index=full_width(mi.UInt32(0), width),
                radiance=mi.Spectrum(ambient),
                cast=full_width(mi.UInt32(0), width),
            )  # (a copy: the sum is added to in place)
            if effects.delta_lights:
                total = self.from_delta_lights(scene, si, ray, response, active, total)
            if effects.sampled_lights:
                total = self.from_sampled_lights(scene, sampler, si, ray, response, active, total)
            return ambient, total.radiance, total.cast

        # ---- The Whitted tree, depth first in one loop ----
        def sample(self, scene, sampler, ray, medium=None, active=True):
            radiance, _, layers = self.walk(scene, sampler, ray, active, with_rate=False)
            if layers is None:
                return radiance, mi.Bool(True), []
            aovs = []
            if mi.is_spectral:  # the film weighs a camera ray by its wavelengths' 1 / pdf (the sensor's)
                pdf = mi.pdf_rgb_spectrum(ray.wavelengths)
                inverse_pdf = dr.select(pdf > 0, dr.rcp(pdf), 0.0)
            for value in layers:  # each layer as the film's colour: RGB (luminance in mono)
                if mi.is_spectral:
                    value = mi.spectrum_to_srgb(value * inverse_pdf, ray.wavelengths, active)
                aovs += [value[c] for c in range(1 if mi.is_monochromatic else 3)]
            return radiance, mi.Bool(True), aovs

        def sample_with_footprint(self, scene, sampler, ray, active=True):
            """(radiance, texture rate) of camera rays with differentials: the rate is the most
            texture cells or texels a pixel's footprint covers at a visible hit, its cone carried
            through mirrors and glass (`whitted.plugin.footprint`; the footprint rule of
            adaptive supersampling and Whitted's corners asks for it)."""
            return self.walk(scene, sampler, ray, active, with_rate=True)[:2]

        def present_layers(self, effects) -> list[int]:
            """The layers (indices into LAYERS) the scene's effects can fill."""
            lights = effects.local and (effects.delta_lights or effects.sampled_lights)
            present = {
                EMITTED: effects.emitters_hit or effects.environment or any(self.background),
                AMBIENT: effects.local and any(self.ambient),
                DIRECT: lights,
                REFLECTION: effects.reflection,
                REFRACTION: effects.refraction,
                PASSTHROUGH_LAYER: effects.passthrough,
            }
            return [code for code in range(len(LAYERS)) if present[code]]

        def walk(self, scene, sampler, ray, active, with_rate: bool):
            """(radiance, texture rate or None, layers or None) of the camera rays ``ray``: the
            tree of their branches walked depth first (see the class's manual); the layers
            (with ``layers``) one Spectrum per `present_layers`."""
            effects = self.effects if self.effects is not None else self.prepare(scene)  # (a direct call)
            kinds = [
                kind
                for kind, present in (
                    (RayKind.PASSTHROUGH, effects.passthrough),
                    (RayKind.REFRACTED, effects.refraction),
                    (RayKind.REFLECTED, effects.reflection),
                )
                if present
            ]
            floor = self.offset_floor
            # The footprint rule's measure (`whitted.plugin.footprint`), where textures can alias
            measuring = with_rate and effects.textures
            sees_emitters = effects.emitters_hit or effects.environment
            uses_sampler = effects.local and effects.sampled_lights > 0
            present = self.present_layers(effects) if self.layers else []
            recorder = self.recorder
            if recorder is not None and is_jit():
                raise RuntimeError("a ray tree is recorded in a scalar variant only (scalar_rgb)")
            if recorder is not None:
                recorder.max_depth = self.max_depth

            def one_hit(walk: TreeWalk, sampler=None):
                if measuring:  # the shading normal's derivatives give the surface's curvature
                    si = scene.ray_intersect(walk.ray, mi.RayFlags.All | mi.RayFlags.dNSdUV, False, walk.active)
                else:
                    si = scene.ray_intersect(walk.ray, walk.active)
                hit = walk.active & si.is_valid()
                if recorder is not None and hit:
                    recorder.hit(walk.node, scene, si)

                # ---- Rays that leave the scene ----
                background = self._background.of(self.background, si)
                leaves = walk.active & negate(hit)
                gathered(
                    walk,
                    present,
                    dr.select(leaves, walk.throughput * background, 0.0),
                    {EMITTED: dr.select(leaves, walk.throughput * background, 0.0)},
                )
                if recorder is not None and leaves and any(self.background):
                    recorder.term(walk.node, "background", background)

                # ---- Emitters seen: an emitting shape hit, or the environment where it left ----
                if sees_emitters:
                    seen = walk.active & (walk.depth > 1) if self.hide_emitters else walk.active
                    emitter = si.emitter(scene, seen)
                    if is_jit() or emitter is not None:
                        emitted = emitter.eval(si, seen)
                        seen_radiance = dr.select(seen, walk.throughput * emitted, 0.0)
                        gathered(walk, present, seen_radiance, {EMITTED: seen_radiance})
                        if recorder is not None and seen:
                            recorder.term(walk.node, "emitted", emitted)

                # ---- Ask the material (one virtual call) ----
                response = dispatch_to_bsdf(response_of, si, walk.ray, hit, self.units)
                if response is None:  # scalar variant, a miss
                    response = WhittedResponse.none(si)

                # ---- The local term ----
                if effects.local:
                    shaded = hit & response.shaded
                    self._node = walk.node  # where a recorder writes the lights' shares
                    ambient, local, shadow_rays = self.local_term(scene, sampler, si, walk.ray, response, shaded)
                    if recorder is not None and shaded and any(self.ambient):
                        recorder.term(walk.node, "ambient", ambient)
                    at_first_hit = {}
                    if walk.layers is not None:
                        at_first_hit = {
                            AMBIENT: dr.select(shaded, walk.throughput * ambient, 0.0),
                            DIRECT: dr.select(shaded, walk.throughput * (local - ambient), 0.0),
                        }
                    gathered(walk, present, dr.select(shaded, walk.throughput * local, 0.0), at_first_hit)
                    walk.rays[RayKind.SHADOW] += shadow_rays

                # ---- The footprint rule: how many texture cells this pixel covers here ----
                cones = {}
                if measuring:
                    reach, width_here = footprint.on_surface(walk.cone, si)
                    visible = hit & (dr.max(walk.throughput) >= VISIBLE)
                    walk.rate = dr.maximum(
                        walk.rate, dispatch_to_bsdf(footprint.bsdf_rate, si, walk.ray, visible, reach)
                    )
                    cones = {
                        kind: footprint.bent(width_here, walk.cone.spread, si, kind != RayKind.PASSTHROUGH)
                        for kind in kinds
                    }

                # ---- Children: straight on, refracted, mirror (followed in that order) ----
                deeper = hit & (walk.depth < self.max_depth)
                children = []
                for kind in kinds:
                    weight, direction = {
                        RayKind.PASSTHROUGH: (response.pass_weight, -si.to_world(si.wi)),
                        RayKind.REFRACTED: (response.refract_weight, response.refract_dir),
                        RayKind.REFLECTED: (response.reflect_weight, response.reflect_dir),
                    }[kind]
                    child = Branch(
                        spawn(si, direction, floor), walk.throughput * weight, walk.depth + 1, cones.get(kind)
                    )
                    if walk.layer is not None:  # the path's first branch: this one at depth 1
                        child.layer = dr.select(walk.depth == 1, LAYER_OF_BRANCH[kind], walk.layer)
                    going = deeper & dr.any(child.throughput > self.min_weight)
                    walk.rays[kind] += one_if(going)
                    if recorder is not None and going:
                        child.node = recorder.child(
                            walk.node, kind.key, child.ray, weight, child.throughput, child.depth
                        )
                    children.append((child, going))

                # ---- Follow the first child that goes on; keep the others pending ----
                ordered = rank(children, effects.branches)  # the k-th going child, k = 0, 1, ...
                if ordered:
                    (first, follows), *kept = ordered
                    for child, where in reversed(kept):  # the second child resumes first
                        keep(walk, child, where)
                    walk.ray = dr.select(follows, first.ray, walk.ray)
                    walk.throughput = dr.select(follows, first.throughput, walk.throughput)
                    walk.depth = dr.select(follows, first.depth, walk.depth)
                    if measuring:
                        walk.cone = dr.select(follows, first.cone, walk.cone)
                    if walk.layer is not None:
                        walk.layer = dr.select(follows, first.layer, walk.layer)
                    if recorder is not None and follows:
                        walk.node = first.node
                    going_on = follows
                else:
                    going_on = dr.zeros(mi.Bool, dr.width(hit)) if is_jit() else False

                # ---- A branch ended: resume the last child kept ----
                if walk.pending:
                    back = walk.active & negate(going_on) & (walk.kept > 0)
                    resume(walk, back)
                    going_on |= back
                walk.active = going_on
                return (walk, sampler) if uses_sampler else (walk,)

            # The lanes: the widest of the ray's fields and the mask (an orthographic camera's
            # rays share one direction, a width-1 ray.d; a pinhole's share one origin)
            width = max(dr.width(ray), dr.width(active)) if is_jit() else 1
            slots = (effects.branches - 1) * (self.max_depth - 1) if effects.branches > 1 else 0
            cone = None
            if measuring:  # a pinhole's cone: width 0, the angle to the next pixel's ray
                spread = dr.maximum(dr.norm(ray.d_x - ray.d), dr.norm(ray.d_y - ray.d))
                cone = footprint.Cone(full_width(mi.Float(0.0), width), full_width(spread, width))
            layer = full_width(mi.UInt32(EMITTED), width) if self.layers else None
            empty = Branch(
                full_width(dr.zeros(mi.Ray3f), width),
                full_width(mi.Spectrum(0.0), width),
                full_width(mi.UInt32(0), width),
                footprint.Cone(cone.width, cone.spread) if measuring else None,
                layer,
            )
            rays = [full_width(mi.UInt32(0), width) for _ in RayKind]
            rays[RayKind.CAMERA] = full_width(one_if(mi.Bool(active)), width)
            start = TreeWalk(
                ray=full_width(mi.Ray3f(ray), width),
                throughput=full_width(mi.Spectrum(1.0), width),
                depth=full_width(mi.UInt32(1), width),
                radiance=full_width(mi.Spectrum(0.0), width),
                active=full_width(mi.Bool(active), width),
                pending=[
                    Branch(empty.ray, empty.throughput, empty.depth, empty.cone, empty.layer) for _ in range(slots)
                ],
                kept=full_width(mi.UInt32(0), width),
                rays=rays,
                cone=cone,
                rate=full_width(mi.Float(0.0), width) if measuring else None,
                layer=layer,
                node=None if recorder is None else recorder.camera(ray, 1 if mi.is_monochromatic else 3),
                layers=[full_width(mi.Spectrum(0.0), width) for _ in present] if self.layers else None,
            )
            state = (start, sampler) if uses_sampler else (start,)
            if self.max_depth == 1 or not kinds:  # no branch is ever followed: one hit, no loop
                walk = one_hit(*state)[0]
            else:
                result = dr.while_loop(
                    state,
                    lambda walk, *rest: walk.active,
                    one_hit,
                    labels=("walk", "sampler")[: len(state)],
                    label="whitted",
                )
                walk = result[0]

            # ---- Ray statistics (per-lane counters summed once) ----
            for kind in RayKind:
                if is_jit():
                    dr.scatter_reduce(dr.ReduceOp.Add, self._counts, walk.rays[kind], mi.UInt32(int(kind)))
                else:
                    self._counts[kind] += int(walk.rays[kind])
            if with_rate and not measuring:  # no texture: nothing to alias
                return walk.radiance, dr.zeros(mi.Float, width) if is_jit() else 0.0, walk.layers
            return walk.radiance, walk.rate if measuring else None, walk.layers

        def aov_names(self):
            """With ``layers``: name.R, name.G, name.B (name.Y in mono) of each layer the scene
            has (all six before the integrator has seen a scene)."""
            if not self.layers:
                return []
            present = self.present_layers(self.effects) if self.effects is not None else range(len(LAYERS))
            channels = ("Y",) if mi.is_monochromatic else ("R", "G", "B")
            return [f"{LAYERS[code]}.{channel}" for code in present for channel in channels]

        def traverse(self, callback):
            """Nothing to expose: the Whitted parameters are not differentiable scene data."""

        def to_string(self):
            values = [
                f"{p.name}={list(getattr(self, p.name)) if p.type == 'rgb' else getattr(self, p.name)}"
                for p in PARAMETERS
            ]
            return f"Whitted[{', '.join(values)}]"

    return Whitted


def chosen(mask, branch: Branch, other: Branch) -> Branch:
    """``branch`` in lanes ``mask``, ``other`` elsewhere."""
    result = dataclasses.replace(other)
    carry(mask, branch, result)
    return result


def gathered(walk: TreeWalk, present: list, amount, at_first_hit: dict) -> None:
    """Add ``amount`` to the walk's radiance and, with layers, to a layer: deeper than the camera
    ray's own hit to the layer of the path's first branch; at that hit (depth 1) its parts
    ``at_first_hit`` {layer: part of amount} to theirs."""
    walk.radiance += amount
    if walk.layers is None:
        return
    first = walk.depth == 1
    for slot, code in enumerate(present):
        walk.layers[slot] += dr.select(negate(first) & (walk.layer == code), amount, 0.0)
        if code in at_first_hit:
            walk.layers[slot] += dr.select(first, at_first_hit[code], 0.0)


def rank(children: list, most: int) -> list:
    """[(branch, mask)] of the k-th child that goes on in each lane, k = 0 .. most - 1, from
    ``children`` [(branch, goes)] in the order they are followed: the first to follow, the
    others to keep. ``most``: the most children one surface spawns (no lane has more)."""
    ranked = []
    count = None  # per lane: going children seen so far
    for child, goes in children:
        for k in range(min(len(ranked) + 1, most)):
            here = goes if count is None else goes & (count == k)
            if k == len(ranked):
                ranked.append((child, here))
            else:
                placed, where = ranked[k]
                ranked[k] = (chosen(here, child, placed), where | here)
        count = one_if(goes) if count is None else count + one_if(goes)
    return ranked
