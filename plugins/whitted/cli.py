"""The ``whitted`` command: every command's options, here in one place.

    whitted render SCENE [SCENE ...] [-o OUT.exr | -o DIR] [-D NAME=VALUE ...] [--size WxH]
                         [--spp N | --aa N] [--adaptive T [--recurse T2 | --corners D]
                         [--footprints]] [--max-depth D]
                         [-t THREADS] [--variant V] [--engine mitsuba|reference]
                         [--integrator NAME[:key=value,...]]
    whitted stages [--scenes DIR] [--out DIR] [--size WxH] [--variant V]
    whitted effects SCENE [--json] [--variant V]
    whitted compare A.exr B.exr [--json] [--map OUT.png] [--max-flip X] [--max-de X]
    whitted study SCENE [--size WxH] [--out DIR] [--repeat K] [--variant V] [--physical-spp N]
    whitted --version

``render`` writes OUT.exr (linear float32, with what made it as header attributes) and OUT.png
(sRGB 8-bit) beside it (default out/<scene name>.exr), each written whole before it is renamed
into place, and prints one statistics line per scene. As with Mitsuba's own ``mitsuba`` command,
``-D name=value`` sets any ``<default>`` of the scene and ``-t`` the number of threads.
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
import time
import warnings
from pathlib import Path

from .errors import WhittedError


def parser() -> argparse.ArgumentParser:
    main = argparse.ArgumentParser(prog="whitted", description="A classic Whitted ray tracer on Mitsuba 3.")
    main.add_argument("--version", action=VersionAction, help="show the versions and exit")
    commands = main.add_subparsers(dest="command", required=True)

    render = commands.add_parser("render", help="render scenes to EXR + PNG")
    render.add_argument("scenes", nargs="+", metavar="SCENE", help="Mitsuba XML scene file(s)")
    render.add_argument("-o", "--output", help="output .exr (the .png is written beside it), or a folder "
                                               "for several scenes; default out/<scene name>.exr")
    render.add_argument("-D", dest="defines", action="append", default=[], metavar="NAME=VALUE",
                        help="set the scene's <default name=NAME> (as mitsuba -D does); repeatable")
    render.add_argument("--size", help="image size WIDTHxHEIGHT (the scene's width/height, or resx/resy)")
    render.add_argument("--spp", type=int, help="samples per pixel (the scene's spp, or the sampler's count)")
    render.add_argument("--aa", type=int, help="n: n x n supersampling at the sub-cell centres (spp = n^2)")
    render.add_argument("--adaptive", type=float, metavar="T",
                        help="adaptive supersampling: 1 ray per pixel, then n x n (--aa N, default the "
                             "scene's or 4) where a pixel's sRGB colour differs from a neighbour's by more "
                             "than T (0 refines all)")
    render.add_argument("--recurse", type=float, metavar="T2",
                        help="with --adaptive: once more inside refined pixels, 2x2 rays in each sub-cell "
                             "that differs from a neighbouring one by more than T2")
    render.add_argument("--corners", type=int, metavar="D",
                        help="with --adaptive: Whitted's own scheme, rays at shared pixel corners, "
                             "cells split where their corners differ by more than T, D levels (2: a "
                             "4x4 equivalent, 3: 8x8)")
    render.add_argument("--footprints", action="store_true",
                        help="with --adaptive: also refine where a pixel's footprint covers more than "
                             "one texture cell or texel (the aliasing no comparison of rays sees)")
    render.add_argument("--max-depth", type=int, help="surface interactions per branch (overrides max_depth)")
    render.add_argument("-t", "--threads", type=int, help="number of CPU threads (default: all cores)")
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

    compare = commands.add_parser(
        "compare", help="compare two EXR renders (FLIP, CIEDE2000, RMSE, ...)",
        description="Compare two linear EXR images of one size: A is the reference, B the test.")
    compare.add_argument("a", metavar="A.exr", help="reference image")
    compare.add_argument("b", metavar="B.exr", help="image to compare with it")
    compare.add_argument("--json", action="store_true", help="print the metrics as JSON")
    compare.add_argument("--map", metavar="OUT.png", help="write the per-pixel FLIP error as a heat-map PNG")
    compare.add_argument("--max-flip", type=float, metavar="X",
                         help="exit status 1 when the mean FLIP error exceeds X")
    compare.add_argument("--max-de", type=float, metavar="X",
                         help="exit status 1 when the mean CIEDE2000 difference exceeds X")

    from .study import PHYSICAL_SPP

    study = commands.add_parser("study", help="what each accuracy knob costs in time and buys in error")
    study.add_argument("scene")
    study.add_argument("--size", help="WIDTHxHEIGHT of the study (the film's aspect ratio; default the film's)")
    study.add_argument("--out", default="out/study", help="folder for study.json/.csv/.md/.png")
    study.add_argument("--repeat", type=int, default=3, help="warm renders per run (the median is kept)")
    study.add_argument("--variant")
    study.add_argument("--no-check", action="store_true",
                       help="skip the check of the truth against the reference engine")
    study.add_argument("--physical-spp", type=int, default=PHYSICAL_SPP, metavar="N",
                       help="samples per pixel of the path tracer's row (what Whitted's model leaves "
                            "out); 0 leaves it out")
    return main


class VersionAction(argparse.Action):
    """``--version``: the versions are looked up only when asked (reading the installed packages'
    metadata costs ~0.07 s, on every command if done while building the parser)."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None):
        super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        print(version_line())
        parser.exit()


def version_line() -> str:
    from importlib.metadata import PackageNotFoundError, version

    import whitted

    def installed(name: str) -> str:
        try:
            return version(name)
        except PackageNotFoundError:
            return "not installed"

    return (f"whitted {whitted.__version__} (Mitsuba {installed('mitsuba')}, "
            f"Dr.Jit {installed('drjit')})")


# ---- render ------------------------------------------------------------------------------------

def defines(pairs: list[str]) -> dict[str, str]:
    """-D NAME=VALUE options as a dict."""
    values = {}
    for pair in pairs:
        name, equals, value = pair.partition("=")
        if not equals or not name.strip():
            raise WhittedError(f"-D '{pair}': expected NAME=VALUE, like -D spp=16")
        values[name.strip()] = value.strip()
    return values


def outputs(scenes: list[str], output: str | None) -> list[Path]:
    """The .exr each scene is written to: -o FILE for one scene, -o DIR or out/ for several."""
    if output is not None and len(scenes) == 1 and not Path(output).is_dir():
        return [Path(output)]
    if output is not None and not Path(output).is_dir():
        raise WhittedError(f"-o {output}: with several scenes, -o names an existing folder")
    folder = Path(output) if output is not None else Path("out")
    folder.mkdir(exist_ok=True)
    stems = [Path(scene).stem for scene in scenes]
    repeated = sorted({stem for stem in stems if stems.count(stem) > 1})
    if repeated:
        raise WhittedError(f"several scenes are named {repeated[0]}.xml: they would be written to one "
                           f"file; render them one at a time with -o")
    return [folder / f"{stem}.exr" for stem in stems]


def command_render(args) -> int:
    from .images import output_paths, save_render
    from .render import render_file

    paths = outputs(args.scenes, args.output)
    for path in paths:
        output_paths(path)  # check every name and folder before spending time on a render
    extra = defines(args.defines)
    if args.engine == "mitsuba":
        use_mitsuba(args.variant, args.threads)
    elif args.threads is not None:
        raise WhittedError("-t/--threads applies to the mitsuba engine only")
    from .progress import Progress

    with Progress(3 * len(args.scenes), "render", min_seconds=PROGRESS_SECONDS) as bar:
        for scene, path in zip(args.scenes, paths):
            image, stats = render_file(scene, size=args.size, spp=args.spp, aa=args.aa,
                                       max_depth=args.max_depth, variant=args.variant,
                                       engine=args.engine, extra=extra, adaptive=args.adaptive,
                                       recurse=args.recurse, integrator=args.integrator,
                                       progress=bar.step, corners=args.corners,
                                       footprints=args.footprints)
            started = time.perf_counter()
            exr, png = save_render(path, image, stats.metadata(scene))
            written = time.perf_counter() - started
            bar.step(f"wrote {exr.name} and {png.name}")
            bar.write(f"wrote {exr} and {png} ({written:.2f} s)\n{stats.line()}")
    return 0


# ---- stages, effects ---------------------------------------------------------------------------

def command_stages(args) -> int:
    from .stages import render_all

    use_mitsuba(args.variant)
    sheet = render_all(Path(args.scenes), Path(args.out), size=args.size, variant=args.variant)
    print(f"wrote {sheet}")
    return 0


def command_effects(args) -> int:
    from dataclasses import asdict

    from .loading import load_scene
    from .registry import is_plugin

    use_mitsuba(args.variant)
    scene = load_scene(args.scene)
    integrator = scene.integrator()
    if not is_plugin(integrator, "whitted"):
        raise WhittedError(f"{args.scene}: the scene's integrator is not 'whitted'")
    effects = integrator.prepare(scene)
    if args.json:
        print(json.dumps(asdict(effects), indent=2))
    else:
        print(f"{args.scene}: {', '.join(effects.present()) or 'local shading only'} "
              f"({effects.lights} light{'s' if effects.lights != 1 else ''})")
    return 0


# ---- compare -----------------------------------------------------------------------------------

def _limit(value, option: str):
    import math

    if value is None:
        return None
    if not math.isfinite(value) or value < 0:
        raise WhittedError(f"{option} {value}: must be a number >= 0")
    return value


def command_compare(args) -> int:
    """Print the metrics; 0, or 1 when a --max-* limit is exceeded."""
    require("flip_evaluator", "colour")
    from .compare import LABELS, METRICS, check_map_path, compare_files, format_value, write_heat_map

    limits = {"flip_mean": ("--max-flip", _limit(args.max_flip, "--max-flip")),
              "de2000_mean": ("--max-de", _limit(args.max_de, "--max-de"))}
    map_path = check_map_path(args.map) if args.map else None
    result, a, b = compare_files(args.a, args.b, with_images=True)
    metrics = {key: result[key] for key in METRICS}
    exceeded = [f"{key} {metrics[key]:.6g} > {option} {limit:g}"
                for key, (option, limit) in limits.items() if limit is not None and metrics[key] > limit]
    if metrics["nonfinite"] and any(limit is not None for _, limit in limits.values()):
        exceeded.append(f"nonfinite {metrics['nonfinite']}: NaN or infinite pixels")
    if map_path is not None:
        write_heat_map(map_path, a, b)

    if args.json:
        report = {"a": str(args.a), "b": str(args.b), "width": int(a.shape[1]), "height": int(a.shape[0]),
                  **metrics, "exceeded": exceeded}
        if map_path is not None:
            report["map"] = str(map_path)
        print(json.dumps(report, indent=2))
        for line in exceeded:
            print(f"whitted: compare: exceeded: {line}", file=sys.stderr)
    else:
        print(f"A: {args.a}\nB: {args.b}\n{a.shape[1]}x{a.shape[0]} pixels")
        width = max(len(label) for label in LABELS.values())
        for key in METRICS:
            print(f"  {LABELS[key]:<{width}}  {format_value(key, metrics[key])}")
        if map_path is not None:
            print(f"wrote {map_path}")
        for line in exceeded:
            print(f"exceeded: {line}")
    return 1 if exceeded else 0


# ---- study -------------------------------------------------------------------------------------

def command_study(args) -> int:
    require("flip_evaluator", "colour", "matplotlib")
    from .study import run_study, verdict_lines

    report = run_study(args.scene, size=args.size, out=Path(args.out), repeat=args.repeat,
                       variant=args.variant, check=not args.no_check, physical_spp=args.physical_spp)
    check = report["check"]
    if check:
        print(f"truth against the reference engine at {check['width']}x{check['height']}: FLIP "
              f"{check['flip']:.4g}, ΔE2000 mean {check['de2000_mean']:.4g}, mean |diff| {check['mean_abs']:.3g}")
    for line in verdict_lines(report["runs"]):
        print(line)
    names = ("study.json", "study.csv", "study.md", "study.png")
    print(f"wrote {', '.join(str(Path(args.out) / name) for name in names)}")
    return 0


# ---- Running a command -------------------------------------------------------------------------

PROGRESS_SECONDS = 2.0  # in a log, a render's progress line for each step that took this long
PACKAGES = {"flip_evaluator": "flip-evaluator", "colour": "colour-science", "matplotlib": "matplotlib"}


def require(*modules: str) -> None:
    """Refuse, before any work, a command whose run-time packages are missing (each is imported
    here: the command imports it anyway, and an import that fails is what counts)."""
    import importlib

    missing = []
    for module in modules:
        try:
            with warnings.catch_warnings():  # colour-science warns about its optional packages
                warnings.simplefilter("ignore")
                importlib.import_module(module)
        except ImportError:
            missing.append(PACKAGES.get(module, module))
    if missing:
        raise WhittedError(f"this command needs {', '.join(missing)}, which is not installed: "
                           f"pip install {' '.join(missing)} (or reinstall whitted-mitsuba)")


def use_mitsuba(variant: str | None, threads: int | None = None) -> None:
    """Choose the variant, register the plugins, set the thread count, and keep Mitsuba's own
    log to errors: our messages say what matters, once, in one line."""
    import drjit as dr
    import mitsuba as mi

    import whitted

    if threads is not None:
        if threads < 1:
            raise WhittedError(f"-t {threads}: must be at least 1 thread")
        dr.set_thread_count(threads)
    whitted.register(variant)
    mi.set_log_level(mi.LogLevel.Error)


def _show_warning(message, category, filename, lineno, file=None, line=None):
    print(f"whitted: warning: {message}", file=sys.stderr)


COMMANDS = {"render": command_render, "stages": command_stages, "effects": command_effects,
            "compare": command_compare, "study": command_study}


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    with warnings.catch_warnings():
        warnings.simplefilter("always", RuntimeWarning)
        warnings.showwarning = _show_warning
        try:
            status = COMMANDS[args.command](args)
            sys.stdout.flush()  # here, where a reader that went away is caught, not at exit
            return status
        except WhittedError as exc:
            print(f"whitted: error: {exc}", file=sys.stderr)
            return 2
        except KeyboardInterrupt:
            print("whitted: interrupted", file=sys.stderr)
            return 130
        except BrokenPipeError:  # the reader went away (`whitted compare ... | head -3`): stop quietly
            import os

            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no error at exit's flush
            return 141  # as a shell reports a process ended by SIGPIPE


if __name__ == "__main__":
    sys.exit(main())
