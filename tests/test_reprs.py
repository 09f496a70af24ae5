"""Readable reprs: one line with what a user looks for (type, joints, duration, branch), never a raw
array, and a small HTML table for notebooks (``_repr_html_``)."""

from __future__ import annotations

import re

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.trajectory import trapezoidal


def assert_short(text: str, *fragments):
    assert "\n" not in text and len(text) < 400, text
    assert "array(" not in text and "[[" not in text and "..." not in text, text
    for f in fragments:
        assert f in text, (f, text)


def table_rows(html: str) -> int:
    assert html.startswith('<div class="kinedyn">') and html.count("<table>") == 1, html[:200]
    return html.count("<tr>") - 1   # less the header


def trajectories():
    r = kd.rrr()
    many = np.random.default_rng(0).uniform(-1, 1, (60, 3))
    return {
        "quintic": kd.quintic([0, 0, 0], [1, -1, 0.5], 2.0),
        "trapezoidal": trapezoidal([0, 0, 0], [1, -1, 0.5], 2.0),
        "spline": kd.spline(many, durations=np.ones(59)),
        "line": kd.cartesian_line(r, [1.3, 1.3, 1.3], [1.3, 0.5, 1.3], 2.0),
    }


@pytest.mark.parametrize("name", ["quintic", "trapezoidal", "spline", "line"])
def test_trajectory_repr_is_a_summary(name):
    traj = trajectories()[name]
    text = repr(traj)
    assert_short(text, f"<{type(traj).__name__}: ", "3 joints", f"{traj.duration:.6g} s")
    q0, q1 = traj.q_start, traj.q_end
    shown = [float(x) for x in re.findall(r"q \(([^)]*)\) -> \(([^)]*)\)", text)[0][0].split(",")]
    np.testing.assert_allclose(shown, q0, atol=5e-4 * max(1, np.abs(q0).max()))
    if name == "spline":
        assert "59 pieces" in text and "60 via points" in text
    if name == "line":
        assert "branch front-up" in text and "hand (1.3, 1.3, 1.3) -> (1.3, 0.5, 1.3) m" in text
    html = traj._repr_html_()
    assert table_rows(html) == 3 and "<th" in html and f"{q1[1]:.6g}" in html
    assert str(traj) == text   # print() shows the same line, not the coefficients


def test_plan_and_waypoint_reprs():
    r = kd.rrr()
    plan = kd.plan(r, [1.3, 1.3, 1.3], [1.3, 0.5, 1.3], via=[[1.3, 1.0, 1.5]])
    assert_short(repr(plan), "Plan(via", "3 joints", f"{plan.duration:.6g} s", "branch front-down", "3 waypoints")
    html = plan._repr_html_()
    assert table_rows(html) == 3
    for word in ("start", "via 1", "end", "front-down", "1.3, 0.5, 1.3"):
        assert word in html
    assert_short(repr(plan.waypoints[0]), "Waypoint(hand (1.3, 1.3, 1.3)", "branch front-down")
    assert table_rows(plan.waypoints[0]._repr_html_()) == 1


def test_ik_repr_is_one_line_and_html_a_table():
    robot = kd.rrr(limits=[(-3.0, 3.0), (-2.0, 0.0), (-3.0, 3.0)])
    sol = kd.ik(robot, [1.3, 1.3, 1.3])
    assert_short(repr(sol), "<IKSolutions: IK (closed form)", "3 joints", "1 valid solution of 4 slots",
                 "3 outside the joint limits")
    html = sol._repr_html_()
    assert table_rows(html) == 4 and html.count("no (limits)") == 3 and "front-up" in html
    text = str(sol)   # print(): the table, as kinedyn ik shows it
    assert len(text.splitlines()) == 7 and text.count("no (limits)") == 3
    batch = kd.ik(kd.puma560(), kd.fk(kd.puma560(), np.zeros((50, 6))))
    assert_short(repr(batch), "50 targets", "6 joints", "8 slots each", "50 with a valid solution")
    assert "<table>" in batch._repr_html_()
    far = kd.ik(kd.rrr(), [0, 0, 9])
    assert "reason: out of reach" in far._repr_html_()


def test_model_reprs_are_one_line_with_the_fields_that_are_set():
    """Link, Inertial, Frame, FixedLink (kinedyn.model, one helper): one line, no raw array, the fields that
    differ from their defaults with arrays to 6 digits, a frame as it was written."""
    from pathlib import Path

    robot = kd.load_robot(Path(__file__).parent / "data" / "ur5e_ros2.urdf")
    link = robot.links[0]
    text = repr(link)
    assert "\n" not in text and "array(" not in text and "np.float64" not in text and "matrix" not in text
    assert text.startswith("Link(d=0.1625, limits=(") and "name='shoulder_link'" in text
    assert "inertia=[[0.0102675, 0, 0], [0, 0.0102675, 0], [0, 0, 0.00666]]" in text
    assert "alpha=" not in text and "viscous=" not in text  # defaults left out
    assert "parent='base_link_inertia'" in text and "joint_name='shoulder_pan_joint'" in text
    assert repr(robot.fixed_links[0]) == "FixedLink(name='base_link', parent='world', frame=Frame.identity(), " \
                                        "joint_name='base_joint')"
    assert repr(kd.Frame.from_dh(0.5, 0.25)) == "Frame(kind='dh', values=(0.5, 0.25, 0.0, 0.0, 'mdh'))"
    assert repr(kd.Frame.from_matrix(np.diag([1.0, -1.0, -1.0, 1.0]))) == \
        "Frame.from_matrix([[1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 0], [0, 0, 0, 1]])"
    assert repr(kd.Link()) == "Link()"
    assert repr(kd.rrr().links[0].inertial) == "Inertial(mass=0.05, com=[0, 0, -0.5], inertia=[[0.00416667, 0, 0], " \
                                              "[0, 0.00416667, 0], [0, 0, 0.00416667]], model='isotropic')"
