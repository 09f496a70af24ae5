"""Audit 2: ``kinedyn size --fastest --payload`` on the report's study, recomputed here: the motion from
the cubic's formula played k times slower (q'/k, q''/k^2), Pinocchio's torques (the optional oracle
``pinocchio``: this test fails, not skips, without it) with a point mass added at the tool as one more
rigid body, the motor-side torque of docs/sizing.md through the chosen drive, and the documented
checks; the factor and the masses are then found here by bisection and compared."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from audit_arms import pin_model
from cli_run import cli
from test_audit2_report import report_cubic
from test_audit2_sizing import DATA, _read_csv, _trapz

import kinedyn as kd


def _torques(robot, q, qd, qdd, extra_mass=0.0):
    """Pinocchio's inverse dynamics, with a point mass ``extra_mass`` at the tool point."""
    import pinocchio as pin

    model = pin_model(robot)
    if extra_mass:
        tool = model.frames[model.getFrameId("tool")]
        model.appendBodyToJoint(tool.parentJoint, pin.Inertia(extra_mass, np.array(tool.placement.translation),
                                                              np.zeros((3, 3))), pin.SE3.Identity())
    data = model.createData()
    tau = np.array([pin.rnea(model, data, a, b, c) for a, b, c in zip(q, qd, qdd, strict=True)])
    g = np.array(pin.computeGeneralizedGravity(model, data, q[-1]))
    return tau, g


def _ok(t, tau, qd, qdd, g, motor, N, eta, safety=1.0):
    """The documented checks of one drive (no gearbox catalogue: a ratio at ``eta``, no gear inertia)."""
    T = np.where(tau * qd >= 0, tau / (N * eta), tau * eta / N) + motor["rotor_inertia"] * N * qdd
    rms = math.sqrt(_trapz(T**2, t) / t[-1])
    w = np.abs(N * qd)
    env = motor["rated_torque"] * (motor["no_load_speed"] - w) / (motor["no_load_speed"] - motor["rated_speed"])
    with np.errstate(divide="ignore", invalid="ignore"):
        margins = [motor["rated_torque"] / rms, motor["rated_torque"] / (abs(g) / (N * eta)),
                   motor["peak_torque"] / np.abs(T).max(), np.min(env / np.abs(T))]
    return min(margins) >= safety and motor["no_load_speed"] / w.max() >= 1


@pytest.fixture(scope="module")
def report_cycle():
    robot = kd.rrr()
    return (robot, *report_cubic(robot))


def _bisect(ok, lo, hi, iters=40):
    """The boundary between ok(lo) and not ok(hi)."""
    assert ok(lo) and not ok(hi)
    for _ in range(iters):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return (lo + hi) / 2


def test_fastest_factor_and_largest_payload_by_hand(capsys, report_cycle):
    robot, t, q, qd, qdd = report_cycle
    code, out, err = cli(capsys, "size", "--catalog", "example", "--fastest", "--payload", "0:0.2:0.05", "--json")
    assert code == 0, err
    d = json.loads(out)
    motors = {m["name"]: m for m in _read_csv(DATA / "motors_example.csv")}
    eta = d["options"]["efficiency"]
    drives = [(motors[j["best"]["motor"]], j["best"]["ratio"]) for j in d["joints"]]

    def fits(k, mass=0.0):
        tau, g = _torques(robot, q, qd / k, qdd / k**2, mass)
        return [_ok(t * k, tau[:, j], qd[:, j] / k, qdd[:, j] / k**2, g[j], m, N, eta) for j, (m, N) in
                enumerate(drives)]

    assert all(fits(1.0))
    # the fastest: the smallest k at which every drive stays feasible (here a single boundary in k)
    k = d["fastest"]["factor"]
    assert all(fits(k * (1 + 1e-6))) and not all(fits(k * 0.99))
    mine = _bisect(lambda x: all(fits(x)), 1.0, 0.3)
    assert k == pytest.approx(mine, rel=1e-4)
    assert d["fastest"]["durations"] == pytest.approx([k], rel=1e-12)
    # the largest payload per joint: the boundary of its drive's verdict as the mass grows
    per = d["payload"]["per_joint"]
    for j in range(3):
        if per[j] is None:     # carries the whole grid
            assert fits(1.0, 0.2)[j]
            continue
        mine = _bisect(lambda m, j=j: fits(1.0, m)[j], 0.0, 0.2)
        assert per[j] == pytest.approx(mine, rel=1e-3, abs=1e-6), j
    assert d["payload"]["mass"] == pytest.approx(min(x for x in per if x is not None), rel=1e-12)
    np.testing.assert_array_equal(d["payload"]["feasible"],
                                  [fits(1.0, m) for m in d["payload"]["grid"]])


def _shown(x):
    """The table's number: 4 significant digits, whole numbers from 10^4 on."""
    return f"{x:.0f}" if 1e4 <= abs(x) < 1e7 else f"{x:.4g}"


def test_a_degree_study_prints_degrees_and_rpm_and_writes_si(capsys, tmp_path):
    """A robot file in degrees: the study's joint values are degrees, the JSON stays SI (rad/s), the table
    prints deg/s with the rpm beside it, and the motor side is N times the joint's speed in both."""
    from pathlib import Path

    arm = Path(__file__).parent / "data" / "engineer_arm.toml"
    (tmp_path / "s.toml").write_text(
        f'title = "deg"\nrobot = "{arm}"\ndt = 0.01\n[[motion]]\nname = "m"\nkind = "joint"\n'
        'from_q = [0, 30, -60, 0]\nto_q = [90, 60, -30, 45]\nprofile = "quintic"\nduration = 1.0\n')
    D = np.radians([90.0, 30.0, 30.0, 45.0])
    code, out, err = cli(capsys, "size", tmp_path / "s.toml", "--catalog", "example", "--json")
    d = json.loads(out)
    w = 1.875 * D / 1.0                                   # the quintic's peak speed, rad/s
    np.testing.assert_allclose(d["requirements"]["peak_speed"], w, rtol=1e-9)
    w = np.array(d["requirements"]["peak_speed"])         # (rpm 28.125 rounds either way by an ulp of w)
    code, text, err = cli(capsys, "size", tmp_path / "s.toml", "--catalog", "example")
    rows = [x.split() for x in text.splitlines() if x.strip()[:1].isdigit() and x.rstrip().endswith("deg/s^2")]
    assert len(rows) == 4
    for j, row in enumerate(rows):
        assert row[5] == f"{math.degrees(w[j]):.4g}" and row[6] == f"{w[j] * 30 / math.pi:.4g}", row
    for j, block in enumerate(text.split("\nJoint ")[1:]):
        N = d["joints"][j]["best"]["ratio"]
        assert d["joints"][j]["best"]["peak_speed"] == pytest.approx(N * w[j], rel=1e-12)
        line = next(x for x in block.splitlines() if x.strip().startswith("speed"))
        assert f"{_shown(math.degrees(N * w[j]))} deg/s ({_shown(N * w[j] * 30 / math.pi)} rpm)" in line, line
