"""Numeric IK next to singularities: the starts across a singular fold and along a near-flat valley that
random starts miss, for :func:`kinedyn.kinematics.inverse_numeric.search`.

Near a fold two solutions lie on either side of it, and Levenberg-Marquardt, which creeps along the fold,
rarely reaches the second from a random start; next to a pose where two singular surfaces meet (the PUMA
560's elbow folded) it stalls anywhere on a long, near-flat curve of configurations. Both are found on
the **valley curve** ``U'^T e(q) = 0`` (U' the task Jacobian's left singular vectors but the weakest), on
which the residual left, ``s = u^T e``, vanishes at each solution: :func:`fold_seeds` (from a solution
toward its twin), :func:`valley_seeds` (from a stalled end point, both ways), both through
:func:`trace_valley`. Their generator forms (:func:`fold_seeds_maker`, :func:`valley_seeds_maker`) hand
the curves they need over to :func:`trace_together`, so that a round of the search traces all of its
curves in one :func:`trace_valley` call.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .inverse_lm import _scaling, _task, _task_columns, joint_distance, root_weights, wrap_revolute

FOLD_SIGMA = 0.05  # a solution whose task Jacobian's smallest singular value is below this is near a fold
FOLD_STEP = 1e-3  # rad: the secant step along the near-null direction (fold_seeds)
FOLD_REACH = math.pi  # rad: the farthest fold a straight fold seed is made for
TRACE_STEP = 0.3  # rad: the longest step along a valley curve (trace_valley)
TRACE_STEPS = 20  # steps along a valley curve before it is given up
TRACE_CORRECT = 1  # Gauss-Newton corrections back onto a near-flat valley's curve after each step
TRACE_REFINE = 16  # at most this many regula falsi steps on the bracketed zero of s on a near-flat valley,
TRACE_REFINE_FOLD = 2  # ... and off one, where the start only has to fall in the twin's basin
TRACE_ZERO = 1e-13  # regula falsi until |s| (the scaled residual on the curve) is below this
VALLEY_SIGMA = 1e-4  # a solution with a smaller sigma is on a near-flat valley: traced both ways (fold_seeds)


@dataclass(frozen=True, eq=False)
class Curves:
    """Valley curves to follow, P rows of :func:`trace_valley`'s arguments: from q (P, n) (targets tp (P, 3),
    tR (P, 3, 3) or None), u (P, m), along ``direction`` (P, n), ``first``, ``steps``, ``zero`` (P,), and
    ``solution``, ``flat`` (P,) bool."""

    q: np.ndarray
    tp: np.ndarray
    tR: np.ndarray | None
    u: np.ndarray
    direction: np.ndarray
    first: np.ndarray
    steps: np.ndarray
    zero: np.ndarray
    solution: np.ndarray
    flat: np.ndarray

    @property
    def size(self) -> int:
        return self.q.shape[0]

    @staticmethod
    def join(parts: list[Curves]) -> Curves:
        """The curves of ``parts`` (of one search: all poses or all positions) in one set, in order."""
        cat = lambda name: np.concatenate([getattr(c, name) for c in parts])  # noqa: E731
        return Curves(q=cat("q"), tp=cat("tp"), tR=None if parts[0].tR is None else cat("tR"), u=cat("u"),
                      direction=cat("direction"), first=cat("first"), steps=cat("steps"), zero=cat("zero"),
                      solution=cat("solution"), flat=cat("flat"))


def trace_together(robot, L: float, weights, makers: list) -> list:
    """Run seed makers with all their valley curves in one :func:`trace_valley` call, and return what each
    returns, in order.

    A maker is a generator (:func:`fold_seeds_maker`, :func:`valley_seeds_maker`, or one that delegates to
    them with ``yield from``) that yields, at most once, the :class:`Curves` it needs traced, is sent back
    their ends ``(out, found)`` (:func:`trace_valley`'s result for its rows) and returns its starts. A trace
    costs about the same per step for 2 rows as for 200 (each step one evaluation of the rows still on
    their way, numpy's per-call overhead dominating), so a round's fold, retrace and valley curves are
    traced together rather than one call each; each row's trace is its own, so the results are the same."""
    results, asks = [None] * len(makers), []
    for i, maker in enumerate(makers):
        try:
            asks.append((i, maker, next(maker)))
        except StopIteration as stop:
            results[i] = stop.value
    if asks:
        sw = root_weights(weights, asks[0][2].tR is not None)
        out, found = trace_valley(robot, Curves.join([c for _, _, c in asks]), L, sw)
        at = 0
        for i, maker, curves in asks:
            rows = slice(at, at + curves.size)
            at += curves.size
            try:
                maker.send((out[rows], found[rows]))
            except StopIteration as stop:
                results[i] = stop.value
    return results


def fold_seeds(robot, q, tp, tR, L: float, weights=None, steps: int = TRACE_STEPS):
    """:func:`fold_seeds_maker` on its own (its curves traced in a call of their own)."""
    return trace_together(robot, L, weights, [fold_seeds_maker(robot, q, tp, tR, L, weights, steps)])[0]


def fold_seeds_maker(robot, q, tp, tR, L: float, weights=None, steps: int = TRACE_STEPS):
    """Starts (P, 2, n) across the singular fold from solutions q (P, n) of targets (tp (P, 3), tR
    (P, 3, 3) or None) that are near a singular configuration, and which of them are made (P, 2), with
    the distance (P, 2) from each solution to its start: [:, 0] toward the fold, [:, 1] the other way
    along the curve (made only on a near-flat valley, sigma < :data:`VALLEY_SIGMA`, where the other
    solutions lie on both sides).

    Near a fold (the elbow of a 6R arm near stretched) two solutions lie on either side of it, and
    Levenberg-Marquardt, which creeps along the fold, rarely reaches the second from a random start.
    With J v = sigma u at the solution (J the task Jacobian, scaled as in
    :func:`~kinedyn.kinematics.inverse_lm.solve`; u, v its smallest singular vectors and U' the other
    five left ones), the solution lies on the **valley curve** ``U'^T e(q) = 0``: the configurations
    where the residual e points along u only. Along that curve ``s = u^T e`` is 0 at a solution, grows
    to an extreme where the curve crosses the singular surface (the fold) and comes back to 0 at the
    twin. The curve is traced (:func:`trace_valley`) from the solution toward the fold, whose side
    and distance ``t_f`` come from the signed smallest singular value ``u^T J(q + t v) v`` (a secant
    over h = :data:`FOLD_STEP`), and the start is where s changes sign. With ``steps`` 1 the start
    is the straight step ``q + 2 t_f v`` (made where ``|t_f|`` < :data:`FOLD_REACH`): close to the fold
    (the PUMA's elbow within milliradians of stretched) it lands within about 1e-7 rad of the twin, and
    it costs one Jacobian. Otherwise, and always on a near-flat valley, the curve is traced: first
    step ``2 t_f`` (at most :data:`TRACE_STEP`), then up to :data:`TRACE_STEPS` steps, so that a far,
    bent fold (a twin 1-5 rad away on general 6R arms, whose small basin random starts miss) is
    followed to the twin. Made where sigma < :data:`FOLD_SIGMA` and the start was found. Also returns
    sigma (P,). A generator for :func:`trace_together` (:func:`fold_seeds` runs it on its own).
    """
    P, n = q.shape
    seeds = np.repeat(np.array(q, dtype=float)[:, None], 2, axis=1)
    made, dist = np.zeros((P, 2), bool), np.zeros((P, 2))
    pose = tR is not None
    if P == 0 or n != (6 if pose else 3) or (weights is not None and np.any(weights == 0)):
        return seeds, made, dist, np.full(P, np.inf)
    sw = root_weights(weights, pose)
    colscale = np.where(robot.revolute, 1.0, L)
    J = _task(robot, q, tp, tR, L, sw)[3] * colscale
    U, S, Vt = np.linalg.svd(J)
    near = S[..., -1] < FOLD_SIGMA
    if not near.any():
        return seeds, made, dist, S[..., -1]
    un, vn, sn = U[near][..., -1], Vt[near][:, -1], S[near][:, -1]
    qn, tpn, tRn = q[near], tp[near], None if tR is None else tR[near]
    Jh = _task(robot, qn + FOLD_STEP * vn / colscale, tpn, tRn, L, sw)[3] * colscale
    slope = np.einsum("pi,pij,pj->p", un, Jh, vn) - sn
    tf = np.where(slope != 0, -sn * FOLD_STEP / np.where(slope == 0, 1.0, slope), np.inf)
    direction = vn * np.where(tf < 0, -1.0, 1.0)[:, None]
    idx = np.flatnonzero(near)
    back = sn < VALLEY_SIGMA
    straight = ~back if steps == 1 else np.zeros(sn.size, bool)
    # the straight step 2 t_f along v, where only that is asked for (steps 1) off a near-flat valley
    ok = straight & (np.abs(tf) < FOLD_REACH)
    seeds[idx[ok], 0] = qn[ok] + (2 * tf[ok, None] * vn[ok]) / colscale
    made[idx[ok], 0] = True
    dist[idx[ok], 0] = 2 * np.abs(tf[ok]) * np.max(np.abs(vn[ok] / colscale), axis=-1)
    # the rest traced: the way to the fold, and on a near-flat valley (sigma < VALLEY_SIGMA) the other
    # way too
    rows = np.r_[np.flatnonzero(~straight), np.flatnonzero(back)]
    if rows.size:
        first = np.r_[np.minimum(2 * np.abs(tf[~straight]), TRACE_STEP), np.full(back.sum(), TRACE_STEP)]
        out, ok = yield Curves(q=qn[rows], tp=tpn[rows], tR=None if tRn is None else tRn[rows], u=un[rows],
                               direction=np.concatenate([direction[~straight], -direction[back]]), first=first,
                               steps=np.full(rows.size, TRACE_STEPS),
                               zero=np.maximum(TRACE_ZERO, 0.01 * sn[rows] ** 2), solution=np.ones(rows.size, bool),
                               flat=sn[rows] < VALLEY_SIGMA)
        col = np.r_[np.zeros((~straight).sum(), int), np.ones(back.sum(), int)]
        seeds[idx[rows], col] = out
        made[idx[rows], col] = ok
        dist[idx[rows], col] = np.where(ok, joint_distance(out, qn[rows], robot.revolute, L), 0.0)
    wrap_revolute(seeds.reshape(-1, n), robot.revolute)
    return seeds, made, dist, S[..., -1]


def valley_seeds(robot, q, tp, tR, L: float, weights=None):
    """:func:`valley_seeds_maker` on its own (its curves traced in a call of their own)."""
    return trace_together(robot, L, weights, [valley_seeds_maker(robot, q, tp, tR, L, weights)])[0]


def valley_seeds_maker(robot, q, tp, tR, L: float, weights=None):
    """Starts (2P, n) from end points q (P, n) that stopped without converging but with a small
    residual, and which are made (2P,): the valley curve through each (:func:`trace_valley`)
    traced both ways from it, to where ``s = u^T e`` changes sign.

    Next to a pose where two singular surfaces meet (the PUMA 560's elbow folded, whose a2 = d4 puts the
    wrist centre on axis 2), the pose changes by only about 1e-8 along a long curve of configurations,
    Levenberg-Marquardt stalls anywhere on it, and the solutions are isolated points of it that no
    random start reaches (0 of 8 found). The residual's weak component s vanishes at each of them, so
    a sign change of s along the curve brackets one. Made where the end point's scaled Jacobian has
    its smallest singular value below :data:`FOLD_SIGMA` (else it is an ordinary local minimum), and
    traced only there. A generator for :func:`trace_together` (:func:`valley_seeds` runs it on its own)."""
    P, n = q.shape
    pose = tR is not None
    if P == 0 or n != (6 if pose else 3) or (weights is not None and np.any(weights == 0)):
        return np.concatenate([q, q]), np.zeros(2 * P, bool)
    sw = root_weights(weights, pose)
    colscale = np.where(robot.revolute, 1.0, L)
    J = _task(robot, q, tp, tR, L, sw)[3] * colscale
    U, S, Vt = np.linalg.svd(J)
    near = np.flatnonzero(S[:, -1] < FOLD_SIGMA)
    out, made = np.concatenate([q, q]), np.zeros(2 * P, bool)
    if near.size == 0:
        return out, made
    two = lambda x: np.concatenate([x[near], x[near]])  # noqa: E731
    k = 2 * near.size
    ends, found = yield Curves(q=two(q), tp=two(tp), tR=None if tR is None else two(tR), u=two(U[..., -1]),
                               direction=np.concatenate([Vt[near, -1], -Vt[near, -1]]), first=np.full(k, TRACE_STEP),
                               steps=np.full(k, TRACE_STEPS), zero=np.full(k, TRACE_ZERO),
                               solution=np.zeros(k, bool), flat=np.ones(k, bool))
    both = np.concatenate([near, near + P])
    out[both], made[both] = ends, found
    return out, made


def trace_valley(robot, curves: Curves, L: float, sw):
    """Follow each valley curve of ``curves`` (:class:`Curves`, P rows; root weights sw) from q (P, n) (pose
    targets tp (P, 3), tR (P, 3, 3) or None) along ``direction`` (P, n), a unit tangent in scaled joint
    units; u (P, m) is the weakest left singular vector of the scaled task Jacobian J at q.

    The valley curve is where the residual e points along J's weakest direction: ``U'^T e = 0``, U' the
    other m - 1 left singular vectors of J where the curve is (J, and so U', change along it). It holds
    every solution (e = 0), and ``s = u^T e`` is the residual left. Each step is a predictor along the
    tangent (J's weakest right singular vector v, its sign kept): ``first`` (P,), then doubling up to
    :data:`TRACE_STEP`, from the point last reached moved back onto the curve by the least-norm
    Gauss-Newton step of ``U'^T J dq = U'^T e`` computed there (one evaluation a step); on a ``flat``
    (P,) near-flat valley the step is instead corrected where it lands, :data:`TRACE_CORRECT` times
    (u's sign kept from step to step). It stops where s changes sign: from a ``solution`` (P,) (s = 0 there)
    against the sign s takes just past it (``-u^T J t``), else against its sign at q. That crossing
    brackets a solution on the curve, refined by Illinois regula falsi (the secant through the bracket's
    ends, the s of an end kept twice in a row halved) to ``|s|`` < ``zero`` (P,): on a ``flat`` valley,
    where Levenberg-Marquardt stalls and the start must be the solution itself, at most
    :data:`TRACE_REFINE` steps; elsewhere, where a point of the twin's basin does, at most
    :data:`TRACE_REFINE_FOLD`. The end of the bracket with the smaller true ``|s|`` is the start. Each row's
    trace is its own (the rows only share the loop, a row's bracket refined while other rows still step).
    Returns the starts (P, n) and which were found (P,) within ``steps`` (P,) steps."""
    P, tp, tR, steps, zero = curves.size, curves.tp, curves.tR, curves.steps, curves.zero
    colscale = np.where(robot.revolute, 1.0, L)
    t = np.array(curves.direction)
    h = np.array(curves.first, dtype=float)
    qc = np.array(curves.q, dtype=float)
    u = np.array(curves.u)
    solution, flat = np.asarray(curves.solution, bool), np.asarray(curves.flat, bool)
    e, _, _, J = _task(robot, qc, tp, tR, L, sw)
    s_prev = np.einsum("pi,pi->p", u, e)
    sign = np.where(solution, -np.sign(np.einsum("pi,pij,pj->p", u, J * colscale, t)), np.sign(s_prev))
    out = np.array(qc)
    live = sign != 0
    ar = np.arange(P)

    tpc = np.ascontiguousarray(np.asarray(tp, dtype=float).T)                             # (3, P)
    Ctc = None if tR is None else np.ascontiguousarray(np.asarray(tR, dtype=float).transpose(2, 1, 0))
    scaling = _scaling(sw, L, colscale)

    def at(qp, i, uref):
        """At qp (k, n) of problems i (k,): s, the tangent v, u (its sign that of uref (k, m)) and the
        correction onto the curve, the least-norm step of ``U'^T J dq = U'^T e``: V' diag(1 / S') U'^T e."""
        e, _, _, J = _task_columns(robot, qp, tpc[:, i], None if Ctc is None else Ctc[..., i], L, sw, scaling)
        e = e.T
        U, S, Vt = np.linalg.svd(J)
        uk = U[..., -1] * np.where(np.einsum("pi,pi->p", U[..., -1], uref) < 0, -1.0, 1.0)[:, None]
        r = np.einsum("pij,pi->pj", U[..., :-1], e) / S[:, :-1]
        return np.einsum("pi,pi->p", uk, e), Vt[:, -1], uk, np.einsum("pji,pj->pi", Vt[:, :-1], r) / colscale

    def on_curve(qp, i, uref, every=None):
        """qp (k, n) of problems i (k,) after TRACE_CORRECT corrections onto the curve (only where
        ``every`` (k,) is True, if given): the point, s, the tangent v, u (u's sign that of uref (k, m))
        and the next correction (k, n), not taken."""
        qp = np.array(qp)
        s, v, uk, dq = at(qp, i, uref)
        for _ in range(TRACE_CORRECT):
            c = np.arange(i.size) if every is None else np.flatnonzero(every)
            if c.size == 0:
                break
            qp[c] += dq[c]
            s[c], v[c], uk[c], dq[c] = at(qp[c], i[c], uref[c])
        return qp, s, v, uk, dq

    qa, sa, qb, sb = np.array(qc), np.zeros(P), np.array(qc), np.zeros(P)   # the brackets found
    ua = np.array(u)
    bracket, found = np.zeros(P, bool), np.zeros(P, bool)
    pending = np.zeros_like(qc)     # the correction onto the curve at qc, taken with the next step
    # the bracketed zero of s, by regula falsi on the curve (Illinois: the s of an end kept twice in a row is
    # halved for the next secant; ta, tb are the true values)
    refine = np.where(flat, TRACE_REFINE, TRACE_REFINE_FOLD)
    ta, tb = np.zeros(P), np.zeros(P)
    last = np.zeros(P, int)           # the end the last step replaced: 1 a, -1 b
    refined = np.zeros(P, int)        # regula falsi steps taken
    none = ar[:0]
    # One loop for both: a row whose curve crossed is refined while the others still step along theirs, in
    # the steps that take a correction anyway (a curve on a near-flat valley among them: two evaluations) and
    # after the last step, so that the trace takes no more evaluations in a row than stepping every curve
    # first and refining after, and on near-flat valleys as many as its longest row needs; each row's numbers
    # are its own, the same either way.
    for k in range(TRACE_STEPS + TRACE_REFINE):
        i = ar[live] if k < TRACE_STEPS else none
        j = none
        if i.size == 0 or flat[i].any():
            j = np.flatnonzero(bracket & (refined < refine) & (np.minimum(np.abs(ta), np.abs(tb)) > zero))
        if i.size == 0 and j.size == 0:
            break
        # in one evaluation: a step from the point last reached for each curve still stepping (its correction
        # onto the curve, taken here off a near-flat valley, where one evaluation a step does, and the
        # predictor along the tangent), and the secant point of each bracket
        points = qc[i] + np.where(flat[i, None], 0.0, pending[i]) + (h[i, None] * t[i]) / colscale
        rows, refs, every = i, u[i], flat[i]
        if j.size:
            f = sa[j] / (sa[j] - sb[j])
            points = np.concatenate([points, qa[j] + f[:, None] * (qb[j] - qa[j])])
            rows, refs, every = np.r_[i, j], np.concatenate([refs, ua[j]]), np.r_[every, np.ones(j.size, bool)]
        qp, s, tn, un, dq = on_curve(points, rows, refs, every=every)
        if j.size:
            # a regula falsi step on each bracket
            qm, sm = qp[i.size:], s[i.size:]
            left = sm * ta[j] > 0
            ja, jb = j[left], j[~left]
            sb[ja[last[ja] == 1]] *= 0.5
            sa[jb[last[jb] == -1]] *= 0.5
            qa[ja], sa[ja], ta[ja], last[ja] = qm[left], sm[left], sm[left], 1
            qb[jb], sb[jb], tb[jb], last[jb] = qm[~left], sm[~left], sm[~left], -1
            refined[j] += 1
        if i.size == 0:
            continue
        # a step along each curve still stepping
        qp, s, tn, un, pending[i] = qp[:i.size], s[:i.size], tn[:i.size], un[:i.size], dq[:i.size]
        tn *= np.where(np.einsum("pi,pi->p", tn, t[i]) < 0, -1.0, 1.0)[:, None]
        cross = s * sign[i] < 0
        j = i[cross]
        early = solution[j] & (k == 0)
        if early.any():
            # from a solution, crossed within the first step (a near twin, the step 2 t_f): the bracket is
            # from the midpoint (about the fold, where s still has the sign past the solution) to that point
            jf, qf, sf = j[early], qp[cross][early], s[cross][early]
            qm, sm, _, um, _ = on_curve(qc[jf] + (0.5 * h[jf, None] * t[jf]) / colscale, jf, u[jf])
            mid = sm * sign[jf] > 0
            out[jf] = qf
            jm = jf[mid]
            qa[jm], sa[jm], ua[jm], qb[jm], sb[jm] = qm[mid], sm[mid], um[mid], qf[mid], sf[mid]
            bracket[jm] = True
        jo = j[~early]
        qa[jo], sa[jo], ua[jo], qb[jo], sb[jo] = qc[jo], s_prev[jo], u[jo], qp[cross][~early], s[cross][~early]
        bracket[jo] = True
        jn = j[bracket[j]]
        ta[jn], tb[jn] = sa[jn], sb[jn]
        live[j], found[j] = False, True
        qc[i], t[i], s_prev[i], u[i] = qp, tn, s, un
        live &= k + 1 < steps
        h = np.minimum(2 * h, TRACE_STEP)
    j = np.flatnonzero(bracket)
    out[j] = np.where((np.abs(ta[j]) < np.abs(tb[j]))[:, None], qa[j], qb[j])
    wrap_revolute(out, robot.revolute)
    return out, found
