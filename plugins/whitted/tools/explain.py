"""`whitted explain SCENE --pixel X,Y`: why a pixel is the colour it is, as its ray tree.

Whitted's paper explained his method with one pixel's ray tree; this is that tree for any pixel
of any scene the whitted integrator renders. Each of the pixel's camera rays (n x n at the
sub-cell centres, as the render casts them) is traced once more, by the same integrator in the
scalar variant (scalar_rgb; scalar_mono for a mono variant), with a recorder
(`whitted.integrators.recording.RayTree`) that writes down every ray it casts: its kind, what it
hit (the shape's and BSDF's ids and types, the distance, the point, the normal, entering or
leaving), the terms it added there (emitted, background, ambient, and each light's n.l, shadow
transmittance, diffuse and specular parts or the BSDF's eval(), and its E), the weights of the
branches it spawned and its contribution to the pixel (beta times its terms).

Why the scalar variant of the integrator itself, and not the reference or a second tracer:
the tree is then the render's own, for every scene the integrator renders (Mitsuba's own BSDFs
and emitters included), and no second model can drift from the first. A camera ray's
contributions sum to what the integrator returned for it, and the pixel is their mean; the sum
is checked against that value before anything is shown (float32 arithmetic against the
recorder's float64 sums: within 1e-5), so the tree sums to the scalar render's pixel. The llvm
render of the pixel agrees as the two variants do (the same arithmetic compiled into one kernel,
rounded otherwise: ~1e-6, up to 1e-4 after six bounces through glass); a scene with sampled
lights (area, environment) draws its samples from the scalar sampler, so its tree is one
estimate of the pixel, not the llvm render's own draw.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import WhittedError
from ..render.options import RenderOptions

KIND_LABELS = {
    "camera": "camera",
    "reflected": "reflected",
    "refracted": "refracted",
    "passthrough": "pass-through",
    "shadow": "shadow",
}
VARIANT = "scalar_rgb"  # the one scalar variant Mitsuba ships with colour (no scalar_mono)
SUM_TOLERANCE = 1e-5  # the recorded contributions against the integrator's value (relative to max(1, |v|))


@dataclass
class Explanation:
    """A pixel's ray trees and what they sum to."""

    scene: Path
    pixel: tuple[int, int]
    size: tuple[int, int]
    variant: str
    side: int  # n of the n x n camera rays
    value: list[float]  # the pixel: the mean of its camera rays' radiance
    rays: list  # RayNode per camera ray
    ray_values: list  # what the integrator returned for each camera ray
    positions: list  # each camera ray's film position (x, y) in pixels
    note: str = ""  # how the render's own samples differ, where they do

    def as_dict(self) -> dict:
        return {
            "scene": str(self.scene),
            "pixel": list(self.pixel),
            "size": list(self.size),
            "variant": self.variant,
            "camera_rays": self.side * self.side,
            "value": self.value,
            "note": self.note or None,
            "rays": [
                dict(root.as_dict(), value=value, film_position=position)
                for root, value, position in zip(self.rays, self.ray_values, self.positions)
            ],
        }


def parse_pixel(text: str, width: int, height: int) -> tuple[int, int]:
    """'X,Y' (0-based, (0, 0) the top left pixel) checked against the film's size."""
    parts = text.replace(" ", "").split(",")
    try:
        x, y = (int(part) for part in parts)
    except ValueError:
        raise WhittedError(
            f"--pixel '{text}': expected X,Y, two whole numbers like 120,96 (0,0 is the top left pixel)"
        ) from None
    if not (0 <= x < width and 0 <= y < height):
        raise WhittedError(
            f"--pixel {x},{y}: outside the {width}x{height} film (X from 0 to {width - 1}, Y from 0 to {height - 1})"
        )
    return x, y


def explain(options: RenderOptions, pixel: str) -> Explanation:
    """The ray trees of ``pixel`` ('X,Y') of the scene ``options`` describes (after
    `whitted.render.start` of `VARIANT`)."""
    import mitsuba as mi

    from ..integrators.recording import RayTree
    from ..plugin.classes import is_plugin
    from ..render.loading import load_into_mitsuba
    from ..render.strips import at_sub_cell_centres
    from ..sampling.camera_rays import CameraRays

    scene = load_into_mitsuba(options.scene, options.overrides, inspect=True)
    integrator = scene.integrator()
    if not is_plugin(integrator, "whitted"):
        raise WhittedError(
            f"{options.path}: explain follows the whitted integrator's rays; this "
            f"scene's integrator is {integrator.class_name()} (give the scene "
            f'<integrator type="whitted"/>)'
        )
    sensor = scene.sensors()[0]
    width, height = (int(v) for v in sensor.film().size())
    x, y = parse_pixel(pixel, width, height)
    spp = options.spp or int(sensor.sampler().sample_count())
    side = max(1, math.isqrt(spp))
    note = ""
    if not at_sub_cell_centres(sensor, side * side):
        note = (
            f"the scene's {sensor.sampler().class_name()} and "
            f"{sensor.film().rfilter().class_name()} place the render's samples otherwise: "
            f"these are {side}x{side} rays at the pixel's sub-cell centres"
        )
    recorder = RayTree()
    integrator.recorder = recorder
    try:
        integrator.prepare(scene)
        rays = CameraRays(scene, integrator)
        values = rays.trace(np.array([x]), np.array([y]), 0, 0, side, side, mean=False)
    finally:
        integrator.recorder = None
    values = values.reshape(side * side, -1).astype(np.float64)
    if mi.is_monochromatic:
        values = values[:, :1]
    positions = [[x + (a + 0.5) / side, y + (b + 0.5) / side] for b in range(side) for a in range(side)]
    for root, value in zip(recorder.roots, values):
        total = root.total()
        if max(abs(t - v) / max(1.0, abs(v)) for t, v in zip(total, value)) > SUM_TOLERANCE:
            raise WhittedError(
                f"{options.path}: pixel {x},{y}: the recorded tree sums to {total}, "
                f"the integrator returned {list(value)} (a recorder bug: please report)"
            )
    return Explanation(
        options.path,
        (x, y),
        (width, height),
        mi.variant(),
        side,
        values.mean(axis=0).tolist(),
        recorder.roots,
        values.tolist(),
        positions,
        note,
    )


# ---- Text --------------------------------------------------------------------------------------


def numbers(values, digits: int = 4) -> str:
    values = list(values)
    if len(values) > 1 and all(v == values[0] for v in values):
        return f"{values[0]:.{digits}g}"
    return "(" + ", ".join(f"{v:.{digits}g}" for v in values) + ")"


def named(hit: dict, key: str) -> str:
    """'glass (dielectric)', or the type alone where the scene gave no id."""
    ident, kind = hit.get(key), hit.get(f"{key}_type")
    return f"'{ident}' ({kind})" if ident else f"{'an' if kind[:1].lower() in 'aeiou' else 'a'} {kind}"


def describe_hit(node) -> str:
    if node.hit is None:
        return "missed everything: left the scene"
    hit = node.hit
    return (
        f"hit {named(hit, 'shape')} with bsdf {named(hit, 'bsdf')} at t = {hit['distance']:.4g}, "
        f"p = {numbers(hit['point'])}, n = {numbers(hit['normal'], 3)}, {hit['side']}"
    )


def describe_light(entry: dict) -> str:
    parts = [
        f"light {repr(entry['light']) if entry['light'] else 'a ' + entry['light_type']}"
        f" ({entry['light_type']}{', sampled' if entry['sampled'] else ''})"
    ]
    if "n_dot_l" in entry:
        parts.append(f"n.l = {entry['n_dot_l']:.4g}")
    if not entry["lit"]:
        return ", ".join(parts) + ": unlit (it faces away from the light)"
    if "shadow" in entry:
        parts.append(f"shadow transmittance {numbers(entry['shadow'])}")
    if "diffuse" in entry:
        parts.append(f"diffuse {numbers(entry['diffuse'])}")
    if "specular" in entry:
        parts.append(f"specular {numbers(entry['specular'])} (r.v = {entry['r_dot_v']:.4g})")
    if "f" in entry:
        parts.append(f"BSDF eval {numbers(entry['f'])}")
    parts.append(f"E {numbers(entry['E'])}")
    parts.append(f"adds {numbers(entry['radiance'])}")
    return ", ".join(parts)


def tree_lines(node, prefix: str = "", last: bool = True, top: bool = True) -> list[str]:
    """The tree under ``node`` as indented lines (├─ └─ │)."""
    branch = "" if top else ("└─ " if last else "├─ ")
    label = KIND_LABELS[node.kind]
    if node.kind == "shadow":
        hit = node.hit
        return [
            f"{prefix}{branch}shadow ray toward {named(hit, 'light')}: transmittance "
            f"{numbers(hit['transmittance'] or [1.0])}"
        ]
    weight = "" if node.kind == "camera" else f" weight {numbers(node.weight)}, beta {numbers(node.throughput)}"
    lines = [f"{prefix}{branch}{label} ray (depth {node.depth}){weight}: {describe_hit(node)}"]
    inner = prefix + ("" if top else ("   " if last else "│  "))
    for name, value in node.terms.items():
        lines.append(f"{inner}· {name} {numbers(value)}")
    for entry in node.lights:
        lines.append(f"{inner}· {describe_light(entry)}")
    if node.contribution is not None:
        lines.append(f"{inner}= contributes {numbers(node.contribution)} to the pixel")
    if node.hit is not None and node.depth == node.max_depth and node.kind != "shadow":
        lines.append(f"{inner}· max_depth {node.max_depth} reached: no branch from here")
    for k, child in enumerate(node.children):
        lines += tree_lines(child, inner, k == len(node.children) - 1, top=False)
    return lines


def text(explanation: Explanation) -> str:
    e = explanation
    count = e.side * e.side
    lines = [
        f"pixel {e.pixel[0]},{e.pixel[1]} of {e.scene} ({e.size[0]}x{e.size[1]}, {e.variant}): "
        f"{numbers(e.value, 6)} = the mean of {count} camera ray{'s' if count > 1 else ''}"
    ]
    if e.note:
        lines.append(f"({e.note})")
    for k, (root, value, position) in enumerate(zip(e.rays, e.ray_values, e.positions)):
        lines.append("")
        lines.append(
            f"camera ray {k + 1} of {count}, film ({position[0]:.4g}, {position[1]:.4g}): radiance {numbers(value, 6)}"
        )
        lines += tree_lines(root)
    return "\n".join(lines)


def as_json(explanation: Explanation) -> str:
    return json.dumps(explanation.as_dict(), indent=2)


# ---- The picture -------------------------------------------------------------------------------


def plot(explanation: Explanation, path, ray: int = 0):
    """Draw camera ray ``ray``'s tree (rays as edges with their weights, hits as nodes, shadow
    rays dashed) to ``path`` (PNG, written whole). Depth runs left to right; leaves are spread
    top to bottom, so a depth-6 tree of mirrors and glass stays readable."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..images.atomic import write_whole

    root = explanation.rays[ray]
    places, leaves = {}, [0]

    def place(node, depth):
        kids = node.children
        if not kids:
            places[id(node)] = (depth, leaves[0])
            leaves[0] += 1
            return places[id(node)][1]
        ys = [place(child, depth + 1) for child in kids]
        places[id(node)] = (depth, sum(ys) / len(ys))
        return places[id(node)][1]

    place(root, 0)
    colours = {
        "camera": "black",
        "reflected": "tab:blue",
        "refracted": "tab:green",
        "passthrough": "tab:orange",
        "shadow": "tab:gray",
    }
    figure, axes = plt.subplots(figsize=(3 + 2.6 * max(d for d, _ in places.values()), 1.5 + 0.55 * leaves[0]))

    def draw(node):
        x, y = places[id(node)]
        hit = node.hit or {}
        if node.kind == "shadow":
            label = str(hit.get("light") or hit.get("light_type"))
        elif node.hit is None:
            label = "miss"
        else:
            label = hit.get("shape") or hit.get("shape_type")
            label = f"{label}\n{hit.get('bsdf') or hit.get('bsdf_type')}"
        if node.contribution is not None and node.kind != "shadow":
            label += f"\n+{numbers(node.contribution, 3)}"
        axes.annotate(
            label,
            (x, y),
            ha="center",
            va="center",
            fontsize=7,
            bbox=dict(boxstyle="round", fc="white", ec=colours[node.kind]),
        )
        for child in node.children:
            cx, cy = places[id(child)]
            axes.plot(
                [x, cx], [y, cy], color=colours[child.kind], zorder=0, linestyle="--" if child.kind == "shadow" else "-"
            )
            axes.text(
                (x + cx) / 2,
                (y + cy) / 2,
                f"{KIND_LABELS[child.kind]}\n{numbers(child.weight, 3)}",
                fontsize=6,
                color=colours[child.kind],
                ha="center",
                va="bottom",
            )
            draw(child)

    draw(root)
    axes.set_xlim(-0.6, max(d for d, _ in places.values()) + 0.6)
    axes.set_ylim(leaves[0] - 0.4, -0.6)
    axes.axis("off")
    e = explanation
    axes.set_title(
        f"{Path(e.scene).name}, pixel {e.pixel[0]},{e.pixel[1]}: camera ray {ray + 1} of "
        f"{e.side * e.side}, radiance {numbers(e.ray_values[ray], 4)}",
        fontsize=9,
    )
    figure.tight_layout()

    def write(temp):
        figure.savefig(temp, format="png", dpi=110)

    try:
        write_whole({Path(path): write}, what=str(path))
    finally:
        plt.close(figure)
    return Path(path)
