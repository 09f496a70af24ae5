"""Plain-text tables, the one formatter for every table kinedyn prints (``str(robot)``, the CLI's tables)."""

from __future__ import annotations

__all__ = ["text_table"]


def text_table(head, rows, *, left=(0,), rule: bool = False, indent: str = "") -> list[str]:
    """Rows of text cells as aligned lines, columns two spaces apart, trailing spaces removed.

    Parameters
    ----------
    head : sequence of str, or None
        The header cells (None: no header).
    rows : sequence of sequences of str
        The cells, as many per row as ``head`` has.
    left : collection of int
        The columns aligned left (default the first, the labels); the others are aligned right (numbers).
    rule : bool
        A line of dashes under the header, as wide as each column.
    indent : str
        Put before every line.
    """
    lines = ([tuple(head)] if head is not None else []) + [tuple(r) for r in rows]
    if not lines:
        return []
    widths = [max(len(r[k]) for r in lines) for k in range(len(lines[0]))]
    if rule and head is not None:
        lines.insert(1, tuple("-" * w for w in widths))

    def line(cells):
        return indent + "  ".join(c.ljust(w) if k in left else c.rjust(w)
                         for k, (c, w) in enumerate(zip(cells, widths, strict=True))).rstrip()

    return [line(r) for r in lines]
