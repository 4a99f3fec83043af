"""The whole study (`whitted.tools.study`): every knob's runs, timed and compared with the truth,
and the files written."""

from __future__ import annotations

import math
from pathlib import Path

import whitted

from ...errors import WhittedError
from ...images.save import output_paths
from ..physical import study_row
from ..progress import Progress
from .plan import CHECK_SIDE, PHYSICAL_SPP, TRUTH, Setting, settings_of, study_size
from .report import write_files
from .runs import Run, TimedRenders, check_truth, metrics_row


def run_study(
    scene_path,
    *,
    size: str | None = None,
    out: Path = Path("out/study"),
    repeat: int = 3,
    variant: str | None = None,
    check: bool = True,
    check_side: int = CHECK_SIDE,
    progress=None,
    show_progress: bool = True,
    physical_spp: int = PHYSICAL_SPP,
    physical: str | None = None,
) -> dict:
    """The whole study: returns {"scene", "variant", "truth", "check", "runs"} and writes the files.

    ``physical_spp``: samples per pixel of the physical model's row (`whitted.tools.physical.study_row`,
    the ``physical`` integrator against a truth with the same light); 0 leaves the row out.
    """
    if repeat < 1:
        raise WhittedError(f"--repeat {repeat}: must be at least 1")
    scene = whitted.load_file(scene_path, variant=variant)
    chosen = whitted.register(variant)
    renders = TimedRenders(scene)
    sensor = scene.sensors()[0]
    film = tuple(int(v) for v in sensor.film().crop_size())
    width, height = study_size(film, size)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    output_paths(out / "study.exr")  # the folder is writable: fail now, not after the sweep
    base = Setting(
        max(1, math.isqrt(int(sensor.sampler().sample_count()))),
        renders.integrator.max_depth,
        renders.integrator.min_weight,
        width,
        height,
    )
    plan = settings_of(base)
    has_light = any(emitter.class_name() == "PointLight" for emitter in scene.emitters())
    physical_spp = physical_spp if has_light else 0  # the physical row needs a point light
    steps = len(plan) + 1 + int(check) + int(physical_spp > 0)
    runs = []
    with Progress(steps, "study", stream=progress, enabled=show_progress) as bar:
        checked = None
        if check:
            bar.show("truth vs reference")
            checked = check_truth(scene_path, renders, film, check_side)
            bar.step("truth checked")
        bar.show("truth (16x16, depth 16)")
        truth_setting = Setting(TRUTH["n"], TRUTH["max_depth"], TRUTH["min_weight"], width, height)
        truth, truth_s, _, truth_rays, _ = renders.render(truth_setting)
        bar.step("truth")

        for knob, value, setting in plan:
            bar.show(f"{knob} = {value:g}")
            reference_image = truth if knob != "size" else None
            run, _ = renders.timed(knob, value, setting, repeat, reference_image)
            runs.append(run)
            bar.step(f"{knob} = {value:g}")
        if physical_spp > 0:
            bar.show(f"{physical or 'volpath'} at {physical_spp} spp")
            row = study_row(scene, width, height, physical_spp, physical)
            runs.append(
                Run(
                    "physical",
                    physical_spp,
                    Setting(physical_spp, -1, 0.0, width, height),
                    row["time_s"],
                    row["compile_s"],
                    row["rays"],
                    None,
                    metrics_row(row["metrics"]),
                )
            )
            bar.step(f"{physical or 'volpath'} at {physical_spp} spp")

    report = {
        "scene": str(scene_path),
        "variant": chosen,
        "width": width,
        "height": height,
        "repeat": repeat,
        "base": base.__dict__,
        "truth": {**TRUTH, "time_s": truth_s, "rays": sum(truth_rays.values())},
        "check": checked,
        "runs": [run.row() for run in runs],
    }
    write_files(report, out)
    return report
