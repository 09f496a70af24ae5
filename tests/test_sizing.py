"""Drive sizing: duty cycle numbers against closed forms, gearbox reflection, exact ratio intervals solved
by hand, catalogue selection, the fastest-duration and payload searches."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

from kinedyn import Inertial, Link, Robot
from kinedyn import sizing as sz
from kinedyn.sizing.drive import feasible, margins
from kinedyn.trajectory import cubic

G = 9.81


def pendulum(m=2.0, L=0.5, gravity=True):
    """One revolute joint with a horizontal axis (alpha = pi/2 turns z0 into -y) swinging a point mass m at
    distance L on a massless rod: tau = m L^2 q'' + m g L cos q."""
    link = Link(alpha=math.pi / 2, inertial=Inertial(m, (L, 0.0, 0.0), np.zeros((3, 3))))
    return Robot([link], gravity=(0.0, 0.0, -G if gravity else 0.0), name="pendulum")


def sampled(traj, steps=1000):
    t = np.linspace(0.0, traj.duration, steps + 1)
    q, qd, qdd = traj.sample(t)
    return (t, q, qd, qdd)


def test_pendulum_torque_is_the_closed_form():
    m, L = 2.0, 0.5
    robot = pendulum(m, L)
    t, q, qd, qdd = sampled(cubic([-1.0], [0.7], 1.3), 50)
    cyc = sz.duty_cycle(robot, [(t, q, qd, qdd)])
    assert np.allclose(cyc.tau[:, 0], m * L * L * qdd[:, 0] + m * G * L * np.cos(q[:, 0]), atol=1e-12)


def test_point_mass_without_gravity_gives_the_textbook_numbers():
    """Cubic rest-to-rest of theta in T: q'' = 6 theta / T^2 (1 - 2 t / T), so peak |tau| = 6 m L^2 theta / T^2,
    RMS = 2 sqrt(3) m L^2 theta / T^2, peak speed 1.5 theta / T, peak power 2 sqrt(3) m L^2 theta^2 / T^3,
    energy delivered = regenerated = the peak kinetic energy m L^2 (1.5 theta / T)^2 / 2."""
    m, L, theta, T = 2.0, 0.5, 1.2, 0.8
    J = m * L * L
    cyc = sz.duty_cycle(pendulum(m, L, gravity=False), [sampled(cubic([0.0], [theta], T))])
    r = sz.requirements(cyc)
    assert r.peak_torque[0] == pytest.approx(6 * J * theta / T**2, rel=1e-12)
    assert r.rms_torque[0] == pytest.approx(2 * math.sqrt(3) * J * theta / T**2, rel=1e-5)
    assert r.peak_speed[0] == pytest.approx(1.5 * theta / T, rel=1e-12)
    assert r.peak_acceleration[0] == pytest.approx(6 * theta / T**2, rel=1e-12)
    assert r.peak_power[0] == pytest.approx(2 * math.sqrt(3) * J * theta**2 / T**3, rel=1e-5)
    ke = 0.5 * J * (1.5 * theta / T) ** 2
    assert r.energy[0] == pytest.approx(ke, rel=1e-5)
    assert r.regenerated[0] == pytest.approx(ke, rel=1e-5)
    assert r.mean_power[0] == pytest.approx(ke / T, rel=1e-5)
    assert r.holding_torque[0] == 0.0


def test_holding_and_dwell_enter_the_rms_and_the_static_gravity():
    m, L, T, d = 2.0, 0.5, 1.0, 0.7
    q0, qf = -1.2, 0.4
    robot = pendulum(m, L)
    traj = cubic([q0], [qf], T)
    cyc = sz.duty_cycle(robot, [sampled(traj, 2000)], dwell=[d])
    r = sz.requirements(cyc, robot, workspace=True)

    def tau(t):
        q, _, qdd = traj.sample(t)
        return float(m * L * L * qdd[0] + m * G * L * math.cos(q[0]))

    hold = m * G * L * math.cos(qf)
    square = quad(lambda t: tau(t) ** 2, 0, T, limit=200)[0]
    assert r.duration == pytest.approx(T + d)
    assert r.holding_torque[0] == pytest.approx(hold, rel=1e-12)
    assert r.rms_torque[0] == pytest.approx(math.sqrt((square + d * hold**2) / (T + d)), rel=1e-6)
    assert r.rms_motion[0] == pytest.approx(math.sqrt(square / T), rel=1e-6)
    assert r.continuous_torque[0] == max(r.rms_torque[0], r.holding_torque[0])
    # on the path: the sampled poses' largest m g L |cos q| (the path passes q = 0, within one sample)
    assert r.gravity_motion[0] == pytest.approx(m * G * L * np.max(np.abs(np.cos(cyc.q[:, 0]))), rel=1e-12)
    assert r.gravity_motion[0] == pytest.approx(m * G * L, rel=1e-6)
    # anywhere within the (default full-turn) limits: the rod horizontal, m g L
    assert r.gravity_workspace[0] == pytest.approx(m * G * L, rel=1e-9)
    assert abs(math.cos(r.gravity_workspace_q[0, 0])) == pytest.approx(1.0, abs=1e-6)


def test_workspace_gravity_respects_joint_limits():
    m, L = 2.0, 0.5
    robot = pendulum(m, L)
    robot = robot.replace(links=(robot.links[0].replace(limits=(0.5, 1.2)),))
    worst, where = sz.workspace_gravity(robot)
    assert worst[0] == pytest.approx(m * G * L * math.cos(0.5), rel=1e-9)
    assert where[0, 0] == pytest.approx(0.5, abs=1e-6)


# --- the gearbox ---------------------------------------------------------------------------------------

def test_reflected_inertia_and_the_braking_efficiency():
    """A pure inertia J_L through ratio N: the motor sees (J_L / N^2 + J_m + J_g) N q'' with eta = 1; with
    eta < 1 the load torque is divided by eta while the motor drives and multiplied while it brakes."""
    m, L = 2.0, 0.5
    J_L = m * L * L
    hist = sampled(cubic([0.0], [1.0], 1.0), 200)
    cyc = sz.duty_cycle(pendulum(m, L, gravity=False), [hist])
    load = cyc.joint(0)
    Jm, Jg, N = 3e-4, 1e-4, 7.0
    motor = sz.Motor("m", 1.0, 3.0, 300.0, 400.0, Jm, 1.0)
    speed, T, driving = sz.motor_torque(load, motor, N, 1.0, Jg)
    qdd = hist[3][:, 0]
    assert np.allclose(T, (J_L / N**2 + Jm + Jg) * N * qdd, rtol=1e-12, atol=1e-15)
    assert np.allclose(speed, N * hist[2][:, 0])
    eta = 0.8
    _, T, driving = sz.motor_torque(load, motor, N, eta, Jg)
    accel = qdd > 0
    clear = (np.abs(qdd) > 1e-9) & (np.abs(hist[2][:, 0]) > 1e-9)  # not at the ends nor where q'' = 0
    assert np.array_equal(driving[clear], accel[clear])  # accelerating: the motor drives; decelerating: it brakes
    expect = np.where(accel, J_L * qdd / (N * eta), J_L * qdd * eta / N) + (Jm + Jg) * N * qdd
    assert np.allclose(T[clear], expect[clear], rtol=1e-12)
    # the ratio that minimizes the RMS motor torque of a pure inertia is the inertia match sqrt(J_L / J)
    grid = np.geomspace(1, 200, 20001)
    rms = [sz.check_drive(load, motor, n, 1.0, Jg).rms_torque for n in grid[::50]]
    best = grid[::50][int(np.argmin(rms))]
    assert best == pytest.approx(math.sqrt(J_L / (Jm + Jg)), rel=0.02)


def test_inertia_ratio_and_currents():
    m, L = 2.0, 0.5
    cyc = sz.duty_cycle(pendulum(m, L), [sampled(cubic([0.0], [1.0], 1.0), 100)])
    motor = sz.Motor("m", 1.0, 3.0, 300.0, 400.0, 1e-4, 1.0, torque_constant=0.05, resistance=2.0)
    c = sz.check_drive(cyc.joint(0), motor, 20.0, 0.9, 2e-5)
    assert c.inertia_ratio == pytest.approx((m * L * L / 400 + 2e-5) / 1e-4)
    assert c.current_rms == pytest.approx(c.rms_torque / 0.05)
    assert c.current_peak == pytest.approx(c.peak_torque / 0.05)
    assert c.copper_loss == pytest.approx(2.0 * (c.rms_torque / 0.05) ** 2)
    assert c.margins["thermal"] == pytest.approx(c.margins["rms"] ** 2)


# --- exact ratio intervals --------------------------------------------------------------------------------

def bang_bang(J_L, tau0, alpha, half):
    """Accelerate at alpha for `half` s, then decelerate: load torque tau0 + J_L q'' (two motions)."""
    t = np.linspace(0.0, half, 101)
    up = (t, (alpha * t**2 / 2)[:, None], (alpha * t)[:, None], np.full((101, 1), alpha),
          np.full((101, 1), tau0 + J_L * alpha))
    v = alpha * half
    down = (t, (v * t - alpha * t**2 / 2)[:, None], (v - alpha * t)[:, None], np.full((101, 1), -alpha),
            np.full((101, 1), tau0 - J_L * alpha))
    return sz.cycle_from_histories([up, down])


def test_ratio_interval_solved_by_hand():
    """van de Straete: with T = a / N + b N the RMS condition is B x^2 + (C - R^2) x + A <= 0 in x = N^2, with
    A = mean a^2, B = mean b^2, C = 2 mean a b. Here a = tau0 +- J_L alpha and b = +-J_m alpha on the two halves
    (eta = 1: at the rest instants that end each half the efficiency's direction would be a convention)."""
    J_L, tau0, alpha, half, eta = 0.01, 0.02, 10.0, 0.5, 1.0
    Jm, R = 1e-5, 0.05
    cyc = bang_bang(J_L, tau0, alpha, half)
    load = cyc.joint(0)
    motor = sz.Motor("m", R, 10 * R, 9000.0, 10000.0, Jm, 1.0)
    a1, a2 = tau0 + J_L * alpha, tau0 - J_L * alpha
    b1, b2 = Jm * alpha, -Jm * alpha
    A, B, C = (a1**2 + a2**2) / 2, (b1**2 + b2**2) / 2, a1 * b1 + a2 * b2
    disc = math.sqrt((C - R * R) ** 2 - 4 * A * B)
    lo, hi = math.sqrt(((R * R - C) - disc) / (2 * B)), math.sqrt(((R * R - C) + disc) / (2 * B))
    S = sz.feasible_ratios(load, motor, eta)
    assert len(S.intervals) == 1
    assert S.intervals[0][0] == pytest.approx(lo, rel=1e-9)
    assert S.intervals[0][1] == pytest.approx(hi, rel=1e-9)
    for N in (lo, hi, math.sqrt(lo * hi)):
        assert sz.check_drive(load, motor, N, eta).feasible
    for N in (lo * (1 - 1e-6), hi * (1 + 1e-6)):
        c = sz.check_drive(load, motor, N, eta)
        assert not c.feasible and c.failed == ("rms",)


def test_peak_and_speed_bounds_of_the_interval():
    """With a generous rating the peak torque sets the bounds: |a_k / N + b_k N| <= P on both halves; with a low
    speed limit, N <= w_max / max |q'|."""
    J_L, tau0, alpha, half, eta = 0.01, 0.0, 10.0, 0.5, 1.0
    Jm, P = 1e-5, 0.015
    load = bang_bang(J_L, tau0, alpha, half).joint(0)
    motor = sz.Motor("m", P, P, 9000.0, 10000.0, Jm, 1.0)  # rated = peak: RMS = peak for |q''| constant
    # J_m alpha N^2 - P N + J_L alpha = 0
    d = math.sqrt(P * P - 4 * Jm * alpha * J_L * alpha)
    lo, hi = (P - d) / (2 * Jm * alpha), (P + d) / (2 * Jm * alpha)
    S = sz.feasible_ratios(load, motor, eta)
    assert S.intervals[0] == pytest.approx((lo, hi), rel=1e-9)
    slow = sz.Motor("s", P, P, 900.0, 1000.0, Jm, 1.0, max_speed=400.0)
    S = sz.feasible_ratios(load, slow, eta)
    assert S.intervals[0][0] == pytest.approx(lo, rel=1e-9)
    assert S.intervals[0][1] == pytest.approx(400.0 / (alpha * half), rel=1e-12)
    c = sz.check_drive(load, slow, 400.0 / (alpha * half) * (1 + 1e-6), eta)
    assert c.failed == ("speed",)


def test_interval_agrees_with_a_dense_scan_on_a_real_arm():
    """The exact set against brute force: every ratio of a fine grid is feasible exactly when it lies in the
    set (away from the end points)."""
    from kinedyn.io.study import default_study
    from kinedyn.sizing.study import study_motions

    study = default_study()
    hist = [h for _, h in study_motions(study)]
    cyc = sz.duty_cycle(study.robot, hist, dwell=[0.3])
    motor = sz.Motor("m", 0.03, 0.08, 300.0, 420.0, 2e-5, 0.3, friction_torque=0.002, viscous_friction=1e-5)
    for j in range(3):
        load = cyc.joint(j)
        S = sz.feasible_ratios(load, motor, 0.85, 1e-6, safety=1.2)
        grid = np.geomspace(0.5, 2000, 3001)
        ok = feasible(margins(load, [motor], grid[None, :], 0.85, 1e-6), 1.2)[0]
        inside = np.array([N in S for N in grid])
        near_end = np.array([min((abs(N / e - 1) for iv in S.intervals for e in iv), default=1) < 1e-6 for N in grid])
        assert np.array_equal(ok[~near_end], inside[~near_end]), (j, S)
        assert inside.any() and not inside.all()


def test_envelope_curve_from_the_catalogue():
    J_L, alpha, half = 0.01, 10.0, 0.5
    load = bang_bang(J_L, 0.0, alpha, half).joint(0)
    # a curve that gives 0.05 N m up to 500 rad/s and falls to 0 at 1000
    motor = sz.Motor("c", 0.05, 0.05, 400.0, 1000.0, 1e-5, 1.0, curve=((0, 0.05), (500, 0.05), (1000, 0.0)))
    S = sz.feasible_ratios(load, motor, 1.0)
    grid = np.geomspace(1, 300, 4001)
    ok = feasible(margins(load, [motor], grid[None, :], 1.0), 1.0)[0]
    inside = np.array([N in S for N in grid])
    assert np.array_equal(ok, inside)
    assert not ok[-1]  # at high ratio the falling curve rules it out
    assert "envelope" in sz.check_drive(load, motor, grid[-1], 1.0).failed


# --- selection ---------------------------------------------------------------------------------------------

def three_joint_cycle():
    """Joint 1 fast and light, joint 2 slow and strong, joint 3 in between (histories, no robot)."""
    t = np.linspace(0.0, 1.0, 201)
    s = np.sin(np.pi * t)
    qd = np.stack([200 * s, 5 * s, 50 * s], axis=1)
    qdd = np.stack([200 * np.pi * np.cos(np.pi * t), 5 * np.pi * np.cos(np.pi * t), 50 * np.pi * np.cos(np.pi * t)],
                   axis=1)
    tau = np.stack([0.01 + 0 * t, 2.0 + 0 * t, 0.3 + 0 * t], axis=1)
    q = np.cumsum(qd, axis=0) * (t[1] - t[0])
    return sz.cycle_from_histories([(t, q, qd, qdd, tau)])


CRAFTED = [
    sz.Motor("fast", 0.02, 0.05, 300.0, 400.0, 0.0, 0.1),
    sz.Motor("strong", 2.5, 4.0, 8.0, 10.0, 0.0, 2.0),
    sz.Motor("medium", 0.4, 0.8, 60.0, 80.0, 0.0, 0.5),
]


def test_exactly_one_motor_fits_each_joint():
    sel = sz.select_drives(three_joint_cycle(), CRAFTED, ratios=[1.0], efficiency=1.0)
    assert sel.feasible
    assert [j.best.motor.name for j in sel.joints] == ["fast", "strong", "medium"]
    assert [j.feasible_count for j in sel.joints] == [1, 1, 1]
    assert all(j.best.ratio == 1.0 for j in sel.joints)


def test_no_fit_names_the_limiting_quantity():
    cyc = three_joint_cycle()
    sel = sz.select_drives(cyc, CRAFTED[:1], ratios=[1.0, 2.0], efficiency=1.0)
    j2 = sel.joints[1]
    assert j2.best is None and not sel.feasible
    (name, why), = j2.rejected
    assert name == "fast"
    # 2 N m through N = 2 is 1 N m of motor torque: the rated 0.02 rules it out at both ratios
    assert why.startswith("RMS torque 1 N m > rated 0.02 N m at every listed ratio in [1, 2]"), why
    # continuous ratios: the speed limit caps N at 400 / 200 = 2 for joint 1, its 0.01 N m needs N >= 5
    sel = sz.select_drives(cyc, [sz.Motor("tiny", 0.002, 0.004, 399.0, 400.0, 0.0, 0.1)], efficiency=1.0)
    why = sel.joints[0].rejected[0][1]
    assert why.startswith("no ratio satisfies all checks at once"), why
    assert "speed allows N in [1, 2]" in why and "RMS torque allows N in [5, 200]" in why
    # the envelope alone: a motor whose torque falls off early
    sel = sz.select_drives(cyc, [sz.Motor("soft", 0.001, 0.002, 300.0, 400.0, 0.0, 0.1)], efficiency=1.0)
    assert sel.joints[0].rejected[0][1].startswith("torque-speed envelope: operating points outside the envelope "
                                                   "at every ratio in [1, 200]")


def test_ties_follow_the_objective():
    cyc = three_joint_cycle()
    base = dict(rated_torque=0.4, peak_torque=0.8, rated_speed=60.0, no_load_speed=80.0, rotor_inertia=0.0)
    same_mass = [sz.Motor("dear", mass=0.5, price=90.0, **base), sz.Motor("cheap", mass=0.5, price=40.0, **base)]
    sel = sz.select_drives(cyc, same_mass, ratios=[1.0], efficiency=1.0, objective="mass", joints=[2])
    assert sel.joints[0].best.motor.name == "cheap"
    same_price = [sz.Motor("heavy", mass=0.9, price=40.0, **base), sz.Motor("light", mass=0.5, price=40.0, **base)]
    sel = sz.select_drives(cyc, same_price, ratios=[1.0], efficiency=1.0, objective="price", joints=[2])
    assert sel.joints[0].best.motor.name == "light"
    sel = sz.select_drives(cyc, same_price, ratios=[1.0], efficiency=1.0, objective="margin", joints=[2])
    assert sel.joints[0].best.motor.name == "light"  # equal margins: the lighter
    roomy = same_price + [sz.Motor("roomy", mass=5.0, price=99.0, **dict(base, rated_torque=0.6))]
    sel = sz.select_drives(cyc, roomy, ratios=[1.0], efficiency=1.0, objective="margin", joints=[2])
    assert sel.joints[0].best.motor.name == "roomy"
    sel = sz.select_drives(cyc, roomy, ratios=[1.0], efficiency=1.0, objective="mass", joints=[2])
    assert sel.joints[0].best.motor.name == "light"
    assert [r.motor.name for r in sel.joints[0].runners_up] == ["heavy", "roomy"]


def test_gearbox_catalogue_torque_limit():
    cyc = three_joint_cycle()
    motor = sz.Motor("strong", 2.5, 4.0, 80.0, 100.0, 0.0, 2.0)
    weak = sz.Gearbox("weak", 2.0, 1.0, max_torque=1.5, mass=0.1)
    sturdy = sz.Gearbox("sturdy", 2.0, 1.0, max_torque=3.0, mass=0.4)
    sel = sz.select_drives(cyc, [motor], gearboxes=[weak, sturdy], joints=[1])
    assert sel.joints[0].best.gearbox.name == "sturdy"
    assert sel.joints[0].best.mass == pytest.approx(2.4)
    c = sz.check_drive(cyc.joint(1), motor, 0.0, gearbox=weak)
    assert c.failed == ("gearbox",)


# --- searches --------------------------------------------------------------------------------------------

def arm_case():
    from kinedyn.io.study import default_study
    from kinedyn.sizing.study import study_motions

    study = default_study()
    hist = [h for _, h in study_motions(study)]
    motors = [sz.Motor("EX", 0.15, 0.5, 350.0, 470.0, 2e-5, 0.38)]
    cyc = sz.duty_cycle(study.robot, hist, dwell=[0.5])
    sel = sz.select_drives(cyc, motors, ratios=[20.0, 50.0], efficiency=0.9)
    assert sel.feasible
    return study.robot, hist, sel


def test_fastest_duration_is_feasible_and_one_percent_shorter_is_not():
    robot, hist, sel = arm_case()
    res = sz.fastest_scaling(robot, hist, sel.drives, dwell=[0.5])
    k = res.factor
    assert 0.02 < k < 1.0
    from kinedyn.sizing.search import _scaled

    def ok(f):  # recomputed from scratch: inverse dynamics of the scaled motion, every drive checked
        cyc = sz.duty_cycle(robot, _scaled(hist, f), dwell=[0.5])
        return all(sz.check_drive(cyc.joint(i), d.motor, d.ratio, d.efficiency).feasible
                   for i, d in enumerate(sel.drives))

    assert ok(k) and not ok(0.99 * k)
    assert all(c.feasible for c in res.checks) and not all(c.feasible for c in res.shorter_checks)
    assert res.durations[0] == pytest.approx(k * 1.0)


def test_fastest_reports_when_no_duration_works():
    robot, hist, sel = arm_case()
    weak = [d if i != 1 else sz.check_drive(sz.duty_cycle(robot, hist).joint(1), sz.Motor("w", 0.001, 0.5, 350.0,
                                                                                         470.0, 2e-5, 0.1), 20.0)
            for i, d in enumerate(sel.drives)]
    res = sz.fastest_scaling(robot, hist, weak, dwell=[0.5], k_max=20.0)
    assert res.factor is None and res.reason.startswith("no duration up to 20 x works: joint 2: RMS torque")
    assert "holding" in res.checks[1].failed  # holding a pose does not get easier with time


def test_largest_payload():
    robot, hist, sel = arm_case()
    res = sz.max_payload(robot, hist, sel.drives, np.arange(0, 1.01, 0.25), dwell=[0.5])
    assert res.mass is not None and 0 < res.mass < 1
    j = int(np.argmin([p if p is not None else np.inf for p in res.per_joint]))

    def ok(m):
        cyc = sz.duty_cycle(robot.with_payload(m), hist, dwell=[0.5])
        d = sel.drives[j]
        return sz.check_drive(cyc.joint(j), d.motor, d.ratio, d.efficiency).feasible

    assert ok(res.mass) and not ok(res.mass * (1 + 1e-4) + 1e-6)


def test_bad_arguments():
    cyc = three_joint_cycle()
    with pytest.raises(ValueError, match="objective"):
        sz.select_drives(cyc, CRAFTED, objective="colour")
    with pytest.raises(ValueError, match="empty"):
        sz.select_drives(cyc, [])
    with pytest.raises(ValueError, match="peak_torque"):
        sz.Motor("x", 1.0, 0.5, 10.0, 20.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="no_load_speed"):
        sz.Motor("x", 1.0, 2.0, 20.0, 20.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="dwell"):
        sz.duty_cycle(pendulum(), [sampled(cubic([0.0], [1.0], 1.0), 10)], dwell=[-1])
    t = np.linspace(0, 1, 11)
    moving = (t, t[:, None], np.ones((11, 1)), np.zeros((11, 1)), np.ones((11, 1)))
    with pytest.raises(ValueError, match="does not end at rest"):
        sz.cycle_from_histories([moving], dwell=1.0)


def test_fastest_search_does_not_assume_monotonicity():
    """A pendulum turning a full circle from hanging to hanging, then resting 4 s hanging (no holding torque).
    Slow, the RMS tends to m g L / sqrt(2) over the long move; fast, the inertia torques grow: the RMS need
    dips in between, so the given 4 s move is infeasible while faster ones are, and much faster ones are not."""
    m, L = 2.0, 0.5
    robot = pendulum(m, L)
    hist = [sampled(cubic([-math.pi / 2], [1.5 * math.pi], 4.0), 400)]
    motor = sz.Motor("direct", 4.62, 100.0, 900.0, 1000.0, 0.0, 1.0)  # the RMS need is least, 4.57 N m, near 0.6 x
    cyc = sz.duty_cycle(robot, hist, dwell=[4.0])
    given = sz.check_drive(cyc.joint(0), motor, 1.0)
    assert not given.feasible and given.failed == ("rms",)
    res = sz.fastest_scaling(robot, hist, [given], dwell=[4.0])
    k = res.factor
    from kinedyn.sizing.search import _scaled

    def ok(f):
        c = sz.duty_cycle(robot, _scaled(hist, f), dwell=[4.0])
        return sz.check_drive(c.joint(0), motor, 1.0).feasible

    assert 0.2 < k < 1.0 and ok(k) and not ok(0.99 * k)
    assert ok(math.sqrt(k)) and not ok(1.0)  # feasible between, and the given duration is not


def test_torque_speed_figure_shows_every_operating_point(tmp_path):
    from kinedyn.viz.figure import save_figure
    from kinedyn.viz.sizing import plot_torque_speed

    m, L = 2.0, 0.5
    cyc = sz.duty_cycle(pendulum(m, L), [sampled(cubic([0.8], [-0.5], 1.0), 100)], dwell=[0.5])
    motor = sz.Motor("m", 0.5, 1.5, 300.0, 400.0, 1e-4, 1.0)
    check = sz.check_drive(cyc.joint(0), motor, 30.0, 0.8)
    fig = plot_torque_speed(cyc.joint(0), check)
    ax = fig.axes[0]
    drive, brake = (ln for ln in ax.lines if ln.get_label() in ("motor drives", "load drives back"))
    assert len(drive.get_xdata()) + len(brake.get_xdata()) == cyc.t.size
    speed, torque, driving = sz.motor_torque(cyc.joint(0), motor, 30.0, 0.8)
    assert np.allclose(np.sort(drive.get_ydata()), np.sort(torque[driving]))
    assert len(brake.get_xdata()) > 0  # the pendulum lowering itself brakes
    path = save_figure(fig, tmp_path / "ts.png")
    assert Path(path).stat().st_size > 10_000


def test_exact_sets_match_a_dense_scan_on_random_cycles(rng):
    """Random histories (torque, speed, acceleration) and random motors with friction: the exact set and a
    brute-force scan of 4,000 ratios agree everywhere but within 1e-6 of an end point."""
    for _ in range(20):
        K = 60
        t = np.linspace(0.0, rng.uniform(0.5, 2.0), K)
        qd = rng.normal(0, 2, (K, 1)) * np.sin(np.pi * t / t[-1])[:, None]
        qdd = rng.normal(0, 10, (K, 1))
        tau = rng.normal(0, 1, (K, 1)) + rng.uniform(-1, 1)
        cyc = sz.cycle_from_histories([(t, np.zeros((K, 1)), qd, qdd, tau)])
        load = cyc.joint(0)
        rated = 10 ** rng.uniform(-2.5, -0.5)
        ws = rng.uniform(100, 500)
        motor = sz.Motor("r", rated, rated * rng.uniform(1.5, 4), ws, ws * rng.uniform(1.1, 1.6),
                         10 ** rng.uniform(-6, -4), 1.0, friction_torque=rated * rng.uniform(0, 0.1),
                         viscous_friction=rng.uniform(0, 1e-5))
        eta, s = rng.uniform(0.6, 1.0), rng.uniform(1.0, 1.5)
        S = sz.feasible_ratios(load, motor, eta, 1e-6, safety=s)
        grid = np.geomspace(1e-2, 1e4, 4000)
        ok = feasible(margins(load, [motor], grid[None, :], eta, 1e-6), s)[0]
        ends = np.array([e for iv in S.intervals for e in iv])
        far = np.ones(grid.size, dtype=bool) if ends.size == 0 else \
            np.min(np.abs(grid[:, None] / ends[None, :] - 1), axis=1) > 1e-6
        inside = np.array([N in S for N in grid])
        assert np.array_equal(ok[far], inside[far]), (S, motor)
        for a, b in S.intervals:  # the end points themselves pass
            assert sz.check_drive(load, motor, a, eta, 1e-6, s).feasible
            assert sz.check_drive(load, motor, b, eta, 1e-6, s).feasible
