"""Cartesian paths of arms without a closed-form pose IK, by numeric continuation: a 6-joint arm of
general geometry, a 5-joint arm given an orientation it can hold, a redundant arm (7 joints or
more, the Panda).

The tool pose along the path is the one a closed-form arm holds (:class:`~.task.PoseTask`): the
position p(s) on the line or arc, the orientation R(s) by the slerp (held when the end gives none).
The joint path q(s) is the solution of

    dq/ds = J+(q) [p'(s); k],    q(0) = q0

(J the geometric Jacobian, ``k`` the slerp's rotation vector, ``J+`` the pseudo-inverse), each
check-grid instant predicted from the one before by a Runge-Kutta step of that equation and then
corrected onto the exact pose by Gauss-Newton steps ``dq = J+ e`` (e the pose error), so the hand
is on the path to the solver's tolerance (1e-12 of the arm's size) at every sample. An instant
between grid samples is solved the same way from the grid sample before it, so ``q(t)`` is one
function of t whatever instants are asked for.

* A 6-joint arm (J square): the solution is locally unique; the continuation stays on the branch
  of the start.
* A redundant arm (more than 6 joints): among the solutions (a family) the equation takes, at every
  instant, the joint velocity of least norm, the limit of "the solution nearest the instant before"
  as the steps shrink: no motion along the self-motion that the path does not ask for. The rule
  depends on the path's geometry only, not on its timing (retiming for limits keeps the joint path).
  It is not cyclic: a closed path brings the hand back, not always the joints.
* A 5-joint arm (J has 6 rows, 5 columns): the path can be followed only where the arm can take its
  poses (the orientation with the position); where it cannot, the path is refused from there, quoting
  :func:`kinedyn.ik`'s reason (the closest pose, how far) where the path is farthest from them.

The start: the solution of the start pose nearest the reference joint values (``branch``: the
planner's rest pose, q = 0 within the joint limits, unless given), as :func:`kinedyn.ik` finds it.

The rates are exact, from J and its time derivative Jdot (:func:`jacobian_dot`), for the twist
``v = [p'; w]`` and its rate ``a = [p''; w']``:

* J square or with more rows than columns: ``qd = J+ v``, ``qdd = J+ (a - Jdot qd)``;
* more columns than rows (redundant): ``qd = J^T y`` with ``J J^T y = v``, and, differentiating,
  ``qdd = Jdot^T y + J^T (J J^T)^-1 (a - Jdot qd - J Jdot^T y)``, the derivative of the same
  least-norm rule (its part along the self-motion, ``Jdot^T y``, is not zero).

The checks on the grid, each failure with its time (bisected between grid instants) and place: the
corrector does not converge (the path leaves the workspace; a 5-joint arm's pose it cannot take; or,
where :func:`kinedyn.ik` still finds solutions, a fold: the solution followed meets another and
ends), a singularity (the smallest singular value of J, angular rows times the reach, below
:data:`~.checks.SINGULAR_SIGMA` of the reach), a jump between neighbouring samples (a switch of
solutions), the joint limits (no whole-turn shifts: the path is the one the arm takes). Near-singular
passages become warnings, as for every arm.
"""

from __future__ import annotations

import numpy as np

from .errors import JointValue, PathError, _fmt
from .task import PoseTask, Slerp, State
from .timing import _state

#: Gauss-Newton corrections per instant at most (from a Runge-Kutta prediction one or two suffice).
CORRECTIONS = 30
#: The corrector's tolerance: position error below this fraction of the arm's size, orientation
#: error below this many rad.
TOLERANCE = 1e-12
#: A step of a joint larger than this (rad, or m / the arm's size) between check samples, and 50
#: times the path's median step, is a jump.
JUMP = 0.5
#: The continuation steps from one check-grid instant to the one this many instants later; the
#: instants between are solved from the step before them (batched), as any other instant is.
STRIDE = 8


def numeric_arm(robot) -> bool:
    """Whether ``robot``'s Cartesian paths are followed by numeric continuation: 5 joints or more,
    and not a 6-joint arm with a closed-form pose IK."""
    return robot.dof >= 5 and not (robot.dof == 6 and robot.ik_geometry.pose is not None)


class ContinuedPoseTask(PoseTask):
    """The tool pose of an arm without a closed-form pose IK, followed by numeric continuation (see
    the module docstring). ``s_ref`` (K,), ``q_ref`` (K, n): the continuation's grid, set by
    :func:`follow`."""

    kind = "pose"
    numeric = True

    def __init__(self, robot, orientation: Slerp, path=None):
        from ...kinematics.inverse_lm import arm_size

        self.robot = robot
        self.orientation = orientation
        self._k = orientation.rotation_vector
        self.path = path
        self.size = arm_size(robot)
        self.reach = robot.reach  # m: the angular rows times it, as in PoseTask.jacobian
        self.s_ref = None
        self.q_ref = None

    @property
    def rule(self) -> str:
        """How the joint path is chosen, one sentence."""
        n = self.robot.dof
        if n > 6:
            return ("numeric continuation from the start: of the family of solutions at each instant the one "
                    "reached by the least joint velocity (q' = J+ [p'; w], the limit of the solution nearest "
                    "the instant before)")
        return "numeric continuation from the start, each instant solved from the one before"

    def waist_points(self, st: State) -> np.ndarray:
        return st.p

    # ---------------------------------------------------------------- the continuation's parts
    def error(self, q, s):
        """Pose error at q (N, n) against the path at s (N,): position (N, 3), m, and the rotation
        vector of ``R(s) R(q)^T`` (N, 3), rad (world frame)."""
        from ...kinematics import fk
        from ...kinematics.inverse_lm import rotation_vector

        T = fk(self.robot, q)
        p = self.path(s)[0]
        R = self.orientation(s)
        return p - T[:, :3, 3], rotation_vector(R @ np.swapaxes(T[:, :3, :3], -1, -2))

    def _lsq(self, J, b):
        """``J+ b`` (N, n) for J (N, 6, n), b (N, 6), both with angular rows times the reach."""
        return np.einsum("nij,nj->ni", np.linalg.pinv(J), b)

    def tangent(self, q, s):
        """dq/ds (N, n) at q (N, n) and s (N,): ``J+ [p'(s); k]``."""
        r = self.reach
        dp = self.path(s)[1]
        x = np.concatenate([dp, np.broadcast_to(r * self._k, dp.shape)], 1)
        return self._lsq(self.jacobian(q), x)

    def correct(self, q, s, iterations=CORRECTIONS):
        """Gauss-Newton from q (N, n) onto the pose at s (N,): ``(q, converged, position error (m),
        orientation error (rad))``, each (N,) but q. Within the tolerance it takes one step more, so
        that q is exact to round-off (the second differences of the joint path need it). A step is
        at most 0.5 in every joint (rad, or m for a prismatic joint); where the steps
        stall the last q is the closest pose the corrector found (least squares, angular errors
        times the reach)."""
        q = np.array(q, dtype=float)
        r = self.reach
        tol_p, tol_w = TOLERANCE * self.size, TOLERANCE
        ep, ew = self.error(q, s)
        polished = np.zeros(q.shape[0], bool)
        for _ in range(iterations):
            pe, we = np.linalg.norm(ep, axis=1), np.linalg.norm(ew, axis=1)
            done = polished & (pe <= tol_p) & (we <= tol_w)
            if done.all() or not np.all(np.isfinite(q)):
                break
            polished = (pe <= tol_p) & (we <= tol_w)  # within the tolerance: one step more, to round-off
            dq = self._lsq(self.jacobian(q), np.concatenate([ep, r * ew], 1))
            big = np.max(np.abs(dq), axis=1, keepdims=True)
            dq *= np.minimum(1.0, 0.5 / np.maximum(big, 1e-300))
            q = np.where(done[:, None], q, q + dq)
            ep, ew = self.error(q, s)
        pe, we = np.linalg.norm(ep, axis=1), np.linalg.norm(ew, axis=1)
        ok = (pe <= tol_p) & (we <= tol_w) & np.all(np.isfinite(q), axis=1)
        return q, ok, pe, we

    def advance(self, q0, s0, s1):
        """From q0 (N, n) at s0 (N,) to s1 (N,): one Runge-Kutta step of dq/ds, then corrected
        (:meth:`correct`)."""
        h = (s1 - s0)[:, None]
        k1 = self.tangent(q0, s0)
        k2 = self.tangent(q0 + 0.5 * h * k1, s0 + 0.5 * h[:, 0])
        k3 = self.tangent(q0 + 0.5 * h * k2, s0 + 0.5 * h[:, 0])
        k4 = self.tangent(q0 + h * k3, s1)
        return self.correct(q0 + h * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0, s1)

    def ik_branch(self, st: State, label=None):
        """The joint path at the states (N, n) and where it was found (N,): each state advanced from
        the grid sample at or before its s."""
        s = np.clip(np.asarray(st.s, dtype=float), self.s_ref[0], self.s_ref[-1])
        k = np.clip(np.searchsorted(self.s_ref, s, side="right") - 1, 0, len(self.s_ref) - 1)
        q, ok, _, _ = self.advance(self.q_ref[k], self.s_ref[k], s)
        return q, ok

    def rates(self, q, st: State):
        """Exact joint velocities and accelerations (N, n) (see the module docstring)."""
        from ...kinematics import jacobian
        from ...kinematics.differential import jacobian_dot, solve_square

        q = np.asarray(q, dtype=float)
        w, wd = self.angular(st)
        v = np.concatenate([st.pd, w], 1)
        a = np.concatenate([st.pdd, wd], 1)
        J = jacobian(self.robot, q)
        if self.robot.dof <= 6:
            P = np.linalg.pinv(J)
            qd = np.einsum("nij,nj->ni", P, v)
            Jd = jacobian_dot(self.robot, q, qd)
            return qd, np.einsum("nij,nj->ni", P, a - np.einsum("nij,nj->ni", Jd, qd))
        JT = np.swapaxes(J, -1, -2)
        G = J @ JT
        y = solve_square(G, v)
        qd = np.einsum("nij,nj->ni", JT, y)
        Jd = jacobian_dot(self.robot, q, qd)
        JdTy = np.einsum("nji,nj->ni", Jd, y)
        rhs = a - np.einsum("nij,nj->ni", Jd, qd) - np.einsum("nij,nj->ni", J, JdTy)
        return qd, JdTy + np.einsum("nij,nj->ni", JT, solve_square(G, rhs))


def start_solution(robot, task, st0: State, ref, kind):
    """The start's joint values (n,): the solution of the start pose nearest ``ref`` (n,) within the
    joint limits (:func:`kinedyn.ik`; for a redundant arm its solution nearest ``ref``), polished by
    the corrector; PathError at t = 0 where there is none, with the IK's reason."""
    from ...kinematics import ik

    T0 = task.targets(st0)[0]
    sol = ik(robot, T0, q0=ref)
    q, valid = sol.nearest(ref, unwrap=True)
    p0 = st0.p[0]
    if not bool(valid):
        why = sol.reason if sol.reason else "no solution within the joint limits"
        raise PathError(f"the {kind} cannot start: the start pose at p = {_fmt(p0)} cannot be reached: {why}",
                        0.0, p0, "leaves the workspace")
    q, ok, _, _ = task.correct(np.asarray(q, dtype=float)[None], st0.s)
    return q[0]


def follow(robot, path, prof, task: ContinuedPoseTask, branch, kind, t, st):
    """Continue the start's solution along the grid t (path states ``st``); the checked
    :class:`CartesianTrajectory`, or PathError at the first time the path cannot be followed."""
    from ...kinematics._input import joint_array
    from .checks import SINGULAR_SIGMA, _null_motion, _passages, _sigma_min, _waist_axis
    from .trajectory import CartesianTrajectory

    T = prof.duration
    n = robot.dof
    lim = np.asarray(robot.joint_limits, dtype=float)
    if branch is None:
        ref = np.clip(np.zeros(n), lim[:, 0], lim[:, 1])  # the planner's rest pose
    elif isinstance(branch, str):
        from ...errors import InputError

        raise InputError(f"branch picks a closed-form IK branch; {robot.name}'s Cartesian paths are followed "
                         "numerically (no branch labels): leave branch out, or give joint values (n,) the start's "
                         "solution is to be nearest")
    else:
        ref = joint_array(robot, branch, "branch").reshape(n)
    task.path = path
    s = st.s
    nodes = np.unique(np.append(np.arange(0, len(t), STRIDE), len(t) - 1))
    qn = np.empty((nodes.size, n))
    qn[0] = start_solution(robot, task, _state(path, prof, t[:1]), ref, kind)
    scale = np.where(robot.revolute, 1.0, task.size)

    def at(x):
        return _state(path, prof, np.array([x]))

    def bisect(bad, lo, hi):
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if mid in (lo, hi):
                break
            if bad(mid):
                hi = mid
            else:
                lo = mid
        return hi

    for k in range(1, nodes.size):
        a, b = nodes[k - 1], nodes[k]
        qk, ok, _, _ = task.advance(qn[k - 1:k], s[a:a + 1], s[b:b + 1])
        if not ok[0]:
            def lost(x, k=k, a=a):
                return not task.advance(qn[k - 1:k], s[a:a + 1], at(x).s)[1][0]

            raise _no_pose(robot, task, kind, path, prof, bisect(lost, t[a], t[b]), prof.duration, t[b], qn[k - 1])
        qn[k] = qk[0]
    task.s_ref, task.q_ref = s[nodes], qn
    q, ok = task.ik_branch(st)  # every check instant, from the continuation's step before it
    if not ok.all():
        j = int(np.flatnonzero(~ok)[0])

        def lost_between(x):
            return not task.ik_branch(at(x))[1][0]

        raise _no_pose(robot, task, kind, path, prof, bisect(lost_between, t[j - 1], t[j]), prof.duration, t[j],
                       q[j - 1])
    # a jump between neighbouring samples: a switch of solutions the corrector made
    steps = np.abs(np.diff(q, axis=0)) / scale
    jump = np.flatnonzero(np.any(steps > np.maximum(JUMP, 50 * (np.median(steps, axis=0) + 1e-12)), axis=1))
    if jump.size:
        j = int(jump[0]) + 1
        i = int(np.argmax(steps[j - 1]))
        turn = abs(q[j, i] - q[j - 1, i])
        raise PathError(f"the {kind} jumps between IK solutions near t = {t[j]:.6g} s of {T:.6g} s, at "
                        f"p = {_fmt(st.p[j])} (q{i + 1} turns by {{0}} between check samples)", float(t[j]), st.p[j],
                        "branch jump", (JointValue(float(turn), bool(robot.revolute[i]), digits=3),))
    # singularities: the task Jacobian's smallest singular value
    reach = max(robot.reach, 1e-12)
    sigma = _sigma_min(task.jacobian(q))
    tiny = np.flatnonzero(sigma < SINGULAR_SIGMA * reach)
    if tiny.size:
        j = int(tiny[0])

        def singular(x):
            qq, okk = task.ik_branch(at(x))
            return (not okk[0]) or bool(_sigma_min(task.jacobian(qq))[0] < SINGULAR_SIGMA * reach)

        tb = 0.0 if j == 0 else bisect(singular, t[j - 1], t[j])
        sb = at(tb)
        still = _null_motion(task, sb, None) if n <= 6 else ""  # a redundant arm's J always has a null direction
        raise PathError(f"the {kind} crosses a singularity at t = {tb:.10g} s of {T:.6g} s, at p = {_fmt(sb.p[0])}"
                        f"{still}", tb, sb.p[0], "crosses a singularity")
    # the joint limits (the continuation does not wrap angles: the path is the one the arm takes)
    slack = 1e-12 * np.maximum(1.0, np.where(np.isfinite(lim), np.abs(lim), 0.0))
    out = (q < lim[:, 0] - slack[:, 0]) | (q > lim[:, 1] + slack[:, 1])
    if out.any():
        j = int(np.flatnonzero(out.any(axis=1))[0])
        i = int(np.flatnonzero(out[j])[0])

        def outside(x):
            qq = task.ik_branch(at(x))[0][0, i]
            return bool(qq < lim[i, 0] - slack[i, 0] or qq > lim[i, 1] + slack[i, 1])

        tb = 0.0 if j == 0 else bisect(outside, t[j - 1], t[j])
        sb = at(tb)
        qb = float(task.ik_branch(sb)[0][0, i])
        rev = bool(robot.revolute[i])
        raise PathError(f"the {kind} leaves joint {i + 1}'s limits {{0}} at t = {tb:.6g} s of {T:.6g} s, at "
                        f"p = {_fmt(sb.p[0])} (q{i + 1} = {{1}})", tb, sb.p[0], "leaves the joint limits",
                        (JointValue((float(lim[i, 0]), float(lim[i, 1])), rev), JointValue(qb, rev)))
    label = "numeric"
    warns = _passages(robot, path, prof, task, kind, label, t, q, st, sigma, _waist_axis(robot), reach)
    return CartesianTrajectory(duration=T, robot=robot, path=path, profile=prof, branch=label, kind=kind,
                               reference_t=t, reference_q=q, warnings=warns, task=task)


def _no_pose(robot, task, kind, path, prof, tb, T, tj, q_before):
    """The PathError where the corrector finds no pose from the instant before (first at tb, bisected;
    tj the check instant after it). :func:`kinedyn.ik` at instants from tj to the end says why: where it
    finds solutions, the one followed ends at a singularity (it meets another solution: a fold);
    where it finds none, the pose is out of reach, or (fewer than 6 joints) its orientation does not go
    with its position, and the IK's reason (the closest pose, how far) is quoted where the pose is farthest
    from the arm's reach."""
    from ...kinematics import ik

    pb = _state(path, prof, np.array([tb])).p[0]
    ts = np.unique(np.concatenate([[tj], np.linspace(tj, T, 11)]))
    sol = ik(robot, task.targets(_state(path, prof, ts)))
    found = np.asarray(sol.reachable, dtype=bool).reshape(-1)
    where = f"t = {tb:.10g} s of {T:.6g} s, at p = {_fmt(pb)}"
    if found[0]:
        return PathError(f"the {kind} crosses a singularity at {where}: the solution followed from the start ends "
                         "there (it meets another solution); the poses after it are reached by other solutions only",
                         tb, pb, "crosses a singularity")
    miss = np.min(np.asarray(sol.error) + robot.reach * np.asarray(sol.orientation_error), axis=-1)
    k = int(np.argmax(np.where(found, -np.inf, miss)))
    why = np.asarray(sol.reason).reshape(-1)[k]
    if robot.dof < 6:  # its poses are a 5-D set: the path's orientation does not go with its positions
        return PathError(f"the {kind} asks for tool poses this {robot.dof}-joint arm cannot take (the orientation with "
                         f"that position) from {where}; at t = {ts[k]:.6g} s: {why}", tb, pb, "pose not held")
    return PathError(f"the {kind} leaves the workspace at {where}; at t = {ts[k]:.6g} s: {why}", tb, pb,
                     "leaves the workspace")
