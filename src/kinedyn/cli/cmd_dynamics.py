"""``kinedyn dynamics --q ... --qd ... --qdd ...``: tau and its parts, M, C, g at one state."""

from __future__ import annotations

from ._common import add_json_option, add_robot_option, check_outputs, emit_json, joint_values, wrote_lines
from ._units import JSON_ANGLE_UNIT, add_deg_option, check_bound, joint_unit, shown


def add_parser(subparsers) -> None:
    from .cmd_fk import allow_negative_numbers

    p = subparsers.add_parser(
        "dynamics", help="inverse dynamics at one state: tau = M q'' + C q' + g (+ friction)",
        description="Joint torques at one state, split into inertial (M q''), Coriolis/centrifugal "
        "(C q') and gravity (g) parts (and friction when the robot has it), with M(q), C(q, q') "
        "and g(q). q' and q'' default to zero.")
    p.add_argument("--q", nargs="+", type=float, required=True, metavar="Q",
                   help="joint positions, in the robot file's angle_unit (rad, or deg with --deg; m for prismatic "
                   "joints)")
    p.add_argument("--qd", nargs="+", type=float, metavar="QD",
                   help="joint velocities (rad/s, or deg/s in degrees; m/s)")
    p.add_argument("--qdd", nargs="+", type=float, metavar="QDD",
                   help="joint accelerations (rad/s^2, or deg/s^2 in degrees; m/s^2)")
    p.add_argument("--f-tip", dest="f_tip", nargs=6, type=float, metavar=("FX", "FY", "FZ", "MX", "MY", "MZ"),
                   help="wrench the tool exerts on its environment, world frame: force (N) and moment about "
                   "the tool point (N m); adds J(q)^T f_tip to tau")
    add_robot_option(p)
    add_deg_option(p)
    add_json_option(p, "q, q', q'', M, C, C q', g, friction and tau")
    allow_negative_numbers(p)
    p.set_defaults(run=run)


def joint_vector(robot, values, name, default_zero=True, deg=False, order=0):
    """Joint values (``order`` 0), rates (1) or accelerations (2) of a --q/--qd/--qdd option (zeros when
    absent), in SI; with ``deg`` the revolute ones were typed in degrees (deg/s, deg/s^2); see
    :func:`._common.joint_values`."""
    return joint_values(robot, values, name, deg=deg, default_zero=default_zero, order=order)

def inertia_note(robot) -> str:
    links: dict = {}  # each model (in link order) and the links that have it, named where they differ
    for i, lk in enumerate(robot.links):
        if lk.inertial is not None:
            model = lk.inertial.model if lk.inertial.model != "cylinder" else f"cylinder r={lk.inertial.radius:g}"
            links.setdefault(model, []).append(str(i + 1))
    models = list(links) if len(links) == 1 else [f"{m} (link{'s' if len(k) > 1 else ''} {', '.join(k)})"
                                                  for m, k in links.items()]
    extras = []
    if robot.payload is not None:
        extras.append(f"payload {robot.payload.mass:g} kg")
    if any(lk.motor_inertia for lk in robot.links):
        extras.append("rotor inertia Jm G^2 on M's diagonal")
    if any(lk.viscous or lk.coulomb for lk in robot.links):
        extras.append("joint friction")
    return "inertia model: " + ", ".join(models) + ("; " + ", ".join(extras) if extras else "")


def mass_matrix_label(M) -> tuple[float, str]:
    """M's smallest eigenvalue and a truthful description: positive definite when it exceeds
    ``SINGULAR_RTOL`` times the largest (the test forward dynamics uses), singular otherwise."""
    import numpy as np

    from ..dynamics.forward import SINGULAR_RTOL

    eig = np.linalg.eigvalsh(M)
    lo, hi = float(eig[0]), float(eig[-1])
    if hi > 0 and lo > SINGULAR_RTOL * hi:
        return lo, f"symmetric positive definite, smallest eigenvalue {lo:.6g}"
    return lo, f"symmetric, singular: smallest eigenvalue {lo:.3g}"


def massless(robot) -> bool:
    """Every link (and the payload, if any) has zero mass."""
    return all(lk.inertial is not None and lk.inertial.mass == 0 for lk in robot.links) and (
        robot.payload is None or robot.payload.mass == 0)


def run(args) -> int:
    import sys

    import numpy as np

    from ..dynamics import coriolis_matrix, gravity_torque, mass_matrix, torque_components
    from .cmd_fk import load_robot_warn

    robot = load_robot_warn(args)
    check_outputs(args, ("json",))
    q = joint_vector(robot, args.q, "--q", deg=args.deg)
    qd = joint_vector(robot, args.qd, "--qd", deg=args.deg, order=1)
    qdd = joint_vector(robot, args.qdd, "--qdd", deg=args.deg, order=2)
    import math

    from ._common import UsageError

    if args.f_tip is not None and not all(math.isfinite(v) for v in args.f_tip):
        raise UsageError(f"--f-tip must be 6 finite numbers, got {args.f_tip}")
    # within these the recursions stay inside the float range for any robot the model accepts (lengths and
    # masses up to 1e12): the line names the option, not a product that overflowed inside
    for order, (name, vals) in enumerate((("--q", q), ("--qd", qd), ("--qdd", qdd))):
        check_bound(robot, name, vals, 1e12, args.deg, order)
    if np.any(np.abs(args.f_tip or ()) > 1e12):
        raise UsageError(f"--f-tip must be within +-1e+12 (N, N m), got {float(np.max(np.abs(args.f_tip))):g}")
    parts = torque_components(robot, q, qd, qdd, f_tip=args.f_tip)
    M = mass_matrix(robot, q)
    C = coriolis_matrix(robot, q, qd)
    g = gravity_torque(robot, q)
    min_eig, m_label = mass_matrix_label(M)
    if massless(robot):
        zero = not np.any(parts["total"]) and not np.any(M)
        print("kinedyn: warning: every link has zero mass" + (": all torques are zero" if zero else ""),
              file=sys.stderr)
    data = {"robot": robot.name, **JSON_ANGLE_UNIT, "q": q, "qd": qd, "qdd": qdd, "M": M,
            "min_eigenvalue": min_eig, "C": C,
            "C_qd": parts["coriolis"], "g": g, "M_qdd": parts["inertial"] + parts["rotor"],
            "friction": parts["friction"], "M_qdd_rotor": parts["rotor"],
            **({"f_tip": args.f_tip, "external": parts["external"]} if args.f_tip else {}),
            "tau": parts["total"],
            "sum": "tau = M_qdd + C_qd + g + friction" + (" + external" if args.f_tip else "")
                   + "; M_qdd_rotor is the rotors' part of M_qdd (Jm G^2 qdd), already in it",
            "units": "SI: N m (revolute) / N (prismatic); M in kg m^2 / kg"}
    if emit_json(args, data):
        return 0
    n = robot.dof
    from .._text import tidy, torque_scale

    # for printing, rounding noise as 0 (not 1e-16), judged against the arm's torques and M's largest entry
    tau_scale = torque_scale(robot)
    parts = dict(zip(parts, tidy(np.stack(list(parts.values())), tau_scale), strict=True))
    g = tidy(g, tau_scale)
    m_scale = float(np.max(np.abs(M), initial=0.0))
    M, C = tidy(M), tidy(C, m_scale * float(np.max(np.abs(qd), initial=0.0)))
    unit = ["N m" if r else "N" for r in robot.revolute]
    cols = ["inertial", "coriolis", "gravity"] + (["friction"] if np.any(parts["friction"]) else []) + (
        ["rotor"] if np.any(parts["rotor"]) else []) + (["external"] if "external" in parts else [])
    out = [f"Inverse dynamics of {robot.name} ({inertia_note(robot)})",
           *(f"  {name} = {_v(shown(robot, x, args.deg))} {joint_unit(robot, args.deg, k)}"
             for k, (name, x) in enumerate((("q  ", q), ("q' ", qd), ("q''", qdd))))]
    if "external" in parts:
        out.append(f"  f_tip = {_v(args.f_tip)}  (N, N m: the wrench the tool exerts, world frame)")
    out += ["", "tau = M(q) q'' + C(q, q') q' + g(q)" + (" + friction" if "friction" in cols else "")
            + (" + J(q)^T f_tip" if "external" in cols else "")
            + ("  (M(q) q'' = inertial of the links + rotor)" if "rotor" in cols else ""),
            f"{'joint':>6}" + "".join(f"{'Coriolis' if k == 'coriolis' else k:>13}" for k in cols) + f"{'tau':>13}"]
    for i in range(n):
        row = f"{i + 1:>6}" + "".join(f"{parts[k][i]:>13.6g}" for k in cols)
        out.append(row + f"{parts['total'][i]:>13.6g}  {unit[i]}")
    # units: kg m^2 and kg m^2/s between revolute joints (kg, kg/s between prismatic ones; mixed between both)
    rev = bool(np.all(robot.revolute))
    m_unit, c_unit, g_unit = ("kg m^2, ", "kg m^2/s; ", "N m") if rev else ("", "", "N m or N")
    out += ["", f"M(q) ({m_unit}{m_label}):"] + [_row(r) for r in M]
    out += ["", f"C(q, q') ({c_unit}Christoffel form: dM/dt - 2C is skew-symmetric):"] + [_row(r) for r in C]
    out += ["", f"g(q) = {_v(g)} {g_unit}  (the torque that holds the arm still)"]
    print("\n".join(out + wrote_lines(args)))
    return 0


def _v(x) -> str:
    return "(" + ", ".join(f"{v:.6g}" for v in x) + ")"


def _row(r) -> str:
    return "  " + "".join(f"{v:>13.6g}" for v in r)
