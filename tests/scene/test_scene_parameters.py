"""Parameters as Mitsuba exposes them: mi.traverse, params.update(), and gradients.

A Mitsuba user edits a loaded scene through ``mi.traverse(scene)`` and ``params.update()``, and
optimises it with a differentiable integrator (``prb``). Our plugins must take part in both.
"""

from __future__ import annotations

import numpy as np
import pytest

from conftest import SCENES, every_plugin, scene_xml, write_scene

PLUGINS = scene_xml(
    every_plugin(
        SCENES / "textures" / "floor.png",
        SCENES / "textures" / "globe.png",
        '<bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.5, 0.2"/></bsdf>',
    ),
    width=32,
    height=32,
)

EXPOSED = {  # key -> (type name, differentiable, discontinuous)
    "shiny.diffuse_reflectance.value": ("Color3f", True, False),
    "shiny.specular_reflectance": ("Color3f", True, False),
    "shiny.exponent": ("Float", True, False),
    "shiny.reflectivity": ("Color3f", True, False),
    "window.transmittance.value": ("Color3f", True, False),
    "window.nested.reflectance.value": ("Color3f", True, False),
    "wall.diffuse_reflectance.color0": ("Color3f", True, False),
    "wall.diffuse_reflectance.color1": ("Color3f", True, False),
    "wall.diffuse_reflectance.scale": ("Float", True, True),
    "floor.diffuse_reflectance.min": ("Point2f", True, False),
    "floor.diffuse_reflectance.max": ("Point2f", True, False),
}
IMAGES = ("floor.diffuse_reflectance.image.data", "globe.diffuse_reflectance.image.data")


@pytest.fixture
def scene(tmp_path, llvm):
    from whitted import load_file

    return load_file(write_scene(tmp_path, PLUGINS))


def render(scene, **kwargs):
    import mitsuba as mi

    return np.array(mi.render(scene, **kwargs), dtype=np.float64)


def test_traverse_lists_every_parameter_of_our_plugins_with_its_flags(scene):
    import mitsuba as mi

    params = mi.traverse(scene)
    for key, (kind, differentiable, discontinuous) in EXPOSED.items():
        assert key in params, (
            f"{key} not exposed; have {[k for k in params.keys() if k.split('.')[0] in ('shiny', 'window', 'wall', 'floor', 'globe')]}"
        )
        flags = params.flags(key)
        assert type(params[key]).__name__ == kind, (key, type(params[key]).__name__)
        assert ((flags & mi.ParamFlags.NonDifferentiable) == 0) == differentiable, key
        assert ((flags & mi.ParamFlags.Discontinuous) != 0) == discontinuous, key
    for key in IMAGES:  # the bitmap's own parameter (its flags are Mitsuba's: 8-bit data is not differentiable)
        assert key in params and type(params[key]).__name__.startswith("TensorX")


# Each change, and a pixel (row, column) that it must change (the rest may change too).
CHANGES = [
    ("shiny.diffuse_reflectance.value", [0.9, 0.1, 0.1], (16, 7)),
    ("shiny.specular_reflectance", [0.0, 0.0, 0.0], None),
    ("shiny.exponent", 2.0, None),
    ("shiny.reflectivity", [0.0, 0.0, 0.0], None),
    ("window.transmittance.value", [0.9, 0.9, 0.9], (16, 23)),
    ("wall.diffuse_reflectance.color1", [0.0, 0.0, 1.0], None),
    ("wall.diffuse_reflectance.scale", 0.25, None),
    ("floor.diffuse_reflectance.max", [3.0, 1.0], None),
]


@pytest.mark.parametrize("key,value,pixel", CHANGES, ids=[c[0] for c in CHANGES])
def test_params_update_changes_the_next_render_as_a_fresh_load_would(key, value, pixel, scene, tmp_path):
    """The updated scene renders what a scene written with the new value renders."""
    from whitted import load_file

    import mitsuba as mi

    before = render(scene)
    params = mi.traverse(scene)
    params[key] = type(params[key])(value)
    params.update()
    after = render(scene)
    assert np.abs(after - before).max() > 1e-3, "the render did not change"
    if pixel is not None:
        assert np.abs(after[pixel] - before[pixel]).max() > 1e-3
    # The same value written into the XML and loaded afresh: the same image.
    written = edited_xml(key, value)
    fresh = render(load_file(write_scene(tmp_path, written, "fresh.xml")))
    assert np.abs(after - fresh).max() < 1e-6


def edited_xml(key: str, value) -> str:
    """PLUGINS with the parameter ``key`` set to ``value`` in the XML."""
    import re

    owner, *rest = key.split(".")
    name = rest[-2] if rest[-1] in ("value",) else rest[-1]
    text = PLUGINS
    block_start = text.index(f'id="{owner}"')
    block_end = text.index("</bsdf>\n", block_start)
    block = text[block_start:block_end]
    if name == "reflectance":
        name = "reflectance"
    values = value if isinstance(value, list) else [value]
    if name in ("min", "max"):
        new = f'<point name="{name}" x="{values[0]}" y="{values[1]}" z="0"/>'
        block = re.sub(rf'<point name="{name}"[^>]*/>', new, block)
    else:
        tag = "float" if name in ("exponent", "scale") else "rgb"
        number = ", ".join(str(v) for v in values)
        block, count = re.subn(
            rf'<(rgb|float) name="{name}" value="[^"]*"/>', f'<{tag} name="{name}" value="{number}"/>', block, count=1
        )
        assert count == 1, (key, name)
    return text[:block_start] + block + text[block_end:]


def test_setting_reflectivity_to_zero_drops_the_whitted_mirror_section(llvm):
    from whitted import load_file

    import mitsuba as mi

    scene = load_file(SCENES / "stages" / "07_mirror_sphere.xml", **{"width": 24, "height": 24})
    mi.render(scene)
    assert scene.integrator().effects.reflection
    assert scene.integrator().ray_counts()["reflected"] > 0
    params = mi.traverse(scene)
    for key in [k for k in params.keys() if k.endswith(".reflectivity")]:
        params[key] = mi.Color3f(0.0)
    params.update()
    mi.render(scene)
    assert not scene.integrator().effects.reflection
    assert scene.integrator().ray_counts()["reflected"] == 0


def test_update_refuses_a_value_the_xml_would_refuse(scene):
    import mitsuba as mi

    params = mi.traverse(scene)
    params["wall.diffuse_reflectance.scale"] = mi.Float(0.0)
    with pytest.raises(Exception, match="scale"):
        params.update()


# ---- Gradients ----------------------------------------------------------------------------------

GRADIENT_KEYS = ["shiny.diffuse_reflectance.value", "wall.diffuse_reflectance.color1"]
FD_STEP = 0.02


def loss_of(scene, params, integrator, spp=16):
    import drjit as dr
    import mitsuba as mi

    return dr.mean(mi.render(scene, params, integrator=integrator, spp=spp, seed=3).array)


def value(x) -> float:
    return float(np.ravel(np.array(x))[0])


@pytest.mark.parametrize("key", GRADIENT_KEYS)
def test_prb_gradient_matches_a_central_finite_difference(key, scene):
    """prb with max_depth 2 (direct light from the point light: the image is linear in a
    colour, and no sampling decision depends on it) against (L(x + h) - L(x - h)) / 2h in the
    red channel, to 1e-3 relative."""
    import drjit as dr
    import mitsuba as mi

    integrator = mi.load_dict({"type": "prb", "max_depth": 2})
    params = mi.traverse(scene)
    start = mi.Color3f(params[key])
    dr.enable_grad(params[key])
    params.update()
    dr.backward(loss_of(scene, params, integrator))
    gradient = value(dr.grad(params[key])[0])
    dr.disable_grad(params[key])
    values = []
    for sign in (1, -1):
        params[key] = start + mi.Color3f(sign * FD_STEP, 0, 0)
        params.update()
        values.append(value(loss_of(scene, params, integrator)))
    difference = (values[0] - values[1]) / (2 * FD_STEP)
    assert abs(gradient) > 1e-6
    assert gradient == pytest.approx(difference, rel=1e-3)


@pytest.mark.parametrize("key", GRADIENT_KEYS)
def test_whitted_forward_gradient_matches_a_central_finite_difference(key, scene):
    """The whitted integrator differentiated in forward mode through its loop (its render is
    deterministic and linear in a colour; the scene has mirror, pass-through and tinted shadow
    loops): to 1e-3 relative."""
    import drjit as dr
    import mitsuba as mi

    params = mi.traverse(scene)
    start = mi.Color3f(params[key])
    dr.enable_grad(params[key])
    params.update()
    image = mi.render(scene, params)  # Mitsuba's way: then dr.forward, then dr.grad(image)
    dr.forward(params[key])  # along (1, 1, 1): every channel at once
    gradient = value(dr.mean(dr.grad(image).array))
    dr.disable_grad(params[key])
    values = []
    for sign in (1, -1):
        params[key] = start + mi.Color3f(sign * FD_STEP)
        params.update()
        values.append(value(dr.mean(mi.render(scene).array)))
    difference = (values[0] - values[1]) / (2 * FD_STEP)
    assert abs(gradient) > 1e-6
    assert gradient == pytest.approx(difference, rel=1e-3)


def test_whitted_refuses_reverse_mode_with_one_clear_message(scene):
    import drjit as dr
    import mitsuba as mi

    params = mi.traverse(scene)
    key = "shiny.diffuse_reflectance.value"
    dr.enable_grad(params[key])
    params.update()
    image = mi.render(scene, params)
    with pytest.raises(Exception) as failure:
        dr.backward(dr.mean(image.array))
    assert "forward mode only" in str(failure.value) or "forward mode only" in str(failure.value.__cause__)
    dr.disable_grad(params[key])
