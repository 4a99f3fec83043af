"""A seeded fuzz of the shipped scenes: every mutated scene ends in an image or in one clear error.

Mutations: drop, duplicate or swap elements; drop an attribute or give it another element's value;
set a number to an extreme (0, -1, 1e-30, 1e30, nan, inf, a huge integer). Each mutated scene is
rendered at 8x8 by the CLI in its own subprocess; the outcome must be exit status 0 with an image
(finite where the scene is valid) or exit status 2 with one line on stderr -- never a traceback,
a crash or an abort. WHITTED_FUZZ_CASES sets the number of cases (default 240).
"""

from __future__ import annotations

import copy
import os
import random
import subprocess
import sys
import xml.etree.ElementTree as ElementTree
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from conftest import SCENES

CASES = int(os.environ.get("WHITTED_FUZZ_CASES", "240"))
EXTREMES = ["0", "-1", "1e-30", "1e30", "nan", "inf", "-inf", "4294967297", "0.5", "abc", ""]
NUMERIC_KEYS = ("value", "x", "y", "z", "angle")
SOURCES = sorted(SCENES.glob("**/*.xml"))  # stages, brief scenes and hard cases


def mutate(root: ElementTree.Element, rng: random.Random) -> str:
    """Apply one random mutation in place; returns a description of it."""
    nodes = [node for node in root.iter() if node is not root]
    node = rng.choice(nodes)
    parents = {child: parent for parent in root.iter() for child in parent}
    parent = parents[node]
    kind = rng.choice(["drop", "duplicate", "swap", "drop_attribute", "borrow_attribute", "extreme", "extreme"])
    if kind == "drop":
        parent.remove(node)
    elif kind == "duplicate":
        parent.insert(list(parent).index(node), copy.deepcopy(node))
    elif kind == "swap" and len(parent) > 1:
        children = list(parent)
        i, j = rng.sample(range(len(children)), 2)
        children[i], children[j] = children[j], children[i]
        for child in list(parent):
            parent.remove(child)
        parent.extend(children)
    elif kind == "drop_attribute" and node.attrib:
        del node.attrib[rng.choice(sorted(node.attrib))]
    elif kind == "borrow_attribute" and node.attrib:
        donor = rng.choice([n for n in nodes if n.attrib])
        node.set(rng.choice(sorted(node.attrib)), donor.get(rng.choice(sorted(donor.attrib))))
    else:
        numeric = [n for n in nodes if any(key in n.attrib for key in NUMERIC_KEYS)]
        node = rng.choice(numeric)
        key = rng.choice([key for key in NUMERIC_KEYS if key in node.attrib])
        node.set(key, rng.choice(EXTREMES))
        kind = "extreme"
    return f"{kind} on <{node.tag} {dict(node.attrib)}>"


def make_case(index: int, folder: Path) -> tuple[Path, str]:
    rng = random.Random(1000 + index)
    source = rng.choice(SOURCES)
    root = ElementTree.parse(source).getroot()
    what = [mutate(root, rng) for _ in range(rng.choice([1, 1, 2, 3]))]
    path = folder / f"case_{index:03d}.xml"
    text = ElementTree.tostring(root, encoding="unicode")
    # Keep the textures reachable from the temporary folder.
    text = text.replace('"../textures/', f'"{SCENES}/textures/').replace('"textures/', f'"{SCENES}/textures/')
    path.write_text(text)
    return path, f"{source.name}: " + "; ".join(what)


def run_case(path: Path):
    out = path.with_suffix(".exr")
    result = subprocess.run([sys.executable, "-m", "whitted.cli", "render", str(path), "-o", str(out),
                             "--size", "8x8"], capture_output=True, text=True, timeout=300)
    return result, out


def test_mutated_scenes_end_in_an_image_or_one_clear_error(tmp_path):
    cases = [make_case(i, tmp_path) for i in range(CASES)]
    with ThreadPoolExecutor(max_workers=2) as pool:
        outcomes = list(pool.map(lambda case: run_case(case[0]), cases))
    problems, images, errors = [], 0, 0
    for (path, what), (result, out) in zip(cases, outcomes):
        lines = result.stderr.strip().splitlines()
        if result.returncode == 0:
            from whitted.images import read_exr

            ok = out.is_file() and out.with_suffix(".png").is_file() and np.isfinite(read_exr(out)).all()
            images += ok
            if not ok:
                problems.append(f"{path.name} ({what}): exit 0 without a finite image")
        elif result.returncode == 2:
            errors += 1
            clean = [line for line in lines if not line.startswith("whitted: warning")]
            if len(clean) != 1 or not clean[0].startswith("whitted: error: ") or "Traceback" in result.stderr:
                problems.append(f"{path.name} ({what}): exit 2 but stderr {result.stderr!r}")
            if out.exists():
                problems.append(f"{path.name} ({what}): exit 2 left {out.name}")
        else:
            problems.append(f"{path.name} ({what}): exit {result.returncode}: {result.stderr[-400:]!r}")
    assert not problems, f"{len(problems)} of {CASES} cases went wrong:\n" + "\n".join(problems[:20])
    # The fuzz must exercise both outcomes, or it tests nothing.
    assert images > CASES // 10 and errors > CASES // 10, (images, errors)
