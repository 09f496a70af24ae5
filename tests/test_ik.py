"""Closed-form IK of the waist-shoulder-elbow family: round trips on random arms of the family (both
DH conventions, offsets, base), the report's numbers, branch labels checked against their geometric
definition, degenerate cases against the geometry, helpers and bad input."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import least_squares

import kinedyn as kd
from kinedyn import Frame, Link, Robot

PI = math.pi
BRANCHES = ("front-up", "front-down", "back-up", "back-down")


# -- helpers (independent of the implementation) --------------------------------------------------
def family_arm(rng, convention, offset=True, base=True):
    """A random waist-shoulder-elbow arm: random lengths, shoulder offset, tool point and joint offsets,
    axis 3 parallel or anti-parallel to axis 2, random base."""
    u = rng.uniform
    sign = lambda: rng.choice([-1.0, 1.0])  # noqa: E731
    off = (lambda: u(-PI, PI)) if offset else (lambda: 0.0)
    h = u(-0.5, 0.5)
    if convention == "mdh":
        links = [Link(alpha=u(-PI, PI), a=u(-0.5, 0.5), d=u(-1, 1), offset=off()),
                 Link(alpha=sign() * PI / 2, a=0.0, d=h, offset=off()),
                 Link(alpha=rng.choice([0.0, PI]), a=sign() * u(0.4, 2.0), d=u(-0.5, 0.5), offset=off())]
        tool = Frame.from_xyz_rpy([sign() * u(0.4, 2.0), u(-0.3, 0.3), u(-0.5, 0.5)], u(-PI, PI, 3))
    else:
        links = [Link(alpha=sign() * PI / 2, a=0.0, d=u(-1, 1), offset=off()),
                 Link(alpha=rng.choice([0.0, PI]), a=sign() * u(0.4, 2.0), d=h, offset=off()),
                 Link(alpha=u(-PI, PI), a=sign() * u(0.4, 2.0), d=u(-0.5, 0.5), offset=off())]
        tool = Frame.from_xyz_rpy(u(-0.15, 0.15, 3), u(-PI, PI, 3))
    base_frame = Frame.from_xyz_rpy(u(-1, 1, 3), u(-PI, PI, 3)) if base else None
    return Robot(links, convention=convention, tool=tool, base=base_frame, name=f"family {convention}")


def wrapped(d):
    return np.abs((np.asarray(d) + PI) % (2 * PI) - PI)


def axis_lines(robot, q):
    """World (direction, point) of each joint axis at q, from fk_frames: (..., 3, 3) twice."""
    F = kd.fk_frames(robot, q)
    idx = [1, 2, 3] if robot.convention == "mdh" else [0, 1, 2]
    A = np.take(F, idx, axis=-3)
    return A[..., :3, 2], A[..., :3, 3], F[..., -1, :3, 3]


def closest_on_line(o, w, x):
    return o + w * np.sum((x - o) * w, -1, keepdims=True)


def shoulder_point(w, o):
    """Point of axis 1 nearest axis 2 (they meet for the family)."""
    w1, w2, o1, o2 = w[..., 0, :], w[..., 1, :], o[..., 0, :], o[..., 1, :]
    d = o2 - o1
    b = np.sum(w1 * w2, -1)
    t = (np.sum(d * w1, -1) - b * np.sum(d * w2, -1)) / (1 - b * b)
    return o1 + t[..., None] * w1


def reach_scale(robot):
    return robot.reach + np.linalg.norm(robot.T_world_base[:3, 3])


def min_distance_to_workspace(robot, p, starts=64, seed=0):
    """Distance from p to the set FK(q): multi-start least squares, an independent oracle."""
    rng = np.random.default_rng(seed)
    best = np.inf
    qs = rng.uniform(-PI, PI, (starts, 3))
    vals = np.linalg.norm(kd.fk(robot, qs)[:, :3, 3] - p, axis=-1)
    for q in qs[np.argsort(vals)[:8]]:
        r = least_squares(lambda x: kd.fk(robot, x)[:3, 3] - p, q, xtol=1e-15, ftol=1e-15, gtol=1e-15)
        best = min(best, float(np.linalg.norm(r.fun)))
    return best


ARMS = [("mdh", s) for s in range(4)] + [("dh", s) for s in range(4)]


# -- round trips ----------------------------------------------------------------------------------
def test_round_trip_100k_random_joint_vectors_on_random_family_arms():
    rng = np.random.default_rng(7)
    total = 0
    for convention, _ in ARMS:
        robot = family_arm(rng, convention)
        q = rng.uniform(-PI, PI, (12_500, 3))
        p = kd.fk(robot, q)[:, :3, 3]
        sol = kd.ik(robot, p, q0=q)
        assert sol.method == "analytic"
        assert sol.q.shape == (12_500, 4, 3) and sol.branches == BRANCHES
        assert np.all(sol.reachable), "targets made by FK must be reachable"
        assert np.all(sol.valid.sum(-1) == 4)
        assert np.all((sol.q > -PI) & (sol.q <= PI))
        scale = reach_scale(robot)
        # FK of every valid solution reproduces the target.
        err = np.linalg.norm(kd.fk(robot, sol.q)[..., :3, 3] - p[:, None], axis=-1)
        assert np.max(err[sol.valid]) <= 1e-9 * scale
        np.testing.assert_allclose(sol.error, err, atol=1e-15)
        # The original q is among the solutions.
        flagged = sol.boundary | sol.waist_axis
        dist = np.max(wrapped(sol.q - q[:, None]), -1).min(-1)
        assert np.all(dist[~flagged] < 1e-7), np.max(dist[~flagged])
        assert np.all(dist[flagged] < 1e-4)
        # Generic targets: four distinct solutions.
        pair = [np.max(wrapped(sol.q[:, i] - sol.q[:, j]), -1) for i in range(4) for j in range(i)]
        assert np.all(np.min(pair, 0)[~flagged] > 1e-9)
        total += len(q)
    assert total >= 100_000


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_branch_labels_follow_their_geometric_definition(convention):
    """front: the tool point on the side of axis 1 the arm reaches to at q = 0 (or, for an arm upright
    there, the side w1 x w2 points to with w2 turned the way the tool point's offset along it goes); up:
    the elbow above the shoulder-tool line as the arm stands (tests/label_rule.py, from fk_frames)."""
    from label_rule import geometric_labels

    rng = np.random.default_rng(11)
    for _ in range(3):
        robot = family_arm(rng, convention)
        q = rng.uniform(-PI, PI, (2000, 3))
        sol = kd.ik(robot, kd.fk(robot, q)[:, :3, 3])
        front, up, ok = geometric_labels(robot, sol.q, min_lift=0.0)
        assert ok.mean() > 0.99
        assert np.all((front == np.array([True, True, False, False]))[ok])
        assert np.all((up == np.array([True, False, True, False]))[ok])


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_labels_do_not_depend_on_which_way_the_shoulder_axis_is_described(convention):
    """One waist-shoulder-elbow arm described twice, joint 2's axis one way and the other: the same arm
    shape gets the same label (with front by w1 x w2 as described, front and back swapped wherever the
    tool point's offset along the shoulder axis is not zero)."""
    from test_ik_pose_labels import flip_axis2, relabelled

    rng = np.random.default_rng(4)
    for _ in range(3):
        robot = family_arm(rng, convention)
        other = flip_axis2(robot)
        q = rng.uniform(-PI, PI, (60, 3))
        p = kd.fk(robot, q)[:, :3, 3]
        np.testing.assert_allclose(kd.fk(other, q * [1, -1, 1])[:, :3, 3], p, atol=1e-12)
        assert abs(robot.ik_geometry.position.h) > 1e-3
        pairs = relabelled(robot, other, p, 200)
        assert all(x == y for x, y in pairs), pairs


def test_up_means_elbow_above_the_line_on_the_report_arm():
    robot = kd.rrr()
    for target in ([4.0, 0.0, 2.0], [1.0, 3.0, 0.5], [-2.0, -3.0, 4.0]):
        sol = kd.ik(robot, target)
        F = kd.fk_frames(robot, sol.q)
        elbow = F[:, 3, :3, 3]                     # frame 3 sits on the elbow axis
        S = np.array([0.0, 0.0, 1.0])
        p = np.asarray(target)
        r = lambda x: np.hypot(x[..., 0], x[..., 1])  # noqa: E731
        # height of the shoulder-to-target line at the elbow's distance from the waist axis
        line_z = S[2] + (p[2] - S[2]) * r(elbow) / r(p)
        for i, label in enumerate(sol.branches):
            same_side = np.dot(elbow[i, :2], p[:2]) >= 0
            if label.startswith("front"):
                assert same_side
                assert (elbow[i, 2] > line_z[i]) == label.endswith("up")


def test_puma560_arm_with_wrist_centre_as_tool():
    """The PUMA's first three joints (standard DH, shoulder offset d3, a3) with the wrist centre as
    tool point are of the family; the wrist centre of the full arm at q comes back with q[:3]."""
    puma = kd.puma560()
    arm = Robot(puma.links[:3], convention="dh", tool=Frame.from_xyz_rpy([0.0, 0.0, 0.4318]))
    rng = np.random.default_rng(3)
    q = rng.uniform(-PI, PI, (5000, 6))
    wrist = kd.fk_frames(puma, q)[:, 4, :3, 3]
    sol = kd.ik(arm, wrist)
    assert sol.method == "analytic" and np.all(sol.reaches)
    assert np.max(np.max(wrapped(sol.q - q[:, None, :3]), -1).min(-1)) < 1e-8
    np.testing.assert_allclose(kd.fk(arm, sol.q)[..., :3, 3], np.broadcast_to(wrist[:, None], (5000, 4, 3)),
                               atol=1e-12)


# -- the report's study ----------------------------------------------------------------------------
def test_report_start_and_end_points():
    """Errata 3 and 5: four solutions; the report's branch (q3 > 0, theta1 = atan2(y, x))."""
    robot = kd.rrr()
    for target, expected in (((1.3, 1.3, 1.3), (0.7854, -2.6642, 2.5102)),
                             ((2.0, 2.5, 2.5), (0.8961, -2.0733, 1.8813))):
        sol = kd.ik(robot, target)
        assert sol.reason == "" and sol.reachable and not sol.boundary and not sol.waist_axis
        assert len(sol.solutions) == 4
        np.testing.assert_allclose(kd.fk(robot, sol.q)[:, :3, 3], np.tile(target, (4, 1)), atol=1e-12)
        chosen = [q for label, q in sol.solutions if q[2] > 0 and abs(q[0] - math.atan2(target[1],
                                                                                      target[0])) < 1e-12]
        assert len(chosen) == 1
        np.testing.assert_allclose(chosen[0], expected, atol=5e-5)
        q, valid = sol.branch("front-down")       # that branch is front, elbow down
        np.testing.assert_array_equal(q, chosen[0])
        assert valid
        # the report's theta2 values (pi, -pi/2) miss the target
        wrong = np.array([expected[0], PI if target[0] == 1.3 else -PI / 2, expected[2]])
        assert np.linalg.norm(kd.fk(robot, wrong)[:3, 3] - target) > 0.5


@pytest.mark.parametrize("target", [(0.0, 2.0, 3.0), (2.0, 0.0, 3.0), (0.0, -2.0, 3.0), (-2.0, 0.0, 3.0),
                                    (0.0, 4.0, 1.0)])
def test_targets_with_x_or_y_zero(target):
    """Errata 4: no division by c1 or s1."""
    robot = kd.rrr()
    sol = kd.ik(robot, target)
    assert sol.valid.all() and sol.reason == ""
    np.testing.assert_allclose(kd.fk(robot, sol.q)[:, :3, 3], np.tile(target, (4, 1)), atol=1e-12)
    assert len({tuple(np.round(q, 9)) for q in sol.q}) == 4


# -- degenerate cases --------------------------------------------------------------------------------
def test_stretched_boundary_on_the_report_arm():
    robot = kd.rrr()
    target = kd.fk(robot, [0.4, -0.9, 0.0])[:3, 3]
    sol = kd.ik(robot, target)
    assert sol.reachable and sol.boundary and not sol.waist_axis and sol.valid.all()
    assert "stretched" in sol.reason and "elbow branches coincide" in sol.reason
    np.testing.assert_array_equal(sol.q[0], sol.q[1])   # front-up == front-down
    np.testing.assert_array_equal(sol.q[2], sol.q[3])
    np.testing.assert_allclose(sol.q[0], [0.4, -0.9, 0.0], atol=1e-12)
    assert np.max(sol.error) < 1e-12


def test_folded_boundary_and_the_shoulder_point():
    robot = kd.rrr(1.0, 3.0, 2.0)
    target = kd.fk(robot, [1.0, 0.5, PI])[:3, 3]          # folded: 1 m from the shoulder
    sol = kd.ik(robot, target)
    assert sol.reachable and sol.boundary and sol.valid.all() and "folded" in sol.reason
    np.testing.assert_array_equal(sol.q[0], sol.q[1])
    assert np.max(sol.error) < 1e-12
    # equal lengths folded: the hand is on the shoulder, q1 and q2 both free
    robot = kd.rrr()
    sol = kd.ik(robot, [0.0, 0.0, 1.0], q0=[0.3, -0.2, 0.0])
    assert sol.boundary and sol.waist_axis and sol.valid.all()
    np.testing.assert_allclose(sol.q[:, :2], np.tile([0.3, -0.2], (4, 1)))
    np.testing.assert_allclose(wrapped(sol.q[:, 2] - PI), 0, atol=1e-12)
    assert "q2 is free, set to -0.2" in sol.reason and "q1 is free, set to 0.3" in sol.reason


def test_stretched_and_folded_on_random_family_arms():
    """The extreme reach found by maximising / minimising |p - S| over q3 numerically is flagged."""
    from scipy.optimize import minimize_scalar

    rng = np.random.default_rng(5)
    for convention in ("mdh", "dh"):
        robot = family_arm(rng, convention)
        w, o, _ = axis_lines(robot, np.zeros(3))
        S = shoulder_point(w, o)
        for sign, word in ((-1, "stretched"), (1, "folded")):
            def f(q3, sign=sign, robot=robot, S=S):
                return sign * np.linalg.norm(kd.fk(robot, [0.2, 0.7, q3])[:3, 3] - S)
            grid = np.linspace(-PI, PI, 721)
            q3 = grid[np.argmin([f(x) for x in grid])]
            q3 = minimize_scalar(f, bracket=(q3 - 0.01, q3, q3 + 0.01), tol=1e-12).x
            target = kd.fk(robot, [0.2, 0.7, q3])[:3, 3]
            sol = kd.ik(robot, target)
            assert sol.reachable and sol.boundary and word in sol.reason
            assert np.max(sol.error) <= 1e-9 * reach_scale(robot)
            np.testing.assert_allclose(sol.q[0], sol.q[1], atol=1e-12)


def test_waist_axis():
    robot = kd.rrr()
    sol = kd.ik(robot, [0.0, 0.0, 4.0])
    assert sol.waist_axis and sol.reachable and not sol.boundary and sol.valid.all()
    assert np.all(sol.q[:, 0] == 0.0)
    assert sol.reason.startswith("on the waist axis: q1 is free, set to 0")
    assert np.max(sol.error) < 1e-12
    # q2 = +-60 deg: the two elbow solutions (front and back coincide)
    np.testing.assert_allclose(np.sort(sol.q[:, 1]), [-PI / 3, -PI / 3, PI / 3, PI / 3], atol=1e-12)
    sol = kd.ik(robot, [[0.0, 0.0, 4.0], [1.0, 1.0, 1.0]], q0=[[1.2, 0, 0], [2.5, 0, 0]])
    assert np.all(sol.q[0, :, 0] == 1.2) and sol.waist_axis.tolist() == [True, False]
    assert sol.q[1, 0, 0] == pytest.approx(PI / 4)   # q0 only fills free joints
    assert np.max(sol.error) < 1e-12


def test_waist_axis_of_a_random_arm_with_base():
    rng = np.random.default_rng(8)
    robot = family_arm(rng, "dh")
    w, o, _ = axis_lines(robot, np.zeros(3))
    S = shoulder_point(w, o)
    # no shoulder offset is needed for the axis to be reachable: give this arm none
    links = list(robot.links)
    links[1] = links[1].replace(d=0.0)
    tool = Frame.from_xyz_rpy([0.0, 0.0, 0.0])
    links[2] = links[2].replace(d=0.0)
    robot = Robot(links, convention="dh", tool=tool, base=robot.base)
    w, o, _ = axis_lines(robot, np.zeros(3))
    S = shoulder_point(w, o)
    R = 0.5 * (abs(links[1].a) + abs(links[2].a))
    target = S + R * w[0]
    sol = kd.ik(robot, target, q0=[0.9, 0.0, 0.0])
    assert sol.waist_axis and sol.valid.all() and np.all(sol.q[:, 0] == 0.9)
    assert np.max(sol.error) < 1e-9 * reach_scale(robot)


def test_shoulder_offset_cylinder():
    """With a shoulder offset h the points nearer than |h| to the waist axis are unreachable and the
    cylinder rho = |h| is a boundary where front and back coincide."""
    links = [Link(d=0.5), Link(alpha=PI / 2, d=0.3), Link(a=1.0)]
    robot = Robot(links, tool=Frame.from_xyz_rpy([1.0, 0.0, 0.0]))   # h = 0.3, S = (0, 0, 0.5)
    sol = kd.ik(robot, [0.3, 0.0, 1.0])
    assert sol.reachable and sol.boundary and "cylinder" in sol.reason and sol.valid.all()
    np.testing.assert_allclose(sol.q[0], sol.q[3], atol=1e-12)     # front-up == back-down
    np.testing.assert_allclose(sol.q[1], sol.q[2], atol=1e-12)
    assert np.max(sol.error) < 1e-12
    target = np.array([0.1, 0.1, 1.0])                             # 0.141 m from the axis
    sol = kd.ik(robot, target)
    assert not sol.reachable and not sol.valid.any()
    assert sol.distance == pytest.approx(0.3 - math.hypot(0.1, 0.1), abs=1e-12)
    assert sol.distance == pytest.approx(min_distance_to_workspace(robot, target), abs=1e-7)
    assert sol.reason.startswith(f"out of reach by {sol.distance:.4g} m")
    assert "cylinder" in sol.reason
    np.testing.assert_allclose(sol.error, sol.distance, atol=1e-12)


@pytest.mark.parametrize("target", [(0.0, 0.0, 9.0), (5.0, 4.0, 3.0), (-7.0, 0.0, 1.0), (0.0, 0.0, -6.0)])
def test_out_of_reach_by_how_much(target):
    robot = kd.rrr()
    sol = kd.ik(robot, target)
    expected = np.linalg.norm(np.asarray(target) - [0, 0, 1]) - 6.0
    assert not sol.reachable and not sol.valid.any() and not sol.boundary
    assert sol.distance == pytest.approx(expected, abs=1e-12)
    assert sol.reason.startswith(f"out of reach by {expected:.4g} m")
    assert "stretched" in sol.reason
    assert sol.distance == pytest.approx(min_distance_to_workspace(robot, np.asarray(target)), abs=1e-7)
    # the invalid slots hold the arm stretched toward the target: they reach the nearest point
    np.testing.assert_allclose(sol.error, expected, atol=1e-12)
    assert np.all(np.isfinite(sol.q))


def test_out_of_reach_inside_the_folded_arm():
    robot = kd.rrr(1.0, 3.0, 2.0)                  # hand at least 1 m from the shoulder
    target = np.array([0.2, 0.3, 1.4])
    sol = kd.ik(robot, target)
    expected = 1.0 - np.linalg.norm(target - [0, 0, 1])
    assert not sol.reachable and sol.distance == pytest.approx(expected, abs=1e-12)
    assert "folded" in sol.reason
    assert sol.distance == pytest.approx(min_distance_to_workspace(robot, target), abs=1e-7)
    np.testing.assert_allclose(sol.error, expected, atol=1e-12)


def test_out_of_reach_on_random_family_arms_matches_a_numeric_oracle():
    rng = np.random.default_rng(21)
    checked = 0
    for convention in ("mdh", "dh"):
        robot = family_arm(rng, convention)
        w, o, _ = axis_lines(robot, np.zeros(3))
        S = shoulder_point(w, o)
        for scale in (1.3, 0.02):            # beyond the stretched arm; next to the shoulder
            d = rng.normal(size=3)
            target = S + scale * robot.reach * d / np.linalg.norm(d)
            sol = kd.ik(robot, target)
            oracle = min_distance_to_workspace(robot, target)
            if oracle < 1e-9:
                continue                      # this direction happened to be reachable
            assert not sol.reachable
            assert sol.distance == pytest.approx(oracle, abs=1e-7)
            np.testing.assert_allclose(sol.error, sol.distance, atol=1e-9)
            checked += 1
    assert checked >= 3


def test_near_boundary_tolerance_is_relative_to_the_arm():
    robot = kd.rrr()
    direction = np.array([0.6, 0.0, 0.8])
    S = np.array([0.0, 0.0, 1.0])
    just_out = kd.ik(robot, S + (6.0 + 1e-13) * direction)     # rounding-level: on the boundary
    assert just_out.reachable and just_out.boundary and np.max(just_out.error) < 1e-12
    out = kd.ik(robot, S + (6.0 + 1e-6) * direction)            # a micrometre: out of reach
    assert not out.reachable and out.distance == pytest.approx(1e-6, rel=1e-6)
    inside = kd.ik(robot, S + (6.0 - 1e-6) * direction)         # a micrometre inside: 4 solutions
    assert inside.reachable and not inside.boundary
    assert np.max(np.abs(inside.q[0] - inside.q[1])) > 1e-4
    assert np.max(inside.error) < 1e-12


# -- batches, helpers, display ---------------------------------------------------------------------
def test_batch_equals_loop_including_special_targets():
    robot = kd.rrr()
    targets = np.array([[1.3, 1.3, 1.3], [0, 0, 4], [0, 0, 9], [0, 0, 7], [2, 0, 3], [0, 0, 1],
                        [6, 0, 1]]).reshape(7, 1, 3)
    batch = kd.ik(robot, targets)
    assert batch.q.shape == (7, 1, 4, 3) and batch.reason.shape == (7, 1)
    for i in range(7):
        one = kd.ik(robot, targets[i, 0])
        np.testing.assert_allclose(batch.q[i, 0], one.q, atol=1e-15)
        assert batch.valid[i, 0].tolist() == one.valid.tolist()
        assert batch.reason[i, 0] == one.reason
        assert bool(batch.boundary[i, 0]) == bool(one.boundary)


def test_branch_nearest_solutions_within_limits():
    robot = kd.rrr()
    rng = np.random.default_rng(2)
    q = rng.uniform(-PI, PI, (50, 3))
    sol = kd.ik(robot, kd.fk(robot, q)[:, :3, 3])
    near, valid = sol.nearest(q)
    assert valid.all()
    np.testing.assert_allclose(wrapped(near - q), 0, atol=1e-9)
    # nearest to something 2 pi away, unwrapped, stays continuous with the reference
    near2, _ = sol.nearest(q + 2 * PI, unwrap=True)
    np.testing.assert_allclose(near2, q + 2 * PI, atol=1e-9)
    qb, vb = sol.branch("back-up")
    np.testing.assert_array_equal(qb, sol.q[:, 2])
    assert vb.shape == (50,)
    with pytest.raises(ValueError, match="label must be one of"):
        sol.branch("left")
    with pytest.raises(ValueError, match="single target"):
        _ = sol.solutions
    only = kd.ik(robot, [1.3, 1.3, 1.3], branch="front-down")
    assert only.branches == ("front-down",) and only.q.shape == (1, 3)
    # limits: joint 2 of the PUMA spans [-45, 225] deg, beyond pi: +-2 pi equivalents are used
    puma = kd.puma560()
    arm = Robot(puma.links[:3], convention="dh", tool=Frame.from_xyz_rpy([0.0, 0.0, 0.4318]))
    qt = np.radians([20.0, 200.0, -30.0])
    s = kd.ik(arm, kd.fk(arm, qt)[:3, 3])
    lim = arm.joint_limits
    inside = [qq for _, qq in s.solutions]
    assert all(np.all((qq >= lim[:, 0]) & (qq <= lim[:, 1])) for qq in inside)
    assert any(np.allclose(qq, qt, atol=1e-9) for qq in inside)    # 200 deg kept (not -160)
    assert np.max(s.error[s.valid]) < 1e-12
    tight = Robot([lk.replace(limits=(-0.1, 0.1)) for lk in robot.links], tool=robot.tool)
    s = kd.ik(robot, [1.3, 1.3, 1.3]).with_limits(tight)
    assert not s.valid.any() and s.reachable and "no solution within the joint limits" in s.reason


def test_result_is_immutable_and_prints_a_table():
    sol = kd.ik(kd.rrr(), [1.3, 1.3, 1.3])
    with pytest.raises(AttributeError):
        sol.q = None
    with pytest.raises(ValueError):
        sol.q[0, 0] = 1.0
    text = str(sol)
    assert all(b in text for b in BRANCHES) and "-2.6642" in text and "2.5102" in text
    assert repr(sol) == "<IKSolutions: " + text.splitlines()[0] + ">"   # one line, no arrays
    far = str(kd.ik(kd.rrr(), [0, 0, 9]))
    assert "reason: out of reach by 2 m" in far and " no" in far
    assert "3 targets" in str(kd.ik(kd.rrr(), np.ones((3, 3))))


# -- bad input --------------------------------------------------------------------------------------
@pytest.mark.parametrize("target, match", [
    ([1.0, np.nan, 1.0], "target must be finite"),
    ([1.0, 2.0], r"target must be a position of shape \(\.\.\., 3\).*got shape \(2,\)"),
    (np.ones((2, 5)), "got shape"),
    ("abc", "target must be"),
    (np.diag([1.0, 2.0, 1.0, 1.0]), "rigid transform"),
])
def test_bad_targets(target, match):
    with pytest.raises(ValueError, match=match):
        kd.ik(kd.rrr(), target)


def test_bad_options_and_non_family_arms():
    robot = kd.rrr()
    with pytest.raises(ValueError, match="method must be one of"):
        kd.ik(robot, [1, 1, 1], method="closed")
    with pytest.raises(ValueError, match="branch must be one of"):
        kd.ik(robot, [1, 1, 1], branch="up")
    with pytest.raises(ValueError, match=r"q0 must have shape \(\.\.\., 3\)"):
        kd.ik(robot, [1, 1, 1], q0=[1, 2])
    with pytest.raises(ValueError, match="q0 must be finite"):
        kd.ik(robot, [1, 1, 1], q0=[1, np.nan, 2])
    with pytest.raises(ValueError, match="broadcasting against"):
        kd.ik(robot, np.ones((4, 3)), q0=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="broadcasting against"):  # q0 may not enlarge the targets' batch
        kd.ik(robot, np.ones((1, 3)), q0=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="tool poses needs 6 revolute joints.*this arm has 2 joints"):
        kd.ik(kd.planar_2r(), np.eye(4), method="analytic")
    with pytest.raises(ValueError, match="this arm has 6 joints"):
        kd.ik(kd.puma560(), [0.3, 0.2, 0.5], method="analytic")
    with pytest.raises(ValueError, match="this arm has 2 joints"):
        kd.ik(kd.planar_2r(), [0.3, 0.2, 0.0], method="analytic")
    bent = Robot([Link(d=1), Link(alpha=1.2), Link(a=1.0)], tool=Frame.from_xyz_rpy([1.0, 0, 0]))
    with pytest.raises(ValueError, match="axes 1 and 2 are at 68.75"):
        kd.ik(bent, [1, 1, 1], method="analytic")
    apart = Robot([Link(d=1), Link(alpha=PI / 2, a=0.2), Link(a=1.0)], tool=Frame.from_xyz_rpy([1.0, 0, 0]))
    with pytest.raises(ValueError, match="do not meet"):
        kd.ik(apart, [1, 1, 1], method="analytic")
    skew = Robot([Link(d=1), Link(alpha=PI / 2), Link(a=1.0, alpha=0.3)],
                 tool=Frame.from_xyz_rpy([1.0, 0, 0]))
    with pytest.raises(ValueError, match="not parallel"):
        kd.ik(skew, [1, 1, 1], method="analytic")
    on_axis = Robot([Link(d=1), Link(alpha=PI / 2), Link(a=1.0)], tool=Frame.from_xyz_rpy([0, 0, 0.5]))
    with pytest.raises(ValueError, match="lies on axis 3"):
        kd.ik(on_axis, [1, 1, 1], method="analytic")
    prism = Robot([Link(d=1), Link(alpha=PI / 2), Link(a=1.0, joint="prismatic")])
    with pytest.raises(ValueError, match="revolute, revolute, prismatic"):
        kd.ik(prism, [1, 1, 1], method="analytic")
    # method="auto" falls back to the numeric solver for these
    assert kd.ik(bent, kd.fk(bent, [0.1, 0.2, 0.3])[:3, 3]).method == "numeric"


# -- property tests --------------------------------------------------------------------------------
angles = st.floats(-PI, PI, allow_nan=False)


@settings(max_examples=150, deadline=None)
@given(st.tuples(angles, angles, angles), st.sampled_from(ARMS), st.booleans())
def test_property_round_trip(q, arm, single):
    rng = np.random.default_rng(1000 + arm[1])
    robot = family_arm(rng, arm[0])
    target = kd.fk(robot, q)[:3, 3]
    sol = kd.ik(robot, target if single else target[None], q0=q)
    qs, err = (sol.q, sol.error) if single else (sol.q[0], sol.error[0])
    assert np.all(sol.reachable) and np.all(sol.valid)
    assert np.max(err) <= 1e-9 * reach_scale(robot)
    assert np.max(wrapped(qs - np.asarray(q)), -1).min() < 1e-4
    assert np.all((qs > -PI) & (qs <= PI))


@settings(max_examples=100, deadline=None)
@given(st.floats(0.2, 3.0), st.floats(0.2, 3.0), st.floats(0.2, 3.0), st.tuples(angles, angles, angles))
def test_property_report_arm_lengths(L1, L2, L3, q):
    robot = kd.rrr(L1, L2, L3)
    target = kd.fk(robot, q)[:3, 3]
    sol = kd.ik(robot, target, q0=q)        # q0 fills q1 (and q2) where they are free
    assert sol.reachable and sol.valid.all()
    assert np.max(sol.error) <= 1e-9 * (L1 + L2 + L3)
    assert np.max(wrapped(sol.q - np.asarray(q)), -1).min() < 1e-4


def test_a_slot_with_non_finite_angles_or_residual_is_never_valid():
    from kinedyn.kinematics.forward import tool_position
    from kinedyn.kinematics.inverse_result import IKSolutions, finite_valid

    robot = kd.rrr()
    good = kd.ik(robot, tool_position(robot, [0.3, 1.0, 0.5]))
    assert good.valid.all() and good.branches == BRANCHES
    q = good.q.copy()
    q[0, 1], q[2, 0] = np.nan, np.inf  # what an overflow inside the maths would leave
    bad = IKSolutions(q=q, valid=good.valid, branches=good.branches, reachable=good.reachable,
                      boundary=good.boundary, waist_axis=good.waist_axis, method=good.method,
                      target=good.target, robot=robot, diag=good._diag)
    assert bad.valid.tolist() == [False, True, False, True]
    assert not np.isfinite(bad.error[[0, 2]]).any() and np.all(bad.error[[1, 3]] < 1e-9)
    assert [lab for lab, _ in bad.solutions] == ["front-down", "back-down"]
    assert bad.with_limits(robot).valid.tolist() == [False, True, False, True]
    assert finite_valid([True] * 4, np.zeros((4, 3)), [0.0, np.inf, np.nan, -np.inf]).tolist() == \
        [True, False, False, False]
    assert finite_valid(np.ones((2, 1), bool), np.array([[[0.0, np.nan]], [[1.0, 2.0]]])).tolist() == \
        [[False], [True]]
