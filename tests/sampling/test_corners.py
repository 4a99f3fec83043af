"""Whitted's corner supersampling (whitted.sampling.corners) and the footprint rule (whitted.plugin.footprint).

What each must equal at its extremes, that shared corners are traced once, and that the
footprint rule splits where a pattern is finer than the rays (the far checker) and nowhere else.
"""

from __future__ import annotations

import numpy as np
import pytest

from conftest import SCENES, scene_xml, write_scene

W, H = 24, 18


@pytest.fixture(scope="module")
def brief_rays():
    import whitted
    from whitted import load_file
    from whitted.sampling.camera_rays import camera_rays_for

    whitted.register("llvm_ad_rgb")
    scene = load_file(SCENES / "brief.xml", **{"width": W, "height": H})
    return scene, camera_rays_for(scene, width=W, height=H)


def corner_grid(rays, depth: int) -> np.ndarray:
    """Every point of the (W 2^d + 1) x (H 2^d + 1) corner grid, traced independently."""
    side = 1 << depth
    j, i = np.mgrid[0 : H * side + 1, 0 : W * side + 1]
    values = rays.trace(0, 0, i.ravel(), j.ravel(), side, 1, centre=0.0, mean=False)
    return values.reshape(H * side + 1, W * side + 1, 3).astype(np.float64)


@pytest.mark.parametrize("depth", [1, 2, 3])
def test_threshold_zero_is_the_trapezoid_rule_on_the_corner_grid_each_corner_traced_once(depth, brief_rays):
    """T = 0 splits every pixel to ``depth``: each pixel is the trapezoid rule on its
    (2^d + 1)^2 corners (weights 1/4 at its corners, 1/2 on its edges, 1 inside, over 4^d), and
    the camera rays are the grid's points, each once."""
    from whitted.sampling.corners import render_corners

    scene, rays = brief_rays
    side = 1 << depth
    grid = corner_grid(rays, depth)
    weights = np.ones(side + 1)
    weights[0] = weights[-1] = 0.5
    weights = np.outer(weights, weights) / side**2
    expected = np.zeros((H, W, 3))
    for y in range(H):
        for x in range(W):
            block = grid[y * side : (y + 1) * side + 1, x * side : (x + 1) * side + 1]
            expected[y, x] = (block * weights[..., None]).sum(axis=(0, 1))
    scene.integrator().prepare(scene)
    result = render_corners(rays, 0.0, depth, W, H)
    assert np.abs(result.image - expected).max() < 1e-6
    assert result.rays["camera"] == (W * side + 1) * (H * side + 1)
    assert scene.integrator().ray_counts()["camera"] == result.rays["camera"]


@pytest.mark.parametrize("depth", [0, 2])
def test_threshold_one_is_the_mean_of_each_pixels_four_corner_rays(depth, brief_rays):
    """T >= 1 splits nothing: each pixel is the mean of its four corner rays, and only the
    (W + 1) x (H + 1) corners are traced, each shared by the pixels around it."""
    from whitted.sampling.corners import render_corners

    _, rays = brief_rays
    grid = corner_grid(rays, 0)
    expected = (grid[:-1, :-1] + grid[:-1, 1:] + grid[1:, :-1] + grid[1:, 1:]) / 4
    result = render_corners(rays, 1.0, depth, W, H)
    assert np.abs(result.image - expected).max() < 1e-6
    assert result.rays["camera"] == (W + 1) * (H + 1) and result.split_cells == 0


def test_cells_split_where_corners_differ_and_nowhere_else(brief_rays):
    from whitted.sampling.corners import render_corners

    _, rays = brief_rays
    coarse = render_corners(rays, 0.1, 2, W, H)
    finer = render_corners(rays, 0.01, 2, W, H)
    full = (W * 4 + 1) * (H * 4 + 1)
    assert (W + 1) * (H + 1) < coarse.rays["camera"] < finer.rays["camera"] < full
    assert 0 < coarse.split_cells < finer.split_cells


def test_corners_refuse_a_scalar_variant_in_one_line():
    import whitted
    from whitted.errors import WhittedError
    from whitted.sampling.corners import render_corners

    whitted.register("scalar_rgb")
    try:
        with pytest.raises(WhittedError, match="llvm or cuda"):
            render_corners(None, 0.1, 2, 4, 4)  # refused before the rays are asked for anything
    finally:
        whitted.register("llvm_ad_rgb")


# ---- The footprint rule ---------------------------------------------------------------------------

FLOOR = """
    <emitter type="point"><point name="position" x="0" y="10" z="0"/><rgb name="intensity" value="1"/></emitter>
    <shape type="rectangle"><transform name="to_world"><scale value="200"/><rotate x="1" angle="-90"/>
        <translate y="-1"/></transform>
        <bsdf type="phong"><texture type="checker3d" name="diffuse_reflectance"><string name="axes" value="xz"/>
            <string name="rounding" value="floor"/><rgb name="color1" value="0.9"/></texture>
            <rgb name="specular_reflectance" value="0"/></bsdf></shape>
"""


def floor_rates(tmp_path, size=48):
    """(image, texture rate of each pixel's centre ray) of a checker floor receding to the horizon."""
    from whitted import load_file
    from whitted.sampling.camera_rays import camera_rays_for

    scene = load_file(write_scene(tmp_path, scene_xml(FLOOR, width=size, height=size, fov=60, target="0, -0.35, -1")))
    rays = camera_rays_for(scene, width=size, height=size)
    ys, xs = np.mgrid[0:size, 0:size]
    image, rates = rays.trace(xs.ravel(), ys.ravel(), 0, 0, 1, 1, footprints=True)
    return scene, image.reshape(size, size, 3), rates.reshape(size, size)


def test_footprint_rate_grows_toward_the_horizon_as_one_cell_per_pixel_crosses_one(tmp_path, llvm):
    """The floor's cells (1 unit) cover more of them per pixel the farther they are: below one
    near the camera, above one toward the horizon (a pixel there covers several cells)."""
    _, image, rates = floor_rates(tmp_path)
    floor = rates > 0  # the sky has no texture: rate 0
    assert floor[-1].all() and not floor[0].any()  # the bottom row sees the floor, the top the sky
    row_rates = [rates[y][floor[y]].mean() for y in range(rates.shape[0]) if floor[y].any()]
    assert np.all(np.diff(row_rates) < 0)  # from the horizon (top) down to the camera: smaller
    assert row_rates[-1] < 0.3 and row_rates[0] > 2


def test_the_footprint_rule_splits_the_far_checker_and_not_the_near_one(tmp_path, llvm):
    """With a threshold no corner difference reaches (T = 1), only the footprint rule splits:
    the rows whose cells are finer than a pixel, and none of the near rows."""
    from whitted.sampling.camera_rays import camera_rays_for
    from whitted.sampling.corners import render_corners

    scene, _, rates = floor_rates(tmp_path)
    size = rates.shape[0]
    rays = camera_rays_for(scene, width=size, height=size)
    plain = render_corners(rays, 1.0, 3, size, size)
    ruled = render_corners(rays, 1.0, 3, size, size, footprints=True)
    assert plain.split_cells == 0 and ruled.split_cells > 0 and ruled.for_texture > 0
    near = rates[-size // 4 :]  # the bottom quarter: big cells
    assert near.max() < 1  # ... which the rule leaves alone
    assert ruled.rays["camera"] > plain.rays["camera"]
    from whitted.sampling.adaptive import render_adaptive

    adaptive = render_adaptive(scene, 1.0, 4, size, size, footprints=True)
    assert adaptive.refined_pixels == adaptive.for_texture == int((rates > 1).sum())


MIRRORED = """
    <shape type="rectangle"><transform name="to_world"><scale value="5"/><translate z="-4"/></transform>
        <bsdf type="conductor"/></shape>
    <shape type="rectangle"><transform name="to_world"><scale value="30"/><rotate y="1" angle="180"/>
        <translate z="10"/></transform>{wall}</shape>
"""
DIRECT = """
    <shape type="rectangle"><transform name="to_world"><scale value="30"/><translate z="-18"/></transform>{wall}</shape>
"""
WALL = (
    '<bsdf type="phong"><texture type="checker3d" name="diffuse_reflectance"><string name="axes" value="xy"/>'
    '<float name="scale" value="0.05"/></texture><rgb name="specular_reflectance" value="0"/></bsdf>'
)


def test_a_mirror_carries_the_footprint_on(tmp_path, llvm):
    """A flat mirror 4 units away showing a wall 14 further on: the wall's cells per pixel are
    those of the same wall seen directly 18 away (the cone goes on unbent)."""
    from whitted import load_file
    from whitted.sampling.camera_rays import camera_rays_for

    centre = []
    for name, body in (("mirrored", MIRRORED), ("direct", DIRECT)):
        path = write_scene(
            tmp_path,
            scene_xml(
                '<emitter type="point"><point name="position" x="0" y="0" z="1"/></emitter>' + body.format(wall=WALL),
                width=9,
                height=9,
                fov=20,
            ),
            f"{name}.xml",
        )
        scene = load_file(path)
        rays = camera_rays_for(scene, width=9, height=9)
        _, rates = rays.trace(np.array([4]), np.array([4]), 0, 0, 1, 1, footprints=True)
        centre.append(float(rates.ravel()[0]))
    assert centre[1] > 1  # the wall's cells are finer than a pixel there
    assert centre[0] == pytest.approx(centre[1], rel=1e-3)
