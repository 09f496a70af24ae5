"""``kinedyn analyze``: the report's study (for now its kinematic part), with the report's errors."""

from __future__ import annotations

from functools import partial

from .._text import text_table
from ._common import add_json_option, check_outputs, dumps, emit, wrote_lines
from ._units import add_deg_option


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "analyze", help="run a study and write its report (default: the report's RRR arm)",
        description="Run a whole study from one file (default: the original report's study of its RRR "
                    "arm, done correctly) and write a report folder: report.html (opens offline), "
                    "report.md, figures (PNG, SVG, GIF) and every number as CSV and JSON.")
    p.add_argument("study", nargs="?", metavar="STUDY",
                   help="study file (TOML; `kinedyn init-study FILE` writes one to edit); default: the "
                        "built-in study")
    p.add_argument("-o", "--output", metavar="DIR", default="kinedyn-report",
                   help="report folder (default: ./kinedyn-report)")
    p.add_argument("--force", action="store_true",
                   help="replace an existing report folder (only one that kinedyn wrote, or an empty one)")
    p.add_argument("--no-animation", action="store_true",
                   help="skip the GIF/MP4 animations (fast; stills are drawn instead)")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    add_json_option(p, "the study's numbers (the report's data/results.json)", file_suffix=True, force=False)
    add_deg_option(
        p,
        deg_help=("print the summary's angles in degrees (rates in deg/s, deg/s^2); without --deg or "
                  "--rad they print in the study's angle_unit, else its robot file's (radians for "
                  "URDF files and built-in arms). The study file is read in its own unit either way; "
                  "JSON and CSV stay SI"),
        rad_help="print the summary's angles in radians, whatever the study's angle_unit")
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


_table = partial(text_table, indent="  ")  # the CLI's tables: two spaces in


def render(study) -> str:
    """The kinematic study (:class:`~kinedyn.report.data.KinematicStudy`) as text: the DH table, the hand
    at q = 0, the IK tables and where the original report differs (with its Cramer's rule re-run)."""
    robot = study.robot
    conv = "modified DH (Craig)" if robot.convention == "mdh" else "standard DH"
    out = [f"kinedyn analyze: the report's study, kinematic part ({robot.name})", "",
           f"DH table, {conv}:"]
    out += ["    " + line for line in robot.summary_lines()]
    hand = [0.0 if abs(v) < 1e-12 * max(1.0, robot.reach) else float(v) for v in study.hand_at_q0]
    out += ["", f"Hand at q = 0: {_vec(hand)} m", ""]
    out += _ik_lines(study) + _differs_lines(study, cramer=True)
    return "\n".join(out)


def _ik_lines(study, deg: bool = False) -> list[str]:
    """Every IK solution at the study's points, each with its FK residual; the report's branch marked;
    angles in degrees with ``deg``."""
    import numpy as np

    from ._units import angle_unit, shown

    robot = study.robot
    out = ["Inverse kinematics (every solution, each checked by forward kinematics):"]
    for label, table in study.points.items():
        rows = table.solutions
        where = f"{label} {_vec(table.target)} m"
        if not table.reachable:
            out.append(f"  {where}: unreachable: {table.reason}")
            continue
        n_valid = sum(r.valid for r in rows)
        out.append(f"  {where}: {n_valid} solutions" + (f" ({table.reason})" if table.reason else ""))
        wb = max(len("branch"), *(len(r.branch) for r in rows))
        out.append("    " + "branch".ljust(wb) + "".join(f"q{i} ({angle_unit(deg) if rev else 'm'})".rjust(11)
                                                        for i, rev in enumerate(robot.revolute, 1))
                   + "  FK residual (m)")
        for r in rows:
            mark = "   <- the report's branch" if r.branch == study.report_branch.get(label) else ""
            res = "-" if r.residual is None else f"{r.residual:.1e}"
            qs = "".join(f"{_num(v):>11}" if np.isfinite(v) else f"{'-':>11}" for v in shown(robot, r.q, deg))
            valid = "" if r.valid else ("  (outside the joint limits)" if r.reaches else "  (not valid)")
            out.append("    " + r.branch.ljust(wb) + qs + f"  {res:>15}" + valid + mark)
    return out


def _differs_lines(study, cramer: bool) -> list[str]:
    """Where the original report's theta2 differs, and (``cramer``) its Cramer's rule re-run."""
    import textwrap

    diff = study.report_differs
    if not diff:
        return []
    out = ["", "Where the original report differs (theta2 in rad; its theta1 and theta3 are right):"]
    head = ("point", "report", "kinedyn", "the report's angles put the hand at")
    body = [(row.point, _num(row.report_theta2),
             "-" if row.theta2 is None else _num(row.theta2),
             f"{_vec(row.report_hand, 3)}, {row.report_miss:.2f} m from the target")
            for row in diff.points]
    out += _table(head, body, left=(0, 3))
    if not cramer:
        return out
    out.append("  The report's Cramer's rule for theta2, re-run as printed (MATLAB code, Appendix B):")
    body = []
    for row in diff.points:
        c = row.cramer
        if c.theta2 is None:
            body.append((row.point, "det = 0", f"s2 = {c.det_s2:.2g}/0",
                         f"c2 = {c.det_c2:.2g}/0", "-> undefined"))
            continue
        body.append((row.point, f"det = {c.det:.2g}",
                     f"s2 = {c.det_s2:.2g}/det = {c.s2 + 0.0:.3g}",
                     f"c2 = {c.det_c2:.2g}/det = {c.c2 + 0.0:.3g}",
                     f"-> atan2(s2, c2) = {_angle(c.theta2)}"))
    out += ["  " + line for line in _table(None, body, left=range(5))]
    for paragraph in diff.why:
        out += textwrap.wrap(paragraph, width=100, initial_indent="  ", subsequent_indent="  ")
    return out


def render_summary(study, data, out, deg: bool = False) -> str:
    """The terminal summary: IK at the study's points, where the report differs, torques, files; angles,
    rates and accelerations in degrees with ``deg``."""
    import numpy as np

    from ..report.kinematics import kinematic_study
    from ._units import joint_unit, shown

    robot = study.robot
    lines = [f"kinedyn analyze: {study.title}", f"  from {study.source}; robot {robot.name}, {robot.dof} joints"]
    if study.is_report_study:
        ks = kinematic_study(robot)  # the IK tables and the theta2 comparison; the rest is in the report
        lines += [""] + _ik_lines(ks, deg) + _differs_lines(ks, cramer=False)
    elif data.ik:
        lines += ["", f"Inverse kinematics of the study's points ({joint_unit(robot, deg)})"]
        typed = study.ik_rpy if study.ik_rpy is not None and len(study.ik_rpy) == len(data.ik) else None
        for k, table in enumerate(data.ik):
            target = np.asarray(table.target)
            where = "(" + ", ".join(f"{float(x):g}" for x in (target[:3, 3] if table.pose else target)) + ") m"
            if table.pose:  # a tool pose: its point and roll, pitch, yaw (the study's, else the matrix's)
                from ..transforms import matrix_to_rpy
                from ._units import angle, angle_unit, rpy_shown

                r = angle(typed[k], deg) if typed is not None else rpy_shown(matrix_to_rpy(target[:3, :3]), deg, 4)
                rpy = ", ".join(f"{x + 0.0:.4g}" for x in r)
                where = f"tool at {where}, rpy ({rpy}) {angle_unit(deg)}"
            lines.append(f"  {where}" + (f": {table.reason}" if table.reason else ""))
            rows = [[r.branch, *(f"{x:.4f}" for x in shown(robot, r.q, deg)), "valid" if r.valid else
                     ("outside the joint limits" if r.reaches else "not valid")]
                    for r in table.solutions]
            lines += ["  " + line for line in _table(None, rows, left=(0, robot.dof + 1))]
    for j, m in enumerate(data.motions, 1):
        lines += ["", f"Motion {j}: {m.name} ({m.duration:g} s)"]
        head = ["joint", "peak |q'|", "peak |q''|"] + (["peak |tau|", "RMS tau"] if m.torque is not None else [])
        rows = []
        peak_qd, peak_qdd = shown(robot, m.peak_qd, deg), shown(robot, m.peak_qdd, deg)
        for i in range(robot.dof):
            row = [str(i + 1), f"{peak_qd[i]:.4f}", f"{peak_qdd[i]:.4f}"]
            if m.torque is not None:
                row += [f"{m.peak_tau[i]:.4f}", f"{m.rms_tau[i]:.4f}"]
            rows.append(row)
        lines += _table(head, rows)
    if data.motions:
        torque = ", N m" + ("" if all(robot.revolute) else " or N") if data.requirements is not None else ""
        lines.append(f"  ({joint_unit(robot, deg, 1)}, {joint_unit(robot, deg, 2)}{torque})")
    from ..report.writer import MARKER

    files = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file() and p.name != MARKER)
    figs = sum(1 for f in files if f.startswith("figures/"))
    lines += ["", f"Report written to {out}/report.html" if (out / "report.html").exists()
              else f"Report written to {out}/",
              f"  ({len(files)} files: " + ", ".join(f for f in files if not f.startswith("figures/"))
              + f", and {figs} figures in figures/)"]
    del np
    return "\n".join(lines)


def run(args) -> int:
    import sys
    from pathlib import Path

    from ..io.study import default_study, load_study
    from ..planning.study import StudyInputError
    from ..report.build import build_report
    from ..report.compute import StudyError, compute_study
    from ..report.writer import check_report_folder

    study = default_study() if args.study is None else load_study(args.study)
    if args.deg is None:  # the study's unit, else its robot file's (Study.angle_unit): the printing only
        args.deg = study.angle_unit == "deg"
    out = Path(args.output)
    check_report_folder(out, args.force)  # before any work
    check_outputs(args, ("json",))
    progress = None if args.quiet else _progress_bar()
    try:  # SIGTERM and Ctrl-C unwind through the report's atomic folder: nothing half-written is left
        if progress is not None:
            progress("numbers", -1, 1)  # shown while they are computed (a study of many samples takes a while)
        try:
            data = compute_study(study)
        except (StudyError, StudyInputError) as exc:  # cannot be done (exit 1), or values no motion can have (2)
            raise type(exc)(f"{study.source}: {exc}") from None
        if progress is not None:
            progress("numbers", 0, 1)
        build_report(study, out, animation=False if args.no_animation else None, force=args.force,
                     progress=progress, data=data)
    finally:
        if progress is not None:
            progress.close()
    for j, m in enumerate(data.motions, 1):  # the planner's checks, as the report's notes say them
        for w in m.warnings:
            print(f"kinedyn: warning: motion {j} ({m.name}): {w}", file=sys.stderr)
    if args.json:
        results = out / "data" / "results.json"
        text = results.read_text(encoding="utf-8") if results.exists() else dumps({}) + "\n"
        emit(args.json, text if args.json != "-" else text.rstrip("\n") + "\n", args.force)
    if args.json != "-" and not args.quiet:
        print("\n".join([render_summary(study, data, out, args.deg), *wrote_lines(args, ("json",))]))
    return 0


class _progress_bar:
    """A rich progress bar on stderr while the sections are built (only on a terminal). It refreshes
    as each section is done, from this thread: a refresh thread would keep the report from forking
    its workers (see :func:`kinedyn.report.build.figure_workers`)."""

    def __init__(self):
        import sys

        self.bar = None
        self.tasks = {}
        if sys.stderr.isatty():
            try:
                from rich.progress import Progress
            except ImportError:  # pragma: no cover - rich is a dependency
                return
            from rich.console import Console

            self.bar = Progress(console=Console(stderr=True), transient=True, auto_refresh=False)
            self.bar.start()

    def __call__(self, label, i, n):
        if self.bar is None:
            return
        if label not in self.tasks:
            self.tasks[label] = self.bar.add_task(f"building the report's {label}", total=n)
        self.bar.update(self.tasks[label], completed=i + 1, refresh=True)

    def close(self):
        if self.bar is not None:
            self.bar.stop()
