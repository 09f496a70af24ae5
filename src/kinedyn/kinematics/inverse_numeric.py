"""Numeric IK: multi-start damped least squares (Levenberg-Marquardt), vectorised over targets and
starts (the Python loop runs over iterations only)."""

from __future__ import annotations

import math

import numpy as np

from .forward import _CHUNK, _chain
from .inverse_analytic import wrap_inplace

DEDUPE = 1e-6  # solutions closer than this (rad, or fraction of the arm's size) are the same one


def arm_size(robot) -> float:
    """A length (m) that sets the arm's scale: its reach bound, or 1 m for an arm with none."""
    r = robot.reach
    return r if r > 0 else 1.0


def _evaluate(robot, q, pose: bool):
    """Tool position (M, 3), rotation (M, 3, 3) and Jacobian (M, 6 or 3, n) for q (M, n)."""
    M, n = q.shape
    pos = np.empty((M, 3))
    rot = np.empty((M, 3, 3)) if pose else None
    rows = 6 if pose else 3
    J = np.empty((M, rows, n))
    rev = robot.revolute
    for s in range(0, M, _CHUNK):
        qc = q[s:s + _CHUNK]
        B = qc.shape[0]
        z = np.empty((n, 3, B))
        o = np.empty((n, 3, B))
        c0, c1, c2, p = _chain(robot, qc, axes_out=(z, o))
        pos[s:s + B] = p.T
        lin = np.where(rev[:, None, None], np.cross(z, p[None] - o, axis=1), z)
        J[s:s + B, :3, :] = np.moveaxis(lin, (0, 1, 2), (2, 1, 0))
        if pose:
            rot[s:s + B] = np.stack([c0, c1, c2], -1).transpose(1, 0, 2)
            J[s:s + B, 3:, :] = np.moveaxis(np.where(rev[:, None, None], z, 0.0), (0, 1, 2), (2, 1, 0))
    return pos, rot, J


def rotation_vector(R: np.ndarray) -> np.ndarray:
    """Axis times angle (..., 3) of rotations R (..., 3, 3), angle in [0, pi]."""
    v = 0.5 * np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0],
                        R[..., 1, 0] - R[..., 0, 1]], -1)
    s = np.linalg.norm(v, axis=-1)
    c = np.clip(0.5 * (np.trace(R, axis1=-2, axis2=-1) - 1.0), -1.0, 1.0)
    theta = np.arctan2(s, c)
    small = s < 1e-300
    factor = np.where(small, 1.0, theta / np.where(small, 1.0, s))
    out = v * factor[..., None]
    near_pi = c < -0.5
    if np.any(near_pi):
        # sin(theta) is small here: take the axis from the symmetric part, the sign from v.
        Rn = R[near_pi]
        cn = c[near_pi]
        Bm = 0.5 * (Rn + np.swapaxes(Rn, -1, -2)) - cn[:, None, None] * np.eye(3)
        diag = np.diagonal(Bm, axis1=-2, axis2=-1)
        k = np.argmax(diag, axis=-1)
        col = np.take_along_axis(Bm, k[:, None, None], axis=-1)[..., 0]
        axis = col / np.linalg.norm(col, axis=-1, keepdims=True)
        sign = np.where(np.sum(axis * v[near_pi], -1) < 0, -1.0, 1.0)
        out[near_pi] = axis * (sign * theta[near_pi])[:, None]
    return out


def _residual(target_p, target_R, pos, rot, L):
    """Weighted residual (M, 3 or 6): position / L and orientation (rad); plus the raw errors."""
    ep = target_p - pos
    perr = np.linalg.norm(ep, axis=-1)
    if target_R is None:
        return ep / L, perr, None
    eo = rotation_vector(target_R @ np.swapaxes(rot, -1, -2))
    oerr = np.linalg.norm(eo, axis=-1)
    return np.concatenate([ep / L, eo], -1), perr, oerr


def starts_for(robot, n_starts: int, seed: int, L: float) -> np.ndarray:
    """Deterministic start configurations (n_starts, n): uniform within the joint limits, or over
    (-pi, pi] (revolute) / [-L, L] (prismatic) where a joint has none."""
    rng = np.random.default_rng(seed)
    lim = robot.joint_limits
    lo = np.where(np.isfinite(lim[:, 0]), lim[:, 0], np.where(robot.revolute, -math.pi, -L))
    hi = np.where(np.isfinite(lim[:, 1]), lim[:, 1], np.where(robot.revolute, math.pi, L))
    return lo + (hi - lo) * rng.uniform(size=(n_starts, robot.dof))


def solve(robot, target_p, target_R, starts, tol: float, max_iter: int):
    """Run LM from every start for every target.

    Parameters
    ----------
    target_p : (B, 3) ; target_R : (B, 3, 3) or None
    starts : (B, S, n)

    Returns
    -------
    q (B, S, n), converged (B, S), position error (B, S), orientation error (B, S) or None,
    iterations used (int).
    """
    B, S, n = starts.shape
    M = B * S
    L = arm_size(robot)
    pose = target_R is not None
    q = starts.reshape(M, n).copy()
    rev = robot.revolute
    colscale = np.where(rev, 1.0, L)       # prismatic variables measured in arm lengths
    tp = np.repeat(target_p, S, axis=0)
    tR = None if target_R is None else np.repeat(target_R, S, axis=0)
    rowscale = np.concatenate([np.full(3, 1.0 / L), np.ones(3)]) if pose else np.full(3, 1.0 / L)
    ang_tol = tol / L

    def evaluate(qs, idx):
        pos, rot, J = _evaluate(robot, qs, pose)
        e, perr, oerr = _residual(tp[idx], None if tR is None else tR[idx], pos, rot, L)
        Jw = J * rowscale[:, None] * colscale
        return e, perr, oerr, Jw

    idx = np.arange(M)
    e, perr, oerr, Jw = evaluate(q, idx)
    cost = np.einsum("ij,ij->i", e, e)
    lam = np.full(M, 1e-2)
    perr_all = perr.copy()
    oerr_all = None if oerr is None else oerr.copy()

    def done(perr, oerr):
        ok = perr <= tol
        if oerr is not None:
            ok &= oerr <= ang_tol
        return ok

    conv = done(perr, oerr)
    active = ~conv
    # Active-set arrays: only problems still iterating are carried along.
    a_idx = idx[active]
    ae, aJ, acost, alam = e[active], Jw[active], cost[active], lam[active]
    eye = np.eye(n)
    it = 0
    for it in range(1, max_iter + 1):  # noqa: B007 (the count is returned)
        if a_idx.size == 0:
            break
        JT = np.swapaxes(aJ, -1, -2)
        A = JT @ aJ
        g = np.einsum("mji,mj->mi", aJ, ae)
        A += alam[:, None, None] * eye
        step = np.linalg.solve(A, g[..., None])[..., 0]
        big = np.max(np.abs(step), axis=-1)
        step *= np.minimum(1.0, 1.0 / np.maximum(big, 1e-300))[:, None]   # at most 1 rad per step
        qc = q[a_idx] + step * colscale
        ce, cperr, coerr, cJ = evaluate(qc, a_idx)
        ccost = np.einsum("ij,ij->i", ce, ce)
        acc = ccost < acost
        # Accept: move, relax the damping; reject: stay, stiffen it.
        acc_idx = a_idx[acc]
        q[acc_idx] = qc[acc]
        perr_all[acc_idx] = cperr[acc]
        if oerr_all is not None:
            oerr_all[acc_idx] = coerr[acc]
        ae = np.where(acc[:, None], ce, ae)
        aJ = np.where(acc[:, None, None], cJ, aJ)
        acost = np.where(acc, ccost, acost)
        alam = np.where(acc, np.maximum(alam * 0.3, 1e-12), alam * 5.0)
        now = done(perr_all[a_idx], None if oerr_all is None else oerr_all[a_idx])
        conv[a_idx] = now
        keep = ~now & (alam < 1e12)
        a_idx, ae, aJ, acost, alam = a_idx[keep], ae[keep], aJ[keep], acost[keep], alam[keep]
    qr = q.reshape(B, S, n)
    wrap_revolute(qr, rev)
    return (qr, conv.reshape(B, S), perr_all.reshape(B, S),
            None if oerr_all is None else oerr_all.reshape(B, S), it)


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
    d = a - b
    d = np.where(revolute, np.abs(wrap_inplace(np.array(d, dtype=float))), np.abs(d) / L)
    return np.max(d, axis=-1)


def distinct(q, conv, cost, revolute, L):
    """Order slots per target: distinct converged solutions first (in start order), then the rest
    by cost. Returns (order (B, S), distinct mask after ordering (B, S), count (B,))."""
    B, S, n = q.shape
    d = joint_distance(q[:, :, None, :], q[:, None, :, :], revolute, L)   # (B, S, S)
    close = (d < DEDUPE) & conv[:, None, :] & conv[:, :, None]
    earlier = np.tril(np.ones((S, S), bool), -1)                         # j < i
    dup = np.any(close & earlier, axis=-1)
    keep = conv & ~dup
    idx = np.broadcast_to(np.arange(S, dtype=float), (B, S))
    key2 = np.where(keep, idx, cost)
    order = np.lexsort((key2, ~keep), axis=-1)
    kept = np.take_along_axis(keep, order, -1)
    return order, kept, keep.sum(-1)
