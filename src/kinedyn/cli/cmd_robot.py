"""``kinedyn robot``: the robot's DH table, segment lengths, masses and inertia model."""

from __future__ import annotations

from ._common import (
    add_json_option,
    add_robot_option,
    check_outputs,
    emit_json,
    load_robot_warn,
    take_robot_argument,
    wrote_lines,
)
from ._units import add_deg_option


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "robot", help="print a robot: DH table, lengths, masses, inertia model",
        description="Print a robot description: its DH table (like the report's Table 1), the "
                    "distances between consecutive frames, the hand at q = 0, and each link's mass, "
                    "centre of mass and inertia model.")
    add_robot_option(p, positional=True)
    add_deg_option(
        p,
        deg_help=("print angles (DH angles, joint limits, tool and base rpy, velocity limits in "
                  "deg/s) in degrees; without --deg or --rad they print in the robot file's "
                  "angle_unit (radians for URDF files and built-in arms); JSON stays SI (rad)"),
        rad_help="print angles in radians, whatever the robot file's angle_unit")
    add_json_option(p, "the robot (as the report's data/results.json holds it)", file_suffix=True)
    p.add_argument("--list", action="store_true", help="list the built-in arms, one a line, and stop")
    p.set_defaults(run=run)


def builtin_list() -> list[str]:
    """One line per built-in arm: the name ``--robot`` takes, its title, joints, convention and IK."""
    from ..model.presets import BUILTIN

    width = max(len(name) for name in BUILTIN)
    out = []
    for name, make in BUILTIN.items():
        robot = make()
        info = describe(robot)["inverse_kinematics"]
        dh = "modified DH" if robot.convention == "mdh" else "standard DH"
        mass = "masses" if robot.has_inertia else "no masses"
        out.append(f"{name:<{width}}  {robot.name}: {robot.dof} joints, {dh}, {mass}; IK of a position "
                   f"{info['position'].split(' (')[0]}, of a pose {info['pose'].split(' (')[0]}")
    return out


def describe(robot) -> dict:
    """The facts ``kinedyn robot`` prints, as plain data (SI units, angles in rad)."""
    import numpy as np

    from ..kinematics import fk_frames

    frames = fk_frames(robot, np.zeros(robot.dof))
    origins = frames[:, :3, 3]
    names = ["base"] + [str(i) for i in range(1, robot.dof + 1)] + ["tool"]
    segments = [{"from": names[k], "to": names[k + 1],
                 "length": float(np.linalg.norm(origins[k + 1] - origins[k]))}
                for k in range(len(names) - 1)]
    links = []
    for i, lk in enumerate(robot.links, 1):
        row = {"i": i, "name": lk.name, "joint": lk.joint, "alpha": lk.alpha, "a": lk.a, "d": lk.d,
               "theta": lk.theta, "offset": lk.offset, "direction": lk.direction,
               "limits": None if lk.limits is None else list(lk.limits),
               "joint_name": lk.joint_name, "velocity_limit": lk.velocity_limit, "effort_limit": lk.effort_limit,
               "viscous": lk.viscous, "coulomb": lk.coulomb, "coulomb_negative": lk.coulomb_pair[0],
               "motor_inertia": lk.motor_inertia, "gear_ratio": lk.gear_ratio}
        if lk.inertial is None:
            row.update(mass=None, com=None, inertia=None, inertia_model=None)
        else:
            ine = lk.inertial
            row.update(mass=ine.mass, com=ine.com, inertia=ine.inertia, inertia_model=ine.model)
            if ine.model != "tensor":
                row["bar_length"] = 2.0 * float(np.linalg.norm(ine.com))
            if ine.model == "cylinder":
                row["radius"] = ine.radius
        links.append(row)
    return {
        "name": robot.name, "dof": robot.dof, "convention": robot.convention, "links": links,
        "T_tool": robot.T_tool, "T_world_base": robot.T_world_base, "gravity": robot.gravity,
        "segments_at_q0": segments, "hand_at_q0": origins[-1], "has_inertia": robot.has_inertia,
        "inverse_kinematics": _ik_kind(robot),
        "payload": None if robot.payload is None else {
            "mass": robot.payload.mass, "com": robot.payload.com, "inertia": robot.payload.inertia},
    }


def _ik_kind(robot) -> dict:
    """Which IK ``kinedyn ik`` uses for positions and for poses: a closed form (and which) or numeric."""
    g = robot.ik_geometry
    if g.pose is not None:
        pose = f"closed form ({g.pose.family})"
    elif g.lowdof is not None:  # a position and the tool's pitch, or a pose the arm can hold
        pose = f"closed form ({g.lowdof.family}: a position with --pitch, or a pose it can hold)"
    else:
        pose = "numeric (redundant arm: the solution nearest --near)" if robot.dof > 6 else "numeric"
    position = "closed form" if g.position is not None else "numeric"
    if g.lowdof is not None and g.lowdof.approach is not None:   # a point alone: at the default pitch
        position = "closed form (at the default pitch, -90 deg, tool down; --near: the solution nearest it, numeric)"
    return {"position": position, "pose": pose}


def _g(x) -> str:
    x = float(x)
    return "0" if x == 0 else f"{x:.6g}"


def _vec(v) -> str:
    return "(" + ", ".join(_g(x) for x in v) + ")"


def render(robot, info: dict, deg: bool = False) -> str:
    """The text of ``kinedyn robot``; angles in degrees with ``deg``, else in rad (pi fractions where exact)."""
    import math

    conv = "modified DH (Craig)" if robot.convention == "mdh" else "standard DH"
    units = "lengths in m, angles in " + ("deg" if deg else "rad")
    out = [f"{robot.name}: {robot.dof} joints, {conv} ({units})"]
    out += ["  " + line for line in robot.summary_lines(deg=deg)] + [""]
    seg = ", ".join(f"{s['from']}->{s['to']} {_g(s['length'])}" for s in info["segments_at_q0"])
    out.append(f"distances between frame origins at q = 0 (m): {seg}")
    hand = [0.0 if abs(v) < 1e-12 * max(1.0, robot.reach) else v for v in info["hand_at_q0"]]
    out.append(f"hand at q = 0: {_vec(hand)} m")
    named = [row for row in info["links"] if row["joint_name"] or row["name"] != f"link {row['i']}"]
    if named:  # the joints' and links' own names (a URDF's), several a line, never one cut in two
        names = [f"q{row['i']}" + (f" {row['joint_name']}" if row["joint_name"] else "")
                 + (f" (link {row['name']})" if row["name"] != f"link {row['i']}" else "") for row in info["links"]]
        line = "joints:"
        for k, name in enumerate(names):
            piece = f" {name}" + ("," if k < len(names) - 1 else "")
            if len(line) + len(piece) > 110 and line.strip() != "joints:":
                out.append(line)
                line = " "
            line += piece
        out.append(line)
    for kind, verb, how in (("revolute", "turn", "turns about"), ("prismatic", "move", "moves along")):
        turned = [str(row["i"]) for row in info["links"] if row["direction"] < 0 and row["joint"] == kind]
        if turned:
            many = len(turned) > 1
            out.append(f"joint{'s' if many else ''} {', '.join(turned)} {verb}{'' if many else 's'} the other way "
                       f"(direction = -1): positive q {how} -z of the DH frame")
    rated = [row for row in info["links"] if row["velocity_limit"] is not None or row["effort_limit"] is not None]
    if rated:
        def unit(row, rev, lin):
            return rev if row["joint"] == "revolute" else lin

        parts = []
        for row in rated:
            v, e = row["velocity_limit"], row["effort_limit"]
            if v is not None and row["joint"] == "revolute" and deg:
                v = math.degrees(v)
            vs = "-" if v is None else f"{_g(v)} {unit(row, 'deg/s' if deg else 'rad/s', 'm/s')}"
            es = "-" if e is None else f"{_g(e)} {unit(row, 'N m', 'N')}"
            parts.append(f"{row['i']}: {vs}, {es}")
        import textwrap

        out.append(textwrap.fill("velocity and effort limits (joint: speed, torque): " + "; ".join(parts),
                                 width=110, subsequent_indent="  "))
    ik = info["inverse_kinematics"]
    out.append(f"inverse kinematics: positions {ik['position']}; poses {ik['pose']}")
    if info.get("source"):
        import textwrap

        out.append(textwrap.fill(f"source: {info['source']}", width=110, subsequent_indent="  "))
    if any(row["mass"] is not None for row in info["links"]):
        out += ["", "mass properties (link frame; inertia about the com, kg m^2):"]
        head = ("link", "mass kg", "com m", "inertia model", "Ixx", "Iyy", "Izz")
        rows = []
        for row in info["links"]:
            if row["mass"] is None:
                rows.append((str(row["i"]), "-", "-", "none (kinematics only)", "-", "-", "-"))
                continue
            model = row["inertia_model"]
            if model == "isotropic":
                model = f"isotropic m L^2/12, L = {_g(row['bar_length'])}"
            elif model == "rod":
                model = f"slender rod, L = {_g(row['bar_length'])}"
            elif model == "cylinder":
                model = f"cylinder r = {_g(row['radius'])}, L = {_g(row['bar_length'])}"
            else:
                model = "full tensor"
            inertia = row["inertia"]
            rows.append((str(row["i"]), _g(row["mass"]), _vec(row["com"]), model,
                         *(_g(inertia[k][k]) for k in range(3))))
        from .._text import text_table

        out += ["  " + line for line in text_table(head, rows, left=(3,))]
        if not info["has_inertia"]:
            out.append("  (dynamics need a mass on every link)")
    else:
        out.append("no mass properties: kinematics only")
    out += _drive_lines(info)
    return "\n".join(out)


def _drive_lines(info: dict) -> list[str]:
    """The joints' friction, rotor inertia and gear ratio (joint side; rotor inertia motor side), when any
    joint has one, each value with its unit (N m s/rad or N s/m for viscous friction)."""
    from .._text import text_table, unit_of

    rows = info["links"]
    if not any(r["viscous"] or r["coulomb"] or r["coulomb_negative"] or r["motor_inertia"] or r["gear_ratio"] != 1
               for r in rows):
        return []

    def cell(x, kind, rev):
        return "0" if x == 0 else f"{_g(x)} {unit_of(kind, rev)}"

    head = ("joint", "viscous", "Coulomb q' > 0", "Coulomb q' < 0", "rotor inertia", "gear ratio")
    body = [(str(r["i"]), cell(r["viscous"], "viscous", r["joint"] == "revolute"),
             cell(r["coulomb"], "coulomb", r["joint"] == "revolute"),
             cell(r["coulomb_negative"], "coulomb", r["joint"] == "revolute"),
             "0" if r["motor_inertia"] == 0 else f"{_g(r['motor_inertia'])} kg m^2", _g(r["gear_ratio"]))
            for r in rows]
    return ["", "drives (friction at the joint, rotor inertia at the motor):"] + \
        ["  " + line for line in text_table(head, body)]


def source_lines(robot) -> list[str]:
    """Where the arm came from and the import's notes (:meth:`RobotSource.lines`), for a URDF arm or a TOML file
    that keeps a URDF's left-out links; [] for other arms (a built-in arm's source is in :func:`render`)."""
    src = robot.source
    if src is None or not (src.kind == "urdf" or src.notes or src.left_out):
        return []
    return src.lines()


def run(args) -> int:
    from ._common import UsageError

    if args.list:
        if args.file or args.robot or args.json or args.deg is not None:
            raise UsageError("--list takes no robot and no other option")
        print("\n".join(builtin_list()))
        return 0
    take_robot_argument(args)
    robot = load_robot_warn(args)
    check_outputs(args, ("json",))
    info = describe(robot)
    import os

    from ..model.presets import builtin_source

    if args.robot and not os.path.exists(args.robot) and builtin_source(args.robot):
        info["source"] = builtin_source(args.robot)
    src = robot.source
    if src is not None and src.kind == "urdf":  # where the arm came from: robot.source (model/source.py)
        info["urdf"] = {"source": src.file, "root": src.root, "tip": src.tip, "tip_given": src.tip_given,
                        "chain": list(src.chain), "joints": list(src.joints), "notes": list(src.notes),
                        "warnings": list(src.warnings)}
    if src is not None and src.left_out:  # a URDF's links off the chain (a TOML file's left_out_links)
        info["left_out_links"] = list(src.left_out)
    if emit_json(args, info):
        return 0
    print(render(robot, info, deg=args.deg))
    lines = source_lines(robot)
    if lines:
        print("\n" + "\n".join(lines))
    for line in wrote_lines(args):
        print(line)
    return 0
