"""The whitted integrator's parameters are one table (whitted.scene.integrator_parameters): the
plugin reads, prints and round-trips exactly its parameters, its docstring's table names each one
with the table's type and default, and the reference engine reads the same ones."""

from __future__ import annotations

import ast
import re
from pathlib import Path

from whitted.scene.integrator_parameters import PARAMETERS

import pytest

from conftest import scene_xml, write_scene

NAMES = [parameter.name for parameter in PARAMETERS]


def docstring_rows() -> list[tuple[str, str, str]]:
    """(name, type, default) of each row of the integrator docstring's parameter table."""
    import whitted.integrators

    # read from the file: the module defines its class for the active variant, set or not here
    source = (Path(whitted.integrators.__file__).parent / "whitted.py").read_text()
    table = ast.get_docstring(ast.parse(source)).split(".. list-table::")[1].split("\n\n")[0]
    rows = re.split(r"\n \* - ", table)[2:]  # the first is the header
    out = []
    for row in rows:
        cells = [cell.strip() for cell in re.split(r"\n   - ", row)]
        out.append((cells[0], cells[1], " ".join(cells[-1].split())))
    return out


def test_the_docstring_table_is_the_parameter_table():
    assert docstring_rows() == [(p.name, p.type, p.default_text()) for p in PARAMETERS]


def test_settings_and_to_string_carry_every_parameter_of_the_table(llvm):
    import mitsuba as mi

    integrator = mi.load_dict({"type": "whitted", "max_depth": 3, "ambient": 0.1, "specialize": False})
    settings = integrator.settings()
    assert sorted(settings) == sorted(["type", *NAMES])
    again = mi.load_dict(settings)
    assert again.to_string() == integrator.to_string()
    assert re.findall(r"(\w+)=", integrator.to_string()) == NAMES
    assert "max_depth=3" in integrator.to_string() and "specialize=False" in integrator.to_string()
    assert "falloff" not in integrator.settings(units="mitsuba")


@pytest.mark.parametrize("parameter", PARAMETERS, ids=NAMES)
def test_the_plugin_refuses_each_parameter_of_the_wrong_type(parameter, llvm):
    import mitsuba as mi

    wrong = 1.5 if parameter.type in ("string", "boolean", "integer") else "text"
    with pytest.raises(Exception, match=parameter.name):  # ours, or Mitsuba's own (hide_emitters)
        mi.load_dict({"type": "whitted", parameter.name: wrong})


def test_the_reference_reads_every_parameter_of_the_table(tmp_path):
    from whitted.reference import read_scene

    given = {
        "units": '<string name="units" value="brief"/>',
        "emitter_samples": '<integer name="emitter_samples" value="2"/>',
        "ambient": '<rgb name="ambient" value="0.1"/>',
        "falloff": '<string name="falloff" value="inverse_square"/>',
        "shadows": '<boolean name="shadows" value="false"/>',
        "shadow_mode": '<string name="shadow_mode" value="opaque"/>',
        "hide_emitters": '<boolean name="hide_emitters" value="true"/>',
        "background": '<rgb name="background" value="0.3"/>',
        "min_weight": '<float name="min_weight" value="0.01"/>',
        "layers": '<boolean name="layers" value="false"/>',
        "specialize": '<boolean name="specialize" value="false"/>',
    }
    assert sorted([*given, "max_depth"]) == sorted(NAMES)  # scene_xml writes max_depth as $max_depth
    body = '<emitter type="point"><point name="position" x="0" y="0" z="0"/></emitter>'
    path = write_scene(
        tmp_path,
        scene_xml(body, integrator="".join(given.values())).replace(
            'name="max_depth" value="6"', 'name="max_depth" value="3"'
        ),
    )
    integrator = read_scene(path).integrator
    assert (integrator.max_depth, integrator.falloff, integrator.shadows) == (3, "inverse_square", False)
    assert integrator.shadow_mode == "opaque" and integrator.min_weight == 0.01
    assert list(integrator.ambient) == [0.1] * 3 and list(integrator.background) == [0.3] * 3


def test_the_reference_refuses_layers_which_it_does_not_render(tmp_path):
    from whitted.errors import WhittedError
    from whitted.reference import read_scene

    body = '<emitter type="point"><point name="position" x="0" y="0" z="0"/></emitter>'
    path = write_scene(tmp_path, scene_xml(body, integrator='<boolean name="layers" value="true"/>'))
    with pytest.raises(WhittedError, match="renders no layers"):
        read_scene(path)
