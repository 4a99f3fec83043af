"""Both engines read a scene file as Mitsuba's loader does: includes, where relative names are
looked for, <default>s that are declared but never used, and one line for what is wrong.

Each test runs the CLI in a subprocess (as a user meets it) or `whitted.scene.file` directly.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from conftest import SCENES, whitted_cli

BRIEF = (SCENES / "brief.xml").read_text().replace('"textures/', f'"{SCENES}/textures/')
ENGINES = ["mitsuba", "reference"]


def one_error_line(result) -> str:
    assert result.returncode == 2, (result.returncode, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("whitted: error: "), result.stderr
    return lines[0]


def element(text: str, tag: str) -> tuple[int, int]:
    start = text.index(f"<{tag}")
    return start, text.index(f"</{tag}>", start) + len(f"</{tag}>")


def brief_with_included_sensor(folder: Path, include: str = "parts/sensor.xml") -> Path:
    """The brief's scene with its <sensor> in parts/sensor.xml (a <scene> fragment), whose <film>
    is included in turn from film.xml beside it (a relative name: the including file's folder)."""
    start, end = element(BRIEF, "sensor")
    sensor = BRIEF[start:end]
    film_start, film_end = element(sensor, "film")
    (folder / "parts").mkdir()
    (folder / "parts" / "film.xml").write_text(
        sensor[film_start:film_end].replace("<film ", '<film version="3.0.0" ', 1)
    )
    (folder / "parts" / "sensor.xml").write_text(
        '<scene version="3.0.0">\n'
        + sensor[:film_start]
        + '<include filename="film.xml"/>'
        + sensor[film_end:]
        + "\n</scene>\n"
    )
    scene = folder / "main.xml"
    scene.write_text(BRIEF[:start] + f'<include filename="{include}"/>' + BRIEF[end:])
    return scene


@pytest.mark.parametrize("engine", ENGINES)
def test_a_sensor_pulled_in_by_include_renders_as_the_scene_written_whole(engine, tmp_path):
    """Before, "has no <sensor>"; Mitsuba's own mi.load_file rendered it. Now the same image, bit
    for bit, as the scene with its sensor written in place."""
    from whitted.images.exr import read_exr

    whole = tmp_path / "whole.xml"
    whole.write_text(BRIEF)
    included = brief_with_included_sensor(tmp_path)
    for scene in (whole, included):
        result = whitted_cli(
            "render", scene, "--size", "16x12", "--engine", engine, "-o", tmp_path / f"{scene.stem}.exr", cwd=tmp_path
        )
        assert result.returncode == 0, result.stderr
    assert np.array_equal(read_exr(tmp_path / "whole.exr"), read_exr(tmp_path / "main.exr"))
    assert read_exr(tmp_path / "main.exr").shape == (12, 16, 3)


def test_an_included_file_is_found_from_another_working_folder(tmp_path):
    """Relative include names are looked for beside the including file, not in the current folder."""
    scene = brief_with_included_sensor(tmp_path)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    result = whitted_cli("render", scene, "--size", "8x8", "-o", elsewhere / "x.exr", cwd=elsewhere)
    assert result.returncode == 0, result.stderr


@pytest.mark.parametrize("engine", ENGINES)
def test_a_missing_include_is_one_line_naming_it(engine, tmp_path):
    scene = brief_with_included_sensor(tmp_path, include="parts/no_such_sensor.xml")
    line = one_error_line(
        whitted_cli("render", scene, "--size", "8x8", "--engine", engine, "-o", tmp_path / "x.exr", cwd=tmp_path)
    )
    assert "main.xml" in line and '<include filename="parts/no_such_sensor.xml">' in line
    assert "not found" in line and "no <sensor>" not in line
    assert not (tmp_path / "x.exr").exists()


def test_an_include_that_includes_itself_is_one_line(tmp_path):
    scene = tmp_path / "loop.xml"
    scene.write_text(BRIEF.replace("<sensor", '<include filename="loop.xml"/><sensor', 1))
    line = one_error_line(whitted_cli("render", scene, "--size", "8x8", "-o", tmp_path / "x.exr", cwd=tmp_path))
    assert "loop.xml" in line and "nest more than 15" in line


def test_an_included_folder_is_one_line_saying_so(tmp_path):
    (tmp_path / "parts").mkdir()
    start, end = element(BRIEF, "sensor")
    scene = tmp_path / "main.xml"
    scene.write_text(BRIEF[:start] + '<include filename="parts"/>' + BRIEF[end:])
    line = one_error_line(whitted_cli("render", scene, "--size", "8x8", "-o", tmp_path / "x.exr", cwd=tmp_path))
    assert "is a folder" in line and "not found" not in line


@pytest.mark.parametrize("engine", ENGINES)
def test_a_folder_given_as_the_scene_is_one_line_saying_so(engine, tmp_path):
    (tmp_path / "scene.xml").mkdir()
    line = one_error_line(
        whitted_cli("render", tmp_path / "scene.xml", "--engine", engine, "-o", tmp_path / "x.exr", cwd=tmp_path)
    )
    assert "scene.xml: is a folder, not a scene file" in line


@pytest.mark.parametrize("engine", ENGINES)
def test_a_folder_given_as_a_texture_is_one_line_saying_so(engine, tmp_path):
    (tmp_path / "floor.png").mkdir()
    scene = tmp_path / "scene.xml"
    scene.write_text(BRIEF.replace(f'"{SCENES}/textures/floor.png"', '"floor.png"'))
    line = one_error_line(
        whitted_cli("render", scene, "--size", "8x8", "--engine", engine, "-o", tmp_path / "x.exr", cwd=tmp_path)
    )
    assert "floor.png" in line and "is a folder" in line and "not found" not in line


def literal_sample_count(folder: Path) -> Path:
    """A scene that declares <default name="spp" value="4"/> but writes its sample_count as a
    literal 4, so that $spp is used nowhere."""
    scene = folder / "literal.xml"
    text = BRIEF.replace('<integer name="sample_count" value="$spp"/>', '<integer name="sample_count" value="4"/>')
    assert "$spp" not in text
    scene.write_text(text)
    return scene


@pytest.mark.parametrize("engine", ENGINES)
def test_spp_renders_a_literal_sample_count_in_both_engines_alike(engine, tmp_path):
    """Before, the reference rendered 4 spp silently and the Mitsuba engine refused (an unused
    parameter). Now both render 9, as mi.render(scene, spp=9) does."""
    result = whitted_cli(
        "render",
        literal_sample_count(tmp_path),
        "--spp",
        "9",
        "--size",
        "8x8",
        "--engine",
        engine,
        "-o",
        tmp_path / "x.exr",
        cwd=tmp_path,
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().splitlines()[-1].startswith("8x8, 9 spp")
    assert "camera 576" in result.stdout  # 8 x 8 x 9


def test_a_define_of_a_default_used_nowhere_is_the_same_line_in_both_engines(tmp_path):
    scene = literal_sample_count(tmp_path)
    lines = [
        one_error_line(
            whitted_cli(
                "render",
                scene,
                "-D",
                "spp=9",
                "--size",
                "8x8",
                "--engine",
                engine,
                "-o",
                tmp_path / "x.exr",
                cwd=tmp_path,
            )
        )
        for engine in ENGINES
    ]
    assert lines[0] == lines[1]
    assert '<default name="spp"> is used nowhere' in lines[0] and "'9'" in lines[0]


@pytest.mark.parametrize("engine", ENGINES)
def test_a_non_square_spp_says_it_renders_the_next_square(engine, tmp_path):
    result = whitted_cli(
        "render",
        SCENES / "brief.xml",
        "--spp",
        "5",
        "--size",
        "8x8",
        "--engine",
        engine,
        "-o",
        tmp_path / "x.exr",
        cwd=tmp_path,
    )
    assert result.returncode == 0, result.stderr
    assert result.stderr.strip().splitlines() == [
        "whitted: warning: --spp 5: the stratified sampler takes a square number of samples; it renders 9 (3x3)"
    ]
    assert result.stdout.strip().splitlines()[-1].startswith("8x8, 9 spp")


@pytest.mark.parametrize("engine", ENGINES)
def test_a_define_that_is_not_a_number_names_the_define(engine, tmp_path):
    """Before: "not a number: '$spp'". Now the line names the -D that made it so, in both engines."""
    line = one_error_line(
        whitted_cli(
            "render",
            SCENES / "brief.xml",
            "-D",
            "spp=abc",
            "--size",
            "8x8",
            "--engine",
            engine,
            "-o",
            tmp_path / "x.exr",
            cwd=tmp_path,
        )
    )
    assert "sample_count" in line and "-D spp=abc" in line and "not a number" in line


def test_the_first_of_two_declarations_of_a_default_counts_as_in_mitsuba(tmp_path):
    from whitted.scene import file as scenefile

    scene = tmp_path / "twice.xml"
    scene.write_text(
        BRIEF.replace(
            '<default name="spp" value="4"/>', '<default name="spp" value="4"/><default name="spp" value="16"/>'
        )
    )
    assert scenefile.read(scene).defaults["spp"] == "4"


def test_a_texture_in_the_current_folder_is_found_as_mitsubas_resolver_finds_it(tmp_path):
    """A relative texture name is looked for in the scene's folder, then in the current one."""
    from whitted.scene import file as scenefile

    (tmp_path / "scene").mkdir()
    scene = tmp_path / "scene" / "scene.xml"
    scene.write_text(BRIEF)
    (tmp_path / "here.png").write_bytes(b"")
    (tmp_path / "scene" / "there.png").write_bytes(b"")
    cwd = os.getcwd()
    try:
        os.chdir(tmp_path)
        read = scenefile.read(scene)
        assert read.resolve("there.png") == tmp_path / "scene" / "there.png"
        assert read.resolve("here.png") == tmp_path / "here.png"
    finally:
        os.chdir(cwd)
