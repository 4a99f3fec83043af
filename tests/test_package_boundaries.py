"""The layers' boundaries: what each folder of the package may import.

- `import whitted` loads neither mitsuba nor drjit (the CLI's start-up, and the LLVM guard that
  must run before drjit is first imported, depend on it);
- whitted.scene, whitted.images and whitted.reference import neither mitsuba nor drjit, nor the
  plugins (bsdfs, textures, integrators), at import and in every module under them: each is
  imported whole in a fresh interpreter and sys.modules is read. (Their functions import nothing
  of Mitsuba either: the source of every module under them is searched for such imports.)
"""

from __future__ import annotations

import ast
import subprocess
import sys

import pytest

from conftest import ROOT

PACKAGE = ROOT / "plugins" / "whitted"
FORBIDDEN = ("mitsuba", "drjit", "whitted.bsdfs", "whitted.textures", "whitted.integrators",
             "whitted.plugin", "whitted.render", "whitted.sampling")
FREE_LAYERS = ("scene", "images", "reference")


def modules_of(layer: str) -> list[str]:
    return sorted("whitted." + ".".join(path.relative_to(PACKAGE).with_suffix("").parts).removesuffix(".__init__")
                  for path in (PACKAGE / layer).rglob("*.py"))


def loaded_after_importing(modules: list[str]) -> list[str]:
    code = ("import sys\n" + "".join(f"import {m}\n" for m in modules) +
            f"print(','.join(m for m in {FORBIDDEN!r} if m in sys.modules))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert result.returncode == 0, result.stderr
    return [name for name in result.stdout.strip().split(",") if name]


def test_import_whitted_loads_neither_mitsuba_nor_drjit():
    assert not {"mitsuba", "drjit"} & set(loaded_after_importing(["whitted"]))


@pytest.mark.parametrize("layer", FREE_LAYERS)
def test_a_mitsuba_free_layer_loads_no_mitsuba_and_no_plugin(layer):
    assert modules_of(layer) and loaded_after_importing(modules_of(layer)) == []


@pytest.mark.parametrize("layer", FREE_LAYERS)
def test_no_function_of_a_mitsuba_free_layer_imports_mitsuba(layer):
    found = []
    for path in (PACKAGE / layer).rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([alias.name for alias in node.names] if isinstance(node, ast.Import) else
                     [node.module or ""] if isinstance(node, ast.ImportFrom) and node.level == 0 else [])
            found += [f"{path.name}:{node.lineno} {name}" for name in names if name.split(".")[0] in ("mitsuba", "drjit")]
    assert not found, found


def test_the_boundary_test_sees_a_module_that_imports_mitsuba():
    assert "mitsuba" in loaded_after_importing(["whitted.render.loading"])
