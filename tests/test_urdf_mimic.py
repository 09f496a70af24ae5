"""URDF import of ``<mimic>`` joints off the chain: each is held where the chain's q = 0 puts it
(``multiplier * value + offset`` of the joint it names: 0 for a chain joint, the held value for a joint off
the chain), the links behind ride fixed on the chain with their mass, and the note says which joints, at
which values, and what that does to the dynamics. Oracles: Pinocchio's reader with those joints locked
(every link frame, the tool and rnea to 1e-10), and Pinocchio's own mimic model (``mimic=True``), which
moves them: the same link frames and torques where the joint they follow is at 0 and at rest, but for
the coupling's torque on that joint, which the note says is not modelled."""

import re
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from test_urdf_import import TOL, _cli, assert_matches_pinocchio

from kinedyn.dynamics import rnea
from kinedyn.io.config import ConfigError
from kinedyn.io.urdf_read import read_urdf, robot_from_urdf

DATA = Path(__file__).parent / "data"
PATH = DATA / "mimic_linkage.urdf"
FOLLOWERS = {"joint_2_bar": -0.5, "joint_2_rod": 0.1}  # the <mimic> joints of joint_2 and their multipliers


def test_mimic_joints_are_held_where_q0_puts_them_and_equal_pinocchio_locked_there(rng):
    arm = read_urdf(PATH, tip="tool")
    assert arm.joints == ("joint_1", "joint_2", "joint_3", "joint_4")
    # -0.5 * 0 + 0.2, 0.1 * 0 + 0.05, a plain joint off the chain at 0, and -1 * (finger_a held at 0) + 0.01
    assert arm.held == {"joint_2_bar": 0.2, "joint_2_rod": 0.05, "joint_4_finger_a": 0.0, "joint_4_finger_b": 0.01}
    assert_matches_pinocchio(arm, PATH.read_text(), rng, count=30)
    assert arm.robot.links[0].mass == 8.0 + 2.5 + 0.8 and arm.robot.links[3].mass == 1.0 + 0.1 + 0.1
    notes = [n for n in arm.notes if n.startswith("held off the chain")]
    reach = float(re.search(r"moves up to ([0-9.e-]+) m over joint_2's range", notes[0])[1])
    assert notes == [
        "held off the chain: joint_2_bar = 0.2 rad (<mimic>: -0.5 x joint_2 + 0.2), joint_2_rod = 0.05 m (<mimic>: "
        "0.1 x joint_2 + 0.05), where joint_2 = 0 puts them; the links behind them (bar, rod) ride fixed on link "
        f"'link_1'; dynamics: their 3.3 kg is included as a fixed mass there (its centre of mass moves up to {reach:g} "
        "m over joint_2's range), without the torque the <mimic> coupling puts on joint_2",
        "held off the chain: joint_4_finger_a = 0 m, joint_4_finger_b = 0.01 m (<mimic>: -1 x joint_4_finger_a + "
        "0.01, held); the links behind them (finger_a, finger_b) ride fixed on link 'link_4'; dynamics: their 0.2 kg "
        "is included as a fixed mass there"]


def _mimic_state(model, arm, q):
    """Pinocchio mimic-model vector (positions, velocities or accelerations: nq = nv here) of chain values
    q (4,), the joint off the chain (finger_a) at 0, its held value."""
    assert model.nq == model.nv
    out = np.zeros(model.nq)
    for name, value in zip(arm.joints, q, strict=True):
        out[model.joints[model.getJointId(name)].idx_q] = value
    return out


def test_pinocchio_mimic_model_agrees_where_the_followed_joint_is_at_zero_but_for_the_coupling_torque(rng):
    """Where joint_2 is at 0 and at rest, the mimic joints are where the import holds them: every link frame
    equals Pinocchio's mimic model, and so does every torque but joint_2's, which lacks exactly what the
    coupling puts on it (the multiplier times the torque each mimic joint needs, from Pinocchio's own
    full model). Elsewhere the linkage moves in Pinocchio and not in kinedyn."""
    arm = read_urdf(PATH, tip="tool")
    text = PATH.read_text()
    mim, full = pin.buildModelFromXML(text, mimic=True), pin.buildModelFromXML(text)
    assert mim.nv == 5  # joint_1..4 and finger_a: the mimic joints have no velocity of their own
    dm, df = mim.createData(), full.createData()
    for _ in range(10):
        q, qd, qdd = rng.uniform(-1, 1, (3, 4))
        q[1] = qd[1] = qdd[1] = 0.0
        pin.framesForwardKinematics(mim, dm, _mimic_state(mim, arm, q))
        for name, T in arm.link_poses(q).items():
            np.testing.assert_allclose(T, dm.oMf[mim.getFrameId(name, pin.FrameType.BODY)].homogeneous,
                                       rtol=0, atol=TOL, err_msg=name)
        ours = rnea(arm.robot, q, qd, qdd)
        tau_mim = pin.rnea(mim, dm, _mimic_state(mim, arm, q), _mimic_state(mim, arm, qd), _mimic_state(mim, arm, qdd))
        qf, vf, af = (np.zeros(full.nq) for _ in range(3))
        for x, values in ((qf, q), (vf, qd), (af, qdd)):
            for name, value in zip(arm.joints, values, strict=True):
                x[full.joints[full.getJointId(name)].idx_q] = value
        for name, value in arm.held.items():
            qf[full.joints[full.getJointId(name)].idx_q] = value
        tau_full = pin.rnea(full, df, qf, vf, af)
        coupling = sum(m * tau_full[full.joints[full.getJointId(name)].idx_v] for name, m in FOLLOWERS.items())
        assert abs(coupling) > 0.1  # the bar's weight: what the note says is not in the dynamics
        for k, name in enumerate(arm.joints):
            expected = tau_mim[mim.joints[mim.getJointId(name)].idx_v] - (coupling if name == "joint_2" else 0.0)
            assert abs(ours[k] - expected) < TOL, name
    q = np.array([0.3, 0.6, -0.2, 0.1])  # joint_2 turned: the bar turns with it in Pinocchio only
    pin.framesForwardKinematics(mim, dm, _mimic_state(mim, arm, q))
    bar = dm.oMf[mim.getFrameId("bar", pin.FrameType.BODY)].homogeneous
    assert np.abs(arm.link_poses(q)["bar"] - bar).max() > 0.1


def test_the_notes_centre_of_mass_reach_is_pinocchios_over_the_joints_range():
    """"moves up to X m over joint_2's range": the bar and rod's centre of mass in link_1's frame, from
    Pinocchio's mimic model on a finer grid of joint_2 over its limits [-1.5, 1.2], agrees to the 2 digits said."""
    arm = read_urdf(PATH, tip="tool")
    reach = float(re.search(r"moves up to ([0-9.e-]+) m over joint_2's range", " ".join(arm.notes))[1])
    mim = pin.buildModelFromXML(PATH.read_text(), mimic=True)
    data = mim.createData()
    parts = {name: mim.inertias[mim.frames[mim.getFrameId(name, pin.FrameType.BODY)].parentJoint] for name in
             ("bar", "rod")}
    assert {name: p.mass for name, p in parts.items()} == {"bar": 2.5, "rod": 0.8}

    def com(s):
        pin.forwardKinematics(mim, data, _mimic_state(mim, arm, np.array([0.0, s, 0.0, 0.0])))
        link1 = data.oMi[mim.getJointId("joint_1")]
        total = sum(p.mass * (link1.inverse() * data.oMi[mim.frames[mim.getFrameId(n, pin.FrameType.BODY)]
                                                            .parentJoint]).act(p.lever) for n, p in parts.items())
        return total / 3.3

    c0 = com(0.0)
    exact = max(np.linalg.norm(com(s) - c0) for s in np.linspace(-1.5, 1.2, 2701))
    assert exact > 0.05 and abs(reach - exact) <= 0.005 * max(1.0, exact / 0.1)


@pytest.mark.parametrize("change, message", [
    (('<mimic joint="joint_2" multiplier="-0.5"', '<mimic joint="joint_9" multiplier="-0.5"'),
     r"line \d+: joint 'joint_2_bar': <mimic> names joint 'joint_9', which is not defined "
     r"\(did you mean 'joint_\d'\?\)"),
    (('<mimic joint="joint_2" multiplier="-0.5"', '<mimic joint="tool_joint" multiplier="-0.5"'),
     r"joint 'joint_2_bar': <mimic> names joint 'tool_joint', a fixed joint \(it must move\)"),
    (('<mimic joint="joint_2" multiplier="-0.5"', '<mimic joint="joint_2_rod" multiplier="-0.5"'),
     r"joint 'joint_2_\w+': <mimic> joints follow each other in a loop: joint_2_\w+ -> joint_2_\w+ -> joint_2_\w+$"),
    (('multiplier="-0.5"', 'multiplier="half"'),
     r"joint 'joint_2_bar': <mimic multiplier> must be 1 number, got 'half'"),
    (('<mimic joint="joint_2" multiplier="-0.5" offset="0.2"/>', '<mimic multiplier="-0.5"/>'),
     r"joint 'joint_2_bar': <mimic> needs joint=\"...\" \(the joint it follows\)"),
])
def test_bad_mimic_joints_are_one_line_errors(capsys, tmp_path, change, message):
    text = PATH.read_text()
    assert change[0] in text
    text = text.replace(*change)
    if "loop" in message:
        text = text.replace('<mimic joint="joint_2" multiplier="0.1"', '<mimic joint="joint_2_bar" multiplier="0.1"')
    with pytest.raises(ConfigError, match=message):
        robot_from_urdf(text, tip="tool")
    bad = tmp_path / "bad.urdf"
    bad.write_text(text)
    code, out, err = _cli(capsys, "robot", bad, "--tip", "tool")
    assert code == 2 and out == "" and err.count("\n") == 1 and "Traceback" not in err


def test_robot_command_says_which_joints_are_held_and_what_it_means(capsys):
    code, out, err = _cli(capsys, "robot", PATH, "--tip", "tool")
    assert code == 0, err
    assert "  note: held off the chain: joint_2_bar = 0.2 rad (<mimic>: -0.5 x joint_2 + 0.2)," in out
    assert "without the torque the <mimic> coupling puts on joint_2" in out


def _inertial(mass, xyz):
    return (f'<inertial><origin xyz="{xyz}" rpy="0.2 0.1 0"/><mass value="{mass}"/>'
            '<inertia ixx="0.004" ixy="0.0002" ixz="0" iyy="0.006" iyz="0" izz="0.005"/></inertial>')


FOLLOW = f"""<?xml version="1.0"?>
<robot name="followers">
  <link name="base_link"/>
  <link name="link_1">{_inertial(4.0, "0 0.02 0.1")}</link>
  <link name="link_2">{_inertial(3.0, "0.2 0 0.01")}</link>
  <link name="link_3">{_inertial(2.0, "0.15 0.01 0")}</link>
  <link name="tool"/>
  <link name="cover">{_inertial(1.5, "0.05 0.03 0.02")}</link>
  <link name="counter">{_inertial(2.5, "-0.12 0 0.01")}</link>
  <link name="elbow_shell">{_inertial(0.7, "0.02 -0.03 0")}</link>
  <link name="elbow_plate">{_inertial(0.3, "0.01 0 0.04")}</link>
  <joint name="joint_1" type="revolute"><origin xyz="0 0 0.3"/><parent link="base_link"/><child link="link_1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="joint_2" type="revolute"><origin xyz="0.05 0 0.2"/><parent link="link_1"/><child link="link_2"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="joint_3" type="revolute"><origin xyz="0.4 0 0"/><parent link="link_2"/><child link="link_3"/>
    <axis xyz="0 -1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="tool_joint" type="fixed"><origin xyz="0.3 0 0"/><parent link="link_3"/><child link="tool"/></joint>
  <joint name="joint_2_cover" type="revolute"><origin xyz="0.05 0 0.2" rpy="0 0.3 0"/><parent link="link_1"/>
    <child link="cover"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="0" velocity="0"/>
    <mimic joint="joint_2" multiplier="1" offset="0.1"/></joint>
  <joint name="joint_2_counter" type="revolute"><origin xyz="0 0 0"/><parent link="link_2"/><child link="counter"/>
    <axis xyz="0 -1 0"/><limit lower="-3" upper="3" effort="0" velocity="0"/>
    <mimic joint="joint_2" multiplier="1"/></joint>
  <joint name="joint_3_shell" type="revolute"><origin xyz="0.4 0 0"/><parent link="link_2"/>
    <child link="elbow_shell"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="0" velocity="0"/>
    <mimic joint="joint_3" multiplier="-1"/></joint>
  <joint name="shell_plate" type="fixed"><origin xyz="0.05 0 0.02"/><parent link="elbow_shell"/>
    <child link="elbow_plate"/></joint>
</robot>
"""


def test_mimic_links_that_keep_their_pose_on_a_chain_link_move_with_it_exactly(rng):
    """A cover on joint 2's axis turning with it (multiplier 1, an offset), a counterweight on that axis that
    joint 2's turn leaves still (axis the other way), a shell on joint 3's axis turning with link 3 and a
    plate fixed to it: each moves with that chain link, so kinematics and dynamics equal Pinocchio's mimic
    model at every state, not only where the joint followed is at 0."""
    arm = robot_from_urdf(FOLLOW, tip="tool")
    assert arm.followers == {"joint_2_cover": "link_2", "joint_2_counter": "link_1", "joint_3_shell": "link_3"}
    assert arm.held == {}
    assert [lk.mass for lk in arm.robot.links] == [4.0 + 2.5, 3.0 + 1.5, 2.0 + 0.7 + 0.3]
    assert ("<mimic> off the chain, exact: joint_2_cover = 0.1 rad (<mimic>: 1 x joint_2 + 0.1) at q = 0; the "
            "links behind it (cover) keep one pose on link 'link_2' whatever q is, so they move with it "
            "(kinematics and dynamics exact)") in arm.notes
    assert not any(n.startswith("held off the chain") for n in arm.notes)
    mim = pin.buildModelFromXML(FOLLOW, mimic=True)
    data = mim.createData()
    assert mim.nq == mim.nv == 3
    for _ in range(20):
        q, qd, qdd = rng.uniform(-1.5, 1.5, (3, 3))
        pin.framesForwardKinematics(mim, data, q)
        for name, T in arm.link_poses(q).items():
            np.testing.assert_allclose(T, data.oMf[mim.getFrameId(name, pin.FrameType.BODY)].homogeneous,
                                       rtol=0, atol=TOL, err_msg=name)
        np.testing.assert_allclose(rnea(arm.robot, q, qd, qdd), pin.rnea(mim, data, q, qd, qdd), rtol=0, atol=TOL)
    # moved off joint 2's axis, the cover no longer keeps its pose on link 2: held, and said so
    moved = robot_from_urdf(FOLLOW.replace('<origin xyz="0.05 0 0.2" rpy="0 0.3 0"/>',
                                           '<origin xyz="0.05 0.01 0.25" rpy="0 0.3 0"/>'), tip="tool")
    assert "joint_2_cover" not in moved.followers and moved.held == {"joint_2_cover": 0.1}


def test_a_long_chain_with_a_mimic_follower_is_read(rng):
    """The follower check draws its test configurations at the chain's size: a 70-joint chain (more
    joints than any fixed table would hold) with a cover turning with joint 40 reads, and the cover rides
    on link 40."""
    n = 70
    inertial = ('<inertial><mass value="0.1"/><origin xyz="0 0 0.05"/>'
                '<inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial>')
    links = "".join(f'<link name="link_{i}">{inertial}</link>' for i in range(n + 1))
    joints = "".join(
        f'<joint name="joint_{i}" type="revolute"><parent link="link_{i - 1}"/><child link="link_{i}"/>'
        f'<origin xyz="0 0 0.1" rpy="{0.3 * (i % 3)} 0 0"/><axis xyz="0 0 1"/>'
        '<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>' for i in range(1, n + 1))
    cover = ('<link name="cover"/><joint name="joint_40_cover" type="revolute"><parent link="link_39"/>'
             '<child link="cover"/><origin xyz="0 0 0.1" rpy="0.3 0 0"/><axis xyz="0 0 1"/>'
             '<limit lower="-3" upper="3" effort="1" velocity="1"/><mimic joint="joint_40" multiplier="1"/>'
             '</joint>')
    arm = robot_from_urdf(f'<robot name="long">{links}{joints}{cover}</robot>', tip=f"link_{n}")
    assert len(arm.joints) == n and arm.followers == {"joint_40_cover": "link_40"} and arm.held == {}
