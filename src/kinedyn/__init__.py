"""kinedyn: kinematics, dynamics and trajectory analysis of robot arms.

``import kinedyn`` is light: numpy only. Plotting (``kinedyn.viz``), symbolic work (``kinedyn.symbolic``),
file formats (``kinedyn.io``) and the report (``kinedyn.report``) are imported where they are used.

The names below are the everyday API; the sub-packages hold the rest:
``kinedyn.kinematics``, ``kinedyn.dynamics``, ``kinedyn.trajectory``, ``kinedyn.io``, ``kinedyn.viz``.
"""

import importlib
from typing import TYPE_CHECKING

from .errors import InfeasibleError, InputError, KinedynError, WorkLimitError

# The public names load on first use (PEP 562), so that `import kinedyn` and `kinedyn --help` stay fast.
_LAZY = {
    "dynamics": None, "kinematics": None, "planning": None, "trajectory": None,
    "io": None, "sizing": None, "transforms": None, "viz": None,  # `kd.viz.plot_arm` without its own import
    **dict.fromkeys(("coriolis_matrix", "forward_dynamics", "gravity_torque", "kinetic_energy",
                     "mass_matrix", "potential_energy", "rnea", "simulate", "torque_components"), "dynamics"),
    **dict.fromkeys(("IKGeometry", "IKSolutions", "fk", "fk_frames", "ik", "ik_geometry",
                     "jacobian", "manipulability", "singularity_measure"), "kinematics"),
    **dict.fromkeys(("Frame", "Inertial", "Link", "ModelError", "Robot", "kr6_r900", "panda", "planar_2r",
                     "puma560", "rrr", "ur10e", "ur5e", "wrap_angle"), "model"),
    **dict.fromkeys(("cartesian_arc", "cartesian_line", "cubic", "quintic", "spline", "trapezoidal"), "trajectory"),
    **dict.fromkeys(("Plan", "plan", "plan_circle", "plan_line", "plan_study"), "planning"),
    "lagrange": "symbolic",  # sympy loads on first use
}


def __getattr__(name):
    if name not in _LAZY:
        raise AttributeError(f"module 'kinedyn' has no attribute {name!r}")
    module = importlib.import_module(f".{_LAZY[name] or name}", __name__)
    value = module if _LAZY[name] is None else getattr(module, name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY))


if TYPE_CHECKING:  # for type checkers and editors: the same names, imported eagerly
    from . import dynamics, kinematics, planning, trajectory  # noqa: F401
    from .dynamics import (  # noqa: F401
        coriolis_matrix,
        forward_dynamics,
        gravity_torque,
        kinetic_energy,
        mass_matrix,
        potential_energy,
        rnea,
        simulate,
        torque_components,
    )
    from .kinematics import (  # noqa: F401
        IKGeometry,
        IKSolutions,
        fk,
        fk_frames,
        ik,
        ik_geometry,
        jacobian,
        manipulability,
        singularity_measure,
    )
    from .model import (  # noqa: F401
        Frame,
        Inertial,
        Link,
        ModelError,
        Robot,
        kr6_r900,
        panda,
        planar_2r,
        puma560,
        rrr,
        ur5e,
        ur10e,
        wrap_angle,
    )
    from .planning import Plan, plan, plan_circle, plan_line, plan_study  # noqa: F401
    from .symbolic import lagrange  # noqa: F401
    from .trajectory import cartesian_arc, cartesian_line, cubic, quintic, spline, trapezoidal  # noqa: F401

__version__ = "0.1.0"


def load_robot(path, tip=None):
    """Read a robot description from a TOML file (schema in docs/conventions.md and ``kinedyn init``),
    or the serial chain of a ``.urdf`` file, ending at the link ``tip`` (default: the only leaf).

    The :class:`Robot` is in SI units (m, kg, angles in rad) whatever ``angle_unit`` the file is written in."""
    from .io.config import load_robot as _load

    return _load(path, tip=tip)


def save_robot(robot, path):
    """Write a robot description to a TOML file that :func:`load_robot` reads back exactly (SI units,
    ``angle_unit = "rad"``)."""
    from .io.robot_write import save_robot as _save

    return _save(robot, path)


__all__ = [
    "Frame",
    "IKGeometry",
    "IKSolutions",
    "InfeasibleError",
    "Inertial",
    "InputError",
    "KinedynError",
    "Link",
    "ModelError",
    "Plan",
    "Robot",
    "WorkLimitError",
    "__version__",
    "cartesian_arc",
    "cartesian_line",
    "coriolis_matrix",
    "cubic",
    "dynamics",
    "fk",
    "fk_frames",
    "forward_dynamics",
    "gravity_torque",
    "ik",
    "ik_geometry",
    "jacobian",
    "kinematics",
    "kinetic_energy",
    "lagrange",
    "load_robot",
    "manipulability",
    "mass_matrix",
    "plan",
    "plan_circle",
    "plan_line",
    "plan_study",
    "planar_2r",
    "planning",
    "potential_energy",
    "puma560",
    "kr6_r900",
    "panda",
    "ur5e",
    "ur10e",
    "quintic",
    "rnea",
    "rrr",
    "save_robot",
    "simulate",
    "singularity_measure",
    "spline",
    "torque_components",
    "trajectory",
    "trapezoidal",
    "wrap_angle",
]
