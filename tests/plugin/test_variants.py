"""Every variant Mitsuba ships, and every way a render ends: no crash, no traceback, no silent
wrong image (issue 18).

- spectral and mono variants: our textures and BSDFs, and the whitted integrator, render there
  under every integrator; RGB colours are upsampled as Mitsuba's own are (the film develops RGB
  again), and the brief renders within a stated CIEDE2000 of its rgb render;
- polarised variants, and cuda ones without a GPU, are refused in one line with the way out;
- scalar_rgb with a stock integrator (our passthrough's sampling);
- an orthographic camera's rays are counted (its rays share one direction);
- one name per ray kind, in ``ray_counts()`` and in the statistics line;
- a refusal reaches a Python caller with its reason, in Python's words.

Renders are tiny (8x8 to 32x32). Bounds are measured here and stated at each test.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from conftest import SCENES, write_scene

BRIEF = SCENES / "brief.xml"


pytestmark = pytest.mark.usefixtures("variant_put_back")  # each test sets its variants
LUMINANCE = np.array([0.212671, 0.715160, 0.072169])  # mi.luminance: linear sRGB (Rec. 709) to Y


def quiet_load(path, overrides=None, **kwargs):
    """load_scene without the warnings a tiny render of the brief gives (no test is about them)."""
    from whitted import load_file

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return load_file(path, **(overrides or {}))


def rendered(variant: str, path=BRIEF, integrator=None, **overrides) -> np.ndarray:
    """The image of ``path`` in ``variant`` (float64, its channels as the film gives them)."""
    import whitted

    import mitsuba as mi

    whitted.register(variant)
    mi.set_log_level(mi.LogLevel.Error)  # mono films say they develop luminance
    scene = quiet_load(path, overrides, inspect=integrator is None)
    kwargs = {} if integrator is None else {"integrator": mi.load_dict(integrator, parallel=False)}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.array(mi.render(scene, **kwargs), dtype=np.float64)


def brief_text(**replacements) -> str:
    """The brief's XML, its textures found from anywhere, with ``old -> new`` replacements."""
    text = BRIEF.read_text().replace('"textures/', f'"{SCENES}/textures/')
    for old, new in replacements.values():
        assert old in text, old
        text = text.replace(old, new, 1)
    return text


# ---- 1. The brief in a spectral variant, against its rgb render ---------------------------------
#
# 32x32 at 64 spp, the brief's own stratified sampler (jitter off: deterministic). Measured here:
# de2000_mean 0.607, de2000_p99 3.68 -- the difference of spectral rendering itself (products of
# upsampled spectra through the green sphere, the glass, the mirror): with jitter on it is 0.613 /
# 3.67 at 64 spp. The bounds are 2.5x that. Below 64 unjittered spp every pixel sees the same
# wavelengths and the colours shift (7.5 at 4 spp, 1.2 at 16): the integrator warns of it.
SPECTRAL_SIZE, SPECTRAL_SPP = 32, 64
DE_MEAN_BOUND, DE_P99_BOUND = 1.5, 9.0


@pytest.fixture(scope="module")
def brief_rgb() -> np.ndarray:
    return rendered("llvm_ad_rgb", width=SPECTRAL_SIZE, height=SPECTRAL_SIZE, spp=SPECTRAL_SPP)


def spectral_difference(brief_rgb, path=BRIEF) -> dict:
    from whitted.tools.compare import compare_images

    spectral = rendered("llvm_ad_spectral", path, width=SPECTRAL_SIZE, height=SPECTRAL_SIZE, spp=SPECTRAL_SPP)
    assert spectral.shape == brief_rgb.shape == (SPECTRAL_SIZE, SPECTRAL_SIZE, 3)
    assert np.isfinite(spectral).all()
    return compare_images(brief_rgb.astype(np.float32), spectral.astype(np.float32))


def test_the_brief_in_llvm_ad_spectral_is_within_the_stated_ciede2000_of_its_rgb_render(brief_rgb):
    metrics = spectral_difference(brief_rgb)
    assert metrics["de2000_mean"] < DE_MEAN_BOUND, metrics["de2000_mean"]
    assert metrics["de2000_p99"] < DE_P99_BOUND, metrics["de2000_p99"]


# Changes the bound must see (measured: red sphere turned green: p99 29.2; a warmer light
# (1, 0.9, 0.8): mean 1.89).
CAUGHT = {
    "the red sphere turned green": {
        "kd": (
            '<rgb name="diffuse_reflectance" value="0.9, 0.1, 0.1"/>',
            '<rgb name="diffuse_reflectance" value="0.1, 0.9, 0.1"/>',
        )
    },
    "a warmer light": {
        "light": (
            '<default name="light_intensity" value="1"/>',
            '<default name="light_intensity" value="1, 0.9, 0.8"/>',
        )
    },
}


@pytest.mark.parametrize("change", sorted(CAUGHT))
def test_the_spectral_bound_catches_a_colour_changed(change, brief_rgb, tmp_path):
    path = write_scene(tmp_path, brief_text(**CAUGHT[change]), "changed.xml")
    metrics = spectral_difference(brief_rgb, path)
    assert metrics["de2000_mean"] >= DE_MEAN_BOUND or metrics["de2000_p99"] >= DE_P99_BOUND, metrics


def test_scalar_spectral_renders_what_llvm_ad_spectral_renders():
    # measured: 4.4e-6 at most (float rounding of two engines), 8x8 at 4 spp
    scalar = rendered("scalar_spectral", width=8, height=8, spp=4)
    llvm = rendered("llvm_ad_spectral", width=8, height=8, spp=4)
    assert np.abs(scalar - llvm).max() < 1e-5


def test_mono_renders_the_luminance_of_the_rgb_render():
    # products of colours are not products of luminances: measured mean |mono - Y(rgb)| 6.9e-4
    # (0.36 % of the mean luminance 0.19), at most 0.043, 32x32 at 4 spp
    rgb = rendered("llvm_ad_rgb", width=32, height=32, spp=4)
    mono = rendered("llvm_ad_mono", width=32, height=32, spp=4)
    assert mono.shape == (32, 32, 1)
    difference = mono[..., 0] - rgb @ LUMINANCE
    assert np.abs(difference).mean() < 2e-3
    assert np.abs(difference).max() < 0.1


# ---- 1. Our colours, upsampled as Mitsuba's own ------------------------------------------------


def one_surface_scene(bsdf: dict, integrator: dict, light: bool = False, spp: int = 256) -> dict:
    """A 2x2 camera looking at a plane that fills its view, a metre away, facing it."""
    import mitsuba as mi

    scene = {
        "type": "scene",
        "integrator": integrator,
        "sensor": {
            "type": "perspective",
            "fov": 10,
            "film": {"type": "hdrfilm", "width": 2, "height": 2, "rfilter": {"type": "box"}},
            "sampler": {"type": "stratified", "sample_count": spp},
        },  # jittered
        "plane": {
            "type": "rectangle",
            "bsdf": bsdf,
            "to_world": mi.ScalarTransform4f().translate([0, 0, 1]).rotate([0, 1, 0], 180),
        },
    }
    if light:  # white light: an <rgb> intensity (a spectral variant's d65; a float would be flat)
        scene["light"] = {"type": "point", "position": [0, 0, 0], "intensity": {"type": "rgb", "value": [1.0] * 3}}
    return scene


COLOUR = [0.9, 0.5, 0.1]
NONE = {"specular_reflectance": 0.0}
WHITE_AMBIENT = {"type": "whitted", "ambient": 1.0, "shadows": False}
# (our BSDF, the whitted integrator, a point light?): pixels of COLOUR (about) under white light
SURFACES = {
    "checker3d colours under white ambient light": (
        {"type": "phong", **NONE, "diffuse_reflectance": {"type": "checker3d", "color0": COLOUR, "color1": COLOUR}},
        WHITE_AMBIENT,
        False,
    ),
    "phong kd under white ambient light": (
        {"type": "phong", **NONE, "diffuse_reflectance": COLOUR},
        WHITE_AMBIENT,
        False,
    ),
    "phong reflectivity mirroring a white background": (
        {"type": "phong", **NONE, "diffuse_reflectance": 0.0, "reflectivity": COLOUR},
        {"type": "whitted", "ambient": 0.0, "background": 1.0},
        False,
    ),
    "passthrough transmittance before a white background": (
        {"type": "passthrough", "transmittance": COLOUR, "bsdf": {"type": "phong", "diffuse_reflectance": 0.0, **NONE}},
        {"type": "whitted", "ambient": 0.0, "background": 1.0},
        False,
    ),
    "phong ks, the highlight of a white light": (
        {"type": "phong", "diffuse_reflectance": 0.0, "specular_reflectance": COLOUR, "exponent": 1.0},
        {"type": "whitted", "ambient": 0.0},
        True,
    ),
}


@pytest.mark.parametrize("variant", ["llvm_ad_spectral", "llvm_ad_mono"])
@pytest.mark.parametrize("surface", sorted(SURFACES))
def test_our_colours_under_white_light_develop_to_their_rgb_or_its_luminance(surface, variant):
    """A spectral variant upsamples our RGB as Mitsuba's srgb texture does, and white light (our
    ambient and background, Mitsuba's point light) as its d65: the film develops the RGB back.
    Measured at 256 jittered spp: within 3.9e-4 of the rgb render (the highlight's pixels are
    not COLOUR, n.l and r.v below 1 off the axis: the same in rgb); mono: its luminance, within
    7.6e-7."""
    import whitted

    import mitsuba as mi

    bsdf, integrator, light = SURFACES[surface]
    whitted.register("llvm_ad_rgb")
    expected = np.array(mi.render(mi.load_dict(one_surface_scene(bsdf, integrator, light), parallel=False)))
    whitted.register(variant)
    mi.set_log_level(mi.LogLevel.Error)
    image = np.array(mi.render(mi.load_dict(one_surface_scene(bsdf, integrator, light), parallel=False)))
    if variant.endswith("mono"):
        expected = expected @ LUMINANCE
        image = image[..., 0]
    assert np.abs(expected).max() > 0.5  # the surface shows its colour
    assert np.abs(image - expected).max() < (2e-6 if variant.endswith("mono") else 1e-3)


# ---- 1, 2. Our plugins under every integrator, in every variant ----------------------------------

INTEGRATORS = {
    "whitted": None,
    "path": {"type": "path"},
    "direct": {"type": "direct"},
    "volpath": {"type": "volpath"},
    "aov": {"type": "aov", "aovs": "albedo:albedo"},
    "prb": {"type": "prb"},
}
VARIANTS = ["llvm_ad_spectral", "llvm_ad_mono", "scalar_spectral", "scalar_rgb"]
CASES = [
    (variant, name)
    for variant in VARIANTS
    for name in INTEGRATORS
    if not (variant.startswith("scalar") and name == "prb")
]  # prb is a JIT integrator


@pytest.fixture(scope="module")
def rgb_references() -> dict:
    return {
        name: rendered("llvm_ad_rgb", integrator=spec, width=8, height=8, spp=16) for name, spec in INTEGRATORS.items()
    }


@pytest.mark.parametrize("variant, name", CASES, ids=[f"{v}-{n}" for v, n in CASES])
def test_the_brief_renders_finite_and_close_to_rgb_under_every_integrator_in_every_variant(
    variant, name, rgb_references
):
    """Every plugin of the brief (phong, passthrough, checker3d, planar, spheremap) under our
    integrator and Mitsuba's, 8x8 at 16 spp. Measured: the mean luminance within 2.4 % of the
    rgb render's (aov's albedo in spectral; 2.0 % path in scalar_rgb, another sampler), bound 6 %."""
    image = rendered(variant, integrator=INTEGRATORS[name], width=8, height=8, spp=16)
    reference = rgb_references[name][..., :3]
    assert np.isfinite(image).all()
    luminance = image[..., 0] if variant.endswith("mono") and name != "aov" else image[..., :3] @ LUMINANCE
    expected = reference @ LUMINANCE
    assert expected.mean() > 0
    assert abs(luminance.mean() - expected.mean()) < 0.06 * expected.mean()


MITSUBA_SCENES = ["mitsuba/materials.xml", "mitsuba/hard/light_inside_mask.xml", "mitsuba/cornell_box.xml"]


@pytest.mark.parametrize("variant", ["llvm_ad_spectral", "llvm_ad_mono"])
@pytest.mark.parametrize("name", MITSUBA_SCENES)
def test_scenes_of_mitsubas_own_plugins_render_with_whitted_in_spectral_and_mono(name, variant):
    """Every BSDF answers the integrator's virtual call with one type (a spectral variant's mask
    answered a plain Array4f, and Dr.Jit refused the call). 8x8 at 16 spp; measured: the mean
    luminance within 1.7 % of the rgb render's (materials.xml in spectral: its conductors' own
    spectra), bound 5 %."""
    path = SCENES / name
    reference = rendered("llvm_ad_rgb", path, width=8, height=8, spp=16)[..., :3] @ LUMINANCE
    image = rendered(variant, path, width=8, height=8, spp=16)
    luminance = image[..., 0] if variant.endswith("mono") else image[..., :3] @ LUMINANCE
    assert np.isfinite(image).all() and reference.mean() > 0
    assert abs(luminance.mean() - reference.mean()) < 0.05 * reference.mean()


def test_passthrough_samples_its_nested_bsdf_in_scalar_rgb():
    """scalar_rgb's Float is a Python float, which dr.one_minus_epsilon() refused (TypeError
    under path, direct and volpath: issue 18)."""
    import whitted

    import mitsuba as mi

    whitted.register("scalar_rgb")
    bsdf = mi.load_dict({"type": "passthrough", "transmittance": 0.5}, parallel=False)
    si = mi.SurfaceInteraction3f()
    si.wi, si.sh_frame = mi.Vector3f(0, 0, 1), mi.Frame3f(mi.Vector3f(0, 0, 1))
    sample, weight = bsdf.sample(mi.BSDFContext(), si, 0.9, mi.Point2f(0.5, 0.5))  # 0.9: the nested phong
    assert sample.pdf > 0 and mi.Frame3f.cos_theta(sample.wo) > 0
    assert all(w > 0 for w in weight)


# ---- 1. What is refused, in one line ------------------------------------------------------------


@pytest.mark.parametrize(
    "variant, instead",
    [
        ("llvm_ad_spectral_polarized", "llvm_ad_spectral"),
        ("scalar_spectral_polarized", "scalar_spectral"),
        ("llvm_ad_mono_polarized", "llvm_ad_mono"),
    ],
)
def test_a_polarised_variant_is_refused_in_one_line_with_the_variant_to_use(variant, instead):
    from whitted.errors import WhittedError
    from whitted.plugin.variant import check

    with pytest.raises(WhittedError) as refusal:
        check(variant)
    message = str(refusal.value)
    assert "\n" not in message and f"'{variant}'" in message and "polarised" in message
    assert f"whitted.register('{instead}')" in message


@pytest.mark.parametrize("variant", ["llvm_ad_spectral", "scalar_spectral", "llvm_ad_mono", "llvm_ad_rgb"])
def test_every_unpolarised_variant_is_accepted(variant):
    from whitted.plugin.variant import check

    assert check(variant) is None


def test_a_cuda_variant_without_a_gpu_is_refused_with_the_llvm_and_scalar_ones_to_use():
    from whitted.errors import WhittedError
    from whitted.plugin.variant import check

    import drjit as dr

    if dr.has_backend(dr.JitBackend.CUDA):
        pytest.skip("this machine has a CUDA GPU")
    with pytest.raises(WhittedError) as refusal:
        check("cuda_ad_spectral")
    message = str(refusal.value)
    assert "\n" not in message and "no CUDA GPU" in message
    assert "whitted.register('llvm_ad_spectral')" in message and "whitted.register('scalar_spectral')" in message


def test_a_spectral_render_whose_wavelengths_are_the_same_in_every_pixel_is_warned_of():
    """The brief's sampler (stratified, jitter off) at its 4 spp: every pixel's rays carry the
    same wavelengths, the image a colour cast (see the bounds above)."""
    import whitted
    from whitted import load_file

    whitted.register("llvm_ad_spectral")
    with pytest.warns(RuntimeWarning, match="jitter") as caught:
        load_file(BRIEF, **{"width": 8, "height": 8, "spp": 4})
    assert [str(w.message) for w in caught if "wavelength" in str(w.message)]


@pytest.mark.parametrize("variant", ["llvm_ad_spectral", "scalar_spectral"])
def test_unjittered_samplers_are_told_apart_by_their_samples_not_their_string(variant):
    """The warning asks the sampler's samples (Mitsuba exposes no jitter parameter): at the strata's
    centres for stratified, multijitter and orthogonal with jitter off, nowhere else."""
    import whitted
    from whitted.integrators.effects import samples_at_stratum_centres

    import mitsuba as mi

    whitted.register(variant)
    for sampler, jitter in [
        ("stratified", False),
        ("stratified", True),
        ("multijitter", False),
        ("multijitter", True),
        ("orthogonal", False),
        ("orthogonal", True),
        ("independent", None),
        ("ldsampler", None),
    ]:
        props = {"type": sampler, "sample_count": 49, **({"jitter": jitter} if jitter is not None else {})}
        assert samples_at_stratum_centres(mi.load_dict(props)) is (jitter is False), (sampler, jitter)


# ---- 4. An orthographic camera ------------------------------------------------------------------

ORTHOGRAPHIC = """<scene version="3.0.0">
    <integrator type="whitted"/>
    <sensor type="orthographic">
        <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="12"/><integer name="height" value="10"/>
            <rfilter type="box"/></film>
        <sampler type="stratified"><integer name="sample_count" value="4"/></sampler>
    </sensor>
    <emitter type="point"><point name="position" x="2" y="3" z="4"/></emitter>
    <shape type="sphere"><float name="radius" value="0.6"/><bsdf type="phong"/></shape>
</scene>"""


def test_an_orthographic_camera_casts_width_x_height_x_spp_camera_rays(tmp_path, llvm):
    """Its rays share one direction (ray.d has width 1); the lanes are the widest field's."""
    from whitted import load_file

    import mitsuba as mi

    scene = load_file(write_scene(tmp_path, ORTHOGRAPHIC))
    image = np.array(mi.render(scene))
    counts = scene.integrator().ray_counts()
    assert counts["camera"] == 12 * 10 * 4
    assert counts["shadow"] > 0 and image.max() > 0  # the sphere is seen and lit


# ---- 5. One name per ray kind -------------------------------------------------------------------


def test_ray_counts_and_the_statistics_line_name_each_kind_alike(llvm):
    from whitted.raykinds import RayKind
    from whitted.render.stats import RenderStats

    import mitsuba as mi

    scene = quiet_load(SCENES / "stages" / "10_transparent.xml", {"width": 8, "height": 8, "spp": 1})
    mi.render(scene)
    counts = scene.integrator().ray_counts()
    assert list(counts) == [kind.key for kind in RayKind] == [kind.label for kind in RayKind]
    assert counts["passthrough"] > 0
    line = RenderStats(
        width=8, height=8, spp=1, engine="llvm_ad_rgb", load_s=0, compile_s=0, render_s=1, rays=counts
    ).line()
    assert f"passthrough {counts['passthrough']}" in line and "pass-through" not in line


# ---- 6. A refusal, as a Python caller meets it ---------------------------------------------------

MEDIUM = """<scene version="3.0.0">
    <integrator type="whitted"/>
    <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="4"/>
        <integer name="height" value="4"/></film></sensor>
    <shape type="sphere"><point name="center" x="0" y="0" z="3"/><bsdf type="diffuse"/>
        <medium type="homogeneous" name="interior"/></shape>
</scene>"""
PYTHON_WAY_OUT = "mi.render(scene, integrator=mi.load_dict({'type': 'volpath'}))"


def medium_scene(tmp_path, variant):
    import whitted

    import mitsuba as mi

    whitted.register(variant)
    return mi.load_file(str(write_scene(tmp_path, MEDIUM)), parallel=False)  # as a Python user loads it


def test_inside_mi_render_a_jit_variant_wraps_the_refusal_which_is_its_cause(tmp_path):
    """Dr.Jit 1.5's custom operation (mi.render's) raises its own RuntimeError for whatever the
    integrator raises (measured for RuntimeError and Exception subclasses, ValueError, TypeError,
    KeyboardInterrupt, SystemExit): the reason is the cause, in Python's words."""
    from whitted.integrators.effects import Refusal

    import mitsuba as mi

    scene = medium_scene(tmp_path, "llvm_ad_rgb")
    with pytest.raises(RuntimeError) as error:
        mi.render(scene)
    cause = error.value.__cause__
    assert isinstance(cause, Refusal)
    assert "participating media" in str(cause) and PYTHON_WAY_OUT in str(cause)
    assert "--integrator" not in str(cause)


def test_in_a_scalar_variant_mi_render_raises_the_refusal_itself(tmp_path):
    from whitted.integrators.effects import Refusal

    import mitsuba as mi

    scene = medium_scene(tmp_path, "scalar_rgb")
    with pytest.raises(Refusal, match="participating media") as refusal:
        mi.render(scene)
    assert isinstance(refusal.value, RuntimeError) and PYTHON_WAY_OUT in str(refusal.value)


def test_the_integrators_prepare_raises_the_refusal_before_any_render(tmp_path):
    from whitted.integrators.effects import Refusal

    scene = medium_scene(tmp_path, "llvm_ad_rgb")
    with pytest.raises(Refusal) as refusal:
        scene.integrator().prepare(scene)
    message = str(refusal.value)
    assert "\n" not in message and PYTHON_WAY_OUT in message


def test_the_command_line_is_given_its_own_options_as_the_way_out(tmp_path):
    """While the whitted command runs (`whitted.plugin.variant.speaking_to("cli")`, as cli.main runs
    every command), the way out is ``--integrator volpath``; the same refusal from Python says
    mi.render(...)."""
    from whitted.integrators.effects import Refusal
    from whitted.plugin.variant import speaking_to

    scene = medium_scene(tmp_path, "llvm_ad_rgb")

    def prepare():
        with pytest.raises(Refusal) as refusal:
            scene.integrator().prepare(scene)
        return str(refusal.value)

    with speaking_to("cli"):
        assert "--integrator volpath" in prepare()
    assert PYTHON_WAY_OUT in prepare()
