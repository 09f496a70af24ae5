"""Constant-folding arithmetic on scalars and batch arrays, for the unrolled recursions.

A quantity is either a Python ``float`` (a constant of the robot, known before the batch is seen:
link lengths, masses, ``cos(alpha)``, a zero velocity) or an ndarray of shape (B,) (one value per
state in the chunk). These helpers skip multiplications by 0 and 1 and additions of 0, so the
recursion written once for a general arm costs, for a given arm, only the operations its DH table
and inertias actually need (the report's arm, with alpha = pi/2 and diagonal inertias, needs far
fewer than a random one). Vectors are :class:`Vec` of such quantities.
"""

from __future__ import annotations

from ..model.chain import snap  # noqa: F401  (re-exported: constants are snapped the same way)

_F = float


def add(a, b):
    if type(a) is _F:
        if a == 0.0:
            return b
        if type(b) is _F:
            return a + b
    elif type(b) is _F and b == 0.0:
        return a
    return a + b


def sub(a, b):
    if type(b) is _F:
        if b == 0.0:
            return a
        if type(a) is _F:
            return a - b
    elif type(a) is _F and a == 0.0:
        return -b
    return a - b


def mul(a, b):
    if type(a) is _F:
        if a == 0.0:
            return 0.0
        if a == 1.0:
            return b
        if a == -1.0:
            return b if type(b) is _F and b == 0.0 else -b
        if type(b) is _F:
            return a * b
    if type(b) is _F:
        if b == 0.0:
            return 0.0
        if b == 1.0:
            return a
        if b == -1.0:
            return -a
    return a * b


def neg(a):
    if type(a) is _F:
        return -a if a != 0.0 else 0.0
    return -a


class Vec:
    """A 3-vector whose components are such quantities, with the usual operators:
    ``u + v``, ``u - v``, ``-u``, ``s * u`` (s a quantity), ``u.cross(v)``, ``u.dot(v)``.

    Each operator folds constants like the scalar helpers above, so the recursions read as the
    equations (``F = m * acc + wd.cross(h) + w.cross(w.cross(h))``) and still skip every term
    that is zero for the arm at hand.
    """

    __slots__ = ("x", "y", "z")
    __array_ufunc__ = None  # ndarray * Vec defers to Vec.__rmul__

    def __init__(self, x, y, z):
        self.x, self.y, self.z = x, y, z

    def __add__(self, v):
        return Vec(add(self.x, v.x), add(self.y, v.y), add(self.z, v.z))

    def __sub__(self, v):
        return Vec(sub(self.x, v.x), sub(self.y, v.y), sub(self.z, v.z))

    def __neg__(self):
        return Vec(neg(self.x), neg(self.y), neg(self.z))

    def __rmul__(self, s):
        return Vec(mul(s, self.x), mul(s, self.y), mul(s, self.z))

    __mul__ = __rmul__

    def cross(self, v):
        return Vec(sub(mul(self.y, v.z), mul(self.z, v.y)),
                   sub(mul(self.z, v.x), mul(self.x, v.z)),
                   sub(mul(self.x, v.y), mul(self.y, v.x)))

    def plus_z(self, s):
        """``u + e_z(s)``: s added to the z component."""
        return Vec(self.x, self.y, add(self.z, s))

    def cross_z(self, s):
        """``u.cross(e_z(s))`` (u x s z, z the joint axis), with two products instead of six."""
        return Vec(mul(s, self.y), neg(mul(s, self.x)), 0.0)

    def dot(self, v):
        return add(add(mul(self.x, v.x), mul(self.y, v.y)), mul(self.z, v.z))

    def __iter__(self):
        return iter((self.x, self.y, self.z))


ZERO = Vec(0.0, 0.0, 0.0)


def e_z(s) -> Vec:
    """``s`` times the unit z vector (a joint's axis in its own frame)."""
    return Vec(0.0, 0.0, s)


class Mat3:
    """A constant 3x3 matrix of floats (an inertia tensor); ``M @ v`` folds like :class:`Vec`."""

    __slots__ = ("rows",)

    def __init__(self, rows):
        self.rows = tuple(tuple(float(x) for x in row) for row in rows)

    def __matmul__(self, v):
        (a, b, c), (d, e, f), (g, h, k) = self.rows
        return Vec(add(add(mul(a, v.x), mul(b, v.y)), mul(c, v.z)),
                   add(add(mul(d, v.x), mul(e, v.y)), mul(f, v.z)),
                   add(add(mul(g, v.x), mul(h, v.y)), mul(k, v.z)))


def rot_to_child(ca, sa, ct, st, v) -> Vec:
    """``Rz(theta)^T Rx(alpha)^T v``: a vector in joint frame i - 1 expressed in joint frame i
    (``ca, sa`` = cos, sin alpha; ``ct, st`` = cos, sin theta)."""
    y = add(mul(ca, v.y), mul(sa, v.z))  # Rx(alpha)^T
    z = sub(mul(ca, v.z), mul(sa, v.y))
    return Vec(add(mul(ct, v.x), mul(st, y)), sub(mul(ct, y), mul(st, v.x)), z)  # Rz(theta)^T


def rot_to_parent(ca, sa, ct, st, v) -> Vec:
    """``Rx(alpha) Rz(theta) v``: the inverse of :func:`rot_to_child`."""
    x = sub(mul(ct, v.x), mul(st, v.y))  # Rz(theta)
    y = add(mul(st, v.x), mul(ct, v.y))
    return Vec(x, sub(mul(ca, y), mul(sa, v.z)), add(mul(sa, y), mul(ca, v.z)))  # Rx(alpha)
