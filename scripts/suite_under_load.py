"""The test suite on a busy machine: README's test command, run while other processes keep every
core busy, several times in a row. A test that passes only when the machine is quiet fails here.

    .venv/bin/python scripts/suite_under_load.py                 # 3 runs, one spinner a core
    .venv/bin/python scripts/suite_under_load.py --runs 1 --spinners 4 -- tests/tools -x

Each spinner is a Python process spinning at the same priority as the tests, for at most
``--max-hours`` (it stops by itself even if this script is killed). Prints one line a run (its
pytest summary and wall time) and the load average seen; exits 0 only if every run passed.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SPIN = """
import sys, time
deadline = time.monotonic() + float(sys.argv[1])
while time.monotonic() < deadline:
    for _ in range(1_000_000):
        pass
"""


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=3, help="suite runs in a row (default 3)")
    parser.add_argument(
        "--spinners",
        type=int,
        default=os.cpu_count() or 2,
        help="busy processes beside the suite (default: one a core)",
    )
    parser.add_argument(
        "--max-hours", type=float, default=4.0, help="a spinner stops by itself after this long (default 4)"
    )
    parser.add_argument("pytest_args", nargs="*", help="after --: passed to pytest (default: -q, as README)")
    args = parser.parse_args()
    if args.runs < 1 or args.spinners < 0 or args.max_hours <= 0:
        parser.error("--runs must be 1 or more, --spinners 0 or more, --max-hours above 0")

    # the last argument names this script's process, so that its spinners can be told apart
    spinners = [
        subprocess.Popen([sys.executable, "-c", SPIN, str(args.max_hours * 3600), f"spinner-of-{os.getpid()}"])
        for _ in range(args.spinners)
    ]
    failed = 0
    try:
        for run in range(1, args.runs + 1):
            started = time.perf_counter()
            result = subprocess.run(
                [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *args.pytest_args],
                cwd=ROOT,
                capture_output=True,
                text=True,
            )
            seconds = time.perf_counter() - started
            lines = result.stdout.strip().splitlines()
            summary = lines[-1] if lines else "(no output)"
            if result.returncode != 0:
                failed += 1
                log = ROOT / "out" / f"suite_under_load_run{run}.log"
                log.parent.mkdir(parents=True, exist_ok=True)
                log.write_text(result.stdout + result.stderr)
                summary += f" (log: {log.relative_to(ROOT)})"
            load = ", ".join(f"{value:.1f}" for value in os.getloadavg())
            print(
                f"run {run}/{args.runs} with {args.spinners} spinners: {summary}; {seconds:.0f} s wall; "
                f"load average {load}",
                flush=True,
            )
    finally:
        for spinner in spinners:
            spinner.kill()
        for spinner in spinners:
            spinner.wait()
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
