"""Homogeneous transforms: elementary rotations, RPY, DH rows. Batched where it matters.

Poses are plain ndarrays of shape (..., 4, 4); ``T_a_b`` is the pose of frame b in frame a.
"""

from __future__ import annotations

import numpy as np

from .errors import InputError


def rotx(angle) -> np.ndarray:
    """Rotation about x, shape (..., 3, 3)."""
    c, s = np.cos(angle), np.sin(angle)
    o, z = np.ones_like(c), np.zeros_like(c)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2)


def roty(angle) -> np.ndarray:
    """Rotation about y, shape (..., 3, 3)."""
    c, s = np.cos(angle), np.sin(angle)
    o, z = np.ones_like(c), np.zeros_like(c)
    return np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)], -2)


def rotz(angle) -> np.ndarray:
    """Rotation about z, shape (..., 3, 3)."""
    c, s = np.cos(angle), np.sin(angle)
    o, z = np.ones_like(c), np.zeros_like(c)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def rpy_to_matrix(rpy) -> np.ndarray:
    """URDF roll-pitch-yaw (fixed axes x, y, z): ``R = Rz(yaw) Ry(pitch) Rx(roll)``, (..., 3, 3)."""
    rpy = np.asarray(rpy, dtype=float)
    return rotz(rpy[..., 2]) @ roty(rpy[..., 1]) @ rotx(rpy[..., 0])


def matrix_to_rpy(R) -> np.ndarray:
    """Inverse of :func:`rpy_to_matrix`, (..., 3); pitch in [-pi/2, pi/2].

    At pitch = +-pi/2 (gimbal lock) only roll -+ yaw is defined; yaw is then set to 0 and roll
    carries the whole rotation, so ``rpy_to_matrix(matrix_to_rpy(R)) == R`` everywhere.
    """
    R = np.asarray(R, dtype=float)
    cp = np.hypot(R[..., 0, 0], R[..., 1, 0])
    pitch = np.arctan2(-R[..., 2, 0], cp)
    locked = cp <= 1e-9
    roll = np.where(locked, np.arctan2(-R[..., 1, 2], R[..., 1, 1]), np.arctan2(R[..., 2, 1], R[..., 2, 2]))
    yaw = np.where(locked, 0.0, np.arctan2(R[..., 1, 0], R[..., 0, 0]))
    return np.stack([roll, pitch, yaw], -1)


def homogeneous(R=None, p=None) -> np.ndarray:
    """Assemble (..., 4, 4) from a rotation (..., 3, 3) and a translation (..., 3)."""
    R = np.eye(3) if R is None else np.asarray(R, dtype=float)
    p = np.zeros(3) if p is None else np.asarray(p, dtype=float)
    shape = np.broadcast_shapes(R.shape[:-2], p.shape[:-1])
    T = np.zeros(shape + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


def xyz_rpy_to_matrix(xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Pose (4, 4) from a translation and URDF roll-pitch-yaw."""
    return homogeneous(rpy_to_matrix(rpy), xyz)


def dh_matrix(alpha, a, theta, d, convention: str = "mdh") -> np.ndarray:
    """One DH row as a pose, shape (..., 4, 4).

    ``"mdh"`` (Craig): ``Rx(alpha) Tx(a) Rz(theta) Tz(d)``;
    ``"dh"`` (standard): ``Rz(theta) Tz(d) Tx(a) Rx(alpha)``.
    """
    alpha, a, theta, d = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (alpha, a, theta, d)))
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    T = np.zeros(alpha.shape + (4, 4))
    if convention == "mdh":
        T[..., 0, :] = np.stack([ct, -st, np.zeros_like(ct), a], -1)
        T[..., 1, :] = np.stack([st * ca, ct * ca, -sa, -sa * d], -1)
        T[..., 2, :] = np.stack([st * sa, ct * sa, ca, ca * d], -1)
    elif convention == "dh":
        T[..., 0, :] = np.stack([ct, -st * ca, st * sa, a * ct], -1)
        T[..., 1, :] = np.stack([st, ct * ca, -ct * sa, a * st], -1)
        T[..., 2, :] = np.stack([np.zeros_like(ct), sa, ca, d], -1)
    else:
        raise InputError(f"convention must be 'mdh' or 'dh', got {convention!r}")
    T[..., 3, 3] = 1.0
    return T


def invert(T) -> np.ndarray:
    """Inverse of rigid transforms (..., 4, 4)."""
    T = np.asarray(T, dtype=float)
    R = T[..., :3, :3]
    Rt = np.swapaxes(R, -1, -2)
    return homogeneous(Rt, -np.einsum("...ij,...j->...i", Rt, T[..., :3, 3]))
