"""What the study runs: the truth's settings, each knob's values, and one `Setting` per run."""

from __future__ import annotations

from dataclasses import dataclass

from ...errors import WhittedError
from ...render.options import size_overrides

TRUTH = {"n": 16, "max_depth": 16, "min_weight": 0.0}
CHECK_SIDE = 48  # pixels of the larger side of the truth's check against the reference engine
SWEEPS = {
    "aa": [1, 2, 3, 4, 6, 8],
    "adaptive": [0.3, 0.1, 0.03, 0.01, 0.003],
    "recursive": [0.1, 0.03, 0.01, 0.003],
    "footprint": [0.3, 0.1, 0.03],
    "corners 4x4": [0.3, 0.1, 0.03, 0.01],
    "corners 8x8": [0.3, 0.1, 0.03, 0.01],
    "corners 8x8 + footprint": [0.3, 0.1, 0.03],
    "max_depth": list(range(1, 11)),
    "min_weight": [0.0, 1 / 1024, 1 / 256, 1 / 64, 1 / 16],
    "size": [0.5, 1.0, 2.0],
}
# What each supersampling knob renders (the others are uniform n x n from the scene's settings).
ADAPTIVE_KNOBS = {
    "adaptive": "neighbours, one level: 4 x 4 where a pixel's centre differs from a neighbour's by > T",
    "recursive": "neighbours, two levels: and 2 x 2 in the sub-cells that differ by > 10 T",
    "footprint": "neighbours, two levels, and the footprint rule (whitted.plugin.footprint)",
    "corners 4x4": "Whitted's corners (whitted.sampling.corners), 2 levels: split where corners differ by > T",
    "corners 8x8": "Whitted's corners, 3 levels",
    "corners 8x8 + footprint": "Whitted's corners, 3 levels, and the footprint rule",
}
ADAPTIVE_N = 4
PHYSICAL_SPP = 256  # samples per pixel of the physical model's row (path, jittered)
RECURSE_FACTOR = 10  # the recursive series' second-level threshold: 10 T


@dataclass
class Setting:
    """One configuration of the knobs."""

    n: int
    max_depth: int
    min_weight: float
    width: int
    height: int
    adaptive: float | None = None  # threshold; None: uniform n x n
    recurse: float | None = None  # adaptive's second-level threshold; None: one level
    corners: int | None = None  # Whitted's corner scheme, this many levels (None: neighbours)
    footprints: bool = False  # the footprint rule as well


def study_size(film: tuple[int, int], size: str | None) -> tuple[int, int]:
    """The study's image size: --size, which must keep the film's aspect ratio, or the film's."""
    if size is None:
        return film
    chosen = size_overrides(size)
    width, height = chosen["width"], chosen["height"]
    if abs(width * film[1] - height * film[0]) > max(film):  # within a pixel of the film's shape
        raise WhittedError(
            f"--size {size}: the study keeps the scene's aspect ratio "
            f"{film[0]}:{film[1]} (the camera's field of view depends on it)"
        )
    return width, height


def settings_of(base: Setting) -> list[tuple[str, float, Setting]]:
    """(knob, value, setting) of every run: each knob alone from the scene's own settings."""
    runs = []
    for n in SWEEPS["aa"]:
        runs.append(("aa", n, Setting(n, base.max_depth, base.min_weight, base.width, base.height)))
    for threshold in SWEEPS["adaptive"]:
        runs.append(
            (
                "adaptive",
                threshold,
                Setting(ADAPTIVE_N, base.max_depth, base.min_weight, base.width, base.height, threshold),
            )
        )
    for threshold in SWEEPS["recursive"]:
        runs.append(
            (
                "recursive",
                threshold,
                Setting(
                    ADAPTIVE_N,
                    base.max_depth,
                    base.min_weight,
                    base.width,
                    base.height,
                    threshold,
                    RECURSE_FACTOR * threshold,
                ),
            )
        )
    for threshold in SWEEPS["footprint"]:
        runs.append(
            (
                "footprint",
                threshold,
                Setting(
                    ADAPTIVE_N,
                    base.max_depth,
                    base.min_weight,
                    base.width,
                    base.height,
                    threshold,
                    RECURSE_FACTOR * threshold,
                    footprints=True,
                ),
            )
        )
    for knob, depth, footprints in (
        ("corners 4x4", 2, False),
        ("corners 8x8", 3, False),
        ("corners 8x8 + footprint", 3, True),
    ):
        for threshold in SWEEPS[knob]:
            runs.append(
                (
                    knob,
                    threshold,
                    Setting(
                        2**depth,
                        base.max_depth,
                        base.min_weight,
                        base.width,
                        base.height,
                        threshold,
                        corners=depth,
                        footprints=footprints,
                    ),
                )
            )
    for depth in SWEEPS["max_depth"]:
        runs.append(("max_depth", depth, Setting(base.n, depth, base.min_weight, base.width, base.height)))
    for weight in SWEEPS["min_weight"]:
        runs.append(("min_weight", weight, Setting(base.n, base.max_depth, weight, base.width, base.height)))
    for factor in SWEEPS["size"]:
        runs.append(
            (
                "size",
                factor,
                Setting(
                    base.n,
                    base.max_depth,
                    base.min_weight,
                    max(1, round(base.width * factor)),
                    max(1, round(base.height * factor)),
                ),
            )
        )
    return runs
