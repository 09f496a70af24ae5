"""The report's sections, one module each, in the order of :data:`kinedyn.planning.study.SECTIONS`.

A section module ``kinedyn.report.sections.<key>`` has

- ``TITLE``: the section's heading;
- ``build(page)``: adds the section's blocks (:class:`~kinedyn.report.document.Text`, ``Table``,
  ``Equation``, and figures through ``page.figure``/``page.animation``, which write their files) to
  ``page`` (a :class:`~._page.Page`: ``page.study``, ``page.robot``, ``page.data``, ``page.animations``).

Adding a section is writing that module and adding its key to :data:`kinedyn.planning.study.SECTIONS` (the list
a study's ``[sections] include`` is checked against, in report order). A section reads its numbers from
``page.data`` (computed before anything is drawn) and writes nothing but its figures, so it can be built
in this process or in a worker process, with the same files either way.
"""

from __future__ import annotations

import importlib

from ..document import Section
from ._page import Inputs, Page

__all__ = ["Inputs", "Page", "build_section", "section_module"]


def section_module(key: str):
    """The module of the section named ``key`` (``kinedyn.report.sections.<key>``)."""
    return importlib.import_module(f"{__name__}.{key}")


#: The sections that need the links' mass properties. An arm without them gets, in each, one line saying so
#: that points to "The arm", which says once what is missing and how to add it (:func:`~.arm.mass_advice`).
NEEDS_MASS = ("dynamics", "equations", "requirements", "readout", "sizing")


def build_section(key: str, inputs: Inputs) -> Section:
    """Build one section: its blocks, with its figures written under ``inputs.folder``."""
    from ...viz import style

    module = section_module(key)
    page = Page(inputs)
    if key in NEEDS_MASS and not page.robot.has_inertia:
        page.add(no_mass_note(page))
        return Section(key, module.TITLE, page.blocks)
    with style.mpl_style():
        module.build(page)
    return Section(key, module.TITLE, page.blocks)


def no_mass_note(page: Page):
    """The one line a section of :data:`NEEDS_MASS` shows for an arm without mass properties: it points to
    "The arm", which says what is missing and how to add it, or says so itself in a report without it."""
    from ..document import Link, Text, heading_anchor
    from .arm import TITLE, mass_advice

    if "arm" not in page.study.sections:
        return Text(mass_advice(page, here=True), kind="note")
    return Text(("Not computed: this section needs the links' masses and inertias, which this arm does not have "
                 "(see ", Link(TITLE, "arm", heading_anchor(TITLE)), ")."), kind="note")
