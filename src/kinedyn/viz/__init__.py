"""Figures and animations of an arm and its motion: matplotlib for static images and GIF/MP4,
plotly for the interactive HTML report.

``import kinedyn`` never imports this package; importing it is light too (matplotlib and plotly
load when a function first needs them). Every static function takes ``ax=None`` or ``fig=None``,
returns the matplotlib Figure and never calls pyplot's ``show``: it works headless (Agg) and in
Jupyter, where a figure shows once when the cell that made it ends, whether the cell ends with it or
with ``;`` (:mod:`kinedyn.viz._notebook`); for an animation use
``IPython.display.HTML(anim.to_jshtml())``. The plotly views show offline in Jupyter (plotly.js inline
in the first) and stay in ``jupyter nbconvert --to html`` (:mod:`kinedyn.viz._plotly_view`).

Static (matplotlib)
    plot_arm, plot_arms_side_by_side, plot_branches, plot_joints, plot_torques, plot_power, plot_workspace, save_figure
Animations (matplotlib, GIF via Pillow, MP4 via ffmpeg when installed)
    animate, animate_side_by_side, save_animation
Interactive (plotly)
    arm_figure_3d (arm_figure_dict: the same as a plain dict), side_by_side_figure_dict, line_figure,
    html_fragment, plotlyjs_script, plotlyjs_gzip_script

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
    plotlyjs_gzip_script,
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
    "plotlyjs_gzip_script",
    "plotlyjs_script",
    "save_animation",
    "save_figure",
    "side_by_side_figure_dict",
    "style",
]
