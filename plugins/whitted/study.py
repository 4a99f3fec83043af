"""What accuracy costs in time: ``whitted study SCENE [--size WxH] [--out DIR] [--repeat K]``.

Every accuracy knob of the renderer is turned alone, from the scene's own settings, and each run is
timed and compared with a ground truth:

==============  =================================================================================
truth           n = 16 (16 x 16 rays per pixel at the sub-cell centres), max_depth 16, min_weight 0;
                first checked at a small size against the reference engine (printed)
``aa``          uniform n x n supersampling, n in 1, 2, 3, 4, 6, 8
``adaptive``    one ray per pixel, then 4 x 4 where a neighbour differs by more than T
                (`whitted.supersampling`), T in 0.3, 0.1, 0.03, 0.01, 0.003
``recursive``   the same, recursing once more: 2 x 2 rays in sub-cells that differ from a
                neighbouring sub-cell by more than 10 T; T in 0.1, 0.03, 0.01, 0.003
``max_depth``   1 .. 10
``min_weight``  0, 1/1024, 1/256, 1/64, 1/16 (a branch lighter than this is not traced)
``size``        the image at 1/2, 1 and 2 times the study's size (cost only: no error)
==============  =================================================================================

Each run: ``time_s`` is the median wall time of K warm renders (the first render, which compiles
the kernels, is timed apart: its compile time is ``compile_s``, near 0 when Dr.Jit's kernel cache
on disk already holds them from an earlier study), ``rays`` the rays cast by kind,
and its error against the truth: FLIP mean, CIEDE2000 mean and 99th percentile, RMSE (the metrics
of `whitted.compare`). All runs cast their camera rays through `whitted.supersampling`, whatever
sampler the scene names, so that "n x n" means the same sub-cell centres everywhere; the study's
size may differ from the film's but must keep its aspect ratio.

It writes DIR/study.json (one row per run), DIR/study.csv, DIR/study.md (the table, and what
adaptive supersampling saves against uniform 4 x 4) and DIR/study.png (error against time,
log-log, one series per knob, the Pareto front marked).
"""

from __future__ import annotations

import csv
import json
import math
import statistics
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import WhittedError

TRUTH = {"n": 16, "max_depth": 16, "min_weight": 0.0}
CHECK_SIDE = 48  # pixels of the larger side of the truth's check against the reference engine
SWEEPS = {
    "aa": [1, 2, 3, 4, 6, 8],
    "adaptive": [0.3, 0.1, 0.03, 0.01, 0.003],
    "recursive": [0.1, 0.03, 0.01, 0.003],
    "max_depth": list(range(1, 11)),
    "min_weight": [0.0, 1 / 1024, 1 / 256, 1 / 64, 1 / 16],
    "size": [0.5, 1.0, 2.0],
}
ADAPTIVE_N = 4
PHYSICAL_SPP = 256  # samples per pixel of the physical model's row (path, jittered)
RECURSE_FACTOR = 10  # the recursive series' second-level threshold: 10 T
METRICS = ("flip", "de2000_mean", "de2000_p99", "rmse")
RAY_KINDS = ("camera", "shadow", "reflected", "refracted", "passthrough")
COLUMNS = ("knob", "value", "n", "max_depth", "min_weight", "width", "height", "refined",
           "time_s", "compile_s", "rays", *METRICS, *(f"rays_{kind}" for kind in RAY_KINDS))


@dataclass
class Setting:
    """One configuration of the knobs."""
    n: int
    max_depth: int
    min_weight: float
    width: int
    height: int
    adaptive: float | None = None  # threshold; None: uniform n x n
    recurse: float | None = None   # adaptive's second-level threshold; None: one level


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

    def row(self) -> dict:
        s = self.setting
        row = {"knob": self.knob, "value": self.value, "n": s.n, "max_depth": s.max_depth,
               "min_weight": s.min_weight, "width": s.width, "height": s.height,
               "refined": self.refined, "time_s": self.time_s, "compile_s": self.compile_s,
               "rays": sum(self.rays.values())}
        row.update({key: self.metrics.get(key) for key in METRICS})
        row.update({f"rays_{kind}": self.rays.get(kind, 0) for kind in RAY_KINDS})
        return row


# ---- Rendering one setting ---------------------------------------------------------------------

class Renderer:
    """Renders the loaded scene at any `Setting`, timing each render."""

    def __init__(self, scene):
        import drjit as dr
        import mitsuba as mi

        self.scene = scene
        from .registry import is_plugin

        self.integrator = scene.integrator()
        if not is_plugin(self.integrator, "whitted"):
            raise WhittedError("the study needs the scene's integrator to be 'whitted'")
        self.jit = dr.is_jit_v(mi.Float)

    def render(self, setting: Setting):
        """(image, seconds, compile seconds, rays, refined pixels) of one render."""
        from . import supersampling
        from .render import compile_seconds, kernel_history

        self.integrator.max_depth = setting.max_depth
        self.integrator.min_weight = setting.min_weight
        refined = None
        with kernel_history() as history:
            start = time.perf_counter()
            if setting.adaptive is None:
                image = supersampling.render_uniform(self.scene, setting.n, setting.width, setting.height)
            else:
                result = supersampling.render_adaptive(self.scene, setting.adaptive, setting.n,
                                                       setting.width, setting.height, setting.recurse)
                image, refined = result.image, result.refined
            seconds = time.perf_counter() - start
        return image, seconds, compile_seconds(history.kernels), self.integrator.ray_counts(), refined

    def timed(self, knob, value, setting: Setting, repeat: int, truth=None) -> tuple[Run, np.ndarray]:
        """The first (compiling) render, then ``repeat`` warm ones; metrics against ``truth``."""
        image, first_s, compile_s, rays, refined = self.render(setting)
        warm = [self.render(setting)[1] for _ in range(repeat)]
        run = Run(knob, value, setting, statistics.median(warm) if warm else first_s,
                  compile_s, rays, refined)
        if truth is not None:
            run.metrics = error_metrics(truth, image)
        return run, image


def error_metrics(truth: np.ndarray, image: np.ndarray) -> dict:
    from .compare import compare_images

    metrics = compare_images(truth, image)
    return {"flip": metrics["flip_mean"], "de2000_mean": metrics["de2000_mean"],
            "de2000_p99": metrics["de2000_p99"], "rmse": metrics["rmse"]}


# ---- The sweep ---------------------------------------------------------------------------------

def study_size(film: tuple[int, int], size: str | None) -> tuple[int, int]:
    """The study's image size: --size, which must keep the film's aspect ratio, or the film's."""
    from .render import size_overrides

    if size is None:
        return film
    chosen = size_overrides(size)
    width, height = chosen["width"], chosen["height"]
    if abs(width * film[1] - height * film[0]) > max(film):  # within a pixel of the film's shape
        raise WhittedError(f"--size {size}: the study keeps the scene's aspect ratio "
                           f"{film[0]}:{film[1]} (the camera's field of view depends on it)")
    return width, height


def settings_of(base: Setting) -> list[tuple[str, float, Setting]]:
    """(knob, value, setting) of every run: each knob alone from the scene's own settings."""
    runs = []
    for n in SWEEPS["aa"]:
        runs.append(("aa", n, Setting(n, base.max_depth, base.min_weight, base.width, base.height)))
    for threshold in SWEEPS["adaptive"]:
        runs.append(("adaptive", threshold, Setting(ADAPTIVE_N, base.max_depth, base.min_weight,
                                                    base.width, base.height, threshold)))
    for threshold in SWEEPS["recursive"]:
        runs.append(("recursive", threshold, Setting(ADAPTIVE_N, base.max_depth, base.min_weight,
                                                     base.width, base.height, threshold,
                                                     RECURSE_FACTOR * threshold)))
    for depth in SWEEPS["max_depth"]:
        runs.append(("max_depth", depth, Setting(base.n, depth, base.min_weight, base.width, base.height)))
    for weight in SWEEPS["min_weight"]:
        runs.append(("min_weight", weight, Setting(base.n, base.max_depth, weight, base.width, base.height)))
    for factor in SWEEPS["size"]:
        runs.append(("size", factor, Setting(base.n, base.max_depth, base.min_weight,
                                             max(1, round(base.width * factor)),
                                             max(1, round(base.height * factor)))))
    return runs


class Progress:
    """A one-line progress bar on stderr."""

    def __init__(self, total: int, stream=None):
        self.total, self.done, self.stream = total, 0, stream or sys.stderr
        self.start = time.perf_counter()

    def show(self, label: str) -> None:
        width = 30
        filled = round(width * self.done / max(1, self.total))
        elapsed = time.perf_counter() - self.start
        self.stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} "
                          f"{elapsed:5.0f} s  {label:<28}")
        self.stream.flush()

    def step(self, label: str) -> None:
        self.done += 1
        self.show(label)

    def close(self) -> None:
        self.stream.write("\n")
        self.stream.flush()


def check_truth(scene_path, renderer: Renderer, film: tuple[int, int], side: int = CHECK_SIDE) -> dict:
    """The truth's settings at a small size, Mitsuba against the reference engine: the metrics."""
    from . import reference

    scale = side / max(film)
    width, height = max(1, round(film[0] * scale)), max(1, round(film[1] * scale))
    setting = Setting(TRUTH["n"], TRUTH["max_depth"], TRUTH["min_weight"], width, height)
    image = renderer.render(setting)[0]
    ref_scene = reference.load_scene(scene_path)
    ref_scene.camera.width, ref_scene.camera.height = width, height
    ref_scene.camera.spp_side = TRUTH["n"]
    ref_scene.integrator.max_depth = TRUTH["max_depth"]
    ref_scene.integrator.min_weight = TRUTH["min_weight"]
    truth = reference.render_scene(ref_scene).image
    from .compare import compare_images

    metrics = compare_images(truth, image)
    return {"width": width, "height": height, "flip": metrics["flip_mean"],
            "de2000_mean": metrics["de2000_mean"], "mean_abs": metrics["mean_abs"],
            "max_abs": metrics["max_abs"]}


def run_study(scene_path, *, size: str | None = None, out: Path = Path("out/study"), repeat: int = 3,
              variant: str | None = None, check: bool = True, check_side: int = CHECK_SIDE,
              progress=None, physical_spp: int = PHYSICAL_SPP, physical: str = "path") -> dict:
    """The whole study: returns {"scene", "variant", "truth", "check", "runs"} and writes the files.

    ``physical_spp``: samples per pixel of the physical model's row (`whitted.physical.study_row`,
    the ``physical`` integrator against a truth with the same light); 0 leaves the row out.
    """
    import whitted

    from .images import output_paths
    from .loading import load_scene

    if repeat < 1:
        raise WhittedError(f"--repeat {repeat}: must be at least 1")
    chosen = whitted.register(variant)
    scene = load_scene(scene_path)
    renderer = Renderer(scene)
    sensor = scene.sensors()[0]
    film = tuple(int(v) for v in sensor.film().crop_size())
    width, height = study_size(film, size)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    output_paths(out / "study.exr")  # the folder is writable: fail now, not after the sweep
    base = Setting(max(1, math.isqrt(int(sensor.sampler().sample_count()))),
                   renderer.integrator.max_depth, renderer.integrator.min_weight, width, height)
    plan = settings_of(base)
    bar = Progress(len(plan) + 1 + int(check) + int(physical_spp > 0), progress)

    checked = None
    if check:
        bar.show("truth vs reference")
        checked = check_truth(scene_path, renderer, film, check_side)
        bar.step("truth checked")
    bar.show("truth (16x16, depth 16)")
    truth_setting = Setting(TRUTH["n"], TRUTH["max_depth"], TRUTH["min_weight"], width, height)
    truth, truth_s, _, truth_rays, _ = renderer.render(truth_setting)
    bar.step("truth")

    runs = []
    for knob, value, setting in plan:
        bar.show(f"{knob} = {value:g}")
        reference_image = truth if knob != "size" else None
        run, _ = renderer.timed(knob, value, setting, repeat, reference_image)
        runs.append(run)
        bar.step(f"{knob} = {value:g}")
    if physical_spp > 0:
        from .physical import study_row

        bar.show(f"{physical} at {physical_spp} spp")
        row = study_row(scene, width, height, physical_spp, physical)
        runs.append(Run("physical", physical_spp, Setting(physical_spp, -1, 0.0, width, height),
                        row["time_s"], row["compile_s"], row["rays"], None,
                        {"flip": row["metrics"]["flip_mean"], "de2000_mean": row["metrics"]["de2000_mean"],
                         "de2000_p99": row["metrics"]["de2000_p99"], "rmse": row["metrics"]["rmse"]}))
        bar.step(f"{physical} at {physical_spp} spp")
    bar.close()

    report = {"scene": str(scene_path), "variant": chosen, "width": width, "height": height,
              "repeat": repeat, "base": base.__dict__,
              "truth": {**TRUTH, "time_s": truth_s, "rays": sum(truth_rays.values())},
              "check": checked, "runs": [run.row() for run in runs]}
    write_files(report, out)
    return report


# ---- The files ---------------------------------------------------------------------------------

def pareto(rows: list[dict], metric: str = "flip") -> list[dict]:
    """The rows no other row beats in both time and error (ties kept), fastest first (the
    physical model's row has a truth of its own and is left out)."""
    scored = sorted((r for r in rows if r[metric] is not None and r.get("knob") != "physical"),
                    key=lambda r: (r["time_s"], r[metric]))
    front, best = [], math.inf
    for row in scored:
        if row[metric] < best:
            front.append(row)
            best = row[metric]
    return front


def adaptive_saving(rows: list[dict]) -> dict | None:
    """The cheapest adaptive run at most as wrong (FLIP) as uniform n x n, and its share of the time."""
    uniform = [r for r in rows if r["knob"] == "aa" and r["n"] == ADAPTIVE_N]
    if not uniform:
        return None
    target = uniform[0]
    good = [r for r in rows if r["knob"] in ("adaptive", "recursive") and r["flip"] <= target["flip"]]
    if not good:
        return {"uniform_time_s": target["time_s"], "uniform_flip": target["flip"], "adaptive": None}
    best = min(good, key=lambda r: r["time_s"])
    return {"uniform_time_s": target["time_s"], "uniform_flip": target["flip"],
            "knob": best["knob"], "adaptive": best["value"], "adaptive_time_s": best["time_s"], "adaptive_flip": best["flip"],
            "share": best["time_s"] / target["time_s"], "refined": best["refined"],
            "pixels": best["width"] * best["height"]}


def describe_adaptive(saving: dict) -> str:
    second = (f", recursing above {RECURSE_FACTOR * saving['adaptive']:g}"
              if saving["knob"] == "recursive" else "")
    return f"Adaptive {ADAPTIVE_N}x{ADAPTIVE_N} at T = {saving['adaptive']:g}{second}"


def _cell(value, key: str) -> str:
    if value is None:
        return "–"
    if key in ("time_s", "compile_s"):
        return f"{value:.3f}"
    if key == "value":
        return f"{value:g}"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def markdown(report: dict) -> str:
    rows = report["runs"]
    keys = ("knob", "value", "time_s", "compile_s", "rays", "refined", *METRICS)
    lines = [f"# Accuracy against time: {report['scene']}",
             "",
             f"{report['width']}x{report['height']}, {report['variant']}, median of {report['repeat']} "
             f"warm renders; truth: {TRUTH['n']}x{TRUTH['n']} rays per pixel, max_depth "
             f"{TRUTH['max_depth']}, min_weight 0 ({report['truth']['time_s']:.2f} s). Defaults of the "
             f"scene: n {report['base']['n']}, max_depth {report['base']['max_depth']}, "
             f"min_weight {report['base']['min_weight']:g}.", ""]
    check = report.get("check")
    if check:
        lines += [f"Truth checked against the reference engine at {check['width']}x{check['height']}: "
                  f"FLIP {check['flip']:.4g}, ΔE2000 mean {check['de2000_mean']:.4g}, mean |diff| "
                  f"{check['mean_abs']:.3g}.", ""]
    lines.append("| " + " | ".join(keys) + " |")
    lines.append("|" + "---|" * len(keys))
    front = {(r["knob"], r["value"]) for r in pareto(rows)}
    for row in rows:
        mark = " *" if (row["knob"], row["value"]) in front else ""
        lines.append("| " + " | ".join(_cell(row[key], key) + (mark if key == "value" else "")
                                       for key in keys) + " |")
    lines += ["", "\\* on the Pareto front of FLIP against time."]
    physical = [r for r in rows if r["knob"] == "physical"]
    if physical:
        r = physical[0]
        lines += ["", f"The physical row is what Whitted's model leaves out (`whitted.physical`): Mitsuba's "
                      f"path tracer at {r['n']} jittered samples per pixel against a truth of its own, the "
                      f"whitted integrator at the truth's settings with the same light (falloff 1/d², the "
                      f"light times d0², and π d0² for the path tracer, d0 the median light distance of "
                      f"what the camera sees). Its error is the model's, not a knob's: indirect light "
                      f"against ambient, the glass's black shadow and the highlights' normalisation."]
    saving = adaptive_saving(rows)
    if saving:
        lines.append("")
        if saving["adaptive"] is None:
            lines.append(f"No adaptive threshold reached the FLIP of uniform {ADAPTIVE_N}x{ADAPTIVE_N} "
                         f"({saving['uniform_flip']:.4g}).")
        else:
            lines.append(f"{describe_adaptive(saving)} reaches the FLIP "
                         f"of uniform {ADAPTIVE_N}x{ADAPTIVE_N} ({saving['adaptive_flip']:.4g} <= "
                         f"{saving['uniform_flip']:.4g}) in {100 * saving['share']:.0f} % of its time "
                         f"({saving['adaptive_time_s']:.3f} s against {saving['uniform_time_s']:.3f} s), "
                         f"refining {saving['refined']} of {saving['pixels']} pixels.")
    return "\n".join(lines) + "\n"


def plot(report: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [r for r in report["runs"] if r["flip"] is not None and r["knob"] != "physical"]
    figure, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    for ax, metric, label in ((axes[0], "flip", "FLIP mean"), (axes[1], "de2000_mean", "ΔE2000 mean")):
        for knob in SWEEPS:
            series = [r for r in rows if r["knob"] == knob]
            if not series:
                continue
            ax.plot([r["time_s"] for r in series], [max(r[metric], 1e-6) for r in series],
                    marker="o", label=knob)
            for r in series:
                ax.annotate(f"{r['value']:g}", (r["time_s"], max(r[metric], 1e-6)), fontsize=7,
                            xytext=(3, 3), textcoords="offset points")
        front = pareto(rows, metric)
        ax.plot([r["time_s"] for r in front], [max(r[metric], 1e-6) for r in front], color="black",
                linestyle="--", linewidth=1, marker="s", markerfacecolor="none", markersize=10,
                label="Pareto front")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("warm render time (s)")
        ax.set_ylabel(f"{label} against the truth")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    figure.suptitle(f"{Path(report['scene']).name} at {report['width']}x{report['height']}: "
                    f"error against time, each knob alone")
    figure.tight_layout()
    figure.savefig(path, dpi=110, format="png")  # the name may be a temporary one
    plt.close(figure)


def write_files(report: dict, out: Path) -> list[Path]:
    """study.json, study.csv, study.md and study.png in ``out``, each written whole then renamed."""
    paths = []

    def atomic(name: str, write) -> None:
        target = out / name
        temp = out / f".{name}.partial"
        try:
            write(temp)
            temp.replace(target)
        finally:
            temp.unlink(missing_ok=True)
        paths.append(target)

    atomic("study.json", lambda p: p.write_text(json.dumps(report, indent=2) + "\n"))

    def write_csv(p: Path) -> None:
        with p.open("w", newline="") as stream:
            writer = csv.DictWriter(stream, fieldnames=COLUMNS)
            writer.writeheader()
            for row in report["runs"]:
                writer.writerow({key: ("" if row[key] is None else row[key]) for key in COLUMNS})

    atomic("study.csv", write_csv)
    atomic("study.md", lambda p: p.write_text(markdown(report)))
    atomic("study.png", lambda p: plot(report, p))
    return paths


# ---- The command -------------------------------------------------------------------------------

def add_parser(subparsers):
    parser = subparsers.add_parser("study", help="what each accuracy knob costs in time and buys in error")
    parser.add_argument("scene")
    parser.add_argument("--size", help="WIDTHxHEIGHT of the study (the film's aspect ratio; default the film's)")
    parser.add_argument("--out", default="out/study", help="folder for study.json/.csv/.md/.png")
    parser.add_argument("--repeat", type=int, default=3, help="warm renders per run (the median is kept)")
    parser.add_argument("--variant")
    parser.add_argument("--no-check", action="store_true",
                        help="skip the check of the truth against the reference engine")
    parser.add_argument("--physical-spp", type=int, default=PHYSICAL_SPP, metavar="N",
                        help="samples per pixel of the path tracer's row (what Whitted's model leaves "
                             "out); 0 leaves it out")
    return parser


def run(args) -> int:
    report = run_study(args.scene, size=args.size, out=Path(args.out), repeat=args.repeat,
                       variant=args.variant, check=not args.no_check, physical_spp=args.physical_spp)
    check = report["check"]
    if check:
        print(f"truth against the reference engine at {check['width']}x{check['height']}: FLIP "
              f"{check['flip']:.4g}, ΔE2000 mean {check['de2000_mean']:.4g}, mean |diff| {check['mean_abs']:.3g}")
    saving = adaptive_saving(report["runs"])
    if saving and saving["adaptive"] is not None:
        print(f"{describe_adaptive(saving)} reaches uniform "
              f"{ADAPTIVE_N}x{ADAPTIVE_N}'s FLIP in {100 * saving['share']:.0f} % of its time")
    print(f"wrote {', '.join(str(Path(args.out) / name) for name in ('study.json', 'study.csv', 'study.md', 'study.png'))}")
    return 0
