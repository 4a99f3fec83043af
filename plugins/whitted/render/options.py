"""What one render is asked for: `RenderOptions`, the scene file read once and the options checked.

The options are scene parameters where the scene declares them: ``size`` sets the ``<default>``s
width and height (or resx and resy, as many published Mitsuba scenes name them), ``spp`` and
``max_depth`` theirs, ``extra`` any (``-D``). An option and an ``extra`` that set one default to
different values contradict each other: an error, whichever was meant. A scene without an spp
default, or one that declares it and uses it nowhere, renders ``spp`` samples anyway, as
``mi.render(scene, spp=...)`` does (both engines alike). A stratified sampler takes a square
number of samples: asked for another, it renders the next square, and a warning says so. ``aa``
is at most `MAX_AA`.

`read_options` parses the file once (`whitted.scene.file`) and checks its values with the
overrides (`whitted.scene.checks`), as both engines read it; the options carry the parsed file to
the loader, which does not read it again. Neither Mitsuba nor numpy is imported.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import WhittedError
from ..scene import checks
from ..scene.file import SceneFile, read
from ..scene.shipped import resolve

MAX_PIXELS = 1 << 26  # 67 M pixels: refused before anything is allocated
MAX_AA = 64  # --aa: 64 x 64 = 4096 rays per pixel; more cannot be meant
LARGE_RAYS = 1 << 28  # camera rays above which a render says, before it starts, how many
SIZE_NAMES = (("width", "height"), ("resx", "resy"))  # <default> names of the film's size
ENGINES = ("mitsuba", "reference")


@dataclass
class RenderOptions:
    """One render as asked for: the parsed scene file and the options, checked."""

    scene: SceneFile  # the file as written, read once
    overrides: dict = field(default_factory=dict)  # <default> name -> value
    spp: int | None = None  # samples per pixel for a scene that declares no spp default
    spp_from: str = ""  # the option that asked for them ("--spp 5"), for messages
    aa: int | None = None  # n of n x n (uniform or adaptive)
    adaptive: float | None = None  # adaptive supersampling's threshold
    recurse: float | None = None  # its second level's threshold
    corners: int | None = None  # Whitted's corner scheme (levels) instead of n x n refinement
    footprints: bool = False  # the footprint rule
    engine: str = "mitsuba"  # "mitsuba" (the plugins) or "reference" (the numpy tracer)
    variant: str | None = None  # the Mitsuba variant asked for (None: chosen)
    integrator: str | None = None  # a --integrator spec replacing the scene's own
    physical_light: bool = False  # scale the brief's point lights for a stock integrator
    layers: bool = False  # the image split by effect too (the whitted integrator's AOVs)

    @property
    def path(self) -> Path:
        return self.scene.path

    @property
    def strategy(self) -> str:
        """How the camera rays are chosen: "uniform", "adaptive" or "corners"."""
        if self.adaptive is None:
            return "uniform"
        return "corners" if self.corners is not None else "adaptive"


def size_overrides(size: str | None, names: tuple[str, str] = SIZE_NAMES[0]) -> dict[str, int]:
    """'WxH' -> {'width': W, 'height': H} (or the other ``names``), refusing zero, negative and
    absurd sizes."""
    if size is None:
        return {}
    try:
        width, height = (int(v) for v in size.lower().split("x"))
    except ValueError:
        raise WhittedError(f"--size '{size}': expected WIDTHxHEIGHT, like 512x512") from None
    if width < 1 or height < 1:
        raise WhittedError(f"--size '{size}': width and height must be at least 1")
    if width * height > MAX_PIXELS:
        raise WhittedError(
            f"--size '{size}': {width * height} pixels is more than the {MAX_PIXELS} this renderer allows"
        )
    return {names[0]: width, names[1]: height}


def read_options(
    scene_path,
    *,
    size=None,
    spp=None,
    aa=None,
    max_depth=None,
    extra=None,
    adaptive=None,
    recurse=None,
    corners=None,
    footprints=False,
    engine="mitsuba",
    variant=None,
    integrator=None,
    physical_light=False,
    layers=False,
) -> RenderOptions:
    """Read the scene file ``scene_path`` (or the shipped scene it names) once and check the
    options against each other, against its declared defaults and, with them, its values."""
    if engine not in ENGINES:
        raise WhittedError(f"unknown engine '{engine}' (mitsuba or reference)")
    if engine != "mitsuba":
        for given, option in ((variant, "--variant"), (integrator, "--integrator")):
            if given is not None:
                raise WhittedError(f"{option} applies to the mitsuba engine only")
    if physical_light and integrator is None:
        raise WhittedError(
            "--physical-light scales the light for another integrator: give "
            "--integrator too (e.g. --integrator path --physical-light)"
        )
    if layers and engine != "mitsuba":
        raise WhittedError("--layers is the whitted integrator's: the mitsuba engine only")
    if layers and adaptive is not None:
        raise WhittedError("--layers samples every pixel alike: not with --adaptive")
    scene = read(resolve(str(scene_path)))
    declared = scene.defaults
    extra = dict(extra or {})
    options = RenderOptions(
        scene,
        dict(extra),
        aa=aa,
        adaptive=adaptive,
        recurse=recurse,
        corners=corners,
        footprints=footprints,
        engine=engine,
        variant=variant,
        integrator=integrator,
        physical_light=physical_light,
        layers=layers,
    )

    def set_default(name, value, option):
        """An option's value for a <default>; -D may not give it another."""
        if name in extra and str(extra[name]).strip() != str(value):
            raise WhittedError(
                f"-D {name}={extra[name]} and {option} both set {name}, to different values: give one of them"
            )
        options.overrides[name] = value

    if (corners is not None or footprints) and adaptive is None:
        raise WhittedError("--corners and --footprints are kinds of --adaptive: give --adaptive T too")
    if corners is not None and (recurse is not None or aa is not None):
        raise WhittedError("--corners D sets the levels itself: not with --recurse or --aa")
    names = next((pair for pair in SIZE_NAMES if set(pair) <= set(declared)), SIZE_NAMES[0])
    for name, value in size_overrides(size, names).items():
        set_default(name, value, f"--size {size}")
    if spp is not None and aa is not None:
        raise WhittedError("give --spp or --aa, not both")
    if aa is not None and aa < 1:
        raise WhittedError(f"--aa {aa}: must be at least 1 (n x n rays per pixel)")
    if aa is not None and aa > MAX_AA:
        raise WhittedError(
            f"--aa {aa}: {aa}x{aa} = {aa * aa} rays per pixel is more than the "
            f"{MAX_AA}x{MAX_AA} this renderer takes (a pixel's colour stops changing "
            f"long before; use --spp for a path tracer's many samples)"
        )
    option = f"--spp {spp}"
    if adaptive is not None:  # its thresholds are checked by `render_adaptive`
        if spp is not None:
            raise WhittedError("--adaptive takes --aa N (the n x n of refined pixels), not --spp")
        if engine != "mitsuba":
            raise WhittedError("--adaptive applies to the mitsuba engine only")
    elif recurse is not None:
        raise WhittedError("--recurse is the second level of --adaptive: give --adaptive T too")
    elif aa is not None:
        spp, option = aa * aa, f"--aa {aa}"
    if "spp" in extra:
        options.spp_from = f"-D spp={extra['spp']}"
    if spp is not None:
        if spp < 1:
            raise WhittedError(f"--spp {spp}: must be at least 1")
        options.spp_from = option
        if "spp" in declared and "spp" in scene.used:
            set_default("spp", spp, option)
        elif "spp" in extra:
            raise WhittedError(f"-D spp={extra['spp']} and {option} both set the samples per pixel: give one of them")
        else:  # the sampler's own count, as mi.render(spp=...) replaces it
            options.spp = spp
    if max_depth is not None:
        if max_depth < 1:
            raise WhittedError(f"--max-depth {max_depth}: must be at least 1")
        set_default("max_depth", max_depth, f"--max-depth {max_depth}")
    checks.check_scene(scene, options.overrides)
    return options


def warn_rounding(options: RenderOptions) -> None:
    """A stratified sampler (the reference's too) renders the next square number of samples:
    say so when the options asked for another."""
    asked = options.spp or options.overrides.get("spp")
    try:
        asked = int(asked) if asked is not None else None
    except (TypeError, ValueError):
        return  # not a number: refused where the scene is checked
    if asked is not None and asked >= 1 and math.isqrt(asked) ** 2 != asked:
        side = math.isqrt(asked) + 1
        warnings.warn(
            f"{options.spp_from or f'--spp {asked}'}: the stratified sampler takes a square "
            f"number of samples; it renders {side * side} ({side}x{side})",
            RuntimeWarning,
            stacklevel=3,
        )


def warn_large(scene_path, width: int, height: int, spp: int) -> None:
    """Say before a render of more than `LARGE_RAYS` camera rays how many it casts."""
    rays = width * height * spp
    if rays > LARGE_RAYS:
        warnings.warn(
            f"{scene_path}: {width}x{height} pixels x {spp} spp = {rays} camera rays: a long render",
            RuntimeWarning,
            stacklevel=3,
        )
