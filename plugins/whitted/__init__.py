"""whitted-mitsuba: a classic Whitted ray tracer as Mitsuba 3 plugins, plus a numpy reference tracer.

``import whitted`` imports neither mitsuba nor drjit, so the reference tracer (`whitted.reference`)
runs without them. The Mitsuba side is reached through (docs/python.md is the whole guide):

- `whitted.register()`: registers every plugin (textures ``checker3d``, ``spheremap``, ``planar``;
  BSDFs ``phong``, ``passthrough``; integrator ``whitted``) for the active Mitsuba variant, choosing
  one first if none is set (see `whitted.variant.choose`);
- `whitted.load_file(path, **defaults)`: registers, then loads a scene file as the command line
  does (serially, its values checked, what its whitted integrator will simulate read), so that a
  scene it cannot render is refused here with a `WhittedError` naming the file and element;
  ``path`` may also name a shipped scene ("brief", "stages/04_shadows", "mitsuba/cornell_box").
"""

__version__ = "0.1.0"

from .errors import WhittedError  # noqa: E402  (no Mitsuba: the one exception type of the package)


def register(variant: str | None = None) -> str:
    """Register all plugins for ``variant`` (or the active / automatically chosen one); returns it."""
    from .registry import register_all

    return register_all(variant)


def load_file(path, *, variant: str | None = None, **defaults):
    """The mi.Scene of the scene file ``path`` (or of the shipped scene it names), its
    ``<default>`` parameters set from ``defaults`` (``width=64, spp=4``), the plugins registered
    for ``variant`` first. Raises `whitted.errors.WhittedError` for what cannot be rendered."""
    from .loading import load_scene
    from .shipped import resolve

    register(variant)
    return load_scene(resolve(str(path)), defaults)
