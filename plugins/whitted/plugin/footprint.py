"""How many texture cells or texels a pixel's footprint covers: where aliasing lives.

Adaptive supersampling compares rays; it cannot see a pattern finer than the rays that sample it
when they happen to agree. The scene can: a pixel's footprint on a surface (how far one pixel's
step reaches there, in world units) against the texture's own period says whether one ray can
represent the pixel. This module is that measure; `whitted.sampling.corners` splits a pixel until its
sub-pixels' footprints cover at most one cell or texel each.

The footprint travels as a *ray cone* (Akenine-Moeller et al. 2021, "Improved Shader and Texture
Level of Detail Using Ray Cones"): a width and a spread angle per pixel. A camera ray starts with
width 0 and the spread of the camera's ray differential (the sensor's
``sample_ray_differential``: the angle to the next pixel's ray). At a hit t away, the cone is
w = width + spread t across; on the surface it reaches w / |cos theta| along the incidence
plane. A mirror or a refraction bends the cone on a curved surface: the child's spread grows by
2 kappa w (kappa: the surface's curvature, 1 / r on a sphere, 0 on a plane); a pass-through child
goes on unbent.

A texture's *rate* is the largest number of its cells or texels the footprint covers along any of
its axes (`texture_rate`): ``checker3d`` footprint / scale; ``planar`` footprint times its texels
per world unit; ``spheremap`` the same through the asin mapping's stretch; Mitsuba's ``bitmap``
at the shape's uv footprint / |dp/du| times its resolution. A rate of at most 1 is resolved by one
ray; a rate r needs ceil(log2 r) levels of corner splitting (2^levels rays across).
"""

from __future__ import annotations

from dataclasses import dataclass

import drjit as dr
import mitsuba as mi

from .classes import is_plugin

GRAZING_COS = 0.05  # below this cosine the footprint counts as 20 times the cone's width


@dataclass
class Cone:
    """A ray's footprint as it travels: the cone's width (world units) and spread (radians),
    both per pixel of the film being rendered."""

    width: mi.Float
    spread: mi.Float


def curvature(si):
    """The surface's curvature at ``si`` along u, from the shading normal's derivative (needs the
    intersection's dNSdUV): 1 / r on a sphere, 0 on a plane."""
    length = dr.norm(si.dp_du)
    return dr.select(length > 0, dr.norm(si.dn_du) / dr.maximum(length, 1e-30), 0.0)


def on_surface(cone: Cone, si):
    """(the footprint's reach on the surface at ``si``, the cone's width there)."""
    width = cone.width + cone.spread * si.t
    reach = width / dr.maximum(dr.abs(mi.Frame3f.cos_theta(si.wi)), GRAZING_COS)
    return reach, width


def bent(cone_width, spread, si, bends):
    """The child cone leaving ``si``: a mirror or refraction on a curved surface widens its spread."""
    return Cone(cone_width, dr.select(bends, spread + 2.0 * curvature(si) * cone_width, spread))


def resolution(texture) -> tuple[int, int]:
    """(width, height) in texels of a Mitsuba bitmap texture (Python ints, read once)."""
    shape = mi.traverse(texture)["data"].shape
    return int(shape[1]), int(shape[0])


def texture_rate(texture, si, footprint):
    """Cells or texels of ``texture`` that ``footprint`` covers at ``si`` (0: uniform)."""
    if is_plugin(texture, "checker3d", "planar", "spheremap"):  # ours: each knows its own period
        return texture.footprint_rate(si, footprint)
    if texture.class_name() == "BitmapTexture":  # at the shape's own uv
        width, height = resolution(texture)
        du = dr.maximum(dr.norm(si.dp_du), 1e-30)
        dv = dr.maximum(dr.norm(si.dp_dv), 1e-30)
        return footprint * dr.maximum(width / du, height / dv)
    return mi.Float(0.0)  # uniform, or a pattern whose period is not known here


def bsdf_rate(bsdf, si, active, footprint):
    """The largest rate of the textures of the BSDF hit at ``si`` (a virtual call's target)."""
    rate = mi.Float(0.0)
    for texture in mapped_textures(bsdf):
        rate = dr.maximum(rate, texture_rate(texture, si, footprint))
    return dr.select(active, rate, 0.0)


def mapped_textures(bsdf) -> list:
    """The textures whose pattern a rate measures: ours, and bitmaps used at the shape's uv (a
    bitmap inside one of ours is measured by it)."""
    nodes = list(mi.traverse(bsdf).hierarchy)
    inside = {id(node.image) for node in nodes if is_plugin(node, "planar", "spheremap")}
    return [
        node
        for node in nodes
        if isinstance(node, mi.Texture) and node.is_spatially_varying() and id(node) not in inside
    ]


def levels_for(rate, depth: int):
    """Corner-splitting levels that bring ``rate`` to at most one cell per ray (0 .. depth)."""
    needed = dr.ceil(dr.log2(dr.maximum(rate, 1.0)))
    return mi.UInt32(dr.minimum(needed, float(depth)))
