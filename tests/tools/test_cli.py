"""The command line as Mitsuba users expect it: -D, -t, --version, several scenes, resx / resy,
--spp on any sampler, what an EXR says about how it was made, progress, and run-time packages."""

from __future__ import annotations

import ast
import io
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT, SCENES, pyproject, whitted_cli

STAGE = SCENES / "stages" / "04_shadows.xml"


def last_line(result) -> str:
    assert result.returncode == 0, result.stderr
    return result.stdout.strip().splitlines()[-1]


def test_define_sets_any_default_of_the_scene(tmp_path):
    result = whitted_cli(
        "render", STAGE, "-D", "width=20", "-D", "height=10", "-D", "spp=4", "-o", tmp_path / "d.exr", cwd=tmp_path
    )
    assert last_line(result).startswith("20x10, 4 spp")


def test_threads_option_renders_the_same_image(tmp_path):
    from whitted.images.exr import read_exr

    one = whitted_cli("render", STAGE, "--size", "16x16", "-t", "1", "-o", tmp_path / "one.exr", cwd=tmp_path)
    two = whitted_cli("render", STAGE, "--size", "16x16", "-t", "2", "-o", tmp_path / "two.exr", cwd=tmp_path)
    assert one.returncode == two.returncode == 0, one.stderr + two.stderr
    assert np.array_equal(read_exr(tmp_path / "one.exr"), read_exr(tmp_path / "two.exr"))


def test_version_names_whitted_mitsuba_and_drjit(tmp_path):
    result = whitted_cli("--version", cwd=tmp_path)
    assert result.returncode == 0
    import drjit
    import mitsuba

    assert f"Mitsuba {mitsuba.__version__}" in result.stdout and f"Dr.Jit {drjit.__version__}" in result.stdout


def test_several_scenes_in_one_call_each_to_its_own_file(tmp_path):
    out = tmp_path / "renders"
    out.mkdir()
    scenes = [SCENES / "stages" / "02_diffuse.xml", SCENES / "stages" / "03_specular.xml"]
    result = whitted_cli("render", *scenes, "--size", "8x8", "-o", out, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in out.iterdir()) == [
        "02_diffuse.exr",
        "02_diffuse.png",
        "03_specular.exr",
        "03_specular.png",
    ]
    assert result.stdout.count("8x8, 1 spp") == 2
    refused = whitted_cli("render", *scenes, "-o", tmp_path / "one.exr", cwd=tmp_path)
    assert refused.returncode == 2 and "names an existing folder" in refused.stderr


RES_SCENE = """<scene version="3.0.0">
    <default name="resx" value="32"/><default name="resy" value="16"/>
    <integrator type="whitted"/>
    <sensor type="perspective"><float name="fov" value="40"/>
        <film type="hdrfilm"><integer name="width" value="$resx"/><integer name="height" value="$resy"/>
            <rfilter type="box"/></film>
        <sampler type="{sampler}"><integer name="sample_count" value="4"/>{jitter}</sampler>
    </sensor>
    <emitter type="point"><point name="position" x="0" y="2" z="0"/></emitter>
    <shape type="sphere"><point name="center" x="0" y="0" z="-3"/><bsdf type="diffuse"/></shape>
</scene>"""


def test_size_sets_resx_and_resy_where_a_scene_names_them_so(tmp_path):
    scene = tmp_path / "res.xml"
    scene.write_text(RES_SCENE.format(sampler="stratified", jitter='<boolean name="jitter" value="false"/>'))
    result = whitted_cli("render", scene, "--size", "12x6", "-o", tmp_path / "r.exr", cwd=tmp_path)
    assert last_line(result).startswith("12x6, 4 spp")


def test_spp_renders_a_scene_whose_sample_count_is_a_literal(tmp_path):
    scene = tmp_path / "res.xml"
    scene.write_text(RES_SCENE.format(sampler="stratified", jitter='<boolean name="jitter" value="false"/>'))
    result = whitted_cli("render", scene, "--spp", "9", "-o", tmp_path / "r.exr", cwd=tmp_path)
    assert "32x16, 9 spp" in last_line(result) and f"camera {32 * 16 * 9}" in last_line(result)


def test_aa_with_an_independent_sampler_says_what_it_renders(tmp_path):
    scene = tmp_path / "res.xml"
    scene.write_text(RES_SCENE.format(sampler="independent", jitter=""))
    result = whitted_cli("render", scene, "--aa", "3", "-o", tmp_path / "r.exr", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    warning = result.stderr.strip().splitlines()
    assert len(warning) == 1 and "IndependentSampler" in warning[0] and "sub-cell centres" in warning[0]
    assert "9 spp" in last_line(result)


def test_exr_header_says_what_made_the_image(tmp_path):
    from whitted.images.exr import read_exr_header

    result = whitted_cli("render", STAGE, "--size", "8x8", "-o", tmp_path / "m.exr", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    header = read_exr_header(tmp_path / "m.exr")
    assert header["whitted:scene"] == str(STAGE.resolve())
    assert (
        header["whitted:integrator"] == "whitted" and "Whitted[max_depth=6" in header["whitted:integrator_parameters"]
    )
    assert header["whitted:spp"] == "1" and header["whitted:variant"] in ("llvm_ad_rgb", "cuda_ad_rgb")
    assert "mitsuba 3." in header["whitted:versions"] and float(header["whitted:render_seconds"]) > 0
    assert header["software"].startswith("whitted-mitsuba")
    path_run = whitted_cli(
        "render", STAGE, "--size", "8x8", "--integrator", "path:max_depth=3", "-o", tmp_path / "p.exr", cwd=tmp_path
    )
    assert path_run.returncode == 0, path_run.stderr
    assert read_exr_header(tmp_path / "p.exr")["whitted:integrator"] == "path"


# ---- Progress ------------------------------------------------------------------------------------


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_in_a_log_is_plain_lines_without_carriage_returns():
    from whitted.tools.progress import Progress

    log = io.StringIO()
    with Progress(3, "study", stream=log) as bar:
        for label in ("truth", "aa = 1", "aa = 2"):
            bar.show(label)
            bar.step(label)
    lines = log.getvalue().splitlines()
    assert len(lines) == 3 and "\r" not in log.getvalue()
    assert lines[0].startswith("whitted: study 1/3 (") and lines[2].endswith("): aa = 2")


def test_progress_in_a_log_leaves_out_quick_steps():
    from whitted.tools.progress import Progress

    log = io.StringIO()
    with Progress(2, "render", stream=log, min_seconds=60) as bar:
        bar.step("loaded")
        bar.step("rendered")
    assert log.getvalue() == ""


def test_progress_on_a_terminal_is_a_bar():
    from whitted.tools.progress import Progress

    terminal = Terminal()
    with Progress(4, "study", stream=terminal) as bar:
        for k in range(4):
            bar.step(f"run {k}")
    assert "\r" in terminal.getvalue() and "study" in terminal.getvalue()


# ---- Run-time packages ---------------------------------------------------------------------------


def third_party_imports() -> set[str]:
    """Top-level modules imported anywhere in the package, outside the standard library."""
    found = set()
    for path in (ROOT / "plugins" / "whitted").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                found |= {alias.name.split(".")[0] for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                found.add(node.module.split(".")[0])
    return {name for name in found if name not in sys.stdlib_module_names and name != "whitted"}


def test_every_package_the_commands_import_is_a_run_time_dependency():
    """What a command needs at run time is in [project] dependencies, not in an extra."""
    from importlib.metadata import distributions as installed

    project = pyproject()["project"]
    declared = {
        requirement.split(">")[0].split("=")[0].split("<")[0].strip().lower() for requirement in project["dependencies"]
    }
    # {top-level module: the distributions whose files hold it}, from their records (Python 3.10's
    # packages_distributions reads only top_level.txt, which colour-science does not ship)
    distributions: dict[str, list[str]] = {}
    for distribution in installed():
        for file in distribution.files or []:
            top = file.parts[0].removesuffix(".py")
            if not top.endswith((".dist-info", ".data")) and top != "..":
                distributions.setdefault(top, []).append(distribution.metadata["Name"])
    for module in sorted(third_party_imports()):
        names = {name.lower() for name in distributions.get(module, [module])}
        assert names & declared, f"'{module}' ({', '.join(names)}) is imported but not a run-time dependency"


HIDE = """
import importlib.abc, sys
class Hide(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] == "flip_evaluator":
            raise ModuleNotFoundError(name)
sys.meta_path.insert(0, Hide())
"""


@pytest.mark.parametrize("command", ["compare", "study"])
def test_a_missing_package_is_one_line_before_any_work(command, tmp_path):
    """As without flip-evaluator installed: exit 2, one line naming it, no output folder."""
    (tmp_path / "sitecustomize.py").write_text(HIDE)
    env = {"PYTHONPATH": f"{tmp_path}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    args = (
        ["compare", "a.exr", "b.exr"]
        if command == "compare"
        else ["study", STAGE, "--size", "8x8", "--out", tmp_path / "study"]
    )
    result = whitted_cli(*args, cwd=tmp_path, env=env)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "flip-evaluator" in lines[0] and "pip install" in lines[0]
    assert not (tmp_path / "study").exists()


# ---- Large renders -------------------------------------------------------------------------------


@pytest.mark.parametrize("crop_windows", [False, True], ids=["camera rays", "crop windows"])
def test_a_render_in_strips_is_the_render_in_one_piece(llvm, monkeypatch, crop_windows):
    """A film larger than a strip of camera rays is rendered strip by strip: the whitted
    integrator at the sub-cell centres casts each strip's rays itself (one kernel for every
    strip), anything else goes through film crop windows. The ray counts are those of the render
    in one piece, and so is the image up to rounding: a crop window's camera computes its rays
    through its own sample-to-camera matrix, which moves a ray's direction by up to 1 float32 ulp
    (6e-8), and an edge or a texel boundary on the floor turns that into up to 1e-3 in a few
    pixels (measured: 5.5e-4 at 1 spp, 2.2e-5 at 4; the camera rays' strips: 2.4e-7)."""
    import whitted.render as render
    import whitted.render.strips as strips_module

    one, one_stats = render.render_file(SCENES / "brief.xml", size="40x30")
    monkeypatch.setattr(strips_module, "STRIP_RAYS", 40 * 4 * 7)  # 7 rows of 40 pixels at 4 spp
    if crop_windows:
        monkeypatch.setattr(strips_module, "at_sub_cell_centres", lambda sensor, spp: False)
    else:  # the brief's stratified sampler without jitter and box filter: the camera rays' case
        from whitted import load_file

        assert strips_module.at_sub_cell_centres(load_file(SCENES / "brief.xml").sensors()[0], 4)
    lines = []
    strips, strip_stats = render.render_file(
        SCENES / "brief.xml", size="40x30", progress=lambda line, **_: lines.append(line)
    )
    assert [line for line in lines if line.startswith("strip")][-1] == "strip 5 of 5"
    difference = np.abs(one - strips).max(axis=-1)
    assert difference.max() <= 1e-3 and np.mean(difference <= 1e-6) >= 0.85
    if not crop_windows:
        assert difference.max() <= 1e-6
    assert one_stats.rays == strip_stats.rays


def test_a_render_that_cannot_fit_in_memory_is_refused_before_rendering(tmp_path):
    result = whitted_cli(
        "render",
        STAGE,
        "--size",
        "4096x4096",
        "--aa",
        "4",
        "-o",
        tmp_path / "big.exr",
        cwd=tmp_path,
        env={"WHITTED_FAKE_AVAILABLE_MEMORY": str(1 << 30)},
    )
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "needs about" in lines[0] and "GB are available" in lines[0]
    assert not list(tmp_path.glob("big*"))


def test_specialising_changes_the_kernel_not_the_image(llvm):
    """specialize false compiles every section whatever the scene (for measuring what the
    Effects save): the same image, bit for bit, from a larger kernel. (Not much larger here:
    Dr.Jit folds what a literal answer of the material switches off, such as the mirror branch
    of a scene whose every reflectivity is 0; the sections it cannot fold stay.)"""
    from whitted import load_file
    from whitted.render.timing import kernel_history

    import mitsuba as mi

    images, ops = [], []
    for specialize in (True, False):
        scene = load_file(SCENES / "stages" / "04_shadows.xml", **{"width": 24, "height": 24})
        scene.integrator().specialize = specialize
        with kernel_history() as history:
            images.append(np.array(mi.render(scene)))
        ops.append(max(k["operation_count"] for k in history.kernels if str(k["type"]).endswith("JIT")))
    assert np.array_equal(images[0], images[1])
    assert ops[1] > ops[0] + 50


def test_the_png_developed_on_the_device_is_colour_sciences_to_one_level(llvm):
    from whitted.images.colour import srgb8, to_srgb8
    from whitted.render.develop import device_encoder

    rng = np.random.default_rng(7)
    linear = rng.random((64, 48, 3), dtype=np.float32) ** 3
    linear[0, 0] = [np.nan, np.inf, -1.0]
    device, reference = srgb8(linear, device_encoder()).astype(int), to_srgb8(linear).astype(int)
    assert np.abs(device - reference).max() <= 1 and np.mean(device == reference) > 0.999
    assert list(device[0, 0]) == [0, 255, 0]


@pytest.mark.parametrize("buffered", [True, False], ids=["buffered", "unbuffered"])
def test_a_reader_that_goes_away_ends_the_command_quietly(tmp_path, buffered):
    """`whitted compare A B | head`: when the reader has gone, the report has nowhere to go; the
    command stops without a traceback (from a print, or from the flush at exit when stdout is
    buffered), with the status a shell gives a process ended by SIGPIPE."""
    from whitted.images.exr import encode_exr

    rng = np.random.default_rng(3)
    for name in ("a", "b"):
        encode_exr(tmp_path / f"{name}.exr", rng.random((8, 8, 3), dtype=np.float32))
    env = {key: value for key, value in os.environ.items() if key != "PYTHONUNBUFFERED"}
    if not buffered:
        env["PYTHONUNBUFFERED"] = "1"
    # `true` exits at once, long before Python has started: every write finds the pipe closed.
    command = f"{sys.executable} -m whitted compare a.exr b.exr | true; echo status ${{PIPESTATUS[0]}} >&2"
    result = subprocess.run(["bash", "-c", command], capture_output=True, text=True, cwd=tmp_path, env=env, timeout=300)
    assert "Traceback" not in result.stderr and "Exception ignored" not in result.stderr, result.stderr
    assert result.stderr.strip().splitlines()[-1] == "status 141"


def test_ctrl_c_inside_a_drjit_loop_is_an_interruption_not_a_failure(llvm, monkeypatch):
    """Where Python code runs inside a Dr.Jit loop (a scalar variant's loop body), Ctrl-C comes
    out of the loop as a RuntimeError whose cause is the KeyboardInterrupt: it must end the
    render as an interruption (exit 130), not as "rendering failed" (exit 2)."""
    import whitted.render as render
    import whitted.render.strategies as strategies

    import drjit as dr
    import mitsuba as mi

    def interrupted(*args, **kwargs):
        def body(i):
            raise KeyboardInterrupt

        dr.while_loop((mi.UInt32(0),), lambda i: i < 3, body, mode="evaluated")

    monkeypatch.setattr(strategies, "render_in_strips", interrupted)
    with pytest.raises(KeyboardInterrupt):
        render.render_file(SCENES / "brief.xml", size="8x8")


# ---- AOVs: every channel to the EXR, RGB to the PNG ------------------------------------------------


def exr_channel_names(path) -> set[str]:
    import OpenEXR

    with OpenEXR.File(str(path), separate_channels=True) as exr:
        return set(exr.channels())


def exr_channel(path, name) -> np.ndarray:
    import OpenEXR

    with OpenEXR.File(str(path), separate_channels=True) as exr:
        return np.asarray(exr.channels()[name].pixels, dtype=np.float64)


def test_an_aov_render_writes_every_aov_channel_and_no_png_where_there_is_no_rgb(tmp_path):
    """Before: write_png failed ("Cannot handle this data type"), and a comma could not be given.
    The depth AOV is a distance, the normals have length 1 where the pixel's one ray hits."""
    (tmp_path / "x.png").write_bytes(b"an older png of another image")
    result = whitted_cli(
        "render",
        SCENES / "brief.xml",
        "--size",
        "12x12",
        "--spp",
        "1",
        "--integrator",
        "aov:aovs=dd.y:depth,nn:sh_normal",
        "-o",
        tmp_path / "x.exr",
        cwd=tmp_path,
    )
    assert result.returncode == 0, result.stderr
    assert exr_channel_names(tmp_path / "x.exr") == {"dd.y.T", "nn.X", "nn.Y", "nn.Z"}
    assert not (tmp_path / "x.png").exists()  # the old one belonged to another image
    depth = exr_channel(tmp_path / "x.exr", "dd.y.T")
    assert np.isfinite(depth).all() and depth.max() > 1
    normal = np.stack([exr_channel(tmp_path / "x.exr", f"nn.{c}") for c in "XYZ"], axis=-1)
    length = np.linalg.norm(normal, axis=-1)[depth > 0]
    assert len(length) > 50 and np.allclose(length, 1.0, atol=1e-5)  # float32 normals


def test_an_aov_integrator_with_a_nested_one_writes_rgb_to_the_png_and_every_channel_to_the_exr(tmp_path):
    scene = tmp_path / "aov.xml"
    brief = (SCENES / "brief.xml").read_text().replace('"textures/', f'"{SCENES}/textures/')
    start = brief.index("<integrator")
    end = brief.index("</integrator>") + len("</integrator>")
    scene.write_text(
        brief[:start] + '<integrator type="aov"><string name="aovs" value="dd.y:depth,nn:sh_normal"/>'
        '<integrator type="direct" name="colour"/></integrator>' + brief[end:]
    )
    result = whitted_cli("render", scene, "--size", "12x12", "-o", tmp_path / "a.exr", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert exr_channel_names(tmp_path / "a.exr") == {"R", "G", "B", "dd.y.T", "nn.X", "nn.Y", "nn.Z"}
    from whitted.images.exr import read_exr

    rgb = read_exr(tmp_path / "a.exr")
    png = read_png(tmp_path / "a.png").astype(int)
    from whitted.images.colour import to_srgb8

    assert np.abs(png - to_srgb8(rgb).astype(int)).max() <= 1  # the PNG is the EXR's RGB


def read_png(path):
    from whitted.images.png import read_png as read

    return read(path)


# ---- The brief's light under a stock integrator ----------------------------------------------------


def test_a_stock_integrator_on_the_briefs_point_light_says_why_it_is_dark(tmp_path):
    from whitted.images.exr import read_exr

    result = whitted_cli(
        "render",
        SCENES / "brief.xml",
        "--size",
        "16x16",
        "--integrator",
        "path",
        "-o",
        tmp_path / "p.exr",
        cwd=tmp_path,
    )
    assert result.returncode == 0, result.stderr
    warning = result.stderr.strip().splitlines()
    assert len(warning) == 1 and warning[0].startswith("whitted: warning: ")
    assert "brief's units" in warning[0] and "--physical-light" in warning[0]
    assert read_exr(tmp_path / "p.exr").mean() < 1e-3  # near black, as the warning says


def test_physical_light_renders_the_brief_under_path_about_as_bright_as_whitted(tmp_path):
    """The point light times pi d0^2: path's image of the brief is then as bright as whitted's
    where the camera looks, within a factor 1.5 on the mean (path adds indirect light, whitted an
    ambient term; measured 0.90 at 16x16). The EXR says the factor."""
    from whitted.images.exr import read_exr, read_exr_header

    brief = whitted_cli("render", SCENES / "brief.xml", "--size", "16x16", "-o", tmp_path / "w.exr", cwd=tmp_path)
    path = whitted_cli(
        "render",
        SCENES / "brief.xml",
        "--size",
        "16x16",
        "--integrator",
        "path",
        "--physical-light",
        "-o",
        tmp_path / "p.exr",
        cwd=tmp_path,
    )
    assert brief.returncode == path.returncode == 0, brief.stderr + path.stderr
    assert path.stderr == ""
    ratio = read_exr(tmp_path / "p.exr").mean() / read_exr(tmp_path / "w.exr").mean()
    assert 1 / 1.5 < ratio < 1.5, ratio
    assert "pi d0^2" in read_exr_header(tmp_path / "p.exr")["whitted:light_scale"]


def test_physical_light_is_refused_where_there_is_no_brief_light_to_scale(tmp_path):
    no_integrator = whitted_cli(
        "render", STAGE, "--size", "8x8", "--physical-light", "-o", tmp_path / "a.exr", cwd=tmp_path
    )
    assert no_integrator.returncode == 2 and "--integrator" in no_integrator.stderr
    mitsuba_units = whitted_cli(
        "render",
        SCENES / "mitsuba" / "cornell_box.xml",
        "--size",
        "8x8",
        "--integrator",
        "path",
        "--physical-light",
        "-o",
        tmp_path / "b.exr",
        cwd=tmp_path,
    )
    assert mitsuba_units.returncode == 2 and "none to scale" in mitsuba_units.stderr
    assert not list(tmp_path.iterdir())


# ---- Options against -D ----------------------------------------------------------------------------


def test_a_define_and_an_option_that_agree_render(tmp_path):
    result = whitted_cli("render", STAGE, "-D", "width=12", "--size", "12x6", "-o", tmp_path / "a.exr", cwd=tmp_path)
    assert last_line(result).startswith("12x6, 1 spp")


def test_the_help_says_that_a_define_may_not_contradict_an_option(tmp_path):
    result = whitted_cli("render", "--help", cwd=tmp_path)
    assert result.returncode == 0 and result.stderr == ""
    text = " ".join(result.stdout.split())
    assert "may not contradict --size, --spp, --aa or --max-depth" in text


# ---- argparse's errors, in one line ----------------------------------------------------------------


@pytest.mark.parametrize(
    "args, words",
    [
        (["render"], ["render:", "SCENE"]),
        (["render", "x.xml", "--spp", "many"], ["--spp", "invalid int value: 'many'"]),
        (["rendr", "x.xml"], ["invalid choice: 'rendr'"]),
        ([], ["required: command"]),
    ],
)
def test_a_mistake_in_the_options_is_one_line_and_exit_2(args, words, tmp_path):
    result = whitted_cli(*args, cwd=tmp_path)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("whitted: error: "), result.stderr
    assert all(word in lines[0] for word in words), lines[0]
    assert result.stdout == ""


def test_help_is_still_the_full_usage(tmp_path):
    result = whitted_cli("--help", cwd=tmp_path)
    assert result.returncode == 0 and result.stdout.startswith("usage: whitted")
    assert "render" in result.stdout and "effects" in result.stdout


# ---- effects ---------------------------------------------------------------------------------------


def test_effects_takes_several_scenes_and_says_the_supersampling(tmp_path):
    result = whitted_cli("effects", SCENES / "brief.xml", STAGE, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    brief, stage = result.stdout.strip().splitlines()
    assert brief.startswith(f"{SCENES / 'brief.xml'}: ") and "supersampling on, 4 samples per pixel" in brief
    assert stage.startswith(f"{STAGE}: ") and "supersampling off, 1 sample per pixel" in stage


def test_effects_takes_defines(tmp_path):
    result = whitted_cli("effects", SCENES / "brief.xml", "-D", "spp=1", "--json", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    import json

    record = json.loads(result.stdout)
    assert record["supersampling"] is False and record["reflection"] is True


def test_effects_of_a_stock_integrator_scene_says_what_whitted_would_simulate(tmp_path):
    scene = tmp_path / "path.xml"
    stage = STAGE.read_text()
    start, end = stage.index("<integrator"), stage.index("</integrator>") + len("</integrator>")
    scene.write_text(stage[:start] + '<integrator type="path"/>' + stage[end:])
    result = whitted_cli("effects", scene, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    line = result.stdout.strip()
    assert "shadows" in line and "the scene's integrator is path" in line
    assert "--integrator whitted:units=mitsuba" in line


def test_a_mistake_in_the_last_of_several_scenes_is_found_before_any_render(tmp_path):
    """A command's files are all or nothing: the bad last scene is refused before the first is
    rendered (no statistics line, no file)."""
    bad = tmp_path / "bad.xml"
    bad.write_text(STAGE.read_text().replace('value="$spp"', 'value="$spp_count"'))
    out = tmp_path / "renders"
    out.mkdir()
    result = whitted_cli("render", STAGE, bad, "--size", "8x8", "-o", out, cwd=tmp_path)
    assert result.returncode == 2 and "bad.xml" in result.stderr and "spp_count" in result.stderr
    assert result.stdout == "" and not list(out.iterdir())


def test_a_stage_script_renders_its_stage_as_whitted_render_does(tmp_path):
    """scripts/stage_NN_name.py: the stage's own description, then whitted render's lines and
    files; a mistake is one line and exit 2, as with the command."""
    script = ROOT / "scripts" / "stage_04_shadows.py"
    result = subprocess.run(
        [sys.executable, str(script), "--size", "8x8", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert result.returncode == 0, result.stderr
    first, *rest = result.stdout.splitlines()
    assert first == "04_shadows: hard shadows: a shadow ray toward the light from every hit"
    assert (tmp_path / "04_shadows.exr").is_file() and (tmp_path / "04_shadows.png").is_file()
    assert rest[-1].startswith("8x8, 1 spp")
    wrong = subprocess.run(
        [sys.executable, str(script), "--size", "0x8", "--out", str(tmp_path / "x")],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert wrong.returncode == 2 and len(wrong.stderr.strip().splitlines()) == 1, wrong.stderr
    assert wrong.stderr.startswith("whitted: error: --size '0x8'") and not (tmp_path / "x").exists()
