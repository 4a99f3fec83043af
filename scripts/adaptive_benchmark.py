"""Adaptive supersampling against uniform 4 x 4: every method, three scenes, printed as tables.

    .venv/bin/python scripts/adaptive_benchmark.py [--size 1024x1024] [--repeat 3] [SCENE ...]

Default scenes: scenes/brief.xml, scenes/stages/09_checker.xml, scenes/stages/12_antialiasing.xml.
For each: the study's truth (16 x 16 rays per pixel at the sub-cell centres, max_depth 16), then
uniform n x n and every adaptive method of `whitted study` (neighbours one and two levels, with
the footprint rule, Whitted's corners at 2 and 3 levels, with the footprint rule), each timed as
the study times it (the render's own wall time, warm, median of ``--repeat``) and measured
against the truth by FLIP. It prints, per scene: the table, each method's Pareto front (time,
rays, FLIP), what each method buys against uniform 4 x 4 in plain words, and the cost of a ray
in each tracing pass (ns per ray) of the cheapest run that reaches 4 x 4's error, beside uniform
4 x 4's and beside uniform 4 x 4 restricted to the same pixels (where the difference goes).
Nothing is asserted here: tests/test_corners.py and tests/test_accuracy.py test the methods.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
SCENES = [
    ROOT / "scenes" / "brief.xml",
    ROOT / "scenes" / "stages" / "09_checker.xml",
    ROOT / "scenes" / "stages" / "12_antialiasing.xml",
]
UNIFORM = [2, 3, 4, 6]
THRESHOLDS = {  # a subset of the study's sweeps: the thresholds that matter at this size
    "adaptive": [0.1, 0.03, 0.01],
    "recursive": [0.1, 0.03, 0.01],
    "footprint": [0.1, 0.03],
    "corners 4x4": [0.1, 0.03, 0.01],
    "corners 8x8": [0.1, 0.03],
    "corners 8x8 + footprint": [0.1, 0.03],
}


def plan(width: int, height: int, max_depth: int):
    """(knob, value, Setting) of every run, as the study makes them."""
    from whitted.tools.study.plan import Setting, settings_of

    base = Setting(1, max_depth, 0.0, width, height)
    chosen = [
        (knob, value, setting)
        for knob, value, setting in settings_of(base)
        if knob in THRESHOLDS and value in THRESHOLDS[knob]
    ]
    uniform = [("aa", n, Setting(n, max_depth, 0.0, width, height)) for n in UNIFORM]
    return uniform + chosen


def per_ray_ns(passes) -> str:
    return ", ".join(f"{rays / 1e6:.2f} M rays at {1e9 * seconds / max(rays, 1):.0f} ns" for rays, seconds in passes)


def benchmark(scene_path: Path, width: int, height: int, repeat: int) -> None:
    from whitted import load_file
    from whitted.tools.study.plan import TRUTH, Setting
    from whitted.tools.study.report import against_uniform, pareto, verdict_lines
    from whitted.tools.study.runs import TimedRenders

    scene = load_file(scene_path)
    renderer = TimedRenders(scene)
    max_depth = renderer.integrator.max_depth
    start = time.perf_counter()
    truth = renderer.render(Setting(TRUTH["n"], TRUTH["max_depth"], 0.0, width, height))[0]
    print(f"\n## {scene_path.name} at {width}x{height} (truth: {time.perf_counter() - start:.0f} s)\n", flush=True)
    runs = []
    for knob, value, setting in plan(width, height, max_depth):
        run, _ = renderer.timed(knob, value, setting, repeat, truth)
        runs.append(run)
        print(f"  {knob} {value:g}: {run.time_s:.3f} s, FLIP {run.metrics['flip']:.4f}", file=sys.stderr, flush=True)
    rows = [run.row() for run in runs]
    uniform4 = next(r for r in rows if r["knob"] == "aa" and r["value"] == 4)
    front = {(r["knob"], r["value"]) for r in pareto(rows)}
    print("| method | T (or n) | time s | of 4x4's time | camera rays | FLIP |")
    print("|---|---|---|---|---|---|")
    for row in rows:
        mark = " *" if (row["knob"], row["value"]) in front else ""
        name = "uniform" if row["knob"] == "aa" else row["knob"]
        value = f"{row['value']:g}x{row['value']:g}" if row["knob"] == "aa" else f"{row['value']:g}"
        print(
            f"| {name} | {value}{mark} | {row['time_s']:.3f} | {100 * row['time_s'] / uniform4['time_s']:.0f} % | "
            f"{row['rays_camera'] / 1e6:.2f} M | {row['flip']:.4f} |"
        )
    print("\n\\* on the Pareto front of FLIP against time (all methods together).\n")
    print("Each method's own Pareto front (time s, camera rays, FLIP):\n")
    for knob in ["aa", *THRESHOLDS]:
        series = pareto([r for r in rows if r["knob"] == knob])
        points = "; ".join(
            f"{r['value']:g}: {r['time_s']:.2f} s, {r['rays_camera'] / 1e6:.1f} M, {r['flip']:.4f}" for r in series
        )
        print(f"- {'uniform' if knob == 'aa' else knob}: {points}")
    print("\nAgainst uniform 4x4:\n")
    for line in verdict_lines(rows):
        print(line)
    reached = [v for v in against_uniform(rows) if v["run"] is not None]
    if reached:
        best = min(reached, key=lambda v: v["run"]["time_s"])["run"]
        print(
            f"\nCost of a ray, pass by pass (kernel execution time): uniform 4x4: "
            f"{per_ray_ns(uniform4['passes'])}; {best['knob']} T = {best['value']:g}: "
            f"{per_ray_ns(best['passes'])}."
        )
        refined_pass_cost(scene, renderer, best, width, height)


def refined_pass_cost(scene, renderer, best: dict, width: int, height: int) -> None:
    """Uniform 4 x 4 on the pixels that the neighbour test refines: their rays cost what the
    refined rays cost, so the difference is the pixels', not the launch's."""
    from whitted.render.timing import kernel_history
    from whitted.sampling.adaptive import refine_mask
    from whitted.sampling.camera_rays import camera_rays_for, render_pixels, render_uniform
    from whitted.tools.study.runs import tracing_passes

    threshold = best["value"] if best["knob"] in ("adaptive", "recursive", "footprint") else 0.03
    first = render_uniform(scene, 1, width, height).image
    ry, rx = np.nonzero(refine_mask(first, threshold))
    rays = camera_rays_for(scene, width=width, height=height)
    render_pixels(rays, rx, ry, 4)  # compile
    with kernel_history() as history:
        render_pixels(rays, rx, ry, 4)
    print(
        f"Uniform 4x4 on the {len(rx)} pixels the neighbour test refines at T = {threshold:g}: "
        f"{per_ray_ns(tracing_passes(history.kernels))}."
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenes", nargs="*", type=Path, default=SCENES)
    parser.add_argument("--size", default="1024x1024")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    import whitted

    variant = whitted.register()
    width, height = (int(v) for v in args.size.split("x"))
    print(f"# Adaptive supersampling against uniform 4x4 ({variant}, {args.size}, warm medians of {args.repeat})")
    for scene in args.scenes:
        benchmark(scene, width, height, args.repeat)
    return 0


if __name__ == "__main__":
    sys.exit(main())
