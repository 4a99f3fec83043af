"""The whitted integrator (Mitsuba's units) against Mitsuba's own integrators, which no one here wrote.

Whitted's paths are a part of the path space: at max_depth 1, the first hit's direct light by
emitter sampling, which is what `direct` computes with emitter sampling only; deeper, that plus
the delta chains (mirror, refraction, straight on), which `path` follows too. So:

- scenes/mitsuba/cornell_box.xml is mi.cornell_box(): `path` renders the file and the dict to the
  same image (seed 3, 16 x 16, 4 spp) to float32 precision, 1e-5 of the image's maximum
  (measured 2.4e-7 on pixels up to 9.7: the two build their float32 transforms differently).
- max_depth 1, shadow_mode "opaque": whitted equals `direct` {"emitter_samples": k,
  "bsdf_samples": 0} in expectation, on mi.cornell_box() (32 x 32, 64 spp, k = 4 for both) and on
  scenes/mitsuba/materials.xml (every kind of light, seven of Mitsuba's BSDFs; 64 x 24, 16 spp,
  whitted 4 emitter samples, `direct` k = 1: Mitsuba 3.9's `direct` adds a delta light once per
  emitter sample without dividing by their number (mitsuba3 issue #1861, PR #1863), so at k > 1
  its point, spot and directional lights come out k times too bright: 0.489 against 0.274 here).
  The statistic: 16 renders of each at independent seeds; the difference of their means, of the
  image and of each 4 x 4 block per channel, over its standard error estimated from the spread of
  the 16 (Welch): |z| <= 4 for the image, <= 5 for every block. Measured: the box 0.11016 (direct)
  - 0.10978 (whitted), difference -3.8e-4, standard error 4.4e-4 (z -0.84), blocks |z| <= 3.5;
  materials 0.27304 / 0.27395, +9.1e-4, 6.4e-4 (z +1.43), blocks <= 2.9. A whitted image 2%
  brighter reaches the box's image bound (z 4.0), 1% brighter breaks its block bound (z 13:
  tested).
- On materials.xml lit only by its delta lights (spot, directional), stratified sampling without
  jitter, box filter, 1 spp, the two are deterministic and equal: |whitted - direct| <= 1e-6 +
  1e-5 |direct| in every pixel (measured: 0 for one light, 5e-8 for both). With both lights
  `direct` picks one per sample (at 1 spp always the same one), so there whitted is compared with
  the sum of `direct` on each light alone.
- Where Whitted's paths are all the paths there are, whitted equals `path` (or `volpath`). path's
  max_depth M counts hits as whitted's D does for the emitters seen (an emitter at the M-th hit
  counts) but samples emitters at hits 1 .. M - 1 only, whitted at 1 .. D. So on a scene seen
  only through delta chains ending at an emitter, M = D (tested: at D = 2 path M = 3 adds 27% of
  the pixels); on one lit only by point lights, M = D + 1; with both, path at D + 1 covers every
  path of whitted at D, and more.
  (a) A lamp seen only in mirrors: deterministic, equal to float precision (1e-5 relative,
  measured 6e-8) up to 3 bounces; beyond, where the two start their bounce rays a different
  distance off the surface, 5 pixels differ by up to 1.3e-3, and with Mitsuba's offset given to
  whitted the images are equal to the last bit at D = 8. Seen through glass spheres and slabs and
  mirrors: equal in expectation (32 x 32, whitted 4 spp, path 16 spp, 16 seeds each; measured
  z -1.7, blocks |z| <= 3.7). Through the holes of a mask: whitted's tinted shadows are volpath's
  (2e-4 relative, measured 1.1e-4, an offset effect too).
  (b) A point light, a mirror sphere and diffuse walls of albedo eps: path - whitted is the light
  that bounced off the walls at least twice, eps^2 A + eps^3 B + ..., never negative (but for
  rounding, 1e-6 of the maximum), and with the same random numbers (same seed, 16 spp without
  jitter, no Russian roulette) its ratio for eps = 0.05 and 0.025 is 4 (1 + O(eps)): within
  [3.9, 4.25], measured 4.04 (and 4.08 for 0.1 / 0.05; (path - whitted) / eps^2 = 0.086 and 0.088).
- On scenes/mitsuba/cornell_spheres.xml (32 x 32; whitted max_depth 8, 16 spp; path 9, 32 spp;
  8 seeds each): path - whitted, the light Whitted leaves out (interreflection, the caustic), is
  > -5 sigma in every 4 x 4 block and its image mean > 10 sigma (measured: -0.5 sigma at worst;
  the mean 0.0403 = 24% of path's 0.1645, 28 sigma).
Whole file: 6 s with Dr.Jit's kernel cache warm, 11 s cold, on 2 cores.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from conftest import SCENES, save_failure, scene_xml, write_scene

MITSUBA_SCENES = SCENES / "mitsuba"
CORNELL_BOX = MITSUBA_SCENES / "cornell_box.xml"
CORNELL_SPHERES = MITSUBA_SCENES / "cornell_spheres.xml"
MATERIALS = MITSUBA_SCENES / "materials.xml"
SEEDS = 16  # independent renders per integrator, for the standard errors
IMAGE_Z = 4.0  # |mean difference| / standard error, whole image
BLOCK_Z = 5.0  # the same per 4 x 4 block and channel
BLOCK = 4
FLOAT_ERROR = 1e-5  # relative: float32 rounding, the floor of a standard error


# ---- Helpers -------------------------------------------------------------------------------------


def whitted(**settings):
    import mitsuba as mi

    return mi.load_dict({"type": "whitted", "units": "mitsuba", **settings})


def stock(kind: str, **settings):
    import mitsuba as mi

    return mi.load_dict({"type": kind, **settings})


def renders(scene, integrator, spp: int, first_seed: int, count: int = SEEDS) -> np.ndarray:
    """(count, H, W, 3) float64: ``count`` renders at seeds first_seed, first_seed + 1, ..."""
    import mitsuba as mi

    return np.array(
        [
            np.array(mi.render(scene, integrator=integrator, seed=first_seed + k, spp=spp), dtype=np.float64)[..., :3]
            for k in range(count)
        ]
    )


def blocks(stack: np.ndarray, size: int = BLOCK) -> np.ndarray:
    """Means over size x size pixel blocks: (K, H, W, 3) -> (K, H / size, W / size, 3)."""
    k, h, w, c = stack.shape
    return stack.reshape(k, h // size, size, w // size, size, c).mean(axis=(2, 4))


def welch_z(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(mean a - mean b) / its standard error, over the first axis (independent renders). Where
    neither varies (a lamp seen in a mirror is the same at every seed) the error is float32's
    rounding: FLOAT_ERROR of the value, so that a difference of rounding is not a difference."""
    se = np.sqrt(
        a.var(axis=0, ddof=1) / len(a)
        + b.var(axis=0, ddof=1) / len(b)
        + np.square(FLOAT_ERROR * np.abs(a.mean(axis=0)))
    )
    return (a.mean(axis=0) - b.mean(axis=0)) / np.maximum(se, 1e-300)


def assert_equal_in_expectation(name: str, ours: np.ndarray, theirs: np.ndarray) -> None:
    image_z = float(welch_z(ours.mean(axis=(1, 2, 3)), theirs.mean(axis=(1, 2, 3))))
    block_z = welch_z(blocks(ours), blocks(theirs))
    worst = float(np.abs(block_z).max())
    if abs(image_z) > IMAGE_Z or worst > BLOCK_Z:
        folder = save_failure(name, whitted=ours.mean(axis=0), mitsuba=theirs.mean(axis=0))
        pytest.fail(
            f"{name}: image z = {image_z:.2f} (bound {IMAGE_Z}), worst block z = {worst:.2f} "
            f"(bound {BLOCK_Z}) at {np.unravel_index(np.abs(block_z).argmax(), block_z.shape)}; "
            f"means saved in {folder}"
        )


def cornell_box_dict(size: int, spp: int) -> dict:
    import mitsuba as mi

    scene = mi.cornell_box()
    scene["sensor"]["film"]["width"] = scene["sensor"]["film"]["height"] = size
    scene["sensor"]["sampler"]["sample_count"] = spp
    return scene


def materials_variant(folder: Path, lights: tuple[str, ...], deterministic: bool) -> Path:
    """materials.xml with only the lights named by id (its emitters and emitting shapes), texture
    paths made absolute; ``deterministic``: stratified sampling without jitter and a box filter."""
    root = ET.parse(MATERIALS).getroot()
    for element in list(root):
        emitting = element.tag == "emitter" or (element.tag == "shape" and element.find("emitter") is not None)
        if emitting and element.get("id") not in lights:
            root.remove(element)
    for string in root.iter("string"):
        if string.get("name") == "filename":
            string.set("value", str((MATERIALS.parent / string.get("value")).resolve()))
    if deterministic:
        sensor = root.find("sensor")
        sensor.remove(sensor.find("sampler"))
        sampler = ET.SubElement(sensor, "sampler", type="stratified")
        ET.SubElement(sampler, "integer", name="sample_count", value="$spp")
        ET.SubElement(sampler, "boolean", name="jitter", value="false")
        film = sensor.find("film")
        film.remove(film.find("rfilter"))
        ET.SubElement(film, "rfilter", type="box")
    return write_scene(folder, ET.tostring(root, encoding="unicode"), f"materials_{'_'.join(lights)}.xml")


def load(path: Path, **values):
    import mitsuba as mi

    return mi.load_file(str(path), parallel=False, **values)


# ---- The scene file is Mitsuba's Cornell box -----------------------------------------------------


def test_cornell_box_xml_renders_under_path_exactly_as_mitsubas_cornell_box_dict(llvm):
    import mitsuba as mi

    path = stock("path", max_depth=8)  # the dict's own integrator
    from_dict = np.array(mi.render(mi.load_dict(cornell_box_dict(16, 4), parallel=False), integrator=path, seed=3))
    from_file = np.array(mi.render(load(CORNELL_BOX, width=16, height=16, spp=4), integrator=path, seed=3))
    assert from_dict.shape == from_file.shape == (16, 16, 3)
    assert from_dict.std() > 0.1  # a lit box, not a black image
    # float32 transforms built in another order (the dict's T().translate().rotate().scale() vs
    # the file's steps): measured 2.4e-7 at most, on pixels up to 9.7
    assert np.abs(from_dict - from_file).max() <= 1e-5 * np.abs(from_dict).max()


# ---- At max_depth 1: direct with emitter sampling only ------------------------------------------


@pytest.fixture(scope="module")
def cornell_box_direct():
    """(whitted, direct): 16 renders each of mi.cornell_box() at 32 x 32, 64 spp, max_depth 1."""
    import whitted as package

    import mitsuba as mi

    package.register("llvm_ad_rgb")
    scene = mi.load_dict(cornell_box_dict(32, 64), parallel=False)
    return (
        renders(scene, whitted(max_depth=1, shadow_mode="opaque", emitter_samples=4), 64, 0),
        renders(scene, stock("direct", emitter_samples=4, bsdf_samples=0), 64, 1000),
    )


def test_whitted_at_depth_1_equals_direct_with_emitter_sampling_on_mitsubas_cornell_box(cornell_box_direct):
    ours, theirs = cornell_box_direct
    assert ours.mean() > 0.05
    assert_equal_in_expectation("against_direct_cornell_box", ours, theirs)


def test_the_comparison_with_direct_sees_a_whitted_image_one_percent_too_bright(cornell_box_direct):
    ours, theirs = cornell_box_direct
    assert np.abs(welch_z(blocks(1.01 * ours), blocks(theirs))).max() > BLOCK_Z  # measured 13


def test_whitted_at_depth_1_equals_direct_with_emitter_sampling_on_the_material_preview(llvm):
    scene = load(MATERIALS, width=64, height=24, spp=16)
    ours = renders(scene, whitted(max_depth=1, shadow_mode="opaque", emitter_samples=4), 16, 0)
    # emitter_samples 1: with more, Mitsuba 3.9's direct counts each delta light that many times
    theirs = renders(scene, stock("direct", emitter_samples=1, bsdf_samples=0), 16, 1000)
    assert ours.mean() > 0.1
    assert_equal_in_expectation("against_direct_materials", ours, theirs)


@pytest.mark.parametrize("lights", [("spot",), ("sun",), ("spot", "sun")], ids="+".join)
def test_whitted_at_depth_1_equals_direct_exactly_under_delta_lights(tmp_path, lights, llvm):
    import mitsuba as mi

    ours = whitted(max_depth=1, shadow_mode="opaque")
    theirs = stock("direct", emitter_samples=1, bsdf_samples=0)
    scene = load(materials_variant(tmp_path, lights, deterministic=True), width=96, height=36, spp=1)
    image = np.array(mi.render(scene, integrator=ours), dtype=np.float64)
    reference = sum(
        np.array(
            mi.render(load(materials_variant(tmp_path, (light,), True), width=96, height=36, spp=1), integrator=theirs),
            dtype=np.float64,
        )
        for light in lights
    )
    assert (image > 0).mean() > 0.1  # the spheres and the floor are lit (the spot: its cone)
    np.testing.assert_allclose(image, reference, rtol=1e-5, atol=1e-6)


# ---- Where Whitted's paths are all the paths: path -------------------------------------------------

# A lamp behind the camera, facing the scene; its own BSDF black. Nothing else emits or is smooth.
# MIRRORS: a plane mirror facing the camera, a silver mirror floor, a copper sphere.
LAMP_BEHIND = """<shape type="rectangle">
        <transform name="to_world"><scale value="6"/><rotate y="1" angle="180"/><translate z="1.5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="0.9, 0.7, 0.5"/></emitter>
    </shape>"""
MIRRORS = """<shape type="rectangle">
        <transform name="to_world"><scale value="4"/><rotate y="1" angle="6"/><translate z="-6"/></transform>
        <bsdf type="conductor"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="4" y="3"/><rotate x="1" angle="-90"/><translate y="-1.3" z="-3"/></transform>
        <bsdf type="conductor"><string name="material" value="Ag"/></bsdf>
    </shape>
    <shape type="sphere"><point name="center" x="-0.9" y="-0.1" z="-4"/><float name="radius" value="0.6"/>
        <bsdf type="conductor"><string name="material" value="Cu"/></bsdf></shape>"""
GLASS = """<shape type="sphere"><point name="center" x="0.9" y="0.3" z="-3.5"/><float name="radius" value="0.8"/>
        <bsdf type="dielectric"><float name="int_ior" value="1.5"/></bsdf></shape>
    <shape type="cube">
        <transform name="to_world"><scale x="0.7" y="0.4" z="0.12"/><rotate y="1" angle="25"/>
            <translate x="-0.8" y="0.9" z="-3"/></transform>
        <bsdf type="dielectric"><float name="int_ior" value="1.5"/></bsdf>
    </shape>"""


def independent_sampler(xml: str) -> str:
    """conftest's scene with an independent sampler instead of the stratified one (no jitter)."""
    start, end = xml.index('<sampler type="stratified">'), xml.index("</sampler>") + len("</sampler>")
    independent = '<sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>'
    return xml[:start] + independent + xml[end:]


def mirror_scene(tmp_path):
    """The lamp seen only in mirrors: a plane mirror, a mirror floor and a copper sphere, with
    chains of 1 to 3 bounces and, in the wedge between the sphere and the floor, longer ones.
    Stratified sampling without jitter, 1 spp, box filter."""
    return load(write_scene(tmp_path, scene_xml(LAMP_BEHIND + MIRRORS, width=32, height=32, fov=50)))


def mirror_renders(scene, whitted_depth: int, path_depth: int):
    """(whitted, path) of ``scene``; path with rr_depth 100 (no Russian roulette): both
    deterministic."""
    import mitsuba as mi

    return (
        np.array(mi.render(scene, integrator=whitted(max_depth=whitted_depth)), dtype=np.float64),
        np.array(mi.render(scene, integrator=stock("path", max_depth=path_depth, rr_depth=100)), dtype=np.float64),
    )


@pytest.mark.parametrize("depth", [2, 3])
def test_whitted_equals_path_exactly_on_a_lamp_seen_only_in_mirrors(tmp_path, depth, llvm):
    """path follows the one chain there is, at the same depth as whitted's (M = D); measured:
    6e-8 at most. (From 4 bounces on, chains in the wedge between the sphere and the floor
    magnify where each bounce's ray starts, which whitted and path choose differently: 5 pixels
    differ by up to 1.3e-3 at D = 6. The next test gives whitted path's offset.)"""
    ours, theirs = mirror_renders(mirror_scene(tmp_path), depth, depth)
    assert (ours > 0).mean() > 0.4  # the lamp in the mirrors: 43% of the pixels at D = 2, 70% at 3
    np.testing.assert_allclose(ours, theirs, rtol=1e-5, atol=1e-6)


def test_whitted_with_mitsubas_ray_offset_equals_path_on_mirror_chains_of_any_length(tmp_path, monkeypatch, llvm):
    """A secondary ray of whitted starts 8.9e-5 (max|p| + 1e-3 x the scene's extent) off its
    surface, one of Mitsuba's 8.9e-5 (max|p| + 1). With the floor set to Mitsuba's 1, whitted at
    D = 8 is path at M = 8 on the mirror scene (measured: equal to the last bit)."""
    import whitted.integrators.whitted as module

    scene = mirror_scene(tmp_path)
    extent = max(float(v) for v in scene.bbox().extents())  # 12: the lamp's width
    monkeypatch.setattr(module, "OFFSET_FLOOR", 1.0 / extent)
    ours, theirs = mirror_renders(scene, 8, 8)
    assert (ours > 0).mean() > 0.6  # measured 72%
    np.testing.assert_allclose(ours, theirs, rtol=1e-6, atol=1e-7)


def test_paths_max_depth_counts_an_emitter_seen_in_mirrors_as_whitteds_does(tmp_path, llvm):
    """At whitted's depth 2 the lamp shows in the plane mirror but not in the sphere's reflection
    of the plane or in the floor's (3 hits): path at M = 3 shows it there too, so M = D is the
    match, not D + 1."""
    ours, theirs = mirror_renders(mirror_scene(tmp_path), 2, 3)
    assert (np.abs(theirs - ours) > 1e-3).any(axis=-1).mean() > 0.1  # measured: 27% of the pixels
    assert (theirs - ours).min() >= -1e-6  # and path M = 3 only adds to it


def test_whitted_equals_path_in_expectation_on_a_lamp_seen_only_through_glass_and_mirrors(tmp_path, llvm):
    """path picks reflection or refraction at each glass hit with the Fresnel probability; whitted
    takes both, each with its weight: the same chains (M = D = 10, no Russian roulette)."""
    xml = independent_sampler(scene_xml(LAMP_BEHIND + MIRRORS + GLASS, width=32, height=32, fov=50))
    scene = load(write_scene(tmp_path, xml))
    ours = renders(scene, whitted(max_depth=10), 4, 0)
    theirs = renders(scene, stock("path", max_depth=10, rr_depth=100), 16, 1000)
    assert (ours.mean(axis=0) > 0).mean() > 0.5
    assert_equal_in_expectation("against_path_glass", ours, theirs)


MASK_OVER_FLOOR = """<shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/><translate y="-1" z="-4"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.6, 0.5"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="1.2"/><rotate x="1" angle="-90"/><translate y="0.2" z="-4"/></transform>
        <bsdf type="mask">
            <texture type="checkerboard" name="opacity">
                <float name="color0" value="0"/><float name="color1" value="1"/>
                <transform name="to_uv"><scale value="4"/></transform>
            </texture>
            <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf></bsdf>
        </bsdf>
    </shape>
    <emitter type="point"><point name="position" x="0.3" y="2.5" z="-4.2"/><rgb name="intensity" value="10"/></emitter>"""


def test_whitteds_tinted_shadows_are_volpaths_through_the_holes_of_a_mask(tmp_path, llvm):
    """A black checkerboard mask (opacity 0 or 1) between a point light and a floor: the light
    reaches the floor through the holes, as volpath's shadow rays see through null lobes (path's
    do not: its image is 29% of this one). Deterministic (no jitter, 1 spp, opacity 0 or 1, so
    volpath's choice at the mask is certain); whitted D = 3, volpath M = 4. Equal to 2e-4
    relative: where the camera sees the floor through a hole, whitted's ray goes on from
    8.9e-5 (max|p| + 1e-3 x extent) off the mask, volpath's from 8.9e-5 (max|p| + 1), and the
    floor's point moves (measured 1.1e-4; 0 with Mitsuba's offset)."""
    import mitsuba as mi

    xml = scene_xml(MASK_OVER_FLOOR, width=32, height=32, fov=50, origin="0, 1.2, 0", target="0, -0.5, -4")
    scene = load(write_scene(tmp_path, xml))
    ours = np.array(mi.render(scene, integrator=whitted(max_depth=3)), dtype=np.float64)
    theirs = np.array(mi.render(scene, integrator=stock("volpath", max_depth=4)), dtype=np.float64)
    assert (ours > 0).any(axis=-1).mean() > 0.25  # measured 35%: the floor in the light of the holes
    np.testing.assert_allclose(ours, theirs, rtol=2e-4, atol=1e-6)


def albedo_walls(eps: float) -> str:
    """A point light over a floor and two walls of diffuse albedo eps, with a mirror sphere."""
    walls = "".join(
        f"""<shape type="rectangle"><transform name="to_world">{steps}</transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="{eps}, {eps * 0.8}, {eps * 0.6}"/></bsdf></shape>"""
        for steps in (
            '<scale value="4"/><rotate x="1" angle="-90"/><translate y="-1" z="-4"/>',
            '<scale value="4"/><translate z="-7"/>',
            '<scale value="4"/><rotate y="1" angle="90"/><translate x="-2.5" z="-4"/>',
        )
    )
    return (
        walls
        + """<shape type="sphere">
        <point name="center" x="0.6" y="-0.3" z="-4.5"/><float name="radius" value="0.7"/><bsdf type="conductor"/>
    </shape>
    <emitter type="point"><point name="position" x="1" y="1.5" z="-3"/><rgb name="intensity" value="20"/></emitter>"""
    )


@pytest.fixture(scope="module")
def eps_renders(tmp_path_factory):
    """{eps: (whitted, path)} on the albedo-eps scene, same seed, 16 spp without jitter, 32 x 32:
    whitted D = 4, path M = 5 (both light the 4th hit), rr_depth 100."""
    import whitted as package

    import mitsuba as mi

    package.register("llvm_ad_rgb")
    folder = tmp_path_factory.mktemp("eps")
    images = {}
    for eps in (0.05, 0.025):
        scene = load(
            write_scene(folder, scene_xml(albedo_walls(eps), width=32, height=32, spp=16, fov=50), f"eps_{eps}.xml")
        )
        images[eps] = tuple(
            np.array(mi.render(scene, integrator=integrator, seed=7), dtype=np.float64)
            for integrator in (whitted(max_depth=4), stock("path", max_depth=5, rr_depth=100))
        )
    return images


def test_path_minus_whitted_is_never_negative_where_the_only_smooth_bsdf_has_albedo_eps(eps_renders):
    for eps, (ours, theirs) in eps_renders.items():
        assert ours.mean() > 0
        # the first bounce of path is whitted's term: only float rounding may go below it
        assert (theirs - ours).min() >= -1e-5 * ours.max(), eps


def test_path_minus_whitted_scales_as_albedo_squared(eps_renders):
    """The light Whitted leaves out bounced off the walls twice or more: eps^2 A + eps^3 B + ...
    (the same random numbers at both eps), so halving eps divides it by 4 (1 + O(eps))."""
    (ours, theirs), (ours_half, theirs_half) = eps_renders[0.05], eps_renders[0.025]
    missing, missing_half = (theirs - ours).mean(), (theirs_half - ours_half).mean()
    assert missing > 1e-3 * theirs.mean()  # a difference well above rounding
    np.testing.assert_allclose(ours, 2.0 * ours_half, rtol=1e-5, atol=1e-7)  # whitted is linear in eps
    assert 3.9 <= missing / missing_half <= 4.25, missing / missing_half


# ---- The Cornell box with Whitted's spheres: path adds, never takes away ---------------------------


def test_path_adds_light_to_whitted_on_the_cornell_box_with_a_mirror_and_a_glass_sphere(llvm):
    """path at M = 9 covers every path of whitted at D = 8; what it adds (the light between the
    walls, the caustic under the glass sphere) is positive: every 4 x 4 block of path - whitted
    > -5 sigma, and the image mean > 10 sigma."""
    scene = load(CORNELL_SPHERES, width=32, height=32, spp=16)
    ours = renders(scene, whitted(max_depth=8), 16, 0, count=8)
    theirs = renders(scene, stock("path", max_depth=9), 32, 1000, count=8)
    block_z = welch_z(blocks(theirs), blocks(ours))
    image_z = float(welch_z(theirs.mean(axis=(1, 2, 3)), ours.mean(axis=(1, 2, 3))))
    if block_z.min() <= -5.0 or image_z <= 10.0:
        folder = save_failure("against_path_cornell_spheres", whitted=ours.mean(axis=0), path=theirs.mean(axis=0))
        pytest.fail(f"worst block z {block_z.min():.2f}, image z {image_z:.1f}; means saved in {folder}")
