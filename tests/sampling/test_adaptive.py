"""Adaptive supersampling: uniform at threshold 0, one sample above every difference, refined only where neighbours differ, and its second level."""

from __future__ import annotations

import numpy as np

from conftest import SCENES, render

BRIEF = SCENES / "brief.xml"


SIZE = 48


def loaded(path=BRIEF, **overrides):
    import whitted
    from whitted import load_file

    whitted.register("llvm_ad_rgb")
    return load_file(path, **{"width": SIZE, "height": SIZE, **overrides})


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
        assert np.array_equal(result.image, single.astype(np.float32)), (
            f"T={threshold}: max diff {np.abs(result.image - single).max()}"
        )


def test_adaptive_refines_only_where_neighbours_differ(llvm):
    from whitted.sampling.adaptive import refine_mask, render_adaptive

    single, _ = render(BRIEF, width=SIZE, height=SIZE, spp=1)
    uniform, _ = render(BRIEF, width=SIZE, height=SIZE, spp=16)
    threshold = 0.05
    result = render_adaptive(loaded(), threshold, 4, SIZE, SIZE)
    mask = refine_mask(single, threshold)
    assert 0 < result.refined_pixels == mask.sum() < SIZE * SIZE
    assert np.abs(result.image[mask] - uniform[mask]).max() < 1e-6  # refined: the 4x4 mean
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
    assert 0 < llvm.split_subcells and (scalar.refined_pixels, scalar.split_subcells) == (
        llvm.refined_pixels,
        llvm.split_subcells,
    )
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
    for args in (
        ["--adaptive", "-1"],
        ["--adaptive", "nan"],
        ["--adaptive", "0.1", "--spp", "4"],
        ["--adaptive", "0.1", "--aa", "0"],
        ["--adaptive", "0.1", "--engine", "reference"],
        ["--recurse", "0.3"],
        ["--adaptive", "0.1", "--recurse", "-1"],
    ):
        assert main(["render", str(BRIEF), "--size", "8x8", "-o", str(out), *args]) == 2, args
        assert not out.exists()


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
