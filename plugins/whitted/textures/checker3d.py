"""
Procedural checker on world coordinates (:monosp:`checker3d`)
-------------------------------------------------------------

.. list-table::
 * - Parameter
   - Type
   - Description
   - Default
 * - color0
   - rgb
   - Colour where the cell index sum is even.
   - (0, 0, 0)
 * - color1
   - rgb
   - Colour where it is odd.
   - (0.8, 0, 0.8)
 * - axes
   - string
   - The two world axes (a, b) of the pattern, as letters.
   - "yz"
 * - scale
   - float
   - Cell size in world units (> 0).
   - 1
 * - rounding
   - string
   - "trunc": C's int() (toward zero), exactly the brief; "floor": a seamless checker.
   - "trunc"

The brief's procedural pattern, on the world coordinates of the hit point p, with
A = p[a] / scale and B = p[b] / scale::

    trunc:  i = int(A) + int(B)           (C++: ((int(y) + int(z)) % 2 == 0) -> color0)
    floor:  i = floor(A) + floor(B)
    colour = color0 if i is even else color1

With "trunc" the cells touching 0 are twice as wide (int() maps (-1, 1) to 0), as in the brief's
picture; "floor" gives equal cells everywhere. Cell indices are exact for |A|, |B| < 2^23.

``color0``, ``color1`` (differentiable) and ``scale`` (differentiable, discontinuous: it moves
the cell edges) are exposed to ``mi.traverse``, and ``params.update()`` checks them as the XML
loader does (colours finite and not negative, scale > 0: a value refused raises
`whitted.plugin.params.PluginParameterError` and the texture keeps the values it had); the axes and
the rounding are fixed at load. In a spectral variant each colour is the spectrum Mitsuba's
``srgb`` upsamples it to, in a mono one its luminance (``eval_3`` gives the RGB in any variant).

.. code-block:: xml

    <texture type="checker3d" name="diffuse_reflectance">
        <string name="axes" value="yz"/>
        <string name="rounding" value="trunc"/>
    </texture>
"""

import drjit as dr
import mitsuba as mi

from ..plugin import params


class Checker3d(mi.Texture):
    __doc__ = __doc__

    def __init__(self, props):
        super().__init__(props)
        self.color0 = params.opaque(mi.Color3f(params.colour(props, "checker3d", "color0", 0.0)))
        self.color1 = params.opaque(mi.Color3f(params.colour(props, "checker3d", "color1", [0.8, 0.0, 0.8])))
        self.axis_a, self.axis_b = params.axes(props, "checker3d", "axes", "yz")
        self.scale = params.opaque(
            mi.Float(params.number(props, "checker3d", "scale", 1.0, minimum=0.0, exclusive=True))
        )
        self.rounding = params.choice(props, "checker3d", "rounding", "trunc", ("trunc", "floor"))
        params.reject_unknown(props, "checker3d")
        self._spectra = (params.Upsampled(self.color0), params.Upsampled(self.color1))
        self._accepted = params.Accepted(self, ("color0", "color1", "scale"))

    def odd(self, p):
        """True where the cell index sum at world points p is odd (colour1)."""
        round_cell = dr.trunc if self.rounding == "trunc" else dr.floor
        index = round_cell(p[self.axis_a] / self.scale) + round_cell(p[self.axis_b] / self.scale)
        # The parity of a float integer, exact below 2^24 and free of int overflow.
        return dr.abs(index - 2.0 * dr.floor(0.5 * index)) > 0.5

    def eval(self, si, active=True):
        first, second = self._spectra
        return dr.select(self.odd(si.p), second.of(self.color1, si), first.of(self.color0, si))

    def eval_3(self, si, active=True):
        return dr.select(self.odd(si.p), mi.Color3f(self.color1), mi.Color3f(self.color0))

    def footprint_rate(self, si, footprint):
        """Cells that a footprint of this world size covers (`whitted.plugin.footprint`)."""
        return footprint / self.scale

    def eval_1(self, si, active=True):
        # the mean of the RGB (the same number in the rgb and spectral variants), mono's luminance
        return dr.mean(self.eval(si, active) if mi.is_monochromatic or mi.is_rgb else self.eval_3(si, active))

    def mean(self):
        if mi.is_monochromatic:
            return 0.5 * params.scalar_of(mi.luminance(self.color0 + self.color1))
        return 0.5 * params.scalar_of(dr.mean(self.color0 + self.color1))

    def is_spatially_varying(self):
        return True

    def traverse(self, callback):
        callback.put("color0", self.color0, mi.ParamFlags.Differentiable)
        callback.put("color1", self.color1, mi.ParamFlags.Differentiable)
        callback.put("scale", self.scale, mi.ParamFlags.Differentiable | mi.ParamFlags.Discontinuous)

    def parameters_changed(self, keys=[]):  # noqa: B006  (Mitsuba's signature)
        named = params.who(self, "checker3d")

        def check():  # the constructor's rules
            params.check_colour(named, "color0", self.color0)
            params.check_colour(named, "color1", self.color1)
            params.check_number(named, "scale", self.scale, minimum=0.0, exclusive=True)

        self._accepted.update(named, check)
        for value in (self.color0, self.color1, self.scale):
            params.opaque(value)
        for spectrum, value in zip(self._spectra, (self.color0, self.color1)):
            spectrum.refresh(value)

    def to_string(self):
        return (
            f"Checker3d[axes={'xyz'[self.axis_a]}{'xyz'[self.axis_b]}, scale={self.scale}, "
            f"rounding={self.rounding}, color0={list(self.color0)}, color1={list(self.color1)}]"
        )
