"""``whitted check``: whether a student's own tracer's image of a stage passes, and where it
differs (`whitted.tools.check`): exit status 0 pass, 1 fail, 2 bad input."""

from __future__ import annotations

import argparse

from ...errors import WhittedError
from ..check_limits import DE_LIMIT, MEAN_LIMIT, SHARE_LIMIT
from .options import add_defines, add_variant, defines
from .running import done, require


def add_parser(commands, name: str, summary: str) -> argparse.ArgumentParser:
    check = commands.add_parser(
        name,
        help=summary,
        description=f"Render the stage (or scene) at the image's size with this project's engine and "
        f"say PASS or FAIL: PASS when at most {SHARE_LIMIT * 100:g} % of the pixels "
        f"(at least 1 pixel) are off by more than CIEDE2000 {DE_LIMIT:g} from the colours "
        f"the scene shows within 2/3 of a pixel (supersampled stages: in the 3x3 pixels "
        f"around) and the mean difference is at most {MEAN_LIMIT:g}. Writes where they "
        f"differ as a heat map. Exit status 0 pass, 1 fail, 2 bad input. The tolerances "
        f"and what they were measured on: python -m pydoc whitted.tools.check.",
    )
    check.add_argument("image", metavar="IMAGE", help="your tracer's image: PNG (8-bit sRGB) or EXR")
    check.add_argument("stage_name", nargs="?", metavar="STAGE", help="the stage, as --stage")
    check.add_argument("--stage", metavar="N", help="the stage: 4, 04, 04_shadows or shadows")
    check.add_argument(
        "--scene", metavar="SCENE", help="any scene file (or shipped scene, e.g. hard/tir_slab) instead of a stage"
    )
    add_defines(check, help="set the scene's <default name=NAME> (e.g. -D exponent=10); repeatable")
    check.add_argument(
        "--map", metavar="OUT.png", help="the heat map (default: IMAGE's name with .check.png, beside it)"
    )
    check.add_argument(
        "--linear",
        action="store_true",
        help="read the PNG's values as linear (a tracer that writes its colours without the sRGB curve)",
    )
    check.add_argument("--json", action="store_true", help="print the verdict and its numbers as JSON")
    add_variant(check, help="Mitsuba variant of the stage's render")
    return check


def run(args) -> int:
    """PASS (0) or FAIL (1) of a student's image against a stage (`whitted.tools.check`)."""
    import json

    require("flip_evaluator", "colour", "matplotlib")
    from ..check import check_image, report_lines, stage_scene

    given = [
        (option, value)
        for option, value in (("STAGE", args.stage_name), ("--stage", args.stage), ("--scene", args.scene))
        if value is not None
    ]
    if len(given) != 1:
        raise WhittedError(
            "check: name the stage (--stage 04) or a scene (--scene FILE.xml)"
            if not given
            else f"check: {' and '.join(option for option, _ in given)}: give one of them"
        )
    option, value = given[0]
    if option == "--scene":
        from ...scene.shipped import resolve

        scene, what = resolve(value), f"scene {value}"
    else:
        scene = stage_scene(value)
        what = f"stage {scene.stem}"
    verdict, _, map_path = check_image(
        args.image, scene, extra=defines(args.defines), variant=args.variant, linear=args.linear, map_path=args.map
    )
    done()
    if args.json:
        print(
            json.dumps(
                {"image": str(args.image), "scene": str(scene), **verdict.as_dict(), "map": str(map_path)}, indent=2
            )
        )
    else:
        print("\n".join(report_lines(verdict, args.image, what, map_path)))
    return 0 if verdict.passed else 1
