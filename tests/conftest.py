"""Shared helpers: small scenes written from snippets, rendered with the Mitsuba engine."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
SCENES = ROOT / "scenes"
FAILURES = ROOT / "out" / "test-failures"


def scene_xml(body: str, *, integrator: str = "", width: int = 9, height: int = 9, spp: int = 1,
              fov: float = 40.0, origin: str = "0, 0, 0", target: str = "0, 0, -1",
              up: str = "0, 1, 0") -> str:
    """A complete scene: a perspective camera, box filter, stratified sampler, whitted integrator."""
    return f"""<scene version="3.0.0">
    <default name="width" value="{width}"/>
    <default name="height" value="{height}"/>
    <default name="spp" value="{spp}"/>
    <default name="max_depth" value="6"/>
    <integrator type="whitted">
        <integer name="max_depth" value="$max_depth"/>
        {integrator}
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="{fov}"/>
        <transform name="to_world"><lookat origin="{origin}" target="{target}" up="{up}"/></transform>
        <film type="hdrfilm">
            <integer name="width" value="$width"/><integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
        <sampler type="stratified">
            <integer name="sample_count" value="$spp"/><boolean name="jitter" value="false"/>
        </sampler>
    </sensor>
    {body}
</scene>
"""


def whitted_cli(*args, cwd=None, env: dict | None = None, timeout: float = 300,
                drop_env: tuple = ()) -> subprocess.CompletedProcess:
    """Run the command ``whitted ARGS`` (``python -m whitted``) as a user does, in ``cwd``, with the
    process's environment plus ``env`` and less ``drop_env``. The result has ``.seconds`` too."""
    full_env = {k: v for k, v in os.environ.items() if k not in drop_env}
    full_env.update(env or {})
    started = time.perf_counter()
    result = subprocess.run([sys.executable, "-m", "whitted", *map(str, args)], cwd=cwd, env=full_env,
                            capture_output=True, text=True, timeout=timeout)
    result.seconds = time.perf_counter() - started
    return result


def write_scene(folder: Path, xml: str, name: str = "scene.xml") -> Path:
    path = Path(folder) / name
    path.write_text(xml)
    return path


def render(path: Path, variant: str = "llvm_ad_rgb", **overrides):
    """(image as float64 numpy, the scene) rendered by the plugins in ``variant``."""
    import mitsuba as mi

    import whitted
    from whitted import load_file

    whitted.register(variant)
    scene = load_file(path, **(overrides or {}))
    return np.array(mi.render(scene), dtype=np.float64)[..., :3], scene


def save_failure(name: str, **images) -> Path:
    """Save images (linear RGB arrays) as PNG + EXR under out/test-failures/<name>_<key>; returns the folder."""
    from whitted.images.save import save_render

    FAILURES.mkdir(parents=True, exist_ok=True)
    for key, image in images.items():
        save_render(FAILURES / f"{name}_{key}.exr", np.asarray(image, dtype=np.float32))
    return FAILURES


LARGEST_KERNEL = """
import json, sys
import drjit as dr, mitsuba as mi, whitted
whitted.register("llvm_ad_rgb")
from whitted import load_file
overrides = json.loads(sys.argv[1])
for path in sys.argv[2:]:
    scene = load_file(path, **(overrides or {}))
    dr.set_flag(dr.JitFlag.KernelHistory, True)
    dr.kernel_history()
    mi.render(scene)
    print(max(k["operation_count"] for k in dr.kernel_history() if str(k["type"]).endswith("JIT")))
"""


def largest_kernels(*paths, **overrides) -> list[int]:
    """The IR operations of each scene's largest render kernel (llvm_ad_rgb), in a fresh process:
    Dr.Jit traces every live BSDF of a process into each virtual call, so in the test process
    the BSDFs that other tests keep alive would count too."""
    import json
    import subprocess
    import sys

    result = subprocess.run([sys.executable, "-c", LARGEST_KERNEL, json.dumps(overrides), *map(str, paths)],
                            capture_output=True, text=True, cwd=ROOT)
    assert result.returncode == 0, result.stderr
    return [int(line) for line in result.stdout.split()]


@pytest.fixture
def llvm():
    """Plugins registered for llvm_ad_rgb, the variant most tests use."""
    import whitted

    return whitted.register("llvm_ad_rgb")
