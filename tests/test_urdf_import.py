"""URDF import: every URDF link frame, the tool and the inverse dynamics of the imported arm equal
Pinocchio's own URDF reader on the same file, for URDFs of real arms and for kinedyn's own export of
random arms; the DH tables found are the published ones; bad files give one line naming the problem."""

from pathlib import Path

import numpy as np
import pinocchio as pin  # a test dependency: a missing oracle fails, it does not skip
import pytest
from robots import pin_q, random_robot

import kinedyn
from kinedyn.dynamics import rnea
from kinedyn.io.config import ConfigError
from kinedyn.io.urdf import to_urdf
from kinedyn.io.urdf_read import read_urdf, robot_from_urdf
from kinedyn.kinematics.mdh_fit import mdh_from_axes
from kinedyn.transforms import dh_matrix, rotz

DATA = Path(__file__).parent / "data"
TOL = 1e-10


def pin_model(text, arm):
    """Pinocchio's model of the file, with the joints the import holds (``arm.held``: 0, a <mimic> joint
    where q = 0 puts it) locked at those values."""
    model = pin.buildModelFromXML(text)
    held = [model.getJointId(name) for name in model.names[1:] if name not in arm.joints]
    assert sorted(model.names[i] for i in held) == sorted(arm.held)
    if held:
        q_ref = pin.neutral(model)
        for name, value in arm.held.items():
            j = model.joints[model.getJointId(name)]
            q_ref[j.idx_q:j.idx_q + j.nq] = [np.cos(value), np.sin(value)] if j.nq == 2 else [value]
        model = pin.buildReducedModel(model, held, q_ref)
    assert list(model.names[1:]) == list(arm.joints)
    return model


def random_states(rng, robot, count):
    span = np.where(robot.revolute, 3.0, 0.5)
    q = rng.uniform(-1, 1, (count, robot.dof)) * span
    return q, rng.normal(size=q.shape), rng.normal(size=q.shape)


def assert_matches_pinocchio(arm, text, rng, count=20, tol=TOL, dynamics=True):
    """FK of every URDF link and of the tool, and rnea (unless ``dynamics`` is False: a
    kinematics-only file), against Pinocchio at random states."""
    model = pin_model(text, arm)
    data = model.createData()
    robot = arm.robot
    q, qd, qdd = random_states(rng, robot, count)
    poses = arm.link_poses(q)
    tool = kinedyn.fk(robot, q)
    assert robot.has_inertia == dynamics
    tau = rnea(robot, q, qd, qdd) - robot_friction(robot, qd) if dynamics else None
    assert set(poses) == {f.name for f in model.frames if f.type == pin.FrameType.BODY}
    for s in range(count):
        qp = pin_q(model, q[s])
        pin.framesForwardKinematics(model, data, qp)
        for name, T in poses.items():
            expected = data.oMf[model.getFrameId(name, pin.FrameType.BODY)].homogeneous
            np.testing.assert_allclose(T[s], expected, rtol=0, atol=tol, err_msg=name)
        np.testing.assert_allclose(tool[s], data.oMf[model.getFrameId(arm.tip, pin.FrameType.BODY)].homogeneous,
                                   rtol=0, atol=tol)
        if dynamics:
            np.testing.assert_allclose(tau[s], pin.rnea(model, data, qp, qd[s], qdd[s]), rtol=0, atol=tol)


def robot_friction(robot, qd):
    viscous = np.array([lk.viscous for lk in robot.links])
    coulomb = np.array([lk.coulomb for lk in robot.links])
    return viscous * qd + coulomb * np.sign(qd)


@pytest.mark.parametrize("name, tip, dof", [
    ("ur5e", None, 6),
    ("panda", "panda_hand_tcp", 7),
    ("panda", "panda_link8", 7),
    ("panda", "panda_leftfinger", 8),
    ("kuka_kr6_like", None, 6),
    ("scara_cobra_like", None, 4),
    ("gantry_xyz", None, 4),
])
def test_real_arm_urdf_equals_pinocchio_frames_tool_and_rnea(rng, name, tip, dof):
    path = DATA / f"{name}.urdf"
    arm = read_urdf(path, tip=tip)
    assert arm.robot.dof == dof and arm.robot.has_inertia
    assert_matches_pinocchio(arm, path.read_text(), rng)


def test_ur5e_table_is_urs_published_dh(rng):
    arm = read_urdf(DATA / "ur5e.urdf")
    r = arm.robot
    assert [lk.name for lk in r.links] == ["shoulder_link", "upper_arm_link", "forearm_link",
                                           "wrist_1_link", "wrist_2_link", "wrist_3_link"]
    assert arm.tip == "tool0" and arm.root == "base_link"
    np.testing.assert_allclose(r.d, [0.1625, 0, 0, 0.1333, 0.0997, 0.0996], atol=1e-12)
    np.testing.assert_allclose(np.abs(r.a), [0, 0, 0.425, 0.3922, 0, 0], atol=1e-12)
    assert r.base.is_identity and np.allclose(r.T_tool, np.eye(4), atol=1e-12)
    # UR's own standard-DH table, seen from base_link (turned by pi about z from UR's base frame)
    ur = kinedyn.Robot([kinedyn.Link(alpha=al, a=a, d=d) for al, a, d in (
        (np.pi / 2, 0, 0.1625), (0, -0.425, 0), (0, -0.3922, 0), (np.pi / 2, 0, 0.1333),
        (-np.pi / 2, 0, 0.0997), (0, 0, 0.0996))], convention="dh")
    q = rng.uniform(-np.pi, np.pi, (50, 6))
    Rz = np.eye(4)
    Rz[:3, :3] = rotz(np.pi)
    np.testing.assert_allclose(kinedyn.fk(r, q), Rz @ kinedyn.fk(ur, q), atol=1e-12)


def test_panda_table_is_frankas_published_modified_dh():
    r = read_urdf(DATA / "panda.urdf", tip="panda_link8").robot
    published = [(0, 0, 0.333), (-np.pi / 2, 0, 0), (np.pi / 2, 0, 0.316), (np.pi / 2, 0.0825, 0),
                 (-np.pi / 2, -0.0825, 0.384), (np.pi / 2, 0, 0), (np.pi / 2, 0.088, 0.107)]
    np.testing.assert_allclose(np.column_stack([r.alpha, r.a, r.d]), published, atol=1e-12)
    np.testing.assert_allclose(r.offset, 0, atol=1e-12)
    assert r.joint_limits[3].tolist() == [-3.0718, -0.0698]
    assert r.base.is_identity and r.tool.is_identity


def test_kuka_negative_axes_turn_the_urdf_way(rng):
    """axis="0 0 -1": positive q1 turns the arm clockwise seen from above, as in the file."""
    r = read_urdf(DATA / "kuka_kr6_like.urdf").robot
    q = np.zeros(6)
    p0 = kinedyn.fk(r, q)[:3, 3]
    q[0] = 0.1
    p1 = kinedyn.fk(r, q)[:3, 3]
    assert np.cross(np.r_[p0[:2], 0], np.r_[p1[:2], 0])[2] < 0  # clockwise about +z
    np.testing.assert_allclose(p0, [0.025 + 0.455 + 0.420 + 0.080, 0, 0.400 + 0.035], atol=1e-12)


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_round_trip_of_kinedyns_export_gives_the_same_arm(rng, convention):
    for _ in range(12):
        n = int(rng.integers(1, 8))
        robot = random_robot(rng, n=n, convention=convention, base=bool(rng.integers(2)))
        links = [lk.replace(limits=(-2.0, 1.5), viscous=0.1 * i, coulomb=0.02 * i)
                 for i, lk in enumerate(robot.links)]
        robot = robot.replace(links=links)
        text = to_urdf(robot)
        arm = robot_from_urdf(text)
        back = arm.robot
        assert back.dof == n and arm.tip == "tool"
        assert [lk.joint for lk in back.links] == [lk.joint for lk in robot.links]
        assert [lk.limits for lk in back.links] == [lk.limits for lk in robot.links]
        assert [(lk.viscous, lk.coulomb) for lk in back.links] == [(lk.viscous, lk.coulomb) for lk in links]
        q, qd, qdd = random_states(rng, robot, 10)
        np.testing.assert_allclose(kinedyn.fk(back, q), kinedyn.fk(robot, q), rtol=0, atol=TOL)
        np.testing.assert_allclose(rnea(back, q, qd, qdd), rnea(robot, q, qd, qdd), rtol=0, atol=TOL)
        # each exported joint frame link_i is kinedyn's joint frame i
        frames = kinedyn.fk_frames(robot, q)
        poses = arm.link_poses(q)
        for i, lk in enumerate(robot.links, 1):
            frame = frames[:, i] if convention == "mdh" else frames[:, i] @ np.linalg.inv(
                dh_matrix(lk.alpha, lk.a, 0.0, 0.0, "dh"))
            np.testing.assert_allclose(poses[f"link_{i}"], frame, rtol=0, atol=TOL)
        assert_matches_pinocchio(arm, text, rng, count=5)


def test_payload_of_the_export_rides_on_the_last_link(rng):
    robot = random_robot(rng, n=4).with_payload(1.5, (0.01, 0.02, 0.1), np.diag([1e-3, 2e-3, 3e-3]))
    back = robot_from_urdf(to_urdf(robot)).robot
    q, qd, qdd = random_states(rng, robot, 10)
    np.testing.assert_allclose(rnea(back, q, qd, qdd), rnea(robot, q, qd, qdd), rtol=0, atol=TOL)


# -- the DH fit on its own ----------------------------------------------------------------------
def _fk_axes(fit, revolute, q):
    """World poses of DH frames 1..n at q from a fit's base and rows."""
    T, out = fit.base, []
    for (alpha, a, theta, d), rev, x in zip(fit.rows, revolute, q, strict=True):
        T = T @ dh_matrix(alpha, a, theta + (x if rev else 0.0), d + (0.0 if rev else x), "mdh")
        out.append(T)
    return out


def test_fit_puts_each_z_on_its_axis_for_special_geometries(rng):
    cases = {
        "parallel": ([[0, 0, 0], [1, 0, 0], [2, 0.5, 0]], [[0, 0, 1]] * 3),
        "coincident": ([[0, 0, 0], [0, 0, 1], [0, 0, 2]], [[0, 0, 1], [0, 0, -1], [0, 0, 1]]),
        "intersecting": ([[0, 0, 0.3], [0, 0, 0.3], [0.1, 0.2, 0.3]], [[0, 0, 1], [0, 1, 0], [1, 0, 0]]),
        "off the root": ([[0.3, -0.2, 0.1], [1, 1, 1], [0, 2, 1]], [[1, 1, 0], [0, 0, -1], [1, -2, 3]]),
        "nearly parallel": ([[0, 0, 0], [0.4, 0, 0], [0.4, 0.3, 0]], [[0, 0, 1], [1e-3, 0, 1], [0, 1, 0]]),
    }
    for name, (points, dirs) in cases.items():
        tool = np.eye(4)
        tool[:3, 3] = [0.5, 0.1, -0.2]
        fit = mdh_from_axes(points, dirs, tool)
        assert fit.residual < 1e-9, name
        for F, p, z in zip(fit.frames[1:], points, dirs, strict=True):
            z = np.asarray(z, float) / np.linalg.norm(z)
            np.testing.assert_allclose(F[:3, 2], z, atol=1e-12, err_msg=name)
            np.testing.assert_allclose(np.cross(F[:3, 3] - p, z), 0, atol=1e-9, err_msg=name)
        np.testing.assert_allclose(fit.frames[-1] @ fit.tool, tool, atol=1e-12, err_msg=name)
    # parallel axes: d = 0 where the normal can be chosen; coincident: a = 0 and no offset
    fit = mdh_from_axes(*cases["parallel"], np.eye(4))
    assert fit.rows[1, 3] == 0 and fit.rows[1, 0] == 0
    fit = mdh_from_axes(*cases["coincident"], np.eye(4))
    np.testing.assert_allclose(fit.rows[1:, [1, 2]], 0, atol=1e-15)
    np.testing.assert_allclose(np.abs(fit.rows[1:, 0]), [np.pi, np.pi])
    # 1e-3 rad from parallel: the true normal, 400 m away; 1e-7 rad: taken as parallel, and said so
    points, dirs = cases["nearly parallel"]
    assert [(i, round(d)) for i, _, d in mdh_from_axes(points, dirs, np.eye(4)).far] == [(1, 400)]
    fit = mdh_from_axes(points, [[0, 0, 1], [1e-7, 0, 1], [0, 1, 0]], np.eye(4))
    assert fit.far == () and [i for i, _ in fit.rounded] == [1] and 0.9e-7 < fit.residual < 1.1e-7
    assert fit.rows[1, 3] == 0 and fit.rows[1, 1] == 0.4


# -- bad files ------------------------------------------------------------------------------------
ARM = """<robot name="t">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="{kind}"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>{extra}</joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><origin xyz="0.5 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""


@pytest.mark.parametrize("text, message", [
    ('<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY x "lol">]>\n<robot name="t">&x;</robot>',
     "line 2: a DOCTYPE declaration is not accepted"),
    (ARM.format(kind="floating", extra=""), "joint 'j1': floating joints are not supported"),
    (ARM.format(kind="planar", extra=""), "joint 'j1': planar joints are not supported"),
    (ARM.format(kind="revolute", extra='<mimic joint="j2"/>'), "joint 'j1': mimic joints on the chain"),
    (ARM.format(kind="hinge", extra=""), "joint 'j1': type must be one of"),
    (ARM.format(kind="continuous", extra='<origin xyz="0 0 nan"/>'), "joint 'j1': <origin xyz> must be finite"),
    (ARM.format(kind="continuous", extra='<origin xyz="0 0"/>'), "<origin xyz> must be 3 numbers"),
    (ARM.format(kind="revolute", extra='<limit lower="1" upper="-1"/>'), "lower 1 is above upper -1"),
    (ARM.format(kind="continuous", extra="").replace('<child link="b"/>', '<child link="bb"/>'),
     "child link 'bb' is not defined (did you mean 'b'?)"),
    (ARM.format(kind="continuous", extra="").replace('<link name="c"/>', '<link name="c"/><link name="d"/>'),
     "several root links: a, d"),
    (ARM.format(kind="continuous", extra="").replace('<child link="c"/>', '<child link="b"/>'),
     "link 'b' is already the child of joint 'j1'"),
    ("<robot><link name='a'/><xacro:macro name='m'/></robot>", "xacro macros are not URDF"),
    (ARM.format(kind="continuous", extra='<origin xyz="0 0 ${d1}"/>'),
     "line 3: <origin>: xacro expressions ('0 0 ${d1}') are not URDF: expand the file first"),
    (ARM.format(kind="continuous", extra="").replace('<link name="c"/>',
                                                     '<link name="c"><visual><geometry><mesh filename='
                                                     '"$(find arm)/m.stl"/></geometry></visual></link>'),
     "xacro expressions ('$(find arm)/m.stl') are not URDF"),
    ("<robot><link name='a'>", "not well-formed XML"),
    ("<sdf/>", "top element must be <robot>"),
    ("<robot><link name='a'/><link name='b'/><joint name='j' type='fixed'><parent link='a'/>"
     "<child link='b'/></joint></robot>", "no moving joint"),
])
def test_bad_urdf_gives_one_line_naming_the_problem(text, message):
    with pytest.raises(ConfigError) as exc:
        robot_from_urdf(text, source="arm.urdf")
    msg = str(exc.value)
    assert msg.startswith("arm.urdf: ") and message in msg and "\n" not in msg


def test_entities_are_refused_before_any_expansion():
    bomb = ('<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaaaaaaaa">'
            + "".join(f'<!ENTITY a{i} "{"&a;" * 10}">' for i in range(8)) + ']><robot>&a7;</robot>')
    with pytest.raises(ConfigError, match="DOCTYPE declaration is not accepted"):
        robot_from_urdf(bomb)


def test_tip_is_asked_for_when_the_tree_branches_and_named_when_wrong():
    with pytest.raises(ConfigError, match=r"several leaves: panda_leftfinger \(a gripper's finger: its joint "
                                          r"drives a <mimic> joint\); panda_hand_tcp; panda_rightfinger \(behind "
                                          r"<mimic> joints\): choose the tool frame with tip=LINK"):
        read_urdf(DATA / "panda.urdf")
    with pytest.raises(ConfigError, match="no link named 'panda_hnd'.*did you mean 'panda_hand'"):
        read_urdf(DATA / "panda.urdf", tip="panda_hnd")
    with pytest.raises(ConfigError, match="tip is for URDF files"):
        kinedyn.load_robot(DATA / "x.toml", tip="a")


def test_load_robot_reads_urdf_and_notes_what_it_ignored():
    robot = kinedyn.load_robot(DATA / "panda.urdf", tip="panda_hand_tcp")
    assert robot.name == "panda" and robot.dof == 7 and robot.links[0].name == "panda_link1"
    notes = read_urdf(DATA / "panda.urdf", tip="panda_hand_tcp").notes
    assert any("meshes" in n and "8 elements" in n for n in notes)
    assert ("held off the chain: panda_finger_joint1 = 0 m, panda_finger_joint2 = 0 m (<mimic>: 1 x "
            "panda_finger_joint1, held); the links behind them (panda_leftfinger, panda_rightfinger) ride fixed on "
            "link 'panda_link7'; dynamics: their 0.03 kg is included as a fixed mass there") in notes
    assert not any("velocity and effort limits" in n for n in notes)  # read now, not left out
    first = robot.links[0]
    assert (first.velocity_limit, first.effort_limit) == (2.175, 87.0)


# -- the command line and study files ---------------------------------------------------------------
def _cli(capsys, *argv):
    from kinedyn.cli import main

    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_robot_command_prints_the_table_base_tool_and_notes_of_a_urdf(capsys):
    code, out, err = _cli(capsys, "robot", DATA / "gantry_xyz.urdf")
    assert code == 0, err
    assert "gantry_xyz: 4 joints, modified DH (Craig)" in out
    assert "tool: xyz = (0.01, 0, 0) m, rpy = (0, 0.4, 0) rad" in out
    assert "base: xyz = (0, -0.2, 1.5) m, rpy = (1.5708, 0, 1.5708) rad" in out
    assert "root link frame is the world frame; tip link tool is the tool frame (the default)" in out
    assert "joints: q1 x (link bridge), q2 y (link carriage), q3 z (link ram), q4 w (link wrist)" in out
    code, out, err = _cli(capsys, "robot", DATA / "ur5e.urdf", "--json")
    info = __import__("json").loads(out)
    assert info["urdf"]["tip"] == "tool0" and info["links"][2]["name"] == "forearm_link"
    assert any("meshes" in note for note in info["urdf"]["notes"])


def test_every_command_takes_a_urdf_and_its_tip(capsys):
    q = [0.1, -0.4, 0.2, -2.0, 0.3, 1.6, 0.5]
    code, out, err = _cli(capsys, "fk", *q, "--robot", DATA / "panda.urdf", "--tip", "panda_hand_tcp", "--json")
    assert code == 0, err
    expected = kinedyn.fk(read_urdf(DATA / "panda.urdf", tip="panda_hand_tcp").robot, q)
    np.testing.assert_allclose(__import__("json").loads(out)["T"], expected, atol=1e-12)
    code, out, err = _cli(capsys, "fk", *q, "--robot", DATA / "panda.urdf")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "several leaves" in err and "--tip" in err
    code, out, err = _cli(capsys, "fk", 0, 0, 0, "--tip", "tool0")
    assert code == 2 and "--tip is for URDF robots" in err


def test_study_reads_a_urdf_beside_it_and_a_urdf_table_with_a_tip(tmp_path):
    from kinedyn.io import load_study

    for name in ("ur5e", "panda"):
        (tmp_path / f"{name}.urdf").write_bytes((DATA / f"{name}.urdf").read_bytes())
    (tmp_path / "ur.toml").write_text('robot = "ur5e.urdf"\n')
    assert load_study(tmp_path / "ur.toml").robot == kinedyn.load_robot(DATA / "ur5e.urdf")
    (tmp_path / "panda.toml").write_text('[robot]\nurdf = "panda.urdf"\ntip = "panda_link8"\n')
    assert load_study(tmp_path / "panda.toml").robot.dof == 7
    (tmp_path / "bad.toml").write_text('[robot]\nurdf = "panda.urdf"\ntipp = "x"\n')
    with pytest.raises(ConfigError, match="robot: unknown key 'tipp'"):
        load_study(tmp_path / "bad.toml")


def _ur5e_with_a_tilted_elbow(pitch: str) -> str:
    """The UR5e file with the elbow's frame turned by pitch then by -pi/2: with pitch written as pi/2
    rounded, the elbow axis leans off the shoulder's by the rounding."""
    old = ('<parent link="upper_arm_link"/>\n    <child link="forearm_link"/>\n'
           '    <origin xyz="-0.425 0 0" rpy="0 0 0"/>')
    text = (DATA / "ur5e.urdf").read_text()
    assert old in text
    return text.replace(old, '<parent link="mid"/>\n    <child link="forearm_link"/>\n'
                        '    <origin xyz="0 0 0" rpy="0 -1.5707963267948966 0"/>').replace(
        '<link name="base"/>', '<link name="base"/>\n  <link name="mid"/>\n  <joint name="mid_joint" '
        f'type="fixed"><parent link="upper_arm_link"/><child link="mid"/><origin xyz="-0.425 0 0" '
        f'rpy="0 {pitch} 0"/></joint>')


def test_axes_within_1e8_rad_of_parallel_are_taken_as_parallel(rng):
    """pi/2 written to 9 digits tilts the elbow axis by 2e-10 rad: the table is UR's, and the arm is
    the file's to the tilt times the arm's size."""
    text = _ur5e_with_a_tilted_elbow("1.570796327")
    arm = robot_from_urdf(text)
    np.testing.assert_allclose(arm.robot.d, [0.1625, 0, 0, 0.1333, 0.0997, 0.0996], atol=1e-9)
    # 2e-10 rad on a 1 m arm: 1e-10 m in the frames, 1e-9 N m on torques of 10-50 N m
    assert_matches_pinocchio(arm, text, rng, count=5, tol=1e-8)


def test_axes_written_with_rounded_angles_are_taken_as_parallel_and_said_so(rng):
    """1.5708 for pi/2 leans the elbow axis by 3.7e-6 rad: taken as parallel (UR's table), with a
    warning, rather than a common normal 1e5 m away."""
    text = _ur5e_with_a_tilted_elbow("1.5708")
    with pytest.warns(UserWarning, match=r"arm.urdf: joints 'shoulder_lift_joint' and 'elbow_joint': their "
                                         r"axes are 3\.7e-06 rad from parallel and are taken as parallel"):
        arm = robot_from_urdf(text, source="arm.urdf")
    (said,) = arm.robot.source.warnings  # kept on the robot, for the report
    assert said.startswith("joints 'shoulder_lift_joint' and 'elbow_joint': their axes are 3.7e-06 rad from parallel")
    np.testing.assert_allclose(arm.robot.d, [0.1625, 0, 0, 0.1333, 0.0997, 0.0996], atol=1e-5)
    assert_matches_pinocchio(arm, text, rng, count=5, tol=1e-4)


def test_axes_further_from_parallel_stay_exact_and_say_where_their_normal_is(rng):
    text = _ur5e_with_a_tilted_elbow("1.5697963267948966")  # 1e-3 rad: meant, and a normal far away
    with pytest.warns(UserWarning, match=r"joints 'shoulder_lift_joint' and 'elbow_joint': their axes are "
                                         r"1\.0e-03 rad from parallel, so their common normal is \d+ m away"):
        arm = robot_from_urdf(text, source="arm.urdf")
    assert abs(arm.robot.d[1]) > 100
    # frames exact; torques lose digits to inertias taken about origins 400 m away (as the warning says)
    assert_matches_pinocchio(arm, text, rng, count=5, tol=1e-8)


def _screw(point, axis, revolute, x):
    """Pose (4, 4) of a turn by x about the line (point, axis), or a slide by x along axis."""
    T = np.eye(4)
    if not revolute:
        T[:3, 3] = x * axis
        return T
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    R = np.eye(3) + np.sin(x) * K + (1 - np.cos(x)) * K @ K
    T[:3, :3], T[:3, 3] = R, point - R @ point
    return T


def test_fit_equals_the_product_of_exponentials_of_its_axes_on_random_arms(rng):
    """An independent route: FK from the DH rows equals the screw product of the given axes, for random
    arms whose consecutive axes are skew, parallel, anti-parallel, intersecting or coincident."""
    for _ in range(60):
        n = int(rng.integers(1, 8))
        points, dirs = [rng.uniform(-1, 1, 3)], [rng.normal(size=3)]
        for _ in range(n - 1):
            kind = rng.choice(["skew", "parallel", "antiparallel", "intersecting", "coincident"])
            z = dirs[-1] / np.linalg.norm(dirs[-1])
            if kind == "skew":
                points.append(rng.uniform(-1, 1, 3)), dirs.append(rng.normal(size=3))
            elif kind in ("parallel", "antiparallel"):
                points.append(rng.uniform(-1, 1, 3)), dirs.append(z if kind == "parallel" else -z)
            elif kind == "intersecting":
                points.append(points[-1] + rng.normal() * z), dirs.append(rng.normal(size=3))
            else:
                points.append(points[-1] + rng.normal() * z), dirs.append(z * rng.choice([-1, 1]))
        dirs = [d / np.linalg.norm(d) for d in dirs]
        revolute = rng.uniform(size=n) > 0.25
        tool = np.eye(4)
        tool[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0] * [1, 1, 1]
        if np.linalg.det(tool[:3, :3]) < 0:
            tool[:3, 0] *= -1
        tool[:3, 3] = rng.uniform(-1, 1, 3)
        fit = mdh_from_axes(points, dirs, tool)
        assert fit.residual < 1e-12 and fit.far == () and fit.rounded == ()
        for _ in range(3):
            q = rng.uniform(-3, 3, n)
            expected = np.eye(4)
            for p, z, rev, x in zip(points, dirs, revolute, q, strict=True):
                expected = expected @ _screw(p, z, rev, x)
            got = _fk_axes(fit, revolute, q)[-1] @ fit.tool
            np.testing.assert_allclose(got, expected @ tool, rtol=0, atol=1e-12)


def test_an_imported_arm_saves_to_toml_and_reads_back_equal(tmp_path):
    robot = kinedyn.load_robot(DATA / "gantry_xyz.urdf")
    kinedyn.save_robot(robot, tmp_path / "gantry.toml")
    assert kinedyn.load_robot(tmp_path / "gantry.toml") == robot


def test_imported_ur5e_and_panda_are_the_built_in_arms(rng):
    """Two routes to the same arms: the URDF files here (ur_description's layout, franka_description's)
    and the built-in arms from the makers' DH tables. UR's base frame is base_link turned by pi."""
    from kinedyn.model.presets import builtin_robot

    turn = np.eye(4)
    turn[:3, :3] = rotz(np.pi)
    for name, tip, base in (("ur5e", None, turn), ("panda", "panda_link8", np.eye(4))):
        imported, built_in = read_urdf(DATA / f"{name}.urdf", tip=tip).robot, builtin_robot(name)
        q = rng.uniform(-2, 2, (20, built_in.dof))
        np.testing.assert_allclose(kinedyn.fk(imported, q), base @ kinedyn.fk(built_in, q), rtol=0, atol=1e-10)


@pytest.mark.parametrize("name", ["ur5e", "kuka_kr6_like"])
def test_imported_six_axis_arms_get_the_closed_form_pose_ik(capsys, name):
    code, out, err = _cli(capsys, "ik", 0.4, 0.2, 0.5, "--rpy", 180, 0, 90, "--deg", "--robot", DATA / f"{name}.urdf")
    assert code == 0, err
    assert "closed form" in out.splitlines()[0] and "numeric" not in out.splitlines()[0]


def test_a_moving_link_without_inertial_gets_zero_mass_and_a_note(rng):
    text = (DATA / "scara_cobra_like.urdf").read_text()
    start = text.index('<link name="outer_link">')
    text = text[:start] + '<link name="outer_link">\n  ' + text[text.index("</link>", start):]
    arm = robot_from_urdf(text)
    assert [lk.mass for lk in arm.robot.links] == [5.0, 0.0, 1.0, 0.3]
    assert "no <inertial> on outer_link (nor on links fixed to it): zero mass" in arm.notes
    assert_matches_pinocchio(arm, text, rng, count=5)


def test_ur5e_urdf_is_the_builtin_turned_half_a_turn_as_documented(rng):
    """The UR5e docstring's recipe: the built-in with its base turned by pi about z is the URDF's arm,
    pose for pose, tool frames included."""
    from kinedyn import Frame

    urdf = read_urdf(DATA / "ur5e.urdf").robot
    turned = kinedyn.ur5e().replace(base=Frame.from_xyz_rpy(rpy=(0, 0, np.pi), where="base"))
    q = rng.uniform(-np.pi, np.pi, (50, 6))
    np.testing.assert_allclose(kinedyn.fk(urdf, q), kinedyn.fk(turned, q), atol=1e-12)
    assert not np.allclose(kinedyn.fk(urdf, q), kinedyn.fk(kinedyn.ur5e(), q), atol=1e-3)
