"""Torque-speed figures of drive sizing: a motor's envelope and the operating points of a duty cycle.

Built with the object API (no pyplot state); matplotlib is imported inside the functions.
"""

from __future__ import annotations

import math

import numpy as np

from . import style
from .figure import new_figure

DRIVE_COLOR = "#0072B2"   # operating points where the motor drives the load
BRAKE_COLOR = "#D55E00"   # where the load drives back (the motor brakes)
CONT_COLOR = "#009E73"    # the continuous zone
INTER_COLOR = "#9E9E9E"   # the intermittent zone


def _envelope(motor, speeds):
    """The intermittent torque limit over |speed| (N m): the peak torque capped by the straight line
    (or the catalogue curve)."""
    return np.minimum(motor.peak_torque, np.maximum(motor.envelope(speeds), 0.0))


def _bends(x, y):
    """Which samples of the polyline (x, y) to keep so that it is drawn the same: the ends and every
    point where it bends (a straight run's inner points add nothing but bytes to an SVG)."""
    keep = np.ones(len(x), dtype=bool)
    if len(x) > 2:
        d1 = (y[1:-1] - y[:-2]) * (x[2:] - x[1:-1])
        d2 = (y[2:] - y[1:-1]) * (x[1:-1] - x[:-2])
        scale = max(float(np.ptp(y)) * float(np.ptp(x)), 1e-300)
        keep[1:-1] = np.abs(d1 - d2) > 1e-9 * scale
    return keep


def plot_torque_speed(load, check, ax=None, title=None, rpm=True, legend=True):
    """One joint's motor-side operating points over the cycle on the motor's torque-speed envelope.

    Parameters
    ----------
    load : kinedyn.sizing.JointLoad
        The joint's history (``cycle.joint(i)``).
    check : kinedyn.sizing.DriveCheck
        The drive (motor, ratio, efficiency, gearbox inertia).
    ax : matplotlib Axes, optional
    title : str, optional
    rpm : bool
        Speed axis in rpm (else rad/s).
    legend : bool
        Draw the legend under the axes (off for the panels of :func:`plot_drives`, which draws one).

    Returns
    -------
    matplotlib.figure.Figure

    The four quadrants are drawn: speed and torque keep their signs. The intermittent zone is
    shaded grey (peak torque, and the line through the rated point to the no-load speed, or the
    catalogue's curve), the continuous zone green (the rated torque, under the same line); the RMS
    torque need is the dashed line. Points where the motor drives the load are blue dots, where the
    load drives back orange crosses; the star is the torque that holds the heaviest rest pose.
    """
    from ..sizing import motor_torque

    motor = check.motor
    speed, torque, driving = motor_torque(load, motor, check.ratio, check.efficiency, check.gear_inertia)
    k = 30 / math.pi if rpm else 1.0
    unit = "rpm" if rpm else "rad/s"
    with style.mpl_style():
        if ax is None:
            fig = new_figure((5.6, 4.2))
            ax = fig.subplots()
        else:
            fig = ax.figure
        w_end = motor.speed_limit
        if motor.curve is not None:
            w_end = min(w_end, motor.curve[-1][0])
        ws = np.linspace(0.0, w_end, 200)
        top = _envelope(motor, ws)
        cont = np.minimum(motor.rated_torque, np.maximum(motor.envelope(ws), 0.0))
        keep = _bends(ws, top) | _bends(ws, cont)  # the same lines through a tenth of the points
        ws, top, cont = ws[keep], top[keep], cont[keep]
        for sw in (1, -1):
            for st in (1, -1):
                ax.fill_between(sw * ws * k, 0, st * top, color=INTER_COLOR, alpha=0.22, lw=0,
                                label="intermittent zone" if sw == st == 1 else None)
                ax.fill_between(sw * ws * k, 0, st * cont, color=CONT_COLOR, alpha=0.28, lw=0,
                                label="continuous zone" if sw == st == 1 else None)
        ax.plot(np.r_[-ws[::-1], ws] * k, np.r_[top[::-1], top], color="#555555", lw=1.0)
        ax.plot(np.r_[-ws[::-1], ws] * k, -np.r_[top[::-1], top], color="#555555", lw=1.0)
        ax.plot(speed[driving] * k, torque[driving], ".", ms=3.5, color=DRIVE_COLOR, label="motor drives")
        ax.plot(speed[~driving] * k, torque[~driving], "x", ms=3.5, mew=0.9, color=BRAKE_COLOR,
                label="load drives back")
        for s in (1, -1):
            ax.axhline(s * check.rms_torque, color=DRIVE_COLOR, lw=0.9, ls="--",
                       label="RMS torque need" if s == 1 else None)
        ax.axhline(0.0, color="#000000", lw=0.5, alpha=0.5)
        ax.axvline(0.0, color="#000000", lw=0.5, alpha=0.5)
        from matplotlib.ticker import MaxNLocator

        ax.xaxis.set_major_locator(MaxNLocator(nbins=5))  # "-8000 -6000 ..." would run into each other
        ax.set_xlabel(f"motor speed ({unit})")
        ax.set_ylabel("motor torque (N m)")
        drive = f"{motor.name}, " + (f"gearbox {check.gearbox.name} (N = {check.ratio:g})" if check.gearbox
                                     else f"N = {check.ratio:.4g}")
        ax.set_title(title or drive, fontsize=style.TITLE_SIZE)
        style.style_axes(ax)
        if load.hold.size:
            h = float(load.hold.max()) / (check.ratio * check.efficiency)
            ax.plot([0.0], [h], marker="*", ms=8, color=CONT_COLOR, mec="#000000", mew=0.5, ls="none",
                    label="holding a rest pose")
        if legend:
            ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=3, fontsize="small",
                      frameon=False)
    return fig


#: The most torque-speed panels :func:`plot_drives` puts side by side; more go on further rows.
PANELS_PER_ROW = 3


def plot_drives(drives, rpm=True, title=None):
    """Several joints' torque-speed panels in one figure, with one legend: side by side, at most
    :data:`PANELS_PER_ROW` to a row (a 6-joint arm's six in two rows, so that a page shows them at a size
    their labels can be read at).

    Parameters
    ----------
    drives : sequence of (title, load, check)
        One panel each, as :func:`plot_torque_speed` takes them.
    rpm : bool
        Motor speed in rpm (else rad/s).
    title : str, optional
        The figure's title, above the panels.

    Returns
    -------
    matplotlib.figure.Figure
    """
    with style.mpl_style():
        n = len(drives)
        cols = min(n, PANELS_PER_ROW if n != 4 else 2)  # four as 2 x 2
        rows = math.ceil(n / cols)
        fig = new_figure((4.2 * cols + 0.6, 4.0 * rows + 0.6))
        grid = np.atleast_1d(fig.subplots(rows, cols)).reshape(-1)
        for ax in grid[n:]:  # the last row's empty places
            ax.remove()
        axes = grid[:n]
        for ax, (panel, load, check) in zip(axes, drives, strict=True):
            plot_torque_speed(load, check, ax=ax, title=panel, rpm=rpm, legend=False)
        handles, labels = {}, []
        for ax in axes:  # every kind of mark once, in the order the panels first show it
            for h, label in zip(*ax.get_legend_handles_labels(), strict=True):
                if label not in handles:
                    handles[label] = h
                    labels.append(label)
        fig.legend([handles[k] for k in labels], labels, loc="outside lower center",
                   ncols=min(2 * cols, len(labels)), fontsize="small", frameon=False)  # as wide as the panels
        if title:
            fig.suptitle(title, fontsize=style.TITLE_SIZE)
    return fig
