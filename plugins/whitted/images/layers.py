"""The image split by effect (``whitted render --layers``): its layers read from the channels,
and the titled contact sheets that show them.

The whitted integrator's ``layers`` parameter adds one RGB layer per effect the scene has to the
film (AOVs named ``emitted.R``, ..., ``passthrough.B``; ``name.Y`` in mono). `layers_of` reads
them back from a render's channels; `write_sheet` draws rows of titled tiles (matplotlib), each
image encoded with the one sRGB curve at the render's exposure, so a layer shows how much of
the picture it is, not a stretched copy of itself.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from ..layers import LAYERS
from .atomic import write_whole
from .colour import linear_to_srgb

TITLES = {
    "emitted": "emitted (emitters, background)",
    "ambient": "ambient (first hit)",
    "direct": "direct (first hit's lights)",
    "reflection": "reflection (first branch)",
    "refraction": "refraction (first branch)",
    "passthrough": "pass-through (first branch)",
}


def layers_of(image: np.ndarray, channels) -> dict[str, np.ndarray]:
    """{effect: (H, W, 3) linear} of the layers among ``channels`` (R, G, B: a mono render's Y
    repeated), in the order of LAYERS."""
    names = list(channels)
    out = {}
    for effect in LAYERS:
        picked = [f"{effect}.{c}" for c in "RGB"] if f"{effect}.R" in names else [f"{effect}.Y"] * 3
        if all(name in names for name in picked):
            out[effect] = np.stack([image[..., names.index(name)] for name in picked], axis=-1)
    return out


def colour_of(image: np.ndarray, channels) -> np.ndarray:
    """The render's own (H, W, 3) linear RGB (Y repeated in mono)."""
    names = list(channels)
    picked = ["R", "G", "B"] if "R" in names else ["Y"] * 3
    return np.stack([image[..., names.index(name)] for name in picked], axis=-1)


def share(layer: np.ndarray, image: np.ndarray) -> float:
    """The part of the image's light (the sum of its RGB values) that is in ``layer``."""
    total = float(np.sum(image))
    return float(np.sum(layer)) / total if total > 0 else 0.0


def layer_tiles(image: np.ndarray, channels, title: str) -> list[tuple[np.ndarray, str]]:
    """One row of tiles: the image, then each of its layers titled with its share of the light."""
    colour = colour_of(image, channels)
    tiles = [(colour, title)]
    for effect, layer in layers_of(image, channels).items():
        tiles.append((layer, f"{TITLES[effect]}: {100 * share(layer, colour):.1f} %"))
    return tiles


def write_sheet(
    path: str | Path, rows: list[list[tuple[np.ndarray, str]]], columns: int | None = None, dpi: int = 80
) -> Path:
    """Write one PNG of titled tiles, whole or not at all: ``rows`` of (linear RGB image, title),
    each row on its own line (or the tiles wrapped ``columns`` to a line when given)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if columns is not None:
        tiles = [tile for row in rows for tile in row]
        rows = [tiles[k : k + columns] for k in range(0, len(tiles), columns)]
    width = max(len(row) for row in rows)
    figure, axes = plt.subplots(len(rows), width, figsize=(4 * width, 4.8 * len(rows)), squeeze=False)
    for axis in axes.flat:
        axis.axis("off")
    for row_axes, row in zip(axes, rows):
        for axis, (image, title) in zip(row_axes, row):
            axis.imshow(linear_to_srgb(np.clip(np.asarray(image, dtype=np.float64), 0, None)), interpolation="nearest")
            axis.set_title(textwrap.fill(title, 46), fontsize=9)
    figure.tight_layout()
    path = Path(path)
    try:
        write_whole({path: lambda temp: figure.savefig(temp, dpi=dpi, format="png")}, what=str(path))
    finally:
        plt.close(figure)
    return path


def sheet_path(exr: str | Path) -> Path:
    """Where ``whitted render --layers`` writes the layers' sheet: OUT.layers.png beside OUT.exr."""
    exr = Path(exr)
    return exr.with_name(exr.stem + ".layers.png")
