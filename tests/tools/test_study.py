"""`whitted study`: what each accuracy knob costs in time and buys in error."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from conftest import SCENES

BRIEF = SCENES / "brief.xml"


SIZE = 48


def loaded(path=BRIEF, **overrides):
    import whitted
    from whitted import load_file

    whitted.register("llvm_ad_rgb")
    return load_file(path, **{"width": SIZE, "height": SIZE, **overrides})


@pytest.fixture(scope="module")
def small_study(tmp_path_factory):
    from whitted.tools.study.sweep import run_study

    out = tmp_path_factory.mktemp("study")
    report = run_study(
        SCENES / "stages" / "08_refraction.xml",
        size="24x24",
        out=out,
        repeat=1,
        variant="llvm_ad_rgb",
        check=True,
        check_side=16,
        physical_spp=16,
    )
    return out, report


def test_study_writes_every_file_with_every_column(small_study):
    from whitted.tools.study.plan import SWEEPS
    from whitted.tools.study.runs import METRICS

    out, report = small_study
    for name in ("study.json", "study.csv", "study.md", "study.png"):
        assert (out / name).stat().st_size > 0, name
    rows = json.loads((out / "study.json").read_text())["runs"]
    expected = sum(len(values) for values in SWEEPS.values()) + 1  # + the physical model's row
    assert len(rows) == expected
    required = ("knob", "value", "time_s", "compile_s", "rays", "flip", "de2000_mean", "de2000_p99", "rmse")
    for row in rows:
        assert all(key in row for key in required), row
        assert row["time_s"] > 0 and row["rays"] > 0
        if row["knob"] != "size":
            assert all(row[key] is not None and np.isfinite(row[key]) for key in METRICS), row
    with (out / "study.csv").open() as stream:
        table = list(csv.DictReader(stream))
    assert len(table) == expected and set(required) <= set(table[0])
    assert (out / "study.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    markdown = (out / "study.md").read_text()
    assert markdown.count("\n| ") >= expected
    assert report["check"]["flip"] < 0.02  # the truth agrees with the reference engine


def test_study_more_samples_mean_less_error(small_study):
    _, report = small_study
    aa = {row["value"]: row for row in report["runs"] if row["knob"] == "aa"}
    for metric in ("flip", "rmse", "de2000_mean"):
        assert aa[4][metric] < aa[1][metric], (metric, aa[1][metric], aa[4][metric])
    depth = {row["value"]: row for row in report["runs"] if row["knob"] == "max_depth"}
    assert depth[1]["rmse"] > depth[6]["rmse"]  # the glass needs depth
    assert depth[1]["rays"] < depth[6]["rays"]


def test_study_refuses_a_size_of_another_shape(tmp_path):
    from whitted.tools.cli import main

    assert main(["study", str(BRIEF), "--size", "64x32", "--out", str(tmp_path / "s")]) == 2
    assert main(["study", str(BRIEF), "--repeat", "0", "--out", str(tmp_path / "s")]) == 2
    assert not (tmp_path / "s" / "study.json").exists()


def test_pareto_front_keeps_only_unbeaten_runs():
    from whitted.tools.study.report import pareto

    rows = [
        {"time_s": 1, "flip": 0.5},
        {"time_s": 2, "flip": 0.6},
        {"time_s": 3, "flip": 0.1},
        {"time_s": 0.5, "flip": 0.9},
        {"time_s": 4, "flip": None},
    ]
    assert [(r["time_s"], r["flip"]) for r in pareto(rows)] == [(0.5, 0.9), (1, 0.5), (3, 0.1)]


def test_study_has_the_physical_models_row_outside_the_pareto_front(small_study):
    from whitted.tools.study.report import pareto

    _, report = small_study
    physical = [row for row in report["runs"] if row["knob"] == "physical"]
    assert len(physical) == 1
    row = physical[0]
    assert row["value"] == 16 and row["rays"] == 24 * 24 * 16
    assert 0 < row["flip"] < 1 and row["de2000_mean"] > 0  # the models differ, measurably
    assert row not in pareto(report["runs"])


def test_kernel_history_is_off_after_a_render_that_fails(llvm, monkeypatch):
    from whitted.render import render_file

    import drjit as dr
    import mitsuba as mi

    def failing(*args, **kwargs):
        raise RuntimeError("out of memory")

    monkeypatch.setattr(mi, "render", failing)
    with pytest.raises(Exception, match="rendering failed"):
        render_file(SCENES / "stages" / "02_diffuse.xml", size="8x8")
    assert not dr.flag(dr.JitFlag.KernelHistory)


def test_physical_row_leaves_the_light_as_it_was_even_when_interrupted(llvm, monkeypatch):
    from whitted.tools import physical

    import mitsuba as mi

    scene = loaded(SCENES / "stages" / "04_shadows.xml", width=16, height=16)
    params = mi.traverse(scene)
    key = next(k for k in params.keys() if k.endswith("intensity.value"))
    before = np.array(params[key])

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(physical, "render_uniform", interrupted)
    with pytest.raises(KeyboardInterrupt):
        physical.study_row(scene, 16, 16, 4)
    assert np.array_equal(np.array(mi.traverse(scene)[key]), before)
    assert scene.integrator().falloff == "none" and scene.integrator().max_depth == 6


def test_study_of_a_scene_without_a_light_leaves_out_the_physical_row(tmp_path):
    from whitted.tools.study.sweep import run_study

    report = run_study(
        SCENES / "stages" / "01_flat.xml",
        size="8x8",
        out=tmp_path,
        repeat=1,
        variant="llvm_ad_rgb",
        check=False,
        show_progress=False,
    )
    assert (tmp_path / "study.json").is_file()
    assert not [row for row in report["runs"] if row["knob"] == "physical"]
