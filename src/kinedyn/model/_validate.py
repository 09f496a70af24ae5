"""Small validators shared by the model classes (messages name the field and what arrived)."""

from __future__ import annotations

import math

import numpy as np


class ModelError(ValueError):
    """A robot description is invalid; the message names the field and the problem."""


def finite_float(value, field: str) -> float:
    """Return ``value`` as a finite float, or raise ModelError naming ``field``."""
    if isinstance(value, bool):
        raise ModelError(f"{field} must be a number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ModelError(f"{field} must be a number, got {value!r}") from None
    if not math.isfinite(x):
        raise ModelError(f"{field} must be finite, got {x}")
    return x


def finite_array(value, shape: tuple[int, ...], field: str) -> np.ndarray:
    """Return a read-only float array of exactly ``shape``, finite, or raise ModelError."""
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(f"{field} must be an array of numbers of shape {shape}, got {value!r}") from None
    if arr.shape != shape:
        raise ModelError(f"{field} must have shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ModelError(f"{field} must be finite, got {arr.tolist()}")
    arr.setflags(write=False)
    return arr


def readonly(arr: np.ndarray) -> np.ndarray:
    arr = np.array(arr, dtype=float)
    arr.setflags(write=False)
    return arr
