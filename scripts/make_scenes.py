"""Write the feature-stage scenes (scenes/stages/*.xml) and the brief scenes (scenes/brief*.xml).

The brief's scene grows in stages, each adding one thing to the one before it, in the brief's
order. The XML files are what users read and render; this script only keeps them consistent
(one layout, one material list). Edit it and run `python scripts/make_scenes.py`; a test checks
that the committed files are what it writes.

Layout (world units, as a graphics course has it): the camera at the origin looking down -z,
a floor at y = -15 from z = -10 to -200, the point light at (15, 20, -20).
"""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent / "scenes"

# (file name, title: what the stage adds)
STAGES = [
    ("01_flat", "object colours only: no light, ambient 1 (the scene before lighting)"),
    ("02_diffuse", "one point light at (15, 20, -20): ambient 0.2 + Lambert diffuse, no shadows"),
    ("03_specular", "Phong specular highlights (ks = 1, exponent 50) on the spheres"),
    ("04_shadows", "hard shadows: a shadow ray toward the light from every hit"),
    ("05_cube", "an orange cube made of six rectangles"),
    ("06_floor_texture", "the floor textured by the brief's planar mapping"),
    ("07_mirror_sphere", "the big sphere becomes a reflective grey mirror"),
    ("08_refraction", "a glass sphere (ior 1.5): refraction through both interfaces, Fresnel split"),
    ("09_checker", "a side wall with the brief's procedural pattern ((int(y) + int(z)) % 2)"),
    ("10_transparent", "a pass-through transparent green sphere (rays go straight through)"),
    ("11_sphere_texture", "a sphere with an image texture by the brief's asin mapping"),
    ("12_antialiasing", "2x2 supersampling at the quarter-cell centres"),
    ("13_tinted_shadows", "tinted shadows: the transparent sphere and the glass cast dimmer, coloured shadows"),
]


def stage_index(name: str) -> int:
    return [stage for stage, _ in STAGES].index(name) + 1


def header(title: str, comment: str, spp: int, shadow_mode: str, ambient: str, shadows: bool) -> str:
    return f"""<?xml version="1.0" encoding="utf-8"?>
<!-- {title}
     {comment} -->
<scene version="3.0.0">
    <default name="width" value="512"/>
    <default name="height" value="512"/>
    <default name="spp" value="{spp}"/>
    <default name="max_depth" value="6"/>

    <integrator type="whitted">
        <integer name="max_depth" value="$max_depth"/>
        <rgb name="ambient" value="{ambient}"/>
        <boolean name="shadows" value="{'true' if shadows else 'false'}"/>
        <string name="shadow_mode" value="{shadow_mode}"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0, 0" target="0, -0.22, -1" up="0, 1, 0"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
        <!-- spp = n x n rays per pixel at the centres of an n x n grid of sub-cells -->
        <sampler type="stratified">
            <integer name="sample_count" value="$spp"/>
            <boolean name="jitter" value="false"/>
        </sampler>
    </sensor>
"""


LIGHT = """
    <emitter type="point">
        <point name="position" x="15" y="20" z="-20"/>
        <rgb name="intensity" value="1"/>
    </emitter>
"""


def phong(id_: str, kd: str, ks: str, extra: str = "") -> str:
    return f"""
    <bsdf type="phong" id="{id_}">
        <rgb name="diffuse_reflectance" value="{kd}"/>
        <rgb name="specular_reflectance" value="{ks}"/>
        <float name="exponent" value="50"/>{extra}
    </bsdf>
"""


def sphere(comment: str, center: tuple, radius: float, material: str) -> str:
    x, y, z = center
    return f"""
    <!-- {comment} -->
    <shape type="sphere">
        <point name="center" x="{x}" y="{y}" z="{z}"/>
        <float name="radius" value="{radius}"/>
        <ref id="{material}"/>
    </shape>
"""


def rectangle(transform: str, material: str, indent: str = "    ") -> str:
    return f"""{indent}<shape type="rectangle">
{indent}    <transform name="to_world">
{indent}        {transform}
{indent}    </transform>
{indent}    <ref id="{material}"/>
{indent}</shape>
"""


FLOOR_TRANSFORM = ('<scale x="25" y="95" z="1"/> <rotate x="1" angle="-90"/> '
                   '<translate x="0" y="-15" z="-105"/>')
WALL_TRANSFORM = ('<scale x="70" y="12.5" z="1"/> <rotate y="1" angle="90"/> '
                  '<translate x="-25" y="-2.5" z="-130"/>')

# The cube: the six faces of [-1, 1]^3, each a rectangle turned outward, then scaled by 4,
# turned 30 degrees about y and moved to (13, -11, -95): it stands on the floor.
CUBE_FACES = [
    ("+z", '<translate z="1"/>'),
    ("-z", '<rotate y="1" angle="180"/> <translate z="-1"/>'),
    ("+x", '<rotate y="1" angle="90"/> <translate x="1"/>'),
    ("-x", '<rotate y="1" angle="-90"/> <translate x="-1"/>'),
    ("+y", '<rotate x="1" angle="-90"/> <translate y="1"/>'),
    ("-y", '<rotate x="1" angle="90"/> <translate y="-1"/>'),
]
CUBE_PLACE = '<scale value="4"/> <rotate y="1" angle="30"/> <translate x="13" y="-11" z="-95"/>'


# Each face reaches 1e-5 past the cube's edges (scaled by 1.00001 in its own plane): Mitsuba's
# rectangles are not watertight, and a ray exactly through an edge slipped between two faces.
CUBE_OVERLAP = '<scale x="1.00001" y="1.00001"/>'


def cube() -> str:
    faces = "".join(
        f"    <!-- cube face {label} -->\n" + rectangle(f"{CUBE_OVERLAP} {face} {CUBE_PLACE}", "orange")
        for label, face in CUBE_FACES)
    return ("\n    <!-- The orange cube: six rectangles, each reaching 1e-5 past the edges so that no ray "
            "slips between two -->\n" + faces)


def stage_scene(k: int, shadow_mode: str | None = None) -> str:
    """The XML of stage k (1-based); ``shadow_mode`` overrides the stage's own."""
    name, title = STAGES[k - 1]
    lit = k >= 2
    specular = "1" if k >= 3 else "0"
    mode = shadow_mode or ("tinted" if k >= 13 else "opaque")
    comment = f"Stage {k} of {len(STAGES)}: {title}."
    xml = header(f"whitted-mitsuba: {name}", comment, spp=4 if k >= 12 else 1, shadow_mode=mode,
                 ambient="0.2" if lit else "1", shadows=k >= 4)
    if lit:
        xml += LIGHT

    # ---- Materials ----
    if k >= 6:
        xml += """
    <!-- The brief's planar floor mapping: s = (x - a1) / (a2 - a1), t = (z - b1) / (b2 - b1) -->
    <bsdf type="phong" id="floor">
        <texture type="planar" name="diffuse_reflectance">
            <string name="axes" value="xz"/>
            <point name="min" x="-25" y="-200" z="0"/>
            <point name="max" x="-5" y="-180" z="0"/>
            <string name="filename" value="../textures/floor.png"/>
        </texture>
        <rgb name="specular_reflectance" value="0"/>
    </bsdf>
"""
    else:
        xml += phong("floor", "0.6, 0.6, 0.6", "0")
    if k >= 7:
        xml += phong("big", "0.15, 0.15, 0.15", specular, """
        <rgb name="reflectivity" value="0.8"/>""")
    else:
        xml += phong("big", "0.1, 0.2, 0.9", specular)
    xml += phong("red", "0.9, 0.1, 0.1", specular)
    if k >= 5:
        xml += phong("orange", "1, 0.5, 0", specular)
    if k >= 8:
        xml += """
    <!-- Glass: black itself, all its look from the Fresnel-weighted reflected and refracted rays -->
    <bsdf type="dielectric" id="glass">
        <float name="int_ior" value="1.5"/>
        <float name="ext_ior" value="1.0"/>
    </bsdf>
"""
    if k >= 9:
        xml += """
    <!-- The brief's procedural pattern: ((int(y) + int(z)) % 2 == 0) ? black : (0.8, 0, 0.8) -->
    <bsdf type="phong" id="pattern">
        <texture type="checker3d" name="diffuse_reflectance">
            <string name="axes" value="yz"/>
            <string name="rounding" value="trunc"/>
        </texture>
        <rgb name="specular_reflectance" value="0"/>
    </bsdf>
"""
    if k >= 10:
        xml += """
    <!-- Pass-through transparency: 70 % of green light goes straight through, unbent -->
    <bsdf type="passthrough" id="clear_green">
        <rgb name="transmittance" value="0.3, 0.7, 0.3"/>
        <bsdf type="phong">
            <rgb name="diffuse_reflectance" value="0.1, 0.5, 0.1"/>
            <rgb name="specular_reflectance" value="1"/>
        </bsdf>
    </bsdf>
"""
    if k >= 11:
        xml += """
    <!-- The brief's sphere mapping: s = asin(n.x) / pi + 0.5, t = asin(n.y) / pi + 0.5 -->
    <bsdf type="phong" id="globe">
        <texture type="spheremap" name="diffuse_reflectance">
            <string name="filename" value="../textures/globe.png"/>
        </texture>
        <rgb name="specular_reflectance" value="1"/>
        <float name="exponent" value="50"/>
        <rgb name="reflectivity" value="0.2"/>
    </bsdf>
"""

    # ---- Shapes ----
    xml += "\n    <!-- The floor, y = -15 -->\n" + rectangle(FLOOR_TRANSFORM, "floor")
    xml += sphere("The big sphere", (-3, -2, -120), 13, "big")
    xml += sphere("A small red sphere", (-19, -11, -95), 4, "red")
    if k >= 5:
        xml += cube()
    if k >= 8:
        xml += sphere("The glass sphere", (3, -10, -60), 5, "glass")
    if k >= 9:
        xml += "\n    <!-- The side wall, x = -25, with the procedural pattern -->\n" + rectangle(
            WALL_TRANSFORM, "pattern")
    if k >= 10:
        xml += sphere("The transparent sphere", (11, -8, -72), 4.5, "clear_green")
    if k >= 11:
        xml += sphere("The textured sphere", (-8, -10, -55), 4.5, "globe")
    return xml + "</scene>\n"


def main() -> None:
    stages = ROOT / "stages"
    stages.mkdir(parents=True, exist_ok=True)
    outputs = {stages / f"{name}.xml": stage_scene(k) for k, (name, _) in enumerate(STAGES, 1)}
    last = len(STAGES)
    for name, mode, note in (("brief", "tinted", "the whole brief, with tinted shadows"),
                             ("brief_original", "opaque",
                              "the whole brief with opaque shadows, as the student had it")):
        xml = stage_scene(last, shadow_mode=mode).replace("../textures/", "textures/")
        xml = xml.replace(f"whitted-mitsuba: {STAGES[-1][0]}", f"whitted-mitsuba: {name}.xml: {note}")
        outputs[ROOT / f"{name}.xml"] = xml
    for path, xml in outputs.items():
        path.write_text(xml)
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
