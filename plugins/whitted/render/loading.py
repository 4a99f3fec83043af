"""Loading a scene into Mitsuba, with the user's overrides and one-line errors.

The file was read and checked once (`whitted.render.options.read_options`: the parse of
`whitted.scene.file`, the checks of `whitted.scene.checks`); here Mitsuba's own loader builds it,
serially (its parallel loader builds stock plugins on worker threads while ours run Python, and
now and then fails inside one: std::bad_alloc, basic_string::_M_create), and its long multi-line
errors become one `WhittedError` line naming the file, line and problem. A scene whose
integrator is ``whitted`` is inspected at load (`Whitted.inspect`), so that what it cannot render
is refused here, not half-way through a render; the render reuses that inspection.
"""

from __future__ import annotations

import re
import warnings

import mitsuba as mi

from ..errors import WhittedError
from ..plugin.classes import is_plugin
from ..scene.file import SceneFile
from ..scene.shipped import search_folders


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


def load_into_mitsuba(scene: SceneFile, overrides: dict[str, object] | None = None, *, inspect: bool = True):
    """The mi.Scene of the parsed file ``scene`` (its values checked with ``overrides``: see
    `whitted.render.options.read_options`), loaded by Mitsuba (variant set, plugins registered).

    When its integrator is ``whitted`` (and ``inspect``: False when another integrator will
    render it), the integrator reads the scene (`Whitted.inspect`): what it cannot render raises
    here, at load, not half-way through a render.

    The shipped scenes' folders (`whitted.scene.shipped.search_folders`) are appended to Mitsuba's
    file resolver, once a process, so that Mitsuba finds a copied scene's textures where
    `SceneFile.resolve` does: beside the scene first, the shipped ones last.
    """
    path = scene.path
    values = scene.overrides(overrides)
    resolver = mi.file_resolver()
    for folder in search_folders():
        if str(folder) not in {str(known) for known in resolver}:
            resolver.append(str(folder))
    try:
        mitsuba_scene = mi.load_file(str(path), parallel=False, **values)
    except RuntimeError as exc:
        message = mitsuba_message(exc)
        if "KeyboardInterrupt" in message:  # Ctrl-C inside one of our plugins, as Mitsuba reports it
            raise KeyboardInterrupt from None
        raise WhittedError(message if str(path) in message else f"{path}: {message}") from None
    integrator = mitsuba_scene.integrator()
    if integrator is None:
        raise WhittedError(f'{path}: the scene has no <integrator>: add <integrator type="whitted"/>')
    if inspect and is_plugin(integrator, "whitted"):
        try:
            effects = integrator.inspect(mitsuba_scene)
        except WhittedError as exc:
            raise WhittedError(f"{path}: {exc}") from None
        if effects.lights == 0:
            warnings.warn(
                f"{path}: the scene has no light: only the ambient term (ambient x kd) and "
                f"what mirrors and glass show of it are rendered",
                RuntimeWarning,
                stacklevel=2,
            )
    return mitsuba_scene
