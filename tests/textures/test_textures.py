"""The brief's textures: checker3d's (int(y) + int(z)) % 2, its scale and axes, spheremap's asin mapping."""

from __future__ import annotations

import math

import numpy as np
import pytest


@pytest.mark.parametrize(
    "rounding, y, z, odd",
    [
        ("trunc", 0.5, 0.5, False),
        ("floor", 0.5, 0.5, False),
        ("trunc", -0.5, 0.5, False),
        ("floor", -0.5, 0.5, True),  # the doubled cell at 0 (trunc)
        ("trunc", -1.5, 0.2, True),
        ("floor", -1.5, 0.2, False),
        ("trunc", -0.5, -0.5, False),
        ("floor", -0.5, -0.5, False),
        ("trunc", -2.5, -1.5, True),
        ("floor", -2.5, -1.5, True),
        ("trunc", 1.2, 2.7, True),
        ("floor", 1.2, 2.7, True),
        ("trunc", 3.0, 0.0, True),
        ("floor", 3.0, 0.0, True),  # on an integer boundary
        ("trunc", -3.0, 0.0, True),
        ("floor", -3.0, -1e-4, False),
    ],
)
def test_checker3d_matches_the_brief_cpp(rounding, y, z, odd, llvm):
    import drjit as dr
    import mitsuba as mi

    tex = mi.load_dict({"type": "checker3d", "rounding": rounding})
    si = dr.zeros(mi.SurfaceInteraction3f)
    si.p = mi.Point3f(7.0, y, z)
    colour = np.array(tex.eval(si)).ravel()
    # The brief: ((int(y) + int(z)) % 2 == 0) ? black : (0.8, 0, 0.8); C's int() truncates.
    cpp = (int(y) + int(z)) % 2 != 0 if rounding == "trunc" else (math.floor(y) + math.floor(z)) % 2 != 0
    assert cpp == odd
    assert np.allclose(colour, [0.8, 0.0, 0.8] if odd else [0.0, 0.0, 0.0])


def test_checker3d_scale_and_axes(llvm):
    import drjit as dr
    import mitsuba as mi

    tex = mi.load_dict({"type": "checker3d", "axes": "xz", "scale": 2.0, "color0": [1, 1, 1], "rounding": "floor"})
    si = dr.zeros(mi.SurfaceInteraction3f)
    si.p = mi.Point3f(3.0, 100.0, 1.0)  # floor(1.5) + floor(0.5) = 1: odd
    assert np.allclose(np.array(tex.eval(si)).ravel(), [0.8, 0.0, 0.8])
    si.p = mi.Point3f(4.5, -100.0, 1.0)  # floor(2.25) + floor(0.5) = 2: even, y ignored
    assert np.allclose(np.array(tex.eval(si)).ravel(), [1.0, 1.0, 1.0])


@pytest.mark.parametrize(
    "n, st",
    [
        ((0.0, 1.0, 0.0), (0.5, 1.0)),  # north pole
        ((0.0, -1.0, 0.0), (0.5, 0.0)),  # south pole
        ((0.0, 0.0, 1.0), (0.5, 0.5)),  # equator, facing the camera
        ((1.0, 0.0, 0.0), (1.0, 0.5)),  # |n.x| = 1 exactly
        ((-1.0, 0.0, 0.0), (0.0, 0.5)),
        ((1.0 + 1e-6, 0.0, 0.0), (1.0, 0.5)),  # a rounding error past 1: clamped, not NaN
        ((0.5, 0.5, math.sqrt(0.5)), (math.asin(0.5) / math.pi + 0.5, math.asin(0.5) / math.pi + 0.5)),
    ],
)
def test_spheremap_uv_is_the_brief_asin_formula_and_finite(n, st, llvm):
    from whitted.plugin.classes import plugin_class

    import mitsuba as mi

    uv = plugin_class("spheremap").uv(mi.Vector3f(*n))
    assert math.isfinite(uv.x[0]) and math.isfinite(uv.y[0])
    assert uv.x[0] == pytest.approx(st[0], abs=1e-6) and uv.y[0] == pytest.approx(st[1], abs=1e-6)
