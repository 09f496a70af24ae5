"""A Cartesian line started at a given configuration (``plan_line(..., start_q=)``, a study line's
``from_q``, ``kinedyn traj --line --from-q``): the Panda's line (numeric continuation) starts at that
configuration itself, not at the start's solution nearest the rest pose, and its hand stays on the
line with the orientation held; a closed-form arm keeps the branch of ``start_q``. Bad input is one
line naming the argument."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.cli import main
from kinedyn.io.study import study_from_toml
from kinedyn.planning import PlanError, plan_study

PANDA = kd.panda()
#: A Panda configuration with the gripper down (the default IK pose's orientation, roll pi) at the
#: tool point (0.627, 0, 0.209) m: not the solution nearest the rest pose, which has q1 = 0.
Q1 = np.radians([40.0, 40.88, -43.23, -107.97, 38.08, 133.39, -23.7])
END = np.array([0.45, 0.1, 0.4])


def _on_line(F, a, b):
    """Distance (N,) of the tool points of F (N, 4, 4) from the segment a-b, m, and the parameter."""
    u = (b - a) / np.linalg.norm(b - a)
    r = F[:, :3, 3] - a
    s = r @ u
    return np.linalg.norm(r - np.outer(s, u), axis=1), s / np.linalg.norm(b - a)


def _angle(R0, R1):
    E = np.swapaxes(R0, -1, -2) @ R1
    skew = np.stack([E[..., 2, 1] - E[..., 1, 2], E[..., 0, 2] - E[..., 2, 0], E[..., 1, 0] - E[..., 0, 1]], -1)
    return np.arctan2(0.5 * np.linalg.norm(skew, axis=-1), 0.5 * (np.trace(E, axis1=-2, axis2=-1) - 1))


def test_the_pandas_line_starts_at_start_q_and_its_hand_stays_on_the_line():
    F0 = kd.fk(PANDA, Q1)
    plan = kd.plan_line(PANDA, None, END, start_q=Q1, duration=2.0)
    assert plan.branch == "numeric" and "start_q" in plan.branch_reason
    assert plan.start.how == plan.branch_reason
    t = np.linspace(0, 2.0, 401)
    q, qd, _ = plan.trajectory.sample(t)
    np.testing.assert_allclose(q[0], Q1, atol=1e-12)
    np.testing.assert_allclose(qd[0], 0, atol=1e-12)
    F = kd.fk(PANDA, q)
    d, s = _on_line(F, F0[:3, 3], END)
    assert d.max() < 1e-9 and s[0] == pytest.approx(0, abs=1e-12) and s[-1] == pytest.approx(1, abs=1e-9)
    assert np.all(np.diff(s) >= -1e-12)  # forward along the line, never back
    assert _angle(F0[:3, :3], F[:, :3, :3]).max() < 1e-9  # the orientation held
    # without start_q the line starts at the start's solution nearest the rest pose: another one
    default = kd.plan_line(PANDA, F0, END, duration=2.0)
    assert np.abs(default.trajectory.sample([0.0])[0][0] - Q1).max() > 0.5
    np.testing.assert_allclose(kd.fk(PANDA, default.trajectory.sample([0.0])[0][0]), F0, atol=1e-9)


def test_a_start_given_with_start_q_must_be_where_it_puts_the_tool():
    F0 = kd.fk(PANDA, Q1)
    same = kd.plan_line(PANDA, F0, END, start_q=Q1, duration=2.0)
    alone = kd.plan_line(PANDA, F0[:3, 3], END, start_q=Q1, duration=2.0)  # a position: start_q's orientation
    t = np.linspace(0, 2, 11)
    for p in (same, alone):
        np.testing.assert_allclose(p.trajectory.sample(t)[0], kd.plan_line(
            PANDA, None, END, start_q=Q1, duration=2.0).trajectory.sample(t)[0], atol=1e-12)
    off = F0.copy()
    off[2, 3] += 0.01
    with pytest.raises(PlanError, match=r"start_q puts the tool at \(0\.627.*, 0\.01 m from start and turned 0 rad "
                       "from its orientation: leave start out"):
        kd.plan_line(PANDA, off, END, start_q=Q1, duration=2.0)
    with pytest.raises(PlanError, match=r" 1e-05 m from start: leave start out"):   # a position: no angle to say
        kd.plan_line(PANDA, off[:3, 3] - [0, 0, 0.01 - 1e-5], END, start_q=Q1, duration=2.0)
    turned = F0.copy()
    turned[:3, :3] = F0[:3, :3] @ kd.transforms.rpy_to_matrix([0, 0, np.radians(2)])
    with pytest.raises(PlanError) as info:
        kd.plan_line(PANDA, turned, END, start_q=Q1, duration=2.0)
    assert "0 m from start and turned 0.0349 rad from its orientation" in str(info.value)
    assert "0 m from start and turned 2 deg from its orientation" in str(info.value.shown(True))   # the unit typed


def test_a_closed_form_arm_keeps_the_branch_of_start_q():
    ur = kd.ur5e()
    q = np.array([0.3, -1.2, 1.4, -1.8, -1.5, 0.4])
    sol = kd.ik(ur, kd.fk(ur, q))
    label = sol.branches[int(np.argmin(np.abs(kd.wrap_angle(np.asarray(sol.q) - q)).max(axis=1)))]
    b = kd.fk(ur, q)[:3, 3] + [0.05, 0.05, 0.0]
    plan = kd.plan_line(ur, None, b, start_q=q, duration=1.0)
    assert plan.branch == label == "front-up-noflip" and "start_q" in plan.branch_reason   # a UR work pose: front-up
    np.testing.assert_allclose(plan.start.q, q, atol=1e-12)
    F = kd.fk(ur, plan.trajectory.sample(np.linspace(0, 1, 51))[0])
    assert _on_line(F, kd.fk(ur, q)[:3, 3], b)[0].max() < 1e-9


@pytest.mark.parametrize("kw, words", [
    ({"start_q": Q1[:6]}, "start_q needs 7 finite joint values"),
    ({"start_q": np.where(np.arange(7) == 3, 0.5, Q1)}, "start_q is outside joint 4's limits [-3.0718, -0.0698]"),
    ({"start_q": Q1, "branch": "front-up"}, "give branch or start_q"),
])
def test_bad_start_q_is_one_line_naming_it(kw, words):
    with pytest.raises(PlanError) as info:
        kd.plan_line(PANDA, None, END, duration=2.0, **kw)
    assert words in str(info.value) and "\n" not in str(info.value)


STUDY = """\
robot = "panda"
angle_unit = "deg"
[[motion]]
name = "down the line"
kind = "line"
from_q = [40.0, 40.88, -43.23, -107.97, 38.08, 133.39, -23.7]
to = [0.45, 0.1, 0.4]
duration = 2.0
"""


def test_a_study_line_takes_from_q():
    study = study_from_toml(STUDY)
    assert study.motions[0].start_q == pytest.approx(tuple(Q1), abs=1e-15)
    (plan,) = plan_study(study)
    np.testing.assert_allclose(plan.trajectory.sample([0.0])[0][0], Q1, atol=1e-12)
    np.testing.assert_allclose(kd.fk(PANDA, plan.trajectory.sample([2.0])[0][0])[:3, 3], END, atol=1e-9)


@pytest.mark.parametrize("extra, words", [
    ('branch = "front-up"\n', "give branch or from_q (whose branch the line keeps), not both"),
    ("rpy = [180, 0, 0]\n", "rpy: a line from from_q starts with the tool's orientation there; drop rpy"),
    ('from = [0.6, 0.0, 0.2]\n', "give either from (hand position) or from_q (joint values), not both"),
])
def test_bad_study_line_from_q_is_one_line_exit_2(tmp_path, capsys, extra, words):
    (tmp_path / "s.toml").write_text(STUDY + extra)
    assert main(["analyze", str(tmp_path / "s.toml"), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert words in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_traj_line_from_q_starts_there(tmp_path, capsys):
    out = tmp_path / "line.csv"
    q_deg = ["40", "40.88", "-43.23", "-107.97", "38.08", "133.39", "-23.7"]
    assert main(["traj", "--robot", "panda", "--line", "--from-q", *q_deg, "--to", "0.45", "0.1", "0.4", "--deg",
                 "--duration", "2", "--csv", str(out)]) == 0
    said = capsys.readouterr().out
    assert "joints continued numerically from --from-q" in said
    assert "q(0) = (40.0000, 40.8800, -43.2300, -107.9700, 38.0800, 133.3900, -23.7000)" in said
    rows = list(csv.DictReader(out.open()))
    np.testing.assert_allclose([float(rows[0][f"q{i}"]) for i in range(1, 8)], Q1, atol=1e-9)
    np.testing.assert_allclose([float(rows[-1][c]) for c in ("x", "y", "z")], END, atol=1e-9)
    q = np.array([[float(r[f"q{i}"]) for i in range(1, 8)] for r in rows])
    F = kd.fk(PANDA, q)
    assert _on_line(F, kd.fk(PANDA, Q1)[:3, 3], END)[0].max() < 1e-9


@pytest.mark.parametrize("argv, words", [
    (["--robot", "panda", "--line", "--from-q", "0", "0", "--to", "0.4", "0", "0.4"], "--from-q needs 7 values"),
    (["--robot", "panda", "--line", "--from-q", "40", "40.88", "-43.23", "-107.97", "38.08", "133.39", "-23.7",
      "--deg"], "--line from --from-q needs its end: --to X Y Z"),
    (["--robot", "panda", "--line", "--from-q", "40", "40.88", "-43.23", "-107.97", "38.08", "133.39", "-23.7",
      "--to", "0.45", "0.1", "0.4", "--rpy", "180", "0", "0", "--deg"], "--rpy: a --line from --from-q starts"),
    (["--robot", "panda", "--line", "--from-q", "40", "40.88", "-43.23", "0", "38.08", "133.39", "-23.7",
      "--to", "0.45", "0.1", "0.4", "--deg"], "--from-q is outside joint 4's limits"),
    (["--robot", "ur5e", "--line", "--from-q", "17", "-69", "80", "-103", "-86", "23", "--to", "0.1", "-0.4", "0.4",
      "--deg", "--branch", "front-up-flip"], "give --branch or --from-q"),
    (["--robot", "panda", "--circle", "--center", "0.5", "0", "0.3", "--radius", "0.05", "--rpy", "180", "0", "0",
      "--deg", "--from-q", "0", "0", "0", "-90", "0", "90", "0"], "--from-q plans in joint space or starts a --line"),
    (["--robot", "panda", "--line", "0.6", "0", "0.2", "0.45", "0.1", "0.4", "--from-q", "40", "40.88", "-43.23",
      "-107.97", "38.08", "133.39", "-23.7", "--deg"], "--from-q puts the tool at (0.627"),
])
def test_traj_line_from_q_bad_input_exits_2(tmp_path, capsys, argv, words):
    out = tmp_path / "x.csv"
    assert main(["traj", *argv, "--csv", str(out)]) == 2
    err = capsys.readouterr().err
    assert words in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert not out.exists()


def test_q1_is_the_documented_pose():
    F = kd.fk(PANDA, Q1)
    np.testing.assert_allclose(F[:3, 3], [0.627, 0.0, 0.209], atol=2e-4)
    assert _angle(F[:3, :3], np.diag([1.0, -1.0, -1.0])) < math.radians(0.05)
