"""The command line as a package: one module a command, imported only when it runs or its help is
asked for; `whitted --version` and every `--help` load neither Mitsuba, Dr.Jit nor numpy, and
build without them installed; README's synopsis is the one argparse prints."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest

from conftest import ROOT

HEAVY = ("mitsuba", "drjit", "numpy")
COMMAND_NAMES = ["render", "explain", "stages", "effects", "compare", "check", "study"]

# `python -c` with these packages made impossible to import: the command runs as where they are
# not installed (an import of any of them raises ImportError)
WITHOUT_HEAVY = """
import sys
class Missing:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {heavy!r}:
            raise ImportError(f"No module named {{name!r}} (hidden by the test)")
sys.meta_path.insert(0, Missing())
from whitted.tools.cli import main
sys.exit(main(sys.argv[1:]))
"""


# `python -m whitted ARGS` run by runpy, which lists at exit every module the process imported
LISTING_MODULES = """
import atexit, json, runpy, sys
atexit.register(lambda: print(json.dumps(sorted(sys.modules)), file=sys.stderr))
sys.argv = ["whitted", *sys.argv[1:]]
runpy.run_module("whitted", run_name="__main__")
"""


def modules_imported(*args) -> tuple[subprocess.CompletedProcess, set[str]]:
    """``whitted ARGS`` (as ``python -m whitted``): its result and the name of every module it
    imported."""
    import json

    result = subprocess.run(
        [sys.executable, "-c", LISTING_MODULES, *args], capture_output=True, text=True, cwd=ROOT, timeout=120
    )
    return result, set(json.loads(result.stderr.strip().splitlines()[-1]))


def heavy_in(names: set[str]) -> list[str]:
    return sorted(name for name in names if name.split(".")[0] in HEAVY)


def test_version_loads_neither_mitsuba_drjit_nor_numpy():
    result, names = modules_imported("--version")
    assert result.returncode == 0 and result.stdout.startswith("whitted 0."), result.stdout
    assert "whitted.tools.cli" in names and not heavy_in(names), heavy_in(names)


@pytest.mark.parametrize("command", COMMAND_NAMES)
def test_help_of_each_command_loads_neither_mitsuba_drjit_nor_numpy(command):
    result, names = modules_imported(command, "--help")
    assert result.returncode == 0 and result.stdout.startswith(f"usage: whitted {command} "), result.stdout
    assert not heavy_in(names), heavy_in(names)
    assert {name for name in COMMAND_NAMES if f"whitted.tools.cli.{name}" in names} == {command}


@pytest.mark.parametrize("args", [["--version"], ["--help"], *[[c, "--help"] for c in COMMAND_NAMES]])
def test_the_parser_builds_where_mitsuba_drjit_and_numpy_are_not_installed(args):
    result = subprocess.run(
        [sys.executable, "-c", WITHOUT_HEAVY.format(heavy=HEAVY), *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert result.returncode == 0 and result.stderr == "", result.stderr
    assert result.stdout.startswith("whitted 0." if args == ["--version"] else "usage: whitted")


def test_a_command_run_without_its_packages_is_still_one_line():
    """Past the parser, a render needs Mitsuba: where it is missing, the command says so in one
    line (exit 2), as for any missing run-time package, or at least never in a traceback."""
    result = subprocess.run(
        [sys.executable, "-c", WITHOUT_HEAVY.format(heavy=("flip_evaluator",)), "compare", "a.exr", "b.exr"],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert result.returncode == 2 and result.stderr.count("\n") == 1, result.stderr
    assert "flip-evaluator" in result.stderr and "not installed" in result.stderr


def readme_section(title: str) -> str:
    text = (ROOT / "README.md").read_text()
    return text[text.index(f"\n## {title}\n") :].split("\n## ", 2)[1]


def test_readme_synopsis_is_the_one_argparse_prints():
    from whitted.tools.cli import synopsis

    block = re.search(r"```\n(.*?)```", readme_section("Using it"), re.S).group(1)
    assert block.splitlines() == synopsis()


def test_readme_lists_every_command_with_its_help_line():
    from whitted.tools.cli import COMMANDS

    listed = re.findall(r"^- `(\w+)`: (.*)$", readme_section("Using it"), re.M)
    assert listed == [(name, summary) for name, (_, summary) in COMMANDS.items()]


def test_the_module_of_each_command_has_add_parser_and_run():
    from whitted.tools.cli import COMMANDS, command_module

    assert list(COMMANDS) == COMMAND_NAMES
    for name in COMMANDS:
        module = command_module(name)
        assert callable(module.add_parser) and callable(module.run), name
