"""The Mitsuba engine's render of one `RenderOptions`: load, check, sample, report.

1. load the parsed file into Mitsuba (`whitted.render.loading`; the scene's whitted integrator
   inspected there), and the integrator that renders it: the scene's own, or ``--integrator``'s
   (`whitted.render.stock`);
2. check what it would cost before it starts: pixels, camera rays, memory, the sampler's way with
   the samples asked for, and the light of the brief's units under a stock integrator
   (`whitted.render.lights`);
3. render with the options' sampling strategy (`whitted.render.strategies`), the first kernel's
   compile time read from Dr.Jit's kernel history (`whitted.render.timing`);
4. the statistics (`whitted.render.stats.RenderStats`).

The variant is set and the plugins registered before (`whitted.render.start`).
"""

from __future__ import annotations

import time
import warnings
from pathlib import Path

import mitsuba as mi

from ..errors import WhittedError
from ..interrupts import cancelled_by_ctrl_c, moment
from ..plugin.classes import is_plugin
from .lights import light_scale, scaled
from .loading import load_into_mitsuba
from .memory import MAX_SAMPLES, check_memory
from .options import MAX_PIXELS, RenderOptions, warn_large, warn_rounding
from .stats import RenderStats
from .stock import load_integrator, plugin_name
from .strategies import STRATEGIES
from .timing import compile_seconds, kernel_history


def render_mitsuba(options: RenderOptions, progress=None):
    """(image (H, W, C) float32, RenderStats) from the Mitsuba engine; C is 3 (R, G, B) unless
    the film or the integrator gives more channels (``stats.channels`` names them)."""
    path = options.path
    start = time.perf_counter()
    moment("load")
    swapped = load_integrator(options.integrator) if options.integrator is not None else None
    scene = load_into_mitsuba(
        options.scene, options.overrides, inspect=swapped is None or is_plugin(swapped, "whitted")
    )
    integrator = swapped if swapped is not None else scene.integrator()
    ours = is_plugin(integrator, "whitted")
    if swapped is not None and ours:
        try:
            integrator.inspect(scene)  # a whitted integrator from the command line reads the scene
        except WhittedError as exc:
            raise WhittedError(f"{path}: {exc}") from None
    if options.layers:  # the same integrator, asked for its layers too
        if not ours:
            raise WhittedError(
                f"{path}: --layers splits the whitted integrator's image, not {integrator.class_name()}'s"
            )
        integrator = mi.load_dict(integrator.settings(layers=True))
        integrator.inspect(scene)
    load_s = time.perf_counter() - start
    if options.adaptive is not None and not ours:
        raise WhittedError(
            f"{path}: --adaptive needs the whitted integrator, not "
            f"{integrator.class_name()} (use --spp or --aa with it)"
        )

    # ---- What it will cost, checked before it starts ----
    sensor = scene.sensors()[0]
    width, height = (int(v) for v in sensor.film().crop_size())
    if width * height > MAX_PIXELS:
        raise WhittedError(f"{path}: {width}x{height} pixels is more than the {MAX_PIXELS} this renderer allows")
    spp = options.spp or int(sensor.sampler().sample_count())
    if width * height * spp > MAX_SAMPLES:
        raise WhittedError(
            f"{path}: {width}x{height} pixels x {spp} spp = {width * height * spp} "
            f"camera rays is more than the {MAX_SAMPLES} one render allows"
        )
    check_sampler(scene, options)
    check_memory(path, width, height, spp)
    scale = light_scale(scene, path, integrator, ours, options.physical_light) if swapped is not None else None
    warn_large(path, width, height, spp)
    if progress:
        progress(f"loaded {Path(path).name} ({load_s:.2f} s)")

    # ---- The render ----
    start = time.perf_counter()
    moment("render")
    strategy = STRATEGIES[options.strategy]
    try:
        with kernel_history() as history, scaled(scene, scale), cancelled_by_ctrl_c(integrator):
            sampled = strategy(scene, integrator, options, ours, spp, progress)
    except RuntimeError as exc:
        raise render_failure(exc, path) from None
    render_s = time.perf_counter() - start
    if integrator.should_stop():
        # Mitsuba answers Ctrl-C by cancelling the render and returning what it has: a partial
        # image that must not be mistaken for a finished one.
        raise KeyboardInterrupt
    if progress:
        progress(f"rendered {Path(path).name} ({render_s:.2f} s)")

    # ---- What it did ----
    if options.strategy != "uniform":
        spp = sampled.n * sampled.n
    rays = sampled.rays if ours else {"camera": width * height * spp}
    stats = RenderStats(
        width=width,
        height=height,
        spp=spp,
        engine=mi.variant(),
        load_s=load_s,
        compile_s=compile_seconds(history.kernels),
        render_s=render_s,
        rays=rays,
        integrator="whitted" if ours else plugin_name(integrator),
        described=str(integrator),
        refined_pixels=sampled.refined_pixels,
        threshold=options.adaptive,
        recurse=options.recurse,
        split_subcells=sampled.split_subcells,
        corners=options.corners,
        split_cells=sampled.split_cells,
        for_texture=sampled.for_texture,
        channels=tuple(sampled.channels),
        light_scale=scale,
    )
    return sampled.image, stats


def render_failure(exc: RuntimeError, path) -> BaseException:
    """What a RuntimeError out of a render means: Ctrl-C inside a Dr.Jit loop (scalar variants
    run its body in Python; Dr.Jit reports it as its own RuntimeError), the integrator's refusal
    (which Dr.Jit wraps too), or a failure, in one line."""
    if isinstance(exc.__cause__, KeyboardInterrupt):
        return KeyboardInterrupt()
    refusal = exc if isinstance(exc, WhittedError) else exc.__cause__
    if isinstance(refusal, WhittedError):
        message = str(refusal)
        return WhittedError(message if message.startswith(str(path)) else f"{path}: {message}")
    return WhittedError(f"{path}: rendering failed: {str(exc).splitlines()[0]}")


def check_sampler(scene, options: RenderOptions) -> None:
    """Say in one line what a sampler will do that the options do not promise."""
    sampler = scene.sensors()[0].sampler()
    kind = sampler.class_name()
    if options.aa is not None and options.adaptive is None and kind != "StratifiedSampler":
        warnings.warn(
            f"--aa {options.aa} with the scene's {kind}: {options.aa**2} samples per "
            f"pixel where it puts them, not at the {options.aa}x{options.aa} sub-cell "
            f'centres (use <sampler type="stratified"> with <boolean name="jitter" '
            f'value="false"/>)',
            RuntimeWarning,
            stacklevel=3,
        )
    if kind == "StratifiedSampler":
        warn_rounding(options)
