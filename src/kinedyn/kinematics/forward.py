"""Forward kinematics: the tool pose and every frame along the arm, batched over leading axes.

One walk of the chain (:func:`_chain`) serves every function here and the Jacobian: it follows the
joint frames of ``robot.joint_frames`` (:mod:`kinedyn.model.chain`) column by column on arrays of shape (3, B) (the
rotation's columns and the origin), chunk by chunk (:mod:`kinedyn._batch`): no 4x4 products, no
Python loop over the batch. A constant prefix of the chain (the base, a fixed first twist) stays
as (3, 1) columns and costs nothing per configuration.

One configuration takes a documented fast path, :func:`_pose_single`: the same steps in Python
floats. The array walk costs ~190 us for a single configuration (numpy's per-call overhead on
tiny arrays), the float walk ~16 us; tests/test_fk.py checks the two against each other on
random arms of both conventions with prismatic joints.
"""

from __future__ import annotations

import math

import numpy as np

from .._batch import chunks
from ._input import joint_array


def _chain(robot, q2, frames_out=None, axes_out=None):
    """Walk the chain for q2 of shape (N, n).

    Returns the tool pose in the world as four (3, N) arrays: the rotation's columns and the
    origin. If ``frames_out`` (N, n+2, 4, 4) is given, it is filled with base, link frames, tool.
    If ``axes_out`` = (z, o) arrays of shape (n, 3, N) are given, they receive each joint's axis
    direction and a point on it (world frame): the direction of the joint's own positive motion,
    ``direction * z`` of its joint frame.
    """
    N = q2.shape[0]
    chain = robot.joint_frames
    B = robot.T_world_base
    c0, c1, c2, p = B[:3, :, None].transpose(1, 0, 2).copy()   # (3, 1) columns, this walk's own
    if frames_out is not None:
        frames_out[:, 0] = B
    mdh = robot.convention == "mdh"
    ct, st = _joint_cos_sin(robot, q2)
    for i, step in enumerate(chain.steps):
        # the fixed part Rx(alpha) Tx(a)
        if step.a:
            p = _add_scaled(p, step.a, c0)
        c1, c2 = _twist(c1, c2, step.ca, step.sa)
        if not mdh and i > 0 and frames_out is not None:  # standard DH: link frame i - 1
            _store_cols(frames_out[:, i], np.broadcast_arrays(c0, c1, c2, p))
        if axes_out is not None:
            if step.direction > 0:
                axes_out[0][i] = c2
            else:
                np.negative(c2, out=axes_out[0][i])
            axes_out[1][i] = p
        # the joint's motion Rz(theta) Tz(d)
        if step.revolute:
            c, s = ct[i], st[i]
            if c0.shape[1] == N and c1.shape[1] == N:   # in place (the columns are this walk's own)
                t = c0 * s
                c0 *= c
                c0 += c1 * s
                c1 *= c
                c1 -= t
            else:
                c0, c1 = c0 * c + c1 * s, c1 * c - c0 * s
            if step.d0:
                p = _add_scaled(p, step.d0, c2)
        else:
            if step.theta0:
                c, s = math.cos(step.theta0), math.sin(step.theta0)
                c0, c1 = c0 * c + c1 * s, c1 * c - c0 * s
            qi = q2[:, i] if step.direction > 0 else -q2[:, i]
            p = p + c2 * (qi + step.d0)
        if mdh and frames_out is not None:  # modified DH: link frame i + 1 is joint frame i + 1
            _store_cols(frames_out[:, i + 1], np.broadcast_arrays(c0, c1, c2, p))
    if not mdh:  # the last link frame: Tx(a_n) Rx(alpha_n) from the last joint frame
        ca, sa, a = chain.link_offsets[-1]
        if a:
            p = p + a * c0
        c1, c2 = _twist(c1, c2, ca, sa)
        if frames_out is not None:
            _store_cols(frames_out[:, -2], np.broadcast_arrays(c0, c1, c2, p))
    T = robot.T_tool.tolist()
    if T[0][3] or T[1][3] or T[2][3]:
        p = p + c0 * T[0][3] + c1 * T[1][3] + c2 * T[2][3]
    if [row[:3] for row in T[:3]] != _EYE3:
        c0, c1, c2 = (c0 * T[0][j] + c1 * T[1][j] + c2 * T[2][j] for j in range(3))
    cols = (c0, c1, c2, p)
    if any(c.shape != (3, N) for c in cols):   # a part of the chain that no joint moves
        cols = np.broadcast_arrays(c0, c1, c2, np.broadcast_to(p, (3, N)))
    if frames_out is not None:
        _store_cols(frames_out[:, -1], cols)
    return cols


_EYE3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]


def _joint_cos_sin(robot, q2):
    """cos and sin (n, N) of every revolute joint's angle theta = theta0 + direction q for q2 (N, n),
    in one call each (rows of prismatic joints 1 and 0: their turn theta0 is fixed)."""
    sign, theta0 = np.array([(st.direction, st.theta0) for st in robot.joint_frames.steps]).T
    theta = np.multiply(q2.T, sign[:, None], order="C")   # (n, N), each row contiguous
    theta += theta0[:, None]
    if not robot.revolute.all():
        theta[~robot.revolute] = 0.0
    return np.cos(theta), np.sin(theta)


def _add_scaled(p, s: float, c):
    """p + s c for (3, N) or (3, 1) columns: in place where p already has the shape of the sum
    (the walk's own origin, stored elsewhere only by copy)."""
    if p.shape == c.shape:
        p += s * c
        return p
    return p + s * c


def _twist(u, v, c: float, s: float):
    """(u, v) -> (c u + s v, c v - s u): two frame columns turned by a fixed angle.

    Right angles (the common case: alpha = 0, +-pi/2, pi) are swaps and sign flips, not products."""
    if c == 0.0:
        return (v, -u) if s > 0 else (-v, u)
    if s == 0.0:
        return (u, v) if c > 0 else (-u, -v)
    return c * u + s * v, c * v - s * u


def _store_cols(out, cols):
    """Write four (3, N) column arrays (rotation columns, origin) into out (N, 4, 4).

    Filled as a contiguous (4, 4, N) block first and transposed in one copy: faster than four
    strided column writes.
    """
    block = np.empty((4, 4, out.shape[0]))
    for j, col in enumerate(cols):
        block[:3, j] = col
    block[3, :3] = 0.0
    block[3, 3] = 1.0
    out[...] = block.transpose(2, 0, 1)


def _pose_single(robot, q: list) -> np.ndarray:
    """The fast path of :func:`fk` for one configuration: :func:`_chain`'s steps in Python floats.

    The rotation's columns are (x0, y0, z0), (x1, y1, z1), (x2, y2, z2), the origin (px, py, pz).
    """
    chain = robot.joint_frames
    B = robot.T_world_base.tolist()
    x0, y0, z0 = B[0][0], B[1][0], B[2][0]
    x1, y1, z1 = B[0][1], B[1][1], B[2][1]
    x2, y2, z2 = B[0][2], B[1][2], B[2][2]
    px, py, pz = B[0][3], B[1][3], B[2][3]
    cos, sin = math.cos, math.sin
    fixed = [(st.ca, st.sa, st.a) for st in chain.steps]
    if robot.convention != "mdh":
        fixed.append(chain.link_offsets[-1])
    for i, (c, s, a) in enumerate(fixed):
        if a:  # Rx(alpha) Tx(a)
            px, py, pz = px + a * x0, py + a * y0, pz + a * z0
        if s or c != 1.0:
            x1, y1, z1, x2, y2, z2 = (c * x1 + s * x2, c * y1 + s * y2, c * z1 + s * z2,
                                      c * x2 - s * x1, c * y2 - s * y1, c * z2 - s * z1)
        if i == len(q):
            break
        step = chain.steps[i]  # Rz(theta) Tz(d)
        qi = q[i] if step.direction > 0 else -q[i]
        theta, d = (qi + step.theta0, step.d0) if step.revolute else (step.theta0, qi + step.d0)
        if theta:
            c, s = cos(theta), sin(theta)
            x0, y0, z0, x1, y1, z1 = (c * x0 + s * x1, c * y0 + s * y1, c * z0 + s * z1,
                                      c * x1 - s * x0, c * y1 - s * y0, c * z1 - s * z0)
        if d:
            px, py, pz = px + d * x2, py + d * y2, pz + d * z2
    T = np.array(((x0, x1, x2, px), (y0, y1, y2, py), (z0, z1, z2, pz), (0.0, 0.0, 0.0, 1.0)))
    return T if robot.tool.kind == "identity" else T @ robot.T_tool


def fk(robot, q) -> np.ndarray:
    """Forward kinematics: the pose of the tool in the world frame.

    Parameters
    ----------
    robot : Robot
    q : array_like, shape (..., n)
        Joint positions (rad for revolute, m for prismatic joints).

    Returns
    -------
    T : ndarray, shape (..., 4, 4)
        ``T_world_tool``: base transform, every joint, then the tool transform.
    """
    q = joint_array(robot, q)
    if q.ndim == 1:
        return _pose_single(robot, q.tolist())
    batch = q.shape[:-1]
    q2 = q.reshape(-1, robot.dof)
    out = np.empty((q2.shape[0], 4, 4))
    for s in chunks(q2.shape[0]):
        _store_cols(out[s], _chain(robot, q2[s]))
    return out.reshape(batch + (4, 4))


def fk_frames(robot, q) -> np.ndarray:
    """Poses of every frame along the arm in the world frame.

    Parameters
    ----------
    q : array_like, shape (..., n)
        Joint positions (rad for revolute, m for prismatic joints).

    Returns
    -------
    frames : ndarray, shape (..., n + 2, 4, 4)
        Poses ``T_world_frame``, translations in m. Index 0 is the base, 1..n the frames that move
        with joints 1..n (for modified DH the frame at joint i, for standard DH the frame at link
        i's far end), n + 1 the tool.
    """
    q = joint_array(robot, q)
    batch = q.shape[:-1]
    q2 = q.reshape(-1, robot.dof)
    out = np.empty((q2.shape[0], robot.dof + 2, 4, 4))
    for s in chunks(q2.shape[0]):
        _chain(robot, q2[s], frames_out=out[s])
    return out.reshape(batch + (robot.dof + 2, 4, 4))


def tool_position(robot, q) -> np.ndarray:
    """Position (..., 3) of the tool point in the world frame (cheaper than the full pose)."""
    q = joint_array(robot, q)
    batch = q.shape[:-1]
    q2 = q.reshape(-1, robot.dof)
    out = np.empty((q2.shape[0], 3))
    for s in chunks(q2.shape[0]):
        out[s] = _chain(robot, q2[s])[3].T
    return out.reshape(batch + (3,))


def joint_axes(robot, q):
    """Every joint's axis in the world frame: its direction and a point on it.

    Parameters
    ----------
    q : array_like, shape (..., n)

    Returns
    -------
    direction : ndarray, shape (..., n, 3)
        Unit vector of each joint's positive motion (``direction * z`` of its joint frame).
    point : ndarray, shape (..., n, 3)
        The joint frame's origin, a point of the axis (m): for a chain of revolute joints the
        shoulder, elbow, ... points the Jacobian's columns are taken about.
    """
    q = joint_array(robot, q)
    n = robot.dof
    batch = q.shape[:-1]
    q2 = q.reshape(-1, n)
    z = np.empty((q2.shape[0], n, 3))
    o = np.empty((q2.shape[0], n, 3))
    for s in chunks(q2.shape[0], width=n):
        zs = np.empty((n, 3, s.stop - s.start))
        os_ = np.empty((n, 3, s.stop - s.start))
        _chain(robot, q2[s], axes_out=(zs, os_))
        z[s] = zs.transpose(2, 0, 1)
        o[s] = os_.transpose(2, 0, 1)
    return z.reshape(batch + (n, 3)), o.reshape(batch + (n, 3))
