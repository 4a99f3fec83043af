"""The hard cases of Mitsuba's side (scenes/mitsuba/hard/*.xml): what whitted renders of any Mitsuba
scene -- area lights, environment maps, microfacets, mask, many lights -- checked where it is hardest.

- Every case: finite in llvm_ad_rgb (33 x 33) and scalar_rgb (8 x 8: it is slow); the two variants
  agree, within 1e-4 for the deterministic cases (delta lights, delta lobes, a stratified sampler
  without jitter: each pixel is one fixed ray), in expectation for the sampled ones (the mean of
  a few scalar renders against that of many llvm ones, within SIGMAS standard errors).
- One test per case for its property, stated in the scene's header comment: against an analytic
  value (Lambert's polygon irradiance for the lamp touching the floor; a numpy trace of the Fresnel
  paths for the lamp through glass and mirror), against Mitsuba's own ``direct`` with bsdf_samples 0
  in expectation (sun at the horizon, roughness near 0 and 1), or against renders of the scene
  changed in tmp_path (the mask's 0.7, the lights split in halves).
- The reference tracer models none of these (units "mitsuba", area lights, environment maps,
  microfacets, mask, conductors other than a perfect mirror): it refuses each file in one line
  naming the file and the element, and still refuses, naming what it does not model, a copy in the
  brief's units with a deterministic sampler.

"In expectation" comparisons: M independent renders (seeds 0 .. M-1) per estimator give a mean and
its standard error per pixel and channel; two estimates agree when they differ by at most SIGMAS
combined standard errors. With M = 64 the standardised difference is Student-t with ~63 degrees of
freedom: P(|t| > 5.5) ~ 1e-6, ~3300 comparisons an image, so a false alarm is ~0.3 % a scene (the
seeds are fixed: a given build passes or fails the same way every time).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ElementTree
from pathlib import Path

from whitted.errors import WhittedError
from whitted.render import render_file

import numpy as np
import pytest

from conftest import ROOT, edited_copy

HARD = ROOT / "scenes" / "mitsuba" / "hard"
HARD_FILES = sorted(HARD.glob("*.xml"))
DETERMINISTIC = ("lamp_through_glass_and_mirror", "light_inside_mask", "two_hundred_lights")
SAMPLED = ("area_light_touching", "envmap_sun_at_horizon", "roughness_near_0", "roughness_near_1")
LLVM, SCALAR = "llvm_ad_rgb", "scalar_rgb"
SIZE, SMALL = 33, 8  # the scenes' default size; scalar_rgb's (even: no camera ray on a centre line)
M = 64  # renders per estimate
SIGMAS = 5.5
VARIANT_TOL = 1e-4  # deterministic scalar vs llvm, as scenes/hard (test_hard_cases.py)
FLOAT_REL = 1e-5  # "to float precision": float32 sums and products, relative


# ---- Rendering --------------------------------------------------------------------------------


def register(variant: str) -> None:
    import whitted

    whitted.register(variant)


def scene_of(path, variant: str = LLVM, **overrides):
    from whitted import load_file

    register(variant)
    return load_file(path, **{key: str(value) for key, value in overrides.items()})


def direct():
    """Mitsuba's direct with emitter sampling only, one emitter sample (whitted's default)."""
    import mitsuba as mi

    return mi.load_dict({"type": "direct", "bsdf_samples": 0, "emitter_samples": 1}, parallel=False)


_RENDERS: dict = {}


def renders(
    path,
    *,
    variant: str = LLVM,
    integrator: str = "whitted",
    count: int = M,
    spp: int | None = None,
    first_seed: int = 0,
    **overrides,
) -> np.ndarray:
    """(count, H, W, 3) float64: ``count`` renders with seeds first_seed, first_seed + 1, ...
    (cached per session)."""
    import mitsuba as mi

    key = (str(path), variant, integrator, count, spp, first_seed, tuple(sorted(overrides.items())))
    if key not in _RENDERS:
        scene = scene_of(path, variant, **overrides)
        chosen = direct() if integrator == "direct" else None
        images = [
            np.array(mi.render(scene, integrator=chosen, seed=seed, spp=spp or 0), dtype=np.float64)[..., :3]
            for seed in range(first_seed, first_seed + count)
        ]
        _RENDERS[key] = np.stack(images)
        if variant != LLVM:
            register(LLVM)
    return _RENDERS[key]


def image_of(path, variant: str = LLVM, **overrides) -> np.ndarray:
    return renders(path, variant=variant, count=1, **overrides)[0]


def estimate(images: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(mean, standard error of the mean) per pixel and channel of independent renders."""
    return images.mean(axis=0), images.std(axis=0, ddof=1) / math.sqrt(len(images))


def disagreement(a: tuple, b: tuple, mask=None) -> tuple[float, tuple, int]:
    """(the largest |a - b| / combined standard error, its pixel, how many values exceed SIGMAS)
    over ``mask``; where both errors are 0 the difference must be 0 to FLOAT_REL."""
    (ma, ea), (mb, eb) = a, b
    error = np.hypot(ea, eb)
    slack = FLOAT_REL * np.maximum(1.0, np.maximum(np.abs(ma), np.abs(mb)))
    z = np.abs(ma - mb) / (error + slack / SIGMAS)
    if mask is not None:
        z = np.where(mask[..., None], z, 0.0)
    where = np.unravel_index(np.argmax(z), z.shape)
    return float(z[where]), tuple(int(i) for i in where[:2]), int((z > SIGMAS).sum())


def changed(tmp_path: Path, name: str, *edits, out: str | None = None) -> Path:
    """`edited_copy` of this folder's scene ``name``."""
    return edited_copy(HARD / f"{name}.xml", tmp_path, *edits, out=out)


def pixel_rays(path, size: int = SIZE, grid: int = 1):
    """(origins, unit directions), each (size, size, grid, grid, 3) float64, of Mitsuba's own camera
    rays through a grid x grid of points in each pixel (cell midpoints; grid 1: the centre). The
    perspective camera starts each ray on its near plane, so the origins differ a little."""
    import mitsuba as mi

    sensor = scene_of(path, width=size, height=size).sensors()[0]
    cells = (np.arange(size * grid) + 0.5) / (size * grid)
    y, x = np.meshgrid(cells, cells, indexing="ij")
    ray, _ = sensor.sample_ray(
        0.0, 0.5, mi.Point2f(x.ravel().astype(np.float32), y.ravel().astype(np.float32)), mi.Point2f(0.5)
    )

    def pixels(v):
        return np.array(v, dtype=np.float64).T.reshape(size, grid, size, grid, 3).transpose(0, 2, 1, 3, 4)

    return pixels(ray.o), pixels(ray.d)


def first_hits(path, size: int = SIZE) -> np.ndarray:
    """The id of the shape each pixel's centre ray meets first ("" where it meets none)."""
    import mitsuba as mi

    scene = scene_of(path, width=size, height=size)
    origin, d = (v[:, :, 0, 0].reshape(-1, 3).astype(np.float32) for v in pixel_rays(path, size))
    ray = mi.Ray3f(mi.Point3f(origin[:, 0], origin[:, 1], origin[:, 2]), mi.Vector3f(d[:, 0], d[:, 1], d[:, 2]))
    si = scene.ray_intersect(ray)
    ids = np.full(len(d), "", dtype=object)
    for shape in scene.shapes():
        ids[np.array(si.is_valid() & (si.shape == mi.ShapePtr(shape)), dtype=bool)] = shape.id()
    return ids.reshape(size, size)


# ---- 1. Every case: finite, and the two variants agree --------------------------------------


def test_every_scene_is_a_case_with_its_header_in_mitsubas_units():
    assert {p.stem for p in HARD_FILES} == set(DETERMINISTIC) | set(SAMPLED)
    for path in HARD_FILES:
        text = path.read_text()
        assert "<!-- whitted-mitsuba hard case:" in text.splitlines()[1], f"{path.name}: header comment"
        units = ElementTree.parse(path).getroot().find("integrator/string[@name='units']")
        assert units is not None and units.get("value") == "mitsuba", f"{path.name}: units"


@pytest.mark.parametrize("path", HARD_FILES, ids=lambda p: p.stem)
def test_hard_case_renders_finite_in_llvm(path):
    image = image_of(path)
    assert image.shape == (SIZE, SIZE, 3)
    bad = ~np.isfinite(image).all(axis=-1)
    assert not bad.any(), f"{path.stem}: NaN/Inf at {np.argwhere(bad).tolist()}"
    assert (image >= 0).all(), f"{path.stem}: negative radiance {image.min()}"


@pytest.mark.parametrize("path", HARD_FILES, ids=lambda p: p.stem)
def test_hard_case_renders_finite_in_scalar(path):
    image = image_of(path, SCALAR, width=SMALL, height=SMALL)
    assert image.shape == (SMALL, SMALL, 3)
    assert np.isfinite(image).all() and (image >= 0).all(), f"{path.stem}: {image.min()} .. {image.max()}"


@pytest.mark.parametrize("name", DETERMINISTIC)
def test_deterministic_case_scalar_equals_llvm(name):
    path = HARD / f"{name}.xml"
    fast = image_of(path, LLVM, width=SMALL, height=SMALL)
    slow = image_of(path, SCALAR, width=SMALL, height=SMALL)
    error = np.abs(fast - slow).max()
    assert error <= VARIANT_TOL, f"{name}: |scalar - llvm| = {error:.3g}"
    assert fast.max() > 0.1  # the images show something


# scalar_rgb runs the integrator's Python per sample: SCALAR_RENDERS renders of SCALAR_SPP (other
# seeds than llvm's), against 4 M llvm renders of the same size and spp, whose spread is one
# render's standard error in either variant. (Their samples are heavy-tailed -- the sun and its
# highlight, the contact -- so a single scalar render was once 4.9 standard errors out, and 64
# renders estimate the spread poorly: hence several scalar renders and 256 llvm ones.)
SCALAR_SPP, SCALAR_RENDERS = 64, 4


@pytest.mark.parametrize("name", SAMPLED)
def test_sampled_case_scalar_equals_llvm_in_expectation(name):
    path = HARD / f"{name}.xml"
    fast = renders(path, spp=SCALAR_SPP, count=4 * M, width=SMALL, height=SMALL)
    slow = renders(
        path, variant=SCALAR, count=SCALAR_RENDERS, spp=SCALAR_SPP, first_seed=1000, width=SMALL, height=SMALL
    ).mean(axis=0)
    mean, error = estimate(fast)
    spread = fast.std(axis=0, ddof=1) / math.sqrt(SCALAR_RENDERS)
    z, where, over = disagreement((mean, error), (slow, spread))
    assert over == 0, f"{name}: scalar differs from llvm by {z:.2f} standard errors at {where}"


# ---- 2. area_light_touching: bounded by albedo x L near the contact, converging ---------------

ALBEDO = np.array([0.8, 0.5, 0.3])
ROOF = np.array([[0.0, 0.0, -3.0], [0.0, 0.0, 3.0], [-math.sqrt(3), 1.0, 3.0], [-math.sqrt(3), 1.0, -3.0]])
ROOF_NORMAL = np.array([-0.5, -math.sqrt(3) / 2, 0.0])  # toward the wedge


def polygon_irradiance(points: np.ndarray, normal: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Lambert's formula: the irradiance at ``points`` (..., 3) with ``normal`` from a polygon of
    radiance 1 (wholly visible, in front of the points): (1/2) |sum_i theta_i n . unit(r_i x r_i+1)|."""
    total = np.zeros(points.shape[:-1])
    r = polygon[None, :, :] - points.reshape(-1, 1, 3)
    r = r / np.linalg.norm(r, axis=-1, keepdims=True)
    for i in range(len(polygon)):
        a, b = r[:, i], r[:, (i + 1) % len(polygon)]
        cross = np.cross(a, b)
        theta = np.arccos(np.clip(np.sum(a * b, axis=-1), -1.0, 1.0))
        total += (theta * (cross @ normal) / np.linalg.norm(cross, axis=-1)).reshape(total.shape)
    return 0.5 * np.abs(total)


def test_polygon_irradiance_is_lamberts():
    # A point under a huge square of radiance 1 receives pi; at the apex of the 150-degree wedge,
    # pi (1 - cos 150) / 2 (the roof as a half-plane).
    square = np.array([[-1e4, 1.0, -1e4], [1e4, 1.0, -1e4], [1e4, 1.0, 1e4], [-1e4, 1.0, 1e4]])
    up = np.array([0.0, 1.0, 0.0])
    assert abs(polygon_irradiance(np.zeros((1, 3)), up, square)[0] - math.pi) < 1e-3
    apex = polygon_irradiance(np.array([[-1e-6, 0.0, 0.0]]), up, ROOF * 1e3)[0]
    assert abs(apex - math.pi * (1 + math.sqrt(3) / 2) / 2) < 1e-4


GRID = 8  # points a pixel side for the expected image (box filter: the pixel's mean)


def area_light_expected(path) -> tuple[np.ndarray, np.ndarray, float]:
    """(expected image (SIZE, SIZE, 3), pixels wholly on the floor, the quadrature's error there):
    each pixel the mean over GRID x GRID points of L = 1 where the camera sees the roof and
    albedo E / pi where it sees the floor (E: the roof's polygon irradiance; nothing occludes it)."""

    def image(grid):
        origin, d = pixel_rays(path, SIZE, grid)
        with np.errstate(divide="ignore", invalid="ignore"):
            t_floor = np.where(d[..., 1] < 0, -origin[..., 1] / d[..., 1], np.inf)
            t_roof = np.where(d @ ROOF_NORMAL < 0, -(origin @ ROOF_NORMAL) / (d @ ROOF_NORMAL), np.inf)
        at_roof = origin + np.where(np.isfinite(t_roof), t_roof, 0.0)[..., None] * d
        roof = (
            np.isfinite(t_roof)
            & (at_roof[..., 0] >= -math.sqrt(3))
            & (at_roof[..., 0] <= 0)
            & (np.abs(at_roof[..., 2]) <= 3)
        )
        at_floor = origin + np.where(np.isfinite(t_floor), t_floor, 0.0)[..., None] * d
        floor = (
            np.isfinite(t_floor)
            & ~(roof & (t_roof < t_floor))
            & (np.abs(at_floor[..., 0]) <= 4)
            & (np.abs(at_floor[..., 2]) <= 4)
        )
        roof &= ~floor
        assert not (floor & (at_floor[..., 0] > 0)).any()  # the floor past the hinge is hidden
        received = np.where(floor, polygon_irradiance(at_floor, np.array([0.0, 1.0, 0.0]), ROOF), 0.0)
        value = roof.mean(axis=(2, 3))[..., None] + (received / math.pi).mean(axis=(2, 3))[..., None] * ALBEDO
        return value, floor.all(axis=(2, 3))

    fine, floor = image(GRID)
    coarse, _ = image(GRID // 2)
    return fine, floor, float(np.abs(fine - coarse)[floor].max())


AREA = HARD / "area_light_touching.xml"
LOW_SPP, HIGH_SPP = 16, 256  # per render, M renders each: 1024 and 16384 samples a pixel


def test_area_light_touching_scene_is_the_geometry_modelled_here():
    scene = scene_of(AREA)
    roof = next(shape for shape in scene.shapes() if shape.id() == "roof")
    box = roof.bbox()
    assert np.allclose([list(box.min), list(box.max)], [ROOF.min(axis=0), ROOF.max(axis=0)], atol=1e-5)
    assert roof.emitter() is not None


def test_area_light_touching_floor_converges_to_lamberts_irradiance():
    expected, floor, quadrature = area_light_expected(AREA)
    assert floor.sum() > 400 and quadrature < 1e-4  # measured: 495 pixels, 2.1e-5
    errors = {}
    for spp in (LOW_SPP, HIGH_SPP):
        mean, error = estimate(renders(AREA, spp=spp))
        z, where, over = disagreement((mean, error), (expected, np.full_like(expected, quadrature / SIGMAS)), floor)
        assert over == 0, f"{spp} spp: the floor differs from Lambert's irradiance by {z:.2f} SE at {where}"
        errors[spp] = error[floor].mean()
    # Converging: 16 x the samples, a quarter of the error (measured 0.249: the pixels next to the
    # contact, whose per-sample weight cos cos / d^2 is largest, converge no slower on average).
    ratio = errors[HIGH_SPP] / errors[LOW_SPP]
    assert 0.2 < ratio < 0.3, f"the standard error shrank by {ratio:.3f} for 16 x the samples"


def test_area_light_touching_receiver_stays_below_albedo_times_radiance():
    expected, floor, _ = area_light_expected(AREA)
    # The expectation: at most albedo x L, and nearly that next to the contact (the row of pixels
    # below it sees the roof over most of its hemisphere: 0.887 albedo x L).
    assert (expected[floor] <= ALBEDO + 1e-12).all()
    nearest = floor.any(axis=1).argmax()  # the first row wholly on the floor
    assert (expected[nearest] / ALBEDO > 0.85).all(), expected[nearest] / ALBEDO
    # The renders: at most albedo x L within SIGMAS standard errors. (A pixel's estimate does exceed
    # it: area sampling's weight grows as 1 / d^2 toward the contact: measured 1.39 albedo x L at
    # 1024 samples in the row next to it, 0.95 at 16384. In the contact row itself, half roof half
    # floor, one render of 256 samples reached 104 L; its mean over 64 such renders is 0.840, the
    # expected 0.836.)
    mean, error = estimate(renders(AREA, spp=HIGH_SPP))
    over = floor[..., None] & (mean > ALBEDO + SIGMAS * error)
    assert not over.any(), f"floor pixels above albedo x L: {np.argwhere(over)[:5].tolist()}"


# ---- 3. lamp_through_glass_and_mirror: L times the Fresnel weights ---------------------------

LAMP = HARD / "lamp_through_glass_and_mirror.xml"
LAMP_L = np.array([3.0, 2.0, 1.0])
CONDUCTOR_ETA = np.array([0.143, 0.374, 1.442]) + 1j * np.array([3.983, 2.385, 1.603])
GLASS_ETA = 1.5
LAMP_Y, MIRROR_Y, SLAB_Y = 2.0, -1.0, (1.0, 1.2)
EXTENT = 1000.0


def fresnel_dielectric(cos_i: float, eta: float) -> tuple[float, float]:
    """(unpolarised reflectance, cos of the refracted angle) from the side where the relative
    index is ``eta``; (1, 0) past the critical angle."""
    sin_t2 = (1 - cos_i**2) / eta**2
    if sin_t2 >= 1:
        return 1.0, 0.0
    cos_t = math.sqrt(1 - sin_t2)
    rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
    rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
    return (rs**2 + rp**2) / 2, cos_t


def fresnel_conductor(cos_i: float, eta: np.ndarray) -> np.ndarray:
    """Unpolarised reflectance of a conductor of complex index ``eta`` from air."""
    sin2 = 1 - cos_i**2
    root = np.sqrt(eta**2 - sin2)
    rs = (cos_i - root) / (cos_i + root)
    rp = (eta**2 * cos_i - root) / (eta**2 * cos_i + root)
    return (np.abs(rs) ** 2 + np.abs(rp) ** 2) / 2


def lamp_radiance(o: np.ndarray, d: np.ndarray, depth: int, max_depth: int) -> np.ndarray:
    """What whitted (Mitsuba's units) sees along o + t d, hit number ``depth``: every surface is a
    plane y = const, so this is a walk between layers: the lamp (emits L downward, reflects
    nothing), the mirror (R), the slab's two faces (F and, in Radiance mode, (1 - F) / eta^2 in,
    (1 - F) eta^2 out). Branches spawn while depth < max_depth, as in the integrator."""
    planes = [(LAMP_Y, "lamp"), (MIRROR_Y, "mirror"), (SLAB_Y[0], "slab"), (SLAB_Y[1], "slab")]
    best = None
    for y, kind in planes:
        if d[1] == 0:
            continue
        t = (y - o[1]) / d[1]
        p = o + t * d
        inside = abs(p[0]) <= EXTENT and abs(p[2]) <= EXTENT and (kind != "slab" or p[0] >= 0)
        if t > 1e-9 and inside and (best is None or t < best[0]):
            best = (t, kind, p, y)
    if best is None:
        return np.zeros(3)
    _, kind, p, y = best
    if kind == "lamp":
        return LAMP_L if d[1] > 0 else np.zeros(3)
    if depth >= max_depth:
        return np.zeros(3)
    mirrored = d * np.array([1.0, -1.0, 1.0])
    if kind == "mirror":
        return fresnel_conductor(abs(d[1]), CONDUCTOR_ETA) * lamp_radiance(p, mirrored, depth + 1, max_depth)
    inside_slab = (y == SLAB_Y[0]) == (d[1] < 0)  # travelling inside toward this face
    eta = 1 / GLASS_ETA if inside_slab else GLASS_ETA
    reflectance, cos_t = fresnel_dielectric(abs(d[1]), eta)
    result = reflectance * lamp_radiance(p, mirrored, depth + 1, max_depth)
    if reflectance < 1:
        across = np.array([d[0], 0.0, d[2]]) / eta  # the tangential part scales by 1 / eta
        bent = across + np.array([0.0, math.copysign(cos_t, d[1]), 0.0])
        result = result + (1 - reflectance) / eta**2 * lamp_radiance(p, bent, depth + 1, max_depth)
    return result


def lamp_expected(size: int = SIZE, max_depth: int = 6) -> np.ndarray:
    origins, directions = pixel_rays(LAMP, size)
    return np.array(
        [
            [lamp_radiance(origins[r, c, 0, 0], directions[r, c, 0, 0], 1, max_depth) for c in range(size)]
            for r in range(size)
        ]
    )


# The centre row's rays are horizontal (they leave the scene, or graze the planes at infinity);
# the centre column's lie in the plane x = 0 of the slab's edge.
LAMP_DEGENERATE = np.zeros((SIZE, SIZE), dtype=bool)
LAMP_DEGENERATE[SIZE // 2, :] = LAMP_DEGENERATE[:, SIZE // 2] = True


def lamp_tolerance(cos: np.ndarray) -> np.ndarray:
    """Relative tolerance of a pixel whose ray meets the planes at cos ``cos`` to the vertical.

    A ray leaving the slab at cos c left the inside at cos_t near the critical angle, where
    cos c = sqrt(1 - eta^2 sin^2 t) turns a float32 rounding of the refracted direction (~6e-8)
    into a relative error of ~6e-8 / c^2 of c, and (1 - F) ~ c follows: measured 1.2e-7 / c^2
    (9.5e-5 on the rows next to the horizon, c = 0.035; 1e-7 head on). 1e-6 + 3e-7 / c^2."""
    return 1e-6 + 3e-7 / np.maximum(cos, 1e-6) ** 2  # (the horizontal centre row: excluded)


def test_lamp_in_glass_and_mirror_is_L_times_the_fresnel_weights():
    image, expected = image_of(LAMP), lamp_expected()
    _, cos = slab_pixels()
    check = ~LAMP_DEGENERATE
    error = np.abs(image - expected) / expected.clip(min=1e-30) / lamp_tolerance(cos)[..., None]
    where = np.unravel_index(np.argmax(np.where(check[..., None], error, 0)), error.shape)[:2]
    assert error[check].max() <= 1, (
        f"pixel {where}: {image[where]} rendered, {expected[where]} by "
        f"the Fresnel paths ({error[where].max():.2f} x the tolerance)"
    )
    # Each quadrant is what the header says: L directly; R L in the mirror (measured 0.37 .. 0.99 L);
    # through the slab 0.06 .. 0.90 L (the rows toward the horizon graze it); the mirror's image
    # through the slab darker still.
    h = SIZE // 2
    quadrant = {
        "upper left": image[:h, :h],
        "upper right": image[:h, h + 1 :],
        "lower left": image[h + 1 :, :h],
        "lower right": image[h + 1 :, h + 1 :],
    }
    assert np.array_equal(quadrant["upper left"], np.broadcast_to(LAMP_L, quadrant["upper left"].shape))
    for name, (low, high) in (("lower left", (0.3, 1.0)), ("upper right", (0.05, 0.93)), ("lower right", (0.05, 0.9))):
        ratio = quadrant[name] / LAMP_L
        assert low < ratio.min() and ratio.max() < high, (name, ratio.min(), ratio.max())


def slab_pixels():
    """(pixels of the upper-right quadrant: the lamp through the slab, cos of their rays to the vertical)."""
    _, directions = pixel_rays(LAMP)
    mask = np.zeros((SIZE, SIZE), dtype=bool)
    mask[: SIZE // 2, SIZE // 2 + 1 :] = True
    return mask, np.abs(directions[:, :, 0, 0, 1])


def test_lamp_through_the_slab_is_L_one_minus_F_squared_and_its_echoes():
    # The derivation, on the render: a ray from below meets the slab at cos c; both faces have the
    # same F (the inside angle is the refracted one, and Fresnel is the same both ways). Radiance
    # mode weighs the way in (1 - F) / eta^2 and the way out (1 - F) eta^2: the straight path is
    # (1 - F)^2 L, 3 hits. Paths to the lamp have an odd number of hits: at 5, two inner
    # reflections (F^2) or the outer reflection down to the mirror and back up (F R). So
    # max_depth 3 renders (1 - F)^2 L and max_depth 5 (and 6) (1 - F)^2 (1 + F^2 + F R) L.
    mask, cos = slab_pixels()
    f = np.array([[fresnel_dielectric(c, GLASS_ETA)[0] for c in row] for row in cos])[..., None]
    r = np.array([[fresnel_conductor(c, CONDUCTOR_ETA) for c in row] for row in cos])
    for depth, expected in (
        (3, (1 - f) ** 2 * LAMP_L),
        (5, (1 - f) ** 2 * (1 + f * f + f * r) * LAMP_L),
        (6, (1 - f) ** 2 * (1 + f * f + f * r) * LAMP_L),
    ):
        image = image_of(LAMP, max_depth=depth)
        error = (np.abs(image[mask] - expected[mask]) / expected[mask] / lamp_tolerance(cos)[mask][..., None]).max()
        assert error <= 1, f"max_depth {depth}: the slab's pixels differ by {error:.2f} x the tolerance"


def test_lamp_check_fails_without_the_slabs_echoes():
    # The test can fail: the Fresnel paths of at most 4 hits (no echo) against the max_depth 6
    # image differ in the slab's pixels by F^2 + F R (> 4e-3 at least) >> FLOAT_REL.
    image, expected = image_of(LAMP), lamp_expected(max_depth=4)
    mask, cos = slab_pixels()
    assert (np.abs(image[mask] - expected[mask]) / expected[mask] / lamp_tolerance(cos)[mask][..., None]).min() > 10


# ---- 4. envmap_sun_at_horizon, roughness_near_0 / _1: whitted = direct in expectation -------

DIRECT_SPP = 64  # per render: 4096 samples a pixel for each integrator


@pytest.mark.parametrize("name", ["envmap_sun_at_horizon", "roughness_near_0", "roughness_near_1"])
def test_sampled_case_equals_direct_in_expectation(name):
    path = HARD / f"{name}.xml"
    ours = estimate(renders(path, spp=DIRECT_SPP))
    theirs = estimate(renders(path, integrator="direct", spp=DIRECT_SPP))
    z, where, over = disagreement(ours, theirs)
    assert over == 0, (
        f"{name}: whitted and direct differ by {z:.2f} standard errors at {where} "
        f"({ours[0][where]} +- {ours[1][where]} vs {theirs[0][where]} +- {theirs[1][where]})"
    )
    # The comparison has power: most pixels' standard errors are a few % of their values at most.
    relative = ours[1] / np.maximum(ours[0], 1e-6)
    assert np.median(relative) < 0.05, f"{name}: median relative standard error {np.median(relative):.3f}"


def test_sun_at_horizon_every_sample_is_finite_where_the_light_grazes():
    # The floor receives the sun's upper half at n.l -> 0+ and samples its lower half at n.l < 0:
    # a NaN or Inf in any one of the 4096 samples of a pixel (64 renders of 64) would show in that
    # render's pixel. And the floor up to the horizon is lit (the sky, the sun's sliver).
    path = HARD / "envmap_sun_at_horizon.xml"
    images = renders(path, spp=DIRECT_SPP)
    assert np.isfinite(images).all() and (images >= 0).all()
    seen = first_hits(path)
    floor_rows = np.flatnonzero((seen == "floor").all(axis=1))
    assert len(floor_rows) > 5
    far = images.mean(axis=0)[floor_rows[0]]  # the floor row nearest the horizon
    assert (far > 0.05).all(), far.min()


def test_sampled_case_check_fails_against_a_changed_scene(tmp_path):
    # The test can fail: the same comparison between whitted and direct on the scene with the
    # floor's diffuse albedo 0.5 changed to 0.4 finds the difference (up to 20 % of the floor's light).
    path = HARD / "roughness_near_1.xml"
    darker = changed(tmp_path, "roughness_near_1", (r'value="0\.5, 0\.5, 0\.5"', 'value="0.4, 0.4, 0.4"', 1))
    _, _, over = disagreement(
        estimate(renders(path, spp=DIRECT_SPP)), estimate(renders(darker, integrator="direct", spp=DIRECT_SPP))
    )
    assert over > 50, f"only {over} values differ by more than {SIGMAS} standard errors"


# ---- 5. light_inside_mask: lit through the mask by 1 - opacity -------------------------------

MASK_SCENE = HARD / "light_inside_mask.xml"
NO_LANTERN = (r"\s*<!-- the mask sphere around the light -->.*?</shape>", "", 1)


def test_light_inside_mask_lights_everything_by_one_minus_opacity(tmp_path):
    without = image_of(changed(tmp_path, "light_inside_mask", NO_LANTERN))
    image, seen = image_of(MASK_SCENE), first_hits(MASK_SCENE)
    outside = np.isin(seen, ["floor", "wall"])
    assert outside.sum() > 700 and (seen == "lantern").sum() > 50  # measured 882 and 207 pixels
    # float32: the transmittance 0.7 is one product more, ~1 ulp: measured 6e-8 relative.
    error = np.abs(image - 0.7 * without) / without.clip(min=1e-30)
    assert error[outside].max() <= FLOAT_REL, (
        f"relative {error[outside].max():.3g} from 0.7 x the scene without the mask"
    )
    assert without[outside].min() > 0  # everything outside is lit (no pixel trivially 0 = 0.7 x 0)


def test_light_inside_mask_check_fails_with_opaque_shadows(tmp_path):
    # The test can fail: with shadow_mode "opaque" the mask blocks the light: everything outside
    # is dark (0, no ambient in Mitsuba's units), not 0.7 x lit.
    opaque = image_of(
        changed(tmp_path, "light_inside_mask", (r'value="tinted"', 'value="opaque"', 1), out="opaque.xml")
    )
    outside = np.isin(first_hits(MASK_SCENE), ["floor", "wall"])
    assert np.all(opaque[outside] == 0)


def test_light_inside_mask_sphere_shows_what_is_behind_it_dimmed_three_times(tmp_path):
    # A camera ray through the sphere crosses it twice (0.7 each), and the point it then sees is
    # lit through the sphere (0.7): 0.343 x the scene without it; the mask's diffuse faces outward,
    # away from the light inside, and adds nothing of its own. Not to float precision: each crossing
    # restarts the ray 8.9e-5 (max|p| + 1e-3 extent) ~ 5e-4 off the surface along its normal, partly
    # sideways, so the point behind moves and its 1/d^2 and n.l with it: measured 3.4e-4 relative.
    without = image_of(changed(tmp_path, "light_inside_mask", NO_LANTERN))
    image, seen = image_of(MASK_SCENE), first_hits(MASK_SCENE)
    through = seen == "lantern"
    error = np.abs(image - 0.343 * without) / without.clip(min=1e-30)
    assert error[through].max() <= 1e-3 * 0.343, f"relative {error[through].max() / 0.343:.3g} from 0.343 x behind"


# ---- 6. two_hundred_lights: linear in its lights, one kernel -------------------------------

LIGHTS_SCENE = HARD / "two_hundred_lights.xml"


def lights_subset(tmp_path: Path, keep, name: str) -> Path:
    """The scene with only the lights whose index (in the file's order) ``keep`` accepts."""
    tree = ElementTree.parse(LIGHTS_SCENE)
    root = tree.getroot()
    emitters = root.findall("emitter")
    assert len(emitters) == 200
    for index, emitter in enumerate(emitters):
        if not keep(index):
            root.remove(emitter)
    path = tmp_path / name
    tree.write(path)
    return path


def test_two_hundred_lights_image_is_the_sum_of_its_halves(tmp_path):
    import drjit as dr

    dr.flush_kernel_cache()  # so that the compile time printed is this scene's (Dr.Jit's disk cache may still serve it)
    full, stats = render_file(LIGHTS_SCENE)
    halves = [render_file(lights_subset(tmp_path, lambda i, k=k: i % 2 == k, f"half{k}.xml"))[0] for k in (0, 1)]
    print(
        f"\ntwo_hundred_lights {stats.width}x{stats.height}: load {stats.load_s:.2f} s, "
        f"compile {stats.compile_s:.2f} s, render {stats.render_s:.2f} s, rays {stats.rays}"
    )
    full = np.asarray(full, dtype=np.float64)
    total = sum(np.asarray(h, dtype=np.float64) for h in halves)
    assert np.isfinite(full).all() and full.max() > 0.1
    # Each pixel sums 200 float32 terms in a different order: measured 1.2e-7 relative at most.
    error = np.abs(full - total) / np.maximum(full, 1e-3)
    assert error.max() <= FLOAT_REL, f"|full - (half 0 + half 1)| / full = {error.max():.3g}"
    assert stats.rays["shadow"] > 100 * stats.width * stats.height  # every light's shadow ray is cast


def test_two_hundred_lights_check_fails_with_a_light_missing(tmp_path):
    # The test can fail: one light dropped from a half (199 in all) shows above float precision.
    full = np.asarray(render_file(LIGHTS_SCENE)[0], dtype=np.float64)
    halves = [
        render_file(lights_subset(tmp_path, lambda i, k=k: i % 2 == k and i != 100, f"half{k}.xml"))[0] for k in (0, 1)
    ]
    total = sum(np.asarray(h, dtype=np.float64) for h in halves)
    assert (np.abs(full - total) / np.maximum(full, 1e-3)).max() > 10 * FLOAT_REL


# ---- 7. The reference refuses what it does not model -----------------------------------------

# What the reference does not model in each case (one of them is named when units are brief and
# the sampler deterministic): area lights, environments, microfacets, mask, conductors with eta/k.
UNMODELLED = {
    "area_light_touching": ['<shape type="rectangle" id="roof">'],
    "envmap_sun_at_horizon": ['<emitter type="envmap">', '<bsdf type="roughplastic">'],
    "lamp_through_glass_and_mirror": ['<shape type="rectangle" id="lamp">', '<bsdf type="conductor">'],
    "light_inside_mask": ['<bsdf type="mask">'],
    "roughness_near_0": [
        '<shape type="rectangle" id="lamp">',
        '<bsdf type="roughplastic">',
        '<bsdf type="roughconductor">',
        '<emitter type="constant">',
    ],
    "roughness_near_1": [
        '<shape type="rectangle" id="lamp">',
        '<bsdf type="roughplastic">',
        '<bsdf type="roughconductor">',
        '<emitter type="constant">',
    ],
    "two_hundred_lights": ['<bsdf type="conductor">'],
}


def refusal(path) -> str:
    with pytest.raises(WhittedError) as caught:
        render_file(path, engine="reference")
    message = str(caught.value)
    assert "\n" not in message, f"a refusal of more than one line: {message!r}"
    assert message.startswith(f"{path}: <"), f"the refusal names neither the file nor an element: {message!r}"
    return message


@pytest.mark.parametrize("path", HARD_FILES, ids=lambda p: p.stem)
def test_reference_refuses_each_case_in_one_line(path):
    message = refusal(path)
    assert '<integrator type="whitted">' in message and "mitsuba" in message, message


@pytest.mark.parametrize("path", HARD_FILES, ids=lambda p: p.stem)
def test_reference_refuses_what_it_does_not_model(path, tmp_path):
    # In the brief's units and with a deterministic sampler, what is left to refuse is the element.
    copy = changed(
        tmp_path,
        path.stem,
        (r'\s*<string name="units" value="mitsuba"/>', "", 1),
        (
            r'<sampler type="independent">',
            '<sampler type="stratified"><boolean name="jitter" value="false"/>',
            1 if path.stem in SAMPLED else 0,
        ),
    )
    message = refusal(copy)
    named = [element for element in UNMODELLED[path.stem] if element in message]
    assert named, f"{path.stem}: the reference refused {message!r}, none of {UNMODELLED[path.stem]}"
