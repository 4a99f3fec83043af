"""PNG and JPEG files (Pillow): reading every PNG kind (8 and 16 bits, grey, palette, alpha) and
writing a render's preview, marked sRGB."""

from __future__ import annotations

import os

import numpy as np

from ..errors import WhittedError

PNG_LEVEL = 1  # zlib's fastest: a render's PNG is a preview, its EXR the data


def write_png(path: str | os.PathLike, pixels: np.ndarray, level: int = PNG_LEVEL) -> None:
    """Write an (H, W, 3) or (H, W, 4) uint8 array as a PNG file marked sRGB."""
    from PIL import Image, PngImagePlugin

    info = PngImagePlugin.PngInfo()
    info.add(b"sRGB", b"\x00")  # rendering intent: perceptual
    Image.fromarray(np.ascontiguousarray(pixels, dtype=np.uint8)).save(
        path, format="PNG", pnginfo=info, compress_level=level
    )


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
                raise WhittedError(
                    f"{path}: unsupported image mode '{image.mode}' (use 8- or 16-bit grey, RGB, RGBA or palette)"
                )
    except WhittedError:
        raise
    except FileNotFoundError:
        raise WhittedError(f"{path}: file not found") from None
    except (UnidentifiedImageError, OSError, ValueError, SyntaxError) as exc:
        raise WhittedError(f"{path}: corrupt or unreadable image file ({exc})") from None
    return pixels.reshape(pixels.shape[0], pixels.shape[1], -1)
