"""Loading a scene file for the Mitsuba engine, with the user's overrides and one-line errors.

Resolution, samples per pixel and depth are scene parameters: a scene declares
``<default name="width" value="512"/>`` (and height, spp, max_depth) and uses ``$width``;
the CLI's --size / --spp / --aa / --max-depth override those defaults. An override that the scene
does not declare is an error, not silently ignored.

Mitsuba's own parse errors arrive as long multi-line RuntimeErrors; `load_scene` turns them into
one `WhittedError` line naming the file, line and problem.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ElementTree
from pathlib import Path

from .errors import WhittedError

SCENE_VERSION = "3.0.0"


def read_defaults(path: str | Path) -> dict[str, str]:
    """The scene's top-level ``<default>`` parameters (name -> value); checks the file is a scene."""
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
    return {node.get("name"): node.get("value") for node in root.findall("default")}


def check_overrides(path: str | Path, overrides: dict[str, object]) -> dict[str, str]:
    """Overrides as strings, each one checked against the scene's declared defaults."""
    declared = read_defaults(path)
    for name in overrides:
        if name not in declared:
            raise WhittedError(f"{path}: the scene has no <default name=\"{name}\"> to override "
                               f"(declare it and use ${name} where it belongs)")
    return {name: str(value) for name, value in overrides.items()}


def mitsuba_message(error: Exception) -> str:
    """One line from a Mitsuba loader error: location + the innermost message."""
    text = str(error).strip()
    text = re.sub(r"^\[[\w.]+:\d+\]\s*", "", text)
    first, _, rest = text.partition("\n")
    if "Traceback (most recent call last)" in rest or "Traceback" in first:
        last = [line for line in text.splitlines() if line.strip()][-1]
        inner = re.sub(r"^\w+(\.\w+)*(Error|Exception): ", "", last.strip())
        location = re.sub(r":\s*failed to instantiate.*$", "", first)
        location = re.sub(r":\s*Traceback.*$", "", location)
        return f"{location}: {inner}"
    details = "; ".join(line.strip(" -") for line in rest.splitlines() if line.strip())
    return f"{first} {details}".strip() if details else first


def load_scene(path: str | Path, overrides: dict[str, object] | None = None):
    """Load ``path`` with Mitsuba (variant already set, plugins registered) and check it.

    Returns the mi.Scene. When its integrator is ours, the scene is inspected as a render would
    (unsupported BSDFs or lights raise here, at load, not half-way through a render).
    """
    import mitsuba as mi

    values = check_overrides(path, overrides or {})
    try:
        scene = mi.load_file(str(path), **values)
    except RuntimeError as exc:
        raise WhittedError(mitsuba_message(exc)) from None
    if not scene.sensors():
        raise WhittedError(f"{path}: the scene has no <sensor> (a camera) to render from")
    integrator = scene.integrator()
    if hasattr(integrator, "prepare"):
        try:
            integrator.prepare(scene)
        except WhittedError as exc:
            raise WhittedError(f"{path}: {exc}") from None
    return scene
