"""Developing a render's PNG on the device: the 8-bit sRGB pixels from the EXR's float32 buffer.

When the Mitsuba engine made the image in a JIT variant, Dr.Jit is loaded: the curve is its
``linear_to_srgb`` (`whitted.sampling.seen`), float32 and multithreaded, slice by slice
(`whitted.images.colour.srgb8`); the reference engine's, which must not load Dr.Jit, is
colour-science's. The same curve either way, NaN shown as 0.
"""

from __future__ import annotations

import drjit as dr
import mitsuba as mi
import numpy as np

from ..sampling.seen import device_srgb


def device_encoder():
    """An ``encode`` for `whitted.images.save.save_render`: Dr.Jit's curve in a JIT variant,
    else None (colour-science's)."""
    if mi.variant() is None or not dr.is_jit_v(mi.Float):
        return None

    def encode(values: np.ndarray) -> np.ndarray:
        x = mi.Float(values)
        return np.array(mi.UInt32(dr.round(device_srgb(dr.select(dr.isnan(x), 0.0, x)) * 255.0))).astype(np.uint8)

    return encode
