"""
Planar mapping texture (:monosp:`planar`)
-----------------------------------------

.. list-table::
 * - Parameter
   - Type
   - Description
   - Default
 * - axes
   - string
   - The two world axes (a, b) the image is spread over, as letters.
   - "xz"
 * - min
   - point
   - (a1, b1): the world coordinates mapped to s = 0 and t = 0 (x and y of the point; its z is required by the XML format and unused).
   - (0, 0)
 * - max
   - point
   - (a2, b2): the world coordinates mapped to s = 1 and t = 1.
   - (1, 1)
 * - image
   - texture
   - The image: a nested ``bitmap`` texture named "image" (its filter and wrap mode apply) ...
   - required, or:
 * - filename
   - string
   - ... the path of an image file, loaded as a default ``bitmap`` (bilinear, repeat).
   -

The brief's floor mapping, on world coordinates of the hit point p::

    s = (p[a] - a1) / (a2 - a1)        t = (p[b] - b1) / (b2 - b1)

The image is looked up at Mitsuba uv = (s, 1 - t): t = 0 is the image's *bottom* row, as with
OpenGL texture coordinates in the brief (Mitsuba's bitmap has v = 0 at the top row). Outside
[0, 1] the bitmap's wrap mode applies (repeat by default). It ignores the shape's own uv, so any
shape can carry it; it is meant for planes.

``min`` and ``max`` (as Point2f (a, b), differentiable) and the image (``image.data``, the
bitmap's own parameters) are exposed to ``mi.traverse``; the axes are fixed at load.
``params.update()`` checks them as the XML loader does (min and max finite and apart in both
coordinates, every texel finite: a value refused raises `whitted.plugin.params.PluginParameterError`
and the texture keeps the values it had). Any variant: the bitmap upsamples its own texels.

.. code-block:: xml

    <texture type="planar" name="diffuse_reflectance">
        <string name="axes" value="xz"/>
        <point name="min" x="-20" y="-60" z="0"/>
        <point name="max" x="20" y="-20" z="0"/>
        <string name="filename" value="textures/floor.png"/>
    </texture>
"""

import math

import drjit as dr
import mitsuba as mi

from ..plugin import footprint, params
from .mapping import ImageMapping


class Planar(ImageMapping):
    __doc__ = __doc__

    def __init__(self, props):
        super().__init__(props)
        self.axis_a, self.axis_b = params.axes(props, "planar", "axes", "xz")
        lo = props.get("min", mi.ScalarPoint3f(0, 0, 0)) if "min" in props else [0, 0]
        hi = props.get("max", mi.ScalarPoint3f(1, 1, 0)) if "max" in props else [1, 1]
        self.min = params.opaque(mi.Point2f(float(lo[0]), float(lo[1])))  # (a1, b1)
        self.max = params.opaque(mi.Point2f(float(hi[0]), float(hi[1])))  # (a2, b2)
        self.image = params.image(props, "planar")
        self._check_range()
        params.reject_unknown(props, "planar")
        self._accepted = params.Accepted(self, ("min", "max"), (("image", "data"),))

    def _check_range(self, named="planar"):
        lo, hi = self.corners()
        for name, corner in (("min", lo), ("max", hi)):
            if not all(math.isfinite(v) for v in corner):
                params.fail(named, name, f"must be finite, got ({corner[0]}, {corner[1]})")
        if not (hi[0] != lo[0] and hi[1] != lo[1]):
            params.fail(
                named,
                "max",
                f"must differ from 'min' in both coordinates (min = ({lo[0]}, {lo[1]}), max = ({hi[0]}, {hi[1]}))",
            )
        width, height = footprint.resolution(self.image)
        self.texels_per_unit = max(width / abs(hi[0] - lo[0]), height / abs(hi[1] - lo[1]))

    def footprint_rate(self, si, reach):
        """Texels that a footprint of this world size covers (`whitted.plugin.footprint`)."""
        return reach * self.texels_per_unit

    def corners(self):
        """((a1, b1), (a2, b2)) as Python floats."""
        return tuple(tuple(params.scalar_of(point[i]) for i in range(2)) for point in (self.min, self.max))

    def uv(self, p):
        """The brief's (s, t) at world points p."""
        s = (p[self.axis_a] - self.min.x) * dr.rcp(self.max.x - self.min.x)
        t = (p[self.axis_b] - self.min.y) * dr.rcp(self.max.y - self.min.y)
        return mi.Point2f(s, t)

    def st(self, si):
        return self.uv(si.p)

    def traverse(self, callback):
        callback.put("min", self.min, mi.ParamFlags.Differentiable)
        callback.put("max", self.max, mi.ParamFlags.Differentiable)
        callback.put("image", self.image, mi.ParamFlags.Differentiable)

    def parameters_changed(self, keys=[]):  # noqa: B006  (Mitsuba's signature)
        named = params.who(self, "planar")

        def check():
            self._check_range(named)
            params.check_image(named, "image", self.image)

        self._accepted.update(named, check)
        self._check_range(named)  # the texels per unit of the values kept
        for value in (self.min, self.max):
            params.opaque(value)

    def to_string(self):
        lo, hi = self.corners()
        return f"Planar[axes={'xyz'[self.axis_a]}{'xyz'[self.axis_b]}, min={lo}, max={hi}, image={self.image}]"
