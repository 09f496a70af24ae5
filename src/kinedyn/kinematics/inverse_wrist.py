"""Closed-form inverse kinematics of a 6-joint arm with a spherical wrist (the PUMA 560's layout).

The first three joints are a waist-shoulder-elbow arm (see :mod:`.inverse_analytic`) and the axes of
joints 4, 5 and 6 meet in one point, the wrist centre. The wrist centre is fixed in the tool frame,
so a tool pose fixes it in the world: the arm's closed form places it (four branches), and the
wrist's three angles then turn frame 3 into the tool's orientation (two solutions, "noflip" and
"flip"), eight solutions in all.

The wrist's rotation from frame 3 (the frame that moves with joint 3) to the tool frame is

    R_3_tool = A Rz(q4) B Rz(q5) C Rz(q6) D

with constant rotations A, B, C, D from the DH rows 4-6 (twists, theta and joint offsets) and the
tool. Writing M = A^T R_3^T R_target D^T, the third column of M fixes q5 (an equation
P cos q5 + Q sin q5 = R, two roots), then q4 (an angle in the plane of axis 4) and q6 (what is
left). The wrist is singular when axes 4 and 6 line up: only q4 + q6 (or q4 - q6) is then fixed,
q4 is set to the free value and flip and noflip coincide.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .inverse_analytic import (
    BRANCHES,
    FamilyGeometry,
    NotInFamilyError,
    family_geometry,
    memo_per_robot,
    wrap_inplace,
)

WRIST_LABELS = ("noflip", "flip")
#: Slot labels of the spherical-wrist closed form: each arm branch, then each wrist solution.
WRIST_BRANCHES = tuple(f"{arm}-{w}" for arm in BRANCHES for w in WRIST_LABELS)

_SINGULAR = 1e-7  # |sin| of the angle between axes 4 and 6 below which the wrist counts as singular
_EXACT = 1e-13  # the same for a right-angle wrist, whose q5 is exact (q4 then stays accurate much closer)


@dataclass(frozen=True, eq=False)
class WristGeometry:
    """What the spherical-wrist closed form needs, worked out once per robot."""

    arm: object            # Robot: joints 1-3 with the wrist centre as its tool point
    arm_geom: FamilyGeometry
    center_in_tool: np.ndarray   # (3,) the wrist centre in the tool frame
    A: np.ndarray          # (3, 3) constant rotations of R_3_tool = A Rz(q4) B Rz(q5) C Rz(q6) D
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    arm_rot: tuple = ()    # (R_base, [pre_i], [post_i]) as lists, for frame 3's rotation in floats
    one: dict = None       # the constants of the one-pose path, as floats (see solve_one)
    orthogonal: bool = False  # right-angle twists: cos q5' = u_z exactly, so q5 by atan2 (full precision)


_MEMO: dict[int, tuple] = {}


def wrist_geometry(robot) -> WristGeometry:
    """The spherical-wrist geometry of ``robot`` (memoised per Robot object, which never changes).

    Raises
    ------
    NotInFamilyError (a ValueError)
        When the arm is not a waist-shoulder-elbow arm with a spherical wrist; the message says why.
    """
    return memo_per_robot(_MEMO, robot, _compute)


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _compute(robot) -> WristGeometry:
    from ..model import Robot
    from .forward import fk_frames

    why = ("the closed form for tool poses needs 6 revolute joints: a waist-shoulder-elbow arm and a "
           "spherical wrist (axes 4, 5 and 6 meeting in one point)")
    if robot.dof != 6:
        raise NotInFamilyError(f"{why}; this arm has {robot.dof} joints")
    if not bool(np.all(robot.revolute)):
        raise NotInFamilyError(f"{why}; this arm's joints are {', '.join(lk.joint for lk in robot.links)}")
    # The three wrist axes in a few poses: the point nearest to all three, and how near it is.
    rng = np.random.default_rng(0)
    q = rng.uniform(-math.pi, math.pi, (4, 6))
    F = fk_frames(robot, q)
    idx = [4, 5, 6] if robot.convention == "mdh" else [3, 4, 5]  # the frame whose z is joint i's axis
    axes = F[:, idx]  # (4, 3, 4, 4)
    z = axes[..., :3, 2]
    o = axes[..., :3, 3]
    size = max(robot.reach, 1e-300)
    centers = []
    for k in range(q.shape[0]):
        # least squares: sum over the axes of |(I - z z^T)(c - o)|^2
        P = np.eye(3)[None] - z[k][:, :, None] * z[k][:, None, :]
        c = np.linalg.lstsq(P.sum(0), np.einsum("aij,aj->i", P, o[k]), rcond=None)[0]
        miss = max(float(np.linalg.norm(P[a] @ (c - o[k, a]))) for a in range(3))
        if miss > 1e-9 * size or abs(float(z[k, 0] @ z[k, 1])) > 1 - 1e-9 or abs(float(z[k, 1] @ z[k, 2])) > 1 - 1e-9:
            raise NotInFamilyError(f"{why}; here axes 4, 5 and 6 do not meet in one point"
                                   + (f" (they miss it by {miss:.3g} m)" if miss > 1e-9 * size else
                                      " (two neighbouring wrist axes are parallel)"))
        centers.append(c)
    centers = np.array(centers)
    T3, Tt = F[:, 3], F[:, -1]
    in3 = np.einsum("kji,kj->ki", T3[:, :3, :3], centers - T3[:, :3, 3])
    in_tool = np.einsum("kji,kj->ki", Tt[:, :3, :3], centers - Tt[:, :3, 3])
    if np.ptp(in3, axis=0).max() > 1e-9 * size or np.ptp(in_tool, axis=0).max() > 1e-9 * size:
        raise NotInFamilyError(f"{why}; here the wrist centre moves with the wrist joints")
    tool = np.eye(4)
    tool[:3, 3] = in3[0]
    arm = Robot(links=tuple(robot.links[:3]), convention=robot.convention, tool=tool, base=robot.T_world_base,
                name=f"{robot.name} (arm to the wrist centre)")
    try:
        arm_geom = family_geometry(arm)
    except NotInFamilyError as exc:
        raise NotInFamilyError(f"{why}; joints 1-3: {exc}") from None
    rows = robot.links[3:]
    c = [lk.theta + lk.offset for lk in rows]
    Rt = np.asarray(robot.T_tool, dtype=float)[:3, :3]
    if robot.convention == "mdh":  # row i: Rx(alpha_i) Rz(theta_i + q_i) (rotation parts)
        A, B, C = (_rx(lk.alpha) @ _rz(ci) for lk, ci in zip(rows, c, strict=True))
        D = Rt
    else:  # standard DH row i: Rz(theta_i + q_i) Rx(alpha_i)
        A = _rz(c[0])
        B = _rx(rows[0].alpha) @ _rz(c[1])
        C = _rx(rows[1].alpha) @ _rz(c[2])
        D = _rx(rows[2].alpha) @ Rt
    # for the one-pose path: frame 3's rotation as R_base E1 Rz(q1) F1 E2 Rz(q2) F2 E3 Rz(q3) F3
    if robot.convention == "mdh":
        pre = [_rx(lk.alpha) @ _rz(lk.theta + lk.offset) for lk in robot.links[:3]]
        post = [np.eye(3)] * 3
    else:
        pre = [_rz(lk.theta + lk.offset) for lk in robot.links[:3]]
        post = [_rx(lk.alpha) for lk in robot.links[:3]]
    geom = WristGeometry(arm=arm, arm_geom=arm_geom, center_in_tool=in_tool[0], A=A, B=B, C=C, D=D,
                         arm_rot=(np.asarray(robot.T_world_base, dtype=float)[:3, :3].tolist(),
                                  [m.tolist() for m in pre], [m.tolist() for m in post]))
    _check_decomposition(robot, geom, F, q)
    v, w = C[:, 2], B[2, :]
    rho = math.hypot(w[0] * v[0] + w[1] * v[1], w[1] * v[0] - w[0] * v[1])
    object.__setattr__(geom, "orthogonal", abs(w[2] * v[2]) < 1e-12 and abs(rho - 1.0) < 1e-12)
    object.__setattr__(geom, "one", _one_pose_constants(geom))
    return geom


def _check_decomposition(robot, geom, F, q) -> None:
    """R_3_tool = A Rz(q4) B Rz(q5) C Rz(q6) D in the sampled poses (a guard on the algebra above)."""
    for k in range(q.shape[0]):
        R = geom.A @ _rz(q[k, 3]) @ geom.B @ _rz(q[k, 4]) @ geom.C @ _rz(q[k, 5]) @ geom.D
        R36 = F[k, 3, :3, :3].T @ F[k, -1, :3, :3]
        if np.max(np.abs(R - R36)) > 1e-9:  # pragma: no cover - would be a bug, not a user error
            raise NotInFamilyError("internal: the wrist rotation does not factor as expected")


def solve(geom: WristGeometry, T, q0=None):
    """Every solution for tool poses ``T`` (N, 4, 4).

    Returns ``q`` (N, 8, 6) in :data:`WRIST_BRANCHES` order, the arm's IK solutions (for its
    diagnostics and reasons), ``wrist_ok`` (N, 8) (the wrist can turn frame 3 into the target
    orientation: always for a wrist with right-angle twists) and ``wrist_singular`` (N, 8).
    """
    from .forward import fk_frames
    from .inverse import ik

    N = T.shape[0]
    R, p = T[:, :3, :3], T[:, :3, 3]
    center = p + np.einsum("nij,j->ni", R, geom.center_in_tool)
    q0b = None if q0 is None else np.broadcast_to(q0, (N, 6))
    arm_sol = ik(geom.arm, center, q0=None if q0b is None else q0b[:, :3])
    q123 = np.asarray(arm_sol.q)  # (N, 4, 3)
    R3 = fk_frames(geom.arm, q123)[:, :, 3, :3, :3]  # (N, 4, 3, 3)
    M = np.swapaxes(R3 @ geom.A, -1, -2) @ (R @ geom.D.T)[:, None]  # A^T R3^T R D^T
    u = M[..., :, 2]  # (N, 4, 3): M z
    v = geom.C[:, 2]  # C z
    w = geom.B[2, :]  # B^T z
    P = w[0] * v[0] + w[1] * v[1]
    Q = w[1] * v[0] - w[0] * v[1]
    rho = math.hypot(P, Q)
    phi = math.atan2(Q, P)
    cos_d = (u[..., 2] - w[2] * v[2]) / rho
    if geom.orthogonal:  # cos(delta) = u_z and sin(delta) = |u_xy|: exact also next to the singularity
        wrist_ok = np.ones(cos_d.shape, dtype=bool)
        delta = np.arctan2(np.hypot(u[..., 0], u[..., 1]), u[..., 2])
    else:
        wrist_ok = np.abs(cos_d) <= 1 + 1e-10
        delta = np.arccos(np.clip(cos_d, -1.0, 1.0))
    tiny = _EXACT if geom.orthogonal else _SINGULAR
    free4 = 0.0 if q0b is None else q0b[:, 3][:, None]
    out = np.empty((N, 4, 2, 6))
    singular = np.zeros((N, 4, 2), dtype=bool)
    for j, sign in enumerate((-1.0, 1.0)):  # noflip: q5 = phi - delta, flip: phi + delta
        q5 = phi + sign * delta
        c5, s5 = np.cos(q5), np.sin(q5)
        Rz5v = np.stack([v[0] * c5 - v[1] * s5, v[0] * s5 + v[1] * c5, np.full_like(c5, v[2])], axis=-1)
        y = Rz5v @ geom.B.T  # axis 6 in the frame after Rz(q4)
        sing = np.hypot(y[..., 0], y[..., 1]) < tiny  # axis 6 along axis 4
        q4 = np.where(sing, free4, np.arctan2(u[..., 1], u[..., 0]) - np.arctan2(y[..., 1], y[..., 0]))
        # q6 from what is left: Rz(q6) = (Rz(q4) B Rz(q5) C)^T M
        c4, s4 = np.cos(q4), np.sin(q4)
        Rz4 = _rz_batch(c4, s4)
        Rz5 = _rz_batch(c5, s5)
        K = np.swapaxes(Rz4 @ geom.B @ Rz5 @ geom.C, -1, -2) @ M
        q6 = np.arctan2(K[..., 1, 0], K[..., 0, 0])
        out[:, :, j, :3] = q123
        out[:, :, j, 3], out[:, :, j, 4], out[:, :, j, 5] = q4, q5, q6
        singular[:, :, j] = sing
    out[..., 3:] = wrap_inplace(out[..., 3:].copy())
    return (out.reshape(N, 8, 6), arm_sol, np.repeat(wrist_ok, 2, axis=1),
            singular.reshape(N, 8))


def _rz_batch(c, s):
    out = np.zeros(c.shape + (3, 3))
    out[..., 0, 0], out[..., 0, 1] = c, -s
    out[..., 1, 0], out[..., 1, 1] = s, c
    out[..., 2, 2] = 1.0
    return out


# -- one pose in Python floats (a single ik call), the same formulas -----------------------------
def _mv(a, x):
    return [a[0][0] * x[0] + a[0][1] * x[1] + a[0][2] * x[2], a[1][0] * x[0] + a[1][1] * x[1] + a[1][2] * x[2],
            a[2][0] * x[0] + a[2][1] * x[1] + a[2][2] * x[2]]


def _rzv(c, s, x):
    return [c * x[0] - s * x[1], s * x[0] + c * x[1], x[2]]


def _one_pose_constants(geom: WristGeometry) -> dict:
    """R_3^T x = L3 Rz(-q3) L2 Rz(-q2) L1 Rz(-q1) L0 x, with A^T folded into L3; and the wrist's
    constant vectors (see :func:`solve`)."""
    Rb, pre, post = (np.asarray(m, dtype=float) for m in geom.arm_rot)
    L0 = pre[0].T @ Rb.T
    L1 = pre[1].T @ post[0].T
    L2 = pre[2].T @ post[1].T
    L3 = geom.A.T @ post[2].T
    v, w = geom.C[:, 2], geom.B[2, :]
    P, Q = w[0] * v[0] + w[1] * v[1], w[1] * v[0] - w[0] * v[1]
    return {"L": [m.tolist() for m in (L0, L1, L2, L3)], "Dt": geom.D.T.tolist(), "B": geom.B.tolist(),
            "C0": geom.C[:, 0].tolist(), "C1": geom.C[:, 1].tolist(), "v": v.tolist(), "wz_vz": float(w[2] * v[2]),
            "rho": math.hypot(P, Q), "phi": math.atan2(Q, P), "c": geom.center_in_tool.tolist(),
            "orthogonal": abs(w[2] * v[2]) < 1e-12 and abs(math.hypot(P, Q) - 1.0) < 1e-12}


def solve_one(geom: WristGeometry, T):
    """The eight solutions for one pose ``T`` (4, 4) as a list of 8 lists, or None when the pose
    needs the batch path (a flagged arm case, a singular wrist, an orientation the wrist cannot
    reach)."""
    from . import inverse_analytic as _an

    k = geom.one
    R = [[float(T[i][j]) for j in range(3)] for i in range(3)]
    c = k["c"]
    center = [R[i][0] * c[0] + R[i][1] * c[1] + R[i][2] * c[2] + float(T[i][3]) for i in range(3)]
    arms = _an.solve_one(geom.arm_geom, *center)
    if arms is None:
        return None
    Dt = k["Dt"]
    g0 = _mv(R, [Dt[0][0], Dt[1][0], Dt[2][0]])  # columns 0 and 2 of R D^T
    g2 = _mv(R, [Dt[0][2], Dt[1][2], Dt[2][2]])
    L0, L1, L2, L3 = k["L"]
    B, C0, C1, v = k["B"], k["C0"], k["C1"], k["v"]
    rho, phi, wz_vz = k["rho"], k["phi"], k["wz_vz"]
    out = []
    for q1, q2, q3 in arms:
        c1, s1, c2, s2, c3, s3 = math.cos(q1), math.sin(q1), math.cos(q2), math.sin(q2), math.cos(q3), math.sin(q3)
        m0, u = _mv(L0, g0), _mv(L0, g2)
        m0, u = _mv(L1, _rzv(c1, -s1, m0)), _mv(L1, _rzv(c1, -s1, u))
        m0, u = _mv(L2, _rzv(c2, -s2, m0)), _mv(L2, _rzv(c2, -s2, u))
        m0, u = _mv(L3, _rzv(c3, -s3, m0)), _mv(L3, _rzv(c3, -s3, u))  # columns 0 and 2 of M
        if k["orthogonal"]:
            delta = math.atan2(math.hypot(u[0], u[1]), u[2])
            if delta < 1e-6 or delta > math.pi - 1e-6:  # next to the singularity: the batch path says so
                return None
        else:
            cos_d = (u[2] - wz_vz) / rho
            if abs(cos_d) > 1 - 1e-12:  # singular wrist, or out of its reach: the batch path says so
                return None
            delta = math.acos(cos_d)
        for sign in (-1.0, 1.0):  # noflip, flip
            q5 = phi + sign * delta
            c5, s5 = math.cos(q5), math.sin(q5)
            y = _mv(B, _rzv(c5, s5, v))
            if math.hypot(y[0], y[1]) < _SINGULAR:
                return None
            q4 = math.atan2(u[1], u[0]) - math.atan2(y[1], y[0])
            c4, s4 = math.cos(q4), math.sin(q4)
            x0 = _rzv(c4, s4, _mv(B, _rzv(c5, s5, C0)))  # columns 0 and 1 of Rz(q4) B Rz(q5) C
            x1 = _rzv(c4, s4, _mv(B, _rzv(c5, s5, C1)))
            q6 = math.atan2(x1[0] * m0[0] + x1[1] * m0[1] + x1[2] * m0[2],
                            x0[0] * m0[0] + x0[1] * m0[1] + x0[2] * m0[2])
            out.append([q1, q2, q3, _an._wrap1(q4), _an._wrap1(q5), _an._wrap1(q6)])
    return out
