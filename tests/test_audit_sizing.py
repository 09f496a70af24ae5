"""Audit: drive sizing against its documented formulas (docs/sizing.md) worked out here: the duty
cycle of an arm with every feature, the joint requirements as trapezoid integrals, every check of a
motor through a gearbox on random cycles, the choice of ratio and motor by brute force, and the
largest payload of an arm that already carries one."""

import math

import numpy as np
import pytest
from audit_arms import friction, mixed_arm

from kinedyn import Frame, Inertial, Link, Robot
from kinedyn import sizing as sz
from kinedyn.dynamics import gravity_torque, mass_matrix, rnea
from kinedyn.sizing.cycle import JointLoad
from kinedyn.sizing.drive import margins, normalized
from kinedyn.sizing.search import with_added_mass
from kinedyn.trajectory import cubic, quintic

G = 9.81


def _trapz(y, t):
    """Trapezoid integral over samples that may repeat an instant (where two parts of a cycle meet)."""
    return float(np.sum(np.diff(t) * (y[1:] + y[:-1]) / 2))


def _sampled(traj, steps=200):
    t = np.linspace(0.0, traj.duration, steps + 1)
    return (t, *traj.sample(t))


def test_duty_cycle_and_requirements_of_a_mixed_arm_by_hand(rng):
    robot = mixed_arm(rng, 4, "dh")
    bare = robot.replace(links=[lk.replace(motor_inertia=0.0) for lk in robot.links])
    q0, q1, q2 = rng.uniform(-1.5, 1.5, (3, 4))
    motions = [_sampled(quintic(q0, q1, 0.8)), _sampled(cubic(q1, q2, 1.1), 150)]
    dwell = [0.4, 0.25]
    cyc = sz.duty_cycle(robot, motions, dwell=dwell)
    # the cycle by hand: motion, hold at its end pose (its gravity torque), motion, hold
    t, q, qd, qdd, tau = [], [], [], [], []
    t0 = 0.0
    for (tm, qm, qdm, qddm), d in zip(motions, dwell, strict=True):
        hold = gravity_torque(bare, qm[-1])
        t += [tm + t0, [t0 + tm[-1], t0 + tm[-1] + d]]
        q += [qm, [qm[-1]] * 2]
        qd += [qdm, np.zeros((2, 4))]
        qdd += [qddm, np.zeros((2, 4))]
        tau += [rnea(bare, qm, qdm, qddm), [hold, hold]]  # rotors out, friction in
        t0 += tm[-1] + d
    t, q, qd, qdd, tau = (np.concatenate(x) for x in (t, q, qd, qdd, tau))
    np.testing.assert_allclose(cyc.t, t, atol=1e-12)
    np.testing.assert_allclose(cyc.tau, tau, rtol=0, atol=1e-12 * (1 + np.abs(tau).max()))
    np.testing.assert_allclose(cyc.tau[:201] - rnea(robot, *motions[0][1:]),
                               -np.array([lk.motor_inertia * lk.gear_ratio**2 for lk in robot.links])
                               * motions[0][3], atol=1e-10)
    assert np.abs(friction(robot, motions[0][2])).max() > 0.05  # the friction really is in the load
    np.testing.assert_allclose(cyc.hold_tau, [gravity_torque(bare, m[1][-1]) for m in motions], atol=1e-12)
    np.testing.assert_allclose(cyc.load_inertia, np.diagonal(mass_matrix(bare, q), axis1=1, axis2=2).max(axis=0),
                               rtol=1e-12)
    r = sz.requirements(cyc)
    T = t[-1]
    assert r.duration == pytest.approx(T, rel=1e-12)
    for j in range(4):
        P = tau[:, j] * qd[:, j]
        assert r.rms_torque[j] == pytest.approx(math.sqrt(_trapz(tau[:, j] ** 2, t) / T), rel=1e-12)
        motion_sq = sum(_trapz(rnea(bare, *m[1:])[:, j] ** 2, m[0]) for m in motions)
        assert r.rms_motion[j] == pytest.approx(math.sqrt(motion_sq / (0.8 + 1.1)), rel=1e-12)
        k = int(np.argmax(np.abs(tau[:, j])))
        assert (r.peak_torque[j], r.peak_torque_t[j]) == (abs(tau[k, j]), t[k])
        assert r.holding_torque[j] == pytest.approx(np.abs(cyc.hold_tau[:, j]).max(), rel=1e-15)
        assert r.continuous_torque[j] == max(r.rms_torque[j], r.holding_torque[j])
        assert r.peak_speed[j] == np.abs(qd[:, j]).max() and r.peak_acceleration[j] == np.abs(qdd[:, j]).max()
        assert r.peak_power[j] == pytest.approx(np.abs(P).max(), rel=1e-15)
        assert r.energy[j] == pytest.approx(_trapz(np.maximum(P, 0), t), rel=1e-12, abs=1e-15)
        assert r.regenerated[j] == pytest.approx(_trapz(np.maximum(-P, 0), t), rel=1e-12, abs=1e-15)
        assert r.mean_power[j] == pytest.approx(r.energy[j] / T, rel=1e-12, abs=1e-15)
        assert r.gravity_motion[j] == pytest.approx(np.abs(gravity_torque(bare, q)[:, j]).max(), rel=1e-12)


def _motor_torque(tau, qd, qdd, N, eta, J, Tf, Bm):
    """docs/sizing.md: tau / (N eta) while the motor drives (tau q' >= 0), tau eta / N while the load
    drives back, plus (J_m + J_g) N q'' + T_f sign(q') + B_m N q'."""
    load = np.where(tau * qd >= 0, tau / (N * eta), tau * eta / N)
    return load + J * N * qdd + Tf * np.sign(qd) + Bm * N * qd


def _random_cycle(rng, K=60):
    t = np.cumsum(rng.uniform(0.005, 0.03, K))
    t -= t[0]
    qd = rng.normal(0, 2, K) * (rng.uniform(size=K) > 0.1)
    qdd = rng.normal(0, 20, K)
    tau = rng.normal(0.5, 2, K)
    hold = np.abs(rng.normal(0, 1.5, 2))  # two rest poses' holding torques
    cyc = sz.cycle_from_histories([(t, np.zeros((K, 1)), qd[:, None], qdd[:, None], tau[:, None])])
    return JointLoad(tau=tau, qd=qd, qdd=qdd, weights=cyc.weights, hold=hold, revolute=True, load_inertia=0.3), t


@pytest.mark.parametrize("seed", range(8))
def test_every_drive_check_against_the_documented_formulas(seed):
    rng = np.random.default_rng(seed)
    load, t = _random_cycle(rng)
    curve = None if seed % 2 else ((0.0, 0.6), (200.0, 0.5), (350.0, 0.2), (420.0, 0.0))
    motor = sz.Motor("M", rated_torque=rng.uniform(0.05, 0.3), peak_torque=rng.uniform(0.3, 0.8), rated_speed=300.0,
                     no_load_speed=420.0, rotor_inertia=rng.uniform(1e-5, 1e-4), mass=1.0,
                     friction_torque=rng.uniform(0, 0.01), viscous_friction=rng.uniform(0, 1e-4),
                     max_speed=None if seed % 3 else 380.0, curve=curve)
    eta, Jg, s = rng.uniform(0.6, 1.0), rng.uniform(0, 5e-5), rng.uniform(1.0, 1.5)
    gmax = rng.uniform(2, 8)
    for N in np.geomspace(3, 120, 9):
        T = _motor_torque(load.tau, load.qd, load.qdd, N, eta, motor.rotor_inertia + Jg, motor.friction_torque,
                          motor.viscous_friction)
        rms = math.sqrt(_trapz(T**2, t) / t[-1])
        hold = load.hold.max() / (N * eta)
        w = np.abs(N * load.qd)
        if curve is None:
            env = motor.rated_torque * (420.0 - w) / (420.0 - 300.0)
        else:
            env = np.interp(w, [c[0] for c in curve], [c[1] for c in curve], right=0.0)
        want = {"rms": motor.rated_torque / rms, "holding": motor.rated_torque / hold,
                "peak": motor.peak_torque / np.abs(T).max(), "envelope": np.min(env / np.abs(T)),
                "speed": (380.0 if seed % 3 == 0 else 420.0) / w.max(), "gearbox": gmax / np.abs(load.tau).max()}
        box = sz.Gearbox("G", N, eta, gmax, Jg, 0.5)
        c = sz.check_drive(load, motor, 0.0, safety=s, gearbox=box)
        for k, v in want.items():
            assert c.margins[k] == pytest.approx(v, rel=1e-12), k
        assert c.margins["thermal"] == pytest.approx(want["rms"] ** 2, rel=1e-12)
        assert c.rms_torque == pytest.approx(rms, rel=1e-12) and c.peak_torque == pytest.approx(np.abs(T).max())
        assert c.peak_speed == pytest.approx(w.max(), rel=1e-15)
        assert c.inertia_ratio == pytest.approx((0.3 / N**2 + Jg) / motor.rotor_inertia, rel=1e-12)
        ok = all(want[k] >= s for k in ("rms", "holding", "peak", "envelope", "gearbox")) and want["speed"] >= 1
        assert c.feasible == ok
        assert set(c.failed) == {k for k in want if want[k] < (1.0 if k == "speed" else s)}
        assert c.margin == pytest.approx(min([want[k] / s for k in want if k != "speed"] + [want["speed"]]), rel=1e-12)


def _cycle_of_a_mixed_arm(rng):
    robot = mixed_arm(rng, 3, "mdh", prismatic=0.0)
    q0, qf = rng.uniform(-1, 1, (2, 3))
    return sz.duty_cycle(robot, [_sampled(quintic(q0, qf, 1.2))], dwell=[0.5])


def test_the_chosen_ratio_has_the_most_room_and_the_chosen_motor_is_the_lightest_that_fits(rng):
    cyc = _cycle_of_a_mixed_arm(rng)
    need = sz.requirements(cyc)
    motors = [sz.Motor(f"M{i}", rated_torque=r, peak_torque=3 * r, rated_speed=300.0, no_load_speed=450.0,
                       rotor_inertia=j, mass=m)
              for i, (r, j, m) in enumerate([(0.02, 5e-6, 0.2), (0.05, 1e-5, 0.4), (0.1, 2e-5, 0.7),
                                             (0.3, 6e-5, 1.5), (1.0, 2e-4, 3.0)])]
    ratios = [5, 10, 20, 30, 50, 80, 100, 160]
    sel = sz.select_drives(cyc, motors, ratios=ratios, efficiency=0.85, safety=1.2, objective="mass")
    cont = sz.select_drives(cyc, motors, efficiency=0.85, safety=1.2, objective="mass")
    for i in range(3):
        load = cyc.joint(i)
        # by brute force: every motor at every listed ratio
        checks = [sz.check_drive(load, m, N, 0.85, 0.0, 1.2) for m in motors for N in ratios]
        fits = [(c.mass, -c.margin, c.motor.name, c.ratio) for c in checks if c.feasible]
        assert fits, f"joint {i + 1}: the catalogue should fit ({need.continuous_torque[i]:.3g} N m needed)"
        mass, neg_margin, name, N = min(fits)
        best = sel.joints[i].best
        assert (best.motor.name, best.ratio) == (name, N)
        assert best.margin == pytest.approx(-neg_margin, rel=1e-12)
        # continuous ratios: the lightest motor with any feasible ratio, at the ratio with the most room
        grid = np.geomspace(1.0, 200.0, 601)
        room = normalized(margins(load, motors, grid[None, :], 0.85, 0.0), 1.2)  # (motors, ratios)
        light = min((k for k in range(len(motors)) if room[k].max() >= 1), key=lambda k: motors[k].mass)
        cb = cont.joints[i].best
        assert cb.motor.name == motors[light].name
        assert cb.margin >= room[light].max() - 1e-6
        assert cb.ratio in cont.joints[i].interval


def _pendulum_with_a_payload(m_link=1.0, L=0.5, m_payload=1.0):
    """A horizontal-axis pendulum: a point mass m_link at L on the link, and the robot's own payload, a
    point mass m_payload at the tool point, 2 L out."""
    link = Link(alpha=math.pi / 2, inertial=Inertial(m_link, (L, 0.0, 0.0), np.zeros((3, 3))))
    robot = Robot([link], tool=Frame.from_xyz_rpy([2 * L, 0.0, 0.0]), gravity=(0.0, 0.0, -G), name="pendulum")
    return robot.with_payload(m_payload)


def test_the_largest_payload_comes_on_top_of_the_payload_the_robot_carries():
    """Holding the rod horizontal at the end of a slow move needs g (m_link L + (m_payload + x) 2 L) / N of
    the motor; with rated torque R the extra payload x the drive carries is R N / (2 g L) - m_link / 2 -
    m_payload. It used to be taken instead of the robot's own payload (R N / (2 g L) - m_link / 2)."""
    m_link, L, m_pay, N, R = 1.0, 0.5, 1.0, 20.0, 1.5
    robot = _pendulum_with_a_payload(m_link, L, m_pay)
    motion = _sampled(cubic([-0.6], [0.0], 20.0), 400)  # slow: holding, not the move, binds
    cyc = sz.duty_cycle(robot, [motion], dwell=[1.0])
    motor = sz.Motor("M", rated_torque=R, peak_torque=10 * R, rated_speed=300.0, no_load_speed=400.0,
                     rotor_inertia=1e-6, mass=1.0)
    drive = sz.check_drive(cyc.joint(0), motor, N, 1.0)
    assert drive.feasible and drive.limiting == "holding"
    res = sz.max_payload(robot, [motion], [drive], np.arange(0.0, 3.01, 0.25), dwell=[1.0])
    expected = R * N / (2 * G * L) - m_link / 2 - m_pay
    assert res.per_joint[0] == pytest.approx(expected, rel=1e-5)
    assert res.mass == res.per_joint[0]
    # the grid's verdicts: mass 0 is the robot as it is, and each mass adds to its payload
    np.testing.assert_array_equal(res.feasible[:, 0], np.arange(0.0, 3.01, 0.25) <= expected)


def test_an_added_mass_is_one_more_rigid_body_at_the_tool_point(rng):
    """Inverse dynamics is linear in the bodies' inertial parameters, so the arm with its payload and a point
    mass at the tool combined (with_added_mass) has tau = tau(payload) + tau(point mass) - tau(neither)."""
    robot = mixed_arm(rng, 4, "mdh")
    q, qd, qdd = rng.uniform(-2, 2, (3, 5, 4))
    both = with_added_mass(robot, 0.8)
    assert both.payload.mass == pytest.approx(robot.payload.mass + 0.8, rel=1e-15)
    parts = [rnea(r, q, qd, qdd) for r in (robot, robot.with_payload(0.8), robot.replace(payload=None))]
    np.testing.assert_allclose(rnea(both, q, qd, qdd), parts[0] + parts[1] - parts[2], atol=1e-10)
    assert with_added_mass(robot, 0.0) is robot
    plain = robot.replace(payload=None)
    np.testing.assert_allclose(rnea(with_added_mass(plain, 0.8), q, qd, qdd), parts[1], atol=1e-12)


@pytest.mark.parametrize("objective", ["mass", "price", "margin"])
def test_gearbox_choice_is_the_objectives_best_pairing_by_brute_force(rng, objective):
    """docs/sizing.md: every feasible motor + gearbox ranked by the objective, ties to the next criterion
    (mass -> margin, price, name; price -> mass, margin, name; margin -> mass, price, name)."""
    cyc = _cycle_of_a_mixed_arm(rng)
    motors = [sz.Motor(f"M{i}", rated_torque=r, peak_torque=3 * r, rated_speed=300.0, no_load_speed=450.0,
                       rotor_inertia=j, mass=m, price=p)
              for i, (r, j, m, p) in enumerate([(0.05, 1e-5, 0.4, 90.0), (0.1, 2e-5, 0.7, 60.0),
                                                (0.3, 6e-5, 1.5, 80.0), (1.0, 2e-4, 3.0, 200.0)])]
    boxes = [sz.Gearbox(f"G{k}", N, eta, tmax, Jg, mass, price)
             for k, (N, eta, tmax, Jg, mass, price) in enumerate([(10, 0.95, 50, 1e-6, 0.2, 30.0),
                                                                  (30, 0.85, 80, 2e-6, 0.4, 20.0),
                                                                  (60, 0.8, 120, 3e-6, 0.9, 45.0),
                                                                  (120, 0.7, 200, 5e-6, 1.4, 25.0)])]
    sel = sz.select_drives(cyc, motors, gearboxes=boxes, safety=1.3, objective=objective)
    for i in range(cyc.n):
        load = cyc.joint(i)
        checks = [sz.check_drive(load, m, 0.0, safety=1.3, gearbox=g) for m in motors for g in boxes]
        ok = [c for c in checks if c.feasible]
        assert ok, f"joint {i + 1}: no pairing fits"

        def key(c):
            mass, margin, price = c.motor.mass + c.gearbox.mass, -c.margin, c.motor.price + c.gearbox.price
            return {"mass": (mass, margin, price), "price": (price, mass, margin),
                    "margin": (margin, mass, price)}[objective] + (c.motor.name,)

        best = min(ok, key=key)
        got = sel.joints[i].best
        assert (got.motor.name, got.gearbox.name) == (best.motor.name, best.gearbox.name)
        assert got.margin == pytest.approx(best.margin, rel=1e-12)
        assert sel.joints[i].feasible_count == len({c.motor.name for c in ok})


def test_the_fastest_search_retimes_the_load_exactly(rng):
    """fastest_scaling does not re-run the dynamics at each factor k: tau = c0 + c1 / k + c2 / k^2 from three
    runs. On an arm with viscous and Coulomb friction, rotors and a payload, that load equals the duty cycle of
    the motions played k times slower (holds kept), sample by sample."""
    from kinedyn.sizing.search import _Retimed

    robot = mixed_arm(rng, 3, "dh")
    q0, q1, q2 = rng.uniform(-1, 1, (3, 3))
    motions = [_sampled(quintic(q0, q1, 0.8), 100), _sampled(cubic(q1, q2, 1.1), 100)]
    model = _Retimed(robot, motions, [0.3, 0.2], None)
    for k in (0.3, 1.0, 1.9, 5.0):
        slow = [(t * k, q, qd / k, qdd / k**2) for t, q, qd, qdd in motions]
        cyc = sz.duty_cycle(robot, slow, dwell=[0.3, 0.2])
        for i in range(3):
            got, want = model.load(i, k), cyc.joint(i)
            np.testing.assert_allclose(got.tau, want.tau, rtol=0, atol=1e-11 * (1 + np.abs(want.tau).max()))
            np.testing.assert_allclose(got.weights, want.weights, rtol=1e-13)
            np.testing.assert_allclose(got.qd, want.qd, rtol=1e-13, atol=1e-15)
            np.testing.assert_allclose(got.qdd, want.qdd, rtol=1e-13, atol=1e-15)
