"""Rendering a scene file with either engine, and the statistics line that ends every render.

`render_file()` is the one render helper: the CLI, the stage scripts and the tests call it.

- engine "mitsuba": choose a variant (`whitted.variant`), register the plugins, load the scene with
  the overrides (`whitted.loading`), ``mi.render``; the first-compile time is read from Dr.Jit's
  kernel history (codegen + backend time of the kernels it compiled, 0 on a cache hit).
- engine "reference": `whitted.reference.render` (numpy, float64), no Mitsuba at all.
- ``adaptive=T`` (mitsuba only): one ray per pixel, then n x n where a pixel differs from a
  neighbour by more than T (`whitted.supersampling`); the line then says how many were refined.

- ``integrator="path:max_depth=8"`` (mitsuba only): render with that Mitsuba integrator instead
  of the scene's own (`integrator_of`); a scene whose own integrator is a stock one renders too.

The statistics line reads, as POV-Ray's does::

    512x512, 4 spp, llvm_ad_rgb: load 0.03 s, compile 0.41 s, render 1.20 s;
    rays: camera 1048576, shadow 812345, reflected 120034 (1.64 Mrays/s)

Other integrators count no rays for us: their line names the integrator and gives the camera
rays only (which the film and sampler fix), e.g. ``rays: camera 1048576; path counts no others
(8.10 M camera rays/s)``.
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from .errors import WhittedError

RAY_KINDS = ("camera", "shadow", "reflected", "refracted", "passthrough")
RAY_LABELS = {"passthrough": "pass-through"}
MAX_PIXELS = 1 << 26   # 67 M pixels: refused before anything is allocated
MAX_SAMPLES = 1 << 31  # camera rays of one render: Dr.Jit indexes arrays with 32-bit integers


@dataclass
class RenderStats:
    width: int
    height: int
    spp: int
    engine: str                 # "llvm_ad_rgb", "scalar_rgb", "cuda_ad_rgb" or "reference"
    load_s: float
    compile_s: float
    render_s: float             # wall time of the render call (compilation included)
    rays: dict = field(default_factory=dict)
    integrator: str = "whitted"   # the XML name of the integrator that rendered it
    refined: int | None = None  # adaptive: pixels given n x n rays (spp is then that n x n)
    threshold: float | None = None
    recurse: float | None = None  # adaptive's second level: its threshold, sub-cells split
    split: int = 0

    def sampling(self) -> str:
        if self.refined is None:
            return f"{self.spp} spp"
        side = math.isqrt(self.spp)
        share = 100.0 * self.refined / max(1, self.width * self.height)
        second = (f", split {self.split} sub-cells above {self.recurse:g} into 2x2"
                  if self.recurse is not None else "")
        return (f"adaptive {side}x{side} above {self.threshold:g}: refined {self.refined} of "
                f"{self.width * self.height} pixels ({share:.1f} %){second}")

    def line(self) -> str:
        total = sum(self.rays.values())
        speed = total / self.render_s / 1e6 if self.render_s > 0 else 0.0
        if self.integrator == "whitted":
            shown = [kind for kind in RAY_KINDS if self.rays.get(kind, 0) or kind in ("camera", "shadow")]
            rays = ", ".join(f"{RAY_LABELS.get(kind, kind)} {self.rays.get(kind, 0)}" for kind in shown)
            rays += f" ({speed:.2f} Mrays/s)"
        else:  # a stock integrator: only the camera rays are known
            rays = (f"camera {self.rays.get('camera', 0)}; {self.integrator} counts no others "
                    f"({speed:.2f} M camera rays/s)")
        return (f"{self.width}x{self.height}, {self.sampling()}, {self.engine}: load {self.load_s:.2f} s, "
                f"compile {self.compile_s:.2f} s, render {self.render_s:.2f} s; rays: {rays}")


def size_overrides(size: str | None) -> dict[str, int]:
    """'WxH' -> {'width': W, 'height': H}, refusing zero, negative and absurd sizes."""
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
    return {"width": width, "height": height}


def integrator_of(spec: str) -> dict:
    """``--integrator NAME[:key=value,...]`` as a Mitsuba plugin dict, e.g. "path:max_depth=8" ->
    {"type": "path", "max_depth": 8}. Values are read as integers, floats, booleans (true/false)
    or else strings, as Mitsuba's XML types them."""
    name, _, rest = spec.partition(":")
    if not name.strip() or not name.strip().replace("_", "").isalnum():
        raise WhittedError(f"--integrator '{spec}': expected NAME[:key=value,...], like path:max_depth=8")
    plugin: dict = {"type": name.strip()}
    for item in filter(None, (part.strip() for part in rest.split(","))):
        key, equals, text = item.partition("=")
        if not equals or not key.strip():
            raise WhittedError(f"--integrator '{spec}': '{item}' is not key=value")
        plugin[key.strip()] = _typed(text.strip())
    return plugin


def _typed(text: str):
    if text.lower() in ("true", "false"):
        return text.lower() == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def load_integrator(spec: str):
    """The Mitsuba integrator ``spec`` names (`integrator_of`), or one clear error line."""
    import mitsuba as mi

    from .loading import mitsuba_message

    plugin = integrator_of(spec)
    try:
        integrator = mi.load_dict(plugin, parallel=False)
    except (RuntimeError, TypeError, ValueError) as exc:
        message = mitsuba_message(exc)
        if "not found" in message and "Plugin" in message:
            message = f"Mitsuba has no integrator called '{plugin['type']}' (path, direct, volpath, prb, ...)"
        raise WhittedError(f"--integrator '{spec}': {message}") from None
    if not isinstance(integrator, mi.Integrator):
        raise WhittedError(f"--integrator '{spec}': '{plugin['type']}' is not an integrator")
    return integrator


class kernel_history:
    """Dr.Jit's kernel history, recorded for a ``with`` block only: on at its start (after
    dropping what was there), read into ``kernels`` and off again however the block ends, so that
    a failed or interrupted render leaves no recording on for the rest of the process."""

    def __init__(self):
        self.kernels: list = []

    def __enter__(self):
        import drjit as dr
        import mitsuba as mi

        self.jit = dr.is_jit_v(mi.Float)
        if self.jit:
            dr.set_flag(dr.JitFlag.KernelHistory, True)
            dr.kernel_history()  # drop what came before
        return self

    def __exit__(self, *exc_info):
        if self.jit:
            import drjit as dr

            try:
                self.kernels = dr.kernel_history()
            finally:
                dr.set_flag(dr.JitFlag.KernelHistory, False)
        return False


def compile_seconds(history) -> float:
    seconds = 0.0
    for kernel in history:
        if str(kernel.get("type")).endswith("JIT"):
            seconds += (kernel.get("codegen_time", 0.0) + kernel.get("backend_time", 0.0)) / 1000.0
    return seconds


def render_mitsuba(scene_path, overrides: dict, variant: str | None = None,
                   adaptive: float | None = None, aa: int | None = None,
                   recurse: float | None = None, integrator: str | None = None):
    """(image (H, W, 3) float32, RenderStats) from the Mitsuba engine.

    ``adaptive``: the threshold of adaptive supersampling, with ``aa`` (default: the scene's own
    n x n, or 4 x 4 where the scene has one sample per pixel) the n of refined pixels and
    ``recurse`` the threshold of its second level (None: none). ``integrator``: a spec for
    `load_integrator` that replaces the scene's integrator for this render.
    """
    import whitted

    chosen = whitted.register(variant)
    import drjit as dr
    import mitsuba as mi

    from .loading import load_scene
    from .registry import is_plugin

    start = time.perf_counter()
    swapped = load_integrator(integrator) if integrator is not None else None
    scene = load_scene(scene_path, overrides, inspect=swapped is None or is_plugin(swapped, "whitted"))
    renderer = swapped if swapped is not None else scene.integrator()
    ours = is_plugin(renderer, "whitted")
    if swapped is not None and ours:
        _inspect(scene_path, renderer, scene)
    load_s = time.perf_counter() - start
    if adaptive is not None and not ours:
        raise WhittedError(f"{scene_path}: --adaptive needs the whitted integrator, not "
                           f"{renderer.class_name()} (use --spp or --aa with it)")

    sensor = scene.sensors()[0]
    size = sensor.film().crop_size()
    if int(size[0]) * int(size[1]) > MAX_PIXELS:
        raise WhittedError(f"{scene_path}: {size[0]}x{size[1]} pixels is more than the {MAX_PIXELS} "
                           f"this renderer allows")
    samples = int(size[0]) * int(size[1]) * int(sensor.sampler().sample_count())
    if samples > MAX_SAMPLES:
        raise WhittedError(f"{scene_path}: {size[0]}x{size[1]} pixels x {sensor.sampler().sample_count()} "
                           f"spp = {samples} camera rays is more than the {MAX_SAMPLES} one render allows")

    start = time.perf_counter()
    refined, split = None, 0
    try:
        history = kernel_history()
        with history:
            if adaptive is None:
                image = np.array(mi.render(scene, integrator=renderer), dtype=np.float32)
            else:
                from .supersampling import render_adaptive

                scene_side = math.isqrt(int(sensor.sampler().sample_count()))
                side = aa if aa is not None else (scene_side if scene_side > 1 else 4)
                if tuple(int(v) for v in sensor.film().size()) != (int(size[0]), int(size[1])):
                    raise WhittedError(f"{scene_path}: --adaptive renders whole films, and this one "
                                       f"has a crop window")
                result = render_adaptive(scene, adaptive, side, int(size[0]), int(size[1]), recurse)
                image, refined, split = result.image, result.refined, result.split
    except RuntimeError as exc:
        raise WhittedError(f"{scene_path}: rendering failed: {str(exc).splitlines()[0]}") from None
    render_s = time.perf_counter() - start
    if renderer.should_stop():
        # Mitsuba answers Ctrl-C by cancelling the render and returning what it has: a partial
        # image that must not be mistaken for a finished one.
        raise KeyboardInterrupt
    compile_s = compile_seconds(history.kernels)

    spp = int(sensor.sampler().sample_count()) if refined is None else side * side
    rays = renderer.ray_counts() if ours else {"camera": int(size[0]) * int(size[1]) * spp}
    stats = RenderStats(width=int(size[0]), height=int(size[1]), spp=spp, engine=chosen,
                        load_s=load_s, compile_s=compile_s, render_s=render_s, rays=rays,
                        integrator="whitted" if ours else plugin_name(renderer),
                        refined=refined, threshold=adaptive, recurse=recurse, split=split)
    return image[..., :3], stats


def _inspect(scene_path, integrator, scene) -> None:
    """A whitted integrator given on the command line inspects the scene as a load would."""
    try:
        integrator.prepare(scene)
    except WhittedError as exc:
        raise WhittedError(f"{scene_path}: {exc}") from None


STOCK_NAMES = {"PathIntegrator": "path", "DirectIntegrator": "direct", "VolumetricPathIntegrator":
               "volpath", "AOVIntegrator": "aov", "PRBIntegrator": "prb", "PRBVolpathIntegrator":
               "prbvolpath", "MomentIntegrator": "moment", "DepthIntegrator": "depth",
               "ParticleTracerIntegrator": "ptracer"}


def plugin_name(integrator) -> str:
    """The XML name of a Mitsuba integrator, as the user writes it (its class name otherwise)."""
    name = integrator.class_name()
    return STOCK_NAMES.get(name, STOCK_NAMES.get(type(integrator).__name__, name))


def render_reference(scene_path, overrides: dict):
    """(image (H, W, 3) float64, RenderStats) from the numpy reference tracer."""
    from . import reference

    start = time.perf_counter()
    scene = reference.load_scene(scene_path, {k: str(v) for k, v in overrides.items()})
    load_s = time.perf_counter() - start
    result = reference.render_scene(scene)
    camera = scene.camera
    stats = RenderStats(width=camera.width, height=camera.height, spp=camera.spp_side ** 2,
                        engine="reference", load_s=load_s, compile_s=0.0,
                        render_s=result.seconds, rays=dict(result.rays))
    return result.image, stats


def render_file(scene_path, *, size: str | None = None, spp: int | None = None,
                aa: int | None = None, max_depth: int | None = None, variant: str | None = None,
                engine: str = "mitsuba", extra: dict | None = None, adaptive: float | None = None,
                recurse: float | None = None, integrator: str | None = None):
    """Render ``scene_path`` with the given overrides; returns (image, RenderStats)."""
    overrides: dict[str, object] = dict(extra or {})
    overrides.update(size_overrides(size))
    if spp is not None and aa is not None:
        raise WhittedError("give --spp or --aa, not both")
    if aa is not None and aa < 1:
        raise WhittedError(f"--aa {aa}: must be at least 1 (n x n rays per pixel)")
    if adaptive is not None:  # its thresholds are checked by `render_adaptive`
        if spp is not None:
            raise WhittedError("--adaptive takes --aa N (the n x n of refined pixels), not --spp")
        if engine != "mitsuba":
            raise WhittedError("--adaptive applies to the mitsuba engine only")
    elif recurse is not None:
        raise WhittedError("--recurse is the second level of --adaptive: give --adaptive T too")
    elif aa is not None:
        spp = aa * aa
    if spp is not None:
        if spp < 1:
            raise WhittedError(f"--spp {spp}: must be at least 1")
        side = math.isqrt(spp)
        if side * side != spp:
            side += 1
            warnings.warn(f"--spp {spp}: the stratified sampler takes a square number of samples; "
                          f"it renders {side * side} ({side}x{side})", RuntimeWarning, stacklevel=2)
        overrides["spp"] = spp
    if max_depth is not None:
        if max_depth < 1:
            raise WhittedError(f"--max-depth {max_depth}: must be at least 1")
        overrides["max_depth"] = max_depth
    if engine == "mitsuba":
        return render_mitsuba(scene_path, overrides, variant, adaptive, aa, recurse, integrator)
    if engine == "reference":
        if variant is not None:
            raise WhittedError("--variant applies to the mitsuba engine only")
        if integrator is not None:
            raise WhittedError("--integrator applies to the mitsuba engine only")
        return render_reference(scene_path, overrides)
    raise WhittedError(f"unknown engine '{engine}' (mitsuba or reference)")
