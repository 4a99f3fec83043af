"""The brief's 2 x 2 supersampling at the quarter-cell centres."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import SCENES, render, save_failure


def test_aa_2_equals_a_double_resolution_render_averaged_in_2x2_blocks(llvm):
    scene = SCENES / "brief.xml"
    supersampled, _ = render(scene, width=32, height=32, spp=4)
    fine, _ = render(scene, width=64, height=64, spp=1)
    blocks = fine.reshape(32, 2, 32, 2, 3).mean(axis=(1, 3))
    difference = np.abs(supersampled - blocks).max()
    if difference > 1e-5:
        folder = save_failure("aa2", aa2=supersampled, blocks=blocks)
        pytest.fail(f"--aa 2 differs from 2x2 blocks by {difference:.2e}; images in {folder}")
