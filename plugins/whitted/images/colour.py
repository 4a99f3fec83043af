"""The one sRGB curve of the numpy side (IEC 61966-2-1, colour-science's), and 8-bit pixels of it.

Neither Mitsuba nor Dr.Jit: the reference engine, the comparisons and the files use it. On the
device the same curve is Dr.Jit's (`whitted.sampling.seen`); a render's PNG may be developed
there (`srgb8` takes its ``encode``: `whitted.render.develop`).
"""

from __future__ import annotations

import warnings

import numpy as np

SLICE = 1 << 24  # values developed at a time: a 67-megapixel film never needs a second float copy


def colour_science():
    """The colour-science package, imported without its warnings about optional packages."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import colour
    return colour


def srgb_to_linear(encoded: np.ndarray) -> np.ndarray:
    """Decode sRGB values in [0, 1] to linear (float64)."""
    return np.asarray(colour_science().models.eotf_sRGB(np.asarray(encoded, dtype=np.float64)), dtype=np.float64)


def linear_to_srgb(linear: np.ndarray) -> np.ndarray:
    """Encode linear values to sRGB, clamped to [0, 1] first (NaN shown as 0)."""
    clamped = np.clip(np.nan_to_num(np.asarray(linear, dtype=np.float64), nan=0.0, posinf=1.0, neginf=0.0), 0.0, 1.0)
    return np.asarray(colour_science().models.eotf_inverse_sRGB(clamped), dtype=np.float64)


def to_srgb8(linear: np.ndarray) -> np.ndarray:
    """Linear values -> 8-bit sRGB uint8, rounded, clamped to [0, 1], NaN shown as 0."""
    return np.round(linear_to_srgb(linear) * 255.0).astype(np.uint8)


def srgb8(linear: np.ndarray, encode=None) -> np.ndarray:
    """Linear RGB (H, W, 3) float32 -> 8-bit sRGB (H, W, 3) uint8, in slices of `SLICE` values,
    each by ``encode`` (a function of a flat float32 array; default `to_srgb8`)."""
    flat = np.ascontiguousarray(linear, dtype=np.float32).reshape(-1)
    out = np.empty(flat.shape, dtype=np.uint8)
    encode = encode or to_srgb8
    for start in range(0, flat.size, SLICE):
        stop = min(flat.size, start + SLICE)
        out[start:stop] = encode(flat[start:stop])
    return out.reshape(np.shape(linear))
