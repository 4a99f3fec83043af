"""Tinted shadows (the brief's room for improvement): see-through surfaces dim and tint the shadows they cast."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import render, scene_xml, write_scene

FLOOR_AND_LIGHT = """
    <shape type="rectangle">
        <transform name="to_world"><scale value="50"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="phong"><rgb name="diffuse_reflectance" value="0.5"/><rgb name="specular_reflectance" value="0"/></bsdf>
    </shape>
    <emitter type="point"><point name="position" x="0" y="10" z="-10"/></emitter>"""


GREEN_BALL = """<shape type="sphere"><point name="center" x="0" y="{y}" z="-10"/><float name="radius" value="1"/>
        <bsdf type="passthrough"><rgb name="transmittance" value="0.2, 0.8, 0.2"/></bsdf></shape>"""


def _floor_under_balls(tmp_path, heights, mode):
    body = FLOOR_AND_LIGHT + "".join(GREEN_BALL.format(y=y) for y in heights)
    xml = scene_xml(
        body,
        origin="0, 0.5, 0",
        target="0, 0, -10",
        integrator=f'<rgb name="ambient" value="0.2"/><string name="shadow_mode" value="{mode}"/>',
    )
    image, scene = render(write_scene(tmp_path, xml, f"{mode}_{len(heights)}.xml"))
    return image[4, 4], scene  # the pixel that sees the floor point right under the balls


def _sheets_over_a_floor(count: int) -> str:
    """``count`` pass-through sheets (T = 0.9) stacked between a light and a diffuse floor."""
    sheets = "".join(
        f'<shape type="rectangle"><transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/>'
        f'<translate y="{50 + i}"/></transform><bsdf type="passthrough"><rgb name="transmittance" value="0.9"/>'
        f'<bsdf type="diffuse"/></bsdf></shape>'
        for i in range(count)
    )
    return scene_xml(
        f"""
        <emitter type="point"><point name="position" x="0" y="100" z="0"/><rgb name="intensity" value="1"/></emitter>
        <shape type="rectangle"><transform name="to_world"><scale value="10"/><rotate x="1" angle="-90"/></transform>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf></shape>
        {sheets}""",
        integrator='<rgb name="ambient" value="0"/>',
        width=9,
        height=9,
        fov=5,
        origin="0, 5, 20",
        target="0, 0, 0",
    )


def test_passthrough_sphere_casts_a_dimmer_green_shadow(tmp_path, llvm):
    tinted, scene = _floor_under_balls(tmp_path, [2.0], "tinted")
    opaque, _ = _floor_under_balls(tmp_path, [2.0], "opaque")
    transmittance = np.array([0.2, 0.8, 0.2])
    # The shadow ray crosses the sphere's two surfaces: T^2 of the light gets through.
    assert np.allclose(tinted, 0.2 * 0.5 + 0.5 * transmittance**2, rtol=1e-5)
    assert np.allclose(opaque, 0.2 * 0.5, rtol=1e-6)
    assert tinted[1] > 2 * tinted[0] and np.all(tinted >= opaque) and tinted.sum() > opaque.sum()
    assert scene.integrator().effects.tinted_shadows


def test_two_stacked_passthrough_spheres_multiply(tmp_path, llvm):
    one, _ = _floor_under_balls(tmp_path, [2.0], "tinted")
    two, _ = _floor_under_balls(tmp_path, [2.0, 5.0], "tinted")
    ambient = 0.2 * 0.5
    transmittance = np.array([0.2, 0.8, 0.2])
    assert np.allclose((two - ambient) / (one - ambient), transmittance**2, rtol=1e-4)


def test_clear_glass_casts_a_faint_shadow(tmp_path, llvm):
    body = (
        FLOOR_AND_LIGHT
        + """<shape type="sphere"><point name="center" x="0" y="2" z="-10"/><float name="radius" value="1"/>
        <bsdf type="dielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf></shape>"""
    )
    xml = scene_xml(body, origin="0, 0.5, 0", target="0, 0, -10", integrator='<rgb name="ambient" value="0.2"/>')
    image, _ = render(write_scene(tmp_path, xml))
    assert np.allclose(image[4, 4], 0.1 + 0.5 * 0.96**2, rtol=1e-5)


@pytest.mark.parametrize("count,expected", [(15, 0.5 * 0.9**15), (16, 0.5 * 0.9**16), (17, 0.0)])
def test_a_tinted_shadow_ray_crosses_sixteen_surfaces_and_the_seventeenth_blocks_it(count, expected, tmp_path, llvm):
    """Both engines: the floor under n sheets is kd * 0.9^n up to n = 16 (the integrator's
    "up to 16 surfaces"), black from 17 on. (It was black from 16 on in the plugins.)"""
    from whitted.render import render_file

    path = write_scene(tmp_path, _sheets_over_a_floor(count))
    for engine in ("mitsuba", "reference"):
        image, _ = render_file(path, engine=engine)
        assert image[4, 4] == pytest.approx(np.full(3, expected), abs=1e-6), engine
