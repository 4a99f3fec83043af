"""Timings that the issues ask for, printed as Markdown tables (nothing is asserted here).

    .venv/bin/python scripts/benchmark.py stages  [--size 512x512]   # cold and warm per stage
    .venv/bin/python scripts/benchmark.py engines [--size 128x128]   # Mitsuba vs the reference
    .venv/bin/python scripts/benchmark.py brief   [--size 1200x1200 --aa 2]

"cold" is a fresh process with an empty Dr.Jit kernel cache (a fresh HOME, where Dr.Jit keeps
its cache), "warm" the same command again. Each row: the process's wall time and the figures of
its statistics line (compile, render, rays).
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
STAGES = sorted((ROOT / "scenes" / "stages").glob("*.xml"))
LINE = re.compile(
    r"compile (?P<compile>[\d.]+) s, render (?P<render>[\d.]+) s; rays: (?P<rays>.*) "
    r"\((?P<speed>[\d.]+) Mrays/s\)"
)


def whitted(args: list[str], home: str, out: Path) -> dict:
    """Run ``whitted render`` in a fresh process; its wall time and statistics."""
    env = {**os.environ, "HOME": home}
    start = time.perf_counter()
    result = subprocess.run(
        [sys.executable, "-m", "whitted", "render", *args, "-o", str(out)],
        capture_output=True,
        text=True,
        env=env,
        cwd=ROOT,
    )
    wall = time.perf_counter() - start
    if result.returncode != 0:
        raise SystemExit(f"benchmark: {' '.join(args)} failed: {result.stderr.strip()}")
    match = LINE.search(result.stdout)
    rays = dict(
        (kind.strip().rsplit(" ", 1)[0], int(kind.strip().rsplit(" ", 1)[1])) for kind in match["rays"].split(",")
    )
    return {
        "wall": wall,
        "compile": float(match["compile"]),
        "render": float(match["render"]),
        "speed": float(match["speed"]),
        "rays": rays,
    }


def stages(size: str) -> None:
    print("| stage | cold: process s | compile s | render s | warm: process s | render s | Mrays/s |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as folder:
        for scene in STAGES + [ROOT / "scenes" / "brief.xml"]:
            home = tempfile.mkdtemp(dir=folder)  # an empty kernel cache for each scene
            out = Path(folder) / f"{scene.stem}.exr"
            cold = whitted([str(scene), "--size", size], home, out)
            warm = whitted([str(scene), "--size", size], home, out)
            print(
                f"| {scene.stem} | {cold['wall']:.2f} | {cold['compile']:.2f} | {cold['render']:.2f} | "
                f"{warm['wall']:.2f} | {warm['render']:.2f} | {warm['speed']:.1f} |"
            )


def engines(size: str) -> None:
    from whitted.tools.compare import compare_files

    print(
        "| scene | mitsuba s (process) | reference s (process) | FLIP | ΔE2000 mean | p99 | "
        "mean abs | max abs | px > 0.01 |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    scenes = STAGES + [ROOT / "scenes" / "brief.xml", ROOT / "scenes" / "brief_original.xml"]
    with tempfile.TemporaryDirectory() as folder:
        home = tempfile.mkdtemp(dir=folder)
        for scene in scenes:
            mine, ref = Path(folder) / f"{scene.stem}_mi.exr", Path(folder) / f"{scene.stem}_ref.exr"
            whitted([str(scene), "--size", size], home, mine)  # fills the kernel cache
            m = whitted([str(scene), "--size", size], home, mine)
            r = whitted([str(scene), "--size", size, "--engine", "reference"], home, ref)
            metrics = compare_files(ref, mine)
            print(
                f"| {scene.stem} | {m['wall']:.2f} | {r['wall']:.2f} | {metrics['flip_mean']:.2g} | "
                f"{metrics['de2000_mean']:.2g} | {metrics['de2000_p99']:.2g} | {metrics['mean_abs']:.2g} | "
                f"{metrics['max_abs']:.2g} | {100 * metrics['frac_over_0_01']:.2f} % |"
            )


def brief(size: str, aa: int) -> None:
    with tempfile.TemporaryDirectory() as folder:
        home = tempfile.mkdtemp(dir=folder)
        out = Path(folder) / "brief.exr"
        args = [str(ROOT / "scenes" / "brief.xml"), "--size", size, "--aa", str(aa)]
        for label in ("cold", "warm", "warm"):
            run = whitted(args, home, out)
            rays = ", ".join(f"{kind} {count}" for kind, count in run["rays"].items())
            print(
                f"{label}: process {run['wall']:.2f} s, compile {run['compile']:.2f} s, render "
                f"{run['render']:.2f} s; {rays} ({run['speed']:.1f} Mrays/s)"
            )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=("stages", "engines", "brief"))
    parser.add_argument("--size")
    parser.add_argument("--aa", type=int, default=2)
    args = parser.parse_args()
    if args.what == "stages":
        stages(args.size or "512x512")
    elif args.what == "engines":
        engines(args.size or "128x128")
    else:
        brief(args.size or "1200x1200", args.aa)


if __name__ == "__main__":
    main()
