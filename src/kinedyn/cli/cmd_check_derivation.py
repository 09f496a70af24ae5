"""``kinedyn check-derivation FILE``: a hand derivation of M, V (or C), G, tau checked entry by entry."""

from __future__ import annotations


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "check-derivation", help="check a hand derivation of M, V, G, tau: which entries are wrong, where, why",
        description="Reads a derivation file (TOML: robot, symbols, angles, then [M], [C], [V], [G], [tau] "
        "entries as plain math text such as \"m3*L3**2/3 + m3*L2*L3*c3/2\"; format in docs/equations.md) and "
        "compares each entry with the closed form derived by `kinedyn equations`: correct, or wrong with the "
        "exact difference, a state where it differs and by how much, and the units of every term when "
        "masses and lengths are symbols. Then the structure: M symmetric and positive definite, "
        "dM/dt - 2C skew, G a gradient. Exit 0 when everything is right, 1 when something is wrong, "
        "2 for a malformed file.")
    p.add_argument("file", nargs="?", metavar="FILE", help="the derivation file (.toml)")
    p.add_argument("--report", action="store_true",
                   help="check the original report's own M, V and G (shipped with kinedyn) instead of FILE")
    p.add_argument("--robot", metavar="FILE", help="override the file's robot (a robot TOML file or a built-in arm)")
    p.add_argument("--write", metavar="NEW", help="write the original report's derivation (the one --report checks) "
                   "to the file NEW, a derivation to correct and check as yours, and stop")
    p.add_argument("--force", action="store_true", help="with --write: overwrite NEW if it exists")
    p.set_defaults(run=run)


def run(args) -> int:
    from ..symbolic.check import check_derivation, format_result, report_derivation_path
    from ._common import UsageError

    if args.write is not None:
        if args.file or args.report or args.robot:
            raise UsageError("--write writes the report's derivation to a file and stops: give it alone")
        from ._common import write_template

        path = write_template(args.write, report_derivation_path().read_text(encoding="utf-8"), "my_derivation.toml",
                              args.force)
        print(f"wrote {path}: the original report's derivation (with its errors); correct it, then "
              f"`kinedyn check-derivation {path}`")
        return 0
    if args.force:
        raise UsageError("--force goes with --write")
    if args.report == bool(args.file):
        raise UsageError("give a derivation FILE or --report (one of them)")
    path = report_derivation_path() if args.report else args.file
    robot = None
    if args.robot:
        from ._common import load_robot_warn

        robot = load_robot_warn(args)
    res = check_derivation(path, robot=robot)
    text = format_result(res)
    if args.report:
        text = text.replace(str(path), "the original report's derivation", 1)
    print(text, end="")
    if not res.ok:  # the one line every exit 1 ends with, on stderr (the details are above, on stdout)
        import sys

        from ._common import printable

        wrong = sum(not (e.correct and not e.units) for e in res.entries)
        failed = sum(c.ok is False for c in res.structure)
        where = "the original report's derivation" if args.report else printable(str(path))
        print(f"kinedyn: error: {where} has errors: {wrong} of {len(res.entries)} entries wrong"
              + (f", {failed} structure check{'s' if failed != 1 else ''} failed" if failed else ""), file=sys.stderr)
    return 0 if res.ok else 1
