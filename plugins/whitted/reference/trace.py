"""The Whitted tracer of the reference: float64 numpy, one wavefront of rays at a time.

Recursion ``L(ray) = L_local + sum_children w_child * L(child)`` is unrolled by linearity: every ray
carries its throughput (the product of the child weights above it) and its pixel, adds
``throughput * L_local`` to that pixel, and hands on children with ``throughput * w_child``. Rays are
processed in batches (all of one batch share a depth); a batch's children form the next batch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..raykinds import RAY_KINDS
from .model import Conductor, Dielectric, Passthrough, Phong, Scene

BATCH = 1 << 18  # rays per batch: bounds memory at a few hundred MB
MAX_SHADOW_LAYERS = 16  # a tinted shadow ray passes through at most this many surfaces
# Spawned rays start a little way along their own direction, so they do not hit the surface they
# leave again. In float64 a hit point is off its surface by ~1e-16 * |p| (times a small condition
# factor), so 1e-7 relative to the size of p is far above that noise and far below any scene detail.
EPS = 1e-7


def offset(p):
    return EPS * np.maximum(1.0, np.linalg.norm(p, axis=-1))


def dot(a, b):
    return np.einsum("ij,ij->i", a, b)


def normalize(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def affine(m, x, w):  # rows of x as points (w = 1) or vectors (w = 0) through the 4x4 matrix m
    return x @ m[:3, :3].T + w * m[:3, 3]


@dataclass
class Hit:
    p: np.ndarray  # (k, 3) position
    d: np.ndarray  # (k, 3) unit ray direction
    ns: np.ndarray  # (k, 3) outward unit shading normal (flip_normals applied)
    n: np.ndarray  # (k, 3) shading normal facing the viewer: dot(n, d) <= 0
    uv: np.ndarray  # (k, 2) the shape's own uv (rectangle, sphere; NaN for cubes)

    def take(self, m):
        return Hit(self.p[m], self.d[m], self.ns[m], self.n[m], self.uv[m])


# ---- Geometry ----------------------------------------------------------------------------------


def intersect_shape(shape, o, d):
    """Ray parameter t of the nearest hit with t > 0 (inf where none)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        if shape.kind == "sphere":  # |o + t d - c|^2 = r^2 with |d| = 1, in a cancellation-free form
            f = o - shape.center
            b = dot(f, d)
            disc = shape.radius**2 - np.sum((f - b[:, None] * d) ** 2, axis=1)
            q = -b - np.copysign(np.sqrt(disc), b)
            t0, t1 = (np.sum(f * f, axis=1) - shape.radius**2) / q, q
            near, far = np.minimum(t0, t1), np.maximum(t0, t1)
            t = np.where(near > 0, near, far)
            return np.where((disc >= 0) & (t > 0), t, np.inf)
        # rectangle and cube: in local space (t is the same there, the direction is not normalised)
        lo, ld = affine(shape.inverse, o, 1.0), affine(shape.inverse, d, 0.0)
        if shape.kind == "rectangle":  # z = 0, |x|, |y| <= 1
            t = -lo[:, 2] / ld[:, 2]
            x, y = lo[:, 0] + t * ld[:, 0], lo[:, 1] + t * ld[:, 1]
            return np.where((t > 0) & (np.abs(x) <= 1) & (np.abs(y) <= 1), t, np.inf)
        # cube [-1, 1]^3: slabs (fmin/fmax skip the NaN of 0/0 for rays inside a face's plane)
        ta, tb = (-1 - lo) / ld, (1 - lo) / ld
        t_in = np.fmax.reduce(np.fmin(ta, tb), axis=1)
        t_out = np.fmin.reduce(np.fmax(ta, tb), axis=1)
        t = np.where(t_in > 0, t_in, t_out)
        return np.where((t_in <= t_out) & (t > 0), t, np.inf)


def intersect(scene: Scene, o, d, t_max):
    """Nearest hit with 0 < t < t_max: (t, index of the shape, -1 for a miss)."""
    best = np.broadcast_to(np.asarray(t_max, float), len(o)).copy()
    which = np.full(len(o), -1)
    for i, shape in enumerate(scene.shapes):
        t = intersect_shape(shape, o, d)
        closer = t < best
        best[closer], which[closer] = t[closer], i
    return best, which


def surface(scene: Scene, p, which):
    """Outward shading normal and uv at hit points p of shapes `which`."""
    ns, uv = np.zeros_like(p), np.full((len(p), 2), np.nan)
    for i, shape in enumerate(scene.shapes):
        m = which == i
        if not m.any():
            continue
        local = affine(shape.inverse, p[m], 1.0)
        if shape.kind == "sphere":  # Mitsuba: u = phi / 2pi, v = theta / pi in the sphere's frame
            ns[m] = (p[m] - shape.center) / shape.radius
            phi = np.mod(np.arctan2(local[:, 1], local[:, 0]), 2 * np.pi)
            theta = np.arccos(np.clip(local[:, 2] / np.linalg.norm(local, axis=1), -1, 1))
            uv[m] = np.stack([phi / (2 * np.pi), theta / np.pi], axis=1)
            continue
        if shape.kind == "rectangle":  # Mitsuba: uv = ((x + 1) / 2, (y + 1) / 2)
            face = np.tile([0.0, 0.0, 1.0], (len(local), 1))
            uv[m] = (local[:, :2] + 1) / 2
        else:  # cube: the face whose coordinate is +-1
            axis = np.argmax(np.abs(local), axis=1)
            face = np.zeros_like(local)
            face[np.arange(len(local)), axis] = np.sign(local[np.arange(len(local)), axis])
        ns[m] = normalize(face @ shape.normal_matrix.T)
    flip = np.array([s.flip_normals for s in scene.shapes] + [False])[which]
    ns[flip] *= -1
    return ns, uv


def hit_at(scene, o, d, t, which):
    p = o + t[:, None] * d
    ns, uv = surface(scene, p, which)
    n = np.where((dot(ns, d) < 0)[:, None], ns, -ns)
    return Hit(p, d, ns, n, uv)


# ---- Optics ------------------------------------------------------------------------------------


def fresnel(cos_i, eta):
    """Unpolarised dielectric reflectance for relative index eta = n_t / n_i; also cos_t (0 at TIR)."""
    sin2_t = (1 - cos_i**2) / eta**2
    tir = sin2_t >= 1
    cos_t = np.sqrt(np.maximum(0.0, 1 - sin2_t))
    with np.errstate(divide="ignore", invalid="ignore"):  # 0 / 0 only at grazing TIR, replaced below
        rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
        rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
    reflectance = np.where(tir, 1.0, (rs**2 + rp**2) / 2)
    # Index-matched (eta = 1): no interface, F = 0 exactly; the rounding of cos_t would leave
    # F ~ 1e-33 > 0 and a mirror branch traced for nothing.
    return np.where(eta == 1, 0.0, reflectance), cos_t


def mirror(d, n):
    return d - 2 * dot(d, n)[:, None] * n


def shadow_factor(bsdf, hit):
    """How much light one surface of a tinted shadow ray lets through."""
    if isinstance(bsdf, Passthrough):
        return bsdf.transmittance.eval(hit)
    if isinstance(bsdf, Dielectric):
        f0 = ((bsdf.eta - 1) / (bsdf.eta + 1)) ** 2
        through = 1 - 2 * f0 / (1 + f0) if bsdf.thin else 1 - f0
        return np.broadcast_to(bsdf.specular_transmittance * through, (len(hit.p), 3))
    return np.zeros((len(hit.p), 3))


class Tracer:
    """Renders one scene; `rays` counts the rays of each kind it traces."""

    def __init__(self, scene: Scene):
        self.scene, self.integrator = scene, scene.integrator
        self.rays = dict.fromkeys(RAY_KINDS, 0)
        self.bsdfs = list({id(s.bsdf): s.bsdf for s in scene.shapes}.values())
        self.bsdf_of_shape = np.array([self.bsdfs.index(s.bsdf) for s in scene.shapes] + [-1])

    # -- shadows --
    def transmittance(self, p, l, dist):
        """S for segments from p towards a light at distance dist along unit l."""
        s = np.ones((len(p), 3))
        alive = np.arange(len(p))
        o, remaining = p + offset(p)[:, None] * l, dist - offset(p) - offset(p + dist[:, None] * l)
        for layer in range(MAX_SHADOW_LAYERS + 1):
            keep = remaining > 0
            alive, o, remaining = alive[keep], o[keep], remaining[keep]
            if len(alive) == 0:
                break
            self.rays["shadow"] += len(alive)
            t, which = intersect(self.scene, o, l[alive], remaining)
            blocked = which >= 0
            alive, o, t, which, remaining = (x[blocked] for x in (alive, o, t, which, remaining))
            if self.integrator.shadow_mode == "opaque" or layer == MAX_SHADOW_LAYERS:
                s[alive] = 0
                break
            hit = hit_at(self.scene, o, l[alive], t, which)
            for b, bsdf in enumerate(self.bsdfs):
                m = self.bsdf_of_shape[which] == b
                s[alive[m]] *= shadow_factor(bsdf, hit.take(m))
            through = np.any(s[alive] > 0, axis=1)  # an opaque layer ends the walk
            alive, o = alive[through], hit.p[through] + offset(hit.p[through])[:, None] * l[alive[through]]
            remaining = remaining[through] - t[through] - offset(hit.p[through])
        return s

    # -- local shading --
    def phong(self, bsdf: Phong, hit: Hit):
        """ambient kd + sum_j S_j E_j (kd max(0, n.l) + ks max(0, r.v)^exponent [n.l > 0])."""
        kd = bsdf.kd.eval(hit)
        radiance = self.integrator.ambient * kd
        # A one-sided surface (Mitsuba's diffuse) is lit only where the ray meets its front.
        front = dot(hit.ns, hit.d) < 0 if bsdf.one_sided else np.ones(len(hit.p), dtype=bool)
        for light in self.scene.lights:
            to_light = light.position - hit.p
            dist = np.linalg.norm(to_light, axis=1)
            # A light exactly on the point (dist 0) has no direction: it does not light it.
            l = to_light / np.where(dist > 0, dist, 1.0)[:, None]
            cos = dot(hit.n, l)
            lit = (cos > 0) & (dist > 0) & front
            if not lit.any():
                continue
            e = light.intensity / (dist[lit, None] ** 2 if self.integrator.falloff == "inverse_square" else 1.0)
            r = 2 * cos[lit, None] * hit.n[lit] - l[lit]
            spec = np.maximum(0.0, dot(r, -hit.d[lit])) ** bsdf.exponent
            s = self.transmittance(hit.p[lit], l[lit], dist[lit]) if self.integrator.shadows else 1.0
            radiance[lit] += s * e * (kd[lit] * cos[lit, None] + bsdf.ks * spec[:, None])
        return radiance

    def shade(self, bsdf, hit: Hit):
        """L_local (k, 3) and the children [(kind, direction, weight (k, 3))] at the hits."""
        k, d, n = len(hit.p), hit.d, hit.n
        if isinstance(bsdf, Phong):
            return self.phong(bsdf, hit), [("reflected", mirror(d, n), np.broadcast_to(bsdf.reflectivity, (k, 3)))]
        if isinstance(bsdf, Conductor):  # one-sided (Mitsuba's): no reflection from its back
            front = dot(hit.ns, d) < 0 if bsdf.one_sided else np.ones(k, dtype=bool)
            return np.zeros((k, 3)), [("reflected", mirror(d, n), front[:, None] * bsdf.specular_reflectance)]
        if isinstance(bsdf, Passthrough):
            t = bsdf.transmittance.eval(hit)
            local, children = self.shade(bsdf.nested, hit)
            return (1 - t) * local, [(kind, dirs, (1 - t) * w) for kind, dirs, w in children] + [("passthrough", d, t)]
        cos_i = -dot(d, n)
        if bsdf.thin:  # a thin sheet: the same Fresnel from either side; light goes straight on
            f, _ = fresnel(cos_i, bsdf.eta)
            reflect = 2 * f / (1 + f)
            refract_dir, transmit = d, 1 - reflect
        else:
            eta = np.where(dot(hit.ns, d) < 0, bsdf.eta, 1 / bsdf.eta)  # entering : leaving
            reflect, cos_t = fresnel(cos_i, eta)
            refract_dir = d / eta[:, None] + (cos_i / eta - cos_t)[:, None] * n  # Snell (0 weight at TIR)
            transmit = 1 - reflect
        return np.zeros((k, 3)), [
            ("reflected", mirror(d, n), reflect[:, None] * bsdf.specular_reflectance),
            ("refracted", refract_dir, transmit[:, None] * bsdf.specular_transmittance),
        ]

    # -- the wavefront --
    def camera_batch(self, start, stop):
        """Rays of samples start..stop-1 (sample = (pixel, sub-cell); pixels row by row, top first)."""
        cam = self.scene.camera
        n, s = cam.spp_side, np.arange(start, stop)
        pixel, sub = s // (n * n), s % (n * n)
        fx = (pixel % cam.width + (sub % n + 0.5) / n) / cam.width  # film position in [0, 1]^2
        fy = (pixel // cam.width + (sub // n + 0.5) / n) / cam.height
        # Mitsuba's perspective: film x = 0 (left) is camera +x, film y = 0 (top) is camera +y
        half = math.tan(math.radians(cam.fov_x) / 2)
        local = np.stack([(1 - 2 * fx) * half, (1 - 2 * fy) * half * cam.height / cam.width, np.ones_like(fx)], axis=1)
        local = normalize(local)
        d = normalize(affine(cam.to_world, local, 0.0))
        near, far = cam.near_clip / local[:, 2], cam.far_clip / local[:, 2]
        o = cam.to_world[:3, 3] + near[:, None] * d  # rays start on the near plane, end on the far one
        self.rays["camera"] += len(s)
        return o, d, np.ones((len(s), 3)), pixel, 1, far - near

    def step(self, image, o, d, weight, pixel, depth, t_max):
        """Trace one batch: add its radiance to `image`; return its children as one batch (or None)."""
        t, which = intersect(self.scene, o, d, t_max)
        miss = which < 0
        np.add.at(image, pixel[miss], weight[miss] * self.integrator.background)
        hit_rows = np.flatnonzero(~miss)
        hit = hit_at(self.scene, o[hit_rows], d[hit_rows], t[hit_rows], which[hit_rows])
        children = []
        for b, bsdf in enumerate(self.bsdfs):
            m = self.bsdf_of_shape[which[hit_rows]] == b
            if not m.any():
                continue
            rows = hit_rows[m]
            sub = hit.take(m)
            local, kids = self.shade(bsdf, sub)
            np.add.at(image, pixel[rows], weight[rows] * local)
            if depth >= self.integrator.max_depth:
                continue
            for kind, dirs, w in kids:  # min_weight bounds the branch's whole weight (adc_bailout)
                go = np.any(weight[rows] * w > self.integrator.min_weight, axis=1)
                self.rays[kind] += int(go.sum())
                p = sub.p[go]
                children.append(
                    (p + offset(p)[:, None] * dirs[go], normalize(dirs[go]), weight[rows[go]] * w[go], pixel[rows[go]])
                )
        if not children:
            return None
        o, d, w, px = (np.concatenate(x) for x in zip(*children))
        return o, d, w, px, depth + 1, np.inf

    def render(self):
        cam = self.scene.camera
        image = np.zeros((cam.width * cam.height, 3))
        total = cam.width * cam.height * cam.spp_side**2
        for start in range(0, total, BATCH):
            pending = [self.camera_batch(start, min(total, start + BATCH))]
            while pending:
                o, d, w, px, depth, t_max = pending.pop()
                if len(o) == 0:
                    continue
                for i in range(0, len(o), BATCH):  # children may outnumber their parents
                    cut = slice(i, i + BATCH)
                    t_cut = t_max[cut] if np.ndim(t_max) else t_max
                    child = self.step(image, o[cut], d[cut], w[cut], px[cut], depth, t_cut)
                    if child is not None:
                        pending.append(child)
        return image.reshape(cam.height, cam.width, 3) / cam.spp_side**2
