"""
Sphere image mapping by arcsine (:monosp:`spheremap`)
-----------------------------------------------------

.. list-table::
 * - Parameter
   - Type
   - Description
   - Default
 * - image
   - texture
   - The image: a nested ``bitmap`` texture named "image" (its filter and wrap mode apply) ...
   - required, or:
 * - filename
   - string
   - ... the path of an image file, loaded as a ``bitmap`` (bilinear, wrap_mode clamp: the
     image's left and right edges are opposite sides of the sphere, so it does not wrap).
   -

The brief's mapping for a textured sphere, from the unit world-space shading normal n at the hit
point (outward for a sphere)::

    s = asin(n.x) / pi + 0.5        t = asin(n.y) / pi + 0.5

n.x and n.y are clamped to [-1, 1] first: a normalised vector can exceed 1 by a rounding error and
asin of that is NaN. The image is looked up at Mitsuba uv = (s, 1 - t), so the top of the image is
at the sphere's +y pole. The mapping ignores n.z: the front and back hemispheres (along z) show
the same image, mirrored -- that is the brief's formula, not an error here.

The image's parameters (``image.data``, ``image.to_uv``) are exposed to ``mi.traverse``;
``params.update()`` refuses texels that are not finite (`whitted.plugin.params.PluginParameterError`).
Any variant: the bitmap upsamples its own texels.

.. code-block:: xml

    <shape type="sphere">
        <bsdf type="phong">
            <texture type="spheremap" name="diffuse_reflectance">
                <string name="filename" value="textures/earth.png"/>
            </texture>
        </bsdf>
    </shape>
"""

import drjit as dr
import mitsuba as mi

from ..plugin import footprint, params
from .mapping import ImageMapping


class Spheremap(ImageMapping):
    __doc__ = __doc__

    def __init__(self, props):
        super().__init__(props)
        # s = 0 and s = 1 (n.x = -1 and +1) are opposite sides of the sphere: a filename's
        # image is read with wrap_mode "clamp", so that n.x = 1 does not blend in column 0.
        self.image = params.image(props, "spheremap", wrap_mode="clamp")
        self.texels = footprint.resolution(self.image)
        params.reject_unknown(props, "spheremap")
        self._accepted = params.Accepted(self, (), (("image", "data"),))

    @staticmethod
    def uv(n):
        """The brief's (s, t) for unit normals n."""
        # Clamp before asin: |n.x| may exceed 1 by rounding, and asin(1 + 1e-7) is NaN.
        s = dr.asin(dr.clip(n.x, -1.0, 1.0)) / dr.pi + 0.5
        t = dr.asin(dr.clip(n.y, -1.0, 1.0)) / dr.pi + 0.5
        return mi.Point2f(s, t)

    def footprint_rate(self, si, reach):
        """Texels that a footprint of this world size covers (`whitted.plugin.footprint`): on a
        sphere of curvature k the normal turns k reach radians, and s = asin(n.x) / pi
        stretches a turn of n.x by 1 / (pi sqrt(1 - n.x^2)); likewise t with n.y."""
        turn = reach * footprint.curvature(si)
        n = si.sh_frame.n
        # 1 - n^2 clamped away from 0: at n.x = +-1 the stretch is unbounded (one texel)
        stretch_s = self.texels[0] * dr.inv_pi * dr.rsqrt(dr.maximum(1.0 - dr.square(n.x), 1e-4))
        stretch_t = self.texels[1] * dr.inv_pi * dr.rsqrt(dr.maximum(1.0 - dr.square(n.y), 1e-4))
        return turn * dr.maximum(stretch_s, stretch_t)

    def st(self, si):
        return self.uv(si.sh_frame.n)  # (s, t) = (1/2, 1) is the image's top: the +y pole

    def traverse(self, callback):
        callback.put("image", self.image, mi.ParamFlags.Differentiable)

    def parameters_changed(self, keys=[]):  # noqa: B006  (Mitsuba's signature)
        named = params.who(self, "spheremap")
        self._accepted.update(named, lambda: params.check_image(named, "image", self.image))
        self.texels = footprint.resolution(self.image)

    def to_string(self):
        return f"Spheremap[image={self.image}]"
