"""Write the feature-stage scenes (scenes/stages/*.xml) and the brief scenes (scenes/brief*.xml).

The brief's scene grows in stages, each adding one thing to the one before it, in the brief's
order. The XML files are what users read and render; this script only keeps them consistent
(one layout, one material list). Edit it and run `python scripts/make_scenes.py`; a test checks
that the committed files are what it writes.

Layout (world units, as a graphics course has it): the camera at the origin looking down -z,
a floor at y = -15 from z = -10 to -200, the point light at (15, 20, -20).

What a learner turns is a ``<default>`` of every stage that has the thing it turns (LEARNER), so
that ``whitted render scenes/stages/03_specular.xml -D exponent=5`` works, with the same name in
every stage (docs/course.md). Every light, shape and material has an id, so that its key in
``mi.traverse`` is ``light.position`` or ``big.reflectivity``, not ``object_93982892103856...``.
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


# What a learner turns, as -D NAME=VALUE: (name, the value the stage has, from which stage on).
LEARNER = [
    ("light_x", "15", 2),
    ("light_y", "20", 2),
    ("light_z", "-20", 2),  # the point light's position
    ("light_intensity", "1", 2),  # its intensity I (one number, or "r, g, b")
    ("exponent", "50", 3),  # the Phong exponent of every highlight
    ("reflectivity", "0.8", 7),  # the mirror sphere's reflectivity
    ("ior", "1.5", 8),  # the glass sphere's index of refraction
    ("transmittance", "0.3, 0.7, 0.3", 10),  # what the pass-through sphere lets through
]


def stage_index(name: str) -> int:
    return [stage for stage, _ in STAGES].index(name) + 1


def learner_defaults(k: int) -> str:
    """The <default>s of stage k that a learner turns (LEARNER), with a comment saying so."""
    names = [(name, value) for name, value, first in LEARNER if k >= first]
    if not names:
        return ""
    lines = "".join(f'    <default name="{name}" value="{value}"/>\n' for name, value in names)
    return "    <!-- What a learner turns, with -D NAME=VALUE (docs/course.md) -->\n" + lines


def header(title: str, comment: str, spp: int, shadow_mode: str, ambient: str, shadows: bool, k: int) -> str:
    return f"""<?xml version="1.0" encoding="utf-8"?>
<!-- {title}
     {comment} -->
<scene version="3.0.0">
    <default name="width" value="512"/>
    <default name="height" value="512"/>
    <default name="spp" value="{spp}"/>
    <default name="max_depth" value="6"/>
{learner_defaults(k)}
    <integrator type="whitted">
        <integer name="max_depth" value="$max_depth"/>
        <rgb name="ambient" value="{ambient}"/>
        <boolean name="shadows" value="{"true" if shadows else "false"}"/>
        <string name="shadow_mode" value="{shadow_mode}"/>
    </integrator>

    <sensor type="perspective" id="camera">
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
    <emitter type="point" id="light">
        <point name="position" x="$light_x" y="$light_y" z="$light_z"/>
        <rgb name="intensity" value="$light_intensity"/>
    </emitter>
"""


def phong(id_: str, kd: str, ks: str, extra: str = "", exponent: str = "50") -> str:
    return f"""
    <bsdf type="phong" id="{id_}">
        <rgb name="diffuse_reflectance" value="{kd}"/>
        <rgb name="specular_reflectance" value="{ks}"/>
        <float name="exponent" value="{exponent}"/>{extra}
    </bsdf>
"""


def sphere(comment: str, center: tuple, radius: float, material: str, id_: str) -> str:
    x, y, z = center
    return f"""
    <!-- {comment} -->
    <shape type="sphere" id="{id_}">
        <point name="center" x="{x}" y="{y}" z="{z}"/>
        <float name="radius" value="{radius}"/>
        <ref id="{material}"/>
    </shape>
"""


def rectangle(transform: str, material: str, id_: str, indent: str = "    ") -> str:
    return f"""{indent}<shape type="rectangle" id="{id_}">
{indent}    <transform name="to_world">
{indent}        {transform}
{indent}    </transform>
{indent}    <ref id="{material}"/>
{indent}</shape>
"""


FLOOR_TRANSFORM = '<scale x="25" y="95" z="1"/> <rotate x="1" angle="-90"/> <translate x="0" y="-15" z="-105"/>'
WALL_TRANSFORM = '<scale x="70" y="12.5" z="1"/> <rotate y="1" angle="90"/> <translate x="-25" y="-2.5" z="-130"/>'

# The cube: the six faces of [-1, 1]^3, each a rectangle turned outward, then scaled by 4,
# turned 30 degrees about y and moved to (13, -11, -95): it stands on the floor. Each face's id
# says which it is before the turn (+z faces the camera).
CUBE_FACES = [
    ("+z", "cube_front", '<translate z="1"/>'),
    ("-z", "cube_back", '<rotate y="1" angle="180"/> <translate z="-1"/>'),
    ("+x", "cube_right", '<rotate y="1" angle="90"/> <translate x="1"/>'),
    ("-x", "cube_left", '<rotate y="1" angle="-90"/> <translate x="-1"/>'),
    ("+y", "cube_top", '<rotate x="1" angle="-90"/> <translate y="1"/>'),
    ("-y", "cube_bottom", '<rotate x="1" angle="90"/> <translate y="-1"/>'),
]
CUBE_PLACE = '<scale value="4"/> <rotate y="1" angle="30"/> <translate x="13" y="-11" z="-95"/>'


# Each face reaches 1e-5 past the cube's edges (scaled by 1.00001 in its own plane): Mitsuba's
# rectangles are not watertight, and a ray exactly through an edge slipped between two faces.
CUBE_OVERLAP = '<scale x="1.00001" y="1.00001"/>'


def cube() -> str:
    faces = "".join(
        f"    <!-- cube face {label} -->\n" + rectangle(f"{CUBE_OVERLAP} {face} {CUBE_PLACE}", "orange", id_)
        for label, id_, face in CUBE_FACES
    )
    return (
        "\n    <!-- The orange cube: six rectangles, each reaching 1e-5 past the edges so that no ray "
        "slips between two -->\n" + faces
    )


def stage_scene(k: int, shadow_mode: str | None = None) -> str:
    """The XML of stage k (1-based); ``shadow_mode`` overrides the stage's own."""
    name, title = STAGES[k - 1]
    lit = k >= 2
    specular = "1" if k >= 3 else "0"
    mode = shadow_mode or ("tinted" if k >= 13 else "opaque")
    comment = f"Stage {k} of {len(STAGES)}: {title}."
    xml = header(
        f"whitted-mitsuba: {name}",
        comment,
        spp=4 if k >= 12 else 1,
        shadow_mode=mode,
        ambient="0.2" if lit else "1",
        shadows=k >= 4,
        k=k,
    )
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
    exponent = "$exponent" if k >= 3 else "50"  # (the floor has no highlight: its 50 is no knob)
    if k >= 7:
        xml += phong(
            "big",
            "0.15, 0.15, 0.15",
            specular,
            """
        <rgb name="reflectivity" value="$reflectivity"/>""",
            exponent,
        )
    else:
        xml += phong("big", "0.1, 0.2, 0.9", specular, exponent=exponent)
    xml += phong("red", "0.9, 0.1, 0.1", specular, exponent=exponent)
    if k >= 5:
        xml += phong("orange", "1, 0.5, 0", specular, exponent=exponent)
    if k >= 8:
        xml += """
    <!-- Glass: black itself, all its look from the Fresnel-weighted reflected and refracted rays -->
    <bsdf type="dielectric" id="glass">
        <float name="int_ior" value="$ior"/>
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
        <rgb name="transmittance" value="$transmittance"/>
        <bsdf type="phong" id="clear_green_surface">
            <rgb name="diffuse_reflectance" value="0.1, 0.5, 0.1"/>
            <rgb name="specular_reflectance" value="1"/>
            <float name="exponent" value="$exponent"/>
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
        <float name="exponent" value="$exponent"/>
        <rgb name="reflectivity" value="0.2"/>
    </bsdf>
"""

    # ---- Shapes ----
    xml += "\n    <!-- The floor, y = -15 -->\n" + rectangle(FLOOR_TRANSFORM, "floor", "floor_plane")
    xml += sphere("The big sphere", (-3, -2, -120), 13, "big", "big_sphere")
    xml += sphere("A small red sphere", (-19, -11, -95), 4, "red", "red_sphere")
    if k >= 5:
        xml += cube()
    if k >= 8:
        xml += sphere("The glass sphere", (3, -10, -60), 5, "glass", "glass_sphere")
    if k >= 9:
        xml += "\n    <!-- The side wall, x = -25, with the procedural pattern -->\n" + rectangle(
            WALL_TRANSFORM, "pattern", "side_wall"
        )
    if k >= 10:
        xml += sphere("The transparent sphere", (11, -8, -72), 4.5, "clear_green", "clear_sphere")
    if k >= 11:
        xml += sphere("The textured sphere", (-8, -10, -55), 4.5, "globe", "globe_sphere")
    return xml + "</scene>\n"


def main() -> None:
    stages = ROOT / "stages"
    stages.mkdir(parents=True, exist_ok=True)
    outputs = {stages / f"{name}.xml": stage_scene(k) for k, (name, _) in enumerate(STAGES, 1)}
    last = len(STAGES)
    for name, mode, note in (
        ("brief", "tinted", "the whole brief, with tinted shadows"),
        ("brief_original", "opaque", "the whole brief with opaque shadows, as the student had it"),
    ):
        xml = stage_scene(last, shadow_mode=mode).replace("../textures/", "textures/")
        xml = xml.replace(f"whitted-mitsuba: {STAGES[-1][0]}", f"whitted-mitsuba: {name}.xml: {note}")
        outputs[ROOT / f"{name}.xml"] = xml
    for path, xml in outputs.items():
        path.write_text(xml)
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
