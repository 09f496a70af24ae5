"""``kinedyn init FILE``: write the report's arm as a commented robot description to start from."""

from __future__ import annotations

from ._common import write_template


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "init", help="write a commented robot description (the report's arm) to edit",
        description="Write the report's RRR arm as a commented TOML robot description. Edit it and "
                    "pass it to other commands with --robot FILE.")
    p.add_argument("file", metavar="FILE", help="the file to write, e.g. my_arm.toml")
    p.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    p.set_defaults(run=run)


def run(args) -> int:
    from ..io.config import init_template

    path = write_template(args.file, init_template(), "my_arm.toml", args.force)
    print(f"wrote {path}: the report's RRR arm, commented; edit it, then e.g. "
          f"`kinedyn robot --robot {path}`")
    return 0
