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
