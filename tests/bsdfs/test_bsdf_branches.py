"""Every BSDF through its own methods: the Whitted branches of `stock_response` are its delta lobes.

The whitted integrator asks a BSDF for its branches (`whitted.bsdfs.response.stock_response`):
each delta lobe's weight from ``sample()`` restricted to one component, summed per kind --
mirror (DeltaReflection), refraction (DeltaTransmission) -- and the straight-on branch from
``eval_null_transmission`` (Null). Whitted's tree is right only if those weights are what the
BSDF itself means: the expectation of its own full ``sample()`` weight restricted to each lobe
type (what ``path`` follows). Checked here for Mitsuba's dielectric, thindielectric, conductor,
plastic, the rough ones, principled, null, twosided (one and two nested), blendbsdf, mask,
bumpmap (scenes/textures/bumps.png), normalmap and our passthrough around several of them, at
four incident angles on each side, in Radiance and Importance mode:

- the branch weights equal the Monte Carlo mean of the full sample()'s weight over the lanes
  whose sampled type is that lobe (N = 50 000 lanes an angle, one vectorised sample() call a
  case), within SIGMAS standard errors plus a float32 slack;
- the branch directions are the directions those lanes sampled (the straight-on lobe: -wi);
- except for blendbsdf mixing a delta with a smooth lobe, whose own full sample() weights a delta
  sample with the smooth lobe's density mixed in, and so is not the mix it evaluates (see
  `test_blendbsdf_full_sample_misweights_a_delta_lobe_mixed_with_a_smooth_one`):
  there the branches equal (1 - w) a + w b of its two nested BSDFs' own sample() expectations;
- the local term is eval(): ``shaded`` exactly when the BSDF has a smooth lobe (a BSDF with only
  delta lobes has none), `local_eval_of` is the BSDF's eval(), ``albedo`` its
  eval_diffuse_reflectance (a mask's times its opacity), a reflectance of at most 1; a rough
  dielectric has a local term and no branch (also through the integrator: a lit rough-glass pane
  renders eval() x I / d^2 and casts no secondary ray).

Four defects these tests found in `stock_response` are fixed, and their cases pass: twosided's
component numbering (one nested BSDF: the same index on both sides; two: the back's index
shifted, a front one wrapping to "every component"), a mask nested in another BSDF (whose
component sampling reaches mask's wrong one), a bumped or normal-mapped null lobe (which does
not forward eval_null_transmission: null lobes are now sampled one component at a time too),
and the albedo of a glossy lobe (Mitsuba's default eval_diffuse_reflectance, pi eval toward the
normal: 5.95 for rough copper). A bumpmap or normalmap around a mask cannot be taken apart and is
refused when the scene is read (tested here).
"""

from __future__ import annotations

import math
import zlib

import numpy as np
import pytest

from conftest import SCENES, scene_xml, write_scene

BUMPS = str(SCENES / "textures" / "bumps.png")
SIDES = {"front": (0.0, 30.0, 60.0, 85.0), "back": (180.0, 150.0, 120.0, 95.0)}  # from +z
ANGLES = SIDES["front"] + SIDES["back"]  # every case samples both sides in one call
N = 50_000  # lanes an angle
SIGMAS = 5.0  # P(|z| > 5) = 5.7e-7 a comparison; ~5000 comparisons: a false alarm ~3e-3 (fixed seeds)
# float32 slack: a lobe chosen with probability 1 has a standard error of 0 and its weight comes
# out of a different call (component-restricted vs full): measured equal to the bit, 1e-6 allowed.
SLACK = 1e-6
DIRECTION_TOL = 1e-5  # unit vectors in float32, one from to_world of the other's frame
LOBES = ("reflect", "refract", "pass")
MODES = ("Radiance", "Importance")

# ---- The BSDFs ------------------------------------------------------------------------------


def rgb(*value) -> dict:
    return {"type": "rgb", "value": list(value)}


def bumps(nested: dict) -> dict:
    # scale 0.2: bumps.png's height changes by up to ~10 per uv unit; at uv (0.37, 0.61) with
    # dp/du = (1, 0, 0) the shading normal tilts by 0.41 rad, enough to move every lobe.
    return {
        "type": "bumpmap",
        "scale": 0.2,
        "height": {"type": "bitmap", "filename": BUMPS, "raw": True},
        "bsdf": nested,
    }


def normals(nested: dict) -> dict:
    # a constant normal map: (0.6, 0.5, 0.9) -> n = (0.2, 0, 0.8) / |.|, tilted 14 degrees
    return {"type": "normalmap", "normalmap": rgb(0.6, 0.5, 0.9), "bsdf": nested}


def mask(nested: dict, opacity=0.3) -> dict:
    return {"type": "mask", "opacity": opacity, "bsdf": nested}


def passthrough(nested: dict) -> dict:
    return {"type": "passthrough", "transmittance": rgb(0.4, 0.2, 0.7), "bsdf": nested}


def blend(a: dict, b: dict, weight=0.3) -> dict:
    return {"type": "blendbsdf", "weight": weight, "a": a, "b": b}


GLASS = {"type": "dielectric", "int_ior": 1.5, "ext_ior": 1.0}
INSIDE_OUT = {"type": "dielectric", "int_ior": 1.0, "ext_ior": 1.33}  # eta < 1: TIR from the front
THIN = {"type": "thindielectric", "int_ior": 1.5, "ext_ior": 1.0}
GOLD = {"type": "conductor", "material": "Au"}
ALUMINIUM = {"type": "conductor", "material": "Al"}
MIRROR = {"type": "conductor"}  # material none: reflectance 1
PLASTIC = {"type": "plastic", "diffuse_reflectance": rgb(0.6, 0.3, 0.1), "int_ior": 1.5}
DIFFUSE = {"type": "diffuse", "reflectance": rgb(0.2, 0.5, 0.7)}
ROUGH_PLASTIC = {"type": "roughplastic", "alpha": 0.1}
ROUGH_CONDUCTOR = {"type": "roughconductor", "material": "Cu", "alpha": 0.2}
ROUGH_GLASS = {"type": "roughdielectric", "alpha": 0.2, "int_ior": 1.5, "ext_ior": 1.0}
OUR_PHONG = {
    "type": "phong",
    "diffuse_reflectance": 0.3,
    "specular_reflectance": 0.2,
    "exponent": 20,
    "reflectivity": 0.4,
}

CASES = {
    "dielectric": GLASS,
    "dielectric_eta_below_1": INSIDE_OUT,
    "thindielectric": THIN,
    "conductor_gold": GOLD,
    "conductor_none": MIRROR,
    "plastic": PLASTIC,
    "roughplastic": ROUGH_PLASTIC,
    "roughconductor": ROUGH_CONDUCTOR,
    "roughdielectric": ROUGH_GLASS,
    "principled": {"type": "principled", "base_color": rgb(0.7, 0.4, 0.2), "roughness": 0.3},
    "principled_glass": {"type": "principled", "spec_trans": 0.8, "roughness": 0.05},
    "null": {"type": "null"},
    "phong_ours": OUR_PHONG,
    "twosided_one": {"type": "twosided", "bsdf": GOLD},
    "twosided_plastic": {"type": "twosided", "bsdf": PLASTIC},
    "twosided_two_gold_plastic": {"type": "twosided", "a": GOLD, "b": PLASTIC},
    "twosided_two_conductors": {"type": "twosided", "a": GOLD, "b": ALUMINIUM},
    "twosided_twosided": {"type": "twosided", "a": {"type": "twosided", "bsdf": GOLD}},
    "blend_gold_glass": blend(GOLD, GLASS),
    "blend_thin_mirror": blend(THIN, MIRROR, 0.4),
    "blend_null_diffuse": blend({"type": "null"}, DIFFUSE, 0.4),
    "mask_plastic": mask(PLASTIC),
    "mask_glass": mask(GLASS),
    "mask_thin": mask(THIN, 0.6),
    "mask_of_mask": mask(mask(GOLD), 0.5),
    "mask_of_blend": mask(blend(GLASS, MIRROR, 0.4), 0.6),
    "bumpmap_mirror": bumps(MIRROR),
    "bumpmap_glass": bumps(GLASS),
    "bumpmap_plastic": bumps(PLASTIC),
    "bumpmap_thin": bumps(THIN),
    "normalmap_glass": normals(GLASS),
    "normalmap_plastic": normals(PLASTIC),
    "normalmap_thin": normals(THIN),
    "passthrough_glass": passthrough(GLASS),
    "passthrough_plastic": passthrough(PLASTIC),
    "passthrough_thin": passthrough(THIN),
    "passthrough_gold": passthrough(GOLD),
    "passthrough_roughplastic": passthrough(ROUGH_PLASTIC),
    "passthrough_phong": passthrough(OUR_PHONG),
    "passthrough_blend": passthrough(blend(GOLD, GLASS)),
    "passthrough_mask": passthrough(mask(GOLD)),
    "blend_mask_glass": blend(mask(GOLD), GLASS, 0.5),
}

# blendbsdf mixing a delta lobe with a smooth one: its own full sample() is not its mix (see the
# test below), so these cases compare with (1 - w) a + w b of the nested BSDFs' own sample().
BLENDS = {
    "blend_gold_diffuse": (GOLD, DIFFUSE, 0.3),
    "blend_glass_roughplastic": (GLASS, ROUGH_PLASTIC, 0.6),
    "blend_plastic_diffuse": (PLASTIC, DIFFUSE, 0.5),
}

KNOWN_DEFECTS: dict = {}  # (name, side) -> reason: a case that xfails strictly until it is fixed


def case_params(names, defects=None):
    """(name, side, mode) parameters; those in ``defects`` (default KNOWN_DEFECTS) xfail strictly."""
    defects = KNOWN_DEFECTS if defects is None else defects
    params = []
    for name in names:
        for side in SIDES:
            for mode in MODES:
                marks = ()
                if (name, side) in defects:
                    marks = pytest.mark.xfail(strict=True, reason=defects[name, side])
                params.append(pytest.param(name, side, mode, marks=marks, id=f"{name}-{side}-{mode}"))
    return params


# ---- Sampling and asking, vectorised over the angles -----------------------------------------


def interaction(per_angle: int):
    """A flat surface (n = +z, uv (0.37, 0.61), dp/du = x, dp/dv = y), seen from each of ANGLES
    (in the x-z plane), ``per_angle`` lanes each."""
    import drjit as dr
    import mitsuba as mi

    theta = np.radians(np.repeat(np.asarray(ANGLES), per_angle))
    si = dr.zeros(mi.SurfaceInteraction3f, theta.size)
    si.wi = mi.Vector3f(
        np.sin(theta).astype(np.float32), np.zeros(theta.size, np.float32), np.cos(theta).astype(np.float32)
    )
    si.p = mi.Point3f(0.0, 0.0, 0.0)
    si.n = mi.Normal3f(0.0, 0.0, 1.0)
    si.sh_frame = mi.Frame3f(si.n)
    si.uv = mi.Point2f(0.37, 0.61)
    si.dp_du, si.dp_dv = mi.Vector3f(1.0, 0.0, 0.0), mi.Vector3f(0.0, 1.0, 0.0)
    return si


def lanes(value, width: int, channels: int | None = None) -> np.ndarray:
    """A Dr.Jit value as numpy (width,) or (width, channels), broadcast where it is a literal."""
    array = np.asarray(value, dtype=np.float64)
    if channels is None:
        return np.broadcast_to(array.reshape(-1), (width,))
    return np.broadcast_to(array.reshape(channels, -1).T, (width, channels))


def by_angle(array: np.ndarray, per_angle: int) -> np.ndarray:
    return array.reshape(len(ANGLES), per_angle, *array.shape[1:])


_LOADED, _SAMPLED, _ASKED = {}, {}, {}


@pytest.fixture(autouse=True, scope="module")
def _release_the_bsdfs():
    """Free this module's ~60 BSDFs when it is done: Dr.Jit traces every live BSDF instance into
    each virtual call, so kept alive they would grow every later test's kernels."""
    yield
    import gc

    _LOADED.clear()
    _SAMPLED.clear()
    _ASKED.clear()
    gc.collect()


def load(name: str, d: dict | None = None):
    import mitsuba as mi

    if name not in _LOADED:
        _LOADED[name] = mi.load_dict(d if d is not None else CASES[name], parallel=False)
    return _LOADED[name]


def sampled(name: str, mode: str, d: dict | None = None) -> dict:
    """Per lobe: (mean (angles, 3), standard error (angles, 3), the world wo of every lane
    (angles, N, 3), the lanes that took the lobe with a weight > 0 (angles, N)) of the BSDF's own
    full sample() weight restricted to the lobe."""
    import mitsuba as mi

    key = (name, mode)
    if key not in _SAMPLED:
        bsdf = load(name, d)
        width = len(ANGLES) * N
        rng = np.random.default_rng(zlib.crc32(repr(key).encode()))  # fixed seeds, not hash()'s
        si = interaction(N)
        u1 = mi.Float(rng.random(width, dtype=np.float32))
        u2 = mi.Point2f(rng.random(width, dtype=np.float32), rng.random(width, dtype=np.float32))
        bs, weight = bsdf.sample(mi.BSDFContext(getattr(mi.TransportMode, mode)), si, u1, u2)
        weight = by_angle(lanes(weight, width, 3), N)
        kind = by_angle(lanes(bs.sampled_type, width).astype(np.uint32), N)
        took = by_angle(lanes(bs.pdf, width), N) > 0
        wo = by_angle(lanes(si.to_world(bs.wo), width, 3), N)
        result = {}
        for lobe, flag in zip(LOBES, (mi.BSDFFlags.DeltaReflection, mi.BSDFFlags.DeltaTransmission, mi.BSDFFlags.Null)):
            here = took & ((kind & np.uint32(int(flag))) != 0)
            x = np.where(here[..., None], weight, 0.0)
            carried = here & (weight > 0).any(axis=-1)  # lanes whose direction counts
            result[lobe] = (x.mean(axis=1), x.std(axis=1, ddof=1) / math.sqrt(N), wo, carried)
        _SAMPLED[key] = result
    return _SAMPLED[key]


def asked(name: str, mode: str, d: dict | None = None):
    """stock_response of the BSDF at one lane an angle, as numpy: {field: (angles, ...)}."""
    from whitted.bsdfs.response import stock_response

    import mitsuba as mi

    key = (name, mode)
    if key not in _ASKED:
        bsdf, width = load(name, d), len(ANGLES)
        r = stock_response(bsdf, interaction(1), True, getattr(mi.TransportMode, mode))
        _ASKED[key] = {
            "reflect": lanes(r.reflect_weight, width, 3),
            "refract": lanes(r.refract_weight, width, 3),
            "pass": lanes(r.pass_weight, width, 3),
            "reflect_dir": lanes(r.reflect_dir, width, 3),
            "refract_dir": lanes(r.refract_dir, width, 3),
            "albedo": lanes(r.albedo, width, 3),
            "shaded": lanes(r.shaded, width) > 0,
        }
    return _ASKED[key]


def side_rows(side: str) -> slice:
    return slice(0, 4) if side == "front" else slice(4, 8)


def mismatches(expected, mean, error, side: str, label: str) -> list[str]:
    """What differs by more than SIGMAS standard errors (plus SLACK) on ``side``, in words."""
    rows = side_rows(side)
    expected, mean, error = expected[rows], mean[rows], error[rows]
    bound = SIGMAS * error + SLACK * np.maximum(1.0, np.abs(expected))
    bad = np.abs(mean - expected) > bound
    return [
        f"{label} at {SIDES[side][i]:g} deg: asked {np.round(expected[i], 5)}, sampled "
        f"{np.round(mean[i], 5)} +- {np.round(error[i], 5)}"
        for i in range(len(SIDES[side]))
        if bad[i].any()
    ]


# ---- 1. The branch weights are the expectation of the BSDF's own sample() ----------------------


@pytest.mark.parametrize("name,side,mode", case_params(CASES))
def test_branch_weights_are_the_expectation_of_the_bsdfs_own_sample(name, side, mode, llvm):
    answer, measured = asked(name, mode), sampled(name, mode)
    problems = []
    for lobe in LOBES:
        mean, error, _, _ = measured[lobe]
        problems += mismatches(answer[lobe], mean, error, side, lobe)
    assert not problems, f"{name} ({mode}): " + "; ".join(problems)


@pytest.mark.parametrize("name,side,mode", case_params(CASES))
def test_branch_directions_are_the_directions_the_bsdf_samples(name, side, mode, llvm):
    answer, measured = asked(name, mode), sampled(name, mode)
    rows, wi = side_rows(side), np.asarray(ANGLES)
    straight_on = -np.stack([np.sin(np.radians(wi)), 0 * wi, np.cos(np.radians(wi))], axis=-1)
    problems = []
    for lobe, direction in (
        ("reflect", answer["reflect_dir"]),
        ("refract", answer["refract_dir"]),
        ("pass", straight_on),
    ):
        _, _, wo, took = measured[lobe]
        for i in range(*rows.indices(len(ANGLES))):
            if took[i].any():
                error = float(np.abs(wo[i][took[i]] - direction[i]).max())
                if error > DIRECTION_TOL:
                    problems.append(
                        f"{lobe} at {ANGLES[i]:g} deg: asked {np.round(direction[i], 5)}, "
                        f"sampled up to {error:.2g} away"
                    )
    assert not problems, f"{name} ({mode}): " + "; ".join(problems)


def test_the_checks_catch_a_wrong_weight(llvm):
    # The test can fail: a dielectric's refraction asked in Importance mode is not its Radiance
    # mode expectation (the 1/eta^2 = 0.444 factor entering glass).
    mean, error, _, _ = sampled("dielectric", "Radiance")["refract"]
    assert mismatches(asked("dielectric", "Importance")["refract"], mean, error, "front", "refract")


def test_radiance_mode_refraction_carries_the_eta_squared_factor(llvm):
    # Entering glass (eta 1.5) the radiance refracted is (1 - F) / eta^2, leaving it (1 - F) eta^2;
    # in Importance mode (the brief's) it is 1 - F both ways. Float32: 1e-6.
    radiance, importance = asked("dielectric", "Radiance"), asked("dielectric", "Importance")
    entering, leaving = [0, 1, 2], [4, 5]  # 0, 30, 60 deg in front; 180, 150 deg behind (120, 95: TIR)
    assert np.allclose(radiance["refract"][entering], importance["refract"][entering] / 2.25, rtol=1e-6)
    assert np.allclose(radiance["refract"][leaving], importance["refract"][leaving] * 2.25, rtol=1e-6)
    assert np.allclose(importance["refract"] + importance["reflect"], 1.0, atol=1e-6)  # lossless
    assert np.all(importance["refract"][[6, 7]] == 0.0) and np.all(importance["reflect"][[6, 7]] == 1.0)


# ---- 2. blendbsdf of a delta and a smooth lobe: the analytic mix -----------------------------


def blend_dict(name: str) -> dict:
    a, b, w = BLENDS[name]
    return blend(a, b, w)


@pytest.mark.parametrize("name,side,mode", case_params(BLENDS))
def test_blendbsdf_branches_are_the_mix_of_its_nested_bsdfs(name, side, mode, llvm):
    a, b, w = BLENDS[name]
    answer = asked(name, mode, blend_dict(name))
    first, second = sampled(name + ":a", mode, a), sampled(name + ":b", mode, b)
    problems = []
    for lobe in LOBES:
        mean = (1 - w) * first[lobe][0] + w * second[lobe][0]
        error = np.hypot((1 - w) * first[lobe][1], w * second[lobe][1])
        problems += mismatches(answer[lobe], mean, error, side, lobe)
    assert not problems, f"{name} ({mode}): " + "; ".join(problems)


def test_blendbsdf_full_sample_misweights_a_delta_lobe_mixed_with_a_smooth_one(llvm):
    """Why the cases above are compared with the mix and not with blendbsdf's own full sample().

    Mitsuba 3.9's blendbsdf (a = gold, b = diffuse, weight w = 0.3) weights a sample of the delta
    lobe as if it had a density, mixing in the smooth lobe's eval f and pdf p at the mirror
    direction: ((1 - w) R + w f) / ((1 - w) + w p), taken with probability 1 - w. Its expectation
    is then not the mix (1 - w) R: lower where the diffuse albedo is below R (red: 0.611 for
    0.677 head on), higher where it is above (blue: 0.258 for 0.227). Both are asserted, so that
    if Mitsuba fixes this the test fails, and the blends above can be compared directly.
    """
    import mitsuba as mi

    name, w = "blend_gold_diffuse", 0.3
    mean, error, _, _ = sampled(name, "Radiance", blend_dict(name))["reflect"]
    reflectance = sampled(name + ":a", "Radiance", GOLD)["reflect"][0]  # deterministic: R
    diffuse, si = load(name + ":b", DIFFUSE), interaction(1)
    mirror = mi.Vector3f(-si.wi.x, -si.wi.y, si.wi.z)
    f = lanes(diffuse.eval(mi.BSDFContext(), si, mirror), len(ANGLES), 3)
    p = lanes(diffuse.pdf(mi.BSDFContext(), si, mirror), len(ANGLES))[:, None]
    mitsubas = (1 - w) * ((1 - w) * reflectance + w * f) / ((1 - w) + w * p)
    front = slice(0, 4)
    assert np.all(np.abs(mean - mitsubas)[front] <= SIGMAS * error[front] + SLACK), (mean[front], mitsubas[front])
    mix, steep = (1 - w) * reflectance, slice(0, 3)  # at 85 deg p = cos/pi is too small to tell (0.005)
    assert np.all(np.abs(mean - mix)[steep][:, [0, 2]] > SIGMAS * error[steep][:, [0, 2]]), (mean[steep], mix[steep])


# ---- 3. The local term is eval() -------------------------------------------------------------

SMOOTH_CASES = [
    "plastic",
    "roughplastic",
    "roughconductor",
    "roughdielectric",
    "principled",
    "principled_glass",
    "phong_ours",
    "twosided_plastic",
    "twosided_two_gold_plastic",
    "blend_null_diffuse",
    "mask_plastic",
    "bumpmap_plastic",
    "normalmap_plastic",
    "passthrough_plastic",
    "passthrough_roughplastic",
    "passthrough_phong",
]
DELTA_ONLY = [name for name in CASES if name not in SMOOTH_CASES]


@pytest.mark.parametrize("name", DELTA_ONLY)
def test_a_bsdf_with_only_delta_lobes_has_no_local_term(name, llvm):
    from whitted.bsdfs.response import SMOOTH

    import mitsuba as mi

    assert not mi.has_flag(load(name).flags(), SMOOTH)
    for mode in MODES:
        answer = asked(name, mode)
        assert not answer["shaded"].any(), f"{name} ({mode}) is shaded at {np.asarray(ANGLES)[answer['shaded']]}"


GLOSSY_ALBEDO = 0.07  # the 4 x 4 quadrature of a glossy albedo against Monte Carlo: measured <= 5.5 %


@pytest.mark.parametrize("name", SMOOTH_CASES)
def test_a_bsdf_with_a_smooth_lobe_is_shaded_with_its_albedo(name, llvm):
    """albedo (what the ambient term lights) is eval_diffuse_reflectance where the BSDF has no
    glossy lobe (a mask's times its opacity: Mitsuba's mask returns its nested BSDF's unscaled),
    and otherwise the directional albedo of its smooth lobes at wi: the mean weight of its own
    sample() restricted to them (N lanes), within GLOSSY_ALBEDO of the largest channel."""
    from whitted.bsdfs.response import SMOOTH

    import drjit as dr
    import mitsuba as mi

    bsdf = load(name)
    glossy = mi.has_flag(bsdf.flags(), mi.BSDFFlags.Glossy)
    for mode in MODES:
        answer = asked(name, mode)
        assert answer["shaded"].all(), f"{name} ({mode}) unshaded at {np.asarray(ANGLES)[~answer['shaded']]}"
        if not glossy:
            albedo = lanes(bsdf.eval_diffuse_reflectance(interaction(1)), len(ANGLES), 3)
            albedo = 0.3 * albedo if name == "mask_plastic" else albedo
            assert np.allclose(answer["albedo"], albedo, rtol=1e-6, atol=0), (answer["albedo"], albedo)
            continue
        si = interaction(N)
        sampler = mi.load_dict({"type": "independent"})
        sampler.seed(zlib.crc32(name.encode()), dr.width(si.wi))
        ctx = mi.BSDFContext(getattr(mi.TransportMode, mode), int(SMOOTH))
        sample, weight = bsdf.sample(ctx, si, sampler.next_1d(), sampler.next_2d())
        weights = lanes(dr.select(sample.pdf > 0, weight, 0.0), dr.width(si.wi), 3)
        albedo = weights.reshape(len(ANGLES), N, 3).mean(axis=1)
        scale = max(albedo.max(), 1e-3)
        assert np.all(np.abs(answer["albedo"] - albedo) <= GLOSSY_ALBEDO * scale), (
            name,
            mode,
            answer["albedo"],
            albedo,
        )
    assert answer["albedo"].max() > 0.05  # not all 0: the comparisons above can fail


@pytest.mark.parametrize("name", SMOOTH_CASES)
def test_the_ambient_albedo_is_a_reflectance_at_most_one(name, llvm):
    # The ambient term is ambient x albedo: an albedo over 1 makes a surface under ambient light
    # alone brighter than a white one (float32: 1e-6). Importance mode: in Radiance mode light
    # leaving glass is compressed by eta^2, a gain of radiance that is no reflectance.
    albedo = asked(name, "Importance")["albedo"]
    assert np.all((albedo >= 0) & (albedo <= 1 + 1e-6)), f"{name} albedo {albedo.max(axis=1)}"


def test_a_bumpmap_around_a_mask_is_refused_in_one_line(tmp_path, llvm):
    from whitted import load_file
    from whitted.errors import WhittedError

    bsdf = (
        f'<bsdf type="bumpmap"><float name="scale" value="0.2"/><texture type="bitmap" name="height">'
        f'<string name="filename" value="{BUMPS}"/><boolean name="raw" value="true"/></texture>'
        f'<bsdf type="mask"><bsdf type="conductor"/></bsdf></bsdf>'
    )
    path = write_scene(
        tmp_path, scene_xml(f'<shape type="sphere"><point name="center" x="0" y="0" z="-3"/>{bsdf}</shape>')
    )
    with pytest.raises(WhittedError) as refusal:
        load_file(path)
    message = str(refusal.value)
    assert "\n" not in message and '<bsdf type="bumpmap">' in message and "mask" in message, message


def light_directions():
    """Unit world directions toward a light, over both hemispheres (every 15 deg, 4 azimuths)."""
    theta, phi = np.meshgrid(np.radians(np.arange(5, 180, 15)), np.radians([0, 60, 135, 250]))
    theta, phi = theta.ravel(), phi.ravel()
    return np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)], axis=-1)


@pytest.mark.parametrize("name", SMOOTH_CASES + ["conductor_gold", "dielectric"])
def test_the_local_term_is_the_bsdfs_eval(name, llvm):
    from whitted.bsdfs.response import local_eval_of

    import drjit as dr
    import mitsuba as mi

    bsdf = load(name)
    lights = light_directions()
    per = len(lights)
    si = interaction(per)
    wo = np.tile(lights, (len(ANGLES), 1)).astype(np.float32)
    wo_world = mi.Vector3f(wo[:, 0], wo[:, 1], wo[:, 2])
    ours = lanes(local_eval_of(bsdf, si, True, wo_world), dr.width(si.wi), 3)
    theirs = lanes(bsdf.eval(mi.BSDFContext(), si, si.to_local(wo_world)), dr.width(si.wi), 3)
    assert np.array_equal(ours, theirs)
    if name in SMOOTH_CASES:  # a smooth lobe lights something (else the check above proves nothing)
        assert (ours > 0).any()
    else:  # delta lobes only: eval is 0 everywhere, the light reaches them through branches only
        assert not ours.any()


def test_a_rough_dielectric_has_a_local_term_and_no_branch(llvm):
    for mode in MODES:
        answer = asked("roughdielectric", mode)
        assert answer["shaded"].all()
        for lobe in LOBES:
            assert not answer[lobe].any(), f"roughdielectric {mode} has a {lobe} branch {answer[lobe]}"


def test_a_rough_glass_pane_lit_from_behind_renders_eval_and_casts_no_secondary_ray(tmp_path, llvm):
    """Through the integrator: the camera at z = 2 sees a rough-glass pane (z = 0, alpha 0.5) lit by
    a point light behind it at (0.1, 0.05, -1): the centre pixel is eval(wi = +z, wo toward the light) x I / d^2
    (Mitsuba's units, max_depth 6, no ambient), and no reflected or refracted ray is cast."""
    from whitted.render import render_file

    import drjit as dr
    import mitsuba as mi

    body = """
    <emitter type="point"><point name="position" x="0.1" y="0.05" z="-1"/><rgb name="intensity" value="5"/></emitter>
    <shape type="rectangle"><transform name="to_world"><scale value="3"/></transform>
        <bsdf type="roughdielectric"><float name="alpha" value="0.5"/><float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1"/></bsdf></shape>"""
    xml = scene_xml(
        body,
        integrator='<string name="units" value="mitsuba"/>',
        width=1,
        height=1,
        fov=1.0,
        origin="0, 0, 2",
        target="0, 0, 0",
    )
    path = write_scene(tmp_path, xml)
    image, stats = render_file(path)
    light = np.array([0.1, 0.05, -1.0])
    d2 = float(light @ light)
    si = dr.zeros(mi.SurfaceInteraction3f, 1)
    si.wi, si.n = mi.Vector3f(0, 0, 1), mi.Normal3f(0, 0, 1)
    si.sh_frame = mi.Frame3f(si.n)
    wo = light / math.sqrt(d2)
    pane = load("rough_pane", ROUGH_GLASS | {"alpha": 0.5})
    value = np.asarray(pane.eval(mi.BSDFContext(), si, mi.Vector3f(*map(float, wo))), dtype=np.float64).ravel()
    expected = value * 5.0 / d2
    assert expected.min() > 0.01  # transmitted light from behind: a real local term
    # float32 hit point and shadow-ray direction at a 1-degree, 1-pixel camera: 1e-5 relative
    assert np.allclose(np.asarray(image, dtype=np.float64)[0, 0, :3], expected, rtol=1e-5), (image, expected)
    assert stats.rays["reflected"] == 0 and stats.rays["refracted"] == 0, stats.rays
