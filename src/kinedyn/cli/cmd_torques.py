"""``kinedyn torques``: joint torques along a motion, split into parts."""

from __future__ import annotations

from .._text import tidy, torque_scale
from ._common import (
    add_output_option,
    add_robot_option,
    check_outputs,
    csv_text,
    dumps,
    emit,
    output_formats,
    printable,
)
from ._motion import _SILENT, add_motion_options, check_timing, plan_from_args, warning_lines
from ._progress import Progress, in_blocks
from ._units import JSON_ANGLE_UNIT, add_motion_deg_option, joint_unit, shown


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "torques", help="joint torques along a motion (inertial, Coriolis, gravity parts)",
        description="Plan a motion as `kinedyn traj` does (the same motion options: hand or joint end "
        "points, via points, a line or a circle, profile, durations, joint and hand limits) and compute "
        "the joint torques along it, split into inertial (M q''), Coriolis/centrifugal (C q') and gravity "
        "(g) parts. With no motion given: the report's cubic, from (1.3, 1.3, 1.3) to (2, 2.5, 2.5) in 1 s.")
    add_robot_option(p)
    add_motion_options(p)
    add_motion_deg_option(p)
    o = p.add_argument_group("output")
    o.add_argument("--csv", metavar="FILE", help="write t, q, q', q'', the hand x y z, tau and its parts and the "
                   "power as CSV ('-': stdout; SI units; columns t, q1.., qd1.., qdd1.., x, y, z, tau1.., "
                   "tau1_inertial.., tau1_coriolis.., tau1_gravity.., tau1_friction.., tau1_rotor.., power1.., "
                   "as the report's motion CSV)")
    o.add_argument("--json", metavar="FILE", nargs="?", const="-",
                   help="write JSON (no FILE: to stdout instead of the text; SI)")
    add_output_option(o, ("csv", "json"))
    o.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.set_defaults(run=run)


def run(args) -> int:
    import sys

    import numpy as np

    from ..dynamics import torque_components
    from ..dynamics.rnea import require_inertia
    from ._common import load_robot_warn
    from .cmd_dynamics import inertia_note

    robot = load_robot_warn(args)
    require_inertia(robot)
    check_timing(args)
    output_formats(args, ("csv", "json"))  # -o FILE.csv is --csv FILE.csv
    check_outputs(args)
    plan = plan_from_args(args, robot)  # a PathError (point or path out of reach) ends with exit 1
    for line in warning_lines(plan, bool(args.deg)):
        print(line, file=sys.stderr)
    traj = plan.trajectory
    t, q, qd, qdd = plan.sample(args.dt)
    with Progress("computing the torques") as show:  # a line on a terminal when it takes a while
        blocks = []
        for lo, hi in in_blocks(t.size, 50_000):
            blocks.append(torque_components(robot, q[lo:hi], qd[lo:hi], qdd[lo:hi]))
            show(hi, t.size)
    parts = {k: np.concatenate([b[k] for b in blocks]) for k in blocks[0]}
    if args.csv:
        with Progress(f"writing {printable(args.csv)}") as show:
            emit(args.csv, _csv(robot, t, q, qd, qdd, parts, show), args.force)
    if args.json:
        data = {"robot": robot.name, **JSON_ANGLE_UNIT, "inertia": inertia_note(robot),
                "motion": "arc" if plan.kind == "circle" else plan.kind, "profile": plan.profile,  # as traj says
                "duration": traj.duration, "dt": args.dt, "q0": plan.q0, "qf": plan.qf}
        if plan.kind == "joint" and getattr(traj, "kind", "") in ("cubic", "quintic"):
            data["coefficients"] = traj.coefficients
        data.update({"t": t, "q": q, "qd": qd, "qdd": qdd, **{f"tau_{k}": v for k, v in parts.items()},
                     "peak_abs_tau": np.abs(parts["total"]).max(axis=0)})
        if plan.start.position is not None and plan.end.position is not None:
            data["branch"] = plan.branch
            data["from"], data["to"] = list(plan.start.position), list(plan.end.position)
        with Progress(f"writing {printable(args.json)}") as show:
            emit(args.json, dumps(data, progress=show) + "\n", args.force)
    if args.json == "-" or args.csv == "-":
        return 0
    print(_text(robot, plan, t, parts, args))
    for name in ("csv", "json"):
        if getattr(args, name):
            print(f"wrote {getattr(args, name)} ({t.size} samples)")
    return 0


def _csv(robot, t, q, qd, qdd, parts, progress=None) -> str:
    """The motion's samples as CSV, column for column the report's motion CSV (``data/motionK.csv``):
    ``t, q1.., qd1.., qdd1.., x, y, z, tau1.., tau1_<part>.. (each part), power1..`` (docs/conventions.md)."""
    import numpy as np

    from ..io.columns import motion_columns
    from ..kinematics import tool_position

    names, cols = motion_columns(robot.dof, t=t, q=q, qd=qd, qdd=qdd, hand=tool_position(robot, q), tau=parts,
                              power=parts["total"] * qd)
    return csv_text(np.column_stack(cols), names, progress)


_MOTIONS = {"joint": "{profile} rest-to-rest motion", "via": "{profile} motion through via points",
            "line": "straight line of the hand ({profile} time scaling)",
            "circle": "circle of the hand ({profile} time scaling)"}


def _text(robot, plan, t, parts, args) -> str:
    import numpy as np

    from .cmd_dynamics import inertia_note

    n = robot.dof
    profile = {"cubic": "C2 cubic spline", "quintic": "quintic blend"}[plan.profile] if plan.kind == "via" else \
        plan.profile
    lines = [f"Joint torques of {robot.name} along a {_MOTIONS[plan.kind].format(profile=profile)}, "
             f"{plan.duration:g} s, {t.size} samples (dt = {args.dt:g} s)", f"  {inertia_note(robot)}"]
    if plan.start.position is not None and plan.end.position is not None:
        how = plan.start.how
        posed = ""
        if plan.start.orientation is not None and plan.end.orientation is not None:   # between tool poses
            import math

            from ..transforms import matrix_to_rpy

            def rpy(R, typed):   # as typed (--rpy, --to-rpy), so that 3.1416 is not echoed as the wrapped -3.1416
                return _v(typed if typed is not None else
                          [math.degrees(x) if args.deg else float(x) for x in matrix_to_rpy(R)])

            end = args.rpy if getattr(args, "to_rpy", None) is None else args.to_rpy
            posed = (f", tool rpy {rpy(plan.start.orientation, args.rpy)} to {rpy(plan.end.orientation, end)} "
                     f"{'deg' if args.deg else 'rad'}")
        lines.append(f"  hand from {_v(plan.start.position)} to {_v(plan.end.position)} m{posed}, "
                     + (f"IK: {how}" if plan.start.family else f"IK branch {plan.branch}"
                        + (f" ({how})" if how not in _SILENT else "")))
    lines.append(f"  q0 = {_v(shown(robot, plan.q0, args.deg), 'f')}, qf = {_v(shown(robot, plan.qf, args.deg), 'f')} "
                 f"{joint_unit(robot, args.deg)}")
    lines.append("")
    fric, rotor = bool(np.any(parts["friction"])), bool(np.any(parts["rotor"]))
    # one quantity, torque (force): rounding noise of an exact zero prints as 0 (kinedyn._text.tidy)
    tidied = tidy(np.stack(list(parts.values())), torque_scale(robot))
    parts = dict(zip(parts, tidied, strict=True))
    keys = (["inertial", "coriolis", "gravity"] + (["friction"] if fric else []) + (["rotor"] if rotor else [])
            + ["total"])
    head = {"inertial": "M q''", "coriolis": "C q'", "gravity": "g", "friction": "friction",
            "rotor": "rotor", "total": "tau"}
    if rotor:  # the links' M q'' and the rotors' (reflected inertia) part of it
        head["inertial"] = "links M q''"
    lines.append("Each joint's torque at its peak |tau|, and its parts at that instant (they add up to tau; "
                 f"{_torque_unit(robot)}):")
    lines.append(f"{'joint':>6}{'at t (s)':>10}" + "".join(f" {head[k]:>11}" for k in keys))
    for i in range(n):
        k_peak = int(np.argmax(np.abs(parts["total"][:, i])))
        when = f"{t[k_peak]:.3g}" if parts["total"][k_peak, i] else "-"   # a joint that carries nothing: no peak time
        lines.append(f"{i + 1:>6}{when:>10}"
                     + "".join(f" {parts[k][k_peak, i] + 0.0:>11.5g}" for k in keys))  # + 0.0: no "-0"
    lines.append("Each part's own peak |value| (each at its own time, so these do not add up):")
    lines.append(f"{'joint':>6}{'':>10}" + "".join(f" {head[k]:>11}" for k in keys[:-1]))
    for i in range(n):
        lines.append(f"{i + 1:>6}{'':>10}" + "".join(f" {np.abs(parts[k][:, i]).max():>11.5g}" for k in keys[:-1]))
    lines.append("")
    step = max(1, int(round(0.1 / args.dt))) if t.size > 12 else 1
    lines.append("tau(t) = M q'' + C q' + g" + (" + friction" if fric else "")
                 + (" (M q'' = links + rotor)" if rotor else "")
                 + f" ({_torque_unit(robot)}; every {step * args.dt:g} s; --csv for all samples):")
    lines.append(f"{'t':>6}" + "".join(f" {'tau' + str(i + 1):>11}" for i in range(n))
                 + "   parts of tau1: " + " / ".join(head[k] for k in keys[:-1]))
    for k in range(0, t.size, step):
        row = f"{t[k]:>6.2f}" + "".join(f" {parts['total'][k, i] + 0.0:>11.5g}" for i in range(n))
        row += "   " + " / ".join(f"{parts[key][k, 0] + 0.0:.4g}" for key in keys[:-1])  # + 0.0: no "-0"
        lines.append(row)
    if (t.size - 1) % step:
        k = t.size - 1
        lines.append(f"{t[k]:>6.2f}" + "".join(f" {parts['total'][k, i] + 0.0:>11.5g}" for i in range(n)))
    return "\n".join(lines)


def _torque_unit(robot) -> str:
    """N m for an arm of revolute joints, N for one of prismatic joints, both for a mixed one."""
    import numpy as np

    rev = np.asarray(robot.revolute)
    return "N m" if rev.all() else "N" if not rev.any() else "N m, N for prismatic joints"


def _v(x, style="g") -> str:
    """``(1.3, 2.5)`` for positions (4 significant digits), or 4 decimals for angles (``style="f"``)."""
    return "(" + ", ".join(f"{(round(float(v), 4) if style == 'f' else float(v)) + 0.0:.4{style}}" for v in x) + ")"
