"""Closed-form IK of 4- and 5-joint pitch arms: a position with a pitch, or a full pose.

The arm (:mod:`.inverse_lowdof_geometry`): a waist, three parallel pitch axes 2, 3, 4 at right angles
to it, and for five joints a wrist roll. Every solution is found in three steps:

1. **q1 (front / back).** Joints 2-4 keep every point of the arm at its offset along axis 2, so the
   tool point p (5 joints, a full pose: the point of axis 5 nearest it) fixes the waist:
   ``(Rot(h1, q1) h) . (p - o1) = d``, i.e. ``A cos q1 + B sin q1 = d``, two roots phi -+ delta. **front**
   puts p on the side of the plane through axes 1 and 2 that ``h1 x h(q1)`` points to (the other side
   where the shoulder offset points against it, or without one where the arm reaches to the other
   side at q = 0, as for the 6R closed forms: ``LowDofGeometry.front``), **back** the other. No
   root: p is inside the cylinder a lateral offset leaves around axis 1; p on axis 1: q1 is free.
2. **theta = q2 + q3 + q4** (each signed by its axis' direction): the tool's turn within the arm's
   plane. For a *pitch* it is the angle of the approach direction ``cos(pitch) r + sin(pitch) h1``
   (r the horizontal direction of the arm's plane pointing away from axis 1 on the target's side)
   less that of the approach direction at q = 0. For a *full pose* on 4 joints the target's rotation
   with q1 undone must be a turn about axis 2: theta is the turn about it nearest that rotation; on 5
   joints axis 5's direction (known from the pose) must lie in the arm's plane, and theta turns it
   there, q5 the rest.
3. **q2, q3 (up / down)**: a planar two-link arm from axis 2 to axis 4 (the tool point less the hand,
   turned by theta). **up** has the elbow (axis 3) above the line from axis 2 to axis 4, "above"
   meaning towards world up as the arm stands (``g.up * h1``), while axis 4 is on the hand's side of
   axis 2 (the bend is kept where it passes over the shoulder); q4 = theta - q2 - q3.

A target the arm cannot hold with its orientation (a pose whose rotation is no turn about axis 2
after the waist, a pitch the hand cannot take at that point) keeps the tool point (5 joints: that
point of axis 5) where it is and turns the orientation the least: the slots then hold that closest
pose's joints and are not valid, and the diagnostics give how far it is (rad, and m for a 5-joint
arm whose tool point is off axis 5). The least turn has a closed form because the orientations the arm
can take at a point form a circle of turns (about axis 2, or of axis 5's direction within the plane):
the nearest is the one nearest the unconstrained best that the elbow can reach, an end of the arc of
turns it reaches.

A point out of the arm's reach: the distance is the least over q1 of the held point's distance to what
the arm reaches there (:func:`_least_over_waist`; a lateral offset along axis 2 puts the nearest point off
the arm's plane through the target), and each slot holds its branch's nearest configuration (its side's q1
from that search, the arm stretched or folded towards the point).

Slots are in :data:`~kinedyn.kinematics.inverse_analytic.BRANCHES` order (front-up, front-down, back-up,
back-down). Every slot holds finite numbers. Batched over N targets (numpy, (N, 4) slots).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .inverse_analytic import wrap_inplace
from .inverse_lowdof_geometry import LowDofGeometry

#: The clause a closed form's reason for a target out of reach ends with (each slot is then its branch's nearest).
NEAREST_SLOTS = "each slot holds its branch's nearest configuration"

#: |angle| (rad) within which a pose's orientation counts as held.
ANGLE_TOL = 1e-9

#: The tool pitch (rad) a position alone is solved at on a pitch arm: the tool pointing straight down
#: (where it cannot at the point, each branch takes the pitch nearest this that it can; docs/conventions.md).
DEFAULT_PITCH = -math.pi / 2

_FRONT = np.array([1.0, 1.0, -1.0, -1.0])   # +1 front slots, -1 back slots
_ROOT = np.array([0, 0, 1, 1])               # which q1 root each slot uses
_ELBOW = np.array([1.0, -1.0, 1.0, -1.0])    # +1 up, -1 down


@dataclass(frozen=True, eq=False)
class LowDofDiagnostics:
    """What the closed form found besides the angles; arrays over N targets.

    ``target`` is ``"pitch"`` or ``"pose"``. ``valid`` (N, 4): the slot holds the target.
    ``position_ok`` (N, 4): the slot's arm reaches the point (tool point or, 5 joints with a pose, the
    held point of axis 5). ``distance`` (N,): how far (m) the point is out of reach (0 if reachable).
    ``cylinder`` (N,): the point is inside the cylinder a lateral offset leaves around axis 1 (by
    ``cylinder_gap``). ``plane_gap`` (N,): how far the planar arm falls short at best. ``angle``
    (N, 4): the orientation's distance (rad) from the target's (pose: the turn between the slot's
    tool frame and the target's; pitch: |pitch reached - pitch asked|). ``shift`` (N, 4): how far (m)
    the tool point moves with it (5 joints, tool point off axis 5). ``pitch_reached`` (N, 4): the
    pitch of each slot (rad, pitch targets). ``on_axis`` (N,): the point is on axis 1 (q1 free, set to
    ``free[:, 0]``). ``stretched``, ``folded``, ``q2_free`` (N, 4). ``roll_free`` (N,): a 5-joint
    arm given a pitch, q5 set to ``free[:, 4]``. ``tol``: the angle tolerance. ``position_reason``
    (N,) or None: the position closed form's reason where the point is out of reach (3-joint arms).
    ``preferred``: the pitch was not asked for but is :data:`DEFAULT_PITCH`, a position alone's (each
    slot takes the pitch nearest it that its arm can take at the point: ``valid`` is ``position_ok``).
    """

    family: str
    target: str
    dof: int
    valid: np.ndarray
    position_ok: np.ndarray
    distance: np.ndarray
    cylinder: np.ndarray
    cylinder_gap: np.ndarray
    plane_gap: np.ndarray
    angle: np.ndarray
    shift: np.ndarray
    pitch: np.ndarray | None
    pitch_reached: np.ndarray | None
    on_axis: np.ndarray
    stretched: np.ndarray
    folded: np.ndarray
    q2_free: np.ndarray
    roll_free: bool
    free: np.ndarray
    tol: float
    r_max: float
    r_min: float
    position_reason: np.ndarray | None = None
    preferred: bool = False


# -- pieces ----------------------------------------------------------------------------------------
def _waist(g: LowDofGeometry, v, d, free1):
    """Step 1: the two roots of q1 (N, 2) (front, back) for the points ``v`` (N, 3) (less o1) at
    offset ``d`` (N,) along axis 2, and (cylinder gap (N,), on axis 1 (N,))."""
    A = v @ g.h
    B = v @ g.r0
    rho = np.hypot(A, B)
    phi = np.arctan2(B, A)
    gap = np.abs(d) - rho
    on_axis = (rho <= g.tol) & (np.abs(d) <= g.tol)
    delta = np.arccos(np.clip(d / np.where(rho > 0, rho, 1.0), -1.0, 1.0))
    q1 = np.stack([phi - g.front * delta, phi + g.front * delta], -1)
    q1 = np.where(on_axis[:, None], np.asarray(free1, dtype=float).reshape(-1, 1), q1)
    return q1, np.where(on_axis, 0.0, gap), on_axis


def _in_plane(g: LowDofGeometry, v, q1):
    """Plane coordinates (..., 2) of the points ``v`` (N, 3) (less o1) with the waist at q1 (N, k)
    turned back, relative to axis 2."""
    c, s = np.cos(q1), np.sin(q1)
    vr, vh = v @ g.r0, v @ g.h
    x = c * vr[:, None] - s * vh[:, None]     # v . Rot(h1, q1) r0
    y = np.broadcast_to((v @ g.h1)[:, None], x.shape)
    return np.stack([x - g.o2_plane[0], y - g.o2_plane[1]], -1)


def _rot2(t, v):
    """The 2-D vectors v (..., 2) turned by t (...)."""
    c, s = np.cos(t), np.sin(t)
    return np.stack([c * v[..., 0] - s * v[..., 1], s * v[..., 0] + c * v[..., 1]], -1)


def _cross2(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _reach_arc(g: LowDofGeometry, P, H):
    """The turns theta at which the planar arm reaches the wrist ``W = P - rot(theta) H`` (P, H
    (..., 2)): ``a_lo <= |theta - centre| <= a_hi``. Returns (centre, a_lo, a_hi, ok, shortfall, far):
    ``ok`` where some theta reaches, ``shortfall`` (m) how far the best theta leaves the wrist out of
    the elbow's reach (0 where ``ok``), ``far`` whether it is too far (else too near)."""
    lu, lf = g.l_upper, g.l_fore
    r_hi, r_lo = lu + lf, abs(lu - lf)
    nP, nH = np.linalg.norm(P, axis=-1), np.linalg.norm(H, axis=-1)
    centre = np.arctan2(P[..., 1], P[..., 0]) - np.arctan2(H[..., 1], H[..., 0])
    # |W|^2 = |P|^2 + |H|^2 - 2 |P| |H| cos(theta - centre): from |nP - nH| (theta = centre) to nP + nH
    den = 2.0 * nP * nH
    tiny = den <= g.tol * g.scale            # the wrist is (nearly) where it is for every theta
    safe = np.where(tiny, 1.0, den)
    c_lo = (nP * nP + nH * nH - r_hi * r_hi) / safe    # cos(theta - centre) >= c_lo: not too far
    c_hi = (nP * nP + nH * nH - r_lo * r_lo) / safe    # cos(theta - centre) <= c_hi: not too near
    a_lo = np.where(tiny, 0.0, np.arccos(np.clip(c_hi, -1.0, 1.0)))
    a_hi = np.where(tiny, math.pi, np.arccos(np.clip(c_lo, -1.0, 1.0)))
    too_far = np.abs(nP - nH) - r_hi
    too_near = r_lo - (nP + nH)
    shortfall = np.maximum(np.maximum(too_far, too_near), 0.0)
    return centre, a_lo, a_hi, shortfall <= g.tol, shortfall, too_far > too_near


def _turn_within_reach(g: LowDofGeometry, P, H, want):
    """The turn theta nearest ``want`` (...) at which the planar arm reaches ``P - rot(theta) H``:
    ``want`` itself where it reaches, else the nearer end of the arc of turns that do (the orientations
    in between are farther from the target's: the objective is a cosine of theta - want). Where no turn
    reaches, the one that brings the wrist nearest the elbow's reach. Returns (theta, ok, shortfall)."""
    centre, a_lo, a_hi, ok, short, far = _reach_arc(g, P, H)
    off = wrap_inplace(np.array(want - centre, dtype=float))
    side = np.where(off < 0, -1.0, 1.0)
    theta = centre + side * np.clip(np.abs(off), a_lo, a_hi)
    theta = np.where(ok, theta, np.where(far, centre, centre + math.pi))
    return theta, ok, short


def _elbow(g: LowDofGeometry, W, sx, free2):
    """Step 3: the planar arm to the wrist points W (..., 4, 2), the slots' elbow choice (up for
    even slots): (q2, phi3 = s3 q3, gap, stretched, folded, at axis 2). ``sx`` (..., 4) is the sign
    of "outward" along r0(q1): the side of axis 1 the slot's hand is on."""
    U, F = g.upper, g.fore
    lu, lf = g.l_upper, g.l_fore
    dist = np.linalg.norm(W, axis=-1)
    far, near = dist - (lu + lf), abs(lu - lf) - dist
    stretched = np.abs(far) <= g.tol
    folded = ~stretched & (np.abs(near) <= g.tol)
    A3, B3 = float(U @ F), float(U[1] * F[0] - U[0] * F[1])
    e = 0.5 * (dist * dist - lu * lu - lf * lf)
    cd = np.clip(e / (lu * lf), -1.0, 1.0)
    base = math.atan2(B3, A3)
    delta = np.arccos(cd)
    at_axis = dist <= g.tol

    def solve(phi3):
        arm = U + _rot2(phi3, np.broadcast_to(F, phi3.shape + (2,)))
        q2 = np.arctan2(W[..., 1], W[..., 0]) - np.arctan2(arm[..., 1], arm[..., 0])
        return np.where(at_axis, free2, q2)

    phi_a = base + delta
    q2_a = solve(phi_a)
    E = _rot2(q2_a, np.broadcast_to(U, q2_a.shape + (2,)))   # the elbow (axis 3)
    # the bend against the side of axis 1 the slot's hand is on (not of axis 2: a wrist passing over the
    # shoulder keeps its label, so that a branch stays one continuous arm shape)
    up_a = _cross2(W, E) * sx > 0        # the elbow towards +h1 from the line, the wrist outward
    want_up = _ELBOW * g.up > 0          # up in the world: towards g.up * h1
    phi3 = np.where(up_a == want_up, phi_a, base - delta)
    q2 = solve(phi3)
    return q2, phi3, np.maximum(far, near), stretched, folded, at_axis


def _assemble(g, q1, theta, q2, phi3, extra=None):
    """Joint vectors (N, 4, n) from the slots' q1, theta, q2, phi3 (and q5)."""
    s2, s3, s4 = g.s
    # turns about h: s2 q2 + s3 q3 + s4 q4 = theta with the planar angles taken about h
    q = [q1, s2 * q2, s3 * phi3, s4 * (theta - q2 - phi3)]
    if extra is not None:
        q.append(extra)
    return wrap_inplace(np.stack(q, -1))


def _least_over_waist(g: LowDofGeometry, v, d, hand, roots):
    """Targets out of reach: how far (m) the held point v (n, 3) (less o1; at the offset d (n,) along axis 2 in
    the arm's plane) is from every point the arm can put it at, and each side's nearest q1 (n, 2) (front,
    back): :func:`.inverse_pose_reach.least_over_q1` of the distance at a q1, hypot(z, shortfall), z the point's
    offset from the arm's plane there and shortfall how far its projection is from what the planar arm with
    the hand ``hand`` (n, 2) reaches (:func:`_reach_arc`). At the roots of z = 0 (the closed form's q1) that is
    the gap in the plane; a lateral offset d puts the nearest point off it."""
    from .inverse_pose_reach import least_over_q1

    A, B = v @ g.h, v @ g.r0

    def f(t, sel, root):
        i = slice(None) if sel is None else sel
        t = t.T                                               # (m, K)
        z = np.cos(t) * A[i, None] + np.sin(t) * B[i, None] - d[i, None]
        P = _in_plane(g, v[i], t)                             # (m, K, 2)
        short = _reach_arc(g, P, np.broadcast_to(hand[i, None], P.shape))[4]
        D = np.hypot(z, short).T                              # (K, m)
        return D if root is not None else D[:, None]

    least, q1 = least_over_q1(f, np.asarray(roots, dtype=float).T)
    return least, q1[:, 0].T


# -- position and pitch ----------------------------------------------------------------------------
def solve_pitch(g: LowDofGeometry, p, pitch, free, preferred: bool = False, _q1=None):
    """Every solution for tool points ``p`` (N, 3) with the approach direction at ``pitch`` (N,) rad
    from the horizontal (the plane across the waist axis; positive towards world up, as :func:`tool_pitch`).

    ``free`` (N, n) gives a free joint's value (q1 on the waist axis, q2 with the wrist on axis 2, q5
    the roll of a 5-joint arm). ``preferred``: the pitch is only preferred (a position alone, at
    :data:`DEFAULT_PITCH`): a slot whose arm reaches the point but not at that pitch takes the pitch
    nearest it that it can, and is valid. Returns ``q`` (N, 4, n) and a :class:`LowDofDiagnostics`.
    """
    N = p.shape[0]
    free = np.broadcast_to(np.asarray(free, dtype=float), (N, g.dof))
    pitch = np.broadcast_to(np.asarray(pitch, dtype=float), (N,))
    p0, hand = g.p0, np.broadcast_to(g.hand, (N, 2))
    d = np.full(N, g.d)
    roll = None
    if g.dof == 5:   # the roll turns the tool about axis 5: the tool point with q5 = free
        roll = free[:, 4]
        c, s = np.cos(roll), np.sin(roll)
        r = p0 - g.o5
        k = g.h5
        turned = (c[:, None] * (r - (r @ k) * k) + s[:, None] * np.cross(k, r)[None] + (r @ k) * k)
        tip = g.o5 + turned                               # (N, 3) the tool point at q = (0, 0, 0, 0, q5)
        d = (tip - g.o1) @ g.h
        hand = np.stack([(tip - g.o[3]) @ g.r0, (tip - g.o[3]) @ g.h1], -1)
    v = p - g.o1
    q1r, gap, on_axis = _waist(g, v, d, free[:, 0])
    if _q1 is not None:
        q1r = _q1
    q1 = q1r[:, _ROOT]                                    # (N, 4)
    P = _in_plane(g, v, q1)                               # (N, 4, 2): the tool point from axis 2
    out = _FRONT * g.front                                # the sign of "outward" along r0(q1) per slot
    a0 = math.atan2(float(g.approach @ g.h1), float(g.approach @ g.r0))
    # the approach direction in plane coordinates: (out cos(pitch), up sin(pitch))
    want = np.arctan2(g.up * np.sin(pitch)[:, None], out * np.cos(pitch)[:, None]) - a0
    H = np.broadcast_to(hand[:, None, :], P.shape)
    theta, reach, short = _turn_within_reach(g, P, H, want)
    W = P - _rot2(theta, H)
    q2, phi3, el_gap, stretched, folded, at2 = _elbow(g, W, np.broadcast_to(out, W.shape[:-1]), free[:, 1:2])
    q = _assemble(g, q1, theta, q2, phi3, None if roll is None else np.broadcast_to(roll[:, None], q1.shape))
    ang = np.abs(wrap_inplace(np.array(theta - want)))
    reached = np.arctan2(g.up * np.sin(theta + a0), out * np.cos(theta + a0))   # the pitch each slot takes
    pos_ok = (gap <= g.tol)[:, None] & reach & (el_gap <= g.tol)
    valid = pos_ok if preferred else pos_ok & (ang <= ANGLE_TOL)
    plane_gap = np.min(short, axis=-1)
    distance = np.zeros(N)
    far = np.flatnonzero(~pos_ok.any(-1))
    if far.size and _q1 is None:   # out of reach: the least over q1, and the slots at each side's nearest q1
        distance[far], q1n = _least_over_waist(g, v[far], d[far], hand[far], q1r[far])
        q[far] = solve_pitch(g, p[far], pitch[far], free[far], preferred, _q1=q1n)[0]
    return q, LowDofDiagnostics(
        family=g.family, target="pitch", dof=g.dof, valid=valid, position_ok=pos_ok, distance=distance,
        cylinder=gap > g.tol, cylinder_gap=gap, plane_gap=plane_gap, angle=ang, shift=np.zeros((N, 4)),
        pitch=pitch, pitch_reached=reached, on_axis=on_axis, stretched=stretched & pos_ok,
        folded=folded & pos_ok, q2_free=at2 & pos_ok, roll_free=g.dof == 5, free=free, tol=ANGLE_TOL,
        r_max=g.l_upper + g.l_fore, r_min=abs(g.l_upper - g.l_fore), preferred=preferred)


# -- full poses ------------------------------------------------------------------------------------
def _rotmat(k, t):
    """Rot(k, t) (..., 3, 3) for unit axes k (..., 3) (or one (3,)) and angles t (...)."""
    k = np.asarray(k, dtype=float)
    t = np.asarray(t, dtype=float)
    k = np.broadcast_to(k, t.shape + (3,))
    c, s = np.cos(t)[..., None, None], np.sin(t)[..., None, None]
    K = np.zeros(t.shape + (3, 3))
    K[..., 0, 1], K[..., 0, 2], K[..., 1, 2] = -k[..., 2], k[..., 1], -k[..., 0]
    K[..., 1, 0], K[..., 2, 0], K[..., 2, 1] = k[..., 2], -k[..., 1], k[..., 0]
    kk = k[..., :, None] * k[..., None, :]
    return c * np.eye(3) + s * K + (1.0 - c) * kk


def _vee(M):
    """(M - M^T) as the vector (..., 3) it is the cross-product matrix of, times 2 for a rotation's sine."""
    return np.stack([M[..., 2, 1] - M[..., 1, 2], M[..., 0, 2] - M[..., 2, 0], M[..., 1, 0] - M[..., 0, 1]], -1)


def rotation_angle(E):
    """The angle (rad) of rotations E (..., 3, 3), by atan2 (accurate near 0 and pi)."""
    return np.arctan2(0.5 * np.linalg.norm(_vee(E), axis=-1), 0.5 * (np.trace(E, axis1=-2, axis2=-1) - 1.0))


def _best_turn(k, M):
    """The angle t of the turn Rot(k, t) nearest the rotation M (..., 3, 3) about the fixed unit axis
    k: the maximum of trace(Rot(k, t)^T M) = a cos t + b sin t + const."""
    kMk = np.einsum("i,...ij,j->...", k, M, k)
    a = np.trace(M, axis1=-2, axis2=-1) - kMk
    b = _vee(M) @ k
    return np.arctan2(b, a)


def solve_pose(g: LowDofGeometry, T, free, _q1=None):
    """Every solution for tool poses ``T`` (N, 4, 4), or the closest pose the arm can take there.

    The tool point (5 joints: the point of axis 5 nearest it) is held; where the orientation cannot
    be held exactly each slot takes the orientation nearest the target's that its arm branch reaches
    there (``angle``), and is not valid. ``free`` (N, n): values of free joints. Returns ``q`` (N, 4, n)
    and a :class:`LowDofDiagnostics`.
    """
    N = T.shape[0]
    free = np.broadcast_to(np.asarray(free, dtype=float), (N, g.dof))
    Rt, pt = T[:, :3, :3], T[:, :3, 3]
    RR0 = Rt @ g.R0.T                                     # the turn the joints make, Rot1 Rot(h, theta) [Rot5]
    shift = np.zeros((N, 4))
    if g.dof == 4:
        x, off, K = pt, np.full(N, g.d), g.hand
    else:
        x = pt + RR0 @ (g.o5 - g.p0)                      # the point of axis 5 held
        off, K = np.full(N, g.d5), g.roll_hand
    v = x - g.o1
    q1r, gap, on_axis = _waist(g, v, off, free[:, 0])
    if _q1 is not None:
        q1r = _q1
    q1 = q1r[:, _ROOT]
    P = _in_plane(g, v, q1)
    H = np.broadcast_to(K, P.shape)
    R1t = _rotmat(g.h1, -q1)                               # (N, 4, 3, 3) the waist undone
    if g.dof == 4:
        Mp = R1t @ RR0[:, None]                            # must be Rot(h, theta)
        want = _best_turn(g.h, Mp)
        theta, reach, short = _turn_within_reach(g, P, H, want)
        ang = rotation_angle(np.swapaxes(_rotmat(g.h, theta), -1, -2) @ Mp)
        q5 = None
    else:
        u = RR0 @ g.h5                                     # axis 5 as the target has it (N, 3)
        ul = np.einsum("skij,sj->ski", R1t, u)             # ... with the waist undone (N, 4, 3)
        b0 = math.atan2(float(g.h5 @ g.h1), float(g.h5 @ g.r0))
        want = np.arctan2(ul @ g.h1, ul @ g.r0) - b0       # turns axis 5 to u's shadow on the plane
        theta, reach, short = _turn_within_reach(g, P, H, want)
        c, s = np.cos(theta + b0), np.sin(theta + b0)
        wl = c[..., None] * g.r0 + s[..., None] * g.h1     # axis 5 reached (waist undone)
        axis = np.cross(ul, wl)
        sin_a = np.linalg.norm(axis, axis=-1)
        ang = np.arctan2(sin_a, np.einsum("...i,...i->...", ul, wl))
        axis = np.where((sin_a > 1e-300)[..., None], axis / np.where(sin_a > 1e-300, sin_a, 1.0)[..., None], g.h)
        C = _rotmat(axis, ang)                             # the least turn taking ul onto wl
        # the rest is the roll: Rot(h5, q5) = Rot(h, theta)^T C R1^T R R0^T
        Rest = np.swapaxes(_rotmat(g.h, theta), -1, -2) @ C @ R1t @ RR0[:, None]
        q5 = _best_turn(g.h5, Rest)
        if not g.tool_on_roll:   # the tool point turns with the correction about the held point
            arm = np.einsum("skij,sj->ski", R1t, RR0 @ (g.p0 - g.o5))
            shift = np.linalg.norm(np.einsum("...ij,...j->...i", C, arm) - arm, axis=-1)
    W = P - _rot2(theta, H)
    out = np.broadcast_to(_FRONT * g.front, W.shape[:-1])
    q2, phi3, el_gap, stretched, folded, at2 = _elbow(g, W, out, free[:, 1:2])
    q = _assemble(g, q1, theta, q2, phi3, q5)
    pos_ok = (gap <= g.tol)[:, None] & reach & (el_gap <= g.tol)
    valid = pos_ok & (ang <= ANGLE_TOL)
    plane_gap = np.min(short, axis=-1)
    distance = np.zeros(N)
    far = np.flatnonzero(~pos_ok.any(-1))
    if far.size and _q1 is None:   # out of reach: the least over q1, and the slots at each side's nearest q1
        distance[far], q1n = _least_over_waist(g, v[far], off[far], np.broadcast_to(K, (N, 2))[far], q1r[far])
        q[far] = solve_pose(g, T[far], free[far], _q1=q1n)[0]
    return q, LowDofDiagnostics(
        family=g.family, target="pose", dof=g.dof, valid=valid, position_ok=pos_ok, distance=distance,
        cylinder=gap > g.tol, cylinder_gap=gap, plane_gap=plane_gap, angle=ang, shift=shift, pitch=None,
        pitch_reached=None, on_axis=on_axis, stretched=stretched & pos_ok, folded=folded & pos_ok,
        q2_free=at2 & pos_ok, roll_free=False, free=free, tol=ANGLE_TOL, r_max=g.l_upper + g.l_fore,
        r_min=abs(g.l_upper - g.l_fore))


# -- what the result says --------------------------------------------------------------------------
def closest_slot(d: LowDofDiagnostics) -> np.ndarray:
    """(N,) the slot nearest the target: valid first, then the arm reaching the point with the
    smallest orientation distance."""
    score = np.where(d.position_ok, d.angle, np.inf)
    first = np.argmax(score <= np.min(score, -1, keepdims=True) + 1e-12, -1)   # ties (by rounding): the first
    return np.where(d.valid.any(-1), np.argmax(d.valid, -1), first)


def reasons(d: LowDofDiagnostics) -> np.ndarray:
    """The ``reason`` line (object array of str, (N,)) of each target."""
    from .inverse_analytic import BRANCHES

    N = d.valid.shape[0]
    out = np.full(N, "", dtype=object)
    best = closest_slot(d)
    free = np.broadcast_to(d.free, (N, d.dof))
    point = ("the point of axis 5 nearest the tool point" if d.dof == 5 and d.target == "pose"
             else "the tool point")
    held = f"{point} held, the orientation turned the least"
    if d.dof == 3:
        held = "the tool point fixes all three joints"
    for i in range(N):
        parts = []
        any_valid, any_pos = bool(d.valid[i].any()), bool(d.position_ok[i].any())
        if not any_pos and d.position_reason is not None:
            parts.append(str(d.position_reason[i]))
        elif not any_pos:
            if d.cylinder[i]:
                parts.append(f"out of reach by {d.distance[i]:.4g} m: {point} is inside the cylinder that the "
                             "lateral offset along axis 2 leaves around axis 1")
            else:
                parts.append(f"out of reach by {d.distance[i]:.4g} m: {point} is beyond what the arm reaches "
                             f"(upper arm and forearm {d.r_max:.4g} m stretched, with the hand)")
            if d.dof > 3:
                parts.append(NEAREST_SLOTS)
        elif not any_valid:
            k = int(best[i])
            if d.target == "pitch":
                got = math.degrees(float(d.pitch_reached[i, k]))
                parts.append(f"not reachable with this pitch: the nearest pitch the hand can take at this point is "
                             f"{got:.4g} deg ({BRANCHES[k]}), {math.degrees(float(d.angle[i, k])):.4g} deg away")
            else:
                parts.append(f"not reachable with this orientation: the closest pose is "
                             f"{math.degrees(float(d.angle[i, k])):.4g} deg / {1e3 * float(d.shift[i, k]):.4g} mm "
                             f"away ({BRANCHES[k]}; {held})")
        if any_valid:
            if d.on_axis[i]:
                parts.append(f"on the waist axis: q1 is free, set to {free[i, 0]:.4g} (front and back branches "
                             "coincide)")
            if (d.stretched[i] & d.valid[i]).any():
                parts.append("on the workspace boundary: arm stretched, elbow branches coincide")
            if (d.folded[i] & d.valid[i]).any():
                parts.append("on the workspace boundary: arm folded, elbow branches coincide")
            if (d.q2_free[i] & d.valid[i]).any():
                parts.append(f"the wrist is on axis 2: q2 is free, set to {free[i, 1]:.4g}")
        out[i] = "; ".join(parts)
    return out


def notes(d: LowDofDiagnostics) -> np.ndarray:
    """The ``note`` (object array of str, (N,)): a position alone solved at the default pitch (which
    pitch each branch took), a 5-joint arm given a pitch has its roll free."""
    N = d.valid.shape[0]
    out = np.full(N, "", dtype=object)
    if d.preferred:
        for i in range(N):
            out[i] = _preferred_note(d, i)
    if d.roll_free:
        q5 = np.broadcast_to(d.free, (N, d.dof))[:, 4]
        # a position alone has no q0 (with one it is the redundant arm's nearest solution): its roll is 0
        choose = ("give a pitch with q0, or a full pose, to choose it"
                  if d.preferred else "q0's q5, or 0; give a full pose to choose it")
        for i in range(N):
            roll = (f"the wrist roll (q5) turns the tool about its approach direction, so a pitch leaves it free: "
                    f"set to {q5[i]:.4g} ({choose})")
            out[i] = f"{out[i]}; {roll}" if out[i] else roll
    return out


def _preferred_note(d: LowDofDiagnostics, i: int) -> str:
    """The note of a position alone at :data:`DEFAULT_PITCH`: the pitch each branch took, and that it
    is one of a family ("" where no slot reaches the point: the reason says why)."""
    from .inverse_analytic import BRANCHES

    ok = np.flatnonzero(d.valid[i])
    if ok.size == 0:
        return ""
    down = f"{math.degrees(DEFAULT_PITCH):.4g} deg"
    family = "; the arm's solutions for a point form a family over the pitch, these are the closed form's at it"
    off = [k for k in ok if d.angle[i, k] > ANGLE_TOL]
    if not off:
        return f"a position alone: solved at the default tool pitch, {down} (pointing straight down){family}"
    took = [f"{math.degrees(float(d.pitch_reached[i, k])):.4g} deg" for k in ok]
    took = took[0] if len(set(took)) == 1 else ", ".join(f"{BRANCHES[k]} {t}" for k, t in zip(ok, took, strict=True))
    return (f"a position alone: solved at the tool pitch nearest the default, {down} (pointing straight down), "
            f"that the arm can take here, {took}{family}")


def tool_pitch(robot, q):
    """The pitch (rad) of the tool at joint values ``q`` (..., n), from forward kinematics: the angle
    of the approach direction from the plane across the waist axis (axis 1), positive towards world up
    (the waist axis's direction with z >= 0), on the side of the tool point away from the waist axis
    (0 pointing straight out, -pi/2 straight down, up to pi pointing back over axis 1). Shape (...,).

    The approach direction is that of docs/conventions.md: for a 4- or 5-joint pitch arm the tool's z
    axis across the pitch axes (else its x axis); for an arm of 6 or more joints the tool's z axis.
    Raises InputError for an arm with fewer joints that is not a pitch arm.
    """
    from ..errors import InputError
    from ._input import joint_array
    from .forward import fk
    from .inverse_pose_geometry import zero_pose_axes

    g = robot.ik_geometry.lowdof
    if g is not None and g.approach is not None:
        axis, h1, o1 = g.approach_axis, g.up * g.h1, g.o1
    elif g is None and robot.dof >= 6:
        h, o, _ = zero_pose_axes(robot)
        axis, h1, o1 = "z", (h[0] if h[0][2] >= 0 else -h[0]), o[0]
    else:
        why = robot.ik_geometry.why_not_lowdof if g is None else g.why_no_pitch
        raise InputError(f"the tool's pitch is not defined for this arm: {why}")
    T = fk(robot, joint_array(robot, q, "q"))
    a = T[..., :3, 2] if axis == "z" else T[..., :3, 0]
    rise = a @ h1
    flat = a - rise[..., None] * h1
    v = T[..., :3, 3] - o1
    v = v - (v @ h1)[..., None] * h1
    out = np.where(np.einsum("...i,...i->...", flat, v) < 0, -1.0, 1.0)
    return np.arctan2(rise, out * np.linalg.norm(flat, axis=-1))


def position_arm_pose(robot, q, diag, T):
    """A tool pose on a 3-joint waist-shoulder-elbow arm: the position closed form's four solutions
    ``q`` (N, 4, 3) (its diagnostics ``diag``) for the tool points of ``T`` (N, 4, 4) fix the arm, so
    each slot's orientation is what it is; a slot holds the pose where it turns the tool to within
    :data:`ANGLE_TOL` of the target's. Where none does, the slots are the closest poses with the tool
    point held (there is no other way to hold it). Returns a :class:`LowDofDiagnostics`."""
    from .forward import fk
    from .inverse_reasons import reasons as position_reasons

    N = q.shape[0]
    R = fk(robot, q)[..., :3, :3]
    ang = rotation_angle(np.swapaxes(T[:, None, :3, :3], -1, -2) @ R)
    reach = np.broadcast_to(np.asarray(diag.reachable).reshape(N, 1), (N, 4))
    flags = lambda x: np.broadcast_to(np.asarray(x).reshape(N, 1), (N, 4)) & reach  # noqa: E731
    free = np.zeros((N, 3))
    free[:, 0], free[:, 1] = np.broadcast_to(diag.q1_free, (N,)), np.broadcast_to(diag.q2_free, (N,))
    g = diag.geom
    return LowDofDiagnostics(
        family="waist-shoulder-elbow", target="pose", dof=3, valid=reach & (ang <= ANGLE_TOL), position_ok=reach,
        distance=np.asarray(diag.distance, dtype=float).reshape(N), cylinder=np.zeros(N, bool),
        cylinder_gap=np.zeros(N), plane_gap=np.zeros(N), angle=ang, shift=np.zeros((N, 4)), pitch=None,
        pitch_reached=None, on_axis=np.asarray(diag.waist_axis).reshape(N), stretched=flags(diag.stretched),
        folded=flags(diag.folded), q2_free=flags(diag.shoulder_free), roll_free=False, free=free, tol=ANGLE_TOL,
        r_max=g.r_max, r_min=g.r_min, position_reason=position_reasons(diag, (N,)))
