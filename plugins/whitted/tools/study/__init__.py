"""What accuracy costs in time: ``whitted study SCENE [--size WxH] [--out DIR] [--repeat K]``.

Every accuracy knob of the renders is turned alone, from the scene's own settings, and each run is
timed and compared with a ground truth:

==============  =================================================================================
truth           n = 16 (16 x 16 rays per pixel at the sub-cell centres), max_depth 16, min_weight 0;
                first checked at a small size against the reference engine (printed)
``aa``          uniform n x n supersampling, n in 1, 2, 3, 4, 6, 8
``adaptive``    one ray per pixel, then 4 x 4 where a neighbour differs by more than T
                (`whitted.sampling.camera_rays`), T in 0.3, 0.1, 0.03, 0.01, 0.003
``recursive``   the same, recursing once more: 2 x 2 rays in sub-cells that differ from a
                neighbouring sub-cell by more than 10 T; T in 0.1, 0.03, 0.01, 0.003
``footprint``   the same two levels and the footprint rule (`whitted.plugin.footprint`): T in 0.3, 0.1,
                0.03
``corners``     Whitted's own scheme (`whitted.sampling.corners`), rays at shared pixel corners, cells split
                where their corners differ by more than T: 2 levels (4x4), 3 levels (8x8), and 3
                levels with the footprint rule; T in 0.3, 0.1, 0.03 (, 0.01)
``max_depth``   1 .. 10
``min_weight``  0, 1/1024, 1/256, 1/64, 1/16 (a branch lighter than this is not traced)
``size``        the image at 1/2, 1 and 2 times the study's size (cost only: no error)
==============  =================================================================================

Each run: ``time_s`` is the median wall time of K warm renders (the first render, which compiles
the kernels, is timed apart: its compile time is ``compile_s``, near 0 when Dr.Jit's kernel cache
on disk already holds them from an earlier study), ``rays`` the rays cast by kind,
and its error against the truth: FLIP mean, CIEDE2000 mean and 99th percentile, RMSE (the metrics
of `whitted.tools.compare`). All runs cast their camera rays through `whitted.sampling.camera_rays`, whatever
sampler the scene names, so that "n x n" means the same sub-cell centres everywhere; the study's
size may differ from the film's but must keep its aspect ratio.

It writes DIR/study.json (one row per run), DIR/study.csv, DIR/study.md (the table, and what
each adaptive knob buys against uniform 4 x 4, saying so plainly where it costs more) and
DIR/study.png (error against time, log-log, one series per knob, the Pareto front marked and
only its points labelled).

The study's rooms: `whitted.tools.study.plan` (what is run: the knobs and their values),
`whitted.tools.study.runs` (rendering and timing one setting, its error against the truth),
`whitted.tools.study.report` (the four files). The command's options are in `whitted.tools.cli`.
"""

from __future__ import annotations

import math
from pathlib import Path

import whitted

from ...errors import WhittedError
from ...images.save import output_paths
from ..physical import study_row
from ..progress import Progress
from .plan import ADAPTIVE_N, CHECK_SIDE, PHYSICAL_SPP, SWEEPS, TRUTH, Setting, settings_of, study_size
from .report import adaptive_saving, against_uniform, describe_adaptive, pareto, verdict_lines, write_files
from .runs import METRICS, Run, TimedRenders, check_truth, metrics_row

__all__ = ["ADAPTIVE_N", "METRICS", "PHYSICAL_SPP", "SWEEPS", "TRUTH", "adaptive_saving",
           "against_uniform", "describe_adaptive", "pareto", "run_study", "verdict_lines"]


def run_study(scene_path, *, size: str | None = None, out: Path = Path("out/study"), repeat: int = 3,
              variant: str | None = None, check: bool = True, check_side: int = CHECK_SIDE,
              progress=None, show_progress: bool = True, physical_spp: int = PHYSICAL_SPP,
              physical: str | None = None) -> dict:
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
    base = Setting(max(1, math.isqrt(int(sensor.sampler().sample_count()))),
                   renders.integrator.max_depth, renders.integrator.min_weight, width, height)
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
            runs.append(Run("physical", physical_spp, Setting(physical_spp, -1, 0.0, width, height),
                            row["time_s"], row["compile_s"], row["rays"], None,
                            metrics_row(row["metrics"])))
            bar.step(f"{physical or 'volpath'} at {physical_spp} spp")

    report = {"scene": str(scene_path), "variant": chosen, "width": width, "height": height,
              "repeat": repeat, "base": base.__dict__,
              "truth": {**TRUTH, "time_s": truth_s, "rays": sum(truth_rays.values())},
              "check": checked, "runs": [run.row() for run in runs]}
    write_files(report, out)
    return report
