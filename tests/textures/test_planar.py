"""The brief's planar floor texture: its formula, checked pixel by pixel."""

from __future__ import annotations

import math

import numpy as np


def _quadrant_png(path):
    """A 2x2 PNG: top row red, green; bottom row blue, white."""
    from whitted.images.png import write_png

    pixels = np.array([[[255, 0, 0], [0, 255, 0]], [[0, 0, 255], [255, 255, 255]]], dtype=np.uint8)
    write_png(path, pixels)
    return path


def test_planar_mapping_follows_the_brief_formula(tmp_path, llvm):
    import drjit as dr
    import mitsuba as mi

    image = _quadrant_png(tmp_path / "quadrants.png")
    tex = mi.load_dict(
        {
            "type": "planar",
            "axes": "xz",
            "min": [-20.0, -60.0, 0.0],
            "max": [20.0, -20.0, 0.0],
            "image": {"type": "bitmap", "filename": str(image), "filter_type": "nearest"},
        }
    )
    points = [
        (-20.0, -15.0, -60.0),
        (20.0, -15.0, -20.0),
        (0.0, 3.0, -40.0),
        (-10.0, 0.0, -50.0),
        (10.0, 0.0, -30.0),
        (30.0, 0.0, -70.0),
    ]
    for x, y, z in points:
        st = tex.uv(mi.Point3f(x, y, z))
        assert math.isclose(st.x[0], (x + 20.0) / 40.0, abs_tol=1e-6)
        assert math.isclose(st.y[0], (z + 60.0) / 40.0, abs_tol=1e-6)
    # t = 0 is the image's bottom row, as the brief's OpenGL texture coordinates.
    si = dr.zeros(mi.SurfaceInteraction3f)
    expected = {
        (-10.0, -50.0): [0, 0, 1],
        (10.0, -50.0): [1, 1, 1],
        (-10.0, -30.0): [1, 0, 0],
        (10.0, -30.0): [0, 1, 0],
        (10.0 + 40.0, -50.0 - 40.0): [1, 1, 1],
    }  # repeats outside [0, 1]
    for (x, z), colour in expected.items():
        si.p = mi.Point3f(x, -15.0, z)
        assert np.allclose(np.array(tex.eval(si)).ravel(), colour, atol=1e-6), (x, z)
