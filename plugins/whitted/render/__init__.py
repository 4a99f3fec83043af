"""One render, from what it is asked for to its image and statistics: `render_file`, the one helper.

The CLI, the stage scripts, the tests and Python users come here. One render walks down once:

1. `whitted.render.options.read_options`: the scene file read once and the options checked
   against it (`RenderOptions`, which carries the parsed file);
2. `start`: the variant chosen and the plugins registered, once per process (the thread count
   and Mitsuba's log level with them);
3. `render`: the engine's render of the options, ``"mitsuba"`` (`whitted.render.mitsuba_engine`:
   load, check, sample, report) or ``"reference"`` (`whitted.render.reference_engine`: the numpy
   tracer, which loads neither Mitsuba nor Dr.Jit: this module imports the engine it is asked
   for, and only that one).

Both return the image (H, W, C, linear; ``stats.channels`` names its channels: R, G, B for most)
and a `whitted.render.stats.RenderStats`.
"""

from __future__ import annotations

import os

from ..errors import WhittedError
from ..interrupts import held_interrupts
from .options import RenderOptions, read_options

MAX_THREADS = 1024  # -t: more threads than any machine's cores render no faster


def start(variant: str | None = None, threads: int | None = None) -> str:
    """Choose the variant, register the plugins (`whitted.register`), set the thread count, and
    keep Mitsuba's own log to errors (our messages say what matters, once, in one line); returns
    the variant. Ctrl-C is held back meanwhile: Dr.Jit or Mitsuba half imported aborts the
    process at exit."""
    if threads is not None:
        cores = os.cpu_count() or 1
        if threads < 1:
            raise WhittedError(f"-t {threads}: must be at least 1 thread")
        if threads > MAX_THREADS:
            raise WhittedError(
                f"-t {threads}: at most {MAX_THREADS} threads (this machine has "
                f"{cores} cores; more threads than cores render no faster)"
            )
    with held_interrupts():
        import whitted

        import drjit as dr
        import mitsuba as mi

        if threads is not None:
            try:
                dr.set_thread_count(threads)
            except RuntimeError as exc:
                dr.set_thread_count(os.cpu_count() or 1)
                raise WhittedError(
                    f"-t {threads}: cannot start {threads} threads "
                    f"({str(exc).strip()}); this machine has {os.cpu_count()} "
                    f"cores"
                ) from None
        chosen = whitted.register(variant)
        mi.set_log_level(mi.LogLevel.Error)
    return chosen


def render(options: RenderOptions, progress=None):
    """(image, RenderStats) of ``options`` by its engine (the Mitsuba engine after `start`)."""
    if options.engine == "reference":
        from .reference_engine import render_reference

        return render_reference(options, progress)
    from .mitsuba_engine import render_mitsuba

    return render_mitsuba(options, progress)


def render_file(
    scene_path,
    *,
    size: str | None = None,
    spp: int | None = None,
    aa: int | None = None,
    max_depth: int | None = None,
    variant: str | None = None,
    engine: str = "mitsuba",
    extra: dict | None = None,
    adaptive: float | None = None,
    recurse: float | None = None,
    integrator: str | None = None,
    progress=None,
    corners: int | None = None,
    footprints: bool = False,
    physical_light: bool = False,
    layers: bool = False,
):
    """Render ``scene_path`` (a scene file, or the name of a shipped scene: 'brief',
    'stages/04_shadows') with the given options; returns (image (H, W, C), RenderStats).

    ``size`` ("WxH"), ``spp``, ``aa`` (n x n at the sub-cell centres), ``max_depth`` and
    ``extra`` (-D: <default> name -> value) set the scene's <default>s; ``adaptive``,
    ``recurse``, ``corners`` and ``footprints`` choose adaptive supersampling; ``integrator`` a
    --integrator spec ("path:max_depth=8") and ``physical_light`` its light; ``engine``
    "reference" the numpy tracer; ``layers`` the image split by effect too (its channels
    ``stats.channels``: R, G, B, then emitted.R, ...). ``progress``: called with a line after loading, after each
    strip of a large film and after rendering (or None)."""
    options = read_options(
        scene_path,
        size=size,
        spp=spp,
        aa=aa,
        max_depth=max_depth,
        extra=extra,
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
    if engine == "mitsuba":
        start(variant)
    return render(options, progress)
