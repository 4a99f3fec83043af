"""The BSDFs as Mitsuba sees them: sampling against pdf (Mitsuba's own chi^2 harness) and energy.

Each case is the test Mitsuba's own BSDF tests run (mitsuba.chi2.ChiSquareTest over a
SphericalDomain): a million sampled directions binned against the integral of ``pdf`` over each
bin, at a 1 % significance level shared by all cases (Sidak). Samples of a delta lobe (the mirror,
the pass-through null lobe) count as weight 0: ``pdf`` excludes them, as Mitsuba's convention is,
so both sides then integrate to 1 minus the delta lobes' probability. The furnace test measures
the albedo (the mean sampled weight) against a quadrature of ``eval``; both catch a BSDF whose
``pdf`` is not the density it samples (the deliberately wrong BSDFs at the end).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

ANGLES = (0, 45, 80, 89, 135)  # incident angle from the normal; 135: the back side
EXPONENTS = (1, 20, 1000)
MIXES = ((0.5, 0.5, 0.0), (0.9, 0.1, 0.0), (0.1, 0.8, 0.1), (0.3, 0.3, 0.4))  # kd, ks, reflectivity
PHONG_CASES = [(a, e, m) for a in ANGLES for e in EXPONENTS for m in MIXES]
PASSTHROUGH_CASES = [(a, nested) for a in (0, 60, 89, 135) for nested in ("phong", "diffuse")]
TEST_COUNT = len(PHONG_CASES) + len(PASSTHROUGH_CASES)
SIGNIFICANCE = 0.01


def incident(angle_deg: float):
    import mitsuba as mi

    t = math.radians(angle_deg)
    return mi.Vector3f(math.sin(t), 0.0, math.cos(t))


def to_equator(v):
    """A fixed rotation taking local +y to the pole of the spherical domain: every lobe of an
    incident direction in the x-z plane then lies on the domain's equator, where its bins are
    not slivers (a 1000-exponent lobe at the pole is narrower than the pole's bins)."""
    import mitsuba as mi

    return mi.Vector3f(v.z, v.x, v.y)


def from_equator(v):
    import mitsuba as mi

    return mi.Vector3f(v.y, v.z, v.x)


def adapter(bsdf, wi):
    """(sample, pdf) functions for ChiSquareTest: ``bsdf`` seen from ``wi``, delta lobes as weight 0."""
    import drjit as dr
    import mitsuba as mi

    def interaction(n):
        si = dr.zeros(mi.SurfaceInteraction3f, n)
        si.wi = wi
        si.uv = mi.Point2f(0.5, 0.5)
        return si

    def sample(u):
        bs, weight = bsdf.sample(mi.BSDFContext(), interaction(dr.width(u)), u[0], mi.Point2f(u[1], u[2]))
        delta = mi.has_flag(bs.sampled_type, mi.BSDFFlags.Delta) | mi.has_flag(bs.sampled_type, mi.BSDFFlags.Null)
        return to_equator(bs.wo), dr.select(dr.all(weight == 0) | delta, 0.0, 1.0)

    def pdf(wo):
        return bsdf.pdf(mi.BSDFContext(), interaction(dr.width(wo)), from_equator(wo))

    return sample, pdf


def chi2(bsdf, angle: float, seed: int = 0):
    """The chi^2 test of ``bsdf`` at ``angle``: (accepted, p-value, messages)."""
    from mitsuba.chi2 import ChiSquareTest, SphericalDomain

    sample, pdf = adapter(bsdf, incident(angle))
    test = ChiSquareTest(
        SphericalDomain(), sample, pdf, sample_dim=3, sample_count=1_000_000, res=101, ires=8, seed=seed
    )
    accepted = test.run(SIGNIFICANCE, test_count=TEST_COUNT, quiet=True)
    return accepted, test.p_value, test.messages


def phong(kd, ks, reflectivity, exponent, kind="phong"):
    import mitsuba as mi

    return mi.load_dict(
        {
            "type": kind,
            "diffuse_reflectance": kd,
            "specular_reflectance": ks,
            "reflectivity": reflectivity,
            "exponent": exponent,
        }
    )


@pytest.mark.parametrize("angle,exponent,mix", PHONG_CASES)
def test_phong_samples_the_density_its_pdf_gives(angle, exponent, mix, llvm):
    accepted, p_value, messages = chi2(phong(*mix, exponent), angle)
    assert accepted, f"p = {p_value:.3g}: {messages}"


@pytest.mark.parametrize("angle,nested", PASSTHROUGH_CASES)
def test_passthrough_samples_the_density_its_pdf_gives(angle, nested, llvm):
    import mitsuba as mi

    inner = (
        {"type": "phong", "diffuse_reflectance": 0.4, "specular_reflectance": 0.4, "exponent": 30, "reflectivity": 0.2}
        if nested == "phong"
        else {"type": "diffuse"}
    )
    bsdf = mi.load_dict({"type": "passthrough", "transmittance": [0.2, 0.6, 0.4], "bsdf": inner})
    accepted, p_value, messages = chi2(bsdf, angle)
    assert accepted, f"p = {p_value:.3g}: {messages}"


# ---- Energy: the white furnace ------------------------------------------------------------------

FURNACE_SAMPLES = 1 << 20


def sampled_albedo(bsdf, angle: float) -> tuple[np.ndarray, np.ndarray]:
    """(mean sampled weight per channel, its standard error): the albedo by Monte Carlo."""
    import drjit as dr
    import mitsuba as mi

    rng = mi.PCG32(FURNACE_SAMPLES)
    si = dr.zeros(mi.SurfaceInteraction3f, FURNACE_SAMPLES)
    si.wi = incident(angle)
    _, weight = bsdf.sample(
        mi.BSDFContext(), si, rng.next_float32(), mi.Point2f(rng.next_float32(), rng.next_float32())
    )
    weight = np.array(weight, dtype=np.float64)  # (3, N)
    return weight.mean(axis=1), weight.std(axis=1) / math.sqrt(FURNACE_SAMPLES)


def integrated_albedo(bsdf, angle: float, mirror: float, side: int = 2048) -> np.ndarray:
    """The albedo by quadrature: eval (f cos) over the sphere, plus the mirror lobe's weight.

    The grid is polar around the mirror direction r with cos(a) = 1 - 2 s^2 (s uniform in [0, 1],
    d omega = 4 s ds d phi, midpoint rule): its rings are finest where a 1000-exponent lobe is.
    """
    import drjit as dr
    import mitsuba as mi

    s, v = np.meshgrid((np.arange(side) + 0.5) / side, (np.arange(side) + 0.5) / side)
    s, phi = s.ravel(), 2 * np.pi * v.ravel()
    cos_a = 1 - 2 * s**2
    sin_a = np.sqrt(np.maximum(0.0, 1 - cos_a**2))
    wi = incident(angle)
    frame = mi.Frame3f(mi.Vector3f(-wi.x, -wi.y, wi.z))  # the mirror direction, either side
    wo = frame.to_world(mi.Vector3f(sin_a * np.cos(phi), sin_a * np.sin(phi), cos_a))
    si = dr.zeros(mi.SurfaceInteraction3f, dr.width(wo))
    si.wi = wi
    value = np.array(bsdf.eval(mi.BSDFContext(), si, wo), dtype=np.float64)  # (3, N)
    return (value * 4 * s).sum(axis=1) * (1.0 / side) * (2 * np.pi / side) + mirror


FURNACE_CASES = [
    (a, e, m)
    for a in (0, 45, 80)
    for e in (1, 20, 1000)
    for m in ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.5, 0.5, 0.0), (0.2, 0.3, 0.5))
]


@pytest.mark.parametrize("angle,exponent,mix", FURNACE_CASES)
def test_furnace_albedo_is_at_most_one_and_matches_the_integral_of_eval(angle, exponent, mix, llvm):
    kd, ks, reflectivity = mix  # kd + ks + reflectivity = 1 in every case
    bsdf = phong(kd, ks, reflectivity, exponent)
    albedo, error = sampled_albedo(bsdf, angle)
    expected = integrated_albedo(bsdf, angle, reflectivity)
    assert np.all(albedo <= 1.0 + 4 * error + 1e-6), (albedo, error)
    # Monte Carlo error (4 sigma) plus the quadrature's own (about 1e-3 for the sharpest lobe)
    assert np.allclose(albedo, expected, atol=4 * error.max() + 2e-3), (albedo, expected, error)
    if angle == 0:  # head on, the whole highlight lobe is above the surface: exactly the sum
        assert np.allclose(albedo, 1.0, atol=4 * error.max() + 1e-6), albedo


def test_furnace_albedo_of_the_brief_materials_is_scaled_to_one(llvm):
    """kd + ks + reflectivity = 1.95 (the brief's mirror sphere): the physically based model
    scales every lobe by 1 / 1.95, so its albedo head on is 1, not 1.95."""
    albedo, error = sampled_albedo(phong(0.15, 1.0, 0.8, 50), 0)
    assert np.allclose(albedo, 1.0, atol=4 * error.max() + 1e-6), albedo


# ---- The same tests catch a pdf that is not the sampled density ---------------------------------


@pytest.fixture
def wrong_bsdfs(llvm):
    """Copies of phong and passthrough whose pdf is deliberately wrong, registered under new names."""
    from whitted.plugin.classes import plugin_class

    import drjit as dr
    import mitsuba as mi

    class PhongWithTheLobesNormalisation(plugin_class("phong")):
        def glossy_pdf(self, cos_alpha):  # (e + 2) / 2pi: the BRDF's constant, not the warp's
            return (self.exponent + 2.0) * dr.inv_two_pi * dr.power(dr.maximum(cos_alpha, 0.0), self.exponent)

    class PassthroughWithoutTheNullShare(plugin_class("passthrough")):
        def pdf(self, ctx, si, wo, active=True):  # forgets the (1 - p_null) factor
            return self.nested.pdf(ctx, si, wo, active)

    mi.register_bsdf("phong_wrong_pdf", lambda props: PhongWithTheLobesNormalisation(props))
    mi.register_bsdf("passthrough_wrong_pdf", lambda props: PassthroughWithoutTheNullShare(props))
    return "phong_wrong_pdf", "passthrough_wrong_pdf"


@pytest.mark.parametrize("exponent", (1, 20))
def test_chi2_rejects_a_phong_whose_pdf_is_the_lobes_normalisation(exponent, wrong_bsdfs):
    accepted, p_value, _ = chi2(phong(0.2, 0.8, 0.0, exponent, kind=wrong_bsdfs[0]), 30)
    assert not accepted and p_value < 1e-6


def test_chi2_rejects_a_passthrough_whose_pdf_ignores_the_null_lobe(wrong_bsdfs):
    import mitsuba as mi

    bsdf = mi.load_dict({"type": wrong_bsdfs[1], "transmittance": 0.5, "bsdf": {"type": "diffuse"}})
    accepted, p_value, _ = chi2(bsdf, 30)
    assert not accepted


def test_furnace_catches_a_phong_whose_pdf_is_the_lobes_normalisation(wrong_bsdfs):
    bsdf = phong(0.0, 1.0, 0.0, 1, kind=wrong_bsdfs[0])
    albedo, error = sampled_albedo(bsdf, 0)
    expected = integrated_albedo(bsdf, 0, 0.0)
    assert not np.allclose(albedo, expected, atol=4 * error.max() + 2e-3)
    assert np.allclose(albedo, expected * 2 / 3, atol=4 * error.max() + 2e-3)  # (e+1)/(e+2), e = 1


def test_phong_flags_follow_its_parameters(llvm):
    import mitsuba as mi

    F = mi.BSDFFlags

    def lobes(**values):
        bsdf = mi.load_dict({"type": "phong", **values})
        return {
            flag
            for flag in (F.DiffuseReflection, F.GlossyReflection, F.DeltaReflection)
            if mi.has_flag(bsdf.flags(), flag)
        }

    assert lobes() == {F.DiffuseReflection, F.GlossyReflection}
    assert lobes(specular_reflectance=0.0) == {F.DiffuseReflection}
    assert lobes(reflectivity=0.5) == {F.DiffuseReflection, F.GlossyReflection, F.DeltaReflection}
    assert lobes(diffuse_reflectance=0.0, specular_reflectance=0.0, reflectivity=1.0) == {F.DeltaReflection}
