"""Registering our plugins with Mitsuba, once per variant (`whitted.register`).

Plugin classes derive from the active variant's base classes (mi.BSDF, mi.Texture, ...), so a
plugin module defines its class at module level, as Mitsuba's own Python plugins do, and is
imported once the variant is set: for each further variant it is executed again
(``importlib.reload``), the classes of the variants before it staying registered as they were.
The classes are recorded per variant (`whitted.plugin.classes`) and registered under their XML
names. A module that a plugin's class derives from comes before it in `MODULES`.
"""

from __future__ import annotations

import importlib
import sys
import warnings

import mitsuba as mi

from .plugin import classes
from .plugin.variant import activate

MODULES = (  # in the order they are (re)loaded: base classes before the plugins that derive from them
    "whitted.textures.mapping",
    "whitted.textures.planar",
    "whitted.textures.spheremap",
    "whitted.textures.checker3d",
    "whitted.bsdfs.phong",
    "whitted.bsdfs.passthrough",
    "whitted.integrators.whitted",
)
PLUGINS = (  # (XML name, kind, module, class): BSDFs nested by others come first
    ("planar", "texture", "whitted.textures.planar", "Planar"),
    ("spheremap", "texture", "whitted.textures.spheremap", "Spheremap"),
    ("checker3d", "texture", "whitted.textures.checker3d", "Checker3d"),
    ("phong", "bsdf", "whitted.bsdfs.phong", "Phong"),
    ("passthrough", "bsdf", "whitted.bsdfs.passthrough", "Passthrough"),
    ("whitted", "integrator", "whitted.integrators.whitted", "Whitted"),
)
_defined_for: dict[str, str] = {}  # module -> the variant its classes were last defined for


def register_all(variant: str | None = None) -> str:
    """Activate ``variant`` (see `whitted.plugin.variant.activate`) and register every plugin for
    it; returns the variant."""
    active, warning = activate(variant)
    if warning:
        warnings.warn(warning, RuntimeWarning, stacklevel=2)
    if not classes.registered(active):
        for name in MODULES:
            if _defined_for.get(name) != active:
                module = sys.modules.get(name)
                if module is None:
                    importlib.import_module(name)
                else:
                    importlib.reload(module)
                _defined_for[name] = active
        registrars = {"texture": mi.register_texture, "bsdf": mi.register_bsdf, "integrator": mi.register_integrator}
        defined = {}
        for name, kind, module_name, class_name in PLUGINS:
            cls = getattr(sys.modules[module_name], class_name)
            defined[name] = cls
            registrars[kind](name, lambda props, cls=cls: cls(props))
        classes.record(active, defined)
    return active
