"""Ready-made robots. ``rrr()`` with no arguments is the original report's arm."""

from __future__ import annotations

import math

from ..errors import InputError
from .link import Inertial, Link
from .robot import Frame, Robot

#: The display name of the original report's arm, :func:`rrr` with its default lengths.
REPORT_ARM_NAME = "RRR arm of the report (waist, shoulder, elbow)"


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
            raise InputError(f"L{k} must be a positive length, got {L}")
    coms = ((0.0, 0.0, -lengths[0] / 2), (lengths[1] / 2, 0.0, 0.0), (lengths[2] / 2, 0.0, 0.0))
    rows = ((0.0, 0.0, lengths[0], 0.0), (math.pi / 2, 0.0, 0.0, math.pi / 2),
            (0.0, lengths[1], 0.0, 0.0))
    if masses is not None and len(masses) != 3:
        raise InputError(f"masses must have 3 values, got {len(masses)}")
    links = []
    for i, (alpha, a, d, offset) in enumerate(rows):
        inertial = None
        if masses is not None:
            inertial = Inertial.from_spec(masses[i], coms[i], inertia, where=f"link {i + 1}")
        links.append(Link(alpha=alpha, a=a, d=d, offset=offset, inertial=inertial,
                          limits=None if limits is None else tuple(limits[i])))
    if name is None:
        name = REPORT_ARM_NAME if lengths == (1.0, 3.0, 3.0) else "RRR arm"
    return Robot(links, convention="mdh", tool=Frame.from_dh(0.0, lengths[2], 0.0, 0.0), name=name)


def planar_2r(L1=1.0, L2=1.0, masses=None) -> Robot:
    """A planar two-link arm in the x-y plane (joint axes along z), tool at the end of link 2.

    ``L1``, ``L2``: link lengths (m); ``masses``: None (kinematics only) or two masses (kg), each link a
    rod with its centre of mass mid-link."""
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


def _tensor(ixx, ixy, ixz, iyy, iyz, izz):
    return [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]


def _ur(name, d, a, masses, coms, tensors) -> Robot:
    pi = math.pi
    alpha = (pi / 2, 0.0, 0.0, pi / 2, -pi / 2, 0.0)
    links = []
    for i in range(6):
        inertial = Inertial(masses[i], coms[i], _tensor(*tensors[i]), where=f"link {i + 1}")
        links.append(Link(alpha=alpha[i], a=a[i], d=d[i], inertial=inertial, limits=(-2 * pi, 2 * pi)))
    return Robot(links, convention="dh", name=name)


def ur5e() -> Robot:
    """The Universal Robots UR5e, in standard DH, with its published mass properties.

    Kinematics and masses, centres of mass (in each DH link frame): Universal Robots, "DH
    parameters for calculations of kinematics and dynamics" (universal-robots.com, UR e-Series
    table): d1 = 0.1625, a2 = -0.425, a3 = -0.3922, d4 = 0.1333, d5 = 0.0997, d6 = 0.0996 m,
    alpha = (pi/2, 0, 0, pi/2, -pi/2, 0). Inertia tensors about each centre of mass (DH link axes):
    Universal Robots' description package (Universal_Robots_ROS2_Description,
    config/ur5e/physical_parameters.yaml). Joint limits +-2 pi (the e-Series' +-360 deg).
    At q = 0 the arm lies stretched along -x: the flange is at (a2 + a3, -(d4 + d6), d1 - d5) =
    (-0.8172, -0.2329, 0.0628) m. Closed-form pose IK: three parallel axes (2, 3, 4).

    The base frame is UR's DH frame 0 (the one the robot's controller reports poses in). ROS's
    ur_description URDF roots the arm at a ``base_link`` turned half a turn about z from it, so a
    UR5e read from that URDF gives ``Rz(pi) @ fk(ur5e(), q)`` for the same q (the tool frames
    agree); ``ur5e().replace(base=Frame.from_xyz_rpy(rpy=(0, 0, pi), where="base"))`` is that arm.
    """
    return _ur("UR5e", d=(0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996), a=(0.0, -0.425, -0.3922, 0.0, 0.0, 0.0),
               masses=(3.761, 8.058, 2.846, 1.37, 1.3, 0.365),
               coms=((0.0, -0.02561, 0.00193), (0.2125, 0.0, 0.11336), (0.15, 0.0, 0.0265),
                     (0.0, -0.0018, 0.01634), (0.0, 0.0018, 0.01634), (0.0, 0.0, -0.001159)),
               tensors=((0.0070021, 0.00000073, -0.00001053, 0.00648091, 0.00049994, 0.00657286),
                        (0.01505885, -0.000054, 0.00000563, 0.33388086, -0.00000181, 0.33247207),
                        (0.00399632, -0.00001365, 0.00137272, 0.07879254, -0.0000066, 0.0784851),
                        (0.00165491, -0.00000282, -0.00000438, 0.00135962, 0.00010157, 0.00126279),
                        (0.00135617, -0.00000274, 0.00000444, 0.00127827, -0.00005048, 0.00096614),
                        (0.00018694, 0.00000006, -0.00000017, 0.00018908, -0.00000092, 0.00025756)))


def ur10e() -> Robot:
    """The Universal Robots UR10e, in standard DH, with its published mass properties.

    Sources as for the UR5e, ``ur5e()`` (UR e-Series DH table; config/ur10e/physical_parameters.yaml):
    d1 = 0.1807, a2 = -0.6127, a3 = -0.57155, d4 = 0.17415, d5 = 0.11985, d6 = 0.11655 m. At q = 0
    the flange is at (-1.18425, -0.2907, 0.06085) m. Closed-form pose IK: three parallel axes.
    """
    return _ur("UR10e", d=(0.1807, 0.0, 0.0, 0.17415, 0.11985, 0.11655), a=(0.0, -0.6127, -0.57155, 0.0, 0.0, 0.0),
               masses=(7.369, 13.051, 3.989, 2.1, 1.98, 0.615),
               coms=((0.021, 0.0, 0.027), (0.38, 0.0, 0.158), (0.24, 0.0, 0.068), (0.0, 0.007, 0.018),
                     (0.0, 0.007, 0.018), (0.0, 0.0, -0.026)),
               tensors=((0.03408, 0.00002, -0.00425, 0.03529, 0.00008, 0.02156),
                        (0.02814, 0.00005, -0.01561, 0.77068, 0.00002, 0.76943),
                        (0.01014, 0.00008, 0.00916, 0.30928, 0.0, 0.30646),
                        (0.00296, -0.00001, 0.0, 0.00222, -0.00024, 0.00258),
                        (0.00296, -0.00001, 0.0, 0.00222, -0.00024, 0.00258),
                        (0.0004, 0.0, 0.0, 0.00041, 0.0, 0.00034)))


def panda() -> Robot:
    """The Franka Emika Panda (7 joints), in modified DH, with identified mass properties.

    Kinematics: Franka's published modified-DH table (Franka Control Interface documentation,
    "Robot and interface specifications"): (alpha_{i-1}, a_{i-1}, d_i) = (0, 0, 0.333),
    (-pi/2, 0, 0), (pi/2, 0, 0.316), (pi/2, 0.0825, 0), (-pi/2, -0.0825, 0.384), (pi/2, 0, 0),
    (pi/2, 0.088, 0), flange d = 0.107 m; joint limits from the same page. Masses, centres of mass
    and inertia tensors (about the centre of mass, link axes): Gaz, Cognetti, Oliva, Robuffo
    Giordano, De Luca, "Dynamic identification of the Franka Emika Panda robot with retrieval of
    feasible parameters using penalty-based optimization", IEEE RA-L 4(4), 2019, supplementary
    tables VIII and IX (as in the authors' FrankaEmikaPandaDynModel repository); friction left out.
    At q = 0 the flange is at (0.088, 0, 0.926) m, pointing down. Redundant (7 joints): pose IK
    gives the solution nearest a given q within the limits.
    """
    pi = math.pi
    rows = ((0.0, 0.0, 0.333), (-pi / 2, 0.0, 0.0), (pi / 2, 0.0, 0.316), (pi / 2, 0.0825, 0.0),
            (-pi / 2, -0.0825, 0.384), (pi / 2, 0.0, 0.0), (pi / 2, 0.088, 0.0))
    limits = ((-2.8973, 2.8973), (-1.7628, 1.7628), (-2.8973, 2.8973), (-3.0718, -0.0698), (-2.8973, 2.8973),
              (-0.0175, 3.7525), (-2.8973, 2.8973))
    masses = (4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 0.735522)
    coms = ((3.875e-03, 2.081e-03, 0.0), (-3.141e-03, -2.872e-02, 3.495e-03), (2.7518e-02, 3.9252e-02, -6.6502e-02),
            (-5.317e-02, 1.04419e-01, 2.7454e-02), (-1.1953e-02, 4.1065e-02, -3.8437e-02),
            (6.0149e-02, -1.4117e-02, -1.0517e-02), (1.0517e-02, -4.252e-03, 6.1597e-02))
    tensors = ((7.0337e-01, -1.3900e-04, 6.7720e-03, 7.0661e-01, 1.9169e-02, 9.1170e-03),
               (7.9620e-03, -3.9250e-03, 1.0254e-02, 2.8110e-02, 7.0400e-04, 2.5995e-02),
               (3.7242e-02, -4.7610e-03, -1.1396e-02, 3.6155e-02, -1.2805e-02, 1.0830e-02),
               (2.5853e-02, 7.7960e-03, -1.3320e-03, 1.9552e-02, 8.6410e-03, 2.8323e-02),
               (3.5549e-02, -2.1170e-03, -4.0370e-03, 2.9474e-02, 2.2900e-04, 8.6270e-03),
               (1.9640e-03, 1.0900e-04, -1.1580e-03, 4.3540e-03, 3.4100e-04, 5.4330e-03),
               (1.2516e-02, -4.2800e-04, -1.1960e-03, 1.0027e-02, -7.4100e-04, 4.8150e-03))
    links = [Link(alpha=al, a=a, d=d, limits=limits[i],
                  inertial=Inertial(masses[i], coms[i], _tensor(*tensors[i]), where=f"link {i + 1}"))
             for i, (al, a, d) in enumerate(rows)]
    return Robot(links, convention="mdh", tool=Frame.from_dh(0.0, 0.0, 0.0, 0.107), name="Franka Emika Panda")


def kr6_r900() -> Robot:
    """The KUKA KR 6 R900 sixx (KR AGILUS), kinematics only, in modified DH.

    Geometry from KUKA's KR AGILUS sixx specification (dimensions drawing), in the OPW parameters
    of Brandstoetter, Angerer and Hofbaur, "An analytical solution of the inverse kinematics
    problem of industrial serial manipulators with an ortho-parallel basis and a spherical wrist",
    Austrian Robotics Workshop 2014: a1 = 0.025, a2 = -0.035, b = 0, c1 = 0.400, c2 = 0.455,
    c3 = 0.420, c4 = 0.080 m (shoulder offset a1, elbow offset a2). Joint angles are measured about
    the DH z axes from the OPW zero pose, the arm upright: there the flange is at
    (a1 + a2, b, c1 + c2 + c3 + c4) = (-0.010, 0, 1.355) m, pointing up. KUKA's controller counts
    A1, A4 and A6 the other way (about -z, -x, -x at its zero, where the arm is stretched forward)
    and A2 from that zero, so q1 = -A1, q2 = A2 + 90 deg, q3 = A3, q4 = -A4, q5 = A5, q6 = -A6; the
    data sheet's axis ranges (A1 +-170, A2 -190/+45, A3 -120/+156, A4 +-185, A5 +-120, A6 +-350 deg)
    are therefore q1 +-170, q2 -100/+135, q3 -120/+156, q4 +-185, q5 +-120, q6 +-350 deg. KUKA
    publishes no link masses or inertias: kinematics only, so dynamics, torques and motor sizing
    need inertials added in a robot file. Closed-form pose IK: spherical wrist with a shoulder offset
    (the OPW family).
    """
    pi, deg = math.pi, math.pi / 180
    rows = ((0.0, 0.0, 0.400, 0.0), (-pi / 2, 0.025, 0.0, -pi / 2), (0.0, 0.455, 0.0, pi / 2),
            (pi / 2, -0.035, 0.420, 0.0), (-pi / 2, 0.0, 0.0, 0.0), (pi / 2, 0.0, 0.0, 0.0))
    # (lower, upper) in kinedyn's angles, from KUKA's A1..A6 ranges by the mapping above
    limits = ((-170, 170), (-190 + 90, 45 + 90), (-120, 156), (-185, 185), (-120, 120), (-350, 350))
    links = [Link(alpha=al, a=a, d=d, offset=off, limits=(lo * deg, hi * deg))
             for (al, a, d, off), (lo, hi) in zip(rows, limits, strict=True)]
    return Robot(links, convention="mdh", tool=Frame.from_dh(0.0, 0.0, 0.0, 0.080), name="KUKA KR 6 R900 sixx")


#: The built-in arms by name, as ``--robot NAME`` and a study's ``robot = "NAME"`` know them.
BUILTIN = {"rrr": rrr, "puma560": puma560, "planar_2r": planar_2r, "ur5e": ur5e, "ur10e": ur10e, "panda": panda,
           "kr6_r900": kr6_r900}


def builtin_source(name: str) -> str | None:
    """The first paragraph after the title of the built-in arm's docstring: where its numbers come
    from (None for a name that is not built in)."""
    make = BUILTIN.get(name)
    if make is None:
        return None
    doc = (make.__doc__ or "").strip().split("\n\n")
    body = doc[1] if len(doc) > 1 else doc[0]
    return " ".join(line.strip() for line in body.splitlines()).replace("``", "")


def builtin_robot(name: str) -> Robot | None:
    """The built-in arm called ``name`` (see :data:`BUILTIN`), or None; its ``source`` says it is
    that built-in arm and cites where its numbers come from."""
    from .source import RobotSource

    make = BUILTIN.get(name)
    if make is None:
        return None
    return make().replace(source=RobotSource("builtin", name=name, citation=builtin_source(name)))
