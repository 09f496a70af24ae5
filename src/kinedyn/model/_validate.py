"""The model's error class; its checks are the package's (``kinedyn._checks``) with ModelError."""

from __future__ import annotations

from .. import _checks
from .._checks import readonly  # noqa: F401  (re-exported for the model classes)
from ..errors import InputError


class ModelError(InputError):
    """A robot description is invalid; the message names the field and the problem."""


def finite_float(value, field: str) -> float:
    """Return ``value`` as a finite float, or raise ModelError naming ``field``."""
    return _checks.finite_float(value, field, ModelError)


def finite_array(value, shape: tuple[int, ...], field: str):
    """Return a read-only float array of exactly ``shape``, finite, or raise ModelError."""
    return _checks.finite_array(value, shape, field, ModelError)
