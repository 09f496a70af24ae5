"""Closed-form IK of 4- and 5-joint pitch arms for targets out of reach: the distance is the least distance of
the held point (the tool point; for a 5-joint arm given a pose, the point of axis 5 nearest it) to every
point the arm can put it at, and every slot holds its branch's nearest configuration.

Checked by an independent route: scipy's least_squares over the joints from many random starts finds nothing
nearer and comes down to the distance, and from each slot does not get nearer than that slot; on random arms
of the family (lateral offsets along the pitch axes, so that the nearest point lies off the arm's plane
through the target) and the desktop4 preset.
"""

import math

import numpy as np
import pytest
from scipy.optimize import least_squares
from test_ik_lowdof import _held, pitch_arm

import kinedyn as kd
from kinedyn.cli import main

PI = math.pi


def _problems(robot, T):
    """(name, solution, gap(q)) for the pose T, its tool point with a pitch, and the point alone."""
    c = _held(robot, T)
    held = T[:3, :3] @ c + T[:3, 3]

    def pose_gap(x):
        F = kd.fk(robot, x)
        return F[:3, :3] @ c + F[:3, 3] - held

    def point_gap(x):
        return kd.fk(robot, x)[:3, 3] - T[:3, 3]

    return (("pose", kd.ik(robot, T), pose_gap), ("pitch", kd.ik(robot, T[:3, 3], pitch=0.3), point_gap),
            ("point", kd.ik(robot, T[:3, 3]), point_gap))


def check(robot, sol, gap, rng, n_random=10):
    """The slots hold the nearest configurations; returns whether random starts came down to the distance."""
    assert not sol.reachable and not sol.valid.any() and np.isfinite(sol.q).all()
    err = np.array([np.linalg.norm(gap(x)) for x in sol.q])
    assert err.min() == pytest.approx(sol.distance, rel=1e-12, abs=1e-14)
    fit = lambda s: np.linalg.norm(least_squares(gap, s, xtol=1e-15, ftol=1e-15, gtol=1e-15).fun)  # noqa: E731
    rand = np.array([fit(s) for s in rng.uniform(-PI, PI, (n_random, robot.dof))])
    own = np.array([fit(s) for s in sol.q])
    assert min(rand.min(), own.min()) >= sol.distance * (1 - 1e-10) - 1e-13     # nothing nearer
    assert np.all(own >= err * (1 - 1e-10) - 1e-13)                             # each slot its side's nearest
    return bool(rand.min() <= sol.distance * (1 + 1e-8))


@pytest.mark.parametrize("dof", [4, 5])
@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_out_of_reach_on_random_pitch_arms_is_the_least_distance_and_the_slots_the_nearest(dof, convention):
    rng = np.random.default_rng(dof * 10 + (convention == "dh"))
    seen = found = 0
    offset_matters = 0
    for _ in range(4):
        robot = pitch_arm(rng, convention, dof)
        T = kd.fk(robot, rng.uniform(-PI, PI, dof))
        T[:3, 3] *= rng.uniform(2.0, 4.0)
        for name, sol, gap in _problems(robot, T):
            if sol.reachable or sol.distance == 0:   # (0: the point is reached, the orientation is not)
                continue
            seen += 1
            found += check(robot, sol, gap, rng)
            offset_matters += sol.distance < float(np.min(sol._diag.plane_gap)) - 1e-6
            assert f"out of reach by {sol.distance:.4g} m" in sol.reason, name
            assert "each slot holds its branch's nearest configuration" in sol.reason
    assert seen >= 6 and found >= seen - 1
    assert offset_matters >= 1      # the lateral offset put the nearest point off the arm's plane in some


def test_desktop4_out_of_reach_pose_point_and_pitch(tmp_path, capsys):
    """The desktop4 preset (no lateral offset: the nearest point is in the arm's plane): the distance and the
    slots by least squares, and what `kinedyn ik` says: one line with the distance in m and the nearest q in
    degrees (the file's unit), and the JSON's slots at the nearest configurations."""
    path = tmp_path / "arm.toml"
    assert main(["init", "--preset", "desktop4", str(path)]) == 0
    robot = kd.load_robot(str(path))
    rng = np.random.default_rng(4)
    T = kd.fk(robot, np.radians([20.0, 30.0, -40.0, 10.0]))
    T[:3, 3] *= 3.0
    for _name, sol, gap in _problems(robot, T):
        assert check(robot, sol, gap, rng)
    capsys.readouterr()
    x, y, z = (f"{v:.6f}" for v in T[:3, 3])
    assert main(["ik", x, y, z, "--robot", str(path)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    sol = kd.ik(robot, np.array([float(x), float(y), float(z)]))
    assert len(err) == 1 and f"is unreachable: out of reach by {sol.distance:.4g} m" in err[0]
    best = int(np.flatnonzero(sol.error <= sol.error.min() * (1 + 1e-9) + 1e-12)[0])   # (front and back tie here)
    assert sol.branches[best] == "front-up"
    q = np.degrees(sol.q[best])
    assert (f"; nearest: {sol.branches[best]} q = (" + ", ".join(f"{v:.6g}" for v in q) + ") deg, "
            f"{sol.error[best]:.4g} m off") in err[0]
    out = tmp_path / "ik.json"
    assert main(["ik", x, y, z, "--robot", str(path), "--json", str(out)]) == 1
    import json

    data = json.loads(out.read_text())
    assert not data["reachable"]
    assert min(r["residual"] for r in data["solutions"]) == pytest.approx(sol.distance, rel=1e-6)
