"""One formatter for the plain-text tables (str(robot), the CLI's tables)."""

from __future__ import annotations

import pytest

import kinedyn as kd
from kinedyn._text import text_table
from kinedyn.cli import main


def test_columns_align_left_or_right_two_spaces_apart():
    lines = text_table(["branch", "q1"], [["front-up", "0.5"], ["back", "-12.25"]])
    assert lines == ["branch        q1", "front-up     0.5", "back      -12.25"]
    assert text_table(("a", "bb"), [("xyz", "1")], left=(), rule=True, indent="  ") == [
        "    a  bb", "  ---  --", "  xyz   1"]
    assert text_table(None, [["x", ""]]) == ["x"]  # no header; trailing spaces dropped
    assert text_table(None, []) == []


def test_str_of_a_robot_is_its_heading_and_its_summary_lines():
    for robot in (kd.rrr(), kd.ur5e().with_payload(1.0), kd.puma560()):
        head, rows = robot.dh_table()
        lines = robot.summary_lines()
        assert str(robot).splitlines() == [str(robot).splitlines()[0]] + ["  " + line for line in lines]
        assert lines[:len(rows) + 2] == text_table(head, rows, left=(), rule=True)
        assert [line.split()[0] for line in lines[2:len(rows) + 2]] == [r[0] for r in rows]
        assert lines[len(rows) + 2:][-1 if robot.payload is None else -2].startswith("gravity: ")


# -- rounding noise (kinedyn._text.tidy) -------------------------------------------------------------------


def test_rounding_noise_prints_as_zero_against_its_tables_scale():
    import numpy as np

    from kinedyn._text import NOISE, tidy

    table = np.array([[0.2375, 1.8021e-16, -4.5052e-17], [-0.19, 1.85e-16, 0.0]])
    np.testing.assert_array_equal(tidy(table), [[0.2375, 0, 0], [-0.19, 0, 0]])
    assert str(tidy(-0.0)) == "0.0" and tidy(-1e-17, 1.0) == 0.0  # no "-0"
    # genuinely small values keep their digits when everything they are shown with is as small
    small = np.array([1.7e-12, -4.3e-13, 0.0])
    np.testing.assert_array_equal(tidy(small), small)
    np.testing.assert_array_equal(tidy(small, 1e-11), small)
    # a given scale decides for a table that is all noise; the boundary is NOISE times the scale
    np.testing.assert_array_equal(tidy([1.8e-16, 4.5e-17], 10.0), [0, 0])
    assert tidy(NOISE * 2.0, 2.0) == 0.0 and tidy(NOISE * 2.1, 2.0) == NOISE * 2.1
    np.testing.assert_array_equal(tidy([np.inf, 1e-20, np.nan], 1.0), [np.inf, 0, np.nan])


def test_the_torque_scale_is_the_arms_weight_at_arms_length():
    from kinedyn._text import torque_scale

    assert torque_scale(kd.rrr()) == pytest.approx(9.81 * 0.15 * 7.0, rel=1e-12)
    assert torque_scale(kd.rrr().with_payload(1.0)) == pytest.approx(9.81 * 1.15 * 7.0, rel=1e-12)
    tiny = kd.rrr(1e-4, 3e-4, 3e-4, masses=(1e-9,) * 3)
    assert torque_scale(tiny) == pytest.approx(9.81 * 3e-9 * 1.0, rel=1e-12)  # reach below 1 m counts as 1 m


def _torque_rows(out, n=3):
    lines = out.splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("Each joint's torque at its peak"))
    return [line.split() for line in lines[k + 2:k + 2 + n]]


def test_torques_print_an_upright_arms_zero_gravity_torque_as_0(capsys):
    """The report's arm standing straight up while its waist turns: joints 2 and 3 carry exactly no torque,
    which RNEA computes as about 1.8e-16 N m."""
    import numpy as np

    robot = kd.rrr()
    q = np.array([[0.0, 0.0, 0.0]])
    assert 0 < abs(kd.gravity_torque(robot, q)[0, 1]) < 1e-15  # the noise is there before printing
    assert main(["torques", "--from-q", "0", "0", "0", "--to-q", "0.5", "0", "0"]) == 0
    rows = _torque_rows(capsys.readouterr().out)
    assert rows[0][1:] == ["0", "0.2375", "0", "0", "0.2375"]
    assert all(r[1:] == ["-", "0", "0", "0", "0"] for r in rows[1:])  # no torque, so no time of its peak
    assert main(["dynamics", "--q", "0", "0", "0"]) == 0
    out = capsys.readouterr().out
    assert "g(q) = (0, 0, 0)" in out and "e-1" not in out


def test_a_tiny_arms_small_torques_keep_their_digits(capsys, tmp_path):
    """An arm of 0.1 mm links and 1 ug masses holds itself with 1.7e-12 and 4.3e-13 N m: real torques, printed."""
    import kinedyn.io  # noqa: F401

    tiny = kd.rrr(1e-4, 3e-4, 3e-4, masses=(1e-9,) * 3)
    g = kd.gravity_torque(tiny, [0.0, 0.3, 0.0])
    path = tmp_path / "tiny.toml"
    path.write_text(kd.io.robot_to_toml(tiny))
    assert main(["dynamics", "--robot", str(path), "--q", "0", "0.3", "0"]) == 0
    out = capsys.readouterr().out
    assert f"g(q) = (0, {g[1]:.6g}, {g[2]:.6g})" in out and abs(g[2]) < 1e-12
    assert main(["torques", "--robot", str(path), "--from-q", "0", "0.3", "0", "--to-q", "0.5", "0.3", "0"]) == 0
    rows = _torque_rows(capsys.readouterr().out)
    assert float(rows[2][4]) == pytest.approx(g[2], rel=1e-4)  # joint 3's gravity part at its peak


def test_report_tables_print_noise_as_0_and_small_values_of_a_small_scale():
    from kinedyn.report.sections._page import num

    assert num(1.8e-16, scale=0.2375) == "0" and num(1.8e-16) == "0"
    # a small value of a small quantity is not noise: not 0, but below the table's last decimal (fixed notation)
    assert num(4.3e-13, scale=1.7e-12) == "0.0000" and num(-4.3e-13, scale=1.7e-12) == "0.0000"
    assert num(-9.885e-05) == "-0.0001" and num(123456.789) == "123456.8" and num(2031.1948, 2) == "2031.19"
    assert num(0.2375, scale=0.2375) == "0.2375"


def test_the_reports_torque_table_and_figure_show_an_upright_arms_zero_torques_as_0(tmp_path):
    """The report's dynamics tables print joints 2 and 3 of the arm standing up as 0 with no peak time, and
    the torque figure draws them as flat lines at 0 (the same rule, kinedyn._text.tidy)."""
    import dataclasses

    import numpy as np

    from kinedyn.io.study import default_study
    from kinedyn.planning.study import Motion
    from kinedyn.report.compute import compute_study
    from kinedyn.report.document import Table
    from kinedyn.report.sections import Inputs, build_section
    from kinedyn.viz.static import _calm

    motion = Motion("waist turn", start_q=(0.0, 0.0, 0.0), end_q=(0.5, 0.0, 0.0))
    study = dataclasses.replace(default_study(), motions=(motion,), sections=("dynamics",))
    data = compute_study(study)
    assert 0 < np.max(np.abs(data.motions[0].torque["total"][:, 1])) < 1e-15  # noise before printing
    (tmp_path / "figures").mkdir()
    sec = build_section("dynamics", Inputs(study, data, tmp_path, False))
    peaks, parts = [b for b in sec.blocks if isinstance(b, Table)][:2]
    assert peaks.rows[0][1] != "-" and peaks.rows[0][2] == "0.2375"
    assert all(r[1] == "-" and set(r[2:-1]) == {"0"} for r in peaks.rows[1:])
    assert all(set(r[1:-1]) == {"0"} for r in parts.rows[1:])
    tau = data.motions[0].torque["total"]
    np.testing.assert_array_equal(_calm(tau)[:, 1:], 0.0)
    np.testing.assert_array_equal(_calm(tau)[:, 0], tau[:, 0])
