"""Mitsuba's own integrators as the command line names them: ``--integrator path:max_depth=8``."""

from __future__ import annotations

from .errors import WhittedError


def integrator_of(spec: str) -> dict:
    """``--integrator NAME[:key=value,...]`` as a Mitsuba plugin dict, e.g. "path:max_depth=8" ->
    {"type": "path", "max_depth": 8}. Values are read as integers, floats, booleans (true/false)
    or else strings, as Mitsuba's XML types them."""
    name, _, rest = spec.partition(":")
    if not name.strip() or not name.strip().replace("_", "").isalnum():
        raise WhittedError(f"--integrator '{spec}': expected NAME[:key=value,...], like path:max_depth=8")
    plugin: dict = {"type": name.strip()}
    for item in filter(None, (part.strip() for part in rest.split(","))):
        key, equals, text = item.partition("=")
        if not equals or not key.strip():
            raise WhittedError(f"--integrator '{spec}': '{item}' is not key=value")
        plugin[key.strip()] = _typed(text.strip())
    return plugin


def _typed(text: str):
    if text.lower() in ("true", "false"):
        return text.lower() == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def load_integrator(spec: str):
    """The Mitsuba integrator ``spec`` names (`integrator_of`), or one clear error line."""
    import mitsuba as mi

    from .loading import mitsuba_message

    plugin = integrator_of(spec)
    try:
        integrator = mi.load_dict(plugin, parallel=False)
    except (RuntimeError, TypeError, ValueError) as exc:
        message = mitsuba_message(exc)
        if "not found" in message and "Plugin" in message:
            message = f"Mitsuba has no integrator called '{plugin['type']}' (path, direct, volpath, prb, ...)"
        raise WhittedError(f"--integrator '{spec}': {message}") from None
    if not isinstance(integrator, mi.Integrator):
        raise WhittedError(f"--integrator '{spec}': '{plugin['type']}' is not an integrator")
    return integrator


STOCK_NAMES = {"PathIntegrator": "path", "DirectIntegrator": "direct", "VolumetricPathIntegrator":
               "volpath", "AOVIntegrator": "aov", "PRBIntegrator": "prb", "PRBVolpathIntegrator":
               "prbvolpath", "MomentIntegrator": "moment", "DepthIntegrator": "depth",
               "ParticleTracerIntegrator": "ptracer"}


def plugin_name(integrator) -> str:
    """The XML name of a Mitsuba integrator, as the user writes it (its class name otherwise)."""
    name = integrator.class_name()
    return STOCK_NAMES.get(name, STOCK_NAMES.get(type(integrator).__name__, name))
