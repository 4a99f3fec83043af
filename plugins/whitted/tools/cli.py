"""The ``whitted`` command: every command's options, here in one place.

    whitted render SCENE [SCENE ...] [-o OUT.exr | -o DIR] [-D NAME=VALUE ...] [--size WxH]
                         [--spp N | --aa N] [--adaptive T [--recurse T2 | --corners D]
                         [--footprints]] [--max-depth D]
                         [-t THREADS] [--variant V] [--engine mitsuba|reference]
                         [--integrator NAME[:key=value,...]] [--physical-light]
    whitted stages [--scenes DIR] [--out DIR] [--size WxH] [--variant V]
    whitted effects SCENE [SCENE ...] [-D NAME=VALUE ...] [--json] [--variant V]
    whitted compare A B [--json] [--map OUT.png] [--max-flip X] [--max-de X]
    whitted check IMAGE (--stage N | --scene SCENE) [-D NAME=VALUE ...] [--map OUT.png] [--linear]
    whitted study SCENE [--size WxH] [--out DIR] [--repeat K] [--variant V] [--physical-spp N]
    whitted --version

``render`` writes OUT.exr (linear float32, every channel the film has, with what made it as
header attributes) and OUT.png (sRGB 8-bit, of the RGB channels) beside it (default
out/<scene name>.exr) and prints one statistics line per scene. As with Mitsuba's own
``mitsuba`` command, ``-D name=value`` sets any ``<default>`` of the scene and ``-t`` the number
of threads. ``stages`` renders every feature stage and writes a titled contact sheet,
out/stages.png. ``effects`` prints what the whitted integrator will simulate for each scene.
``compare`` prints the error metrics between two renders, EXR or PNG (`whitted.tools.compare`);
``check`` says whether a student's own tracer's image of a stage passes (`whitted.tools.check`). ``study``
sweeps the accuracy knobs and writes what each costs and buys (`whitted.tools.study`).

A mistake in the input (file, element, parameter, option) is one line on stderr and exit status 2,
argparse's own included. A command's files are all or nothing (`whitted.images.atomic`): each is written
whole under a temporary name, and all of them are put in place together when the command has done
its work. Ctrl-C at any moment before that (start-up, loading, compiling, rendering, writing) is
one line, exit status 130, and the output folders as they were; once the files are in place it
comes too late and is ignored (the command ends as it would have). Python's own start-up, before
the first line of this module runs, is the one moment left to Python.
"""

from __future__ import annotations

import sys

from ..errors import WhittedError

# Only the standard library's smallest and this package's errors are imported here: the module is
# imported before `main` can hold Ctrl-C back, and each import is a moment Ctrl-C would cut short.


def _classes():
    """argparse's classes as the command uses them, made on first use (argparse is imported then)."""
    import argparse

    class Parser(argparse.ArgumentParser):
        """argparse with errors in one line, as every other mistake in the input is."""

        def error(self, message):
            command = self.prog.removeprefix("whitted").strip()
            where = f"{command}: " if command else ""
            text = " ".join(str(message).split())
            self.exit(2, f"whitted: error: {where}{text} (see {self.prog} --help)\n")

    class VersionAction(argparse.Action):
        """``--version``: the versions are looked up only when asked (reading the installed
        packages' metadata costs ~0.07 s, on every command if done while building the parser)."""

        def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None):
            super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

        def __call__(self, parser, namespace, values, option_string=None):
            print(version_line())
            parser.exit()

    return Parser, VersionAction


def parser():
    Parser, VersionAction = _classes()
    main = Parser(prog="whitted", description="A classic Whitted ray tracer on Mitsuba 3.")
    main.add_argument("--version", action=VersionAction, help="show the versions and exit")
    commands = main.add_subparsers(dest="command", required=True, parser_class=Parser)

    render = commands.add_parser(
        "render", help="render scenes to EXR + PNG",
        description="Render scenes to EXR (every channel) + PNG (RGB). The options --size, --spp, "
                    "--aa and --max-depth set the scene's <default>s of those names, as -D does; "
                    "a -D that sets the same <default> to another value is an error (give one or "
                    "the other).")
    render.add_argument("scenes", nargs="+", metavar="SCENE", help="Mitsuba XML scene file(s), or shipped scenes by name (brief, stages/04_shadows, 04_shadows, mitsuba/cornell_box)")
    render.add_argument("-o", "--output", help="output .exr (the .png is written beside it), or a folder "
                                               "for several scenes; default out/<scene name>.exr")
    render.add_argument("-D", dest="defines", action="append", default=[], metavar="NAME=VALUE",
                        help="set the scene's <default name=NAME> (as mitsuba -D does); repeatable; "
                             "it may not contradict --size, --spp, --aa or --max-depth")
    render.add_argument("--size", help="image size WIDTHxHEIGHT (the scene's width/height, or resx/resy)")
    render.add_argument("--spp", type=int, help="samples per pixel (the scene's spp, or the sampler's "
                                                "count); a stratified sampler rounds it up to a square "
                                                "and says so")
    render.add_argument("--aa", type=int, help="n: n x n supersampling at the sub-cell centres "
                                               "(spp = n^2, n at most 64)")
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
    render.add_argument("-t", "--threads", type=int,
                        help="number of CPU threads (default: all cores; at most 1024)")
    render.add_argument("--variant", help="Mitsuba variant (default: cuda_ad_rgb with a GPU, else llvm_ad_rgb)")
    render.add_argument("--engine", default="mitsuba", choices=("mitsuba", "reference"),
                        help="mitsuba (the plugins) or reference (the numpy tracer)")
    render.add_argument("--integrator", metavar="NAME[:key=value,...]",
                        help="render with this Mitsuba integrator instead of the scene's, e.g. "
                             "path, path:max_depth=8, volpath, direct, \"aov:aovs=dd:depth,nn:sh_normal\" "
                             "(a value may hold commas: a comma starts a new pair only before key=)")
    render.add_argument("--physical-light", action="store_true",
                        help="with --integrator: the scene's point lights in the brief's units (no "
                             "falloff) times pi d0^2 (d0: the median distance from the light to what "
                             "the camera sees), the light Mitsuba's units need for the same "
                             "brightness there (whitted.tools.physical)")
    render.add_argument("--layers", action="store_true",
                        help="also split the image by effect: the EXR gets one RGB layer per effect "
                             "the scene has (emitted, ambient, direct, reflection, refraction, "
                             "passthrough; they sum to the image) and OUT.layers.png shows them "
                             "(the whitted integrator, uniform sampling)")

    explain = commands.add_parser(
        "explain", help="why a pixel is its colour: the ray tree of its camera rays",
        description="Print the ray tree of one pixel's camera rays: every ray (camera, reflected, "
                    "refracted, pass-through, shadow), what it hit, the terms it added (ambient, "
                    "each light's n.l, shadow, diffuse and specular parts) and its contribution; "
                    "the contributions sum to the pixel. Traced by the whitted integrator itself, "
                    "in the scalar variant.")
    explain.add_argument("scene", metavar="SCENE", help="a scene file, or a shipped scene by name")
    explain.add_argument("--pixel", required=True, metavar="X,Y",
                         help="the pixel, 0-based from the top left (as an image viewer counts)")
    explain.add_argument("-D", dest="defines", action="append", default=[], metavar="NAME=VALUE",
                         help="set the scene's <default name=NAME>; repeatable")
    explain.add_argument("--size", help="image size WIDTHxHEIGHT (the pixel is of this size)")
    explain.add_argument("--spp", type=int, help="samples per pixel (n x n camera rays)")
    explain.add_argument("--aa", type=int, help="n: n x n camera rays at the sub-cell centres")
    explain.add_argument("--max-depth", type=int, help="surface interactions per branch")
    explain.add_argument("--json", action="store_true", help="print the trees as JSON")
    explain.add_argument("--plot", metavar="OUT.png", help="draw one camera ray's tree to a PNG")
    explain.add_argument("--ray", type=int, default=1, metavar="K",
                         help="with --plot: which camera ray's tree (1 = the first, default)")

    stages = commands.add_parser("stages", help="render every feature stage and a contact sheet")
    stages.add_argument("--scenes", help="folder of NN_name.xml stage scenes (default: the shipped stages)")
    stages.add_argument("--out", default="out", help="output folder (default out/)")
    stages.add_argument("--size", help="WIDTHxHEIGHT for every stage (default: each scene's)")
    stages.add_argument("--layers", action="store_true",
                        help="each stage split by effect too: one row per stage in the sheet")
    stages.add_argument("--variant")

    effects = commands.add_parser(
        "effects", help="print the effects the integrator will simulate",
        description="Print what the whitted integrator will simulate for each scene (the Effects "
                    "record); for a scene whose integrator is a stock one, what whitted would "
                    "simulate in Mitsuba's units (--integrator whitted:units=mitsuba).")
    effects.add_argument("scenes", nargs="+", metavar="SCENE")
    effects.add_argument("-D", dest="defines", action="append", default=[], metavar="NAME=VALUE",
                         help="set the scene's <default name=NAME>; repeatable")
    effects.add_argument("--json", action="store_true", help="print the Effects record as JSON")
    effects.add_argument("--variant")

    compare = commands.add_parser(
        "compare", help="compare two renders, EXR or PNG (FLIP, CIEDE2000, RMSE, ...)",
        description="Compare two images of one size, each a linear EXR or an 8-bit sRGB PNG (decoded "
                    "to linear): A is the reference, B the test.")
    compare.add_argument("a", metavar="A", help="reference image (.exr or .png)")
    compare.add_argument("b", metavar="B", help="image to compare with it (.exr or .png)")
    compare.add_argument("--json", action="store_true", help="print the metrics as JSON")
    compare.add_argument("--map", metavar="OUT.png", help="write the per-pixel FLIP error as a heat-map PNG")
    compare.add_argument("--max-flip", type=float, metavar="X",
                         help="exit status 1 when the mean FLIP error exceeds X")
    compare.add_argument("--max-de", type=float, metavar="X",
                         help="exit status 1 when the mean CIEDE2000 difference exceeds X")

    from .check import DE_LIMIT, MEAN_LIMIT, SHARE_LIMIT

    check = commands.add_parser(
        "check", help="check your own tracer's image of a stage: PASS or FAIL, and a heat map",
        description=f"Render the stage (or scene) at the image's size with this project's engine and "
                    f"say PASS or FAIL: PASS when at most {SHARE_LIMIT * 100:g} % of the pixels "
                    f"(at least 1 pixel) are off by more than CIEDE2000 {DE_LIMIT:g} from the colours "
                    f"the scene shows within 2/3 of a pixel (supersampled stages: in the 3x3 pixels "
                    f"around) and the mean difference is at most {MEAN_LIMIT:g}. Writes where they "
                    f"differ as a heat map. Exit status 0 pass, 1 fail, 2 bad input. The tolerances "
                    f"and what they were measured on: python -m pydoc whitted.tools.check.")
    check.add_argument("image", metavar="IMAGE", help="your tracer's image: PNG (8-bit sRGB) or EXR")
    check.add_argument("stage_name", nargs="?", metavar="STAGE", help="the stage, as --stage")
    check.add_argument("--stage", help="the stage: 4, 04, 04_shadows or shadows")
    check.add_argument("--scene", help="any scene file (or shipped scene, e.g. hard/tir_slab) instead of a stage")
    check.add_argument("-D", dest="defines", action="append", default=[], metavar="NAME=VALUE",
                       help="set the scene's <default name=NAME> (e.g. -D exponent=10); repeatable")
    check.add_argument("--map", metavar="OUT.png",
                       help="the heat map (default: IMAGE's name with .check.png, beside it)")
    check.add_argument("--linear", action="store_true",
                       help="read the PNG's values as linear (a tracer that writes its colours "
                            "without the sRGB curve)")
    check.add_argument("--json", action="store_true", help="print the verdict and its numbers as JSON")
    check.add_argument("--variant", help="Mitsuba variant of the stage's render")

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
    """-D NAME=VALUE options as a dict (a name given twice must have one value)."""
    values = {}
    for pair in pairs:
        name, equals, value = pair.partition("=")
        if not equals or not name.strip():
            raise WhittedError(f"-D '{pair}': expected NAME=VALUE, like -D spp=16")
        name, value = name.strip(), value.strip()
        if name in values and values[name] != value:
            raise WhittedError(f"-D {name}={values[name]} and -D {name}={value}: give {name} once")
        values[name] = value
    return values


def outputs(scenes: list[str], output: str | None):
    """The .exr each scene is written to: -o FILE for one scene, -o DIR or out/ for several;
    each name and folder checked, once, before any work starts."""
    from pathlib import Path

    from ..images.atomic import make_folder
    from ..images.save import output_paths

    if output is not None and len(scenes) == 1 and not Path(output).is_dir():
        paths = [Path(output)]
    elif output is not None and not Path(output).is_dir():
        raise WhittedError(f"-o {output}: with several scenes, -o names an existing folder")
    else:
        stems = [Path(scene).stem for scene in scenes]
        repeated = sorted({stem for stem in stems if stems.count(stem) > 1})
        if repeated:
            raise WhittedError(f"several scenes are named {repeated[0]}.xml: they would be written to "
                               f"one file; render them one at a time with -o")
        folder = Path(output) if output is not None else make_folder("out")
        paths = [folder / f"{stem}.exr" for stem in stems]
    for path in paths:
        output_paths(path)
    return paths


def command_render(args) -> int:
    import time

    from ..interrupts import held_interrupts

    with held_interrupts():
        from ..images.save import save_render
        from ..render import render, start
        from ..render.options import read_options
        from .progress import Progress

    extra = defines(args.defines)
    if args.engine != "mitsuba" and args.threads is not None:
        raise WhittedError("-t/--threads applies to the mitsuba engine only")
    # Every scene read and checked with the options before the first is rendered (a mistake in
    # the last of several is found first), each file once: the options carry it.
    renders = [read_options(scene, size=args.size, spp=args.spp, aa=args.aa, max_depth=args.max_depth,
                            extra=extra, adaptive=args.adaptive, recurse=args.recurse,
                            corners=args.corners, footprints=args.footprints, engine=args.engine,
                            variant=args.variant, integrator=args.integrator,
                            physical_light=args.physical_light, layers=args.layers) for scene in args.scenes]
    paths = outputs([str(options.path) for options in renders], args.output)
    encode = None  # the PNG's curve: colour-science's, or the device's where Mitsuba rendered
    if args.engine == "mitsuba":
        start(args.variant, args.threads)
        with held_interrupts():
            from ..render.develop import device_encoder

            encode = device_encoder()

    results = []
    with Progress(3 * len(renders), "render", min_seconds=PROGRESS_SECONDS) as bar:
        for options, path in zip(renders, paths):
            image, stats = render(options, progress=bar.step)
            started = time.perf_counter()
            exr, png = save_render(path, image, stats.metadata(options.path), channels=stats.channels,
                                   encode=encode)
            written = time.perf_counter() - started
            if png is not None:
                bar.step(f"wrote {exr.name} and {png.name}")
                results.append(f"wrote {exr} and {png} ({written:.2f} s)\n{stats.line()}")
            else:
                bar.step(f"wrote {exr.name}")
                results.append(f"wrote {exr} ({', '.join(stats.channels)}; no RGB channels, so no "
                               f"PNG) ({written:.2f} s)\n{stats.line()}")
            if options.layers:
                from ..images.layers import layer_tiles, sheet_path, write_sheet

                sheet = write_sheet(sheet_path(exr), [layer_tiles(image, stats.channels, options.path.name)])
                results.append(f"wrote {sheet} (the layers: {', '.join(layers_named(stats.channels))})")
    done()
    for text in results:
        print(text)
    return 0


# ---- stages, effects ---------------------------------------------------------------------------

def layers_named(channels) -> list[str]:
    from ..images.layers import EFFECTS

    return [effect for effect in EFFECTS if f"{effect}.R" in channels or f"{effect}.Y" in channels]


def command_stages(args) -> int:
    from pathlib import Path

    from ..images.atomic import make_folder
    from ..interrupts import held_interrupts
    from ..render import start
    from ..scene.shipped import stages

    start(args.variant)
    with held_interrupts():
        import matplotlib.pyplot  # noqa: F401  (the contact sheet's, imported whole here)

        from .stages import render_all

    out = make_folder(args.out)
    sheet = render_all(Path(args.scenes) if args.scenes else stages(), out, size=args.size,
                       variant=args.variant, layers=args.layers)
    done()
    print(f"wrote {sheet}")
    return 0


def command_explain(args) -> int:
    from pathlib import Path

    from ..images.atomic import check_folder
    from ..interrupts import held_interrupts
    from ..render import start
    from ..render.options import read_options

    with held_interrupts():
        from . import explain

    plot = None
    if args.plot is not None:
        plot = Path(args.plot)
        if plot.suffix.lower() != ".png":
            raise WhittedError(f"--plot {plot}: the tree is drawn as PNG; name it *.png")
        check_folder(plot, f"--plot {plot}")
        require("matplotlib")
    options = read_options(args.scene, size=args.size, spp=args.spp, aa=args.aa, max_depth=args.max_depth,
                           extra=defines(args.defines))
    start(explain.VARIANT)
    explanation = explain.explain(options, args.pixel)
    count = len(explanation.rays)
    if not 1 <= args.ray <= count:
        raise WhittedError(f"--ray {args.ray}: the pixel has {count} camera ray{'s' if count > 1 else ''} "
                           f"(1 to {count})")
    if plot is not None:
        explain.plot(explanation, plot, args.ray - 1)
    done()
    print(explain.as_json(explanation) if args.json else explain.text(explanation))
    if plot is not None and not args.json:
        print(f"wrote {plot}")
    return 0


def command_effects(args) -> int:
    import json
    from dataclasses import asdict

    from ..interrupts import held_interrupts
    from ..render import start

    start(args.variant)
    with held_interrupts():
        import mitsuba as mi

        import whitted

        from ..plugin.classes import is_plugin
        from ..render.stock import plugin_name
        from ..scene.shipped import resolve

    extra = defines(args.defines)
    records = {}
    for path in (str(resolve(scene)) for scene in args.scenes):
        scene = whitted.load_file(path, inspect=False, **extra)
        integrator = scene.integrator()
        note = ""
        if not is_plugin(integrator, "whitted"):
            note = (f" (the scene's integrator is {plugin_name(integrator)}: what "
                    f"--integrator whitted:units=mitsuba would simulate)")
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
        print(f"{path}: {', '.join(effects.present()) or 'local shading only'} "
              f"({effects.lights} light{'s' if effects.lights != 1 else ''}; supersampling "
              f"{'on' if effects.supersampling else 'off'}, {spp} sample{'s' if spp != 1 else ''} "
              f"per pixel){note}")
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
    import json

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
    done()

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


# ---- check -------------------------------------------------------------------------------------

def command_check(args) -> int:
    """PASS (0) or FAIL (1) of a student's image against a stage (`whitted.tools.check`)."""
    import json

    require("flip_evaluator", "colour", "matplotlib")
    from .check import check_image, report_lines, stage_scene

    given = [(option, value) for option, value in (("STAGE", args.stage_name), ("--stage", args.stage),
                                                   ("--scene", args.scene)) if value is not None]
    if len(given) != 1:
        raise WhittedError("check: name the stage (--stage 04) or a scene (--scene FILE.xml)" if not given
                           else f"check: {' and '.join(option for option, _ in given)}: give one of them")
    option, value = given[0]
    if option == "--scene":
        from ..scene.shipped import resolve

        scene, what = resolve(value), f"scene {value}"
    else:
        scene = stage_scene(value)
        what = f"stage {scene.stem}"
    verdict, _, map_path = check_image(args.image, scene, extra=defines(args.defines),
                                       variant=args.variant, linear=args.linear, map_path=args.map)
    done()
    if args.json:
        print(json.dumps({"image": str(args.image), "scene": str(scene), **verdict.as_dict(),
                          "map": str(map_path)}, indent=2))
    else:
        print("\n".join(report_lines(verdict, args.image, what, map_path)))
    return 0 if verdict.passed else 1


# ---- study -------------------------------------------------------------------------------------

def command_study(args) -> int:
    from pathlib import Path

    require("flip_evaluator", "colour", "matplotlib")
    from .study import run_study, verdict_lines

    report = run_study(args.scene, size=args.size, out=Path(args.out), repeat=args.repeat,
                       variant=args.variant, check=not args.no_check, physical_spp=args.physical_spp)
    done()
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


def done() -> None:
    """The command's work is done: its files go into place, and Ctrl-C from now on is too late
    to take them back (it is ignored; the command ends as it would have)."""
    from ..images.atomic import commit
    from ..interrupts import finished

    finished()
    commit()


def require(*modules: str) -> None:
    """Refuse, before any work, a command whose run-time packages are missing (each is imported
    here, Ctrl-C held back: the command imports it anyway, and an import that fails is what
    counts)."""
    import importlib
    import warnings

    from ..interrupts import held_interrupts

    missing = []
    with held_interrupts():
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


_shown: set[str] = set()  # the warnings this command has said (each is said once)


def _show_warning(message, category, filename, lineno, file=None, line=None):
    text = f"whitted: warning: {' '.join(str(message).split())}"
    if text not in _shown:  # a command that renders a scene twice (check) warns of it once
        _shown.add(text)
        print(text, file=sys.stderr)


COMMANDS = {"render": command_render, "explain": command_explain, "stages": command_stages,
            "effects": command_effects,
            "compare": command_compare, "check": command_check, "study": command_study}


def main(argv: list[str] | None = None) -> int:
    """Run the command ``argv`` (None: the process's own arguments, as the ``whitted`` program;
    its SIGINT is then left ignored when main returns, for the last moments of the process)."""
    try:
        from .. import interrupts
        from ..images import atomic

        previous = interrupts.install_interrupt_handler()
    except KeyboardInterrupt:  # before whitted's handler is there: Python's raised it
        return _interrupted()
    try:
        interrupts.moment("start")
        with interrupts.held_interrupts():
            import warnings

            args = parser().parse_args(argv)
        with warnings.catch_warnings():
            warnings.simplefilter("always", RuntimeWarning)
            warnings.showwarning = _show_warning
            _shown.clear()
            try:
                from ..plugin.variant import speaking_to

                with atomic.all_or_nothing(), speaking_to("cli"):
                    status = COMMANDS[args.command](args)
                sys.stdout.flush()  # here, where a reader that went away is caught, not at exit
                return status
            except KeyboardInterrupt:
                return _interrupted()
            except WhittedError as exc:
                if interrupts.interrupted():  # e.g. Mitsuba's loader reporting a KeyboardInterrupt
                    return _interrupted()
                print(f"whitted: error: {exc}", file=sys.stderr)
                return 2
            except BrokenPipeError:  # the reader went away (`whitted compare ... | head -3`): stop quietly
                import os

                os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no error at exit's flush
                return 141  # as a shell reports a process ended by SIGPIPE
            except Exception:
                if interrupts.interrupted():  # whatever a Ctrl-C cut short, it is the interruption
                    return _interrupted()
                raise
    except KeyboardInterrupt:  # in the start-up, before the command ran
        return _interrupted()
    finally:
        interrupts.restore_interrupt_handler(None if argv is None else previous)


def run_stage(script: str, argv: list[str] | None = None) -> int:
    """Entry point of scripts/stage_NN_name.py: say what the stage shows, then render its scene
    as ``whitted render`` does (its one-line errors, Ctrl-C and all-or-nothing files included)."""
    import argparse
    from pathlib import Path

    from .stages import stage_title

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


def _interrupted() -> int:
    interrupts = sys.modules.get("whitted.interrupts")
    if interrupts is not None:
        interrupts.finished()  # a second Ctrl-C while we stop changes nothing
    try:
        print("whitted: interrupted", file=sys.stderr, flush=True)
    except OSError:
        pass
    return 130


if __name__ == "__main__":
    sys.exit(main())
