"""What Mitsuba's own plugins would take silently but cannot render, checked in the parsed file.

Each parameter is checked in one place. Our plugins check their own when Mitsuba builds them
(`whitted.plugin.params`: the message names the file, line, plugin and parameter). What Mitsuba's
own plugins would take silently is checked here, in one pass over the parsed file, with the
user's overrides, for both engines alike (`check_scene`): a <sensor> to render from, a number that
is NaN or not an integer where one is due, a sphere of radius 0, an index of refraction of 0, a
film of 0 pixels, a transform that scales a shape to nothing, a file named that is a folder. A
message names the element as written and, where a ``-D`` made the value, that ``-D``. Neither
Mitsuba nor numpy is imported.
"""

from __future__ import annotations

import math

from ..errors import WhittedError
from . import file as scenefile

# What Mitsuba's own plugins take silently but cannot render, by (plugin type, parameter).
# Our plugins (phong, passthrough, planar, spheremap, checker3d, whitted) check their own.
DIELECTRICS = ("dielectric", "thindielectric", "roughdielectric", "plastic", "roughplastic")
SAMPLERS = ("independent", "stratified", "multijitter", "orthogonal", "ldsampler")
POSITIVE = {("sphere", "radius")} | {(kind, name) for kind in DIELECTRICS for name in ("int_ior", "ext_ior")}
AT_LEAST_ONE = {("hdrfilm", "width"), ("hdrfilm", "height")} | {(kind, "sample_count") for kind in SAMPLERS}
UNIT_RANGE = {(kind, "specular_transmittance") for kind in ("dielectric", "thindielectric", "roughdielectric")}
NON_NEGATIVE = {
    ("point", "intensity"),
    ("diffuse", "reflectance"),
    ("conductor", "specular_reflectance"),
    ("dielectric", "specular_reflectance"),
    ("thindielectric", "specular_reflectance"),
}
VALUE_TAGS = {"float", "integer", "rgb", "point", "vector"}
TRANSFORM_TAGS = {"translate", "rotate", "scale", "lookat", "matrix"}
INT32_MAX = 2**31 - 1


def _describe(node, parent) -> str:
    """How the user finds the element: <float name="radius"> in <shape type="sphere" id="...">."""
    here = f'<{node.tag} name="{node.get("name")}">'
    if parent is None:
        return here
    owner = " ".join(f'{key}="{parent.get(key)}"' for key in ("type", "id") if parent.get(key))
    return f"{here} in <{parent.tag}{' ' + owner if owner else ''}>"


def _numbers(texts: list[str]) -> list[float]:
    return [float(part) for text in texts for part in text.replace(",", " ").split()]


def _text(text: str, values: dict[str, str], defines: dict[str, object]) -> str:
    """How a value was written and what it came to, for a message: '$spp', which -D spp=abc made
    'abc' (or the scene's <default> did)."""
    substituted = scenefile.substitute(text, values)
    if substituted == text:
        return f"'{text}'"
    names = scenefile.PARAMETER.findall(text)
    sources = [
        f"-D {name}={defines[name]}" if name in defines else f'<default name="{name}" value="{values.get(name)}">'
        for name in names
    ]
    return f"'{text}', which {' and '.join(sources)} made '{substituted}'"


def _check_transform(path, node, parent, values: dict[str, str], defines=None) -> None:
    """Every number of a transform step finite; a scale not 0 (it would flatten the shape away)."""
    owner = parent.get("name") if parent is not None else None
    where = f'{path}: <{node.tag}> in <transform name="{owner}">'
    numbers = []
    for key, text in node.attrib.items():
        text = scenefile.substitute(text, values)
        try:
            numbers += _numbers([text])
        except ValueError:
            raise WhittedError(
                f"{where}: attribute {key}={_text(node.get(key), values, defines or {})} is not a number"
            ) from None
    if any(not math.isfinite(number) for number in numbers):
        raise WhittedError(f"{where}: must be finite, got {numbers}")
    if node.tag == "scale" and any(number == 0 for number in numbers):
        raise WhittedError(f"{where}: a scale of 0 flattens the shape to nothing, got {numbers}")


def check_scene(scene: scenefile.SceneFile, overrides: dict[str, object] | None = None) -> dict[str, str]:
    """Check a parsed scene with ``overrides`` before either engine reads it: a <sensor> to render
    from, every override a used <default>, every value (`check_values`). Returns the values."""
    if scene.root.find("sensor") is None:
        raise WhittedError(f"{scene.path}: the scene has no <sensor> (a camera) to render from")
    values = scene.values(overrides)
    check_values(scene, values, overrides)
    return values


def _check_file(scene: scenefile.SceneFile, node, parent, values: dict[str, str]) -> None:
    """A file a plugin reads (a texture, a mesh) must not be a folder (Mitsuba would call it
    missing, or fail reading it)."""
    text = scenefile.substitute(node.get("value"), values)
    if scene.resolve(text).is_dir():
        raise WhittedError(f"{scene.file_of(node)}: {_describe(node, parent)}: '{text}' is a folder, not a file")


def check_values(scene: scenefile.SceneFile, values: dict[str, str], defines: dict[str, object] | None = None) -> None:
    """Refuse numbers Mitsuba would take silently but cannot render: NaN, a radius of 0, ...

    ``values``: the scene's defaults with the overrides applied; ``defines``: the overrides (a
    message names the one that made a bad value). Both engines check a scene here.
    """
    path, root = scene.path, scene.root
    defines = dict(defines or {})
    if root.find("sensor") is None:
        raise WhittedError(f"{path}: the scene has no <sensor> (a camera) to render from")
    parents = {child: parent for parent in root.iter() for child in parent}
    for node in root.iter():
        parent = parents.get(node)
        if node.tag in TRANSFORM_TAGS:
            _check_transform(scene.file_of(node), node, parent, values, defines)
            continue
        name = node.get("name")
        if node.tag == "string" and name == "filename" and node.get("value"):
            _check_file(scene, node, parent, values)
            continue
        if node.tag not in VALUE_TAGS or name is None:
            continue
        where = f"{scene.file_of(node)}: {_describe(node, parent)}"
        texts = (
            [node.get("value", "")]
            if node.get("value") is not None
            else [node.get(axis, "") for axis in ("x", "y", "z") if node.get(axis) is not None]
        )
        written = node.get("value", "") if node.get("value") is not None else " ".join(texts)
        substituted = [scenefile.substitute(text, values) for text in texts]
        for text in substituted:
            for unknown in scenefile.PARAMETER.findall(text):
                if unknown in values:  # a value that names a parameter itself: not substituted again
                    continue
                raise WhittedError(
                    f'{where}: ${unknown} has no <default name="{unknown}"> (declare it at the top of the scene)'
                )
        made = "" if substituted == texts else f" ({_text(written, values, defines)})"
        try:
            numbers = _numbers(substituted)
            if texts and not numbers:
                raise ValueError("empty")
        except ValueError:
            raise WhittedError(f"{where}: not a number: {_text(written, values, defines)}") from None
        if any(not math.isfinite(number) for number in numbers):
            raise WhittedError(f"{where}: must be finite, got {numbers}{made}")
        if node.tag == "integer" and any(number != int(number) for number in numbers):
            raise WhittedError(f"{where}: must be an integer, got {numbers}{made}")
        if node.tag == "integer" and any(abs(number) > INT32_MAX for number in numbers):
            raise WhittedError(f"{where}: {numbers[0]:.0f} does not fit in a 32-bit integer{made}")
        rule = (parent.get("type") if parent is not None else None, name)
        if rule in POSITIVE and any(number <= 0 for number in numbers):
            raise WhittedError(f"{where}: must be > 0, got {numbers}{made}")
        if rule in AT_LEAST_ONE and any(number < 1 for number in numbers):
            raise WhittedError(f"{where}: must be at least 1, got {numbers}{made}")
        if rule in UNIT_RANGE and any(number < 0 or number > 1 for number in numbers):
            raise WhittedError(f"{where}: must lie in [0, 1], got {numbers}{made}")
        if rule in NON_NEGATIVE and any(number < 0 for number in numbers):
            raise WhittedError(f"{where}: must not be negative, got {numbers}{made}")
