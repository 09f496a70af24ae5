"""Path geometry: the hand position p(s) and its derivatives along a line or a circular arc, 0 <= s <= 1."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import InputError
from ...kinematics._input import point_array


@dataclass(frozen=True, eq=False)
class LinePath:
    """``p(s) = start + s (end - start)``, 0 <= s <= 1."""

    start: np.ndarray
    end: np.ndarray

    def __call__(self, s):
        d = self.end - self.start
        s = s[:, None]
        return self.start + s * d, np.broadcast_to(d, s.shape[:1] + (3,)), np.zeros(s.shape[:1] + (3,))

    @property
    def length(self) -> float:
        return float(np.linalg.norm(self.end - self.start))


@dataclass(frozen=True, eq=False)
class ArcPath:
    """``p(s) = center + radius (cos phi e1 + sin phi e2)``, ``phi = start_angle + sweep s``.

    ``e1, e2`` span the plane normal to ``normal`` with ``e1 x e2 = normal`` (so positive sweep
    turns counterclockwise seen from the tip of ``normal``).
    """

    center: np.ndarray
    radius: float
    e1: np.ndarray
    e2: np.ndarray
    start_angle: float
    sweep: float

    @property
    def normal(self) -> np.ndarray:
        return np.cross(self.e1, self.e2)

    def __call__(self, s):
        phi = (self.start_angle + self.sweep * s)[:, None]
        c, sn = np.cos(phi), np.sin(phi)
        r, S = self.radius, self.sweep
        p = self.center + r * (c * self.e1 + sn * self.e2)
        dp = r * S * (-sn * self.e1 + c * self.e2)
        ddp = -r * S**2 * (c * self.e1 + sn * self.e2)
        return p, dp, ddp

    @property
    def length(self) -> float:
        return abs(self.radius * self.sweep)


def plane_basis(normal) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit normal and an in-plane basis (e1, e2): e1 is the world x axis projected onto the
    plane (the world y axis when the normal is along x), e2 = normal x e1."""
    nrm = point_array(normal, "normal").reshape(3)
    big = np.max(np.abs(nrm))
    if big == 0:
        raise InputError("normal must be a non-zero vector, got (0, 0, 0)")
    nrm = nrm / big  # first to the largest component: |(1e308, 0, 1)| overflows, |(1, 0, 1e-308)| does not
    nrm = nrm / np.linalg.norm(nrm)
    ref = np.array([1.0, 0.0, 0.0]) if abs(nrm[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = ref - ref.dot(nrm) * nrm
    e1 /= np.linalg.norm(e1)
    return nrm, e1, np.cross(nrm, e1)


def circle_through(p0, p1, p2) -> ArcPath:
    """The arc from p0 through p1 to p2 (each (3,)), m; ValueError if they are collinear."""
    a, b, c = (point_array(x, name).reshape(3) for x, name in ((p0, "p0"), (p1, "p1"), (p2, "p2")))
    u, v = b - a, c - a
    w = np.cross(u, v)
    ww = w.dot(w)
    if ww <= 1e-24 * max(u.dot(u) * v.dot(v), 1e-300):
        raise InputError("the three points are collinear (or coincide): no circle passes through them")
    center = a + (np.cross(w, u) * v.dot(v) + np.cross(v, w) * u.dot(u)) / (2 * ww)
    nrm = w / np.sqrt(ww)
    e1 = a - center
    r = float(np.linalg.norm(e1))
    e1 /= r
    e2 = np.cross(nrm, e1)
    d = c - center
    sweep = math.atan2(d.dot(e2), d.dot(e1)) % (2 * math.pi)
    return ArcPath(center, r, e1, e2, 0.0, sweep)
