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

import math
import warnings

import drjit as dr
import mitsuba as mi

from ..bsdfs.response import MITSUBA, WhittedResponse, dispatch_to_bsdf, response_of
from ..interrupts import moment, python_sigint_handler_back
from ..layers import LAYERS
from ..plugin import params
from ..raykinds import RAY_KINDS, RayKind
from ..scene.integrator_parameters import PARAMETERS, Parameter
from .effects import effects_of, everything, fixed_wavelengths_warning
from .local_term import LocalTerm
from .passengers import (
    AMBIENT,
    DIRECT,
    EMITTED,
    PASSTHROUGH_LAYER,
    REFLECTION,
    REFRACTION,
    Footprints,
    Layers,
    Passengers,
    Recording,
)
from .tree import Branch, TreeWalk, carry, full_width, is_jit, keep, negate, one_if, rank, resume, spawn

OFFSET_FLOOR = 1e-3  # of the scene's extent, in the spawned-ray offset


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
        self.local = LocalTerm(self, scene)  # the scene's lights, as the kernel looks them up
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

    def passengers(self, effects, kinds: list, with_rate: bool) -> Passengers:
        """What rides along this render's walk (`whitted.integrators.passengers`): the layers
        (with ``layers``), the footprints (a texture rate asked for, textures present), the
        recorder's ray tree (``recorder`` set)."""
        riders = []
        if self.layers:
            riders.append(Layers(self.present_layers(effects)))
        if with_rate and effects.textures:  # textures can alias: the footprint rule's measure
            riders.append(Footprints(kinds))
        if self.recorder is not None:
            if is_jit():
                raise RuntimeError("a ray tree is recorded in a scalar variant only (scalar_rgb)")
            riders.append(Recording(self.recorder, self.max_depth))
        return Passengers(riders)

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
        sees_emitters = effects.emitters_hit or effects.environment
        uses_sampler = effects.local and effects.sampled_lights > 0
        riders = self.passengers(effects, kinds, with_rate)
        ray_flags = riders.ray_flags

        def one_hit(walk: TreeWalk, sampler=None):
            if ray_flags is not None:
                si = scene.ray_intersect(walk.ray, ray_flags, False, walk.active)
            else:
                si = scene.ray_intersect(walk.ray, walk.active)
            hit = walk.active & si.is_valid()
            riders.hit(walk, scene, si, hit)

            # ---- Rays that leave the scene ----
            background = self._background.of(self.background, si)
            leaves = walk.active & negate(hit)
            left = dr.select(leaves, walk.throughput * background, 0.0)
            gather(walk, riders, left, lambda: {EMITTED: left})
            if any(self.background):
                riders.term(walk, "background", background, leaves)

            # ---- Emitters seen: an emitting shape hit, or the environment where it left ----
            if sees_emitters:
                seen = walk.active & (walk.depth > 1) if self.hide_emitters else walk.active
                emitter = si.emitter(scene, seen)
                if is_jit() or emitter is not None:
                    emitted = emitter.eval(si, seen)
                    seen_radiance = dr.select(seen, walk.throughput * emitted, 0.0)
                    gather(walk, riders, seen_radiance, lambda: {EMITTED: seen_radiance})
                    riders.term(walk, "emitted", emitted, seen)

            # ---- Ask the material (one virtual call) ----
            response = dispatch_to_bsdf(response_of, si, walk.ray, hit, self.units)
            if response is None:  # scalar variant, a miss
                response = WhittedResponse.none(si)

            # ---- The local term ----
            if effects.local:
                shaded = hit & response.shaded
                listen = riders.light_listener(walk)
                ambient, local, shadow_rays = self.local.at(scene, sampler, si, walk.ray, response, shaded, listen)
                if any(self.ambient):
                    riders.term(walk, "ambient", ambient, shaded)
                gather(
                    walk,
                    riders,
                    dr.select(shaded, walk.throughput * local, 0.0),
                    lambda: {
                        AMBIENT: dr.select(shaded, walk.throughput * ambient, 0.0),
                        DIRECT: dr.select(shaded, walk.throughput * (local - ambient), 0.0),
                    },
                )
                walk.rays[RayKind.SHADOW] += shadow_rays

            # ---- Children: straight on, refracted, mirror (followed in that order) ----
            riders.spawning(walk, si, hit)
            deeper = hit & (walk.depth < self.max_depth)
            children = []
            for kind in kinds:
                weight, direction = {
                    RayKind.PASSTHROUGH: (response.pass_weight, -si.to_world(si.wi)),
                    RayKind.REFRACTED: (response.refract_weight, response.refract_dir),
                    RayKind.REFLECTED: (response.reflect_weight, response.reflect_dir),
                }[kind]
                child = Branch(spawn(si, direction, floor), walk.throughput * weight, walk.depth + 1)
                going = deeper & dr.any(child.throughput > self.min_weight)
                walk.rays[kind] += one_if(going)
                riders.child(walk, kind, child, weight, going)
                children.append((child, going))

            # ---- Follow the first child that goes on; keep the others pending ----
            ordered = rank(children, effects.branches)  # the k-th going child, k = 0, 1, ...
            if ordered:
                (first, follows), *kept = ordered
                for child, where in reversed(kept):  # the second child resumes first
                    keep(walk, child, where)
                carry(follows, first, walk)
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
        rays = [full_width(mi.UInt32(0), width) for _ in RayKind]
        rays[RayKind.CAMERA] = full_width(one_if(mi.Bool(active)), width)
        empty = (
            full_width(dr.zeros(mi.Ray3f), width),
            full_width(mi.Spectrum(0.0), width),
            full_width(mi.UInt32(0), width),
        )
        start = TreeWalk(
            ray=full_width(mi.Ray3f(ray), width),
            throughput=full_width(mi.Spectrum(1.0), width),
            depth=full_width(mi.UInt32(1), width),
            radiance=full_width(mi.Spectrum(0.0), width),
            active=full_width(mi.Bool(active), width),
            pending=[Branch(*empty) for _ in range(slots)],
            kept=full_width(mi.UInt32(0), width),
            rays=rays,
        )
        riders.start(start, ray, width)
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
        self.count_rays(walk)
        rate = walk.gathered.get(Footprints.name)
        if with_rate and rate is None:  # no texture: nothing to alias
            rate = dr.zeros(mi.Float, width) if is_jit() else 0.0
        return walk.radiance, rate, walk.gathered.get(Layers.name)

    def count_rays(self, walk: TreeWalk) -> None:
        """Add the walk's per-lane ray counters to the render's (`ray_counts`), summed once."""
        for kind in RayKind:
            if is_jit():
                dr.scatter_reduce(dr.ReduceOp.Add, self._counts, walk.rays[kind], mi.UInt32(int(kind)))
            else:
                self._counts[kind] += int(walk.rays[kind])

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
            f"{p.name}={list(getattr(self, p.name)) if p.type == 'rgb' else getattr(self, p.name)}" for p in PARAMETERS
        ]
        return f"Whitted[{', '.join(values)}]"


def gather(walk: TreeWalk, riders: Passengers, amount, parts) -> None:
    """Add ``amount`` to the walk's radiance, and tell the passengers (``parts()``: its parts
    {layer: part} at the camera ray's own hit)."""
    walk.radiance += amount
    riders.gathered(walk, amount, parts)
