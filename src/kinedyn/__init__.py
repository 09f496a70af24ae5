"""kinedyn: kinematics, dynamics and trajectory analysis of robot arms.

``import kinedyn`` is light: numpy only. Plotting (``kinedyn.viz``), symbolic work and the report
are imported where they are used.
"""

from .kinematics import (
    IKSolutions,
    fk,
    fk_frames,
    forward_kinematics,
    ik,
    jacobian,
    manipulability,
    singularity_measure,
)
from .model import Frame, Inertial, Link, ModelError, Robot, planar_2r, puma560, rrr, wrap_angle

__version__ = "0.1.0"


def load_robot(path):
    """Read a robot description from a TOML file (see docs/conventions.md for the schema)."""
    from .io.config import load_robot as _load

    return _load(path)


def save_robot(robot, path):
    """Write a robot description to a TOML file that :func:`load_robot` reads back exactly."""
    from .io.config import save_robot as _save

    return _save(robot, path)


__all__ = [
    "Frame",
    "IKSolutions",
    "Inertial",
    "Link",
    "ModelError",
    "Robot",
    "__version__",
    "fk",
    "fk_frames",
    "forward_kinematics",
    "ik",
    "jacobian",
    "load_robot",
    "manipulability",
    "planar_2r",
    "puma560",
    "rrr",
    "save_robot",
    "singularity_measure",
    "wrap_angle",
]
