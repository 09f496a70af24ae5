"""Figures in Jupyter and the example notebook: examples/four_axis_arm.ipynb runs and shows its
figures; matplotlib figures show once whether the cell ends with them, with ``;``, with ``display``
or after pyplot was imported; plotly views are HTML with plotly.js inline once, and survive
``jupyter nbconvert --to html``. One real kernel (nbclient) for the lot; the parts that need no
kernel are tested directly."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import nbclient
import nbformat
import numpy as np
import pytest

import kinedyn as kd

CELLS = [
    "import kinedyn as kd, numpy as np\nfrom kinedyn import viz\ntraj = kd.quintic([0, 0, 0], [1, -1, 0.5], 2.0)\n"
    "t = np.linspace(0, 2, 40)\nq, qd, qdd = traj.sample(t)",
    "viz.plot_joints(t, q, qd, qdd);",                                  # 1: shown at the cell's end
    "fig = viz.plot_joints(t, q)\nfig",                                 # 2: the result, once
    "from IPython.display import display\nf3 = viz.plot_joints(t, q)\ndisplay(f3)",   # 3: once
    "import matplotlib.pyplot as plt\nf4 = viz.plot_joints(t, q)\nf4",  # 4: once, with pyplot's inline backend
    "viz.plot_joints(t, q);",                                           # 5
    "viz.arm_figure_3d(kd.rrr(), q, frames=4)",                         # 6: plotly.js inline
    "viz.line_figure(t, {'q1': q[:, 0]})",                              # 7: without it
    "anim = viz.animate(kd.rrr(), q[::10], t[::10])",                   # 8: an animation's figure: nothing
    "traj",                                                             # 9: the HTML table
    "fig",                                                              # 10: an older figure, shown again
]


def outputs_by_kind(cell):
    return [(o.output_type, sorted(o.get("data", {}))) for o in cell.outputs]


EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "four_axis_arm.ipynb"


@pytest.fixture(scope="module")
def executed():
    """The example notebook, then the cells above, in one kernel: ``(example cells, CELLS' cells, notebook)``."""
    nb = nbformat.read(EXAMPLE, as_version=4)
    nbformat.validate(nb)
    assert not any(c.get("outputs") for c in nb.cells if c.cell_type == "code")   # stored without outputs
    k = len(nb.cells)
    nb.cells += [nbformat.v4.new_code_cell(c) for c in CELLS]
    nbclient.NotebookClient(nb, timeout=240, kernel_name="python3").execute()
    return nb.cells[:k], nb.cells[k:], nb


def test_the_example_notebook_runs_and_shows_its_figures(executed):
    example, _, _ = executed
    code = [c for c in example if c.cell_type == "code"]
    kinds = [o for c in code for o in outputs_by_kind(c)]
    assert not any(kind == "error" for kind, _ in kinds)
    source = "\n".join(c.source for c in code)
    assert "pitch=-np.pi / 2" in source and "kd.plan_line(" in source   # a straight approach, gripper down
    assert "assert off_line < 1e-9" in source                            # the notebook checks the line itself
    text = "\n".join(o.get("text", "") for c in code for o in c.outputs if o.output_type == "stream")
    assert "approach direction (tool x): [ 0.  0. -1.]" in text and "peak |torque|" in text
    off = re.search(r"at most ([0-9.e+-]+) mm off the vertical line", text)
    assert off and float(off.group(1)) < 1e-6
    html = [o["data"]["text/html"] for c in code for o in c.outputs if "text/html" in o.get("data", {})]
    assert any("<IKSolutions" not in h and "front-up" in h and "no (limits)" in h for h in html)  # the IK table
    assert any("Plan(" in h for h in html)
    assert sum("image/png" in o.get("data", {}) for c in code for o in c.outputs) == 2    # torques, the arm
    views = [h for h in html if "Plotly.newPlot" in h]
    assert len(views) == 1 and "plotly.js v" in views[0]    # the 3-D view, plotly.js inline (first in the kernel)


def test_matplotlib_figures_show_once_in_a_kernel(executed):
    _, c, _ = executed
    png = ["image/png", "text/plain"]
    assert outputs_by_kind(c[1]) == [("display_data", png)]
    assert outputs_by_kind(c[2]) == [("execute_result", png)]
    assert outputs_by_kind(c[3]) == [("display_data", png)]
    assert outputs_by_kind(c[4]) == [("execute_result", png)]
    assert outputs_by_kind(c[5]) == [("display_data", png)]
    assert outputs_by_kind(c[8]) == []
    assert outputs_by_kind(c[10]) == [("execute_result", png)]
    # a real picture: a PNG of the figure's size (3 panels are taller than 1)
    import base64
    import io

    from PIL import Image

    one = Image.open(io.BytesIO(base64.b64decode(c[2].outputs[0]["data"]["image/png"])))
    three = Image.open(io.BytesIO(base64.b64decode(c[1].outputs[0]["data"]["image/png"])))
    assert one.size[0] == three.size[0] > 600 and three.size[1] > 1.5 * one.size[1]
    assert np.asarray(one.convert("L")).std() > 10    # not blank


def test_plotly_views_are_offline_html_and_survive_nbconvert(executed):
    example, c, nb = executed
    first = next(o["data"]["text/html"] for cell in example for o in cell.get("outputs", ())
                 if "Plotly.newPlot" in o.get("data", {}).get("text/html", ""))
    later = [cell.outputs[0]["data"]["text/html"] for cell in (c[6], c[7])]
    assert set(c[6].outputs[0]["data"]) == {"text/html", "text/plain"}     # no plotly JSON type to drop
    assert "plotly.js v" in first and len(first) > 1_000_000               # the library, inline, once
    assert all("plotly.js v" not in h and len(h) < 100_000 for h in later)
    assert first.startswith('<script type="text/javascript">/**\n* plotly.js v')
    fragment = first.split("</script>", 1)[1]
    for html in (fragment, *later):    # the figures load nothing
        assert "Plotly.newPlot" in html and "src=" not in html and "require(" not in html
    assert c[6].outputs[0]["data"]["text/plain"].startswith("<PlotlyView: ")
    assert "<table>" in c[9].outputs[0]["data"]["text/html"]
    from nbconvert import HTMLExporter

    page, _ = HTMLExporter().from_notebook_node(nb)
    assert page.count('class="plotly-graph-div"') == 3 and page.count("Plotly.newPlot") == 3
    assert len(re.findall(r'<img[^>]*src="data:image/png', page)) == 2 + 6 and "not able to be represented" not in page
    assert page.index("plotly.js v") < page.index("Plotly.newPlot")       # defined before it is used


def test_without_a_kernel():
    from kinedyn.viz import arm_figure_3d, plot_joints
    from kinedyn.viz._notebook import kernel_shell

    assert kernel_shell() is None
    t = np.linspace(0, 1, 5)
    fig = plot_joints(t, np.zeros((5, 2)))
    data, meta = fig._repr_mimebundle_()
    assert data["image/png"][:8] == b"\x89PNG\r\n\x1a\n"
    assert meta["image/png"]["width"] == round(fig.get_figwidth() * 100)
    view = arm_figure_3d(kd.rrr(), np.zeros(3))
    html = view._repr_mimebundle_()["text/html"]
    assert "plotly.js v" in html and "Plotly.newPlot" in html   # outside a kernel: complete every time
    assert repr(view).startswith("<PlotlyView: ") and len(repr(view)) < 100
    # headless: importing the package and making figures imports neither IPython nor pyplot
    code = ("import sys, numpy as np, kinedyn.viz as v\nv.plot_joints(np.linspace(0, 1, 5), np.zeros((5, 2)))\n"
            "assert 'IPython' not in sys.modules and 'matplotlib.pyplot' not in sys.modules, sorted(sys.modules)")
    subprocess.run([sys.executable, "-c", code], check=True)
