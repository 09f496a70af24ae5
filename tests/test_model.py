"""The robot model: validation on construction, warnings, frozen-ness, display and equality."""

from __future__ import annotations

import dataclasses
import math
import warnings
from html.parser import HTMLParser

import numpy as np
import pytest
from robots import random_inertia, random_robot

import kinedyn as kd
from kinedyn import Frame, Inertial, Link, ModelError, Robot


# -- validation ------------------------------------------------------------------------------------
def test_negative_mass_is_an_error_naming_the_link():
    with pytest.raises(ModelError, match=r"^link 2: mass must be >= 0, got -1$"):
        Inertial(-1.0, [0, 0, 0], np.zeros((3, 3)), where="link 2")
    with pytest.raises(ModelError, match=r"^link 3: mass must be >= 0, got -0.5$"):
        Inertial.from_spec(-0.5, [0.1, 0, 0], "rod", where="link 3")
    with pytest.raises(ModelError, match=r"^payload: mass must be >= 0"):
        kd.rrr().with_payload(-2.0)
    with pytest.raises(ValueError, match="masses"):
        kd.rrr(masses=(0.05, 0.05))
    # zero mass is allowed (PUMA 560 link 1 has none)
    assert Inertial(0.0, [0, 0, 0], np.zeros((3, 3))).mass == 0.0


@pytest.mark.parametrize("tensor, message", [
    ([[1, 0.1, 0], [0, 1, 0], [0, 0, 1]], "inertia must be symmetric"),
    ([[1, 0, 0], [0, 1, 0], [0, 0, -0.1]], "inertia must be positive semi-definite"),
    ([[1, 2, 0], [2, 1, 0], [0, 0, 1]], "inertia must be positive semi-definite"),  # eigenvalue -1
    ([[1, 0], [0, 1]], r"inertia must have shape \(3, 3\), got \(2, 2\)"),
    ([[1, 0, 0], [0, np.nan, 0], [0, 0, 1]], "inertia must be finite"),
])
def test_inertia_tensor_validation(tensor, message):
    with pytest.raises(ModelError, match=rf"^link 1: {message}"):
        Inertial(1.0, [0, 0, 0], tensor, where="link 1")


def test_unordered_or_malformed_limits():
    with pytest.raises(ModelError, match=r"limits must be ordered lower <= upper, got \[2, -2\]"):
        Link(limits=(2.0, -2.0), name="link 1")
    with pytest.raises(ModelError, match=r"limits must be \[lower, upper\]"):
        Link(limits=(1.0, 2.0, 3.0))
    with pytest.raises(ModelError, match=r"limits\[1\] must be finite"):
        Link(limits=(0.0, math.inf))
    assert Link(limits=(1.0, 1.0)).limits == (1.0, 1.0)  # equal bounds: a locked joint
    with pytest.raises(ModelError):
        kd.rrr(limits=[(0, 1), (1, 0), (0, 1)])


@pytest.mark.parametrize("field", ["alpha", "a", "d", "offset", "theta", "viscous", "gear_ratio"])
def test_nan_and_inf_in_a_link_are_errors(field):
    for bad in (math.nan, math.inf, -math.inf):
        with pytest.raises(ModelError, match=rf"^link 4: {field} must be finite"):
            Link(**{field: bad}, name="link 4")
    with pytest.raises(ModelError, match=rf"^link 4: {field} must be a number, got 'x'"):
        Link(**{field: "x"}, name="link 4")


def test_nan_elsewhere_is_an_error():
    with pytest.raises(ModelError, match="com must be finite"):
        Inertial(1.0, [0, np.nan, 0], np.eye(3))
    with pytest.raises(ModelError, match="gravity must be finite"):
        Robot([Link()], gravity=(0, 0, np.nan))
    with pytest.raises(ModelError, match=r"gravity must have shape \(3,\)"):
        Robot([Link()], gravity=(0, -9.81))
    with pytest.raises(ModelError, match="tool"):
        Robot([Link()], tool=np.full((4, 4), np.nan))
    with pytest.raises(ModelError, match="tool: xyz must be finite"):
        Frame.from_xyz_rpy([0, np.inf, 0])
    with pytest.raises(ModelError, match="tool: d must be finite"):
        Frame.from_dh(0, 0, 0, np.nan)


def test_other_link_and_robot_checks():
    with pytest.raises(ModelError, match="joint must be 'revolute' or 'prismatic', got 'spherical'"):
        Link(joint="spherical")
    assert Link(joint="R").joint == "revolute" and Link(joint="p").joint == "prismatic"
    with pytest.raises(ModelError, match="viscous must be >= 0, got -1"):
        Link(viscous=-1)
    with pytest.raises(ModelError, match="coulomb must be >= 0"):
        Link(coulomb=-0.1)
    with pytest.raises(ModelError, match="motor_inertia must be >= 0"):
        Link(motor_inertia=-1e-4)
    with pytest.raises(ModelError, match="gear_ratio must be non-zero"):
        Link(gear_ratio=0)
    assert Link(gear_ratio=-62.6).gear_ratio == -62.6  # sign says the motor turns the other way
    with pytest.raises(ModelError, match="at least one link"):
        Robot([])
    with pytest.raises(ModelError, match="link 2: expected a Link, got dict"):
        Robot([Link(), {"a": 1}])
    with pytest.raises(ModelError, match="convention must be 'mdh' or 'dh', got 'craig'"):
        Robot([Link()], convention="craig")
    with pytest.raises(ModelError, match="rigid transform"):
        Robot([Link()], tool=np.diag([2.0, 1, 1, 1]))
    with pytest.raises(ModelError, match="inertial must be an Inertial"):
        Link(inertial=5)
    with pytest.raises(ModelError, match="cylinder radius must be >= 0"):
        Inertial.from_spec(1.0, [0.5, 0, 0], {"cylinder": -0.1})
    with pytest.raises(ModelError, match="inertia must be 'isotropic', 'rod'"):
        Inertial.from_spec(1.0, [0.5, 0, 0], "rods")


# -- the triangle inequality: a warning, not an error ------------------------------------------------
def test_triangle_inequality_breach_warns_but_is_kept():
    # PUMA 560 link 1 in Armstrong, Khatib and Burdick's table: diag(0, 0.35, 0) about the com.
    with pytest.warns(UserWarning, match=r"link 1: inertia principal moments \[0.0, 0.0, 0.35\] break the "
                                         r"triangle inequality"):
        ine = Inertial(0.0, [0, 0, 0], np.diag([0.0, 0.35, 0.0]), where="link 1")
    assert np.array_equal(ine.inertia, np.diag([0.0, 0.35, 0.0]))


def test_physical_inertias_do_not_warn(rng):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for _ in range(20):  # random boxes, randomly rotated
            Inertial(2.0, [0, 0, 0], random_inertia(rng, 2.0))
        # a slender rod sits exactly on the boundary Ixx + Iyy = Izz: no warning
        for spec in ("rod", "isotropic", {"cylinder": 0.05}):
            Inertial.from_spec(1.0, [0.3, -0.2, 0.4], spec)
        kd.puma560()  # its published breaches are silenced by the preset
        kd.rrr(inertia="rod")


def test_inertia_shorthands_follow_the_bar_formulas():
    m, L, r = 0.05, 3.0, 0.02
    across = m * L**2 / 12
    # link along x (com = (L/2, 0, 0)): the bar axis is x
    assert np.allclose(Inertial.from_spec(m, [L / 2, 0, 0], "rod").inertia, np.diag([0, across, across]))
    assert np.allclose(Inertial.from_spec(m, [L / 2, 0, 0], "isotropic").inertia, across * np.eye(3))
    cyl = Inertial.from_spec(m, [L / 2, 0, 0], {"cylinder": r})
    assert np.allclose(cyl.inertia, np.diag([m * r**2 / 2, m * (3 * r**2 + L**2) / 12,
                                             m * (3 * r**2 + L**2) / 12]))
    # the report's pedestal: com = (0, 0, -L1/2), the bar is along z
    assert np.allclose(Inertial.from_spec(m, [0, 0, -0.5], "rod").inertia,
                       np.diag([m / 12, m / 12, 0]), atol=1e-18)
    # a bar along a skew direction: zero moment about its own axis, m L^2/12 across
    u = np.array([1.0, 2.0, -2.0]) / 3.0
    I = Inertial.from_spec(m, 0.5 * L * u, "rod").inertia
    assert np.isclose(u @ I @ u, 0.0, atol=1e-15)
    w = np.cross(u, [0, 0, 1.0])
    w /= np.linalg.norm(w)
    assert np.isclose(w @ I @ w, across)


# -- geometry that looks odd but is legal -------------------------------------------------------------
def test_negative_dh_lengths_are_accepted():
    link = Link(a=-0.4318, d=-0.15005, alpha=-math.pi / 2)
    assert (link.a, link.d) == (-0.4318, -0.15005)
    robot = Robot([link, Link(a=-0.3)], convention="dh")
    # standard DH: joint 1 at q = 0 puts frame 1 at (a, 0, d) = (-0.4318, 0, -0.15005)
    frames = kd.fk_frames(robot, [0.0, 0.0])
    assert np.allclose(frames[1, :3, 3], [-0.4318, 0, -0.15005])


# -- frozen -----------------------------------------------------------------------------------------
def test_robot_links_and_inertials_are_frozen():
    robot = kd.rrr()
    with pytest.raises(dataclasses.FrozenInstanceError):
        robot.name = "other"
    with pytest.raises(dataclasses.FrozenInstanceError):
        robot.links[0].a = 2.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        robot.links[0].inertial.mass = 1.0
    with pytest.raises(TypeError):
        robot.links[0] = Link()  # a tuple
    for arr in (robot.alpha, robot.a, robot.d, robot.offset, robot.theta, robot.revolute, robot.gravity,
                robot.T_tool, robot.T_world_base, robot.joint_limits, robot.links[1].inertial.inertia,
                robot.links[1].inertial.com):
        with pytest.raises(ValueError, match="read-only"):
            arr[0] = 1


def test_changes_make_new_robots():
    robot = kd.rrr()
    heavy = robot.with_payload(1.0, [0, 0, 0.1])
    assert robot.payload is None and heavy.payload.mass == 1.0 and heavy is not robot
    renamed = robot.replace(name="x")
    assert robot.name == "RRR arm of the report (waist, shoulder, elbow)" and renamed.name == "x"
    longer = robot.links[2].replace(a=4.0)
    assert robot.links[2].a == 3.0 and longer.a == 4.0
    # the input arrays are copied: changing them afterwards does not change the robot
    g = np.array([0.0, 0.0, -9.81])
    r = Robot([Link()], gravity=g)
    g[2] = 0.0
    assert r.gravity[2] == -9.81


# -- display ------------------------------------------------------------------------------------------
def test_str_is_the_reports_table():
    text = str(kd.rrr())
    lines = text.splitlines()
    assert lines[0] == "RRR arm of the report (waist, shoulder, elbow): 3 joints, modified DH (Craig)"
    cells = [line.split() for line in lines[1:]]
    assert cells[0][:5] == ["i", "alpha_{i-1}", "a_{i-1}", "d_i", "theta_i"]
    # Table 1: (0, 0, L1, q1), (pi/2, 0, 0, q2 + pi/2), (0, L2, 0, q3), tool (0, L3, 0, 0)
    assert cells[2][:5] == ["1", "0", "0", "1", "q1"]
    assert cells[3][:7] == ["2", "pi/2", "0", "0", "q2", "+", "pi/2"]
    assert cells[4][:5] == ["3", "0", "3", "0", "q3"]
    assert cells[5][:6] == ["tool", "0", "3", "0", "0", "fixed"]
    assert cells[2][-2:] == ["0.05", "isotropic"]
    assert "gravity: (0, 0, -9.81) m/s^2" in text


def test_str_of_other_robots():
    text = str(kd.puma560())
    assert "standard DH" in text and "theta_i" in text.splitlines()[1].split()[1]
    r = Robot([Link(d=-0.2, joint="prismatic", limits=(0, 1), name="slide"),
               Link(offset=-math.pi / 2, inertial=Inertial.from_spec(1.0, [0.2, 0, 0], {"cylinder": 0.03}))],
              tool=Frame.from_xyz_rpy([0, 0, 0.1]), base=Frame.from_xyz_rpy([1, 0, 0], [0, 0, 1]))
    text = str(r)
    assert "q1 - 0.2" in text and "q2 - pi/2" in text and "[0, 1]" in text
    assert "cylinder r=0.03" in text
    assert "tool: xyz = (0, 0, 0.1) m, rpy = (0, 0, 0) rad" in text
    assert "base: xyz = (1, 0, 0) m, rpy = (0, 0, 1) rad" in text
    # a tool row in the other convention is not silently dropped
    other = kd.rrr().replace(tool=Frame.from_dh(0.0, 3.0, 0.0, 0.0, convention="dh"))
    assert "tool: xyz = (3, 0, 0)" in str(other)
    assert "payload: 2 kg" in str(kd.rrr().with_payload(2.0))


class _Cells(HTMLParser):
    """Collects the text of every table cell, row by row."""

    def __init__(self):
        super().__init__()
        self.rows, self.in_cell = [], False

    def handle_starttag(self, tag, attrs):
        if tag == "tr":
            self.rows.append([])
        elif tag in ("td", "th"):
            self.rows[-1].append("")
            self.in_cell = True

    def handle_endtag(self, tag):
        if tag in ("td", "th"):
            self.in_cell = False

    def handle_data(self, data):
        if self.in_cell:
            self.rows[-1][-1] += data


def test_repr_html_is_a_table_with_every_cell():
    robot = kd.rrr(name="<arm & co>")
    html = robot._repr_html_()
    parser = _Cells()
    parser.feed(html)
    head, *rows = parser.rows
    assert head[:5] == ["i", "alpha_{i-1}", "a_{i-1}", "d_i", "theta_i"]
    assert len(rows) == 4 and all(len(r) == len(head) for r in rows)
    assert rows[1][:5] == ["2", "pi/2", "0", "0", "q2 + pi/2"]
    assert "&lt;arm &amp; co&gt;" in html and "<arm" not in html
    for robot in (kd.puma560(), random_robot(np.random.default_rng(1), 5, "dh", prismatic=True)):
        parser = _Cells()
        parser.feed(robot._repr_html_())
        head, *rows = parser.rows
        assert len(rows) >= robot.dof and all(len(r) == len(head) for r in rows)


# -- equality ----------------------------------------------------------------------------------------
def test_equality_and_hash():
    a, b = kd.rrr(), kd.rrr()
    assert a == b and hash(a) == hash(b) and a is not b
    assert len({a, b}) == 1
    different = [
        kd.rrr(L1=1.5), kd.rrr(masses=(0.05, 0.05, 0.06)), kd.rrr(inertia="rod"), kd.rrr(masses=None),
        kd.rrr(limits=[(-3, 3)] * 3), a.replace(name="other"), a.replace(gravity=(0, 0, -9.8)),
        a.replace(tool=Frame.from_xyz_rpy([3.0, 0, 0])),  # same matrix, other form: kept apart
        a.replace(base=Frame.from_xyz_rpy([0, 0, 0.1])), a.with_payload(0.1),
        a.replace(convention="dh"), a.replace(links=a.links[:2]),
        a.replace(links=(a.links[0].replace(name="waist"),) + a.links[1:]),
        a.replace(links=(a.links[0].replace(viscous=0.1),) + a.links[1:]),
    ]
    for other in different:
        assert a != other
    assert a != "RRR arm of the report (waist, shoulder, elbow)" and Link() != 0
    assert Link(a=1.0) == Link(a=1.0) and Link(a=1.0) != Link(a=1.0, joint="prismatic")
    assert Inertial.from_spec(1, [1, 0, 0], "rod") == Inertial.from_spec(1, [1, 0, 0], "rod")
    assert Inertial.from_spec(1, [1, 0, 0], "rod") != Inertial.from_spec(1, [1, 0, 0], "isotropic")


def test_a_bar_shorthand_with_the_com_at_the_frame_origin_warns_it_is_a_point_mass():
    """inertia = "isotropic" or "rod" is a bar from the frame's origin to twice the com: with the com at
    the origin it has length 0 and no inertia, which is said (a silent zero tensor hid a typo'd com)."""
    for model in ("isotropic", "rod"):
        with pytest.warns(UserWarning, match=rf"link 2: inertia = '{model}' with com = \[0, 0, 0\] .* point mass"):
            I = Inertial.from_spec(2.0, [0, 0, 0], model, where="link 2")
        assert np.array_equal(I.inertia, np.zeros((3, 3)))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Inertial.from_spec(0.0, [0, 0, 0], "isotropic", where="link 2")  # no mass: nothing to say
        Inertial.from_spec(2.0, [0, 0, 0], {"cylinder": 0.1}, where="link 2")  # a disc has inertia
        I = Inertial.from_spec(2.0, [0.3, 0, 0], "isotropic", where="link 2")
    np.testing.assert_allclose(np.diag(I.inertia), 2.0 * 0.6**2 / 12)


def test_the_dh_table_writes_angles_and_limits_as_multiples_of_pi_where_they_are():
    """alpha and the limits alike: a full turn either way (the UR arms) is [-2 pi, 2 pi]; an angle that is
    not k pi/n (n = 1, 2, 3, 4, 6) to 1e-9, such as 1.5708 for pi/2 or the PUMA's -160 deg, stays a number;
    degrees with deg=True. The limits take one form for the whole table: the PUMA's joint 2, -pi/4 to 5 pi/4,
    is written in decimals like its joint 1's +-160 deg (-2.79253), not [-pi/4, 5 pi/4] beside it."""
    from kinedyn.model.robot import pi_multiple, pi_multiples

    head, rows = kd.ur5e().dh_table()
    lim = head.index("limits")
    assert [r[lim] for r in rows] == ["[-2 pi, 2 pi]"] * 6 and rows[0][head.index("alpha_i")] == "pi/2"
    head, rows = kd.puma560().dh_table()
    lims = [r[head.index("limits")] for r in rows]
    assert lims[:3] == ["[-2.79253, 2.79253]", "[-0.785398, 3.92699]", "[-3.92699, 0.785398]"]
    assert not any("pi" in x for x in lims)
    for lk, text in zip(kd.puma560().links, lims, strict=True):  # the decimals are the limits to 6 digits
        assert [float(x) for x in text.strip("[]").split(", ")] == pytest.approx(lk.limits, rel=5e-6)
    assert [r[head.index("alpha_i")] for r in rows] == ["pi/2", "0", "-pi/2", "pi/2", "-pi/2", "0"]
    assert [pi_multiple(x) for x in (math.pi, -math.pi / 2, 2 * math.pi / 3, -7 * math.pi / 6, 1.5708, 0.0)] \
        == ["pi", "-pi/2", "2 pi/3", "-7 pi/6", "1.5708", "0"]
    assert pi_multiples([-math.pi / 4, 0.0, 5 * math.pi / 4]) == ["-pi/4", "0", "5 pi/4"]  # all clean: pi
    assert pi_multiples([-math.pi / 4, 1.0]) == ["-0.785398", "1"]  # one is not: every one in decimals
    head, rows = kd.ur5e().dh_table(deg=True)
    assert rows[0][head.index("limits")] == "[-360, 360]"


def test_wrap_angle_at_the_edges_of_minus_pi_pi():
    """kinedyn.wrap_angle's range is (-pi, pi] with a half turn read as pi: -pi itself, -pi + 1e-16 (which is
    -pi in floats), the next floats above -pi and anything up to -pi + 1e-14 (rounding of the arithmetic) give
    pi; -pi + 2e-14 stays; pi and the odd multiples of pi give pi; the float just past pi wraps to -pi + 4e-16,
    a half turn, so pi."""
    from kinedyn.model.link import HALF_TURN_ROUNDING

    pi = math.pi
    up = np.nextafter(-pi, 0.0)
    below = np.nextafter(pi, 0.0)
    cases = {-pi: pi, -pi + 1e-16: pi, up: pi, np.nextafter(up, 0.0): pi, -pi + 1e-14: pi, pi: pi, below: below,
             3 * pi: pi, -3 * pi: pi, 5 * pi + 1e-15: pi,
             np.nextafter(pi, 4.0): pi,             # wraps to -pi + 4.4e-16: a half turn
             np.nextafter(-pi, -4.0): below}        # wraps to pi - 4.4e-16: itself a turn on
    np.testing.assert_array_equal(kd.wrap_angle(list(cases)), list(cases.values()))
    assert kd.wrap_angle(-pi) == pi and isinstance(kd.wrap_angle(-pi), float)
    assert kd.wrap_angle(-pi + 2e-14) == -pi + 2e-14
    assert kd.wrap_angle(np.nextafter(-pi + HALF_TURN_ROUNDING, 0.0)) > -pi + HALF_TURN_ROUNDING
    # the range, and the shape kept, on random angles and every seam k pi (+- one float)
    seam = [np.nextafter(pi * k, d) for k in range(-9, 10) for d in (-np.inf, np.inf)] + [pi * k for k in range(-9, 10)]
    x = np.concatenate([np.random.default_rng(3).uniform(-40, 40, 5000), seam, [0.0, 1e-300, -1e-300]])
    w = kd.wrap_angle(x)
    assert np.all((w > -pi + HALF_TURN_ROUNDING) & (w <= pi))
    # the same turn: x - w a whole number of turns (to the rounding of x)
    k = (x - w) / (2 * pi)
    np.testing.assert_allclose(k, np.round(k), atol=1e-13 * (1 + np.abs(x).max()))
    # the bits of another route: math.remainder (exact, in [-pi, pi]) with its half turns near -pi taken as pi
    exact = [math.remainder(v, 2 * pi) for v in x]
    np.testing.assert_array_equal(w, [pi if r <= -pi + HALF_TURN_ROUNDING else r for r in exact])
    assert kd.wrap_angle(x.reshape(2, -1)).shape == (2, x.size // 2)


def test_wrap_angle_is_the_ik_angle_rule_of_a_joint_without_limits():
    """One rule (docs/conventions.md, "Angles"): wrap_angle gives what IKSolutions' angle rule gives a joint without
    limits, bit for bit, next to every seam too; and both use the same rounding at -pi."""
    from kinedyn.kinematics import inverse_result
    from kinedyn.model.link import HALF_TURN_ROUNDING

    assert inverse_result.ROUNDING == HALF_TURN_ROUNDING
    pi = math.pi
    seam = [np.nextafter(pi * k + e, d) for k in range(-9, 10, 2) for e in (0.0, 5e-15, 9e-15, 2e-14)
            for d in (-np.inf, np.inf)]
    x = np.concatenate([np.random.default_rng(4).uniform(-20, 20, 3000), seam])
    q = x.reshape(-1, 1)
    ruled, inside = inverse_result._angle_rule(q, np.array([-np.inf]), np.array([np.inf]), np.array([True]))
    assert inside.all()
    np.testing.assert_array_equal(kd.wrap_angle(x), ruled[:, 0])
