"""What every sampling strategy returns: `Sampled`, one result type for uniform n x n, adaptive
supersampling, Whitted's corners and the strips of a large film."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Sampled:
    image: np.ndarray  # (H, W, C) float32 linear, its channels named in ``channels``
    n: int  # rays across a pixel (refined pixels: n x n of them)
    channels: tuple = ("R", "G", "B")
    rays: dict | None = None  # rays cast by kind (the whitted integrator's counts), or None
    refined_pixels: int | None = None  # adaptive: pixels given n x n rays (None: every pixel had them)
    split_subcells: int = 0  # adaptive's second level: sub-cells given 2 x 2 rays
    split_cells: int | None = None  # Whitted's corners: cells split, over all levels
    for_texture: int = 0  # pixels the footprint rule refined or split alone
    levels: list = field(default_factory=list)  # Whitted's corners, per level: (tested, split, new points)
