"""Argument checks shared across the package (numpy-free, cheap)."""

from __future__ import annotations

import math


def positive_number(value, name: str, what: str = "a positive number") -> float:
    """``value`` as a finite float > 0, or ValueError ``"{name} must be {what}, got {value!r}"``."""
    if isinstance(value, bool):  # True is not a number of seconds or metres
        raise ValueError(f"{name} must be {what}, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be {what}, got {value!r}") from None
    if not math.isfinite(x) or x <= 0:
        raise ValueError(f"{name} must be {what}, got {value!r}")
    return x
