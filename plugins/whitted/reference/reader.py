"""Read a Mitsuba 3 XML scene into the reference tracer's dataclasses (`whitted.reference.model`).

Its own small reader (xml.etree through `whitted.scene.file`, the parse and the ``$name`` defaults
shared with the Mitsuba side), independent of Mitsuba's: it accepts only what the Whitted model of
`whitted.reference` defines and raises `WhittedError` for anything else, with one line naming the
file, the element and what is wrong, so the reference never quietly renders a different scene.

Transforms are 4x4 float64 matrices composed in Mitsuba's order: each element of a <transform> is
applied after the ones before it, M = T_new @ M.
"""

from __future__ import annotations

import copy
import dataclasses
import math

import numpy as np

from ..errors import WhittedError
from ..images.textures import read_texture
from ..scene import file as scenefile
from ..scene.integrator_parameters import PARAMETERS
from ..scene.shipped import resolve
from .model import Camera, Conductor, Dielectric, Integrator, Passthrough, Phong, PointLight, Scene, Shape
from .params import Params, describe, numbers
from .textures import Bitmap, Checker3d, Constant, Planar, Spheremap
from .transforms import coordinate_system, look_at, rotate, scale, translate

INTEGRATOR_FIELDS = {field.name for field in dataclasses.fields(Integrator)}  # what the model keeps

IOR_BY_NAME = {  # Mitsuba's table of named indices of refraction
    "vacuum": 1.0,
    "helium": 1.000036,
    "hydrogen": 1.000132,
    "air": 1.000277,
    "carbon dioxide": 1.00045,
    "water": 1.333,
    "acetone": 1.36,
    "ethanol": 1.361,
    "carbon tetrachloride": 1.461,
    "glycerol": 1.4729,
    "benzene": 1.501,
    "silicone oil": 1.52045,
    "bromine": 1.661,
    "water ice": 1.31,
    "fused quartz": 1.458,
    "pyrex": 1.470,
    "acrylic glass": 1.49,
    "polypropylene": 1.49,
    "bk7": 1.5046,
    "sodium chloride": 1.544,
    "amber": 1.55,
    "pet": 1.575,
    "diamond": 2.419,
}
AXES = {"x": 0, "y": 1, "z": 2}

# ---- The reader --------------------------------------------------------------------------------


class Reader:
    def __init__(self, scene_file, overrides):
        self.scene_file = scene_file
        self.path = scene_file.path
        self.overrides = dict(overrides or {})
        self.cache = {}  # element -> parsed bsdf/texture, so shared (referenced) objects stay shared

    def fail(self, elem, message):
        raise WhittedError(f"{self.path}: {describe(elem)}: {message}")

    # -- attribute values --
    def vector(self, elem, missing, keys="xyz", single=False):
        """value="a, b, c" or x/y/z attributes (missing ones = `missing`); ``single``: value="a"."""
        try:
            if elem.get("value") is not None:
                v = numbers(elem.get("value"))
                if single and len(v) == 1:
                    return v[0]
                if len(v) != 3:
                    raise ValueError
                return np.array(v)
            return np.array([float(elem.get(k, missing)) for k in keys])
        except ValueError:
            self.fail(elem, 'expected three numbers (value="a, b, c" or x, y, z attributes)')

    def transform(self, elem):
        m = np.eye(4)
        for op in elem:
            if op.tag == "translate":
                step = translate(self.vector(op, 0.0))
            elif op.tag == "scale":
                if op.get("value") is not None and len(op.get("value").replace(",", " ").split()) == 1:
                    step = scale(self.vector(op, 1.0, single=True))
                else:
                    step = scale(self.vector(op, 1.0))
            elif op.tag == "rotate":
                axis = self.vector(op, 0.0)
                if abs(np.linalg.norm(axis) - 1.0) > 1e-6:  # Mitsuba does not normalise it
                    self.fail(op, "the rotation axis must have length 1")
                try:
                    angle = float(op.get("angle", 0.0))
                except ValueError:
                    self.fail(op, f"angle '{op.get('angle')}' is not a number (degrees)")
                step = rotate(axis, angle)
            elif op.tag == "matrix":
                try:
                    values = numbers(op.get("value", ""))
                except ValueError:
                    values = []
                if len(values) != 16:
                    self.fail(op, "needs 16 values (row-major 4x4)")
                step = np.array(values).reshape(4, 4)
            elif op.tag == "lookat":
                try:
                    o, t = (np.array(numbers(op.get(k)), dtype=float) for k in ("origin", "target"))
                    u = np.array(numbers(op.get("up", "0, 0, 0")), dtype=float)
                    if not (o.shape == t.shape == u.shape == (3,)):
                        raise ValueError
                except (AttributeError, TypeError, ValueError):
                    self.fail(op, "needs origin and target (and up), three numbers each")
                if not np.any(u) and np.any(t - o):  # no up: Mitsuba makes one, as here
                    u = coordinate_system(t - o)
                if np.linalg.norm(np.cross(u, t - o)) == 0:
                    self.fail(op, "target equals origin, or up is parallel to the view direction")
                step = look_at(o, t, u)
            else:
                self.fail(op, "unsupported transform element")
            m = step @ m
        return m

    # -- objects --
    def target(self, ref):
        obj = self.ids.get(ref.get("id"))
        if obj is None:
            self.fail(ref, f"no top-level <bsdf> or <texture> with id '{ref.get('id')}'")
        return obj

    def texture(self, elem):
        if elem in self.cache:
            return self.cache[elem]
        params, kind = Params(self, elem), elem.get("type")
        if kind == "bitmap":
            tex = self.bitmap(params)
        elif kind in ("planar", "spheremap"):
            images = params.nested("texture")
            filename = params.string("filename", None)
            if len(images) + (filename is not None) != 1 or any(i.get("type") != "bitmap" for i in images):
                self.fail(elem, "needs exactly one image: a nested bitmap named 'image' or a 'filename'")
            image = self.texture(images[0]) if images else self.load_image(elem, filename, False)
            if kind == "spheremap" and not images:
                image.wrap_mode = "clamp"  # s = 0 and s = 1 are opposite sides: no wrapping
            if kind == "spheremap":
                tex = Spheremap(image)
            else:
                a, b = self.axes(params, "xz")
                lo, hi = params.point("min", (0.0, 0.0, 0.0)), params.point("max", (1.0, 1.0, 0.0))  # the plugin's
                if lo[0] == hi[0] or lo[1] == hi[1]:
                    self.fail(elem, "needs points 'min' and 'max' with min.x != max.x, min.y != max.y")
                tex = Planar(a, b, (lo[0], lo[1]), (hi[0], hi[1]), image)
        elif kind == "checker3d":
            tex = Checker3d(
                params.rgb("color0", 0.0),
                params.rgb("color1", (0.8, 0.0, 0.8)),
                *self.axes(params, "yz"),
                params.float("scale", 1.0, positive=True),
                params.string("rounding", "trunc", ("trunc", "floor")),
            )
        else:
            self.fail(elem, "unsupported texture type (bitmap, planar, checker3d, spheremap)")
        params.done()
        self.cache[elem] = tex
        return tex

    def axes(self, params, default):
        axes = params.string("axes", default)
        if len(axes) != 2 or axes[0] == axes[1] or not set(axes) <= set(AXES):
            self.fail(params.elem, f"parameter 'axes': '{axes}' must be two different letters of x, y, z")
        return AXES[axes[0]], AXES[axes[1]]

    def bitmap(self, params):
        filename = params.string("filename", None)
        if filename is None:
            self.fail(params.elem, "needs a 'filename'")
        filter_type = params.string("filter_type", "bilinear", ("bilinear", "nearest"))
        wrap_mode = params.string("wrap_mode", "repeat", ("repeat", "clamp", "mirror"))
        image = self.load_image(params.elem, filename, params.boolean("raw", False))
        return Bitmap(image.image, filter_type, wrap_mode)

    def load_image(self, elem, filename, raw):
        # Found as Mitsuba's file resolver finds it: the <path> folders, the scene's, the current one.
        path = self.scene_file.resolve(filename)
        if path.is_dir():
            self.fail(elem, f"texture file '{filename}' is a folder, not an image file")
        if not path.is_file():
            self.fail(elem, f"texture file '{filename}' not found ({self.scene_file.looked_in()})")
        try:  # raw: the stored values as they are, no sRGB decode
            return Bitmap(read_texture(path, raw=raw))
        except WhittedError as exc:
            self.fail(elem, str(exc))

    def bsdf(self, elem):
        if elem in self.cache:
            return self.cache[elem]
        params, kind = Params(self, elem), elem.get("type")
        if kind == "phong":
            bsdf = Phong(
                params.texture("diffuse_reflectance", 0.5),
                params.rgb("specular_reflectance", 1.0),
                params.float("exponent", 50.0, positive=True),
                params.rgb("reflectivity", 0.0, unit=True),
            )
        elif kind == "diffuse":
            bsdf = Phong(params.texture("reflectance", 0.5), np.zeros(3), 1.0, np.zeros(3), one_sided=True)
        elif kind == "conductor":
            if params.string("material", "none") != "none" or "eta" in params.values or "k" in params.values:
                self.fail(elem, "only material='none' (a perfect mirror) is supported by the reference")
            bsdf = Conductor(params.rgb("specular_reflectance", 1.0))
        elif kind in ("dielectric", "thindielectric"):
            eta = self.ior(params, "int_ior", 1.5046) / self.ior(params, "ext_ior", 1.000277)
            bsdf = Dielectric(
                eta,
                params.rgb("specular_reflectance", 1.0),
                params.rgb("specular_transmittance", 1.0),
                kind == "thindielectric",
            )
        elif kind == "passthrough":
            inner = params.nested("bsdf")
            if len(inner) > 1 or any(i.get("type") not in ("phong", "diffuse") for i in inner):
                self.fail(elem, "takes at most one nested bsdf, of type phong or diffuse")
            nested = self.bsdf(inner[0]) if inner else Phong(Constant(np.ones(3)), np.ones(3), 50.0, np.zeros(3))
            bsdf = Passthrough(params.texture("transmittance", 0.5, unit=True), nested)
        elif kind == "twosided":  # the nested BSDF, on both sides alike
            inner = params.nested("bsdf")
            if len(inner) != 1:
                self.fail(elem, "needs exactly one nested bsdf")
            bsdf = self.bsdf(inner[0])
            if hasattr(bsdf, "one_sided"):
                bsdf = dataclasses.replace(bsdf, one_sided=False)
        else:
            self.fail(
                elem,
                "unsupported bsdf type (phong, passthrough, diffuse, conductor, dielectric, thindielectric, twosided)",
            )
        params.done()
        self.cache[elem] = bsdf
        return bsdf

    def ior(self, params, name, default):
        child = params.values.get(name)
        if child is not None and child.tag == "string":
            value = IOR_BY_NAME.get(params.string(name, "").lower())
            if value is None:
                self.fail(child, f"parameter '{name}': unknown material (known: {', '.join(IOR_BY_NAME)})")
            return value
        return params.float(name, default, positive=True)

    def shape(self, elem):
        params, kind = Params(self, elem), elem.get("type")
        to_world = params.transform("to_world")
        if kind == "sphere":
            to_world = (
                to_world
                @ translate(params.point("center", np.zeros(3)))
                @ scale(params.float("radius", 1.0, positive=True))
            )
            m = to_world[:3, :3]
            r2 = float(m[:, 0] @ m[:, 0])
            if not np.allclose(m.T @ m, r2 * np.eye(3), rtol=0, atol=1e-9 * r2):
                self.fail(elem, "to_world must not scale non-uniformly or shear a sphere")
        elif kind not in ("rectangle", "cube"):
            self.fail(elem, "unsupported shape type (sphere, rectangle, cube)")
        if abs(np.linalg.det(to_world[:3, :3])) < 1e-300:
            self.fail(elem, "to_world is singular")
        flip = params.boolean("flip_normals", False)
        bsdfs = params.nested("bsdf")
        if len(bsdfs) > 1:
            self.fail(elem, "has more than one bsdf")
        if params.nested("emitter"):
            self.fail(elem, 'area emitters are not supported (use <emitter type="point">)')
        bsdf = self.bsdf(bsdfs[0]) if bsdfs else Phong(Constant(np.full(3, 0.5)), np.zeros(3), 1.0, np.zeros(3))
        params.done()
        if kind == "cube" and uses_shape_uv(bsdf):
            self.fail(
                elem,
                "a bitmap used directly needs the shape's uv: the reference has it for "
                "rectangle and sphere only (use planar)",
            )
        return Shape(kind, to_world, flip, bsdf, describe(elem))

    def emitter(self, elem):
        params = Params(self, elem)
        if elem.get("type") != "point":
            self.fail(elem, "unsupported emitter type (only point)")
        if "position" in params.values and "to_world" in params.values:
            self.fail(elem, "give either 'position' or 'to_world', not both")
        position = (
            params.transform("to_world")[:3, 3]
            if "to_world" in params.values
            else params.point("position", np.zeros(3))
        )
        light = PointLight(position, params.rgb("intensity", 1.0))
        params.done()
        return light

    def integrator(self, elem):
        params = Params(self, elem)
        if elem.get("type") != "whitted":
            self.fail(elem, "the reference only renders integrator type 'whitted'")
        # every parameter of the plugin's table is read (and checked); the model keeps those that
        # change its image (specialize, emitter_samples, hide_emitters do not, here; layers it has not)
        values = {}
        for parameter in PARAMETERS:
            values[parameter.name] = self.integrator_parameter(elem, params, parameter, values.get("units", "brief"))
        if values["layers"]:
            self.fail(elem, "the reference renders no layers: render them with the mitsuba engine")
        it = Integrator(**{name: value for name, value in values.items() if name in INTEGRATOR_FIELDS})
        if it.units != "brief":
            self.fail(
                elem, "the reference renders the brief's units only: render units 'mitsuba' with the mitsuba engine"
            )
        params.done()
        return it

    def integrator_parameter(self, elem, params: Params, parameter, units: str):
        """One parameter of the whitted integrator's table, read as its type and range say."""
        default = parameter.default_for(units)
        if parameter.type == "rgb":
            return params.rgb(parameter.name, default)
        if parameter.type == "boolean":
            return params.boolean(parameter.name, default)
        if parameter.type == "string":
            return params.string(parameter.name, default, parameter.choices)
        if parameter.type == "integer":
            return params.integer(parameter.name, default, minimum=parameter.minimum, maximum=parameter.maximum)
        value = params.float(parameter.name, default)
        if parameter.minimum is not None and value < parameter.minimum:
            self.fail(elem, f"parameter '{parameter.name}' must be >= {parameter.minimum:g}")
        return value

    def sensor(self, elem):
        params = Params(self, elem)
        if elem.get("type") != "perspective":
            self.fail(elem, "unsupported sensor type (only perspective)")
        if "fov" in params.values and "focal_length" in params.values:
            self.fail(elem, "give either 'fov' or 'focal_length', not both")
        if "fov" in params.values:
            fov = params.float("fov", 0.0, positive=True)
            fov_axis = params.string("fov_axis", "x", ("x", "y", "diagonal", "smaller", "larger"))
        else:  # Mitsuba's default: a 50 mm lens on 36 x 24 mm film, measured along the diagonal
            text = params.string("focal_length", "50mm")
            try:
                focal = float(text[:-2] if text.endswith("mm") else text)
            except ValueError:
                self.fail(elem, f"focal_length '{text}' is not a length in mm, like 50mm")
            if not focal > 0:
                self.fail(elem, "focal_length must be > 0")
            fov = math.degrees(2 * math.atan(math.hypot(36.0, 24.0) / (2 * focal)))
            fov_axis = "diagonal"
        near, far = params.float("near_clip", 0.01, positive=True), params.float("far_clip", 1e4, positive=True)
        to_world = params.transform("to_world")
        if not np.allclose(to_world[:3, :3].T @ to_world[:3, :3], np.eye(3), atol=1e-4):
            self.fail(elem, "to_world must be rigid (no scale or shear), as Mitsuba requires")
        films, samplers = params.nested("film"), params.nested("sampler")
        if len(films) != 1 or len(samplers) != 1:
            self.fail(elem, 'needs one <film type="hdrfilm"> and one <sampler type="stratified">')
        width, height = self.film(films[0])
        n = self.sampler(samplers[0])
        params.done()
        aspect = width / height
        if fov_axis == "smaller":
            fov_axis = "y" if aspect > 1 else "x"
        elif fov_axis == "larger":
            fov_axis = "x" if aspect > 1 else "y"
        half = math.tan(math.radians(fov) / 2)
        if fov_axis == "y":  # convert to the horizontal half-width of the image plane at z = 1
            half *= aspect
        elif fov_axis == "diagonal":
            half /= math.sqrt(1 + 1 / aspect**2)
        return Camera(to_world, math.degrees(2 * math.atan(half)), near, far, width, height, n)

    def film(self, elem):
        params = Params(self, elem)
        if elem.get("type") != "hdrfilm":
            self.fail(elem, "unsupported film type (only hdrfilm)")
        size = params.integer("width", 768, minimum=1), params.integer("height", 576, minimum=1)
        params.string("pixel_format", "rgb", ("rgb", "rgba"))
        filters = params.nested("rfilter")
        if len(filters) != 1 or filters[0].get("type") != "box" or len(filters[0]):
            self.fail(elem, 'needs <rfilter type="box"/>: the reference cannot match other filters')
        params.done()
        return size

    def sampler(self, elem):
        params = Params(self, elem)
        if elem.get("type") != "stratified" or params.boolean("jitter", True):
            self.fail(
                elem,
                "the reference needs a deterministic sampler: "
                '<sampler type="stratified"> with <boolean name="jitter" value="false"/>',
            )
        count = params.integer("sample_count", 4, minimum=1)
        params.integer("seed", 0)  # only permutes the sample order, which equal weights ignore
        params.done()
        return math.isqrt(count - 1) + 1  # rounded up to the next perfect square, as Mitsuba does

    # -- the file --
    def read(self) -> Scene:
        scene_file = self.scene_file
        root = copy.deepcopy(scene_file.root)  # (substituted in place below: the file's own stays as read)
        if not root.get("version").startswith("3."):
            self.fail(root, 'the root must be <scene version="3.x.y"> (Mitsuba 3 format)')
        self.substitute(root, scene_file.values(self.overrides))
        children = [c for c in root if c.tag != "default"]
        self.ids = {c.get("id"): c for c in children if c.tag in ("bsdf", "texture") and c.get("id")}
        integrators = [self.integrator(c) for c in children if c.tag == "integrator"]
        sensors = [self.sensor(c) for c in children if c.tag == "sensor"]
        shapes = [self.shape(c) for c in children if c.tag == "shape"]
        lights = [self.emitter(c) for c in children if c.tag == "emitter"]
        for c in children:
            if c.tag == "bsdf":
                self.bsdf(c)
            elif c.tag == "texture":
                self.texture(c)
            elif c.tag not in ("integrator", "sensor", "shape", "emitter", "path"):
                self.fail(c, "unsupported top-level element")
        if len(integrators) != 1 or len(sensors) != 1:
            self.fail(root, 'needs exactly one <integrator type="whitted"> and one <sensor>')
        return Scene(self.path, integrators[0], sensors[0], shapes, lights)

    def substitute(self, root, values: dict[str, str]):
        """Replace $name in every attribute value by its <default> (or override)."""
        for elem in root.iter():
            if elem.tag != "default":

                def missing(name, elem=elem):
                    self.fail(elem, f"'${name}' has no <default>")

                for key, text in elem.attrib.items():
                    elem.set(key, scenefile.substitute(text, values, missing))


def uses_shape_uv(bsdf) -> bool:
    """True when a bitmap is a direct parameter, i.e. looked up at the shape's own uv."""
    if isinstance(bsdf, Passthrough):
        return isinstance(bsdf.transmittance, Bitmap) or uses_shape_uv(bsdf.nested)
    return isinstance(bsdf, Phong) and isinstance(bsdf.kd, Bitmap)


def read_scene(scene, overrides: dict[str, str] | None = None) -> Scene:
    """A Mitsuba 3 XML scene as a `Scene`: ``scene`` a file's path or a shipped scene's name
    ("stages/04_shadows", "brief": found from any folder, as the command finds them), or the file
    already parsed (`whitted.scene.file.SceneFile`, its <include>s in place); raises WhittedError
    for anything unsupported."""
    scene_file = scene if isinstance(scene, scenefile.SceneFile) else scenefile.read(resolve(str(scene)))
    return Reader(scene_file, overrides).read()
