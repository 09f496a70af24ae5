"""The Levenberg-Marquardt step on component-major normal equations (damped_step_columns) against the
M-major reference (damped_step on H + lambda I), and the chain walk's joint angles."""

import math

import numpy as np
import pytest
from robots import random_robot

from kinedyn.kinematics.forward import _joint_cos_sin
from kinedyn.kinematics.inverse_lm import COLUMNS_MIN, damped_step, damped_step_columns


def _normal_equations(rng, M, n=6):
    """H = J^T J (M, n, n) and g = J^T e (M, n) of random J (M, n, n) and e (M, n)."""
    J = rng.normal(size=(M, n, n))
    e = rng.normal(size=(M, n))
    return np.swapaxes(J, -1, -2) @ J, np.einsum("mji,mj->mi", J, e)


@pytest.mark.parametrize("M", [1, 9, COLUMNS_MIN - 1, COLUMNS_MIN, 2 * COLUMNS_MIN + 3])
def test_the_component_major_step_with_its_damping_is_the_step_of_the_damped_matrix(M):
    """To the bit, below and from COLUMNS_MIN (np.linalg.solve, then the Cholesky), and H is left as it was."""
    rng = np.random.default_rng(M)
    H, g = _normal_equations(rng, M)
    lam = 10 ** rng.uniform(-15, 2, M)
    Hc, gc = np.ascontiguousarray(H.transpose(1, 2, 0)), np.ascontiguousarray(g.T)
    before = Hc.copy()
    x = damped_step_columns(Hc, gc, lam)
    np.testing.assert_array_equal(Hc, before)
    ref = damped_step(H + lam[:, None, None] * np.eye(6), g)
    np.testing.assert_array_equal(x, ref)
    assert x.shape == (M, 6)
    A = H + lam[:, None, None] * np.eye(6)
    np.testing.assert_allclose(np.einsum("mij,mj->mi", A, x), g, rtol=0, atol=1e-8 * np.abs(g).max())


@pytest.mark.parametrize("M", [1, COLUMNS_MIN])
def test_a_damping_lost_in_the_rounding_gives_the_least_squares_step(M):
    """H = [[c, c], [c, c]] with c = 100 and lambda = 1e-15 (lost in c + lambda): np.linalg.solve raises
    (below COLUMNS_MIN) and the Cholesky meets a zero pivot (from there); either way each problem takes the
    least-squares step of least norm, as np.linalg.lstsq gives it, and the damping was applied (a regular
    row beside them gets (H + lambda I)^-1 g)."""
    c = 100.0
    H = np.broadcast_to(np.array([[c, c], [c, c]])[:, :, None], (2, 2, M)).copy()
    g = np.ones((2, M))
    lam = np.full(M, 1e-15)
    x = damped_step_columns(H, g, lam)
    np.testing.assert_allclose(x, np.broadcast_to(np.linalg.lstsq(H[..., 0], g[:, 0], rcond=None)[0], (M, 2)),
                               rtol=1e-12)
    H[:, :, 0], lam[0] = [[2.0, 0.5], [0.5, 1.0]], 0.25
    x = damped_step_columns(H, g, lam)
    np.testing.assert_allclose(x[0], np.linalg.solve([[2.25, 0.5], [0.5, 1.25]], [1.0, 1.0]), rtol=1e-14)
    if M > 1:
        np.testing.assert_allclose(x[1:], np.broadcast_to([0.005, 0.005], (M - 1, 2)), rtol=1e-12)


def test_the_walks_joint_angles_turn_revolute_joints_only():
    """cos and sin (n, N) of theta0 + direction q for revolute joints, 1 and 0 for prismatic ones (their
    turn is fixed), against math.cos and math.sin one by one, on arms with reversed and prismatic joints."""
    for seed in range(6):
        rng = np.random.default_rng(40 + seed)
        robot = random_robot(rng, 5, "dh" if seed % 2 else "mdh", prismatic=True, inertia=False)
        dirs = rng.choice([-1, 1], robot.dof)
        robot = robot.replace(links=[lk.replace(direction=int(s)) for lk, s in zip(robot.links, dirs, strict=True)])
        q = rng.uniform(-3, 3, (4, robot.dof))
        c, s = _joint_cos_sin(robot, q)
        assert c.shape == s.shape == (robot.dof, 4) and c.flags.c_contiguous
        for i, step in enumerate(robot.joint_frames.steps):
            for k in range(4):
                theta = step.theta0 + step.direction * q[k, i] if step.revolute else 0.0
                assert c[i, k] == math.cos(theta) and s[i, k] == math.sin(theta)
