"""Figures and animations: geometry against closed forms, every figure rendered headless (Agg)
to an image of the expected size that is not blank, animations read back with Pillow, plotly
figures checked for frames, slider, buttons and an offline HTML fragment, bad inputs."""

from __future__ import annotations

import io
import math
import os
import re
import subprocess
import sys

import matplotlib
import numpy as np
import pytest
from PIL import Image, ImageSequence
from robots import random_robot

import kinedyn
from kinedyn import Link, Robot
from kinedyn.viz import (
    animate,
    animate_side_by_side,
    arm_figure_3d,
    arm_figure_dict,
    html_fragment,
    line_figure,
    plot_arm,
    plot_arms_side_by_side,
    plot_joints,
    plot_power,
    plot_torques,
    plot_workspace,
    plotlyjs_script,
    save_animation,
    save_figure,
    style,
)
from kinedyn.viz._geometry import arm_geometry
from kinedyn.viz.workspace import wse_shells

matplotlib.use("Agg")

L1, L2, L3 = 1.0, 3.0, 3.0
DPI = 40  # small images keep the tests fast; sizes below are figsize * DPI


def hand_closed_form(q):
    """The report's hand position (DESIGN.md section 5), independent of the DH machinery."""
    q1, q2, q3 = np.moveaxis(np.asarray(q, float), -1, 0)
    r = L2 * np.sin(q2) + L3 * np.sin(q2 + q3)
    return np.stack([-np.cos(q1) * r, -np.sin(q1) * r, L1 + L2 * np.cos(q2) + L3 * np.cos(q2 + q3)], -1)


def ik_closed_form(p, elbow):
    """Elbow-up / elbow-down joint angles of the report's arm for hand positions p (m, 3)."""
    x, y, z = p.T
    q1 = np.arctan2(y, x)
    u = -(x * np.cos(q1) + y * np.sin(q1))
    w = z - L1
    c3 = (u ** 2 + w ** 2 - L2 ** 2 - L3 ** 2) / (2 * L2 * L3)
    q3 = elbow * np.arccos(c3)
    q2 = np.arctan2(u, w) - np.arctan2(L3 * np.sin(q3), L2 + L3 * np.cos(q3))
    return np.stack([q1, q2, q3], -1)


def sweep(N=21):
    t = np.linspace(0.0, 1.0, N)
    return t, np.pi / 3 * t[:, None] * np.ones(3)


def png(fig, dpi=DPI):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    buf.seek(0)
    return Image.open(buf).convert("RGB")


def assert_picture(img, size):
    assert img.size == size
    a = np.asarray(img, dtype=float)
    assert a.std() > 8.0, "the image is (nearly) blank"
    assert (a.reshape(-1, 3).std(axis=1) > 30).mean() > 0.003, "no coloured pixels drawn"


def px(figsize, dpi=DPI):
    return (round(figsize[0] * dpi), round(figsize[1] * dpi))


# -- geometry ------------------------------------------------------------------------------------
def test_arm_polyline_of_report_arm_matches_closed_form(rng):
    R = kinedyn.rrr()
    q = rng.uniform(-np.pi, np.pi, (50, 3))
    g = arm_geometry(R, q)
    np.testing.assert_allclose(g.tool, hand_closed_form(q), atol=1e-12)
    np.testing.assert_allclose(g.points[:, -1], hand_closed_form(q), atol=1e-12)
    # Shoulder at (0, 0, L1); the elbow is L2 from it and L3 from the hand.
    np.testing.assert_allclose(g.joints[:, 1], np.broadcast_to([0, 0, L1], (50, 3)), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(g.joints[:, 2] - g.joints[:, 1], axis=1), L2)
    np.testing.assert_allclose(np.linalg.norm(g.tool - g.joints[:, 2], axis=1), L3)
    # Colour runs: pedestal (link 1), upper arm (link 2), forearm (link 3).
    assert [k for k, _, _ in g.groups] == [0, 1, 2, 3]


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_arm_polyline_segments_have_dh_lengths(rng, convention):
    """Each corner of the polyline splits a link's offsets: one piece is |a|, the other |d|
    (with the joint variable for a prismatic joint) and lies along the joint axis."""
    for _ in range(5):
        R = random_robot(rng, 4, convention=convention, prismatic=None, inertia=False, base=True)
        q = rng.uniform(-1.5, 1.5, (7, 4))
        g = arm_geometry(R, q)
        P = g.points
        n = R.dof
        for i, lk in enumerate(R.links):
            d = lk.d + (q[:, i] + lk.offset if not lk.is_revolute else 0.0)
            if convention == "mdh":  # o_i -> corner: a_i (row i+1); corner -> o_{i+1}: d_{i+1}
                a_piece, d_piece = P[:, 2 * i + 1] - P[:, 2 * i], P[:, 2 * i + 2] - P[:, 2 * i + 1]
            else:  # o_{i-1} -> corner: d_i along z_{i-1}; corner -> o_i: a_i
                d_piece, a_piece = P[:, 2 * i + 1] - P[:, 2 * i], P[:, 2 * i + 2] - P[:, 2 * i + 1]
            np.testing.assert_allclose(np.linalg.norm(a_piece, axis=1), abs(lk.a), atol=1e-12)
            np.testing.assert_allclose(np.linalg.norm(d_piece, axis=1), np.abs(d), atol=1e-12)
            np.testing.assert_allclose(np.cross(d_piece, g.axes[:, i]), 0.0, atol=1e-12)
        np.testing.assert_allclose(np.linalg.norm(P[:, -1] - P[:, 2 * n], axis=1),
                                   np.linalg.norm(R.T_tool[:3, 3]), atol=1e-12)
        np.testing.assert_allclose(P[:, -1], kinedyn.fk(R, q)[:, :3, 3], atol=1e-12)


# -- static figures --------------------------------------------------------------------------------
def test_plot_arm_renders_with_equal_axes():
    R = kinedyn.rrr()
    t, q = sweep()
    fig = plot_arm(R, q[::5], path=kinedyn.fk(R, q)[:, :3, 3], title="sweep")
    assert_picture(png(fig), px(style.FIGSIZE_3D))
    ax = fig.axes[0]
    spans = [np.ptp(lim) for lim in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())]
    np.testing.assert_allclose(spans, spans[0])
    np.testing.assert_allclose(ax.get_box_aspect() / ax.get_box_aspect()[0], 1.0)
    assert [ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()] == ["x (m)", "y (m)", "z (m)"]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[:4] == ["base", "joint 1", "joint 2", "joint 3"] and "hand path" in labels
    # The solid arm is the last configuration: its tool marker sits at the closed-form hand.
    tool = [ln for ln in ax.lines if ln.get_label() == "tool"][0]
    np.testing.assert_allclose(np.ravel(tool.get_data_3d()), hand_closed_form(q[20]), atol=1e-12)


def test_plot_arm_into_given_axes_and_other_robots():
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4, 4))
    ax = fig.add_subplot(projection="3d")
    assert plot_arm(kinedyn.puma560(), np.zeros(6), ax=ax, frames=True) is fig
    assert_picture(png(fig), (160, 160))
    with pytest.raises(ValueError, match="ax must be a 3-D Axes"):
        plot_arm(kinedyn.rrr(), np.zeros(3), ax=Figure().add_subplot())
    with pytest.raises(ValueError, match=r"q must have shape \(\.\.\., 3\)"):
        plot_arm(kinedyn.rrr(), np.zeros(4))


def test_plot_joints_draws_the_velocity_not_the_angle():
    t = np.linspace(0, 1, 41)
    traj_q = np.stack([np.sin(t), t ** 2, -t], 1)
    qd = np.stack([np.cos(t), 2 * t, -np.ones_like(t)], 1)
    qdd = np.stack([-np.sin(t), 2 * np.ones_like(t), 0 * t], 1)
    fig = plot_joints(t, traj_q, qd, qdd, title="motion")
    assert_picture(png(fig), px((style.FIGSIZE_TIME[0], 0.9 + 2.1 * 3)))
    axes = fig.axes
    assert len(axes) == 3
    for ax, data in zip(axes, (traj_q, qd, qdd), strict=True):
        for i, line in enumerate(ax.get_lines()[:3]):
            np.testing.assert_allclose(line.get_ydata(), data[:, i])
            assert matplotlib.colors.to_hex(line.get_color()) == style.joint_color(i).lower()
    assert axes[0].get_ylabel() == "q (rad)"
    assert axes[1].get_ylabel() == "q\u0307 (rad/s)"  # q with a dot above
    assert axes[2].get_ylabel() == "q\u0308 (rad/s\u00b2)"
    assert axes[2].get_xlabel() == "t (s)"
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["joint 1", "joint 2", "joint 3"]
    deg = plot_joints(t, traj_q, unit="deg")
    np.testing.assert_allclose(deg.axes[0].get_lines()[1].get_ydata(), np.degrees(traj_q[:, 1]))
    assert deg.axes[0].get_ylabel() == "q (deg)"


def test_curves_that_coincide_are_told_apart():
    """A joint whose curve lies on another's (the KR 6's waist and flange on a line under a gripper pointing
    down: q1' = q6') is drawn dashed on top, in its own colour, and the panel says which coincide; curves that
    only cross are left alone, and the legend stays solid."""
    from kinedyn.viz.static import coinciding

    t = np.linspace(0, 2, 101)
    qd = np.stack([np.sin(t), 0.5 * np.cos(t), np.sin(t) + 1e-6, 0 * t, 0 * t], 1)
    q = np.stack([1 - np.cos(t), 0.5 * np.sin(t), 2 - np.cos(t), 0 * t + 0.3, 0 * t - 0.3], 1)
    assert coinciding(qd) == {2: 0, 4: 3} and coinciding(q) == {}
    assert coinciding(np.stack([t, t + 0.01], 1)) == {}  # 0.5 % of the range apart: two curves
    fig = plot_joints(t, q, qd, title="motion")
    lines = [ln for ln in fig.axes[1].get_lines() if ln.get_label().startswith("joint")]
    assert [ln.get_linestyle() for ln in lines] == ["-", "-", "--", "-", "--"]
    assert matplotlib.colors.to_hex(lines[2].get_color()) == style.joint_color(2).lower()
    assert lines[2].get_zorder() > lines[0].get_zorder()
    assert fig.axes[1].get_title(loc="right") == ("joint 1 and joint 3 coincide; joint 4 and joint 5 coincide "
                                                  "(dashed on top)")
    assert fig.axes[0].get_title(loc="right") == ""
    assert all(h.get_linestyle() == "-" for h in fig.legends[0].legend_handles)
    png(fig)


def test_a_hand_path_is_drawn_over_the_arm():
    """A vertical line with the tool pointing down runs along the last link: the path is drawn over the arm
    (zorders, not depth, decide), so it cannot hide behind that link."""
    from kinedyn.kinematics import fk

    arm = kinedyn.load_robot(os.path.join(os.path.dirname(__file__), "data", "engineer_arm.toml"))
    q = np.array([[0.14, 1.1, -1.6, -1.07], [0.14, 1.0, -1.7, -0.87]])
    hand = fk(arm, q)[:, :3, 3]
    fig = plot_arm(arm, q, path=hand, frames=False)
    ax = fig.axes[0]
    (path,) = [ln for ln in ax.get_lines() if ln.get_label() == "hand path"]
    assert ax.computed_zorder is False
    assert path.get_zorder() > max(ln.get_zorder() for ln in ax.get_lines() if ln is not path)
    png(fig)
    plain = plot_arm(arm, q[-1])  # no path: the artists keep their depth order
    assert plain.axes[0].computed_zorder is True


def test_plot_joints_bad_inputs_name_the_argument():
    t = np.linspace(0, 1, 11)
    q = np.zeros((11, 3))
    with pytest.raises(ValueError, match=r"^q must have shape \(N, n\) with N = len\(t\) = 11, "
                                         r"got shape \(10, 3\)"):
        plot_joints(t, q[:10])
    with pytest.raises(ValueError, match=r"^qd must have shape \(N, 3\)"):
        plot_joints(t, q, np.zeros((11, 2)))
    with pytest.raises(ValueError, match=r"^qdd must have shape"):
        plot_joints(t, q, q, np.zeros((12, 3)))
    with pytest.raises(ValueError, match=r"^t must be strictly increasing"):
        plot_joints(t[::-1], q)
    with pytest.raises(ValueError, match=r"^t must be a 1-D array"):
        plot_joints(np.zeros((11, 1)), q)
    with pytest.raises(ValueError, match=r"^q must be finite"):
        plot_joints(t, np.full((11, 3), np.nan))
    with pytest.raises(ValueError, match=r"^unit must be one of"):
        plot_joints(t, q, unit="grad")
    with pytest.raises(ValueError, match=r"^labels must have one name per joint \(3\), got 2"):
        plot_joints(t, q, labels=["a", "b"])


def _components(t, n=3, friction=True):
    rng = np.random.default_rng(1)
    parts = {k: np.sin(np.outer(t, rng.uniform(1, 5, n)) + rng.uniform(0, 3, n))
             for k in ("inertial", "coriolis", "gravity")}
    parts["friction"] = 0.1 * np.cos(np.outer(t, np.ones(n))) if friction else np.zeros((len(t), n))
    parts["total"] = sum(parts.values())
    return parts


def test_plot_torques_one_panel_per_joint_with_the_split():
    t = np.linspace(0, 1, 51)
    c = _components(t)
    fig = plot_torques(t, c, title="torques")
    assert_picture(png(fig), px((style.FIGSIZE_TIME[0], 1.0 + 2.0 * 3)))
    assert len(fig.axes) == 3
    for i, ax in enumerate(fig.axes):
        assert ax.get_title(loc="left") == f"joint {i + 1}"
        assert ax.get_ylabel() == f"\u03c4{chr(0x2080 + i + 1)} (N m)"  # tau with a subscript digit
        lines = {ln.get_label(): ln for ln in ax.get_lines() if not ln.get_label().startswith("_")}
        assert len(lines) == 5
        np.testing.assert_allclose(lines["total"].get_ydata(), c["total"][:, i])
        np.testing.assert_allclose(lines["gravity g(q)"].get_ydata(), c["gravity"][:, i])
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert legend[0] == "total (joint colour)" and "friction" in legend
    # Zero friction is left out; six joints go in two columns.
    t6 = np.linspace(0, 2, 21)
    fig6 = plot_torques(t6, _components(t6, 6, friction=False))
    assert len([a for a in fig6.axes if a.get_visible()]) == 6
    assert "friction" not in [t.get_text() for t in fig6.legends[0].get_texts()]
    assert_picture(png(fig6), px((style.FIGSIZE_TIME[0] * 1.6, 1.0 + 2.0 * 3)))


def test_a_joint_that_carries_nothing_is_drawn_flat_not_as_blown_up_rounding_noise():
    """A vertical waist under gravity: its torque is 0 up to 1e-18 N m of rounding. Drawn as it is,
    matplotlib fills the panel with that noise (an axis in units of 1e-18); it is drawn as 0."""
    rng = np.random.default_rng(3)
    t = np.linspace(0, 1, 51)
    c = _components(t)
    noise = 1e-18 * rng.standard_normal(len(t))
    for k in c:
        c[k] = np.array(c[k], dtype=float)
        c[k][:, 0] = noise if k in ("total", "inertial") else 0.0
    fig = plot_torques(t, c)
    for ln in fig.axes[0].get_lines():
        assert not np.any(ln.get_ydata()), ln.get_label()
    lo, hi = fig.axes[0].get_ylim()
    assert hi - lo > 1e-6  # not a 1e-18 axis
    total = [ln for ln in fig.axes[1].get_lines() if ln.get_label() == "total"][0]
    np.testing.assert_allclose(total.get_ydata(), c["total"][:, 1])  # real torques untouched
    qd = np.column_stack([noise, np.sin(t)])
    fig = plot_joints(t, np.zeros((len(t), 2)), qd)
    assert not np.any(fig.axes[1].get_lines()[0].get_ydata())
    np.testing.assert_allclose(fig.axes[1].get_lines()[1].get_ydata(), np.sin(t))
    fig = plot_power(t, qd)
    assert not np.any(fig.axes[0].get_lines()[0].get_ydata())


def test_plot_torques_from_the_dynamics_module():
    """The dict kinedyn.dynamics.torque_components returns plots as it is."""
    from kinedyn.dynamics import torque_components

    R = kinedyn.rrr()
    t, q = sweep(11)
    qd = np.full_like(q, np.pi / 3)
    c = torque_components(R, q, qd, np.zeros_like(q))
    fig = plot_torques(t, c)
    total = [ln for ln in fig.axes[1].get_lines() if ln.get_label() == "total"][0]
    np.testing.assert_allclose(total.get_ydata(), c["total"][:, 1], atol=1e-12)  # 2.6e-16 at t = 0 drawn as 0
    # with a tool wrench, its part J^T f is drawn and named in the legend
    c = torque_components(R, q, qd, np.zeros_like(q), f_tip=[0, 0, -10, 0, 0, 0])
    fig = plot_torques(t, c)
    ext = [ln for ln in fig.axes[1].get_lines() if ln.get_label().startswith("external")][0]
    np.testing.assert_allclose(ext.get_ydata(), c["external"][:, 1], atol=1e-12)
    assert any(x.get_text().startswith("external") for x in fig.legends[0].get_texts())
    assert_picture(png(fig), px(tuple(fig.get_size_inches())))


def test_plot_torques_bad_inputs():
    t = np.linspace(0, 1, 11)
    c = _components(t)
    with pytest.raises(ValueError, match="missing 'gravity'"):
        plot_torques(t, {k: v for k, v in c.items() if k != "gravity"})
    with pytest.raises(ValueError, match="unknown key 'gravty'"):
        plot_torques(t, {**c, "gravty": c["gravity"]})
    with pytest.raises(ValueError, match=r"^components\['coriolis'\] must have shape \(N, 3\)"):
        plot_torques(t, {**c, "coriolis": c["coriolis"][:, :2]})
    with pytest.raises(ValueError, match=r"^components\['total'\] must have shape .* N = len\(t\) = 10"):
        plot_torques(t[:10], c)


def test_workspace_shells_agree_with_sampled_reach():
    """The analytic stretched/folded radii and waist-axis cylinder are the extremes that
    random configurations reach (an independent, sampled route)."""
    from kinedyn.kinematics.forward import tool_position

    cases = [
        (kinedyn.rrr(), dict(shoulder=1.0, outer=6.0, inner=0.0, axis=0.0)),
        (kinedyn.rrr(0.5, 3.0, 2.0), dict(shoulder=0.5, outer=5.0, inner=1.0, axis=0.0)),
    ]
    # A shoulder offset d2, an elbow offset d3 and a tool point off the forearm's axis.
    offset = Robot([Link(alpha=0, a=0, d=0.8), Link(alpha=-math.pi / 2, a=0, d=0.3),
                    Link(alpha=0, a=1.2, d=-0.1)], tool=np.array(
        [[1, 0, 0, 0.9], [0, 1, 0, 0.25], [0, 0, 1, 0.05], [0, 0, 0, 1.0]]))
    cases.append((offset, None))
    rng = np.random.default_rng(3)
    for R, expected in cases:
        s = wse_shells(R)
        if expected is not None:
            for key, value in expected.items():
                assert s[key] == pytest.approx(value, abs=1e-12), key
        q = rng.uniform(-np.pi, np.pi, (200_000, 3))
        p = tool_position(R, q)
        dist = np.linalg.norm(p - [0, 0, s["shoulder"]], axis=1)
        r = np.hypot(p[:, 0], p[:, 1])
        assert dist.max() <= s["outer"] + 1e-9 and dist.max() > s["outer"] - 0.01
        assert dist.min() >= s["inner"] - 1e-9 and dist.min() < s["inner"] + 0.02
        assert r.min() >= s["axis"] - 1e-9 and r.min() < s["axis"] + 0.02
    assert wse_shells(offset)["axis"] == pytest.approx(0.05 - 0.1 + 0.3)
    # Joint 3 kept away from 0 and pi: the arm can neither stretch nor fold.
    limited = kinedyn.rrr(limits=[(-np.pi, np.pi), (-np.pi, np.pi), (0.5, 2.5)])
    assert wse_shells(limited)["outer"] is None and wse_shells(limited)["inner"] is None
    assert wse_shells(kinedyn.puma560()) is None and wse_shells(kinedyn.planar_2r()) is None


def test_plot_workspace_renders_for_family_and_general_arms():
    fig = plot_workspace(kinedyn.rrr(), samples=20_000, bins=60)
    side, top = fig.axes[:2]
    assert side.get_xlabel() == "r, distance from joint-1 axis (m)" and side.get_ylabel() == "z (m)"
    assert top.get_xlabel() == "x (m)" and top.get_ylabel() == "y (m)"
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any("stretched shell, 6 m" in s for s in legend)
    assert any("waist axis" in s for s in legend)
    w, h = fig.get_size_inches()
    assert_picture(png(fig), px((w, h)))
    fig2 = plot_workspace(kinedyn.puma560(), samples=5_000, bins=40)
    assert "near-singular samples" in [t.get_text() for t in fig2.legends[0].get_texts()]
    assert_picture(png(fig2), px(tuple(fig2.get_size_inches())))
    prismatic = Robot([Link(joint="prismatic"), Link(a=0.5)])
    with pytest.raises(ValueError, match="joint 1 is prismatic without limits"):
        plot_workspace(prismatic)
    with pytest.raises(ValueError, match="samples must be an integer >= 100"):
        plot_workspace(kinedyn.rrr(), samples=10)


def test_save_figure_writes_png_and_svg_atomically(tmp_path):
    fig = plot_arm(kinedyn.rrr(), np.zeros(3))
    out = save_figure(fig, tmp_path / "arm.png", dpi=DPI)
    assert Image.open(out).size == px(style.FIGSIZE_3D)
    save_figure(fig, tmp_path / "arm.svg")
    assert (tmp_path / "arm.svg").read_text().lstrip().startswith("<?xml")
    assert sorted(os.listdir(tmp_path)) == ["arm.png", "arm.svg"]
    with pytest.raises(ValueError, match="path must end in an image extension"):
        save_figure(fig, tmp_path / "arm")
    # Several files from one layout pass: the same picture as saving them one by one.
    t, q = sweep()
    fig = plot_joints(t, q, np.gradient(q, t, axis=0))  # a figure with constrained layout
    one = save_figure(fig, tmp_path / "j.png", dpi=DPI)
    pair = save_figure(fig, [tmp_path / "b.png", tmp_path / "b.svg"], dpi=DPI)
    assert pair == [str(tmp_path / "b.png"), str(tmp_path / "b.svg")]
    a, b = (np.asarray(Image.open(p).convert("RGB"), dtype=int) for p in (pair[0], one))
    assert a.shape == b.shape and np.abs(a - b).max() <= 3 and np.mean(a != b) < 1e-4  # up to anti-aliasing noise
    assert fig.get_layout_engine() is not None  # the figure keeps its layout engine
    # The same figure gives the same SVG bytes (no date, fixed ids), so reports can be diffed.
    fig = plot_joints(t, q, np.gradient(q, t, axis=0))
    save_figure(fig, tmp_path / "d.png", dpi=DPI)  # as above: one file, then the pair
    again = save_figure(fig, [tmp_path / "c.png", tmp_path / "c.svg"], dpi=DPI)
    assert (tmp_path / "b.svg").read_bytes() == open(again[1], "rb").read()
    assert "<dc:date>" not in (tmp_path / "b.svg").read_text()


def test_png_figures_are_stored_on_an_exact_palette(tmp_path, rng):
    from kinedyn.viz._palette import Palette

    fig = plot_arm(kinedyn.rrr(), np.zeros(3))
    save_figure(fig, tmp_path / "p.png", dpi=100)
    save_figure(fig, tmp_path / "full.png", dpi=100, palette=False)
    small, full = (Image.open(tmp_path / n) for n in ("p.png", "full.png"))
    assert small.mode == "P" and full.mode == "RGBA" and small.size == full.size
    assert (tmp_path / "p.png").stat().st_size < 0.6 * (tmp_path / "full.png").stat().st_size
    a, b = (np.asarray(im.convert("RGB"), dtype=int) for im in (small, full))
    err = np.abs(a - b).max(axis=2)
    # the flat colours (background, panes, links) are exact; only antialiased edge pixels move, a little
    assert np.mean(err == 0) > 0.98 and np.mean(err > 24) < 0.002
    assert np.array_equal(a[0, 0], [255, 255, 255])
    # the palette itself: the most frequent colours kept exactly, any other mapped to its nearest entry
    pix = rng.integers(0, 256, (300, 3)).astype(np.uint8)
    img = np.concatenate([np.repeat(pix[:5], 100, axis=0), pix[5:]])[None]
    pal = Palette(img, size=8)
    idx = pal.indices(img)[0]
    np.testing.assert_array_equal(pal.colours[idx[:500]], img[0, :500])  # the five frequent ones: exact
    d = ((img[0, :, None, :].astype(int) - pal.colours[None]) ** 2).sum(-1)
    np.testing.assert_array_equal(d[np.arange(d.shape[0]), idx], d.min(axis=1))  # the rest: nearest


@pytest.mark.parametrize("title", [None, "The arm at q = 0", "two\nlines"])
def test_plot_arm_places_its_axes_where_constrained_layout_would(title):
    fig = plot_arm(kinedyn.rrr(), np.zeros(3), title=title)
    assert fig.get_layout_engine() is None  # placed once, by plot_arm
    fixed = np.array(fig.axes[0].get_position(original=True).bounds)
    fig.set_layout_engine("constrained")
    fig.get_layout_engine().execute(fig)
    laid = np.array(fig.axes[0].get_position(original=True).bounds)
    h_px = fig.get_figheight() * fig.dpi
    np.testing.assert_allclose(fixed * h_px, laid * h_px, atol=2.5)  # within 2.5 px of constrained layout
    if title:  # the title is inside the figure and clear of the axes box
        r = fig.canvas.get_renderer()
        assert fig.axes[0].title.get_window_extent(r).y1 <= h_px + 0.5


# -- animations ----------------------------------------------------------------------------------
def _gif_frames(path):
    with Image.open(path) as im:
        return [f.convert("RGB") for f in ImageSequence.Iterator(im)], im.info.get("duration")


def test_animate_writes_gif_with_every_frame(tmp_path):
    R = kinedyn.rrr()
    t, q = sweep(41)
    calls = []
    out = tmp_path / "sweep.gif"
    anim = animate(R, q, t, path=out, fps=20, frames=9, dpi=DPI,
                   progress=lambda i, n: calls.append((i, n)))
    frames, duration = _gif_frames(out)
    assert len(frames) == 9 and anim.kinedyn_frames == 9
    assert frames[0].size == px(style.FIGSIZE_3D)
    assert duration == 50
    assert calls == [(i, 9) for i in range(1, 10)]
    for f in (frames[0], frames[-1]):
        assert_picture(f, px(style.FIGSIZE_3D))
    assert os.listdir(tmp_path) == ["sweep.gif"]
    # The blitted GIF frame looks like a full redraw of the same moment.
    anim._kinedyn_update(8)
    full = png(anim._fig)
    diff = np.abs(np.asarray(full, float) - np.asarray(frames[-1], float))
    assert diff.mean() < 3.0 and (diff.max(axis=2) > 60).mean() < 0.01
    # The last frame shows the hand where the closed form puts it, with the trail behind it.
    ax = anim._fig.axes[0]
    tool = [ln for ln in ax.lines if ln.get_label() == "tool"][0]
    np.testing.assert_allclose(np.ravel(tool.get_data_3d()), hand_closed_form(q[-1]), atol=1e-12)
    trail = [ln for ln in ax.lines if ln.get_label() == "hand path"][0]
    assert np.asarray(trail.get_data_3d()).shape == (3, 41)


def test_animate_side_by_side_elbow_up_and_down(tmp_path):
    R = kinedyn.rrr()
    s = np.linspace(0, 2 * np.pi, 25)
    circle = np.array([2.0, 2.0, 2.5]) + 0.8 * np.stack(
        [np.cos(s) / math.sqrt(2), -np.cos(s) / math.sqrt(2), np.sin(s)], 1)
    qa, qb = ik_closed_form(circle, +1), ik_closed_form(circle, -1)
    np.testing.assert_allclose(kinedyn.fk(R, qa)[:, :3, 3], circle, atol=1e-12)
    np.testing.assert_allclose(kinedyn.fk(R, qb)[:, :3, 3], circle, atol=1e-12)
    out = tmp_path / "circle.gif"
    anim = animate_side_by_side(R, [qa, qb], titles=["q3 > 0", "q3 < 0"], reference=circle,
                                t=np.linspace(0, 2, 25), path=out, frames=6, dpi=DPI)
    frames, _ = _gif_frames(out)
    w, h = style.FIGSIZE_SIDE_BY_SIDE
    assert len(frames) == 6 and frames[0].size == px((w, h))
    assert_picture(frames[3], px((w, h)))
    a, b = anim._fig.axes
    assert a.get_title() == "q3 > 0" and b.get_title() == "q3 < 0"
    assert a.get_xlim() == b.get_xlim() and a.get_zlim() == b.get_zlim()
    assert anim._fig._suptitle.get_text() == "t = 0.00 s"  # saving leaves the first frame
    anim._kinedyn_update(5)
    assert anim._fig._suptitle.get_text() == "t = 2.00 s"
    with pytest.raises(ValueError, match=r"q_trajs\[1\] must have the same number of samples"):
        animate_side_by_side(R, [qa, qb[:-1]])
    with pytest.raises(ValueError, match="titles must have one entry per trajectory"):
        animate_side_by_side(R, [qa, qb], titles=["one"])


def test_animation_errors_leave_no_files(tmp_path, monkeypatch):
    R = kinedyn.rrr()
    t, q = sweep(5)
    with pytest.raises(ValueError, match=r"^t must have one time per sample \(5\), got 4"):
        animate(R, q, t[:4])
    with pytest.raises(ValueError, match=r"^q_traj must have shape \(\.\.\., 3\)"):
        animate(R, q[:, :2])
    with pytest.raises(ValueError, match="^fps must be a positive number"):
        animate(R, q, fps=0)
    with pytest.raises(ValueError, match="^frames must be a positive integer"):
        animate(R, q, frames=0)
    with pytest.raises(ValueError, match="^progress must be a callable"):
        animate(R, q, progress=3)
    anim = animate(R, q, t, frames=2)
    with pytest.raises(ValueError, match=r"path must end in \.gif or \.mp4"):
        save_animation(anim, tmp_path / "a.avi")
    import kinedyn.viz.animation as module

    monkeypatch.setattr(module, "find_ffmpeg", lambda: None)
    with pytest.raises(FileNotFoundError, match="MP4 needs ffmpeg"):
        save_animation(anim, tmp_path / "a.mp4")
    assert os.listdir(tmp_path) == []
    save_animation(anim, tmp_path / "a.gif", dpi=DPI)  # the same animation still saves as GIF
    assert len(_gif_frames(tmp_path / "a.gif")[0]) == 2


def test_animate_writes_mp4_with_ffmpeg(tmp_path):
    from kinedyn.viz.animation import find_ffmpeg

    assert find_ffmpeg(), "no ffmpeg: the test extra installs imageio-ffmpeg, which ships one"
    t, q = sweep(6)
    animate(kinedyn.rrr(), q, t, path=tmp_path / "sweep.mp4", frames=6, dpi=DPI)
    data = (tmp_path / "sweep.mp4").read_bytes()
    assert len(data) > 1000 and data[4:8] == b"ftyp"
    assert os.listdir(tmp_path) == ["sweep.mp4"]


# -- plotly ----------------------------------------------------------------------------------------
def test_arm_figure_3d_has_frames_slider_and_buttons():
    R = kinedyn.rrr()
    t, q = sweep(31)
    circle = hand_closed_form(q)
    fig = arm_figure_3d(R, q, t, hand_path=circle, title="sweep", frames=11)
    assert len(fig.frames) == 11
    names = [f.name for f in fig.frames]
    assert names[0] == "0.00" and names[-1] == "1.00"
    (slider,) = fig.layout.sliders
    assert [s.label for s in slider.steps] == names
    assert all(s.method == "animate" and list(s.args[0]) == [s.label] for s in slider.steps)
    assert slider.currentvalue.prefix == "t = " and slider.currentvalue.suffix == " s"
    (menu,) = fig.layout.updatemenus
    play, pause = menu.buttons
    assert "Play" in play.label and play.method == "animate" and play.args[0] is None
    assert "Pause" in pause.label and list(pause.args[0]) == [None]
    # Equal axis ranges, cubic scene, units on the axes.
    scene = fig.layout.scene
    spans = [np.ptp(a.range) for a in (scene.xaxis, scene.yaxis, scene.zaxis)]
    np.testing.assert_allclose(spans, spans[0])
    assert (scene.aspectratio.x, scene.aspectratio.y, scene.aspectratio.z) == (1, 1, 1)
    assert scene.xaxis.title.text == "x (m)" and scene.zaxis.title.text == "z (m)"
    # The last frame puts the tool at the closed-form hand and the trail holds every sample.
    last = fig.frames[-1]
    by_trace = dict(zip(last.traces, last.data, strict=True))
    tool_index = [i for i, d in enumerate(fig.data) if d.name == "tool"][0]
    trail_index = [i for i, d in enumerate(fig.data) if d.name == "hand path"][0]
    tool = by_trace[tool_index]
    # (coordinates rounded to a ten-thousandth of the view: a tenth of a pixel)
    np.testing.assert_allclose([tool.x[0], tool.y[0], tool.z[0]], circle[-1], atol=1e-4 * spans[0])
    assert len(by_trace[trail_index].x) == 31
    assert [d.name for d in fig.data][:2] == ["base", "target path"]
    # About five labelled ticks per axis at a round step (not ten crowded into the corner), and a small
    # hollow base marker that link 1, which starts there, shows through.
    for a in (scene.xaxis, scene.yaxis, scene.zaxis):
        ticks = np.arange(np.ceil(a.range[0] / a.dtick), np.floor(a.range[1] / a.dtick) + 1)
        assert 3 <= len(ticks) <= 7 and a.dtick in (1, 2, 2.5, 5)
    base = fig.data[0]
    assert base.marker.symbol == "square-open" and base.marker.size < fig.data[-2].marker.size
    still = arm_figure_3d(R, np.zeros(3))
    assert not still.frames and not still.layout.sliders


def test_side_by_side_figure_plays_both_motions_on_one_slider():
    import plotly.graph_objects as go

    from kinedyn.viz import side_by_side_figure_dict
    from kinedyn.viz.interactive import TRAIL_POINTS

    R = kinedyn.rrr()
    s = np.linspace(0, 2 * np.pi, 401)
    circle = np.array([2.0, 2.0, 2.5]) + 0.8 * np.stack(
        [np.cos(s) / math.sqrt(2), -np.cos(s) / math.sqrt(2), np.sin(s)], 1)
    qa, qb = ik_closed_form(circle, +1), ik_closed_form(circle, -1)
    d = side_by_side_figure_dict(R, [qa, qb], titles=["up", "down"], t=np.linspace(0, 4, 401),
                                 hand_path=circle, frames=41)
    fig = go.Figure(d)  # plotly accepts it as it is
    assert [a.text for a in fig.layout.annotations] == ["up", "down"]
    assert {tr.scene for tr in fig.data} == {"scene", "scene2"}
    assert fig.layout.scene.xaxis.range == fig.layout.scene2.xaxis.range  # equal axes
    assert len(fig.frames) == 41 and len(fig.layout.sliders[0].steps) == 41
    last = fig.frames[-1]
    tools = [i for i, tr in enumerate(fig.data) if tr.name == "tool"]
    trails = [i for i, tr in enumerate(fig.data) if tr.name == "hand path"]
    by_trace = dict(zip(last.traces, last.data, strict=True))
    for i, q in zip(tools, (qa, qb), strict=True):  # each panel's tool where FK puts that branch's hand
        tool = by_trace[i]
        np.testing.assert_allclose([tool.x[0], tool.y[0], tool.z[0]], kinedyn.fk(R, q[-1])[:3, 3], atol=1e-3)
    for i, j in zip(trails, tools, strict=True):  # the trail is thinned to about TRAIL_POINTS samples ...
        trail, tool = by_trace[i], by_trace[j]
        assert 50 <= len(trail.x) <= TRAIL_POINTS + 2
        assert (trail.x[-1], trail.y[-1], trail.z[-1]) == (tool.x[0], tool.y[0], tool.z[0])  # ... to the hand
    assert sum(tr.showlegend is not False for tr in fig.data if tr.scene == "scene2") == 0  # one legend
    with pytest.raises(ValueError, match=r"q_trajs\[1\] must have the same number of samples"):
        side_by_side_figure_dict(R, [qa, qb[:-1]])
    with pytest.raises(ValueError, match="titles must have one entry per trajectory"):
        side_by_side_figure_dict(R, [qa, qb], titles=["one"])


def test_arm_figure_dict_is_a_valid_plotly_figure_and_the_same_page():
    import plotly.graph_objects as go

    t, q = sweep(21)
    R = kinedyn.rrr()
    d = arm_figure_dict(R, q, t, hand_path=hand_closed_form(q), title="sweep", frames=7)
    checked = go.Figure(d)  # plotly's validators accept every property (they raise on a wrong one)
    assert checked.to_dict() == d  # nothing dropped or renamed, template inlined as plotly would
    assert checked.layout.template.layout.paper_bgcolor == "white"  # plotly_white, not a name
    fig = arm_figure_3d(R, q, t, hand_path=hand_closed_form(q), title="sweep", frames=7)
    assert fig.to_dict() == d
    frag = html_fragment(d, div_id="a")
    assert 'id="a"' in frag and "Plotly.addFrames" in frag and "src=" not in frag and "http" not in frag
    assert '"paper_bgcolor":"white"' in frag.replace(" ", "")  # the template travels with the page
    with pytest.raises(ValueError, match="q_traj"):
        arm_figure_dict(R, np.zeros((4, 2)))


def test_html_fragment_is_offline_and_small():
    t, q = sweep(11)
    fig = arm_figure_3d(kinedyn.rrr(), q, t, frames=5)
    frag = html_fragment(fig, div_id="arm-sweep")
    assert 'id="arm-sweep"' in frag and "Plotly.newPlot" in frag
    assert re.findall(r"<script[^>]*>", frag) == ["<script>"]  # one inline script, no src=
    assert "src=" not in frag and "cdn.plot.ly" not in frag and "http" not in frag
    assert "<html" not in frag and len(frag) < 200_000  # plotly.js itself is not inside
    assert "Plotly.addFrames" in frag and "Plotly.animate" not in frag  # frames, no autoplay
    lib = plotlyjs_script()
    assert lib.startswith("<script") and "src=" not in lib[:200] and len(lib) > 1_000_000


def test_the_gzipped_plotly_js_is_the_library_itself_and_the_same_bytes_each_time():
    """The report's copy of plotly.js: gzip in base64 (2.3 MB instead of 4.8), the library exactly, the
    same page for the same plotly (no time stamp in the gzip header)."""
    import base64
    import gzip

    from plotly.offline import get_plotlyjs

    from kinedyn.viz import plotlyjs_gzip_script

    script = plotlyjs_gzip_script()
    assert script == plotlyjs_gzip_script() and len(script) < 0.5 * len(get_plotlyjs())
    packed = re.search(r'var packed = "([A-Za-z0-9+/=]+)";', script).group(1)
    assert gzip.decompress(base64.b64decode(packed)).decode("utf-8") == get_plotlyjs()
    assert "DecompressionStream(\"gzip\")" in script and "src=" not in script and "http" not in script


def test_line_figure():
    t = np.linspace(0, 1, 21)
    fig = line_figure(t, {"joint 1": np.sin(t), "joint 2": t}, title="q'", yaxis_title="q' (rad/s)")
    assert [d.name for d in fig.data] == ["joint 1", "joint 2"]
    assert [d.line.color for d in fig.data] == [style.joint_color(0), style.joint_color(1)]
    np.testing.assert_allclose(fig.data[0].y, np.sin(t))
    assert fig.layout.xaxis.title.text == "t (s)" and fig.layout.yaxis.title.text == "q' (rad/s)"
    with pytest.raises(ValueError, match=r"^series\['joint 2'\] must have shape \(N, 1\) with "
                                         r"N = len\(t\) = 21"):
        line_figure(t, {"joint 1": t, "joint 2": t[:20]})
    with pytest.raises(ValueError, match="^series must be a non-empty dict"):
        line_figure(t, [t])


# -- import weight ------------------------------------------------------------------------------
def test_import_kinedyn_does_not_load_plotting_libraries():
    code = ("import sys, kinedyn; heavy = [m for m in ('matplotlib', 'plotly', 'PIL') "
            "if m in sys.modules]; import kinedyn.viz; heavy += [m + ' (viz)' for m in "
            "('matplotlib', 'plotly') if m in sys.modules]; print(heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout + out.stderr


def test_plot_power_draws_tau_times_qd():
    from kinedyn.dynamics import torque_components
    from kinedyn.viz import plot_power

    R = kinedyn.rrr()
    t, q = sweep(41)
    qd = np.full_like(q, np.pi / 3)
    tau = torque_components(R, q, qd, np.zeros_like(q))["total"]
    fig = plot_power(t, tau * qd, title="power")
    assert_picture(png(fig), px((style.FIGSIZE_TIME[0], 3.2)))
    (ax,) = fig.axes
    for i, line in enumerate(ax.get_lines()[:3]):
        np.testing.assert_allclose(line.get_ydata(), tau[:, i] * np.pi / 3, atol=1e-12)
        assert matplotlib.colors.to_hex(line.get_color()) == style.joint_color(i).lower()
    assert "(W)" in ax.get_ylabel() and ax.get_xlabel() == "t (s)"
    with pytest.raises(ValueError, match="power"):
        plot_power(t, tau[:-1])


def test_figure_text_is_plain_unicode_not_mathtext():
    """Symbols are Unicode (q with dots, tau with subscripts): no label goes through the math parser."""
    import matplotlib.text

    t = np.linspace(0, 1, 21)
    q = np.outer(t, [1.0, -0.5, 0.25])
    parts = {k: q * (j + 1) for j, k in enumerate(("total", "inertial", "coriolis", "gravity"))}
    figs = [plot_joints(t, q, q, q, title="m"), plot_torques(t, parts, title="m"), plot_power(t, q, title="m"),
            plot_arm(kinedyn.rrr(), np.zeros(3), title="m"), plot_workspace(kinedyn.rrr())]
    for fig in figs:
        png(fig)  # draw, so legends and tick labels exist
        texts = [a.get_text() for a in fig.findobj(matplotlib.text.Text)]
        assert texts and not [s for s in texts if "$" in s], texts
    labels = [x.get_text() for x in figs[1].legends[0].get_texts()]
    assert "inertial M(q) q\u0308" in labels and "Coriolis/centrifugal C(q, q\u0307) q\u0307" in labels


def test_branch_figure_draws_each_shape_in_the_plane_of_the_target():
    from kinedyn.viz import plot_branches

    R = kinedyn.rrr()
    target = np.array([1.3, 1.3, 1.3])
    sols = kinedyn.ik(R, target)
    qs = np.array([sols.branch("front-up")[0], sols.branch("front-down")[0]])
    fig = plot_branches(R, qs, ["front-up\n(elbow up)", "front-down\n(elbow down)"], target)
    ax = fig.axes[0]
    names = [t.get_text() for t in ax.texts]
    assert names == ["front-up\n(elbow up)", "front-down\n(elbow down)"]
    # each name sits at its elbow, in the side view (distance from the waist axis, height): the closed form
    for text, q in zip(ax.texts, qs, strict=True):
        elbow = kinedyn.fk_frames(R, q)[3, :3, 3]
        np.testing.assert_allclose(text.xy, [np.hypot(elbow[0], elbow[1]), elbow[2]], atol=1e-12)
    up, down = (t.xy[1] for t in ax.texts)
    assert up > 1.3 > down  # above and below the line from the shoulder (0, 1) to the target
    assert_picture(png(fig), px((5.4, 4.6)))
    with pytest.raises(ValueError, match="names must have one name per solution"):
        plot_branches(R, qs, ["one"], target)
    with pytest.raises(ValueError, match="waist-shoulder-elbow arm"):
        plot_branches(kinedyn.puma560(), np.zeros((1, 6)), ["x"], [0.5, 0.1, 0.4])


def test_the_workspace_of_an_arm_whose_joint_1_turns_about_minus_z_is_drawn_standing():
    """Heights in the side section count upwards (against gravity): the report's arm hung from a ceiling
    (base turned half a turn, joint 1's axis down) hangs below its shoulder, with the stretched shell
    drawn about the shoulder where it is (1 m below the base); a URDF arm whose first joint frame is
    written upside down (the Gen3) stands on its base."""
    from pathlib import Path

    import matplotlib.pyplot as plt

    down = np.diag([1.0, -1.0, -1.0, 1.0])
    down[2, 3] = 7.5
    hung = kinedyn.rrr().replace(base=down)
    fig = plot_workspace(hung, samples=20_000, bins=60)
    side = fig.axes[0]
    lo, hi = side.get_ylim()
    assert -7.6 < lo < -7.0 and 5.0 < hi < 5.6, (lo, hi)  # the hand from 7 m below the base to 5 m above
    shell = [ln for ln in side.get_lines() if len(ln.get_xdata()) == 361 and ln.get_linestyle() == "-"]
    assert len(shell) == 1  # the stretched shell's half circle
    x, y = shell[0].get_data()
    np.testing.assert_allclose(np.hypot(x, np.asarray(y) + 1.0), 6.0, atol=1e-9)  # about (0, -1)
    plt.close(fig)
    gen3 = kinedyn.load_robot(Path(__file__).parent / "data" / "kinova_gen3_like.urdf", tip="tool_frame")
    fig = plot_workspace(gen3, samples=5_000, bins=40)
    lo, hi = fig.axes[0].get_ylim()
    assert hi > 1.0 and lo > -0.9, (lo, hi)
    plt.close(fig)


# -- up is up: against gravity, on a ceiling-mounted arm too -------------------------------------------
def _puma_arm(**changes):
    """The PUMA 560's arm (its first three joints, the tool at the wrist centre): a waist-shoulder-elbow
    arm with a shoulder offset, standing on the floor unless ``changes`` say otherwise."""
    p = kinedyn.puma560()
    arm = Robot(p.links[:3], convention="dh", tool=kinedyn.Frame.from_xyz_rpy([0.0, 0.0, 0.4318]),
                name="PUMA 560 arm", gravity=p.gravity)
    return arm.replace(**changes) if changes else arm


CEILING = kinedyn.Frame.from_xyz_rpy([0.0, 0.0, 2.0], [math.pi, 0.0, 0.0])


@pytest.mark.parametrize("mount", ["floor", "ceiling", "gravity up"])
def test_branch_figure_draws_heights_upwards_and_up_branches_above_the_line(mount):
    """The side view's height is the world's height (against gravity: a ceiling arm hangs from its base at
    2 m, and with gravity along +z it is -z), and an "up" label's elbow is drawn above the dashed line from
    the shoulder to the target, a "down" one below (the ceiling arm's labels are swapped against the floor
    arm's for the same q, tests/test_ik_label_rule.py; the picture must agree with them)."""
    from kinedyn.viz import plot_branches

    arm = {"floor": _puma_arm(), "ceiling": _puma_arm(base=CEILING),
           "gravity up": _puma_arm(gravity=(0.0, 0.0, 9.81))}[mount]
    up = -arm.gravity / np.linalg.norm(arm.gravity)
    q = np.array([0.3, -0.6, 0.4])
    target = kinedyn.fk(arm, q)[:3, 3]
    sols = kinedyn.ik(arm, target)
    labels = [b for b, v in zip(sols.branches, sols.valid, strict=True) if v]
    qs = sols.q[sols.valid]
    assert sorted(labels) == ["front-down", "front-up"]
    fig = plot_branches(arm, qs, labels, target)
    ax = fig.axes[0]
    F = kinedyn.fk_frames(arm, qs)
    shoulder = F[0, 1, :3, 3]   # standard DH: joint 2's axis point is frame 1's origin, joint 3's frame 2's
    line = [l for l in ax.lines if l.get_label() == "shoulder to target"][0].get_xydata()
    np.testing.assert_allclose(line[:, 1], [shoulder @ up, target @ up], rtol=0, atol=1e-12)
    base = ax.lines[2].get_xydata()[0]  # the first link's polyline starts at the base origin
    np.testing.assert_allclose(base[1], arm.T_world_base[:3, 3] @ up, atol=1e-12)
    for text, label, Fk in zip(ax.texts, labels, F, strict=True):
        assert text.get_text() == label
        elbow = Fk[2, :3, 3]
        np.testing.assert_allclose(text.xy[1], elbow @ up, rtol=0, atol=1e-12)  # its height, counted upwards
        x0, y0 = line[0]
        (x1, y1) = line[1]
        above = text.xy[1] > y0 + (y1 - y0) * (text.xy[0] - x0) / (x1 - x0)
        assert above == label.endswith("up"), (mount, label, text.xy, line)
    if mount == "ceiling":  # it hangs: the base above the shoulder, above the target
        assert base[1] > line[0, 1] > line[1, 1]
    assert_picture(png(fig), px((5.4, 4.6)))


def _screen_up(ax, P):
    """The screen height of the world points P (k, 3) in a drawn 3-D Axes (display coordinates)."""
    from mpl_toolkits.mplot3d import proj3d

    x, y, _ = proj3d.proj_transform(P[:, 0], P[:, 1], P[:, 2], ax.get_proj())
    return ax.transData.transform(np.column_stack([x, y]))[:, 1]


def _handedness(ax):
    """The sign of the determinant of the Axes' view of the world (its projection's linear part): the
    same sign for two views when neither is a mirror image of the other."""
    return np.sign(np.linalg.det(ax.get_proj()[:3, :3]))


@pytest.mark.parametrize("gravity", [(0, 0, -9.81), (0, 0, 9.81), (-9.81, 0, 0), (0, 9.81, 0)])
def test_3d_figures_draw_against_gravity_upwards_and_not_mirrored(gravity, tmp_path):
    """plot_arm, plot_arms_side_by_side and the animation's frames draw the world's up (against gravity)
    upwards on the screen: a point 1 m up from the base is above it, 1 m down below it, whatever axis
    gravity lies along, and the view is the default one turned, never its mirror image."""
    import matplotlib.pyplot as plt

    floor = _puma_arm()
    arm = floor.replace(gravity=gravity)
    up = -arm.gravity / np.linalg.norm(arm.gravity)
    q = np.array([0.3, -0.6, 0.4])
    reference = plot_arm(floor, q).axes[0]
    reference.figure.canvas.draw()
    anim = animate(arm, np.linspace(q, q + 0.3, 5), frames=2)
    save_animation(anim, tmp_path / "a.gif", dpi=30)  # its frames drawn
    anim._kinedyn_update(1)
    figs = [plot_arm(arm, q), plot_arms_side_by_side(arm, [q, q + 0.2]), anim._fig]
    for fig in figs:
        fig.canvas.draw()
        for ax in [a for a in fig.axes if a.name == "3d"]:
            o = arm.T_world_base[:3, 3]
            low, mid, high = _screen_up(ax, np.stack([o - up, o, o + up]))
            assert low < mid < high, (gravity, ax.get_title())
            assert _handedness(ax) == _handedness(reference)
    plt.close("all")
    if gravity == (0, 0, 9.81):  # the camera of the interactive figure is turned the same way
        camera = arm_figure_dict(arm, np.linspace(q, q + 0.3, 5))["layout"]["scene"]["camera"]
        eye, cam_up = (np.array([camera[k][a] for a in "xyz"]) for k in ("eye", "up"))
        np.testing.assert_allclose(cam_up, up, atol=1e-15)
        np.testing.assert_allclose(eye, [1.3, 1.85, -0.85], atol=1e-15)  # the default eye turned about x
        assert "up" not in arm_figure_dict(floor, np.linspace(q, q + 0.3, 5))["layout"]["scene"]["camera"]


# -- a prismatic quill drawn as the part ----------------------------------------------------------------------------
SCARA = os.path.join(os.path.dirname(__file__), "data", "scara_cobra_like.urdf")


def _plain_polyline(robot, q):
    """The DH polyline every arm without a quill is drawn as: base, then each row's two offsets, the tool."""
    F = kinedyn.fk_frames(robot, q)
    o, x = F[..., :3, 3], F[..., :3, 0]
    pts = [o[:, 0]]
    for i, lk in enumerate(robot.links):
        if robot.convention == "mdh":
            pts += [o[:, i] + lk.a * x[:, i], o[:, i + 1]]
        else:
            pts += [o[:, i + 1] - lk.a * x[:, i + 1], o[:, i + 1]]
    return np.stack(pts + [o[:, -1]], axis=1)


def _runs(g, k):
    return {link: g.points[k, s:e + 1] for link, s, e in g.groups}


def _assert_dots_on_their_axes(robot, q, g):
    F = kinedyn.fk_frames(robot, q)
    for i in range(robot.dof):
        f = i + 1 if robot.convention == "mdh" else i     # the frame whose z is joint i + 1's axis
        off = np.cross(g.joints[:, i] - F[:, f, :3, 3], F[:, f, :3, 2])
        np.testing.assert_allclose(off, 0.0, atol=1e-12)


def test_the_scara_quill_hangs_from_its_joint_with_the_tool_at_its_lower_end():
    """The SCARA (URDF; its DH frames all lie in z = 0, the tool 0.167 - q3 above them): joint 3 at the end of
    link 2 where the tool is at q3 = 0 (its retracted limit), links 1 and 2 raised to it on a column up joint 1's
    axis, and the quill (link 3) a shaft from 0.21 m (its travel) above the tool down to the tool, through
    joint 3 at every q3 of its travel, in matplotlib's and plotly's figures alike."""
    from kinedyn.viz._geometry import quill_joint

    robot = kinedyn.load_robot(SCARA)
    lo, hi = robot.links[2].limits
    assert (lo, hi) == (0.0, 0.21)
    q = np.array([[0.3, 0.5, q3, 0.2] for q3 in np.linspace(lo, hi, 5)] + [[-0.4, 1.2, 0.19, -2.5]])
    tool = kinedyn.fk(robot, q)[:, :3, 3]
    lower = kinedyn.fk(robot, q + [0, 0, 0.01, 0])[:, :3, 3]
    np.testing.assert_allclose(lower - tool, [[0, 0, -0.01]] * len(q), atol=1e-12)   # q3 lowers the tool
    retracted = kinedyn.fk(robot, np.where([0, 0, 1, 0], lo, q))[:, :3, 3]
    g = arm_geometry(robot, q)
    assert quill_joint(robot, kinedyn.fk_frames(robot, q)) == 3
    np.testing.assert_allclose(g.tool, tool, atol=1e-15)
    joint3 = g.joints[:, 2]
    np.testing.assert_allclose(joint3, retracted, atol=1e-12)                   # 0.167 m, above the tool
    np.testing.assert_allclose(joint3[:, 2], 0.167, atol=1e-9)
    _assert_dots_on_their_axes(robot, q, g)
    for k in range(len(q)):
        runs = _runs(g, k)
        assert sorted(runs) == [0, 1, 2, 3, 4]
        shaft = runs[3]                      # joint 3, the shaft's top, joint 4 (at the tool): one vertical line
        np.testing.assert_allclose(shaft, [joint3[k], tool[k] + [0, 0, hi - lo], tool[k]], atol=1e-12)
        assert tool[k, 2] <= joint3[k, 2] + 1e-12 <= tool[k, 2] + (hi - lo) + 2e-12   # the joint on the shaft
        np.testing.assert_allclose(runs[4], [tool[k], tool[k]], atol=1e-12)   # joint 4 at the tool, nothing below
        for link in (3, 4):                  # the tool is the quill's lowest point
            assert runs[link][:, 2].min() >= tool[k, 2] - 1e-12
        # link 1: the column up joint 1's axis from the base, then across; link 2 across to joint 3, level
        np.testing.assert_allclose(runs[1][:3], [[0, 0, 0], [0, 0, 0.167], [0, 0, 0.167]], atol=1e-9)
        np.testing.assert_allclose(runs[1][:, 2].tolist() + runs[2][:, 2].tolist(), [0] + [0.167] * 6, atol=1e-9)
        np.testing.assert_allclose(runs[2][-1], joint3[k], atol=1e-12)
        np.testing.assert_allclose(g.joints[k, :2, 2], 0.167, atol=1e-9)
    # what is drawn: the link-3 line of plot_arm and the plotly trace hold the same end points
    from kinedyn.viz.arm import LINK_WIDTH

    k = 2
    fig = plot_arm(robot, q[k], frames=False)
    (line,) = [ln for ln in fig.axes[0].lines
               if ln.get_color() == style.link_color(3) and ln.get_linewidth() == LINK_WIDTH]
    drawn = np.stack(line.get_data_3d(), axis=1)
    np.testing.assert_allclose(drawn[[0, -1]], [joint3[k], tool[k]], atol=1e-12)
    assert drawn[:, 2].max() == pytest.approx(tool[k, 2] + 0.21, abs=1e-12)
    d = arm_figure_dict(robot, q[k:k + 1], frames=1)
    (trace,) = [t for t in d["data"] if t.get("name") == "link 3"]
    np.testing.assert_allclose(np.stack([trace["x"], trace["y"], trace["z"]], 1)[[0, -1]], [joint3[k], tool[k]],
                               atol=1e-5)      # (the page's numbers rounded to 5 decimals)


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_a_quill_written_by_hand_in_either_convention(convention):
    """A SCARA written with its quill's z pointing down (q3 > 0 lowers it) and the tool 0.1 m below the wrist, in
    either DH convention: the shaft hangs from joint 3 at the end of link 2 (which already sits above the tool,
    so nothing is raised: links 1 and 2 as the table draws them), 0.45 m long (the 0.3 m travel and the 0.15 m
    from joint 3 down to the tool retracted), so it holds joint 3 over the whole travel."""
    from kinedyn.viz._geometry import quill_joint

    if convention == "mdh":
        links = [Link(alpha=0, a=0, d=0.4), Link(alpha=0, a=0.3, d=0),
                 Link(alpha=math.pi, a=0.25, d=0.05, joint="prismatic", limits=(0.0, 0.3)), Link(alpha=0, a=0, d=0.1)]
        tool = None
    else:
        links = [Link(alpha=0, a=0.3, d=0.4), Link(alpha=math.pi, a=0.25, d=0),
                 Link(alpha=0, a=0, d=0.05, joint="prismatic", limits=(0.0, 0.3)), Link(alpha=0, a=0, d=0.1)]
        tool = None
    robot = Robot(links, convention=convention, tool=tool)
    q = np.array([[0.2, -0.7, q3, 1.0] for q3 in (0.0, 0.1, 0.3)])
    tool_at = kinedyn.fk(robot, q)[:, :3, 3]
    np.testing.assert_allclose(tool_at[:, 2], 0.4 - 0.05 - q[:, 2] - 0.1, atol=1e-12)
    g = arm_geometry(robot, q)
    assert quill_joint(robot, kinedyn.fk_frames(robot, q)) == 3
    plain = _plain_polyline(robot, q)
    corner = 2 * 3 - 1 if convention == "mdh" else 2 * 2   # where link 2 reaches joint 3's axis: kept
    np.testing.assert_allclose(g.points[:, :corner + 1], plain[:, :corner + 1], atol=1e-12)
    _assert_dots_on_their_axes(robot, q, g)
    for k in range(len(q)):
        runs = _runs(g, k)
        joint3 = g.joints[k, 2]
        np.testing.assert_allclose(joint3, plain[k, corner], atol=1e-12)        # on link 2's end, z = 0.4
        # joint 4's dot: MDH frame 4's origin, at the tool; standard DH frame 3's, d4 = 0.1 m above it
        joint4 = tool_at[k] + ([0, 0, 0.0] if convention == "mdh" else [0, 0, 0.1])
        np.testing.assert_allclose(g.joints[k, 3], joint4, atol=1e-12)
        np.testing.assert_allclose(runs[3], [joint3, tool_at[k] + [0, 0, 0.45], joint4], atol=1e-12)
        np.testing.assert_allclose(runs[4], [joint4, tool_at[k]], atol=1e-12)
        assert runs[4][:, 2].min() >= tool_at[k, 2] - 1e-12 and tool_at[k, 2] < joint3[2]


def test_no_other_arm_is_drawn_otherwise(rng):
    """Arms without a quill keep the plain DH polyline, point for point: revolute arms, a gantry whose ram carries a
    tilted wrist, a last prismatic joint with the tool off its axis, random arms."""
    from kinedyn.viz._geometry import quill_joint

    data = os.path.join(os.path.dirname(__file__), "data")
    arms = [kinedyn.rrr(), kinedyn.puma560(), kinedyn.ur5e(), kinedyn.load_robot("kr6_r900"), kinedyn.panda(),
            kinedyn.load_robot(os.path.join(os.path.dirname(kinedyn.__file__), "data", "desktop4_deg.toml")),
            kinedyn.load_robot(os.path.join(data, "gantry_xyz.urdf")),
            kinedyn.load_robot(os.path.join(data, "ur5e.urdf")),
            Robot([Link(alpha=0, a=0, d=0.4), Link(alpha=0, a=0.3, d=0, joint="prismatic")],
                  tool=kinedyn.Frame.from_xyz_rpy([0.1, 0, 0], [0, 0, 0]))]
    arms += [random_robot(rng, 4, convention=c, prismatic=True, inertia=False, base=True) for c in ("mdh", "dh")]
    for robot in arms:
        q = rng.uniform(-0.5, 0.5, (4, robot.dof))
        assert quill_joint(robot, kinedyn.fk_frames(robot, q)) is None, robot.name
        g = arm_geometry(robot, q)
        np.testing.assert_array_equal(g.points, _plain_polyline(robot, q))
