"""The ``whitted`` command.

    whitted render SCENE [-o OUT.exr] [--size WxH] [--spp N | --aa N] [--adaptive T]
                         [--recurse T2] [--max-depth D] [--variant V] [--engine mitsuba|reference]
    whitted stages [--scenes DIR] [--out DIR] [--size WxH] [--variant V]
    whitted effects SCENE [--json] [--variant V]
    whitted compare A.exr B.exr [--json] [--map OUT.png] [--max-flip X] [--max-de X]
    whitted study SCENE [--size WxH] [--out DIR] [--repeat K] [--variant V]

``render`` writes OUT.exr (linear float32) and OUT.png (sRGB 8-bit) beside it (default
out/<scene name>.exr), each under a temporary name then renamed, and prints one statistics line.
``stages`` renders every feature stage and writes a titled contact sheet, out/stages.png.
``effects`` prints what the whitted integrator will simulate for the scene.
``compare`` prints the error metrics between two renders (`whitted.compare`).
``study`` sweeps the accuracy knobs and writes what each costs and buys (`whitted.study`).

A mistake in the input (file, element, parameter, option) is one line on stderr and exit status 2;
Ctrl-C is exit status 130. Neither leaves a partial output file.
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from pathlib import Path

from . import compare, study
from .errors import WhittedError


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="whitted", description="A classic Whitted ray tracer on Mitsuba 3.")
    commands = parser.add_subparsers(dest="command", required=True)

    render = commands.add_parser("render", help="render a scene to EXR + PNG")
    render.add_argument("scene", help="Mitsuba XML scene file")
    render.add_argument("-o", "--output", help="output .exr (the .png is written beside it); "
                                               "default out/<scene name>.exr")
    render.add_argument("--size", help="image size WIDTHxHEIGHT (overrides the scene's width/height)")
    render.add_argument("--spp", type=int, help="samples per pixel (overrides the scene's spp)")
    render.add_argument("--aa", type=int, help="n: n x n supersampling at the sub-cell centres (spp = n^2)")
    render.add_argument("--adaptive", type=float, metavar="T",
                        help="adaptive supersampling: 1 ray per pixel, then n x n (--aa N, default the "
                             "scene's or 4) where a pixel's sRGB colour differs from a neighbour's by more "
                             "than T (0 refines all)")
    render.add_argument("--recurse", type=float, metavar="T2",
                        help="with --adaptive: once more inside refined pixels, 2x2 rays in each sub-cell "
                             "that differs from a neighbouring one by more than T2")
    render.add_argument("--max-depth", type=int, help="surface interactions per branch (overrides max_depth)")
    render.add_argument("--variant", help="Mitsuba variant (default: cuda_ad_rgb with a GPU, else llvm_ad_rgb)")
    render.add_argument("--engine", default="mitsuba", choices=("mitsuba", "reference"),
                        help="mitsuba (the plugins) or reference (the numpy tracer)")
    render.add_argument("--integrator", metavar="NAME[:key=value,...]",
                        help="render with this Mitsuba integrator instead of the scene's, e.g. "
                             "path, path:max_depth=8, volpath, direct")

    stages = commands.add_parser("stages", help="render every feature stage and a contact sheet")
    stages.add_argument("--scenes", default="scenes/stages", help="folder of NN_name.xml stage scenes")
    stages.add_argument("--out", default="out", help="output folder (default out/)")
    stages.add_argument("--size", help="WIDTHxHEIGHT for every stage (default: each scene's)")
    stages.add_argument("--variant")

    effects = commands.add_parser("effects", help="print the effects the integrator will simulate")
    effects.add_argument("scene")
    effects.add_argument("--json", action="store_true", help="print the Effects record as JSON")
    effects.add_argument("--variant")

    compare.add_parser(commands)
    study.add_parser(commands)
    return parser


def _default_output(scene: str) -> Path:
    out = Path("out")
    out.mkdir(exist_ok=True)
    return out / (Path(scene).stem + ".exr")


def command_render(args) -> int:
    from .images import output_paths, save_render
    from .render import render_file

    output = Path(args.output) if args.output else _default_output(args.scene)
    output_paths(output)  # check the name and folder before spending time on the render
    if args.engine == "mitsuba":
        _use_mitsuba(args.variant)
    image, stats = render_file(args.scene, size=args.size, spp=args.spp, aa=args.aa,
                               max_depth=args.max_depth, variant=args.variant, engine=args.engine,
                               adaptive=args.adaptive, recurse=args.recurse,
                               integrator=args.integrator)
    exr, png = save_render(output, image)
    print(f"wrote {exr} and {png}")
    print(stats.line())
    return 0


def command_stages(args) -> int:
    from .stages import render_all

    _use_mitsuba(args.variant)
    sheet = render_all(Path(args.scenes), Path(args.out), size=args.size, variant=args.variant)
    print(f"wrote {sheet}")
    return 0


def command_effects(args) -> int:
    _use_mitsuba(args.variant)
    from .loading import load_scene

    scene = load_scene(args.scene)
    from .registry import is_plugin

    integrator = scene.integrator()
    if not is_plugin(integrator, "whitted"):
        raise WhittedError(f"{args.scene}: the scene's integrator is not 'whitted'")
    effects = integrator.prepare(scene)
    if args.json:
        from dataclasses import asdict

        print(json.dumps(asdict(effects), indent=2))
    else:
        print(f"{args.scene}: {', '.join(effects.present()) or 'local shading only'} "
              f"({effects.lights} light{'s' if effects.lights != 1 else ''})")
    return 0


def _show_warning(message, category, filename, lineno, file=None, line=None):
    print(f"whitted: warning: {message}", file=sys.stderr)


COMMANDS = {"render": command_render, "stages": command_stages, "effects": command_effects,
            "compare": compare.run, "study": study.run}


def _use_mitsuba(variant: str | None) -> None:
    """Choose the variant, register the plugins, and keep Mitsuba's own log to errors: our
    messages say what matters, once, in one line."""
    import mitsuba as mi

    import whitted

    whitted.register(variant)
    mi.set_log_level(mi.LogLevel.Error)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    with warnings.catch_warnings():
        warnings.simplefilter("always", RuntimeWarning)
        warnings.showwarning = _show_warning
        try:
            return COMMANDS[args.command](args)
        except WhittedError as exc:
            print(f"whitted: error: {exc}", file=sys.stderr)
            return 2
        except KeyboardInterrupt:
            print("whitted: interrupted", file=sys.stderr)
            return 130


if __name__ == "__main__":
    sys.exit(main())
