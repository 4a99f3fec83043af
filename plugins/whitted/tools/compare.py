"""Comparing two renders: the metrics behind ``whitted compare``.

    whitted compare A B [--json] [--map OUT.png] [--max-flip X] [--max-de X]

A is the reference, B the image under test (FLIP is not quite symmetric), of one size, each an EXR
or a PNG file, in any mix (`read_image` tells them by their contents, not their names):

- EXR: linear RGB as it is (the R, G, B channels; alpha is ignored);
- PNG: what a student's tracer writes: 8-bit sRGB, decoded to linear by the project's sRGB curve
  (`whitted.images.colour`, IEC 61966-2-1). RGB, grey (broadcast to RGB) and palette files are
  read; an alpha channel only where every pixel is opaque (what would a transparent pixel be
  compared as?). A 16-bit PNG is decoded from sRGB too (grey at 16 bits; RGB as Pillow reads it,
  its high byte). Colour profiles and gAMA chunks are not read: a PNG is taken to be sRGB.
- JPEG is refused: its lossy compression moves every pixel by more than the checks allow.

Any other file, a missing one or two sizes is one line naming the file (`WhittedError`).
The metrics (`compare_images`):

==================  ==============================================================================
``flip_mean``       mean LDR-FLIP error (NVIDIA's flip-evaluator, default 67 pixels per degree) of
                    the two images sRGB-encoded after clamping to [0, 1]: 0 identical, 1 worst
``de2000_mean``     mean CIEDE2000 colour difference (colour-science) of the clamped linear sRGB
                    colours taken to CIE Lab (D65): about 1 is just noticeable side by side
``de2000_p99``      its 99th percentile over the pixels
``rmse``            root mean square of the linear differences, over all pixels and channels
``max_abs``         largest absolute linear difference of any channel
``frac_over_0_01``  fraction of pixels whose largest absolute channel difference exceeds 0.01
``mean_abs``        mean absolute linear difference, over all pixels and channels
``nonfinite``       pixels where either image has a NaN or infinite channel; those values count
                    as 0 in every other metric
==================  ==============================================================================

`compare_images` also returns the per-pixel FLIP error (key ``flip_map``, H x W float32 in [0, 1]);
``--map`` writes it as a PNG heat map with FLIP's magma colour map (`heat_map`).

Exit status of the command (`whitted.tools.cli`): 0, or 1 when ``--max-flip`` (flip_mean) or ``--max-de``
(de2000_mean) is exceeded (the metrics that did are named), or when either image has NaN/inf
pixels while a limit is given. A bad file raises `WhittedError` (the CLI prints it, exit status 2).

flip_evaluator and colour are imported inside the functions: both are slow to import, and
colour-science warns on import about optional packages (silenced here).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import WhittedError
from ..images.atomic import check_folder, write_whole
from ..images.colour import colour_science, linear_to_srgb  # (linear_to_srgb clamps to [0, 1] first)
from ..images.exr import read_exr
from ..images.png import read_png, write_png
from ..images.textures import decoding_table  # the sRGB curve's value of every 8- or 16-bit level

METRICS = ("flip_mean", "de2000_mean", "de2000_p99", "rmse", "max_abs", "frac_over_0_01", "mean_abs", "nonfinite")
LABELS = {
    "flip_mean": "FLIP mean (LDR)",
    "de2000_mean": "CIEDE2000 mean",
    "de2000_p99": "CIEDE2000 p99",
    "rmse": "RMSE (linear)",
    "max_abs": "max |A - B|",
    "frac_over_0_01": "pixels over 0.01",
    "mean_abs": "mean |A - B|",
    "nonfinite": "NaN/inf pixels",
}
THRESHOLD = 0.01  # for frac_over_0_01


# ---- The metrics -------------------------------------------------------------------------------


def _as_rgb(image, name: str) -> np.ndarray:
    array = np.asarray(image)
    if array.ndim != 3 or array.shape[2] not in (3, 4):
        raise WhittedError(f"{name}: expected an (height, width, 3) RGB image, got shape {array.shape}")
    if array.shape[0] == 0 or array.shape[1] == 0:
        raise WhittedError(f"{name}: image has zero size")
    return array[..., :3].astype(np.float64)


def _size(image: np.ndarray) -> str:
    return f"{image.shape[1]}x{image.shape[0]}"


def flip_map(ldr_a: np.ndarray, ldr_b: np.ndarray, magma: bool = False):
    """(FLIP error map, mean) of two sRGB-encoded images in [0, 1]; A is FLIP's reference.

    The map is (H, W) in [0, 1], or (H, W, 3) magma colours (sRGB) with ``magma``.
    """
    import flip_evaluator

    error, mean, _ = flip_evaluator.evaluate(
        np.ascontiguousarray(ldr_a, dtype=np.float32),
        np.ascontiguousarray(ldr_b, dtype=np.float32),
        "LDR",
        inputsRGB=True,
        applyMagma=magma,
        computeMeanError=True,
    )
    error = np.asarray(error, dtype=np.float32)
    return (error if magma else error[..., 0]), float(mean)


def delta_e_2000(linear_a: np.ndarray, linear_b: np.ndarray) -> np.ndarray:
    """Per-pixel CIEDE2000 of two linear sRGB images (H, W, 3): sRGB -> XYZ -> Lab (D65)."""
    colour = colour_science()
    space = colour.RGB_COLOURSPACES["sRGB"]
    labs = [
        colour.XYZ_to_Lab(colour.RGB_to_XYZ(image, space, apply_cctf_decoding=False), space.whitepoint)
        for image in (linear_a, linear_b)
    ]
    return np.asarray(colour.delta_E(labs[0], labs[1], method="CIE 2000"), dtype=np.float64)


def compare_images(a, b) -> dict:
    """The metrics (see the module docstring) of linear RGB images ``a`` (reference) and ``b``.

    Returns a dict of the `METRICS` as Python numbers plus ``flip_map``, the per-pixel FLIP error
    (H x W float32). Raises `WhittedError` when the images differ in size.
    """
    a, b = _as_rgb(a, "image A"), _as_rgb(b, "image B")
    if a.shape != b.shape:
        raise WhittedError(f"the images differ in size: {_size(a)} and {_size(b)}")
    bad = ~(np.isfinite(a).all(axis=2) & np.isfinite(b).all(axis=2))
    a = np.nan_to_num(a, nan=0.0, posinf=0.0, neginf=0.0)
    b = np.nan_to_num(b, nan=0.0, posinf=0.0, neginf=0.0)
    a[bad], b[bad] = 0.0, 0.0

    diff = np.abs(a - b)
    error, flip_mean = flip_map(linear_to_srgb(a), linear_to_srgb(b))
    de = delta_e_2000(np.clip(a, 0.0, 1.0), np.clip(b, 0.0, 1.0))
    return {
        "flip_mean": flip_mean,
        "de2000_mean": float(de.mean()),
        "de2000_p99": float(np.percentile(de, 99)),
        "rmse": float(np.sqrt(np.mean(diff**2))),
        "max_abs": float(diff.max()),
        "frac_over_0_01": float(np.mean(diff.max(axis=2) > THRESHOLD)),
        "mean_abs": float(diff.mean()),
        "nonfinite": int(bad.sum()),
        "flip_map": error,
    }


# ---- Files -------------------------------------------------------------------------------------

EXR_SIGNATURE = b"\x76\x2f\x31\x01"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
JPEG_SIGNATURE = b"\xff\xd8\xff"


def read_image(path) -> np.ndarray:
    """An EXR or PNG file's linear RGB as float32 (H, W, 3) (see the module docstring for what is
    read and how); `WhittedError` naming the file when it cannot be."""
    path = Path(path)
    if not path.exists():
        raise WhittedError(f"{path}: file not found")
    if not path.is_file():
        raise WhittedError(f"{path}: not a file")
    try:
        with path.open("rb") as file:
            head = file.read(8)
    except OSError as exc:
        raise WhittedError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    if head.startswith(PNG_SIGNATURE):
        image = read_png_linear(path)
    elif head.startswith(JPEG_SIGNATURE):
        raise WhittedError(
            f"{path}: is a JPEG file; JPEG's lossy compression changes every pixel "
            f"by more than a comparison allows: save the image as PNG"
        )
    elif head.startswith(EXR_SIGNATURE) or path.suffix.lower() == ".exr":
        image = read_exr(path)  # "not a readable EXR file" for a damaged one
    else:
        raise WhittedError(f"{path}: not an EXR or PNG image file")
    if image.ndim != 3 or image.shape[0] == 0 or image.shape[1] == 0:
        raise WhittedError(f"{path}: image has zero size")
    return image


def read_png_linear(path) -> np.ndarray:
    """A PNG file's colours as linear float32 RGB (H, W, 3): sRGB-decoded (8 or 16 bits), grey
    broadcast; an alpha channel must be opaque everywhere, and is then dropped."""
    pixels = read_png(path)  # (H, W, C) stored values; one line for a damaged file
    if pixels.shape[2] in (2, 4):  # grey + alpha, RGB + alpha
        alpha, opaque = pixels[..., -1], np.iinfo(pixels.dtype).max
        clear = alpha < opaque
        if clear.any():
            row, col = (int(v) for v in np.argwhere(clear)[0])
            raise WhittedError(
                f"{path}: has transparent pixels (alpha below {opaque} at "
                f"{int(clear.sum())} pixels, the first at x={col}, y={row}); save "
                f"the image without alpha (RGB) or with every pixel opaque"
            )
        pixels = pixels[..., :-1]
    colour = pixels if pixels.shape[2] == 3 else np.repeat(pixels, 3, axis=2)
    return decoding_table(pixels.dtype)[colour].astype(np.float32)


def compare_files(path_a, path_b, with_images: bool = False):
    """`compare_images` of two image files, EXR or PNG in any mix (`read_image`; A the
    reference); with ``with_images`` also the two images: (metrics, A, B)."""
    a, b = read_image(path_a), read_image(path_b)
    if a.shape != b.shape:
        raise WhittedError(f"{path_a} ({_size(a)}) and {path_b} ({_size(b)}) differ in size")
    metrics = compare_images(a, b)
    return (metrics, a, b) if with_images else metrics


def heat_map(a, b) -> np.ndarray:
    """The FLIP error of linear images a, b as an (H, W, 3) uint8 sRGB magma heat map."""
    a, b = _as_rgb(a, "image A"), _as_rgb(b, "image B")
    if a.shape != b.shape:
        raise WhittedError(f"the images differ in size: {_size(a)} and {_size(b)}")
    a, b = (np.nan_to_num(x, nan=0.0, posinf=0.0, neginf=0.0) for x in (a, b))
    colours, _ = flip_map(linear_to_srgb(a), linear_to_srgb(b), magma=True)
    return np.round(np.clip(colours, 0.0, 1.0) * 255.0).astype(np.uint8)


def check_map_path(path) -> Path:
    """The --map path, checked (a .png in a writable folder) before any work."""
    path = Path(path)
    if path.suffix.lower() != ".png":
        raise WhittedError(f"--map {path}: the heat map is written as PNG; name it *.png")
    check_folder(path, f"--map {path}")
    return path


def write_heat_map(path, a, b) -> Path:
    """Write `heat_map(a, b)` to ``path`` (.png), whole or not at all (`whitted.images.atomic`)."""
    path = check_map_path(path)
    pixels = heat_map(a, b)
    write_whole({path: lambda temp: write_png(temp, pixels)}, what=f"--map {path}")
    return path


def format_value(key: str, value) -> str:
    """A metric as ``whitted compare`` prints it."""
    if key == "frac_over_0_01":
        return f"{value * 100:.3f} %"
    if key == "nonfinite":
        return str(value)
    return f"{value:.6g}"
