"""Joints that turn the other way (``direction = -1``): the DH joint variable is
``offset + direction * q``, and every algorithm works in the joints' own q, qd, tau.

Two independent routes hold it: (a) the same arm written with direction +1 only, re-parameterised so
that its geometry is the same (a flipped modified-DH frame is the original turned by Rx(pi): alpha of
the row and of the next row gain pi, d and the angle change sign, the inertial is turned), and
(b) Pinocchio, on models built here with joint axes along -z and on kinedyn's URDF export.
"""

import numpy as np
import pytest
from robots import random_robot

import kinedyn
from kinedyn import Inertial, Link
from kinedyn.dynamics import (
    coriolis_matrix,
    forward_dynamics,
    gravity_torque,
    kinetic_energy,
    mass_matrix,
    potential_energy,
    rnea,
)
from kinedyn.dynamics import reference as ref
from kinedyn.kinematics.differential import jacobian_dot
from kinedyn.transforms import rotx

RX = np.eye(4)
RX[:3, :3] = rotx(np.pi)


def with_directions(robot, directions):
    return robot.replace(links=[lk.replace(direction=int(s)) for lk, s in zip(robot.links, directions,
                                                                                strict=True)])


def plus_one_equivalent(robot):
    """A modified-DH arm with every direction +1 whose link frames are the original's turned by
    Rx(pi) where the original turns the other way (same q, same motion, same masses)."""
    assert robot.convention == "mdh"
    links, carry = [], False  # carry: the previous frame was turned by Rx(pi)
    for lk in robot.links:
        alpha = lk.alpha + (np.pi if carry else 0.0)
        if lk.direction > 0:
            links.append(lk.replace(alpha=alpha))
            carry = False
            continue
        R = rotx(np.pi)
        inertial = None if lk.inertial is None else Inertial(
            lk.inertial.mass, R @ lk.inertial.com, R @ lk.inertial.inertia @ R.T)
        if lk.is_revolute:  # Rz(phi - q) Tz(d) = Rx(pi) Rz(q - phi) Tz(-d) Rx(pi)
            new = lk.replace(alpha=alpha + np.pi, theta=0.0, offset=-(lk.theta + lk.offset), d=-lk.d,
                             direction=1, inertial=inertial)
        else:  # Rz(theta) Tz(x - q) = Rx(pi) Rz(-theta) Tz(q - x) Rx(pi)
            new = lk.replace(alpha=alpha + np.pi, theta=-lk.theta, offset=-lk.offset, d=-lk.d,
                             direction=1, inertial=inertial)
        links.append(new)
        carry = True
    tool = RX @ robot.T_tool if carry else robot.T_tool
    return robot.replace(links=links, tool=tool)


def mixed(rng, n, convention="mdh", **kw):
    robot = random_robot(rng, n=n, convention=convention, **kw)
    dirs = rng.choice([-1, 1], size=n)
    dirs[rng.integers(n)] = -1
    return with_directions(robot, dirs)


def test_the_definition_on_one_joint():
    """theta = offset + direction q: one revolute joint turned by q = 0.3 with direction -1 sits
    where direction +1 puts it at q = -0.3; a prismatic joint likewise along z."""
    for joint in ("revolute", "prismatic"):
        lk = Link(alpha=0.4, a=0.2, d=0.1, offset=0.7, joint=joint)
        plus = kinedyn.Robot([lk])
        minus = kinedyn.Robot([lk.replace(direction=-1)])
        np.testing.assert_array_equal(kinedyn.fk(minus, [0.3]), kinedyn.fk(plus, [-0.3]))
        np.testing.assert_allclose(kinedyn.fk(minus, [[0.3], [0.0]]), kinedyn.fk(plus, [[-0.3], [0.0]]),
                                   atol=1e-15)
        np.testing.assert_allclose(minus.dh_joint_values([0.3]), [0.7 - 0.3])
        np.testing.assert_allclose(minus.joint_values_from_dh([0.4]), [0.3])


@pytest.mark.parametrize("bad", [0, 2, -2, 0.5, "-1", True, None, float("nan")])
def test_direction_is_plus_or_minus_one(bad):
    with pytest.raises(kinedyn.errors.InputError, match=r"^shoulder: direction must be 1 or -1"):
        Link(name="shoulder", direction=bad)


def test_fk_of_every_frame_matches_the_plus_one_arm(rng):
    for k in range(8):
        robot = mixed(rng, int(rng.integers(1, 7)), prismatic=None, base=bool(k % 2))
        twin = plus_one_equivalent(robot)
        assert not twin.has_reversed_joints and robot.has_reversed_joints
        q = rng.uniform(-3, 3, size=(5, robot.dof))
        F, Ft = kinedyn.fk_frames(robot, q), kinedyn.fk_frames(twin, q)
        for i, lk in enumerate(robot.links, 1):
            want = Ft[:, i] @ RX if lk.direction < 0 else Ft[:, i]
            np.testing.assert_allclose(F[:, i], want, atol=1e-12)
        np.testing.assert_allclose(F[:, -1], Ft[:, -1], atol=1e-12)
        np.testing.assert_allclose(kinedyn.fk(robot, q), Ft[:, -1], atol=1e-12)
        np.testing.assert_allclose(kinedyn.fk(robot, q[0]), Ft[0, -1], atol=1e-12)  # one-state path
        np.testing.assert_allclose(kinedyn.jacobian(robot, q), kinedyn.jacobian(twin, q), atol=1e-12)


def _fd_jacobian(robot, q, h=1e-6):
    J = np.empty((6, robot.dof))
    T = kinedyn.fk(robot, q)
    for j in range(robot.dof):
        dq = np.zeros(robot.dof)
        dq[j] = h
        Tp, Tm = kinedyn.fk(robot, q + dq), kinedyn.fk(robot, q - dq)
        J[:3, j] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ T[:3, :3].T
        J[3:, j] = [W[2, 1], W[0, 2], W[1, 0]]
    return J


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_jacobian_and_its_rate_match_finite_differences(rng, convention):
    for _ in range(4):
        robot = mixed(rng, 5, convention, prismatic=None)
        q, qd = rng.uniform(-2, 2, size=(2, robot.dof))
        np.testing.assert_allclose(kinedyn.jacobian(robot, q), _fd_jacobian(robot, q), atol=1e-8)
        h = 1e-6
        Jd = (kinedyn.jacobian(robot, q + h * qd) - kinedyn.jacobian(robot, q - h * qd)) / (2 * h)
        np.testing.assert_allclose(jacobian_dot(robot, q, qd), Jd, atol=1e-7)


def test_dynamics_match_the_plus_one_arm(rng):
    for k in range(6):
        robot = mixed(rng, int(rng.integers(1, 7)), prismatic=None)
        if k % 2:
            robot = robot.replace(links=[lk.replace(motor_inertia=1e-4 * (i + 1), gear_ratio=30.0,
                                                    viscous=0.2, coulomb=0.1)
                                         for i, lk in enumerate(robot.links)])
        if k == 4:
            robot = robot.with_payload(1.1, (0.05, -0.02, 0.1), np.diag([0.01, 0.02, 0.015]))
        twin = plus_one_equivalent(robot)
        q, qd, qdd = rng.uniform(-2, 2, size=(3, 6, robot.dof))
        tau = rnea(robot, q, qd, qdd)
        np.testing.assert_allclose(tau, rnea(twin, q, qd, qdd), atol=1e-10)
        np.testing.assert_allclose(mass_matrix(robot, q), mass_matrix(twin, q), atol=1e-10)
        np.testing.assert_allclose(coriolis_matrix(robot, q, qd), coriolis_matrix(twin, q, qd), atol=1e-10)
        np.testing.assert_allclose(gravity_torque(robot, q), gravity_torque(twin, q), atol=1e-10)
        np.testing.assert_allclose(kinetic_energy(robot, q, qd), kinetic_energy(twin, q, qd), atol=1e-10)
        np.testing.assert_allclose(potential_energy(robot, q), potential_energy(twin, q), atol=1e-10)
        np.testing.assert_allclose(forward_dynamics(robot, q, qd, tau), qdd, atol=1e-8)
        for s in range(2):  # the plain reference recursion, one state at a time
            np.testing.assert_allclose(ref.rnea(robot, q[s], qd[s], qdd[s]), tau[s], atol=1e-10)
        wrench = rng.normal(size=6)
        np.testing.assert_allclose(rnea(robot, q, qd, qdd, f_tip=wrench),
                                   rnea(twin, q, qd, qdd, f_tip=wrench), atol=1e-10)


def _pin_compare(robot, model, rng, states=4):
    import pinocchio as pin
    from robots import pin_q

    data = model.createData()
    q, qd, qdd = rng.uniform(-2, 2, size=(3, states, robot.dof))
    tau, M = rnea(robot, q, qd, qdd), mass_matrix(robot, q)
    for k in range(states):
        pq = pin_q(model, q[k])
        np.testing.assert_allclose(tau[k], pin.rnea(model, data, pq, qd[k], qdd[k]), rtol=0,
                                   atol=1e-10 * (1 + np.abs(tau[k]).max()))
        Mp = pin.crba(model, data, pq)
        Mp = np.triu(Mp) + np.triu(Mp, 1).T
        np.testing.assert_allclose(M[k], Mp, rtol=0, atol=1e-10 * (1 + np.abs(Mp).max()))
        pin.forwardKinematics(model, data, pq)
        pin.updateFramePlacements(model, data)
        T = kinedyn.fk(robot, q[k])
        tool = data.oMf[model.getFrameId("tool")] if model.existFrame("tool") else None
        if tool is not None:
            np.testing.assert_allclose(tool.homogeneous, T, atol=1e-10)


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_dynamics_match_pinocchio_on_the_urdf_export(rng, convention):
    """Pinocchio's own URDF reader on kinedyn's export, where the joints turning the other way
    have axis 0 0 -1: FK of the tool, rnea and M at random q."""
    import pinocchio as pin

    from kinedyn.io.urdf import to_urdf

    for k in range(5):
        robot = mixed(rng, int(rng.integers(1, 7)), convention, prismatic=None if k % 2 else True,
                      base=bool(k % 2))
        if k % 2:
            robot = robot.replace(links=[lk.replace(limits=(-3.0, 3.0)) for lk in robot.links])
        text = to_urdf(robot)
        assert text.count('<axis xyz="0 0 -1"/>') == int(np.sum(robot.direction < 0))
        model = pin.buildModelFromXML(text)
        model.gravity.linear = np.array(robot.gravity)
        _pin_compare(robot, model, rng)


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_dynamics_match_pinocchio_built_from_the_table(rng, convention):
    """Pinocchio models placed by DH matrices computed in the test, each joint turning about (or
    sliding along) -z where its direction is -1."""
    import pinocchio as pin

    from kinedyn.transforms import dh_matrix

    def se3(T):
        return pin.SE3(np.array(T[:3, :3]), np.array(T[:3, 3]))

    for _ in range(4):
        robot = mixed(rng, int(rng.integers(2, 7)), convention, prismatic=None, base=True)
        model = pin.Model()
        model.gravity.linear = np.array(robot.gravity)
        parent, prev = 0, np.array(robot.T_world_base)
        mdh = convention == "mdh"
        for i, lk in enumerate(robot.links):
            rev = lk.is_revolute
            th0 = lk.theta + (lk.offset if rev else 0.0)
            d0 = lk.d + (0.0 if rev else lk.offset)
            if mdh:
                placement, body = prev @ dh_matrix(lk.alpha, lk.a, th0, d0, "mdh"), np.eye(4)
            else:
                placement = prev @ dh_matrix(0.0, 0.0, th0, d0, "dh")
                body = dh_matrix(lk.alpha, lk.a, 0.0, 0.0, "dh")
            axis = np.array([0.0, 0.0, float(lk.direction)])
            joint = pin.JointModelRevoluteUnaligned(axis) if rev else pin.JointModelPrismaticUnaligned(axis)
            jid = model.addJoint(parent, joint, se3(placement), f"j{i + 1}")
            I = lk.inertial
            model.appendBodyToJoint(jid, pin.Inertia(I.mass, np.array(I.com), np.array(I.inertia)), se3(body))
            parent, prev = jid, body
        model.addFrame(pin.Frame("tool", parent, 0, se3(prev @ robot.T_tool), pin.FrameType.OP_FRAME))
        _pin_compare(robot, model, rng)


# -- inverse kinematics: closed forms and the numeric solver, in the joints' own q ------------------
def _among(sol, q, pose):
    """Largest FK error of the valid solutions, and how far the nearest valid one is from q (wrapped)."""
    F = kinedyn.fk(sol._robot, sol.q)
    T = kinedyn.fk(sol._robot, q)
    err = (np.abs(F[..., :3, :] - T[:, None, :3, :]) if pose
           else np.abs(F[..., :3, 3] - T[:, None, :3, 3]))
    err = np.where(sol.valid[..., None, None] if pose else sol.valid[..., None], err, 0.0)
    d = np.abs((sol.q - q[:, None] + np.pi) % (2 * np.pi) - np.pi).max(-1)
    return float(err.max()), np.where(sol.valid, d, np.inf).min(-1)


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_closed_form_position_ik(rng, convention):
    from test_ik import family_arm

    for _ in range(4):
        robot = family_arm(rng, convention)
        robot = with_directions(robot, rng.choice([-1, 1], 3))
        q = rng.uniform(-np.pi, np.pi, (2000, 3))
        sol = kinedyn.ik(robot, kinedyn.fk(robot, q)[:, :3, 3], q0=q)
        assert sol.method == "analytic"
        err, dist = _among(sol, q, pose=False)
        assert err <= 1e-9 * robot.reach
        ok = ~(sol.boundary | sol.waist_axis)
        assert np.all(dist[ok] < 1e-7)
        assert np.all(sol.valid.sum(-1)[ok] == 4)


@pytest.mark.parametrize("family", ["spherical wrist", "three parallel axes"])
@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_closed_form_pose_ik(rng, family, convention):
    from test_ik_pose import FAMILIES, smallest_singular_value

    for _ in range(3):
        robot = with_directions(FAMILIES[family](rng, convention), rng.choice([-1, 1], 6))
        assert robot.ik_geometry.pose is not None and robot.ik_geometry.pose.family == family
        q = rng.uniform(-np.pi, np.pi, (2000, 6))
        sol = kinedyn.ik(robot, kinedyn.fk(robot, q))
        assert sol.method == "analytic"
        err, dist = _among(sol, q, pose=True)
        assert err <= 1e-9 * (robot.reach + 2)
        miss = dist > 1e-7
        assert np.all(smallest_singular_value(robot, q[miss]) < 1e-5)
        one = kinedyn.ik(robot, kinedyn.fk(robot, q[0]))  # the one-pose path
        np.testing.assert_allclose(one.q[one.valid], sol.q[0][sol.valid[0]], atol=1e-9)


def test_pose_ik_of_a_reversed_arm_is_the_plus_one_arms(rng):
    """Same geometry, same q: the arm with reversed joints and its +1 twin (whose frames are turned,
    so its branch labels may name other slots) give the same set of solutions."""
    from test_ik_pose import opw_arm

    robot = with_directions(opw_arm(rng, "mdh"), [1, -1, -1, 1, -1, 1])
    twin = plus_one_equivalent(robot)
    T = kinedyn.fk(robot, rng.uniform(-3, 3, (50, 6)))
    a, b = kinedyn.ik(robot, T), kinedyn.ik(twin, T)
    for k in range(len(T)):
        qa, qb = a.q[k][a.valid[k]], b.q[k][b.valid[k]]
        assert len(qa) == len(qb) > 0
        gap = np.abs((qa[:, None] - qb[None] + np.pi) % (2 * np.pi) - np.pi).max(-1)
        assert gap.min(1).max() < 1e-9 and gap.min(0).max() < 1e-9


def test_numeric_ik(rng):
    robot = mixed(rng, 6, "mdh", prismatic=False, inertia=False)
    assert robot.ik_geometry.pose is None
    q = rng.uniform(-2, 2, (3, 6))
    sol = kinedyn.ik(robot, kinedyn.fk(robot, q), method="numeric", q0=q)
    assert sol.method == "numeric"
    err, dist = _among(sol, q, pose=True)
    assert err <= 1e-9
    assert np.all(dist < 1e-6)
    robot = mixed(rng, 4, "dh", prismatic=True, inertia=False)
    q = rng.uniform(-1, 1, (3, 4))
    p = kinedyn.fk(robot, q)[:, :3, 3]
    sol = kinedyn.ik(robot, p, q0=q)
    err, _ = _among(sol, q, pose=False)
    assert sol.method == "numeric" and err <= 1e-9


# -- the symbolic equations of motion and the code generated from them --------------------------------
@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_symbolic_equations_and_generated_numpy_equal_the_numeric_dynamics(rng, convention):
    from test_symbolic_dynamics import _agree

    from kinedyn.symbolic import lagrange

    robot = mixed(rng, 3, convention, prismatic=True, base=True)
    robot = robot.replace(links=[lk.replace(viscous=0.2, motor_inertia=1e-3, gear_ratio=10.0)
                                 for lk in robot.links])
    sd = lagrange(robot, simplify=False)
    _agree(robot, sd, rng)
    f = sd.to_numpy()
    q, qd, qdd = rng.uniform(-2, 2, (3, 4, 3))
    np.testing.assert_allclose(f["tau"](q, qd, qdd), rnea(robot, q, qd, qdd), atol=1e-12)
    np.testing.assert_allclose(f["M"](q), mass_matrix(robot, q), atol=1e-12)


def test_symbolic_fk_readable_equations_and_c_code(rng, tmp_path):
    import shutil
    import subprocess

    from test_symbolic_dynamics import HARNESS, _agree

    from kinedyn.symbolic import lagrange, symbolic_fk

    robot = with_directions(kinedyn.rrr(), [1, -1, 1])
    T, q = symbolic_fk(robot)
    qv = rng.uniform(-2, 2, 3)
    num = np.array(T.subs(dict(zip(q, qv, strict=True))).evalf(), dtype=float)
    np.testing.assert_allclose(num, kinedyn.fk(robot, qv), atol=1e-12)
    sd = lagrange(robot, "default")  # symbols L1.., m1.., g and the readable forms
    _agree(robot, sd, rng, states=3)
    cc = shutil.which("cc")
    assert cc is not None, "no C compiler (cc)"
    (tmp_path / "eom.h").write_text(sd.to_c())
    par = "{" + ", ".join(repr(v) for v in sd.parameters.values.values()) + "}"
    main = HARNESS.replace("PAR", ", par").replace("int main(void) {",
                                                   "int main(void) {\n    const double par[] = " + par + ";")
    (tmp_path / "main.c").write_text("#define N 3\n" + main)
    subprocess.run([cc, "-std=c99", "-Wall", "-Werror", "-O2", "main.c", "-o", "main", "-lm"], cwd=tmp_path,
                   check=True, capture_output=True, text=True)
    states = rng.uniform(-2, 2, (10, 3, 3))
    text = "\n".join(" ".join(f"{x:.17g}" for x in s.ravel()) for s in states)
    out = subprocess.run([str(tmp_path / "main")], input=text, capture_output=True, text=True,
                         check=True).stdout
    got = np.array([[float(x) for x in line.split()] for line in out.strip().splitlines()])
    q, qd, qdd = states[..., 0], states[..., 1], states[..., 2]
    np.testing.assert_allclose(got[:, :3], rnea(robot, q, qd, qdd), atol=1e-12)
    np.testing.assert_allclose(got[:, 3:].reshape(-1, 3, 3), mass_matrix(robot, q), atol=1e-12)


# -- the robot file, the URDF export and import ---------------------------------------------------------
def test_toml_round_trip_keeps_direction_and_rated_limits(rng, tmp_path):
    from kinedyn.io.config import load_robot
    from kinedyn.io.robot_write import robot_to_toml, save_robot

    robot = mixed(rng, 4, "dh", prismatic=True)
    robot = robot.replace(links=[lk.replace(velocity_limit=1.5 + i, effort_limit=None if i == 2 else 40.0 * (i + 1))
                                 for i, lk in enumerate(robot.links)])
    text = robot_to_toml(robot)
    assert text.count("direction = -1") == int(np.sum(robot.direction < 0))
    assert "direction = 1" not in text  # the default is not written
    back = load_robot(save_robot(robot, tmp_path / "arm.toml"))
    assert back == robot
    np.testing.assert_array_equal(back.direction, robot.direction)
    assert [lk.effort_limit for lk in back.links] == [40.0, 80.0, None, 160.0]


def test_toml_angle_unit_deg_takes_velocity_limits_in_deg_per_s():
    from kinedyn.io.config import robot_from_toml

    text = ('angle_unit = "deg"\n[[link]]\nalpha = 0\na = 0\nd = 1\ndirection = -1\nvelocity_limit = 180\n'
            'effort_limit = 12\n[[link]]\nalpha = 90\na = 0\nd = 0\njoint = "prismatic"\nvelocity_limit = 0.5\n')
    robot = robot_from_toml(text)
    assert robot.links[0].velocity_limit == pytest.approx(np.pi) and robot.links[0].effort_limit == 12.0
    assert robot.links[1].velocity_limit == 0.5 and list(robot.direction) == [-1.0, 1.0]


@pytest.mark.parametrize("line, words", [
    ("direction = 0", "link 1: direction must be 1 or -1"),
    ("direction = 2", "link 1: direction must be 1 or -1"),
    ('direction = "-1"', "link 1: direction must be 1 or -1"),
    ("direction = true", "link 1: direction must be 1 or -1"),
    ("direction = -0.5", "link 1: direction must be 1 or -1"),
    ("velocity_limit = 0", "link 1: velocity_limit must be > 0"),
    ("effort_limit = -3", "link 1: effort_limit must be > 0"),
    ('effort_limit = "big"', "link 1: effort_limit must be a number"),
])
def test_toml_errors_name_the_link_and_key(line, words):
    from kinedyn.io.config import ConfigError, robot_from_toml

    with pytest.raises(ConfigError, match="^arm.toml: " + words):
        robot_from_toml(f"[[link]]\nalpha = 0\na = 0\nd = 1\n{line}\n", source="arm.toml")


def test_link_refuses_rated_limits_that_are_not_positive():
    with pytest.raises(kinedyn.errors.InputError, match="^elbow: velocity_limit .* must be > 0, got 0"):
        Link(name="elbow", velocity_limit=0.0)
    with pytest.raises(kinedyn.errors.InputError, match="^elbow: effort_limit must be finite"):
        Link(name="elbow", effort_limit=float("inf"))


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_urdf_round_trip_keeps_direction_limits_and_dynamics(rng, convention):
    from kinedyn.io.urdf import to_urdf
    from kinedyn.io.urdf_read import robot_from_urdf

    for k in range(4):
        robot = mixed(rng, int(rng.integers(2, 7)), convention, prismatic=None, base=bool(k % 2))
        robot = robot.replace(links=[lk.replace(limits=(-2.5, 2.5), velocity_limit=2.0 + i,
                                                effort_limit=None if i == 1 else 30.0 + i)
                                     for i, lk in enumerate(robot.links)])
        arm = robot_from_urdf(to_urdf(robot))
        back = arm.robot
        np.testing.assert_array_equal(back.direction, robot.direction)
        assert [lk.velocity_limit for lk in back.links] == [lk.velocity_limit for lk in robot.links]
        assert [lk.effort_limit for lk in back.links] == [lk.effort_limit for lk in robot.links]
        assert [lk.limits for lk in back.links] == [lk.limits for lk in robot.links]
        q, qd, qdd = rng.uniform(-2, 2, (3, 5, robot.dof))
        np.testing.assert_allclose(kinedyn.fk(back, q), kinedyn.fk(robot, q), atol=1e-12)
        np.testing.assert_allclose(rnea(back, q, qd, qdd), rnea(robot, q, qd, qdd), atol=1e-10)
        # every URDF link where kinedyn's frames put it
        F = kinedyn.fk_frames(robot, q)
        poses = arm.link_poses(q)
        for i in range(1, robot.dof + 1):
            name = f"frame_{i}" if convention == "dh" else arm.robot.links[i - 1].name
            np.testing.assert_allclose(poses[name], F[:, i], atol=1e-12)


def test_urdf_axis_sign_rule():
    """The DH z axis is the file's axis turned to its mostly positive side; direction -1 where the
    file's axis is the other way (its largest component negative)."""
    from kinedyn.io.urdf_read import robot_from_urdf

    def one(axis):
        doc = (f'<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="continuous">'
               f'<parent link="a"/><child link="b"/><axis xyz="{axis}"/></joint></robot>')
        robot = robot_from_urdf(doc).robot
        return robot.links[0].direction, robot

    for axis, want in (("0 0 1", 1), ("0 0 -1", -1), ("-1 0 0", -1), ("0 1 0", 1), ("0.6 -0.8 0", -1),
                       ("-0.6 0.8 0", 1), ("0.7071067811865476 -0.7071067811865476 0", 1)):
        direction, robot = one(axis)
        assert direction == want, axis
        v = np.array([float(x) for x in axis.split()])
        v /= np.linalg.norm(v)
        np.testing.assert_allclose(kinedyn.fk(robot, [0.4])[:3, :3], _rot(v, 0.4), atol=1e-12)


def _rot(u, t):
    K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    return np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * K @ K


def test_a_3_gb_urdf_or_robot_file_is_refused_before_it_is_read(tmp_path):
    import resource
    import time

    from kinedyn.io.config import ConfigError, load_robot

    for name in ("huge.urdf", "huge.toml"):
        path = tmp_path / name
        with open(path, "wb") as fh:  # sparse: no disk used
            fh.truncate(3 * 1024**3)
        before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        start = time.perf_counter()
        with pytest.raises(ConfigError, match=rf"^{path}: larger than 16 MB; "):
            load_robot(path)
        assert time.perf_counter() - start < 1.0
        assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 50_000  # kB: nothing read


def test_cli_refuses_a_huge_urdf_in_one_line(tmp_path):
    import subprocess
    import sys

    path = tmp_path / "huge.urdf"
    with open(path, "wb") as fh:
        fh.truncate(3 * 1024**3)
    res = subprocess.run([sys.executable, "-m", "kinedyn", "robot", str(path)], capture_output=True, text=True,
                         timeout=60)
    assert res.returncode == 2 and res.stdout == ""
    assert res.stderr.count("\n") == 1 and "larger than 16 MB" in res.stderr and "Traceback" not in res.stderr


def test_check_derivation_in_dh_angles_is_refused_for_reversed_joints(tmp_path):
    from kinedyn.symbolic.check import DerivationFileError, check_derivation

    (tmp_path / "arm.toml").write_text(
        '[[link]]\nalpha = 0\na = 0\nd = 0\ndirection = -1\nmass = 1\ncom = [0.5, 0, 0]\ninertia = "rod"\n')
    path = tmp_path / "d.toml"
    path.write_text('robot = "arm.toml"\nangles = "dh"\n[G]\n"1" = "0"\n')
    with pytest.raises(DerivationFileError, match=r'angles = "dh" .* link 1 turn the other way'):
        check_derivation(path)
    path.write_text('robot = "arm.toml"\nangles = "joint"\n[M]\n"1,1" = "1/3"\n')
    res = check_derivation(path)
    assert res.ok and len(res.entries) == 1


def test_kinedyn_robot_shows_directions_and_rated_limits(tmp_path, capsys):
    import json

    from kinedyn.cli import main

    (tmp_path / "arm.toml").write_text(
        '[[link]]\nalpha = 0\na = 0\nd = 1\nvelocity_limit = 2.5\neffort_limit = 50\n'
        '[[link]]\nalpha = 1.5707963267948966\na = 0\nd = 0\ndirection = -1\noffset = 0.3\n'
        '[[link]]\nalpha = 0\na = 1\nd = 0\njoint = "prismatic"\ndirection = -1\n')
    assert main(["robot", str(tmp_path / "arm.toml")]) == 0
    out = capsys.readouterr().out
    assert "-q2 + 0.3" in out and "-q3" in out
    assert "joint 2 turns the other way (direction = -1): positive q turns about -z of the DH frame" in out
    assert "joint 3 moves the other way (direction = -1): positive q moves along -z of the DH frame" in out
    assert "1: 2.5 rad/s, 50 N m" in out
    assert main(["robot", str(tmp_path / "arm.toml"), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert [row["direction"] for row in info["links"]] == [1, -1, -1]
    assert info["links"][0]["velocity_limit"] == 2.5 and info["links"][1]["effort_limit"] is None


@pytest.mark.parametrize("kind", ["position", "spherical wrist", "three parallel axes"])
def test_closed_forms_solve_the_plus_one_arm_and_map_back_so_labels_name_the_same_shapes(rng, kind):
    """Reversing joints changes how q is counted, not the arm: slot by slot (same branch label, same
    arm shape) the answers are q = direction * q_plus of the same DH table with every direction +1,
    for the batched and the one-target paths, q0 (the free joints' values) mapped likewise."""
    from test_ik import family_arm
    from test_ik_pose import FAMILIES

    n = 3 if kind == "position" else 6
    plus = family_arm(rng, "mdh") if kind == "position" else FAMILIES[kind](rng, "dh")
    dirs = rng.choice([-1, 1], n)
    dirs[0] = -1
    robot = with_directions(plus, dirs)
    q = rng.uniform(-3, 3, (40, n))
    T = kinedyn.fk(robot, q)
    target = T[:, :3, 3] if kind == "position" else T
    a, b = kinedyn.ik(robot, target), kinedyn.ik(plus, target)
    assert a.branches == b.branches and a.method == b.method == "analytic"
    np.testing.assert_array_equal(a.valid, b.valid)
    want = dirs * b.q
    want = np.where(want == -np.pi, np.pi, want)
    np.testing.assert_allclose(a.q[a.valid], want[b.valid], atol=1e-12)
    one_a, one_b = kinedyn.ik(robot, target[0]), kinedyn.ik(plus, target[0])
    np.testing.assert_allclose(one_a.q[one_a.valid], (dirs * one_b.q)[one_b.valid], atol=1e-12)
    q0 = rng.uniform(-1, 1, (40, n))
    a0, b0 = kinedyn.ik(robot, target, q0=q0), kinedyn.ik(plus, target, q0=dirs * q0)
    np.testing.assert_allclose(a0.q[a0.valid], (dirs * b0.q)[b0.valid], atol=1e-12)


def test_workspace_shells_read_joint_3_limits_in_the_joints_own_q():
    """The stretched/folded shells exist when joint 3's limits allow them: with joint 3 reversed,
    limits [lo, hi] allow the DH angles of the +1 arm's [-hi, -lo]."""
    from kinedyn.viz.workspace import wse_shells

    for lo, hi in ((0.2, 2.5), (-2.5, -0.2), (-0.5, 0.5)):
        base = kinedyn.rrr()
        rev = base.replace(links=[*base.links[:2], base.links[2].replace(direction=-1, limits=(lo, hi))])
        plus = base.replace(links=[*base.links[:2], base.links[2].replace(limits=(-hi, -lo))])
        assert wse_shells(rev) == wse_shells(plus)
    # a tool point off the arm's line: stretched at the DH angle theta3 = atan2(-1, 3) = -0.32, i.e. q3 = +0.32
    arm = base.replace(tool=kinedyn.Frame.from_xyz_rpy((3.0, 1.0, 0.0)))
    rev = arm.replace(links=[*arm.links[:2], arm.links[2].replace(direction=-1, limits=(0.1, 0.6))])
    assert wse_shells(rev)["outer"] == pytest.approx(np.sqrt(9 + 10 + 2 * 3 * np.sqrt(10)))
    assert wse_shells(rev.replace(links=[*rev.links[:2], rev.links[2].replace(direction=1)]))["outer"] is None


def test_kinedyn_size_holds_the_cycle_against_the_robot_files_rated_limits(tmp_path, capsys):
    import json

    from kinedyn.cli import main
    from kinedyn.io.study_template import study_template

    text = study_template().replace("offset = 1.5707963267948966\n",
                                         "offset = 1.5707963267948966\neffort_limit = 2.0\nvelocity_limit = 3.0\n", 1)
    path = tmp_path / "study.toml"
    path.write_text(text)
    assert main(["size", str(path)]) == 0
    out = capsys.readouterr().out
    assert "rated joint limits (velocity_limit, effort_limit)" in out
    assert "joint 2 exceeds the robot's rated limits on this cycle" in out
    assert main(["size", str(path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    req, rated = data["requirements"], data["rated_limits"]
    assert rated[0] == {"joint": 1, "effort_limit": None, "torque_use": None, "velocity_limit": None,
                        "speed_use": None}
    assert rated[1]["torque_use"] == pytest.approx(req["peak_torque"][1] / 2.0, rel=1e-12)
    assert rated[1]["speed_use"] == pytest.approx(req["peak_speed"][1] / 3.0, rel=1e-12)
    assert rated[1]["torque_use"] > 1 > rated[1]["speed_use"]
