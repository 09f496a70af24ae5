r"""A report as data (sections of text, tables, equations and figures) and its renderers.

The study code builds a :class:`Document`; :func:`render_html` turns it into one self-contained HTML file
(images inlined, plotly.js inlined once, gzip-compressed, MathML equations: it opens offline, from disk, with no server)
and :func:`render_markdown` into a Markdown file that links the PNG figures beside it.

Maths is written once, in a small LaTeX subset (:mod:`.texmath`), and typeset in both: MathML in the HTML,
``$...$`` LaTeX in the Markdown. Any text a block shows (a paragraph, a table's header, cells and caption,
a figure's caption, a section's title) is *rich text*: a ``str``, a :class:`Math`, or a list/tuple of
them, and :func:`tex` writes one from a string with ``$...$`` spans::

    Table([tex(r"$\alpha_{i-1}$"), tex(r"peak $\lvert\tau\rvert$ (N m)")], rows)
    Text(tex(r"The hand's speed $v$ is at most ") + (f"{v:g} m/s", ))

Use :func:`tex` on the report's own words only; put names that come from a file (robot, motion) in as
separate ``str`` parts, so that a ``$`` in them stays a dollar sign.
"""

from __future__ import annotations

import base64
import html
import re
from dataclasses import dataclass, field

from .texmath import MathMarkupError, to_mathml, to_text


@dataclass(frozen=True)
class Math:
    """Inline maths: ``tex`` in the LaTeX subset of :mod:`.texmath` (``\\alpha_{i-1}``,
    ``\\ddot{q}``, ``\\mathrm{m/s^2}``), MathML in HTML and ``$tex$`` in Markdown."""

    tex: str

    def mathml(self) -> str:
        return to_mathml(self.tex.strip())

    def markdown(self) -> str:
        # "|" would end a Markdown table cell: \vert is the same bar in LaTeX
        return "$" + self.tex.replace("|", r"\vert ").strip() + "$"


@dataclass(frozen=True)
class Link:
    """A link to a section of the report, in rich text: ``key`` is the section's key (its HTML id),
    ``anchor`` its Markdown heading's anchor (:func:`heading_anchor` of its title)."""

    text: str
    key: str
    anchor: str


_DOLLAR = re.compile(r"(?<!\\)\$(.+?)(?<!\\)\$", re.S)


def tex(text: str) -> tuple:
    """Rich text from ``text`` with ``$...$`` maths spans: ``tex(r"peak $\\lvert\\tau\\rvert$")`` is
    ``("peak ", Math(r"\\lvert\\tau\\rvert"))``; ``\\$`` is a dollar sign. The maths is checked here
    (:class:`~.texmath.MathMarkupError` for markup outside the subset)."""
    parts: list = []
    last = 0
    for m in _DOLLAR.finditer(text):
        if m.start() > last:
            parts.append(text[last:m.start()].replace(r"\$", "$"))
        to_mathml(m.group(1).strip())  # fail where the section is built, not when the page is written
        parts.append(Math(m.group(1)))
        last = m.end()
    if last < len(text):
        parts.append(text[last:].replace(r"\$", "$"))
    return tuple(parts)


def _parts(rich) -> list:
    """The parts (``str`` and :class:`Math`) of rich text."""
    if isinstance(rich, str | Math | Link):
        return [rich]
    out = []
    for p in rich:
        out.extend(_parts(p))
    return out


def plain_text(rich) -> str:
    """Rich text as plain characters (maths as a reader would copy it): for alt text and anchors."""
    return "".join(p if isinstance(p, str) else p.text if isinstance(p, Link) else to_text(p.tex.strip())
                   for p in _parts(rich))


@dataclass
class Text:
    """A paragraph (rich text). ``**bold**``, ``*italic*`` and ``code`` spans are kept as they are in Markdown."""

    text: object
    kind: str = "p"  # "p", or "note" (a highlighted aside), or "pre" (monospace block)


@dataclass
class Table:
    """A table; its header, cells and caption are rich text (``str``, :class:`Math`, :func:`tex`)."""

    header: list
    rows: list[list]
    caption: object = ""
    align: str = ""  # one letter per column, "l" or "r"; default: first column left, the rest right


@dataclass
class Equation:
    """A displayed equation: ``latex`` for Markdown, ``mathml`` (presentation MathML) for HTML; without
    ``mathml`` the HTML typesets ``latex`` itself (it must then keep to the subset of :mod:`.texmath`)."""

    latex: str
    mathml: str = ""
    label: str = ""


@dataclass
class Figure:
    """A figure: files written beside the report (``files`` maps extension -> file name) and, for HTML,
    an optional interactive fragment (a plotly ``<div>`` without the library), shown there instead of
    the image under ``interactive_caption`` when one is given (the caption must say what is seen)."""

    name: str
    caption: object  # rich text
    files: dict[str, str] = field(default_factory=dict)
    interactive: str = ""
    interactive_caption: str = ""


@dataclass
class Section:
    key: str
    title: object  # rich text
    blocks: list = field(default_factory=list)

    def add(self, *blocks) -> Section:
        self.blocks.extend(blocks)
        return self


@dataclass
class Document:
    title: str
    subtitle: str = ""
    sections: list[Section] = field(default_factory=list)
    #: a box at the top (the study's assumptions), before the sections and outside their numbering
    preface: Section | None = None

    def section(self, key: str, title: str) -> Section:
        sec = Section(key, title)
        self.sections.append(sec)
        return sec


# --- Markdown ------------------------------------------------------------------------------------


# What a Markdown viewer would take as the start of raw HTML: < before a letter, /, ! or ? (CommonMark).
_TAG_START = re.compile(r"<(?=[A-Za-z/!?])")
_CODE_SPAN = re.compile(r"(`+)(.+?)\1", re.S)


def md_rich(rich) -> str:
    """Rich text in Markdown: :func:`md_text` for the words, ``$...$`` for the maths, ``[text](#anchor)``
    for a link."""
    return "".join(md_text(p) if isinstance(p, str) else _md_link(p) if isinstance(p, Link) else p.markdown()
                   for p in _parts(rich))


def _md_link(link: Link) -> str:
    return f"[{md_text(link.text).replace('[', '(').replace(']', ')')}](#{link.anchor})"


def md_text(text) -> str:
    """``text`` safe in Markdown: a ``<`` that would open raw HTML (``<script>``, ``<img onerror=...>``,
    from a robot, motion or study name) becomes ``&lt;``; code spans, where HTML is not read, and
    comparisons such as ``x < 1`` or ``<=`` stay as they are. A ``$`` is escaped, so that a viewer
    that reads ``$...$`` as maths shows it as written."""
    text = str(text)
    out, last = [], 0
    for m in _CODE_SPAN.finditer(text):
        out += [_md_words(text[last:m.start()]), m.group(0)]
        last = m.end()
    out.append(_md_words(text[last:]))
    return "".join(out)


def _md_words(text: str) -> str:
    return _TAG_START.sub("&lt;", text).replace("$", "\\$")


def _md_cell(rich) -> str:
    """A table cell with its own pipes escaped (``a | b`` would split the cell; maths uses \\vert)."""
    return "".join(md_text(p).replace("|", "\\|") if isinstance(p, str)
                   else _md_link(p) if isinstance(p, Link) else p.markdown()
                   for p in _parts(rich)).replace("\n", " ")


def _md_table(t: Table) -> str:
    align = t.align or ("l" + "r" * (len(t.header) - 1))
    sep = ["---" if a == "l" else "---:" for a in align]
    lines = ["| " + " | ".join(map(_md_cell, t.header)) + " |", "| " + " | ".join(sep) + " |"]
    lines += ["| " + " | ".join(map(_md_cell, row)) + " |" for row in t.rows]
    if t.caption:
        lines = [f"*{md_rich(t.caption)}*", ""] + lines
    return "\n".join(lines)


def render_markdown(doc: Document) -> str:
    out = [f"# {md_text(doc.title)}", ""]
    if doc.subtitle:
        out += [md_text(doc.subtitle), ""]
    if doc.preface is not None:
        out += [f"## {md_rich(doc.preface.title)}", ""]
        out += _md_blocks(doc.preface.blocks)
    out += ["## Contents", ""]
    out += [f"{i}. [{md_rich(s.title)}](#{_anchor(plain_text(s.title))})" for i, s in enumerate(doc.sections, 1)]
    out.append("")
    for sec in doc.sections:
        out += [f"## {md_rich(sec.title)}", ""]
        out += _md_blocks(sec.blocks)
    return "\n".join(out).rstrip() + "\n"


def _md_blocks(blocks) -> list[str]:
    out: list[str] = []
    for b in blocks:
        if isinstance(b, Text):
            if b.kind == "pre":
                out += ["```", plain_text(b.text), "```"]
            elif b.kind == "note":
                out += ["> " + line for line in md_rich(b.text).splitlines()]
            else:
                out.append(md_rich(b.text))
        elif isinstance(b, Table):
            out.append(_md_table(b))
        elif isinstance(b, Equation):
            out += ["$$", b.latex, "$$"]
        elif isinstance(b, Figure):
            img = b.files.get("png") or b.files.get("gif") or b.files.get("svg")
            if img:
                out.append(f"![{md_text(plain_text(b.caption).split('. ')[0].rstrip('.'))}]({img})")
                out.append("")
            out.append(f"*Figure: {md_rich(b.caption)}*" + _other_files(b, img))
        out.append("")
    return out


def _other_files(fig: Figure, shown: str | None) -> str:
    others = [f"[{ext}]({name})" for ext, name in fig.files.items() if name != shown]
    return (" (also " + ", ".join(others) + ")") if others else ""


def heading_anchor(title) -> str:
    """The anchor a Markdown viewer gives the heading ``title`` (rich text), as the contents use it."""
    return _anchor(plain_text(title))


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
.tbl { margin: 10px 0 18px; }
table { border-collapse: collapse; font-variant-numeric: tabular-nums; font-size: 15px; }
.tbl .caption { color: var(--muted); font-style: italic; padding-bottom: 4px; }
th, td { padding: 4px 12px; border-bottom: 1px solid var(--rule); }
th { background: #eef2f7; text-align: left; vertical-align: bottom; }
table.dense { font-size: 14px; } table.dense th, table.dense td { padding: 4px 6px; }
table.dense td:first-child, table.named td:first-child { white-space: nowrap; }
td.r, th.r { text-align: right; }
figure { margin: 16px 0 24px; }
figure img { max-width: 100%; height: auto; border: 1px solid var(--rule); border-radius: 4px; }
figcaption { color: var(--muted); font-size: 14px; margin-top: 4px; }
figcaption a { color: var(--accent); }
aside.box { background: #f3f7fc; border: 1px solid #b9cde6; border-left: 5px solid var(--accent);
            border-radius: 8px; padding: 4px 24px 12px; margin: 22px 0; }
aside.box h2 { font-size: 19px; margin: 10px 0 4px; border: none; }
aside.box .tbl { margin: 4px 0 6px; } aside.box td { vertical-align: top; }
a { color: var(--accent); }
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
p, figcaption, .caption { overflow-wrap: anywhere; }
@media (max-width: 1000px) {
  header { padding: 22px 20px 18px; } nav { padding: 10px 20px; } main { padding: 6px 16px 50px; }
  section, aside.box { padding: 6px 18px 18px; }
}
@media (max-width: 640px) {
  header { padding: 18px 14px 14px; } header h1 { font-size: 22px; }
  nav { padding: 8px 14px; position: static; } main { padding: 4px 8px 40px; }
  section, aside.box { padding: 4px 12px 14px; } th, td { padding: 3px 6px; } table { font-size: 14px; }
}
/* printing (to PDF from the browser): no navigation or sliders, no figure or table cut across pages */
@media print {
  nav, .slider-container, .updatemenu-container, .modebar-container { display: none !important; }
  body { background: white; font-size: 11pt; } header { background: none; color: black; padding: 0 0 8px; }
  header p { color: #333; } main { max-width: none; padding: 0; }
  section { border: none; padding: 0; margin: 0 0 12px; } aside.box { break-inside: avoid; }
  h2 { break-after: avoid; } figure, .tbl, .eq, pre { break-inside: avoid; }
  .table, .eq, pre { overflow: visible; }
}
"""

#: A table of this many columns or more is set closer (narrower padding, smaller type), so that an IK table of
#: a 7-joint arm with its residual columns fits a 900 px wide window.
DENSE_COLUMNS = 9
#: A first column whose cells are all this short (characters) is never wrapped.
SHORT_LABEL = 24

_MIME = {"png": "image/png", "gif": "image/gif", "svg": "image/svg+xml", "jpg": "image/jpeg"}


_MATH_SLOT = re.compile("\x00([0-9]+)\x00")


def _inline(rich) -> str:
    """Rich text in HTML: the words escaped, ``code``, **bold** and *italic* spans (which may hold maths)
    turned into HTML (a ``*`` inside code, or between word characters as in ``m3*L3``, stays), the maths
    into MathML, a :class:`Link` into ``<a href="#key">``."""
    maths = []
    words = []
    for p in _parts(rich):
        if isinstance(p, str):
            words.append(html.escape(p.replace("\x00", "")))
        else:
            words.append(f"\x00{len(maths)}\x00")
            maths.append(f'<a href="#{html.escape(p.key)}">{html.escape(p.text)}</a>' if isinstance(p, Link)
                         else p.mathml())
    s = "".join(words)
    pieces = re.split(r"(`[^`]+`)", s)  # code spans as they are; bold and *italic* outside them
    for k in range(0, len(pieces), 2):
        text = re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", pieces[k])
        pieces[k] = re.sub(r"(?<![\w*])\*(?=\S)([^*]+?)(?<=\S)\*(?![\w*])", r"<i>\1</i>", text)
    for k in range(1, len(pieces), 2):
        pieces[k] = f"<code>{pieces[k][1:-1]}</code>"
    return _MATH_SLOT.sub(lambda m: maths[int(m.group(1))], "".join(pieces))


def _equation_mathml(eq: Equation) -> str:
    if eq.mathml:
        return eq.mathml
    try:
        return to_mathml(eq.latex, display=True)
    except MathMarkupError:  # LaTeX beyond the subset (e.g. a printer's): shown as written
        return "<pre>" + html.escape(eq.latex) + "</pre>"


def _html_table(t: Table) -> str:
    align = t.align or ("l" + "r" * (len(t.header) - 1))
    cls = ["" if a == "l" else ' class="r"' for a in align]
    head = "".join(f"<th{c}>{_inline(h)}</th>" for h, c in zip(t.header, cls, strict=False))
    body = "".join("<tr>" + "".join(f"<td{c}>{_inline(v if isinstance(v, str | Math | tuple | list) else str(v))}"
                                    "</td>" for v, c in zip(row, cls, strict=False))
                   + "</tr>" for row in t.rows)
    # the caption above the table's box, not inside it: a table wider than the page scrolls in its box, and
    # its caption stays whole above it (a <caption> is as wide as its table, so it would scroll away too)
    cap = f'<div class="caption">{_inline(t.caption)}</div>' if t.caption else ""
    # a first column that names its rows (an empty corner cell) or holds short labels (a joint, a branch, a
    # motor: EX-36M) keeps each on one line; a first column of sentences wraps
    first = [plain_text(r[0] if isinstance(r[0], str | Math | tuple | list) else str(r[0])) for r in t.rows if r]
    named = bool(t.header) and (t.header[0] == "" or max(map(len, first), default=0) <= SHORT_LABEL)
    kinds = (["dense"] if len(t.header) >= DENSE_COLUMNS else []) + (["named"] if named else [])
    dense = f' class="{" ".join(kinds)}"' if kinds else ""
    return (f'<div class="tbl">{cap}<div class="table"><table{dense}><thead><tr>{head}</tr></thead>'
            f'<tbody>{body}</tbody></table></div></div>')


def render_html(doc: Document, folder, head_script: str | None = None) -> str:
    """One self-contained HTML page. Images are read from ``folder`` and inlined as data URIs;
    ``head_script`` (e.g. the whole plotly.js in a ``<script>`` element) goes into ``<head>``."""
    from pathlib import Path

    folder = Path(folder)
    parts = []
    if doc.preface is not None:
        pre = doc.preface
        parts.append(f'<aside class="box" id="{pre.key}"><h2>{_inline(pre.title)}</h2>'
                     f'{_html_blocks(pre.blocks, folder)}</aside>')
    for i, sec in enumerate(doc.sections, 1):
        parts.append(f'<section id="{sec.key}"><h2>{i}. {_inline(sec.title)}</h2>{_html_blocks(sec.blocks, folder)}'
                     '</section>')
    nav = "".join(f'<a href="#{s.key}">{i}. {_inline(s.title)}</a>' for i, s in enumerate(doc.sections, 1))
    script = head_script or ""
    sub = f"<p>{_inline(doc.subtitle)}</p>" if doc.subtitle else ""
    return ("<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>{html.escape(doc.title)}"
            f"</title><style>{_CSS}</style>{script}</head><body><header><h1>{html.escape(doc.title)}</h1>{sub}"
            f"</header><nav>{nav}</nav><main>{''.join(parts)}</main></body></html>\n")


def _html_blocks(blocks, folder) -> str:
    body = []
    for b in blocks:
        if isinstance(b, Text):
            if b.kind == "pre":
                body.append(f"<pre>{html.escape(plain_text(b.text))}</pre>")
            elif b.kind == "note":
                body.append(f'<p class="note">{_inline(b.text)}</p>')
            else:
                body.append(f"<p>{_inline(b.text)}</p>")
        elif isinstance(b, Table):
            body.append(_html_table(b))
        elif isinstance(b, Equation):
            body.append(f'<div class="eq">{_equation_mathml(b)}</div>')
        elif isinstance(b, Figure):
            body.append(_html_figure(b, folder))
    return "".join(body)


def _html_figure(fig: Figure, folder) -> str:
    links = " ".join(f'<a href="{html.escape(name)}">{ext.upper()}</a>' for ext, name in fig.files.items())
    text = fig.interactive_caption if fig.interactive and fig.interactive_caption else fig.caption
    cap = f"<figcaption>{_inline(text)}{' · ' + links if links else ''}</figcaption>"
    if fig.interactive:
        return f"<figure>{fig.interactive}{cap}</figure>"
    for ext in ("gif", "png", "svg"):
        if ext in fig.files:
            data = base64.b64encode((folder / fig.files[ext]).read_bytes()).decode("ascii")
            img = f'<img alt="{html.escape(plain_text(fig.caption))}" src="data:{_MIME[ext]};base64,{data}">'
            return f"<figure>{img}{cap}</figure>"
    return f"<figure>{cap}</figure>"
