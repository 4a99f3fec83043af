"""Does Mitsuba's parallel scene loader fail with our Python plugins? A seeded stress run.

    .venv/bin/python scripts/loader_stress.py [--loads 600] [--processes 6] [--serial] [--seed 1]

Each process loads shipped scenes (chosen by a seeded random generator) with
``mi.load_file(..., parallel=True)`` (or ``parallel=False`` with --serial) and counts the loads
that fail; the failures' first lines are printed. It prints figures and asserts nothing: the
failure it looks for is rare (see docs/python.md, "Errors, parameters and the loader"), so a test could not tell.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
WORKER = r"""
import glob, random, sys
import mitsuba as mi
import whitted
whitted.register("llvm_ad_rgb")
mi.set_log_level(mi.LogLevel.Error)
seed, count, parallel, root = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3] == "1", sys.argv[4]
rng = random.Random(seed)
scenes = sorted(glob.glob(root + "/scenes/**/*.xml", recursive=True))
failures = 0
for _ in range(count):
    path = rng.choice(scenes)
    try:
        scene = mi.load_file(path, parallel=parallel, width=8, height=8)
        del scene
    except Exception as exc:
        failures += 1
        print("FAIL", path, str(exc).splitlines()[0][:160], flush=True)
print("COUNT", failures, count, flush=True)
"""


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--loads", type=int, default=600, help="loads in all")
    parser.add_argument("--processes", type=int, default=6, help="fresh processes they are shared by")
    parser.add_argument("--serial", action="store_true", help="parallel=False (what whitted uses)")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    per_process = max(1, args.loads // args.processes)
    failures = loads = 0
    for k in range(args.processes):
        result = subprocess.run(
            [
                sys.executable,
                "-c",
                WORKER,
                str(args.seed + k),
                str(per_process),
                "0" if args.serial else "1",
                str(ROOT),
            ],
            capture_output=True,
            text=True,
        )
        for line in result.stdout.splitlines():
            if line.startswith("FAIL"):
                print(line)
            elif line.startswith("COUNT"):
                _, failed, count = line.split()
                failures, loads = failures + int(failed), loads + int(count)
    mode = "serial" if args.serial else "parallel"
    print(f"{mode} loads: {failures} failed of {loads} (seed {args.seed}, {args.processes} processes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
