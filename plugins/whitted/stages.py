"""The feature stages: the one render helper behind scripts/stage_*.py, and the contact sheet.

A stage script is a few lines: its docstring says what the stage shows, and it calls
``run_stage(__file__)``, which renders scenes/stages/<NN_name>.xml (named after the script) to
out/<NN_name>.exr and .png and prints the statistics line. ``whitted stages`` renders every stage
and writes a labelled contact sheet, stages in order, each tile titled.
"""

from __future__ import annotations

import argparse
import re
import textwrap
from pathlib import Path

from .errors import WhittedError
from .files import write_whole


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
    from .images import save_render
    from .render import render_file

    image, stats = render_file(scene, size=size, variant=variant)
    save_render(out / f"{scene.stem}.exr", image)
    return image, stats


def run_stage(script: str, argv: list[str] | None = None) -> int:
    """Entry point of scripts/stage_NN_name.py: say what the stage shows, then render its scene
    as ``whitted render`` does (its one-line errors, Ctrl-C and all-or-nothing files included)."""
    from .cli import main

    script_path = Path(script).resolve()
    name = script_path.stem.removeprefix("stage_")
    scene = script_path.parent.parent / "scenes" / "stages" / f"{name}.xml"
    parser = argparse.ArgumentParser(prog=script_path.name, description=f"Render stage {name}.")
    parser.add_argument("--size", help="WIDTHxHEIGHT (default: the scene's)")
    parser.add_argument("--variant", help="Mitsuba variant")
    parser.add_argument("--out", default="out", help="output folder (default out/)")
    args = parser.parse_args(argv)
    print(f"{name}: {stage_title(scene)}", flush=True)
    out = Path(args.out)
    made = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    command = ["render", str(scene), "-o", str(out)]
    command += ["--size", args.size] if args.size else []
    command += ["--variant", args.variant] if args.variant else []
    status = main(command)
    if status != 0 and made and not any(out.iterdir()):
        out.rmdir()  # nothing rendered: no folder either
    return status


def contact_sheet(images: list, titles: list[str], path: Path, columns: int = 4) -> None:
    """Write one PNG: the images in a grid, in order, each titled (matplotlib)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from .images import linear_to_srgb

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
