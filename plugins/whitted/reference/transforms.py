"""The 4x4 float64 matrices of a Mitsuba scene's transforms, for the reference's reader.

Composed in Mitsuba's order by the reader: each element of a <transform> is applied after the
ones before it, M = T_new @ M.
"""

from __future__ import annotations

import math

import numpy as np


def translate(v):
    m = np.eye(4)
    m[:3, 3] = v
    return m


def scale(v):
    return np.diag([*np.broadcast_to(np.asarray(v, float), 3), 1.0])


def rotate(axis, degrees):
    """Right-handed rotation about a unit axis (Rodrigues)."""
    x, y, z = axis
    s, c = math.sin(math.radians(degrees)), math.cos(math.radians(degrees))
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    m = np.eye(4)
    m[:3, :3] = c * np.eye(3) + s * k + (1 - c) * np.outer(axis, axis)
    return m


def coordinate_system(direction):
    """The first tangent of Mitsuba's orthonormal basis around ``direction`` (Duff et al. 2017,
    "Building an orthonormal basis, revisited"): the up vector it gives a lookat without one."""
    n = direction / np.linalg.norm(direction)
    sign = math.copysign(1.0, n[2])
    a = -1.0 / (sign + n[2])
    b = n[0] * n[1] * a
    return np.array([1.0 + sign * n[0] * n[0] * a, sign * b, -sign * n[0]])


def look_at(origin, target, up):
    """Mitsuba's look_at: columns (left, up', dir, origin), so camera +x points to the image's left."""
    direction = (target - origin) / np.linalg.norm(target - origin)
    left = np.cross(up, direction)
    left /= np.linalg.norm(left)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = left, np.cross(direction, left), direction, origin
    return m
