"""Registering our plugins with Mitsuba, once per variant (`whitted.register`).

Plugin classes derive from the active variant's base classes (mi.BSDF, mi.Texture, ...), so each
plugin module exposes ``define()``, called after the variant is set; the classes are recorded per
variant (`whitted.plugin.classes`) and registered under their XML names.
"""

from __future__ import annotations

import warnings

import mitsuba as mi

from .bsdfs import passthrough, phong
from .integrators import whitted
from .plugin import classes
from .plugin.variant import activate
from .textures import checker3d, planar, spheremap

PLUGINS = (  # (XML name, kind, module): BSDFs nested by others come first
    ("planar", "texture", planar),
    ("spheremap", "texture", spheremap),
    ("checker3d", "texture", checker3d),
    ("phong", "bsdf", phong),
    ("passthrough", "bsdf", passthrough),
    ("whitted", "integrator", whitted),
)


def register_all(variant: str | None = None) -> str:
    """Activate ``variant`` (see `whitted.plugin.variant.activate`) and register every plugin for
    it; returns the variant."""
    active, warning = activate(variant)
    if warning:
        warnings.warn(warning, RuntimeWarning, stacklevel=2)
    if not classes.registered(active):
        registrars = {"texture": mi.register_texture, "bsdf": mi.register_bsdf, "integrator": mi.register_integrator}
        defined = {}
        for name, kind, module in PLUGINS:
            cls = module.define()
            defined[name] = cls
            registrars[kind](name, lambda props, cls=cls: cls(props))
        classes.record(active, defined)
    return active
