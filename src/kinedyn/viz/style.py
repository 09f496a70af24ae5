"""One look for every kinedyn figure: a colour per joint, fonts, sizes, line styles.

Nothing here imports matplotlib or plotly at module level, so the constants can be read (for
example by the HTML report's CSS) without the plotting libraries.

Joint ``i`` (0-based) is drawn in ``joint_color(i)`` everywhere: its curves in time plots, its
dot in the 3-D arm, the link that moves with it, and the panel title in the torque figure.
The palette is Okabe and Ito's colour-blind-safe set (yellow left out, too pale on white).
"""

from __future__ import annotations

import contextlib

#: Colours of joints 1, 2, 3, ... (cycled beyond eight joints).
JOINT_COLORS = (
    "#0072B2",  # blue
    "#D55E00",  # vermillion
    "#009E73",  # bluish green
    "#CC79A7",  # reddish purple
    "#E69F00",  # orange
    "#56B4E9",  # sky blue
    "#8C564B",  # brown
    "#7F7F7F",  # grey
)
BASE_COLOR = "#555555"  # the fixed base / pedestal before the first joint
TOOL_COLOR = "#111111"  # the tool point
TRAIL_COLOR = "#7A1FA2"  # the hand's path as it is traced
REFERENCE_COLOR = "#9E9E9E"  # a target path (e.g. the circle the IK follows)
AXIS_COLORS = ("#D62728", "#2CA02C", "#1F77B4")  # frame triads: x red, y green, z blue
SINGULAR_COLOR = "#C62828"  # boundary singularities in the workspace plot
REGION_CMAP = "Blues"  # reached region in the workspace plot

#: Symbols in figure text, as plain Unicode (combining dots, subscript digits) rather than
#: mathtext: the same look in PNG and SVG, searchable text in the SVG, and no math parser run
#: for every label at every resolution.
QD = "q\u0307"  # q with a dot above: the joint velocity
QDD = "q\u0308"  # q with two dots: the joint acceleration
TAU = "\u03c4"
SQUARED = "\u00b2"
_SUBSCRIPTS = str.maketrans("0123456789", "\u2080\u2081\u2082\u2083\u2084\u2085\u2086\u2087\u2088\u2089")


def subscript(i) -> str:
    """``subscript(12) -> "\u2081\u2082"``, the digits of ``i`` as Unicode subscripts."""
    return str(i).translate(_SUBSCRIPTS)


#: Torque components: label, line style, colour (None = the joint's colour), width, z-order.
COMPONENTS = {
    "total": ("total", "-", None, 2.4, 5),
    "inertial": (f"inertial M(q) {QDD}", "--", "#222222", 1.5, 4),
    "coriolis": (f"Coriolis/centrifugal C(q, {QD}) {QD}", ":", "#222222", 1.9, 4),
    "gravity": ("gravity g(q)", "-", "#A0A0A0", 1.6, 3),
    "friction": ("friction", "-.", "#222222", 1.4, 4),
    "rotor": (f"rotor inertia J\u2098G{SQUARED} {QDD}", (0, (3, 1.5)), "#6A3D9A", 1.5, 4),
    "external": ("external J(q)\u1d40 f", (0, (6, 2, 1, 2, 1, 2)), "#8C564B", 1.5, 4),
}

FONT_FAMILY = "DejaVu Sans"
FONT_SIZE = 10.5  # pt, axis labels and body text
TICK_SIZE = 9.5
TITLE_SIZE = 11.5
LEGEND_SIZE = 9.5
LINE_WIDTH = 1.8

#: Default figure sizes, inches (at the default 100 dpi: 700 x 525 px and so on).
FIGSIZE_3D = (7.0, 6.0)
FIGSIZE_TIME = (7.5, 6.5)
FIGSIZE_WORKSPACE = (11.0, 5.0)
FIGSIZE_SIDE_BY_SIDE = (11.0, 5.6)
DPI = 100  # figure dpi (sizes in pixels = inches * DPI); save at higher dpi for print
SAVE_DPI = 150

#: Plotly: the same fonts and colours.
PLOTLY_FONT = dict(family="DejaVu Sans, Arial, sans-serif", size=13)
PLOTLY_TEMPLATE = "plotly_white"


def joint_color(i: int) -> str:
    """Hex colour of joint ``i`` (0-based), the same in every figure."""
    return JOINT_COLORS[int(i) % len(JOINT_COLORS)]


def link_color(k: int) -> str:
    """Colour of the link that moves with joint ``k`` (1-based); ``k = 0`` is the fixed base."""
    return BASE_COLOR if k <= 0 else joint_color(k - 1)


def rc_params() -> dict:
    """matplotlib rcParams for kinedyn figures (fonts, grid, line widths)."""
    return {
        "font.family": "sans-serif",
        "font.sans-serif": [FONT_FAMILY, "Arial", "Helvetica"],
        "font.size": FONT_SIZE,
        "axes.titlesize": TITLE_SIZE,
        "axes.labelsize": FONT_SIZE,
        "axes.grid": True,
        "axes.spines.top": False,
        "axes.spines.right": False,
        "grid.alpha": 0.35,
        "grid.linewidth": 0.6,
        "legend.fontsize": LEGEND_SIZE,
        "legend.framealpha": 0.9,
        "lines.linewidth": LINE_WIDTH,
        "xtick.labelsize": TICK_SIZE,
        "ytick.labelsize": TICK_SIZE,
        "mathtext.fontset": "dejavusans",
        "svg.fonttype": "none",  # text stays text in SVG (searchable, editable)
        "figure.dpi": DPI,
        "savefig.dpi": SAVE_DPI,
    }


@contextlib.contextmanager
def mpl_style():
    """Context manager: matplotlib's rcParams set to :func:`rc_params` for the block."""
    import matplotlib

    with matplotlib.rc_context(rc_params()):
        yield


def style_axes(ax) -> None:
    """Fix tick label sizes on ``ax`` (ticks are created lazily, after any rc context ends)."""
    ax.tick_params(labelsize=TICK_SIZE)
