"""What a section module gets: :class:`Page`, the study's inputs and a place for its blocks, figures
and animations; and the number formats every section uses (:func:`num`, :func:`vec`).

A section draws a figure and hands it to :meth:`Page.figure`, which writes its files at once (into the
report's temporary folder) and returns the :class:`~kinedyn.report.document.Figure` block that names
them. So a section is a self-contained job: it can run in this process or in a worker, and gives the
same files either way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from ..._text import tidy
from ..document import Figure, tex

#: The longest figure title on one line (characters): wider would be cut off by the narrowest figure.
TITLE_WIDTH = 56


@dataclass(frozen=True)
class Inputs:
    """What every section is built from (the same for all of them; sent to a worker as it is)."""

    study: object  #: the study (:class:`kinedyn.io.study.Study`)
    data: object  #: its numbers (the :class:`kinedyn.report.data.StudyResults` of ``compute_study``)
    folder: Path  #: the report folder being written (figures go to ``folder / "figures"``)
    animations: bool  #: render GIF/MP4 animations (else a still stands in for each)


#: Decimals of a joint value or rate as the report shows it, by unit: 0.01 deg is 1.7e-4 rad, so 2 decimals
#: in deg give the resolution that 4 give in rad (97.16 deg, 1.6958 rad); lengths in m keep 4.
DECIMALS = {"rad": 4, "deg": 2, "m": 4}


@dataclass(frozen=True)
class Units:
    """The unit the report writes angles in: the study's ``angle_unit`` ("rad" or "deg"). Joint values,
    pitches, roll-pitch-yaw and rates of revolute joints are shown in it (text, tables, figure axes);
    lengths stay m, and the data files stay SI (rad), which they say."""

    angle: str = "rad"

    @property
    def factor(self) -> float:
        """Shown value per radian: 1, or 180/pi."""
        return 180.0 / math.pi if self.angle == "deg" else 1.0

    def of(self, revolute: bool) -> str:
        """A joint's position unit: the angle unit, or "m" for a prismatic joint."""
        return self.angle if revolute else "m"

    def rate(self, revolute: bool, power: int = 1) -> str:
        """A joint's rate unit as a name: ``"deg/s"``, ``"rad/s^2"``, ``"m/s^3"``."""
        return self.of(revolute) + "/s" + (f"^{power}" if power > 1 else "")

    def rate_tex(self, revolute: bool, power: int = 1) -> str:
        """:meth:`rate` as inline maths, ``$\\mathrm{deg/s^2}$``."""
        return r"$\mathrm{" + self.rate(revolute, power) + "}$"

    def angle_value(self, x):
        """An angle (rad; a number or an array) in the shown unit."""
        return x * self.factor if self.angle == "deg" else x

    def decimals(self, revolute: bool = True) -> int:
        """The decimals a joint value or rate is shown to (:data:`DECIMALS`): 2 for an angle in deg, else 4."""
        return DECIMALS[self.of(revolute)]

    def text(self, x, revolute: bool = True, trim: bool = False) -> str:
        """A joint value or rate ``x`` (SI: rad or m, per s) in the shown unit to its :meth:`decimals`, by
        :func:`num`: ``97.16`` (deg), ``1.6958`` (rad). ``trim``: trailing zeros dropped, for a sentence
        (``45``, ``-152.65``). The one formatter of joint values; :meth:`cells` is it for a vector."""
        x = self.angle_value(float(x)) if revolute else float(x)
        out = num(x, self.decimals(revolute), scale=self.factor if revolute else 1.0)
        return _trim(out) if trim else out

    def cells(self, robot, q, trim: bool = False) -> list[str]:
        """Joint values or rates ``q`` (n,), SI, one text per joint by :meth:`text` (the revolute joints in
        the shown unit, the prismatic ones in m)."""
        return [self.text(x, bool(r), trim) for x, r in zip(q, robot.revolute, strict=True)]

    def given(self, x) -> str:
        """An angle the study gives (rad), as the report writes it: ``-1.5708`` in rad (4 decimals), ``-90`` or
        ``12.5`` in deg (to 4 decimals, trailing zeros dropped: the value as the file wrote it)."""
        if self.angle != "deg":
            return num(x)
        v = round(float(x) * self.factor, 4) + 0.0
        return f"{v:g}" if abs(v) < 1e5 else f"{v:.4e}"

    def joints(self, robot, q):
        """Joint values or rates ``q`` (..., n), SI, in the shown unit: the revolute joints' columns
        scaled, the prismatic ones (m) as they are."""
        import numpy as np

        q = np.asarray(q, dtype=float)
        if self.angle != "deg":
            return q
        return q * np.where(np.asarray(robot.revolute, dtype=bool), self.factor, 1.0)

    def joints_unit(self, robot) -> str:
        """The unit of a vector of joint values: the angle unit, "m", or both ("deg and m")."""
        kinds = {self.of(bool(r)) for r in robot.revolute}
        return " and ".join(sorted(kinds, key=lambda u: u == "m")) if kinds else self.angle


class Page:
    """One section being built: its inputs, and the blocks it adds (:meth:`add`) in order."""

    def __init__(self, inputs: Inputs):
        self.inputs = inputs
        self.study = inputs.study
        self.units = Units(inputs.study.angle_unit)
        self.robot = inputs.study.robot
        self.data = inputs.data
        self.animations = inputs.animations
        self.blocks: list = []

    def add(self, *blocks) -> None:
        self.blocks.extend(b for b in blocks if b is not None)

    def figure(self, fig, name: str, caption: str, interactive: str = "", interactive_caption: str = "") -> Figure:
        """Write a drawn matplotlib figure as ``figures/NAME.png`` / ``.svg`` (as the study's formats
        ask) and describe it. ``interactive``: a plotly view the HTML page shows instead of the image,
        under ``interactive_caption`` (what that view shows; default ``caption``)."""
        from ...viz import save_figure

        formats = self.study.formats
        files = {ext: f"figures/{name}.{ext}" for ext in ("png", "svg")
                 if ext in formats or (ext == "png" and ("md" in formats or "html" in formats))}
        if files:
            save_figure(fig, [self.inputs.folder / rel for rel in files.values()], dpi=self.study.dpi)
        return Figure(name=name, caption=caption, files=files, interactive=interactive,
                      interactive_caption=interactive_caption)

    def animation(self, anim, name: str, caption: str) -> Figure | None:
        """Write an animation as ``figures/NAME.gif`` (and ``.mp4`` where asked and ffmpeg exists)."""
        from ...viz import save_animation
        from ...viz.animation import find_ffmpeg

        exts = ["gif"] if "gif" in self.study.formats or "html" in self.study.formats else []
        if "mp4" in self.study.formats and find_ffmpeg():
            exts.append("mp4")
        files = {}
        for ext in exts:
            rel = f"figures/{name}.{ext}"
            save_animation(anim, self.inputs.folder / rel, fps=self.study.fps)
            files[ext] = rel
        return Figure(name=name, caption=caption, files=files) if files else None

    def interactive_arm(self, name: str, q, t, title, hand_path=None) -> str:
        """The plotly view of the arm moving (a ``<div>``, for the HTML page only; "" without HTML)."""
        if "html" not in self.study.formats:
            return ""
        from ...viz import arm_figure_dict, html_fragment

        fig = arm_figure_dict(self.robot, q, t=t, hand_path=hand_path, title=title, frames=slider_frames(t))
        return html_fragment(fig, div_id=f"plot-{name}")  # a fixed id: the same study gives the same page

    def interactive_arms(self, name: str, qs, t, titles, hand_path=None) -> str:
        """The plotly view of several motions side by side, one slider for all (``<div>``, HTML only)."""
        if "html" not in self.study.formats:
            return ""
        from ...viz import html_fragment, side_by_side_figure_dict

        fig = side_by_side_figure_dict(self.robot, qs, titles=titles, t=t, hand_path=hand_path,
                                       frames=slider_frames(t))
        return html_fragment(fig, div_id=f"plot-{name}")

    def titled(self, what: str) -> str:
        """A figure's title: the arm's name, then what the figure shows (a figure is also read on its own,
        as a PNG out of the report's folder); on two lines when one would not fit the narrowest figure."""
        one = f"{self.robot.name}: {what}"
        return one if len(one) <= TITLE_WIDTH else f"{self.robot.name}\n{what}"

    def nframes(self, t) -> int:
        """Frames of an animation over the times ``t`` at the study's fps."""
        return int(min(len(t), max(2, round((t[-1] - t[0]) * self.study.fps) + 1)))


def slider_frames(t) -> int:
    """How many animation frames the interactive view gets: 21 to 41, on samples a round step apart
    where the time grid allows (t = 0, 0.05, 0.10, ... s on the slider, not 0.07, 0.13, ...)."""
    steps = len(t) - 1
    fits = [d for d in range(20, 41) if steps % d == 0]
    if not fits:
        return 31
    for d in sorted(fits, reverse=True):
        step = float(t[-1] - t[0]) / d
        mantissa = step / 10 ** math.floor(math.log10(step)) if step > 0 else 0.0
        if any(abs(mantissa - m) < 1e-9 for m in (1.0, 2.0, 2.5, 5.0)):
            return d + 1
    return fits[-1] + 1


def num(x, d=4, scale=1.0) -> str:
    """A number in a table: ``d`` decimals in fixed notation, never e-notation (a reader compares a column
    digit by digit). An exact zero, and rounding noise (:func:`kinedyn._text.tidy`: within 1e-12 of
    ``scale``, the size of the quantity in this table; 1 by default, for angles, rotations and positions),
    is ``0``; a value that is not zero but below the last decimal is ``0.0000`` (no sign: it rounds to
    zero). From 1e5 up, fewer decimals: 7 significant digits (``123456.8``), what a double's rounding
    leaves worth reading. The data files keep every digit."""
    x = tidy(float(x), scale) if math.isfinite(float(x)) else float(x)
    if x == 0:
        return "0"
    if not math.isfinite(x):
        return str(x)
    if abs(x) >= 1e5:
        d = max(0, min(d, 6 - int(math.floor(math.log10(abs(x))))))
    text = f"{x:.{d}f}"
    return text.lstrip("-") if float(text) == 0 else text


def _trim(text: str) -> str:
    """A fixed-notation number without its trailing zeros: ``45.00`` -> ``45``, ``-152.60`` -> ``-152.6``."""
    return text.rstrip("0").rstrip(".") if "." in text else text


def at_peak(peak, t) -> str:
    """The time of a peak in a table (s, 2 decimals), or "-" where the peak itself shows as 0 (:func:`num`):
    a joint that does not move has no instant of its largest speed."""
    return "-" if num(peak) == "0" else f"{float(t):.2f}"


def num_tex(x, d=4) -> str:
    """:func:`num` as LaTeX, or a number already written as text: e-notation such as ``6.1e-17`` (a
    residual, written so on purpose) becomes ``6.1 \\times 10^{-17}``."""
    text = x if isinstance(x, str) else num(x, d)
    mant, e, exp = text.partition("e")
    return f"{mant} \\times 10^{{{int(exp)}}}" if e else text


def vec(v, d=4) -> str:
    """A vector as ``(x, y, z)`` with :func:`num`."""
    return "(" + ", ".join(num(x, d) for x in v) + ")"


def poly_tex(c, d=4, var="t") -> str:
    """The polynomial with ascending coefficients ``c`` as LaTeX, signs written once and terms that
    round to 0 left out: ``-2.6642 + 1.7726 t^{2} - 1.1817 t^{3}``."""
    terms = []
    for k, x in enumerate(c):
        x = float(x)
        if round(x, d) == 0:
            continue
        power = "" if k == 0 else (f" {var}" if k == 1 else f" {var}^{{{k}}}")
        mag = f"{abs(x):.{d}f}"
        terms.append(("-" if x < 0 else "+", mag + power))
    if not terms:
        return "0"
    sign, first = terms[0]
    out = ("-" if sign == "-" else "") + first
    return out + "".join(f" {s} {t}" for s, t in terms[1:])


def no_torques(page) -> str:
    """Why a study has no torques, in one sentence ("" when it has them): the study has no motions. (An arm
    without mass properties does not get this far: its sections that need them show one line instead,
    :func:`kinedyn.report.sections.no_mass_note`.)"""
    if not page.data.motions:
        return ("The study has no motions, so no torques are computed. Add a `[[motion]]` table to the study "
                "to get this section.")
    return ""


def inertia_note(robot, report_study: bool = False) -> tuple:
    """Which inertia model the links use (said in every report), and what "isotropic" means (rich
    text); ``report_study``: the original report's own study, whose choice "isotropic" was."""
    models = sorted({lk.inertial.model for lk in robot.links})
    text = f"Inertia model used: {', '.join(models)}."
    if "isotropic" in models:
        whose = "the original report's choice, " if report_study else ""
        text += (f" \"isotropic\" is {whose}$m L^2/12$ about every axis of each link; a "
                 "thin rod really has none about its own axis (the \"rod\" model).")
    return tex(text)
