"""Joint-space motions: :func:`plan`, from rest to rest between hand positions (IK at the ends) or joint
values, optionally through via points (a C2 cubic spline or a quintic blend)."""

from __future__ import annotations

import dataclasses

import numpy as np

from .._checks import shown
from ..trajectory._base import MAX_DURATION, MIN_DURATION
from .branch import GIVEN_REASON, INHERITED_REASON
from .cartesian import point_or_pose
from .checks import motion_warnings
from .motion import PROFILES, Plan, PlanError, Waypoint
from .points import (
    check_branch,
    check_duration,
    check_joints,
    check_limits,
    check_pitch,
    check_within_limits,
    numbered_label,
    solve_point,
)


def plan(robot, start=None, end=None, *, via=(), start_q=None, end_q=None, via_q=(), profile="cubic",
         duration=None, durations=None, vmax=None, amax=None, branch=None, pitch=None, near=None, name="") -> Plan:
    """A joint-space motion from rest to rest, with IK at the hand points.

    Parameters
    ----------
    robot : Robot
    start, end : array_like, shape (3,) or (4, 4), optional
        Hand positions, m (IK on one branch), or tool poses ``T_world_tool`` (4, 4) (every solution
        of the pose: a 6-axis arm's eight labelled ones, a 4- or 5-axis pitch arm's four where it can
        hold the orientation, the numeric solver's elsewhere); or give ``start_q`` / ``end_q`` (n,)
        joint values instead (rad, m; within the joint limits), each end either way. A position alone
        on a 4- or 5-axis pitch arm is solved as ``kinedyn.ik`` solves it: at the default tool pitch
        (-90 deg, the tool pointing straight down; a branch that cannot point down there takes the
        nearest pitch it can), four labelled solutions, so that the motion ends on the IK table's row
        of its label.
    via, via_q : sequence of (3,) or of (n,), optional
        Points to pass between the ends: hand positions (with hand ends) or joint values (with
        joint ends). The motion is then a C2 cubic spline (``profile="cubic"``) or a quintic blend
        (``"quintic"``) through them, at rest at both ends.
    profile : {"cubic", "quintic", "trapezoidal"}
    duration : float, optional
        s; default 1 s, or, with ``vmax``/``amax``, the shortest time within them (a trapezoid takes
        both: its blends then respect the limits). Through via points: split evenly over the segments.
    durations : sequence of float, optional
        Through via points: the time of each segment, s.
    vmax, amax : float or array_like (n,), optional
        Joint velocity and acceleration limits (rad/s, rad/s^2): the motion is slowed to them.
    branch : str, optional
        IK branch of every hand point; default: :mod:`kinedyn.planning.branch`'s policy
        (front-down on the waist-shoulder-elbow family; on every other arm, and for a redundant
        target, whose solutions form a family, the one nearest the rest pose at the first point and
        nearest the point before at every later one).
    pitch : float or sequence, optional
        The tool's pitch at the hand points, rad (the angle of its approach direction from the
        horizontal, -pi/2 pointing straight down; see ``kinedyn.ik``): one value for every hand
        point, or one per hand point (start, via points, end; None for a position alone). For an
        arm with a waist and three parallel pitch axes (4 joints, 5 with a wrist roll), solved in
        closed form; the solutions are labelled, and ``branch`` may name one.
    near : True or array_like (n,), optional
        Choose every hand point's solution by nearness, the first nearest ``near`` (True: the rest
        pose, q = 0 within the joint limits) and each later one nearest the point before, instead of
        a closed-form arm's default branch; on a pitch arm a position alone is then the solution
        nearest that reference of its whole family over the tool's pitch (``kinedyn ik --near``),
        not the default pitch's. Not with ``branch``, nor with joint ends (True only, next to
        given joints: their nearest is already the rule).

    Returns
    -------
    Plan
        With ``checks`` / ``warnings``: a hand detour or an elbow over the head
        (:func:`kinedyn.planning.motion_warnings`).

    Raises
    ------
    PlanError
        Bad arguments (exit 2 on the command line); a :class:`~kinedyn.planning.JointLimitError` for joint
        values (``start_q``, ``end_q``, ``via_q``) outside the joint limits.
    PathError
        A hand point out of reach or without a solution on the branch; a spline through via points that
        leaves a joint's limits between points within them (exit 1).
    """
    from ..kinematics import nearest_turn

    if profile not in PROFILES:
        raise PlanError(f"profile must be one of {', '.join(PROFILES)}, got {profile!r}")
    for a, b, key in ((start, start_q, "start"), (end, end_q, "end")):
        if (a is None) == (b is None):
            raise PlanError(f"give {key} (a hand position) or {key}_q (joint values), one of them")
    via, via_q = (() if v is None else tuple(v) for v in (via, via_q))  # a list, or an array (k, n)
    if via and via_q:
        raise PlanError("give via (hand positions) or via_q (joint values), not both")
    if via and (start is None or end is None):
        raise PlanError("via takes hand positions, between hand positions start and end; with joint ends use via_q")
    if via_q and (start_q is None or end_q is None):
        raise PlanError("via_q takes joint values, between start_q and end_q; with hand ends use via")
    near_q, nearest = check_near(robot, near, branch, start_q is not None, end_q is not None)
    start, end = (None if v is None else point_or_pose(v, key) for v, key in ((start, "start"), (end, "end")))
    posed = [k for k, v in (("start", start), ("end", end)) if v is not None and np.shape(v) == (4, 4)]
    if posed and start is not None and end is not None and len(posed) == 1:
        raise PlanError(f"{posed[0]} is a tool pose and {'end' if posed[0] == 'start' else 'start'} a hand position: "
                        "give both as tool poses (or the other end as joint values)")
    if posed and robot.dof <= 3:
        raise PlanError(f"{posed[0]}: this {robot.dof}-joint arm places its tool point only; it cannot also choose "
                        "the tool's orientation (give a hand position)")
    if posed and via:
        raise PlanError("via takes hand positions; a motion between tool poses goes without them (or give via_q "
                        "between joint values)")
    count = (start is not None) + len(via) + (end is not None)
    if posed and pitch is not None:
        what = "is a tool pose" if len(posed) == 1 else "are tool poses"
        raise PlanError(f"pitch goes with hand positions; {' and '.join(posed)} {what}, whose orientation is given "
                        "whole")
    pitches = check_pitch(robot, pitch, count)
    # labelled solutions at every hand point, unless one is searched over its family (near, a position alone)
    labelled = count > 0 and (not nearest or all(v is not None for v in pitches)) and not posed
    branch = check_pose_branch(robot, branch) if posed else check_branch(robot, branch, pitch=labelled)
    duration = check_duration(duration)
    vmax, amax = check_limits(vmax, amax)
    # the waist-shoulder-elbow closed form's branch rule (a position at every point, not asked to go by nearness)
    three = robot.ik_geometry.position is not None and not nearest and not posed
    # the points, in order: None where a hand position is still to be solved
    hand = [start, *via, end] if start is not None and end is not None else None
    if start_q is not None and end_q is not None:
        rows = [check_within_limits(robot, check_joints(robot, start_q, "start_q"), "start_q"),
                *(check_within_limits(robot, check_joints(robot, q, f"via point {i}"), "via_q", i)
                  for i, q in enumerate(via_q, 1)),
                check_within_limits(robot, check_joints(robot, end_q, "end_q"), "end_q")]
        points = [Waypoint(q=r, how=GIVEN_REASON) for r in rows]
        label, reason = None, ""
    elif hand is not None:  # every point a hand position, each next the short way from the last
        points, label, reason = [], branch, ""
        for i, p in enumerate(hand):
            where = "the start point" if i == 0 else "the end point" if i == len(hand) - 1 else f"via point {i}"
            how_near = "nearest the start" if i == 1 and not via else "nearest the point before"
            if i == 0 and near_q is not None:
                how_near = "nearest the reference given (near)"
            if three:  # one branch: the default (or the named one) at the first point, kept after it
                q, lab, how, sol, family, tilt = solve_point(robot, p, where, label, None, how_near,
                                                  GIVEN_REASON if branch is not None else INHERITED_REASON)
            else:      # nearest the rest pose, then each nearest the point before (or the named branch; a
                # numeric solution's number names the first point's only: the numbers differ from point to point)
                named = None if points and numbered_label(branch or "") else branch
                q, lab, how, sol, family, tilt = solve_point(robot, p, where, named, points[-1].q if points else near_q,
                                                  how_near, pitch=pitches[i], nearest=nearest)
            if not points:
                label, reason = lab, how
            else:
                q = nearest_turn(robot, q, points[-1].q)
            points.append(Waypoint(q=np.asarray(q, dtype=float), position=_position(p), branch=lab, how=how,
                                   solutions=sol, family=family, pitch=tilt, orientation=_orientation(p)))
    else:  # one end in joints, the other a hand position: nearest the given joints unless a branch is named
        given_start = start_q is not None
        key = "start_q" if given_start else "end_q"
        q_given = check_within_limits(robot, check_joints(robot, start_q if given_start else end_q, key), key)
        p = end if given_start else start
        where = "the end point" if given_start else "the start point"
        q, lab, how, sol, family, tilt = solve_point(robot, p, where, branch, None if branch is not None else q_given,
                                          "nearest " + ("start_q" if given_start else "end_q"), pitch=pitches[0],
                                          nearest=nearest)
        q = nearest_turn(robot, q, q_given)
        solved = Waypoint(q=np.asarray(q, dtype=float), position=_position(p), branch=lab, how=how,
                          solutions=sol, family=family, pitch=tilt, orientation=_orientation(p))
        given = Waypoint(q=q_given, how=GIVEN_REASON)
        points = [given, solved] if given_start else [solved, given]
        label, reason = lab, how
    pts = np.array([w.q for w in points])
    if len(points) > 2:
        traj = _through(pts, profile, duration, durations, vmax, amax)
        kind = "via"
    else:
        if durations is not None:
            raise PlanError("durations times the segments between via points; give via or via_q (or duration)")
        traj = _segment(pts[0], pts[1], profile, duration, vmax, amax)
        kind = "joint"
    within_limits_between(robot, traj, profile if kind == "joint" else
                          "cubic spline" if profile == "cubic" else "quintic blend")
    out = Plan(kind=kind, profile=profile, trajectory=traj, branch=label, branch_reason=reason,
               waypoints=tuple(points), name=name)
    checks = motion_warnings(robot, out)
    return dataclasses.replace(out, checks=checks, warnings=tuple(str(c) for c in checks)) if checks else out


def joint_extremes(traj) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The exact least and greatest value of each joint over a piecewise polynomial motion, and when:
    ``(low (n,), t_low (n,), high (n,), t_high (n,))``, from the roots of q' on every piece and the
    piece ends. Each piece is taken in its own time scaled to [0, 1], where a rounding-size leading
    coefficient (a cubic spline's 7e-15 on a piece that is a parabola) is dropped before the roots are
    found, so that it does not throw the real root away."""
    c = np.asarray(traj.pieces, dtype=float)
    b = np.asarray(traj.breakpoints, dtype=float)
    m, n = c.shape[:2]
    low, high = np.full(n, np.inf), np.full(n, -np.inf)
    t_low, t_high = np.zeros(n), np.zeros(n)
    powers = np.arange(c.shape[2])
    for k in range(m):
        h = b[k + 1] - b[k]
        for i in range(n):
            a = c[k, i] * h ** powers.astype(float)           # q on the piece as a polynomial of s = t' / h
            d = a[1:] * powers[1:]                              # dq/ds
            big = np.abs(d).max(initial=0.0)
            keep = np.flatnonzero(np.abs(d) > 1e-12 * big)
            cand = [0.0, 1.0]
            if keep.size and keep[-1] >= 1:
                r = np.polynomial.polynomial.polyroots(d[:keep[-1] + 1])
                r = r.real[np.abs(r.imag) <= 1e-9]
                cand.extend(r[(r > 0) & (r < 1)].tolist())
            cand = np.asarray(cand)
            vals = np.polynomial.polynomial.polyval(cand, a)
            cand = cand * h
            j, J = int(np.argmin(vals)), int(np.argmax(vals))
            if vals[j] < low[i]:
                low[i], t_low[i] = vals[j], b[k] + cand[j]
            if vals[J] > high[i]:
                high[i], t_high[i] = vals[J], b[k] + cand[J]
    return low, t_low, high, t_high


def within_limits_between(robot, traj, what) -> None:
    """Refuse a joint-space motion whose points are within the joint limits but whose curve between them is
    not (a spline through via points overshoots; a single rest-to-rest segment never leaves the box of its
    ends): a PathError (exit 1) at the joint that leaves its limits first, its peak value and when, the
    values as :class:`~kinedyn.trajectory.cartesian.errors.JointValue` so that a caller says them in degrees."""
    from ..trajectory import PathError
    from ..trajectory.cartesian.errors import JointValue

    lim = np.asarray(robot.joint_limits, dtype=float)
    if np.all(np.isinf(lim)) or not hasattr(traj, "pieces"):
        return
    slack = 1e-12 * np.maximum(1.0, np.where(np.isfinite(lim), np.abs(lim), 0.0))
    low, t_low, high, t_high = joint_extremes(traj)
    bad = [(float(t_low[i]), i, float(low[i])) for i in range(robot.dof) if low[i] < lim[i, 0] - slack[i, 0]]
    bad += [(float(t_high[i]), i, float(high[i])) for i in range(robot.dof) if high[i] > lim[i, 1] + slack[i, 1]]
    if not bad:
        return
    t, i, v = min(bad)
    rev = bool(robot.revolute[i])
    raise PathError(f"the {what} through the points leaves joint {i + 1}'s limits {{0}}, though every point is "
                    f"within them: q{i + 1} = {{1}} at t = {t:.4g} s (move the via points away from the limit, or "
                    "time the segments otherwise)", t, None, "leaves the joint limits",
                    (JointValue((float(lim[i, 0]), float(lim[i, 1])), rev), JointValue(v, rev)))


def check_near(robot, near, branch, given_start, given_end):
    """``near`` checked: ``(reference (n,) or None, nearest)``; a PlanError for one that does not fit."""
    if near is None or near is False:
        return None, False
    if branch is not None:
        raise PlanError("give branch (a labelled solution at every hand point) or near (each point's solution by "
                        "nearness), not both")
    if given_start and given_end:
        raise PlanError("near chooses the hand points' solutions; start_q and end_q are joint values: leave near out")
    if near is True:
        return None, True
    if given_start or given_end:
        raise PlanError("near: the hand point next to joint values given as such is solved nearest them; give "
                        "near = True (or leave it out), not joint values")
    return check_joints(robot, near, "near"), True


def pose_branch_labels(robot) -> tuple | None:
    """The IK labels of a tool pose on ``robot``: a 6-axis arm's eight closed-form pose labels, a 4- or
    5-axis pitch arm's (or a 3-joint arm's) four, or None where its pose IK is numeric (``solution k``)."""
    from ..kinematics.inverse_analytic import BRANCHES
    from ..kinematics.inverse_pose import POSE_BRANCHES

    g = robot.ik_geometry
    if g.pose is not None:
        return POSE_BRANCHES
    if g.lowdof is not None or (robot.dof == 3 and g.position is not None):
        return BRANCHES
    return None


def check_pose_branch(robot, branch, name="branch"):
    """The canonical label of ``branch`` for a motion between tool poses: one of
    :func:`pose_branch_labels`, or the start's numeric solution's number (``solution k``) where the
    pose IK is numeric; None passes. A PlanError names ``name``."""
    from ..kinematics.inverse_analytic import canonical_branch

    if branch is None:
        return None
    labels = pose_branch_labels(robot)
    if labels is None:
        if numbered_label(branch) is not None:
            return numbered_label(branch)
        raise PlanError(f"{name} picks a closed-form IK branch; {robot.name}'s IK for a tool pose is numeric: leave "
                        f"{name} out (the start takes the solution nearest the rest pose, the end the one nearest "
                        "the start), or name the start's numeric solution, 'solution k' (as kinedyn ik numbers them)")
    canonical = canonical_branch(branch)
    if canonical not in labels:
        raise PlanError(f"{name} must be one of {', '.join(labels)} (this arm's labels of a tool pose), got {branch!r}")
    return canonical


def _position(p):
    """The hand position (3 floats) of a position (3,) or a tool pose (4, 4)."""
    a = np.asarray(p, dtype=float)
    return tuple(float(x) for x in (a[:3, 3] if a.shape == (4, 4) else a))


def _orientation(p):
    """The tool's orientation (3, 3) of a tool pose (4, 4), None for a position."""
    a = np.asarray(p, dtype=float)
    return a[:3, :3].copy() if a.shape == (4, 4) else None


def _segment(q0, qf, profile, duration, vmax, amax):
    from ..trajectory import cubic, quintic, scale_to_limits, trapezoidal

    limited = vmax is not None or amax is not None
    if profile == "trapezoidal":
        if duration is None and vmax is not None and amax is not None:
            return trapezoidal(q0, qf, vmax=vmax, amax=amax)
        return trapezoidal(q0, qf, 1.0 if duration is None else duration, vmax=vmax, amax=amax)
    if duration is not None and limited:
        raise PlanError("duration fixes the time and vmax/amax choose it from the limits: give one or the other "
                        "(a trapezoidal profile takes both: its blends then respect the limits)")
    traj = (cubic if profile == "cubic" else quintic)(q0, qf, 1.0 if duration is None else duration)
    if limited and np.any(qf != q0):
        traj = scale_to_limits(traj, vmax=vmax, amax=amax)
    return traj


def _through(pts, profile, duration, durations, vmax, amax):
    from ..trajectory import quintic_blend, scale_to_limits, spline

    if profile == "trapezoidal":
        raise PlanError("a trapezoidal profile is a single segment; through via points use cubic (a spline) "
                        "or quintic (a quintic blend)")
    segments = pts.shape[0] - 1
    if durations is not None:
        if duration is not None:
            raise PlanError("give duration (split evenly) or durations (one per segment), not both")
        d = np.asarray(durations, dtype=float).reshape(-1)
        if d.size != segments:
            raise PlanError(f"durations needs {segments} values (one per segment), got {d.size}")
        if not np.all(np.isfinite(d) & (d > 0)):
            raise PlanError(f"durations must all be > 0 s, got {d.tolist()}")
        if not (np.all(d >= MIN_DURATION) and d.sum() <= MAX_DURATION):  # else the spline's solve overflows
            raise PlanError(f"durations must each be at least {MIN_DURATION:g} s and together at most "
                            f"{MAX_DURATION:g} s, got {shown(d)}")
    else:
        d = np.full(segments, (1.0 if duration is None else duration) / segments)
    if (vmax is not None or amax is not None) and (duration is not None or durations is not None):
        raise PlanError("duration/durations fix the time and vmax/amax choose it from the limits: give one or "
                        "the other")
    traj = spline(pts, durations=d, bc="clamped") if profile == "cubic" else quintic_blend(pts, durations=d)
    if vmax is not None or amax is not None:
        traj = scale_to_limits(traj, vmax=vmax, amax=amax)
    return traj
