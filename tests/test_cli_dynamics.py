"""The dynamics commands as a user runs them: output, files, exit codes."""

import json

import numpy as np
import pytest

import kinedyn
from kinedyn.cli import main
from kinedyn.dynamics import rnea, torque_components


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_dynamics_text_and_json(capsys):
    args = ["dynamics", "--q", "0.3", "-0.7", "1.1", "--qd", "0.5", "-0.4", "0.3",
            "--qdd", "1", "0.5", "-0.2"]
    code, out, err = _run(capsys, *args)
    assert code == 0 and err == ""
    assert "inertia model: isotropic" in out and "Christoffel" in out
    tau = rnea(kinedyn.rrr(), [0.3, -0.7, 1.1], [0.5, -0.4, 0.3], [1, 0.5, -0.2])
    assert f"{tau[1]:.6g}" in out
    code, out, _ = _run(capsys, *args, "--json")
    data = json.loads(out)
    np.testing.assert_allclose(data["tau"], tau, rtol=1e-12)
    M, C = np.array(data["M"]), np.array(data["C"])
    np.testing.assert_allclose(M @ data["qdd"] + C @ data["qd"] + data["g"], tau, atol=1e-12)


def test_torques_report_motion_csv_and_json(capsys, tmp_path):
    path = tmp_path / "tau.csv"
    code, out, _ = _run(capsys, "torques", "--from", "1.3", "1.3", "1.3", "--to", "2", "2.5", "2.5",
                        "--duration", "1", "--csv", str(path))
    assert code == 0 and "IK branch" in out and f"wrote {path} (101 samples)" in out
    header = path.read_text().splitlines()[0].split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    col = {name: data[:, k] for k, name in enumerate(header)}
    assert data.shape[0] == 101
    q = np.column_stack([col[f"q{i}"] for i in (1, 2, 3)])
    np.testing.assert_allclose(q[0], [0.7854, -2.6642, 2.5102], atol=1e-4)  # DESIGN.md erratum 5
    np.testing.assert_allclose(q[-1], [0.8961, -2.0733, 1.8813], atol=1e-4)
    qd = np.column_stack([col[f"qd{i}"] for i in (1, 2, 3)])
    qdd = np.column_stack([col[f"qdd{i}"] for i in (1, 2, 3)])
    parts = torque_components(kinedyn.rrr(), q, qd, qdd)
    for key, name in (("total", "tau{i}"), ("inertial", "tau{i}_inertial"), ("coriolis", "tau{i}_coriolis"),
                      ("gravity", "tau{i}_gravity")):
        got = np.column_stack([col[name.format(i=i)] for i in (1, 2, 3)])
        np.testing.assert_allclose(got, parts[key], rtol=1e-8, atol=1e-9)
    # the same file again needs --force; the JSON goes to stdout
    code, _, err = _run(capsys, "torques", "--csv", str(path))
    assert code == 2 and "exists; use --force" in err
    code, out, _ = _run(capsys, "torques", "--from-q", "0", "0", "0", "--to-q", "0.5", "-0.5", "1",
                        "--duration", "2", "--dt", "0.5", "--json")
    data = json.loads(out)
    assert code == 0 and len(data["t"]) == 5 and len(data["tau_total"]) == 5


def test_torques_unreachable_exits_1(capsys):
    code, _, err = _run(capsys, "torques", "--from", "1.3", "1.3", "1.3", "--to", "20", "0", "0")
    assert code == 1 and "cannot be reached" in err


def test_simulate_and_track(capsys, tmp_path):
    track = tmp_path / "motion.csv"
    assert _run(capsys, "torques", "--from-q", "0", "-1", "1", "--to-q", "0.4", "-0.6", "0.7",
                "--csv", str(track))[0] == 0
    out_csv = tmp_path / "sim.csv"
    code, out, err = _run(capsys, "simulate", "--q0", "0", "-1", "1", "--duration", "1.5",
                          "--controller", "computed-torque", "--track", str(track), "--csv", str(out_csv))
    assert code == 0, err
    data = np.loadtxt(out_csv, delimiter=",", skiprows=1)
    np.testing.assert_allclose(data[-1, 1:4], [0.4, -0.6, 0.7], atol=1e-6)
    code, out, _ = _run(capsys, "simulate", "--q0", "0", "-1", "1", "--duration", "1", "--json")
    sim = json.loads(out)
    E = np.array(sim["energy"])
    assert code == 0 and np.abs(E - E[0]).max() < 1e-6 * np.abs(E).max()
    code, out, _ = _run(capsys, "simulate", "--q0", "0", "-1", "1", "--duration", "2",
                        "--controller", "pd", "--target", "0", "-0.5", "0.5", "--kp", "30")
    assert code == 0 and "q(T)" in out


@pytest.mark.parametrize("argv,message", [
    (["dynamics", "--q", "1", "2"], "--q needs 3 values"),
    (["dynamics", "--q", "1", "2", "nan"], "must be finite"),
    (["simulate", "--q0", "0", "0", "0", "--duration", "0"], "--duration must be > 0"),
    (["simulate", "--q0", "0", "0", "0", "--duration", "1", "--controller", "computed-torque"],
     "needs --track"),
    (["simulate", "--q0", "0", "0", "0", "--duration", "1", "--controller", "pd"], "needs --target"),
    (["torques", "--from", "1", "1", "1"], "--from and --to go together"),
    (["torques", "--duration", "-1"], "--duration must be > 0"),
])
def test_bad_input_exits_2(capsys, argv, message):
    code, out, err = _run(capsys, *argv)
    assert code == 2 and message in err and err.count("\n") == 1 and "Traceback" not in err


def test_missing_masses_and_singular_simulation(capsys, tmp_path):
    massless, rod = tmp_path / "massless.toml", tmp_path / "rod.toml"
    kinedyn.save_robot(kinedyn.rrr(masses=None), massless)
    kinedyn.save_robot(kinedyn.rrr(inertia="rod"), rod)
    code, _, err = _run(capsys, "dynamics", "--q", "0", "0", "0", "--robot", str(massless))
    assert code == 2 and "link 1" in err and "no inertial" in err
    out_csv = tmp_path / "never.csv"
    code, _, err = _run(capsys, "simulate", "--q0", "0", "0", "0", "--duration", "1", "--robot", str(rod),
                        "--csv", str(out_csv))
    assert code == 1 and "mass matrix is singular" in err and not out_csv.exists()


def test_urdf_command(capsys, tmp_path):
    code, out, _ = _run(capsys, "urdf")
    assert code == 0 and out.startswith("<?xml")
    assert "<robot name=\"RRR arm of the report (waist, shoulder, elbow)\">" in out
    path = tmp_path / "arm.urdf"
    assert _run(capsys, "urdf", "-o", str(path))[0] == 0
    assert path.read_text() == out
    code, _, err = _run(capsys, "urdf", "-o", str(path))
    assert code == 2 and "--force" in err
    code, _, err = _run(capsys, "urdf", str(tmp_path / "missing.toml"))
    assert code == 2 and "missing.toml" in err


def test_dynamics_huge_velocity_exits_2_with_one_line(capsys):
    code, out, err = _run(capsys, "dynamics", "--q", "0", "0", "0", "--qd", "1e200", "0", "0")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert err.startswith("kinedyn: error: --qd must be within +-1e+12") and "1e+200" in err  # the option named
    assert "nan" not in err and "Warning" not in err


def test_dynamics_labels_the_mass_matrix_by_its_smallest_eigenvalue(capsys, tmp_path):
    q = ["0.3", "-0.7", "1.1"]
    code, out, err = _run(capsys, "dynamics", "--q", *q, "--json")
    data = json.loads(out)
    M, lam = np.array(data["M"]), data["min_eigenvalue"]
    # independently: M - lam I is singular, M - 0.999 lam I is still positive definite
    assert code == 0 and err == "" and lam > 0.01
    assert abs(np.linalg.det(M - lam * np.eye(3))) < 1e-12 * np.linalg.det(M)
    np.linalg.cholesky(M - 0.999 * lam * np.eye(3))
    code, out, err = _run(capsys, "dynamics", "--q", *q)
    assert code == 0 and err == ""
    assert f"M(q) (kg m^2, symmetric positive definite, smallest eigenvalue {lam:.6g}):" in out
    # a robot without any mass: M = 0 is singular, and the user is told why every torque is zero
    zero = tmp_path / "zero.toml"
    kinedyn.save_robot(kinedyn.rrr(masses=[0, 0, 0]), zero)
    code, out, err = _run(capsys, "dynamics", "--q", *q, "--qd", "1", "2", "3", "--qdd", "1", "1", "1",
                          "--robot", str(zero))
    assert code == 0 and "positive definite" not in out
    assert "M(q) (kg m^2, symmetric, singular: smallest eigenvalue 0):" in out
    assert err == "kinedyn: warning: every link has zero mass: all torques are zero\n"
    code, out, err = _run(capsys, "dynamics", "--q", *q, "--robot", str(zero), "--json")
    assert code == 0 and json.loads(out)["min_eigenvalue"] == 0.0 and json.loads(out)["tau"] == [0, 0, 0]
    # slender rods standing on the waist axis: singular, but the arm has mass (no warning)
    rod = tmp_path / "rod.toml"
    kinedyn.save_robot(kinedyn.rrr(inertia="rod"), rod)
    code, out, err = _run(capsys, "dynamics", "--q", "0.2", "0", "0", "--robot", str(rod))
    assert code == 0 and err == "" and "M(q) (kg m^2, symmetric, singular: smallest eigenvalue" in out


def _energy_line(out):
    (line,) = [ln for ln in out.splitlines() if ln.strip().startswith("energy:")]
    return line


def _sim(capsys, *argv):
    """The text summary's energy line and the JSON energies of the same simulation."""
    code, out, err = _run(capsys, "simulate", *argv)
    assert code == 0, err
    code, js, err = _run(capsys, "simulate", *argv, "--json")
    assert code == 0, err
    return _energy_line(out), json.loads(js)


def test_simulate_energy_remark_follows_the_numbers(capsys, tmp_path):
    import re

    from scipy.integrate import simpson

    def number(pattern, line):
        return float(re.search(pattern, line).group(1))

    # at rest under gravity compensation nothing moves: energy kept, no work
    line, _ = _sim(capsys, "--q0", "0", "-1", "1", "--duration", "1", "--controller", "gravity")
    assert line.endswith("(energy kept: the controller did no net work)") and "does work" not in line
    line, _ = _sim(capsys, "--q0", "0", "-1", "1", "--duration", "1")
    assert line.endswith("(energy kept)")
    # PD to a new target: the controller's work is the energy change
    line, sim = _sim(capsys, "--q0", "0", "-1", "1", "--duration", "2", "--controller", "pd",
                     "--target", "0", "-0.5", "0.5", "--kp", "30")
    E = np.array(sim["energy"])
    assert E[-1] - E[0] > 0.5
    assert number(r"the controller did (\S+) J of work", line) == pytest.approx(E[-1] - E[0], rel=1e-5)
    assert number(r"change (\S+) J", line) == pytest.approx(E[-1] - E[0], rel=1e-5)
    # friction alone takes energy; with a controller too, both are integrated from fine samples
    visc = tmp_path / "visc.toml"
    arm = kinedyn.rrr()
    kinedyn.save_robot(arm.replace(links=[lk.replace(viscous=0.01) for lk in arm.links]), visc)
    common = ["--robot", str(visc), "--q0", "0", "-1", "1", "--qd0", "1", "0", "0", "--duration", "2"]
    line, sim = _sim(capsys, *common)
    E = np.array(sim["energy"])
    assert E[0] - E[-1] > 0.1
    assert number(r"friction took (\S+) J", line) == pytest.approx(E[0] - E[-1], rel=1e-5)
    line, sim = _sim(capsys, *common, "--controller", "pd", "--target", "0", "-0.5", "0.5", "--dt", "0.001")
    t, tau, qd = (np.array(sim[k]) for k in ("t", "tau", "qd"))
    assert number(r"the controller did (\S+) J of work", line) == pytest.approx(
        simpson(np.sum(tau * qd, axis=1), x=t), rel=1e-5)
    assert number(r"friction took (\S+) J", line) == pytest.approx(
        simpson(np.sum(0.01 * qd * qd, axis=1), x=t), rel=1e-5)
    # too coarse samples to split the two: no numbers are claimed
    line, _ = _sim(capsys, *common, "--controller", "pd", "--target", "0", "-0.5", "0.5")
    assert "samples are too coarse" in line and "did" not in line


def test_dynamics_with_a_tool_wrench(capsys):
    kd = kinedyn
    q, w = [0.3, -0.7, 1.1], [0, 0, -10, 0, 0, 0]
    code = main(["dynamics", "--q", *map(str, q), "--f-tip", *map(str, w), "--json"])
    out, err = capsys.readouterr()
    assert code == 0 and err == ""
    doc = json.loads(out)
    J = kd.jacobian(kd.rrr(), q)
    np.testing.assert_allclose(doc["external"], J.T @ w, atol=1e-12)
    np.testing.assert_allclose(doc["tau"], np.array(doc["g"]) + J.T @ w, atol=1e-12)
    code = main(["dynamics", "--q", *map(str, q), "--f-tip", *map(str, w)])
    out, _ = capsys.readouterr()
    assert code == 0 and "+ J(q)^T f_tip" in out and "external" in out
    code = main(["dynamics", "--q", *map(str, q), "--f-tip", "1", "2", "3"])
    assert code == 2 and "--f-tip needs 6 values (FX FY FZ MX MY MZ), got 3" in capsys.readouterr().err
    code = main(["dynamics", "--q", *map(str, q), "--f-tip", "1", "2", "3", "nan", "0", "0"])
    assert code == 2 and "--f-tip must be 6 finite numbers" in capsys.readouterr().err


def test_torques_table_prints_no_negative_zero(capsys):
    """A quintic starts at rest, so tau1 and its inertial part are a signed zero at t = 0: shown as 0."""
    code, out, _ = _run(capsys, "torques", "--line", "1.3", "1.3", "1.3", "2", "2.5", "2.5", "--profile", "quintic")
    assert code == 0
    row = next(line for line in out.splitlines() if line.startswith("  0.00"))
    assert "-0 " not in row + " " and row.split()[-5:] == ["0", "/", "0", "/", "0"], row


def test_torques_peak_table_rows_add_up_with_friction_and_rotors(capsys, tmp_path):
    """The peak table gives each joint's torque at its peak |tau| and its parts at that same instant, so a
    row adds up (friction and rotor columns included); the parts' own peaks are a separate table. The
    row is checked against RNEA plus the drive terms at the printed time."""
    arm = kinedyn.rrr()
    links = [lk.replace(viscous=0.02 * (i + 1), coulomb=0.05, motor_inertia=1e-5, gear_ratio=50.0)
             for i, lk in enumerate(arm.links)]
    path = tmp_path / "geared.toml"
    kinedyn.save_robot(arm.replace(links=links), path)
    code, out, _ = _run(capsys, "torques", "--robot", str(path), "--from-q", "0", "-1", "1", "--to-q", "0.5",
                        "-0.4", "1.6", "--duration", "1", "--json", str(tmp_path / "t.json"))
    assert code == 0
    lines = out.splitlines()
    k = next(i for i, s in enumerate(lines) if s.startswith("Each joint's torque at its peak"))
    head = lines[k + 1].split()
    assert head[:3] == ["joint", "at", "t"] and "friction" in lines[k + 1] and "rotor" in lines[k + 1]
    assert lines[k + 5].startswith("Each part's own peak")
    data = json.loads((tmp_path / "t.json").read_text())
    t = np.array(data["t"])
    q, qd, qdd = (np.array(data[key]) for key in ("q", "qd", "qdd"))
    # independently: the links' RNEA (no drives) plus viscous, Coulomb and the rotors' J G^2 q''
    visc, jm = np.array([0.02, 0.04, 0.06]), 1e-5 * 50.0 ** 2
    tau = rnea(arm, q, qd, qdd) + visc * qd + 0.05 * np.sign(qd) + jm * qdd
    for j in range(3):
        cells = [float(x) for x in lines[k + 2 + j].split()]
        assert cells[0] == j + 1
        at = int(np.argmax(np.abs(tau[:, j])))
        assert cells[1] == pytest.approx(t[at], abs=5e-3)
        *part_values, total = cells[2:]
        assert len(part_values) == 5 and sum(part_values) == pytest.approx(total, rel=1e-4, abs=1e-4)
        assert total == pytest.approx(tau[at, j], rel=1e-4)


def test_dynamics_json_parts_add_up_to_tau_with_rotors(capsys, tmp_path):
    """The JSON's parts named in its "sum" add up to tau; the rotors' part is inside M_qdd (listed apart it
    was counted twice by a reader adding every part)."""
    robot = kinedyn.rrr()
    robot = robot.replace(links=[lk.replace(viscous=0.1 * (i + 1), motor_inertia=2e-4, gear_ratio=50.0)
                                 for i, lk in enumerate(robot.links)])
    path = tmp_path / "rotors.toml"
    kinedyn.save_robot(robot, path)
    q, qd, qdd = [0.3, -0.7, 1.1], [0.5, -0.4, 0.3], [1, 0.5, -0.2]
    code, out, _ = _run(capsys, "dynamics", "--robot", str(path), "--q", *map(str, q), "--qd", *map(str, qd),
                        "--qdd", *map(str, qdd), "--json")
    assert code == 0
    data = json.loads(out)
    assert data["sum"].startswith("tau = M_qdd + C_qd + g + friction;") and "rotor" not in data
    tau = rnea(robot, q, qd, qdd)
    parts = np.array(data["M_qdd"]) + data["C_qd"] + np.array(data["g"]) + data["friction"]
    np.testing.assert_allclose(parts, tau, rtol=1e-12)
    np.testing.assert_allclose(data["M_qdd_rotor"], 2e-4 * 50.0**2 * np.array(qdd), rtol=1e-12)
    np.testing.assert_allclose(np.array(data["M"]) @ qdd, data["M_qdd"], rtol=1e-12)
