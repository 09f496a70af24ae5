"""A small LaTeX subset to presentation MathML: what the report's tables, headings and equations use.

:func:`to_mathml` turns ``\\alpha_{i-1}``, ``q_2 + \\pi/2``, ``\\lvert\\tau\\rvert``, ``\\ddot{q}``,
``\\mathrm{m/s^2}``, ``\\frac{3(q_f - q_0)}{t_f^2}`` or ``\\theta_3 = \\pm\\arccos c_3`` into a
``<math>`` element that current browsers render natively (MathML Core: no script, no web font).

The subset, read as LaTeX reads it (spaces between tokens are ignored):

- letters (one italic identifier each) and numbers (``2``, ``0.5``); operators ``+ - = < > ( ) [ ] , ; :
  / | ! .``; primes ``q'``, ``q''``;
- ``_`` and ``^`` with one token or a ``{group}``;
- Greek letters (``\\alpha`` .. ``\\omega``, ``\\Delta`` ..), ``\\frac{a}{b}``, ``\\sqrt{a}``,
  ``\\dot{x}``, ``\\ddot{x}``, ``\\hat{x}``, ``\\bar{x}``, ``\\vec{x}``;
- upright words: ``\\mathrm{N\\,m}`` (units), ``\\text{if }`` (words, spaces kept), ``\\operatorname{atan2}``
  and the functions ``\\sin \\cos \\tan \\arcsin \\arccos \\arctan \\exp \\ln \\max \\min``;
- symbols ``\\pm \\mp \\cdot \\times \\le \\ge \\ne \\approx \\to \\infty \\partial \\ldots \\cdots
  \\lvert \\rvert \\vert \\lVert \\rVert \\langle \\rangle \\lt \\gt \\top \\circ \\degree``, delimiters
  after ``\\left``/``\\right`` (which MathML stretches by itself), spaces ``\\, \\; \\: \\! \\quad
  \\qquad``, ``\\{ \\}``.

Anything else is a :class:`MathMarkupError` (the section's author wrote it, a test renders every
section), not silently shown as raw text.
"""

from __future__ import annotations

import html
import re
from functools import lru_cache

from ..errors import InputError

__all__ = ["MathMarkupError", "to_mathml", "to_text"]


class MathMarkupError(InputError):
    """Maths markup outside the subset :func:`to_mathml` reads; the message names the markup."""


GREEK = {
    "alpha": "α", "beta": "β", "gamma": "γ", "delta": "δ", "epsilon": "ϵ", "varepsilon": "ε", "zeta": "ζ",
    "eta": "η", "theta": "θ", "vartheta": "ϑ", "iota": "ι", "kappa": "κ", "lambda": "λ", "mu": "μ",
    "nu": "ν", "xi": "ξ", "pi": "π", "rho": "ρ", "sigma": "σ", "tau": "τ", "upsilon": "υ", "phi": "ϕ",
    "varphi": "φ", "chi": "χ", "psi": "ψ", "omega": "ω",
    "Gamma": "Γ", "Delta": "Δ", "Theta": "Θ", "Lambda": "Λ", "Xi": "Ξ", "Pi": "Π", "Sigma": "Σ",
    "Phi": "Φ", "Psi": "Ψ", "Omega": "Ω",
}
SYMBOLS = {  # command -> operator character
    "pm": "±", "mp": "∓", "cdot": "⋅", "times": "×", "le": "≤", "leq": "≤", "ge": "≥", "geq": "≥",
    "ne": "≠", "neq": "≠", "approx": "≈", "to": "→", "rightarrow": "→", "infty": "∞", "partial": "∂",
    "ldots": "…", "cdots": "⋯", "lvert": "|", "rvert": "|", "vert": "|", "lVert": "‖", "rVert": "‖",
    "langle": "⟨", "rangle": "⟩", "lt": "<", "gt": ">", "top": "⊤", "circ": "∘", "degree": "°",
    "{": "{", "}": "}", "sum": "∑", "in": "∈", "equiv": "≡", "prime": "′",
}
FUNCTIONS = ("sin", "cos", "tan", "arcsin", "arccos", "arctan", "exp", "ln", "log", "max", "min", "det")
SPACES = {",": "0.1667em", ":": "0.2222em", ";": "0.2778em", "!": "-0.1667em", "quad": "1em", "qquad": "2em",
          " ": "0.25em"}
ACCENTS = {"dot": "˙", "ddot": "¨", "hat": "^", "bar": "¯", "vec": "→", "tilde": "~"}
OPERATORS = set("+-=<>()[],;:/|!.*")
_TOKEN = re.compile(r"\\(text|operatorname)\{([^{}]*)\}|\\([A-Za-z]+|.)|(\d+(?:\.\d+)?)|(\s+)|(.)", re.S)
_PRIMES = {1: "′", 2: "″", 3: "‴"}


def _tokens(tex: str) -> list[tuple[str, str]]:
    """(kind, value): kind is "text", "operatorname", "cmd", "num", "char" (spaces dropped, as
    LaTeX drops them in maths; kept inside ``\\text{...}``)."""
    out = []
    for m in _TOKEN.finditer(tex):
        word, text, cmd, number, space, char = m.groups()
        if word is not None:
            out.append((word, text))
        elif cmd is not None:
            out.append(("cmd", cmd))
        elif number is not None:
            out.append(("num", number))
        elif space is None:
            out.append(("char", char))
    return out


class _Parser:
    def __init__(self, tex: str):
        self.tex = tex
        self.toks = _tokens(tex)
        self.i = 0

    def error(self, what: str):
        raise MathMarkupError(f"maths {self.tex!r}: {what}")

    def peek(self):
        return self.toks[self.i] if self.i < len(self.toks) else (None, None)

    def next(self):
        tok = self.peek()
        self.i += 1
        return tok

    def row(self, upright=False, until=None) -> str:
        """Atoms with their scripts, up to ``until`` ("}") or the end: one MathML node."""
        nodes = []
        while True:
            kind, val = self.peek()
            if kind is None:
                if until is not None:
                    self.error("a { is not closed")
                break
            if kind == "char" and val == until:
                self.i += 1
                break
            if kind == "char" and val == "}":
                self.error("a } without its {")
            node = self.scripted(upright)
            if node in _SIGNS and (not nodes or (nodes[-1].startswith(("<mo>", "<mo "))
                                                 and nodes[-1] not in _CLOSING)):
                node = node.replace("<mo>", '<mo lspace="0" rspace="0">')  # a sign, not a binary operator
            nodes.append(node)
        nodes = _merge_words(nodes) if upright else nodes
        return nodes[0] if len(nodes) == 1 else "<mrow>" + "".join(nodes) + "</mrow>"

    def group(self, upright=False) -> str:
        """A ``{group}`` or one token (the argument of ``_``, ``^``, ``\\frac``, ...)."""
        kind, val = self.peek()
        if kind == "char" and val == "{":
            self.i += 1
            return self.row(upright, until="}")
        if kind is None:
            self.error("an argument is missing at the end")
        return self.atom(upright)

    def scripted(self, upright=False) -> str:
        base = self.atom(upright)
        sub = sup = None
        primes = 0
        while True:
            kind, val = self.peek()
            if kind == "char" and val == "'":
                self.i += 1
                primes += 1
            elif kind == "char" and val in "_^":
                self.i += 1
                arg = self.group(upright)
                if val == "_":
                    if sub is not None:
                        self.error("two subscripts on one base")
                    sub = arg
                else:
                    if sup is not None:
                        self.error("two superscripts on one base")
                    sup = arg
            else:
                break
        if primes:
            mark = f"<mo>{_PRIMES.get(primes, '′' * primes)}</mo>"
            sup = mark if sup is None else f"<mrow>{mark}{sup}</mrow>"
        if sub is not None and sup is not None:
            return f"<msubsup>{base}{sub}{sup}</msubsup>"
        if sub is not None:
            return f"<msub>{base}{sub}</msub>"
        if sup is not None:
            return f"<msup>{base}{sup}</msup>"
        return base

    def atom(self, upright=False) -> str:
        kind, val = self.next()
        if kind == "num":
            return f"<mn>{val}</mn>"
        if kind == "text":
            return f"<mtext>{html.escape(val)}</mtext>"
        if kind == "operatorname":
            return self.function(_word(html.escape(val.strip())))
        if kind == "char":
            if val == "{":
                return self.row(upright, until="}")
            if val.isalpha():
                ch = html.escape(val)
                return f'<mi mathvariant="normal">{ch}</mi>' if upright else f"<mi>{ch}</mi>"
            if val in OPERATORS:
                return _mo("−" if val == "-" else val)
            self.error(f"{val!r} is not in the subset")
        return self.command(val, upright)

    def function(self, name: str) -> str:
        """A function's name (sin, atan2) with TeX's thin spaces: before it, and after it unless its
        argument is in parentheses."""
        kind, val = self.peek()
        after = "" if (kind, val) in (("char", "("), ("cmd", "left")) else _THIN
        return f"<mrow>{_THIN}{name}{after}</mrow>"

    def command(self, name: str, upright: bool) -> str:
        if name in GREEK:
            ch = GREEK[name]
            return f'<mi mathvariant="normal">{ch}</mi>' if name[0].isupper() else f"<mi>{ch}</mi>"
        if name in SYMBOLS:
            return _mo(SYMBOLS[name])
        if name in SPACES:
            return f'<mspace width="{SPACES[name]}"></mspace>'
        if name in FUNCTIONS:
            return self.function(f"<mi>{name}</mi>")
        if name == "frac":
            num = self.group(upright)
            den = self.group(upright)
            return f"<mfrac>{num}{den}</mfrac>"
        if name == "sqrt":
            return f"<msqrt>{self.group(upright)}</msqrt>"
        if name in ACCENTS:
            return f'<mover accent="true">{self.group(upright)}<mo>{ACCENTS[name]}</mo></mover>'
        if name in ("text", "operatorname"):
            self.error(f"\\{name} needs {{...}} without braces inside")
        if name == "mathrm":
            return self.group(upright=True)
        if name in ("left", "right"):
            kind, val = self.next()
            if kind == "char" and val == ".":
                return ""
            if kind == "char" and val in "()[]|":
                return f"<mo>{val}</mo>"  # stretches over its contents
            if kind == "cmd" and val in SYMBOLS:
                return _mo(SYMBOLS[val])
            self.error(f"\\{name} needs a delimiter")
        self.error(f"\\{name} is not in the subset")


_THIN = '<mspace width="0.1667em"></mspace>'
_SIGNS = {"<mo>−</mo>", "<mo>+</mo>", "<mo>±</mo>", "<mo>∓</mo>"}


def _mo(ch: str) -> str:
    if ch == "/":  # a solidus, as in TeX: no space around it (m/s, pi/2), where MathML would put some
        return '<mo lspace="0" rspace="0">/</mo>'
    if ch in "()[]|‖":  # as in TeX: a parenthesis or bar is as tall as the text, with no space beside it
        return f'<mo stretchy="false" lspace="0" rspace="0">{ch}</mo>'
    return f"<mo>{html.escape(ch)}</mo>"


_UPRIGHT_LETTER = re.compile(r'<mi mathvariant="normal">([A-Za-z])</mi>')


def _merge_words(nodes: list[str]) -> list[str]:
    """In upright text (``\\mathrm{rad}``) a run of letters is one identifier, as in a word."""
    out: list[str] = []
    word = ""
    for node in nodes:
        m = _UPRIGHT_LETTER.fullmatch(node)
        if m:
            word += m.group(1)
            continue
        if word:
            out.append(_word(word))
            word = ""
        out.append(node)
    if word:
        out.append(_word(word))
    return out


def _word(w: str) -> str:
    return f'<mi mathvariant="normal">{w}</mi>' if len(w) == 1 else f"<mi>{w}</mi>"


#: What may end an operand: after it a + or - is a binary operator, after any other operator a sign.
_CLOSING = {_mo(c) for c in ")]|‖⟩}"} | {f"<mo>{c}</mo>" for c in ")]|‖⟩}"}


@lru_cache(maxsize=4096)
def to_mathml(tex: str, display: bool = False) -> str:
    """``tex`` (the subset above) as a ``<math>`` element; ``display``: a block equation.

    Raises
    ------
    MathMarkupError
        For markup outside the subset, naming it.
    """
    body = _Parser(tex).row()
    attr = ' display="block"' if display else ""
    return f"<math{attr}>{body}</math>"


_TAGS = re.compile(r"<[^>]+>")


def to_text(tex: str) -> str:
    """What a reader copies from the rendered maths (its characters, no markup): for alt text."""
    return html.unescape(_TAGS.sub("", to_mathml(tex)))
