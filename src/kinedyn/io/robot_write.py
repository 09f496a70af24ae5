"""Robot descriptions written as TOML: :func:`robot_to_dict`, :func:`robot_to_toml`, :func:`save_robot`
(every float with ``repr`` and angles in radians, so ``load_robot(p) == robot`` after
``save_robot(robot, p)``, bit for bit), and the commented template :func:`init_template` that
``kinedyn init`` writes. The schema and the reader are in :mod:`.config`.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from ..errors import InputError
from ..model import Frame, Inertial, Robot
from .config import _toml_str

__all__ = ["init_template", "robot_to_dict", "robot_to_toml", "save_robot"]


def robot_to_dict(robot: Robot) -> dict:
    """The description of ``robot`` as plain data (the schema's tables; angles in radians).

    Optional keys are written only where they differ from their defaults, so the result is what a
    person would write; :func:`robot_from_dict` builds an equal robot from it.
    """
    if not isinstance(robot, Robot):
        raise TypeError(f"robot must be a kinedyn Robot, got {type(robot).__name__}")
    out = {"name": robot.name, "convention": robot.convention, "angle_unit": "rad",
           "gravity": [float(g) for g in robot.gravity]}
    for key in ("world_name", "tool_name", "tool_parent", "tool_joint_name"):
        if getattr(robot, key):
            out[key] = getattr(robot, key)
    if robot.source is not None and robot.source.left_out:  # a URDF's links off the chain, left out
        out["left_out_links"] = list(robot.source.left_out)
    links = []
    for i, lk in enumerate(robot.links, 1):
        row = {"alpha": lk.alpha, "a": lk.a, "d": lk.d, "offset": lk.offset, "joint": lk.joint}
        if lk.direction != 1:
            row["direction"] = lk.direction
        if lk.theta != 0.0:
            row["theta"] = lk.theta
        if lk.limits is not None:
            row["limits"] = [float(lk.limits[0]), float(lk.limits[1])]
        if lk.inertial is not None:
            row.update(_inertial_to_dict(lk.inertial))
        for key, default in (("viscous", 0.0), ("coulomb", 0.0), ("motor_inertia", 0.0),
                             ("gear_ratio", 1.0)):
            if getattr(lk, key) != default:
                row[key] = getattr(lk, key)
        if lk.coulomb_negative is not None:
            row["coulomb"] = list(lk.coulomb_pair)
        for key in ("velocity_limit", "effort_limit"):
            if getattr(lk, key) is not None:
                row[key] = getattr(lk, key)
        if lk.name != f"link {i}":
            row["name"] = lk.name
        if lk.joint_name:
            row["joint_name"] = lk.joint_name
        if lk.parent:
            row["parent"] = lk.parent
        if lk.frame is not None:
            row["frame"] = _frame_to_dict(lk.frame) or {"xyz": [0.0, 0.0, 0.0]}
        links.append(row)
    out["link"] = links
    for key in ("tool", "base"):
        frame = _frame_to_dict(getattr(robot, key))
        if frame is not None:
            out[key] = frame
    if robot.payload is not None:
        out["payload"] = _inertial_to_dict(robot.payload)
    if robot.fixed_links:
        out["fixed_link"] = [{"name": fl.name, "parent": fl.parent} | ({"joint_name": fl.joint_name} if fl.joint_name
                                                                        else {}) | (_frame_to_dict(fl.frame) or {})
                             for fl in robot.fixed_links]
    return out


def _inertial_to_dict(inertial: Inertial) -> dict:
    spec = inertial.spec
    if not isinstance(spec, list):
        # A shorthand is written as such only if it rebuilds the very same tensor.
        rebuilt = Inertial.from_spec(inertial.mass, inertial.com, spec)
        if rebuilt != inertial:
            spec = inertial.inertia.tolist()
    return {"mass": inertial.mass, "com": inertial.com.tolist(), "inertia": spec}


def _frame_to_dict(frame: Frame) -> dict | None:
    if frame == Frame.identity():
        return None
    if frame.kind == "dh":
        alpha, a, theta, d, convention = frame.values
        out = {"alpha": alpha, "a": a, "theta": theta, "d": d}
        if convention != "mdh":
            out["convention"] = convention
        return out
    if frame.kind == "xyz":
        xyz, rpy = frame.values
        out = {"xyz": list(xyz)}
        if any(r != 0.0 for r in rpy):
            out["rpy"] = list(rpy)
        return out
    return {"matrix": frame.matrix.tolist()}


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int | float):
        x = float(v)
        if not math.isfinite(x):
            raise InputError(f"cannot write a non-finite number {x} to a robot description")
        return repr(x)
    if isinstance(v, str):
        return _toml_str(v)
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def robot_to_toml(robot: Robot) -> str:
    """The TOML text :func:`save_robot` writes (floats with ``repr``, angles in radians)."""
    data = robot_to_dict(robot)
    lines = ["# kinedyn robot description (written by kinedyn.save_robot; SI units, angles in rad)"]
    lines += ["# " + "".join(ch if ch.isprintable() else " " for ch in line.strip())
              for line in _source_lines(robot.source)] + [""]
    lines += [f"{key} = {_toml_value(data[key])}" for key in ("name", "convention", "angle_unit",
                                                                 "gravity", "world_name", "tool_name",
                                                                 "tool_parent", "tool_joint_name",
                                                                 "left_out_links")
              if key in data]
    for row in data["link"]:
        lines += ["", "[[link]]"] + [f"{k} = {_toml_value(v)}" for k, v in row.items()]
    for key in ("tool", "base", "payload"):
        if key in data:
            lines += ["", f"[{key}]"] + [f"{k} = {_toml_value(v)}" for k, v in data[key].items()]
    for row in data.get("fixed_link", ()):
        lines += ["", "[[fixed_link]]"] + [f"{k} = {_toml_value(v)}" for k, v in row.items()]
    return "\n".join(lines) + "\n"


def _source_lines(source) -> list[str]:
    """Where a robot read from URDF came from (its chain, tip and the import's notes), as the file's first
    comments: the TOML file is then the whole story of the arm. Nothing for other robots."""
    if source is None or source.kind != "urdf":
        return []
    return ["converted from " + source.lines()[0].removeprefix("read from ")] + source.lines()[1:]


def save_robot(robot: Robot, path) -> Path:
    """Write ``robot`` to a TOML file that :func:`load_robot` reads back exactly.

    The file is written atomically (a temporary file in the same folder, then a rename); an
    existing file is replaced. Returns the path.
    """
    from ._atomic import replace_atomically

    path = Path(os.fspath(path))
    replace_atomically(path, robot_to_toml(robot))
    return path


# ------------------------------------------------------------------------------------------------
# the template `kinedyn init` writes
# ------------------------------------------------------------------------------------------------
_TEMPLATE = '''\
# kinedyn robot description: the arm of the original report, an RRR waist-shoulder-elbow arm
# (the first three joints of a PUMA 560), written by `kinedyn init`. Edit it, then use it with
#     kinedyn robot --robot FILE        kinedyn ik 1.3 1.3 1.3 --robot FILE
# or in Python:  robot = kinedyn.load_robot("FILE")
#
# Units are SI: m, kg, kg m^2. Angles are in radians, or in degrees with angle_unit = "deg"
# (which then applies to alpha, theta, rpy, and to offset and limits of revolute joints).
# Unknown keys are errors, so a typo never goes unnoticed.

name = "RRR arm of the report (waist, shoulder, elbow)"
convention = "mdh"           # "mdh": modified (Craig) DH, row i = Rx(alpha) Tx(a) Rz(theta) Tz(d)
                             # "dh":  standard DH,        row i = Rz(theta) Tz(d) Tx(a) Rx(alpha)
angle_unit = "rad"           # or "deg"; switching it also means rewriting every angle below in degrees
                             # (alpha = 90, offset = 90), or the arm silently changes shape
gravity = [0.0, 0.0, -9.81]  # m/s^2, in the world frame

# One [[link]] table per joint, base to tip. Required keys: alpha, a, d (in MDH alpha and a
# belong to the previous axis: the row is alpha_{i-1}, a_{i-1}, d_i, theta_i).
# The joint variable q_i is added to theta (revolute) or to d (prismatic), together with offset:
# theta_i = offset + direction * q_i.
# Optional keys:
#   joint = "revolute"        or "prismatic"
#   offset = 0.0              added to the joint variable (rad, or m for a prismatic joint)
#   direction = 1             -1: the joint turns the other way (positive q turns about -z;
#                             a URDF <axis xyz="0 0 -1"/>); q, limits and torques stay the joint's own
#   theta = 0.0               a fixed angle (what a prismatic joint uses for theta)
#   limits = [lower, upper]   joint limits (rad, or m for a prismatic joint)
#   name = "shoulder"
#   mass, com, inertia        needed only for dynamics; once mass is given, com and inertia
#                             are required too:
#     mass = 0.05             kg
#     com = [x, y, z]         centre of mass in this link's frame (MDH: the frame at joint i;
#                             standard DH: the frame at the link's far end), m
#     inertia = "isotropic"   about the com, one of
#         "isotropic"         m L^2/12 about every axis (the report's model)
#         "rod"               a slender rod: m L^2/12 across it, nothing along it
#         {cylinder = 0.02}   a solid cylinder of that radius
#         [[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]]   a full tensor, kg m^2
#                             The shorthands describe a uniform bar from the frame origin
#                             through the com, of length L = 2 |com|.
#   viscous = 0.0             joint viscous friction, N m s/rad (N s/m)
#   coulomb = 0.0             joint Coulomb friction, N m (N); [negative, positive] when the
#                             two directions differ, e.g. [0.25, 0.3]
#   motor_inertia = 0.0       rotor inertia on the motor side, kg m^2
#   gear_ratio = 1.0          the reflected inertia motor_inertia * gear_ratio^2 adds to M(q)
#   velocity_limit, effort_limit   the joint's rated speed (rad/s, m/s) and torque (N m, N)
#   joint_name = "waist"      the joint's own name, and
#   frame = {xyz = [0.0, 0.0, 0.1], rpy = [0.0, 0.0, 0.0]}   the link's own frame in its joint frame:
#                             what a URDF read by kinedyn keeps, with world_name, tool_name and
#                             [[fixed_link]] tables (docs/conventions.md, "URDF export")

# Link 1: the waist, on top of a pedestal of height L1 = 1 m.
[[link]]
alpha = 0.0
a = 0.0
d = 1.0
offset = 0.0
joint = "revolute"
mass = 0.05
com = [0.0, 0.0, -0.5]       # frame 1 sits on top of the pedestal; its middle is below
inertia = "isotropic"

# Link 2: the shoulder and the upper arm, L2 = 3 m.
[[link]]
alpha = 1.5707963267948966   # pi/2
a = 0.0
d = 0.0
offset = 1.5707963267948966  # pi/2: at q = 0 the arm stands straight up
joint = "revolute"
mass = 0.05
com = [1.5, 0.0, 0.0]        # L2 / 2, mid upper arm (spanned by the next row's a = L2)
inertia = "isotropic"        # the shorthand's bar length is 2 |com|: change com with the length

# Link 3: the elbow and the forearm, L3 = 3 m.
[[link]]
alpha = 0.0
a = 3.0                      # L2 (move link 2's com with it)
d = 0.0
offset = 0.0
joint = "revolute"
mass = 0.05
com = [1.5, 0.0, 0.0]        # L3 / 2, mid forearm (spanned by the tool's a = L3)
inertia = "isotropic"

# The tool point, fixed in the last link's frame. One of:
#   one more DH row (alpha, a, theta, d), MDH: Rx(alpha) Tx(a) Rz(theta) Tz(d)
#       (add convention = "dh" for a standard DH row);
#   xyz = [x, y, z] with optional rpy = [roll, pitch, yaw] (URDF order: R = Rz(yaw) Ry(pitch) Rx(roll));
#   matrix = [[...], [...], [...], [...]] (4x4).
[tool]
alpha = 0.0
a = 3.0                      # L3: the hand is 3 m along the forearm
theta = 0.0
d = 0.0

# Optional: where the arm's base sits in the world (same forms as [tool]; identity if absent).
# [base]
# xyz = [0.0, 0.0, 0.0]
# rpy = [0.0, 0.0, 0.0]

# Optional: a payload fixed to the tool frame; com (tool frame) and inertia (about the com)
# default to a point mass at the tool point.
# [payload]
# mass = 0.5
# com = [0.0, 0.0, 0.0]
# inertia = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
'''


def init_template() -> str:
    """The commented TOML text ``kinedyn init`` writes: the report's arm, loading to ``kinedyn.rrr()``."""
    return _TEMPLATE
