"""Planning one motion: IK at the hand points on one branch, whole-turn unwrapping, joint limits,
then a time profile; the answer is a frozen :class:`Plan`.

Three entry points, one per kind of motion:

- :func:`plan`: a joint-space motion between hand positions (IK at both ends) or joint values,
  optionally through via points (a C2 cubic spline or a quintic blend);
- :func:`plan_line`: the hand on a straight line;
- :func:`plan_circle`: the hand on a circle or an arc.

Which IK branch a hand point takes when none is named is decided in :mod:`kinedyn.planning.branch`
(one policy for all three and for every study motion).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .._checks import MODEL_BOUND, shown
from ..errors import InputError
from ..trajectory._base import MAX_DURATION, MIN_DURATION
from ..trajectory.cartesian import PathError
from .branch import (
    FAMILY,
    GIVEN_REASON,
    INHERITED_REASON,
    REST_REASON,
    branch_labels,
    choose_branch,
    is_family,
    nearest_on_pitch_arm,
    nearest_slot,
    pitch_arm,
    pitch_problem,
    rest_pose,
)
from .checks import motion_warnings

PROFILES = ("cubic", "quintic", "trapezoidal")
#: The largest joint value a motion starts, passes or ends at (rad, m), the model's bound on lengths:
#: a motion's polynomials (up to (q1 - q0) / T^5 at the shortest duration) stay inside the float range.
JOINT_BOUND = MODEL_BOUND
KINDS = ("joint", "via", "line", "circle")


class PlanError(InputError):
    """Arguments the planner cannot use (a profile it does not know, a branch the arm does not have,
    a duration together with the limits that choose it, ...): bad input, exit 2 on the command line.

    A motion that is well posed but cannot be carried out (a point out of reach, a path that leaves
    the workspace) is a :class:`~kinedyn.trajectory.PathError` instead (exit 1).
    """


@dataclass(frozen=True, eq=False)
class Waypoint:
    """One point a motion passes, as the planner found it.

    Attributes
    ----------
    q : ndarray, shape (n,)
        The joint values the motion passes (rad, m): the IK solution moved by whole turns where that
        is the short way from the point before (within the joint limits).
    position : tuple of 3 floats or None
        The hand position (m) it was solved for; None for joint values given as such.
    branch : str or None
        The IK label of the chosen solution (``front-down``, ``solution 3``, ...); None for given
        joint values.
    how : str
        Why that solution: ``"as given"``, the default rule, ``"the solution nearest the start"``, ...
    solutions : IKSolutions or None
        Every IK solution at ``position`` (those outside the joint limits not valid).
    family : bool
        The target's solutions form a family (a continuum: the arm has more joints than the target
        fixes), of which ``q`` is the one nearest the reference ``how`` names
        (:mod:`kinedyn.planning.branch`).
    pitch : float or None
        The tool's pitch at the point, rad: the one asked for, or, for a position alone on a pitch
        arm, that of the solution taken; None elsewhere.
    """

    q: np.ndarray
    position: tuple | None = None
    branch: str | None = None
    how: str = ""
    solutions: object = None
    family: bool = False
    pitch: float | None = None

    def __repr__(self) -> str:
        where = f"hand {self.position}, " if self.position is not None else ""
        label = f", branch {self.branch} ({self.how})" if self.branch else ""
        if self.family:
            label = f", {self.how}"
        return f"Waypoint({where}q = {np.round(self.q, 6).tolist()}{label})"

    def _cells(self, name: str) -> list:
        """One row of the plan's HTML table: name, hand, branch, how, q."""
        hand = "-" if self.position is None else ", ".join(f"{float(x):.4g}" for x in self.position)
        return [name, hand, self.branch or "-", self.how or "-",
                ", ".join(f"{round(float(x), 12) + 0.0:.4g}" for x in self.q)]

    def _repr_html_(self) -> str:
        from .._text import html_table

        return html_table(["point", "hand (m)", "branch", "how", "q (rad, m)"], [self._cells("")],
                          caption="Waypoint")


@dataclass(frozen=True, eq=False)
class Plan:
    """A planned motion: what was chosen, and the trajectory that carries it out.

    Attributes
    ----------
    kind : str
        ``"joint"`` (one segment), ``"via"`` (through via points), ``"line"`` or ``"circle"``.
    profile : str
        ``"cubic"``, ``"quintic"`` or ``"trapezoidal"``; through via points ``"cubic"`` is a C2
        cubic spline and ``"quintic"`` a quintic blend. For a line or circle: its time scaling.
    trajectory : Trajectory
        ``.sample(t) -> (q, qd, qdd)``, ``.duration`` (s), ``.peaks(order)``.
    branch : str or None
        The IK branch of the motion's hand points (None when every point was given in joints).
    branch_reason : str
        Why that branch (``"as given"``, the default rule and its reason, or how a numerically solved
        arm's solutions were picked).
    waypoints : tuple of Waypoint
        Start, via points in order, end.
    warnings : tuple of str
        One line each: near-singular passages of a Cartesian path; for a joint-space motion the
        :attr:`checks` (the hand's detour, the elbow over the head).
    name : str
        The motion's name (a study's ``name``), else "".
    checks : tuple of MotionWarning
        A joint-space motion's warnings as data (:func:`kinedyn.planning.motion_warnings`):
        kind, time, how far.
    """

    kind: str
    profile: str
    trajectory: object
    branch: str | None
    branch_reason: str
    waypoints: tuple
    warnings: tuple = ()
    name: str = ""
    checks: tuple = ()

    def __repr__(self) -> str:
        name = f"{self.name!r}: " if self.name else ""
        branch = f", branch {self.branch} ({self.branch_reason})" if self.branch else ""
        n = len(self.waypoints[0].q) if self.waypoints else 0
        return (f"Plan({name}{self.kind}, {self.profile}, {n} joint{'s' * (n != 1)}, {self.duration:.6g} s{branch}, "
                f"{len(self.waypoints)} waypoints, {len(self.warnings)} warnings)")

    def _repr_html_(self) -> str:
        """The summary line, a table of the waypoints (hand, branch, why, joint values), the warnings."""
        from .._text import html_table

        k = len(self.waypoints)
        names = ["start"] + [f"via {i}" for i in range(1, k - 1)] + ["end"] if k > 1 else ["start"] * k
        rows = [w._cells(nm) for w, nm in zip(self.waypoints, names, strict=True)]
        return html_table(["point", "hand (m)", "branch", "how", "q (rad, m)"], rows, caption=repr(self),
                          notes=[f"warning: {w}" for w in self.warnings])

    @property
    def duration(self) -> float:
        """The motion's duration, s."""
        return float(self.trajectory.duration)

    @property
    def start(self) -> Waypoint:
        return self.waypoints[0]

    @property
    def end(self) -> Waypoint:
        return self.waypoints[-1]

    @property
    def q0(self) -> np.ndarray:
        """Joint values at the start, shape (n,)."""
        return self.waypoints[0].q

    @property
    def qf(self) -> np.ndarray:
        """Joint values at the end, shape (n,)."""
        return self.waypoints[-1].q

    @property
    def points_q(self) -> np.ndarray:
        """Joint values of every waypoint, shape (len(waypoints), n)."""
        return np.array([w.q for w in self.waypoints])

    def sample(self, dt: float):
        """``(t, q, qd, qdd)`` on the grid of step ``dt`` (s) that ends exactly at the duration."""
        t = self.trajectory.time_grid(dt)
        return (t, *self.trajectory.sample(t))


# ------------------------------------------------------------------------------------- IK
def solve_position(robot, p, near=None, pitch=None):
    """Every IK solution for the hand position ``p`` (3,), m; those outside the joint limits are not
    valid (``IKSolutions.valid``; their angles first moved by whole turns into the limits where that
    is possible). ``near`` (n,) seeds a numeric solver (for a redundant target: the reference the
    answer is nearest); ``pitch`` (rad), on a pitch arm, the tool's pitch too (closed form, four
    labelled solutions)."""
    from ..kinematics import ik

    return ik(robot, np.asarray(p, dtype=float), q0=near, pitch=pitch)


def _fmt(p) -> str:
    return "(" + ", ".join(f"{float(x):g}" for x in p) + ")"


def _solve(robot, p, where, branch, near, how_near, how_branch=GIVEN_REASON, pitch=None):
    """One hand point: ``(q, label, how, solutions, family, pitch)``. ``branch`` None takes the default
    (:mod:`kinedyn.planning.branch`): on the waist-shoulder-elbow closed form its default branch,
    or the solution nearest ``near`` when given (next to given joints); on every other arm (numeric,
    a redundant target whose solutions form a family, a pitch arm given a pitch) the solution
    nearest ``near`` (the point before), or nearest the rest pose at the first point."""
    p = tuple(float(x) for x in p)
    three = robot.ik_geometry.position is not None
    ref = near if (near is not None or three) else rest_pose(robot)
    family, found = False, None
    if pitch is None and not three and pitch_arm(robot):  # a position alone: the family over the tool's pitch
        found = nearest_on_pitch_arm(robot, p, ref)
        if found is not None:
            found_pitch, sol = found
            family = True
        else:  # no pitch reaches it: the numeric solver says why (out of reach by how much, the limits)
            sol = solve_position(robot, p, ref)
    else:
        sol = solve_position(robot, p, ref, pitch)
    if not bool(np.all(sol.reachable)) or not np.asarray(sol.valid).any():
        why = sol.reason if sol.reason else "no solution within the joint limits"
        raise PathError(f"{where} {_fmt(p)} cannot be reached: {why}", position=p, reason="unreachable")
    family = family or is_family(sol)
    if branch is None and (not three or near is not None):
        q, k = nearest_slot(robot, sol, np.asarray(ref, dtype=float))
        what = "nearest the rest pose (q = 0 within the joint limits)" if near is None else how_near
        if family:
            how = f"{FAMILY} {what}"
            if pitch is None and pitch_arm(robot) and found is not None:
                how += f" (tool pitch {math.degrees(found_pitch):.4g} deg)"
        else:
            how = "the solution " + what
        return np.asarray(q, dtype=float), str(sol.branches[k]), how, sol, family, found_pitch if found else pitch
    if branch is not None:
        how = how_branch
    else:
        branch, how = choose_branch(sol)
    if branch not in sol.branches:
        raise PlanError(f"branch must be one of {', '.join(sol.branches)}, got {branch!r}")
    q, ok = sol.branch(branch)
    if not bool(ok):
        raise PathError(f"{where} {_fmt(p)} has no solution on branch {branch}"
                        + (f": {sol.reason}" if sol.reason else " within the joint limits"), position=p,
                        reason="branch")
    return np.asarray(q, dtype=float), branch, how, sol, family, pitch


def check_pitch(robot, pitch, count, name="pitch") -> list:
    """``pitch`` as one value (rad) or None per hand point: None (no pitch anywhere), one number
    (every hand point), or a sequence of ``count`` numbers or None (start, via points, end). Refuses
    (PlanError, naming ``name``) a count that does not fit, an angle that is not finite or beyond
    +-pi, and a pitch on an arm that cannot take one."""
    if pitch is None:
        return [None] * count
    if isinstance(pitch, (int, float, np.floating, np.integer)) and not isinstance(pitch, bool):
        values = [pitch] * count
    else:
        try:
            values = None if isinstance(pitch, (str, bytes, dict)) else list(pitch)
        except TypeError:
            values = None
        if values is None:
            raise PlanError(f"{name} must be an angle (rad) or one per hand point, got {pitch!r}")
        if len(values) != count:
            raise PlanError(f"{name} needs 1 value (every hand point) or {count} (one per hand point: start, via "
                            f"points, end), got {len(values)}")
    out = []
    for v in values:
        if v is None:
            out.append(None)
            continue
        if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)) or not math.isfinite(v):
            raise PlanError(f"{name} must be a finite angle (rad), got {v!r}")
        if abs(v) > math.pi:
            raise PlanError(f"{name} must be within +-pi rad (+-180 deg), got {float(v):g}")
        out.append(float(v))
    if any(v is not None for v in out):
        problem = pitch_problem(robot)
        if problem is not None:
            raise PlanError(f"{name}: {problem}")
    return out


def check_branch(robot, branch, name="branch", pitch=False) -> str | None:
    """The canonical label of ``branch`` (a textbook alias such as ``elbow-up`` becomes its label);
    refuse (PlanError, naming ``name``) a branch label ``robot`` does not have, or any label for an
    arm whose IK for a hand position is numeric (``pitch``: every hand point has a tool pitch, which
    a pitch arm solves in closed form, labelled). None passes (the default is taken)."""
    from ..kinematics.inverse_analytic import BRANCHES, canonical_branch

    if branch is None:
        return None
    labels = BRANCHES if pitch and pitch_arm(robot) else branch_labels(robot)
    if labels is None and pitch_arm(robot):
        raise PlanError(f"{name} picks a closed-form IK branch; {robot.name} solves a hand position in closed form "
                        "only with a tool pitch: give a pitch at every hand point, or leave "
                        f"{name} out (each point is then solved nearest the one before)")
    if labels is None:
        raise PlanError(f"{name} picks a closed-form IK branch; {robot.name}'s IK for a hand position is numeric "
                        f"(labels 'solution k' differ from point to point): leave {name} out, each point is then "
                        "solved nearest the one before")
    canonical = canonical_branch(branch)
    if canonical not in labels:
        raise PlanError(f"{name} must be one of {', '.join(labels)} (or a textbook alias: "
                        f"{_alias_list()}), got {branch!r}")
    return canonical


def _alias_list() -> str:
    from ..kinematics.inverse_analytic import BRANCH_ALIASES

    return ", ".join(f"{a} = {b}" for a, b in BRANCH_ALIASES.items())


def _joints(robot, q, name):
    q = np.asarray(q, dtype=float)
    if q.shape != (robot.dof,) or not np.all(np.isfinite(q)):
        raise PlanError(f"{name} needs {robot.dof} finite joint values for {robot.name!r}, got {shown(q)}")
    if np.any(np.abs(q) > JOINT_BOUND):
        raise PlanError(f"{name} must be within +-{JOINT_BOUND:g} (rad, m), got {shown(q)}")
    return q


def _limits(vmax, amax):
    out = []
    for name, v in (("vmax", vmax), ("amax", amax)):
        if v is not None:
            a = np.asarray(v, dtype=float)
            if a.size == 0 or not np.all(np.isfinite(a) & (a > 0)):
                raise PlanError(f"{name} must be > 0, got {a.tolist()}")
            v = float(a) if a.ndim == 0 else (float(a[0]) if a.size == 1 else a)
        out.append(v)
    return out


def _duration(duration, name="duration"):
    if duration is None:
        return None
    if isinstance(duration, bool) or not (math.isfinite(duration) and duration > 0):
        raise PlanError(f"{name} must be > 0 s, got {duration}")
    return float(duration)


# -------------------------------------------------------------------------- joint space
def plan(robot, start=None, end=None, *, via=(), start_q=None, end_q=None, via_q=(), profile="cubic",
         duration=None, durations=None, vmax=None, amax=None, branch=None, pitch=None, name="") -> Plan:
    """A joint-space motion from rest to rest, with IK at the hand points.

    Parameters
    ----------
    robot : Robot
    start, end : array_like, shape (3,), optional
        Hand positions, m (IK on one branch); or give ``start_q`` / ``end_q`` (n,) joint values
        instead (rad, m), each end either way.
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
        (front-down on the waist-shoulder-elbow family; for a redundant target, whose solutions form
        a family, the one nearest the rest pose at the first point and nearest the point before at
        every later one).
    pitch : float or sequence, optional
        The tool's pitch at the hand points, rad (the angle of its approach direction from the
        horizontal, -pi/2 pointing straight down; see ``kinedyn.ik``): one value for every hand
        point, or one per hand point (start, via points, end; None for a position alone). For an
        arm with a waist and three parallel pitch axes (4 joints, 5 with a wrist roll), solved in
        closed form; the solutions are labelled, and ``branch`` may name one.

    Returns
    -------
    Plan
        With ``checks`` / ``warnings``: a hand detour or an elbow over the head
        (:func:`kinedyn.planning.motion_warnings`).

    Raises
    ------
    PlanError
        Bad arguments (exit 2 on the command line).
    PathError
        A hand point out of reach or without a solution on the branch (exit 1).
    """
    from ..kinematics import nearest_turn

    if profile not in PROFILES:
        raise PlanError(f"profile must be one of {', '.join(PROFILES)}, got {profile!r}")
    for a, b, key in ((start, start_q, "start"), (end, end_q, "end")):
        if (a is None) == (b is None):
            raise PlanError(f"give {key} (a hand position) or {key}_q (joint values), one of them")
    via, via_q = tuple(via or ()), tuple(via_q or ())
    if via and via_q:
        raise PlanError("give via (hand positions) or via_q (joint values), not both")
    if via and (start is None or end is None):
        raise PlanError("via takes hand positions, between hand positions start and end; with joint ends use via_q")
    if via_q and (start_q is None or end_q is None):
        raise PlanError("via_q takes joint values, between start_q and end_q; with hand ends use via")
    count = (start is not None) + len(via) + (end is not None)
    pitches = check_pitch(robot, pitch, count)
    branch = check_branch(robot, branch, pitch=count > 0 and all(v is not None for v in pitches))
    duration = _duration(duration)
    vmax, amax = _limits(vmax, amax)
    three = robot.ik_geometry.position is not None   # the waist-shoulder-elbow closed form: its branch rule
    # the points, in order: None where a hand position is still to be solved
    hand = [start, *via, end] if start is not None else None
    if start_q is not None and end_q is not None:
        rows = [_joints(robot, start_q, "start_q"),
                *(_joints(robot, q, f"via point {i}") for i, q in enumerate(via_q, 1)),
                _joints(robot, end_q, "end_q")]
        points = [Waypoint(q=r, how=GIVEN_REASON) for r in rows]
        label, reason = None, ""
    elif hand is not None:  # every point a hand position, each next the short way from the last
        points, label, reason = [], branch, ""
        for i, p in enumerate(hand):
            where = "the start point" if i == 0 else "the end point" if i == len(hand) - 1 else f"via point {i}"
            how_near = "nearest the start" if i == 1 and not via else "nearest the point before"
            if three:  # one branch: the default (or the named one) at the first point, kept after it
                q, lab, how, sol, family, tilt = _solve(robot, p, where, label, None, how_near,
                                                  GIVEN_REASON if branch is not None else INHERITED_REASON)
            else:      # nearest the rest pose, then each nearest the point before (or the named branch)
                q, lab, how, sol, family, tilt = _solve(robot, p, where, branch, points[-1].q if points else None,
                                                  how_near, pitch=pitches[i])
            if not points:
                label, reason = lab, how
            else:
                q = nearest_turn(robot, q, points[-1].q)
            points.append(Waypoint(q=np.asarray(q, dtype=float), position=tuple(float(x) for x in p), branch=lab,
                                   how=how, solutions=sol, family=family, pitch=tilt))
    else:  # one end in joints, the other a hand position: nearest the given joints unless a branch is named
        given_start = start_q is not None
        q_given = _joints(robot, start_q if given_start else end_q, "start_q" if given_start else "end_q")
        p = end if given_start else start
        where = "the end point" if given_start else "the start point"
        q, lab, how, sol, family, tilt = _solve(robot, p, where, branch, None if branch is not None else q_given,
                                          "nearest " + ("start_q" if given_start else "end_q"), pitch=pitches[0])
        q = nearest_turn(robot, q, q_given)
        solved = Waypoint(q=np.asarray(q, dtype=float), position=tuple(float(x) for x in p), branch=lab, how=how,
                          solutions=sol, family=family, pitch=tilt)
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
    out = Plan(kind=kind, profile=profile, trajectory=traj, branch=label, branch_reason=reason,
               waypoints=tuple(points), name=name)
    checks = motion_warnings(robot, out)
    return dataclasses.replace(out, checks=checks, warnings=tuple(str(c) for c in checks)) if checks else out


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


# ----------------------------------------------------------------------- Cartesian paths
def plan_line(robot, start, end, *, duration=None, profile="cubic", branch=None, vmax=None, amax=None,
              hand_speed=None, hand_acc=None, pitch=None, name="") -> Plan:
    """The hand on a straight line from ``start`` to ``end`` (m), on one IK branch all along.

    A 3-joint arm: ``start``, ``end`` are positions (3,). A 6-joint arm with a closed-form pose IK:
    ``start`` is a tool pose (4, 4) and ``end`` a pose (the orientation turned from the start's to
    the end's by the slerp, on the same time law as the position) or a position (the start's
    orientation held); see :func:`~kinedyn.trajectory.cartesian_line`. A 4-joint pitch arm (a waist
    and three parallel pitch axes): positions, and ``pitch`` (rad), one angle held along the line or
    the start's and the end's (interpolated the shorter way, on the hand's time law).

    ``duration`` (s, default 1), or ``hand_speed`` (m/s) / ``hand_acc`` (m/s^2), which time the
    motion so that its peak hand speed / acceleration is that limit. ``vmax`` / ``amax`` (joint
    limits) slow it further where they bind (the slower of joint and hand limits decides); with a
    fixed ``duration`` they are an error. ``branch`` default: :mod:`kinedyn.planning.branch` for a
    3-joint arm; for a 6-joint arm the first of its pose labels (``front-up-noflip``, ...) that
    follows the whole line within the joint limits; for a pitch arm the branch of the start's
    solution nearest the rest pose (q = 0 within the joint limits), as the joint-space planner takes.

    Raises PlanError for bad arguments, PathError where the line cannot be followed.
    """
    a, b = _point_or_pose(start, "start"), _point_or_pose(end, "end")
    length = float(np.linalg.norm(np.subtract(_position(b), _position(a))))
    return _cartesian(robot, "line", a, (a, b), length, None, duration, profile, branch, vmax, amax,
                      hand_speed, hand_acc, name, pitch)


def plan_circle(robot, center, radius, normal=(0.0, 0.0, 1.0), *, start_angle=0.0, sweep=2 * math.pi,
                duration=None, profile="cubic", branch=None, vmax=None, amax=None, hand_speed=None,
                hand_acc=None, orientation=None, end_orientation=None, pitch=None, name="") -> Plan:
    """The hand on a circle (or an arc of ``sweep`` rad from ``start_angle``) about ``center`` (m) in
    the plane of ``normal`` (a positive sweep turns about it); timing and branch as
    :func:`plan_line`. A 6-joint arm takes the tool ``orientation`` (3, 3) at the start (required),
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


def _point_or_pose(p, name):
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
    """Whether ``robot``'s Cartesian paths hold the tool pose (a 6-joint arm with a closed-form pose
    IK) rather than the tool point only."""
    return robot.dof == 6 and robot.ik_geometry.pose is not None


def _pitch_pair(pitch):
    """``pitch`` (rad): one angle (held) or two (the start's and the end's), checked, as a pair."""
    a = np.asarray(pitch, dtype=float).reshape(-1) if not isinstance(pitch, str) else np.array([np.nan])
    if a.size not in (1, 2) or not np.all(np.isfinite(a)) or np.any(np.abs(a) > 2 * math.pi):
        raise PlanError(f"pitch must be one angle within +-2 pi rad (held along the path) or two (the start's and "
                        f"the end's), got {np.asarray(pitch).tolist()}")
    return float(a[0]), float(a[-1])


def cartesian_branch(robot, branch, name="branch"):
    """The checked branch label of a Cartesian path: :func:`check_branch`'s on an arm that places its
    tool point; on a 6-joint arm that holds the tool pose, one of the pose labels (``front-up-noflip``
    ...; a textbook alias such as ``elbow-up-flip`` becomes its label). None passes."""
    from ..kinematics.inverse_analytic import BRANCHES, canonical_branch
    from ..kinematics.inverse_pose import POSE_BRANCHES

    if branch is not None and _pitch_path_arm(robot):  # the pitch closed form's labels, as a 3-joint arm's
        if canonical_branch(branch) not in BRANCHES:
            raise PlanError(f"{name} must be one of {', '.join(BRANCHES)} (or a textbook alias: {_alias_list()}), "
                            f"got {branch!r}")
        return canonical_branch(branch)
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
               hand_acc, name, pitch=None):
    from ..trajectory import cartesian_arc, cartesian_line, hand_limited_duration, limit_factor
    from ..trajectory._base import limited_duration

    if profile not in PROFILES:
        raise PlanError(f"profile must be one of {', '.join(PROFILES)}, got {profile!r}")
    branch = cartesian_branch(robot, branch)
    duration = _duration(duration)
    vmax, amax = _limits(vmax, amax)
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
    if branch is None and pitches is not None and _pitch_path_arm(robot):
        # the start's solution nearest the rest pose, as plan() takes for a pitch arm's first point
        sol = solve_position(robot, p0, pitch=pitches[0])
        if np.asarray(sol.valid).any():  # else the path check says why the start cannot be reached
            q, _ = sol.nearest(rest_pose(robot))
            k = int(np.argmin(np.abs(np.asarray(sol.q) - np.asarray(q)).max(-1)))
            branch, how = str(sol.branches[k]), REST_REASON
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
    return Plan(kind=kind, profile=profile, trajectory=traj, branch=traj.branch, branch_reason=how,
                waypoints=tuple(ends), warnings=tuple(" ".join(str(w).split()) for w in traj.warnings), name=name)
