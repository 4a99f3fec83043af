"""``whitted study``: what each accuracy knob costs in time and buys in error
(`whitted.tools.study`)."""

from __future__ import annotations

import argparse

from ..study.plan import PHYSICAL_SPP
from .options import add_variant
from .running import done, require


def add_parser(commands, name: str, summary: str) -> argparse.ArgumentParser:
    study = commands.add_parser(name, help=summary)
    study.add_argument("scene", metavar="SCENE", help="a scene file, or a shipped scene by name")
    study.add_argument(
        "--size", metavar="WxH", help="WIDTHxHEIGHT of the study (the film's aspect ratio; default the film's)"
    )
    study.add_argument("--out", default="out/study", metavar="DIR", help="folder for study.json/.csv/.md/.png")
    study.add_argument("--repeat", type=int, default=3, metavar="K", help="warm renders per run (the median is kept)")
    add_variant(study)
    study.add_argument(
        "--no-check", action="store_true", help="skip the check of the truth against the reference engine"
    )
    study.add_argument(
        "--physical-spp",
        type=int,
        default=PHYSICAL_SPP,
        metavar="N",
        help="samples per pixel of the path tracer's row (what Whitted's model leaves out); 0 leaves it out",
    )
    return study


def run(args) -> int:
    from pathlib import Path

    require("flip_evaluator", "colour", "matplotlib")
    from ..study.report import verdict_lines
    from ..study.sweep import run_study

    report = run_study(
        args.scene,
        size=args.size,
        out=Path(args.out),
        repeat=args.repeat,
        variant=args.variant,
        check=not args.no_check,
        physical_spp=args.physical_spp,
    )
    done()
    check = report["check"]
    if check:
        print(
            f"truth against the reference engine at {check['width']}x{check['height']}: FLIP "
            f"{check['flip']:.4g}, ΔE2000 mean {check['de2000_mean']:.4g}, mean |diff| {check['mean_abs']:.3g}"
        )
    for line in verdict_lines(report["runs"]):
        print(line)
    names = ("study.json", "study.csv", "study.md", "study.png")
    print(f"wrote {', '.join(str(Path(args.out) / name) for name in names)}")
    return 0
