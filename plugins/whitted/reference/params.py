"""One element's parameters for the reference's reader (`whitted.reference.reader`).

`Params` takes the children of a plugin element by name and type, checks each value as the Whitted
model needs it, and refuses whatever was not taken (`done`), so that a scene the reference cannot
render exactly is refused in one line, never rendered differently.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from typing import TYPE_CHECKING

import numpy as np

from .textures import Constant

if TYPE_CHECKING:
    from .reader import Reader

VALUE_TAGS = {"float", "integer", "boolean", "string", "rgb", "point", "vector", "transform"}
OBJECT_TAGS = {"bsdf", "texture", "film", "sampler", "rfilter", "emitter"}


def describe(elem) -> str:
    attrs = "".join(f' {k}="{elem.get(k)}"' for k in ("type", "id", "name") if elem.get(k) is not None)
    return f"<{elem.tag}{attrs}>"


def numbers(text: str) -> list[float]:
    return [float(x) for x in re.split(r"[,\s]+", text.strip()) if x]


class Params:
    """The children of one plugin element, taken by name; `done()` rejects whatever was not taken."""

    def __init__(self, reader: Reader, elem):
        self.reader, self.elem, self.objects = reader, elem, []
        self.values: dict[str, ET.Element] = {}  # the value elements by name
        self.taken: set[str | int] = set()  # names of values, indices of objects, read so far
        for child in elem:
            if child.tag in VALUE_TAGS:
                name = child.get("name")
                if not name or name in self.values:
                    reader.fail(
                        child, "needs a unique 'name' attribute" if not name else f"parameter '{name}' is given twice"
                    )
                self.values[name] = child
            elif child.tag in OBJECT_TAGS:
                self.objects.append((child.get("name", ""), child))
            elif child.tag == "ref":
                self.objects.append((child.get("name", ""), reader.target(child)))
            else:
                reader.fail(child, f"unsupported element inside {describe(elem)}")

    def _take(self, name, tags):
        child = self.values.get(name)
        if child is not None:
            if child.tag not in tags:
                self.reader.fail(child, f"parameter '{name}' must be given as <{'> or <'.join(tags)}>")
            self.taken.add(name)
        return child

    def _value(self, child):
        if child.get("value") is None:
            self.reader.fail(child, "needs a 'value' attribute")
        return child.get("value")

    def float(self, name, default, positive=False):
        child = self._take(name, ("float", "integer"))
        if child is None:
            return default
        try:
            value = float(self._value(child))
        except ValueError:
            self.reader.fail(child, f"parameter '{name}': '{child.get('value')}' is not a number")
        if not math.isfinite(value) or (positive and value <= 0):
            self.reader.fail(child, f"parameter '{name}' must be {'> 0' if positive else 'finite'}")
        return value

    def integer(self, name, default, minimum=None, maximum=None):
        child = self._take(name, ("integer",))
        if child is None:
            return default
        try:
            value = int(self._value(child))
        except ValueError:
            self.reader.fail(child, f"parameter '{name}': '{child.get('value')}' is not an integer")
        if minimum is not None and value < minimum:
            self.reader.fail(child, f"parameter '{name}' must be >= {minimum}")
        if maximum is not None and value > maximum:
            self.reader.fail(child, f"parameter '{name}' must be <= {maximum}")
        return value

    def boolean(self, name, default):
        child = self._take(name, ("boolean",))
        if child is None:
            return default
        text = self._value(child).strip().lower()
        if text not in ("true", "false"):
            self.reader.fail(child, f"parameter '{name}' must be true or false")
        return text == "true"

    def string(self, name, default, choices=None):
        child = self._take(name, ("string",))
        if child is None:
            return default
        text = self._value(child)
        if choices is not None and text not in choices:
            self.reader.fail(child, f"parameter '{name}': '{text}' is not one of {', '.join(choices)}")
        return text

    def rgb(self, name, default, unit=False):
        child = self._take(name, ("rgb", "float"))
        if child is None:
            return np.broadcast_to(np.asarray(default, float), 3).copy()
        try:
            value = numbers(self._value(child))
        except ValueError:
            value = []
        if len(value) not in (1, 3) or not all(map(math.isfinite, value)):
            self.reader.fail(child, f"parameter '{name}': '{child.get('value')}' is not one or three numbers")
        value = np.broadcast_to(np.asarray(value, float), 3).copy()
        if unit and not ((value >= 0) & (value <= 1)).all():
            self.reader.fail(child, f"parameter '{name}' must lie in [0, 1]")
        return value

    def point(self, name, default):
        child = self._take(name, ("point", "vector"))
        return np.asarray(default, float) if child is None else self.reader.vector(child, 0.0)

    def transform(self, name):
        child = self._take(name, ("transform",))
        return np.eye(4) if child is None else self.reader.transform(child)

    def texture(self, name, default, unit=False):
        """An rgb/float value or a nested (or referenced) texture named `name`."""
        for i, (obj_name, obj) in enumerate(self.objects):
            if obj_name == name:
                if obj.tag != "texture":
                    self.reader.fail(obj, f"parameter '{name}' must be a texture, rgb or float")
                self.taken.add(i)
                return self.reader.texture(obj)
        return Constant(self.rgb(name, default, unit=unit))

    def nested(self, tag):
        """All nested objects with this tag (any name), marked as taken."""
        found = [(i, obj) for i, (_, obj) in enumerate(self.objects) if obj.tag == tag]
        self.taken.update(i for i, _ in found)
        return [obj for _, obj in found]

    def done(self):
        for name, child in self.values.items():
            if name not in self.taken:
                self.reader.fail(child, f"unsupported parameter of {describe(self.elem)} for the reference")
        for i, (_, obj) in enumerate(self.objects):
            if i not in self.taken:
                self.reader.fail(obj, f"unsupported inside {describe(self.elem)}")
