"""Image files for both engines: linear float32 EXR, 8-bit sRGB PNG, written so no partial file is left.

Pure numpy + OpenEXR + the standard library (zlib for PNG): the reference tracer uses it too, so it
must not import mitsuba or drjit.

- `save_render(path, rgb)` writes ``stem.exr`` (linear) and ``stem.png`` (sRGB) for ``path`` ending in
  .exr or .png. Each is written under a temporary name in the same folder and renamed into place,
  so an interrupted write leaves the old files (or none) untouched.
- `read_exr`, `read_png` and `read_texture` read images back (PNG: 8-bit, non-interlaced, any
  colour type but palette; enough for textures made by scripts/make_textures.py and most others).
"""

from __future__ import annotations

import os
import struct
import tempfile
import zlib
from pathlib import Path

import numpy as np

from .errors import WhittedError

OUTPUT_SUFFIXES = (".exr", ".png")


# ---- sRGB transfer curve (IEC 61966-2-1) -------------------------------------------------------

def srgb_to_linear(encoded: np.ndarray) -> np.ndarray:
    """Decode sRGB values in [0, 1] to linear."""
    c = np.asarray(encoded, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(linear: np.ndarray) -> np.ndarray:
    """Encode linear values to sRGB, clamped to [0, 1] first."""
    c = np.clip(np.asarray(linear, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1.0 / 2.4) - 0.055)


def to_png_bytes(linear_rgb: np.ndarray) -> np.ndarray:
    """Linear RGB (H, W, 3) -> 8-bit sRGB, NaN shown as 0."""
    rgb = np.nan_to_num(np.asarray(linear_rgb, dtype=np.float64), nan=0.0, posinf=1.0, neginf=0.0)
    return np.round(linear_to_srgb(rgb) * 255.0).astype(np.uint8)


# ---- PNG ---------------------------------------------------------------------------------------

def _png_chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def encode_png(pixels: np.ndarray) -> bytes:
    """Encode an (H, W, 3) or (H, W, 4) uint8 array as a PNG file's bytes."""
    pixels = np.ascontiguousarray(pixels, dtype=np.uint8)
    height, width, channels = pixels.shape
    colour_type = {3: 2, 4: 6}[channels]
    rows = np.concatenate([np.zeros((height, 1), np.uint8), pixels.reshape(height, -1)], axis=1)
    header = struct.pack(">IIBBBBB", width, height, 8, colour_type, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + _png_chunk(b"IHDR", header)
            + _png_chunk(b"IDAT", zlib.compress(rows.tobytes(), 6)) + _png_chunk(b"IEND", b""))


def _unfilter(raw: bytes, height: int, stride: int, bpp: int) -> np.ndarray:
    out = np.zeros((height, stride), dtype=np.uint8)
    prev = np.zeros(stride, dtype=np.int32)
    pos = 0
    for y in range(height):
        kind = raw[pos]
        line = np.frombuffer(raw, np.uint8, stride, pos + 1).astype(np.int32)
        pos += stride + 1
        if kind == 0:
            cur = line
        elif kind == 2:
            cur = (line + prev) & 0xFF
        else:  # Sub, Average and Paeth depend on the bytes just decoded: go byte by byte.
            cur = np.zeros(stride, dtype=np.int32)
            for i in range(stride):
                left = cur[i - bpp] if i >= bpp else 0
                up = prev[i]
                if kind == 1:
                    pred = left
                elif kind == 3:
                    pred = (left + up) >> 1
                elif kind == 4:
                    up_left = prev[i - bpp] if i >= bpp else 0
                    p = left + up - up_left
                    pa, pb, pc = abs(p - left), abs(p - up), abs(p - up_left)
                    pred = left if pa <= pb and pa <= pc else (up if pb <= pc else up_left)
                else:
                    raise ValueError(f"unknown PNG filter type {kind}")
                cur[i] = (line[i] + pred) & 0xFF
        out[y] = cur
        prev = cur
    return out


def read_png(path: str | os.PathLike) -> np.ndarray:
    """Read an 8-bit PNG into an (H, W, C) uint8 array (C = 1, 2, 3 or 4)."""
    data = Path(path).read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise WhittedError(f"{path}: not a PNG file")
    pos, idat, header = 8, [], None
    try:
        while pos < len(data):
            (length,) = struct.unpack(">I", data[pos:pos + 4])
            kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
            pos += 12 + length
            if kind == b"IHDR":
                header = struct.unpack(">IIBBBBB", body)
            elif kind == b"IDAT":
                idat.append(body)
            elif kind == b"IEND":
                break
        width, height, depth, colour_type, _, _, interlace = header
        channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(colour_type)
        if depth != 8 or channels is None or interlace:
            raise WhittedError(f"{path}: only 8-bit, non-interlaced, non-palette PNG files are supported")
        if width == 0 or height == 0:
            raise WhittedError(f"{path}: image has zero size")
        raw = zlib.decompress(b"".join(idat))
        pixels = _unfilter(raw, height, width * channels, channels)
    except WhittedError:
        raise
    except Exception as exc:  # truncated or corrupt data: one clear line, not a traceback
        raise WhittedError(f"{path}: corrupt PNG file ({exc})") from None
    return pixels.reshape(height, width, channels)


# ---- EXR ---------------------------------------------------------------------------------------

def encode_exr(path: str | os.PathLike, rgb: np.ndarray) -> None:
    import OpenEXR

    pixels = np.ascontiguousarray(rgb, dtype=np.float32)
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    with OpenEXR.File(header, {"RGB": pixels}) as exr:
        exr.write(str(path))


def read_exr(path: str | os.PathLike) -> np.ndarray:
    """Read the RGB channels of an EXR file as an (H, W, 3) float32 array."""
    import OpenEXR

    try:
        with OpenEXR.File(str(path)) as exr:
            channels = exr.channels()
            if "RGB" in channels:
                pixels = channels["RGB"].pixels
            elif "RGBA" in channels:
                pixels = channels["RGBA"].pixels[..., :3]
            else:
                raise WhittedError(f"{path}: EXR file has no RGB channels")
    except WhittedError:
        raise
    except Exception as exc:
        raise WhittedError(f"{path}: not a readable EXR file ({exc})") from None
    return np.asarray(pixels, dtype=np.float32)


def read_texture(path: str | os.PathLike) -> np.ndarray:
    """An image file as linear float64 RGB (H, W, 3), the way Mitsuba's `bitmap` sees it by default.

    8-bit PNG is sRGB-decoded (grey is broadcast, alpha dropped); EXR is already linear.
    """
    path = Path(path)
    if not path.is_file():
        raise WhittedError(f"{path}: texture file not found")
    suffix = path.suffix.lower()
    if suffix == ".exr":
        return read_exr(path).astype(np.float64)
    if suffix == ".png":
        pixels = read_png(path)
        colour = pixels[..., :3] if pixels.shape[2] >= 3 else np.repeat(pixels[..., :1], 3, axis=2)
        return srgb_to_linear(colour / 255.0)
    raise WhittedError(f"{path}: unsupported texture format '{suffix}' (use .png or .exr)")


# ---- Writing a render --------------------------------------------------------------------------

def output_paths(path: str | os.PathLike) -> tuple[Path, Path]:
    """The (EXR, PNG) pair a render writes for ``path``; checks the suffix and the folder."""
    path = Path(path)
    if path.suffix.lower() not in OUTPUT_SUFFIXES:
        raise WhittedError(f"{path}: output must end in .exr or .png (both are written)")
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise WhittedError(f"{path}: output folder '{folder}' does not exist")
    try:  # a real probe: permission bits alone say nothing for root or read-only file systems
        tempfile.TemporaryFile(dir=folder).close()
    except OSError:
        raise WhittedError(f"{path}: output folder '{folder}' is not writable") from None
    return path.with_suffix(".exr"), path.with_suffix(".png")


def save_render(path: str | os.PathLike, rgb: np.ndarray) -> tuple[Path, Path]:
    """Write ``rgb`` (H, W, 3, linear) as EXR and PNG beside ``path``; returns both paths.

    Both files are written completely under temporary names first, then renamed into place.
    """
    exr_path, png_path = output_paths(path)
    temps = []
    try:
        for final in (exr_path, png_path):
            fd, temp = tempfile.mkstemp(prefix=f".{final.stem}.", suffix=final.suffix, dir=final.parent)
            os.close(fd)
            temps.append(temp)
        encode_exr(temps[0], rgb)
        Path(temps[1]).write_bytes(encode_png(to_png_bytes(rgb)))
        umask = os.umask(0)
        os.umask(umask)
        for temp in temps:  # mkstemp makes files private (0600); give them the usual mode
            os.chmod(temp, 0o666 & ~umask)
        os.replace(temps[0], exr_path)
        os.replace(temps[1], png_path)
        temps = []
    except OSError as exc:
        raise WhittedError(f"{path}: cannot write the output ({exc.strerror or exc})") from None
    finally:
        for temp in temps:
            Path(temp).unlink(missing_ok=True)
    return exr_path, png_path
