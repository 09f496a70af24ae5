"""The pose closed forms' branch labels mean the arm's shape, whichever way the DH axes were chosen:
**front** puts the shoulder between axis 1 and the wrist centre (the arm facing it) and **up** puts
the elbow above the line from the shoulder to the wrist centre. Checked from the solutions' own
frames (fk_frames), not from the solver's formulas."""

from pathlib import Path

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.kinematics.forward import fk_frames

DATA = Path(__file__).parent / "data"
UP = np.array([0.0, 0.0, 1.0])   # the arms stand on the floor


def _closest(p1, d1, p2, d2):
    """Points on lines (p1, d1) and (p2, d2) nearest each other (the lines not parallel)."""
    w = p1 - p2
    a, b, c, d, e = d1 @ d1, d1 @ d2, d2 @ d2, d1 @ w, d2 @ w
    den = a * c - b * b
    s, t = (b * e - c * d) / den, (a * e - b * d) / den
    return p1 + s * d1, p2 + t * d2


def _shape(robot, q):
    """(shoulder facing the wrist centre: u . w, elbow height above the shoulder-wrist line, the
    shoulder offset's length, the sine of the shoulder-wrist line's elevation)."""
    F = fk_frames(robot, q)
    idx = np.arange(1, 7) if robot.convention == "mdh" else np.arange(6)
    h, o = F[idx, :3, 2], F[idx, :3, 3]
    A, S = _closest(o[0], h[0], o[1], h[1])            # the shoulder offset runs from A to S
    C, _ = _closest(o[3], h[3], o[4], h[4])            # the wrist centre
    E = o[2] + h[2] * ((S - o[2]) @ h[2])              # the elbow, in the arm's plane
    w = C - o[0]
    w -= (w @ h[0]) * h[0]
    d = (C - S) / np.linalg.norm(C - S)
    v = UP - (UP @ d) * d
    return float((S - A) @ w), float((E - S) @ v / np.linalg.norm(v)), float(np.linalg.norm(S - A)), float(d @ UP)


ARMS = {
    "kr6_r900": kd.kr6_r900,
    "kuka_kr6_like.urdf": lambda: kd.load_robot(str(DATA / "kuka_kr6_like.urdf")),
    "puma560": kd.puma560,
}


@pytest.mark.parametrize("name", list(ARMS))
def test_front_faces_the_wrist_centre_and_up_is_above_the_line(name):
    robot = ARMS[name]()
    rng = np.random.default_rng(11)
    checked = 0
    for q in rng.uniform(-np.pi, np.pi, (60, 6)):
        sol = kd.ik(robot, kd.fk(robot, q))
        assert sol.method == "analytic"
        for label, qs, ok in zip(sol.branches, sol.q, sol.reaches, strict=True):
            if not ok:
                continue
            facing, elbow, offset, rise = _shape(robot, qs)
            if offset > 1e-6 and abs(facing) > 1e-3:
                assert (facing > 0) == label.startswith("front"), (label, facing)
                checked += 1
            if abs(elbow) > 1e-3 and abs(rise) < 0.7:   # "above" needs a line that is not near vertical
                assert (elbow > 0) == ("-up" in label), (label, elbow)
                checked += 1
    assert checked > 200


def test_a_target_in_front_of_a_kuka_arm_is_reached_front_up_facing_it():
    """The usual industrial pose: the arm faces the target (q1 near the target's bearing; kinedyn's
    q1 is -A1 for this arm) with the elbow up, and it is within the joint limits."""
    robot = kd.kr6_r900()
    T = np.eye(4)
    T[:3, :3] = np.diag([-1.0, 1.0, -1.0])          # tool pointing down
    T[:3, 3] = (0.6, 0.1, 0.5)
    sol = kd.ik(robot, T)
    i = list(sol.branches).index("front-up-noflip")
    assert sol.valid[i]
    assert abs(abs(sol.q[i][0]) - np.arctan2(0.1, 0.6)) < 1e-9
    # the back solutions turn the waist half a turn away and lean over: outside this arm's limits
    assert [b for b, ok in zip(sol.branches, sol.valid, strict=True) if ok] == ["front-up-noflip",
                                                                                 "front-up-flip"]
