"""Saving a render: ``stem.exr`` (linear, every channel under its name, what made it as header
attributes) and ``stem.png`` (sRGB, of the R, G and B channels; none where the image has none,
as an AOV render may not), both written whole before either is renamed into place
(`whitted.images.atomic`)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..errors import WhittedError
from .atomic import check_folder, write_whole
from .colour import srgb8
from .exr import RGB, default_channels, encode_exr
from .png import write_png

OUTPUT_SUFFIXES = (".exr", ".png")


def file_pair(path: str | os.PathLike) -> tuple[Path, Path]:
    """The (EXR, PNG) pair a render writes for ``path`` (ending in .exr or .png)."""
    path = Path(path)
    if path.suffix.lower() not in OUTPUT_SUFFIXES:
        raise WhittedError(f"{path}: output must end in .exr or .png (both are written)")
    return path.with_suffix(".exr"), path.with_suffix(".png")


def output_paths(path: str | os.PathLike) -> tuple[Path, Path]:
    """`file_pair`, its folder checked to exist and be writable: before any work starts."""
    pair = file_pair(path)
    check_folder(path, str(path))
    return pair


def save_render(
    path: str | os.PathLike, rgb: np.ndarray, metadata: dict[str, str] | None = None, channels=None, encode=None
) -> tuple[Path, Path | None]:
    """Write ``rgb`` (H, W, C, linear; ``channels`` the names of its C channels, default RGB or
    RGBA) as EXR, every channel, and PNG of its R, G and B beside ``path``; returns both paths
    (the PNG's None when the image has no R, G and B: none is written, and an old one of that
    name, which would belong to another image, is deleted when the EXR goes into place).

    Both come from the one float32 buffer: the PNG's 8-bit pixels are developed from it (by
    ``encode``, a function of a flat float32 array, where given: the device's curve,
    `whitted.render.develop`; else colour-science's), and the two files are encoded at once, each
    on its own thread (both encoders are C code)."""
    png_path: Path | None
    exr_path, png_path = file_pair(path)  # (the folder: checked by the caller, before its work)
    image = np.ascontiguousarray(rgb, dtype=np.float32)
    names = tuple(channels) if channels is not None else default_channels(image)
    if image.ndim != 3 or image.shape[2] != len(names):
        raise WhittedError(f"{path}: an image of shape {image.shape} cannot have the channels {', '.join(names)}")
    writers = {exr_path: lambda temp: encode_exr(temp, image, metadata, names)}
    if set(RGB) <= set(names):
        colour = image if names[:3] == RGB and len(names) == 3 else image[..., [names.index(c) for c in RGB]]
        pixels = srgb8(colour, encode)
        writers[png_path] = lambda temp: write_png(temp, pixels)
        old = []
    else:
        old, png_path = [png_path], None
    write_whole(writers, what=str(path), parallel=True, removed=old)
    return exr_path, png_path
