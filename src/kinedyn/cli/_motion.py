"""The motion options every command that plans a motion takes (``traj``, ``torques``), defined once,
and their translation into one call of the library's planner (:mod:`kinedyn.planning`).

The checks here are about the options as typed (which go together, the counts, the names in the
messages); the planning itself (IK, branch, whole turns, limits, profiles) is the library's.
"""

from __future__ import annotations

import math

from ..errors import InfeasibleError
from ._common import UsageError, allow_negative_numbers, check_count, count_error, per_joint
from ._units import angle_unit, check_limits, joint_unit, motion_args_to_si, pitch_in_rad, warn_if_degrees

BRANCH_HELP = ("IK branch (front-up, front-down, back-up, back-down; or the textbook names elbow-up = front-up, "
               "elbow-down = front-down, back-elbow-up, back-elbow-down); default front-down, the report's "
               "(q3 > 0, theta1 = atan2(y, x)), or the first valid one where it has no solution; later "
               "points keep the start's branch. Other arms: the solution nearest the rest pose, then each point "
               "nearest the one before. A 4- or 5-axis pitch arm solves a point as kinedyn ik does (at --pitch, "
               "else the default -90 deg), four labelled solutions; between tool poses (--rpy) a 6-axis arm's "
               "labels are its pose labels (front-up-noflip, ...)")

# how a waypoint's solution was chosen, not worth a word in the text: the branch was named, or is the start's
_SILENT = ("", "as given", "the branch of the start")


def add_endpoint_options(parser) -> None:
    """--from/--to (hand positions, solved by IK) and --from-q/--to-q (joint positions) of a motion;
    both default to the report's motion, (1.3, 1.3, 1.3) -> (2, 2.5, 2.5)."""
    parser.add_argument("--from", dest="start", nargs=3, type=float, metavar=("X", "Y", "Z"),
                        help="start hand position, m (default the report's 1.3 1.3 1.3)")
    parser.add_argument("--to", dest="end", nargs=3, type=float, metavar=("X", "Y", "Z"),
                        help="end hand position, m (default the report's 2 2.5 2.5)")
    parser.add_argument("--from-q", dest="from_q", nargs="+", type=float, metavar="Q",
                        help="start joint positions instead, in the command's angle unit (the robot file's; --deg, "
                        "--rad; m for prismatic joints); with --line: the configuration the line starts at (then "
                        "--to, and --to-rpy or the orientation held)")
    parser.add_argument("--to-q", dest="to_q", nargs="+", type=float, metavar="Q", help="end joint positions")


def add_motion_options(parser) -> None:
    """Every option that describes a motion: its end points, via points, line or circle, its timing
    (profile, durations, joint and hand limits, sample step) and the IK branch."""
    m = parser.add_argument_group("motion (one of)")
    add_endpoint_options(m)
    m.add_argument("--via", action="append", nargs=3, type=float, metavar=("X", "Y", "Z"),
                   help="a hand position to pass between --from and --to (repeat for more; IK on the "
                   "same branch); the motion is a spline through them")
    m.add_argument("--via-q", dest="via_q", action="append", nargs="+", type=float, metavar="Q",
                   help="joint positions to pass between --from-q and --to-q (repeat for more)")
    m.add_argument("--line", nargs="*", type=float, metavar="X",
                   help="Cartesian straight line of the hand: X0 Y0 Z0 X1 Y1 Z1 (or use --from/--to, or "
                        "--from-q/--to)")
    m.add_argument("--circle", action="store_true", help="Cartesian circle (--center, --radius, --normal)")
    m.add_argument("--center", nargs=3, type=float, metavar=("X", "Y", "Z"), help="circle centre, m")
    m.add_argument("--radius", type=float, help="circle radius, m")
    m.add_argument("--normal", nargs=3, type=float, metavar=("X", "Y", "Z"), default=(0.0, 0.0, 1.0),
                   help="circle plane normal (default 0 0 1); positive sweep turns about it")
    m.add_argument("--rpy", nargs=3, type=float, metavar=("ROLL", "PITCH", "YAW"),
                   help="the tool's orientation at the start, URDF roll-pitch-yaw (fixed axes x, y, z), in the "
                   "command's angle unit. With --line/--circle on a 6-joint arm (required there): held along the "
                   "path. With --from and --to: a joint-space motion between two tool poses, each solved by the "
                   "arm's pose IK (the end's orientation is --to-rpy's, else this one)")
    m.add_argument("--to-rpy", dest="to_rpy", nargs=3, type=float, metavar=("ROLL", "PITCH", "YAW"),
                   help="with --rpy: the tool's orientation at the end; a path turns it from --rpy's at a "
                   "constant rate about one axis (slerp), on the same time law as the hand; a joint-space "
                   "motion ends at the tool pose --to, --to-rpy")
    m.add_argument("--start-angle", type=float, default=0.0,
                   help="circle start angle, in the command's angle unit (default 0)")
    m.add_argument("--sweep", type=float, default=2 * math.pi,
                   help="circle sweep, in the command's angle unit (default a whole turn)")
    t = parser.add_argument_group("timing")
    t.add_argument("--profile", choices=("cubic", "quintic", "trapezoidal"), default="cubic",
                   help="time profile (default cubic, the report's); through via points, cubic is a C2 "
                   "cubic spline (at rest at both ends) and quintic a quintic blend")
    t.add_argument("--duration", type=float, help="s (default 1; with --vmax/--amax: from the limits; "
                   "with via points: split evenly over the segments)")
    t.add_argument("--durations", nargs="+", type=float, metavar="D",
                   help="with via points: the time of each segment, s (one per segment)")
    t.add_argument("--vmax", nargs="+", type=float, metavar="V",
                   help="joint velocity limits (one or one per joint; rad/s, or deg/s in degrees; m/s): scale the "
                   "motion to them")
    t.add_argument("--amax", nargs="+", type=float, metavar="A",
                   help="joint acceleration limits (rad/s^2, or deg/s^2 in degrees; m/s^2)")
    t.add_argument("--hand-speed", dest="hand_speed", type=float, metavar="V",
                   help="with --line/--circle: the hand's speed limit, m/s: the motion is timed so that its "
                   "peak hand speed is V (or less, when another limit binds)")
    t.add_argument("--hand-acc", dest="hand_acc", type=float, metavar="A",
                   help="with --line/--circle: the hand's acceleration limit, m/s^2 (tangential and normal)")
    t.add_argument("--dt", type=float, default=0.01, help="sample step, s (default 0.01)")
    parser.add_argument("--branch", help=BRANCH_HELP)
    parser.add_argument("--pitch", nargs="+", type=float, metavar="ANGLE",
                        help="the tool's pitch, in the command's angle unit: the angle of its approach direction from "
                        "the horizontal, -90 deg pointing straight down. Joint-space motions: at the hand points, "
                        "one value for --from, --to and every --via, or one per hand point in order (arms with a "
                        "waist and three parallel pitch axes, closed form, or of 6 joints or more); without it "
                        "a pitch arm solves each point as kinedyn ik does, at the default -90 deg (a branch that "
                        "cannot point down there takes the nearest pitch it can). With --line/--circle on a 4-axis "
                        "arm: one value, held along the path, or two, the start's and the end's "
                        "(turned the shorter way); without it, the start's pitch as kinedyn ik solves the point "
                        "(the default -90 deg where its branch can point down there), held")
    parser.add_argument("--near", nargs="*", type=float, metavar="Q",
                        help="joint-space motions between hand points: choose each point's solution by nearness, the "
                        "first nearest Q (joint values in the command's angle unit; no Q: the rest pose, q = 0 within "
                        "the limits), each later one nearest the point before, instead of the default branch; on a "
                        "pitch arm a point without --pitch is then the nearest of its whole family over the pitch "
                        "(as kinedyn ik --near), not the default pitch's")
    allow_negative_numbers(parser)


def check_timing(args) -> None:
    """The timing options, before any work: one line naming the option."""
    if not (math.isfinite(args.dt) and args.dt > 0):
        raise UsageError(f"--dt must be a step > 0 s, got {args.dt}")
    from ..trajectory._base import MAX_DURATION, MIN_DURATION

    span = f"from {MIN_DURATION:g} s to {MAX_DURATION:g} s (about 30 years)"
    if args.duration is not None:
        if not (math.isfinite(args.duration) and args.duration > 0):
            raise UsageError(f"--duration must be > 0 s, got {args.duration}")
        if not MIN_DURATION <= args.duration <= MAX_DURATION:
            raise UsageError(f"--duration must be {span}, got {args.duration:g} s")
    if args.durations is not None:
        if not (args.via or args.via_q):
            raise UsageError("--durations times the segments between via points; give --via or --via-q")
        if args.duration is not None:
            raise UsageError("give --duration (split evenly) or --durations (one per segment), not both")
        if any(not (math.isfinite(d) and d > 0) for d in args.durations):
            raise UsageError(f"--durations must all be > 0 s, got {args.durations}")
        if not (all(d >= MIN_DURATION for d in args.durations) and sum(args.durations) <= MAX_DURATION):
            raise UsageError(f"--durations must each be at least {MIN_DURATION:g} s and together at most "
                             f"{MAX_DURATION:g} s, got {', '.join(f'{d:g}' for d in args.durations[:8])}")


#: The library's names of the limits that time a motion, and the options that give them.
LIMIT_OPTIONS = {"vmax": "--vmax", "amax": "--amax", "hand_speed": "--hand-speed", "hand_acc": "--hand-acc"}


def plan_from_args(args, robot):
    """The :class:`~kinedyn.planning.Plan` the motion options describe (with none: the report's
    cubic). Bad options are a UsageError (exit 2); a motion that cannot be done is a PathError."""
    from .. import planning
    from ..trajectory import PathError, TimingError
    from ..trajectory.trapezoidal import TooShortError

    check_numbers(args, robot)  # as typed, in the command's unit
    typed = {key: _typed_limit(getattr(args, key)) for key in ("vmax", "amax") if getattr(args, key) is not None}
    motion_args_to_si(args, robot)
    try:
        return _plan(args, robot)
    except TimingError as exc:  # limits that time the motion absurdly: named as the options given, as typed
        raise exc.renamed(LIMIT_OPTIONS, typed) from None
    except TooShortError as exc:  # --duration too short for --vmax and/or --amax: as typed, in their unit
        revolute = bool(robot.revolute[exc.args_[0]])
        deg = bool(getattr(args, "deg", False)) and revolute
        raise exc.shown({"vmax": "--vmax", "amax": "--amax"}, 180 / math.pi if deg else 1.0,
                        ("deg" if deg else "rad") if revolute else "m") from None
    except PathError as exc:  # a path that cannot be followed: its joint values (limits, turns) in the unit typed
        if not exc.values:
            raise
        raise exc.shown(bool(getattr(args, "deg", False))) from None
    except planning.JointLimitError as exc:  # --from-q/--to-q/--via-q past a joint's limits: as typed, in its unit
        raise UsageError(exc.text(bool(getattr(args, "deg", False)), _typed_name(exc, args))) from None
    except planning.PlanError as exc:  # the planner names its keyword (and the study's key), branch: as typed here
        text = str(exc.shown(bool(getattr(args, "deg", False))))
        if not text.startswith("branch "):
            raise exc.shown(bool(getattr(args, "deg", False))) from None
        raise UsageError("--" + text.replace("leave branch out", "leave --branch out")) from None


def _typed_limit(values) -> str:
    """--vmax/--amax as typed (in the command's unit, not the SI the library holds): ``1e-09``, ``[1, 2, 3]``."""
    return f"{values[0]:g}" if len(values) == 1 else "[" + ", ".join(f"{v:g}" for v in values[:12]) + "]"


def _typed_name(exc, args) -> str:
    """The option a JointLimitError's argument was typed as: --from-q, --to-q, or the k-th --via-q (named as the
    count check names it)."""
    if exc.key == "via_q":
        return f"--via-q of via point {exc.index}"
    return {"start_q": "--from-q", "end_q": "--to-q"}.get(exc.key, exc.key)


def check_numbers(args, robot) -> None:
    """Every position, joint value and angle of the motion options finite and within the bounds the
    library works in, before any work and before :func:`~._units.motion_args_to_si`: one line naming the
    option as typed and its unit (the joint and angle bounds hold in the unit typed)."""
    from ..kinematics.inverse import TARGET_BOUND
    from ..planning.motion import JOINT_BOUND

    def bounded(vals, name, bound, unit):
        if vals is not None and not all(math.isfinite(v) and abs(v) <= bound for v in vals):
            shown = ", ".join(f"{v:g}" for v in vals[:8]) + (", ..." if len(vals) > 8 else "")
            within = f" and within +-{bound:g} {unit}" if math.isfinite(bound) else ""
            raise UsageError(f"{name} must be finite{within}, got {shown}")

    for name, vals in (("--from", args.start), ("--to", args.end), ("--line", args.line),
                       ("--center", getattr(args, "center", None)), *(("--via", v) for v in args.via or ())):
        bounded(vals, name, TARGET_BOUND, "m")
    for name, vals in (("--from-q", args.from_q), ("--to-q", args.to_q), *(("--via-q", v) for v in args.via_q or ())):
        bounded(vals, name, JOINT_BOUND, joint_unit(robot, args.deg))
    for name, vals, order in (("--vmax", args.vmax, 1), ("--amax", args.amax, 2)):
        if vals is not None and not all(math.isfinite(v) and v > 0 for v in vals):
            shown = ", ".join(f"{v:g}" for v in vals[:8]) + (", ..." if len(vals) > 8 else "")
            raise UsageError(f"{name} must be > 0 {joint_unit(robot, args.deg, order)}, got {shown}")
    if getattr(args, "circle", False):
        bounded(args.normal, "--normal", math.inf, "")
        unit = angle_unit(args.deg)
        for name, v in (("--start-angle", args.start_angle), ("--sweep", args.sweep)):
            if v is not None:  # no --sweep: a whole turn
                bounded([v], name, 1e6, unit)
        if not any(args.normal):
            raise UsageError("--normal must be a non-zero vector, got 0 0 0")
        if args.sweep == 0:
            raise UsageError(f"--sweep must be non-zero ({unit}), got 0")
        if args.radius is not None and not (math.isfinite(args.radius) and 0 < args.radius <= TARGET_BOUND):
            raise UsageError(f"--radius must be > 0 m and at most {TARGET_BOUND:g} m, got {args.radius:g}")


def _plan(args, robot):
    from .. import planning

    cart = args.line is not None or args.circle
    joint_q = args.from_q is not None or args.to_q is not None
    if cart and (args.to_q is not None or args.circle and args.from_q is not None):
        raise UsageError("--to-q plans in joint space; it does not go with --line or --circle (a --line can start at "
                         "--from-q)" if args.to_q is not None else
                         "--from-q plans in joint space or starts a --line; it does not go with --circle")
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
    near = _near(args, robot, cart, joint_q)
    posed = not cart and (getattr(args, "rpy", None) is not None or getattr(args, "to_rpy", None) is not None)
    if cart:  # a 6-joint arm's path keeps one of its pose labels
        args.branch = planning.cartesian.cartesian_branch(robot, args.branch, "--branch")
    elif posed:   # a joint-space motion between two tool poses: the pose IK's labels
        pitch = None
        ends = _pose_ends(args, robot, joint_q)
        args.branch = planning.joint_space.check_pose_branch(robot, args.branch)
    else:
        pitch = _pitch(args, robot)
        args.branch = planning.check_branch(robot, args.branch, "--branch",  # a PlanError, bad input: exit 2
                                            pitch=near is None or pitch is not None)
    vmax, amax = _limits(args, robot)
    timing = {"profile": args.profile, "duration": args.duration, "vmax": vmax, "amax": amax,
              "branch": args.branch}
    if cart:
        return _cartesian(args, robot, timing)
    if joint_q:
        if args.from_q is None or args.to_q is None:
            raise UsageError("--from-q and --to-q go together")
        if args.start or args.end:
            raise UsageError("give --from/--to (hand positions) or --from-q/--to-q, not both")
        if pitch is not None:
            raise UsageError("--pitch goes with hand positions (--from, --to, --via); --from-q/--to-q are joint values")
        rows = [args.from_q, *(args.via_q or ()), args.to_q]
        for k, q in enumerate(rows):
            name = "--from-q" if k == 0 else "--to-q" if k == len(rows) - 1 else f"--via-q of via point {k}"
            check_count(q, robot.dof, name, per_joint(robot))
        _check_durations(args, len(rows) - 1)
        return planning.plan(robot, start_q=args.from_q, end_q=args.to_q, via_q=args.via_q or (),
                             durations=args.durations, **timing)
    if (args.start is None) != (args.end is None):
        raise UsageError("--from and --to go together")
    start = tuple(args.start) if args.start else planning.REPORT_START
    end = tuple(args.end) if args.end else planning.REPORT_END
    if posed:
        start, end = ends
    _check_durations(args, len(args.via or ()) + 1)
    try:
        return planning.plan(robot, start, end, via=args.via or (), durations=args.durations, pitch=pitch,
                             near=near, **timing)
    except InfeasibleError as exc:
        if posed:  # a tool pose as typed: its rpy in the command's unit
            from ..planning.points import point_text

            unit = angle_unit(args.deg)
            for T, typed in ((start, args.rpy), (end, args.rpy if args.to_rpy is None else args.to_rpy)):
                text = f"{point_text(T[:3, 3])} rpy ({', '.join(f'{x:g}' for x in typed)}) {unit}"
                exc.args = (str(exc).replace(point_text(T), text), *exc.args[1:])
            raise
        if args.start is not None:
            raise
        # No motion was given: say that these points are the report's, for its 7 m arm.
        exc.args = (f"{exc} (no motion given, so the report's, from (1.3, 1.3, 1.3) to (2, 2.5, 2.5) m, made for "
                    "its 7 m arm; give --from X Y Z --to X Y Z, or --from-q/--to-q)", *exc.args[1:])
        raise


def _near(args, robot, cart, joint_q):
    """--near [Q ...] checked as typed: None (not given), True (no Q: the rest pose) or the joint values in SI."""
    from ._units import to_si

    vals = getattr(args, "near", None)
    if vals is None:
        return None
    if cart:
        raise UsageError("--near chooses the solutions of a joint-space motion's hand points; a --line or --circle "
                         "keeps one branch (--branch, or start it at --from-q)")
    if joint_q:
        raise UsageError("--near chooses the solutions of hand points (--from, --to, --via); --from-q/--to-q are "
                         "joint values: drop --near")
    if args.branch is not None:
        raise UsageError("give --branch (a labelled solution at every hand point) or --near (each point's solution "
                         "by nearness), not both")
    if not vals:
        return True
    check_count(vals, robot.dof, "--near", per_joint(robot))
    from ..planning.motion import JOINT_BOUND

    if not all(math.isfinite(v) and abs(v) <= JOINT_BOUND for v in vals):
        raise UsageError(f"--near must be finite and within +-{JOINT_BOUND:g} {joint_unit(robot, args.deg)}, got "
                         + ", ".join(f"{v:g}" for v in vals[:8]))
    return [float(v) for v in to_si(robot, vals, bool(getattr(args, "deg", False)))]


def _pose_ends(args, robot, joint_q):
    """The tool poses (4, 4) at the start and end of a joint-space motion given as --from X Y Z --rpy R P Y
    --to X Y Z [--to-rpy R P Y] (the end's orientation --rpy's when --to-rpy is not given), checked as typed:
    one line naming the option."""
    from ..transforms import rpy_to_matrix

    rpy, to_rpy = getattr(args, "rpy", None), getattr(args, "to_rpy", None)
    if joint_q:
        raise UsageError("--rpy/--to-rpy give the tool's orientation at the hand points --from and --to; "
                         "--from-q/--to-q are joint values: drop --rpy/--to-rpy")
    if args.start is None or args.end is None:
        raise UsageError("--rpy/--to-rpy make a joint-space motion between two tool poses: give the positions too, "
                         "--from X Y Z --rpy R P Y --to X Y Z (--to-rpy R P Y; without it the end keeps --rpy's "
                         "orientation)")
    if args.via:
        raise UsageError("--via takes hand positions; a motion between two tool poses (--rpy) goes without them "
                         "(or give joint values, --from-q --via-q --to-q)")
    if getattr(args, "pitch", None) is not None:
        raise UsageError("--pitch and --rpy both give the tool's orientation at the hand points: give one (--pitch for "
                         "a point with the tool's pitch, --rpy for a whole pose)")
    for name, v in (("--rpy", rpy), ("--to-rpy", to_rpy)):
        if v is not None and not all(math.isfinite(x) and abs(x) <= 1e6 for x in v):
            raise UsageError(f"{name} must be 3 finite angles (within +-1e6 {angle_unit(args.deg)}), got "
                             f"{' '.join(f'{x:g}' for x in v)}")
        warn_if_degrees(name, v, bool(getattr(args, "deg", False)))
    if rpy is None:
        raise UsageError("--to-rpy is the end's orientation; give the start's with --rpy too")
    if robot.dof <= 3:
        raise UsageError(f"--rpy: this {robot.dof}-joint arm places its tool point only; it cannot also choose the "
                         "tool's orientation (drop --rpy)")
    deg = bool(getattr(args, "deg", False))

    def pose(p, v):
        return _pose(rpy_to_matrix([math.radians(x) for x in v] if deg else v), list(p))

    return pose(args.start, rpy), pose(args.end, rpy if to_rpy is None else to_rpy)


def _pitch(args, robot):
    """--pitch ANGLE [ANGLE ...] checked as typed (in the command's unit): None, or the pitch in rad, one
    for every hand point (a float) or one per hand point (a list)."""
    from ..planning import pitch_problem

    deg = getattr(args, "pitch", None)
    if deg is None:
        return None
    count = 2 + len(args.via or ())
    if len(deg) not in (1, count):
        raise count_error("--pitch", (1, count), len(deg), f"values (one for every hand point, or {count}: --from, "
                          "each --via, --to)")
    problem = pitch_problem(robot)
    if problem is not None:
        raise UsageError(f"--pitch: {problem}")
    rad = [pitch_in_rad(v, args.deg) for v in deg]
    return rad[0] if len(rad) == 1 else rad


def motion_title(plan) -> str:
    """How a warning names a motion: its name, else its ends (hand positions, or joint values)."""
    if plan.name:
        return f"motion {plan.name!r}"
    a, b = plan.start, plan.end
    fmt = lambda v: "(" + ", ".join(f"{float(x):.4g}" for x in v) + ")"  # noqa: E731
    if a.position is not None and b.position is not None:
        return f"the motion from {fmt(a.position)} to {fmt(b.position)} m"
    return f"the motion from q = {fmt(a.q)} to {fmt(b.q)}"


def warning_lines(plan, deg: bool = False) -> list:
    """The plan's warnings as stderr lines: a path's own lines (its joint speeds in deg/s with ``deg``), the
    motion checks (:func:`kinedyn.planning.motion_warnings`: the hand's detour, the elbow over the head) each
    naming the motion."""
    checks = {str(c) for c in plan.checks}
    title = motion_title(plan)
    own = {" ".join(str(w).split()): " ".join(w.shown(deg).split())
           for w in getattr(plan.trajectory, "warnings", ()) if hasattr(w, "shown")}
    return [f"kinedyn: warning: {title}: {w}" if w in checks else f"kinedyn: warning: {own.get(w, w)}"
            for w in plan.warnings]


def is_report_motion(args, plan) -> bool:
    """The report's own case: its arm, its cubic, its end points, 1 s."""
    from ..planning import REPORT_END, REPORT_START

    return (args.robot is None and plan.kind == "joint" and plan.profile == "cubic"
            and plan.start.position == REPORT_START and plan.end.position == REPORT_END
            and abs(plan.duration - 1.0) < 1e-12)


def _check_durations(args, segments) -> None:
    if args.durations is not None:
        check_count(args.durations, segments, "--durations", "values (one per segment)")


def _limits(args, robot):
    cartesian = args.line is not None or args.circle
    for name, v, unit in (("--hand-speed", args.hand_speed, "m/s"), ("--hand-acc", args.hand_acc, "m/s^2")):
        if v is not None:
            if not cartesian:
                raise UsageError(f"{name} limits the hand along --line or --circle; for joint motions use "
                                 "--vmax/--amax")
            if not (math.isfinite(v) and v > 0):
                raise UsageError(f"{name} must be > 0 {unit}, got {v:g}")
            if args.duration is not None:
                raise UsageError(f"--duration fixes the time and {name} chooses it from the limit: give one or "
                                 "the other")
    timed = args.duration is not None or args.durations is not None
    trapezoid = args.profile == "trapezoidal" and not (args.via or args.via_q or cartesian)
    if timed and (args.vmax is not None or args.amax is not None) and not trapezoid:
        raise UsageError("--duration/--durations fix the time and --vmax/--amax choose it from the limits: give one "
                         "or the other (a trapezoidal profile takes both: its blends then respect the limits)")
    return (None if args.vmax is None else _lim(args.vmax, "--vmax", robot),
            None if args.amax is None else _lim(args.amax, "--amax", robot))


def _lim(vals, name, robot):
    check_count(vals, (1, robot.dof), name, "values (one for every joint, or one per joint)")
    return vals[0] if len(vals) == 1 else vals


def _orientations(args, robot, from_q=False):
    """The tool orientations (3, 3) at the start and end of a Cartesian path from --rpy/--to-rpy,
    (None, None) for an arm that places its tool point only; one line naming the option else. A line
    from ``--from-q`` takes the start's orientation from it (--rpy is not needed; --to-rpy alone is the
    end's)."""
    from ..planning.cartesian import orientation_arm
    from ..transforms import rpy_to_matrix

    rpy, to_rpy = getattr(args, "rpy", None), getattr(args, "to_rpy", None)
    for name, v in (("--rpy", rpy), ("--to-rpy", to_rpy)):
        if v is not None and not all(math.isfinite(x) and abs(x) <= 1e6 for x in v):
            raise UsageError(f"{name} must be 3 finite angles (within +-1e6 {angle_unit(args.deg)}), got "
                             f"{' '.join(f'{x:g}' for x in v)}")
        warn_if_degrees(name, v, bool(getattr(args, "deg", False)))
    if to_rpy is not None and rpy is None and not from_q:
        raise UsageError("--to-rpy is the end's orientation; give the start's with --rpy too")
    if not orientation_arm(robot):
        if rpy is not None:
            what = ("takes its tool's pitch instead (--pitch)" if _pitch_path_arm(robot) else
                    "places its tool point only")
            raise UsageError(f"--rpy sets the tool's orientation along the path, which this {robot.dof}-joint arm "
                             f"cannot also choose (it {what}): drop --rpy")
        return None, None
    if rpy is None and not from_q:
        kind = "--circle" if args.circle else "--line"
        if getattr(args, "pitch", None):
            raise UsageError(f"{kind} on this {robot.dof}-joint arm holds the whole tool orientation, not a pitch "
                             "alone (--pitch is for 4-axis arms): give --rpy ROLL PITCH YAW instead (the start's, "
                             "held; --to-rpy for the end's; `kinedyn fk` prints a configuration's)")
        raise UsageError(f"{kind} on this {robot.dof}-joint arm holds the tool's orientation too: give it with --rpy "
                         "ROLL PITCH YAW (the start's, held; --to-rpy for the end's)")
    deg = bool(getattr(args, "deg", False))

    def rot(v):
        return None if v is None else rpy_to_matrix([math.radians(x) for x in v] if deg else v)

    return rot(rpy), rot(to_rpy)


def _pitch_path_arm(robot) -> bool:
    from ..trajectory.cartesian.build import pitch_arm

    return pitch_arm(robot)


def _line_pitch(args, robot):
    """--pitch ANGLE [ANGLE] of a Cartesian path, checked as typed (in the command's unit): None, or the
    pitch in rad (one angle, held) or the start's and the end's."""
    deg = getattr(args, "pitch", None)
    kind = "--circle" if args.circle else "--line"
    if not _pitch_path_arm(robot):
        if deg is not None:
            raise UsageError(f"--pitch: this {robot.dof}-joint arm's {kind} does not take a tool pitch (that is for "
                             "4-axis arms with a waist and three parallel pitch axes): drop --pitch")
        return None
    if deg is None:  # the start's pitch as kinedyn ik solves the point (the default, -90 deg), held
        return None
    check_count(deg, (1, 2), "--pitch", "values (one, held along the path, or the start's and the end's)")
    rad = [pitch_in_rad(v, args.deg) for v in deg]
    return rad[0] if len(rad) == 1 else tuple(rad)


def _cartesian(args, robot, timing):
    from .. import planning

    start_q = None
    if args.line is not None and args.from_q is not None:  # the line starts at this configuration
        check_count(args.from_q, robot.dof, "--from-q", per_joint(robot))
        check_limits(robot, "--from-q", args.from_q, bool(args.deg))  # in the unit typed
        start_q = args.from_q
        if getattr(args, "rpy", None) is not None:
            raise UsageError("--rpy: a --line from --from-q starts with the tool's orientation there; drop --rpy "
                             "(--to-rpy turns it to the end's)")
    R0, R1 = _orientations(args, robot, start_q is not None)
    pitch = _line_pitch(args, robot)
    if pitch is not None:
        timing = {**timing, "pitch": pitch}
    hand = {"hand_speed": args.hand_speed, "hand_acc": args.hand_acc}
    if args.circle:
        if args.center is None or args.radius is None:
            raise UsageError("--circle needs --center X Y Z and --radius R")
        if args.start or args.end:
            raise UsageError("--from/--to do not go with --circle")
        return planning.plan_circle(robot, args.center, args.radius, args.normal, start_angle=args.start_angle,
                                    sweep=args.sweep, orientation=R0, end_orientation=R1, **timing, **hand)
    if len(args.line) not in (0, 6):
        raise count_error("--line", 6, len(args.line), "values (X0 Y0 Z0 X1 Y1 Z1; or none, with --from and --to)")
    if len(args.line) == 6:
        a, b = args.line[:3], args.line[3:]
        if args.start or args.end:
            raise UsageError("give the line as --line X0 Y0 Z0 X1 Y1 Z1 or with --from/--to, not both")
    elif start_q is not None:
        if not args.end:
            raise UsageError("--line from --from-q needs its end: --to X Y Z")
        a, b = args.start, args.end  # no --from: the line starts where --from-q puts the tool
    else:
        if not (args.start and args.end):
            raise UsageError("--line needs six numbers, or --from and --to, or --from-q and --to")
        a, b = args.start, args.end
    if start_q is not None and (args.hand_speed is not None or args.hand_acc is not None) and a is None:
        from ..kinematics import fk

        a = [float(x) for x in fk(robot, start_q)[:3, 3]]
    if (args.hand_speed is not None or args.hand_acc is not None) and a is not None and list(a) == list(b):
        raise UsageError("the hand does not move along this path: --hand-speed/--hand-acc cannot time it")
    if R0 is not None:
        a = _pose(R0, a)
    if R1 is not None:
        b = _pose(R1, b)
    if start_q is None:
        return planning.plan_line(robot, a, b, **timing, **hand)
    try:
        return planning.plan_line(robot, a, b, start_q=start_q, **timing, **hand)
    except planning.PlanError as exc:  # named as typed: --from-q, --branch, --from; its angles in the unit typed
        text = str(exc.shown(bool(args.deg))).replace("start_q", "--from-q").replace("give branch", "give --branch")
        text = text.replace("from start: leave start out", "from the line's start: give the line as --from-q and --to")
        raise UsageError(text) from None


def _pose(R, p):
    import numpy as np

    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T
