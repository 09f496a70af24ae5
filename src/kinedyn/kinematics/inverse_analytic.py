"""Closed-form position IK of the waist-shoulder-elbow family (any DH convention).

The geometry is read from the arm itself, not from the DH table's layout: at q = 0 the world-frame
joint axes (direction w_i, point o_i) and the tool point p0 give the product-of-exponentials form

    p(q) = S + Rot(w1, q1) Rot(w2, q2) [ (c3 - S) + Rot(w3, q3) (p0 - c3) ]

where S is where axes 1 and 2 meet and c3 the foot of the perpendicular from S to axis 3. Offsets,
either DH convention and the base transform are thereby folded in. In the frame A (origin S,
z = w2, x towards c3) the upper arm is (l2, 0, 0) and the tool point sits at t = (tx, ty, h) from
c3: h is the total offset along the shoulder axis. Then

* |p - S|^2 = l2^2 + rt^2 + h^2 + 2 l2 rt cos(q3 + psi),  rt = |(tx, ty)|, psi = atan2(ty, tx):
  one equation in q3 (the elbow, two branches);
* (p - S) . w1 = |m| cos(q2 + mu - nu) with m the in-plane arm vector: one equation in q2
  (the shoulder, two branches: front and back);
* q1 turns the remaining horizontal component onto the target's azimuth.

The reachable set is the spherical shell r_min <= |p - S| <= r_max around the shoulder minus the
cylinder of radius |h| around the waist axis; a target outside is moved to its nearest reachable
point (the distance is reported) so that the joint angles stay meaningful.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._batch import chunks
from ..errors import InputError
from ..model.link import wrap_inplace  # noqa: F401  (the one wrap to (-pi, pi], used here and by the numeric solver)
from .forward import _chain

BRANCHES = ("front-up", "front-down", "back-up", "back-down")

#: The textbook names (elbow up / elbow down; the waist facing the target or turned to reach over the
#: back) accepted wherever a branch is given, each for one label of :data:`BRANCHES`. ``up`` is the
#: elbow above the line from the shoulder to the hand, ``front`` the waist at q1 = atan2(y, x) (checked
#: with FK in tests/test_branch_aliases.py); docs/conventions.md has the table.
BRANCH_ALIASES = {
    "elbow-up": "front-up", "elbow-down": "front-down",
    "front-elbow-up": "front-up", "front-elbow-down": "front-down",
    "back-elbow-up": "back-up", "back-elbow-down": "back-down",
}


def canonical_branch(label):
    """The canonical label of a branch name: an alias of :data:`BRANCH_ALIASES` (also with a wrist
    suffix, ``elbow-up-flip``) becomes its label; anything else comes back unchanged (the caller
    checks it against the arm's labels)."""
    if not isinstance(label, str):
        return label
    if label in BRANCH_ALIASES:
        return BRANCH_ALIASES[label]
    for suffix in ("-noflip", "-flip"):
        head = label[: -len(suffix)]
        if label.endswith(suffix) and head in BRANCH_ALIASES:
            return BRANCH_ALIASES[head] + suffix
    return label
# Branch k uses front (q1 = phi - eps, q2 = ... - gamma) or back (+), and sigma = sign of
# sin(q3 + psi) about w2: front-up -1, front-down +1, back-up +1, back-down -1.

_ANGLE_TOL = 1e-9   # axes perpendicular / parallel to within this (rad)
_LENGTH_TOL = 1e-9  # axes meeting to within this fraction of the arm's size
REL_TOL = 1e-10     # targets within this fraction of the arm's size of a boundary are snapped to it

TWO_PI = 2.0 * math.pi


class NotInFamilyError(InputError):
    """The arm is not of the waist-shoulder-elbow family; the message says which condition fails."""


#: An arm whose line from the shoulder to the hand lies within this angle (rad) of axis 1 at q = 0
#: stands upright there: it reaches to no side (a small lean is an elbow offset, not where it faces).
UPRIGHT = math.radians(20.0)


def front_sign(shoulder, reach, height, lateral, scale, forward=0.0) -> float:
    """Which q1 root a closed form calls **front**: +1 the root that puts the hand (the tool point, or
    the wrist point) on the side of the plane through axes 1 and 2 that ``n = h1 x h2`` points to
    (h2 as described), -1 the other. All lengths are signed along the described axes at q = 0, so
    each flips with the direction of axis 2 (as ``n`` and the roots do) and the label names the same
    arm shape however axis 2 was described. The first that exists decides:

    1. ``shoulder``: the shoulder offset across axes 1 and 2 (``a1``, along n): front puts the
       shoulder between axis 1 and the hand, the arm facing it;
    2. ``reach``: the side of axis 1 the hand reaches to at q = 0 (its offset along n), where the arm
       reaches out there (its shoulder-hand line, ``reach`` across and ``height`` along axis 1, at
       least :data:`UPRIGHT` from axis 1): front is the side the arm faces at q = 0, turned by q1;
    3. ``forward``: for an arm upright at q = 0, the component along n of the base frame's x axis
       (``robot.T_world_base``'s, unit): front is the side the base's x points to, an industrial arm's
       and a URDF's "forward" (the Staubli TX2's; the report's arm, whose description agrees);
    4. ``lateral``: the hand's offset along axis 2: front has the arm's plane to the right of axis 1,
       seen with +h1 up facing the hand (Craig's *righty*), where the base's x lies along axis 2;
    5. otherwise +1 (the description decides).

    ``scale`` (m) is the arm's size; a length below 1e-9 of it counts as none."""
    tol = 1e-9 * scale
    if abs(shoulder) > tol:
        return 1.0 if shoulder > 0 else -1.0
    if abs(reach) > tol and abs(reach) >= math.sin(UPRIGHT) * math.hypot(reach, height):
        return 1.0 if reach > 0 else -1.0
    if abs(forward) > 1e-6:
        return 1.0 if forward > 0 else -1.0
    if abs(lateral) > tol:
        return 1.0 if lateral > 0 else -1.0
    return 1.0


def up_sign(robot, h1) -> float:
    """+1 where axis 1's direction ``h1`` (3,) (world, at q = 0) points up as the arm stands (its
    component along ``robot.T_world_upright``'s z, against gravity, or the world's z without gravity,
    is not negative), -1 where it points down (a ceiling-mounted arm, or axis 1 described downwards):
    **up** (the elbow above the line from the shoulder to the hand) is towards ``up_sign * h1``."""
    z = np.asarray(robot.T_world_upright, dtype=float)[:3, 2]
    return -1.0 if float(np.asarray(h1, dtype=float) @ z) < -1e-9 else 1.0


@dataclass(frozen=True)
class FamilyGeometry:
    """The waist-shoulder-elbow geometry of a 3R arm, in the world frame (m, rad).

    Attributes
    ----------
    S : ndarray (3,)
        The shoulder point: where the waist axis (1) and the shoulder axis (2) meet.
    w1, w2 : ndarray (3,)
        Unit directions of the waist and shoulder axes at q = 0 (w2 turns with q1).
    l2 : float
        Distance from the shoulder axis to the elbow axis (3), the upper arm.
    rt : float
        Distance of the tool point from the elbow axis, the forearm.
    h : float
        Offset of the tool point along the shoulder axis (shoulder offset plus tool offset).
    psi, nu : float
        Angles in frame A of the tool point about the elbow axis at q3 = 0 and of w1.
    s3 : float
        +1 if axis 3 points the same way as axis 2, -1 if opposite.
    r_min, r_max : float
        Nearest and farthest reachable distance from S (folded and stretched arm).
    scale : float
        The arm's size l2 + rt + |h|; tolerances are relative to it.
    front : float
        +1, or -1 where the formulas' back pair is the front one (:func:`front_sign`): the tool point
        on the side of axis 1 the arm reaches to at q = 0 where it reaches out there, else the side
        that w1 x w2 points to with w2 turned the way of the offset h, the same arm shape whichever
        way the shoulder axis was described.
    up : float
        +1, or -1 where w1 points down as the arm stands (:func:`up_sign`): then each pair's up and
        down swap places, so that up is the elbow above the shoulder-hand line in the world.
    """

    S: np.ndarray
    w1: np.ndarray
    w2: np.ndarray
    u2: np.ndarray
    l2: float
    rt: float
    h: float
    psi: float
    nu: float
    s3: float
    r_min: float
    r_max: float
    scale: float
    front: float = 1.0
    up: float = 1.0

    def __post_init__(self):
        for name in ("S", "w1", "w2", "u2"):
            object.__setattr__(self, name + "_list", [float(v) for v in getattr(self, name)])
        order = [2, 3, 0, 1] if self.front < 0 else [0, 1, 2, 3]
        if self.up < 0:
            order = [order[i] for i in (1, 0, 3, 2)]
        object.__setattr__(self, "order", order)

    @property
    def tol(self) -> float:
        """Length (m) within which a target counts as on a boundary (snapped to it)."""
        return REL_TOL * self.scale


def family_geometry(robot) -> FamilyGeometry:
    """The waist-shoulder-elbow geometry of ``robot``, worked out afresh (``robot.ik_geometry``
    keeps it with the robot, see :func:`kinedyn.kinematics.ik_geometry`).

    Raises
    ------
    NotInFamilyError (a ValueError)
        When the arm is not of the family; the message names the failing condition.
    """
    return _compute_geometry(robot)


def _compute_geometry(robot) -> FamilyGeometry:
    why = "closed-form IK needs a waist-shoulder-elbow arm (3 revolute joints, axis 1 meeting axis 2 " \
          "at a right angle, axis 3 parallel to axis 2)"
    if robot.dof != 3:
        raise NotInFamilyError(f"{why}; this arm has {robot.dof} joints")
    if not bool(np.all(robot.revolute)):
        kinds = ", ".join(lk.joint for lk in robot.links)
        raise NotInFamilyError(f"{why}; this arm's joints are {kinds}")
    z = np.empty((3, 3, 1))
    o = np.empty((3, 3, 1))
    p = _chain(robot, np.zeros((1, 3)), axes_out=(z, o))[3]
    w = z[:, :, 0]
    w = w / np.linalg.norm(w, axis=1, keepdims=True)
    o = o[:, :, 0]
    p0 = p[:, 0]
    size = max(robot.reach, float(np.max(np.abs(o))), float(np.max(np.abs(p0))), 1e-300)
    w1, w2, w3 = w
    cos12 = float(w1 @ w2)
    if abs(cos12) > _ANGLE_TOL:
        ang = math.degrees(math.acos(max(-1.0, min(1.0, cos12))))
        raise NotInFamilyError(f"{why}; axes 1 and 2 are at {ang:.6g} deg, not 90")
    n12 = np.cross(w1, w2)
    n12 /= np.linalg.norm(n12)
    gap = abs(float((o[1] - o[0]) @ n12))
    if gap > _LENGTH_TOL * size:
        raise NotInFamilyError(f"{why}; axes 1 and 2 do not meet (they pass {gap:.6g} m apart)")
    cross23 = float(np.linalg.norm(np.cross(w2, w3)))
    if cross23 > _ANGLE_TOL:
        ang = math.degrees(math.asin(min(1.0, cross23)))
        raise NotInFamilyError(f"{why}; axis 3 is not parallel to axis 2 ({ang:.6g} deg apart)")
    # S: the point of axis 1 closest to axis 2 (they meet to within the tolerance).
    d = o[1] - o[0]
    t1 = (d @ w1 - cos12 * (d @ w2)) / (1.0 - cos12 * cos12)
    S = o[0] + t1 * w1
    s3 = 1.0 if w2 @ w3 > 0 else -1.0
    c3 = o[2] + w2 * ((S - o[2]) @ w2)
    arm = c3 - S
    l2 = float(np.linalg.norm(arm))
    if l2 <= _LENGTH_TOL * size:
        raise NotInFamilyError(f"{why}; axes 2 and 3 coincide (no upper arm), so the elbow does "
                               "not change the reach")
    xa = arm / l2
    ya = np.cross(w2, xa)
    t = p0 - c3
    tx, ty, h = float(t @ xa), float(t @ ya), float(t @ w2)
    rt = math.hypot(tx, ty)
    if rt <= _LENGTH_TOL * size:
        raise NotInFamilyError(f"{why}; the tool point lies on axis 3, so joint 3 does not move it")
    scale = l2 + rt + abs(h)
    hand = p0 - S
    front = front_sign(0.0, float(hand @ n12), float(hand @ w1), h, scale,
                       float(n12 @ np.asarray(robot.T_world_base, dtype=float)[:3, 0]))
    return FamilyGeometry(
        S=S, w1=w1, w2=w2, u2=n12, l2=l2, rt=rt, h=h, psi=math.atan2(ty, tx),
        nu=math.atan2(float(w1 @ ya), float(w1 @ xa)), s3=s3,
        r_min=math.hypot(l2 - rt, h), r_max=math.hypot(l2 + rt, h), scale=scale,
        front=front, up=up_sign(robot, w1))


def _nearest_in_region(g: FamilyGeometry, rho, zeta):
    """Nearest point (rho*, zeta*) of the reachable region, in the half-plane through the waist axis.

    The region is {r_min <= hypot(rho, zeta) <= r_max, rho >= |h|}. ``rho`` >= 0 is the distance
    from the waist axis and ``zeta`` the height along it above S. Returns (rho*, zeta*, distance).
    """
    H = abs(g.h)
    R = np.hypot(rho, zeta)
    pos = R > 0
    safe = np.where(pos, R, 1.0)
    ur = np.where(pos, rho / safe, 1.0)  # unit direction; (1, 0) at S itself
    uz = np.where(pos, zeta / safe, 0.0)
    inside = (R <= g.r_max) & (R >= g.r_min) & (rho >= H)
    best_r = np.where(inside, rho, np.inf)
    best_z = np.where(inside, zeta, 0.0)
    best_d = np.where(inside, 0.0, np.inf)

    def consider(cr, cz, feasible):
        nonlocal best_r, best_z, best_d
        dist = np.hypot(cr - rho, cz - zeta)
        better = feasible & (dist < best_d)
        best_r = np.where(better, cr, best_r)
        best_z = np.where(better, cz, best_z)
        best_d = np.where(better, dist, best_d)

    slack = 1e-15 * g.scale
    for radius in (g.r_max, g.r_min):
        consider(radius * ur, radius * uz, radius * ur >= H - slack)
    zc = np.clip(np.abs(zeta), abs(g.l2 - g.rt), g.l2 + g.rt)
    consider(np.full_like(rho, H), np.where(zeta < 0, -zc, zc), np.ones(rho.shape, bool))
    return best_r, best_z, best_d


_CHUNK = 8192  # targets per pass: the working set stays in cache
_DIAG_BOOL = ("reachable", "boundary", "stretched", "folded", "cylinder", "waist_axis", "shoulder_free")


@dataclass(frozen=True, eq=False)
class PositionDiagnostics:
    """What the position closed form found besides the angles, arrays over the N targets solved.

    ``distance`` (to the reachable set, m), ``reachable``, ``boundary``, ``stretched``, ``folded``,
    ``cylinder``, ``waist_axis``, ``shoulder_free``; filled only where a target needed special
    treatment: ``beyond`` (which constraint an unreachable target breaks: 1 too far, 2 too close,
    3 inside the offset cylinder), ``R`` (its distance from S) and ``rho`` (from the waist axis).
    ``q1_free``, ``q2_free``: the values given to a free waist / shoulder angle; ``geom`` the arm.
    """

    geom: FamilyGeometry
    reachable: np.ndarray
    boundary: np.ndarray
    stretched: np.ndarray
    folded: np.ndarray
    cylinder: np.ndarray
    waist_axis: np.ndarray
    shoulder_free: np.ndarray
    distance: np.ndarray
    beyond: np.ndarray
    R: np.ndarray
    rho: np.ndarray
    q1_free: object = 0.0
    q2_free: object = 0.0


def solve(g: FamilyGeometry, p, q1_free, q2_free):
    """All four branches for world targets ``p`` of shape (N, 3).

    ``q1_free``, ``q2_free`` (N,) or scalars are the values given to a free waist / shoulder angle.

    Returns
    -------
    q : (N, 4, 3) ndarray, wrapped to (-pi, pi], in :data:`BRANCHES` order.
    diag : PositionDiagnostics
    """
    N = p.shape[0]
    q = np.empty((N, 4, 3))
    diag = {k: np.zeros(N, bool) for k in _DIAG_BOOL}
    diag["reachable"] = np.ones(N, bool)
    diag["distance"] = np.zeros(N)
    diag["beyond"] = np.zeros(N, np.int8)
    diag["R"] = np.zeros(N)
    diag["rho"] = np.zeros(N)
    q1_free = np.broadcast_to(np.asarray(q1_free, dtype=float), (N,))
    q2_free = np.broadcast_to(np.asarray(q2_free, dtype=float), (N,))
    for s in chunks(N, _CHUNK):
        _solve_chunk(g, p[s], q1_free[s], q2_free[s], q[s], {k: v[s] for k, v in diag.items()})
    return q, PositionDiagnostics(geom=g, q1_free=q1_free, q2_free=q2_free, **diag)


def _solve_chunk(g, p, q1_free, q2_free, q, diag):
    """:func:`solve` on one chunk, writing into q (C, 4, 3) and the diag views."""
    P = p - g.S
    zeta = P @ g.w1
    a = P @ g.w2
    b = P @ g.u2
    rho2 = a * a + b * b
    R2 = rho2 + zeta * zeta
    tol = g.tol
    h = g.h
    h2 = h * h
    H = abs(h)
    l2, rt = g.l2, g.rt
    rmax, rmin = g.r_max, g.r_min
    lo = max(rmin + tol, 0.0)
    hi = rmax - tol
    # Plain targets: strictly inside, away from every boundary and from the waist axis. For them
    # no cosine can leave [-1, 1] and no joint is free.
    plain = (R2 > lo * lo) & (R2 < hi * hi) & (rho2 > (H + tol) ** 2)
    special = np.flatnonzero(~plain)
    if special.size:
        _special(g, special, a, b, zeta, rho2, R2, diag)
    K = (R2 - (l2 * l2 + rt * rt + h2)) * (0.5 / (l2 * rt))
    if special.size:
        np.clip(K, -1.0, 1.0, out=K)
        K[diag["stretched"]] = 1.0
        K[diag["folded"]] = -1.0
    beta = np.arccos(K)
    sin_beta = np.sqrt(1.0 - K * K)
    mu0 = np.arctan2(rt * sin_beta, l2 + rt * K)
    if h == 0.0:
        sperp = np.sqrt(rho2)
        eps = 0.5 * math.pi
    else:
        sperp = np.sqrt(np.maximum(rho2 - h2, 0.0))
        eps = np.arctan2(sperp, h)
    gamma = np.arctan2(sperp, zeta)      # the angle whose cosine is zeta / |m|
    phi = np.arctan2(b, a)
    q1f = phi - eps
    q1b = phi + eps
    q[:, 0, 0] = q1f
    q[:, 1, 0] = q1f
    q[:, 2, 0] = q1b
    q[:, 3, 0] = q1b
    # q2 = nu - sigma mu0 -/+ gamma (front / back); q3 = s3 (sigma beta - psi).
    base = g.nu - gamma
    q[:, 0, 1] = base + mu0            # front, sigma = -1
    q[:, 1, 1] = base - mu0            # front, sigma = +1
    base += 2.0 * gamma
    q[:, 2, 1] = base - mu0            # back, sigma = +1
    q[:, 3, 1] = base + mu0            # back, sigma = -1
    s3, psi = g.s3, g.psi
    q3u = beta + psi
    q3u *= -s3
    q[:, 0, 2] = q3u
    q[:, 3, 2] = q3u
    beta -= psi
    beta *= s3
    q[:, 1, 2] = beta
    q[:, 2, 2] = beta
    if special.size:
        waist, shoulder = diag["waist_axis"], diag["shoulder_free"]
        if waist.any():
            q[waist, :, 0] = q1_free[waist, None]
        if shoulder.any():
            q[shoulder, :, 1] = q2_free[shoulder, None]
    if g.order != _IDENTITY:
        q[:] = q[:, g.order]
    wrap_inplace(q)


def _special(g, idx, a, b, zeta, rho2, R2, diag):
    """Targets near or beyond a boundary, or on the waist axis: replace each by its nearest reachable
    point (snapped onto a boundary within tol), in place in a, b, zeta, rho2, R2; fill diag."""
    tol = g.tol
    h2 = g.h * g.h
    H = abs(g.h)
    rmax, rmin = g.r_max, g.r_min
    r_s = np.sqrt(rho2[idx])
    z_s = zeta[idx]
    R_s = np.sqrt(R2[idx])
    beyond = np.where(R_s > rmax, 1, np.where(R_s < rmin, 2, np.where(r_s < H, 3, 0)))
    nr, nz, dist = _nearest_in_region(g, r_s, z_s)
    Rn = np.hypot(nr, nz)
    stretched = np.abs(Rn - rmax) <= tol
    folded = ~stretched & (np.abs(Rn - rmin) <= tol)
    shell = np.where(stretched, rmax, np.where(folded, rmin, Rn))
    pos = Rn > 0
    f = np.where(pos, shell / np.where(pos, Rn, 1.0), 1.0)
    nr = np.where(pos, nr * f, shell)
    nz = np.where(pos, nz * f, 0.0)
    cylinder = (H > tol) & (np.abs(nr - H) <= tol)
    nz = np.where(cylinder, np.copysign(np.sqrt(np.maximum(shell * shell - h2, 0.0)), nz), nz)
    nr = np.where(cylinder, H, nr)
    reach = dist <= tol
    # Keep the azimuth: scale the horizontal components.
    on_axis = r_s > 0
    f = np.where(on_axis, nr / np.where(on_axis, r_s, 1.0), 0.0)
    a[idx] *= f
    b[idx] *= f
    zeta[idx] = nz
    rho2[idx] = nr * nr
    R2[idx] = nr * nr + nz * nz
    diag["distance"][idx] = np.where(reach, 0.0, dist)
    diag["reachable"][idx] = reach
    diag["stretched"][idx] = stretched
    diag["folded"][idx] = folded
    diag["cylinder"][idx] = cylinder
    diag["boundary"][idx] = (stretched | folded | cylinder) & reach
    diag["waist_axis"][idx] = nr <= tol
    diag["shoulder_free"][idx] = nr * nr + nz * nz - h2 <= tol * tol
    diag["beyond"][idx] = np.where(reach, 0, beyond)
    diag["R"][idx] = R_s
    diag["rho"][idx] = r_s


def solve_one(g: FamilyGeometry, x: float, y: float, z: float):
    """The four branches for one target in Python floats, or None when it needs special treatment
    (then use :func:`solve`). Same formulas as :func:`_solve_chunk`."""
    S, w1, w2, u2 = g.S_list, g.w1_list, g.w2_list, g.u2_list
    px, py, pz = x - S[0], y - S[1], z - S[2]
    zeta = px * w1[0] + py * w1[1] + pz * w1[2]
    a = px * w2[0] + py * w2[1] + pz * w2[2]
    b = px * u2[0] + py * u2[1] + pz * u2[2]
    rho2 = a * a + b * b
    R2 = rho2 + zeta * zeta
    tol, h, l2, rt = g.tol, g.h, g.l2, g.rt
    lo = max(g.r_min + tol, 0.0)
    hi = g.r_max - tol
    if not (lo * lo < R2 < hi * hi and rho2 > (abs(h) + tol) ** 2):
        return None
    K = (R2 - (l2 * l2 + rt * rt + h * h)) * (0.5 / (l2 * rt))
    beta = math.acos(K)
    mu0 = math.atan2(rt * math.sqrt(1.0 - K * K), l2 + rt * K)
    sperp = math.sqrt(rho2 - h * h)
    eps = math.atan2(sperp, h)
    gamma = math.atan2(sperp, zeta)
    phi = math.atan2(b, a)
    q1f, q1b = _wrap1(phi - eps), _wrap1(phi + eps)
    base_f, base_b = g.nu - gamma, g.nu + gamma
    s3, psi = g.s3, g.psi
    q3u, q3d = _wrap1(-s3 * (beta + psi)), _wrap1(s3 * (beta - psi))
    slots = [[q1f, _wrap1(base_f + mu0), q3u], [q1f, _wrap1(base_f - mu0), q3d],
             [q1b, _wrap1(base_b - mu0), q3d], [q1b, _wrap1(base_b + mu0), q3u]]
    return slots if g.order == _IDENTITY else [slots[i] for i in g.order]


#: The formulas' slot order (``FamilyGeometry.order`` where front and up are +1): front-up, front-down,
#: back-up, back-down with front the side w1 x w2 points to and up towards +w1.
_IDENTITY = [0, 1, 2, 3]


def _wrap1(x: float) -> float:
    x = math.remainder(x, TWO_PI)   # in [-pi, pi]
    return math.pi if x <= -math.pi else x
