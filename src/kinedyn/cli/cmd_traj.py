"""``kinedyn traj``: plan a motion (joint space, Cartesian line or circle) and print or save it."""

from __future__ import annotations

import math

from ._common import (
    BRANCH_HELP,
    UsageError,
    add_endpoint_options,
    add_robot_option,
    check_outputs,
    dumps,
    emit,
    load_robot_warn,
    write_atomic,
)

REPORT_FROM = (1.3, 1.3, 1.3)
REPORT_TO = (2.0, 2.5, 2.5)
# the report's printed cubic (section "Joint-Space Trajectory Planning"), rows a_i0..a_i3
REPORT_COEFFS = ((0.7854, 0.0, 0.3320, -0.2213), (3.1416, 0.0, -14.1372, 9.4248),
                 (2.5102, 0.0, -1.8867, 1.2578))


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "traj", help="plan a motion: joint-space profile, Cartesian line or circle",
        description="Plan a motion and print the IK solutions at both ends, the polynomial "
        "coefficients and the peak joint rates; --csv/--json/--npz write the samples. With no "
        "motion given: the report's cubic from (1.3, 1.3, 1.3) to (2, 2.5, 2.5) in 1 s.")
    add_robot_option(p)
    m = p.add_argument_group("motion (one of)")
    add_endpoint_options(m)
    m.add_argument("--via", action="append", nargs=3, type=float, metavar=("X", "Y", "Z"),
                   help="a hand position to pass between --from and --to (repeat for more; IK on the "
                   "same branch); the motion is a spline through them")
    m.add_argument("--via-q", dest="via_q", action="append", nargs="+", type=float, metavar="Q",
                   help="joint positions to pass between --from-q and --to-q (repeat for more)")
    m.add_argument("--line", nargs="*", type=float, metavar="X",
                   help="Cartesian straight line of the hand: X0 Y0 Z0 X1 Y1 Z1 (or use --from/--to)")
    m.add_argument("--circle", action="store_true", help="Cartesian circle (--center, --radius, --normal)")
    m.add_argument("--center", nargs=3, type=float, metavar=("X", "Y", "Z"), help="circle centre, m")
    m.add_argument("--radius", type=float, help="circle radius, m")
    m.add_argument("--normal", nargs=3, type=float, metavar=("X", "Y", "Z"), default=(0.0, 0.0, 1.0),
                   help="circle plane normal (default 0 0 1); positive sweep turns about it")
    m.add_argument("--start-angle", type=float, default=0.0, help="circle start angle, rad (default 0)")
    m.add_argument("--sweep", type=float, default=2 * math.pi, help="circle sweep, rad (default 2 pi)")
    t = p.add_argument_group("timing")
    t.add_argument("--profile", choices=("cubic", "quintic", "trapezoidal"), default="cubic",
                   help="time profile (default cubic, the report's); through via points, cubic is a C2 "
                   "cubic spline (at rest at both ends) and quintic a quintic blend")
    t.add_argument("--duration", type=float, help="s (default 1; with --vmax/--amax: from the limits; "
                   "with via points: split evenly over the segments)")
    t.add_argument("--durations", nargs="+", type=float, metavar="D",
                   help="with via points: the time of each segment, s (one per segment)")
    t.add_argument("--vmax", nargs="+", type=float, metavar="V",
                   help="joint velocity limits (one or one per joint): scale the motion to them")
    t.add_argument("--amax", nargs="+", type=float, metavar="A", help="joint acceleration limits")
    t.add_argument("--hand-speed", dest="hand_speed", type=float, metavar="V",
                   help="with --line/--circle: the hand's speed limit, m/s: the motion is timed so that its "
                   "peak hand speed is V (or less, when another limit binds)")
    t.add_argument("--hand-acc", dest="hand_acc", type=float, metavar="A",
                   help="with --line/--circle: the hand's acceleration limit, m/s^2 (tangential and normal)")
    t.add_argument("--dt", type=float, default=0.01, help="sample step, s (default 0.01)")
    p.add_argument("--branch", help=BRANCH_HELP)
    o = p.add_argument_group("output")
    o.add_argument("--csv", metavar="FILE", help="write t, q, q', q'', hand x y z as CSV ('-': stdout)")
    o.add_argument("--json", metavar="FILE", nargs="?", const="-",
                   help="write everything as JSON (no FILE: to stdout instead of the text)")
    o.add_argument("--npz", metavar="FILE", help="write the arrays as a numpy .npz file")
    o.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.set_defaults(run=run)


# --------------------------------------------------------------------------------------- run
def run(args) -> int:
    import sys

    import numpy as np

    robot = load_robot_warn(args)
    _check_outputs(args)
    plan = _plan(args, robot)  # a PathError (point or path out of reach) ends with exit 1
    traj = plan["traj"]
    for w in getattr(traj, "warnings", ()):
        print(f"kinedyn: warning: {' '.join(str(w).split())}", file=sys.stderr)
    t = traj.time_grid(args.dt)
    q, qd, qdd = traj.sample(t)
    from ..kinematics import tool_position

    hand = tool_position(robot, q)
    plan.update(t=t, q=q, qd=qd, qdd=qdd, hand=hand)
    to_stdout = args.json == "-" or args.csv == "-"
    if args.csv:
        emit(args.csv, _csv(plan, robot.dof), args.force)
    if args.json:
        emit(args.json, dumps(_json(plan, args)) + "\n", args.force)
    if args.npz:
        import io

        buf = io.BytesIO()
        np.savez(buf, t=t, q=q, qd=qd, qdd=qdd, hand=hand)
        write_atomic(args.npz, buf.getvalue(), args.force)
    if not to_stdout:
        print(_text(plan, args, robot))
        for name in ("csv", "json", "npz"):
            if getattr(args, name):
                print(f"wrote {getattr(args, name)} ({t.size} samples)")
    return 0


def _check_outputs(args):
    if args.npz == "-":
        raise UsageError("--npz needs a file name")
    check_outputs(args, ("csv", "json", "npz"))
    if not (math.isfinite(args.dt) and args.dt > 0):
        raise UsageError(f"--dt must be a step > 0 s, got {args.dt}")
    if args.duration is not None and not (math.isfinite(args.duration) and args.duration > 0):
        raise UsageError(f"--duration must be > 0 s, got {args.duration}")
    if args.durations is not None:
        if not (args.via or args.via_q):
            raise UsageError("--durations times the segments between via points; give --via or --via-q")
        if args.duration is not None:
            raise UsageError("give --duration (split evenly) or --durations (one per segment), not both")
        if any(not (math.isfinite(d) and d > 0) for d in args.durations):
            raise UsageError(f"--durations must all be > 0 s, got {args.durations}")




# -------------------------------------------------------------------------------- planning
def _plan(args, robot):
    cart = args.line is not None or args.circle
    joint_q = args.from_q is not None or args.to_q is not None
    if cart and joint_q:
        raise UsageError("--from-q/--to-q plan in joint space; they do not go with --line or --circle")
    if args.line is not None and args.circle:
        raise UsageError("give one of --line and --circle")
    if args.via and args.via_q:
        raise UsageError("give --via (hand positions) or --via-q (joint positions), not both")
    if (args.via or args.via_q) and cart:
        raise UsageError("via points make a joint-space spline; they do not go with --line or --circle")
    if args.via_q and not joint_q:
        raise UsageError("--via-q goes with --from-q and --to-q (for hand positions use --via)")
    if args.via and joint_q:
        raise UsageError("--via takes hand positions, between --from and --to; with --from-q/--to-q use --via-q")
    if args.circle or args.line is not None:
        return _plan_cartesian(args, robot)
    if joint_q:
        if args.from_q is None or args.to_q is None:
            raise UsageError("--from-q and --to-q go together")
        if args.start or args.end:
            raise UsageError("give --from/--to (hand positions) or --from-q/--to-q, not both")
        if args.via_q:
            return _plan_via(args, robot, [args.from_q, *args.via_q, args.to_q], None)
        return _plan_joint(args, robot, args.from_q, args.to_q, None)
    start = tuple(args.start) if args.start else (REPORT_FROM if args.end is None else None)
    end = tuple(args.end) if args.end else (REPORT_TO if args.start is None else None)
    if start is None or end is None:
        raise UsageError("--from and --to go together")
    ends = _ik_ends(robot, start, end, args.branch)
    if args.via:
        return _plan_via(args, robot, None, ends)
    return _plan_joint(args, robot, ends["start"]["q"], ends["end"]["q"], ends)


def _plan_via(args, robot, points_q, ends):
    """A spline (cubic profile) or quintic blend (quintic) through the via points; hand via
    points are solved by IK on the branch of the ends, each next to the previous solution."""
    import numpy as np

    from ..trajectory import PathError, quintic_blend, scale_to_limits, spline

    if args.profile == "trapezoidal":
        raise UsageError("--profile trapezoidal is a single segment; through via points use cubic (a spline) "
                         "or quintic (a quintic blend)")
    n = robot.dof
    if points_q is None:

        from ..kinematics import nearest_turn

        label = ends["start"]["branch"]
        rows = [np.asarray(ends["start"]["q"], float)]
        for i, p in enumerate(args.via, 1):
            sol = solve_point(robot, p, rows[-1])
            where = f"via point {i} ({', '.join(f'{x:g}' for x in p)})"
            if not bool(sol.reachable) or not sol.valid.any():
                why = sol.reason if sol.reason else "no solution within the joint limits"
                raise PathError(f"{where} cannot be reached: {why}", position=p, reason="unreachable")
            if sol.method == "numeric":
                q, ok = sol.nearest(rows[-1])
            else:
                q, ok = sol.branch(label)
            if not bool(ok):
                raise PathError(f"{where} has no solution on branch {label}", position=p, reason="branch")
            rows.append(nearest_turn(robot, q, rows[-1]))  # each point the short way from the last
        rows.append(nearest_turn(robot, ends["end"]["q"], rows[-1]))
        pts = np.array(rows)
    else:
        for k, q in enumerate(points_q):
            name = "--from-q" if k == 0 else "--to-q" if k == len(points_q) - 1 else f"--via-q of via point {k}"
            if len(q) != n:
                raise UsageError(f"{name} needs {n} values for this {n}-joint robot, got {len(q)}")
        pts = np.array(points_q, dtype=float)
    segments = pts.shape[0] - 1
    if args.durations is not None:
        if len(args.durations) != segments:
            raise UsageError(f"--durations needs {segments} values (one per segment), got {len(args.durations)}")
        durations = np.asarray(args.durations, float)
    else:
        durations = np.full(segments, (1.0 if args.duration is None else args.duration) / segments)
    traj = (spline(pts, durations=durations) if args.profile == "cubic" else quintic_blend(pts, durations=durations))
    vmax, amax = _limits(args)
    if vmax is not None or amax is not None:
        traj = scale_to_limits(traj, vmax=vmax, amax=amax)
    return {"traj": traj, "kind": "via", "ends": ends, "points_q": pts, "q0": pts[0], "qf": pts[-1]}


def _limits(args):
    cartesian = args.line is not None or args.circle
    for name, v in (("--hand-speed", args.hand_speed), ("--hand-acc", args.hand_acc)):
        if v is not None:
            if not cartesian:
                raise UsageError(f"{name} limits the hand along --line or --circle; for joint motions use "
                                 "--vmax/--amax")
            if not (math.isfinite(v) and v > 0):
                raise UsageError(f"{name} must be > 0, got {v}")
            if args.duration is not None:
                raise UsageError(f"--duration fixes the time and {name} chooses it from the limit: give one or "
                                 "the other")
    timed = args.duration is not None or args.durations is not None
    trapezoid = args.profile == "trapezoidal" and not (args.via or args.via_q or args.line is not None or args.circle)
    if timed and (args.vmax is not None or args.amax is not None) and not trapezoid:
        raise UsageError("--duration/--durations fix the time and --vmax/--amax choose it from the limits: give one "
                         "or the other (a trapezoidal profile takes both: its blends then respect the limits)")
    return (None if args.vmax is None else _lim(args.vmax, "--vmax"),
            None if args.amax is None else _lim(args.amax, "--amax"))


def _lim(vals, name):
    if any(not (math.isfinite(v) and v > 0) for v in vals):
        raise UsageError(f"{name} values must be > 0, got {vals}")
    return vals[0] if len(vals) == 1 else vals


def _plan_joint(args, robot, q0, qf, ends):
    import numpy as np

    from ..trajectory import cubic, quintic, scale_to_limits, trapezoidal

    n = robot.dof
    for name, q in (("--from-q", q0), ("--to-q", qf)):
        if len(q) != n:
            raise UsageError(f"{name} needs {n} values for this {n}-joint robot, got {len(q)}")
    vmax, amax = _limits(args)
    T = args.duration
    if args.profile == "trapezoidal" and T is None and vmax is not None and amax is not None:
        traj = trapezoidal(q0, qf, vmax=vmax, amax=amax)
    else:
        T = 1.0 if T is None else T
        if args.profile == "trapezoidal":
            traj = trapezoidal(q0, qf, T, vmax=vmax, amax=amax) if args.duration else trapezoidal(q0, qf, T)
        else:
            traj = (cubic if args.profile == "cubic" else quintic)(q0, qf, T)
            if (vmax is not None or amax is not None) and np.any(np.asarray(qf) != np.asarray(q0)):
                traj = scale_to_limits(traj, vmax=vmax, amax=amax)
    return {"traj": traj, "kind": "joint", "ends": ends, "q0": np.asarray(q0, float),
            "qf": np.asarray(qf, float)}


def solve_point(robot, p, near=None):
    """Every IK solution for the hand position ``p``, those outside the joint limits made invalid
    (their angles first moved by whole turns into the limits where that is possible)."""
    import numpy as np

    from ..kinematics import ik

    sol = ik(robot, p, q0=near)
    if not np.all(np.isinf(robot.joint_limits)):
        sol = sol.within_limits()
    return sol


def _ik_ends(robot, start, end, branch):
    """IK at both ends on one branch (closed form) or, for a numerically solved arm, the end
    solution nearest the start; the end angles whole turns from their IK values where that is the
    short way (within the limits)."""
    import numpy as np

    from ..kinematics import nearest_turn
    from ..trajectory.cartesian import PathError

    out = {}
    label = branch
    for key, p in (("start", start), ("end", end)):
        near = None if key == "start" or label is not None else np.asarray(out["start"]["q"])
        sol = solve_point(robot, p, near)
        where = f"the {key} point ({', '.join(f'{x:g}' for x in p)})"
        if not bool(sol.reachable) or not sol.valid.any():
            why = sol.reason if sol.reason else "no solution within the joint limits"
            raise PathError(f"{where} cannot be reached: {why}", position=p, reason="unreachable")
        if sol.method == "numeric":
            if branch is not None:
                raise UsageError(f"--branch picks a closed-form IK branch; {robot.name}'s IK for a hand position is "
                                 "numeric (labels 'solution k' differ from point to point): leave --branch out, "
                                 "the end is solved nearest the start")
            if key == "start":
                k = int(np.flatnonzero(sol.valid)[0])
                q, how = sol.q[k], "the first solution found"
            else:
                q, _ = sol.nearest(out["start"]["q"])
                how = "the solution nearest the start"
            lab = sol.branches[int(np.argmin(np.abs(np.asarray(sol.q) - q).max(-1)))]
        else:
            how = ""
            if label is None:
                from ..report.compute import report_branch

                label, matched = report_branch(robot, sol, p)
                how = "the report's: q3 > 0, theta1 = atan2(y, x)" if matched else "the first valid branch"
            if label not in sol.branches:
                raise UsageError(f"--branch must be one of {', '.join(sol.branches)}, got {label!r}")
            q, ok = sol.branch(label)
            if not ok:
                raise PathError(f"branch {label} has no solution at {where}"
                                + (f": {sol.reason}" if sol.reason else " within the joint limits"), position=p,
                                reason="branch")
            lab = label
        out[key] = {"position": list(p), "q": np.asarray(q, dtype=float).tolist(), "solutions": sol, "branch": lab,
                    "how": how}
    # the motion goes the short way: the end angles whole turns from their IK values if need be
    out["end"]["q"] = nearest_turn(robot, out["end"]["q"], out["start"]["q"]).tolist()
    return out


def _plan_cartesian(args, robot):
    import numpy as np

    from ..report.compute import default_branch
    from ..trajectory import cartesian_arc, cartesian_line, hand_limited_duration, limit_factor

    vmax, amax = _limits(args)
    hand = args.hand_speed is not None or args.hand_acc is not None
    branch = args.branch
    if args.circle:
        if args.center is None or args.radius is None:
            raise UsageError("--circle needs --center X Y Z and --radius R")
        if args.start or args.end:
            raise UsageError("--from/--to do not go with --circle")
        length, radius = abs(args.radius * args.sweep), args.radius
    else:
        if len(args.line) == 6:
            a, b = args.line[:3], args.line[3:]
            if args.start or args.end:
                raise UsageError("give the line as --line X0 Y0 Z0 X1 Y1 Z1 or with --from/--to, not both")
        elif len(args.line) == 0:
            if not (args.start and args.end):
                raise UsageError("--line needs six numbers or --from and --to")
            a, b = args.start, args.end
        else:
            raise UsageError(f"--line takes six numbers X0 Y0 Z0 X1 Y1 Z1, got {len(args.line)}")
        length, radius = float(np.linalg.norm(np.subtract(b, a))), None
    T = 1.0 if args.duration is None else args.duration
    if hand:  # timed from the hand's limits before any IK, so that every reported time is the motion's own
        if length == 0:
            raise UsageError("the hand does not move along this path: --hand-speed/--hand-acc cannot time it")
        T = hand_limited_duration(length, args.profile, args.hand_speed, args.hand_acc, radius)
    if args.circle:
        if branch is None:
            branch = default_branch(robot, _arc_start(args))
        traj = cartesian_arc(robot, args.center, args.radius, args.normal, T, args.start_angle,
                             args.sweep, profile=args.profile, branch=branch)
    else:
        if branch is None:
            branch = default_branch(robot, a)
        traj = cartesian_line(robot, a, b, T, profile=args.profile, branch=branch)
    if vmax is not None or amax is not None:
        k = limit_factor(traj, vmax=vmax, amax=amax)
        if k > 1.0 or not hand:  # with hand limits too, the slower of the two decides
            traj = traj.scaled(k)
    return {"traj": traj, "kind": "arc" if args.circle else "line", "ends": None}


def _arc_start(args):
    import numpy as np

    from ..trajectory.cartesian import plane_basis

    _, e1, e2 = plane_basis(args.normal)
    a = args.start_angle
    return np.asarray(args.center) + args.radius * (math.cos(a) * e1 + math.sin(a) * e2)


# ---------------------------------------------------------------------------------- output
def _fmtv(v, digits=4):
    return "(" + ", ".join(f"{x:.{digits}f}" for x in v) + ")"


def _text(plan, args, robot) -> str:
    import numpy as np

    traj = plan["traj"]
    n = robot.dof
    t = plan["t"]
    lines = []
    kind = plan["kind"]
    title = {"joint": "Joint-space", "via": "Via-point", "line": "Cartesian line", "arc": "Cartesian arc"}[kind]
    profile = {"cubic": "C2 cubic spline", "quintic": "quintic blend"}[args.profile] if kind == "via" else \
        f"{args.profile} profile"
    lines.append(f"{title} motion, {profile}, {robot.name}: duration "
                 f"{traj.duration:.6g} s, rest to rest, {t.size} samples (dt = {args.dt:g} s)")
    ends = plan.get("ends")
    if ends:
        for key in ("start", "end"):
            e = ends[key]
            sol = e["solutions"]
            lines.append("")
            lines.append(f"IK at the {key} {_fmtv(e['position'], 4)} m: chosen branch {e['branch']}"
                         + (f" ({e['how']})" if e["how"] else ""))
            for i, lab in enumerate(sol.branches):
                mark = "->" if lab == e["branch"] else "  "
                state = "" if sol.valid[i] else "   (not valid)"
                lines.append(f"  {mark} {lab:<11} q = {_fmtv(sol.q[i])} rad{state}")
            chosen = np.asarray(sol.branch(e["branch"])[0], dtype=float)
            if not np.allclose(chosen, e["q"], rtol=0, atol=1e-12):
                lines.append(f"     the motion ends at q = {_fmtv(e['q'])} rad: the same pose, whole turns "
                             "from the IK angles, so that no joint swings the long way round")
    elif kind == "joint":
        lines.append(f"q0 = {_fmtv(plan['q0'])}, qf = {_fmtv(plan['qf'])}")
    if kind == "via":
        lines.append("")
        lines.append("Via points (joint positions, rad) and when they are passed")
        for k, (q, tk) in enumerate(zip(plan["points_q"], traj.times, strict=True)):
            name = "start" if k == 0 else "end" if k == len(traj.times) - 1 else f"via {k}"
            lines.append(f"  {name:<7} t = {tk:8.4f} s   q = {_fmtv(q)}")
    elif kind != "joint":
        p0, _, _ = traj.sample_path(0.0)
        p1, _, _ = traj.sample_path(traj.duration)
        lines.append(f"hand from {_fmtv(p0)} to {_fmtv(p1)} m, path length {traj.path.length:.6g} m, "
                     f"IK branch {traj.branch} kept all along (unwrapped, no 2 pi jumps)")
        if kind == "arc":
            pa = traj.path
            lines.append(f"circle: centre {_fmtv(pa.center)} m, radius {pa.radius:g} m, normal "
                         f"{_fmtv(pa.normal)}, start angle {pa.start_angle:g} rad, sweep {pa.sweep:.6g} rad")
        lines.append(f"q(0) = {_fmtv(plan['q'][0])}, q(T) = {_fmtv(plan['q'][-1])} rad")
        v, a = traj.hand_peaks()
        lines.append(f"hand: peak speed {v:.6g} m/s, peak acceleration {a:.6g} m/s^2")
        lines.append("joint rates from the Jacobian: J_v q' = p', J_v q'' = p'' - J_v' q' (exact)")
    coeffs = getattr(traj, "coefficients", None)
    if kind == "joint" and getattr(traj, "kind", "") in ("cubic", "quintic"):
        d = coeffs.shape[1]
        lines.append("")
        powers = " + ".join(f"a_i{k} t^{k}" if k > 1 else (f"a_i{k} t" if k else f"a_i{k}")
                            for k in range(d))
        lines.append(f"Coefficients, q_i(t) = {powers}  (t in s)")
        lines.append("  joint" + "".join(f"{'a_i' + str(k):>11}" for k in range(d)))
        for i in range(n):
            lines.append(f"  {i + 1:>5}" + "".join(f"{c:>11.4f}" for c in coeffs[i]))
        if _is_report_case(plan, args, robot):
            lines.append("")
            lines.append("The original report's coefficients beside ours (the report's Cramer's "
                         "rule for theta2 is singular, so its joint 2 is wrong):")
            lines.append("  joint   source" + "".join(f"{'a_i' + str(k):>11}" for k in range(4)))
            for i in range(n):
                for src, row in (("report", REPORT_COEFFS[i]), ("kinedyn", coeffs[i])):
                    lines.append(f"  {i + 1:>5}   {src:<7}" + "".join(f"{c:>11.4f}" for c in row))
            lines.append("  joints 1 and 3 agree; joint 2 is -2.6642 + 1.7726 t^2 - 1.1817 t^3, "
                         "not 3.1416 - 14.1372 t^2 + 9.4248 t^3")
    elif kind == "joint":
        if getattr(traj, "kind", "") == "trapezoidal":
            lines.append("")
            lines.append("  joint  cruise q'   blend acc   blend time [s]")
            for i in range(n):
                lines.append(f"  {i + 1:>5} {traj.cruise_velocity[i]:>10.4f} {traj.acceleration[i]:>11.4f}"
                             f" {traj.blend_time[i]:>12.4f}")
    pv, tv = traj.peaks(1)
    pa, ta = traj.peaks(2)
    lines.append("")
    unit = "rad" if np.all(robot.revolute) else "rad or m"
    how = "exact" if kind in ("joint", "via") else "sampled, then refined"
    lines.append(f"Peaks over the motion ({unit}/s, {unit}/s^2; {how}; with the time they occur)")
    lines.append("  joint     max |q'|     at t     max |q''|     at t")
    for i in range(n):
        lines.append(f"  {i + 1:>5} {pv[i]:>12.4f} {tv[i]:>8.3f} {pa[i]:>13.4f} {ta[i]:>8.3f}")
    return "\n".join(lines)


def _is_report_case(plan, args, robot) -> bool:
    ends = plan.get("ends")
    return (args.robot is None and ends is not None and args.profile == "cubic"
            and tuple(ends["start"]["position"]) == REPORT_FROM
            and tuple(ends["end"]["position"]) == REPORT_TO
            and abs(plan["traj"].duration - 1.0) < 1e-12)


def _csv(plan, n) -> str:
    import io

    import numpy as np

    cols = (["t"] + [f"q{i + 1}" for i in range(n)] + [f"qd{i + 1}" for i in range(n)]
            + [f"qdd{i + 1}" for i in range(n)] + ["x", "y", "z"])
    data = np.column_stack([plan["t"], plan["q"], plan["qd"], plan["qdd"], plan["hand"]])
    buf = io.StringIO()
    np.savetxt(buf, data, delimiter=",", header=",".join(cols), comments="", fmt="%.10g")
    return buf.getvalue()


def _json(plan, args) -> dict:
    traj = plan["traj"]
    out = {"motion": plan["kind"], "profile": args.profile, "duration": traj.duration, "dt": args.dt}
    ends = plan.get("ends")
    if ends:
        out["branch"] = ends["start"]["branch"]
        for key in ("start", "end"):
            sol = ends[key]["solutions"]
            out[key] = {"position": ends[key]["position"], "q": ends[key]["q"],
                        "solutions": {lab: {"q": sol.q[i], "valid": bool(sol.valid[i])}
                                      for i, lab in enumerate(sol.branches)}}
    if plan["kind"] in ("line", "arc"):
        out["branch"] = traj.branch
        out["peak_hand_speed"], out["peak_hand_acceleration"] = traj.hand_peaks()
        out["warnings"] = [str(w) for w in traj.warnings]
    if plan["kind"] == "joint" and getattr(traj, "kind", "") in ("cubic", "quintic"):
        out["coefficients"] = traj.coefficients
    if plan["kind"] == "via":
        out["profile"] = traj.kind
        out["via"] = {"q": plan["points_q"], "t": traj.times}
    out["peak_velocity"] = traj.peaks(1)[0]
    out["peak_acceleration"] = traj.peaks(2)[0]
    out.update(t=plan["t"], q=plan["q"], qd=plan["qd"], qdd=plan["qdd"], hand=plan["hand"])
    return out
