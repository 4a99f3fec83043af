"""What a viewer sees: sRGB-encoded values clamped to [0, 1], on the device where there is one.

The curve is Dr.Jit's ``linear_to_srgb`` in the JIT variants (float32, fast), colour-science's
otherwise (`whitted.images.colour`: the same curve). Adaptive supersampling and Whitted's
corners compare colours as seen; a render's PNG is developed with the same device curve
(`whitted.render.develop`).
"""

from __future__ import annotations

import drjit as dr
import mitsuba as mi
import numpy as np

from ..images.colour import linear_to_srgb


def device_srgb(values):
    """Dr.Jit's sRGB curve of a Dr.Jit array (NaN stays NaN)."""
    return dr.linear_to_srgb(values)


def seen(linear: np.ndarray) -> np.ndarray:
    """sRGB-encoded values clamped to [0, 1]: what a viewer sees. Dr.Jit's curve in the JIT
    variants (on the device, float32, fast), colour-science's otherwise (the same curve; NaN
    shown as 0)."""
    if dr.is_jit_v(mi.Float):  # (NaN stays NaN: it never counts as a difference)
        return np.array(device_srgb(mi.TensorXf(np.asarray(linear, dtype=np.float32))), dtype=np.float32)
    return linear_to_srgb(linear).astype(np.float32)
