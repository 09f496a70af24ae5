"""The least over the waist angle q1 of how far a target is from what an arm reaches: the search the closed forms
use for a target out of reach (:func:`.inverse_pose._workspace_distance`, :func:`.inverse_lowdof.solve_pose`).

Joints after the waist keep the point the closed form places (the wrist point of a 6R arm, the tool point or
axis 5's point of a pitch arm) in a plane that the waist turns; at each q1 the distance to what the arm reaches
there has a closed form (:func:`.inverse_pose._distance_at`), and over q1 it is a smooth function (where it is
finite) with a few local least values. :func:`least_over_q1` finds them: the function on a grid of
:data:`GRID` q1 values a turn, from each side's q1 root (front, back) downhill over the grid to a grid minimum,
and the grid's least of all; each of those then polished by safeguarded Newton steps on the squared distance
(central differences, kept inside the grid steps either side), which end where a step is below 1e-9 rad
(the distance then exact to rounding: it is quadratic in the angle's error there). Batched over the targets.
"""

from __future__ import annotations

import math

import numpy as np

from .inverse_analytic import wrap_inplace

#: q1 values a turn that the search starts from.
GRID = 36
#: At most this many Newton steps per grid minimum (each halves the bracket at worst).
NEWTON = 40
_H = 1e-5    # rad: the central differences' step
_DONE = 1e-9   # rad: a Newton step this small ends the search for that target (the distance is then off by
#               about its curvature times 1e-18; the differences' rounding moves a step by some 1e-11)


def least_over_q1(f, roots):
    """The least of ``f`` over q1, and each side's nearest q1.

    ``f(t, sel, root)`` gives the distance (m, inf where the arm cannot take the orientation) at shoulder angles
    t (K, m) for the targets ``sel`` (indices, m of them; None: all n), as (K, W, m) for every wrist root
    (``root`` None) or (K, m) for wrist root ``root``: W wrist roots, each a separate function of q1 (1 for an
    arm whose reach does not depend on it). ``roots`` (2, n): the q1 roots, front and back, that the closed
    form took (the q1 that keep the point in the arm's plane, or the nearest to that where there is none).

    Returns ``(least, q1)``: the least distance (n,) (0 where f is inf everywhere: the orientation, not the
    point, is out of reach), and q1 (2, W, n) per side (front, back) and wrist root: the side's nearest, its
    local least reached downhill from its root; where the least of all lies at neither, the side whose root is
    nearer it (in q1) takes it instead; where f is inf there, the root.
    """
    roots = np.asarray(roots, dtype=float)
    n = roots.shape[-1]
    step = 2.0 * math.pi / GRID
    grid = np.arange(GRID, dtype=float)[:, None] * step - math.pi + np.zeros(n)            # (GRID, n)
    D = f(grid, None, None)                                                                 # (GRID, W, n)
    W = D.shape[1]
    at = np.rint((wrap_inplace(roots.copy()) + math.pi) / step).astype(np.intp) % GRID
    idx = np.repeat(at[:, None], W, 1)                                                      # (2, W, n)
    take = lambda i: np.take_along_axis(D, i, 0)  # noqa: E731
    for _ in range(GRID // 2):           # downhill over the grid, a step at a time
        left, right = (idx - 1) % GRID, (idx + 1) % GRID
        f0, fl, fr = take(idx), take(left), take(right)
        new = np.where((fl < f0) & (fl <= fr), left, np.where(fr < f0, right, idx))
        if np.array_equal(new, idx):
            break
        idx = new
    idx = np.concatenate([idx, np.argmin(D, 0)[None]])                                     # (3, W, n)
    t0 = idx * step - math.pi
    # the start: the vertex of the parabola through the grid minimum's squares and its neighbours'
    fl, f0, fr = (take(i) ** 2 for i in ((idx - 1) % GRID, idx, (idx + 1) % GRID))
    with np.errstate(divide="ignore", invalid="ignore"):
        shift = 0.5 * step * (fl - fr) / (fl - 2.0 * f0 + fr)
    ts = np.where(np.isfinite(shift) & (np.abs(shift) < step), t0 + shift, t0)
    # each distinct grid minimum polished once, one item a (bracket, wrist root, target)
    dup1 = idx[1] == idx[0]
    dup2 = (idx[2] == idx[0]) | (idx[2] == idx[1])
    keep = np.isfinite(take(idx)) & ~np.stack([np.zeros_like(dup1), dup1, dup2])
    item = np.flatnonzero(keep)
    _, w_of, j_of = np.unravel_index(item, idx.shape)
    t = t0.reshape(-1).copy()
    fb = take(idx).reshape(-1).copy()
    tb, fv = _newton(lambda x, k: _per_item(f, x, j_of[k], w_of[k], W), ts.reshape(-1)[item], t0.reshape(-1)[item])
    better = fv < fb[item]
    t[item], fb[item] = np.where(better, tb, t[item]), np.where(better, fv, fb[item])
    t, fb = t.reshape(idx.shape), fb.reshape(idx.shape)
    t[1], fb[1] = np.where(dup1, t[0], t[1]), np.where(dup1, fb[0], fb[1])
    least = np.min(fb, axis=(0, 1))
    better = fb[2] < np.minimum(fb[0], fb[1])                                              # (W, n)
    near_front = np.abs(wrap_inplace(t[2] - roots[0])) <= np.abs(wrap_inplace(t[2] - roots[1]))
    q1 = t[:2].copy()
    q1[0] = np.where(better & near_front, t[2], q1[0])
    q1[1] = np.where(better & ~near_front, t[2], q1[1])
    q1 = np.where(np.isfinite(fb[:2]), q1, np.broadcast_to(roots[:, None], q1.shape))
    return np.where(np.isfinite(least), least, 0.0), q1


def _per_item(f, t, j, w, W):
    """f at t (K, M) for items of target j (M,) and wrist root w (M,): (K, M)."""
    out = np.empty(t.shape)
    for r in range(W):
        m = w == r
        if m.any():
            out[:, m] = f(t[:, m], j[m], r)
    return out


def _newton(f, t, t_grid):
    """Safeguarded Newton steps on f^2 for M items from t (M,), each inside the grid steps either side of its
    grid point t_grid: the best point seen and its f (inf where f is not finite there). A step leaving the
    bracket (or with no positive curvature) bisects it instead. Each step evaluates only the items still
    stepping (``f(x, k)``: x (3, m) for the items k)."""
    step = 2.0 * math.pi / GRID
    a, b = t_grid - step, t_grid + step
    best_t, best_f = t.copy(), np.full(t.shape, np.inf)
    active = np.arange(t.size)
    for _ in range(NEWTON):
        if active.size == 0:
            break
        ts, As, Bs = t[active], a[active], b[active]
        pts = np.stack([ts - _H, ts, ts + _H])                              # (3, m)
        v = f(pts, active)
        fm, f0, fp = v * v
        ok = np.isfinite(fm) & np.isfinite(f0) & np.isfinite(fp)
        bt, bf = best_t[active], best_f[active]
        for k in range(3):
            better = np.isfinite(v[k]) & (v[k] < bf)
            bt, bf = np.where(better, pts[k], bt), np.where(better, v[k], bf)
        best_t[active], best_f[active] = bt, bf
        with np.errstate(divide="ignore", invalid="ignore"):    # (not ok: an inf among the three)
            g = (fp - fm) / (2.0 * _H)
            H = (fp - 2.0 * f0 + fm) / (_H * _H)
            nt = ts - g / H
        As = np.where(ok & (g < 0), ts, As)      # the least lies where f^2 falls
        Bs = np.where(ok & (g > 0), ts, Bs)
        inside = ok & (H > 0) & (nt > As) & (nt < Bs)
        nt = np.where(inside, nt, 0.5 * (As + Bs))
        t[active], a[active], b[active] = nt, As, Bs
        active = active[ok & (np.abs(nt - ts) > _DONE) & (Bs - As > _DONE)]
    return best_t, best_f
