"""The package as installed, not only as cloned: its packages, and its scenes from any directory.

- pyproject.toml lists the packages explicitly (the shipped scenes, scenes/, are mapped onto
  ``whitted.shipped_scenes``, which setuptools' discovery would not find): the list is the tree's, every
  folder of plugins/whitted with an __init__.py, and nothing else.
- A wheel built from the tree and installed (not editable) into a fresh virtual environment whose
  other packages are the test environment's (a .pth file: nothing is downloaded), its ``whitted``
  command run from another directory: ``whitted stages`` renders the shipped stages, ``whitted
  render brief`` the shipped brief, and the shipped scenes are the installed copy's, not the
  source tree's.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def test_the_packages_listed_in_pyproject_are_the_trees():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    tree = {".".join(path.parent.relative_to(ROOT / "plugins").parts)
            for path in (ROOT / "plugins" / "whitted").rglob("__init__.py")}
    assert set(config["packages"]) == tree | {"whitted.shipped_scenes"}
    assert config["package-dir"]["whitted.shipped_scenes"] == "scenes"


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(the fresh environment's bin folder, a working folder outside the tree)."""
    import sysconfig

    base = tmp_path_factory.mktemp("installed")
    wheels, venv, elsewhere = base / "wheels", base / "venv", base / "elsewhere"
    elsewhere.mkdir()
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", str(ROOT), "-w", str(wheels)],
                   check=True, capture_output=True, cwd=base)
    (wheel,) = wheels.glob("whitted_mitsuba-*.whl")
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, capture_output=True)
    python = venv / "bin" / "python"
    packages = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
                              check=True, capture_output=True, text=True).stdout.strip()
    ours = sysconfig.get_path("purelib")  # Mitsuba, Dr.Jit, numpy, ... of the test environment
    Path(packages, "test_environment.pth").write_text(ours + "\n")
    subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "-q", "--no-deps", str(wheel)],
                   check=True, capture_output=True, cwd=base)
    return venv / "bin", elsewhere


def run_installed(installed, *args, program="python"):
    bin_folder, elsewhere = installed
    return subprocess.run([str(bin_folder / program), *args], capture_output=True, text=True, cwd=elsewhere,
                          timeout=300, env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"})


def test_the_installed_package_finds_its_own_shipped_scenes(installed):
    result = run_installed(installed, "-c", "import whitted, whitted.scene.shipped as s; print(whitted.__file__); "
                                            "print(s.folder()); print(len(s.names()))")
    assert result.returncode == 0, result.stderr
    package, scenes, count = result.stdout.split()
    venv = str(installed[0].parent)
    assert package.startswith(venv) and scenes.startswith(venv), result.stdout
    assert int(count) == len(list((ROOT / "scenes").rglob("*.xml")))
    assert (Path(scenes) / "textures" / "floor.png").is_file()


def test_an_installed_whitted_renders_the_stages_from_any_directory(installed):
    out = installed[1] / "stages_out"
    result = run_installed(installed, "stages", "--size", "8x8", "--out", str(out), program="whitted")
    assert result.returncode == 0, result.stderr
    assert (out / "stages.png").is_file() and len(list(out.glob("[0-9][0-9]_*.png"))) == 13


def test_an_installed_whitted_renders_a_shipped_scene_by_its_name(installed):
    out = installed[1] / "brief.exr"
    result = run_installed(installed, "render", "brief", "--size", "8x8", "-o", str(out), program="whitted")
    assert result.returncode == 0, result.stderr
    assert out.is_file() and out.with_suffix(".png").is_file()
