"""The two engines agree on every scene, tightly, and the comparison can tell differences apart.

- Every scene under scenes/ (scenes/**/*.xml, so new hard cases join by themselves) is rendered at
  64x64 (the scene's spp) by the Mitsuba plugins (llvm_ad_rgb, float32) and by the numpy reference
  (float64) and compared with `whitted.tools.compare.compare_images`, within the tolerances below. The ray
  counts of each kind agree too. The scenes of Mitsuba's own plugins (scenes/mitsuba/: area lights,
  environments, microfacets, mask, ...) the reference does not model: it refuses each in one line
  naming the file and an element, and they are checked against Mitsuba's own integrators instead
  (tests/test_against_mitsuba.py, tests/test_mitsuba_hard_cases.py, which must name each).
- Sensitivity: brief.xml with one thing changed on one side (the light moved by 1 unit, the glass
  ior 1.5 -> 1.45, the checker rounding trunc -> floor, the asin sphere mapping replaced by
  Mitsuba's own sphere uv) must break those tolerances, so the cross-check would have caught it.
- Known numbers: a few pixels of stages 01, 02, 03, 04 and 07 against values computed here by hand
  from the scene's camera and geometry, for both engines.

On a failure the images are saved under out/test-failures/crosscheck/<case>/ (the assert says
where): mitsuba.exr/.png, reference.exr/.png and flip_map.png (FLIP heat map, reference = A).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

from whitted.images.save import save_render
from whitted.images.textures import read_texture
from whitted.render import render_file
from whitted.tools.compare import compare_images, write_heat_map

import numpy as np
import pytest

from conftest import ROOT  # noqa: E402  (the repository root)

SCENES = ROOT / "scenes"
FAILURES = ROOT / "out" / "test-failures" / "crosscheck"
SIZE = 64
VARIANT = "llvm_ad_rgb"
ALL_SCENE_FILES = sorted(SCENES.glob("**/*.xml"))
MITSUBA_SCENE_FILES = sorted((SCENES / "mitsuba").glob("**/*.xml"))  # not modelled by the reference
SCENE_FILES = [path for path in ALL_SCENE_FILES if path not in MITSUBA_SCENE_FILES]

# ---- Tolerances --------------------------------------------------------------------------------
# Measured at 64x64 (brief, brief_original, stages 01-13; the hard/ scenes added since agree to
# mean_abs <= 3e-7 with no pixel over 0.01): mean_abs <= 1.9e-4, frac_over_0_01 <= 0.34 %, flip_mean
# <= 2.6e-3, de2000_mean <= 0.022, de2000_p99 <= 0.18, max_abs up to 0.35 (brief.xml / stage 09+).
# Where the first hit is seen directly, the engines agree to ~1e-7 (float32 against float64: stages
# 01-06 have mean_abs <= 3e-7 and no pixel over 0.01). The rest is not rounding noise but where the
# secondary rays start: Mitsuba's spawn_ray moves a reflected / refracted ray's origin off the surface
# along the normal by (1 + max|p|) * 8.9e-5 (about 0.01 world units at |p| ~ 120), the reference by
# 1e-7 * |p| along the ray. Seen in the mirror and through the glass, that 0.01 shift moves a few
# checker-cell edges, floor-tile edges and shadow edges across a sample: a dozen pixels of 4096 (up
# to 0.35 in one channel at spp 1, 0.18 at spp 4 where one sub-sample of four flips). With
# Mitsuba's offset copied into the reference, every scene agrees to max_abs < 1e-4, mean 5e-7.
# So: no bound on max_abs (a flipped cell is legitimate); the fraction of such pixels, the means
# and the 99th percentile are bounded at 2-3 times what is measured. Each sensitivity change below
# breaks all five bounds: by 1.9x to 80x, except flip_mean for the ior change (1.3x, not asserted).
TOLERANCES = {
    "mean_abs": 5e-4,  # measured <= 1.9e-4
    "frac_over_0_01": 0.0075,  # 0.75 % = 31 pixels of 4096; measured <= 0.34 % (14 pixels)
    "flip_mean": 5e-3,  # measured <= 2.6e-3
    "de2000_mean": 0.05,  # measured <= 0.022 (1 is a just-noticeable difference)
    "de2000_p99": 0.5,  # measured <= 0.18: 99 % of the pixels differ far below visibility
}
# Ray counts: the same spawn offsets decide whether a few rays near a silhouette or a shadow edge
# hit (brief.xml: shadow 17871 against 17864; pass-through 200 against 198 in stage 10). Camera
# rays are exact (width * height * spp).
RAY_REL, RAY_ABS = 0.005, 8
# Counts that rounding decides, not the model: with the light in the wall's plane, n.l is 0 in exact
# arithmetic at every wall point, so whether a shadow ray is cast there (n.l > 0) is float noise in
# either engine (the light it would carry, kd (n.l), is ~1e-8 either way).
UNDEFINED_COUNTS = {"hard/light_on_surface": {"shadow"}}


def violations(metrics: dict) -> list[str]:
    """The tolerances that ``metrics`` break (empty: the engines agree)."""
    out = [f"{key} {metrics[key]:.3g} >= {limit:g}" for key, limit in TOLERANCES.items() if not metrics[key] < limit]
    if metrics["nonfinite"]:
        out.append(f"{metrics['nonfinite']} NaN/inf pixels")
    return out


def scene_id(path: Path) -> str:
    return str(path.relative_to(SCENES).with_suffix(""))


def save_case(case: str, mitsuba_image, reference_image) -> Path:
    """Both images and the FLIP map under out/test-failures/crosscheck/<case>/; returns the folder."""
    folder = FAILURES / case.replace("/", "_")
    folder.mkdir(parents=True, exist_ok=True)
    save_render(folder / "mitsuba.exr", np.asarray(mitsuba_image, np.float32))
    save_render(folder / "reference.exr", np.asarray(reference_image, np.float32))
    write_heat_map(folder / "flip_map.png", reference_image, mitsuba_image)
    return folder


# ---- Renders, each made once per session -------------------------------------------------------

_RENDERS: dict = {}
# Stage 01 has no light on purpose; the loader says so with a RuntimeWarning.
pytestmark = pytest.mark.filterwarnings("ignore:.*the scene has no light:RuntimeWarning")


def rendered(path: Path, engine: str):
    """(image as float64, RenderStats) of ``path`` at SIZE x SIZE, the scene's own spp."""
    key = (str(path), engine)
    if key not in _RENDERS:
        variant = VARIANT if engine == "mitsuba" else None
        image, stats = render_file(path, size=f"{SIZE}x{SIZE}", engine=engine, variant=variant)
        _RENDERS[key] = (np.asarray(image, dtype=np.float64), stats)
    return _RENDERS[key]


# ---- 1. Every scene: both engines agree --------------------------------------------------------


def test_scenes_are_found():
    assert (SCENES / "brief.xml") in SCENE_FILES
    assert len([p for p in SCENE_FILES if p.parent.name == "stages"]) >= 13


@pytest.mark.parametrize("path", SCENE_FILES, ids=scene_id)
def test_engines_agree(path):
    mitsuba, mitsuba_stats = rendered(path, "mitsuba")
    reference, reference_stats = rendered(path, "reference")
    assert mitsuba.shape == reference.shape == (SIZE, SIZE, 3)
    metrics = compare_images(reference, mitsuba)
    broken = violations(metrics)

    rays = []
    assert mitsuba_stats.rays["camera"] == reference_stats.rays["camera"] == SIZE * SIZE * reference_stats.spp
    for kind, ref_count in reference_stats.rays.items():
        if kind in UNDEFINED_COUNTS.get(scene_id(path), ()):
            continue
        mi_count = mitsuba_stats.rays.get(kind, 0)
        if abs(mi_count - ref_count) > RAY_REL * max(mi_count, ref_count) + RAY_ABS:
            rays.append(f"{kind} rays: mitsuba {mi_count}, reference {ref_count}")
    if broken or rays:
        folder = save_case(scene_id(path), mitsuba, reference)
        summary = ", ".join(f"{k} {metrics[k]:.3g}" for k in TOLERANCES)
        pytest.fail(
            f"{scene_id(path)}: the engines disagree: {'; '.join(broken + rays)} "
            f"({summary}); images and FLIP map saved in {folder}"
        )


@pytest.mark.parametrize("path", MITSUBA_SCENE_FILES, ids=scene_id)
def test_the_reference_refuses_in_one_line_what_it_does_not_model(path):
    from whitted.errors import WhittedError

    with pytest.raises(WhittedError) as refusal:
        render_file(path, size="8x8", engine="reference")
    message = str(refusal.value)
    assert "\n" not in message and message.startswith(str(path)) and "<" in message, message


def test_every_scene_the_reference_refuses_is_checked_against_mitsubas_integrators():
    """Each scene of scenes/mitsuba/ is named (by its file name) in a test file that checks it
    against Mitsuba's own integrators: no shipped scene goes unchecked."""
    checks = "".join(
        (ROOT / "tests" / "integrators" / name).read_text()
        for name in ("test_against_mitsuba.py", "test_mitsuba_hard_cases.py")
    )
    unchecked = [scene_id(path) for path in MITSUBA_SCENE_FILES if path.stem not in checks]
    assert MITSUBA_SCENE_FILES and not unchecked, unchecked


# ---- 2. Sensitivity: one change on one side breaks the tolerances ------------------------------

CHANGES = {
    # name: (text in brief.xml, replacement, metrics that must exceed their tolerance)
    "light_moved_1_unit": (
        '<default name="light_x" value="15"/>',
        '<default name="light_x" value="16"/>',
        ("mean_abs", "frac_over_0_01", "flip_mean", "de2000_mean", "de2000_p99"),
    ),
    "glass_ior_1.45": (
        '<default name="ior" value="1.5"/>',
        '<default name="ior" value="1.45"/>',
        ("mean_abs", "frac_over_0_01", "de2000_mean", "de2000_p99"),
    ),
    "checker_floor": (
        '<string name="rounding" value="trunc"/>',
        '<string name="rounding" value="floor"/>',
        ("mean_abs", "frac_over_0_01", "flip_mean", "de2000_mean", "de2000_p99"),
    ),
    "globe_mitsuba_uv": (
        '<texture type="spheremap" name="diffuse_reflectance">',
        '<texture type="bitmap" name="diffuse_reflectance">',
        ("mean_abs", "frac_over_0_01", "flip_mean", "de2000_mean", "de2000_p99"),
    ),
}


def modified_brief(folder: Path, old: str, new: str) -> Path:
    """A copy of scenes/brief.xml in ``folder`` with ``old`` replaced, texture paths made absolute."""
    text = (SCENES / "brief.xml").read_text()
    assert text.count(old) == 1, f"brief.xml no longer contains {old!r} once: update CHANGES"
    text = text.replace(old, new)
    text = re.sub(r'value="textures/', f'value="{(SCENES / "textures").as_posix()}/', text)
    path = folder / "brief_modified.xml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("side", ["reference", "mitsuba"])
@pytest.mark.parametrize("change", list(CHANGES))
def test_cross_check_catches(change, side, tmp_path):
    old, new, affected = CHANGES[change]
    changed_path = modified_brief(tmp_path, old, new)
    changed = rendered(changed_path, side)[0]
    other = rendered(SCENES / "brief.xml", "reference" if side == "mitsuba" else "mitsuba")[0]
    reference, mitsuba = (changed, other) if side == "reference" else (other, changed)
    metrics = compare_images(reference, mitsuba)
    _RENDERS.pop((str(changed_path), side))
    missed = [
        f"{key} {metrics[key]:.3g} < {TOLERANCES[key]:g}" for key in affected if not metrics[key] > TOLERANCES[key]
    ]
    assert not missed, (
        f"brief.xml with {change} on the {side} side: the cross-check would not see it: {', '.join(missed)}"
    )
    assert violations(metrics)


def test_the_modified_copy_renders_like_the_original(tmp_path):
    """The copy's absolute texture paths change nothing: an unmodified copy agrees exactly."""
    copy = modified_brief(tmp_path, '<scene version="3.0.0">', '<scene version="3.0.0">')
    image = rendered(copy, "reference")[0]
    _RENDERS.pop((str(copy), "reference"))
    np.testing.assert_array_equal(image, rendered(SCENES / "brief.xml", "reference")[0])


# ---- 3. Known numbers: pixels computed by hand -------------------------------------------------
# The stages' camera: origin 0, looking toward (0, -0.22, -1), up +y, 40 degrees across x, square
# film, one ray per pixel through its centre (stages 01-11 have spp 1). The geometry below is read
# off the stage files (checked against their text, so a change to make_scenes.py says so here).

LIGHT = np.array([15.0, 20.0, -20.0])  # point light, intensity 1, no falloff
FLOOR_Y, FLOOR_X, FLOOR_Z = -15.0, (-25.0, 25.0), (-200.0, -10.0)
BIG = (np.array([-3.0, -2.0, -120.0]), 13.0)
RED = (np.array([-19.0, -11.0, -95.0]), 4.0)
CUBE = (np.array([13.0, -11.0, -95.0]), 4.0 * math.sqrt(3.0))  # the cube's bounding sphere
GEOMETRY_TEXT = (
    '<float name="fov" value="40"/>',
    '<lookat origin="0, 0, 0" target="0, -0.22, -1" up="0, 1, 0"/>',
    '<default name="light_x" value="15"/>',
    '<default name="light_y" value="20"/>',
    '<default name="light_z" value="-20"/>',
    '<default name="light_intensity" value="1"/>',
    '<scale x="25" y="95" z="1"/> <rotate x="1" angle="-90"/> <translate x="0" y="-15" z="-105"/>',
    '<point name="center" x="-3" y="-2" z="-120"/>',
    '<float name="radius" value="13"/>',
    '<point name="center" x="-19" y="-11" z="-95"/>',
    '<float name="radius" value="4"/>',
)
MARGIN = 0.5  # world units by which a chosen ray clears (or cuts into) every object
MI_TOL = 1e-5  # float32: a direct hit's value is good to ~1e-6 (measured <= 1.1e-6)
REF_TOL = 1e-9  # float64: measured <= 1e-12


def stage(number: int) -> Path:
    (path,) = (SCENES / "stages").glob(f"{number:02d}_*.xml")
    text = path.read_text()
    for snippet in GEOMETRY_TEXT:
        if number == 1 and "light_" in snippet:
            continue  # stage 01 has no light
        assert snippet in text, f"{path.name} changed ({snippet!r} not found): update the hand computations"
    assert '<default name="spp" value="1"/>' in text
    return path


def camera_rays(size: int = SIZE) -> np.ndarray:
    """Unit world directions (size, size, 3) of the pixel-centre rays, row 0 at the top."""
    forward = np.array([0.0, -0.22, -1.0]) / np.linalg.norm([0.0, -0.22, -1.0])
    left = np.cross([0.0, 1.0, 0.0], forward)
    left /= np.linalg.norm(left)
    up = np.cross(forward, left)
    half = math.tan(math.radians(40.0) / 2)
    centres = (np.arange(size) + 0.5) / size
    fx, fy = np.meshgrid(centres, centres)  # film x to the right, film y downward
    d = forward + ((1 - 2 * fx) * half)[..., None] * left + ((1 - 2 * fy) * half)[..., None] * up
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def sphere_t(o, d, sphere):
    """Nearest t > 0 where o + t d meets the sphere, and how deep the line cuts it (< 0: misses)."""
    centre, radius = sphere
    f = o - centre
    b = float(np.dot(f, d))
    closest = np.linalg.norm(f - b * d)
    depth = radius - closest
    if depth < 0:
        return math.inf, depth
    h = math.sqrt(radius * radius - closest * closest)
    t = -b - h if -b - h > 0 else -b + h
    return (t if t > 0 else math.inf), depth


def floor_t(o, d):
    """t where o + t d meets the floor rectangle with MARGIN to its edges (inf otherwise)."""
    if d[1] >= 0:
        return math.inf
    t = (FLOOR_Y - o[1]) / d[1]
    p = o + t * d
    inside = (FLOOR_X[0] + MARGIN < p[0] < FLOOR_X[1] - MARGIN) and (FLOOR_Z[0] + MARGIN < p[2] < FLOOR_Z[1] - MARGIN)
    return t if t > 0 and inside else math.inf


def clear_of(o, d, t_max, spheres) -> bool:
    """The segment o + t d, 0 < t < t_max, passes every sphere at least MARGIN outside."""
    for centre, radius in spheres:
        s = min(max(float(np.dot(centre - o, d)), 0.0), t_max)
        if np.linalg.norm(o + s * d - centre) < radius + MARGIN:
            return False
    return True


def cuts_into(o, d, t_max, sphere) -> bool:
    """The segment passes at least MARGIN inside the sphere (its middle point inside, not at the ends)."""
    centre, radius = sphere
    s = float(np.dot(centre - o, d))
    return MARGIN < s < t_max - MARGIN and np.linalg.norm(o + s * d - centre) < radius - MARGIN


def to_light(p):
    v = LIGHT - p
    dist = float(np.linalg.norm(v))
    return v / dist, dist


def pixels(rule):
    """(row, col, value) for every pixel where rule(direction) returns a value (None: skip)."""
    found = []
    dirs = camera_rays()
    for row in range(SIZE):
        for col in range(SIZE):
            value = rule(dirs[row, col])
            if value is not None:
                found.append((row, col, value))
    return found


def check_pixels(number: int, found, name: str, mi_tol=MI_TOL, ref_tol=REF_TOL):
    """Every pixel in ``found`` has its hand-computed value in both engines, within the tolerance."""
    assert found, f"stage {number:02d}: no pixel qualifies for '{name}' (scene changed?)"
    path = stage(number)
    rows, cols = (np.array([f[i] for f in found]) for i in (0, 1))
    expected = np.array([np.broadcast_to(np.asarray(f[2], float), (3,)) for f in found])
    for engine, tol in (("mitsuba", mi_tol), ("reference", ref_tol)):
        image = rendered(path, engine)[0]
        error = np.abs(image[rows, cols] - expected).max(axis=1)
        worst = int(np.argmax(error))
        assert error[worst] <= tol, (
            f"stage {number:02d} {name}: {int(np.sum(error > tol))} of {len(found)} pixels off; worst "
            f"(row {rows[worst]}, col {cols[worst]}): {engine} gives {image[rows[worst], cols[worst]]}, "
            f"by hand {expected[worst]} (tolerance {tol:g})"
        )


ORIGIN = np.zeros(3)
SPHERES = (BIG, RED)
KD_FLOOR, KD_BIG, KD_RED = 0.6, np.array([0.1, 0.2, 0.9]), np.array([0.9, 0.1, 0.1])


def floor_point(d, spheres=SPHERES):
    """The floor point a camera ray meets with nothing near it on the way, else None."""
    t = floor_t(ORIGIN, d)
    if math.isinf(t) or not clear_of(ORIGIN, d, t, spheres):
        return None
    return t * d


def sphere_point(d, sphere, others):
    """(hit point, outward normal) where a camera ray cuts well into ``sphere`` first, else None."""
    t, depth = sphere_t(ORIGIN, d, sphere)
    if math.isinf(t) or depth < MARGIN or not clear_of(ORIGIN, d, t, others) or floor_t(ORIGIN, d) < t:
        return None
    p = t * d
    return p, (p - sphere[0]) / sphere[1]


def test_stage_01_flat_colours():
    """Ambient 1, no light: every surface shows its kd exactly; the sky is black."""
    # Reference: 1 * 0.6 in float64 is 0.6 exactly; Mitsuba: 0.6 rounded to float32.
    floor = pixels(lambda d: KD_FLOOR if floor_point(d) is not None else None)
    check_pixels(1, floor, "floor", mi_tol=1e-7, ref_tol=0.0)
    big = pixels(lambda d: KD_BIG if sphere_point(d, BIG, [RED]) else None)
    check_pixels(1, big, "big sphere", mi_tol=1e-7, ref_tol=0.0)
    red = pixels(lambda d: KD_RED if sphere_point(d, RED, [BIG]) else None)
    check_pixels(1, red, "red sphere", mi_tol=1e-7, ref_tol=0.0)
    sky = pixels(lambda d: 0.0 if d[1] > 0 and clear_of(ORIGIN, d, 1e4, SPHERES) else None)
    check_pixels(1, sky, "sky", mi_tol=0.0, ref_tol=0.0)


def lambert(p, n, kd, ambient=0.2):
    l, _ = to_light(p)
    return ambient * kd + kd * max(0.0, float(np.dot(n, l)))


def test_stage_02_lambert():
    """Ambient 0.2 + kd max(0, n.l), no shadows, from the pixel's own hit point."""
    up = np.array([0.0, 1.0, 0.0])
    floor = pixels(lambda d: None if (p := floor_point(d)) is None else lambert(p, up, KD_FLOOR))
    check_pixels(2, floor, "floor")
    big = pixels(lambda d: None if (h := sphere_point(d, BIG, [RED])) is None else lambert(*h, KD_BIG))
    check_pixels(2, big, "big sphere")


def test_stage_03_highlight():
    """ks max(0, r.v)^50 on the red sphere, at the pixels with the strongest highlight."""

    def phong(d):
        hit = sphere_point(d, RED, [BIG])
        if hit is None:
            return None
        p, n = hit
        l, _ = to_light(p)
        cos = float(np.dot(n, l))
        r = 2 * cos * n - l
        spec = max(0.0, float(np.dot(r, -d))) ** 50 if cos > 0 else 0.0
        if spec < 0.01:  # only where the highlight is a real part of the value
            return None
        return 0.2 * KD_RED + KD_RED * cos + spec

    check_pixels(3, pixels(phong), "red sphere highlight")


def test_stage_04_shadows():
    """A floor pixel inside the big sphere's shadow is ambient * kd; one clear of every shadow is lit."""
    up = np.array([0.0, 1.0, 0.0])

    def shadowed(d):
        p = floor_point(d)
        if p is None:
            return None
        l, dist = to_light(p)
        return 0.2 * KD_FLOOR if cuts_into(p, l, dist, BIG) else None

    def lit(d):
        p = floor_point(d)
        if p is None:
            return None
        l, dist = to_light(p)
        return lambert(p, up, KD_FLOOR) if clear_of(p, l, dist, SPHERES) else None

    check_pixels(4, pixels(shadowed), "floor in the big sphere's shadow")
    check_pixels(4, pixels(lit), "lit floor")


def floor_texel(p):
    """The planar floor texture at p where the 5 x 5 texels around the lookup are one colour, else None.

    s = (x + 25) / 20, t = (z + 200) / 20, looked up at uv = (s, 1 - t), repeated; Mitsuba's bitmap
    has v = 0 at the top row and texel centres at (i + 0.5) / size.
    """
    image = read_texture(SCENES / "textures" / "floor.png")
    height, width = image.shape[:2]
    s, t = (p[0] + 25.0) / 20.0, (p[2] + 200.0) / 20.0
    x, y = (s % 1.0) * width - 0.5, ((1.0 - t) % 1.0) * height - 0.5
    rows = np.arange(round(y) - 2, round(y) + 3) % height
    cols = np.arange(round(x) - 2, round(x) + 3) % width
    block = image[np.ix_(rows, cols)].reshape(-1, 3)
    return block[0] if np.all(block == block[0]) else None


def test_stage_07_mirror_reflects_the_floor():
    """Mirror sphere (kd 0.15, ks 1, exponent 50, reflectivity 0.8) showing the textured floor:
    L = 0.2 kd + S (kd n.l + r.v^50) + 0.8 (0.2 kd_floor + S_floor kd_floor n_floor.l)."""
    blockers = (BIG, RED, CUBE)

    def shadow(p, l, dist, own):
        """1 clearly lit, 0 clearly shadowed, None in between (not robust: skip the pixel)."""
        others = [s for s in blockers if s is not own]
        if clear_of(p, l, dist, others):
            return 1.0
        if any(cuts_into(p, l, dist, s) for s in (BIG, RED)):
            return 0.0
        return None

    def mirror(d):
        hit = sphere_point(d, BIG, [RED, CUBE])
        if hit is None:
            return None
        p, n = hit
        l, dist = to_light(p)
        cos = float(np.dot(n, l))
        if abs(cos) < 0.05:  # the highlight switches off at n.l = 0: stay away from it
            return None
        s = shadow(p, l, dist, BIG) if cos > 0 else 0.0
        if s is None:
            return None
        r = 2 * cos * n - l
        local = 0.2 * 0.15 + s * (0.15 * max(cos, 0.0) + max(0.0, float(np.dot(r, -d))) ** 50)
        # The mirror ray: it must land on the floor, clear of the red sphere and the cube.
        m = d - 2 * float(np.dot(d, n)) * n
        t = floor_t(p, m)
        if math.isinf(t) or not clear_of(p + 1e-3 * m, m, t, (RED, CUBE)):
            return None
        q = p + t * m
        kd = floor_texel(q)
        if kd is None:
            return None
        lq, dq = to_light(q)
        sq = shadow(q, lq, dq, None)
        if sq is None:
            return None
        floor = 0.2 * kd + sq * kd * max(0.0, lq[1])
        return local + 0.8 * floor

    # Mitsuba starts the mirror ray ~0.01 units off the sphere (see TOLERANCES): the floor point
    # moves by about that much, which changes n.l there by ~1e-4 (measured error <= 2.8e-5).
    check_pixels(7, pixels(mirror), "mirror sphere showing the floor", mi_tol=1e-4)


# ---- 4. Small scenes of what the shipped ones do not show -----------------------------------


def small_scene(
    body: str,
    camera: str = '<float name="fov" value="40"/>',
    lookat: str = 'origin="0, 0, 0" target="0, 0, -1" up="0, 1, 0"',
    defaults: str = "",
) -> str:
    return f"""<scene version="3.0.0">
    <default name="width" value="24"/><default name="height" value="18"/>{defaults}
    <integrator type="whitted"/>
    <sensor type="perspective">{camera}
        <transform name="to_world"><lookat {lookat}/></transform>
        <film type="hdrfilm"><integer name="width" value="$width"/><integer name="height" value="$height"/>
            <rfilter type="box"/></film>
        <sampler type="stratified"><integer name="sample_count" value="1"/><boolean name="jitter" value="false"/></sampler>
    </sensor>
    <emitter type="point"><point name="position" x="1" y="2" z="1"/><rgb name="intensity" value="1"/></emitter>
    {body}
</scene>"""


SPHERE = '<shape type="sphere"><point name="center" x="0.4" y="0" z="-3"/><float name="radius" value="0.7"/>{}</shape>'
WALL = '<shape type="rectangle"><transform name="to_world"><scale value="2"/><translate z="-5"/></transform>{}</shape>'
TEXTURED = (
    '<bsdf type="phong"><texture type="spheremap" name="diffuse_reflectance">'
    '<string name="filename" value="{}"/></texture></bsdf>'
)
SMALL_SCENES = {
    # twosided was refused (Mitsuba 3.9 names its class TwoSidedBRDF, not TwoSided)
    "twosided_diffuse": small_scene(
        SPHERE.format(
            '<bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.6, 0.3"/></bsdf></bsdf>'
        )
        + WALL.format('<bsdf type="diffuse"/>')
    ),
    "twosided_conductor": small_scene(
        SPHERE.format('<bsdf type="twosided"><bsdf type="conductor"/></bsdf>') + WALL.format('<bsdf type="diffuse"/>')
    ),
    # Mitsuba's diffuse and conductor are one-sided: seen from behind, a diffuse wall is lit by
    # its ambient only and a conductor reflects nothing (the wall faces away from the camera)
    "one_sided_from_behind": small_scene(
        SPHERE.format('<bsdf type="conductor"/><boolean name="flip_normals" value="true"/>')
        + WALL.format('<bsdf type="diffuse"/>').replace(
            '<translate z="-5"/>', '<rotate y="1" angle="180"/><translate z="-5"/>'
        )
    ),
    # planar without min / max: the plugin's (0, 0) and (1, 1) (the reference crashed)
    "planar_defaults": small_scene(
        WALL.format(
            f'<bsdf type="phong"><texture type="planar" name="diffuse_reflectance"><string name="axes" value="xy"/>'
            f'<string name="filename" value="{SCENES / "textures" / "floor.png"}"/></texture></bsdf>'
        )
    ),
    # a lookat without up: Mitsuba makes one (the reference failed on it)
    "lookat_without_up": small_scene(
        SPHERE.format('<bsdf type="diffuse"/>') + WALL.format('<bsdf type="diffuse"/>'),
        lookat='origin="0, 0, 0" target="0, 0, -1"',
    ),
    # no fov: Mitsuba's 50 mm lens along the diagonal (the reference took 39.3 degrees across)
    "default_fov": small_scene(
        SPHERE.format('<bsdf type="diffuse"/>') + WALL.format('<bsdf type="diffuse"/>'), camera=""
    ),
    # a <default> whose name starts another's: $w must not eat into $width
    "prefix_defaults": small_scene(
        SPHERE.format('<bsdf type="diffuse"><rgb name="reflectance" value="$w"/></bsdf>'),
        defaults='<default name="w" value="0.8"/>',
    ),
}


@pytest.mark.parametrize("name", sorted(SMALL_SCENES))
def test_engines_agree_on_small_scenes(name, tmp_path):
    path = tmp_path / f"{name}.xml"
    path.write_text(SMALL_SCENES[name])
    mitsuba, mitsuba_stats = render_file(path, engine="mitsuba", variant=VARIANT)
    reference, reference_stats = render_file(path, engine="reference")
    assert mitsuba.shape == reference.shape == (18, 24, 3)
    assert np.std(reference) > 0.01
    broken = violations(compare_images(reference, mitsuba))
    assert not broken, f"{name}: {broken}; images in {save_case('small_' + name, mitsuba, reference)}"
    assert mitsuba_stats.rays == pytest.approx(reference_stats.rays, abs=2)


def texture_file(folder: Path, kind: str) -> Path:
    """A small photo-like texture of ``kind``: 'jpeg', 'png16' (16-bit grey) or 'palette' (8-bit
    palette PNG), written with Pillow."""
    from PIL import Image

    y, x = np.mgrid[0:48, 0:64]
    rgb = np.stack([128 + 100 * np.sin(x / 5.0), 128 + 100 * np.cos(y / 7.0), (x * y) % 256], axis=-1)
    path = folder / {"jpeg": "tex.jpg", "png16": "tex16.png", "palette": "texp.png"}[kind]
    if kind == "jpeg":
        Image.fromarray(rgb.astype(np.uint8)).save(path, quality=95)
    elif kind == "png16":
        Image.fromarray((rgb[..., 0] * 256).astype(np.uint16)).save(path)
    else:
        Image.fromarray(rgb.astype(np.uint8)).quantize(colors=32).save(path)
    return path


@pytest.mark.parametrize("kind", ["jpeg", "png16", "palette"])
def test_engines_agree_on_every_kind_of_texture_file(kind, tmp_path):
    """A JPEG, a 16-bit PNG and a palette PNG: Mitsuba's bitmap and the reference (Pillow) read
    them alike (the reference's own PNG reader refused all three)."""
    from PIL import Image

    texture = texture_file(tmp_path, kind)
    with Image.open(texture) as image:
        assert image.mode == {"jpeg": "RGB", "png16": "I;16", "palette": "P"}[kind]
    path = tmp_path / "textured.xml"
    path.write_text(
        small_scene(
            WALL.format(
                f'<bsdf type="phong"><texture type="planar" name="diffuse_reflectance"><string name="axes" value="xy"/>'
                f'<point name="min" x="-2" y="-2" z="0"/><point name="max" x="2" y="2" z="0"/>'
                f'<string name="filename" value="{texture}"/></texture><rgb name="specular_reflectance" value="0"/></bsdf>'
            )
        )
    )
    mitsuba, _ = render_file(path, engine="mitsuba", variant=VARIANT)
    reference, _ = render_file(path, engine="reference")
    assert np.std(reference) > 0.01
    metrics = compare_images(reference, mitsuba)
    broken = violations(metrics)
    assert not broken, f"{kind}: {broken}; images in {save_case('texture_' + kind, mitsuba, reference)}"
    assert metrics["max_abs"] < 2e-3  # the same texels, decoded alike (float32 against float64)
