"""Mitsuba's own integrators as the command line names them: ``--integrator path:max_depth=8``,
and the names of the channels they render (`channel_names`: an AOV integrator renders more than
R, G and B)."""

from __future__ import annotations

import re

import mitsuba as mi

from ..errors import WhittedError
from .loading import mitsuba_message

# A comma starts a new key=value pair only where a key= follows: "aovs=dd:depth,nn:sh_normal" is
# one pair, whose value holds a comma, as Mitsuba's aov integrator takes it.
PAIR_START = re.compile(r",(?=\s*[A-Za-z_][A-Za-z0-9_.]*\s*=)")


def integrator_of(spec: str) -> dict:
    """``--integrator NAME[:key=value,...]`` as a Mitsuba plugin dict, e.g. "path:max_depth=8" ->
    {"type": "path", "max_depth": 8}. Values are read as integers, floats, booleans (true/false)
    or else strings, as Mitsuba's XML types them; a value may hold commas (a comma starts a new
    pair only before key=): "aov:aovs=dd:depth,nn:sh_normal" -> {"type": "aov", "aovs":
    "dd:depth,nn:sh_normal"}."""
    name, _, rest = spec.partition(":")
    if not name.strip() or not name.strip().replace("_", "").isalnum():
        raise WhittedError(f"--integrator '{spec}': expected NAME[:key=value,...], like path:max_depth=8")
    plugin: dict = {"type": name.strip()}
    for item in filter(None, (part.strip() for part in PAIR_START.split(rest))):
        key, equals, text = item.partition("=")
        if not equals or not key.strip():
            raise WhittedError(f"--integrator '{spec}': '{item}' is not key=value")
        if key.strip() in plugin:
            raise WhittedError(f"--integrator '{spec}': '{key.strip()}' is given twice")
        plugin[key.strip()] = _typed(text.strip().strip(","))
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


STOCK_NAMES = {
    "PathIntegrator": "path",
    "DirectIntegrator": "direct",
    "VolumetricPathIntegrator": "volpath",
    "AOVIntegrator": "aov",
    "PRBIntegrator": "prb",
    "PRBVolpathIntegrator": "prbvolpath",
    "MomentIntegrator": "moment",
    "DepthIntegrator": "depth",
    "ParticleTracerIntegrator": "ptracer",
}


def plugin_name(integrator) -> str:
    """The XML name of a Mitsuba integrator, as the user writes it (its class name otherwise)."""
    name = integrator.class_name()
    return STOCK_NAMES.get(name, STOCK_NAMES.get(type(integrator).__name__, name))


def channel_names(integrator, count: int, alpha: bool = False) -> tuple[str, ...]:
    """The names of the ``count`` channels ``mi.render`` returns with ``integrator`` (the film's
    ``alpha``: pixel_format rgba), as Mitsuba names them in its own EXR files: R, G, B (and A),
    then each AOV. Mitsuba 3.9's ``aov`` integrator returns the images of its nested integrators
    first (the first one's as R, G, B, the next ones' as name.R, ...), then its own AOVs, and no
    R, G, B at all when it nests none."""
    colour = ("R", "G", "B", "A") if alpha else ("R", "G", "B")
    aovs = [str(name) for name in integrator.aov_names()]
    if not aovs and count == len(colour):
        return colour
    if count == len(colour) + len(aovs):  # a plugin's own AOVs after the film's colour
        return colour + tuple(aovs)
    nested, own, k = [], [], 0
    while k < len(aovs):
        prefix = aovs[k].rsplit(".", 1)[0]
        if aovs[k : k + 4] == [f"{prefix}.{c}" for c in "RGBA"]:
            nested.append(prefix)
            k += 4
        else:
            own.append(aovs[k])
            k += 1
    names: list[str] = []
    for index, prefix in enumerate(nested):
        names += colour if index == 0 else [f"{prefix}.{c}" for c in colour]
    names += own
    if len(names) == count:
        return tuple(names)
    return tuple(f"channel{k}" for k in range(count))  # a layout this version does not know
