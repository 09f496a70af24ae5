"""The modified-DH table of an arm given by its joint axes: common normals, base and tool.

A serial arm is fixed by its joint axes at q = 0 (a line and a signed direction each: positive q
turns right-handed about, or slides along, the direction), the pose of its tool and where its base
is. :func:`mdh_from_axes` finds modified (Craig) DH frames for those axes:

- frame i has z along axis i, with the sign given (the URDF reader gives each joint's axis turned
  to its mostly positive side, and a joint whose file axis is the opposite of that z turns the other
  way: ``direction = -1``, so q_i stays the joint's own positive motion);
- for i < n, x_i lies on the common normal of axes i and i + 1 and the origin of frame i where that
  normal meets axis i; for parallel axes the normal is the one through the point where x_{i-1}
  meets axis i (so d_i = 0); coincident axes keep x_i = x_{i-1};
- the sign of x_i is free (a_i or alpha_i changes sign with it): x_i points the way of x_{i-1}, so
  each offset is within +-pi/2 and tables such as Franka's come out as published; when x_{i-1} is
  square to the normal, x_i points from axis i to axis i + 1 (a_i > 0), or along z_i x z_{i+1}
  for intersecting axes;
- frame 0 is the world frame itself when its x axis meets axis 1 at a right angle (then alpha_0 and
  a_0 take up the difference); otherwise frame 0 has z on axis 1, its origin at the point of axis 1
  nearest the world origin, x along the world x projected (y when x is along the axis), and the
  base transform holds it;
- frame n has its origin at the point of axis n nearest the tool origin and x along the tool's x
  projected on the plane across the axis (x_{n-1} when the tool's x is along the axis); the tool
  transform holds the rest.

The frames are then rebuilt from the table, so the table, base and tool are exactly consistent;
``residual`` says how far the rebuilt axes lie from the given ones: about 1e-16 m, except where
axes within 1e-5 rad of parallel are taken as parallel (listed in ``rounded`` from 1e-8 rad up), and
where DH lengths below 1e-6 of the arm's size (1 micrometre for an arm of 1 m) are taken as 0 (listed in
``short``: a file whose numbers are written to 6 digits leaves lengths of 1e-7 m where axes meet, and no arm
has such a length). Axes a little further from parallel have a common normal far away, and DH lengths to
match; ``far`` lists them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..transforms import dh_matrix, invert, matrix_to_rpy, xyz_rpy_to_matrix

# Axes at a small angle eps have their common normal about offset / eps away: the DH lengths that
# cancel to reach it lose about 1e-16 / eps (m) to rounding, and the link inertias about those far
# origins lose more. Below PARALLEL such axes are taken as parallel silently (moving the next axis by
# eps, rad, m per m); below ROUNDED too, but reported in ``rounded`` (a file whose angles are written
# to 4 or 5 digits, 1.5708 for pi/2, leans axes by 4e-6 rad); beyond, the normal is used and reported in
# ``far`` when it lies more than FAR arm sizes away.
PARALLEL = 1e-8
ROUNDED = 1e-5
FAR = 100.0
MEET = 1e-12      # distances below this (relative to the arm's size): lines meet
_SNAP = 1e-12     # lengths (relative) and angles this close to 0 (or to a multiple of pi/2) are snapped
SHORT = 1e-6      # DH lengths (relative) below this, and above _SNAP, are taken as 0 and reported


@dataclass(frozen=True, eq=False)
class MDHFit:
    """A modified-DH description found by :func:`mdh_from_axes`.

    Attributes
    ----------
    rows : ndarray (n, 4)
        ``(alpha_{i-1}, a_{i-1}, theta_i, d_i)`` at q = 0 (rad, m): theta_i is the revolute joint's
        offset or the prismatic joint's fixed angle, d_i the prismatic joint's position at q = 0.
    base : ndarray (4, 4)
        Pose of DH frame 0 in the world.
    tool : ndarray (4, 4)
        Pose of the tool in DH frame n.
    frames : ndarray (n + 1, 4, 4)
        DH frames 0..n in the world at q = 0 (rebuilt from ``base`` and ``rows``).
    residual : float
        Largest distance (m, or rad for directions) between a rebuilt axis and the given one.
    rounded : tuple of (int, float)
        ``(i, angle)`` for axes i and i + 1 (1-based) between PARALLEL and ROUNDED rad from parallel,
        taken as parallel (the rebuilt axis i + 1 then leans from the given one by that angle).
    short : tuple of (str, float)
        ``(name, length)`` for DH lengths (``"a_3"``, ``"d_5"``, MDH names) between 1e-12 and SHORT of the
        arm's size, taken as 0 (the rebuilt axes then move from the given ones by that length).
    far : tuple of (int, float, float)
        ``(i, angle, distance)`` for axes i and i + 1 nearly parallel but beyond ROUNDED, whose common
        normal lies ``distance`` m from axis i's given point (the table is exact and has DH lengths
        of that size).
    """

    rows: np.ndarray
    base: np.ndarray
    tool: np.ndarray
    frames: np.ndarray
    residual: float
    rounded: tuple = ()
    far: tuple = ()
    short: tuple = ()


def _unit(v):
    return v / np.linalg.norm(v)


def _perp(v, z):
    """v with its z component removed, and the norm of what is left."""
    w = v - np.dot(v, z) * z
    return w, float(np.linalg.norm(w))


def _closest(p, u, q, v):
    """The point of line (p, u) nearest line (q, v); the lines must not be parallel."""
    c = np.cross(u, v)
    return p + (np.dot(np.cross(q - p, v), c) / np.dot(c, c)) * u


def _frame(origin, x, z):
    T = np.eye(4)
    x = _unit(x - np.dot(x, z) * z)  # exactly across z
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, np.cross(z, x), z, origin
    return T


def _snap_length(x, scale):
    return 0.0 if abs(x) < _SNAP * scale else float(x)


def _snap_angle(x):
    k = round(x / (math.pi / 2))
    if abs(x - k * math.pi / 2) < _SNAP:
        x = k * math.pi / 2
    x = math.remainder(x, 2 * math.pi)  # to [-pi, pi]
    return math.pi if x == -math.pi else (0.0 if x == 0 else x)


def _snap_pose(T, scale):
    """T rebuilt from its translation and rpy with rounding dust (1e-16) snapped away."""
    xyz = [_snap_length(v, scale) for v in T[:3, 3]]
    rpy = [_snap_angle(v) for v in matrix_to_rpy(T[:3, :3])]
    return xyz_rpy_to_matrix(xyz, rpy)


def _row(F_prev, F, scale):
    """(alpha, a, theta, d) with F = F_prev Rx(alpha) Tx(a) Rz(theta) Tz(d) (F built to allow it)."""
    T = invert(F_prev) @ F
    R, p = T[:3, :3], T[:3, 3]
    alpha = _snap_angle(math.atan2(-R[1, 2], R[2, 2]))
    theta = _snap_angle(math.atan2(-R[0, 1], R[0, 0]))
    d = -math.sin(alpha) * p[1] + math.cos(alpha) * p[2]
    return alpha, _snap_length(p[0], scale), theta, _snap_length(d, scale)


def mdh_from_axes(points, directions, tool_pose) -> MDHFit:
    """Modified-DH rows, base and tool for joint axes given in the world at q = 0.

    Parameters
    ----------
    points : array_like (n, 3)
        A point on each joint axis, m (for a prismatic joint: where its line is to run).
    directions : array_like (n, 3)
        Each DH z axis (normalised here): the joint axis, or its opposite for a joint that turns
        the other way (its link then has ``direction = -1``).
    tool_pose : array_like (4, 4)
        The tool's pose at q = 0.

    Returns
    -------
    MDHFit
    """
    P = np.asarray(points, dtype=float)
    Z = np.array([_unit(np.asarray(z, dtype=float)) for z in directions])
    tool_pose = np.asarray(tool_pose, dtype=float)
    n = len(P)
    scale = max(1.0, float(np.max(np.abs(P))), float(np.max(np.abs(tool_pose[:3, 3]))))
    meet = MEET * scale
    ex, ey = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])

    # frame 0 and where its x line meets axis 1
    z1 = Z[0]
    dist = abs(np.dot(P[0], np.cross(ex, z1)))  # x-line to axis 1 (|ex x z1| = 1 when they are square)
    if abs(np.dot(ex, z1)) < PARALLEL and dist < meet:
        F0 = np.eye(4)
        entry = _closest(P[0], z1, np.zeros(3), ex)
    else:
        foot = P[0] - np.dot(P[0], z1) * z1
        x0, norm = _perp(ex, z1)
        if norm < 1e-6:
            x0, norm = _perp(ey, z1)
        F0 = _snap_pose(_frame(foot, x0, z1), scale)
        entry = foot
    frames = [F0]
    far, rounded = [], []
    x_prev = F0[:3, 0]
    for i in range(n):
        z, p = Z[i], P[i]
        if i == n - 1:  # last frame: on the axis nearest the tool origin, x toward the tool's x
            origin = p + np.dot(tool_pose[:3, 3] - p, z) * z
            x, norm = _perp(tool_pose[:3, 0], z)
            if norm < 1e-6:
                x = x_prev
            frames.append(_frame(origin, x, z))
            break
        z2, p2 = Z[i + 1], P[i + 1]
        c = np.cross(z, z2)
        s = float(np.linalg.norm(c))
        if PARALLEL <= s < ROUNDED:
            rounded.append((i + 1, math.asin(s)))
            s = 0.0
        if s > PARALLEL:
            u = c / s
            origin = _closest(p, z, p2, z2)
            distance = float(np.linalg.norm(origin - p))
            if distance > FAR * scale:
                far.append((i + 1, math.asin(min(s, 1.0)), distance))
            a = float(np.dot(p2 - p, u))
            along = float(np.dot(x_prev, u))
            if abs(along) > 1e-9:
                sign = 1.0 if along > 0 else -1.0
            else:  # x_{i-1} along an axis: toward axis i + 1, or z_i x z_{i+1} when they meet
                sign = -1.0 if a < -meet else 1.0
            x = sign * u
        else:
            origin = entry
            x, norm = _perp(p2 - origin, z)
            if norm > meet:
                x = x / norm
                if np.dot(x_prev, x) < -1e-9:
                    x = -x
            else:
                x = x_prev
        F = _frame(origin, x, z)
        frames.append(F)
        x_prev = F[:3, 0]
        # where this x line meets axis i + 1
        entry = _closest(p2, z2, origin, F[:3, 0]) if s > PARALLEL else (
            origin + np.dot(p2 - origin, F[:3, 0]) * F[:3, 0])

    rows = np.array([_row(frames[i], frames[i + 1], scale) for i in range(n)])
    for i, _angle in rounded:  # taken as parallel: alpha_i a multiple of pi (axis i + 1 leans by the angle)
        rows[i, 0] = _snap_angle(round(rows[i, 0] / math.pi) * math.pi)
    short = []
    for i in range(n):  # lengths of rounding (1e-7 m) where axes meet: taken as 0
        for k, name in ((1, f"a_{i}"), (3, f"d_{i + 1}")):
            if 0.0 < abs(rows[i, k]) < SHORT * scale:
                short.append((name, float(rows[i, k])))
                rows[i, k] = 0.0
    rebuilt = [F0]
    for alpha, a, theta, d in rows:
        rebuilt.append(rebuilt[-1] @ dh_matrix(alpha, a, theta, d, "mdh"))
    rebuilt = np.array(rebuilt)
    residual = 0.0
    for i in range(n):
        Fz, Fo = rebuilt[i + 1][:3, 2], rebuilt[i + 1][:3, 3]
        off = np.cross(Fo - P[i], Z[i])  # distance of the rebuilt origin from the given axis
        residual = max(residual, float(np.linalg.norm(Fz - Z[i])), float(np.linalg.norm(off)))
    tool = _snap_pose(invert(rebuilt[-1]) @ tool_pose, scale)
    return MDHFit(rows=rows, base=F0, tool=tool, frames=rebuilt, residual=residual,
                  rounded=tuple(rounded), far=tuple(far), short=tuple(short))
