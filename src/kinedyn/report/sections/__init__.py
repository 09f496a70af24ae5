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


def build_section(key: str, inputs: Inputs) -> Section:
    """Build one section: its blocks, with its figures written under ``inputs.folder``."""
    from ...viz import style

    module = section_module(key)
    page = Page(inputs)
    with style.mpl_style():
        module.build(page)
    return Section(key, module.TITLE, page.blocks)
