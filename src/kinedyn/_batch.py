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

#: States per chunk for the kinematic and dynamic recursions (at most).
CHUNK = 16384

#: Joint values per chunk (states x joints) for the dynamic recursions and Jacobians, whose temporaries
#: grow with both: up to 32 joints a chunk holds CHUNK states; a 200-joint chain gets 2621 states per
#: chunk (rnea on 40,000 states: peak 0.32 GB instead of 0.65 GB, most of it the input copies and
#: the result; smaller chunks cost time at that size).
BUDGET = 32 * CHUNK


def chunks(count: int, size: int | None = None, *, width: int = 1) -> Iterator[slice]:
    """Slices ``[s, s + size)`` that cover ``range(count)`` in order, the last one shorter.

    ``size`` defaults to ``min(CHUNK, BUDGET // width)`` states, at least 1: ``width`` is the number of
    values per state whose temporaries a chunk holds (the joint count for the recursions). Both are
    read at call time, so a test may shrink them to put chunk boundaries inside a small batch.
    ``count = 0`` gives no slice.
    """
    if size is None:
        width = int(width)
        if width < 1:
            raise InputError(f"chunk width must be >= 1, got {width!r}")
        step = max(1, min(CHUNK, BUDGET // width))
    else:
        step = int(size)
    if step < 1:
        raise InputError(f"chunk size must be >= 1, got {size!r}")
    for start in range(0, count, step):
        yield slice(start, min(start + step, count))
