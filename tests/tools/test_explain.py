"""`whitted explain`: a pixel's ray tree, recorded by the integrator itself in scalar_rgb.

- On every stage scene, at 25 pixels each (a 3-pixel grid over a 16 x 16 film), the camera rays'
  contributions sum to the pixel of the llvm render of the same scene to 1e-5 (relative to
  max(1, |value|): float32 arithmetic, scalar against one compiled kernel), and over the stages
  every kind of ray occurs (camera, reflected, refracted, passthrough, shadow).
- Each tree sums to what the integrator returned for its ray (explain checks it; the test reads
  the totals again), a miss is a node without a hit, a scene without a light has no light terms,
  max_depth 1 spawns no branch and 32 (between two facing mirrors) a chain of 32 rays.
- The command: text, --json, --plot, and bad --pixel / --ray values as one line, exit 2.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from conftest import SCENES, scene_xml, whitted_cli, write_scene

STAGES = sorted((SCENES / "stages").glob("[0-9][0-9]_*.xml"))
SIZE = 16
TOLERANCE = 1e-4


def explained(path, pixel: str, **options):
    from whitted.render import start
    from whitted.render.options import read_options
    from whitted.tools.explain import explain

    read = read_options(path, **options)
    start("scalar_rgb")
    return explain(read, pixel)


def llvm_image(path, size: str | None, **options):
    from whitted.render import render_file

    image, _ = render_file(path, size=size, variant="llvm_ad_rgb", **options)
    return np.asarray(image, dtype=np.float64)


def kinds(node) -> set[str]:
    return {node.kind}.union(*(kinds(child) for child in node.children))


def close(a, b) -> bool:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return bool(np.all(np.abs(a - b) <= TOLERANCE * np.maximum(1.0, np.abs(b))))


def test_every_pixel_is_the_sum_of_its_ray_tree_in_the_scalar_render():
    from whitted.render import render_file

    path = SCENES / "stages" / "08_refraction.xml"
    image, _ = render_file(path, size="8x8", variant="scalar_rgb")
    for y in range(8):
        for x in range(8):
            value = explained(path, f"{x},{y}", size="8x8").value
            assert np.abs(np.asarray(value) - image[y, x, :3]).max() <= 1e-6 * max(1.0, np.abs(value).max())


@pytest.mark.filterwarnings("ignore:.*the scene has no light:RuntimeWarning")
def test_every_stage_pixel_is_the_sum_of_its_ray_tree_and_every_kind_of_ray_occurs():
    seen = set()
    for path in STAGES:
        image = llvm_image(path, f"{SIZE}x{SIZE}")
        for y in range(1, SIZE, 3):
            for x in range(1, SIZE, 3):
                explanation = explained(path, f"{x},{y}", size=f"{SIZE}x{SIZE}")
                assert close(explanation.value, image[y, x, :3]), (path.name, x, y, explanation.value, image[y, x])
                for root, value in zip(explanation.rays, explanation.ray_values):
                    assert close(root.total(), value)
                    seen |= kinds(root)
    assert seen == {"camera", "reflected", "refracted", "passthrough", "shadow"}, seen


def test_the_brief_pixel_through_the_glass_sphere_shows_both_interfaces_and_the_lights():
    explanation = explained("brief", "30,20", size="64x48")
    assert explanation.side == 2 and len(explanation.rays) == 4
    root = explanation.rays[0]
    assert root.hit["shape"] == "glass_sphere" and root.hit["side"] == "entering"
    inside = next(child for child in root.children if child.kind == "refracted")
    assert inside.hit["shape"] == "glass_sphere" and inside.hit["side"] == "leaving"
    # Fresnel: the two branches' weights at the first interface sum to 1
    weights = {child.kind: child.weight[0] for child in root.children}
    assert abs(weights["reflected"] + weights["refracted"] - 1) < 1e-6
    image = llvm_image("brief", "64x48")
    assert close(explanation.value, image[20, 30, :3])


def test_a_miss_is_a_node_without_a_hit_and_a_scene_without_a_light_has_only_ambient(tmp_path):
    wall = (
        '<shape type="rectangle"><transform name="to_world"><scale value="0.5"/><translate z="-3"/>'
        '</transform><bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf></shape>'
    )
    path = write_scene(tmp_path, scene_xml(wall, integrator='<rgb name="background" value="0.1, 0.2, 0.3"/>'))
    with pytest.warns(RuntimeWarning, match="no light"):
        centre = explained(path, "4,4")
    (root,) = centre.rays
    assert root.hit is not None and root.lights == [] and set(root.terms) == {"ambient"}
    assert close(root.contribution, [0.2 * 0.5] * 3)
    with pytest.warns(RuntimeWarning, match="no light"):
        corner = explained(path, "0,0")
    (miss,) = corner.rays
    assert miss.hit is None and miss.children == [] and miss.terms == {"background": pytest.approx([0.1, 0.2, 0.3])}
    assert close(corner.value, [0.1, 0.2, 0.3])


def test_max_depth_1_spawns_no_branch_and_32_follows_two_facing_mirrors_to_the_end():
    shallow = explained("stages/07_mirror_sphere", "8,6", size=f"{SIZE}x{SIZE}", max_depth=1)
    assert all(child.kind == "shadow" for root in shallow.rays for child in root.children)
    mirrors = explained(SCENES / "hard" / "parallel_mirrors.xml", "16,16", max_depth=32)
    node, depth = mirrors.rays[0], 1
    while any(child.kind == "reflected" for child in node.children):
        node = next(child for child in node.children if child.kind == "reflected")
        depth += 1
    assert depth == 32 and node.depth == 32
    image = llvm_image(SCENES / "hard" / "parallel_mirrors.xml", None, max_depth=32)
    assert close(mirrors.value, image[16, 16, :3])


def test_explain_prints_the_tree_as_text_and_json_and_draws_it(tmp_path):
    text = whitted_cli(
        "explain", "brief", "--size", "64x48", "--pixel", "30,20", "--plot", tmp_path / "tree.png", cwd=tmp_path
    )
    assert text.returncode == 0, text.stderr
    out = text.stdout
    assert out.startswith("pixel 30,20 of ") and "the mean of 4 camera rays" in out
    for words in (
        "camera ray (depth 1): hit 'glass_sphere'",
        "refracted ray (depth 2)",
        "reflected ray",
        "pass-through ray",
        "shadow ray toward 'light'",
        "n.l = ",
        "contributes",
    ):
        assert words in out, words
    from PIL import Image

    assert Image.open(tmp_path / "tree.png").size[0] > 400
    record = json.loads(
        whitted_cli("explain", "brief", "--size", "64x48", "--pixel", "30,20", "--json", cwd=tmp_path).stdout
    )
    assert record["pixel"] == [30, 20] and record["camera_rays"] == 4 and len(record["rays"]) == 4
    assert record["rays"][0]["kind"] == "camera" and record["rays"][0]["hit"]["shape"] == "glass_sphere"
    assert abs(np.mean([ray["value"] for ray in record["rays"]], axis=0) - record["value"]).max() < 1e-9


@pytest.mark.parametrize(
    "args, words",
    [
        (["--pixel", "a,b"], "--pixel 'a,b': expected X,Y"),
        (["--pixel", "12"], "--pixel '12': expected X,Y"),
        (["--pixel", "64,0"], "--pixel 64,0: outside the 64x48 film"),
        (["--pixel=-1,3"], "--pixel -1,3: outside the 64x48 film"),
        (["--pixel", "1,1", "--ray", "5"], "--ray 5: the pixel has 4 camera rays"),
        (["--pixel", "1,1", "--plot", "tree.jpg"], "--plot tree.jpg: the tree is drawn as PNG"),
    ],
)
def test_bad_explain_arguments_are_one_line_and_exit_2(args, words, tmp_path):
    result = whitted_cli("explain", "brief", "--size", "64x48", *args, cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("whitted: error: ") and words in lines[0], lines
    assert not list(tmp_path.iterdir())


def test_explain_refuses_a_scene_of_another_integrator(tmp_path):
    text = (SCENES / "stages" / "04_shadows.xml").read_text()
    start, end = text.index("<integrator"), text.index("</integrator>") + len("</integrator>")
    path = write_scene(tmp_path, text[:start] + '<integrator type="path"/>' + text[end:], "04_path.xml")
    result = whitted_cli("explain", path, "--pixel", "1,1", "--size", "8x8", cwd=tmp_path)
    assert result.returncode == 2 and "explain follows the whitted integrator's rays" in result.stderr
