"""scenes/hard/README.md's right answers, checked against our renders so that the page cannot go stale.

The README's table has a row per hard case; its last column states pixel values, each written
``(x, y) = v ± t`` or ``(x, y) = (r, g, b) ± t``, optionally ``(x, y) with name=value = ...``
(the scene rendered with that <default> set): the linear RGB of pixel (column x, row y) of the
scene's own 33 x 33 image, in every channel within t. Here:

- the table has a row for every scene in scenes/hard and none for a scene that is not there;
- every "±" of a row belongs to a value this file reads (a value written in a way the parser
  misses would otherwise go unchecked);
- every value holds in both engines (the Mitsuba plugins, llvm_ad_rgb, and the numpy reference),
  and every pixel of every image is finite, as the README says;
- the check itself can fail: a value off by twice its tolerance is reported.
"""

from __future__ import annotations

import re
from pathlib import Path

from whitted.render import render_file

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
HARD = ROOT / "scenes" / "hard"
README = HARD / "README.md"
ENGINES = ("llvm_ad_rgb", "reference")

NUMBER = r"-?\d+(?:\.\d+)?(?:e-?\d+)?"
CLAIM = re.compile(
    rf"\((\d+), (\d+)\)(?: with (\w+=[^\s,=]+(?:, \w+=[^\s,=]+)*))? = "
    rf"(\({NUMBER}, {NUMBER}, {NUMBER}\)|{NUMBER}) ± ({NUMBER})"
)

# tir_slab has no light on purpose: the loader says so with a RuntimeWarning.
pytestmark = pytest.mark.filterwarnings("ignore:.*the scene has no light:RuntimeWarning")


# ---- Reading the table -------------------------------------------------------------------------


def parse_claims(answer: str) -> list[dict]:
    """The values of one answer cell: [{x, y, extra, value (3,), tolerance, text}]."""
    claims = []
    for match in CLAIM.finditer(answer):
        x, y, extra, value, tolerance = match.groups()
        numbers = [float(v) for v in value.strip("()").split(",")]
        claims.append(
            {
                "x": int(x),
                "y": int(y),
                "extra": dict(pair.split("=") for pair in extra.split(", ")) if extra else {},
                "value": np.broadcast_to(np.array(numbers), (3,)),
                "tolerance": float(tolerance),
                "text": match.group(0),
            }
        )
    return claims


def read_table(text: str) -> dict[str, tuple[str, list[dict]]]:
    """scene name -> (its answer cell, its values), from the rows that start with a `name`."""
    rows = {}
    for line in text.splitlines():
        if not line.startswith("| `"):
            continue
        cells = [cell.strip() for cell in line.strip().strip("|").split(" | ")]
        assert len(cells) == 3, f"README row with {len(cells)} cells, not 3: {line[:60]}"
        name = cells[0].strip("`")
        assert name not in rows, f"README: {name} has two rows"
        rows[name] = (cells[2], parse_claims(cells[2]))
    return rows


TABLE = read_table(README.read_text(encoding="utf-8"))


# ---- Rendering, each image once ----------------------------------------------------------------

_IMAGES: dict = {}


def image_of(name: str, engine: str, extra: dict) -> np.ndarray:
    key = (name, engine, tuple(sorted(extra.items())))
    if key not in _IMAGES:
        path = HARD / f"{name}.xml"
        if engine == "reference":
            image, _ = render_file(path, engine="reference", extra=extra or None)
        else:
            image, _ = render_file(path, variant=engine, extra=extra or None)
        _IMAGES[key] = np.asarray(image, dtype=np.float64)[..., :3]
    return _IMAGES[key]


def mismatches(claims: list[dict], image_for) -> list[str]:
    """Each value that ``image_for(extra)`` (an image) does not show, as a line."""
    problems = []
    for claim in claims:
        image = image_for(claim["extra"])
        bad = ~np.isfinite(image).all(axis=-1)
        if bad.any():
            problems.append(
                f"{int(bad.sum())} pixels not finite, first at (x, y) = "
                f"{tuple(int(v) for v in np.argwhere(bad)[0][::-1])}"
            )
        pixel = image[claim["y"], claim["x"]]
        error = float(np.abs(pixel - claim["value"]).max())
        if not error <= claim["tolerance"]:
            problems.append(f"{claim['text']}: the render gives {np.round(pixel, 6).tolist()} (off by {error:.3g})")
    return problems


# ---- The table and the scenes ------------------------------------------------------------------


def test_every_hard_case_has_a_row_and_every_row_a_scene():
    scenes = {path.stem for path in HARD.glob("*.xml")}
    assert scenes - set(TABLE) == set(), f"hard cases without a row in {README.name}"
    assert set(TABLE) - scenes == set(), f"rows in {README.name} for scenes that are not there"


@pytest.mark.parametrize("name", sorted(TABLE))
def test_every_value_of_a_row_is_read(name):
    answer, claims = TABLE[name]
    assert claims, f"{name}: the row states no value the test can read"
    assert answer.count("±") == len(claims), (
        f"{name}: {answer.count('±')} '±' in the row but {len(claims)} values read: {[c['text'] for c in claims]}"
    )
    size = 33
    for claim in claims:
        assert 0 <= claim["x"] < size and 0 <= claim["y"] < size, claim["text"]
        assert 0 < claim["tolerance"] <= 0.05, f"{claim['text']}: a tolerance that checks nothing"


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("name", sorted(TABLE))
def test_the_readme_values_hold(name, engine):
    _, claims = TABLE[name]
    problems = mismatches(claims, lambda extra: image_of(name, engine, extra))
    assert not problems, f"{name} ({engine}): " + "; ".join(problems)


# ---- The check can fail ------------------------------------------------------------------------


def test_a_value_off_by_twice_its_tolerance_is_reported():
    claims = parse_claims("(3, 1) = (0.25, 0.5, 0.75) ± 1e-4; (0, 2) with max_depth=2 = 0.1 ± 1e-3")
    assert [(c["x"], c["y"], c["extra"]) for c in claims] == [(3, 1, {}), (0, 2, {"max_depth": "2"})]
    image = np.zeros((4, 4, 3))
    image[1, 3] = (0.25, 0.5, 0.75)
    image[2, 0] = 0.1
    assert mismatches(claims, lambda extra: image) == []
    image[1, 3, 2] += 2e-4
    problems = mismatches(claims, lambda extra: image)
    assert len(problems) == 1 and problems[0].startswith("(3, 1) = (0.25, 0.5, 0.75) ± 1e-4"), problems
    image[0, 0, 1] = np.nan
    assert any("not finite" in line for line in mismatches(claims, lambda extra: image))


def test_a_value_written_so_that_the_parser_misses_it_is_counted():
    answer = "(16, 16) = 0.25 ± 1e-5; (16, 0) ~ 0.96776 ± 1e-4"  # '~' instead of '='
    assert len(parse_claims(answer)) == 1 and answer.count("±") == 2
