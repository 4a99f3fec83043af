"""The kinds of ray a Whitted tracer casts, counted by both engines and shown in every report.

Neither Mitsuba nor numpy: the reference tracer, the integrator, the statistics line and the study
all read the kinds from here.
"""

from __future__ import annotations

from enum import IntEnum


class RayKind(IntEnum):
    """A ray's job; its value indexes the per-kind counters."""

    CAMERA = 0  # from the camera through a pixel
    SHADOW = 1  # from a hit point toward a point light (one per surface crossed, tinted)
    REFLECTED = 2  # a perfect-mirror child
    REFRACTED = 3  # a child through glass (dielectric, thindielectric)
    PASSTHROUGH = 4  # a child straight through a pass-through surface

    @property
    def key(self) -> str:
        """The kind's one name, everywhere: 'camera', 'shadow', 'reflected', 'refracted',
        'passthrough' -- in counters (``ray_counts()``), files (CSV columns ``rays_<key>``, EXR
        headers) and the statistics line alike. 'passthrough' is the name the user already
        writes (``<bsdf type="passthrough">``) and the one the Effects record, the reference
        tracer and every file use; a word without a hyphen, it is also an identifier."""
        return self.name.lower()

    @property
    def label(self) -> str:
        """The name a reader sees: the same as `key` (one name for each kind)."""
        return self.key


RAY_KINDS = tuple(kind.key for kind in RayKind)  # ('camera', 'shadow', 'reflected', ...)
