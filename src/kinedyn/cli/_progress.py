"""A progress line on stderr for long work on the command line (many samples to compute or write).

Shown only when stderr is a terminal and only once the work has taken more than :data:`DELAY`
seconds, so short runs, pipes, logs and tests see nothing; never on stdout, so ``--json -`` and
``--csv -`` stay clean. The line is rewritten in place (``\\r``) at most every :data:`EVERY` seconds
and ended with a newline when the work is done (or fails).

    with Progress("writing big.csv") as show:
        for i in range(n):
            ...
            show(i + 1, n)
"""

from __future__ import annotations

import sys
import time

#: Seconds of work before the line appears, and between two updates of it.
DELAY, EVERY = 2.0, 0.5


class Progress:
    """``show(done, total, detail="")`` prints ``what: 42% detail`` (see the module's docstring).

    ``enabled`` None: when ``stream`` (default stderr) is a terminal; ``delay`` None: :data:`DELAY`.
    ``clock`` is for tests.
    """

    def __init__(self, what: str, *, enabled: bool | None = None, stream=None, delay: float | None = None,
                 clock=time.monotonic):
        self.what = what
        self.stream = sys.stderr if stream is None else stream
        self.enabled = _is_terminal(self.stream) if enabled is None else enabled
        self.delay, self.clock = DELAY if delay is None else delay, clock
        self.started = clock()
        self.last = None  # when the line was last written; None: not yet shown
        self.width = 0

    def __call__(self, done, total, detail: str = "") -> None:
        if not self.enabled:
            return
        now = self.clock()
        if now - self.started < self.delay or (self.last is not None and now - self.last < EVERY and done < total):
            return
        self.last = now
        share = 100.0 * done / total if total else 100.0
        line = f"{self.what}: {share:3.0f}%{' ' + detail if detail else ''}"
        self.stream.write("\r" + line.ljust(self.width))  # spaces over a longer line before
        self.width = len(line)
        self.stream.flush()

    def close(self) -> None:
        """End the line (if it was shown) so that what follows starts on a line of its own."""
        if self.last is not None:
            self.stream.write("\n")
            self.stream.flush()
            self.last = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def _is_terminal(stream) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):  # a closed or replaced stream
        return False


def in_blocks(total: int, rows: int = 20_000):
    """``(start, stop)`` of consecutive blocks of ``rows`` covering ``range(total)``."""
    return [(a, min(a + rows, total)) for a in range(0, total, rows)] or [(0, 0)]
