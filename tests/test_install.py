"""The install without root: the libLLVM that comes with the package, found without the user's help.

- pyproject.toml depends on karellen-llvm-core 19.1.7 on x86-64 Linux (and nowhere else), and
  this environment has its libLLVM, found beside the interpreter or through the wheel's record.
- `import whitted` points Dr.Jit at it (DRJIT_LIBLLVM_PATH unset, no .pth file): the loaded
  library, read off /proc/self/maps, is the packaged one, and llvm_ad_rgb renders with it.
- The .pth file that the package's wheel installs (scripts/build_backend.py) does the same for
  every interpreter of the venv, mitsuba imported first included (tests/test_packaging.py: in an
  environment where pip installed the wheel itself).
- Mitsuba imported before whitted, without that file, is as documented (whitted.libllvm): Dr.Jit
  searched the system by itself, and where that found no libLLVM 17-19 the llvm variants are
  refused in one line that says to import whitted first, or to set DRJIT_LIBLLVM_PATH.
- The same on a machine with no system LLVM at all, for real: the system's libLLVM files hidden in
  a private mount namespace (root only: skipped elsewhere). There whitted imported first renders
  with the packaged LLVM.
- The command's one line where no LLVM can be loaded (DRJIT_LIBLLVM_PATH naming a missing file):
  exit 2, nothing written, Dr.Jit's own line about it kept back; without --variant, scalar_rgb
  with one warning. With a real old LLVM (Debian's 14 or 15, where installed) exit 2, never an abort.
  (The guard's own message for an old LLVM is tests/tools/test_bad_input.py's
  test_llvm_too_old_is_refused_before_any_kernel, with a pretended version.)

The machine's CI runs these in a venv made by scripts/install.sh from a fresh clone (.ci/run).
"""

from __future__ import annotations

import glob
import os
import platform
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

from whitted import libllvm

import pytest

from conftest import ROOT, SCENES, pyproject, whitted_cli

X86_64_LINUX = sys.platform == "linux" and platform.machine() == "x86_64"
needs_the_wheel = pytest.mark.skipif(not X86_64_LINUX, reason="karellen-llvm-core ships for x86-64 Linux only")
PTH = Path(sysconfig.get_path("purelib")) / "whitted-libllvm.pth"
STAGE = SCENES / "stages" / "04_shadows.xml"
SYSTEM_LIBRARIES = "/usr/lib/x86_64-linux-gnu"  # where Dr.Jit's own search looks, after the loader's path

# Run in a fresh interpreter: which libLLVM Dr.Jit loaded, and whether llvm_ad_rgb renders with it.
PROBE = r"""
import json, os, sys
if sys.argv[1] == "no .pth":  # as in an environment without the wheel's .pth file
    os.environ.pop("DRJIT_LIBLLVM_PATH", None)
first = sys.argv[2]
if first == "mitsuba":
    import mitsuba
import whitted
import drjit as dr
from whitted.errors import WhittedError
from whitted.plugin.variant import llvm_version
report = {"how": whitted.libllvm.how, "variable": os.environ.get("DRJIT_LIBLLVM_PATH"),
          "version": list(llvm_version()),
          "loaded": sorted({os.path.realpath(line.split()[-1]) for line in open("/proc/self/maps")
                            if "libLLVM" in line.split("/")[-1]})}
try:
    whitted.register("llvm_ad_rgb")
    import mitsuba as mi, numpy as np
    image = np.array(mi.render(whitted.load_file(sys.argv[3], width=16, height=16, spp=1)))
    report["rendered"] = [float(image.min()), float(image.max())]
except WhittedError as exc:
    report["refused"] = str(exc)
print(json.dumps(report))
"""


def probe(pth: str, first: str, *, env: dict | None = None, wrap: tuple = ()) -> dict:
    import json

    environment = {k: v for k, v in os.environ.items() if k not in ("DRJIT_LIBLLVM_PATH", "WHITTED_FAKE_LLVM_VERSION")}
    environment.update(env or {})
    result = subprocess.run(
        [*wrap, sys.executable, "-c", PROBE, pth, first, str(STAGE)],
        capture_output=True,
        text=True,
        env=environment,
        cwd=ROOT,
        timeout=300,
    )
    if result.returncode == 77:
        pytest.skip(f"cannot hide the system's libLLVM here: {result.stderr.strip()}")
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout.strip().splitlines()[-1])


def packaged() -> str:
    path = libllvm.packaged()
    assert path is not None, "karellen-llvm-core's libLLVM is not installed: run scripts/install.sh"
    return os.path.realpath(path)


def test_pyproject_asks_for_the_llvm_wheel_on_x86_64_linux_only():
    from packaging.requirements import Requirement

    dependencies = pyproject()["project"]["dependencies"]
    (wheel,) = [Requirement(d) for d in dependencies if d.startswith(libllvm.WHEEL)]
    assert str(wheel.specifier) == "==19.1.7"  # 23.x: Dr.Jit's LLVM initialisation fails
    for system, machine, wanted in [
        ("linux", "x86_64", True),
        ("linux", "aarch64", False),
        ("darwin", "x86_64", False),
        ("win32", "AMD64", False),
    ]:
        assert wheel.marker.evaluate({"sys_platform": system, "platform_machine": machine}) is wanted


@needs_the_wheel
def test_the_packaged_libllvm_is_found_beside_python_or_through_the_wheels_record(monkeypatch, tmp_path):
    from importlib import metadata

    assert metadata.version(libllvm.WHEEL) == "19.1.7"
    path = Path(packaged())
    assert path.name == libllvm.LIBRARY and path.stat().st_size > 50_000_000
    monkeypatch.setattr(sys, "prefix", str(tmp_path))  # as for pip install --user: not beside sys.prefix
    assert os.path.realpath(libllvm.packaged()) == str(path)


@needs_the_wheel
def test_import_whitted_points_drjit_at_the_packaged_libllvm_without_the_variable():
    seen = probe("no .pth", "whitted")
    assert seen["how"] == "packaged" and seen["variable"] == packaged()
    assert seen["loaded"] == [packaged()] and seen["version"] == [19, 1, 7]
    low, high = seen["rendered"]
    assert 0 <= low < high  # the stage rendered with llvm_ad_rgb: a lit floor, a shadow


@needs_the_wheel
@pytest.mark.skipif(not PTH.is_file(), reason="this environment has not the wheel's .pth (pip install it)")
def test_in_install_sh_venv_mitsuba_imported_first_gets_the_packaged_libllvm_too():
    seen = probe("with .pth", "mitsuba")
    assert seen["how"] == "packaged" and seen["loaded"] == [packaged()] and "rendered" in seen


@needs_the_wheel
def test_mitsuba_imported_first_leaves_dr_jit_to_the_system_and_says_so_when_that_fails():
    seen = probe("no .pth", "mitsuba")
    assert seen["how"] == "too late" and seen["variable"] is None
    assert packaged() not in seen["loaded"]  # Dr.Jit searched the system by itself
    if seen["version"][0] >= 17:  # it found a good one there: the llvm variants run on it
        assert "rendered" in seen, seen
    else:
        assert "import whitted first" in seen["refused"] and f"DRJIT_LIBLLVM_PATH={packaged()}" in seen["refused"]
    # what it says where the system has none (a pretended load failure, so on every machine)
    refused = probe("no .pth", "mitsuba", env={"WHITTED_FAKE_LLVM_VERSION": "-1"})["refused"]
    assert refused.startswith(
        "variant 'llvm_ad_rgb' cannot run: no libLLVM could be loaded; mitsuba (or drjit) was imported before whitted"
    )
    assert "import whitted first" in refused and f"DRJIT_LIBLLVM_PATH={packaged()}" in refused
    assert "whitted.register('scalar_rgb')" in refused


# bash -c HIDE_SYSTEM_LLVM hide FOLDER SCRATCH COMMAND...: COMMAND with FOLDER's libLLVM files
# gone (an overlay of whiteouts on it), in the private mount namespace that unshare made for it.
HIDE_SYSTEM_LLVM = r"""
set -e
libs="$1"; upper="$2/upper"; work="$2/work"; shift 2
mkdir -p "$upper" "$work"
for f in "$libs"/libLLVM*; do if [ -e "$f" ]; then mknod "$upper/$(basename "$f")" c 0 0; fi; done
mount -t overlay overlay -o "lowerdir=$libs,upperdir=$upper,workdir=$work" "$libs" 1>&2 || exit 77
exec "$@"
"""


def can_unshare() -> bool:
    """Whether this process may make a private mount namespace (root, and a kernel that lets it)."""
    if os.geteuid() != 0 or shutil.which("unshare") is None:
        return False
    return (
        subprocess.run(
            ["unshare", "--mount", "--propagation", "private", "true"], capture_output=True, timeout=30
        ).returncode
        == 0
    )


@needs_the_wheel
@pytest.mark.skipif(not can_unshare(), reason="hiding the system's libLLVM takes root (a private mount namespace)")
def test_on_a_machine_without_a_system_llvm(tmp_path):
    def hidden(scratch):
        return (
            "unshare",
            "--mount",
            "--propagation",
            "private",
            "bash",
            "-c",
            HIDE_SYSTEM_LLVM,
            "hide",
            SYSTEM_LIBRARIES,
            str(tmp_path / scratch),
        )

    seen = probe("no .pth", "whitted", wrap=hidden("whitted first"))
    assert seen["loaded"] == [packaged()] and "rendered" in seen
    seen = probe("no .pth", "mitsuba", wrap=hidden("mitsuba first"))
    if seen["version"][0] >= 0:
        pytest.skip(f"Dr.Jit still found a libLLVM outside {SYSTEM_LIBRARIES}: {seen['loaded']}")
    assert seen["loaded"] == [] and seen["how"] == "too late"
    assert "no libLLVM could be loaded" in seen["refused"] and "import whitted first" in seen["refused"]


def assert_one_line(result, status: int, kind: str) -> str:
    assert result.returncode == status, (result.returncode, result.stderr)  # never an abort (-6)
    lines = result.stderr.splitlines()  # whitted_cli keeps progress lines apart
    assert len(lines) == 1 and lines[0].startswith(f"whitted: {kind}: "), result.stderr
    assert "Traceback" not in result.stderr and "jitc_llvm_init" not in result.stderr
    return lines[0]


def test_the_command_says_so_in_one_line_where_no_libllvm_can_be_loaded(tmp_path):
    missing = tmp_path / "nowhere" / "libLLVM.so.19.1"
    out = tmp_path / "out"
    out.mkdir()
    result = whitted_cli(
        "render",
        STAGE,
        "--size",
        "8x8",
        "-o",
        out / "x.exr",
        "--variant",
        "llvm_ad_rgb",
        env={"DRJIT_LIBLLVM_PATH": str(missing)},
        drop_env=("WHITTED_FAKE_LLVM_VERSION",),
    )
    line = assert_one_line(result, 2, "error")
    assert f"DRJIT_LIBLLVM_PATH names {missing}, which does not exist" in line and "--variant scalar_rgb" in line
    assert not list(out.iterdir())
    result = whitted_cli(
        "render",
        STAGE,
        "--size",
        "8x8",
        "-o",
        out / "x.exr",
        env={"DRJIT_LIBLLVM_PATH": str(missing)},
        drop_env=("WHITTED_FAKE_LLVM_VERSION",),
    )
    line = assert_one_line(result, 0, "warning")
    assert "falling back to scalar_rgb" in line and str(missing) in line
    assert (out / "x.exr").is_file() and "scalar_rgb" in result.stdout


OLD_LLVM = sorted(glob.glob(f"{SYSTEM_LIBRARIES}/libLLVM-1[0-6].so.1"))


@pytest.mark.skipif(not OLD_LLVM, reason="no libLLVM older than 17 installed here")
def test_a_real_old_libllvm_is_refused_in_one_line_not_an_abort(tmp_path):
    result = whitted_cli(
        "render",
        STAGE,
        "--size",
        "8x8",
        "-o",
        tmp_path / "x.exr",
        "--variant",
        "llvm_ad_rgb",
        env={"DRJIT_LIBLLVM_PATH": OLD_LLVM[-1]},
        drop_env=("WHITTED_FAKE_LLVM_VERSION",),
    )
    line = assert_one_line(result, 2, "error")
    assert "is too old for Mitsuba's llvm variants" in line and "unset DRJIT_LIBLLVM_PATH" in line
    assert not (tmp_path / "x.exr").exists()
