"""Audit 3: the numbers of the report's own study (``kinedyn analyze`` with no study file: the RRR arm,
L = (1, 3, 3), 0.05 kg isotropic rods, a rest-to-rest cubic of 1 s from (1.3, 1.3, 1.3) to (2, 2.5, 2.5)),
recomputed from scratch: the hand from the closed form of DESIGN.md section 5 and from DH matrices written
here, the four IK solutions from the formulas of erratum 5, the cubic from its formula, and the
torques from a Lagrangian derived here with sympy from the rods' energies (no kinedyn code in it). Each
erratum the report claims (DESIGN.md section 6) is then checked to say what it says, and the report's
results (``data/results.json``: the record ``compute_study`` makes) to hold those numbers."""

from __future__ import annotations

import functools
import math
import re

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import quad
from scipy.optimize import minimize_scalar

PI = math.pi
MASS = 0.05
G_ACC = 9.81
START, END = (1.3, 1.3, 1.3), (2.0, 2.5, 2.5)


# -- the arm, written here ---------------------------------------------------------------------------
def hand(q, L=(1.0, 3.0, 3.0)):
    """DESIGN.md section 5: x = -c1 (L2 s2 + L3 s23), y = -s1 (...), z = L1 + L2 c2 + L3 c23."""
    q1, q2, q3 = q
    r = L[1] * math.sin(q2) + L[2] * math.sin(q2 + q3)
    return np.array([-math.cos(q1) * r, -math.sin(q1) * r, L[0] + L[1] * math.cos(q2) + L[2] * math.cos(q2 + q3)])


def mdh(alpha, a, d, theta):
    """Craig's T = Rx(alpha) Tx(a) Rz(theta) Tz(d), written out."""
    ca, sa, ct, st = math.cos(alpha), math.sin(alpha), math.cos(theta), math.sin(theta)
    return np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]])


def table_hand(rows, q):
    T = np.eye(4)
    for (alpha, a, d, offset), qi in zip(rows, list(q) + [0.0], strict=True):
        T = T @ mdh(alpha, a, d, qi + offset)
    return T[:3, 3]


def table1(L):
    """The report's table 1 (right), with its tool row."""
    return [(0, 0, L[0], 0), (PI / 2, 0, 0, PI / 2), (0, L[1], 0, 0), (0, L[2], 0, 0)]


def matlab_table(L):
    """Its MATLAB code: d = L1 on joint 2 (alpha = pi/2) instead of joint 1 (erratum 1)."""
    return [(0, 0, 0, 0), (PI / 2, 0, L[0], PI / 2), (0, L[1], 0, 0), (0, L[2], 0, 0)]


def wrapped(x):
    return (np.asarray(x) + PI) % (2 * PI) - PI


def ik(p, L=(1.0, 3.0, 3.0)):
    """Erratum 5's formulas, both shoulders (atan2(y, x) and atan2(-y, -x), erratum 3) and both elbows."""
    x, y, z = p
    c3 = (x * x + y * y + (z - L[0]) ** 2 - L[1] ** 2 - L[2] ** 2) / (2 * L[1] * L[2])
    out = []
    for q1 in (math.atan2(y, x), math.atan2(-y, -x)):
        for q3 in (math.acos(c3), -math.acos(c3)):
            u, w = -(x * math.cos(q1) + y * math.sin(q1)), z - L[0]
            q2 = math.atan2(u, w) - math.atan2(L[2] * math.sin(q3), L[1] + L[2] * math.cos(q3))
            out.append(wrapped([q1, q2, q3]))
    return out


# -- the Lagrangian, derived here -----------------------------------------------------------------------
@functools.cache
def symbolic_lagrangian():
    """M(q), V(q, qd) = C(q, qd) qd and G(q) of the three rods by Lagrange's equations, as sympy expressions
    in q, qd and the symbols L1..L3, m1..m3, g. Each rod of mass m has its centre mid-way between its ends
    (pedestal foot to top, shoulder to elbow, elbow to hand, the ends from the closed form) and the
    isotropic inertia m L^2/12 about every axis, so its rotational energy is (m L^2/24) |w|^2 with
    |w1|^2 = q1'^2, |w2|^2 = q1'^2 + q2'^2 (axis 2 is horizontal, at right angles to axis 1) and
    |w3|^2 = q1'^2 + (q2' + q3')^2. The kinetic energy is qd^T M qd / 2, so M = sum m J^T J + the
    rotational part; V follows from the Christoffel symbols of M, G = dU/dq."""
    L, m, g = sp.symbols("L1:4", positive=True), sp.symbols("m1:4", positive=True), sp.Symbol("g", positive=True)
    q, qd = sp.symbols("q1:4"), sp.symbols("qd1:4")
    c1, s1 = sp.cos(q[0]), sp.sin(q[0])
    shoulder = sp.Matrix([0, 0, L[0]])
    elbow = shoulder + L[1] * sp.Matrix([-c1 * sp.sin(q[1]), -s1 * sp.sin(q[1]), sp.cos(q[1])])
    tip = elbow + L[2] * sp.Matrix([-c1 * sp.sin(q[1] + q[2]), -s1 * sp.sin(q[1] + q[2]), sp.cos(q[1] + q[2])])
    coms = [shoulder / 2, (shoulder + elbow) / 2, (elbow + tip) / 2]
    W = [sp.diag(1, 0, 0), sp.diag(1, 1, 0), sp.Matrix([[1, 0, 0], [0, 1, 1], [0, 1, 1]])]  # |w_k|^2 = qd^T W qd
    M = sp.zeros(3, 3)
    for k, c in enumerate(coms):
        J = c.jacobian(q)
        M += m[k] * (J.T * J) + m[k] * L[k] ** 2 / 12 * W[k]
    M = M.applyfunc(sp.expand)
    U = sum(m[k] * g * c[2] for k, c in enumerate(coms))
    G = [sp.expand(sp.diff(U, q[i])) for i in range(3)]
    V = [sp.expand(sum((sp.diff(M[i, j], q[k]) - sp.diff(M[j, k], q[i]) / 2) * qd[j] * qd[k]
                       for j in range(3) for k in range(3))) for i in range(3)]
    return M, V, G, (q, qd, L, m, g)


def lagrangian_dynamics():
    """tau(q, qd, qdd, L) = M qdd + V + G and M(q, L) of :func:`symbolic_lagrangian` with the report's
    masses and g, as numpy functions of states (..., 3)."""
    M, V, G, (q, qd, L, m, g) = symbolic_lagrangian()
    values = {**dict.fromkeys(m, MASS), g: G_ACC}
    qdd = sp.symbols("qdd1:4")
    tau = [(sum(M[i, j] * qdd[j] for j in range(3)) + V[i] + G[i]).subs(values) for i in range(3)]
    tau_f = sp.lambdify((q, qd, qdd, L), tau, "numpy")
    M_f = sp.lambdify((q, L), M.subs(values), "numpy")

    def tau_of(a, b, c, lengths=(1.0, 3.0, 3.0)):
        """tau at states (..., 3)."""
        a, b, c = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (a, b, c)))
        out = tau_f(np.moveaxis(a, -1, 0), np.moveaxis(b, -1, 0), np.moveaxis(c, -1, 0), lengths)
        return np.stack([np.broadcast_to(x, a.shape[:-1]) for x in out], axis=-1)

    return tau_of, lambda a, lengths=(1.0, 3.0, 3.0): np.array(M_f(a, lengths), dtype=float)


def cubic(q0, qf, t, T=1.0):
    """Rest-to-rest cubic q0 + 3 d (t/T)^2 - 2 d (t/T)^3 and its rates; its coefficients (a0, a1, a2, a3)."""
    d = qf - q0
    a2, a3 = 3 * d / T**2, -2 * d / T**3
    t = np.asarray(t, dtype=float)[..., None]
    return q0 + a2 * t**2 + a3 * t**3, 2 * a2 * t + 3 * a3 * t**2, 2 * a2 + 6 * a3 * t, (q0, 0 * d, a2, a3)


@pytest.fixture(scope="module")
def dyn():
    return lagrangian_dynamics()


@pytest.fixture(scope="module")
def study():
    """The report's study as ``kinedyn analyze`` runs it with no study file, and the record it writes."""
    import json

    from kinedyn.planning.study import default_study
    from kinedyn.report.compute import compute_study
    from kinedyn.report.writer import results_dict

    s = default_study()
    assert s.is_report_study
    data = compute_study(s)
    return json.loads(json.dumps(results_dict(s, data), allow_nan=False))


def front_down(p):
    """The branch the report chose: the waist toward the point (atan2(y, x)), the elbow angle positive."""
    return ik(p)[0]


# -- the tests ----------------------------------------------------------------------------------------------
def test_the_closed_form_hand_is_the_dh_table_and_every_ik_answer_reaches(rng):
    for q in rng.uniform(-PI, PI, (20, 3)):
        np.testing.assert_allclose(table_hand(table1((1.0, 3.0, 3.0)), q), hand(q), atol=1e-12)
    for p in (START, END, (0.0, 2.0, 3.0)):
        sols = ik(p)
        assert len({tuple(np.round(s, 9)) for s in sols}) == 4  # erratum 3: four, not two
        for s in sols:
            np.testing.assert_allclose(hand(s), p, atol=1e-12)


def test_erratum_1_the_matlab_table_puts_the_hand_at_0_minus_1_3(study):
    L = (1.0, 1.5, 1.5)
    np.testing.assert_allclose(table_hand(matlab_table(L), np.zeros(3)), [0, -1, 3], atol=1e-12)
    np.testing.assert_allclose(table_hand(table1(L), np.zeros(3)), [0, 0, 4], atol=1e-12)
    e = study["errata"]["matlab_d_on_joint2"]
    assert e["lengths"] == list(L)
    np.testing.assert_allclose(e["matlab_hand"], [0, -1, 3], atol=1e-12)
    np.testing.assert_allclose(e["hand"], [0, 0, 4], atol=1e-12)


def test_errata_3_and_5_joint_angles_and_four_solutions(study):
    q0, qf = front_down(START), front_down(END)
    # the numbers erratum 5 prints
    np.testing.assert_allclose(q0, [0.7854, -2.6642, 2.5102], atol=5e-5)
    np.testing.assert_allclose(qf, [0.8961, -2.0733, 1.8813], atol=5e-5)
    e = study["errata"]
    assert e["solution_count"] == [4, 4]
    start, end = e["theta2"]["points"]
    for point, target, ours, report_theta2 in ((start, START, q0, PI), (end, END, qf, -PI / 2)):
        assert point["target"] == list(target) and point["branch"] == "front-down"
        np.testing.assert_allclose(point["q"], ours, atol=1e-12)
        assert point["report_theta2"] == round(report_theta2, 4)
        # the report's angles, as it prints them (4 decimals), miss the target by this much
        report_q = [round(ours[0], 4), round(report_theta2, 4), round(ours[2], 4)]
        assert point["report_q"] == report_q
        np.testing.assert_allclose(point["report_hand"], hand(report_q), atol=1e-12)
        assert point["report_miss"] == pytest.approx(np.linalg.norm(hand(report_q) - target), abs=1e-12)
        assert point["report_miss"] > 0.8
    # the IK tables of the report's two points: all four answers, each reaching
    for table, target in zip(study["ik"], (START, END), strict=True):
        got = sorted(tuple(np.round(wrapped(r["q"]), 9)) for r in table["solutions"] if r["valid"])
        assert got == sorted(tuple(np.round(s, 9)) for s in ik(target))


def test_erratum_4_dividing_by_c1_at_x_0(study):
    e = study["errata"]["x_over_c1"]
    assert e["target"] == [0.0, 2.0, 3.0] and e["r"] == 2.0
    assert abs(e["c1"]) < 1e-15 and e["x_over_c1"] == pytest.approx(0.0, abs=1e-15)  # not r = 2
    sols = [r["q"] for r in e["ik"]["solutions"] if r["valid"]]
    assert len(sols) == 4
    for q in sols:
        np.testing.assert_allclose(hand(q), e["target"], atol=1e-12)


def test_erratum_5_the_joint_2_cubic(study):
    q0, qf = front_down(START), front_down(END)
    *_, (a0, a1, a2, a3) = cubic(q0, qf, 0.0)
    np.testing.assert_allclose([a0[1], a2[1], a3[1]], [-2.6642, 1.7726, -1.1817], atol=5e-5)
    ours = np.array(study["errata"]["coefficients"]["ours"])
    np.testing.assert_allclose(ours, np.column_stack([a0, a1, a2, a3]), atol=1e-12)
    # the report's joints 1 and 3 are right (to its 4 decimals); its joint 2 is not
    report = np.array(study["errata"]["coefficients"]["report"])
    np.testing.assert_allclose(report[[0, 2]], ours[[0, 2]], atol=5e-5)
    assert np.max(np.abs(report[1] - ours[1])) > 1


def test_erratum_6_the_mass_matrix_is_the_lagrangians_symmetric_and_positive(study, dyn):
    _, M_of = dyn
    e = study["errata"]["mass_matrix"]
    M = M_of(np.array(e["q"]))
    np.testing.assert_allclose(M, M.T, atol=1e-15)
    np.testing.assert_allclose(e["ours"], M, rtol=0, atol=1e-12)
    assert e["asymmetry"] <= 1e-15
    assert e["min_eig"] == pytest.approx(np.min(np.linalg.eigvalsh(M)), abs=1e-12) and e["min_eig"] > 0
    assert e["report_M23"] != pytest.approx(e["report_M32"], abs=1e-3)  # the report's is not symmetric


def test_the_motion_torques_and_requirements_are_the_lagrangians_along_the_cubic(study, dyn):
    tau_of, _ = dyn
    m = study["motions"][0]
    q0, qf = front_down(START), front_down(END)
    t = np.array(m["t"])
    np.testing.assert_allclose(t, np.linspace(0, 1, 101), atol=1e-12)
    q, qd, qdd, _ = cubic(q0, qf, t)
    np.testing.assert_allclose(m["q"], q, atol=1e-12)
    np.testing.assert_allclose(m["qd"], qd, atol=1e-12)
    np.testing.assert_allclose(m["qdd"], qdd, atol=1e-12)
    np.testing.assert_allclose(m["hand"], [hand(x) for x in q], atol=1e-12)
    tau = tau_of(q, qd, qdd)
    np.testing.assert_allclose(m["torque"]["total"], tau, rtol=0, atol=1e-12)
    req = study["requirements"]
    np.testing.assert_allclose(req["peak_torque"], np.max(np.abs(tau), axis=0), atol=1e-12)
    np.testing.assert_allclose(req["peak_power"], np.max(np.abs(tau * qd), axis=0), atol=1e-12)
    np.testing.assert_allclose(req["peak_speed"], np.abs(qf - q0) * 1.5, atol=1e-12)  # 1.5 d / T at t = T/2
    trapezoid = np.sqrt(np.sum(np.diff(t)[:, None] * (tau[1:] ** 2 + tau[:-1] ** 2) / 2, axis=0))
    np.testing.assert_allclose(req["rms_torque"], trapezoid, rtol=1e-12)
    # against the continuous motion: the RMS integral and the peaks between the samples
    def tau_at(s):
        a, b, c, _ = cubic(q0, qf, s)
        return tau_of(a, b, c)

    dense = np.linspace(0, 1, 2001)
    tau_dense = np.abs(tau_at(dense))
    for j in range(3):
        exact = math.sqrt(quad(lambda s, j=j: tau_at(s)[j] ** 2, 0, 1, epsabs=1e-13)[0])
        assert req["rms_torque"][j] == pytest.approx(exact, rel=2e-4)  # the trapezoid rule at dt = 0.01 s
        k = int(np.argmax(tau_dense[:, j]))
        peak = -minimize_scalar(lambda s, j=j: -abs(tau_at(s)[j]), method="bounded", options={"xatol": 1e-12},
                                bounds=(dense[max(k - 1, 0)], dense[min(k + 1, 2000)])).fun
        assert req["peak_torque"][j] == pytest.approx(peak, rel=1e-3)


def test_erratum_7_torques_with_the_scripts_lengths_on_the_corrected_motion(study, dyn):
    tau_of, _ = dyn
    q0, qf = front_down(START), front_down(END)
    q, qd, qdd, _ = cubic(q0, qf, np.array(study["motions"][0]["t"]))
    e = study["errata"]["torque_lengths"]
    for key, lengths in (("peak_wrong", (1.0, 1.0, 1.0)), ("peak_right", (1.0, 3.0, 3.0))):
        tau = tau_of(q, qd, qdd, lengths)
        np.testing.assert_allclose(e[key], np.max(np.abs(tau), axis=0), rtol=0, atol=1e-12, err_msg=key)


def test_erratum_8_reach_boundary_and_waist_axis(rng):
    """|c3| > 1 is out of reach, |c3| = 1 the stretched boundary, r = 0 leaves theta1 free: the geometry
    worked out here against what kinedyn's IK of the report's arm says."""
    import kinedyn as kd

    robot = kd.rrr()
    p = (0.0, 5.0, 4.5)
    reach = math.dist(p, (0, 0, 1))  # from the shoulder
    c3 = (reach**2 - 18) / 18
    assert c3 > 1
    far = kd.ik(robot, p)
    assert not far.reachable and f"out of reach by {reach - 6:.4f} m: {reach:.3f} m from the shoulder" in far.reason
    stretched = hand((0.3, -1.1, 0.0))  # q3 = 0: c3 = 1
    res = kd.ik(robot, stretched)
    assert res.reachable and res.boundary and "stretched" in res.reason
    for q in res.q:
        np.testing.assert_allclose(hand(q), stretched, atol=1e-9)
        assert abs(wrapped(q[2])) < 1e-6
    top = (0.0, 0.0, 4.0)
    res = kd.ik(robot, top)
    assert res.reachable and res.waist_axis and "q1 is free" in res.reason
    for q in res.q:
        for q1 in rng.uniform(-PI, PI, 5):  # any waist angle reaches the point
            np.testing.assert_allclose(hand((q1, q[1], q[2])), top, atol=1e-12)


def quintic(q0, qf, t, T=1.0):
    d, s = qf - q0, np.asarray(t, dtype=float)[..., None] / T
    return (q0 + d * (10 * s**3 - 15 * s**4 + 6 * s**5), d * (30 * s**2 - 60 * s**3 + 30 * s**4) / T,
            d * (60 * s - 180 * s**2 + 120 * s**3) / T**2)


def trapezoid(q0, qf, t, T=1.0):
    """Cruise at 1.5 times the mean speed: blends of T/3 at a = 4.5 d / T^2."""
    d, t = qf - q0, np.asarray(t, dtype=float)[..., None]
    a, tb = 4.5 * d / T**2, T / 3
    q = np.where(t < tb, q0 + a * t**2 / 2,
                 np.where(t <= T - tb, q0 + a * tb**2 / 2 + a * tb * (t - tb), qf - a * (T - t) ** 2 / 2))
    qd = np.where(t < tb, a * t, np.where(t <= T - tb, a * tb, a * (T - t)))
    qdd = np.where(t < tb, a, np.where(t <= T - tb, 0 * a, -a))
    return q, qd, qdd


def assert_run(run, tau, t):
    """A read-out run's peaks (with the instant of each), and RMS by the trapezoid rule, against tau (N, 3)."""
    np.testing.assert_allclose(run["peak_torque"], np.max(np.abs(tau), axis=0), rtol=0, atol=1e-12)
    for j in range(3):
        k = int(np.argmin(np.abs(t - run["peak_time"][j])))
        assert abs(t[k] - run["peak_time"][j]) < 1e-9 and abs(tau[k, j]) == pytest.approx(run["peak_torque"][j],
                                                                                         abs=1e-12)
    rms = np.sqrt(np.sum(np.diff(t)[:, None] * (tau[1:] ** 2 + tau[:-1] ** 2) / 2, axis=0) / (t[-1] - t[0]))
    np.testing.assert_allclose(run["rms_torque"], rms, rtol=1e-12)


def test_read_out_of_the_four_branches_and_three_profiles_and_holding_torques(study, dyn):
    tau_of, _ = dyn
    t = np.array(study["motions"][0]["t"])
    readout = study["readout"][0]
    # every branch: the cubic between that branch's answers at the two points
    runs = readout["branches"]["runs"]
    assert sorted(r["branch"] for r in runs) == ["back-down", "back-up", "front-down", "front-up"]
    starts, ends = ik(START), ik(END)
    for run in runs:
        k = int(np.argmin([np.max(np.abs(wrapped(np.array(run["q0"]) - s))) for s in starts]))
        np.testing.assert_allclose(wrapped(run["q0"]), starts[k], atol=1e-12)
        np.testing.assert_allclose(wrapped(run["qf"]), ends[k], atol=1e-12)  # the same branch at the end
        q0, qf = np.array(run["q0"]), np.array(run["qf"])
        q, qd, qdd, _ = cubic(q0, qf, t)
        assert_run(run, tau_of(q, qd, qdd), t)
        elbow_z = 1 + 3 * np.cos(q[:, 1])  # the elbow's height, lowest and highest over the samples
        np.testing.assert_allclose(run["elbow_z"], [elbow_z.min(), elbow_z.max()], atol=1e-12)
    # the motion's own branch played with each profile
    prof = readout["profiles"]
    q0, qf = front_down(START), front_down(END)
    np.testing.assert_allclose(prof["q0"], q0, atol=1e-12)
    d = qf - q0
    for run in prof["runs"]:
        law = {"cubic": lambda s: cubic(q0, qf, s)[:3], "quintic": lambda s: quintic(q0, qf, s),
               "trapezoidal": lambda s: trapezoid(q0, qf, s)}[run["profile"]]
        assert_run(run, tau_of(*law(t)), t)
        jump = {"cubic": (6 * d, 6 * d, 0 * d), "quintic": (0 * d, 0 * d, 0 * d),
                "trapezoidal": (4.5 * d, 4.5 * d, 4.5 * d)}[run["profile"]]  # |q''| steps at 0, T and inside
        for key, value in zip(("jump_start", "jump_end", "jump_inside"), jump, strict=True):
            np.testing.assert_allclose(run[key], np.abs(value), rtol=0, atol=1e-12, err_msg=(run["profile"], key))
        if run["profile"] == "quintic":
            np.testing.assert_allclose(run["peak_jerk"], 60 * np.abs(d), rtol=1e-12)  # at t = 0 and T
        else:
            assert run["peak_jerk"] == [None] * 3  # a step in q'': no finite peak jerk
    # the torque that holds the arm at each end: the Lagrangian's with q' = q'' = 0
    hold = readout["holding"]
    np.testing.assert_allclose(hold["start"], tau_of(q0, 0 * q0, 0 * q0), rtol=0, atol=1e-12)
    np.testing.assert_allclose(hold["end"], tau_of(qf, 0 * qf, 0 * qf), rtol=0, atol=1e-12)


def test_the_circle_runs_keep_the_hand_on_the_circle_and_their_least_manipulability(study):
    """The report's circle (centre (1.5, 1.5, 2), radius 1, normal z, 4 s): every sample's hand is on it
    (the closed-form hand of the sampled q), and the least manipulability is the least |det Jv|, with
    det Jv = L2 L3 s3 (L2 s2 + L3 s23) (the waist's lever times the elbow's), over the samples."""
    for run in study["circle"]:
        q = np.array(run["q"])
        h = np.array([hand(x) for x in q])
        np.testing.assert_allclose(run["hand"], h, atol=1e-12)
        np.testing.assert_allclose(h[:, 2], 2.0, atol=1e-9)
        err = np.abs(np.linalg.norm(h[:, :2] - (1.5, 1.5), axis=1) - 1.0)
        assert run["path_error"] == pytest.approx(np.max(np.abs(np.linalg.norm(h - (1.5, 1.5, 2.0), axis=1) - 1)),
                                                  abs=1e-12) and np.max(err) < 1e-9
        det = 3 * 3 * np.sin(q[:, 2]) * (3 * np.sin(q[:, 1]) + 3 * np.sin(q[:, 1] + q[:, 2]))
        assert run["min_manipulability"] == pytest.approx(np.min(np.abs(det)), rel=1e-12)


def test_the_reports_equations_of_motion_wrong_exactly_where_the_report_section_says():
    """The original report's M, V and G (its printed state-space model, transcribed in
    data/report_derivation.toml) read here into sympy and compared with the Lagrangian derived here at
    random states and parameter values: the entries found wrong are the ones ``kinedyn check-derivation
    --report`` and the errata section call wrong, 8 of 15; its M is not symmetric, not positive definite
    where the check says (by the smallest eigenvalue it prints), and no C with dM/dt - 2C skew gives its V."""
    import tomllib

    from kinedyn.symbolic.check import check_derivation, report_derivation_path

    rng = np.random.default_rng(9310)
    M, V, G, (q, qd, L, m, g) = symbolic_lagrangian()
    names = {"L1": L[0], "L2": L[1], "L3": L[2], "m1": m[0], "m2": m[1], "m3": m[2], "g": g}
    for i in range(3):
        names[f"q{i + 1}"], names[f"qd{i + 1}"] = q[i], qd[i]
        names[f"s{i + 1}"], names[f"c{i + 1}"] = sp.sin(q[i]), sp.cos(q[i])
    names["s23"], names["c23"] = sp.sin(q[1] + q[2]), sp.cos(q[1] + q[2])
    report = tomllib.loads(report_derivation_path().read_text())
    right = {"M": {(i + 1, j + 1): M[i, j] for i in range(3) for j in range(3)},
             "V": {(i + 1,): V[i] for i in range(3)}, "G": {(i + 1,): G[i] for i in range(3)}}
    rng = np.random.default_rng(9300)
    points = [dict(zip([*q, *qd, *L, *m, g], rng.uniform(0.3, 2.5, 13), strict=True)) for _ in range(4)]
    wrong = set()
    for section, entries in report.items():
        if section not in right:
            continue
        for key, text in entries.items():
            index = tuple(int(k) for k in key.split(","))
            theirs = sp.sympify(text.replace("^", "**"), locals=names)
            diff = sp.lambdify(list(points[0]), theirs - right[section][index])
            if any(abs(diff(*p.values())) > 1e-9 for p in points):
                wrong.add((section, index))
    assert len(wrong) == 8 and ("M", (2, 3)) in wrong and ("M", (3, 2)) in wrong and ("G", (3,)) not in wrong
    res = check_derivation(report_derivation_path())
    assert len(res.entries) == 15
    assert {(e.section, tuple(e.index)) for e in res.entries if not e.correct} == wrong
    assert sum(not (e.correct and not e.units) for e in res.entries) == 8  # "8 of 15 wrong"
    checks = {c.name: c for c in res.structure}
    assert checks["M symmetric"].ok is False
    # "not positive definite at q = (...): smallest eigenvalue ...": the report's M there, with the study's
    # values, has a quadratic form (its symmetric part) of that smallest eigenvalue
    pd = checks["M positive definite"]
    where = re.search(r"q = \(([^)]*)\): smallest eigenvalue (\S+)", pd.message)
    assert pd.ok is False and where
    at = [float(x) for x in where.group(1).split(",")]
    params = [*L, *m, g]
    study_values = (1.0, 3.0, 3.0, MASS, MASS, MASS, G_ACC)
    theirs_M = sp.Matrix(3, 3, lambda i, j: sp.sympify(report["M"][f"{i + 1},{j + 1}"].replace("^", "**"),
                                                       locals=names))
    theirs_V = [sp.sympify(report["V"][str(i)].replace("^", "**"), locals=names) for i in (1, 2, 3)]
    M_of = {"ours": sp.lambdify([q, params], M), "theirs": sp.lambdify([q, params], theirs_M)}
    V_of = {"ours": sp.lambdify([q, qd, params], V), "theirs": sp.lambdify([q, qd, params], theirs_V)}
    Mt = np.array(M_of["theirs"](at, study_values), dtype=float)
    smallest = np.min(np.linalg.eigvalsh((Mt + Mt.T) / 2))
    assert smallest < 0 and f"{smallest:.4g}" == where.group(2)
    assert np.min(np.linalg.eigvalsh(np.array(M_of["ours"](at, study_values), dtype=float))) > 0  # ours is
    # no C with dM/dt - 2C skew gives the report's V: qd.V = qd.(dM/dt) qd / 2 fails (ours: holds), dM/dt
    # as a central difference along qd
    x, v = rng.uniform(-2, 2, (2, 3))
    for who, same in (("ours", True), ("theirs", False)):
        Mdot = (np.array(M_of[who](x + 1e-6 * v, study_values), dtype=float)
                - np.array(M_of[who](x - 1e-6 * v, study_values), dtype=float)) / 2e-6
        power = v @ np.array(V_of[who](x, v, study_values), dtype=float) - v @ Mdot @ v / 2
        assert (abs(power) < 1e-7) == same, (who, power)
    assert checks["qd.V = qd.(dM/dt)qd/2 (dM/dt - 2C skew)"].ok is False
    assert (M - M.T).applyfunc(sp.expand) == sp.zeros(3, 3)  # ours is


def test_erratum_2_the_pose_the_report_section_prints_is_the_dh_product(rng):
    """The report section's symbolic tool pose (kinedyn's symbolic_fk with the report's L1..L3) equals the
    product of table 1's DH matrices written here: entry (2,1) holds s1 (the report printed c1), and
    (2,4), (3,4) are the closed form's y and z (the report's signs are wrong); T01's (3,3) entry is 1."""
    import kinedyn as kd
    from kinedyn.symbolic import REPORT_NAMES, symbolic_fk

    T, _ = symbolic_fk(kd.rrr(), REPORT_NAMES)
    by_name = {s.name: s for s in T.free_symbols}
    assert set(by_name) == {"q1", "q2", "q3", "L1", "L2", "L3"}
    q = [by_name[f"q{i}"] for i in (1, 2, 3)]
    L = [by_name[f"L{i}"] for i in (1, 2, 3)]

    def mdh_sym(alpha, a, d, theta):
        ca, sa, ct, st = sp.cos(alpha), sp.sin(alpha), sp.cos(theta), sp.sin(theta)
        return sp.Matrix([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d],
                          [0, 0, 0, 1]])

    rows = [(0, 0, L[0], q[0]), (sp.pi / 2, 0, 0, q[1] + sp.pi / 2), (0, L[1], 0, q[2]), (0, L[2], 0, 0)]
    mats = [mdh_sym(*r) for r in rows]
    assert mats[0][2, 2] == 1
    ours = sp.eye(4)
    for m_ in mats:
        ours = ours * m_
    f = sp.lambdify([*q, *L], T - ours)
    for x in rng.uniform(-3, 3, (10, 6)):
        np.testing.assert_allclose(np.array(f(*x), dtype=float), 0, atol=1e-12)
    s1 = sp.sin(q[0])
    reach = L[1] * sp.sin(q[1]) + L[2] * sp.sin(q[1] + q[2])
    assert sp.simplify(T[1, 0] + s1 * sp.sin(q[1] + q[2])) == 0  # -s1 s23: s1 there, not c1
    assert sp.simplify(T[1, 3] + s1 * reach) == 0
    assert sp.simplify(T[2, 3] - (L[0] + L[1] * sp.cos(q[1]) + L[2] * sp.cos(q[1] + q[2]))) == 0
