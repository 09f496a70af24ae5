"""Numeric IK's solver for one batch of starts: damped least squares (Levenberg-Marquardt).

:func:`solve` iterates every start of a batch (flat (M, n) arrays; the Python loop runs over
iterations only) on the scaled least-squares problem :func:`_task_columns` (component-major, the fast
path) whose plain reference is :func:`_task`; :func:`polish` takes a few Gauss-Newton steps. Which
starts to run, and when a search is done, is :mod:`kinedyn.kinematics.inverse_numeric`'s job; the
nearest solution of a redundant arm is :mod:`kinedyn.kinematics.inverse_redundant`'s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .inverse_analytic import wrap_inplace
from .jacobian import _pose_jacobian_columns, _tool_and_jacobian

NEAR = 1e-6  # an end point this close to its target (scaled residual) that did not converge is polished


POLISH = 3  # Gauss-Newton steps of the polish


STALL = 4  # a start that gains less than 1 % in this many iterations in a row is given up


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


_SKEW_PLUS, _SKEW_MINUS = np.array([5, 6, 1]), np.array([7, 2, 3])   # G[1,2], G[2,0], G[0,1] less their mirrors


def rotation_error_columns(C: np.ndarray, Ct: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """The rotation vector (3, N) of ``R_target R^T``, component-major: C and Ct (3, 3, N) hold the
    columns of R and of R_target (``C[k]`` is column k). :func:`rotation_vector`'s result from one
    product G = ``R R_target^T`` (3, 3, N) (the transpose of the error rotation), without forming
    (N, 3, 3) matrices: v = vee of G's skew part, cos theta from its trace. Written to ``out``
    (3, N) where given."""
    G = np.einsum("kin,kjn->ijn", C, Ct).reshape(9, -1)
    v = G.take(_SKEW_PLUS, axis=0)                     # twice vee of the skew part
    v -= G.take(_SKEW_MINUS, axis=0)
    v *= 0.5
    s = np.sqrt(np.einsum("in,in->n", v, v))
    c = G[0] + G[4]
    c += G[8]
    c -= 1.0
    c *= 0.5
    np.minimum(np.maximum(c, -1.0, out=c), 1.0, out=c)
    theta = np.arctan2(s, c)
    out = np.multiply(v, theta / np.maximum(s, 1e-300, out=s), out=out)   # s = 0: v = 0, and so is the vector
    near_pi = c < -0.99                                # as in rotation_vector
    if near_pi.any():
        near_pi = np.flatnonzero(near_pi)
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


def joint_distance(a: np.ndarray, b: np.ndarray, revolute: np.ndarray, L: float) -> np.ndarray:
    """Max-norm distance between joint vectors: wrapped angle (rad) or length / L (prismatic)."""
    d = np.array(a - b, dtype=float)
    d = np.where(revolute, np.abs(wrap_inplace(d)), np.abs(d) / L)
    return np.max(d, axis=-1)


def _task(robot, q, target_p, target_R, L, sw):
    """The least-squares problem at q (M, n): scaled residual e (M, 3 or 6), weighted position and
    orientation errors (M,) (orientation None for a position target), and the Jacobian of -e (M,
    rows, n) in joint units (columns of prismatic joints per metre). The plain version, on
    (M, 3, 3) matrices (used by :func:`~kinedyn.kinematics.inverse_redundant.nearest_solution`,
    :func:`polish`, :func:`~kinedyn.kinematics.inverse_valley.fold_seeds`); :func:`solve` runs
    the component-major :func:`_task_columns`, tested against it.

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
    phi = rotation_error_columns(C, Ct, out=e[3:])
    if scaling.exact_log:
        Jv = J.transpose(2, 0, 1)
        Jv[:, 3:] = log_jacobian_inverse(phi.T, Jv[:, 3:])
    if scaling.ang is not None:
        J[3:] *= scaling.ang
    if scaling.weighted:
        phi *= sw[3:, None]
    return e, perr, np.sqrt(np.einsum("in,in->n", phi, phi)), J.transpose(2, 0, 1)


@dataclass(frozen=True, eq=False)
class Running:
    """Starts still iterating when a :func:`solve` call's ``budget`` ran out, to be continued by another
    call (``state``): ``rows`` (R,) their rows in the call, their points q (R, n) (not wrapped, so that
    the next call goes on from the same numbers), damping ``lam``, iterations in a row without gain
    ``stall`` and iterations done ``iters`` (R,)."""

    rows: np.ndarray
    q: np.ndarray
    lam: np.ndarray
    stall: np.ndarray
    iters: np.ndarray

    @staticmethod
    def fresh(M: int) -> Running:
        """The state of M new starts (their q is the caller's)."""
        return Running(rows=np.arange(M), q=np.zeros((M, 0)), lam=np.full(M, 1e-2), stall=np.zeros(M, np.int64),
                       iters=np.zeros(M, np.int64))


def solve(robot, target_p, target_R, q, tol: float, max_iter: int, weights=None, budget: int | None = None,
          state: Running | None = None):
    """Levenberg-Marquardt from every start, each on its own target: M independent problems.

    Each iteration solves ``(J^T J + lambda I) dq = J^T e`` (:func:`damped_step`; J the analytic
    Jacobian, position rows divided by the arm's size L, e the residual: position / L and the
    rotation vector of the orientation error, see :func:`_task`; with ``weights``
    (:func:`~kinedyn.kinematics.inverse_numeric.pose_weights`) each row times ``sqrt(weight)``)
    and takes the step if it lowers ``|e|^2`` (lambda * 0.3), else stays
    (lambda * 3); a step is at most half a turn. A start stops when it converges (position error
    <= ``tol``, orientation error <= ``tol / L``, both weighted), when it stalls (:data:`STALL` iterations in a
    row rejected or gaining less than 1 %: a local minimum, or the slow valley of a near-singular
    fold, where a fresh start does better than more iterations), or after ``max_iter``.

    Parameters
    ----------
    target_p : (M, 3) ; target_R : (M, 3, 3) or None (a position target)
    q : (M, n) start configurations

    With ``budget``, the call stops after that many iterations and also returns the starts still
    iterating (:class:`Running`; their slots of q, converged and the errors are those of their current
    points, not end points); ``state`` (:class:`Running` over all M rows, its q unused) continues starts
    from an earlier call: their damping, stall count and iterations done (``max_iter`` counts them
    all). A start's iterations depend on its own numbers only, so it ends the same whether it runs
    in one call or is continued in several.

    Returns
    -------
    q (M, n) end points (revolute angles wrapped to (-pi, pi]), converged (M,), weighted position
    error (M,), weighted orientation error (M,) or None; and with ``budget`` the :class:`Running` starts.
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
        """Cost |e|^2, errors, normal matrix J^T J (n, n, A) and gradient J^T e (n, A) (component-major,
        as :func:`damped_step_columns` takes them), converged."""
        e, perr, oerr, J = _task_columns(robot, qs, tp, Ct, L, sw, scaling)
        ok = perr <= tol
        if oerr is not None:
            ok &= oerr <= ang_tol
        H = np.empty((n, n, qs.shape[0]))
        np.matmul(J.transpose(0, 2, 1), J, out=H.transpose(2, 0, 1))
        return np.einsum("in,in->n", e, e), perr, oerr, H, np.einsum("rin,rn->in", J.transpose(1, 2, 0), e), ok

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
    aq, aH, ag, acost, aerr = q[a_idx], H.take(a_idx, 2), g.take(a_idx, 1), cost[a_idx], err[:, a_idx]
    atp, aCt = tp[:, a_idx], None if Ct is None else Ct[..., a_idx]
    state = Running.fresh(M) if state is None else state
    alam, astall, aiter = state.lam[a_idx], state.stall[a_idx], state.iters[a_idx]
    for _ in range(max_iter if budget is None else budget):
        if a_idx.size == 0:
            break
        aiter += 1                                                # (this call's own copy)
        step = damped_step_columns(aH, ag, alam)                    # (J^T J + lambda I)^-1 J^T e
        size = np.abs(step)
        if (size > math.pi).any():                                        # at most half a turn
            big = size.max(axis=-1)
            over = big > math.pi
            step[over] *= (math.pi / big[over])[:, None]
        qc = aq + (step if all_revolute else step * colscale)
        ccost, cperr, coerr, cH, cg, cok = evaluate(qc, atp, aCt)
        acc = ccost < acost
        # Accept: move, relax the damping; reject: stay, stiffen it.
        astall = np.where(ccost < 0.99 * acost, 0, astall + 1)   # a gain of 1 % (so accepted: costs are >= 0)
        alam = np.maximum(alam * np.where(acc, 0.3, 3.0), 1e-15)  # (lambda >= 1e-15: the floor acts on acc only)
        np.copyto(aq, qc, where=acc[:, None])
        np.copyto(aH, cH, where=acc)
        np.copyto(ag, cg, where=acc)
        np.copyto(acost, ccost, where=acc)
        np.copyto(aerr[0], cperr, where=acc)
        if coerr is not None:
            np.copyto(aerr[1], coerr, where=acc)
        now = acc & cok
        keep = ~now & (astall < STALL) & (alam < 1e12) & (aiter < max_iter)
        if not keep.all():
            out = np.flatnonzero(~keep)
            done = a_idx[out]
            q[done], err[:, done], conv[done] = aq[out], aerr[:, out], now[out]
            k = np.flatnonzero(keep)                       # (take: faster than a boolean index)
            a_idx, aq, aH, ag, acost = a_idx[k], aq.take(k, 0), aH.take(k, 2), ag.take(k, 1), acost[k]
            aerr, alam, astall, aiter, atp = aerr.take(k, 1), alam[k], astall[k], aiter[k], atp.take(k, 1)
            if aCt is not None:
                aCt = aCt.take(k, 2)
    q[a_idx], err[:, a_idx] = aq, aerr                 # those still iterating (budget)
    wrap_revolute(q, rev)
    if budget is None:
        return q, conv, err[0], None if oerr is None else err[1]
    return q, conv, err[0], None if oerr is None else err[1], Running(rows=a_idx, q=aq, lam=alam, stall=astall,
                                                                   iters=aiter)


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


COLUMNS_MIN = 384


def damped_step(A: np.ndarray, g: np.ndarray) -> np.ndarray:
    """The Levenberg-Marquardt step ``A^-1 g``, (M, n), for A = J^T J + lambda I (M, n, n) and g (M, n):
    :func:`damped_step_columns` on the component-major views."""
    return damped_step_columns(A.transpose(1, 2, 0), g.T)


def damped_step_columns(H: np.ndarray, g: np.ndarray, lam: np.ndarray | None = None) -> np.ndarray:
    """The Levenberg-Marquardt step ``(H + lambda I)^-1 g``, (M, n), for H (n, n, M) and g (n, M)
    (component-major: the problem index last) and lam (M,) (None: 0). H is not changed.

    ``np.linalg.solve`` (the reference: one LAPACK call per matrix) below :data:`COLUMNS_MIN`
    problems; from there :func:`cholesky_solve_columns`, 2-3x faster on thousands of 6 x 6 systems
    (tests/test_ik_numeric.py checks the two against each other).

    In exact arithmetic H + lambda I is positive definite, but lambda (down to 1e-15) can vanish in the
    rounding of a large diagonal: with weights of 100 or more, two joints on one axis give two equal columns
    of J and an exactly singular matrix, on which ``np.linalg.solve`` raises (and the Cholesky meets a pivot
    that is not positive). Then the batch (the Cholesky: those problems) takes the least-squares step of
    least norm (``pinv``), which is the same step wherever the matrix is regular."""
    n, M = g.shape
    A = H.copy()                                        # (n, n, M), contiguous
    if lam is not None:
        A.reshape(n * n, M)[:: n + 1] += lam            # the diagonal
    if M >= COLUMNS_MIN:
        x = cholesky_solve_columns(A, np.ascontiguousarray(g)).T    # (A now holds the factor)
        bad = ~np.all(np.isfinite(x), axis=-1)
        if bad.any():
            Ab = H.transpose(2, 0, 1)[bad]
            if lam is not None:
                Ab.reshape(-1, n * n)[:, :: n + 1] += lam[bad, None]
            x[bad] = (np.linalg.pinv(Ab) @ g.T[bad, :, None])[..., 0]
        return x
    A = A.transpose(2, 0, 1)
    try:
        return np.linalg.solve(A, g.T[..., None])[..., 0]
    except np.linalg.LinAlgError:
        return (np.linalg.pinv(A) @ g.T[..., None])[..., 0]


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
