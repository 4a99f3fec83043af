"""Our plugin classes, per variant: "is it ours?" asked by type, never by a method's name.

Plugin classes derive from the active variant's base classes (mi.BSDF, mi.Texture, ...), so each
variant has its own; `whitted.registry` defines and records them here when it registers them.
Every layer asks here, none imports the registry: the registry, at the package's top, imports
every plugin.
"""

from __future__ import annotations

import mitsuba as mi

_classes: dict[str, dict[str, type]] = {}  # variant -> XML name -> class


def record(variant: str, classes: dict[str, type]) -> None:
    """Keep the classes registered for ``variant``."""
    _classes[variant] = dict(classes)


def registered(variant: str) -> bool:
    """Whether our plugins are registered for ``variant``."""
    return variant in _classes


def plugin_class(name: str) -> type:
    """The class registered as ``name`` for the active variant (after whitted.register())."""
    return _classes[mi.variant()][name]


def is_plugin(obj, *names: str) -> bool:
    """Whether ``obj`` is an instance of one of our plugins ``names`` (all of them when none are
    given), for the active variant."""
    classes = _classes.get(mi.variant(), {})
    wanted = tuple(cls for name, cls in classes.items() if not names or name in names)
    return bool(wanted) and isinstance(obj, wanted)


def type_name(obj) -> str:
    """The type of a plugin object as a reader knows it: our XML name ('phong', 'passthrough',
    ...) for ours, Mitsuba's class name ('SmoothDielectric', 'Sphere', 'PointLight') for its own."""
    for name, cls in _classes.get(mi.variant(), {}).items():
        if isinstance(obj, cls):
            return name
    return obj.class_name()
