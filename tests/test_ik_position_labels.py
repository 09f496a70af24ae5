"""The position closed form's branch labels on arms with a shoulder offset (the tool point off the arm's
plane along the shoulder axis, h != 0), checked from the solutions' own frames (fk_frames), not from
the solver's formulas, against the definitions in IKSolutions' docstring (tests/label_rule.py):

* front: the tool point on the side of axis 1 that the arm reaches to at q = 0 (turned with q1); for
  an arm upright at q = 0, the side of the plane through the waist axis w1 and the shoulder axis w2
  that n = w1 x w2 points to, w2 taken the way the tool point is offset along it; so whichever way
  its DH z axis was chosen (``alpha1`` +-pi/2 below);
* up: in the arm's plane (across w2) the elbow axis above the line from the shoulder to the tool
  point, "above" meaning towards world up as the arm stands.

And across solvers: on the PUMA 560 the position closed form of its first three joints (wrist centre
as the tool point) labels each solution as the pose closed form of the whole arm does.
"""

import math

import numpy as np
import pytest

import kinedyn as kd
from kinedyn import Frame, Link, Robot

PI = math.pi


def offset_arm(rng, convention, alpha1):
    """A random waist-shoulder-elbow arm with a shoulder offset of 0.15-0.5 m along the shoulder axis
    (either sign), the shoulder axis at ``alpha1`` (+-pi/2: the two ways of choosing its DH z)."""
    u = rng.uniform
    sign = lambda: float(rng.choice([-1.0, 1.0]))  # noqa: E731
    h = sign() * u(0.15, 0.5)
    if convention == "mdh":
        links = [Link(alpha=0.0, d=u(0.3, 1.0), offset=u(-PI, PI)),
                 Link(alpha=alpha1, d=h, offset=u(-PI, PI)),
                 Link(alpha=float(rng.choice([0.0, PI])), a=u(0.4, 1.2), offset=u(-PI, PI))]
        tool = Frame.from_xyz_rpy([u(0.4, 1.2), u(-0.1, 0.1), 0.0], [0.0, 0.0, 0.0])
    else:
        links = [Link(alpha=alpha1, d=u(0.3, 1.0), offset=u(-PI, PI)),
                 Link(alpha=float(rng.choice([0.0, PI])), a=u(0.4, 1.2), d=h, offset=u(-PI, PI)),
                 Link(alpha=0.0, a=u(0.4, 1.2), offset=u(-PI, PI))]
        tool = None
    return Robot(links, convention=convention, tool=tool, name=f"offset {convention}")


def _labels(robot, q):
    """(front, up, defined) from the geometry at q (N, 3), by the docstring's definitions."""
    from label_rule import geometric_labels

    return geometric_labels(robot, q)


@pytest.mark.parametrize("convention", ["mdh", "dh"])
@pytest.mark.parametrize("alpha1", [PI / 2, -PI / 2])
def test_front_and_up_on_shoulder_offset_arms_follow_the_docstring(convention, alpha1):
    rng = np.random.default_rng(21 if alpha1 > 0 else 22)
    checked = 0
    for _ in range(4):
        robot = offset_arm(rng, convention, alpha1)
        g = robot.ik_geometry.position
        assert g is not None and abs(g.h) > 0.1
        q = rng.uniform(-PI, PI, (1500, 3))
        sol = kd.ik(robot, kd.fk(robot, q)[:, :3, 3])
        assert sol.method == "analytic" and sol.valid.all()
        front, up, defined = _labels(robot, sol.q.reshape(-1, 3))
        front, up, defined = (x.reshape(sol.valid.shape) for x in (front, up, defined))
        want_front = np.array([True, True, False, False])
        want_up = np.array([True, False, True, False])
        assert np.all((front == want_front)[defined]), "front/back against the side of the plane"
        assert np.all((up == want_up)[defined]), "up/down against the elbow's height over the line"
        checked += int(defined.sum())
    assert checked > 0.6 * 4 * 1500 * 4


def test_puma_first_three_joints_label_as_the_pose_closed_form():
    """The same arm by two solvers: the PUMA's wrist centre from its first three joints (position
    closed form) and its whole pose (pose closed form, its labels checked physically in
    tests/test_ik_pose_labels.py) give each solution the same front/back and up/down."""
    puma = kd.puma560()
    arm = Robot(puma.links[:3], convention="dh", tool=Frame.from_xyz_rpy([0.0, 0.0, 0.4318]))
    rng = np.random.default_rng(8)
    q = rng.uniform(-PI, PI, (400, 6))
    pose = kd.ik(puma, kd.fk(puma, q))
    pos = kd.ik(arm, kd.fk_frames(puma, q)[:, 4, :3, 3])
    assert pose.method == pos.method == "analytic"
    matched = 0
    for i in range(len(q)):
        for j, label in enumerate(pose.branches):
            if not pose.reaches[i, j]:   # the geometry (the labels ignore the joint limits)
                continue
            d = np.abs((pos.q[i] - pose.q[i, j, :3] + PI) % (2 * PI) - PI).max(-1)
            k = int(np.argmin(d))
            if d[k] < 1e-8 and np.sort(d)[1] > 1e-6:
                assert label.startswith(pos.branches[k] + "-"), (i, label, pos.branches[k])
                matched += 1
    assert matched > 0.95 * 8 * len(q)
