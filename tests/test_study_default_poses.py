"""The IK points of a study that gives none, on an arm of 6 joints or more: two tool poses in front
of the arm with the gripper down, so that the report's IK table shows every solution of the pose (the
8 labelled closed-form solutions of a 6-axis arm, the nearest one of the redundant Panda), each
checked here by forward kinematics; and ``[ik] rpy``, which makes a study's own points tool poses."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.cli import main
from kinedyn.io.study import study_from_toml
from kinedyn.planning.study import POSE_CANDIDATES, Study, default_ik_points
from kinedyn.transforms import rpy_to_matrix

SIX = {"ur5e": 8, "ur10e": 8, "kr6_r900": 4, "puma560": 4}  # valid solutions of the first chosen pose


def _local(arm, T):
    """The pose ``T`` (4, 4) in the arm's base frame."""
    return np.linalg.inv(arm.T_world_base) @ T


@pytest.mark.parametrize("name", [*SIX, "panda"])
def test_the_default_points_of_a_six_or_seven_joint_arm_are_reachable_poses_gripper_down(name):
    arm = getattr(kd, name)()
    st = Study(robot=arm)
    assert st.points_posed and st.points_scale is None and len(st.ik_points) == len(st.ik_rpy) == 2
    assert st.ik_points[0] != st.ik_points[1]
    reach = arm.reach
    hand0 = _local(arm, kd.fk(arm, np.zeros(arm.dof)))[:3, 3]  # where the arm reaches at q = 0
    front = math.atan2(hand0[1], hand0[0]) if math.hypot(*hand0[:2]) > 0.1 * reach else 0.0
    for T, p, rpy in zip(st.ik_targets, st.ik_points, st.ik_rpy, strict=True):
        assert T.shape == (4, 4)
        np.testing.assert_allclose(T[:3, 3], p, atol=0)
        np.testing.assert_allclose(T[:3, :3], rpy_to_matrix(rpy), atol=1e-15)
        L = _local(arm, T)
        np.testing.assert_allclose(L[:3, 2], [0, 0, -1], atol=1e-12)  # the tool's z axis points down
        out = L[:3, 3] / np.hypot(*L[:2, 3])
        np.testing.assert_allclose(L[:3, 0], [out[0], out[1], 0], atol=1e-3)  # its x axis away from the base
        turn = math.degrees(math.atan2(L[1, 3], L[0, 3]) - front)
        assert abs((turn + 180) % 360 - 180) <= 30.5  # in front: within the candidates' 30 degrees
        assert 0 < L[2, 3] < 0.5 * reach and 0.25 * reach < math.hypot(*L[:2, 3]) < 0.65 * reach
        sol = kd.ik(arm, T)
        q = np.asarray(sol.q)[np.asarray(sol.valid)]
        if name == "panda":  # redundant: the nearest solution
            assert sol.branches == ("nearest",) and len(q) == 1
        else:
            assert sol.method.startswith("analytic") and len(sol.branches) == 8
        F = kd.fk(arm, q)  # every valid solution, checked by forward kinematics
        np.testing.assert_allclose(F, np.broadcast_to(T, F.shape), atol=1e-9)
    if name in SIX:
        assert int(np.sum(kd.ik(arm, st.ik_targets[0]).valid)) == SIX[name]


def test_the_chosen_poses_are_the_candidates_with_the_most_valid_solutions():
    """Of POSE_CANDIDATES the two with the most valid solutions, the earlier on a tie (the order is
    the preference), recomputed here from the candidates one by one."""
    from kinedyn.transforms import homogeneous

    arm = kd.kr6_r900()
    counts = []
    for out, up, turn in POSE_CANDIDATES:  # KR 6 stands straight up at q = 0: in front is the base's x axis
        a = math.radians(turn)
        p = np.round(arm.reach * np.array([out * math.cos(a), out * math.sin(a), up]), 3)
        counts.append(int(np.sum(kd.ik(arm, homogeneous(rpy_to_matrix((math.pi, 0, a)), p)).valid)))
    order = sorted(range(len(counts)), key=lambda k: -counts[k])[:2]
    points, rpy = default_ik_points(arm)
    for k, p, r in zip(order, points, rpy, strict=True):
        out, up, turn = POSE_CANDIDATES[k]
        a = math.radians(turn)
        np.testing.assert_allclose(p, np.round(arm.reach * np.array([out * math.cos(a), out * math.sin(a), up]), 3))
        np.testing.assert_allclose(rpy_to_matrix(r), rpy_to_matrix((math.pi, 0, a)), atol=1e-15)


def test_an_arm_that_holds_no_candidate_pose_gets_the_scaled_positions():
    """A 6-joint arm whose joint limits allow none of the poses falls back to the report's points,
    scaled to its reach (positions, as a 3-joint arm gets)."""
    arm = kd.ur5e()
    tight = dataclasses.replace(arm, links=tuple(dataclasses.replace(lk, limits=(-0.01, 0.01)) for lk in arm.links))
    assert not kd.ik(tight, Study(robot=arm).ik_targets[0]).valid.any()
    st = Study(robot=tight)
    assert st.ik_rpy is None and not st.points_posed and st.points_scale == pytest.approx(arm.reach / 7)
    assert all(np.shape(t) == (3,) for t in st.ik_targets)


def test_a_study_file_gives_its_points_orientations_with_ik_rpy_in_its_angle_unit():
    text = 'robot = "ur5e"\nangle_unit = "deg"\n[ik]\npoints = [[0.4, 0.2, 0.5]]\nrpy = [[180, 0, 90]]\n'
    st = study_from_toml(text)
    np.testing.assert_allclose(st.ik_rpy, [[math.pi, 0, math.pi / 2]], atol=1e-15)
    T = st.ik_targets[0]
    sol = kd.ik(st.robot, T)
    assert sol.valid.all() and len(sol.branches) == 8
    assert not st.points_posed and st.points_scale is None
    own = study_from_toml('robot = "ur5e"\n[ik]\npoints = [[0.4, 0.2, 0.5]]\n')  # positions stay positions
    assert own.ik_rpy is None and own.ik_targets[0].shape == (3,)


@pytest.mark.parametrize("ik, words", [
    ('rpy = [[3.1416, 0, 0]]', "ik: rpy gives the tool's orientation at each of the points: give points too"),
    ('points = [[0.4, 0.2, 0.5]]\nrpy = [[3.1416, 0, 0], [0, 0, 0]]',
     "ik: rpy must give one [roll, pitch, yaw] per point: 1 points, got 2"),
    ('points = [[0.4, 0.2, 0.5]]\nrpy = [[3.1416, 0]]', "ik: rpy must be a list of points of 3 finite numbers"),
])
def test_bad_ik_rpy_is_one_line_naming_it(tmp_path, capsys, ik, words):
    (tmp_path / "s.toml").write_text(f'robot = "ur5e"\n[ik]\n{ik}\n')
    assert main(["analyze", str(tmp_path / "s.toml"), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert words in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_ik_rpy_on_an_arm_of_fewer_than_six_joints_is_refused(tmp_path, capsys):
    (tmp_path / "s.toml").write_text('[ik]\npoints = [[1.3, 1.3, 1.3]]\nrpy = [[0, 0, 0]]\n')
    assert main(["analyze", str(tmp_path / "s.toml"), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "ik: rpy makes the points tool poses, which take an arm of 6 joints or more; this robot has 3" in err
    assert len(err.strip().splitlines()) == 1 and not (tmp_path / "out").exists()


def test_analyze_a_ur5e_study_shows_every_solution_of_its_default_poses(tmp_path, capsys):
    """`kinedyn analyze` on a study naming only robot = "ur5e": both the terminal and the report show
    the 8 labelled closed-form solutions of each default pose, with their orientation residuals, and
    results.json keeps each target as its 4x4 pose."""
    (tmp_path / "s.toml").write_text('robot = "ur5e"\n[sections]\ninclude = ["ik"]\n[output]\n'
                                     'formats = ["md", "json"]\nanimation = false\n')
    assert main(["analyze", str(tmp_path / "s.toml"), "-o", str(tmp_path / "out")]) == 0
    said = capsys.readouterr().out
    st = Study(robot=kd.ur5e())
    for p in st.ik_points:
        assert f"tool at ({', '.join(f'{x:g}' for x in p)}) m, rpy (3.142, 0, " in said
    assert said.count("-noflip ") == 8 and said.count("-flip ") == 8 and said.count("  valid") == 16
    md = (tmp_path / "out" / "report.md").read_text()
    assert md.count("Target pose: the tool at") == 2 and "two tool poses chosen for this arm" in md
    rows = [line for line in md.splitlines() if line.startswith(("| front-", "| back-"))]
    assert len(rows) == 16
    for line in rows:  # q1..q6, valid, FK residual (m), orientation residual (rad)
        cells = [c.strip() for c in line.strip("|").split("|")]
        assert cells[7] == "yes" and float(cells[8]) < 1e-12 and float(cells[9]) < 1e-12, line
    data = json.loads((tmp_path / "out" / "data" / "results.json").read_text())
    for table, T in zip(data["ik"], st.ik_targets, strict=True):
        np.testing.assert_allclose(table["target"], T, atol=1e-15)
        assert len(table["solutions"]) == 8 and all(r["valid"] for r in table["solutions"])


def test_an_arm_whose_dh_base_is_upside_down_gets_its_default_poses_above_the_base():
    """The Gen3-like URDF turns joint 1 about -z, so its DH base frame is upside down (and written with
    pi as 3.1416). Its default points are still tool poses above the base in the world with the gripper
    down, roll, pitch and yaw to the degree, each reached (checked by FK), not the fallback positions
    below the floor."""
    from pathlib import Path

    arm = kd.load_robot(Path(__file__).parent / "data" / "kinova_gen3_like.urdf", tip="tool_frame")
    assert arm.T_world_base[2, 2] < -0.99  # the premise: the DH base's z axis points down
    up = arm.T_world_upright
    np.testing.assert_allclose(up[:3, 2], [0, 0, 1], atol=1e-4)
    points, rpy = default_ik_points(arm)
    assert rpy is not None and len(points) == 2
    for p, r in zip(points, rpy, strict=True):
        assert 0.1 * arm.reach < p[2] - up[2, 3] < 0.5 * arm.reach  # above the base
        assert all(math.isclose(math.degrees(x), round(math.degrees(x)), abs_tol=1e-9) for x in r)
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = rpy_to_matrix(r), p
        np.testing.assert_allclose(T[:3, 2], [0, 0, -1], atol=1e-12)  # gripper down in the world
        sol = kd.ik(arm, T)
        q = np.asarray(sol.q)[np.asarray(sol.valid)]
        assert len(q) == 1
        np.testing.assert_allclose(kd.fk(arm, q[0]), T, atol=1e-9)
