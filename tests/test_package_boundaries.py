"""The layers' boundaries: what each folder of the package may import.

- `import whitted` loads neither mitsuba nor drjit (the CLI's start-up, and the LLVM guard that
  must run before drjit is first imported, depend on it);
- whitted.scene, whitted.images and whitted.reference import neither mitsuba nor drjit, nor the
  plugins (bsdfs, textures, integrators), at import and in every module under them: each is
  imported whole in a fresh interpreter and sys.modules is read. (Their functions import nothing
  of Mitsuba either: the source of every module under them is searched for such imports.)
- every import in the package, function-local ones included, goes up README's Layout: a layer
  imports only the layers listed above it and the shared words, which import nothing of the
  package; the public face (whitted/__init__.py, and __main__.py) calls down at call time.
"""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT

PACKAGE = ROOT / "plugins" / "whitted"
FORBIDDEN = (
    "mitsuba",
    "drjit",
    "whitted.bsdfs",
    "whitted.textures",
    "whitted.integrators",
    "whitted.plugin",
    "whitted.render",
    "whitted.sampling",
)
FREE_LAYERS = ("scene", "images", "reference")


def modules_of(layer: str) -> list[str]:
    return sorted(
        "whitted." + ".".join(path.relative_to(PACKAGE).with_suffix("").parts).removesuffix(".__init__")
        for path in (PACKAGE / layer).rglob("*.py")
    )


def loaded_after_importing(modules: list[str]) -> list[str]:
    code = (
        "import sys\n"
        + "".join(f"import {m}\n" for m in modules)
        + f"print(','.join(m for m in {FORBIDDEN!r} if m in sys.modules))"
    )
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
            names = (
                [alias.name for alias in node.names]
                if isinstance(node, ast.Import)
                else [node.module or ""]
                if isinstance(node, ast.ImportFrom) and node.level == 0
                else []
            )
            found += [
                f"{path.name}:{node.lineno} {name}" for name in names if name.split(".")[0] in ("mitsuba", "drjit")
            ]
    assert not found, found


def test_the_boundary_test_sees_a_module_that_imports_mitsuba():
    assert "mitsuba" in loaded_after_importing(["whitted.render.loading"])


# ---- The order of the layers ---------------------------------------------------------------------

SHARED_WORDS = ("errors.py", "raykinds.py", "layers.py", "interrupts.py")
FACE = ("__init__.py", "__main__.py")


def layout_order() -> list[str]:
    """The package's folders and top-level modules in the order of README's Layout block."""
    readme = (ROOT / "README.md").read_text()
    block = re.search(r"## Layout\n.*?```\n(.*?)```", readme, re.S).group(1)
    order = []
    for line in block.splitlines():
        if line.startswith("  ") and not line.startswith("   "):  # a line inside plugins/whitted/
            order += line.strip().split("  ")[0].split()
    return order


def unit_of(module: str) -> str:
    """The layer a module of the package belongs to: its folder ("scene/") or top-level file."""
    parts = module.split(".")
    if len(parts) == 1:
        return "__init__.py"
    return f"{parts[1]}/" if (PACKAGE / parts[1]).is_dir() else f"{parts[1]}.py"


def imports_of(path: Path) -> list[tuple[int, str]]:
    """(line, module of the package) of every import in one file, function-local ones included."""
    name = ".".join(("whitted",) + path.relative_to(PACKAGE).with_suffix("").parts)
    package = name.removesuffix(".__init__") if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package.split(".")[: len(package.split(".")) - node.level + 1] if node.level else []
            module = ".".join(base + ([node.module] if node.module else []))
            targets = [module] + [f"{module}.{alias.name}" for alias in node.names]
        else:
            continue
        for target in targets:
            parts = target.split(".")
            while parts and not (
                PACKAGE.parent.joinpath(*parts).with_suffix(".py").exists() or PACKAGE.parent.joinpath(*parts).is_dir()
            ):
                parts = parts[:-1]  # "from .x import name": name is no module
            if parts and parts[0] == "whitted":
                found.append((node.lineno, ".".join(parts)))
    return found


def edges_against_the_layout() -> list[str]:
    order = layout_order()
    wrong = []
    for path in sorted(PACKAGE.rglob("*.py")):
        where = unit_of(".".join(("whitted",) + path.relative_to(PACKAGE).with_suffix("").parts))
        if path.parent == PACKAGE and path.name in FACE:
            continue
        for line, module in imports_of(path):
            target = unit_of(module)
            if target == where or (target in FACE and where not in SHARED_WORDS):
                continue  # within a layer, or up to the public face
            if where in SHARED_WORDS or target not in order or order.index(target) > order.index(where):
                wrong.append(f"{path.relative_to(PACKAGE)}:{line} imports {module} ({where} -> {target})")
    return wrong


def test_the_layout_lists_every_folder_and_top_level_module_of_the_package():
    present = {f"{p.name}/" for p in PACKAGE.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    present |= {p.name for p in PACKAGE.glob("*.py")} - set(FACE)
    assert sorted(layout_order()) == sorted(present)


def test_every_import_goes_up_the_layout():
    assert edges_against_the_layout() == []


def test_the_layout_test_sees_an_import_that_goes_down(monkeypatch):
    text = (PACKAGE / "scene" / "checks.py").read_text()
    original = Path.read_text
    monkeypatch.setattr(
        Path,
        "read_text",
        lambda self, *a, **k: (
            text + "\nfrom ..render import start\n"
            if self == PACKAGE / "scene" / "checks.py"
            else original(self, *a, **k)
        ),
    )
    assert [edge for edge in edges_against_the_layout() if "scene/checks.py" in edge and "render" in edge]
