"""Input checks shared by the kinematics and dynamics functions."""

from __future__ import annotations

import numpy as np


def joint_array(robot, q, name: str = "q") -> np.ndarray:
    """``q`` as a float array of shape (..., n), finite; ValueError naming ``name`` otherwise."""
    try:
        arr = np.asarray(q, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an array of numbers of shape (..., {robot.dof}), "
                         f"got {q!r}") from None
    if arr.ndim == 0 or arr.shape[-1] != robot.dof:
        raise ValueError(f"{name} must have shape (..., {robot.dof}) for this {robot.dof}-joint "
                         f"robot, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise ValueError(f"{name} must be finite, got {arr[tuple(bad)]} at index {tuple(bad.tolist())}")
    return arr


def point_array(p, name: str = "position") -> np.ndarray:
    """``p`` as a float array of shape (..., 3), finite."""
    try:
        arr = np.asarray(p, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an array of numbers of shape (..., 3), got {p!r}") from None
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ValueError(f"{name} must have shape (..., 3), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr.tolist() if arr.size < 10 else 'NaN/inf'}")
    return arr
