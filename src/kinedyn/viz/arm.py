"""The arm in 3-D (matplotlib): one configuration with its frames, several side by side, and the IK
branches of one target seen in the arm's plane.

Every function draws with the object API and returns the :class:`~matplotlib.figure.Figure`; nothing
calls pyplot's ``show``. matplotlib is imported inside the functions.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from . import style
from ._geometry import arm_geometry, cube_limits, path_array
from .figure import _check_3d, new_axes_3d, new_figure, place_single_3d, style_axes_3d, world_up

LINK_WIDTH = 5.0  # pt
JOINT_SIZE = 8.5  # marker size, pt
TRIAD_FRACTION = 0.09  # frame triad length as a fraction of the arm's reach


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
    data ranges and a cubic box, so lengths are true in every direction. Axis labels in m. The world
    axis nearest "up" (against gravity) is drawn upwards (:func:`kinedyn.viz.figure.orient_up`): with
    gravity along -z, z as usual; along +z, z downwards (and y turned with it, so the picture is not a
    mirror image). A quill (a prismatic joint whose axis carries the rest of the arm and the tool: a SCARA's
    joint 3) is drawn as the part: a shaft along its axis with the tool at its lower end, through its
    joint where the link before holds it, the arm's parallel axes before it drawn raised to hold it from
    above (:func:`kinedyn.viz._geometry.quill_joint`); the frame triads stay where the DH table puts them.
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
            # drawn over the arm: a path along the last link (a vertical move holding the tool pointing down)
            # would hide behind it if the artists were ordered by depth, so here the zorders decide (base,
            # then ghosts, the arm, its joints and tool, the triads, the path on top, with a white edge)
            import matplotlib.patheffects as pe

            ax.computed_zorder = False
            ax.plot(*path.T, color=style.TRAIL_COLOR, lw=1.8, alpha=0.95, zorder=6,
                    path_effects=[pe.Stroke(linewidth=3.4, foreground="white", alpha=0.8), pe.Normal()],
                    label="hand path" if legend else None)
        style_axes_3d(ax, cube_limits(geom.points, path, geom.frames[-1, :, :3, 3]), up=world_up(robot))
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
            style_axes_3d(ax, limits, zoom=0.9, up=world_up(robot))
            ax.set_position([j / len(qs), 0.0, 1.0 / len(qs), top])
        if title:
            fig.suptitle(title, fontsize=style.TITLE_SIZE)
    return fig


def plot_branches(robot, qs, names, target, title=None):
    """The IK solutions of one target side by side in one side view, each named: what the branch
    labels mean.

    The view is the plane through the waist axis (joint 1's) and the target: across, the distance
    from the waist axis towards the target (behind it negative); up, the height along the waist axis
    counted upwards, as the IK labels count it (``s w1``: against gravity, so a ceiling-mounted arm hangs
    from its base, its elbow "up" above the line).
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
    # the waist axis turned to point up as the IK labels take it (fam.up: -1 where it points down)
    w1, S = fam.up * np.asarray(fam.w1, dtype=float), np.asarray(fam.S, dtype=float)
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
        ax.set_ylabel("height along the waist axis, up (m)")
        fig.legend(loc="outside lower center", ncols=3, fontsize=style.LEGEND_SIZE - 0.5, frameon=False)
        if title:
            ax.set_title(title)
        style.style_axes(ax)
    return fig


