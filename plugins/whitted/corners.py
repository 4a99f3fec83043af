"""Whitted's adaptive supersampling (1980; POV-Ray's method 2): rays at pixel corners, shared.

Rays are cast at the *corners* of the pixels, each corner shared by the four pixels around it:
(W + 1) x (H + 1) rays for the first pass. A pixel whose four corner rays differ by more than the
threshold T (the largest channel difference of their sRGB colours, what a viewer sees) is split
into four sub-pixels, with rays at the five new corners (the edge midpoints, shared with the
neighbour when it splits too, and the centre), and each sub-pixel is tested and split again, down
to ``depth`` levels (depth 2: a 4 x 4 equivalent, 3: 8 x 8). A pixel's value is the area-weighted
mean of its leaves, each leaf the mean of its four corners. Every corner is traced once: the
points live on one grid of (W 2^depth + 1) x (H 2^depth + 1), and each level traces the new
points of the cells it splits, once each.

Exactly: with T >= 1 (no split), each pixel is the mean of its 4 corner rays; with T = 0 every
pixel is split to ``depth``, and its value is the trapezoid rule on its (2^depth + 1)^2 corner
grid (corner weights 1/4, edge 1/2, inner 1, over 4^depth).

The footprint rule (``needed``): a pixel whose texture has more cells or texels across the
pixel than the sub-pixels resolve (`whitted.footprint`: the integrator's ray differentials, carried
through mirrors and glass) is split down to the depth that resolves it (at most ``depth``), even
where its corners agree: the aliasing that a corner test cannot see. A pixel whose texture is
coarse against its footprint is never split for it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import WhittedError


@dataclass
class CornerResult:
    image: np.ndarray   # (H, W, 3) float32 linear RGB
    split: int          # cells split, over all levels
    rays: int           # camera rays cast (every corner once)
    levels: list        # per level: (cells tested, cells split, new points traced)


def contrast(encoded: np.ndarray) -> np.ndarray:
    """(K,) the largest channel difference among a cell's four corner colours (K, 4, 3)."""
    return (encoded.max(axis=1) - encoded.min(axis=1)).max(axis=1)


def render_corners(rays, threshold: float, depth: int, width: int, height: int,
                   needed: np.ndarray | None = None) -> CornerResult:
    """Whitted's adaptive supersampling of a ``width`` x ``height`` film (see the manual).

    ``rays``: a `whitted.supersampling.CameraRays`; ``needed``: (H, W) int, the footprint rule's
    depth per pixel (None: the corners decide alone).
    """
    if not threshold >= 0:
        raise WhittedError(f"--adaptive {threshold}: the threshold must be a number >= 0")
    if not 0 <= depth <= 4:
        raise WhittedError(f"corner depth {depth}: must be 0 to 4 (a 16 x 16 equivalent)")
    scale = 1 << depth                  # fine-grid points per pixel side
    row = width * scale + 1             # fine-grid points per row
    inv_w, inv_h = np.float32(1) / np.float32(width * scale), np.float32(1) / np.float32(height * scale)

    def trace(i, j):
        """(linear, sRGB) of the rays at fine-grid points (i, j)."""
        return rays.radiance_and_seen(i.astype(np.float32) * inv_w, j.astype(np.float32) * inv_h)

    # ---- Level 0: every pixel corner, once ----
    gy, gx = np.mgrid[0:height + 1, 0:width + 1]
    linear, encoded = trace(gx.ravel() * scale, gy.ravel() * scale)
    linear, encoded = linear.reshape(height + 1, width + 1, 3), encoded.reshape(height + 1, width + 1, 3)
    cy, cx = (a.ravel() for a in np.mgrid[0:height, 0:width])
    corners = [(slice(0, -1), slice(0, -1)), (slice(0, -1), slice(1, None)),
               (slice(1, None), slice(0, -1)), (slice(1, None), slice(1, None))]  # TL, TR, BL, BR
    values = np.stack([linear[r, c].reshape(-1, 3) for r, c in corners], axis=1)
    seen = np.stack([encoded[r, c].reshape(-1, 3) for r, c in corners], axis=1)
    traced = (width + 1) * (height + 1)

    image = np.zeros((height * width, 3), dtype=np.float64)
    levels, split_total = [], 0
    for level in range(depth + 1):
        size = scale >> level                       # a cell's side on the fine grid
        pixel = (cy >> level) * width + (cx >> level)
        split = contrast(seen) > threshold if level < depth else np.zeros(len(cx), bool)
        if needed is not None and level < depth:
            split |= needed.ravel()[pixel] > level
        # ---- The leaves: the mean of their corners, weighted by their area ----
        leaf = ~split
        weight = 0.25 / float(4 ** level)
        for c in range(3):
            image[:, c] += np.bincount(pixel[leaf], weights=values[leaf, :, c].sum(axis=1) * weight,
                                       minlength=width * height)
        if not split.any():
            levels.append((len(cx), 0, 0))
            break
        # ---- Split cells: five new corners each, traced once however many cells share them ----
        sx, sy, sv, ss = cx[split] * size, cy[split] * size, values[split], seen[split]
        half = size // 2
        offsets = ((half, 0), (0, half), (half, half), (size, half), (half, size))  # TM LM C RM BM
        ids = np.stack([(sy + dy) * row + (sx + dx) for dx, dy in offsets], axis=1)
        unique, inverse = np.unique(ids, return_inverse=True)
        new_linear, new_seen = trace(unique % row, unique // row)
        inverse = inverse.reshape(ids.shape)
        nv, ns = new_linear[inverse], new_seen[inverse]            # (K, 5, 3)
        traced += len(unique)
        levels.append((len(cx), int(split.sum()), len(unique)))
        split_total += int(split.sum())
        # Children TL, TR, BL, BR, each with its corners TL, TR, BL, BR.
        tl, tr, bl, br = (sv[:, k] for k in range(4))
        tm, lm, ce, rm, bm = (nv[:, k] for k in range(5))
        tls, trs, bls, brs = (ss[:, k] for k in range(4))
        tms, lms, ces, rms, bms = (ns[:, k] for k in range(5))
        values = np.concatenate([np.stack(q, axis=1) for q in (
            (tl, tm, lm, ce), (tm, tr, ce, rm), (lm, ce, bl, bm), (ce, rm, bm, br))])
        seen = np.concatenate([np.stack(q, axis=1) for q in (
            (tls, tms, lms, ces), (tms, trs, ces, rms), (lms, ces, bls, bms), (ces, rms, bms, brs))])
        px, py = cx[split] * 2, cy[split] * 2
        cx = np.concatenate([px, px + 1, px, px + 1])
        cy = np.concatenate([py, py, py + 1, py + 1])
    return CornerResult(image.reshape(height, width, 3).astype(np.float32), split_total, traced, levels)
