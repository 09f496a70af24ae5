"""What the figures draw, as plain arrays (numpy only): the arm's polyline, joints, tool, limits.

Shared by the matplotlib and plotly code so both draw the same arm the same way.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..kinematics._input import joint_array, point_array
from ..kinematics.forward import fk_frames


@dataclass(frozen=True)
class ArmGeometry:
    """The arm at K configurations.

    Attributes
    ----------
    frames : ndarray, shape (K, n + 2, 4, 4)
        World poses of base, joint frames and tool (``fk_frames``).
    points : ndarray, shape (K, P, 3)
        The arm's polyline: base origin, then for each link the corner where its DH offsets
        meet, then the next frame origin, ending at the tool point (m). From a quill
        (:func:`quill_joint`) on, the part instead: its joint, the shaft's top, the later joints
        on the shaft, the tool at its lower end (:func:`_draw_quill`).
    groups : tuple of (link, start, stop)
        Runs of the polyline drawn in one colour: points ``start .. stop`` (inclusive) belong to
        link ``link`` (1-based, the link that moves with that joint; 0 = the fixed base).
    joints : ndarray, shape (K, n, 3)
        A point on each joint's axis (MDH: frame i's origin; standard DH: frame i-1's origin; a quill's
        joint, :func:`quill_joint`, where the link before holds the shaft).
    axes : ndarray, shape (K, n, 3)
        Unit direction of each joint's axis.
    tool : ndarray, shape (K, 3)
    base : ndarray, shape (3,)
    """

    frames: np.ndarray
    points: np.ndarray
    groups: tuple
    joints: np.ndarray
    axes: np.ndarray
    tool: np.ndarray
    base: np.ndarray

    @property
    def count(self) -> int:
        return self.frames.shape[0]


def arm_geometry(robot, q, name: str = "q") -> ArmGeometry:
    """The arm's drawing geometry for q of shape (n,) or (K, n) (rad / m)."""
    q = joint_array(robot, q, name)
    if q.ndim > 2:
        raise InputError(f"{name} must have shape (n,) or (K, n), got shape {q.shape}")
    q = q.reshape(-1, robot.dof)
    F = fk_frames(robot, q)
    o = F[..., :3, 3]
    x = F[..., :3, 0]
    n = robot.dof
    pts = [o[:, 0]]
    seg = []  # link index of each segment between consecutive points
    if robot.convention == "mdh":
        # Row k+1: Rx(alpha_k) Tx(a_k) Rz(theta) Tz(d): a_k along frame k's x (rigid with link k),
        # then d along the new joint axis (belongs to link k+1).
        for k in range(n):
            pts.append(o[:, k] + robot.links[k].a * x[:, k])
            seg.append(k)
            pts.append(o[:, k + 1])
            seg.append(k + 1)
        joints, axes = o[:, 1:n + 1], F[:, 1:n + 1, :3, 2]
    else:
        # Row i: Rz(theta) Tz(d) Tx(a) Rx(alpha): d along joint i's axis, a along frame i's x;
        # both belong to link i.
        for i in range(1, n + 1):
            pts.append(o[:, i] - robot.links[i - 1].a * x[:, i])
            seg.append(i)
            pts.append(o[:, i])
            seg.append(i)
        joints, axes = o[:, 0:n], F[:, 0:n, :3, 2]
    pts.append(o[:, n + 1])
    seg.append(n)
    j = quill_joint(robot, F)
    if j is not None:
        pts, seg, joints = _draw_quill(robot, q, F, j, pts, seg, joints)
    groups = []
    start = 0
    for j in range(1, len(seg) + 1):
        if j == len(seg) or seg[j] != seg[start]:
            groups.append((seg[start], start, j))
            start = j
    return ArmGeometry(frames=F, points=np.stack(pts, axis=1), groups=tuple(groups),
                       joints=joints, axes=axes, tool=o[:, n + 1], base=o[0, 0].copy())


def _axis_of(robot, F, j):
    """Joint j's (1-based) axis in every configuration: a point on it fixed to the link before (MDH: where
    row j's a_{j-1} meets it; standard DH: frame j-1's origin), the point the joint's dot is drawn at, and
    its direction (K, 3) each."""
    o, z = F[..., :3, 3], F[..., :3, 2]
    if robot.convention == "mdh":
        return o[:, j - 1] + robot.links[j - 1].a * F[:, j - 1, :3, 0], o[:, j], z[:, j]
    return o[:, j - 1], o[:, j - 1], z[:, j - 1]


def quill_joint(robot, F) -> int | None:
    """The joint (1-based) that is a quill, or None: a prismatic joint whose axis carries the rest of the arm,
    every later joint turning or sliding along that same line and the tool point on it (a SCARA's joint 3, a
    gantry's vertical ram without a wrist), in every configuration of ``F`` (``fk_frames``, (K, n + 2, 4, 4)).
    The last such joint where there are several."""
    n = robot.dof
    tol = 1e-9 * max(robot.reach, 1.0)
    tool = F[:, n + 1, :3, 3]
    for j in range(n, 0, -1):
        if robot.links[j - 1].joint != "prismatic":
            continue
        c, _, u = _axis_of(robot, F, j)

        def off(p, c=c, u=u):  # distance of points p (K, 3) from the axis line
            return np.linalg.norm(np.cross(p - c, u), axis=-1)

        if np.any(off(tool) > tol):
            continue
        if all(np.all(np.linalg.norm(np.cross(w, u), axis=-1) < 1e-9) and np.all(off(p) < tol)
               for p, w in (_axis_of(robot, F, m)[1:] for m in range(j + 1, n + 1))):
            return j
    return None


def _draw_quill(robot, q, F, j, pts, seg, joints):
    """The polyline from quill joint j on, drawn as the part: the shaft (link j, and the links after it
    below their joints) along the axis from its top down to the tool at its lower end ("down" being the way
    the joint pushes the tool out, q_j growing), through the joint (its dot) where the link before holds it.

    The DH table fixes the joint axes, not where along an axis a link sits: a URDF SCARA's DH frames all lie
    in one plane, with the tool above it. So the joint is drawn where the tool is at the joint's retracted
    limit (or where the link before reaches the axis, when that is higher), and the run of joints just
    before it whose axes are parallel to it (a SCARA's joints 1 and 2) is drawn raised by as much along them
    (a column up joint 1's axis, in link 1's colour as a d offset is), so the arm holds the shaft from above;
    without such a run, a post up the quill's axis in the colour of the link before. The shaft is long
    enough to reach the joint over the whole travel (the joint's limits, and the configurations drawn).
    Returns the new ``pts``, ``seg`` and ``joints``."""
    n = robot.dof
    c, _, z = _axis_of(robot, F, j)
    lk = robot.links[j - 1]
    u = -lk.direction * z                 # up the shaft: where the tool goes as q_j shrinks
    tool = F[:, n + 1, :3, 3]
    s_tool = np.einsum("ki,ki->k", tool - c, u)       # the tool's height on the axis above c
    sigma = float(np.mean(s_tool + q[:, j - 1]))      # s_tool + q_j: the same in every configuration
    lo, hi = lk.limits if lk.limits is not None else (-np.inf, np.inf)
    top = max([float(s_tool.max())] + ([sigma - lo] if np.isfinite(lo) else []))      # the tool retracted
    bottom = min([float(s_tool.min())] + ([sigma - hi] if np.isfinite(hi) else []))   # pushed out
    lift = max(0.0, top)
    length = max(lift - bottom, 0.1 * max(robot.reach, 1e-9))
    mdh = robot.convention == "mdh"
    kj = 2 * j - 1 if mdh else 2 * (j - 1)           # where the quill's axis is, on the link before it (c)
    joints = joints.copy()
    if lift > 0.0:
        first = j      # the first joint of the run of axes parallel to the quill's, just before it
        while first > 1 and np.all(np.linalg.norm(np.cross(_axis_of(robot, F, first - 1)[2], u), axis=-1) < 1e-9):
            first -= 1
        up = lift * u
        k0 = 2 * first - 1 if mdh else 2 * (first - 1)   # where the run's first axis is reached (fixed before it)
        pts = pts[:k0 + 1] + [pts[k0] + up] + [p + up for p in pts[k0 + 1:kj + 1]]
        seg = seg[:k0] + [first if first < j else j - 1] + seg[k0:kj]
        joints[:, first - 1:j - 1] += up[:, None]    # the run's dots stay on their axes
    else:              # the link before reaches the axis above the tool already: drawn as its table says
        pts, seg = pts[:kj + 1], seg[:kj]
    joints[:, j - 1] = pts[-1]                       # where the link before holds the shaft
    shaft_top = tool + length * u
    pts.append(shaft_top)
    seg.append(j)
    for m in range(j + 1, n + 1):  # the later joints' dots on the shaft, each link from its joint down
        h = np.clip(np.einsum("ki,ki->k", _axis_of(robot, F, m)[1] - tool, u), 0.0, length)
        joints[:, m - 1] = tool + h[:, None] * u
        pts.append(joints[:, m - 1])
        seg.append(m - 1)
    pts.append(tool)
    seg.append(n)
    return pts, seg, joints


def cube_limits(*point_sets, pad: float = 0.06):
    """Equal-range x, y, z limits (three (lo, hi) pairs) around every point given.

    Each set is an array of shape (..., 3); None entries are ignored.
    """
    pts = np.concatenate([np.asarray(p, dtype=float).reshape(-1, 3) for p in point_sets
                          if p is not None])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre = (lo + hi) / 2
    half = float((hi - lo).max()) / 2
    half = (half if half > 0 else 1.0) * (1 + pad)
    return tuple((float(c - half), float(c + half)) for c in centre)


def time_array(t, name: str = "t", n_samples: int | None = None) -> np.ndarray:
    """``t`` as a 1-D finite, strictly increasing float array (s)."""
    try:
        arr = np.asarray(t, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a 1-D array of times in s, got {t!r}") from None
    if arr.ndim != 1:
        raise InputError(f"{name} must be a 1-D array of times in s, got shape {arr.shape}")
    if n_samples is not None and arr.shape[0] != n_samples:
        raise InputError(f"{name} must have one time per sample ({n_samples}), got {arr.shape[0]}")
    if arr.shape[0] < 1:
        raise InputError(f"{name} must hold at least one time, got an empty array")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} must be finite, got NaN or inf")
    if arr.shape[0] > 1 and not np.all(np.diff(arr) > 0):
        k = int(np.argmax(~(np.diff(arr) > 0)))
        raise InputError(f"{name} must be strictly increasing, got t[{k}] = {arr[k]:g} and "
                         f"t[{k + 1}] = {arr[k + 1]:g}")
    return arr


def series_array(x, name: str, N: int, n: int | None = None) -> np.ndarray:
    """``x`` as a finite (N, n) array; (N,) is read as one joint. ValueError naming ``name``."""
    try:
        arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be an array of numbers of shape (N, n), got {x!r}") from None
    if arr.ndim == 1:
        arr = arr[:, None]
    want = f"(N, {n})" if n is not None else "(N, n)"
    if arr.ndim != 2 or arr.shape[0] != N or (n is not None and arr.shape[1] != n):
        raise InputError(f"{name} must have shape {want} with N = len(t) = {N}, got shape "
                         f"{np.shape(x)}")
    if arr.shape[1] < 1:
        raise InputError(f"{name} must have at least one column, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = tuple(np.argwhere(~np.isfinite(arr))[0].tolist())
        raise InputError(f"{name} must be finite, got {arr[bad]} at index {bad}")
    return arr


def trajectory_array(robot, q_traj, name: str = "q_traj") -> np.ndarray:
    """A joint trajectory as (N, n), N >= 1."""
    q = joint_array(robot, q_traj, name)
    if q.ndim == 1:
        q = q[None]
    if q.ndim != 2:
        raise InputError(f"{name} must have shape (N, {robot.dof}), got shape {q.shape}")
    return q


def trajectory_list(robot, q_trajs, titles, single: str) -> tuple[list[np.ndarray], list[str] | None]:
    """Several joint trajectories of one length, each (N, n), and an optional title per trajectory.
    ``single`` names the function to use for one (N, n) array, for the message when one is given."""
    if isinstance(q_trajs, np.ndarray) and q_trajs.ndim == 2:
        raise InputError("q_trajs must be a sequence of (N, n) trajectories, got one (N, n) array; "
                         f"use {single} for a single motion")
    try:
        q_list = [trajectory_array(robot, q, f"q_trajs[{j}]") for j, q in enumerate(q_trajs)]
    except TypeError:
        raise InputError(f"q_trajs must be a sequence of (N, n) trajectories, got {q_trajs!r}") from None
    if not q_list:
        raise InputError("q_trajs must hold at least one trajectory, got none")
    for j, q in enumerate(q_list[1:], 1):
        if q.shape[0] != q_list[0].shape[0]:
            raise InputError(f"q_trajs[{j}] must have the same number of samples as q_trajs[0] "
                             f"({q_list[0].shape[0]}), got {q.shape[0]}")
    if titles is not None:
        titles = [str(x) for x in titles]
        if len(titles) != len(q_list):
            raise InputError(f"titles must have one entry per trajectory ({len(q_list)}), got {len(titles)}")
    return q_list, titles


def path_array(p, name: str = "path") -> np.ndarray | None:
    """An optional path of points, (m, 3)."""
    if p is None:
        return None
    arr = point_array(p, name)
    if arr.ndim == 1:
        arr = arr[None]
    if arr.ndim != 2:
        raise InputError(f"{name} must have shape (m, 3), got shape {arr.shape}")
    return arr


def frame_indices(N: int, frames, name: str = "frames") -> np.ndarray:
    """Sample indices for an animation: every sample, or ``frames`` of them evenly spaced."""
    if frames is None:
        return np.arange(N)
    if isinstance(frames, bool) or not isinstance(frames, (int, np.integer)) or frames < 1:
        raise InputError(f"{name} must be a positive integer number of frames, got {frames!r}")
    k = min(int(frames), N)
    return np.unique(np.round(np.linspace(0, N - 1, k)).astype(int))


def fps_value(fps, name: str = "fps") -> float:
    from .._checks import positive_number

    return positive_number(fps, name, "a positive number of frames per second")

