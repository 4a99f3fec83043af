"""Write the generated hard cases of scenes/mitsuba/hard (the others there are written by hand).

- two_hundred_lights.xml: 200 point lights on a golden-angle spiral above a diffuse floor with a
  diffuse, a mirror and a glass sphere, in Mitsuba's units.

The lights are written in a fixed order with fixed colours (no randomness): running it again
writes the same file. Run it again after changing it: `python scripts/make_mitsuba_hard_cases.py`.
"""

from __future__ import annotations

import math
from pathlib import Path

HARD = Path(__file__).resolve().parent.parent / "scenes" / "mitsuba" / "hard"
LIGHTS = 200
GOLDEN_ANGLE = math.pi * (3 - math.sqrt(5))


def lights(count: int = LIGHTS) -> list[tuple[tuple[float, float, float], tuple[float, float, float]]]:
    """(position, rgb intensity) of each light: a spiral of radius up to 4 at heights 1.5 to 3.5,
    the total intensity ~ 30 whatever the count (each light 1/count of it, tinted by its angle)."""
    result = []
    for i in range(count):
        r = 4.0 * math.sqrt((i + 0.5) / count)
        angle = i * GOLDEN_ANGLE
        position = (r * math.cos(angle), 1.5 + 2.0 * ((i * 7) % count) / count, -4.0 + r * math.sin(angle))
        tint = tuple(0.6 + 0.4 * math.cos(angle + k * 2 * math.pi / 3) for k in range(3))
        result.append((position, tuple(30.0 / count * t for t in tint)))
    return result


def two_hundred_lights() -> str:
    emitters = "\n".join(
        f'    <emitter type="point"><point name="position" x="{p[0]:.6f}" y="{p[1]:.6f}" z="{p[2]:.6f}"/>'
        f'<rgb name="intensity" value="{c[0]:.6f}, {c[1]:.6f}, {c[2]:.6f}"/></emitter>'
        for p, c in lights()
    )
    return f"""<?xml version="1.0" encoding="utf-8"?>
<!-- whitted-mitsuba hard case: {LIGHTS} point lights (written by scripts/make_mitsuba_hard_cases.py:
     a golden-angle spiral above the floor, each light 1/{LIGHTS} of the total intensity). Every
     hit of the Whitted tree (floor, diffuse ball, mirror ball, glass ball and what they show) sums
     all {LIGHTS} lights, one shadow ray each, inside one symbolic loop: the kernel's size does not
     grow with the number of lights. The image is linear in the lights: it equals the sum of the
     renders of the scene with the lights split in two halves, to float precision; it is finite,
     and its compile and render times are printed by tests/test_mitsuba_hard_cases.py. -->
<scene version="3.0.0">
    <default name="width" value="33"/>
    <default name="height" value="33"/>
    <default name="spp" value="1"/>
    <default name="max_depth" value="6"/>

    <integrator type="whitted">
        <string name="units" value="mitsuba"/>
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="0, 3, 3" target="0, 0.5, -4" up="0, 1, 0"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
        <sampler type="stratified">
            <integer name="sample_count" value="$spp"/>
            <boolean name="jitter" value="false"/>
        </sampler>
    </sensor>

    <!-- the floor, y = 0 -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="12"/> <rotate x="1" angle="-90"/> <translate z="-4"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="diffuse_ball">
        <point name="center" x="-1.6" y="0.8" z="-4"/>
        <float name="radius" value="0.8"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.4, 0.3"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="mirror_ball">
        <point name="center" x="0.3" y="0.7" z="-5"/>
        <float name="radius" value="0.7"/>
        <bsdf type="conductor">
            <string name="material" value="Al"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="glass_ball">
        <point name="center" x="1.5" y="0.6" z="-3"/>
        <float name="radius" value="0.6"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1"/>
        </bsdf>
    </shape>

    <!-- the lights -->
{emitters}
</scene>
"""


def main() -> None:
    HARD.mkdir(parents=True, exist_ok=True)
    path = HARD / "two_hundred_lights.xml"
    path.write_text(two_hundred_lights())
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
