"""Closed-form tool-pose IK of 6R arms: the spherical-wrist ("OPW") family with shoulder offsets and the
three-parallel-axes (UR) family, on random arms of each family in both DH conventions.

Every returned solution is checked by forward kinematics, the pose's own joint vector must be among
them, and the solution counts (and the solutions themselves) must be EAIK's, an independent analytic
solver by subproblem decomposition. Degenerate cases are checked against the geometry.
"""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kinedyn as kd
from kinedyn import Frame, Link, Robot
from kinedyn.kinematics import inverse_pose as _po
from kinedyn.kinematics import inverse_pose_one as _po1

PI = math.pi
LABELS = tuple(f"{a}-{w}" for a in ("front-up", "front-down", "back-up", "back-down") for w in ("noflip", "flip"))


def wrapped(d):
    return np.abs((np.asarray(d) + PI) % (2 * PI) - PI)


def _sign(rng):
    return float(rng.choice([-1.0, 1.0]))


def _twist(rng):
    """A twist that is not a multiple of pi (two axes not parallel)."""
    return _sign(rng) * (PI / 2 if rng.uniform() < 0.6 else rng.uniform(0.4, 2.7))


def opw_arm(rng, convention, square=True):
    """A random arm of the spherical-wrist family: shoulder offset a1 (axes 1 and 2 need not meet),
    random link lengths, elbow and lateral offsets, joint offsets, base and tool; axis 1 at a right
    angle to axis 2 (``square``, the OPW case) or at any angle."""
    u = rng.uniform
    al1 = _sign(rng) * PI / 2 if square else _twist(rng)
    off = lambda: u(-PI, PI)  # noqa: E731
    if convention == "mdh":
        links = [Link(alpha=u(-PI, PI), a=u(-0.5, 0.5), d=u(-1, 1), offset=off()),
                 Link(alpha=al1, a=u(-0.4, 0.4), d=u(-0.3, 0.3), offset=off()),
                 Link(alpha=float(rng.choice([0.0, PI])), a=_sign(rng) * u(0.3, 1.5), d=u(-0.3, 0.3), offset=off()),
                 Link(alpha=_twist(rng), a=u(-0.3, 0.3), d=_sign(rng) * u(0.3, 1.5), offset=off()),
                 Link(alpha=_twist(rng), offset=off()), Link(alpha=_twist(rng), offset=off())]
    else:
        links = [Link(alpha=al1, a=u(-0.4, 0.4), d=u(-1, 1), offset=off()),
                 Link(alpha=float(rng.choice([0.0, PI])), a=_sign(rng) * u(0.3, 1.5), d=u(-0.3, 0.3), offset=off()),
                 Link(alpha=_twist(rng), a=u(-0.3, 0.3), d=u(-0.3, 0.3), offset=off()),
                 Link(alpha=_twist(rng), d=_sign(rng) * u(0.3, 1.5), offset=off()),
                 Link(alpha=_twist(rng), offset=off()),
                 Link(alpha=u(-PI, PI), a=u(-0.2, 0.2), d=u(0.0, 0.3), offset=off())]
    return Robot(links, convention=convention, tool=Frame.from_xyz_rpy(u(-0.2, 0.2, 3), u(-PI, PI, 3)),
                 base=Frame.from_xyz_rpy(u(-1, 1, 3), u(-PI, PI, 3)), name=f"opw {convention}")


def parallel_arm(rng, convention):
    """A random arm of the three-parallel-axes family (the UR layout and more): axes 2, 3, 4 parallel
    (or anti-parallel), axes 5 and 6 meeting, every other length, offset and twist random."""
    u = rng.uniform
    off = lambda: u(-PI, PI)  # noqa: E731
    flip = lambda: float(rng.choice([0.0, PI]))  # noqa: E731
    if convention == "dh":  # joint i's axis is z_{i-1}; a5 = 0 makes axes 5 and 6 meet
        links = [Link(alpha=_twist(rng), a=u(-0.3, 0.3), d=u(-0.5, 0.5), offset=off()),
                 Link(alpha=flip(), a=_sign(rng) * u(0.3, 1.0), d=u(-0.3, 0.3), offset=off()),
                 Link(alpha=flip(), a=_sign(rng) * u(0.3, 1.0), d=u(-0.3, 0.3), offset=off()),
                 Link(alpha=_twist(rng), a=u(-0.2, 0.2), d=u(-0.3, 0.3), offset=off()),
                 Link(alpha=_twist(rng), a=0.0, d=u(-0.3, 0.3), offset=off()),
                 Link(alpha=u(-PI, PI), a=u(-0.2, 0.2), d=u(-0.3, 0.3), offset=off())]
    else:  # row i holds (alpha_{i-1}, a_{i-1}, d_i); a_5 = 0 in row 6 makes axes 5 and 6 meet
        links = [Link(alpha=u(-PI, PI), a=u(-0.3, 0.3), d=u(-0.5, 0.5), offset=off()),
                 Link(alpha=_twist(rng), a=u(-0.3, 0.3), d=u(-0.3, 0.3), offset=off()),
                 Link(alpha=flip(), a=_sign(rng) * u(0.3, 1.0), d=u(-0.3, 0.3), offset=off()),
                 Link(alpha=flip(), a=_sign(rng) * u(0.3, 1.0), d=u(-0.3, 0.3), offset=off()),
                 Link(alpha=_twist(rng), a=u(-0.2, 0.2), d=u(-0.3, 0.3), offset=off()),
                 Link(alpha=_twist(rng), a=0.0, d=u(-0.3, 0.3), offset=off())]
    return Robot(links, convention=convention, tool=Frame.from_xyz_rpy(u(-0.2, 0.2, 3), u(-PI, PI, 3)),
                 base=Frame.from_xyz_rpy(u(-1, 1, 3), u(-PI, PI, 3)), name=f"parallel {convention}")


FAMILIES = {"spherical wrist": opw_arm, "three parallel axes": parallel_arm}


def check_solutions(robot, q, sol):
    """Every valid slot reproduces its pose (1e-9); returns how far the nearest slot is from q."""
    T = kd.fk(robot, q)
    F = kd.fk(robot, sol.q)
    ok = sol.valid
    Tb = np.broadcast_to(T[:, None], F.shape)
    scale = robot.reach + np.linalg.norm(robot.T_world_base[:3, 3])
    assert np.abs(F[..., :3, 3] - Tb[..., :3, 3])[ok].max() <= 1e-9 * scale
    assert np.abs(F[..., :3, :3] - Tb[..., :3, :3])[ok].max() <= 1e-9
    d = np.where(ok, wrapped(sol.q - q[:, None]).max(-1), np.inf)
    return d.min(-1)


def smallest_singular_value(robot, q):
    J = kd.jacobian(robot, q)
    return np.linalg.svd(J, compute_uv=False)[..., -1]


# -- round trips on random arms of each family ------------------------------------------------------
@pytest.mark.parametrize("family", list(FAMILIES))
def test_round_trip_on_random_arms_of_the_family(family):
    """100,000 random joint vectors per family over 10 random arms (both conventions): each of them
    is among the solutions (to 1e-7 rad, except next to a singularity, where the Jacobian's smallest
    singular value says the joint angles are ill-conditioned), every solution reproduces the pose."""
    rng = np.random.default_rng(12)
    total = 0
    for k in range(10):
        robot = FAMILIES[family](rng, ("mdh", "dh")[k % 2])
        assert robot.ik_geometry.pose is not None and robot.ik_geometry.pose.family == family
        q = rng.uniform(-PI, PI, (10_000, 6))
        sol = kd.ik(robot, kd.fk(robot, q))
        assert sol.method == "analytic" and sol.branches == LABELS and sol.q.shape == (10_000, 8, 6)
        assert np.all(np.isfinite(sol.q)) and np.all((sol.q > -PI) & (sol.q <= PI))
        assert sol.reachable.all()
        dist = check_solutions(robot, q, sol)
        miss = dist > 1e-7
        if miss.any():
            assert np.all(smallest_singular_value(robot, q[miss]) < 1e-5), (k, dist[miss])
        total += len(q)
    assert total >= 100_000


@pytest.mark.parametrize("family", list(FAMILIES))
def test_solution_counts_and_solutions_equal_eaik(family):
    """On the same poses, as many distinct solutions as EAIK (an independent analytic solver), and
    each of EAIK's is one of ours."""
    eaik = pytest.importorskip("eaik.IK_HP", reason="EAIK (the independent analytic IK) is not installed")
    from kinedyn.kinematics.inverse_pose_geometry import zero_pose_axes

    rng = np.random.default_rng(5)
    for k in range(4):
        robot = FAMILIES[family](rng, ("mdh", "dh")[k % 2])
        h, o, T0 = zero_pose_axes(robot)
        # EAIK 1.2.2 returns wrong angles where parallel axes point opposite ways: hand it the same
        # arm with those axes turned round (their angles change sign)
        flip = np.where(np.abs(np.cross(h, h[1])).sum(-1) < 1e-9, np.sign(h @ h[1]), 1.0)
        P = np.vstack([o[0], np.diff(o, axis=0), T0[:3, 3] - o[-1]])
        bot = eaik.HPRobot(h * flip[:, None], P)
        q = rng.uniform(-PI, PI, (500, 6))
        T = kd.fk(robot, q)
        sol = kd.ik(robot, T)
        for i in range(len(q)):
            Te = T[i].copy()
            Te[:3, :3] = T[i, :3, :3] @ T0[:3, :3].T   # EAIK's tool frame is the world's at q = 0
            res = bot.IK(Te)
            theirs = [x * flip for x, ls in zip(res.Q, res.is_LS, strict=True) if not ls] if res.num_solutions() else []
            ours = sol.q[i][sol.valid[i]]
            distinct = [x for j, x in enumerate(ours) if all(wrapped(x - y).max() > 1e-6 for y in ours[:j])]
            uniq = [x for j, x in enumerate(theirs) if all(wrapped(x - y).max() > 1e-6 for y in theirs[:j])]
            assert len(distinct) == len(uniq), (family, k, i, len(distinct), len(uniq))
            for x in uniq:
                assert wrapped(ours - x).max(-1).min() < 1e-6


def test_families_are_detected_from_geometry_and_not_otherwise():
    rng = np.random.default_rng(3)
    assert opw_arm(rng, "mdh", square=False).ik_geometry.pose.family == "spherical wrist"
    assert kd.ur5e().ik_geometry.pose.family == "three parallel axes"
    assert kd.kr6_r900().ik_geometry.pose.family == "spherical wrist"
    assert kd.puma560().ik_geometry.pose.family == "spherical wrist"
    # break the UR's axes 5-6 intersection: neither family, numeric, and "analytic" says why
    ur = kd.ur5e()
    links = list(ur.links)
    links[4] = Link(alpha=links[4].alpha, a=0.03, d=links[4].d)
    bent = Robot(links, convention="dh")
    assert bent.ik_geometry.pose is None
    with pytest.raises(ValueError, match="axes 5 and 6 do not meet"):
        kd.ik(bent, kd.fk(bent, np.zeros(6)), method="analytic")


def test_one_pose_path_equals_the_batched_path():
    rng = np.random.default_rng(4)
    for make in FAMILIES.values():
        for convention in ("mdh", "dh"):
            robot = make(rng, convention)
            q = rng.uniform(-PI, PI, (200, 6))
            T = kd.fk(robot, q)
            batch = kd.ik(robot, T)
            g = robot.ik_geometry.pose
            done = 0
            for i in range(len(q)):
                one = _po1.solve_one(g, T[i])
                if one is not None:   # None: a flagged case that only the batched path handles
                    ok = batch.valid[i]   # (an invalid slot holds each path's own nearest attempt)
                    np.testing.assert_array_equal(one[1], ok)
                    np.testing.assert_allclose(wrapped(np.reshape(one[0], (8, 6))[ok] - batch.q[i][ok]), 0.0,
                                               atol=1e-9)
                    done += 1
                single = kd.ik(robot, T[i])
                np.testing.assert_array_equal(single.valid, batch.valid[i])
                ok = batch.valid[i]
                np.testing.assert_allclose(wrapped(single.q[ok] - batch.q[i][ok]), 0.0, atol=1e-9)
            assert done > 190


def _wrist_twists(robot, right, rng=None):
    """The same arm with axis 5 at right angles to the axes either side of it (the twists +-pi/2), or,
    ``right=False``, at other angles drawn from ``rng``."""
    first = 3 if robot.convention == "dh" else 4    # the link whose alpha is the twist from axis 4 to 5
    links = list(robot.links)
    for i in (first, first + 1):
        twist = PI / 2 if right else rng.uniform(0.4, 1.3) + float(rng.choice([0.0, 1.4]))
        links[i] = dataclasses.replace(links[i], alpha=math.copysign(twist, links[i].alpha))
    return robot.replace(links=links)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), family=st.sampled_from(list(FAMILIES)),
       convention=st.sampled_from(["mdh", "dh"]), right=st.booleans(), limited=st.booleans())
def test_one_pose_call_equals_the_batched_reference(seed, family, convention, right, limited):
    """kd.ik on one 4x4 pose (the plain-float path) gives the batched path's answer for that pose in a
    batch: the same reaches, within_limits and valid, and q to 1e-10 rad + 1e-13 / the Jacobian's smallest
    singular value (next to a singularity the joints are ill-conditioned, their pose is not),
    on random arms of either family, with and without right angles at axis 5 (where the flip is the
    noflip turned round), random joint limits, and wrists at, next to and away from their
    singularity (q5 at phi5 + 0, +-1e-9 ... +-0.1, where the pair coincides); every slot that
    reaches reproduces the pose to 1e-12."""
    rng = np.random.default_rng(seed)
    robot = _wrist_twists(FAMILIES[family](rng, convention), right, rng)
    if limited:
        lo = rng.uniform(-7.0, 2.0, 6)
        robot = robot.replace(links=[dataclasses.replace(lk, limits=(a, a + rng.uniform(0.3, 7.0)))
                                     for lk, a in zip(robot.links, lo, strict=True)])
    g = robot.ik_geometry.pose
    assert g.family == family and g.wrist_right_angles == right
    q = rng.uniform(-PI, PI, (12, 6))
    q[6:, 4] = g.k["phi5"] + np.array([0.0, 1e-9, -1e-7, 1e-6, -1e-4, 0.1])   # the wrist at and beside its singularity
    T = kd.fk(robot, q)
    batch = kd.ik(robot, T)
    scale = robot.reach + np.linalg.norm(robot.T_world_base[:3, 3])
    plain = 0
    for i in range(len(q)):
        one = kd.ik(robot, T[i].copy())
        for name in ("reaches", "within_limits", "valid"):
            np.testing.assert_array_equal(getattr(one, name), getattr(batch, name)[i], err_msg=name)
        ok = one.reaches
        tol = 1e-10 + 1e-13 / smallest_singular_value(robot, batch.q[i])
        assert np.all(wrapped(one.q - batch.q[i]).max(-1)[ok] <= tol[ok]), (i, one.q, batch.q[i])
        F = kd.fk(robot, one.q[ok])
        assert np.abs(F[:, :3, 3] - T[i, :3, 3]).max(initial=0.0) <= 1e-12 * scale
        assert np.abs(F[:, :3, :3] - T[i, :3, :3]).max(initial=0.0) <= 1e-12
        plain += "limited" in one._cache   # made by the plain path (else a flagged case, solved batched)
    assert plain >= 6 - 1   # (a random pose may fall on a boundary)


def _equal_wrist_twists(robot, rng):
    """The same arm with the twists either side of axis 5 of one size (not a right angle): axes 4 and 6
    (2 and 6 for three parallel axes) can line up, so q5's double root is the wrist singularity."""
    first = 3 if robot.convention == "dh" else 4
    links = list(robot.links)
    twist = rng.uniform(0.4, 1.3)
    for i in (first, first + 1):
        links[i] = dataclasses.replace(links[i], alpha=math.copysign(twist, links[i].alpha))
    return robot.replace(links=links)


def _pose_error(robot, q, T):
    """The largest position error / (reach + base offset) and orientation error of the slots q (..., 6)."""
    F = kd.fk(robot, q)
    scale = robot.reach + np.linalg.norm(robot.T_world_base[:3, 3])
    return max(np.abs(F[..., :3, 3] - T[:3, 3]).max(initial=0.0) / scale,
               np.abs(F[..., :3, :3] - T[:3, :3]).max(initial=0.0))


@pytest.mark.parametrize("family", list(FAMILIES))
@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_a_wrist_without_right_angles_beside_its_double_root_holds_the_pose(family, convention):
    """q5 = phi5 +- 1e-7, +- 1e-9 (its two roots 2e-7 or 2e-9 apart) on random arms whose axis 5 is not at
    right angles, its twists of any sizes or of one size (axes 4 and 6 can line up): every reaching slot
    holds the pose to 1e-12, batched and one pose at a time, and the two agree. On the old code the
    root width from its cosine lost half its digits where axes 4 and 6 line up (pose errors to 2e-7, the
    median pose 5e-10), and where the shoulder and elbow are near their boundaries too, the wrist could
    not make up for their rounding (8.7e-12, hypothesis's seed 441439, the first arm here)."""
    rng = np.random.default_rng(441439)
    arms = [_wrist_twists(opw_arm(rng, "dh"), False, rng)] if (family, convention) == ("spherical wrist", "dh") else []
    rng = np.random.default_rng(17)
    arms += [_wrist_twists(FAMILIES[family](rng, convention), False, rng) for _ in range(4)]
    arms += [_equal_wrist_twists(FAMILIES[family](rng, convention), rng) for _ in range(4)]
    for k, robot in enumerate(arms):
        g = robot.ik_geometry.pose
        assert g.family == family and not g.wrist_right_angles
        if k == 0 and len(arms) == 9:   # the seed's draw: six random poses, then the wrist ones
            q = rng_q = np.random.default_rng(441439)
            _wrist_twists(opw_arm(rng_q, "dh"), False, rng_q)
            q = rng_q.uniform(-PI, PI, (12, 6))[6:]
        else:
            q = rng.uniform(-PI, PI, (6, 6))
        q = np.repeat(q, 4, axis=0)
        q[:, 4] = g.k["phi5"] + np.tile([1e-7, -1e-7, 1e-9, -1e-9], len(q) // 4)
        T = kd.fk(robot, q)
        batch = kd.ik(robot, T)
        assert batch.reachable.all()
        for i in range(len(q)):
            one = kd.ik(robot, T[i].copy())
            np.testing.assert_array_equal(one.reaches, batch.reaches[i])
            ok = one.reaches
            assert _pose_error(robot, batch.q[i][ok], T[i]) <= 1e-12, (k, i)
            assert _pose_error(robot, one.q[ok], T[i]) <= 1e-12, (k, i)
            tol = 1e-10 + 1e-13 / smallest_singular_value(robot, batch.q[i])
            assert np.all(wrapped(one.q - batch.q[i]).max(-1)[ok] <= tol[ok]), (k, i)
        # the pose's own q is among them, to what the pose fixes there: next to the double root the pose
        # fixes delta^2 (q5's roots phi5 -+ delta) to its rounding, delta to 1e-16 / delta (seen: 300 times that)
        dist = check_solutions(robot, q, batch)
        assert np.all(dist <= 1e-8 + 1e-13 / np.abs(q[:, 4] - g.k["phi5"])), (k, dist)


def test_q5_roots_keep_their_digits_next_to_the_double_root():
    """q5's roots phi5 -+ delta for the target axis w = Rot(h5, phi5 + d) h6: delta = |d| (d in (-pi, pi)) to
    the rounding of w, on random non-right wrists of both families, twists of any sizes and of one size.
    Where axes 4 and 6 line up at delta = 0 (twists of one size) delta keeps every digit (1e-14); from the
    cosine alone it kept only about 1e-16 / delta there (1e-10 at d = 1e-6)."""
    rng = np.random.default_rng(21)
    for family in FAMILIES:
        for equal in (False, True):
            arm = FAMILIES[family](rng, "mdh")
            g = (_equal_wrist_twists(arm, rng) if equal else _wrist_twists(arm, False, rng)).ik_geometry.pose
            k = g.k
            m = g.h[3] if family == "spherical wrist" else g.s4 * g.h[1]
            # (delta^2 to the rounding: 1e-8 from a double root where beta is not next to 0 is at its edge)
            cases = [c for t in (0.3, 2.0, 1e-3, 1e-6) for c in ((t, t), (-t, t), (PI - t, PI - t))]
            for d5, delta in cases + ([(1e-8, 1e-8), (-1e-8, 1e-8)] if equal else []):
                q5 = k["phi5"] + d5
                w = k["P5"] * math.cos(q5) + k["Q5"] * math.sin(q5) + k["Z5"]     # Rot(h5, q5) h6
                roots, ok, edge = _po._q5(g, tuple(m), tuple(np.array([x]) for x in w))
                assert ok.all() and not edge.any()
                got = (roots.t[:, 0] - k["phi5"]) * k["s5"]    # (noflip first: phi5 - s5 delta)
                # to 1e-16 / delta next to a double root (delta^2 is what w fixes), but where axes 4 and 6 line
                # up at delta = 0 (one size), w fixes delta itself there (the angle beta of w from h4)
                tol = 1e-14 + 1e-15 / (PI - delta) + (0.0 if equal else 1e-15 / delta)
                assert abs(got[1] - delta) <= tol and abs(got[0] + got[1]) <= 1e-15, (family, d5, got)
                assert abs(roots.c[1, 0] - math.cos(k["phi5"] + k["s5"] * delta)) <= tol


@pytest.mark.parametrize("name", ["kr6_r900", "puma560", "ur5e"])
def test_solutions_beside_a_wrist_singularity_hold_the_pose_on_a_tilted_base(name):
    """With the arm's axes off the world axes (a tilted base), a wrist 1e-9 ... 1e-5 rad from its
    singularity still gives solutions that hold the pose to 1e-13, batched and one pose at a time (q4
    was the atan2 of two products of short projections, which lost the pose by up to 2e-8 there)."""
    from kinedyn import Frame

    robot = getattr(kd, name)()
    robot = robot.replace(base=Frame.from_xyz_rpy([0.1, 0.2, 0.3], [0.3, -0.7, 1.1]))
    g = robot.ik_geometry.pose
    rng = np.random.default_rng(6)
    q = rng.uniform(-PI, PI, (1000, 6))
    q[:, 4] = g.k["phi5"] + rng.choice([-1.0, 1.0], 1000) * 10.0 ** rng.uniform(-9, -5, 1000)
    T = kd.fk(robot, q)
    for sol, Ts in [(kd.ik(robot, T), T)] + [(kd.ik(robot, T[i].copy()), T[i]) for i in range(50)]:
        F = kd.fk(robot, sol.q)
        err = np.abs(F - Ts[..., None, :, :]).max(axis=(-1, -2))[sol.reaches]
        assert sol.reaches.any(-1).all() and err.max() <= 1e-13, err.max()


@pytest.mark.parametrize("family", list(FAMILIES))
def test_flip_of_a_right_angled_wrist_is_the_noflip_turned_round(family):
    """With axis 5 at right angles to axes 4 and 6 (to axes 2 and 6 for three parallel axes) the batched
    path's flip slots are its noflip slots with q4 (theta = q2 + q3 + q4) and q6 a half turn on and q5
    mirrored about phi5: the identity the one-pose path takes the flip from."""
    rng = np.random.default_rng(9)
    for convention in ("mdh", "dh"):
        robot = _wrist_twists(FAMILIES[family](rng, convention), True)
        g = robot.ik_geometry.pose
        assert g.wrist_right_angles
        sol = kd.ik(robot, kd.fk(robot, rng.uniform(-PI, PI, (500, 6))))
        noflip, flip = sol.q[:, 0::2], sol.q[:, 1::2]
        ok = sol.reaches[:, 0::2] & sol.reaches[:, 1::2]
        ok &= wrapped(noflip[..., 4] - g.k["phi5"]) > 1e-3    # away from the singularity
        assert ok.sum() > 500
        np.testing.assert_allclose(wrapped(flip[..., 4] + noflip[..., 4] - 2 * g.k["phi5"])[ok], 0.0, atol=1e-9)
        np.testing.assert_allclose(wrapped(flip[..., 5] - noflip[..., 5] - PI)[ok], 0.0, atol=1e-9)
        if family == "spherical wrist":
            np.testing.assert_allclose(wrapped(flip[..., 3] - noflip[..., 3] - PI)[ok], 0.0, atol=1e-9)
            np.testing.assert_array_equal(flip[..., :3][ok], noflip[..., :3][ok])
        else:
            d = flip - noflip
            turn = d[..., 1] + g.s3 * d[..., 2] + g.s4 * d[..., 3]     # of theta = q2 + s3 q3 + s4 q4
            np.testing.assert_allclose(wrapped(turn - PI)[ok], 0.0, atol=1e-9)


@pytest.mark.parametrize("name", ["ur5e", "kr6_r900"])
def test_large_batches_are_solved_in_chunks_with_the_same_answers(name, monkeypatch):
    """A chunk budget shrunk to 7 poses puts chunk boundaries inside a small batch (as 2048-pose chunks
    do in a large one): the same angles, flags and reasons as one chunk, and the chunks were used."""
    from kinedyn import _batch

    robot = getattr(kd, name)()
    q = np.random.default_rng(1).uniform(-PI, PI, (60, 6))
    T = kd.fk(robot, q)
    T[5, :3, 3] += 5.0        # out of reach, inside a chunk
    whole = kd.ik(robot, T)
    assert whole.reachable.sum() == 59
    seen = []
    real = _batch.chunks

    def spy(count, size=None, *, width=1):
        out = list(real(count, size, width=width))
        seen.append(len(out))
        return iter(out)

    monkeypatch.setattr(_po, "chunks", spy)
    monkeypatch.setattr(_batch, "BUDGET", 7 * _po._WIDTH)
    part = kd.ik(robot, T)
    assert seen == [9, 1]     # 60 poses in chunks of 7, then the one out of reach (gathered from them all)
    np.testing.assert_array_equal(part.q, whole.q)
    np.testing.assert_array_equal(part.valid, whole.valid)
    np.testing.assert_array_equal(part.reason, whole.reason)
    np.testing.assert_array_equal(part.distance, whole.distance)
    assert kd.ik(robot, T[:14].reshape(2, 7, 4, 4)).q.shape == (2, 7, 8, 6)


def test_pose_ik_scratch_memory_is_bounded_by_the_chunk():
    """Memory beyond the result stays a few MB: 100,000 poses (the result 47 MB) need under 12 MB more
    at the peak, the chunk's scratch; unchunked, the working arrays of all poses at once (2.4 KB a
    pose, 240 MB here) would be alive beside it."""
    import tracemalloc

    robot = kd.kr6_r900()
    T = kd.fk(robot, np.random.default_rng(2).uniform(-PI, PI, (100_000, 6)))
    kd.ik(robot, T[:10])
    tracemalloc.start()
    try:
        sol = kd.ik(robot, T)
        held, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert sol.q.nbytes <= held
    assert peak - held < 12e6, (held, peak)


# -- degenerate cases, flagged and never NaN ----------------------------------------------------------
def test_wrist_singularity_of_an_offset_arm_frees_q4_only():
    robot = kd.kr6_r900()
    q = np.array([0.4, 0.3, -0.5, 0.7, 0.0, -0.2])  # q5 = 0: axes 4 and 6 in line
    T = kd.fk(robot, q)
    sol = kd.ik(robot, T, q0=[0, 0, 0, 0.3, 0, 0])
    assert "wrist singular" in sol.reason and "q4 set to 0.3" in sol.reason
    own = int(np.argmin(wrapped(sol.q[:, :3] - q[:3]).max(-1)))
    assert sol.valid[own] and abs(sol.q[own, 3] - 0.3) < 1e-12
    assert wrapped(sol.q[own, 3] + sol.q[own, 5] - q[3] - q[5]) < 1e-9   # only q4 + q6 is fixed
    np.testing.assert_allclose(kd.fk(robot, sol.q[sol.valid]), np.broadcast_to(T, (sol.valid.sum(), 4, 4)),
                               atol=1e-9)


def test_ur_q6_free_when_axis_6_lines_up_with_axes_2_to_4():
    robot = kd.ur5e()
    q = np.array([0.3, -1.0, 1.2, 0.4, 0.0, 0.5])  # q5 = 0: axis 6 parallel to axes 2, 3, 4
    T = kd.fk(robot, q)
    sol = kd.ik(robot, T, q0=[0, 0, 0, 0, 0, -0.7])
    assert "axis 6 parallel to axes 2-4" in sol.reason and "q6 set to -0.7" in sol.reason
    ok = sol.valid
    assert ok.any() and np.all(np.isfinite(sol.q))
    np.testing.assert_allclose(kd.fk(robot, sol.q[ok]), np.broadcast_to(T, (ok.sum(), 4, 4)), atol=1e-9)


def _pose(R_rpy, centre, c4):
    """A tool pose whose wrist centre is ``centre``, the flange c4 along the tool's z beyond it."""
    from kinedyn.transforms import rpy_to_matrix

    T = np.eye(4)
    T[:3, :3] = rpy_to_matrix(np.asarray(R_rpy, dtype=float))
    T[:3, 3] = np.asarray(centre, dtype=float) + c4 * T[:3, 2]
    return T


def test_shoulder_singularity_wrist_centre_on_axis_1():
    """An arm without shoulder offsets whose wrist centre is put on axis 1: q1 is free."""
    pi = PI
    rows = ((0.0, 0.0, 0.4, 0.0), (-pi / 2, 0.0, 0.0, -pi / 2), (0.0, 0.5, 0.0, pi / 2),
            (pi / 2, 0.0, 0.45, 0.0), (-pi / 2, 0.0, 0.0, 0.0), (pi / 2, 0.0, 0.0, 0.0))
    robot = Robot([Link(alpha=a, a=b, d=d, offset=o) for a, b, d, o in rows], tool=Frame.from_dh(0, 0, 0, 0.1))
    T = _pose([0.3, -0.4, 0.2], [0.0, 0.0, 1.0], 0.1)
    sol = kd.ik(robot, T, q0=[0.25, 0, 0, 0, 0, 0])
    assert sol.waist_axis and "q1 is free, set to 0.25" in sol.reason
    assert np.allclose(sol.q[:, 0], 0.25)
    ok = sol.valid
    assert ok.sum() >= 4
    np.testing.assert_allclose(kd.fk(robot, sol.q[ok]), np.broadcast_to(T, (ok.sum(), 4, 4)), atol=1e-9)


def test_elbow_stretched_is_a_boundary_and_beyond_it_out_of_reach_by_the_gap():
    """KR 6 R900: the wrist centre at the stretched arm's reach r_max = c2 + hypot(a2, c3) from the
    shoulder axis is on the boundary; 0.3 m further out it is out of reach by 0.3 m (the distance
    in the arm's plane, worked out here from the OPW parameters)."""
    a1, a2, c1, c2, c3, c4 = 0.025, -0.035, 0.400, 0.455, 0.420, 0.080
    r_max = c2 + math.hypot(a2, c3)
    robot = kd.kr6_r900()
    beta = 0.6
    on = _pose([0.2, 0.5, -0.3], [a1 + r_max * math.sin(beta), 0.0, c1 + r_max * math.cos(beta)], c4)
    sol = kd.ik(robot, on)
    assert sol.boundary and "arm stretched, elbow branches coincide" in sol.reason
    ok = sol.valid
    assert ok.any()
    np.testing.assert_allclose(kd.fk(robot, sol.q[ok]), np.broadcast_to(on, (ok.sum(), 4, 4)), atol=1e-9)
    r = r_max + 0.3
    far = _pose([0.2, 0.5, -0.3], [a1 + r * math.sin(beta), 0.0, c1 + r * math.cos(beta)], c4)
    sol = kd.ik(robot, far)
    assert not sol.reachable and not sol.valid.any() and np.all(np.isfinite(sol.q))
    assert abs(float(sol.distance) - 0.3) < 1e-12
    assert "the wrist centre is out of reach by 0.3 m" in sol.reason
    assert f"the stretched arm reaches {r_max:.4g} m" in sol.reason


def test_unreachable_inside_the_shoulder_offset_cylinder_by_how_much():
    """A spherical-wrist arm with a lateral offset b = 0.2 m along axis 2: wrist centres closer than
    0.2 m to axis 1 cannot be reached, by 0.2 m less their distance from it."""
    pi = PI
    rows = ((0.0, 0.0, 0.4, 0.0), (-pi / 2, 0.05, 0.2, -pi / 2), (0.0, 0.5, 0.0, pi / 2),
            (pi / 2, 0.0, 0.45, 0.0), (-pi / 2, 0.0, 0.0, 0.0), (pi / 2, 0.0, 0.0, 0.0))
    robot = Robot([Link(alpha=a, a=b, d=d, offset=o) for a, b, d, o in rows])
    assert abs(abs(robot.ik_geometry.pose.d1) - 0.2) < 1e-12
    T = np.eye(4)
    T[:3, 3] = [0.05, 0.0, 0.9]   # the wrist centre 0.05 m from axis 1
    sol = kd.ik(robot, T)
    assert not sol.reachable and np.all(np.isfinite(sol.q))
    assert abs(float(sol.distance) - 0.15) < 1e-12
    assert "out of reach by 0.15 m" in sol.reason and "cylinder of radius 0.2 m" in sol.reason


# -- built-in arms --------------------------------------------------------------------------------
@pytest.mark.parametrize(("name", "flange", "z_axis"), [
    ("ur5e", (-0.8172, -0.2329, 0.0628), (0, -1, 0)),      # (a2 + a3, -(d4 + d6), d1 - d5), UR's DH table
    ("ur10e", (-1.18425, -0.2907, 0.06085), (0, -1, 0)),
    ("panda", (0.088, 0.0, 0.926), (0, 0, -1)),             # Franka's MDH table: a7, d1 + d3 + d5 - d_flange
    ("kr6_r900", (-0.010, 0.0, 1.355), (0, 0, 1)),          # OPW zero pose: (a1 + a2, b, c1 + c2 + c3 + c4)
    ("puma560", (0.4521, -0.15005, 1.10363), (0, 0, 1)),    # Corke's Puma560 (with pedestal) at qz
])
def test_builtin_arms_at_their_zero_pose_match_their_sources(name, flange, z_axis):
    robot = getattr(kd, name)()
    T = kd.fk(robot, np.zeros(robot.dof))
    np.testing.assert_allclose(T[:3, 3], flange, atol=1e-5)
    np.testing.assert_allclose(T[:3, 2], z_axis, atol=1e-12)
    from kinedyn.model.presets import builtin_source

    assert builtin_source(name) and len(builtin_source(name)) > 40


def test_kr6_r900_wrist_centre_follows_the_opw_forward_equations():
    """Brandstoetter et al.'s forward equations of the wrist centre with KUKA's parameters, against
    kinedyn's DH model at random joint angles (joints 1-3 measured as in the paper)."""
    a1, a2, b, c1, c2, c3, c4 = 0.025, -0.035, 0.0, 0.400, 0.455, 0.420, 0.080
    robot = kd.kr6_r900()
    q = np.random.default_rng(0).uniform(-PI, PI, (50, 6))
    T = kd.fk(robot, q)
    centre = T[:, :3, 3] - c4 * T[:, :3, 2]
    psi3, k = math.atan2(a2, c3), math.hypot(a2, c3)
    t1, t2, t3 = q[:, 0], q[:, 1], q[:, 2]
    cx1 = c2 * np.sin(t2) + k * np.sin(t2 + t3 + psi3) + a1
    cz1 = c2 * np.cos(t2) + k * np.cos(t2 + t3 + psi3)
    ref = np.column_stack([cx1 * np.cos(t1) - b * np.sin(t1), cx1 * np.sin(t1) + b * np.cos(t1), cz1 + c1])
    np.testing.assert_allclose(centre, ref, atol=1e-12)


def _turn(axis, t):
    """Rotation matrices (N, 3, 3) about a unit axis by the angles t (N,)."""
    k = np.asarray(axis, float)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    t = np.asarray(t)[:, None, None]
    return np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * (K @ K)


def test_kr6_r900_limits_are_kukas_axis_ranges_in_kinedyns_angles():
    """The chain as KUKA's controller counts its axes A1..A6 (zero: arm stretched forward; A1 about -z,
    A2, A3, A5 about +y, A4, A6 about -x; joint origins from the data sheet's dimensions), written out
    here: at q = (-A1, A2 + 90 deg, A3, -A4, A5, -A6) kinedyn's model has the same flange point and the
    flange frame up to one constant turn, and its limits are the data sheet's ranges mapped that way."""
    deg = PI / 180
    origins = ([0, 0, 0.400], [0.025, 0, 0], [0.455, 0, 0], [0, 0, 0.035], [0.420, 0, 0], [0.080, 0, 0])
    axes = ([0, 0, -1], [0, 1, 0], [0, 1, 0], [-1, 0, 0], [0, 1, 0], [-1, 0, 0])
    ranges = ((-170, 170), (-190, 45), (-120, 156), (-185, 185), (-120, 120), (-350, 350))
    A = np.random.default_rng(6).uniform(*np.array(ranges).T * deg, (200, 6))
    R, p = np.broadcast_to(np.eye(3), (200, 3, 3)), np.zeros((200, 3))
    for o, ax, a in zip(origins, axes, A.T, strict=True):
        p = p + R @ np.array(o, float)
        R = R @ _turn(ax, a)
    sign, zero = np.array([-1, 1, 1, -1, 1, -1.0]), np.array([0, -90, 0, 0, 0, 0]) * deg
    q = sign * (A - zero)
    robot = kd.kr6_r900()
    T = kd.fk(robot, q)
    np.testing.assert_allclose(T[:, :3, 3], p, atol=1e-12)
    C = np.swapaxes(R, -1, -2) @ T[:, :3, :3]           # kinedyn's flange frame in KUKA's
    np.testing.assert_allclose(C, np.broadcast_to(C[0], C.shape), atol=1e-12)
    lim = np.sort(sign[:, None] * (np.array(ranges) * deg - zero[:, None]), axis=1)
    np.testing.assert_allclose(robot.joint_limits, lim, atol=1e-15)
    np.testing.assert_allclose(robot.joint_limits[1:3] / deg, [[-100, 135], [-120, 156]], atol=1e-12)


@pytest.mark.parametrize("name", ["ur5e", "ur10e", "kr6_r900", "puma560"])
def test_kinedyn_ik_on_builtin_6_axis_arms_reports_closed_form(name, capsys):
    from kinedyn.cli import main

    robot = getattr(kd, name)()
    q = np.array([0.3, -0.8, 0.9, 0.4, 0.7, -0.2])
    T = kd.fk(robot, q)
    from kinedyn.transforms import matrix_to_rpy

    rpy = matrix_to_rpy(T[:3, :3])
    code = main(["ik", *map(repr, T[:3, 3].tolist()), "--rpy", *map(repr, rpy.tolist()), "--robot", name])
    out = capsys.readouterr().out
    assert "(closed form, " in out.splitlines()[0] and "numeric" not in out
    assert code in (0, 1)


def test_panda_is_redundant_and_gets_the_solution_nearest_q0():
    robot = kd.panda()
    rng = np.random.default_rng(2)
    lim = robot.joint_limits
    q = rng.uniform(lim[:, 0] * 0.8 + lim[:, 1] * 0.2, lim[:, 0] * 0.2 + lim[:, 1] * 0.8, (5, 7))
    T = kd.fk(robot, q)
    near = q + rng.normal(0.0, 0.05, q.shape)
    sol = kd.ik(robot, T, q0=near)
    assert sol.branches == ("nearest",) and sol.valid.all()
    assert np.all("redundant arm" in n for n in sol.note)
    F = kd.fk(robot, sol.q[:, 0])
    np.testing.assert_allclose(F, T, atol=1e-9)
    assert np.all((sol.q[:, 0] >= lim[:, 0] - 1e-12) & (sol.q[:, 0] <= lim[:, 1] + 1e-12))
    # nearer to q0 than the joint vector that made the pose (which is itself a solution)
    d_sol = np.linalg.norm(sol.q[:, 0] - near, axis=-1)
    assert np.all(d_sol <= np.linalg.norm(q - near, axis=-1) + 1e-9)
    # and locally nearest: moving along the self-motion does not bring it closer
    J = kd.jacobian(robot, sol.q[:, 0])
    for i in range(len(q)):
        null = np.linalg.svd(J[i])[2][-1]   # the self-motion direction
        assert abs(null @ (sol.q[i, 0] - near[i])) < 1e-6


def test_numeric_search_keeps_starting_until_nothing_new_and_finds_all_eight():
    """With the closed form as the oracle: the numeric solver on the PUMA finds every one of the
    eight solutions on at least 99 of these 100 poses, every solution it returns is one of the
    eight, and it says its last round found nothing new."""
    robot = kd.puma560()
    q = np.random.default_rng(8).uniform(-PI, PI, (100, 6))
    T = kd.fk(robot, q)
    closed = kd.ik(robot, T)
    num = kd.ik(robot, T, method="numeric")
    found = 0
    for i in range(len(q)):
        got = num.q[i][num.valid[i]]
        want = closed.q[i][closed.valid[i]]
        found += all(wrapped(got - w).max(-1).min() < 1e-6 for w in want)
        assert all(wrapped(want - g).max(-1).min() < 1e-6 for g in got)
    assert found >= 99
    assert np.all(np.char.find(num.note.astype(str), "the last round found no new solution") >= 0)


def test_kinedyn_robot_names_the_source_and_the_closed_form(capsys):
    from kinedyn.cli import main

    assert main(["robot", "ur5e"]) == 0
    out = " ".join(capsys.readouterr().out.split())   # (the source is wrapped over lines)
    assert "inverse kinematics: positions numeric; poses closed form (three parallel axes)" in out
    assert "source: Kinematics and masses" in out and "Universal Robots" in out
    assert main(["robot", "panda"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "Gaz, Cognetti" in out and "poses numeric (redundant arm" in out


def test_kinedyn_ik_q0_picks_the_redundant_arms_answer(capsys):
    from kinedyn.cli import main

    robot = kd.panda()
    q = np.array([0.2, -0.3, 0.1, -2.0, 0.1, 1.8, 0.5])
    T = kd.fk(robot, q)
    from kinedyn.transforms import matrix_to_rpy

    args = ["ik", *map(repr, T[:3, 3].tolist()), "--rpy", *map(repr, matrix_to_rpy(T[:3, :3]).tolist()),
            "--robot", "panda", "--json", "--q0", *map(repr, (q + 0.01).tolist())]
    assert main(args) == 0
    import json

    doc = json.loads(capsys.readouterr().out)
    (row,) = doc["solutions"]
    assert row["branch"] == "nearest" and row["valid"] and "redundant arm" in doc["note"]
    assert np.abs(np.array(row["q"]) - q).max() < 0.05     # the nearby solution, not some other one
    assert main(["ik", "0.4", "0.2", "0.5", "--robot", "panda", "--q0", "0", "1"]) == 2
    assert "--q0 needs 7 values (one per joint of" in capsys.readouterr().err


@pytest.mark.parametrize("name", ["ur5e", "ur10e", "panda", "kr6_r900"])
def test_builtin_arms_written_by_init_read_back_the_same(name, tmp_path, capsys):
    from kinedyn.cli import main

    path = tmp_path / f"{name}.toml"
    assert main(["init", "--preset", name, str(path)]) == 0
    a, b = kd.load_robot(path), getattr(kd, name)()
    q = np.random.default_rng(0).uniform(-1, 1, (5, b.dof))
    np.testing.assert_array_equal(kd.fk(a, q), kd.fk(b, q))
    if b.has_inertia:
        np.testing.assert_allclose(kd.rnea(a, q, q, q), kd.rnea(b, q, q, q), rtol=1e-13, atol=1e-13)
    assert (a.ik_geometry.pose is None) == (b.ik_geometry.pose is None)


def test_a_half_turn_reads_180_deg_not_minus_180(capsys):
    """A half turn that the closed form finds as -pi + 4e-16 (rounding) reads pi: `kinedyn ik -0.4 -0.2 0.5
    --rpy 0 180 0 --deg` on the PUMA printed q4 = -180.000000 on its flip rows (q4's limits, -110 to 170 deg,
    hold neither turn, so the rule's (-pi, pi] decides); and over a grid of such poses no angle of any slot,
    batched or one pose at a time, lies within 1e-14 of -pi but where the joint's limits hold it there (and
    not at pi)."""
    from kinedyn.cli import main
    from kinedyn.transforms import rpy_to_matrix

    assert main(["ik", "-0.4", "-0.2", "0.5", "--rpy", "0", "180", "0", "--deg", "--robot", "puma560"]) == 0
    rows = [line.split() for line in capsys.readouterr().out.splitlines()[2:]]
    assert len(rows) == 8 and all(len(r) >= 7 for r in rows)
    q4 = [float(r[4]) for r in rows]
    assert "-180.000000" not in " ".join(" ".join(r) for r in rows)
    assert sorted(q4) == [0.0] * 4 + [180.0] * 4
    robot = kd.puma560()
    T = np.broadcast_to(np.eye(4), (13, 13, 3, 4, 4)).copy()
    T[..., :3, :3] = rpy_to_matrix(np.radians([0.0, 180.0, 0.0]))
    g = np.arange(-0.6, 0.61, 0.1)
    T[..., :3, 3] = np.stack(np.broadcast_arrays(g[:, None, None], g[None, :, None], np.array([0.2, 0.5, 0.8])), -1)
    T = T.reshape(-1, 4, 4)
    batch = kd.ik(robot, T)
    assert batch.reachable.sum() > 100
    lo, hi = robot.joint_limits.T

    def forced(q):   # a value at -pi (to 1e-14) only where the limits hold it and not its turn up, pi
        at = np.abs(q + PI) <= 1e-14
        return np.all(~at | ((q >= lo - 1e-9) & (q + 2 * PI > hi)))
    assert forced(batch.q) and (batch.q == PI).sum() > 100 and np.all(batch.q[np.abs(batch.q) <= PI] > -PI)
    for i in range(0, len(T), 7):
        assert forced(kd.ik(robot, T[i].copy()).q)
    F = kd.fk(robot, batch.q)
    assert np.abs(F - T[:, None])[batch.reaches].max() < 1e-13
