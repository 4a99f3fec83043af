"""What the image split by effect costs: the brief at 1024 x 1024 (4 spp) rendered with and
without the whitted integrator's ``layers``, and a scene with fewer effects (stage 02: two
layers), warm renders, the median of --repeat. Prints a table; asserts nothing
(tests/integrators/test_layers.py tests the layers).

    python scripts/layers_benchmark.py [--size 1024] [--repeat 3] [--variant llvm_ad_rgb]
"""

from __future__ import annotations

import argparse
import statistics
import time


def timed(scene, integrator, repeat: int) -> tuple[float, float]:
    """(first render's seconds: compile included, median warm render's seconds)."""
    import drjit as dr
    import mitsuba as mi

    times = []
    for _ in range(repeat + 1):
        start = time.perf_counter()
        image = mi.render(scene, integrator=integrator)
        dr.eval(image)
        dr.sync_thread()
        times.append(time.perf_counter() - start)
    return times[0], statistics.median(times[1:])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--variant", default="llvm_ad_rgb")
    args = parser.parse_args()

    import whitted
    from whitted import load_file
    from whitted.scene.shipped import resolve

    import mitsuba as mi

    whitted.register(args.variant)
    print(f"{args.size}x{args.size}, {args.variant}, median of {args.repeat} warm renders")
    print(f"{'scene':<22} {'layers':<7} {'AOV channels':>12} {'first (s)':>10} {'warm (s)':>9}")
    for name in ("brief", "stages/02_diffuse"):
        scene = load_file(resolve(name), width=args.size, height=args.size)
        plain = scene.integrator()
        layered = mi.load_dict({**plain.settings(), "layers": True})
        for label, integrator in (("off", plain), ("on", layered)):
            first, warm = timed(scene, integrator, args.repeat)
            integrator.prepare(scene)
            print(f"{name:<22} {label:<7} {len(integrator.aov_names()):>12} {first:>10.2f} {warm:>9.2f}")


if __name__ == "__main__":
    main()
