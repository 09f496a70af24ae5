"""Writing a report folder: the folder itself (atomic, marked as kinedyn's), its data files and its
documents.

:func:`report_folder` gives the temporary folder the sections draw their figures into and publishes it
at the end (see :func:`kinedyn.io._atomic.atomic_folder`: a crash, Ctrl-C or SIGTERM leaves no half report,
and ``force`` replaces only a folder kinedyn wrote). :func:`write_files` writes ``data/results.json``, the
motions' CSVs, ``report.md`` and ``report.html`` from the built document.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import math
from pathlib import Path

import numpy as np

from .data import to_json
from .document import Document, Figure, render_html, render_markdown

#: The file that marks a folder as a kinedyn report: ``kinedyn analyze --force`` replaces only a folder
#: that holds it and the files it lists (see :func:`kinedyn.io._atomic.atomic_folder`).
MARKER = ".kinedyn-report"
MARKER_HEADER = "kinedyn report: written by kinedyn analyze, which may replace this folder (--force)"


def check_report_folder(out, force: bool) -> None:
    """Refuse, before any work, a report folder that may not be written (one line, exit code 2)."""
    from ..io._atomic import check_folder_output

    check_folder_output(out, force=force, marker=MARKER, what="report")


def report_folder(out, force: bool):
    """A context manager: the new, empty temporary folder that becomes the report ``out``."""
    from ..io._atomic import atomic_folder

    return atomic_folder(out, force=force, marker=MARKER, header=MARKER_HEADER, what="report")


def write_files(folder: Path, doc: Document, study, data) -> None:
    """Write the data files and documents of ``doc`` into ``folder`` (the figures are there already),
    as the study's output formats ask; drop ``figures/`` and ``data/`` when nothing went into them."""
    (folder / "data").mkdir(exist_ok=True)
    if "json" in study.formats:
        (folder / "data" / "results.json").write_text(json.dumps(results_dict(study, data), indent=1,
                                                                 allow_nan=False), encoding="utf-8")
    if "csv" in study.formats:
        for j, m in enumerate(data.motions, 1):
            (folder / "data" / f"motion{j}.csv").write_text(motion_csv(study.robot, m), encoding="utf-8")
    if "md" in study.formats:
        (folder / "report.md").write_text(render_markdown(doc), encoding="utf-8")
    if "html" in study.formats:
        interactive = any(isinstance(b, Figure) and b.interactive for s in doc.sections for b in s.blocks)
        js = None
        if interactive:
            from ..viz import plotlyjs_gzip_script

            js = plotlyjs_gzip_script()  # 2.3 MB instead of 4.8, unpacked by the browser
        (folder / "report.html").write_text(render_html(doc, folder, head_script=js), encoding="utf-8")
    for sub in ("figures", "data"):
        if (folder / sub).is_dir() and not any((folder / sub).iterdir()):
            (folder / sub).rmdir()


# --- data files ----------------------------------------------------------------------------------


def _jsonable(x):
    if dataclasses.is_dataclass(x) and not isinstance(x, type):  # a frozen record: its fields (report.data.to_json)
        return _jsonable(to_json(x))
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items() if k not in ("traj", "study", "robot")}
    if isinstance(x, list | tuple):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, float):
        return x + 0.0 if math.isfinite(x) else None  # + 0.0: no "-0.0" in the file
    return x


def results_dict(study, d) -> dict:
    """Every number of the report (what ``data/results.json`` holds), as plain JSON values, from the
    study's :class:`~kinedyn.report.data.StudyResults` ``d``."""
    from .. import __version__
    from ..io.robot_write import robot_to_dict

    head = {"kinedyn_version": __version__, "title": study.title, "source": study.source,
            "units": "SI: m, rad, s, kg, N m"}
    body = {"hand_at_q0": d.hand_at_q0, "assumptions": d.assumptions, "ik": d.ik, "circle": d.circle,
            "motions": d.motions, "requirements": d.requirements, "readout": d.readout, "errata": d.errata}
    # the robot file's contents, as `kinedyn robot --json` gives them (records below drop their robot)
    return _jsonable(head) | {"robot": _jsonable(robot_to_dict(study.robot))} | _jsonable(body)


def motion_csv(robot, m) -> str:
    """One motion's samples (a :class:`~kinedyn.report.data.MotionData`) as CSV: t, q, qd, qdd, the hand,
    and with masses the torques and power."""
    from ..io.columns import motion_columns  # the CSV column names of every command

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    head, cols = motion_columns(robot.dof, t=m.t, q=m.q, qd=m.qd, qdd=m.qdd, hand=m.hand, tau=m.torque,
                                power=None if m.torque is None else m.power)
    w.writerow(head)
    for row in np.column_stack(cols):
        w.writerow([repr(float(v)) for v in row])
    return buf.getvalue()
