"""Adaptive supersampling (POV-Ray's method 1; Mitsuba has none), at the sub-cell centres.

Uniform n x n supersampling needs nothing of ours: the stratified sampler with jitter off and a box
filter puts Mitsuba's samples at the sub-cell centres (``--aa N``). Adaptive supersampling:

1. one ray through every pixel centre;
2. a pixel is *refined* when its colour differs from one of its four neighbours by more than the
   threshold T (both pixels of such a pair are refined): its value is replaced by the mean of n x n
   rays through its sub-cell centres ((i + 0.5) / n, (j + 0.5) / n).

The difference of two colours is the largest channel difference of their sRGB-encoded values,
clamped to [0, 1] (`whitted.sampling.seen`): what a viewer sees, so dark and bright edges count
alike. T = 0 refines every pixel (uniform n x n); a T above every difference (1 or more) refines
none (one ray per pixel).

3. optionally (``recurse=T2``) once more inside refined pixels: a sub-cell whose ray differs from
   a neighbouring sub-cell's (same pixel) by more than T2 gets the mean of 2 x 2 rays at the
   centres of its quarters instead. Edges crossing a pixel get 2n x 2n density where they run,
   flat parts of the pixel keep n x n. What neither level can see: a pixel whose one ray matches
   its neighbours while its area does not (a far, aliased checker), which the footprint rule
   (``footprints``) refines.

Every pass casts its rays through one `whitted.sampling.camera_rays.CameraRays`; both levels'
masks are one function, `differs_from_a_neighbour`. What each costs is in docs/accuracy.md.
"""

from __future__ import annotations

import numpy as np

from ..errors import WhittedError
from .camera_rays import CameraRays, camera_rays_for, render_pixels
from .result import Sampled
from .seen import seen


def differs_from_a_neighbour(colours: np.ndarray, threshold: float) -> np.ndarray:
    """(..., H, W) bool: the cells of an (..., H, W, 3) grid of sRGB colours whose largest channel
    difference from one of their 4 neighbours exceeds ``threshold`` (both cells of such a pair);
    every cell for a threshold of 0 or less."""
    if threshold <= 0:
        return np.ones(colours.shape[:-1], dtype=bool)
    planes = np.moveaxis(np.asarray(colours), -1, 0)  # channel first: each comparison is elementwise
    mask = np.zeros(colours.shape[:-1], dtype=bool)
    for axis in (-2, -1):  # rows, columns
        count = planes.shape[axis]
        behind, ahead = [slice(None)] * planes.ndim, [slice(None)] * planes.ndim
        behind[axis], ahead[axis] = slice(0, count - 1), slice(1, count)
        step = np.abs(planes[tuple(ahead)] - planes[tuple(behind)])
        edge = (step[0] > threshold) | (step[1] > threshold) | (step[2] > threshold)
        mask[tuple(ahead[1:])] |= edge
        mask[tuple(behind[1:])] |= edge
    return mask


def refine_mask(image: np.ndarray, threshold: float) -> np.ndarray:
    """(H, W) bool: pixels whose sRGB colour differs from a 4-neighbour's by more than threshold."""
    return differs_from_a_neighbour(seen(image), threshold)


def split_cells(cells: np.ndarray, threshold: float) -> np.ndarray:
    """(K, n, n) bool: sub-cells whose sRGB colour differs from a 4-neighbour's in its pixel by
    more than ``threshold`` (the same test as `refine_mask`, one level down; 0 splits all)."""
    return differs_from_a_neighbour(seen(cells), threshold)


def render_split_cells(rays: CameraRays, xs, ys, cells: np.ndarray, split: np.ndarray, *, seed: int = 0) -> np.ndarray:
    """``cells`` (K, n, n, 3) with each split sub-cell replaced by the mean of 2 x 2 rays at the
    centres of its quarters (which are sub-cell centres of a 2n x 2n grid)."""
    k, row, col = np.nonzero(split)
    if len(k) == 0:
        return cells
    cells = cells.copy()
    cells[k, row, col] = rays.trace(xs[k], ys[k], 2 * col, 2 * row, 2 * cells.shape[1], 2, seed=seed)
    return cells


# ---- Adaptive supersampling ----


def render_adaptive(
    scene,
    threshold: float,
    n: int,
    width: int,
    height: int,
    recurse: float | None = None,
    integrator=None,
    footprints: bool = False,
) -> Sampled:
    """One ray per pixel, then n x n where `refine_mask` says (see the module's manual).

    ``recurse``: once more inside refined pixels: a sub-cell whose ray differs from a
    neighbouring sub-cell's by more than ``recurse`` gets 2 x 2 rays instead (`split_cells`).
    ``integrator``: a whitted integrator to render with instead of the scene's own.
    ``footprints``: the footprint rule as well: a pixel whose centre ray's footprint covers
    more than one texture cell or texel (`whitted.plugin.footprint`) is refined however its
    neighbours compare.
    """
    if not threshold >= 0:  # also refuses NaN
        raise WhittedError(f"--adaptive {threshold}: the threshold must be a number >= 0")
    if recurse is not None and not recurse >= 0:
        raise WhittedError(f"--recurse {recurse}: the threshold must be a number >= 0")
    if n < 1:
        raise WhittedError(f"--aa {n}: must be at least 1 (n x n rays per refined pixel)")
    rays = camera_rays_for(scene, integrator, width, height)

    # ---- One ray per pixel ----
    ys, xs = np.mgrid[0:height, 0:width]
    first = rays.trace(xs.ravel(), ys.ravel(), 0, 0, 1, 1, footprints=footprints)
    image = (first[0] if footprints else first).reshape(height, width, 3)

    # ---- n x n where a neighbour differs (or the footprint rule says) ----
    mask = refine_mask(image, threshold)
    for_texture = 0
    if footprints:
        by_texture = first[1].reshape(height, width) > 1.0
        for_texture = int((by_texture & ~mask).sum())
        mask |= by_texture
    refined, split_count = int(mask.sum()), 0
    if refined and n > 1:
        ry, rx = np.nonzero(mask)
        seed = width * height
        if recurse is None:
            image[ry, rx] = render_pixels(rays, rx, ry, n, seed=seed)
        else:
            # ---- 2 x 2 in the sub-cells where a neighbouring sub-cell differs ----
            cells = render_pixels(rays, rx, ry, n, seed=seed, samples=True)
            split = split_cells(cells, recurse)
            split_count = int(split.sum())
            cells = render_split_cells(rays, rx, ry, cells, split, seed=seed * (1 + n * n))
            image[ry, rx] = cells.mean(axis=(1, 2), dtype=np.float64)
    return Sampled(
        image.astype(np.float32),
        n,
        rays=rays.integrator.ray_counts(),
        refined_pixels=refined,
        split_subcells=split_count,
        for_texture=for_texture,
    )
