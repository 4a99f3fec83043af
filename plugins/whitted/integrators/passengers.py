"""What rides along the whitted integrator's walk without steering it: its passengers.

A passenger sees each step of the walk of a camera ray's tree (`whitted.integrators.whitted`):
the walk starting, a hit, a term added to the radiance, a light's share, the children spawned,
the end. It keeps state of its own and changes no ray, so the rays it sees are the rays
rendered. Its state along a branch is its entry in ``Branch.carried`` (under its `name`), carried
and chosen with the branch (`whitted.integrators.tree.pick`); what it gathers over the whole walk
is its entry in ``TreeWalk.gathered``. Every hook of `Passenger` does nothing: a passenger
overrides the steps it needs, and a render without passengers traces none of their work.

- `Layers`: the image split by effect (the integrator's ``layers``).
- `Footprints`: the texture rate of the footprint rule (``sample_with_footprint``).
- `Recording`: the ray tree that ``whitted explain`` shows (a scalar variant's ``recorder``).
"""

from __future__ import annotations

import drjit as dr
import mitsuba as mi

from ..bsdfs.response import dispatch_to_bsdf
from ..layers import LAYERS
from ..plugin import footprint
from ..raykinds import RayKind
from .tree import TreeWalk, full_width, negate

# The layers of the image split by effect, indices into LAYERS
EMITTED, AMBIENT, DIRECT, REFLECTION, REFRACTION, PASSTHROUGH_LAYER = range(len(LAYERS))
LAYER_OF_BRANCH = {RayKind.REFLECTED: REFLECTION, RayKind.REFRACTED: REFRACTION, RayKind.PASSTHROUGH: PASSTHROUGH_LAYER}
VISIBLE = 0.1  # a branch this heavy or more counts for the footprint rule (its texture shows)


class Passenger:
    """The steps of the walk a passenger may see; each does nothing here."""

    name = ""
    ray_flags = None  # the intersection's flags it needs (None: Mitsuba's default)

    def start(self, ray, width: int):
        """(what it carries along the camera ray, what it gathers over the walk): None for none."""
        return None, None

    def blank(self, carried):
        """What an unused slot of the stack of pending branches carries (``carried``: the camera
        ray's)."""
        return carried

    def hit(self, walk: TreeWalk, scene, si, hit) -> None:
        """The followed ray found ``si`` (lanes ``hit``), before anything is added there."""

    def term(self, walk: TreeWalk, name: str, value, where) -> None:
        """``value`` (before the throughput) was added at the hit under ``name`` in lanes ``where``."""

    def gathered(self, walk: TreeWalk, amount, parts) -> None:
        """``amount`` was added to the radiance; ``parts()`` its parts {layer: part} at the first hit."""

    def light_listener(self, walk: TreeWalk):
        """What the local term tells of each light's share at this hit (see `Recording`), or None."""
        return None

    def spawning(self, walk: TreeWalk, si, hit) -> None:
        """The hit's children are about to be spawned."""

    def child(self, walk: TreeWalk, kind: RayKind, child, weight, going) -> None:
        """``child`` (a Branch of ``kind``, ``weight`` its branch weight) was spawned; it goes on
        in lanes ``going``. Sets what it carries along it."""


class Passengers(tuple):
    """The passengers of one walk: each step is told to each of them in turn."""

    @property
    def ray_flags(self):
        return next((p.ray_flags for p in self if p.ray_flags is not None), None)

    def start(self, walk: TreeWalk, ray, width: int) -> None:
        """Give ``walk`` and its stack's slots each passenger's starting state."""
        for passenger in self:
            carried, gathered = passenger.start(ray, width)
            if carried is not None:
                walk.carried[passenger.name] = carried
                for slot in walk.pending:
                    slot.carried[passenger.name] = passenger.blank(carried)
            if gathered is not None:
                walk.gathered[passenger.name] = gathered

    def hit(self, walk: TreeWalk, scene, si, hit) -> None:
        for passenger in self:
            passenger.hit(walk, scene, si, hit)

    def term(self, walk: TreeWalk, name: str, value, where) -> None:
        for passenger in self:
            passenger.term(walk, name, value, where)

    def gathered(self, walk: TreeWalk, amount, parts) -> None:
        for passenger in self:
            passenger.gathered(walk, amount, parts)

    def light_listener(self, walk: TreeWalk):
        """The one passenger's that listens to the lights' shares (None: none does)."""
        return next((listen for p in self if (listen := p.light_listener(walk)) is not None), None)

    def spawning(self, walk: TreeWalk, si, hit) -> None:
        for passenger in self:
            passenger.spawning(walk, si, hit)

    def child(self, walk: TreeWalk, kind: RayKind, child, weight, going) -> None:
        for passenger in self:
            passenger.child(walk, kind, child, weight, going)


class Layers(Passenger):
    """The image split by effect: ``present`` (indices into LAYERS) the layers the scene has. A
    branch carries the kind of its path's first branch; what reaches the pixel deeper than the
    camera ray's own hit goes to that layer, and at that hit the ambient and direct parts to
    theirs."""

    name = "layers"

    def __init__(self, present: list[int]):
        self.present = present

    def start(self, ray, width: int):
        return full_width(mi.UInt32(EMITTED), width), [full_width(mi.Spectrum(0.0), width) for _ in self.present]

    def gathered(self, walk: TreeWalk, amount, parts) -> None:
        layers, layer = walk.gathered[self.name], walk.carried[self.name]
        at_first_hit = parts()
        first = walk.depth == 1
        for slot, code in enumerate(self.present):
            layers[slot] += dr.select(negate(first) & (layer == code), amount, 0.0)
            if code in at_first_hit:
                layers[slot] += dr.select(first, at_first_hit[code], 0.0)

    def child(self, walk: TreeWalk, kind: RayKind, child, weight, going) -> None:
        child.carried[self.name] = dr.select(walk.depth == 1, LAYER_OF_BRANCH[kind], walk.carried[self.name])


class Footprints(Passenger):
    """The footprint rule's measure (`whitted.plugin.footprint`): a branch carries its ray's cone,
    and the walk gathers the most texture cells or texels a pixel's footprint covers at a visible
    hit. ``kinds``: the kinds of branch the scene spawns."""

    name = "footprint"
    ray_flags = mi.RayFlags.All | mi.RayFlags.dNSdUV  # the shading normal's derivatives: the curvature

    def __init__(self, kinds: list[RayKind]):
        self.kinds = kinds
        self.cones: dict = {}

    def start(self, ray, width: int):
        # a pinhole's cone: width 0, the angle to the next pixel's ray
        spread = dr.maximum(dr.norm(ray.d_x - ray.d), dr.norm(ray.d_y - ray.d))
        return footprint.Cone(full_width(mi.Float(0.0), width), full_width(spread, width)), full_width(
            mi.Float(0.0), width
        )

    def spawning(self, walk: TreeWalk, si, hit) -> None:
        cone = walk.carried[self.name]
        reach, width_here = footprint.on_surface(cone, si)
        visible = hit & (dr.max(walk.throughput) >= VISIBLE)
        walk.gathered[self.name] = dr.maximum(
            walk.gathered[self.name], dispatch_to_bsdf(footprint.bsdf_rate, si, walk.ray, visible, reach)
        )
        self.cones = {
            kind: footprint.bent(width_here, cone.spread, si, kind != RayKind.PASSTHROUGH) for kind in self.kinds
        }

    def child(self, walk: TreeWalk, kind: RayKind, child, weight, going) -> None:
        child.carried[self.name] = self.cones[kind]


class Recording(Passenger):
    """The ray tree of each camera ray, written to ``recorder``
    (`whitted.integrators.recording.RayTree`, scalar variants): a branch carries its node."""

    name = "node"

    def __init__(self, recorder, max_depth: int):
        self.recorder = recorder
        recorder.max_depth = max_depth

    def start(self, ray, width: int):
        return self.recorder.camera(ray, 1 if mi.is_monochromatic else 3), None

    def blank(self, carried):
        return None

    def hit(self, walk: TreeWalk, scene, si, hit) -> None:
        if hit:
            self.recorder.hit(walk.carried[self.name], scene, si)

    def term(self, walk: TreeWalk, name: str, value, where) -> None:
        if where:
            self.recorder.term(walk.carried[self.name], name, value)

    def light_listener(self, walk: TreeWalk):
        node = walk.carried[self.name]

        def light(emitter, record: dict, radiance, shadow_ray) -> None:
            self.recorder.light(node, emitter, record, radiance, shadow_ray)

        return light

    def child(self, walk: TreeWalk, kind: RayKind, child, weight, going) -> None:
        child.carried[self.name] = (
            self.recorder.child(walk.carried[self.name], kind.key, child.ray, weight, child.throughput, child.depth)
            if going
            else None
        )
