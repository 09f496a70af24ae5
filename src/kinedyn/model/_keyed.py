"""Equality, hashing and the one-line repr of the model's frozen dataclasses (:class:`Keyed`)."""

from __future__ import annotations

import dataclasses

import numpy as np


class Keyed:
    """``==`` and ``hash()`` by ``self._key()``, a tuple of what the object is (hashable values: arrays as
    :func:`exact` tuples), for the model's dataclasses (declared ``eq=False``, so that the generated ``__eq__``
    does not compare numpy arrays). Objects of another type compare as not implemented."""

    __slots__ = ()

    def _key(self) -> tuple:
        raise NotImplementedError

    def __eq__(self, other):
        if not isinstance(other, type(self)):
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self):
        return hash(self._key())

    def __repr__(self) -> str:
        """One line: the class and the fields that differ from their defaults (those with ``repr=False``
        left out), arrays as short lists (6 digits), never a raw multi-line array."""
        parts = []
        for f in dataclasses.fields(self):
            if not f.repr:
                continue
            value = getattr(self, f.name)
            if f.default is not dataclasses.MISSING and _same(value, f.default):
                continue
            parts.append(f"{f.name}={_short(value)}")
        return f"{type(self).__name__}({', '.join(parts)})"


def exact(a) -> tuple:
    """An array's values as a flat tuple of floats: equal where ``np.array_equal`` is (same shape assumed),
    with a hash to match (0.0 and -0.0 alike)."""
    return tuple(np.asarray(a, dtype=float).ravel().tolist())


def _same(value, default) -> bool:
    try:
        return bool(np.array_equal(value, default)) if isinstance(value, np.ndarray) else bool(value == default)
    except (TypeError, ValueError):
        return False


def _short(value) -> str:
    """A field's value in a repr: an array as a one-line list to 6 digits, a tuple of them likewise."""
    if isinstance(value, np.ndarray | np.generic):
        value = np.asarray(value)
        if value.ndim == 0:
            return f"{float(value):.6g}"
        return "[" + ", ".join(_short(row) for row in value) + "]"
    if isinstance(value, tuple) and any(isinstance(v, np.ndarray) for v in value):
        return "(" + ", ".join(_short(v) for v in value) + ")"
    return repr(value)
