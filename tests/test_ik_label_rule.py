"""Every closed form's labels are the arm's shape (tests/label_rule.py reads them from the solutions'
own frames): front faces the hand (the side of axis 1 the arm reaches to at q = 0 where it has no
shoulder offset), up has the elbow above the shoulder-hand line as the arm stands. On random arms of
each family, both DH conventions, random bases (some upside down); each label once in a solution set;
and on the built-in arms, an ABB IRB 120 and a UR, the pose a user calls "facing the target, elbow up"."""

import math
from collections import Counter

import numpy as np
import pytest
from label_rule import above_line, front_reference, geometric_labels, up_reference

import kinedyn as kd
from kinedyn import Frame, Link, Robot

PI = math.pi
ARM = {"front-up": (True, True), "front-down": (True, False), "back-up": (False, True), "back-down": (False, False)}


def _label_of(sol, q):
    """The label of the slot of one target's solutions that is q (wrapped, to 1e-8)."""
    d = np.abs((sol.q - q + PI) % (2 * PI) - PI).max(-1)
    k = int(np.argmin(d))
    assert d[k] < 1e-8
    return sol.branches[k]


def _arm_part(label):
    return label.rsplit("-", 1)[0] if label.endswith("flip") else label


def _check(robot, sol, min_checked):
    """Every reached slot's label against the geometry; each arm label once per shoulder-elbow shape
    (twice for a 6R arm: noflip and flip), each full label once. Returns how many were compared."""
    labels = [_arm_part(b) for b in sol.branches]
    front, up, ok = geometric_labels(robot, sol.q)
    above, ahead = above_line(robot, sol.q)
    # where the end is in front of the shoulder, up is the elbow above the line
    assert np.all((up == above)[ok & ahead & sol.reaches])
    assert (ok & ahead & sol.reaches).sum() > 0.3 * min_checked
    checked = 0
    for i in range(sol.q.shape[0]):
        seen = Counter()
        for j, lab in enumerate(labels):
            if not sol.reaches[i, j] or not ok[i, j]:
                continue
            assert (bool(front[i, j]), bool(up[i, j])) == ARM[lab], (robot.name, i, sol.branches[j])
            seen[lab] += 1
            checked += 1
        assert all(c <= len(sol.branches) // 4 for c in seen.values())
        assert len(set(sol.branches)) == len(sol.branches)
    assert checked >= min_checked
    return checked


def _base(rng):
    """A random base, every third one turned upside down (axis 1 pointing down: up is then -h1)."""
    rpy = rng.uniform(-0.5, 0.5, 3)
    if rng.uniform() < 0.35:
        rpy[0] += PI
    return Frame.from_xyz_rpy(rng.uniform(-1, 1, 3), rpy)


def _no_offset_3r(rng, convention):
    """A 3-joint waist-shoulder-elbow arm without any offset, its zero pose reaching out or standing up."""
    u = rng.uniform
    sign = lambda: float(rng.choice([-1.0, 1.0]))  # noqa: E731
    if convention == "mdh":
        links = [Link(d=u(0.2, 0.8), offset=u(-PI, PI)), Link(alpha=sign() * PI / 2, offset=u(-PI, PI)),
                 Link(a=sign() * u(0.3, 1.0), offset=u(-PI, PI))]
        tool = Frame.from_xyz_rpy([sign() * u(0.3, 1.0), 0, 0], [0, 0, 0])
    else:
        links = [Link(alpha=sign() * PI / 2, d=u(0.2, 0.8), offset=u(-PI, PI)),
                 Link(a=sign() * u(0.3, 1.0), offset=u(-PI, PI)), Link(a=sign() * u(0.3, 1.0), offset=u(-PI, PI))]
        tool = None
    return Robot(links, convention=convention, tool=tool, base=_base(rng), name=f"3R {convention}")


def _pitch_arm(rng, convention, dof):
    """A random 4- or 5-axis pitch arm: a shoulder offset a1 half the time, a lateral offset, random
    lengths, joint offsets and tool point (modified DH; standard DH for 4 joints)."""
    u = rng.uniform
    sign = lambda: float(rng.choice([-1.0, 1.0]))  # noqa: E731
    a1 = u(0.05, 0.3) * sign() if u() < 0.5 else 0.0
    if convention == "mdh" or dof == 5:
        links = [Link(d=u(0.2, 0.6), offset=u(-PI, PI)),
                 Link(alpha=sign() * PI / 2, a=a1, d=u(-0.1, 0.1), offset=u(-PI, PI)),
                 Link(a=sign() * u(0.3, 0.8), offset=u(-PI, PI)), Link(a=sign() * u(0.3, 0.8), offset=u(-PI, PI))]
        links += [Link(alpha=sign() * PI / 2, a=u(0.05, 0.2), offset=u(-PI, PI))] if dof == 5 else []
        tool = Frame.from_xyz_rpy([u(0.05, 0.2), 0, 0] if dof == 4 else [0, 0, u(0.05, 0.2)], [0, 0, 0])
        return Robot(links, convention="mdh", tool=tool, base=_base(rng), name=f"pitch {dof}")
    links = [Link(alpha=sign() * PI / 2, a=a1, d=u(0.2, 0.6), offset=u(-PI, PI)),
             Link(a=sign() * u(0.3, 0.8), d=u(-0.1, 0.1), offset=u(-PI, PI)),
             Link(a=sign() * u(0.3, 0.8), offset=u(-PI, PI)), Link(a=u(0.05, 0.2), offset=u(-PI, PI))]
    return Robot(links, convention="dh", base=_base(rng), name="pitch 4 dh")


def _family(kind):
    from test_ik import family_arm
    from test_ik_pose import opw_arm, parallel_arm
    from test_ik_position_labels import offset_arm

    return {"3R no offset": lambda rng, c: _no_offset_3r(rng, c),
            "3R offsets": lambda rng, c: family_arm(rng, c),
            "3R lateral offset": lambda rng, c: offset_arm(rng, c, float(rng.choice([PI / 2, -PI / 2]))),
            "spherical wrist": lambda rng, c: opw_arm(rng, c),
            "three parallel axes": parallel_arm,
            "4-axis pitch arm": lambda rng, c: _pitch_arm(rng, c, 4),
            "5-axis pitch arm": lambda rng, c: _pitch_arm(rng, c, 5)}[kind]


@pytest.mark.parametrize("convention", ["mdh", "dh"])
@pytest.mark.parametrize("kind", ["3R no offset", "3R offsets", "3R lateral offset", "spherical wrist",
                                  "three parallel axes", "4-axis pitch arm", "5-axis pitch arm"])
def test_labels_are_the_shape_on_random_arms(kind, convention):
    rng = np.random.default_rng(abs(hash((kind, convention))) % 2**32)
    make = _family(kind)
    for k in range(4):
        robot = make(rng, convention)
        if k % 2:   # upside down
            robot = robot.replace(base=Frame.from_xyz_rpy(rng.uniform(-1, 1, 3), [PI, 0.2, 0.3]))
        q = rng.uniform(-PI, PI, (300, robot.dof))
        T = kd.fk(robot, q)
        sol = kd.ik(robot, T[:, :3, 3] if robot.dof == 3 else T)
        assert sol.method == "analytic"
        _check(robot, sol, 300)


def _zero_reach_arm(zero_reaches):
    """A 6R spherical-wrist arm without a shoulder or lateral offset (an ABB IRB 120: d1 = 0.29,
    a2 = 0.27, a3 = 0.07, d4 = 0.302, d6 = 0.072 m), its zero pose the ABB one (upper arm up, forearm
    forward) or the OPW one (the arm upright, the elbow offset leaning it 0.07 m back)."""
    off3 = 0.0 if zero_reaches else -PI / 2
    links = [Link(alpha=-PI / 2, d=0.29), Link(a=0.27, offset=-PI / 2), Link(alpha=-PI / 2, a=0.07, offset=off3),
             Link(alpha=PI / 2, d=0.302), Link(alpha=-PI / 2), Link(d=0.072)]
    return Robot(links, convention="dh", name="IRB 120")


def _down(x, y, z):
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])   # the tool pointing down
    T[:3, 3] = (x, y, z)
    return T


def test_irb120_facing_the_target_is_front_up():
    """The IRB 120 (no offset at all: the labels once followed the described axis 2, and the solution
    facing a target in front was back-up-flip): its zero pose reaches to +x, so a target at +x is reached
    front-up facing it (q1 = the target's bearing, the elbow above the shoulder-wrist line)."""
    robot = _zero_reach_arm(True)
    assert robot.ik_geometry.pose.family == "spherical wrist"
    assert np.allclose(kd.fk(robot, np.zeros(6))[:3, 3], (0.374, 0, 0.63))
    sol = kd.ik(robot, _down(0.35, 0.1, 0.3))
    for label in ("front-up-noflip", "front-up-flip"):
        q = sol.q[list(sol.branches).index(label)]
        assert abs(q[0] - math.atan2(0.1, 0.35)) < 1e-9, label   # facing the target
    front, up, ok = geometric_labels(robot, sol.q)
    assert ok.all() and list(front) == [True] * 4 + [False] * 4 and list(up) == [True, True, False, False] * 2
    # near the zero pose: front; the zero pose of the upright description leans back, and counts as upright
    q0 = np.array([0.1, 0.2, -0.1, 0.3, 0.4, 0.2])
    assert _label_of(kd.ik(robot, kd.fk(robot, q0)), q0).startswith("front")
    upright = _zero_reach_arm(False)
    # upright at q = 0 (the hand 0.07 m behind axis 1): front is the base's x, the side ABB calls forward
    assert front_reference(upright) == upright.ik_geometry.pose.front == -1.0 and kd.fk(upright, np.zeros(6))[0, 3] < 0
    sol = kd.ik(upright, _down(0.35, 0.1, 0.3))
    q = sol.q[list(sol.branches).index("front-up-noflip")]
    assert abs(q[0] - math.atan2(0.1, 0.35)) < 1e-9
    q = np.random.default_rng(2).uniform(-PI, PI, (300, 6))
    for arm in (robot, upright):
        _check(arm, kd.ik(arm, kd.fk(arm, q)), 1000)


@pytest.mark.parametrize("name", ["ur5e", "ur10e"])
def test_ur_work_pose_is_front_up(name):
    """A UR's usual work pose (0, -90, 90, -90, -90, 0) deg faces its target with the elbow up: front-up
    (righty, by the offset along the shoulder axis, called it back-up). Its zero pose, stretched along -x,
    faces front."""
    robot = getattr(kd, name)()
    q = np.radians([0.0, -90.0, 90.0, -90.0, -90.0, 0.0])
    sol = kd.ik(robot, kd.fk(robot, q))
    assert _label_of(sol, q) == "front-up-noflip"
    q0 = np.radians([5.0, -10.0, 20.0, 5.0, 10.0, 5.0])
    assert _label_of(kd.ik(robot, kd.fk(robot, q0)), q0).startswith("front-")
    assert front_reference(robot) == robot.ik_geometry.pose.front == -1.0


@pytest.mark.parametrize("name", ["puma560", "kr6_r900"])
def test_built_in_arm_facing_a_target_in_front_is_front_up(name):
    """PUMA 560 (a lateral offset; its zero pose reaches to +x: righty, the Toolbox's 'r') and KR 6 (a
    shoulder offset a1 decides: its zero pose stands upright): a target in front of the arm, tool down,
    is reached front-up with the waist facing it."""
    robot = getattr(kd, name)()
    sol = kd.ik(robot, _down(0.5, 0.1, 0.3))
    i = list(sol.branches).index("front-up-noflip")
    assert sol.reaches[i]
    assert abs(abs(sol.q[i, 0]) - math.atan2(0.1, 0.5)) < 0.35   # facing it (the PUMA's lateral offset turns it)
    front, up, ok = geometric_labels(robot, sol.q)
    assert front[i] and up[i] and ok[i]
    assert up_reference(robot) == 1.0


def test_report_arm_keeps_its_labels():
    """The report's arm stands upright at q = 0 (the hand on axis 1): the description decides, front is
    theta1 = atan2(y, x) and its branch front-down has q3 > 0, as the report has always said."""
    robot = kd.rrr()
    sol = kd.ik(robot, [2.0, 1.0, 3.0])
    assert list(sol.branches) == ["front-up", "front-down", "back-up", "back-down"]
    assert abs(sol.q[0, 0] - math.atan2(1.0, 2.0)) < 1e-12 and abs(sol.q[1, 0] - math.atan2(1.0, 2.0)) < 1e-12
    assert sol.q[1, 2] > 0 and sol.q[0, 2] < 0
    _check(robot, kd.ik(robot, kd.fk(robot, np.random.default_rng(1).uniform(-PI, PI, (200, 3)))[:, :3, 3]), 500)


def test_ceiling_arm_up_is_world_up():
    """The same PUMA hung from the ceiling: axis 1 points down, and up is the elbow nearer the ceiling, so
    the slot that was up on the floor is down there (front stays: it is the shape's, not the world's)."""
    floor = kd.puma560()
    ceiling = floor.replace(base=Frame.from_xyz_rpy([0, 0, 2.0], [PI, 0, 0]))
    assert up_reference(ceiling) == -1.0 and ceiling.ik_geometry.pose.up == -1.0
    q = np.random.default_rng(3).uniform(-PI, PI, (100, 6))
    a, b = kd.ik(floor, kd.fk(floor, q)), kd.ik(ceiling, kd.fk(ceiling, q))
    swap = {"up": "down", "down": "up"}
    for i in range(len(q)):
        for j in np.flatnonzero(a.reaches[i]):
            k = int(np.argmin(np.abs((b.q[i] - a.q[i, j] + PI) % (2 * PI) - PI).max(-1)))
            f, e, w = a.branches[j].split("-")
            assert b.branches[k] == f"{f}-{swap[e]}-{w}"
    _check(ceiling, b, 300)


@pytest.mark.parametrize("kind", ["3R no offset", "3R lateral offset", "spherical wrist", "three parallel axes",
                                  "4-axis pitch arm"])
def test_one_target_path_labels_as_the_batch_upside_down_too(kind):
    """A single target takes the plain-float path (3-joint and 6R arms): the same slots, in the same
    order, as the batched closed form, on arms standing and hanging (front and up both turned round)."""
    rng = np.random.default_rng(7)
    make = _family(kind)
    for k in range(4):
        robot = make(rng, "dh")
        robot = robot.replace(base=Frame.from_xyz_rpy([0, 0, 1.0], [PI if k % 2 else 0.0, 0.1, 0.2]))
        g = robot.ik_geometry
        geo = g.position or g.pose or g.lowdof
        assert geo.up == (-1.0 if k % 2 else 1.0)
        q = rng.uniform(-PI, PI, (20, robot.dof))
        T = kd.fk(robot, q)
        targets = T[:, :3, 3] if robot.dof == 3 else T
        batch = kd.ik(robot, targets)
        for i in range(len(q)):
            one = kd.ik(robot, targets[i])
            assert one.branches == batch.branches
            np.testing.assert_allclose(one.q, batch.q[i], atol=1e-9)


def test_staubli_upright_at_zero_faces_its_base_x():
    """The Staubli TX2-60 (tests/data, ROS-Industrial layout) stands upright at q = 0 with a 0.02 m offset
    along the shoulder axis: front is the side its base's x axis points to, so a target in front (+x) is
    reached front-up with the waist facing it (righty alone called that back-up)."""
    from pathlib import Path

    robot = kd.load_robot(str(Path(__file__).parent / "data" / "staubli_tx2_60_like.urdf"))
    assert abs(kd.fk(robot, np.zeros(6))[0, 3]) < 1e-9 and robot.ik_geometry.pose.d1 == pytest.approx(0.02)
    sol = kd.ik(robot, _down(0.45, 0.0, 0.3))
    i = list(sol.branches).index("front-up-noflip")
    assert sol.valid[i] and abs(sol.q[i, 0]) < math.radians(5)    # facing +x (the offset turns it 2.5 deg)
    assert front_reference(robot) == robot.ik_geometry.pose.front
    _check(robot, kd.ik(robot, kd.fk(robot, np.random.default_rng(4).uniform(-PI, PI, (200, 6)))), 500)
