"""docs/python.md, the Python API's guide, runs as written.

Its ```python blocks, in order, are one program: run in a fresh interpreter from an empty folder
(the shipped scenes are found by name, not by a path into the source tree), it must finish
without an error, its own asserts holding, and leave the files it says it writes.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
GUIDE = ROOT / "docs" / "python.md"


def snippets() -> list[str]:
    return re.findall(r"```python\n(.*?)```", GUIDE.read_text(), re.S)


def test_the_guide_has_a_snippet_for_each_part_of_the_api():
    text = "\n".join(snippets())
    for call in (
        "whitted.register(",
        "whitted.load_file(",
        "ray_counts()",
        "render_file(",
        "stats.line()",
        "save_render(",
        "reference.render_scene(",
        "physical.compare_models(",
        "convert_to_bitmap(",
        "params.update()",
        "WhittedError",
    ):
        assert call in text, call


def test_the_guides_snippets_run_as_written_from_any_directory(tmp_path):
    program = "\n".join(snippets())
    result = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True, cwd=tmp_path, timeout=600)
    assert result.returncode == 0, result.stderr[-3000:]
    assert 'the scene has no <default name="glow">' in result.stdout
    for written in ("shadows.exr", "shadows.png", "whitted_vs_path.png"):
        assert (tmp_path / written).is_file(), written
