"""``kinedyn traj`` in-process: the report's case, files, exit codes."""

import json

import numpy as np
import pytest

from kinedyn import fk, rrr
from kinedyn.cli import main


def run(capsys, *argv):
    code = main(["traj", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_report_case_by_default(capsys):
    code, out, err = run(capsys)
    assert code == 0 and err == ""
    assert "front-down" in out and "q3 > 0" in out
    assert "(0.7854, -2.6642, 2.5102)" in out and "(0.8961, -2.0733, 1.8813)" in out
    rows = {tuple(line.split()[:2]): [float(x) for x in line.split()[2:]]
            for line in out.splitlines() if line.strip().startswith(("1 ", "2 ", "3 "))
            and len(line.split()) == 6}
    assert rows[("2", "report")] == [3.1416, 0.0, -14.1372, 9.4248]
    assert rows[("2", "kinedyn")] == [-2.6642, 0.0, 1.7726, -1.1817]
    assert rows[("1", "kinedyn")] == rows[("1", "report")] == [0.7854, 0.0, 0.3320, -0.2213]
    assert rows[("3", "kinedyn")] == rows[("3", "report")] == [2.5102, 0.0, -1.8867, 1.2578]
    assert "101 samples" in out
    # the report's error explained in the output itself, not by pointing at internal files
    assert "the report's Cramer's rule for theta2 is singular" in out
    assert "DESIGN" not in out and "errata" not in out.lower()
    # peak |q'| of a rest-to-rest cubic: 1.5 |D| / T at mid-time; |q''| = 6 |D| / T^2 at the ends
    D = np.array([0.8961 - 0.7854, -2.0733 + 2.6642, 1.8813 - 2.5102])
    peaks = [line.split() for line in out.splitlines()[-3:]]
    np.testing.assert_allclose([float(p[1]) for p in peaks], 1.5 * np.abs(D), atol=2e-4)
    np.testing.assert_allclose([float(p[3]) for p in peaks], 6 * np.abs(D), atol=1e-3)


def test_joint_space_csv(tmp_path, capsys):
    path = tmp_path / "motion.csv"
    code, out, _ = run(capsys, "--from-q", "0", "0", "0", "--to-q", "1", "-0.5", "0.3",
                       "--profile", "quintic", "--dt", "0.001", "--csv", str(path))
    assert code == 0 and f"wrote {path}" in out
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    assert data.shape == (1001, 13)
    t, q = data[:, 0], data[:, 1:4]
    np.testing.assert_allclose(t[[0, -1]], [0, 1])
    np.testing.assert_allclose(q[-1], [1, -0.5, 0.3], atol=1e-9)
    s = 10 * t**3 - 15 * t**4 + 6 * t**5
    np.testing.assert_allclose(q, np.outer(s, [1, -0.5, 0.3]), atol=1e-9)
    np.testing.assert_allclose(data[:, 10:13], fk(rrr(), q)[:, :3, 3], atol=1e-8)
    # refuses to overwrite: exit 2, file untouched
    before = path.read_bytes()
    code, _, err = run(capsys, "--from-q", "0", "0", "0", "--to-q", "1", "1", "1", "--csv", str(path))
    assert code == 2 and "exists" in err and "--force" in err
    assert path.read_bytes() == before
    code, _, _ = run(capsys, "--from-q", "0", "0", "0", "--to-q", "1", "1", "1", "--csv", str(path),
                     "--force")
    assert code == 0 and np.loadtxt(path, delimiter=",", skiprows=1).shape == (101, 13)


def test_line_json_to_stdout(capsys):
    code, out, err = run(capsys, "--line", "1.3", "1.3", "1.3", "2", "2.5", "2.5", "--duration", "2",
                         "--branch", "front-up", "--json")
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert doc["motion"] == "line" and doc["branch"] == "front-up"
    hand = np.array(doc["hand"])
    t = np.array(doc["t"])
    s = 3 * (t / 2) ** 2 - 2 * (t / 2) ** 3  # CLI default profile: cubic
    a, b = np.array([1.3, 1.3, 1.3]), np.array([2, 2.5, 2.5])
    np.testing.assert_allclose(hand, a + np.outer(s, b - a), atol=1e-9)
    assert np.array(doc["q"]).shape == (201, 3)


def test_circle_and_npz(tmp_path, capsys):
    path = tmp_path / "c.npz"
    code, out, _ = run(capsys, "--circle", "--center", "1.5", "1.5", "2", "--radius", "0.3",
                       "--normal", "0", "0", "1", "--duration", "4", "--npz", str(path))
    assert code == 0 and "Cartesian arc" in out
    with np.load(path) as z:
        np.testing.assert_allclose(np.linalg.norm(z["hand"] - [1.5, 1.5, 2], axis=1), 0.3, atol=1e-9)
        assert z["q"].shape == (401, 3)


def test_npz_json_files(tmp_path, capsys):
    j = tmp_path / "m.json"
    code, out, _ = run(capsys, "--profile", "trapezoidal", "--json", str(j))
    assert code == 0 and "blend" in out
    doc = json.loads(j.read_text())
    assert doc["branch"] == "front-down"
    np.testing.assert_allclose(doc["q"][0], [0.7854, -2.6642, 2.5102], atol=1e-4)


def test_path_that_leaves_the_workspace_exits_1(capsys, tmp_path):
    path = tmp_path / "x.csv"
    code, out, err = run(capsys, "--line", "1", "1", "2", "10", "1", "2", "--csv", str(path))
    assert code == 1
    assert "leaves the workspace at t = " in err and err.count("\n") == 1
    assert not path.exists()


def test_unreachable_end_point_exits_1(capsys):
    code, _, err = run(capsys, "--from", "1.3", "1.3", "1.3", "--to", "9", "9", "9")
    assert code == 1 and "cannot be reached" in err


@pytest.mark.parametrize("argv, match", [
    (["--duration", "0"], "--duration"),
    (["--dt", "-1"], "--dt"),
    (["--from-q", "0", "0", "--to-q", "1", "1"], "needs 3 values"),
    (["--from-q", "0", "0", "0"], "go together"),
    (["--line", "1", "2", "3"], "--line needs 6 values"),
    (["--circle", "--radius", "1"], "--center"),
    (["--branch", "sideways"], "--branch must be one of"),
    (["--profile", "septic"], "invalid choice"),
    (["--vmax", "0"], "--vmax"),
    (["--from-q", "0", "0", "0", "--to-q", "1", "1", "1", "--duration", "5", "--vmax", "1"], "give one or the other"),
    (["--via", "1.6", "1.9", "2.2", "--profile", "trapezoidal"], "single segment"),
    (["--via", "1.6", "1.9", "2.2", "--durations", "0.5"], "--durations needs 2 values"),
    (["--via", "1.6", "1.9", "2.2", "--durations", "0.5", "-1"], "--durations must all be > 0"),
    (["--via", "1.6", "1.9", "2.2", "--duration", "1", "--durations", "1", "1"], "not both"),
    (["--durations", "1", "1"], "give --via or --via-q"),
    (["--via", "1", "1", "1", "--line", "0", "0", "0", "1", "1", "1"], "do not go with --line"),
    (["--from-q", "0", "0", "0", "--to-q", "1", "1", "1", "--via", "1", "1", "1"], "use --via-q"),
    (["--via-q", "0", "0", "0"], "goes with --from-q and --to-q"),
    (["--from-q", "0", "0", "0", "--to-q", "1", "1", "1", "--via-q", "0.5", "0.5"], "via point 1 needs 3"),
])
def test_bad_input_exits_2(capsys, argv, match):
    code, out, err = run(capsys, *argv)
    assert code == 2 and match in err and err.startswith("kinedyn: error:")
    assert "Traceback" not in err and err.count("\n") == 1


def test_help_names_no_internal_documents(capsys):
    with pytest.raises(SystemExit) as info:
        main(["traj", "--help"])
    out = capsys.readouterr().out
    assert info.value.code == 0 and "--line" in out
    for word in ("DESIGN", "errata", "issue", ".md"):
        assert word.lower() not in out.lower()


SIDE = np.array([1.0, -1.0, 0.0]) / np.sqrt(2)


def line_near_axis(d):
    a, b = np.array([1.0, 1.0, 3.0]) + d * SIDE, np.array([-1.0, -1.0, 3.0]) + d * SIDE
    return [f"{x:.17g}" for x in (*a, *b)]


def test_line_near_the_waist_axis_warns_on_stderr(capsys, tmp_path):
    argv = ["--line", *line_near_axis(0.01), "--duration", "2", "--profile", "quintic"]
    code, out, err = run(capsys, *argv)
    assert code == 0 and "Cartesian line" in out
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("kinedyn: warning: the line passes 0.01 m from "
                                                   "the waist axis")
    assert "q1 is undetermined" in err and "t = 1 s" in err and "265.2 rad/s" in err
    # JSON keeps them too
    j = tmp_path / "w.json"
    code, _, err = run(capsys, *argv, "--json", str(j))
    assert code == 0 and err.count("kinedyn: warning:") == 1
    (w,) = json.loads(j.read_text())["warnings"]
    assert "waist axis" in w
    # a 2 m line 1 cm off, in 1 s, cubic: q1' peaks at 1.5 * 2 / 0.01 = 300 rad/s
    code, _, err = run(capsys, "--line", "1", "0.01", "2", "-1", "0.01", "2")
    assert code == 0 and err.count("kinedyn: warning:") == 1 and "300 rad/s" in err
    # far from the axis: no warning
    code, _, err = run(capsys, "--line", *line_near_axis(0.2), "--duration", "2")
    assert code == 0 and err == ""


def test_line_through_the_waist_axis_exits_1_naming_it(capsys):
    code, out, err = run(capsys, "--line", *line_near_axis(1e-6), "--duration", "2")
    assert code == 1 and out == "" and err.count("\n") == 1
    assert err.startswith("kinedyn: error: the line passes 1e-06 m from the waist axis")
    assert "q1 is undetermined" in err and "jumps" not in err and "t = 1 s" in err


def test_via_hand_points_spline_passes_them_on_one_branch(capsys):
    via = [[1.6, 1.9, 2.2], [1.9, 2.1, 2.6]]
    code, out, err = run(capsys, "--via", *map(str, via[0]), "--via", *map(str, via[1]),
                         "--durations", "0.4", "0.3", "0.5", "--json")
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert doc["motion"] == "via" and doc["profile"] == "spline" and doc["branch"] == "front-down"
    np.testing.assert_allclose(doc["via"]["t"], [0, 0.4, 0.7, 1.2], atol=1e-12)
    t, q, qd, hand = (np.array(doc[k]) for k in ("t", "q", "qd", "hand"))
    assert t[-1] == pytest.approx(1.2)
    pts = np.array(doc["via"]["q"])
    np.testing.assert_allclose(fk(rrr(), pts[1:3])[:, :3, 3], via, atol=1e-9)  # the IK answers reach the points
    assert np.all(pts[:, 2] > 0)  # front-down all along: the elbow angle keeps its sign
    for tk, p in zip([0.4, 0.7], via, strict=True):  # the hand passes each via point at its time
        k = int(np.argmin(np.abs(t - tk)))
        assert abs(t[k] - tk) < 1e-9
        np.testing.assert_allclose(hand[k], p, atol=1e-9)
    np.testing.assert_allclose(qd[[0, -1]], 0.0, atol=1e-12)  # at rest at both ends (clamped spline)
    np.testing.assert_allclose(qd[1:-1], np.gradient(q, t, axis=0)[1:-1], atol=2e-2)  # rates are q's derivative


def test_via_joint_points_quintic_blend_text(capsys):
    code, out, err = run(capsys, "--from-q", "0", "0", "0", "--via-q", "0.5", "-0.2", "1", "--to-q", "1", "0.4", "0",
                         "--profile", "quintic", "--duration", "2")
    assert code == 0 and err == ""
    assert "Via-point motion, quintic blend" in out and "duration 2 s" in out
    assert "via 1   t =   1.0000 s   q = (0.5000, -0.2000, 1.0000)" in out  # the duration split evenly
    assert "exact" in out


def test_ends_inside_the_joint_limits_and_the_short_way(capsys, tmp_path):
    """L2 = 2 and joint 2 limited to [-4, 0.5]: front-down's q2 at the start is -3.1866 (3.0965 less a
    turn, inside the limits), so the motion runs -3.1866 -> -2.1445, not 3.0965 -> -2.1445 the long way."""
    from kinedyn.io.robot_write import robot_to_toml

    path = tmp_path / "arm.toml"
    path.write_text(robot_to_toml(rrr(1.0, 2.0, 3.0, limits=[(-10.0, 10.0), (-4.0, 0.5), (-10.0, 10.0)])))
    code, out, err = run(capsys, "--robot", str(path), "--json")
    assert code == 0, err
    doc = json.loads(out)
    q = np.array(doc["q"])
    np.testing.assert_allclose(q[0, 1], 3.096537734046164 - 2 * np.pi, atol=1e-9)
    np.testing.assert_allclose(q[-1, 1], -2.1445, atol=1e-4)
    assert np.all((q[:, 1] >= -4.0) & (q[:, 1] <= 0.5))  # inside the limits all along
    assert doc["peak_velocity"][1] < 1.6
    np.testing.assert_allclose(fk(rrr(1.0, 2.0, 3.0), q[[0, -1]])[:, :3, 3], [[1.3, 1.3, 1.3], [2, 2.5, 2.5]],
                               atol=1e-9)


def test_numerically_solved_arm_ends_nearest_the_start(capsys, tmp_path):
    import kinedyn as kd
    from kinedyn.io.robot_write import robot_to_toml

    path = tmp_path / "puma.toml"
    path.write_text(robot_to_toml(kd.puma560()))
    argv = ["--robot", str(path), "--from", "0.5", "0", "0.5", "--to", "0.4", "0.3", "0.6"]
    code, out, err = run(capsys, *argv, "--branch", "front-up")
    last = err.splitlines()[-1]  # (after the PUMA file's inertia warnings)
    assert code == 2 and last.startswith("kinedyn: error: --branch picks a closed-form IK branch")
    code, out, err = run(capsys, *argv, "--branch", "solution 4")  # a position of a 6R arm: a family
    assert code == 2 and err.splitlines()[-1].endswith("has a family of solutions (the arm has more joints than the "
                                                       "target fixes), not numbered ones: leave --branch out")
    code, out, err = run(capsys, *argv, "--json")
    assert code == 0, err
    doc = json.loads(out)
    q = np.array(doc["q"])
    lim = kd.puma560().joint_limits
    assert np.all((q >= lim[:, 0] - 1e-9) & (q <= lim[:, 1] + 1e-9))
    assert np.max(np.abs(q[-1] - q[0])) < 1.5  # the end solution nearest the start: no joint swings round
    np.testing.assert_allclose(kd.fk(kd.puma560(), q[[0, -1]])[:, :3, 3], [[0.5, 0, 0.5], [0.4, 0.3, 0.6]],
                               atol=1e-8)
    code, out, err = run(capsys, *argv)
    assert code == 0 and "one of a family of solutions" in out and "the one nearest the start" in out


def test_line_timed_by_a_hand_speed_limit(capsys):
    code, out, err = run(capsys, "--line", "1.3", "1.3", "1.3", "2", "2.5", "2.5", "--hand-speed", "0.5", "--json")
    assert code == 0, err
    doc = json.loads(out)
    L = float(np.linalg.norm(np.array([2, 2.5, 2.5]) - 1.3))
    assert doc["duration"] == pytest.approx(1.5 * L / 0.5, rel=1e-9)  # a cubic's peak speed is 1.5 L / T
    assert doc["peak_hand_speed"] == pytest.approx(0.5, rel=1e-9)
    hand, t = np.array(doc["hand"]), np.array(doc["t"])
    assert np.linalg.norm(np.gradient(hand, t, axis=0), axis=1).max() <= 0.5 * (1 + 1e-6)
    # with a joint limit too, the slower of the two decides
    code, out, _ = run(capsys, "--line", "1.3", "1.3", "1.3", "2", "2.5", "2.5", "--hand-speed", "0.5",
                       "--vmax", "0.05", "--json")
    doc2 = json.loads(out)
    assert doc2["duration"] > doc["duration"] and max(doc2["peak_velocity"]) == pytest.approx(0.05, rel=1e-6)
    code, out, err = run(capsys, "--line", "1.3", "1.3", "1.3", "2", "2.5", "2.5", "--hand-speed", "-1")
    assert code == 2 and "--hand-speed must be > 0" in err


def test_hand_limited_failures_report_the_motions_own_times(capsys):
    code, out, err = run(capsys, "--line", "1", "1", "2", "10", "1", "2", "--hand-speed", "0.5")
    assert code == 1 and "of 27 s" in err  # 1.5 L / v for a cubic: the timed motion, not a 1 s draft
    code, out, err = run(capsys, "--line", "2", "1", "3", "2", "1", "3", "--hand-speed", "1")
    assert code == 2 and "the hand does not move" in err
