"""Whitted's adaptive supersampling (1980; POV-Ray's method 2): rays at pixel corners, shared.

Rays are cast at the *corners* of the pixels, each corner shared by the four pixels around it:
(W + 1) x (H + 1) rays for the first pass. A pixel whose four corner rays differ by more than the
threshold T (the largest channel difference of their sRGB colours, what a viewer sees) is split
into four sub-pixels, with rays at the five new corners (the edge midpoints, shared with the
neighbour when it splits too, and the centre), and each sub-pixel is tested and split again, down
to ``depth`` levels (depth 2: a 4 x 4 equivalent, 3: 8 x 8). A pixel's value is the area-weighted
mean of its leaves, each leaf the mean of its four corners. Every corner is traced once: the
points of a level live on one grid of (W 2^level + 1) x (H 2^level + 1), and each level traces
the new points of the cells it splits, once each, in one dense launch.

Exactly: with T >= 1 and no footprint rule, each pixel is the mean of its 4 corner rays; with
T = 0 every pixel is split to ``depth``, and its value is the trapezoid rule on its
(2^depth + 1)^2 corner grid (corner weights 1/4, edges 1/2, inside 1, over 4^depth).

The footprint rule (``footprints``): the first pass also measures, through the integrator's ray
cones (`whitted.plugin.footprint`: carried through mirrors and glass), how many texture cells or texels
each corner's footprint covers. A pixel whose corners cover r > 1 is split down to ceil(log2 r)
levels (at most ``depth``) even where its corners agree: the aliasing of a pattern finer than the
corners, which no comparison of them can see. A pixel whose texture is coarse against its
footprint is never split for it.

It runs on the device (llvm or cuda variants): the levels' cells, their tests, the merging of
shared corners and the sums are Dr.Jit kernels, and only the finished image comes to numpy.
"""

from __future__ import annotations

import drjit as dr
import mitsuba as mi
import numpy as np

from ..errors import WhittedError
from ..plugin.footprint import levels_for
from .result import Sampled

# A split cell's five new points, in steps of half its side from its top-left corner:
# top-middle, left-middle, centre, right-middle, bottom-middle.
NEW_POINTS = ((1, 0), (0, 1), (1, 1), (2, 1), (1, 2))
# The corners (top-left, top-right, bottom-left, bottom-right) of its four children (same order),
# as indices into [the parent's four corners, then its five new points].
CHILD_CORNERS = ((0, 4, 5, 6), (4, 1, 6, 7), (5, 6, 2, 8), (6, 7, 8, 3))


def render_corners(rays, threshold: float, depth: int, width: int, height: int, footprints: bool = False) -> Sampled:
    """Whitted's adaptive supersampling of a ``width`` x ``height`` film (see the manual).

    ``rays``: a `whitted.sampling.camera_rays.CameraRays`; ``footprints``: apply the footprint rule.
    """
    if not dr.is_jit_v(mi.Float):
        raise WhittedError("corner supersampling runs on the device: use an llvm or cuda variant")
    if not threshold >= 0:
        raise WhittedError(f"--adaptive {threshold}: the threshold must be a number >= 0")
    if not 0 <= depth <= 4:
        raise WhittedError(f"corner depth {depth}: must be 0 to 4 (a 16 x 16 equivalent)")
    UInt32, Float, Color3f = mi.UInt32, mi.Float, mi.Color3f
    before = rays.integrator.ray_counts()
    scale = 1 << depth  # finest-grid points per pixel side

    # ---- Level 0: every pixel corner, once (and the footprint rule's rates) ----
    corner = dr.arange(UInt32, (width + 1) * (height + 1))
    gx, gy = corner % (width + 1), corner // (width + 1)
    values, colours, rates = rays.trace_points(gx * scale, gy * scale, scale, footprints)
    traced = (width + 1) * (height + 1)
    # A cell is its position (cx, cy) at its level and the ids of its four corners (top-left,
    # top-right, bottom-left, bottom-right) in `values` / `colours`, which grow by each level's
    # new points: the levels move indices, never colours.
    cell = dr.arange(UInt32, width * height)
    cx, cy = cell % width, cell // width
    top_left = cy * (width + 1) + cx
    ids = [top_left, top_left + 1, top_left + width + 1, top_left + width + 2]
    needed = None
    if footprints:  # per pixel: the levels its corners' footprints need
        worst = dr.maximum(
            dr.maximum(dr.gather(Float, rates, ids[0]), dr.gather(Float, rates, ids[1])),
            dr.maximum(dr.gather(Float, rates, ids[2]), dr.gather(Float, rates, ids[3])),
        )
        needed = levels_for(worst, depth)
    dr.eval(cx, cy, ids, needed)

    image = [dr.zeros(Float, width * height) for _ in range(3)]
    levels, split_total, for_texture = [], 0, 0
    for level in range(depth + 1):
        count = dr.width(cx)
        pixel = (cy >> level) * width + (cx >> level)

        # ---- Split where the corners differ, or where the footprint rule says ----
        seen = [dr.gather(Color3f, colours, k) for k in ids]
        top = dr.maximum(dr.maximum(seen[0], seen[1]), dr.maximum(seen[2], seen[3]))
        bottom = dr.minimum(dr.minimum(seen[0], seen[1]), dr.minimum(seen[2], seen[3]))
        split = dr.full(mi.Bool, False, count)
        if level < depth:
            split = (dr.max(top - bottom) > threshold) | (threshold <= 0)  # T = 0 splits every cell
            if needed is not None:
                by_texture = dr.gather(UInt32, needed, pixel) > level
                if level == 0:
                    for_texture = int(dr.count(by_texture & ~split)[0])
                split |= by_texture

        # ---- The leaves: the mean of their corners, weighted by their area ----
        mean = sum((dr.gather(Color3f, values, k) for k in ids[1:]), dr.gather(Color3f, values, ids[0]))
        weight = 0.25 / float(4**level)
        for c in range(3):
            dr.scatter_reduce(dr.ReduceOp.Add, image[c], mean[c] * weight, pixel, ~split)
        dr.eval(image)
        parents = dr.compress(split)
        splitting = dr.width(parents)
        if splitting == 0:
            levels.append((count, 0, 0))
            break

        # ---- The split cells' new corners, each traced once however many cells share it ----
        half = scale >> (level + 1)  # half a cell's side, on the finest grid
        row = width * (1 << (level + 1)) + 1  # points per row of the next level's grid
        lane = dr.arange(UInt32, 5 * splitting)
        parent, which = dr.gather(UInt32, parents, lane // 5), lane % 5
        dx = dr.select(which == 3, 2, dr.select(which == 1, 0, 1))
        dy = dr.select(which == 0, 0, dr.select(which == 4, 2, 1))
        i = (dr.gather(UInt32, cx, parent) * 2 + dx) * half  # on the finest grid
        j = (dr.gather(UInt32, cy, parent) * 2 + dy) * half
        point = (j // half) * row + i // half  # on the next level's grid
        owner = dr.full(UInt32, 0xFFFFFFFF, row * (height * (1 << (level + 1)) + 1))
        dr.scatter_reduce(dr.ReduceOp.Min, owner, lane, point)
        first = dr.gather(UInt32, owner, point) == lane
        unique = dr.compress(first)
        rank = dr.prefix_sum(dr.select(first, UInt32(1), UInt32(0)))  # exclusive
        new_values, new_colours, _ = rays.trace_points(
            dr.gather(UInt32, i, unique), dr.gather(UInt32, j, unique), scale
        )
        base = dr.width(values)  # the new points' ids follow the ones traced before
        new_id = base + dr.gather(UInt32, rank, dr.gather(UInt32, owner, point))  # per lane
        values, colours = append(values, new_values), append(colours, new_colours)
        traced += dr.width(unique)
        levels.append((count, splitting, dr.width(unique)))
        split_total += splitting

        # ---- Their four children each: corners from the parent's and the new points ----
        child = dr.arange(UInt32, 4 * splitting)
        mother, quarter = child // 4, child % 4
        of = dr.gather(UInt32, parents, mother)
        known = [dr.gather(UInt32, k, of) for k in ids]  # 0..3
        known += [dr.gather(UInt32, new_id, mother * 5 + w) for w in range(5)]  # 4..8
        ids = []
        for k in range(4):  # the child's corner k, by its quarter (CHILD_CORNERS)
            choice = known[CHILD_CORNERS[3][k]]
            for q in (2, 1, 0):
                choice = dr.select(quarter == q, known[CHILD_CORNERS[q][k]], choice)
            ids.append(choice)
        cx = dr.gather(UInt32, cx, of) * 2 + (quarter & 1)
        cy = dr.gather(UInt32, cy, of) * 2 + (quarter >> 1)
        dr.eval(cx, cy, ids, values, colours)

    result = np.stack([np.array(channel) for channel in image], axis=-1).reshape(height, width, 3)
    # (every corner traced once: ``traced`` camera rays, which the integrator counted too)
    return Sampled(
        result.astype(np.float32),
        2**depth,
        rays=rays.counted_since(before),
        split_cells=split_total,
        for_texture=for_texture,
        levels=levels,
    )


def append(first, second):
    """Two Dr.Jit arrays of one type, end to end."""
    out = dr.zeros(type(first), dr.width(first) + dr.width(second))
    dr.scatter(out, first, dr.arange(mi.UInt32, dr.width(first)))
    dr.scatter(out, second, dr.arange(mi.UInt32, dr.width(second)) + dr.width(first))
    return out
