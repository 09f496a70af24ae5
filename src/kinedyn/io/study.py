"""Study files (TOML): a robot, its motions and what the report should contain.

The report's own study is :func:`default_study`; :func:`kinedyn.io.study_template.study_template` writes
it as a commented file that :func:`load_study` reads back to the same study. Schema::

    title = "..."
    angle_unit = "rad"            # or "deg": every angle of the study (joint values, vmax/amax of revolute
                                  # joints in deg/s and deg/s^2, start_angle, sweep, an inline robot's angles);
                                  # default: the robot file's angle_unit (rad for URDF and built-in arms)
    dt = 0.01                     # s, sampling step of every motion
    robot = "arm.toml"            # a robot file, TOML or URDF (relative to the study file), or a
                                  # [robot] table in the robot schema; default: the report's arm
                                  # (a URDF tree with branches: [robot] urdf = "arm.urdf", tip = "tool0")
    [fk]                          # section 2: the animated sweep q(t) = to * t / duration from q = 0
    sweep_to = [1.0472, 1.0472, 1.0472]
    duration = 1.0
    [ik]                          # section 3
    points = [[1.3, 1.3, 1.3], [2.0, 2.5, 2.5]]   # hand positions, m (default: chosen for the arm)
    # rpy = [[r, p, y], ...]      # an arm of 6 joints or more: the tool's orientation at each point
                                  # (URDF fixed axes), which makes them tool poses (every solution)
    [ik.circle]                   # the hand on a circle, one animation per branch
    center = [1.5, 1.5, 2.0]
    radius = 1.0
    normal = [0.0, 0.0, 1.0]
    duration = 4.0
    branches = ["front-up", "front-down"]
    [[motion]]                    # sections 4-6, one table per motion
    name = "report motion"
    kind = "joint"                # "joint" | "via" | "line" | "circle"
    from = [1.3, 1.3, 1.3]        # hand positions (IK on `branch`) or from_q / to_q joint values
    to = [2.0, 2.5, 2.5]
    profile = "cubic"             # joint: cubic | quintic | trapezoidal; line/circle: their time scaling
    duration = 1.0
    branch = "front-down"
    # rpy = [r, p, y], to_rpy:    line/circle on a 6-joint arm: the tool's orientation at the start
                                  # (held) and at the end (slerped to it); rad
    # pitch = p or [p0, p1]:      line/circle on a 4-axis pitch arm: the tool's pitch (held, or
                                  # from p0 to p1); rad; without it the start's as kinedyn ik solves
                                  # the point (-90 deg where its branch can point down), held
    # from_q = [q1, ...]:         a line's start at joint values instead of from (and rpy): it starts
                                  # there (a numerically continued arm, such as the Panda) or keeps
                                  # their branch (no branch key then)
    # rpy = [r, p, y], to_rpy:    joint, on an arm of 4 joints or more: tool poses at from and to
                                  # (to keeps rpy's without to_rpy), solved by the pose IK
    # near = true or [q1, ...]:   joint, via: each hand point's solution by nearness (the first
                                  # nearest the rest pose, or these joints), not the default branch
    [sections]
    include = ["arm", "fk", "ik", "trajectory", "dynamics", "requirements", "sizing", "errata"]
    [output]
    formats = ["html", "md", "png", "svg", "gif", "csv", "json"]
    dpi = 150
    fps = 20
    animation = true
    [sizing]                      # motor and gearbox selection (kinedyn size), see docs/sizing.md
    catalog = "motors.csv"
    safety = 1.5
    dwell = [0.5]

The study model itself (:class:`Study`, :class:`Motion`, :class:`Circle`) lives in
:mod:`kinedyn.planning.study`; this module reads files into it, and the planner checks its branch
labels (:func:`kinedyn.planning.check_study_branches`).

Unknown keys and bad values are one-line :class:`~kinedyn.io.config.ConfigError` messages naming the
file, the table and the key.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from .._checks import check_work, text
from ..errors import WorkLimitError
from ..kinematics.inverse_analytic import canonical_branch
from ..model import Robot, rrr
from ..planning.study import (  # the study model; this module reads files into it
    FORMATS,
    JOINT_PROFILES,
    MOTION_KINDS,
    PATH_PROFILES,
    REPORT_MOTION,
    SECTIONS,
    Circle,
    Motion,
    Study,
    check_study_branches,
    default_study,
)
from .config import (
    ConfigError,
    _check_keys,
    _choice,
    _Context,
    _finite,
    _is_number,
    _number,
    _show,
    _toml_str,
    _vector,
    parse_toml,
    read_text_file,
    robot_from_dict,
)

__all__ = ["FORMATS", "JOINT_PROFILES", "MOTION_KINDS", "PATH_PROFILES", "REPORT_MOTION", "SECTIONS", "Circle",
           "ConfigError", "Motion", "Study", "default_study", "load_study", "study_from_dict", "study_from_toml"]

_TOP = ("title", "angle_unit", "dt", "robot", "fk", "ik", "motion", "sections", "output", "sizing")
_MOTION_KEYS = ("name", "kind", "from", "to", "from_q", "to_q", "profile", "duration", "branch", "vmax",
                "amax", "points", "points_q", "durations", "method", "center", "radius", "normal",
                "start_angle", "sweep", "hand_speed", "hand_acc", "rpy", "to_rpy", "pitch", "near")


# ------------------------------------------------------------------------------------------------
def load_study(path) -> Study:
    """Read a study file. Relative robot paths resolve from the study file's folder."""
    path = Path(os.fspath(path))
    return study_from_toml(read_text_file(path), source=str(path), folder=path.parent)


def study_from_toml(text: str, source: str = "<string>", folder=".") -> Study:
    return study_from_dict(parse_toml(text, source), source=source, folder=Path(folder))


def study_from_dict(data: dict, source: str = "<dict>", folder=Path(".")) -> Study:
    ctx = _Context(source)
    if "link" in data and "motion" not in data:
        ctx.fail(None, "this is a robot description ([[link]] tables), not a study: a study names it, "
                 "robot = \"FILE\" (`kinedyn init-study FILE` writes one to edit); `kinedyn robot FILE` shows it")
    _check_keys(ctx, data, _TOP, None)
    kw: dict = {"source": source}
    if "title" in data:
        _name(ctx, data["title"], "title", None)
        kw["title"] = data["title"]
    if "dt" in data:
        kw["dt"] = _positive(ctx, data, "dt", None)
    # every angle below (joint values, rates, a circle's angles, an inline robot's) in this unit: the
    # study's angle_unit, else its robot's (a robot file in degrees: the study's from_q are degrees too)
    ctx.scale = _choice(ctx, data, "angle_unit", None, ("rad", "deg"), "rad")
    robot = _robot(ctx, data.get("robot"), folder)
    kw["robot"] = robot
    if "angle_unit" not in data:
        ctx.scale = _robot_angle_unit(data.get("robot"), folder)
    kw["angle_unit"] = ctx.scale
    n = robot.dof
    if "fk" in data:
        t = _table(ctx, data, "fk", None)
        _check_keys(ctx, t, ("sweep_to", "duration"), "fk")
        if "sweep_to" in t:
            kw["sweep_to"] = tuple(_joints(ctx, t, "sweep_to", "fk", robot))
        if "duration" in t:
            kw["sweep_duration"] = _positive(ctx, t, "duration", "fk")
    elif n != 3:
        kw["sweep_to"] = tuple([math.pi / 3] * n)
    if "ik" in data:
        t = _table(ctx, data, "ik", None)
        _check_keys(ctx, t, ("points", "rpy", "circle"), "ik")
        if "points" in t:
            kw["ik_points"] = _points(ctx, t, "points", "ik", 3)
        if "rpy" in t:
            _ik_rpy(ctx, t, robot, kw)
        if "circle" in t:
            c = _table(ctx, t, "circle", "ik")
            where = "ik.circle"
            _check_keys(ctx, c, ("center", "radius", "normal", "duration", "branches"), where)
            base = Circle()
            kw["circle"] = Circle(
                center=tuple(_vector(ctx, c, "center", where, 3)) if "center" in c else base.center,
                radius=_positive(ctx, c, "radius", where) if "radius" in c else base.radius,
                normal=tuple(_vector(ctx, c, "normal", where, 3)) if "normal" in c else base.normal,
                duration=_positive(ctx, c, "duration", where) if "duration" in c else base.duration,
                branches=(tuple(canonical_branch(b) for b in _strings(ctx, c, "branches", where))
                          if "branches" in c else base.branches))
    motions = data.get("motion", [])
    if not isinstance(motions, list):
        ctx.fail(None, "motion must be an array of tables: write [[motion]]")
    kw["motions"] = tuple(_motion(ctx, i, m, robot) for i, m in enumerate(motions, 1))
    if "sections" in data:
        t = _table(ctx, data, "sections", None)
        _check_keys(ctx, t, ("include",), "sections")
        if "include" in t:
            inc = _strings(ctx, t, "include", "sections")
            for s in inc:
                if s not in SECTIONS:
                    ctx.fail("sections", f"unknown section {_toml_str(s)} in include (known: "
                                         f"{', '.join(SECTIONS)})")
            kw["sections"] = tuple(s for s in SECTIONS if s in inc)
    if "output" in data:
        t = _table(ctx, data, "output", None)
        _check_keys(ctx, t, ("formats", "dpi", "fps", "animation"), "output")
        if "formats" in t:
            fm = _strings(ctx, t, "formats", "output")
            for f in fm:
                if f not in FORMATS:
                    ctx.fail("output", f"unknown format {_toml_str(f)} in formats (known: {', '.join(FORMATS)})")
            kw["formats"] = fm
        for key, lo, hi in (("dpi", 30, 600), ("fps", 1, 60)):
            if key in t:
                v = t[key]
                if not isinstance(v, int) or isinstance(v, bool) or not lo <= v <= hi:
                    ctx.fail("output", f"{key} must be a whole number from {lo} to {hi}, got {_show(v)}")
                kw[key] = v
        if "animation" in t:
            if not isinstance(t["animation"], bool):
                ctx.fail("output", f"animation must be true or false, got {_show(t['animation'])}")
            kw["animation"] = t["animation"]
    if "sizing" in data:
        from .catalog import sizing_spec

        kw["sizing"] = sizing_spec(ctx, data["sizing"], folder, len(kw["motions"]))
    _check_branches(ctx, robot, kw)
    _check_steps(ctx, kw)
    return Study(**kw)


def _check_branches(ctx, robot, kw) -> None:
    """Every branch label one of the arm's (the planner's check), else a one-line error naming where."""
    branches = kw["circle"].branches if "circle" in kw else ()
    problem = check_study_branches(robot, kw["motions"], branches)
    if problem is not None:
        ctx.fail(*problem)


def _check_steps(ctx, kw) -> None:
    """dt must resolve every motion: at least 10 steps, or its peaks and torques would be guesses."""
    dt = kw.get("dt", Study.dt)
    spans = [(m.duration if m.duration is not None else sum(m.durations or ()), f"motion {i} ({m.name})")
             for i, m in enumerate(kw["motions"], 1)]
    spans.append((kw.get("sweep_duration", Study.sweep_duration), "the fk sweep"))
    circle = kw.get("circle", Circle())
    if circle is not None:
        spans.append((circle.duration, "the ik circle"))
    n = kw["robot"].dof
    for duration, what in spans:
        if duration and dt > duration / 10:
            ctx.fail(None, f"dt = {dt:g} s is too coarse for {what}, which lasts {duration:g} s: give dt <= "
                           f"{duration / 10:g} s (at least 10 steps)")
        if duration:
            try:  # before anything is allocated: q, q', q'' per sample
                check_work(duration / dt + 1, 3 * n, f"dt = {dt:g} s over {what}, {duration:g} s,")
            except WorkLimitError as exc:
                raise WorkLimitError(f"{ctx.source}: {exc}") from None


def _joints(ctx, t, key, where, robot) -> list[float]:
    """One value per joint (positions, or rates for vmax/amax), in SI: with the study's angle_unit = "deg"
    the revolute joints' values are degrees (deg/s, deg/s^2); prismatic joints' are m."""
    v = _vector(ctx, t, key, where, robot.dof)
    if ctx.scale != "deg":
        return v
    return [math.radians(x) if rev else x for x, rev in zip(v, robot.revolute, strict=True)]


def _joint_points(ctx, t, key, where, robot) -> tuple:
    """Joint-space points (``points_q``), each converted as :func:`_joints` does."""
    pts = _points(ctx, t, key, where, robot.dof)
    if ctx.scale != "deg":
        return pts
    return tuple(tuple(math.radians(x) if rev else x for x, rev in zip(p, robot.revolute, strict=True))
                 for p in pts)


def _name(ctx, value, key, where) -> str:
    """A title or motion name: a string a terminal prints as it is (no control characters)."""
    if not isinstance(value, str):
        ctx.fail(where, f"{key} must be a string, got {_show(value)}")
    try:
        return text(value, key, ConfigError)
    except ConfigError as exc:
        ctx.fail(where, str(exc))


def _table(ctx, data, key, where) -> dict:
    v = data[key]
    if not isinstance(v, dict):
        ctx.fail(where, f"{key} must be a table, got {_show(v)}")
    return v


def _positive(ctx, t, key, where) -> float:
    x = _number(ctx, t, key, where)
    if x <= 0:
        ctx.fail(where, f"{key} must be > 0, got {_show(t[key])}")
    return x


def _strings(ctx, t, key, where) -> tuple:
    v = t[key]
    if not isinstance(v, list) or not all(isinstance(s, str) for s in v):
        ctx.fail(where, f"{key} must be a list of strings, got {_show(v)}")
    return tuple(v)


def _points(ctx, t, key, where, n) -> tuple:
    v = t[key]
    ok = isinstance(v, list) and len(v) >= 1 and all(
        isinstance(p, list) and len(p) == n and all(_is_number(x) and _finite(x) for x in p) for p in v)
    if not ok:
        ctx.fail(where, f"{key} must be a list of points of {n} finite numbers each, got {_show(v)}")
    return tuple(tuple(float(x) for x in p) for p in v)


def _ik_rpy(ctx, t, robot, kw) -> None:
    """``[ik] rpy``: the tool's (roll, pitch, yaw) at each of the points (the study's angle unit), which
    makes them tool poses; an arm of 6 joints or more, one per point."""
    if robot.dof < 6:
        ctx.fail("ik", f"rpy makes the points tool poses, which take an arm of 6 joints or more; this robot has "
                       f"{robot.dof}: drop it")
    if "ik_points" not in kw:
        ctx.fail("ik", "rpy gives the tool's orientation at each of the points: give points too")
    rpy = _points(ctx, t, "rpy", "ik", 3)
    if len(rpy) != len(kw["ik_points"]):
        ctx.fail("ik", f"rpy must give one [roll, pitch, yaw] per point: {len(kw['ik_points'])} points, got "
                       f"{len(rpy)}")
    if ctx.scale == "deg":
        rpy = tuple(tuple(math.radians(x) for x in r) for r in rpy)
    kw["ik_rpy"] = rpy


def _robot_angle_unit(value, folder) -> str:
    """The unit a study without its own ``angle_unit`` is read and reported in: its robot's, an inline ``[robot]``
    table's ``angle_unit`` or a TOML robot file's; "rad" for a URDF file, a built-in arm or none."""
    if isinstance(value, dict) and "urdf" not in value:
        unit = value.get("angle_unit", "rad")
    elif isinstance(value, str) and value.endswith(".toml"):
        p = Path(value) if Path(value).is_absolute() else folder / value
        data = parse_toml(read_text_file(p), str(p))  # read once already, by load_robot
        unit = data.get("angle_unit", "rad")
    else:
        unit = "rad"
    return unit if unit in ("rad", "deg") else "rad"


def _robot(ctx, value, folder) -> Robot:
    if value is None:
        return rrr()
    if isinstance(value, str):
        from ..model.presets import BUILTIN, builtin_robot
        from .config import load_robot

        p = Path(value)
        p = p if p.is_absolute() else folder / p
        if not p.is_file():
            if value in BUILTIN:
                return builtin_robot(value)
            ctx.fail(None, f"robot: file {value!r} not found (looked for {p}); the built-in arms are "
                           + ", ".join(BUILTIN))
        return load_robot(p)
    if isinstance(value, dict) and "urdf" in value:  # [robot] urdf = "arm.urdf", tip = "tool0"
        from .config import load_robot

        _check_keys(ctx, value, ("urdf", "tip"), "robot")
        for key in ("urdf", "tip"):
            if key in value and not isinstance(value[key], str):
                ctx.fail("robot", f"{key} must be a string, got {_show(value[key])}")
        p = Path(value["urdf"])
        p = p if p.is_absolute() else folder / p
        if not p.is_file():
            ctx.fail("robot", f"urdf file {value['urdf']!r} not found (looked for {p})")
        return load_robot(p, tip=value.get("tip"))
    if isinstance(value, dict):
        if "angle_unit" not in value:  # an inline robot is written in the study's unit unless it says its own
            value = {"angle_unit": ctx.scale, **value}
        return robot_from_dict(value, source=f"{ctx.source}: robot", default_name="robot", link_table="robot.link")
    ctx.fail(None, f"robot must be a file name or a [robot] table, got {_show(value)}")


def _pitch(ctx, m, where, kw, robot):
    """A motion's ``pitch``: the tool's pitch at its hand points, one number (every hand point) or a
    list of one per hand point (from, via points, to); rad, or deg with angle_unit = "deg". The arm
    must take a pitch (a waist and three parallel pitch axes); stored in rad."""
    from ..planning import pitch_problem

    count = (1 if "start" in kw else 0) + (1 if "end" in kw else 0) + len(kw.get("points") or ())
    if count == 0:
        ctx.fail(where, "pitch sets the tool's pitch at hand positions (from, to, points); this motion is given "
                        "in joint values")
    v = m["pitch"]
    deg = getattr(ctx, "scale", None) == "deg"
    unit, bound = ("deg", 180.0) if deg else ("rad", math.pi)
    values = v if isinstance(v, list) else [v]
    if not isinstance(v, list) and not _is_number(v) or isinstance(v, list) and len(v) != count:
        ctx.fail(where, f"pitch must be an angle ({unit}) or a list of {count} (one per hand point), got {_show(v)}")
    for x in values:
        if not _is_number(x) or not _finite(x):
            ctx.fail(where, f"pitch must be finite angles ({unit}), got {_show(v)}")
        if abs(x) > bound:
            hint = ' (an angle in degrees? then write angle_unit = "deg" at the top)' if not deg else ""
            ctx.fail(where, f"pitch must be within +-{bound:g} {unit}, got {_show(x)}{hint}")
    problem = pitch_problem(robot)
    if problem is not None:
        ctx.fail(where, f"pitch: {problem}")
    out = tuple(math.radians(float(x)) if deg else float(x) for x in values)
    return out[0] if not isinstance(v, list) else out


def _pose_ends(ctx, m, where, kw, robot) -> None:
    """A joint motion's ``rpy`` / ``to_rpy``: the tool's orientation at the hand ends (roll, pitch, yaw, URDF
    fixed axes; the study's angle unit), which makes them tool poses solved by the arm's pose IK. ``rpy`` is
    the start's (``from``), ``to_rpy`` the end's (``to``; without it the end keeps ``rpy``'s orientation)."""
    if robot.dof <= 3:
        key = "rpy" if "rpy" in m else "to_rpy"
        ctx.fail(where, f"{key}: this {robot.dof}-joint arm places its tool point only; it cannot also choose the "
                        "tool's orientation (drop it)")
    if "pitch" in m:
        ctx.fail(where, "pitch and rpy both give the tool's orientation at the hand points: give one (pitch for a "
                        "point with the tool's pitch, rpy for a whole pose)")
    if "rpy" in m:
        if "start" not in kw:
            ctx.fail(where, "rpy is the tool's orientation at the start, a hand position: give from (not from_q) "
                            "with it, or to_rpy for the end's alone")
        kw["rpy"] = tuple(_vector(ctx, m, "rpy", where, 3, angle=True))
    if "to_rpy" in m:
        if "end" not in kw:
            ctx.fail(where, "to_rpy is the tool's orientation at the end, a hand position: give to (not to_q) with it")
        if "start" in kw and "rpy" not in m:
            ctx.fail(where, "to_rpy is the end's orientation; from is a hand position: give the start's with rpy "
                            "too (or start at joint values, from_q)")
        kw["to_rpy"] = tuple(_vector(ctx, m, "to_rpy", where, 3, angle=True))
    elif "end" not in kw and "start" not in kw:
        ctx.fail(where, "rpy gives the tool's orientation at hand positions (from, to)")


def _near(ctx, m, where, kw, robot):
    """A motion's ``near``: true (each hand point's solution by nearness, the first nearest the rest pose) or
    joint values (the first nearest them; the study's angle unit), false (the default rule)."""
    v = m["near"]
    hand = "start" in kw or "end" in kw or "points" in kw
    if not hand:
        ctx.fail(where, "near chooses the hand points' solutions; this motion is given in joint values: drop near")
    if isinstance(v, bool):
        return v or None
    if not isinstance(v, list):
        ctx.fail(where, f"near must be true, false or a list of {robot.dof} joint values, got {_show(v)}")
    if "start_q" in kw or "end_q" in kw:
        ctx.fail(where, "near: the hand point next to joint values given as such is solved nearest them; write near "
                        "= true (or leave it out), not joint values")
    return tuple(_joints(ctx, m, "near", where, robot))


def _motion(ctx, i, m, robot) -> Motion:
    where = f"motion {i}"
    if not isinstance(m, dict):
        ctx.fail(where, "must be a table")
    _check_keys(ctx, m, _MOTION_KEYS, where)
    name = _name(ctx, m.get("name", f"motion {i}"), "name", where)
    if not isinstance(name, str):
        ctx.fail(where, f"name must be a string, got {_show(name)}")
    kind = _choice(ctx, m, "kind", where, MOTION_KINDS, "joint")
    kw: dict = {"name": name, "kind": kind}
    if kind in ("line", "circle"):
        _cartesian_keys(ctx, m, kind, robot, where, kw)
    allowed = {
        "joint": {"name", "kind", "from", "to", "from_q", "to_q", "profile", "duration", "branch", "vmax",
                  "amax", "pitch", "rpy", "to_rpy", "near"},
        "via": {"name", "kind", "points", "points_q", "durations", "method", "branch", "pitch", "near"},
        "line": {"name", "kind", "from", "from_q", "to", "profile", "duration", "branch", "hand_speed", "hand_acc",
                 "rpy", "to_rpy", "pitch"},
        "circle": {"name", "kind", "center", "radius", "normal", "duration", "start_angle", "sweep",
                   "profile", "branch", "hand_speed", "hand_acc", "rpy", "to_rpy", "pitch"},
    }[kind]
    for key in m:
        if key not in allowed:
            ctx.fail(where, f"key '{key}' does not apply to kind = {_toml_str(kind)} "
                            f"(it takes: {', '.join(sorted(allowed - {'name', 'kind'}))})")
    if "branch" in m:
        if not isinstance(m["branch"], str):
            ctx.fail(where, f"branch must be a string such as \"front-down\", got {_show(m['branch'])}")
        kw["branch"] = canonical_branch(m["branch"])  # a textbook alias (elbow-up) becomes its label
    if "profile" in m:
        kw["profile"] = _choice(ctx, m, "profile", where, JOINT_PROFILES, "cubic")
    hand = [key for key in ("hand_speed", "hand_acc") if key in m]
    for key in hand:
        kw[key] = _positive(ctx, m, key, where)
    if kind in ("joint", "line", "circle"):
        if "duration" in m:
            if hand:
                ctx.fail(where, f"give duration or {hand[0]} (which times the motion from the limit), not both")
            kw["duration"] = _positive(ctx, m, "duration", where)
        elif not ((kind == "joint" and "vmax" in m) or hand):
            ctx.fail(where, "missing required key 'duration'" + (
                " (or hand_speed / hand_acc, to time it from the hand's limits)" if kind != "joint" else ""))
        else:
            kw["duration"] = None
    if kind in ("joint", "line"):
        for a, b, label in (("from", "from_q", "start"), ("to", "to_q", "end")):
            if a in m and b in m:
                ctx.fail(where, f"give either {a} (hand position) or {b} (joint values), not both")
            if a in m:
                kw[label] = tuple(_vector(ctx, m, a, where, 3))
            elif b in m:
                kw[label + "_q"] = tuple(_joints(ctx, m, b, where, robot))
            elif not (kind == "line" and a == "to"):
                ctx.fail(where, f"missing required key '{a}'" + (f" (or '{b}')" if kind == "joint" or a == "from"
                                                                   else ""))
            else:
                ctx.fail(where, "missing required key 'to'")
        if kind == "line" and "from_q" in m and "branch" in m:
            ctx.fail(where, "give branch or from_q (whose branch the line keeps), not both")
        for key in ("vmax", "amax"):
            if key in m:
                v = tuple(_joints(ctx, m, key, where, robot))
                if min(v) <= 0:
                    ctx.fail(where, f"{key} must be > 0 for every joint, got {_show(m[key])}")
                kw[key] = v
        limits = [key for key in ("vmax", "amax") if key in m]
        if limits and "duration" in m and kw.get("profile", "cubic") != "trapezoidal":
            ctx.fail(where, f"give duration or {limits[0]} (which times the motion from the limits), not both; "
                            "a trapezoidal profile takes both (its blends then respect the limits)")
    elif kind == "via":
        if ("points" in m) == ("points_q" in m):
            ctx.fail(where, "give exactly one of points (hand positions) or points_q (joint values)")
        if "points" in m:
            kw["points"] = _points(ctx, m, "points", where, 3)
        else:
            kw["points_q"] = _joint_points(ctx, m, "points_q", where, robot)
        count = len(kw.get("points") or kw.get("points_q"))
        if count < 2:
            ctx.fail(where, f"a via-point motion needs at least 2 points, got {count}")
        if "durations" not in m:
            ctx.fail(where, "missing required key 'durations' (one per segment)")
        d = m["durations"]
        if (not isinstance(d, list) or len(d) != count - 1
                or not all(_is_number(x) and _finite(x) and x > 0 for x in d)):
            ctx.fail(where, f"durations must be {count - 1} number{'s' * (count != 2)} > 0 (one per segment), "
                            f"got {_show(d)}")
        kw["durations"] = tuple(float(x) for x in d)
        kw["method"] = _choice(ctx, m, "method", where, ("spline", "quintic-blend"), "spline")
    if "pitch" in m and kind in ("joint", "via"):  # a line's or circle's pitch: _cartesian_keys
        kw["pitch"] = _pitch(ctx, m, where, kw, robot)
    if kind == "joint" and ("rpy" in m or "to_rpy" in m):  # a line's or circle's rpy: _cartesian_keys
        _pose_ends(ctx, m, where, kw, robot)
    if "near" in m:
        kw["near"] = _near(ctx, m, where, kw, robot)
    if kind == "circle":
        for key in ("center", "normal"):
            if key not in m:
                ctx.fail(where, f"missing required key '{key}'")
            kw[key] = tuple(_vector(ctx, m, key, where, 3))
        if "radius" not in m:
            ctx.fail(where, "missing required key 'radius'")
        kw["radius"] = _positive(ctx, m, "radius", where)
        for key in ("start_angle", "sweep"):
            if key in m:
                kw[key] = _number(ctx, m, key, where, angle=True)
        if kw.get("sweep", 1.0) == 0:
            ctx.fail(where, "sweep must be non-zero")
    return Motion(**kw)


def _cartesian_keys(ctx, m, kind, robot, where, kw) -> None:
    """A line's or circle's arm and orientation keys: a 3-joint arm places its tool point (no
    orientation); a 6-joint arm with a closed-form pose IK holds the tool pose, its orientation at
    the start ``rpy`` (required) and at the end ``to_rpy`` (optional: slerped to it); a 4-axis pitch
    arm holds the tool point and ``pitch`` (one angle, held, or [start, end]; without it the start's as
    kinedyn ik solves the point, held); other arms
    have no Cartesian paths (the reason is named). An arm of 5 joints or more without a closed-form
    pose IK holds the tool pose too, by numeric continuation."""
    from ..planning.cartesian import orientation_arm
    from ..trajectory.cartesian.build import pitch_arm

    n = robot.dof
    pitched = pitch_arm(robot)
    if n != 3 and not orientation_arm(robot) and not pitched:
        ctx.fail(where, f"a {kind} of the hand needs a 3-joint arm (its IK places the tool point), a 4-axis arm with a "
                        "waist and three parallel pitch axes (it holds the tool's pitch) or an arm of 5 joints or "
                        f"more (it holds the tool pose); this robot has {n} joints: use kind = "
                        "\"joint\" or \"via\" between hand positions instead")
    if "pitch" in m and not pitched:
        ctx.fail(where, f"pitch is the tool's pitch of a 4-axis arm with a waist and three parallel pitch axes; this "
                        f"{n}-joint arm's {kind} does not take it: drop it")
    for key in ("rpy", "to_rpy"):
        if key in m and not orientation_arm(robot):
            ctx.fail(where, f"{key} sets the tool's orientation, which this {n}-joint arm cannot choose (it "
                            + ("takes pitch instead" if pitched else "places its tool point only") + "): drop it")
    if n == 3:
        return
    if pitched:
        if "pitch" not in m:  # the start's pitch as kinedyn ik solves the point (the default, -90 deg), held
            return
        v = m["pitch"]
        if isinstance(v, list):
            if len(v) not in (1, 2):
                ctx.fail(where, f"pitch must be one angle or two ([start, end]), got {_show(v)}")
            kw["pitch"] = tuple(_vector(ctx, m, "pitch", where, len(v), angle=True))
        else:
            kw["pitch"] = (_number(ctx, m, "pitch", where, angle=True),)
        if any(abs(x) > 2 * math.pi for x in kw["pitch"]):
            ctx.fail(where, f"pitch must be within +-2 pi rad, got {_show(v)}")
        return
    if "from_q" in m:  # a line from joint values: the start's orientation is theirs
        if "rpy" in m:
            ctx.fail(where, "rpy: a line from from_q starts with the tool's orientation there; drop rpy (to_rpy "
                            "turns it to the end's)")
    elif "rpy" not in m:
        ctx.fail(where, f"a {kind} on this {n}-joint arm holds the tool's orientation too: give rpy = [roll, pitch, "
                        "yaw] (the start's, URDF fixed axes, held along the path; to_rpy for the end's)"
                 + ("; or start it at joint values, from_q" if kind == "line" else ""))
    else:
        kw["rpy"] = tuple(_vector(ctx, m, "rpy", where, 3, angle=True))
    if "to_rpy" in m:
        kw["to_rpy"] = tuple(_vector(ctx, m, "to_rpy", where, 3, angle=True))
