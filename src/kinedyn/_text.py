"""Plain-text tables, the one formatter for every table kinedyn prints (``str(robot)``, the CLI's tables),
and its HTML twin for the notebook views (``_repr_html_``) of results, trajectories and plans."""

from __future__ import annotations

__all__ = ["html_table", "text_table"]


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


def html_table(head, rows, *, caption: str = "", left=(0,), notes=()) -> str:
    """The cells of :func:`text_table` as a small HTML table (escaped), for ``_repr_html_``.

    Parameters
    ----------
    head : sequence of str, or None
    rows : sequence of sequences of str
    caption : str
        A bold line above the table.
    left : collection of int
        The columns aligned left; the others are aligned right.
    notes : sequence of str
        Lines under the table.
    """
    from html import escape

    def cells(tag, row):
        return "".join(f'<{tag} style="text-align:{"left" if k in left else "right"}">{escape(str(c))}</{tag}>'
                       for k, c in enumerate(row))

    parts = ['<div class="kinedyn">']
    if caption:
        parts.append(f"<b>{escape(caption)}</b>")
    parts.append("<table>")
    if head is not None:
        parts.append(f"<tr>{cells('th', head)}</tr>")
    parts += [f"<tr>{cells('td', r)}</tr>" for r in rows]
    parts.append("</table>")
    parts += [f"<div>{escape(n)}</div>" for n in notes if n]
    parts.append("</div>")
    return "".join(parts)
