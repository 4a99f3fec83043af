"""Our plugins under Mitsuba's own integrators, in any order, and `whitted render` with them.

The BSDFs and textures are Mitsuba plugins first: every shipped scene must render under path,
direct, volpath, aov and prb. A defect in one method of one plugin breaks every scene in the
process while a scene holding that plugin is alive (Dr.Jit traces every live instance of a BSDF
class in a virtual call), so the order of renders is tested too.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import SCENES, scene_xml, whitted_cli, write_scene

ALL_SCENES = sorted(SCENES.rglob("*.xml"))
STOCK = {
    "path": {"type": "path", "max_depth": 8},
    "direct": {"type": "direct"},
    "volpath": {"type": "volpath", "max_depth": 8},
    "aov": {"type": "aov", "aovs": "albedo:albedo,nn:sh_normal", "integrator": {"type": "path"}},
    "prb": {"type": "prb", "max_depth": 8},
}
SIZE = 16


# Scenes that a stock integrator rightly renders black, and why.
BLACK = {
    ("hard/camera_in_glass.xml", "direct"): "every camera ray first meets the glass around the "
    "camera, and direct light through a delta surface is not what `direct` computes",
    ("hard/camera_in_passthrough.xml", "direct"): "the first hit is the inside of the pass-through "
    "sphere, and `direct` tests its shadow rays for any hit: the sphere is opaque to them",
    ("hard/light_in_passthrough.xml", "direct"): "the light is inside a pass-through sphere, "
    "opaque to the shadow rays of `direct` (`volpath` walks through it: see the volpath case)",
    **{
        ("mitsuba/hard/light_inside_mask.xml", name): "the point light is inside a mask sphere, which "
        "the shadow rays of `direct`, `path` and `prb` see as opaque, and no path through its null "
        "lobe meets a point light (`volpath` walks through it)"
        for name in ("direct", "path", "prb")
    },
}


def has_light(path: Path) -> bool:
    return "<emitter" in path.read_text()


def stock_render(path: Path, integrator: str, spp: int = 4) -> np.ndarray:
    from whitted import load_file

    import mitsuba as mi

    scene = load_file(path, **{"width": SIZE, "height": SIZE, "spp": 1}, inspect=False)
    return np.array(mi.render(scene, integrator=mi.load_dict(STOCK[integrator]), spp=spp))


@pytest.mark.parametrize("integrator", sorted(STOCK))
@pytest.mark.parametrize("path", ALL_SCENES, ids=lambda p: str(p.relative_to(SCENES)))
def test_every_scene_renders_under_every_stock_integrator(path, integrator, llvm):
    image = stock_render(path, integrator)
    assert np.isfinite(image).all()
    if (str(path.relative_to(SCENES)), integrator) in BLACK:
        assert np.all(image == 0)
    elif has_light(path) or integrator == "aov":
        assert image.std() > 0, "a constant image"
    else:  # lit only by the whitted integrator's ambient / background: no light for a path tracer
        assert np.all(image == 0)


STOCK_ONLY = scene_xml(
    """
    <emitter type="point"><point name="position" x="2" y="3" z="1"/><rgb name="intensity" value="20"/></emitter>
    <shape type="sphere"><point name="center" x="-0.6" y="0" z="-4"/><float name="radius" value="0.7"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.3, 0.2"/></bsdf></shape>
    <shape type="sphere"><point name="center" x="0.8" y="0" z="-4"/><float name="radius" value="0.6"/>
        <bsdf type="dielectric"/></shape>
    <shape type="rectangle"><transform name="to_world"><scale value="5"/><rotate x="1" angle="-90"/>
        <translate y="-0.7"/></transform><bsdf type="diffuse"/></shape>
""",
    width=24,
    height=24,
)

RENDER_STOCK_ONLY = """
import sys, numpy as np, mitsuba as mi, whitted
whitted.register("llvm_ad_rgb")
from whitted import load_file
keep = []
for before in sys.argv[3:]:  # scenes with our plugins, rendered with path and kept alive
    scene = load_file(before, **{"width": 16, "height": 16}, inspect=False)
    mi.render(scene, integrator=mi.load_dict({"type": "path"}), spp=4)
    keep.append(scene)
stock = mi.load_file(sys.argv[1], parallel=False)
np.save(sys.argv[2], np.array(mi.render(stock, integrator=mi.load_dict({"type": "path"}), spp=16)))
"""


def test_a_stock_scene_renders_the_same_after_scenes_with_our_plugins(tmp_path):
    scene = write_scene(tmp_path, STOCK_ONLY)
    script = tmp_path / "render.py"
    script.write_text(RENDER_STOCK_ONLY)
    fresh, after = tmp_path / "fresh.npy", tmp_path / "after.npy"
    ours = [str(SCENES / "brief.xml"), str(SCENES / "hard" / "camera_in_passthrough.xml")]
    for output, before in ((fresh, []), (after, ours)):
        result = subprocess.run(
            [sys.executable, str(script), str(scene), str(output), *before], capture_output=True, text=True, timeout=300
        )
        assert result.returncode == 0, result.stderr
    fresh_image, after_image = np.load(fresh), np.load(after)
    assert fresh_image.std() > 0
    assert np.array_equal(fresh_image, after_image)  # bit for bit


def test_render_a_scene_whose_integrator_is_a_stock_one(tmp_path):
    text = (SCENES / "stages" / "04_shadows.xml").read_text()
    start, end = text.index("<integrator"), text.index("</integrator>") + len("</integrator>")
    scene = tmp_path / "path_scene.xml"
    scene.write_text(
        text[:start] + '<integrator type="path"><integer name="max_depth" value="4"/></integrator>' + text[end:]
    )
    result = whitted_cli("render", str(scene), "--size", "20x10", "-o", str(tmp_path / "p.exr"), cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    line = result.stdout.strip().splitlines()[-1]
    assert "camera 200; path counts no others" in line, line
    assert (tmp_path / "p.exr").is_file() and (tmp_path / "p.png").is_file()


@pytest.mark.parametrize(
    "spec,name",
    [("path:max_depth=3", "path"), ("volpath", "volpath"), ("prb:max_depth=2", "prb"), ("direct", "direct")],
)
def test_render_with_another_integrator_for_one_render(spec, name, tmp_path):
    from whitted.images.exr import read_exr

    out = tmp_path / f"{name}.exr"
    result = whitted_cli(
        "render", str(SCENES / "brief.xml"), "--size", "16x16", "--integrator", spec, "-o", str(out), cwd=tmp_path
    )
    assert result.returncode == 0, result.stderr
    line = result.stdout.strip().splitlines()[-1]
    assert f"camera 1024; {name} counts no others" in line, line  # 16 x 16 pixels x 4 spp
    assert read_exr(out).std() > 0


def test_integrator_option_can_name_whitted_itself(tmp_path):
    result = whitted_cli(
        "render",
        str(SCENES / "stages" / "07_mirror_sphere.xml"),
        "--size",
        "16x16",
        "--integrator",
        "whitted:max_depth=1",
        "-o",
        str(tmp_path / "w.exr"),
        cwd=tmp_path,
    )
    assert result.returncode == 0, result.stderr
    line = result.stdout.strip().splitlines()[-1]
    assert "camera 256, shadow" in line and "reflected" not in line, line  # depth 1: no mirror rays


def test_integrator_spec_is_parsed_as_mitsuba_types():
    from whitted.render.stock import integrator_of

    assert integrator_of("path") == {"type": "path"}
    assert integrator_of("path:max_depth=8,hide_emitters=true, rr_depth = 3") == {
        "type": "path",
        "max_depth": 8,
        "hide_emitters": True,
        "rr_depth": 3,
    }
    assert integrator_of("aov:aovs=albedo:albedo") == {"type": "aov", "aovs": "albedo:albedo"}


SHADOW_THROUGH_PASSTHROUGH = scene_xml(
    """
    <emitter type="point"><point name="position" x="0" y="4" z="-4"/><rgb name="intensity" value="16"/></emitter>
    <shape type="sphere"><point name="center" x="0" y="1" z="-4"/><float name="radius" value="0.5"/>
        <bsdf type="passthrough"><rgb name="transmittance" value="0.8, 0.5, 0.2"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.0"/></bsdf></bsdf></shape>
    <shape type="rectangle"><transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/>
        <translate y="-1" z="-4"/></transform><bsdf type="diffuse"/></shape>
""",
    width=33,
    height=33,
    origin="0, 0, 2",
    target="0, -1, -4",
)


def test_volpath_sees_through_passthrough_in_shadow_rays_path_does_not(tmp_path, llvm):
    """A black pass-through sphere of transmittance T between a point light and a white-ish
    floor (reflectance 0.5): the floor point under both, seen by the centre pixel, is
    0.5 / pi * I / d^2 * T^2 under volpath (two surfaces, each letting T through: its
    eval_null_transmission), and 0 under path, whose shadow rays stop at any surface (as they
    do for Mitsuba's own mask). To 1e-4 relative."""
    from whitted import load_file

    import mitsuba as mi

    scene = load_file(write_scene(tmp_path, SHADOW_THROUGH_PASSTHROUGH), inspect=False)
    centre = {}
    for name in ("volpath", "path"):
        image = np.array(mi.render(scene, integrator=mi.load_dict({"type": name, "max_depth": 2}), spp=1))
        centre[name] = image[16, 16]
    expected = 0.5 / np.pi * 16 / 5**2 * np.array([0.8, 0.5, 0.2]) ** 2
    assert np.allclose(centre["volpath"], expected, rtol=1e-4), (centre["volpath"], expected)
    assert np.all(centre["path"] == 0)


def test_a_path_scene_with_unlimited_depth_loads_and_renders(tmp_path, llvm):
    """max_depth -1 is path's "no limit": the loader's own checks must not refuse it (they
    refused max_depth < 1 for any plugin)."""
    from whitted import load_file

    import mitsuba as mi

    text = STOCK_ONLY.replace('<integer name="max_depth" value="$max_depth"/>', "").replace(
        '<integrator type="whitted">', '<integrator type="path"><integer name="max_depth" value="-1"/>'
    )
    scene = load_file(write_scene(tmp_path, text))
    assert np.array(mi.render(scene, spp=4)).std() > 0
