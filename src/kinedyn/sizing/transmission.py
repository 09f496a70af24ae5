"""What turns a prismatic joint's motor: a screw (ball or lead screw) or a belt pulley / rack pinion.

A slider's joint side is a force F (N) at a speed v (m/s). A motor gives a torque (N m) at a speed
(rad/s), so a slider is sized through its transmission, which turns the joint's history into the
history of a rotating shaft (the screw, or the pulley / pinion), with ratio

    k = 2 pi / lead   (screw: lead in m per revolution)       k = 1 / radius   (pulley or pinion, m)

in rad/m, efficiency eta_s and the shaft's own inertia J_s (kg m^2, about its axis). At each sample

    shaft speed        w = k v,            shaft acceleration  w' = k v'
    shaft torque       tau_s = F / (k eta_s) + J_s k v'   while the shaft drives the slider (F v >= 0)
                       tau_s = F eta_s / k   + J_s k v'   while the slider drives back
    holding a pose     |g| / (k eta_s)                     (the conservative efficiency, as for gearboxes)
    load inertia       M_ii / k^2 + J_s                    (the slider's mass seen from the shaft)

The shaft is then an ordinary rotating joint: the gearbox (ratio N, efficiency eta, inertia J_g) and the
motor of :mod:`kinedyn.sizing.drive` go between it and the motor as on a revolute joint, so that the
motor turns at N k v and gives F / (N k eta eta_s) + (J_m + J_g) N k v' + J_s k v' / N while driving. The
ratio N of a selection is the gearbox's (1: the motor on the screw); a gearbox's max_torque is checked
against the shaft torque, in N m. A screw's back efficiency is taken equal to its forward one (true of
ball screws to a few per cent; a self-locking lead screw holds without torque, which this over-estimates).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .cycle import JointLoad

__all__ = ["DEFAULT_EFFICIENCY", "Transmission", "slider_note"]

DEFAULT_EFFICIENCY = 0.9


@dataclass(frozen=True)
class Transmission:
    """A prismatic joint's screw (``lead``, m per revolution) or pulley / pinion (``radius``, m): exactly one
    of the two; ``efficiency`` in (0, 1]; ``inertia`` of the screw shaft (pulley, pinion) about its axis,
    kg m^2."""

    lead: float | None = None
    radius: float | None = None
    efficiency: float = DEFAULT_EFFICIENCY
    inertia: float = 0.0

    def __post_init__(self):
        if (self.lead is None) == (self.radius is None):
            raise InputError("a transmission takes a screw's lead (m per revolution) or a pulley's or pinion's "
                             "radius (m), one of the two")
        for key in ("lead", "radius"):
            v = getattr(self, key)
            if v is not None:
                if not _number(v) or not (0 < v <= 10):
                    raise InputError(f"transmission {key} must be a number > 0 and at most 10 m, got {v!r}")
                object.__setattr__(self, key, float(v))
        if not _number(self.efficiency) or not (0.01 <= self.efficiency <= 1):
            raise InputError(f"transmission efficiency must be a number from 0.01 to 1, got {self.efficiency!r}")
        if not _number(self.inertia) or not (0 <= self.inertia <= 1e6):
            raise InputError(f"transmission inertia must be a number >= 0 kg m^2, got {self.inertia!r}")
        object.__setattr__(self, "efficiency", float(self.efficiency))
        object.__setattr__(self, "inertia", float(self.inertia))

    @property
    def kind(self) -> str:
        """"screw" or "pinion" (a belt pulley or a rack pinion)."""
        return "screw" if self.lead is not None else "pinion"

    @property
    def ratio(self) -> float:
        """k, rad/m: shaft rad/s per m/s of the slider (2 pi / lead, or 1 / radius)."""
        return 2 * math.pi / self.lead if self.lead is not None else 1.0 / self.radius

    def describe(self) -> str:
        """One phrase: ``screw, lead 20 mm (314.2 rad/m), efficiency 0.9``."""
        size = (f"screw, lead {self.lead * 1e3:.4g} mm" if self.lead is not None
                else f"pulley/pinion, radius {self.radius * 1e3:.4g} mm")
        inertia = f", inertia {self.inertia:.3g} kg m^2" if self.inertia else ""
        return f"{size} ({self.ratio:.4g} rad/m), efficiency {self.efficiency:g}{inertia}"

    def as_dict(self) -> dict:
        return {"kind": self.kind, "lead": self.lead, "radius": self.radius, "ratio": self.ratio,
                "efficiency": self.efficiency, "inertia": self.inertia}

    def shaft(self, load: JointLoad) -> JointLoad:
        """The slider's history ``load`` (N, m/s, m/s^2) as the history of the shaft (N m, rad/s, rad/s^2);
        see the module docstring."""
        k, eta, J = self.ratio, self.efficiency, self.inertia
        F, v, a = load.tau, load.qd, load.qdd
        tau = np.where(F * v >= 0, F / (k * eta), F * eta / k) + J * k * a
        return JointLoad(tau=tau, qd=k * v, qdd=k * a, weights=load.weights, hold=load.hold / (k * eta),
                         revolute=True,
                         load_inertia=None if load.load_inertia is None else load.load_inertia / k**2 + J)


def _number(x) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def slider_note(joint: int) -> str:
    """What to give for a slider sized without a transmission (``joint`` 1-based), one line."""
    return (f"joint {joint} is prismatic (its force in N is no motor's torque): give what turns its motor, a screw "
            f"(--screw {joint}:LEAD with the lead in m per revolution, or [[sizing.transmission]] joint = {joint}, "
            f"lead = ... in the study) or a belt pulley / rack pinion (--pinion {joint}:RADIUS in m, or radius = ...)")
