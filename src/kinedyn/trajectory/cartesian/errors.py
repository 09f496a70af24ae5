"""What a Cartesian path reports: :class:`PathError` when it cannot be followed, :class:`PathWarning`
for a near-singular passage of one that can."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ...errors import InfeasibleError


@dataclass(frozen=True)
class JointValue:
    """A joint value a :class:`PathError` gives (a position, a range ``(lo, hi)`` such as its limits, or a
    rate with ``order`` 1), SI: rad for a ``revolute`` joint, else m. :meth:`text` says it in either unit."""

    value: float | tuple
    revolute: bool = True
    order: int = 0
    digits: int = 6

    def text(self, deg: bool = False) -> str:
        """``-3.14159 rad``, ``[-180, 180] deg``, ``1.3 rad/s``: degrees for a revolute joint with ``deg``."""
        unit = ("deg" if deg else "rad") if self.revolute else "m"
        unit += ("", "/s", "/s^2")[self.order]
        k = 180.0 / np.pi if deg and self.revolute else 1.0

        def num(x):  # significant digits, without an exponent for an everyday size (51570, not 5.157e+04)
            text = f"{float(x) * k + 0.0:.{self.digits}g}"
            y = float(text)
            if "e" in text and 1e-4 <= abs(y) < 1e15:
                text = f"{y:.{max(self.digits - 1 - math.floor(math.log10(abs(y))), 0)}f}"
            return text

        if isinstance(self.value, tuple):
            return f"[{', '.join(num(x) for x in self.value)}] {unit}"
        return f"{num(self.value)} {unit}"


class PathError(InfeasibleError, ValueError):
    """A Cartesian path that cannot be followed: it leaves the workspace, the chosen IK branch
    or crosses a singularity. ``time`` (s), ``position`` (3,) and ``reason`` say where and why.

    ``reason`` is a short phrase: "leaves the workspace", "loses IK branch <label>", "crosses a
    singularity", "passes through the waist axis", "passes near the waist axis" (q1 would turn
    by more than 0.5 rad between check samples), "passes near a singularity" (followed, but a joint turns
    by more than 0.5 rad, and 50 times its median step, between two of the 2001 check samples, by a
    singular point: within 1e-3 of the reach in the task Jacobian's smallest singular value), "branch
    jump" (such a step with no singular point near: the solution followed switched), "leaves the joint limits" (no
    whole-turn shift of a joint's path fits inside its limits) or, on a numerically continued path
    (:mod:`.numeric`), "pose not held" (a 5-joint arm asked for an orientation that does not go with
    the position).

    A message that gives joint values has them as ``values`` (:class:`JointValue`, SI) and ``template`` its
    text with ``{0}``, ``{1}``, ... where they go (and no other braces); ``str()`` says them in rad (m), and
    :meth:`shown` returns the same error in degrees, as a caller that took degrees says it.
    """

    def __init__(self, message, time=None, position=None, reason=None, values=(), deg=False):
        self.template = message
        self.values = tuple(values)
        super().__init__(message.format(*(v.text(deg) for v in self.values)) if self.values else message)
        self.time = time
        self.position = None if position is None else np.asarray(position, dtype=float)
        self.reason = reason

    def shown(self, deg: bool) -> PathError:
        """The same error with its joint values in degrees (``deg``) or in rad."""
        return PathError(self.template, self.time, self.position, self.reason, self.values, deg)

    def renumbered(self, start: int) -> str:
        """The template with its places numbered from ``start`` (to join it with another error's), or the message
        with its braces escaped where it has no values."""
        if not self.values:
            return self.template.replace("{", "{{").replace("}", "}}")
        return self.template.format(*(f"{{{start + k}}}" for k in range(len(self.values))))


@dataclass(frozen=True, eq=False)
class PathWarning:
    """A near-singular passage of a followable Cartesian path (see the module docstring).

    ``str(w)`` is the one-line message.

    Attributes
    ----------
    kind : str
        "line" or "arc".
    time : float
        s, where the smallest singular value of J_v is least within the passage.
    interval : tuple of float
        (first, last) check-grid instants of the passage, s: where either threshold is crossed.
    position : ndarray, shape (3,)
        Hand position then, m (world frame).
    sigma : float
        Smallest singular value of the task Jacobian there, m (per rad): the translational
        Jacobian's for a position arm (see ``task``).
    reach : float
        The arm's reach, m (``sigma / reach`` is compared with ``WARN_SIGMA``).
    joint : int
        The fastest joint in the passage, 1-based.
    speed : float
        Its peak |q'| in the passage, rad/s (m/s for a prismatic joint).
    ratio : float
        ``speed`` over the path's mean joint speed (0 if the arm does not move).
    axis_distance : float or None
        Distance of the hand from the waist axis (joint 1's axis) then, m; None if joint 1
        is prismatic.
    waist : bool
        The waist axis is the cause: the hand's distance from it is within twice ``sigma``
        (it can never be less than ``sigma``).
    revolute : bool
        Whether ``joint`` is revolute (for the unit).
    task : str
        What the IK holds (:mod:`.task`): "position" (``sigma`` is the translational Jacobian's),
        "pose" (the whole Jacobian's, its angular rows times the reach) or "pitch".
    """

    kind: str
    time: float
    interval: tuple
    position: np.ndarray
    sigma: float
    reach: float
    joint: int
    speed: float
    ratio: float
    axis_distance: float | None
    waist: bool
    revolute: bool = True
    task: str = "position"

    @property
    def message(self) -> str:
        return self.shown(False)

    def shown(self, deg: bool) -> str:
        """The message, the joint speed in deg/s with ``deg`` (a revolute joint's)."""
        speed = JointValue(self.speed, self.revolute, 1, 4).text(deg)
        rate = (f"|q{self.joint}'| reaches {speed}, {self.ratio:.3g} x the path's "
                f"mean joint speed" if self.speed > 0 else "the arm is at rest there")
        span = f"near-singular for t in [{self.interval[0]:.6g}, {self.interval[1]:.6g}] s"
        if self.waist:
            point = "takes the wrist point" if self.task == "pose" else "passes"
            return (f"the {self.kind} {point} {self.axis_distance:.3g} m from the waist axis (joint "
                    f"1's axis, where q1 is undetermined) at t = {self.time:.6g} s, p = "
                    f"{_fmt(self.position)} ({span}): {rate}")
        return (f"the {self.kind} passes near a singularity at t = {self.time:.6g} s, p = "
                f"{_fmt(self.position)} ({span}): smallest singular value of the {_JACOBIANS[self.task]} "
                f"{self.sigma:.3g} m ({self.sigma / self.reach:.3g} of the reach); {rate}")

    def __str__(self) -> str:
        return self.message

    def scaled(self, k: float) -> PathWarning:
        """The same passage on the path played ``k`` times slower."""
        return dataclasses.replace(self, time=self.time * k, speed=self.speed / k,
                                   interval=(self.interval[0] * k, self.interval[1] * k))


_JACOBIANS = {"position": "translational Jacobian",
              "pose": "Jacobian (angular rows times the reach)",
              "pitch": "task Jacobian (position rows, pitch row times the reach)"}


def _fmt(p) -> str:
    """A position (3,), m: 6 digits, rounded to the picometre (no 5.55112e-17 for a 0, no -0)."""
    return "(" + ", ".join(f"{round(float(x), 12) + 0.0:.6g}" for x in p) + ")"
