"""The whitted integrator on any Mitsuba scene: every emitter, Mitsuba's BSDFs, the two units.

- The brief's units are the default, and every image of scenes/ outside scenes/mitsuba/ is what
  it was before the integrator learnt any scene (the record in tests/data/brief_units_images.npz:
  each scene's float32 image at 32 x 32, llvm_ad_rgb). The same machine renders them bit for bit;
  another CPU may compile the kernels with other instructions (FMA contraction, AVX-512 or not),
  which moves values by a few ulps and, where a ray grazes an edge, flips a few whole pixels. So a
  scene changed when more than 0.5 % of its values differ from the record by more than 1e-5
  (relative): a change of one part in a thousand in the ambient light is shown to fail.
- Each kind of emitter, against its formula: point, spot and directional as delta lights in both
  units (the brief's: the intensity at any distance, kd I n.l; Mitsuba's: kd / pi I / d^2 n.l);
  an area light seen directly, in a mirror and hidden by hide_emitters; a constant environment.
- Mitsuba's own Cornell box (mi.cornell_box()) renders from Python with {"type": "whitted"}.
- What has no meaning in Whitted's model is refused in one line (media; directionalarea), and a
  parameter of the brief's units given with Mitsuba's is refused.
- Effects name the sections a scene calls for, and a kernel compiles only those.
(Against Mitsuba's own integrators: tests/test_against_mitsuba.py; BSDF branches:
tests/test_bsdf_branches.py; the hard cases of these parts: tests/test_mitsuba_hard_cases.py.)
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from conftest import ROOT, SCENES, largest_kernels, render, save_failure, scene_xml, whitted_cli, write_scene

RECORD = ROOT / "tests" / "data" / "brief_units_images.npz"
MOVED, MOVED_SHARE = 1e-5, 0.005  # a value moved (relative); the share of moved values that is a change
PLANE = """<shape type="rectangle">
        <transform name="to_world"><scale value="50"/><translate z="-{distance}"/></transform>
        {bsdf}
    </shape>"""
GREY = '<bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.25, 0.125"/></bsdf>'


def brief_scenes() -> list:
    return sorted(path for path in SCENES.rglob("*.xml") if "mitsuba" not in path.relative_to(SCENES).parts)


def moved_share(image, recorded) -> float:
    """The share of the values of ``image`` that differ from ``recorded`` by more than MOVED."""
    image = np.asarray(image, dtype=np.float32)
    if image.shape != recorded.shape:
        return 1.0
    return float(np.mean(np.abs(image - recorded) > MOVED * np.maximum(1.0, np.abs(recorded))))


def render_32(path):
    from whitted.render import render_file

    image, _ = render_file(path, size="32x32", variant="llvm_ad_rgb")
    return image


# ---- The brief's units: every shipped image as it was -----------------------------------------------


@pytest.mark.filterwarnings("ignore:.*the scene has no light:RuntimeWarning")
def test_every_scene_of_the_brief_renders_as_recorded(llvm):
    record = np.load(RECORD)
    names = [str(path.relative_to(SCENES)) for path in brief_scenes()]
    assert sorted(record.files) == names, (
        "a brief-units scene was added or removed: record it (PYTHONPATH=tests .venv/bin/python tests/integrators/test_any_scene.py --record-new)"
    )
    changed = []
    for path, name in zip(brief_scenes(), names):
        image = render_32(path)
        if moved_share(image, record[name]) > MOVED_SHARE:
            changed.append(name)
            save_failure(name.replace("/", "_").removesuffix(".xml"), now=image)
    assert not changed, f"changed images: {changed}"


def test_the_record_sees_a_change_of_one_part_in_a_thousand(tmp_path, llvm):
    text = (SCENES / "stages" / "04_shadows.xml").read_text()
    changed = write_scene(
        tmp_path,
        text.replace('<rgb name="ambient" value="0.2"/>', '<rgb name="ambient" value="0.2002"/>'),
        "04_shadows.xml",
    )
    record = np.load(RECORD)["stages/04_shadows.xml"]
    assert moved_share(render_32(changed), record) > MOVED_SHARE


# ---- Delta lights, in both units ---------------------------------------------------------------------


def facing_plane(tmp_path, emitter: str, units: str = "brief", distance: float = 5.0, extra: str = ""):
    """A diffuse plane z = -distance facing the camera, lit by ``emitter``, no ambient."""
    integrator = f'<string name="units" value="{units}"/><rgb name="ambient" value="0"/>{extra}'
    xml = scene_xml(
        emitter + PLANE.format(distance=distance, bsdf=GREY), integrator=integrator, width=5, height=5, fov=10
    )
    return render(write_scene(tmp_path, xml))[0]


KD = np.array([0.5, 0.25, 0.125])


@pytest.mark.parametrize("distance", [2.0, 40.0])
def test_a_point_light_gives_kd_i_n_l_at_any_distance_in_the_brief_units(tmp_path, distance, llvm):
    light = (
        '<emitter type="point"><point name="position" x="0" y="0" z="0"/><rgb name="intensity" value="3"/></emitter>'
    )
    image = facing_plane(tmp_path, light, distance=distance)
    np.testing.assert_allclose(image[2, 2], KD * 3.0, rtol=1e-6)  # n.l = 1 at the centre


def test_a_point_light_falls_off_as_mitsuba_defines_it_in_mitsubas_units(tmp_path, llvm):
    light = (
        '<emitter type="point"><point name="position" x="0" y="0" z="0"/><rgb name="intensity" value="3"/></emitter>'
    )
    image = facing_plane(tmp_path, light, units="mitsuba", distance=4.0)
    np.testing.assert_allclose(image[2, 2], KD / math.pi * 3.0 / 16.0, rtol=1e-5)


def test_a_spot_light_is_a_point_light_with_a_cone(tmp_path, llvm):
    spot = (
        '<emitter type="spot"><rgb name="intensity" value="2"/><float name="cutoff_angle" value="20"/>'
        '<transform name="to_world"><lookat origin="0, 0, 0" target="0, 0, -1" up="0, 1, 0"/></transform></emitter>'
    )
    brief = facing_plane(tmp_path, spot, distance=10.0)
    mitsuba = facing_plane(tmp_path, spot, units="mitsuba", distance=10.0)
    np.testing.assert_allclose(brief[2, 2], KD * 2.0, rtol=1e-5)  # on its axis: the full intensity
    np.testing.assert_allclose(mitsuba[2, 2], KD / math.pi * 2.0 / 100.0, rtol=1e-5)
    outside = facing_plane(tmp_path, spot.replace('value="20"', 'value="0.1"'), distance=10.0)
    assert outside[0, 0].max() == 0.0  # a corner pixel lies outside a 0.1 degree cone: unlit


def test_a_directional_light_gives_kd_e_n_l_in_the_brief_units_and_kd_over_pi_in_mitsubas(tmp_path, llvm):
    sun = '<emitter type="directional"><vector name="direction" x="0" y="0" z="-1"/><rgb name="irradiance" value="2"/></emitter>'
    np.testing.assert_allclose(facing_plane(tmp_path, sun)[2, 2], KD * 2.0, rtol=1e-6)
    np.testing.assert_allclose(facing_plane(tmp_path, sun, units="mitsuba")[2, 2], KD / math.pi * 2.0, rtol=1e-6)


def test_every_delta_light_adds_its_own_share(tmp_path, llvm):
    point = (
        '<emitter type="point"><point name="position" x="0" y="0" z="0"/><rgb name="intensity" value="1"/></emitter>'
    )
    sun = '<emitter type="directional"><vector name="direction" x="0" y="0" z="-1"/><rgb name="irradiance" value="0.5"/></emitter>'
    both = facing_plane(tmp_path, point + sun)
    np.testing.assert_allclose(both, facing_plane(tmp_path, point) + facing_plane(tmp_path, sun), rtol=1e-6)


# ---- Area lights, emitters seen, the environment -----------------------------------------------------

LAMP = """<shape type="rectangle">
        <transform name="to_world"><scale value="0.5"/><translate z="-4"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="7, 5, 3"/></emitter>
    </shape>"""


def test_a_lamp_is_seen_directly_and_hide_emitters_hides_it_from_the_camera_only(tmp_path, llvm):
    mirror = (
        '<shape type="rectangle"><transform name="to_world"><rotate y="1" angle="180"/>'
        '<translate z="4"/></transform><bsdf type="conductor"/></shape>'
    )
    camera = dict(width=5, height=5, fov=5, origin="0, 0, 2", target="0, 0, -1")
    for hidden in (False, True):
        xml = scene_xml(LAMP, integrator=f'<boolean name="hide_emitters" value="{str(hidden).lower()}"/>', **camera)
        seen = render(write_scene(tmp_path, xml))[0][2, 2]
        np.testing.assert_allclose(seen, 0.0 if hidden else [7, 5, 3], rtol=1e-6)
    # Looking away from the lamp, at a perfect mirror behind the camera: the lamp in the mirror.
    xml = scene_xml(
        LAMP + mirror,
        integrator='<boolean name="hide_emitters" value="true"/>',
        width=5,
        height=5,
        fov=5,
        origin="0, 0, 2",
        target="0, 0, 3",
    )
    in_mirror = render(write_scene(tmp_path, xml))[0][2, 2]
    np.testing.assert_allclose(in_mirror, [7, 5, 3], rtol=1e-6)  # eta 0, k 1: a perfect mirror


def test_a_diffuse_plane_under_a_constant_sky_reflects_its_albedo_times_the_sky(tmp_path, llvm):
    """A Lambertian plane open to a constant environment L reflects albedo x L (its irradiance is
    pi L); the sky is sampled over the whole sphere (the half below the plane gives 0): 4 x 4
    pixels x 64 spp x 16 emitter samples, a standard error of about 0.002."""
    sky = '<emitter type="constant"><rgb name="radiance" value="1"/></emitter>'
    floor = (
        '<shape type="rectangle"><transform name="to_world"><scale value="1000"/>'
        '<translate z="-1"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf></shape>'
    )
    xml = scene_xml(
        sky + floor,
        integrator='<string name="units" value="mitsuba"/><integer name="emitter_samples" value="16"/>',
        width=4,
        height=4,
        spp=64,
        fov=1,
    )
    xml = xml.replace('<sampler type="stratified">', '<sampler type="independent">').replace(
        '<boolean name="jitter" value="false"/>', ""
    )
    image = render(write_scene(tmp_path, xml))[0]
    # 4 x 4 x 64 x 16 samples of a uniform sphere: half reach the sky; cos-weighted mean 0.5 x 1
    assert abs(image.mean() - 0.5) < 0.01, image.mean()


def test_mitsubas_own_cornell_box_renders_with_whitted_from_python(llvm):
    import mitsuba as mi

    scene_dict = mi.cornell_box()
    scene_dict["integrator"] = {"type": "whitted"}
    scene_dict["sensor"]["film"]["width"] = scene_dict["sensor"]["film"]["height"] = 32
    scene = mi.load_dict(scene_dict, parallel=False)
    image = np.array(mi.render(scene, spp=4), dtype=np.float64)
    assert np.isfinite(image).all()
    light = image[4, 14:17].mean(axis=0)  # the lamp, seen near the top of the picture
    assert light[0] > 10 and light[0] > light[1] > light[2], light  # its radiance 18.4, 14.0, 6.8
    walls = image[16, 1], image[16, 30]  # red wall on the left, green on the right
    assert walls[0][0] > walls[0][1] and walls[1][1] > walls[1][0], walls
    effects = scene.integrator().effects
    assert effects.sampled_lights == 1 and effects.delta_lights == 0 and effects.emitters_hit
    assert effects.evaluated and not effects.phong and not effects.environment


# ---- What has no meaning in Whitted's model -----------------------------------------------------------

SPHERE = '<shape type="sphere"><point name="center" x="0" y="0" z="-3"/>{inside}</shape>'


@pytest.mark.parametrize(
    "inside, words",
    [
        (
            '<bsdf type="diffuse"/><medium type="homogeneous" name="interior"/>',
            [
                "interior <medium>",
                "participating media",
                "mi.render(scene, integrator=mi.load_dict({'type': 'volpath'}))",
            ],
        ),
        (
            '<bsdf type="diffuse"/><emitter type="directionalarea"/>',
            [
                '<emitter type="directionalarea">',
                "no ray",
                "mi.render(scene, integrator=mi.load_dict({'type': 'ptracer'}))",
            ],
        ),
    ],
)
def test_what_has_no_meaning_in_whitteds_model_is_refused_in_one_line(tmp_path, inside, words, llvm):
    """From Python, the way out in Python's words (tests/test_bad_input.py: the CLI's)."""
    from whitted import load_file
    from whitted.errors import WhittedError

    path = write_scene(tmp_path, scene_xml(SPHERE.format(inside=inside)))
    with pytest.raises(WhittedError) as refusal:
        load_file(path)
    message = str(refusal.value)
    assert "\n" not in message and str(path) in message
    assert all(word in message for word in words), message


def test_falloff_belongs_to_the_brief_units(tmp_path, llvm):
    from whitted import load_file
    from whitted.errors import WhittedError

    integrator = '<string name="units" value="mitsuba"/><string name="falloff" value="none"/>'
    path = write_scene(tmp_path, scene_xml(SPHERE.format(inside='<bsdf type="diffuse"/>'), integrator=integrator))
    with pytest.raises(WhittedError, match="falloff.*brief's units"):
        load_file(path)


# ---- Effects: the sections a scene calls for ---------------------------------------------------------


def test_effects_of_a_scene_of_mitsubas_plugins_name_its_lights_and_lobes(tmp_path, llvm):
    from whitted import load_file

    body = (
        LAMP + '<emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>'
        '<emitter type="point"><point name="position" x="0" y="1" z="0"/></emitter>'
        + SPHERE.format(inside='<bsdf type="roughplastic"/>')
        + '<shape type="sphere"><point name="center" x="1" y="0" z="-3"/><float name="radius" value="0.3"/>'
        '<bsdf type="mask"><bsdf type="dielectric"/></bsdf></shape>'
    )
    scene = load_file(write_scene(tmp_path, scene_xml(body, integrator='<string name="units" value="mitsuba"/>')))
    effects = scene.integrator().prepare(scene)
    assert (effects.lights, effects.delta_lights, effects.sampled_lights) == (3, 1, 2)
    assert effects.emitters_hit and effects.environment and effects.evaluated and not effects.phong
    assert effects.reflection and effects.refraction and effects.passthrough and effects.branches == 3
    assert effects.tinted_shadows  # through the mask's null lobe


def test_a_scene_compiles_light_sampling_only_when_it_has_a_light_to_sample(tmp_path):
    point = '<emitter type="point"><point name="position" x="0" y="1" z="0"/></emitter>'
    sphere = SPHERE.format(inside=GREY)
    delta_only, with_lamp = largest_kernels(
        write_scene(tmp_path, scene_xml(point + sphere), "a.xml"),
        write_scene(tmp_path, scene_xml(point + sphere + LAMP), "b.xml"),
    )
    assert with_lamp > delta_only * 1.2, (delta_only, with_lamp)


def test_effects_command_prints_the_sections_as_json():
    result = whitted_cli("effects", "--json", SCENES / "stages" / "10_transparent.xml")
    assert result.returncode == 0, result.stderr
    record = json.loads(result.stdout)
    assert record["delta_lights"] == 1 and record["sampled_lights"] == 0 and record["phong"] is True
    shadows = json.loads(whitted_cli("effects", "--json", SCENES / "stages" / "04_shadows.xml").stdout)
    assert shadows["shadows"] is True and shadows["reflection"] is False and shadows["lights"] == 1
    assert record["branches"] == 2 and record["passthrough"] is True


def record_new() -> list[str]:
    """Add to the record the brief-units scenes it lacks, and drop those that are gone (the images
    of the others are kept as they were: a change to one of them is what the record is for)."""
    names = [str(path.relative_to(SCENES)) for path in brief_scenes()]
    record = dict(np.load(RECORD)) if RECORD.exists() else {}
    added = [name for name in names if name not in record]
    kept = {name: record[name] for name in names if name in record}
    kept.update({name: np.asarray(render_32(SCENES / name), dtype=np.float32) for name in added})
    np.savez_compressed(RECORD, **kept)
    return added


if __name__ == "__main__":
    import sys

    if sys.argv[1:] != ["--record-new"]:
        sys.exit("usage: PYTHONPATH=tests .venv/bin/python tests/integrators/test_any_scene.py --record-new")
    import whitted  # noqa: F401  (first: it points Dr.Jit at the venv's libLLVM)

    print(f"recorded: {', '.join(record_new()) or 'nothing new'}")
