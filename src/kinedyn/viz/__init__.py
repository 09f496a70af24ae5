"""Figures and animations of an arm and its motion: matplotlib for static images and GIF/MP4,
plotly for the interactive HTML report.

``import kinedyn`` never imports this package; importing it is light too (matplotlib and plotly
load when a function first needs them). Every static function takes ``ax=None`` or ``fig=None``,
returns the matplotlib Figure and never calls pyplot's ``show``: it works headless (Agg) and in
Jupyter (a returned Figure displays itself; for an animation use
``IPython.display.HTML(anim.to_jshtml())``).

Static (matplotlib)
    plot_arm, plot_arms_side_by_side, plot_branches, plot_joints, plot_torques, plot_power, plot_workspace, save_figure
Animations (matplotlib, GIF via Pillow, MP4 via ffmpeg when installed)
    animate, animate_side_by_side, save_animation
Interactive (plotly)
    arm_figure_3d (arm_figure_dict: the same as a plain dict), side_by_side_figure_dict, line_figure,
    html_fragment, plotlyjs_script

Colours, fonts and sizes shared by all of them live in :mod:`kinedyn.viz.style`.
"""

from . import style
from .animation import animate, animate_side_by_side, save_animation
from .arm import plot_arm, plot_arms_side_by_side, plot_branches
from .figure import save_figure
from .interactive import (
    arm_figure_3d,
    arm_figure_dict,
    html_fragment,
    line_figure,
    plotlyjs_script,
    side_by_side_figure_dict,
)
from .static import plot_joints, plot_power, plot_torques
from .workspace import plot_workspace

__all__ = [
    "animate",
    "animate_side_by_side",
    "arm_figure_3d",
    "arm_figure_dict",
    "html_fragment",
    "line_figure",
    "plot_arm",
    "plot_arms_side_by_side",
    "plot_branches",
    "plot_joints",
    "plot_power",
    "plot_torques",
    "plot_workspace",
    "plotlyjs_script",
    "save_animation",
    "save_figure",
    "side_by_side_figure_dict",
    "style",
]
