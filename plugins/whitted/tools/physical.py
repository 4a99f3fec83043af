"""What Whitted's model leaves out: one scene rendered by ``whitted`` and by a path tracer.

Whitted's model keeps the paths a 1980 ray tracer follows (the local term toward each light,
mirror, refraction, pass-through) and fakes the rest with an ambient term; a path tracer
integrates every path. With the integrator's ``units`` "mitsuba", ``whitted`` renders exactly the
part of Mitsuba's path space that Whitted's paths span (every BSDF's eval(), every emitter as
Mitsuba defines it, branch weights in Radiance mode, no ambient), so ``path - whitted`` is the
light Whitted's model leaves out: indirect light, caustics, the glossy paths it does not follow.

One thing differs that is not the model: the brief's point light has no falloff, Mitsuba's falls
off as 1 / d^2, and Whitted's diffuse term kd I (n.l) is the radiance of a Lambertian surface
(kd / pi) under an irradiance of pi I (n.l). So the comparison renders three images:

==========  ========================================================================================
``brief``   ``whitted`` as the scene says (the image the brief asks for)
``whitted`` ``whitted`` in Mitsuba's units (ambient 0, depth ``depth``), the light times pi d0^2
``path``    Mitsuba's ``volpath`` (any integrator spec), the same light, ``spp`` jittered samples
==========  ========================================================================================

d0 is the median distance from the (first) light to the surface points the camera sees: the
light is as bright there as the brief's, nearer things brighter, farther things darker, in both
of the last two images. ``volpath`` is the path tracer because its shadow rays see through null
lobes (the pass-through sphere's tinted shadow) as ``whitted``'s tinted ones do; ``path``'s see
every surface as opaque. Neither renders the caustic of a delta light through glass (no sampled
path reaches a point light through a delta lobe), so ``path - whitted`` is non-negative: what
the brief's scene lacks is indirect light (the ambient term stands in for it), the light the
mirror and glass would bounce onto the floor from lit surfaces, and the highlights' energy
beyond Whitted's branches.

Both ``whitted`` images use the scene's own n x n supersampling; ``path`` uses a jittered
stratified sampler (a path tracer's bounces need random numbers that a grid of sub-cell centres
does not give), over the same box-filtered pixels.
"""

from __future__ import annotations

import math
import time

import whitted

import mitsuba as mi
import numpy as np

from ..images.colour import linear_to_srgb
from ..render.lights import scaled_lights, typical_distance
from ..render.options import size_overrides
from ..render.stock import load_integrator
from ..render.timing import compile_seconds, kernel_history
from ..sampling.camera_rays import render_uniform
from .compare import compare_images


def whitted_with(scene, **changes):
    """A whitted integrator with the scene's own settings, ``changes`` applied."""
    return mi.load_dict(scene.integrator().settings(**changes), parallel=False)


def jittered_sensor(scene, spp: int, size: tuple[int, int] | None = None):
    """The scene's perspective camera and film (or a film of ``size``, same aspect ratio),
    sampled by a jittered stratified sampler."""
    sensor = scene.sensors()[0]
    params = mi.traverse(sensor)
    size = size or tuple(int(v) for v in sensor.film().size())
    matrix = np.array(params["to_world"].matrix, dtype=np.float64).reshape(4, 4)
    return mi.load_dict(
        {
            "type": "perspective",
            "fov": float(np.ravel(params["x_fov"])[0]),
            "fov_axis": "x",
            "near_clip": float(params["near_clip"]),
            "far_clip": float(params["far_clip"]),
            "to_world": mi.ScalarTransform4f(mi.ScalarMatrix4f(matrix)),
            "film": {
                "type": "hdrfilm",
                "width": int(size[0]),
                "height": int(size[1]),
                "rfilter": {"type": "box"},
                "pixel_format": "rgb",
            },
            "sampler": {"type": "stratified", "sample_count": spp, "jitter": True},
        },
        parallel=False,
    )


PHYSICAL = "volpath"  # the path tracer of the comparison (see the module's manual)
DEPTH = 16  # whitted's depth in the comparison; the path tracer's max_depth is one more


def physical_integrator(integrator: str | None = None):
    """The path tracer of the comparison: ``integrator`` (a --integrator spec), or volpath at
    max_depth DEPTH + 1 (Mitsuba counts the emitter seen at the end of a path as a depth)."""
    return load_integrator(integrator or f"{PHYSICAL}:max_depth={DEPTH + 1}")


def compare_models(
    scene_path, *, size: str | None = None, spp: int = 1024, integrator: str | None = None, echo=None
) -> dict:
    """Render the three images of the module's manual; returns them with times and metrics.

    ``echo``: called with a line of progress per render (or None).
    """
    scene = whitted.load_file(scene_path, **size_overrides(size))
    physical = physical_integrator(integrator)
    name = integrator or PHYSICAL
    results = {"scene": str(scene_path), "integrator": name, "spp": spp}

    def timed(label, **kwargs):
        if echo:
            echo(f"rendering {label}")
        start = time.perf_counter()
        image = np.array(mi.render(scene, **kwargs), dtype=np.float32)[..., :3]
        return image, time.perf_counter() - start

    results["brief"], results["brief_s"] = timed("the scene as it is (whitted)")
    d0 = typical_distance(scene)
    results["d0"] = d0
    with scaled_lights(scene) as scale:
        scale(math.pi * d0 * d0)
        matched = whitted_with(scene, units="mitsuba", ambient=0.0, max_depth=DEPTH)
        results["whitted"], results["whitted_s"] = timed("whitted in Mitsuba's units", integrator=matched)
        results["path"], results["path_s"] = timed(
            f"{name} at {spp} spp", integrator=physical, sensor=jittered_sensor(scene, spp)
        )
    metrics = compare_images(results["whitted"], results["path"])
    results["flip_map"] = metrics.pop("flip_map")
    results["metrics"] = metrics
    results["left_out"] = float(np.mean(results["path"] - results["whitted"]))
    results["path_mean"] = float(np.mean(results["path"]))
    model = compare_images(results["brief"], results["whitted"])
    model.pop("flip_map")
    results["falloff_metrics"] = model
    return results


def figure(results: dict, path) -> None:
    """docs/whitted_vs_path.png (docs/mitsuba_scenes.md): brief | whitted (1/d^2 light) | path | FLIP heat map, titled."""
    import matplotlib

    matplotlib.use("Agg")  # (before pyplot is imported: no screen here)
    import matplotlib.pyplot as plt

    m = results["metrics"]
    panels = [
        (linear_to_srgb(results["brief"]), f"whitted, the brief's light\n({results['brief_s']:.2f} s)"),
        (linear_to_srgb(results["whitted"]), f"whitted, Mitsuba's units\n({results['whitted_s']:.2f} s)"),
        (
            linear_to_srgb(results["path"]),
            f"{results['integrator']}, {results['spp']} spp\n({results['path_s']:.1f} s)",
        ),
        (
            results["flip_map"],
            f"FLIP, whitted vs {results['integrator']}\nmean {m['flip_mean']:.3f}, ΔE2000 {m['de2000_mean']:.2f}",
        ),
    ]
    figure, axes = plt.subplots(1, 4, figsize=(16, 4.6))
    for axis, (image, title) in zip(axes, panels):
        axis.imshow(image, cmap="magma" if image.ndim == 2 else None, vmin=0, vmax=1, interpolation="nearest")
        axis.set_title(title, fontsize=10)
        axis.axis("off")
    figure.tight_layout()
    figure.savefig(path, dpi=90, format="png")
    plt.close(figure)


def study_row(scene, width: int, height: int, spp: int, integrator: str | None = None) -> dict:
    """The study's row for the physical model: ``integrator`` (default volpath, DEPTH + 1) at
    ``spp`` against the study's truth rendered with the same light (whitted in Mitsuba's units,
    16 x 16 rays, depth DEPTH), the light times pi d0^2 for both. Returns {time_s, compile_s,
    rays, metrics}; the scene is left as it was."""
    d0 = typical_distance(scene)
    physical = physical_integrator(integrator)
    matched = whitted_with(scene, units="mitsuba", ambient=0.0, max_depth=DEPTH, min_weight=0.0)
    with scaled_lights(scene) as scale:
        scale(math.pi * d0 * d0)
        truth = render_uniform(scene, 16, width, height, integrator=matched).image
        sensor = jittered_sensor(scene, spp, (width, height))
        with kernel_history() as history:
            start = time.perf_counter()
            image = np.array(mi.render(scene, integrator=physical, sensor=sensor), dtype=np.float32)
            seconds = time.perf_counter() - start
    metrics = compare_images(truth, image[..., :3])
    return {
        "time_s": seconds,
        "compile_s": compile_seconds(history.kernels),
        "d0": d0,
        "rays": {"camera": width * height * spp},
        "metrics": metrics,
    }
