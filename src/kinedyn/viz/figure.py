"""Figure plumbing shared by the static figures: a new figure (object API, Agg, no pyplot state; shown
in Jupyter, see :mod:`._notebook`), 3-D axes set up alike, and saving (PNG on an exact 256-colour
palette, SVG, PDF) atomically.

matplotlib is imported inside the functions: ``import kinedyn.viz`` stays light.
"""

from __future__ import annotations

import os

import numpy as np

from ..errors import InputError
from . import style


# -- figure plumbing -------------------------------------------------------------------------------
def new_figure(figsize, fig=None, agg=True, layout="constrained"):
    """A constrained-layout :class:`Figure` (with an Agg canvas), or ``fig`` prepared for drawing.

    The new figure is a :class:`~kinedyn.viz._notebook.NotebookFigure`: in Jupyter it shows itself
    (as a cell's last expression, and, when a kinedyn function returns it to your code, at the end of
    the cell, once); elsewhere it is a plain matplotlib Figure.

    ``agg=False`` keeps matplotlib's base canvas, whose ``draw_idle`` does nothing (an animation
    is then drawn once per frame, by the writer, not twice). ``layout=None`` makes a new figure
    without a layout engine (its Axes are placed by the caller).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from ._notebook import NotebookFigure, show_at_cell_end

    if fig is None:
        fig = NotebookFigure(figsize=figsize, dpi=style.DPI, layout=layout)
        if agg:
            FigureCanvasAgg(fig)
            show_at_cell_end(fig)   # in Jupyter: shown when the cell ends (not an animation's figure)
    else:
        _check_figure(fig)
        if fig.get_layout_engine() is None:
            fig.set_layout_engine("constrained")
    return fig


def place_single_3d(ax):
    """Put a figure's only Axes, a 3-D one, where constrained layout would: the whole figure less
    matplotlib's 3 pt pads and the title's height.

    A 3-D Axes draws its ticks and labels inside its own box, so only the title needs room; this
    places it in about a millisecond, where constrained layout measures every tick label of the
    three axes (some 50 ms a figure). The figure gets no layout engine: positions stay fixed.
    """
    import matplotlib

    fig = ax.figure
    w, h = fig.get_size_inches()
    pad = 3.0 / 72.0  # constrained layout's default w_pad and h_pad, inches
    top = 1.0 - pad / h
    if ax.get_title():
        renderer = fig.canvas.get_renderer()
        title_px = ax.title.get_window_extent(renderer).height
        top = 1.0 - (title_px + matplotlib.rcParams["axes.titlepad"] * fig.dpi / 72.0) / (h * fig.dpi)
    ax.set_position([pad / w, pad / h, 1.0 - 2.0 * pad / w, top - pad / h])


def _check_figure(fig, name="fig"):
    from matplotlib.figure import FigureBase

    if not isinstance(fig, FigureBase):
        raise InputError(f"{name} must be a matplotlib Figure, got {type(fig).__name__}")


def _check_3d(ax, name="ax"):
    from mpl_toolkits.mplot3d import Axes3D

    if not isinstance(ax, Axes3D):
        raise InputError(f"{name} must be a 3-D Axes (add_subplot(projection='3d')), got "
                         f"{type(ax).__name__}")


def new_axes_3d(fig, *args):
    """A 3-D Axes on ``fig`` with kinedyn's default view."""
    ax = fig.add_subplot(*args, projection="3d")
    ax.view_init(elev=22, azim=-55)
    return ax


def world_up(robot) -> np.ndarray:
    """The world's up (3,), a unit vector: against gravity, or the world's z without gravity (as the IK labels
    and ``robot.T_world_upright`` take it)."""
    g = np.asarray(robot.gravity, dtype=float)
    norm = float(np.linalg.norm(g))
    return -g / norm if norm > 0 else np.array([0.0, 0.0, 1.0])


def orient_up(ax, up) -> None:
    """Turn a 3-D Axes so that the world axis nearest ``up`` (3,) is drawn upwards, pointing up: z with gravity
    along -z (the default view); with gravity along +z, z and y both reversed (a half turn about x, so the
    picture is the arm turned over, not its mirror image); x or y upwards where gravity lies along them
    (reversed with y, or x for y, where it points the negative way).
    Call it after the limits are set."""
    up = np.asarray(up, dtype=float)
    k = int(np.argmax(np.abs(up)))
    if k != 2:
        ax.view_init(elev=ax.elev, azim=ax.azim, vertical_axis="xyz"[k])
    if up[k] < 0:
        for axis in ("xyz"[k], "x" if k == 1 else "y"):
            lo, hi = getattr(ax, f"get_{axis}lim")()
            getattr(ax, f"set_{axis}lim")(max(lo, hi), min(lo, hi))


def style_axes_3d(ax, limits, zoom=0.96, up=None):
    """Equal data ranges and a cubic box (so 1 m looks the same along x, y and z), unit labels; with ``up``
    (3,), the world's up (:func:`world_up`), drawn upwards (:func:`orient_up`)."""
    (x0, x1), (y0, y1), (z0, z1) = limits
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_zlim(z0, z1)
    if up is not None:
        orient_up(ax, up)
    ax.set_box_aspect((1, 1, 1), zoom=zoom)
    ax.set_xlabel("x (m)", labelpad=6)
    ax.set_ylabel("y (m)", labelpad=6)
    ax.set_zlabel("z (m)", labelpad=6)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.pane.set_alpha(0.35)
        axis._axinfo["grid"]["linewidth"] = 0.5
    ax.tick_params(labelsize=style.TICK_SIZE - 1, pad=1)


def save_figure(fig, path, dpi=None, palette=True, **kwargs):
    """Write ``fig`` to ``path`` (format from the extension: .png, .svg, .pdf), atomically.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : str or path-like, or a sequence of them
        Several paths (e.g. ``["arm.png", "arm.svg"]``) share one layout pass, which saves
        about 50 ms a file on the 3-D and multi-panel figures.
    dpi : float, optional
        Default :data:`style.SAVE_DPI` (150); vector formats ignore it for everything but
        rasterized parts.
    palette : bool
        Store a PNG with an exact 256-colour palette (its flat colours keep their exact values,
        antialiased edges take the nearest entry; see :mod:`kinedyn.viz._palette`): a third of the
        bytes of full colour, with no difference the eye sees on a figure. False: full colour.

    Each image is rendered to a temporary file beside its path and renamed, so a crash never
    leaves a half-written image. Returns the path (or the list of paths).
    """
    import matplotlib

    from ..io._atomic import atomic_path

    many = not isinstance(path, (str, bytes, os.PathLike))
    paths = [os.fspath(p) for p in (path if many else [path])]
    exts = []
    for p in paths:
        ext = os.path.splitext(p)[1].lower().lstrip(".")
        if not ext:
            raise InputError(f"path must end in an image extension such as .png or .svg, got {p!r}")
        exts.append(ext)
    engine = fig.get_layout_engine()
    try:
        for i, (p, ext) in enumerate(zip(paths, exts, strict=True)):
            if i == 1 and engine is not None:  # the first file ran the layout: keep its positions
                fig.set_layout_engine(None)
            with atomic_path(p) as tmp:
                extra = dict(kwargs)
                res = style.SAVE_DPI if dpi is None else dpi
                if ext == "png" and palette and "pil_kwargs" not in extra:
                    _save_palette_png(fig, tmp, res, extra)
                else:
                    if ext == "png":  # fast zlib: a quarter less time for 8 % more bytes
                        extra.setdefault("pil_kwargs", {"compress_level": 1})
                    rc = {}
                    if ext == "svg":  # the same figure gives the same file: no date, fixed clip-path ids
                        extra.setdefault("metadata", {"Date": None})
                        rc["svg.hashsalt"] = "kinedyn"
                    with matplotlib.rc_context(rc):
                        fig.savefig(tmp, format=ext, dpi=res, **extra)
    finally:
        if engine is not None:
            fig.set_layout_engine(engine)
    return paths if many else paths[0]


def _save_palette_png(fig, path, dpi, kwargs):
    """``fig`` as a palette PNG at ``path`` (full colour if it has see-through pixels)."""
    import io

    import matplotlib

    from ._palette import palette_png

    data = None
    if "bbox_inches" not in kwargs:  # the canvas's pixels as they are: no PNG written and read back
        buf = io.BytesIO()
        fig.savefig(buf, format="rgba", dpi=dpi, **kwargs)
        w, h = int(fig.get_figwidth() * dpi), int(fig.get_figheight() * dpi)  # as the Agg renderer sizes it
        raw = np.frombuffer(buf.getbuffer(), dtype=np.uint8)
        if raw.size == w * h * 4:
            data = palette_png(raw.reshape(h, w, 4), dpi, {"Software": f"Matplotlib version{matplotlib.__version__}, "
                                                                      "https://matplotlib.org/"})
    if data is None:
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=dpi, pil_kwargs={"compress_level": 1}, **kwargs)
        data = buf.getvalue()
    with open(path, "wb") as f:
        f.write(data)


