"""Performance and scale, measured in one run and printed as Markdown tables (nothing asserted).

    .venv/bin/python scripts/performance.py [--quick]

1. The integrator against its rays' bare cost: the render kernel's time against the time of as
   many camera rays cast bare through ``scene.ray_intersect`` (full surface interaction, one
   kernel, the same process): brief.xml, stages 04, 07 and 10, at 1200x1200 2x2. Each figure
   is the median of 3 warm runs, the render's and the bare cast's interleaved (this machine's
   noise is about 10 % from run to run).
2. Time outside the kernel of ``whitted render scenes/brief.xml --size 1200x1200 --aa 2``: the
   process's wall time minus its compile and render, and where it goes (each step timed in a
   fresh interpreter doing what the CLI does).
3. Memory and output at scale, ``--aa 4`` from 1024x1024 to 8192x8192: peak memory (the
   process's), the kernel's time and the files' time.
4. How cost grows: time, rays and peak memory against pixels, spp, max_depth and lights.
5. What specialising the kernel saves: per stage at 1024x1024, the kernel's time and IR ops
   with the integrator's ``specialize`` true and false (medians of 5, the two interleaved in one
   process).
6. Any Mitsuba scene: Mitsuba's own Cornell box (mi.cornell_box(), 512x512) at equal spp,
   whitted at max_depth 1 (Mitsuba's units) against C++ ``direct`` with the same emitter samples
   (bsdf_samples 0, and Mitsuba's default 1), and whitted at depth 6 against ``path``: warm
   renders, medians of 7, interleaved.

``--quick`` runs smaller sizes (a smoke test of the script, not the figures).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BRIEF = ROOT / "scenes" / "brief.xml"
STAGES = {
    name: ROOT / "scenes" / "stages" / f"{name}.xml"
    for name in (
        "01_flat",
        "02_diffuse",
        "03_specular",
        "04_shadows",
        "05_cube",
        "06_floor_texture",
        "07_mirror_sphere",
        "08_refraction",
        "09_checker",
        "10_transparent",
        "11_sphere_texture",
        "12_antialiasing",
        "13_tinted_shadows",
    )
}
LINE = re.compile(r"compile (?P<compile>[\d.]+) s, render (?P<render>[\d.]+) s")

# A child process's own measures: run in a fresh interpreter, print one JSON line.
MEASURE = r"""
import json, resource, sys, time
start = time.perf_counter()
import numpy as np
import drjit as dr, mitsuba as mi
import whitted
whitted.register()
mi.set_log_level(mi.LogLevel.Error)
from whitted import load_file
from whitted.render.timing import kernel_history
imported = time.perf_counter() - start
task = json.loads(sys.argv[1])
scene = load_file(task["scene"], **task.get("overrides"))
integrator = scene.integrator()
for key, value in task.get("integrator", {}).items():
    setattr(integrator, key, value)
if task.get("specialize") is False:
    integrator.specialize = False
spp = task.get("spp", 0)
out = {"imported": imported}
def render():
    with kernel_history() as history:
        t = time.perf_counter()
        image = np.array(mi.render(scene, spp=spp))
        seconds = time.perf_counter() - t
    kernels = [k for k in history.kernels if str(k.get("type")).endswith("JIT")]
    big = max(kernels, key=lambda k: k.get("operation_count", 0))
    return image, seconds, big
def bare_setup():
    # as many camera rays as the render cast (all kinds), cast bare: one full ray_intersect each
    total = sum(integrator.ray_counts().values())
    sensor = scene.sensors()[0]
    size = sensor.film().crop_size()
    count = min(total, 1 << 26)
    index = dr.arange(mi.UInt32, count) % (int(size[0]) * int(size[1]))
    film = mi.Point2f((mi.Float(index % int(size[0])) + 0.5) / int(size[0]),
                      (mi.Float(index // int(size[0])) + 0.5) / int(size[1]))
    def bare():
        with kernel_history() as history:
            rays, _ = sensor.sample_ray(0.0, 0.0, film, mi.Point2f(0.5))
            si = scene.ray_intersect(rays)
            dr.eval(si.p, si.sh_frame.n, si.uv, si.t, si.wi)
        return sum(k.get("execution_time", 0) for k in history.kernels
                   if str(k.get("type")).endswith("JIT")) / 1000 * total / count
    bare()  # compile
    return bare
if task.get("both_kernels"):  # specialised and not, interleaved in one process
    for flag in (True, False):
        integrator.specialize = flag
        render()  # compile
    paired = {True: [], False: []}
    for _ in range(task.get("repeats", 5)):
        for flag in (True, False):
            integrator.specialize = flag
            paired[flag].append(render())
    for flag, key in ((True, "on"), (False, "off")):
        out[key] = float(np.median([run[1] for run in paired[flag]]))
        out[key + "_kernel"] = float(np.median([run[2].get("execution_time", 0) / 1000 for run in paired[flag]]))
        out[key + "_ops"] = paired[flag][0][2].get("operation_count")
    print(json.dumps(out))
    sys.exit(0)
render()  # compile
bare = bare_setup() if task.get("bare") else None
repeats = task.get("repeats", 3)  # medians, interleaved: the machine's noise is ~10 % run to run
runs, bares = [], []
for _ in range(repeats):
    runs.append(render())
    if bare is not None:
        bares.append(bare())
image, seconds, big = runs[0]
out.update(seconds=float(np.median([run[1] for run in runs])),
           kernel=float(np.median([run[2].get("execution_time", 0) / 1000 for run in runs])),
           ops=big.get("operation_count"), rays=integrator.ray_counts())
if bares:
    out["bare"] = float(np.median(bares))
out["peak_bytes"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
print(json.dumps(out))
"""


def measure(task: dict) -> dict:
    result = subprocess.run([sys.executable, "-c", MEASURE, json.dumps(task)], capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit(f"performance: {task} failed: {result.stderr.strip()[-2000:]}")
    return json.loads(result.stdout.strip().splitlines()[-1])


def rays_of(result: dict) -> int:
    return sum(result["rays"].values())


def integrator_against_bare(size: int) -> None:
    print(f"\n## 1. The integrator against its rays' bare cost ({size}x{size})\n")
    print("| scene | spp | rays | render kernel s | bare ray_intersect s | ratio |")
    print("|---|---|---|---|---|---|")
    for name, path, spp in (
        ("brief", BRIEF, 4),
        ("04_shadows", STAGES["04_shadows"], 4),
        ("07_mirror_sphere", STAGES["07_mirror_sphere"], 4),
        ("10_transparent", STAGES["10_transparent"], 4),
    ):
        result = measure({"scene": str(path), "overrides": {"width": size, "height": size}, "spp": spp, "bare": True})
        print(
            f"| {name} | {spp} | {rays_of(result) / 1e6:.1f} M | {result['kernel']:.3f} | "
            f"{result['bare']:.3f} | {result['kernel'] / result['bare']:.2f} |",
            flush=True,
        )


# The CLI's render command, step by step with a clock (a fresh interpreter, as the CLI is).
PHASES = r"""
import json, sys, time
start = time.perf_counter()
import mitsuba as mi
mi.set_variant("llvm_ad_rgb")
mitsuba_s = time.perf_counter() - start
import whitted, whitted.tools.cli
from whitted.images.save import save_render
from whitted.render import render_file
whitted.register()
ours_s = time.perf_counter() - start - mitsuba_s
scene, size, out = sys.argv[1:4]
image, stats = render_file(scene, size=size, aa=2)
t = time.perf_counter()
from whitted.images.colour import srgb8
from whitted.render.develop import device_encoder
srgb8(image, device_encoder())
develop_s = time.perf_counter() - t
t = time.perf_counter()
save_render(out, image, encode=device_encoder())
save_s = time.perf_counter() - t
print(json.dumps({"mitsuba": mitsuba_s, "ours": ours_s, "load": stats.load_s,
                  "kernel": stats.compile_s + stats.render_s, "develop": develop_s, "save": save_s}))
"""


def outside_the_kernel(size: int) -> None:
    print(f"\n## 2. Time outside the kernel: whitted render brief.xml --size {size}x{size} --aa 2\n")
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "brief.exr"
        args = [
            sys.executable,
            "-m",
            "whitted",
            "render",
            str(BRIEF),
            "--size",
            f"{size}x{size}",
            "--aa",
            "2",
            "-o",
            str(out),
        ]
        subprocess.run(args, capture_output=True, text=True)  # the kernel cache, warm
        walls = []
        for _ in range(3):
            start = time.perf_counter()
            result = subprocess.run(args, capture_output=True, text=True)
            wall = time.perf_counter() - start
            match = LINE.search(result.stdout)
            walls.append((wall, wall - float(match["render"])))  # render: its compile included
        wall, outside = sorted(walls)[1]
        steps = []
        for _ in range(3):
            result = subprocess.run(
                [sys.executable, "-c", PHASES, str(BRIEF), f"{size}x{size}", str(Path(folder) / "again.exr")],
                capture_output=True,
                text=True,
            )
            if result.returncode != 0:
                raise SystemExit(f"performance: part 2 failed: {result.stderr.strip()[-2000:]}")
            steps.append(json.loads(result.stdout.strip().splitlines()[-1]))
    step = {key: float(sorted(run[key] for run in steps)[1]) for key in steps[0]}
    print(
        "| process wall s | render (compile included) s | outside s | of which: start, import "
        "Mitsuba, set variant s | import + register whitted (loads libLLVM) s | load s | develop s | "
        "write EXR + PNG (develop included) s | rest: arguments, statistics, exit s |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    rest = outside - step["mitsuba"] - step["ours"] - step["load"] - step["save"]
    print(
        f"| {wall:.2f} | {wall - outside:.2f} | {outside:.2f} | {step['mitsuba']:.2f} | "
        f"{step['ours']:.2f} | {step['load']:.2f} | {step['develop']:.3f} | {step['save']:.2f} | "
        f"{rest:.2f} |",
        flush=True,
    )


def at_scale(sizes: list[int]) -> None:
    print("\n## 3. Memory and output at scale (--aa 4)\n")
    print("| size | peak memory GB | wall s | render (compile included) s | files s | files / render |")
    print("|---|---|---|---|---|---|")
    for size in sizes:
        with tempfile.TemporaryDirectory() as folder:
            code = (
                "import resource, subprocess, sys, time; t = time.perf_counter(); "
                "r = subprocess.run(sys.argv[1:], capture_output=True, text=True); "
                "print(time.perf_counter() - t); print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss); "
                "print(r.stdout); print(r.stderr, file=sys.stderr)"
            )
            args = [
                sys.executable,
                "-c",
                code,
                sys.executable,
                "-m",
                "whitted",
                "render",
                str(BRIEF),
                "--size",
                f"{size}x{size}",
                "--aa",
                "4",
                "-o",
                str(Path(folder) / "big.exr"),
            ]
            result = subprocess.run(args, capture_output=True, text=True)
            lines = result.stdout.splitlines()
            wall, peak = float(lines[0]), int(lines[1]) * 1024
            match = LINE.search(result.stdout)
            if match is None:
                print(f"| {size}x{size} | – | – | – | – | failed: {result.stderr.strip()[-300:]} |")
                continue
            kernel = float(match["render"])  # the render call's wall time, compile included
            files = [float(m) for m in re.findall(r"big\.png \(([\d.]+) s\)", result.stdout)]
            write_s = files[0] if files else float("nan")
        print(
            f"| {size}x{size} | {peak / 2**30:.2f} | {wall:.1f} | {kernel:.1f} | {write_s:.1f} | "
            f"{100 * write_s / kernel:.0f} % |",
            flush=True,
        )


def growth(quick: bool) -> None:
    print("\n## 4. How cost grows (brief.xml; render of a warm kernel)\n")
    print("| knob | value | time s | rays | ns per ray | peak memory GB |")
    print("|---|---|---|---|---|---|")
    sizes = [256, 512, 1024] if quick else [256, 512, 1024, 2048, 4096]
    cases = [("pixels", f"{s}x{s}", {"overrides": {"width": s, "height": s}, "spp": 1}) for s in sizes]
    cases += [
        ("spp", spp, {"overrides": {"width": 512, "height": 512}, "spp": spp})
        for spp in ([1, 4, 16] if quick else [1, 4, 16, 64])
    ]
    cases += [
        ("max_depth", depth, {"overrides": {"width": 512, "height": 512, "max_depth": depth}, "spp": 1})
        for depth in ([1, 4, 16] if quick else [1, 2, 4, 8, 16])
    ]
    for name, value, task in cases:
        result = measure({"scene": str(BRIEF), **task})
        rays = rays_of(result)
        print(
            f"| {name} | {value} | {result['seconds']:.3f} | {rays / 1e6:.2f} M | "
            f"{1e9 * result['seconds'] / rays:.0f} | {result['peak_bytes'] / 2**30:.2f} |",
            flush=True,
        )
    text = BRIEF.read_text()
    light = text[text.index("<emitter") : text.index("</emitter>") + len("</emitter>")]
    with tempfile.TemporaryDirectory() as folder:
        for count in [1, 4] if quick else [1, 2, 4, 8]:
            lights = "".join(light.replace('x="15"', f'x="{15 - 4 * k}"') for k in range(count))
            path = Path(folder) / f"lights_{count}.xml"
            path.write_text(text.replace(light, lights).replace('"textures/', f'"{ROOT}/scenes/textures/'))
            result = measure({"scene": str(path), "overrides": {"width": 512, "height": 512}, "spp": 1})
            rays = rays_of(result)
            print(
                f"| lights | {count} | {result['seconds']:.3f} | {rays / 1e6:.2f} M | "
                f"{1e9 * result['seconds'] / rays:.0f} | {result['peak_bytes'] / 2**30:.2f} |",
                flush=True,
            )


def specialised(size: int) -> None:
    print(f"\n## 5. What specialising the kernel saves ({size}x{size}, the stage's spp; medians of 5, interleaved)\n")
    print(
        "| stage | specialised: kernel s | IR ops | everything compiled in: kernel s | IR ops | "
        "kernel time saved | render wall saved |"
    )
    print("|---|---|---|---|---|---|---|")
    for name, path in STAGES.items():
        r = measure({"scene": str(path), "overrides": {"width": size, "height": size}, "both_kernels": True})
        print(
            f"| {name} | {r['on_kernel']:.3f} | {r['on_ops']} | {r['off_kernel']:.3f} | {r['off_ops']} | "
            f"{100 * (1 - r['on_kernel'] / r['off_kernel']):.0f} % | {100 * (1 - r['on'] / r['off']):.0f} % |",
            flush=True,
        )


# The Cornell box's renders, in a fresh interpreter: warm medians, interleaved; one JSON line.
MEASURE_CORNELL = r"""
import json, statistics, sys, time
import numpy as np
import mitsuba as mi
import whitted
whitted.register()
mi.set_log_level(mi.LogLevel.Error)
task = json.loads(sys.argv[1])
box = mi.cornell_box()
box["sensor"]["film"]["width"] = box["sensor"]["film"]["height"] = task["size"]
scene = mi.load_dict(box, parallel=False)
integrators = {name: mi.load_dict(spec, parallel=False) for name, spec in task["integrators"].items()}
times = {name: [] for name in integrators}
means = {}
for round in range(task["repeat"] + 1):  # the first round compiles
    for name, integrator in integrators.items():
        t = time.perf_counter()
        image = np.array(mi.render(scene, integrator=integrator, spp=task["spp"]))
        if round:
            times[name].append(time.perf_counter() - t)
        means[name] = float(image.mean())
print(json.dumps({name: {"s": statistics.median(ts), "mean": means[name]} for name, ts in times.items()}))
"""


def any_scene(size: int, spp_values: list[int]) -> None:
    print(f"\n## 6. Any Mitsuba scene: mi.cornell_box() at {size}x{size} (warm, medians of 7)\n")
    print(
        "| spp | whitted, depth 1, 1 emitter sample s | direct, emitter 1 bsdf 0 s | direct, emitter 1 "
        "bsdf 1 s | whitted, depth 6 s | path, max_depth 7 s | mean: whitted / direct / path |"
    )
    print("|---|---|---|---|---|---|---|")
    integrators = {
        "whitted1": {"type": "whitted", "units": "mitsuba", "max_depth": 1},
        "direct": {"type": "direct", "emitter_samples": 1, "bsdf_samples": 0},
        "direct_mis": {"type": "direct", "emitter_samples": 1, "bsdf_samples": 1},
        "whitted6": {"type": "whitted", "units": "mitsuba", "max_depth": 6},
        "path": {"type": "path", "max_depth": 7},
    }
    for spp in spp_values:
        task = {"size": size, "spp": spp, "repeat": 7, "integrators": integrators}
        out = subprocess.run(
            [sys.executable, "-c", MEASURE_CORNELL, json.dumps(task)],
            capture_output=True,
            text=True,
            cwd=ROOT,
            check=True,
        ).stdout
        r = json.loads(out.strip().splitlines()[-1])
        print(
            f"| {spp} | {r['whitted1']['s']:.3f} | {r['direct']['s']:.3f} | {r['direct_mis']['s']:.3f} | "
            f"{r['whitted6']['s']:.3f} | {r['path']['s']:.3f} | {r['whitted1']['mean']:.4f} / "
            f"{r['direct']['mean']:.4f} / {r['path']['mean']:.4f} |",
            flush=True,
        )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes: a smoke test")
    parser.add_argument(
        "--only", type=int, choices=range(1, 7), action="append", help="run only these parts (1 to 6; repeatable)"
    )
    args = parser.parse_args()
    parts = set(args.only or range(1, 7))
    import mitsuba

    print(f"# Performance (Mitsuba {mitsuba.__version__}, {os.cpu_count()} cores)")
    if 1 in parts:
        integrator_against_bare(256 if args.quick else 1200)
    if 2 in parts:
        outside_the_kernel(256 if args.quick else 1200)
    if 3 in parts:
        at_scale([512, 1024] if args.quick else [1024, 2048, 4096, 8192])
    if 4 in parts:
        growth(args.quick)
    if 5 in parts:
        specialised(128 if args.quick else 1024)
    if 6 in parts:
        any_scene(128 if args.quick else 512, [4] if args.quick else [4, 16, 64])
    return 0


if __name__ == "__main__":
    sys.exit(main())
