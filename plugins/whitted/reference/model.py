"""The scene as the reference tracer sees it: plain dataclasses, float64 numpy arrays.

`whitted.reference.reader` fills them from a scene file; `whitted.reference.trace` renders them.
Textures are in `whitted.reference.textures`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import numpy as np


class Texture(Protocol):
    """A texture of `whitted.reference.textures`: its (k, 3) colours at k hits."""

    def eval(self, hit) -> np.ndarray: ...


@dataclass(eq=False)
class Phong:  # also `diffuse`: kd = reflectance, ks = 0, reflectivity = 0
    kd: Texture
    ks: np.ndarray
    exponent: float
    reflectivity: np.ndarray
    one_sided: bool = False  # Mitsuba's diffuse: lit on its front side only (unless in a twosided)


@dataclass(eq=False)
class Conductor:  # a perfect mirror
    specular_reflectance: np.ndarray
    one_sided: bool = True  # Mitsuba's conductor reflects on its front side only (unless in a twosided)


@dataclass(eq=False)
class Dielectric:
    eta: float  # int_ior / ext_ior
    specular_reflectance: np.ndarray
    specular_transmittance: np.ndarray
    thin: bool


@dataclass(eq=False)
class Passthrough:
    transmittance: Texture
    nested: Phong


@dataclass
class Shape:
    kind: str  # "sphere" | "rectangle" | "cube"
    to_world: np.ndarray  # 4x4; a sphere's includes its center and radius (unit sphere -> world)
    flip_normals: bool
    bsdf: object
    name: str  # for messages

    def __post_init__(self):
        self.inverse = np.linalg.inv(self.to_world)
        self.normal_matrix = self.inverse[:3, :3].T  # normals transform by the inverse transpose
        self.center = self.to_world[:3, 3]
        self.radius = float(np.linalg.norm(self.to_world[:3, 0]))


@dataclass
class PointLight:
    position: np.ndarray
    intensity: np.ndarray


@dataclass
class Integrator:
    max_depth: int = 6
    ambient: np.ndarray = field(default_factory=lambda: np.full(3, 0.2))
    falloff: str = "none"
    units: str = "brief"  # the reference renders the brief's units only
    shadows: bool = True
    shadow_mode: str = "tinted"
    background: np.ndarray = field(default_factory=lambda: np.zeros(3))
    min_weight: float = 0.0


@dataclass
class Camera:
    to_world: np.ndarray  # 4x4 rigid; camera looks down +z, image left = +x, image top = +y
    fov_x: float  # horizontal field of view, degrees (fov_axis already applied)
    near_clip: float
    far_clip: float
    width: int
    height: int
    spp_side: int  # n: n x n samples per pixel at the sub-cell centres


@dataclass
class Scene:
    path: Path
    integrator: Integrator
    camera: Camera
    shapes: list[Shape]
    lights: list[PointLight]
