"""The IK messages name what the reader types: the library's keyword (and a study's key) and, where the
text reaches the command line, its option. ``branch`` is the keyword of ``kinedyn.plan`` and the key of a
study motion, ``--branch`` the option of ``kinedyn traj`` and ``torques``; ``q0`` is ``kinedyn.ik``'s
reference, ``--near`` the option of ``kinedyn ik``."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.cli import main
from kinedyn.io import save_robot
from kinedyn.io.study import study_from_toml
from kinedyn.planning import PlanError, plan_study
from kinedyn.planning.study import StudyError

P, P2 = (0.2, 0.3, 0.6), (0.1, 0.35, 0.55)
NINE = ("the start point (0.2, 0.3, 0.6) has 4 numeric solutions (solution 1 to solution 4, as kinedyn ik numbers "
        "them)")
FAMILY = ("the start point (0.5, 0.2, 0.4) has a family of solutions (the arm has more joints than the target "
          "fixes), not numbered ones: ")


def _skew3():
    """A 3R arm with its shoulder axis tilted (alpha 1.2 rad): no closed form, 4 numeric solutions at P."""
    arm = kd.rrr(0.4, 0.5, 0.4)
    links = list(arm.links)
    links[1] = dataclasses.replace(links[1], alpha=1.2)
    return dataclasses.replace(arm, links=tuple(links), name="skew 3R")


def test_a_solution_number_the_point_lacks_names_branch_in_the_library_and_a_study():
    with pytest.raises(PlanError) as exc:
        kd.plan(_skew3(), P, P2, duration=1.0, branch="solution 9")
    assert str(exc.value) == f"branch 'solution 9': {NINE}"
    with pytest.raises(PlanError) as exc:
        kd.plan(kd.puma560(), (0.5, 0.2, 0.4), (0.4, 0.3, 0.5), duration=1.0, branch="solution 1")
    assert str(exc.value) == f"branch 'solution 1': {FAMILY}leave branch out"


def test_a_study_motion_says_branch_its_key(tmp_path):
    save_robot(_skew3(), tmp_path / "skew3.toml")
    text = (f'robot = "skew3.toml"\n[[motion]]\nname = "m"\nkind = "joint"\nfrom = {list(P)}\nto = {list(P2)}\n'
            'duration = 1.0\nbranch = "solution 9"\n')
    with pytest.raises(StudyError) as exc:
        plan_study(study_from_toml(text, folder=tmp_path))
    assert str(exc.value) == f"motion 1: m: branch 'solution 9': {NINE}"


def test_the_command_line_says_branch_as_typed(tmp_path, capsys):
    arm = tmp_path / "skew3.toml"
    save_robot(_skew3(), arm)
    argv = ["traj", "--robot", str(arm), "--from", *map(str, P), "--to", *map(str, P2), "--duration", "1"]
    assert main([*argv, "--branch", "solution 9"]) == 2
    assert capsys.readouterr().err.strip() == f"kinedyn: error: --branch 'solution 9': {NINE}"
    puma = tmp_path / "puma.toml"
    save_robot(kd.puma560(), puma)
    assert main(["torques", "--robot", str(puma), "--from", "0.5", "0.2", "0.4", "--to", "0.4", "0.3", "0.5",
                 "--duration", "1", "--branch", "solution 1"]) == 2
    assert capsys.readouterr().err.strip().splitlines()[-1] == (f"kinedyn: error: --branch 'solution 1': {FAMILY}"
                                                                "leave --branch out")


REDUNDANT = ("redundant arm: more than 3 joints for a 3-D position, so its solutions form a continuum; this is the "
             "one nearest the reference q0 (0 where not given, moved into the joint limits) within the joint limits")


def test_the_redundant_arm_note_names_q0_and_near(capsys):
    p = np.array([0.4, 0.2, 0.5])
    sol = kd.ik(kd.panda(), p)
    assert sol.note == REDUNDANT
    np.testing.assert_allclose(kd.fk(kd.panda(), sol.q[0])[:3, 3], p, atol=1e-9)
    assert main(["ik", "0.4", "0.2", "0.5", "--robot", "panda"]) == 0
    assert capsys.readouterr().out.splitlines()[1] == "  " + REDUNDANT.replace(  # named as this command takes it
        "the reference q0", "--near's joint values")
    assert main(["robot", "panda"]) == 0
    assert ("inverse kinematics: positions numeric; poses numeric (redundant arm: the solution nearest --near)"
            in capsys.readouterr().out)


def test_the_roll_note_names_q0_and_near():
    """A 5-axis pitch arm given a point and a pitch: its roll is free, q0's q5 (--near's)."""
    links = [kd.Link(d=0.3), kd.Link(alpha=math.pi / 2), kd.Link(a=0.4), kd.Link(a=0.3),
             kd.Link(alpha=math.pi / 2, a=0.1)]
    arm = kd.Robot(links, convention="mdh", tool=kd.Frame.from_xyz_rpy([0.0, 0.0, 0.1], [0, 0, 0]))
    q = np.array([0.3, 0.8, -1.1, -0.9, 0.4])
    T = kd.fk(arm, q)
    from kinedyn.kinematics.inverse_lowdof import tool_pitch

    sol = kd.ik(arm, T[:3, 3], pitch=float(tool_pitch(arm, q)), q0=q)
    assert sol.note == ("the wrist roll (q5) turns the tool about its approach direction, so a pitch leaves it free: "
                        "set to 0.4 (q0's q5, or 0; give a full pose to choose it)")
    assert np.any(np.all(np.abs(sol.q[sol.valid] - q) < 1e-9, axis=-1))


def test_a_point_alone_on_a_5_axis_arm_says_how_to_choose_its_roll():
    """A point alone is solved at the default pitch with the roll at 0 (q0 would make it the redundant
    arm's nearest solution instead): the note says how to choose the roll, not "q0's q5"."""
    links = [kd.Link(d=0.3), kd.Link(alpha=math.pi / 2), kd.Link(a=0.4), kd.Link(a=0.3),
             kd.Link(alpha=math.pi / 2, a=0.1)]
    arm = kd.Robot(links, convention="mdh", tool=kd.Frame.from_xyz_rpy([0.0, 0.0, 0.1], [0, 0, 0]))
    p = np.array([0.5, 0.1, 0.2])
    sol = kd.ik(arm, p)
    assert sol.valid.all() and np.all(sol.q[:, 4] == 0.0)
    np.testing.assert_allclose(kd.fk(arm, sol.q)[:, :3, 3], np.broadcast_to(p, (4, 3)), atol=1e-12)
    assert sol.note.endswith("the wrist roll (q5) turns the tool about its approach direction, so a pitch leaves it "
                             "free: set to 0 (give a pitch with q0, or a full pose, to choose it)")
