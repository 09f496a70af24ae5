"""Static matplotlib figures: the arm in 3-D, joint motion and torques against time, the workspace.

Every function draws with the object API (:class:`matplotlib.figure.Figure`, no pyplot state), so
it works headless (Agg) and in Jupyter, takes an optional ``ax`` or ``fig`` to draw into and
returns the :class:`~matplotlib.figure.Figure`. Nothing calls pyplot's ``show``.
matplotlib is imported inside the functions: ``import kinedyn.viz`` stays light.
"""

from __future__ import annotations

import math
import os

import numpy as np

from ..errors import InputError
from . import style
from ._geometry import arm_geometry, cube_limits, path_array, series_array, time_array

LINK_WIDTH = 5.0  # pt
JOINT_SIZE = 8.5  # marker size, pt
TRIAD_FRACTION = 0.09  # frame triad length as a fraction of the arm's reach

#: Display units: label, factor from SI.
_UNITS = {"rad": ("rad", 1.0), "deg": ("deg", 180.0 / math.pi), "m": ("m", 1.0),
          "mm": ("mm", 1000.0)}
_TORQUE_UNITS = {"N m": ("N m", 1.0), "N": ("N", 1.0), "mN m": ("mN m", 1000.0),
                 "kN m": ("kN m", 1e-3)}


# -- figure plumbing -------------------------------------------------------------------------------
def new_figure(figsize, fig=None, agg=True, layout="constrained"):
    """A constrained-layout :class:`Figure` (with an Agg canvas), or ``fig`` prepared for drawing.

    ``agg=False`` keeps matplotlib's base canvas, whose ``draw_idle`` does nothing (an animation
    is then drawn once per frame, by the writer, not twice). ``layout=None`` makes a new figure
    without a layout engine (its Axes are placed by the caller).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    if fig is None:
        fig = Figure(figsize=figsize, dpi=style.DPI, layout=layout)
        if agg:
            FigureCanvasAgg(fig)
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


def style_axes_3d(ax, limits, zoom=0.96):
    """Equal data ranges and a cubic box (so 1 m looks the same along x, y and z), unit labels."""
    (x0, x1), (y0, y1), (z0, z1) = limits
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_zlim(z0, z1)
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


# -- the arm ---------------------------------------------------------------------------------------
class ArmArtists:
    """The artists of one drawn arm (links, joints, tool) that :meth:`show` moves to a configuration."""

    def __init__(self, ax, geom, k=0, alpha=1.0, ghost=False, labels=True):
        self.geom = geom
        width = LINK_WIDTH * (0.6 if ghost else 1.0)
        size = JOINT_SIZE * (0.6 if ghost else 1.0)
        P = geom.points[k]
        self.links = []
        for link, s, e in geom.groups:
            (line,) = ax.plot(*P[s:e + 1].T, color=style.link_color(link), lw=width, alpha=alpha,
                              solid_capstyle="round", solid_joinstyle="round", zorder=2)
            self.links.append(line)
        self.joints = []
        for i in range(geom.joints.shape[1]):
            (dot,) = ax.plot(*geom.joints[k, i, :, None], ls="none", marker="o", ms=size,
                             color=style.joint_color(i), mec="white", mew=1.2 if not ghost else 0.6,
                             alpha=alpha, zorder=3, label=f"joint {i + 1}" if labels else None)
            self.joints.append(dot)
        (self.tool,) = ax.plot(*geom.tool[k, :, None], ls="none", marker="D", ms=size * 0.8,
                               color=style.TOOL_COLOR, mec="white", mew=0.8, alpha=alpha, zorder=4,
                               label="tool" if labels else None)

    def show(self, k):
        """Move the artists to configuration ``k``; returns them."""
        g = self.geom
        for line, (_, s, e) in zip(self.links, g.groups, strict=True):
            line.set_data_3d(*g.points[k, s:e + 1].T)
        for i, dot in enumerate(self.joints):
            dot.set_data_3d(*g.joints[k, i, :, None])
        self.tool.set_data_3d(*g.tool[k, :, None])
        return [*self.links, *self.joints, self.tool]


def draw_base(ax, geom, labels=True):
    (m,) = ax.plot(*geom.base[:, None], ls="none", marker="s", ms=JOINT_SIZE * 1.1,
                   color=style.BASE_COLOR, mec="white", mew=1.0, zorder=1,
                   label="base" if labels else None)
    return m


def draw_triads(ax, frames, length):
    """Short x (red), y (green), z (blue) axes of each pose in ``frames`` (m, 4, 4)."""
    o = frames[:, :3, 3]
    for j, colour in enumerate(style.AXIS_COLORS):
        tips = o + length * frames[:, :3, j]
        seg = np.stack([o, tips, np.full_like(o, np.nan)], axis=1).reshape(-1, 3)
        ax.plot(*seg.T, color=colour, lw=1.3, alpha=0.9, zorder=5)


def plot_arm(robot, q, ax=None, frames=True, path=None, title=None, legend=True):
    """The arm in 3-D: links between joint origins, joints as dots, optional frame triads.

    Parameters
    ----------
    robot : Robot
    q : array_like, shape (n,) or (k, n)
        Joint positions (rad / m). With k configurations the last is drawn solid and the others
        as fading ghosts (oldest palest), e.g. to show a motion in one picture.
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        A 3-D Axes to draw into; a new figure is made when None.
    frames : bool
        Draw each frame's x, y, z axes (red, green, blue) for the last configuration: base,
        every joint frame and the tool.
    path : array_like, shape (m, 3), optional
        A hand path (m) to trace, e.g. the tool positions along a trajectory.
    title : str, optional
    legend : bool

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Link k (the body that moves with joint k) is drawn in ``style.link_color(k)``, joint k's dot
    in the same colour; what sits before joint 1 is the fixed base, in grey. The axes have equal
    data ranges and a cubic box, so lengths are true in every direction. Axis labels in m.
    """
    geom = arm_geometry(robot, q)
    path = path_array(path, "path")
    with style.mpl_style():
        own = ax is None
        if own:
            fig = new_figure(style.FIGSIZE_3D, layout=None)
            ax = new_axes_3d(fig)
        else:
            _check_3d(ax)
            fig = ax.figure
        K = geom.count
        draw_base(ax, geom, labels=legend)
        for k in range(K - 1):
            ArmArtists(ax, geom, k, alpha=0.18 + 0.35 * k / max(K - 1, 1), ghost=True, labels=False)
        ArmArtists(ax, geom, K - 1, labels=legend)
        scale = max(robot.reach, 1e-9)
        if frames:
            draw_triads(ax, geom.frames[-1], TRIAD_FRACTION * scale)
        if path is not None:
            ax.plot(*path.T, color=style.TRAIL_COLOR, lw=1.6, alpha=0.9, zorder=1,
                    label="hand path" if legend else None)
        style_axes_3d(ax, cube_limits(geom.points, path, geom.frames[-1, :, :3, 3]))
        if title:
            ax.set_title(title)
        if legend:
            ax.legend(loc="upper left", bbox_to_anchor=(0.0, 1.0), fontsize=style.LEGEND_SIZE - 0.5,
                      borderaxespad=0.2, handlelength=1.0)
        if own:
            place_single_3d(ax)
    return fig


def plot_arms_side_by_side(robot, qs, titles=None, path=None, title=None):
    """Several drawings of the same arm side by side on equal axes, e.g. one IK branch a panel.

    Parameters
    ----------
    robot : Robot
    qs : sequence of array_like, each shape (n,) or (k, n)
        One panel each, drawn as :func:`plot_arm` draws ``q`` (the last configuration solid).
    titles : sequence of str, optional
        One title per panel.
    path : array_like, shape (m, 3), optional
        A path (m) drawn in every panel, e.g. the target circle.
    title : str, optional
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    qs = list(qs)
    if not qs:
        raise InputError("qs must hold at least one set of joint positions, got none")
    if titles is not None and len(titles) != len(qs):
        raise InputError(f"titles must have one entry per panel ({len(qs)}), got {len(titles)}")
    path = path_array(path, "path")
    geoms = [arm_geometry(robot, q, f"qs[{j}]") for j, q in enumerate(qs)]
    limits = cube_limits(*(g.points for g in geoms), path)
    with style.mpl_style():
        w, h = style.FIGSIZE_SIDE_BY_SIDE
        fig = new_figure((w * len(qs) / 2, h), layout=None)
        top = 1.0 - (0.7 if title else 0.4) / h  # inches of room for the panel titles (and the figure's)
        for j, q in enumerate(qs):
            ax = new_axes_3d(fig, 1, len(qs), j + 1)
            plot_arm(robot, q, ax=ax, frames=False, path=path, legend=j == 0,
                     title=None if titles is None else str(titles[j]))
            style_axes_3d(ax, limits, zoom=0.9)
            ax.set_position([j / len(qs), 0.0, 1.0 / len(qs), top])
        if title:
            fig.suptitle(title, fontsize=style.TITLE_SIZE)
    return fig


def plot_branches(robot, qs, names, target, title=None):
    """The IK solutions of one target side by side in one side view, each named: what the branch
    labels mean.

    The view is the plane through the waist axis (joint 1's) and the target: across, the distance
    from the waist axis towards the target (behind it negative); up, the height along the waist axis.
    The dashed line runs from the shoulder (where the waist and shoulder axes meet) to the target:
    "up" and "down" say on which side of it the elbow lies.

    Parameters
    ----------
    robot : Robot
        A waist-shoulder-elbow arm (``robot.ik_geometry.position`` is not None).
    qs : array_like, shape (k, n)
        The solutions to draw (rad), one arm shape each.
    names : sequence of k str
        The name written at each shape's elbow, e.g. "front-down (elbow down)".
    target : array_like, shape (3,)
        The target the solutions reach (m).
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ..kinematics._input import point_array

    fam = robot.ik_geometry.position
    if fam is None:
        raise InputError(f"robot: the branch figure needs a waist-shoulder-elbow arm; "
                         f"{robot.ik_geometry.why_not_position}")
    geom = arm_geometry(robot, qs, "qs")
    names = [str(x) for x in names]
    if len(names) != geom.count:
        raise InputError(f"names must have one name per solution ({geom.count}), got {len(names)}")
    p = np.asarray(point_array(target, "target"), dtype=float).reshape(3)
    w1, S = np.asarray(fam.w1, dtype=float), np.asarray(fam.S, dtype=float)
    across = (p - S) - ((p - S) @ w1) * w1
    u = across / np.linalg.norm(across) if np.linalg.norm(across) > 1e-12 * max(robot.reach, 1.0) else \
        np.cross(w1, [1.0, 0.0, 0.0] if abs(w1[0]) < 0.9 else [0.0, 1.0, 0.0])
    u = u / np.linalg.norm(u)

    def side(P):  # (..., 3) -> (..., 2): across, up
        return np.stack([(P - S) @ u, P @ w1], axis=-1)

    with style.mpl_style():
        fig = new_figure((5.4, 4.6))
        ax = fig.subplots()
        pts = side(geom.points)
        allp = np.concatenate([pts.reshape(-1, 2), side(np.stack([S, p]))])
        ax.axvline(0.0, color="#888888", lw=0.9, ls=":", zorder=0, label="waist axis")
        ax.plot(*side(np.stack([S, p])).T, color="#777777", lw=1.2, ls="--", zorder=1,
                label="shoulder to target")
        for k in range(geom.count):
            for link, a, b in geom.groups:
                ax.plot(*pts[k, a:b + 1].T, color=style.link_color(link), lw=LINK_WIDTH * 0.8,
                        solid_capstyle="round", zorder=2)
            J = side(geom.joints[k])
            for i in range(J.shape[0]):
                ax.plot(*J[i], ls="none", marker="o", ms=JOINT_SIZE * 0.8, color=style.joint_color(i),
                        mec="white", mew=1.0, zorder=3)
            elbow = J[min(2, J.shape[0] - 1)]
            line = side(np.stack([S, p]))
            d = line[1] - line[0]
            above = d[0] * (elbow[1] - line[0, 1]) - d[1] * (elbow[0] - line[0, 0]) >= 0
            # the name beside the elbow, on the side away from the line (and so from link 3)
            ax.annotate(names[k], elbow, xytext=(6, 5 if above else -5), textcoords="offset points",
                        fontsize=9.5, va="bottom" if above else "top",
                        color="#222222", zorder=6,
                        bbox={"facecolor": "white", "alpha": 0.85, "edgecolor": "none", "pad": 1.5})
        ax.scatter(*side(p), marker="o", s=260, facecolors="none", edgecolors=style.SINGULAR_COLOR,
                   linewidths=2.0, zorder=5, label="target")
        lo, hi = allp.min(axis=0), allp.max(axis=0)
        pad = 0.08 * float(np.max(hi - lo))
        span = float(np.max(hi - lo))
        ylim = (lo[1] - pad - 0.12 * span, hi[1] + pad + 0.12 * span)  # two lines of name above / below
        # room for the names right of the elbows: a character of 9.5 pt is about 0.08 in wide, and the
        # axes about 3.3 in tall show the height range
        chars = max(len(line) for x in names for line in x.splitlines())
        width = chars * 0.08 * (ylim[1] - ylim[0]) / 3.3
        elbows = side(geom.joints[:, min(2, geom.joints.shape[1] - 1)])[:, 0]
        ax.set_xlim(min(lo[0], 0.0) - pad, max(hi[0] + pad, float(elbows.max()) + width))
        ax.set_ylim(*ylim)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("distance from the waist axis towards the target (m)")
        ax.set_ylabel("height along the waist axis (m)")
        fig.legend(loc="outside lower center", ncols=3, fontsize=style.LEGEND_SIZE - 0.5, frameon=False)
        if title:
            ax.set_title(title)
        style.style_axes(ax)
    return fig


# -- against time ------------------------------------------------------------------------------------
def _unit_list(unit, n, table, name):
    units = [unit] * n if isinstance(unit, str) else list(unit)
    if len(units) != n:
        raise InputError(f"{name} must be one unit or one per joint ({n}), got {len(units)}")
    for u in units:
        if u not in table:
            raise InputError(f"{name} must be one of {', '.join(repr(k) for k in table)}, got {u!r}")
    return [table[u] for u in units]


def _labels(labels, n, default):
    if labels is None:
        return [f"{default} {i + 1}" for i in range(n)]
    labels = [str(s) for s in labels]
    if len(labels) != n:
        raise InputError(f"labels must have one name per joint ({n}), got {len(labels)}")
    return labels


def plot_joints(t, q, qd=None, qdd=None, fig=None, labels=None, unit="rad", title=None):
    """Joint positions, velocities and accelerations against time, one stacked panel each.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times, s, strictly increasing.
    q : array_like, shape (N, n) or (N,)
        Joint positions (rad or m).
    qd, qdd : array_like, shape (N, n), optional
        Joint velocities (rad/s or m/s) and accelerations (rad/s^2 or m/s^2); a panel each when
        given. (The velocity panel shows qd itself; the original report plotted q2 there.)
    fig : matplotlib.figure.Figure, optional
        An empty figure to draw into; a new one when None.
    labels : sequence of n str, optional
        Legend names; default "joint 1", "joint 2", ...
    unit : str or sequence of n str
        Display unit of q, "rad", "deg", "m" or "mm" (values are converted from SI), one for all
        joints or one per joint. Derivatives use the same unit per s and per s^2.
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
        Panels share the time axis; joint i is drawn in ``style.joint_color(i)`` in every panel.
    """
    t = time_array(t)
    N = t.shape[0]
    q = series_array(q, "q", N)
    n = q.shape[1]
    rows = [("q", q, "q", "")]
    if qd is not None:
        rows.append(("qd", series_array(qd, "qd", N, n), style.QD, "/s"))
    if qdd is not None:
        rows.append(("qdd", series_array(qdd, "qdd", N, n), style.QDD, "/s" + style.SQUARED))
    units = _unit_list(unit, n, _UNITS, "unit")
    names = _labels(labels, n, "joint")
    same = len({u for u, _ in units}) == 1
    with style.mpl_style():
        h = 0.9 + 2.1 * len(rows)
        fig = new_figure((style.FIGSIZE_TIME[0], h), fig)
        axes = fig.subplots(len(rows), 1, sharex=True, squeeze=False)[:, 0]
        for ax, (_, data, sym, per) in zip(axes, rows, strict=True):
            for i in range(n):
                u, f = units[i]
                lab = names[i] if same else f"{names[i]} ({u})"
                ax.plot(t, data[:, i] * f, color=style.joint_color(i), label=lab)
            distinct = list(dict.fromkeys(u for u, _ in units))
            ax.set_ylabel(f"{sym} ({'; '.join(u + per for u in distinct)})")
            ax.axhline(0.0, color="#000000", lw=0.6, alpha=0.4, zorder=0)
            style.style_axes(ax)
        axes[-1].set_xlabel("t (s)")
        if N > 1:
            axes[-1].set_xlim(t[0], t[-1])
        handles, labs = axes[0].get_legend_handles_labels()
        _top_legend(fig, handles, title, ncols=min(n, 6))
    return fig


def plot_power(t, power, fig=None, labels=None, title=None):
    """Mechanical power each joint's motor delivers, tau * q', against time (one panel).

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times, s.
    power : array_like, shape (N, n)
        W; positive when the motor drives the joint, negative when the joint drives the motor
        (braking).
    fig, labels, title : as in :func:`plot_joints`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    t = time_array(t)
    N = t.shape[0]
    power = series_array(power, "power", N)
    n = power.shape[1]
    names = _labels(labels, n, "joint")
    with style.mpl_style():
        fig = new_figure((style.FIGSIZE_TIME[0], 3.2), fig)
        ax = fig.subplots()
        for i in range(n):
            ax.plot(t, power[:, i], color=style.joint_color(i), label=names[i])
        ax.axhline(0.0, color="#000000", lw=0.6, alpha=0.4, zorder=0)
        ax.set_ylabel(f"power {style.TAU} {style.QD} (W)")
        ax.set_xlabel("t (s)")
        if N > 1:
            ax.set_xlim(t[0], t[-1])
        style.style_axes(ax)
        handles, _ = ax.get_legend_handles_labels()
        _top_legend(fig, handles, title, ncols=min(n, 6))
    return fig


def _top_legend(fig, handles, title, ncols, **kw):
    """The legend above the panels, with the figure's title as its heading (a separate suptitle
    and an outside legend overlap under constrained layout)."""
    fig.legend(handles=handles, loc="outside upper center", ncols=ncols, frameon=False,
               title=title or None, title_fontproperties={"size": style.TITLE_SIZE}, **kw)


def _component(components, key):
    if isinstance(components, dict) or hasattr(components, "keys"):
        return components[key] if key in components else None
    return getattr(components, key, None)


def plot_torques(t, components, fig=None, labels=None, unit="N m", title=None):
    """Joint torques against time, one panel per joint, each split into its parts.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times, s.
    components : mapping
        ``"total"``, ``"inertial"`` (M(q) qdd), ``"coriolis"`` (C(q, qd) qd) and ``"gravity"``
        (g(q)), each of shape (N, n), N m (N for a prismatic joint), and optionally
        ``"friction"`` and ``"external"`` (J(q)^T f_tip); the dict
        :func:`kinedyn.dynamics.torque_components` returns. Friction and the external part are
        drawn only when they are not zero throughout. The parts are drawn as given (the total is
        not recomputed from them).
    fig : matplotlib.figure.Figure, optional
    labels : sequence of n str, optional
        Panel titles; default "joint 1", ...
    unit : str or sequence of n str
        "N m" (default), "N" (prismatic joints), "mN m" or "kN m" (converted from SI).
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
        One panel per joint (one column up to four joints, two columns above), shared time axis;
        the total in the joint's colour, the parts in the line styles of ``style.COMPONENTS``.
    """
    t = time_array(t)
    N = t.shape[0]
    required = ("total", "inertial", "coriolis", "gravity")
    if hasattr(components, "keys"):
        unknown = [k for k in components.keys() if k not in style.COMPONENTS]
        if unknown:
            raise InputError(f"components has unknown key {unknown[0]!r}; expected "
                             f"{', '.join(repr(k) for k in style.COMPONENTS)}")
    parts = {}
    n = None
    for key in style.COMPONENTS:
        value = _component(components, key)
        if value is None:
            if key in required:
                raise InputError(f"components must have the keys 'total', 'inertial', 'coriolis' "
                                 f"and 'gravity' (optionally 'friction' and 'external'), missing {key!r}")
            continue
        arr = series_array(value, f"components[{key!r}]", N, n)
        n = arr.shape[1]
        parts[key] = arr
    for key in ("friction", "external"):
        if key in parts and not np.any(parts[key]):
            del parts[key]
    units = _unit_list(unit, n, _TORQUE_UNITS, "unit")
    names = _labels(labels, n, "joint")
    ncols = 1 if n <= 4 else 2
    nrows = math.ceil(n / ncols)
    order = [k for k in ("gravity", "inertial", "coriolis", "friction", "external", "total") if k in parts]
    with style.mpl_style():
        fig = new_figure((style.FIGSIZE_TIME[0] * (1 if ncols == 1 else 1.6), 1.0 + 2.0 * nrows), fig)
        axes = fig.subplots(nrows, ncols, sharex=True, squeeze=False)
        for i in range(n):
            ax = axes.flat[i]
            u, f = units[i]
            for key in order:
                lab, ls, colour, lw, z = style.COMPONENTS[key]
                ax.plot(t, parts[key][:, i] * f, ls=ls, lw=lw, zorder=z,
                        color=style.joint_color(i) if colour is None else colour, label=lab)
            ax.set_title(names[i], color=style.joint_color(i), loc="left", fontweight="bold",
                         fontsize=style.FONT_SIZE)
            ax.set_ylabel(f"{style.TAU}{style.subscript(i + 1)} ({u})")
            ax.axhline(0.0, color="#000000", lw=0.6, alpha=0.4, zorder=0)
            style.style_axes(ax)
        for j in range(n, nrows * ncols):
            axes.flat[j].set_visible(False)
        for c in range(ncols):
            last = max(r for r in range(nrows) if r * ncols + c < n)
            axes[last, c].set_xlabel("t (s)")
            axes[last, c].tick_params(labelbottom=True)
        if N > 1:
            axes[0, 0].set_xlim(t[0], t[-1])
        # Legend from the first panel, with the total shown in a neutral colour.
        from matplotlib.lines import Line2D

        handles = []
        for key in ("total", "inertial", "coriolis", "gravity", "friction", "external"):
            if key in parts:
                lab, ls, colour, lw, _ = style.COMPONENTS[key]
                if key == "total":  # drawn in each joint's colour, so the legend says so
                    lab = "total (joint colour)"
                handles.append(Line2D([], [], ls=ls, lw=lw, color=colour or "#444444", label=lab))
        # one row while it fits the figure's width, else two
        cols = len(handles) if len(handles) <= 4 or ncols > 1 else math.ceil(len(handles) / 2)
        _top_legend(fig, handles, title, ncols=cols, columnspacing=1.2, handlelength=2.2)
    return fig


# -- workspace -------------------------------------------------------------------------------------
def _sample_joints(robot, samples, seed):
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 100:
        raise InputError(f"samples must be an integer >= 100, got {samples!r}")
    lim = np.array(robot.joint_limits, dtype=float)
    for i in range(robot.dof):
        if not np.all(np.isfinite(lim[i])):
            if robot.revolute[i]:
                lim[i] = (-math.pi, math.pi)
            else:
                raise InputError(f"robot: joint {i + 1} is prismatic without limits; the workspace "
                                 f"needs its travel (set limits)")
    rng = np.random.default_rng(seed)
    return lim[:, 0] + (lim[:, 1] - lim[:, 0]) * rng.random((int(samples), robot.dof)), lim


def _axis_frame(robot):
    """World pose of a frame whose z is joint 1's axis (fixed: joint 1 moves along/about it)."""
    from ..transforms import dh_matrix

    B = robot.T_world_base
    if robot.convention == "mdh":
        lk = robot.links[0]
        return B @ dh_matrix(lk.alpha, lk.a, 0.0, 0.0, convention="mdh")
    return B


def wse_shells(robot):
    """Boundary singularities of a waist-shoulder-elbow arm, analytically, or None.

    For a modified-DH 3R arm with alpha0 = a0 = 0, a1 = 0, alpha1 = +-pi/2, alpha2 = 0 and tool
    point (tx, ty, tz) in frame 3, the hand's distance from the shoulder point (0, 0, d1) is
    ``|p'|^2 = A + 2 a2 (c3 tx - s3 ty)`` with ``A = a2^2 + tx^2 + ty^2 + (tz + d3 + d2)^2``:
    the stretched shell (maximum over theta3) and the folded shell (minimum) are spheres about
    the shoulder, and the hand never comes closer than ``|tz + d3 + d2|`` to the waist axis.

    Returns
    -------
    dict or None
        ``shoulder`` (height d1 of the sphere centre on the waist axis, m), ``outer`` and
        ``inner`` (radii, m; None when the joint-3 limits keep the arm from stretching /
        folding), ``axis`` (radius of the waist-axis singular cylinder, m; 0 = the axis itself).
    """
    L = robot.links
    if robot.convention != "mdh" or robot.dof != 3 or not all(robot.revolute):
        return None
    close = math.isclose
    if not (close(L[0].alpha, 0, abs_tol=1e-12) and close(L[0].a, 0, abs_tol=1e-12)
            and close(L[1].a, 0, abs_tol=1e-12) and close(abs(L[1].alpha), math.pi / 2, abs_tol=1e-12)
            and close(L[2].alpha, 0, abs_tol=1e-12)):
        return None
    tx, ty, tz = robot.T_tool[:3, 3]
    a2, d2, d3 = L[2].a, L[1].d, L[2].d
    A = a2 ** 2 + tx ** 2 + ty ** 2 + (tz + d3 + d2) ** 2
    rho = math.hypot(tx, ty)
    lo, hi = robot.joint_limits[2]
    th_stretch = math.atan2(-ty, tx) if rho > 0 else 0.0

    def reachable(theta):
        qv = L[2].direction * (theta - L[2].offset - L[2].theta)  # the joint's own q at DH angle theta
        if not (math.isfinite(lo) and math.isfinite(hi)) or hi - lo >= 2 * math.pi:
            return True
        k = math.ceil((lo - qv) / (2 * math.pi))
        return qv + 2 * math.pi * k <= hi

    outer = math.sqrt(A + 2 * abs(a2) * rho)
    inner = math.sqrt(max(A - 2 * abs(a2) * rho, 0.0))
    s = 1.0 if a2 >= 0 else -1.0
    th_out = th_stretch if s > 0 else th_stretch + math.pi
    return dict(shoulder=float(L[0].d), outer=outer if reachable(th_out) else None,
                inner=inner if reachable(th_out + math.pi) else None, axis=abs(tz + d3 + d2))


def plot_workspace(robot, fig=None, ax=None, samples=200_000, seed=0, bins=120, title=None):
    """The reachable region of the tool point: a side section and a top view.

    The region is sampled: ``samples`` joint configurations drawn uniformly within the joint
    limits (revolute joints without limits over (-pi, pi]) and sent through forward kinematics
    in one batch; the panels shade how often each cell is reached (log scale).

    * Side section: distance r from joint 1's axis (m) against height along it (m); for a base
      at the world origin with a vertical waist that is (sqrt(x^2 + y^2), z).
    * Top view: x, y (m) in the same frame.

    Boundary singularities are marked: for an arm of the waist-shoulder-elbow family (see
    :func:`wse_shells`; the report's arm and the first three joints of a PUMA-type arm) the
    analytic stretched and folded shells (circles about the shoulder) and the waist axis (or the
    cylinder an offset shoulder keeps the hand out of). For other arms, sampled configurations
    whose translational Jacobian is within 2 % of singular are drawn as red dots in the side section
    (in the top view they would be a projection of the whole shell, not its outline).

    Parameters
    ----------
    robot : Robot
    fig : matplotlib.figure.Figure, optional
    ax : pair of Axes (side, top), optional
        Where to draw; a new figure with two panels when None.
    samples : int
        Number of random configurations (>= 100).
    seed : int
        Seed of the random sample (the figure is reproducible).
    bins : int
        Histogram cells along each axis.
    title : str, optional
        Figure title; default "Workspace of <robot name>" on a new figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ..kinematics.forward import tool_position
    from ..transforms import invert

    q, _ = _sample_joints(robot, samples, seed)
    A = _axis_frame(robot)
    p = tool_position(robot, q)
    pa = p @ invert(A)[:3, :3].T + invert(A)[:3, 3]
    r = np.hypot(pa[:, 0], pa[:, 1])
    h = pa[:, 2]
    shells = wse_shells(robot)
    singular = None
    if shells is None:
        from ..kinematics.jacobian import singular_values

        sv = singular_values(robot, q, which="translational")
        smin = sv[:, -1] if sv.shape[1] >= 3 else np.zeros(len(q))
        ref = np.percentile(sv[:, 0], 99)
        singular = pa[smin < 0.02 * ref] if ref > 0 else pa[:0]
    world_axes = np.allclose(A, np.eye(4))
    reach = max(float(r.max()), float(np.ptp(h)) / 2, 1e-9)
    pad = 0.04 * reach
    side_lim = ((-pad, r.max() + pad), (h.min() - pad, h.max() + pad))
    top_lim = ((pa[:, 0].min() - pad, pa[:, 0].max() + pad), (pa[:, 1].min() - pad, pa[:, 1].max() + pad))
    with style.mpl_style():
        if ax is None:
            ratios = [np.ptp(lim[0]) / np.ptp(lim[1]) for lim in (side_lim, top_lim)]
            height = style.FIGSIZE_WORKSPACE[1]
            width = min(max(1.6 + (height - 1.6) * sum(ratios), 7.5), style.FIGSIZE_WORKSPACE[0])
            fig = new_figure((width, height), fig)
            side, top = fig.subplots(1, 2, width_ratios=ratios)
            if title is None:
                title = f"Workspace of {robot.name}"
        else:
            try:
                side, top = ax
            except (TypeError, ValueError):
                raise InputError("ax must be a pair of Axes (side section, top view)") from None
            fig = side.figure
        _density(side, r, h, bins, *side_lim)
        _density(top, pa[:, 0], pa[:, 1], bins, *top_lim)
        handles = []
        from matplotlib.patches import Patch

        handles.append(Patch(color=_region_colour(), label=f"reached ({len(q):,} samples)"))
        if shells is not None:
            handles += _draw_shells(side, top, shells, reach)
        if singular is not None and len(singular):
            kw = dict(s=3, color=style.SINGULAR_COLOR, alpha=0.6, lw=0, zorder=3)
            side.scatter(np.hypot(singular[:, 0], singular[:, 1]), singular[:, 2], **kw)
            from matplotlib.lines import Line2D

            handles.append(Line2D([], [], ls="none", marker="o", ms=4, color=style.SINGULAR_COLOR,
                                  label="near-singular samples"))
        side.set_xlabel("r, distance from joint-1 axis (m)")
        side.set_ylabel("z (m)" if world_axes else "height along joint-1 axis (m)")
        side.set_title("side section (r, z)")
        top.set_xlabel("x (m)" if world_axes else "x in joint-1 axis frame (m)")
        top.set_ylabel("y (m)" if world_axes else "y in joint-1 axis frame (m)")
        top.set_title("top view (x, y)")
        for a, (xl, yl) in ((side, side_lim), (top, top_lim)):
            a.set_xlim(*xl)
            a.set_ylim(*yl)
            a.set_aspect("equal", adjustable="box")
            a.grid(True, alpha=0.3)
            style.style_axes(a)
        fig.legend(handles=handles, loc="outside lower center", ncols=2, frameon=False)
        if title:
            fig.suptitle(title, fontsize=style.TITLE_SIZE)
    return fig


def _region_colour():
    import matplotlib

    return matplotlib.colormaps[style.REGION_CMAP](0.55)


def _density(ax, x, y, bins, xr, yr):
    H, xe, ye = np.histogram2d(x, y, bins=bins, range=(xr, yr))
    D = np.log1p(H.T)
    # Fill isolated empty cells (sampling holes) whose 8 neighbours are nearly all reached.
    filled = np.pad(D > 0, 1)
    near = sum(np.roll(np.roll(filled, i, 0), j, 1) for i in (-1, 0, 1) for j in (-1, 0, 1)
               if i or j)[1:-1, 1:-1]
    hole = (D == 0) & (near >= 7)
    if hole.any():
        padded = np.pad(D, 1)
        mean = sum(np.roll(np.roll(padded, i, 0), j, 1) for i in (-1, 0, 1) for j in (-1, 0, 1)
                   if i or j)[1:-1, 1:-1] / np.maximum(near, 1)
        D = np.where(hole, mean, D)
    D = np.ma.masked_where(D == 0, D)
    top = float(D.max()) if D.count() else 1.0
    ax.pcolormesh(xe, ye, D, cmap=style.REGION_CMAP, vmin=-0.35 * top, vmax=1.15 * top,
                  shading="flat", rasterized=True, zorder=1)


def _draw_shells(side, top, shells, reach):
    from matplotlib.lines import Line2D

    handles = []
    c = style.SINGULAR_COLOR
    d1 = shells["shoulder"]
    phi = np.linspace(-math.pi / 2, math.pi / 2, 361)
    full = np.linspace(0, 2 * math.pi, 721)
    tiny = 1e-9 * max(reach, 1.0)
    if shells["outer"] is not None:
        R = shells["outer"]
        side.plot(R * np.cos(phi), d1 + R * np.sin(phi), color=c, lw=1.8, zorder=4)
        top.plot(R * np.cos(full), R * np.sin(full), color=c, lw=1.8, zorder=4)
        handles.append(Line2D([], [], color=c, lw=1.8,
                              label=f"stretched shell, {R:.3g} m from the shoulder"))
    if shells["inner"] is not None:
        R = shells["inner"]
        if R > tiny:
            side.plot(R * np.cos(phi), d1 + R * np.sin(phi), color=c, lw=1.6, ls="--", zorder=4)
            handles.append(Line2D([], [], color=c, lw=1.6, ls="--",
                                  label=f"folded shell, {R:.3g} m from the shoulder"))
        else:
            side.plot([0.0], [d1], ls="none", marker="o", ms=7, mfc="white", mec=c, mew=1.8,
                      zorder=5)
            handles.append(Line2D([], [], ls="none", marker="o", ms=7, mfc="white", mec=c, mew=1.8,
                                  label="folded: hand at the shoulder"))
    Rc = shells["axis"]
    if Rc > tiny:
        side.axvline(Rc, color=c, lw=1.4, ls="-.", zorder=4)
        top.plot(Rc * np.cos(full), Rc * np.sin(full), color=c, lw=1.4, ls="-.", zorder=4)
        handles.append(Line2D([], [], color=c, lw=1.4, ls="-.",
                              label=f"shoulder-offset cylinder, r = {Rc:.3g} m"))
    else:
        side.axvline(0.0, color=c, lw=2.2, ls=":", zorder=4)
        top.plot([0.0], [0.0], ls="none", marker="x", ms=9, mew=2.2, color=c, zorder=5)
        handles.append(Line2D([], [], color=c, lw=2.2, ls=":", marker="x", ms=7,
                              label="waist axis (q1 undetermined)"))
    return handles
