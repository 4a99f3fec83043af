"""The study's four files: study.json (one row per run), study.csv, study.md and study.png."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

from ...images.atomic import write_whole
from ...raykinds import RAY_KINDS
from .plan import ADAPTIVE_KNOBS, ADAPTIVE_N, SWEEPS, TRUTH
from .runs import METRICS

COLUMNS = (
    "knob",
    "value",
    "n",
    "max_depth",
    "min_weight",
    "width",
    "height",
    "refined",
    "time_s",
    "compile_s",
    "rays",
    *METRICS,
    *(f"rays_{kind}" for kind in RAY_KINDS),
)


def pareto(rows: list[dict], metric: str = "flip") -> list[dict]:
    """The rows no other row beats in both time and error (ties kept), fastest first (the
    physical model's row has a truth of its own and is left out)."""
    scored = sorted(
        (r for r in rows if r[metric] is not None and r.get("knob") != "physical"),
        key=lambda r: (r["time_s"], r[metric]),
    )
    front, best = [], math.inf
    for row in scored:
        if row[metric] < best:
            front.append(row)
            best = row[metric]
    return front


def against_uniform(rows: list[dict]) -> list[dict]:
    """Per adaptive knob: its cheapest run at most as wrong (FLIP) as uniform 4 x 4, and that
    run's share of uniform 4 x 4's time (over 1: it costs more than uniform for that error), or
    None where no run of the knob reaches that error."""
    uniform = [r for r in rows if r["knob"] == "aa" and r["n"] == ADAPTIVE_N]
    if not uniform:
        return []
    target = uniform[0]
    out = []
    for knob in ADAPTIVE_KNOBS:
        series = [r for r in rows if r["knob"] == knob]
        if not series:
            continue
        good = [r for r in series if r["flip"] <= target["flip"]]
        best = min(good, key=lambda r: r["time_s"]) if good else None
        out.append(
            {
                "knob": knob,
                "uniform_time_s": target["time_s"],
                "uniform_flip": target["flip"],
                "run": best,
                "share": best["time_s"] / target["time_s"] if best else None,
            }
        )
    return out


def adaptive_saving(rows: list[dict]) -> dict | None:
    """The cheapest adaptive run (any knob) at most as wrong as uniform 4 x 4 (see
    `against_uniform`), or {"adaptive": None, ...} where none is."""
    verdicts = against_uniform(rows)
    if not verdicts:
        return None
    reached = [v for v in verdicts if v["run"] is not None]
    first = verdicts[0]
    if not reached:
        return {"uniform_time_s": first["uniform_time_s"], "uniform_flip": first["uniform_flip"], "adaptive": None}
    best = min(reached, key=lambda v: v["run"]["time_s"])
    run = best["run"]
    return {
        "uniform_time_s": best["uniform_time_s"],
        "uniform_flip": best["uniform_flip"],
        "knob": best["knob"],
        "adaptive": run["value"],
        "adaptive_time_s": run["time_s"],
        "adaptive_flip": run["flip"],
        "share": best["share"],
        "refined": run["refined"],
        "pixels": run["width"] * run["height"],
    }


def describe_adaptive(saving: dict) -> str:
    return f"{saving['knob']} at T = {saving['adaptive']:g}"


def verdict_lines(rows: list[dict]) -> list[str]:
    """What each adaptive knob buys against uniform 4 x 4, in plain words."""
    lines = []
    for v in against_uniform(rows):
        n = ADAPTIVE_N
        if v["run"] is None:
            lines.append(f"- {v['knob']}: no threshold reaches uniform {n}x{n}'s FLIP ({v['uniform_flip']:.4g}).")
        elif v["share"] <= 1:
            lines.append(
                f"- {v['knob']}: T = {v['run']['value']:g} reaches uniform {n}x{n}'s FLIP "
                f"({v['run']['flip']:.4g} <= {v['uniform_flip']:.4g}) in {100 * v['share']:.0f} % "
                f"of its time ({v['run']['time_s']:.3f} s against {v['uniform_time_s']:.3f} s)."
            )
        else:
            lines.append(
                f"- {v['knob']}: costs more than uniform {n}x{n} for the same error: its "
                f"cheapest run that reaches it (T = {v['run']['value']:g}) takes "
                f"{v['share']:.2f} times as long ({v['run']['time_s']:.3f} s against "
                f"{v['uniform_time_s']:.3f} s)."
            )
    return lines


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
    lines = [
        f"# Accuracy against time: {report['scene']}",
        "",
        f"{report['width']}x{report['height']}, {report['variant']}, median of {report['repeat']} "
        f"warm renders; truth: {TRUTH['n']}x{TRUTH['n']} rays per pixel, max_depth "
        f"{TRUTH['max_depth']}, min_weight 0 ({report['truth']['time_s']:.2f} s). Defaults of the "
        f"scene: n {report['base']['n']}, max_depth {report['base']['max_depth']}, "
        f"min_weight {report['base']['min_weight']:g}.",
        "",
    ]
    check = report.get("check")
    if check:
        lines += [
            f"Truth checked against the reference engine at {check['width']}x{check['height']}: "
            f"FLIP {check['flip']:.4g}, ΔE2000 mean {check['de2000_mean']:.4g}, mean |diff| "
            f"{check['mean_abs']:.3g}.",
            "",
        ]
    lines.append("| " + " | ".join(keys) + " |")
    lines.append("|" + "---|" * len(keys))
    front = {(r["knob"], r["value"]) for r in pareto(rows)}
    for row in rows:
        mark = " *" if (row["knob"], row["value"]) in front else ""
        lines.append("| " + " | ".join(_cell(row[key], key) + (mark if key == "value" else "") for key in keys) + " |")
    lines += ["", "\\* on the Pareto front of FLIP against time."]
    physical = [r for r in rows if r["knob"] == "physical"]
    if physical:
        r = physical[0]
        lines += [
            "",
            f"The physical row is what Whitted's model leaves out (`whitted.tools.physical`): Mitsuba's "
            f"volpath at {r['n']} jittered samples per pixel against a truth of its own, the "
            f"whitted integrator in Mitsuba's units (no ambient, depth 16, 16x16 rays) with the "
            f"same light (its intensity times π d0², d0 the median light distance of what the "
            f"camera sees). Its error is the model's, not a knob's: the indirect light and "
            f"glossy paths that Whitted's branches do not follow.",
        ]
    verdicts = verdict_lines(rows)
    if verdicts:
        lines += ["", f"Against uniform {ADAPTIVE_N}x{ADAPTIVE_N}, each adaptive knob:", "", *verdicts]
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
            ax.plot(
                [r["time_s"] for r in series],
                [max(r[metric], 1e-6) for r in series],
                marker="o",
                markersize=4,
                label=knob,
            )
        front = pareto(rows, metric)
        labelled: list[tuple[float, float]] = []
        for r in front:  # only the Pareto points are labelled; the legend names the rest
            at = (math.log10(r["time_s"]), math.log10(max(r[metric], 1e-6)))
            if any(abs(at[0] - x) < 0.12 and abs(at[1] - y) < 0.06 for x, y in labelled):
                continue  # a label there already: this one would be written on top of it
            labelled.append(at)
            ax.annotate(
                f"{r['knob']} {r['value']:.3g}",
                (r["time_s"], max(r[metric], 1e-6)),
                fontsize=6.5,
                xytext=(4, 4),
                textcoords="offset points",
            )
        ax.plot(
            [r["time_s"] for r in front],
            [max(r[metric], 1e-6) for r in front],
            color="black",
            linestyle="--",
            linewidth=1,
            marker="s",
            markerfacecolor="none",
            markersize=10,
            label="Pareto front",
        )
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("warm render time (s)")
        ax.set_ylabel(f"{label} against the truth")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7, ncol=2)
    figure.suptitle(
        f"{Path(report['scene']).name} at {report['width']}x{report['height']}: error against time, each knob alone"
    )
    figure.tight_layout()
    figure.savefig(path, dpi=110, format="png")  # the name may be a temporary one
    plt.close(figure)


def write_files(report: dict, out: Path) -> list[Path]:
    """study.json, study.csv, study.md and study.png in ``out``, all written whole (`whitted.images.atomic`)."""

    def write_csv(path: Path) -> None:
        with path.open("w", newline="") as stream:
            writer = csv.DictWriter(stream, fieldnames=COLUMNS)
            writer.writeheader()
            for row in report["runs"]:
                writer.writerow({key: ("" if row[key] is None else row[key]) for key in COLUMNS})

    return write_whole(
        {
            out / "study.json": lambda path: path.write_text(json.dumps(report, indent=2) + "\n"),
            out / "study.csv": write_csv,
            out / "study.md": lambda path: path.write_text(markdown(report)),
            out / "study.png": lambda path: plot(report, path),
        },
        what=str(out),
    )
