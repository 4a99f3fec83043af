"""Shared helpers: small scenes written from snippets, rendered with the Mitsuba engine."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent


def pyproject() -> dict:
    """pyproject.toml, read (tomllib is Python 3.11's; on 3.10 the test extras bring tomli)."""
    try:
        import tomllib
    except ModuleNotFoundError:
        import tomli as tomllib

    return tomllib.loads((ROOT / "pyproject.toml").read_text())


SCENES = ROOT / "scenes"
FAILURES = ROOT / "out" / "test-failures"


def scene_xml(
    body: str,
    *,
    integrator: str = "",
    width: int = 9,
    height: int = 9,
    spp: int = 1,
    fov: float = 40.0,
    origin: str = "0, 0, 0",
    target: str = "0, 0, -1",
    up: str = "0, 1, 0",
) -> str:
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


def whitted_cli(
    *args, cwd=None, env: dict | None = None, timeout: float = 300, drop_env: tuple = ()
) -> subprocess.CompletedProcess:
    """Run the command ``whitted ARGS`` (``python -m whitted``) as a user does, in ``cwd``, with the
    process's environment plus ``env`` and less ``drop_env``.

    What a test may compare does not depend on the machine's speed: ``.stderr`` holds what the
    command said less its progress lines (a log gets one for each step of 2 s or more, so they
    come and go with the load), which are in ``.progress``. ``.moments`` lists the named moments
    the command reached, in order (``whitted.interrupts.moment``: start, load, render, ...), so
    that a test can tell how far it got without timing it."""
    from whitted.tools.progress import is_progress_line

    full_env = {k: v for k, v in os.environ.items() if k not in drop_env}
    full_env.update(env or {})
    read_end, write_end = os.pipe()
    full_env["WHITTED_TEST_MOMENTS"] = str(write_end)
    try:
        result = subprocess.run(
            [sys.executable, "-m", "whitted", *map(str, args)],
            cwd=cwd,
            env=full_env,
            capture_output=True,
            text=True,
            timeout=timeout,
            pass_fds=(write_end,),
        )
    finally:
        os.close(write_end)
    with os.fdopen(read_end) as reported:
        result.moments = reported.read().split()
    lines = result.stderr.splitlines(keepends=True)
    result.progress = [line.rstrip("\n") for line in lines if is_progress_line(line)]
    result.stderr = "".join(line for line in lines if not is_progress_line(line))
    return result


class StartedCommand:
    """``whitted ARGS`` started in the background, as a user starts it from a shell, telling the
    test each named moment it reaches (`whitted_cli`'s ``.moments``) as it reaches it: a test that
    interrupts it from outside waits for a moment (``wait_for("render")``) instead of sleeping a
    time that a loaded machine outlasts. ``finish()`` waits for the end: a CompletedProcess."""

    def __init__(self, *args, cwd, timeout: float = 120):
        read_end, write_end = os.pipe()
        env = {k: v for k, v in os.environ.items() if k != "WHITTED_TEST_INTERRUPT"}
        env["WHITTED_TEST_MOMENTS"] = str(write_end)
        self.timeout = timeout
        self.reached: list[str] = []
        self.process = subprocess.Popen(
            [sys.executable, "-m", "whitted", *map(str, args)],
            cwd=cwd,
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            pass_fds=(write_end,),
        )
        os.close(write_end)
        self.reported = os.fdopen(read_end)

    def next_moment(self) -> str | None:
        """Block until the command reaches its next moment: its name (None: it ended first)."""
        line = self.reported.readline()
        if not line:
            return None
        self.reached.append(line.strip())
        return self.reached[-1]

    def wait_for(self, name: str) -> bool:
        """Block until the command reaches moment ``name`` (True), or ends without it (False)."""
        while name not in self.reached:
            if self.next_moment() is None:
                return False
        return True

    def interrupt(self, signum: int = signal.SIGINT) -> bool:
        """Send ``signum`` if the command is still running (whether it was)."""
        if self.process.poll() is not None:
            return False
        self.process.send_signal(signum)
        return True

    def finish(self) -> subprocess.CompletedProcess:
        """Wait for the end (a command past ``timeout`` is killed, then the test fails)."""
        try:
            stdout, stderr = self.process.communicate(timeout=self.timeout)
        except subprocess.TimeoutExpired:
            self.process.kill()  # no render left running after its test
            self.process.communicate()
            raise
        self.reached += self.reported.read().split()
        self.reported.close()
        return subprocess.CompletedProcess(self.process.args, self.process.returncode, stdout, stderr)


EVERY_PLUGIN = """
    <emitter type="point"><point name="position" x="1" y="2" z="1"/><rgb name="intensity" value="3"/></emitter>
    <bsdf type="phong" id="shiny"><rgb name="diffuse_reflectance" value="0.3, 0.4, 0.5"/>
        <rgb name="specular_reflectance" value="0.4"/><float name="exponent" value="20"/>
        <rgb name="reflectivity" value="0.2"/></bsdf>
    <bsdf type="passthrough" id="window"><rgb name="transmittance" value="0.3, 0.6, 0.3"/>
        {window_inside}</bsdf>
    <bsdf type="phong" id="wall"><texture type="checker3d" name="diffuse_reflectance">
        <string name="axes" value="xy"/><rgb name="color0" value="0.1"/><rgb name="color1" value="0.6, 0.5, 0.3"/>
        <float name="scale" value="0.5"/></texture><rgb name="specular_reflectance" value="0"/></bsdf>
    <bsdf type="phong" id="floor"><texture type="planar" name="diffuse_reflectance">
        <point name="min" x="-1" y="-5" z="0"/><point name="max" x="1" y="-3" z="0"/>
        <string name="filename" value="{floor}"/></texture>
        <rgb name="specular_reflectance" value="0"/></bsdf>
    <bsdf type="phong" id="globe"><texture type="spheremap" name="diffuse_reflectance">
        <string name="filename" value="{globe}"/></texture></bsdf>
    <shape type="sphere"><point name="center" x="-0.7" y="0" z="-4"/><float name="radius" value="0.6"/>
        <ref id="shiny"/></shape>
    <shape type="sphere"><point name="center" x="0.7" y="0" z="-4"/><float name="radius" value="0.6"/>
        <ref id="window"/></shape>
    <shape type="rectangle"><transform name="to_world"><scale value="3"/><translate z="-6"/></transform>
        <ref id="wall"/></shape>
    <shape type="rectangle"><transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/>
        <translate y="-0.6" z="-4"/></transform><ref id="floor"/></shape>
    <shape type="sphere"><point name="center" x="0" y="0.9" z="-4.5"/><float name="radius" value="0.4"/>
        <ref id="globe"/></shape>
"""  # a light, each BSDF and texture of ours on five shapes


def every_plugin(
    floor,
    globe,
    window_inside: str = '<bsdf type="phong"><rgb name="diffuse_reflectance" value="0.2, 0.5, 0.2"/></bsdf>',
) -> str:
    """The scene body of every plugin of ours: ``floor`` and ``globe`` the planar's and the
    spheremap's images, ``window_inside`` the BSDF inside the passthrough."""
    return EVERY_PLUGIN.format(floor=floor, globe=globe, window_inside=window_inside)


def edited_copy(source: Path, tmp_path: Path, *edits, out: str | None = None) -> Path:
    """A copy of the scene file ``source`` in tmp_path with (pattern, replacement, count) regex
    edits. Each edit must match exactly ``count`` times (so that a scene edited since cannot
    silently make the change a no-op); relative texture paths are made absolute."""
    import re

    text = re.sub(r'value="(\.\./)+textures/', f'value="{SCENES / "textures"}/', source.read_text())
    for pattern, replacement, count in edits:
        text, made = re.subn(pattern, replacement, text, flags=re.S)
        assert made == count, f"{source.stem}: edit {pattern!r} matched {made} times, expected {count}"
    path = tmp_path / (out or f"{source.stem}_changed.xml")
    path.write_text(text)
    return path


@pytest.fixture
def variant_put_back():
    """For tests that set the variants they need: the tests after them find the one they had (a
    test that registers with no variant takes the active one: llvm_ad_rgb where none was set)."""
    import mitsuba as mi

    before = mi.variant() or "llvm_ad_rgb"
    yield
    if mi.variant() != before:
        import whitted

        whitted.register(before)


def write_scene(folder: Path, xml: str, name: str = "scene.xml") -> Path:
    path = Path(folder) / name
    path.write_text(xml)
    return path


def render(path: Path, variant: str = "llvm_ad_rgb", **overrides):
    """(image as float64 numpy, the scene) rendered by the plugins in ``variant``."""
    import whitted
    from whitted import load_file

    import mitsuba as mi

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

    result = subprocess.run(
        [sys.executable, "-c", LARGEST_KERNEL, json.dumps(overrides), *map(str, paths)],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert result.returncode == 0, result.stderr
    return [int(line) for line in result.stdout.split()]


@pytest.fixture
def llvm():
    """Plugins registered for llvm_ad_rgb, the variant most tests use."""
    import whitted

    return whitted.register("llvm_ad_rgb")
