"""Rendering one `Setting` of the study: timed, warm, and measured against the truth."""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass, field

import numpy as np

from ... import reference
from ...errors import WhittedError
from ...plugin.classes import is_plugin
from ...raykinds import RAY_KINDS
from ...render.timing import compile_seconds, kernel_history
from ...sampling.adaptive import render_adaptive
from ...sampling.camera_rays import camera_rays_for, render_uniform
from ...sampling.corners import render_corners
from ..compare import compare_images
from .plan import CHECK_SIDE, TRUTH, Setting

METRICS = ("flip", "de2000_mean", "de2000_p99", "rmse")


@dataclass
class Run:
    knob: str
    value: float
    setting: Setting
    time_s: float
    compile_s: float
    rays: dict
    refined: int | None
    metrics: dict = field(default_factory=dict)  # empty for the cost-only runs
    passes: list = field(default_factory=list)  # (rays, seconds) of each tracing kernel, warm

    def row(self) -> dict:
        s = self.setting
        row = {
            "knob": self.knob,
            "value": self.value,
            "n": s.n,
            "max_depth": s.max_depth,
            "min_weight": s.min_weight,
            "width": s.width,
            "height": s.height,
            "refined": self.refined,
            "time_s": self.time_s,
            "compile_s": self.compile_s,
            "rays": sum(self.rays.values()),
        }
        row.update({key: self.metrics.get(key) for key in METRICS})
        row.update({f"rays_{kind}": self.rays.get(kind, 0) for kind in RAY_KINDS})
        row["passes"] = [list(p) for p in self.passes]
        return row


class TimedRenders:
    """Renders the loaded scene at any `Setting`, timing each render."""

    def __init__(self, scene):
        self.scene = scene
        self.integrator = scene.integrator()
        if not is_plugin(self.integrator, "whitted"):
            raise WhittedError("the study needs the scene's integrator to be 'whitted'")
        self.passes: list = []  # the last render's tracing kernels: (rays, seconds)

    def render(self, setting: Setting):
        """(image, seconds, compile seconds, rays, refined pixels or split cells) of one render."""
        self.integrator.max_depth = setting.max_depth
        self.integrator.min_weight = setting.min_weight
        width, height = setting.width, setting.height
        with kernel_history() as history:
            start = time.perf_counter()
            if setting.adaptive is None:
                sampled = render_uniform(self.scene, setting.n, width, height)
            elif setting.corners is not None:
                rays = camera_rays_for(self.scene, width=width, height=height)
                sampled = render_corners(rays, setting.adaptive, setting.corners, width, height, setting.footprints)
            else:
                sampled = render_adaptive(
                    self.scene,
                    setting.adaptive,
                    setting.n,
                    width,
                    height,
                    setting.recurse,
                    footprints=setting.footprints,
                )
            seconds = time.perf_counter() - start
        self.passes = tracing_passes(history.kernels)
        refined = sampled.split_cells if setting.corners is not None else sampled.refined_pixels
        return sampled.image, seconds, compile_seconds(history.kernels), self.integrator.ray_counts(), refined

    def timed(self, knob, value, setting: Setting, repeat: int, truth=None) -> tuple[Run, np.ndarray]:
        """The first (compiling) render, then ``repeat`` warm ones; metrics against ``truth``."""
        image, first_s, compile_s, rays, refined = self.render(setting)
        warm = [self.render(setting)[1] for _ in range(repeat)]
        run = Run(
            knob,
            value,
            setting,
            statistics.median(warm) if warm else first_s,
            compile_s,
            rays,
            refined,
            passes=self.passes,
        )
        if truth is not None:
            run.metrics = error_metrics(truth, image)
        return run, image


TRACING_OPS = 1000  # a kernel this large traces rays (the others sum, compare, gather)


def tracing_passes(kernels) -> list[tuple[int, float]]:
    """(lanes, execution seconds) of the kernels that traced rays, in launch order."""
    return [
        (int(k["size"]), k.get("execution_time", 0.0) / 1000.0)
        for k in kernels
        if str(k.get("type")).endswith("JIT") and k.get("operation_count", 0) > TRACING_OPS
    ]


def metrics_row(metrics: dict) -> dict:
    """The study's four error columns from `whitted.tools.compare.compare_images`'s metrics."""
    return {
        "flip": metrics["flip_mean"],
        "de2000_mean": metrics["de2000_mean"],
        "de2000_p99": metrics["de2000_p99"],
        "rmse": metrics["rmse"],
    }


def error_metrics(truth: np.ndarray, image: np.ndarray) -> dict:
    return metrics_row(compare_images(truth, image))


def check_truth(scene_path, renders: TimedRenders, film: tuple[int, int], side: int = CHECK_SIDE) -> dict:
    """The truth's settings at a small size, Mitsuba against the reference engine: the metrics."""
    scale = side / max(film)
    width, height = max(1, round(film[0] * scale)), max(1, round(film[1] * scale))
    setting = Setting(TRUTH["n"], TRUTH["max_depth"], TRUTH["min_weight"], width, height)
    image = renders.render(setting)[0]
    ref_scene = reference.read_scene(scene_path)
    ref_scene.camera.width, ref_scene.camera.height = width, height
    ref_scene.camera.spp_side = TRUTH["n"]
    ref_scene.integrator.max_depth = TRUTH["max_depth"]
    ref_scene.integrator.min_weight = TRUTH["min_weight"]
    truth = reference.render_scene(ref_scene).image
    metrics = compare_images(truth, image)
    return {
        "width": width,
        "height": height,
        "flip": metrics["flip_mean"],
        "de2000_mean": metrics["de2000_mean"],
        "mean_abs": metrics["mean_abs"],
        "max_abs": metrics["max_abs"],
    }
