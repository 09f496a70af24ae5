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

import math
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

    A message that gives angles has them as ``values`` (:class:`~kinedyn.trajectory.cartesian.errors.JointValue`,
    SI) and ``template`` its text with ``{0}``, ``{1}``, ... where they go, as a PathError does: ``str()`` says
    them in rad, :meth:`shown` in degrees, as a caller that took degrees says it.
    """

    def __init__(self, message, values=(), deg=False):
        self.template, self.values = str(message), tuple(values)
        super().__init__(self.template.format(*(v.text(deg) for v in self.values)) if self.values else self.template)

    def shown(self, deg: bool) -> PlanError:
        """The same error with its angles in degrees (``deg``) or in rad."""
        return PlanError(self.template, self.values, deg) if self.values else self

    def __reduce__(self):  # picklable with its values (report workers hand errors back)
        return PlanError, (self.template, self.values)


class JointLimitError(PlanError):
    """A joint value given for a motion (its start, its end or a via point, as joint values) outside that
    joint's limits: bad input, exit 2 on the command line, as any argument the planner cannot use.

    Attributes: ``key`` the argument (``"start_q"``, ``"end_q"``, ``"via_q"``), ``index`` the via point
    (1-based; None for an end), ``joint`` (0-based), ``value`` and ``limits`` ``(lo, hi)`` in SI (rad, m),
    ``revolute``. ``str()`` says it in rad (m); :meth:`text` in degrees and under the caller's name for the
    argument (the command line's ``--to-q``, a study's ``to_q``), so that it reads in the unit typed.
    """

    def __init__(self, key, joint, value, limits, revolute=True, index=None, deg=False):
        self.key, self.joint, self.value, self.index = key, int(joint), float(value), index
        self.limits, self.revolute, self.deg = (float(limits[0]), float(limits[1])), bool(revolute), bool(deg)
        super().__init__(self.text(deg))

    @property
    def name(self) -> str:
        """The argument as the library names it: ``end_q``, ``via_q point 2``."""
        return self.key if self.index is None else f"{self.key} point {self.index}"

    def shown(self, deg: bool) -> JointLimitError:
        """The same error with its values in degrees (``deg``) or in rad."""
        return JointLimitError(self.key, self.joint, self.value, self.limits, self.revolute, self.index, deg)

    def text(self, deg: bool = False, name: str | None = None) -> str:
        """One line: ``name is outside joint 4's limits [-180, 180] deg: q4 = 200 deg``, in degrees for a revolute
        joint with ``deg`` (else rad; m for a prismatic joint); and, where whole turns bring the same angle within
        the limits, that angle (``(-160 deg, the same angle 1 turn less, is within them)``)."""
        from ..trajectory.cartesian.errors import JointValue

        i = self.joint + 1
        out = (f"{name or self.name} is outside joint {i}'s limits {JointValue(self.limits, self.revolute).text(deg)}: "
               f"q{i} = {JointValue(self.value, self.revolute).text(deg)}")
        turned = self.turned()
        if turned is not None:
            k = round((turned - self.value) / math.tau)
            turns = f"{abs(k)} turn{'s' * (abs(k) != 1)} {'more' if k > 0 else 'less'}"
            out += f" ({JointValue(turned, True).text(deg)}, the same angle {turns}, is within them)"
        return out

    def turned(self) -> float | None:
        """The value moved by the fewest whole turns into the limits (a revolute joint), else None."""
        lo, hi = self.limits
        if not self.revolute or not (math.isfinite(lo) and math.isfinite(hi)):
            return None
        k = math.ceil((lo - self.value) / math.tau) if self.value < lo else math.floor((hi - self.value) / math.tau)
        v = self.value + k * math.tau
        return v if k != 0 and lo <= v <= hi else None

    def __reduce__(self):  # picklable (report workers hand errors back)
        return JointLimitError, (self.key, self.joint, self.value, self.limits, self.revolute, self.index, self.deg)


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
        if self.waypoints and self.waypoints[0].family:   # one of a family: no branch, the reason says which
            branch = f", {self.branch_reason}"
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


