"""A motion's hand points and arguments: IK at a hand point on one branch (or the solution of a family
nearest a reference), and the checks of the arguments every planner shares (pitch, branch, joint values,
joint limits, duration), each refused with one :class:`~kinedyn.planning.motion.PlanError` line."""

from __future__ import annotations

import math

import numpy as np

from .._checks import shown
from ..kinematics.inverse_lowdof import DEFAULT_PITCH
from ..trajectory.cartesian import PathError
from .branch import (
    FAMILY,
    GIVEN_REASON,
    INHERITED_REASON,
    branch_labels,
    choose_branch,
    is_family,
    nearest_on_pitch_arm,
    nearest_slot,
    pitch_arm,
    pitch_problem,
    rest_pose,
)
from .motion import JOINT_BOUND, PlanError


def solve_position(robot, p, near=None, pitch=None):
    """Every IK solution for the hand position ``p`` (3,), m; those outside the joint limits are not
    valid (``IKSolutions.valid``; their angles first moved by whole turns into the limits where that
    is possible). ``near`` (n,) seeds a numeric solver (for a redundant target: the reference the
    answer is nearest); ``pitch`` (rad), on a pitch arm, the tool's pitch too (closed form, four
    labelled solutions)."""
    from ..kinematics import ik

    return ik(robot, np.asarray(p, dtype=float), q0=near, pitch=pitch)


def point_text(p) -> str:
    """``(x, y, z)`` of a hand position (3,), or ``(x, y, z) rpy (r, p, y)`` of a tool pose (4, 4) (rad)."""
    a = np.asarray(p, dtype=float)
    if a.shape == (4, 4):
        from ..transforms import matrix_to_rpy

        return point_text(a[:3, 3]) + " rpy " + point_text(matrix_to_rpy(a[:3, :3])) + " rad"
    return "(" + ", ".join(f"{float(x) + 0.0:g}" for x in a) + ")"


#: How a position alone on a pitch arm is solved when the motion does not ask for the nearest of its family:
#: at the default tool pitch, as ``kinedyn.ik`` (and ``kinedyn ik``, the report's IK table) solves it.
DEFAULT_PITCH_REASON = "at the default tool pitch, tool down, as kinedyn ik solves a point alone"
NEAR_PITCH_REASON = ("at the tool pitch nearest the default (tool down) that this branch can take here, as kinedyn ik "
                     "solves a point alone")


def solve_point(robot, p, where, branch, near, how_near, how_branch=GIVEN_REASON, pitch=None, nearest=False):
    """One hand point: ``(q, label, how, solutions, family, pitch)``.

    ``p`` is a hand position (3,), m, or a tool pose (4, 4) (every solution of the pose: the closed
    form's labelled ones, or the numeric solver's). ``branch`` None takes the default
    (:mod:`kinedyn.planning.branch`): on the waist-shoulder-elbow closed form (a position) its default
    branch, or the solution nearest ``near`` when given (next to given joints, or ``nearest``); on
    every other arm the solution nearest ``near`` (the point before), or nearest the rest pose at the
    first point.

    A position alone (``pitch`` None) on a pitch arm is solved as ``kinedyn.ik`` solves it: in closed
    form at the default tool pitch (``DEFAULT_PITCH``, -90 deg; a branch that cannot point down there
    takes the nearest pitch it can), four labelled solutions, the same as the IK table's rows. With
    ``nearest`` it is the old rule instead: the solution nearest the reference of the whole family
    over the tool's pitch (a global search, :func:`~kinedyn.planning.branch.nearest_on_pitch_arm`).
    The returned pitch (rad) is the tool pitch of the solution taken on a pitch arm, else ``pitch``.
    """
    target = np.asarray(p, dtype=float)
    pose = target.shape == (4, 4)
    three = robot.ik_geometry.position is not None and not pose
    default_rule = three and near is None and not nearest   # the closed form's default branch (front-down)
    ref = near if near is not None else (None if default_rule else rest_pose(robot))
    family, found, at_default = False, None, False
    pitched = pitch_arm(robot)
    if pitch is None and not pose and not three and pitched and nearest:   # the family over the tool's pitch
        found = nearest_on_pitch_arm(robot, target, ref)
        if found is not None:
            found_pitch, sol = found
            family = True
        else:  # no pitch reaches it: the numeric solver says why (out of reach by how much, the limits)
            sol = solve_position(robot, target, ref)
    elif pitch is None and not pose and not three and pitched:   # as kinedyn ik: the closed form at the default pitch
        sol = solve_position(robot, target)
        at_default = True
    else:
        sol = solve_position(robot, target, ref, pitch)
    if not bool(np.all(sol.reachable)) or not np.asarray(sol.valid).any():
        why = sol.reason if sol.reason else "no solution within the joint limits"
        why = ": " + why if not why.startswith("not reachable") else why[len("not reachable"):]  # said once
        if pose and pitched and robot.dof == 4 and "orientation" in why:
            why += "; a 4-axis arm chooses only its tool's pitch at a point: give the pitch instead of the orientation"
        raise PathError(f"{where} {point_text(target)} cannot be reached{why}", position=tuple(target[:3, 3])
                        if pose else tuple(float(x) for x in target), reason="unreachable")
    family = family or is_family(sol)
    if branch is None and not default_rule:
        q, k = nearest_slot(robot, sol, np.asarray(ref, dtype=float))
        what = "nearest the rest pose, q = 0 within the joint limits" if near is None else how_near
        if family:
            how = f"{FAMILY} {what}"
            if found is not None:
                how += f"; tool pitch {math.degrees(found_pitch):.4g} deg"
        else:
            how = "the solution " + what
        lab = str(sol.branches[k])
    else:
        if branch is not None:
            how = how_branch
        else:
            branch, how = choose_branch(sol)
        if branch not in sol.branches and numbered_label(branch) is not None:
            if family:
                raise PlanError(f"branch {branch!r}: {where} {point_text(target)} has a family of solutions (the arm "
                                "has more joints than the target fixes), not numbered ones: leave branch out")
            raise PlanError(f"branch {branch!r}: {where} {point_text(target)} has {len(sol.branches)} numeric "
                            f"solutions (solution 1 to solution {len(sol.branches)}, as kinedyn ik numbers them)")
        if branch not in sol.branches:
            raise PlanError(f"branch must be one of {', '.join(sol.branches)}, got {branch!r}")
        q, ok = sol.branch(branch)
        if not bool(ok):
            raise PathError(f"{where} {point_text(target)} has no solution on branch {branch}"
                            + (f": {sol.reason}" if sol.reason else " within the joint limits"),
                            position=tuple(target[:3, 3]) if pose else tuple(float(x) for x in target),
                            reason="branch")
        lab = branch
    q = np.asarray(q, dtype=float)
    if found is not None:
        return q, lab, how, sol, family, found_pitch
    if pitched and not pose:   # the tool pitch the solution takes (the one asked for, or the default's)
        from ..kinematics.inverse_lowdof import tool_pitch

        tilt = float(tool_pitch(robot, q))
        if at_default:
            down = abs(math.remainder(tilt - DEFAULT_PITCH, math.tau)) <= 1e-9
            note = DEFAULT_PITCH_REASON if down else NEAR_PITCH_REASON
            how = note if how in ("", GIVEN_REASON, INHERITED_REASON) else f"{how}; {note}"
        return q, lab, how, sol, family, (tilt if pitch is None else pitch)
    return q, lab, how, sol, family, pitch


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
        raise PlanError(f"{name} picks a closed-form IK branch; near searches {robot.name}'s hand positions alone "
                        "over their families of solutions, which have no labels: give a pitch at every hand point, "
                        f"or leave {name} or near out")
    if labels is None:
        k = numbered_label(branch)
        if k is not None:  # the first hand point's k-th numeric solution, as kinedyn ik numbers them
            return k
        raise PlanError(f"{name} picks a closed-form IK branch; {robot.name}'s IK for a hand position is numeric "
                        f"(labels 'solution k' differ from point to point): leave {name} out, each point is then "
                        "solved nearest the one before, or name the first point's solution, 'solution k' (as "
                        "kinedyn ik numbers them)")
    canonical = canonical_branch(branch)
    if canonical not in labels:
        raise PlanError(f"{name} must be one of {', '.join(labels)} (or a textbook alias: "
                        f"{alias_list()}), got {branch!r}")
    return canonical


def numbered_label(branch) -> str | None:
    """``"solution k"`` (k >= 1, spaces and case as typed aside) as the numeric IK labels it, else None."""
    import re

    m = re.fullmatch(r"\s*solution\s*0*([1-9][0-9]{0,5})\s*", str(branch), flags=re.IGNORECASE)
    return None if m is None else f"solution {m.group(1)}"


def alias_list() -> str:
    from ..kinematics.inverse_analytic import BRANCH_ALIASES

    return ", ".join(f"{a} = {b}" for a, b in BRANCH_ALIASES.items())


def check_joints(robot, q, name):
    q = np.asarray(q, dtype=float)
    if q.shape != (robot.dof,) or not np.all(np.isfinite(q)):
        raise PlanError(f"{name} needs {robot.dof} finite joint values for {robot.name!r}, got {shown(q)}")
    if np.any(np.abs(q) > JOINT_BOUND):
        raise PlanError(f"{name} must be within +-{JOINT_BOUND:g} (rad, m), got {shown(q)}")
    return q


def check_within_limits(robot, q, key, index=None):
    """Refuse joint values ``q`` (n,), rad or m, outside the robot's joint limits (to 1e-12 relative): a
    :class:`~kinedyn.planning.motion.JointLimitError` for the first joint outside, naming ``key`` (and the
    via point ``index``). Returns ``q``."""
    from .motion import JointLimitError

    q = np.asarray(q, dtype=float)
    lim = np.asarray(robot.joint_limits, dtype=float)
    slack = 1e-12 * np.maximum(1.0, np.where(np.isfinite(lim), np.abs(lim), 0.0))
    out = np.flatnonzero((q < lim[:, 0] - slack[:, 0]) | (q > lim[:, 1] + slack[:, 1]))
    if out.size:
        i = int(out[0])
        raise JointLimitError(key, i, q[i], lim[i], bool(robot.revolute[i]), index)
    return q


def check_limits(vmax, amax):
    out = []
    for name, v in (("vmax", vmax), ("amax", amax)):
        if v is not None:
            a = np.asarray(v, dtype=float)
            if a.size == 0 or not np.all(np.isfinite(a) & (a > 0)):
                raise PlanError(f"{name} must be > 0, got {a.tolist()}")
            v = float(a) if a.ndim == 0 else (float(a[0]) if a.size == 1 else a)
        out.append(v)
    return out


def check_duration(duration, name="duration"):
    if duration is None:
        return None
    if isinstance(duration, bool) or not (math.isfinite(duration) and duration > 0):
        raise PlanError(f"{name} must be > 0 s, got {duration}")
    return float(duration)
