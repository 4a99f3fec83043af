"""Effects: the integrator names the sections a scene calls for, and compiles only those."""

from __future__ import annotations

from conftest import SCENES, largest_kernels, scene_xml, write_scene


def test_scene_without_glass_or_passthrough_compiles_no_such_code(tmp_path, llvm):
    from whitted import load_file

    mirror = (SCENES / "stages" / "07_mirror_sphere.xml").read_text()
    tinted = mirror.replace('value="opaque"', 'value="tinted"').replace("../textures/", str(SCENES / "textures") + "/")
    path = write_scene(tmp_path, tinted)
    scene = load_file(path)
    effects = scene.integrator().prepare(scene)
    assert not (effects.refraction or effects.passthrough or effects.tinted_shadows)
    # Asking for tinted shadows changes nothing when nothing can tint them: the same kernel.
    with_tinted_mode, as_is, with_glass = largest_kernels(
        path, SCENES / "stages" / "07_mirror_sphere.xml", SCENES / "stages" / "08_refraction.xml", width=8, height=8
    )
    assert with_tinted_mode == as_is < with_glass


def test_effects_name_only_what_the_stage_has(llvm):
    from whitted import load_file

    def effects(stage):
        scene = load_file(SCENES / "stages" / f"{stage}.xml")
        return scene.integrator().prepare(scene)

    diffuse, mirror = effects("02_diffuse"), effects("07_mirror_sphere")
    assert not diffuse.shadows and not diffuse.reflection and not diffuse.specular
    assert mirror.shadows and mirror.reflection and mirror.textures
    assert not mirror.refraction and not mirror.passthrough and not mirror.tinted_shadows
    # A scene without mirrors or shadows compiles a smaller kernel.
    small, large = largest_kernels(
        SCENES / "stages" / "02_diffuse.xml", SCENES / "stages" / "07_mirror_sphere.xml", width=8, height=8
    )
    assert small < 0.6 * large, (small, large)


def test_effects_see_textures_under_any_bsdf(tmp_path, llvm):
    """A procedural texture on a stock diffuse, or inside a passthrough, is a texture too (only
    bitmaps under stock BSDFs were seen)."""
    from whitted import load_file

    checker = '<texture type="checker3d" name="reflectance"/>'
    for material in (
        f'<bsdf type="diffuse">{checker}</bsdf>',
        f'<bsdf type="passthrough"><bsdf type="diffuse">{checker}</bsdf></bsdf>',
    ):
        path = write_scene(
            tmp_path,
            scene_xml(
                '<emitter type="point"><point name="position" x="0" y="2" z="0"/></emitter>'
                f'<shape type="sphere"><point name="center" x="0" y="0" z="-3"/>{material}</shape>'
            ),
        )
        scene = load_file(path)
        assert scene.integrator().prepare(scene).textures, material
    plain = write_scene(
        tmp_path,
        scene_xml('<shape type="sphere"><point name="center" x="0" y="0" z="-3"/><bsdf type="diffuse"/></shape>'),
    )
    scene = load_file(plain)
    assert not scene.integrator().prepare(scene).textures
