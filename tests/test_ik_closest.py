"""A full pose on an arm of fewer than 6 joints that no closed form covers: the numeric solver solves the
poses the arm can hold and, for the others, reports the closest pose (the least-squares minimum of its
residual), as the closed-form families do: "the closest pose is 0.3 deg / 2 mm away". The minimum is
checked against scipy's least_squares from many starts, and the exact gradient against finite differences."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

import kinedyn as kd
from kinedyn.cli import main
from kinedyn.kinematics import inverse_lm as nu
from kinedyn.kinematics.inverse_closest import residual


def five_axis():
    """The PUMA 560's first five joints (waist, shoulder, elbow, wrist roll, wrist pitch): not the pitch
    family (its axis 4 is not parallel to axis 2), so its poses go to the numeric solver."""
    pu = kd.puma560()
    arm = pu.replace(links=pu.links[:5], name="five-axis PUMA")
    assert arm.ik_geometry.lowdof is None and arm.ik_geometry.pose is None
    return arm


def _targets(arm, rng, k):
    """Poses the arm holds at random q, and the same turned by 1-5 degrees about a random axis."""
    q = rng.uniform(-1.5, 1.5, (k, arm.dof))
    T = kd.fk(arm, q)
    turn = rng.normal(size=(k, 3))
    turn *= np.radians(rng.uniform(1, 5, (k, 1))) / np.linalg.norm(turn, axis=-1, keepdims=True)
    off = T.copy()
    off[:, :3, :3] = T[:, :3, :3] @ Rotation.from_rotvec(turn).as_matrix()
    return q, T, off


def _scipy_minimum(arm, T, weights=None, starts=30):
    L = nu.arm_size(arm)
    sw = nu.root_weights(None if weights is None else np.asarray(weights, float), True)

    def f(q):
        return residual(arm, q[None], T[None, :3, 3], T[None, :3, :3], L, sw)[0][0]

    best = None
    for s in np.random.default_rng(11).uniform(-math.pi, math.pi, (starts, arm.dof)):
        r = least_squares(f, s, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15)  # its own finite differences
        if best is None or r.cost < best.cost:
            best = r
    return best.x, 2 * best.cost


def _angle_and_distance(arm, q, T):
    F = kd.fk(arm, q)
    R = T[:3, :3].T @ F[:3, :3]
    ang = math.atan2(0.5 * np.linalg.norm([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]),
                     0.5 * (np.trace(R) - 1))
    return ang, float(np.linalg.norm(F[:3, 3] - T[:3, 3]))


def _reported(reason):
    m = re.search(r"the closest pose is (\S+) deg / (\S+) mm away", reason)
    assert m, reason
    return math.radians(float(m.group(1))), 1e-3 * float(m.group(2))


def test_the_residuals_gradient_is_exact():
    arm = five_axis()
    rng = np.random.default_rng(2)
    _, _, off = _targets(arm, rng, 1)
    L = nu.arm_size(arm)
    for sw in (np.ones(6), np.sqrt([1.0, 2.0, 0.5, 3.0, 0.0, 1.0])):
        q = rng.uniform(-2, 2, arm.dof)
        e, D = residual(arm, q[None], off[:, :3, 3], off[:, :3, :3], L, sw)
        h = 1e-6
        fd = np.stack([(residual(arm, (q + h * dq)[None], off[:, :3, 3], off[:, :3, :3], L, sw)[0]
                        - residual(arm, (q - h * dq)[None], off[:, :3, 3], off[:, :3, :3], L, sw)[0])[0] / (2 * h)
                       for dq in np.eye(arm.dof)], -1)
        np.testing.assert_allclose(D[0], fd, atol=1e-8)


def test_a_pose_the_arm_cannot_hold_gets_the_closest_pose_and_it_is_the_least_squares_minimum():
    arm = five_axis()
    rng = np.random.default_rng(5)
    _, T, off = _targets(arm, rng, 3)
    targets = np.concatenate([T[:1], off])    # one the arm holds, three it cannot
    res = kd.ik(arm, targets)
    assert res.valid[0].any() and not res.valid[1:].any()
    np.testing.assert_allclose(kd.fk(arm, res.q[0][res.valid[0]]), np.broadcast_to(T[0], (res.valid[0].sum(), 4, 4)),
                               atol=1e-9)
    assert "closest pose" not in str(res.reason[0])
    L = nu.arm_size(arm)
    for i in range(1, 4):
        reason = str(res.reason[i])
        assert reason.startswith("not reachable: the closest pose is ") and "least-squares minimum" in reason
        q = res.q[i, 0]   # the closest pose's joints, in the first slot
        ang, dist = _angle_and_distance(arm, q, targets[i])
        got_ang, got_dist = _reported(reason)
        assert got_ang == pytest.approx(ang, rel=1e-3) and got_dist == pytest.approx(dist, rel=1e-3)
        assert ang + dist / L > 1e-4  # not held: the arm really cannot take this pose
        # scipy's minimum from 30 starts: the same cost, the same angle and distance
        x, cost = _scipy_minimum(arm, targets[i])
        ours = float(np.sum(residual(arm, q[None], targets[i:i + 1, :3, 3], targets[i:i + 1, :3, :3], L,
                                     np.ones(6))[0] ** 2))
        assert ours <= cost * (1 + 1e-9) + 1e-18
        s_ang, s_dist = _angle_and_distance(arm, x, targets[i])
        assert abs(ang - s_ang) < 2e-6 and abs(dist - s_dist) < 2e-6 * L


def test_weights_give_the_weighted_minimum():
    arm = five_axis()
    _, _, off = _targets(arm, np.random.default_rng(8), 1)
    w = (10.0, 10.0, 10.0, 1.0, 1.0, 0.5)
    res = kd.ik(arm, off[0], weights=w)
    reason = str(res.reason)
    assert "weighted least-squares minimum" in reason
    ang, dist = _angle_and_distance(arm, res.q[0], off[0])
    x, _ = _scipy_minimum(arm, off[0], weights=w)
    s_ang, s_dist = _angle_and_distance(arm, x, off[0])
    assert abs(ang - s_ang) < 2e-6 and abs(dist - s_dist) < 2e-6 * nu.arm_size(arm)
    assert _reported(reason) == pytest.approx((ang, dist), rel=1e-3)


def test_ik_on_the_command_line_names_the_closest_pose_and_its_joints(tmp_path, capsys):
    import kinedyn.io  # noqa: F401
    from kinedyn.transforms import matrix_to_rpy

    arm = five_axis()
    path = tmp_path / "five.toml"
    path.write_text(kd.io.robot_to_toml(arm))
    _, T, off = _targets(arm, np.random.default_rng(5), 1)
    for pose, code in ((T[0], 0), (off[0], 1)):
        rpy = np.degrees(matrix_to_rpy(pose[:3, :3]))
        argv = ["ik", *(f"{v:.12g}" for v in pose[:3, 3]), "--rpy", *(f"{v:.12g}" for v in rpy), "--deg",
                "--robot", str(path)]
        assert main(argv) == code
        out, err = capsys.readouterr()
        if code == 0:
            assert "valid solution" in out and "(numeric)" in out
        else:
            assert "the closest pose is" in err and "; closest: solution 1 q = (" in err and err.endswith(") deg\n")
