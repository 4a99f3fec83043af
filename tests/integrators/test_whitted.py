"""The integrator's foundation: Phong lighting, shadows, mirrors, falloff, and its loop part by part.

Analytic scenes are 9x9 or a single row, one ray per pixel through the pixel centre, so that each
pixel's expected value can be computed here in float64 from the camera model; the tolerances
(1e-5 relative) leave room for Mitsuba's float32 only.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import render, scene_xml, write_scene

TAN_HALF_FOV = math.tan(math.radians(40.0) / 2)


def camera_directions(width: int, height: int) -> np.ndarray:
    """World directions of the pixel-centre rays of the tests' camera (origin, looking down -z)."""
    fx = (np.arange(width) + 0.5) / width
    fy = (np.arange(height) + 0.5) / height
    x = (2 * fx - 1) * TAN_HALF_FOV  # image right is world +x
    y = (1 - 2 * fy) * TAN_HALF_FOV * height / width  # image top is world +y
    d = np.stack(np.broadcast_arrays(x[None, :], y[:, None], -np.ones((height, width))), axis=-1)
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


WALL = """<shape type="rectangle">
        <transform name="to_world"><scale value="100"/><translate z="-10"/></transform>
        {bsdf}
    </shape>"""

PHONG_MATTE = """<bsdf type="phong"><rgb name="diffuse_reflectance" value="0.5, 0.25, 0.125"/>
        <rgb name="specular_reflectance" value="0"/></bsdf>"""
DIFFUSE = """<bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.25, 0.125"/></bsdf>"""
LIGHT_AT_EYE = """<emitter type="point"><point name="position" x="0" y="0" z="0"/>
        <rgb name="intensity" value="0.7"/></emitter>"""


@pytest.mark.parametrize("bsdf", [PHONG_MATTE, DIFFUSE], ids=["phong", "diffuse"])
def test_plane_lit_head_on_is_ambient_plus_lambert(tmp_path, llvm, bsdf):
    path = write_scene(
        tmp_path, scene_xml(WALL.format(bsdf=bsdf) + LIGHT_AT_EYE, integrator='<rgb name="ambient" value="0.1"/>')
    )
    image, _ = render(path)
    kd = np.array([0.5, 0.25, 0.125])
    cos_theta = -camera_directions(9, 9)[..., 2]  # the light sits at the eye: l = -d, n = +z
    expected = 0.1 * kd + kd * 0.7 * cos_theta[..., None]
    assert np.allclose(image[4, 4], 0.1 * kd + 0.7 * kd, rtol=1e-6, atol=0)  # head-on: cos = 1
    assert np.allclose(image, expected, rtol=1e-5, atol=0), np.abs(image - expected).max()


def test_inverse_square_falloff_divides_by_distance_squared(tmp_path, llvm):
    body = WALL.format(bsdf=PHONG_MATTE) + LIGHT_AT_EYE
    integrator = '<rgb name="ambient" value="0.1"/><string name="falloff" value="inverse_square"/>'
    image, _ = render(write_scene(tmp_path, scene_xml(body, integrator=integrator)))
    kd = np.array([0.5, 0.25, 0.125])
    cos_theta = -camera_directions(9, 9)[..., 2]
    distance = 10.0 / cos_theta  # eye (= light) to the wall along each pixel ray
    expected = 0.1 * kd + kd * 0.7 * (cos_theta / distance**2)[..., None]
    assert np.allclose(image[4, 4], 0.1 * kd + 0.7 * kd / 100.0, rtol=1e-6, atol=0)
    assert np.allclose(image, expected, rtol=1e-5, atol=0)


def test_phong_highlight_peaks_where_mirrored_light_meets_the_eye(tmp_path, llvm):
    shiny = """<bsdf type="phong"><rgb name="diffuse_reflectance" value="0"/>
        <rgb name="specular_reflectance" value="1"/><float name="exponent" value="200"/></bsdf>"""
    light = '<emitter type="point"><point name="position" x="4" y="0" z="0"/></emitter>'
    width = 101
    path = write_scene(
        tmp_path,
        scene_xml(WALL.format(bsdf=shiny) + light, width=width, height=1, integrator='<rgb name="ambient" value="0"/>'),
    )
    row = render(path)[0][0, :, 0]
    d = camera_directions(width, 1)[0]
    p = d * (10.0 / -d[:, 2:3])  # hit points on z = -10
    n = np.array([0.0, 0.0, 1.0])
    l = np.array([4.0, 0.0, 0.0]) - p
    l /= np.linalg.norm(l, axis=1, keepdims=True)
    r = 2 * (l @ n)[:, None] * n - l
    expected = np.maximum(0.0, np.sum(r * -d, axis=1)) ** 200
    assert np.allclose(row, expected, rtol=1e-4, atol=1e-6)
    # The mirror point of a light at x = 4 seen from x = 0 is x = 2 on the wall: r = v there.
    peak_column = (2.0 / 10.0 / TAN_HALF_FOV + 1) / 2 * width - 0.5
    assert abs(int(np.argmax(row)) - peak_column) <= 1.0
    assert row.max() > 0.99


MIRROR_ROOM = """
    <shape type="rectangle">
        <transform name="to_world"><scale value="100"/><translate z="-10"/></transform>
        <bsdf type="phong"><rgb name="diffuse_reflectance" value="0"/><rgb name="specular_reflectance" value="0"/>
            <rgb name="reflectivity" value="0.5"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="100"/><rotate y="1" angle="180"/><translate z="10"/></transform>
        <bsdf type="phong"><rgb name="diffuse_reflectance" value="0.2, 0.4, 0.6"/>
            <rgb name="specular_reflectance" value="0"/></bsdf>
    </shape>"""


def test_mirror_of_reflectivity_half_shows_half_the_colour_behind_the_eye(tmp_path, llvm):
    # No light, ambient 1: the plane behind the camera shows exactly its kd.
    path = write_scene(tmp_path, scene_xml(MIRROR_ROOM, integrator='<rgb name="ambient" value="1"/>'))
    image, scene = render(path)
    assert np.allclose(image, [0.1, 0.2, 0.3], rtol=1e-6, atol=0)
    assert scene.integrator().ray_counts()["reflected"] == 81
    # max_depth 1: the first hit only, no mirror branch.
    image, scene = render(path, max_depth=1)
    assert np.all(image == 0) and scene.integrator().ray_counts()["reflected"] == 0


SHADOW_SET = """
    <shape type="rectangle">
        <transform name="to_world"><scale value="100"/><translate z="-10"/></transform>
        <bsdf type="phong"><rgb name="diffuse_reflectance" value="0.5"/><rgb name="specular_reflectance" value="0"/></bsdf>
    </shape>
    <shape type="sphere"><point name="center" x="0" y="4" z="-6"/><float name="radius" value="1"/></shape>
    <emitter type="point"><point name="position" x="0" y="8" z="-2"/></emitter>"""


def test_point_in_shadow_gets_ambient_only(tmp_path, llvm):
    shadows_on = write_scene(tmp_path, scene_xml(SHADOW_SET, integrator='<rgb name="ambient" value="0.2"/>'))
    image, scene = render(shadows_on)
    assert np.allclose(image[4, 4], 0.2 * 0.5, rtol=1e-6, atol=0)  # the sphere blocks the light
    assert scene.integrator().ray_counts()["shadow"] > 0
    shadows_off = write_scene(
        tmp_path,
        scene_xml(SHADOW_SET, integrator='<rgb name="ambient" value="0.2"/><boolean name="shadows" value="false"/>'),
        name="off.xml",
    )
    image, scene = render(shadows_off)
    cos_theta = 8.0 / math.sqrt(8.0**2 + 8.0**2)  # light at (0, 8, -2) seen from (0, 0, -10)
    assert np.allclose(image[4, 4], 0.2 * 0.5 + 0.5 * cos_theta, rtol=1e-6, atol=0)
    assert scene.integrator().ray_counts()["shadow"] == 0


# ---- The integrator's loop, part by part ---------------------------------------------------------


def test_a_resumed_branch_is_the_ray_that_was_kept_time_included(llvm):
    """keep pushes a child whole; resume brings back its origin, direction, time, throughput and
    depth, the last one kept first (it was rebuilt from origin and direction, time 0)."""
    from whitted.integrators.tree import Branch, TreeWalk, keep, resume

    import drjit as dr
    import mitsuba as mi

    def ray(z, time):
        return mi.Ray3f(mi.Point3f(0, 0, z), mi.Vector3f(0, 1, 0), time, mi.Color0f())

    walk = TreeWalk(
        ray=ray(0.0, 0.0),
        throughput=mi.Color3f(1.0),
        depth=mi.UInt32(1, 2),
        radiance=mi.Color3f(0.0),
        active=mi.Bool(True, True),
        pending=[Branch(dr.zeros(mi.Ray3f, 2), mi.Color3f(0.0), mi.UInt32(0, 0)) for _ in range(3)],
        kept=mi.UInt32(0, 0),
        rays=[],
    )
    keep(walk, Branch(ray(1.0, 0.25), mi.Color3f(0.5), mi.UInt32(2, 3)), mi.Bool(True, True))
    keep(walk, Branch(ray(2.0, 0.75), mi.Color3f(0.1), mi.UInt32(4, 4)), mi.Bool(False, True))  # lane 1 only
    assert list(walk.kept) == [1, 2]
    resume(walk, mi.Bool(True, True))
    assert list(walk.ray.o.z) == [1.0, 2.0] and list(walk.ray.time) == [0.25, 0.75]
    assert np.allclose(np.array(walk.throughput)[0], [0.5, 0.1]) and list(walk.depth) == [2, 4]
    assert list(walk.kept) == [0, 1]
    resume(walk, mi.Bool(False, True))
    assert list(walk.ray.time) == [0.25, 0.25] and list(walk.depth) == [2, 3] and list(walk.kept) == [0, 0]
