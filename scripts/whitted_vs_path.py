"""What Whitted's model leaves out: a scene by `whitted` and by a path tracer (whitted.tools.physical).

    .venv/bin/python scripts/whitted_vs_path.py [SCENE] [--size 512x512] [--spp 1024]
                                                [--integrator path] [--figure docs/whitted_vs_path.png]

Prints the times and the metrics of the comparison as a Markdown table and writes the picture
(brief | whitted in Mitsuba's units | volpath with the same light | FLIP heat map). Nothing is
asserted here: tests/test_against_mitsuba.py checks that whitted is the part of the path space
it claims to be.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene", nargs="?", default=str(ROOT / "scenes" / "brief.xml"))
    parser.add_argument("--size", default="512x512")
    parser.add_argument("--spp", type=int, default=1024)
    parser.add_argument("--integrator", help="the path tracer (default volpath:max_depth=17)")
    parser.add_argument("--figure", default=str(ROOT / "out" / "whitted_vs_path.png"))
    args = parser.parse_args()

    from whitted.tools.physical import compare_models, figure

    results = compare_models(
        args.scene,
        size=args.size,
        spp=args.spp,
        integrator=args.integrator,
        echo=lambda line: print(line, file=sys.stderr),
    )
    m, f = results["metrics"], results["falloff_metrics"]
    name = results["integrator"]
    print(f"{Path(args.scene).name} at {args.size}; light scaled by pi d0^2, d0 = {results['d0']:.1f}\n")
    print("| images | FLIP | ΔE2000 mean | ΔE2000 p99 | RMSE | time (s) |")
    print("|---|---|---|---|---|---|")
    print(
        f"| whitted (brief's units) vs whitted (Mitsuba's units) | {f['flip_mean']:.4f} | "
        f"{f['de2000_mean']:.3f} | {f['de2000_p99']:.2f} | {f['rmse']:.4f} | "
        f"{results['brief_s']:.2f} / {results['whitted_s']:.2f} |"
    )
    print(
        f"| whitted (Mitsuba's units) vs {name} {args.spp} spp | {m['flip_mean']:.4f} | "
        f"{m['de2000_mean']:.3f} | {m['de2000_p99']:.2f} | {m['rmse']:.4f} | "
        f"{results['whitted_s']:.2f} / {results['path_s']:.1f} |"
    )
    print(
        f"\nmean radiance: {name} {results['path_mean']:.5f}, of which whitted leaves out "
        f"{results['left_out']:.5f} ({100 * results['left_out'] / results['path_mean']:.1f} %)"
    )
    Path(args.figure).parent.mkdir(parents=True, exist_ok=True)
    figure(results, args.figure)
    print(f"\nwrote {args.figure}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
