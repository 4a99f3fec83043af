"""Glass (dielectric, thindielectric): the Fresnel split, total internal reflection, thin sheets, equal iors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import render, scene_xml, write_scene


def _glass_response(angle_deg: float, inside: bool, ior: float = 1.5, kind: str = "dielectric"):
    from whitted.bsdfs.response import stock_response

    import drjit as dr
    import mitsuba as mi

    bsdf = mi.load_dict({"type": kind, "int_ior": ior, "ext_ior": 1.0})
    si = dr.zeros(mi.SurfaceInteraction3f)
    si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
    si.n = mi.Vector3f(0, 0, 1)
    a = math.radians(angle_deg)
    si.wi = mi.Vector3f(math.sin(a), 0, -math.cos(a) if inside else math.cos(a))
    response = stock_response(bsdf, si)
    transmitted = response.refract_weight + response.pass_weight  # thindielectric: straight on
    return float(response.reflect_weight.x[0]), float(transmitted.x[0])


BACK_WALL = """<shape type="rectangle">
        <transform name="to_world"><scale value="100"/><translate z="-30"/></transform>
        <bsdf type="phong"><rgb name="diffuse_reflectance" value="0.2, 0.4, 0.6"/>
            <rgb name="specular_reflectance" value="0"/></bsdf>
    </shape>"""


def test_fresnel_split_at_normal_incidence_is_4_and_96_percent(llvm):
    reflected, refracted = _glass_response(0.0, inside=False)
    assert math.isclose(reflected, 0.04, abs_tol=1e-6) and math.isclose(refracted, 0.96, abs_tol=1e-6)
    reflected, refracted = _glass_response(0.0, inside=True)  # leaving the glass, head on: the same
    assert math.isclose(reflected, 0.04, abs_tol=1e-6) and math.isclose(refracted, 0.96, abs_tol=1e-6)


@pytest.mark.parametrize("angle", [42.0, 45.0, 80.0, 89.9])
def test_total_internal_reflection_past_the_critical_angle_reflects_all(angle, llvm):
    assert angle > math.degrees(math.asin(1 / 1.5))  # 41.81 degrees
    reflected, refracted = _glass_response(angle, inside=True)
    assert reflected == pytest.approx(1.0, abs=1e-6) and refracted == 0.0


def test_just_below_the_critical_angle_light_still_leaves(llvm):
    reflected, refracted = _glass_response(41.5, inside=True)
    assert 0 < refracted < 1 and reflected + refracted == pytest.approx(1.0, abs=1e-6)


def test_glass_sphere_head_on_passes_96_percent_twice(tmp_path, llvm):
    glass = """<shape type="sphere"><point name="center" x="0" y="0" z="-10"/><float name="radius" value="2"/>
        <bsdf type="dielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf></shape>"""
    path = write_scene(tmp_path, scene_xml(BACK_WALL + glass, integrator='<rgb name="ambient" value="1"/>'))
    image, scene = render(path)
    # In through the front (0.96), out through the back (0.96), onto the wall (kd, ambient 1) at
    # depth 3; the outer reflection leaves the scene (background 0). Inside, the back reflects 0.04
    # to the front, which reflects 0.04 of it back out through the back: the wall at depth 5. The
    # next round trip would reach the wall at depth 7 > max_depth 6.
    expected = 0.96**2 * (1 + 0.04**2) * np.array([0.2, 0.4, 0.6])
    assert np.allclose(image[4, 4], expected, rtol=1e-5, atol=0)
    image, _ = render(path, max_depth=4)  # the inner round trip is cut
    assert np.allclose(image[4, 4], 0.96**2 * np.array([0.2, 0.4, 0.6]), rtol=1e-5, atol=0)
    assert scene.integrator().ray_counts()["refracted"] > 0


def test_thin_glass_sheet_passes_one_minus_its_two_sided_reflectance(tmp_path, llvm):
    sheet = """<shape type="rectangle"><transform name="to_world"><scale value="50"/><translate z="-10"/></transform>
        <bsdf type="thindielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf></shape>"""
    path = write_scene(tmp_path, scene_xml(BACK_WALL + sheet, integrator='<rgb name="ambient" value="1"/>'))
    image, _ = render(path)
    f0 = 0.04
    assert np.allclose(image[4, 4], (1 - 2 * f0 / (1 + f0)) * np.array([0.2, 0.4, 0.6]), rtol=1e-5, atol=0)


def test_dielectric_of_equal_iors_renders_as_passthrough_of_transmittance_one(tmp_path, llvm):
    lit_room = (
        BACK_WALL
        + """<emitter type="point"><point name="position" x="3" y="6" z="0"/></emitter>
        <shape type="sphere"><point name="center" x="0" y="0" z="-10"/><float name="radius" value="3"/>{bsdf}</shape>"""
    )
    same_index = (
        '<bsdf type="dielectric"><float name="int_ior" value="1.33"/><float name="ext_ior" value="1.33"/></bsdf>'
    )
    clear = '<bsdf type="passthrough"><rgb name="transmittance" value="1"/></bsdf>'
    glass, _ = render(write_scene(tmp_path, scene_xml(lit_room.format(bsdf=same_index), width=33, height=33), "g.xml"))
    passing, _ = render(write_scene(tmp_path, scene_xml(lit_room.format(bsdf=clear), width=33, height=33), "p.xml"))
    assert np.abs(glass - passing).max() < 1e-5
    nothing, _ = render(
        write_scene(
            tmp_path,
            scene_xml(
                lit_room.format(bsdf=clear).replace(
                    '<float name="radius" value="3"/>', '<float name="radius" value="0.001"/>'
                ),
                width=33,
                height=33,
            ),
            "n.xml",
        )
    )
    assert np.abs(glass - nothing).max() < 1e-5  # and both look as if the sphere were not there
