"""Forward kinematics: the tool pose and every joint frame, batched over leading axes.

The chain is evaluated column by column on arrays of shape (3, B) (rotation columns and origin),
in chunks of a few thousand configurations that stay in cache: no 4x4 products, no Python loop
over the batch.
"""

from __future__ import annotations

import numpy as np

from ._input import joint_array

_CHUNK = 4096


def _chain(robot, q2, frames_out=None, axes_out=None):
    """Walk the chain for q2 of shape (N, n).

    Returns (R, p): R of shape (3, 3, N) (R[:, j] is column j) and p (3, N), the tool pose in the
    world. If ``frames_out`` (N, n+2, 4, 4) is given, it is filled with base, joint frames, tool.
    If ``axes_out`` = (z, o) arrays of shape (n, 3, N) are given, they receive each joint's axis
    direction and a point on it (world frame).
    """
    N = q2.shape[0]
    B = robot.T_world_base
    R = np.empty((3, 3, N))
    R[:] = B[:3, :3, None]
    p = np.empty((3, N))
    p[:] = B[:3, 3, None]
    if frames_out is not None:
        frames_out[:, 0] = B
    mdh = robot.convention == "mdh"
    for i, link in enumerate(robot.links):
        qi = q2[:, i]
        if link.is_revolute:
            theta = qi + (link.offset + link.theta)
            d = link.d
        else:
            theta = link.theta
            d = qi + (link.offset + link.d)
        ca, sa = np.cos(link.alpha), np.sin(link.alpha)
        if mdh:
            if link.a:
                p += link.a * R[:, 0]
            if link.alpha:
                c1 = ca * R[:, 1] + sa * R[:, 2]
                R[:, 2] = ca * R[:, 2] - sa * R[:, 1]
                R[:, 1] = c1
            if axes_out is not None:
                axes_out[0][i] = R[:, 2]
                axes_out[1][i] = p
        elif axes_out is not None:
            axes_out[0][i] = R[:, 2]
            axes_out[1][i] = p
        ct, st = np.cos(theta), np.sin(theta)
        c0 = R[:, 0] * ct + R[:, 1] * st
        R[:, 1] = R[:, 1] * ct - R[:, 0] * st
        R[:, 0] = c0
        p += R[:, 2] * d
        if not mdh:
            if link.a:
                p += link.a * R[:, 0]
            if link.alpha:
                c1 = ca * R[:, 1] + sa * R[:, 2]
                R[:, 2] = ca * R[:, 2] - sa * R[:, 1]
                R[:, 1] = c1
        if frames_out is not None:
            _store(frames_out[:, i + 1], R, p)
    T = robot.T_tool
    if not np.array_equal(T[:3, 3], np.zeros(3)):
        p += R[:, 0] * T[0, 3] + R[:, 1] * T[1, 3] + R[:, 2] * T[2, 3]
    if not np.array_equal(T[:3, :3], np.eye(3)):
        Rt = T[:3, :3]
        R = np.stack([R[:, 0] * Rt[0, j] + R[:, 1] * Rt[1, j] + R[:, 2] * Rt[2, j]
                      for j in range(3)], axis=1)
    if frames_out is not None:
        _store(frames_out[:, -1], R, p)
    return R, p


def _store(out, R, p):
    """Write R (3, 3, N), p (3, N) into out (N, 4, 4)."""
    out[:, :3, :3] = np.moveaxis(R, -1, 0)
    out[:, :3, 3] = p.T
    out[:, 3, :3] = 0.0
    out[:, 3, 3] = 1.0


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
    batch = q.shape[:-1]
    q2 = q.reshape(-1, robot.dof)
    N = q2.shape[0]
    out = np.empty((N, 4, 4))
    for s in range(0, N, _CHUNK):
        R, p = _chain(robot, q2[s:s + _CHUNK])
        _store(out[s:s + _CHUNK], R, p)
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
        _, p = _chain(robot, q2[s:s + _CHUNK])
        out[s:s + _CHUNK] = p.T
    return out.reshape(batch + (3,))
