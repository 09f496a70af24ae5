"""URDF import on the layouts the makers' own description packages give once xacro has run: each test
file in tests/data reproduces a structural feature of a published description (root and fixed frames,
angles as xacro prints them, mimic joints off the chain, several leaves, ros2_control / gazebo /
transmission tags) with that arm's published geometry. Oracles: Pinocchio's own URDF reader (every
link frame, the tool, rnea to 1e-10), the makers' DH tables, and FK of every closed-form IK answer."""

from pathlib import Path

import numpy as np
import pytest
from test_urdf_import import _cli, assert_matches_pinocchio

import kinedyn
from kinedyn.io.config import ConfigError
from kinedyn.io.urdf_read import read_urdf, robot_from_urdf

DATA = Path(__file__).parent / "data"


@pytest.mark.parametrize("name, tip, dof", [
    ("ur5e_ros2", "tool0", 6),
    ("abb_irb6700_like", "tool0", 6),
])
def test_vendor_layouts_read_by_default_and_equal_pinocchio(rng, name, tip, dof):
    path = DATA / f"{name}.urdf"
    arm = read_urdf(path)
    assert arm.tip == tip and arm.robot.dof == dof and arm.robot.has_inertia
    assert_matches_pinocchio(arm, path.read_text(), rng, count=30)


def test_ur5e_ros2_layout_is_urs_table_with_tool0_as_tip(rng):
    """world root, base_link_inertia turned by pi, ft_frame and tool0 both fixed to wrist_3_link:
    tool0 (REP 199's tool frame) is the default tip; the arm is the built-in UR5e seen from base_link."""
    arm = read_urdf(DATA / "ur5e_ros2.urdf")
    r = arm.robot
    assert arm.root == "world" and arm.tip == "tool0"
    assert [lk.name for lk in r.links] == ["shoulder_link", "upper_arm_link", "forearm_link",
                                           "wrist_1_link", "wrist_2_link", "wrist_3_link"]
    np.testing.assert_allclose(r.d, [0.1625, 0, 0, 0.1333, 0.0997, 0.0996], atol=1e-10)
    np.testing.assert_allclose(np.abs(r.a), [0, 0, 0.425, 0.3922, 0, 0], atol=1e-12)
    # pi/2 written 1.570796327 by xacro: alpha is the file's angle, not pi/2 rounded
    assert abs(abs(r.alpha[1]) - 1.570796327) < 1e-15
    turned = kinedyn.ur5e().replace(base=kinedyn.Frame.from_xyz_rpy(rpy=(0, 0, np.pi), where="base"))
    q = rng.uniform(-np.pi, np.pi, (50, 6))
    np.testing.assert_allclose(kinedyn.fk(r, q), kinedyn.fk(turned, q), atol=1e-9)
    # the hand-laid UR5e file (no world, no ft_frame) is the same arm, tool0 to tool0
    np.testing.assert_allclose(kinedyn.fk(r, q), kinedyn.fk(read_urdf(DATA / "ur5e.urdf").robot, q), atol=1e-9)
    assert [lk.effort_limit for lk in r.links] == [150.0, 150.0, 150.0, 28.0, 28.0, 28.0]
    notes = arm.notes
    assert "tip: tool0 (of the leaves ft_frame, tool0; tip= chooses another)" in notes
    assert "ignored: <ros2_control>, <gazebo> x2" in notes
    assert "<safety_controller> soft limits ignored (the <limit> is read): shoulder_pan_joint" in notes
    assert any("meshes" in n and "4 elements" in n and "not opened" in n for n in notes)
    ft = read_urdf(DATA / "ur5e_ros2.urdf", tip="ft_frame")
    np.testing.assert_allclose(kinedyn.fk(ft.robot, q), arm.link_poses(q)["ft_frame"], atol=1e-12)


def test_abb_layout_steps_past_its_mimic_cylinder_and_holds_it(rng):
    """The balancing cylinder and piston follow joint_2 (<mimic>): never the tip, held at 0 and said
    so; their mass rides on link_1 as Pinocchio's model with them locked has it."""
    arm = read_urdf(DATA / "abb_irb6700_like.urdf")
    r = arm.robot
    assert arm.tip == "tool0" and arm.joints == tuple(f"joint_{i}" for i in range(1, 7))
    np.testing.assert_allclose(np.column_stack([r.a, r.d]),
                               [[0, 0.78], [0.32, 0], [1.125, 0], [0.2, 1.1425], [0, 0], [0, 0.2]], atol=1e-12)
    assert r.links[0].mass == 640.0  # link_1 and the cylinder held on it
    assert all(lk.effort_limit is None for lk in r.links)  # effort="0": unknown
    assert ("held off the chain: cylinder_joint = 0 rad (<mimic>: -0.25 x joint_2), piston_joint = 0 m (<mimic>: "
            "0.15 x joint_2), where joint_2 = 0 puts them; the links behind them (cylinder, piston) ride fixed on link "
            "'link_1'; dynamics: their 40 kg is included as a fixed mass there (its centre of mass moves up to 0.11 m "
            "over joint_2's range), without the torque the <mimic> coupling puts on joint_2") in arm.notes
    assert arm.held == {"cylinder_joint": 0.0, "piston_joint": 0.0}
    assert "tip: tool0 (of the leaves piston, tool0; tip= chooses another)" in arm.notes
    with pytest.raises(ConfigError, match=r"joint 'cylinder_joint': mimic joints on the chain are not supported"):
        read_urdf(DATA / "abb_irb6700_like.urdf", tip="piston")


@pytest.mark.parametrize("name, family", [
    ("ur5e_ros2", "three parallel axes"),
    ("abb_irb6700_like", "spherical wrist"),
    ("fanuc_m900ib_like", "spherical wrist"),
])
def test_vendor_layouts_get_their_closed_form_family_and_all_answers_hold(rng, capsys, name, family):
    assert_closed_form_holds(rng, capsys, DATA / f"{name}.urdf", family)


def assert_closed_form_holds(rng, capsys, path, family):
    """The URDF arm at ``path`` gets the closed form of ``family``: on 200 random poses within its limits every
    valid answer holds the pose (FK, 1e-9) and the original joints are among them; ``kinedyn ik`` says so."""
    robot = kinedyn.load_robot(path)
    assert robot.ik_geometry.pose is not None and robot.ik_geometry.pose.family == family
    lo, hi = robot.joint_limits[:, 0], robot.joint_limits[:, 1]
    q0 = rng.uniform(np.maximum(lo, -2.5), np.minimum(hi, 2.5), (200, 6))
    T = kinedyn.fk(robot, q0)
    sol = kinedyn.ik(robot, T)
    assert sol.method == "analytic"
    for s in range(len(q0)):
        qs = sol.q[s][sol.valid[s]]
        assert len(qs) >= 1
        np.testing.assert_allclose(kinedyn.fk(robot, qs), np.broadcast_to(T[s], (len(qs), 4, 4)), atol=1e-9)
        wrapped = np.angle(np.exp(1j * (qs - q0[s])))
        assert np.min(np.max(np.abs(wrapped), axis=1)) < 1e-7  # the original among them
    x, y, z = T[0, :3, 3]
    code, out, err = _cli(capsys, "ik", x, y, z, "--rpy", *kinedyn.transforms.matrix_to_rpy(T[0, :3, :3]),
                          "--robot", path)
    assert code == 0, err
    assert "closed form" in out.splitlines()[0]


GRIPPER = """<robot name="g">
  <link name="base"/><link name="l1"/><link name="hand"/><link name="tcp"/><link name="left"/><link name="right"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="hand_joint" type="fixed"><parent link="l1"/><child link="hand"/><origin xyz="0 0 0.3"/></joint>
  <joint name="tcp_joint" type="fixed"><parent link="hand"/><child link="tcp"/><origin xyz="0 0 0.1"/></joint>
  <joint name="f1" type="prismatic"><parent link="hand"/><child link="left"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
  <joint name="f2" type="prismatic"><parent link="hand"/><child link="right"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/><mimic joint="f1"/></joint>
</robot>"""


@pytest.mark.parametrize("text, message", [
    (GRIPPER, "the tree has several leaves: left (a gripper's finger: its joint drives a <mimic> joint); tcp; "
              "right (behind <mimic> joints): choose the tool frame with tip=LINK (load_robot(..., tip=LINK); "
              "--tip LINK on the command line; urdf = \"FILE\" and tip = \"LINK\" in a study's [robot] table)"),
    (GRIPPER.replace("<mimic joint=\"f1\"/>", ""), "the tree has several leaves: tcp, left, right: choose"),
    (GRIPPER.replace('<link name="left"/>', '<link name="left"/><link name="cam"/>').replace(
        "</robot>", '<joint name="c" type="fixed"><parent link="hand"/><child link="cam"/></joint></robot>').replace(
        '<mimic joint="f1"/>', "").replace('type="prismatic"', 'type="fixed"'),
     "several leaves: tcp, left, cam, right (all fixed to link 'l1'): choose the tool frame with tip=LINK"),
])
def test_default_tip_refused_where_the_tool_is_not_clear(text, message):
    with pytest.raises(ConfigError) as exc:
        robot_from_urdf(text, source="g.urdf")
    msg = str(exc.value)
    assert msg.startswith("g.urdf: tip: ") and message in msg and "\n" not in msg
    assert robot_from_urdf(text, tip="tcp").robot.dof == 1


def test_tool0_is_taken_only_among_leaves_on_the_same_link():
    text = GRIPPER.replace('<mimic joint="f1"/>', "").replace('type="prismatic"', 'type="fixed"')
    arm = robot_from_urdf(text.replace('"tcp"', '"tool0"'))
    assert arm.tip == "tool0" and "tip: tool0 (of the leaves tool0, left, right; tip= chooses another)" in arm.notes
    # a tool0 on a shorter chain than another leaf is not the arm's end
    longer = text.replace('"tcp"', '"tool0"').replace('<link name="left"/>', '<link name="left"/><link name="l2"/>')
    longer = longer.replace("</robot>", '<joint name="j2" type="revolute"><parent link="left"/><child link="l2"/>'
                            '<axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>')
    assert robot_from_urdf(longer).tip == "l2"


def test_fr3_layout_asks_for_the_tool_past_its_gripper_and_reads_frankas_table(rng):
    path = DATA / "fr3_ros2.urdf"
    with pytest.raises(ConfigError, match=r"several leaves: fr3_leftfinger \(a gripper's finger: its joint drives "
                                          r"a <mimic> joint\); fr3_hand_tcp; fr3_rightfinger \(behind <mimic> "
                                          r"joints\): choose the tool frame with tip=LINK"):
        read_urdf(path)
    arm = read_urdf(path, tip="fr3_hand_tcp")
    assert arm.root == "world" and arm.robot.dof == 7
    assert_matches_pinocchio(arm, path.read_text(), rng, count=30)
    r = read_urdf(path, tip="fr3_link8").robot
    published = [(0, 0, 0.333), (-np.pi / 2, 0, 0), (np.pi / 2, 0, 0.316), (np.pi / 2, 0.0825, 0),
                 (-np.pi / 2, -0.0825, 0.384), (np.pi / 2, 0, 0), (np.pi / 2, 0.088, 0.107)]
    np.testing.assert_allclose(np.column_stack([r.alpha, r.a, r.d]), published, atol=1e-12)
    assert r.base.is_identity and r.tool.is_identity
    # <dynamics D= K= damping= friction= mu_...>: damping and friction read, the others not URDF
    assert {(lk.viscous, lk.coulomb) for lk in r.links} == {(0.003, 0.2)}
    assert r.joint_limits[5].tolist() == [0.5445, 4.5169]
    assert "ignored: <gazebo> x2, <ros2_control>" in arm.notes
    assert any(n.startswith("<safety_controller> soft limits ignored (the <limit> is read): fr3_joint1, ")
               for n in arm.notes)
    with pytest.raises(ConfigError, match=r"line \d+: joint 'fr3_finger_joint2': mimic joints on the chain"):
        read_urdf(path, tip="fr3_rightfinger")
    finger = read_urdf(path, tip="fr3_leftfinger")
    assert finger.robot.dof == 8 and finger.robot.links[-1].joint == "prismatic"
    assert_matches_pinocchio(finger, path.read_text(), rng, count=10)


def test_kinova_layout_with_cameras_asks_for_the_tool_and_is_kinovas_table(rng, capsys):
    """rpy written 3.1416 and 1.5708: consecutive axes are not parallel on this arm, so the table is
    exact for the file's numbers; continuous joints have no limits; the cameras and tool_frame tie."""
    path = DATA / "kinova_gen3_like.urdf"
    with pytest.raises(ConfigError, match=r"several leaves: camera_link, camera_depth_frame, camera_color_frame, "
                                          r"tool_frame \(all fixed to link 'bracelet_link'\): choose the tool"):
        read_urdf(path)
    arm = read_urdf(path, tip="tool_frame")
    r = arm.robot
    assert r.dof == 7 and [lk.limits is None for lk in r.links] == [True, False] * 3 + [True]
    assert_matches_pinocchio(arm, path.read_text(), rng, count=30)
    # Kinova's published DH table (classic DH, lengths to 0.1 mm): d1..d7, every a zero
    kinova_d = [-(0.1564 + 0.1284), -(0.0054 + 0.0064), -(0.2104 + 0.2104), -(0.0064 + 0.0064),
                -(0.2084 + 0.1059), 0.0, -(0.1059 + 0.0615)]
    np.testing.assert_allclose(r.d, kinova_d, atol=4e-4)
    np.testing.assert_allclose(r.a, 0, atol=1e-12)
    np.testing.assert_allclose(np.abs(r.alpha[1:]), np.pi / 2, atol=1e-4)
    q = [0.1, 0.5, -0.3, 1.2, 0.4, -0.8, 2.0]
    code, out, err = _cli(capsys, "fk", *q, "--robot", path, "--tip", "tool_frame", "--json")
    assert code == 0, err
    expected = arm.link_poses(np.array(q))["tool_frame"]
    np.testing.assert_allclose(__import__("json").loads(out)["T"], expected, atol=1e-12)


def test_fanuc_layout_negative_axes_and_mimic_linkage_kinematics_only(rng):
    """Axes written "0 -1 0" and "-1 0 0" give direction -1 (q is the file's); the parallelogram bar
    and balancers (continuous mimic joints) step aside; no inertials: kinematics only, said so."""
    path = DATA / "fanuc_m900ib_like.urdf"
    arm = read_urdf(path)
    r = arm.robot
    assert arm.tip == "tool0" and not r.has_inertia
    assert [lk.direction for lk in r.links] == [1, 1, -1, -1, -1, -1]
    np.testing.assert_allclose(np.column_stack([r.a, r.d]),
                               [[0, 0.94], [0.41, 0], [1.12, 0], [0.25, 1.285], [0, 0], [0, 0.3]], atol=1e-12)
    assert "no inertials on the moving links: kinematics only" in arm.notes
    held = [n for n in arm.notes if n.startswith("held off the chain: ")]
    assert held == [  # kinematics only: nothing said of masses
        "held off the chain: pjoint_1 = 0 rad (<mimic>: -1 x joint_3), where joint_3 = 0 puts it; the links behind "
        "it (plink_1) ride fixed on link 'link_2'",
        "held off the chain: pjoint_2 = 0 rad (<mimic>: 1 x joint_3), where joint_3 = 0 puts it; the links behind it "
        "(plink_2) ride fixed on link 'link_3'",
        "held off the chain: balancer_left_joint = 0 rad (<mimic>: 0.18 x joint_2), balancer_right_joint = 0 rad "
        "(<mimic>: 0.18 x joint_2), where joint_2 = 0 puts them; the links behind them (balancer_left, "
        "balancer_right) ride fixed on link 'link_2'",
        "held off the chain: piston_left_joint = 0 rad (<mimic>: 1.18 x joint_2), piston_right_joint = 0 rad "
        "(<mimic>: 1.18 x joint_2), where joint_2 = 0 puts them; the links behind them (piston_left, piston_right) "
        "ride fixed on link 'link_1'"]
    assert_matches_pinocchio(arm, path.read_text(), rng, count=30, dynamics=False)


def test_namespaced_tags_other_than_xacro_are_ignored_and_noted():
    """A plain URDF may carry elements of other namespaces (simulator extensions): they are not xacro
    and are ignored, with a note, as <gazebo> is."""
    text = GRIPPER.replace('<mimic joint="f1"/>', "").replace(
        "</robot>", '<sim:world xmlns:sim="http://example.org/sim"><sim:step value="0.001"/></sim:world></robot>')
    arm = robot_from_urdf(text, tip="tcp")
    assert "ignored: <sim:world>" in arm.notes
