"""URDF round trip and where an arm came from: a URDF read by kinedyn keeps its joint names (each link's
``joint_name``) as well as its link names through the URDF export, the TOML robot file and back; both
files equal Pinocchio's own reader (every link frame, the tool, rnea to 1e-10); ``robot.source`` keeps
the file, the chain, the tip and the import's notes, and ``kinedyn robot`` prints them."""

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from robots import random_robot
from test_urdf_import import TOL, _cli, assert_matches_pinocchio, random_states

import kinedyn
from kinedyn.dynamics import rnea
from kinedyn.io.config import ConfigError, robot_from_toml
from kinedyn.io.urdf import to_urdf
from kinedyn.io.urdf_read import read_urdf, robot_from_urdf
from kinedyn.model import RobotSource

DATA = Path(__file__).parent / "data"

FILES = [("ur5e", None), ("ur5e_ros2", None), ("panda", "panda_hand_tcp"), ("panda", "panda_leftfinger"),
         ("kuka_kr6_like", None), ("abb_irb6700_like", None), ("fanuc_m900ib_like", None),
         ("fr3_ros2", "fr3_hand_tcp"), ("kinova_gen3_like", "tool_frame"), ("scara_cobra_like", None),
         ("gantry_xyz", None)]


def chain_joint_names(path, arm):
    """The moving joints from the root to the tip, read straight from the file's XML (not by kinedyn)."""
    root = ET.parse(path).getroot()
    by_child = {j.find("child").get("link"): j for j in root.findall("joint")}
    names, link = [], arm.tip
    while link in by_child:
        j = by_child[link]
        if j.get("type") != "fixed":
            names.append(j.get("name"))
        link = j.find("parent").get("link")
    return names[::-1]


@pytest.mark.parametrize("name, tip", FILES)
def test_import_export_import_keeps_joint_and_link_names_and_equals_pinocchio(rng, name, tip):
    path = DATA / f"{name}.urdf"
    arm = read_urdf(path, tip=tip)
    robot = arm.robot
    assert [lk.joint_name for lk in robot.links] == list(arm.joints) == chain_joint_names(path, arm)
    text = to_urdf(robot)
    back = robot_from_urdf(text, tip=tip)
    assert [lk.name for lk in back.robot.links] == [lk.name for lk in robot.links]
    assert [lk.joint_name for lk in back.robot.links] == [lk.joint_name for lk in robot.links]
    assert back.joints == arm.joints
    assert list(pin.buildModelFromXML(text).names[1:]) == list(arm.joints)  # Pinocchio reads them too
    dynamics = robot.has_inertia
    assert_matches_pinocchio(arm, path.read_text(), rng, count=8, dynamics=dynamics)
    assert_matches_pinocchio(back, text, rng, count=8, dynamics=dynamics)
    q, qd, qdd = random_states(rng, robot, 10)
    np.testing.assert_allclose(kinedyn.fk(back.robot, q), kinedyn.fk(robot, q), rtol=0, atol=TOL)
    if dynamics:
        np.testing.assert_allclose(rnea(back.robot, q, qd, qdd), rnea(robot, q, qd, qdd), rtol=0, atol=TOL)


@pytest.mark.parametrize("name, tip", [("ur5e_ros2", None), ("panda", "panda_hand_tcp"), ("gantry_xyz", None)])
def test_toml_file_of_a_urdf_keeps_joint_names_and_says_where_it_came_from(tmp_path, rng, name, tip):
    path = DATA / f"{name}.urdf"
    robot = kinedyn.load_robot(path, tip=tip)
    toml = tmp_path / f"{name}.toml"
    kinedyn.save_robot(robot, toml)
    text = toml.read_text()
    assert f'joint_name = "{robot.links[0].joint_name}"' in text
    head = text.split("[[link]]")[0]
    assert f"# converted from {path} (URDF): chain {robot.source.root} -> " in head
    assert ("# note: " in head) == bool(robot.source.notes)
    assert all(line.startswith("#") or "=" in line or not line for line in head.splitlines())
    back = kinedyn.load_robot(toml)
    assert back == robot  # bit for bit, joint names included
    assert [lk.joint_name for lk in back.links] == [lk.joint_name for lk in robot.links]
    assert back.source == RobotSource("toml", file=str(toml), left_out=robot.source.left_out)  # (left_out_links)
    assert to_urdf(back) == to_urdf(robot)  # the URDF export of the TOML file is the URDF's
    q = rng.uniform(-1, 1, (5, robot.dof))
    np.testing.assert_allclose(kinedyn.fk(back, q), kinedyn.fk(robot, q), rtol=0, atol=0)


def test_joint_name_in_a_toml_file_is_checked():
    base = 'name = "a"\n[[link]]\nalpha = 0.0\na = 0.0\nd = 1.0\n'
    assert robot_from_toml(base + 'joint_name = "waist_joint"\n').links[0].joint_name == "waist_joint"
    with pytest.raises(ConfigError, match=r"^<string>: link 1: joint_name must be a string, got 3$"):
        robot_from_toml(base + "joint_name = 3\n")
    with pytest.raises(ConfigError, match=r"unknown key 'jointname' \(did you mean 'joint_name'\?\)"):
        robot_from_toml(base + 'jointname = "w"\n')
    with pytest.raises(ConfigError, match=r"joint_name must be printable text"):
        robot_from_toml(base + 'joint_name = "w\\u001b[31m"\n')


def test_export_names_never_collide_with_its_own_frames(rng):
    """Names as the arm gives them where they are plain URDF names; a clash with the export's fixed frames
    (world, base_link, tool, frame_i, base_joint, tool_joint, frame_i_joint) or with each other, an empty
    name or one with other characters falls back or is cleaned; Pinocchio reads every result."""
    for convention in ("mdh", "dh"):
        robot = random_robot(rng, n=5, convention=convention)
        names = ["tool", "frame_2", "a b", "arm/link-3.x", "a_b"]
        joints = ["base_joint", "j", "j", "", "frame_1_joint"]
        robot = robot.replace(links=[lk.replace(name=n, joint_name=j)
                                     for lk, n, j in zip(robot.links, names, joints, strict=True)])
        text = to_urdf(robot)
        back = robot_from_urdf(text)
        got_links = [lk.name for lk in back.robot.links]
        assert got_links == ["link_1", "link_2", "a_b", "arm/link-3.x", "link_5"]
        assert list(back.joints) == ["joint_1", "j", "joint_3", "joint_4", "joint_5"]
        model = pin.buildModelFromXML(text)
        assert list(model.names[1:]) == list(back.joints)
        q, qd, qdd = random_states(rng, robot, 5)
        np.testing.assert_allclose(kinedyn.fk(back.robot, q), kinedyn.fk(robot, q), rtol=0, atol=TOL)
        np.testing.assert_allclose(rnea(back.robot, q, qd, qdd), rnea(robot, q, qd, qdd), rtol=0, atol=TOL)


def test_robot_source_says_where_each_arm_came_from(tmp_path):
    path = DATA / "ur5e_ros2.urdf"
    arm = read_urdf(path)
    src = arm.robot.source
    assert src.kind == "urdf" and src.file == str(path) and not src.tip_given
    assert src.chain == ("world", "base_link", "base_link_inertia", "shoulder_link", "upper_arm_link",
                         "forearm_link", "wrist_1_link", "wrist_2_link", "wrist_3_link", "flange", "tool0")
    assert (src.root, src.tip) == (arm.root, arm.tip) == ("world", "tool0")
    assert src.joints == arm.joints and src.notes == arm.notes and src.warnings == ()
    assert kinedyn.load_robot(path, tip="ft_frame").source.tip_given
    assert kinedyn.load_robot(path).source == src
    assert robot_from_urdf(path.read_bytes()).robot.source.file == "<string>"
    # kept by the robot's own changes, never part of its equality
    assert arm.robot.with_payload(2.0).source == src
    assert arm.robot.replace(source=None) == arm.robot
    ur = kinedyn.load_robot("ur5e")
    assert ur.source.kind == "builtin" and ur.source.name == "ur5e" and "Universal Robots" in ur.source.citation
    assert ur == kinedyn.ur5e() and kinedyn.ur5e().source is None
    kinedyn.save_robot(ur, tmp_path / "ur.toml")
    assert kinedyn.load_robot(tmp_path / "ur.toml").source.lines() == [f"read from {tmp_path / 'ur.toml'} "
                                                                          "(kinedyn robot file)"]
    assert ur.source.lines()[0] == "built-in arm ur5e"
    with pytest.raises(kinedyn.ModelError, match="source must be a RobotSource, got str"):
        ur.replace(source="ur5e")


def test_robot_command_prints_file_chain_tip_and_notes_from_the_robot(capsys):
    path = DATA / "abb_irb6700_like.urdf"
    code, out, err = _cli(capsys, "robot", path)
    assert code == 0, err
    lines = out.splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("read from "))
    assert all(len(line) <= 110 for line in lines[k:])
    for i in range(len(lines) - 1, k, -1):  # the lines wrapped at 110 characters, joined
        if lines[i].startswith("    "):
            lines[i - 1:i + 1] = [lines[i - 1] + " " + lines[i].strip()]
    assert lines[k] == (f"read from {path} (URDF): chain base_link -> link_1 -> link_2 -> link_3 -> link_4 -> "
                        "link_5 -> link_6 -> flange -> tool0")
    assert lines[k + 1] == "  root link base_link is the world frame; tip link tool0 is the tool frame (the default)"
    assert [line.removeprefix("  note: ") for line in lines[k + 2:] if line.startswith("  note: ")] == \
        list(read_urdf(path).notes)
    assert "joints: q1 joint_1 (link link_1), q2 joint_2 (link link_2)," in out
    code, out, err = _cli(capsys, "robot", DATA / "ur5e_ros2.urdf", "--tip", "ft_frame", "--json")
    info = json.loads(out)["urdf"]
    assert info["tip"] == "ft_frame" and info["tip_given"] and info["chain"][-1] == "ft_frame"
    assert info["warnings"] == [] and info["notes"] == list(read_urdf(DATA / "ur5e_ros2.urdf", tip="ft_frame").notes)
    assert info["joints"] == [row["joint_name"] for row in json.loads(out)["links"]]
    code, out, err = _cli(capsys, "robot", DATA / "ur5e_ros2.urdf", "--tip", "ft_frame")
    assert "tip link ft_frame is the tool frame (chosen with tip=)" in out
