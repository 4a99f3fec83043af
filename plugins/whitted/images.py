"""Image files for both engines: linear float32 EXR, 8-bit sRGB PNG, textures of any common kind.

Libraries do the work: OpenEXR for EXR, Pillow for PNG and JPEG (reading every PNG kind: 8 and 16
bits, grey, palette, alpha; writing PNG with its sRGB chunk), colour-science for the sRGB curve
(IEC 61966-2-1). Neither Mitsuba nor Dr.Jit is imported: the reference tracer reads its textures
and writes its renders here too.

- `save_render(path, rgb, metadata)` writes ``stem.exr`` (linear, with ``metadata`` as header
  attributes) and ``stem.png`` (sRGB) for ``path`` ending in .exr or .png, both written whole
  before either is renamed into place (`whitted.files`).
- `read_exr`, `read_png` and `read_texture` read images back; `read_texture` decodes a texture
  the way Mitsuba's ``bitmap`` does (8- and 16-bit sRGB to linear unless ``raw``, EXR as it is).
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np

from .errors import WhittedError
from .files import check_folder, write_whole

OUTPUT_SUFFIXES = (".exr", ".png")
TEXTURE_SUFFIXES = (".png", ".jpg", ".jpeg", ".exr")


# ---- sRGB transfer curve (colour-science) ------------------------------------------------------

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
    clamped = np.clip(np.nan_to_num(np.asarray(linear, dtype=np.float64), nan=0.0, posinf=1.0,
                                    neginf=0.0), 0.0, 1.0)
    return np.asarray(colour_science().models.eotf_inverse_sRGB(clamped), dtype=np.float64)


def to_png_bytes(linear_rgb: np.ndarray) -> np.ndarray:
    """Linear RGB (H, W, 3) -> 8-bit sRGB (H, W, 3) uint8, NaN shown as 0."""
    return np.round(linear_to_srgb(linear_rgb) * 255.0).astype(np.uint8)


# ---- PNG and JPEG (Pillow) ---------------------------------------------------------------------

PNG_LEVEL = 1  # zlib's fastest: a render's PNG is a preview, its EXR the data


def write_png(path: str | os.PathLike, pixels: np.ndarray, level: int = PNG_LEVEL) -> None:
    """Write an (H, W, 3) or (H, W, 4) uint8 array as a PNG file marked sRGB."""
    from PIL import Image, PngImagePlugin

    info = PngImagePlugin.PngInfo()
    info.add(b"sRGB", b"\x00")  # rendering intent: perceptual
    Image.fromarray(np.ascontiguousarray(pixels, dtype=np.uint8)).save(path, format="PNG", pnginfo=info,
                                                                       compress_level=level)


def read_png(path: str | os.PathLike) -> np.ndarray:
    """Read a PNG or JPEG file into an (H, W, C) array of its stored values (C = 1, 2, 3 or 4):
    uint8 for 8-bit files (palette files expanded to RGB or RGBA), uint16 for 16-bit ones."""
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as image:
            image.load()
            if image.width == 0 or image.height == 0:
                raise WhittedError(f"{path}: image has zero size")
            if image.mode == "P":
                image = image.convert("RGBA" if "transparency" in image.info else "RGB")
            elif image.mode == "1":
                image = image.convert("L")
            elif image.mode == "CMYK":
                image = image.convert("RGB")
            if image.mode.startswith("I;16"):
                pixels = np.asarray(image, dtype=np.uint16)
            elif image.mode in ("L", "LA", "RGB", "RGBA"):
                pixels = np.asarray(image, dtype=np.uint8)
            else:
                raise WhittedError(f"{path}: unsupported image mode '{image.mode}' (use 8- or 16-bit "
                                   f"grey, RGB, RGBA or palette)")
    except WhittedError:
        raise
    except FileNotFoundError:
        raise WhittedError(f"{path}: file not found") from None
    except (UnidentifiedImageError, OSError, ValueError, SyntaxError) as exc:
        raise WhittedError(f"{path}: corrupt or unreadable image file ({exc})") from None
    return pixels.reshape(pixels.shape[0], pixels.shape[1], -1)


# ---- EXR (OpenEXR) -----------------------------------------------------------------------------

def encode_exr(path: str | os.PathLike, rgb: np.ndarray, metadata: dict[str, str] | None = None) -> None:
    """Write linear RGB (H, W, 3) as a float32 EXR file (ZIP, lossless), ``metadata`` as string
    header attributes. The encoder may compress its blocks on every core the process may use
    (at 1200x1200 on 2 cores it is 0.25 to 0.3 s either way: ZIP is most of a render's file time;
    uncompressed would be 0.03 s and twice the size)."""
    import OpenEXR

    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    if OpenEXR.global_thread_count() < cores:
        OpenEXR.set_global_thread_count(cores)
    pixels = np.ascontiguousarray(rgb, dtype=np.float32)
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    header.update({key: str(value) for key, value in (metadata or {}).items()})
    with OpenEXR.File(header, {"RGB": pixels}) as exr:
        exr.write(str(path))


def read_exr_header(path: str | os.PathLike) -> dict:
    """The header attributes of an EXR file."""
    import OpenEXR

    with OpenEXR.File(str(path), header_only=True) as exr:
        return dict(exr.header())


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


# ---- Textures, as Mitsuba's bitmap sees them ---------------------------------------------------

def read_texture(path: str | os.PathLike, raw: bool = False) -> np.ndarray:
    """An image file as linear float64 RGB (H, W, 3), the way Mitsuba's `bitmap` reads it:
    8- and 16-bit files (PNG, JPEG) are sRGB-decoded unless ``raw``, grey is broadcast, alpha
    dropped; EXR is already linear."""
    path = Path(path)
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


# ---- Writing a render --------------------------------------------------------------------------

def output_paths(path: str | os.PathLike) -> tuple[Path, Path]:
    """The (EXR, PNG) pair a render writes for ``path``; checks the suffix and the folder."""
    path = Path(path)
    if path.suffix.lower() not in OUTPUT_SUFFIXES:
        raise WhittedError(f"{path}: output must end in .exr or .png (both are written)")
    check_folder(path, str(path))
    return path.with_suffix(".exr"), path.with_suffix(".png")


def save_render(path: str | os.PathLike, rgb: np.ndarray,
                metadata: dict[str, str] | None = None) -> tuple[Path, Path]:
    """Write ``rgb`` (H, W, 3, linear) as EXR and PNG beside ``path``; returns both paths.

    Both come from the one float32 buffer: the PNG's 8-bit pixels are developed from it
    (`whitted.develop`), and the two files are encoded at once, each on its own thread (both
    encoders are C code)."""
    from .develop import srgb8

    exr_path, png_path = output_paths(path)
    rgb = np.ascontiguousarray(rgb, dtype=np.float32)
    pixels = srgb8(rgb)
    write_whole({exr_path: lambda temp: encode_exr(temp, rgb, metadata),
                 png_path: lambda temp: write_png(temp, pixels)}, what=str(path), parallel=True)
    return exr_path, png_path
