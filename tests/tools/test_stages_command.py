"""`whitted stages`: every feature stage rendered, and the contact sheet."""

from __future__ import annotations

from conftest import SCENES, whitted_cli


def test_stages_command_writes_a_contact_sheet(tmp_path, llvm):
    from whitted.images.png import read_png
    from whitted.tools.stages import render_all, stage_scenes

    sheet = render_all(SCENES / "stages", tmp_path, size="16x16", echo=lambda line: None)
    assert sheet.is_file() and read_png(sheet).shape[0] > 100
    for scene in stage_scenes(SCENES / "stages"):
        assert (tmp_path / f"{scene.stem}.png").is_file()


def test_stages_with_layers_puts_each_stage_and_its_layers_on_a_row(tmp_path):
    import shutil

    folder = tmp_path / "stages"
    folder.mkdir()
    for name in ("02_diffuse.xml", "04_shadows.xml"):
        shutil.copy(SCENES / "stages" / name, folder / name)
    result = whitted_cli(
        "stages", "--scenes", folder, "--out", tmp_path / "out", "--size", "16x16", "--layers", cwd=tmp_path
    )
    assert result.returncode == 0, result.stderr
    from whitted.images.exr import read_exr_header
    from whitted.images.png import read_png

    plain = whitted_cli("stages", "--scenes", folder, "--out", tmp_path / "plain", "--size", "16x16", cwd=tmp_path)
    assert plain.returncode == 0, plain.stderr
    layered, single = read_png(tmp_path / "out" / "stages.png"), read_png(tmp_path / "plain" / "stages.png")
    # two rows of three tiles (the image, ambient, direct) against one row of two tiles
    assert layered.shape[0] > 1.5 * single.shape[0] and layered.shape[1] > 1.4 * single.shape[1]
    assert "ambient.R" in str(read_exr_header(tmp_path / "out" / "04_shadows.exr"))
