"""Figures in Jupyter: a matplotlib figure that shows itself, once, and the end-of-cell display.

kinedyn makes its figures with matplotlib's object API (no pyplot state, so scripts and servers run
headless). In a Jupyter kernel that alone would show nothing for ``viz.plot_joints(...);``, so:

* every figure kinedyn makes is a :class:`NotebookFigure`, whose ``_repr_mimebundle_`` is a PNG:
  a figure that ends a cell (or is given to ``display``) is shown, with or without pyplot;
* inside a kernel, a figure a kinedyn function returns to your code is also shown at the end of the
  cell that made it, unless it was shown already in that cell (so never twice). Figures kinedyn makes
  for itself (the report, the command line) are not, nor are animations' figures.

Outside a kernel (scripts, tests, a terminal IPython) nothing here runs but the class itself.
"""

from __future__ import annotations

import io
import sys

from matplotlib.figure import Figure

from . import style


class NotebookFigure(Figure):
    """A matplotlib :class:`~matplotlib.figure.Figure` that displays itself in Jupyter as a PNG
    (rendered at ``style.SAVE_DPI``, shown at ``style.DPI`` px per inch). Everything else is
    matplotlib's Figure."""

    def _repr_mimebundle_(self, include=None, exclude=None):
        self._kinedyn_shown = True   # the end-of-cell display skips it
        buf = io.BytesIO()
        self.savefig(buf, format="png", dpi=style.SAVE_DPI)
        width = int(round(self.get_figwidth() * style.DPI))
        return {"image/png": buf.getvalue(), "text/plain": repr(self)}, {"image/png": {"width": width}}


def kernel_shell():
    """The IPython shell of a running Jupyter kernel, or None (a script, a terminal IPython, no IPython
    at all: then IPython is not imported)."""
    ipython = sys.modules.get("IPython")
    if ipython is None:
        return None
    shell = ipython.get_ipython()
    return shell if getattr(shell, "kernel", None) is not None else None


def _made_for_kinedyn() -> bool:
    """A kinedyn module outside ``kinedyn.viz`` (the report, the command line) is on the call stack."""
    f = sys._getframe(2)
    while f is not None:
        name = f.f_globals.get("__name__", "")
        if name.startswith("kinedyn.") and not name.startswith("kinedyn.viz"):
            return True
        f = f.f_back
    return False


def show_at_cell_end(fig) -> None:
    """In a Jupyter kernel, display ``fig`` when the running cell ends unless the cell displayed it
    (its last expression, or ``display(fig)``). Nothing outside a kernel, or for kinedyn's own figures."""
    shell = kernel_shell()
    if shell is None or _made_for_kinedyn():
        return
    fig._kinedyn_shown = False
    _pending(shell).append(fig)


def _pending(shell) -> list:
    """The figures waiting for the end of the running cell: the list of this kernel's post_execute
    callback (registered once per kernel)."""
    for cb in shell.events.callbacks.get("post_execute", ()):
        if getattr(cb, "kinedyn_pending", None) is not None:
            return cb.kinedyn_pending
    pending = []

    def show_figures():
        from IPython.display import display

        figs = list(pending)
        pending.clear()
        for fig in figs:
            if not getattr(fig, "_kinedyn_shown", False):
                display(fig)

    show_figures.kinedyn_pending = pending
    shell.events.register("post_execute", show_figures)
    return pending
