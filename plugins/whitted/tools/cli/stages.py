"""``whitted stages``: every feature stage rendered, and a titled contact sheet
(`whitted.tools.stages`)."""

from __future__ import annotations

import argparse

from .options import add_variant
from .running import done


def add_parser(commands, name: str, summary: str) -> argparse.ArgumentParser:
    stages = commands.add_parser(name, help=summary)
    stages.add_argument(
        "--scenes", metavar="DIR", help="folder of NN_name.xml stage scenes (default: the shipped stages)"
    )
    stages.add_argument("--out", default="out", metavar="DIR", help="output folder (default out/)")
    stages.add_argument("--size", metavar="WxH", help="WIDTHxHEIGHT for every stage (default: each scene's)")
    stages.add_argument(
        "--layers", action="store_true", help="each stage split by effect too: one row per stage in the sheet"
    )
    add_variant(stages)
    return stages


def run(args) -> int:
    from pathlib import Path

    from ...images.atomic import make_folder
    from ...interrupts import held_interrupts
    from ...render import start
    from ...scene.shipped import stages

    start(args.variant)
    with held_interrupts():
        import matplotlib.pyplot  # noqa: F401  (the contact sheet's, imported whole here)

        from ..stages import render_all

    out = make_folder(args.out)
    sheet = render_all(
        Path(args.scenes) if args.scenes else stages(), out, size=args.size, variant=args.variant, layers=args.layers
    )
    done()
    print(f"wrote {sheet}")
    return 0
