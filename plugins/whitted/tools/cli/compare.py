"""``whitted compare``: the error metrics between two renders, EXR or PNG
(`whitted.tools.compare`); exit status 1 where a ``--max-*`` limit is exceeded."""

from __future__ import annotations

import argparse
import sys

from ...errors import WhittedError
from .running import done, require


def add_parser(commands, name: str, summary: str) -> argparse.ArgumentParser:
    compare = commands.add_parser(
        name,
        help=summary,
        description="Compare two images of one size, each a linear EXR or an 8-bit sRGB PNG (decoded "
        "to linear): A is the reference, B the test.",
    )
    compare.add_argument("a", metavar="A", help="reference image (.exr or .png)")
    compare.add_argument("b", metavar="B", help="image to compare with it (.exr or .png)")
    compare.add_argument("--json", action="store_true", help="print the metrics as JSON")
    compare.add_argument("--map", metavar="OUT.png", help="write the per-pixel FLIP error as a heat-map PNG")
    compare.add_argument("--max-flip", type=float, metavar="X", help="exit status 1 when the mean FLIP error exceeds X")
    compare.add_argument(
        "--max-de", type=float, metavar="X", help="exit status 1 when the mean CIEDE2000 difference exceeds X"
    )
    return compare


def _limit(value, option: str):
    import math

    if value is None:
        return None
    if not math.isfinite(value) or value < 0:
        raise WhittedError(f"{option} {value}: must be a number >= 0")
    return value


def run(args) -> int:
    """Print the metrics; 0, or 1 when a --max-* limit is exceeded."""
    import json

    require("flip_evaluator", "colour")
    from ..compare import LABELS, METRICS, check_map_path, compare_files, format_value, write_heat_map

    limits = {
        "flip_mean": ("--max-flip", _limit(args.max_flip, "--max-flip")),
        "de2000_mean": ("--max-de", _limit(args.max_de, "--max-de")),
    }
    map_path = check_map_path(args.map) if args.map else None
    result, a, b = compare_files(args.a, args.b, with_images=True)
    metrics = {key: result[key] for key in METRICS}
    exceeded = [
        f"{key} {metrics[key]:.6g} > {option} {limit:g}"
        for key, (option, limit) in limits.items()
        if limit is not None and metrics[key] > limit
    ]
    if metrics["nonfinite"] and any(limit is not None for _, limit in limits.values()):
        exceeded.append(f"nonfinite {metrics['nonfinite']}: NaN or infinite pixels")
    if map_path is not None:
        write_heat_map(map_path, a, b)
    done()

    if args.json:
        report = {
            "a": str(args.a),
            "b": str(args.b),
            "width": int(a.shape[1]),
            "height": int(a.shape[0]),
            **metrics,
            "exceeded": exceeded,
        }
        if map_path is not None:
            report["map"] = str(map_path)
        print(json.dumps(report, indent=2))
        for line in exceeded:
            print(f"whitted: compare: exceeded: {line}", file=sys.stderr)
    else:
        print(f"A: {args.a}\nB: {args.b}\n{a.shape[1]}x{a.shape[0]} pixels")
        width = max(len(label) for label in LABELS.values())
        for key in METRICS:
            print(f"  {LABELS[key]:<{width}}  {format_value(key, metrics[key])}")
        if map_path is not None:
            print(f"wrote {map_path}")
        for line in exceeded:
            print(f"exceeded: {line}")
    return 1 if exceeded else 0
