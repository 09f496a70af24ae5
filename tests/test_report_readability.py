"""The report read as its reader would, on arms other than the default: wide tables fit a 900 px page, a
numeric solver's noise prints as 0, a redundant arm's IK is explained once, an arm without masses is told
so once, and the read-out's notes are plain sentences."""

from __future__ import annotations

import dataclasses
import math
import re

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.planning.study import Study, default_study
from kinedyn.report.build import build_report
from kinedyn.report.document import DENSE_COLUMNS, Document, Section, Table, render_html
from kinedyn.report.kinematics import ik_table
from kinedyn.report.sections._page import Units
from kinedyn.report.sections.ik import NUMERIC_JOINT_NOISE, joint_cells, redundant_sentence, solved_how
from kinedyn.transforms import homogeneous, rpy_to_matrix


def _html(table: Table) -> str:
    return render_html(Document("t", "", [Section("s", "S", [table])]), ".")


def test_a_caption_sits_above_its_tables_scroll_box_and_wide_tables_are_set_close():
    """A table wider than the page scrolls inside its box; its caption is outside that box, so it is read
    whole (a <caption> is as wide as its table and scrolled away with it)."""
    wide = Table([f"c{i}" for i in range(DENSE_COLUMNS)], [["1"] * DENSE_COLUMNS], caption="Target pose")
    page = _html(wide)
    assert ('<div class="tbl"><div class="caption">Target pose</div><div class="table"><table class="dense named">'
            in page)
    assert "<caption>" not in page
    narrow = _html(Table(["what", "b"], [["a first column of words that may wrap", "2"]], caption="small"))
    assert '<div class="table"><table><thead>' in narrow  # a table of few columns keeps its spacing
    assert ".table { max-width: 100%; overflow-x: auto; }" in narrow
    assert "table.dense th, table.dense td { padding: 4px 6px; }" in narrow
    # a table that names its rows (empty corner cell, as the read-out's) keeps each name on one line
    named = _html(Table(["", "front-up"], [["peak torque, joint 1 (N m)", "1"]]))
    assert '<table class="named">' in named
    motors = _html(Table(["motor", "rated (N m)"], [["EX-36M", "0.07"], ["EX-42L", "0.25"]]))
    assert '<table class="named">' in motors  # short labels: "EX-36M" is not broken at its hyphen
    assert "table.dense td:first-child, table.named td:first-child { white-space: nowrap; }" in named


def _panda_pose():
    return homogeneous(rpy_to_matrix((math.pi, 0.0, 0.0)), (0.627, 0.0, 0.209))


def test_the_numeric_solvers_noise_about_zero_prints_as_zero_in_the_panda_table():
    """The Panda's symmetric pose (in the x-z plane, tool down) has q1 = q3 = q5 = q7 = 0 exactly at the
    solution nearest q = 0; the solver leaves them within 1e-9 rad of 0 but not at 0, and the table prints 0."""
    table = ik_table(kd.panda(), _panda_pose())
    assert table.redundant
    (row,) = table.solutions
    odd = np.abs(row.q[[0, 2, 4, 6]])
    assert np.all(odd <= NUMERIC_JOINT_NOISE) and np.any(odd > 0)  # noise, not exact zeros ...
    cells = joint_cells(kd.panda(), row, Units("rad"), numeric=True)
    assert [cells[i] for i in (0, 2, 4, 6)] == ["0"] * 4  # ... printed as 0
    assert cells[1] == f"{row.q[1]:.4f}" and cells[3] == f"{row.q[3]:.4f}"
    # the 0s are the solution: FK of the printed joint values is on the pose to 1e-9
    shown = np.array([float(c) for c in cells])
    T = kd.fk(kd.panda(), shown)
    assert np.linalg.norm(T[:3, 3] - _panda_pose()[:3, 3]) < 5e-5  # 4 decimals of q2, q4, q6
    q_zeroed = np.where(np.abs(row.q) <= NUMERIC_JOINT_NOISE, 0.0, row.q)
    assert np.linalg.norm(kd.fk(kd.panda(), q_zeroed)[:3, 3] - _panda_pose()[:3, 3]) < 1e-8
    # a value above the noise is printed as it is, to the table's 4 decimals in fixed notation (not 0: it is
    # not zero), and a closed form's values are never touched
    moved = dataclasses.replace(row, q=row.q + np.array([3e-5, 0, 0, 0, 0, 0, 0]))
    assert joint_cells(kd.panda(), moved, Units("rad"), numeric=True)[0] == "0.0000"
    moved = dataclasses.replace(row, q=row.q + np.array([-3e-4, 0, 0, 0, 0, 0, 0]))
    assert joint_cells(kd.panda(), moved, Units("rad"), numeric=True)[0] == "-0.0003"
    tiny = dataclasses.replace(row, q=np.full(7, 5e-12))
    assert joint_cells(kd.panda(), tiny, Units("rad"), numeric=False)[0] == "0.0000"


def test_a_redundant_arms_ik_is_explained_once_and_its_captions_stay_short():
    panda = kd.panda()
    tables = [ik_table(panda, _panda_pose())]
    assert solved_how(tables[0]) == "solved numerically (the solution nearest the reference)"
    assert redundant_sentence(panda, tables) == (
        "The arm has 7 joints, more than a tool pose (6 numbers) fixes, so each target is reached by a continuum "
        "of joint solutions. Each table gives the one within the joint limits nearest the reference, q = 0 "
        "(moved into the joint limits where 0 lies outside them).")
    ur = ik_table(kd.ur5e(), homogeneous(rpy_to_matrix((math.pi, 0.0, 0.3)), (-0.4, -0.2, 0.3)))
    assert not ur.redundant and redundant_sentence(kd.ur5e(), [ur]) == ""
    assert solved_how(ur) == "solved in closed form"


@pytest.fixture(scope="module")
def massless(tmp_path_factory):
    """The KR 6 R900 (KUKA publishes no masses) through every section that needs them, and the arm."""
    study = Study(robot=kd.kr6_r900(), sweep_to=(0.5,) * 6, circle=None, formats=("md",), animation=False,
                  sections=("arm", "dynamics", "equations", "requirements", "readout", "sizing"))
    out = build_report(study, tmp_path_factory.mktemp("kr6") / "r", parallel=False)
    return (out / "report.md").read_text()


def test_an_arm_without_masses_is_told_how_to_add_them_once(massless):
    assert massless.count("mass`, `com` and `inertia`") == 1
    arm = massless[massless.index("## The arm"):massless.index("## Dynamics")]
    assert ('> This arm has no mass properties (link masses, centres of mass and inertias), so the report '
            'computes no torques: "Dynamics: joint torques", "Equations of motion", "Requirements per joint", '
            '"Engineering read-out: branches, profiles, holding" and "Motor selection" say only that. To get '
            "them, give every link `mass`, `com` and `inertia` in a robot file") in arm
    note = ("> Not computed: this section needs the links' masses and inertias, which this arm does not have "
            "(see [The arm](#the-arm)).")
    assert massless.count(note) == 5
    for title in ("Dynamics: joint torques", "Equations of motion", "Requirements per joint",
                  "Engineering read-out: branches, profiles, holding", "Motor selection"):
        body = massless.split(f"## {title}\n", 1)[1].split("\n## ", 1)[0].strip()
        assert body == note, title  # that line and nothing else
    assert "Add mass" not in massless


def test_a_report_without_the_arm_section_says_it_where_it_is_missing(tmp_path):
    study = dataclasses.replace(default_study(), robot=kd.rrr(masses=None), sections=("readout",),
                                formats=("md",), animation=False)
    md = (build_report(study, tmp_path / "r", parallel=False) / "report.md").read_text()
    assert ("> This arm has no mass properties (link masses, centres of mass and inertias), so this section is "
            "not computed. To get them, give every link `mass`, `com` and `inertia` in a robot file") in md
    assert "(see [The arm]" not in md


def test_the_readout_notes_are_plain_sentences():
    from kinedyn.planning.compare import compare_motion
    from kinedyn.planning.study import Motion

    arm = kd.rrr()
    line = Motion(name="a line", kind="line", start=(1.3, 1.3, 1.3), end=(2.0, 2.5, 2.5), duration=1.0)
    c = compare_motion(arm, line, 0.05)
    assert c.notes == ('The time profiles are compared only for a single joint-space segment (a motion of kind '
                       '"joint"). This one is a line motion, so it has no profile comparison.',)
    assert all(re.fullmatch(r"[A-Z][^;]*\.", n) for n in c.notes)


@pytest.fixture(scope="module")
def ur5e_line(tmp_path_factory):
    """The UR5e study kinedyn init-study writes: one line between two tool poses, on eight branches."""
    from kinedyn.cli import main
    from kinedyn.io.study import load_study

    path = tmp_path_factory.mktemp("ur5e") / "s.toml"
    assert main(["init-study", str(path), "--robot", "ur5e"]) == 0
    return load_study(path)


def test_eight_branches_are_summed_up_not_listed(ur5e_line):
    from kinedyn.planning.compare import compare_motion
    from kinedyn.report.sections.readout import MAX_LISTED, branch_sentence

    robot = ur5e_line.robot
    cmp = compare_motion(robot, ur5e_line.motions[0], 0.02).branches
    assert len(cmp.runs) == 8 > MAX_LISTED
    own = cmp.run(cmp.branch)
    J = int(np.argmax(own.peak_torque))
    others = [r for r in cmp.runs if r is not own]
    lo = min(others, key=lambda r: r.peak_torque[J])
    hi = max(others, key=lambda r: r.peak_torque[J])
    text = branch_sentence(robot, cmp)
    assert text.startswith(f"On {cmp.branch} (the motion's branch) the elbow ")
    assert (f"On the other 7 branches joint {J + 1} needs from {lo.peak_torque[J]:.2f} N m ({lo.branch}) to "
            f"{hi.peak_torque[J]:.2f} N m ({hi.branch}) at its peak") in text
    assert all(r.branch in text for r in (own, lo, hi)) and text.count("; on ") == 0  # no list of eight


def test_the_sizing_requirements_are_two_tables_with_their_units_in_the_headers(tmp_path):
    from kinedyn.io.catalog import SizingSpec
    from kinedyn.sizing.study import size_study

    study = dataclasses.replace(default_study(), sections=("sizing",), formats=("md",), animation=False)
    md = (build_report(study, tmp_path / "r", parallel=False) / "report.md").read_text()
    assert ("| joint | peak $\\lvert\\tau\\rvert$ (N m) | RMS $\\tau$ (N m) | holding (N m) | continuous (N m) | "
            "gravity, worst pose (N m) |") in md
    assert ("| joint | peak $\\lvert\\dot{q}\\rvert$ (rad/s) | rpm | peak power (W) | mean power (W) | energy (J) | "
            "regenerated (J) |") in md
    req = size_study(study, SizingSpec()).requirements
    rows = md.split("*Torque per joint over the duty cycle*")[1].split("\n\n")[1].splitlines()[2:]
    for i, row in enumerate(rows):
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert float(cells[1]) == pytest.approx(req.peak_torque[i], abs=6e-5)
        assert float(cells[4]) == pytest.approx(req.continuous_torque[i], abs=6e-5)
    assert "| N m, rad/s |" not in md.split("## Motor selection")[1]


def test_cylinders_of_different_radii_are_one_inertia_model_in_the_assumptions():
    from pathlib import Path

    from kinedyn.report.assumptions import _inertia
    from kinedyn.report.compute import assumptions
    from kinedyn.report.document import plain_text

    arm = kd.load_robot(Path(__file__).parent / "data" / "engineer_arm.toml")
    assert plain_text(_inertia(assumptions(arm))) == (
        "every link: uniform cylinder from the link frame's origin to twice its centre of mass, radii 0.04, "
        "0.02, 0.015, 0.01 m. Masses 0.6, 0.4, 0.3, 0.1 kg.")
    same = dataclasses.replace(assumptions(arm), cylinder_radius=(0.02,) * 4)
    assert plain_text(_inertia(same)).startswith(
        "every link: uniform cylinder from the link frame's origin to twice its centre of mass of radius 0.02 m.")


@pytest.mark.parametrize("n, grid", [(3, (1, 3)), (4, (2, 2)), (6, (2, 3)), (7, (3, 3))])
def test_the_drive_panels_go_three_to_a_row(n, grid):
    """Six torque-speed panels in one row shrink to unreadable labels on a page: at most three a row (four
    as 2 x 2), the empty places of the last row removed."""
    from kinedyn.io.catalog import EXAMPLE_GEARBOXES, EXAMPLE_MOTORS, SizingSpec, example_path
    from kinedyn.sizing.study import size_study
    from kinedyn.viz.sizing import plot_drives

    spec = SizingSpec(catalog=example_path(EXAMPLE_MOTORS), gearboxes=example_path(EXAMPLE_GEARBOXES))
    result = size_study(default_study(), spec, workspace=False)
    js = next(j for j in result.selection.joints if j.best is not None)
    drive = (f"Joint {js.joint + 1}", result.cycle.joint(js.joint), js.best)
    fig = plot_drives([drive] * n)
    assert len(fig.axes) == n
    rows = {round(ax.get_position().y0, 3) for ax in fig.axes}
    cols = {round(ax.get_position().x0, 3) for ax in fig.axes}
    assert (len(rows), len(cols)) == grid
    w, h = fig.get_size_inches()
    assert w == pytest.approx(4.2 * grid[1] + 0.6) and h == pytest.approx(4.0 * grid[0] + 0.6)
