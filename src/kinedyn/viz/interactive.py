"""Interactive plotly figures for the HTML report and notebooks: the arm in 3-D with play/pause and a
time slider, curves against time. The figures returned are :class:`~._plotly_view.PlotlyView`: in
Jupyter they show offline and survive ``jupyter nbconvert --to html``.

The report embeds plotly.js once, inline (:func:`plotlyjs_script`), and each figure as a
``<div>`` fragment without the library (:func:`html_fragment`), so the page works offline and
makes no network request. plotly is imported inside the functions.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from . import style
from ._geometry import (
    arm_geometry,
    cube_limits,
    frame_indices,
    path_array,
    series_array,
    time_array,
    trajectory_array,
    trajectory_list,
)
from .figure import world_up

LINK_WIDTH = 9  # px
JOINT_SIZE = 7  # px (plotly 3-D marker sizes are diameters in px)
BASE_SIZE = 6  # px, a hollow square


def _xyz(P, decimals=None, scene=None):
    """A scatter3d trace's coordinates; rounded to ``decimals`` (a page's size is mostly its numbers:
    17 digits where 6 place the arm to a thousandth of a pixel); on ``scene`` (default the first)."""
    P = np.asarray(P, dtype=float)
    if decimals is not None:
        P = np.round(P, decimals) + 0.0  # + 0.0: no "-0.0"
    out = dict(type="scatter3d", x=P[:, 0].tolist(), y=P[:, 1].tolist(), z=P[:, 2].tolist())
    if scene is not None:
        out["scene"] = scene
    return out


def _arm_traces(geom, k, legend=True, decimals=None, scene=None):
    """The moving traces of the arm at sample k: links (one per colour run), joints, tool."""
    P = geom.points[k]
    traces = []
    for link, s, e in geom.groups:
        traces.append(_xyz(P[s:e + 1], decimals, scene) | dict(
            mode="lines", line=dict(color=style.link_color(link), width=LINK_WIDTH),
            name="base" if link == 0 else f"link {link}", showlegend=False, hoverinfo="skip"))
    J = geom.joints[k]
    for i in range(J.shape[0]):
        traces.append(_xyz(J[i:i + 1], decimals, scene) | dict(
            mode="markers", name=f"joint {i + 1}", legendgroup=f"joint {i + 1}",
            marker=dict(size=JOINT_SIZE, color=style.joint_color(i), line=dict(color="white", width=1)),
            showlegend=legend, hovertemplate=f"joint {i + 1}<br>x %{{x:.3f}} m<br>y %{{y:.3f}} m"
                                             f"<br>z %{{z:.3f}} m<extra></extra>"))
    traces.append(_xyz(geom.tool[k:k + 1], decimals, scene) | dict(
        mode="markers", name="tool", legendgroup="tool",
        marker=dict(size=JOINT_SIZE - 1, color=style.TOOL_COLOR, symbol="diamond"), showlegend=legend,
        hovertemplate="tool<br>x %{x:.3f} m<br>y %{y:.3f} m<br>z %{z:.3f} m<extra></extra>"))
    return traces


#: The hand's trail goes through at most this many samples (one in every few, and the current one):
#: every frame holds the trail so far, so a page's size grows with frames x trail.
TRAIL_POINTS = 100


def _trail_points(geom, k):
    """The hand's positions the trail up to sample ``k`` goes through, shape (m, 3)."""
    stride = max(1, math.ceil(geom.count / TRAIL_POINTS))
    return geom.tool[np.r_[0:k:stride, k]]


def _trail(geom, k, legend=True, decimals=None, scene=None):
    return _xyz(_trail_points(geom, k), decimals, scene) | dict(
        mode="lines", name="hand path", legendgroup="hand path", showlegend=legend,
        line=dict(color=style.TRAIL_COLOR, width=4), hoverinfo="skip")


def _template(name):
    """A named plotly template as plain JSON (what ``go.Figure`` would inline for ``template=name``),
    read from plotly's package data without building and validating the template objects."""
    import json
    from importlib import resources

    try:
        return json.loads((resources.files("plotly") / "package_data" / "templates" / f"{name}.json").read_text())
    except (OSError, ValueError):  # a plotly that keeps its templates elsewhere
        import plotly.io as pio

        return pio.templates[name].to_plotly_json()


def arm_figure_3d(robot, q_traj, t=None, hand_path=None, title=None, frames=60, trail=True,
                  height=620):
    """An interactive 3-D view of the arm moving along a trajectory.

    Parameters
    ----------
    robot : Robot
    q_traj : array_like, shape (N, n) or (n,)
        Joint positions (rad / m) along the motion; one configuration gives a still view.
    t : array_like, shape (N,), optional
        Sample times, s: the slider shows them ("t = 0.50 s"); sample numbers otherwise.
    hand_path : array_like, shape (m, 3), optional
        A fixed path (m) drawn dashed, e.g. the target circle of an IK motion.
    title : str, optional
        Above the view; a "\\n" in it breaks the line.
    frames : int or None
        Number of animation frames (samples evenly spread, first and last included), which
        bounds the page's size; None for one frame per sample.
    trail : bool
        Trace the hand's path up to the current frame.
    height : int
        Figure height, px.

    Returns
    -------
    plotly.graph_objects.Figure
        A :class:`~kinedyn.viz._plotly_view.PlotlyView` (a plotly Figure that shows itself offline in
        Jupyter and survives ``jupyter nbconvert --to html``).
        With ``frames`` (one per shown sample), play/pause buttons and a time slider. The axes
        have equal ranges and a cubic scene, so lengths are true in every direction.
    """
    from ._plotly_view import PlotlyView

    return PlotlyView(arm_figure_dict(robot, q_traj, t=t, hand_path=hand_path, title=title, frames=frames,
                                      trail=trail, height=height))


def arm_figure_dict(robot, q_traj, t=None, hand_path=None, title=None, frames=60, trail=True,
                    height=620) -> dict:
    """:func:`arm_figure_3d` as a plain plotly figure dict (``data``, ``layout``, ``frames``).

    The same figure without plotly's property objects, which take most of the time to build; give
    it to :func:`html_fragment` directly, or to ``plotly.graph_objects.Figure`` to edit it. The
    template is inlined, so the dict is complete as it is. Coordinates are rounded to a ten-thousandth
    of the view's size (a tenth of a pixel), and the hand's trail goes through at most
    :data:`TRAIL_POINTS` samples, which keeps a page small.
    """
    q = trajectory_array(robot, q_traj, "q_traj")
    return _figure_dict(robot, [q], None, t, hand_path, title, frames, trail, height)


def side_by_side_figure_dict(robot, q_trajs, titles=None, t=None, hand_path=None, title=None, frames=60,
                             trail=True, height=520) -> dict:
    """Several motions of the same arm in 3-D side by side, played in lockstep by one slider, on equal
    axes (the interactive counterpart of :func:`kinedyn.viz.animate_side_by_side`), as a plotly
    figure dict.

    Parameters
    ----------
    robot : Robot
    q_trajs : sequence of array_like, each shape (N, n)
        The motions (same N), e.g. the hand on a circle on two IK branches.
    titles : sequence of str, optional
        One title per panel.
    t, hand_path, title, frames, trail, height
        As in :func:`arm_figure_3d`; ``hand_path`` is drawn in every panel.

    Returns
    -------
    dict
        ``data``, ``layout`` (one 3-D scene per motion: ``scene``, ``scene2``, ...) and ``frames``.
    """
    q_list, titles = trajectory_list(robot, q_trajs, titles, "arm_figure_dict()")
    return _figure_dict(robot, q_list, titles, t, hand_path, title, frames, trail, height)


def _axis(title, lo, hi, span):
    """One scene axis: its range, and ticks at a round step that leaves about five labels (plotly's
    own choice crowds up to ten onto a short axis, into the corner where the x and z labels meet)."""
    raw = span / 5
    mag = 10 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw * 0.999)
    return dict(title=dict(text=title), range=[lo, hi], dtick=step, tick0=0, showbackground=True,
                backgroundcolor="#F3F5F8", gridcolor="#D5D9E0", zerolinecolor="#B0B6C0")


def _camera(up) -> dict:
    """The scene's camera: the default view (eye at (1.3, -1.85, 0.85), z up) turned so that the world's up
    (3,) (:func:`kinedyn.viz.figure.world_up`) is up on the screen, as the matplotlib figures draw it."""
    z = np.array([0.0, 0.0, 1.0])
    up = np.asarray(up, dtype=float)
    v, c = np.cross(z, up), float(z @ up)
    if np.linalg.norm(v) < 1e-12:  # along z: as it is, or a half turn about x
        R = np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    else:
        V = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
        R = np.eye(3) + V + V @ V / (1.0 + c)
    eye = R @ np.array([1.3, -1.85, 0.85])
    if c > 1 - 1e-12:
        return dict(eye=dict(x=1.3, y=-1.85, z=0.85))
    return dict(eye=dict(zip("xyz", (float(e) for e in eye), strict=True)),
                up=dict(zip("xyz", (float(u) for u in up), strict=True)))


def _figure_dict(robot, q_list, titles, t, hand_path, title, frames, trail, height) -> dict:
    N = q_list[0].shape[0]
    if t is not None:
        t = time_array(t, "t", N)
    hand_path = path_array(hand_path, "hand_path")
    geoms = [arm_geometry(robot, q, "q_traj") for q in q_list]
    idx = frame_indices(N, frames)
    (x0, x1), (y0, y1), (z0, z1) = cube_limits(*(g.points for g in geoms), hand_path)
    span = x1 - x0
    dec = max(0, math.ceil(-math.log10(span * 1e-4))) if span > 0 else 6  # 1e-4 of the view: < 0.1 px
    panels = len(geoms)
    scenes = ["scene"] + [f"scene{j + 1}" for j in range(1, panels)]

    static, first = [], []
    for j, (geom, sc) in enumerate(zip(geoms, scenes, strict=True)):
        on = None if panels == 1 else sc
        # The base: a hollow square, small, so link 1 (which starts there) shows through it.
        static.append(_xyz(geom.base[None], dec, on) | dict(
            mode="markers", name="base", legendgroup="base", showlegend=j == 0, hoverinfo="skip",
            marker=dict(size=BASE_SIZE, color=style.BASE_COLOR, symbol="square-open")))
        if hand_path is not None:
            static.append(_xyz(hand_path, dec, on) | dict(
                mode="lines", name="target path", legendgroup="target path", showlegend=j == 0,
                hoverinfo="skip", line=dict(color=style.REFERENCE_COLOR, width=3, dash="dash")))
    for j, (geom, sc) in enumerate(zip(geoms, scenes, strict=True)):
        on = None if panels == 1 else sc
        first += ([_trail(geom, idx[0], j == 0, dec, on)] if trail else []) + \
            _arm_traces(geom, idx[0], legend=j == 0, decimals=dec, scene=on)
    ids = list(range(len(static), len(static) + len(first)))

    def coords(k):
        """Only the coordinates of the moving traces at sample k (what a frame changes)."""
        out = []
        for geom in geoms:
            if trail:
                out.append(_xyz(_trail_points(geom, k), dec))
            P = geom.points[k]
            out += [_xyz(P[s:e + 1], dec) for _, s, e in geom.groups]
            out += [_xyz(geom.joints[k, i:i + 1], dec) for i in range(geom.joints.shape[1])]
            out.append(_xyz(geom.tool[k:k + 1], dec))
        return out

    labels = [f"{t[k]:.2f}" if t is not None else str(k + 1) for k in idx]
    bottom = 0.1 if len(idx) > 1 else 0.0
    top = 0.93 if titles else 1.0
    # One panel: the legend in its top left corner. Side by side: one row above the panels.
    legend = dict(x=0.01, y=0.98, bgcolor="rgba(255,255,255,0.8)") if panels == 1 else dict(
        orientation="h", x=0.5, xanchor="center", y=1.0, yanchor="bottom")
    layout = dict(
        template=_template(style.PLOTLY_TEMPLATE),
        font=style.PLOTLY_FONT,
        height=height,
        margin=dict(l=0, r=0, t=(50 + 22 * title.count("\n") if title else 20) + (30 if panels > 1 else 0), b=0),
        legend=legend,
        modebar=dict(orientation="v"),  # the tools down the right edge, clear of the title
        uirevision="kinedyn-arm",  # keep the user's camera while frames play
    )
    for j, sc in enumerate(scenes):
        layout[sc] = dict(
            xaxis=_axis("x (m)", x0, x1, span), yaxis=_axis("y (m)", y0, y1, span),
            zaxis=_axis("z (m)", z0, z1, span),
            aspectmode="manual", aspectratio=dict(x=1, y=1, z=1),
            camera=_camera(world_up(robot)),
            domain=dict(x=[j / panels, (j + 1) / panels], y=[bottom, top]))
    if titles:
        layout["annotations"] = [dict(text=name, x=(j + 0.5) / panels, y=1.0, xref="paper", yref="paper",
                                      xanchor="center", yanchor="top", showarrow=False, font=dict(size=15))
                                 for j, name in enumerate(titles)]
    if title:
        layout["title"] = dict(text=title.replace("\n", "<br>"), x=0.5)  # a title on two lines stays two
    figure = dict(data=static + first, layout=layout)
    if len(idx) > 1:
        figure["frames"] = [dict(data=coords(k), traces=ids, name=labels[j]) for j, k in enumerate(idx)]
        duration = 1000.0 / 30 if t is None else max(
            1000.0 * float(t[idx[-1]] - t[idx[0]]) / (len(idx) - 1), 20.0)
        play = dict(frame=dict(duration=duration, redraw=True), fromcurrent=True,
                    transition=dict(duration=0), mode="immediate")
        pause = dict(frame=dict(duration=0, redraw=False), transition=dict(duration=0),
                     mode="immediate")
        layout["updatemenus"] = [dict(
            type="buttons", direction="left", showactive=False, x=0.02, y=0.02,
            xanchor="left", yanchor="bottom", pad=dict(r=8, t=8),
            buttons=[dict(label="\u25B6 Play", method="animate", args=[None, play]),
                     dict(label="\u275A\u275A Pause", method="animate", args=[[None], pause])])]
        layout["sliders"] = [dict(
            active=0, x=0.22, y=0.02, len=0.76, xanchor="left", yanchor="bottom",
            pad=dict(t=0, b=0),
            currentvalue=dict(prefix="t = " if t is not None else "sample ",
                              suffix=" s" if t is not None else "", visible=True,
                              xanchor="left"),
            steps=[dict(label=lab, method="animate",
                        args=[[lab], dict(mode="immediate", frame=dict(duration=0, redraw=True),
                                          transition=dict(duration=0))])
                   for lab in labels])]
    return figure


def line_figure(t, series, title=None, yaxis_title=None, colors=None, height=380):
    """Curves against time, e.g. one per joint.

    Parameters
    ----------
    t : array_like, shape (N,)
        Times, s.
    series : dict of str -> array_like, shape (N,)
        Curve name to values; the names are the legend.
    title : str, optional
    yaxis_title : str, optional
        The y axis label with its unit, e.g. "q' (rad/s)".
    colors : sequence of str, optional
        One colour per series; default the joint colours in order (series i in
        ``style.joint_color(i)``, so joint curves match the other figures).
    height : int

    Returns
    -------
    plotly.graph_objects.Figure
        A :class:`~kinedyn.viz._plotly_view.PlotlyView`, as :func:`arm_figure_3d`.
    """
    import plotly.graph_objects as go

    from ._plotly_view import PlotlyView

    t = time_array(t)
    if not hasattr(series, "items") or not series:
        raise InputError(f"series must be a non-empty dict of name -> array of shape (N,), "
                         f"got {type(series).__name__}")
    if colors is not None and len(colors) != len(series):
        raise InputError(f"colors must have one colour per series ({len(series)}), got {len(colors)}")
    traces = []
    for j, (name, values) in enumerate(series.items()):
        y = series_array(values, f"series[{name!r}]", t.shape[0], 1)[:, 0]
        colour = style.joint_color(j) if colors is None else colors[j]
        traces.append(go.Scatter(x=t, y=y, mode="lines", name=str(name),
                                 line=dict(color=colour, width=2.2)))
    fig = PlotlyView(data=traces)
    fig.update_layout(
        template=style.PLOTLY_TEMPLATE, font=style.PLOTLY_FONT, height=height,
        title=dict(text=title, x=0.5, y=0.97, yanchor="top") if title else None,
        margin=dict(l=60, r=20, t=80 if title else 40, b=50),
        xaxis=dict(title=dict(text="t (s)"), range=[float(t[0]), float(t[-1])] if len(t) > 1 else None),
        yaxis=dict(title=dict(text=yaxis_title) if yaxis_title else None),
        legend=dict(orientation="h", x=0.5, xanchor="center", y=1.02, yanchor="bottom"),
        hovermode="x unified",
    )
    return fig


def html_fragment(fig, div_id=None):
    """The figure as an HTML ``<div>`` (with its inline script) that does not include plotly.js.

    ``fig`` is a ``plotly.graph_objects.Figure`` or a complete figure dict (such as
    :func:`arm_figure_dict` returns; written as it is, without plotly's validation). Put
    :func:`plotlyjs_script` once in the page before the first fragment. The fragment loads
    nothing from the network and does not start playing on its own.
    """
    import plotly.io as pio

    return pio.to_html(fig, validate=not isinstance(fig, dict), full_html=False, include_plotlyjs=False,
                       include_mathjax=False, auto_play=False, div_id=div_id,
                       config={"displaylogo": False, "responsive": True})


def plotlyjs_script():
    """``<script>`` holding the whole plotly.js library inline (about 4.7 MB), for offline pages."""
    from plotly.offline import get_plotlyjs

    return f'<script type="text/javascript">{get_plotlyjs()}</script>'


#: The loader of :func:`plotlyjs_gzip_script`: until the library is unpacked, ``Plotly.newPlot`` (the
#: only call a :func:`html_fragment` makes as the page is read) waits for it; then the library, run as a
#: script of the page, replaces this stand-in with the real ``window.Plotly``.
_GZIP_LOADER = """<script type="text/javascript">(function () {
  var packed = "%s";
  var bytes = Uint8Array.from(atob(packed), function (c) { return c.charCodeAt(0); });
  var ready = new Response(new Blob([bytes]).stream().pipeThrough(new DecompressionStream("gzip"))).text()
    .then(function (code) {
      var s = document.createElement("script");
      s.textContent = code;
      document.head.appendChild(s);
      return window.Plotly;
    });
  window.Plotly = {newPlot: function () {
    var args = arguments;
    return ready.then(function (P) { return P.newPlot.apply(P, args); });
  }};
})();</script>"""


def plotlyjs_gzip_script():
    """``<script>`` holding plotly.js gzip-compressed (about 2.3 MB instead of 4.7; the same bytes for the
    same plotly), unpacked by the browser itself (``DecompressionStream``: Chromium 80, Firefox 113,
    Safari 16.4 and later) when the page opens; offline, no network request. Figures of
    :func:`html_fragment` placed after it draw as soon as the library is unpacked."""
    import base64
    import gzip

    from plotly.offline import get_plotlyjs

    # level 1: 1.7 MB in a tenth of a second; level 9 saves 0.24 MB more for four times the time, which
    # every `kinedyn analyze` would pay
    packed = base64.b64encode(gzip.compress(get_plotlyjs().encode("utf-8"), 1, mtime=0)).decode("ascii")
    return _GZIP_LOADER % packed
