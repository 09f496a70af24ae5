"""The checks a Cartesian path passes before it is returned, on a fine grid of instants: the
workspace, the IK branch, singularities (bisected to the crossing), branch jumps, the waist axis,
the joint limits; near-singular passages become PathWarnings (see the package docstring).

Every check asks the path's task (:mod:`.task`) for the IK solution, the task Jacobian and the
point that must stay off joint 1's axis, so one set of checks serves every kind of arm."""

from __future__ import annotations

import numpy as np

from .errors import JointValue, PathError, PathWarning, _fmt
from .limits import _within_limits
from .timing import _state
from .trajectory import CartesianTrajectory

_CHECK_SAMPLES = 2001
WARN_SIGMA = 1e-3  # warn below this smallest singular value of the task Jacobian, as a fraction of the reach
WARN_SPEED_RATIO = 20.0  # warn when a joint speed exceeds this multiple of the mean joint speed
SINGULAR_SIGMA = 1e-7  # a singularity below this smallest singular value, as a fraction of the reach


def _wrapdiff(robot, dq):
    dq = np.array(dq, dtype=float)
    rev = robot.revolute
    dq[..., rev] = np.remainder(dq[..., rev] + np.pi, 2 * np.pi) - np.pi
    return dq


def _sigma_min(J):
    with np.errstate(all="ignore"):
        return np.linalg.svd(J, compute_uv=False)[:, -1]


def _check(robot, path, prof, task, label, kind, t, st):
    """Follow ``label`` on the grid t (path states ``st``); PathError at the first time the path
    cannot be followed."""
    T = prof.duration
    p = st.p
    q, ok = task.ik_branch(st, label)
    reach = max(robot.reach, 1e-12) if hasattr(robot, "reach") else 1.0
    axis = _waist_axis(robot)

    def at(x):
        return _state(path, prof, np.array([x]))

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
        sb = at(tb)
        pb = sb.p[0]
        if waist and axis is not None:
            d = float(_axis_distance(task.waist_points(sb), axis)[0])
            if d <= 1e-6 * reach:  # the singular point is on the waist axis: its closest approach (a path's end)
                lo, hi = t[max(j - 1, 0)], t[min(j + 1, len(t) - 1)]
                tc, pc, dc = _closest_to_axis(path, prof, task, axis, lo, hi)
                if dc < d:
                    tb, pb, d = tc, pc, dc
                raise _waist_error(kind, d, tb, T, pb, reach, point=_point_name(task))
        extra = _null_motion(task, sb, label) if waist else ""
        raise PathError(f"the {kind} {what} at t = {tb:.10g} s of {T:.6g} s, at p = {_fmt(pb)}{extra}",
                        tb, pb, what)

    if not ok.all():
        j = int(np.flatnonzero(~ok)[0])
        sj = _state(path, prof, t[j:j + 1])
        reachable = bool(np.asarray(task.solve(sj).reachable).reshape(-1)[0])
        what = "leaves the workspace" if not reachable else f"loses IK branch {label}"

        def bad(x):
            return not task.ik_branch(at(x), label)[1][0]

        fail_at(bad, j, what)
    # unwrap along the path: the reference for sampling at any t
    rev = robot.revolute
    qu = q.copy()
    qu[:, rev] = np.unwrap(q[:, rev], axis=0)
    # singularities: det of the task Jacobian changes sign, or sigma_min tiny
    Jt = task.jacobian(qu)
    det = np.linalg.det(Jt)
    scale = reach
    sigma = _sigma_min(Jt)
    tiny = sigma < SINGULAR_SIGMA * scale
    flips = np.flatnonzero(np.sign(det[1:]) * np.sign(det[:-1]) < 0) + 1
    first_tiny = int(np.flatnonzero(tiny)[0]) if tiny.any() else len(t)
    first_flip = int(flips[0]) if flips.size else len(t)
    if min(first_tiny, first_flip) < len(t):
        # a sign change of det is bisected to the crossing itself; a touch without one
        # to where sigma_min becomes tiny
        flip = first_flip < len(t) and first_flip <= first_tiny + 1  # (no flip at all: a path ending singular)
        j = first_flip if flip else first_tiny
        d0 = det[j - 1] if j > 0 else det[0]

        after = np.flatnonzero(~tiny[j:])
        k = j + int(after[0]) if (not flip and after.size and j > 0) else None

        def crossed(x):
            qq, okk = task.ik_branch(at(x), label)
            if not okk[0]:
                return True
            if k is not None:  # through the singular region: which side's solution is it on?
                d_before = np.linalg.norm(_wrapdiff(robot, qq[0] - q[j - 1]))
                d_after = np.linalg.norm(_wrapdiff(robot, qq[0] - q[k]))
                return bool(d_after < d_before)
            J = task.jacobian(qq)
            if flip:
                return bool(np.sign(np.linalg.det(J)[0]) != np.sign(d0))
            return bool(_sigma_min(J)[0] < SINGULAR_SIGMA * scale)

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
                tb, pb, d = _closest_to_axis(path, prof, task, axis, t[j - 1], t[j])
                if d <= max(1e-2 * reach, float(np.linalg.norm(p[j] - p[j - 1]))):
                    raise _waist_error(kind, d, tb, T, pb, reach, float(steps[j - 1, 0]), _point_name(task))
            # the jump across a singular point between the samples (a 6R arm's wrist, where q4 and
            # q6 turn by half a turn in no time) is that singularity; else a switch of solutions
            tb, sb = _least_sigma(task, path, prof, label, t[j - 1], t[j])
            sx = at(tb)
            if sb < 1e-6 * scale:
                pb = sx.p[0]
                raise PathError(f"the {kind} crosses a singularity at t = {tb:.10g} s of {T:.6g} s, at "
                                f"p = {_fmt(pb)}{_null_motion(task, sx, label)}", tb, pb, "crosses a singularity")
            i = int(np.argmax(steps[j - 1]))
            turn = f"q{i + 1} turns by {{0}} between check samples"
            by = (JointValue(float(steps[j - 1, i]), bool(robot.revolute[i]), digits=3),)
            if sb < WARN_SIGMA * scale:  # followed, but so near a singularity that it takes no time
                pb = sx.p[0]
                raise PathError(f"the {kind} passes so near a singularity at t = {tb:.6g} s of {T:.6g} s, at "
                                f"p = {_fmt(pb)}, that {turn} (smallest singular value {sb:.3g} m, {sb / scale:.3g} "
                                f"of the reach{_null_motion(task, sx, label)}); plan the path further from it",
                                tb, pb, "passes near a singularity", by)
            pb = p[j]
            raise PathError(f"the {kind} jumps between IK solutions near t = {t[j]:.6g} s of {T:.6g} s, at "
                            f"p = {_fmt(pb)} ({turn})", float(t[j]), pb, "branch jump", by)
    qu = _within_limits(robot, kind, label, t, p, qu)
    warns = _passages(robot, path, prof, task, kind, label, t, qu, st, sigma, axis, reach)
    return CartesianTrajectory(duration=T, robot=robot, path=path, profile=prof, branch=label,
                               kind=kind, reference_t=t, reference_q=qu, warnings=warns, task=task)


def _null_motion(task, st, label):
    """For a 6-joint arm: ", where the tool stands still for a motion of q4, q6" (the joints of the
    task Jacobian's null direction at the state st, one element), else ""."""
    if task.kind != "pose":
        return ""
    q, ok = task.ik_branch(st, label)
    if not ok[0]:
        return ""
    v = np.linalg.svd(task.jacobian(q))[2][0, -1]
    joints = np.flatnonzero(np.abs(v) > 0.25 * np.abs(v).max()) + 1
    return ", where the tool stands still for a motion of " + ", ".join(f"q{j}" for j in joints)


def _point_name(task):
    return "wrist point" if task.kind == "pose" else "hand"


def _least_sigma(task, path, prof, label, lo, hi):
    """Time and value of the least sigma_min of the task Jacobian on [lo, hi] (on the branch)."""
    from scipy.optimize import minimize_scalar

    def sig(x):
        qq, okk = task.ik_branch(_state(path, prof, np.array([x])), label)
        return float(_sigma_min(task.jacobian(qq))[0]) if okk[0] else np.inf

    res = minimize_scalar(sig, bounds=(lo, hi), method="bounded", options={"xatol": 1e-13})
    return float(res.x), float(res.fun)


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


def _closest_to_axis(path, prof, task, axis, lo, hi):
    """Time, hand position and distance of the closest approach to the axis in [lo, hi] of the
    task's waist point (the hand, or a 6R arm's wrist point)."""
    from scipy.optimize import minimize_scalar

    def dist(x):
        return float(_axis_distance(task.waist_points(_state(path, prof, np.array([x]))), axis)[0])

    res = minimize_scalar(dist, bounds=(lo, hi), method="bounded", options={"xatol": 1e-13})
    cands = [(dist(x), x) for x in (lo, hi)] + [(float(res.fun), float(res.x))]
    d, tb = min(cands)
    return tb, _state(path, prof, np.array([tb])).p[0], d


def _waist_error(kind, d, tb, T, pb, reach, turn=None, point="hand"):
    through = d <= 1e-9 * reach
    where = "passes through the waist axis" if through else f"passes {d:.3g} m from the waist axis"
    if point != "hand":
        where = where.replace("passes", f"takes the {point}", 1)
    if through and tb in (0.0, T):  # the path's start or end is on the axis
        end = "starts" if tb == 0.0 else "ends"
        where = f"{end} on the waist axis" if point == "hand" else f"{end} with the {point} on the waist axis"
    how = "" if turn is None else ", so q1 turns by {0} between check samples"
    return PathError(f"the {kind} {where} (joint 1's axis), a singularity where q1 is undetermined"
                     f"{how}: closest at t = {tb:.10g} s of {T:.6g} s, at p = {_fmt(pb)}; plan "
                     f"the path further from the axis", tb, pb,
                     "passes through the waist axis" if through else "passes near the waist axis",
                     () if turn is None else (JointValue(turn, True, digits=3),))


def _passages(robot, path, prof, task, kind, label, t, q, st, sigma, axis, reach):
    """The near-singular passages of a followable path on the check grid, as PathWarnings."""
    qd, _ = task.rates(q, st)
    speed = np.abs(qd)
    mean = float(np.mean(np.linalg.norm(qd, axis=1)))
    low = sigma < WARN_SIGMA * reach
    fast = speed.max(axis=1) > WARN_SPEED_RATIO * mean if mean > 0 else np.zeros(len(t), bool)
    flag = low | fast
    if not flag.any():
        return ()
    from scipy.optimize import minimize_scalar

    edges = np.diff(np.concatenate([[0], flag.astype(np.int8), [0]]))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)  # runs [a, b)
    out = []
    for a, b in zip(starts, stops, strict=True):
        i0 = a + int(np.argmin(sigma[a:b]))
        lo, hi = t[max(i0 - 1, 0)], t[min(i0 + 1, len(t) - 1)]

        def sig(x):
            qq, okk = task.ik_branch(_state(path, prof, np.array([x])), label)
            if not okk[0]:
                return np.inf
            return float(_sigma_min(task.jacobian(qq))[0])

        res = minimize_scalar(sig, bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
        tb, sb = (float(res.x), float(res.fun)) if res.fun < sigma[i0] else (float(t[i0]), float(sigma[i0]))
        sx = _state(path, prof, np.array([tb]))
        qq, _ = task.ik_branch(sx, label)
        qdb = np.abs(task.rates(qq, sx)[0][0])
        peak = np.maximum(speed[a:b].max(axis=0), qdb)
        jj = int(np.argmax(peak))
        dax = None if axis is None else float(_axis_distance(task.waist_points(sx), axis)[0])
        out.append(PathWarning(kind=kind, time=tb, interval=(float(t[a]), float(t[b - 1])),
                               position=sx.p[0], sigma=sb, reach=reach,
                               joint=jj + 1, speed=float(peak[jj]),
                               ratio=float(peak[jj] / mean) if mean > 0 else 0.0,
                               axis_distance=dax, waist=dax is not None and dax <= 2 * sb,
                               revolute=bool(robot.revolute[jj]), task=task.kind))
    return tuple(out)

