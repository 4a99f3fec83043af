"""``whitted effects``: what the whitted integrator will simulate for each scene (its Effects
record, `whitted.integrators.effects`)."""

from __future__ import annotations

import argparse

from ...errors import WhittedError
from .options import add_defines, add_variant, defines


def add_parser(commands, name: str, summary: str) -> argparse.ArgumentParser:
    effects = commands.add_parser(
        name,
        help=summary,
        description="Print what the whitted integrator will simulate for each scene (the Effects "
        "record); for a scene whose integrator is a stock one, what whitted would "
        "simulate in Mitsuba's units (--integrator whitted:units=mitsuba).",
    )
    effects.add_argument("scenes", nargs="+", metavar="SCENE")
    add_defines(effects)
    effects.add_argument("--json", action="store_true", help="print the Effects record as JSON")
    add_variant(effects)
    return effects


def run(args) -> int:
    import json
    from dataclasses import asdict

    from ...interrupts import held_interrupts
    from ...render import start

    start(args.variant)
    with held_interrupts():
        import whitted

        import mitsuba as mi

        from ...plugin.classes import is_plugin
        from ...render.stock import plugin_name
        from ...scene.shipped import resolve

    extra = defines(args.defines)
    records = {}
    for path in (str(resolve(scene)) for scene in args.scenes):
        scene = whitted.load_file(path, inspect=False, **extra)
        integrator = scene.integrator()
        note = ""
        if not is_plugin(integrator, "whitted"):
            note = (
                f" (the scene's integrator is {plugin_name(integrator)}: what "
                f"--integrator whitted:units=mitsuba would simulate)"
            )
            integrator = mi.load_dict({"type": "whitted", "units": "mitsuba"}, parallel=False)
        try:
            effects = integrator.inspect(scene)
        except WhittedError as exc:
            raise WhittedError(f"{path}: {exc}") from None
        records[path] = (effects, note, int(scene.sensors()[0].sampler().sample_count()))
    if args.json:
        report = {path: asdict(effects) for path, (effects, _, _) in records.items()}
        print(json.dumps(next(iter(report.values())) if len(report) == 1 else report, indent=2))
        return 0
    for path, (effects, note, spp) in records.items():
        print(
            f"{path}: {', '.join(effects.present()) or 'local shading only'} "
            f"({effects.lights} light{'s' if effects.lights != 1 else ''}; supersampling "
            f"{'on' if effects.supersampling else 'off'}, {spp} sample{'s' if spp != 1 else ''} "
            f"per pixel){note}"
        )
    return 0
