"""Forward kinematics and the Jacobian, checked against closed forms, hand-worked poses, finite
differences and Pinocchio (built from the same DH tables)."""

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from robots import random_robot

import kinedyn as kd
from kinedyn.transforms import dh_matrix, xyz_rpy_to_matrix

angles = st.floats(-np.pi, np.pi, allow_nan=False)


def report_hand(q, L=(1.0, 3.0, 3.0)):
    """The report's corrected hand position (DESIGN.md section 5), written out by hand."""
    L1, L2, L3 = L
    q1, q2, q3 = np.moveaxis(np.asarray(q), -1, 0)
    reach = L2 * np.sin(q2) + L3 * np.sin(q2 + q3)
    return np.stack([-np.cos(q1) * reach, -np.sin(q1) * reach, L1 + L2 * np.cos(q2) + L3 * np.cos(q2 + q3)], -1)


def chain_product(robot, q):
    """FK as the plain product of 4x4 DH matrices: an independent, slow route."""
    T = robot.T_world_base.copy()
    for link, qi in zip(robot.links, q, strict=True):
        theta = link.theta + (qi + link.offset if link.is_revolute else 0.0)
        d = link.d + (0.0 if link.is_revolute else qi + link.offset)
        T = T @ dh_matrix(link.alpha, link.a, theta, d, robot.convention)
    return T @ robot.T_tool


@settings(max_examples=200, deadline=None)
@given(st.tuples(angles, angles, angles))
def test_report_arm_matches_closed_form(q):
    robot = kd.rrr()
    np.testing.assert_allclose(kd.fk(robot, q)[:3, 3], report_hand(q), atol=1e-12)


def test_report_arm_hand_worked_poses():
    robot = kd.rrr()
    # q = 0: the arm stands straight up, hand at L1 + L2 + L3 (the report's MATLAB code gives a
    # sideways shoulder here: DESIGN.md errata 1).
    np.testing.assert_allclose(kd.fk(robot, [0, 0, 0])[:3, 3], [0, 0, 7], atol=1e-12)
    # Shoulder -90 deg: upper arm and forearm lie along +x (x = -c1 (L2 s2 + L3 s23) = 6).
    np.testing.assert_allclose(kd.fk(robot, [0, -np.pi / 2, 0])[:3, 3], [6, 0, 1], atol=1e-12)
    # ... and the elbow folds the forearm straight up again: hand over the elbow.
    np.testing.assert_allclose(kd.fk(robot, [0, -np.pi / 2, np.pi / 2])[:3, 3], [3, 0, 4], atol=1e-12)
    # Waist +90 deg turns that reach onto +y.
    np.testing.assert_allclose(kd.fk(robot, [np.pi / 2, -np.pi / 2, 0])[:3, 3], [0, 6, 1], atol=1e-12)
    # Other lengths, e.g. the report's L = (1, 1.5, 1.5): hand at (0, 0, 4) at q = 0.
    np.testing.assert_allclose(kd.fk(kd.rrr(1, 1.5, 1.5), [0, 0, 0])[:3, 3], [0, 0, 4], atol=1e-12)


def test_report_arm_orientation_at_zero():
    # T04 at q = 0 from the DH table by hand: Rx(pi/2) Rz(pi/2) maps x4 -> +z, y4 -> -x, z4 -> -y.
    T = kd.fk(kd.rrr(), [0, 0, 0])
    np.testing.assert_allclose(T[:3, :3], [[0, -1, 0], [0, 0, -1], [1, 0, 0]], atol=1e-12)
    np.testing.assert_allclose(T[3], [0, 0, 0, 1])


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_random_arms_match_matrix_product(rng, convention):
    for n in (1, 3, 6, 7):
        robot = random_robot(rng, n, convention, base=True)
        for q in rng.uniform(-np.pi, np.pi, (20, n)):
            np.testing.assert_allclose(kd.fk(robot, q), chain_product(robot, q), atol=1e-12)


def test_batch_equals_loop_and_shapes(rng):
    robot = random_robot(rng, 4, "mdh", base=True)
    q = rng.uniform(-3, 3, (5, 7, 4))
    T = kd.fk(robot, q)
    F = kd.fk_frames(robot, q)
    assert T.shape == (5, 7, 4, 4) and F.shape == (5, 7, 6, 4, 4)
    for idx in np.ndindex(5, 7):
        np.testing.assert_allclose(T[idx], kd.fk(robot, q[idx]), atol=1e-14)
        np.testing.assert_allclose(F[idx], kd.fk_frames(robot, q[idx]), atol=1e-14)
    np.testing.assert_allclose(F[..., -1, :, :], T, atol=1e-14)
    np.testing.assert_allclose(F[..., 0, :, :], np.broadcast_to(robot.T_world_base, (5, 7, 4, 4)))
    # More than one internal chunk, and both sides of a chunk boundary.
    from kinedyn._batch import CHUNK as _CHUNK

    big = rng.uniform(-3, 3, (2 * _CHUNK + 7, 4))
    T_big, J_big = kd.fk(robot, big), kd.jacobian(robot, big)
    for k in (0, _CHUNK - 1, _CHUNK, 2 * _CHUNK + 6):
        np.testing.assert_allclose(T_big[k], kd.fk(robot, big[k]), atol=1e-14)
        np.testing.assert_allclose(J_big[k], kd.jacobian(robot, big[k]), atol=1e-14)
    np.testing.assert_allclose(kd.kinematics.tool_position(robot, big), kd.fk(robot, big)[:, :3, 3],
                               atol=1e-14)


def test_fk_frames_are_the_joint_frames():
    robot = kd.rrr()
    q = np.array([0.3, -0.7, 1.1])
    F = kd.fk_frames(robot, q)
    # MDH: frame i = T01 ... T(i-1)i.
    T = np.eye(4)
    for i, link in enumerate(robot.links):
        T = T @ dh_matrix(link.alpha, link.a, q[i] + link.offset, link.d)
        np.testing.assert_allclose(F[i + 1], T, atol=1e-14)
    np.testing.assert_allclose(F[2][:3, 3], [0, 0, 1], atol=1e-14)  # shoulder on the pedestal


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_jacobian_equals_finite_differences(rng, convention):
    h = 1e-6
    for n in (2, 3, 6):
        robot = random_robot(rng, n, convention, base=True)
        for q in rng.uniform(-np.pi, np.pi, (10, n)):
            J = kd.jacobian(robot, q)
            for j in range(n):
                e = np.zeros(n)
                e[j] = h
                Tp, Tm = kd.fk(robot, q + e), kd.fk(robot, q - e)
                v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
                dR = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h)
                W = dR @ kd.fk(robot, q)[:3, :3].T  # skew(w)
                w = np.array([W[2, 1], W[0, 2], W[1, 0]])
                np.testing.assert_allclose(J[:3, j], v, atol=1e-8)
                np.testing.assert_allclose(J[3:, j], w, atol=1e-8)


def test_manipulability_and_singularity_measure():
    robot = kd.rrr()
    # Translational Jacobian determinant of this arm: |det Jv| = L2 L3 |s3| |L2 s2 + L3 s23|.
    q = np.array([0.4, -0.9, 1.3])
    expected = 3 * 3 * abs(np.sin(q[2])) * abs(3 * np.sin(q[1]) + 3 * np.sin(q[1] + q[2]))
    assert kd.manipulability(robot, q) == pytest.approx(expected, rel=1e-12)
    assert abs(np.linalg.det(kd.jacobian(robot, q)[:3])) == pytest.approx(expected, rel=1e-12)
    # Stretched (q3 = 0) and hand on the waist axis (q = 0) are singular.
    assert kd.singularity_measure(robot, [0.4, -0.9, 0.0]) == pytest.approx(0, abs=1e-12)
    assert kd.singularity_measure(robot, [0.0, 0.0, 0.0]) == pytest.approx(0, abs=1e-12)
    assert np.isinf(kd.singularity_measure(robot, [0.4, -0.9, 0.0], measure="condition")) or \
        kd.singularity_measure(robot, [0.4, -0.9, 0.0], measure="condition") > 1e12
    assert kd.singularity_measure(robot, q) > 0.5
    sv = kd.kinematics.singular_values(robot, q, which="full")
    assert sv.shape == (3,) and np.all(np.diff(sv) <= 0)
    batch = kd.manipulability(robot, np.tile(q, (4, 2, 1)))
    assert batch.shape == (4, 2)


def test_bad_inputs_say_what_was_expected():
    robot = kd.rrr()
    with pytest.raises(ValueError, match=r"q must have shape \(\.\.\., 3\).*got shape \(2,\)"):
        kd.fk(robot, [0.1, 0.2])
    with pytest.raises(ValueError, match="finite"):
        kd.fk(robot, [0.1, np.nan, 0.2])
    with pytest.raises(ValueError, match="q must"):
        kd.jacobian(robot, "abc")
    with pytest.raises(ValueError, match="which must be"):
        kd.manipulability(robot, [0, 0, 0], which="sideways")


# --- Pinocchio as an oracle ---------------------------------------------------------------------


def se3(T):
    return pin.SE3(np.array(T[:3, :3]), np.array(T[:3, 3]))


def pinocchio_from_dh(robot):
    """A Pinocchio model built directly from the DH table (not through any kinedyn export).

    MDH row: the joint frame sits at Rx(alpha) Tx(a) Rz(theta0) Tz(d) from the previous one and the
    joint turns (or slides) about its z; standard DH: the joint acts first, about the previous z, and
    the row's fixed part Rz(theta0) Tz(d) Tx(a) Rx(alpha) places the next joint.
    """
    model = pin.Model()
    parent, pending = 0, robot.T_world_base
    for i, link in enumerate(robot.links):
        theta0 = link.theta + (link.offset if link.is_revolute else 0.0)
        d0 = link.d + (0.0 if link.is_revolute else link.offset)
        row = dh_matrix(link.alpha, link.a, theta0, d0, robot.convention)
        joint = pin.JointModelRZ() if link.is_revolute else pin.JointModelPZ()
        if robot.convention == "mdh":
            parent = model.addJoint(parent, joint, se3(pending @ row), f"j{i + 1}")
            pending = np.eye(4)
        else:
            parent = model.addJoint(parent, joint, se3(pending), f"j{i + 1}")
            pending = row
    model.addFrame(pin.Frame("tool", parent, 0, se3(pending @ robot.T_tool), pin.FrameType.OP_FRAME))
    return model


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_fk_and_jacobian_agree_with_pinocchio(rng, convention):
    for n in (3, 6):
        robot = random_robot(rng, n, convention, base=True)
        model = pinocchio_from_dh(robot)
        data = model.createData()
        tool = model.getFrameId("tool")
        qs = rng.uniform(-np.pi, np.pi, (25, n))
        ours = kd.fk(robot, qs)
        J = kd.jacobian(robot, qs)
        for q, T, Jq in zip(qs, ours, J, strict=True):
            pin.framesForwardKinematics(model, data, q)
            np.testing.assert_allclose(T, data.oMf[tool].homogeneous, atol=1e-12)
            Jp = pin.computeFrameJacobian(model, data, q, tool, pin.LOCAL_WORLD_ALIGNED)
            np.testing.assert_allclose(Jq, Jp, atol=1e-12)


def test_report_arm_agrees_with_pinocchio(rng):
    robot = kd.rrr()
    model = pinocchio_from_dh(robot)
    data = model.createData()
    tool = model.getFrameId("tool")
    for q in rng.uniform(-np.pi, np.pi, (50, 3)):
        pin.framesForwardKinematics(model, data, q)
        np.testing.assert_allclose(kd.fk(robot, q), data.oMf[tool].homogeneous, atol=1e-12)


def test_puma560_standard_dh_against_hand_pose():
    # At q = 0 the standard-DH PUMA (with pedestal) has its wrist at x = a2, y = d3 (shoulder offset),
    # z = d1 + d4: the forearm points straight up (Corke's qz pose).
    robot = kd.puma560()
    T = kd.fk(robot, np.zeros(6))
    np.testing.assert_allclose(T[:3, 3], [0.4521, -0.15005, 0.4318 + 26.45 * 0.0254], atol=1e-12)


def test_tool_and_base_frames_apply(rng):
    robot = kd.rrr()
    base = xyz_rpy_to_matrix([1, 2, 3], [0.1, 0.2, 0.3])
    moved = robot.replace(base=kd.Frame.from_xyz_rpy([1, 2, 3], [0.1, 0.2, 0.3]))
    q = rng.uniform(-3, 3, (10, 3))
    np.testing.assert_allclose(kd.fk(moved, q), base @ kd.fk(robot, q), atol=1e-12)


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_one_configuration_fast_path_equals_the_batched_walk(rng, convention):
    """fk of a single q takes a float fast path (_pose_single); it is the same chain as the batched
    walk (_chain) to rounding, on random arms with prismatic joints, base and tool."""
    from kinedyn.kinematics.forward import _pose_single

    for n in (1, 3, 6):
        for prism in (False, True, None):
            robot = random_robot(rng, n, convention, prismatic=prism, base=True)
            q = rng.uniform(-3, 3, (4, n))
            batched = kd.fk(robot, q)  # a 2-d q goes through the array walk
            for k in range(4):
                np.testing.assert_allclose(_pose_single(robot, q[k].tolist()), batched[k], rtol=0,
                                           atol=1e-14)
