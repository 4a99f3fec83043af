"""The textures of the reference tracer: lookups written as Mitsuba's plugins are documented.

``bitmap`` (at the shape's uv; bilinear or nearest, repeat / clamp / mirror), and ours: ``planar``,
``checker3d`` and ``spheremap``, each at a hit's world position or shading normal. Each ``eval``
takes a `whitted.reference.trace.Hit` (arrays of k hit points) and returns (k, 3) linear RGB.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Constant:
    value: np.ndarray  # (3,)

    def eval(self, hit):
        return np.broadcast_to(self.value, (len(hit.p), 3))


@dataclass
class Bitmap:
    """An image looked up as Mitsuba's `bitmap` does: uv (0, 0) is the top-left corner of the file."""

    image: np.ndarray  # (H, W, 3) linear, row 0 = top row of the file
    filter_type: str = "bilinear"
    wrap_mode: str = "repeat"

    def _wrap(self, i, size):
        if self.wrap_mode == "clamp":
            return np.clip(i, 0, size - 1)
        if self.wrap_mode == "mirror":  # ... 2 1 0 | 0 1 2 ... size-1 | size-1 ...
            m = np.mod(i, 2 * size)
            return np.where(m < size, m, 2 * size - 1 - m)
        return np.mod(i, size)

    def lookup(self, u, v):
        h, w, _ = self.image.shape
        if self.filter_type == "nearest":
            x = self._wrap(np.floor(u * w).astype(np.int64), w)
            y = self._wrap(np.floor(v * h).astype(np.int64), h)
            return self.image[y, x]
        x, y = u * w - 0.5, v * h - 0.5  # texel centres sit at half-integers
        x0, y0 = np.floor(x), np.floor(y)
        fx, fy = (x - x0)[:, None], (y - y0)[:, None]
        x0, y0 = x0.astype(np.int64), y0.astype(np.int64)
        xa, xb = self._wrap(x0, w), self._wrap(x0 + 1, w)
        ya, yb = self._wrap(y0, h), self._wrap(y0 + 1, h)
        img = self.image
        return (1 - fy) * ((1 - fx) * img[ya, xa] + fx * img[ya, xb]) + fy * ((1 - fx) * img[yb, xa] + fx * img[yb, xb])

    def eval(self, hit):  # at the shape's own uv (rectangle or sphere only)
        return self.lookup(hit.uv[:, 0], hit.uv[:, 1])


@dataclass
class Planar:
    """World-space projection: s, t from two coordinates; the image at uv = (s, 1 - t)."""

    a: int
    b: int
    lo: tuple[float, float]
    hi: tuple[float, float]
    image: Bitmap

    def eval(self, hit):
        s = (hit.p[:, self.a] - self.lo[0]) / (self.hi[0] - self.lo[0])
        t = (hit.p[:, self.b] - self.lo[1]) / (self.hi[1] - self.lo[1])
        return self.image.lookup(s, 1.0 - t)


@dataclass
class Checker3d:
    """Cells of size `scale` in two world axes; the parity of the summed cell indices picks the colour."""

    color0: np.ndarray
    color1: np.ndarray
    a: int
    b: int
    scale: float
    rounding: str  # "trunc" (toward zero, like C's int()) or "floor"

    def eval(self, hit):
        cell = np.trunc if self.rounding == "trunc" else np.floor
        i = cell(hit.p[:, self.a] / self.scale) + cell(hit.p[:, self.b] / self.scale)
        odd = (np.mod(i, 2.0) == 1.0)[:, None]
        return np.where(odd, self.color1, self.color0)


@dataclass
class Spheremap:
    """The image indexed by the outward shading normal: s, t = asin(n.x)/pi + 1/2, asin(n.y)/pi + 1/2."""

    image: Bitmap

    def eval(self, hit):
        s = np.arcsin(np.clip(hit.ns[:, 0], -1.0, 1.0)) / np.pi + 0.5
        t = np.arcsin(np.clip(hit.ns[:, 1], -1.0, 1.0)) / np.pi + 0.5
        return self.image.lookup(s, 1.0 - t)
