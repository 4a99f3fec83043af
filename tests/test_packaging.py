"""The package as installed, not only as cloned: its packages, and its scenes from any directory.

- pyproject.toml lists the packages explicitly (the shipped scenes, scenes/, are mapped onto
  ``whitted.shipped_scenes``, which setuptools' discovery would not find): the list is the tree's, every
  folder of plugins/whitted with an __init__.py and every folder of scenes/, and nothing else; the
  wheel builds without a warning.
- A wheel built from the tree and installed (not editable) into a fresh virtual environment whose
  other packages are the test environment's (a .pth file: nothing is downloaded), its ``whitted``
  command run from another directory: ``whitted stages`` renders the shipped stages, ``whitted
  render brief`` the shipped brief, and the shipped scenes are the installed copy's, not the
  source tree's.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT, pyproject


def test_the_packages_listed_in_pyproject_are_the_trees():
    config = pyproject()["tool"]["setuptools"]
    tree = {
        ".".join(path.parent.relative_to(ROOT / "plugins").parts)
        for path in (ROOT / "plugins" / "whitted").rglob("__init__.py")
    }
    scenes = {
        ".".join(("whitted", "shipped_scenes", *folder.relative_to(ROOT / "scenes").parts))
        for folder in [ROOT / "scenes", *(ROOT / "scenes").rglob("*")]
        if folder.is_dir()
    }
    assert set(config["packages"]) == tree | scenes
    assert config["package-dir"]["whitted.shipped_scenes"] == "scenes"


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """(the wheel built from the tree, what the build printed)."""
    wheels = tmp_path_factory.mktemp("wheels")
    result = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "-v", "--no-deps", str(ROOT), "-w", str(wheels)],
        capture_output=True,
        text=True,
        cwd=wheels,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    (wheel,) = wheels.glob("whitted_mitsuba-*.whl")
    return wheel, result.stdout + result.stderr


@pytest.fixture(scope="module")
def installed(built, tmp_path_factory):
    """(the fresh environment's bin folder, a working folder outside the tree)."""
    import sysconfig

    base = tmp_path_factory.mktemp("installed")
    venv, elsewhere = base / "venv", base / "elsewhere"
    elsewhere.mkdir()
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, capture_output=True)
    python = venv / "bin" / "python"
    packages = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    ours = sysconfig.get_path("purelib")  # Mitsuba, Dr.Jit, numpy, ... of the test environment
    Path(packages, "test_environment.pth").write_text(ours + "\n")
    subprocess.run(
        [sys.executable, "-m", "pip", "--python", str(python), "install", "-q", "--no-deps", str(built[0])],
        check=True,
        capture_output=True,
        cwd=base,
    )
    return venv / "bin", elsewhere


def run_installed(installed, *args, program="python"):
    bin_folder, elsewhere = installed
    return subprocess.run(
        [str(bin_folder / program), *args],
        capture_output=True,
        text=True,
        cwd=elsewhere,
        timeout=300,
        env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"},
    )


def test_the_installed_package_finds_its_own_shipped_scenes(installed):
    result = run_installed(
        installed,
        "-c",
        "import whitted, whitted.scene.shipped as s; print(whitted.__file__); print(s.folder()); print(len(s.names()))",
    )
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


def test_the_wheel_builds_without_a_warning(built):
    _, log = built
    warnings = [line.strip() for line in log.splitlines() if re.search(r"\w+Warning\b|would be ignored", line)]
    assert warnings == []


# In the installed environment, mitsuba imported before whitted (no DRJIT_LIBLLVM_PATH set):
# which libLLVM Dr.Jit loaded, and whether llvm_ad_rgb renders with it
MITSUBA_FIRST = r"""
import json, os
import mitsuba as mi
import whitted
from whitted import libllvm
whitted.register("llvm_ad_rgb")
image = mi.render(mi.load_dict(mi.cornell_box()), spp=1)
loaded = sorted({os.path.realpath(line.split()[-1]) for line in open("/proc/self/maps") if "libLLVM" in line})
print(json.dumps({"how": libllvm.how, "loaded": loaded, "shape": list(image.shape)}))
"""


@pytest.mark.skipif(
    not (Path(sys.prefix) / "lib" / "libLLVM.so.19.1").is_file(),
    reason="this environment has no packaged libLLVM beside its Python (scripts/install.sh makes one)",
)
def test_the_wheel_installed_by_pip_points_drjit_at_the_environments_libllvm_with_mitsuba_first(installed):
    """The wheel's own .pth file, not install.sh: in a fresh environment where pip installed the
    wheel, and whose lib/ holds the libLLVM that karellen-llvm-core installs there (linked from
    this environment's, as pip would have put it), mitsuba imported first still gets it."""
    import json

    bin_folder, _ = installed
    purelib = subprocess.run(
        [str(bin_folder / "python"), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    assert (Path(purelib) / "whitted-libllvm.pth").is_file()
    lib = bin_folder.parent / "lib"
    for item in (Path(sys.prefix) / "lib").iterdir():
        if item.name.startswith("libLLVM") or item.name == "x86_64-unknown-linux-gnu":
            if not (lib / item.name).exists():
                (lib / item.name).symlink_to(item)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "DRJIT_LIBLLVM_PATH")}
    result = subprocess.run(
        [str(bin_folder / "python"), "-c", MITSUBA_FIRST],
        capture_output=True,
        text=True,
        cwd=installed[1],
        timeout=300,
        env=env,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    seen = json.loads(result.stdout.strip().splitlines()[-1])
    assert seen["how"] == "packaged" and seen["loaded"] == [os.path.realpath(lib / "libLLVM.so.19.1")], seen
    assert seen["shape"][2] == 3
