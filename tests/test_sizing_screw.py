"""A slider's lead screw as a machine designer sizes it: the torque by the power's direction (back-drivable and
self-locking screws, lifting and lowering a vertical slider, by hand), the power balance, the critical (whip)
speed and the Euler buckling load from the formulas with textbook numbers (a 16 mm ball screw, 5 mm lead, 1 m
between fixed-supported bearings, against the ball-screw catalogues' rounded coefficients), the load rating
and L10 life, a screw catalogue ranked with the motors, and bad input in one line."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
from cli_run import cli
from test_sizing_transmission import M_SLIDER as M  # the vertical slider: its carriage (kg) and robot file
from test_sizing_transmission import SLIDER, _scara_study  # and the SCARA's study (its quill's motion)

from kinedyn import sizing as sz
from kinedyn.errors import InputError
from kinedyn.io.catalog import CatalogError, example_path, read_screws

G = 9.81
E, RHO = 2.06e11, 7850.0  # steel, as in the catalogues
HEADER = "name,rated_torque,peak_torque,rated_speed,no_load_speed,rotor_inertia,mass"


def quintic(D, T, dt):
    """Rest-to-rest quintic over D in T, sampled every dt: t, x, v, a (textbook form)."""
    t = np.linspace(0.0, T, int(round(T / dt)) + 1)
    s = t / T
    return t, D * (10 * s**3 - 15 * s**4 + 6 * s**5), D / T * (30 * s**2 - 60 * s**3 + 30 * s**4), \
        D / T**2 * (60 * s - 180 * s**2 + 120 * s**3)


def trapezoid(t):
    w = np.zeros_like(t)
    w[:-1] += np.diff(t) / 2
    w[1:] += np.diff(t) / 2
    return w


# ------------------------------------------------------------------ the screw's efficiencies by hand
def test_lead_angle_efficiencies_by_hand():
    """A Tr16x4 lead screw, mu = 0.15: lambda = atan(4 / (16 pi)) = 4.5498 deg, phi = atan(0.15) = 8.5308 deg;
    eta = tan(lambda) / tan(lambda + phi) = 0.3425, eta' = tan(lambda - phi) / tan(lambda) = -0.8745 (self-locking).
    A 16x5 ball screw with mu = 0.005: eta = 0.95167, eta' = 0.94926."""
    tr = sz.Transmission(lead=0.004, diameter=0.016, friction=0.15)
    assert math.degrees(tr.lead_angle) == pytest.approx(4.5498, abs=1e-4)
    assert tr.efficiency == pytest.approx(0.342488, abs=1e-6)
    assert tr.back_efficiency == pytest.approx(-0.874517, abs=1e-6)
    assert tr.self_locking
    ball = sz.Transmission(lead=0.005, diameter=0.016, friction=0.005)
    assert ball.efficiency == pytest.approx(0.951667, abs=1e-6)
    assert ball.back_efficiency == pytest.approx(0.949262, abs=1e-6)
    assert not ball.self_locking
    # the efficiency given with the diameter: the friction angle follows, then eta' exactly
    same = sz.Transmission(lead=0.004, diameter=0.016, efficiency=tr.efficiency)
    assert same.back_efficiency == pytest.approx(tr.back_efficiency, rel=1e-12)
    # the efficiency alone: eta' = 2 - 1 / eta (the small-angle form), self-locking at eta <= 1/2
    assert sz.Transmission(lead=0.005, efficiency=0.9).back_efficiency == pytest.approx(0.888889, abs=1e-6)
    assert sz.Transmission(lead=0.005, efficiency=0.5).self_locking
    assert not sz.Transmission(lead=0.005, efficiency=0.51).self_locking
    # small angles: the exact pair and the rule agree to the square of the angles
    fine = sz.Transmission(lead=0.001, diameter=0.05, efficiency=0.8)
    assert fine.back_efficiency == pytest.approx(2 - 1 / 0.8, abs=1e-3)
    # a pulley or pinion has no lead angle: it gives back what it takes
    assert sz.Transmission(radius=0.02, efficiency=0.95).back_efficiency == 0.95


# ------------------------------------------------------------------ a vertical slider lifted and lowered


def _up_down(tmp_path, table="", dwell=0.5):
    """Up 0.2 m in 1 s, hold, down 0.2 m in 1 s, hold (quintics); the screw from ``table``."""
    (tmp_path / "slider.toml").write_text(SLIDER)
    (tmp_path / "one.csv").write_text(HEADER + "\nBIG,2.0,6.0,600,800,3.0e-5,1.0\n")
    motion = '[[motion]]\nkind = "joint"\nfrom_q = [{a}]\nto_q = [{b}]\nduration = 1.0\nprofile = "quintic"\n'
    study = tmp_path / "s.toml"
    study.write_text('robot = "slider.toml"\ndt = 0.01\n\n' + motion.format(a=0.0, b=0.2) + "\n"
                     + motion.format(a=0.2, b=0.0) + f"\n[sizing]\ndwell = {dwell}\n" + table)
    return study


def _hand_shaft(F, v, a, k, eta, eta_back, J=0.0):
    """The shaft torque by hand: F / (k eta) driving (F v > 0), F eta' / k back-driven (F v < 0), the driving one
    at v = 0; a self-locking screw (eta' <= 0) at rest (v = a = 0) needs none."""
    out = []
    for f, vv, aa in zip(F, v, a, strict=True):
        if f * vv > 0 or vv == 0:
            tau = f / (k * eta)
        else:
            tau = f * eta_back / k
        if eta_back <= 0 and vv == 0 and aa == 0:
            tau = 0.0
        out.append(tau + J * k * aa)
    return np.array(out)


LAM, PHI = math.atan(0.004 / (math.pi * 0.016)), math.atan(0.15)  # the Tr16x4's lead and friction angles


@pytest.mark.parametrize("screw, eta, eta_back", [
    ("lead = 0.004\ndiameter = 0.016\nfriction = 0.15\n", math.tan(LAM) / math.tan(LAM + PHI),
     math.tan(LAM - PHI) / math.tan(LAM)),                                      # Tr16x4: self-locking
    ("lead = 0.005\nefficiency = 0.9\n", 0.9, 2 - 1 / 0.9),                    # a ball screw: back-drivable
])
def test_lifting_and_lowering_a_vertical_slider_by_hand(tmp_path, capsys, screw, eta, eta_back):
    """Lifting (v > 0): F = m (g + a) > 0, the motor drives, tau = F / (k eta). Lowering (v < 0), F still > 0:
    a back-drivable screw is driven by the load, tau = F eta' / k > 0 (the motor brakes); a self-locking one
    (eta' < 0) must be driven down, tau = F eta' / k < 0, its sign the speed's. Holding: F / (k eta), or 0 on a
    self-locking screw. With the motor on the screw (ratio 1, gearbox efficiency 1) the motor's torque is the
    shaft's plus J_m k a."""
    study = _up_down(tmp_path, "\n[[sizing.transmission]]\njoint = 1\n" + screw)
    code, out, err = cli(capsys, "size", str(study), "--catalog", str(tmp_path / "one.csv"), "--ratios", "1",
                         "--efficiency", "1", "--json")
    assert code == 0, err
    data = json.loads(out)
    lead = 0.004 if "0.004" in screw else 0.005
    k = 2 * math.pi / lead
    t, x, v, a = quintic(0.2, 1.0, 0.01)
    # the cycle by hand: up, a 0.5 s hold at the top, down, a 0.5 s hold at the bottom
    vv = np.concatenate([v, [0, 0], -v, [0, 0]])
    aa = np.concatenate([a, [0, 0], -a, [0, 0]])
    w8 = np.concatenate([trapezoid(t), [0.25, 0.25], trapezoid(t), [0.25, 0.25]])
    F = M * (G + aa)
    J_m = 3.0e-5
    T = _hand_shaft(F, vv, aa, k, eta, eta_back) + J_m * k * aa
    best = data["joints"][0]["best"]
    assert best["peak_torque"] == pytest.approx(np.abs(T).max(), rel=1e-9)
    assert best["rms_torque"] == pytest.approx(math.sqrt(np.sum(w8 * T**2) / np.sum(w8)), rel=1e-9)
    hold = 0.0 if eta_back <= 0 else M * G / (k * eta)
    assert best["holding_torque"] == pytest.approx(hold, abs=1e-12)
    # mid-lowering (t = 0.5 s of the way down: a = 0, v = -15/8 D): the torque's sign by the screw's kind
    mid = 101 + 2 + 50
    assert vv[mid] < 0 and aa[mid] == pytest.approx(0, abs=1e-12)
    lowering = M * G * eta_back / k
    tr = data["options"]["transmissions"][0]
    assert tr["self_locking"] is (eta_back <= 0)
    assert tr["back_efficiency"] == pytest.approx(eta_back, rel=1e-12)
    assert np.sign(lowering) == (-1 if eta_back <= 0 else 1)
    # and the library's history says the same, sample by sample
    cyc = sz.duty_cycle(_robot(tmp_path), [(t, x[:, None], v[:, None], a[:, None]),
                                           (t, 0.2 - x[:, None], -v[:, None], -a[:, None])], dwell=0.5,
                        transmissions=[sz.Transmission(**_keys(screw))])
    shaft = cyc.joint(0)
    np.testing.assert_allclose(shaft.tau, _hand_shaft(F, vv, aa, k, eta, eta_back), rtol=1e-4, atol=1e-12)
    assert shaft.tau[mid] == pytest.approx(lowering, rel=1e-4)


def _robot(tmp_path):
    from kinedyn.io.config import robot_from_toml

    return robot_from_toml(SLIDER)


def _keys(table):
    out = {}
    for line in table.strip().splitlines():
        key, value = (x.strip() for x in line.split("="))
        out[key] = float(value)
    return out


def test_the_old_equal_efficiency_rule_was_not_conservative_for_a_self_locking_screw():
    """Lowering m = 2 kg at constant speed on the Tr16x4 (eta = 0.3425): taking eta' = eta gave a braking torque
    of F eta / k = 0.00428 N m; the screw must in fact be driven down with F |eta'| / k = 0.01092 N m, 2.55 times
    as much, and through a gearbox it is driven (/ eta_g), not back-driven (x eta_g)."""
    tr = sz.Transmission(lead=0.004, diameter=0.016, friction=0.15)
    F = M * G
    load = sz.JointLoad(tau=np.array([F]), qd=np.array([-0.05]), qdd=np.array([0.0]), weights=np.array([1.0]),
                        hold=np.zeros(0), revolute=False)
    tau = float(tr.shaft(load).tau[0])
    k = 2 * math.pi / 0.004
    assert tau == pytest.approx(-F * 0.874517 / k, rel=1e-6) == pytest.approx(-0.0109231, abs=1e-7)
    assert abs(tau) / (F * tr.efficiency / k) == pytest.approx(2.5534, abs=1e-4)
    assert tau * (k * -0.05) > 0  # the motor delivers power while the load goes down


def test_power_balance_motor_power_is_load_power_over_the_efficiency():
    """Driving samples: tau_s w = F v / eta; back-driven on a back-drivable screw: tau_s w = F v eta'
    (the motor takes back less than the load gives); self-locking lowering: tau_s w = -F v |eta'| > 0. A
    finite-difference check of w = k v: the shaft angle's change over the slider's travel is k."""
    rng = np.random.default_rng(3)
    F = rng.uniform(-50, 50, 200)
    v = rng.uniform(-0.3, 0.3, 200)
    a = np.zeros(200)
    for tr in (sz.Transmission(lead=0.01, efficiency=0.85), sz.Transmission(lead=0.004, diameter=0.016, friction=0.15),
               sz.Transmission(lead=0.005, diameter=0.016, friction=0.005)):
        load = sz.JointLoad(tau=F, qd=v, qdd=a, weights=np.full(200, 0.01), hold=np.zeros(0), revolute=False)
        s = tr.shaft(load)
        P_motor, P_load = s.tau * s.qd, F * v
        drive = P_load > 0
        np.testing.assert_allclose(P_motor[drive], P_load[drive] / tr.efficiency, rtol=1e-12)
        np.testing.assert_allclose(P_motor[~drive], P_load[~drive] * tr.back_efficiency, rtol=1e-12)
        assert np.all(P_motor >= P_load - 1e-12)  # friction only takes power
    x = np.linspace(0, 0.1, 11)
    theta = sz.Transmission(lead=0.005).ratio * x
    assert np.diff(theta) / np.diff(x) == pytest.approx(np.full(10, 2 * math.pi / 0.005), rel=1e-12)


# ------------------------------------------------------------------ critical speed and buckling, textbook numbers
BALL = dict(lead=0.005, diameter=0.016, root_diameter=0.0135, length=1.0, fixity="fixed-supported")


def test_critical_speed_and_buckling_of_a_16_mm_ball_screw_by_the_formula():
    """16 mm ball screw, 5 mm lead, root 13.5 mm, 1 m between a fixed and a supported bearing.
    Critical speed: w = (beta L)^2 d_r / (4 L^2) sqrt(E / rho), (beta L)^2 = 3.9266^2 = 15.418:
    15.418 x 0.0135 / 4 x sqrt(2.06e11 / 7850) = 266.57 rad/s = 2545.5 rpm; 0.8 of it 2036.4 rpm, where the
    catalogues' n = 15.1e7 d_r / L^2 (mm) gives 2038.5 rpm. Buckling: P = C pi^2 E I / L^2, C = 2.0457,
    I = pi d_r^4 / 64: 6781.5 N; half of it 3390.7 N, where the catalogues' 10.2e4 d_r^4 / L^2 gives 3388 N."""
    tr = sz.Transmission(**BALL)
    w = 15.4182057 * 0.0135 / 4 * math.sqrt(E / RHO)
    assert tr.critical_speed == pytest.approx(w, rel=1e-8) == pytest.approx(266.567, abs=1e-3)
    assert tr.critical_speed * 30 / math.pi == pytest.approx(2545.53, abs=0.01)
    assert 0.8 * tr.critical_speed * 30 / math.pi == pytest.approx(15.1e7 * 13.5 / 1000**2, rel=2e-3)
    P = 2.045749 * math.pi**2 * E * math.pi * 0.0135**4 / 64
    assert tr.buckling_load == pytest.approx(P, rel=1e-6) == pytest.approx(6781.5, abs=0.1)
    assert 0.5 * tr.buckling_load == pytest.approx(10.2e4 * 13.5**4 / 1000**2, rel=2e-3)
    # the other fixities in the catalogues' coefficients (speed with 0.8, buckling with 0.5 in them), given
    # to two digits: 1.3 for the fixed-free column's 1.25 is 4 % off by rounding alone
    for fixity, f_speed, f_buckle in (("fixed-fixed", 21.9, 20.3), ("supported-supported", 9.7, 5.1),
                                      ("fixed-free", 3.4, 1.3)):
        t = sz.Transmission(**{**BALL, "fixity": fixity})
        assert 0.8 * t.critical_speed * 30 / math.pi == pytest.approx(f_speed * 1e7 * 13.5 / 1000**2, rel=1.5e-2)
        # (their buckling coefficients take E = 2.1e11, 2 % above the 2.06e11 of their critical speeds)
        assert 0.5 * t.buckling_load == pytest.approx(f_buckle * 1e4 * 13.5**4 / 1000**2, rel=0.02 + 0.05 / f_buckle)
    # the speed goes with 1 / L^2, the load too
    half = sz.Transmission(**{**BALL, "length": 0.5})
    assert half.critical_speed == pytest.approx(4 * tr.critical_speed, rel=1e-12)
    assert half.buckling_load == pytest.approx(4 * tr.buckling_load, rel=1e-12)


def _load(F, v, w8):
    return sz.JointLoad(tau=np.asarray(F, float), qd=np.asarray(v, float), qdd=np.zeros(len(F)),
                        weights=np.asarray(w8, float), hold=np.zeros(0), revolute=False)


def test_check_screw_margins_life_and_the_one_line_reasons():
    """Two phases of constant force and speed: 2000 N at 0.1 m/s for 2 s, 500 N at 0.2 m/s for 1 s (holds
    of 1 s at 800 N, no turns). Cubic mean by revolutions: F_m = ((2000^3 0.2 + 500^3 0.2) / 0.4)^(1/3)
    = 1595.6 N; with C_a = 7600 N, L10 = (7600 / F_m)^3 1e6 = 1.0806e8 revolutions; 80 per 4 s cycle:
    1500.8 h. The peak 2000 N against buckling 3390.7 N: margin 1.695; the peak speed 0.2 m/s is 251.3 rad/s,
    against 0.8 x 266.57 = 213.25: over, rejected with the reason in one line."""
    tr = sz.Transmission(**BALL, load_rating=7600)
    c = sz.check_screw(_load([2000, 500, 800], [0.1, 0.2, 0.0], [2.0, 1.0, 1.0]), tr)
    Fm = ((2000**3 * 0.2 + 500**3 * 0.2) / 0.4) ** (1 / 3)
    assert c.mean_load == pytest.approx(Fm, rel=1e-12) == pytest.approx(1595.63, abs=0.01)
    assert c.life_hours == pytest.approx(1500.77, abs=0.01)
    assert c.revolutions == pytest.approx(0.4 / 0.005, rel=1e-12)
    assert c.life_revolutions == pytest.approx((7600 / Fm) ** 3 * 1e6, rel=1e-12)
    assert c.life_hours == pytest.approx((7600 / Fm) ** 3 * 1e6 / 80 * 4 / 3600, rel=1e-12)
    assert c.margins["buckling"] == pytest.approx(0.5 * 6781.47 / 2000, rel=1e-5)
    assert c.margins["load_rating"] == pytest.approx(7600 / 2000, rel=1e-12)
    assert c.margins["critical_speed"] == pytest.approx(0.8 * 266.567 / (0.2 * 2 * math.pi / 0.005), rel=1e-5)
    assert not c.feasible and c.failed == ("critical_speed",)
    (why,) = c.failures
    assert why == ("peak screw speed 251.3 rad/s (2400 rpm) > 0.8 x critical speed 266.6 rad/s (2546 rpm, 1 m "
                   "fixed-supported)")
    # shorter, it passes; a life asked beyond the cycle's is refused
    ok = sz.check_screw(_load([2000, 500, 800], [0.1, 0.2, 0.0], [2.0, 1.0, 1.0]),
                        sz.Transmission(**{**BALL, "length": 0.8}, load_rating=7600, min_life=2000))
    assert ok.failed == ("life",) and ok.failures[0].startswith("L10 life 1501 h < the 2000 h asked")
    # buckling and rating
    heavy = sz.check_screw(_load([8000.0], [0.01], [1.0]), sz.Transmission(**BALL, load_rating=7600))
    assert heavy.failed == ("buckling", "load_rating")
    assert heavy.failures[1] == "peak axial force 8000 N > dynamic load rating 7600 N"
    # without the data nothing is claimed: said as not checked
    bare = sz.check_screw(_load([2000.0], [0.1], [1.0]), sz.Transmission(lead=0.005))
    assert bare.feasible and bare.margins == {} and len(bare.unchecked) == 2


# ------------------------------------------------------------------ through kinedyn size


def test_a_screw_over_its_critical_speed_is_rejected_in_one_line(tmp_path, capsys):
    """The SCARA's quill moves 0.16 m in 1 s (peak 15/8 x 0.16 = 0.3 m/s): on a 4 mm lead, 471.2 rad/s. An 8 mm
    screw (root 6.6 mm) 0.5 m fixed-supported allows 0.8 x 15.418 x 0.0066 / (4 x 0.25) sqrt(E / rho) = 417.0
    rad/s: rejected, exit 1, the reason on stderr's one line; at 0.4 m it allows 651.6 rad/s and passes."""
    table = ('\n[[sizing.transmission]]\njoint = 3\nlead = 0.004\ndiameter = 0.008\nroot_diameter = 0.0066\n'
             'length = {L}\nfixity = "fixed-supported"\n')
    code, out, err = cli(capsys, "size", str(_scara_study(tmp_path, table.format(L=0.5))), "--catalog", "example")
    assert code == 1
    allowed = 0.8 * 15.418206 * 0.0066 / (4 * 0.25) * math.sqrt(E / RHO)
    assert allowed == pytest.approx(417.0, abs=0.1)
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert ("joint 3 (closest, screw, lead 4 mm: peak screw speed 471.2 rad/s (4500 rpm) > 0.8 x critical speed "
            "521.3 rad/s (4978 rpm, 0.5 m fixed-supported))") in err
    assert "Joint 3: no feasible drive" in out
    code, out, err = cli(capsys, "size", str(_scara_study(tmp_path, table.format(L=0.4))), "--catalog", "example",
                         "--json")
    assert code == 0, err
    sc = json.loads(out)["joints"][2]["screw"]
    assert sc["allowed_speed"] == pytest.approx(allowed * 0.25 / 0.16, rel=1e-6)
    assert sc["margins"]["critical_speed"] == pytest.approx(allowed * 0.25 / 0.16 / (0.3 * 2 * math.pi / 0.004),
                                                            rel=1e-3)  # the sampled peak within 0.1 % of 0.3 m/s


def test_a_screw_catalogue_ranked_with_the_motors(tmp_path, capsys):
    """--screws 3:example:0.4 on the SCARA's quill: every screw of the example catalogue against its limits,
    then the lightest screw + motor that passes. By hand: BS-0802 (2 mm lead, 942.5 rad/s at 0.3 m/s; root
    6.6 mm) is over its critical speed at 0.4 m (651.6 rad/s); every other passes; the total mass ranks them."""
    study = _scara_study(tmp_path)
    code, out, err = cli(capsys, "size", str(study), "--catalog", "example", "--screws", "3:example:0.4", "--json")
    assert code == 0, err
    data = json.loads(out)
    screws = {s["screw"]["name"]: s for s in data["screws"]}
    assert set(screws) == {s.name for s in read_screws(example_path("screws_example.csv"))}
    assert screws["BS-0802"]["failures"][0].startswith("peak screw speed 942.5 rad/s")
    assert all(s["feasible"] for n, s in screws.items() if n != "BS-0802")
    j3 = data["joints"][2]
    chosen = j3["screw"]["screw"]
    # the mass of a screw by hand: steel rod of its nominal diameter over 0.4 m
    total = chosen["mass"] + j3["best"]["mass"]
    assert chosen["mass"] == pytest.approx(RHO * math.pi * chosen["diameter"] ** 2 / 4 * 0.4, rel=1e-12)
    for r in j3["screw_runners_up"]:
        d = {s.name: s for s in read_screws(example_path("screws_example.csv"))}[r["screw"]]
        assert RHO * math.pi * d.diameter**2 / 4 * 0.4 + r["drive"]["mass"] >= total - 1e-12
    # the text names the screw and its margins
    code, text, err = cli(capsys, "size", str(study), "--catalog", "example", "--screws", "3:example:0.4")
    assert code == 0, err
    line = next(x for x in text.splitlines() if x.startswith("Joint 3:"))
    assert f"on a {chosen['name']}: screw, lead" in line and "screws have a drive" in line
    assert re.search(r"    screw: critical speed margin [\d.]+ \(peak \d+ rpm, allowed \d+ rpm = 0.8 x \d+\)", text)
    assert "next screws: " in text


def test_a_self_locking_catalogue_screw_holds_the_quill_with_no_torque(tmp_path, capsys):
    """The TR-1604 (mu 0.15) is self-locking: the quill's rest poses need no holding torque on it."""
    table = '\n[[sizing.transmission]]\njoint = 3\nscrews = "' + str(tmp_path / "tr.csv") + '"\nlength = 0.3\n'
    (tmp_path / "tr.csv").write_text("name,diameter,lead,root_diameter,friction\nTR-1604,0.016,0.004,0.0115,0.15\n")
    code, out, err = cli(capsys, "size", str(_scara_study(tmp_path, table)), "--catalog", "example", "--json")
    assert code == 0, err
    j3 = json.loads(out)["joints"][2]
    assert j3["screw"]["screw"]["self_locking"] is True and j3["best"]["holding_torque"] == 0.0


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize("kw, words", [
    (dict(lead=-0.005), "transmission lead must be a number > 0"),
    (dict(lead=0.005, diameter=0.016, root_diameter=0.017), "root_diameter 0.017 m must be below the diameter 0.016"),
    (dict(lead=0.005, fixity="clamped"), "fixity must be one of fixed-fixed, fixed-supported, supported-supported, "
                                         "fixed-free, got 'clamped'"),
    (dict(lead=0.005, friction=0.1), "friction needs the screw's diameter"),
    (dict(lead=0.005, diameter=0.016, friction=0.1, efficiency=0.5), "efficiency and friction: give one"),
    (dict(lead=0.005, length=0.0), "length must be a number > 0"),
    (dict(lead=0.005, speed_factor=1.2), "speed_factor must be a number in (0, 1]"),
    (dict(radius=0.01, length=1.0), "length is a screw's"),
])
def test_bad_screws_say_the_field(kw, words):
    with pytest.raises(InputError, match=re.escape(words)):
        sz.Transmission(**kw)


@pytest.mark.parametrize("table, words", [
    ("lead = -0.005\n", "lead must be a number > 0"),
    ("lead = 0.005\ndiameter = 0.016\nroot_diameter = 0.02\n", "root_diameter 0.02 m must be below the diameter"),
    ("lead = 0.005\nfixity = \"clamped\"\n", "fixity must be one of fixed-fixed"),
    ("lead = 0.005\nlength = \"1 m\"\n", "length must be a number, got \"1 m\""),
    ("screws = \"example\"\n", "screws needs length"),
    ("screws = \"example\"\nlength = 0.4\nlead = 0.01\n", "lead comes from the screw catalogue"),
    ("screws = \"example\"\nlength = 0.4\nfixity = \"loose\"\n", "fixity must be one of"),
])
def test_bad_screw_tables_exit_2_naming_the_field(tmp_path, capsys, table, words):
    study = _scara_study(tmp_path, "\n[[sizing.transmission]]\njoint = 3\n" + table)
    code, out, err = cli(capsys, "size", str(study), "--catalog", "example")
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1, err
    assert "sizing.transmission 1" in err and "Traceback" not in err


@pytest.mark.parametrize("argv, words", [
    (["--screws", "3:example"], "--screws must be JOINT:CSV:LENGTH[:FIXITY]"),
    (["--screws", "3:example:-1"], "--screws 3:example:-1: length must be a number > 0"),
    (["--screws", "3:example:0.4:glued"], "fixity must be one of fixed-fixed"),
    (["--screws", "3:missing.csv:0.4"], "missing.csv: file not found"),
    (["--screws", "3:example:0.4", "--screw", "3:0.01"], "joint 3 is given twice"),
    (["--screws", "2:example:0.4"], "joint 2 is revolute"),
])
def test_bad_screws_options_exit_2(tmp_path, capsys, argv, words):
    code, out, err = cli(capsys, "size", str(_scara_study(tmp_path)), "--catalog", "example", *argv)
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1, err


@pytest.mark.parametrize("row, words", [
    ("S,0.016,-0.005,0.0135", "row 1 (line 2), column lead: must be > 0"),
    ("S,0.016,0.005,0.02", "column root_diameter: root_diameter 0.02 m must be below the diameter 0.016 m"),
    ("S,0.016,0.005,0.0135,0.9,0.1", "column friction: give efficiency or friction, not both"),
    ("S,0.016,0.005,0.0135,1.5,", "column efficiency: efficiency must be a number from 0.01 to 1"),
])
def test_bad_screw_catalogues_name_row_and_column(tmp_path, row, words):
    p = tmp_path / "s.csv"
    row += "," * (5 - row.count(","))  # the missing cells empty
    p.write_text("name,diameter,lead,root_diameter,efficiency,friction\n" + row + "\n")
    with pytest.raises(CatalogError, match=re.escape(words)):
        read_screws(p)


def test_the_fastest_duration_stops_at_the_screws_critical_speed(tmp_path, capsys):
    """An 8 mm screw (root 6.6 mm, 4 mm lead) 0.45 m fixed-supported allows 0.8 x 15.418 x 0.0066 / (4 x 0.45^2)
    sqrt(E / rho) = 514.9 rad/s; played k times faster the quill's screw turns at w_peak / k, so the shortest
    duration the screw allows is k = w_peak / 514.9 (0.915), and 1 % shorter fails on the screw's critical speed."""
    table = ('\n[[sizing.transmission]]\njoint = 3\nlead = 0.004\ndiameter = 0.008\nroot_diameter = 0.0066\n'
             'length = 0.45\n')
    study = _scara_study(tmp_path, table)
    code, out, err = cli(capsys, "size", str(study), "--catalog", "example", "--json")
    assert code == 0, err
    sc = json.loads(out)["joints"][2]["screw"]
    allowed = 0.8 * 15.4182057 * 0.0066 / (4 * 0.45**2) * math.sqrt(E / RHO)
    assert sc["allowed_speed"] == pytest.approx(allowed, rel=1e-8) == pytest.approx(514.9, abs=0.05)
    code, out, err = cli(capsys, "size", str(study), "--catalog", "example", "--fastest", "--json")
    assert code == 0, err
    fast = json.loads(out)["fastest"]
    assert fast["factor"] == pytest.approx(sc["peak_speed"] / allowed, rel=1e-7)
    code, text, err = cli(capsys, "size", str(study), "--catalog", "example", "--fastest")
    assert "1 % shorter fails: joint 3: peak screw speed" in text and "0.45 m fixed-supported" in text


def test_the_report_names_the_chosen_screw_and_its_margins(tmp_path):
    from dataclasses import replace

    from kinedyn.io.study import load_study
    from kinedyn.report.build import build_report

    table = ('\n[sizing]\ncatalog = "' + example_path("motors_example.csv").as_posix() + '"\n'
             '\n[[sizing.transmission]]\njoint = 3\nscrews = "example"\nlength = 0.4\n')
    study = replace(load_study(_scara_study(tmp_path, table)), sections=("sizing",), formats=("md",))
    md = (build_report(study, tmp_path / "r", animation=False, parallel=False) / "report.md").read_text()
    row = next(line for line in md.splitlines() if line.startswith("| 3 | EX-"))  # the chosen drives' table
    name = re.search(r" on (BS-\d+|TR-\d+) \|", row).group(1)
    assert f"Joint 3's screw, {name}: screw, lead" in md
    assert re.search(r"critical speed margin [\d.]+ \(peak \d+ rpm, allowed \d+ rpm = 0\.8 x \d+\)", md)


def test_a_catalogue_screws_drive_is_checked_on_that_screws_shaft(tmp_path, capsys):
    """The chosen screw's shaft history is what the drive (and a gearbox's max torque, the report's figure) is
    checked on: the gearbox margin is max_torque over the peak shaft torque of that screw, not the joint's N."""
    study = _scara_study(tmp_path)
    code, out, err = cli(capsys, "size", str(study), "--catalog", "example", "--gearboxes", "example", "--screws",
                         "3:example:0.4", "--json")
    assert code == 0, err
    data = json.loads(out)
    j3 = data["joints"][2]
    from kinedyn.io.catalog import read_gearboxes
    from kinedyn.io.study import load_study
    from kinedyn.sizing.study import size_study

    gb = {g.name: g for g in read_gearboxes(example_path("gearboxes_example.csv"))}[j3["best"]["gearbox"]]
    result = size_study(load_study(study), replace_spec(load_study(study)))
    tr = result.selection.joints[2].transmission
    assert tr.name == j3["screw"]["screw"]["name"]
    peak = float(np.abs(tr.shaft(result.cycle.joint_side(2)).tau).max())
    assert result.drive_load(2).tau.max() == pytest.approx(tr.shaft(result.cycle.joint_side(2)).tau.max(), rel=1e-15)
    assert j3["best"]["margins"]["gearbox"] == pytest.approx(gb.max_torque / peak, rel=1e-12)
    code, text, err = cli(capsys, "size", str(study), "--catalog", "example", "--gearboxes", "example", "--screws",
                          "3:example:0.4")
    part = text[text.index("Joint 3:"):text.index("Joint 4:")]
    assert re.search(rf"gearbox torque +{peak:.4g} N m", part)


def replace_spec(study):
    from dataclasses import replace

    from kinedyn.io.catalog import EXAMPLE_GEARBOXES, EXAMPLE_MOTORS, EXAMPLE_SCREWS, SizingSpec

    return replace(SizingSpec(), catalog=example_path(EXAMPLE_MOTORS), gearboxes=example_path(EXAMPLE_GEARBOXES),
                   screws=((3, example_path(EXAMPLE_SCREWS), {"length": 0.4}),))


def test_an_operating_point_past_the_no_load_speed_is_said_so_not_as_a_negative_margin():
    """The straight envelope through (rated 60 rad/s, 0.1 N m) and (no-load 80 rad/s, 0) gives -0.1 N m at
    100 rad/s: the point is past the no-load speed, which the reason says (it used to print 'margin -10')."""
    load = sz.JointLoad(tau=np.array([0.01, 0.01]), qd=np.array([0.0, 100.0]), qdd=np.zeros(2),
                        weights=np.array([0.5, 0.5]), hold=np.zeros(0))
    motor = sz.Motor("M", rated_torque=0.1, peak_torque=0.3, rated_speed=60, no_load_speed=80, rotor_inertia=0.0,
                     mass=1.0)
    c = sz.check_drive(load, motor, 1.0)
    assert c.margins["envelope"] == pytest.approx(0.1 * (80 - 100) / (80 - 60) / 0.01, rel=1e-12)  # -10
    assert "operating points outside the torque-speed envelope (beyond the no-load speed 80 rad/s)" in c.failures
