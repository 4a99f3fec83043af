"""The state of the whitted integrator's walk through a camera ray's tree of branches.

The tree is walked depth first in one loop (`whitted.integrators.whitted`): a lane follows one
child branch and keeps the others on a stack of pending branches (`keep`), and when its branch
ends it resumes the last one kept (`resume`). A `Branch` is what a child carries: its ray, its
weight from the camera (throughput), its depth, and what the passengers carry along it
(`whitted.integrators.passengers`); the `TreeWalk` is a lane's whole state. Choosing between
branches is one `pick` over them. The masks and counters here read the same in the scalar and the
JIT variants, and `spawn` starts a secondary ray off its surface.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import drjit as dr
import mitsuba as mi

RAY_EPSILON = 8.940696716308594e-05  # Mitsuba's math::RayEpsilon: 1500 float32 epsilons
SHADOW_EPSILON = 10 * RAY_EPSILON  # a shadow segment stops this fraction short of the light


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
    carried: dict = field(default_factory=dict)  # passenger name -> what it carries along the branch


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
    carried: dict = field(default_factory=dict)  # what the passengers carry along the followed branch
    gathered: dict = field(default_factory=dict)  # passenger name -> what it gathers over the walk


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


CARRIED = ("ray", "throughput", "depth", "carried")  # what a branch carries, lane by lane


def pick(mask, chosen, other):
    """``chosen`` in lanes ``mask``, ``other`` elsewhere, field by field through dataclasses,
    dicts and lists (``dr.select``). A scalar variant has one lane and ``mask`` is a bool: the one
    or the other, whole (a ray-tree node included, which Dr.Jit cannot select)."""
    if is_jit():
        return dr.select(mask, chosen, other)
    return chosen if mask else other


def carry(mask, source, target) -> None:
    """Set every field a branch carries (`CARRIED`) of ``target`` to ``source``'s in lanes
    ``mask``: a Branch or a TreeWalk either side."""
    for name in CARRIED:
        setattr(target, name, pick(mask, getattr(source, name), getattr(target, name)))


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
                ranked[k] = (pick(here, child, placed), where | here)
        count = one_if(goes) if count is None else count + one_if(goes)
    return ranked
