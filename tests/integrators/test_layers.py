"""The image split by effect: the whitted integrator's ``layers`` (AOVs) and ``render --layers``.

- On every stage scene (llvm_ad_rgb, 16 x 16) the layers sum to the RGB image to 1e-6 relative to
  max(1, |value|) (float32: the film adds the layers and the image in other orders), and the
  layers named are exactly those the scene's effects call for; in mono and spectral (the brief,
  8 x 8) they sum to it too (1e-5: the spectral film's XYZ path against ours).
- A layer holds what came through a path whose first branch is of its kind: the reflection layer
  of a mirror stage is zero wherever the camera ray's first hit has no mirror lobe.
- Without ``layers`` nothing is added: no AOV, the same image.
- Mitsuba's Cornell box (an area light, seen) gets an emitted layer and sums too.
- The command writes the layers into the EXR, beside it the titled sheet, and refuses --layers
  where it has no meaning (one line, exit 2).
"""

from __future__ import annotations

import numpy as np
import pytest

from conftest import SCENES, whitted_cli

STAGES = sorted((SCENES / "stages").glob("[0-9][0-9]_*.xml"))


def with_layers(name, variant="llvm_ad_rgb", size=16, scene=None):
    import whitted
    from whitted import load_file
    from whitted.scene.shipped import resolve

    import mitsuba as mi

    whitted.register(variant)
    scene = scene if scene is not None else load_file(resolve(str(name)), width=size, height=size)
    integrator = mi.load_dict({**scene.integrator().settings(), "layers": True})
    image = np.asarray(mi.render(scene, integrator=integrator), dtype=np.float64)
    return image, integrator.aov_names(), scene


def summed(image, names, channels: int):
    colour = image[..., :channels]
    layers = image[..., channels:]
    assert layers.shape[-1] == len(names)
    total = sum(layers[..., k : k + channels] for k in range(0, len(names), channels))
    return colour, total


def effects_named(names) -> list[str]:
    return list(dict.fromkeys(name.split(".")[0] for name in names))


@pytest.mark.filterwarnings("ignore:.*the scene has no light:RuntimeWarning")
@pytest.mark.parametrize("stage", STAGES, ids=[s.stem for s in STAGES])
def test_the_layers_of_every_stage_sum_to_its_image_and_are_those_it_calls_for(stage, llvm):
    image, names, scene = with_layers(stage)
    colour, total = summed(image, names, 3)
    assert np.abs(total - colour).max() <= 1e-6 * max(1.0, np.abs(colour).max())
    effects = scene.integrator().prepare(scene)
    expected = [
        name
        for name, present in (
            ("ambient", True),
            ("direct", effects.delta_lights > 0),
            ("reflection", effects.reflection),
            ("refraction", effects.refraction),
            ("passthrough", effects.passthrough),
        )
        if present
    ]
    assert effects_named(names) == expected


@pytest.mark.parametrize("variant, channels", [("llvm_ad_mono", 1), ("llvm_ad_spectral", 3)])
def test_the_layers_sum_to_the_image_in_mono_and_spectral(variant, channels):
    image, names, _ = with_layers("brief", variant, size=8)
    assert all(name.endswith(".Y") for name in names) == (channels == 1)
    colour, total = summed(image, names, channels)
    assert colour.max() > 0.1 and np.abs(total - colour).max() <= 1e-5


def test_a_layer_holds_only_paths_whose_first_branch_is_its_kind(llvm):
    image, names, scene = with_layers(SCENES / "stages" / "07_mirror_sphere.xml")
    reflection = image[..., 3 + names.index("reflection.R") : 3 + names.index("reflection.R") + 3]
    # the pixels whose camera ray hits the mirror: where the reflection layer is lit at all
    lit = reflection.max(axis=-1) > 0
    assert 0 < lit.mean() < 0.5
    # elsewhere the first hit is the diffuse floor or wall: everything is ambient + direct
    ambient = image[..., 3 + names.index("ambient.R") :][..., :3]
    direct = image[..., 3 + names.index("direct.R") :][..., :3]
    assert np.allclose((ambient + direct)[~lit], image[..., :3][~lit], atol=1e-6)


def test_without_layers_nothing_is_added(llvm):
    from whitted import load_file

    import mitsuba as mi

    scene = load_file(SCENES / "brief.xml", width=16, height=16)
    plain = np.asarray(mi.render(scene))
    assert scene.integrator().aov_names() == [] and plain.shape[-1] == 3
    layered, _, _ = with_layers("brief")
    assert np.abs(layered[..., :3] - plain).max() < 1e-6  # another kernel: float32 rounding only


def test_cornell_box_has_an_emitted_layer_and_sums(llvm):
    import mitsuba as mi

    scene_dict = mi.cornell_box()
    scene_dict["integrator"] = {"type": "whitted", "units": "mitsuba"}
    scene_dict["sensor"]["film"]["width"] = scene_dict["sensor"]["film"]["height"] = 16
    scene = mi.load_dict(scene_dict)
    image, names, _ = with_layers(None, scene=scene)
    assert effects_named(names) == ["emitted", "direct"]
    colour, total = summed(image, names, 3)
    assert np.abs(total - colour).max() <= 1e-5 * max(1.0, np.abs(colour).max())
    emitted = image[..., 3:6]
    assert emitted.max() > 1 and (emitted.max(axis=-1) > 0).mean() < 0.2  # the lamp, seen


def test_render_layers_writes_them_into_the_exr_and_the_sheet_beside_it(tmp_path):
    result = whitted_cli(
        "render", "stages/10_transparent", "--size", "24x16", "--layers", "-o", tmp_path / "t.exr", cwd=tmp_path
    )
    assert result.returncode == 0, result.stderr
    assert "t.layers.png (the layers: ambient, direct, reflection, refraction, passthrough)" in result.stdout
    import OpenEXR

    channels = set(OpenEXR.File(str(tmp_path / "t.exr"), separate_channels=True).channels())
    assert {"R", "G", "B", "ambient.R", "direct.G", "passthrough.B", "refraction.R"} <= channels, channels
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.exr", "t.layers.png", "t.png"]


@pytest.mark.parametrize(
    "args, words",
    [
        (["--adaptive", "0.1"], "--layers samples every pixel alike: not with --adaptive"),
        (["--engine", "reference"], "--layers is the whitted integrator's"),
        (["--integrator", "path"], "--layers splits the whitted integrator's image"),
    ],
)
def test_layers_where_they_have_no_meaning_is_one_line_and_exit_2(args, words, tmp_path):
    result = whitted_cli(
        "render", "stages/02_diffuse", "--size", "8x8", "--layers", *args, "-o", tmp_path / "x.exr", cwd=tmp_path
    )
    assert result.returncode == 2 and words in result.stderr and len(result.stderr.strip().splitlines()) == 1
    assert not list(tmp_path.iterdir())
