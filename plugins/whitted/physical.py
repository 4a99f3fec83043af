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

import numpy as np

from .errors import WhittedError


def typical_distance(scene) -> float:
    """d0: the median distance from the first point light to the surface points that the
    camera's pixel-centre rays hit."""
    import drjit as dr
    import mitsuba as mi

    lights = [e for e in scene.emitters() if e.class_name() == "PointLight"]
    if not lights:
        raise WhittedError("the comparison needs a point light in the scene")
    position = mi.traverse(lights[0])["position"]
    sensor = scene.sensors()[0]
    width, height = (int(v) for v in sensor.film().size())
    index = dr.arange(mi.UInt32, width * height)
    film = mi.Point2f((mi.Float(index % width) + 0.5) / width, (mi.Float(index // width) + 0.5) / height)
    rays, _ = sensor.sample_ray(0.0, 0.0, film, mi.Point2f(0.5))
    si = scene.ray_intersect(rays)
    distances = np.array(dr.norm(si.p - position))[np.array(si.is_valid())]
    if len(distances) == 0:
        raise WhittedError("the camera sees no surface: nothing to compare")
    return float(np.median(distances))


class scaled_lights:
    """``with scaled_lights(scene) as scale: scale(f)`` sets every point light's intensity to
    f times its own (through mi.traverse / params.update), and restores it however the block
    ends."""

    def __init__(self, scene):
        import mitsuba as mi

        self.params = mi.traverse(scene)
        self.keys = [k for k in self.params.keys() if k.endswith("intensity.value")]
        self.original = {key: type(self.params[key])(self.params[key]) for key in self.keys}

    def __call__(self, factor: float) -> None:
        for key in self.keys:
            self.params[key] = self.original[key] * factor
        self.params.update()

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        self(1.0)
        return False


def whitted_with(scene, **changes):
    """A whitted integrator with the scene's own settings, ``changes`` applied."""
    import mitsuba as mi

    it = scene.integrator()
    settings = {"type": "whitted", "max_depth": it.max_depth, "units": it.units, "ambient": list(it.ambient),
                "shadows": it.shadows, "shadow_mode": it.shadow_mode, "hide_emitters": it.hide_emitters,
                "emitter_samples": it.emitter_samples, "background": list(it.background),
                "min_weight": it.min_weight}
    if it.units == "brief":
        settings["falloff"] = it.falloff
    settings.update(changes)
    if settings["units"] == "mitsuba":
        settings.pop("falloff", None)
    for key in ("ambient", "background"):
        settings[key] = mi.ScalarColor3f([float(np.ravel(c)[0]) for c in np.broadcast_to(
            np.asarray(settings[key], dtype=object), (3,))])
    return mi.load_dict(settings, parallel=False)


def jittered_sensor(scene, spp: int, size: tuple[int, int] | None = None):
    """The scene's perspective camera and film (or a film of ``size``, same aspect ratio),
    sampled by a jittered stratified sampler."""
    import mitsuba as mi

    sensor = scene.sensors()[0]
    params = mi.traverse(sensor)
    size = size or tuple(int(v) for v in sensor.film().size())
    matrix = np.array(params["to_world"].matrix, dtype=np.float64).reshape(4, 4)
    return mi.load_dict({
        "type": "perspective", "fov": float(np.ravel(params["x_fov"])[0]), "fov_axis": "x",
        "near_clip": float(params["near_clip"]), "far_clip": float(params["far_clip"]),
        "to_world": mi.ScalarTransform4f(mi.ScalarMatrix4f(matrix)),
        "film": {"type": "hdrfilm", "width": int(size[0]), "height": int(size[1]),
                 "rfilter": {"type": "box"}, "pixel_format": "rgb"},
        "sampler": {"type": "stratified", "sample_count": spp, "jitter": True},
    }, parallel=False)


PHYSICAL = "volpath"  # the path tracer of the comparison (see the module's manual)
DEPTH = 16             # whitted's depth in the comparison; the path tracer's max_depth is one more


def physical_integrator(integrator: str | None = None):
    """The path tracer of the comparison: ``integrator`` (a --integrator spec), or volpath at
    max_depth DEPTH + 1 (Mitsuba counts the emitter seen at the end of a path as a depth)."""
    from .stock import load_integrator

    return load_integrator(integrator or f"{PHYSICAL}:max_depth={DEPTH + 1}")


def compare_models(scene_path, *, size: str | None = None, spp: int = 1024,
                   integrator: str | None = None, echo=None) -> dict:
    """Render the three images of the module's manual; returns them with times and metrics.

    ``echo``: called with a line of progress per render (or None).
    """
    import mitsuba as mi

    import whitted

    from .compare import compare_images
    from .loading import load_scene
    from .render import size_overrides

    whitted.register()
    scene = load_scene(scene_path, size_overrides(size))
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
        results["path"], results["path_s"] = timed(f"{name} at {spp} spp", integrator=physical,
                                                   sensor=jittered_sensor(scene, spp))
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
    """The README's picture: brief | whitted (1/d^2 light) | path | FLIP heat map, titled."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .images import linear_to_srgb

    m = results["metrics"]
    panels = [
        (linear_to_srgb(results["brief"]), f"whitted, the brief's light\n({results['brief_s']:.2f} s)"),
        (linear_to_srgb(results["whitted"]), f"whitted, Mitsuba's units\n({results['whitted_s']:.2f} s)"),
        (linear_to_srgb(results["path"]),
         f"{results['integrator']}, {results['spp']} spp\n({results['path_s']:.1f} s)"),
        (results["flip_map"], f"FLIP, whitted vs {results['integrator']}\nmean {m['flip_mean']:.3f}, "
                              f"ΔE2000 {m['de2000_mean']:.2f}"),
    ]
    figure, axes = plt.subplots(1, 4, figsize=(16, 4.6))
    for axis, (image, title) in zip(axes, panels):
        axis.imshow(image, cmap="magma" if image.ndim == 2 else None, vmin=0, vmax=1,
                    interpolation="nearest")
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
    import mitsuba as mi

    from . import supersampling
    from .compare import compare_images
    from .timing import compile_seconds, kernel_history

    d0 = typical_distance(scene)
    physical = physical_integrator(integrator)
    matched = whitted_with(scene, units="mitsuba", ambient=0.0, max_depth=DEPTH, min_weight=0.0)
    with scaled_lights(scene) as scale:
        scale(math.pi * d0 * d0)
        truth = supersampling.render_uniform(scene, 16, width, height, integrator=matched)
        sensor = jittered_sensor(scene, spp, (width, height))
        with kernel_history() as history:
            start = time.perf_counter()
            image = np.array(mi.render(scene, integrator=physical, sensor=sensor), dtype=np.float32)
            seconds = time.perf_counter() - start
    metrics = compare_images(truth, image[..., :3])
    return {"time_s": seconds, "compile_s": compile_seconds(history.kernels), "d0": d0,
            "rays": {"camera": width * height * spp}, "metrics": metrics}
