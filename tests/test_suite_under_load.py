"""scripts/suite_under_load.py: the suite beside busy processes, which it stops when done."""

from __future__ import annotations

import subprocess
import sys

from conftest import ROOT

SCRIPT = ROOT / "scripts" / "suite_under_load.py"
QUICK = "tests/tools/test_cli.py::test_progress_in_a_log_leaves_out_quick_steps"


def run_script(*args) -> tuple[subprocess.CompletedProcess, int]:
    """The script's result, and how many of its spinners are still running after it ended (found
    by their command line, which names the script's process)."""
    process = subprocess.Popen(
        [sys.executable, SCRIPT, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT
    )
    stdout, stderr = process.communicate(timeout=300)
    found = subprocess.run(["pgrep", "-fc", f"spinner-of-{process.pid}$"], capture_output=True, text=True)
    return subprocess.CompletedProcess(process.args, process.returncode, stdout, stderr), int(found.stdout or 0)


def test_each_run_is_one_line_and_the_spinners_stop():
    result, left = run_script("--runs", "2", "--spinners", "2", "--", QUICK)
    assert result.returncode == 0, result.stdout + result.stderr
    lines = result.stdout.strip().splitlines()
    assert [line.split(":")[0] for line in lines] == ["run 1/2 with 2 spinners", "run 2/2 with 2 spinners"]
    assert all("1 passed" in line for line in lines), lines
    assert left == 0


def test_a_failing_run_fails_the_script_and_keeps_its_log():
    missing = "tests/no_such_test_file.py"
    result, left = run_script("--runs", "1", "--spinners", "1", "--", missing)
    assert result.returncode == 1 and "log: out/suite_under_load_run1.log" in result.stdout, result.stdout
    assert missing in (ROOT / "out" / "suite_under_load_run1.log").read_text()
    assert left == 0
