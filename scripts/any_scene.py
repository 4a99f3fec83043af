"""Any Mitsuba scene under `whitted`: the Cornell box with Whitted's spheres by whitted and by path.

    .venv/bin/python scripts/any_scene.py [SCENE] [--size 256x256] [--spp 64] [--path-spp 1024]
                                          [--figure docs/cornell.png] [--no-direct]

Renders SCENE (default scenes/mitsuba/cornell_spheres.xml) with its whitted integrator (Mitsuba's
units, max_depth D = 8) and with Mitsuba's path at max_depth D + 1 (path samples emitters at
hits 1 .. M - 1, whitted at 1 .. D: path at D + 1 covers every path of whitted at D), writes the
figure (whitted | path | path - whitted, each titled with its spp and time) and prints the table
(integrator, spp, time, mean radiance) as Markdown.

Then (unless --no-direct) the figures of the comparison with `direct` for each scene of
scenes/mitsuba/ and for mi.cornell_box(): whitted at max_depth 1 (shadow_mode opaque, 4 emitter
samples) against direct with emitter sampling only (1 sample: Mitsuba 3.9's direct counts a
delta light once per emitter sample, mitsuba3 issue #1861), 16 independent renders of each at
32 x 32 (materials.xml 64 x 24), 16 spp: the image means, their difference, its standard error
and the difference in standard errors. Nothing is asserted here: tests/test_against_mitsuba.py
checks these.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
SCENES = ROOT / "scenes" / "mitsuba"
SEEDS = 16


def render(scene, integrator, spp: int, seed: int = 0):
    """(image as float64 (H, W, 3), seconds: the whole mi.render, kernel compilation included)."""
    import mitsuba as mi

    start = time.perf_counter()
    image = mi.render(scene, integrator=integrator, spp=spp, seed=seed)
    image = np.array(image, dtype=np.float64)[..., :3]  # np.array waits for the kernel
    return image, time.perf_counter() - start


def figure(panels: list, path: Path) -> None:
    """whitted | path | path - whitted (luminance, a diverging map centred on 0), titled."""
    import matplotlib

    matplotlib.use("Agg")
    from whitted.images.colour import linear_to_srgb

    import matplotlib.pyplot as plt

    (ours, our_title), (theirs, their_title) = panels
    difference = (theirs - ours) @ np.array([0.2126, 0.7152, 0.0722])  # luminance (linear)
    limit = float(np.percentile(np.abs(difference), 99.5)) or 1.0
    fig, axes = plt.subplots(1, 3, figsize=(13.5, 4.9))
    for axis, image, title in ((axes[0], ours, our_title), (axes[1], theirs, their_title)):
        axis.imshow(linear_to_srgb(image), interpolation="nearest")
        axis.set_title(title, fontsize=10)
        axis.axis("off")
    shown = axes[2].imshow(difference, cmap="RdBu_r", vmin=-limit, vmax=limit, interpolation="nearest")
    axes[2].set_title(
        f"path − whitted (luminance, linear)\nmean {difference.mean():.4f}: what Whitted leaves out", fontsize=10
    )
    axes[2].axis("off")
    fig.colorbar(shown, ax=axes[2], fraction=0.046, pad=0.03)
    fig.tight_layout()
    fig.savefig(path, dpi=90, format="png")
    plt.close(fig)


def direct_figures() -> list[dict]:
    """Per scene: whitted at depth 1 against direct with emitter sampling only (see the manual)."""
    import mitsuba as mi

    whitted = mi.load_dict(
        {"type": "whitted", "units": "mitsuba", "max_depth": 1, "shadow_mode": "opaque", "emitter_samples": 4}
    )
    direct = mi.load_dict({"type": "direct", "emitter_samples": 1, "bsdf_samples": 0})
    box = mi.cornell_box()
    box["sensor"]["film"]["width"] = box["sensor"]["film"]["height"] = 32
    scenes = {"mi.cornell_box()": mi.load_dict(box, parallel=False)}
    for path in sorted(SCENES.glob("*.xml")):
        size = (64, 24) if path.name == "materials.xml" else (32, 32)
        scenes[path.name] = mi.load_file(str(path), parallel=False, width=size[0], height=size[1], spp=16)
    rows = []
    for name, scene in scenes.items():
        means = {}
        for label, integrator, first in (("whitted", whitted, 0), ("direct", direct, 1000)):
            start = time.perf_counter()
            means[label] = np.array([render(scene, integrator, 16, first + k)[0].mean() for k in range(SEEDS)])
            means[label + "_s"] = time.perf_counter() - start
        ours, theirs = means["whitted"], means["direct"]
        difference = ours.mean() - theirs.mean()
        error = float(np.sqrt(ours.var(ddof=1) / SEEDS + theirs.var(ddof=1) / SEEDS))
        rows.append(
            dict(
                scene=name,
                whitted=ours.mean(),
                direct=theirs.mean(),
                difference=difference,
                error=error,
                z=difference / error,
                whitted_s=means["whitted_s"],
                direct_s=means["direct_s"],
            )
        )
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene", nargs="?", default=str(SCENES / "cornell_spheres.xml"))
    parser.add_argument("--size", default="256x256", help="WIDTHxHEIGHT, pixels")
    parser.add_argument("--spp", type=int, default=64, help="whitted's samples per pixel")
    parser.add_argument("--path-spp", type=int, default=1024, help="path's samples per pixel")
    parser.add_argument("--figure", default=str(ROOT / "docs" / "cornell.png"))
    parser.add_argument("--no-direct", action="store_true", help="skip the comparison with direct")
    args = parser.parse_args()

    import whitted

    import mitsuba as mi

    whitted.register("llvm_ad_rgb")
    width, height = (int(part) for part in args.size.lower().split("x"))
    scene = mi.load_file(args.scene, parallel=False, width=width, height=height, spp=args.spp)
    ours = scene.integrator()
    depth = ours.max_depth
    path = mi.load_dict({"type": "path", "max_depth": depth + 1})
    our_image, our_s = render(scene, ours, args.spp)
    their_image, their_s = render(scene, path, args.path_spp)

    print(f"{Path(args.scene).name} at {width}x{height}, llvm_ad_rgb, times with kernel compilation\n")
    print("| integrator | max_depth | spp | time (s) | mean radiance |")
    print("|---|---|---|---|---|")
    print(f"| whitted (units mitsuba) | {depth} | {args.spp} | {our_s:.2f} | {our_image.mean():.4f} |")
    print(f"| path | {depth + 1} | {args.path_spp} | {their_s:.2f} | {their_image.mean():.4f} |")
    print(
        f"\npath - whitted: mean {(their_image - our_image).mean():.4f} "
        f"({(their_image - our_image).mean() / their_image.mean():.1%} of path's)"
    )

    out = Path(args.figure)
    out.parent.mkdir(parents=True, exist_ok=True)
    figure(
        [
            (our_image, f"whitted (units mitsuba), depth {depth}\n{args.spp} spp, {our_s:.2f} s"),
            (their_image, f"path, depth {depth + 1}\n{args.path_spp} spp, {their_s:.1f} s"),
        ],
        out,
    )
    print(f"wrote {out}")

    if not args.no_direct:
        print(
            f"\nwhitted at max_depth 1 against direct (emitter sampling only), {SEEDS} renders "
            f"of each at 16 spp, image means:\n"
        )
        print("| scene | whitted | direct | difference | standard error | z | time (s) whitted / direct |")
        print("|---|---|---|---|---|---|---|")
        for row in direct_figures():
            print(
                f"| {row['scene']} | {row['whitted']:.5f} | {row['direct']:.5f} | "
                f"{row['difference']:+.2e} | {row['error']:.2e} | {row['z']:+.2f} | "
                f"{row['whitted_s']:.2f} / {row['direct_s']:.2f} |"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
