"""A report as data (sections of text, tables, equations and figures) and its renderers.

The study code builds a :class:`Document`; :func:`render_html` turns it into one self-contained HTML file
(images inlined, plotly.js inlined once, MathML equations: it opens offline, from disk, with no server)
and :func:`render_markdown` into a Markdown file that links the PNG figures beside it.
"""

from __future__ import annotations

import base64
import html
import re
from dataclasses import dataclass, field


@dataclass
class Text:
    """A paragraph. ``**bold**`` and ``code`` spans are kept as they are in Markdown."""

    text: str
    kind: str = "p"  # "p", or "note" (a highlighted aside), or "pre" (monospace block)


@dataclass
class Table:
    header: list[str]
    rows: list[list[str]]
    caption: str = ""
    align: str = ""  # one letter per column, "l" or "r"; default: first column left, the rest right


@dataclass
class Equation:
    """A displayed equation: ``latex`` for Markdown, ``mathml`` (presentation MathML) for HTML."""

    latex: str
    mathml: str = ""
    label: str = ""


@dataclass
class Figure:
    """A figure: files written beside the report (``files`` maps extension -> file name) and, for HTML,
    an optional interactive fragment (a plotly ``<div>`` without the library)."""

    name: str
    caption: str
    files: dict[str, str] = field(default_factory=dict)
    interactive: str = ""


@dataclass
class Section:
    key: str
    title: str
    blocks: list = field(default_factory=list)

    def add(self, *blocks) -> Section:
        self.blocks.extend(blocks)
        return self


@dataclass
class Document:
    title: str
    subtitle: str = ""
    sections: list[Section] = field(default_factory=list)

    def section(self, key: str, title: str) -> Section:
        sec = Section(key, title)
        self.sections.append(sec)
        return sec


# --- Markdown ------------------------------------------------------------------------------------


# What a Markdown viewer would take as the start of raw HTML: < before a letter, /, ! or ? (CommonMark).
_TAG_START = re.compile(r"<(?=[A-Za-z/!?])")
_CODE_SPAN = re.compile(r"(`+)(.+?)\1", re.S)


def md_text(text) -> str:
    """``text`` safe in Markdown: a ``<`` that would open raw HTML (``<script>``, ``<img onerror=...>``,
    from a robot, motion or study name) becomes ``&lt;``; code spans, where HTML is not read, and
    comparisons such as ``x < 1`` or ``<=`` stay as they are."""
    text = str(text)
    out, last = [], 0
    for m in _CODE_SPAN.finditer(text):
        out += [_TAG_START.sub("&lt;", text[last:m.start()]), m.group(0)]
        last = m.end()
    out.append(_TAG_START.sub("&lt;", text[last:]))
    return "".join(out)


def _md_cell(text) -> str:
    """A table cell's text with its own pipes escaped (``peak |tau|`` would split the cell)."""
    return md_text(text).replace("|", "\\|").replace("\n", " ")


def _md_table(t: Table) -> str:
    align = t.align or ("l" + "r" * (len(t.header) - 1))
    sep = ["---" if a == "l" else "---:" for a in align]
    lines = ["| " + " | ".join(map(_md_cell, t.header)) + " |", "| " + " | ".join(sep) + " |"]
    lines += ["| " + " | ".join(map(_md_cell, row)) + " |" for row in t.rows]
    if t.caption:
        lines = [f"*{md_text(t.caption)}*", ""] + lines
    return "\n".join(lines)


def render_markdown(doc: Document) -> str:
    out = [f"# {md_text(doc.title)}", ""]
    if doc.subtitle:
        out += [md_text(doc.subtitle), ""]
    out += ["## Contents", ""]
    out += [f"{i}. [{md_text(s.title)}](#{_anchor(s.title)})" for i, s in enumerate(doc.sections, 1)] + [""]
    for sec in doc.sections:
        out += [f"## {md_text(sec.title)}", ""]
        for b in sec.blocks:
            if isinstance(b, Text):
                if b.kind == "pre":
                    out += ["```", b.text, "```"]
                elif b.kind == "note":
                    out += ["> " + md_text(line) for line in b.text.splitlines()]
                else:
                    out.append(md_text(b.text))
            elif isinstance(b, Table):
                out.append(_md_table(b))
            elif isinstance(b, Equation):
                out += ["$$", b.latex, "$$"]
            elif isinstance(b, Figure):
                img = b.files.get("png") or b.files.get("gif") or b.files.get("svg")
                if img:
                    out.append(f"![{md_text(b.caption.split('. ')[0].rstrip('.'))}]({img})")
                    out.append("")
                out.append(f"*Figure: {md_text(b.caption)}*" + _other_files(b, img))
            out.append("")
    return "\n".join(out).rstrip() + "\n"


def _other_files(fig: Figure, shown: str | None) -> str:
    others = [f"[{ext}]({name})" for ext, name in fig.files.items() if name != shown]
    return (" (also " + ", ".join(others) + ")") if others else ""


def _anchor(title: str) -> str:
    keep = "".join(ch.lower() if ch.isalnum() else ("-" if ch in " -" else "") for ch in title)
    return keep.strip("-")


# --- HTML ----------------------------------------------------------------------------------------

_CSS = """
:root { --ink: #1d232b; --muted: #5b6573; --rule: #d9dee5; --accent: #1f5fa8; --note: #fff7e0; }
* { box-sizing: border-box; }
body { font: 16px/1.55 system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif;
       color: var(--ink); margin: 0; background: #f6f7f9; }
header { background: #16324f; color: white; padding: 28px 40px 22px; }
header h1 { margin: 0 0 6px; font-size: 28px; }
header p { margin: 0; color: #c9d6e6; }
nav { padding: 10px 40px; background: white; border-bottom: 1px solid var(--rule); position: sticky; top: 0;
      z-index: 10; font-size: 14px; display: flex; flex-wrap: wrap; gap: 2px 16px; }
nav a { color: var(--accent); text-decoration: none; }
main { max-width: 1180px; margin: 0 auto; padding: 10px 40px 60px; }
section { background: white; border: 1px solid var(--rule); border-radius: 8px; padding: 8px 28px 22px;
          margin: 22px 0; }
h2 { font-size: 22px; border-bottom: 2px solid var(--rule); padding-bottom: 6px; }
table { border-collapse: collapse; margin: 10px 0 18px; font-variant-numeric: tabular-nums; font-size: 15px; }
caption { caption-side: top; text-align: left; color: var(--muted); font-style: italic; padding-bottom: 4px; }
th, td { padding: 4px 12px; border-bottom: 1px solid var(--rule); }
th { background: #eef2f7; text-align: left; }
td.r, th.r { text-align: right; }
figure { margin: 16px 0 24px; }
figure img { max-width: 100%; height: auto; border: 1px solid var(--rule); border-radius: 4px; }
figcaption { color: var(--muted); font-size: 14px; margin-top: 4px; }
figcaption a { color: var(--accent); }
.note { background: var(--note); border-left: 4px solid #e0a800; padding: 8px 14px; border-radius: 4px; }
pre { background: #f0f2f5; padding: 10px 14px; border-radius: 4px; overflow-x: auto; font-size: 14px; }
.eq { overflow-x: auto; padding: 6px 0; font-size: 17px; }
/* a font with an OpenType MATH table, so that matrix brackets stretch over their rows */
math { font-family: "STIX Two Math", "Cambria Math", "Latin Modern Math", "DejaVu Math TeX Gyre", math; }
code { background: #f0f2f5; padding: 1px 4px; border-radius: 3px; }
/* nothing wider than the window: a wide table or equation scrolls inside its own box, figures scale */
.table { max-width: 100%; overflow-x: auto; }
figure, .js-plotly-plot, .plotly-graph-div { max-width: 100%; }
figure svg, figure img, figure video { max-width: 100%; height: auto; }
p, figcaption, caption { overflow-wrap: anywhere; }
@media (max-width: 640px) {
  header { padding: 18px 14px 14px; } header h1 { font-size: 22px; }
  nav { padding: 8px 14px; position: static; } main { padding: 4px 8px 40px; }
  section { padding: 4px 12px 14px; } th, td { padding: 3px 6px; } table { font-size: 14px; }
}
/* printing (to PDF from the browser): no navigation or sliders, no figure or table cut across pages */
@media print {
  nav, .slider-container, .updatemenu-container, .modebar-container { display: none !important; }
  body { background: white; font-size: 11pt; } header { background: none; color: black; padding: 0 0 8px; }
  header p { color: #333; } main { max-width: none; padding: 0; }
  section { border: none; padding: 0; margin: 0 0 12px; }
  h2 { break-after: avoid; } figure, table, .eq, pre { break-inside: avoid; }
  .table, .eq, pre { overflow: visible; }
}
"""

_MIME = {"png": "image/png", "gif": "image/gif", "svg": "image/svg+xml", "jpg": "image/jpeg"}


def _inline(text: str) -> str:
    """Escape, then turn ``code`` and **bold** spans into HTML."""
    import re

    s = html.escape(text)
    s = re.sub(r"`([^`]+)`", r"<code>\1</code>", s)
    s = re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", s)
    return s


def _html_table(t: Table) -> str:
    align = t.align or ("l" + "r" * (len(t.header) - 1))
    cls = ["" if a == "l" else ' class="r"' for a in align]
    head = "".join(f"<th{c}>{_inline(h)}</th>" for h, c in zip(t.header, cls, strict=False))
    body = "".join("<tr>" + "".join(f"<td{c}>{_inline(str(v))}</td>" for v, c in zip(row, cls, strict=False))
                   + "</tr>" for row in t.rows)
    cap = f"<caption>{_inline(t.caption)}</caption>" if t.caption else ""
    return f'<div class="table"><table>{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table></div>'


def render_html(doc: Document, folder, head_script: str | None = None) -> str:
    """One self-contained HTML page. Images are read from ``folder`` and inlined as data URIs;
    ``head_script`` (e.g. the whole plotly.js in a ``<script>`` element) goes into ``<head>``."""
    from pathlib import Path

    folder = Path(folder)
    parts = []
    for i, sec in enumerate(doc.sections, 1):
        body = []
        for b in sec.blocks:
            if isinstance(b, Text):
                if b.kind == "pre":
                    body.append(f"<pre>{html.escape(b.text)}</pre>")
                elif b.kind == "note":
                    body.append(f'<p class="note">{_inline(b.text)}</p>')
                else:
                    body.append(f"<p>{_inline(b.text)}</p>")
            elif isinstance(b, Table):
                body.append(_html_table(b))
            elif isinstance(b, Equation):
                body.append(f'<div class="eq">{b.mathml or "<pre>" + html.escape(b.latex) + "</pre>"}</div>')
            elif isinstance(b, Figure):
                body.append(_html_figure(b, folder))
        parts.append(f'<section id="{sec.key}"><h2>{i}. {html.escape(sec.title)}</h2>{"".join(body)}</section>')
    nav = "".join(f'<a href="#{s.key}">{i}. {html.escape(s.title)}</a>' for i, s in enumerate(doc.sections, 1))
    script = head_script or ""
    sub = f"<p>{_inline(doc.subtitle)}</p>" if doc.subtitle else ""
    return ("<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>{html.escape(doc.title)}"
            f"</title><style>{_CSS}</style>{script}</head><body><header><h1>{html.escape(doc.title)}</h1>{sub}"
            f"</header><nav>{nav}</nav><main>{''.join(parts)}</main></body></html>\n")


def _html_figure(fig: Figure, folder) -> str:
    links = " ".join(f'<a href="{html.escape(name)}">{ext.upper()}</a>' for ext, name in fig.files.items())
    cap = f"<figcaption>{_inline(fig.caption)}{' · ' + links if links else ''}</figcaption>"
    if fig.interactive:
        return f"<figure>{fig.interactive}{cap}</figure>"
    for ext in ("gif", "png", "svg"):
        if ext in fig.files:
            data = base64.b64encode((folder / fig.files[ext]).read_bytes()).decode("ascii")
            img = f'<img alt="{html.escape(fig.caption)}" src="data:{_MIME[ext]};base64,{data}">'
            return f"<figure>{img}{cap}</figure>"
    return f"<figure>{cap}</figure>"
