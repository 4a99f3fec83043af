"""Checks for a student's own tracer: `whitted compare` on PNG files (whitted.tools.compare) and
`whitted check` (whitted.tools.check): our own PNG of a stage passes, wrong ones fail, the heat
map shows where, and every bad input is one line and exit status 2. Images are 32 x 32."""

from __future__ import annotations

import json
import os
from pathlib import Path

from whitted.errors import WhittedError
from whitted.images.colour import srgb_to_linear
from whitted.images.png import read_png
from whitted.tools import check
from whitted.tools.cli import main
from whitted.tools.compare import compare_files, read_image

import numpy as np
import pytest
from PIL import Image

from conftest import scene_xml, whitted_cli, write_scene

SIZE = "32x32"


def pixels_of(path) -> np.ndarray:
    return np.asarray(Image.open(path)).copy()


def save(path: Path, pixels) -> Path:
    Image.fromarray(np.asarray(pixels, dtype=np.uint8)).save(path)
    return path


@pytest.fixture(scope="module")
def renders(tmp_path_factory):
    """Our own renders (EXR + PNG, as `whitted render` writes them) at 32 x 32: stages 04, 05 and 06."""
    folder = tmp_path_factory.mktemp("renders")
    for name, scene, extra in (
        ("own04", "stages/04_shadows", []),
        ("own05", "stages/05_cube", []),
        ("own06", "stages/06_floor_texture", []),
    ):
        assert main(["render", scene, "--size", SIZE, "-o", str(folder / f"{name}.exr"), *extra]) == 0
    return folder


def run(capsys, *argv):
    """(status, stdout, stderr) of ``whitted ARGV`` run in this process."""
    status = main([str(arg) for arg in argv])
    captured = capsys.readouterr()
    return status, captured.out, captured.err


# ---- compare reads PNG -------------------------------------------------------------------------


def test_a_png_is_decoded_by_the_srgb_curve(tmp_path):
    levels = np.array([[[0, 128, 255], [1, 10, 200]]], dtype=np.uint8)
    image = read_image(save(tmp_path / "levels.png", levels))
    assert image.dtype == np.float32 and image.shape == (1, 2, 3)
    expected = srgb_to_linear(levels / 255.0)
    assert np.abs(image - expected).max() < 1e-7  # float32 of the one curve (IEC 61966-2-1)
    assert image[0, 0, 1] == pytest.approx(0.2158605, abs=1e-6)  # sRGB 128 is 21.6 % linear


def test_a_png_of_a_render_scores_near_zero_against_its_exr(renders):
    # 8-bit quantisation only (half a level): measured FLIP 0.0034, CIEDE2000 mean 0.049, p99 0.17.
    # The linear metrics see the highlights above 1, which a PNG shows as 1.
    for a, b in ((renders / "own04.exr", renders / "own04.png"), (renders / "own04.png", renders / "own04.exr")):
        metrics = compare_files(a, b)
        assert metrics["flip_mean"] < 0.01 and metrics["de2000_mean"] < 0.1 and metrics["de2000_p99"] < 0.5, metrics


def test_a_changed_png_scores_more(renders, tmp_path):
    pixels = pixels_of(renders / "own04.png")
    pixels[8:12, 8:12] = (255, 0, 0)  # 16 of 1024 pixels painted red
    changed = save(tmp_path / "changed.png", pixels)
    same = compare_files(renders / "own04.exr", renders / "own04.png")
    metrics = compare_files(renders / "own04.exr", changed)
    assert metrics["flip_mean"] > 5 * same["flip_mean"] and metrics["de2000_mean"] > 5 * same["de2000_mean"]
    assert metrics["flip_map"][8:12, 8:12].min() > metrics["flip_map"][24:, 24:].max()  # where it was painted


def test_compare_command_reads_exr_and_png_in_any_mix(renders, capsys):
    status, out, _ = run(capsys, "compare", renders / "own04.png", renders / "own04.exr", "--json", "--max-flip", 0.01)
    assert status == 0 and json.loads(out)["flip_mean"] < 0.01


def test_png_kinds_a_student_may_write(tmp_path):
    rgb = np.array([[[10, 128, 250], [0, 64, 255]]], dtype=np.uint8)
    expected = read_image(save(tmp_path / "rgb.png", rgb))
    # Opaque alpha is dropped; grey is broadcast; a palette file is expanded.
    opaque = np.concatenate([rgb, np.full((1, 2, 1), 255, np.uint8)], axis=2)
    assert np.array_equal(read_image(save(tmp_path / "rgba.png", opaque)), expected)
    grey = read_image(save(tmp_path / "grey.png", rgb[..., 1]))
    assert np.array_equal(grey, np.repeat(expected[..., 1:2], 3, axis=2))
    Image.fromarray(rgb).convert("P", palette=Image.Palette.ADAPTIVE, colors=2).save(tmp_path / "palette.png")
    assert Image.open(tmp_path / "palette.png").mode == "P"
    assert np.array_equal(read_image(tmp_path / "palette.png"), expected)
    # A 16-bit grey file is decoded at 16 bits: level 32768 of 65535.
    Image.fromarray(np.full((2, 2), 32768, np.uint16)).save(tmp_path / "grey16.png")
    assert read_png(tmp_path / "grey16.png").dtype == np.uint16
    assert read_image(tmp_path / "grey16.png")[0, 0, 0] == pytest.approx(srgb_to_linear(32768 / 65535), abs=1e-7)


@pytest.mark.parametrize(
    "kind, message",
    [
        ("transparent", r"has transparent pixels \(alpha below 255 at 1 pixels, the first at x=1, y=0\)"),
        ("jpeg", "is a JPEG file"),
        ("text", "not an EXR or PNG image file"),
        ("missing", "file not found"),
        ("folder", "not a file"),
        ("cut", "corrupt or unreadable image file"),
    ],
)
def test_files_compare_refuses_in_one_line(kind, message, tmp_path):
    rgb = np.full((2, 2, 3), 100, np.uint8)
    path = tmp_path / f"{kind}.png"
    if kind == "transparent":
        rgba = np.concatenate([rgb, np.full((2, 2, 1), 255, np.uint8)], axis=2)
        rgba[0, 1, 3] = 128
        save(path, rgba)
    elif kind == "jpeg":
        Image.fromarray(rgb).save(path, format="JPEG")  # named .png: told by its contents
    elif kind == "text":
        path.write_text("not an image")
    elif kind == "folder":
        path.mkdir()
    elif kind == "cut":
        save(tmp_path / "whole.png", np.random.default_rng(1).integers(0, 255, (32, 32, 3)))
        path.write_bytes((tmp_path / "whole.png").read_bytes()[:60])
    with pytest.raises(WhittedError, match=message) as error:
        read_image(path)
    assert str(error.value).startswith(str(path)) and "\n" not in str(error.value)


def test_images_of_two_sizes_are_refused(renders, tmp_path):
    small = save(tmp_path / "small.png", np.zeros((16, 32, 3)))
    with pytest.raises(WhittedError, match=r"own04.exr \(32x32\) and .*small.png \(32x16\) differ in size"):
        compare_files(renders / "own04.exr", small)


# ---- check: the verdict ------------------------------------------------------------------------


def test_our_own_png_of_a_stage_passes_and_the_map_is_written_beside_it(renders, capsys):
    image = renders / "own04.png"
    status, out, err = run(capsys, "check", image, "--stage", "04")
    assert status == 0 and err == "", err
    lines = out.splitlines()
    assert lines[0].startswith(f"PASS: {image} against stage 04_shadows at 32x32: 0 of 1024 pixels off"), out
    heat = renders / "own04.check.png"
    assert lines[-1].startswith(f"wrote {heat}") and heat.is_file()
    pixels = read_png(heat)
    assert pixels.shape == (32, 32, 3)
    # agreeing everywhere: the scene in dark grey (at most 0.35 of white), no magma
    assert pixels.max() <= 0.35 * 255 + 1 and np.ptp(pixels.astype(int), axis=2).max() <= 1


@pytest.mark.parametrize("name", ["4", "04", "04_shadows", "shadows", "stages/04_shadows", "04_shadows.xml"])
def test_a_stage_by_any_of_its_names(name):
    assert check.stage_scene(name).name == "04_shadows.xml"


def test_a_wrong_image_fails_and_the_map_shows_where(renders, tmp_path, capsys):
    # Stage 06's floor texture is missing in stage 05's image: the floor fails, the sky does not.
    image = tmp_path / "mine.png"
    image.write_bytes((renders / "own05.png").read_bytes())
    heat = tmp_path / "where.png"
    status, out, _ = run(capsys, "check", image, "06", "--map", heat)
    assert status == 1 and out.startswith(f"FAIL: {image} against stage 06_floor_texture at 32x32"), out
    verdict, expected, _ = check.check_image(image, check.stage_scene("06"), map_path=tmp_path / "again.png")
    assert verdict.off > 300 and verdict.mean > 5  # measured: 605 pixels off, mean 11.5
    assert f"{verdict.off} of 1024 pixels off" in out
    pixels = read_png(heat).astype(int)
    off, agree = verdict.difference > check.DE_LIMIT, verdict.difference <= check.AGREE
    assert off.sum() > 300 and agree.sum() > 100
    assert pixels[off].sum(axis=-1).min() > pixels[agree].sum(axis=-1).max()  # bright where they differ


def test_a_png_written_without_the_srgb_curve_fails_with_a_hint_and_passes_with_linear(renders, tmp_path, capsys):
    values = read_image(renders / "own04.exr")
    linear = save(tmp_path / "linear.png", np.round(np.clip(values, 0, 1) * 255))  # no curve
    status, out, _ = run(capsys, "check", linear, "--stage", "04")
    assert status == 1 and "hint: read as linear values it passes" in out, out
    status, out, _ = run(capsys, "check", linear, "--stage", "04", "--linear")
    assert status == 0 and out.startswith("PASS"), out


def test_an_upside_down_image_fails_with_a_hint(renders, tmp_path, capsys):
    flipped = save(tmp_path / "flipped.png", pixels_of(renders / "own04.png")[::-1])
    status, out, _ = run(capsys, "check", flipped, "--stage", "04", "--json")
    report = json.loads(out)
    assert status == 1 and not report["passed"] and report["off"] > 800, report
    assert any(hint.startswith("upside down it passes") for hint in report["hints"]), report["hints"]


LIT_SPHERE = """
    <default name="intensity" value="1"/>
    <emitter type="point"><point name="position" x="3" y="4" z="2"/><rgb name="intensity" value="$intensity"/></emitter>
    <shape type="sphere"><point name="center" x="0" y="0" z="-4"/><float name="radius" value="1"/>
        <bsdf type="phong"><rgb name="diffuse_reflectance" value="0.8, 0.4, 0.2"/></bsdf></shape>
    <shape type="rectangle"><transform name="to_world"><scale value="20"/><translate z="-9"/></transform>
        <bsdf type="phong"><rgb name="diffuse_reflectance" value="0.3, 0.5, 0.7"/></bsdf></shape>
"""


def test_defines_set_the_scene_the_image_is_checked_against(tmp_path, capsys):
    scene = write_scene(tmp_path, scene_xml(LIT_SPHERE, width=32, height=32))
    assert main(["render", str(scene), "-D", "intensity=0.5", "-o", str(tmp_path / "dim.exr")]) == 0
    image = tmp_path / "dim.png"
    status, out, _ = run(capsys, "check", image, "--scene", scene)
    assert status == 1 and "mean ΔE2000" in out, out  # half the light everywhere
    status, out, _ = run(capsys, "check", image, "--scene", scene, "-D", "intensity=0.5")
    assert status == 0 and out.startswith(f"PASS: {image} against scene {scene} at 32x32"), out


def test_a_scene_instead_of_a_stage(renders, capsys):
    status, out, _ = run(capsys, "check", renders / "own06.png", "--scene", "stages/06_floor_texture")
    assert status == 0 and "against scene stages/06_floor_texture" in out, out


def test_the_verdicts_tolerances():
    # 0.05 % of the pixels may be off, never fewer than 1 pixel; the limits the docstring states.
    assert (check.allowed_pixels(32 * 32), check.allowed_pixels(256 * 256), check.allowed_pixels(512 * 512)) == (
        1,
        32,
        131,
    )
    assert (check.DE_LIMIT, check.SHARE_LIMIT, check.MEAN_LIMIT) == (5.0, 0.0005, 0.4)
    flat = np.full((4, 4, 3), 0.5)
    inside = check.distance_to_range((flat * 0.9, flat * 1.1), flat)
    assert np.all(inside == 0)
    outside = check.distance_to_range((flat, flat), np.full((4, 4, 3), 0.6))
    assert np.all(outside > 3)


def test_the_colour_range_of_rays_covers_a_shift_of_half_a_pixel():
    # An edge at x = 10.5 pixels (a ray to the right of it sees 1): a pixel whose rays all lie left
    # of it is 0, the one it crosses may be either, as it may for a tracer whose rays are shifted.
    side = check.FINE
    fine = np.zeros((4 * side, 16 * side, 3))
    fine[:, int(10.5 * side) :] = 1.0
    low, high = check.range_of_rays(fine)
    assert high[0, :10].max() == 0 and low[0, 11:].min() == 1  # left of the edge, right of it
    assert low[0, 10].max() == 0 and high[0, 10].min() == 1  # the pixel the edge crosses: either


# ---- check: bad input, one line, exit status 2, no heat map ------------------------------------


@pytest.mark.parametrize(
    "case",
    [
        "missing",
        "not_an_image",
        "jpeg",
        "unknown_stage",
        "no_stage",
        "stage_and_scene",
        "map_not_png",
        "linear_exr",
        "map_is_the_image",
    ],
)
def test_bad_input_is_one_line_and_status_2(case, renders, tmp_path, capsys):
    image = tmp_path / "mine.png"
    image.write_bytes((renders / "own04.png").read_bytes())
    argv = ["check", image, "--stage", "04"]
    expected = {
        "missing": (["check", tmp_path / "nope.png", "--stage", "04"], "nope.png: file not found"),
        "not_an_image": (["check", tmp_path / "notes.png", "--stage", "04"], "not an EXR or PNG image file"),
        "jpeg": (["check", tmp_path / "photo.jpg", "--stage", "04"], "is a JPEG file"),
        "unknown_stage": (["check", image, "--stage", "14"], "--stage 14: no such stage; the stages are 01_flat,"),
        "no_stage": (["check", image], "name the stage (--stage 04) or a scene"),
        "stage_and_scene": ([*argv, "--scene", "brief"], "--stage and --scene: give one of them"),
        "map_not_png": ([*argv, "--map", tmp_path / "map.jpg"], "the heat map is written as PNG"),
        "linear_exr": (["check", renders / "own04.exr", "--stage", "04", "--linear"], "--linear: "),
        "map_is_the_image": ([*argv, "--map", image], "is the image being checked"),
    }[case]
    (tmp_path / "notes.png").write_text("not an image")
    Image.fromarray(np.zeros((32, 32, 3), np.uint8)).save(tmp_path / "photo.jpg")
    before = sorted(os.listdir(tmp_path))
    status, out, err = run(capsys, *expected[0])
    assert status == 2 and out == "", (status, out)
    assert err.count("\n") == 1 and err.startswith("whitted: error: ") and expected[1] in err, err
    assert sorted(os.listdir(tmp_path)) == before  # no heat map, nothing else


def test_bad_input_in_a_fresh_process_has_no_traceback(tmp_path):
    (tmp_path / "notes.png").write_text("not an image")
    for argv, message in (
        (["check", tmp_path / "notes.png", "--stage", "04"], "not an EXR or PNG image file"),
        (["check", tmp_path / "notes.png", "--stage", "99"], "no such stage"),
        (["check", tmp_path / "notes.png", "--stage", "04", "--nope"], "unrecognized arguments"),
    ):
        result = whitted_cli(*argv, timeout=120)
        assert result.returncode == 2 and result.stdout == "", result
        assert result.stderr.count("\n") == 1 and message in result.stderr, result.stderr
    assert sorted(os.listdir(tmp_path)) == ["notes.png"]
