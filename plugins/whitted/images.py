"""Image files for both engines: linear float32 EXR, 8-bit sRGB PNG, textures of any common kind.

Libraries do the work: OpenEXR for EXR, Pillow for PNG and JPEG (reading every PNG kind: 8 and 16
bits, grey, palette, alpha; writing PNG with its sRGB chunk), colour-science for the sRGB curve
(IEC 61966-2-1). Neither Mitsuba nor Dr.Jit is imported: the reference tracer reads its textures
and writes its renders here too.

- `save_render(path, image, metadata, channels)` writes ``stem.exr`` (linear, every channel
  under its name, ``metadata`` as header attributes) and ``stem.png`` (sRGB, of the R, G and B
  channels; none when the image has none, as an AOV render may not) for ``path`` ending in .exr
  or .png, both written whole before either is renamed into place (`whitted.files`).
- `read_exr`, `read_png` and `read_texture` read images back; `read_texture` decodes a texture
  the way Mitsuba's ``bitmap`` does (8- and 16-bit sRGB to linear unless ``raw``, EXR as it is).
"""

from __future__ import annotations

import os
import sys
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

RGB = ("R", "G", "B")


def default_channels(image: np.ndarray) -> tuple[str, ...]:
    """The names of an image's channels when none are given: RGB, or RGBA."""
    count = np.shape(image)[-1] if np.ndim(image) == 3 else 0
    if count not in (3, 4):
        raise WhittedError(f"an image of shape {np.shape(image)} needs its channels named "
                           f"(only 3, RGB, or 4, RGBA, are named by default)")
    return ("R", "G", "B", "A")[:count]


def exr_channels(pixels: np.ndarray, channels) -> dict:
    """OpenEXR's channel dict of an (H, W, C) float32 image: RGB or RGBA in one packed array
    (no copy), any other set one plane a channel, under its own name."""
    channels = tuple(channels)
    if channels in (RGB, RGB + ("A",)):
        return {"".join(channels): pixels}
    if len(set(channels)) != len(channels):
        raise WhittedError(f"an image's channels must have different names, got {', '.join(channels)}")
    return {name: np.ascontiguousarray(pixels[..., k]) for k, name in enumerate(channels)}


def encode_exr(path: str | os.PathLike, rgb: np.ndarray, metadata: dict[str, str] | None = None,
               channels=None) -> None:
    """Write a linear image (H, W, C) as a float32 EXR file (ZIP, lossless), ``channels`` its
    channels' names (default RGB or RGBA), ``metadata`` as string header attributes. The encoder
    may compress its blocks on every core the process may use (at 1200x1200 on 2 cores it is
    0.25 to 0.3 s either way: ZIP is most of a render's file time; uncompressed would be 0.03 s
    and twice the size)."""
    import OpenEXR

    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    if OpenEXR.global_thread_count() < cores:
        OpenEXR.set_global_thread_count(cores)
    pixels = np.ascontiguousarray(rgb, dtype=np.float32)
    names = tuple(channels) if channels is not None else default_channels(pixels)
    if pixels.ndim != 3 or pixels.shape[2] != len(names):
        raise WhittedError(f"an image of shape {pixels.shape} cannot have the {len(names)} channels "
                           f"{', '.join(names)}")
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    header.update({key: str(value) for key, value in (metadata or {}).items()})
    with OpenEXR.File(header, exr_channels(pixels, names)) as exr:
        exr.write(str(path))


class c_output_captured:
    """Whatever C code prints on the process's stdout and stderr inside the block goes to a
    file instead (OpenEXR reports a damaged file there, several lines, before it raises);
    ``lines`` holds it afterwards. Python's own streams are flushed first and print as usual
    after."""

    def __init__(self):
        self.lines: list[str] = []

    def __enter__(self):
        import tempfile

        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (AttributeError, OSError, ValueError):
                pass
        self.file = tempfile.TemporaryFile(mode="w+b")
        self.saved = []
        for fd in (1, 2):
            try:
                self.saved.append((fd, os.dup(fd)))
                os.dup2(self.file.fileno(), fd)
            except OSError:  # no such descriptor (a daemon without stdout): nothing to capture
                pass
        return self

    def __exit__(self, *exc_info):
        for fd, saved in self.saved:
            os.dup2(saved, fd)
            os.close(saved)
        self.file.seek(0)
        text = self.file.read().decode("utf-8", "replace")
        self.file.close()
        self.lines = [line.strip() for line in text.splitlines() if line.strip()]
        return False


def _exr_problem(path, exc: Exception, said: list[str]) -> str:
    """The one line for an EXR file OpenEXR cannot read: its own words, the file name dropped."""
    prefix = f"{path}: "
    details = [line.removeprefix(prefix) for line in said if "Warning:" not in line]
    reason = details[-1] if details else " ".join(str(exc).split())
    return f"{path}: not a readable EXR file ({reason})"


def read_exr_header(path: str | os.PathLike) -> dict:
    """The header attributes of an EXR file."""
    import OpenEXR

    try:
        with c_output_captured() as said, OpenEXR.File(str(path), header_only=True) as exr:
            return dict(exr.header())
    except Exception as exc:
        raise WhittedError(_exr_problem(path, exc, said.lines)) from None


def read_exr(path: str | os.PathLike) -> np.ndarray:
    """Read the RGB channels of an EXR file as an (H, W, 3) float32 array. What OpenEXR says of
    a damaged file becomes the one line of the `WhittedError`, not noise on stdout and stderr."""
    import OpenEXR

    path_text = str(path)
    if os.path.isdir(path_text):
        raise WhittedError(f"{path}: is a folder, not an EXR file")
    said = c_output_captured()
    try:
        with said:
            with OpenEXR.File(path_text) as exr:
                channels = exr.channels()
                if "RGB" in channels:
                    pixels = np.array(channels["RGB"].pixels, dtype=np.float32)
                elif "RGBA" in channels:
                    pixels = np.array(channels["RGBA"].pixels[..., :3], dtype=np.float32)
                else:
                    pixels = None
    except Exception as exc:
        raise WhittedError(_exr_problem(path, exc, said.lines)) from None
    if pixels is None:
        raise WhittedError(f"{path}: EXR file has no RGB channels")
    if any("EXR_ERR" in line or "reading pixel data" in line for line in said.lines):
        # read, yet OpenEXR reported damage: its pixels cannot be trusted
        raise WhittedError(_exr_problem(path, RuntimeError("damaged"), said.lines))
    return pixels


# ---- Textures, as Mitsuba's bitmap sees them ---------------------------------------------------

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


# ---- Writing a render --------------------------------------------------------------------------

def output_paths(path: str | os.PathLike) -> tuple[Path, Path]:
    """The (EXR, PNG) pair a render writes for ``path``; checks the suffix and the folder."""
    path = Path(path)
    if path.suffix.lower() not in OUTPUT_SUFFIXES:
        raise WhittedError(f"{path}: output must end in .exr or .png (both are written)")
    check_folder(path, str(path))
    return path.with_suffix(".exr"), path.with_suffix(".png")


def save_render(path: str | os.PathLike, rgb: np.ndarray,
                metadata: dict[str, str] | None = None,
                channels=None) -> tuple[Path, Path | None]:
    """Write ``rgb`` (H, W, C, linear; ``channels`` the names of its C channels, default RGB or
    RGBA) as EXR, every channel, and PNG of its R, G and B beside ``path``; returns both paths
    (the PNG's None when the image has no R, G and B: none is written, and an old one of that
    name, which would belong to another image, is deleted when the EXR goes into place).

    Both come from the one float32 buffer: the PNG's 8-bit pixels are developed from it
    (`whitted.develop`), and the two files are encoded at once, each on its own thread (both
    encoders are C code)."""
    from .develop import srgb8

    exr_path, png_path = output_paths(path)
    image = np.ascontiguousarray(rgb, dtype=np.float32)
    names = tuple(channels) if channels is not None else default_channels(image)
    if image.ndim != 3 or image.shape[2] != len(names):
        raise WhittedError(f"{path}: an image of shape {image.shape} cannot have the channels "
                           f"{', '.join(names)}")
    writers = {exr_path: lambda temp: encode_exr(temp, image, metadata, names)}
    if set(RGB) <= set(names):
        colour = image if names[:3] == RGB and len(names) == 3 else image[..., [names.index(c) for c in RGB]]
        pixels = srgb8(colour)
        writers[png_path] = lambda temp: write_png(temp, pixels)
        old = []
    else:
        old, png_path = [png_path], None
    write_whole(writers, what=str(path), parallel=True, removed=old)
    return exr_path, png_path
