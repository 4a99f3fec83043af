"""Tests of whitted.tools.compare: the metrics, the files it reads, the `compare` command and its heat map."""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
from pathlib import Path

from whitted.errors import WhittedError
from whitted.images.exr import encode_exr
from whitted.images.png import read_png
from whitted.tools.cli import parser
from whitted.tools.cli.compare import run
from whitted.tools.compare import METRICS, compare_files, compare_images

import numpy as np
import pytest

PLUGINS = Path(__file__).resolve().parents[2] / "plugins"


def gradient(height=16, width=24) -> np.ndarray:
    """A smooth linear RGB test image with values in (0, 1)."""
    y, x = np.mgrid[0:height, 0:width]
    return np.stack([(x + 0.5) / width, (y + 0.5) / height, np.full(x.shape, 0.25)], axis=2)


def parse(*argv) -> argparse.Namespace:
    return parser().parse_args(["compare", *map(str, argv)])


def exr(tmp_path, name, image) -> Path:
    path = tmp_path / name
    encode_exr(path, np.asarray(image, np.float32))
    return path


# ---- The metrics -------------------------------------------------------------------------------


def test_identical_images_give_zero_everywhere():
    image = gradient()
    metrics = compare_images(image, image.copy())
    for key in METRICS:
        assert metrics[key] == 0, key
    assert metrics["flip_map"].shape == image.shape[:2]
    assert np.all(metrics["flip_map"] == 0)


def test_a_known_difference():
    a = np.full((10, 10, 3), 0.5)
    b = a.copy()
    b[2, 3:7, 0] += 0.1  # 4 pixels: +0.1 in red
    b[8, 8, 1] -= 0.005  # 1 pixel below the 0.01 threshold
    metrics = compare_images(a, b)
    squares = 4 * 0.1**2 + 0.005**2
    assert metrics["rmse"] == pytest.approx(math.sqrt(squares / 300), rel=1e-9)
    assert metrics["mean_abs"] == pytest.approx((4 * 0.1 + 0.005) / 300, rel=1e-9)
    assert metrics["max_abs"] == pytest.approx(0.1, rel=1e-9)
    assert metrics["frac_over_0_01"] == pytest.approx(4 / 100)
    assert metrics["flip_mean"] > 0 and metrics["de2000_mean"] > 0
    assert metrics["de2000_p99"] >= metrics["de2000_mean"]
    flip = metrics["flip_map"]
    assert np.mean(flip) == pytest.approx(metrics["flip_mean"], rel=1e-5)
    assert flip[2, 3:7].min() > flip[5, 0]  # the error is where the difference is


def test_exactly_0_01_is_not_over():
    a = np.zeros((4, 4, 3))
    b = a.copy()
    b[0, 0] = 0.01
    b[1, 1, 2] = 0.0100001
    assert compare_images(a, b)["frac_over_0_01"] == pytest.approx(1 / 16)


def test_ciede2000_of_greys_against_black():
    """Neutral colours: L* = 116 Y^(1/3) - 16, a* = b* = 0, so CIEDE2000 is dL / S_L."""
    black = np.zeros((4, 4, 3))
    assert compare_images(np.ones((4, 4, 3)), black)["de2000_mean"] == pytest.approx(100.0, abs=1e-4)
    lightness = 116 * 0.18 ** (1 / 3) - 16
    mean_l = lightness / 2
    s_l = 1 + 0.015 * (mean_l - 50) ** 2 / math.sqrt(20 + (mean_l - 50) ** 2)
    metrics = compare_images(np.full((4, 4, 3), 0.18), black)
    assert metrics["de2000_mean"] == pytest.approx(lightness / s_l, rel=1e-4)
    assert metrics["de2000_p99"] == pytest.approx(lightness / s_l, rel=1e-4)


def test_perceptual_metrics_see_the_display_range():
    """Above 1 both images display as white: FLIP and CIEDE2000 are 0, the linear metrics are not."""
    metrics = compare_images(np.full((8, 8, 3), 2.0), np.full((8, 8, 3), 3.0))
    assert metrics["flip_mean"] == 0 and metrics["de2000_mean"] == 0
    assert metrics["max_abs"] == 1.0 and metrics["rmse"] == 1.0


def test_flip_sees_a_dark_change_more_than_linear_metrics_do():
    """FLIP compares the sRGB-encoded images: a 0.01 step near black is more visible than near white."""
    dark, bright = np.full((16, 16, 3), 0.01), np.full((16, 16, 3), 0.9)
    step = np.zeros((16, 16, 3))
    step[:, 8:] = 0.01
    assert compare_images(dark, dark + step)["flip_mean"] > 2 * compare_images(bright, bright + step)["flip_mean"]


def test_nan_pixels_are_counted():
    a = gradient()
    b = a.copy()
    b[0, 0, 1] = np.nan
    b[1, 1] = np.inf
    metrics = compare_images(a, b)
    assert metrics["nonfinite"] == 2
    assert all(np.isfinite(metrics[key]) for key in METRICS)
    assert metrics["max_abs"] == 0  # the other pixels are equal


def test_sizes_differ():
    with pytest.raises(WhittedError, match="differ in size: 24x16 and 16x24"):
        compare_images(gradient(16, 24), gradient(24, 16))


def test_not_an_rgb_image():
    with pytest.raises(WhittedError, match="RGB"):
        compare_images(np.zeros((4, 4)), np.zeros((4, 4)))
    with pytest.raises(WhittedError, match="zero size"):
        compare_images(np.zeros((0, 4, 3)), np.zeros((0, 4, 3)))


# ---- Files -------------------------------------------------------------------------------------


def test_compare_files_reads_both_files_and_scores_what_differs(tmp_path):
    a = exr(tmp_path, "a.exr", gradient())
    same = compare_files(a, exr(tmp_path, "same.exr", gradient()))
    assert same["rmse"] == 0 and same["flip_mean"] == 0
    darker = gradient() * 0.5
    metrics = compare_files(a, exr(tmp_path, "b.exr", darker))
    direct = compare_images(gradient().astype(np.float32), darker.astype(np.float32))  # as the EXRs hold them
    assert all(metrics[key] == direct[key] for key in METRICS)  # the files' images, in the order given
    expected_rmse = float(np.sqrt(np.mean((gradient() * 0.5) ** 2)))
    assert abs(metrics["rmse"] - expected_rmse) < 1e-6 and metrics["flip_mean"] > 0.05


def test_compare_files_errors_name_the_file(tmp_path):
    good = exr(tmp_path, "good.exr", gradient())
    with pytest.raises(WhittedError, match="missing.exr: file not found"):
        compare_files(good, tmp_path / "missing.exr")
    text = tmp_path / "notes.exr"
    text.write_text("not an image")
    with pytest.raises(WhittedError, match="notes.exr: not a readable EXR"):
        compare_files(text, good)
    with pytest.raises(WhittedError, match="not a file"):
        compare_files(good, tmp_path)
    other = exr(tmp_path, "other.exr", gradient(8, 8))
    with pytest.raises(WhittedError, match=r"good.exr \(24x16\) and .*other.exr \(8x8\) differ in size"):
        compare_files(good, other)


# ---- The command -------------------------------------------------------------------------------


def test_run_exit_status(tmp_path, capsys):
    a = exr(tmp_path, "a.exr", gradient())
    same = exr(tmp_path, "same.exr", gradient())
    changed = gradient()
    changed[4:8, 4:8] = 0.9
    b = exr(tmp_path, "b.exr", changed)

    assert run(parse(a, same, "--max-flip", 0, "--max-de", 0)) == 0
    out = capsys.readouterr().out
    assert "FLIP mean" in out and "exceeded" not in out

    assert run(parse(a, b)) == 0  # no limit given: only the report
    assert run(parse(a, b, "--max-flip", 0)) == 1
    assert "exceeded: flip_mean" in capsys.readouterr().out
    assert run(parse(a, b, "--max-de", 0)) == 1
    out = capsys.readouterr().out
    assert "exceeded: de2000_mean" in out and "flip_mean" not in out.split("exceeded")[1]
    assert run(parse(a, b, "--max-flip", 1, "--max-de", 100)) == 0


def test_run_report_is_aligned(tmp_path, capsys):
    a = exr(tmp_path, "a.exr", gradient())
    run(parse(a, a))
    lines = [line for line in capsys.readouterr().out.splitlines() if line.startswith("  ")]
    assert len(lines) == len(METRICS)
    columns = {len(line) - len(line[2:].split("  ", 1)[1].lstrip()) for line in lines}
    assert len(columns) == 1  # every value starts in the same column


def test_run_json(tmp_path, capsys):
    a = exr(tmp_path, "a.exr", gradient())
    changed = gradient()
    changed[0, 0] = 1.0
    b = exr(tmp_path, "b.exr", changed)
    assert run(parse(a, b, "--json", "--max-flip", 0)) == 1
    captured = capsys.readouterr()
    report = json.loads(captured.out)
    assert set(METRICS) <= set(report)
    assert (report["width"], report["height"]) == (24, 16)
    assert report["exceeded"] and report["exceeded"][0].startswith("flip_mean")
    assert "flip_mean" in captured.err


def test_run_errors(tmp_path):
    a = exr(tmp_path, "a.exr", gradient())
    with pytest.raises(WhittedError, match="nope.exr: file not found"):
        run(parse(a, tmp_path / "nope.exr"))
    with pytest.raises(WhittedError, match="--max-flip -1"):
        run(parse(a, a, "--max-flip", -1))
    with pytest.raises(WhittedError, match="--max-de nan"):
        run(parse(a, a, "--max-de", "nan"))
    with pytest.raises(WhittedError, match="PNG"):
        run(parse(a, a, "--map", tmp_path / "map.jpg"))
    with pytest.raises(WhittedError, match="does not exist"):
        run(parse(a, a, "--map", tmp_path / "no" / "map.png"))
    assert sorted(os.listdir(tmp_path)) == ["a.exr"]


def test_map_is_a_png_and_no_temporary_is_left(tmp_path, capsys):
    a = exr(tmp_path, "a.exr", gradient())
    changed = gradient()
    changed[4:8, 4:8] = 0.9
    b = exr(tmp_path, "b.exr", changed)
    out = tmp_path / "maps"
    out.mkdir()
    assert run(parse(a, b, "--map", out / "err.png")) == 0
    assert sorted(os.listdir(out)) == ["err.png"]
    pixels = read_png(out / "err.png")
    assert pixels.shape == (16, 24, 3)
    # magma: dark where the images agree, bright where they differ
    assert pixels[6, 6].astype(int).sum() > pixels[15, 0].astype(int).sum() + 100
    assert f"wrote {out / 'err.png'}" in capsys.readouterr().out

    # Writing over an existing map replaces it, still leaving nothing else behind.
    assert run(parse(a, a, "--map", out / "err.png")) == 0
    assert sorted(os.listdir(out)) == ["err.png"]
    assert read_png(out / "err.png")[6, 6].astype(int).sum() < 40


def test_map_write_failure_leaves_nothing(tmp_path, monkeypatch):
    import whitted.images.atomic as files

    a = exr(tmp_path, "a.exr", gradient())
    out = tmp_path / "maps"
    out.mkdir()

    def broken(*_):
        raise OSError("disk full")

    monkeypatch.setattr(files.os, "replace", broken)
    with pytest.raises(WhittedError, match="disk full"):  # one line for the user, not a traceback
        run(parse(a, a, "--map", out / "err.png"))
    assert os.listdir(out) == []


def test_the_command_in_a_fresh_process(tmp_path):
    """As the CLI runs it: a fresh interpreter, no warnings on stderr, exit status 1 then 0."""
    a = exr(tmp_path, "a.exr", gradient())
    changed = gradient()
    changed[4:8, 4:8] = 0.9
    b = exr(tmp_path, "b.exr", changed)
    code = "import sys\nfrom whitted.tools.cli import main\nsys.exit(main(sys.argv[1:]))\n"
    env = dict(os.environ, PYTHONPATH=str(PLUGINS))
    differ = subprocess.run(
        [sys.executable, "-c", code, "compare", str(a), str(b), "--max-flip", "0", "--json"],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert differ.returncode == 1, differ.stderr
    assert json.loads(differ.stdout)["flip_mean"] > 0
    assert "Warning" not in differ.stderr and "SciPy" not in differ.stderr
    equal = subprocess.run(
        [sys.executable, "-c", code, "compare", str(a), str(a), "--max-flip", "0"],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert equal.returncode == 0, equal.stderr
    assert equal.stderr == ""


@pytest.mark.parametrize("cut", [0.05, 0.5, 0.9], ids=["header", "half", "last_block"])
def test_a_truncated_exr_is_one_line_and_no_noise_from_openexr(cut, tmp_path):
    """OpenEXR reports a damaged file on stderr (a line per block) and stdout ("Warning: ...")
    before it raises: the command says it in one line on stderr, stdout stays empty, exit 2."""
    rng = np.random.default_rng(5)
    a = exr(tmp_path, "a.exr", rng.random((64, 64, 3)))
    data = a.read_bytes()
    cut_file = tmp_path / "cut.exr"
    cut_file.write_bytes(data[: int(len(data) * cut)])
    code = "import sys\nfrom whitted.tools.cli import main\nsys.exit(main(sys.argv[1:]))\n"
    result = subprocess.run(
        [sys.executable, "-c", code, "compare", str(a), str(cut_file)],
        capture_output=True,
        text=True,
        env=dict(os.environ, PYTHONPATH=str(PLUGINS)),
        timeout=120,
    )
    assert result.returncode == 2
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"whitted: error: {cut_file}: not a readable EXR file")
