"""The reference engine's render: the numpy tracer (`whitted.reference`), no Mitsuba at all."""

from __future__ import annotations

import math
import time

from .. import reference
from ..interrupts import moment
from .options import RenderOptions, warn_large, warn_rounding
from .stats import RenderStats


def render_reference(options: RenderOptions, progress=None):
    """(image (H, W, 3) float64, RenderStats) from the numpy reference tracer."""
    path = options.path
    start = time.perf_counter()
    moment("load")
    overrides = {k: str(v) for k, v in options.overrides.items()}
    scene = reference.read_scene(options.scene, overrides)  # the file the options read and checked
    if options.spp is not None:  # the sampler's own count, as mi.render(spp=...) replaces it
        scene.camera.spp_side = math.isqrt(options.spp - 1) + 1
    warn_rounding(options)
    camera = scene.camera
    warn_large(path, camera.width, camera.height, camera.spp_side**2)
    load_s = time.perf_counter() - start
    if progress:
        progress(f"loaded {path.name} ({load_s:.2f} s)")
    moment("render")
    result = reference.render_scene(scene)
    if progress:
        progress(f"rendered {path.name} ({result.seconds:.2f} s)")
    stats = RenderStats(
        width=camera.width,
        height=camera.height,
        spp=camera.spp_side**2,
        engine="reference",
        load_s=load_s,
        compile_s=0.0,
        render_s=result.seconds,
        rays=dict(result.rays),
        described=f"reference {scene.integrator}",
    )
    return result.image, stats
