"""The ray tree of one camera ray, recorded by the whitted integrator as it walks it.

Whitted (1980) explained his method with one pixel's ray tree: the eye ray, the reflected and
transmitted rays it spawns, and the shadow rays at each hit. `RayTree` is that tree, recorded by
the integrator itself in a scalar variant (``integrator.recorder = RayTree()``; a scalar
variant's walk runs one ray at a time in Python, so every step can be written down, while the
JIT variants trace the same code as one kernel and cannot): the rays are the rays of the render,
and the terms the values it adds. Each `RayNode` holds what its ray met and the radiance it
added to the pixel, its *contribution* (its branch weight beta times its own terms), so that the
contributions of a camera ray's tree sum to the radiance the integrator returns for that ray.

`whitted.tools.explain` turns the trees of a pixel's camera rays into text, JSON and a picture.

The integrator calls, per camera ray: `camera` once; per hit or miss `hit` / `miss`; `term` for
each value it adds (background, emitted, ambient); `light` for each light's share of the local
term (its shadow ray, when one is cast, becomes a child of kind "shadow"); `child` for each
branch that goes on. Plain Python floats throughout (``floats`` reads Mitsuba's scalar types).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..plugin.classes import type_name as type_of


def floats(value) -> list[float]:
    """A scalar variant's Color3f, Spectrum, Point3f, Vector3f or float as a list of floats."""
    try:
        return [float(v) for v in value]
    except TypeError:
        return [float(value)]


@dataclass
class RayNode:
    """One ray of the tree: its kind, what it hit, the terms it added, its children."""

    kind: str  # camera, reflected, refracted, passthrough, shadow
    depth: int  # the depth of the hit it finds (camera rays: 1)
    origin: list[float]
    direction: list[float]
    weight: list[float]  # the branch weight of this ray (its parent's throughput ratio)
    throughput: list[float]  # beta: the product of the weights from the camera
    hit: dict | None = None  # shape, bsdf, distance, point, normal, entering (None: missed)
    terms: dict = field(default_factory=dict)  # name -> radiance added here before beta
    lights: list = field(default_factory=list)  # each light's share: a dict (see `RayTree.light`)
    contribution: list[float] | None = None  # beta times the sum of the terms and the lights
    children: list = field(default_factory=list)
    max_depth: int = 0  # the integrator's: a hit at it spawns no branch

    def total(self) -> list[float]:
        """This node's contribution plus its subtree's."""
        out = list(self.contribution or [0.0] * len(self.throughput))
        for child in self.children:
            if child.kind != "shadow":
                out = [a + b for a, b in zip(out, child.total())]
        return out

    def as_dict(self) -> dict:
        return {
            "kind": self.kind,
            "depth": self.depth,
            "origin": self.origin,
            "direction": self.direction,
            "weight": self.weight,
            "throughput": self.throughput,
            "hit": self.hit,
            "terms": self.terms,
            "lights": self.lights,
            "contribution": self.contribution,
            "children": [child.as_dict() for child in self.children],
            "max_depth": self.max_depth,
        }


class RayTree:
    """The recorder the integrator writes to (in a scalar variant), one tree per camera ray."""

    def __init__(self):
        self.roots: list[RayNode] = []
        self.max_depth = 0  # set by the integrator

    # ---- called by the integrator ----
    def camera(self, ray, channels: int) -> RayNode:
        node = RayNode(
            "camera", 1, floats(ray.o), floats(ray.d), [1.0] * channels, [1.0] * channels, max_depth=self.max_depth
        )
        self.roots.append(node)
        return node

    def child(self, parent: RayNode, kind: str, ray, weight, throughput, depth: int) -> RayNode:
        node = RayNode(
            kind, int(depth), floats(ray.o), floats(ray.d), floats(weight), floats(throughput), max_depth=self.max_depth
        )
        parent.children.append(node)
        return node

    def hit(self, node: RayNode, scene, si) -> None:
        shape = si.shape
        bsdf = shape.bsdf()
        cos_in = float(si.wi.z)  # the incoming direction in the shading frame: > 0 outside
        node.hit = {
            "shape": shape.id() or None,
            "shape_type": type_of(shape),
            "bsdf": bsdf.id() or None,
            "bsdf_type": type_of(bsdf),
            "emitter": type_of(shape.emitter()) if shape.emitter() is not None else None,
            "distance": float(si.t),
            "point": floats(si.p),
            "normal": floats(si.sh_frame.n),
            "side": "entering" if cos_in > 0 else "leaving",
        }

    def term(self, node: RayNode, name: str, value) -> None:
        """``value`` (before beta) added at ``node`` under ``name`` (several add up)."""
        values = floats(value)
        old = node.terms.get(name)
        node.terms[name] = values if old is None else [a + b for a, b in zip(old, values)]
        self._add(node, values)

    def light(self, node: RayNode, emitter, record: dict, radiance, shadow_ray) -> None:
        """One light's share at ``node``: ``record`` (n.l, the parts of f, E, ...) and the
        ``radiance`` it adds (before beta); ``shadow_ray`` the shadow ray cast (or None)."""
        entry = {"light": emitter.id() or None, "light_type": type_of(emitter), **record, "radiance": floats(radiance)}
        node.lights.append(entry)
        self._add(node, floats(radiance))
        if shadow_ray is not None:
            shadow = RayNode(
                "shadow",
                node.depth,
                floats(shadow_ray.o),
                floats(shadow_ray.d),
                entry.get("shadow", [1.0]),
                node.throughput,
            )
            shadow.hit = {
                "light": entry["light"],
                "light_type": entry["light_type"],
                "transmittance": entry.get("shadow"),
            }
            node.children.append(shadow)

    def _add(self, node: RayNode, values: list[float]) -> None:
        beta = node.throughput
        if len(values) == 1 and len(beta) > 1:
            values = values * len(beta)
        added = [b * v for b, v in zip(beta, values)]
        node.contribution = added if node.contribution is None else [a + b for a, b in zip(node.contribution, added)]
