"""Closed-form pose IK of 6R arms for poses out of reach: every slot holds the configuration nearest the
target (the tool's orientation the target's, its position as near as the arm takes it there), and the
nearest slot's tool point is ``distance`` from the target.

Checked by an independent route: SLSQP (scipy) minimising |p(q) - p| subject to R(q) = R from many random
starts finds nothing nearer than ``distance`` and comes down to it; started from each slot it does not move
(each slot is its side's nearest); p(q), R(q) from tests/audit_arms.py's DH frames. On the built-in arms and
on random arms of the three families (spherical wrist with a shoulder offset, the PUMA's layout with axes 1
and 2 meeting, three parallel axes), with right-angle wrists (any orientation turns about the wrist point).
"""

import dataclasses
import math

import numpy as np
import pytest
from audit_arms import dh_fk
from scipy.optimize import minimize
from test_ik_pose import _wrist_twists, opw_arm, parallel_arm

import kinedyn as kd

PI = math.pi
BUILTINS = {"puma560": kd.puma560, "kr6_r900": kd.kr6_r900, "ur5e": kd.ur5e, "ur10e": kd.ur10e}


def puma_arm(rng, convention):
    """A random spherical-wrist arm whose axes 1 and 2 meet (the PUMA's layout: no shoulder offset a1),
    with its lateral offset along axis 2 kept."""
    robot = opw_arm(rng, convention)
    links = list(robot.links)
    i = 1 if convention == "mdh" else 0          # the row whose a is the common normal of axes 1 and 2
    links[i] = dataclasses.replace(links[i], a=0.0)
    return robot.replace(links=links)


FAMILIES = {"opw": opw_arm, "puma": puma_arm, "ur": parallel_arm}


def _turn(robot, x, Rt):
    S = dh_fk(robot, x)[:3, :3] @ Rt.T
    return 0.5 * np.array([S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1]])


def nearest_with_orientation(robot, T, starts):
    """For each start, SLSQP's least |p(q) - p| subject to R(q) = R (inf where it ends off the constraint):
    (n_starts,). The Jacobian is kinedyn's, used only as the search's gradient."""
    Rt, pt = T[:3, :3], T[:3, 3]

    def cost(x):
        d = dh_fk(robot, x)[:3, 3] - pt
        return 0.5 * d @ d, kd.jacobian(robot, x)[:3].T @ d

    out = []
    for s in starts:
        r = minimize(cost, s, jac=True, method="SLSQP", options={"ftol": 1e-14, "maxiter": 60},
                     constraints=[{"type": "eq", "fun": lambda x: _turn(robot, x, Rt),
                                   "jac": lambda x: kd.jacobian(robot, x)[3:]}])
        ok = np.abs(_turn(robot, r.x, Rt)).max() < 1e-10
        out.append(math.sqrt(2.0 * r.fun) if ok else np.inf)
    return np.array(out)


def check_nearest(robot, T, sol, rng, n_random=8, rel=1e-9):
    """The slots of an out-of-reach pose: their tool frames hold T's orientation, the nearest slot's tool
    point is sol.distance from T's, SLSQP from random starts finds nothing nearer and reaches it, and from
    each slot finds nothing nearer than that slot."""
    assert not sol.reachable and not sol.valid.any()
    F = np.array([dh_fk(robot, x) for x in sol.q])
    err = np.linalg.norm(F[:, :3, 3] - T[:3, 3], axis=-1)
    turn = np.array([np.abs(_turn(robot, x, T[:3, :3])).max() for x in sol.q])
    assert turn.max() < 1e-12
    assert err.min() == pytest.approx(sol.distance, rel=1e-12, abs=1e-13)
    rand = nearest_with_orientation(robot, T, rng.uniform(-PI, PI, (n_random, 6)))
    own = nearest_with_orientation(robot, T, sol.q)
    best = min(rand.min(), own.min())
    assert best >= sol.distance * (1 - rel) - 1e-12           # nothing nearer
    assert np.all(own >= err * (1 - rel) - 1e-12)               # each slot its side's nearest
    return err, bool(rand.min() <= sol.distance * (1 + 1e-6))   # ... and whether random starts came down to it


@pytest.mark.parametrize("name", list(BUILTINS))
def test_builtin_arms_out_of_reach_slots_hold_the_nearest_configuration(name):
    robot = BUILTINS[name]()
    rng = np.random.default_rng(5)
    for k in range(3):
        T = kd.fk(robot, rng.uniform(-PI, PI, 6))
        T[:3, 3] *= 2.5 + k
        sol = kd.ik(robot, T)
        assert check_nearest(robot, T, sol, rng)[1]
        assert f"out of reach by {sol.distance:.4g} m" in sol.reason


def test_puma_far_pose_slots_hold_the_nearest_configuration_at_1_9008_m():
    """The PUMA at 2.5 times a pose (the distance's own test case, 1.9008 m): every slot's tool point is that
    far (axes 1 and 2 meet, so every side and elbow comes as near), its orientation the target's."""
    robot = kd.puma560()
    T = kd.fk(robot, np.array([0.3, 0.5, -0.4, 0.7, 0.6, 0.2]))
    T[:3, 3] *= 2.5
    sol = kd.ik(robot, T)
    err, found = check_nearest(robot, T, sol, np.random.default_rng(0))
    assert found
    assert sol.distance == pytest.approx(1.9008, abs=5e-5)
    assert err == pytest.approx(np.full(8, sol.distance), rel=1e-12)
    assert np.isfinite(sol.q).all()


@pytest.mark.parametrize("family", list(FAMILIES))
@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_random_arms_out_of_reach_slots_hold_the_nearest_configuration(family, convention):
    """Random arms of each family, poses moved far out and next to the base (where that is out of reach)."""
    rng = np.random.default_rng(hash((family, convention)) % 2**32)
    seen = found = 0
    for _ in range(3):
        robot = _wrist_twists(FAMILIES[family](rng, convention), right=True)
        T0 = kd.fk(robot, rng.uniform(-PI, PI, 6))
        base = np.array(robot.T_world_base)
        moves = [2.0 * robot.reach * rng.normal(size=3) / 1.7,
                 base[:3, 3] - T0[:3, 3] + 0.01 * rng.normal(size=3)]
        for move in moves:
            T = T0.copy()
            T[:3, 3] += move
            sol = kd.ik(robot, T)
            if sol.reachable:
                continue
            seen += 1
            found += check_nearest(robot, T, sol, rng, rel=1e-7)[1]
    assert seen >= 3 and found >= seen / 2


@pytest.mark.parametrize("name", ["ur5e", "ur10e"])
def test_ur_pose_with_the_wrist_singular_out_of_reach_takes_the_free_q6_that_comes_nearest(name):
    """Three parallel axes, the target's axis 6 along axis 2 at some q1 (q5 singular there, q6 free: it turns
    the hand about the wrist point), moved out of reach along axis 1: the distance is the least over that free
    turn too, less in these poses than the least over the other q1 (where the orientation fixes q6), the
    nearest slot sits at that singular q1 with q6 turned off the free value 0, and SLSQP from random starts
    and from the slots finds nothing nearer."""
    from test_audit2_ik import _axis_6_along_axis_2

    robot = BUILTINS[name]()
    rng = np.random.default_rng(0)
    cut = 0
    for _ in range(40):
        q = _axis_6_along_axis_2(robot, rng.uniform(-PI, PI, 6))
        T = kd.fk(robot, q)
        T[2, 3] += rng.uniform(-3.0, 3.0)      # along axis 1: axis 2 at the pose's q1 still along axis 6
        sol = kd.ik(robot, T)
        if sol.reachable:
            continue
        g = robot.ik_geometry.pose
        from kinedyn.kinematics import inverse_pose as po

        R, ABC, vp, q1, _, _ = po._shoulder(g, T[None], (0.0,) * 6)
        regular = po._least_over_q1(g, R, vp, ABC, (0.0,) * 6, q1.t)[0][0]     # over q1, q6 where the pose puts it
        if sol.distance >= regular * (1 - 1e-9):
            continue
        cut += 1
        err, _ = check_nearest(robot, T, sol, rng, n_random=4)
        best = int(np.argmin(err))
        w = kd.jacobian(robot, sol.q[best])[3:]
        assert np.linalg.norm(np.cross(w[:, 1], w[:, 5])) < 1e-9           # axis 6 along axis 2 there
        assert abs(math.remainder(sol.q[best][5], 2 * PI)) > 1e-3          # q6 turned from the free value
        if cut >= 3:
            break
    assert cut >= 3


def test_the_searchs_distance_at_a_q1_is_the_solvers_own_wrist_and_arm():
    """Three parallel axes: the search's distance at a q1 (theta straight from axis 6, without q6) equals the one
    through the solver's own wrist (q5, q6, then theta, :func:`inverse_pose._parallel_wrist`), on random arms,
    poses and q1, per wrist root."""
    from kinedyn.kinematics import inverse_pose as po

    rng = np.random.default_rng(8)
    for convention in ("mdh", "dh"):
        for right in (True, False):
            robot = _wrist_twists(parallel_arm(rng, convention), right=right, rng=rng)
            g = robot.ik_geometry.pose
            T = kd.fk(robot, rng.uniform(-PI, PI, (50, 6)))
            T[:, :3, 3] += robot.reach * rng.normal(size=(50, 3))
            R, ABC, vp, _, _, _ = po._shoulder(g, T, (0.0,) * 6)
            t = rng.uniform(-PI, PI, (7, 50))
            D = po._distance_at(g, R, vp, ABC, (0.0,) * 6, t)
            q1 = po._Angle(t, np.cos(t), np.sin(t))
            _, ok, _, q6, _, theta_of = po._parallel_wrist(g, R, q1, (0.0,) * 6)
            theta = theta_of(q6)
            tx, ty = po._in_plane(g, vp, q1)
            hx, hy = g.hand
            gap = po._planar_gap(g, tx[:, None] - (hx * theta.c - hy * theta.s),
                                 ty[:, None] - (hx * theta.s + hy * theta.c))
            z = ABC[0] * q1.c + ABC[1] * q1.s + ABC[2] - g.d1
            ref = np.where(ok[:, None], np.hypot(z[:, None], gap), np.inf)
            assert np.array_equal(np.isinf(D), np.isinf(ref))
            fin = np.isfinite(ref)
            np.testing.assert_allclose(D[fin], ref[fin], rtol=1e-12, atol=1e-13 * robot.reach)
            for w in (0, 1):
                one = po._distance_at(g, R, vp, ABC, (0.0,) * 6, t, root=w)
                np.testing.assert_array_equal(one, D[:, w])


@pytest.mark.parametrize("family", list(FAMILIES))
def test_the_search_over_q1_finds_the_least_of_a_dense_scan(family):
    """The distance (a grid of 36 q1 a turn, then Newton steps) is no more than the least of the same function
    scanned at 7200 q1 values a turn and polished by a bounded scalar minimisation (scipy) about the scan's three
    least (the search misses no lower valley),
    for many random poses, near and far, on random arms of each family (both conventions, wrists at right
    angles or not)."""
    from scipy.optimize import minimize_scalar

    from kinedyn.kinematics import inverse_pose as po

    rng = np.random.default_rng(17)
    for convention in ("mdh", "dh"):
        for right in (True, False):
            robot = _wrist_twists(FAMILIES[family](rng, convention), right=right, rng=rng)
            g = robot.ik_geometry.pose
            T = kd.fk(robot, rng.uniform(-PI, PI, (40, 6)))
            T[:, :3, 3] += rng.uniform(0.0, 2.0, (40, 1)) * robot.reach * rng.normal(size=(40, 3))
            R, ABC, vp, q1, _, _ = po._shoulder(g, T, (0.0,) * 6)
            least, _ = po._least_over_q1(g, R, vp, ABC, (0.0,) * 6, q1.t)
            scan = np.linspace(-PI, PI, 7200, endpoint=False)
            for j in range(40):
                one = ([[x[j:j + 1] for x in row] for row in R], [x[j:j + 1] for x in vp],
                       tuple(x[j:j + 1] for x in ABC))

                def dist(t, one=one, g=g):
                    v = float(np.min(po._distance_at(g, *one, (0.0,) * 6, np.array([[t]]))))
                    return v if math.isfinite(v) else 1e300    # (where the wrist cannot turn)

                D = np.min(po._distance_at(g, *one, (0.0,) * 6, scan[:, None]), axis=1)[:, 0]
                if not np.isfinite(D).any():
                    assert least[j] == 0.0
                    continue
                best = D.min()
                for i in np.argsort(D)[:3]:
                    r = minimize_scalar(dist, bounds=(scan[i] - 1e-3, scan[i] + 1e-3), method="bounded",
                                        options={"xatol": 1e-12})
                    best = min(best, r.fun)
                # (least is a value of the function at a q1 the search found, so never below its least; a least at
                # the edge of the q1 where a wrist without right angles turns, where the distance rises as the root
                # of the angle from it (the edge's rounding, 1e-16, moves it by 1e-8), to 1e-7)
                rel = 1e-10 if right else 1e-7
                assert least[j] <= best * (1 + rel) + 1e-10 * robot.reach, (j, least[j], best)


@pytest.mark.parametrize("name", ["ur5e", "kr6_r900", "puma560"])
def test_cli_out_of_reach_pose_says_the_distance_and_the_nearest_q_in_one_line(name, capsys):
    """`kinedyn ik X Y Z --rpy ... --deg` on a pose out of reach: exit 1 and one line, the distance in m, the
    nearest slot's joints in degrees, its tool point that far off with the orientation held; --json gives
    every slot at its branch's nearest configuration (the least residual the distance)."""
    import json

    from kinedyn.cli import main
    from kinedyn.transforms import rpy_to_matrix

    robot = BUILTINS[name]()
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = rpy_to_matrix(np.radians([180.0, 0.0, 90.0])), [2.0, 0.2, 0.5]
    sol = kd.ik(robot, T)
    argv = ["ik", "2", "0.2", "0.5", "--rpy", "180", "0", "90", "--deg", "--robot", name]
    assert main(argv) == 1
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1
    best = int(np.flatnonzero(sol.error <= sol.error.min() * (1 + 1e-9) + 1e-12)[0])   # (the first of a tie)
    assert f"is unreachable: the wrist {'point' if name == 'ur5e' else 'centre'}" in err
    assert f"out of reach by {sol.distance:.4g} m" in err
    q = ", ".join(f"{v:.6g}" for v in np.degrees(sol.q[best]))
    assert f"; nearest: {sol.branches[best]} q = ({q}) deg, {sol.distance:.4g} m off, orientation held" in err
    assert "each slot holds" not in err and len(err) < 500    # (said by "nearest:"; and not cut short)
    assert main([*argv, "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    res = [r["residual"] for r in data["solutions"]]
    assert not any(r["valid"] for r in data["solutions"]) and min(res) == pytest.approx(sol.distance, rel=1e-9)
    assert max(r["orientation_residual"] for r in data["solutions"]) < 1e-12
