"""Inverse kinematics: every joint solution that puts the tool point (or the tool frame) on a target.

``ik(robot, target)`` picks the closed form for the waist-shoulder-elbow family (see
:mod:`kinedyn.kinematics.inverse_analytic`) and a multi-start damped least-squares solver
(:mod:`kinedyn.kinematics.inverse_numeric`) for every other chain and for full 6-D poses. Both
return an :class:`IKSolutions`.
"""

from __future__ import annotations

import math

import numpy as np

from .._checks import positive_number, readonly
from . import inverse_analytic as _an
from . import inverse_numeric as _nu
from ._input import joint_array
from .forward import fk, tool_position
from .inverse_analytic import BRANCHES, FamilyGeometry, NotInFamilyError, family_geometry

METHODS = ("auto", "analytic", "numeric")


def _readonly(a):
    return readonly(a, dtype=None, copy=False)


class IKSolutions:
    """The joint solutions of an inverse kinematics problem, for one target or a batch.

    Attributes
    ----------
    q : ndarray, shape (..., k, n)
        Candidate joint vectors, one per branch (rad for revolute joints, wrapped to (-pi, pi];
        m for prismatic ones). Never NaN: an invalid slot holds the closest configuration the
        method found. For the closed form that is the exact solution for the *nearest reachable
        point* (an out-of-reach target gets the arm stretched, or folded, towards it); for the
        numeric solver it is the start's end point with the lowest residual.
    valid : ndarray of bool, shape (..., k)
        Which slots are solutions.
    branches : tuple of k str
        Slot labels. Closed form: ``("front-up", "front-down", "back-up", "back-down")``;
        numeric: ``("solution 1", ...)`` (distinct solutions first, in start order).

        With S the shoulder point (where the waist axis w1 meets the shoulder axis w2, both in
        their current pose) and n = w1 x w2 the normal of the plane through both axes:

        * **front**: the tool point lies on the side of that plane that n points to,
          (p - S) . n >= 0; **back**: the other side (the waist swung half a turn, the arm leaning
          over). For the report's arm the front branch is its theta1 = atan2(y, x).
        * **up**: in the arm's plane (perpendicular to w2) the elbow axis lies above the line
          from the shoulder to the tool point, "above" meaning towards +w1 (world up for a
          floor-mounted arm); **down**: below it. Equivalently (u x f) . w2 and (p - S) . n
          have opposite signs, u being the upper arm (shoulder to elbow axis) and f the forearm
          (elbow axis to tool point).

        Where two branches coincide (a flagged case) the labels follow the construction.

        Closed form for a tool pose (an arm of the family with a spherical wrist, such as the PUMA
        560): eight slots, each arm branch followed by ``-noflip`` and ``-flip``, e.g.
        ``"front-up-noflip"``. The arm branch is that of the wrist centre; the two wrist solutions
        differ in q5, ``noflip`` being the one with ``q5 - phi`` in [-pi, 0], where phi is the q5
        midway between them (0 for the PUMA, so its noflip has q5 <= 0); flip turns q4 and q6 the
        other way. For the PUMA 560 these are the Robotics Toolbox's ``ikine_a`` configurations
        with front = "r", back = "l", up = "u", down = "d", noflip = "n", flip = "f". At a wrist
        singularity (axes 4 and 6 in line) the pair coincide.
    reachable : ndarray of bool, shape (...,)
        Closed form: the target lies in the workspace (to within 1e-10 of the arm's size).
        Numeric: at least one solution was found (False means "not found", see ``reason``).
    reason : str (single target) or ndarray of str, shape (...,)
        "" when there is nothing to report; otherwise e.g. "out of reach by 0.123 m: ...",
        "on the workspace boundary: arm stretched, elbow branches coincide", "on the waist axis:
        q1 is free, set to 0", or why the numeric solver failed.
    boundary : ndarray of bool, shape (...,)
        The target is on the workspace boundary (stretched or folded arm, or the cylinder that a
        shoulder offset leaves around the waist axis): two branches coincide. Reachable targets
        only (an unreachable one is reported as such). Closed form only.
    waist_axis : ndarray of bool, shape (...,)
        The target (if unreachable: its nearest reachable point) is on the waist axis: q1 is free
        and was set to ``q0``'s q1, or 0. Closed form only.
    error : ndarray, shape (..., k)
        Distance (m) from the tool point at each ``q`` (by :func:`fk`) to the target position.
    orientation_error : ndarray, shape (..., k), or None
        For pose targets, the angle (rad) between the tool frame at each ``q`` and the target.
    distance : ndarray, shape (...,), or None
        Closed form: distance (m) from the target to the reachable workspace (0 if reachable).
    method : str
        "analytic" or "numeric".
    target : ndarray, shape (..., 3) or (..., 4, 4)
        The target as given (world frame).
    """

    __slots__ = ("q", "valid", "branches", "reachable", "boundary", "waist_axis", "method", "target",
                 "_robot", "_info", "_cache")

    def __init__(self, *, q, valid, branches, reachable, boundary, waist_axis, method, target, robot,
                 info):
        s = object.__setattr__
        s(self, "q", _readonly(q))
        s(self, "valid", _readonly(valid))
        s(self, "branches", tuple(branches))
        s(self, "reachable", _readonly(reachable))
        s(self, "boundary", _readonly(boundary))
        s(self, "waist_axis", _readonly(waist_axis))
        s(self, "method", method)
        s(self, "target", _readonly(target))
        s(self, "_robot", robot)
        s(self, "_info", info)
        s(self, "_cache", {})

    def __setattr__(self, name, value):
        raise AttributeError("IKSolutions is immutable")

    # -- derived, computed on first use --------------------------------------------------------
    @property
    def batch_shape(self) -> tuple:
        """Shape of the batch of targets, ``()`` for a single target."""
        return self.q.shape[:-2]

    @property
    def _pose(self) -> bool:
        return self.target.shape[len(self.batch_shape):] == (4, 4)

    @property
    def error(self) -> np.ndarray:
        if "error" not in self._cache:
            tp = self.target[..., :3, 3] if self._pose else self.target
            p = tool_position(self._robot, self.q)
            self._cache["error"] = _readonly(np.linalg.norm(p - tp[..., None, :], axis=-1))
        return self._cache["error"]

    @property
    def distance(self):
        """Closed form: distance (m) from each target to the reachable workspace, shape (...,), 0
        when reachable (the number the ``reason`` quotes). Numeric: None (not known exactly)."""
        if self._info["kind"] != "analytic":
            return None
        return _readonly(self._info["diag"]["distance"].reshape(self.batch_shape))

    @property
    def orientation_error(self):
        if not self._pose:
            return None
        if "oerror" not in self._cache:
            R = fk(self._robot, self.q)[..., :3, :3]
            Rt = self.target[..., None, :3, :3]
            rv = _nu.rotation_vector(Rt @ np.swapaxes(R, -1, -2))
            self._cache["oerror"] = _readonly(np.linalg.norm(rv, axis=-1))
        return self._cache["oerror"]

    @property
    def reason(self):
        if "reason" not in self._cache:
            r = _reasons(self)
            self._cache["reason"] = str(r[()]) if r.ndim == 0 else _readonly(r)
        return self._cache["reason"]

    # -- picking solutions ---------------------------------------------------------------------
    def branch(self, label: str):
        """One branch's slot: ``(q (..., n), valid (...,))``."""
        if label not in self.branches:
            raise ValueError(f"label must be one of {self.branches}, got {label!r}")
        i = self.branches.index(label)
        return self.q[..., i, :], self.valid[..., i]

    def nearest(self, q_ref, unwrap: bool = False):
        """The valid solution nearest ``q_ref`` by wrapped joint distance.

        Parameters
        ----------
        q_ref : array_like, shape (..., n)
            Reference joint vector(s), broadcast against the batch of targets.
        unwrap : bool
            If True, revolute angles are returned as ``q_ref + wrap(q - q_ref)`` (continuous with
            ``q_ref``, possibly outside (-pi, pi]), which keeps a path free of 2 pi jumps.

        Returns
        -------
        q : ndarray, shape (..., n)
        valid : ndarray of bool, shape (...,)
            False where no slot is valid (q is then slot 0, the best attempt).
        """
        rev = self._robot.revolute
        L = _nu.arm_size(self._robot)
        q_ref = joint_array(self._robot, q_ref, "q_ref")
        try:
            shape = np.broadcast_shapes(q_ref.shape[:-1], self.batch_shape)
        except ValueError:
            raise ValueError(f"q_ref must broadcast against the batch of targets {self.batch_shape}, "
                             f"got shape {q_ref.shape}") from None
        diff = self.q - q_ref[..., None, :]
        diff = np.where(rev, _an.wrap_inplace(np.array(diff)), diff / L)
        dist = np.einsum("...i,...i->...", diff, diff)
        dist = np.where(self.valid, dist, np.inf)
        idx = np.argmin(dist, axis=-1)
        idx = np.where(np.any(self.valid, axis=-1), idx, 0)
        idx = np.broadcast_to(idx, shape)
        qb = np.broadcast_to(self.q, shape + self.q.shape[-2:])
        q = np.take_along_axis(qb, idx[..., None, None], axis=-2)[..., 0, :]
        valid = np.take_along_axis(np.broadcast_to(self.valid, shape + self.valid.shape[-1:]),
                                   idx[..., None], axis=-1)[..., 0]
        if unwrap:
            qr = np.broadcast_to(q_ref, q.shape)
            q = np.where(rev, qr + _an.wrap_inplace(q - qr), q)
        return q, valid

    def within_limits(self, robot=None) -> IKSolutions:
        """A copy in which solutions outside the joint limits are invalid.

        A revolute angle outside its limits is first replaced by its +-2 pi (then +-4 pi)
        equivalent when that lies inside (so ``q`` may leave (-pi, pi] where the limits do). A
        solution on a limit counts as inside to 1e-12 (of the limit, or of 1), the rounding of
        the IK's arithmetic.
        ``reachable`` keeps its meaning (the geometry); ``reason`` notes when no solution is left.
        """
        robot = self._robot if robot is None else robot
        if robot.dof != self.q.shape[-1]:
            raise ValueError(f"robot must have {self.q.shape[-1]} joints like the solved one, "
                             f"got {robot.dof}")
        lim = robot.joint_limits
        slack = 1e-12 * np.maximum(1.0, np.where(np.isfinite(lim), np.abs(lim), 0.0))  # rounding at a limit
        lo, hi = lim[:, 0] - slack[:, 0], lim[:, 1] + slack[:, 1]
        q = np.array(self.q)
        ok = (q >= lo) & (q <= hi)
        for k in (1, -1, 2, -2):
            cand = q + robot.revolute * (k * _an.TWO_PI)
            take = ~ok & robot.revolute & (cand >= lo) & (cand <= hi)
            q = np.where(take, cand, q)
            ok |= take
        inside = np.all(ok, axis=-1)
        info = dict(self._info)
        info["limits_dropped"] = np.any(self.valid, -1) & ~np.any(self.valid & inside, -1)
        return IKSolutions(q=q, valid=self.valid & inside, branches=self.branches,
                           reachable=self.reachable, boundary=self.boundary,
                           waist_axis=self.waist_axis, method=self.method, target=self.target,
                           robot=self._robot, info=info)

    @property
    def solutions(self) -> list:
        """``[(label, q (n,)), ...]`` of the valid solutions (single target only)."""
        if self.batch_shape != ():
            raise ValueError(f"solutions is defined for a single target; this holds a batch of shape "
                             f"{self.batch_shape} (index q and valid instead)")
        return [(lab, self.q[i]) for i, lab in enumerate(self.branches) if self.valid[i]]

    def __len__(self):
        return len(self.branches)

    # -- display -------------------------------------------------------------------------------
    def __str__(self) -> str:
        if self.batch_shape != ():
            total = int(np.prod(self.batch_shape))
            parts = [f"{int(np.count_nonzero(self.reachable))} reachable"]
            if np.any(self.boundary):
                parts.append(f"{int(np.count_nonzero(self.boundary))} on the boundary")
            if np.any(self.waist_axis):
                parts.append(f"{int(np.count_nonzero(self.waist_axis))} on the waist axis")
            return (f"IK ({self.method}) for {total} targets, batch shape {self.batch_shape}, "
                    f"{len(self.branches)} slots each: " + ", ".join(parts))
        n = self.q.shape[-1]
        tgt = self.target[:3, 3] if self._pose else self.target
        nv = int(np.count_nonzero(self.valid))
        head = (f"IK ({self.method}) for target ({', '.join(f'{x:.6g}' for x in tgt)})"
                f"{' (pose)' if self._pose else ''}: {nv} solution{'s' if nv != 1 else ''}")
        width = max(len(b) for b in self.branches)
        cols = [f"{'branch':<{width}}"] + [f"{'q' + str(j + 1):>9}" for j in range(n)] + \
               [f"{'error [m]':>10}", "valid"]
        lines = [head, "  " + "  ".join(cols)]
        err = self.error
        for i, lab in enumerate(self.branches):
            row = [f"{lab:<{width}}"] + [f"{round(float(x), 4) + 0.0:>9.4f}" for x in self.q[i]] + \
                  [f"{err[i]:>10.2e}", "yes" if self.valid[i] else "no"]
            lines.append("  " + "  ".join(row))
        lines.append("  joint units: rad" + ("" if np.all(self._robot.revolute) else " (m for prismatic)"))
        if self.reason:
            lines.append(f"  reason: {self.reason}")
        return "\n".join(lines)

    def __repr__(self) -> str:
        if self.batch_shape == ():
            return self.__str__()
        return (f"IKSolutions(method={self.method!r}, batch_shape={self.batch_shape}, "
                f"branches={self.branches}, reachable={int(np.count_nonzero(self.reachable))}/"
                f"{int(np.prod(self.batch_shape))})")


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
        raise ValueError("target must be a position of shape (..., 3) or a pose of shape (..., 4, 4), "
                         f"got {target!r}") from None
    if arr.ndim >= 2 and arr.shape[-2:] == (4, 4):
        pose = True
    elif arr.ndim >= 1 and arr.shape[-1] == 3:
        pose = False
    else:
        raise ValueError("target must be a position of shape (..., 3) or a pose of shape (..., 4, 4), "
                         f"got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = tuple(np.argwhere(~np.isfinite(arr))[0].tolist())
        raise ValueError(f"target must be finite, got {arr[bad]} at index {bad}")
    if pose:
        R = arr[..., :3, :3]
        orth = np.abs(R @ np.swapaxes(R, -1, -2) - np.eye(3)).max(axis=(-2, -1))
        det = np.linalg.det(R)
        bottom = np.abs(arr[..., 3, :] - [0.0, 0.0, 0.0, 1.0]).max(axis=-1)
        bad = (orth > 1e-6) | (det <= 0) | (bottom > 0)
        if np.any(bad):
            where = tuple(np.argwhere(bad)[0].tolist()) if bad.ndim else ()
            raise ValueError("target pose must be a rigid transform (orthonormal rotation, det +1, last "
                             f"row 0 0 0 1); the one at batch index {where} is not")
    return arr, pose


def ik(robot, target, *, method: str = "auto", q0=None, branch=None, tol: float | None = None,
       max_iter: int = 100, n_starts: int | None = None, seed: int = 0) -> IKSolutions:
    """Every joint solution that puts the tool on ``target``.

    Parameters
    ----------
    robot : Robot
    target : array_like, shape (..., 3) or (..., 4, 4)
        Tool point position in the world frame (through the robot's base transform), m, or a full
        tool pose ``T_world_tool``: in closed form for a waist-shoulder-elbow arm with a spherical
        wrist (axes 4, 5, 6 meeting in a point, e.g. the PUMA 560; eight solutions), numerically
        for other arms (meant for 6-joint arms).
    method : {"auto", "analytic", "numeric"}
        "auto" uses the closed form when the arm is of the waist-shoulder-elbow family (3 revolute
        joints, axis 1 perpendicular to and meeting axis 2, axis 2 parallel to axis 3; any
        lengths, shoulder offset, tool point off axis 3, joint offsets, base; either DH
        convention) and the target is a position, or the arm is such an arm followed by a
        spherical wrist and the target is a pose; otherwise the numeric solver. "analytic" on
        another arm raises a ValueError that says which condition fails.
    q0 : array_like, shape (..., n), optional
        Closed form: the value given to a free joint (q1 on the waist axis, q2 at the shoulder
        point, q4 at a wrist singularity; 0 without q0). Numeric: the first start.
    branch : str or sequence of str, optional
        Closed form only: keep just these branches (in this order).
    tol : float, optional
        Numeric: position tolerance (m); orientation tolerance is ``tol / size`` (rad), size being
        the arm's reach bound. Default ``1e-12 * size``.
    max_iter : int
        Numeric: Levenberg-Marquardt iterations per start (default 100).
    n_starts : int, optional
        Numeric: number of starts (default 12 for positions, 24 for poses); the starts are drawn
        uniformly within the joint limits (or over a turn / the arm's size) from ``seed``.
    seed : int
        Numeric: seed of the starts; the result is deterministic.

    Returns
    -------
    IKSolutions
        ``q`` of shape (..., k, n); k = 4 for the closed form of a position, 8 for a pose (or
        ``len(branch)``); for the numeric solver k is the largest number of distinct solutions
        found for any target (at least 1).

    Raises
    ------
    ValueError
        Bad target, q0 or option; ``method="analytic"`` on an arm outside the family (for a pose:
        without a spherical wrist).
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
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
            raise ValueError(f"q0 must have shape (..., {n}) broadcasting against the targets' batch "
                             f"shape {batch}, got shape {q0.shape}")
    geom = None
    if pose and method in ("auto", "analytic"):
        from .inverse_wrist import wrist_geometry

        try:
            wgeom = wrist_geometry(robot)
        except NotInFamilyError:
            if method == "analytic":
                raise
            wgeom = None
        if wgeom is not None:
            return _ik_wrist(robot, wgeom, arr, batch, q0, branch)
    if method == "analytic":
        geom = family_geometry(robot)
    elif method == "auto" and not pose:
        try:
            geom = family_geometry(robot)
        except NotInFamilyError:
            geom = None
    if geom is not None:
        return _ik_analytic(robot, geom, arr, batch, q0, branch)
    if branch is not None:
        raise ValueError("branch labels exist only for the closed-form solution; this target is solved "
                         "numerically (use .nearest(q) or q0 to pick a solution)")
    return _ik_numeric(robot, arr, pose, batch, q0, tol, max_iter, n_starts, seed)


def _const(value, dtype=bool, shape=()):
    a = np.full(shape, value, dtype=dtype)
    a.setflags(write=False)
    return a


# Shared read-only results for the common single-target case (no flags raised).
_ONE_PLAIN = {k: _const(False, shape=(1,)) for k in _an._DIAG_BOOL}
_ONE_PLAIN.update(reachable=_const(True, shape=(1,)), distance=_const(0.0, float, (1,)),
                  beyond=_const(0, np.int8, (1,)), R=_const(0.0, float, (1,)), rho=_const(0.0, float, (1,)))
_TRUE, _FALSE, _VALID4 = _const(True), _const(False), _const(True, shape=(4,))


def _select(labels, branch):
    """The labels asked for by ``branch`` (one label or a sequence) and their slot indices."""
    want = (branch,) if isinstance(branch, str) else tuple(branch)
    if not want or any(b not in labels for b in want):
        raise ValueError(f"branch must be one of {labels} (or a sequence of them), got {branch!r}")
    return want, [labels.index(b) for b in want]


def _ik_analytic(robot, geom: FamilyGeometry, p, batch, q0, branch):
    if batch == () and branch is None and q0 is None:
        one = _an.solve_one(geom, float(p[0]), float(p[1]), float(p[2]))
        if one is not None:
            info = dict(kind="analytic", geom=geom, diag=_ONE_PLAIN, q1_free=0.0, q2_free=0.0)
            return IKSolutions(q=np.array(one), valid=_VALID4, branches=BRANCHES, reachable=_TRUE,
                               boundary=_FALSE, waist_axis=_FALSE, method="analytic", target=p,
                               robot=robot, info=info)
    N = int(math.prod(batch))
    p2 = p.reshape(N, 3)
    if q0 is None:
        q1f = q2f = 0.0
    else:
        q0b = np.broadcast_to(q0, batch + (3,)).reshape(N, 3)
        q1f, q2f = q0b[:, 0], q0b[:, 1]
    q, d = _an.solve(geom, p2, q1f, q2f)
    labels = BRANCHES
    if branch is not None:
        labels, sel = _select(BRANCHES, branch)
        q = q[:, sel]
    k = len(labels)
    reach = d["reachable"]
    info = dict(kind="analytic", geom=geom, diag=d, q1_free=q1f, q2_free=q2f)
    return IKSolutions(
        q=q.reshape(batch + (k, 3)),
        valid=np.broadcast_to(reach.reshape(batch + (1,)), batch + (k,)),
        branches=labels, reachable=reach.reshape(batch), boundary=d["boundary"].reshape(batch),
        waist_axis=d["waist_axis"].reshape(batch), method="analytic", target=p, robot=robot,
        info=info)


_VALID8 = _const(True, shape=(8,))


def _ik_wrist(robot, wgeom, T, batch, q0, branch):
    from . import inverse_wrist as _wr

    if batch == () and branch is None and q0 is None:
        one = _wr.solve_one(wgeom, T)
        if one is not None:
            info = dict(kind="analytic", geom=wgeom.arm_geom, diag=_ONE_PLAIN, q1_free=0.0, q2_free=0.0)
            return IKSolutions(q=np.array(one), valid=_VALID8, branches=_wr.WRIST_BRANCHES, reachable=_TRUE,
                               boundary=_FALSE, waist_axis=_FALSE, method="analytic", target=T,
                               robot=robot, info=info)
    N = int(math.prod(batch))
    q0b = None if q0 is None else np.broadcast_to(q0, batch + (6,)).reshape(N, 6)
    q, arm, wrist_ok, singular = _wr.solve(wgeom, T.reshape(N, 4, 4), q0b)
    labels = _wr.WRIST_BRANCHES
    reach_arm = np.asarray(arm.reachable).reshape(N)
    valid = reach_arm[:, None] & wrist_ok
    if branch is not None:
        labels, sel = _select(labels, branch)
        q, valid, wrist_ok, singular = q[:, sel], valid[:, sel], wrist_ok[:, sel], singular[:, sel]
    k = len(labels)
    info = dict(arm._info)
    info["wrist"] = {"ok": wrist_ok, "singular": singular,
                     "q4_free": 0.0 if q0b is None else q0b[:, 3]}
    return IKSolutions(
        q=q.reshape(batch + (k, 6)), valid=valid.reshape(batch + (k,)), branches=labels,
        reachable=(reach_arm & np.any(wrist_ok, axis=-1)).reshape(batch),
        boundary=np.asarray(arm.boundary).reshape(batch), waist_axis=np.asarray(arm.waist_axis).reshape(batch),
        method="analytic", target=T, robot=robot, info=info)


def _positive(value, name, kind=float):
    what = "a positive integer" if kind is int else "positive"
    return positive_number(value, name, what, integer=kind is int)


def _ik_numeric(robot, arr, pose, batch, q0, tol, max_iter, n_starts, seed):
    n = robot.dof
    L = _nu.arm_size(robot)
    tol = 1e-12 * L if tol is None else _positive(tol, "tol")
    max_iter = _positive(max_iter, "max_iter", int)
    n_starts = (24 if pose else 12) if n_starts is None else _positive(n_starts, "n_starts", int)
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise ValueError(f"seed must be an integer, got {seed!r}")
    B = int(math.prod(batch))
    if pose:
        T = arr.reshape(B, 4, 4)
        tp, tR = T[:, :3, 3], T[:, :3, :3]
    else:
        tp, tR = arr.reshape(B, 3), None
    first, restarts = _nu.starts_for(robot, n_starts, int(seed), L)
    starts = np.broadcast_to(first, (B, n_starts, n)).copy()
    if q0 is not None:
        starts[:, 0] = np.broadcast_to(q0, batch + (n,)).reshape(B, n)
    qs, conv, perr, oerr, _ = _nu.solve(robot, tp, tR, starts, tol, max_iter, restarts)
    cost = perr / L + (0.0 if oerr is None else oerr)
    order, kept, count = _nu.distinct(qs, conv, cost, robot.revolute, L)
    k = max(1, int(count.max()) if count.size else 1)
    order = order[:, :k]
    q = np.take_along_axis(qs, order[..., None], axis=1)
    valid = kept[:, :k]
    best = np.min(cost, axis=1)
    ib = np.argmin(cost, axis=1)
    info = dict(kind="numeric", n_starts=n_starts, max_iter=max_iter, tol=tol,
                best_perr=np.take_along_axis(perr, ib[:, None], 1)[:, 0],
                best_oerr=None if oerr is None else np.take_along_axis(oerr, ib[:, None], 1)[:, 0],
                best_cost=best, pose=pose, found=count > 0, reach=robot.reach)
    if not pose and np.all(robot.revolute):
        dist = np.linalg.norm(tp - robot.T_world_base[:3, 3], axis=-1)
        info["beyond_reach"] = dist - robot.reach
        info["base_distance"] = dist
    return IKSolutions(q=q.reshape(batch + (k, n)), valid=valid.reshape(batch + (k,)),
                       branches=tuple(f"solution {i + 1}" for i in range(k)),
                       reachable=(count > 0).reshape(batch), boundary=np.zeros(batch, bool),
                       waist_axis=np.zeros(batch, bool), method="numeric", target=arr, robot=robot,
                       info=info)


# ---------------------------------------------------------------------------------------------
def _fmt(x) -> np.ndarray:
    return np.char.mod("%.4g", np.asarray(x, dtype=float))


def _join(parts: list[np.ndarray], shape) -> np.ndarray:
    """Join string arrays with '; ', skipping empty ones."""
    out = np.full(shape, "", dtype=object)
    for part in parts:
        part = part.astype(object)
        sep = np.where((out != "") & (part != ""), "; ", "")
        out = out + sep + part
    return out


def _reasons(sol: IKSolutions) -> np.ndarray:
    info = sol._info
    batch = sol.batch_shape
    if info["kind"] == "analytic":
        out = _analytic_reasons(info, int(math.prod(batch)))
        if "wrist" in info:  # the arm's closed form placed the wrist centre, not the tool point
            arm = np.char.replace(out.astype(str), "out of reach by", "the wrist centre is out of reach by")
            out = _join([arm.astype(object), _wrist_reasons(info["wrist"], int(math.prod(batch)))], out.shape)
    else:
        out = _numeric_reasons(info, int(math.prod(batch)))
    if "limits_dropped" in info:
        dropped = np.asarray(info["limits_dropped"]).reshape(-1)
        out = _join([out, np.where(dropped, "no solution within the joint limits", "")], out.shape)
    return out.reshape(batch)


def _analytic_reasons(info, N) -> np.ndarray:
    d = info["diag"]
    g = info["geom"]
    flagged = np.flatnonzero(~d["reachable"] | d["boundary"] | d["waist_axis"] | d["shoulder_free"])
    out = np.full(N, "", dtype=object)
    if flagged.size == 0:
        return out
    f = {k: np.asarray(v)[flagged] for k, v in d.items()}
    M = flagged.size
    far = np.char.add(np.char.add("out of reach by ", _fmt(f["distance"])), " m: ")
    R, rho = _fmt(f["R"]), _fmt(f["rho"])
    why = np.where(
        f["beyond"] == 1,
        np.char.add(np.char.add(R, " m from the shoulder, the stretched arm reaches "),
                    f"{g.r_max:.6g} m"),
        np.where(
            f["beyond"] == 2,
            np.char.add(np.char.add(R, " m from the shoulder, the folded arm comes no closer than "),
                        f"{g.r_min:.6g} m"),
            np.char.add(np.char.add(rho, " m from the waist axis, inside the cylinder of radius "),
                        f"{abs(g.h):.6g} m that the shoulder offset leaves")))
    parts = [np.where(~f["reachable"], np.char.add(far, why), "")]
    ok = f["reachable"]
    parts.append(np.where(ok & f["stretched"], "on the workspace boundary: arm stretched, elbow branches "
                          "coincide", ""))
    parts.append(np.where(ok & f["folded"], "on the workspace boundary: arm folded, elbow branches "
                          "coincide", ""))
    parts.append(np.where(ok & f["cylinder"], "on the workspace boundary: on the shoulder-offset "
                          "cylinder, front and back branches coincide", ""))
    q1 = np.broadcast_to(info["q1_free"], (N,))[flagged]
    q2 = np.broadcast_to(info["q2_free"], (N,))[flagged]
    parts.append(np.where(ok & f["waist_axis"], np.char.add(np.char.add(
        "on the waist axis: q1 is free, set to ", _fmt(q1)), " (front and back branches coincide)"), ""))
    parts.append(np.where(ok & f["shoulder_free"], np.char.add(
        "at the shoulder point: q2 is free, set to ", _fmt(q2)), ""))
    out[flagged] = _join(parts, (M,))
    return out


def _wrist_reasons(w, N) -> np.ndarray:
    out = np.full(N, "", dtype=object)
    sing = np.any(w["singular"], axis=-1)
    cannot = ~np.any(w["ok"], axis=-1)
    if sing.any():
        q4 = np.broadcast_to(w["q4_free"], (N,))
        out = np.where(sing, np.char.add(np.char.add(
            "wrist singular: axes 4 and 6 in line, only q4 + q6 (or q4 - q6) is fixed; q4 set to ", _fmt(q4)),
            " (flip and noflip coincide)"), out)
    if cannot.any():
        out = np.where(cannot, "the wrist cannot turn to this orientation", out)
    return out


def _numeric_reasons(info, N) -> np.ndarray:
    out = np.full(N, "", dtype=object)
    idx = np.flatnonzero(~info["found"])
    if idx.size == 0:
        return out
    res = np.char.add(np.char.add("best position residual ", _fmt(info["best_perr"][idx])), " m")
    if info["best_oerr"] is not None:
        res = np.char.add(np.char.add(np.char.add(res, ", orientation "), _fmt(info["best_oerr"][idx])),
                          " rad")
    msg = np.char.add(f"no solution found within tol = {info['tol']:.3g} m from {info['n_starts']} starts "
                      f"x {info['max_iter']} iterations: ", res)
    msg = np.char.add(msg, "; the target is out of reach, or near a singular configuration (try a larger "
                      "max_iter or n_starts, or a looser tol)")
    if "beyond_reach" in info:
        beyond = info["beyond_reach"][idx]
        far = np.char.add(np.char.add(np.char.add(np.char.add(
            "out of reach by at least ", _fmt(beyond)), " m: the target is "),
            _fmt(info["base_distance"][idx])),
            f" m from the base, the arm reaches at most {info['reach']:.4g} m")
        msg = np.where(beyond > info["tol"], far, msg)
    out[idx] = msg
    return out
