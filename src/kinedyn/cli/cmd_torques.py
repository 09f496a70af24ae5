"""``kinedyn torques``: joint torques along a cubic rest-to-rest motion, split into parts."""

from __future__ import annotations

import math

from ._common import BRANCH_HELP, UsageError, add_endpoint_options, add_robot_option, check_outputs, dumps, emit


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "torques", help="joint torques along a motion (inertial, Coriolis, gravity parts)",
        description="Plan a cubic rest-to-rest joint motion between two hand positions (IK at "
        "both ends) or two joint vectors, and compute the joint torques along it, split into "
        "inertial (M q''), Coriolis/centrifugal (C q') and gravity (g) parts. With no motion "
        "given: the report's, from (1.3, 1.3, 1.3) to (2, 2.5, 2.5) in 1 s.")
    add_robot_option(p)
    add_endpoint_options(p)
    p.add_argument("--duration", type=float, default=1.0, help="s (default 1)")
    p.add_argument("--dt", type=float, default=0.01, help="sample step, s (default 0.01)")
    p.add_argument("--branch", help=BRANCH_HELP)
    p.add_argument("--csv", metavar="FILE", help="write t, q, q', q'', tau and its parts as CSV "
                   "('-': stdout)")
    p.add_argument("--json", metavar="FILE", nargs="?", const="-",
                   help="write JSON (no FILE: to stdout instead of the text)")
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    from ._common import allow_negative_numbers

    allow_negative_numbers(p)
    p.set_defaults(run=run)


def run(args) -> int:
    import numpy as np

    from ..dynamics import torque_components
    from ..trajectory import cubic
    from ._common import load_robot_warn
    from .cmd_dynamics import inertia_note, joint_vector

    robot = load_robot_warn(args)
    from ..dynamics.rnea import require_inertia

    require_inertia(robot)
    _check(args)
    ends = None
    if args.from_q is not None or args.to_q is not None:
        if args.from_q is None or args.to_q is None:
            raise UsageError("--from-q and --to-q go together")
        if args.start or args.end:
            raise UsageError("give --from/--to (hand positions) or --from-q/--to-q, not both")
        q0 = joint_vector(robot, args.from_q, "--from-q")
        qf = joint_vector(robot, args.to_q, "--to-q")
    else:
        from .cmd_traj import REPORT_FROM, REPORT_TO, _ik_ends

        if (args.start is None) != (args.end is None):
            raise UsageError("--from and --to go together")
        start = tuple(args.start) if args.start else REPORT_FROM
        end = tuple(args.end) if args.end else REPORT_TO
        ends = _ik_ends(robot, start, end, args.branch)  # a PathError (out of reach) ends with exit 1
        q0, qf = np.array(ends["start"]["q"]), np.array(ends["end"]["q"])
    traj = cubic(q0, qf, args.duration)
    t = traj.time_grid(args.dt)
    q, qd, qdd = traj.sample(t)
    parts = torque_components(robot, q, qd, qdd)
    n = robot.dof
    if args.csv:
        emit(args.csv, _csv(t, q, qd, qdd, parts, n), args.force)
    if args.json:
        data = {"robot": robot.name, "inertia": inertia_note(robot), "duration": args.duration,
                "dt": args.dt, "q0": q0, "qf": qf, "coefficients": traj.coefficients, "t": t,
                "q": q, "qd": qd, "qdd": qdd, **{f"tau_{k}": v for k, v in parts.items()},
                "peak_abs_tau": np.abs(parts["total"]).max(axis=0)}
        if ends:
            data["branch"] = ends["start"]["branch"]
            data["from"], data["to"] = ends["start"]["position"], ends["end"]["position"]
        emit(args.json, dumps(data) + "\n", args.force)
    if args.json == "-" or args.csv == "-":
        return 0
    print(_text(robot, traj, t, q0, qf, parts, ends, args))
    for name in ("csv", "json"):
        if getattr(args, name):
            print(f"wrote {getattr(args, name)} ({t.size} samples)")
    return 0


def _check(args):

    if not (math.isfinite(args.duration) and args.duration > 0):
        raise UsageError(f"--duration must be > 0 s, got {args.duration}")
    if not (math.isfinite(args.dt) and args.dt > 0):
        raise UsageError(f"--dt must be a step > 0 s, got {args.dt}")
    check_outputs(args)




def _csv(t, q, qd, qdd, parts, n) -> str:
    import io

    import numpy as np

    names = ["t"]
    cols = [t[:, None]]
    for label, arr in (("q", q), ("qd", qd), ("qdd", qdd), ("tau", parts["total"]),
                       ("inertial", parts["inertial"]), ("coriolis", parts["coriolis"]),
                       ("gravity", parts["gravity"]), ("friction", parts["friction"])):
        names += [f"{label}{i + 1}" for i in range(n)]
        cols.append(arr)
    buf = io.StringIO()
    np.savetxt(buf, np.hstack(cols), delimiter=",", header=",".join(names), comments="", fmt="%.10g")
    return buf.getvalue()


def _text(robot, traj, t, q0, qf, parts, ends, args) -> str:
    import numpy as np

    from .cmd_dynamics import inertia_note

    n = robot.dof
    lines = [f"Joint torques of {robot.name} along a cubic rest-to-rest motion, {traj.duration:g} s, "
             f"{t.size} samples (dt = {args.dt:g} s)", f"  {inertia_note(robot)}"]
    if ends:
        lines.append(f"  hand from {_v(ends['start']['position'])} to {_v(ends['end']['position'])} m, "
                     f"IK branch {ends['start']['branch']}"
                     + (f" ({ends['start']['how']})" if ends["start"]["how"] else ""))
    lines.append(f"  q0 = {_v(q0, 'f')}, qf = {_v(qf, 'f')} rad")
    lines.append("")
    fric = bool(np.any(parts["friction"]))
    keys = ["inertial", "coriolis", "gravity"] + (["friction"] if fric else []) + ["total"]
    head = {"inertial": "M q''", "coriolis": "C q'", "gravity": "g", "friction": "friction",
            "total": "tau"}
    lines.append("Peak |torque| per joint (N m, N for prismatic joints) and when it happens:")
    lines.append(f"{'joint':>6}" + "".join(f"{head[k]:>12}" for k in keys) + f"{'at t (s)':>10}")
    for i in range(n):
        row = f"{i + 1:>6}" + "".join(f"{np.abs(parts[k][:, i]).max():>12.5g}" for k in keys)
        row += f"{t[int(np.argmax(np.abs(parts['total'][:, i])))]:>10.3g}"
        lines.append(row)
    lines.append("")
    step = max(1, int(round(0.1 / args.dt))) if t.size > 12 else 1
    lines.append("tau(t) = M q'' + C q' + g" + (" + friction" if fric else "")
                 + f" (every {step * args.dt:g} s; --csv for all samples):")
    lines.append(f"{'t':>6}" + "".join(f"{'tau' + str(i + 1):>11}" for i in range(n))
                 + "   parts of tau1: " + " / ".join(head[k] for k in keys[:-1]))
    for k in range(0, t.size, step):
        row = f"{t[k]:>6.2f}" + "".join(f"{parts['total'][k, i]:>11.5g}" for i in range(n))
        row += "   " + " / ".join(f"{parts[key][k, 0]:.4g}" for key in keys[:-1])
        lines.append(row)
    if (t.size - 1) % step:
        k = t.size - 1
        lines.append(f"{t[k]:>6.2f}" + "".join(f"{parts['total'][k, i]:>11.5g}" for i in range(n)))
    return "\n".join(lines)


def _v(x, style="g") -> str:
    """``(1.3, 2.5)`` for positions (4 significant digits), or 4 decimals for angles (``style="f"``)."""
    return "(" + ", ".join(f"{float(v):.4{style}}" for v in x) + ")"
