"""Ready-made robots. ``rrr()`` with no arguments is the original report's arm."""

from __future__ import annotations

import math

from .link import Inertial, Link
from .robot import Frame, Robot


def rrr(L1=1.0, L2=3.0, L3=3.0, masses=(0.05, 0.05, 0.05), inertia="isotropic",
        limits=None, name=None) -> Robot:
    """The waist-shoulder-elbow arm of the report (the first three joints of a PUMA 560).

    Modified DH: (0, 0, L1, q1), (pi/2, 0, 0, q2 + pi/2), (0, L2, 0, q3), tool (0, L3, 0, 0).
    At q = 0 the arm stands straight up: the hand is at (0, 0, L1 + L2 + L3).

    Parameters
    ----------
    L1, L2, L3 : float
        Pedestal, upper arm and forearm lengths, m (default the report's 1, 3, 3).
    masses : sequence of 3 floats or None
        Link masses, kg (default the report's 0.05 each). None builds a kinematic-only arm.
    inertia : str or dict
        Inertia model for every link: "isotropic" (m L^2/12 about every axis, the report's
        choice), "rod" (slender, none about the link axis), or {"cylinder": radius}.
    limits : sequence of 3 (lower, upper) or None
    """
    lengths = (float(L1), float(L2), float(L3))
    for k, L in enumerate(lengths, 1):
        if not math.isfinite(L) or L <= 0:
            raise ValueError(f"L{k} must be a positive length, got {L}")
    coms = ((0.0, 0.0, -lengths[0] / 2), (lengths[1] / 2, 0.0, 0.0), (lengths[2] / 2, 0.0, 0.0))
    rows = ((0.0, 0.0, lengths[0], 0.0), (math.pi / 2, 0.0, 0.0, math.pi / 2),
            (0.0, lengths[1], 0.0, 0.0))
    if masses is not None and len(masses) != 3:
        raise ValueError(f"masses must have 3 values, got {len(masses)}")
    links = []
    for i, (alpha, a, d, offset) in enumerate(rows):
        inertial = None
        if masses is not None:
            inertial = Inertial.from_spec(masses[i], coms[i], inertia, where=f"link {i + 1}")
        links.append(Link(alpha=alpha, a=a, d=d, offset=offset, inertial=inertial,
                          limits=None if limits is None else tuple(limits[i])))
    if name is None:
        name = "report RRR arm" if lengths == (1.0, 3.0, 3.0) else "RRR arm"
    return Robot(links, convention="mdh", tool=Frame.from_dh(0.0, lengths[2], 0.0, 0.0), name=name)


def planar_2r(L1=1.0, L2=1.0, masses=None) -> Robot:
    """A planar two-link arm in the x-y plane (joint axes along z), tool at the end of link 2."""
    links = []
    for i, (a, L) in enumerate(((0.0, L1), (L1, L2))):
        inertial = None
        if masses is not None:
            inertial = Inertial.from_spec(masses[i], (L / 2, 0.0, 0.0), "rod", where=f"link {i + 1}")
        links.append(Link(alpha=0.0, a=a, d=0.0, inertial=inertial))
    return Robot(links, tool=Frame.from_dh(0.0, L2, 0.0, 0.0), name="planar 2R arm")


def puma560() -> Robot:
    """The PUMA 560 in standard DH, with the pedestal, as in the Robotics Toolbox's ``Puma560``.

    Kinematic and dynamic parameters from Corke and Armstrong-Helouvry, "A search for consensus
    among model parameters reported for the PUMA 560 robot", ICRA 1994 (the Robotics Toolbox's
    values): masses, centres of mass and inertias in each link's (far-end) frame, rotor inertias
    and gear ratios; joint friction is left out. Link 1's published inertia (0, 0.35, 0) breaks
    the triangle inequality; it is kept as published (and the warning is silenced here).
    """
    import warnings

    pi, deg, inch = math.pi, math.pi / 180, 0.0254
    # columns: d, a, alpha, mass, com, I (diagonal), Jm, G, limits (deg)
    table = [
        (26.45 * inch, 0.0, pi / 2, 0.0, (0, 0, 0), (0, 0.35, 0), 200e-6, -62.6111, (-160, 160)),
        (0.0, 0.4318, 0.0, 17.4, (-0.3638, 0.006, 0.2275), (0.13, 0.524, 0.539), 200e-6, 107.815,
         (-45, 225)),
        (0.15005, 0.0203, -pi / 2, 4.8, (-0.0203, -0.0141, 0.070), (0.066, 0.086, 0.0125), 200e-6,
         -53.7063, (-225, 45)),
        (0.4318, 0.0, pi / 2, 0.82, (0, 0.019, 0), (1.8e-3, 1.3e-3, 1.8e-3), 33e-6, 76.0364,
         (-110, 170)),
        (0.0, 0.0, -pi / 2, 0.34, (0, 0, 0), (0.3e-3, 0.4e-3, 0.3e-3), 33e-6, 71.923, (-100, 100)),
        (0.0, 0.0, 0.0, 0.09, (0, 0, 0.032), (0.15e-3, 0.15e-3, 0.04e-3), 33e-6, 76.686,
         (-266, 266)),
    ]
    links = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for i, (d, a, alpha, m, c, I, jm, g, lim) in enumerate(table, 1):
            inertial = Inertial(m, c, [[I[0], 0, 0], [0, I[1], 0], [0, 0, I[2]]], where=f"link {i}")
            links.append(Link(alpha=alpha, a=a, d=d, inertial=inertial, motor_inertia=jm,
                              gear_ratio=g, limits=(lim[0] * deg, lim[1] * deg)))
    return Robot(links, convention="dh", name="PUMA 560")


#: The built-in arms by name, as ``--robot NAME`` and a study's ``robot = "NAME"`` know them.
BUILTIN = {"rrr": rrr, "puma560": puma560, "planar_2r": planar_2r}


def builtin_robot(name: str) -> Robot | None:
    """The built-in arm called ``name`` ("rrr", "puma560", "planar_2r"), or None."""
    make = BUILTIN.get(name)
    return None if make is None else make()
