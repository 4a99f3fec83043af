"""An independent reference for the Whitted plugins: pure Python + numpy, float64, no Mitsuba.

It reads the same Mitsuba 3 XML scenes (`read_scene`) and renders them with the same model
(`render`), written to be checked by reading. Per ray at depth k (camera rays: k = 1), hitting a
surface at p with unit direction d, outward shading normal n_s, viewer-facing normal n, v = -d:

    L = L_local + sum over children c of w_c * L(c)    (children only while k < max_depth and the branch weight > min_weight)
    phong / diffuse:  L_local = ambient kd + sum_j S_j E_j (kd max(0, n.l) + ks max(0, r.v)^e [n.l > 0]),
                      child: mirror with weight reflectivity (diffuse: kd = reflectance, ks = 0, none)
    conductor:        mirror child with specular_reflectance
    dielectric:       mirror child F ks, Snell child (1 - F) kt (F: exact unpolarised Fresnel)
    thindielectric:   mirror child R ks, straight child (1 - R) kt, R = 2F / (1 + F)
    passthrough(T):   (1 - T) times the nested phong/diffuse (local and mirror child), straight child T
    miss:             background

E_j is the point light's intensity (divided by distance^2 for falloff "inverse_square") and S_j its
shadow transmittance ("opaque": 0 or 1; "tinted": the product of the surfaces' transmittances).
Textures (bitmap, planar, checker3d, spheremap) are looked up as Mitsuba's bitmap does.

    from whitted.reference import render
    result = render("scene.xml", {"spp": "16"})
    result.image  # (H, W, 3) float64 linear RGB, row 0 = top;  result.rays, result.seconds

Imports only numpy, the standard library and the Mitsuba-free `whitted.errors`,
`whitted.raykinds`, `whitted.images` and `whitted.scene`.

Read `whitted.reference.readable` first: this model as the brief's recursive trace(ray, depth).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..raykinds import RAY_KINDS
from .model import Scene
from .reader import read_scene
from .trace import Tracer

__all__ = ["RAY_KINDS", "Result", "Scene", "read_scene", "render", "render_scene"]


@dataclass
class Result:
    image: np.ndarray  # (H, W, 3) float64 linear RGB, row 0 = top of the image
    rays: dict[str, int]  # counts for 'camera', 'shadow', 'reflected', 'refracted', 'passthrough'
    seconds: float  # time spent tracing (not reading the scene)


def render_scene(scene: Scene) -> Result:
    """Render an already loaded `Scene`."""
    start = time.perf_counter()
    tracer = Tracer(scene)
    image = tracer.render()
    return Result(image, dict(tracer.rays), time.perf_counter() - start)


def render(scene_path, overrides: dict[str, str] | None = None) -> Result:
    """Load the scene at `scene_path` (with <default> values replaced by `overrides`) and render it."""
    return render_scene(read_scene(scene_path, overrides))
