"""``kinedyn init-study FILE [--robot ARM]``: write a commented study file to edit: the report's study,
or a study of the arm ``--robot`` names (its IK points chosen for it, one motion)."""

from __future__ import annotations


def add_parser(subparsers) -> None:
    from ._common import add_robot_option
    from ._units import add_deg_option

    p = subparsers.add_parser(
        "init-study", help="write the report's study (or a study of --robot's arm) as a commented study file to edit",
        description="Write the original report's study (its arm, sweep, IK points, circle and cubic "
                    "motion) as a commented TOML file; with --robot, a study of that arm instead (its IK points "
                    "chosen for it: tool poses in front of it, gripper down, on an arm of 6 joints or more; where "
                    "the usual points are out of its reach, as on a SCARA, a gantry or a planar arm, the hand at "
                    "two joint vectors inside its limits; one motion between them that the planner carries out, "
                    "the sweep inside the limits of its prismatic joints). `kinedyn analyze FILE` runs it.")
    p.add_argument("file", metavar="FILE", help="the study file to write (e.g. study.toml)")
    add_robot_option(p)
    p.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    add_deg_option(p, deg_help="with --robot: write the study in degrees (angle_unit = \"deg\": its joint values and "
                   "rpy); the default for a robot file with angle_unit = \"deg\"",
                   rad_help="with --robot: write the study in radians (angle_unit = \"rad\"); the default for a "
                   "robot file in radians, a URDF file and a built-in arm")
    p.set_defaults(run=run)


def run(args) -> int:
    import os
    from pathlib import Path

    from ..io.study_template import robot_study_template, study_template
    from ._common import UsageError, load_robot_warn, write_template
    from ._units import resolve_unit

    if args.robot is None:
        if args.deg is not None:
            raise UsageError("--deg/--rad choose the unit of a study of --robot's arm; the report's study is in rad")
        path = write_template(args.file, study_template(), "study.toml", args.force)
        print(f"wrote {path}: the report's study; edit it, then run: kinedyn analyze {path}")
        return 0
    target = Path(args.file)  # the file can be written, before the work (the arm's IK and its motion)
    if target.is_dir():
        raise UsageError(f"{target} is a folder; give a file name such as {target / 'study.toml'}")
    if target.exists() and not args.force:
        raise UsageError(f"{target} exists; use --force to overwrite it")
    if not (target.parent if str(target.parent) else Path(".")).is_dir():
        raise UsageError(f"{target}: folder {target.parent} does not exist")
    robot = load_robot_warn(args)
    resolve_unit(args, args.robot)  # the robot file's angle_unit, unless --deg or --rad
    folder = Path(args.file).resolve().parent
    ref = args.robot
    if os.path.exists(args.robot):  # a file: named relative to the study's folder, as the study reads it
        file = Path(args.robot).resolve()
        ref = Path(os.path.relpath(file, folder)).as_posix()
        if os.path.commonpath([file, folder]) == file.anchor:  # no folder in common: its whole path
            ref = file.as_posix()
    text = robot_study_template(robot, ref, tip=args.tip, folder=folder, deg=args.deg)
    path = write_template(args.file, text, "study.toml", args.force)
    unit = "; angles in degrees" if args.deg else ""
    print(f"wrote {path}: a study of the {robot.name}{unit}; edit it, then run: kinedyn analyze {path}")
    return 0
