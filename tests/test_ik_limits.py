"""``valid`` means the same in Python and on the command line: the slot reaches the target and lies
within the joint limits; ``reaches`` ignores the limits; angles follow one rule (the turn inside the
limits nearest 0, else (-pi, pi]; docs/conventions.md, "Angles")."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kinedyn as kd
from kinedyn import Robot
from kinedyn.cli import main
from kinedyn.io import save_robot
from kinedyn.transforms import matrix_to_rpy

PI = math.pi


def cli_json(capsys, *argv):
    code = main([str(a) for a in argv] + ["--json"])
    out, err = capsys.readouterr()
    return code, json.loads(out), err


def limited_rrr():
    # q1 only on [0, 5] rad: a negative waist angle is given as its turn q1 + 2 pi; q2 on [-2, 0]
    return kd.rrr(limits=[(0.0, 5.0), (-2.0, 0.0), (-3.0, 3.0)])


def rule(q, lim, revolute):
    """The angle rule, written out plainly: of q + 2 pi k (k = -4..4), the one inside the limits
    nearest 0; none inside: q wrapped to (-pi, pi]."""
    out = np.array(q, dtype=float)
    for j in range(len(out)):
        if not revolute[j]:
            continue
        w = math.remainder(out[j], 2 * PI)
        w = PI if w == -PI else w
        inside = [w + 2 * PI * k for k in range(-4, 5) if lim[j, 0] - 1e-12 <= w + 2 * PI * k <= lim[j, 1] + 1e-12]
        out[j] = min(inside, key=abs) if inside else w
    return out


@pytest.mark.parametrize("case", ["rrr", "puma-pose"])
def test_python_and_cli_agree_on_valid_reaches_and_angles(capsys, tmp_path, case):
    if case == "rrr":
        robot, p = limited_rrr(), np.array([-0.9, 1.4, 1.1])
        target, extra = p, []
    else:
        robot = kd.puma560()          # joint 2 on [-45, 225] deg, 3 on [-225, 45] deg: several slots outside
        q = np.radians([20.0, 200.0, -30.0, 40.0, 60.0, -70.0])
        target = kd.fk(robot, q)
        p = target[:3, 3]
        extra = ["--rpy", *matrix_to_rpy(target[:3, :3])]
    path = save_robot(robot, tmp_path / "arm.toml")
    sol = kd.ik(robot, target)
    code, data, err = cli_json(capsys, "ik", *p, "--robot", path, *extra)
    assert code == 0, err
    rows = data["solutions"]
    assert [r["branch"] for r in rows] == list(sol.branches)
    assert [r["valid"] for r in rows] == sol.valid.tolist()
    assert [r["reaches"] for r in rows] == sol.reaches.tolist()
    assert [r["within_limits"] for r in rows] == sol.within_limits.tolist()
    np.testing.assert_allclose([r["q"] for r in rows], sol.q, rtol=0, atol=1e-9)
    # the case is a real one: some slots reach the target outside the limits, some are valid
    assert sol.valid.any() and (sol.reaches & ~sol.valid).any()
    np.testing.assert_array_equal(sol.valid, sol.reaches & sol.within_limits)
    # every slot that reaches does so by forward kinematics, whatever the limits
    F = kd.fk(robot, sol.q[sol.reaches])
    assert np.max(np.linalg.norm(F[:, :3, 3] - p, axis=-1)) < 1e-9
    # the angles follow the rule
    lim = robot.joint_limits
    for qs in sol.q:
        np.testing.assert_allclose(qs, rule(qs, lim, robot.revolute), rtol=0, atol=1e-12)
    # the text table says the same: yes / no (limits) per slot
    code = main(["ik", *map(str, p), "--robot", str(path), *map(str, extra)])
    out = capsys.readouterr().out
    words = ["yes" if v else ("no (limits)" if r else "no") for v, r in zip(sol.valid, sol.reaches, strict=True)]
    for label, word in zip(sol.branches, words, strict=True):
        line = next(x for x in out.splitlines() if x.strip().startswith(label + " "))
        # (the CLI names the joints: "no (limits: q2, q5)")
        assert word.rstrip(")") in line and (word != "no" or "no (limits" not in line), line
    assert f"{int(sol.valid.sum())} valid solution" in out
    # the report's IK tables print the same words (IKRow.verdict)
    from kinedyn.report.kinematics import ik_table

    assert [r.verdict for r in ik_table(robot, target).solutions] == words


def test_the_rule_moves_an_angle_into_the_limits_only_when_it_must():
    robot = limited_rrr()
    sol = kd.ik(robot, [-0.9, 1.4, 1.1])
    front = sol.branches.index("front-up")
    # the waist bearing of (-0.9, 1.4) is 2.14 rad: inside [0, 5] as it is; the back branches'
    # -1.0 rad is given as 5.28 ... outside [0, 5] either way, so it stays in (-pi, pi]
    assert abs(sol.q[front, 0] - math.atan2(1.4, -0.9)) < 1e-12
    back = sol.branches.index("back-up")
    assert abs(sol.q[back, 0] - (math.atan2(1.4, -0.9) - PI)) < 1e-12 and not sol.within_limits[back]
    # a bearing of -1.5 rad becomes 2 pi - 1.5 = 4.78, inside [0, 5]
    s2 = kd.ik(robot, [math.cos(-1.5) * 1.2, math.sin(-1.5) * 1.2, 1.0])
    k = s2.branches.index("front-up")
    assert abs(s2.q[k, 0] - (2 * PI - 1.5)) < 1e-12 and s2.within_limits[k]
    # without limits: (-pi, pi] as the closed form gives it
    free = kd.ik(kd.rrr(), [math.cos(-1.5) * 1.2, math.sin(-1.5) * 1.2, 1.0])
    assert abs(free.q[k, 0] + 1.5) < 1e-12 and free.within_limits.all()
    np.testing.assert_array_equal(free.valid, free.reaches)


def test_batches_and_other_limits():
    robot = limited_rrr()
    rng = np.random.default_rng(7)
    q = rng.uniform(-PI, PI, (200, 3))
    p = kd.fk(kd.rrr(), q)[:, :3, 3]
    batch = kd.ik(robot, p)
    for i in range(0, 200, 37):          # a batch gives what one target gives
        one = kd.ik(robot, p[i])
        np.testing.assert_array_equal(one.valid, batch.valid[i])
        np.testing.assert_array_equal(one.q, batch.q[i])
    lim = robot.joint_limits
    inside = np.all((batch.q >= lim[:, 0] - 1e-12) & (batch.q <= lim[:, 1] + 1e-12), -1)
    np.testing.assert_array_equal(batch.within_limits, inside)
    # judged by another robot's limits (no limits): every reaching slot is valid again, in (-pi, pi]
    loose = batch.with_limits(kd.rrr())
    np.testing.assert_array_equal(loose.valid, batch.reaches)
    assert np.all((loose.q > -PI) & (loose.q <= PI))
    none_left = np.any(batch.reaches, -1) & ~np.any(batch.valid, -1)
    assert none_left.any()
    assert all("no solution within the joint limits" in r for r in batch.reason[none_left])
    with pytest.raises(ValueError, match="robot must have 3 joints"):
        batch.with_limits(kd.puma560())
    near, ok = batch.nearest(q)         # nearest picks among valid slots only
    assert np.all(ok == np.any(batch.valid, -1))
    assert np.all(np.all((near >= lim[:, 0] - 1e-12) & (near <= lim[:, 1] + 1e-12), -1)[ok])


def test_one_wrap_to_minus_pi_pi():
    """The batched wrap the IK uses (wrap_inplace, under kinedyn.wrap_angle) and the closed forms' scalar
    wrap (exact, by math.remainder) give the same bits, also next to the odd multiples of pi where a wrap
    can land on either end (wrap_angle's half turn at -pi + 1e-14: tests/test_model.py)."""
    from kinedyn.kinematics.inverse_analytic import _wrap1
    from kinedyn.model.link import wrap_inplace

    seam = [np.nextafter(PI * k, d) for k in range(-9, 10) for d in (-np.inf, np.inf)] + [PI * k for k in range(-9, 10)]
    x = np.concatenate([np.random.default_rng(1).uniform(-40, 40, 20000), seam, [0.0, 1e-300, -1e-300]])
    a = wrap_inplace(x.copy())
    assert np.all((a > -PI) & (a <= PI))
    np.testing.assert_array_equal(a, [_wrap1(float(v)) for v in x])
    assert _wrap1(-PI) == PI and wrap_inplace(np.array([-PI, 3 * PI]))[0] == PI


def test_the_puma_example_of_the_conventions():
    """docs/conventions.md, "Angles": the PUMA 560's joint 3 (-225 to 45 deg) reads -186.1 deg where
    (-pi, pi] gives 173.9 deg (the Robotics Toolbox's ikine_a "run" answer for this pose)."""
    puma = kd.puma560()
    sol = kd.ik(puma, kd.fk(puma, [0.3, 0.5, 0.2, 0.5, 0.7, -0.4]))
    q, ok = sol.branch("front-up-noflip")
    assert abs(q[2] - (3.035548486286 - 2 * PI)) < 1e-9 and round(math.degrees(q[2]), 1) == -186.1
    assert sol.reaches[0] and not sol.within_limits[0] and not ok   # joint 4, -155 deg, is outside -110..170


@pytest.mark.parametrize("limits", [[(-10.0, 10.0), (2.0, 9.0), (-1.5, -1.0)],      # wide, beyond a turn, narrow
                                    [(-20.0, -14.0), (0.0, 0.0), (3.0, 3.2)],       # far turns, a point, past pi
                                    [(-1e6, 1e6), (-7.0, 0.5), (-4.0, 1e3)]])
def test_the_rule_against_its_plain_statement(limits):
    robot = kd.rrr(limits=limits)
    q = np.random.default_rng(5).uniform(-PI, PI, (300, 3))
    batch = kd.ik(kd.rrr(), kd.fk(kd.rrr(), q)[:, :3, 3]).with_limits(robot)
    lim = robot.joint_limits
    for qs in batch.q.reshape(-1, 3)[::7]:
        np.testing.assert_allclose(qs, rule(qs, lim, robot.revolute), rtol=0, atol=1e-12)
    inside = np.all((batch.q >= lim[:, 0] - 1e-11) & (batch.q <= lim[:, 1] + 1e-11), -1)
    np.testing.assert_array_equal(batch.within_limits, inside)
    np.testing.assert_array_equal(batch.valid, batch.reaches & inside)


# -- the plain-float angle rule (one target) against the batched one ----------------------------
def _limits_strategy():
    from hypothesis import strategies as st

    finite = st.floats(-12.0, 12.0, allow_nan=False)
    return st.one_of(
        st.just((-math.inf, math.inf)),                                      # no limits
        st.tuples(finite, st.floats(0.0, 0.5)).map(lambda t: (t[0], t[0] + t[1])),   # tight (or a point)
        st.tuples(finite, st.floats(0.5, 8.0)).map(lambda t: (t[0], t[0] + t[1])),   # offset, wide
        st.sampled_from([(-PI, PI), (-2 * PI, 2 * PI), (0.0, 2 * PI), (-PI / 2, PI / 2), (-3.0, 3.0), (-1.0, PI),
                         (-PI, 1.0), (-PI + 2e-9, PI - 2e-9)]),
        st.tuples(finite).map(lambda t: (t[0], math.inf)), st.tuples(finite).map(lambda t: (-math.inf, t[0])))


def _joint_values(lim):
    """Joint values for limits ``lim`` (n, 2): anything, and values on and beside the limits and +-pi."""
    from hypothesis import strategies as st

    edges = [v for lo, hi in lim for v in (lo, hi) if math.isfinite(v)]
    near = [x for v in edges + [PI, -PI, 3 * PI] for x in (v, np.nextafter(v, -math.inf), np.nextafter(v, math.inf),
                                                           v + 2 * PI, v - 2 * PI, v + 1e-13, v - 1e-13)]
    return st.one_of(st.floats(-30.0, 30.0), st.sampled_from([math.nan, math.inf, -math.inf, 0.0, -0.0, 1e-300]),
                     st.sampled_from(near) if near else st.just(0.5))


@settings(max_examples=300, deadline=None)
@given(st.data())
def test_plain_angle_rule_equals_the_batched_one(data):
    """The one-target rule in plain floats (angle_rule_few) gives the batched rule's numbers and
    verdicts, for random limits (none, tight, offset, one-sided, a whole turn and more), revolute and
    prismatic joints, NaN and infinite slots, and values on, beside and a turn away from the limits."""
    from kinedyn.kinematics.inverse_result import LimitBounds, _angle_rule, angle_rule_few

    n = data.draw(st.integers(1, 7))
    lim = np.array([data.draw(_limits_strategy()) for _ in range(n)])
    revolute = np.array(data.draw(st.lists(st.booleans(), min_size=n, max_size=n)))
    b = LimitBounds(lim, revolute)
    k = data.draw(st.integers(1, 8))
    q = np.array([[data.draw(_joint_values(lim)) for _ in range(n)] for _ in range(k)])
    want_q, want_in = _angle_rule(q, b.lo, b.hi, b.revolute)
    flat = q.ravel().tolist()
    got_q, got_in = angle_rule_few(flat, b)
    np.testing.assert_array_equal(np.reshape(got_q, q.shape), want_q)   # (NaN where NaN; 0.0 == -0.0)
    np.testing.assert_array_equal(got_in, want_in)
    # the list itself comes back where nothing moves and everything is inside, as for most closed-form answers
    if np.all((q > -PI) & (q <= PI) | ~revolute) and np.array_equal(want_q, q) and np.all(want_in):
        assert got_q is flat


def _with_limits(robot, lim):
    return robot.replace(links=[dataclasses.replace(lk, limits=tuple(li) if np.all(np.isfinite(li)) else None)
                                for lk, li in zip(robot.links, lim, strict=True)])


@pytest.mark.parametrize("name", ["ur5e", "kr6_r900", "puma560", "random"])
def test_one_pose_call_judges_limits_as_the_batch_does(name):
    """One kd.ik call on a 4x4 pose (the plain-float path) and the same pose in a batch give the same
    q (to 1e-12), within_limits, valid and reaches, with the arm's own limits and with random ones
    (tight, offset by turns, none), also for an arm with a joint that turns the other way."""
    from test_ik_pose import opw_arm

    rng = np.random.default_rng(8)
    base = opw_arm(rng, "mdh") if name == "random" else getattr(kd, name)()
    q0 = rng.uniform(-PI, PI, (60, 6))
    robots = [base]
    for _ in range(3):
        lo = rng.uniform(-7.0, 2.0, 6)
        lim = np.stack([lo, lo + rng.uniform(0.3, 7.0, 6)], -1)
        lim[rng.uniform(size=6) < 0.2] = (-math.inf, math.inf)
        robots.append(_with_limits(base, lim))
    links = list(base.links)
    links[3] = dataclasses.replace(links[3], direction=-1)
    robots.append(Robot(links, convention=base.convention, tool=base.tool, base=base.base))
    done = 0
    for robot in robots:
        T = kd.fk(robot, q0)
        batch = kd.ik(robot, T)
        for i in range(len(T)):
            one = kd.ik(robot, T[i].copy())
            np.testing.assert_array_equal(one.reaches, batch.reaches[i])
            np.testing.assert_array_equal(one.within_limits[one.reaches], batch.within_limits[i][one.reaches])
            np.testing.assert_array_equal(one.valid, batch.valid[i])
            ok = one.reaches
            np.testing.assert_allclose(one.q[ok], batch.q[i][ok], rtol=0, atol=1e-12)
            done += one._cache.get("limited") is not None
    assert done == len(robots) * len(T)
    # the flags a one-pose result shares with others (one array per pattern) cannot be made writeable
    for flags in (one.valid, one.within_limits, one.reaches, one.reachable):
        with pytest.raises(ValueError):
            flags.setflags(write=True)
