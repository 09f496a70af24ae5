"""``kinedyn fk Q1 Q2 ...``: the tool pose (and, with --frames, every frame's origin) for one q."""

from __future__ import annotations

from ._common import (
    add_json_option,
    add_robot_option,
    allow_negative_numbers,
    check_outputs,
    emit_json,
    joint_values,
    load_robot_warn,
    wrote_lines,
)
from ._units import JSON_ANGLE_UNIT, add_deg_option, rpy_shown


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "fk", help="forward kinematics: the tool pose for joint values Q1 Q2 ...",
        description="Forward kinematics: the tool pose (4x4 matrix, position, roll-pitch-yaw) for "
                    "one set of joint values. Negative values are fine: kinedyn fk 0.3 -0.7 1.1")
    p.add_argument("q", metavar="Q", nargs="+", type=float,
                   help="joint values, one per joint, in the robot file's angle_unit (rad, or deg with --deg; m for "
                   "prismatic joints)")
    add_robot_option(p)
    add_deg_option(p, " and the tool's rpy")
    p.add_argument("--frames", action="store_true", help="also print every joint frame's origin")
    add_json_option(p, "q, the tool pose, its position and rpy (and the frames)", file_suffix=True)
    allow_negative_numbers(p)
    p.set_defaults(run=run)


def pose_facts(T) -> dict:
    """Position and URDF roll-pitch-yaw of a (4, 4) pose."""
    from ..transforms import matrix_to_rpy

    return {"T": T, "position": T[:3, 3], "rpy": matrix_to_rpy(T[:3, :3])}


def _f6(x) -> str:
    """Six decimals; a value that rounds to zero without its sign."""
    return f"{round(float(x), 6) + 0.0:.6f}"


def run(args) -> int:
    import math

    import numpy as np

    from ..kinematics import fk_frames
    from ..planning.branch import pitch_arm

    robot = load_robot_warn(args)
    check_outputs(args, ("json",))
    q = joint_values(robot, args.q, "Q", deg=args.deg)
    from ..planning.motion import JOINT_BOUND
    from ._units import check_bound

    check_bound(robot, "Q", q, JOINT_BOUND, args.deg)
    frames = fk_frames(robot, q)
    tool = pose_facts(frames[-1])
    names = ["base"] + [f"joint {i}" for i in range(1, robot.dof + 1)] + ["tool"]
    pitch = None
    if pitch_arm(robot):  # a waist and three pitch axes: the pitch that ik/traj --pitch take
        from ..kinematics.inverse_lowdof import tool_pitch

        pitch = float(tool_pitch(robot, q))
    if args.json:
        out = {"robot": robot.name, **JSON_ANGLE_UNIT, "q": q, **tool}
        if pitch is not None:
            out["pitch"] = pitch
        if args.frames:
            out["frames"] = [{"frame": n, "origin": T[:3, 3], "T": T}
                             for n, T in zip(names, frames, strict=True)]
        if emit_json(args, out):
            return 0

    unit = "deg" if args.deg else "rad"
    show_q = np.where(robot.revolute, np.degrees(q), q) if args.deg else q
    rpy = rpy_shown(tool["rpy"], args.deg, 6)
    x, y, z = (_f6(v) for v in tool["position"])
    lines = [f"{robot.name}: q = ({', '.join(f'{v + 0.0:.6g}' for v in show_q)}) "
             f"({unit}{', m for prismatic joints' if not robot.revolute.all() else ''})",
             f"tool position (m):  x = {x}  y = {y}  z = {z}",
             f"tool rpy ({unit}):     roll = {_f6(rpy[0])}  pitch = {_f6(rpy[1])}  yaw = {_f6(rpy[2])}"
             "   (R = Rz(yaw) Ry(pitch) Rx(roll))"]
    if pitch is not None:
        down = "-90" if args.deg else "-1.570796"
        lines.append(f"tool pitch ({unit}):   {_f6(math.degrees(pitch) if args.deg else pitch)}   (its approach "
                     f"direction from the horizontal, {down} straight down: what ik and traj --pitch take)")
    lines.append("tool pose T_world_tool:")
    for row in frames[-1]:
        lines.append("  [" + "  ".join(f"{_f6(v):>10}" for v in row) + " ]")
    if args.frames:
        lines.append("frame origins in the world (m):")
        w = max(len(n) for n in names)
        for n, T in zip(names, frames, strict=True):
            lines.append(f"  {n:<{w}}  " + "  ".join(f"{_f6(v):>10}" for v in T[:3, 3]))
    print("\n".join([*lines, *wrote_lines(args)]))
    return 0
