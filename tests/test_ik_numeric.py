"""Numeric IK (multi-start Levenberg-Marquardt): 6-D poses on random 6R arms and the PUMA 560,
position targets on redundant and prismatic arms, honest failures, agreement with the closed form."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from robots import random_robot

import kinedyn as kd
from kinedyn import Frame, Link, Robot
from kinedyn.kinematics import singular_values
from kinedyn.kinematics.inverse_lm import rotation_vector
from kinedyn.kinematics.inverse_numeric import later_starts

PI = math.pi


def wrapped(d):
    return np.abs((np.asarray(d) + PI) % (2 * PI) - PI)


def rotation_angle(Ra, Rb):
    """Angle (rad) between rotations from the chord |Ra - Rb|_F = 2 sqrt(2) sin(angle / 2)
    (independent of the solver's log map, accurate for small angles)."""
    chord = np.linalg.norm(Ra - Rb, axis=(-2, -1))
    return 2 * np.arcsin(np.clip(chord / (2 * math.sqrt(2)), 0, 1))


def check_pose_solutions(robot, sol, T):
    """Every valid slot reaches the pose to 1e-9 (of the arm's size; rad), checked with fk."""
    size = robot.reach
    Ts = kd.fk(robot, sol.q)
    perr = np.linalg.norm(Ts[..., :3, 3] - T[..., None, :3, 3], axis=-1)
    oerr = rotation_angle(Ts[..., :3, :3], T[..., None, :3, :3])
    assert np.all(perr[sol.reaches] <= 1e-9 * size)
    assert np.all(oerr[sol.reaches] <= 1e-9)
    np.testing.assert_allclose(sol.error, perr, atol=1e-14)
    np.testing.assert_allclose(sol.orientation_error, oerr, atol=1e-7)
    # valid slots are distinct solutions
    for idx in np.ndindex(sol.reaches.shape[:-1]):
        qs = sol.q[idx][sol.reaches[idx]]
        for i in range(len(qs)):
            for j in range(i):
                assert np.max(wrapped(qs[i] - qs[j])) > 1e-6


def test_pose_targets_on_random_6r_arms():
    rng = np.random.default_rng(42)
    for convention in ("mdh", "dh"):
        for _ in range(2):
            robot = random_robot(rng, 6, convention, prismatic=False, inertia=False, base=True)
            q = rng.uniform(-PI, PI, (12, 6))
            T = kd.fk(robot, q)
            sol = kd.ik(robot, T)
            assert sol.method == "numeric" and sol.q.shape[:2] == (12, len(sol.branches))
            assert np.all(sol.reachable) and np.all(sol.reason == "")
            check_pose_solutions(robot, sol, T)


def test_pose_targets_on_the_puma560():
    robot = kd.puma560()
    rng = np.random.default_rng(4)
    q = rng.uniform(-PI, PI, (15, 6))
    T = kd.fk(robot, q)
    sol = kd.ik(robot, T)
    assert np.all(sol.reachable)
    check_pose_solutions(robot, sol, T)
    # the PUMA has at most 8 pose solutions (2 shoulder x 2 elbow x 2 wrist)
    assert sol.reaches.sum(-1).max() <= 8
    assert np.mean(sol.reaches.sum(-1)) >= 5
    # the wrist flip: (q4 + pi, -q5, q6 + pi) of a solution is one too; found ones pair up
    one = kd.ik(robot, T[0], n_starts=48)
    qs = list(one.q[one.reaches])     # every solution of the geometry (the limits leave fewer)
    assert len(qs) == 8
    for qa in qs:
        flip = qa + [0, 0, 0, PI, 0, PI]
        flip[4] = -qa[4]
        assert min(np.max(wrapped(flip - qb)) for qb in qs) < 1e-6


def test_puma560_single_call_with_q0_finds_the_nearby_solution_first():
    robot = kd.puma560()
    q = np.array([0.3, 0.5, -0.4, 0.2, 0.6, -0.1])
    sol = kd.ik(robot, kd.fk(robot, q), q0=q + 0.05, method="numeric")  # (auto: the closed form)
    assert sol.reaches[0]
    np.testing.assert_allclose(wrapped(sol.q[0] - q), 0, atol=1e-8)
    near, ok = sol.nearest(q)
    assert ok and np.allclose(wrapped(near - q), 0, atol=1e-8)
    assert "solution 1" in str(sol) and "(pose)" in str(sol)


def test_position_targets_on_a_4_joint_arm():
    rng = np.random.default_rng(9)
    robot = random_robot(rng, 4, "mdh", prismatic=False, inertia=False)
    q = rng.uniform(-PI, PI, (20, 4))
    p = kd.fk(robot, q)[:, :3, 3]
    sol = kd.ik(robot, p)
    assert sol.method == "numeric" and np.all(sol.reachable)
    err = np.linalg.norm(kd.fk(robot, sol.q)[..., :3, 3] - p[:, None], axis=-1)
    assert np.all(err[sol.reaches] <= 1e-9 * robot.reach)
    assert sol.orientation_error is None and sol.distance is None


def test_position_targets_on_a_prismatic_arm():
    rng = np.random.default_rng(10)
    for convention in ("mdh", "dh"):
        robot = random_robot(rng, 4, convention, prismatic=True, inertia=False)
        assert not robot.revolute.all()
        q = rng.uniform(-1, 1, (15, 4))
        p = kd.fk(robot, q)[:, :3, 3]
        sol = kd.ik(robot, p)
        assert np.all(sol.reachable)
        err = np.linalg.norm(kd.fk(robot, sol.q)[..., :3, 3] - p[:, None], axis=-1)
        assert np.all(err[sol.reaches] <= 1e-9 * robot.reach)
        # prismatic joints are not wrapped
        assert np.all(np.isfinite(sol.q))


def test_cartesian_gantry_has_one_solution():
    """Three orthogonal prismatic joints: the solution is unique and equals the target offsets."""
    links = [Link(joint="prismatic"), Link(alpha=-PI / 2, theta=PI / 2, joint="prismatic"),
             Link(alpha=-PI / 2, joint="prismatic")]
    robot = Robot(links, tool=Frame.from_xyz_rpy([0.1, 0.0, 0.0]))
    q = np.array([0.4, -1.3, 2.2])
    J = kd.jacobian(robot, q)[:3]
    np.testing.assert_allclose(np.abs(J.T @ J), np.eye(3), atol=1e-12)   # orthogonal axes
    sol = kd.ik(robot, kd.fk(robot, q)[:3, 3])
    assert sol.branches == ("solution 1",) and sol.reaches.all()
    np.testing.assert_allclose(sol.q[0], q, atol=1e-9)


def test_unreachable_targets_are_reported_never_a_false_success():
    robot = kd.puma560()
    T = kd.fk(robot, np.zeros(6))
    T[:3, 3] = [3.0, 0.0, 0.5]                          # beyond the arm's reach
    sol = kd.ik(robot, T, method="numeric")
    assert not sol.reachable and not sol.reaches.any()
    assert "no solution found" in sol.reason and "best position residual" in sol.reason
    assert np.all(np.isfinite(sol.q)) and np.all(sol.error > 1.0)
    # the reason quotes the starts of all rounds, not the first round's
    s = sol.search
    assert s.rounds >= 2 and s.starts > 28
    assert f"from {s.starts} starts in {s.rounds} rounds (at most 100 iterations each)" in sol.reason
    # a position target beyond the sum of the link lengths: provably out of reach
    arm = random_robot(np.random.default_rng(1), 4, prismatic=False, inertia=False)
    far = arm.T_world_base[:3, 3] + [0.0, 0.0, arm.reach + 0.5]
    sol = kd.ik(arm, far)
    assert not sol.reachable and not sol.reaches.any()
    assert sol.reason.startswith("out of reach by at least 0.5 m")
    # the folded hole of a family arm, solved numerically: not found, says so
    sol = kd.ik(kd.rrr(1.0, 3.0, 2.0), [0.2, 0.1, 1.3], method="numeric")
    assert not sol.reachable and not sol.reaches.any() and "no solution found" in sol.reason
    assert np.min(sol.error) > 0.5                      # 1 m - 0.37 m from the shoulder


def test_numeric_matches_the_closed_form_on_a_family_arm():
    robot = kd.rrr()
    rng = np.random.default_rng(12)
    q = rng.uniform(-PI, PI, (10, 3))
    p = kd.fk(robot, q)[:, :3, 3]
    closed = kd.ik(robot, p)
    numeric = kd.ik(robot, p, method="numeric", n_starts=24)
    assert closed.method == "analytic" and numeric.method == "numeric"
    assert numeric.q.shape[-2] == 4 and np.all(numeric.reaches.sum(-1) == 4)
    for i in range(10):
        for qn in numeric.q[i][numeric.reaches[i]]:
            assert np.min(np.max(wrapped(closed.q[i] - qn), -1)) < 1e-7


def test_deterministic_and_batch_equals_loop():
    rng = np.random.default_rng(13)
    robot = random_robot(rng, 6, prismatic=False, inertia=False)
    T = kd.fk(robot, rng.uniform(-PI, PI, (3, 6)))
    a = kd.ik(robot, T, seed=5)
    b = kd.ik(robot, T, seed=5)
    np.testing.assert_array_equal(a.q, b.q)
    for i in range(3):
        one = kd.ik(robot, T[i], seed=5)
        k = len(one.branches)
        np.testing.assert_array_equal(one.q, a.q[i, :k])
        np.testing.assert_array_equal(one.reaches, a.reaches[i, :k])
        assert not a.reaches[i, k:].any()


def test_a_batch_in_chunks_gives_the_same_answers(monkeypatch):
    """Targets are searched in chunks of CHUNK // n_starts; chunk boundaries change nothing."""
    import kinedyn._batch as batch

    robot = kd.puma560()
    T = kd.fk(robot, np.random.default_rng(14).uniform(-PI, PI, (7, 6)))
    whole = kd.ik(robot, T, method="numeric", n_starts=8)
    monkeypatch.setattr(batch, "CHUNK", 24)          # 3 targets a chunk
    parts = kd.ik(robot, T, method="numeric", n_starts=8)
    np.testing.assert_array_equal(parts.q, whole.q)
    np.testing.assert_array_equal(parts.reaches, whole.reaches)
    np.testing.assert_array_equal(parts.search.starts, whole.search.starts)
    assert list(parts.note) == list(whole.note)


def test_numeric_options_are_validated():
    robot = kd.puma560()
    T = kd.fk(robot, np.zeros(6))
    for kw, match in (({"tol": -1.0}, "tol must be positive"), ({"max_iter": 0}, "max_iter must be"),
                      ({"n_starts": 2.5}, "n_starts must be a positive integer"),
                      ({"seed": "x"}, "seed must be an integer"),
                      ({"branch": "front-up"}, "branch labels exist only")):
        with pytest.raises(ValueError, match=match):
            kd.ik(robot, T, **{"method": "numeric"} | kw)
    with pytest.raises(ValueError, match="rigid transform"):
        kd.ik(robot, T * 2)


def test_rotation_vector_against_the_trace_angle():
    rng = np.random.default_rng(0)
    axes = rng.normal(size=(500, 3))
    axes /= np.linalg.norm(axes, axis=-1, keepdims=True)
    angles = np.concatenate([rng.uniform(0, PI, 497), [0.0, PI - 1e-9, PI]])
    K = np.zeros((500, 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -axes[:, 2], axes[:, 1], -axes[:, 0]
    K -= np.swapaxes(K, -1, -2)
    R = np.eye(3) + np.sin(angles)[:, None, None] * K + (1 - np.cos(angles))[:, None, None] * K @ K
    v = rotation_vector(R)
    np.testing.assert_allclose(np.linalg.norm(v, axis=-1), angles, atol=1e-8)
    ok = angles < PI - 1e-6                                # at pi the axis sign is a free choice
    np.testing.assert_allclose(v[ok], axes[ok] * angles[ok, None], atol=1e-8)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000))
def test_property_pose_round_trip_on_the_puma(seed):
    rng = np.random.default_rng(seed)
    robot = kd.puma560()
    q = rng.uniform(-PI, PI, 6)
    T = kd.fk(robot, q)
    sol = kd.ik(robot, T, n_starts=8, q0=q + rng.normal(scale=0.1, size=6))
    if not sol.reachable:
        # only allowed next to a singularity (slow, fold-shaped valleys), and then it is close
        assert singular_values(robot, q)[-1] < 1e-3
        assert np.min(sol.error) < 1e-4 and "near a singular configuration" in sol.reason
    check_pose_solutions(robot, sol, T)


def _found(want, got, atol=1e-6):
    """Every row of want (k, n) is within atol (wrapped, max-norm) of a row of got (m, n)."""
    return all(len(got) and wrapped(got - w).max(-1).min() < atol for w in want)


@pytest.mark.parametrize("name", ["ur5e", "kr6_r900"])
def test_numeric_search_finds_every_closed_form_solution_on_99_percent_of_poses(name):
    """A closed-form arm solved numerically: on 200 seeded poses every closed-form solution is
    found (to 1e-6 rad) for at least 99 % of them, every numeric answer is one of the closed-form
    ones and reproduces the pose to 1e-9 by fk, and the search says it stopped after a round of
    starts found nothing new."""
    robot = getattr(kd, name)()
    q = np.random.default_rng(3).uniform(-PI, PI, (200, 6))
    T = kd.fk(robot, q)
    closed = kd.ik(robot, T)
    assert closed.method == "analytic"
    num = kd.ik(robot, T, method="numeric")
    assert num.method == "numeric"
    check_pose_solutions(robot, num, T)
    complete = 0
    for i in range(len(q)):
        got, want = num.q[i][num.reaches[i]], closed.q[i][closed.reaches[i]]
        assert _found(q[i][None], want)               # the oracle has the joint vector that made the pose
        assert _found(got, want)                      # nothing that is not a solution
        complete += _found(want, got)
    assert complete >= 198
    s = num.search
    assert s.complete.all() and not s.redundant
    np.testing.assert_array_equal(s.solutions, num.reaches.sum(-1))
    # 28 random starts, then rounds of family seeds topped up with random starts to 14
    assert later_starts(28) == 14
    assert np.all(s.starts >= 28 + 14) and np.all(s.last_round >= 14) and np.all(s.rounds >= 2)
    assert "the last round found no new solution" in num.note[0]
    assert f"after its {s.last_round[0]} starts found nothing new" in num.note[0]


def test_wrist_flip_seed_is_an_exact_solution_for_a_right_angle_spherical_wrist():
    """The family moves: the wrist flip of a PUMA solution reaches the same pose (so its seed needs
    no iteration); the elbow and shoulder moves change the pose (they are guesses)."""
    from kinedyn.kinematics.inverse_numeric import family_seeds

    robot = kd.puma560()
    q = np.random.default_rng(5).uniform(-PI, PI, (20, 6))
    seeds = family_seeds(q, robot)
    assert seeds.shape == (20, 3, 6)
    T, Ts = kd.fk(robot, q), kd.fk(robot, seeds)
    np.testing.assert_allclose(Ts[:, 0], T, atol=1e-12)
    assert np.all(np.abs(Ts[:, 1:] - T[:, None]).max(axis=(-2, -1)) > 1e-3)
    # the moves are made on the DH angles: a joint that turns the other way (direction -1) and a
    # fixed theta give the same arm poses
    flipped = robot.replace(links=[lk.replace(direction=-1 if i in (1, 4) else 1, theta=0.3 if i == 3 else 0.0,
                                              offset=lk.offset - (0.3 if i == 3 else 0.0))
                                   for i, lk in enumerate(robot.links)])
    qf = q * np.where(np.isin(np.arange(6), (1, 4)), -1.0, 1.0)
    np.testing.assert_allclose(kd.fk(flipped, qf), T, atol=1e-12)
    np.testing.assert_allclose(kd.fk(flipped, family_seeds(qf, flipped)), Ts, atol=1e-12)
    # no moves for an arm with fewer than 6 revolute joints
    assert family_seeds(np.zeros((2, 3)), kd.rrr()).shape == (2, 0, 3)


def puma_stretched_elbow_q3():
    """The PUMA 560's q3 with the elbow stretched: the one that puts the wrist centre farthest from the
    shoulder (found by a scalar search on forward kinematics, not from the DH numbers)."""
    from scipy.optimize import minimize_scalar

    robot = kd.puma560()

    def minus_reach(q3):
        F = kd.fk_frames(robot, np.array([0.0, 0.0, q3, 0.0, 0.0, 0.0]))
        return -np.linalg.norm(F[4][:3, 3] - F[1][:3, 3])

    return minimize_scalar(minus_reach, bounds=(-PI, 0.5), method="bounded", options={"xatol": 1e-12}).x


def _puma_elbow_poses(rng, n, wrist_margin, q3, exponents, seed):
    """n PUMA 560 poses from fk of random q with |q5| kept wrist_margin from the wrist singularity and
    q3 = q3 +- 10**uniform(exponents) (the elbow that near a fold); the closed form's and the numeric
    search's (seed) answers, the numeric one checked by fk (:func:`check_pose_solutions`)."""
    robot = kd.puma560()
    q = rng.uniform(-PI, PI, (n, 6))
    q[:, 4] = rng.choice([-1, 1], n) * rng.uniform(wrist_margin, PI - wrist_margin, n)
    q[:, 2] = q3 + rng.choice([-1, 1], n) * 10 ** rng.uniform(*exponents, n)
    T = kd.fk(robot, q)
    num = kd.ik(robot, T, method="numeric", seed=seed)
    check_pose_solutions(robot, num, T)
    return robot, q, T, kd.ik(robot, T), num


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_numeric_search_finds_all_8_puma_solutions_with_the_elbow_nearly_stretched(seed):
    """Poses made by fk from q with the elbow 0.05-5 mrad from stretched (wrist away from its own
    singularity): all 8 solutions lie near a fold (the elbow-up and elbow-down twins 0.1-10 mrad
    apart, every Jacobian nearly singular), where Levenberg-Marquardt from random starts rarely
    reaches both twins. The fold seeds (a step across the fold along the near-null direction) find
    all 8 on every pose, whatever the random starts."""
    robot, q, T, closed, num = _puma_elbow_poses(np.random.default_rng(31), 40, 0.2, puma_stretched_elbow_q3(),
                                                 (-4.3, -2.3), seed)
    for i in range(len(q)):
        want, got = closed.q[i][closed.reaches[i]], num.q[i][num.reaches[i]]
        assert len(want) == 8 and _found(q[i][None], want)
        assert np.all(singular_values(robot, want)[:, -1] < 2e-3)     # every solution is near-singular
        assert _found(want, got) and len(got) == 8, (i, seed)


def _match_radius(robot, want, T):
    """How near (rad, (k,)) a numeric solution must be to each closed-form one want (k, 6): 1e-6, or 10
    tolerances (1e-12, scaled) over the smallest singular value sigma of the scaled task Jacobian where
    that is farther: a step d along the near-null direction changes the residual by sigma d only."""
    from kinedyn.kinematics.inverse_lm import _task, arm_size

    L, k = arm_size(robot), len(want)
    J = _task(robot, want, np.broadcast_to(T[:3, 3], (k, 3)), np.broadcast_to(T[:3, :3], (k, 3, 3)), L,
              np.ones(6))[3]
    return np.maximum(1e-6, 10 * 1e-12 / np.linalg.svd(J, compute_uv=False)[:, -1])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_numeric_search_finds_all_8_puma_solutions_with_the_elbow_nearly_folded(seed):
    """Poses made by fk from q with the elbow 0.2-20 mrad from folded (q3 = the stretched q3 + pi):
    the PUMA's a2 = d4 then puts the wrist centre within millimetres of axis 2 and of the shoulder's
    singular cylinder at once, every solution's scaled Jacobian has a smallest singular value of 1e-8
    to 1e-4, and the pose changes by only ~1e-8 along a long curve of configurations on which
    Levenberg-Marquardt stalls (before the valley tracing, 0 or 4 of the 8 were found on many such
    poses). Every closed-form solution is found (to 1e-6 rad, or within the tolerance's spread where the
    Jacobian is that near singular), and no solution twice."""
    robot, q, T, closed, num = _puma_elbow_poses(np.random.default_rng(41), 12, 0.3, puma_stretched_elbow_q3() + PI,
                                                 (-3.7, -1.7), seed)
    for i in range(len(q)):
        want, got = closed.q[i][closed.reaches[i]], num.q[i][num.reaches[i]]
        assert len(want) == 8 and _found(q[i][None], want, 1e-6)
        assert np.all(singular_values(robot, want)[:, -1] < 1e-2)
        radius = _match_radius(robot, want, T[i])
        assert all(wrapped(got - w).max(-1).min() < r for w, r in zip(want, radius, strict=True)), (i, seed)
        assert len(got) == 8, (i, seed)


def test_numeric_search_follows_a_far_bent_fold_to_the_twin_random_starts_miss():
    """The random three-parallel-axes arm of benchmarks/bench_ik_numeric.py, on the poses of its second
    pose set where a solution was missed: each missing one lies 1.3-2.5 rad from the nearest found
    solution, across a singular fold that bends (both with the same smallest singular value, ~1e-2),
    where the straight step across the fold does not reach it, and an odd number of solutions near
    the fold is found. Their valley curves traced the whole way, it is found: every closed-form
    solution and no other, for three seeds."""
    from test_ik_pose import opw_arm, parallel_arm

    rng = np.random.default_rng(7)
    opw_arm(rng, "mdh")                        # (the benchmark's random arm before it, from the same rng)
    robot = parallel_arm(rng, "dh")
    q = np.random.default_rng(2).uniform(-PI, PI, (200, 6))[[117, 137, 152]]
    T = kd.fk(robot, q)
    closed = kd.ik(robot, T)
    assert closed.method == "analytic"
    for seed in (0, 1, 2):
        num = kd.ik(robot, T, method="numeric", seed=seed)
        check_pose_solutions(robot, num, T)
        for i in range(len(q)):
            want, got = closed.q[i][closed.reaches[i]], num.q[i][num.reaches[i]]
            assert _found(want, got) and len(got) == len(want), (i, seed)


def test_redundant_arm_nearest_solution_respects_limits_and_is_nearest_to_q0():
    """Panda (7 joints): the answer reaches the pose, lies within the joint limits, is nearer to q0
    than the solutions found from other references, and the result says the arm is redundant."""
    robot = kd.panda()
    lim = robot.joint_limits
    rng = np.random.default_rng(21)
    q = rng.uniform(lim[:, 0] * 0.7 + lim[:, 1] * 0.3, lim[:, 0] * 0.3 + lim[:, 1] * 0.7, (4, 7))
    T = kd.fk(robot, q)
    q0 = q + rng.normal(0.0, 0.1, q.shape)
    sol = kd.ik(robot, T, q0=q0)
    assert sol.branches == ("nearest",) and sol.valid.all()
    assert sol.search.redundant and np.all(["redundant arm" in n for n in sol.note])
    qs = sol.q[:, 0]
    np.testing.assert_allclose(kd.fk(robot, qs), T, atol=1e-9)
    assert np.all((qs >= lim[:, 0] - 1e-12) & (qs <= lim[:, 1] + 1e-12))
    d = np.linalg.norm(qs - q0, axis=-1)
    for _ in range(4):   # other solutions of the same poses, found from references elsewhere in the limits
        other = kd.ik(robot, T, q0=rng.uniform(lim[:, 0], lim[:, 1], (4, 7)))
        ok = other.valid[:, 0]
        assert ok.any()
        np.testing.assert_allclose(kd.fk(robot, other.q[ok, 0]), T[ok], atol=1e-9)
        assert np.all(d[ok] <= np.linalg.norm(other.q[ok, 0] - q0[ok], axis=-1) + 1e-9)
    # a q0 outside the limits is moved into them first; the answer still respects them
    far = kd.ik(robot, T[0], q0=lim[:, 1] + 0.5)
    assert far.valid[0] and np.all((far.q[0] >= lim[:, 0] - 1e-12) & (far.q[0] <= lim[:, 1] + 1e-12))


def test_a_position_on_a_six_joint_arm_is_a_continuum_answered_by_the_nearest_solution():
    """Three numbers fix a point, not six joints: the result is one solution, the one nearest q0 within
    the limits, and says the solutions form a continuum (not a list of 'distinct' samples of it)."""
    robot = kd.kr6_r900()
    rng = np.random.default_rng(3)
    lim = robot.joint_limits
    q_true = rng.uniform(lim[:, 0] * 0.5, lim[:, 1] * 0.5, (20, 6))
    p = kd.fk(robot, q_true)[:, :3, 3]
    near = q_true + rng.normal(0.0, 0.05, q_true.shape)
    sol = kd.ik(robot, p, q0=near)
    assert sol.q.shape == (20, 1, 6) and sol.branches == ("nearest",)
    assert np.all(sol.valid)
    np.testing.assert_allclose(kd.fk(robot, sol.q[:, 0])[:, :3, 3], p, atol=1e-9)
    assert np.all((sol.q[:, 0] >= lim[:, 0] - 1e-12) & (sol.q[:, 0] <= lim[:, 1] + 1e-12))
    # nearest: no farther from q0 than the configuration the point came from
    assert np.all(np.linalg.norm(sol.q[:, 0] - near, axis=1) <= np.linalg.norm(q_true - near, axis=1) + 1e-9)
    assert all("more than 3 joints for a 3-D position" in n for n in np.ravel(sol.note))


def _rot_z(angle):
    c, s = np.cos(angle), np.sin(angle)
    R = np.zeros(np.shape(angle) + (3, 3))
    R[..., 0, 0], R[..., 0, 1], R[..., 1, 0], R[..., 1, 1], R[..., 2, 2] = c, -s, s, c, 1.0
    return R


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_weights_ignoring_yaw_let_a_5_joint_arm_reach_position_and_partial_orientation(convention):
    """weights (1, 1, 1, 1, 1, 0): a 5R arm reaches poses whose orientation is off by a random turn
    about the world z axis. Every answer puts the tool point on the target and the world z axis where
    the target's tool frame has it (checked by fk), so only yaw differs; the joint vector the pose came
    from is among the answers; error and orientation_error are the weighted norms."""
    rng = np.random.default_rng(31 if convention == "mdh" else 32)
    robot = random_robot(rng, 5, convention, prismatic=False, inertia=False, base=True)
    q = rng.uniform(-PI, PI, (20, 5))
    T = kd.fk(robot, q)
    yaw = rng.uniform(-PI, PI, 20)
    T[:, :3, :3] = _rot_z(yaw) @ T[:, :3, :3]                 # the arm cannot turn its tool so
    plain = kd.ik(robot, T)
    assert not plain.reachable.any()                           # a full pose: out of a 5R arm's reach
    sol = kd.ik(robot, T, weights=(1, 1, 1, 1, 1, 0))
    assert sol.method == "numeric" and sol.reachable.all() and not sol.search.redundant
    F = kd.fk(robot, sol.q)
    perr = np.linalg.norm(F[..., :3, 3] - T[:, None, :3, 3], axis=-1)
    z_tool = F[..., 2, :3]                                      # world z in the tool frame: R^T e_z
    z_target = T[:, None, 2, :3]
    assert np.all(perr[sol.valid] <= 1e-9 * robot.reach)
    assert np.all(np.linalg.norm(z_tool - z_target, axis=-1)[sol.valid] <= 1e-9)
    np.testing.assert_allclose(sol.error, perr, atol=1e-14)
    assert np.all(sol.orientation_error[sol.valid] <= 1e-9)
    # yaw is what is left: the full orientation error of the answer the pose came from is |yaw|
    angle = rotation_angle(F[..., :3, :3], T[:, None, :3, :3])
    for i in range(20):
        d = wrapped(sol.q[i] - q[i]).max(-1)
        d[~sol.valid[i]] = np.inf
        assert d.min() < 1e-6
        assert abs(angle[i, np.argmin(d)] - abs(yaw[i])) < 1e-6
    for idx in np.ndindex(sol.valid.shape[:-1]):
        qs = sol.q[idx][sol.valid[idx]]
        assert all(np.max(wrapped(qs[i] - qs[j])) > 1e-6 for i in range(len(qs)) for j in range(i))


def test_weights_scale_the_residual_and_the_reported_errors():
    """Weights other than 0 and 1 change no solution of a reachable pose (all are exact) but the
    reported errors are the weighted norms: with x weighted 4 and rz weighted 9 the errors of an
    unreachable pose's slots are sqrt(4 dx^2 + dy^2 + dz^2) and sqrt(rx^2 + ry^2 + 9 rz^2) by fk."""
    robot = kd.puma560()
    T = kd.fk(robot, np.array([0.3, 0.5, -0.4, 0.2, 0.6, -0.1]))
    w = np.array([4.0, 1.0, 1.0, 1.0, 1.0, 9.0])
    sol = kd.ik(robot, T, weights=w)
    assert sol.method == "numeric" and sol.reaches.sum() == 8   # every closed-form solution
    closed = kd.ik(robot, T)
    assert _found(closed.q, sol.q[sol.reaches]) and _found(sol.q[sol.reaches], closed.q)
    far = T.copy()
    far[:3, 3] = [2.0, 1.0, 0.5]                                # out of reach: the slot holds the best end point
    miss = kd.ik(robot, far, weights=w)
    assert not miss.reaches.any()
    F = kd.fk(robot, miss.q)
    dp = F[:, :3, 3] - far[:3, 3]
    np.testing.assert_allclose(miss.error, np.sqrt(dp**2 @ w[:3]), rtol=1e-12)
    assert np.all(miss.error > np.linalg.norm(dp, axis=-1))
    rv = rotation_vector(far[:3, :3] @ np.swapaxes(F[:, :3, :3], -1, -2))
    np.testing.assert_allclose(miss.orientation_error, np.sqrt(rv**2 @ w[3:]), rtol=1e-12)
    # all 1 is the plain problem (so the closed form where there is one)
    assert kd.ik(robot, T, weights=np.ones(6)).method == "analytic"


def test_weights_that_leave_a_6_joint_arm_redundant_give_the_nearest_solution():
    """A KR 6 with yaw free (5 weighted components, 6 joints): a continuum; the answer is the one
    nearest q0 within the limits, the note says why."""
    robot = kd.kr6_r900()
    lim = robot.joint_limits
    rng = np.random.default_rng(8)
    q = rng.uniform(lim[:, 0] * 0.5, lim[:, 1] * 0.5, (6, 6))
    T = kd.fk(robot, q)
    T[:, :3, :3] = _rot_z(rng.uniform(-1, 1, 6)) @ T[:, :3, :3]
    sol = kd.ik(robot, T, weights=[1, 1, 1, 1, 1, 0], q0=q)
    assert sol.branches == ("nearest",) and sol.valid.all() and sol.search.redundant
    assert all("5 pose components its weights count" in n for n in sol.note)
    F = kd.fk(robot, sol.q[:, 0])
    np.testing.assert_allclose(F[:, :3, 3], T[:, :3, 3], atol=1e-9)
    np.testing.assert_allclose(F[:, 2, :3], T[:, 2, :3], atol=1e-9)      # world z seen from the tool
    qs = sol.q[:, 0]
    assert np.all((qs >= lim[:, 0] - 1e-12) & (qs <= lim[:, 1] + 1e-12))


@pytest.mark.parametrize("weights, match", [
    ((1, 1, 1), r"weights must have shape \(6,\)"),
    ((1, 1, 1, 1, 1, float("nan")), "weights must be finite"),
    ((1, 1, 1, -1, 1, 1), "weights must be 6 non-negative numbers"),
    ((0, 0, 0, 0, 0, 0), "not all 0"),
    ("abc", "weights must be"),
])
def test_weights_are_validated(weights, match):
    robot = kd.puma560()
    with pytest.raises(kd.errors.InputError, match=match) as info:
        kd.ik(robot, kd.fk(robot, np.zeros(6)), weights=weights)
    assert "\n" not in str(info.value)


def test_weights_refused_where_they_mean_nothing():
    robot = kd.puma560()
    T = kd.fk(robot, np.zeros(6))
    with pytest.raises(kd.errors.InputError, match="weights apply to the numeric solver only"):
        kd.ik(robot, T, method="analytic", weights=(1, 1, 1, 1, 1, 0))
    with pytest.raises(kd.errors.InputError, match="a position target has no orientation"):
        kd.ik(robot, T[:3, 3], weights=(1, 1, 1, 1, 0, 0))
    # a position target with z free on a 2-joint planar problem: x, y fixed, 2 joints
    sol = kd.ik(kd.rrr(), kd.fk(kd.rrr(), [0.3, 0.4, -0.5])[:3, 3], weights=(1, 1, 0, 0, 0, 0))
    assert sol.method == "numeric" and sol.search.redundant     # 3 joints, 2 weighted components


def test_log_jacobian_inverse_against_finite_differences():
    """The rate of the rotation vector of R_target R^T when the tool turns at omega (world frame) is
    -Jr^-1(phi) omega: central differences at random rotations, small and near a half turn."""
    from kinedyn.kinematics.inverse_lm import log_jacobian_inverse

    rng = np.random.default_rng(2)

    def rot(v):
        K = np.zeros((3, 3))
        K[0, 1], K[0, 2], K[1, 2] = -v[2], v[1], -v[0]
        K -= K.T
        t = np.linalg.norm(v)
        return np.eye(3) + (np.sin(t) / t) * K + ((1 - np.cos(t)) / t**2) * K @ K if t else np.eye(3)

    for angle in (1e-6, 0.3, 2.0, 3.0):
        for _ in range(5):
            a, b = rng.normal(size=3), rng.normal(size=3)
            Rt = rot(a / np.linalg.norm(a) * angle)
            R = rot(b * 1e-3)
            w, h = rng.normal(size=3), 1e-6
            d = (rotation_vector(Rt @ (rot(w * h) @ R).T) - rotation_vector(Rt @ (rot(-w * h) @ R).T)) / (2 * h)
            phi = rotation_vector(Rt @ R.T)
            np.testing.assert_allclose(d, -log_jacobian_inverse(phi, w[:, None])[:, 0], atol=1e-7)


def _varied_arms():
    """Random arms for the fast kernels: both conventions, 1-7 joints, prismatic joints, base and
    tool frames, some joints turning the other way (direction = -1)."""
    for seed in range(24):
        rng = np.random.default_rng(500 + seed)
        robot = random_robot(rng, int(rng.integers(1, 8)), "dh" if seed % 2 else "mdh",
                             prismatic=True if seed % 3 == 0 else None, inertia=False, base=seed % 4 != 0)
        if seed % 3 != 1:
            dirs = rng.choice([-1, 1], robot.dof)
            robot = robot.replace(links=[lk.replace(direction=int(s)) for lk, s in zip(robot.links, dirs,
                                                                                          strict=True)])
        yield rng, robot


def test_fast_pose_and_jacobian_pass_equals_fk_and_jacobian():
    from kinedyn.kinematics.jacobian import _pose_jacobian_columns

    for rng, robot in _varied_arms():
        q = rng.uniform(-3, 3, (9, robot.dof))
        T, J = kd.fk(robot, q), kd.jacobian(robot, q)
        for angular in (True, False):
            C, p, Jc = _pose_jacobian_columns(robot, q, angular=angular)
            np.testing.assert_allclose(C.transpose(2, 1, 0), T[:, :3, :3], rtol=0, atol=1e-12)
            np.testing.assert_allclose(p.T, T[:, :3, 3], rtol=0, atol=1e-12)
            np.testing.assert_allclose(Jc.transpose(2, 0, 1), J if angular else J[:, :3], rtol=0, atol=1e-12)


def _rotations(axes, angles):
    axes = axes / np.linalg.norm(axes, axis=-1, keepdims=True)
    K = np.zeros(axes.shape[:-1] + (3, 3))
    K[..., 0, 1], K[..., 0, 2], K[..., 1, 2] = -axes[..., 2], axes[..., 1], -axes[..., 0]
    K -= np.swapaxes(K, -1, -2)
    a = np.asarray(angles)[..., None, None]
    return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K


def test_rotation_error_from_columns_equals_the_rotation_vector_of_the_product():
    """Small errors, large ones and errors within 1e-12..1e-1 rad of a half turn (the symmetric-part
    branch), against the reference on the (N, 3, 3) products."""
    from kinedyn.kinematics.inverse_lm import rotation_error_columns

    rng = np.random.default_rng(4)
    N = 2000
    R = _rotations(rng.normal(size=(N, 3)), rng.uniform(0, PI, N))
    err = np.concatenate([rng.uniform(0, PI, N // 2), PI - 10 ** rng.uniform(-12, -1, N // 4),
                          10 ** rng.uniform(-12, -1, N // 4)])
    Rt = _rotations(rng.normal(size=(N, 3)), err) @ R
    fast = rotation_error_columns(R.transpose(2, 1, 0), Rt.transpose(2, 1, 0)).T
    ref = rotation_vector(Rt @ np.swapaxes(R, -1, -2))
    np.testing.assert_allclose(fast, ref, rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(fast, axis=-1), err, rtol=0, atol=1e-7)


def test_fast_task_equals_the_plain_task():
    """The Levenberg-Marquardt loop's residual and Jacobian (component-major, scaled) against
    ``_task`` (built on fk / jacobian and rotation_vector): pose and position targets, weights of 1,
    uneven weights and a free orientation component (the exact log-map Jacobian)."""
    from kinedyn.kinematics.inverse_lm import _scaling, _task, _task_columns, arm_size

    for rng, robot in _varied_arms():
        n = robot.dof
        q = rng.uniform(-3, 3, (11, n))
        T = kd.fk(robot, rng.uniform(-3, 3, (11, n)))
        L = arm_size(robot)
        colscale = np.where(robot.revolute, 1.0, L)
        for pose in (True, False):
            for w in ([1.0] * 6, [1.0, 2.0, 0.5, 1.0, 0.0, 3.0], [0.3, 1.0, 1.0, 2.0, 2.0, 2.0]):
                sw = np.sqrt(np.array(w if pose else w[:3]))
                tR = T[:, :3, :3] if pose else None
                e, perr, oerr, J = _task(robot, q, T[:, :3, 3], tR, L, sw)
                e2, perr2, oerr2, J2 = _task_columns(robot, q, T[:, :3, 3].T.copy(),
                                                     None if tR is None else tR.transpose(2, 1, 0), L, sw,
                                                     _scaling(sw, L, colscale))
                np.testing.assert_allclose(e2.T, e, rtol=0, atol=1e-12)
                np.testing.assert_allclose(perr2, perr, rtol=0, atol=1e-12)
                np.testing.assert_allclose(J2, J * colscale, rtol=0, atol=1e-12)
                if pose:
                    np.testing.assert_allclose(oerr2, oerr, rtol=0, atol=1e-12)
                else:
                    assert oerr2 is None and oerr is None


@pytest.mark.parametrize("n", [1, 3, 6, 7])
def test_damped_step_component_major_equals_numpy_solve(n):
    """The Levenberg-Marquardt step (J^T J + lambda I)^-1 g: the component-major Cholesky used for
    large batches against np.linalg.solve (the small batches' route), on normal matrices of random
    Jacobians of mixed scale and rank, damping 1e-8..1e2; with a singular J^T J and damping 1e-15
    every step is finite, with no warning, and where the Cholesky fails it is the least-squares
    step."""
    from kinedyn.kinematics.inverse_lm import COLUMNS_MIN, cholesky_solve_columns, damped_step

    rng = np.random.default_rng(n)
    M = 2 * COLUMNS_MIN
    J = rng.normal(size=(M, 6, n)) * 10 ** rng.uniform(-3, 1, (M, 1, 1))
    H = np.swapaxes(J, -1, -2) @ J
    lam, g = 10 ** rng.uniform(-8, 2, M), rng.normal(size=(M, n))
    A = H + lam[:, None, None] * np.eye(n)
    x = damped_step(A, g)
    well = np.linalg.cond(A) < 1e8                          # forward errors agree where they can
    assert well.mean() > 0.5
    np.testing.assert_allclose(x[well], np.linalg.solve(A[well], g[well, :, None])[..., 0], rtol=1e-7, atol=0)
    # backward error at rounding level on every system, however ill-conditioned
    resid = np.abs(np.einsum("mij,mj->mi", A, x) - g).max(-1)
    assert np.all(resid <= 1e-14 * np.abs(A).max((1, 2)) * np.abs(x).max(-1))
    small = damped_step(A[:9], g[:9])                       # below COLUMNS_MIN: np.linalg.solve
    np.testing.assert_allclose(small[well[:9]], x[:9][well[:9]], rtol=1e-7, atol=0)
    if n >= 2:
        J[:, :, 0] = J[:, :, 1]                            # rank-deficient: J^T J singular
        A = np.swapaxes(J, -1, -2) @ J + 1e-15 * np.eye(n)
        failed = ~np.isfinite(cholesky_solve_columns(A.transpose(1, 2, 0).copy(), g.T.copy()).T).all(-1)
        assert failed.any()                                # some pivots are not positive
        x = damped_step(A, g)
        assert np.isfinite(x).all()
        # there, the least-squares step: never a larger residual than no step at all
        resid = np.linalg.norm(np.einsum("mij,mj->mi", A[failed], x[failed]) - g[failed], axis=-1)
        assert np.all(resid <= np.linalg.norm(g[failed], axis=-1) * (1 + 1e-9))


def test_valley_curves_traced_together_give_each_seed_maker_what_it_gets_alone():
    """A round's fold and valley curves go through one trace (trace_together): on PUMA 560 poses with the
    elbow nearly folded (near-flat valleys) and nearly stretched (folds), the fold seeds of the closed-form
    solutions and the valley seeds of points moved off them are the same traced together as traced alone,
    and some of each are made (the test sees traced rows, not only the early returns)."""
    from kinedyn.kinematics import inverse_valley as va
    from kinedyn.kinematics.inverse_lm import arm_size

    rng = np.random.default_rng(5)
    poses = [_puma_elbow_poses(rng, 3, 0.3, puma_stretched_elbow_q3() + k * PI, (-3.5, -2.5), 0) for k in (0, 1)]
    robot, L = poses[0][0], arm_size(kd.puma560())
    q = np.concatenate([p[3].q[p[3].reaches] for p in poses])                                 # (P, 6)
    T = np.concatenate([np.repeat(p[2], p[3].reaches.sum(-1), axis=0) for p in poses])
    tp, tR = T[:, :3, 3], T[:, :3, :3]
    off = q + 1e-4 * rng.normal(size=q.shape)
    alone = [va.fold_seeds(robot, q, tp, tR, L), va.valley_seeds(robot, off, tp, tR, L)]
    together = va.trace_together(robot, L, None, [va.fold_seeds_maker(robot, q, tp, tR, L),
                                                  va.valley_seeds_maker(robot, off, tp, tR, L)])
    assert alone[0][1].any() and alone[1][1].any()
    for a, b in zip(alone, together, strict=True):
        for x, y in zip(a, b, strict=True):
            np.testing.assert_allclose(x, y, rtol=0, atol=1e-12)


def test_starts_continued_over_several_solve_calls_end_as_in_one_call():
    """A round's Levenberg-Marquardt call stops after a budget of iterations and the starts still iterating
    go on in the next call (inverse_numeric.ROUND_ITER): continued call after call, every start ends where
    one call of max_iter iterations takes it, to the bit (end point, converged, errors), on pose and
    position targets, with weights."""
    from kinedyn.kinematics.inverse_lm import solve

    rng = np.random.default_rng(21)
    robot = random_robot(rng, 6, prismatic=False, inertia=False)
    T = kd.fk(robot, rng.uniform(-PI, PI, (40, 6)))
    starts = rng.uniform(-PI, PI, (40, 6))
    for tR, weights in ((T[:, :3, :3], None), (T[:, :3, :3], np.array([1.0, 2.0, 1.0, 0.5, 1.0, 1.0])),
                        (None, None)):
        one = solve(robot, T[:, :3, 3], tR, starts, 1e-10, 100, weights)
        q, conv = starts.copy(), np.zeros(40, bool)
        perr, oerr = np.zeros(40), np.zeros(40)
        rows, state, calls = np.arange(40), None, 0
        while rows.size:
            got = solve(robot, T[rows, :3, 3], None if tR is None else tR[rows], q[rows], 1e-10, 100, weights,
                        budget=7, state=state)
            run = got[4]
            ended = np.ones(rows.size, bool)
            ended[run.rows] = False
            q[rows[ended]], conv[rows[ended]], perr[rows[ended]] = got[0][ended], got[1][ended], got[2][ended]
            if tR is not None:
                oerr[rows[ended]] = got[3][ended]
            q[rows[run.rows]] = run.q
            rows = rows[run.rows]
            state = type(run)(rows=np.arange(rows.size), q=run.q, lam=run.lam, stall=run.stall, iters=run.iters)
            calls += 1
        assert calls > 2                                  # some starts were continued, more than once
        np.testing.assert_array_equal(q, one[0])
        np.testing.assert_array_equal(conv, one[1])
        np.testing.assert_array_equal(perr, one[2])
        if tR is not None:
            np.testing.assert_array_equal(oerr, one[3])


def test_a_batch_gives_what_one_target_at_a_time_gives_with_starts_continued_over_rounds(monkeypatch):
    """PUMA 560 poses with the elbow nearly folded, whose slow starts outlast a round's ROUND_ITER
    iterations and go on in the next rounds' calls (some do, the test checks): the batch's answers, starts
    and rounds are those of each target searched alone, to the bit."""
    from kinedyn.kinematics import inverse_numeric as nu

    carried = []
    real = nu.solve

    def solve(*args, **kwargs):
        out = real(*args, **kwargs)
        carried.append(out[4].rows.size)
        return out

    monkeypatch.setattr(nu, "solve", solve)
    robot, q, T, closed, num = _puma_elbow_poses(np.random.default_rng(41), 3, 0.3, puma_stretched_elbow_q3() + PI,
                                                 (-3.7, -1.7), 0)
    assert sum(carried) > 0
    for i in range(len(q)):
        one = kd.ik(robot, T[i], method="numeric")
        k = one.q.shape[-2]
        np.testing.assert_array_equal(one.q, num.q[i, :k])
        np.testing.assert_array_equal(one.reaches, num.reaches[i, :k])
        assert not num.reaches[i, k:].any()
        assert one.search.starts == num.search.starts[i] and one.search.rounds == num.search.rounds[i]


def _traced_curves(robot, T):
    """The valley curves (inverse_valley.Curves, with L and the root weights) that ``kd.ik(robot, T,
    method="numeric")`` traces, one entry per trace_valley call."""
    from kinedyn.kinematics import inverse_valley as va

    calls, real = [], va.trace_valley

    def record(robot, curves, L, sw):
        calls.append((curves, L, sw))
        return real(robot, curves, L, sw)

    va.trace_valley = record
    try:
        kd.ik(robot, T, method="numeric")
    finally:
        va.trace_valley = real
    return calls


def _curve_rows(curves, rows):
    from kinedyn.kinematics.inverse_valley import Curves

    return Curves(**{name: None if getattr(curves, name) is None else getattr(curves, name)[rows]
                     for name in ("q", "tp", "tR", "u", "direction", "first", "steps", "zero", "solution", "flat")})


def test_a_valley_curve_traced_among_others_ends_as_traced_alone_in_as_many_evaluations_as_its_longest():
    """trace_valley refines the brackets of the curves that crossed while the other curves still step along
    theirs: on the curves of a PUMA 560 search (benchmark poses: fold and near-flat valley curves, some
    crossing in their first step, some stepping to the step limit, some refined to the end), every row ends
    where it ends traced alone (to rounding: numpy's products on a batch of one round differently), and the
    trace takes as many evaluations as the row alone that takes the most (every row here is on a near-flat
    valley: two evaluations a step), but for the midpoints of the first step."""
    from kinedyn.kinematics import inverse_valley as va

    robot = kd.puma560()
    T = kd.fk(robot, np.random.default_rng(1).uniform(-PI, PI, (40, 6)))
    calls = _traced_curves(robot, T)
    assert calls
    evaluations, real = [0], va._task_columns

    def counted(*args, **kwargs):
        evaluations[0] += 1
        return real(*args, **kwargs)

    va._task_columns = counted
    ends = []
    try:
        for curves, L, sw in calls:
            assert curves.flat.all()
            evaluations[0] = 0
            out, found = va.trace_valley(robot, curves, L, sw)
            together = evaluations[0]
            alone = []
            for k in range(curves.size):
                evaluations[0] = 0
                one = va.trace_valley(robot, _curve_rows(curves, [k]), L, sw)
                alone.append(evaluations[0])
                np.testing.assert_allclose(one[0][0], out[k], rtol=0, atol=1e-12)   # rounding: a batch of 1
                assert one[1][0] == found[k]
            assert together <= max(alone) + 2       # + 2: the first step's midpoints, evaluated on their own
            ends.append(found)
    finally:
        va._task_columns = real
    ends = np.concatenate(ends)
    assert ends.any() and not ends.all()          # curves that crossed, and curves stepped to the limit


def test_distinct_solutions_are_added_as_one_end_point_at_a_time_in_start_order_adds_them():
    """_add_distinct (end points near a known solution set aside first, the rest added rank by rank) keeps
    what the plain rule keeps: each end point, in start order, added unless within DEDUPE of one of its
    target's solutions (the known ones and those added before it), or within FLAT_BAND of the nearest and
    ``flat`` says they are one. Clustered end points (spread 1e-9 to 3e-2 about a few centres, some on known
    solutions), 30 targets."""
    from kinedyn.kinematics.inverse_lm import joint_distance
    from kinedyn.kinematics.inverse_numeric import DEDUPE, FLAT_BAND, _add_distinct

    rng = np.random.default_rng(8)
    rev, L, B, n = np.ones(6, bool), 1.0, 30, 6
    centres = rng.uniform(-PI, PI, (B, 5, n))
    count = rng.integers(0, 4, B)
    sols = np.zeros((B, 8, n))
    sols[:, :3] = centres[:, :3]
    owner = np.sort(rng.integers(0, B, 400))
    q = centres[owner, rng.integers(0, 5, owner.size)] + 10 ** rng.uniform(-9, -1.5, (owner.size, 1)) * \
        rng.normal(size=(owner.size, n))

    def flat(qa, qb, o):                  # any rule of the points will do: here, by the pair's distance
        return joint_distance(qa, qb, rev, L) < 3e-3

    want_sols, want_count = sols.copy(), count.copy()
    for x, b in zip(q, owner, strict=True):
        have = want_sols[b, :want_count[b]]
        d = joint_distance(x[None], have, rev, L) if len(have) else np.zeros(0)
        if len(d) and (d.min() < DEDUPE or (d.min() < FLAT_BAND and flat(x[None], have[np.argmin(d)][None], b)[0])):
            continue
        if want_count[b] == want_sols.shape[1]:
            want_sols = np.concatenate([want_sols, np.zeros_like(want_sols)], axis=1)
        want_sols[b, want_count[b]] = x
        want_count[b] += 1
    got_count = count.copy()
    got_sols = _add_distinct(sols.copy(), got_count, q, owner, rev, L, flat)
    np.testing.assert_array_equal(got_count, want_count)
    K = int(want_count.max())
    kept = np.arange(K) < want_count[:, None]
    np.testing.assert_array_equal(got_sols[:, :K][kept], want_sols[:, :K][kept])
    assert (want_count > count).sum() > 10 and want_count.max() > 5        # many added
    d_known = joint_distance(q[:, None], sols[owner, :3], rev, L)
    d_known[np.arange(3) >= count[owner, None]] = np.inf
    assert (d_known.min(-1) < DEDUPE).sum() > 10                          # some set aside first



def test_a_round_of_only_starts_still_iterating_runs_them_to_the_end(monkeypatch):
    """Folded-elbow PUMA 560 poses, whose slow starts outlast a round's ROUND_ITER iterations: a round whose
    starts are all still iterating from earlier rounds (no new one to run alongside them) runs them to the
    end (max_iter) and leaves none iterating; such a round happens here, and the answers are those of the
    search that splits such a round into calls of ROUND_ITER iterations too."""
    from kinedyn.kinematics import inverse_numeric as nu
    from kinedyn.kinematics.inverse_numeric_solutions import MAX_ROUNDS

    calls, real = [], nu.solve

    def solve(*args, split=False, **kwargs):
        only = bool(np.all(kwargs["state"].iters > 0))
        if split and only and len(calls) < MAX_ROUNDS - 1:
            kwargs["budget"] = nu.ROUND_ITER
        out = real(*args, **kwargs)
        calls.append((only, kwargs["budget"], out[4].rows.size))
        return out

    rng = np.random.default_rng(41)
    monkeypatch.setattr(nu, "solve", solve)
    robot, q, T, closed, num = _puma_elbow_poses(rng, 3, 0.3, puma_stretched_elbow_q3() + PI, (-3.7, -1.7), 0)
    carried_only = [(budget, left) for only, budget, left in calls if only]
    assert carried_only and all(budget == 100 and left == 0 for budget, left in carried_only)
    calls.clear()
    monkeypatch.setattr(nu, "solve", lambda *args, **kwargs: solve(*args, split=True, **kwargs))
    split = kd.ik(robot, T, method="numeric")
    assert sum(only for only, _, _ in calls) > len(carried_only)            # more rounds of them, split
    np.testing.assert_array_equal(split.q, num.q)
    np.testing.assert_array_equal(split.reaches, num.reaches)
