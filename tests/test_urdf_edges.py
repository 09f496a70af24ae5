"""URDF files as users bring them: the chain below a fixed world -> base_link joint, continuous joints with
and without <limit>, prismatic joints, axes not along z (-y, -x, tilted, not unit, absent), <transmission>
and <gazebo> tags, a one-joint arm; each read arm equals Pinocchio's own reader (every link frame, the tool,
rnea to 1e-10). Lengths in millimetres and angles in degrees are legal URDF but almost surely mistakes:
one warning line each, and the command still runs."""

import re
import warnings

import numpy as np
import pytest
from test_urdf_import import _cli, assert_matches_pinocchio

from kinedyn.io.urdf_read import robot_from_urdf

LIMIT = '<limit lower="-2" upper="2" effort="10" velocity="1"/>'


def urdf(joints, extra="", name="edge"):
    """A URDF text: joints are (name, type, parent, child, xyz, rpy, axis or None, extra XML); every link
    gets an inertial (made up, off its frame's origin and axes)."""
    links = []
    for j in joints:
        links += [x for x in j[2:4] if x not in links]
    out = ['<?xml version="1.0"?>', f'<robot name="{name}">']
    for k, link in enumerate(links):
        out.append(f'<link name="{link}"><inertial><origin xyz="0.01 {0.02 * k} 0.03" rpy="0.1 0 0.2"/>'
                   f'<mass value="{1.0 + k}"/><inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.03"/>'
                   "</inertial></link>")
    for jn, kind, parent, child, xyz, rpy, axis, more in joints:
        ax = f'<axis xyz="{axis}"/>' if axis is not None else ""
        out.append(f'<joint name="{jn}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
                   f'<origin xyz="{xyz}" rpy="{rpy}"/>{ax}{more}</joint>')
    return "\n".join(out + [extra, "</robot>"])


WORLD = urdf([("world_joint", "fixed", "world", "base_link", "0.3 -0.2 0.5", "0.1 0.2 0.3", None, ""),
              ("j1", "revolute", "base_link", "l1", "0 0 0.2", "0 0 0", "0 0 1", LIMIT),
              ("j2", "revolute", "l1", "l2", "0.1 0 0.3", "0 0.4 0", "0 -1 0", LIMIT),
              ("j3", "prismatic", "l2", "l3", "0.2 0 0", "0 0 0", "-1 0 0",
               '<limit lower="0" upper="0.3" effort="1" velocity="1"/>'),
              ("j4", "continuous", "l3", "l4", "0 0 0.1", "0.5 0 0", "0.6 0 -0.8", ""),
              ("flange_joint", "fixed", "l4", "tool0", "0 0 0.05", "0 1.5707963267948966 0", None, "")])


def test_chain_below_a_fixed_world_joint_with_axes_the_other_way_and_tilted(rng):
    arm = robot_from_urdf(WORLD)
    r = arm.robot
    assert arm.root == "world" and arm.tip == "tool0" and r.source.chain[:2] == ("world", "base_link")
    assert [lk.joint for lk in r.links] == ["revolute", "revolute", "prismatic", "revolute"]
    # -y and -x turn the other way (direction -1); the tilted axis 0.6 0 -0.8 mostly points down: -1 too
    assert r.direction.tolist() == [1, -1, -1, -1]
    assert [lk.limits for lk in r.links] == [(-2.0, 2.0), (-2.0, 2.0), (0.0, 0.3), None]
    assert not r.base.is_identity  # the fixed world -> base_link joint is in the base transform
    assert_matches_pinocchio(arm, WORLD, rng, count=30)
    # positive q moves as the file says: j3 slides the next frame along -x of l2 (l2's x is the world's here)
    poses0, poses1 = arm.link_poses(np.zeros(4)), arm.link_poses(np.array([0, 0, 0.1, 0]))
    shift = poses1["l3"][:3, 3] - poses0["l3"][:3, 3]
    np.testing.assert_allclose(shift, -0.1 * poses0["l2"][:3, 0], atol=1e-12)


CONTINUOUS = urdf([("j1", "continuous", "base", "l1", "0 0 0.2", "0 0 0", "0 0 1",
                    '<limit lower="-1" upper="1" effort="3" velocity="2"/>'),
                   ("j2", "continuous", "l1", "l2", "0.3 0 0", "0 0 0", "0 1 0", '<limit effort="4" velocity="5"/>'),
                   ("j3", "continuous", "l2", "l3", "0.3 0 0", "0 0 0", "0 1 0", "")])


def test_continuous_joints_have_no_position_limits_whatever_the_file_writes(rng):
    arm = robot_from_urdf(CONTINUOUS)
    r = arm.robot
    assert [lk.limits for lk in r.links] == [None, None, None]
    assert [(lk.velocity_limit, lk.effort_limit) for lk in r.links] == [(2.0, 3.0), (5.0, 4.0), (None, None)]
    assert "joint 'j1': continuous, so its <limit> lower/upper are ignored (as URDF says)" in arm.notes
    assert not any("'j2'" in n or "'j3'" in n for n in arm.notes)
    assert_matches_pinocchio(arm, CONTINUOUS, rng, count=20)  # Pinocchio: (cos q, sin q) joints


AXES = urdf([("j1", "revolute", "base", "l1", "0 0 0.2", "0 0 0", None, LIMIT),  # no <axis>: URDF's 1 0 0
             ("j2", "revolute", "l1", "l2", "0 0 0.3", "0 0 0", "0 -2 0", LIMIT),
             ("j3", "revolute", "l2", "l3", "0.2 0 0", "0 0 0", "0 0 3", LIMIT)])


def test_absent_and_non_unit_axes_are_read_as_urdf_says(rng):
    arm = robot_from_urdf(AXES)
    assert arm.robot.direction.tolist() == [1, -1, 1]
    assert arm.notes[:2] == ("joint 'j2': axis [0.0, -2.0, 0.0] normalised",
                             "joint 'j3': axis [0.0, 0.0, 3.0] normalised")
    assert_matches_pinocchio(arm, AXES, rng, count=20)
    # no <axis>: joint 1 turns about the x axis of its frame (the base's here)
    p = arm.link_poses(np.array([0.5, 0.0, 0.0]))["l2"][:3, 3]
    np.testing.assert_allclose(p, [0, -0.3 * np.sin(0.5), 0.2 + 0.3 * np.cos(0.5)], atol=1e-12)


TAGS = urdf([("j1", "revolute", "base", "l1", "0 0 0.2", "0 0 0", "0 0 1", LIMIT),
             ("j2", "revolute", "l1", "l2", "0 0 0.3", "0 0 0", "0 1 0", LIMIT)],
            extra='<transmission name="t1"><type>transmission_interface/SimpleTransmission</type><joint name="j1">'
                  "<hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>"
                  '<actuator name="m1"><mechanicalReduction>50</mechanicalReduction></actuator></transmission>'
                  '<gazebo reference="l1"><material>Gazebo/Grey</material></gazebo>'
                  '<gazebo><plugin name="ros_control" filename="libgazebo_ros_control.so"/></gazebo>')


def test_transmission_gives_the_gear_ratio_and_gazebo_is_ignored_with_a_note(rng):
    arm = robot_from_urdf(TAGS)
    assert [lk.gear_ratio for lk in arm.robot.links] == [50.0, 1.0]
    assert "ignored: <gazebo> x2" in arm.notes
    assert_matches_pinocchio(arm, TAGS, rng, count=10)  # no rotor inertia: the gear ratio changes no torque


def test_a_single_prismatic_joint_is_an_arm(rng):
    text = urdf([("slide", "prismatic", "base", "carriage", "0.1 0 0.2", "0 0 0.3", "0 0 -1",
                  '<limit lower="-0.5" upper="0.5" effort="100" velocity="0.5"/>')])
    arm = robot_from_urdf(text)
    assert arm.robot.dof == 1 and arm.robot.links[0].joint == "prismatic" and arm.robot.direction.tolist() == [-1]
    assert_matches_pinocchio(arm, text, rng, count=10)


@pytest.mark.parametrize("change, warning", [
    (("0 0 0.3", "0 0 300"), r"the chain from 'base' to 'l3' is 300\.4 m long \(its joint origins\): lengths in "
                             r"millimetres\? URDF lengths are metres"),
    (('<origin xyz="0.2 0 0" rpy="0 0 0"/>', '<origin xyz="0.2 0 0" rpy="90 0 0"/>'),
     r"<origin rpy> beyond 2 pi \(a whole turn\) in joint 'j3' \(line \d+: rpy=\"90 0 0\"\): degrees\? URDF angles "
     r"are radians"),
    (('lower="-2" upper="2"', 'lower="-170" upper="170"'),
     r"joint 'j1': <limit lower=\"-170\" upper=\"170\"> is more than two turns: degrees\? URDF limits of a revolute "
     r"joint are radians"),
])
def test_millimetres_and_degrees_are_warned_about_in_one_line(capsys, tmp_path, change, warning):
    text = AXES.replace("0 -2 0", "0 -1 0").replace("0 0 3", "0 0 1")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the file as written: no warning at all
        robot_from_urdf(text)
    assert change[0] in text
    bad = text.replace(*change, 1)
    with pytest.warns(UserWarning, match="^arm.urdf: " + warning + "$"):
        arm = robot_from_urdf(bad, source="arm.urdf")
    assert len(arm.robot.source.warnings) == 1 and re.fullmatch(warning, arm.robot.source.warnings[0])
    path = tmp_path / "arm.urdf"
    path.write_text(bad)
    code, out, err = _cli(capsys, "fk", 0, 0, 0, "--robot", path)
    assert code == 0 and err.count("\n") == 1 and err.startswith(f"kinedyn: warning: {path}: ")
