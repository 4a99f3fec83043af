"""Tests of the numpy reference tracer (whitted.reference).

- It imports no Mitsuba, no drjit and none of the Mitsuba plugins.
- Analytic checks of the reference alone (a lit plane, shadows, Fresnel, checker3d, spheremap).
- Mitsuba's conventions checked against Mitsuba itself: camera rays, hit positions, normals and uv
  against the stock `aov` integrator; bitmap lookups against Mitsuba's `bitmap` texture.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

from whitted.errors import WhittedError
from whitted.images.exr import encode_exr
from whitted.images.png import write_png
from whitted.reference import read_scene, render
from whitted.reference.textures import Bitmap, Spheremap
from whitted.reference.trace import Hit, Tracer, fresnel, hit_at, intersect

import numpy as np
import pytest


def scene_xml(
    body: str,
    integrator: str = '<integrator type="whitted"/>',
    width=1,
    height=1,
    spp=1,
    fov=10.0,
    fov_axis="x",
    camera='origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"',
) -> str:
    return f"""<scene version="3.0.0">
  {integrator}
  <sensor type="perspective">
    <float name="fov" value="{fov}"/> <string name="fov_axis" value="{fov_axis}"/>
    <transform name="to_world"><lookat {camera}/></transform>
    <film type="hdrfilm"><integer name="width" value="{width}"/><integer name="height" value="{height}"/>
      <rfilter type="box"/></film>
    <sampler type="stratified"><integer name="sample_count" value="{spp}"/>
      <boolean name="jitter" value="false"/></sampler>
  </sensor>
  {body}
</scene>"""


def write(tmp_path, text, name="scene.xml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def hit(ns, p=None):
    ns = np.asarray(ns, float)
    p = np.zeros_like(ns) if p is None else np.asarray(p, float)
    return Hit(p, -ns, ns, ns, np.zeros((len(ns), 2)))


# ---- Analytic checks of the reference alone ----------------------------------------------------

PLANE = (
    '<shape type="rectangle"><transform name="to_world"><scale value="10"/></transform>'
    '<bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.25, 0.8"/></bsdf></shape>'
)
KD = np.array([0.5, 0.25, 0.8])


def test_plane_lit_head_on(tmp_path):
    light = (
        '<emitter type="point"><point name="position" x="0" y="0" z="2"/><rgb name="intensity" value="3"/></emitter>'
    )
    integrator = '<integrator type="whitted"><rgb name="ambient" value="0.1"/>{}</integrator>'
    result = render(write(tmp_path, scene_xml(PLANE + light, integrator.format(""))))
    assert np.allclose(result.image[0, 0], 0.1 * KD + KD * 3, rtol=1e-12)
    assert result.rays == {"camera": 1, "shadow": 1, "reflected": 0, "refracted": 0, "passthrough": 0}
    falloff = '<string name="falloff" value="inverse_square"/>'
    result = render(write(tmp_path, scene_xml(PLANE + light, integrator.format(falloff))))
    assert np.allclose(result.image[0, 0], 0.1 * KD + KD * 3 / 4, rtol=1e-12)


BLOCKER = (
    '<emitter type="point"><point name="position" x="3" y="0" z="3"/></emitter>'
    '<shape type="sphere"><point name="center" x="1.5" y="0" z="1.5"/><float name="radius" value="0.3"/>'
    "{}</shape>"
)


def test_shadowed_pixel_gets_ambient_only(tmp_path):
    result = render(write(tmp_path, scene_xml(PLANE + BLOCKER.format(""))))
    assert np.allclose(result.image[0, 0], 0.2 * KD, rtol=1e-12)
    assert result.rays["shadow"] == 1
    no_shadows = '<integrator type="whitted"><boolean name="shadows" value="false"/></integrator>'
    result = render(write(tmp_path, scene_xml(PLANE + BLOCKER.format(""), no_shadows)))
    assert np.allclose(result.image[0, 0], 0.2 * KD + KD * math.sqrt(0.5), rtol=1e-12)
    assert result.rays["shadow"] == 0


def test_tinted_and_opaque_shadows(tmp_path):
    veil = '<bsdf type="passthrough"><rgb name="transmittance" value="0.25, 0.5, 1"/></bsdf>'
    tint = np.array([0.25, 0.5, 1.0])
    result = render(write(tmp_path, scene_xml(PLANE + BLOCKER.format(veil))))
    # two surfaces of the sphere on the segment: tint^2; three segments cast
    assert np.allclose(result.image[0, 0], 0.2 * KD + tint**2 * KD * math.sqrt(0.5), rtol=1e-12)
    assert result.rays["shadow"] == 3
    opaque = '<integrator type="whitted"><string name="shadow_mode" value="opaque"/></integrator>'
    result = render(write(tmp_path, scene_xml(PLANE + BLOCKER.format(veil), opaque)))
    assert np.allclose(result.image[0, 0], 0.2 * KD, rtol=1e-12)
    glass = '<bsdf type="dielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf>'
    result = render(write(tmp_path, scene_xml(PLANE + BLOCKER.format(glass))))
    assert np.allclose(result.image[0, 0], 0.2 * KD + 0.96**2 * KD * math.sqrt(0.5), rtol=1e-12)


def test_thin_dielectric_in_front_of_background(tmp_path):
    integrator = '<integrator type="whitted"><rgb name="background" value="1, 2, 3"/></integrator>'
    sheet = (
        '<shape type="rectangle"><bsdf type="thindielectric"><float name="int_ior" value="1.5"/>'
        '<float name="ext_ior" value="1"/><rgb name="specular_reflectance" value="0"/></bsdf></shape>'
    )
    result = render(write(tmp_path, scene_xml(sheet, integrator)))
    reflect = 2 * 0.04 / 1.04
    assert np.allclose(result.image[0, 0], np.array([1, 2, 3]) * (1 - reflect), rtol=1e-12)
    assert result.rays == {"camera": 1, "shadow": 0, "reflected": 0, "refracted": 1, "passthrough": 0}


def test_fresnel():
    f, cos_t = fresnel(np.array([1.0]), 1.5)
    assert f[0] == pytest.approx(0.04, abs=1e-15) and cos_t[0] == 1.0
    f, _ = fresnel(np.array([0.3, 0.0]), 1 / 1.5)  # sin_i = 0.95 > 1 / 1.5: total internal reflection
    assert (f == 1.0).all()
    cos_i = np.linspace(0.05, 1, 20)  # reciprocity: the same F seen from the other side
    f_in, cos_t = fresnel(cos_i, 1.5)
    f_out, _ = fresnel(cos_t, 1 / 1.5)
    assert np.allclose(f_in, f_out, atol=1e-14)
    assert ((0 <= f_in) & (f_in <= 1)).all()


def test_checker3d_cells(tmp_path):
    def checker(rounding, scale=1.0):
        tex = (
            f'<texture type="checker3d" name="reflectance"><string name="rounding" value="{rounding}"/>'
            f'<rgb name="color0" value="1, 0, 0"/><rgb name="color1" value="0, 0, 1"/>'
            f'<float name="scale" value="{scale}"/><string name="axes" value="xy"/></texture>'
        )
        body = f'<shape type="rectangle"><bsdf type="diffuse">{tex}</bsdf></shape>'
        return read_scene(write(tmp_path, scene_xml(body))).shapes[0].bsdf.kd

    points = [(0.5, 0.5), (-0.5, 0.5), (-0.5, -0.5), (-1.5, 0.2), (1.2, -0.3), (-2.5, -3.5), (0.0, 0.0)]
    p = np.array([(x, y, 7.0) for x, y in points])
    odd = {"trunc": [0, 0, 0, 1, 1, 1, 0], "floor": [0, 1, 0, 0, 0, 1, 0]}
    for rounding, expected in odd.items():
        colour = checker(rounding).eval(Hit(p, p, p, p, p[:, :2]))
        assert (colour[:, 2] == np.array(expected)).all(), rounding
    colour = checker("trunc", 2.0).eval(Hit(p * 2, p, p, p, p[:, :2]))  # cells scale with `scale`
    assert (colour[:, 2] == np.array(odd["trunc"])).all()


def test_spheremap_poles_and_centre():
    image = np.random.default_rng(0).random((6, 8, 3))
    tex = Spheremap(Bitmap(image, "nearest"))
    ns = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (1 + 1e-15, 0, 0), (0, 0, 1)]
    values = tex.eval(hit(ns))
    assert np.isfinite(values).all()
    assert np.allclose(values[5], image[3, 4])  # n = +z: s = t = 1/2, the image centre
    assert np.allclose(values[3], image[0, 4])  # n = -y: t = 0, uv.v = 1 wraps to the top row


def test_errors_name_file_and_element(tmp_path):
    cases = {
        PLANE.replace("diffuse", "roughplastic"): '<bsdf type="roughplastic">',
        PLANE.replace('name="reflectance"', 'name="albedo"'): '<rgb name="albedo">',
        '<shape type="disk"/>': '<shape type="disk">',
        '<emitter type="spot"/>': '<emitter type="spot">',
        '<shape type="rectangle"><bsdf type="conductor"><string name="material" value="Au"/></bsdf></shape>': "material='none'",
    }
    for body, expected in cases.items():
        path = write(tmp_path, scene_xml(body))
        with pytest.raises(WhittedError) as err:
            read_scene(path)
        assert str(path) in str(err.value) and expected in str(err.value), str(err.value)
    jittered = write(tmp_path, scene_xml(PLANE).replace('value="false"', 'value="true"'))
    with pytest.raises(WhittedError, match="deterministic sampler"):
        read_scene(jittered)
    with pytest.raises(WhittedError, match="no <default"):
        read_scene(write(tmp_path, scene_xml(PLANE)), {"spp": "4"})


def test_defaults_and_overrides(tmp_path):
    text = scene_xml(PLANE, spp="$spp").replace("<integrator", '<default name="spp" value="4"/><integrator')
    path = write(tmp_path, text)
    assert read_scene(path).camera.spp_side == 2
    assert read_scene(path, {"spp": "5"}).camera.spp_side == 3  # rounded up to 9 = 3 x 3
    assert render(path, {"spp": "9"}).rays["camera"] == 9


# ---- Against Mitsuba ---------------------------------------------------------------------------
# Mitsuba runs in a subprocess, so that this file never chooses the variant of the test process.

AOV_SCRIPT = """
import sys, numpy as np, mitsuba as mi
mi.set_variant("scalar_rgb")
scenes = sys.argv[2:]
np.savez(sys.argv[1], *[np.array(mi.render(mi.load_file(s)), dtype=np.float64) for s in scenes])
"""
BITMAP_SCRIPT = """
import sys, itertools, numpy as np, mitsuba as mi
mi.set_variant("scalar_rgb")
uv, out = np.load(sys.argv[2]), {}
si = mi.SurfaceInteraction3f()
for wrap, filt, raw in itertools.product(("repeat", "clamp", "mirror"), ("bilinear", "nearest"), (False, True)):
    tex = mi.load_dict({"type": "bitmap", "filename": sys.argv[3], "wrap_mode": wrap, "filter_type": filt,
                        "raw": raw})
    values = []
    for u, v in uv:
        si.uv = mi.Point2f(u, v)
        values.append(np.array(tex.eval(si)))
    out[f"{wrap}_{filt}_{raw}"] = np.array(values)
np.savez(sys.argv[1], **out)
"""


def run_mitsuba(script, tmp_path, *args):
    pytest.importorskip("mitsuba")
    out = tmp_path / "mitsuba.npz"
    subprocess.run(
        [sys.executable, "-c", script, str(out), *map(str, args)], check=True, capture_output=True, text=True
    )
    return np.load(out)


GEOMETRY = """
  <shape type="cube"><transform name="to_world"><scale x="0.6" y="0.4" z="0.8"/>
    <rotate x="0" y="1" z="0" angle="30"/><rotate x="1" y="0" z="0" angle="20"/>
    <translate x="-1" y="0.3" z="0.5"/></transform></shape>
  <shape type="rectangle"><boolean name="flip_normals" value="true"/><transform name="to_world">
    <scale x="3" y="2" z="1"/><rotate x="1" y="0" z="0" angle="-70"/><translate x="0" y="-1" z="0"/>
    </transform></shape>
  <shape type="sphere"><point name="center" x="0.2" y="0" z="0"/><float name="radius" value="0.7"/>
    <transform name="to_world"><rotate value="0.6, 0, 0.8" angle="50"/><translate x="1" y="0.2" z="0"/>
    </transform></shape>
"""
AOV = '<integrator type="aov"><string name="aovs" value="pos:position,nn:sh_normal,dd:depth,uv:uv"/></integrator>'
CAMERAS = [("x", 32, 24), ("y", 32, 24), ("diagonal", 24, 32)]
CAMERA = 'origin="0.5, 2, 6" target="0, 0, 0" up="0, 1, 0"'


def test_camera_and_geometry_match_mitsuba(tmp_path):
    """Camera rays (fov_axis, image orientation, near clip), hits, shading normals and uv vs `aov`."""
    paths = [
        write(tmp_path, scene_xml(GEOMETRY, AOV, w, h, 1, 50.0, axis, CAMERA), f"aov_{axis}.xml")
        for axis, w, h in CAMERAS
    ]
    aovs = run_mitsuba(AOV_SCRIPT, tmp_path, *paths)
    for i, (fov_axis, width, height) in enumerate(CAMERAS):
        aov = aovs[f"arr_{i}"].reshape(-1, 9)
        scene = read_scene(
            write(tmp_path, scene_xml(GEOMETRY, width=width, height=height, fov=50.0, fov_axis=fov_axis, camera=CAMERA))
        )
        o, d, _, pixel, _, t_max = Tracer(scene).camera_batch(0, width * height)
        assert (pixel == np.arange(width * height)).all()
        t, which = intersect(scene, o, d, t_max)
        hits = which >= 0
        agree = hits == (aov[:, 6] > 0)
        assert agree.sum() >= len(agree) - 2, fov_axis  # a grazing pixel centre may go either way
        assert hits.sum() > len(hits) // 3 and all((which == k).any() for k in range(3))
        m = hits & agree
        h = hit_at(scene, o[m], d[m], t[m], which[m])
        scale = np.maximum(1.0, np.linalg.norm(h.p, axis=1, keepdims=True))
        assert (np.abs(h.p - aov[m, 0:3]) / scale).max() < 1e-4, fov_axis
        assert np.abs(h.ns - aov[m, 3:6]).max() < 1e-4, fov_axis
        assert np.allclose(t[m], aov[m, 6], rtol=1e-4), fov_axis  # rays start on the near plane
        with_uv = which[m] != 0  # the cube's uv comes from Mitsuba's mesh: the reference has none
        du = np.abs(h.uv[with_uv] - aov[m, 7:9][with_uv])
        du[:, 0] = np.minimum(du[:, 0], 1 - du[:, 0])  # the sphere's u is periodic
        assert du.max() < 1e-4, fov_axis


@pytest.mark.parametrize("suffix", [".exr", ".png"])
def test_bitmap_lookup_matches_mitsuba(tmp_path, suffix):
    rng = np.random.default_rng(3)
    path = tmp_path / f"tex{suffix}"
    if suffix == ".exr":
        encode_exr(path, rng.random((5, 7, 3)).astype(np.float32))
    else:
        write_png(path, rng.integers(0, 256, (5, 7, 3)).astype(np.uint8))
    uv = rng.uniform(-2.5, 3.5, (300, 2))
    np.save(tmp_path / "uv.npy", uv)
    expected = run_mitsuba(BITMAP_SCRIPT, tmp_path, tmp_path / "uv.npy", path)
    for key in expected.files:
        wrap, filt, raw = key.split("_")
        body = (
            '<shape type="rectangle"><bsdf type="diffuse"><texture type="bitmap" name="reflectance">'
            f'<string name="filename" value="{path.name}"/><string name="wrap_mode" value="{wrap}"/>'
            f'<string name="filter_type" value="{filt}"/><boolean name="raw" value="{raw.lower()}"/>'
            "</texture></bsdf></shape>"
        )
        bitmap = read_scene(write(tmp_path, scene_xml(body))).shapes[0].bsdf.kd
        got = bitmap.lookup(uv[:, 0], uv[:, 1])
        assert np.abs(got - expected[key]).max() < 1e-5, key
