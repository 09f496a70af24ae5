"""Equality and hashing of the model's frozen dataclasses by one key each (:class:`Keyed`)."""

from __future__ import annotations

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


def exact(a) -> tuple:
    """An array's values as a flat tuple of floats: equal where ``np.array_equal`` is (same shape assumed),
    with a hash to match (0.0 and -0.0 alike)."""
    return tuple(np.asarray(a, dtype=float).ravel().tolist())
