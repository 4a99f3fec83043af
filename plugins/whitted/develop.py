"""Developing a render for its files: the 8-bit sRGB pixels of the PNG, from the EXR's buffer.

When the Mitsuba engine made the image, Dr.Jit is loaded: the curve is its ``linear_to_srgb``,
float32 and multithreaded, in slices of `SLICE` values so that a 67-megapixel film never needs
a second full-size float copy. Otherwise (the reference engine, which must not load Dr.Jit) it
is colour-science's, in the same slices (`whitted.images.to_png_bytes`). The same curve either
way, NaN shown as 0.
"""

from __future__ import annotations

import sys

import numpy as np

SLICE = 1 << 24  # values developed at a time


def srgb8(linear: np.ndarray) -> np.ndarray:
    """Linear RGB (H, W, 3) float32 -> 8-bit sRGB (H, W, 3) uint8, rounded, clamped to [0, 1]."""
    flat = np.ascontiguousarray(linear, dtype=np.float32).reshape(-1)
    out = np.empty(flat.shape, dtype=np.uint8)
    encode = _on_the_device() or _with_colour_science
    for start in range(0, flat.size, SLICE):
        stop = min(flat.size, start + SLICE)
        out[start:stop] = encode(flat[start:stop])
    return out.reshape(np.shape(linear))


def _with_colour_science(values: np.ndarray) -> np.ndarray:
    from .images import to_png_bytes

    return to_png_bytes(values)


def _on_the_device():
    """Dr.Jit's curve, where the Mitsuba engine already loaded it in a JIT variant (else None)."""
    if "drjit" not in sys.modules or "mitsuba" not in sys.modules:
        return None
    import drjit as dr
    import mitsuba as mi

    if mi.variant() is None or not dr.is_jit_v(mi.Float):
        return None

    def encode(values: np.ndarray) -> np.ndarray:
        x = mi.Float(values)
        x = dr.select(dr.isnan(x), 0.0, x)
        return np.array(mi.UInt32(dr.round(dr.linear_to_srgb(x) * 255.0))).astype(np.uint8)

    return encode
