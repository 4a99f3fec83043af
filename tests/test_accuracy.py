"""The accuracy knobs: adaptive supersampling, the min_weight cut-off, and `whitted study`."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from conftest import SCENES, render

BRIEF = SCENES / "brief.xml"
SIZE = 48


def loaded(path=BRIEF, **overrides):
    import whitted
    from whitted import load_file

    whitted.register("llvm_ad_rgb")
    return load_file(path, **{"width": SIZE, "height": SIZE, **overrides})


# ---- Adaptive supersampling --------------------------------------------------------------------

def test_adaptive_threshold_zero_is_uniform_n_by_n(llvm):
    from whitted.sampling.adaptive import render_adaptive

    for n in (2, 3):
        uniform, _ = render(BRIEF, width=SIZE, height=SIZE, spp=n * n)
        result = render_adaptive(loaded(), 0.0, n, SIZE, SIZE)
        assert result.refined_pixels == SIZE * SIZE
        # Same rays as mi.render's stratified sampler; only the order of the n*n additions differs
        # (measured <= 1.2e-7).
        worst = np.abs(result.image - uniform).max()
        assert worst < 1e-6, f"n={n}: adaptive T=0 differs from uniform {n}x{n} by {worst}"


def test_adaptive_threshold_above_every_difference_is_one_sample(llvm):
    from whitted.sampling.adaptive import render_adaptive

    single, _ = render(BRIEF, width=SIZE, height=SIZE, spp=1)
    for threshold in (1.0, float("inf")):  # sRGB differences lie in [0, 1]
        result = render_adaptive(loaded(), threshold, 4, SIZE, SIZE)
        assert result.refined_pixels == 0
        assert np.array_equal(result.image, single.astype(np.float32)), \
            f"T={threshold}: max diff {np.abs(result.image - single).max()}"


def test_adaptive_refines_only_where_neighbours_differ(llvm):
    from whitted.sampling.adaptive import refine_mask, render_adaptive

    single, _ = render(BRIEF, width=SIZE, height=SIZE, spp=1)
    uniform, _ = render(BRIEF, width=SIZE, height=SIZE, spp=16)
    threshold = 0.05
    result = render_adaptive(loaded(), threshold, 4, SIZE, SIZE)
    mask = refine_mask(single, threshold)
    assert 0 < result.refined_pixels == mask.sum() < SIZE * SIZE
    assert np.abs(result.image[mask] - uniform[mask]).max() < 1e-6   # refined: the 4x4 mean
    assert np.array_equal(result.image[~mask], single[~mask].astype(np.float32))  # the rest: 1 ray
    # and the refined count is what the statistics line reports
    from whitted.render import render_file

    _, stats = render_file(BRIEF, size=f"{SIZE}x{SIZE}", adaptive=threshold, aa=4)
    assert stats.refined_pixels == result.refined_pixels
    assert f"refined {result.refined_pixels} of {SIZE * SIZE} pixels" in stats.line()
    assert stats.rays["camera"] == SIZE * SIZE + 16 * result.refined_pixels


def test_second_level_at_zero_is_uniform_2n_and_above_every_difference_is_off(llvm):
    from whitted.sampling.adaptive import render_adaptive

    one_level = render_adaptive(loaded(), 0.05, 2, SIZE, SIZE)
    off = render_adaptive(loaded(), 0.05, 2, SIZE, SIZE, recurse=float("inf"))
    # The same rays; their mean is summed on the device without a second level and in numpy with
    # one (float32 rounding, measured <= 6e-8).
    assert off.split_subcells == 0 and np.abs(off.image - one_level.image).max() < 1e-6
    # Every sub-cell split into 2 x 2: the 2n x 2n sub-cell centres, i.e. uniform 4 x 4.
    uniform, _ = render(BRIEF, width=SIZE, height=SIZE, spp=16)
    everywhere = render_adaptive(loaded(), 0.0, 2, SIZE, SIZE, recurse=0.0)
    assert everywhere.split_subcells == SIZE * SIZE * 4
    assert np.abs(everywhere.image - uniform).max() < 1e-6
    # In between: some sub-cells split, and the image moves toward uniform 4 x 4.
    some = render_adaptive(loaded(), 0.0, 2, SIZE, SIZE, recurse=0.3)
    assert 0 < some.split_subcells < SIZE * SIZE * 4
    assert np.abs(some.image - uniform).mean() < np.abs(one_level.image - uniform).mean()


def test_second_level_on_the_device_matches_the_scalar_numpy_path():
    """llvm splits sub-cells in Dr.Jit, scalar_rgb in numpy: the same rule, the same image."""
    import whitted
    from whitted import load_file
    from whitted.sampling.adaptive import render_adaptive

    side = 12
    results = {}
    for variant in ("scalar_rgb", "llvm_ad_rgb"):
        whitted.register(variant)
        scene = load_file(BRIEF, **{"width": side, "height": side})
        results[variant] = render_adaptive(scene, 0.05, 2, side, side, recurse=0.1)
    scalar, llvm = results["scalar_rgb"], results["llvm_ad_rgb"]
    assert 0 < llvm.split_subcells and (scalar.refined_pixels, scalar.split_subcells) == (llvm.refined_pixels, llvm.split_subcells)
    assert np.abs(scalar.image - llvm.image).max() < 1e-4  # the variants' float32 rounding


def test_refine_mask_marks_both_sides_of_an_edge():
    from whitted.sampling.adaptive import refine_mask

    image = np.zeros((5, 6, 3))
    image[:, 3:] = 0.5  # a vertical edge between columns 2 and 3
    mask = refine_mask(image, 0.1)
    assert mask[:, 2:4].all() and not mask[:, [0, 1, 4, 5]].any()
    assert not refine_mask(image, 0.9).any()  # sRGB(0.5) = 0.735 < 0.9
    assert refine_mask(image, 0.0).all()
    dark = np.zeros((1, 2, 3))
    dark[0, 1] = 0.01  # linear 0.01 is sRGB 0.0998: dark steps count as the eye sees them
    assert refine_mask(dark, 0.09).all() and not refine_mask(dark, 0.11).any()


def test_adaptive_is_refused_with_bad_arguments(tmp_path):
    from whitted.tools.cli import main

    out = tmp_path / "x.exr"
    for args in (["--adaptive", "-1"], ["--adaptive", "nan"], ["--adaptive", "0.1", "--spp", "4"],
                 ["--adaptive", "0.1", "--aa", "0"], ["--adaptive", "0.1", "--engine", "reference"],
                 ["--recurse", "0.3"], ["--adaptive", "0.1", "--recurse", "-1"]):
        assert main(["render", str(BRIEF), "--size", "8x8", "-o", str(out), *args]) == 2, args
        assert not out.exists()


# ---- min_weight --------------------------------------------------------------------------------

def _with_min_weight(tmp_path, value):
    text = BRIEF.read_text()
    marker = '<integrator type="whitted">'
    assert marker in text
    path = tmp_path / f"brief_min_weight_{value}.xml"
    path.write_text(text.replace(marker, f'{marker}\n        <float name="min_weight" value="{value}"/>'))
    return path


def test_min_weight_zero_is_off(llvm, tmp_path):
    import shutil

    shutil.copytree(SCENES / "textures", tmp_path / "textures")
    default, scene = render(BRIEF, width=SIZE, height=SIZE)
    zero, zero_scene = render(_with_min_weight(tmp_path, 0), width=SIZE, height=SIZE)
    assert np.array_equal(default, zero)
    assert scene.integrator().ray_counts() == zero_scene.integrator().ray_counts()


def test_high_min_weight_drops_rays_and_changes_the_image(llvm, tmp_path):
    import shutil

    shutil.copytree(SCENES / "textures", tmp_path / "textures")
    default, scene = render(BRIEF, width=SIZE, height=SIZE)
    cut, cut_scene = render(_with_min_weight(tmp_path, 0.3), width=SIZE, height=SIZE)
    full, dropped = scene.integrator().ray_counts(), cut_scene.integrator().ray_counts()
    assert full["camera"] == dropped["camera"]
    secondary = ("reflected", "refracted", "passthrough")
    assert sum(dropped[k] for k in secondary) < 0.9 * sum(full[k] for k in secondary), (full, dropped)
    assert np.abs(cut - default).max() > 0.05


# ---- The study ---------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def small_study(tmp_path_factory):
    from whitted.tools import study

    out = tmp_path_factory.mktemp("study")
    report = study.run_study(SCENES / "stages" / "08_refraction.xml", size="24x24", out=out, repeat=1,
                             variant="llvm_ad_rgb", check=True, check_side=16, physical_spp=16)
    return out, report


def test_study_writes_every_file_with_every_column(small_study):
    from whitted.tools import study

    out, report = small_study
    for name in ("study.json", "study.csv", "study.md", "study.png"):
        assert (out / name).stat().st_size > 0, name
    rows = json.loads((out / "study.json").read_text())["runs"]
    expected = sum(len(values) for values in study.SWEEPS.values()) + 1  # + the physical model's row
    assert len(rows) == expected
    required = ("knob", "value", "time_s", "compile_s", "rays", "flip", "de2000_mean", "de2000_p99", "rmse")
    for row in rows:
        assert all(key in row for key in required), row
        assert row["time_s"] > 0 and row["rays"] > 0
        if row["knob"] != "size":
            assert all(row[key] is not None and np.isfinite(row[key]) for key in study.METRICS), row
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
    from whitted.tools.study import pareto

    rows = [{"time_s": 1, "flip": 0.5}, {"time_s": 2, "flip": 0.6}, {"time_s": 3, "flip": 0.1},
            {"time_s": 0.5, "flip": 0.9}, {"time_s": 4, "flip": None}]
    assert [(r["time_s"], r["flip"]) for r in pareto(rows)] == [(0.5, 0.9), (1, 0.5), (3, 0.1)]


def test_study_has_the_physical_models_row_outside_the_pareto_front(small_study):
    from whitted.tools import study

    _, report = small_study
    physical = [row for row in report["runs"] if row["knob"] == "physical"]
    assert len(physical) == 1
    row = physical[0]
    assert row["value"] == 16 and row["rays"] == 24 * 24 * 16
    assert 0 < row["flip"] < 1 and row["de2000_mean"] > 0  # the models differ, measurably
    assert row not in study.pareto(report["runs"])


def test_adaptive_renders_with_the_integrator_named_on_the_command_line(llvm):
    """--integrator whitted:shadows=false with --adaptive: the shadowless integrator renders (it
    used to be the scene's own, shadows and all), and its rays are counted."""
    from whitted.render import render_file

    stage = SCENES / "stages" / "04_shadows.xml"
    uniform, _ = render_file(stage, size="24x24", spp=1, integrator="whitted:shadows=false")
    adaptive, stats = render_file(stage, size="24x24", adaptive=1.0, integrator="whitted:shadows=false")
    assert np.abs(adaptive - uniform).max() < 1e-6  # T >= 1: one ray per pixel, the same rays
    assert stats.rays["camera"] == 24 * 24 and stats.rays["shadow"] == 0
    shadowed, _ = render_file(stage, size="24x24", adaptive=1.0)
    assert np.abs(shadowed - uniform).max() > 0.05


def test_kernel_history_is_off_after_a_render_that_fails(llvm, monkeypatch):
    import drjit as dr
    import mitsuba as mi

    from whitted.render import render_file

    def failing(*args, **kwargs):
        raise RuntimeError("out of memory")

    monkeypatch.setattr(mi, "render", failing)
    with pytest.raises(Exception, match="rendering failed"):
        render_file(SCENES / "stages" / "02_diffuse.xml", size="8x8")
    assert not dr.flag(dr.JitFlag.KernelHistory)


def test_physical_row_leaves_the_light_as_it_was_even_when_interrupted(llvm, monkeypatch):
    import mitsuba as mi

    from whitted.tools import physical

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
    from whitted.tools import study

    report = study.run_study(SCENES / "stages" / "01_flat.xml", size="8x8", out=tmp_path, repeat=1,
                             variant="llvm_ad_rgb", check=False, show_progress=False)
    assert (tmp_path / "study.json").is_file()
    assert not [row for row in report["runs"] if row["knob"] == "physical"]
