"""Registering our plugins with Mitsuba, once per variant.

Plugin classes derive from the active variant's base classes (mi.BSDF, mi.Texture, ...), so each
plugin module exposes ``define()``, called after the variant is set; the classes are kept per
variant and registered under their XML names.
"""

from __future__ import annotations

import importlib

PLUGINS = (  # (XML name, kind, module): BSDFs nested by others come first
    ("planar", "texture", "textures.planar"),
    ("spheremap", "texture", "textures.spheremap"),
    ("checker3d", "texture", "textures.checker3d"),
    ("phong", "bsdf", "bsdfs.phong"),
    ("passthrough", "bsdf", "bsdfs.passthrough"),
    ("whitted", "integrator", "integrators.whitted"),
)

_classes: dict[str, dict[str, type]] = {}


def register_all(variant: str | None = None) -> str:
    """Activate ``variant`` (see whitted.variant.activate) and register every plugin for it."""
    import mitsuba as mi

    from .variant import activate

    active, warning = activate(variant)
    if warning:
        import warnings

        warnings.warn(warning, RuntimeWarning, stacklevel=2)
    if active not in _classes:
        registrars = {"texture": mi.register_texture, "bsdf": mi.register_bsdf,
                      "integrator": mi.register_integrator}
        classes = {}
        for name, kind, module in PLUGINS:
            cls = importlib.import_module(f"whitted.{module}").define()
            classes[name] = cls
            registrars[kind](name, lambda props, cls=cls: cls(props))
        _classes[active] = classes
    return active


def plugin_class(name: str) -> type:
    """The class registered as ``name`` for the active variant (after register_all)."""
    import mitsuba as mi

    return _classes[mi.variant()][name]


def is_plugin(obj, *names: str) -> bool:
    """Whether ``obj`` is an instance of one of our plugins ``names`` (all of them when none are
    given), for the active variant: "is it ours?" asked by type, never by a method's name."""
    import mitsuba as mi

    classes = _classes.get(mi.variant(), {})
    wanted = tuple(cls for name, cls in classes.items() if not names or name in names)
    return bool(wanted) and isinstance(obj, wanted)
