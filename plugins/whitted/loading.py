"""Loading a scene file for the Mitsuba engine, with the user's overrides and one-line errors.

Resolution, samples per pixel and depth are scene parameters: a scene declares
``<default name="width" value="512"/>`` (and height, spp, max_depth) and uses ``$width``;
the CLI's --size / --spp / --aa / --max-depth override those defaults. An override that the scene
does not declare is an error, not silently ignored.

Mitsuba's own parse errors arrive as long multi-line RuntimeErrors; `load_scene` turns them into
one `WhittedError` line naming the file, line and problem.
"""

from __future__ import annotations

import math
import re
import warnings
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
    defaults = {}
    for node in root.findall("default"):
        name, value = node.get("name"), node.get("value")
        if not name or value is None:
            raise WhittedError(f"{path}: <default name=\"{name}\"> needs both a name and a value")
        defaults[name] = value
    return defaults


# Parameters that must be positive / at least 1 / within [0, 1] wherever they appear as numbers.
POSITIVE = {"radius", "int_ior", "ext_ior", "exponent", "scale"}
AT_LEAST_ONE = {"width", "height", "sample_count", "max_depth"}
UNIT_RANGE = {"transmittance", "reflectivity", "specular_transmittance"}
NON_NEGATIVE_COLOURS = {"intensity", "diffuse_reflectance", "reflectance", "specular_reflectance",
                        "ambient", "background", "color0", "color1"}
VALUE_TAGS = {"float", "integer", "rgb", "point", "vector"}
INT32_MAX = 2 ** 31 - 1


def _describe(node, parent) -> str:
    """How the user finds the element: <float name="radius"> in <shape type="sphere" id="...">."""
    here = f'<{node.tag} name="{node.get("name")}">'
    if parent is None:
        return here
    owner = " ".join(f'{key}="{parent.get(key)}"' for key in ("type", "id") if parent.get(key))
    return f"{here} in <{parent.tag}{' ' + owner if owner else ''}>"


def _numbers(node, values: dict[str, str]) -> list[float]:
    """The numbers an element gives (value="a, b, c" or x/y/z), with $name substituted."""
    def resolve(text: str) -> str:
        for name, value in values.items():
            text = text.replace(f"${name}", value)
        return text

    if node.get("value") is not None:
        parts = resolve(node.get("value")).replace(",", " ").split()
    else:
        parts = [resolve(node.get(axis)) for axis in ("x", "y", "z") if node.get(axis) is not None]
    return [float(part) for part in parts]


TRANSFORM_TAGS = {"translate", "rotate", "scale", "lookat", "matrix"}


def _check_transform(path, node, parent, values: dict[str, str]) -> None:
    """Every number of a transform step finite; a scale not 0 (it would flatten the shape away)."""
    owner = parent.get("name") if parent is not None else None
    where = f"{path}: <{node.tag}> in <transform name=\"{owner}\">"
    numbers = []
    for key, text in node.attrib.items():
        for name, value in values.items():
            text = text.replace(f"${name}", value)
        try:
            numbers += [float(part) for part in text.replace(",", " ").split()]
        except ValueError:
            raise WhittedError(f"{where}: attribute {key}=\"{text}\" is not a number") from None
    if any(not math.isfinite(number) for number in numbers):
        raise WhittedError(f"{where}: must be finite, got {numbers}")
    if node.tag == "scale" and any(number == 0 for number in numbers):
        raise WhittedError(f"{where}: a scale of 0 flattens the shape to nothing, got {numbers}")


def check_values(path: str | Path, values: dict[str, str]) -> None:
    """Refuse numbers Mitsuba would take silently but cannot render: NaN, a radius of 0, ...

    ``values``: the scene's defaults with the overrides applied.
    """
    root = ElementTree.parse(path).getroot()
    if root.find("sensor") is None:
        raise WhittedError(f"{path}: the scene has no <sensor> (a camera) to render from")
    parents = {child: parent for parent in root.iter() for child in parent}
    for node in root.iter():
        if node.tag in TRANSFORM_TAGS:
            _check_transform(path, node, parents.get(node), values)
            continue
        name = node.get("name")
        if node.tag not in VALUE_TAGS or name is None or parents.get(node) is root and node.tag == "default":
            continue
        where = f"{path}: {_describe(node, parents.get(node))}"
        try:
            numbers = _numbers(node, values)
        except ValueError:
            raise WhittedError(f"{where}: not a number: '{node.get('value')}'") from None
        if any(not math.isfinite(number) for number in numbers):
            raise WhittedError(f"{where}: must be finite, got {numbers}")
        if node.tag == "integer" and any(number != int(number) for number in numbers):
            raise WhittedError(f"{where}: must be an integer, got {numbers}")
        if node.tag == "integer" and any(abs(number) > INT32_MAX for number in numbers):
            raise WhittedError(f"{where}: {numbers[0]:.0f} does not fit in a 32-bit integer")
        if name in POSITIVE and any(number <= 0 for number in numbers):
            raise WhittedError(f"{where}: must be > 0, got {numbers}")
        if name in AT_LEAST_ONE and any(number < 1 for number in numbers):
            raise WhittedError(f"{where}: must be at least 1, got {numbers}")
        if name in UNIT_RANGE and any(number < 0 or number > 1 for number in numbers):
            raise WhittedError(f"{where}: must lie in [0, 1], got {numbers}")
        if name in NON_NEGATIVE_COLOURS and any(number < 0 for number in numbers):
            raise WhittedError(f"{where}: must not be negative, got {numbers}")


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


def load_scene(path: str | Path, overrides: dict[str, object] | None = None, *,
               inspect: bool = True):
    """Load ``path`` with Mitsuba (variant already set, plugins registered) and check it.

    Returns the mi.Scene. When its integrator is ``whitted`` (and ``inspect``: False when another
    integrator will render it), the scene is inspected as a render would (unsupported BSDFs or
    lights raise here, at load, not half-way through a render).
    """
    import mitsuba as mi

    from .registry import is_plugin

    values = check_overrides(path, overrides or {})
    check_values(path, {**read_defaults(path), **values})
    try:
        # parallel=False: Mitsuba's parallel loader builds stock plugins on worker threads while
        # ours run Python; measured, about one load in 40 of a scene with both then failed inside
        # a stock plugin (std::bad_alloc, basic_string::_M_create). Serial loading never did.
        scene = mi.load_file(str(path), parallel=False, **values)
    except RuntimeError as exc:
        message = mitsuba_message(exc)
        raise WhittedError(message if str(path) in message else f"{path}: {message}") from None
    integrator = scene.integrator()
    if integrator is None:
        raise WhittedError(f"{path}: the scene has no <integrator>: add <integrator type=\"whitted\"/>")
    if inspect and is_plugin(integrator, "whitted"):
        try:
            effects = integrator.prepare(scene)
        except WhittedError as exc:
            raise WhittedError(f"{path}: {exc}") from None
        if effects.lights == 0:
            warnings.warn(f"{path}: the scene has no light: only the ambient term (ambient x kd) and "
                          f"what mirrors and glass show of it are rendered", RuntimeWarning, stacklevel=2)
    return scene
