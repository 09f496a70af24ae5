"""Audit 2: closed-form tool-pose IK of the three 6R families (PUMA-like spherical wrist with a lateral
shoulder offset, OPW-like offset wrist, UR-like three parallel axes) against EAIK, an independent
analytic solver (the optional oracle ``eaik``: these tests fail, not skip, without it).

EAIK's arm is built here from the DH definition (tests/audit_arms.py's frames, not kinedyn's
``zero_pose_axes``), on the built-in arms and on random arms of each family with joints turning the
other way and with random joint limits. Singular poses (wrist, shoulder, stretched elbow) are found
here by geometry (scipy), and the 'out of reach by' numbers are recomputed from the geometry.
"""

import math

import numpy as np
import pytest
from audit_arms import dh_fk, dh_frames
from scipy.optimize import least_squares, minimize_scalar
from test_ik_pose import _wrist_twists, opw_arm, parallel_arm

import kinedyn as kd

PI = math.pi
BUILTINS = {"puma560": kd.puma560, "kr6_r900": kd.kr6_r900, "ur5e": kd.ur5e, "ur10e": kd.ur10e}


def wrapped(d):
    return np.abs((np.asarray(d) + PI) % (2 * PI) - PI)


def eaik_arm(robot):
    """EAIK's arm (H, P form) from the DH frames at q = 0: joint i turns about +-z of link frame i - 1
    (standard DH) or i (modified DH), its direction's sign; EAIK's tool frame is the world's at q = 0,
    so targets are turned by T0's rotation. EAIK 1.2.2 gets parallel axes that point opposite ways
    wrong: those axes are turned round (``flip``, their angles change sign)."""
    import eaik.IK_HP as eaik

    F = dh_frames(robot, np.zeros(robot.dof))
    before = [np.array(robot.T_world_base), *F[:-1]]
    frames = F if robot.convention == "mdh" else before
    H = np.array([lk.direction * T[:3, 2] for lk, T in zip(robot.links, frames, strict=True)])
    O = np.array([T[:3, 3] for T in frames])
    T0 = F[-1] @ np.array(robot.T_tool)
    flip = np.where(np.abs(np.cross(H, H[1])).sum(-1) < 1e-9, np.sign(H @ H[1]), 1.0)
    P = np.vstack([O[0], np.diff(O, axis=0), T0[:3, 3] - O[-1]])
    bot = eaik.HPRobot(H * flip[:, None], P)

    def solve(T):
        Te = np.array(T, dtype=float)
        Te[:3, :3] = Te[:3, :3] @ T0[:3, :3].T
        res = bot.IK(Te)
        if not res.num_solutions():
            return []
        return [x * flip for x, ls in zip(res.Q, res.is_LS, strict=True) if not ls]

    return bot, solve


def distinct(qs, tol=1e-6):
    qs = list(qs)
    return [x for j, x in enumerate(qs) if all(wrapped(x - y).max() > tol for y in qs[:j])]


def in_limits_turn(x, robot):
    """The turn of each angle of x inside the robot's limits (None if some joint has none)."""
    out = []
    for v, (lo, hi), lk in zip(x, robot.joint_limits, robot.links, strict=True):
        if not lk.is_revolute:
            ok = lo - 1e-9 <= v <= hi + 1e-9
            out.append(v)
        else:
            ks = [k for k in range(-3, 4) if lo - 1e-9 <= v + 2 * PI * k <= hi + 1e-9]
            ok = bool(ks)
            out.append(v + 2 * PI * min(ks, key=abs) if ks else v)
        if not ok:
            return None
    return np.array(out)


def check_against_eaik(robot, solve, q, tol=1e-6):
    """On the poses of q (m, 6): kinedyn's reaching slots and EAIK's solutions are the same set (mod 2 pi);
    the valid ones are exactly EAIK's that have a turn inside the limits, each at that turn."""
    T = kd.fk(robot, q)
    sol = kd.ik(robot, T)
    assert np.all(np.isfinite(sol.q))
    lim = np.asarray(robot.joint_limits)
    for i in range(len(q)):
        theirs = distinct(solve(T[i]))
        ours = distinct(sol.q[i][sol.reaches[i]])
        assert len(ours) == len(theirs), (robot.name, i, len(ours), len(theirs))
        for x in theirs:
            assert wrapped(np.asarray(ours) - x).max(-1).min() < tol, (robot.name, i)
        valid = sol.q[i][sol.valid[i]]
        assert np.all(valid >= lim[:, 0] - 1e-9) and np.all(valid <= lim[:, 1] + 1e-9)
        want = [y for y in (in_limits_turn(x, robot) for x in theirs) if y is not None]
        assert len(distinct(valid)) == len(want), (robot.name, i)
        for y in want:  # at the turn nearest 0 of those inside the limits
            assert np.abs(valid - y).max(-1).min() < tol, (robot.name, i, y)
        assert sol.reachable[i]


@pytest.mark.parametrize("name", list(BUILTINS))
def test_built_in_arms_have_eaiks_solutions_within_their_limits(name):
    robot = BUILTINS[name]()
    bot, solve = eaik_arm(robot)
    fam = {"three parallel axes": "6R-THREE_INNER_PARALLEL",
           "spherical wrist": "6R-SPHERICAL_SECOND_TWO_PARALLEL"}[robot.ik_geometry.pose.family]
    assert bot.getKinematicFamily() == fam
    rng = np.random.default_rng(7)
    lim = np.asarray(robot.joint_limits)
    q = rng.uniform(np.maximum(lim[:, 0], -PI), np.minimum(lim[:, 1], PI), (60, 6))
    check_against_eaik(robot, solve, q)


def _reversed_and_limited(rng, robot):
    """The same arm family with random joints turning the other way and random limits that still hold
    the middle of the range."""
    links = []
    for lk in robot.links:
        lo, hi = -rng.uniform(0.5, 3.5), rng.uniform(0.5, 3.5)
        links.append(lk.replace(direction=int(rng.choice([-1, 1])), limits=(lo, hi)))
    return robot.replace(links=links, name=robot.name + " reversed, limited")


@pytest.mark.parametrize("family", ["opw", "puma", "parallel"])
def test_random_arms_of_each_family_with_reversed_joints_and_limits_match_eaik(family):
    rng = np.random.default_rng({"opw": 11, "puma": 12, "parallel": 13}[family])
    for k in range(4):
        conv = ("dh", "mdh")[k % 2]
        if family == "parallel":
            base = parallel_arm(rng, conv)
        else:
            base = opw_arm(rng, conv)
            if family == "puma":  # PUMA layout: no shoulder offset a1 and a lateral offset d2 + d3 instead
                i1 = 0 if conv == "dh" else 1
                links = list(base.links)
                links[i1] = links[i1].replace(a=0.0)
                links[i1 + 1] = links[i1 + 1].replace(d=rng.uniform(0.1, 0.3))
                base = base.replace(links=links)
        robot = _reversed_and_limited(rng, base)
        assert robot.ik_geometry.pose is not None
        _, solve = eaik_arm(robot)
        q = rng.uniform(-1, 1, (40, 6)) * np.minimum(np.abs(np.asarray(robot.joint_limits)).min(1), PI)
        check_against_eaik(robot, solve, q)


# -- singular poses, found here by geometry ----------------------------------------------------------
def _fk_ok(robot, sol, T):
    F = kd.fk(robot, sol.q[sol.reaches])
    assert len(F) > 0
    assert np.abs(F - T).max() < 1e-9


def _stretched_q3(robot, q, shoulder, wrist):
    """q3 that puts the wrist point (origin of link frame ``wrist``) farthest from the shoulder point."""
    def neg(x):
        qq = np.array(q, dtype=float)
        qq[2] = x
        F = dh_frames(robot, qq)
        return -np.linalg.norm(F[wrist][:3, 3] - F[shoulder][:3, 3])
    return minimize_scalar(neg, bounds=(-PI, PI), method="bounded", options={"xatol": 1e-12}).x


WRIST_SINGULAR_Q = np.array([0.3, 0.5, -0.4, 0.7, 0.0, 0.2])  # q5 = 0: axes 4 and 6 (UR: 6 and 2-4) in line


@pytest.mark.parametrize("name, near", [("puma560", False), ("kr6_r900", False), ("ur5e", True)])
def test_wrist_singular_pose_is_flagged_and_keeps_the_free_sum(name, near):
    """(The UR's without q0 is below: q6 = 0 there loses the singular branch.)"""
    robot = BUILTINS[name]()
    q = WRIST_SINGULAR_Q
    T = kd.fk(robot, q)
    sol = kd.ik(robot, T, q0=q if near else None)
    assert sol.reaches.all()
    assert sol.reason.startswith("wrist singular") and np.all(np.isfinite(sol.q))
    _fk_ok(robot, sol, T)
    # only a sum is fixed: compare the fixed joints and the sum with q's and with EAIK's answers
    if name.startswith("ur"):
        key = lambda x: np.r_[x[0], x[4], x[1] + x[2] + x[3] + x[5]]  # noqa: E731
        assert "q2 + q3 + q4 + q6" in sol.reason
    else:
        key = lambda x: np.r_[x[0], x[1], x[2], x[4], x[3] + x[5]]  # noqa: E731
        assert "q4 + q6" in sol.reason
    ours = np.array([key(x) for x in sol.q[sol.reaches]])
    assert wrapped(ours - key(q)).max(-1).min() < 1e-7
    _, solve = eaik_arm(robot)
    for x in solve(T):
        F = kd.fk(robot, x)
        if np.abs(F - T).max() < 1e-8:       # EAIK's exact answers at the singularity
            assert wrapped(ours - key(x)).max(-1).min() < 1e-6


def test_ur_wrist_singular_pose_without_q0_keeps_its_singular_branch():
    robot = kd.ur5e()
    T = kd.fk(robot, WRIST_SINGULAR_Q)
    sol = kd.ik(robot, T)
    assert sol.reason.startswith("wrist singular")
    assert np.abs(sol.q[sol.reaches][:, 4]).min() < 1e-9, "no reaching slot with q5 = 0 (the pose's own)"


@pytest.mark.parametrize("name", ["puma560", "kr6_r900", "ur5e"])
def test_stretched_elbow_is_flagged_on_the_boundary(name):
    robot = BUILTINS[name]()
    q = np.array([0.3, 0.5, -0.4, 0.7, 0.6, 0.2])
    if name == "ur5e":
        q[2] = 0.0           # a2, a3 in line
    else:                    # shoulder on axis 2: link frame 1 (DH) or 2 (MDH); wrist centre: frame 5's origin
        q[2] = _stretched_q3(robot, q, 0 if robot.convention == "dh" else 1, 4)
    T = kd.fk(robot, q)
    sol = kd.ik(robot, T)
    assert sol.boundary and sol.reachable and "arm stretched" in sol.reason
    assert np.all(np.isfinite(sol.q))
    _fk_ok(robot, sol, T)
    assert wrapped(sol.q[sol.reaches] - q).max(-1).min() < 1e-5   # (the elbow angle is a double root)


def test_wrist_centre_on_the_waist_axis_is_flagged_and_every_slot_reaches():
    robot = kd.kr6_r900()

    def off_axis(x):
        return dh_frames(robot, np.array([0.3, x[0], x[1], 0.7, 0.6, 0.2]))[4][:2, 3]
    x = least_squares(off_axis, [0.2, -0.5], xtol=1e-15, ftol=1e-15, gtol=1e-15).x
    q = np.array([0.3, x[0], x[1], 0.7, 0.6, 0.2])
    assert np.abs(off_axis(x)).max() < 1e-12
    T = kd.fk(robot, q)
    sol = kd.ik(robot, T)
    assert sol.waist_axis and "shoulder singularity" in sol.reason and np.all(np.isfinite(sol.q))
    assert np.all(sol.q[:, 0] == 0.0)     # q1 free, set to 0 (q0 not given)
    _fk_ok(robot, sol, T)
    sol = kd.ik(robot, T, q0=q)
    assert np.all(sol.q[:, 0] == pytest.approx(0.3))
    assert wrapped(sol.q[sol.reaches] - q).max(-1).min() < 1e-6


def test_ur_wrist_point_on_the_offset_cylinder_is_flagged():
    robot = kd.ur5e()
    T = kd.fk(robot, np.array([0.3, 0.5, -0.4, 0.7, 0.6, 0.2]))
    d4, d6 = robot.links[3].d, robot.links[5].d
    # move the tool so that the wrist point (T's point - d6 z6) is exactly d4 from axis 1
    wp = T[:3, 3] - d6 * T[:3, 2]
    wp[:2] *= d4 / np.hypot(*wp[:2])
    T[:3, 3] = wp + d6 * T[:3, 2]
    sol = kd.ik(robot, T)
    assert sol.boundary and sol.reachable and "shoulder-offset cylinder" in sol.reason
    assert np.all(np.isfinite(sol.q))
    _fk_ok(robot, sol, T)


# -- out of reach: how far, by geometry -------------------------------------------------------------
def _numbers(reason):
    import re
    return [float(x) for x in re.findall(r"(\d+(?:\.\d+)?) m\b", reason)]


@pytest.mark.parametrize("name", ["puma560", "kr6_r900"])
def test_out_of_reach_by_is_the_wrist_centres_distance_to_its_workspace(name):
    """A spherical wrist turns the tool any way about the wrist centre, so a pose is out of reach by the
    wrist centre's distance to the points q1..q3 put it at: found here by least squares from many
    starts (no kinedyn code), and the text's numbers from the DH lengths."""
    robot = BUILTINS[name]()
    rng = np.random.default_rng(3)
    d6 = np.array(robot.T_tool)[:3, 3] if robot.convention == "mdh" else np.r_[0, 0, robot.links[5].d]
    for scale, xy in [(2.5, None), (1.0, (0.01, 0.02))]:
        T = kd.fk(robot, np.array([0.3, 0.5, -0.4, 0.7, 0.6, 0.2]))
        if xy is None:
            T[:3, 3] *= scale
        else:
            T[:2, 3] = xy
        wc = T[:3, 3] - T[:3, :3] @ (d6 + (np.array(robot.T_tool)[:3, 3] if robot.convention == "dh" else 0))
        sol = kd.ik(robot, T)

        def gap(x, wc=wc):
            return dh_frames(robot, np.r_[x, 0.0, 0.0, 0.0])[4][:3, 3] - wc
        best = min(np.linalg.norm(least_squares(gap, s, xtol=1e-14, ftol=1e-14).fun)
                   for s in rng.uniform(-PI, PI, (12, 3)))
        if name == "puma560" and xy is not None:
            assert not sol.reachable and "inside the cylinder" in sol.reason
            r = robot.links[1].d + robot.links[2].d     # the lateral offset d2 + d3
            assert _numbers(sol.reason)[1:] == pytest.approx([math.hypot(*wc[:2]), r], rel=2e-3)
        elif xy is not None:     # kr6: no lateral offset, a point near axis 1 is reachable
            assert sol.reachable and best < 1e-9
            continue
        else:
            assert not sol.reachable and "stretched arm reaches" in sol.reason
            if robot.convention == "dh":   # PUMA: upper arm a2, forearm (a3, d4)
                L = robot.links[1].a + math.hypot(robot.links[2].a, robot.links[3].d)
            else:                          # KR: upper arm a2, forearm (a3, d4) in rows 3, 4
                L = robot.links[2].a + math.hypot(robot.links[3].a, robot.links[3].d)
            assert _numbers(sol.reason)[2] == pytest.approx(L, rel=1e-3)
            # the text's distance in the arm's plane: rho' = |(sqrt(|wc_xy|^2 - d^2) - a1, z - z_shoulder)|
            d = robot.links[1].d + robot.links[2].d if robot.convention == "dh" else 0.0
            z_sh = dh_frames(robot, np.zeros(6))[0 if robot.convention == "dh" else 1][2, 3]
            a1 = robot.links[0].a if robot.convention == "dh" else robot.links[1].a   # the shoulder offset
            rho = math.hypot(math.sqrt(wc[0] ** 2 + wc[1] ** 2 - d**2) - a1, wc[2] - z_sh)
            assert _numbers(sol.reason)[1] == pytest.approx(rho, rel=1e-3)
            if d:   # a lateral offset: the nearest point is off the arm's plane, nearer than rho' - L
                assert best == pytest.approx(math.hypot(rho, d) - math.hypot(L, d), rel=1e-9)
                assert best < rho - L - 1e-3
        assert sol.distance == pytest.approx(best, rel=1e-9)
        assert _numbers(sol.reason)[0] == pytest.approx(best, rel=2e-3)
        if xy is None and not d:   # the slots hold the arm at the nearest reachable point (in its plane)
            wc_slots = np.array([dh_frames(robot, x)[4][:3, 3] for x in sol.q])
            assert np.linalg.norm(wc_slots - wc, axis=-1).min() == pytest.approx(best, rel=1e-9)


def test_puma_out_of_reach_distance_is_the_distance_to_the_workspace():
    """The PUMA (axes 1 and 2 meeting, lateral offset d = d2 + d3): the wrist centre reaches the shell
    |x - S| <= sqrt(L^2 + d^2) about the shoulder point S, so a far one is out of reach by
    sqrt(rho'^2 + d^2) - sqrt(L^2 + d^2) (1.9008 m here; rho' - L, in the arm's plane, is 1.9097 m),
    found again by least squares over q1..q3 from many starts, and the pose's own distance by SLSQP
    (the tool's position error least with its orientation held)."""
    robot = kd.puma560()
    q = np.array([0.3, 0.5, -0.4, 0.7, 0.6, 0.2])
    T = kd.fk(robot, q)
    wc = dh_frames(robot, q)[4][:3, 3] + 1.5 * T[:3, 3]    # the wrist centre moves with the tool point
    T[:3, 3] *= 2.5
    sol = kd.ik(robot, T)

    def gap(x):
        return dh_frames(robot, np.r_[x, 0.0, 0.0, 0.0])[4][:3, 3] - wc
    rng = np.random.default_rng(3)
    best = min(np.linalg.norm(least_squares(gap, s, xtol=1e-14, ftol=1e-14).fun) for s in rng.uniform(-PI, PI, (12, 3)))
    S = dh_frames(robot, np.zeros(6))[0][:3, 3]            # axes 1 and 2 meet at frame 1's origin
    d = robot.links[1].d + robot.links[2].d
    L = robot.links[1].a + math.hypot(robot.links[2].a, robot.links[3].d)
    assert best == pytest.approx(np.linalg.norm(wc - S) - math.hypot(L, d), rel=1e-12)
    assert sol.distance == pytest.approx(best, rel=1e-12)
    assert sol.distance == pytest.approx(nearest_with_orientation(robot, T, sol.q), rel=1e-12)
    assert f"out of reach by {best:.4g} m" in sol.reason


def nearest_with_orientation(robot, T, starts, extra=3, seed=0):
    """How far the pose T's position is from the positions the arm reaches with T's orientation: the least
    |p(q) - p| subject to R(q) = R, by SLSQP from each start (and ``extra`` random ones); p(q), R(q) from
    the DH definitions here (audit_arms.dh_fk), kinedyn's Jacobian only as the search's gradient."""
    from scipy.optimize import minimize

    Rt, pt = T[:3, :3], T[:3, 3]

    def turn(x):
        S = dh_fk(robot, x)[:3, :3] @ Rt.T
        return 0.5 * np.array([S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1]])

    def cost(x):
        d = dh_fk(robot, x)[:3, 3] - pt
        return 0.5 * d @ d, kd.jacobian(robot, x)[:3].T @ d

    best = np.inf
    for s in [*distinct(starts), *np.random.default_rng(seed).uniform(-PI, PI, (extra, robot.dof))]:
        r = minimize(cost, s, jac=True, method="SLSQP", options={"ftol": 1e-20, "maxiter": 25},
                     constraints=[{"type": "eq", "fun": turn, "jac": lambda x: kd.jacobian(robot, x)[3:]}])
        if np.abs(turn(r.x)).max() < 1e-12:
            best = min(best, math.sqrt(2.0 * r.fun))
    return best


def test_ur_out_of_reach_by_is_the_distance_to_what_the_arm_reaches_with_that_orientation():
    """UR: the pose fixes the wrist point wp = p - d6 z6; with axis 2's direction a2 from q1 (wp at the
    lateral offset d4 along it) axis 5 is +-(a2 x z6), and the point of axis 4 is wp - d5 z5, whose
    in-plane distance from axis 2 less a2 + a3 is the gap at those q1 (the message's numbers). The
    distance is less: the least over every q1 of the point's distance to what the arm reaches there
    (out of that plane by the lateral offset d4), found again by SLSQP (1.0735 m; the in-plane gap 1.0874 m)."""
    robot = kd.ur5e()
    T = kd.fk(robot, np.array([0.3, 0.5, -0.4, 0.7, 0.6, 0.2]))
    T[:3, 3] *= 2.5
    sol = kd.ik(robot, T)
    d1, a2, a3, d4, d5, d6 = (robot.links[0].d, robot.links[1].a, robot.links[2].a, robot.links[3].d,
                              robot.links[4].d, robot.links[5].d)
    wp = T[:3, 3] - d6 * T[:3, 2]
    rho, phi = math.hypot(*wp[:2]), math.atan2(wp[1], wp[0])
    excess = []
    for q1 in (phi + math.asin(d4 / rho), phi + PI - math.asin(d4 / rho)):
        ax2 = np.array([math.sin(q1), -math.cos(q1), 0.0])
        assert wp @ ax2 == pytest.approx(d4)
        for s in (1, -1):
            z5 = s * np.cross(ax2, T[:3, 2])
            v = wp - d5 * z5 / np.linalg.norm(z5) - np.array([0.0, 0.0, d1])
            excess.append(np.linalg.norm(v - (v @ ax2) * ax2) - (abs(a2) + abs(a3)))
    assert not sol.reachable
    best = nearest_with_orientation(robot, T, sol.q)
    assert sol.distance == pytest.approx(best, rel=1e-12)
    assert best < min(excess) - 1e-3
    assert _numbers(sol.reason)[0] == pytest.approx(best, rel=2e-3)
    assert _numbers(sol.reason)[2] == pytest.approx(abs(a2) + abs(a3), rel=1e-3)


def test_ur_out_of_reach_text_names_the_point_its_distance_is_of():
    """The UR message's in-plane distance is axis 4's point's (the planar arm reaches that point), and it
    says so: 1.905 m on the UR5e, where the wrist point's own would be 1.935 m."""
    robot = kd.ur5e()
    T = kd.fk(robot, np.array([0.3, 0.5, -0.4, 0.7, 0.6, 0.2]))
    T[:3, 3] *= 2.5
    sol = kd.ik(robot, T)
    d1, d4, d5, d6 = robot.links[0].d, robot.links[3].d, robot.links[4].d, robot.links[5].d
    wp = T[:3, 3] - d6 * T[:3, 2]
    rho, phi = math.hypot(*wp[:2]), math.atan2(wp[1], wp[0])
    best = None
    for q1 in (phi + math.asin(d4 / rho), phi + PI - math.asin(d4 / rho)):
        ax2 = np.array([math.sin(q1), -math.cos(q1), 0.0])
        for s in (1, -1):
            z5 = s * np.cross(ax2, T[:3, 2])
            v = wp - d5 * z5 / np.linalg.norm(z5) - np.array([0.0, 0.0, d1])
            dist = np.linalg.norm(v - (v @ ax2) * ax2)
            best = dist if best is None or dist < best else best
    assert "the point of axis 4 that the pose fixes is" in sol.reason
    assert _numbers(sol.reason)[1] == pytest.approx(best, rel=2e-3)


def _axis_6_along_axis_2(robot, q):
    """q with q5 at the arm's phi5 (or phi5 + pi): axis 6 parallel to axis 2, checked on the Jacobian's axes."""
    x = q.copy()
    x[4] = robot.ik_geometry.pose.k["phi5"] + PI * (q[4] > 0)
    w = kd.jacobian(robot, x)[3:]
    assert np.linalg.norm(np.cross(w[:, 1], w[:, 5])) < 1e-12
    return x


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_a_free_q6_is_turned_until_the_arm_reaches(convention):
    """Three parallel axes with the wrist singular (axis 6 along axis 2, q6 free): a slot whose free value
    (0) leaves the planar arm short of axis 4's point takes a q6 that reaches. Without q0, at least as many
    slots reach as with q0 = the pose's own joints, every one holds the pose (FK), and the message gives the
    q6 taken."""
    rng = np.random.default_rng(11)
    moved = 0
    for _ in range(8):
        robot = _wrist_twists(parallel_arm(rng, convention), right=True)   # (axis 6 can turn along axis 2)
        q = np.array([_axis_6_along_axis_2(robot, x) for x in rng.uniform(-PI, PI, (6, 6))])
        T = kd.fk(robot, q)
        plain, near = kd.ik(robot, T), kd.ik(robot, T, q0=q)
        assert all(r.startswith("wrist singular") or "; wrist singular" in r for r in plain.reason)
        assert np.all(plain.valid.sum(-1) >= near.valid.sum(-1))
        err = np.abs(kd.fk(robot, plain.q) - T[:, None]).max((-1, -2))
        assert err[plain.valid].max() < 1e-9
        for i in range(len(q)):
            if "falls short" in plain.reason[i]:
                moved += 1
                taken = float(plain.reason[i].split("q6 set to ")[1].split(",")[0])
                assert np.abs(wrapped(plain.q[i][plain.valid[i]][:, 5] - taken)).min() < 1e-3
    assert moved > 0     # the case arises in this sample


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_out_of_reach_by_on_random_offset_arms_is_the_distance_to_the_workspace(convention):
    """Random spherical-wrist arms with a shoulder offset a1 and lateral offsets (axis 1 square to axis 2 or
    not; right-angle wrists, so that any orientation turns about the wrist centre): wrist centres far out,
    near axis 1 and next to the shoulder are out of reach by their distance to the points q1..q3 put the
    wrist centre at, found again by least squares over q1..q3 from many starts (this file's DH frames)."""
    rng = np.random.default_rng(23)
    seen = 0
    for k in range(4):
        robot = _wrist_twists(opw_arm(rng, convention, square=k % 2 == 0), right=True)
        q = rng.uniform(-PI, PI, 6)
        T0 = kd.fk(robot, q)
        wc0 = dh_frames(robot, q)[4][:3, 3]
        o1 = dh_frames(robot, np.zeros(6))[0 if convention == "mdh" else 0]
        z1 = (np.array(robot.T_world_base) if convention == "dh" else o1)[:3, 2]
        base = (np.array(robot.T_world_base) if convention == "dh" else o1)[:3, 3]
        shoulder = dh_frames(robot, q)[0 if convention == "dh" else 1][:3, 3]
        moves = [wc0 + 2.5 * robot.reach * rng.normal(size=3) / 1.7,       # far out
                 base + (wc0 - base) @ z1 * z1 + 0.01 * rng.normal(size=3),  # next to axis 1
                 shoulder + 0.02 * rng.normal(size=3)]                      # next to the shoulder
        for wc in moves:
            T = T0.copy()
            T[:3, 3] += wc - wc0
            sol = kd.ik(robot, T)
            starts = [*distinct(sol.q[:, :3]), *np.random.default_rng(1).uniform(-PI, PI, (4, 3))]

            def gap(x, wc=wc, robot=robot):
                return dh_frames(robot, np.r_[x, 0.0, 0.0, 0.0])[4][:3, 3] - wc
            best = min(np.linalg.norm(least_squares(gap, s, xtol=1e-12, ftol=1e-12, gtol=1e-12).fun) for s in starts)
            if best < 1e-9:
                assert sol.reachable, (k, wc)
                continue
            seen += 1
            # no farther than the search's nearest point (which the arm reaches), and short of it by no more
            # than the search's own convergence (next to axis 1 the least over q1 lies in a flat valley)
            assert not sol.reachable and best * (1 - 1e-6) <= sol.distance <= best * (1 + 1e-12), (k, wc)
            assert _numbers(sol.reason)[0] == pytest.approx(best, rel=2e-3)
    assert seen >= 8


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_out_of_reach_by_on_random_ur_like_arms_is_the_distance_with_that_orientation(convention):
    """Random arms of three parallel axes (right-angle wrists) with poses moved far out: out of reach by the
    least distance of the target's position to what the arm reaches with its orientation (SLSQP)."""
    rng = np.random.default_rng(29)
    for _ in range(2):
        robot = _wrist_twists(parallel_arm(rng, convention), right=True)
        T = kd.fk(robot, rng.uniform(-PI, PI, 6))
        T[:3, 3] += 2.0 * robot.reach * rng.normal(size=3) / 1.7
        sol = kd.ik(robot, T)
        assert not sol.reachable
        best = nearest_with_orientation(robot, T, sol.q)
        assert sol.distance == pytest.approx(best, rel=1e-9)
