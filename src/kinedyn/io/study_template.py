"""Study files to edit: the report's study as a commented TOML file (``kinedyn init-study FILE``) and a
study of any arm (``kinedyn init-study FILE --robot ARM``), each read back by
:func:`kinedyn.io.study.load_study`."""

from __future__ import annotations

import math

from ..model import Robot
from ..planning.study import SECTIONS
from .config import _toml_str
from .study import study_from_toml


def study_template() -> str:
    """The report's study as a commented TOML file; :func:`load_study` reads it back to
    :func:`default_study`."""
    return _TEMPLATE.replace("@SECTIONS@", "[" + ", ".join(f'"{k}"' for k in SECTIONS) + "]")


_TEMPLATE = '''\
# kinedyn study file: the original report's study of the RRR arm.
# Run it with:  kinedyn analyze THIS_FILE -o out/
# Units are SI (m, rad, s, kg). Unknown keys are errors, so a typo is caught, not ignored.

title = "RRR arm: kinematics, trajectory and dynamics"
angle_unit = "rad"        # or "deg": then every angle below is in degrees (joint values, vmax/amax of
                          # revolute joints in deg/s and deg/s^2, start_angle, sweep, the [robot]'s angles)
dt = 0.01                 # s, sampling step of every motion

# The robot: a robot file (see `kinedyn init`), relative to this file ...
#   robot = "my_arm.toml"      (or a URDF file, or a built-in arm: "ur5e", "ur10e", "panda", "kr6_r900", "puma560")
# ... or the robot inline, in the same schema. This is the report's arm, L = (1, 3, 3) m.
[robot]
name = "RRR arm of the report (waist, shoulder, elbow)"
convention = "mdh"        # modified (Craig) DH: Rx(alpha) Tx(a) Rz(theta) Tz(d) per row

[[robot.link]]            # waist
alpha = 0.0
a = 0.0
d = 1.0
mass = 0.05
com = [0.0, 0.0, -0.5]
inertia = "isotropic"     # the report's m L^2/12 about every axis

[[robot.link]]            # shoulder
alpha = 1.5707963267948966
a = 0.0
d = 0.0
offset = 1.5707963267948966
mass = 0.05
com = [1.5, 0.0, 0.0]     # L2 / 2: the middle of the upper arm, which the next row's a = L2 spans
inertia = "isotropic"     # (the shorthand's bar length is 2 |com|: change com with the length)

[[robot.link]]            # elbow
alpha = 0.0
a = 3.0                   # L2 (move link 2's com with it)
d = 0.0
mass = 0.05
com = [1.5, 0.0, 0.0]     # L3 / 2: the middle of the forearm, which the tool's a = L3 spans
inertia = "isotropic"

[robot.tool]              # the hand, L3 = 3 m along the forearm (move link 3's com with it)
alpha = 0.0
a = 3.0
d = 0.0

# Section 2: forward kinematics, the animated sweep q(t) = sweep_to * t / duration from q = 0.
[fk]
sweep_to = [1.0471975511965976, 1.0471975511965976, 1.0471975511965976]   # pi/3 each
duration = 1.0

# Section 3: inverse kinematics of these hand positions (every branch), and the hand on a circle.
[ik]
points = [[1.3, 1.3, 1.3], [2.0, 2.5, 2.5]]

[ik.circle]
center = [1.5, 1.5, 2.0]
radius = 1.0
normal = [0.0, 0.0, 1.0]
duration = 4.0
branches = ["front-up", "front-down"]    # one animation per elbow branch

# Sections 4-6: motions. kind = "joint" (from/to hand positions through IK, or from_q/to_q joint
# values; profile cubic | quintic | trapezoidal), "via" (points or points_q with durations; method
# spline | quintic-blend), "line" (from or from_q, to) or "circle" (center, radius, normal, start_angle, sweep);
# a line or circle takes hand_speed (m/s) and/or hand_acc (m/s^2) instead of duration, to be timed so;
# on a 6-joint arm it also holds the tool's orientation: rpy = [roll, pitch, yaw] (the start's) and,
# to turn it along the path, to_rpy (the end's); on a 4-axis pitch arm the tool's pitch (rad): one
# angle, or [start, end]. A joint motion takes rpy (and to_rpy) too, on an arm of 4 joints or more:
# tool poses at from and to, solved by the pose IK; and near = true to pick each hand point's solution
# by nearness (the first nearest the rest pose) instead of the default branch.
[[motion]]
name = "report motion"
kind = "joint"
from = [1.3, 1.3, 1.3]
to = [2.0, 2.5, 2.5]
profile = "cubic"
duration = 1.0
branch = "front-down"     # the report's branch: q3 > 0 and theta1 = atan2(y, x)

[sections]
include = @SECTIONS@

[output]
formats = ["html", "md", "png", "svg", "gif", "csv", "json"]   # also "mp4" (needs ffmpeg)
dpi = 150
fps = 20
animation = true
'''


def robot_study_template(robot: Robot, ref: str, tip: str | None = None, folder=".", deg: bool = False) -> str:
    """A commented study of ``robot`` to edit (``kinedyn init-study FILE --robot ARM``), which
    :func:`load_study` reads back: the robot named as ``ref`` (a built-in arm's name, or a robot file's
    path relative to the study's ``folder``; ``tip`` the chain's end of a URDF), written in degrees with
    ``deg`` (``angle_unit = "deg"``: the joint values and rpy of revolute joints; a degree robot file's
    study, so that it reads in the unit of its robot), the forward-kinematics sweep of :func:`sweep_to`
    (pi/3 on a revolute joint, half the travel of a prismatic one, within the limits), the IK points the
    study model chooses for the arm (:func:`kinedyn.planning.default_ik_points`: tool poses on an arm of 6
    joints or more, so that the IK table shows every solution), and one motion between them that the
    planner can carry out: a line from the first pose to the second on an arm that has Cartesian paths,
    else a joint motion (between the hand points, or between their IK solutions).

    Where none of these can be planned (the report's points scaled to the arm lie outside a SCARA's
    short vertical travel or a planar arm's plane, say), the IK points are the hand at two joint
    vectors inside the joint limits (:func:`reachable_points`), and the motion goes between them; only
    when that fails too is the study written with no motion, and a comment saying so."""
    from ..planning.study import default_ik_choice, reachable_points

    points, rpy, fractions = default_ik_choice(robot)
    why = _IK_CHOSEN if fractions is None else _IK_REACHED.format(fa=fractions[0], fb=fractions[1])
    text = _robot_study(robot, ref, tip, folder, deg, points, rpy, why)
    if text is not None:
        return text
    for (fa, fb), pair in reachable_points(robot):
        text = _robot_study(robot, ref, tip, folder, deg, pair, None, _IK_REACHED.format(fa=fa, fb=fb))
        if text is not None:
            return text
    return _robot_study(robot, ref, tip, folder, deg, points, rpy, why, none_ok=True)


def sweep_to(robot: Robot) -> list:
    """The end of the forward-kinematics sweep from q = 0 (rad, m): pi/3 on a revolute joint (its nearer limit
    where pi/3 lies past it and 0 within), half the travel from 0 of a prismatic joint (towards its larger
    side; 0.1 of the reach without limits), to the millimetre."""
    out = []
    for lk, (lo, hi) in zip(robot.links, robot.joint_limits, strict=True):
        if lk.is_revolute:
            x = math.pi / 3
            if lo <= 0 <= hi and x > hi:
                x = float(hi)
        else:
            side = hi if abs(hi) >= abs(lo) else lo
            x = 0.1 * robot.reach if not math.isfinite(side) else 0.5 * side
            x = round(x, 3) + 0.0
        out.append(x)
    return out


_IK_CHOSEN = ("chosen for this arm: in front of it (the side it reaches to at q = 0), the tool pointing down on an\n"
              "# arm of 6 joints or more. Put yours here.")
_IK_REACHED = ("where the hand is at two joint vectors inside the joint limits (at {fa:g} and {fb:g} of each\n"
               "# joint's range): the report's points scaled to this arm are out of its reach. Put yours here.")


def _robot_study(robot, ref, tip, folder, deg, points, rpy, ikwhy, none_ok=False):
    """The study text with these IK points and the first of their motions that the planner carries out, or
    None when none can be planned (with ``none_ok``: the text with no motion and a comment saying so)."""
    from ..transforms import homogeneous, rpy_to_matrix

    def vec(v):
        return "[" + ", ".join(repr(float(x) + 0.0) for x in v) + "]"

    def joints(q):  # joint values (SI) in the study's unit: degrees for revolute joints with deg
        if not deg:
            return vec(q)
        return "[" + ", ".join(degrees_text(x) if rev else repr(float(x) + 0.0)
                               for x, rev in zip(q, robot.revolute, strict=True)) + "]"

    def angles(r):  # roll, pitch, yaw (SI) in the study's unit
        return "[" + ", ".join(degrees_text(x) for x in r) + "]" if deg else vec(r)

    if tip is None:
        head = f"robot = {_toml_str(ref)}" + ("            # a built-in arm" if ref == robot_key(ref) else
                                              "     # a robot file (TOML or URDF); a relative path starts "
                                              "at this file's folder")
        table = ""
    else:
        head = ""
        table = (f"\n[robot]                   # a URDF file and the link that ends its chain\n"
                 f"urdf = {_toml_str(ref)}\ntip = {_toml_str(tip)}")
    ik = [f"points = [{', '.join(vec(p) for p in points)}]"]
    if rpy is not None:
        ik.append(f"rpy = [{', '.join(angles(r) for r in rpy)}]      # the tool's roll, pitch, yaw at each point")
    a, b = points
    motions = []
    if rpy is not None:
        motions.append(f'name = "pose to pose"\nkind = "line"\nfrom = {vec(a)}\nrpy = {angles(rpy[0])}\nto = {vec(b)}\n'
                       f'to_rpy = {angles(rpy[1])}\nprofile = "quintic"\nduration = 2.0')
        sols = [ik_solve(robot, homogeneous(rpy_to_matrix(r), p)) for p, r in zip(points, rpy, strict=True)]
    else:
        motions.append(f'name = "point to point"\nkind = "joint"\nfrom = {vec(a)}\nto = {vec(b)}\n'
                       'profile = "quintic"\nduration = 1.0')
        sols = [ik_solve(robot, p) for p in points]
    if all(q is not None for q in sols):
        motions.append(f'name = "{"pose to pose" if rpy is not None else "point to point"}"\nkind = "joint"\n'
                       f'from_q = {joints(sols[0])}\nto_q = {joints(sols[1])}\nprofile = "quintic"\n'
                       f'duration = {"2.0" if rpy is not None else "1.0"}')
    title = f"{robot.name}: kinematics, trajectory and dynamics"
    sweep = sweep_to(robot)
    third = _DEG_WORDS["third"] if deg else _RAD_WORDS["third"]
    what = (f"{third} each" if all(robot.revolute) and all(abs(x - math.pi / 3) < 1e-12 for x in sweep) else
            f"{third} on a revolute joint (within its limits), half a prismatic one's travel")
    sizing = _sizing_comment(robot)
    for motion in [*motions, None]:
        if motion is None and not none_ok:
            return None
        body = (f"[[motion]]\n{motion}\n" if motion is not None else
                "# [[motion]]: none of this arm's simple motions between the IK points could be planned; add yours\n")
        text = _ROBOT_TEMPLATE.format(name=robot.name, title=_toml_str(title), head=head, table=table,
                                      sweep=joints(sweep), sweepwhat=what, ik="\n".join(ik), motion=body,
                                      ikwhy=ikwhy, sizing=sizing,
                                      **(_DEG_WORDS if deg else _RAD_WORDS),
                                      sections="[" + ", ".join(f'"{k}"' for k in SECTIONS) + "]",
                                      ikwhat="these tool poses (every solution of each)" if rpy is not None else
                                      "these hand positions (every solution of each)")
        if motion is None:
            return text
        from ..errors import KinedynError
        from ..planning import plan_study

        try:
            plan_study(study_from_toml(text, folder=folder))
            return text
        except KinedynError:  # this candidate motion cannot be planned: the next
            continue
    return None


def _sizing_comment(robot) -> str:
    """For an arm with prismatic joints: the commented ``[[sizing.transmission]]`` each needs to be sized."""
    sliders = [i + 1 for i, r in enumerate(robot.revolute) if not r]
    if not sliders:
        return ""
    tables = "\n".join(f"# [[sizing.transmission]]\n# joint = {j}\n# lead = 0.02               # m per revolution "
                        "of a ball or lead screw; or radius = 0.015 (m) of a belt\n"
                        "#                           # pulley or rack pinion\n# efficiency = 0.9\n"
                        "# inertia = 0.0             # kg m^2, the screw shaft (pulley, pinion) about its axis"
                        for j in sliders)
    joints = ", ".join(map(str, sliders))
    many = len(sliders) > 1
    return (f"\n# Motor sizing (kinedyn size, the report's \"Motor selection\"): joint{'s' if many else ''} "
            f"{joints} slide{'' if many else 's'}; a motor drives a slider\n"
            "# through a screw or a belt pulley / rack pinion. Give yours (docs/sizing.md), else it is not sized; a\n"
            "# screw's critical speed, buckling and life are checked with diameter, root_diameter, length (m),\n"
            "# fixity and load_rating (N) in its table; screws = \"example\" with length picks it from a catalogue:\n"
            f"{tables}\n")


def degrees_text(x: float) -> str:
    """An angle ``x`` (rad) in degrees as a study file writes it: the shortest rounding that reads back to ``x``
    itself (``60.0`` for pi/3, not 59.99999999999999), else every digit."""
    d = math.degrees(x)
    for digits in range(13):
        r = round(d, digits) + 0.0
        if math.radians(r) == x:
            return repr(r)
    return repr(d + 0.0)


def robot_key(name: str) -> str | None:
    """``name`` when it is a built-in arm's name (as a study's ``robot`` key takes it), else None."""
    from ..model.presets import BUILTIN

    return name if name in BUILTIN else None


def ik_solve(robot, target):
    """The first valid IK solution (n,) of ``target`` on ``robot`` (the nearest of a redundant arm), or None."""
    import numpy as np

    from ..kinematics import ik

    sol = ik(robot, target)
    valid = np.flatnonzero(np.asarray(sol.valid).reshape(-1))
    return None if valid.size == 0 else np.asarray(sol.q).reshape(-1, robot.dof)[valid[0]]


_ROBOT_TEMPLATE = '''\
# kinedyn study file: a study of the {name}, to edit (kinedyn init-study --robot).
# Run it with:  kinedyn analyze THIS_FILE -o out/
# Units are {units}. Unknown keys are errors, so a typo is caught, not ignored.

title = {title}
angle_unit = {unit_line}
dt = 0.01                 # s, sampling step of every motion
{head}{table}

# Section 2: forward kinematics, the animated sweep q(t) = sweep_to * t / duration from q = 0.
[fk]
sweep_to = {sweep}   # {sweepwhat}
duration = 1.0

# Section 3: inverse kinematics of {ikwhat},
# {ikwhy}
[ik]
{ik}

# Sections 4-6: motions. kind = "joint" (from/to hand positions through IK, or from_q/to_q joint
# values; profile cubic | quintic | trapezoidal), "via" (points or points_q with durations; method
# spline | quintic-blend), "line" (from or from_q, to) or "circle" (center, radius, normal, start_angle, sweep);
# a line or circle takes hand_speed (m/s) and/or hand_acc (m/s^2) instead of duration, to be timed so;
# on an arm of 5 joints or more it also holds the tool's orientation: rpy = [roll, pitch, yaw] (the
# start's) and, to turn it along the path, to_rpy (the end's); on a 4-axis pitch arm the tool's pitch
# ({au}): one angle, or [start, end]. A joint motion takes rpy (and to_rpy) too, on an arm of 4 joints
# or more: tool poses at from and to, solved by the pose IK; and near = true to pick each hand point's
# solution by nearness (the first nearest the rest pose) instead of the default branch.
{motion}{sizing}
[sections]
include = {sections}

[output]
formats = ["html", "md", "png", "svg", "gif", "csv", "json"]   # also "mp4" (needs ffmpeg)
dpi = 150
fps = 20
animation = true
'''

# The words of the template that follow its angle_unit.
_RAD_WORDS = {"units": "SI (m, rad, s, kg)", "third": "pi/3", "au": "rad",
              "unit_line": '"rad"        # or "deg": then every angle below is in degrees (joint values, vmax/amax of\n'
                           '                          # revolute joints in deg/s and deg/s^2, start_angle, sweep, rpy)'}
_DEG_WORDS = {"units": "m, deg, s, kg", "third": "60 deg", "au": "deg",
              "unit_line": '"deg"        # or "rad": then every angle below is in radians (joint values, vmax/amax of\n'
                           '                          # revolute joints in rad/s and rad/s^2, start_angle, sweep, rpy)'}
