"""Numeric IK: multi-start damped least squares (Levenberg-Marquardt) that looks for every solution.

:func:`search` runs rounds of starts for every target: random starts, then the solution-family moves
(:func:`family_seeds`) and, next to a singular fold, the step across it (:func:`fold_seeds`) of each
new solution, topped up with random starts, until a round finds no new distinct solution. All starts
of all targets of a round are one batch of independent problems for :func:`solve` (flat (M, n)
arrays; the Python loop runs over iterations only). The pose
components can be weighted (:func:`pose_weights`, the Robotics Toolbox's ``mask``). A redundant arm
(more joints than a pose fixes) gets :func:`nearest_solution` instead: the solution nearest a
reference within the joint limits.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import _batch
from .._checks import finite_array
from ..errors import InputError
from .inverse_analytic import wrap_inplace
from .jacobian import _pose_jacobian_columns, _tool_and_jacobian

DEDUPE = 1e-6  # solutions closer than this (rad, or fraction of the arm's size) are the same one
SEED_NEAR = 1e-3  # a family seed this near a known solution would only find it again: not run
NEAR = 1e-6  # an end point this close to its target (scaled residual) that did not converge is polished
POLISH = 3  # Gauss-Newton steps of the polish
STALL = 4  # a start that gains less than 1 % in this many iterations in a row is given up
FOLD_SIGMA = 0.05  # a solution whose task Jacobian's smallest singular value is below this is near a fold
FOLD_STEP = 1e-3  # rad: the secant step along the near-null direction (fold_seeds)
FOLD_REACH = math.pi  # rad: the farthest fold a fold seed is made for


def later_starts(n_starts: int) -> int:
    """Starts of each round after the first (family seeds topped up with random starts): half the
    first round's ``n_starts`` (at least 1). The first round's random starts find the large basins;
    the later rounds' seeds find the family members, and their random starts the rest."""
    return max(1, n_starts // 2)
COMPONENTS = ("x", "y", "z", "rx", "ry", "rz")


def pose_weights(weights, pose: bool) -> np.ndarray | None:
    """The checked weights of the pose components (x, y, z, rx, ry, rz), shape (6,) for a pose or
    (3,) for a position target, or None for "all 1" (the plain problem).

    The residual is that of the Robotics Toolbox's ``ikine`` and its ``mask``: the position
    difference (target - tool, world frame) and the rotation vector of ``R_target R_tool^T`` (world
    frame); the solver minimises ``sum w_i e_i^2`` and a component with weight 0 is free. Ignoring
    ``rz`` therefore accepts any tool orientation that differs from the target's by a turn about the
    world z axis. Six non-negative finite numbers, not all 0; a position target has no orientation,
    so its rx, ry, rz must be 0.
    """
    if weights is None:
        return None
    w = finite_array(weights, (6,), "weights")
    if np.any(w < 0) or not np.any(w > 0):
        raise InputError(f"weights must be 6 non-negative numbers (x, y, z, rx, ry, rz), not all 0, got {w.tolist()}")
    if not pose:
        if np.any(w[3:] != 0):
            raise InputError("weights: a position target has no orientation, so rx, ry, rz must be 0 "
                             f"(or give a 4 x 4 pose), got {w.tolist()}")
        w = w[:3]
    if np.all(w == 1.0):
        return None
    return w


@dataclass(frozen=True, eq=False)
class NumericDiagnostics:
    """What the numeric solver did, arrays over the B targets solved.

    ``found`` (B,): at least one solution; ``best_perr``, ``best_oerr`` (B,) the residuals (m, rad)
    of the best end point (``best_oerr`` None for positions); ``tol`` (m), ``max_iter``; ``n_starts``
    the random starts of the first round and ``rounds`` (B,) how many rounds each target took: a new round
    follows as long as the last one found a solution not seen before, up to ``max_rounds``;
    ``exhausted`` (B,) the last round found nothing new (the search says it has them all);
    ``starts`` (B,) the starts run in all, ``last_round`` (B,) those of the last round,
    ``solutions`` (B,) the distinct solutions found. ``redundant``: the arm has more joints than
    the target fixes (one solution, the nearest to ``q0`` within the joint limits, is returned).
    ``beyond_reach``, ``base_distance`` (B,) for position targets on an all-revolute arm (m), else
    None; ``reach`` the arm's bound (m). ``weights``: the pose components' weights
    (:func:`pose_weights`; None: all 1), by which the residuals are measured. ``closest``: for a pose
    on an arm of fewer than 6 joints, the closest poses (:class:`~.inverse_closest.ClosestPose`, arrays
    over the B targets, NaN where a solution was found), else None.
    """

    found: np.ndarray
    best_perr: np.ndarray
    best_oerr: np.ndarray | None
    tol: float
    max_iter: int
    n_starts: int
    rounds: np.ndarray
    max_rounds: int
    exhausted: np.ndarray
    starts: np.ndarray
    last_round: np.ndarray
    solutions: np.ndarray
    redundant: bool
    reach: float
    pose: bool
    beyond_reach: np.ndarray | None = None
    base_distance: np.ndarray | None = None
    weights: np.ndarray | None = None
    closest: object = None

    @property
    def distance(self):
        return None


@dataclass(frozen=True, eq=False)
class NumericSearch:
    """How a numeric IK search went, arrays of the targets' batch shape (``IKSolutions.search``).

    ``starts``: starts run in all; ``rounds``: rounds of starts; ``last_round``: starts in the last
    round; ``solutions``: distinct solutions found; ``complete``: the last round found nothing new,
    so the search stopped with every solution it could find (False: it stopped at the round limit
    while still finding new ones). ``redundant``: a redundant arm, whose solutions form a continuum;
    one, the nearest to ``q0`` within the joint limits, is returned.
    """

    starts: np.ndarray
    rounds: np.ndarray
    last_round: np.ndarray
    solutions: np.ndarray
    complete: np.ndarray
    redundant: bool


def arm_size(robot) -> float:
    """A length (m) that sets the arm's scale: the reach of its fixed lengths plus each prismatic
    joint's travel (its limit span, or 1 m when it has no limits); 1 m if that is zero."""
    r = robot.reach
    lim = robot.joint_limits
    for i in np.flatnonzero(~robot.revolute):
        span = lim[i, 1] - lim[i, 0]
        r += span if np.isfinite(span) else 1.0
    return r if r > 0 else 1.0


def rotation_vector(R: np.ndarray) -> np.ndarray:
    """Axis times angle (..., 3) of rotations R (..., 3, 3), angle in [0, pi] (the plain reference of
    :func:`rotation_error_columns`)."""
    v = 0.5 * np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0],
                        R[..., 1, 0] - R[..., 0, 1]], -1)
    s = np.linalg.norm(v, axis=-1)
    c = np.clip(0.5 * (np.trace(R, axis1=-2, axis2=-1) - 1.0), -1.0, 1.0)
    theta = np.arctan2(s, c)
    small = s < 1e-300
    factor = np.where(small, 1.0, theta / np.where(small, 1.0, s))
    out = v * factor[..., None]
    near_pi = c < -0.99   # theta > 172 deg: sin(theta) < 0.14, v loses digits
    if np.any(near_pi):
        out[near_pi] = _near_half_turn(R[near_pi], c[near_pi], v[near_pi], theta[near_pi])
    return out


def _near_half_turn(R, c, v, theta):
    """Rotation vectors (m, 3) of rotations R (m, 3, 3) turned by nearly half a turn (cos theta = c
    (m,) < -0.99, where ``sin(theta)`` is small and v (m, 3), the vector part, has lost digits): the
    axis from the symmetric part, the sign from v."""
    Bm = 0.5 * (R + np.swapaxes(R, -1, -2)) - c[:, None, None] * np.eye(3)
    diag = np.diagonal(Bm, axis1=-2, axis2=-1)
    k = np.argmax(diag, axis=-1)
    col = np.take_along_axis(Bm, k[:, None, None], axis=-1)[..., 0]
    axis = col / np.linalg.norm(col, axis=-1, keepdims=True)
    sign = np.where(np.sum(axis * v, -1) < 0, -1.0, 1.0)
    return axis * (sign * theta)[:, None]


def rotation_error_columns(C: np.ndarray, Ct: np.ndarray) -> np.ndarray:
    """The rotation vector (3, N) of ``R_target R^T``, component-major: C and Ct (3, 3, N) hold the
    columns of R and of R_target (``C[k]`` is column k). :func:`rotation_vector`'s result from one
    product G = ``R R_target^T`` (3, 3, N) (the transpose of the error rotation), without forming
    (N, 3, 3) matrices: v = vee of G's skew part, cos theta from its trace."""
    G = np.einsum("kin,kjn->ijn", C, Ct).reshape(9, -1)
    v = G[[5, 6, 1]] - G[[7, 2, 3]]                    # twice vee of the skew part
    v *= 0.5
    s = np.sqrt(np.einsum("in,in->n", v, v))
    c = G[0] + G[4]
    c += G[8]
    c -= 1.0
    c *= 0.5
    np.clip(c, -1.0, 1.0, out=c)
    theta = np.arctan2(s, c)
    out = v * (theta / np.maximum(s, 1e-300))          # s = 0: v = 0, and so is the vector
    near_pi = np.flatnonzero(c < -0.99)   # as in rotation_vector
    if near_pi.size:
        out[:, near_pi] = _half_turn_columns(G[:, near_pi], c[near_pi], v[:, near_pi], theta[near_pi])
    return out


def _half_turn_columns(G, c, v, theta):
    """:func:`_near_half_turn` component-major: G (9, m) the entries of ``R R_target^T`` (row-major),
    c, theta (m,), v (3, m); returns the rotation vectors (3, m)."""
    m = c.size
    G = G.reshape(3, 3, m)
    B = G + G.transpose(1, 0, 2)
    B *= 0.5                                            # the symmetric part, less c I on the diagonal:
    diag = np.arange(3)
    B[diag, diag] -= c
    col = B[:, np.argmax(B[diag, diag], axis=0), np.arange(m)]
    axis = col / np.sqrt(np.einsum("in,in->n", col, col))
    return axis * np.where(np.einsum("in,in->n", axis, v) < 0, -theta, theta)


def root_weights(weights, pose: bool) -> np.ndarray:
    """``sqrt`` of the checked weights (:func:`pose_weights`; None: all 1), shape (6,) or (3,)."""
    return np.ones(6 if pose else 3) if weights is None else np.sqrt(weights)


def log_jacobian_inverse(phi: np.ndarray, W: np.ndarray) -> np.ndarray:
    """``Jr^-1(phi) @ W`` (..., 3, k) for rotation vectors phi (..., 3) and W (..., 3, k).

    The rate of the rotation vector phi of ``R_target R^T`` is ``-Jr^-1(phi) omega`` when the tool
    turns at omega (world frame), with ``Jr^-1 x = x + phi x x / 2 + c(t) (phi (phi . x) - t^2 x)``,
    t = |phi|, ``c = (1 - (t/2) cot(t/2)) / t^2`` (1/12 + t^2/720 for small t)."""
    t2 = np.einsum("...i,...i->...", phi, phi)
    small = t2 < 1e-8
    ts = np.sqrt(np.where(small, 1.0, t2))
    c = np.where(small, 1.0 / 12.0 + t2 / 720.0, (1.0 - 0.5 * ts / np.tan(0.5 * ts)) / (ts * ts))
    f = phi[..., :, None]
    cross = np.stack([f[..., 1, :] * W[..., 2, :] - f[..., 2, :] * W[..., 1, :],
                      f[..., 2, :] * W[..., 0, :] - f[..., 0, :] * W[..., 2, :],
                      f[..., 0, :] * W[..., 1, :] - f[..., 1, :] * W[..., 0, :]], axis=-2)
    dot = np.einsum("...i,...ik->...k", phi, W)
    cc = c[..., None, None]
    return W * (1.0 - cc * t2[..., None, None]) + 0.5 * cross + cc * f * dot[..., None, :]


def _task(robot, q, target_p, target_R, L, sw):
    """The least-squares problem at q (M, n): scaled residual e (M, 3 or 6), weighted position and
    orientation errors (M,) (orientation None for a position target), and the Jacobian of -e (M,
    rows, n) in joint units (columns of prismatic joints per metre). The plain version, on
    (M, 3, 3) matrices (used by :func:`nearest_solution`, :func:`polish`, :func:`fold_seeds`);
    :func:`solve` runs the component-major :func:`_task_columns`, tested against it.

    The rows are ``sw`` (root weights) times: position error / L, and the rotation vector phi of
    ``R_target R_tool^T`` (rad). Its Jacobian rows are the angular rows of the arm's Jacobian, the
    rate of phi where phi = 0 (where the orientation converges); when some but not all orientation
    components are free (a weight of 0), the free one's error stays large and the rows are the
    exact ``Jr^-1(phi)`` times the angular rows (:func:`log_jacobian_inverse`), without which the
    Gauss-Newton steps bend away. The errors are the norms of ``sw`` times each part (the plain
    norms for weights 1).
    """
    pose = target_R is not None
    pos, rot, J = _tool_and_jacobian(robot, q, rotation=pose, angular=pose)
    ep = (target_p - pos) * sw[:3]
    perr = np.sqrt(np.einsum("ij,ij->i", ep, ep))
    J[:, :3] *= (sw[:3] / L)[:, None]
    if not pose:
        return ep / L, perr, None, J
    phi = rotation_vector(target_R @ np.swapaxes(rot, -1, -2))
    if np.any(sw[3:] == 0) and np.any(sw[3:] > 0):
        J[:, 3:] = log_jacobian_inverse(phi, J[:, 3:])
    J[:, 3:] *= sw[3:, None]
    eo = phi * sw[3:]
    return np.concatenate([ep / L, eo], -1), perr, np.sqrt(np.einsum("ij,ij->i", eo, eo)), J


@dataclass(frozen=True)
class _Scaling:
    """How :func:`_task_columns` scales the Jacobian, worked out once per :func:`solve`: ``lin`` the
    linear rows' factor (``sw / L`` times the column scaling: a number, or (3, n, 1) where it
    differs by row or column), ``ang`` the angular rows' (None: all 1), ``exact_log`` whether the
    exact log-map Jacobian is needed (some orientation weights 0, some not), ``weighted`` whether
    some weight is not 1."""

    lin: float | np.ndarray
    ang: np.ndarray | None
    exact_log: bool
    weighted: bool


def _scaling(sw, L: float, colscale) -> _Scaling:
    """The :class:`_Scaling` for root weights sw (6,) or (3,), arm size L and column factors (n,)."""
    lin = sw[:3, None] / L * colscale
    ang = sw[3:, None] * colscale
    return _Scaling(lin=float(lin[0, 0]) if np.all(lin == lin[0, 0]) else lin[..., None],
                    ang=None if ang.size == 0 or np.all(ang == 1.0) else ang[..., None],
                    exact_log=bool(np.any(sw[3:] == 0) and np.any(sw[3:] > 0)), weighted=bool(np.any(sw != 1.0)))


def _task_columns(robot, q, tp, Ct, L, sw, scaling: _Scaling):
    """:func:`_task` for the Levenberg-Marquardt loop, component-major: targets tp (3, M) and Ct
    (3, 3, M) (columns of R_target, :func:`rotation_error_columns`; None for a position target),
    ``scaling`` the Jacobian's row and column factors (:func:`_scaling`: ``sw / L`` and ``sw`` by
    row, prismatic columns times L). Returns the residual e (rows, M), the errors perr, oerr (M,)
    (oerr None for a position target) and the scaled Jacobian of -e as an (M, rows, n) view of a
    (rows, n, M) array: :func:`_task`'s times the column scaling (tests/test_ik_numeric.py checks the
    two against each other), from :func:`kinedyn.kinematics.jacobian._pose_jacobian_columns`."""
    pose = Ct is not None
    C, p, J = _pose_jacobian_columns(robot, q, angular=pose)
    e = np.empty((6 if pose else 3, q.shape[0]))
    ep = np.subtract(tp, p, out=e[:3])
    if scaling.weighted:
        ep *= sw[:3, None]
    perr = np.sqrt(np.einsum("in,in->n", ep, ep))
    ep /= L
    J[:3] *= scaling.lin
    if not pose:
        return e, perr, None, J.transpose(2, 0, 1)
    phi = e[3:]
    phi[...] = rotation_error_columns(C, Ct)
    if scaling.exact_log:
        Jv = J.transpose(2, 0, 1)
        Jv[:, 3:] = log_jacobian_inverse(phi.T, Jv[:, 3:])
    if scaling.ang is not None:
        J[3:] *= scaling.ang
    if scaling.weighted:
        phi *= sw[3:, None]
    return e, perr, np.sqrt(np.einsum("in,in->n", phi, phi)), J.transpose(2, 0, 1)


def random_starts(robot, n_starts: int, seed, L: float, limits: bool = False) -> np.ndarray:
    """Deterministic start configurations (n_starts, n): revolute joints uniform over (-pi, pi]
    (a whole turn: every solution is looked for, inside the joint limits or not, as the closed
    forms do), prismatic ones uniform within their limits, or over [-L, L] where they have none.
    ``limits``: revolute joints within their limits too (where they have them)."""
    rng = np.random.default_rng(seed)
    lim = robot.joint_limits
    rev = robot.revolute
    lo = np.where(np.isfinite(lim[:, 0]), lim[:, 0], np.where(rev, -math.pi, -L))
    hi = np.where(np.isfinite(lim[:, 1]), lim[:, 1], np.where(rev, math.pi, L))
    if not limits:
        lo, hi = np.where(rev, -math.pi, lo), np.where(rev, math.pi, hi)
    return lo + (hi - lo) * rng.uniform(size=(n_starts, robot.dof))


def solve(robot, target_p, target_R, q, tol: float, max_iter: int, weights=None):
    """Levenberg-Marquardt from every start, each on its own target: M independent problems.

    Each iteration solves ``(J^T J + lambda I) dq = J^T e`` (:func:`damped_step`; J the analytic
    Jacobian, position rows divided by the arm's size L, e the residual: position / L and the
    rotation vector of the orientation error, see :func:`_task`; with ``weights`` (:func:`pose_weights`) each row times
    ``sqrt(weight)``) and takes the step if it lowers ``|e|^2`` (lambda * 0.3), else stays
    (lambda * 3); a step is at most half a turn. A start stops when it converges (position error
    <= ``tol``, orientation error <= ``tol / L``, both weighted), when it stalls (:data:`STALL` iterations in a
    row rejected or gaining less than 1 %: a local minimum, or the slow valley of a near-singular
    fold, where a fresh start does better than more iterations), or after ``max_iter``.

    Parameters
    ----------
    target_p : (M, 3) ; target_R : (M, 3, 3) or None (a position target)
    q : (M, n) start configurations

    Returns
    -------
    q (M, n) end points (revolute angles wrapped to (-pi, pi]), converged (M,), weighted position
    error (M,), weighted orientation error (M,) or None.
    """
    M, n = q.shape
    L = arm_size(robot)
    pose = target_R is not None
    rev = robot.revolute
    colscale = np.where(rev, 1.0, L)       # prismatic variables measured in arm lengths
    all_revolute = bool(np.all(rev))
    ang_tol = tol / L
    sw = root_weights(weights, pose)
    scaling = _scaling(sw, L, colscale)

    def evaluate(qs, tp, Ct):
        """Cost |e|^2, errors, normal matrix J^T J (A, n, n), gradient J^T e (A, n), converged."""
        e, perr, oerr, J = _task_columns(robot, qs, tp, Ct, L, sw, scaling)
        ok = perr <= tol
        if oerr is not None:
            ok &= oerr <= ang_tol
        H = np.swapaxes(J, -1, -2) @ J
        return np.einsum("in,in->n", e, e), perr, oerr, H, np.einsum("mji,jm->mi", J, e), ok

    q = np.array(q, dtype=float)
    tp = np.ascontiguousarray(np.asarray(target_p, dtype=float).T)                     # (3, M)
    Ct = None if not pose else np.ascontiguousarray(np.asarray(target_R, dtype=float).transpose(2, 1, 0))
    cost, perr, oerr, H, g, conv = evaluate(q, tp, Ct)
    err = np.stack([perr, perr if oerr is None else oerr])   # (2, M) the errors of each end point
    # Active-set arrays: only problems still iterating are carried along; accepted steps only
    # ever lower the cost, so the end point of a problem is its best point (written back to q and
    # err when the problem leaves the set). The normal matrix and gradient are those of the
    # current point: a rejected step changes only the damping.
    a_idx = np.flatnonzero(~conv)
    aq, aH, ag, acost, aerr = q[a_idx], H[a_idx], g[a_idx], cost[a_idx], err[:, a_idx]
    atp, aCt = tp[:, a_idx], None if Ct is None else Ct[..., a_idx]
    alam = np.full(a_idx.size, 1e-2)
    astall = np.zeros(a_idx.size, np.int64)
    for _ in range(max_iter):
        if a_idx.size == 0:
            break
        Hd = aH.copy()
        Hd.reshape(-1, n * n)[:, :: n + 1] += alam[:, None]        # J^T J + lambda I
        step = damped_step(Hd, ag)
        big = np.abs(step).max(axis=-1)
        over = big > math.pi
        if over.any():                                                    # at most half a turn
            step[over] *= (math.pi / big[over])[:, None]
        qc = aq + (step if all_revolute else step * colscale)
        ccost, cperr, coerr, cH, cg, cok = evaluate(qc, atp, aCt)
        acc = ccost < acost
        # Accept: move, relax the damping; reject: stay, stiffen it.
        astall = np.where(acc & (ccost < 0.99 * acost), 0, astall + 1)
        alam = np.where(acc, np.maximum(alam * 0.3, 1e-15), alam * 3.0)
        np.copyto(aq, qc, where=acc[:, None])
        np.copyto(aH, cH, where=acc[:, None, None])
        np.copyto(ag, cg, where=acc[:, None])
        np.copyto(acost, ccost, where=acc)
        np.copyto(aerr[0], cperr, where=acc)
        if coerr is not None:
            np.copyto(aerr[1], coerr, where=acc)
        now = acc & cok
        keep = ~now & (astall < STALL) & (alam < 1e12)
        if not keep.all():
            out = ~keep
            done = a_idx[out]
            q[done], err[:, done], conv[done] = aq[out], aerr[:, out], now[out]
            a_idx, aq, aH, ag, acost, aerr = a_idx[keep], aq[keep], aH[keep], ag[keep], acost[keep], aerr[:, keep]
            alam, astall, atp = alam[keep], astall[keep], atp[:, keep]
            if aCt is not None:
                aCt = aCt[..., keep]
    q[a_idx], err[:, a_idx] = aq, aerr                 # those still iterating at max_iter
    wrap_revolute(q, rev)
    return q, conv, err[0], None if oerr is None else err[1]


def polish(robot, tp, tR, q, tol: float, L: float, weights=None):
    """Up to :data:`POLISH` Gauss-Newton steps ``dq = J^+ e`` (no damping) from end points q (P, n) that
    stopped next to a solution without converging; each step kept only where it lowers the residual.
    Next to a near-singular solution the damping of :func:`solve` stays far above the small singular
    value squared and its steps stall short of ``tol``; the undamped step goes the rest of the way.
    Returns q (P, n) (revolute angles wrapped), converged (P,), weighted position and orientation
    errors (P,) (orientation None for positions)."""
    pose = tR is not None
    sw = root_weights(weights, pose)
    colscale = np.where(robot.revolute, 1.0, L)
    q = np.array(q, dtype=float)
    e, perr, oerr, J = _task(robot, q, tp, tR, L, sw)
    cost = np.einsum("ij,ij->i", e, e)
    for _ in range(POLISH):
        step = np.einsum("pij,pj->pi", np.linalg.pinv(J * colscale, rcond=1e-13), e) * colscale
        qc = q + step
        ce, cperr, coerr, cJ = _task(robot, qc, tp, tR, L, sw)
        ccost = np.einsum("ij,ij->i", ce, ce)
        acc = ccost < cost
        q, e, J, cost = np.where(acc[:, None], qc, q), np.where(acc[:, None], ce, e), \
            np.where(acc[:, None, None], cJ, J), np.where(acc, ccost, cost)
        perr = np.where(acc, cperr, perr)
        if pose:
            oerr = np.where(acc, coerr, oerr)
    conv = perr <= tol
    if pose:
        conv &= oerr <= tol / L
    wrap_revolute(q, robot.revolute)
    return q, conv, perr, oerr


#: Problems from which :func:`damped_step` solves component-major (below, LAPACK's per-matrix call is faster).
COLUMNS_MIN = 384


def damped_step(A: np.ndarray, g: np.ndarray) -> np.ndarray:
    """The Levenberg-Marquardt step ``A^-1 g``, (M, n), for A = J^T J + lambda I (M, n, n) and g (M, n).

    ``np.linalg.solve`` (the reference: one LAPACK call per matrix) below :data:`COLUMNS_MIN`
    problems; from there :func:`cholesky_solve_columns`, 2-3x faster on thousands of 6 x 6 systems
    (tests/test_ik_numeric.py checks the two against each other).

    In exact arithmetic A is positive definite, but lambda (down to 1e-15) can vanish in the rounding of a
    large diagonal: with weights of 100 or more, two joints on one axis give two equal columns of J and an
    exactly singular A, on which ``np.linalg.solve`` raises (and the Cholesky meets a pivot that is not
    positive). Then the batch (the Cholesky: those problems) takes the least-squares step of least norm
    (``pinv``), which is the same step wherever A is regular."""
    if A.shape[0] >= COLUMNS_MIN:
        x = cholesky_solve_columns(A.transpose(1, 2, 0).copy(), np.ascontiguousarray(g.T)).T
        bad = ~np.all(np.isfinite(x), axis=-1)
        if bad.any():
            x[bad] = (np.linalg.pinv(A[bad]) @ g[bad, :, None])[..., 0]
        return x
    try:
        return np.linalg.solve(A, g[..., None])[..., 0]
    except np.linalg.LinAlgError:
        return (np.linalg.pinv(A) @ g[..., None])[..., 0]


def cholesky_solve_columns(A, b):
    """x (n, M) with ``A x = b``, component-major: A (n, n, M) symmetric positive definite (its lower
    triangle is read and overwritten by the Cholesky factor L, A = L L^T), b (n, M). The factor
    column by column, then the two triangular solves, each step one product over all M problems.
    Where a pivot is not positive (A not numerically positive definite) that problem's x is NaN."""
    n = A.shape[0]
    for j in range(n):
        Lj = A[j, :j]
        d = A[j, j] - np.einsum("kn,kn->n", Lj, Lj)
        A[j, j] = np.sqrt(np.where(d > 0.0, d, np.nan))
        if j + 1 < n:
            A[j + 1:, j] -= np.einsum("ikn,kn->in", A[j + 1:, :j], Lj)
            A[j + 1:, j] /= A[j, j]
    y = np.empty_like(b)
    for i in range(n):                          # L y = b
        y[i] = (b[i] - np.einsum("kn,kn->n", A[i, :i], y[:i])) / A[i, i]
    x = np.empty_like(b)
    for i in reversed(range(n)):                # L^T x = y
        x[i] = (y[i] - np.einsum("kn,kn->n", A[i + 1:, i], x[i + 1:])) / A[i, i]
    return x


def wrap_revolute(q: np.ndarray, revolute: np.ndarray) -> np.ndarray:
    """Wrap the revolute columns of q (..., n) to (-pi, pi] in place."""
    if np.all(revolute):
        return wrap_inplace(q)
    cols = np.flatnonzero(revolute)
    if cols.size:
        sub = q[..., cols]
        q[..., cols] = wrap_inplace(sub)
    return q


def joint_distance(a: np.ndarray, b: np.ndarray, revolute: np.ndarray, L: float) -> np.ndarray:
    """Max-norm distance between joint vectors: wrapped angle (rad) or length / L (prismatic)."""
    d = np.array(a - b, dtype=float)
    d = np.where(revolute, np.abs(wrap_inplace(d)), np.abs(d) / L)
    return np.max(d, axis=-1)


def family_seeds(q: np.ndarray, robot) -> np.ndarray:
    """Starts (..., 3, n) near the other members of the solution family of each solution q (..., n)
    of a 6R arm: with theta the DH joint angles (theta = theta0 + direction * q, theta0 the link's
    fixed theta plus its offset),

    * the **wrist flip** (theta4 + pi, -theta5, theta6 + pi): exact for a spherical wrist with
      right-angle twists, the usual industrial wrist;
    * the **elbow** mirrored (-theta3, theta2 + theta3: the forearm folded to the other side of the
      line from the shoulder, the upper arm turned to keep the wrist near);
    * the **shoulder** (theta1 + pi, -theta2: the arm leaning over the other way).

    On a general arm these are only good guesses; Levenberg-Marquardt takes them the rest of the
    way, and a found solution's own moves follow in the next round. Arms with fewer than 6 joints
    or with a prismatic one among the first 6 get none (shape (..., 0, n)).
    """
    n = q.shape[-1]
    if n < 6 or not np.all(robot.revolute[:6]):
        return np.zeros(q.shape[:-1] + (0, n))
    theta0 = np.array([step.theta0 for step in robot.joint_frames.steps])
    s = np.array([step.direction for step in robot.joint_frames.steps])
    th = theta0 + s * q
    wrist, elbow, shoulder = th.copy(), th.copy(), th.copy()
    wrist[..., 3] += math.pi
    wrist[..., 4] *= -1.0
    wrist[..., 5] += math.pi
    elbow[..., 2] *= -1.0
    elbow[..., 1] += th[..., 2]
    shoulder[..., 0] += math.pi
    shoulder[..., 1] *= -1.0
    return s * (np.stack([wrist, elbow, shoulder], axis=-2) - theta0)


def fold_seeds(robot, q, tp, tR, L: float, weights=None):
    """Starts (P, n) across the singular fold from solutions q (P, n) of targets (tp (P, 3), tR (P, 3, 3)
    or None) that are near a singular configuration, and which of them are made (P,), with the
    distance (P,) from each solution to its twin.

    Near a fold (the elbow of a 6R arm near stretched) two solutions lie close together on either side
    of it, along the near-null direction v of the task Jacobian J, and Levenberg-Marquardt, which creeps
    along the fold, rarely reaches the second from a random start. With J v = sigma u at the solution,
    ``s(t) = u^T J(q + t v) v`` is the signed smallest singular value along v; it vanishes at the fold
    ``t_f = -sigma h / (s(h) - sigma)`` (secant, h = :data:`FOLD_STEP`), and the twin sits about as far
    on the other side: the seed is ``q + 2 t_f v``. Made where sigma < :data:`FOLD_SIGMA` (J scaled as in
    :func:`solve`) and ``|t_f|`` < :data:`FOLD_REACH` rad; costs two Jacobians per solution checked.
    Close to the fold (the PUMA's elbow within milliradians of stretched) the seed lands within about
    1e-7 rad of the twin; farther away the fold bends and it is a guess that Levenberg-Marquardt takes
    the rest of the way. Small basins lie next to such folds: on general 6R arms most of the solutions
    that random starts miss have a twin across one that they found.
    """
    P, n = q.shape
    none = (np.zeros((0, n)), np.zeros(0, bool), np.zeros(0))
    if P == 0:
        return none
    pose = tR is not None
    if n != (6 if pose else 3) or (weights is not None and np.any(weights == 0)):
        return np.array(q), np.zeros(P, bool), np.zeros(P)
    sw = root_weights(weights, pose)
    colscale = np.where(robot.revolute, 1.0, L)
    J = _task(robot, q, tp, tR, L, sw)[3] * colscale
    U, S, Vt = np.linalg.svd(J)
    u, v, sigma = U[..., -1], Vt[..., -1, :], S[..., -1]
    near = sigma < FOLD_SIGMA
    seeds = np.array(q)
    made = np.zeros(P, bool)
    tf = np.zeros(P)
    if not near.any():
        return seeds, made, tf
    qn, un, vn, sn = q[near], u[near], v[near] / colscale, sigma[near]
    Jh = _task(robot, qn + FOLD_STEP * vn, tp[near], None if tR is None else tR[near], L, sw)[3] * colscale
    sh = np.einsum("pi,pij,pj->p", un, Jh, v[near])
    slope = sh - sn
    t = np.where(np.abs(slope) > 0, -sn * FOLD_STEP / np.where(slope == 0, 1.0, slope), np.inf)
    ok = np.abs(t) < FOLD_REACH
    idx = np.flatnonzero(near)
    seeds[idx] = qn + (2 * np.where(ok, t, 0.0))[:, None] * vn
    made[idx] = ok
    tf[idx] = np.where(ok, np.abs(2 * t) * np.max(np.abs(vn), axis=-1), 0.0)
    return seeds, made, tf


@dataclass(frozen=True, eq=False)
class SearchResult:
    """Distinct solutions per target in the order found (``q`` (B, K, n), ``kept`` (B, K), ``count``
    (B,)), the best residuals, and how the search went: ``rounds``, ``starts`` (B,) run in all,
    ``last_round`` (B,) starts of the last round (which found nothing new where ``exhausted``)."""

    q: np.ndarray
    kept: np.ndarray
    count: np.ndarray
    best_perr: np.ndarray
    best_oerr: np.ndarray | None
    rounds: np.ndarray
    exhausted: np.ndarray
    starts: np.ndarray
    last_round: np.ndarray


def search(robot, tp, tR, q0, n_starts: int, seed: int, tol: float, max_iter: int, L: float,
           max_rounds: int, weights=None) -> SearchResult:
    """Every distinct solution for each target (:func:`search_chunk`), the targets taken in chunks
    of ``CHUNK // n_starts`` (:mod:`kinedyn._batch`), so a round's arrays stay about CHUNK problems
    (a large batch needs no huge scratch arrays; each target's search is its own, so the answers are
    the same)."""
    B = tp.shape[0]
    size = max(1, _batch.CHUNK // max(1, n_starts))
    if B <= size:
        return search_chunk(robot, tp, tR, q0, n_starts, seed, tol, max_iter, L, max_rounds, weights)
    parts = [search_chunk(robot, tp[c], None if tR is None else tR[c], None if q0 is None else q0[c], n_starts,
                          seed, tol, max_iter, L, max_rounds, weights) for c in _batch.chunks(B, size)]
    K = max(p.q.shape[1] for p in parts)
    q = np.concatenate([np.pad(p.q, ((0, 0), (0, K - p.q.shape[1]), (0, 0))) for p in parts])
    kept = np.concatenate([np.pad(p.kept, ((0, 0), (0, K - p.kept.shape[1]))) for p in parts])
    cat = lambda name: np.concatenate([getattr(p, name) for p in parts])  # noqa: E731
    return SearchResult(q=q, kept=kept, count=cat("count"), best_perr=cat("best_perr"),
                        best_oerr=None if tR is None else cat("best_oerr"), rounds=cat("rounds"),
                        exhausted=cat("exhausted"), starts=cat("starts"), last_round=cat("last_round"))


def search_chunk(robot, tp, tR, q0, n_starts: int, seed: int, tol: float, max_iter: int, L: float,
                 max_rounds: int, weights=None) -> SearchResult:
    """Every distinct solution for each target, in rounds, until a round finds nothing new.

    Round 0 runs ``q0`` (where given) and ``n_starts`` random starts; each later round runs the
    family seeds (:func:`family_seeds`) and fold seeds (:func:`fold_seeds`) of the solutions the last
    round found first, that are not already near a known solution, topped up with random starts to
    :func:`later_starts` (half of ``n_starts``). A target whose round found nothing new is done
    (``exhausted``); after ``max_rounds`` the search stops anyway.
    Random starts come from ``(seed, round)`` and are the same for every target, and the seeds of a
    target depend on its own solutions only, so a batch gives what one target at a time does.

    All starts of all targets of a round go through one :func:`solve` call (flat arrays); end points
    that stopped within :data:`NEAR` of their target without converging are polished
    (:func:`polish`).
    """
    B, n = tp.shape[0], robot.dof
    rev = robot.revolute
    sols = np.zeros((B, 0, n))          # distinct solutions found, per target (padded)
    count = np.zeros(B, int)
    best_cost = np.full(B, np.inf)
    best_perr = np.full(B, np.inf)
    best_oerr = None if tR is None else np.full(B, np.inf)
    rounds = np.zeros(B, int)
    starts_run = np.zeros(B, int)
    last_round = np.zeros(B, int)
    exhausted = np.zeros(B, bool)
    active = np.arange(B)
    seeds, seed_owner = np.zeros((0, n)), np.zeros(0, int)   # family seeds for the round, flat
    if q0 is not None:
        seeds, seed_owner = np.array(q0, dtype=float), np.arange(B)
    for r in range(max_rounds):
        # this round's starts, grouped by target: its seeds, then random starts up to n_starts
        n_seeds = np.bincount(seed_owner, minlength=B)[active]
        fill = np.full(active.size, n_starts) if r == 0 else np.maximum(0, later_starts(n_starts) - n_seeds)
        take = np.arange(n_starts) < fill[:, None]                   # (A, n_starts)
        rand = random_starts(robot, n_starts, (seed, r), L)
        starts = np.concatenate([seeds, np.broadcast_to(rand, (active.size, n_starts, n))[take]])
        owner = np.concatenate([seed_owner, np.broadcast_to(active[:, None], take.shape)[take]])
        order = np.argsort(owner, kind="stable")
        starts, owner = starts[order], owner[order]
        sizes = n_seeds + fill
        q, conv, perr, oerr = solve(robot, tp[owner], None if tR is None else tR[owner], starts, tol, max_iter,
                                    weights)
        close = np.flatnonzero(~conv & (perr / L + (0.0 if oerr is None else oerr) < NEAR))
        if close.size:
            o = owner[close]
            q[close], conv[close], perr[close], pe = polish(robot, tp[o], None if tR is None else tR[o], q[close],
                                                           tol, L, weights)
            if oerr is not None:
                oerr[close] = pe
        # best residual per target (for the reason of a target with no solution)
        cost = perr / L + (0.0 if oerr is None else oerr)
        order = np.lexsort((cost, owner))
        first = order[np.r_[True, owner[order][1:] != owner[order][:-1]]]
        ob = owner[first]
        better = cost[first] < best_cost[ob]
        best_cost[ob[better]] = cost[first][better]
        best_perr[ob[better]] = perr[first][better]
        if best_oerr is not None:
            best_oerr[ob[better]] = oerr[first][better]
        # distinct new solutions, added in start order
        before = count.copy()
        sols = _add_distinct(sols, count, q[conv], owner[conv], rev, L)
        rounds[active] += 1
        starts_run[active] += sizes
        last_round[active] = sizes
        grew = count[active] > before[active]
        done = ~grew if r > 0 else np.zeros(active.size, bool)
        exhausted[active[done]] = True
        active = active[~done]
        if active.size == 0:
            break
        seeds, seed_owner = _next_seeds(sols, before, count, active, robot, L, tp, tR, weights)
    K = max(1, int(count.max()) if B else 1)
    if sols.shape[1] < K:
        sols = np.concatenate([sols, np.zeros((B, K - sols.shape[1], n))], axis=1)
    kept = np.arange(K) < count[:, None]
    return SearchResult(q=sols[:, :K], kept=kept, count=count, best_perr=best_perr, best_oerr=best_oerr,
                        rounds=rounds, exhausted=exhausted, starts=starts_run, last_round=last_round)


def _next_seeds(sols, before, count, active, robot, L, tp, tR, weights=None):
    """The seeds (P, n) of the solutions each active target found in the last round
    (``sols[b, before[b]:count[b]]``) and the target of each (P,), in target order: their family
    seeds (:func:`family_seeds`) less those within SEED_NEAR of one of its known solutions, then
    their fold seeds (:func:`fold_seeds`) less those with a known solution nearer than a quarter of
    the distance to the twin they aim at (at most 0.1 rad)."""
    n = sols.shape[-1]
    new = count[active] - before[active]
    width = int(new.max()) if active.size else 0
    if width == 0:
        return np.zeros((0, n)), np.zeros(0, int)
    cols = before[active, None] + np.arange(width)                     # (A, width)
    fresh = np.arange(width) < new[:, None]
    q = sols[active[:, None], np.minimum(cols, sols.shape[1] - 1)]   # (A, width, n)
    known = sols[active, : int(count[active].max())]                   # (A, K, n)
    have = (np.arange(known.shape[1]) < count[active, None])[:, None]  # (A, 1, K)
    fam = family_seeds(q, robot)                                       # (A, width, F, n)
    F = fam.shape[2]
    fam = fam.reshape(active.size, width * F, n)
    ok = np.repeat(fresh, F, axis=1)                                   # (A, width * F)
    d = joint_distance(fam[:, :, None], known[:, None], robot.revolute, L)
    ok &= ~np.any((d < SEED_NEAR) & have, axis=-1)
    # fold seeds of the fresh solutions
    owner = np.broadcast_to(active[:, None], fresh.shape)[fresh]
    fold, made, sep = fold_seeds(robot, q[fresh], tp[owner], None if tR is None else tR[owner], L, weights)
    fold_ok = np.zeros(fresh.shape, bool)
    fold_all = np.zeros(q.shape)
    if made.any():
        fold_all[fresh] = fold
        dist = np.full(fresh.shape, np.inf)
        dist[fresh] = sep
        d = joint_distance(fold_all[:, :, None], known[:, None], robot.revolute, L)
        fold_ok[fresh] = made
        fold_ok &= ~np.any((d < np.minimum(0.25 * dist, 0.1)[..., None]) & have, axis=-1)
    seeds = np.concatenate([fam, fold_all], axis=1)
    keep = np.concatenate([ok, fold_ok], axis=1)
    return seeds[keep], np.broadcast_to(active[:, None], keep.shape)[keep]


def _add_distinct(sols, count, q, owner, rev, L):
    """Append each converged end point q (P, n) of target owner (P,) to ``sols`` (B, K, n) unless it
    is within DEDUPE of one already there; ``count`` (B,) is updated in place. Returns ``sols``."""
    B, K, n = sols.shape
    # rank of each end point among its target's (they arrive grouped by target, in start order)
    rank = np.arange(owner.size) - np.searchsorted(owner, owner)
    for k in range(int(rank.max()) + 1 if rank.size else 0):
        pick = rank == k
        qb, ob = q[pick], owner[pick]
        if sols.shape[1] < int(count.max()) + 1:
            sols = np.concatenate([sols, np.zeros((B, max(8, sols.shape[1]), n))], axis=1)
        have = sols[ob, : max(1, int(count[ob].max()))]
        d = joint_distance(qb[:, None], have, rev, L)
        seen = np.any((d < DEDUPE) & (np.arange(have.shape[1]) < count[ob, None]), axis=-1)
        add, ob = qb[~seen], ob[~seen]
        sols[ob, count[ob]] = add
        count[ob] += 1
    return sols


LIMIT_MARGIN = 1e-6  # rad (or fraction of the arm's size): how far inside its limits a redundant arm is drawn


def redundant_starts(robot, ref, n_starts: int, seed: int, L: float) -> np.ndarray:
    """The starts (B, 1 + 3 S, n) of :func:`nearest_solution` for references ``ref`` (B, n), with
    ``S = min(n_starts, 8)``: ``ref`` itself, ``2 S`` starts scattered about it (normal, 1 rad for
    a revolute joint and ``L / 5`` for a prismatic one, clipped to the limits; seeded, so the same
    call gives the same starts) and ``S`` random starts over the limits."""
    B, n = ref.shape
    S = min(n_starts, 8)
    lim = robot.joint_limits
    sigma = np.where(robot.revolute, 1.0, 0.2 * L)
    noise = np.random.default_rng([seed, 1]).standard_normal((2 * S, n)) * sigma
    near = np.clip(ref[:, None] + noise, lim[:, 0], lim[:, 1])
    far = np.broadcast_to(random_starts(robot, S, seed, L, limits=True), (B, S, n))
    return np.concatenate([ref[:, None], near, far], axis=1)


def nearest_solution(robot, tp, tR, ref, tol: float, max_iter: int, n_starts: int, seed: int, L: float,
                     weights=None):
    """For a redundant arm: the solution nearest ``ref`` (B, n) within the joint limits.

    Levenberg-Marquardt from ``ref``, from ``2 S`` starts scattered about it (1 rad, or a fifth of
    the arm's size for a prismatic joint) and from ``S = min(n_starts, 8)`` random starts over the
    limits; then each converged end point is drawn towards ``ref`` along the self-motion (null-space
    steps ``(I - J+ J)(ref - q)`` with the task kept by ``J+ e``; a joint the step would take over
    its limit is held a margin ``LIMIT_MARGIN`` inside it and the task kept by the others, so that
    the polish does not step over it) and polished; the nearest one within the limits wins. The
    distance to ``ref`` along a self-motion has several local minima: the starts about ``ref`` find
    the nearest one on 29 of 31 random Panda poses where a 192-start search finds it (random starts
    alone: 26 of 31; tests/test_ik_redundant_nearest.py checks against scipy's SLSQP).

    Returns q (B, n), ok (B,), converged (B,) (a solution was found, maybe only outside the
    limits), position and orientation residuals (B,).
    """
    B, n = ref.shape
    rev = robot.revolute
    lim = robot.joint_limits
    starts = redundant_starts(robot, ref, n_starts, seed, L)
    S = starts.shape[1]
    M = B * S
    tpm = np.repeat(tp, S, axis=0)
    tRm = None if tR is None else np.repeat(tR, S, axis=0)
    q, conv, perr, oerr = solve(robot, tpm, tRm, starts.reshape(M, n), tol, max_iter, weights)
    refm = np.repeat(ref, S, axis=0)
    lo, hi = lim[:, 0], lim[:, 1]
    margin = np.minimum(LIMIT_MARGIN * np.where(rev, 1.0, L), 0.25 * (hi - lo))
    lo_in, hi_in = lo + margin, hi - margin
    q = turn_into_limits(q, refm, rev, lo, hi)
    pose = tR is not None
    sw = root_weights(weights, pose)
    for _ in range(60):
        e, _, _, Jw = _task(robot, q, tpm, tRm, L, sw)
        d = refm - q
        step = _towards(Jw, e, d)
        # a joint the step would take over its limit is held there and the task kept by the others
        held = (q + step <= lo_in) | (q + step >= hi_in)
        redo = np.flatnonzero(held.any(-1))
        if redo.size:
            free = ~held[redo]
            step[redo] = _towards(Jw[redo] * free[:, None, :], e[redo], d[redo] * free)
        q = np.clip(q + step, lo_in, hi_in)
    # polish onto the target from there (a few plain LM iterations, no restarts)
    q, conv2, perr2, oerr2 = solve(robot, tpm, tRm, q, tol, max_iter, weights)
    conv2, perr2 = conv2.reshape(B, S), perr2.reshape(B, S)
    oerr2 = None if oerr2 is None else oerr2.reshape(B, S)
    q = turn_into_limits(q, refm, rev, lo, hi)
    inside = np.all((q >= lo - 1e-12) & (q <= hi + 1e-12), axis=-1).reshape(B, S)
    ok = conv2 & inside
    dist = np.where(ok, np.linalg.norm((q - refm).reshape(B, S, n), axis=-1), np.inf)
    best = np.argmin(dist, axis=1)
    cost = perr2 / L + (0.0 if oerr2 is None else oerr2)
    best = np.where(ok.any(1), best, np.argmin(cost, axis=1))
    pick = lambda a: np.take_along_axis(a, best[:, None], 1)[:, 0]  # noqa: E731
    qb = np.take_along_axis(q.reshape(B, S, n), best[:, None, None], 1)[:, 0]
    return qb, ok.any(1), conv2.any(1), pick(perr2), None if oerr2 is None else pick(oerr2)


def _towards(J, e, d):
    """The step (M, n) of :func:`nearest_solution`'s pull: ``J+ e`` (Gauss-Newton onto the task,
    J (M, rows, n) the Jacobian of -e, e (M, rows)) plus half of ``d`` (M, n) projected onto the
    self-motion, ``(I - J+ J) d``. A joint whose column of J and entry of d are 0 does not move."""
    Jp = np.linalg.pinv(J)
    return np.einsum("mij,mj->mi", Jp, e) + 0.5 * (d - np.einsum("mij,mjk,mk->mi", Jp, J, d))


def turn_into_limits(q, ref, revolute, lo, hi):
    """Each revolute angle of q (M, n) moved by whole turns to the value inside [lo, hi] nearest
    ``ref`` (M, n); where no turn of it lies inside, the one nearest ``ref``."""
    base = np.where(revolute, ref + wrap_inplace(np.array(q - ref, dtype=float)), q)
    best, best_d = base.copy(), np.where(revolute, np.inf, 0.0)
    for k in (0.0, -1.0, 1.0, -2.0, 2.0):
        cand = base + revolute * (2 * math.pi * k)
        inside = (cand >= lo - 1e-12) & (cand <= hi + 1e-12)
        d = np.abs(cand - ref)
        take = revolute & inside & (d < best_d)
        best, best_d = np.where(take, cand, best), np.where(take, d, best_d)
    return np.where(np.isfinite(best_d), best, base)
