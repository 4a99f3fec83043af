"""whitted-mitsuba: a classic Whitted ray tracer as Mitsuba 3 plugins, plus a numpy reference tracer.

The package's public face (docs/python.md is the whole guide):

- `whitted.register()`: registers every plugin (textures ``checker3d``, ``spheremap``, ``planar``;
  BSDFs ``phong``, ``passthrough``; integrator ``whitted``) for the active Mitsuba variant, choosing
  one first if none is set (`whitted.plugin.variant.choose`);
- `whitted.load_file(path, **defaults)`: registers, then loads a scene file as the command line
  does (read once, its values checked, serially, what its whitted integrator will simulate read),
  so that a scene it cannot render is refused here with a `WhittedError` naming the file and
  element; ``path`` may also name a shipped scene ("brief", "stages/04_shadows",
  "mitsuba/cornell_box");
- `whitted.render_file(path, ...)`: renders a file as ``whitted render`` does: (image, stats).

``import whitted`` imports neither mitsuba nor drjit, so the reference tracer (`whitted.reference`)
runs without them; the layers are folders (README's layout): the plugins (`bsdfs`, `textures`,
`integrators`, and what they share, `plugin`), the scene file (`scene`), the camera rays
(`sampling`), one render (`render`), image files and colour (`images`), the reference
(`reference`) and the commands (`tools`); `errors`, `raykinds` and `interrupts` are words every
layer shares. `libllvm` runs first: it points Dr.Jit at the libLLVM installed with whitted, which
only works before drjit is imported (import whitted before mitsuba; docs/install.md says more).
"""

__version__ = "0.1.0"

from . import libllvm  # noqa: E402  (first: points Dr.Jit at whitted's libLLVM before drjit is imported)

libllvm.point_drjit_at_it()

from .errors import WhittedError  # noqa: E402, F401  (no Mitsuba: the one exception type of the package)


def register(variant: str | None = None) -> str:
    """Register all plugins for ``variant`` (or the active / automatically chosen one); returns it."""
    from .registry import register_all

    return register_all(variant)


def load_file(path, *, variant: str | None = None, inspect: bool = True, **defaults):
    """The mi.Scene of the scene file ``path`` (or of the shipped scene it names), its
    ``<default>`` parameters set from ``defaults`` (``width=64, spp=4``), the plugins registered
    for ``variant`` first; ``inspect`` False: its whitted integrator does not read it at load (for
    a render by another integrator). Raises `WhittedError` for what cannot be rendered."""
    from .scene.checks import check_scene
    from .scene.file import read
    from .scene.shipped import resolve

    scene = read(resolve(str(path)))
    check_scene(scene, defaults)
    register(variant)
    from .render.loading import load_into_mitsuba

    return load_into_mitsuba(scene, defaults, inspect=inspect)


def render_file(scene_path, **options):
    """Render ``scene_path`` as ``whitted render`` does: (image (H, W, C), RenderStats); the
    options are `whitted.render.render_file`'s."""
    from .render import render_file as render

    return render(scene_path, **options)
