"""Robot descriptions: data only, frozen, validated on construction."""

from ._validate import ModelError
from .frame import FixedLink
from .link import INERTIA_MODELS, JOINT_TYPES, Inertial, Link, bar_inertia, wrap_angle
from .presets import kr6_r900, panda, planar_2r, puma560, rrr, ur5e, ur10e
from .robot import CONVENTIONS, Frame, Robot
from .source import RobotSource

__all__ = ["CONVENTIONS", "INERTIA_MODELS", "JOINT_TYPES", "FixedLink", "Frame", "Inertial", "Link",
           "ModelError", "Robot", "RobotSource",
           "bar_inertia", "kr6_r900", "panda", "planar_2r", "puma560", "rrr", "ur5e",
           "ur10e", "wrap_angle"]
