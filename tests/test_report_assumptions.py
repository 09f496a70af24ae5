"""The report states what its numbers rest on, splits the torques into parts that add up (friction and
rotor inertia included), and says only what is true of its own study (the original report's remarks
only in that report's study; closed form or numeric IK as it was solved)."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pinocchio as pin  # the oracle: a missing one fails, it does not skip
import pytest
from report_checks import cited_references
from test_pinocchio import pin_from_dh

import kinedyn as kd
import kinedyn.io
from kinedyn import Inertial, Link, Robot
from kinedyn.dynamics import rnea, torque_components
from kinedyn.io.study import default_study, load_study
from kinedyn.report.build import build_report
from kinedyn.report.document import heading_anchor

FRICTION = dict(viscous=(0.2, 0.3, 0.1), coulomb=(0.1, 0.25, 0.05), coulomb_negative=(0.1, 0.2, 0.05),
                motor_inertia=(2e-5, 2e-5, 1e-5), gear_ratio=(100.0, 120.0, 80.0))


def geared_rrr() -> Robot:
    """The report's arm with friction (direction-dependent Coulomb on joint 2), geared rotors and a payload."""
    arm = kd.rrr()
    links = [lk.replace(**{k: v[i] for k, v in FRICTION.items()}) for i, lk in enumerate(arm.links)]
    return arm.replace(links=tuple(links), name="geared RRR").with_payload(0.5, (0.0, 0.0, 0.05))


def drives(robot, qd, qdd):
    """The drive terms written out: reflected rotor inertia J_m G^2 qdd, viscous qd, Coulomb by direction."""
    J = np.array([lk.motor_inertia * lk.gear_ratio**2 for lk in robot.links])
    b = np.array([lk.viscous for lk in robot.links])
    cp = np.array([lk.coulomb for lk in robot.links])
    cn = np.array([lk.coulomb if lk.coulomb_negative is None else lk.coulomb_negative for lk in robot.links])
    return J * qdd, b * qd + np.where(qd > 0, cp, 0.0) - np.where(qd < 0, cn, 0.0)


def bare(robot) -> Robot:
    """The same arm without its drives (no rotors, no friction)."""
    return robot.replace(links=tuple(lk.replace(viscous=0.0, coulomb=0.0, coulomb_negative=None, motor_inertia=0.0,
                                                gear_ratio=1.0) for lk in robot.links))


def test_the_torque_parts_add_up_with_friction_and_rotor_inertia():
    robot = geared_rrr()
    # a motion whose joints reverse (Coulomb changes sign) and stop (at rest it is 0)
    t = np.linspace(0.0, 2.0, 201)
    q = np.stack([0.8 * np.sin(2.1 * t), -1.2 + 0.9 * np.sin(3.0 * t), 1.5 * np.cos(1.7 * t)], axis=1)
    qd = np.stack([1.68 * np.cos(2.1 * t), 2.7 * np.cos(3.0 * t), -2.55 * np.sin(1.7 * t)], axis=1)
    qdd = np.stack([-3.528 * np.sin(2.1 * t), -8.1 * np.sin(3.0 * t), -4.335 * np.cos(1.7 * t)], axis=1)
    qd[0, 2] = 0.0  # exactly at rest
    parts = torque_components(robot, q, qd, qdd)
    assert set(parts) == {"inertial", "coriolis", "gravity", "friction", "rotor", "total"}
    total = sum(parts[k] for k in ("inertial", "coriolis", "gravity", "friction", "rotor"))
    np.testing.assert_allclose(total, parts["total"], rtol=0, atol=1e-12)
    # the total is the RNEA of the arm without its drives plus the drive terms written out here
    rotor, friction = drives(robot, qd, qdd)
    np.testing.assert_array_equal(parts["rotor"], rotor)
    np.testing.assert_array_equal(parts["friction"], friction)
    assert np.any(qd[:, 1] > 0) and np.any(qd[:, 1] < 0)  # both of joint 2's Coulomb values are used
    np.testing.assert_allclose(parts["total"], rnea(bare(robot), q, qd, qdd) + rotor + friction, rtol=0, atol=1e-12)
    np.testing.assert_allclose(parts["total"], rnea(robot, q, qd, qdd), rtol=0, atol=1e-12)
    # Pinocchio: the links' parts one by one (no armature), then the whole with the rotors as armature
    plain, geared = pin_from_dh(bare(robot)), pin_from_dh(robot)
    pd, gd = plain.createData(), geared.createData()
    still = pin.Model(plain)
    still.gravity.linear = np.zeros(3)
    sd = still.createData()
    zero = np.zeros(3)
    for k in range(0, len(t), 10):
        np.testing.assert_allclose(parts["gravity"][k], pin.computeGeneralizedGravity(plain, pd, q[k]), atol=1e-12)
        np.testing.assert_allclose(parts["inertial"][k], pin.rnea(still, sd, q[k], zero, qdd[k]), atol=1e-12)
        np.testing.assert_allclose(parts["coriolis"][k], pin.rnea(still, sd, q[k], qd[k], zero), atol=1e-12)
        np.testing.assert_allclose(parts["total"][k], pin.rnea(geared, gd, q[k], qd[k], qdd[k]) + friction[k],
                                   atol=1e-12)
    assert np.max(np.abs(parts["rotor"])) > 0.5 and np.max(np.abs(parts["friction"])) > 0.5  # both matter here


def _geared_study(tmp_path, sections=("arm", "fk", "ik", "trajectory", "dynamics", "references")):
    (tmp_path / "arm.toml").write_text(kd.io.robot_to_toml(geared_rrr()))
    (tmp_path / "s.toml").write_text(f'''
title = "geared arm"
robot = "arm.toml"
dt = 0.02
[ik]
points = [[1.3, 1.3, 1.3]]
[[motion]]
name = "move"
from = [1.3, 1.3, 1.3]
to = [2.0, 2.5, 2.5]
duration = 1.0
[sections]
include = {json.dumps(list(sections))}
[output]
formats = ["html", "md", "png", "json"]
''')
    return load_study(tmp_path / "s.toml")


def _md_table_after(md, marker):
    """The rows of the first Markdown table after ``marker``, as lists of cells."""
    rest = md[md.index(marker):].splitlines()
    start = next(i for i, line in enumerate(rest) if line.startswith("| "))
    rows = []
    for line in rest[start:]:
        if not line.startswith("|"):
            break
        rows.append([c.strip() for c in line.strip("|").split(" | ")])
    return rows[0], rows[2:]


@pytest.fixture(scope="module")
def geared_report(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("geared")
    study = _geared_study(tmp)
    return build_report(study, tmp / "out", animation=False, parallel=False)


def test_a_study_with_friction_and_rotors_splits_its_torques_in_every_part(geared_report):
    out = geared_report
    md = (out / "report.md").read_text()
    m = json.loads((out / "data" / "results.json").read_text())["motions"][0]
    at = {k: np.array(v) for k, v in m["parts_at_peak"].items()}
    tau = {k: np.array(v) for k, v in m["torque"].items()}
    # the parts at each joint's peak add up to the peak, which is the peak of the total
    np.testing.assert_allclose(sum(at[k] for k in ("inertial", "coriolis", "gravity", "friction", "rotor")),
                               at["total"], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(np.abs(at["total"]), np.array(m["peak_tau"]))
    np.testing.assert_array_equal(np.abs(tau["total"]).max(axis=0), np.array(m["peak_tau"]))
    head, rows = _md_table_after(md, "**Motion 1: move**\n\n*Each joint's torque")
    assert head[2:8] == ["$M\\ddot{q}$", "$C\\dot{q}$", "$g$", "$\\tau_f$", "$J_r\\ddot{q}$", "$= \\tau$"]
    for i, row in enumerate(rows):
        shown = [float(x) for x in row[2:8]]
        want = [at[k][i] for k in ("inertial", "coriolis", "gravity", "friction", "rotor", "total")]
        np.testing.assert_allclose(shown, want, atol=5e-5)
        assert abs(sum(shown[:5]) - shown[5]) <= 5 * 5e-5  # adds up as printed, to its rounding
    assert "\\tau = M(q)\\,\\ddot{q} + C(q, \\dot{q})\\,\\dot{q} + g(q) + \\tau_f(\\dot{q}) + J_r\\,\\ddot{q}" in md
    assert "friction and rotor parts" in md  # the figure's caption names every part it draws


def test_the_torque_figure_draws_a_line_per_part_present():
    from kinedyn.viz import plot_torques

    robot = geared_rrr()
    t = np.linspace(0, 1, 21)
    q = np.outer(t, [0.5, -0.4, 0.8])
    parts = torque_components(robot, q, np.ones_like(q), np.ones_like(q))
    legend = [x.get_text() for x in plot_torques(t, parts).legends[0].get_texts()]
    assert any("friction" in x for x in legend) and any("rotor" in x for x in legend)
    plain = torque_components(kd.rrr(), q, np.ones_like(q), np.ones_like(q))
    legend = [x.get_text() for x in plot_torques(t, plain).legends[0].get_texts()]
    assert not any("friction" in x or "rotor" in x for x in legend) and len(legend) == 4


def test_the_assumptions_box_states_the_model_and_links_where_it_enters(geared_report):
    out = geared_report
    md = (out / "report.md").read_text()
    box = md[md.index("## Assumptions"):md.index("## Contents")]
    assert md.index("## Assumptions") < md.index("## Contents") < md.index("## The arm")
    _, rows = _md_table_after(box, "## Assumptions")
    line = {r[0]: r for r in rows}
    assert list(line) == ["Gravity", "Inertia model", "Tool", "Payload", "Gear ratios", "Rotor inertia", "Friction"]
    assert line["Gravity"][1].startswith("(0, 0, -9.81) $\\mathrm{m/s^2}$")
    assert "isotropic" in line["Inertia model"][1] and "Masses 0.05, 0.05, 0.05 kg" in line["Inertia model"][1]
    assert "tool point at (3, 0, 0) m" in line["Tool"][1]
    assert line["Payload"][1] == "0.5 kg at (0, 0, 0.05) m in the tool frame, a point mass."
    assert line["Gear ratios"][1] == "(100, 120, 80)."
    # J_m G^2 = 2e-5 * 100^2, 2e-5 * 120^2, 1e-5 * 80^2
    assert "$J_m G^2$ = (0.2, 0.288, 0.064)" in line["Rotor inertia"][1]
    assert "viscous (0.2, 0.3, 0.1)" in line["Friction"][1]
    assert "Coulomb (0.1, 0.25, 0.05) N m moving forward, (0.1, 0.2, 0.05) N m backward" in line["Friction"][1]
    # every link goes to a heading of this document; sections the study leaves out are not linked
    anchors = {a for a in re.findall(r"\]\(#([a-z0-9-]+)\)", box)}
    headings = {heading_anchor(h) for h in re.findall(r"^## (.+)$", md, re.M)}
    assert anchors and anchors <= headings and "equations-of-motion" not in anchors
    assert "[Dynamics: joint torques](#dynamics-joint-torques) (the friction part)" in line["Friction"][2]
    html = (out / "report.html").read_text()
    aside = html[html.index('<aside class="box" id="assumptions">'):html.index("</aside>")]
    ids = set(re.findall(r'<section id="([a-z]+)"', html))
    links = set(re.findall(r'<a href="#([a-z]+)">', aside))
    assert links and links <= ids and {"dynamics", "arm", "fk", "ik"} <= links
    assert html.index("</aside>") < html.index('<section id="arm">')


def test_the_assumptions_come_from_the_model():
    from kinedyn.report.compute import assumptions

    a = assumptions(kd.rrr())
    assert a.torque_parts == ("inertial", "coriolis", "gravity") and not a.friction and not a.rotor
    assert a.inertia_model == ("isotropic",) * 3 and a.payload_mass is None
    arm = kd.rrr(inertia="rod")
    links = list(arm.links)
    links[0] = links[0].replace(inertial=Inertial(1.0, (0, 0, 0), np.zeros((3, 3))))
    links[1] = links[1].replace(inertial=Inertial(0.0, (0, 0, 0), np.zeros((3, 3))))
    a = assumptions(arm.replace(links=tuple(links)))
    assert a.inertia_model == ("point mass", "massless", "rod")
    # the PUMA 560's link 1 (Armstrong et al.): no mass, but 0.35 kg m^2 about its axis: not "massless"
    a = assumptions(kd.puma560())
    assert a.inertia_model[0] == "inertia only" and a.link_mass[0] == 0
    from kinedyn.report.assumptions import _inertia
    from kinedyn.report.document import plain_text

    text = plain_text(_inertia(a))
    assert "link 1: no mass, but the inertia tensor given in the robot file" in text and "massless" not in text
    a = assumptions(geared_rrr())
    assert a.torque_parts == ("inertial", "coriolis", "gravity", "friction", "rotor")
    np.testing.assert_array_equal(a.reflected_inertia, [2e-5 * 100**2, 2e-5 * 120**2, 1e-5 * 80**2])
    np.testing.assert_array_equal(a.coulomb_negative, [0.1, 0.2, 0.05])


#: Sentences about the original report: each may appear only in that report's own study.
REPORT_SENTENCES = ("original report", "as in the original report", "the original report's figures",
                    "Where the original report differs", "Cramer", "the report's arm", "[1] \u201cForward and Inverse")


def test_a_four_axis_study_says_nothing_of_the_original_report_and_how_its_ik_was_solved(tmp_path):
    """Its IK points are positions alone: solved in closed form at the default tool pitch (the caption says
    so), not by the 3-joint arm's closed form of the original report."""
    def rod(m, com):
        return Inertial.from_spec(m, com, "rod")

    arm = Robot([Link(d=0.25, inertial=rod(0.8, (0, 0, -0.125))),
                 Link(alpha=math.pi / 2, inertial=rod(0.6, (0.15, 0, 0)), viscous=0.05, coulomb=0.1),
                 Link(a=0.30, inertial=rod(0.4, (0.125, 0, 0))), Link(a=0.25, inertial=rod(0.2, (0.05, 0, 0)))],
                tool=kd.Frame.from_dh(0.0, 0.10, 0.0, 0.0), name="desktop 4-axis").with_payload(0.5)
    (tmp_path / "arm.toml").write_text(kd.io.robot_to_toml(arm))
    (tmp_path / "s.toml").write_text('''
title = "desktop arm"
robot = "arm.toml"
dt = 0.05
[fk]
sweep_to = [0.5, 0.5, 0.5, 0.5]
[ik]
points = [[0.35, 0.1, 0.3]]
[[motion]]
name = "swing"
from_q = [0.0, 0.5, -1.0, -0.5]
to_q = [0.8, 0.3, -0.6, -0.7]
duration = 1.5
[sections]
include = ["arm", "fk", "ik", "trajectory", "dynamics", "equations", "errata", "references"]
[output]
formats = ["md", "html", "png", "json"]
''')
    study = load_study(tmp_path / "s.toml")
    assert not study.is_report_study
    out = build_report(study, tmp_path / "out", animation=False, parallel=False)
    md, html = (out / "report.md").read_text(), (out / "report.html").read_text()
    for text in (md, html):
        for s in REPORT_SENTENCES:
            assert s not in text, s
        assert "closed form for this arm" not in text and "solved numerically" not in text
    data = json.loads((out / "data" / "results.json").read_text())
    assert data["errata"] is None and [t["method"] for t in data["ik"]] == ["analytic"]
    assert "Every target was solved in closed form, the one kinedyn finds for this arm's geometry." in md
    assert ("solved in closed form (a position alone: solved at the default tool pitch, -90 deg (pointing straight "
            "down)") in md
    assert "## Where the original" not in md and '<section id="errata">' not in html  # left out, not empty
    refs = cited_references(md)  # exactly the works cited, in the order of first citation
    assert refs[0].startswith("J. J. Craig") and refs[1].startswith("R. Featherstone")
    assert "(Craig [1])" in md and "(Featherstone [2])" in md
    # its friction is in the box and in the torque table; it has no rotors, so no rotor column
    head, _ = _md_table_after(md, "**Motion 1: swing**\n\n*Each joint's torque")
    assert "$\\tau_f$" in head and "$J_r\\ddot{q}$" not in head
    assert "| Rotor inertia | none: no rotor part in the torques. |" in md


def test_a_closed_form_study_says_it_was_closed_form(tmp_path):
    """The report's arm with other lengths: closed form (the IK tables' method), and nothing of the
    original report."""
    from dataclasses import replace

    study = replace(default_study(), robot=kd.rrr(1.0, 3.0, 2.5), sections=("ik", "trajectory", "references"),
                    circle=None, formats=("md", "json", "png"))
    assert not study.is_report_study
    out = build_report(study, tmp_path / "out", animation=False, parallel=False)
    md = (out / "report.md").read_text()
    assert "The closed form for this arm" in md and md.count("solved in closed form") == 2
    assert "numeric" not in md.split("## References")[0]
    for s in REPORT_SENTENCES:
        assert s not in md, s


def test_a_ur5e_study_by_its_name_alone_says_nothing_of_the_original_report(tmp_path):
    """A study that names only its robot: the default points chosen for the arm (tool poses, solved in
    closed form), the box from the UR5e's own model, and nothing of the original report."""
    (tmp_path / "s.toml").write_text('robot = "ur5e"\n[output]\nformats = ["md", "json", "png"]\n')
    out = build_report(load_study(tmp_path / "s.toml"), tmp_path / "out", animation=False, parallel=False)
    md = (out / "report.md").read_text()
    for s in REPORT_SENTENCES:
        assert s not in md, s
    assert "original report" not in md and "numerically" not in md
    assert md.count("Target pose: the tool at") == 2 and md.count(", solved in closed form*") == 2
    _, rows = _md_table_after(md, "## Assumptions")
    line = {r[0]: r[1] for r in rows}
    masses = ", ".join(f"{lk.inertial.mass:.4g}" for lk in kd.ur5e().links)
    assert line["Inertia model"] == f"every link: the inertia tensor given in the robot file. Masses {masses} kg."
    assert line["Tool"] == "none: the tool point is the last link frame's origin."
    assert line["Gear ratios"].startswith("not given (1 on every joint)")


def test_the_equations_of_a_study_with_friction_and_rotors_show_them(tmp_path):
    """The Lagrangian section writes tau with its friction term F and each F_i, says M holds the rotors,
    and its closed forms (friction and rotors included) give the RNEA's torques."""
    from kinedyn.report.compute import compute_study
    from kinedyn.report.document import Document, Equation, render_markdown
    from kinedyn.report.sections import Inputs, build_section

    study = _geared_study(tmp_path, sections=("equations",))
    (tmp_path / "figures").mkdir()
    sec = build_section("equations", Inputs(study, compute_study(study), tmp_path, False))
    md = render_markdown(Document("t", sections=[sec]))
    assert "$\\tau = M(q)\\,\\ddot{q} + V(q, \\dot{q}) + G(q) + F(\\dot{q})$" in md
    assert "reflected inertia $Ir_i = J_m G^2$ on its diagonal" in md
    heads = [b.latex.removeprefix("\\begin{aligned}\n").split(" = ")[0]  # a long one is broken into lines
             for b in sec.blocks if isinstance(b, Equation)]
    assert heads[-3:] == ["F_{1}", "F_{2}", "F_{3}"]
    err = float(re.search(r"\| move \| 51 \| (\S+) \|", md).group(1))
    assert err < 1e-12
