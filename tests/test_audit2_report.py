"""Audit 2: the numbers of ``kinedyn analyze`` (its motion CSV, results.json and the HTML's tables)
against routes worked out here: the arm's closed-form IK from Craig's formulas (checked by the DH
forward kinematics of tests/audit_arms.py), the cubic from its formula, the torques and their parts
from Pinocchio (the optional oracle ``pinocchio``: these tests fail, not skip, without it), the RMS as a
trapezoid integral. One run of the report's own study, written as HTML, CSV and JSON only."""

from __future__ import annotations

import csv
import html
import json
import math
import re

import numpy as np
import pytest
from audit_arms import dh_fk, pin_model

import kinedyn as kd

PI = math.pi


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    d = tmp_path_factory.mktemp("audit2_report")
    from kinedyn.cli import main

    assert main(["init-study", str(d / "study.toml")]) in (0, None)
    text = (d / "study.toml").read_text()
    text, k = re.subn(r"(?m)^formats = .*$", 'formats = ["html", "csv", "json"]', text)
    assert k == 1
    # only the sections whose numbers are checked here (the equations, read-out, sizing and errata take long)
    text, k = re.subn(r"(?m)^include = .*$", 'include = ["arm", "fk", "ik", "trajectory", "dynamics", "requirements"]',
                      text)
    assert k == 1
    (d / "study.toml").write_text(text)
    assert main(["analyze", str(d / "study.toml"), "-o", str(d / "out"), "--no-animation", "-q"]) in (0, None)
    out = d / "out"
    page = (out / "report.html").read_text()
    page = re.sub(r"<(script|style)[^>]*>.*?</\1>", "", page, flags=re.S)
    page = re.sub(r"<img[^>]*>", "", page)
    txt = re.sub(r"\s+", " ", html.unescape(re.sub(r"<[^>]+>", " ", page)))
    with open(out / "data" / "motion1.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    columns = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    return {"text": txt, "json": json.loads((out / "data" / "results.json").read_text()), "csv": columns}


def craig_ik(robot, p):
    """The waist-shoulder-elbow arm's four solutions, Craig ch. 4 (as the report writes them), by label."""
    L1, L2, L3 = robot.links[0].d, robot.links[2].a, np.array(robot.T_tool)[0, 3]
    x, y, z = p
    c3 = (x * x + y * y + (z - L1) ** 2 - L2**2 - L3**2) / (2 * L2 * L3)
    out = {}
    for side, q1 in (("front", math.atan2(y, x)), ("back", math.atan2(y, x) + PI)):
        for elbow in ("up", "down"):
            sign = -1 if (side, elbow) in (("front", "up"), ("back", "down")) else 1
            q3 = sign * math.acos(c3)
            u, w = -(x * math.cos(q1) + y * math.sin(q1)), z - L1
            q2 = math.atan2(u, w) - math.atan2(L3 * math.sin(q3), L2 + L3 * math.cos(q3))
            q = (np.array([q1, q2, q3]) + PI) % (2 * PI) - PI
            np.testing.assert_allclose(dh_fk(robot, q)[:3, 3], p, atol=1e-12)   # FK written from the DH definition
            out[f"{side}-{elbow}"] = q
    return out


def _pin_parts(robot, q, qd, qdd):
    import pinocchio as pin

    model = pin_model(robot)
    data = model.createData()
    parts = {"inertial": [], "coriolis": [], "gravity": []}
    for a, b, c in zip(q, qd, qdd, strict=True):
        M = pin.crba(model, data, a)
        M = np.triu(M) + np.triu(M, 1).T
        g = pin.computeGeneralizedGravity(model, data, a).copy()
        h = pin.nonLinearEffects(model, data, a, b).copy()
        parts["inertial"].append(M @ c)
        parts["coriolis"].append(h - g)
        parts["gravity"].append(g)
    return {k: np.array(v) for k, v in parts.items()}


def report_cubic(robot):
    """The report's motion, written here: t (101,) s and q, q', q'' (101, 3) of the rest-to-rest cubic in 1 s
    between Craig's front-down solutions of (1.3, 1.3, 1.3) and (2, 2.5, 2.5)."""
    q0 = craig_ik(robot, (1.3, 1.3, 1.3))["front-down"]
    qf = craig_ik(robot, (2.0, 2.5, 2.5))["front-down"]
    t = np.linspace(0.0, 1.0, 101)
    s, d = t[:, None], qf - q0
    return t, q0 + d * (3 * s**2 - 2 * s**3), d * (6 * s - 6 * s**2), d * (6 - 12 * s)


@pytest.fixture(scope="module")
def motion():
    """The report's motion from here: a rest-to-rest cubic between Craig's front-down solutions, 1 s."""
    robot = kd.rrr()
    t, q, qd, qdd = report_cubic(robot)
    parts = _pin_parts(robot, q, qd, qdd)
    tau = parts["inertial"] + parts["coriolis"] + parts["gravity"]
    return dict(robot=robot, q0=q[0], qf=q[-1], t=t, q=q, qd=qd, qdd=qdd, parts=parts, tau=tau)


def _num(x):
    return f"{x:.4f}"


def test_ik_tables_are_craigs_solutions(report):
    robot = kd.rrr()
    txt = report["text"]
    for p in ((1.3, 1.3, 1.3), (2.0, 2.5, 2.5)):
        sols = craig_ik(robot, p)
        head = f"Target ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) m, solved in closed form"
        assert head in txt
        table = txt[txt.index(head):][:600]
        for label, q in sols.items():
            m = re.search(rf"{label} (\S+) (\S+) (\S+) yes (\S+)", table)
            assert m, (label, table)
            assert [float(v) for v in m.groups()[:3]] == pytest.approx(list(q), abs=5.1e-5), label
            assert float(m.group(4)) < 1e-12
        # and results.json holds the same solutions unrounded
        ik = next(x for x in report["json"]["ik"] if x["target"] == list(p))
        for s in ik["solutions"]:
            np.testing.assert_allclose(s["q"], sols[s["branch"]], atol=1e-12)
            assert s["valid"]


def test_motion_csv_and_json_are_the_cubic_and_pinocchios_torques(report, motion):
    c, m = report["csv"], report["json"]["motions"][0]
    np.testing.assert_allclose(c["t"], motion["t"], atol=1e-12)
    for k, key in (("q", "q"), ("qd", "qd"), ("qdd", "qdd")):
        got = np.stack([c[f"{k}{i}"] for i in (1, 2, 3)], 1)
        np.testing.assert_allclose(got, motion[key], atol=1e-12, err_msg=k)
        np.testing.assert_allclose(m[k], motion[key], atol=1e-12, err_msg=k)
    np.testing.assert_allclose(m["q0"], motion["q0"], atol=1e-12)
    np.testing.assert_allclose(m["qf"], motion["qf"], atol=1e-12)
    hand = np.array([dh_fk(motion["robot"], x)[:3, 3] for x in motion["q"]])
    np.testing.assert_allclose(np.stack([c["x"], c["y"], c["z"]], 1), hand, atol=1e-12)
    np.testing.assert_allclose(hand[[0, -1]], [[1.3, 1.3, 1.3], [2.0, 2.5, 2.5]], atol=1e-12)  # the end points
    for part, want in motion["parts"].items():
        got = np.stack([c[f"tau{i}_{part}"] for i in (1, 2, 3)], 1)
        np.testing.assert_allclose(got, want, atol=1e-12, err_msg=part)
    tau = np.stack([c[f"tau{i}"] for i in (1, 2, 3)], 1)
    np.testing.assert_allclose(tau, motion["tau"], atol=1e-12)
    np.testing.assert_allclose(np.stack([c[f"power{i}"] for i in (1, 2, 3)], 1), motion["tau"] * motion["qd"],
                               atol=1e-12)
    # peaks and RMS of the JSON, from the samples here
    t = motion["t"]
    rms = np.sqrt(np.sum(np.diff(t)[:, None] * (motion["tau"][1:] ** 2 + motion["tau"][:-1] ** 2) / 2, 0) / t[-1])
    np.testing.assert_allclose(m["peak_tau"], np.abs(motion["tau"]).max(0), rtol=1e-12)
    np.testing.assert_allclose(m["rms_tau"], rms, rtol=1e-12)
    np.testing.assert_allclose(m["peak_tau_t"], t[np.abs(motion["tau"]).argmax(0)], atol=1e-12)
    d = motion["qf"] - motion["q0"]
    np.testing.assert_allclose(m["peak_qd"], 1.5 * np.abs(d), rtol=1e-12)     # the cubic's 3 d / (2 T)
    np.testing.assert_allclose(m["peak_qdd"], 6 * np.abs(d), rtol=1e-12)      # 6 d / T^2 at the ends
    np.testing.assert_allclose(m["coefficients"], np.stack([motion["q0"], 0 * d, 3 * d, -2 * d], 1), atol=1e-12)
    req = report["json"]["requirements"]
    np.testing.assert_allclose(req["peak_torque"], np.abs(motion["tau"]).max(0), rtol=1e-12)
    np.testing.assert_allclose(req["rms_torque"], rms, rtol=1e-12)


def test_html_tables_show_those_numbers(report, motion):
    txt = report["text"]
    q0, qf, tau, t = motion["q0"], motion["qf"], motion["tau"], motion["t"]
    assert (f"q 0 = ({', '.join(_num(v) for v in q0)}), q f = ({', '.join(_num(v) for v in qf)}) rad" in txt)
    d = qf - q0
    for i in range(3):    # the polynomial table: q_i(t) = q0 + 3 d t^2 - 2 d t^3
        a2, a3 = 3 * d[i], -2 * d[i]
        want = (f"q {i + 1} ( t ) = {_num(q0[i]).replace('-', '− ')} {'+' if a2 >= 0 else '−'} {_num(abs(a2))} t 2 "
                f"{'+' if a3 >= 0 else '−'} {_num(abs(a3))} t 3")
        assert want in txt, want
    # the torque table at each joint's peak |tau|: M qdd, C qd, g, tau, RMS, peak |tau q'|
    rms = np.sqrt(np.sum(np.diff(t)[:, None] * (tau[1:] ** 2 + tau[:-1] ** 2) / 2, 0) / t[-1])
    P = np.abs(tau * motion["qd"]).max(0)
    for j in range(3):
        k = int(np.abs(tau[:, j]).argmax())
        vals = [motion["parts"][p][k, j] for p in ("inertial", "coriolis", "gravity")] + [tau[k, j], rms[j], P[j]]
        cells = " ".join("0" if abs(v) < 5e-5 else _num(v) for v in vals)
        assert f"{j + 1} {t[k]:.2f} {cells} N m" in txt, (j, cells)
    # the requirements table
    for j in range(3):
        peak, speed = np.abs(tau[:, j]).max(), np.abs(motion["qd"][:, j]).max()
        row = f"{j + 1} {_num(peak)} {_num(rms[j])} {_num(speed)} {_num(P[j])}"
        assert row in txt, row


def test_sweep_and_rest_hand_positions_are_the_fk(report):
    robot = kd.rrr()
    txt = report["text"]
    home = dh_fk(robot, np.zeros(3))[:3, 3]
    end = dh_fk(robot, np.full(3, PI / 3))[:3, 3]
    fmt = lambda p: ", ".join("0" if abs(v) < 5e-4 else f"{v:.3f}" for v in p)  # noqa: E731
    assert f"the hand is at ({fmt(home)}) m" in txt
    assert f"the hand moves from ({fmt(home)}) to ({fmt(end)}) m" in txt
    np.testing.assert_allclose(report["json"]["hand_at_q0"], home, atol=1e-12)



@pytest.fixture(scope="module")
def ur5e_report(tmp_path_factory):
    """The study ``kinedyn init-study --robot ur5e`` writes (two tool poses, a line between them), analysed."""
    d = tmp_path_factory.mktemp("audit2_report_ur5e")
    from kinedyn.cli import main

    assert main(["init-study", "--robot", "ur5e", str(d / "study.toml")]) in (0, None)
    text = (d / "study.toml").read_text()
    text = re.sub(r"(?m)^formats = .*$", 'formats = ["html", "csv", "json"]', text)
    text = re.sub(r"(?m)^include = .*$", 'include = ["arm", "ik", "trajectory", "dynamics", "requirements"]', text)
    (d / "study.toml").write_text(text)
    assert main(["analyze", str(d / "study.toml"), "-o", str(d / "out"), "--no-animation", "-q"]) in (0, None)
    with open(d / "out" / "data" / "motion1.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return json.loads((d / "out" / "data" / "results.json").read_text()), \
        {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def test_a_six_axis_study_ik_line_and_torques_by_independent_routes(ur5e_report):
    """UR5e: the IK tables hold EAIK's solutions (the optional oracle ``eaik``), the line's samples put the
    hand on the segment at the quintic's law and the tool on scipy's Slerp (FK written from the DH table),
    the torques are Pinocchio's."""
    from scipy.spatial.transform import Rotation, Slerp
    from test_audit2_ik import distinct, eaik_arm, wrapped

    d, c = ur5e_report
    robot = kd.ur5e()
    _, solve = eaik_arm(robot)
    for ik in d["ik"]:
        T = np.array(ik["target"])
        theirs = distinct(solve(T))
        ours = distinct(np.array([s["q"] for s in ik["solutions"] if s["reaches"]]))
        assert len(ours) == len(theirs) == 8
        for x in theirs:
            assert wrapped(np.asarray(ours) - x).max(-1).min() < 1e-6
    m = d["motions"][0]
    A, B = (np.array(ik["target"]) for ik in d["ik"])
    np.testing.assert_allclose(m["start"], A[:3, 3], atol=1e-12)
    np.testing.assert_allclose(m["end"], B[:3, 3], atol=1e-12)
    t, q, qd = np.array(m["t"]), np.array(m["q"]), np.array(m["qd"])
    u = t / m["duration"]
    s = 10 * u**3 - 15 * u**4 + 6 * u**5
    F = np.array([dh_fk(robot, x) for x in q])
    np.testing.assert_allclose(F[:, :3, 3], A[:3, 3] + s[:, None] * (B[:3, 3] - A[:3, 3]), atol=1e-9)
    slerp = Slerp([0.0, 1.0], Rotation.from_matrix(np.stack([A[:3, :3], B[:3, :3]])))
    np.testing.assert_allclose(F[:, :3, :3], slerp(s).as_matrix(), atol=1e-9)
    np.testing.assert_allclose(np.stack([c["x"], c["y"], c["z"]], 1), F[:, :3, 3], atol=1e-12)
    import pinocchio as pin

    model = pin_model(robot)
    data = model.createData()
    qdd = np.array(m["qdd"])
    tau = np.array([pin.rnea(model, data, a, b, e) for a, b, e in zip(q, qd, qdd, strict=True)])
    np.testing.assert_allclose(np.stack([c[f"tau{i}"] for i in range(1, 7)], 1), tau, atol=1e-9)
    np.testing.assert_allclose(m["peak_tau"], np.abs(tau).max(0), rtol=1e-9, atol=1e-12)
    rms = np.sqrt(np.sum(np.diff(t)[:, None] * (tau[1:] ** 2 + tau[:-1] ** 2) / 2, 0) / t[-1])
    np.testing.assert_allclose(m["rms_tau"], rms, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(d["requirements"]["peak_torque"], np.abs(tau).max(0), rtol=1e-9, atol=1e-12)
