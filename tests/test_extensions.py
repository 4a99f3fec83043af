"""The brief's extensions: glass, pass-through, checker and asin textures, supersampling, tinted shadows."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import SCENES, render, save_failure, scene_xml, write_scene, largest_kernels


# ---- Glass: the Fresnel split and total internal reflection ----

def _glass_response(angle_deg: float, inside: bool, ior: float = 1.5, kind: str = "dielectric"):
    import drjit as dr
    import mitsuba as mi

    from whitted.bsdfs.response import stock_response

    bsdf = mi.load_dict({"type": kind, "int_ior": ior, "ext_ior": 1.0})
    si = dr.zeros(mi.SurfaceInteraction3f)
    si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
    si.n = mi.Vector3f(0, 0, 1)
    a = math.radians(angle_deg)
    si.wi = mi.Vector3f(math.sin(a), 0, -math.cos(a) if inside else math.cos(a))
    response = stock_response(bsdf, si)
    transmitted = response.refract_weight + response.pass_weight  # thindielectric: straight on
    return float(response.reflect_weight.x[0]), float(transmitted.x[0])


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


BACK_WALL = """<shape type="rectangle">
        <transform name="to_world"><scale value="100"/><translate z="-30"/></transform>
        <bsdf type="phong"><rgb name="diffuse_reflectance" value="0.2, 0.4, 0.6"/>
            <rgb name="specular_reflectance" value="0"/></bsdf>
    </shape>"""


def test_glass_sphere_head_on_passes_96_percent_twice(tmp_path, llvm):
    glass = """<shape type="sphere"><point name="center" x="0" y="0" z="-10"/><float name="radius" value="2"/>
        <bsdf type="dielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf></shape>"""
    path = write_scene(tmp_path, scene_xml(BACK_WALL + glass, integrator='<rgb name="ambient" value="1"/>'))
    image, scene = render(path)
    # In through the front (0.96), out through the back (0.96), onto the wall (kd, ambient 1) at
    # depth 3; the outer reflection leaves the scene (background 0). Inside, the back reflects 0.04
    # to the front, which reflects 0.04 of it back out through the back: the wall at depth 5. The
    # next round trip would reach the wall at depth 7 > max_depth 6.
    expected = 0.96 ** 2 * (1 + 0.04 ** 2) * np.array([0.2, 0.4, 0.6])
    assert np.allclose(image[4, 4], expected, rtol=1e-5, atol=0)
    image, _ = render(path, max_depth=4)  # the inner round trip is cut
    assert np.allclose(image[4, 4], 0.96 ** 2 * np.array([0.2, 0.4, 0.6]), rtol=1e-5, atol=0)
    assert scene.integrator().ray_counts()["refracted"] > 0


def test_thin_glass_sheet_passes_one_minus_its_two_sided_reflectance(tmp_path, llvm):
    sheet = """<shape type="rectangle"><transform name="to_world"><scale value="50"/><translate z="-10"/></transform>
        <bsdf type="thindielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf></shape>"""
    path = write_scene(tmp_path, scene_xml(BACK_WALL + sheet, integrator='<rgb name="ambient" value="1"/>'))
    image, _ = render(path)
    f0 = 0.04
    assert np.allclose(image[4, 4], (1 - 2 * f0 / (1 + f0)) * np.array([0.2, 0.4, 0.6]), rtol=1e-5, atol=0)


def test_dielectric_of_equal_iors_renders_as_passthrough_of_transmittance_one(tmp_path, llvm):
    lit_room = BACK_WALL + """<emitter type="point"><point name="position" x="3" y="6" z="0"/></emitter>
        <shape type="sphere"><point name="center" x="0" y="0" z="-10"/><float name="radius" value="3"/>{bsdf}</shape>"""
    same_index = '<bsdf type="dielectric"><float name="int_ior" value="1.33"/><float name="ext_ior" value="1.33"/></bsdf>'
    clear = '<bsdf type="passthrough"><rgb name="transmittance" value="1"/></bsdf>'
    glass, _ = render(write_scene(tmp_path, scene_xml(lit_room.format(bsdf=same_index), width=33, height=33), "g.xml"))
    passing, _ = render(write_scene(tmp_path, scene_xml(lit_room.format(bsdf=clear), width=33, height=33), "p.xml"))
    assert np.abs(glass - passing).max() < 1e-5
    nothing, _ = render(write_scene(tmp_path, scene_xml(lit_room.format(bsdf=clear).replace(
        '<float name="radius" value="3"/>', '<float name="radius" value="0.001"/>'), width=33, height=33), "n.xml"))
    assert np.abs(glass - nothing).max() < 1e-5  # and both look as if the sphere were not there


# ---- Textures ----

@pytest.mark.parametrize("rounding, y, z, odd", [
    ("trunc", 0.5, 0.5, False), ("floor", 0.5, 0.5, False),
    ("trunc", -0.5, 0.5, False), ("floor", -0.5, 0.5, True),      # the doubled cell at 0 (trunc)
    ("trunc", -1.5, 0.2, True), ("floor", -1.5, 0.2, False),
    ("trunc", -0.5, -0.5, False), ("floor", -0.5, -0.5, False),
    ("trunc", -2.5, -1.5, True), ("floor", -2.5, -1.5, True),
    ("trunc", 1.2, 2.7, True), ("floor", 1.2, 2.7, True),
    ("trunc", 3.0, 0.0, True), ("floor", 3.0, 0.0, True),         # on an integer boundary
    ("trunc", -3.0, 0.0, True), ("floor", -3.0, -1e-4, False),
])
def test_checker3d_matches_the_brief_cpp(rounding, y, z, odd, llvm):
    import drjit as dr
    import mitsuba as mi

    tex = mi.load_dict({"type": "checker3d", "rounding": rounding})
    si = dr.zeros(mi.SurfaceInteraction3f)
    si.p = mi.Point3f(7.0, y, z)
    colour = np.array(tex.eval(si)).ravel()
    # The brief: ((int(y) + int(z)) % 2 == 0) ? black : (0.8, 0, 0.8); C's int() truncates.
    cpp = (int(y) + int(z)) % 2 != 0 if rounding == "trunc" else (math.floor(y) + math.floor(z)) % 2 != 0
    assert cpp == odd
    assert np.allclose(colour, [0.8, 0.0, 0.8] if odd else [0.0, 0.0, 0.0])


def test_checker3d_scale_and_axes(llvm):
    import drjit as dr
    import mitsuba as mi

    tex = mi.load_dict({"type": "checker3d", "axes": "xz", "scale": 2.0, "color0": [1, 1, 1],
                        "rounding": "floor"})
    si = dr.zeros(mi.SurfaceInteraction3f)
    si.p = mi.Point3f(3.0, 100.0, 1.0)   # floor(1.5) + floor(0.5) = 1: odd
    assert np.allclose(np.array(tex.eval(si)).ravel(), [0.8, 0.0, 0.8])
    si.p = mi.Point3f(4.5, -100.0, 1.0)  # floor(2.25) + floor(0.5) = 2: even, y ignored
    assert np.allclose(np.array(tex.eval(si)).ravel(), [1.0, 1.0, 1.0])


@pytest.mark.parametrize("n, st", [
    ((0.0, 1.0, 0.0), (0.5, 1.0)),            # north pole
    ((0.0, -1.0, 0.0), (0.5, 0.0)),           # south pole
    ((0.0, 0.0, 1.0), (0.5, 0.5)),            # equator, facing the camera
    ((1.0, 0.0, 0.0), (1.0, 0.5)),            # |n.x| = 1 exactly
    ((-1.0, 0.0, 0.0), (0.0, 0.5)),
    ((1.0 + 1e-6, 0.0, 0.0), (1.0, 0.5)),     # a rounding error past 1: clamped, not NaN
    ((0.5, 0.5, math.sqrt(0.5)), (math.asin(0.5) / math.pi + 0.5, math.asin(0.5) / math.pi + 0.5)),
])
def test_spheremap_uv_is_the_brief_asin_formula_and_finite(n, st, llvm):
    import mitsuba as mi

    from whitted.plugin.classes import plugin_class

    uv = plugin_class("spheremap").uv(mi.Vector3f(*n))
    assert math.isfinite(uv.x[0]) and math.isfinite(uv.y[0])
    assert uv.x[0] == pytest.approx(st[0], abs=1e-6) and uv.y[0] == pytest.approx(st[1], abs=1e-6)


# ---- Supersampling ----

def test_aa_2_equals_a_double_resolution_render_averaged_in_2x2_blocks(llvm):
    scene = SCENES / "brief.xml"
    supersampled, _ = render(scene, width=32, height=32, spp=4)
    fine, _ = render(scene, width=64, height=64, spp=1)
    blocks = fine.reshape(32, 2, 32, 2, 3).mean(axis=(1, 3))
    difference = np.abs(supersampled - blocks).max()
    if difference > 1e-5:
        folder = save_failure("aa2", aa2=supersampled, blocks=blocks)
        pytest.fail(f"--aa 2 differs from 2x2 blocks by {difference:.2e}; images in {folder}")


# ---- Tinted shadows ----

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
    xml = scene_xml(body, origin="0, 0.5, 0", target="0, 0, -10",
                    integrator=f'<rgb name="ambient" value="0.2"/><string name="shadow_mode" value="{mode}"/>')
    image, scene = render(write_scene(tmp_path, xml, f"{mode}_{len(heights)}.xml"))
    return image[4, 4], scene  # the pixel that sees the floor point right under the balls


def test_passthrough_sphere_casts_a_dimmer_green_shadow(tmp_path, llvm):
    tinted, scene = _floor_under_balls(tmp_path, [2.0], "tinted")
    opaque, _ = _floor_under_balls(tmp_path, [2.0], "opaque")
    transmittance = np.array([0.2, 0.8, 0.2])
    # The shadow ray crosses the sphere's two surfaces: T^2 of the light gets through.
    assert np.allclose(tinted, 0.2 * 0.5 + 0.5 * transmittance ** 2, rtol=1e-5)
    assert np.allclose(opaque, 0.2 * 0.5, rtol=1e-6)
    assert tinted[1] > 2 * tinted[0] and np.all(tinted >= opaque) and tinted.sum() > opaque.sum()
    assert scene.integrator().effects.tinted_shadows


def test_two_stacked_passthrough_spheres_multiply(tmp_path, llvm):
    one, _ = _floor_under_balls(tmp_path, [2.0], "tinted")
    two, _ = _floor_under_balls(tmp_path, [2.0, 5.0], "tinted")
    ambient = 0.2 * 0.5
    transmittance = np.array([0.2, 0.8, 0.2])
    assert np.allclose((two - ambient) / (one - ambient), transmittance ** 2, rtol=1e-4)


def test_clear_glass_casts_a_faint_shadow(tmp_path, llvm):
    body = FLOOR_AND_LIGHT + """<shape type="sphere"><point name="center" x="0" y="2" z="-10"/><float name="radius" value="1"/>
        <bsdf type="dielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf></shape>"""
    xml = scene_xml(body, origin="0, 0.5, 0", target="0, 0, -10", integrator='<rgb name="ambient" value="0.2"/>')
    image, _ = render(write_scene(tmp_path, xml))
    assert np.allclose(image[4, 4], 0.1 + 0.5 * 0.96 ** 2, rtol=1e-5)


def test_scene_without_glass_or_passthrough_compiles_no_such_code(tmp_path, llvm):
    from whitted import load_file

    mirror = (SCENES / "stages" / "07_mirror_sphere.xml").read_text()
    tinted = mirror.replace('value="opaque"', 'value="tinted"').replace("../textures/", str(SCENES / "textures") + "/")
    path = write_scene(tmp_path, tinted)
    scene = load_file(path)
    effects = scene.integrator().prepare(scene)
    assert not (effects.refraction or effects.passthrough or effects.tinted_shadows)
    # Asking for tinted shadows changes nothing when nothing can tint them: the same kernel.
    with_tinted_mode, as_is, with_glass = largest_kernels(
        path, SCENES / "stages" / "07_mirror_sphere.xml", SCENES / "stages" / "08_refraction.xml",
        width=8, height=8)
    assert with_tinted_mode == as_is < with_glass


def test_stages_command_writes_a_contact_sheet(tmp_path, llvm):
    from whitted.images.png import read_png
    from whitted.tools.stages import render_all, stage_scenes

    sheet = render_all(SCENES / "stages", tmp_path, size="16x16", echo=lambda line: None)
    assert sheet.is_file() and read_png(sheet).shape[0] > 100
    for scene in stage_scenes(SCENES / "stages"):
        assert (tmp_path / f"{scene.stem}.png").is_file()


def _sheets_over_a_floor(count: int) -> str:
    """``count`` pass-through sheets (T = 0.9) stacked between a light and a diffuse floor."""
    sheets = "".join(
        f'<shape type="rectangle"><transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/>'
        f'<translate y="{50 + i}"/></transform><bsdf type="passthrough"><rgb name="transmittance" value="0.9"/>'
        f'<bsdf type="diffuse"/></bsdf></shape>' for i in range(count))
    return scene_xml(f"""
        <emitter type="point"><point name="position" x="0" y="100" z="0"/><rgb name="intensity" value="1"/></emitter>
        <shape type="rectangle"><transform name="to_world"><scale value="10"/><rotate x="1" angle="-90"/></transform>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf></shape>
        {sheets}""", integrator='<rgb name="ambient" value="0"/>', width=9, height=9, fov=5,
        origin="0, 5, 20", target="0, 0, 0")


@pytest.mark.parametrize("count,expected", [(15, 0.5 * 0.9 ** 15), (16, 0.5 * 0.9 ** 16), (17, 0.0)])
def test_a_tinted_shadow_ray_crosses_sixteen_surfaces_and_the_seventeenth_blocks_it(count, expected,
                                                                                     tmp_path, llvm):
    """Both engines: the floor under n sheets is kd * 0.9^n up to n = 16 (the integrator's
    "up to 16 surfaces"), black from 17 on. (It was black from 16 on in the plugins.)"""
    from whitted.render import render_file

    path = write_scene(tmp_path, _sheets_over_a_floor(count))
    for engine in ("mitsuba", "reference"):
        image, _ = render_file(path, engine=engine)
        assert image[4, 4] == pytest.approx(np.full(3, expected), abs=1e-6), engine
