"""Maths in the report: the LaTeX subset typeset as MathML for HTML and kept as $...$ for Markdown."""

from __future__ import annotations

import re
from xml.etree import ElementTree

import pytest

from kinedyn.report.document import (
    Document,
    Equation,
    Figure,
    Math,
    Table,
    Text,
    plain_text,
    render_html,
    render_markdown,
    tex,
)
from kinedyn.report.texmath import MathMarkupError, to_mathml, to_text

MML = "{http://www.w3.org/1998/Math/MathML}"


def tree(tex_src, display=False):
    """The MathML as an element tree (it must be well-formed XML)."""
    xml = to_mathml(tex_src, display).replace("<math", '<math xmlns="http://www.w3.org/1998/Math/MathML"', 1)
    return ElementTree.fromstring(xml)


def shape(el) -> str:
    """A compact picture of a MathML tree: tag(children) or tag:text."""
    tag = el.tag.replace(MML, "")
    kids = list(el)
    if not kids:
        return f"{tag}:{el.text or ''}"
    return f"{tag}(" + " ".join(shape(k) for k in kids) + ")"


@pytest.mark.parametrize("src, expected", [
    (r"\alpha_{i-1}", "math(msub(mi:α mrow(mi:i mo:− mn:1)))"),
    (r"q_2 + \pi/2", "math(mrow(msub(mi:q mn:2) mo:+ mi:π mo:/ mn:2))"),  # the solidus without space:
    (r"a/b", "math(mrow(mi:a mo:/ mi:b))"),
    (r"\lvert\tau\rvert", "math(mrow(mo:| mi:τ mo:|))"),
    (r"\ddot{q}", "math(mover(mi:q mo:¨))"),
    (r"\dot q_2", "math(msub(mover(mi:q mo:˙) mn:2))"),
    (r"q''", "math(msup(mi:q mo:″))"),
    (r"\mathrm{rad/s^2}", "math(mrow(mi:rad mo:/ msup(mi:s mn:2)))"),
    (r"\frac{3(q_f - q_0)}{t_f^2}", "math(mfrac(mrow(mn:3 mo:( msub(mi:q mi:f) mo:− msub(mi:q mn:0) mo:)) "
                                    "msubsup(mi:t mi:f mn:2)))"),
    # a function's name gets a thin space before it, and after it unless its argument is in parentheses
    (r"\theta_1 = \operatorname{atan2}(y, x)", "math(mrow(msub(mi:θ mn:1) mo:= mrow(mspace: mi:atan2) mo:( mi:y "
                                                "mo:, mi:x mo:)))"),
    (r"L\sin q", "math(mrow(mi:L mrow(mspace: mi:sin mspace:) mi:q))"),
    (r"\pm\sqrt{1 - c_3^2}", "math(mrow(mo:± msqrt(mrow(mn:1 mo:− msubsup(mi:c mn:3 mn:2)))))"),
    (r"\text{peak } x", "math(mrow(mtext:peak  mi:x))"),
    (r"\Delta", "math(mi:Δ)"),
])
def test_the_subset_becomes_mathml(src, expected):
    assert shape(tree(src)) == expected


def test_upright_letters_and_display():
    el = tree(r"\mathrm{m}", display=True)
    assert el.get("display") == "block" and el[0].get("mathvariant") == "normal"
    assert to_text(r"\alpha_{i-1}") == "αi−1"
    assert "&lt;" in to_mathml(r"a < b")  # escaped inside <mo>
    assert '<mo lspace="0" rspace="0">/</mo>' in to_mathml("m/s")


@pytest.mark.parametrize("bad", [r"\foo", r"a_{b", r"a}", r"x^", r"a_1_2", "a # b", r"\text{a{b}}", r"\left"])
def test_markup_outside_the_subset_is_an_error_naming_it(bad):
    with pytest.raises(MathMarkupError, match="maths"):
        to_mathml(bad)
    assert issubclass(MathMarkupError, ValueError)


def test_tex_splits_words_and_maths():
    assert tex(r"peak $\lvert\tau\rvert$ (N m)") == ("peak ", Math(r"\lvert\tau\rvert"), " (N m)")
    assert tex(r"costs \$5") == ("costs $5",)
    assert tex("no maths") == ("no maths",)
    with pytest.raises(MathMarkupError):
        tex(r"$\nope$")
    assert plain_text(("a ", Math(r"\tau_1"))) == "a τ1"


def _doc():
    doc = Document("T")
    doc.section("s", tex(r"Joint $q_i$")).add(
        Text(tex(r"**Motion $1$:** $\tau = M(q)\ddot q$, a | b ") + ("$5 <script>",)),
        Table([tex(r"$\alpha_{i-1}$"), tex(r"peak $|\tau|$")], [[tex(r"$q_2 + \pi/2$"), "a|b"]],
              caption=tex(r"in $\mathrm{m/s^2}$")),
        Equation(latex=r"q(t) = a_0 + a_1 t"),
        Equation(latex=r"\begin{pmatrix} x \end{pmatrix}"),  # not in the subset: shown as written
        Figure("f", tex(r"The angle $\theta$. More")))
    return doc


def test_html_has_mathml_and_no_raw_maths(tmp_path):
    page = render_html(_doc(), tmp_path)
    assert "<h2>1. Joint <math><msub><mi>q</mi><mi>i</mi></msub></math></h2>" in page
    assert "<b>Motion <math><mn>1</mn></math>:</b>" in page  # bold around maths
    assert '<math display="block"><mrow><mi>q</mi><mo stretchy="false" lspace="0" rspace="0">(</mo>' in page
    assert r"<pre>\begin{pmatrix} x \end{pmatrix}</pre>" in page
    assert "$5 &lt;script&gt;" in page and "<script>" not in page
    words = re.sub(r"<math.*?</math>", "", page, flags=re.S)
    assert "alpha" not in words and "_{" not in words and "^2" not in words and "pi/" not in words


def test_markdown_keeps_latex(tmp_path):
    md = render_markdown(_doc())
    assert "## Joint $q_i$" in md and "[Joint $q_i$](#joint-qi)" in md
    assert r"**Motion $1$:** $\tau = M(q)\ddot q$, a | b \$5 &lt;script>" in md
    # in a table cell the maths keeps its bar as \vert, the words' bar is escaped
    assert r"| $\alpha_{i-1}$ | peak $\vert \tau\vert$ |" in md and r"| $q_2 + \pi/2$ | a\|b |" in md
    assert r"*in $\mathrm{m/s^2}$*" in md
    assert "$$\nq(t) = a_0 + a_1 t\n$$" in md
    assert "*Figure: The angle $\\theta$. More*" in md


def test_the_typeset_theta2_sentences_say_what_the_plain_ones_say():
    """The errata section's typeset sentences and the terminal summary's plain ones have the same words."""
    from kinedyn.report.kinematics import _WHY
    from kinedyn.report.sections.errata import WHY_THETA2

    def words(text):
        return [w for w in re.findall(r"[A-Za-z]{4,}", text) if w not in ("theta", "atan", "operatorname")]

    for plain, typeset in zip(_WHY, WHY_THETA2, strict=True):
        assert words(plain) == words(typeset)


def test_an_arm_without_a_closed_form_is_told_its_ik_was_numeric(tmp_path):
    """The IK section writes the report's closed form only for an arm laid out as the report's; an arm
    with no closed form says the solutions were found numerically (and shows no such equations)."""
    import dataclasses

    import kinedyn as kd
    from kinedyn.io.study import default_study
    from kinedyn.report.compute import compute_study
    from kinedyn.report.document import Equation, render_markdown
    from kinedyn.report.sections import Inputs, build_section

    study = dataclasses.replace(default_study(), robot=kd.planar_2r(), ik_points=((1.2, 0.8, 0.0),), motions=(),
                                sweep_to=(1.0, 1.0),
                                circle=None, sections=("ik",))
    (tmp_path / "figures").mkdir()
    sec = build_section("ik", Inputs(study, compute_study(study), tmp_path, False))
    assert not [b for b in sec.blocks if isinstance(b, Equation)]
    md = render_markdown(Document("t", sections=[sec]))
    assert "solved numerically" in md and "solved in closed form" not in md and "atan2" not in md
    assert "| $q_{1}$ (rad) | $q_{2}$ (rad) |" in md
