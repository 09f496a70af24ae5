"""The redundant arm's "nearest solution" (kd.ik on the Panda) against an independent route.

The oracle is scipy's SLSQP: minimise |q - ref|^2 subject to fk(q) = target and the joint limits,
from many starts; the best constrained minimum it finds is the nearest solution a search can know.
"""

import numpy as np
import pytest
from scipy.optimize import minimize
from scipy.spatial.transform import Rotation

import kinedyn as kd
from kinedyn.cli import main


def _slsqp_nearest(robot, T, ref, starts):
    """Best |q - ref| over SLSQP runs from ``starts`` (k, n) with fk(q) = T (position, and the
    rotation vector of the rotation between the two) and the joint limits as bounds; inf where no
    run met the constraint."""
    lim = robot.joint_limits
    bounds = list(zip(lim[:, 0], lim[:, 1], strict=True))

    def constraint(q):
        F = kd.fk(robot, q)
        return np.concatenate([F[:3, 3] - T[:3, 3], Rotation.from_matrix(T[:3, :3].T @ F[:3, :3]).as_rotvec()])

    best = np.inf
    for x0 in starts:
        r = minimize(lambda q: np.sum((q - ref) ** 2), x0, jac=lambda q: 2 * (q - ref), method="SLSQP",
                     bounds=bounds, constraints=[{"type": "eq", "fun": constraint}],
                     options={"maxiter": 300, "ftol": 1e-12})
        if np.max(np.abs(constraint(r.x))) < 1e-8 and np.all((r.x >= lim[:, 0] - 1e-9) & (r.x <= lim[:, 1] + 1e-9)):
            best = min(best, float(np.linalg.norm(r.x - ref)))
    return best


def _rest(robot):
    lim = robot.joint_limits
    return np.clip(np.zeros(robot.dof), lim[:, 0], lim[:, 1])


def _starts(robot, k, seed):
    lim = robot.joint_limits
    return np.random.default_rng(seed).uniform(lim[:, 0], lim[:, 1], (k, robot.dof))


def test_the_panda_gripper_down_pose_gets_the_nearest_solution_to_the_rest_pose():
    """A gripper-down pose in front of the Panda: the answer nearest the rest pose is a ready-like
    configuration about 2.97 rad from it. Before the search scattered starts about the reference,
    it returned one 3.97 rad away (joint 1 at 1.19 rad, the arm swung round)."""
    robot = kd.panda()
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", [np.pi, 0, 0]).as_matrix()
    T[:3, 3] = [0.4, -0.2, 0.5]
    ref = _rest(robot)
    sol = kd.ik(robot, T)
    assert sol.valid[0]
    np.testing.assert_allclose(kd.fk(robot, sol.q[0]), T, atol=1e-9)
    got = float(np.linalg.norm(sol.q[0] - ref))
    oracle = _slsqp_nearest(robot, T, ref, np.concatenate([ref[None], _starts(robot, 16, 3)]))
    assert np.isfinite(oracle)
    assert got <= oracle + 1e-6, (got, oracle)
    assert got < 3.0


def test_the_panda_nearest_solution_is_the_constrained_minimum_on_most_random_poses():
    """Ten random reachable poses: kinedyn's answer is never farther than SLSQP's best by more than
    0.25 rad, and equals it (to 1e-4 rad) on at least 8 (the measured rate is 29 of 31)."""
    robot = kd.panda()
    lim = robot.joint_limits
    q = np.random.default_rng(11).uniform(lim[:, 0], lim[:, 1], (10, 7))
    T = kd.fk(robot, q)
    ref = _rest(robot)
    sol = kd.ik(robot, T)
    assert sol.valid.all()
    np.testing.assert_allclose(kd.fk(robot, sol.q[:, 0]), T, atol=1e-9)
    got = np.linalg.norm(sol.q[:, 0] - ref, axis=-1)
    oracle = np.array([_slsqp_nearest(robot, T[i], ref, np.concatenate([ref[None], q[i][None],
                                                                         _starts(robot, 6, i)]))
                       for i in range(len(q))])
    assert np.all(np.isfinite(oracle))
    assert np.all(got <= oracle + 0.25), np.c_[got, oracle]
    assert np.sum(got <= oracle + 1e-4) >= 8, np.c_[got, oracle]


@pytest.mark.parametrize("to", [(0.4, 0.2, 0.5), (0.5, 0.0, 0.5)])
def test_a_panda_position_next_to_a_joint_limit_stays_inside_it(to):
    """From (0.5, 0, 0.5) to (0.4, 0.2, 0.5): the solution nearest the first point's has q6 on its
    lower limit (-0.0175 rad). The pull towards the reference holds a joint at its limit and keeps
    the position with the others, so the answer is inside the limits (it used to end 2e-5 rad past
    q6's, and `kinedyn traj` said "no solution within the joint limits")."""
    robot = kd.panda()
    lim = robot.joint_limits
    a = kd.ik(robot, [0.5, 0.0, 0.5])
    assert a.valid[0]
    b = kd.ik(robot, to, q0=a.q[0])
    assert b.valid[0] and b.reaches[0] and b.within_limits[0]
    np.testing.assert_allclose(kd.fk(robot, b.q[0])[:3, 3], to, atol=1e-9)
    assert np.all((b.q[0] >= lim[:, 0]) & (b.q[0] <= lim[:, 1]))


def test_kinedyn_traj_moves_the_panda_to_a_point_beside_a_joint_limit(capsys, tmp_path):
    out = tmp_path / "t.csv"
    code = main(["traj", "--robot", "panda", "--from", "0.5", "0", "0.5", "--to", "0.4", "0.2", "0.5",
                 "--csv", str(out)])
    err = capsys.readouterr().err
    assert code == 0, err
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    lim = kd.panda().joint_limits
    q = data[:, 1:8]
    assert np.all((q >= lim[:, 0]) & (q <= lim[:, 1]))
    np.testing.assert_allclose(data[-1, -3:], [0.4, 0.2, 0.5], atol=1e-9)
