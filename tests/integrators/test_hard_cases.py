"""The hard cases (scenes/hard/*.xml): each renders finite, the two Mitsuba variants agree, and each
shows the property it exists for, checked against the Whitted formula or a render of a changed scene.

- Every hard case: no NaN or Inf in llvm_ad_rgb, scalar_rgb or the reference; scalar_rgb and
  llvm_ad_rgb agree within 1e-4 (33 x 33, 1 spp), except in the few pixels named in AMBIGUOUS whose
  camera ray lies exactly on an edge, a silhouette, a cell line or a tangent (why, per scene).
  (Mitsuba against the reference is tests/test_crosscheck.py.)
- One test per hard case for its property. Expected numbers come from the model of
  plugins/whitted/integrators/whitted.py, evaluated here in numpy (float64) on rays built like
  Mitsuba's perspective camera (checked against Mitsuba's own in test_numpy_camera_is_mitsubas):

      L = ambient kd + sum_lights S I (kd max(0, n.l) + ks max(0, r.v)^exponent [n.l > 0])
          + reflect_weight L(mirror) + transmit_weight L(transmitted)

  with ambient 0.2, falloff "none", tinted shadows (S: the product of the pass-through
  transmittances crossed), or from a second render of the scene changed in tmp_path.
- A few "the test can fail" checks: the same check run on a deliberately broken copy of a scene.

The six-rectangle cubes' faces reach 1e-5 past their edges: with faces ending exactly at the edges,
llvm_ad_rgb rays through an edge missed both rectangles and showed the cube's inside.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ElementTree
from pathlib import Path

from whitted.images.exr import encode_exr
from whitted.images.textures import read_texture
from whitted.render import render_file

import numpy as np
import pytest

from conftest import ROOT, edited_copy

HARD = ROOT / "scenes" / "hard"
HARD_FILES = sorted(HARD.glob("*.xml"))
SIZE = 33  # the scenes' own default size; their comments name pixels at 33 x 33
CENTRE = SIZE // 2
LLVM, SCALAR = "llvm_ad_rgb", "scalar_rgb"
AMBIENT = 0.2  # every hard case but tir_slab (ambient 1) uses the integrator's default 0.2

# tir_slab has no light on purpose: the loader says so with a RuntimeWarning.
pytestmark = pytest.mark.filterwarnings("ignore:.*the scene has no light:RuntimeWarning")


# ---- Renders, each made once per session ---------------------------------------------------------

_RENDERS: dict = {}


def rendered(path, engine: str = LLVM, **overrides):
    """(image (H, W, 3) float64, ray counts) of ``path``: engine is a Mitsuba variant or "reference"."""
    key = (str(path), engine, tuple(sorted(overrides.items())))
    if key not in _RENDERS:
        if engine == "reference":
            image, stats = render_file(path, engine="reference", extra=overrides)
        else:
            image, stats = render_file(path, variant=engine, extra=overrides)
            if engine != LLVM:  # leave the plugins registered for llvm, as the other test files expect
                import whitted

                whitted.register(LLVM)
        _RENDERS[key] = (np.asarray(image, dtype=np.float64), dict(stats.rays))
    return _RENDERS[key]


def image_of(path, engine: str = LLVM, **overrides) -> np.ndarray:
    return rendered(path, engine, **overrides)[0]


def changed(tmp_path: Path, name: str, *edits, out: str | None = None) -> Path:
    """`edited_copy` of this folder's scene ``name``."""
    return edited_copy(HARD / f"{name}.xml", tmp_path, *edits, out=out)


def shape_block(comment: str) -> str:
    """Regex for the XML comment starting with ``comment`` and the <shape> element after it."""
    return r"\s*<!-- " + re.escape(comment) + r".*?</shape>"


# ---- The scene's camera and light, read from the file ------------------------------------------


def numbers(text: str) -> np.ndarray:
    return np.array([float(v) for v in text.replace(",", " ").split()])


def camera_of(path: Path) -> dict:
    root = ElementTree.parse(path).getroot()
    sensor = root.find("sensor")
    lookat = sensor.find("transform/lookat")
    fov = float(sensor.find("float[@name='fov']").get("value"))
    return {key: numbers(lookat.get(key)) for key in ("origin", "target", "up")} | {"fov": fov}


def light_of(path: Path) -> np.ndarray:
    point = ElementTree.parse(path).getroot().find("emitter/point[@name='position']")
    return np.array([float(point.get(axis)) for axis in "xyz"])


def normalize(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def dot(a, b):
    return np.sum(np.asarray(a) * np.asarray(b), axis=-1)


def camera_rays(path: Path, size: int = SIZE):
    """(origin (3,), unit directions (size, size, 3)) of the pixel-centre rays of the scene's camera.

    Mitsuba's perspective camera with fov along x: film x = 0 (left) is camera +x = cross(up, dir),
    film y = 0 (top) is camera +y; pixel (row, col) has its centre at ((col + 0.5) / W, (row + 0.5) / H).
    """
    cam = camera_of(path)
    forward = normalize(cam["target"] - cam["origin"])
    left = normalize(np.cross(cam["up"], forward))
    up = np.cross(forward, left)
    half = math.tan(math.radians(cam["fov"]) / 2)
    f = (np.arange(size) + 0.5) / size
    x, y = (1 - 2 * f) * half, (1 - 2 * f) * half
    d = x[None, :, None] * left + y[:, None, None] * up + forward
    return cam["origin"], normalize(d)


def plane_t(o, d, axis: int, value: float):
    """Ray parameter where rays o + t d meet the plane p[axis] = value (inf behind or parallel)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (value - o[..., axis]) / d[..., axis]
    return np.where(np.isfinite(t) & (t > 0), t, np.inf)


def sphere_t(o, d, centre, radius):
    """Nearest t > 0 where unit-direction rays meet the sphere (inf: miss); also the ray's distance
    of closest approach to the centre (for telling tangent rays apart)."""
    f = o - np.asarray(centre, float)
    b = dot(f, d)
    closest = np.linalg.norm(f - b[..., None] * d, axis=-1)
    disc = radius**2 - closest**2
    root = np.sqrt(np.maximum(disc, 0.0))
    near, far = -b - root, -b + root
    t = np.where(near > 0, near, far)
    return np.where((disc >= 0) & (t > 0), t, np.inf), closest


def segment_misses_sphere(p, q, centre, radius, margin: float = 0.0):
    """True where the segment p -> q passes further than radius * (1 + margin) from the centre."""
    seg = q - p
    with np.errstate(divide="ignore", invalid="ignore"):  # a zero-length segment: its start point
        s = np.nan_to_num(np.clip(dot(np.asarray(centre) - p, seg) / dot(seg, seg), 0.0, 1.0))
    nearest = p + s[..., None] * seg
    return np.linalg.norm(nearest - centre, axis=-1) > radius * (1 + margin)


def phong(p, n_out, view_dir, kd, light, ks=0.0, exponent=1.0, ambient=AMBIENT, visible=1.0):
    """The Whitted local term at points p: n_out the outward normal, view_dir the incoming ray's
    direction, one point light of intensity 1 without falloff, shadow transmittance ``visible``."""
    kd = np.asarray(kd, float)
    # turned toward the viewer (as the integrator: flipped only where strictly behind, not at n.v = 0)
    n = np.where((dot(n_out, view_dir) > 0)[..., None], -n_out, n_out)
    with np.errstate(invalid="ignore"):  # a point on the light: l = 0 / 0 (NaN: unlit)
        l = normalize(light - p)
    v = -np.asarray(view_dir)
    n_dot_l = dot(n, l)
    r_dot_v = np.maximum(dot(2 * n_dot_l[..., None] * n - l, v), 0.0)
    with np.errstate(divide="ignore"):  # 0 ** tiny exponent
        highlight = np.asarray(ks, float) * (r_dot_v**exponent)[..., None]
    direct = kd * n_dot_l[..., None] + highlight
    lit = (n_dot_l > 0)[..., None]
    return ambient * kd + np.where(lit, np.asarray(visible, float) * direct, 0.0)


def pixels_of(mask) -> list[tuple[int, int]]:
    return [(int(r), int(c)) for r, c in np.argwhere(mask)]


def worst(values, expected, mask=None):
    """(max |values - expected| over mask, the pixel where it is) for messages."""
    error = np.abs(np.asarray(values) - np.asarray(expected))
    error = error.max(axis=-1) if error.ndim == 3 else error
    if mask is not None:
        error = np.where(mask, error, 0.0)
    where = np.unravel_index(np.argmax(error), error.shape)
    return float(error[where]), tuple(int(i) for i in where)


# ---- 0. The numpy camera used below is Mitsuba's -------------------------------------------------


@pytest.mark.parametrize("name", ["cube_corner", "checker_boundaries", "tir_slab", "spheremap_pole"])
def test_numpy_camera_is_mitsubas(name):
    import whitted
    from whitted import load_file

    import drjit as dr
    import mitsuba as mi

    whitted.register(LLVM)
    path = HARD / f"{name}.xml"
    sensor = load_file(path).sensors()[0]
    rows, cols = np.meshgrid(np.arange(SIZE), np.arange(SIZE), indexing="ij")
    position = mi.Point2f(
        ((cols.ravel() + 0.5) / SIZE).astype(np.float32), ((rows.ravel() + 0.5) / SIZE).astype(np.float32)
    )
    ray, _ = sensor.sample_ray(0.0, 0.5, position, mi.Point2f(0.5))
    theirs = np.array(ray.d, dtype=np.float64).T.reshape(SIZE, SIZE, 3)
    origin, ours = camera_rays(path)
    error, where = worst(theirs, ours)
    # float32 directions: a few 1e-8 from rounding.
    assert error < 1e-6, f"{name}: numpy camera ray differs from Mitsuba's by {error:.2e} at {where}"
    assert dr.width(ray.o) == SIZE * SIZE


# ---- 1. Every hard case: finite everywhere, scalar_rgb = llvm_ad_rgb --------------------------


def _pixels(*where):
    mask = np.zeros((SIZE, SIZE), dtype=bool)
    for rows, cols in where:
        mask[rows, cols] = True
    return mask


# Pixels whose camera ray the scene puts exactly on a degenerate spot, where the two variants'
# float32 rounding (LLVM fuses multiply-adds, scalar does not; the centre column's ray has
# d.x = 0 exactly in llvm and -3e-8 in scalar) legitimately picks a different but valid answer.
# Only these pixels are excused from the 1e-4 agreement; what each may show instead is checked by
# the scene's own property test below.
AMBIGUOUS = {
    # The centre row meets the trunc wall exactly on y = -3, the centre column on z = -2 (the
    # wall, and the floor's two pixels too: z = -2 is a line of its checker as well): int() of
    # -3 -/+ 1 ulp picks either neighbouring cell. 16 of these 65 pixels differ, by a cell colour.
    "checker_boundaries": _pixels((CENTRE, slice(None)), (slice(None), CENTRE)),
    # The centre pixel sees the corner (1, 1, 1), the centre column below it the vertical edge
    # x = z = 1: either face may answer (5 pixels differ so). Two more differ because llvm shows
    # the cube's inside there: a defect, asserted by test_cube_corner_edge_rays_see_one_of_the_faces.
    "cube_corner": _pixels((slice(CENTRE, None), CENTRE)),
    # The centre column lies in the plane x = 1 of the right face, the centre row in y = 1 of the
    # top face: those rays graze the cube's silhouette and may hit its front face's edge or miss.
    "cube_edge_on": _pixels((slice(CENTRE, None), CENTRE), (CENTRE, slice(0, CENTRE + 1))),
    # The centre column runs along the seam x = 0 of the two cubes: red or blue may answer (12
    # pixels differ so; two more are llvm's holes, asserted by test_cubes_touching_seam_...).
    "cubes_touching": _pixels((slice(None), CENTRE)),
    # The centre row's columns 8 and 24 and the centre column's rows 8 and 24 are tangent to the
    # sphere (its radius is chosen so): hit or miss, or a hit whose normal, and so n.l, moves by
    # ~1e-3 for a 1e-7 change of the ray.
    "grazing_sphere": _pixels((CENTRE, [8, 24]), ([8, 24], CENTRE)),
    # The mirror point of the light on the exponent-1e4 wall: max(0, r.v)^1e4 turns a float32
    # rounding of r.v (~6e-8) into a relative error of 1e4 * 6e-8 = 6e-4 (measured: 8e-4 on 1.47).
    # Checked instead to a relative 5e-3 (1e4 times 4 ulp of r.v) below.
    "phong_exponents": _pixels((CENTRE, 8)),
    # The centre ray meets the radius-1e-6 glass sphere; where on it decides the refracted
    # direction: a 3e-8 change of the ray tilts the normal there by 0.15 rad, enough to miss the
    # radius-1e-6 sphere behind (llvm sees the red sphere, scalar the wall).
    "tiny_sphere": _pixels((CENTRE, CENTRE)),
}
VARIANT_TOL = 1e-4  # the bound at a small size
HIGHLIGHT_REL_TOL = 5e-3  # phong_exponents' mirror pixel: 1e4 * 4 ulp(1) of r.v


@pytest.mark.filterwarnings("error::RuntimeWarning:whitted.reference")  # no 0 / 0 in the reference
@pytest.mark.parametrize("path", HARD_FILES, ids=lambda p: p.stem)
def test_hard_case_is_finite_and_variants_agree(path):
    fast = image_of(path, LLVM)
    slow = image_of(path, SCALAR)
    reference = image_of(path, "reference")
    for engine, image in (("llvm_ad_rgb", fast), ("scalar_rgb", slow), ("reference", reference)):
        assert image.shape == (SIZE, SIZE, 3), f"{path.stem}: {engine} image is {image.shape}"
        bad = ~np.isfinite(image).all(axis=-1)
        assert bad.sum() == 0, f"{path.stem}: {engine} has NaN/Inf at pixels {pixels_of(bad)}"
    excused = AMBIGUOUS.get(path.stem, np.zeros((SIZE, SIZE), dtype=bool))
    error, where = worst(fast, slow, ~excused)
    assert error <= VARIANT_TOL, (
        f"{path.stem}: |scalar - llvm| = {error:.3g} at pixel {where} "
        f"(llvm {fast[where]}, scalar {slow[where]}) > {VARIANT_TOL}"
    )
    if path.stem == "phong_exponents":
        rel = float(np.abs(fast[excused] - slow[excused]).max() / np.abs(slow[excused]).max())
        assert rel <= HIGHLIGHT_REL_TOL, f"phong_exponents highlight: relative {rel:.3g}"


# ---- 2. Each hard case's own property ----------------------------------------------------------

# -- parallel_mirrors: a binary tree of branches whose energy falls with depth --


def depth_increments(path, engine=LLVM, depths=range(1, 9)) -> np.ndarray:
    """What each extra depth adds to the image's sum: sum(depth k) - sum(depth k - 1), k = 1 ..."""
    sums = [image_of(path, engine, max_depth=k).sum() for k in depths]
    return np.diff([0.0, *sums])


def energy_falls(increments: np.ndarray) -> list[str]:
    """What is wrong with these per-depth increments (empty: each adds less than the last, toward 0)."""
    problems = []
    if not (increments >= 0).all():
        problems.append(f"a deeper render is darker: increments {np.round(increments, 4)}")
    if not (np.diff(increments) < 0).all():
        problems.append(f"an extra depth adds as much as the one before: {np.round(increments, 4)}")
    # Toward 0: each mirror round trip keeps at most 0.6 (left mirror) x 0.79 (right: 0.7 * (1 - 0.3)
    # reflected + 0.3 passed) of the branch weight, so two depths on at most ~0.47 is left (the
    # local terms differ a little from hit to hit; measured 0.16 .. 0.28). Depth 8 adds < 1 %.
    two_step = increments[2:] / increments[:-2]
    if not (two_step < 0.5).all():
        problems.append(f"two depths on, the increment keeps {np.round(two_step, 3)} (>= 0.5)")
    if not increments[-1] < 0.01 * increments.sum():
        problems.append(f"depth {len(increments)} still adds {increments[-1]:.4g} of {increments.sum():.4g}")
    return problems


@pytest.mark.parametrize("engine", [LLVM, "reference"])
def test_parallel_mirrors_each_extra_depth_adds_less_than_the_last(engine):
    increments = depth_increments(HARD / "parallel_mirrors.xml", engine)
    problems = energy_falls(increments)
    assert not problems, "parallel_mirrors: " + "; ".join(problems)


def test_parallel_mirrors_check_fails_for_lossless_mirrors(tmp_path):
    # The test can fail: perfect mirrors (reflectivity 1, nothing passed through) lose nothing per
    # bounce, so the increments no longer shrink toward 0.
    path = changed(
        tmp_path,
        "parallel_mirrors",
        (r'name="reflectivity" value="0\.[67]"', 'name="reflectivity" value="1"', 2),
        (r'name="transmittance" value="0\.3"', 'name="transmittance" value="0"', 1),
    )
    problems = energy_falls(depth_increments(path))
    assert problems, "lossless mirrors passed the energy check"


# -- scale_1 / scale_1e-3 / scale_1e4: the same scene at three scales --

SCALES = {"1e-3": 1e-3, "1": 1.0, "1e4": 1e4}
# The scale-1 scene's spheres (centre, radius), read off scale_1.xml: they may shadow or hide the floor.
SCALE_1_SPHERES = [((0, 1, -6), 1.0), ((-2.5, 1.2, -7), 1.2), ((2.2, 0.8, -5), 0.8), ((1.2, 0.5, -3), 0.5)]
# Same image: every direction and normal is scale-free and the integrator's spawn offsets are in
# proportion to the scene, so the scaled scenes differ from scale 1 only by float32 rounding of
# positions (relative ~6e-8), magnified by the exponent-80 highlight of the mirror sphere: measured
# 1.6e-5 (llvm and scalar, both scales). 1e-4 is 6x that. (Mitsuba's own spawn_ray offset, which
# the integrator used before it had its own, is 9e-5 world units at any scale: it moved tinted
# shadows by up to 0.42 at scale 1e-3.) The reference, float64 with relative offsets: 4e-13.
SCALE_TOL = {LLVM: 1e-4, "reference": 1e-9}


def scale_path(scale: str) -> Path:
    return HARD / f"scale_{scale}.xml"


def test_the_scaled_scenes_are_the_scale_1_scene_scaled():
    base = {k: np.asarray(v) for k, v in camera_of(scale_path("1")).items()}
    for name, factor in SCALES.items():
        cam = camera_of(scale_path(name))
        for key in ("origin", "target"):
            assert np.allclose(cam[key], factor * base[key], rtol=1e-12), f"scale_{name} {key} {cam[key]}"
        assert np.allclose(light_of(scale_path(name)), factor * light_of(scale_path("1")), rtol=1e-12)


@pytest.mark.parametrize("engine", [LLVM, "reference"])
def test_scale_1e4_renders_as_scale_1(engine):
    error, where = worst(image_of(scale_path("1e4"), engine), image_of(scale_path("1"), engine))
    assert error <= SCALE_TOL[engine], f"scale_1e4 differs from scale_1 by {error:.3g} at {where} ({engine})"


@pytest.mark.parametrize("engine", [LLVM, "reference"])
def test_scale_1e_3_renders_as_scale_1(engine):
    small, base = image_of(scale_path("1e-3"), engine), image_of(scale_path("1"), engine)
    error, where = worst(small, base)
    big = int((np.abs(small - base).max(-1) > 0.01).sum())
    assert error <= SCALE_TOL[engine], (
        f"scale_1e-3 differs from scale_1 by {error:.3g} at {where} ({engine}; {big} pixels over 0.01)"
    )


def open_floor(path: Path, factor: float):
    """(mask of pixels seeing the floor y = 0 lit, with no sphere in front nor toward the light,
    expected value there): 0.2 kd + kd n.l with kd 0.5, n = +y, no highlight (ks 0)."""
    origin, d = camera_rays(path)
    light = light_of(path)
    t = plane_t(origin, d, 1, 0.0)
    p = origin + np.where(np.isfinite(t), t, 0.0)[..., None] * d
    # the floor rectangle: x in [-10, 10], z in [-16, 4] at scale 1
    mask = np.isfinite(t) & (np.abs(p[..., 0]) < 10 * factor) & (np.abs(p[..., 2] + 6 * factor) < 10 * factor)
    for centre, radius in SCALE_1_SPHERES:
        centre, radius = factor * np.asarray(centre, float), factor * radius
        # 1 % of the radius clear of every sphere, on the way in and on the way to the light
        mask &= segment_misses_sphere(np.broadcast_to(origin, p.shape), p, centre, radius, 0.01)
        mask &= segment_misses_sphere(p, np.broadcast_to(light, p.shape), centre, radius, 0.01)
    expected = phong(p, np.array([0.0, 1.0, 0.0]), d, [0.5, 0.5, 0.5], light)
    return mask, expected


# Shadow acne would darken floor pixels to the ambient 0.1. A float32 hit point gives n.l to ~1e-7
# (measured 2e-7 at all three scales); 2e-6 is 10x that.
FLOOR_TOL = 2e-6


@pytest.mark.parametrize("scale", SCALES)
def test_scaled_floor_is_lit_by_the_formula_without_shadow_acne(scale):
    path = scale_path(scale)
    mask, expected = open_floor(path, SCALES[scale])
    image = image_of(path)
    assert mask.sum() > 300, f"scale_{scale}: only {mask.sum()} open floor pixels to check"
    error, where = worst(image, expected, mask)
    dark = int((mask & (np.abs(image - AMBIENT * 0.5).max(-1) < 1e-6)).sum())
    assert error <= FLOOR_TOL, (
        f"scale_{scale}: open floor pixel {where} is {image[where]}, the formula "
        f"says {expected[where]} (|diff| {error:.3g}); {dark} pixels at ambient only"
    )


# -- tir_slab: looking up from inside glass; past the critical angle nothing is transmitted --


def fresnel_leaving_glass(cos_i, ior=1.5):
    """Unpolarised Fresnel reflectance from glass (ior) into air; 1 past the critical angle."""
    sin_t2 = ior**2 * (1 - cos_i**2)
    cos_t = np.sqrt(np.maximum(0.0, 1 - sin_t2))
    rs = (ior * cos_i - cos_t) / (ior * cos_i + cos_t)
    rp = (cos_i - ior * cos_t) / (cos_i + ior * cos_t)
    return np.where(sin_t2 >= 1, 1.0, (rs**2 + rp**2) / 2)


def test_tir_slab_past_the_critical_angle_shows_only_the_reflected_branch():
    path = HARD / "tir_slab.xml"
    image, rays = rendered(path)
    _, d = camera_rays(path)
    cos_i = d[..., 1]  # the ceiling's normal is +y; every camera ray goes up into it
    cos_critical = math.sqrt(1 - 1 / 1.5**2)
    assert abs(math.degrees(math.acos(cos_i[CENTRE, CENTRE])) - math.degrees(math.asin(1 / 1.5))) < 1e-9
    tir = cos_i < cos_critical - 1e-6  # 1e-6: the centre pixel is on the critical angle itself
    escapes = cos_i > cos_critical + 1e-6
    assert tir.sum() > 300 and escapes.sum() > 200 and (tir | escapes).sum() == SIZE * SIZE - 1
    # Ambient 1, no light: a surface shows kd, a ray leaving shows the background 1. The camera ray
    # meets the ceiling (glass: no local term): F of it goes down to the floor (kd 0.25), 1 - F up
    # out of the glass to the background. Past the critical angle F = 1 and the image is 0.25
    # exactly: any transmitted weight would add (1 - F) * 1.
    expected = 0.25 * fresnel_leaving_glass(cos_i) + (1 - fresnel_leaving_glass(cos_i))
    error, where = worst(image[..., 0], 0.25, tir)
    assert error <= 1e-6, f"tir_slab: TIR pixel {where} is {image[where]}, not 0.25 (the reflected branch only)"
    # Below the critical angle, F from the Fresnel equations; F's slope grows without bound toward
    # the critical angle, where a float32 direction (~6e-8) moves it most: measured 1.3e-6. 2e-5.
    error, where = worst(image[..., 0], expected, escapes)
    assert error <= 2e-5, (
        f"tir_slab: pixel {where} is {image[where][0]:.6f}, the Fresnel split says {expected[where]:.6f}"
    )
    # On the critical angle itself F = 1 (0.25; measured) or, a rounding inside it, F = 1 - O(sqrt(1e-7)).
    centre = image[CENTRE, CENTRE, 0]
    assert 0.25 - 1e-6 <= centre <= 0.3, f"tir_slab: the critical-angle pixel is {centre}"
    # Rays: every camera ray is reflected (F > 0 everywhere), only the escaping ones are refracted.
    assert rays["reflected"] == SIZE * SIZE, rays
    assert escapes.sum() <= rays["refracted"] <= escapes.sum() + 1, (rays, int(escapes.sum()))


# -- eta_one_glass: index-matched glass is no glass --

NO_GLASS = shape_block("the index-matched glass sphere")
# Mitsuba: F = 0, the rays go straight on, but each crossing restarts the ray 8.9e-5 (max|p| + ...)
# ~7e-4 off the surface along its normal, partly sideways to the ray: the wall and the sphere
# behind are met up to ~1.5e-3 away, which moves their shading (n.l, the exponent-20/40
# highlights) by up to 7.3e-4 (measured). 2e-3; a checker cell flipping would be >= 0.1. The
# reference restarts along the ray itself: the same rays, 2e-13.
ETA_ONE_TOL = {LLVM: 2e-3, "reference": 1e-9}


@pytest.mark.parametrize("engine", [LLVM, "reference"])
def test_eta_one_glass_renders_as_the_scene_without_it(engine, tmp_path):
    glass, rays = rendered(HARD / "eta_one_glass.xml", engine)
    without, _ = rendered(changed(tmp_path, "eta_one_glass", (NO_GLASS, "", 1)), engine)
    error, where = worst(glass, without)
    assert error <= ETA_ONE_TOL[engine], (
        f"eta_one_glass ({engine}): {error:.3g} at {where} from the "
        f"scene without the glass: {glass[where]} vs {without[where]}"
    )
    # ... and the glass is really crossed: refracted rays, no mirror branch (F = 0 spawns none).
    assert rays["refracted"] > 500 and rays["reflected"] == 0, rays


def test_eta_one_glass_check_fails_for_mismatched_glass(tmp_path):
    # The test can fail: ext_ior 1.4 against int_ior 1.5 (eta 1.07, F0 = 0.1 %) bends the rays.
    path = changed(tmp_path, "eta_one_glass", (r'name="ext_ior" value="1\.5"', 'name="ext_ior" value="1.4"', 1))
    without = changed(tmp_path, "eta_one_glass", (NO_GLASS, "", 1), out="without.xml")
    error, _ = worst(image_of(path), image_of(without))
    assert error > 10 * ETA_ONE_TOL[LLVM], f"a slightly mismatched glass differs by only {error:.3g}"


# -- camera_in_glass / camera_in_passthrough / light_in_passthrough: one surface in the way --

F0 = ((1.5 - 1) / (1.5 + 1)) ** 2  # 0.04: glass head on, either way through


def test_camera_in_glass_sees_the_world_through_one_surface_head_on(tmp_path):
    # From the sphere's centre every camera ray leaves head on: 1 - F0 of it goes on to the world
    # ahead (the scene without the glass); F0 comes back through the centre, leaves the far side
    # head on into the world behind the camera (that scene seen by a camera turned round, whose
    # pixel (H-1-row, col) looks exactly the opposite way), and so on while depth lasts: the sphere
    # at depths 1, 2, .., 6 (max_depth), the world at 2, .., 6 after 0, 1, .., 4 inner reflections:
    #   (1 - F0)(1 + F0^2 + F0^4) ahead + (1 - F0)(F0 + F0^3) behind.
    path = HARD / "camera_in_glass.xml"
    no_glass = (shape_block("the glass sphere around the camera"), "", 1)
    ahead = image_of(changed(tmp_path, "camera_in_glass", no_glass, out="ahead.xml"))
    behind = image_of(
        changed(
            tmp_path,
            "camera_in_glass",
            no_glass,
            (r'target="0\.3, 0\.4, -1"', 'target="0.3, 0.4, 1"', 1),
            out="behind.xml",
        )
    )[::-1]
    expected = (1 - F0) * (1 + F0**2 + F0**4) * ahead + (1 - F0) * (F0 + F0**3) * behind
    image, rays = rendered(path)
    # Head on, the refracted ray keeps its line (the offset is along it): float32 rounding only,
    # measured 4e-7.
    error, where = worst(image, expected)
    assert error <= 1e-5, (
        f"camera_in_glass: pixel {where} is {image[where]}, (1 - F0) ahead + F0 (1 - F0) "
        f"behind ... gives {expected[where]} (|diff| {error:.3g})"
    )
    assert rays["refracted"] == 5 * SIZE * SIZE and rays["reflected"] == 5 * SIZE * SIZE, rays


def test_camera_in_passthrough_sees_the_world_tinted_t_once(tmp_path):
    # Each camera ray meets the bubble once, from inside: (1 - T) of the bubble's own look (ambient
    # kd, and kd n.l for the inner side facing the light, whose shadow ray leaves through the bubble
    # once more: S = T) plus T of the world straight on (the scene without the bubble).
    path = HARD / "camera_in_passthrough.xml"
    t = np.array([0.6, 0.8, 0.6])
    kd = np.array([0.1, 0.3, 0.1])
    centre, radius = np.array([0.3, 0.4, 0.0]), 2.0
    world = image_of(
        changed(tmp_path, "camera_in_passthrough", (shape_block("the pass-through sphere around the camera"), "", 1))
    )
    origin, d = camera_rays(path)
    assert np.allclose(origin, centre)
    p = centre + radius * d
    bubble = phong(p, d, d, kd, light_of(path), visible=t)  # outward normal d, seen from inside
    expected = (1 - t) * bubble + t * world
    image = image_of(path)
    error, where = worst(image, expected)
    assert error <= 1e-5, (
        f"camera_in_passthrough: pixel {where} is {image[where]}, (1 - T) bubble + "
        f"T world gives {expected[where]} (|diff| {error:.3g})"
    )


def test_light_in_passthrough_lights_the_world_through_t(tmp_path):
    # The light at the lantern's centre: every floor and wall point is lit through one surface,
    # S = T. Seen through the lantern: (1 - T) of its outer side (ambient only: the light is behind
    # it, n.l < 0), then T of the ray on: (1 - T) of the inner far side (ambient + kd n.l with
    # n.l = 1, nothing in between), then T of the world behind (lit through T, as above).
    path = HARD / "light_in_passthrough.xml"
    light = light_of(path)
    t = np.array([0.7, 0.5, 0.3])
    kd_lantern = np.array([0.6, 0.4, 0.2])
    origin, d = camera_rays(path)
    t_floor, t_wall = plane_t(origin, d, 1, -2.0), plane_t(origin, d, 2, -14.0)
    on_wall = t_wall < t_floor
    t_world = np.minimum(t_floor, t_wall)
    assert np.isfinite(t_world).all(), "every pixel should see the floor or the wall"
    p = origin + t_world[..., None] * d
    normal = np.where(on_wall[..., None], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0])
    kd = np.where(on_wall[..., None], [0.3, 0.5, 0.7], [0.5, 0.5, 0.5])
    world = phong(p, normal, d, kd, light, visible=t)
    t_lantern, closest = sphere_t(origin, d, light, 1.5)
    seen = np.isfinite(t_lantern)
    inner = AMBIENT * kd_lantern + kd_lantern * 1.0
    expected = np.where(seen[..., None], (1 - t) * AMBIENT * kd_lantern + t * ((1 - t) * inner + t * world), world)
    image = image_of(path)
    assert 100 < seen.sum() < 600, seen.sum()
    assert np.abs(closest - 1.5).min() > 1e-3, "a camera ray grazes the lantern: pick another pixel set"
    # float32 rounding only (measured 4e-7 lit through T, 8e-7 through the lantern, where the ray
    # restarts twice ~1e-3 aside but the floor's and wall's n.l hardly change over 1e-3).
    error, where = worst(image, expected)
    what = "through the lantern" if seen[where] else "lit through T"
    assert error <= 1e-5, (
        f"light_in_passthrough: pixel {where} ({what}) is {image[where]}, the formula "
        f"gives {expected[where]} (|diff| {error:.3g})"
    )
    # The same world without the lantern is lit with S = 1: brighter by (1 - T) kd n.l.
    without = image_of(changed(tmp_path, "light_in_passthrough", (shape_block("the pass-through sphere"), "", 1)))
    error, where = worst(without, phong(p, normal, d, kd, light), ~seen)
    assert error <= 1e-5, f"light_in_passthrough without the lantern: {error:.3g} at {where}"


# -- light_on_surface: the light in the wall's plane, at the point the centre pixel sees --


def test_light_on_surface_leaves_its_wall_ambient_and_lights_the_rest_by_the_formula():
    path = HARD / "light_on_surface.xml"
    light = light_of(path)
    origin, d = camera_rays(path)
    centre, radius = np.array([1.5, -1.0, -7.0]), 1.0
    t_wall, t_floor = plane_t(origin, d, 2, -10.0), plane_t(origin, d, 1, -2.0)
    t_sphere, closest = sphere_t(origin, d, centre, radius)
    nearest = np.minimum(np.minimum(t_wall, t_floor), t_sphere)
    assert np.isfinite(nearest).all()
    p = origin + nearest[..., None] * d
    on_wall, on_sphere = nearest == t_wall, nearest == t_sphere
    on_floor = (nearest == t_floor) & (t_floor < t_wall)
    assert on_wall[CENTRE, CENTRE] and np.allclose(p[CENTRE, CENTRE], light)
    image = image_of(path)
    # The wall: l lies in its plane for every wall point (and is 0 / 0 at the centre pixel), so
    # n.l = 0: ambient only, 0.2 x 0.5, everywhere on it, no NaN, no highlight.
    # The centre pixel's point is the light itself: exactly ambient. Elsewhere float32 rounding
    # leaves n.l = +-1e-7 .. 1e-6 (worst next to the light): measured 7e-7 above 0.1.
    assert np.abs(image[CENTRE, CENTRE] - AMBIENT * 0.5).max() < 1e-8, image[CENTRE, CENTRE]  # float32 0.1
    error, where = worst(image, AMBIENT * 0.5, on_wall)
    assert error <= 1e-5, f"light_on_surface: wall pixel {where} is {image[where]}, not the ambient 0.1"
    # The floor, in the sphere's shadow or not (pixels whose shadow ray passes within 0.1 % of the
    # sphere's radius left out), and the sphere (lit from behind: only its rim has n.l > 0).
    shadowless = segment_misses_sphere(p, np.broadcast_to(light, p.shape), centre, radius)
    clear = segment_misses_sphere(p, np.broadcast_to(light, p.shape), centre, radius, 1e-3)
    shadowed = ~segment_misses_sphere(p, np.broadcast_to(light, p.shape), centre, radius, -1e-3)
    floor = phong(
        p,
        np.array([0.0, 1.0, 0.0]),
        d,
        [0.4, 0.5, 0.6],
        light,
        ks=0.5,
        exponent=20,
        visible=shadowless[..., None].astype(float),
    )
    sphere = phong(p, normalize(p - centre), d, [0.9, 0.3, 0.1], light, ks=1.0, exponent=30)
    check_floor = on_floor & (clear | shadowed)
    check_sphere = on_sphere & (closest < radius * (1 - 1e-3))
    assert (on_floor & shadowed).sum() > 10 and check_sphere.sum() > 30
    for mask, expected, what in ((check_floor, floor, "floor"), (check_sphere, sphere, "sphere")):
        error, where = worst(image, expected, mask)
        # float32 rounding of the hit point, through the exponent-20/30 highlights: ~1e-6.
        assert error <= 2e-5, (
            f"light_on_surface: {what} pixel {where} is {image[where]}, the formula "
            f"gives {expected[where]} (|diff| {error:.3g})"
        )


# -- spheremap_nx / spheremap_pole: the asin mapping where asin's argument is 1 --


def bilinear_clamp(image, u, v):
    """Mitsuba's bilinear bitmap lookup with wrap_mode "clamp" (uv (0, 0) = the file's top left),
    as `spheremap` reads its filename: s = 0 and s = 1 are opposite sides of the sphere."""
    h, w, _ = image.shape
    x, y = np.asarray(u) * w - 0.5, np.asarray(v) * h - 0.5  # texel centres at half-integers
    x0, y0 = np.floor(x), np.floor(y)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]
    xa, xb = np.clip(x0, 0, w - 1).astype(int), np.clip(x0 + 1, 0, w - 1).astype(int)
    ya, yb = np.clip(y0, 0, h - 1).astype(int), np.clip(y0 + 1, 0, h - 1).astype(int)
    return (1 - fy) * ((1 - fx) * image[ya, xa] + fx * image[ya, xb]) + fy * (
        (1 - fx) * image[yb, xa] + fx * image[yb, xb]
    )


def spheremap_kd(image, n):
    """The brief's mapping: s = asin(n.x) / pi + 1/2, t = asin(n.y) / pi + 1/2, looked up at (s, 1 - t)."""
    s = np.arcsin(np.clip(n[..., 0], -1, 1)) / np.pi + 0.5
    t = np.arcsin(np.clip(n[..., 1], -1, 1)) / np.pi + 0.5
    return bilinear_clamp(image, s, 1 - t)


def ramp_texture(path: Path) -> np.ndarray:
    """A 16 x 16 linear EXR whose every texel differs: R = ((col + 0.5) / 16)^2, G = ((row + 0.5) / 16)^3.

    Unlike globe.png, whose grid lines make s = 0, 1/8, .., 1 and t = 1/2, 1 all the same yellow,
    it tells any wrong (s, t) apart, and a wrapped edge from a clamped one.
    """
    f = (np.arange(16) + 0.5) / 16
    ramp = np.stack(np.broadcast_arrays(f[None, :] ** 2, f[:, None] ** 3, np.full((16, 16), 0.5)), axis=-1)
    encode_exr(path, ramp)
    return ramp.astype(np.float32).astype(np.float64)


@pytest.mark.parametrize("name, axis", [("spheremap_nx", 0), ("spheremap_pole", 1)])
def test_spheremap_at_asin_1_shows_the_texture_at_the_formulas_s_t(name, axis, tmp_path):
    path = HARD / f"{name}.xml"
    origin, d = camera_rays(path)
    light = light_of(path)
    t_hit, closest = sphere_t(origin, d, [0.0, 0.0, 0.0], 3.0)
    on_sphere = np.isfinite(t_hit)
    p = origin + np.where(on_sphere, t_hit, 0.0)[..., None] * d
    n = normalize(p)
    assert abs(n[CENTRE, CENTRE, axis] - 1) < 1e-12, f"{name}: the centre pixel sees n = {n[CENTRE, CENTRE]}"
    assert np.allclose(light, origin)  # lit head on from the eye: n.l = 1 at the centre pixel
    # With the scene's globe.png: the centre pixel is kd * (ambient + n.l) = 1.2 kd(s, t).
    globe = read_texture(ROOT / "scenes" / "textures" / "globe.png")
    image = image_of(path)
    expected = 1.2 * spheremap_kd(globe, n[CENTRE, CENTRE])
    assert np.abs(image[CENTRE, CENTRE] - expected).max() < 1e-5, (image[CENTRE, CENTRE], expected)
    # With a texture that tells every (s, t) apart, the whole globe.
    ramp = ramp_texture(tmp_path / "ramp.exr")
    ramped = image_of(changed(tmp_path, name, (r'value="[^"]*globe\.png"', f'value="{tmp_path / "ramp.exr"}"', 1)))
    expected = phong(p, n, d, spheremap_kd(ramp, n), light)
    # n.x (n.y) = 1 - ~6e-8 in float32 at the centre moves s (t) by sqrt(2 * 6e-8) / pi = 1.1e-4,
    # 1.8e-3 texel; at the clamped edge the lookup is flat, so only rounding is left (measured
    # 1e-7). Elsewhere float32 rounding through asin's slope: measured 5.5e-6 next to the centre.
    # The edge texel itself, not a blend with the opposite edge: with wrap "repeat" the centre
    # would average the image's last and first columns (R 0.47 instead of 0.94 here).
    centre_error = np.abs(ramped[CENTRE, CENTRE] - expected[CENTRE, CENTRE]).max()
    assert centre_error < 1e-5, (
        f"{name}: centre pixel {ramped[CENTRE, CENTRE]}, the formula "
        f"{expected[CENTRE, CENTRE]}: s, t wrong, or the image wrapped?"
    )
    rest = on_sphere & (np.abs(closest - 3.0) > 3e-3)  # off the silhouette too
    rest[CENTRE, CENTRE] = False
    error, where = worst(ramped, expected, rest)
    assert error < 5e-5, f"{name}: globe pixel {where} is {ramped[where]}, the formula gives {expected[where]}"


# -- checker_boundaries: the brief's int() checker across 0 and negative cells --

CHECKER_WALL = (np.array([0.1, 0.1, 0.1]), np.array([0.8, 0.0, 0.8]))  # trunc, axes yz, on x = -10
CHECKER_FLOOR = (np.array([0.9, 0.9, 0.9]), np.array([0.1, 0.4, 0.1]))  # floor, axes xz, on y = -6.3


def checker_expected(path: Path, wall_rounding=np.trunc):
    """(expected image, mask of pixels on a cell line, mask of wall pixels) from the formula."""
    origin, d = camera_rays(path)
    light = light_of(path)
    t_wall, t_floor = plane_t(origin, d, 0, -10.0), plane_t(origin, d, 1, -6.3)
    on_wall = t_wall < t_floor
    p = origin + np.minimum(t_wall, t_floor)[..., None] * d
    wall_cell = wall_rounding(p[..., 1]) + wall_rounding(p[..., 2])  # ((int(y) + int(z)) % 2)
    floor_cell = np.floor(p[..., 0]) + np.floor(p[..., 2])
    odd = np.where(on_wall, np.mod(wall_cell, 2) == 1, np.mod(floor_cell, 2) == 1)
    colours = np.where(
        on_wall[..., None],
        np.where(odd[..., None], *CHECKER_WALL[::-1]),
        np.where(odd[..., None], *CHECKER_FLOOR[::-1]),
    )
    normal = np.where(on_wall[..., None], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    expected = phong(p, normal, d, colours, light)
    # a pixel whose point is within 1e-6 of a cell line in either axis of its pattern
    a = np.where(on_wall, p[..., 1], p[..., 0])
    on_line = (np.abs(a - np.round(a)) < 1e-6) | (np.abs(p[..., 2] - np.round(p[..., 2])) < 1e-6)
    return expected, on_line, on_wall, p


def checker_mismatches(image, path):
    expected, on_line, _, _ = checker_expected(path)
    error = np.abs(image - expected).max(axis=-1)
    return np.argwhere((error > 1e-5) & ~on_line)  # float32 shading: ~1e-7; a wrong cell: >= 0.07


def test_checker_boundaries_follow_int_y_plus_int_z():
    path = HARD / "checker_boundaries.xml"
    expected, on_line, on_wall, p = checker_expected(path)
    # The lines the scene's comment names: the centre row at y = -3, the centre column at z = -2
    # (on the wall; the centre column's floor pixels lie on the floor's line z = -2 too).
    assert on_line[CENTRE].all() and on_line[:, CENTRE].all() and on_line.sum() == 2 * SIZE - 1
    # trunc and floor disagree where exactly one of y, z is negative: y < 0 < z (columns 0-6) and
    # z < 0 < y (rows 0-2) here: 264 pixels, so the check below tells the brief's int() from floor().
    tells = ~on_line & (np.abs(expected - checker_expected(path, np.floor)[0]).max(-1) > 0.05)
    assert tells.sum() > 200 and (p[tells][:, 1] * p[tells][:, 2] < 0).all(), tells.sum()
    _, d = camera_rays(path)
    normal = np.where(on_wall[..., None], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    either = [
        phong(p, normal, d, np.where(on_wall[..., None], c_wall, c_floor), light_of(path))
        for c_wall, c_floor in zip(CHECKER_WALL, CHECKER_FLOOR)
    ]
    for engine in (LLVM, SCALAR):
        image = image_of(path, engine)
        bad = checker_mismatches(image, path)
        first = tuple(int(v) for v in bad[0]) if len(bad) else None
        assert len(bad) == 0, (
            f"checker_boundaries ({engine}): {len(bad)} pixels off the formula, first "
            f"{first}: {image[first]} vs {expected[first]}"
        )
        # On a line either neighbouring cell is right: the pixel is one of the two shaded colours.
        nearest = np.minimum(*(np.abs(image - option).max(-1) for option in either))
        error, where = worst(nearest, 0.0, on_line)
        assert error <= 1e-5, f"checker_boundaries ({engine}): line pixel {where} is {image[where]}, neither colour"


def test_checker_check_fails_for_a_floor_rounded_wall(tmp_path):
    # The test can fail: the same wall with rounding "floor" differs wherever exactly one of y, z < 0.
    path = changed(
        tmp_path,
        "checker_boundaries",
        (r'(<string name="axes" value="yz"/>\s*<string name="rounding" value=)"trunc"', r'\1"floor"', 1),
    )
    assert len(checker_mismatches(image_of(path), HARD / "checker_boundaries.xml")) > 150


# -- phong_exponents: exponents 1e4 (a highlight of one pixel) and 1e-3 (a step at r.v = 0) --


def test_phong_exponents_1e4_is_kd_only_but_one_pixel_and_1e_3_adds_ks_wherever_r_v_is_positive():
    path = HARD / "phong_exponents.xml"
    light = light_of(path)
    origin, d = camera_rays(path)
    p = origin + plane_t(origin, d, 2, -10.0)[..., None] * d
    n = np.array([0.0, 0.0, 1.0])
    left = p[..., 0] < 0.37
    assert np.abs(p[..., 0] - 0.37).min() > 1e-3  # no pixel on the seam between the two walls
    kd = [0.4, 0.4, 0.4]
    kd_only = phong(p, n, d, kd, light)
    expected = np.where(
        left[..., None],
        phong(p, n, d, kd, light, ks=1.0, exponent=1e4),
        phong(p, n, d, kd, light, ks=0.5, exponent=1e-3),
    )
    l = normalize(light - p)
    r_dot_v = dot(2 * l[..., 2:3] * n - l, -d)
    assert np.abs(r_dot_v[~left]).min() > 1e-5  # no pixel where float32 could flip the sign of r.v
    image = image_of(path)
    extra = (image - kd_only).max(-1)
    # Exponent 1e4: only the pixel at the light's mirror point (16, 8) shows a highlight above 1e-3
    # (one pixel away the highlight is below 1e-6: measured 2.5e-7).
    lit = np.argwhere(left & (extra > 1e-3))
    assert [tuple(x) for x in lit] == [(CENTRE, 8)], f"exponent 1e4: highlight at pixels {lit.tolist()}"
    assert extra[CENTRE, 8] > 0.9, f"exponent 1e4: the mirror-point pixel gets only {extra[CENTRE, 8]:.4g} of ks"
    # Exponent 1e-3: ks (0.5) times r.v^0.001 (> 0.98 for r.v > 1e-7) wherever r.v > 0, else nothing.
    positive, negative = ~left & (r_dot_v > 0), ~left & (r_dot_v < 0)
    assert positive.sum() > 50 and negative.sum() > 50, (positive.sum(), negative.sum())
    assert extra[positive].min() > 0.5 * 0.98, f"exponent 1e-3: r.v > 0 but only {extra[positive].min():.4g} added"
    leak = np.abs(extra[negative]).max()
    assert leak < 1e-6, f"exponent 1e-3: r.v < 0 but {leak:.3g} added"
    # And every pixel is the formula: float32 rounding (1e-6) except at the 1e4 highlight, where a
    # rounding of r.v (~6e-8) is multiplied by 1e4: relative 5e-3 there (measured 1.6e-7 llvm,
    # 5.4e-4 scalar).
    error, where = worst(image, expected, ~_pixels((CENTRE, 8)))
    assert error <= 1e-5, f"phong_exponents: pixel {where} is {image[where]}, the formula gives {expected[where]}"
    rel = np.abs(image[CENTRE, 8] - expected[CENTRE, 8]).max() / expected[CENTRE, 8].max()
    assert rel <= HIGHLIGHT_REL_TOL, (
        f"phong_exponents: the highlight is {image[CENTRE, 8]}, the formula {expected[CENTRE, 8]}"
    )


# -- grazing_plane / grazing_sphere: rays at grazing angles --


def test_grazing_plane_is_the_formula_to_the_horizon():
    path = HARD / "grazing_plane.xml"
    origin, d = camera_rays(path)
    t = plane_t(origin, d, 1, 0.0)
    p = origin + np.where(np.isfinite(t), t, 0.0)[..., None] * d
    floor = np.isfinite(t) & (np.abs(p[..., 0]) <= 1000) & (np.abs(p[..., 2]) <= 1000)
    # Looking level from 1 above: the rows below the centre see the floor (row 17 at 45 units, at
    # 1.3 degrees), the centre row is parallel to it, the rows above see the sky (background 0).
    assert floor[CENTRE + 1 :].all() and not floor[: CENTRE + 1].any()
    kd = np.array([0.5, 0.4, 0.3])
    expected = np.where(floor[..., None], phong(p, np.array([0.0, 1.0, 0.0]), d, kd, light_of(path)), 0.0)
    image = image_of(path)
    assert (image >= 0).all() and (image <= (AMBIENT + 1) * kd + 1e-6).all(), "outside [0, 1.2 kd]"
    # float32: a hit point 45 units away at 1.3 degrees is ~1e-4 off along the floor, which moves
    # n.l toward a light 20 units away by ~1e-6 (measured 6e-6 max, llvm); no acne: no floor pixel
    # falls to the ambient 0.2 kd, and no speckle: every row is the formula's smooth curve.
    error, where = worst(image, expected)
    assert error <= 5e-5, (
        f"grazing_plane: pixel {where} is {image[where]}, the formula gives {expected[where]} (|diff| {error:.3g})"
    )
    steps = np.diff(image[CENTRE + 1 :, :, 0], axis=1)
    expected_steps = np.diff(expected[CENTRE + 1 :, :, 0], axis=1)
    assert (np.sign(steps) == np.sign(expected_steps))[np.abs(expected_steps) > 1e-4].all(), "speckle along a row"


GRAZING_SPHERE = (np.array([0.0, 0.0, -10.0]), 1.7378517000345544)


def test_grazing_sphere_tangent_rays_show_the_sphere_or_the_wall_never_anything_else():
    path = HARD / "grazing_sphere.xml"
    light = light_of(path)
    origin, d = camera_rays(path)
    centre, radius = GRAZING_SPHERE
    t_sphere, closest = sphere_t(origin, d, centre, radius)
    tangent = np.abs(closest - radius) < 1e-6 * radius
    assert {tuple(x) for x in np.argwhere(tangent)} == {(CENTRE, 8), (CENTRE, 24), (8, CENTRE), (24, CENTRE)}
    # The sphere where the ray meets it (at a tangent ray: the point of tangency), the wall behind
    # (z = -20) lit unless the shadow ray to the light crosses the sphere.
    t_tangent = -dot(origin - centre, d)  # the ray's closest approach
    t_on_sphere = np.where(tangent, t_tangent, t_sphere)
    p_sphere = origin + np.where(np.isfinite(t_on_sphere), t_on_sphere, 0.0)[..., None] * d
    n_sphere = normalize(p_sphere - centre)
    # (at the tangency n.d = 0 +- 1e-17: tilt the view by 1e-9 so the outward normal is the one used)
    view = normalize(d - 1e-9 * n_sphere)
    sphere = phong(p_sphere, n_sphere, view, [0.9, 0.2, 0.1], light, ks=1.0, exponent=30)
    p_wall = origin + plane_t(origin, d, 2, -20.0)[..., None] * d
    to_light = np.broadcast_to(light, p_wall.shape)
    open_ = segment_misses_sphere(p_wall, to_light, centre, radius, 1e-6)
    shut = ~segment_misses_sphere(p_wall, to_light, centre, radius, -1e-6)
    wall_lit = phong(p_wall, np.array([0.0, 0.0, 1.0]), d, [0.5, 0.5, 0.5], light)
    wall_dark = phong(p_wall, np.array([0.0, 0.0, 1.0]), d, [0.5, 0.5, 0.5], light, visible=0.0)
    wall = np.where(open_[..., None], wall_lit, wall_dark)
    assert (open_ | shut).all(), "a shadow ray grazes the sphere within 1e-6: the wall is ambiguous there"
    hit = np.isfinite(t_sphere) & ~tangent
    expected = np.where(hit[..., None], sphere, wall)
    maximum = np.where(hit[..., None], AMBIENT * 0.9 + 0.9 + 1.0, AMBIENT * 0.5 + 0.5)  # kd (1.2) + ks
    for engine in (LLVM, SCALAR):
        image = image_of(path, engine)
        assert (image >= 0).all() and (image[..., 0] <= maximum[..., 0] + 1e-6).all(), f"{engine}: out of range"
        # Away from the tangent rays: float32 rounding (measured 4e-6 near the silhouette).
        error, where = worst(image, expected, ~tangent)
        assert error <= 5e-5, (
            f"grazing_sphere ({engine}): pixel {where} is {image[where]}, the formula "
            f"gives {expected[where]} (|diff| {error:.3g})"
        )
        # A tangent ray may hit (then n is within ~1e-3 of the tangency's, a hit a rounding inside
        # it: n.l moves by ~1e-3) or miss (the wall). Nothing else: no NaN, no black, no speckle.
        for row, col in np.argwhere(tangent):
            value = image[row, col]
            choices = {"sphere": sphere[row, col], "wall": wall[row, col]}
            gaps = {what: float(np.abs(value - v).max()) for what, v in choices.items()}
            assert min(gaps.values()) <= 5e-3, (
                f"grazing_sphere ({engine}): tangent pixel {(int(row), int(col))} is {value}, off both: {gaps}"
            )


# -- cube_corner / cube_edge_on / cubes_touching: cubes of six rectangles, rays on their edges --


def box_faces(origin, d, lo, hi):
    """Where rays meet the closed box [lo, hi]: (t, hit mask, hit points, faces), faces a list of
    (outward normal, mask of pixels whose hit point lies on that face (edges: several faces))."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        ta, tb = (lo - origin) / d, (hi - origin) / d
    near, far = np.minimum(ta, tb), np.maximum(ta, tb)
    # A ray parallel to a slab (d = 0 there, 0 / 0 on its boundary) is in the closed slab for
    # all t or for none.
    inside = (lo <= origin) & (origin <= hi)
    near = np.where(d == 0, np.where(inside, -np.inf, np.inf), near)
    far = np.where(d == 0, np.where(inside, np.inf, -np.inf), far)
    t_in, t_out = near.max(axis=-1), far.min(axis=-1)
    hit = (t_in <= t_out) & (t_in > 0)
    p = origin + np.where(hit, t_in, 0.0)[..., None] * d
    faces = []
    for axis in range(3):
        for sign, bound in ((1.0, hi[axis]), (-1.0, lo[axis])):
            normal = np.zeros(3)
            normal[axis] = sign
            faces.append((normal, hit & (np.abs(p[..., axis] - bound) <= 1e-9)))
    return t_in, hit, p, faces


def cube_check(image, d, p, hit, faces, kd_at, light, misses=None):
    """The pixels hit by the box whose value is none of the faces their hit point lies on (a face
    seen head on or edge-on), nor, where ``misses`` is given, the image without the box there."""
    best = np.full(hit.shape, np.inf)
    for normal, on in faces:
        seen = on & (dot(d, normal) <= 0)  # faces that look at the camera, or lie along its ray
        value = phong(p, normal, d, kd_at(p), light)
        best = np.where(seen, np.minimum(best, np.abs(image - value).max(-1)), best)
    if misses is not None:
        best = np.where(misses[0], np.minimum(best, np.abs(image - misses[1]).max(-1)), best)
    return hit & (best > 1e-5)  # float32 shading of a flat face: ~1e-7


# A ray through the shared edge of two of Mitsuba's rectangles can miss both (each rectangle tests
# the ray in its own float32 frame, so the two edges do not meet exactly): with faces that end at
# the edges, llvm_ad_rgb rays entered the cube and showed its inside (cube_corner, cubes_touching).
# The scenes' faces reach 1e-5 past the edges; these tests keep that crack shut.
@pytest.mark.parametrize("engine", [LLVM, SCALAR, "reference"])
def test_cube_corner_edge_rays_see_one_of_the_faces_meeting_there(engine):
    path = HARD / "cube_corner.xml"
    origin, d = camera_rays(path)
    _, hit, p, faces = box_faces(origin, d, [-1, -1, -1], [1, 1, 1])
    edge = sum(on.astype(int) for _, on in faces) >= 2
    # the corner (1, 1, 1) at the centre pixel, the vertical edge x = z = 1 below it (rows 16-27)
    rows = np.flatnonzero(edge[:, CENTRE])
    assert edge.sum() == len(rows) >= 10 and (rows == CENTRE + np.arange(len(rows))).all(), pixels_of(edge)
    image = image_of(path, engine)
    kd = np.array([0.8, 0.6, 0.2])
    # Every face the camera sees (+x, +y, +z) faces the light (2, 6, 3) unshadowed: kd (0.2 + n.l),
    # never less than the ambient 0.2 kd; on the edge, either face's value.
    bad = cube_check(image, d, p, hit, faces, lambda q: kd, light_of(path))
    assert bad.sum() == 0, (
        f"cube_corner ({engine}): cube pixels {pixels_of(bad)} show none of the faces "
        f"there: {image[bad].round(4).tolist()} (ambient only, 0.2 kd = {AMBIENT * kd}: "
        f"a face from inside; 0.08: the floor inside the cube)"
    )


@pytest.mark.parametrize("engine", [LLVM, SCALAR, "reference"])
def test_cubes_touching_seam_shows_red_or_blue_never_the_inside(engine):
    path = HARD / "cubes_touching.xml"
    origin, d = camera_rays(path)
    _, hit, p, faces = box_faces(origin, d, [-2, -1, -1], [2, 1, 1])  # the two cubes' union
    seam = hit & (np.abs(p[..., 0]) <= 1e-9)
    assert seam[:, CENTRE].sum() == seam.sum() > 10, np.argwhere(seam).tolist()
    image = image_of(path, engine)
    red, blue = np.array([0.8, 0.2, 0.1]), np.array([0.1, 0.3, 0.8])

    # Each cube's front and top face the light (1, 6, 5) unshadowed; on the seam (x = 0) either cube.
    def cube(kd, side):  # kd on that cube's side of x = 0 (the seam on both), none elsewhere
        return lambda q: np.where(side(q[..., 0])[..., None], kd, np.inf)

    bad = cube_check(image, d, p, hit, faces, cube(red, lambda x: x <= 1e-9), light_of(path)) & cube_check(
        image, d, p, hit, faces, cube(blue, lambda x: x >= -1e-9), light_of(path)
    )
    assert bad.sum() == 0, (
        f"cubes_touching ({engine}): cube pixels {pixels_of(bad)} show neither cube's "
        f"face there: {image[bad].round(4).tolist()}"
    )


@pytest.mark.parametrize("engine", [LLVM, SCALAR, "reference"])
def test_cube_edge_on_silhouette_rays_see_the_front_face_or_past_it(engine, tmp_path):
    path = HARD / "cube_edge_on.xml"
    origin, d = camera_rays(path)
    _, hit, p, faces = box_faces(origin, d, [-1, -1, -1], [1, 1, 1])
    # The camera lies in the planes of the top (y = 1) and right (x = 1) faces: the centre row and
    # column meet the front face exactly on its edge, along an edge-on face: the silhouette.
    silhouette = np.zeros(hit.shape, dtype=bool)
    for normal, on in faces:
        silhouette |= on & (np.abs(dot(d, normal)) < 1e-12)
    assert silhouette.sum() == 33 and silhouette[CENTRE:, CENTRE].all() and silhouette[CENTRE, : CENTRE + 1].all()
    image = image_of(path, engine)
    # What a silhouette ray sees when it misses: the same scene with the cube 1e-4 smaller.
    shrunk = image_of(changed(tmp_path, "cube_edge_on", (r'<scale value="1"/>', '<scale value="0.9999"/>', 6)), engine)
    kd = np.array([0.2, 0.7, 0.3])
    # The front face faces the light (-3, 4, 5) unshadowed: kd (0.2 + n.l).
    bad = cube_check(image, d, p, hit, faces, lambda q: kd, light_of(path), misses=(silhouette, shrunk))
    assert bad.sum() == 0, (
        f"cube_edge_on ({engine}): pixels {pixels_of(bad)} show neither the front face "
        f"nor what is behind it: {image[bad].round(4).tolist()}"
    )
    # Off the cube and its silhouette, the 1e-4 smaller cube changes nothing but the pixels whose
    # shadow ray passes within 1e-4 of the cube's edges (the floor point at pixel (25, 28) sends
    # its shadow ray exactly through the edge x = y = 1: lit or shadowed is a coin toss there).
    floor_t = plane_t(origin, d, 1, -1.0)
    wall_t = plane_t(origin, d, 2, -8.0)
    t_first = np.where(np.isfinite(floor_t) & (floor_t > 0) & ~(wall_t < floor_t), floor_t, wall_t)
    ground = origin + t_first[..., None] * d
    to_light = light_of(path) - ground
    _, grazes, _, _ = box_faces(ground, to_light, [-1 - 1e-4] * 3, [1 + 1e-4] * 3)
    _, blocked, _, _ = box_faces(ground, to_light, [-1 + 1e-4] * 3, [1 - 1e-4] * 3)
    on_shadow_edge = grazes & ~blocked
    assert on_shadow_edge.sum() <= 3, pixels_of(on_shadow_edge)
    error, where = worst(image, shrunk, ~hit & ~on_shadow_edge)
    assert error <= 1e-4, f"cube_edge_on ({engine}): the 1e-4 smaller cube changes pixel {where} by {error:.3g}"


# -- tiny_sphere / squashed_rect: objects thinner than a pixel's footprint --


def differing_pixels(path, without, engine) -> set[tuple[int, int]]:
    return set(pixels_of(np.abs(image_of(path, engine) - image_of(without, engine)).max(-1) > 0))


TINY = (shape_block("a tiny opaque sphere"), "", 1), (shape_block("a tiny glass sphere"), "", 1)


@pytest.mark.parametrize("engine", [LLVM, SCALAR, "reference"])
def test_tiny_spheres_change_at_most_the_centre_pixel(engine, tmp_path):
    without = changed(tmp_path, "tiny_sphere", *TINY)
    changed_pixels = differing_pixels(HARD / "tiny_sphere.xml", without, engine)
    # (All three engines see them there; what the centre shows depends on where on a 1e-6 sphere a
    # float32 ray lands, see AMBIGUOUS.)
    assert changed_pixels <= {(CENTRE, CENTRE)}, f"tiny_sphere ({engine}): radius-1e-6 spheres change {changed_pixels}"


def test_tiny_sphere_check_fails_for_a_sphere_wider_than_a_pixel(tmp_path):
    # The test can fail: radius 0.3 at distance 10 covers a few pixels (a pixel is 0.22 wide there).
    path = changed(tmp_path, "tiny_sphere", (r'(z="-10"/>\s*<float name="radius" value=)"1e-6"', r'\1"0.3"', 1))
    without = changed(tmp_path, "tiny_sphere", *TINY, out="without.xml")
    assert len(differing_pixels(path, without, LLVM)) > 1


def test_squashed_rects_are_seen_only_along_the_centre_row_and_column(tmp_path):
    path = HARD / "squashed_rect.xml"
    light = light_of(path)
    origin, d = camera_rays(path)
    lines = _pixels((CENTRE, slice(None)), (slice(None), CENTRE))
    without = changed(
        tmp_path,
        "squashed_rect",
        (shape_block("a vertical sliver"), "", 1),
        (shape_block("a horizontal mirror sliver"), "", 1),
    )
    # The vertical sliver (x in +-1e-6, |y| <= 3, z = -8) in the centre column, the horizontal
    # mirror one (|x| <= 3, y in +-1e-6, z = -9) in the centre row behind it: their own Phong terms
    # (normal +z, unshadowed; the mirror branch goes back out of the scene: background 0).
    p8 = origin + plane_t(origin, d, 2, -8.0)[..., None] * d
    p9 = origin + plane_t(origin, d, 2, -9.0)[..., None] * d
    on_vertical = (np.abs(p8[..., 0]) <= 1e-6) & (np.abs(p8[..., 1]) <= 3)
    on_horizontal = (np.abs(p9[..., 1]) <= 1e-6) & (np.abs(p9[..., 0]) <= 3) & ~on_vertical
    assert on_vertical[:, CENTRE].all() and on_horizontal[CENTRE].sum() >= 28, on_horizontal[CENTRE].sum()
    assert not ((on_vertical | on_horizontal) & ~lines).any()
    n = np.array([0.0, 0.0, 1.0])
    expected = np.where(
        on_vertical[..., None],
        phong(p8, n, d, [0.9, 0.1, 0.1], light, ks=1.0, exponent=20),
        phong(p9, n, d, [0.1, 0.1, 0.9], light, ks=1.0, exponent=20),
    )
    for engine in (LLVM, SCALAR, "reference"):
        changed_pixels = differing_pixels(path, without, engine)
        off_lines = sorted(changed_pixels - set(pixels_of(lines)))
        assert not off_lines, f"squashed_rect ({engine}): pixels off the centre row and column change: {off_lines}"
        # ... and there they show the slivers, shaded with their normal (from a 1e-6 scale: float32).
        image = image_of(path, engine)
        error, where = worst(image, expected, on_vertical | on_horizontal)
        assert error <= 1e-5, (
            f"squashed_rect ({engine}): sliver pixel {where} is {image[where]}, the "
            f"formula gives {expected[where]} (|diff| {error:.3g})"
        )
