"""Numeric IK for a redundant arm (more joints than the target fixes): the solution nearest a
reference within the joint limits (:func:`nearest_solution`)."""

from __future__ import annotations

import math

import numpy as np

from .inverse_analytic import wrap_inplace
from .inverse_lm import _task, root_weights, solve
from .inverse_numeric import random_starts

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
