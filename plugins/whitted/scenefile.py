"""A scene file as written: its XML tree, its ``<default>`` parameters and their ``$name`` uses.

Both engines start here, each parsing the file once: the Mitsuba side (`whitted.loading`) checks
what Mitsuba would take silently and then hands the file to Mitsuba's own loader; the reference
(`whitted.reference.reader`) reads its plain dataclasses from the same tree. Neither Mitsuba nor
numpy is imported.

A scene declares ``<default name="spp" value="4"/>`` at its top level and writes ``$spp`` where the
value belongs; an override (``--spp 16``, ``-D spp=16``) replaces the declared value, and one
that the scene does not declare is an error, not silently ignored (as Mitsuba's own loader
would).
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass
from pathlib import Path

from .errors import WhittedError

SCENE_VERSION = "3.0.0"
PARAMETER = re.compile(r"\$([A-Za-z_][A-Za-z0-9_]*)")  # $name, as Mitsuba's loader reads it


@dataclass
class SceneFile:
    path: Path
    root: ElementTree.Element      # <scene>
    defaults: dict[str, str]       # the top-level <default> parameters, name -> value

    def values(self, overrides: dict[str, object] | None = None) -> dict[str, str]:
        """The defaults with ``overrides`` applied, each override checked against the declared
        defaults (as strings, the way Mitsuba takes them)."""
        values = dict(self.defaults)
        for name, value in (overrides or {}).items():
            if name not in self.defaults:
                raise WhittedError(f"{self.path}: the scene has no <default name=\"{name}\"> to override "
                                   f"(declare it and use ${name} where it belongs)")
            values[name] = str(value)
        return values

    def overrides(self, overrides: dict[str, object] | None) -> dict[str, str]:
        """Only the ``overrides`` (checked, as strings): what Mitsuba's loader is given."""
        values = self.values(overrides)
        return {name: values[name] for name in (overrides or {})}


def read(path: str | Path) -> SceneFile:
    """Parse ``path``: a Mitsuba 3 <scene> with a version, and well-formed <default>s."""
    path = Path(path)
    if not path.is_file():
        raise WhittedError(f"{path}: scene file not found")
    try:
        root = ElementTree.parse(path).getroot()
    except ElementTree.ParseError as exc:
        raise WhittedError(f"{path}: not a valid XML file ({exc})") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise WhittedError(f"{path}: cannot be read ({exc})") from None
    if root.tag != "scene":
        raise WhittedError(f"{path}: the root element is <{root.tag}>, not <scene>")
    version = root.get("version")
    if version is None:
        raise WhittedError(f"{path}: <scene> has no version attribute (use version=\"{SCENE_VERSION}\")")
    if not re.fullmatch(r"[23]\.\d+\.\d+", version):
        raise WhittedError(f"{path}: scene version '{version}' is not supported (use {SCENE_VERSION})")
    defaults = {}
    for node in root.iter("default"):
        name, value = node.get("name"), node.get("value")
        if not name or value is None:
            raise WhittedError(f"{path}: <default name=\"{name}\"> needs both a name and a value")
        if node not in list(root):
            raise WhittedError(f"{path}: <default name=\"{name}\"> must be at the top level of <scene>")
        defaults[name] = value
    return SceneFile(path, root, defaults)


def substitute(text: str, values: dict[str, str], missing=None) -> str:
    """``text`` with every ``$name`` replaced by ``values[name]``. A name without a value is left
    as it is, or passed to ``missing(name)`` (which returns the replacement or raises)."""
    def replace(match):
        name = match.group(1)
        if name in values:
            return values[name]
        return match.group(0) if missing is None else missing(name)

    return PARAMETER.sub(replace, text)
