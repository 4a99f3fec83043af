"""The passengers of the whitted integrator's walk (`whitted.integrators.passengers`) ride without
steering it: with the layers, the footprints or the recorder aboard, the image and the rays cast
are those of the walk without them, to the last bit, and each passenger's own result is there."""

from __future__ import annotations

import numpy as np

from conftest import SCENES


def load(name: str, variant: str, size: int):
    import whitted

    whitted.register(variant)
    return whitted.load_file(SCENES / name, width=size, height=size)


def test_layers_aboard_change_no_radiance_and_no_ray(llvm):
    import drjit as dr
    import mitsuba as mi

    scene = load("brief.xml", "llvm_ad_rgb", 24)
    plain_integrator = scene.integrator()
    layered = mi.load_dict({**plain_integrator.settings(), "layers": True})
    ray = camera_rays(scene, 24)
    results = []
    for integrator in (plain_integrator, layered):
        integrator.prepare(scene)
        sampler = scene.sensors()[0].sampler().clone()
        sampler.seed(0, 24 * 24)
        radiance, _, layers = integrator.walk(scene, sampler, ray, mi.Bool(True), with_rate=False)
        dr.eval(radiance, layers)
        results.append((np.asarray(radiance), layers, integrator.ray_counts()))
    (plain, no_layers, rays), (radiance, layers, layered_rays) = results
    assert no_layers is None and len(layers) == len(layered.aov_names()) // 3 > 1
    assert np.array_equal(radiance, plain)
    assert layered_rays == rays and rays["reflected"] > 0
    assert np.allclose(sum(np.asarray(layer) for layer in layers), plain, rtol=1e-6, atol=1e-7)


def camera_rays(scene, side: int):
    """One ray with differentials through each pixel's centre of a side x side film."""
    import drjit as dr
    import mitsuba as mi

    index = dr.arange(mi.UInt32, side * side)
    position = (mi.Point2f(mi.Float(index % side), mi.Float(index // side)) + 0.5) / side
    ray, _ = scene.sensors()[0].sample_ray_differential(0.0, 0.5, position, mi.Point2f(0.5))
    ray.scale_differential(1.0)
    return ray


def test_footprints_aboard_change_no_radiance_and_measure_the_texture_rate(llvm):
    import drjit as dr
    import mitsuba as mi

    scene = load("stages/06_floor_texture.xml", "llvm_ad_rgb", 32)
    integrator = scene.integrator()
    integrator.prepare(scene)
    ray = camera_rays(scene, 32)
    sampler = scene.sensors()[0].sampler().clone()
    sampler.seed(0, 32 * 32)
    plain, _, _ = integrator.walk(scene, sampler, ray, mi.Bool(True), with_rate=False)
    measured, rate, _ = integrator.walk(scene, sampler, ray, mi.Bool(True), with_rate=True)
    dr.eval(plain, measured, rate)
    assert np.array_equal(np.asarray(plain), np.asarray(measured))
    rate = np.asarray(rate)
    assert rate.shape == (32 * 32,) and (rate > 0).mean() > 0.2  # the floor covers most of the image


def test_the_recorder_aboard_changes_no_pixel_and_records_every_camera_ray():
    from whitted.integrators.recording import RayTree

    import mitsuba as mi

    scene = load("stages/13_tinted_shadows.xml", "scalar_rgb", 4)
    integrator = scene.integrator()
    plain = np.asarray(mi.render(scene), dtype=np.float32)
    rays = integrator.ray_counts()
    recorder = RayTree()
    integrator.recorder = recorder
    try:
        recorded = np.asarray(mi.render(scene), dtype=np.float32)
    finally:
        integrator.recorder = None
    assert np.array_equal(recorded, plain)
    assert integrator.ray_counts() == rays
    spp = scene.sensors()[0].sampler().sample_count()
    assert len(recorder.roots) == 4 * 4 * spp
