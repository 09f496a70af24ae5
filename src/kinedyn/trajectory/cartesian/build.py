"""The public constructors: a line, an arc, an arc through three points, each followed on the
requested (or the first feasible) IK branch and checked."""

from __future__ import annotations

import math

import numpy as np

from ...errors import InputError
from ...kinematics._input import joint_array, point_array
from .checks import _CHECK_SAMPLES, _check, _wrapdiff
from .errors import PathError
from .numeric import ContinuedPoseTask, follow, numeric_arm
from .paths import ArcPath, LinePath, circle_through, plane_basis
from .task import PitchTask, PoseTask, PositionTask, Slerp, rotation_array
from .timing import _profile, _state
from .trajectory import CartesianTrajectory


def pitch_arm(robot) -> bool:
    """Whether ``robot``'s Cartesian paths hold the tool point and pitch: a 4-joint arm with a waist
    and three parallel pitch axes and an approach direction (``robot.ik_geometry.lowdof``)."""
    g = getattr(robot.ik_geometry, "lowdof", None)
    return robot.dof == 4 and g is not None and g.approach is not None


def _pitch_pair(pitch):
    """``pitch`` (rad) as (start, end): one number (held) or two."""
    a = np.asarray(pitch, dtype=float).reshape(-1) if not isinstance(pitch, str) else np.array([np.nan])
    if a.size not in (1, 2) or not np.all(np.isfinite(a)) or np.any(np.abs(a) > 1e6):
        raise InputError(f"pitch must be one finite angle (rad, held) or two (the start's and the end's), "
                         f"got {pitch!r}")
    return float(a[0]), float(a[-1])


def _task(robot, start_R=None, end_R=None, what="start", pitch=None):
    """The task (:mod:`.task`) that holds ``robot``'s IK along a path: the tool point of a 3-joint
    arm, the tool pose of a 6-joint arm with a closed-form pose IK (orientation from ``start_R``
    to ``end_R``, held when ``end_R`` is None), the tool point and pitch of a 4-joint pitch arm
    (``pitch``: one angle held, or the start's and the end's), or the tool pose of any other arm of
    5 joints or more, by numeric continuation (:mod:`.numeric`). Any other arm, or an orientation
    the arm cannot take or must be given, is an InputError naming it."""
    if pitch is not None and not pitch_arm(robot):
        raise InputError(f"pitch is the tool's orientation of a 4-joint arm with a waist and three parallel pitch "
                         f"axes; this {robot.dof}-joint arm's paths "
                         + ("hold its tool point only" if robot.dof == 3 else "take poses") + ": drop pitch")
    if robot.dof == 3:
        if start_R is not None or end_R is not None:
            raise InputError("this 3-joint arm places its tool point only: give the path's points as "
                             "positions (3,), without an orientation")
        return PositionTask(robot)
    if robot.dof == 6 and robot.ik_geometry.pose is not None:
        if start_R is None:
            raise InputError(f"a Cartesian path of this 6-joint arm holds the tool's orientation too: give the "
                             f"{what} as a pose (4, 4) (or an orientation), not only a position")
        return PoseTask(robot, Slerp(start_R, start_R if end_R is None else end_R))
    if pitch_arm(robot):
        if start_R is not None or end_R is not None:
            raise InputError("a Cartesian path of this 4-joint pitch arm holds the tool point and its pitch: give "
                             "the points as positions (3,) and pitch= (one angle, or the start's and the end's)")
        if pitch is None:
            raise InputError("a Cartesian path of this 4-joint pitch arm holds the tool's pitch too: give pitch= "
                             "(rad: one angle, held, or the start's and the end's)")
        return PitchTask(robot, *_pitch_pair(pitch))
    if numeric_arm(robot):
        if start_R is None:
            raise InputError(f"a Cartesian path of this {robot.dof}-joint arm holds the tool's orientation too: give "
                             f"the {what} as a pose (4, 4) (or an orientation), not only a position")
        return ContinuedPoseTask(robot, Slerp(start_R, start_R if end_R is None else end_R))
    g = getattr(robot.ik_geometry, "lowdof", None)
    why = (f"a Cartesian path needs a 3-joint position arm, a 4-joint arm with a waist and three parallel pitch axes "
           f"(given the tool's pitch) or an arm of 5 joints or more (it holds the tool pose); this arm has "
           f"{robot.dof} joints")
    if robot.dof == 4 and g is not None:
        why += f" but no approach direction ({g.why_no_pitch})"
    raise InputError(f"Cartesian hand paths hold what the IK of the arm fixes, which {robot.name} cannot: {why}")


def _follow(robot, path, duration, profile, branch, kind, task=None, samples=_CHECK_SAMPLES):
    """Build and check a Cartesian trajectory (see module docstring)."""
    task = _task(robot) if task is None else task
    prof = _profile(profile, duration)
    T = prof.duration
    t = np.linspace(0.0, T, int(samples))
    st = _state(path, prof, t)
    if getattr(task, "numeric", False):  # no closed form: numeric continuation from the start
        return follow(robot, path, prof, task, branch, kind, t, st)
    sol0 = task.solve(_state(path, prof, t[:1]))
    labels = list(sol0.branches)
    if branch is None:
        candidates = labels
    elif isinstance(branch, str):
        from ...kinematics.inverse_analytic import canonical_branch

        branch = canonical_branch(branch)  # a textbook alias (elbow-up) becomes its label
        if branch not in labels:
            raise InputError(f"branch must be one of {labels}, got {branch!r}")
        candidates = [branch]
    else:
        q_ref = joint_array(robot, branch, "branch")
        qs, valid = np.asarray(sol0.q)[0], np.asarray(sol0.valid)[0]
        if not valid.any():
            candidates = labels[:1]
        else:
            dist = np.linalg.norm(_wrapdiff(robot, qs - q_ref), axis=-1)
            dist[~valid] = np.inf
            candidates = [labels[int(np.argmin(dist))]]
    errors = []
    for lab in candidates:
        try:
            return _check(robot, path, prof, task, lab, kind, t, st)
        except PathError as exc:
            errors.append(exc)
    if len(errors) == 1:
        raise errors[0]
    e0 = errors[0]
    if all(e.reason == e0.reason and e.time is not None and e0.time is not None and e.values == e0.values
           and abs(e.time - e0.time) <= 1e-9 * max(1.0, T) for e in errors):
        text = e0.renumbered(0).replace(f" on branch {candidates[0]} ", " ")
        raise PathError(text + " (on every IK branch)", e0.time, e0.position, e0.reason, e0.values)
    last = max(errors, key=lambda e: e.time if e.time is not None else -1.0)
    text, values = _grouped(candidates, errors)
    raise PathError("no IK branch can follow the whole path: " + text, last.time, last.position, last.reason, values)


def _grouped(labels, errors) -> tuple:
    """The branches' failures, those that fail the same way at the same time (to 1e-6 of the
    duration: the bisections end a few float steps apart) named together: ``front-up, back-up: the
    line leaves the workspace at ...; front-down: ...``, as a PathError template and its joint values."""
    groups: dict = {}
    values: list = []
    for lab, e in zip(labels, errors, strict=True):
        why = e.reason.replace(lab, "") if e.reason else None
        key = next((k for k in groups if k[0] == why and (k[1] is None) == (e.time is None) and k[3] == e.values
                    and (e.time is None or abs(k[1] - e.time) <= 1e-6 * max(1.0, abs(e.time)))), None)
        if key is None:  # (failures with other joint values, e.g. other joints' limits, are told apart)
            text = e.renumbered(len(values)).replace(f" IK branch {lab} ", " its IK branch ")
            key = (why, e.time, text.replace(f" on branch {lab} ", " "), e.values)
            values += e.values
            groups[key] = []
        groups[key].append(lab)
    return "; ".join(f"{', '.join(labs)}: {key[2]}" for key, labs in groups.items()), tuple(values)


def _point_or_pose(x, name):
    """A path point given as a position (3,) or a pose (4, 4): ``(position (3,), rotation or None)``."""
    a = np.asarray(x, dtype=float) if not isinstance(x, str) else None
    if a is not None and a.shape == (4, 4):
        if not np.all(np.isfinite(a)) or np.any(a[3] != (0, 0, 0, 1)):
            raise InputError(f"{name} must be a pose (4, 4) with last row 0 0 0 1 and finite entries")
        R = rotation_array(a[:3, :3], f"{name}'s rotation")
        p = point_array(a[:3, 3], name).reshape(-1)
        return p, R
    p = point_array(x, name).reshape(-1)
    if p.shape != (3,):
        raise InputError(f"{name} must be a single point (3,) or a pose (4, 4), got shape {p.shape}")
    return p, None


def _orientation(R, name):
    return None if R is None else rotation_array(R, name)


def cartesian_line(robot, start, end, duration, profile="quintic", branch=None, pitch=None) -> CartesianTrajectory:
    """The hand on a straight line from ``start`` to ``end``.

    A 3-joint arm holds its tool point on the line. A 6-joint arm with a closed-form pose IK holds
    the whole tool pose: the position on the line and the orientation turned from the start's to
    the end's at a constant rate about one fixed axis (:class:`~.task.Slerp`, the same time law
    s(t) as the position), or held where ``end`` is a position only. A 4-joint arm with a waist and
    three parallel pitch axes holds the tool point and the tool's ``pitch``.

    Parameters
    ----------
    robot : Robot
        A 3-joint arm (position), a 4-joint pitch arm (``robot.ik_geometry.lowdof``, position and
        pitch), or a 6-joint arm with a closed-form pose IK (``robot.ik_geometry.pose``: PUMA,
        OPW/KUKA, UR families).
    start, end : array_like, shape (3,) or (4, 4)
        Hand positions in the world frame, m; for a 6-joint arm ``start`` is a tool pose
        ``T_world_tool`` and ``end`` a pose (orientation interpolated) or a position (the start's
        orientation held).
    duration : float
        s, > 0.
    profile : {"cubic", "quintic", "trapezoidal"}
        Rest-to-rest time scaling s(t) along the line.
    branch : str or array_like (n,), optional
        IK branch label to keep (see ``ik(...).branches``: the position labels of a 3-joint arm,
        the eight pose labels ``front-up-noflip`` ... of a 6-joint arm), or joint values whose
        nearest IK solution at ``start`` picks the branch. None: the first branch, in the IK's
        order, that can follow the whole line.
    pitch : float or (float, float), optional
        A 4-joint pitch arm only (required there): the tool's pitch, rad
        (:func:`~kinedyn.kinematics.inverse_lowdof.tool_pitch`), held along the line, or the
        start's and the end's (linear in s, the shorter way round).

    Returns
    -------
    CartesianTrajectory

    Raises
    ------
    PathError (a ValueError)
        The line leaves the workspace, loses the branch or crosses a singularity; ``.time``,
        ``.position`` say where. An unreachable end point fails at t = 0 or t = duration.
    InputError
        Bad points, or an arm without one of those closed forms.
    """
    a, Ra = _point_or_pose(start, "start")
    b, Rb = _point_or_pose(end, "end")
    task = _task(robot, Ra, Rb, pitch=pitch)
    return _follow(robot, LinePath(a, b), duration, profile, branch, "line", task)


def cartesian_arc(robot, center, radius, normal, duration, start_angle=0.0, sweep=2 * math.pi,
                  profile="quintic", branch=None, orientation=None, end_orientation=None,
                  pitch=None) -> CartesianTrajectory:
    """The hand on a circular arc (a full circle by default).

    ``p = center + radius (cos phi e1 + sin phi e2)``, ``phi = start_angle + sweep s(t)``, with
    e1 the world x axis projected onto the plane (world y if ``normal`` is along x) and
    ``e2 = normal x e1`` (see :func:`plane_basis`).

    Parameters
    ----------
    center : array_like, shape (3,)
        m.
    radius : float
        m, > 0.
    normal : array_like, shape (3,)
        Plane normal (any length); positive sweep turns counterclockwise about it.
    duration : float
        s.
    start_angle, sweep : float
        rad. ``sweep`` must be non-zero.
    profile, branch : see :func:`cartesian_line`.
    orientation, end_orientation : array_like (3, 3), optional
        A 6-joint arm only (required there): the tool orientation at the start, held along the
        arc, or turned to ``end_orientation`` by the slerp when that is given. The orientation does
        not turn with the arc's tangent.
    pitch : float or (float, float), optional
        A 4-joint pitch arm only (required there): see :func:`cartesian_line`.
    """
    c = point_array(center, "center").reshape(-1)
    r = float(radius)
    if not math.isfinite(r) or r <= 0:
        raise InputError(f"radius must be a finite length > 0 m, got {radius}")
    for name, v in (("start_angle", start_angle), ("sweep", sweep)):
        if not math.isfinite(float(v)) or abs(float(v)) > 1e6:
            raise InputError(f"{name} must be finite and within +-1e6 rad, got {v}")
    if float(sweep) == 0:
        raise InputError("sweep must be non-zero, got 0")
    _, e1, e2 = plane_basis(normal)
    path = ArcPath(c, r, e1, e2, float(start_angle), float(sweep))
    task = _task(robot, _orientation(orientation, "orientation"), _orientation(end_orientation, "end_orientation"),
                 what="orientation", pitch=pitch)
    return _follow(robot, path, duration, profile, branch, "arc", task)


def cartesian_arc_through(robot, start, via, end, duration, profile="quintic",
                          branch=None, pitch=None) -> CartesianTrajectory:
    """The hand on the circular arc from ``start`` through ``via`` to ``end``: positions (3,), m;
    for a 6-joint arm ``start`` a pose (4, 4) and ``end`` a pose (orientation interpolated) or a
    position (held), as :func:`cartesian_line`.

    See :func:`cartesian_arc` for the other arguments and the errors.
    """
    a, Ra = _point_or_pose(start, "start")
    b, Rb = _point_or_pose(end, "end")
    task = _task(robot, Ra, Rb, pitch=pitch)
    return _follow(robot, circle_through(a, via, b), duration, profile, branch, "arc", task)
