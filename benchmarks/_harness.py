"""Tiny timing harness shared by the benchmarks: best of several runs, rates and ratios, markdown."""

from __future__ import annotations

import time


def best_time(fn, repeat: int = 5) -> float:
    """Best wall time of ``fn()`` over ``repeat`` runs, in seconds (best-of is robust to noise)."""
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def table(title: str, rows: list[tuple[str, str, float, float | None]], reference: str) -> str:
    """Markdown table: (case, implementation, items/s, target items/s or None); ratios vs ``reference``."""
    ref = {case: rate for case, impl, rate, _ in rows if impl == reference}
    out = [f"### {title}", "", "| case | implementation | items/s | vs " + reference + " | target |",
           "|---|---|---:|---:|---:|"]
    for case, impl, rate, target in rows:
        ratio = f"{rate / ref[case]:.2f}x" if case in ref else "-"
        tgt = "-" if target is None else (f"{target:,.0f} ({'met' if rate >= target else 'NOT met'})")
        out.append(f"| {case} | {impl} | {rate:,.0f} | {ratio} | {tgt} |")
    return "\n".join(out)
