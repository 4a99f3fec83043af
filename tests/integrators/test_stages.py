"""Every feature stage renders finite and not constant, and the scalar and llvm variants agree on it."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import SCENES, render, save_failure

STAGES = sorted((SCENES / "stages").glob("*.xml"))


@pytest.mark.parametrize("stage", STAGES, ids=[s.stem for s in STAGES])
def test_every_stage_renders_finite_and_not_constant(stage, llvm):
    image, _ = render(stage, width=32, height=32)
    assert np.isfinite(image).all()
    assert image.std() > 0.01, "the stage renders a flat image"
    assert image.max() > 0.1


@pytest.mark.parametrize("stage", ["04_shadows", "07_mirror_sphere", "13_tinted_shadows"])
def test_scalar_and_llvm_variants_agree(stage, llvm):
    # Both run the same float32 maths; LLVM fuses multiply-adds and vectorises, scalar does not,
    # so results differ in the last bits. Within 1e-4 everywhere, except where a mirror or glass
    # magnifies that difference onto a texture edge: there a pixel may differ by up to 1e-3.
    scene = SCENES / "stages" / f"{stage}.xml"
    fast, _ = render(scene, "llvm_ad_rgb", width=24, height=24)
    slow, _ = render(scene, "scalar_rgb", width=24, height=24)
    import whitted

    whitted.register("llvm_ad_rgb")
    difference = np.abs(fast - slow).max(axis=-1)
    magnified = (difference > 1e-4).mean()
    if difference.max() > 1e-3 or magnified > 0.01 or (stage == "04_shadows" and difference.max() > 1e-4):
        folder = save_failure(f"scalar_vs_llvm_{stage}", llvm=fast, scalar=slow, difference=difference[..., None])
        pytest.fail(
            f"scalar_rgb and llvm_ad_rgb differ by up to {difference.max():.2e} "
            f"({magnified:.1%} of pixels over 1e-4); images in {folder}"
        )
