"""``kinedyn analyze``: the report's study (for now its kinematic part), with the report's errors."""

from __future__ import annotations

from ._common import dumps


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "analyze", help="the built-in study of the report's arm (the default command)",
        description="The report's study of its RRR arm, done correctly: DH table, the hand at q = 0, "
                    "every inverse kinematics solution at the start (1.3, 1.3, 1.3) and end "
                    "(2, 2.5, 2.5) points, and where the original report differs.")
    p.add_argument("--json", action="store_true", help="print the study as JSON (SI: m, rad)")
    p.set_defaults(run=run)


def _num(x: float) -> str:
    return f"{x:.4f}".replace("-0.0000", "0.0000")


def _vec(v, digits: int = 4) -> str:
    return "(" + ", ".join(f"{float(x):.{digits}g}" for x in v) + ")"


def _angle(x: float) -> str:
    import math

    for frac, label in ((1.0, "pi"), (0.5, "pi/2")):
        if abs(abs(x) - frac * math.pi) < 1e-9:
            return ("-" if x < 0 else "") + label
    return f"{x:.4f}"


def _table(head, body, left=(0,)) -> list[str]:
    rows = ([head] if head else []) + list(body)
    widths = [max(len(r[k]) for r in rows) for k in range(len(rows[0]))]
    return ["  " + "  ".join(c.ljust(w) if k in left else c.rjust(w)
                             for k, (c, w) in enumerate(zip(r, widths, strict=True))).rstrip()
            for r in rows]


def render(study: dict) -> str:
    import textwrap

    import numpy as np

    robot = study["robot"]
    conv = "modified DH (Craig)" if robot.convention == "mdh" else "standard DH"
    out = [f"kinedyn analyze: the report's study, kinematic part ({robot.name})", "",
           f"DH table, {conv}:"]
    out += ["  " + line for line in str(robot).splitlines()[1:]]
    hand = [0.0 if abs(v) < 1e-12 * max(1.0, robot.reach) else float(v) for v in study["hand_at_q0"]]
    out += ["", f"Hand at q = 0: {_vec(hand)} m", "",
            "Inverse kinematics (every solution, each checked by forward kinematics):"]
    for label, table in study["points"].items():
        rows = table["solutions"]
        where = f"{label} {_vec(table['target'])} m"
        if not table["reachable"]:
            out.append(f"  {where}: unreachable: {table['reason']}")
            continue
        n_valid = sum(r["valid"] for r in rows)
        out.append(f"  {where}: {n_valid} solutions" + (f" ({table['reason']})" if table["reason"] else ""))
        wb = max(len("branch"), *(len(r["branch"]) for r in rows))
        out.append("    " + "branch".ljust(wb) + "".join(f"q{i} (rad)".rjust(11)
                                                        for i in range(1, robot.dof + 1))
                   + "  FK residual (m)")
        for r in rows:
            mark = "   <- the report's branch" if r["branch"] == table.get("report_branch") else ""
            res = "-" if r["residual"] is None else f"{r['residual']:.1e}"
            qs = "".join(f"{_num(v):>11}" if np.isfinite(v) else f"{'-':>11}" for v in r["q"])
            valid = "" if r["valid"] else "  (not valid)"
            out.append("    " + r["branch"].ljust(wb) + qs + f"  {res:>15}" + valid + mark)
    diff = study.get("report_differs")
    if diff:
        out += ["", "Where the original report differs (theta2 in rad; its theta1 and theta3 are right):"]
        head = ("point", "report", "kinedyn", "the report's angles put the hand at")
        body = [(row["point"], _num(row["report_theta2"]),
                 "-" if row["theta2"] is None else _num(row["theta2"]),
                 f"{_vec(row['report_hand'], 3)}, {row['report_miss']:.2f} m from the target")
                for row in diff["points"]]
        out += _table(head, body, left=(0, 3))
        out.append("  The report's Cramer's rule for theta2, re-run as printed (MATLAB code, Appendix B):")
        body = []
        for row in diff["points"]:
            c = row["cramer"]
            if c["theta2"] is None:
                body.append((row["point"], "det = 0", f"s2 = {c['det_s2']:.2g}/0",
                             f"c2 = {c['det_c2']:.2g}/0", "-> undefined"))
                continue
            body.append((row["point"], f"det = {c['det']:.2g}",
                         f"s2 = {c['det_s2']:.2g}/det = {c['s2'] + 0.0:.3g}",
                         f"c2 = {c['det_c2']:.2g}/det = {c['c2'] + 0.0:.3g}",
                         f"-> atan2(s2, c2) = {_angle(c['theta2'])}"))
        out += ["  " + line for line in _table(None, body, left=range(5))]
        for paragraph in diff["why"]:
            out += textwrap.wrap(paragraph, width=100, initial_indent="  ", subsequent_indent="  ")
    return "\n".join(out)


def run(args) -> int:
    from ..report.study import kinematic_study

    study = kinematic_study()
    if args.json:
        data = {k: v for k, v in study.items() if k != "robot"}
        data["robot"] = study["robot"].name
        print(dumps(data))
    else:
        print(render(study))
    return 0
