"""The feature stages: their titles, and ``whitted stages``'s renders and titled contact sheet.

``whitted stages`` renders every stage (scenes/stages/NN_name.xml, in order) and writes a labelled
contact sheet, each tile titled with the stage's own description (its scene file's first
comment). A stage script (scripts/stage_NN_name.py) renders its one stage through the command
(`whitted.tools.cli.run_stage`).
"""

from __future__ import annotations

import re
import textwrap
from pathlib import Path

from ..errors import WhittedError
from ..images.atomic import write_whole
from ..images.colour import linear_to_srgb
from ..images.save import save_render
from ..render import render_file


def stage_title(scene: Path) -> str:
    """The stage's own one-line description: the scene file's first comment, after 'Stage k of n:'."""
    text = scene.read_text()
    match = re.search(r"Stage \d+ of \d+: (.*?)\.?\s*-->", text, re.S)
    return " ".join(match.group(1).split()) if match else scene.stem


def stage_scenes(folder: Path) -> list[Path]:
    scenes = sorted(folder.glob("[0-9][0-9]_*.xml"))
    if not scenes:
        raise WhittedError(f"{folder}: no stage scenes (NN_name.xml) found")
    return scenes


def render_stage(scene: Path, out: Path, *, size: str | None = None, variant: str | None = None):
    """Render one stage scene to out/<name>.exr + .png; returns (image, stats)."""
    image, stats = render_file(scene, size=size, variant=variant)
    save_render(out / f"{scene.stem}.exr", image)
    return image, stats


def contact_sheet(images: list, titles: list[str], path: Path, columns: int = 4) -> None:
    """Write one PNG: the images in a grid, in order, each titled (matplotlib)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np


    rows = (len(images) + columns - 1) // columns
    figure, axes = plt.subplots(rows, columns, figsize=(4 * columns, 4.8 * rows), squeeze=False)
    for axis in axes.flat:
        axis.axis("off")
    for axis, image, title in zip(axes.flat, images, titles):
        axis.imshow(linear_to_srgb(np.asarray(image)), interpolation="nearest")
        axis.set_title(textwrap.fill(title, 46), fontsize=9)
    figure.tight_layout()
    try:
        write_whole({path: lambda temp: figure.savefig(temp, dpi=80, format="png")})
    finally:
        plt.close(figure)


def render_all(folder: Path, out: Path, *, size: str | None = None, variant: str | None = None,
               echo=print) -> Path:
    """Render every stage scene in ``folder`` into ``out`` and write out/stages.png."""
    out.mkdir(parents=True, exist_ok=True)
    images, titles = [], []
    for scene in stage_scenes(folder):
        image, stats = render_stage(scene, out, size=size, variant=variant)
        echo(f"{scene.stem}: {stats.line()}")
        images.append(image)
        titles.append(f"{scene.stem}: {stage_title(scene)}")
    sheet = out / "stages.png"
    contact_sheet(images, titles, sheet)
    return sheet
