"""Rendering a scene file with either engine: `render_file`, the one render helper.

The CLI, the stage scripts and the tests call it; it returns the image and its `RenderStats`
(`whitted.statistics`).

- engine "mitsuba": choose a variant (`whitted.variant`), register the plugins, load the scene with
  the overrides (`whitted.loading`), ``mi.render``; the first-compile time is read from Dr.Jit's
  kernel history (`whitted.timing`).
- engine "reference": `whitted.reference.render` (numpy, float64), no Mitsuba at all.
- ``adaptive=T`` (mitsuba only): one ray per pixel, then n x n where a pixel differs from a
  neighbour by more than T (`whitted.supersampling`); the line then says how many were refined.
- ``integrator="path:max_depth=8"`` (mitsuba only): render with that Mitsuba integrator instead
  of the scene's own (`whitted.stock`); a scene whose own integrator is a stock one renders too.

The options are scene parameters where the scene declares them: ``size`` sets the
``<default>``s width and height (or resx and resy, as many published Mitsuba scenes name them),
``spp`` and ``max_depth`` theirs, ``extra`` any (``-D``). An option and an ``extra`` that set
one default to different values contradict each other: an error, whichever was meant. A scene
without an spp default, or one that declares it and uses it nowhere, renders ``spp`` samples
anyway, as ``mi.render(scene, spp=...)`` does (both engines alike). A stratified sampler takes a
square number of samples: asked for another, it renders the next square, and a warning says so.
``aa`` is at most `MAX_AA`; a render of more than `LARGE_RAYS` camera rays says so before it
starts.

The image has every channel the film and integrator give (R, G, B; A for an rgba film; an AOV
integrator's channels), named in ``RenderStats.channels``.

``physical_light`` (with ``integrator``): where the scene's own integrator is whitted in the
brief's units, whose point light does not fall off, and the one rendering it is a stock one (or
whitted in Mitsuba's units), the point lights are scaled for this render by pi d0^2 (pi with
falloff "inverse_square"), d0 the median distance from the light to what the camera sees
(`whitted.physical`): the same brightness there in Mitsuba's units. Without it, such a render
says in one warning line why it is dark.
"""

from __future__ import annotations

import math
import os
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import scenefile
from .errors import WhittedError
from .statistics import RenderStats
from .stock import channel_names, load_integrator, plugin_name
from .timing import compile_seconds, kernel_history

MAX_PIXELS = 1 << 26   # 67 M pixels: refused before anything is allocated
MAX_SAMPLES = 1 << 31  # camera rays of one render: Dr.Jit indexes arrays with 32-bit integers
MAX_AA = 64             # --aa: 64 x 64 = 4096 rays per pixel; more cannot be meant
LARGE_RAYS = 1 << 28    # camera rays above which a render says, before it starts, how many
TILE_SAMPLES = 1 << 23  # camera rays of one tile: a larger render goes in strips of the film
TILE_BYTES = 100        # bytes one camera ray of a tile holds at most while it is traced (measured ~40)
IMAGE_BYTES = 24        # bytes a pixel holds: float32 RGB, the PNG's 8 bits, and the EXR encoder's
BASE_BYTES = 600 << 20  # Python, Mitsuba, Dr.Jit and the scene, before the first render
SIZE_NAMES = (("width", "height"), ("resx", "resy"))  # <default> names of the film's size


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
        raise WhittedError(f"--size '{size}': {width * height} pixels is more than the {MAX_PIXELS} "
                           f"this renderer allows")
    return {names[0]: width, names[1]: height}


@dataclass
class Request:
    """What a render is asked for, the options checked and turned into scene parameters."""
    overrides: dict = field(default_factory=dict)  # <default> name -> value
    spp: int | None = None        # samples per pixel for a scene that declares no spp default
    aa: int | None = None         # n of n x n (uniform or adaptive)
    adaptive: float | None = None
    recurse: float | None = None
    corners: int | None = None    # Whitted's corner scheme (levels) instead of n x n refinement
    footprints: bool = False      # the footprint rule
    spp_from: str = ""            # the option that asked for the samples per pixel ("--spp 5")


def request_of(scene_path, *, size=None, spp=None, aa=None, max_depth=None, extra=None,
               adaptive=None, recurse=None, corners=None, footprints=False,
               engine="mitsuba") -> Request:
    """Check the options against each other and against the scene's declared defaults."""
    scene = scenefile.read(scene_path)
    declared = scene.defaults
    extra = dict(extra or {})
    request = Request(dict(extra), aa=aa, adaptive=adaptive, recurse=recurse,
                      corners=corners, footprints=footprints)

    def set_default(name, value, option):
        """An option's value for a <default>; -D may not give it another."""
        if name in extra and str(extra[name]).strip() != str(value):
            raise WhittedError(f"-D {name}={extra[name]} and {option} both set {name}, to different "
                               f"values: give one of them")
        request.overrides[name] = value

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
        raise WhittedError(f"--aa {aa}: {aa}x{aa} = {aa * aa} rays per pixel is more than the "
                           f"{MAX_AA}x{MAX_AA} this renderer takes (a pixel's colour stops changing "
                           f"long before; use --spp for a path tracer's many samples)")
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
        request.spp_from = f"-D spp={extra['spp']}"
    if spp is not None:
        if spp < 1:
            raise WhittedError(f"--spp {spp}: must be at least 1")
        request.spp_from = option
        if "spp" in declared and "spp" in scene.used:
            set_default("spp", spp, option)
        elif "spp" in extra:
            raise WhittedError(f"-D spp={extra['spp']} and {option} both set the samples per pixel: "
                               f"give one of them")
        else:  # the sampler's own count, as mi.render(spp=...) replaces it
            request.spp = spp
    if max_depth is not None:
        if max_depth < 1:
            raise WhittedError(f"--max-depth {max_depth}: must be at least 1")
        set_default("max_depth", max_depth, f"--max-depth {max_depth}")
    return request


def check_file(scene_path, **options) -> Request:
    """What can be checked of a render before loading anything: the options (`request_of`) and
    the scene file with them (`whitted.loading.check_scene`, as both engines check it)."""
    from .loading import check_scene

    request = request_of(scene_path, **options)
    check_scene(scenefile.read(scene_path), request.overrides)
    return request


def check_sampler(scene, request: Request) -> None:
    """Say in one line what a sampler will do that the options do not promise."""
    sampler = scene.sensors()[0].sampler()
    kind = sampler.class_name()
    if request.aa is not None and request.adaptive is None and kind != "StratifiedSampler":
        warnings.warn(f"--aa {request.aa} with the scene's {kind}: {request.aa ** 2} samples per "
                      f"pixel where it puts them, not at the {request.aa}x{request.aa} sub-cell "
                      f"centres (use <sampler type=\"stratified\"> with <boolean name=\"jitter\" "
                      f"value=\"false\"/>)", RuntimeWarning, stacklevel=3)
    if kind == "StratifiedSampler":
        warn_rounding(request)


def warn_rounding(request: Request) -> None:
    """A stratified sampler (the reference's too) renders the next square number of samples:
    say so when the options asked for another."""
    asked = request.spp or request.overrides.get("spp")
    try:
        asked = int(asked) if asked is not None else None
    except (TypeError, ValueError):
        return  # not a number: refused where the scene is checked
    if asked is not None and asked >= 1 and math.isqrt(asked) ** 2 != asked:
        side = math.isqrt(asked) + 1
        warnings.warn(f"{request.spp_from or f'--spp {asked}'}: the stratified sampler takes a square "
                      f"number of samples; it renders {side * side} ({side}x{side})", RuntimeWarning,
                      stacklevel=3)


def warn_large(scene_path, width: int, height: int, spp: int) -> None:
    rays = width * height * spp
    if rays > LARGE_RAYS:
        warnings.warn(f"{scene_path}: {width}x{height} pixels x {spp} spp = {rays} camera rays: "
                      f"a long render", RuntimeWarning, stacklevel=3)


def light_scale(scene, scene_path, renderer, ours: bool, asked: bool) -> float | None:
    """The factor of `physical_light` for this render (None: leave the light as it is), or the
    warning that the render will be dark without it."""
    from .registry import is_plugin

    own = scene.integrator()
    brief = own is not None and is_plugin(own, "whitted") and own.units == "brief"
    mitsuba_units = not ours or getattr(renderer, "units", "brief") == "mitsuba"
    points = [e for e in scene.emitters() if e.class_name() == "PointLight"]
    colour = ours or plugin_name(renderer) != "aov" or any(
        str(name).endswith(".R") for name in renderer.aov_names())  # an aov of AOVs only has none
    if not (brief and mitsuba_units and points and colour):
        if asked:
            raise WhittedError(f"{scene_path}: --physical-light scales point lights of the brief's "
                               f"units (a scene whose integrator is whitted with units \"brief\") for "
                               f"an integrator in Mitsuba's units: this render has none to scale")
        return None
    name = "whitted:units=mitsuba" if ours else plugin_name(renderer)
    if not asked:
        falls = "falls off" if own.falloff == "none" else "is divided by pi"
        warnings.warn(f"{scene_path}: the scene's point light is in the brief's units (its "
                      f"intensity at any distance), and under {name} it {falls} as Mitsuba's "
                      f"does: the image will be darker than the brief's; --physical-light scales "
                      f"it by pi d0^2 for this render", RuntimeWarning, stacklevel=3)
        return None
    from .physical import typical_distance

    if own.falloff != "none":  # the brief's I / d^2 is Mitsuba's, but for the pi of its radiance
        return math.pi
    try:
        d0 = typical_distance(scene)
    except WhittedError as exc:
        raise WhittedError(f"{scene_path}: --physical-light: {exc}") from None
    return math.pi * d0 * d0


def render_mitsuba(scene_path, request: Request, variant: str | None = None,
                   integrator: str | None = None, progress=None, physical_light: bool = False):
    """(image (H, W, C) float32, RenderStats) from the Mitsuba engine; C is 3 (R, G, B) unless
    the film or the integrator gives more channels (``stats.channels`` names them).

    ``request.adaptive``: the threshold of adaptive supersampling, with ``request.aa`` (default:
    the scene's own n x n, or 4 x 4 where the scene has one sample per pixel) the n of refined
    pixels and ``request.recurse`` the threshold of its second level (None: none).
    ``integrator``: a spec for `whitted.stock.load_integrator` that replaces the scene's
    integrator for this render.
    """
    import whitted

    chosen = whitted.register(variant)
    import mitsuba as mi

    from .loading import load_scene
    from .registry import is_plugin

    from .files import moment

    start = time.perf_counter()
    moment("load")
    swapped = load_integrator(integrator) if integrator is not None else None
    scene = load_scene(scene_path, request.overrides,
                       inspect=swapped is None or is_plugin(swapped, "whitted"))
    renderer = swapped if swapped is not None else scene.integrator()
    ours = is_plugin(renderer, "whitted")
    if swapped is not None and ours:
        try:
            renderer.prepare(scene)  # a whitted integrator from the command line inspects the scene
        except WhittedError as exc:
            raise WhittedError(f"{scene_path}: {exc}") from None
    load_s = time.perf_counter() - start
    if request.adaptive is not None and not ours:
        raise WhittedError(f"{scene_path}: --adaptive needs the whitted integrator, not "
                           f"{renderer.class_name()} (use --spp or --aa with it)")
    if request.adaptive is not None and not mi.is_rgb:
        raise WhittedError(f"{scene_path}: --adaptive renders in the rgb variants only (its camera "
                           f"rays develop their own RGB), not {chosen}: use --spp or --aa there")

    sensor = scene.sensors()[0]
    width, height = (int(v) for v in sensor.film().crop_size())
    if width * height > MAX_PIXELS:
        raise WhittedError(f"{scene_path}: {width}x{height} pixels is more than the {MAX_PIXELS} "
                           f"this renderer allows")
    spp = request.spp or int(sensor.sampler().sample_count())
    if width * height * spp > MAX_SAMPLES:
        raise WhittedError(f"{scene_path}: {width}x{height} pixels x {spp} spp = {width * height * spp} "
                           f"camera rays is more than the {MAX_SAMPLES} one render allows")
    check_sampler(scene, request)
    check_memory(scene_path, width, height, spp)
    scale = light_scale(scene, scene_path, renderer, ours, physical_light) if swapped is not None else None
    warn_large(scene_path, width, height, spp)
    if progress:
        progress(f"loaded {Path(scene_path).name} ({load_s:.2f} s)")

    start = time.perf_counter()
    refined, split, side, for_texture = None, 0, 1, 0
    channels = ("R", "G", "B")
    moment("render")
    try:
        with kernel_history() as history, scaled(scene, scale):
            if request.adaptive is None:
                image, tiled = render_in_strips(scene, renderer, spp, request.spp or 0, ours, progress)
                if image.shape[2] != 3:
                    alpha = mi.has_flag(sensor.film().flags(), mi.FilmFlags.Alpha)
                    channels = channel_names(renderer, image.shape[2], alpha=alpha)
            else:
                from .supersampling import render_adaptive

                scene_side = math.isqrt(int(sensor.sampler().sample_count()))
                side = request.aa if request.aa is not None else (scene_side if scene_side > 1 else 4)
                if tuple(int(v) for v in sensor.film().size()) != (width, height):
                    raise WhittedError(f"{scene_path}: --adaptive renders whole films, and this one "
                                       f"has a crop window")
                if request.corners is not None:
                    from .corners import render_corners
                    from .supersampling import prepared

                    side = 2 ** request.corners
                    rays = prepared(scene, side, renderer, width, height)
                    result = render_corners(rays, request.adaptive, request.corners, width, height,
                                            request.footprints)
                    image, refined, for_texture = result.image, result.split, result.for_texture
                else:
                    result = render_adaptive(scene, request.adaptive, side, width, height,
                                             request.recurse, renderer, request.footprints)
                    image, refined, split = result.image, result.refined, result.split
                    for_texture = result.for_texture
    except RuntimeError as exc:
        if isinstance(exc.__cause__, KeyboardInterrupt):
            # Ctrl-C while Python code ran inside a Dr.Jit loop (scalar variants run its body in
            # Python), which reports it as its own RuntimeError: an interruption all the same.
            raise KeyboardInterrupt from None
        refusal = exc if isinstance(exc, WhittedError) else exc.__cause__
        if isinstance(refusal, WhittedError):  # the integrator's refusal, which Dr.Jit wraps
            message = str(refusal)
            raise WhittedError(message if message.startswith(str(scene_path)) else
                               f"{scene_path}: {message}") from None
        raise WhittedError(f"{scene_path}: rendering failed: {str(exc).splitlines()[0]}") from None
    render_s = time.perf_counter() - start
    if renderer.should_stop():
        # Mitsuba answers Ctrl-C by cancelling the render and returning what it has: a partial
        # image that must not be mistaken for a finished one.
        raise KeyboardInterrupt

    if progress:
        progress(f"rendered {Path(scene_path).name} ({render_s:.2f} s)")
    spp = spp if refined is None else side * side
    if request.adaptive is None and ours:
        rays = tiled
    else:
        rays = renderer.ray_counts() if ours else {"camera": width * height * spp}
    stats = RenderStats(width=width, height=height, spp=spp, engine=chosen, load_s=load_s,
                        compile_s=compile_seconds(history.kernels), render_s=render_s, rays=rays,
                        integrator="whitted" if ours else plugin_name(renderer),
                        described=str(renderer), refined=refined, threshold=request.adaptive,
                        recurse=request.recurse, split=split, corners=request.corners,
                        for_texture=for_texture, channels=tuple(channels), light_scale=scale)
    return image, stats


class scaled:
    """``with scaled(scene, factor)``: the scene's point lights times ``factor`` for the block
    (`whitted.physical.scaled_lights`), restored however it ends; None: as they are."""

    def __init__(self, scene, factor: float | None):
        self.scene, self.factor, self.lights = scene, factor, None

    def __enter__(self):
        if self.factor is not None:
            from .physical import scaled_lights

            self.lights = scaled_lights(self.scene)
            self.lights.__enter__()
            self.lights(self.factor)
        return self

    def __exit__(self, *exc_info):
        if self.lights is not None:
            self.lights.__exit__(*exc_info)
        return False


def available_memory() -> int | None:
    """Bytes of memory the machine can still give (Linux' MemAvailable), or None where unknown.

    WHITTED_FAKE_AVAILABLE_MEMORY (bytes) pretends the machine has that much: it exists so that
    the refusal can be tested on a machine with plenty."""
    fake = os.environ.get("WHITTED_FAKE_AVAILABLE_MEMORY")
    if fake:
        return int(fake)
    try:
        with open("/proc/meminfo") as stream:
            for line in stream:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return None


def memory_needed(width: int, height: int, spp: int) -> int:
    """About the most memory a render of this size holds at once: the image and its files,
    one strip's rays, and what the process holds before it renders."""
    strip = min(width * height * spp, max(TILE_SAMPLES, width * spp))
    return width * height * IMAGE_BYTES + strip * TILE_BYTES + BASE_BYTES


def check_memory(scene_path, width: int, height: int, spp: int) -> None:
    """Refuse, before rendering, a render that cannot fit in the machine's memory."""
    needed, available = memory_needed(width, height, spp), available_memory()
    if available is not None and needed > available:
        raise WhittedError(f"{scene_path}: {width}x{height} pixels at {spp} spp needs about "
                           f"{needed / 2**30:.1f} GB of memory, and {available / 2**30:.1f} GB are "
                           f"available: render it smaller, or with fewer samples")


def render_in_strips(scene, renderer, spp: int, spp_asked: int, ours: bool, progress=None):
    """``mi.render`` of the whole film, in strips of rows of at most `TILE_SAMPLES` camera rays
    each, into one float32 image: the memory of a render is then the image's and one strip's,
    however large the film. Returns (image (H, W, 3), the whitted integrator's ray counts summed
    over the strips, or {}).

    A strip is a film crop window, except where the whitted integrator renders n x n samples at
    the sub-cell centres through a box filter (the scenes' own set-up): a crop window's offset
    is a constant of Mitsuba's kernel, so every strip would compile its own (0.7 s each: 90 s of
    an 8192x8192 4x4 render), and `whitted.supersampling`'s camera rays, the same rays with the
    pixels as data, serve every strip with one kernel. Scalar variants render in one piece: they
    trace a sample at a time, block by block, and hold no wavefront."""
    import drjit as dr
    import mitsuba as mi

    film = scene.sensors()[0].film()
    width, height = (int(v) for v in film.crop_size())
    rows = max(1, TILE_SAMPLES // (width * spp))
    if rows >= height or not dr.is_jit_v(mi.Float):  # one piece (a scalar render holds no wavefront)
        image = np.array(mi.render(scene, integrator=renderer, spp=spp_asked), dtype=np.float32)
        return image, renderer.ray_counts() if ours else {}
    strips = (height + rows - 1) // rows
    if ours and mi.is_rgb and at_sub_cell_centres(scene.sensors()[0], spp):  # (their rays develop RGB)
        return strips_of_camera_rays(scene, renderer, spp, rows, strips, progress)
    # The crop window is set through the sensor, so that its camera transforms follow the film.
    params = mi.traverse(scene.sensors()[0])
    offset = mi.ScalarPoint2u(params["film.crop_offset"])
    size = mi.ScalarVector2u(params["film.crop_size"])
    image = None  # as many channels as the first strip has
    counts: dict[str, int] = {}
    try:
        for k, top in enumerate(range(0, height, rows)):
            params["film.crop_offset"] = mi.ScalarPoint2u(offset[0], offset[1] + top)
            params["film.crop_size"] = mi.ScalarVector2u(width, min(rows, height - top))
            params.update()
            strip = np.array(mi.render(scene, integrator=renderer, spp=spp_asked), dtype=np.float32)
            if image is None:
                image = np.zeros((height, width, strip.shape[2]), dtype=np.float32)
            image[top:top + rows] = strip
            del strip
            if ours:
                for kind, count in renderer.ray_counts().items():
                    counts[kind] = counts.get(kind, 0) + count
            if renderer.should_stop():
                break
            if progress:
                progress(f"strip {k + 1} of {strips}", count=False)
    finally:
        params["film.crop_offset"], params["film.crop_size"] = offset, size
        params.update()
        dr.flush_malloc_cache()
    return image, counts


def at_sub_cell_centres(sensor, spp: int) -> bool:
    """Whether ``mi.render``'s samples are the n x n sub-cell centres of each pixel of the whole
    film, box-filtered: a stratified sampler without jitter, a box filter, no crop window."""
    film, sampler = sensor.film(), sensor.sampler()
    side = math.isqrt(spp)
    # The stratified sampler exposes its jitter only in its description ("jitter = 0"); where
    # that text ever changes, this answers False and the strips are crop windows: slower, right.
    return (side * side == spp and sampler.class_name() == "StratifiedSampler"
            and "jitter = 0" in str(sampler) and film.rfilter().class_name() == "BoxFilter"
            and tuple(film.crop_offset()) == (0, 0) and tuple(film.crop_size()) == tuple(film.size()))


def strips_of_camera_rays(scene, renderer, spp: int, rows: int, strips: int, progress=None):
    """`render_in_strips` for the whitted integrator at the sub-cell centres: each strip's pixels
    are traced by `whitted.supersampling.CameraRays` (one kernel for all strips)."""
    from .supersampling import prepared, render_pixels

    width, height = (int(v) for v in scene.sensors()[0].film().size())
    side = math.isqrt(spp)
    rays = prepared(scene, side, integrator=renderer)
    image = np.empty((height, width, 3), dtype=np.float32)
    for k, top in enumerate(range(0, height, rows)):
        ys, xs = np.mgrid[top:min(height, top + rows), 0:width]
        image[top:top + rows] = render_pixels(rays, xs.ravel(), ys.ravel(), side,
                                              seed=top * width * spp).reshape(-1, width, 3)
        if renderer.should_stop():
            break
        if progress:
            progress(f"strip {k + 1} of {strips}", count=False)
    return image, renderer.ray_counts()


def render_reference(scene_path, request: Request, progress=None):
    """(image (H, W, 3) float64, RenderStats) from the numpy reference tracer."""
    from . import reference

    from .files import moment
    from .loading import check_scene

    start = time.perf_counter()
    moment("load")
    overrides = {k: str(v) for k, v in request.overrides.items()}
    check_scene(scenefile.read(scene_path), overrides)  # as the Mitsuba engine does
    scene = reference.load_scene(scene_path, overrides)
    if request.spp is not None:  # the sampler's own count, as mi.render(spp=...) replaces it
        scene.camera.spp_side = math.isqrt(request.spp - 1) + 1
    warn_rounding(request)
    camera = scene.camera
    warn_large(scene_path, camera.width, camera.height, camera.spp_side ** 2)
    load_s = time.perf_counter() - start
    if progress:
        progress(f"loaded {Path(scene_path).name} ({load_s:.2f} s)")
    moment("render")
    result = reference.render_scene(scene)
    if progress:
        progress(f"rendered {Path(scene_path).name} ({result.seconds:.2f} s)")
    camera = scene.camera
    stats = RenderStats(width=camera.width, height=camera.height, spp=camera.spp_side ** 2,
                        engine="reference", load_s=load_s, compile_s=0.0,
                        render_s=result.seconds, rays=dict(result.rays),
                        described=f"reference {scene.integrator}")
    return result.image, stats


def render_file(scene_path, *, size: str | None = None, spp: int | None = None,
                aa: int | None = None, max_depth: int | None = None, variant: str | None = None,
                engine: str = "mitsuba", extra: dict | None = None, adaptive: float | None = None,
                recurse: float | None = None, integrator: str | None = None, progress=None,
                corners: int | None = None, footprints: bool = False,
                physical_light: bool = False):
    """Render ``scene_path`` with the given overrides; returns (image (H, W, C), RenderStats),
    ``stats.channels`` the names of the C channels (R, G, B for most).

    ``scene_path``: a scene file, or the name of a shipped scene ('brief', 'stages/04_shadows':
    `whitted.shipped`). ``progress``: called with a line after loading and after rendering (or
    None)."""
    from .shipped import resolve

    if engine not in ("mitsuba", "reference"):
        raise WhittedError(f"unknown engine '{engine}' (mitsuba or reference)")
    scene_path = resolve(str(scene_path))
    request = request_of(scene_path, size=size, spp=spp, aa=aa, max_depth=max_depth, extra=extra,
                         adaptive=adaptive, recurse=recurse, corners=corners, footprints=footprints,
                         engine=engine)
    if engine == "mitsuba":
        return render_mitsuba(scene_path, request, variant, integrator, progress, physical_light)
    if physical_light and integrator is None:
        raise WhittedError("--physical-light scales the light for another integrator: give "
                           "--integrator too")
    if variant is not None:
        raise WhittedError("--variant applies to the mitsuba engine only")
    if integrator is not None:
        raise WhittedError("--integrator applies to the mitsuba engine only")
    return render_reference(scene_path, request, progress)
