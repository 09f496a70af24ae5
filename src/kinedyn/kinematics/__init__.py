"""Forward and inverse kinematics, Jacobians and singularity measures (batched)."""

from .forward import fk, fk_frames, forward_kinematics, tool_position
from .inverse import IKSolutions, ik, nearest_turn
from .jacobian import jacobian, manipulability, singular_values, singularity_measure

__all__ = ["IKSolutions", "fk", "fk_frames", "forward_kinematics", "ik", "jacobian",
           "manipulability", "nearest_turn", "singular_values", "singularity_measure", "tool_position"]
