"""The closed forms' branch labels mean the arm's shape, whichever way the DH axes were chosen:
**front** puts the shoulder between axis 1 and the wrist centre (the arm facing it) and **up** puts
the elbow above the line from the shoulder to the wrist centre. Checked from the solutions' own
frames (fk_frames), not from the solver's formulas, and on two descriptions of one arm."""

import dataclasses
import math
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.kinematics.forward import fk_frames

DATA = Path(__file__).parent / "data"
UP = np.array([0.0, 0.0, 1.0])   # the arms stand on the floor


def _closest(p1, d1, p2, d2):
    """Points on lines (p1, d1) and (p2, d2) nearest each other (the lines not parallel)."""
    w = p1 - p2
    a, b, c, d, e = d1 @ d1, d1 @ d2, d2 @ d2, d1 @ w, d2 @ w
    den = a * c - b * b
    s, t = (b * e - c * d) / den, (a * e - b * d) / den
    return p1 + s * d1, p2 + t * d2


def _shape(robot, q):
    """(shoulder facing the wrist centre: u . w, elbow height above the shoulder-wrist line, the
    shoulder offset's length, the sine of the shoulder-wrist line's elevation)."""
    F = fk_frames(robot, q)
    idx = np.arange(1, 7) if robot.convention == "mdh" else np.arange(6)
    h, o = F[idx, :3, 2], F[idx, :3, 3]
    A, S = _closest(o[0], h[0], o[1], h[1])            # the shoulder offset runs from A to S
    C, _ = _closest(o[3], h[3], o[4], h[4])            # the wrist centre
    E = o[2] + h[2] * ((S - o[2]) @ h[2])              # the elbow, in the arm's plane
    w = C - o[0]
    w -= (w @ h[0]) * h[0]
    d = (C - S) / np.linalg.norm(C - S)
    v = UP - (UP @ d) * d
    return float((S - A) @ w), float((E - S) @ v / np.linalg.norm(v)), float(np.linalg.norm(S - A)), float(d @ UP)


ARMS = {
    "kr6_r900": kd.kr6_r900,
    "kuka_kr6_like.urdf": lambda: kd.load_robot(str(DATA / "kuka_kr6_like.urdf")),
    "puma560": kd.puma560,
}


@pytest.mark.parametrize("name", list(ARMS))
def test_front_faces_the_wrist_centre_and_up_is_above_the_line(name):
    robot = ARMS[name]()
    rng = np.random.default_rng(11)
    checked = 0
    for q in rng.uniform(-np.pi, np.pi, (60, 6)):
        sol = kd.ik(robot, kd.fk(robot, q))
        assert sol.method == "analytic"
        for label, qs, ok in zip(sol.branches, sol.q, sol.reaches, strict=True):
            if not ok:
                continue
            facing, elbow, offset, rise = _shape(robot, qs)
            if offset > 1e-6 and abs(facing) > 1e-3:
                assert (facing > 0) == label.startswith("front"), (label, facing)
                checked += 1
            if abs(elbow) > 1e-3 and abs(rise) < 0.7:   # "above" needs a line that is not near vertical
                assert (elbow > 0) == ("-up" in label), (label, elbow)
                checked += 1
    assert checked > 200


def test_a_target_in_front_of_a_kuka_arm_is_reached_front_up_facing_it():
    """The usual industrial pose: the arm faces the target (q1 near the target's bearing; kinedyn's
    q1 is -A1 for this arm) with the elbow up, and it is within the joint limits."""
    robot = kd.kr6_r900()
    T = np.eye(4)
    T[:3, :3] = np.diag([-1.0, 1.0, -1.0])          # tool pointing down
    T[:3, 3] = (0.6, 0.1, 0.5)
    sol = kd.ik(robot, T)
    i = list(sol.branches).index("front-up-noflip")
    assert sol.valid[i]
    assert abs(abs(sol.q[i][0]) - np.arctan2(0.1, 0.6)) < 1e-9
    # the back solutions turn the waist half a turn away and lean over: outside this arm's limits
    assert [b for b, ok in zip(sol.branches, sol.valid, strict=True) if ok] == ["front-up-noflip",
                                                                                 "front-up-flip"]


def flip_axis2(robot):
    """The same arm with joint 2's DH z axis described the other way round (alpha of the rows either side
    of it turned by pi, its d and offset negated): the same arm at q with q2 negated."""
    links = list(robot.links)
    i = 1 if robot.convention == "mdh" else 0      # the row whose alpha turns z onto joint 2's axis
    links[i] = dataclasses.replace(links[i], alpha=links[i].alpha + math.pi)
    lim = links[1].limits
    links[1] = dataclasses.replace(links[1], d=-links[1].d, offset=-links[1].offset,
                                   limits=None if lim is None else (-lim[1], -lim[0]))
    links[i + 1] = dataclasses.replace(links[i + 1], alpha=links[i + 1].alpha - math.pi)
    return robot.replace(links=links)


def relabelled(robot, other, targets, n, **options):
    """Counter of (label on robot, label on other) for the slots of ``targets`` that are the same arm
    shape (joint 2 counted the other way on ``other``); ``options`` go to both ``kd.ik`` calls."""
    from test_ik_pose import wrapped

    a, b = kd.ik(robot, targets, **options), kd.ik(other, targets, **options)
    bq = b.q.copy()
    bq[..., 1] *= -1
    pairs = Counter()
    for i in range(len(targets)):
        for j in np.flatnonzero(a.reaches[i]):
            d = wrapped(bq[i] - a.q[i, j]).max(-1)
            k = int(np.argmin(d))
            assert d[k] < 1e-8 and b.reaches[i, k]
            pairs[a.branches[j], b.branches[k]] += 1
    assert sum(pairs.values()) >= n
    return pairs


def _two_descriptions():
    from test_ik_pose import opw_arm, parallel_arm

    rng = np.random.default_rng(21)
    return [kd.puma560(), kd.ur5e(), kd.kr6_r900()] + [make(rng, c) for make in (opw_arm, parallel_arm)
                                                        for c in ("mdh", "dh") for _ in range(2)]


@pytest.mark.parametrize("k", range(11))
def test_pose_labels_do_not_depend_on_which_way_joint_2_is_described(k):
    """One arm described twice, joint 2's axis one way and the other (PUMA and UR5e: an offset along the
    shoulder axis only; KR 6: a shoulder offset a1; random arms of both families with both), or with
    ``direction = -1``: every pose's solutions carry the same labels in both. (With front by w1 x w2
    as described, the PUMA's and the UR5e's front and back swapped, and a UR-type wrist's noflip and
    flip.)"""
    robot = _two_descriptions()[k]
    reversed_2 = robot.replace(links=[dataclasses.replace(lk, direction=-1) if i == 1 else lk
                                      for i, lk in enumerate(robot.links)])
    q = np.random.default_rng(k).uniform(-np.pi, np.pi, (80, 6))
    T = kd.fk(robot, q)
    for other in (flip_axis2(robot), reversed_2):
        np.testing.assert_allclose(kd.fk(other, q * [1, -1, 1, 1, 1, 1]), T, atol=1e-12)
        pairs = relabelled(robot, other, T, 300)
        assert all(x == y for x, y in pairs), pairs
    other = flip_axis2(robot)
    if k < 2:   # front is the side the arm reaches to at q = 0: the PUMA's righty ("r"); a UR's zero pose
        # (arm stretched along -x) is front too, the root that righty would call back
        want = 1.0 if k == 0 else -1.0
        assert other.ik_geometry.pose.front == -robot.ik_geometry.pose.front == -want


@pytest.mark.parametrize("dof", [4, 5])
def test_pitch_arm_labels_do_not_depend_on_which_way_joint_2_is_described(dof):
    """The same for a pitch arm with a lateral offset along the pitch axes and none across them, for
    poses and for points with a pitch."""
    from kinedyn import Frame, Link, Robot
    from kinedyn.kinematics.inverse_lowdof import tool_pitch

    links = [Link(d=0.3), Link(alpha=math.pi / 2, d=0.1), Link(a=0.4, d=0.05), Link(a=0.3)]
    links += [Link(alpha=math.pi / 2, a=0.1)] if dof == 5 else []
    tool = Frame.from_xyz_rpy([0.1, 0, 0] if dof == 4 else [0, 0, 0.1], [0, 0, 0])
    robot = Robot(links, convention="mdh", tool=tool)
    other = flip_axis2(robot)
    assert robot.ik_geometry.lowdof.front == -other.ik_geometry.lowdof.front == 1.0
    q = np.random.default_rng(dof).uniform(-np.pi, np.pi, (60, dof))
    T = kd.fk(robot, q)
    np.testing.assert_allclose(kd.fk(other, q * np.where(np.arange(dof) == 1, -1, 1)), T, atol=1e-12)
    for pairs in (relabelled(robot, other, T, 100),
                  relabelled(robot, other, T[:, :3, 3], 100, pitch=tool_pitch(robot, q))):
        assert all(x == y for x, y in pairs), pairs


def _pitch_arm_5(d5, tool_xyz):
    """A 5-axis pitch arm (waist, three pitch axes, roll) without a shoulder offset: axis 5 at ``d5``
    along the pitch axes, the tool point at ``tool_xyz`` in the roll's frame (off the roll axis when x
    or y is not 0)."""
    from kinedyn import Frame, Link, Robot

    links = [Link(d=0.3), Link(alpha=math.pi / 2, d=d5), Link(a=0.4), Link(a=0.3), Link(alpha=math.pi / 2, a=0.1)]
    return Robot(links, convention="mdh", tool=Frame.from_xyz_rpy(tool_xyz, [0, 0, 0]))


PITCH_ARMS = {
    # no offset at all (the desktop arm's layout): front by the side of axis 1 the arm reaches to at q = 0
    "4 axes, no offsets": lambda: kd.Robot([kd.Link(d=0.3), kd.Link(alpha=math.pi / 2), kd.Link(a=0.4),
                                            kd.Link(a=0.3)], convention="mdh",
                                           tool=kd.Frame.from_xyz_rpy([0.1, 0, 0], [0, 0, 0])),
    # axis 5 in the plane through axis 1 (d5 = 0), the tool point 0.05 m beside the roll axis
    "5 axes, d5 = 0, tool off the roll axis": lambda: _pitch_arm_5(0.0, [0.0, 0.05, 0.1]),
    # the tool point's offset along the pitch axes (-0.06 m at q5 = 0) against d5's sign (+0.02 m)
    "5 axes, tool offset against d5": lambda: _pitch_arm_5(0.02, [0.0, -0.08, 0.1]),
}


@pytest.mark.parametrize("name", list(PITCH_ARMS))
def test_pitch_arm_labels_are_the_arm_shape_whatever_the_description(name):
    """One pitch arm described three ways: as built, with axis 2 turned round (flip_axis2: q2 counted
    the other way) and with direction = -1 on joints 2 and 5 (a 5-axis arm's roll counted the other
    way): every pose's and every point-with-a-pitch's solutions carry the same labels for the same arm
    shape. Without a shoulder offset or a lateral one, front is the side of axis 1 the arm reaches to at
    q = 0, checked here from the solutions' own frames."""
    from kinedyn.kinematics.inverse_lowdof import tool_pitch

    robot = PITCH_ARMS[name]()
    dof = robot.dof
    g = robot.ik_geometry.lowdof
    assert g is not None and g.approach is not None
    if name.endswith("against d5"):
        assert g.d5 > 0 > g.d and not g.tool_on_roll
    if "off the roll" in name:
        assert g.d5 == 0.0 and not g.tool_on_roll
    sign = np.where(np.arange(dof) == 1, -1.0, 1.0)
    turned = flip_axis2(robot)
    reversed_ = robot.replace(links=[dataclasses.replace(lk, direction=-1) if i in (1, 4) else lk
                                     for i, lk in enumerate(robot.links)])
    q = np.random.default_rng(5).uniform(-np.pi, np.pi, (60, dof))
    T = kd.fk(robot, q)
    np.testing.assert_allclose(kd.fk(turned, q * sign), T, atol=1e-12)
    np.testing.assert_allclose(kd.fk(reversed_, q * np.where(np.isin(np.arange(dof), (1, 4)), -1.0, 1.0)), T,
                               atol=1e-12)
    for other, s in ((turned, sign), (reversed_, np.where(np.isin(np.arange(dof), (1, 4)), -1.0, 1.0))):
        a_pose, b_pose = kd.ik(robot, T), kd.ik(other, T)
        q0 = q if dof == 5 else None   # the roll a point with a pitch leaves free: the original's
        a_pitch = kd.ik(robot, T[:, :3, 3], pitch=tool_pitch(robot, q), q0=q0)
        b_pitch = kd.ik(other, T[:, :3, 3], pitch=tool_pitch(robot, q), q0=None if q0 is None else q0 * s)
        for a, b in ((a_pose, b_pose), (a_pitch, b_pitch)):
            same = 0
            for i in range(len(q)):
                for j in np.flatnonzero(a.reaches[i]):
                    d = _wrap(b.q[i] * s - a.q[i, j]).max(-1)
                    k = int(np.argmin(d))
                    assert d[k] < 1e-8 and b.reaches[i, k]
                    assert b.branches[k] == a.branches[j], (name, i, a.branches[j], b.branches[k])
                    same += 1
            assert same >= 100
    if name.startswith("4 axes"):   # front: the tool point on the side the arm reaches to at q = 0, turned by q1
        sol = kd.ik(robot, T[:, :3, 3], pitch=tool_pitch(robot, q))
        F0 = fk_frames(robot, np.zeros(dof))
        o1, h1 = F0[1, :3, 3], F0[1, :3, 2]
        zero = F0[-1, :3, 3] - o1
        checked = 0
        for i in range(len(q)):
            for j in np.flatnonzero(sol.reaches[i]):
                c, s1 = math.cos(sol.q[i, j, 0]), math.sin(sol.q[i, j, 0])
                way = c * zero + s1 * np.cross(h1, zero) + (1 - c) * (zero @ h1) * h1   # Rot(h1, q1) zero
                side = (T[i, :3, 3] - o1) @ way
                if abs(side) > 1e-6:
                    assert (side > 0) == sol.branches[j].startswith("front")
                    checked += 1
        assert checked > 150


def _wrap(d):
    return np.abs((np.asarray(d) + np.pi) % (2 * np.pi) - np.pi)


def _wrist_labels_hold(robot, q, sol):
    """Every arm branch whose noflip and flip both reach, away from the wrist singularity: the two q5 (as the
    table prints them) split the turn about phi, the midway of the two nearest 0; where |phi| >= 20 deg the
    zero pose (q5 = 0) bends the wrist to one side and noflip is the root on that side, else noflip is
    q5 - phi in [-pi, 0]. Returns how many branches were checked and how many took each rule."""
    wrap = lambda x: (np.asarray(x) + math.pi) % (2 * math.pi) - math.pi  # noqa: E731
    checked = Counter()
    for i in range(len(q)):
        for b in range(4):
            if not (sol.reaches[i, 2 * b] and sol.reaches[i, 2 * b + 1]):
                continue
            a, f = sol.q[i, 2 * b, 4], sol.q[i, 2 * b + 1, 4]
            if abs(wrap(a - f)) < 1e-3 or abs(abs(wrap(a - f)) - math.pi) < 1e-3:
                continue       # (next to a double root: the two coincide)
            mid = wrap((a + f) / 2)
            phi = mid if abs(mid) <= math.pi / 2 else wrap(mid + math.pi)
            if abs(abs(phi) - math.radians(20)) < 1e-6:
                continue
            if abs(phi) >= math.radians(20):
                assert np.sign(wrap(a - phi)) == np.sign(-phi) != np.sign(wrap(f - phi)), (i, b, a, f, phi)
                checked["zero pose"] += 1
            else:
                assert wrap(a - phi) <= 0 <= wrap(f - phi), (i, b, a, f, phi)
                checked["count"] += 1
    return checked


def test_wrist_labels_follow_the_zero_pose_or_the_joints_count_whatever_the_description():
    """noflip / flip on random arms of both families in both conventions (right-angle wrists and others),
    joint 5 turning either way (direction = -1) and other joints reversed: noflip is the wrist bent the way
    the zero pose bends it, where it does, else q5 below phi as the joint counts it (the PUMA's q5 <= 0).
    The same arm with joint 5 reversed: the same shapes keep their labels by the zero pose, and swap them by
    the count. On the old code the label followed which way the DH z axes of joints 4-6 were described
    and ignored joint 5's direction (the PUMA with joint 5 reversed printed noflip at q5 = +1.6 rad)."""
    import sys

    sys.path.insert(0, str(Path(__file__).parent))
    from test_ik_pose import FAMILIES, _wrist_twists

    rng = np.random.default_rng(31)
    seen = Counter()
    arms = [kd.puma560(), kd.kr6_r900(), kd.ur5e()]
    for family in FAMILIES:
        for convention in ("mdh", "dh"):
            for right in (True, False, False):
                arms.append(_wrist_twists(FAMILIES[family](rng, convention), right, rng))
    for robot in arms:
        q = rng.uniform(-math.pi, math.pi, (40, 6))
        sol = kd.ik(robot, kd.fk(robot, q))
        seen += _wrist_labels_hold(robot, q, sol)
        signs = np.where(rng.uniform(size=6) < 0.5, -1, 1)
        signs[4] = -1
        rev = robot.replace(links=[dataclasses.replace(lk, direction=int(s)) for lk, s in zip(robot.links, signs,
                                                                                           strict=True)])
        sol_r = kd.ik(rev, kd.fk(robot, q))         # the same poses
        seen += _wrist_labels_hold(rev, q, sol_r)
        np.testing.assert_allclose(kd.fk(rev, sol_r.q)[sol_r.reaches], kd.fk(robot, sol_r.q * signs)[sol_r.reaches],
                                   atol=1e-12)
        # the same shapes: by the zero pose the same label, by the count the other one
        g = robot.ik_geometry.pose
        by_zero = abs(math.remainder(g.k["phi5"], math.pi)) >= math.radians(20)
        order = np.arange(8) if by_zero else np.arange(8) ^ 1
        both = sol.reaches & sol_r.reaches[:, order]
        d = np.abs(np.remainder(sol.q - (sol_r.q * signs)[:, order] + math.pi, 2 * math.pi) - math.pi).max(-1)
        assert np.all(d[both] < 1e-6)
    assert seen["zero pose"] > 50 and seen["count"] > 50, seen
