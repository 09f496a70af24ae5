"""``kinedyn simulate``: integrate the arm's motion under a controller."""

from __future__ import annotations

import math

from ._common import (
    UsageError,
    add_output_option,
    add_robot_option,
    check_count,
    check_outputs,
    csv_text,
    dumps,
    emit,
    output_formats,
    printable,
)
from ._progress import Progress
from ._units import JSON_ANGLE_UNIT, add_deg_option, check_bound, joint_unit, shown

CONTROLLERS = ("zero", "gravity", "pd", "computed-torque")


def add_parser(subparsers) -> None:
    from ._common import allow_negative_numbers

    p = subparsers.add_parser(
        "simulate", help="simulate the arm in time under a controller (zero, gravity, PD, computed torque)",
        description="Integrate M(q) q'' + C q' + g + friction = tau with scipy's solve_ivp. "
        "Controllers: zero torque (the arm falls), gravity compensation, PD to --target, computed "
        "torque tracking --track FILE (a CSV with columns t, q1..qn and optionally qd1..qn, as "
        "written by `kinedyn traj --csv` or `kinedyn torques --csv`). Tracking a file, the simulation "
        "starts at the file's first sample and lasts its time span unless --q0, --qd0 or --duration say "
        "otherwise.")
    add_robot_option(p)
    p.add_argument("--q0", nargs="+", type=float, metavar="Q",
                   help="the start state's q, in the robot file's angle_unit (rad, or deg with --deg; m for "
                   "prismatic joints); needed unless --track FILE, whose first sample is the default")
    p.add_argument("--qd0", nargs="+", type=float, metavar="QD",
                   help="the start state's q' (rad/s, or deg/s in degrees; m/s; default 0, with --track the "
                   "file's q' at its first sample)")
    p.add_argument("--duration", type=float,
                   help="simulated time, s; needed unless --track FILE, whose time span is the default "
                   "(longer: the arm is held at the file's last sample)")
    p.add_argument("--controller", choices=CONTROLLERS, default="zero", help="default zero torque")
    p.add_argument("--target", nargs="+", type=float, metavar="Q",
                   help="PD target joint positions (rad, or deg in degrees; m)")
    p.add_argument("--track", metavar="FILE",
                   help="CSV trajectory for computed-torque (or PD) tracking (t, q1..qn, optionally qd1..qn, SI); "
                   "the simulation starts at its first sample and lasts its time span by default")
    p.add_argument("--kp", nargs="+", type=float, metavar="KP",
                   help="proportional gain(s): N m/rad for PD (default 50; per rad also with --deg), "
                   "1/s^2 for computed torque (default 100)")
    p.add_argument("--kd", nargs="+", type=float, metavar="KD",
                   help="derivative gain(s) (default 10 for PD, 20 for computed torque)")
    p.add_argument("--dt", type=float, default=0.01, help="output sample step, s (default 0.01)")
    p.add_argument("--rtol", type=float, default=1e-8, help="integrator relative tolerance (1e-8)")
    p.add_argument("--atol", type=float, default=1e-10, help="integrator absolute tolerance (1e-10)")
    p.add_argument("--csv", metavar="FILE", help="write t, q, q', q'', the hand x y z, tau, power and the energy as "
                   "CSV ('-': stdout; SI units; columns t, q1.., qd1.., qdd1.., x, y, z, tau1.., power1.., energy)")
    p.add_argument("--json", metavar="FILE", nargs="?", const="-", help="write JSON (no FILE: stdout; SI)")
    add_output_option(p, ("csv", "json"))
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress on stderr")
    add_deg_option(p, ", --q0, --qd0, --target (gains and the --track CSV stay SI)")
    allow_negative_numbers(p)
    p.set_defaults(run=run)


class TableTrajectory:
    """A trajectory through CSV samples: cubic Hermite through (q, qd) when the velocities are
    given, a cubic spline through q otherwise; held at rest at the last sample after the end."""

    def __init__(self, t, q, qd=None):
        import numpy as np
        from scipy.interpolate import CubicHermiteSpline, CubicSpline

        self.t0, self.duration = float(t[0]), float(t[-1] - t[0])
        self.spline = CubicHermiteSpline(t, q, qd) if qd is not None else CubicSpline(t, q)
        self.q_end = np.asarray(q[-1], dtype=float)
        self.t_end = float(t[-1])

    def sample(self, t):
        import numpy as np

        t = np.atleast_1d(np.asarray(t, dtype=float)) + self.t0
        tc = np.clip(t, self.t0, self.t_end)
        q, qd, qdd = self.spline(tc), self.spline(tc, 1), self.spline(tc, 2)
        after = (t > self.t_end)[:, None]
        before = (t < self.t0)[:, None]
        qd = np.where(after | before, 0.0, qd)
        qdd = np.where(after | before, 0.0, qdd)
        return q, qd, qdd


def read_track(path, n):
    import warnings

    import numpy as np

    try:
        with open(path, encoding="utf-8") as fh, warnings.catch_warnings():
            warnings.simplefilter("ignore")  # numpy's "input contained no data": the row count check says it
            header = fh.readline().strip().split(",")
            data = np.loadtxt(fh, delimiter=",", ndmin=2)
    except OSError:
        raise
    except ValueError as exc:
        raise UsageError(f"{path}: not a numeric CSV table ({' '.join(str(exc).split())})") from None
    names = [h.strip() for h in header]
    need = ["t"] + [f"q{i + 1}" for i in range(n)]
    missing = [c for c in need if c not in names]
    if missing:
        raise UsageError(f"{path}: needs columns {', '.join(need)} (missing {', '.join(missing)})")
    if data.shape[0] < 2 or data.shape[1] != len(names):
        raise UsageError(f"{path}: needs at least 2 rows of {len(names)} numbers")
    t = data[:, names.index("t")]
    if not np.all(np.isfinite(data)) or np.any(np.diff(t) <= 0):
        raise UsageError(f"{path}: values must be finite and t strictly increasing")
    q = data[:, [names.index(f"q{i + 1}") for i in range(n)]]
    qd = None
    if all(f"qd{i + 1}" in names for i in range(n)):
        qd = data[:, [names.index(f"qd{i + 1}") for i in range(n)]]
    return TableTrajectory(t, q, qd)


def _gains(values, n, default, name):
    import numpy as np

    if values is None:
        return np.full(n, default)
    check_count(values, (1, n), name, "values (one for every joint, or one per joint)")
    if not all(math.isfinite(v) and v >= 0 for v in values):
        raise UsageError(f"{name} must be >= 0, got {values}")
    return np.full(n, values[0]) if len(values) == 1 else np.array(values)


#: An energy change below this fraction of the energies involved counts as none.
ENERGY_RTOL = 1e-9
#: Sampled work estimates are shown only when they balance the energy change this closely.
WORK_RTOL = 1e-3


def energy_remark(robot, kind, res, energy) -> str:
    """What the energy numbers say, truthfully.

    With one agent doing work (the controller, or friction), the work-energy theorem gives its
    work exactly as the energy change. With both, each is integrated (Simpson) from the samples'
    power tau . q'; those estimates are shown only if they add up to the change (coarse samples of
    a fast motion do not resolve the power, and then no numbers are claimed).
    """
    import numpy as np

    from ..dynamics import kinetic_energy

    change = float(energy[-1] - energy[0])
    scale = max(float(np.max(np.abs(energy))),
                float(np.ptp(kinetic_energy(robot, res.q, res.qd))), 1e-300)
    kept = abs(change) <= ENERGY_RTOL * scale
    said = "energy kept" if kept else f"change {change:+.6g} J"
    controller = kind != "zero"
    viscous = np.array([lk.viscous for lk in robot.links])
    coulomb = np.array([lk.coulomb_pair for lk in robot.links])  # (n, 2): negative, positive direction
    friction = bool(np.any(viscous) or np.any(coulomb))
    if not controller and not friction:
        return said if kept else f"{said}: integration error, nothing does work"
    if controller and not friction:
        return f"{said}: the controller did {'no net' if kept else f'{change:.6g} J of'} work"
    if friction and not controller:
        return f"{said}: friction took {-change:.6g} J"
    from scipy.integrate import simpson

    work = float(simpson(np.sum(res.tau * res.qd, axis=1), x=res.t))
    dry = np.where(res.qd > 0, coulomb[:, 1], 0.0) - np.where(res.qd < 0, coulomb[:, 0], 0.0)
    loss = float(simpson(np.sum((viscous * res.qd + dry) * res.qd, axis=1),
                         x=res.t))
    if abs(work - loss - change) <= WORK_RTOL * max(scale, abs(work), abs(loss)):
        return f"{said}: the controller did {work:.6g} J of work, friction took {loss:.6g} J"
    return f"{said}: the controller's work less friction's losses; the samples are too coarse " \
           "to split the two (a smaller --dt would)"


def _track_lines(args, track, duration) -> list[str]:
    """What the simulation took from the --track file, and where the file ends before it does."""
    start = {(True, True): "the start state (its first sample)", (True, False): "q(0) (its first sample)",
             (False, True): "q'(0) (its first sample)"}.get((args.q0 is None, args.qd0 is None))
    taken = [w for w in (start, "the duration (its time span)" if args.duration is None else None) if w]
    lines = [f"  from {printable(args.track)}: {' and '.join(taken)}"] if taken else []
    if duration > track.duration * (1 + 1e-12):
        lines.append(f"  {printable(args.track)} ends at t = {track.duration:g} s: held at its last sample after")
    return lines


def run(args) -> int:
    import numpy as np

    from ..dynamics.forward import ATOL_RANGE, MAX_SPEED, PD, RTOL_RANGE, ComputedTorque, simulate
    from ..planning.motion import JOINT_BOUND
    from ._common import load_robot_warn
    from .cmd_dynamics import joint_vector

    robot = load_robot_warn(args)
    n = robot.dof
    kind = args.controller
    if kind in ("zero", "gravity") and (args.target or args.track or args.kp or args.kd):
        how = "the default" if kind == "zero" else kind
        raise UsageError(f"--target/--track/--kp/--kd do not apply to --controller {kind} ({how}): give --controller "
                         "pd (to --target or along --track) or computed-torque (along --track)")
    if kind == "pd" and (args.target is None) == (args.track is None):
        raise UsageError("--controller pd needs --target Q... or --track FILE")
    if kind == "computed-torque":
        if args.track is None:
            raise UsageError("--controller computed-torque needs --track FILE (CSV with t, q1..qn)")
        if args.target:
            raise UsageError("--target is for --controller pd")
    track = None if args.track is None else read_track(args.track, n)
    for name, given in (("--q0", args.q0), ("--duration", args.duration)):
        if given is None and track is None:
            what = "the start state's q" if name == "--q0" else "the simulated time, s"
            raise UsageError(f"{name} is needed ({what}) unless --track FILE gives it")
    start = None if track is None else [row[0] for row in track.sample(0.0)[:2]]  # the file's q, q' at its start
    q0 = start[0] if args.q0 is None else joint_vector(robot, args.q0, "--q0", deg=args.deg)
    qd0 = start[1] if args.qd0 is None and track is not None else \
        joint_vector(robot, args.qd0, "--qd0", deg=args.deg, order=1)
    duration = track.duration if args.duration is None else args.duration
    target = None if args.target is None else joint_vector(robot, args.target, "--target", deg=args.deg)
    for name, val, unit in (("--duration", duration, " s"), ("--dt", args.dt, " s"), ("--rtol", args.rtol, ""),
                            ("--atol", args.atol, "")):
        if not (math.isfinite(val) and val > 0):
            raise UsageError(f"{name} must be > 0{unit}, got {val:g}")
    for name, val, (lo, hi) in (("--rtol", args.rtol, RTOL_RANGE), ("--atol", args.atol, ATOL_RANGE)):
        if not lo <= val <= hi:
            raise UsageError(f"{name} must be from {lo:g} to {hi:g}, got {val:g}")
    for name, vals, bound, order, typed in (
            ("--q0", q0, JOINT_BOUND, 0, args.q0 is not None or track is None),
            ("--qd0", qd0, MAX_SPEED, 1, args.qd0 is not None or track is None),
            ("--target", () if target is None else target, JOINT_BOUND, 0, True)):
        why = " (a joint speed beyond it counts as diverged)" if name == "--qd0" else ""
        if typed:
            check_bound(robot, name, vals, bound, args.deg, order, why)
        else:  # from the file, in SI
            check_bound(robot, f"{printable(args.track)}: the first sample's {'q' if order == 0 else 'qd'} (the "
                        f"start without {name})", vals, bound, False, order, why)
    output_formats(args, ("csv", "json"))  # -o FILE.csv is --csv FILE.csv
    check_outputs(args)
    if kind == "pd":
        controller = PD(_gains(args.kp, n, 50.0, "--kp"), _gains(args.kd, n, 10.0, "--kd"),
                        target if args.target else track)
    elif kind == "computed-torque":
        controller = ComputedTorque(track, _gains(args.kp, n, 100.0, "--kp"), _gains(args.kd, n, 20.0, "--kd"))
    else:
        controller = kind
    # a progress line on a terminal once it takes a while (--quiet: none)
    with Progress("simulating", enabled=False if args.quiet else None) as show:
        res = simulate(robot, q0, qd0, duration, controller=controller, dt=args.dt, rtol=args.rtol,
                       atol=args.atol, progress=lambda t, total: show(t, total, f"(t = {t:.3g} of {total:g} s)"))
    from ..dynamics import kinetic_energy, potential_energy

    energy = kinetic_energy(robot, res.q, res.qd) + potential_energy(robot, res.q)
    if args.csv:
        from ..io.columns import motion_columns
        from ..kinematics import tool_position

        names, cols = motion_columns(n, t=res.t, q=res.q, qd=res.qd, qdd=res.qdd, hand=tool_position(robot, res.q),
                                     tau=res.tau, power=res.tau * res.qd, energy=energy)
        with Progress(f"writing {printable(args.csv)}", enabled=False if args.quiet else None) as show:
            emit(args.csv, csv_text(np.column_stack(cols), names, show), args.force)
    if args.json:
        with Progress(f"writing {printable(args.json)}", enabled=False if args.quiet else None) as show:
            emit(args.json, dumps({"robot": robot.name, **JSON_ANGLE_UNIT, "controller": kind, "t": res.t, "q": res.q,
                                   "qd": res.qd, "qdd": res.qdd, "tau": res.tau, "energy": energy,
                                   "message": res.message}, progress=show) + "\n", args.force)
    if args.json == "-" or args.csv == "-":
        return 0
    def v(x, order=None):
        from .._text import tidy, torque_scale

        # rounding noise as 0: joint values against 1 rad (m), torques against the arm's (kinedyn._text.tidy)
        x = tidy(x, 1.0 if order is not None else torque_scale(robot))
        if order is not None:
            x = shown(robot, x, args.deg)
        if order is None:  # torques: 5 significant digits
            return "(" + ", ".join(f"{float(e):.5g}" for e in x) + ")"
        # joint values and rates as traj prints them: 4 decimals, a value that rounds to 0 without its sign
        return ("(" + ", ".join(f"{round(float(e), 4) + 0.0:.4f}" for e in x) + ") "
                + joint_unit(robot, args.deg, order))

    lines = [f"Simulated {robot.name} for {duration:g} s, controller {kind}, "
             f"{res.t.size} samples (dt = {args.dt:g} s, rtol {args.rtol:g}, atol {args.atol:g})"]
    if track is not None:
        lines += _track_lines(args, track, duration)
    lines += [
             f"  q(0)  = {v(res.q[0], 0)}", f"  q(T)  = {v(res.q[-1], 0)}", f"  q'(T) = {v(res.qd[-1], 1)}",
             f"  peak |tau| = {v(np.abs(res.tau).max(axis=0))} "
             + ("N m" if np.all(robot.revolute) else "N" if not np.any(robot.revolute) else "N m or N"),
             f"  energy: {energy[0]:.6g} J at t = 0, {energy[-1]:.6g} J at the end"]
    lines[-1] += f" ({energy_remark(robot, kind, res, energy)})"
    print("\n".join(lines))
    for name in ("csv", "json"):
        if getattr(args, name):
            print(f"wrote {getattr(args, name)} ({res.t.size} samples)")
    return 0


