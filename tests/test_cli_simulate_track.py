"""``kinedyn simulate --track FILE`` takes the start state (the file's first sample) and the duration (its
time span) from the file; --q0, --qd0 and --duration given still override, each on its own."""

from __future__ import annotations

import json

import numpy as np
import pytest
from cli_run import cli, ok


@pytest.fixture
def line(tmp_path, capsys):
    """A traj CSV: the report's line, rest to rest (its first sample at rest)."""
    path = tmp_path / "line.csv"
    ok(capsys, "traj", "--line", "1.3", "1.3", "1.3", "2", "2.5", "2.5", "--hand-speed", "0.5", "--csv", path)
    return path


def _table(path):
    names = path.read_text().splitlines()[0].split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    return {n: data[:, i] for i, n in enumerate(names)}


def _run_json(capsys, tmp_path, name, *argv):
    out = tmp_path / f"{name}.json"
    text = ok(capsys, "simulate", *argv, "--json", out)
    return text, json.loads(out.read_text())


def _moving(tmp_path):
    """A file that starts moving, away from t = 0: t from 10 s, q1 = 0.2 sin(t - 10), qd1 given."""
    t = 10 + np.linspace(0, 1.5, 31)
    q = np.column_stack([0.2 * np.sin(t - 10), -1 + 0.1 * (t - 10), 1 + 0 * t])
    qd = np.column_stack([0.2 * np.cos(t - 10), 0.1 + 0 * t, 0 * t])
    path = tmp_path / "moving.csv"
    rows = ["t,q1,q2,q3,qd1,qd2,qd3"] + [",".join(f"{v:.17g}" for v in row) for row in np.column_stack([t, q, qd])]
    path.write_text("\n".join(rows) + "\n")
    return path, t, q, qd


def test_tracking_a_file_needs_no_start_or_duration(capsys, tmp_path, line):
    """The start is the file's first sample, the duration its span; computed torque starting on the
    trajectory follows it: every sample equals the file's q (to the integrator's tolerance)."""
    text, sim = _run_json(capsys, tmp_path, "a", "--controller", "computed-torque", "--track", line)
    f = _table(line)
    t, q = np.array(sim["t"]), np.array(sim["q"])
    assert t[0] == 0 and t[-1] == pytest.approx(f["t"][-1] - f["t"][0], rel=1e-12)
    np.testing.assert_array_equal(q[0], [f["q1"][0], f["q2"][0], f["q3"][0]])
    np.testing.assert_allclose(np.array(sim["qd"])[0], 0, atol=0)  # the file starts at rest
    # the file's samples are 0.01 s apart, as the simulation's: the same times, the same q
    n = min(t.size, f["t"].size)
    np.testing.assert_allclose(t[:n], f["t"][:n] - f["t"][0], atol=1e-12)
    np.testing.assert_allclose(q[:n], np.column_stack([f["q1"], f["q2"], f["q3"]])[:n], atol=1e-6)
    assert f"from {line}: the start state (its first sample) and the duration (its time span)" in text
    assert f"for {t[-1]:g} s, controller computed-torque" in text
    # the same run with the file's values typed gives the same numbers
    q0 = [f"{f[f'q{i}'][0]:.17g}" for i in (1, 2, 3)]
    _, typed = _run_json(capsys, tmp_path, "b", "--controller", "computed-torque", "--track", line, "--q0", *q0,
                         "--qd0", "0", "0", "0", "--duration", f"{t[-1]:.17g}")
    for key in ("t", "q", "qd", "tau"):
        np.testing.assert_array_equal(np.array(typed[key]), np.array(sim[key]), err_msg=key)


def test_the_start_of_a_moving_file_and_its_own_clock(capsys, tmp_path):
    """A file whose t starts at 10 s and which starts moving: the simulation's t = 0 is its first sample,
    the start state its q and q' there, the duration its 1.5 s; the arm stays on it."""
    path, t, q, qd = _moving(tmp_path)
    text, sim = _run_json(capsys, tmp_path, "m", "--controller", "computed-torque", "--track", path, "--dt", "0.05")
    st, sq = np.array(sim["t"]), np.array(sim["q"])
    assert st[-1] == pytest.approx(1.5, rel=1e-12) and st.size == 31
    np.testing.assert_array_equal(sq[0], q[0])
    np.testing.assert_allclose(np.array(sim["qd"])[0], qd[0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(sq, q, atol=1e-6)  # on the file's samples (Hermite through its q and q')
    np.testing.assert_allclose(np.array(sim["qd"]), qd, atol=1e-5)


def test_given_values_override_the_file_one_by_one(capsys, tmp_path, line):
    f = _table(line)
    span = f["t"][-1] - f["t"][0]
    text, sim = _run_json(capsys, tmp_path, "d", "--controller", "computed-torque", "--track", line,
                          "--duration", f"{span + 1:.17g}")
    st = np.array(sim["t"])
    assert st[-1] == pytest.approx(span + 1, rel=1e-12)
    assert f"from {line}: the start state (its first sample)\n" in text
    assert f"{line} ends at t = {span:g} s: held at its last sample after" in text
    after = st > span
    np.testing.assert_allclose(np.array(sim["q"])[after], np.tile([f["q1"][-1], f["q2"][-1], f["q3"][-1]],
                                                                  (after.sum(), 1)), atol=1e-6)  # held there
    np.testing.assert_allclose(np.array(sim["qd"])[after], 0, atol=1e-6)
    path, t, q, qd = _moving(tmp_path)
    text, sim = _run_json(capsys, tmp_path, "q", "--controller", "computed-torque", "--track", path,
                          "--q0", "0.1", "-1", "1")
    np.testing.assert_array_equal(np.array(sim["q"])[0], [0.1, -1, 1])
    np.testing.assert_allclose(np.array(sim["qd"])[0], qd[0], atol=1e-15)  # q'(0) still the file's
    assert f"from {path}: q'(0) (its first sample) and the duration (its time span)" in text
    text, sim = _run_json(capsys, tmp_path, "qd", "--controller", "computed-torque", "--track", path,
                          "--qd0", "0", "0", "0", "--duration", "1")
    np.testing.assert_array_equal(np.array(sim["qd"])[0], [0, 0, 0])
    np.testing.assert_array_equal(np.array(sim["q"])[0], q[0])
    assert f"from {path}: q(0) (its first sample)\n" in text
    text, _ = _run_json(capsys, tmp_path, "all", "--controller", "computed-torque", "--track", path,
                        "--q0", "0", "-1", "1", "--qd0", "0", "0", "0", "--duration", "1")
    assert f"from {path}" not in text


def test_pd_along_a_file_and_degrees(capsys, tmp_path, line):
    """PD along the file, printed in degrees: the start is the file's (SI) first sample, shown in deg."""
    text = ok(capsys, "simulate", "--controller", "pd", "--track", line, "--deg")
    f = _table(line)
    shown = np.degrees([f["q1"][0], f["q2"][0], f["q3"][0]])
    assert "  q(0)  = (" + ", ".join(f"{v:.4f}" for v in shown) + ") deg" in text
    assert f"from {line}: the start state (its first sample) and the duration (its time span)" in text


@pytest.mark.parametrize("argv, message", [
    ([], "--q0 is needed (the start state's q) unless --track FILE gives it"),
    (["--q0", "0", "-1", "1"], "--duration is needed (the simulated time, s) unless --track FILE gives it"),
    (["--duration", "1", "--controller", "pd", "--target", "0", "0", "0"],
     "--q0 is needed (the start state's q) unless --track FILE gives it"),
])
def test_without_a_file_the_start_and_duration_are_needed(capsys, argv, message):
    code, out, err = cli(capsys, "simulate", *argv)
    assert code == 2 and out == "" and err == f"kinedyn: error: {message}\n"


def test_a_file_whose_start_cannot_be_simulated_is_named(capsys, tmp_path):
    path = tmp_path / "fast.csv"
    path.write_text("t,q1,q2,q3,qd1,qd2,qd3\n0,0,-1,1,20000,0,0\n1,0.1,-1,1,0,0,0\n")
    code, out, err = cli(capsys, "simulate", "--controller", "computed-torque", "--track", path)
    assert code == 2 and out == "" and err.count("\n") == 1
    assert err.startswith("kinedyn: error: ") and f"{path}: the first sample's qd (the start without --qd0) must be " \
        "within +-10000 rad/s" in err and "got 20000 rad/s (joint 1)" in err
    code, _, err = cli(capsys, "simulate", "--track", path)
    assert code == 2 and "do not apply to --controller zero" in err  # a file only tracks


def test_help_says_where_the_defaults_come_from(capsys):
    with pytest.raises(SystemExit):
        cli(capsys, "simulate", "--help")
    text = " ".join(capsys.readouterr().out.split())
    assert "needed unless --track FILE, whose first sample is the default" in text
    assert "needed unless --track FILE, whose time span is the default" in text
