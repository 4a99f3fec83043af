"""min_weight: the branch weight at or below which the tree is cut (0, the default: never).

Between two facing mirrors of reflectance 1/2 a camera ray bounces until max_depth, its k-th
reflected branch weighing 2^-k: with max_depth 32 every pixel casts 31 reflected rays when nothing
is cut (the last weighs 2^-31), and 19 when branches of weight <= 1e-6 are cut (2^-19 > 1e-6 >= 2^-20).
"""

from __future__ import annotations

import numpy as np
import pytest

from conftest import SCENES, render, scene_xml, write_scene

BRIEF = SCENES / "brief.xml"
SIZE = 48
pytestmark = pytest.mark.filterwarnings("ignore:.*the scene has no light:RuntimeWarning")


def _with_min_weight(tmp_path, value):
    text = BRIEF.read_text()
    marker = '<integrator type="whitted">'
    assert marker in text
    path = tmp_path / f"brief_min_weight_{value}.xml"
    path.write_text(text.replace(marker, f'{marker}\n        <float name="min_weight" value="{value}"/>'))
    return path


MIRRORS = """<shape type="rectangle"><transform name="to_world"><scale value="10"/><translate z="-1"/></transform>
        <bsdf type="conductor"><rgb name="specular_reflectance" value="0.5"/></bsdf></shape>
    <shape type="rectangle"><transform name="to_world"><scale value="10"/><rotate y="1" angle="180"/>
        <translate z="1"/></transform>
        <bsdf type="conductor"><rgb name="specular_reflectance" value="0.5"/></bsdf></shape>"""


def reflected_per_pixel(tmp_path, min_weight: str | None) -> float:
    setting = "" if min_weight is None else f'<float name="min_weight" value="{min_weight}"/>'
    path = write_scene(
        tmp_path, scene_xml(MIRRORS, integrator=setting, width=3, height=3, fov=10), f"mirrors_{min_weight}.xml"
    )
    _, scene = render(path, max_depth=32)
    counts = scene.integrator().ray_counts()
    assert counts["camera"] == 9
    return counts["reflected"] / 9


def test_min_weight_zero_is_off(llvm, tmp_path):
    assert reflected_per_pixel(tmp_path, "0") == 31  # the 31st weighs 2^-31 and is still followed
    assert reflected_per_pixel(tmp_path, None) == 31  # the default is 0


def test_min_weight_cuts_the_branches_at_or_below_it(llvm, tmp_path):
    assert reflected_per_pixel(tmp_path, "1e-6") == 19


def test_high_min_weight_drops_rays_and_changes_the_image(llvm, tmp_path):
    import shutil

    shutil.copytree(SCENES / "textures", tmp_path / "textures")
    default, scene = render(BRIEF, width=SIZE, height=SIZE)
    cut, cut_scene = render(_with_min_weight(tmp_path, 0.3), width=SIZE, height=SIZE)
    full, dropped = scene.integrator().ray_counts(), cut_scene.integrator().ray_counts()
    assert full["camera"] == dropped["camera"]
    secondary = ("reflected", "refracted", "passthrough")
    assert sum(dropped[k] for k in secondary) < 0.9 * sum(full[k] for k in secondary), (full, dropped)
    assert np.abs(cut - default).max() > 0.05
