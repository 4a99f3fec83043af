"""`whitted stages`: every feature stage rendered, and the contact sheet."""

from __future__ import annotations


from conftest import SCENES


def test_stages_command_writes_a_contact_sheet(tmp_path, llvm):
    from whitted.images.png import read_png
    from whitted.tools.stages import render_all, stage_scenes

    sheet = render_all(SCENES / "stages", tmp_path, size="16x16", echo=lambda line: None)
    assert sheet.is_file() and read_png(sheet).shape[0] > 100
    for scene in stage_scenes(SCENES / "stages"):
        assert (tmp_path / f"{scene.stem}.png").is_file()
