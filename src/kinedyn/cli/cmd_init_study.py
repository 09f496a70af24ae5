"""``kinedyn init-study FILE``: write the report's study as a commented study file to edit."""

from __future__ import annotations


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "init-study", help="write the report's study as a commented study file to edit",
        description="Write the original report's study (its arm, sweep, IK points, circle and cubic "
                    "motion) as a commented TOML file; `kinedyn analyze FILE` runs it.")
    p.add_argument("file", metavar="FILE", help="the study file to write (e.g. study.toml)")
    p.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    p.set_defaults(run=run)


def run(args) -> int:
    from ..io.study import study_template
    from ._common import write_template

    path = write_template(args.file, study_template(), "study.toml", args.force)
    print(f"wrote {path}: the report's study; edit it, then run: kinedyn analyze {path}")
    return 0
