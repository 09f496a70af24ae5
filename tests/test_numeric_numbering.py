"""The numeric IK numbers its solutions by one rule, whatever the starts that found them (``q0``, the
seed): within the joint limits first, then the others, each group by q1, then q2, ... So ``kinedyn ik``
(no q0), ``kinedyn traj`` (the planner's search from the rest pose) and a study give the same solution
the same number, and ``traj --from P --branch "solution k"`` starts at ik's solution k."""

from __future__ import annotations

import csv
import dataclasses
import re

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.cli import main
from kinedyn.io import save_robot
from kinedyn.io.study import study_from_toml
from kinedyn.kinematics.inverse_numeric_solutions import NUMBER_STEP
from kinedyn.planning import PlanError, plan_study


def _skew3():
    """A 3R arm whose shoulder axis is tilted (alpha 1.2 rad, not pi/2): no closed form, its positions
    solved numerically, 4 solutions."""
    arm = kd.rrr(0.4, 0.5, 0.4)
    links = list(arm.links)
    links[1] = dataclasses.replace(links[1], alpha=1.2)
    return dataclasses.replace(arm, links=tuple(links), name="skew 3R")


def _offset_puma():
    """A PUMA 560 with a 2 cm offset a5 in its wrist: a general 6R arm, its poses solved numerically."""
    arm = kd.puma560()
    links = list(arm.links)
    links[4] = dataclasses.replace(links[4], a=links[4].a + 0.02)
    return dataclasses.replace(arm, links=tuple(links), name="offset PUMA")


SKEW = _skew3()
P, P2 = (0.2, 0.3, 0.6), (0.05, 0.345, 1.058)
POSE = kd.transforms.homogeneous(kd.transforms.rpy_to_matrix((np.pi, 0, 0)), (0.5, 0.2, 0.4))


def _check_rule(robot, sol):
    """The labels' order is the rule's, read off the result itself."""
    q, valid = np.asarray(sol.q), np.asarray(sol.valid)
    found = np.all(np.isfinite(q), axis=-1)
    keys = [(0 if v else 1, *np.round(x / NUMBER_STEP)) for x, v, f in zip(q, valid, found, strict=True) if f]
    assert keys == sorted(keys)
    assert sol.branches == tuple(f"solution {i}" for i in range(1, len(q) + 1))


@pytest.mark.parametrize("robot, target, count", [(SKEW, np.array(P), 4), (_offset_puma(), POSE, 8)])
def test_the_same_target_gets_the_same_numbers_from_any_start(robot, target, count):
    runs = [kd.ik(robot, target)]
    runs += [kd.ik(robot, target, q0=q0) for q0 in (np.zeros(robot.dof), np.full(robot.dof, 1.0),
                                                     np.linspace(-2, 2, robot.dof))]
    runs += [kd.ik(robot, target, seed=s) for s in (1, 7)]
    first = runs[0]
    assert len(first.branches) == count and first.search.solutions == count
    for sol in runs:
        _check_rule(robot, sol)
        assert sol.branches == first.branches
        np.testing.assert_allclose(kd.wrap_angle(np.asarray(sol.q) - np.asarray(first.q)), 0, atol=1e-9)
        np.testing.assert_array_equal(sol.valid, first.valid)
    F = kd.fk(robot, np.asarray(first.q))  # every numbered solution reaches the target
    want = target if target.shape == (4, 4) else None
    if want is None:
        np.testing.assert_allclose(F[:, :3, 3], np.broadcast_to(target, (count, 3)), atol=1e-9)
    else:
        np.testing.assert_allclose(F, np.broadcast_to(want, F.shape), atol=1e-9)


def test_a_batch_numbers_each_target_as_alone():
    targets = np.array([P, P2, (0.1, 0.35, 0.9)])
    batch = kd.ik(SKEW, targets)
    for i, p in enumerate(targets):
        alone = kd.ik(SKEW, p)
        np.testing.assert_allclose(np.asarray(batch.q)[i], np.asarray(alone.q), atol=1e-9)


def _ik_rows(capsys, robot_file, p):
    assert main(["ik", *map(str, p), "--robot", str(robot_file)]) == 0
    out = capsys.readouterr().out
    rows = {}
    for line in out.splitlines():
        m = re.match(r"\s+(solution \d+)\s+(\S+)\s+(\S+)\s+(\S+)\s+yes", line)
        if m:
            rows[m.group(1)] = np.array([float(x) for x in m.groups()[1:]])
    return rows


def test_traj_from_p_with_solution_k_starts_at_iks_solution_k(tmp_path, capsys):
    arm = tmp_path / "skew3.toml"
    save_robot(SKEW, arm)
    rows = _ik_rows(capsys, arm, P)
    assert sorted(rows) == [f"solution {k}" for k in range(1, 5)]
    for k in range(1, 5):
        out = tmp_path / f"m{k}.csv"
        assert main(["traj", "--robot", str(arm), "--from", *map(str, P), "--to", *map(str, P2), "--branch",
                     f"solution {k}", "--csv", str(out)]) == 0
        said = capsys.readouterr().out
        assert f"chosen branch solution {k}" in said and f"  -> solution {k}  q = (" in said
        first = next(csv.DictReader(out.open()))
        q0 = np.array([float(first[f"q{i}"]) for i in (1, 2, 3)])
        np.testing.assert_allclose(q0, rows[f"solution {k}"], atol=1e-6)  # ik prints 6 decimals
        np.testing.assert_allclose(kd.fk(SKEW, q0)[:3, 3], P, atol=1e-9)
    # without --branch: the start's solution nearest the rest pose, under ik's number for it
    assert main(["traj", "--robot", str(arm), "--from", *map(str, P), "--to", *map(str, P2)]) == 0
    said = capsys.readouterr().out
    label = re.search(r"chosen branch (solution \d) \(the solution nearest the rest pose", said).group(1)
    shown = re.search(rf"-> {label}  q = \(([^)]*)\) rad", said).group(1)
    np.testing.assert_allclose([float(x) for x in shown.split(",")], rows[label], atol=1e-4)


@pytest.mark.parametrize("argv, words", [
    (["--branch", "solution 9"], "--branch 'solution 9': the start point (0.2, 0.3, 0.6) has 4 numeric solutions "
                                 "(solution 1 to solution 4, as kinedyn ik numbers them)"),
    (["--branch", "solutions"], "--branch picks a closed-form IK branch; skew 3R's IK for a hand position is numeric"),
])
def test_a_solution_number_the_point_does_not_have_is_one_line_exit_2(tmp_path, capsys, argv, words):
    arm = tmp_path / "skew3.toml"
    save_robot(SKEW, arm)
    out = tmp_path / "m.csv"
    assert main(["traj", "--robot", str(arm), "--from", *map(str, P), "--to", *map(str, P2), *argv, "--csv",
                 str(out)]) == 2
    err = capsys.readouterr().err
    assert words in err and len(err.strip().splitlines()) == 1 and not out.exists()


def test_a_family_has_no_numbered_solutions():
    with pytest.raises(PlanError, match="has a family of solutions .* not numbered ones: leave branch out"):
        kd.plan(kd.puma560(), (0.5, 0.2, 0.4), (0.4, 0.3, 0.5), branch="solution 1")


def test_a_study_joint_motion_names_the_first_points_solution(tmp_path):
    save_robot(SKEW, tmp_path / "skew3.toml")
    text = (f'robot = "skew3.toml"\n[[motion]]\nname = "m"\nkind = "joint"\nfrom = {list(P)}\nto = {list(P2)}\n'
            'duration = 1.0\nbranch = "solution 3"\n')
    (plan,) = plan_study(study_from_toml(text, folder=tmp_path))
    np.testing.assert_allclose(plan.q0, np.asarray(kd.ik(SKEW, np.array(P)).branch("solution 3")[0]), atol=1e-12)
    assert plan.branch == "solution 3"
