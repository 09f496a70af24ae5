"""Angles at the command line's edge: the ``--deg`` and ``--rad`` options every command that takes or prints
angles has, and the conversions they need. The library always works in radians. A command's angles (the values
typed and the text printed) are in the robot file's ``angle_unit`` unless ``--deg`` or ``--rad`` says otherwise
(radians for URDF files and built-in arms; :func:`resolve_unit`); in degrees, rates are in deg/s and deg/s^2,
prismatic joints stay in m (m/s, m/s^2), and the data files (CSV, JSON, npz) stay SI (m, rad) so that any file
reads the same whichever way it was asked for (a JSON file says so in its ``"angle_unit": "rad"``).
"""

from __future__ import annotations

import math

DEG_HELP = ("angles in degrees: the joint values typed and printed (rates in deg/s and deg/s^2; prismatic "
            "joints stay in m){}; the default for a robot file with angle_unit = \"deg\"; CSV and JSON files "
            "stay SI (rad)")
RAD_HELP = ("angles in radians (rad/s, rad/s^2), whatever the robot file's angle_unit; the default for a robot "
            "file in radians, a URDF file and a built-in arm")

#: The ``"angle_unit"`` every JSON file the CLI writes carries: its angles are radians, whatever was printed.
JSON_ANGLE_UNIT = {"angle_unit": "rad"}


def add_deg_option(parser, also: str = "", deg_help: str | None = None, rad_help: str | None = None) -> None:
    """``--deg`` and ``--rad`` (one or neither); ``also`` names the command's other angle options, e.g.
    ``", --rpy"``; ``deg_help`` and ``rad_help`` replace the usual help texts (a command that only prints
    angles). Neither leaves ``args.deg`` None until :func:`resolve_unit` sets it from the robot file."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--deg", dest="deg", action="store_const", const=True, default=None,
                       help=deg_help or DEG_HELP.format(also))
    group.add_argument("--rad", dest="deg", action="store_const", const=False, help=rad_help or RAD_HELP)


def resolve_unit(args, path) -> None:
    """``args.deg`` from ``--deg``/``--rad``, else from the robot file ``path``'s ``angle_unit`` (a built-in
    arm, a URDF file and no robot: radians). A command without the options is left alone."""
    if getattr(args, "deg", False) is None:
        from ..io.config import file_angle_unit

        args.deg = file_angle_unit(path) == "deg"


def scale(robot, deg: bool):
    """(n,) factor from the typed unit to SI per joint: pi/180 for revolute joints with ``deg``, else 1."""
    import numpy as np

    return np.where(robot.revolute, math.pi / 180.0, 1.0) if deg else np.ones(robot.dof)


def to_si(robot, values, deg: bool):
    """Joint values (or rates) as typed, (..., n), in SI. Non-array input of the wrong length is
    returned unchanged (the count check that follows names it)."""
    import numpy as np

    if values is None or not deg:
        return values
    arr = np.asarray(values, dtype=float)
    if arr.shape[-1:] != (robot.dof,):
        return values
    return arr * scale(robot, deg)


def shown(robot, values, deg: bool):
    """SI joint values (or rates), (..., n), in the unit the text prints: degrees for revolute joints with
    ``deg``."""
    import numpy as np

    arr = np.asarray(values, dtype=float)
    return arr / scale(robot, deg) if deg else arr


def joint_unit(robot, deg: bool, order: int = 0) -> str:
    """The printed unit of joint values (order 0), rates (1) or accelerations (2): ``rad/s``, ``deg/s^2``,
    ``rad or m`` (mixed joints), ``m/s`` (all prismatic)."""
    import numpy as np

    suffix = ("", "/s", "/s^2")[order]
    ang = ("deg" if deg else "rad") + suffix
    lin = "m" + suffix
    if np.all(robot.revolute):
        return ang
    if not np.any(robot.revolute):
        return lin
    return f"{ang} or {lin}"


def angle_unit(deg: bool) -> str:
    return "deg" if deg else "rad"


def angle(x, deg: bool):
    """An SI angle (or array of angles) in the printed unit."""
    import numpy as np

    return np.degrees(x) if deg else x


def rpy_shown(rpy, deg: bool, digits: int) -> list:
    """Roll, pitch, yaw (SI, as :func:`kinedyn.transforms.matrix_to_rpy` gives them) in the printed unit, rounded to
    ``digits`` decimals: a half turn that rounding noise put at -pi is +pi, as angles are wrapped to (-pi, pi]
    (fk's yaw -180.000000 of a tool turned half round is 180.000000)."""
    half = round(180.0 if deg else math.pi, digits)
    out = [round(math.degrees(x) if deg else float(x), digits) + 0.0 for x in rpy]
    return [half if v == -half else v for v in out]


def add_motion_deg_option(parser) -> None:
    """``--deg`` for a command with the motion options (:func:`._motion.add_motion_options`): call after
    them. The circle's ``--sweep`` then defaults to None (a whole turn, filled in by
    :func:`motion_args_to_si`), so that its default is a whole turn in either unit."""
    add_deg_option(parser, ", --from-q, --to-q, --via-q, --vmax, --amax, --start-angle, --sweep, --rpy, --to-rpy, "
                   "--pitch, --near")
    parser.set_defaults(sweep=None)


def motion_args_to_si(args, robot) -> None:
    """The motion options (``traj``, ``torques``) typed in degrees, in place in SI: ``--from-q``,
    ``--to-q``, ``--via-q`` (deg for revolute joints), ``--vmax`` (deg/s), ``--amax`` (deg/s^2),
    ``--start-angle`` and ``--sweep`` (deg). One ``--vmax``/``--amax`` value for an arm with both kinds of
    joint becomes one per joint (deg/s for the revolute ones, m/s for the prismatic ones)."""
    if getattr(args, "sweep", 0.0) is None:  # not given: a whole turn
        args.sweep = 360.0 if args.deg else 2 * math.pi
    if not getattr(args, "deg", False):
        return

    def joints(vals):
        return vals if vals is None else [float(v) for v in to_si(robot, vals, True)] if len(vals) == robot.dof \
            else vals

    args.from_q = joints(args.from_q)
    args.to_q = joints(args.to_q)
    if args.via_q:
        args.via_q = [joints(v) for v in args.via_q]
    for key in ("vmax", "amax"):
        vals = getattr(args, key)
        if vals is not None and len(vals) == 1:
            vals = list(vals) * robot.dof
        setattr(args, key, joints(vals))
    for key in ("start_angle", "sweep"):
        if getattr(args, key, None) is not None:
            setattr(args, key, math.radians(getattr(args, key)))


def warn_if_degrees(option: str, values, deg: bool) -> None:
    """Roll-pitch-yaw angles typed in degrees without ``--deg``: a value beyond a whole turn (2 pi rad) is
    read in radians all the same, with one warning line on stderr that says so."""
    import sys

    if deg or values is None or not any(abs(v) > 2 * math.pi for v in values):
        return
    print(f"kinedyn: warning: {option} {' '.join(f'{v:g}' for v in values)} is read in rad (more than a whole "
          "turn); add --deg if these are degrees", file=sys.stderr)


def pitch_in_rad(value: float, deg: bool) -> float:
    """A tool pitch typed in the command's unit, in rad; beyond a half turn it is refused with its unit (and, in
    radians, the hint that it was probably meant in degrees)."""
    from ._common import UsageError

    if deg:
        if not abs(value) <= 180:
            raise UsageError(f"--pitch must be an angle within +-180 deg, got {value:g}")
        return math.radians(value)
    if not abs(value) <= math.pi:
        hint = "; add --deg if it is in degrees" if math.isfinite(value) and abs(value) <= 180 else ""
        raise UsageError(f"--pitch must be an angle within +-pi rad (3.14159), got {value:g} rad{hint}")
    return float(value)


def check_bound(robot, name: str, values, bound: float, deg: bool, order: int = 0, why: str = "") -> None:
    """Refuse SI joint values (or rates, ``order`` 1 and 2) beyond +-``bound`` (SI) with one line that names the
    option and gives the bound and the value in the unit typed (degrees for revolute joints with ``deg``)."""
    import numpy as np

    from ._common import UsageError

    si = np.asarray(values, dtype=float)
    if si.size == 0 or not np.any(np.abs(si) > bound):
        return
    k = int(np.argmax(np.abs(si)))
    typed = float(shown(robot, si, deg)[k])
    within = f"+-{bound:g} {joint_unit(robot, False, order)}"
    if deg and np.any(robot.revolute):
        within += f" ({math.degrees(bound):g} {joint_unit(robot, True, order).split(' or ')[0]})"
    unit = ("deg" if deg and robot.revolute[k] else "rad") + ("", "/s", "/s^2")[order] if robot.revolute[k] else \
        "m" + ("", "/s", "/s^2")[order]
    raise UsageError(f"{name} must be within {within}{why}, got {typed:g} {unit} (joint {k + 1})")


def check_limits(robot, name: str, values, deg: bool) -> None:
    """Refuse SI joint values (n,) outside the robot's joint limits (to 1e-12 relative) with one line that names the
    option and gives the limits and the value in the unit typed (``--from-q is outside joint 1's limits [-100, 100]
    deg: q1 = 150 deg``): the planner's check (:func:`kinedyn.planning.points.check_within_limits`), said as typed."""
    from ..planning.motion import JointLimitError
    from ..planning.points import check_within_limits
    from ._common import UsageError

    try:
        check_within_limits(robot, values, name)
    except JointLimitError as exc:
        raise UsageError(exc.text(deg)) from None
