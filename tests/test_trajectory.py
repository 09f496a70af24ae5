"""Joint-space trajectories: boundary conditions, derivatives, continuity, published values, limits."""

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from robots import random_robot

from kinedyn import jacobian
from kinedyn.trajectory import (
    PiecewiseTrajectory,
    cubic,
    limit_factor,
    minimum_time,
    quintic,
    quintic_blend,
    scale_to_limits,
    spline,
    time_scale,
    trapezoidal,
)
from kinedyn.trajectory.cartesian import jacobian_dot

finite = st.floats(-3, 3, allow_nan=False)
vec3 = st.lists(finite, min_size=3, max_size=3).map(np.array)
durations = st.floats(0.05, 20)
SETTINGS = settings(max_examples=40, deadline=None)


def fd_check(traj, t, h=1e-6, rtol=1e-6):
    """q' and q'' equal central differences of q and q' at the instants t."""
    q, qd, qdd = traj.sample(t)
    scale = 1 + np.abs(traj.sample(np.linspace(0, traj.duration, 201))[0]).max()
    qd_fd = (traj(t + h) - traj(t - h)) / (2 * h)
    qdd_fd = (traj.sample(t + h)[1] - traj.sample(t - h)[1]) / (2 * h)
    np.testing.assert_allclose(qd, qd_fd, atol=rtol * scale / min(1, traj.duration))
    np.testing.assert_allclose(qdd, qdd_fd, atol=rtol * scale / min(1, traj.duration) ** 2)


def interior_times(traj, k=25, margin=1e-4):
    """Random instants inside the pieces, away from breakpoints (where q'' may jump)."""
    rng = np.random.default_rng(7)
    b = traj.breakpoints
    seg = rng.integers(0, b.size - 1, k)
    h = np.diff(b)[seg]
    keep = h > 4 * margin
    return b[seg][keep] + margin + rng.uniform(0, 1, keep.sum()) * (h[keep] - 2 * margin)


# --------------------------------------------------------------------------- boundary values
@SETTINGS
@given(vec3, vec3, durations, vec3, vec3)
def test_cubic_boundary_conditions(q0, qf, T, v0, vf):
    c = cubic(q0, qf, T, qd0=v0, qdf=vf)
    q, qd, _ = c.sample([0.0, T])
    tol = 1e-9 * (1 + np.abs(q0).max() + np.abs(qf).max() + T * (np.abs(v0).max() + np.abs(vf).max()))
    np.testing.assert_allclose(q, [q0, qf], atol=tol)
    np.testing.assert_allclose(qd, [v0, vf], atol=tol / T)
    assert c.coefficients.shape == (3, 4)
    np.testing.assert_array_equal(c.coefficients[:, 0], q0)


@SETTINGS
@given(vec3, vec3, durations, vec3, vec3, vec3, vec3)
def test_quintic_boundary_conditions(q0, qf, T, v0, vf, a0, af):
    c = quintic(q0, qf, T, v0, vf, a0, af)
    q, qd, qdd = c.sample([0.0, T])
    big = 1 + np.abs(np.concatenate([q0, qf, T * v0, T * vf, T**2 * a0, T**2 * af])).max()
    np.testing.assert_allclose(q, [q0, qf], atol=1e-9 * big)
    np.testing.assert_allclose(qd, [v0, vf], atol=1e-9 * big / T)
    np.testing.assert_allclose(qdd, [a0, af], atol=1e-8 * big / T**2)
    assert c.coefficients.shape == (3, 6)


@SETTINGS
@given(vec3, vec3, durations)
def test_trapezoid_boundary_conditions(q0, qf, T):
    tr = trapezoidal(q0, qf, T)
    q, qd, _ = tr.sample([0.0, T])
    np.testing.assert_allclose(q, [q0, qf], atol=1e-12 * (1 + np.abs([q0, qf]).max()))
    np.testing.assert_allclose(qd, 0.0, atol=1e-12 * (1 + np.abs(qf - q0).max()) / T)
    # the default blend is T/3 for every moving joint (cruise at 1.5 x the average speed)
    moving = np.abs(qf - q0) >= np.finfo(float).tiny  # a subnormal distance is no motion
    np.testing.assert_allclose(tr.blend_time[moving], T / 3)


@pytest.mark.parametrize("bc", ["natural", "clamped"])
def test_spline_passes_points_and_ends(rng, bc):
    P = rng.uniform(-2, 2, (6, 3))
    t = np.concatenate([[0], np.cumsum(rng.uniform(0.2, 2, 5))])
    v0, vf = rng.normal(size=3), rng.normal(size=3)
    s = spline(P, times=t, bc=bc, qd0=v0, qdf=vf) if bc == "clamped" else spline(P, times=t, bc=bc)
    q, qd, qdd = s.sample(t)
    np.testing.assert_allclose(q, P, atol=1e-12)
    if bc == "natural":
        np.testing.assert_allclose(qdd[[0, -1]], 0.0, atol=1e-12)
    else:
        np.testing.assert_allclose(qd[[0, -1]], [v0, vf], atol=1e-11)


@pytest.mark.parametrize("bc", ["natural", "clamped"])
def test_spline_matches_scipy(rng, bc):
    from scipy.interpolate import CubicSpline

    P = rng.uniform(-2, 2, (7, 2))
    t = np.concatenate([[0], np.cumsum(rng.uniform(0.2, 2, 6))])
    ours = spline(P, times=t, bc=bc)  # clamped with the default zero end velocities
    ref = CubicSpline(t, P, bc_type=bc)
    x = np.linspace(0, t[-1], 301)
    q, qd, qdd = ours.sample(x)
    np.testing.assert_allclose(q, ref(x), atol=1e-12)
    np.testing.assert_allclose(qd, ref(x, 1), atol=1e-11)
    np.testing.assert_allclose(qdd, ref(x, 2), atol=1e-10)


def test_quintic_blend_passes_points_with_chosen_rates(rng):
    P = rng.uniform(-2, 2, (5, 3))
    d = rng.uniform(0.3, 2, 4)
    V = rng.normal(size=(5, 3))
    A = rng.normal(size=(5, 3))
    b = quintic_blend(P, durations=d, velocities=V, accelerations=A)
    q, qd, qdd = b.sample(b.times)
    np.testing.assert_allclose(q, P, atol=1e-11)
    np.testing.assert_allclose(qd, V, atol=1e-10)
    np.testing.assert_allclose(qdd, A, atol=1e-9)
    # default rates: zero at the ends; a joint that turns back stops at that via point
    b = quintic_blend([[0.0], [1.0], [0.5], [2.0]], durations=[1, 1, 1])
    _, qd, qdd = b.sample(b.times)
    np.testing.assert_allclose(qd[:, 0], [0, 0, 0, 0], atol=1e-14)
    np.testing.assert_allclose(qdd[[0, -1], 0], 0, atol=1e-12)
    b = quintic_blend([[0.0], [1.0], [3.0], [4.0]], durations=[1, 4, 1])  # slopes 1, 0.5, 1
    np.testing.assert_allclose(b.sample(b.times)[1][:, 0], [0, 0.75, 0.75, 0], atol=1e-14)


def test_spline_defaults_to_rest_at_both_ends(rng):
    from scipy.interpolate import CubicSpline

    P = rng.uniform(-2, 2, (6, 3))
    d = rng.uniform(0.3, 2, 5)
    t = np.concatenate([[0], np.cumsum(d)])
    s = spline(P, durations=d)
    _, qd, _ = s.sample(t[[0, -1]])
    np.testing.assert_allclose(qd, 0.0, atol=1e-12)
    # the default is scipy's clamped spline (zero end slopes), an independent route
    ref = CubicSpline(t, P, bc_type="clamped")
    x = np.linspace(0, t[-1], 97)
    np.testing.assert_allclose(s(x), ref(x), atol=1e-12)
    np.testing.assert_allclose(s.sample(x)[1], ref(x, 1), atol=1e-11)
    # natural stays available: zero end accelerations, and then the ends are not at rest
    n = spline(P, durations=d, bc="natural")
    _, qd, qdd = n.sample(t[[0, -1]])
    np.testing.assert_allclose(qdd, 0.0, atol=1e-12)
    assert np.all(np.abs(qd) > 1e-6)
    np.testing.assert_allclose(n(x), CubicSpline(t, P, bc_type="natural")(x), atol=1e-12)
    # and timed from limits, the default motion still starts and ends at rest
    s = spline(P, vmax=1.0, amax=2.0)
    np.testing.assert_allclose(s.sample([0.0, s.duration])[1], 0.0, atol=1e-12)
    # end velocities are for the clamped spline only
    with pytest.raises(ValueError, match="qd0 and qdf set the end velocities of bc='clamped'"):
        spline(P, durations=d, bc="natural", qd0=1.0)


def test_quintic_blend_defaults_to_rest_at_both_ends(rng):
    P = rng.uniform(-2, 2, (6, 3))
    d = rng.uniform(0.3, 2, 5)
    for b in (quintic_blend(P, durations=d), quintic_blend(P, vmax=[1, 2, 0.5], amax=2.0)):
        _, qd, qdd = b.sample([0.0, b.duration])
        np.testing.assert_allclose(qd, 0.0, atol=1e-12)
        np.testing.assert_allclose(qdd, 0.0, atol=1e-12)
        # held at rest outside, so the start and the end are smooth (no step in q' or q'')
        _, qd, qdd = b.sample([-1e-3, b.duration + 1e-3])
        assert np.all(qd == 0) and np.all(qdd == 0)


# ------------------------------------------------------------------ derivatives, continuity
def all_profiles(rng):
    q0, qf = rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3)
    P = rng.uniform(-2, 2, (5, 3))
    d = rng.uniform(0.3, 2, 4)
    return {
        "cubic": cubic(q0, qf, 1.7, qd0=rng.normal(size=3), qdf=rng.normal(size=3)),
        "quintic": quintic(q0, qf, 0.8, *rng.normal(size=(4, 3))),
        "trapezoidal": trapezoidal(q0, qf, 2.3),
        "trapezoidal-limits": trapezoidal(q0, qf, vmax=[1, 2, 0.5], amax=[3, 1, 2]),
        "spline-natural": spline(P, durations=d, bc="natural"),
        "spline-clamped": spline(P, durations=d, bc="clamped", qd0=[1, 0, -1]),
        "quintic-blend": quintic_blend(P, durations=d),
    }


@pytest.mark.parametrize("name", list(all_profiles(np.random.default_rng(0))))
def test_derivatives_equal_finite_differences(rng, name):
    traj = all_profiles(rng)[name]
    fd_check(traj, interior_times(traj))


@pytest.mark.parametrize("name, order", [("trapezoidal", 1), ("trapezoidal-limits", 1),
                                         ("spline-natural", 2), ("spline-clamped", 2),
                                         ("quintic-blend", 2)])
def test_continuity_at_breakpoints(rng, name, order):
    """Left and right limits agree at every breakpoint up to the promised derivative."""
    traj = all_profiles(rng)[name]
    c = traj.pieces
    h = np.diff(traj.breakpoints)
    assert c.shape[0] >= 2
    for k in range(c.shape[0] - 1):
        left, right = c[k], c[k + 1]
        for _ in range(order + 1):
            lv = np.polynomial.polynomial.polyval(h[k], left.T)
            np.testing.assert_allclose(lv, right[:, 0], atol=1e-10)
            left = left[:, 1:] * np.arange(1, left.shape[1])
            right = right[:, 1:] * np.arange(1, right.shape[1])


def test_times_outside_hold_the_end_state(rng):
    c = cubic([0, 1], [2, -1], 2.0, qd0=[1, 0], qdf=[0.5, 0])
    q, qd, qdd = c.sample([-1.0, 3.0, 2.0])
    np.testing.assert_allclose(q, [[0, 1], [2, -1], [2, -1]], atol=1e-12)
    np.testing.assert_array_equal(qd[:2], 0.0)
    np.testing.assert_array_equal(qdd[:2], 0.0)
    np.testing.assert_allclose(qd[2], [0.5, 0], atol=1e-12)  # at T itself: the end velocity
    # scalar t gives (n,)
    assert c.sample(0.5)[0].shape == (2,)
    assert c(np.array([0.1, 0.2])).shape == (2, 2)


def test_peaks_are_exact(rng):
    for traj in all_profiles(rng).values():
        t = np.union1d(np.linspace(0, traj.duration, 200001), traj.breakpoints)
        _, qd, qdd = traj.sample(t)
        pv, tv = traj.peaks(1)
        pa = traj.peak_acceleration()
        assert np.all(pv >= np.abs(qd).max(axis=0) - 1e-12)
        np.testing.assert_allclose(pv, np.abs(qd).max(axis=0), rtol=1e-6)
        np.testing.assert_allclose(np.abs(traj.sample(tv)[1]).diagonal(), pv, rtol=1e-9)
        assert np.all(pa >= np.abs(qdd).max(axis=0) - 1e-12)
        np.testing.assert_allclose(pa, np.abs(qdd).max(axis=0), rtol=1e-6)


# ----------------------------------------------------------------------- published values
def test_modern_robotics_time_scalings():
    # Modern Robotics (Lynch & Park) library docstrings: CubicTimeScaling(2, 0.6) = 0.216,
    # QuinticTimeScaling(2, 0.6) = 0.16308 (s(t) from 0 to 1 in Tf = 2 s)
    assert cubic([0.0], [1.0], 2)(0.6)[0] == pytest.approx(0.216, abs=1e-15)
    assert quintic([0.0], [1.0], 2)(0.6)[0] == pytest.approx(0.16308, abs=1e-15)


def test_modern_robotics_joint_trajectory():
    # Modern Robotics library, JointTrajectory docstring: thetastart, thetaend, Tf = 4, N = 6,
    # method = 3 (cubic time scaling), 4-digit output as printed there
    start = [1, 0, 0, 1, 1, 0.2, 0, 1]
    end = [1.2, 0.5, 0.6, 1.1, 2, 2, 0.9, 1]
    expected = [[1, 0, 0, 1, 1, 0.2, 0, 1],
                [1.0208, 0.052, 0.0624, 1.0104, 1.104, 0.3872, 0.0936, 1],
                [1.0704, 0.176, 0.2112, 1.0352, 1.352, 0.8336, 0.3168, 1],
                [1.1296, 0.324, 0.3888, 1.0648, 1.648, 1.3664, 0.5832, 1],
                [1.1792, 0.448, 0.5376, 1.0896, 1.896, 1.8128, 0.8064, 1],
                [1.2, 0.5, 0.6, 1.1, 2, 2, 0.9, 1]]
    q = cubic(start, end, 4)(np.linspace(0, 4, 6))
    np.testing.assert_allclose(q, expected, atol=5e-5)


def test_robotics_toolbox_jtraj():
    # roboticstoolbox-python 1.5.0: rtb.jtraj([0, 1, -0.5], [1, -0.5, 0.3], np.linspace(0, 2, 5))
    q, qd, qdd = quintic([0, 1, -0.5], [1, -0.5, 0.3], 2).sample(np.linspace(0, 2, 5))
    np.testing.assert_allclose(q, [[0, 1, -0.5], [0.103515625, 0.8447265625, -0.4171875],
                                   [0.5, 0.25, -0.1], [0.896484375, -0.3447265625, 0.2171875],
                                   [1, -0.5, 0.3]], atol=1e-13)
    np.testing.assert_allclose(qd, [[0, 0, 0], [0.52734375, -0.791015625, 0.421875],
                                    [0.9375, -1.40625, 0.75], [0.52734375, -0.791015625, 0.421875],
                                    [0, 0, 0]], atol=1e-13)
    np.testing.assert_allclose(qdd, [[0, 0, 0], [1.40625, -2.109375, 1.125], [0, 0, 0],
                                     [-1.40625, 2.109375, -1.125], [0, 0, 0]], atol=1e-12)
    # rtb.jtraj([0, 1], [1, -0.5], 5, qd0=[0.2, 0.1], qd1=[-0.3, 0.4]) (normalised time 0..1)
    q, qd, qdd = quintic([0, 1], [1, -0.5], 1, qd0=[0.2, 0.1], qdf=[-0.3, 0.4]).sample(
        np.linspace(0, 1, 5))
    np.testing.assert_allclose(q, [[0, 1], [0.15185546875, 0.84794921875], [0.578125, 0.203125],
                                   [0.95947265625, -0.41474609375], [1, -0.5]], atol=1e-13)
    np.testing.assert_allclose(qd, [[0.2, 0.1], [1.229296875, -1.698828125], [1.91875, -3.03125],
                                    [0.885546875, -1.492578125], [-0.3, 0.4]], atol=1e-12)
    np.testing.assert_allclose(qdd, [[0, 0], [5.34375, -9.50625], [-0.75, 0.45],
                                     [-6.46875, 10.18125], [0, 0]], atol=1e-11)


def test_robotics_toolbox_quintic():
    # rtb.quintic(1, 3, np.linspace(0, 2, 5))
    q, qd, qdd = quintic([1], [3], 2).sample(np.linspace(0, 2, 5))
    np.testing.assert_allclose(q[:, 0], [1, 1.20703125, 2, 2.79296875, 3], atol=1e-13)
    np.testing.assert_allclose(qd[:, 0], [0, 1.0546875, 1.875, 1.0546875, 0], atol=1e-13)
    np.testing.assert_allclose(qdd[:, 0], [0, 2.8125, 0, -2.8125, 0], atol=1e-12)
    # rtb.quintic(1, 3, 5, qd0=0.5, qdf=-0.2) (t = 0, 1, ..., 4)
    q, qd, qdd = quintic([1], [3], 4, qd0=0.5, qdf=-0.2).sample(np.arange(5.0))
    np.testing.assert_allclose(q[:, 0], [1, 1.606640625, 2.4375, 3.016796875, 3], atol=1e-13)
    np.testing.assert_allclose(qd[:, 0], [0.5, 0.759765625, 0.80625, 0.278515625, -0.2], atol=1e-13)
    np.testing.assert_allclose(qdd[:, 0], [0, 0.2953125, -0.2625, -0.6890625, 0], atol=1e-13)


def test_robotics_toolbox_trapezoidal():
    # rtb.trapezoidal(0, 1, np.linspace(0, 2, 5)) (default V = 1.5 x average)
    q, qd, qdd = trapezoidal([0], [1], 2).sample(np.linspace(0, 2, 5))
    np.testing.assert_allclose(q[:, 0], [0, 0.140625, 0.5, 0.859375, 1], atol=1e-14)
    np.testing.assert_allclose(qd[:, 0], [0, 0.5625, 0.75, 0.5625, 0], atol=1e-14)
    np.testing.assert_allclose(qdd[:, 0], [1.125, 1.125, 0, -1.125, -1.125], atol=1e-14)
    # rtb.trapezoidal(0, 1, np.linspace(0, 2, 9), V=0.6): cruise 0.6 (our vmax limit binds)
    q, qd, qdd = trapezoidal([0], [1], 2, vmax=0.6).sample(np.linspace(0, 2, 9))
    np.testing.assert_allclose(q[:, 0], [0, 0.05625, 0.2, 0.35, 0.5, 0.65, 0.8, 0.94375, 1],
                               atol=1e-14)
    np.testing.assert_allclose(qd[:, 0], [0, 0.45, 0.6, 0.6, 0.6, 0.6, 0.6, 0.45, 0], atol=1e-14)
    np.testing.assert_allclose(qdd[:, 0], [1.8, 1.8, 0, 0, 0, 0, 0, -1.8, -1.8], atol=1e-13)


def test_report_case_cubic_coefficients():
    # DESIGN.md errata 5: the report's joint angles done right, t_f = 1, rest to rest
    c = cubic([0.7854, -2.6642, 2.5102], [0.8961, -2.0733, 1.8813], 1.0)
    np.testing.assert_allclose(c.coefficients[:, 2], [0.3321, 1.7727, -1.8867], atol=1e-12)
    np.testing.assert_allclose(c.coefficients[:, 3], [-0.2214, -1.1818, 1.2578], atol=1e-12)
    # and for any duration: a2 = 3 D / T^2, a3 = -2 D / T^3
    c2 = cubic([0.7854], [0.8961], 2.5)
    np.testing.assert_allclose(c2.coefficients[0], [0.7854, 0, 3 * 0.1107 / 6.25, -2 * 0.1107 / 2.5**3])


# -------------------------------------------------------------------------------- limits
@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-4, 4), min_size=3, max_size=3), st.lists(st.floats(0.1, 5), min_size=3,
       max_size=3), st.lists(st.floats(0.1, 5), min_size=3, max_size=3))
# at the trapezoid/triangle boundary (D amax = vmax^2 to 2e-4) the general cruise formula's square root
# lost digits and the slowest joint was refused its own minimum time
@example([0.0, 3.213611590617413, 0.0], [1.0, 3.5363169641377, 1.0], [1.0, 3.89198714973329, 1.0])
def test_trapezoid_from_limits_reaches_but_never_exceeds(dq, vmax, amax):
    dq, vmax, amax = np.array(dq), np.array(vmax), np.array(amax)
    if np.all(np.abs(dq) < 1e-3):
        return
    q0 = np.array([0.3, -0.2, 1.0])
    tr = trapezoidal(q0, q0 + dq, vmax=vmax, amax=amax)
    pv, pa = tr.peak_velocity(), tr.peak_acceleration()
    assert np.all(pv <= vmax * (1 + 1e-12))
    assert np.all(pa <= amax * (1 + 1e-12))
    # the slowest joint's own minimum time is the duration, and it reaches its limit(s)
    Ti = minimum_time(dq, vmax, amax)
    s = int(np.argmax(Ti))
    assert tr.duration == pytest.approx(Ti[s], rel=1e-14)
    assert pa[s] == pytest.approx(amax[s], rel=1e-9)
    if abs(dq[s]) * amax[s] >= vmax[s] ** 2:
        assert pv[s] == pytest.approx(vmax[s], rel=1e-9)
    else:  # triangular: the peak speed is sqrt(D a)
        assert pv[s] == pytest.approx(np.sqrt(abs(dq[s]) * amax[s]), rel=1e-9)
    np.testing.assert_allclose(tr.sample(tr.duration)[0], q0 + dq, atol=1e-12)


def test_trapezoid_with_duration_and_limits(rng):
    tr = trapezoidal([0, 0], [1, 2], 3.0, vmax=[0.5, 2], amax=[1, 1])
    assert tr.peak_velocity()[0] == pytest.approx(0.5)  # 1.5 x average = 0.5: the nominal
    assert np.all(tr.peak_velocity() <= [0.5, 2]) and np.all(tr.peak_acceleration() <= 1 + 1e-12)
    with pytest.raises(ValueError, match="joint 2 .* amax"):
        trapezoidal([0, 0], [1, 2], 1.0, amax=[10, 1])  # needs 2 sqrt(2) s
    with pytest.raises(ValueError, match="joint 1 .* vmax"):
        trapezoidal([0, 0], [1, 2], 1.0, vmax=[0.9, 10])


def test_scale_to_limits_is_tight(rng):
    for traj in all_profiles(rng).values():
        vmax, amax = rng.uniform(0.5, 2, 3), rng.uniform(0.5, 2, 3)
        s = scale_to_limits(traj, vmax=vmax, amax=amax)
        pv, pa = s.peak_velocity(), s.peak_acceleration()
        assert np.all(pv <= vmax * (1 + 1e-9)) and np.all(pa <= amax * (1 + 1e-9))
        assert max(np.max(pv / vmax), np.max(pa / amax)) == pytest.approx(1, rel=1e-9)
        assert limit_factor(s, vmax, amax) == pytest.approx(1, rel=1e-9)


def test_time_scale_plays_the_same_path_slower(rng):
    for traj in all_profiles(rng).values():
        k = 1.7
        s = time_scale(traj, k)
        assert s.duration == pytest.approx(k * traj.duration)
        t = np.linspace(0, traj.duration, 37)
        q1, qd1, qdd1 = traj.sample(t)
        q2, qd2, qdd2 = s.sample(k * t)
        np.testing.assert_allclose(q2, q1, atol=1e-11)
        np.testing.assert_allclose(qd2, qd1 / k, atol=1e-11)
        np.testing.assert_allclose(qdd2, qdd1 / k**2, atol=1e-10)


def test_spline_timed_from_limits(rng):
    P = rng.uniform(-2, 2, (5, 3))
    for f in (spline, quintic_blend):
        s = f(P, vmax=[1, 2, 1], amax=[2, 2, 3])
        pv, pa = s.peak_velocity(), s.peak_acceleration()
        assert max(np.max(pv / [1, 2, 1]), np.max(pa / [2, 2, 3])) == pytest.approx(1, rel=1e-9)
        np.testing.assert_allclose(s.sample(s.times)[0], P, atol=1e-11)


# -------------------------------------------------------------------------------- errors
@pytest.mark.parametrize("call, match", [
    (lambda: cubic([0, 0], [1, 1], 0), "duration"),
    (lambda: cubic([0, 0], [1, 1], -1), "duration"),
    (lambda: cubic([0, 0], [1, 1], float("nan")), "duration"),
    (lambda: cubic([0, 0], [1, 1, 1], 1), "qf must have 2"),
    (lambda: cubic([0, np.nan], [1, 1], 1), "q0 must be finite"),
    (lambda: quintic([0, 0], [1, 1], 1, qdd0=[1, 2, 3]), "qdd0 must have 2"),
    (lambda: trapezoidal([0], [1]), "duration, or both vmax and amax"),
    (lambda: trapezoidal([0], [1], vmax=0, amax=1), "vmax must be > 0"),
    (lambda: trapezoidal([0], [1], vmax=1, amax=-1), "amax must be > 0"),
    (lambda: spline([[0, 0], [1, 1]], times=[0, 0]), "increase strictly"),
    (lambda: spline([[0, 0], [1, 1]], times=[1, 2]), "start at 0"),
    (lambda: spline([[0, 0], [1, 1]], durations=[1, 2]),
     r"^durations must have 1 value \(one per segment\), got 2$"),
    (lambda: spline([[0, 0], [1, 1], [2, 2]], durations=[1]),
     r"^durations must have 2 values \(one per segment\), got 1$"),
    (lambda: quintic_blend([[0, 0], [1, 1], [2, 2]], times=[0, 1]),
     r"^times must have 3 values \(one per via point\), got 2$"),
    (lambda: cubic([0], [1, 1], 1), r"^qf must have 1 value \(one per joint\), got 2$"),
    (lambda: spline([[0, 0], [1, 1]]), "exactly one of"),
    (lambda: spline([[0, 0], [1, 1]], durations=[1], bc="periodic"), "bc must be"),
    (lambda: spline([[0, 0]], durations=[]), "at least 2 rows"),
    (lambda: quintic_blend([[0, 0], [1, 1]], durations=[1], velocities=[[0, 0]]), "velocities"),
    (lambda: cubic([0], [1], 1).sample([0.1, np.nan]), "t must be finite"),
    (lambda: time_scale(cubic([0], [1], 1), 0), "factor"),
    (lambda: scale_to_limits(cubic([0], [0], 1), vmax=1), "does not move"),
])
def test_bad_input_is_a_clear_value_error(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_results_are_frozen():
    c = cubic([0, 0], [1, 1], 1)
    with pytest.raises(Exception):  # noqa: B017 (dataclasses.FrozenInstanceError)
        c.duration = 2
    with pytest.raises(ValueError):
        c.coefficients[0, 0] = 5.0


# ----------------------------------------------------------------------- Jacobian rate
@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_jacobian_dot_equals_directional_finite_difference(rng, convention):
    for _ in range(3):
        robot = random_robot(rng, 5, convention, prismatic=None, base=True)
        q, qd = rng.normal(size=(2, 4, 5))
        h = 1e-6
        fd = (jacobian(robot, q + h * qd) - jacobian(robot, q - h * qd)) / (2 * h)
        np.testing.assert_allclose(jacobian_dot(robot, q, qd), fd, atol=1e-8)


@pytest.mark.parametrize("make", ["spline", "trapezoidal", "quintic_blend"])
def test_sorted_and_shuffled_times_sample_the_same(rng, make):
    """A sorted time grid is sampled piece by piece, other times by a gather: the same numbers,
    including at the breakpoints (where a trapezoid's acceleration jumps) and outside [0, T]."""
    import kinedyn.trajectory as tj

    pts = rng.uniform(-2, 2, (7, 3))
    traj = {"spline": lambda: tj.spline(pts, durations=rng.uniform(0.2, 1.0, 6)),
            "trapezoidal": lambda: tj.trapezoidal(pts[0], pts[1], 1.7),
            "quintic_blend": lambda: tj.quintic_blend(pts, durations=rng.uniform(0.2, 1.0, 6))}[make]()
    T = traj.duration
    t = np.sort(np.concatenate([np.linspace(-0.1, T + 0.1, 5000), traj.breakpoints, traj.breakpoints]))
    assert traj.pieces.shape[0] * 256 <= t.size  # the sorted path is the one taken
    perm = rng.permutation(t.size)
    for a, b in zip(traj.sample(t), traj.sample(t[perm]), strict=True):
        np.testing.assert_allclose(a[perm], b, rtol=1e-13, atol=1e-13)
    # and one instant at a time agrees too, at every breakpoint
    for tk in traj.breakpoints:
        one = traj.sample(float(tk))
        k = int(np.searchsorted(t, tk))
        for a, b in zip(one, traj.sample(t), strict=True):
            np.testing.assert_allclose(a, b[k], rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize("a", np.geomspace(1e-18, 1e-9, 28).tolist())
def test_peaks_find_a_parabola_s_vertex_under_a_rounding_size_cubic(a):
    """q' = 1 + t - t^2/2 + a t^3/3 on [0, 2]: its peak is at the root of q'' = 1 - t + a t^2 near t = 1. With
    a at rounding size the companion matrix of [1, -1, a] lost that root (the peak said 1.0 at t = 0, not
    1.5 at t = 1); checked against the samples of a fine grid."""
    pieces = np.array([[[0.0, 1.0, 0.5, -1 / 6, a / 12]]])
    traj = PiecewiseTrajectory(duration=2.0, breakpoints=np.array([0.0, 2.0]), pieces=pieces)
    peak, when = traj.peaks(1)
    t = np.linspace(0.0, 2.0, 200_001)
    _, qd, _ = traj.sample(t)
    assert peak[0] == pytest.approx(np.max(np.abs(qd[:, 0])), abs=1e-9)
    assert when[0] == pytest.approx(t[np.argmax(np.abs(qd[:, 0]))], abs=1e-4)
