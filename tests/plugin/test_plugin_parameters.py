"""``params.update()`` checks what the XML loader checks, for every parameter our plugins expose.

A value the constructor would refuse (a transmittance of 1.5, a reflectivity of 2, a negative
colour, an exponent or a scale of 0, a NaN anywhere, a planar mapping squashed to nothing) is
refused by the plugin's ``parameters_changed`` with one `PluginParameterError` line naming the
plugin, its id and the parameter; and the plugin keeps the values it had: the parameter reads
back as before, and the next render is bit for bit the render before the refused update.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import every_plugin, scene_xml, write_scene

NAN, INF = math.nan, math.inf


pytestmark = pytest.mark.usefixtures("variant_put_back")  # each test sets its variants


def nan_image(old):
    return type(old)(np.full(old.shape, np.nan, dtype=np.float32))


# key -> [(refused value, or a function of the old value; words the one line must hold)]
REFUSED = {
    "shiny.diffuse_reflectance.value": [([-1.0, 0.5, 0.5], "must not be negative"), ([NAN, 0.5, 0.5], "finite")],
    "shiny.specular_reflectance": [([-0.5] * 3, "must not be negative"), ([INF] * 3, "finite")],
    "shiny.exponent": [(0.0, "must be > 0"), (-3.0, "must be > 0"), (NAN, "finite")],
    "shiny.reflectivity": [([2.0] * 3, "[0, 1]"), ([0.5, -0.5, 0.5], "[0, 1]")],
    "window.transmittance.value": [([1.5] * 3, "[0, 1]"), ([-0.1, 0.5, 0.5], "[0, 1]")],
    "window.nested.diffuse_reflectance.value": [([0.2, -1.0, 0.2], "must not be negative")],
    "window.nested.specular_reflectance": [([-1.0] * 3, "must not be negative")],
    "window.nested.exponent": [(0.0, "must be > 0")],
    "window.nested.reflectivity": [([1.5] * 3, "[0, 1]")],
    "wall.diffuse_reflectance.color0": [([-1.0] * 3, "must not be negative")],
    "wall.diffuse_reflectance.color1": [([NAN] * 3, "finite")],
    "wall.diffuse_reflectance.scale": [(0.0, "must be > 0"), (-1.0, "must be > 0"), (NAN, "finite")],
    "floor.diffuse_reflectance.min": [([NAN, 0.0], "finite"), ([1.0, -3.0], "must differ")],
    "floor.diffuse_reflectance.max": [([-1.0, -5.0], "must differ"), ([INF, -3.0], "finite")],
    "floor.diffuse_reflectance.image.data": [(nan_image, "finite in every texel")],
    "globe.diffuse_reflectance.image.data": [(nan_image, "finite in every texel")],
}
NOT_OURS = ("image.to_uv",)  # Mitsuba's bitmap's own transform
PLUGIN = {
    "shiny": "phong 'shiny'",
    "window": "passthrough 'window'",
    "window.nested": "phong",
    "wall.diffuse_reflectance": "checker3d",
    "floor.diffuse_reflectance": "planar",
    "globe.diffuse_reflectance": "spheremap",
}
CASES = [(key, value, words) for key, refusals in REFUSED.items() for value, words in refusals]


def ids(case) -> str:
    key, value, _ = case
    return f"{key}={'nan image' if callable(value) else value}"


@pytest.fixture
def image_file(tmp_path):
    """A float32 image (an EXR), so that its texels can be set to NaN (8-bit ones cannot)."""
    import mitsuba as mi

    ramp = np.linspace(0.1, 0.9, 8 * 8 * 3, dtype=np.float32).reshape(8, 8, 3)
    path = tmp_path / "image.exr"
    mi.Bitmap(ramp).write(str(path))
    return path


@pytest.fixture
def scene(tmp_path, image_file, llvm):
    from whitted import load_file

    return load_file(write_scene(tmp_path, scene_xml(every_plugin(image_file, image_file), width=16, height=16)))


def render(scene) -> np.ndarray:
    import mitsuba as mi

    return np.array(mi.render(scene), dtype=np.float32)


def as_value(old, value):
    return value(old) if callable(value) else type(old)(value)


def signature(params, key: str) -> tuple[str, str]:
    """(our plugin's class, the parameter's name below it): "floor.diffuse_reflectance.min" ->
    ("Planar", "min"), "shiny.diffuse_reflectance.value" -> ("Phong", "diffuse_reflectance.value")."""
    from whitted.plugin.classes import is_plugin

    node, depth = params.properties[key][2], 1
    while not is_plugin(node):
        node, depth = params.hierarchy[node][0], depth + 1
    return type(node).__name__, ".".join(key.split(".")[-depth:])


def test_every_parameter_our_plugins_expose_has_its_refusals_tested(scene):
    import mitsuba as mi

    params = mi.traverse(scene)
    exposed = {
        signature(params, key)
        for key in params.keys()
        if key.split(".")[0] in ("shiny", "window", "wall", "floor", "globe") and not key.endswith(NOT_OURS)
    }
    # phong 4 (kd's value, ks, exponent, reflectivity), passthrough 1, checker3d 3, planar 3, spheremap 1
    assert len(exposed) == 12
    assert exposed == {signature(params, key) for key in REFUSED}


@pytest.mark.parametrize("key, value, words", CASES, ids=[ids(c) for c in CASES])
def test_an_update_the_xml_would_refuse_is_refused_in_one_line_and_changes_nothing(key, value, words, scene):
    from whitted.plugin.params import PluginParameterError

    import mitsuba as mi

    before = render(scene)
    params = mi.traverse(scene)
    old = params[key]
    kept = np.array(old, dtype=np.float64).copy()
    params[key] = as_value(old, value)
    with pytest.raises(PluginParameterError) as refusal:
        params.update()
    message = str(refusal.value)
    owner, name = next(
        (owner, key[len(owner) + 1 :]) for owner in sorted(PLUGIN, key=len, reverse=True) if key.startswith(owner + ".")
    )
    assert "\n" not in message and message.startswith(f"{PLUGIN[owner]}: parameter '")
    assert name.split(".")[0] in message and words in message, message
    np.testing.assert_array_equal(np.array(mi.traverse(scene)[key], dtype=np.float64), kept)
    assert np.array_equal(render(scene), before)  # bit for bit: no refused value reaches the render


def test_a_refused_update_leaves_the_plugin_open_to_a_good_one(scene):
    from whitted.plugin.params import PluginParameterError

    import mitsuba as mi

    before = render(scene)
    params = mi.traverse(scene)
    params["window.transmittance.value"] = mi.Color3f(1.5)
    with pytest.raises(PluginParameterError):
        params.update()
    params = mi.traverse(scene)
    params["window.transmittance.value"] = mi.Color3f(0.9)
    params.update()
    after = render(scene)
    assert np.abs(after - before).max() > 1e-2  # the see-through sphere is clearer
    assert np.all(after >= 0)


def test_a_transmittance_above_one_no_longer_renders_negative_pixels(scene):
    """The issue's case: clear_green.transmittance 1.5 was taken, and the image had negative
    pixels (1 - T < 0 on the nested surface)."""
    from whitted.plugin.params import PluginParameterError

    import mitsuba as mi

    params = mi.traverse(scene)
    params["window.transmittance.value"] = mi.Color3f(1.5)
    with pytest.raises(PluginParameterError, match="passthrough 'window': parameter 'transmittance.value'"):
        params.update()
    assert render(scene).min() >= 0


def test_scalar_rgb_refuses_and_restores_too(tmp_path, image_file):
    import whitted
    from whitted import load_file
    from whitted.plugin.params import PluginParameterError

    import mitsuba as mi

    whitted.register("scalar_rgb")
    scene = load_file(write_scene(tmp_path, scene_xml(every_plugin(image_file, image_file), width=8, height=8)))
    params = mi.traverse(scene)
    params["shiny.reflectivity"] = mi.Color3f(2.0)
    with pytest.raises(PluginParameterError, match="reflectivity"):
        params.update()
    assert list(mi.traverse(scene)["shiny.reflectivity"]) == [float(np.float32(0.2))] * 3  # as loaded


@pytest.mark.parametrize(
    "key, value, xml",
    [
        (
            "wall.diffuse_reflectance.color1",
            [0.1, 0.2, 0.9],
            ('<rgb name="color1" value="0.6, 0.5, 0.3"/>', '<rgb name="color1" value="0.1, 0.2, 0.9"/>'),
        ),
        (
            "shiny.reflectivity",
            [0.9, 0.3, 0.1],
            ('<rgb name="reflectivity" value="0.2"/>', '<rgb name="reflectivity" value="0.9, 0.3, 0.1"/>'),
        ),
    ],
)
def test_in_a_spectral_variant_an_update_is_upsampled_again_as_a_fresh_load_would(
    key, value, xml, tmp_path, image_file
):
    """Our plugins keep the RGB the user wrote (what mi.traverse shows in every variant) and
    upsample it again on each update. Measured: the updated render equals the fresh load's
    exactly (16x16, 4 spp)."""
    import warnings

    import whitted
    from whitted import load_file

    import mitsuba as mi

    whitted.register("llvm_ad_spectral")
    text = scene_xml(every_plugin(image_file, image_file), width=16, height=16)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # the unjittered sampler's wavelengths
        scene = load_file(write_scene(tmp_path, text))
        before = render(scene)
        params = mi.traverse(scene)
        assert type(params[key]).__name__ == "Color3f"
        params[key] = mi.Color3f(value)
        params.update()
        after = render(scene)
        fresh = render(load_file(write_scene(tmp_path, text.replace(*xml), "fresh.xml")))
    assert np.abs(after - before).max() > 1e-2
    assert np.array_equal(after, fresh)
