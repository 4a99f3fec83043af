"""The readable tracer (whitted.reference.readable) renders what the numpy reference and Mitsuba render.

- Every stage at 24x24 (its own spp: stages 12-13 are the brief's 2 x 2), against the numpy
  reference: both float64, the same model, so to 1e-9 (measured: max 2.8e-12, no pixel over 1e-9,
  also at 64x64 and on brief.xml and every scenes/hard/ scene). The two differ only in rounding:
  the textbook quadratic against the reference's cancellation-free sphere test, one ray against a
  batch. A ray that grazes a silhouette or an edge to within that rounding may fall on either side
  of it: at most GRAZING_PIXELS such pixels are allowed (measured: none).
- Every stage at 24x24 against the Mitsuba plugins (llvm_ad_rgb, float32), within the
  reference-vs-Mitsuba tolerances of test_crosscheck.py (measured at 24x24: mean_abs <= 1.6e-4,
  one pixel of 576 over 0.01, flip_mean <= 3.3e-3, de2000_p99 <= 0.26).
- What the stages do not show (the cube shape, conductor, one-sided diffuse, thindielectric,
  twosided, bitmaps at a shape's uv, inverse-square falloff, a background, total internal
  reflection), in small scenes, against the reference to 1e-9.
- The pieces alone: the quadratic, Fresnel, Snell; spp 4 is the mean at the quarter-cell centres.
- What it does not model (min_weight) is refused in one WhittedError line naming the file.
"""

from __future__ import annotations

import math

from whitted.errors import WhittedError
from whitted.reference import read_scene, readable
from whitted.reference import render as reference_render
from whitted.reference import trace as reference_trace
from whitted.reference.readable import Vec
from whitted.render import render_file
from whitted.tools.compare import compare_images

import numpy as np
import pytest
from test_crosscheck import violations  # the reference-vs-Mitsuba tolerances

from conftest import SCENES, scene_xml, write_scene

SIZE = 24
STAGES = sorted((SCENES / "stages").glob("*.xml"))
SMALL = {"width": str(SIZE), "height": str(SIZE)}
TIGHT = 1e-9  # both tracers are float64: only rounding differs
GRAZING_PIXELS = 1  # of 576: a ray within ~1e-12 of an edge may fall on either side (measured: 0)
# Stage 01 has no light on purpose; the Mitsuba loader may say so with a RuntimeWarning.
pytestmark = pytest.mark.filterwarnings("ignore:.*the scene has no light:RuntimeWarning")

_READABLE: dict = {}


def readable_image(path):
    """The readable tracer's SIZE x SIZE render of a stage, made once per session."""
    if path not in _READABLE:
        _READABLE[path] = readable.render(path, SMALL)
    return _READABLE[path]


def assert_agrees_with_reference(image, reference, name):
    assert image.shape == reference.shape and image.dtype == np.float64
    assert np.std(reference) > 0.01, f"{name}: the scene renders (almost) flat: it tests nothing"
    error = np.abs(image - reference).max(axis=2)
    off = int((error > TIGHT).sum())
    assert off <= GRAZING_PIXELS, (
        f"{name}: {off} pixels differ from the reference by more than {TIGHT:g} (max {error.max():.3g})"
    )


# ---- Every stage: the numpy reference and Mitsuba ----------------------------------------------


def test_every_stage_is_found():
    assert len(STAGES) >= 13


@pytest.mark.parametrize("path", STAGES, ids=lambda p: p.stem)
def test_readable_tracer_matches_the_reference(path):
    reference = reference_render(path, SMALL).image
    assert_agrees_with_reference(readable_image(path), reference, path.stem)


@pytest.mark.parametrize("path", STAGES, ids=lambda p: p.stem)
def test_readable_tracer_matches_mitsuba(path):
    mitsuba, _ = render_file(path, size=f"{SIZE}x{SIZE}", variant="llvm_ad_rgb")
    mitsuba = np.asarray(mitsuba, dtype=np.float64)[..., :3]
    metrics = compare_images(readable_image(path), mitsuba)
    broken = violations(metrics)
    assert not broken, f"{path.stem}: the readable tracer and Mitsuba disagree: {'; '.join(broken)}"


# ---- What the stages do not show, against the reference ---------------------------------------

LIGHT = '<emitter type="point"><point name="position" x="2" y="3" z="1"/><rgb name="intensity" value="2"/></emitter>'


def shape(kind: str, transform: str, bsdf: str, extra: str = "") -> str:
    return f'<shape type="{kind}"><transform name="to_world">{transform}</transform>{bsdf}{extra}</shape>'


def wall(bsdf, turn=""):  # 6 x 6 at z = -6, facing the camera (turned away: turn 180 degrees)
    return shape("rectangle", f'<scale value="3"/>{turn}<translate z="-6"/>', bsdf)


def floor(bsdf):  # y = -1
    return shape("rectangle", '<scale value="4"/><rotate x="1" angle="-90"/><translate y="-1" z="-4"/>', bsdf)


def cube(bsdf):  # turned so that three faces show
    return shape(
        "cube",
        '<scale value="0.6"/><rotate y="1" angle="35"/><rotate x="1" angle="20"/><translate x="-0.8" z="-4"/>',
        bsdf,
    )


def ball(bsdf, extra=""):
    return shape("sphere", '<scale value="0.7"/><translate x="0.7" z="-3.5"/>', bsdf, extra)


def phong(kd):
    return (
        f'<bsdf type="phong"><rgb name="diffuse_reflectance" value="{kd}"/>'
        '<rgb name="reflectivity" value="0.3"/></bsdf>'
    )


def bitmap(name, filter_type="bilinear"):  # at the shape's own uv
    return (
        f'<bsdf type="phong"><texture type="bitmap" name="diffuse_reflectance">'
        f'<string name="filename" value="{SCENES / "textures" / name}"/>'
        f'<string name="filter_type" value="{filter_type}"/></texture></bsdf>'
    )


FLIPPED = '<boolean name="flip_normals" value="true"/>'
TINTED = '<string name="shadow_mode" value="tinted"/>'
SCENES_NOT_IN_THE_STAGES = {  # name: (shapes, integrator parameters)
    "cube_shape": (cube(phong("0.9, 0.5, 0.1")) + wall(phong("0.4, 0.6, 0.8")), ""),
    "conductor_and_diffuse": (
        ball('<bsdf type="conductor"/>')
        + floor('<bsdf type="diffuse"/>')
        + wall('<bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.3, 0.3"/></bsdf>'),
        "",
    ),
    "conductor_from_behind": (ball('<bsdf type="conductor"/>', FLIPPED) + floor(phong("0.8, 0.8, 0.3")), ""),
    "diffuse_from_behind_and_twosided": (
        wall('<bsdf type="diffuse"/>', turn='<rotate y="1" angle="180"/>')
        + ball('<bsdf type="twosided"><bsdf type="conductor"/></bsdf>', FLIPPED)
        + floor(phong("0.8, 0.8, 0.3")),
        "",
    ),
    "thin_glass_tinted_shadow": (
        ball('<bsdf type="thindielectric"><rgb name="specular_transmittance" value="0.9, 0.6, 0.3"/></bsdf>')
        + floor(phong("0.8"))
        + wall(phong("0.3, 0.5, 0.7")),
        TINTED,
    ),
    "glass_cube_total_internal_reflection": (
        cube('<bsdf type="dielectric"><float name="int_ior" value="2.4"/></bsdf>')
        + floor(bitmap("floor.png", "nearest"))
        + wall(phong("0.2, 0.7, 0.4")),
        TINTED,
    ),
    "bitmaps_at_the_shapes_uv": (ball(bitmap("globe.png")) + wall(bitmap("floor.png", "nearest")), ""),
    "falloff_and_background": (
        ball(phong("0.2, 0.4, 0.9")) + floor(phong("0.7")),
        '<string name="falloff" value="inverse_square"/><rgb name="background" value="0.1, 0.2, 0.3"/>',
    ),
}


@pytest.mark.parametrize("name", sorted(SCENES_NOT_IN_THE_STAGES))
def test_readable_tracer_matches_the_reference_on_what_the_stages_do_not_show(name, tmp_path):
    body, integrator = SCENES_NOT_IN_THE_STAGES[name]
    path = write_scene(tmp_path, scene_xml(LIGHT + body, integrator=integrator, width=16, height=12))
    assert_agrees_with_reference(readable.render(path), reference_render(path).image, name)


# ---- The pieces --------------------------------------------------------------------------------


def test_the_quadratic_finds_the_near_root_outside_and_the_far_root_inside():
    center, down = Vec(0.0, 0.0, -5.0), Vec(0.0, 0.0, -1.0)
    assert readable.intersect_sphere(center, 1.0, Vec(0.0, 0.0, 0.0), down) == pytest.approx(4.0, abs=1e-12)
    assert readable.intersect_sphere(center, 1.0, Vec(0.0, 0.0, -5.5), down) == pytest.approx(0.5, abs=1e-12)
    assert readable.intersect_sphere(center, 1.0, Vec(0.0, 0.0, -7.0), down) is None  # behind the ray
    assert readable.intersect_sphere(center, 1.0, Vec(1.5, 0.0, 0.0), down) is None  # passes by


def test_fresnel_is_the_references_and_snell_holds():
    cosines = np.linspace(0.0, 1.0, 41)
    for eta in (1.5, 1 / 1.5, 1.0, 2.4):
        expected, _ = reference_trace.fresnel(cosines, eta)
        got = [readable.fresnel(float(c), eta) for c in cosines]
        assert np.allclose(got, expected, rtol=0, atol=1e-15), eta
    assert readable.fresnel(1.0, 1.5) == pytest.approx(0.04, abs=1e-15)  # ((1.5 - 1) / (1.5 + 1))^2
    n, d = Vec(0.0, 1.0, 0.0), Vec(math.sin(0.6), -math.cos(0.6), 0.0)
    t = readable.refract(d, n, 1.5)
    assert t.length() == pytest.approx(1.0, abs=1e-15)
    assert math.sin(0.6) == pytest.approx(1.5 * t[0], abs=1e-15)  # sin_i = eta sin_t
    steep = Vec(math.sin(0.8), -math.cos(0.8), 0.0)
    assert readable.refract(steep, n, 1 / 1.5) is None  # sin_t = 1.5 sin(0.8) > 1: total reflection
    assert readable.reflect(d, n) == pytest.approx(Vec(d[0], -d[1], 0.0), abs=1e-15)


def test_spp_4_is_the_mean_at_the_quarter_cell_centres():
    """The brief's 2 x 2: each pixel of a 12x12 spp-4 render is the mean of the 2x2 block of a
    24x24 spp-1 render, whose pixel centres are exactly its quarter-cell centres."""
    path = SCENES / "stages" / "12_antialiasing.xml"
    coarse = readable.render(path, {"width": "12", "height": "12", "spp": "4"})
    fine = readable.render(path, {"width": "24", "height": "24", "spp": "1"})
    assert read_scene(path, {"spp": "4"}).camera.spp_side == 2
    blocks = fine.reshape(12, 2, 12, 2, 3).mean(axis=(1, 3))
    assert np.abs(coarse - blocks).max() < TIGHT
    assert np.abs(coarse - fine[::2, ::2]).max() > 0.01  # and not just one of the four


# ---- What it refuses ---------------------------------------------------------------------------


def test_what_it_does_not_model_is_refused_in_one_line(tmp_path):
    """min_weight cuts a branch by its whole weight, which trace(ray, depth) does not carry; the
    reference renders it, the readable tracer says so in one line naming the file."""
    integrator = '<float name="min_weight" value="0.05"/>'
    path = write_scene(tmp_path, scene_xml(LIGHT + ball(phong("0.5")), integrator=integrator))
    assert reference_render(path).image.shape == (9, 9, 3)
    with pytest.raises(WhittedError) as refusal:
        readable.render(path)
    message = str(refusal.value)
    assert "\n" not in message and message.startswith(str(path)) and "min_weight" in message, message
