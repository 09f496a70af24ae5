"""The one chunk loop: a long batch is processed in slices that keep the temporaries in cache.

Every batched algorithm (forward kinematics, Jacobians, the Newton-Euler recursions, the
closed-form IK, joint rates along a path) takes states as ``(N, k)`` arrays and works through
them in chunks of a few thousand: numpy's per-call overhead is amortised over a chunk, and a
chunk's working set still fits in the cache (one pass over a million states is about twice
as slow). The chunk sizes are set here, once.
"""

from __future__ import annotations

from collections.abc import Iterator

from .errors import InputError

#: States per chunk for the kinematic and dynamic recursions.
CHUNK = 16384


def chunks(count: int, size: int | None = None) -> Iterator[slice]:
    """Slices ``[s, s + size)`` that cover ``range(count)`` in order, the last one shorter.

    ``size`` defaults to :data:`CHUNK` (read at call time, so a test may shrink it to put chunk
    boundaries inside a small batch). ``count = 0`` gives no slice.
    """
    step = CHUNK if size is None else int(size)
    if step < 1:
        raise InputError(f"chunk size must be >= 1, got {size!r}")
    for start in range(0, count, step):
        yield slice(start, min(start + step, count))
