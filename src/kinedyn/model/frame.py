"""A fixed transform (a robot's tool or base, a link's own frame), remembering how it was written."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..transforms import dh_matrix, matrix_to_rpy, xyz_rpy_to_matrix
from ._keyed import Keyed, _short, exact
from ._validate import ModelError, finite_array, finite_float, name_text, readonly


@dataclass(frozen=True, eq=False, repr=False)
class Frame(Keyed):
    """A fixed transform (the tool or the base), remembering how it was written.

    Build it with :meth:`from_dh`, :meth:`from_xyz_rpy` or :meth:`from_matrix`; ``.matrix`` is
    the (4, 4) pose.
    """

    kind: str
    values: tuple
    matrix: np.ndarray = dataclasses.field(repr=False)  # in the repr only where it is how it was written

    def __repr__(self) -> str:
        if self.kind == "matrix":
            return f"Frame.from_matrix({_short(self.matrix)})"
        if self.kind == "identity":
            return "Frame.identity()"
        return super().__repr__()

    @classmethod
    def identity(cls) -> Frame:
        """No transform (kind "identity")."""
        return cls("identity", (), readonly(np.eye(4)))

    @classmethod
    def from_dh(cls, alpha=0.0, a=0.0, theta=0.0, d=0.0, convention="mdh", where="tool") -> Frame:
        """One more DH row: MDH ``Rx(alpha) Tx(a) Rz(theta) Tz(d)`` (or standard DH); angles in rad, lengths in m."""
        vals = tuple(finite_float(v, f"{where}: {k}") for k, v in
                     zip(("alpha", "a", "theta", "d"), (alpha, a, theta, d), strict=True))
        return cls("dh", vals + (convention,), readonly(dh_matrix(*vals, convention=convention)))

    @classmethod
    def from_xyz_rpy(cls, xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0), where="tool") -> Frame:
        """Translation ``xyz`` (3,) in m and URDF roll-pitch-yaw ``rpy`` (3,) in rad,
        ``R = Rz(yaw) Ry(pitch) Rx(roll)``."""
        p = finite_array(xyz, (3,), f"{where}: xyz")
        r = finite_array(rpy, (3,), f"{where}: rpy")
        return cls("xyz", (tuple(p.tolist()), tuple(r.tolist())), readonly(xyz_rpy_to_matrix(p, r)))

    @classmethod
    def from_matrix(cls, T, where="tool") -> Frame:
        """A rigid transform given as a (4, 4) matrix (checked to be a rotation and translation)."""
        T = finite_array(T, (4, 4), where)
        R = T[:3, :3]
        if not (np.allclose(R @ R.T, np.eye(3), atol=1e-9) and np.linalg.det(R) > 0
                and np.allclose(T[3], [0, 0, 0, 1])):
            raise ModelError(f"{where}: matrix must be a rigid transform (rotation + translation)")
        return cls("matrix", (), T)

    def as_xyz_rpy(self) -> tuple[list[float], list[float]]:
        if self.kind == "identity":
            return [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        if self.kind == "xyz":
            return list(self.values[0]), list(self.values[1])
        return self.matrix[:3, 3].tolist(), matrix_to_rpy(self.matrix[:3, :3]).tolist()

    @property
    def is_identity(self) -> bool:
        return bool(np.array_equal(self.matrix, np.eye(4)))

    def _key(self):
        return (self.kind, self.values, exact(self.matrix))


def _as_frame(value, where: str) -> Frame:
    if value is None:
        return Frame.identity()
    if isinstance(value, Frame):
        return value
    return Frame.from_matrix(value, where=where)


@dataclass(frozen=True, eq=False, repr=False)
class FixedLink(Keyed):
    """A named frame fixed to the arm (a URDF link on a fixed joint: ``flange``, ``base_link_inertia``,
    ``ft_frame``, a camera frame), kept by the URDF import and written back by the URDF export and the TOML
    writer (``[[fixed_link]]``). Kinematics and dynamics do not use it (its mass, if the file gave one, is in
    the link it is fixed to).

    Parameters
    ----------
    name : str
        Its name, distinct from the robot's links, world and tool names.
    parent : str
        What it is fixed to: the robot's ``world_name`` (or ``"world"``), a link's ``name``, the
        ``tool_name`` (or ``"tool"``), or a fixed link listed before it.
    frame : Frame
        Its pose in the parent's frame (a link's own frame: see :class:`kinedyn.model.Link`).
    joint_name : str
        The name of the fixed joint that holds it ("" : none, the export calls it ``NAME_joint``).
    """

    name: str
    parent: str
    frame: Frame
    joint_name: str = ""

    def __post_init__(self):
        for key in ("name", "parent", "joint_name"):
            if not isinstance(getattr(self, key), str):
                raise ModelError(f"fixed link: {key} must be a string, got {getattr(self, key)!r}")
            name_text(getattr(self, key), f"fixed link {self.name!r}: {key}")
        if not self.name or not self.parent:
            raise ModelError(f"fixed link {self.name!r}: needs a name and a parent")
        if not isinstance(self.frame, Frame):
            raise ModelError(f"fixed link {self.name!r}: frame must be a Frame, got {type(self.frame).__name__}")

    def _key(self):
        return (self.name, self.parent, self.frame, self.joint_name)
