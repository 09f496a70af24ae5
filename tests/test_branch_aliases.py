"""The textbook branch names (elbow up / elbow down, waist front / back) as aliases of kinedyn's labels.

The alias table is checked geometrically with FK: on every ``*-up`` label the elbow is above the line
from the shoulder to the hand, on every ``*-down`` label below it; on ``front-*`` the waist faces the
hand (q1 = atan2(y, x)), on ``back-*`` it is turned half a turn away.
"""

import json

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.cli import main
from kinedyn.io.study import study_from_toml
from kinedyn.kinematics.forward import fk_frames
from kinedyn.kinematics.inverse_analytic import BRANCH_ALIASES, BRANCHES, canonical_branch
from kinedyn.model.presets import rrr
from kinedyn.planning import PlanError, plan_study

A, B = (1.3, 1.3, 1.3), (2.0, 1.0, 1.0)


@pytest.mark.parametrize("robot", [rrr(), rrr(L1=0.5, L2=2.0, L3=1.2)], ids=["report", "other"])
def test_up_is_elbow_above_the_shoulder_hand_line_and_front_faces_the_hand(robot):
    rng = np.random.default_rng(7)
    q = rng.uniform(-np.pi, np.pi, (500, 3))
    target = fk_frames(robot, q)[:, -1, :3, 3]
    sol = kd.ik(robot, target)
    for label in BRANCHES:
        qb, ok = sol.branch(label)
        ok = np.asarray(ok)
        assert ok.all(), label
        frames = fk_frames(robot, qb)
        shoulder, elbow, hand = frames[:, 2, :3, 3], frames[:, 3, :3, 3], frames[:, -1, :3, 3]
        np.testing.assert_allclose(hand, target, atol=1e-8)
        d = (hand - shoulder) / np.linalg.norm(hand - shoulder, axis=1, keepdims=True)
        v = elbow - shoulder
        above = (v - (v * d).sum(1, keepdims=True) * d)[:, 2]  # z of the elbow off the shoulder-hand line
        keep = np.abs(above) > 1e-6  # (a stretched or folded arm has the elbow on the line)
        assert keep.sum() > 400
        want_up = label.endswith("-up")
        assert np.all((above[keep] > 0) == want_up), label
        facing = np.cos(qb[:, 0] - np.arctan2(hand[:, 1], hand[:, 0])) > 0
        assert np.all(facing == label.startswith("front-")), label
    # and the aliases say the same words
    for alias, label in BRANCH_ALIASES.items():
        assert alias.endswith(label.rsplit("-", 1)[1])
        assert alias.startswith("back-") == label.startswith("back-")


def test_canonical_branch_maps_aliases_and_leaves_the_rest():
    assert canonical_branch("elbow-up") == "front-up"
    assert canonical_branch("elbow-down") == "front-down"
    assert canonical_branch("back-elbow-down") == "back-down"
    assert canonical_branch("elbow-down-flip") == "front-down-flip"
    assert canonical_branch("front-up") == "front-up"
    assert canonical_branch("sideways") == "sideways"


def test_ik_solutions_branch_and_ik_branch_take_aliases():
    robot = rrr()
    sol = kd.ik(robot, A)
    for alias, label in BRANCH_ALIASES.items():
        q_a, ok_a = sol.branch(alias)
        q_l, ok_l = sol.branch(label)
        np.testing.assert_array_equal(q_a, q_l)
        assert bool(ok_a) and bool(ok_l)
        one = kd.ik(robot, A, branch=alias)
        assert one.branches == (label,)
        np.testing.assert_array_equal(one.q[0], q_l)
    with pytest.raises(ValueError, match="elbow-upp"):
        sol.branch("elbow-upp")


def test_plan_takes_aliases_and_reports_the_canonical_label():
    robot = rrr()
    for alias, label in BRANCH_ALIASES.items():
        p = kd.plan(robot, A, B, duration=1.0, branch=alias)
        ref = kd.plan(robot, A, B, duration=1.0, branch=label)
        assert p.branch == label
        np.testing.assert_array_equal(p.q0, ref.q0)
        np.testing.assert_array_equal(p.qf, ref.qf)
    assert kd.plan(robot, A, B, duration=1.0, branch="elbow-up").q0[2] < 0  # front-up: q3 < 0 here
    with pytest.raises(PlanError, match="textbook alias"):
        kd.plan(robot, A, B, duration=1.0, branch="elbow-upp")


@pytest.mark.parametrize("command", ["traj", "torques"])
def test_cli_branch_alias_gives_the_same_motion(capsys, command):
    docs = {}
    for b in ("elbow-up", "front-up"):
        code = main([command, "--from", *map(str, A), "--to", *map(str, B), "--branch", b, "--json"])
        out, err = capsys.readouterr()
        assert code == 0, err
        docs[b] = json.loads(out)
    assert docs["elbow-up"] == docs["front-up"]
    code = main([command, "--from", *map(str, A), "--to", *map(str, B), "--branch", "elbow-upp"])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and err.count("\n") == 1 and "--branch" in err


def test_cli_ik_branch_alias(capsys):
    outs = []
    for b in ("elbow-down", "front-down"):
        code = main(["ik", *map(str, A), "--branch", b, "--json"])
        out, err = capsys.readouterr()
        assert code == 0, err
        outs.append(json.loads(out))
    assert outs[0] == outs[1]
    assert [r["branch"] for r in outs[0]["solutions"]] == ["front-down"]


def test_study_keys_take_aliases():
    text = """
[ik.circle]
branches = ["elbow-up", "back-elbow-down"]

[[motion]]
name = "m"
from = [1.3, 1.3, 1.3]
to = [2.0, 1.0, 1.0]
duration = 1.0
branch = "elbow-up"
"""
    study = study_from_toml(text, source="s.toml")
    assert study.circle.branches == ("front-up", "back-down")
    (p,) = plan_study(study)
    assert p.branch == "front-up"
    np.testing.assert_array_equal(p.q0, kd.plan(rrr(), A, B, duration=1.0, branch="front-up").q0)
