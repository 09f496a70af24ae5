"""Cartesian motions: :func:`plan_line` and :func:`plan_circle`, the hand on a straight line or a circle
on one IK branch all along (a 3-joint arm's tool point, a 6-joint arm's tool pose, a 4-joint pitch
arm's tool point and pitch), timed by a duration, the hand's limits or the joints'."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..trajectory.cartesian.errors import JointValue
from .branch import GIVEN_REASON, REST_REASON, choose_branch, rest_pose
from .checks import motion_warnings
from .motion import PROFILES, Plan, PlanError, Waypoint
from .points import (
    alias_list,
    check_branch,
    check_duration,
    check_joints,
    check_limits,
    check_within_limits,
    solve_position,
)

#: How a numerically continued path's joints are chosen (``Plan.branch_reason``): non-redundant arms ...
NUMERIC_REASON = ("the start's solution nearest the rest pose, q = 0 within the joint limits, continued along the "
                  "path by the numeric IK (each instant solved from the one before)")
#: ... and redundant ones (7 joints or more), whose solutions at each instant form a family.
NUMERIC_REASON_REDUNDANT = ("the start's solution nearest the rest pose, q = 0 within the joint limits, continued "
                            "along the path with the least joint velocity (q' = J+ [p'; w]: of the family of "
                            "solutions at each instant the one nearest the instant before)")


def plan_line(robot, start, end, *, start_q=None, duration=None, profile="cubic", branch=None, vmax=None,
              amax=None, hand_speed=None, hand_acc=None, pitch=None, name="") -> Plan:
    """The hand on a straight line from ``start`` to ``end`` (m), on one IK branch all along.

    A 3-joint arm: ``start``, ``end`` are positions (3,). A 6-joint arm with a closed-form pose IK:
    ``start`` is a tool pose (4, 4) and ``end`` a pose (the orientation turned from the start's to
    the end's by the slerp, on the same time law as the position) or a position (the start's
    orientation held); see :func:`~kinedyn.trajectory.cartesian_line`. A 4-joint pitch arm (a waist
    and three parallel pitch axes): positions, and ``pitch`` (rad), one angle held along the line or
    the start's and the end's (interpolated the shorter way, on the hand's time law); without it the
    start's pitch as ``kinedyn.ik`` solves the point (:func:`start_pitch`: the IK table's row of the
    branch, at the default -90 deg where it can point down there), held.

    ``duration`` (s, default 1), or ``hand_speed`` (m/s) / ``hand_acc`` (m/s^2), which time the
    motion so that its peak hand speed / acceleration is that limit. ``vmax`` / ``amax`` (joint
    limits) slow it further where they bind (the slower of joint and hand limits decides); with a
    fixed ``duration`` they are an error. ``branch`` default: :mod:`kinedyn.planning.branch` for a
    3-joint arm; for a 6-joint arm the first of its pose labels (``front-up-noflip``, ...) that
    follows the whole line within the joint limits; for a pitch arm the branch of the start's
    solution nearest the rest pose (q = 0 within the joint limits), as the joint-space planner takes.
    An arm whose lines are followed by numeric continuation (5 joints or more without a closed-form
    pose IK, such as the Panda) starts from the start's solution nearest the rest pose.

    ``start_q`` (n,), rad or m: the configuration the line starts at, within the joint limits, instead
    of that choice (not with ``branch``). ``start`` may then be None: the tool pose at ``start_q`` (its
    tool point on an arm that places only that). A ``start`` given too must be where ``start_q``
    puts the tool (to 1e-6 m and 1e-6 rad; a position alone on an arm that holds the tool pose takes
    ``start_q``'s orientation). A numerically continued line starts at ``start_q`` itself
    and is continued from it (``Plan.branch`` "numeric"); a line on closed-form branches keeps the branch
    of ``start_q`` (its angles are the IK's: ``start_q`` up to whole turns).

    Raises PlanError for bad arguments, PathError where the line cannot be followed.
    """
    if start_q is not None:
        start, how = _start_at(robot, start, start_q, branch, pitch)
    a, b = point_or_pose(start, "start"), point_or_pose(end, "end")
    length = float(np.linalg.norm(np.subtract(_position(b), _position(a))))
    plan = _cartesian(robot, "line", a, (a, b), length, None, duration, profile, branch, vmax, amax, hand_speed,
                      hand_acc, name, pitch, start_q=None if start_q is None else np.asarray(start_q, dtype=float))
    if start_q is None:
        return plan
    return _started_at(robot, plan, np.asarray(start_q, dtype=float), how)


#: ``Plan.branch_reason`` of a line given its start configuration: numerically continued (a redundant arm with
#: the least joint velocity), or on a closed-form branch.
START_Q_REASON = {"numeric": "the given start configuration (start_q), continued along the path by the numeric IK "
                             "(each instant solved from the one before)",
                  "redundant": "the given start configuration (start_q), continued along the path with the least "
                               "joint velocity (q' = J+ [p'; w])",
                  "branch": "the branch of the given start configuration (start_q)"}


def _start_at(robot, start, start_q, branch, pitch):
    """``start_q`` checked, and the line's start it gives: ``start`` itself (checked to be where ``start_q``
    puts the tool) or, when None, the tool pose (4, 4) at ``start_q`` on an arm that holds the tool's
    orientation, its tool point (3,) on another. Returns ``(start, reason key)``."""
    from ..kinematics import fk

    q = check_joints(robot, start_q, "start_q")
    if branch is not None:
        raise PlanError("give branch or start_q (whose branch the line keeps), not both")
    check_within_limits(robot, q, "start_q")
    F = fk(robot, q)
    pose = orientation_arm(robot)
    how = ("redundant" if robot.dof > 6 else "numeric") if numeric_path_arm(robot) else "branch"
    if start is None:
        return (F if pose else F[:3, 3]), how
    a = point_or_pose(start, "start")
    given = np.asarray(a, dtype=float)
    miss = float(np.linalg.norm(_position(given) - F[:3, 3]))
    turn = 0.0
    if given.shape == (4, 4):  # the angle of R_start^T R(start_q), by atan2 for accuracy near 0
        E = given[:3, :3].T @ F[:3, :3]
        skew = np.array([E[2, 1] - E[1, 2], E[0, 2] - E[2, 0], E[1, 0] - E[0, 1]])
        turn = float(np.arctan2(0.5 * np.linalg.norm(skew), 0.5 * (np.trace(E) - 1)))
    if miss > 1e-6 or turn > 1e-6:
        at = ", ".join(f"{x:.6g}" for x in F[:3, 3])
        turned = " and turned {0} from its orientation" if given.shape == (4, 4) else ""
        raise PlanError(f"start_q puts the tool at ({at}) m, {miss:.3g} m from start{turned}: leave start "
                        "out (the line then starts where start_q puts the tool) or give that pose",
                        (JointValue(turn, True, digits=3),) if turned else ())
    if pose and given.shape == (3,):  # a position: the orientation is start_q's
        return _pose(F[:3, :3], given), how
    return a, how


def _started_at(robot, plan, q, how):
    """``plan`` (a line given ``start_q``) checked to start at ``q`` (whole turns aside on closed-form
    branches) and its reason set; a PlanError where it does not (a start_q that is not a solution of
    the start, as with a pitch that does not go with it)."""
    q0 = np.asarray(plan.waypoints[0].q, dtype=float)
    d = q0 - q
    if how == "branch":
        d = np.where(robot.revolute, np.remainder(d + math.pi, 2 * math.pi) - math.pi, d)
    if np.max(np.abs(d)) > 1e-6:
        i = int(np.argmax(np.abs(d)))
        raise PlanError(f"start_q is not a solution at the line's start: the one the path takes nearest it has "
                        f"q{i + 1} = {q0[i]:.6g}, not {q[i]:.6g}")
    reason = START_Q_REASON[how]
    ends = tuple(dataclasses.replace(w, how=reason) for w in plan.waypoints)
    return dataclasses.replace(plan, branch_reason=reason, waypoints=ends)


def plan_circle(robot, center, radius, normal=(0.0, 0.0, 1.0), *, start_angle=0.0, sweep=2 * math.pi,
                duration=None, profile="cubic", branch=None, vmax=None, amax=None, hand_speed=None,
                hand_acc=None, orientation=None, end_orientation=None, pitch=None, name="") -> Plan:
    """The hand on a circle (or an arc of ``sweep`` rad from ``start_angle``) about ``center`` (3,) (m,
    world frame) of ``radius`` (m) in the plane of ``normal`` (3,) (a positive sweep turns about it);
    timing and branch as :func:`plan_line`. A 6-joint arm takes the tool ``orientation`` (3, 3) at the start (required),
    held along the arc, or turned to ``end_orientation`` by the slerp; a 4-joint pitch arm the tool's
    ``pitch`` (rad: one angle held, or the start's and the end's)."""
    from ..trajectory.cartesian import plane_basis

    c = _point(center, "center")
    if isinstance(radius, bool) or not (math.isfinite(radius) and radius > 0):
        raise PlanError(f"radius must be > 0 m, got {radius}")
    for key, v in (("start_angle", start_angle), ("sweep", sweep)):  # before cos(start_angle) below
        if isinstance(v, bool) or not (math.isfinite(v) and abs(v) <= 1e6):
            raise PlanError(f"{key} must be finite and within +-1e6 rad, got {v}")
    _, e1, e2 = plane_basis(normal)
    p0 = np.asarray(c) + radius * (math.cos(start_angle) * e1 + math.sin(start_angle) * e2)
    R0 = None if orientation is None else _rotation(orientation, "orientation")
    R1 = None if end_orientation is None else _rotation(end_orientation, "end_orientation")
    if R1 is not None and R0 is None:
        raise PlanError("end_orientation goes with orientation (the start's)")
    args = (c, float(radius), tuple(float(x) for x in normal), float(start_angle), float(sweep), R0, R1)
    start = tuple(p0) if R0 is None else _pose(R0, p0)
    return _cartesian(robot, "circle", start, args, abs(radius * sweep), float(radius), duration, profile,
                      branch, vmax, amax, hand_speed, hand_acc, name, pitch)


def _rotation(R, name):
    """The rotation matrix ``R`` checked as the Cartesian paths check it, refused as a PlanError."""
    from ..trajectory.cartesian.task import rotation_array

    return rotation_array(R, name, error=PlanError)


def _pose(R, p):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def point_or_pose(p, name):
    """A position (3,) as a tuple, or a pose (4, 4) as an array (checked)."""
    a = np.asarray(p, dtype=float)
    if a.shape == (4, 4):
        if not np.all(np.isfinite(a)) or np.any(a[3] != (0.0, 0.0, 0.0, 1.0)):
            raise PlanError(f"{name} must be a pose (4, 4) with finite entries and last row 0 0 0 1")
        _rotation(a[:3, :3], f"{name}'s rotation")
        return a
    return _point(p, name)


def _position(x):
    a = np.asarray(x, dtype=float)
    return a[:3, 3] if a.shape == (4, 4) else a


def _pitch_path_arm(robot) -> bool:
    """Whether ``robot``'s Cartesian paths hold the tool point and pitch (a 4-joint arm with a waist
    and three parallel pitch axes; :func:`kinedyn.trajectory.cartesian.build.pitch_arm`)."""
    from ..trajectory.cartesian.build import pitch_arm

    return pitch_arm(robot)


def pose_arm(robot) -> bool:
    """Whether ``robot``'s Cartesian paths hold the tool pose on a closed-form branch (a 6-joint arm
    with a closed-form pose IK, its pose labels ``front-up-noflip`` ...)."""
    return robot.dof == 6 and robot.ik_geometry.pose is not None


def numeric_path_arm(robot) -> bool:
    """Whether ``robot``'s Cartesian paths hold the tool pose by numeric continuation, without branch
    labels (5 joints or more, not a 6-joint arm with a closed-form pose IK: a 5-axis arm, a general
    6R arm, the 7-joint Panda; :mod:`kinedyn.trajectory.cartesian.numeric`)."""
    from ..trajectory.cartesian.numeric import numeric_arm

    return numeric_arm(robot)


def orientation_arm(robot) -> bool:
    """Whether ``robot``'s Cartesian paths take the tool's orientation (``rpy``, ``orientation``)."""
    return pose_arm(robot) or numeric_path_arm(robot)


def _pitch_pair(pitch):
    """``pitch`` (rad): one angle (held) or two (the start's and the end's), checked, as a pair."""
    a = np.asarray(pitch, dtype=float).reshape(-1) if not isinstance(pitch, str) else np.array([np.nan])
    if a.size not in (1, 2) or not np.all(np.isfinite(a)) or np.any(np.abs(a) > 2 * math.pi):
        raise PlanError(f"pitch must be one angle within +-2 pi rad (held along the path) or two (the start's and "
                        f"the end's), got {np.asarray(pitch).tolist()}")
    return float(a[0]), float(a[-1])


def start_pitch(robot, p0, branch=None, start_q=None):
    """A pitch arm's path given no pitch: ``((pitch, pitch), label, how)``, the tool pitch (rad) the path holds,
    that of the start as ``kinedyn.ik`` solves a point alone (the IK table's row of ``branch``, else its row
    nearest the rest pose: the default pitch, -90 deg, where that branch can point down there), or of
    ``start_q`` (n,) when given; ``label`` the row's (None from ``start_q``, or where no row reaches the
    start: the path's own check then says why, at the default pitch)."""
    from ..kinematics.inverse_lowdof import DEFAULT_PITCH, tool_pitch
    from .branch import nearest_slot

    if start_q is not None:
        phi = float(tool_pitch(robot, np.asarray(start_q, dtype=float)))
        return (phi, phi), None, "the tool pitch of start_q, held"
    sol = solve_position(robot, p0)   # no q0: the closed form at the default pitch, four labelled rows
    valid = np.asarray(sol.valid, dtype=bool)
    if not valid.any():
        return (DEFAULT_PITCH, DEFAULT_PITCH), None, ""
    if branch is not None and branch in sol.branches and valid[sol.branches.index(branch)]:
        q, label = sol.branch(branch)[0], branch
    else:
        q, k = nearest_slot(robot, sol, rest_pose(robot))
        label = None if branch is not None else str(sol.branches[k])
    phi = float(tool_pitch(robot, np.asarray(q, dtype=float)))
    down = abs(math.remainder(phi - DEFAULT_PITCH, math.tau)) <= 1e-9
    how = ("held at the start's tool pitch as kinedyn ik solves the point: the default, -90 deg (tool down)" if down
           else f"held at the start's tool pitch as kinedyn ik solves the point: {math.degrees(phi):.4g} deg, the "
                "nearest the default -90 deg (tool down) that this branch can take there")
    return (phi, phi), label, how


def cartesian_branch(robot, branch, name="branch"):
    """The checked branch label of a Cartesian path: :func:`check_branch`'s on an arm that places its
    tool point; on a 6-joint arm that holds the tool pose, one of the pose labels (``front-up-noflip``
    ...; a textbook alias such as ``elbow-up-flip`` becomes its label). None passes."""
    from ..kinematics.inverse_analytic import BRANCHES, canonical_branch
    from ..kinematics.inverse_pose import POSE_BRANCHES

    if branch is not None and _pitch_path_arm(robot):  # the pitch closed form's labels, as a 3-joint arm's
        if canonical_branch(branch) not in BRANCHES:
            raise PlanError(f"{name} must be one of {', '.join(BRANCHES)} (or a textbook alias: {alias_list()}), "
                            f"got {branch!r}")
        return canonical_branch(branch)
    if branch is not None and numeric_path_arm(robot):
        raise PlanError(f"{name} picks a closed-form IK branch; {robot.name}'s lines and circles are followed by "
                        "numeric continuation from the start's solution nearest the rest pose, without branch "
                        f"labels: leave {name} out")
    if branch is None or not pose_arm(robot):
        return check_branch(robot, branch, name)

    canonical = canonical_branch(branch)
    if canonical not in POSE_BRANCHES:
        raise PlanError(f"{name} must be one of {', '.join(POSE_BRANCHES)} (this 6-joint arm's pose labels), "
                        f"got {branch!r}")
    return canonical


def _point(p, name):
    a = np.asarray(p, dtype=float)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise PlanError(f"{name} must be 3 finite numbers (a position, m), got {np.asarray(p).tolist()}")
    return tuple(float(x) for x in a)


def _cartesian(robot, kind, p0, geometry, length, radius, duration, profile, branch, vmax, amax, hand_speed,
               hand_acc, name, pitch=None, start_q=None):
    from ..trajectory import cartesian_arc, cartesian_line, hand_limited_duration, limit_factor
    from ..trajectory._base import limited_duration

    if profile not in PROFILES:
        raise PlanError(f"profile must be one of {', '.join(PROFILES)}, got {profile!r}")
    branch = cartesian_branch(robot, branch)
    duration = check_duration(duration)
    vmax, amax = check_limits(vmax, amax)
    for key, v in (("hand_speed", hand_speed), ("hand_acc", hand_acc)):
        if v is not None:
            if isinstance(v, bool) or not (math.isfinite(v) and v > 0):
                raise PlanError(f"{key} must be > 0, got {v}")
            if duration is not None:
                raise PlanError(f"give duration or {key} (which times the motion from the limit), not both")
    hand = hand_speed is not None or hand_acc is not None
    if (vmax is not None or amax is not None) and duration is not None:
        raise PlanError("duration fixes the time and vmax/amax choose it from the limits: give one or the other")
    T = 1.0 if duration is None else duration
    if hand:  # timed from the hand's limits before any IK, so that every reported time is the motion's own
        if length == 0:
            raise PlanError("the hand does not move along this path: hand_speed/hand_acc cannot time it")
        with np.errstate(all="ignore"):
            T = hand_limited_duration(length, profile, hand_speed, hand_acc, radius)
        T = limited_duration(T, (("hand_speed", hand_speed), ("hand_acc", hand_acc)))
    how = GIVEN_REASON
    pitches = None if pitch is None else _pitch_pair(pitch)
    if pitches is None and _pitch_path_arm(robot) and np.shape(p0) == (3,):
        # no pitch: the start's as kinedyn ik solves the point (the IK table's row), held along the path
        pitches, label, how_pitch = start_pitch(robot, p0, branch, start_q)
        if branch is None and start_q is None and label is not None:
            branch, how = label, f"{REST_REASON}; {how_pitch}"
        elif start_q is None:
            how = f"{how}; {how_pitch}"
    if start_q is not None:  # the path's start solution is the one nearest it (plan_line checks it is it)
        branch = start_q
    elif branch is None and pitches is not None and _pitch_path_arm(robot):
        # the start's solution nearest the rest pose, as plan() takes for a pitch arm's first point
        sol = solve_position(robot, p0, pitch=pitches[0])
        if np.asarray(sol.valid).any():  # else the path check says why the start cannot be reached
            q, _ = sol.nearest(rest_pose(robot))
            k = int(np.argmin(np.abs(np.asarray(sol.q) - np.asarray(q)).max(-1)))
            branch, how = str(sol.branches[k]), REST_REASON
    elif branch is None and numeric_path_arm(robot):  # the start's solution nearest it, continued along the path
        branch, how = rest_pose(robot), NUMERIC_REASON_REDUNDANT if robot.dof > 6 else NUMERIC_REASON
    elif branch is None and robot.dof == 3 and np.shape(p0) == (3,):
        sol = solve_position(robot, p0)
        if np.asarray(sol.valid).any():  # else the path check says why the start cannot be reached
            branch, how = choose_branch(sol)
    if kind == "line":
        traj = cartesian_line(robot, *geometry, T, profile=profile, branch=branch, pitch=pitches)
    else:
        c, r, nrm, a0, sweep, R0, R1 = geometry
        traj = cartesian_arc(robot, c, r, nrm, T, start_angle=a0, sweep=sweep, profile=profile, branch=branch,
                             orientation=R0, end_orientation=R1, pitch=pitches)
    if vmax is not None or amax is not None:
        k = limit_factor(traj, vmax=vmax, amax=amax)
        if k > 1.0 or not hand:  # with hand limits too, the slower of the two decides
            with np.errstate(all="ignore"):
                limited_duration(k * traj.duration, (("vmax", vmax), ("amax", amax)))
            traj = traj.scaled(k)
    if branch is None:
        how = "the first branch, in label order, that follows the whole path"
    ends = []
    for t in (0.0, traj.duration):
        p, _, _ = traj.sample_path(t)
        ends.append(Waypoint(q=np.asarray(traj(t), dtype=float), position=tuple(float(x) for x in p),
                             branch=traj.branch, how=how))
    out = Plan(kind=kind, profile=profile, trajectory=traj, branch=traj.branch, branch_reason=how,
               waypoints=tuple(ends), warnings=tuple(" ".join(str(w).split()) for w in traj.warnings), name=name)
    checks = motion_warnings(robot, out, kinds=("elbow-over-head",))  # the hand's path is the one asked for
    if checks:
        out = dataclasses.replace(out, checks=checks, warnings=out.warnings + tuple(str(c) for c in checks))
    return out
