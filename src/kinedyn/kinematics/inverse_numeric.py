"""Numeric IK: multi-start damped least squares (Levenberg-Marquardt), vectorised over targets and
starts (the Python loop runs over iterations only)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .inverse_analytic import wrap_inplace
from .jacobian import _tool_and_jacobian

QUIET_ROUNDS = 1  # the search stops after this many rounds in a row that found nothing new
DEDUPE = 1e-6  # solutions closer than this (rad, or fraction of the arm's size) are the same one


@dataclass(frozen=True, eq=False)
class NumericDiagnostics:
    """What the numeric solver did, arrays over the B targets solved.

    ``found`` (B,): at least one solution; ``best_perr``, ``best_oerr`` (B,) the residuals (m, rad)
    of the best end point (``best_oerr`` None for positions); ``tol`` (m), ``max_iter``; ``n_starts``
    the starts of one round and ``rounds`` (B,) how many rounds each target took: a new round of
    ``n_starts`` starts follows as long as the last one found a solution not seen before, up to
    ``max_rounds``; ``exhausted`` (B,) the last round found nothing new (the search says it has
    them all). ``redundant``: the arm has more joints than the target fixes (one solution, the
    nearest to ``q0`` within the joint limits, is returned). ``beyond_reach``, ``base_distance``
    (B,) for position targets on an all-revolute arm (m), else None; ``reach`` the arm's bound (m).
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
    redundant: bool
    reach: float
    pose: bool
    beyond_reach: np.ndarray | None = None
    base_distance: np.ndarray | None = None

    @property
    def distance(self):
        return None


def arm_size(robot) -> float:
    """A length (m) that sets the arm's scale: the reach of its fixed lengths plus each prismatic
    joint's travel (its limit span, or 1 m when it has no limits); 1 m if that is zero."""
    r = robot.reach
    lim = robot.joint_limits
    for i in np.flatnonzero(~robot.revolute):
        span = lim[i, 1] - lim[i, 0]
        r += span if np.isfinite(span) else 1.0
    return r if r > 0 else 1.0


def _evaluate(robot, q, pose: bool):
    """Tool position (M, 3), rotation (M, 3, 3) and Jacobian (M, 6 or 3, n) for q (M, n)."""
    return _tool_and_jacobian(robot, q, rotation=pose, angular=pose)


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


def starts_for(robot, n_starts: int, seed, L: float, n_restarts: int = 8):
    """Deterministic start configurations (n_starts, n) and restarts (n_starts, n_restarts, n):
    uniform within the joint limits, or over (-pi, pi] (revolute) / [-L, L] (prismatic) where a
    joint has none."""
    rng = np.random.default_rng(seed)
    lim = robot.joint_limits
    lo = np.where(np.isfinite(lim[:, 0]), lim[:, 0], np.where(robot.revolute, -math.pi, -L))
    hi = np.where(np.isfinite(lim[:, 1]), lim[:, 1], np.where(robot.revolute, math.pi, L))
    u = rng.uniform(size=(n_starts, 1 + n_restarts, robot.dof))
    q = lo + (hi - lo) * u
    return q[:, 0], q[:, 1:]


def solve(robot, target_p, target_R, starts, tol: float, max_iter: int, restarts=None):
    """Run LM from every start for every target.

    A start that stalls (8 iterations in a row that are rejected or gain less than 1 %, typically
    in the valley of a near-singular fold) is restarted from the next configuration of its slot's
    ``restarts`` row, within the same iteration budget; the best point seen is kept.

    Parameters
    ----------
    target_p : (B, 3) ; target_R : (B, 3, 3) or None
    starts : (B, S, n)
    restarts : (S, R, n) or None
        Restart configurations per start slot (the same for every target, so a batch gives the
        same answers as one target at a time).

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
    slot = np.arange(M) % S

    def evaluate(qs, idx):
        pos, rot, J = _evaluate(robot, qs, pose)
        e, perr, oerr = _residual(tp[idx], None if tR is None else tR[idx], pos, rot, L)
        Jw = J * rowscale[:, None] * colscale
        return e, np.einsum("ij,ij->i", e, e), perr, oerr, Jw

    def done(perr, oerr):
        ok = perr <= tol
        if oerr is not None:
            ok &= oerr <= ang_tol
        return ok

    idx = np.arange(M)
    e, cost, perr, oerr, Jw = evaluate(q, idx)
    best_q, best_cost, best_perr = q.copy(), cost.copy(), perr.copy()
    best_oerr = None if oerr is None else oerr.copy()
    conv = done(perr, oerr)
    # Active-set arrays: only problems still iterating are carried along.
    act = ~conv
    a_idx, ae, aJ, acost = idx[act], e[act], Jw[act], cost[act]
    aq = q[act]
    alam = np.full(a_idx.size, 1e-2)
    astall = np.zeros(a_idx.size, np.int64)
    arest = np.zeros(a_idx.size, np.int64)
    eye = np.eye(n)
    it = 0
    for it in range(1, max_iter + 1):  # noqa: B007 (the count is returned)
        if a_idx.size == 0:
            break
        A = np.swapaxes(aJ, -1, -2) @ aJ
        g = np.einsum("mji,mj->mi", aJ, ae)
        A += alam[:, None, None] * eye
        step = np.linalg.solve(A, g[..., None])[..., 0]
        big = np.max(np.abs(step), axis=-1)
        step *= np.minimum(1.0, 1.0 / np.maximum(big, 1e-300))[:, None]   # at most 1 rad per step
        qc = aq + step * colscale
        ce, ccost, cperr, coerr, cJ = evaluate(qc, a_idx)
        acc = ccost < acost
        # Accept: move, relax the damping; reject: stay, stiffen it.
        astall = np.where(acc & (ccost < 0.99 * acost), 0, astall + 1)
        aq = np.where(acc[:, None], qc, aq)
        ae = np.where(acc[:, None], ce, ae)
        aJ = np.where(acc[:, None, None], cJ, aJ)
        acost = np.where(acc, ccost, acost)
        alam = np.where(acc, np.maximum(alam * 0.1, 1e-15), alam * 10.0)
        better = acc & (ccost < best_cost[a_idx])
        bi = a_idx[better]
        best_q[bi], best_cost[bi], best_perr[bi] = qc[better], ccost[better], cperr[better]
        if best_oerr is not None:
            best_oerr[bi] = coerr[better]
        now = acc & done(cperr, coerr)
        conv[a_idx[now]] = True
        stuck = ~now & ((astall >= 8) | (alam >= 1e12))
        if restarts is not None and np.any(stuck):
            R = restarts.shape[1]
            si = np.flatnonzero(stuck)
            fresh = restarts[slot[a_idx[si]], arest[si] % R]
            arest[si] += 1
            fe, fcost, _, _, fJ = evaluate(fresh, a_idx[si])
            aq[si], ae[si], aJ[si], acost[si] = fresh, fe, fJ, fcost
            alam[si], astall[si] = 1e-2, 0
            stuck[:] = False
        keep = ~now & ~stuck
        a_idx, aq, ae, aJ, acost = a_idx[keep], aq[keep], ae[keep], aJ[keep], acost[keep]
        alam, astall, arest = alam[keep], astall[keep], arest[keep]
    qr = best_q.reshape(B, S, n)
    wrap_revolute(qr, rev)
    return (qr, conv.reshape(B, S), best_perr.reshape(B, S),
            None if best_oerr is None else best_oerr.reshape(B, S), it)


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


@dataclass(frozen=True, eq=False)
class SearchResult:
    """Distinct solutions per target, first in start order (``q`` (B, K, n), ``kept`` (B, K),
    ``count`` (B,)), the best residuals, and how the search went (``rounds``, ``exhausted``)."""

    q: np.ndarray
    kept: np.ndarray
    count: np.ndarray
    best_perr: np.ndarray
    best_oerr: np.ndarray | None
    rounds: np.ndarray
    exhausted: np.ndarray


def search(robot, tp, tR, q0, n_starts: int, seed: int, tol: float, max_iter: int, L: float,
           max_rounds: int) -> SearchResult:
    """Rounds of ``n_starts`` starts per target until a round finds no solution not seen before
    (or ``max_rounds``). Round 0's starts come from ``seed`` (its first is ``q0`` where given), round
    r's from (seed, r); every target gets the same starts, so a batch equals one target at a time."""
    B, n = tp.shape[0], robot.dof
    rev = robot.revolute
    Q = np.zeros((B, 0, n))
    conv = np.zeros((B, 0), bool)
    cost = np.zeros((B, 0))
    perr = np.zeros((B, 0))
    oerr = None if tR is None else np.zeros((B, 0))
    rounds = np.zeros(B, int)
    exhausted = np.zeros(B, bool)
    count = np.zeros(B, int)
    quiet = np.zeros(B, int)
    active = np.arange(B)
    for r in range(max_rounds):
        first, restarts = starts_for(robot, n_starts, seed if r == 0 else (seed, r), L)
        starts = np.broadcast_to(first, (active.size, n_starts, n)).copy()
        if r == 0 and q0 is not None:
            starts[:, 0] = q0
        qs, cv, pe, oe, _ = solve(robot, tp[active], None if tR is None else tR[active], starts, tol, max_iter,
                                  restarts)
        def pad(full, part, fill, rows=active):
            return np.concatenate([full, _scatter(part, rows, B, fill)], axis=1)

        Q, conv = pad(Q, qs, 0.0), pad(conv, cv, False)
        c = pe / L + (0.0 if oe is None else oe)
        cost, perr = pad(cost, c, np.inf), pad(perr, pe, np.inf)
        if oerr is not None:
            oerr = pad(oerr, oe, np.inf)
        rounds[active] += 1
        _, _, cnt = distinct(Q[active], conv[active], cost[active], rev, L)
        grew = cnt > count[active]
        count[active] = cnt
        quiet[active] = np.where(grew, 0, quiet[active] + 1)
        if r > 0:
            done = quiet[active] >= QUIET_ROUNDS
            exhausted[active[done]] = True
            active = active[~done]
        if active.size == 0:
            break
    order, kept, count = distinct(Q, conv, cost, rev, L)
    ib = np.argmin(cost, axis=1)
    return SearchResult(q=np.take_along_axis(Q, order[..., None], axis=1), kept=kept, count=count,
                        best_perr=np.take_along_axis(perr, ib[:, None], 1)[:, 0],
                        best_oerr=None if oerr is None else np.take_along_axis(oerr, ib[:, None], 1)[:, 0],
                        rounds=rounds, exhausted=exhausted)


def _scatter(part, rows, B, fill):
    out = np.full((B,) + part.shape[1:], fill, dtype=part.dtype)
    out[rows] = part
    return out


def nearest_solution(robot, tp, tR, ref, tol: float, max_iter: int, n_starts: int, seed: int, L: float):
    """For a redundant arm: the solution nearest ``ref`` (B, n) within the joint limits.

    Levenberg-Marquardt from ``ref`` and from a few random starts, then each converged end point is
    drawn towards ``ref`` along the self-motion (null-space steps ``(I - J+ J)(ref - q)`` with the
    task kept by ``J+ e``, clipped to the limits) and polished; the nearest one within the limits
    wins. Returns q (B, n), ok (B,), position and orientation residuals (B,).
    """
    B, n = ref.shape
    rev = robot.revolute
    lim = robot.joint_limits
    S = 1 + min(n_starts, 8)
    first, restarts = starts_for(robot, S, seed, L)
    starts = np.broadcast_to(first, (B, S, n)).copy()
    starts[:, 0] = ref
    qs, conv, perr, oerr, _ = solve(robot, tp, tR, starts, tol, max_iter, restarts)
    M = B * S
    q = qs.reshape(M, n)
    refm = np.repeat(ref, S, axis=0)
    q = np.where(rev, refm + wrap_inplace(q - refm), q)   # the turn of each angle nearest ref
    pose = tR is not None
    tpm = np.repeat(tp, S, axis=0)
    tRm = None if tR is None else np.repeat(tR, S, axis=0)
    rowscale = np.concatenate([np.full(3, 1.0 / L), np.ones(3)]) if pose else np.full(3, 1.0 / L)
    lo, hi = lim[:, 0], lim[:, 1]
    for _ in range(60):
        pos, rot, J = _evaluate(robot, q, pose)
        e, _, _ = _residual(tpm, tRm, pos, rot, L)
        Jw = J * rowscale[:, None]
        Jp = np.linalg.pinv(Jw)
        null = (ref_step := refm - q) - np.einsum("mij,mjk,mk->mi", Jp, Jw, ref_step)
        q = np.clip(q + np.einsum("mij,mj->mi", Jp, e) + 0.5 * null, lo, hi)
    # polish onto the target from there (a few plain LM iterations, no restarts)
    qs2, conv2, perr2, oerr2, _ = solve(robot, tp, tR, q.reshape(B, S, n), tol, max_iter)
    q = qs2.reshape(M, n)
    q = np.where(rev, refm + wrap_inplace(q - refm), q)
    inside = np.all((q >= lo - 1e-12) & (q <= hi + 1e-12), axis=-1).reshape(B, S)
    ok = conv2 & inside
    dist = np.where(ok, np.linalg.norm((q - refm).reshape(B, S, n), axis=-1), np.inf)
    best = np.argmin(dist, axis=1)
    cost = perr2 / L + (0.0 if oerr2 is None else oerr2)
    best = np.where(ok.any(1), best, np.argmin(cost, axis=1))
    pick = lambda a: np.take_along_axis(a, best[:, None], 1)[:, 0]  # noqa: E731
    qb = np.take_along_axis(q.reshape(B, S, n), best[:, None, None], 1)[:, 0]
    return qb, ok.any(1), pick(perr2), None if oerr2 is None else pick(oerr2)
