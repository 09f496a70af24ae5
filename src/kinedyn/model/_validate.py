"""The model's error class; its checks are the package's (``kinedyn._checks``) with ModelError."""

from __future__ import annotations

from .. import _checks
from .._checks import readonly  # noqa: F401  (re-exported for the model classes)
from ..errors import InputError


class ModelError(InputError):
    """A robot description is invalid; the message names the field and the problem."""


def finite_float(value, field: str) -> float:
    """Return ``value`` as a finite float within +-MODEL_BOUND, or raise ModelError naming ``field``."""
    return _checks.finite_float(value, field, ModelError, bound=_checks.MODEL_BOUND)


def finite_array(value, shape: tuple[int, ...], field: str):
    """Return a read-only float array of exactly ``shape``, finite and within +-MODEL_BOUND, or raise
    ModelError."""
    return _checks.finite_array(value, shape, field, ModelError, bound=_checks.MODEL_BOUND)


def name_text(value, field: str) -> str:
    """A robot's or link's name: a string without control characters (printed in terminals, reports)."""
    return _checks.text(value, field, ModelError)
