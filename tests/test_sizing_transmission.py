"""A prismatic joint (a slider) sized through its screw or belt pulley / rack pinion, optionally after a
gearbox: the motor-side numbers against formulas derived by hand here (not the code under test), on a
one-joint vertical slider and on the SCARA's quill, through ``kinedyn size`` as a user runs it; a slider
with no transmission is refused with one line saying what to give."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from cli_run import cli

from kinedyn import sizing as sz
from kinedyn.io.catalog import example_path, read_motors

HEADER = "name,rated_torque,peak_torque,rated_speed,no_load_speed,rotor_inertia,mass"
G = 9.81
SCARA = Path(__file__).parent / "data" / "scara_cobra_like.urdf"


def quintic(D, T, dt):
    """Rest-to-rest quintic over D in T, sampled every dt: t, x, v, a (textbook form)."""
    t = np.linspace(0.0, T, int(round(T / dt)) + 1)
    s = t / T
    return t, D * (10 * s**3 - 15 * s**4 + 6 * s**5), D / T * (30 * s**2 - 60 * s**3 + 30 * s**4), \
        D / T**2 * (60 * s - 180 * s**2 + 120 * s**3)


def trapezoid_rms(t, x):
    return math.sqrt(float(np.sum((x[1:] ** 2 + x[:-1] ** 2) / 2 * np.diff(t))) / float(t[-1] - t[0]))


# ---------------------------------------------------------------------------- a vertical slider
M_SLIDER = 2.0  # kg, the carriage, lifted straight up
SLIDER = f"""name = "vertical slider"
[[link]]
alpha = 0.0
a = 0.0
d = 0.0
theta = 0.0
joint = "prismatic"
limits = [0.0, 0.5]
mass = {M_SLIDER}
com = [0.0, 0.0, 0.0]
inertia = [[0.001, 0.0, 0.0], [0.0, 0.001, 0.0], [0.0, 0.0, 0.001]]
"""


def _slider_study(tmp_path, extra=""):
    (tmp_path / "slider.toml").write_text(SLIDER)
    (tmp_path / "one.csv").write_text(HEADER + "\nBIG,2.0,6.0,300,400,3.0e-5,1.0\n")
    study = tmp_path / "s.toml"
    study.write_text('robot = "slider.toml"\ndt = 0.01\n\n[[motion]]\nkind = "joint"\nfrom_q = [0.0]\n'
                     'to_q = [0.2]\nduration = 1.0\nprofile = "quintic"\n' + extra)
    return study


def test_a_screw_after_a_gearbox_on_a_vertical_slider_by_hand(tmp_path, capsys):
    """Lifting m with a quintic (0.2 m in 1 s): F = m (g + a) > 0 and v >= 0, so the motor drives all along and
    T(t) = m (g + a) / (N k eta eta_s) + (J_s / (N eta) + J_m N) k a with k = 2 pi / lead. Peak at the largest a
    (10 sqrt(3) / 3 D / T^2), RMS^2 = A^2 + B^2 mean(a^2) (mean a = 0; mean a^2 = 120/7 D^2 / T^4 for the exact
    quintic), holding m g / (N k eta eta_s), motor speed N k 15 D / (8 T)."""
    study = _slider_study(tmp_path)
    lead, eta_s, J_s, N, eta, J_m = 0.02, 0.85, 4e-6, 2.0, 0.9, 3.0e-5
    code, out, err = cli(capsys, "size", str(study), "--catalog", str(tmp_path / "one.csv"), "--ratios", "2",
                         "--efficiency", "0.9", "--screw", f"1:{lead}:{eta_s}:{J_s}", "--json")
    assert code == 0, err
    best = json.loads(out)["joints"][0]["best"]
    k = 2 * math.pi / lead
    D, T = 0.2, 1.0
    a_max = 10 * math.sqrt(3) / 3 * D / T**2
    A = M_SLIDER * G / (N * k * eta * eta_s)
    B = M_SLIDER / (N * k * eta * eta_s) + (J_s / (N * eta) + J_m * N) * k
    assert best["ratio"] == 2.0 and best["motor"] == "BIG"
    assert best["peak_torque"] == pytest.approx(A + B * a_max, rel=1e-4)       # the sampled peak sits near a_max
    assert best["rms_torque"] == pytest.approx(math.sqrt(A**2 + B**2 * 120 / 7 * D**2 / T**4), rel=1e-4)
    assert best["holding_torque"] == pytest.approx(A, rel=1e-12)
    assert best["peak_speed"] == pytest.approx(N * k * 15 * D / (8 * T), rel=1e-12)
    # the sampled cycle by the same hand formula, to the last digit
    t, _, v, a = quintic(D, T, 0.01)
    Tm = M_SLIDER * (G + a) / (N * k * eta * eta_s) + (J_s / (N * eta) + J_m * N) * k * a
    assert best["peak_torque"] == pytest.approx(np.abs(Tm).max(), rel=1e-9)
    assert best["rms_torque"] == pytest.approx(trapezoid_rms(t, Tm), rel=1e-9)
    # the inertia ratio: the carriage seen from the motor, (m / k^2 + J_s) / N^2 over J_m
    assert best["inertia_ratio"] == pytest.approx((M_SLIDER / k**2 + J_s) / N**2 / J_m, rel=1e-6)
    # and the text a user reads says the same, with the screw named
    code, text, err = cli(capsys, "size", str(study), "--catalog", str(tmp_path / "one.csv"), "--ratios", "2",
                          "--efficiency", "0.9", "--screw", f"1:{lead}:{eta_s}:{J_s}")
    assert code == 0, err
    assert ("Joint 1: BIG + ratio 2 on a screw, lead 20 mm (314.2 rad/m), efficiency 0.85, back-driven 0.824, "
            "inertia 4e-06 kg m^2") in text  # back-driven 2 - 1 / 0.85
    speed = re.search(r"speed +([\d.]+) rad/s \(([\d.]+) rpm\)", text[text.index("Joint 1:"):])
    assert float(speed.group(1)) == pytest.approx(N * k * 15 * D / 8, rel=1e-3)
    shaft = re.split(r"\s{2,}", text[text.index("On each slider's screw"):].splitlines()[2].strip())
    # the shaft table: peak |T| on the screw alone, m (g + a_max) / (k eta_s) + J_s k a_max, and 15 D / 8 k rad/s
    assert shaft[1:3] == ["screw, lead 20 mm", f"0.85/{2 - 1 / 0.85:.3g}"]
    assert float(shaft[3]) == pytest.approx(
        (M_SLIDER * (G + a_max) / (k * eta_s) + J_s * k * a_max), rel=1e-3)


def test_the_largest_payload_through_a_pinion_by_hand(tmp_path, capsys):
    """A belt pulley r = 20 mm (k = 1 / r) with the motor on it (--ratios 1): the payload p on the carriage adds
    to m. Each check bounds the mass m + p by hand: peak (m + p)(g + a_max) r / eta_s + J_m a_max / r <= peak
    torque, holding (m + p) g r / eta_s <= rated, RMS a quadratic in (m + p); the smallest bound is the answer."""
    study = _slider_study(tmp_path)
    r, eta_s, J_m = 0.02, 0.95, 3.0e-5
    (tmp_path / "m.csv").write_text(HEADER + f"\nM,0.5,1.2,300,400,{J_m},1.0\n")
    code, out, err = cli(capsys, "size", str(study), "--catalog", str(tmp_path / "m.csv"), "--ratios", "1",
                         "--efficiency", "1", "--pinion", f"1:{r}:{eta_s}", "--payload", "0:10:0.5", "--json")
    assert code == 0, err
    got = json.loads(out)["payload"]["mass"]
    D = 0.2
    a_max = 10 * math.sqrt(3) / 3 * D
    mean_a2 = 120 / 7 * D**2
    peak = (1.2 - J_m * a_max / r) / ((G + a_max) * r / eta_s)
    hold = 0.5 / (G * r / eta_s)
    # RMS: T = c m + d a with c = (g + a) r / eta_s: mean T^2 = c0^2 m^2 ... written out: A = m g r/eta_s,
    # B = m r/eta_s + J_m / r; A^2 + B^2 mean_a2 = 0.25
    u = r / eta_s
    qa, qb, qc = G**2 * u**2 + u**2 * mean_a2, 2 * u * (J_m / r) * mean_a2, (J_m / r) ** 2 * mean_a2 - 0.25
    rms = (-qb + math.sqrt(qb**2 - 4 * qa * qc)) / (2 * qa)
    total = min(peak, hold, rms)
    assert got == pytest.approx(total - M_SLIDER, rel=2e-3)  # the sampled peak sits within 0.1 % of a_max


# ---------------------------------------------------------------------------- the SCARA's quill
def _scara_study(tmp_path, extra=""):
    study = tmp_path / "scara.toml"
    study.write_text(f'robot = "{SCARA.as_posix()}"\ndt = 0.01\n\n[[motion]]\nkind = "joint"\n'
                     'from_q = [0.0, 0.5, 0.02, 0.0]\nto_q = [1.0, -0.5, 0.18, 1.0]\nduration = 1.0\n'
                     'profile = "quintic"\n' + extra)
    return study


def test_the_scara_quill_through_a_screw_by_hand(tmp_path, capsys):
    """Every SCARA axis is vertical, so the quill and the flange below it (1.3 kg) accelerate vertically with
    the quill alone: the quill moves down (direction -1) and its joint force is F = m (q3'' - g) < 0, whatever
    the other joints do. Going down, F v <= 0: the load drives back (F eta_s' / k on the screw with the back
    efficiency eta_s' = 2 - 1 / eta_s of a screw given by its efficiency alone, then times eta through the
    gearbox), except at the rest ends (v = 0) where the conservative F / (k eta_s), / (N eta) holds."""
    m = 1.0 + 0.3  # quill and flange link (tests/data/scara_cobra_like.urdf)
    study = _scara_study(tmp_path)
    lead, eta_s, J_s, N, eta = 0.02, 0.9, 2e-5, 4.0, 0.9
    code, out, err = cli(capsys, "size", str(study), "--catalog", "example", "--ratios", "4", "--efficiency", "0.9",
                         "--screw", f"3:{lead}:{eta_s}:{J_s}", "--json")
    assert code == 0, err
    data = json.loads(out)
    j3 = data["joints"][2]["best"]
    J_m = {mo.name: mo.rotor_inertia for mo in read_motors(example_path("motors_example.csv"))}[j3["motor"]]
    k = 2 * math.pi / lead
    t, x, v, a = quintic(0.16, 1.0, 0.01)
    F = m * (a - G)
    drive = F * v >= 0
    tau_s = np.where(drive, F / (k * eta_s), F * (2 - 1 / eta_s) / k) + J_s * k * a
    Tm = np.where(tau_s * v >= 0, tau_s / (N * eta), tau_s * eta / N) + J_m * N * k * a
    assert drive[[0, -1]].all() and not drive[1:-1].any()
    assert j3["ratio"] == 4.0
    assert j3["peak_torque"] == pytest.approx(np.abs(Tm).max(), rel=1e-9)
    assert j3["holding_torque"] == pytest.approx(m * G / (N * k * eta * eta_s), rel=1e-9)
    assert j3["rms_torque"] == pytest.approx(trapezoid_rms(t, Tm), rel=1e-9)
    assert j3["peak_speed"] == pytest.approx(N * k * 15 / 8 * 0.16, rel=1e-12)
    (shaft,) = data["shafts"]
    assert shaft["joint"] == 3 and shaft["load_inertia"] == pytest.approx(m / k**2 + J_s, rel=1e-9)
    assert shaft["peak_torque"] == pytest.approx(np.abs(tau_s).max(), rel=1e-9)
    (tr,) = data["options"]["transmissions"]
    assert {key: tr[key] for key in ("joint", "kind", "lead", "radius", "ratio", "efficiency", "inertia")} == {
        "joint": 3, "kind": "screw", "lead": lead, "radius": None, "ratio": k, "efficiency": eta_s, "inertia": J_s}
    assert tr["back_efficiency"] == pytest.approx(2 - 1 / eta_s, rel=1e-15) and tr["self_locking"] is False
    # the revolute joints do not depend on joint 3's screw
    code, out, err = cli(capsys, "size", str(study), "--catalog", "example", "--ratios", "4", "--efficiency", "0.9",
                         "--pinion", "3:0.01", "--json")
    other = json.loads(out)["joints"]
    assert code == 0 and [other[i]["best"] for i in (0, 1, 3)] == [data["joints"][i]["best"] for i in (0, 1, 3)]
    assert other[2]["best"]["peak_speed"] == pytest.approx(N * 15 / 8 * 0.16 / 0.01, rel=1e-12)


def test_a_gearbox_before_a_screw_is_checked_against_the_screw_torque(tmp_path, capsys):
    """The gearbox's max_torque (N m at its output) is compared with the screw shaft's torque, not with the
    slider's force in N: 12.75 N on a 20 mm screw is 0.045 N m."""
    study = _scara_study(tmp_path)
    code, out, err = cli(capsys, "size", str(study), "--catalog", "example", "--gearboxes", "example",
                         "--screw", "3:0.02", "--json")
    assert code == 0, err
    data = json.loads(out)
    j3 = data["joints"][2]["best"]
    gb = {g["name"]: g for g in _gearboxes()}[j3["gearbox"]]
    shaft = data["shafts"][0]["peak_torque"]
    assert shaft == pytest.approx(1.3 * G / (2 * math.pi / 0.02 * 0.9), rel=1e-9)  # holding, the conservative way
    assert j3["margins"]["gearbox"] == pytest.approx(gb["max_torque"] / shaft, rel=1e-9)


def _gearboxes():
    from kinedyn.io.catalog import read_gearboxes

    return [{"name": g.name, "max_torque": g.max_torque} for g in read_gearboxes(example_path("gearboxes_example.csv"))]


def test_a_study_table_gives_the_transmission_and_the_option_overrides_it(tmp_path, capsys):
    study = _scara_study(tmp_path, '\n[sizing]\ncatalog = "' + example_path("motors_example.csv").as_posix()
                         + '"\n\n[[sizing.transmission]]\njoint = 3\nradius = 0.015\nefficiency = 0.95\n')
    code, out, err = cli(capsys, "size", str(study), "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["options"]["transmissions"][0]["radius"] == 0.015
    assert data["shafts"][0]["peak_speed"] == pytest.approx(15 / 8 * 0.16 / 0.015, rel=1e-12)
    code, out, err = cli(capsys, "size", str(study), "--json", "--screw", "3:0.01")
    assert code == 0, err
    (t,) = json.loads(out)["options"]["transmissions"]
    assert {key: t[key] for key in ("joint", "kind", "lead", "radius", "ratio", "efficiency", "inertia")} == {
        "joint": 3, "kind": "screw", "lead": 0.01, "radius": None, "ratio": 2 * math.pi / 0.01, "efficiency": 0.9,
        "inertia": 0.0}


def test_a_slider_without_a_transmission_is_refused_in_one_line_and_nothing_is_written(tmp_path, capsys):
    study = _scara_study(tmp_path)
    js = tmp_path / "out.json"
    code, out, err = cli(capsys, "size", str(study), "--catalog", "example", "--json", str(js))
    assert code == 2 and not js.exists() and out == ""
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert "joint 3 is prismatic (its force in N is no motor's torque)" in err
    assert "--screw 3:LEAD with the lead in m per revolution" in err and "--pinion 3:RADIUS in m" in err
    # without a catalogue the joint-side needs stand (N, m/s), and the ratio table says what to give
    code, out, err = cli(capsys, "size", str(study))
    assert code == 0, err
    rows = [re.split(r"\s{2,}", line.strip()) for line in out.splitlines() if line.startswith("  EX-")]
    assert rows and all(r[4] == "-" for r in rows)  # joint 3's column
    assert "No ratios for joint 3: joint 3 is prismatic" in out


@pytest.mark.parametrize("argv, words", [
    (["--screw", "3"], "--screw must be JOINT:LEAD[:EFFICIENCY[:INERTIA]] (LEAD in m per revolution"),
    (["--screw", "3:x"], "--screw must be JOINT:LEAD"),
    (["--screw", "3:0"], "--screw 3:0: lead must be a number > 0"),
    (["--screw", "3:0.01:1.5"], "efficiency must be a number from 0.01 to 1"),
    (["--pinion", "3:0.01:0.9:-1"], "inertia must be a number >= 0 and at most 1e+06 kg m^2, got -1"),
    (["--screw", "2:0.01"], "joint 2 is revolute: a screw or pinion drives a prismatic joint"),
    (["--screw", "5:0.01"], "--screw 5:0.01: joint 5: the arm has joints 1 to 4"),
    (["--screw", "3:0.01", "--pinion", "3:0.01"], "joint 3 is given twice"),
])
def test_bad_transmission_options(tmp_path, capsys, argv, words):
    code, out, err = cli(capsys, "size", str(_scara_study(tmp_path)), "--catalog", "example", *argv)
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1, err


@pytest.mark.parametrize("table, words", [
    ("joint = 3\nlead = 0.01\nradius = 0.01\n", "sizing.transmission 1: give lead (m per revolution of a screw) "
                                                 "or radius"),
    ("joint = 3\n", "give lead"),
    ("joint = 0\nlead = 0.01\n", "joint must be a joint number from 1, got 0"),
    ("joint = 3\nlead = \"2 mm\"\n", "lead must be a number, got \"2 mm\""),
    ("joint = 3\nlead = 0.01\npitch = 1\n", "unknown key 'pitch'"),
    ("joint = 3\nlead = -0.01\n", "lead must be a number > 0"),
    ("joint = 1\nlead = 0.01\n", "joint 1 is revolute"),
])
def test_bad_transmission_tables(tmp_path, capsys, table, words):
    study = _scara_study(tmp_path, "\n[[sizing.transmission]]\n" + table)
    code, out, err = cli(capsys, "size", str(study))
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1, err
    assert str(study) in err


def test_the_shaft_history_by_hand():
    """Transmission.shaft on a made-up history: each sample by the formula, both power directions."""
    F = np.array([10.0, -4.0, 6.0, -2.0])
    v = np.array([0.1, 0.2, -0.1, -0.3])
    a = np.array([1.0, -2.0, 0.5, 0.0])
    load = sz.JointLoad(tau=F, qd=v, qdd=a, weights=np.full(4, 0.25), hold=np.array([3.0]), revolute=False,
                        load_inertia=2.0)
    tr = sz.Transmission(radius=0.05, efficiency=0.8, inertia=1e-4)
    s = tr.shaft(load)
    k = 20.0
    want = [10 / (k * 0.8), -4 * 0.8 / k, 6 * 0.8 / k, -2 / (k * 0.8)]  # a pinion: back efficiency = forward
    np.testing.assert_allclose(s.tau, np.array(want) + 1e-4 * k * a, rtol=1e-14)
    np.testing.assert_allclose(s.qd, k * v, rtol=1e-15)
    np.testing.assert_allclose(s.qdd, k * a, rtol=1e-15)
    assert s.hold[0] == pytest.approx(3.0 / (k * 0.8)) and s.load_inertia == pytest.approx(2.0 / k**2 + 1e-4)
    assert sz.Transmission(lead=0.005).ratio == pytest.approx(2 * math.pi / 0.005, rel=1e-15)


def test_the_library_leaves_a_slider_without_a_transmission_unsized():
    import kinedyn as kd
    from kinedyn.io.catalog import read_motors as rm

    robot = kd.load_robot(SCARA)
    t, q, qd, qdd = kd.plan(robot, start_q=[0.0, 0.5, 0.02, 0.0], end_q=[1.0, -0.5, 0.18, 1.0]).sample(0.01)
    cyc = sz.duty_cycle(robot, [(t, q, qd, qdd)])
    sel = sz.select_drives(cyc, rm(example_path("motors_example.csv")))
    assert sel.unsized == (2,) and not sel.feasible and sel.joints[2].best is None
    assert "joint 3 is prismatic" in sel.joints[2].note
    assert all(sel.joints[i].best is not None for i in (0, 1, 3))
    screw = sz.select_drives(cyc.with_transmissions([None, None, sz.Transmission(lead=0.02), None]),
                             rm(example_path("motors_example.csv")))
    assert screw.feasible and screw.unsized == ()
    with pytest.raises(kd.InputError, match="joint 1 is revolute"):
        cyc.with_transmissions([sz.Transmission(lead=0.02), None, None, None])


def test_the_report_names_what_a_slider_needs_and_sizes_it_with_its_screw(tmp_path):
    from dataclasses import replace

    from kinedyn.io.study import load_study
    from kinedyn.report.build import build_report

    study = replace(load_study(_scara_study(tmp_path)), sections=("sizing",), formats=("md",))
    md = (build_report(study, tmp_path / "r", animation=False, parallel=False) / "report.md").read_text()
    row = next(line for line in md.splitlines() if line.startswith("| 3 | none"))
    assert "joint 3 is prismatic" in row
    study = load_study(_scara_study(tmp_path, "\n[[sizing.transmission]]\njoint = 3\nlead = 0.02\n"))
    study = replace(study, sections=("sizing",), formats=("md",))
    md = (build_report(study, tmp_path / "r2", animation=False, parallel=False) / "report.md").read_text()
    assert not any(line.startswith("| 3 | none") for line in md.splitlines())
