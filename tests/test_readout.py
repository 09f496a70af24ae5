"""The engineering read-out (kinedyn.planning.compare and the report section "readout"): each motion on
its other IK branches, with its other time profiles, and the torque that holds its end poses.

Every number is checked by another route: the IK answers by forward kinematics, torques by Pinocchio
(from the URDF export) on a dense resample of the closed-form polynomial, the holding torque by
Pinocchio's g(q), the plain Newton-Euler reference and the arm's closed-form G(q), the elbow's height by
the arm's geometry, jerk and acceleration jumps by the profiles' closed forms. The sentences are
checked to follow the numbers on two different studies.
"""

from __future__ import annotations

import dataclasses
import html as html_module
import json
import math
import re

import numpy as np
import pinocchio as pin  # a test dependency: a missing oracle fails, it does not skip
import pytest
from robots import pin_q

import kinedyn as kd
from kinedyn.dynamics import reference
from kinedyn.io.study import study_from_toml
from kinedyn.io.study_template import study_template
from kinedyn.io.urdf import to_urdf
from kinedyn.planning import (
    REPORT_END,
    REPORT_START,
    PlanError,
    compare_branches,
    compare_motion,
    compare_profiles,
    default_study,
    holding_torque,
    plan_motion,
)
from kinedyn.planning.compare import acceleration_jumps, elbow_height, peak_jerk
from kinedyn.report.build import build_report
from kinedyn.report.compute import compute_study
from kinedyn.report.document import plain_text, tex
from kinedyn.report.sections import readout as section

G = 9.81


def pin_model(robot):
    model = pin.buildModelFromXML(to_urdf(robot))
    model.gravity.linear = np.array(robot.gravity)
    return model


def pin_torques(robot, q, qd, qdd):
    """Pinocchio's inverse dynamics, sample by sample: (N, n)."""
    model = pin_model(robot)
    data = model.createData()
    return np.array([pin.rnea(model, data, pin_q(model, a), b, c) for a, b, c in zip(q, qd, qdd, strict=True)])


def cubic_by_hand(q0, qf, T, t):
    """The rest-to-rest cubic q0 + D (3 s^2 - 2 s^3), s = t / T, and its derivatives: (N, n) each."""
    s, D = (t / T)[:, None], (qf - q0)[None]
    return q0 + D * (3 * s**2 - 2 * s**3), D * (6 * s - 6 * s**2) / T, D * (6 - 12 * s) / T**2


def quintic_by_hand(q0, qf, T, t):
    s, D = (t / T)[:, None], (qf - q0)[None]
    return (q0 + D * (10 * s**3 - 15 * s**4 + 6 * s**5), D * (30 * s**2 - 60 * s**3 + 30 * s**4) / T,
            D * (60 * s - 180 * s**2 + 120 * s**3) / T**2)


def rms(t, x):
    return np.sqrt(np.trapezoid(x**2, t, axis=0) / (t[-1] - t[0]))


@pytest.fixture(scope="module")
def report_readout():
    study = default_study()
    return study, compare_motion(study.robot, study.motions[0], study.dt)


# ------------------------------------------------------------------------------ branches
def test_branches_of_the_report_motion(report_readout):
    study, c = report_readout
    robot, b = study.robot, report_readout[1].branches
    assert b.branch == "front-down" and not b.unreached
    assert [r.branch for r in b.runs] == ["front-up", "front-down", "back-up", "back-down"]
    down, up = b.run("front-down"), b.run("front-up")
    # the numbers: joint 2 needs 2.62 N m elbow down, 1.10 N m elbow up; the elbow from -1.66 to -0.44 m
    assert down.peak_torque[1] == pytest.approx(2.6174, abs=5e-4)
    assert up.peak_torque[1] == pytest.approx(1.0951, abs=5e-4)
    assert down.elbow_z == pytest.approx([-1.6645, -0.4449], abs=5e-4)
    assert down.elbow_z[1] < b.base_z < up.elbow_z[0]
    L1, L2 = 1.0, 3.0
    t = np.linspace(0.0, 1.0, 2001)
    for r in b.runs:
        # every branch's ends are IK answers of the report's points (FK), then the cubic by hand,
        # Pinocchio's torques on a dense grid: the same peak and RMS
        np.testing.assert_allclose(kd.fk(robot, r.q0)[:3, 3], REPORT_START, atol=1e-12)
        np.testing.assert_allclose(kd.fk(robot, r.qf)[:3, 3], REPORT_END, atol=1e-12)
        q, qd, qdd = cubic_by_hand(r.q0, r.qf, 1.0, t)
        tau = pin_torques(robot, q, qd, qdd)
        np.testing.assert_allclose(r.peak_torque, np.abs(tau).max(axis=0), rtol=2e-4)
        np.testing.assert_allclose(r.rms_torque, rms(t, tau), rtol=2e-4)
        # the elbow of this arm is at height L1 + L2 cos(q2)
        z = L1 + L2 * np.cos(q[:, 1])
        np.testing.assert_allclose(r.elbow_z, [z.min(), z.max()], atol=1e-4)
    np.testing.assert_allclose(elbow_height(robot, q), L1 + L2 * np.cos(q[:, 1]), atol=1e-12)
    # the motion's own branch is the motion the dynamics section reports
    data = compute_study(dataclasses.replace(study, sections=("dynamics",), circle=None))
    np.testing.assert_allclose(down.peak_torque, data.motions[0].peak_tau, rtol=1e-12)
    np.testing.assert_allclose(down.rms_torque, data.motions[0].rms_tau, rtol=1e-12)


def test_a_branch_outside_the_joint_limits_is_listed_as_not_reached():
    robot = kd.rrr(limits=[(-1.5, 1.5), (-math.pi, math.pi), (-math.pi, math.pi)])
    m = kd.planning.REPORT_MOTION
    b = compare_branches(robot, m, 0.01)
    assert [r.branch for r in b.runs] == ["front-up", "front-down"]
    assert [u[0] for u in b.unreached] == ["back-up", "back-down"]
    assert all("cannot be reached" in why or "no solution" in why for _, why in b.unreached)
    text = section.branch_sentence(robot, b)
    assert "back" not in text and "front-down (the motion's branch)" in text


def test_comparisons_refuse_what_they_cannot_compare():
    bare = kd.rrr(masses=None)
    with pytest.raises(PlanError, match="no mass properties"):
        compare_branches(bare, kd.planning.REPORT_MOTION, 0.01)
    with pytest.raises(PlanError, match="no mass properties"):
        holding_torque(bare, np.zeros(3))
    joints = kd.planning.Motion(name="j", start_q=(0.0, -1.0, 1.0), end_q=(0.5, -1.5, 1.2))
    with pytest.raises(PlanError, match="joint values"):
        compare_branches(kd.rrr(), joints, 0.01)
    c = compare_motion(kd.rrr(), joints, 0.01)
    assert c.branches is None and c.profiles is not None and "joint values" in c.notes[0]
    line = kd.planning.Motion(name="l", kind="line", start=(1.0, 1.0, 1.5), end=(1.5, 0.5, 2.0), duration=1.0)
    p = plan_motion(kd.rrr(), line)
    with pytest.raises(PlanError, match="single joint-space segment"):
        compare_profiles(kd.rrr(), p, 0.01)
    c = compare_motion(kd.rrr(), line, 0.01, p)
    assert c.profiles is None and c.branches is not None and c.branches.branch == p.branch


def test_a_shoulder_offset_arm_has_four_different_branches_and_says_each():
    """With a shoulder offset the back branches are no longer mirror images of the front ones: four
    different sets of numbers, four statements, the motion's own first, the others from the least
    loaded up; a via motion and a circle are compared on their branches too."""
    base = kd.rrr()
    links = list(base.links)
    links[1] = dataclasses.replace(links[1], d=0.6)
    robot = kd.Robot(links, convention="mdh", tool=base.tool, name="offset arm")
    c = compare_motion(robot, kd.planning.REPORT_MOTION, 0.01)
    runs = c.branches.runs
    assert len(runs) == 4
    peaks = [r.peak_torque[1] for r in runs]
    assert len({round(p, 6) for p in peaks}) == 4
    for r in runs:
        np.testing.assert_allclose(kd.fk(robot, r.q0)[:3, 3], REPORT_START, atol=1e-12)
        np.testing.assert_allclose(kd.fk(robot, r.qf)[:3, 3], REPORT_END, atol=1e-12)
    text = section.branch_sentence(robot, c.branches)
    assert text.count("; on ") == 3 and text.startswith("On front-down (the motion's branch) the elbow")
    others = sorted((r for r in runs if r.branch != "front-down"), key=lambda r: r.peak_torque[1])
    positions = [text.index(f"on {r.branch} the elbow") for r in others]
    assert positions == sorted(positions)
    for r in runs:
        assert f"joint 2 needs {section.short(r.peak_torque[1])} N m" in text
    via = kd.planning.Motion(name="via", kind="via", points=((1.3, 1.3, 1.3), (2.0, 1.5, 2.0), (2.0, 2.5, 2.5)),
                             durations=(0.5, 0.5))
    circle = kd.planning.Motion(name="circle", kind="circle", center=(1.5, 1.5, 2.0), radius=1.0,
                                normal=(0.0, 0.0, 1.0), duration=4.0)
    for m in (via, circle):
        cm = compare_motion(robot, m, 0.01)
        assert len(cm.branches.runs) == 4 and cm.profiles is None and "profiles are compared" in cm.notes[0]
        own = plan_motion(robot, m)
        t, q, qd, qdd = own.sample(0.01)
        np.testing.assert_allclose(cm.branches.run(own.branch).peak_torque,
                                   np.abs(pin_torques(robot, q, qd, qdd)).max(axis=0), rtol=1e-9)


# ------------------------------------------------------------------------------ profiles
def test_profiles_of_the_report_motion(report_readout):
    study, c = report_readout
    robot, pc = study.robot, c.profiles
    assert [r.profile for r in pc.runs] == ["cubic", "quintic", "trapezoidal"] and pc.profile == "cubic"
    D, T = np.abs(pc.qf - pc.q0), pc.duration
    cub, qui, trap = pc.runs
    # the cubic's acceleration jumps from rest to 6 D / T^2 and back: its jerk is unbounded
    assert np.all(np.isinf(cub.peak_jerk))
    np.testing.assert_allclose(cub.jump_start, 6 * D / T**2, rtol=1e-12)
    np.testing.assert_allclose(cub.jump_end, 6 * D / T**2, rtol=1e-12)
    assert np.all(cub.jump_inside == 0)
    # the quintic's is continuous; its peak jerk is 60 D / T^3, at the ends
    assert np.all(qui.jump_start == 0) and np.all(qui.jump_end == 0)
    np.testing.assert_allclose(qui.peak_jerk, 60 * D / T**3, rtol=1e-9)
    # the trapezoid jumps at both ends and at both blend ends
    assert np.all(np.isinf(trap.peak_jerk)) and np.all(trap.jump_inside > 0)
    # the cubic's peak torques sit at its ends (joint 1 at t_f, joints 2 and 3 at 0): where it jumps
    np.testing.assert_array_equal(cub.peak_time, [1.0, 0.0, 0.0])
    # Pinocchio on a dense resample of the closed forms gives the same peaks and RMS
    t = np.linspace(0.0, T, 4001)
    for run, by_hand in ((cub, cubic_by_hand), (qui, quintic_by_hand)):
        tau = pin_torques(robot, *by_hand(pc.q0, pc.qf, T, t))
        np.testing.assert_allclose(run.peak_torque, np.abs(tau).max(axis=0), rtol=2e-4)
        np.testing.assert_allclose(run.rms_torque, rms(t, tau), rtol=2e-4)
    assert qui.peak_torque[1] == pytest.approx(2.7275, abs=5e-4)


def test_acceleration_jumps_match_the_samples_either_side():
    rng = np.random.default_rng(5)
    q0, qf = rng.uniform(-2, 2, (2, 4))
    traj = kd.trajectory.trapezoidal(q0, qf, 2.0)
    jumps, times = acceleration_jumps(traj)
    assert jumps.shape == (4, 4)
    np.testing.assert_allclose(times, traj.breakpoints)
    eps = 1e-7
    for k, tk in enumerate(times):
        left = traj.sample(tk - eps)[2] if tk > 0 else 0.0
        right = traj.sample(tk + eps)[2] if tk < traj.duration else 0.0
        np.testing.assert_allclose(jumps[k], np.abs(right - left), atol=1e-5)
    spline = kd.plan(kd.rrr(), start_q=q0[:3], end_q=qf[:3], via_q=[(q0[:3] + qf[:3]) / 2], profile="quintic",
                     durations=[0.7, 0.9]).trajectory
    assert np.all(np.isfinite(peak_jerk(spline)))  # a quintic blend is C2: finite jerk
    jerk = np.diff(spline.sample(np.linspace(0, 1.6, 160001))[2], axis=0) / 1e-5
    np.testing.assert_allclose(peak_jerk(spline), np.abs(jerk).max(axis=0), rtol=1e-3)


# ------------------------------------------------------------------------------- holding
def test_holding_torque_of_the_report_motion(report_readout):
    study, c = report_readout
    robot, h = study.robot, c.holding
    # the numbers: holding the end pose needs 2.07 N m at joint 2, more than the 1.76 N m RMS
    assert abs(h.end[1]) == pytest.approx(2.0748, abs=5e-4)
    assert h.rms_torque[1] == pytest.approx(1.7565, abs=5e-4)
    assert abs(h.end[1]) > h.rms_torque[1]
    model = pin_model(robot)
    data = model.createData()
    m, (L2, L3) = 0.05, (3.0, 3.0)
    for q, g in ((c.profiles.q0, h.start), (c.profiles.qf, h.end)):
        np.testing.assert_allclose(g, pin.computeGeneralizedGravity(model, data, pin_q(model, q)), atol=1e-12)
        np.testing.assert_allclose(g, reference.rnea(robot, q, np.zeros(3), np.zeros(3)), atol=1e-12)
        # the arm's closed form (section "Equations of motion"): G2 = -g (L2 m2 / 2 + L2 m3) s2 - g L3 m3 s23 / 2
        s2, s23 = math.sin(q[1]), math.sin(q[1] + q[2])
        assert g[1] == pytest.approx(-G * (L2 * m / 2 + L2 * m) * s2 - G * L3 * m * s23 / 2, abs=1e-12)
        assert g[2] == pytest.approx(-G * L3 * m * s23 / 2, abs=1e-12)
    np.testing.assert_allclose(holding_torque(robot, np.stack([c.profiles.q0, c.profiles.qf])),
                               np.stack([h.start, h.end]), atol=1e-15)


# ----------------------------------------------------------------------------- sentences
def second_study_text(duration=0.8) -> str:
    """The ``init-study`` file edited to another arm (L = (1, 2, 1.5) m, heavier links) and motion."""
    t = study_template()
    edits = [
        ("mass = 0.05\ncom = [0.0, 0.0, -0.5]", "mass = 0.5\ncom = [0.0, 0.0, -0.5]"),
        ("mass = 0.05\ncom = [1.5, 0.0, 0.0]     # L2 / 2", "mass = 2.0\ncom = [1.0, 0.0, 0.0]     # L2 / 2"),
        ("a = 3.0                   # L2", "a = 2.0                   # L2"),
        ("mass = 0.05\ncom = [1.5, 0.0, 0.0]     # L3 / 2", "mass = 1.0\ncom = [0.75, 0.0, 0.0]    # L3 / 2"),
        ("(move link 3's com with it)\nalpha = 0.0\na = 3.0", "(move link 3's com with it)\nalpha = 0.0\na = 1.5"),
        ("points = [[1.3, 1.3, 1.3], [2.0, 2.5, 2.5]]", "points = [[2.0, 0.5, 0.5], [1.0, 1.5, 2.5]]"),
        ("from = [1.3, 1.3, 1.3]\nto = [2.0, 2.5, 2.5]", "from = [2.0, 0.5, 0.5]\nto = [1.0, 1.5, 2.5]"),
        ("duration = 1.0\nbranch", f"duration = {duration}\nbranch"),
        ('name = "report motion"', 'name = "pick"'),
        ('name = "RRR arm of the report (waist, shoulder, elbow)"', 'name = "heavier RRR arm"'),
    ]
    for old, new in edits:
        assert t.count(old) == 1, old
        t = t.replace(old, new)
    return t


def sentences(study):
    c = compare_motion(study.robot, study.motions[0], study.dt)
    r = study.robot
    return c, (section.branch_sentence(r, c.branches), section.profile_sentence(r, c.profiles),
               section.holding_sentence(r, c.holding))


def test_the_report_study_sentences_state_its_numbers(report_readout):
    study, c = report_readout
    branch, profile, holding = sentences(study)[1]
    assert branch == ("On front-down (the motion's branch) and back-down the elbow stays below the base ($z$ from "
                      "-1.66 to -0.44 m) and joint 2 needs 2.62 N m at its peak; on front-up and back-up the elbow "
                      "stays above the base ($z$ from 3.94 to 3.96 m) and joint 2 needs 1.10 N m at its peak.")
    assert profile.startswith("The cubic starts and stops with a jump in acceleration (joint 2's jumps by 3.55 "
                              r"$\mathrm{rad/s^2}$), so its jerk is unbounded, and its peak torques sit where it "
                              "jumps, at $t = 0$ (joints 2 and 3) and at $t = t_f$ = 1 s (joint 1).")
    assert ("the quintic, whose jerk stays finite (peak 35.45 $\\mathrm{rad/s^3}$), needs 2.73 N m at joint 2, "
            "more than") in profile
    assert holding == "Holding the end pose needs 2.07 N m at joint 2, more than the motion's 1.76 N m RMS."


def test_the_sentences_follow_the_numbers_of_another_arm(report_readout):
    first = sentences(report_readout[0])[1]
    study = study_from_toml(second_study_text())
    assert study.robot.links[1].inertial.mass == 2.0 and study.robot != report_readout[0].robot
    c, (branch, profile, holding) = sentences(study)
    assert set((branch, profile, holding)).isdisjoint(first)
    own, other = c.branches.run("front-down"), c.branches.run("front-up")
    # on this arm the motion's branch needs less at joint 2, and its elbow crosses the base's height
    assert own.peak_torque[1] < other.peak_torque[1]
    assert own.elbow_z[0] < c.branches.base_z < own.elbow_z[1]
    assert (f"the elbow passes the base's height ($z$ from {section.short(own.elbow_z[0])} to "
            f"{section.short(own.elbow_z[1])} m) and joint 2 needs {section.short(own.peak_torque[1])} N m") in branch
    assert branch.index(section.short(own.peak_torque[1])) < branch.index(section.short(other.peak_torque[1]))
    # the quintic needs less than the cubic here; joint 3's cubic peak is inside the motion, and said so
    cub, qui = c.profiles.run("cubic"), c.profiles.run("quintic")
    assert qui.peak_torque[1] < cub.peak_torque[1] and f"less than the cubic's {section.short(cub.peak_torque[1])}" \
        in profile
    assert 0 < cub.peak_time[2] < c.profiles.duration
    assert f"joint 3's peak is inside the motion, at $t$ = {cub.peak_time[2]:.2f} s" in profile
    # holding needs less than the motion's RMS at every joint
    hold = np.maximum(np.abs(c.holding.start), np.abs(c.holding.end))
    assert np.all(hold < c.holding.rms_torque)
    assert holding.startswith("Holding either end pose needs less than the motion's RMS at every joint")
    # the same arm moving slowly: now holding the end pose needs more than the RMS, and the sentence says so
    slow = study_from_toml(second_study_text(duration=3.0))
    c3, (_, _, holding3) = sentences(slow)
    h = c3.holding
    over = [i for i in range(3) if max(abs(h.start[i]), abs(h.end[i])) > h.rms_torque[i]]
    assert over == [1, 2]
    for i in over:
        pose, g = ("end", h.end[i]) if abs(h.end[i]) >= abs(h.start[i]) else ("start", h.start[i])
        assert (f"olding the {pose} pose needs {section.short(abs(g))} N m at joint {i + 1}, more than the motion's "
                f"{section.short(h.rms_torque[i])} N m RMS") in holding3


# ------------------------------------------------------------------------------- the report
def test_the_section_in_markdown_html_and_results_json(tmp_path):
    study = dataclasses.replace(study_from_toml(second_study_text()), sections=("readout",),
                                formats=("md", "html", "json"), animation=False)
    out = build_report(study, tmp_path / "r", parallel=False)
    md = (out / "report.md").read_text()
    html = (out / "report.html").read_text()
    c, (branch, profile, holding) = sentences(study)
    assert "## Engineering read-out: branches, profiles, holding" in md
    words = html_module.unescape(re.sub(r"<[^>]+>", "", html))  # the page's text, MathML as its characters
    for text in (branch, profile, holding):
        assert text in md and plain_text(tex(text)) in words
    assert "<math><mi>z</mi></math> from -0.66" in html
    assert "| front-down, the motion's (elbow down) |" in md and "| back-up (elbow up, shoulder back) |" in md
    res = json.loads((out / "data" / "results.json").read_text())["readout"][0]
    np.testing.assert_allclose(res["branches"]["runs"][1]["peak_torque"], c.branches.run("front-down").peak_torque)
    np.testing.assert_allclose(res["holding"]["end"], c.holding.end)
    assert res["profiles"]["runs"][0]["peak_jerk"] == [None, None, None]  # unbounded: null in JSON
    np.testing.assert_allclose(res["profiles"]["runs"][1]["peak_jerk"], c.profiles.run("quintic").peak_jerk)


def test_a_study_without_masses_skips_the_section_in_one_line(tmp_path):
    study = dataclasses.replace(default_study(), robot=kd.rrr(masses=None), sections=("readout",), formats=("md",),
                                animation=False)
    out = build_report(study, tmp_path / "r", parallel=False)
    md = (out / "report.md").read_text()
    assert "> This arm has no mass properties (link masses, centres of mass and inertias), so this section is " \
           "not computed." in md
    assert compute_study(study).readout is None

