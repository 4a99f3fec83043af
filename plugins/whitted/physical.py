"""What Whitted's model leaves out: one scene rendered by ``whitted`` and by a path tracer.

Whitted's model keeps the paths a 1980 ray tracer follows (local Phong light, mirror, refraction,
pass-through) and fakes the rest with an ambient term; a path tracer integrates every path. Our
BSDFs are both (`whitted.bsdfs.phong`): the Whitted response for ``whitted`` and a physically
based BSDF for Mitsuba's integrators, so the same scene file renders both ways.

Three things differ that are not the model: the light's falloff, its units, and the sampler. The
brief's point light has no falloff (the ``whitted`` integrator's ``falloff`` "none"); Mitsuba's
falls off as 1 / d^2. And Whitted's diffuse term kd I (n.l) is the radiance of a Lambertian
surface (kd / pi) under an irradiance of pi I (n.l): a path tracer needs the light pi times as
intense to show the same diffuse shading. So the comparison renders three images:

==========  ========================================================================================
``brief``   ``whitted`` as the scene says (the image the brief asks for)
``whitted`` ``whitted`` with ``falloff`` "inverse_square" and the light's intensity times d0^2
``path``    Mitsuba's ``path`` (any integrator spec) with the light times pi d0^2, ``spp`` jittered samples
==========  ========================================================================================

d0 is the median distance from the (first) light to the surface points the camera sees: the
light is as bright there as the brief's, nearer things brighter, farther things darker, in both
of the last two images. Their direct diffuse light is then the same, and ``whitted`` against
``path`` is the model alone: indirect light (the path tracer's) against the ambient term
(Whitted's); the glass's light shadow (Whitted's tinted shadow ray goes straight through it)
against its black one (no path from a floor point through delta glass reaches a point light:
neither renders the caustic); the highlight, ks (r.v)^e in Whitted's model, ks (e + 2) / 2pi
(r.v)^e (n.l) in the physical one; and the brief's materials whose kd + ks + reflectivity exceed 1,
which the physical model scales down to conserve energy (the mirror sphere: 1 / 1.95).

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
    settings = {"type": "whitted", "max_depth": it.max_depth, "ambient": list(it.ambient),
                "falloff": it.falloff, "shadows": it.shadows, "shadow_mode": it.shadow_mode,
                "background": list(it.background), "min_weight": it.min_weight}
    settings.update(changes)
    for key in ("ambient", "background"):
        settings[key] = mi.ScalarColor3f([float(np.ravel(c)[0]) for c in settings[key]])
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


def compare_models(scene_path, *, size: str | None = None, spp: int = 1024,
                   integrator: str = "path", echo=None) -> dict:
    """Render the three images of the module's manual; returns them with times and metrics.

    ``echo``: called with a line of progress per render (or None).
    """
    import mitsuba as mi

    import whitted

    from .compare import compare_images
    from .loading import load_scene
    from .render import size_overrides
    from .stock import load_integrator

    whitted.register()
    scene = load_scene(scene_path, size_overrides(size))
    physical = load_integrator(integrator)
    results = {"scene": str(scene_path), "integrator": integrator, "spp": spp}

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
        scale(d0 * d0)
        matched = whitted_with(scene, falloff="inverse_square")
        results["whitted"], results["whitted_s"] = timed("whitted with the 1/d^2 light",
                                                         integrator=matched)
        scale(math.pi * d0 * d0)
        results["path"], results["path_s"] = timed(f"{integrator} at {spp} spp", integrator=physical,
                                                   sensor=jittered_sensor(scene, spp))
    metrics = compare_images(results["whitted"], results["path"])
    results["flip_map"] = metrics.pop("flip_map")
    results["metrics"] = metrics
    falloff = compare_images(results["brief"], results["whitted"])
    falloff.pop("flip_map")
    results["falloff_metrics"] = falloff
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
        (linear_to_srgb(results["whitted"]), f"whitted, 1/d² light\n({results['whitted_s']:.2f} s)"),
        (linear_to_srgb(results["path"]),
         f"{results['integrator']}, {results['spp']} spp, 1/d² light\n({results['path_s']:.1f} s)"),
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


def study_row(scene, width: int, height: int, spp: int, integrator: str = "path") -> dict:
    """The study's row for the physical model: ``integrator`` at ``spp`` (the light times
    pi d0^2) against the study's truth rendered with the same light (whitted, 16 x 16 rays,
    depth 16, falloff inverse_square, the light times d0^2). Returns {time_s, compile_s, rays,
    metrics}; the scene is left as it was."""
    import mitsuba as mi

    from . import supersampling
    from .compare import compare_images
    from .stock import load_integrator
    from .timing import compile_seconds, kernel_history

    whitted = scene.integrator()
    saved = (whitted.falloff, whitted.max_depth, whitted.min_weight)
    d0 = typical_distance(scene)
    physical = load_integrator(integrator)
    with scaled_lights(scene) as scale:
        try:
            scale(d0 * d0)
            whitted.falloff, whitted.max_depth, whitted.min_weight = "inverse_square", 16, 0.0
            truth = supersampling.render_uniform(scene, 16, width, height)
        finally:
            whitted.falloff, whitted.max_depth, whitted.min_weight = saved
        scale(math.pi * d0 * d0)
        sensor = jittered_sensor(scene, spp, (width, height))
        with kernel_history() as history:
            start = time.perf_counter()
            image = np.array(mi.render(scene, integrator=physical, sensor=sensor), dtype=np.float32)
            seconds = time.perf_counter() - start
    metrics = compare_images(truth, image[..., :3])
    return {"time_s": seconds, "compile_s": compile_seconds(history.kernels), "d0": d0,
            "rays": {"camera": width * height * spp}, "metrics": metrics}
