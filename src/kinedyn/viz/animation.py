"""3-D animations of the arm along a joint trajectory (matplotlib), saved as GIF or MP4.

GIF is written with Pillow; MP4 with ffmpeg, when :func:`find_ffmpeg` finds one (on PATH, or the binary
that the ``imageio-ffmpeg`` package ships: ``pip install imageio-ffmpeg``).
Figures use the object API and an Agg canvas: this works without a display. In Jupyter, show an
animation with ``IPython.display.HTML(anim.to_jshtml())``.
"""

from __future__ import annotations

import os
import shutil

import numpy as np

from ..errors import InputError
from . import style
from ._geometry import (
    arm_geometry,
    cube_limits,
    fps_value,
    frame_indices,
    path_array,
    time_array,
    trajectory_array,
    trajectory_list,
)
from .arm import ArmArtists, draw_base
from .figure import new_axes_3d, new_figure, style_axes_3d, world_up

#: Extensions :func:`save_animation` writes.
FORMATS = (".gif", ".mp4")
_CLEAR = 255  # the GIF palette index that shows the frame before (unchanged pixels)


class _Scene:
    """One 3-D panel of an animation: the arm, its hand trail, an optional reference path."""

    def __init__(self, ax, geom, trail, reference, title, limits, legend, zoom=0.96, up=None):
        self.geom = geom
        self.trail = trail
        draw_base(ax, self.geom, labels=legend)
        if reference is not None:
            ax.plot(*reference.T, color=style.REFERENCE_COLOR, lw=1.4, ls="--", zorder=1,
                    label="target path" if legend else None)
        self.arm = ArmArtists(ax, self.geom, 0, labels=legend)
        self.trail_line = None
        if trail:
            (self.trail_line,) = ax.plot([], [], [], color=style.TRAIL_COLOR, lw=1.8, zorder=1,
                                         label="hand path" if legend else None)
        style_axes_3d(ax, limits, zoom=zoom, up=up)
        if title:
            ax.set_title(title)
        if legend:
            ax.legend(loc="upper left", bbox_to_anchor=(0.0, 1.0), fontsize=style.LEGEND_SIZE - 1,
                      borderaxespad=0.2, handlelength=1.0)

    def show(self, k):
        """Move to sample k; returns the moving artists, back to front (trail under the arm)."""
        artists = []
        if self.trail_line is not None:
            self.trail_line.set_data_3d(*self.geom.tool[:k + 1].T)
            artists.append(self.trail_line)
        return artists + self.arm.show(k)


def _time_label(t, k, N):
    return f"t = {t[k]:.2f} s" if t is not None else f"sample {k + 1} / {N}"


def _build(robot, q_list, t, fps, trail, reference, titles, frames, figsize, title):
    from matplotlib.animation import FuncAnimation

    fps = fps_value(fps)
    reference = path_array(reference, "reference")
    N = q_list[0].shape[0]
    if t is not None:
        t = time_array(t, "t", N)
    idx = frame_indices(N, frames)
    geoms = [arm_geometry(robot, q, "q_traj") for q in q_list]
    limits = cube_limits(*(g.points for g in geoms), reference)
    with style.mpl_style():
        fig = new_figure(figsize, agg=False)
        scenes = []
        for j, geom in enumerate(geoms):
            ax = new_axes_3d(fig, 1, len(q_list), j + 1)
            scenes.append(_Scene(ax, geom, trail, reference, titles[j] if titles else None,
                                 limits, legend=(j == 0), zoom=0.96 if len(geoms) == 1 else 0.86,
                                 up=world_up(robot)))
        label = fig.suptitle(_time_label(t, 0, N) if title is None else f"{title}\n"
                             f"{_time_label(t, 0, N)}", fontsize=style.TITLE_SIZE)

        # Lay the figure out once (the limits never change), then freeze it: constrained layout
        # on every frame would cost more than drawing the frame.
        fig.draw_without_rendering()
        fig.set_layout_engine(None)

    def update(frame):
        k = int(idx[frame])
        artists = []
        for s in scenes:
            artists += s.show(k)
        label.set_text(_time_label(t, k, N) if title is None else f"{title}\n{_time_label(t, k, N)}")
        return artists + [label]

    anim = FuncAnimation(fig, update, frames=len(idx), interval=1000.0 / fps, blit=False,
                         repeat=True, cache_frame_data=False)
    anim.kinedyn_frames = len(idx)
    anim._kinedyn_update = update
    return anim


def animate(robot, q_traj, t=None, path=None, fps=30, trail=True, progress=None, frames=None,
            reference=None, title=None, dpi=None):
    """Animate the arm in 3-D along a joint trajectory, tracing the hand.

    Parameters
    ----------
    robot : Robot
    q_traj : array_like, shape (N, n)
        Joint positions along the motion (rad / m), one row per sample.
    t : array_like, shape (N,), optional
        Sample times (s), shown as "t = ... s" above the arm (the sample number otherwise).
    path : str or path-like, optional
        When given, the animation is written there (see :func:`save_animation`).
    fps : float
        Frames per second of playback.
    trail : bool
        Draw the hand's path up to the current frame.
    progress : callable, optional
        ``progress(i, total)`` after each frame is written (i = 1 .. total), for a progress bar.
    frames : int, optional
        Number of frames: that many samples evenly spread over the motion (always including the
        first and last). Default: one frame per sample.
    reference : array_like, shape (m, 3), optional
        A target path drawn dashed (e.g. the circle an IK motion should follow), m.
    title : str, optional
    dpi : float, optional
        Resolution when saving (default the figure's 100 dpi: 700 x 600 px).

    Returns
    -------
    matplotlib.animation.FuncAnimation
        The figure is ``anim._fig``; the number of frames ``anim.kinedyn_frames``.
    """
    q = trajectory_array(robot, q_traj, "q_traj")
    _check_progress(progress)
    anim = _build(robot, [q], t, fps, trail, reference, None, frames, style.FIGSIZE_3D, title)
    if path is not None:
        save_animation(anim, path, fps, dpi=dpi, progress=progress)
    return anim


def animate_side_by_side(robot, q_trajs, titles=None, t=None, path=None, fps=30, trail=True,
                         progress=None, frames=None, reference=None, title=None, dpi=None):
    """Several motions of the same arm animated side by side, in lockstep, on equal axes.

    For the report's figures 3 and 4: the hand following a circle with the elbow up and with
    the elbow down.

    Parameters
    ----------
    robot : Robot
    q_trajs : sequence of array_like, each shape (N, n)
        The motions (same N), e.g. ``[q_elbow_up, q_elbow_down]``.
    titles : sequence of str, optional
        One title per panel.
    t, path, fps, trail, progress, frames, reference, title, dpi
        As in :func:`animate`; ``reference`` is drawn in every panel.

    Returns
    -------
    matplotlib.animation.FuncAnimation
    """
    q_list, titles = trajectory_list(robot, q_trajs, titles, "animate()")
    _check_progress(progress)
    w, h = style.FIGSIZE_SIDE_BY_SIDE
    figsize = (w * len(q_list) / 2, h)
    anim = _build(robot, q_list, t, fps, trail, reference, titles, frames, figsize, title)
    if path is not None:
        save_animation(anim, path, fps, dpi=dpi, progress=progress)
    return anim


def _check_progress(progress):
    if progress is not None and not callable(progress):
        raise InputError(f"progress must be a callable progress(i, total) or None, got {progress!r}")


def find_ffmpeg() -> str | None:
    """The ffmpeg executable: ``ffmpeg`` on PATH, else imageio-ffmpeg's bundled binary, else None."""
    exe = shutil.which("ffmpeg")
    if exe is not None:
        return exe
    try:
        import imageio_ffmpeg
    except ImportError:
        return None
    try:
        return imageio_ffmpeg.get_ffmpeg_exe()
    except RuntimeError:  # the package is there but its binary is not
        return None


def save_animation(anim, path, fps=None, dpi=None, progress=None):
    """Write an animation to ``path``: ``.gif`` (Pillow) or ``.mp4`` (ffmpeg), atomically.

    Parameters
    ----------
    anim : matplotlib.animation.Animation
    path : str or path-like
        Ends in ``.gif`` or ``.mp4``. The file is rendered to a temporary name beside it and
        renamed when complete, so a crash never leaves half a file.
    fps : float, optional
        Frames per second; default the animation's own rate.
    dpi : float, optional
        Default the figure's dpi (100: a 7 x 6 in figure gives 700 x 600 px frames).
    progress : callable, optional
        ``progress(i, total)`` after each frame (i = 1 .. total).

    Returns
    -------
    str
        The path written.

    Raises
    ------
    ValueError
        For an extension other than .gif or .mp4.
    FileNotFoundError
        For .mp4 when ffmpeg is not installed (nothing is written).
    """
    from matplotlib.animation import FFMpegWriter, PillowWriter

    path = os.fspath(path)
    ext = os.path.splitext(path)[1].lower()
    if ext not in FORMATS:
        raise InputError(f"path must end in .gif or .mp4, got {path!r}")
    fps = 1000.0 / anim._interval if fps is None else fps_value(fps)
    _check_progress(progress)
    ffmpeg = None
    if ext == ".mp4":
        ffmpeg = find_ffmpeg()
        if ffmpeg is None:
            raise FileNotFoundError(f"cannot write {path}: MP4 needs ffmpeg, which is not on PATH "
                                    f"(install ffmpeg or `pip install imageio-ffmpeg`, or save a .gif)")
        writer = FFMpegWriter(fps=fps, codec="h264")  # matplotlib adds -pix_fmt yuv420p
    else:
        writer = PillowWriter(fps=fps)
    if dpi is None:
        dpi = anim._fig.dpi
    callback = None if progress is None else (lambda i, n: progress(i + 1, n))
    import matplotlib

    from ..io._atomic import atomic_path

    with atomic_path(path) as tmp, style.mpl_style(), \
            matplotlib.rc_context({"animation.ffmpeg_path": ffmpeg or "ffmpeg"}):
        tmp = os.fspath(tmp)
        if ext == ".gif" and hasattr(anim, "_kinedyn_update"):
            _save_gif_blitted(anim, tmp, fps, dpi, progress)
        else:
            anim.save(tmp, writer=writer, dpi=dpi, progress_callback=callback)
    return path


def _save_gif_blitted(anim, path, fps, dpi, progress):
    """GIF of one of our animations: the still background (axes, panes, ticks, base, reference)
    is rendered once and each frame draws only the moving artists over a copy of it.

    About ten times faster than redrawing the whole 3-D figure per frame as
    ``Animation.save`` does; the view and limits never change, so the pictures are the same
    (the moving artists are drawn back to front: trail, links, joints, tool).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    from ._palette import Palette

    fig = anim._fig
    update = anim._kinedyn_update
    anim._draw_was_started = True  # rendered here, not by Animation.save: no "deleted" warning
    total = anim.kinedyn_frames
    old_canvas, old_dpi = fig.canvas, fig.dpi
    moving = update(0)
    canvas = FigureCanvasAgg(fig)
    try:
        fig.set_dpi(dpi)
        for a in moving:
            a.set_animated(True)
        canvas.draw()
        background = canvas.copy_from_bbox(fig.bbox)

        def render(f):
            artists = update(f)
            canvas.restore_region(background)
            for a in artists:
                fig.draw_artist(a)
            return np.asarray(canvas.buffer_rgba()).copy()  # RGBA, opaque: the palette reads it fast

        # One palette for every frame, from the first and last: 255 exact colours (see _palette) and
        # index 255 "see-through". A frame stores only what changed: the pixels equal to the frame
        # before are see-through, which the viewer shows as the frame before (disposal 1, "keep").
        # The long runs that leaves compress to a sixth of full frames, with the same pictures.
        palette = Palette(np.concatenate([render(0), render(total - 1)]), size=255)
        flat = palette.flat()
        images, before = [], None
        for f in range(total):
            idx = palette.indices(render(f))
            frame = idx if before is None else np.where(idx == before, np.uint8(_CLEAR), idx)
            before = idx
            im = Image.fromarray(frame, "P")
            im.putpalette(flat)
            images.append(im)
            if progress is not None:
                progress(f + 1, total)
        images[0].save(path, format="GIF", save_all=True, append_images=images[1:],
                       duration=round(1000.0 / fps), loop=0, optimize=False, transparency=_CLEAR,
                       disposal=1)
    finally:
        for a in moving:
            a.set_animated(False)
        fig.set_dpi(old_dpi)
        fig.set_canvas(old_canvas)
        update(0)
