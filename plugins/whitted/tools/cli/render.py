"""``whitted render``: scenes to EXR (every channel the film has, with what made it as header
attributes) and PNG (sRGB 8-bit, of the RGB channels), one statistics line per scene."""

from __future__ import annotations

import argparse

from ...errors import WhittedError
from ...layers import LAYERS
from .options import add_defines, add_variant, defines
from .running import done

PROGRESS_SECONDS = 2.0  # in a log, a render's progress line for each step that took this long


def add_parser(commands, name: str, summary: str) -> argparse.ArgumentParser:
    render = commands.add_parser(
        name,
        help=summary,
        description="Render scenes to EXR (every channel) + PNG (RGB). The options --size, --spp, "
        "--aa and --max-depth set the scene's <default>s of those names, as -D does; "
        "a -D that sets the same <default> to another value is an error (give one or "
        "the other).",
    )
    render.add_argument(
        "scenes",
        nargs="+",
        metavar="SCENE",
        help="Mitsuba XML scene file(s), or shipped scenes by name (brief, stages/04_shadows, 04_shadows, mitsuba/cornell_box)",
    )
    render.add_argument(
        "-o",
        "--output",
        metavar="OUT",
        help="output .exr (the .png is written beside it), or a folder "
        "for several scenes; default out/<scene name>.exr",
    )
    add_defines(
        render,
        help="set the scene's <default name=NAME> (as mitsuba -D does); repeatable; "
        "it may not contradict --size, --spp, --aa or --max-depth",
    )
    render.add_argument(
        "--size", metavar="WxH", help="image size WIDTHxHEIGHT (the scene's width/height, or resx/resy)"
    )
    render.add_argument(
        "--spp",
        type=int,
        metavar="N",
        help="samples per pixel (the scene's spp, or the sampler's "
        "count); a stratified sampler rounds it up to a square "
        "and says so",
    )
    render.add_argument(
        "--aa", type=int, metavar="N", help="n: n x n supersampling at the sub-cell centres (spp = n^2, n at most 64)"
    )
    add_adaptive(render)
    render.add_argument(
        "--max-depth", type=int, metavar="D", help="surface interactions per branch (overrides max_depth)"
    )
    render.add_argument(
        "-t", "--threads", type=int, metavar="THREADS", help="number of CPU threads (default: all cores; at most 1024)"
    )
    add_variant(render)
    render.add_argument(
        "--engine",
        default="mitsuba",
        choices=("mitsuba", "reference"),
        help="mitsuba (the plugins) or reference (the numpy tracer)",
    )
    render.add_argument(
        "--integrator",
        metavar="NAME[:key=value,...]",
        help="render with this Mitsuba integrator instead of the scene's, e.g. "
        'path, path:max_depth=8, volpath, direct, "aov:aovs=dd:depth,nn:sh_normal" '
        "(a value may hold commas: a comma starts a new pair only before key=)",
    )
    render.add_argument(
        "--physical-light",
        action="store_true",
        help="with --integrator: the scene's point lights in the brief's units (no "
        "falloff) times pi d0^2 (d0: the median distance from the light to what "
        "the camera sees), the light Mitsuba's units need for the same "
        "brightness there (whitted.tools.physical)",
    )
    render.add_argument(
        "--layers",
        action="store_true",
        help="also split the image by effect: the EXR gets one RGB layer per effect "
        f"the scene has ({', '.join(LAYERS)}; they sum to the image) and "
        "OUT.layers.png shows them (the whitted integrator, uniform sampling)",
    )
    return render


def add_adaptive(render: argparse.ArgumentParser) -> None:
    """The options of adaptive supersampling: --adaptive and what refines it."""
    render.add_argument(
        "--adaptive",
        type=float,
        metavar="T",
        help="adaptive supersampling: 1 ray per pixel, then n x n (--aa N, default the "
        "scene's or 4) where a pixel's sRGB colour differs from a neighbour's by more "
        "than T (0 refines all)",
    )
    render.add_argument(
        "--recurse",
        type=float,
        metavar="T2",
        help="with --adaptive: once more inside refined pixels, 2x2 rays in each sub-cell "
        "that differs from a neighbouring one by more than T2",
    )
    render.add_argument(
        "--corners",
        type=int,
        metavar="D",
        help="with --adaptive: Whitted's own scheme, rays at shared pixel corners, "
        "cells split where their corners differ by more than T, D levels (2: a "
        "4x4 equivalent, 3: 8x8)",
    )
    render.add_argument(
        "--footprints",
        action="store_true",
        help="with --adaptive: also refine where a pixel's footprint covers more than "
        "one texture cell or texel (the aliasing no comparison of rays sees)",
    )


def outputs(scenes: list[str], output: str | None):
    """The .exr each scene is written to: -o FILE for one scene, -o DIR or out/ for several;
    each name and folder checked, once, before any work starts."""
    from pathlib import Path

    from ...images.atomic import make_folder
    from ...images.save import output_paths

    if output is not None and len(scenes) == 1 and not Path(output).is_dir():
        paths = [Path(output)]
    elif output is not None and not Path(output).is_dir():
        raise WhittedError(f"-o {output}: with several scenes, -o names an existing folder")
    else:
        stems = [Path(scene).stem for scene in scenes]
        repeated = sorted({stem for stem in stems if stems.count(stem) > 1})
        if repeated:
            raise WhittedError(
                f"several scenes are named {repeated[0]}.xml: they would be written to "
                f"one file; render them one at a time with -o"
            )
        folder = Path(output) if output is not None else make_folder("out")
        paths = [folder / f"{stem}.exr" for stem in stems]
    for path in paths:
        output_paths(path)
    return paths


def run(args) -> int:
    import time

    from ...interrupts import held_interrupts

    with held_interrupts():
        from ...images.save import save_render
        from ...render import render, start
        from ...render.options import read_options
        from ..progress import Progress

    extra = defines(args.defines)
    if args.engine != "mitsuba" and args.threads is not None:
        raise WhittedError("-t/--threads applies to the mitsuba engine only")
    # Every scene read and checked with the options before the first is rendered (a mistake in
    # the last of several is found first), each file once: the options carry it.
    renders = [
        read_options(
            scene,
            size=args.size,
            spp=args.spp,
            aa=args.aa,
            max_depth=args.max_depth,
            extra=extra,
            adaptive=args.adaptive,
            recurse=args.recurse,
            corners=args.corners,
            footprints=args.footprints,
            engine=args.engine,
            variant=args.variant,
            integrator=args.integrator,
            physical_light=args.physical_light,
            layers=args.layers,
        )
        for scene in args.scenes
    ]
    paths = outputs([str(options.path) for options in renders], args.output)
    encode = None  # the PNG's curve: colour-science's, or the device's where Mitsuba rendered
    if args.engine == "mitsuba":
        start(args.variant, args.threads)
        with held_interrupts():
            from ...render.develop import device_encoder

            encode = device_encoder()

    results = []
    with Progress(3 * len(renders), "render", min_seconds=PROGRESS_SECONDS) as bar:
        for options, path in zip(renders, paths):
            image, stats = render(options, progress=bar.step)
            started = time.perf_counter()
            exr, png = save_render(path, image, stats.metadata(options.path), channels=stats.channels, encode=encode)
            written = time.perf_counter() - started
            if png is not None:
                bar.step(f"wrote {exr.name} and {png.name}")
                results.append(f"wrote {exr} and {png} ({written:.2f} s)\n{stats.line()}")
            else:
                bar.step(f"wrote {exr.name}")
                results.append(
                    f"wrote {exr} ({', '.join(stats.channels)}; no RGB channels, so no "
                    f"PNG) ({written:.2f} s)\n{stats.line()}"
                )
            if options.layers:
                from ...images.layers import layer_tiles, sheet_path, write_sheet

                sheet = write_sheet(sheet_path(exr), [layer_tiles(image, stats.channels, options.path.name)])
                results.append(f"wrote {sheet} (the layers: {', '.join(layers_named(stats.channels))})")
    done()
    for text in results:
        print(text)
    return 0


def layers_named(channels) -> list[str]:
    return [effect for effect in LAYERS if f"{effect}.R" in channels or f"{effect}.Y" in channels]
