"""Audit 2: ``kinedyn size`` end to end, recomputed from scratch: the motion from its closed form, the
load torques from Pinocchio (the optional oracle ``pinocchio``: these tests fail, not skip, without it)
with the joint friction added here, the cycle's numbers as trapezoid integrals, the motor-side torques
of docs/sizing.md, the catalogue (read here with the csv module) searched by brute force. For the
report's study (3 joints) and a 6-axis arm with friction and rotors in its robot file, through the JSON
and the printed table (rpm, motor-side rad/s, reflected friction and inertia)."""

from __future__ import annotations

import csv
import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
from audit_arms import friction, pin_model
from cli_run import cli

import kinedyn as kd

DATA = Path(kd.__file__).parent / "data"
RPM = 60 / (2 * math.pi)
BUILTIN = {"ur5e": kd.ur5e, "puma560": kd.puma560, "panda": kd.panda}


def _trapz(y, t):
    return float(np.sum(np.diff(t) * (y[1:] + y[:-1]) / 2))


def _pin_tau(robot, q, qd, qdd, with_friction=True):
    """Inverse dynamics by Pinocchio, the robot file's rotors left out (sizing adds each motor's own)."""
    import pinocchio as pin

    bare = robot.replace(links=[lk.replace(motor_inertia=0.0) for lk in robot.links])
    model = pin_model(bare)
    data = model.createData()
    tau = np.array([pin.rnea(model, data, a, b, c) for a, b, c in zip(q, qd, qdd, strict=True)])
    return tau + (friction(robot, qd) if with_friction else 0.0)


def _pin_gravity(robot, q):
    import pinocchio as pin

    model = pin_model(robot)
    return np.array(pin.computeGeneralizedGravity(model, model.createData(), np.asarray(q, float)))


def _cubic(q0, qf, T, t):
    s = t[:, None] / T
    d = qf - q0
    return q0 + d * (3 * s**2 - 2 * s**3), d * (6 * s - 6 * s**2) / T, d * (6 - 12 * s) / T**2


def _quintic(q0, qf, T, t):
    s = t[:, None] / T
    d = qf - q0
    return (q0 + d * (10 * s**3 - 15 * s**4 + 6 * s**5), d * (30 * s**2 - 60 * s**3 + 30 * s**4) / T,
            d * (60 * s - 180 * s**2 + 120 * s**3) / T**2)


def _cycle(robot, t, q, qd, qdd, dwell):
    """The cycle by hand: the motion, then a hold of ``dwell`` s at its end carrying g(q_f)."""
    tau = _pin_tau(robot, q, qd, qdd)
    g = _pin_gravity(robot, q[-1])
    n = robot.dof
    if dwell:
        t = np.r_[t, t[-1], t[-1] + dwell]
        tau = np.vstack([tau, g, g])
        qd = np.vstack([qd, np.zeros((2, n))])
        qdd = np.vstack([qdd, np.zeros((2, n))])
    return t, tau, qd, qdd, g


def _requirements_by_hand(t, tau, qd, qdd, g):
    T = t[-1]
    P = tau * qd
    rms = np.array([math.sqrt(_trapz(tau[:, j] ** 2, t) / T) for j in range(tau.shape[1])])
    return {
        "peak_torque": np.abs(tau).max(0), "rms_torque": rms, "holding_torque": np.abs(g),
        "continuous_torque": np.maximum(rms, np.abs(g)), "peak_speed": np.abs(qd).max(0),
        "peak_acceleration": np.abs(qdd).max(0), "peak_power": np.abs(P).max(0),
        "energy": np.array([_trapz(np.maximum(P[:, j], 0), t) for j in range(P.shape[1])]),
        "regenerated": np.array([_trapz(np.maximum(-P[:, j], 0), t) for j in range(P.shape[1])]),
        "duration": T,
    }


def _read_csv(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    return [{k: (v if k in ("name", "frame") else float(v)) for k, v in r.items()} for r in rows]


def _motor_side(tau, qd, qdd, N, eta, J):
    load = np.where(tau * qd >= 0, tau / (N * eta), tau * eta / N)
    return load + J * N * qdd


def _pick(t, tau, qd, qdd, g, M_diag, motors, boxes, safety):
    """Every motor with every gearbox, the documented checks; the lightest feasible (ties: most room)."""
    fits = []
    for m in motors:
        for b in boxes:
            N, eta = b["ratio"], b["efficiency"]
            T = _motor_side(tau, qd, qdd, N, eta, m["rotor_inertia"] + b["inertia"])
            rms = math.sqrt(_trapz(T**2, t) / t[-1])
            w = np.abs(N * qd)
            env = m["rated_torque"] * (m["no_load_speed"] - w) / (m["no_load_speed"] - m["rated_speed"])
            with np.errstate(divide="ignore"):
                margins = {"rms": m["rated_torque"] / rms, "holding": m["rated_torque"] / (abs(g) / (N * eta)),
                           "peak": m["peak_torque"] / np.abs(T).max(), "envelope": np.min(env / np.abs(T)),
                           "gearbox": b["max_torque"] / np.abs(tau).max()}
            speed = m["no_load_speed"] / w.max()
            if min(margins.values()) >= safety and speed >= 1:
                margin = min([v / safety for v in margins.values()] + [speed])
                fits.append((m["mass"] + b["mass"], -margin, m["price"] + b["price"], m["name"], b["name"],
                             dict(rms=rms, peak=np.abs(T).max(), speed=w.max(), margin=margin,
                                  inertia=(M_diag / N**2 + b["inertia"]) / m["rotor_inertia"],
                                  i_rms=rms / m["torque_constant"],
                                  loss=m["resistance"] * (rms / m["torque_constant"]) ** 2)))
    return min(fits, key=lambda f: f[:4]) if fits else None


def _check_json(d, want, rel=1e-9):
    r = d["requirements"]
    for k, v in want.items():
        np.testing.assert_allclose(r[k], v, rtol=rel, atol=1e-12, err_msg=k)


def _table_rows(out, header_start):
    lines = out.splitlines()
    i = next(k for k, x in enumerate(lines) if x.strip().startswith(header_start))
    rows = []
    for x in lines[i + 1:]:
        if not x.strip() or not x.strip()[0].isdigit():
            break
        rows.append(x.split())
    return rows


def _g4(x):
    """The table's 4 significant digits; Pinocchio's rounding left-overs (1e-33 N m) are the table's 0."""
    return f"{0.0 if abs(x) < 1e-12 else x:.4g}"


# -- the report's study ----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def report_motion():
    robot = kd.rrr()
    q0 = kd.ik(robot, [1.3, 1.3, 1.3], branch="front-down").q[0]
    qf = kd.ik(robot, [2.0, 2.5, 2.5], branch="front-down").q[0]
    for q, p in ((q0, [1.3, 1.3, 1.3]), (qf, [2.0, 2.5, 2.5])):   # the IK checked by FK
        np.testing.assert_allclose(kd.fk(robot, q)[:3, 3], p, atol=1e-12)
    t = np.linspace(0.0, 1.0, 101)
    return robot, t, *_cubic(q0, qf, 1.0, t)


def test_report_study_needs_by_hand_in_the_json_and_the_table(report_motion, capsys):
    robot, t, q, qd, qdd = report_motion
    t, tau, qd, qdd, g = _cycle(robot, t, q, qd, qdd, 0.0)
    want = _requirements_by_hand(t, tau, qd, qdd, g)
    code, out, err = cli(capsys, "size", "--json")
    assert code == 0, err
    d = json.loads(out)
    _check_json(d, want)
    assert d["requirements"]["peak_torque"][1] == pytest.approx(2.6174, abs=1e-4)   # docs/sizing.md's numbers
    assert d["requirements"]["holding_torque"][1] == pytest.approx(2.075, abs=5e-4)
    code, out, err = cli(capsys, "size")
    assert code == 0, err
    rows = _table_rows(out, "joint  peak |tau|")
    assert len(rows) == 3
    for j, row in enumerate(rows):
        vals = [want["peak_torque"][j], want["rms_torque"][j], want["holding_torque"][j],
                want["continuous_torque"][j], want["peak_speed"][j], want["peak_speed"][j] * RPM,
                want["peak_acceleration"][j]]
        assert row[1:8] == [_g4(v) for v in vals], (j, row)
    rows = _table_rows(out, "joint  peak power W")
    for j, row in enumerate(rows):
        vals = [want["peak_power"][j], want["energy"][j] / t[-1], want["energy"][j], want["regenerated"][j]]
        assert row[1:5] == [_g4(v) for v in vals], (j, row)


def test_report_study_catalogue_pick_by_brute_force(report_motion, capsys):
    robot, t, q, qd, qdd = report_motion
    t, tau, qd, qdd, g = _cycle(robot, t, q, qd, qdd, 0.0)
    motors, boxes = _read_csv(DATA / "motors_example.csv"), _read_csv(DATA / "gearboxes_example.csv")
    code, out, err = cli(capsys, "size", "--catalog", "example", "--gearboxes", "example", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["options"]["safety"] == 1.0
    M_diag = np.diagonal(kd.mass_matrix(robot, q), axis1=1, axis2=2).max(0)
    for j in range(3):
        best = _pick(t, tau[:, j], qd[:, j], qdd[:, j], g[j], M_diag[j], motors, boxes, 1.0)
        got = d["joints"][j]["best"]
        assert (got["motor"], got["gearbox"]) == (best[3], best[4]), j
        x = best[5]
        assert got["rms_torque"] == pytest.approx(x["rms"], rel=1e-9)
        assert got["peak_torque"] == pytest.approx(x["peak"], rel=1e-9)
        assert got["peak_speed"] == pytest.approx(x["speed"], rel=1e-12)           # rad/s at the motor
        assert got["margin"] == pytest.approx(x["margin"], rel=1e-9)
        assert got["inertia_ratio"] == pytest.approx(x["inertia"], rel=1e-6)
        assert got["current_rms"] == pytest.approx(x["i_rms"], rel=1e-9)
        assert got["copper_loss"] == pytest.approx(x["loss"], rel=1e-9)
    # the printed speed row: motor side N q' in rad/s and rpm, against the motor's limit in both
    code, out, err = cli(capsys, "size", "--catalog", "example", "--gearboxes", "example")
    assert code == 0, err
    for j, block in enumerate(out.split("\nJoint ")[1:]):
        got = d["joints"][j]["best"]
        m = next(r for r in motors if r["name"] == got["motor"])
        line = next(x for x in block.splitlines() if x.strip().startswith("speed"))
        w = got["peak_speed"]
        assert f"{w:.4g} rad/s ({w * RPM:.4g} rpm)" in line, line
        assert f"limit {m['no_load_speed']:.4g} rad/s ({m['no_load_speed'] * RPM:.4g} rpm)" in line, line


# -- a 6-axis arm with friction and rotors in its robot file ---------------------------------------
def _six_axis(tmp_path):
    robot = kd.puma560()
    # (no Coulomb friction here: the sampled motion's end velocity is 4e-15, not 0, which switches it on at
    # the rest sample; see the xfail below)
    links = [lk.replace(viscous=0.05 * (i + 1), motor_inertia=2e-5, gear_ratio=60.0)
             for i, lk in enumerate(robot.links)]
    robot = robot.replace(links=links, name="PUMA with drives").with_payload(0.5, (0.0, 0.0, 0.05))
    kd.save_robot(robot, tmp_path / "arm.toml")
    q0 = [0.1, -0.4, 0.3, 0.2, -0.5, 0.1]
    qf = [1.0, 0.3, -0.6, 1.2, 0.4, -0.8]
    (tmp_path / "study.toml").write_text(
        'title = "six axes"\nrobot = "arm.toml"\ndt = 0.01\nangle_unit = "rad"\n'
        f'[[motion]]\nname = "m"\nkind = "joint"\nfrom_q = {q0}\nto_q = {qf}\nprofile = "quintic"\n'
        'duration = 1.5\n[sizing]\ndwell = [0.4]\n')
    t = np.linspace(0.0, 1.5, 151)
    return kd.load_robot(tmp_path / "arm.toml"), t, *_quintic(np.array(q0), np.array(qf), 1.5, t)


@pytest.mark.filterwarnings("ignore:.*break the triangle inequality")   # the PUMA 560's classic link data
def test_six_axis_arm_needs_and_pick_by_hand(tmp_path, capsys):
    robot, t0, q, qd0, qdd0 = _six_axis(tmp_path)
    t, tau, qd, qdd, g = _cycle(robot, t0, q, qd0, qdd0, 0.4)
    assert np.abs(friction(robot, qd0)).max() > 0.1     # friction really is part of the load
    want = _requirements_by_hand(t, tau, qd, qdd, g)
    code, out, err = cli(capsys, "size", tmp_path / "study.toml", "--catalog", "example", "--gearboxes",
                         "example", "--json", "--safety", "1.2")
    d = json.loads(out)
    _check_json(d, want)
    motors, boxes = _read_csv(DATA / "motors_example.csv"), _read_csv(DATA / "gearboxes_example.csv")
    M_diag = np.diagonal(kd.mass_matrix(robot.replace(links=[lk.replace(motor_inertia=0.0) for lk in robot.links]),
                                        q), axis1=1, axis2=2).max(0)
    for j in range(6):
        best = _pick(t, tau[:, j], qd[:, j], qdd[:, j], g[j], M_diag[j], motors, boxes, 1.2)
        got = d["joints"][j]["best"]
        if best is None:
            assert got is None or not got["feasible"], j
            continue
        assert (got["motor"], got["gearbox"]) == (best[3], best[4]), j
        # (1e-3: the library's end-of-motion sample has q' = 4e-15 where the closed form's is 0, which moves
        # that sample to the other side of tau q' >= 0, tau eta / N instead of tau / (N eta); see the xfail below)
        assert got["margin"] == pytest.approx(best[5]["margin"], rel=1e-3)
        assert got["rms_torque"] == pytest.approx(best[5]["rms"], rel=1e-3)
    assert code == (0 if all(x["best"] and x["best"]["feasible"] for x in d["joints"]) else 1)


def test_motor_side_viscous_and_rotor_are_joint_side_times_n_squared():
    """docs/sizing.md: a motor-side viscous B_m shows at the joint as B_m N^2, a rotor J_m as J_m N^2 (with
    eta = 1, where the two routes must agree exactly): the motor torques of (load + B_m N^2 q' + J_m N^2 q'')
    through a frictionless massless motor equal those of the load through the motor with B_m and J_m."""
    from kinedyn import sizing as sz

    rng = np.random.default_rng(2)
    robot = kd.ur5e()
    t = np.linspace(0, 1.2, 121)
    q, qd, qdd = _quintic(rng.uniform(-1, 1, 6), rng.uniform(-1, 1, 6), 1.2, t)
    N, Bm, Jm = 40.0, 3e-5, 4e-5
    plain = sz.duty_cycle(robot, [(t, q, qd, qdd)])
    heavy = robot.replace(links=[lk.replace(viscous=Bm * N**2) for lk in robot.links])
    reflected = sz.duty_cycle(heavy, [(t, q, qd, qdd)])
    np.testing.assert_allclose(reflected.tau - plain.tau, Bm * N**2 * qd, atol=1e-12)
    common = dict(rated_torque=10.0, peak_torque=30.0, rated_speed=300.0, no_load_speed=400.0, mass=1.0)
    with_own = sz.Motor("own", rotor_inertia=Jm, viscous_friction=Bm, **common)
    tiny = sz.Motor("tiny", rotor_inertia=1e-30, **common)
    for j in range(6):
        a = sz.check_drive(plain.joint(j), with_own, N, 1.0)
        load = reflected.joint(j)
        b = sz.check_drive(dataclasses.replace(load, tau=load.tau + Jm * N**2 * load.qdd), tiny, N, 1.0)
        assert a.rms_torque == pytest.approx(b.rms_torque, rel=1e-9)
        assert a.peak_torque == pytest.approx(b.peak_torque, rel=1e-9)
        assert a.peak_speed == pytest.approx(N * np.abs(qd[:, j]).max(), rel=1e-12)


def test_a_motion_ending_at_rest_carries_no_coulomb_friction_at_its_last_sample():
    from kinedyn import sizing as sz

    robot = kd.puma560()
    robot = robot.replace(links=[lk.replace(coulomb=0.1) for lk in robot.links])
    q0, qf = np.array([0.1, -0.4, 0.3, 0.2, -0.5, 0.1]), np.array([1.0, 0.3, -0.6, 1.2, 0.4, -0.8])
    t = np.linspace(0.0, 1.5, 151)
    q, qd, qdd = kd.quintic(q0, qf, 1.5).sample(t)
    cyc = sz.duty_cycle(robot, [(t, q, qd, qdd)], dwell=[0.4])
    np.testing.assert_allclose(cyc.tau[150], _pin_gravity(robot, qf), atol=1e-9)   # at rest: g(q_f) alone


def _largest_gravity(robot, rng, starts=16):
    """max over the joint limits of |g_i(q)| per joint, by multi-start L-BFGS-B on Pinocchio's gravity."""
    import pinocchio as pin
    from scipy.optimize import minimize

    model = pin_model(robot)
    data = model.createData()
    lim = np.array(robot.joint_limits, dtype=float)
    lim = np.where(np.isfinite(lim), lim, [-math.pi, math.pi])
    best = np.zeros(robot.dof)
    for i in range(robot.dof):
        def f(x, i=i):
            return -abs(float(pin.computeGeneralizedGravity(model, data, x)[i]))
        for s in rng.uniform(lim[:, 0], lim[:, 1], (starts, robot.dof)):
            res = minimize(f, s, method="L-BFGS-B", bounds=[tuple(b) for b in lim])
            best[i] = max(best[i], -res.fun)
    return best


def _wide_arm(rng, prismatic):
    """A random arm with limits wider than a turn on some joints and narrower on others (prismatic: a
    slider of 0.8 m among them)."""
    from audit_arms import mixed_arm

    robot = mixed_arm(rng, 4, "dh" if not prismatic else "mdh", prismatic=0.0, friction=False, rotors=False)
    links = [lk.replace(limits=(-w, w)) for lk, w in zip(robot.links, (1.5 * math.pi, 2 * math.pi, 1.2, 3 * math.pi),
                                                         strict=True)]
    if prismatic:
        links[2] = links[2].replace(joint="prismatic", limits=(-0.3, 0.5))
    return robot.replace(links=links)


@pytest.mark.parametrize("name", ["ur5e", "puma560", "panda", "wide", "prismatic"])
def test_gravity_anywhere_is_the_largest_over_the_joint_limits(name):
    """requirements' 'gravity anywhere' (workspace_gravity) is the largest |g_i| within the joint limits:
    the pose it names gives it (Pinocchio), no single joint moved within its limits gives more (a scan of
    241 values), and a multi-start search finds no larger one. (The UR5e's limits of +-2 pi used to put its
    5-point grid on multiples of pi only, where the arm stands straight up or hangs down: 60.3 and 19.0 N m
    at joints 2 and 3 instead of 61.7 and 20.3 N m; the Panda's joint 4 was 18.95 N m instead of 19.51.)"""
    from kinedyn.sizing.requirements import workspace_gravity

    rng = np.random.default_rng(5)
    robot = _wide_arm(rng, name == "prismatic") if name in ("wide", "prismatic") else BUILTIN[name]()
    worst, where = workspace_gravity(robot)
    np.testing.assert_allclose([abs(_pin_gravity(robot, where[i])[i]) for i in range(robot.dof)], worst, rtol=1e-9,
                               atol=1e-12)
    lim = np.asarray(robot.joint_limits)
    assert np.all(where >= lim[:, 0] - 1e-12) and np.all(where <= lim[:, 1] + 1e-12)
    import pinocchio as pin

    model = pin_model(robot)
    data = model.createData()
    for i in range(robot.dof):       # one joint at a time, every other held: no larger |g_i|
        for j in range(robot.dof):
            Q = np.repeat(where[i][None], 241, axis=0)
            Q[:, j] = np.linspace(max(lim[j, 0], -4 * math.pi), min(lim[j, 1], 4 * math.pi), 241)
            scan = np.abs([pin.computeGeneralizedGravity(model, data, x)[i] for x in Q])
            assert scan.max() <= worst[i] * (1 + 1e-9) + 1e-9, (i, j, scan.max(), worst[i])
    best = _largest_gravity(robot, rng, starts=4)
    np.testing.assert_array_less(best, worst * (1 + 1e-7) + 1e-9)
