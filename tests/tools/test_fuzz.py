"""A seeded fuzz of the shipped scenes: every mutated scene ends in an image or in one clear error.

Mutations: drop, duplicate or swap elements; drop an attribute or give it another element's value;
set a number to an extreme (0, -1, 1e-30, 1e30, nan, inf, a huge integer). Each mutated scene is
rendered at 8x8 by the CLI in its own subprocess; the outcome must be exit status 0 with an image
(finite where the scene is valid) or exit status 2 with one line on stderr -- never a traceback,
a crash or an abort. WHITTED_FUZZ_CASES sets the number of cases (default 240).

Two more fuzzes of the same kind: ``-D`` values (garbage, huge, negative, NaN, empty) of the
shipped scenes' <default>s, whose one error line must name the parameter (WHITTED_FUZZ_DEFINES,
default 48); and ``params.update()`` with such values for the parameters of our plugins
(phong, passthrough, the textures) in one process: refused by a one-line PluginParameterError
naming the parameter, or rendered finite and non-negative (WHITTED_FUZZ_UPDATES, default 60).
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

from conftest import SCENES, whitted_cli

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
    result = whitted_cli("render", path, "-o", out, "--size", "8x8")
    return result, out


def test_mutated_scenes_end_in_an_image_or_one_clear_error(tmp_path):
    cases = [make_case(i, tmp_path) for i in range(CASES)]
    with ThreadPoolExecutor(max_workers=2) as pool:
        outcomes = list(pool.map(lambda case: run_case(case[0]), cases))
    problems, images, errors = [], 0, 0
    for (path, what), (result, out) in zip(cases, outcomes):
        lines = result.stderr.strip().splitlines()
        if result.returncode == 0:
            from whitted.images.exr import read_exr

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


# ---- -D values -----------------------------------------------------------------------------------

DEFINE_CASES = int(os.environ.get("WHITTED_FUZZ_DEFINES", "48"))
DEFINE_VALUES = [
    "abc",
    "",
    "-1",
    "0",
    "-0",
    "nan",
    "inf",
    "-inf",
    "1e30",
    "1e-30",
    "2.5",
    "0x10",
    "4294967297",
    "2147483648",
    "99999999999999999999",
    "$spp",
    "${width}",
    " 3",
    "1",
    "3",
    "16",
    "64",
]
DEFINE_SCENES = [SCENES / "brief.xml", *sorted((SCENES / "stages").glob("*.xml"))]


def define_case(index: int) -> tuple[Path, list[str]]:
    """A shipped scene and one or two of its <default>s set to garbage, huge, negative, NaN or
    empty values (seeded)."""
    from whitted.scene import file as scenefile

    rng = random.Random(5000 + index)
    scene = rng.choice(DEFINE_SCENES)
    declared = sorted(scenefile.read(scene).defaults)
    names = rng.sample(declared, rng.choice([1, 1, 2]))
    args = [item for name in names for item in ("-D", f"{name}={rng.choice(DEFINE_VALUES)}")]
    if "width" in names or "height" in names:  # the film's size comes from -D: keep the other one small
        args += [item for name in ("width", "height") if name not in names for item in ("-D", f"{name}=8")]
    else:
        args += ["--size", "8x8"]
    return scene, args


def test_mutated_defines_end_in_an_image_or_one_line_naming_the_parameter(tmp_path):
    cases = [define_case(i) for i in range(DEFINE_CASES)]

    def run(indexed):
        index, (scene, args) = indexed
        out = tmp_path / f"define_{index:03d}.exr"
        return whitted_cli("render", scene, "-o", out, *args), out

    with ThreadPoolExecutor(max_workers=2) as pool:
        outcomes = list(pool.map(run, enumerate(cases)))
    problems, images, errors = [], 0, 0
    from whitted.images.exr import read_exr

    for (scene, args), (result, out) in zip(cases, outcomes):
        what = f"{scene.name} {' '.join(args)}"
        names = [arg.split("=")[0] for arg in args if "=" in arg]
        lines = [line for line in result.stderr.strip().splitlines() if not line.startswith("whitted: warning")]
        if result.returncode == 0:
            image = read_exr(out)
            ok = out.with_suffix(".png").is_file() and np.isfinite(image).all() and image.min() >= 0
            images += ok
            if not ok:
                problems.append(f"{what}: exit 0 without a finite, non-negative image")
        elif result.returncode == 2:
            errors += 1
            if (
                len(lines) != 1
                or not lines[0].startswith("whitted: error: ")
                or "Traceback" in result.stderr
                or not any(name in lines[0] for name in names)
            ):
                problems.append(f"{what}: exit 2 but stderr {result.stderr!r}")
            if out.exists():
                problems.append(f"{what}: exit 2 left {out.name}")
        else:
            problems.append(f"{what}: exit {result.returncode}: {result.stderr[-400:]!r}")
    assert not problems, f"{len(problems)} of {DEFINE_CASES} cases went wrong:\n" + "\n".join(problems[:20])
    assert images > DEFINE_CASES // 10 and errors > DEFINE_CASES // 10, (images, errors)


# ---- params.update() of our plugins --------------------------------------------------------------

UPDATE_CASES = int(os.environ.get("WHITTED_FUZZ_UPDATES", "60"))

UPDATES = r"""
import json, math, random, sys
import numpy as np
import drjit as dr
import mitsuba as mi
import whitted
whitted.register("llvm_ad_rgb")
from whitted import load_file
from whitted.plugin.classes import is_plugin

VALUES = [float("nan"), float("inf"), -float("inf"), -1.0, 0.0, 1e-30, 1e30, 0.5, 3.0, 1e6, -1e-6]
scene_path, cases, seed = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
rng = random.Random(seed)
for index in range(cases):
    scene = load_file(scene_path, **{"width": 8, "height": 8, "spp": 1})
    ours = {shape.bsdf().id() for shape in scene.shapes() if is_plugin(shape.bsdf())}
    params = mi.traverse(scene)
    keys = sorted(k for k in params.keys() if k.split(".")[0] in ours
                  and type(params[k]).__name__ in ("Float", "Color3f", "Point2f", "TensorXf"))
    key = rng.choice(keys)
    old = params[key]
    kind = type(old).__name__
    if kind == "TensorXf":
        data = np.array(old)
        if rng.random() < 0.5:
            data[...] = rng.choice(VALUES)
        else:
            data.reshape(-1)[rng.randrange(data.size)] = rng.choice(VALUES)
        new, shown = mi.TensorXf(data), "a tensor, texels changed"
    else:
        width = {"Float": 1, "Color3f": 3, "Point2f": 2}[kind]
        values = [rng.choice(VALUES)] * width if rng.random() < 0.5 else [rng.choice(VALUES) for _ in range(width)]
        new, shown = getattr(mi, kind)(*values), values
    record = {"key": key, "value": str(shown)}
    try:
        params[key] = new
        params.update()
    except Exception as exc:
        record.update(refused=str(exc), kind=type(exc).__name__)
    else:
        image = np.array(mi.render(scene), dtype=np.float64)
        record.update(finite=bool(np.isfinite(image).all()), minimum=float(np.nan_to_num(image, nan=-1).min()))
    print(json.dumps(record), flush=True)
"""


def test_updated_parameters_of_our_plugins_are_refused_in_one_line_or_render_finite(tmp_path):
    """params.update() with garbage, huge, negative or NaN values of phong, passthrough and the
    textures (seeded): each is refused by a one-line PluginParameterError that names the
    parameter, or the scene renders finite and non-negative."""
    result = subprocess.run(
        [sys.executable, "-c", UPDATES, str(SCENES / "brief.xml"), str(UPDATE_CASES), "77"],
        capture_output=True,
        text=True,
        timeout=900,
        cwd=tmp_path,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    import json

    records = [json.loads(line) for line in result.stdout.splitlines()]
    assert len(records) == UPDATE_CASES
    problems, refused, rendered = [], 0, 0
    for record in records:
        if "refused" in record:
            refused += 1
            message, parts = record["refused"], record["key"].split(".")
            named = {".".join(parts[i:j]) for i in range(len(parts)) for j in range(i + 1, len(parts) + 1)}
            if (
                record["kind"] != "PluginParameterError"
                or "\n" in message.strip()
                or not any(f"'{name}'" in message for name in named)
            ):
                problems.append(f"{record['key']} = {record['value']}: refused as {record['kind']}: {message!r}")
        else:
            rendered += 1
            if not record["finite"] or record["minimum"] < 0:
                problems.append(
                    f"{record['key']} = {record['value']}: accepted, and rendered "
                    f"{'non-finite' if not record['finite'] else 'negative'} pixels"
                )
    assert not problems, f"{len(problems)} of {UPDATE_CASES} updates went wrong:\n" + "\n".join(problems[:20])
    assert refused > UPDATE_CASES // 10 and rendered > UPDATE_CASES // 10, (refused, rendered)
