"""Bad input, as a user meets it through the CLI: one line, exit status 2, nothing written.

Each case runs `whitted render` in a subprocess with an output path whose .exr and .png already
exist: after the error, both must be byte for byte as before, and nothing else may be in the
folder (no temporary, no partial file).
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

from conftest import SCENES, StartedCommand, whitted_cli

BRIEF = (SCENES / "brief.xml").read_text().replace('"textures/', f'"{SCENES}/textures/')
STAGE = (SCENES / "stages" / "04_shadows.xml").read_text()


def mutate(text: str, old: str, new: str) -> str:
    assert old in text, f"the base scene has no {old!r}"
    return text.replace(old, new, 1)


def with_material(xml_bsdf: str) -> str:
    """The shadows stage with its red sphere's material replaced."""
    start = STAGE.index('<bsdf type="phong" id="red">')
    end = STAGE.index("</bsdf>", start) + len("</bsdf>")
    return STAGE[:start] + xml_bsdf.replace("<bsdf ", '<bsdf id="red" ', 1) + STAGE[end:]


def corrupt_png() -> bytes:
    return b"\x89PNG\r\n\x1a\n" + os.urandom(64)


def zero_size_png() -> bytes:
    import struct
    import zlib

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", struct.pack(">IIBBBBB", 0, 0, 8, 2, 0, 0, 0))
        + chunk(b"IDAT", zlib.compress(b""))
        + chunk(b"IEND", b"")
    )


def textured(filename: str) -> str:
    return with_material(f"""<bsdf type="phong"><texture type="spheremap" name="diffuse_reflectance">
        <string name="filename" value="{filename}"/></texture></bsdf>""")


# (id, scene text or None for "no such file", extra CLI args, files to write beside it, words the line must contain)
SCENE_CASES = [
    ("file_missing", None, [], {}, ["scene file not found"]),
    ("not_xml", "this is not XML at all {", [], {}, ["not a valid XML file"]),
    ("truncated_xml", BRIEF[: len(BRIEF) // 2], [], {}, ["not a valid XML file"]),
    ("empty_file", "", [], {}, ["not a valid XML file"]),
    ("wrong_root", "<film version='3.0.0'/>", [], {}, ["root element is <film>"]),
    ("no_version", STAGE.replace(' version="3.0.0"', ""), [], {}, ["no version attribute"]),
    ("wrong_version", mutate(STAGE, 'version="3.0.0"', 'version="0.5.0"'), [], {}, ["version '0.5.0'"]),
    ("unknown_plugin", with_material('<bsdf type="velvet_dream"/>'), [], {}, ["velvet_dream"]),
    (
        "unknown_parameter_ours",
        mutate(STAGE, '<float name="exponent" value="50"/>', '<float name="shininess" value="50"/>'),
        [],
        {},
        ["phong", "shininess", "not a parameter"],
    ),
    (
        "unknown_parameter_stock",
        with_material('<bsdf type="diffuse"><float name="glow" value="1"/></bsdf>'),
        [],
        {},
        ["glow", "diffuse"],
    ),
    (
        "wrong_parameter_type",
        mutate(STAGE, '<float name="exponent" value="50"/>', '<string name="exponent" value="high"/>'),
        [],
        {},
        ["exponent", "number"],
    ),
    (
        "exponent_nan",
        mutate(STAGE, '<float name="exponent" value="50"/>', '<float name="exponent" value="nan"/>'),
        [],
        {},
        ["exponent", "finite"],
    ),
    (
        "exponent_zero",
        mutate(STAGE, '<float name="exponent" value="50"/>', '<float name="exponent" value="0"/>'),
        [],
        {},
        ["exponent", "> 0"],
    ),
    (
        "exponent_negative",
        mutate(STAGE, '<float name="exponent" value="50"/>', '<float name="exponent" value="-3"/>'),
        [],
        {},
        ["exponent", "> 0"],
    ),
    (
        "ior_zero",
        with_material('<bsdf type="dielectric"><float name="int_ior" value="0"/></bsdf>'),
        [],
        {},
        ["int_ior", "> 0"],
    ),
    (
        "ior_negative",
        with_material('<bsdf type="dielectric"><float name="int_ior" value="-1.5"/></bsdf>'),
        [],
        {},
        ["int_ior"],
    ),
    (
        "ior_nan",
        with_material('<bsdf type="dielectric"><float name="ext_ior" value="nan"/></bsdf>'),
        [],
        {},
        ["ext_ior", "finite"],
    ),
    (
        "radius_zero",
        mutate(STAGE, '<float name="radius" value="13"/>', '<float name="radius" value="0"/>'),
        [],
        {},
        ["radius", "> 0"],
    ),
    (
        "radius_negative",
        mutate(STAGE, '<float name="radius" value="13"/>', '<float name="radius" value="-13"/>'),
        [],
        {},
        ["radius", "> 0"],
    ),
    (
        "resolution_zero",
        mutate(STAGE, '<default name="width" value="512"/>', '<default name="width" value="0"/>'),
        [],
        {},
        ["width", "at least 1"],
    ),
    (
        "spp_zero",
        mutate(STAGE, '<default name="spp" value="1"/>', '<default name="spp" value="0"/>'),
        [],
        {},
        ["sample_count", "at least 1"],
    ),
    (
        "max_depth_zero",
        mutate(STAGE, '<default name="max_depth" value="6"/>', '<default name="max_depth" value="0"/>'),
        [],
        {},
        ["max_depth", "at least 1"],
    ),
    (
        "max_depth_too_deep",
        mutate(STAGE, '<default name="max_depth" value="6"/>', '<default name="max_depth" value="40"/>'),
        [],
        {},
        ["max_depth", "<= 32"],
    ),
    (
        "default_without_value",
        mutate(STAGE, '<default name="spp" value="1"/>', '<default name="spp"/>'),
        [],
        {},
        ['<default name="spp">', "value"],
    ),
    (
        "integer_overflow",
        mutate(STAGE, '<default name="max_depth" value="6"/>', '<default name="max_depth" value="4294967297"/>'),
        [],
        {},
        ["max_depth", "32-bit"],
    ),
    (
        "film_too_large",
        mutate(
            mutate(STAGE, '<integer name="width" value="$width"/>', '<integer name="width" value="100000"/>'),
            '<integer name="height" value="$height"/>',
            '<integer name="height" value="100000"/>',
        ),
        [],
        {},
        ["100000x100000", "more than"],
    ),
    (
        "no_integrator",
        STAGE[: STAGE.index("<integrator")] + STAGE[STAGE.index("</integrator>") + len("</integrator>") :],
        [],
        {},
        ["no <integrator>"],
    ),
    (
        "max_depth_not_integer",
        mutate(STAGE, '<default name="max_depth" value="6"/>', '<default name="max_depth" value="2.5"/>'),
        [],
        {},
        ["max_depth"],
    ),
    (
        "transmittance_above_one",
        with_material('<bsdf type="passthrough"><rgb name="transmittance" value="0.5, 1.2, 0.5"/></bsdf>'),
        [],
        {},
        ["transmittance", "[0, 1]"],
    ),
    (
        "reflectivity_negative",
        mutate(
            STAGE,
            '<float name="exponent" value="50"/>',
            '<float name="exponent" value="50"/><rgb name="reflectivity" value="-0.1"/>',
        ),
        [],
        {},
        ["reflectivity"],
    ),
    ("texture_missing", textured("no_such_texture.png"), [], {}, ["no_such_texture.png"]),
    ("texture_corrupt", textured("broken.png"), [], {"broken.png": corrupt_png()}, ["broken.png"]),
    ("texture_zero_size", textured("empty.png"), [], {"empty.png": zero_size_png()}, ["empty.png"]),
    (
        "no_sensor",
        STAGE[: STAGE.index("<sensor")] + STAGE[STAGE.index("</sensor>") + len("</sensor>") :],
        [],
        {},
        ["no <sensor>"],
    ),
    (
        "participating_medium",
        mutate(STAGE, '<ref id="red"/>', '<ref id="red"/><medium type="homogeneous" name="interior"/>'),
        [],
        {},
        ["interior <medium>", "participating media", "--integrator volpath"],
    ),
    (
        "light_no_ray_meets",
        mutate(STAGE, '<ref id="red"/>', '<ref id="red"/><emitter type="directionalarea"/>'),
        [],
        {},
        ['<emitter type="directionalarea">', "no ray", "--integrator ptracer"],
    ),
    (
        "unknown_parameter_passthrough",
        with_material('<bsdf type="passthrough"><rgb name="transmitance" value="0.5"/></bsdf>'),
        [],
        {},
        ["passthrough", "transmitance", "not a parameter"],
    ),
    (
        "shadows_not_boolean",
        mutate(STAGE, '<boolean name="shadows" value="true"/>', '<string name="shadows" value="off"/>'),
        [],
        {},
        ["shadows", "boolean"],
    ),
    (
        "light_position_nan",
        mutate(STAGE, '<default name="light_x" value="15"/>', '<default name="light_x" value="nan"/>'),
        [],
        {},
        ["position", "finite"],
    ),
    (
        "scale_zero",
        mutate(STAGE, '<scale x="25" y="95" z="1"/>', '<scale x="0" y="95" z="1"/>'),
        [],
        {},
        ["scale of 0"],
    ),
    (
        "undeclared_override",
        STAGE.replace('<default name="max_depth" value="6"/>', "").replace("$max_depth", "6"),
        ["--max-depth", "4"],
        {},
        ['no <default name="max_depth">'],
    ),
    ("undeclared_define", STAGE, ["-D", "glow=3"], {}, ['no <default name="glow">']),
    ("unknown_reference", mutate(STAGE, '<ref id="red"/>', '<ref id="nobody"/>'), [], {}, ["nobody"]),
    ("duplicate_id", mutate(STAGE, 'id="red"', 'id="floor"'), [], {}, ["floor"]),
]

OPTION_CASES = [
    ("size_zero", ["--size", "0x0"], ["--size", "at least 1"]),
    ("size_absurd", ["--size", "100000x100000"], ["--size", "more than"]),
    ("size_malformed", ["--size", "large"], ["--size", "WIDTHxHEIGHT"]),
    ("spp_absurd", ["--spp", "100000000"], ["camera rays", "more than"]),
    ("spp_negative", ["--spp", "-4"], ["--spp", "at least 1"]),
    ("aa_zero", ["--aa", "0"], ["--aa", "at least 1"]),
    ("spp_and_aa", ["--spp", "4", "--aa", "2"], ["--spp or --aa"]),
    ("max_depth_option_zero", ["--max-depth", "0"], ["--max-depth", "at least 1"]),
    ("unknown_variant", ["--variant", "llvm_ad_rgbz"], ["unknown Mitsuba variant", "llvm_ad_rgbz"]),
    ("polarised_variant", ["--variant", "scalar_spectral_polarized"], ["polarised", "--variant scalar_spectral"]),
    ("integrator_unknown", ["--integrator", "bogus"], ["--integrator", "no integrator called 'bogus'"]),
    ("integrator_not_an_integrator", ["--integrator", "diffuse"], ["--integrator", "not an integrator"]),
    ("integrator_malformed", ["--integrator", "path:max_depth"], ["--integrator", "key=value"]),
    ("integrator_unknown_parameter", ["--integrator", "path:glow=1"], ["--integrator", "glow"]),
    ("integrator_with_adaptive", ["--integrator", "path", "--adaptive", "0.1"], ["--adaptive", "whitted"]),
    (
        "integrator_with_reference",
        ["--integrator", "path", "--engine", "reference"],
        ["--integrator", "mitsuba engine"],
    ),
    ("define_malformed", ["-D", "spp"], ["-D", "NAME=VALUE"]),
    ("threads_zero", ["-t", "0"], ["-t 0", "at least 1"]),
    ("threads_absurd", ["-t", "100000"], ["-t 100000", "at most 1024 threads"]),
    ("aa_absurd", ["--aa", "1000"], ["--aa 1000", "1000000 rays per pixel", "more than"]),
    ("define_contradicts_size", ["-D", "width=64", "--size", "32x32"], ["-D width=64", "--size 32x32", "give one"]),
    ("define_contradicts_spp", ["-D", "spp=4", "--spp", "16"], ["-D spp=4", "--spp 16"]),
    ("define_contradicts_aa", ["-D", "spp=4", "--aa", "3"], ["-D spp=4", "--aa 3"]),
    ("define_not_a_number", ["-D", "spp=abc"], ["sample_count", "not a number", "-D spp=abc"]),
    ("define_given_twice", ["-D", "spp=4", "-D", "spp=9"], ["-D spp=4", "-D spp=9", "once"]),
    ("physical_light_alone", ["--physical-light"], ["--physical-light", "--integrator"]),
    ("option_not_an_integer", ["--spp", "many"], ["render:", "--spp", "invalid int value: 'many'"]),
    ("option_unknown", ["--glow", "3"], ["unrecognized arguments: --glow 3"]),
]


def assert_clean_error(result, words, before: str | None = "render"):
    """Exit 2 and one line naming ``words``, found before the command reached the moment
    ``before`` (None: wherever it was found, such as a disk that fills while writing)."""
    assert result.returncode == 2, (result.returncode, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got: {result.stderr!r}"
    assert lines[0].startswith("whitted: error: ") and "Traceback" not in result.stderr
    for word in words:
        assert word in lines[0], f"{word!r} missing from: {lines[0]}"
    if before is not None:
        assert before not in result.moments, f"refused only after {result.moments[-1]}: {lines[0]}"


def prepared_folder(tmp_path: Path) -> dict[str, bytes]:
    """An existing render the failed command must leave untouched."""
    before = {"keep.exr": b"an existing exr", "keep.png": b"an existing png"}
    for name, data in before.items():
        (tmp_path / name).write_bytes(data)
    return before


@pytest.mark.parametrize("case", SCENE_CASES, ids=[c[0] for c in SCENE_CASES])
def test_bad_scene_is_one_line_and_exit_2_and_writes_nothing(case, tmp_path):
    name, text, extra, files, words = case
    scene_dir = tmp_path / "scene"
    scene_dir.mkdir()
    for filename, data in files.items():
        (scene_dir / filename).write_bytes(data)
    scene = scene_dir / "scene.xml"
    if text is not None:
        scene.write_text(text)
    out = tmp_path / "out"
    out.mkdir()
    before = prepared_folder(out)
    size = [] if name in ("resolution_zero", "film_too_large") else ["--size", "16x16"]
    result = whitted_cli("render", str(scene), "-o", str(out / "keep.exr"), *size, *extra, cwd=tmp_path)
    assert_clean_error(result, words + (["scene.xml"] if text is not None else []))
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


@pytest.mark.parametrize("case", OPTION_CASES, ids=[c[0] for c in OPTION_CASES])
def test_bad_option_is_one_line_and_exit_2_and_writes_nothing(case, tmp_path):
    name, args, words = case
    before = prepared_folder(tmp_path)
    result = whitted_cli(
        "render", str(SCENES / "stages" / "02_diffuse.xml"), "-o", str(tmp_path / "keep.exr"), *args, cwd=tmp_path
    )
    assert_clean_error(result, words)
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


@pytest.mark.parametrize(
    "output, words",
    [
        ("missing_folder/out.exr", ["missing_folder", "does not exist"]),
        ("out.jpg", ["out.jpg", ".exr or .png"]),
        ("/proc/out.exr", ["/proc", "not writable"]),
    ],
    ids=["output_folder_missing", "output_unknown_extension", "output_unwritable"],
)
def test_bad_output_path_is_refused_before_rendering(output, words, tmp_path):
    result = whitted_cli("render", str(SCENES / "stages" / "02_diffuse.xml"), "-o", output, cwd=tmp_path)
    assert_clean_error(result, words)
    assert not list(tmp_path.iterdir())


def test_cuda_without_a_gpu_is_a_clear_error_or_renders_where_there_is_one(tmp_path):
    import drjit as dr

    result = whitted_cli(
        "render",
        str(SCENES / "stages" / "02_diffuse.xml"),
        "-o",
        str(tmp_path / "c.exr"),
        "--size",
        "16x16",
        "--variant",
        "cuda_ad_rgb",
        cwd=tmp_path,
        timeout=300,
    )
    if dr.has_backend(dr.JitBackend.CUDA):
        assert result.returncode == 0 and (tmp_path / "c.png").is_file()
    else:
        assert_clean_error(result, ["cuda_ad_rgb", "cannot run", "GPU"])
        assert not list(tmp_path.iterdir())


def test_llvm_too_old_is_refused_before_any_kernel(tmp_path):
    result = whitted_cli(
        "render",
        str(SCENES / "brief.xml"),
        "-o",
        str(tmp_path / "x.exr"),
        "--variant",
        "llvm_ad_rgb",
        cwd=tmp_path,
        env={"WHITTED_FAKE_LLVM_VERSION": "16.0.6"},
    )
    assert_clean_error(result, ["LLVM 16.0.6 is too old", "libllvm19", "scalar_rgb"])


def test_scene_without_a_light_renders_ambient_only_and_says_so(tmp_path):
    start = STAGE.index("<emitter")
    dark = STAGE[:start] + STAGE[STAGE.index("</emitter>") + len("</emitter>") :]
    scene = tmp_path / "dark.xml"
    scene.write_text(dark)
    result = whitted_cli("render", str(scene), "-o", str(tmp_path / "dark.exr"), "--size", "16x16", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    warnings = result.stderr.strip().splitlines()
    assert len(warnings) == 1 and "no light" in warnings[0] and "ambient" in warnings[0]
    from whitted.images.exr import read_exr

    image = read_exr(tmp_path / "dark.exr")
    assert 0 < image.max() <= 0.2 * 0.9 + 1e-6  # ambient 0.2 x the brightest kd (0.9), nothing more


def test_ctrl_c_during_a_render_exits_130_and_leaves_no_file(tmp_path):
    out = tmp_path / "big.exr"
    command = StartedCommand(
        "render",
        SCENES / "brief.xml",
        "-o",
        out,
        "--size",
        "1600x1600",
        "--spp",
        "64",
        "--variant",
        "scalar_rgb",
        cwd=tmp_path,
        timeout=60,
    )
    assert command.wait_for("integrator"), command.finish()  # inside the (slow, scalar) render call
    assert command.interrupt()
    result = command.finish()
    assert result.returncode == 130, result.stderr
    assert "interrupted" in result.stderr and "Traceback" not in result.stderr
    assert not list(tmp_path.iterdir())


REFERENCE_CASES = [  # what the reference engine refuses in one line (Mitsuba would take the scene)
    ("rotate_angle_not_a_number", mutate(STAGE, 'angle="-90"', 'angle="-90deg"'), ["angle", "-90deg", "not a number"]),
    ("lookat_without_target", mutate(STAGE, 'target="0, -0.22, -1" ', ""), ["lookat", "origin and target"]),
]


@pytest.mark.parametrize("case", REFERENCE_CASES, ids=[c[0] for c in REFERENCE_CASES])
def test_bad_scene_for_the_reference_is_one_line_and_exit_2(case, tmp_path):
    name, text, words = case
    scene = tmp_path / "scene.xml"
    scene.write_text(text)
    result = whitted_cli(
        "render", str(scene), "--engine", "reference", "--size", "8x8", "-o", str(tmp_path / "out.exr"), cwd=tmp_path
    )
    assert_clean_error(result, words + ["scene.xml"])
    assert not (tmp_path / "out.exr").exists()


FULL_DISK = """
import OpenEXR
def full(self, *args, **kwargs):
    raise RuntimeError(f'Failed to write pixel data to image file "{args[0]}". No space left on device.')
OpenEXR.File.write = full
"""


def test_a_full_disk_is_one_line_and_leaves_no_file(tmp_path):
    """What OpenEXR raises when the disk is full (as measured on a 64 kB tmpfs) is one line, exit 2,
    and neither file, not even the PNG whose encoder succeeded. The line names the file as the
    user named it, not its temporary."""
    (tmp_path / "site").mkdir()
    (tmp_path / "site" / "sitecustomize.py").write_text(FULL_DISK)
    before = prepared_folder(tmp_path)
    env = {"PYTHONPATH": f"{tmp_path / 'site'}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    result = whitted_cli(
        "render",
        str(SCENES / "stages" / "02_diffuse.xml"),
        "--size",
        "16x16",
        "-o",
        str(tmp_path / "keep.exr"),
        cwd=tmp_path,
        env=env,
    )
    assert_clean_error(result, ["keep.exr", "cannot write the output", "No space left on device"], before="commit")
    assert "/." not in result.stderr  # no temporary's name
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()} == before


def test_a_really_full_disk_is_one_line_and_leaves_no_file(tmp_path):
    """The same on a 64 kB tmpfs, where the machine lets us mount one (root); skipped elsewhere."""
    disk = tmp_path / "disk"
    disk.mkdir()
    mounted = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(disk)], capture_output=True, text=True
    )
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {mounted.stderr.strip()}")
    try:
        result = whitted_cli(
            "render", str(SCENES / "brief.xml"), "--size", "256x256", "-o", str(disk / "x.exr"), cwd=tmp_path
        )
        assert_clean_error(result, ["x.exr", "No space left on device"], before="commit")
        assert not list(disk.iterdir())
    finally:
        subprocess.run(["umount", str(disk)], capture_output=True)
