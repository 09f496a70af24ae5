"""URDF export: structure, numbers and conventions (Pinocchio parses it in test_pinocchio.py)."""

import xml.etree.ElementTree as ET

import numpy as np
from robots import random_robot

import kinedyn
from kinedyn.io.urdf import to_urdf
from kinedyn.transforms import dh_matrix, matrix_to_rpy, rotx, roty, rotz, rpy_to_matrix


def _pose(el):
    o = el.find("origin")
    xyz = np.array([float(v) for v in o.get("xyz").split()])
    rpy = np.array([float(v) for v in o.get("rpy").split()])
    T = np.eye(4)
    T[:3, :3] = rpy_to_matrix(rpy)
    T[:3, 3] = xyz
    return T


def test_rpy_round_trip_including_gimbal_lock(rng):
    mats = [rpy_to_matrix(rng.uniform(-np.pi, np.pi, 3)) for _ in range(200)]
    mats += [rotx(a) @ roty(b) @ rotz(c) for a in (0, np.pi / 2, -np.pi / 2, np.pi)
             for b in (np.pi / 2, -np.pi / 2, 0.3) for c in (0, np.pi / 2, 1.0)]
    for R in mats:
        np.testing.assert_allclose(rpy_to_matrix(matrix_to_rpy(R)), R, atol=1e-12)
    batch = np.array(mats)
    np.testing.assert_allclose(rpy_to_matrix(matrix_to_rpy(batch)), batch, atol=1e-12)


def test_report_arm_urdf_structure():
    root = ET.fromstring(to_urdf(kinedyn.rrr()))
    assert root.tag == "robot" and root.get("name") == "RRR arm of the report (waist, shoulder, elbow)"
    joints = {j.get("name"): j for j in root.findall("joint")}
    assert [j.get("type") for j in joints.values()] == ["fixed", "continuous", "continuous",
                                                         "continuous", "fixed"]
    links = {lk.get("name"): lk for lk in root.findall("link")}
    assert set(links) == {"world", "base_link", "link_1", "link_2", "link_3", "tool"}
    # chaining the joint origins at q = 0 stands the arm up: tool at (0, 0, L1 + L2 + L3)
    T = np.eye(4)
    for name in ("base_joint", "joint_1", "joint_2", "joint_3", "tool_joint"):
        T = T @ _pose(joints[name])
    np.testing.assert_allclose(T[:3, 3], [0, 0, 7], atol=1e-12)
    np.testing.assert_allclose(T, kinedyn.fk(kinedyn.rrr(), [0, 0, 0]), atol=1e-12)
    inert = links["link_2"].find("inertial")
    assert float(inert.find("mass").get("value")) == 0.05
    np.testing.assert_allclose(_pose(inert)[:3, 3], [1.5, 0, 0])
    assert float(inert.find("inertia").get("iyy")) == 0.05 * 9 / 12


def test_random_arm_joint_chain_matches_fk_and_keeps_every_field(rng):
    for conv in ("mdh", "dh"):
        base = random_robot(rng, n=5, convention=conv, prismatic=True, base=True)
        links = [lk.replace(limits=(-1.0 - i, 2.0 + i), viscous=0.1 * i, coulomb=0.05 * i,
                            motor_inertia=1e-4 if i == 2 else 0.0, gear_ratio=30.0 if i == 2 else 1.0)
                 for i, lk in enumerate(base.links)]
        robot = base.replace(links=links).with_payload(0.4, (0.01, 0.02, 0.03), np.diag([1e-3, 2e-3, 1.5e-3]))
        text = to_urdf(robot)
        root = ET.fromstring(text)
        joints = {j.get("name"): j for j in root.findall("joint")}
        q = rng.uniform(-1, 1, robot.dof)
        T = _pose(joints["base_joint"])
        for i, lk in enumerate(robot.links):
            j = joints[f"joint_{i + 1}"]
            assert j.get("type") == lk.joint
            lim = j.find("limit")
            assert (float(lim.get("lower")), float(lim.get("upper"))) == lk.limits
            dyn = j.find("dynamics")
            if i:
                assert float(dyn.get("damping")) == lk.viscous and float(dyn.get("friction")) == lk.coulomb
            else:
                assert dyn is None
            motion = dh_matrix(0, 0, q[i], 0) if lk.is_revolute else dh_matrix(0, 0, 0, q[i])
            T = T @ _pose(j) @ motion
        if conv == "dh":  # the tool hangs from the last link's own frame
            T = T @ _pose(joints[f"frame_{robot.dof}_joint"])
        T = T @ _pose(joints["tool_joint"])
        np.testing.assert_allclose(T, kinedyn.fk(robot, q), atol=1e-12)
        assert float(root.find("link[@name='tool']/inertial/mass").get("value")) == 0.4
        assert "mechanicalReduction>30.0<" in text and "rotor inertia 0.0001" in text
        if conv == "dh":  # every standard DH link frame is there as a named frame
            assert len(root.findall("link[@name='frame_3']")) == 1


def test_kinematic_only_arm_has_no_inertials_and_names_are_safe():
    robot = kinedyn.rrr(masses=None).replace(name="arm -- <test> & co")
    text = to_urdf(robot)
    root = ET.fromstring(text)  # still well-formed XML
    assert root.get("name") == "arm -- <test> & co"
    assert root.findall(".//inertial") == []
    assert "--" not in text.split("<!--", 1)[1].split("-->", 1)[0]
