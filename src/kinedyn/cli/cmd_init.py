"""``kinedyn init FILE``: write the report's arm as a commented robot description to start from."""

from __future__ import annotations

from ._common import write_template


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "init", help="write a commented robot description (the report's arm) to edit",
        description="Write the report's RRR arm as a commented TOML robot description. Edit it and "
                    "pass it to other commands with --robot FILE.")
    p.add_argument("file", metavar="FILE", help="the file to write, e.g. my_arm.toml")
    from ..model.presets import BUILTIN

    p.add_argument("--preset", choices=tuple(BUILTIN), default="rrr",
                   help="which arm to write: rrr (the report's, with comments; the default), or a built-in arm: "
                   + ", ".join(name for name in BUILTIN if name != "rrr"))
    p.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    p.set_defaults(run=run)


def run(args) -> int:
    from ..io.robot_write import init_template, robot_to_toml
    from ..model.presets import builtin_robot

    if args.preset == "rrr":
        text, what = init_template(), "the report's RRR arm, commented"
    else:
        robot = builtin_robot(args.preset)
        text = robot_to_toml(robot)  # (the schema is explained in the file plain `kinedyn init` writes)
        what = robot.name
    path = write_template(args.file, text, "my_arm.toml", args.force)
    print(f"wrote {path}: {what}; edit it, then e.g. `kinedyn robot {path}`")
    return 0
