"""Forward kinematics: the tool pose and every joint frame, batched over leading axes.

The chain is evaluated column by column on arrays of shape (3, B) (rotation columns and origin),
in chunks of a few thousand configurations that stay in cache: no 4x4 products, no Python loop
over the batch.
"""

from __future__ import annotations

import math

import numpy as np

from ._input import joint_array

_CHUNK = 16384  # configurations per pass: big enough to amortise numpy calls, small enough for cache


def _chain(robot, q2, frames_out=None, axes_out=None):
    """Walk the chain for q2 of shape (N, n).

    Returns the tool pose in the world as four (3, N) arrays: the rotation's columns and the
    origin. If ``frames_out`` (N, n+2, 4, 4) is given, it is filled with base, joint frames, tool.
    If ``axes_out`` = (z, o) arrays of shape (n, 3, N) are given, they receive each joint's axis
    direction and a point on it (world frame).

    The rotation is kept as three column arrays that start as constant (3, 1) columns and become
    (3, N) through broadcasting, so a constant prefix of the chain costs nothing per configuration.
    """
    N = q2.shape[0]
    B = robot.T_world_base
    c0, c1, c2 = (B[:3, j, None].copy() for j in range(3))
    p = B[:3, 3, None].copy()
    if frames_out is not None:
        frames_out[:, 0] = B
    mdh = robot.convention == "mdh"
    for i, link in enumerate(robot.links):
        qi = q2[:, i]
        ca, sa = _cos_sin(link.alpha)
        if mdh:
            if link.a:
                p = p + link.a * c0
            if link.alpha:
                c1, c2 = _twist(c1, c2, ca, sa)
            if axes_out is not None:
                axes_out[0][i] = c2
                axes_out[1][i] = p
        elif axes_out is not None:
            axes_out[0][i] = c2
            axes_out[1][i] = p
        if link.is_revolute:
            theta = qi + (link.offset + link.theta)
            ct, st = np.cos(theta), np.sin(theta)
            c0, c1 = c0 * ct + c1 * st, c1 * ct - c0 * st
            if link.d:
                p = p + link.d * c2
        else:
            if link.theta:
                ct, st = np.cos(link.theta), np.sin(link.theta)
                c0, c1 = c0 * ct + c1 * st, c1 * ct - c0 * st
            p = p + c2 * (qi + (link.offset + link.d))
        if not mdh:
            if link.a:
                p = p + link.a * c0
            if link.alpha:
                c1, c2 = _twist(c1, c2, ca, sa)
        if frames_out is not None:
            _store_cols(frames_out[:, i + 1], np.broadcast_arrays(c0, c1, c2, p))
    T = robot.T_tool
    if T[0, 3] or T[1, 3] or T[2, 3]:
        p = p + c0 * T[0, 3] + c1 * T[1, 3] + c2 * T[2, 3]
    if not np.array_equal(T[:3, :3], np.eye(3)):
        c0, c1, c2 = (c0 * T[0, j] + c1 * T[1, j] + c2 * T[2, j] for j in range(3))
    cols = np.broadcast_arrays(c0, c1, c2, np.broadcast_to(p, (3, N)))
    if frames_out is not None:
        _store_cols(frames_out[:, -1], cols)
    return cols


def _cos_sin(angle: float) -> tuple[float, float]:
    """cos and sin of a fixed DH angle, with the rounding noise of right angles removed
    (cos(pi/2) is 6e-17 in floating point; here it is 0, so the twist below is a swap)."""
    c, s = math.cos(angle), math.sin(angle)
    return (0.0 if abs(c) < 1e-15 else c), (0.0 if abs(s) < 1e-15 else s)


def _twist(u, v, c: float, s: float):
    """(u, v) -> (c u + s v, c v - s u): a rotation of two frame columns by a fixed angle.

    Right angles (the common case: alpha = +-pi/2, pi) are swaps and sign flips, not products."""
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


def _twist_cols(alpha, x1, y1, z1, x2, y2, z2):
    """Columns 1 and 2 of a rotation (as floats) turned about column 0 by the fixed angle alpha."""
    c, s = _cos_sin(alpha)
    return (c * x1 + s * x2, c * y1 + s * y2, c * z1 + s * z2,
            c * x2 - s * x1, c * y2 - s * y1, c * z2 - s * z1)


def _pose_single(robot, q: list) -> np.ndarray:
    """The same walk as :func:`_chain` for one configuration, in Python floats (no numpy overhead)."""
    B = robot.T_world_base.tolist()
    x0, y0, z0 = B[0][0], B[1][0], B[2][0]  # column 0
    x1, y1, z1 = B[0][1], B[1][1], B[2][1]  # column 1
    x2, y2, z2 = B[0][2], B[1][2], B[2][2]  # column 2
    px, py, pz = B[0][3], B[1][3], B[2][3]
    mdh = robot.convention == "mdh"
    cos, sin = math.cos, math.sin
    for link, qi in zip(robot.links, q, strict=True):
        alpha, a = link.alpha, link.a
        if mdh:
            if a:
                px, py, pz = px + a * x0, py + a * y0, pz + a * z0
            if alpha:
                x1, y1, z1, x2, y2, z2 = _twist_cols(alpha, x1, y1, z1, x2, y2, z2)
        if link.is_revolute:
            theta, d = qi + link.offset + link.theta, link.d
        else:
            theta, d = link.theta, qi + link.offset + link.d
        if theta:
            c, s = cos(theta), sin(theta)
            x0, y0, z0, x1, y1, z1 = (c * x0 + s * x1, c * y0 + s * y1, c * z0 + s * z1,
                                      c * x1 - s * x0, c * y1 - s * y0, c * z1 - s * z0)
        if d:
            px, py, pz = px + d * x2, py + d * y2, pz + d * z2
        if not mdh:
            if a:
                px, py, pz = px + a * x0, py + a * y0, pz + a * z0
            if alpha:
                x1, y1, z1, x2, y2, z2 = _twist_cols(alpha, x1, y1, z1, x2, y2, z2)
    T = np.array(((x0, x1, x2, px), (y0, y1, y2, py), (z0, z1, z2, pz), (0.0, 0.0, 0.0, 1.0)))
    return T if robot.tool.kind == "identity" else T @ robot.T_tool


def forward_kinematics(robot, q) -> np.ndarray:
    """Pose of the tool in the world frame.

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
    N = q2.shape[0]
    out = np.empty((N, 4, 4))
    for s in range(0, N, _CHUNK):
        _store_cols(out[s:s + _CHUNK], _chain(robot, q2[s:s + _CHUNK]))
    return out.reshape(batch + (4, 4))


fk = forward_kinematics


def fk_frames(robot, q) -> np.ndarray:
    """Poses of every frame along the arm in the world frame.

    Parameters
    ----------
    q : array_like, shape (..., n)

    Returns
    -------
    frames : ndarray, shape (..., n + 2, 4, 4)
        Index 0 is the base, 1..n the frames that move with joints 1..n (for modified DH the frame
        at joint i, for standard DH the frame at link i's far end), n + 1 the tool.
    """
    q = joint_array(robot, q)
    batch = q.shape[:-1]
    q2 = q.reshape(-1, robot.dof)
    N = q2.shape[0]
    out = np.empty((N, robot.dof + 2, 4, 4))
    for s in range(0, N, _CHUNK):
        _chain(robot, q2[s:s + _CHUNK], frames_out=out[s:s + _CHUNK])
    return out.reshape(batch + (robot.dof + 2, 4, 4))


def tool_position(robot, q) -> np.ndarray:
    """Position (..., 3) of the tool point in the world frame (cheaper than the full pose)."""
    q = joint_array(robot, q)
    batch = q.shape[:-1]
    q2 = q.reshape(-1, robot.dof)
    out = np.empty((q2.shape[0], 3))
    for s in range(0, q2.shape[0], _CHUNK):
        out[s:s + _CHUNK] = _chain(robot, q2[s:s + _CHUNK])[3].T
    return out.reshape(batch + (3,))
