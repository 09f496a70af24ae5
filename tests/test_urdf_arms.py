"""URDF import of more real arms, each from its maker's published geometry (tests/data, the file's header
says where the numbers come from): a FANUC LR Mate 200iD (shoulder and elbow offsets, axes 0 -1 0 and
-1 0 0), a Staubli TX2-60 (a lateral offset between J2 and J3) in ROS-Industrial layouts, and a Yaskawa GP8
as a CAD exporter writes it (every link frame turned: rpy on every joint, no axis along a frame axis).
Oracles: Pinocchio's own URDF reader (every link frame, the tool, rnea to 1e-10), the product of
exponentials of the data sheet's axes (written here, not read from the file), the data sheets' lengths,
and FK of every closed-form IK answer."""

import re
import warnings
from pathlib import Path

import numpy as np
import pytest
from test_urdf_import import _cli, assert_matches_pinocchio
from test_urdf_vendor import assert_closed_form_holds

import kinedyn
from kinedyn.io.urdf_read import read_urdf, robot_from_urdf
from kinedyn.kinematics.mdh_fit import mdh_from_axes
from kinedyn.transforms import xyz_rpy_to_matrix

DATA = Path(__file__).parent / "data"
ARMS = ["fanuc_lrmate200id_like", "staubli_tx2_60_like", "motoman_gp8_cad_export"]


@pytest.mark.parametrize("name", ARMS)
def test_arm_equals_pinocchio_every_link_frame_tool_and_rnea(rng, name):
    path = DATA / f"{name}.urdf"
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # full-precision files: no warning
        arm = read_urdf(path)
    assert arm.tip == "tool0" and arm.robot.dof == 6 and arm.robot.has_inertia
    assert arm.robot.source.warnings == ()
    assert_matches_pinocchio(arm, path.read_text(), rng, count=30)


def _poe(points, axes, q, M):
    """Forward kinematics by the product of exponentials: joint i turns about the line through
    points[i] along axes[i] (base frame, q = 0); M (4, 4) the tool at q = 0."""
    out = np.eye(4)
    for p, w, qi in zip(points, axes, q, strict=True):
        w = np.asarray(w, float) / np.linalg.norm(w)
        K = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
        R = np.eye(3) + np.sin(qi) * K + (1 - np.cos(qi)) * K @ K
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R, (np.eye(3) - R) @ np.asarray(p, float)
        out = out @ T
    return out @ M


# the data sheets' geometry at q = 0 (base frame): the joint axes as lines, and the flange
SHEETS = {
    # J1 330 mm, shoulder offset 50, arm 330, elbow offset 35, forearm 335, flange 80 (mm)
    "fanuc_lrmate200id_like": ([(0, 0, 0), (0.05, 0, 0.33), (0.05, 0, 0.66), (0.05, 0, 0.695), (0.385, 0, 0.695),
                                (0.385, 0, 0.695)],
                               [(0, 0, 1), (0, 1, 0), (0, -1, 0), (-1, 0, 0), (0, -1, 0), (-1, 0, 0)],
                               (0.465, 0, 0.695)),
    # J1 375 mm, arm 290, lateral offset 20, forearm 310, flange 70 (mm); the arm upright at q = 0
    "staubli_tx2_60_like": ([(0, 0, 0), (0, 0, 0.375), (0, 0.02, 0.665), (0, 0.02, 0.665), (0, 0.02, 0.975),
                             (0, 0.02, 0.975)],
                            [(0, 0, 1), (0, 1, 0), (0, 1, 0), (0, 0, 1), (0, 1, 0), (0, 0, 1)],
                            (0, 0.02, 1.045)),
    # S 330 mm, shoulder offset 40, lower arm 345, elbow offset 40, forearm 340, flange 80 (mm)
    "motoman_gp8_cad_export": ([(0, 0, 0), (0.04, 0, 0.33), (0.04, 0, 0.675), (0.04, 0, 0.715), (0.38, 0, 0.715),
                                (0.46, 0, 0.715)],
                               [(0, 0, 1), (0, 1, 0), (0, -1, 0), (-1, 0, 0), (0, -1, 0), (-1, 0, 0)],
                               (0.46, 0, 0.715)),
}


@pytest.mark.parametrize("name", ARMS)
def test_arm_is_the_data_sheets_geometry(rng, name):
    """The tool point of the file's arm is the data sheet's (product of exponentials of its axes), at random
    q, whatever frames the file's links are written in."""
    arm = read_urdf(DATA / f"{name}.urdf")
    points, axes, flange = SHEETS[name]
    M = np.eye(4)
    M[:3, 3] = flange
    q = rng.uniform(-2.5, 2.5, (40, 6))
    got = kinedyn.fk(arm.robot, q)[:, :3, 3]
    expected = np.array([_poe(points, axes, qi, M)[:3, 3] for qi in q])
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)


def test_lrmate_and_staubli_tables_are_the_data_sheets():
    r = read_urdf(DATA / "fanuc_lrmate200id_like.urdf").robot
    np.testing.assert_allclose(np.column_stack([r.a, r.d]),
                               [[0, 0.33], [0.05, 0], [0.33, 0], [0.035, 0.335], [0, 0], [0, 0.08]], atol=1e-12)
    assert [lk.direction for lk in r.links] == [1, 1, -1, -1, -1, -1]  # axes 0 -1 0 and -1 0 0
    assert all(lk.effort_limit is None for lk in r.links) and r.links[5].velocity_limit == 17.45
    s = read_urdf(DATA / "staubli_tx2_60_like.urdf").robot
    np.testing.assert_allclose(np.column_stack([s.a, s.d]),
                               [[0, 0.375], [0, 0], [0.29, 0.02], [0, 0.31], [0, 0], [0, 0.07]], atol=1e-12)
    np.testing.assert_allclose(s.joint_limits[4], np.radians([-121, 132.5]), atol=1e-12)


@pytest.mark.parametrize("name", ARMS)
def test_arm_gets_the_spherical_wrist_closed_form_and_every_answer_holds(rng, capsys, name):
    assert_closed_form_holds(rng, capsys, DATA / f"{name}.urdf", "spherical wrist")


def test_cad_export_links_keep_their_turned_frames_and_say_so(rng):
    """Every link frame of the CAD file is turned from its DH frame: each link keeps it (Link.frame), the
    import says so, and the URDF export writes the links there (the file's own joint origins back)."""
    path = DATA / "motoman_gp8_cad_export.urdf"
    arm = read_urdf(path)
    assert all(lk.frame is not None for lk in arm.robot.links)
    assert ("the URDF link frames are not the DH frames: the DH table, com and inertia are in the DH frames; "
            "each link keeps its URDF frame (Link.frame), and the URDF export writes it there") in arm.notes
    out = kinedyn.io.to_urdf(arm.robot)
    back = robot_from_urdf(out)
    q = rng.uniform(-2, 2, (10, 6))
    for name, T in arm.link_poses(q).items():
        if name in back.link_frames:
            np.testing.assert_allclose(back.link_poses(q)[name], T, rtol=0, atol=1e-12)
    # the joint origins written back are the file's, to rounding
    joints = ("S_joint", "L_joint", "U_joint", "R_joint", "B_joint", "T_joint")

    def origins(text):
        found = re.finditer(r'<joint name="(\w+)"[^>]*>.*?<origin xyz="([^"]*)" rpy="([^"]*)"', text, re.S)
        return {m[1]: xyz_rpy_to_matrix([float(v) for v in m[2].split()], [float(v) for v in m[3].split()])
                for m in found if m[1] in joints}

    mine, theirs = origins(out), origins(path.read_text())
    assert set(mine) == set(theirs) == set(joints)
    for joint in joints:
        np.testing.assert_allclose(mine[joint], theirs[joint], rtol=0, atol=1e-14, err_msg=joint)


def test_cad_export_written_short_is_rounded_with_warnings_and_keeps_its_closed_form(rng):
    """The same file with every number written to 6 digits (as many exporters do): the parallel L and U
    axes are 1e-6 rad apart and the wrist axes miss one point by 1e-7 m. The L and U axes are taken as
    parallel and those lengths as 0, each said in one warning, so the arm keeps its closed form; it then
    differs from the file by about that much (Pinocchio's reader on the short file, to 1e-5 m)."""
    text = (DATA / "motoman_gp8_cad_export.urdf").read_text()

    def short(m):
        return f'{m[1]}="' + " ".join(f"{float(v):.6g}" for v in m[2].split()) + '"'

    text = re.sub(r'(rpy|xyz)="([^"]*)"', short, text)
    text = re.sub(r'<axis (xyz)="([^"]*)"', lambda m: "<axis " + short(m), text)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        arm = robot_from_urdf(text, source="gp8.urdf")
    said = [str(w.message) for w in caught]
    assert len(said) == 2, said
    assert re.match(r"gp8\.urdf: joints 'L_joint' and 'U_joint': their axes are [0-9.]+e-0[67] rad from parallel and "
                    r"are taken as parallel", said[0])
    assert re.match(r"gp8\.urdf: DH lengths (\w_\d = -?[0-9.]+e-0[78] m, )+\w_\d = -?[0-9.]+e-0[78] m \(below a "
                    r"micrometre\) are taken as 0, so the arm differs from the file by about that", said[1]), said[1]
    robot = arm.robot
    assert robot.alpha[2] == 0.0  # L and U parallel in the table
    assert robot.ik_geometry.pose is not None and robot.ik_geometry.pose.family == "spherical wrist"
    assert_matches_pinocchio(arm, text, rng, count=10, tol=1e-5)
    q0 = rng.uniform(-1.0, 1.0, (50, 6))
    T = kinedyn.fk(robot, q0)
    sol = kinedyn.ik(robot, T)
    assert sol.method == "analytic"
    for s in range(len(q0)):
        qs = sol.q[s][sol.valid[s]]
        np.testing.assert_allclose(kinedyn.fk(robot, qs), np.broadcast_to(T[s], (len(qs), 4, 4)), atol=1e-9)


def test_dh_lengths_below_a_micrometre_are_taken_as_zero_and_listed():
    """Axes that meet but for 3e-8 m (a wrist written short): the length is 0 in the table and listed
    in ``short``; the rebuilt axis moves by that much (``residual``); lengths of 1e-5 m stay."""
    points = [(0, 0, 0), (0, 0, 0.4), (0.3, 0, 0.4), (0.3, 0, 0.4 + 3e-8)]
    axes = [(0, 0, 1), (0, 1, 0), (1, 0, 0), (0, 1, 0)]
    tool = np.eye(4)
    tool[:3, 3] = (0.4, 0, 0.4)
    fit = mdh_from_axes(points, axes, tool)
    assert [name for name, _ in fit.short] == ["a_3"] and abs(fit.short[0][1]) == pytest.approx(3e-8, rel=1e-6)
    assert fit.rows[3, 1] == 0.0 and 2e-8 < fit.residual < 4e-8
    points[3] = (0.3, 0, 0.4 + 1e-5)
    fit = mdh_from_axes(points, axes, tool)
    assert fit.short == () and abs(fit.rows[3, 1]) == pytest.approx(1e-5, rel=1e-9) and fit.residual < 1e-15


@pytest.mark.parametrize("name", ARMS)
def test_robot_command_on_the_arm_reads_as_a_user_wants(capsys, name):
    """`kinedyn robot FILE`: no warning for a full-precision file, the chain from the root to tool0, the
    closed form named, the links whose URDF frames are not their DH frames said."""
    code, out, err = _cli(capsys, "robot", DATA / f"{name}.urdf")
    assert code == 0 and err == "", err
    joined = " ".join(line.strip() for line in out.splitlines())
    assert "inverse kinematics: positions numeric; poses closed form (spherical wrist)" in joined
    assert "is the world frame; tip link tool0 is the tool frame (the default)" in joined
    assert "not their DH frames" in joined or "the URDF link frames are not the DH frames" in joined
    assert "mesh files are not opened" in joined
