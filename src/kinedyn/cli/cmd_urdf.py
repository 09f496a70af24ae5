"""``kinedyn urdf [ROBOT.toml] [-o FILE]``: export the arm as URDF."""

from __future__ import annotations

from ._common import add_robot_option, take_robot_argument, write_atomic


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "urdf", help="export the robot as URDF (for Pinocchio, MuJoCo, ROS)",
        description="Write the robot as URDF: links, joints with limits and friction, inertials. "
        "Gravity and rotor inertia have no URDF field and go into comments. A robot read from a URDF "
        "file gets its chain and the import's notes printed as `kinedyn robot` prints them (on stderr "
        "when the URDF goes to stdout).")
    add_robot_option(p, positional=True)  # a URDF too: rewritten as kinedyn reads it
    p.add_argument("-o", "--output", metavar="FILE", help="write to FILE instead of stdout")
    p.add_argument("--force", action="store_true", help="overwrite an existing output file")
    p.set_defaults(run=run)


def run(args) -> int:
    import sys

    from ..io.urdf import to_urdf
    from ._common import load_robot_warn
    from .cmd_robot import source_lines

    take_robot_argument(args)
    robot = load_robot_warn(args)
    text = to_urdf(robot)
    # where the arm came from and the import's notes, as `kinedyn robot` prints them (a URDF read in: meshes
    # ignored, fixed joints merged, links left out...); on stderr when the URDF itself goes to stdout
    notes = source_lines(robot)
    if args.output and args.output != "-":
        write_atomic(args.output, text, args.force)
        print(f"wrote {args.output} ({robot.name}, {robot.dof} joints)")
        if notes:
            print("\n".join(notes))
    else:
        print(text, end="")
        if notes:
            print("\n".join(notes), file=sys.stderr)
    return 0
