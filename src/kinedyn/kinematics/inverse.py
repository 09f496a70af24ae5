"""Inverse kinematics: every joint solution that puts the tool point (or the tool frame) on a target.

``ik(robot, target)`` picks, from the arm's geometry (``robot.ik_geometry``), a closed form where
there is one:

* positions, waist-shoulder-elbow arms (3 joints): :mod:`.inverse_analytic`, four branches;
* poses, 6R arms with a spherical wrist after parallel axes 2 and 3 (the PUMA 560 and the "OPW"
  industrial arms with shoulder offsets) or with three parallel axes 2-4 (Universal Robots):
  :mod:`.inverse_pose`, eight branches (one pose in plain floats: :mod:`.inverse_pose_one`);

and otherwise a multi-start damped least-squares solver (:mod:`.inverse_numeric`) that keeps
starting until a round of starts finds nothing new (:mod:`.inverse_numeric_solutions` turns it into a
result). All return an :class:`IKSolutions`
(:mod:`.inverse_result`); :mod:`.inverse_reasons` writes its ``reason`` lines.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import operator

import numpy as np

from .._batch import chunks
from .._checks import MODEL_BOUND
from ..errors import InputError
from . import inverse_analytic as _an
from . import inverse_lm as _lm
from . import inverse_lowdof as _lo
from . import inverse_numeric as _nu
from . import inverse_pose as _po
from . import inverse_pose_one as _po1
from ._input import joint_array
from .inverse_analytic import BRANCHES, NotInFamilyError, canonical_branch
from .inverse_geometry import IKGeometry
from .inverse_numeric_solutions import ik_numeric
from .inverse_result import IKSolutions, angle_rule_few, limit_bounds

METHODS = ("auto", "analytic", "numeric")
#: The largest target coordinate, m: far beyond any arm (MODEL_BOUND per length) and far below the 1.3e154
#: whose square overflows.
TARGET_BOUND = 1e50

# ---------------------------------------------------------------------------------------------
def nearest_turn(robot, q, q_ref):
    """``q`` with each revolute angle moved by whole turns (2 pi) to lie nearest ``q_ref``.

    The same arm pose, reached the short way: IK answers are in (-pi, pi], so a motion planned
    between two of them as they are can swing a joint the long way round (e.g. 3.10 to -2.14 rad
    is -5.24 rad of travel where +1.04 rad does). A shift that would leave the joint's limits is
    not made; prismatic joints are left as they are.

    Parameters
    ----------
    robot : Robot
    q, q_ref : array_like, shape (..., n)
        Broadcast against each other.

    Returns
    -------
    ndarray, shape (..., n)
    """
    q = joint_array(robot, q, "q")
    q_ref = joint_array(robot, q_ref, "q_ref")
    rev = np.asarray(robot.revolute)
    lim = np.asarray(robot.joint_limits, dtype=float)
    shifted = q + 2 * math.pi * np.round((q_ref - q) / (2 * math.pi))
    inside = (shifted >= lim[:, 0] - 1e-12) & (shifted <= lim[:, 1] + 1e-12)
    return np.where(rev & inside, shifted, np.broadcast_to(q, shifted.shape))


def _parse_target(target):
    try:
        arr = np.asarray(target, dtype=float)
    except (TypeError, ValueError):
        raise InputError("target must be a position of shape (..., 3) or a pose of shape (..., 4, 4), "
                         f"got {target!r}") from None
    if arr.ndim >= 2 and arr.shape[-2:] == (4, 4):
        pose = True
    elif arr.ndim >= 1 and arr.shape[-1] == 3:
        pose = False
    else:
        raise InputError("target must be a position of shape (..., 3) or a pose of shape (..., 4, 4), "
                         f"got shape {arr.shape}")
    if arr.size:
        # min and max find a NaN, an infinity and the largest magnitude without a temporary the size of arr
        lo, hi = float(arr.min()), float(arr.max())
        if not (math.isfinite(lo) and math.isfinite(hi)):
            bad = tuple(np.argwhere(~np.isfinite(arr))[0].tolist())
            raise InputError(f"target must be finite, got {arr[bad]} at index {bad}")
        if max(-lo, hi) > TARGET_BOUND:  # squares of such numbers overflow; no arm reaches them
            raise InputError(f"target must be within +-{TARGET_BOUND:g} m (a robot's lengths are at most "
                             f"{MODEL_BOUND:g} m), got {max(-lo, hi):g}")
    if pose:
        batch = arr.shape[:-2]
        T = arr.reshape(-1, 4, 4)
        for s in chunks(T.shape[0]):
            bad = _not_rigid(T[s])
            if bad.any():
                where = np.unravel_index(s.start + int(np.argmax(bad)), batch) if batch else ()
                raise InputError("target pose must be a rigid transform (orthonormal rotation, det +1, last "
                                 f"row 0 0 0 1); the one at batch index {tuple(int(i) for i in where)} is not")
    return arr, pose


def _not_rigid(T):
    """(N,) True where the pose T (N, 4, 4) is not a rigid transform: rotation rows orthonormal to
    1e-6, det > 0, last row exactly 0 0 0 1 (elementwise over the batch: no 3 x 3 matrix products)."""
    Tt = np.ascontiguousarray(np.moveaxis(T, 0, -1))   # (4, 4, N)
    r = [Tt[i, :3] for i in range(3)]                   # rows of R, (3, N) each
    bad = np.zeros(T.shape[0], bool)
    for i in range(3):
        for j in range(i, 3):
            bad |= np.abs(np.einsum("kn,kn->n", r[i], r[j]) - (i == j)) > 1e-6
    r0, r1, r2 = r
    det = (r0[1] * r1[2] - r0[2] * r1[1]) * r2[0] + (r0[2] * r1[0] - r0[0] * r1[2]) * r2[1] \
        + (r0[0] * r1[1] - r0[1] * r1[0]) * r2[2]
    bad |= (det <= 0) | (Tt[3, 0] != 0) | (Tt[3, 1] != 0) | (Tt[3, 2] != 0) | (Tt[3, 3] != 1)
    return bad


def ik(robot, target, *, method: str = "auto", q0=None, branch=None, tol: float | None = None,
       max_iter: int = 100, n_starts: int | None = None, seed: int = 0, weights=None,
       geometry: IKGeometry | None = None, pitch=None) -> IKSolutions:
    """Every joint solution that puts the tool on ``target``.

    Parameters
    ----------
    robot : Robot
    target : array_like, shape (..., 3) or (..., 4, 4)
        Tool point position in the world frame (through the robot's base transform), m, or a full
        tool pose ``T_world_tool``.
    method : {"auto", "analytic", "numeric"}
        "auto" uses a closed form where the arm's geometry has one (no flag needed; see
        ``robot.ik_geometry``): for a position, a waist-shoulder-elbow arm (3 revolute joints,
        axis 1 perpendicular to and meeting axis 2, axis 2 parallel to axis 3; any lengths,
        shoulder offset, tool point off axis 3, joint offsets, base; either DH convention); for a
        pose, a 6R arm with a spherical wrist (axes 4, 5, 6 meeting in a point) after parallel
        axes 2 and 3 (PUMA 560, KUKA KR, ABB IRB, Fanuc, Staubli: shoulder offset a1, elbow and
        link offsets allowed), or with three parallel axes 2, 3, 4 and axes 5, 6 meeting (UR
        arms). Otherwise the numeric solver. "analytic" on another arm raises a ValueError that
        says which condition fails.
    q0 : array_like, shape (..., n), optional
        Closed form: the value given to a free joint (q1 on the waist axis, q2 at the shoulder
        point, q4 at a wrist singularity, q6 when axis 6 lines up with axes 2-4; 0 without q0).
        Numeric: the first start; for a redundant arm the configuration the answer is nearest to.
    branch : str or sequence of str, optional
        Closed form only: keep just these branches (in this order).
    tol : float, optional
        Numeric: position tolerance (m); orientation tolerance is ``tol / size`` (rad), size being
        the arm's reach bound. Default ``1e-12 * size``.
    max_iter : int
        Numeric: Levenberg-Marquardt iterations per start (default 100).
    n_starts : int, optional
        Numeric: random starts of the first round (default 12 for positions, 28 for poses),
        revolute joints over a whole turn (prismatic ones within their limits, or over the arm's
        size), from ``seed``. Each later round starts from the solution-family moves (wrist flip,
        elbow, shoulder) of the solutions the last round found, topped up with random starts to
        half of ``n_starts``; the search stops after a round that finds nothing new (at most 8 rounds), and
        ``.search`` / ``.note`` say how it went. A redundant arm: ``q0`` and up to 8 random starts
        within the limits.
    seed : int
        Numeric: seed of the starts; the result is deterministic.
    weights : sequence of 6 floats, optional
        Numeric: how much each pose component (x, y, z, rx, ry, rz) counts, like the Robotics
        Toolbox's ``ikine`` ``mask``, in the world frame: the residual is the position difference
        and the rotation vector of ``R_target R_tool^T``, both in world axes; the solver minimises
        ``sum w_i e_i^2``, a solution has the weighted position error <= ``tol`` and weighted
        orientation error <= ``tol / size``, and ``error`` / ``orientation_error`` are these weighted
        norms. A weight of 0 frees its component: ``(1, 1, 1, 1, 1, 0)`` accepts any tool
        orientation that differs from the target's by a turn about the world z axis (yaw), which
        a 5-joint arm can then reach. The arm is redundant (one solution, the nearest to ``q0``)
        when it has more joints than non-zero weights. Weights other than all 1 select the
        numeric solver (``method="analytic"`` refuses them); a position target takes weights
        with rx, ry, rz = 0.
    geometry : IKGeometry, optional
        The arm's closed-form geometry, if the caller worked it out (``kinedyn.ik_geometry``);
        default ``robot.ik_geometry`` (worked out once per robot).
    pitch : float or array_like, shape (...,), optional
        With a position target: also the tool's pitch, rad, the angle of its approach direction from
        the horizontal (the plane across the waist axis), positive up, measured on the side facing
        away from the waist axis (so -pi/2 is pointing straight down, 0 straight out); see
        docs/conventions.md for the approach direction. For arms with a waist and three parallel pitch
        axes (4 joints; 5 with a wrist roll, whose q5 is then free: ``q0``'s, or 0), solved in closed
        form, four slots as for a position. Without ``pitch`` and ``q0``, a position alone on such an
        arm is solved so at the default pitch, ``inverse_lowdof.DEFAULT_PITCH`` (-pi/2, pointing down;
        a branch that cannot take it at the point takes the nearest pitch it can, and the note says
        which); with ``q0``, the redundant arm's solution nearest ``q0`` (numeric).

    Returns
    -------
    IKSolutions
        ``q`` of shape (..., k, n); k = 4 for the closed form of a position, 8 for a pose (4 for a
        4- or 5-joint pitch arm, given a pose or a pitch) (or ``len(branch)``); for the numeric
        solver k is the largest number of distinct solutions
        found for any target (at least 1); 1 for a redundant arm.

    Raises
    ------
    ValueError
        Bad target, q0 or option; ``method="analytic"`` on an arm without a closed form.
    """
    if method not in METHODS:
        raise InputError(f"method must be one of {METHODS}, got {method!r}")
    if weights is not None:
        weights = _nu.pose_weights(weights, _parse_target(target)[1])
        if weights is not None and method == "analytic":
            raise InputError("weights apply to the numeric solver only; the closed form solves the whole target "
                             "(use method='numeric' or 'auto')")
    if (method == "auto" and weights is None and q0 is None and branch is None and geometry is None
            and type(target) is np.ndarray and target.shape == (4, 4) and target.dtype == np.float64):
        fast = _one_pose(robot, target)   # a single pose, checked and solved in plain floats
        if fast is not None:
            return fast
    arr, pose = _parse_target(target)
    batch = arr.shape[:-2] if pose else arr.shape[:-1]
    n = robot.dof
    if q0 is not None:
        q0 = joint_array(robot, q0, "q0")
        try:
            fits = np.broadcast_shapes(q0.shape[:-1], batch) == batch  # q0 may not enlarge the batch
        except ValueError:
            fits = False
        if not fits:
            raise InputError(f"q0 must have shape (..., {n}) broadcasting against the targets' batch "
                             f"shape {batch}, got shape {q0.shape}")
    if geometry is None:
        geometry = robot.ik_geometry
    elif not isinstance(geometry, IKGeometry) or geometry.dof != n:
        raise InputError(f"geometry must be the IKGeometry of this {n}-joint robot (kinedyn.ik_geometry(robot)), "
                         f"got {geometry!r}")
    low = geometry.lowdof
    if pitch is not None:
        if weights is not None:
            raise InputError("pitch and weights both say which parts of the pose count: give one (pitch for "
                             "the closed form of a pitch arm, weights for the numeric solver)")
        if pose:
            raise InputError("pitch goes with a position target (..., 3); a pose target (4, 4) already gives "
                             "the whole orientation")
        pitch = _parse_pitch(pitch, batch)
        if low is None:
            if method == "analytic" or robot.dof < 6:
                raise (NotInFamilyError if method == "analytic" else InputError)(_why_no_pitch(robot, geometry))
            return _ik_pitch_numeric(robot, arr, batch, q0, pitch, tol, max_iter, n_starts, seed)
        if low.approach is None:
            raise InputError(f"pitch is not defined for this arm: {low.why_no_pitch}")
    if (pitch is not None or pose) and low is not None and method in ("auto", "analytic") and weights is None:
        if q0 is not None and robot.has_reversed_joints:
            q0 = q0 * robot.direction
        return _ik_lowdof(robot, low, arr, batch, q0, branch, pitch)
    if (not pose and q0 is None and low is not None and low.approach is not None and method in ("auto", "analytic")
            and weights is None):   # a position alone on a pitch arm: the closed form at the default pitch
        return _ik_lowdof(robot, low, arr, batch, None, branch, np.full(batch, _lo.DEFAULT_PITCH), preferred=True)
    if pose and n == 3 and geometry.position is not None and method in ("auto", "analytic") and weights is None:
        if q0 is not None and robot.has_reversed_joints:
            q0 = q0 * robot.direction
        return _ik_position_pose(robot, geometry.position, arr, batch, q0, branch)
    if method in ("auto", "analytic") and weights is None:
        closed = geometry.pose if pose else geometry.position
        if closed is not None:
            solve = _ik_pose if pose else _ik_position
            if q0 is not None and robot.has_reversed_joints:  # the free joints' values, as the closed form counts them
                q0 = q0 * robot.direction
            return solve(robot, closed, arr, batch, q0, branch)
        if method == "analytic":
            raise NotInFamilyError(geometry.why_not_pose if pose else geometry.why_not_position)
    if branch is not None:
        raise InputError("branch labels exist only for the closed-form solution; this target is solved "
                         "numerically (use .nearest(q) or q0 to pick a solution)")
    return ik_numeric(robot, arr, pose, batch, q0, tol, max_iter, n_starts, seed, weights)


def _parse_pitch(pitch, batch):
    try:
        a = np.asarray(pitch, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"pitch must be an angle in rad (a number, or an array of the targets' batch shape "
                         f"{batch}), got {pitch!r}") from None
    if not np.all(np.isfinite(a)):
        raise InputError(f"pitch must be finite, got {pitch!r}")
    try:
        fits = np.broadcast_shapes(a.shape, batch) == batch
    except ValueError:
        fits = False
    if not fits:
        raise InputError(f"pitch must broadcast against the targets' batch shape {batch}, got shape {a.shape}")
    return np.broadcast_to(a, batch)


def _why_no_pitch(robot, geometry):
    n = robot.dof
    if n <= 3:
        return (f"pitch: this {n}-joint arm places its tool point only; it cannot also choose the tool's pitch "
                "(drop pitch)")
    return (f"pitch needs an arm with a waist and three parallel pitch axes, or 6 joints or more: "
            f"{geometry.why_not_lowdof}")


#: The numeric solver's weights for a pitch: the position and the approach direction count, the turn about it
#: (world z once the world is turned so that z is the approach direction) is free.
_PITCH_WEIGHTS = np.array([1.0, 1.0, 1.0, 1.0, 1.0, 0.0])


def pitch_frames(robot, p, pitch):
    """For an arm without the pitch closed form: tool rotations R (N, 3, 3) whose z axis (the
    approach direction) is at ``pitch`` (N,) rad for the tool points ``p`` (N, 3), from the
    horizontal (across axis 1, "up" its direction with world z >= 0) on the side away from axis 1.

    The numeric solver's weights count world-frame components, so the free turn about the approach
    direction is set free by turning the world: ``R^T`` takes the approach direction to z.
    """
    from .inverse_pose_geometry import zero_pose_axes

    h, o, _ = zero_pose_axes(robot)
    up = h[0] if h[0][2] >= 0 else -h[0]
    v = p - o[0]
    flat = v - (v @ up)[:, None] * up
    size = np.linalg.norm(flat, axis=-1)
    if np.any(size <= 1e-9 * _lm.arm_size(robot)):
        raise InputError("pitch is measured from the horizontal direction away from axis 1, which a target on "
                         "axis 1 does not have (move it off axis 1, or give a whole pose)")
    out = flat / size[:, None]
    a = np.cos(pitch)[:, None] * out + np.sin(pitch)[:, None] * up
    side = np.cross(up, out)                      # horizontal, across the approach direction
    return np.stack([np.cross(side, a), side, a], axis=-1)


def _ik_pitch_numeric(robot, arr, batch, q0, pitch, tol, max_iter, n_starts, seed):
    """A pitch on an arm of 6 or more joints without the closed form: for each target, the numeric
    solver on the pose whose z axis is the approach direction, with the turn about it free (the world
    turned so that the free component is world z, :data:`_PITCH_WEIGHTS`)."""
    from ..model import Frame

    n = robot.dof
    N = int(math.prod(batch))
    p = arr.reshape(N, 3)
    R = pitch_frames(robot, p, np.asarray(pitch, dtype=float).reshape(N))
    q0b = None if q0 is None else np.broadcast_to(q0, batch + (n,)).reshape(N, n)
    parts = []
    for i in range(N):
        Q = np.eye(4)
        Q[:3, :3] = R[i].T
        turned = robot.replace(base=Frame.from_matrix(Q @ robot.T_world_base, where="base"))
        T = np.eye(4)
        T[:3, 3] = R[i].T @ p[i]
        parts.append(ik_numeric(turned, T[None], True, (1,), None if q0b is None else q0b[i:i + 1], tol, max_iter,
                                 n_starts, seed, _PITCH_WEIGHTS))
    k = max(len(s.branches) for s in parts)
    q = np.stack([np.concatenate([s.q[0], np.repeat(s.q[0, :1], k - len(s.branches), 0)]) for s in parts])
    reaches = np.stack([np.concatenate([s.reaches[0], np.zeros(k - len(s.branches), bool)]) for s in parts])
    d0 = parts[0]._diag
    d = dataclasses.replace(d0, **{f.name: np.concatenate([np.reshape(getattr(s._diag, f.name), (1, -1))[:, 0]
                                                            for s in parts])
                                   for f in dataclasses.fields(d0)
                                   if isinstance(getattr(d0, f.name), np.ndarray) and f.name != "weights"})
    dropped = None if parts[0]._dropped is None else np.concatenate([np.reshape(s._dropped, -1) for s in parts])
    labels = max((s.branches for s in parts), key=len)
    return IKSolutions(q=q.reshape(batch + (k, n)), valid=reaches.reshape(batch + (k,)), branches=labels,
                       reachable=np.array([bool(s.reachable.all()) for s in parts]).reshape(batch),
                       boundary=np.zeros(batch, bool), waist_axis=np.zeros(batch, bool), method="numeric",
                       target=arr, robot=robot, diag=d, dropped=dropped)


def _ik_lowdof(robot, g, arr, batch, q0, branch, pitch, preferred=False):
    """A 4- or 5-joint pitch arm: a position with a pitch (``preferred``: a position alone, at the
    default pitch where its arm can take it), or a full pose (:mod:`.inverse_lowdof`)."""
    n = robot.dof
    N = int(math.prod(batch))
    free = np.zeros((1, n)) if q0 is None else np.broadcast_to(q0, batch + (n,)).reshape(N, n)
    if pitch is None:
        q, d = _lo.solve_pose(g, arr.reshape(N, 4, 4), free)
    else:
        q, d = _lo.solve_pitch(g, arr.reshape(N, 3), np.asarray(pitch).reshape(N), free, preferred)
    q = _own_joints(robot, q)
    if robot.has_reversed_joints:
        d = dataclasses.replace(d, free=d.free * robot.direction)
    labels, valid = BRANCHES, d.valid
    if branch is not None:
        labels, sel = _select(BRANCHES, branch)
        q, valid = q[:, sel], valid[:, sel]
    k = len(labels)
    boundary = (d.stretched | d.folded).any(-1) & d.valid.any(-1)
    return IKSolutions(q=q.reshape(batch + (k, n)), valid=valid.reshape(batch + (k,)), branches=labels,
                       reachable=d.valid.any(-1).reshape(batch), boundary=boundary.reshape(batch),
                       waist_axis=d.on_axis.reshape(batch), method="analytic", target=arr, robot=robot, diag=d)


def _ik_position_pose(robot, geom, T, batch, q0, branch):
    """A tool pose on a 3-joint waist-shoulder-elbow arm: the position's closed form fixes every joint,
    so the pose is held where a slot's orientation is the target's (:func:`.inverse_lowdof.position_arm_pose`)."""
    N = int(math.prod(batch))
    T2 = T.reshape(N, 4, 4)
    if q0 is None:
        q1f = q2f = 0.0
    else:
        q0b = np.broadcast_to(q0, batch + (3,)).reshape(N, 3)
        q1f, q2f = q0b[:, 0], q0b[:, 1]
    q, pd = _an.solve(geom, np.ascontiguousarray(T2[:, :3, 3]), q1f, q2f)
    q, pd = _own_joints(robot, q), _own_diag(robot, pd)
    d = _lo.position_arm_pose(robot, q, pd, T2)
    labels, valid = BRANCHES, d.valid
    if branch is not None:
        labels, sel = _select(BRANCHES, branch)
        q, valid = q[:, sel], valid[:, sel]
    k = len(labels)
    return IKSolutions(q=q.reshape(batch + (k, 3)), valid=valid.reshape(batch + (k,)), branches=labels,
                       reachable=d.valid.any(-1).reshape(batch),
                       boundary=((d.stretched | d.folded).any(-1) & d.valid.any(-1)).reshape(batch),
                       waist_axis=d.on_axis.reshape(batch), method="analytic", target=T, robot=robot, diag=d)


def _const(value, dtype=bool, shape=()):
    """A read-only array shared by results: a view of a read-only array, so that no holder can make it
    writeable again (results hand it out as it is)."""
    a = np.array(np.broadcast_to(np.asarray(value, dtype=dtype), shape))
    a.setflags(write=False)
    return a.view()


_TRUE, _FALSE = _const(True), _const(False)
_VALID4, _VALID8 = _const(True, shape=(4,)), _const(True, shape=(8,))


def _plain_position(geom):
    """Diagnostics of one plain target (no flag raised)."""
    f = _const(False, shape=(1,))
    z = _const(0.0, float, (1,))
    return _an.PositionDiagnostics(geom=geom, reachable=_const(True, shape=(1,)), boundary=f, stretched=f,
                                   folded=f, cylinder=f, waist_axis=f, shoulder_free=f, distance=z,
                                   beyond=_const(0, np.int8, (1,)), R=z, rho=z)


def _plain_pose(geom):
    f1, f2, f8 = (_const(False, shape=s) for s in ((1,), (1, 2), (1, 8)))
    lu, lf = geom.l_upper, geom.l_fore
    return _po.PoseDiagnostics(
        family=geom.family, valid=_const(True, shape=(1, 8)), cylinder_gap=_const(-1.0, float, (1,)),
        elbow_gap=_const(-1.0, float, (1, 2)), elbow_far=f2, plane_distance=_const(0.0, float, (1, 2)),
        shoulder_free=f1, cylinder=f1, stretched=f2, folded=f2, q2_free=f2, wrist_ok=_const(True, shape=(1, 8)),
        wrist_singular=f8, free=_const(0.0, float, (1, 6)), distance=_const(0.0, float, (1,)), r_max=lu + lf,
        r_min=abs(lu - lf), d1=geom.d1, wrist_edge=f8)


def _own_joints(robot, q):
    """Joint values q (..., n) of the closed forms, which solve the arm with every direction +1
    (the geometry of ``robot.ik_geometry``), as the robot's own: ``direction * q``, revolute angles
    kept in (-pi, pi]. The identity for an arm without reversed joints."""
    if not robot.has_reversed_joints:
        return q
    out = np.asarray(q, dtype=float) * robot.direction
    return np.where(robot.revolute & (out == -math.pi), math.pi, out)


def _own_diag(robot, d):
    """A closed form's diagnostics with the free joints' values (the q0 given) in the robot's own q."""
    if not robot.has_reversed_joints:
        return d
    s = robot.direction
    if isinstance(d, _an.PositionDiagnostics):
        return dataclasses.replace(d, q1_free=d.q1_free * s[0], q2_free=d.q2_free * s[1])
    return dataclasses.replace(d, free=d.free * s)


def _select(labels, branch):
    """The labels asked for by ``branch`` (one label or a sequence) and their slot indices."""
    want = tuple(canonical_branch(b) for b in ((branch,) if isinstance(branch, str) else tuple(branch)))
    if not want or any(b not in labels for b in want):
        raise InputError(f"branch must be one of {labels} (or a sequence of them), got {branch!r}")
    return want, [labels.index(b) for b in want]


def _ik_position(robot, geom, p, batch, q0, branch):
    if batch == () and branch is None and q0 is None:
        one = _an.solve_one(geom, float(p[0]), float(p[1]), float(p[2]))
        if one is not None:
            if not hasattr(geom, "plain_diag"):
                object.__setattr__(geom, "plain_diag", _plain_position(geom))
            return IKSolutions(q=_own_joints(robot, np.array(one)), valid=_VALID4, branches=BRANCHES,
                               reachable=_TRUE,
                               boundary=_FALSE, waist_axis=_FALSE, method="analytic", target=p,
                               robot=robot, diag=geom.plain_diag)
    N = int(math.prod(batch))
    p2 = p.reshape(N, 3)
    if q0 is None:
        q1f = q2f = 0.0
    else:
        q0b = np.broadcast_to(q0, batch + (3,)).reshape(N, 3)
        q1f, q2f = q0b[:, 0], q0b[:, 1]
    q, d = _an.solve(geom, p2, q1f, q2f)
    q, d = _own_joints(robot, q), _own_diag(robot, d)
    labels = BRANCHES
    if branch is not None:
        labels, sel = _select(BRANCHES, branch)
        q = q[:, sel]
    k = len(labels)
    return IKSolutions(
        q=q.reshape(batch + (k, 3)),
        valid=np.broadcast_to(d.reachable.reshape(batch + (1,)), batch + (k,)),
        branches=labels, reachable=d.reachable.reshape(batch), boundary=d.boundary.reshape(batch),
        waist_axis=d.waist_axis.reshape(batch), method="analytic", target=p, robot=robot, diag=d)


def _one_pose(robot, T):
    """``ik`` of one plain pose by the plain-float path, or None (then the general path decides,
    with its checks and messages)."""
    geom = robot.ik_geometry.pose
    if geom is None:
        return None
    r0, r1, r2, bottom = T.tolist()
    x, y, z = r0.pop(), r1.pop(), r2.pop()   # the translation; r0, r1, r2 are the rotation's rows
    # finite (a NaN or an infinity makes the sum one), within TARGET_BOUND, rigid: as _parse_target asks
    if (bottom != [0.0, 0.0, 0.0, 1.0] or not math.isfinite(sum(r0) + sum(r1) + sum(r2) + x + y + z)
            or max(abs(x), abs(y), abs(z)) > TARGET_BOUND or not _rigid_rows(r0, r1, r2)):
        return None
    one = _po1._one(geom.k1 if hasattr(geom, "k1") else _po1._floats(geom), [r0, r1, r2], [x, y, z])
    if one is None:
        return None
    return _pose_result(robot, geom, T, *one)


def _rigid_rows(a, b, c):
    """The rows a, b, c (3 floats each) of a rotation: orthonormal to 1e-6 and det > 0 (see _not_rigid)."""
    tol = 1e-6
    return (abs(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] - 1.0) <= tol
            and abs(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] - 1.0) <= tol
            and abs(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] - 1.0) <= tol
            and abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) <= tol
            and abs(a[0] * c[0] + a[1] * c[1] + a[2] * c[2]) <= tol
            and abs(b[0] * c[0] + b[1] * c[1] + b[2] * c[2]) <= tol
            and (a[1] * b[2] - a[2] * b[1]) * c[0] + (a[2] * b[0] - a[0] * b[2]) * c[1]
            + (a[0] * b[1] - a[1] * b[0]) * c[2] > 0.0)


def _pose_result(robot, geom, T, q, valid):
    """The :class:`IKSolutions` of one pose solved in plain floats (:func:`.inverse_pose_one.solve_one`: q a
    list of 48 floats, valid a list of 8 bools), with the angle rule applied here in plain floats too."""
    if robot.has_reversed_joints:   # the robot's own joint values (the rule wraps a -pi to pi)
        q = [x * s for x, s in zip(q, robot.direction.tolist() * 8, strict=True)]
    ruled, inside = angle_rule_few(q, limit_bounds(robot))
    raw = np.array(q, float).reshape(8, 6)
    raw.setflags(write=False)
    ruled = raw if ruled is q else _readonly_array(ruled, (8, 6))
    # the plain diagnostics (no flag raised) for each pattern of valid slots, made once per arm
    diags = geom.__dict__.setdefault("plain_diags", {})
    key = tuple(valid)
    if key not in diags:
        v = _const(valid, shape=(8,))
        diags[key] = v, dataclasses.replace(_plain_pose(geom), valid=v[None])
    reaches, diag = diags[key]
    if all(inside):   # (as a rule) within_limits all True, valid = reaches
        limited = (ruled, _VALID8, reaches)
    else:
        limited = (ruled, _bools(tuple(inside)), _bools(tuple(map(operator.and_, valid, inside))))
    return IKSolutions(q=raw, valid=reaches, branches=_po.POSE_BRANCHES,
                       reachable=_TRUE, boundary=_FALSE, waist_axis=_FALSE, method="analytic", target=T,
                       robot=robot, diag=diag, limited=limited)


@functools.lru_cache(maxsize=1024)
def _bools(values: tuple) -> np.ndarray:
    """A read-only bool array of ``values``, one per pattern (a pose has 256)."""
    return _const(values, shape=(len(values),))


def _readonly_array(values, shape):
    a = np.array(values, float).reshape(shape)
    a.setflags(write=False)
    return a


def _hold_pose_at_wrist_edge(robot, T, q, d):
    """Where the closed form met a wrist at the edge of its reach (``d.wrist_edge``: q5's double root,
    clipped), a Gauss-Newton polish (:func:`.inverse_lm.polish`) of those valid slots of q (N, 8, n), in
    place, towards their poses T (N, 4, 4). The wrist takes what joints 1-3 leave it, and there it
    cannot make up for their rounding in every direction: next to the shoulder's and the elbow's
    boundaries (their roots close, the rounding amplified), a random pose lost up to 1e-11 of its
    orientation. A wrist joint left free at a singularity keeps its value (those slots are not polished)."""
    edge = d.valid & d.wrist_edge & ~d.wrist_singular
    if not edge.any():
        return
    n, s = np.nonzero(edge)
    q[n, s] = _lm.polish(robot, T[n, :3, 3], T[n, :3, :3], q[n, s], 0.0, _lm.arm_size(robot))[0]


def _ik_pose(robot, geom, T, batch, q0, branch):
    labels = _po.POSE_BRANCHES
    if batch == () and branch is None and q0 is None:
        one = _po1.solve_one(geom, T)
        if one is not None:
            return _pose_result(robot, geom, T, *one)
    N = int(math.prod(batch))
    free = None if q0 is None else np.broadcast_to(q0, batch + (6,)).reshape(N, 6)
    q, d = _po.solve(geom, T.reshape(N, 4, 4), free)
    q, d = _own_joints(robot, q), _own_diag(robot, d)
    _hold_pose_at_wrist_edge(robot, T.reshape(N, 4, 4), q, d)
    valid = d.valid
    if branch is not None:
        labels, sel = _select(labels, branch)
        q, valid = q[:, sel], valid[:, sel]
    k = len(labels)
    boundary = d.cylinder | d.stretched.any(-1) | d.folded.any(-1)
    return IKSolutions(
        q=q.reshape(batch + (k, 6)), valid=valid.reshape(batch + (k,)), branches=labels,
        reachable=d.valid.any(-1).reshape(batch), boundary=(boundary & d.valid.any(-1)).reshape(batch),
        waist_axis=d.shoulder_free.reshape(batch), method="analytic", target=T, robot=robot, diag=d)
