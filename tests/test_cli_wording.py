"""Messages read as a user reads them: no parentheses inside parentheses in the reasons a motion's IK gives,
the names a user typed (--near, not the library's q0), a free roll's value in the unit typed, and a branch
comparison that says why it has no branches (or compares them) when a motion chooses its points by nearness."""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from cli_run import ok

import kinedyn as kd
from kinedyn.io.robot_write import save_robot
from kinedyn.planning import Motion, compare_motion

DATA = Path(__file__).resolve().parent / "data"


def nested(text: str) -> bool:
    """Whether ``text`` has a parenthesis opened inside another."""
    depth = 0
    for c in text:
        depth += (c == "(") - (c == ")")
        if depth > 1:
            return True
    return False


def test_nested_detects_nesting():
    assert nested("a (b (c))") and not nested("a (b) (c)") and not nested("f(x), g(y)")


@pytest.mark.parametrize("argv", [
    ["traj", "--robot", "ur5e", "--from", "0.4", "0.2", "0.5", "--rpy", "180", "0", "90", "--to", "0.3", "-0.3",
     "0.4", "--deg"],
    ["torques", "--robot", "ur5e", "--from", "0.4", "0.2", "0.5", "--rpy", "180", "0", "90", "--to", "0.3", "-0.3",
     "0.4", "--deg"],
    ["traj", "--robot", "puma560", "--from", "0.5", "0.1", "0.5", "--to", "0.4", "0.2", "0.6"],
])
def test_the_ik_reason_has_no_nested_parentheses(capsys, argv):
    out = ok(capsys, *argv)
    lines = [x for x in out.splitlines() if "rest pose" in x]
    assert lines, out
    for line in lines:
        assert not nested(line), line
        assert "nearest the rest pose, q = 0 within the joint limits" in line, line


def test_a_pitch_family_s_reason_says_its_pitch_after_a_semicolon(capsys, tmp_path):
    arm = tmp_path / "arm_deg.toml"
    shutil.copy(DATA / "engineer_arm.toml", arm)
    out = ok(capsys, "traj", "--robot", arm, "--from", 0.3, 0.2, 0.05, "--to", 0.3, 0.1, 0.3, "--near")
    line = next(x for x in out.splitlines() if x.startswith("IK at the start"))
    assert line.endswith("the one nearest the rest pose, q = 0 within the joint limits; tool pitch -103.2 deg"), line
    assert not nested(line)


def test_a_plan_of_a_family_says_so_without_a_branch_label():
    p = kd.plan(kd.puma560(), (0.5, 0.1, 0.5), (0.4, 0.2, 0.6))
    text = repr(p)
    assert "branch nearest" not in text, text   # was "branch nearest (one of a family of solutions (...) ...)"
    assert text.startswith("Plan(joint, cubic, 6 joints, 1 s, one of a family of solutions (the arm has more joints "
                           "than the target fixes): the one nearest the rest pose, q = 0 within the joint limits, 2 "
                           "waypoints")


# ------------------------------------------------------------------------------------- the comparisons
def test_branches_compared_for_a_motion_chosen_by_nearness():
    """near = true on the report's arm: its own branch (the nearest's label) beside the three others, each
    planned on that branch (they were all 'unreached: give branch or near, not both')."""
    m = Motion(name="n", kind="joint", start=kd.planning.REPORT_START, end=kd.planning.REPORT_END, near=True)
    c = compare_motion(kd.rrr(), m, 0.01)
    assert c.branches.unreached == ()
    assert sorted(r.branch for r in c.branches.runs) == sorted(kd.planning.branch_labels(kd.rrr()))
    for r in c.branches.runs:   # each run's ends are its branch's IK solutions
        for q, p in ((r.q0, kd.planning.REPORT_START), (r.qf, kd.planning.REPORT_END)):
            np.testing.assert_allclose(kd.fk(kd.rrr(), q)[:3, 3], p, atol=1e-9)


def test_a_pitch_arm_chosen_by_nearness_says_why_it_has_no_branches():
    arm = kd.load_robot(DATA / "engineer_arm.toml")
    m = Motion(name="n", kind="joint", start=(0.3, 0.2, 0.05), end=(0.3, 0.1, 0.3), near=True)
    (note,) = compare_motion(arm, m, 0.01).notes
    assert note == ("Its hand points are chosen by nearness (near), each the nearest of its whole family of solutions "
                    "over the tool's pitch, which has no branch labels, so there are no branches to compare.")
    assert "numeric" not in note   # the arm's IK is closed form; it was said to be numeric
    m = Motion(name="n", kind="joint", start=(0.3, 0.2, 0.05), end=(0.3, 0.1, 0.3), near=True, pitch=-math.pi / 2)
    c = compare_motion(arm, m, 0.01)
    assert c.notes == () and c.branches.unreached == () and len(c.branches.runs) == 4


# ------------------------------------------------------------------------------------------- ik's notes
def test_ik_names_the_reference_as_typed(capsys):
    out = ok(capsys, "ik", "0.4", "0.2", "0.5", "--robot", "panda")
    note = out.splitlines()[1]
    assert note == ("  redundant arm: more than 3 joints for a 3-D position, so its solutions form a continuum; this "
                    "is the one nearest --near's joint values (0 where not given, moved into the joint limits) within "
                    "the joint limits")


@pytest.fixture
def five(tmp_path):
    """A 5-axis pitch arm with a wrist roll, as a file."""
    links = [kd.Link(d=0.3), kd.Link(alpha=math.pi / 2), kd.Link(a=0.4), kd.Link(a=0.3),
             kd.Link(alpha=math.pi / 2, a=0.1)]
    arm = kd.Robot(links, convention="mdh", tool=kd.Frame.from_xyz_rpy([0.0, 0.0, 0.1], [0, 0, 0]))
    path = tmp_path / "five.toml"
    save_robot(arm, path)
    return path


def test_ik_s_free_roll_in_the_unit_typed(capsys, five):
    out = ok(capsys, "ik", 0.5, 0.1, 0.2, "--pitch", -60, "--near", 17, 45, -60, -50, 23, "--robot", five, "--deg")
    assert out.splitlines()[1].endswith("so a pitch leaves it free: set to 23 deg (--near's q5, or 0; give a full pose "
                                        "to choose it)")
    out = ok(capsys, "ik", 0.5, 0.1, 0.2, "--pitch", -1.2, "--near", 0.3, 0.8, -1.1, -0.9, 0.4, "--robot", five)
    assert out.splitlines()[1].endswith("set to 0.4 rad (--near's q5, or 0; give a full pose to choose it)")
    out = ok(capsys, "ik", 0.5, 0.1, 0.2, "--robot", five, "--deg")
    assert out.splitlines()[1].endswith("set to 0 deg (give --pitch with --near, or a full pose, to choose it)")


def test_the_library_s_ik_notes_name_no_command_line_option():
    sol = kd.ik(kd.panda(), np.array([0.4, 0.2, 0.5]))
    assert sol.note and not re.search(r"--[a-z]", sol.note), sol.note
