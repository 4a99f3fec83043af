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

.. code-block:: xml

    <texture type="planar" name="diffuse_reflectance">
        <string name="axes" value="xz"/>
        <point name="min" x="-20" y="-60" z="0"/>
        <point name="max" x="20" y="-20" z="0"/>
        <string name="filename" value="textures/floor.png"/>
    </texture>
"""

import drjit as dr
import mitsuba as mi

from .. import params


def define():
    class Planar(mi.Texture):
        __doc__ = __doc__

        def __init__(self, props):
            super().__init__(props)
            self.axis_a, self.axis_b = params.axes(props, "planar", "axes", "xz")
            lo = props.get("min", mi.ScalarPoint3f(0, 0, 0)) if "min" in props else [0, 0]
            hi = props.get("max", mi.ScalarPoint3f(1, 1, 0)) if "max" in props else [1, 1]
            self.a1, self.b1 = float(lo[0]), float(lo[1])
            self.a2, self.b2 = float(hi[0]), float(hi[1])
            if not (self.a2 != self.a1 and self.b2 != self.b1):
                params.fail("planar", "max", "must differ from 'min' in both coordinates "
                                             f"(min = ({self.a1}, {self.b1}), max = ({self.a2}, {self.b2}))")
            self.image = params.image(props, "planar")
            params.reject_unknown(props, "planar")

        def uv(self, p):
            """The brief's (s, t) at world points p."""
            s = (p[self.axis_a] - self.a1) / (self.a2 - self.a1)
            t = (p[self.axis_b] - self.b1) / (self.b2 - self.b1)
            return mi.Point2f(s, t)

        def eval(self, si, active=True):
            st = self.uv(si.p)
            lookup = mi.SurfaceInteraction3f(si)
            lookup.uv = mi.Point2f(st.x, 1.0 - st.y)  # t = 0 is the bottom row, as in OpenGL
            return self.image.eval(lookup, active)

        def eval_1(self, si, active=True):
            return dr.mean(self.eval(si, active))

        def mean(self):
            return self.image.mean()

        def is_spatially_varying(self):
            return True

        def traverse(self, callback):
            callback.put("image", self.image, mi.ParamFlags.NonDifferentiable)

        def to_string(self):
            return (f"Planar[axes={'xyz'[self.axis_a]}{'xyz'[self.axis_b]}, "
                    f"min=({self.a1}, {self.b1}), max=({self.a2}, {self.b2}), image={self.image}]")

    return Planar
