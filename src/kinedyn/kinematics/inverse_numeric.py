"""Numeric IK: the multi-start search that looks for every solution.

:func:`search` runs rounds of starts for every target: random starts, then the solution-family moves
(:func:`family_seeds`) and, next to a singular fold, the start across it
(:func:`~kinedyn.kinematics.inverse_valley.fold_seeds`: the valley curve traced to the twin) of each new
solution, and the valley seeds of end points that stalled on a near-flat valley
(:func:`~kinedyn.kinematics.inverse_valley.valley_seeds`), topped up with random starts, until a round
finds no new distinct solution. All starts
of all targets of a round are one batch of independent problems for the Levenberg-Marquardt solver
(:func:`kinedyn.kinematics.inverse_lm.solve`). The pose components can be weighted
(:func:`pose_weights`, the Robotics Toolbox's ``mask``). A redundant arm (more joints than a pose
fixes) gets :func:`kinedyn.kinematics.inverse_redundant.nearest_solution` instead: the solution
nearest a reference within the joint limits.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import _batch
from .._checks import finite_array
from ..errors import InputError
from .inverse_lm import NEAR, Running, _task, joint_distance, polish, root_weights, solve
from .inverse_valley import FOLD_SIGMA, VALLEY_SIGMA, fold_seeds_maker, trace_together, valley_seeds_maker

DEDUPE = 1e-6  # solutions closer than this (rad, or fraction of the arm's size) are the same one
FLAT_BAND = 1e-2  # ... and closer than this, the same one where sigma says so (_add_distinct, flat):
FLAT_RADIUS = 10.0  # distance * sigma below this many tolerances
SEED_NEAR = 1e-3  # a family seed this near a known solution would only find it again: not run
VALLEY = 1e-5  # an end point that stopped short with a scaled residual below this is on a valley (valley_seeds)
VALLEY_STARTS = 6  # valley end points traced per target and round, the lowest residuals first
ROUND_ITER = 30  # Levenberg-Marquardt iterations per round; a start still iterating goes on in the next round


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
    family seeds (:func:`family_seeds`) and fold seeds
    (:func:`~kinedyn.kinematics.inverse_valley.fold_seeds`) of the solutions the last round found first,
    that are not already near a known solution, then the valley seeds
    (:func:`~kinedyn.kinematics.inverse_valley.valley_seeds`) of its best :data:`VALLEY_STARTS` end points
    that stopped short with a scaled residual below :data:`VALLEY`, topped up with random starts to
    :func:`later_starts` (half of ``n_starts``). A target whose round found nothing new is done
    (``exhausted``), unless an odd number of its solutions are near a fold (sigma < :data:`FOLD_SIGMA`):
    near a fold solutions come in pairs, so a twin is missing, and one more round runs the fold seeds of
    those not yet traced the whole way (``fold_seeds`` with
    :data:`~kinedyn.kinematics.inverse_valley.TRACE_STEPS`). After ``max_rounds`` the search stops anyway.
    Random starts come from ``(seed, round)`` and are the same for every target, and the seeds of a
    target depend on its own solutions only, so a batch gives what one target at a time does.

    All starts of all targets of a round go through one :func:`~kinedyn.kinematics.inverse_lm.solve`
    call (flat arrays) of at most :data:`ROUND_ITER` iterations (the last round, and a round of only starts
    still iterating: all that are left). Most
    starts end within it; the few still iterating (slow starts along a near-singular valley, up to
    ``max_iter``) go on in the next round's call from where they are, with the same iterations as in one
    call, and their end points count in the round they end in. So a round's call does not run 100
    iterations for a handful of rows (each costs about as much as for a thousand): the next round's starts
    run alongside them. A target whose round found nothing new while starts of it are still iterating
    waits for them (a round with no new starts, not counted in ``rounds``) and is done if they find
    nothing new either. End points that stopped within :data:`~kinedyn.kinematics.inverse_lm.NEAR` of
    their target without converging are polished (:func:`~kinedyn.kinematics.inverse_lm.polish`), and
    the valley curves the next round's seeds need (fold, retrace and valley seeds) are traced in one call
    (:func:`~kinedyn.kinematics.inverse_valley.trace_together`).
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
    sig = np.zeros((B, 0))               # the smallest singular value of each solution's scaled Jacobian
    traced = np.zeros((B, 0), bool)      # its valley curve traced the whole way (fold_seeds)
    seeds, seed_owner = np.zeros((0, n)), np.zeros(0, int)   # family seeds for the round, flat
    if q0 is not None:
        seeds, seed_owner = np.array(q0, dtype=float), np.arange(B)
    sw = root_weights(weights, tR is not None)

    colscale = np.where(rev, 1.0, L)

    def flat(qa, qb, o):
        """Solutions qa and qb (P, n) of targets o (P,) are one: nearer than FLAT_RADIUS tolerances over
        the smallest singular value sigma of qb's scaled Jacobian (a step d along its near-null direction
        changes the scaled residual by only sigma d)."""
        J = _task(robot, qb, tp[o], None if tR is None else tR[o], L, sw)[3] * colscale
        sigma = np.linalg.svd(J, compute_uv=False)[:, -1]
        return joint_distance(qa, qb, rev, L) * sigma < FLAT_RADIUS * tol / L

    carry_q, carry_owner = np.zeros((0, n)), np.zeros(0, int)   # starts still iterating, and their targets
    carry = Running.fresh(0)
    waiting = np.zeros(B, bool)         # the last round found nothing new, but starts of it are still iterating
    for r in range(max_rounds):
        # this round's starts, grouped by target: the starts still iterating, its seeds, then random starts
        # up to n_starts (none for a target that waits for its starts still iterating)
        n_seeds = np.bincount(seed_owner, minlength=B)[active]
        fill = np.full(active.size, n_starts) if r == 0 else np.maximum(0, later_starts(n_starts) - n_seeds)
        fill[waiting[active]] = 0
        take = np.arange(n_starts) < fill[:, None]                   # (A, n_starts)
        rand = random_starts(robot, n_starts, (seed, r), L)
        new = seeds.shape[0] + int(take.sum())
        starts = np.concatenate([carry_q, seeds, np.broadcast_to(rand, (active.size, n_starts, n))[take]])
        owner = np.concatenate([carry_owner, seed_owner, np.broadcast_to(active[:, None], take.shape)[take]])
        fresh = Running.fresh(new)
        order = np.argsort(owner, kind="stable")
        starts, owner = starts[order], owner[order]
        state = Running(rows=order, q=starts, lam=np.concatenate([carry.lam, fresh.lam])[order],
                        stall=np.concatenate([carry.stall, fresh.stall])[order],
                        iters=np.concatenate([carry.iters, fresh.iters])[order])
        sizes = n_seeds + fill
        # at most ROUND_ITER iterations (the last round: all that are left); the starts still iterating go on
        # in the next round's call, from where they are. A round of only such starts (no new ones to run
        # alongside them) runs them to the end: more calls would only add rounds
        q, conv, perr, oerr, carry = solve(robot, tp[owner], None if tR is None else tR[owner], starts, tol, max_iter,
                                           weights, budget=max_iter if r == max_rounds - 1 or new == 0 else ROUND_ITER,
                                           state=state)
        carry_q, carry_owner = carry.q, owner[carry.rows]
        ended = np.ones(owner.size, bool)
        ended[carry.rows] = False
        q, conv, perr, owner = q[ended], conv[ended], perr[ended], owner[ended]
        oerr = None if oerr is None else oerr[ended]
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
        first = order[np.r_[True, owner[order][1:] != owner[order][:-1]]] if owner.size else order
        ob = owner[first]
        better = cost[first] < best_cost[ob]
        best_cost[ob[better]] = cost[first][better]
        best_perr[ob[better]] = perr[first][better]
        if best_oerr is not None:
            best_oerr[ob[better]] = oerr[first][better]
        # the best VALLEY_STARTS end points of each target that stopped short on a near-flat valley
        short = np.flatnonzero(~conv & (cost < VALLEY))
        short = short[np.lexsort((cost[short], owner[short]))]
        rank = np.arange(short.size) - np.searchsorted(owner[short], owner[short])
        short = short[rank < VALLEY_STARTS]
        # distinct new solutions, added in start order
        before = count.copy()
        sols = _add_distinct(sols, count, q[conv], owner[conv], rev, L, flat)
        grow = sols.shape[1] - sig.shape[1]
        sig = np.pad(sig, ((0, 0), (0, grow)), constant_values=np.inf)
        traced = np.pad(traced, ((0, 0), (0, grow)))
        counted = ~waiting[active]                  # a round of new starts (not only waiting)
        rounds[active[counted]] += 1
        starts_run[active] += sizes
        last_round[active[counted]] = sizes[counted]
        grew = count[active] > before[active]
        going = np.bincount(carry_owner, minlength=B)[active] > 0
        done = ~grew & ~going if r > 0 else np.zeros(active.size, bool)
        waiting[active] = ~grew & going & (r > 0)
        # near a fold the solutions come in pairs: an odd number near one says a twin is missing, and
        # the valley curves of those not yet traced the whole way are traced in one more round
        kept = np.arange(sig.shape[1]) < count[active, None]
        near = kept & (sig[active] < FOLD_SIGMA)
        retrace = done & (near.sum(-1) % 2 == 1) & np.any(near & ~traced[active], axis=-1)
        done &= ~retrace
        exhausted[active[done]] = True
        retrace = active[retrace]
        active = active[~done]
        if active.size == 0:
            break
        # the next round's seeds, all their valley curves traced in one call (trace_together)
        makers = [_next_seeds(sols, before, count, active, robot, L, tp, tR, weights, sig, traced)]
        if retrace.size:
            makers.append(_trace_seeds(sols, count, retrace, sig, traced, robot, L, tp, tR, weights))
        short = short[np.isin(owner[short], active[~waiting[active]])]
        o = owner[short]
        if short.size:
            makers.append(valley_seeds_maker(robot, q[short], tp[o], None if tR is None else tR[o], L, weights))
        made = trace_together(robot, L, weights, makers)
        if short.size:
            vs, ok = made.pop()
            made.append((vs[ok], np.concatenate([o, o])[ok]))
        seeds = np.concatenate([m[0] for m in made])
        seed_owner = np.concatenate([m[1] for m in made])
    K = max(1, int(count.max()) if B else 1)
    if sols.shape[1] < K:
        sols = np.concatenate([sols, np.zeros((B, K - sols.shape[1], n))], axis=1)
    kept = np.arange(K) < count[:, None]
    return SearchResult(q=sols[:, :K], kept=kept, count=count, best_perr=best_perr, best_oerr=best_oerr,
                        rounds=rounds, exhausted=exhausted, starts=starts_run, last_round=last_round)


def _trace_seeds(sols, count, targets, sig, traced, robot, L, tp, tR, weights=None):
    """The fold seeds (P, n) of the solutions of targets (T,) near a fold whose valley curve was not yet
    traced the whole way (``fold_seeds`` with ``TRACE_STEPS``), and the target of each (P,),
    less those with a known solution nearer than a quarter of the distance to the twin they aim at (at
    most 0.1 rad); ``traced`` is set for them. A seed maker for
    :func:`~kinedyn.kinematics.inverse_valley.trace_together`."""
    n = sols.shape[-1]
    kept = np.arange(sols.shape[1]) < count[targets, None]
    b, k = np.nonzero(kept & (sig[targets] < FOLD_SIGMA) & ~traced[targets])
    b = targets[b]
    traced[b, k] = True
    fold, made, dist, _ = yield from fold_seeds_maker(robot, sols[b, k], tp[b], None if tR is None else tR[b], L,
                                                      weights)
    known = sols[b, : int(count[b].max())]                                          # (P, K, n)
    d = joint_distance(fold[:, :, None], known[:, None], robot.revolute, L)         # (P, 2, K)
    have = (np.arange(known.shape[1]) < count[b, None])[:, None]
    made &= ~np.any((d < np.minimum(0.25 * dist, 0.1)[..., None]) & have, axis=-1)
    return fold[made].reshape(-1, n), np.broadcast_to(b[:, None], made.shape)[made]


def _next_seeds(sols, before, count, active, robot, L, tp, tR, weights, sig, traced):
    """The seeds (P, n) of the solutions each active target found in the last round
    (``sols[b, before[b]:count[b]]``) and the target of each (P,), in target order: their family
    seeds (:func:`family_seeds`) less those within SEED_NEAR of one of its known solutions, then
    their fold seeds (``fold_seeds``: the straight step, or on a near-flat valley the whole curve)
    less those with a known solution nearer than a quarter of the distance to the twin they aim at (at
    most 0.1 rad). Writes the solutions' smallest singular values into ``sig`` and sets ``traced``
    where the whole curve was traced. A seed maker for
    :func:`~kinedyn.kinematics.inverse_valley.trace_together`."""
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
    fold, made, sep, sigma = yield from fold_seeds_maker(robot, q[fresh], tp[owner], None if tR is None else tR[owner],
                                                         L, weights, steps=1)
    sig[owner, cols[fresh]] = sigma
    traced[owner, cols[fresh]] = sigma < VALLEY_SIGMA      # traced the whole way already
    fold_ok = np.zeros(fresh.shape + (2,), bool)
    fold_all = np.zeros(fresh.shape + (2, n))
    if made.any():
        fold_all[fresh] = fold
        dist = np.full(fold_ok.shape, np.inf)
        dist[fresh] = sep
        d = joint_distance(fold_all[..., None, :], known[:, None, None], robot.revolute, L)
        fold_ok[fresh] = made
        fold_ok &= ~np.any((d < np.minimum(0.25 * dist, 0.1)[..., None]) & have[..., None, :], axis=-1)
    fold_all, fold_ok = fold_all.reshape(active.size, 2 * width, n), fold_ok.reshape(active.size, 2 * width)
    seeds = np.concatenate([fam, fold_all], axis=1)
    keep = np.concatenate([ok, fold_ok], axis=1)
    return seeds[keep], np.broadcast_to(active[:, None], keep.shape)[keep]


def _add_distinct(sols, count, q, owner, rev, L, flat=None):
    """Append each converged end point q (P, n) of target owner (P,) to ``sols`` (B, K, n) unless it
    is within DEDUPE of one already there, or (``flat(qa, qb, owner)`` given) within FLAT_BAND of one
    and ``flat`` says they are one: on a near-flat valley (a Jacobian's smallest singular value below
    about 1e-6) the configurations that hold the target to the tolerance spread over more than DEDUPE
    (up to a milliradian at 1e-8). ``count`` (B,) is updated in place.
    Returns ``sols``.

    An end point within DEDUPE of a solution known before the call is no new one whatever comes before it
    (found first, in one measure of all of them); the others are added in start order, each measured
    against its target's solutions, those added before it included."""
    B, K, n = sols.shape
    known = int(count[owner].max()) if owner.size else 0
    if known:
        d = joint_distance(q[:, None], sols[owner, :known], rev, L)
        d[np.arange(known) >= count[owner, None]] = np.inf
        maybe = np.min(d, axis=-1) >= DEDUPE
        q, owner = q[maybe], owner[maybe]
    # rank of each end point among its target's (they arrive grouped by target, in start order)
    rank = np.arange(owner.size) - np.searchsorted(owner, owner)
    for k in range(int(rank.max()) + 1 if rank.size else 0):
        pick = rank == k
        qb, ob = q[pick], owner[pick]
        if sols.shape[1] < int(count.max()) + 1:
            sols = np.concatenate([sols, np.zeros((B, max(8, sols.shape[1]), n))], axis=1)
        have = sols[ob, : max(1, int(count[ob].max()))]
        d = joint_distance(qb[:, None], have, rev, L)
        d[np.arange(have.shape[1]) >= count[ob, None]] = np.inf
        seen = np.min(d, axis=-1) < DEDUPE
        band = np.flatnonzero(~seen & (np.min(d, axis=-1) < FLAT_BAND))
        if flat is not None and band.size:
            nearest = have[band, np.argmin(d[band], axis=-1)]
            seen[band] = flat(qb[band], nearest, ob[band])
        add, ob = qb[~seen], ob[~seen]
        sols[ob, count[ob]] = add
        count[ob] += 1
    return sols
