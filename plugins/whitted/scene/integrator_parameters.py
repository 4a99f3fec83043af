"""The whitted integrator's parameters as a scene writes them: one table of names, types, defaults
and ranges. The plugin's constructor reads its parameters by it, its ``settings`` and
``to_string`` print them by it, its docstring's table (what each one means) is checked against it
by a test, and the reference engine's reader reads the same parameters by it.

Standard library only: the reference, which loads no Mitsuba, reads it too.
"""

from __future__ import annotations

from dataclasses import dataclass

UNITS = ("brief", "mitsuba")  # the brief's model of light, or Mitsuba's radiometry
MAX_DEPTH = 32  # surface interactions along a branch
MAX_EMITTER_SAMPLES = 1024


@dataclass(frozen=True)
class Parameter:
    name: str
    type: str  # as the XML writes it: integer, float, string, boolean or rgb
    default: object  # {units: default} where it depends on the units
    choices: tuple[str, ...] = ()  # a string's allowed values
    minimum: float | None = None
    maximum: float | None = None
    brief_only: str = ""  # why it is refused in Mitsuba's units (empty: it is not)

    def default_for(self, units: str) -> object:
        return self.default[units] if isinstance(self.default, dict) else self.default

    def default_text(self) -> str:
        """The default as the docstring's table writes it."""
        if isinstance(self.default, dict):
            return ", ".join(f'{_text(value)} ("{units}")' for units, value in self.default.items())
        return _text(self.default)


def _text(value) -> str:
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, str):
        return f'"{value}"'
    return f"{value:g}"


PARAMETERS = (  # in the order of the docstring's table, the order in which they are read
    Parameter("max_depth", "integer", 6, minimum=1, maximum=MAX_DEPTH),
    Parameter("units", "string", "brief", choices=UNITS),
    Parameter("emitter_samples", "integer", 1, minimum=1, maximum=MAX_EMITTER_SAMPLES),
    Parameter("ambient", "rgb", {"brief": 0.2, "mitsuba": 0.0}),
    Parameter(
        "falloff",
        "string",
        "none",
        choices=("none", "inverse_square"),
        brief_only="belongs to the brief's units; in Mitsuba's a point light's light falls off as 1/d^2 (drop it)",
    ),
    Parameter("shadows", "boolean", True),
    Parameter("shadow_mode", "string", "tinted", choices=("tinted", "opaque")),
    Parameter("hide_emitters", "boolean", False),
    Parameter("background", "rgb", 0.0),
    Parameter("min_weight", "float", 0.0, minimum=0.0),
    Parameter("layers", "boolean", False),
    Parameter("specialize", "boolean", True),
)
