"""The brief's ray tracer as a lecture writes it: one ray at a time, `trace` calling itself.

Read it top to bottom; each section uses the ones below it. `render` sends rays through the
pixels (the brief's 2 x 2 supersampling) by `camera_ray`; `trace` is the recursion: the nearest
hit, its local colour, its child rays; `shade` says what each material adds (a mirror ray,
refraction split by `fresnel`, pass-through); `local_phong` and `shadow` are the local term;
then the optics (`reflect`, `refract`, `fresnel`) and the geometry (`intersect_sphere`,
`intersect_plane`, `intersect_rectangle`, `intersect_cube`). Read the numpy reference
(trace.py) next: the same model for batches of rays, the recursion unrolled.

It is the reference's model, not a second one: the scene comes from `whitted.reference.read_scene`
(model.py's dataclasses), the textures are textures.py's objects, the spawn offset and the shadow
layer limit are trace.py's. Both are float64: the images agree to ~1e-11 (checked on every stage,
tests/reference/test_readable_tracer.py). Plain Python: about a second for a stage at 24 x 24.
It refuses (WhittedError) the one thing its recursion cannot say: a min_weight cut-off, which
needs the weight of the whole branch, and `trace` does not carry it.

The lecture's trace(ray, depth) is `trace(scene, origin, direction, depth)` here: the ray is its
origin and direction, and the scene is passed in rather than global.

    from whitted.reference import readable
    image = readable.render("stages/04_shadows", {"width": "32", "height": "32"})  # any folder
"""

from __future__ import annotations

import math
from collections import namedtuple
from types import SimpleNamespace

import numpy as np

from ..errors import WhittedError
from .model import Conductor, Dielectric, Passthrough, Phong, Scene
from .reader import read_scene
from .trace import EPS, MAX_SHADOW_LAYERS


class Vec(tuple):
    """A point, a direction or an RGB colour: + - * /, dot, length. Colour * colour is per channel."""

    def __new__(cls, x, y, z):
        return tuple.__new__(cls, (x, y, z))

    def __add__(a, b):
        return Vec(a[0] + b[0], a[1] + b[1], a[2] + b[2])

    def __sub__(a, b):
        return Vec(a[0] - b[0], a[1] - b[1], a[2] - b[2])

    def __neg__(a):
        return Vec(-a[0], -a[1], -a[2])

    def __truediv__(a, s):
        return Vec(a[0] / s, a[1] / s, a[2] / s)

    def dot(a, b):
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]

    def length(a):
        return math.sqrt(a.dot(a))

    def normalized(a):
        return a / a.length()

    def __mul__(a, b):
        if isinstance(b, tuple):
            return Vec(a[0] * b[0], a[1] * b[1], a[2] * b[2])
        return Vec(a[0] * b, a[1] * b, a[2] * b)

    __rmul__ = __mul__


BLACK, WHITE, ORIGIN = Vec(0.0, 0.0, 0.0), Vec(1.0, 1.0, 1.0), Vec(0.0, 0.0, 0.0)
# outward: the surface's normal (flip_normals applied); normal: the same, turned to face the ray
Hit = namedtuple("Hit", "point direction outward normal uv")


def vec(array):  # a (3,) array of the scene model as a Vec
    return Vec(*np.asarray(array, float).tolist())


def apply(matrix, v, w):  # a 4x4 matrix on a point (w = 1) or a direction (w = 0; 3x3 too)
    rows = matrix.tolist()[:3]
    return Vec(*(r[0] * v[0] + r[1] * v[1] + r[2] * v[2] + (w * r[3] if w else 0.0) for r in rows))


def offset(p):  # a spawned ray starts EPS * max(1, |p|) along itself, clear of the surface it leaves
    return EPS * max(1.0, p.length())


# ---- The camera --------------------------------------------------------------------------------


def render(scene, overrides=None):
    """The image (H, W, 3) float64 linear RGB, row 0 on top, of a `Scene`, a scene file or a
    shipped scene's name ("stages/04_shadows"; its <default>s replaced by `overrides`). n x n rays a pixel at the centres of its n x n sub-cells:
    spp 4 is the brief's 2 x 2, at 1/4 and 3/4 of the pixel (its "cell width / 2" means / 4)."""
    scene = scene if isinstance(scene, Scene) else read_scene(scene, overrides)
    if scene.integrator.min_weight > 0:
        raise WhittedError(
            f'{scene.path}: <integrator type="whitted">: min_weight '
            f"{scene.integrator.min_weight:g} is not modelled by the readable tracer "
            "(its trace carries no branch weight); use whitted.reference"
        )
    camera, n = scene.camera, scene.camera.spp_side
    image = np.zeros((camera.height, camera.width, 3))
    for row in range(camera.height):
        for column in range(camera.width):
            total = BLACK
            for j in range(n):
                for i in range(n):
                    fx = (column + (i + 0.5) / n) / camera.width
                    fy = (row + (j + 0.5) / n) / camera.height
                    origin, direction, t_max = camera_ray(camera, fx, fy)
                    total = total + trace(scene, origin, direction, 1, t_max)
            image[row, column] = total / (n * n)
    return image


def camera_ray(camera, fx, fy):
    """Mitsuba's perspective camera through film point (fx, fy) in [0, 1]^2, (0, 0) = top left:
    (origin on the near plane, unit direction, t up to the far plane)."""
    half = math.tan(math.radians(camera.fov_x) / 2)  # image +x is camera -x (Mitsuba's look_at)
    local = Vec((1 - 2 * fx) * half, (1 - 2 * fy) * half * camera.height / camera.width, 1.0)
    local = local.normalized()
    direction = apply(camera.to_world, local, 0.0).normalized()
    near, far = camera.near_clip / local[2], camera.far_clip / local[2]
    return apply(camera.to_world, ORIGIN, 1.0) + direction * near, direction, far - near


# ---- The recursion -----------------------------------------------------------------------------


def trace(scene, origin, direction, depth=1, t_max=math.inf):
    """The colour seen along a ray: L = L_local + sum over child rays of weight * L(child).
    Camera rays have depth 1; children are traced while depth < max_depth."""
    t, shape = nearest_hit(scene, origin, direction, t_max)
    if shape is None:
        return vec(scene.integrator.background)
    hit = surface_at(shape, origin + direction * t, direction)
    colour, children = shade(scene, shape.bsdf, hit)
    if depth < scene.integrator.max_depth:
        for child, weight in children:
            if any(w > 0 for w in weight):  # a child of weight 0 adds nothing: not traced
                start = hit.point + child * offset(hit.point)
                colour = colour + weight * trace(scene, start, child.normalized(), depth + 1)
    return colour


def shade(scene, bsdf, hit):
    """The local colour at a hit and its child rays [(direction, weight)], by material."""
    d, n = hit.direction, hit.normal
    if isinstance(bsdf, Phong):  # Phong, and a mirror ray of strength `reflectivity`
        return local_phong(scene, bsdf, hit), [(reflect(d, n), vec(bsdf.reflectivity))]
    if isinstance(bsdf, Conductor):  # a perfect mirror (one-sided: none from behind)
        front = hit.outward.dot(d) < 0 or not bsdf.one_sided
        return BLACK, [(reflect(d, n), vec(bsdf.specular_reflectance) * float(front))]
    if isinstance(bsdf, Passthrough):  # (1 - T) of the nested surface; T goes straight on
        t = texture_colour(bsdf.transmittance, hit)
        local, children = shade(scene, bsdf.nested, hit)
        keep = WHITE - t
        return keep * local, [(direction, keep * w) for direction, w in children] + [(d, t)]
    ks, kt, cos_i = vec(bsdf.specular_reflectance), vec(bsdf.specular_transmittance), -d.dot(n)
    # Glass is black itself. The brief adds its refracted colour with weight 1; here Fresnel
    # splits the light: F mirrored, 1 - F refracted (as Mitsuba's dielectric does).
    if bsdf.thin:  # a thin sheet: R = 2F / (1 + F) for its two surfaces; the rest goes straight on
        f = fresnel(cos_i, bsdf.eta)
        r = 2 * f / (1 + f)
        return BLACK, [(reflect(d, n), ks * r), (d, kt * (1 - r))]
    eta = bsdf.eta if hit.outward.dot(d) < 0 else 1 / bsdf.eta  # entering : leaving the glass
    f, refracted = fresnel(cos_i, eta), refract(d, n, eta)
    children = [(reflect(d, n), ks * f)]
    return BLACK, children + ([(refracted, kt * (1 - f))] if refracted is not None else [])


# ---- The local term ----------------------------------------------------------------------------


def local_phong(scene, bsdf, hit):
    """ambient kd + sum over the lights of S E (kd max(0, n.l) + ks max(0, r.v)^exponent)."""
    kd, it = texture_colour(bsdf.kd, hit), scene.integrator
    colour = vec(it.ambient) * kd
    if bsdf.one_sided and hit.outward.dot(hit.direction) >= 0:
        return colour  # Mitsuba's diffuse is lit on its front side only
    for light in scene.lights:
        to_light = vec(light.position) - hit.point
        distance = to_light.length()
        if distance == 0:
            continue  # a light on the point has no direction
        l = to_light / distance
        cos = hit.normal.dot(l)
        if cos <= 0:
            continue  # the light is behind the surface: no diffuse, no highlight
        e = vec(light.intensity) / (distance**2 if it.falloff == "inverse_square" else 1.0)
        r = reflect(-l, hit.normal)  # = 2 (n.l) n - l
        specular = max(0.0, r.dot(-hit.direction)) ** bsdf.exponent
        s = shadow(scene, hit.point, l, distance) if it.shadows else WHITE
        colour = colour + s * e * (kd * cos + vec(bsdf.ks) * specular)
    return colour


def shadow(scene, point, l, distance):
    """S, how much of a light `distance` away along l reaches `point`. Hard ("opaque"): black if
    anything is in the way. Tinted: the product of what each surface in the way lets through."""
    s = WHITE
    origin = point + l * offset(point)
    remaining = distance - offset(point) - offset(point + l * distance)  # stop short of the light
    for layer in range(MAX_SHADOW_LAYERS + 1):
        if remaining <= 0:
            break
        t, shape = nearest_hit(scene, origin, l, remaining)
        if shape is None:
            break
        if scene.integrator.shadow_mode == "opaque" or layer == MAX_SHADOW_LAYERS:
            return BLACK
        hit = surface_at(shape, origin + l * t, l)
        s = s * lets_through(shape.bsdf, hit)
        if not any(channel > 0 for channel in s):
            return s
        origin, remaining = hit.point + l * offset(hit.point), remaining - t - offset(hit.point)
    return s


def lets_through(bsdf, hit):
    """One surface of a tinted shadow: a pass-through its transmittance; glass what its surfaces
    pass at normal incidence (1 - F0; thin: 1 - 2 F0 / (1 + F0)) times its transmittance; else 0."""
    if isinstance(bsdf, Passthrough):
        return texture_colour(bsdf.transmittance, hit)
    if isinstance(bsdf, Dielectric):
        f0 = ((bsdf.eta - 1) / (bsdf.eta + 1)) ** 2
        return vec(bsdf.specular_transmittance) * (1 - 2 * f0 / (1 + f0) if bsdf.thin else 1 - f0)
    return BLACK


def texture_colour(texture, hit):
    """textures.py's objects look up arrays of hits: here, an array of one."""
    one = SimpleNamespace(p=np.array([hit.point]), ns=np.array([hit.outward]), uv=np.array([hit.uv]))
    return vec(texture.eval(one)[0])


# ---- Optics ------------------------------------------------------------------------------------


def reflect(d, n):
    """The mirror direction: r = d - 2 (d.n) n."""
    return d - n * (2 * d.dot(n))


def refract(d, n, eta):
    """Snell's law (n faces the incoming ray, eta = n_t / n_i): t = d / eta + (cos_i / eta - cos_t) n,
    or None at total internal reflection."""
    cos_i = -d.dot(n)
    sin2_t = (1 - cos_i * cos_i) / (eta * eta)
    if sin2_t >= 1:
        return None
    return d / eta + n * (cos_i / eta - math.sqrt(1 - sin2_t))


def fresnel(cos_i, eta):
    """Unpolarised reflectance of a dielectric interface, eta = n_t / n_i (1 at total reflection)."""
    sin2_t = (1 - cos_i * cos_i) / (eta * eta)
    if eta == 1:
        return 0.0  # index-matched: no interface
    if sin2_t >= 1:
        return 1.0
    cos_t = math.sqrt(1 - sin2_t)
    rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
    rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
    return (rs * rs + rp * rp) / 2


# ---- Geometry ----------------------------------------------------------------------------------


def nearest_hit(scene, origin, direction, t_max=math.inf):
    """The first surface along the ray: (t, shape), or (t_max, None) if nothing is nearer."""
    nearest, which = t_max, None
    for shape in scene.shapes:
        if shape.kind == "sphere":
            t = intersect_sphere(vec(shape.center), shape.radius, origin, direction)
        elif shape.kind == "rectangle":
            t = intersect_rectangle(shape, origin, direction)
        else:
            t = intersect_cube(shape, origin, direction)
        if t is not None and t < nearest:
            nearest, which = t, shape
    return nearest, which


def intersect_sphere(center, radius, origin, direction):
    """Nearest t > 0 with |o + t d - center| = r, or None. With f = o - center and |d| = 1 this is
    the quadratic t^2 + 2 b t + c = 0, b = f.d, c = f.f - r^2: t = -b -+ sqrt(b^2 - c)."""
    f = origin - center
    b = f.dot(direction)
    c = f.dot(f) - radius * radius
    discriminant = b * b - c
    if discriminant < 0:
        return None  # the ray passes the sphere by
    # The numpy reference computes the same roots in a cancellation-free form: b^2 - c subtracts
    # two numbers of size |f|^2 (14400 for the camera and the big sphere) to keep one of size r^2,
    # so it takes r^2 - |f - b d|^2 instead; and -b + sqrt(...) cancels when the two are close, so
    # it takes q = -b - sign(b) sqrt(...) and the roots q and c / q. In float64 the textbook form
    # here is off by ~1e-12 in t: invisible, except for a ray that grazes the silhouette.
    root = math.sqrt(discriminant)
    for t in (-b - root, -b + root):  # near root first; from inside the sphere only the far is > 0
        if t > 0:
            return t
    return None


def intersect_plane(point, normal, origin, direction):
    """t > 0 where the ray meets the plane through `point` with `normal`: (point - o).n / d.n."""
    facing = direction.dot(normal)
    if facing == 0:
        return None  # the ray runs parallel to the plane
    t = (point - origin).dot(normal) / facing
    return t if t > 0 else None


def intersect_rectangle(shape, origin, direction):
    """In its own frame a rectangle is the square |x|, |y| <= 1 of the plane z = 0 (to_world places
    it). The ray moves into that frame (t is the same there: the direction is not renormalised)."""
    o, d = apply(shape.inverse, origin, 1.0), apply(shape.inverse, direction, 0.0)
    t = intersect_plane(ORIGIN, Vec(0.0, 0.0, 1.0), o, d)
    if t is None:
        return None
    return t if abs(o[0] + t * d[0]) <= 1 and abs(o[1] + t * d[1]) <= 1 else None


def intersect_cube(shape, origin, direction):
    """The brief's cube of six planes: [-1, 1]^3 in its own frame, each face a plane x, y or z = +-1;
    the nearest face hit that falls inside that face's square."""
    o, d = apply(shape.inverse, origin, 1.0), apply(shape.inverse, direction, 0.0)
    nearest = None
    for axis, side in ((0, -1.0), (0, 1.0), (1, -1.0), (1, 1.0), (2, -1.0), (2, 1.0)):
        normal = Vec(*(side if k == axis else 0.0 for k in range(3)))
        t = intersect_plane(normal, normal, o, d)  # the face's plane passes through its normal's tip
        if t is not None and (nearest is None or t < nearest):
            q = o + d * t
            if all(abs(q[k]) <= 1 for k in range(3) if k != axis):
                nearest = t
    return nearest


def surface_at(shape, point, direction):
    """The Hit at `point`: its normals, and Mitsuba's uv (for a bitmap at the shape's uv)."""
    local = apply(shape.inverse, point, 1.0)
    if shape.kind == "sphere":  # uv = (phi / 2 pi, theta / pi) in the sphere's own frame
        outward = (point - vec(shape.center)) / shape.radius
        phi = math.atan2(local[1], local[0]) % (2 * math.pi)
        theta = math.acos(max(-1.0, min(1.0, local[2] / local.length())))
        uv = (phi / (2 * math.pi), theta / math.pi)
    else:  # rectangle: its +z side; cube: the face whose coordinate is +-1 (the largest)
        axis = 2 if shape.kind == "rectangle" else max(range(3), key=lambda k: abs(local[k]))
        side = 1.0 if shape.kind == "rectangle" else math.copysign(1.0, local[axis])
        face = Vec(*(side if k == axis else 0.0 for k in range(3)))
        outward = apply(shape.normal_matrix, face, 0.0).normalized()  # normals: inverse transpose
        uv = ((local[0] + 1) / 2, (local[1] + 1) / 2) if shape.kind == "rectangle" else (math.nan,) * 2
    outward = -outward if shape.flip_normals else outward
    return Hit(point, direction, outward, outward if outward.dot(direction) < 0 else -outward, uv)
