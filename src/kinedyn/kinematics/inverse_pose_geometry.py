"""Which closed form a 6R arm's tool-pose IK has, read from its joint axes (no flag to set).

At q = 0 every joint i has a world axis: a unit direction h_i through a point o_i (the frame whose z
is joint i's axis: frame i in modified DH, frame i - 1 in standard DH). The tool pose is then the
product of exponentials

    T(q) = E_1(q_1) E_2(q_2) ... E_6(q_6) T_0,     E_i(t) = the turn by t about the line (o_i, h_i),

which holds for either DH convention, joint offsets and base/tool transforms alike. Two layouts have
a closed form with up to eight solutions (see :mod:`.inverse_pose` for the solution itself):

* ``"spherical wrist"``: axes 4, 5 and 6 meet in one point (the wrist centre) and axes 2 and 3 are
  parallel, axis 1 not parallel to them. This is the "OPW" family of Brandstoetter, Angerer and
  Hofbaur (2014): KUKA KR, ABB IRB, Fanuc, Staubli, Yaskawa arms with a shoulder offset a1, an elbow
  offset and link offsets, and the PUMA 560 (a1 = 0). Axis 1 need not even be at a right angle to
  axis 2 here.
* ``"three parallel axes"``: axes 2, 3 and 4 are parallel and axes 5 and 6 meet; axis 1 and axis 5
  not parallel to them (the Universal Robots layout, Hawkins 2013).

The geometry is worked out once per robot and kept on it (``robot.ik_geometry``, see
:mod:`.inverse_geometry`); :func:`pose_geometry` computes it afresh.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .inverse_analytic import NotInFamilyError, front_sign, up_sign

FAMILIES = ("spherical wrist", "three parallel axes")

_ANGLE_TOL = 1e-9   # |sin| below which two axes count as parallel
_LENGTH_TOL = 1e-9  # fraction of the arm's size within which two axes meet


class PlanarArm:
    """What a closed form's planar arm (an upper arm and a forearm turning about parallel axes) gives
    its geometry record, from the record's ``upper`` and ``fore`` (each (2,), in the arm's plane, m)
    and ``scale`` (the arm's size, m)."""

    @property
    def l_upper(self) -> float:
        """Length of the upper arm (the shoulder axis to the elbow axis), m."""
        return float(math.hypot(*self.upper))

    @property
    def l_fore(self) -> float:
        """Length of the forearm in the arm's plane (the elbow axis to the planar arm's end), m."""
        return float(math.hypot(*self.fore))

    @property
    def tol(self) -> float:
        """Length (m) within which a target counts as on a boundary (snapped to it)."""
        return 1e-10 * self.scale


@dataclass(frozen=True, eq=False)
class PoseGeometry(PlanarArm):
    """What the closed-form pose IK of a 6R arm needs, in the world frame at q = 0 (m, rad).

    Attributes
    ----------
    family : str
        ``"spherical wrist"`` or ``"three parallel axes"``.
    h, o : ndarray, shape (6, 3)
        Joint axis directions (unit) and a point on each axis.
    R0 : ndarray, shape (3, 3)
        Tool orientation at q = 0.
    c_tool : ndarray, shape (3,)
        The wrist point in the tool frame: the wrist centre (spherical wrist) or where axes 5 and 6
        meet (three parallel axes). It moves with joints 1-3 (1-4) only.
    c0 : ndarray, shape (3,)
        The wrist point at q = 0 (world).
    d1 : float
        Offset of the wrist point along axis 2 from axis 1, ``h_2 . (c0 - o_1)``: the solutions of
        q1 keep the wrist point at that offset.
    ex, ey : ndarray, shape (3,)
        An orthonormal basis of the plane perpendicular to axis 2 (``ey = h_2 x ex``): the plane in
        which joints 2 and 3 move the arm.
    upper, fore, hand : ndarray, shape (2,)
        In that plane: from axis 2 to axis 3 (the upper arm), from axis 3 to the planar arm's end at
        q = 0 (the wrist centre; for three parallel axes the foot of axis 4 nearest the wrist point),
        and from that end to the wrist point (zero for a spherical wrist).
    s3, s4 : float
        +1 where axis 3 (4) points the way of axis 2, -1 where opposite.
    front : float
        Which root of q1 is the front one: +1 the root that puts the wrist point on the side of axes
        1 and 2 that ``h_1 x h_2`` points to, -1 the other (:func:`~.inverse_analytic.front_sign`).
        With a shoulder offset (axis 2 beside axis 1, ``a_1``), front puts the shoulder between axis 1
        and the wrist point (the arm facing it); without one, it puts the wrist point on the side of
        axis 1 the arm reaches to at q = 0 (the IRB 120's, the PUMA's and a UR's zero pose face front);
        where the arm stands upright at q = 0, the side the base frame's x axis points to (the
        Staubli TX2's forward), and only where that lies along axis 2, the arm's plane to the right of
        axis 1 (seen with +h1 up facing the wrist) by the wrist point's offset ``d1`` along axis 2. Each
        names the same arm shape whichever way the DH z axis of joint 2 was chosen.
    wrist_right_angles : bool
        Axis 5 at right angles to the axis that q5 is measured against (4, or 2 for three parallel
        axes) and to axis 6: then q5 comes from an atan2, exact up to the singularity.
    scale : float
        The arm's size (m); length tolerances are relative to it.
    up : float
        +1, or -1 where axis 1 points down as the arm stands (:func:`~.inverse_analytic.up_sign`): **up**
        is the elbow above the line from the shoulder to the wrist point in the world, not towards +h1.
    d5 : float
        Joint 5's ``direction`` (+1, or -1 where it turns the other way about its DH z): the wrist's
        labels read q5 as the joint counts it where the zero pose gives them no side (``k["s5"]``).
    """

    family: str
    h: np.ndarray
    o: np.ndarray
    R0: np.ndarray
    c_tool: np.ndarray
    c0: np.ndarray
    d1: float
    ex: np.ndarray
    ey: np.ndarray
    upper: np.ndarray
    fore: np.ndarray
    hand: np.ndarray
    s3: float
    s4: float
    front: float
    wrist_right_angles: bool
    scale: float
    up: float = 1.0
    d5: float = 1.0

    def __post_init__(self):
        object.__setattr__(self, "k", _constants(self))



def zero_pose_axes(robot):
    """World joint axes at q = 0: directions (n, 3), points (n, 3) and the tool pose (4, 4)."""
    from .forward import fk_frames

    F = fk_frames(robot, np.zeros(robot.dof))
    idx = np.arange(1, robot.dof + 1) if robot.convention == "mdh" else np.arange(robot.dof)
    h = F[idx, :3, 2]
    h = h / np.linalg.norm(h, axis=1, keepdims=True)
    return h, F[idx, :3, 3], F[-1]


def _parallel(a, b) -> bool:
    return float(np.linalg.norm(np.cross(a, b))) < _ANGLE_TOL


def _meet(h, o, i, j):
    """(gap between lines i and j in m, the point nearest both) for two non-parallel axes."""
    n = np.cross(h[i], h[j])
    gap = abs(float((o[j] - o[i]) @ n)) / float(np.linalg.norm(n))
    # least squares point of the two lines
    P = [np.eye(3) - np.outer(h[k], h[k]) for k in (i, j)]
    c = np.linalg.solve(P[0] + P[1], P[0] @ o[i] + P[1] @ o[j])
    return gap, c


def _off_line(h, o, k, c) -> float:
    d = c - o[k]
    return float(np.linalg.norm(d - (d @ h[k]) * h[k]))


WHY = ("the closed form for tool poses needs 6 revolute joints with either a spherical wrist (axes 4, 5 "
       "and 6 meeting in one point) after parallel axes 2 and 3, or three parallel axes 2, 3, 4 with "
       "axes 5 and 6 meeting")


def pose_geometry(robot, d5: float | None = None) -> PoseGeometry:
    """The closed-form pose-IK geometry of ``robot``, worked out afresh (use ``robot.ik_geometry``
    to have it once per robot). ``d5``: joint 5's direction for the wrist's labels (default the robot's).

    Raises
    ------
    NotInFamilyError (a ValueError)
        When the arm has neither layout; the message says which condition fails for each.
    """
    if robot.dof != 6:
        raise NotInFamilyError(f"{WHY}; this arm has {robot.dof} joints")
    if not bool(np.all(robot.revolute)):
        raise NotInFamilyError(f"{WHY}; this arm's joints are {', '.join(lk.joint for lk in robot.links)}")
    h, o, T0 = zero_pose_axes(robot)
    size = max(robot.reach, float(np.max(np.abs(o))), 1e-300)
    ltol = _LENGTH_TOL * size
    why_sph = _why_not_spherical(h, o, ltol)
    if why_sph is None:
        return _build(robot, "spherical wrist", h, o, T0, size, d5)
    why_par = _why_not_parallel(h, o, ltol)
    if why_par is None:
        return _build(robot, "three parallel axes", h, o, T0, size, d5)
    raise NotInFamilyError(f"{WHY}; here {why_sph}, and {why_par}")


def _why_not_spherical(h, o, ltol):
    if _parallel(h[3], h[4]) or _parallel(h[4], h[5]):
        return "two neighbouring wrist axes (4-5 or 5-6) are parallel"
    gap, c = _meet(h, o, 3, 4)
    miss = max(gap, _off_line(h, o, 5, c))
    if miss > ltol:
        return f"axes 4, 5 and 6 do not meet in one point (they miss it by {miss:.3g} m)"
    if not _parallel(h[1], h[2]):
        return "axes 2 and 3 are not parallel"
    if _parallel(h[0], h[1]):
        return "axis 1 is parallel to axis 2"
    if _off_line(h, o, 1, o[2]) <= ltol:
        return "axes 2 and 3 coincide"
    if _off_line(h, o, 2, c) <= ltol:
        return "the wrist centre lies on axis 3"
    return None


def _why_not_parallel(h, o, ltol):
    if not (_parallel(h[1], h[2]) and _parallel(h[2], h[3])):
        return "axes 2, 3 and 4 are not parallel"
    if _parallel(h[0], h[1]):
        return "axis 1 is parallel to axes 2-4"
    if _parallel(h[4], h[1]):
        return "axis 5 is parallel to axes 2-4"
    if _parallel(h[4], h[5]):
        return "axes 5 and 6 are parallel"
    gap, _ = _meet(h, o, 4, 5)
    if gap > ltol:
        return f"axes 5 and 6 do not meet (they pass {gap:.3g} m apart)"
    if _off_line(h, o, 1, o[2]) <= ltol or _off_line(h, o, 2, o[3]) <= ltol:
        return "two of the parallel axes coincide"
    return None


def _build(robot, family, h, o, T0, size, d5=None) -> PoseGeometry:
    R0, p0 = T0[:3, :3], T0[:3, 3]
    if family == "spherical wrist":
        _, c0 = _meet(h, o, 3, 4)
        end = c0                  # the planar arm (joints 2, 3) carries the wrist centre
    else:
        _, c0 = _meet(h, o, 4, 5)
        end = o[3] + h[3] * ((c0 - o[3]) @ h[3])   # ... and here the foot of axis 4 nearest c0
    h2 = h[1]
    up = o[2] - o[1]
    up -= (up @ h2) * h2
    ex = up / np.linalg.norm(up)
    ey = np.cross(h2, ex)
    fore = end - o[2]
    plane = lambda v: np.array([v @ ex, v @ ey])  # noqa: E731
    normal = np.cross(h[0], h2)
    a1 = float((o[1] - o[0]) @ normal) / float(np.linalg.norm(normal))   # signed shoulder offset along h1 x h2
    if family == "spherical wrist":
        right = abs(h[4] @ h[3]) < 1e-12 and abs(h[4] @ h[5]) < 1e-12
    else:
        right = abs(h[4] @ h[1]) < 1e-12 and abs(h[4] @ h[5]) < 1e-12
    d1 = float(h2 @ (c0 - o[0]))
    # front: by the offset a1 across axes 1 and 2 if there is one, else by the side of axis 1 the wrist
    # point reaches to at q = 0, else by the offset d1 along axis 2, so that it names the same arm shape
    # whichever way joint 2's axis was described (all three flip with h2)
    _, shoulder = _meet(h, o, 0, 1)
    unit_n = normal / float(np.linalg.norm(normal))
    reach = float((c0 - o[0]) @ unit_n)
    forward = float(unit_n @ np.asarray(robot.T_world_base, dtype=float)[:3, 0])
    front = front_sign(a1, reach, float((c0 - shoulder) @ h[0]), d1, size, forward)
    return PoseGeometry(
        family=family, h=h, o=o, R0=R0, c_tool=R0.T @ (c0 - p0), c0=c0, d1=d1,
        ex=ex, ey=ey, upper=plane(up), fore=plane(fore), hand=plane(c0 - end), s3=1.0 if h[2] @ h2 > 0 else -1.0,
        s4=1.0 if h[3] @ h2 > 0 else -1.0, front=front,
        wrist_right_angles=bool(right), scale=size, up=up_sign(robot, h[0]),
        d5=float(robot.links[4].direction if d5 is None else d5))


def _constants(g: PoseGeometry) -> dict:
    """Derived constants of the solution (see :mod:`.inverse_pose`), as arrays (the batched path) and as
    floats (the one-pose path, :mod:`.inverse_pose_one`)."""
    h, o = g.h, g.o
    h1, h2 = h[0], h[1]
    k = {}
    # q1: (Rot(h1, q1) h2) . v = d1 is A cos q1 + B sin q1 + C = d1, with (A, B, C) = v @ K1
    k["K1"] = np.column_stack([h2 - (h1 @ h2) * h1, np.cross(h1, h2), (h1 @ h2) * h1])
    k["s12"] = float(np.linalg.norm(np.cross(h1, h2)))
    # the wrist point turned back by q1, in the arm's plane: t = c q1 * (v @ P0) + s q1 * (v @ P1) +
    # (1 - c q1) * (v @ P2) + t0 (x and y columns)
    k["P"] = np.column_stack([g.ex, g.ey, np.cross(h1, g.ex), np.cross(h1, g.ey), h1])
    k["h1e"] = np.array([h1 @ g.ex, h1 @ g.ey])
    k["t0"] = np.array([(o[0] - o[1]) @ g.ex, (o[0] - o[1]) @ g.ey])
    # elbow: upper . rot(theta3) fore = A3 cos + B3 sin
    u, f = g.upper, g.fore
    k["A3"], k["B3"] = float(u @ f), float(u[1] * f[0] - u[0] * f[1])
    k["phi3"] = math.atan2(k["B3"], k["A3"])
    k["phi3_cs"] = (k["phi3"], math.cos(k["phi3"]), math.sin(k["phi3"]))   # (angle, cos, sin)
    # wrist: q5 from (Rot(h5, q5) h6) . m = e5, m = h4 (spherical wrist; for three parallel axes h2
    # turned the way of h4, s4 h2, so that the wrist's labels do not follow the direction of axis 2)
    m = h[3] if g.family == "spherical wrist" else g.s4 * h2
    h5, h6 = h[4], h[5]
    kap = float(h5 @ h6)
    P5, Q5, Z5 = h6 - kap * h5, np.cross(h5, h6), kap * h5
    A5, B5, C5 = float(P5 @ m), float(Q5 @ m), float(Z5 @ m)
    k.update(P5=P5, Q5=Q5, Z5=Z5, C5=C5, rho5=math.hypot(A5, B5), phi5=math.atan2(B5, A5))
    k["phi5_cs"] = (k["phi5"], math.cos(k["phi5"]), math.sin(k["phi5"]))
    k["s5"] = _wrist_order(k["phi5"], g.d5)
    # the angle beta between Rot(h5, q5) h6 and m runs over [|mu - gamma|, mu + gamma] (mu = the angle of m
    # from h5, gamma that of h6): C5 = cos mu cos gamma, rho5 = sin mu sin gamma, and q5's root width is
    # rho5 sin(delta) = 2 sqrt(sin((beta + lo) / 2) sin((beta - lo) / 2) sin((hi + beta) / 2) sin((hi - beta) / 2))
    mu = math.atan2(float(np.linalg.norm(np.cross(h5, m))), float(h5 @ m))
    gamma = math.atan2(float(np.linalg.norm(np.cross(h5, h6))), kap)
    k["beta5"] = (abs(mu - gamma), mu + gamma)
    # unit vectors across axis 6 (x6, y6 = h6 x x6), and the tool-frame versions of axis 6 and x6;
    # across the axis the wrist's first turn is about (axis 4, or axis 2 for three parallel axes)
    x6, y6 = _across(h6)
    k.update(x6=x6, y6=y6, h6_tool=g.R0.T @ h6, x6_tool=g.R0.T @ x6)
    k["xm"], k["ym"] = _across(m)
    # constant vectors turned: Rot(a, t) x = cos t P + sin t Q + Z, (P, Q, Z) of (axis 1, h2), (5, h2), (5, ex)
    for name, axis, x in (("T12", h1, h2), ("T52", h5, h2), ("T5x", h5, g.ex)):
        z = float(axis @ x) * axis
        k[name] = (x - z, np.cross(axis, x), z)
    return k


WRIST_STRAIGHT = math.radians(20.0)   # the zero pose's q5 this near the midway of the roots gives no side


def _wrist_order(phi5, d5) -> float:
    """+1 where **noflip** is q5's root phi5 - delta, -1 where it is phi5 + delta.

    Noflip is the wrist bent the way it is at q = 0: q5 on the side, of the q5 midway between the two
    roots nearest 0 (phi, which is phi5 or phi5 + pi), where q5 = 0 lies; the same arm shape whichever
    way the DH z axes of joints 4, 5 and 6 were described or turn (``direction``), as the front and up
    labels are. Where q = 0 holds the wrist within :data:`WRIST_STRAIGHT` of phi (straight or nearly, as
    on every built-in arm, whose zero pose is a wrist singularity), it gives no side, and noflip is
    q5 - phi in [-pi, 0] in the joint's own count (its z axis and direction): the PUMA 560's q5 <= 0."""
    phi = math.remainder(phi5, 2.0 * math.pi)
    sigma = 1.0 if abs(phi) <= math.pi / 2 else -1.0       # phi = phi5 (+1) or phi5 + pi (-1)
    phi_n = phi if sigma > 0 else math.remainder(phi5 + math.pi, 2.0 * math.pi)
    # the root below phi (in the closed form's count) is phi5 - sigma delta
    if abs(phi_n) >= WRIST_STRAIGHT:
        return sigma if phi_n > 0 else -sigma                # q5 = 0 below phi: noflip the root below
    return sigma * d5


def _across(h):
    """Two unit vectors x, y = h x x across the unit vector h: a basis of the plane perpendicular to h,
    in which an angle about h is an atan2."""
    x = np.cross(h, [1.0, 0.0, 0.0] if abs(h[0]) < 0.9 else [0.0, 1.0, 0.0])
    x /= np.linalg.norm(x)
    return x, np.cross(h, x)
