"""`whitted render`: the files it writes and its statistics line; the LLVM guard seen from the command line."""

from __future__ import annotations

from conftest import SCENES, whitted_cli


def test_render_writes_exr_and_png_and_a_statistics_line(tmp_path):
    out = tmp_path / "brief.exr"
    result = whitted_cli("render", str(SCENES / "brief.xml"), "-o", str(out), "--size", "32x24", "--spp", "1")
    assert result.returncode == 0, result.stderr
    assert out.is_file() and out.with_suffix(".png").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["brief.exr", "brief.png"]  # no temporaries
    stats = result.stdout.strip().splitlines()[-1]
    assert stats.startswith("32x24, 1 spp, llvm_ad_rgb") and "rays: camera 768, shadow" in stats
    from whitted.images.exr import read_exr

    assert read_exr(out).shape == (24, 32, 3)


def test_llvm_too_old_falls_back_to_scalar_with_one_warning(tmp_path):
    result = whitted_cli(
        "render",
        str(SCENES / "stages" / "02_diffuse.xml"),
        "-o",
        str(tmp_path / "x.exr"),
        "--size",
        "8x8",
        env={"WHITTED_FAKE_LLVM_VERSION": "15.0.6"},
    )
    assert result.returncode == 0, result.stderr
    warnings = [line for line in result.stderr.splitlines() if line.startswith("whitted: warning")]
    assert len(warnings) == 1 and "scalar_rgb" in warnings[0] and "libllvm19" in warnings[0]
    assert "scalar_rgb" in result.stdout.splitlines()[-1]
