"""The feature stages: their titles, and ``whitted stages``'s renders and titled contact sheet.

``whitted stages`` renders every stage (scenes/stages/NN_name.xml, in order) and writes a labelled
contact sheet, each tile titled with the stage's own description (its scene file's first
comment). A stage script (scripts/stage_NN_name.py) renders its one stage through the command
(`whitted.tools.cli.run_stage`).
"""

from __future__ import annotations

import re
from pathlib import Path

from ..errors import WhittedError
from ..images.layers import colour_of, layer_tiles, write_sheet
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


def render_stage(scene: Path, out: Path, *, size: str | None = None, variant: str | None = None, layers: bool = False):
    """Render one stage scene to out/<name>.exr + .png (with ``layers``: the EXR holds the image
    split by effect too); returns (image, stats)."""
    image, stats = render_file(scene, size=size, variant=variant, layers=layers)
    save_render(out / f"{scene.stem}.exr", image, channels=stats.channels)
    return image, stats


def render_all(
    folder: Path, out: Path, *, size: str | None = None, variant: str | None = None, layers: bool = False, echo=print
) -> Path:
    """Render every stage scene in ``folder`` into ``out`` and write out/stages.png: a grid of
    the stages, each titled, or with ``layers`` one row per stage, its image and its layers."""
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for scene in stage_scenes(folder):
        image, stats = render_stage(scene, out, size=size, variant=variant, layers=layers)
        echo(f"{scene.stem}: {stats.line()}")
        title = f"{scene.stem}: {stage_title(scene)}"
        rows.append(
            layer_tiles(image, stats.channels, title) if layers else [(colour_of(image, stats.channels), title)]
        )
    sheet = out / "stages.png"
    write_sheet(sheet, rows, columns=None if layers else 4)
    return sheet
