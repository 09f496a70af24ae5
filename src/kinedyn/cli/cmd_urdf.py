"""``kinedyn urdf [ROBOT.toml] [-o FILE]``: export the arm as URDF."""

from __future__ import annotations

from ._common import write_atomic


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "urdf", help="export the robot as URDF (for Pinocchio, MuJoCo, ROS)",
        description="Write the robot as URDF: links, joints with limits and friction, inertials. "
        "Gravity and rotor inertia have no URDF field and go into comments.")
    p.add_argument("file", nargs="?", metavar="ROBOT",
                   help="robot description (TOML, or a URDF to rewrite as kinedyn reads it); "
                   "default: the report's RRR arm (also --robot)")
    p.add_argument("--robot", metavar="FILE", help=argparse_suppress())
    p.add_argument("--tip", metavar="LINK", help="for a URDF robot: the chain's last link (default: the only leaf)")
    p.add_argument("-o", "--output", metavar="FILE", help="write to FILE instead of stdout")
    p.add_argument("--force", action="store_true", help="overwrite an existing output file")
    p.set_defaults(run=run)


def argparse_suppress():
    import argparse

    return argparse.SUPPRESS


def run(args) -> int:
    from ..io.urdf import to_urdf
    from ._common import UsageError, load_robot_warn

    if args.file and args.robot:
        raise UsageError("give the robot file once (ROBOT or --robot)")
    args.robot = args.file or args.robot
    robot = load_robot_warn(args)
    text = to_urdf(robot)
    if args.output and args.output != "-":
        write_atomic(args.output, text, args.force)
        print(f"wrote {args.output} ({robot.name}, {robot.dof} joints)")
    else:
        print(text, end="")
    return 0
