"""Texture files as Mitsuba's ``bitmap`` reads them: 8- and 16-bit files (PNG, JPEG) sRGB-decoded
unless ``raw``, grey broadcast, alpha dropped; EXR as it is. The reference engine's textures."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..errors import WhittedError
from .colour import srgb_to_linear
from .exr import read_exr
from .png import read_png

TEXTURE_SUFFIXES = (".png", ".jpg", ".jpeg", ".exr")


def read_texture(path: str | os.PathLike, raw: bool = False) -> np.ndarray:
    """An image file as linear float64 RGB (H, W, 3), the way Mitsuba's `bitmap` reads it:
    8- and 16-bit files (PNG, JPEG) are sRGB-decoded unless ``raw``, grey is broadcast, alpha
    dropped; EXR is already linear."""
    path = Path(path)
    if path.is_dir():
        raise WhittedError(f"{path}: is a folder, not a texture file")
    if not path.is_file():
        raise WhittedError(f"{path}: texture file not found")
    suffix = path.suffix.lower()
    if suffix == ".exr":
        return read_exr(path).astype(np.float64)
    if suffix not in TEXTURE_SUFFIXES:
        raise WhittedError(f"{path}: unsupported texture format '{suffix}' (use .png, .jpg or .exr)")
    pixels = read_png(path)
    colour = pixels[..., :3] if pixels.shape[2] >= 3 else np.repeat(pixels[..., :1], 3, axis=2)
    return decoding_table(pixels.dtype, raw)[colour]


_TABLES: dict = {}


def decoding_table(dtype, raw: bool = False) -> np.ndarray:
    """Linear float64 value of every stored 8- or 16-bit value (sRGB-decoded unless ``raw``):
    a table, so that a texture is decoded by one lookup per texel."""
    key = (np.dtype(dtype).itemsize, raw)
    if key not in _TABLES:
        levels = np.arange(2 ** (8 * key[0]), dtype=np.float64) / (2 ** (8 * key[0]) - 1)
        _TABLES[key] = levels if raw else srgb_to_linear(levels)
    return _TABLES[key]
