"""The arm's workspace (matplotlib): a side section and a top view of sampled hand positions, with
the shells that bound it.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from . import style
from .figure import new_figure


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
    """World pose of a frame whose z is joint 1's axis (fixed: joint 1 moves along/about it), and whether
    it was turned half a turn about x so that z points up (as ``robot.T_world_upright`` does for the
    base): an arm whose joint 1 turns about the world's -z is drawn standing, not hanging."""
    from ..transforms import dh_matrix

    A = np.asarray(robot.T_world_base, dtype=float)
    if robot.convention == "mdh":
        lk = robot.links[0]
        A = A @ dh_matrix(lk.alpha, lk.a, 0.0, 0.0, convention="mdh")
    up = -robot.gravity if np.linalg.norm(robot.gravity) > 0 else np.array([0.0, 0.0, 1.0])
    if A[:3, 2] @ up < 0:
        return A @ np.diag([1.0, -1.0, -1.0, 1.0]), True
    return A, False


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
    A, turned = _axis_frame(robot)
    p = tool_position(robot, q)
    pa = p @ invert(A)[:3, :3].T + invert(A)[:3, 3]
    r = np.hypot(pa[:, 0], pa[:, 1])
    h = pa[:, 2]
    shells = wse_shells(robot)
    if shells is not None and turned:  # the shoulder's height along joint 1's axis, counted upwards
        shells = {**shells, "shoulder": -shells["shoulder"]}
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
