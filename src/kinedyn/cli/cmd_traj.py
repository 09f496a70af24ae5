"""``kinedyn traj``: plan a motion (joint space, Cartesian line or circle) and print or save it."""

from __future__ import annotations

from ._common import (
    UsageError,
    add_output_option,
    add_robot_option,
    check_outputs,
    csv_text,
    dumps,
    emit,
    load_robot_warn,
    output_formats,
    printable,
    write_atomic,
)
from ._motion import _SILENT, add_motion_options, check_timing, is_report_motion, plan_from_args, warning_lines
from ._progress import Progress
from ._units import JSON_ANGLE_UNIT, add_motion_deg_option, joint_unit, rpy_shown, shown


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "traj", help="plan a motion: joint-space profile, Cartesian line or circle",
        description="Plan a motion and print the IK solutions at both ends, the polynomial "
        "coefficients and the peak joint rates; --csv/--json/--npz write the samples. With no "
        "motion given: the report's cubic from (1.3, 1.3, 1.3) to (2, 2.5, 2.5) in 1 s.")
    add_robot_option(p)
    add_motion_options(p)
    add_motion_deg_option(p)
    o = p.add_argument_group("output")
    o.add_argument("--csv", metavar="FILE", help="write t, q, q', q'', hand x y z as CSV ('-': stdout; SI units; "
                   "columns t, q1.., qd1.., qdd1.., x, y, z)")
    o.add_argument("--json", metavar="FILE", nargs="?", const="-",
                   help="write everything as JSON (no FILE: to stdout instead of the text; SI)")
    o.add_argument("--npz", metavar="FILE", help="write the arrays as a numpy .npz file")
    add_output_option(o, ("csv", "json", "npz"))
    o.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.set_defaults(run=run)


# --------------------------------------------------------------------------------------- run
def run(args) -> int:
    import sys

    import numpy as np


    robot = load_robot_warn(args)
    output_formats(args, ("csv", "json", "npz"))  # -o FILE.csv is --csv FILE.csv
    if args.npz == "-":
        raise UsageError("--npz needs a file name")
    check_outputs(args, ("csv", "json", "npz"))
    check_timing(args)
    plan = plan_from_args(args, robot)  # a PathError (point or path out of reach) ends with exit 1
    for line in warning_lines(plan, bool(args.deg)):
        print(line, file=sys.stderr)
    t, q, qd, qdd = plan.sample(args.dt)
    from ..kinematics import tool_position

    hand = tool_position(robot, q)
    samples = {"t": t, "q": q, "qd": qd, "qdd": qdd, "hand": hand}
    to_stdout = args.json == "-" or args.csv == "-"
    if args.csv:  # a progress line on a terminal when a long motion takes a while to write
        with Progress(f"writing {printable(args.csv)}") as show:
            emit(args.csv, _csv(samples, robot.dof, show), args.force)
    if args.json:
        with Progress(f"writing {printable(args.json)}") as show:
            emit(args.json, dumps(_json(plan, samples, args), progress=show) + "\n", args.force)
    if args.npz:
        import io

        buf = io.BytesIO()
        np.savez(buf, **samples)
        write_atomic(args.npz, buf.getvalue(), args.force)
    if not to_stdout:
        print(_text(plan, samples, args, robot))
        for name in ("csv", "json", "npz"):
            if getattr(args, name):
                print(f"wrote {getattr(args, name)} ({t.size} samples)")
    return 0


# ---------------------------------------------------------------------------------- output
def _fmtv(v, digits=4):
    """``(0.2500, 0.0000, 0.0800)``: fixed decimals, a value that rounds to zero without its sign."""
    return "(" + ", ".join(f"{round(float(x), digits) + 0.0:.{digits}f}" for x in v) + ")"


_TITLES = {"joint": "Joint-space", "via": "Via-point", "line": "Cartesian line", "circle": "Cartesian arc"}


def _hand_ends(plan):
    """The start and end waypoints when both were solved by IK (joint-space motions between hand points)."""
    if plan.kind in ("joint", "via") and plan.start.solutions is not None and plan.end.solutions is not None:
        return {"start": plan.start, "end": plan.end}
    return None


def _text(plan, samples, args, robot) -> str:
    import math

    import numpy as np

    from ..planning import REPORT_COEFFS

    traj = plan.trajectory
    n = robot.dof
    t = samples["t"]
    deg = args.deg
    qu = joint_unit(robot, deg)  # the printed unit of joint values

    def qv(q):  # joint values (SI) as printed
        return _fmtv(shown(robot, q, deg))

    lines = []
    kind = plan.kind
    profile = {"cubic": "C2 cubic spline", "quintic": "quintic blend"}[plan.profile] if kind == "via" else \
        f"{plan.profile} profile"
    lines.append(f"{_TITLES[kind]} motion, {profile}, {robot.name}: duration "
                 f"{traj.duration:.6g} s, rest to rest, {t.size} samples (dt = {args.dt:g} s)")
    ends = _hand_ends(plan)
    if ends:
        for key in ("start", "end"):
            e = ends[key]
            sol = e.solutions
            lines.append("")
            if e.family:  # a continuum of solutions: the one the policy took, and why
                lines.append(f"IK at the {key} {_fmtv(e.position, 4)} m: {e.how}")
                lines.append(f"  -> q = {qv(e.q)} {qu}")
                continue
            tilt = (f", tool pitch {math.degrees(e.pitch) if deg else e.pitch:.6g} {'deg' if deg else 'rad'}"
                    if e.pitch is not None else "")
            if e.orientation is not None:   # a tool pose: its roll, pitch, yaw as the options take them
                tilt = f", rpy {_fmtv(_typed_rpy(args, key) or _rpy(e.orientation, deg), 4)} {'deg' if deg else 'rad'}"
            lines.append(f"IK at the {key} {_fmtv(e.position, 4)} m{tilt}: chosen branch {e.branch}"
                         + (f" ({e.how})" if e.how not in _SILENT else ""))
            width = max(11, *(len(lab) for lab in sol.branches))
            for i, lab in enumerate(sol.branches):
                mark = "->" if lab == e.branch else "  "
                state = "" if sol.valid[i] else "   (not valid)"
                lines.append(f"  {mark} {lab:<{width}} q = {qv(sol.q[i])} {qu}{state}")
            chosen = np.asarray(sol.branch(e.branch)[0], dtype=float)
            if not np.allclose(chosen, e.q, rtol=0, atol=1e-12):
                lines.append(f"     the motion ends at q = {qv(e.q)} {qu}: the same pose, whole turns "
                             "from the IK angles, so that no joint swings the long way round")
    elif kind == "joint":
        lines.append(f"q0 = {qv(plan.q0)}, qf = {qv(plan.qf)} {qu}")
    if kind == "via":
        lines.append("")
        lines.append(f"Via points (joint positions, {qu}) and when they are passed")
        for k, (q, tk) in enumerate(zip(plan.points_q, traj.times, strict=True)):
            name = "start" if k == 0 else "end" if k == len(traj.times) - 1 else f"via {k}"
            lines.append(f"  {name:<7} t = {tk:8.4f} s   q = {qv(q)}")
    elif kind != "joint":
        p0, _, _ = traj.sample_path(0.0)
        p1, _, _ = traj.sample_path(traj.duration)
        given = "start_q" in plan.branch_reason  # a --line from --from-q
        kept = (("joints continued numerically from --from-q" if given else
                 "joints continued numerically from the start's solution nearest the rest pose")
                if getattr(traj.task, "numeric", False) else
                f"IK branch {traj.branch}{' (that of --from-q)' if given else ''} kept all along (unwrapped, "
                "no 2 pi jumps)")
        lines.append(f"hand from {_fmtv(p0)} to {_fmtv(p1)} m, path length {traj.path.length:.6g} m, {kept}")
        if kind == "circle":
            pa = traj.path
            au = "deg" if deg else "rad"
            start, sweep = (np.degrees([pa.start_angle, pa.sweep]) if deg else (pa.start_angle, pa.sweep))
            lines.append(f"circle: centre {_fmtv(pa.center)} m, radius {pa.radius:g} m, normal "
                         f"{_fmtv(pa.normal)}, start angle {start:g} {au}, sweep {sweep:.6g} {au}")
        lines.append(f"q(0) = {qv(samples['q'][0])}, q(T) = {qv(samples['q'][-1])} {qu}")
        v, a = traj.hand_peaks()
        lines.append(f"hand: peak speed {v:.6g} m/s, peak acceleration {a:.6g} m/s^2")
        if getattr(traj.task, "kind", "position") == "pose":
            lines.extend(_orientation_lines(traj, deg, (getattr(args, "rpy", None), getattr(args, "to_rpy", None))))
        elif traj.task.kind == "pitch":
            lines.extend(_pitch_lines(traj, deg))
        else:
            lines.append("joint rates from the Jacobian: J_v q' = p', J_v q'' = p'' - J_v' q' (exact)")
    coeffs = getattr(traj, "coefficients", None)
    if kind == "joint" and getattr(traj, "kind", "") in ("cubic", "quintic"):
        coeffs = shown(robot, coeffs.T, deg).T  # (n, d): each joint's in its printed unit
        d = coeffs.shape[1]
        lines.append("")
        powers = " + ".join(f"a_i{k} t^{k}" if k > 1 else (f"a_i{k} t" if k else f"a_i{k}")
                            for k in range(d))
        lines.append(f"Coefficients, q_i(t) = {powers}  (t in s, q in {qu})")
        lines.append("  joint" + "".join(f"{'a_i' + str(k):>11}" for k in range(d)))
        for i in range(n):
            lines.append(f"  {i + 1:>5}" + "".join(f"{c:>11.4f}" for c in coeffs[i]))
        if is_report_motion(args, plan):
            lines.append("")
            lines.append("The original report's coefficients beside ours (the report's Cramer's "
                         "rule for theta2 is singular, so its joint 2 is wrong):")
            lines.append("  joint   source" + "".join(f"{'a_i' + str(k):>11}" for k in range(4)))
            report = shown(robot, np.asarray(REPORT_COEFFS, dtype=float).T, deg).T
            for i in range(n):
                for src, row in (("report", report[i]), ("kinedyn", coeffs[i])):
                    lines.append(f"  {i + 1:>5}   {src:<7}" + "".join(f"{c:>11.4f}" for c in row))
            lines.append("  joints 1 and 3 agree; joint 2 is -2.6642 + 1.7726 t^2 - 1.1817 t^3, "
                         "not 3.1416 - 14.1372 t^2 + 9.4248 t^3" + (" (in rad)" if deg else ""))
    elif kind == "joint":
        if getattr(traj, "kind", "") == "trapezoidal":
            lines.append("")
            lines.append(f"  joint  cruise q'   blend acc   blend time [s]   ({joint_unit(robot, deg, 1)}, "
                         f"{joint_unit(robot, deg, 2)})")
            cruise, acc = shown(robot, traj.cruise_velocity, deg), shown(robot, traj.acceleration, deg)
            for i in range(n):
                lines.append(f"  {i + 1:>5} {cruise[i]:>10.4f} {acc[i]:>11.4f}"
                             f" {traj.blend_time[i]:>12.4f}")
    pv, tv = traj.peaks(1)
    pa, ta = traj.peaks(2)
    pv, pa = shown(robot, pv, deg), shown(robot, pa, deg)
    lines.append("")
    how = "exact" if kind in ("joint", "via") else "sampled, then refined"
    lines.append(f"Peaks over the motion ({joint_unit(robot, deg, 1)}, {joint_unit(robot, deg, 2)}; {how}; "
                 "with the time they occur)")
    lines.append("  joint     max |q'|     at t     max |q''|     at t")
    def at(peak, time):  # a joint that does not move has no time of its peak
        return f"{time:>8.3f}" if round(float(peak), 4) != 0 else f"{'-':>8}"

    for i in range(n):
        lines.append(f"  {i + 1:>5} {pv[i] + 0.0:>12.4f} {at(pv[i], tv[i])} {pa[i] + 0.0:>13.4f} {at(pa[i], ta[i])}")
    return "\n".join(lines)


def _csv(samples, n, progress=None) -> str:
    """t, q1.., qd1.., qdd1.., x, y, z (SI; the scheme of :mod:`kinedyn.io.columns`)."""
    import numpy as np

    from ..io.columns import motion_columns

    names, cols = motion_columns(n, t=samples["t"], q=samples["q"], qd=samples["qd"], qdd=samples["qdd"],
                                 hand=samples["hand"])
    return csv_text(np.column_stack(cols), names, progress)


def _json(plan, samples, args) -> dict:
    traj = plan.trajectory
    kind = "arc" if plan.kind == "circle" else plan.kind
    out = {**JSON_ANGLE_UNIT, "motion": kind, "profile": plan.profile, "duration": traj.duration, "dt": args.dt}
    ends = _hand_ends(plan)
    if ends:
        out["branch"] = ends["start"].branch
        for key in ("start", "end"):
            e = ends[key]
            sol = e.solutions
            out[key] = {"position": list(e.position), "q": e.q, "family": e.family, "how": e.how, "pitch": e.pitch,
                        "solutions": {lab: {"q": sol.q[i], "valid": bool(sol.valid[i])}
                                      for i, lab in enumerate(sol.branches)}}
            if e.orientation is not None:   # a tool pose: its orientation, roll, pitch, yaw in rad (SI)
                out[key]["rpy"] = list(_rpy(e.orientation, False))
    if plan.kind in ("line", "circle"):
        out["branch"] = traj.branch
        out["peak_hand_speed"], out["peak_hand_acceleration"] = traj.hand_peaks()
    if plan.kind == "joint" and getattr(traj, "kind", "") in ("cubic", "quintic"):
        out["coefficients"] = traj.coefficients
    if plan.kind == "via":
        out["profile"] = traj.kind
        out["via"] = {"q": plan.points_q, "t": traj.times}
    out["warnings"] = list(plan.warnings)
    out["peak_velocity"] = traj.peaks(1)[0]
    out["peak_acceleration"] = traj.peaks(2)[0]
    out.update(samples)
    return out


def _typed_rpy(args, key):
    """The roll, pitch, yaw of a tool pose at the motion's ``key`` ("start", "end") as typed (--rpy, --to-rpy; the
    end's is --rpy's without --to-rpy), so that 3.1416 is not echoed as the wrapped -3.1416; None if not typed."""
    rpy, to_rpy = getattr(args, "rpy", None), getattr(args, "to_rpy", None)
    return rpy if key == "start" or to_rpy is None else to_rpy


def _rpy(R, deg):
    """Roll, pitch, yaw (URDF fixed axes) of the rotation ``R`` (3, 3), in degrees with ``deg``."""
    import math

    from ..transforms import matrix_to_rpy

    return [math.degrees(x) if deg else float(x) for x in matrix_to_rpy(R)]


def _rpy_text(R, deg, typed=None):
    """``(3.1416, 0, 0)``: the roll, pitch, yaw ``typed`` (in the command's unit) where given, else the rotation
    ``R``'s (3, 3), a half turn as +pi; 4 decimals at most, no -0."""
    from ..transforms import matrix_to_rpy

    r = typed if typed is not None else rpy_shown(matrix_to_rpy(R), deg, 4)
    return "(" + ", ".join(f"{round(float(x), 4) + 0.0:g}" for x in r) + ")"


def _orientation_lines(traj, deg=False, typed=(None, None)):
    """A path that holds the tool pose: the tool orientation at both ends (the slerp between them), how
    the joints were chosen (numeric continuation) and how the joint rates were found; angles in
    degrees with ``deg``. The ends' roll, pitch, yaw are those ``typed`` (--rpy, --to-rpy, in the command's
    unit: 3.1416 stays 3.1416, not the -3.1416 the matrix gives back) where given, else the matrix's."""
    import math

    sl = traj.task.orientation
    au, angle = ("deg", math.degrees(sl.angle)) if deg else ("rad", sl.angle)

    start, end = typed
    r0 = _rpy_text(sl.start, deg, start)
    r1 = _rpy_text(sl.end, deg, end if end is not None else start if sl.angle == 0.0 else None)
    if sl.angle == 0.0:
        how = f"tool orientation held at roll, pitch, yaw = {r0} {au}"
    else:
        k = sl.rotation_vector / sl.angle
        how = (f"tool orientation from roll, pitch, yaw = {r0} to {r1} {au}: turned by "
               f"{angle:.6g} {au} about the fixed world axis {_fmtv(k)} (slerp, on the hand's time law)")
    if getattr(traj.task, "numeric", False):  # no closed form: numeric continuation (least joint velocity if redundant)
        rates = ("joint rates from the Jacobian: q' = J+ [p'; w], q'' its derivative (exact; J+ the pseudo-inverse)"
                 if traj.robot.dof != 6 else
                 "joint rates from the Jacobian: J q' = [p'; w], J q'' = [p''; w'] - J' q' (exact)")
        return [how, f"joints: {traj.task.rule}", rates]
    return [how, "joint rates from the Jacobian: J q' = [p'; w], J q'' = [p''; w'] - J' q' (exact)"]


def _pitch_lines(traj, deg=False):
    """A 4-joint pitch arm's path: the tool's pitch along it (in degrees with ``deg``) and how the joint rates
    were found."""
    import math

    task = traj.task
    a, b = (math.degrees(task.start), math.degrees(task.end)) if deg else (task.start, task.end)
    au = "deg" if deg else "rad"
    how = (f"tool pitch held at {a:.6g} {au}" if task.delta == 0.0 else
           f"tool pitch from {a:.6g} to {b:.6g} {au}, linear in the path parameter (on the hand's time law)")
    return [how, "joint rates from the Jacobian: [J_v; n J_w] q' = [p'; pitch'] (n the arm plane's normal), "
                 "and q'' likewise with J' q' (exact)"]

