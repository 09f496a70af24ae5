"""A planned motion as values: :class:`Plan` (what was chosen and the trajectory that carries it out),
its :class:`Waypoint` s, and :class:`PlanError`, the planner's bad-input error.

The planner itself is one module per kind of motion, all returning a :class:`Plan`:

- :func:`kinedyn.planning.joint_space.plan`: a joint-space motion between hand positions (IK at both
  ends) or joint values, optionally through via points (a C2 cubic spline or a quintic blend);
- :func:`kinedyn.planning.cartesian.plan_line` / :func:`~kinedyn.planning.cartesian.plan_circle`: the
  hand on a straight line or a circle;
- :mod:`kinedyn.planning.points` solves their hand points (IK on one branch, or the nearest of a
  family) and checks the arguments they share.

Which IK branch a hand point takes when none is named is decided in :mod:`kinedyn.planning.branch`
(one policy for all three and for every study motion).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import MODEL_BOUND
from ..errors import InputError

PROFILES = ("cubic", "quintic", "trapezoidal")
#: The largest joint value a motion starts, passes or ends at (rad, m), the model's bound on lengths:
#: a motion's polynomials (up to (q1 - q0) / T^5 at the shortest duration) stay inside the float range.
JOINT_BOUND = MODEL_BOUND
KINDS = ("joint", "via", "line", "circle")


class PlanError(InputError):
    """Arguments the planner cannot use (a profile it does not know, a branch the arm does not have,
    a duration together with the limits that choose it, ...): bad input, exit 2 on the command line.

    A motion that is well posed but cannot be carried out (a point out of reach, a path that leaves
    the workspace) is a :class:`~kinedyn.trajectory.PathError` instead (exit 1).
    """


@dataclass(frozen=True, eq=False)
class Waypoint:
    """One point a motion passes, as the planner found it.

    Attributes
    ----------
    q : ndarray, shape (n,)
        The joint values the motion passes (rad, m): the IK solution moved by whole turns where that
        is the short way from the point before (within the joint limits).
    position : tuple of 3 floats or None
        The hand position (m) it was solved for; None for joint values given as such.
    branch : str or None
        The IK label of the chosen solution (``front-down``, ``solution 3``, ...); None for given
        joint values.
    how : str
        Why that solution: ``"as given"``, the default rule, ``"the solution nearest the start"``, ...
    solutions : IKSolutions or None
        Every IK solution at ``position`` (those outside the joint limits not valid).
    family : bool
        The target's solutions form a family (a continuum: the arm has more joints than the target
        fixes), of which ``q`` is the one nearest the reference ``how`` names
        (:mod:`kinedyn.planning.branch`).
    pitch : float or None
        The tool's pitch at the point, rad: the one asked for, or, for a position alone on a pitch
        arm, that of the solution taken; None elsewhere.
    orientation : ndarray, shape (3, 3), or None
        The tool's orientation (world frame) of a tool pose the point was solved for; None for a
        hand position or joint values.
    """

    q: np.ndarray
    position: tuple | None = None
    branch: str | None = None
    how: str = ""
    solutions: object = None
    family: bool = False
    pitch: float | None = None
    orientation: np.ndarray | None = None

    def __repr__(self) -> str:
        where = f"hand {self.position}, " if self.position is not None else ""
        label = f", branch {self.branch} ({self.how})" if self.branch else ""
        if self.family:
            label = f", {self.how}"
        return f"Waypoint({where}q = {np.round(self.q, 6).tolist()}{label})"

    def _cells(self, name: str) -> list:
        """One row of the plan's HTML table: name, hand, branch, how, q."""
        hand = "-" if self.position is None else ", ".join(f"{float(x):.4g}" for x in self.position)
        return [name, hand, self.branch or "-", self.how or "-",
                ", ".join(f"{round(float(x), 12) + 0.0:.4g}" for x in self.q)]

    def _repr_html_(self) -> str:
        from .._text import html_table

        return html_table(["point", "hand (m)", "branch", "how", "q (rad, m)"], [self._cells("")],
                          caption="Waypoint")


@dataclass(frozen=True, eq=False)
class Plan:
    """A planned motion: what was chosen, and the trajectory that carries it out.

    Attributes
    ----------
    kind : str
        ``"joint"`` (one segment), ``"via"`` (through via points), ``"line"`` or ``"circle"``.
    profile : str
        ``"cubic"``, ``"quintic"`` or ``"trapezoidal"``; through via points ``"cubic"`` is a C2
        cubic spline and ``"quintic"`` a quintic blend. For a line or circle: its time scaling.
    trajectory : Trajectory
        ``.sample(t) -> (q, qd, qdd)``, ``.duration`` (s), ``.peaks(order)``.
    branch : str or None
        The IK branch of the motion's hand points (None when every point was given in joints).
    branch_reason : str
        Why that branch (``"as given"``, the default rule and its reason, or how a numerically solved
        arm's solutions were picked).
    waypoints : tuple of Waypoint
        Start, via points in order, end.
    warnings : tuple of str
        One line each: near-singular passages of a Cartesian path, then the :attr:`checks` (the
        hand's detour and the elbow over the head for a joint-space motion, the elbow over the head
        for a line or circle).
    name : str
        The motion's name (a study's ``name``), else "".
    checks : tuple of MotionWarning
        The motion checks' warnings as data (:func:`kinedyn.planning.motion_warnings`): kind, time,
        how far.
    """

    kind: str
    profile: str
    trajectory: object
    branch: str | None
    branch_reason: str
    waypoints: tuple
    warnings: tuple = ()
    name: str = ""
    checks: tuple = ()

    def __repr__(self) -> str:
        name = f"{self.name!r}: " if self.name else ""
        branch = f", branch {self.branch} ({self.branch_reason})" if self.branch else ""
        n = len(self.waypoints[0].q) if self.waypoints else 0
        return (f"Plan({name}{self.kind}, {self.profile}, {n} joint{'s' * (n != 1)}, {self.duration:.6g} s{branch}, "
                f"{len(self.waypoints)} waypoints, {len(self.warnings)} warnings)")

    def _repr_html_(self) -> str:
        """The summary line, a table of the waypoints (hand, branch, why, joint values), the warnings."""
        from .._text import html_table

        k = len(self.waypoints)
        names = ["start"] + [f"via {i}" for i in range(1, k - 1)] + ["end"] if k > 1 else ["start"] * k
        rows = [w._cells(nm) for w, nm in zip(self.waypoints, names, strict=True)]
        return html_table(["point", "hand (m)", "branch", "how", "q (rad, m)"], rows, caption=repr(self),
                          notes=[f"warning: {w}" for w in self.warnings])

    @property
    def duration(self) -> float:
        """The motion's duration, s."""
        return float(self.trajectory.duration)

    @property
    def start(self) -> Waypoint:
        return self.waypoints[0]

    @property
    def end(self) -> Waypoint:
        return self.waypoints[-1]

    @property
    def q0(self) -> np.ndarray:
        """Joint values at the start, shape (n,)."""
        return self.waypoints[0].q

    @property
    def qf(self) -> np.ndarray:
        """Joint values at the end, shape (n,)."""
        return self.waypoints[-1].q

    @property
    def points_q(self) -> np.ndarray:
        """Joint values of every waypoint, shape (len(waypoints), n)."""
        return np.array([w.q for w in self.waypoints])

    def sample(self, dt: float):
        """``(t, q, qd, qdd)`` on the grid of step ``dt`` (s) that ends exactly at the duration."""
        t = self.trajectory.time_grid(dt)
        return (t, *self.trajectory.sample(t))


