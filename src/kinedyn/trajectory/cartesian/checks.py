"""The checks a Cartesian path passes before it is returned, on a fine grid of instants: the
workspace, the IK branch, singularities (bisected to the crossing), branch jumps, the waist axis,
the joint limits; near-singular passages become PathWarnings (see the package docstring)."""

from __future__ import annotations

import numpy as np

from ...kinematics.differential import joint_rates
from .errors import PathError, PathWarning, _fmt
from .limits import _within_limits
from .timing import _path_of
from .trajectory import CartesianTrajectory, _ik_branch

_CHECK_SAMPLES = 2001
WARN_SIGMA = 1e-3  # warn below this smallest singular value of J_v, as a fraction of the reach
WARN_SPEED_RATIO = 20.0  # warn when a joint speed exceeds this multiple of the mean joint speed


def _wrapdiff(robot, dq):
    dq = np.array(dq, dtype=float)
    rev = robot.revolute
    dq[..., rev] = np.remainder(dq[..., rev] + np.pi, 2 * np.pi) - np.pi
    return dq


def _check(robot, path, prof, label, kind, t, p):
    """Follow ``label`` on the grid t; PathError at the first time the path cannot be followed."""
    from ...kinematics import jacobian

    T = prof.duration
    q, ok = _ik_branch(robot, p, label)
    reach = max(robot.reach, 1e-12) if hasattr(robot, "reach") else 1.0
    axis = _waist_axis(robot)

    def fail_at(pred_bad, j, what, waist=False):
        # bisect the first bad time between t[j-1] (good) and t[j] (bad)
        if j == 0:
            tb = 0.0
        else:
            lo, hi = t[j - 1], t[j]
            for _ in range(200):
                mid = 0.5 * (lo + hi)
                if mid in (lo, hi):
                    break
                if pred_bad(mid):
                    hi = mid
                else:
                    lo = mid
            tb = hi
        pb = _path_of(path, prof, np.array([tb]))[0][0]
        if waist and axis is not None:
            d = float(_axis_distance(pb[None], axis)[0])
            if d <= 1e-6 * reach:  # the singular point is on the waist axis
                raise _waist_error(kind, d, tb, T, pb, reach)
        raise PathError(f"the {kind} {what} at t = {tb:.10g} s of {T:.6g} s, at p = {_fmt(pb)}",
                        tb, pb, what)

    if not ok.all():
        j = int(np.flatnonzero(~ok)[0])
        reach = _reachable(robot, p[j:j + 1])[0]
        what = "leaves the workspace" if not reach else f"loses IK branch {label}"

        def bad(x):
            pp = _path_of(path, prof, np.array([x]))[0]
            return not _ik_branch(robot, pp, label)[1][0]

        fail_at(bad, j, what)
    # unwrap along the path: the reference for sampling at any t
    rev = robot.revolute
    qu = q.copy()
    qu[:, rev] = np.unwrap(q[:, rev], axis=0)
    # singularities: det J_v changes sign, or sigma_min tiny
    Jv = jacobian(robot, qu)[:, :3, :]
    det = np.linalg.det(Jv)
    scale = reach
    sigma = np.linalg.svd(Jv, compute_uv=False)[:, -1]
    tiny = sigma < 1e-7 * scale
    flips = np.flatnonzero(np.sign(det[1:]) * np.sign(det[:-1]) < 0) + 1
    first_tiny = int(np.flatnonzero(tiny)[0]) if tiny.any() else len(t)
    first_flip = int(flips[0]) if flips.size else len(t)
    if min(first_tiny, first_flip) < len(t):
        # a sign change of det J_v is bisected to the crossing itself; a touch without one
        # to where sigma_min becomes tiny
        flip = first_flip <= first_tiny + 1
        j = first_flip if flip else first_tiny
        d0 = det[j - 1] if j > 0 else det[0]

        after = np.flatnonzero(~tiny[j:])
        k = j + int(after[0]) if (not flip and after.size and j > 0) else None

        def crossed(x):
            pp = _path_of(path, prof, np.array([x]))[0]
            qq, okk = _ik_branch(robot, pp, label)
            if not okk[0]:
                return True
            if k is not None:  # through the singular region: which side's solution is it on?
                d_before = np.linalg.norm(_wrapdiff(robot, qq[0] - q[j - 1]))
                d_after = np.linalg.norm(_wrapdiff(robot, qq[0] - q[k]))
                return bool(d_after < d_before)
            J = jacobian(robot, qq)[:, :3, :]
            if flip:
                return bool(np.sign(np.linalg.det(J)[0]) != np.sign(d0))
            return bool(np.linalg.svd(J, compute_uv=False)[0, -1] < 1e-7 * scale)

        if k is not None:
            t = np.concatenate([t[:j], t[k:]])  # fail_at bisects over [t[j-1], t[k]]
        fail_at(crossed, j, "crosses a singularity", waist=True)
    # a jump between neighbouring samples is a branch switch the labels did not show
    steps = np.abs(np.diff(qu, axis=0))
    if steps.size:
        typical = np.median(steps, axis=0) + 1e-12
        jump = np.flatnonzero(np.any(steps > np.maximum(0.5, 50 * typical), axis=1))
        if jump.size:
            j = int(jump[0]) + 1
            if axis is not None and steps[j - 1, 0] > 0.5:
                # q1 turning fast: the hand passing close by the waist axis?
                tb, pb, d = _closest_to_axis(path, prof, axis, t[j - 1], t[j])
                if d <= max(1e-2 * reach, float(np.linalg.norm(p[j] - p[j - 1]))):
                    raise _waist_error(kind, d, tb, T, pb, reach, float(steps[j - 1, 0]))
            pb = p[j]
            raise PathError(f"the {kind} jumps between IK solutions near t = {t[j]:.6g} s, at "
                            f"p = {_fmt(pb)}", float(t[j]), pb, "branch jump")
    qu = _within_limits(robot, kind, label, t, p, qu)
    warns = _passages(robot, path, prof, kind, label, t, qu, Jv, sigma, axis, reach)
    return CartesianTrajectory(duration=T, robot=robot, path=path, profile=prof, branch=label,
                               kind=kind, reference_t=t, reference_q=qu, warnings=warns)


def _waist_axis(robot):
    """Joint 1's axis as (point, unit direction), each (3,), in the world frame; None if
    joint 1 is prismatic. It does not move with q."""
    if not robot.revolute[0]:
        return None
    from ...kinematics import fk_frames

    F = fk_frames(robot, np.zeros(robot.dof))
    Fk = F[1 if robot.convention == "mdh" else 0]
    return Fk[:3, 3].copy(), Fk[:3, 2].copy()


def _axis_distance(p, axis):
    """Distances (N,) of the points p (N, 3) from the line ``axis = (point, unit direction)``."""
    o, z = axis
    r = p - o
    return np.linalg.norm(r - np.outer(r @ z, z), axis=1)


def _closest_to_axis(path, prof, axis, lo, hi):
    """Time, hand position and distance of the hand's closest approach to the axis in [lo, hi]."""
    from scipy.optimize import minimize_scalar

    def dist(x):
        return float(_axis_distance(_path_of(path, prof, np.array([x]))[0], axis)[0])

    res = minimize_scalar(dist, bounds=(lo, hi), method="bounded", options={"xatol": 1e-13})
    cands = [(dist(x), x) for x in (lo, hi)] + [(float(res.fun), float(res.x))]
    d, tb = min(cands)
    return tb, _path_of(path, prof, np.array([tb]))[0][0], d


def _waist_error(kind, d, tb, T, pb, reach, turn=None):
    through = d <= 1e-9 * reach
    where = "passes through the waist axis" if through else f"passes {d:.3g} m from the waist axis"
    how = "" if turn is None else f", so q1 turns by {turn:.3g} rad between check samples"
    return PathError(f"the {kind} {where} (joint 1's axis), a singularity where q1 is undetermined"
                     f"{how}: closest at t = {tb:.10g} s of {T:.6g} s, at p = {_fmt(pb)}; plan "
                     f"the path further from the axis", tb, pb,
                     "passes through the waist axis" if through else "passes near the waist axis")


def _passages(robot, path, prof, kind, label, t, q, Jv, sigma, axis, reach):
    """The near-singular passages of a followable path on the check grid, as PathWarnings."""
    _, pd, pdd = _path_of(path, prof, t)
    qd, _ = joint_rates(robot, q, pd, pdd)
    speed = np.abs(qd)
    mean = float(np.mean(np.linalg.norm(qd, axis=1)))
    low = sigma < WARN_SIGMA * reach
    fast = speed.max(axis=1) > WARN_SPEED_RATIO * mean if mean > 0 else np.zeros(len(t), bool)
    flag = low | fast
    if not flag.any():
        return ()
    from scipy.optimize import minimize_scalar

    from ...kinematics import jacobian

    edges = np.diff(np.concatenate([[0], flag.astype(np.int8), [0]]))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)  # runs [a, b)
    out = []
    for a, b in zip(starts, stops, strict=True):
        i0 = a + int(np.argmin(sigma[a:b]))
        lo, hi = t[max(i0 - 1, 0)], t[min(i0 + 1, len(t) - 1)]

        def sig(x):
            qq, okk = _ik_branch(robot, _path_of(path, prof, np.array([x]))[0], label)
            if not okk[0]:
                return np.inf
            return float(np.linalg.svd(jacobian(robot, qq)[:, :3, :], compute_uv=False)[0, -1])

        res = minimize_scalar(sig, bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
        tb, sb = (float(res.x), float(res.fun)) if res.fun < sigma[i0] else (float(t[i0]), float(sigma[i0]))
        pp, pdx, pddx = _path_of(path, prof, np.array([tb]))
        qq, _ = _ik_branch(robot, pp, label)
        qdb = np.abs(joint_rates(robot, qq, pdx, pddx)[0][0])
        peak = np.maximum(speed[a:b].max(axis=0), qdb)
        jj = int(np.argmax(peak))
        dax = None if axis is None else float(_axis_distance(pp, axis)[0])
        out.append(PathWarning(kind=kind, time=tb, interval=(float(t[a]), float(t[b - 1])),
                               position=pp[0], sigma=sb, reach=reach,
                               joint=jj + 1, speed=float(peak[jj]),
                               ratio=float(peak[jj] / mean) if mean > 0 else 0.0,
                               axis_distance=dax, waist=dax is not None and dax <= 2 * sb,
                               revolute=bool(robot.revolute[jj])))
    return tuple(out)


def _reachable(robot, p):
    from ...kinematics import ik

    return np.asarray(ik(robot, p).reachable, dtype=bool).reshape(-1)
