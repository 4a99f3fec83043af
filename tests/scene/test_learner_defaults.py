"""What a learner turns: the stages' <default>s, the ids behind mi.traverse's keys, a copied scene.

- Every stage declares, under the same names, a <default> for each thing of the course that it has
  (LEARNER: from the stage that brings it in), and so do brief.xml and brief_original.xml; the
  files are what scripts/make_scenes.py writes.
- Each of them, given with -D, reaches both engines: the value Mitsuba's objects hold
  (mi.traverse) and the reference's scene model, in every stage; and rendered on the stage that
  brings it in, it changes the image, the same change in both engines.
- Every light, shape, BSDF and the camera has an id, so that mi.traverse's keys are
  ``light.position``, ``big.reflectivity``, ``big_sphere.to_world`` (the six faces of the cube
  share a material, and Mitsuba's loader merges them into one mesh, the one unnamed key).
- A copy of a shipped scene renders anywhere: a relative texture name is looked for beside the
  scene first, then in the shipped scenes' folders; a texture found nowhere is one line naming it
  and the folders searched, exit status 2, and no file.
- Stage 01's warning (the scene has no light) is one plain line, whichever way it is rendered.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT, SCENES, whitted_cli

STAGES = sorted((SCENES / "stages").glob("[0-9][0-9]_*.xml"))
BRIEFS = [SCENES / "brief.xml", SCENES / "brief_original.xml"]
# name -> (the stage that brings it in, its value there, another value a learner tries)
LEARNER = {
    "light_x": (2, "15", "-10"),
    "light_y": (2, "20", "5"),
    "light_z": (2, "-20", "-60"),
    "light_intensity": (2, "1", "0.5"),
    "exponent": (3, "50", "5"),
    "reflectivity": (7, "0.8", "0.2"),
    "ior": (8, "1.5", "1.1"),
    "transmittance": (10, "0.3, 0.7, 0.3", "0.9"),
}
SIZE = "16x16"
CHANGED = 1e-3  # mean |change| of the image that counts as a change (measured >= 2.1e-3 at 16x16)
ALIKE = 0.1  # mean |change in Mitsuba - change in the reference| / mean |change|: measured <= 0.018


def number(path) -> int:
    return 13 if path in BRIEFS else int(path.name[:2])


def stage_with(k: int):
    return next(path for path in STAGES if number(path) == k)


def scene_id(path) -> str:
    return path.stem


# ---- The <default>s ------------------------------------------------------------------------------


@pytest.mark.parametrize("path", STAGES + BRIEFS, ids=scene_id)
def test_a_stage_declares_what_a_learner_turns_under_the_same_names(path):
    from whitted.scene.file import read

    scene = read(path)
    expected = {name: value for name, (first, value, _) in LEARNER.items() if number(path) >= first}
    declared = {name: scene.defaults[name] for name in LEARNER if name in scene.defaults}
    assert declared == expected
    assert set(declared) <= scene.used, f"declared and used nowhere: {set(declared) - scene.used}"


def test_the_scene_files_are_what_make_scenes_writes(tmp_path):
    spec = importlib.util.spec_from_file_location("make_scenes", ROOT / "scripts" / "make_scenes.py")
    make_scenes = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make_scenes)
    make_scenes.ROOT = tmp_path
    make_scenes.print = lambda *args: None
    make_scenes.main()
    for path in STAGES + BRIEFS:
        written = tmp_path / path.relative_to(SCENES)
        assert written.read_text() == path.read_text(), f"{path.name}: run python scripts/make_scenes.py"


def mitsuba_value(scene, name: str):
    """What the loaded Mitsuba scene holds for the learner default ``name``."""
    import mitsuba as mi

    params = mi.traverse(scene)
    key = {
        "light_x": "light.position",
        "light_y": "light.position",
        "light_z": "light.position",
        "light_intensity": "light.intensity.value",
        "exponent": "big.exponent",
        "reflectivity": "big.reflectivity",
        "ior": "glass.eta",
        "transmittance": "clear_green.transmittance.value",
    }[name]
    value = np.ravel(np.array(params[key], dtype=np.float64))
    return (
        value[{"light_x": 0, "light_y": 1, "light_z": 2}[name]]
        if name.startswith("light_") and name != "light_intensity"
        else value
    )


def reference_value(scene, name: str):
    """What the reference's scene model holds for the learner default ``name``."""
    shape = {shape.name.split('id="')[1].split('"')[0]: shape for shape in scene.shapes}
    if name.startswith("light_") and name != "light_intensity":
        return scene.lights[0].position["xyz".index(name[-1])]
    return {
        "light_intensity": lambda: scene.lights[0].intensity,
        "exponent": lambda: shape["big_sphere"].bsdf.exponent,
        "reflectivity": lambda: shape["big_sphere"].bsdf.reflectivity,
        "ior": lambda: shape["glass_sphere"].bsdf.eta,
        "transmittance": lambda: shape["clear_sphere"].bsdf.transmittance.value,
    }[name]()


def expected_value(name: str, text: str):
    values = [float(part) for part in text.replace(",", " ").split()]
    if name in ("light_intensity", "reflectivity", "transmittance"):
        return np.broadcast_to(values, 3)
    return values[0]


@pytest.mark.parametrize("path", STAGES[1:] + BRIEFS, ids=scene_id)
def test_every_learner_default_reaches_both_engines(path, llvm):
    import whitted
    from whitted.reference import read_scene

    for name, (first, _, tried) in LEARNER.items():
        if number(path) < first:
            continue
        mitsuba = mitsuba_value(whitted.load_file(path, **{name: tried}), name)
        reference = reference_value(read_scene(path, {name: tried}), name)
        np.testing.assert_allclose(mitsuba, expected_value(name, tried), rtol=1e-6, err_msg=name)
        np.testing.assert_allclose(reference, expected_value(name, tried), rtol=1e-12, err_msg=name)


_BASE = {}


def engine_options(engine: str) -> dict:
    """render_file's options for ``engine``: the Mitsuba engine in llvm_ad_rgb, as the other tests."""
    return {"engine": engine, "variant": "llvm_ad_rgb"} if engine == "mitsuba" else {"engine": engine}


def rendered(path, engine: str, extra=None):
    from whitted.render import render_file

    key = (path, engine)
    if extra is None and key in _BASE:
        return _BASE[key]
    image = np.asarray(render_file(path, size=SIZE, extra=extra, **engine_options(engine))[0], dtype=np.float64)[
        ..., :3
    ]
    if extra is None:
        _BASE[key] = image
    return image


@pytest.mark.parametrize("name", list(LEARNER))
def test_a_learner_default_changes_the_image_alike_in_both_engines(name, llvm):
    first, _, tried = LEARNER[name]
    path = stage_with(first)
    change = {
        engine: rendered(path, engine, {name: tried}) - rendered(path, engine) for engine in ("mitsuba", "reference")
    }
    size = np.abs(change["mitsuba"]).mean()
    assert size > CHANGED and np.abs(change["reference"]).mean() > CHANGED, (name, size)
    assert np.abs(change["mitsuba"] - change["reference"]).mean() <= ALIKE * size, name


def test_the_command_takes_a_learner_default_and_refuses_one_the_stage_lacks(tmp_path):
    ok = whitted_cli(
        "render", SCENES / "stages" / "03_specular.xml", "-D", "exponent=5", "--size", "8x8", "-o", tmp_path / "e5.exr"
    )
    assert ok.returncode == 0, ok.stderr
    assert (tmp_path / "e5.png").is_file()
    refused = whitted_cli(
        "render", SCENES / "stages" / "02_diffuse.xml", "-D", "exponent=5", "--size", "8x8", "-o", tmp_path / "no.exr"
    )
    assert refused.returncode == 2 and refused.stderr.count("\n") == 1
    assert 'no <default name="exponent">' in refused.stderr and not (tmp_path / "no.exr").exists()


# ---- Ids -----------------------------------------------------------------------------------------


def expected_ids(k: int) -> set[str]:
    ids = {"camera", "floor_plane", "big_sphere", "red_sphere", "floor", "big", "red"}
    ids |= {"light"} if k >= 2 else set()
    ids |= {"orange"} if k >= 5 else set()
    ids |= {"glass", "glass_sphere"} if k >= 8 else set()
    ids |= {"pattern", "side_wall"} if k >= 9 else set()
    ids |= {"clear_green", "clear_sphere"} if k >= 10 else set()
    ids |= {"globe", "globe_sphere"} if k >= 11 else set()
    return ids


@pytest.mark.filterwarnings("ignore:.*the scene has no light:RuntimeWarning")
@pytest.mark.parametrize("path", STAGES + BRIEFS, ids=scene_id)
def test_every_light_shape_and_material_has_an_id_in_mi_traverse(path, llvm):
    import whitted

    import mitsuba as mi

    keys = list(mi.traverse(whitted.load_file(path, width=8, height=8)).keys())
    prefixes = {key.split(".")[0] for key in keys if "." in key}
    unnamed = {prefix for prefix in prefixes if prefix.startswith(("object_", "_unnamed"))}
    assert prefixes - unnamed == expected_ids(number(path))
    if number(path) >= 5:  # the cube's six faces, merged by Mitsuba's loader into one mesh
        assert len(unnamed) == 1 and f"{unnamed.pop()}.faces" in keys
    else:
        assert not unnamed, unnamed
    if number(path) >= 2:
        assert "light.position" in keys and "big.exponent" in keys


# ---- Textures of a copied scene --------------------------------------------------------------------


@pytest.mark.parametrize("engine", ["mitsuba", "reference"])
@pytest.mark.parametrize("name", ["stages/06_floor_texture.xml", "brief.xml", "hard/spheremap_pole.xml"])
def test_a_copied_scene_finds_the_shipped_textures(tmp_path, name, engine, llvm):
    from whitted.render import render_file

    original = SCENES / name
    copy = tmp_path / "elsewhere" / original.name
    copy.parent.mkdir()
    copy.write_text(original.read_text())
    image = render_file(copy, size="12x12", **engine_options(engine))[0]
    np.testing.assert_array_equal(image, render_file(original, size="12x12", **engine_options(engine))[0])


def test_the_command_renders_a_copied_stage(tmp_path):
    copy = tmp_path / "x.xml"
    copy.write_text((SCENES / "stages" / "06_floor_texture.xml").read_text())
    for engine in ("mitsuba", "reference"):
        result = whitted_cli(
            "render", copy, "--size", "8x8", "--engine", engine, "-o", tmp_path / f"{engine}.exr", cwd=tmp_path
        )
        assert result.returncode == 0, result.stderr
        assert (tmp_path / f"{engine}.png").is_file()


@pytest.mark.parametrize("engine", ["mitsuba", "reference"])
def test_a_texture_beside_the_scene_comes_before_the_shipped_one(tmp_path, engine, llvm):
    from whitted.images.png import write_png
    from whitted.render import render_file

    copy = tmp_path / "brief.xml"
    copy.write_text((SCENES / "brief.xml").read_text())
    (tmp_path / "textures").mkdir()
    write_png(tmp_path / "textures" / "floor.png", np.full((4, 4, 3), [255, 0, 0], np.uint8))
    mine = np.asarray(render_file(copy, size="12x12", **engine_options(engine))[0])[..., :3]
    shipped = np.asarray(render_file(SCENES / "brief.xml", size="12x12", **engine_options(engine))[0])[..., :3]
    bottom = mine[-1]  # the bottom row is floor: lit red, no green or blue of the shipped tiles
    assert (bottom[:, 0] > 0.1).all() and (bottom[:, 1:] < 1e-6).all(), bottom
    assert np.abs(shipped[-1][:, 1]).min() > 0.05


@pytest.mark.parametrize("engine", ["mitsuba", "reference"])
def test_a_missing_texture_is_one_line_naming_it_and_the_folders_searched(tmp_path, engine):
    from whitted.scene import shipped

    copy = tmp_path / "x.xml"
    copy.write_text(
        (SCENES / "stages" / "06_floor_texture.xml").read_text().replace("../textures/floor.png", "textures/nope.png")
    )
    result = whitted_cli("render", copy, "--size", "8x8", "--engine", engine, "-o", tmp_path / "x.exr", cwd=tmp_path)
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr.startswith("whitted: error: ") and result.stderr.count("\n") == 1, result.stderr
    assert "'textures/nope.png'" in result.stderr and "looked in" in result.stderr
    assert str(tmp_path.resolve()) in result.stderr and str(shipped.stages().resolve()) in result.stderr
    assert not (tmp_path / "x.exr").exists() and not (tmp_path / "x.png").exists()


# ---- Stage 01's warning -------------------------------------------------------------------------------


def plain_warning(stderr: str) -> None:
    """The no-light warning is one line 'whitted: warning: ...', and no line is Python's."""
    lines = [line for line in stderr.splitlines() if "has no light" in line]
    assert len(lines) == 1 and lines[0].startswith("whitted: warning: "), stderr
    assert "RuntimeWarning" not in stderr and "warnings.warn" not in stderr, stderr
    assert not [line for line in stderr.splitlines() if line.startswith(" ")], stderr  # no source line


def test_stage_01_warns_in_one_plain_line_rendered_by_the_command(tmp_path):
    result = whitted_cli("render", SCENES / "stages" / "01_flat.xml", "--size", "8x8", "-o", tmp_path / "a.exr")
    assert result.returncode == 0
    plain_warning(result.stderr)


def test_stage_01_warns_in_one_plain_line_rendered_by_its_script(tmp_path):
    result = subprocess.run(
        [sys.executable, ROOT / "scripts" / "stage_01_flat.py", "--size", "8x8", "--out", tmp_path],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr
    plain_warning(result.stderr)


def test_stage_01_warns_in_one_plain_line_in_whitted_stages(tmp_path):
    result = whitted_cli("stages", "--size", "8x8", "--out", tmp_path)
    assert result.returncode == 0, result.stderr
    plain_warning(result.stderr)
