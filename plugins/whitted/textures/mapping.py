"""What ``planar`` and ``spheremap`` share: an image looked up at the (s, t) that they compute.

Each computes the brief's (s, t) at a hit (``st(si)``); the image is looked up at Mitsuba uv
(s, 1 - t): t = 0 is the image's *bottom* row, as with OpenGL texture coordinates in the brief
(Mitsuba's bitmap has v = 0 at its top row). Not a plugin of its own: a base class, defined for
each variant before the plugins that derive from it (`whitted.registry`).
"""

import drjit as dr
import mitsuba as mi


class ImageMapping(mi.Texture):
    image: mi.Texture  # set by the subclass: a bitmap

    def st(self, si):
        """The brief's (s, t) at ``si``: each mapping's own formula."""
        raise NotImplementedError

    def eval(self, si, active=True):
        st = self.st(si)
        lookup = mi.SurfaceInteraction3f(si)
        lookup.uv = mi.Point2f(st.x, 1.0 - st.y)  # t = 0 is the bottom row, as in OpenGL
        return self.image.eval(lookup, active)

    def eval_1(self, si, active=True):
        return dr.mean(self.eval(si, active))

    def mean(self):
        return self.image.mean()

    def is_spatially_varying(self):
        return True
