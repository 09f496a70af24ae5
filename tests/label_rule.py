"""The closed forms' branch labels read from an arm's own frames (fk_frames), by docs/conventions.md's
definitions, not from the solvers' formulas: what the tests of every family compare the labels with.

For a solution q (joint axes h_i through o_i, world, from fk_frames at q; the same at q = 0):

* the **hand** is the point that fixes q1: the tool point of a 3- or 4-joint arm, axis 5's point
  nearest it on a 5-joint pitch arm, the wrist centre (axes 4 and 5 meeting) of a spherical wrist, the
  point where axes 5 and 6 meet for three parallel axes; the **end** is where the planar arm of
  joints 2 and 3 ends: the hand, or for three parallel axes the foot on axis 4 of the hand (axis 4 in
  the arm's plane for a pitch arm);
* **front** (the arm facing the hand) puts the hand on the side of axis 1 that ``sign(ref) n`` points
  to, n = h1 x h2 as described, ref the first of: the shoulder offset a1 along n (the shoulder
  between axis 1 and the hand); where the arm reaches out at q = 0 (its shoulder-hand line at least
  20 deg from axis 1) the hand's offset along n there (the side it reaches to at q = 0); the base
  frame's x axis along n (the side it points to: "forward"); the hand's offset along axis 2 (righty); +1;
* **up** bends the elbow (axis 3's point E in the arm's plane across axis 2) so that it lies above the
  line from the shoulder (axis 2's point S) to the end while the end is on the hand's side of the
  shoulder, "above" meaning towards ``s h1``, s = +1 where axis 1 points up as the arm stands (along
  ``robot.T_world_upright``'s z), else -1. The bend, ``((E - S) x (end - E)) . h2`` against the side of
  axis 1 the hand is on, is what is compared, so that where the end passes over the shoulder (between
  axes 1 and 2 of an arm with a shoulder offset) a label stays one continuous arm shape; where the end
  is in front of the shoulder it is the elbow above the line (:func:`above_line`).
"""

import math

import numpy as np

import kinedyn as kd

UPRIGHT = math.radians(20.0)


def _axes(robot, q):
    F = kd.fk_frames(robot, q)
    n = robot.dof
    idx = np.arange(1, n + 1) if robot.convention == "mdh" else np.arange(n)
    A = np.take(F, idx, axis=-3)
    return A[..., :3, 2], A[..., :3, 3], F[..., -1, :3, 3]


def _nearest(p1, d1, p2, d2):
    """Points of lines (p1, d1) and (p2, d2) nearest each other (not parallel), over leading axes."""
    dot = lambda a, b: np.sum(a * b, -1, keepdims=True)  # noqa: E731
    w = p1 - p2
    a, b, c, d, e = dot(d1, d1), dot(d1, d2), dot(d2, d2), dot(d1, w), dot(d2, w)
    den = a * c - b * b
    s, t = (b * e - c * d) / den, (a * e - b * d) / den
    return p1 + s * d1, p2 + t * d2


def _points(robot, q):
    """(h1, h2, h3, o1, o3, A (on axis 1 nearest axis 2), S (on axis 2 nearest axis 1), hand, end)."""
    h, o, p = _axes(robot, q)
    A, S = _nearest(o[..., 0, :], h[..., 0, :], o[..., 1, :], h[..., 1, :])
    if robot.dof == 3:
        hand = end = p
    elif robot.dof in (4, 5):   # a pitch arm: the tool point (5 joints: axis 5's point nearest it), axis 4
        hand = p
        if robot.dof == 5:
            o5, h5 = o[..., 4, :], h[..., 4, :]
            hand = o5 + h5 * np.sum((p - o5) * h5, -1, keepdims=True)
        o4, h4 = o[..., 3, :], h[..., 3, :]
        end = o4 + h4 * np.sum((S - o4) * h4, -1, keepdims=True)
    else:
        family = robot.ik_geometry.pose.family
        i, j = (3, 4) if family == "spherical wrist" else (4, 5)
        hand, _ = _nearest(o[..., i, :], h[..., i, :], o[..., j, :], h[..., j, :])
        end = hand
        if family != "spherical wrist":
            o4, h4 = o[..., 3, :], h[..., 3, :]
            end = o4 + h4 * np.sum((hand - o4) * h4, -1, keepdims=True)
    return h[..., 0, :], h[..., 1, :], h[..., 2, :], o[..., 0, :], o[..., 2, :], A, S, hand, end


def front_reference(robot) -> float:
    """+1 or -1: ``ref``'s sign (the module docstring), from the arm at q = 0."""
    h1, h2, _, o1, _, A, S, hand, _ = _points(robot, np.zeros(robot.dof))
    n = np.cross(h1, h2)
    n /= np.linalg.norm(n)
    scale = robot.reach + 1.0
    a1 = float((S - A) @ n)
    reach = float((hand - o1) @ n)
    height = float((hand - S) @ h1)
    lateral = float((hand - o1) @ h2)
    forward = float(n @ robot.T_world_base[:3, 0])
    for value, use in ((a1, True), (reach, abs(reach) >= math.sin(UPRIGHT) * math.hypot(reach, height)),
                       (forward * scale * 1e3, abs(forward) > 1e-6), (lateral, True)):
        if use and abs(value) > 1e-9 * scale:
            return 1.0 if value > 0 else -1.0
    return 1.0


def up_reference(robot) -> float:
    """s of the module docstring: +1 where axis 1 points up as the arm stands at q = 0, else -1."""
    h1 = _points(robot, np.zeros(robot.dof))[0]
    return -1.0 if float(h1 @ robot.T_world_upright[:3, 2]) < -1e-9 else 1.0


def shape(robot, q):
    """(side, bend, height, lift, ahead) over q's leading axes: the hand's signed distance to the front
    side of axis 1 (> 0: front); the bend (> 0: up); the elbow's height above the shoulder-end line
    towards ``s h1`` (m); how far that line is from parallel to h1 (the sine of their angle; "above"
    needs it not small); and whether the end is on the hand's side of the shoulder."""
    h1, h2, h3, o1, o3, _, S, hand, end = _points(robot, np.asarray(q, dtype=float))
    n = np.cross(h1, h2)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    way = np.sum((hand - o1) * n, -1)             # the side of axis 1 the hand is on, along n
    side = way * front_reference(robot)
    flat = lambda x: x - np.sum(x * h2, -1, keepdims=True) * h2  # noqa: E731  (into the arm's plane)
    E = o3 + h3 * np.sum((S - o3) * h3, -1, keepdims=True)        # axis 3 where it crosses the arm's plane
    s = up_reference(robot)
    # in the plane's basis (n, h1), n x h1 = h2: with the end on the n side, the elbow lies above the line
    # (towards +h1) where (end - S) x (E - S) = -(E - S) x (end - E) points along +h2
    bend = -np.sum(np.cross(E - S, end - E) * h2, -1) * np.sign(way) * s
    line = flat(end - S)
    line /= np.linalg.norm(line, axis=-1, keepdims=True)
    up = s * flat(h1)
    across = up - np.sum(up * line, -1, keepdims=True) * line
    lift = np.linalg.norm(across, axis=-1)
    height = np.sum(flat(E - S) * across, -1) / np.maximum(lift, 1e-300)
    ahead = np.sum(flat(end - S) * n, -1) * np.sign(way) > 0
    return side, bend, height, lift, ahead


def geometric_labels(robot, q, tol=1e-6, min_lift=0.3):
    """(front, up, defined) over q's leading axes: the labels the module docstring gives the shapes
    at q, and where both are well defined (the hand off the plane through axes 1 and 2, the elbow not
    stretched or folded, the shoulder-end line not near axis 1)."""
    side, bend, _, lift, _ = shape(robot, q)
    return side > 0, bend > 0, (np.abs(side) > tol) & (np.abs(bend) > tol) & (lift > min_lift)


def above_line(robot, q, tol=1e-6, min_lift=0.3):
    """(above, defined): the elbow above the shoulder-end line towards ``s h1``, where the end is in front
    of the shoulder and the line not near axis 1 (there ``up`` is exactly this)."""
    _, _, height, lift, ahead = shape(robot, q)
    return height > 0, ahead & (np.abs(height) > tol) & (lift > min_lift)
