"""``kinedyn init FILE``: write the report's arm as a commented robot description to start from (or a built-in
arm, or the 4-axis desktop arm in degrees the help's examples use)."""

from __future__ import annotations

from ._common import write_template

#: Arms ``init --preset`` writes that are not built-in arms: a file shipped with kinedyn, and what it is.
FILE_PRESETS = {"desktop4": ("desktop4_deg.toml", "a 4-axis desktop arm (waist, shoulder, elbow, wrist pitch) "
                             "written in degrees")}


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "init", help="write a commented robot description (the report's arm) to edit",
        description="Write the report's RRR arm as a commented TOML robot description. Edit it and "
                    "pass it to other commands with --robot FILE.")
    p.add_argument("file", metavar="FILE", help="the file to write, e.g. my_arm.toml")
    from ..model.presets import BUILTIN

    p.add_argument("--preset", choices=(*BUILTIN, *FILE_PRESETS), default="rrr",
                   help="which arm to write: rrr (the report's, with comments; the default), a built-in arm ("
                   + ", ".join(name for name in BUILTIN if name != "rrr") + "), or desktop4: "
                   + FILE_PRESETS["desktop4"][1] + ", commented (the arm of the --help examples' arm_deg.toml)")
    p.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    p.set_defaults(run=run)


def run(args) -> int:
    from ..io.robot_write import init_template, robot_to_toml
    from ..model.presets import builtin_robot

    if args.preset == "rrr":
        text, what = init_template(), "the report's RRR arm, commented"
    elif args.preset in FILE_PRESETS:
        from importlib.resources import files

        name, what = FILE_PRESETS[args.preset]
        text = files("kinedyn").joinpath("data", name).read_text(encoding="utf-8")
    else:
        robot = builtin_robot(args.preset)
        text = robot_to_toml(robot)  # (the schema is explained in the file plain `kinedyn init` writes)
        what = robot.name
    path = write_template(args.file, text, "my_arm.toml", args.force)
    print(f"wrote {path}: {what}; edit it, then e.g. `kinedyn robot {path}`")
    return 0
