"""Constant-folding arithmetic on scalars and batch arrays, for the unrolled recursions.

A quantity is either a Python ``float`` (a constant of the robot, known before the batch is seen:
link lengths, masses, ``cos(alpha)``, a zero velocity) or an ndarray of shape (B,) (one value per
state in the chunk). These helpers skip multiplications by 0 and 1 and additions of 0, so the
recursion written once for a general arm costs, for a given arm, only the operations its DH table
and inertias actually need (the report's arm, with alpha = pi/2 and diagonal inertias, needs far
fewer than a random one). Vectors are 3-tuples of such quantities.
"""

from __future__ import annotations

import math

_F = float


def snap(x: float) -> float:
    """A float with rounding noise around 0, 1 and -1 removed (cos(pi/2) -> 0.0)."""
    x = float(x)
    if abs(x) < 1e-15:
        return 0.0
    if abs(abs(x) - 1.0) < 1e-15:
        return math.copysign(1.0, x)
    return x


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


def is_zero(v) -> bool:
    return all(type(x) is _F and x == 0.0 for x in v)


def vadd(u, v):
    return (add(u[0], v[0]), add(u[1], v[1]), add(u[2], v[2]))


def vsub(u, v):
    return (sub(u[0], v[0]), sub(u[1], v[1]), sub(u[2], v[2]))


def vscale(s, v):
    return (mul(s, v[0]), mul(s, v[1]), mul(s, v[2]))


def dot(u, v):
    return add(add(mul(u[0], v[0]), mul(u[1], v[1])), mul(u[2], v[2]))


def cross(u, v):
    return (sub(mul(u[1], v[2]), mul(u[2], v[1])),
            sub(mul(u[2], v[0]), mul(u[0], v[2])),
            sub(mul(u[0], v[1]), mul(u[1], v[0])))


def matvec(M, v):
    """M (3x3 nested floats) times v."""
    return tuple(add(add(mul(M[r][0], v[0]), mul(M[r][1], v[1])), mul(M[r][2], v[2])) for r in range(3))


def rotx(c, s, v):
    """Rx(alpha) v with c = cos(alpha), s = sin(alpha)."""
    return (v[0], sub(mul(c, v[1]), mul(s, v[2])), add(mul(s, v[1]), mul(c, v[2])))


def rotx_t(c, s, v):
    """Rx(alpha)^T v."""
    return (v[0], add(mul(c, v[1]), mul(s, v[2])), sub(mul(c, v[2]), mul(s, v[1])))


def rotz(c, s, v):
    """Rz(theta) v."""
    return (sub(mul(c, v[0]), mul(s, v[1])), add(mul(s, v[0]), mul(c, v[1])), v[2])


def rotz_t(c, s, v):
    """Rz(theta)^T v."""
    return (add(mul(c, v[0]), mul(s, v[1])), sub(mul(c, v[1]), mul(s, v[0])), v[2])
