"""Closed-form IK for tool poses of 6-joint arms with a spherical wrist (the PUMA 560 and random arms).

Every solution is checked by forward kinematics (position and orientation), the pose's own joint
vector must be among the eight, and the eight must be the set the numeric solver finds.
"""

import math

import numpy as np
import pytest
from test_ik import family_arm, wrapped

import kinedyn as kd
from kinedyn import Frame, Link, Robot

PI = math.pi
LABELS = tuple(f"{a}-{w}" for a in ("front-up", "front-down", "back-up", "back-down") for w in ("noflip", "flip"))


def wrist_arm(rng, convention, right_angles=True):
    """A random waist-shoulder-elbow arm with a spherical wrist: random lengths, offsets, base and tool;
    the wrist's twists right angles (the usual wrist) or any."""
    arm = family_arm(rng, convention)
    u = rng.uniform

    def twist():
        return rng.choice([-1.0, 1.0]) * (PI / 2 if right_angles else u(0.4, 2.7))

    if convention == "mdh":  # axes 4, 5, 6 all through frame 4's origin: a5 = d5 = a6 = d6 = 0
        wrist = [Link(alpha=twist(), a=u(-0.3, 0.3), d=u(0.2, 1.0), offset=u(-PI, PI)),
                 Link(alpha=twist(), offset=u(-PI, PI)), Link(alpha=twist(), offset=u(-PI, PI))]
    else:  # axes 4, 5, 6 through frame 4's origin: a4 = 0, a5 = d5 = 0
        wrist = [Link(alpha=twist(), d=u(0.2, 1.0), offset=u(-PI, PI)), Link(alpha=twist(), offset=u(-PI, PI)),
                 Link(alpha=u(-PI, PI), a=u(-0.2, 0.2), d=u(0.0, 0.3), offset=u(-PI, PI))]
    tool = Frame.from_xyz_rpy(u(-0.2, 0.2, 3), u(-PI, PI, 3))
    return Robot(list(arm.links) + wrist, convention=convention, tool=tool, base=arm.base, name="wrist arm")


def check_round_trip(robot, q, sol):
    T = kd.fk(robot, q)
    F = kd.fk(robot, sol.q)  # independent check of every slot
    ok = sol.reaches
    np.testing.assert_allclose(F[..., :3, 3][ok], np.broadcast_to(T[..., None, :3, 3], F[..., :3, 3].shape)[ok],
                               atol=1e-9 * robot.reach)
    np.testing.assert_allclose(F[..., :3, :3][ok], np.broadcast_to(T[..., None, :3, :3], F[..., :3, :3].shape)[ok],
                               atol=1e-9)
    d = wrapped(sol.q - q[..., None, :]).max(-1)
    return d.min(-1)  # how far the nearest slot is from the pose's own joint vector


def test_puma_eight_solutions_by_forward_kinematics(rng):
    robot = kd.puma560()
    q = rng.uniform(-PI, PI, (5000, 6))
    q = q[np.abs(np.sin(q[:, 4])) > 0.05]  # away from the wrist singularity q5 = 0
    sol = kd.ik(robot, kd.fk(robot, q))
    assert sol.method == "analytic" and sol.branches == LABELS
    assert sol.reaches.all() and sol.reachable.all()
    assert np.max(check_round_trip(robot, q, sol)) < 1e-7  # the pose's own q is one of the eight
    assert sol.error[sol.reaches].max() < 1e-10 and sol.orientation_error[sol.reaches].max() < 1e-10
    # the eight are distinct, and noflip / flip are the wrist's two ways: q5 of opposite sign
    q5 = sol.q[..., 4]
    assert np.all(np.sign(q5[:, 0::2]) == -np.sign(q5[:, 1::2]))


def test_puma_solutions_are_the_numeric_solvers(rng):
    robot = kd.puma560()
    q = rng.uniform(-PI, PI, (400, 6))
    q = q[kd.kinematics.singular_values(robot, q)[..., -1] > 0.05][:6]  # well away from singular poses
    assert len(q) == 6
    T = kd.fk(robot, q)
    closed = kd.ik(robot, T)
    numeric = kd.ik(robot, T, method="numeric", n_starts=48)
    for k in range(q.shape[0]):
        found = numeric.q[k][numeric.reaches[k]]
        assert len(found) == 8
        for s in closed.q[k]:  # each closed-form solution is one the numeric solver found, and back
            assert wrapped(found - s).max(-1).min() < 1e-6
        for s in found:
            assert wrapped(closed.q[k] - s).max(-1).min() < 1e-6


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_random_wrist_arms_round_trip(rng, convention):
    for _ in range(20):
        robot = wrist_arm(rng, convention)
        q = rng.uniform(-PI, PI, (200, 6))
        sol = kd.ik(robot, kd.fk(robot, q))
        assert sol.method == "analytic"
        near = check_round_trip(robot, q, sol)
        assert np.median(near) < 1e-9 and np.mean(near < 1e-6) > 0.97  # misses only near singular poses
        assert sol.reaches.mean() > 0.99
        for k in range(5):  # one pose at a time (a separate path in plain floats): the same answers
            one = kd.ik(robot, kd.fk(robot, q[k]))
            np.testing.assert_allclose(one.q, sol.q[k], atol=1e-9)
            np.testing.assert_array_equal(one.reaches, sol.reaches[k])


def test_a_wrist_with_other_twists_says_which_orientations_it_cannot_reach(rng):
    robot = wrist_arm(rng, "mdh", right_angles=False)
    q = rng.uniform(-PI, PI, (300, 6))
    sol = kd.ik(robot, kd.fk(robot, q))
    assert np.median(check_round_trip(robot, q, sol)) < 1e-9
    T = kd.fk(robot, q[0])
    R = T[:3, :3] @ np.diag([1.0, -1.0, -1.0])  # the tool turned upside down about its x axis
    other = kd.ik(robot, np.block([[R, T[:3, 3:]], [np.zeros((1, 3)), np.ones((1, 1))]]))
    if not other.reaches.any():  # this wrist cannot point there: said so, never NaN
        assert "the wrist cannot turn to this orientation" in other.reason
    assert np.all(np.isfinite(other.q))


def test_wrist_singularity_is_flagged_and_still_exact():
    robot = kd.puma560()
    q = np.array([0.3, -0.6, 0.4, 0.7, 0.0, -0.2])  # q5 = 0: axes 4 and 6 in line
    T = kd.fk(robot, q)
    sol = kd.ik(robot, T, q0=[0, 0, 0, 0.25, 0, 0])
    assert "wrist singular" in sol.reason and "q4 set to 0.25" in sol.reason
    F = kd.fk(robot, sol.q[sol.reaches])
    np.testing.assert_allclose(F, np.broadcast_to(T, F.shape), atol=1e-9)
    # the arm branch of the pose has its wrist singular: there the free q4 takes q0's value and flip
    # and noflip coincide (the other branches put frame 3 elsewhere, their wrists are not singular)
    own = int(np.argmin(wrapped(sol.q[:, :3] - q[:3]).max(-1)))
    pair = sol.q[own // 2 * 2: own // 2 * 2 + 2]
    np.testing.assert_allclose(pair[:, 3], 0.25, atol=1e-12)
    np.testing.assert_allclose(pair[0], pair[1], atol=1e-9)


def test_branch_selection_and_arms_outside_the_family(rng):
    robot = kd.puma560()
    T = kd.fk(robot, [0.2, -0.5, 0.3, 0.4, 0.6, -0.7])
    one = kd.ik(robot, T, branch="front-down-flip")
    assert one.branches == ("front-down-flip",) and one.q.shape == (1, 6)
    full = kd.ik(robot, T)
    np.testing.assert_allclose(one.q[0], full.branch("front-down-flip")[0], atol=1e-12)
    with pytest.raises(ValueError, match="branch must be one of"):
        kd.ik(robot, T, branch="front-down")
    # an offset between axes 5 and 6: no spherical wrist, so "auto" solves numerically
    links = [Link(alpha=lk.alpha, a=lk.a, d=lk.d) for lk in robot.links]
    links[4] = Link(alpha=links[4].alpha, a=0.05)
    bent = Robot(links, convention="dh", name="bent wrist")
    assert kd.ik(bent, kd.fk(bent, np.zeros(6))).method == "numeric"
    with pytest.raises(ValueError, match="axes 4, 5 and 6 do not meet in one point"):
        kd.ik(bent, kd.fk(bent, np.zeros(6)), method="analytic")
    with pytest.raises(ValueError, match="has 2 joints"):
        kd.ik(kd.planar_2r(), np.eye(4), method="analytic")


def test_unreachable_wrist_centre_is_reported():
    robot = kd.puma560()
    T = np.eye(4)
    T[:3, 3] = [3.0, 0.0, 0.5]
    sol = kd.ik(robot, T)
    assert not sol.reaches.any() and not sol.reachable
    assert "the wrist centre is out of reach" in sol.reason and np.all(np.isfinite(sol.q))


def test_puma_labels_are_the_robotics_toolbox_configurations():
    """Literal answers of the Robotics Toolbox's Puma560().ikine_a for one pose (front = r, back = l,
    noflip = n, flip = f), against kinedyn's labelled slots."""
    q = np.array([0.3, 0.5, 0.2, 0.5, 0.7, -0.4])
    rtb = {  # config: ikine_a(SE3(fk(q)), config=...).q, Robotics Toolbox 1.5.0
        "run": [0.3, 2.225105576978, 3.035548486286, -2.709987834066, -2.311038767546, -2.844620713493],
        "ruf": [0.3, 2.225105576978, 3.035548486286, 0.431604819524, 2.311038767546, 0.296971940097],
        "rdn": [0.3, 0.5, 0.2, -2.64159265359, -0.7, 2.74159265359],
        "lun": [1.618657602967, 0.916487076612, 0.2, 1.612488020226, -0.960608597617, -2.050028793432],
        "ldf": [1.618657602967, 2.64159265359, 3.035548486286, -0.969895277048, 1.691468736562, -0.58040686269],
    }
    names = {"r": "front", "l": "back", "u": "up", "d": "down", "n": "noflip", "f": "flip"}
    sol = kd.ik(kd.puma560(), kd.fk(kd.puma560(), q))
    for cfg, ref in rtb.items():
        label = "-".join(names[c] for c in cfg)
        got, _ = sol.branch(label)      # the Toolbox ignores the joint limits: compare what reaches
        ok = sol.reaches[sol.branches.index(label)]
        assert ok and wrapped(got - np.array(ref)).max() < 1e-9, (label, got, ref)


@pytest.mark.parametrize("eps", [1e-12, 1e-10, 1e-8, 5e-8, 1e-7, 3e-7, 1e-6])
def test_next_to_the_wrist_singularity_the_answers_stay_exact(eps):
    """q5 a hair from 0 (axes 4 and 6 nearly in line): still every slot exact to rounding, one pose
    at a time and batched (q5 from atan2, not from an arccos that would lose half the digits)."""
    robot = kd.puma560()
    q = np.array([0.3, -0.5, 0.4, 0.7, eps, -0.2])
    T = kd.fk(robot, q)
    for sol in (kd.ik(robot, T), kd.ik(robot, T[None])):
        assert sol.reaches.all()
        assert sol.orientation_error.max() < 1e-12 and sol.error.max() < 1e-12
    own = kd.ik(robot, T).q
    # the pose's own q is among them, up to how q4 and q6 share their common turn (ill-conditioned
    # as 1/q5 next to the singularity: only q4 + q6 is well defined there)
    sums = np.column_stack([own[:, [0, 1, 2, 4]], own[:, 3] + own[:, 5]])
    ref = np.array([*q[[0, 1, 2, 4]], q[3] + q[5]])
    assert wrapped(sums - ref).max(-1).min() < 1e-9


def test_a_solution_exactly_on_a_joint_limit_is_kept():
    robot = kd.puma560()
    lim = robot.joint_limits
    for j, side in ((4, 1), (1, 1), (2, 0)):  # q5 at its upper limit, q2 at its upper, q3 at its lower
        q = np.array([0.2, 0.8, -1.0, 0.3, 1.2, -0.4])
        q[j] = lim[j, side]
        sol = kd.ik(robot, kd.fk(robot, q))
        own = int(np.argmin(wrapped(sol.q - q).max(-1)))
        assert wrapped(sol.q[own] - q).max() < 1e-9 and sol.reaches[own], (j, sol.q[own] - q)
