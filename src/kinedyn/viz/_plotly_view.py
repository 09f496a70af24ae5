"""The plotly figures kinedyn returns, shown offline in Jupyter and kept by ``jupyter nbconvert``.

:class:`PlotlyView` is a ``plotly.graph_objects.Figure`` whose notebook display is plain HTML: the
figure's ``<div>`` and script (:func:`~kinedyn.viz.interactive.html_fragment`), with the whole
plotly.js library inline in the first view a kernel shows (later views use it from the page). No
network, no renderer to choose, and nbconvert's HTML keeps it (plotly's own JSON output type is
dropped there). Its repr is one line instead of the figure's JSON. ``fig.show()`` is plotly's, through
its renderers (``notebook_connected`` loads plotly.js from the network: blank offline).
"""

from __future__ import annotations

import plotly.graph_objects as go

from ._notebook import kernel_shell


class PlotlyView(go.Figure):
    """A ``plotly.graph_objects.Figure`` that displays itself offline in Jupyter (see the module)."""

    def _repr_mimebundle_(self, include=None, exclude=None, **kwargs):
        from .interactive import html_fragment, plotlyjs_script

        html = html_fragment(self)
        shell = kernel_shell()
        if shell is None or not getattr(shell, "_kinedyn_plotlyjs", False):
            # plotly.js once per kernel (the notebook's page keeps it); every time outside a kernel
            html = plotlyjs_script() + html
            if shell is not None:
                shell._kinedyn_plotlyjs = True
        return {"text/html": html, "text/plain": repr(self)}

    def _ipython_display_(self):
        # plotly's own goes through its renderers (a JSON output type nbconvert drops, or a page that
        # loads plotly.js from the network); this shows the HTML above
        from IPython.display import display

        display(self._repr_mimebundle_(), raw=True)

    def __repr__(self) -> str:
        title = self.layout.title.text
        n, k = len(self.data), len(self.frames)
        return (f"<{type(self).__name__}: {n} trace{'s' * (n != 1)}" + (f", {k} frames" if k else "")
                + (f", {title!r}" if title else "") + ">")
