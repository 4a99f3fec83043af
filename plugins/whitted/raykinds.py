"""The kinds of ray a Whitted tracer casts, counted by both engines and shown in every report.

Neither Mitsuba nor numpy: the reference tracer, the integrator, the statistics line and the study
all read the kinds from here.
"""

from __future__ import annotations

from enum import IntEnum


class RayKind(IntEnum):
    """A ray's job; its value indexes the per-kind counters."""

    CAMERA = 0       # from the camera through a pixel
    SHADOW = 1       # from a hit point toward a point light (one per surface crossed, tinted)
    REFLECTED = 2    # a perfect-mirror child
    REFRACTED = 3    # a child through glass (dielectric, thindielectric)
    PASSTHROUGH = 4  # a child straight through a pass-through surface

    @property
    def key(self) -> str:
        """The name in counters and files: 'camera', 'shadow', ..., 'passthrough'."""
        return self.name.lower()

    @property
    def label(self) -> str:
        """The name a reader sees: 'pass-through' for PASSTHROUGH."""
        return "pass-through" if self is RayKind.PASSTHROUGH else self.key


RAY_KINDS = tuple(kind.key for kind in RayKind)  # ('camera', 'shadow', 'reflected', ...)
