"""Finite-difference checks shared by the Cartesian-path tests."""

import numpy as np


def assert_exact_rates(traj, t):
    """q' and q'' against finite differences of the sampled joint path.

    Tolerances from the error terms (IK round-off eps_q ~ 1e-15 rad, |q'''|, |q''''| ~ 10 on
    the tests' moves of a second or two): q' by a central difference of q with h = 1e-5 has truncation
    h^2 |q'''| / 6 ~ 2e-9 and round-off eps_q / h ~ 1e-10, so 1e-7; q'' by a central difference
    of the exact q' (h = 1e-5) the same orders, so 1e-6; q'' by the second difference of q with
    h = 1e-4 has round-off 4 eps_q / h^2 ~ 4e-7 and truncation h^2 |q''''| / 12 ~ 1e-7, so 1e-5.
    """
    q, qd, qdd = traj.sample(t)
    h = 1e-5
    np.testing.assert_allclose(qd, (traj(t + h) - traj(t - h)) / (2 * h), atol=1e-7)
    qd_p, qd_m = traj.sample(t + h)[1], traj.sample(t - h)[1]
    np.testing.assert_allclose(qdd, (qd_p - qd_m) / (2 * h), atol=1e-6)
    h = 1e-4
    np.testing.assert_allclose(qdd, (traj(t + h) - 2 * q + traj(t - h)) / h**2, atol=1e-5)
