"""The numeric solver on an exactly singular J^T J: two joints on one axis give two equal Jacobian columns at
every q, and with weights of 100 the damping lambda (down to 1e-15) is lost in the rounding of the diagonal,
so that ``np.linalg.solve`` meets an exactly singular matrix. The solver then takes the least-squares step."""

from __future__ import annotations

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.kinematics.inverse_lm import damped_step


def coaxial_arm():
    """The report's arm with a second shoulder joint on joint 2's axis (alpha = a = d = 0 between them)."""
    links = kd.rrr().links
    extra = kd.Link(alpha=0.0, a=0.0, d=0.0, inertial=links[1].inertial)
    return kd.rrr().replace(links=(links[0], links[1], extra, links[2]), name="coaxial shoulder")


def test_the_coaxial_arm_has_two_equal_jacobian_columns():
    rng = np.random.default_rng(3)
    q = rng.uniform(-2, 2, (20, 4))
    J = kd.jacobian(coaxial_arm(), q)
    np.testing.assert_array_equal(J[..., 1], J[..., 2])  # bit for bit: J^T J is exactly singular


def test_an_exactly_singular_damped_system_raises_in_solve_and_gets_the_least_squares_step():
    c, lam = 100.0, 1e-15
    A = np.array([[[c, c], [c, c]]]) + lam * np.eye(2)
    assert A[0, 0, 0] == c  # lambda is lost in the rounding
    g = np.array([[1.0, 1.0]])
    with pytest.raises(np.linalg.LinAlgError):
        np.linalg.solve(A, g[..., None])
    np.testing.assert_allclose(damped_step(A, g), np.linalg.lstsq(A[0], g[0], rcond=None)[0][None], rtol=1e-12)
    # where A is regular the step is np.linalg.solve's, bit for bit
    B = np.array([[[2.0, 0.5], [0.5, 1.0]], [[3.0, 1.0], [1.0, 4.0]]])
    h = np.array([[1.0, -1.0], [0.5, 2.0]])
    np.testing.assert_array_equal(damped_step(B, h), np.linalg.solve(B, h[..., None])[..., 0])


@pytest.mark.parametrize("w", [100.0, 1e4])
def test_weighted_ik_on_the_coaxial_arm_solves_instead_of_raising(w):
    """Before, ``kd.ik`` raised LinAlgError ("Singular matrix") here; now every target is reached."""
    robot = coaxial_arm()
    rng = np.random.default_rng(1)
    p = kd.fk(robot, rng.uniform(-2, 2, (30, 4)))[..., :3, 3]
    res = kd.ik(robot, p, weights=(w, w, w, 0.0, 0.0, 0.0))
    assert res.valid.any(axis=-1).all()
    q = res.q[res.valid]
    targets = np.broadcast_to(p[:, None, :], res.q.shape[:-1] + (3,))[res.valid]
    np.testing.assert_allclose(kd.fk(robot, q)[..., :3, 3], targets, atol=1e-9)
