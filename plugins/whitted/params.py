"""Reading and validating plugin parameters from Mitsuba `Properties`.

Every check raises `PluginParameterError` naming the plugin and the parameter; Mitsuba's XML loader
prefixes the file and line, and `whitted.loading` turns the whole into one line for the user.
Each plugin ends its constructor with `reject_unknown(props, plugin)` so a misspelt parameter is an
error, not a silently ignored default.
"""

from __future__ import annotations

import math
import os

import mitsuba as mi


class PluginParameterError(ValueError):
    """A bad plugin parameter; the message reads '<plugin>: parameter '<name>' ...'."""


def fail(plugin: str, name: str, problem: str):
    raise PluginParameterError(f"{plugin}: parameter '{name}' {problem}")


def number(props, plugin: str, name: str, default: float, *, minimum: float | None = None,
           exclusive: bool = False, maximum: float | None = None) -> float:
    """A finite float parameter, optionally bounded below (exclusive or not) and above."""
    if name not in props:
        return float(default)
    value = props.get(name)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        fail(plugin, name, f"must be a number, got {type(value).__name__}")
    value = float(value)
    if not math.isfinite(value):
        fail(plugin, name, f"must be finite, got {value}")
    if minimum is not None and (value <= minimum if exclusive else value < minimum):
        fail(plugin, name, f"must be {'>' if exclusive else 'at least'} {minimum:g}, got {value:g}")
    if maximum is not None and value > maximum:
        fail(plugin, name, f"must be <= {maximum:g}, got {value:g}")
    return value


def boolean(props, plugin: str, name: str, default: bool) -> bool:
    """A boolean parameter (<boolean> in XML, True/False in a dict; not a string or a number)."""
    if name not in props:
        return default
    value = props.get(name)
    if not isinstance(value, bool):
        fail(plugin, name, f"must be a boolean (true or false), got {type(value).__name__} '{value}'")
    return value


def choice(props, plugin: str, name: str, default: str, allowed: tuple[str, ...]) -> str:
    """A string parameter that must be one of ``allowed``."""
    if name not in props:
        return default
    value = props.get(name)
    if not isinstance(value, str) or value not in allowed:
        fail(plugin, name, f"must be one of {', '.join(allowed)}; got '{value}'")
    return value


def axes(props, plugin: str, name: str, default: str) -> tuple[int, int]:
    """Two distinct world axes written as letters, e.g. "xz" -> (0, 2)."""
    value = props.get(name, default) if name in props else default
    if (not isinstance(value, str) or len(value) != 2 or any(c not in "xyz" for c in value)
            or value[0] == value[1]):
        fail(plugin, name, f"must be two different letters of x, y, z (like 'xz'); got '{value}'")
    return "xyz".index(value[0]), "xyz".index(value[1])


def colour(props, plugin: str, name: str, default, *, unit: bool = False) -> mi.ScalarColor3f:
    """A constant RGB parameter (rgb or float); ``unit`` requires every channel in [0, 1]."""
    if name not in props:
        return mi.ScalarColor3f(default)
    value = props.get(name)
    if isinstance(value, bool) or isinstance(value, (str, mi.Object)):
        fail(plugin, name, "must be an rgb value or a float")
    rgb = [float(c) for c in (value if not isinstance(value, (int, float)) else (value,) * 3)]
    if any(not math.isfinite(c) for c in rgb):
        fail(plugin, name, f"must be finite, got {rgb}")
    if unit and any(c < 0 or c > 1 for c in rgb):
        fail(plugin, name, f"must lie in [0, 1] in every channel, got {rgb}")
    if any(c < 0 for c in rgb):
        fail(plugin, name, f"must not be negative, got {rgb}")
    return mi.ScalarColor3f(rgb)


def texture(props, plugin: str, name: str, default, *, unit: bool = False) -> mi.Texture:
    """An "rgb or nested texture" parameter as a Texture; constants are checked like `colour`."""
    if name in props and isinstance(props.get(name), mi.Texture):
        return props.get(name)
    if name in props and isinstance(props.get(name), mi.Object):
        fail(plugin, name, "must be an rgb value, a float or a texture")
    rgb = colour(props, plugin, name, default, unit=unit)
    return mi.load_dict({"type": "srgb", "color": rgb}, parallel=False)


def opaque(value):
    """A plugin's parameter as Mitsuba keeps one: a Dr.Jit value (never a Python float, which
    ``params.update()`` cannot write into), opaque in the JIT variants so that changing it reuses
    the compiled kernels instead of baking the new value into new ones."""
    import drjit as dr

    if dr.is_jit_v(value):
        dr.make_opaque(value)
    return value


def scalar_of(value) -> float:
    """A width-1 parameter (Float, or one channel) as a Python float."""
    import drjit as dr

    return float(dr.ravel(value)[0]) if dr.is_array_v(value) else float(value)


def image(props, plugin: str, wrap_mode: str = "repeat") -> mi.Texture:
    """The image of a mapping texture: a nested `bitmap` named 'image', or a 'filename' string
    (loaded as a bilinear bitmap with ``wrap_mode``)."""
    has_image, has_file = "image" in props, "filename" in props
    if has_image == has_file:
        fail(plugin, "image", "is required: give a nested <texture type=\"bitmap\" name=\"image\"> "
                              "or a <string name=\"filename\">, not both")
    if has_image:
        tex = props.get("image")
        if not isinstance(tex, mi.Texture):
            fail(plugin, "image", "must be a nested texture (type bitmap)")
        return tex
    filename = props.get("filename")
    if not isinstance(filename, str):
        fail(plugin, "filename", "must be a string")
    resolved = str(mi.file_resolver().resolve(filename))
    if not os.path.isfile(resolved):
        fail(plugin, "filename", f"names a file that does not exist: '{filename}'")
    try:
        return mi.load_dict({"type": "bitmap", "filename": resolved, "wrap_mode": wrap_mode},
                            parallel=False)
    except RuntimeError as exc:
        reason = str(exc).strip().splitlines()[-1].split("]")[-1].strip()
        fail(plugin, "filename", f"'{filename}' cannot be read as an image ({reason})")


def reject_unknown(props, plugin: str) -> None:
    """Raise for any parameter the plugin did not read (a typo, or a parameter of another plugin)."""
    unknown = [name for name in props.unqueried() if not name.startswith("_")]
    if unknown:
        fail(plugin, unknown[0], "is not a parameter of this plugin" + (
            f" (nor are: {', '.join(unknown[1:])})" if len(unknown) > 1 else ""))
