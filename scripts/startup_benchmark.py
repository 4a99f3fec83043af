"""What a render costs outside its kernel: ``whitted render`` against the floor that no Mitsuba
program avoids (Python, ``import whitted, mitsuba``, ``mi.set_variant``), warm medians.

    .venv/bin/python scripts/startup_benchmark.py [--size 1200x1200] [--repeat 5] [--scene brief]

Each run is a fresh process. The render's own figures come from its statistics line (load,
compile, render) and its "wrote" line (writing the EXR and the PNG); "outside the kernel" is the
process's wall time less compile and render; "beyond the floor" is that less the floor. Prints a
Markdown table (nothing is asserted here); run it on a quiet machine for figures to compare.
"""

from __future__ import annotations

import argparse
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

FLOOR = "import whitted, mitsuba as mi; mi.set_variant('llvm_ad_rgb')"
STATS = re.compile(r"load (?P<load>[\d.]+) s, compile (?P<compile>[\d.]+) s, render (?P<render>[\d.]+) s")
WROTE = re.compile(r"^wrote .* \((?P<write>[\d.]+) s\)$", re.M)


def timed(command: list[str]) -> tuple[float, str]:
    started = time.perf_counter()
    result = subprocess.run(command, capture_output=True, text=True)
    seconds = time.perf_counter() - started
    if result.returncode != 0:
        sys.exit(f"startup_benchmark: {' '.join(command)} failed: {result.stderr.strip()[-500:]}")
    return seconds, result.stdout


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--size", default="1200x1200")
    parser.add_argument("--repeat", type=int, default=5, help="warm runs of each (the median is kept)")
    parser.add_argument("--scene", default="brief")
    args = parser.parse_args()
    if args.repeat < 1:
        parser.error("--repeat must be at least 1")

    floors, rows = [], []
    with tempfile.TemporaryDirectory() as folder:
        render = [
            sys.executable,
            "-m",
            "whitted",
            "render",
            args.scene,
            "--size",
            args.size,
            "-o",
            str(Path(folder) / "x.exr"),
        ]
        timed(render)  # compiles the kernels into Dr.Jit's cache: the runs below are warm
        for _ in range(args.repeat):
            floors.append(timed([sys.executable, "-c", FLOOR])[0])
            wall, out = timed(render)
            figures = {key: float(value) for key, value in STATS.search(out).groupdict().items()}
            figures["write"] = float(WROTE.search(out).group("write"))
            figures["wall"] = wall
            rows.append(figures)
    floor = statistics.median(floors)
    median = {key: statistics.median(row[key] for row in rows) for key in rows[0]}
    outside = statistics.median(row["wall"] - row["compile"] - row["render"] for row in rows)
    print(f"{args.scene} at {args.size}, medians of {args.repeat} warm runs, each a fresh process\n")
    print("| what | seconds |\n|---|---|")
    print(f'| floor: python -c "{FLOOR}" | {floor:.2f} |')
    print(f"| whitted render, wall | {median['wall']:.2f} |")
    print(f"| of it: load (parse, check, load into Mitsuba) | {median['load']:.2f} |")
    print(f"| of it: compile + render (the kernel) | {median['compile'] + median['render']:.2f} |")
    print(f"| of it: writing the EXR and PNG | {median['write']:.2f} |")
    print(f"| outside the kernel | {outside:.2f} |")
    print(f"| **beyond the floor** | **{outside - floor:.2f}** |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
