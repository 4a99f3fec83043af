"""Reading and validating plugin parameters from Mitsuba `Properties`, and again on every update.

Every check raises `PluginParameterError` naming the plugin and the parameter; Mitsuba's XML loader
prefixes the file and line, and `whitted.render.loading` turns the whole into one line for the user.
Each plugin ends its constructor with `reject_unknown(props, plugin)` so a misspelt parameter is an
error, not a silently ignored default.

``params.update()`` checks what the constructor checked: each plugin's ``parameters_changed``
runs the same rules (`check_colour`, `check_number`, `check_texture`, ...) on the values written
into it, inside `Accepted.update`: a value refused raises `PluginParameterError` (one line: the
plugin, its id, the parameter, the rule and the value refused) and every parameter of the plugin
is put back, in place, to what it last accepted, so no later render sees the refused value.

Colours in every variant (`Upsampled`): our plugins keep each RGB parameter as the ``Color3f``
the user wrote (what ``mi.traverse`` exposes in every variant) and hand the integrators the
active variant's spectrum of it: the colour itself in the rgb variants, its luminance in the mono
ones, and in the spectral ones the smooth spectrum Mitsuba's own ``srgb`` texture upsamples it
to (a reflectance; ``d65`` for an illuminant such as the ambient light), at the wavelengths of
the ray.
"""

from __future__ import annotations

import math
import os

import mitsuba as mi


class PluginParameterError(ValueError):
    """A bad plugin parameter; the message reads '<plugin>: parameter '<name>' ...'."""


def fail(plugin: str, name: str, problem: str):
    raise PluginParameterError(f"{plugin}: parameter '{name}' {problem}")


def number(
    props,
    plugin: str,
    name: str,
    default: float,
    *,
    minimum: float | None = None,
    exclusive: bool = False,
    maximum: float | None = None,
) -> float:
    """A finite float parameter, optionally bounded below (exclusive or not) and above."""
    if name not in props:
        return float(default)
    value = props.get(name)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        fail(plugin, name, f"must be a number, got {type(value).__name__}")
    return check_number(plugin, name, value, minimum=minimum, exclusive=exclusive, maximum=maximum)


def check_number(
    plugin: str,
    name: str,
    value,
    *,
    minimum: float | None = None,
    exclusive: bool = False,
    maximum: float | None = None,
) -> float:
    """``value`` (a number, or a width-1 Float) as a Python float, if it is finite and within
    the bounds (the rule of `number`)."""
    value = scalar_of(value)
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
    if not isinstance(value, str) or len(value) != 2 or any(c not in "xyz" for c in value) or value[0] == value[1]:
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
    return mi.ScalarColor3f(check_colour(plugin, name, rgb, unit=unit))


def check_colour(plugin: str, name: str, value, *, unit: bool = False) -> list[float]:
    """The channels of ``value`` (a list, or a width-1 Color3f) as Python floats, if they are
    finite, not negative and, with ``unit``, at most 1 (the rule of `colour`)."""
    rgb = channels(value)
    if any(not math.isfinite(c) for c in rgb):
        fail(plugin, name, f"must be finite, got {rgb}")
    if unit and any(c < 0 or c > 1 for c in rgb):
        fail(plugin, name, f"must lie in [0, 1] in every channel, got {rgb}")
    if any(c < 0 for c in rgb):
        fail(plugin, name, f"must not be negative, got {rgb}")
    return rgb


def texture(props, plugin: str, name: str, default, *, unit: bool = False) -> mi.Texture:
    """An "rgb or nested texture" parameter as a Texture; constants are checked like `colour`.

    A constant is Mitsuba's ``srgb`` texture, which a spectral variant upsamples to a smooth
    spectrum, as it does every RGB reflectance: it takes channels in [0, 1] only there."""
    if name in props and isinstance(props.get(name), mi.Texture):
        return props.get(name)
    if name in props and isinstance(props.get(name), mi.Object):
        fail(plugin, name, "must be an rgb value, a float or a texture")
    rgb = colour(props, plugin, name, default, unit=unit)
    if mi.is_spectral and any(float(c) > 1 for c in rgb):
        fail(
            plugin,
            name,
            f"must lie in [0, 1] in every channel in a spectral variant (the "
            f"reflectances Mitsuba upsamples), got {list(rgb)}: brighten the light instead",
        )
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


def channels(value) -> list[float]:
    """The channels of a width-1 Color3f, Point2f, ... (or of a list) as Python floats."""
    return [scalar_of(value[i]) for i in range(len(value))]


def image(props, plugin: str, wrap_mode: str = "repeat") -> mi.Texture:
    """The image of a mapping texture: a nested `bitmap` named 'image', or a 'filename' string
    (loaded as a bilinear bitmap with ``wrap_mode``)."""
    has_image, has_file = "image" in props, "filename" in props
    if has_image == has_file:
        fail(
            plugin,
            "image",
            'is required: give a nested <texture type="bitmap" name="image"> or a <string name="filename">, not both',
        )
    if has_image:
        tex = props.get("image")
        if not isinstance(tex, mi.Texture):
            fail(plugin, "image", "must be a nested texture (type bitmap)")
        return tex
    filename = props.get("filename")
    if not isinstance(filename, str):
        fail(plugin, "filename", "must be a string")
    resolved = str(mi.file_resolver().resolve(filename))
    if os.path.isdir(resolved):
        fail(plugin, "filename", f"names a folder, not an image file: '{filename}'")
    if not os.path.isfile(resolved):
        looked = ", ".join(dict.fromkeys(os.path.abspath(str(folder)) for folder in mi.file_resolver()))
        fail(plugin, "filename", f"names a file that does not exist: '{filename}' (looked in {looked})")
    try:
        return mi.load_dict({"type": "bitmap", "filename": resolved, "wrap_mode": wrap_mode}, parallel=False)
    except RuntimeError as exc:
        reason = str(exc).strip().splitlines()[-1].split("]")[-1].strip()
        fail(plugin, "filename", f"'{filename}' cannot be read as an image ({reason})")


def reject_unknown(props, plugin: str) -> None:
    """Raise for any parameter the plugin did not read (a typo, or a parameter of another plugin)."""
    unknown = [name for name in props.unqueried() if not name.startswith("_")]
    if unknown:
        fail(
            plugin,
            unknown[0],
            "is not a parameter of this plugin" + (f" (nor are: {', '.join(unknown[1:])})" if len(unknown) > 1 else ""),
        )


# ---- Checking an update (params.update()) as the constructor checks ----------------------------


def who(obj, plugin: str) -> str:
    """How a message names a plugin instance: its XML name, and its id where it has one."""
    ident = obj.id() if hasattr(obj, "id") else ""
    return f"{plugin} '{ident}'" if ident and not ident.startswith("_unnamed") else plugin


def is_constant(texture) -> bool:
    """A constant colour: Mitsuba's ``srgb`` texture (what an <rgb> parameter becomes)."""
    return texture.class_name() == "SRGBReflectanceSpectrum"


def check_texture(plugin: str, name: str, texture, *, unit: bool = False) -> None:
    """A texture parameter, as `texture` checks it: a constant (``srgb``) by the rule of
    `colour` (in a spectral variant its value is the upsampling model's coefficients, which only
    need to be finite); ours check their own parameters, Mitsuba's others are Mitsuba's."""
    if not is_constant(texture):
        return
    value = mi.traverse(texture)["value"]
    if mi.is_spectral:
        coefficients = channels(value)
        if any(not math.isfinite(c) for c in coefficients):
            fail(plugin, f"{name}.value", f"must be finite, got {coefficients}")
        return
    check_colour(plugin, f"{name}.value", value, unit=unit)


def check_image(plugin: str, name: str, texture) -> None:
    """A bitmap's texels (``image.data``): finite (a file never holds a NaN; an update may)."""
    import drjit as dr

    data = mi.traverse(texture)["data"]
    if dr.is_float_v(data) and not bool(dr.all(dr.isfinite(data.array))):
        fail(plugin, f"{name}.data", "must be finite in every texel")


def _copy(value):
    """A copy of a parameter's value that later in-place writes to ``value`` leave alone (its
    value only: a gradient-tracked parameter's copy does not hold on to its AD graph)."""
    import drjit as dr

    return type(value)(dr.detach(value)) if not isinstance(value, (int, float)) else value


class Accepted:
    """The values a plugin last accepted, put back in place when an update is refused.

    ``names``: its attributes that ``mi.traverse`` exposes (Color3f, Float, Point2f);
    ``nested``: (attribute, key) of the parameters of Mitsuba objects it holds that it checks
    (a constant texture's "value", a bitmap's "data"), where the object has that key.
    ``params.update()`` writes into the very objects the plugin holds, so a refused value is
    undone by writing the kept one back into them (``mi.set_property``; a nested object's through
    its own ``mi.traverse`` and update): the plugin, and the ``SceneParameters`` that wrote the
    value, both see the value accepted last."""

    def __init__(self, plugin, names: tuple[str, ...] = (), nested: tuple[tuple[str, str], ...] = ()):
        self.plugin, self.names, self.nested = plugin, names, nested
        self.keep()

    def keep(self) -> None:
        self.values = {name: _copy(getattr(self.plugin, name)) for name in self.names}
        self.nested_values = {}
        for attribute, key in self.nested:
            exposed = mi.traverse(getattr(self.plugin, attribute))
            if key in exposed:
                self.nested_values[(attribute, key)] = _copy(exposed[key])

    def restore(self) -> None:
        for name, value in self.values.items():
            current = getattr(self.plugin, name)
            if not isinstance(current, (int, float)):  # a Python number cannot have been written
                mi.set_property(current, value)
        for (attribute, key), value in self.nested_values.items():
            exposed = mi.traverse(getattr(self.plugin, attribute))
            exposed[key] = value
            exposed.update()

    def update(self, described: str, check) -> None:
        """Run ``check()`` (it raises PluginParameterError for a value it refuses); on a
        refusal put every value back and say so, else keep the new values as the accepted ones."""
        try:
            check()
        except PluginParameterError as exc:
            self.restore()
            raise PluginParameterError(f"{exc} (update refused: {described} keeps the values it had)") from None
        self.keep()


# ---- Colours in every variant ---------------------------------------------------------------


class Upsampled:
    """An RGB parameter's spectrum in the active variant (see the module's manual).

    ``illuminant``: the colour is light (ambient, background): a spectral variant upsamples it as
    Mitsuba's ``d65`` does an emitter's <rgb>, so that grey light develops to grey; otherwise it
    is a reflectance, upsampled as Mitsuba's ``srgb`` texture does it (a colour brighter than 1
    in some channel: max times the spectrum of colour / max, as no reflectance spectrum exceeds
    1). Spectral variants read the colour once per `refresh` (the upsampling model is a table
    lookup: not differentiable there); rgb and mono variants use the parameter itself.
    """

    def __init__(self, rgb, illuminant: bool = False):
        self.illuminant = illuminant
        self.texture, self.scale = None, 1.0
        self.refresh(rgb)

    def refresh(self, rgb) -> None:
        if not mi.is_spectral:
            return
        values = channels(rgb)
        if self.illuminant:
            self.texture = (
                mi.load_dict({"type": "d65", "color": values}, parallel=False) if any(v > 0 for v in values) else None
            )  # (d65 refuses black)
            self.scale = 1.0
            return
        self.scale = max(1.0, *values)
        self.texture = mi.load_dict({"type": "srgb", "color": [v / self.scale for v in values]}, parallel=False)

    def of(self, rgb, si):
        """The spectrum of ``rgb`` (the parameter this was made from) at si's wavelengths."""
        if mi.is_spectral:
            if self.texture is None:
                return mi.UnpolarizedSpectrum(0.0)
            value = self.texture.eval(si)
            return value * self.scale if self.scale != 1.0 else value
        if mi.is_monochromatic:
            return mi.UnpolarizedSpectrum(mi.luminance(mi.Color3f(rgb)))
        return mi.UnpolarizedSpectrum(rgb)
