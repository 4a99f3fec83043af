"""``whitted explain``: why a pixel is its colour, the ray tree of its camera rays
(`whitted.tools.explain`)."""

from __future__ import annotations

import argparse

from ...errors import WhittedError
from .options import add_defines, defines
from .running import done, require


def add_parser(commands, name: str, summary: str) -> argparse.ArgumentParser:
    explain = commands.add_parser(
        name,
        help=summary,
        description="Print the ray tree of one pixel's camera rays: every ray (camera, reflected, "
        "refracted, pass-through, shadow), what it hit, the terms it added (ambient, "
        "each light's n.l, shadow, diffuse and specular parts) and its contribution; "
        "the contributions sum to the pixel. Traced by the whitted integrator itself, "
        "in the scalar variant.",
    )
    explain.add_argument("scene", metavar="SCENE", help="a scene file, or a shipped scene by name")
    explain.add_argument(
        "--pixel", required=True, metavar="X,Y", help="the pixel, 0-based from the top left (as an image viewer counts)"
    )
    add_defines(explain)
    explain.add_argument("--size", metavar="WxH", help="image size WIDTHxHEIGHT (the pixel is of this size)")
    explain.add_argument("--spp", type=int, metavar="N", help="samples per pixel (n x n camera rays)")
    explain.add_argument("--aa", type=int, metavar="N", help="n: n x n camera rays at the sub-cell centres")
    explain.add_argument("--max-depth", type=int, metavar="D", help="surface interactions per branch")
    explain.add_argument("--json", action="store_true", help="print the trees as JSON")
    explain.add_argument("--plot", metavar="OUT.png", help="draw one camera ray's tree to a PNG")
    explain.add_argument(
        "--ray", type=int, default=1, metavar="K", help="with --plot: which camera ray's tree (1 = the first, default)"
    )
    return explain


def run(args) -> int:
    from pathlib import Path

    from ...images.atomic import check_folder
    from ...interrupts import held_interrupts
    from ...render import start
    from ...render.options import read_options

    with held_interrupts():
        from .. import explain

    plot = None
    if args.plot is not None:
        plot = Path(args.plot)
        if plot.suffix.lower() != ".png":
            raise WhittedError(f"--plot {plot}: the tree is drawn as PNG; name it *.png")
        check_folder(plot, f"--plot {plot}")
        require("matplotlib")
    options = read_options(
        args.scene, size=args.size, spp=args.spp, aa=args.aa, max_depth=args.max_depth, extra=defines(args.defines)
    )
    start(explain.VARIANT)
    explanation = explain.explain(options, args.pixel)
    count = len(explanation.rays)
    if not 1 <= args.ray <= count:
        raise WhittedError(
            f"--ray {args.ray}: the pixel has {count} camera ray{'s' if count > 1 else ''} (1 to {count})"
        )
    if plot is not None:
        explain.plot(explanation, plot, args.ray - 1)
    done()
    print(explain.as_json(explanation) if args.json else explain.text(explanation))
    if plot is not None and not args.json:
        print(f"wrote {plot}")
    return 0
