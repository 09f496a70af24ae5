"""``kinedyn ik X Y Z``: every joint solution that puts the tool point at (X, Y, Z), labelled."""

from __future__ import annotations

import argparse
import dataclasses
import difflib

from ..errors import InfeasibleError
from ._common import (
    UsageError,
    add_json_option,
    add_robot_option,
    allow_negative_numbers,
    check_count,
    check_outputs,
    emit_json,
    load_robot_warn,
    per_joint,
    wrote_lines,
)
from ._units import JSON_ANGLE_UNIT, add_deg_option, angle_unit, pitch_in_rad


class _Near(argparse._StoreAction):
    """``--near`` (or its old name ``--q0``): the values, and which name was typed, for the messages."""

    def __call__(self, parser, namespace, values, option_string=None):
        super().__call__(parser, namespace, values, option_string)
        namespace.q0_option = option_string


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "ik", help="inverse kinematics: every joint solution reaching a point (or a pose, with --rpy)",
        description="Inverse kinematics for a tool position (or, with --rpy, a full tool pose for a "
                    "6-joint arm or a 4- or 5-joint pitch arm; with --pitch, a position and the tool's pitch): "
                    "every solution, labelled by branch, each checked by forward "
                    "kinematics (the residual is the distance from the target, m, and for a pose the "
                    "angle to its orientation, rad). Exit code 1 when the target cannot be reached.")
    for axis in "xyz":
        p.add_argument(axis, metavar=axis.upper(), type=float,
                       help=f"{axis} of the target position of the tool point, m (world frame)")
    add_robot_option(p)
    p.add_argument("--rpy", nargs=3, type=float, metavar=("ROLL", "PITCH", "YAW"),
                   help="also the tool orientation, in the command's angle unit (the robot file's; --deg, --rad; "
                   "URDF order: R = Rz(yaw) Ry(pitch) Rx(roll)): "
                   "solve for the whole pose (closed form, eight labelled slots, for an arm with a spherical wrist, "
                   "e.g. the PUMA 560 or kr6_r900, or with three parallel axes, e.g. the ur5e; numeric otherwise)")
    p.add_argument("--pitch", type=float, metavar="ANGLE",
                   help="also the tool's pitch, in the command's angle unit (the robot file's; --deg, --rad): the "
                   "angle of its approach direction from the "
                   "horizontal, -90 deg pointing straight down, 0 straight out (docs/conventions.md); for arms with a "
                   "waist and three parallel pitch axes (4 joints; 5 with a wrist roll, whose q5 is then --near's, "
                   "or 0), solved in closed form, four labelled solutions (without --pitch and --near, at -90 deg); "
                   "for arms of 6 joints or more, the numeric solution nearest --near (the turn about the approach "
                   "direction is free)")
    p.add_argument("--branch", metavar="LABEL", help="print only this branch, e.g. front-up")
    p.add_argument("--near", dest="q0", nargs="+", type=float, metavar="Q", action=_Near,
                   help="a reference configuration (one value per joint, in the command's angle unit; m for "
                   "prismatic joints): the value of a free joint at a singularity, and for a redundant arm (7 joints, "
                   "e.g. the Panda; a 4- or 5-axis pitch arm given a point alone) the configuration whose nearest "
                   "solution is wanted (its old name --q0 works too)")
    # --q0, the old name, stays an alias: --q0 of simulate is the start state, this is a reference
    p.add_argument("--q0", dest="q0", nargs="+", type=float, action=_Near, help=argparse.SUPPRESS)
    add_deg_option(p, ", --rpy, --pitch, --near and the orientation residuals")
    add_json_option(p, "every solution", file_suffix=True)
    allow_negative_numbers(p)
    p.set_defaults(run=run)


def _fmt(x: float) -> str:
    s = f"{x:.6f}"
    return "0.000000" if s == "-0.000000" else s


def _verdict(robot, row) -> str:
    """The row's ``valid`` cell: "yes", "no" (misses the target), or "no (limits: q2, q5)" naming the joints whose
    limits a solution that reaches the target breaks (its ``q`` is already the turn inside the limits where
    there is one; a value on a limit counts as inside to 1e-12)."""
    import numpy as np

    verdict = row.verdict
    if verdict != "no (limits)":
        return verdict
    q = np.asarray(row.q, dtype=float)
    lim = robot.joint_limits
    tol = 1e-12 * np.maximum(1.0, np.abs(np.where(np.isfinite(lim), lim, 0.0)))
    out = [i + 1 for i in range(robot.dof) if q[i] < lim[i, 0] - tol[i, 0] or q[i] > lim[i, 1] + tol[i, 1]]
    if not out:
        return verdict
    return "no (limits: " + ", ".join(f"q{i}" for i in out) + ")"


def _method(robot, method: str, pose: bool, pitch: bool = False) -> str:
    """'closed form (three parallel axes)', 'numeric', ... for the heading."""
    if method != "analytic":
        return method
    g = robot.ik_geometry
    if g.lowdof is not None and (pose or pitch):
        return f"closed form, {g.lowdof.family}"
    if pose and robot.dof == 3 and g.position is not None:
        return "closed form, position (its 3 joints fix the orientation)"
    if pose and g.pose is not None:
        return f"closed form, {g.pose.family}"
    return "closed form"


def _pitch(robot, value: float, deg: bool) -> float:
    """--pitch ANGLE (deg with ``deg``, else rad) checked against the arm: the pitch in rad."""
    import math

    unit = angle_unit(deg)
    if not math.isfinite(value):
        raise UsageError(f"--pitch must be a finite angle ({unit}), got {value}")
    g = robot.ik_geometry
    if g.lowdof is None and robot.dof < 6:
        if robot.dof <= 3:
            raise UsageError(f"--pitch: this {robot.dof}-joint arm places its tool point only; it cannot also "
                             "choose the tool's pitch (drop --pitch)")
        raise UsageError("--pitch needs an arm with a waist and three parallel pitch axes, or 6 joints or more: "
                         f"{g.why_not_lowdof}")
    if g.lowdof is not None and g.lowdof.approach is None:
        raise UsageError(f"--pitch is not defined for this arm: {g.lowdof.why_no_pitch}")
    return pitch_in_rad(value, deg)



def _joint_units(robot, deg: bool) -> str:
    """``deg``, ``rad``, or ``deg, m for prismatic joints``: the unit of --near as typed."""
    unit = angle_unit(deg)
    return unit if all(robot.revolute) else f"{unit}, m for prismatic joints"


def _closest(robot, rows, pitch, deg: bool) -> str:
    """'; closest: front-up q = (...) rad': the row whose orientation (or pitch) is nearest the target's
    among those that reach the point."""
    import math

    import numpy as np

    from ..kinematics.inverse_lowdof import tool_pitch

    def off(r):
        if pitch is not None:
            return abs(math.remainder(float(tool_pitch(robot, np.asarray(r.q, dtype=float))) - pitch, math.tau))
        return math.inf if r.orientation_residual is None else r.orientation_residual

    least = min(off(r) for r in rows)
    best = next(r for r in rows if off(r) <= least + 1e-12)   # ties (by rounding): the first
    q = np.asarray(best.q, dtype=float)
    if deg:
        q = np.where(robot.revolute, np.degrees(q), q)
    return f"; closest: {best.branch} q = (" + ", ".join(f"{v:.6g}" for v in q) + (") deg" if deg else ") rad")


def _nearest(robot, rows, deg: bool) -> str:
    """'; nearest: front-up-noflip q = (...) rad, 1.07 m from the target': the row whose tool point comes nearest
    the target (a closed form's slots of a target out of reach each hold their branch's nearest configuration);
    its orientation error too where it has one."""
    import math

    import numpy as np

    res = [math.inf if r.residual is None else r.residual for r in rows]
    if not rows or not math.isfinite(min(res)):
        return ""
    # position first; among rows as near (to rounding), the orientation nearest, then the first
    turn = [0.0 if r.orientation_residual is None else r.orientation_residual for r in rows]
    tied = [i for i, x in enumerate(res) if x <= min(res) * (1 + 1e-9) + 1e-12]
    least = min(turn[i] for i in tied)
    best = rows[next(i for i in tied if turn[i] <= least + 1e-9)]
    q = np.asarray(best.q, dtype=float)
    if deg:
        q = np.where(robot.revolute, np.degrees(q), q)
    unit = "deg" if deg else "rad"
    text = f"; nearest: {best.branch} q = (" + ", ".join(f"{v:.6g}" for v in q) + f") {unit}, {best.residual:.4g} m off"
    turn = best.orientation_residual
    if turn is not None and turn > 1e-9:
        text += f", its orientation {math.degrees(turn) if deg else turn:.4g} {unit} off"
    elif turn is not None:
        text += ", orientation held"
    return text


def run(args) -> int:
    import math

    import numpy as np

    from ..kinematics.inverse_lowdof import tool_pitch
    from ..report.data import to_json
    from ..report.kinematics import ik_table

    robot = load_robot_warn(args)
    check_outputs(args, ("json",))
    target = np.array([args.x, args.y, args.z], dtype=float)
    if not np.all(np.isfinite(target)):
        raise UsageError(f"X Y Z must be finite numbers, got {args.x} {args.y} {args.z}")
    position = target
    if args.rpy is not None:
        if not all(math.isfinite(v) for v in args.rpy):
            raise UsageError(f"--rpy must be 3 finite angles ({angle_unit(args.deg)}), got {args.rpy}")
        from ._units import warn_if_degrees

        warn_if_degrees("--rpy", args.rpy, args.deg)
        if args.pitch is not None:
            raise UsageError("--pitch and --rpy both give the tool's orientation: give one (--pitch for a point "
                             "with the tool's pitch, --rpy for a whole pose)")
        from ..transforms import rpy_to_matrix

        target = np.eye(4)
        target[:3, :3] = rpy_to_matrix(np.radians(args.rpy) if args.deg else args.rpy)
        target[:3, 3] = position
    pitch = None
    if args.pitch is not None:
        pitch = _pitch(robot, args.pitch, args.deg)
    q0 = None
    if args.q0 is not None:
        name = getattr(args, "q0_option", "--near")  # as typed: --near, or its alias --q0
        check_count(args.q0, robot.dof, name, per_joint(robot))
        if not all(math.isfinite(v) and abs(v) <= 1e12 for v in args.q0):
            raise UsageError(f"{name} must be finite joint values within +-1e+12 ({_joint_units(robot, args.deg)}), "
                             "got "
                             + " ".join(f"{v:g}" for v in args.q0[:8]))
        q0 = np.where(robot.revolute, np.radians(args.q0), args.q0) if args.deg else np.array(args.q0)
    table = ik_table(robot, target, q0=q0, pitch=pitch)
    rows = table.solutions
    low = robot.ik_geometry.lowdof
    pitch_arm = args.rpy is None and low is not None and low.approach is not None
    # a point alone on a pitch arm is solved in closed form at the default pitch (the note says which)
    pitched = pitch is not None or (pitch_arm and table.method == "analytic")
    if args.branch is not None:
        from ..kinematics.inverse_analytic import canonical_branch

        args.branch = canonical_branch(args.branch)  # a textbook alias (elbow-up) becomes its label
        labels = [r.branch for r in rows]
        if args.branch not in labels:
            close = difflib.get_close_matches(args.branch, labels, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise UsageError(f"--branch: unknown branch {args.branch!r}{hint}; this robot's branches are "
                             + ", ".join(labels))
        rows = tuple(r for r in rows if r.branch == args.branch)
        table = dataclasses.replace(table, solutions=rows)
    ok = table.reachable and any(r.valid for r in rows)
    where = "(" + ", ".join(f"{v:g}" for v in position) + ") m"
    what = "tool point"
    if args.rpy is not None:
        what = "tool pose"
        where += ", rpy (" + ", ".join(f"{v:g}" for v in args.rpy) + (") deg" if args.deg else ") rad")
    if pitch is not None:
        where += f", pitch {args.pitch:g} {angle_unit(args.deg)}"
    failure = None  # computed but impossible: one line on stderr, exit 1
    if not table.reachable:
        failure = f"{robot.name}: {what} at {where} is unreachable: {table.reason}"
        if table.reason.startswith("not reachable"):   # the closest pose (or pitch) it can take: name its joints
            # "not reachable[ with this orientation]: the closest ..." says it once: "is unreachable[ ...]: ..."
            failure = f"{robot.name}: {what} at {where} is un{table.reason[len('not '):]}"
            failure += _closest(robot, rows, pitch, args.deg)
        elif table.method == "analytic":   # each slot holds its branch's nearest configuration: name the nearest
            from ..kinematics.inverse_lowdof import NEAREST_SLOTS

            near = _nearest(robot, rows, args.deg)
            if near:   # (said by it: the reason's closing clause, each slot its branch's nearest, goes)
                failure = failure.replace("; " + NEAREST_SLOTS, "") + near
    elif not ok:
        failure = f"{robot.name}: {what} at {where}: no solution" + (
            " within the joint limits" if any(r.reaches for r in rows) else "")

    if args.json:
        extra = {} if pitch is None else {"pitch": pitch}
        if emit_json(args, {"robot": robot.name, **JSON_ANGLE_UNIT, **to_json(table), **extra}):
            if failure:
                raise InfeasibleError(failure)
            return 0

    if not table.reachable:
        for line in wrote_lines(args):  # the JSON file holds the computed, unreachable, result
            print(line)
        raise InfeasibleError(failure)
    n_valid = sum(r.valid for r in rows)
    head = f"{robot.name}: {what} at {where}: {n_valid} valid solution{'s' * (n_valid != 1)}"
    if table.method:
        head += f" ({_method(robot, table.method, args.rpy is not None, pitched)})"
    lines = [head]
    if table.reason:
        lines.append(f"  {table.reason}")
    if table.note:
        lines.append(f"  {_typed_note(table.note, bool(args.deg))}")
    if pitch_arm and not pitched:
        lines.append(f"  (this arm also takes --pitch ANGLE ({angle_unit(args.deg)}), the tool's pitch: then every "
                     "solution, in closed form)")
    elif pitch_arm and pitch is None:
        lines.append(f"  (another pitch: --pitch ANGLE ({angle_unit(args.deg)}); the solution nearest a configuration: "
                     "--near Q ...)")
    unit = "deg" if args.deg else "rad"
    head_cells = ["branch"] + [f"q{i} ({unit if lk.is_revolute else 'm'})"
                               for i, lk in enumerate(robot.links, 1)] + ["valid", "FK residual (m)"] + (
        [f"orientation ({unit})"] if args.rpy is not None else []) + ([f"pitch ({unit})"] if pitched else [])
    body = []
    for r in rows:
        q = np.asarray(r.q, dtype=float)
        if args.deg:
            q = np.where(robot.revolute, np.degrees(q), q)
        cells = [_fmt(v) if math.isfinite(v) else "-" for v in q]
        res = "-" if r.residual is None else f"{r.residual:.2e}"
        body.append([r.branch, *cells, _verdict(robot, r), res])
        if args.rpy is not None:
            body[-1].append("-" if r.orientation_residual is None else
                            f"{math.degrees(r.orientation_residual) if args.deg else r.orientation_residual:.2e}")
        if pitched:   # the pitch each row's tool takes, by FK
            tilt = float(tool_pitch(robot, np.asarray(r.q, dtype=float)))
            body[-1].append(_fmt(math.degrees(tilt) if args.deg else tilt))
    from .._text import text_table

    lines += ["  " + line for line in text_table(head_cells, body, left=(0, robot.dof + 1))]
    if not table.reason:  # the solver's reason already describes these cases
        if table.boundary:
            lines.append("  on the workspace boundary (arm stretched or folded): two branches coincide")
        if table.waist_axis:
            lines.append("  on the waist axis: q1 is free (a chosen value is shown)")
    print("\n".join(lines + wrote_lines(args)))
    if failure:
        raise InfeasibleError(failure)
    return 0


#: The library's words for the reference of a redundant or roll-free solution, as this command takes it (--near).
_NOTE_WORDS = (
    ("the reference q0", "--near's joint values"),
    ("q0's q5, or 0", "--near's q5, or 0"),
    ("give a pitch with q0", "give --pitch with --near"),
)


def _typed_note(note: str, deg: bool) -> str:
    """An IK note as a user of this command reads it: the reference named --near, as typed, not the library's
    q0; the free wrist roll's value in the command's unit (the library
    gives it in rad, without a unit)."""
    import math
    import re

    for old, new in _NOTE_WORDS:
        note = note.replace(old, new)

    def roll(m):
        v = float(m.group(1))
        return f"set to {math.degrees(v) if deg else v:.4g} {'deg' if deg else 'rad'} ("

    return re.sub(r"set to (-?[0-9.]+(?:e[-+]?[0-9]+)?) \(", roll, note)
