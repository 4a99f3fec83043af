"""Checking a student's own tracer against a stage: ``whitted check``.

    whitted check IMAGE --stage N [-D NAME=VALUE ...] [--map OUT.png] [--linear] [--json]
    whitted check IMAGE --scene SCENE.xml [...]

IMAGE is what the student's tracer made of a stage (a PNG, 8-bit sRGB as image viewers show it, or
an EXR; `whitted.tools.compare.read_image` says which PNGs are read). The stage is named as
``--stage 4``, ``04``, ``04_shadows`` or ``shadows`` (or as a second argument: ``whitted check
MY.png 04``); ``--scene`` takes any scene file or shipped scene (``hard/tir_slab``) instead, and
``-D`` sets its ``<default>``s (``-D exponent=10``), so that a "try this" change can be checked too.
The project's own engine renders what the scene shows at the image's size (`check_image`) and
the verdict is (`judge`):

**PASS** when at most ``SHARE_LIMIT`` (0.05 %) of the pixels, and never fewer than 1 pixel, are
off by more than ``DE_LIMIT`` (a CIEDE2000 difference of 5: a colour plainly different side by
side), and the mean of the differences is at most ``MEAN_LIMIT`` (0.4; a tenth less light
everywhere is 0.6 to 1.2). Otherwise **FAIL**.

A pixel's difference is the CIEDE2000 distance from its colour to the nearest colour the scene
shows there (0 inside that range; `distance_to_range`): per channel, the range of

- for a scene with one ray a pixel (stages 01-11; `range_of_rays`): the colours of the rays on
  a 3 x 3 grid in each pixel (``FINE``), over the pixel and within two sub-cells of its centre
  (``REACH``), i.e. ray positions up to 2/3 of a pixel from the centre either way. A tracer may
  aim its rays at pixel centres, corners or anywhere in the pixel (``u = i / (W - 1)`` too): its
  edges, shadow outlines and aliased texels still pass, where a colour the scene does not show
  there fails;
- for a supersampled scene (stages 12-13, spp = n x n; `range_of_pixels`): the 3 x 3 pixels
  around it of the stage's own image, n x n rays at the centres of the sub-cells of each pixel,
  as the brief describes (its "cell width / 2" is a quarter of the cell: rays at 1/4 and 3/4).
  Averages of other rays (random ones, the brief's formula taken literally) or one ray a pixel
  fail: the stage is the brief's supersampling.

Measured: images of every stage at 128x128, 256x256 and 512x512, written as 8-bit PNGs as a
tracer would write them, checked against the stage. "off" is the share of pixels over ΔE 5, "mean"
the mean difference; for a correct image the worst of the 39 (33 where only one-ray stages
apply), for a mistake the least over the three sizes:

=====================================================  =======  =====  =========================
image                                                  off      mean   verdict
=====================================================  =======  =====  =========================
our own render's PNG (``whitted render``)              0 %      0.077  PASS, all 39
the numpy reference engine's PNG                       0.012 %  0.077  PASS, all 39
one ray at (1/6, 1/6) of each pixel (stages 01-11)     0 %      0.077  PASS, all 33
rays at u = i / (W - 1), v = j / (H - 1) (01-11)       0 %      0.077  PASS, all 33
one ray at a random place in each pixel (01-11)        0 %      0.077  PASS, all 33
encoded with gamma 2.2 instead of the sRGB curve       0.008 %  0.27   PASS, all 39
03 without its highlights (02's image)                 0.098 %  0.022  FAIL
03 with exponent 200 instead of 50 (10 instead)        0.061 %  0.013  FAIL (0.82 %, 0.12: FAIL)
04 without shadows (03's image)                        0.37 %   0.076  FAIL
04 and 09 with ambient 0.25 instead of 0.2             0.008 %  0.59   FAIL
04 and 09 with the light at 0.9 instead of 1           0 %      0.60   FAIL
05, 06, 07, 08, 10, 11 without their new feature       1.8 %    0.64   FAIL
08 with the glass not split by Fresnel (weight 1)      0.57 %   0.12   FAIL
09 without its checker wall (08's image)               0.006 %  0.034  PASS at 128, FAIL above
12 and 13 with one ray a pixel                         2.1 %    0.43   FAIL
12 and 13 with 4 random rays a pixel                   0.68 %   0.14   FAIL
12 and 13 with the brief's "cell width / 2" literally  1.0 %    0.23   FAIL
13 with opaque shadows (12's image)                    1.7 %    0.28   FAIL
linear values written without the sRGB curve           61 %     10     FAIL
upside down                                            76 %     33     FAIL
=====================================================  =======  =====  =========================

What the check cannot see: a mistake where the scene itself shows several colours in one pixel
(09's wall of checker cells far smaller than a pixel at 128x128, black among them, hides the black
background of a missing wall), and detail smaller than the image (at 64x64 the exponent-200
highlight is the exponent-50 one). Check at 256x256 or larger: a smaller image passes more.

When an image fails, the check tries what students get wrong most and says so where that passes:
the PNG read as linear values (a tracer that writes its colours without the sRGB curve, as the
brief's OpenGL program shows them: ``--linear`` reads the image so), the image upside down or
mirrored, and, for a supersampled stage, one ray a pixel.

The heat map (``--map``, default IMAGE's name with ``.check.png`` beside it) shows where the image
leaves the scene's colours: the scene in dark grey where they agree (ΔE2000 at most 1), magma
colours where they differ, from purple (1) through orange (5, the limit) to pale yellow (10 or
more).

Exit status (`whitted.tools.cli.check`): 0 pass, 1 fail, 2 bad input (a missing or
unreadable image, a JPEG, an unknown stage, a scene that does not load: one line).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import WhittedError
from .check_limits import DE_LIMIT, MEAN_LIMIT, SHARE_LIMIT

FINE = 3  # rays a pixel side of a one-ray scene's fine render (odd: one at the centre)
REACH = 2  # fine rays either side of a pixel's centre ray in its colour range (2/3 pixel)
NEIGHBOURS = 1  # pixels either side in a supersampled scene's colour range (3 x 3)
AGREE = 1.0  # the heat map's grey: ΔE2000 at most this


# ---- The stage ---------------------------------------------------------------------------------


def stage_scene(name: str) -> Path:
    """The shipped stage ``name`` names: '4', '04', '04_shadows', 'shadows', 'stages/04_shadows',
    '04_shadows.xml'; `WhittedError` listing the stages for any other."""
    from ..scene.shipped import stages

    scenes = sorted(stages().glob("[0-9][0-9]_*.xml"))
    wanted = str(name).strip().removeprefix("stages/").removesuffix(".xml")
    for scene in scenes:
        number, _, title = scene.stem.partition("_")
        if wanted in (scene.stem, title) or (wanted.isdigit() and int(wanted) == int(number)):
            return scene
    known = ", ".join(scene.stem for scene in scenes)
    raise WhittedError(f"--stage {name}: no such stage; the stages are {known}")


# ---- The scene's colours at each pixel --------------------------------------------------------


def _display(image) -> np.ndarray:
    """Linear RGB as a display shows it: NaN as 0, clamped to [0, 1] (float64)."""
    array = np.asarray(image, dtype=np.float64)[..., :3]
    return np.clip(np.nan_to_num(array, nan=0.0, posinf=1.0, neginf=0.0), 0.0, 1.0)


def range_of_rays(fine: np.ndarray, fine_side: int = FINE, reach: int = REACH):
    """(low, high) (H, W, 3): per channel, the least and greatest colour of the rays of ``fine``
    (a one-ray-a-pixel render at fine_side times the size: fine_side x fine_side rays a pixel,
    at the centres of its sub-cells) within ``reach`` rays of each pixel's centre ray."""
    rays = _display(fine)
    height, width = rays.shape[0] // fine_side, rays.shape[1] // fine_side
    padded = np.pad(rays, ((reach, reach), (reach, reach), (0, 0)), mode="edge")
    centre = fine_side // 2
    low = high = None
    for dy in range(2 * reach + 1):
        for dx in range(2 * reach + 1):
            ray = padded[
                centre + dy : centre + dy + fine_side * height : fine_side,
                centre + dx : centre + dx + fine_side * width : fine_side,
            ]
            low = ray if low is None else np.minimum(low, ray)
            high = ray if high is None else np.maximum(high, ray)
    return low, high


def range_of_pixels(expected: np.ndarray, neighbours: int = NEIGHBOURS):
    """(low, high) (H, W, 3): per channel, the least and greatest colour of the (2 n + 1)^2
    pixels of ``expected`` around each pixel."""
    pixels = _display(expected)
    height, width = pixels.shape[:2]
    padded = np.pad(pixels, ((neighbours, neighbours), (neighbours, neighbours), (0, 0)), mode="edge")
    window = [
        padded[dy : dy + height, dx : dx + width]
        for dy in range(2 * neighbours + 1)
        for dx in range(2 * neighbours + 1)
    ]
    return np.min(window, axis=0), np.max(window, axis=0)


def distance_to_range(colour_range, image) -> np.ndarray:
    """(H, W) CIEDE2000 from each pixel of ``image`` (linear) to the nearest colour of its range
    (0 inside it)."""
    from .compare import delta_e_2000

    low, high = colour_range
    shown = _display(image)
    return delta_e_2000(np.clip(shown, low, high), shown)


# ---- The verdict -------------------------------------------------------------------------------


@dataclass
class Verdict:
    """What `judge` found; ``difference`` is the per-pixel CIEDE2000 to the scene's colours."""

    passed: bool
    width: int
    height: int
    off: int  # pixels whose difference is over DE_LIMIT
    allowed: int  # ... of which this many may be
    mean: float  # the mean difference
    flip: float  # mean LDR-FLIP of the image against the stage's own (for information)
    difference: np.ndarray = field(repr=False)
    hints: list = field(default_factory=list)

    @property
    def pixels(self) -> int:
        return self.width * self.height

    @property
    def share(self) -> float:
        return self.off / self.pixels

    def as_dict(self) -> dict:
        return {
            "passed": self.passed,
            "width": self.width,
            "height": self.height,
            "off": self.off,
            "allowed": self.allowed,
            "share": self.share,
            "mean": self.mean,
            "flip": self.flip,
            "de_limit": DE_LIMIT,
            "share_limit": SHARE_LIMIT,
            "mean_limit": MEAN_LIMIT,
            "hints": list(self.hints),
        }


def allowed_pixels(pixels: int) -> int:
    """How many of ``pixels`` may be off: SHARE_LIMIT of them, never fewer than 1."""
    return max(1, math.floor(SHARE_LIMIT * pixels))


def _passes(difference: np.ndarray) -> bool:
    return (
        int((difference > DE_LIMIT).sum()) <= allowed_pixels(difference.size) and float(difference.mean()) <= MEAN_LIMIT
    )


def judge(colour_range, image, expected) -> Verdict:
    """The verdict on ``image`` (linear RGB) against the scene's ``colour_range`` (`range_of_rays`
    or `range_of_pixels`); ``expected`` is the stage's own image (for FLIP)."""
    from ..images.colour import linear_to_srgb
    from .compare import flip_map

    difference = distance_to_range(colour_range, image)
    height, width = difference.shape
    _, flip = flip_map(linear_to_srgb(expected), linear_to_srgb(image))
    return Verdict(
        passed=_passes(difference),
        width=width,
        height=height,
        off=int((difference > DE_LIMIT).sum()),
        allowed=allowed_pixels(difference.size),
        mean=float(difference.mean()),
        flip=flip,
        difference=difference,
    )


# ---- The heat map ------------------------------------------------------------------------------


def heat_map(difference: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """(H, W, 3) uint8 sRGB: ``expected`` in dark grey where the difference is at most AGREE,
    else magma from purple (AGREE) through orange (DE_LIMIT) to pale yellow (2 DE_LIMIT)."""
    from matplotlib import colormaps

    from ..images.colour import linear_to_srgb

    grey = linear_to_srgb(_display(expected)) @ np.array([0.2126, 0.7152, 0.0722])
    out = np.repeat((0.35 * grey)[..., None], 3, axis=2)
    level = np.clip(difference / (2 * DE_LIMIT), 0.0, 1.0)
    colours = colormaps["magma"](0.25 + 0.75 * level)[..., :3]
    differs = difference > AGREE
    out[differs] = colours[differs]
    return np.round(out * 255.0).astype(np.uint8)


def map_path_for(image_path, map_option=None) -> Path:
    """Where the heat map goes: ``--map``, or IMAGE's name with .check.png beside it; checked
    (a .png in a writable folder, not the image itself) before any work."""
    from ..images.atomic import check_folder

    image_path = Path(image_path)
    path = Path(map_option) if map_option else image_path.with_name(image_path.stem + ".check.png")
    what = f"--map {path}" if map_option else f"{path} (the heat map)"
    if path.suffix.lower() != ".png":
        raise WhittedError(f"{what}: the heat map is written as PNG; name it *.png")
    check_folder(path, what)
    if path.exists() and image_path.exists() and path.resolve() == image_path.resolve():
        raise WhittedError(f"{what}: is the image being checked; name another file")
    return path


def write_map(path: Path, verdict: Verdict, expected: np.ndarray) -> Path:
    """Write the heat map, whole or not at all (`whitted.images.atomic`)."""
    from ..images.atomic import write_whole
    from ..images.png import write_png

    pixels = heat_map(verdict.difference, expected)
    write_whole({path: lambda temp: write_png(temp, pixels)}, what=str(path))
    return path


# ---- The check ---------------------------------------------------------------------------------


def read_student_image(path, linear: bool = False) -> np.ndarray:
    """The image to check as linear RGB (H, W, 3): `whitted.tools.compare.read_image`, or with
    ``linear`` a PNG's stored values as they are (no sRGB curve)."""
    from .compare import PNG_SIGNATURE, read_image

    image = read_image(path)  # every refusal: missing, not a file, JPEG, alpha, damaged
    if not linear:
        return image
    with Path(path).open("rb") as file:
        if not file.read(8).startswith(PNG_SIGNATURE):
            raise WhittedError(f"--linear: {path} is not a PNG (an EXR is linear already)")
    return _as_linear_values(image)


def _as_linear_values(srgb_decoded: np.ndarray) -> np.ndarray:
    """A PNG read with the sRGB curve, re-read as its stored values (value / max) without it."""
    from ..images.colour import linear_to_srgb

    return linear_to_srgb(srgb_decoded).astype(np.float32)


def _render(scene, width: int, height: int, extra: dict, variant, spp=None):
    from ..render import render_file

    image, stats = render_file(str(scene), size=f"{width}x{height}", spp=spp, extra=extra or None, variant=variant)
    if not {"R", "G", "B"} <= set(stats.channels):
        raise WhittedError(f"{scene}: renders no RGB image (channels {', '.join(stats.channels)})")
    rgb = np.asarray(image, dtype=np.float64)
    if tuple(stats.channels[:3]) != ("R", "G", "B"):
        rgb = rgb[..., [list(stats.channels).index(c) for c in "RGB"]]
    return rgb[..., :3], stats


def check_image(
    image_path, scene, *, extra: dict | None = None, variant: str | None = None, linear: bool = False, map_path=None
):
    """Check the image file ``image_path`` against ``scene`` (a file or a shipped scene's name)
    with its <default>s ``extra``: returns (Verdict, the stage's image (linear), the heat map's
    path). The image is read and the map's path checked before anything is rendered."""
    from ..render.options import MAX_PIXELS

    image = read_student_image(image_path, linear)
    map_path = map_path_for(image_path, map_path)
    height, width = image.shape[:2]
    if width * height * FINE * FINE > MAX_PIXELS:
        raise WhittedError(
            f"{image_path}: {width}x{height} is too large to check (the check renders "
            f"{FINE}x{FINE} rays a pixel: at most {MAX_PIXELS // (FINE * FINE)} pixels, "
            f"e.g. 2048x2048)"
        )
    expected, stats = _render(scene, width, height, extra, variant)
    fine = None
    if stats.spp > 1:
        colour_range = range_of_pixels(expected)
    else:
        fine, _ = _render(scene, FINE * width, FINE * height, extra, variant, spp=1)
        colour_range = range_of_rays(fine)
    verdict = judge(colour_range, image, expected)
    if not verdict.passed:
        verdict.hints = _hints(
            image_path,
            image,
            colour_range,
            linear,
            stats.spp,
            lambda: fine if fine is not None else _render(scene, FINE * width, FINE * height, extra, variant, spp=1)[0],
        )
    write_map(map_path, verdict, expected)
    return verdict, expected, map_path


def _hints(image_path, image, colour_range, linear: bool, spp: int, fine_render) -> list[str]:
    """What a failed image would pass as: the common mistakes, each tried."""
    from .compare import PNG_SIGNATURE

    hints = []
    with Path(image_path).open("rb") as file:
        png = file.read(8).startswith(PNG_SIGNATURE)
    if png and not linear and _passes(distance_to_range(colour_range, _as_linear_values(image))):
        hints.append(
            "read as linear values it passes: your tracer writes its colours without the "
            "sRGB curve (encode them, or check with --linear)"
        )
    if _passes(distance_to_range(colour_range, image[::-1])):
        hints.append("upside down it passes: the PNG's first row is the top of the image")
    if _passes(distance_to_range(colour_range, image[:, ::-1])):
        hints.append("mirrored left to right it passes: your camera's horizontal axis points the wrong way")
    if spp > 1 and not hints and _passes(distance_to_range(range_of_rays(fine_render()), image)):
        side = math.isqrt(spp)
        hints.append(
            f"it matches the scene shot with one ray a pixel: this stage wants {side}x{side} "
            f"rays a pixel, at the centres of its sub-cells (1/4 and 3/4 of the pixel for 2x2), "
            f"averaged"
        )
    return hints


def report_lines(verdict: Verdict, image_path, what: str, map_path) -> list[str]:
    """What ``whitted check`` prints: the verdict with its numbers, the hints, the map."""
    word = "PASS" if verdict.passed else "FAIL"
    lines = [
        f"{word}: {image_path} against {what} at {verdict.width}x{verdict.height}: "
        f"{verdict.off} of {verdict.pixels} pixels off by more than ΔE2000 {DE_LIMIT:g} "
        f"(at most {verdict.allowed}), mean ΔE2000 {verdict.mean:.3f} (at most {MEAN_LIMIT:g}); "
        f"FLIP {verdict.flip:.4f}"
    ]
    lines += [f"hint: {hint}" for hint in verdict.hints]
    lines.append(f"wrote {map_path} (the heat map: where the image leaves the scene's colours)")
    return lines
