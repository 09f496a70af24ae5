"""One joint and the link it moves: DH parameters, joint type, limits and inertial data."""

from __future__ import annotations

import math
import warnings
from dataclasses import InitVar, dataclass, field

import numpy as np

from ._keyed import Keyed, exact
from ._validate import ModelError, finite_array, finite_float, name_text, readonly
from .frame import Frame

JOINT_TYPES = ("revolute", "prismatic")
INERTIA_MODELS = ("isotropic", "rod", "cylinder", "tensor")

_JOINT_ALIASES = {"r": "revolute", "revolute": "revolute", "p": "prismatic", "prismatic": "prismatic"}


def bar_inertia(mass: float, length: float, model: str, radius: float = 0.0) -> np.ndarray:
    """Inertia tensor (3, 3) about the centre of a uniform bar whose axis is local x.

    ``model`` is "rod" (slender: m L^2/12 across, nothing along), "isotropic" (m L^2/12 on every
    axis, the original report's choice) or "cylinder" (m (3 r^2 + L^2)/12 across, m r^2/2 along).
    """
    across = mass * length**2 / 12.0
    if model == "rod":
        return np.diag([0.0, across, across])
    if model == "isotropic":
        return np.diag([across, across, across])
    if model == "cylinder":
        across = mass * (3.0 * radius**2 + length**2) / 12.0
        return np.diag([mass * radius**2 / 2.0, across, across])
    raise ModelError(f"unknown inertia model {model!r}; expected one of {INERTIA_MODELS}")


def _align_x_to(direction: np.ndarray) -> np.ndarray:
    """A rotation (3, 3) whose first column is the unit vector ``direction``."""
    x = direction / np.linalg.norm(direction)
    helper = np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    y = np.cross(helper, x)
    y /= np.linalg.norm(y)
    z = np.cross(x, y)
    return np.column_stack([x, y, z])


@dataclass(frozen=True, eq=False, repr=False)
class Inertial(Keyed):
    """Mass properties of one link, expressed in that link's frame.

    Parameters
    ----------
    mass : float
        Mass in kg, >= 0.
    com : array_like, shape (3,)
        Centre of mass in the link's frame, m.
    inertia : array_like, shape (3, 3)
        Inertia tensor about the centre of mass, axes of the link's frame, kg m^2. Symmetric and
        positive semi-definite; one that breaks the triangle inequality gives a warning only.
    model : str
        How the tensor was obtained: "tensor" (given), or a shorthand "isotropic", "rod",
        "cylinder" (see :meth:`from_spec`). Kept so that a saved file says what the user wrote.
    radius : float
        The cylinder radius when ``model == "cylinder"``.
    """

    mass: float
    com: np.ndarray
    inertia: np.ndarray
    model: str = "tensor"
    radius: float = 0.0
    where: InitVar[str] = "inertial"

    def __post_init__(self, where):
        m = finite_float(self.mass, f"{where}: mass")
        if m < 0:
            raise ModelError(f"{where}: mass must be >= 0, got {m:g}")
        object.__setattr__(self, "mass", m)
        object.__setattr__(self, "com", finite_array(self.com, (3,), f"{where}: com"))
        inertia = finite_array(self.inertia, (3, 3), f"{where}: inertia")
        if not np.allclose(inertia, inertia.T, rtol=1e-12, atol=1e-15):
            raise ModelError(f"{where}: inertia must be symmetric, got {inertia.tolist()}")
        eig = np.linalg.eigvalsh(0.5 * (inertia + inertia.T))
        scale = max(float(np.max(np.abs(eig))), 1e-300)
        if eig[0] < -1e-12 * scale:
            raise ModelError(
                f"{where}: inertia must be positive semi-definite, smallest eigenvalue {eig[0]:.6g}"
            )
        tol = 1e-9 * scale
        if eig[0] + eig[1] < eig[2] - tol:
            warnings.warn(
                f"{where}: inertia principal moments {eig.round(12).tolist()} break the triangle "
                "inequality (no real body has them); kept as given",
                stacklevel=3,
            )
        object.__setattr__(self, "inertia", inertia)
        if self.model not in INERTIA_MODELS:
            raise ModelError(f"{where}: inertia model must be one of {INERTIA_MODELS}, got {self.model!r}")
        object.__setattr__(self, "radius", finite_float(self.radius, f"{where}: cylinder radius"))

    @classmethod
    def from_spec(cls, mass, com, spec="isotropic", *, where: str = "inertial") -> Inertial:
        """Build mass properties from a shorthand or a full tensor.

        ``spec`` is "isotropic", "rod", ``{"cylinder": radius}`` or a 3x3 tensor about the com.
        The shorthands describe a uniform bar from the link frame's origin to twice ``com``
        (so its length is ``2 |com|``), as explained in docs/conventions.md.
        """
        m = finite_float(mass, f"{where}: mass")
        if m < 0:
            raise ModelError(f"{where}: mass must be >= 0, got {m:g}")
        c = finite_array(com, (3,), f"{where}: com")
        if isinstance(spec, str) or isinstance(spec, dict):
            if isinstance(spec, dict):
                if set(spec) != {"cylinder"}:
                    raise ModelError(
                        f"{where}: inertia table must be {{cylinder = radius}}, got keys {sorted(spec)}"
                    )
                model = "cylinder"
                radius = finite_float(spec["cylinder"], f"{where}: inertia.cylinder")
                if radius < 0:
                    raise ModelError(f"{where}: inertia.cylinder radius must be >= 0, got {radius:g}")
            else:
                model, radius = spec, 0.0
                if model not in ("isotropic", "rod"):
                    raise ModelError(
                        f"{where}: inertia must be 'isotropic', 'rod', {{cylinder = r}} or a 3x3 "
                        f"tensor, got {spec!r}"
                    )
            length = 2.0 * float(np.linalg.norm(c))
            if length == 0.0 and m > 0 and model in ("isotropic", "rod"):
                warnings.warn(f"{where}: inertia = {model!r} with com = [0, 0, 0] is a bar of length 0 (2 |com|), "
                              "so the link is a point mass with no inertia; give a 3x3 tensor or {cylinder = r}",
                              UserWarning, stacklevel=2)
            local = bar_inertia(m, length, model, radius)
            if length > 0:
                R = _align_x_to(c)
                tensor = R @ local @ R.T
            else:
                tensor = local
            # Exact symmetry (rounding in R @ I @ R.T can leave 1e-18 asymmetries).
            tensor = 0.5 * (tensor + tensor.T)
            return cls(m, c, tensor, model, radius, where=where)
        return cls(m, c, spec, "tensor", 0.0, where=where)

    @property
    def spec(self):
        """The shorthand this was built from: a string, ``{"cylinder": r}`` or the tensor as lists."""
        if self.model in ("isotropic", "rod"):
            return self.model
        if self.model == "cylinder":
            return {"cylinder": self.radius}
        return self.inertia.tolist()

    def _key(self):
        return (self.mass, exact(self.com), exact(self.inertia), self.model, self.radius)


@dataclass(frozen=True, eq=False, repr=False)
class Link(Keyed):
    """One row of a DH table: the joint and the link it moves.

    With modified (Craig) DH, row i is ``Rx(alpha) Tx(a) Rz(theta) Tz(d)`` (alpha, a belong to the
    previous axis); with standard DH it is ``Rz(theta) Tz(d) Tx(a) Rx(alpha)``. The joint variable
    ``q`` enters, with ``offset`` and ``direction``, as the DH joint variable: a revolute joint has
    theta = theta + offset + direction * q, a prismatic one d = d + offset + direction * q.

    Parameters
    ----------
    alpha, a, d, theta, offset : float
        DH parameters (rad, m). DH lengths may be negative (the PUMA 560's table has some).
    joint : {"revolute", "prismatic"}
        Joint type ("R" and "P" are accepted).
    direction : {1, -1}
        +1 (default): positive q turns right-handed about (slides along) the DH z axis. -1: the
        joint turns the other way (Kinova arms; a URDF ``<axis xyz="0 0 -1"/>``). q, its limits,
        velocities and torques are then the joint's own (tau = direction * tau about z).
    limits : (float, float) or None
        Joint limits (rad or m), lower <= upper.
    inertial : Inertial or None
        Mass properties in this link's frame; needed only for dynamics.
    viscous, coulomb : float
        Joint friction, N m s/rad (N s/m) and N m (N); >= 0. Off by default. Both are joint side
        (a motor-side viscous coefficient B appears here as B * gear_ratio**2).
    coulomb_negative : float or None
        Coulomb friction while the joint moves in the negative direction, when it differs from
        ``coulomb`` (real drive data often does); None: the same. Friction is then ``coulomb`` for
        qd > 0, ``-coulomb_negative`` for qd < 0 and 0 at rest.
    motor_inertia, gear_ratio : float
        Rotor inertia (kg m^2, motor side) and gear ratio; the reflected inertia
        ``motor_inertia * gear_ratio**2`` adds to the joint's diagonal of M(q).
    velocity_limit, effort_limit : float or None
        The joint's rated speed (rad/s, m/s) and torque (N m, N), > 0, or None (unknown): carried
        from and to URDF ``<limit velocity= effort=>`` and shown by ``kinedyn robot``.
    joint_name : str
        The joint's own name, where it has one apart from the link's (a URDF ``<joint name=>``, kept
        by the import and written back by the URDF export and the TOML writer); "" (default): none,
        the export calls it ``joint_i``.
    frame : Frame or None
        Where the link's own frame (the one ``name`` names: a URDF link frame, which need not be the
        DH frame) sits in its *joint frame* (z along the joint axis, origin on it; for modified DH the
        link's DH frame; see :mod:`kinedyn.model.chain`), as a :class:`kinedyn.model.Frame`. Kept by
        the URDF import and written back by the URDF export (the link is exported at this frame, so a
        URDF link keeps its name and its pose) and the TOML writer; None (default): the joint frame
        itself. A revolute joint's frame has its origin on the joint axis (x = y = 0 in the joint
        frame, to 1e-9 m), as URDF puts a joint at its child link's origin. Kinematics and dynamics
        do not use it.
    parent : str
        The fixed link the joint is mounted on, where it is not the previous link itself (a URDF joint's
        parent link when that is a link on a fixed joint between the previous link and this one: UR's
        ``base_link_inertia`` under the shoulder joint): a name among the robot's ``fixed_links`` that hangs
        (through fixed links only) from the previous link, or from the world for link 1. Kept by the URDF
        import and written back by the URDF export (the joint's parent, its origin taken from that link)
        and the TOML writer; "" (default): the previous link (the world for link 1). Kinematics and
        dynamics do not use it.
    """

    alpha: float = 0.0
    a: float = 0.0
    d: float = 0.0
    offset: float = 0.0
    joint: str = "revolute"
    limits: tuple[float, float] | None = None
    inertial: Inertial | None = None
    theta: float = 0.0
    viscous: float = 0.0
    coulomb: float = 0.0
    motor_inertia: float = 0.0
    gear_ratio: float = 1.0
    name: str = field(default="")
    coulomb_negative: float | None = None
    direction: int = 1
    velocity_limit: float | None = None
    effort_limit: float | None = None
    joint_name: str = ""
    frame: Frame | None = None
    parent: str = ""

    def __post_init__(self):
        name_text(self.name, "link name")
        for key in ("joint_name", "parent"):
            if not isinstance(getattr(self, key), str):
                raise ModelError(f"{self.name or 'link'}: {key} must be a string, got {getattr(self, key)!r}")
            name_text(getattr(self, key), f"{self.name or 'link'}: {key}")
        where = self.name or "link"
        for key in ("alpha", "a", "d", "offset", "theta", "viscous", "coulomb", "motor_inertia",
                    "gear_ratio"):
            object.__setattr__(self, key, finite_float(getattr(self, key), f"{where}: {key}"))
        for key in ("viscous", "coulomb", "motor_inertia"):
            if getattr(self, key) < 0:
                raise ModelError(f"{where}: {key} must be >= 0, got {getattr(self, key):g}")
        if self.coulomb_negative is not None:
            c = finite_float(self.coulomb_negative, f"{where}: coulomb (negative direction)")
            if c < 0:
                raise ModelError(f"{where}: coulomb for the negative direction must be >= 0, got {c:g}")
            object.__setattr__(self, "coulomb_negative", None if c == self.coulomb else c)
        if self.gear_ratio == 0:
            raise ModelError(f"{where}: gear_ratio must be non-zero")
        joint = _JOINT_ALIASES.get(str(self.joint).lower()) if isinstance(self.joint, str) else None
        if joint is None:
            raise ModelError(f"{where}: joint must be 'revolute' or 'prismatic', got {self.joint!r}")
        object.__setattr__(self, "joint", joint)
        direction = self.direction
        if isinstance(direction, bool) or not isinstance(direction, (int, float, np.integer, np.floating)) \
                or direction not in (1, -1):
            raise ModelError(f"{where}: direction must be 1 or -1 (the joint turns the other way), "
                             f"got {direction!r}")
        object.__setattr__(self, "direction", int(direction))
        for key, label in (("velocity_limit", "velocity limit"), ("effort_limit", "effort limit")):
            v = getattr(self, key)
            if v is not None:
                v = finite_float(v, f"{where}: {key}")
                if v <= 0:
                    raise ModelError(f"{where}: {key} (the {label}) must be > 0, got {v:g}")
                object.__setattr__(self, key, v)
        if self.limits is not None:
            lim = self.limits
            if not hasattr(lim, "__len__") or len(lim) != 2:
                raise ModelError(f"{where}: limits must be [lower, upper], got {lim!r}")
            lo = finite_float(lim[0], f"{where}: limits[0]")
            hi = finite_float(lim[1], f"{where}: limits[1]")
            if lo > hi:
                raise ModelError(f"{where}: limits must be ordered lower <= upper, got [{lo:g}, {hi:g}]")
            object.__setattr__(self, "limits", (lo, hi))
        if self.inertial is not None and not isinstance(self.inertial, Inertial):
            raise ModelError(f"{where}: inertial must be an Inertial, got {type(self.inertial).__name__}")
        if self.frame is not None:
            if not isinstance(self.frame, Frame):
                raise ModelError(f"{where}: frame must be a Frame, got {type(self.frame).__name__}")
            if self.frame.is_identity:  # the joint frame itself
                object.__setattr__(self, "frame", None)
                return
            x, y = self.frame.matrix[:2, 3]
            if self.joint == "revolute" and max(abs(x), abs(y)) > 1e-9:
                raise ModelError(f"{where}: frame: its origin must lie on the joint axis (x = y = 0 in the joint "
                                 f"frame), got x = {x:.6g}, y = {y:.6g} m")

    @property
    def coulomb_pair(self) -> tuple[float, float]:
        """Coulomb friction (negative direction, positive direction), N m (N)."""
        neg = self.coulomb if self.coulomb_negative is None else self.coulomb_negative
        return (neg, self.coulomb)

    @property
    def is_revolute(self) -> bool:
        return self.joint == "revolute"

    @property
    def mass(self) -> float | None:
        return None if self.inertial is None else self.inertial.mass

    def replace(self, **changes) -> Link:
        """A copy with some fields changed (the link itself never changes)."""
        import dataclasses

        return dataclasses.replace(self, **changes)

    def _key(self):
        return (self.alpha, self.a, self.d, self.offset, self.joint, self.limits, self.inertial,
                self.theta, self.viscous, self.coulomb, self.motor_inertia, self.gear_ratio, self.name,
                self.coulomb_negative, self.direction, self.velocity_limit, self.effort_limit, self.joint_name,
                self.frame, self.parent)


#: An angle this close (rad, some 20 ulps of pi) above -pi is -pi to the rounding, and :func:`wrap_angle` gives
#: it as pi: a half turn reads pi whichever side the arithmetic put it (-pi + 4e-16 or pi + 4e-16), as the IK's
#: angle rule reads it (``kinematics.inverse_result.ROUNDING``, the same number; docs/conventions.md, "Angles").
HALF_TURN_ROUNDING = 1e-14


def wrap_angle(x):
    """Angles wrapped to (-pi, pi], as the IK gives them: :func:`wrap_inplace` on a copy, then an angle within
    :data:`HALF_TURN_ROUNDING` (1e-14) above -pi, -pi itself included, taken as pi (a half turn reads pi); so
    the result is in (-pi + 1e-14, pi], the angle rule's for a joint without limits (docs/conventions.md, "Angles").

    x : array_like, any shape (finite), rad. Returns an ndarray of the same shape (a float for a scalar)."""
    x = np.array(x, dtype=float)
    out = wrap_inplace(x.reshape(-1))
    out[out <= -math.pi + HALF_TURN_ROUNDING] = math.pi
    out = out.reshape(x.shape)
    return out if out.ndim else out[()]


def wrap_inplace(x: np.ndarray) -> np.ndarray:
    """Wrap angles to (-pi, pi] in place (finite input); the one implementation of this wrap
    (the closed forms' scalar ``math.remainder`` path gives the same bits, tests/test_ik_limits.py)."""
    two_pi = 2.0 * math.pi
    k = np.multiply(x, 1.0 / two_pi)
    k -= 0.5
    np.ceil(k, out=k)   # the turns to take off: x - 2 pi k in (-pi, pi] (np.rint is 4x slower)
    k *= two_pi
    x -= k
    # Rounding can leave -pi (or a hair outside); both ends map into (-pi, pi].
    low = x <= -math.pi
    if low.any():
        x[low] += two_pi
    high = x > math.pi
    if high.any():
        x[high] -= two_pi
    return x


__all__ = ["Inertial", "Link", "bar_inertia", "wrap_angle", "readonly"]
