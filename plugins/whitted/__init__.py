"""whitted-mitsuba: a classic Whitted ray tracer as Mitsuba 3 plugins, plus a numpy reference tracer.

``import whitted`` imports neither mitsuba nor drjit, so the reference tracer (`whitted.reference`)
runs without them. The Mitsuba side is reached through:

- `whitted.register()`: registers every plugin (textures ``checker3d``, ``spheremap``, ``planar``;
  BSDFs ``phong``, ``passthrough``; integrator ``whitted``) for the active Mitsuba variant, choosing
  one first if none is set (see `whitted.variant.choose`).
"""

__version__ = "0.1.0"


def register(variant: str | None = None) -> str:
    """Register all plugins for ``variant`` (or the active / automatically chosen one); returns it."""
    from .registry import register_all

    return register_all(variant)
