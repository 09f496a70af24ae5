"""``kinedyn size``: what each joint's drive must do over a study's duty cycle, and which catalogue
motor (+ gear ratio or gearbox) does it."""

from __future__ import annotations

import math
from functools import partial

from .._text import text_table
from ._common import UsageError, add_output_option, check_count, check_outputs, dumps, emit, output_formats
from ._units import JSON_ANGLE_UNIT, add_deg_option


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "size", help="motor and gearbox selection from a study's motions (duty cycle, ratios, margins)",
        description="Size each joint's drive over the study's motions done one after another (a duty "
                    "cycle, with optional holds). Without a catalogue: what each joint needs (torque, speed, "
                    "power, holding) and the feasible gear-ratio interval of each motor of the illustrative "
                    "example catalogue. With --catalog: the best motor and ratio per joint, its margins and "
                    "the runners-up. Exit 0 when every joint has a drive, 1 when some joint has none (the "
                    "output says which quantity rules each candidate out), 2 for bad input. Options override "
                    "the study's [sizing] table. Another arm: a study whose robot key names it (robot = \"ur5e\" "
                    "or a robot file) with its motions; `kinedyn init-study FILE` writes one to edit.")
    p.add_argument("study", nargs="?", metavar="STUDY", help="study file (default: the report's study)")
    p.add_argument("--catalog", metavar="CSV", help="motor catalogue (docs/sizing.md; 'example': the shipped "
                   "illustrative one)")
    p.add_argument("--gearboxes", metavar="CSV", help="gearbox catalogue ('example': the shipped one)")
    p.add_argument("--ratios", nargs="+", type=float, metavar="N",
                   help="standard gear ratios to choose from (default: continuous, any ratio in the exact "
                        "feasible interval up to --max-ratio)")
    p.add_argument("--efficiency", type=float, help="gearbox efficiency with --ratios or continuous (default 0.9)")
    p.add_argument("--gear-inertia", type=float, help="gearbox inertia at its input, kg m^2 (default 0)")
    p.add_argument("--safety", type=float, help="factor on every torque need (default 1)")
    p.add_argument("--objective", choices=("mass", "price", "margin"), help="ranking (default mass)")
    p.add_argument("--dwell", nargs="+", type=float, metavar="S",
                   help="hold after each motion, s (one value: after every motion)")
    p.add_argument("--max-ratio", type=float, help="upper end of continuous ratios (default 200)")
    p.add_argument("--inertia-limit", type=float, metavar="RATIO",
                   help="load-to-rotor inertia ratio above which a drive is flagged (default 10)")
    p.add_argument("--screw", action="append", metavar="JOINT:LEAD[:EFF[:INERTIA]]",
                   help="a prismatic joint driven by a ball or lead screw: its joint number, the lead in m per "
                        "revolution, optionally the screw's efficiency (default 0.9) and its inertia in kg m^2 "
                        "(default 0), e.g. 3:0.02:0.9; the gear ratio is then the gearbox's between motor and "
                        "screw (repeat for more joints; overrides the study's [[sizing.transmission]])")
    p.add_argument("--screws", action="append", metavar="JOINT:CSV:LENGTH[:FIXITY]",
                   help="choose a prismatic joint's screw from a screw catalogue ('example': the shipped "
                        "illustrative one), each mounted LENGTH m between its bearings with FIXITY (fixed-fixed, "
                        "fixed-supported (default), supported-supported, fixed-free); the screws over their critical "
                        "speed, buckling load or load rating are ruled out, e.g. 3:example:0.4 (overrides the "
                        "study's [[sizing.transmission]] for that joint)")
    p.add_argument("--pinion", action="append", metavar="JOINT:RADIUS[:EFF[:INERTIA]]",
                   help="a prismatic joint driven by a belt pulley or a rack pinion of this radius in m, e.g. "
                        "3:0.015:0.95 (as --screw)")
    p.add_argument("--fastest", action="store_true", help="also find the shortest duration the chosen drives can do")
    p.add_argument("--payload", metavar="START:STOP:STEP",
                   help="also find the largest payload (kg, point mass at the tool) each chosen drive carries")
    p.add_argument("--json", metavar="FILE", nargs="?", const="-",
                   help="write JSON (no FILE: to stdout instead of the text)")
    add_output_option(p, ("json",))
    p.add_argument("--force", action="store_true", help="overwrite an existing JSON file")
    add_deg_option(
        p,
        deg_help=("print revolute joints' speeds and accelerations in deg/s and deg/s^2 (rpm beside each "
                  "speed); without --deg or --rad they print in the study's angle_unit, else its robot file's "
                  "(radians for URDF files and built-in arms). The study file is read in its own unit either "
                  "way; JSON stays SI (rad/s)"),
        rad_help="print speeds and accelerations in rad/s and rad/s^2 (rpm beside each speed), whatever the "
                 "study's angle_unit")
    p.set_defaults(run=run)


def _payload_arg(text):
    try:
        a, b, c = (float(x) for x in text.split(":"))
    except ValueError:
        raise UsageError(f"--payload must be START:STOP:STEP in kg, e.g. 0:2:0.25, got {text!r}") from None
    if not all(math.isfinite(x) for x in (a, b, c)) or a < 0 or b <= a or c <= 0:
        raise UsageError(f"--payload needs 0 <= START < STOP and STEP > 0 (kg), got {text!r}")
    return (a, b, c)


def _transmission_args(args):
    """{joint: (the option as typed, Transmission)} from --screw and --pinion."""
    from ..errors import InputError
    from ..sizing.transmission import Transmission

    out = {}
    for opt, key, what in (("screw", "lead", "LEAD in m per revolution"), ("pinion", "radius", "RADIUS in m")):
        for text in getattr(args, opt) or ():
            form = f"--{opt} must be JOINT:{key.upper()}[:EFFICIENCY[:INERTIA]] ({what}, inertia in kg m^2)"
            parts = text.split(":")
            try:
                joint = int(parts[0])
                vals = [float(x) for x in parts[1:]]
            except ValueError:
                vals = []
            if not 1 <= len(vals) <= 3:
                raise UsageError(f"{form}, e.g. 3:0.02:0.9, got {text!r}")
            kw = dict(zip((key, "efficiency", "inertia"), vals, strict=False))
            try:
                tr = Transmission(**kw)
            except InputError as exc:
                raise UsageError(f"--{opt} {text}: {str(exc).removeprefix('transmission ')}") from None
            if joint in out:
                raise UsageError(f"--screw/--pinion/--screws: joint {joint} is given twice")
            out[joint] = (f"{opt} {text}", tr)
    return out


def _screws_args(args, taken):
    """{joint: (the option as typed, path, mount)} from --screws."""
    from pathlib import Path

    from ..errors import InputError
    from ..io.catalog import EXAMPLE_SCREWS, example_path
    from ..sizing.transmission import FIXITIES, Transmission

    out = {}
    for text in args.screws or ():
        parts = text.split(":")
        try:
            joint, length = int(parts[0]), float(parts[2])
        except (ValueError, IndexError):
            joint = length = None
        if joint is None or len(parts) > 4 or not parts[1]:
            raise UsageError(f"--screws must be JOINT:CSV:LENGTH[:FIXITY] (LENGTH in m between the screw's bearings), "
                             f"e.g. 3:example:0.4, got {text!r}")
        mount = {"length": length}
        if len(parts) == 4:
            if parts[3] not in FIXITIES:
                raise UsageError(f"--screws {text}: fixity must be one of {', '.join(FIXITIES)}, got {parts[3]!r}")
            mount["fixity"] = parts[3]
        try:
            Transmission(lead=0.01, **mount)
        except InputError as exc:
            raise UsageError(f"--screws {text}: {str(exc).removeprefix('transmission ')}") from None
        if joint in out or joint in taken:
            raise UsageError(f"--screw/--pinion/--screws: joint {joint} is given twice")
        path = example_path(EXAMPLE_SCREWS) if parts[1] == "example" else Path(parts[1])
        out[joint] = (f"screws {text}", path, mount)
    return out


def _spec(args, study):
    from dataclasses import replace
    from pathlib import Path

    from ..io.catalog import EXAMPLE_GEARBOXES, EXAMPLE_MOTORS, SizingSpec, example_path, in_range, range_text
    from ..sizing.study import with_options

    spec = study.sizing or SizingSpec()
    for name, key in (("efficiency", "efficiency"), ("gear_inertia", "gear_inertia"), ("safety", "safety"),
                      ("max_ratio", "max_ratio"), ("inertia_limit", "inertia_ratio_limit")):
        v = getattr(args, name)
        if v is not None and not in_range(key, v):
            raise UsageError(f"--{name.replace('_', '-')} must be {range_text(key)}, got {v:g}")
    if args.ratios is not None and not all(in_range("ratios", r) for r in args.ratios):
        raise UsageError(f"--ratios must be numbers {range_text('ratios')}, got "
                         + ", ".join(f"{r:g}" for r in args.ratios[:8]))
    if args.ratios is not None and args.gearboxes is not None:
        raise UsageError("give --ratios or --gearboxes, not both")
    dwell = None
    if args.dwell is not None:
        if not all(in_range("dwell", d) for d in args.dwell):
            raise UsageError(f"--dwell times must be {range_text('dwell')} s, got "
                             + ", ".join(f"{d:g}" for d in args.dwell[:8]))
        n = len(study.motions)
        check_count(args.dwell, (1, n), "--dwell", "values (one for every motion, or one per motion)")
        dwell = args.dwell[0] if len(args.dwell) == 1 else tuple(args.dwell)

    def path(v, example):
        if v is None:
            return None
        return example_path(example) if v == "example" else Path(v)

    changes = dict(catalog=path(args.catalog, EXAMPLE_MOTORS), gearboxes=path(args.gearboxes, EXAMPLE_GEARBOXES),
                   ratios=tuple(args.ratios) if args.ratios else None, efficiency=args.efficiency,
                   gear_inertia=args.gear_inertia, safety=args.safety, objective=args.objective, dwell=dwell,
                   max_ratio=args.max_ratio, inertia_ratio_limit=args.inertia_limit,
                   payload=_payload_arg(args.payload) if args.payload else None, fastest=True if args.fastest else None)
    spec = with_options(spec, **changes)
    given = _transmission_args(args)
    cats = _screws_args(args, given)
    n = study.robot.dof
    for j, (text, *_) in [*given.items(), *cats.items()]:
        if not 1 <= j <= n:
            raise UsageError(f"--{text}: joint {j}: the arm has joints 1 to {n}")
        if study.robot.revolute[j - 1]:
            raise UsageError(f"--{text}: joint {j} is revolute: a screw or pinion drives a prismatic joint")
    spec.transmission_list(n, str(study.source))  # the study's own: their joints exist
    for j, *_ in [*spec.transmissions, *spec.screws]:
        if not 1 <= j <= n:
            raise UsageError(f"{study.source}: transmission: joint {j}: the arm has joints 1 to {n}")
        if study.robot.revolute[j - 1] and j not in set(given) | set(cats):
            raise UsageError(f"{study.source}: transmission: joint {j} is revolute: a screw or pinion drives a "
                             "prismatic joint")
    if given or cats:  # the command line's wins, joint by joint
        mine = set(given) | set(cats)
        spec = replace(spec, transmissions=tuple(sorted([*((j, t) for j, (_, t) in given.items()),
                                                         *(p for p in spec.transmissions if p[0] not in mine)],
                                                        key=lambda p: p[0])),
                       screws=tuple(sorted([*((j, path, m) for j, (_, path, m) in cats.items()),
                                            *(p for p in spec.screws if p[0] not in mine)], key=lambda p: p[0])))
    if spec.catalog is not None:  # a slider's N is no motor's N m: say what to give, before any work
        from ..sizing.transmission import slider_note

        mine = {j for j, _ in spec.transmissions} | {j for j, *_ in spec.screws}
        bare = [i + 1 for i, r in enumerate(study.robot.revolute) if not r and i + 1 not in mine]
        if bare:
            raise UsageError(slider_note(bare[0]))
    if args.ratios is not None:  # the command line's choice wins over the study's
        spec = replace(spec, gearboxes=None)
    if args.gearboxes is not None:
        spec = replace(spec, ratios=None)
    return spec


def run(args) -> int:
    from ..io.study import default_study, load_study
    from ..planning.study import StudyError, StudyInputError
    from ..sizing.study import size_study

    output_formats(args, ("json",))  # -o FILE.json is --json FILE.json
    check_outputs(args, ("json",))
    study = load_study(args.study) if args.study else default_study()
    if args.deg is None:  # the study's unit, else its robot file's (Study.angle_unit): the printing only
        args.deg = study.angle_unit == "deg"
    spec = _spec(args, study)
    try:
        result = size_study(study, spec)  # a study that cannot be done raises StudyError: exit 1
    except (StudyError, StudyInputError) as exc:
        text = str(exc)
        raise type(exc)(text if text.startswith(str(study.source)) else f"{study.source}: {text}") from None
    code = 0 if result.feasible else 1
    if args.json:
        emit(args.json, dumps(as_json(study, result)) + "\n", args.force)
        if args.json == "-":
            return code
    print(render(study, result, args.deg))
    if args.json:
        print(f"wrote {args.json}")
    if code:
        import sys

        print(f"kinedyn: error: {no_drive_line(result)}", file=sys.stderr)
    return code


def no_drive_line(result) -> str:
    """One line for stderr: the joints without a drive and, for each, the closest motor's reason."""
    parts = []
    for js in result.selection.joints:
        if js.best is None:
            why = f" (closest, {js.rejected[0][0]}: {js.rejected[0][1]})" if js.rejected else ""
            parts.append(f"joint {js.joint + 1}{why}")
    return "no feasible drive for " + "; ".join(parts)


# --- text --------------------------------------------------------------------------------------------

def _g(x, d=4):
    if x is None:
        return "-"
    if isinstance(x, float) and math.isinf(x):
        return "inf"
    return f"{x:.{d}g}"


_table = partial(text_table, indent="  ")  # the CLI's tables: two spaces in


def _num(x) -> str:
    """A printed quantity to 4 digits, without an exponent up to 1e7 (a motor's 45840 deg/s)."""
    return f"{x:.0f}" if 1e4 <= abs(x) < 1e7 else f"{x:.4g}"


def _rpm(w) -> str:
    """A speed in rad/s as rpm, for a person comparing with a data sheet."""
    return _num(w * 30 / math.pi)


def _units(result, i, deg=False):
    """(torque, speed, acceleration unit, whether an rpm is shown beside the speed) of joint ``i``: revolute
    joints' rates in deg/s, deg/s^2 with ``deg``, else rad/s, rad/s^2; a prismatic joint's in m/s, m/s^2."""
    if result.cycle.revolute[i]:
        ang = "deg" if deg else "rad"
        return ("N m", f"{ang}/s", f"{ang}/s^2", True)
    return ("N", "m/s", "m/s^2", False)


def _rate(x, result, i, deg):
    """An SI rate (rad/s, rad/s^2; m/s, m/s^2) of joint ``i`` in the printed unit."""
    return math.degrees(x) if deg and result.cycle.revolute[i] else x


def _speed(w, result, i, deg) -> str:
    """An SI joint (or motor) speed as printed: ``447.4 deg/s (74.57 rpm)``, ``0.2 m/s``."""
    _, su, _, rpm = _units(result, i, deg)
    return f"{_num(_rate(w, result, i, deg))} {su}" + (f" ({_rpm(w)} rpm)" if rpm else "")


def _motor_speed(w, result, i, deg) -> str:
    """A motor's speed (rad/s) as printed: as the joint's on a revolute joint; in rad/s and rpm on a prismatic
    one, whose motor still turns (its ratio is in rad/m: motor rad/s per m/s of the joint)."""
    return _speed(w, result, i, deg) if result.cycle.revolute[i] else f"{_num(w)} rad/s ({_rpm(w)} rpm)"


def render(study, result, deg: bool = False) -> str:
    """The text of ``kinedyn size``: speeds and accelerations of revolute joints in deg/s and deg/s^2 with
    ``deg`` (else rad/s, rad/s^2), rpm beside each speed; torques in N m (N)."""
    from dataclasses import replace
    from pathlib import Path

    import numpy as np

    from .._text import tidy, torque_scale

    spec, cyc, req = result.spec, result.cycle, result.requirements
    # rounding noise as 0 (kinedyn._text.tidy): torques against the arm's, powers and energies against the
    # largest torque at the largest speed (for the cycle's length)
    robot = getattr(study, "robot", None)
    tau = max(torque_scale(robot) if robot is not None else 0.0, float(np.max(req.peak_torque, initial=0.0)))
    power = tau * float(np.max(req.peak_speed, initial=0.0))
    scales = {"peak_power": power, "mean_power": power, "energy": power * req.duration,
              "regenerated": power * req.duration}
    req = replace(req, **{k: tidy(getattr(req, k), scales.get(k, tau)) for k in (
        "peak_torque", "rms_torque", "holding_torque", "continuous_torque", "peak_power", "mean_power", "energy",
        "regenerated") + tuple(k for k in ("gravity_motion", "gravity_workspace") if getattr(req, k) is not None)})
    # and speeds and accelerations against 1 rad/s (m/s), 1 rad/s^2: a joint that does not move prints 0
    req = replace(req, peak_speed=tidy(req.peak_speed, 1.0), peak_acceleration=tidy(req.peak_acceleration, 1.0))
    n = cyc.n
    out = [f"Drive sizing: {study.title} ({study.robot.name}, {n} joints; {study.source})"]
    parts = ", ".join(f"{name} {float(cyc.t[b - 1] - cyc.t[a]):.3g} s" for name, kind, a, b in cyc.parts)
    out.append(f"  duty cycle {cyc.duration:.4g} s: {parts}")
    out.append("  load torques from inverse dynamics without the robot file's rotor inertias (each candidate motor "
               "adds its own)")
    if spec.safety != 1:
        out.append(f"  safety factor {spec.safety:g} on every torque need")
    out.append("")
    out.append("What each joint needs (joint side; continuous = max(RMS over the cycle, holding a rest pose)):")
    rows = []
    for i in range(n):
        tu, su, au, ru = _units(result, i, deg)
        rpm = _rpm(req.peak_speed[i]) if ru else "-"
        rows.append([str(i + 1), _g(req.peak_torque[i]), _g(req.rms_torque[i]), _g(req.holding_torque[i]),
                     _g(req.continuous_torque[i]), _g(_rate(req.peak_speed[i], result, i, deg)), rpm,
                     _g(_rate(req.peak_acceleration[i], result, i, deg)), f"{tu}, {su}, {au}"])
    out += _table(["joint", "peak |tau|", "RMS tau", "holding", "continuous", "peak speed", "rpm", "peak acc",
                   "unit"], rows)
    out.append("")
    rows = []
    for i in range(n):
        gw = "-" if req.gravity_workspace is None else _g(req.gravity_workspace[i])
        rows.append([str(i + 1), _g(req.peak_power[i]), _g(req.mean_power[i]), _g(req.energy[i]),
                     _g(req.regenerated[i]), _g(None if req.gravity_motion is None else req.gravity_motion[i]), gw])
    out += _table(["joint", "peak power W", "mean power W", "energy J", "regenerated J", "gravity on path",
                   "gravity anywhere"], rows)
    out.append("  (power tau q'; mean power and energy count what the joint delivers, regenerated what the load "
               "gives back; gravity: max |g(q)|, anywhere = within the joint limits)")
    out.append("")
    rated = _render_rated(study.robot, result, req, deg)
    if rated:
        out += rated + [""]
    shafts = _render_shafts(result)
    if shafts:
        out += shafts + [""]
    screws = _render_screws(result)
    if screws:
        out += screws + [""]
    if result.selection is None:
        out += _render_intervals(result)
        return "\n".join(out)
    sel = result.selection
    if sel.mode == "gearboxes":
        how = f"gearboxes from {spec.gearboxes.name} ({len(result.gearboxes)})"
    elif sel.mode == "ratios":
        how = f"ratios {', '.join(_g(r) for r in sel.ratios)} at efficiency {spec.efficiency:g}"
    else:
        how = f"any ratio from 1 to {spec.max_ratio:g} at efficiency {spec.efficiency:g}"
    out.append(f"Selection from {Path(result.catalog_label).name} ({len(result.motors)} motors), {how}; ranked by "
               f"{sel.objective}:")
    for js in sel.joints:
        out += _render_joint(result, js, deg)
    if result.fastest is not None:
        out.append("")
        out += _render_fastest(result)
    if result.payload is not None:
        out.append("")
        out += _render_payload(result, study.robot)
    out.append("")
    bad = [str(js.joint + 1) for js in sel.joints if js.best is None]
    out.append("Every joint has a drive." if not bad else f"No drive for joint {', '.join(bad)}.")
    return "\n".join(out)


def shaft_needs(result):
    """Per slider with a transmission: (joint 0-based, Transmission, peak |tau|, RMS tau, holding, peak speed,
    load inertia) on the shaft of its screw (pinion): N m, rad/s, kg m^2 (None without a robot)."""
    import numpy as np

    cyc = result.cycle
    out = []
    for i in range(cyc.n):
        tr = cyc.transmission(i)
        if tr is None:
            continue
        load = cyc.joint(i)
        W = load.duration
        rms = float(np.sqrt(np.sum(load.weights * load.tau**2) / W)) if W > 0 else float(np.max(np.abs(load.tau)))
        out.append((i, tr, float(np.max(np.abs(load.tau))), rms, float(load.hold.max()) if load.hold.size else 0.0,
                    float(np.max(np.abs(load.qd))), load.load_inertia))
    return out


def _render_shafts(result):
    """What each slider's screw (pinion) shaft carries: the motor's job before any gearbox."""
    from .._text import tidy

    rows = []
    for i, tr, peak, rms, hold, w, J in shaft_needs(result):
        peak, rms, hold = (float(x) for x in tidy([peak, rms, hold], peak))
        eff = "self-locking" if tr.self_locking else f"{tr.efficiency:.3g}/{tr.back_efficiency:.3g}"
        rows.append([str(i + 1), tr.label, eff, _g(peak), _g(rms), _g(hold), f"{_num(w)} ({_rpm(w)})", _g(J)])
    if not rows:
        return []
    return (["On each slider's screw or pinion shaft (its joint force through the transmission: the motor's job "
             "with no gearbox, N m and rad/s):"]
            + _table(["joint", "transmission", "eff fwd/back", "peak |T|", "RMS T", "holding", "peak speed rad/s (rpm)",
                      "load inertia kg m^2"], rows))


def _rated_use(robot, req):
    """Per joint (peak |tau| / effort_limit, peak speed / velocity_limit), None where the robot file
    gives no such limit; None when it gives none at all."""
    links = robot.links
    if all(lk.effort_limit is None and lk.velocity_limit is None for lk in links):
        return None
    return [(None if lk.effort_limit is None else float(req.peak_torque[i]) / lk.effort_limit,
             None if lk.velocity_limit is None else float(req.peak_speed[i]) / lk.velocity_limit)
            for i, lk in enumerate(links)]


def _render_rated(robot, result, req, deg=False):
    """The cycle's peaks against the robot file's rated joint limits (velocity_limit, effort_limit)."""
    use = _rated_use(robot, req)
    if use is None:
        return []

    def pct(x):
        return "-" if x is None else f"{100 * x:.3g} %" + (" over" if x > 1 else "")

    rows = []
    for i, (lk, (ut, uv)) in enumerate(zip(robot.links, use, strict=True)):
        tu = _units(result, i, deg)[0]

        def speed(v, i=i):  # deg/s or rad/s (rpm) for a revolute joint, m/s for a prismatic one
            return "-" if v is None else _speed(v, result, i, deg)

        rows.append([str(i + 1), f"{_g(req.peak_torque[i])} {tu}", _g(lk.effort_limit), pct(ut),
                     speed(float(req.peak_speed[i])), speed(lk.velocity_limit), pct(uv)])
    over = [str(i + 1) for i, (ut, uv) in enumerate(use) if (ut or 0) > 1 or (uv or 0) > 1]
    tail = (f"  joint{'s' if len(over) > 1 else ''} {', '.join(over)} exceed{'' if len(over) > 1 else 's'} "
            "the robot's rated limits on this cycle" if over else "  within the robot's rated limits")
    return (["The robot file's rated joint limits (velocity_limit, effort_limit) against the cycle's peaks:"]
            + _table(["joint", "peak |tau|", "effort limit", "use", "peak speed", "velocity limit", "use"], rows)
            + [tail])


def _drive_name(c, per=""):
    """``EX-42M + ratio 200``; ``per`` the ratio's unit on a prismatic joint (" rad/m")."""
    return f"{c.motor.name} + " + (f"gearbox {c.gearbox.name} (ratio {c.ratio:g}{per})" if c.gearbox
                                     else f"ratio {c.ratio:.4g}{per}")


def _render_joint(result, js, deg=False):
    out = [""]
    i = js.joint
    tu = _units(result, i, deg)[0]
    c = js.best
    if js.note is not None:
        out.append(f"Joint {i + 1}: not sized: {js.note}")
        return out
    if c is None:
        out.append(f"Joint {i + 1}: no feasible drive among {js.candidate_count} motors; the closest and what rules "
                   "each out:")
        for name, why in js.rejected:
            out.append(f"  {name}: {why}")
        return out
    price = f", price {c.price:g}" if c.price is not None else ""
    per = ""
    tr = js.transmission or result.cycle.transmission(i)
    on = "" if tr is None else f" on a {tr.describe()}"
    fit = f"{js.feasible_count} of {js.candidate_count} motors fit"
    if js.screw_count is not None:
        fit += f" the chosen screw; {js.screw_count[0]} of {js.screw_count[1]} screws have a drive"
    mass = f"{c.mass:.3g} kg"
    if js.screw is not None and js.screw.transmission.mass:  # a catalogue's screw: its mass (and price) too
        t = js.screw.transmission
        both = None if c.price is None or t.price is None else c.price + t.price
        mass += f" ({c.mass + t.mass:.3g} kg with the screw" + (f", price {both:g}" if both is not None else "") + ")"
    out.append(f"Joint {i + 1}: {_drive_name(c, per)}{on}, {mass}{price}  ({fit})")
    if js.screw is not None:
        out.append("    screw: " + js.screw.summary())
    from .._text import tidy

    m = c.margins
    mot = c.motor
    # rounding noise as 0 (a joint that gravity does not load, one that does not move), against the motor's
    # own torque and speed; its margin is then unlimited
    rms, hold, peak = (float(x) for x in tidy([c.rms_torque, c.holding_torque, c.peak_torque], mot.peak_torque))
    speed = float(tidy(c.peak_speed, mot.speed_limit))

    def margin(need, key):
        return "inf" if need == 0 else f"{m[key]:.3g}"

    rows = [["RMS torque", f"{rms:.4g} N m", f"rated {mot.rated_torque:.4g} N m", margin(rms, "rms")],
            ["holding", f"{hold:.4g} N m", f"rated {mot.rated_torque:.4g} N m", margin(hold, "holding")],
            ["peak torque", f"{peak:.4g} N m", f"peak {mot.peak_torque:.4g} N m", margin(peak, "peak")],
            ["speed", _motor_speed(speed, result, i, deg), f"limit {_motor_speed(mot.speed_limit, result, i, deg)}",
             margin(speed, "speed")],
            ["envelope", "every operating point", "intermittent zone", f"{m['envelope']:.3g}"],
            ["thermal", "copper losses ~ RMS^2", "", f"{m['thermal']:.3g}"]]
    if c.gearbox is not None:  # at its output: the joint's torque, or a slider's screw (pinion) shaft torque
        peak = float(abs(result.drive_load(i).tau).max())
        tu = "N m"
        rows.append(["gearbox torque", f"{peak:.4g} {tu}", f"max {c.gearbox.max_torque:.4g} {tu}",
                     f"{m['gearbox']:.3g}"])
    out += _table(["  motor side", "needs", "has", "margin"], [["  " + r[0]] + r[1:] for r in rows])
    extra = []
    if c.inertia_ratio is not None:
        limit = result.spec.inertia_ratio_limit
        extra.append(f"inertia ratio {c.inertia_ratio:.3g}, above the limit {limit:g} (flagged, not ruled out)"
                     if c.inertia_ratio > limit else f"inertia ratio {c.inertia_ratio:.3g} (limit {limit:g})")
    if c.current_rms is not None:
        extra.append(f"current {c.current_rms:.3g} A RMS, {c.current_peak:.3g} A peak")
    if c.copper_loss is not None:
        extra.append(f"copper loss {c.copper_loss:.3g} W")
    if mot.extra:
        extra.append(", ".join(f"{k} {v}" for k, v in mot.extra))
    if extra:
        out.append("    " + "; ".join(extra))
    if js.interval is not None:
        out.append(f"    feasible ratios for {mot.name}: {js.interval}{per}"
                   + (f" (efficiency {c.efficiency:g})" if c.gearbox is not None else ""))
    if js.runners_up:
        out.append("    runners-up: " + "; ".join(f"{_drive_name(r, per)} ({r.mass:.3g} kg, margin {r.margin:.3g})"
                                                  for r in js.runners_up))
    if js.screw_runners_up:
        out.append("    next screws: " + "; ".join(
            f"{sc.transmission.label} with {_drive_name(d)} ({sc.transmission.mass + d.mass:.3g} kg, margin "
            f"{min(sc.margin, d.margin):.3g})" for sc, d in js.screw_runners_up))
    return out


_SCREW_CHECKS = {"critical_speed": "critical speed", "buckling": "buckling", "load_rating": "load rating",
                 "life": "life", "length": "length"}


def _render_screws(result):
    """Each slider's screw (or every screw of its catalogue) against its own limits."""
    checks = {i: scs for i, scs in result.screw_checks().items() if len(scs) > 1 or scs[0].margins}
    if not checks:  # a screw given by its lead alone: its joint's line says what is not checked
        return []
    out = ["Each slider's screw against its own limits (critical speed, buckling under the peak axial force taken "
           "as compressive, load rating; docs/sizing.md):"]
    rows = []
    for i, scs in checks.items():
        for sc in scs:
            t = sc.transmission
            rows.append([str(i + 1), t.label, f"{t.lead * 1e3:.4g}", _g(t.root_diameter and t.root_diameter * 1e3),
                         "-" if t.length is None else f"{t.length:g} {t.fixity}",
                         "self-locking" if t.self_locking else f"{t.efficiency:.3g}/{t.back_efficiency:.3g}",
                         _rpm(sc.peak_speed), "-" if sc.allowed_speed is None else _rpm(sc.allowed_speed),
                         _num(sc.peak_force), "-" if sc.allowed_force is None else _num(sc.allowed_force),
                         "-" if sc.life_hours is None else _g(sc.life_hours, 3),
                         "ok" if sc.feasible else "over: " + ", ".join(
                             f"{_SCREW_CHECKS[k]} (margin {sc.margins[k]:.2g})" for k in sc.failed)])
    out += _table(["joint", "screw", "lead mm", "root mm", "length m, fixity", "eff fwd/back", "peak rpm",
                   "allowed rpm", "peak N", "allowed N", "L10 h", "verdict"], rows)
    if any(u for scs in checks.values() for sc in scs for u in sc.unchecked):
        out.append("  (-: not checked; give root_diameter and length for the critical speed and buckling, "
                   "load_rating for the life)")
    return out


def _render_intervals(result):
    from ..io.catalog import EXAMPLE_MOTORS

    spec = result.spec
    out = [f"Feasible gear ratios for the example catalogue ({EXAMPLE_MOTORS}, illustrative values; "
           f"efficiency {spec.efficiency:g}, exact sets from ratio 1 up):"]
    rows = []
    for k, m in enumerate(result.example_motors):
        rows.append([m.name, f"{m.rated_torque:g}/{m.peak_torque:g}"]
                    + [_interval_text(result.example_intervals[i][k][1]) for i in range(result.cycle.n)])
    out += _table(["motor", "rated/peak N m"] + [f"joint {i + 1}" for i in range(result.cycle.n)], rows)
    if any(result.cycle.transmission(i) is not None for i in range(result.cycle.n)):
        out.append("A slider's ratio is its gearbox's, between the motor and its screw or pinion (1: the motor on "
                   "the screw).")
    from ..sizing.transmission import slider_note

    for i in range(result.cycle.n):
        if (result.screws or {}).get(i):  # its screw is chosen with a motor, from a motor catalogue
            out.append(f"No ratios for joint {i + 1}: its screw is chosen from its catalogue together with a motor; "
                       "give --catalog FILE (or --catalog example).")
        elif result.example_intervals[i][0][1] is None:
            out.append(f"No ratios for joint {i + 1}: {slider_note(i + 1)}.")
    out.append("Take the table above (N m, rpm, W) to a vendor, or give --catalog FILE (or --catalog example).")
    return out


def _interval_text(S) -> str:
    return "-" if S is None else str(S)


def _render_fastest(result):
    f = result.fastest
    if f.factor is None:
        return [f"Fastest: {f.reason}"]
    durs = ", ".join(f"{name} {d:.4g} s" for name, d in zip(result.motions, f.durations, strict=True))
    out = [f"Fastest with these drives: durations x {f.factor:.4g}: {durs} (cycle {f.cycle_duration:.4g} s)"]
    why = [f"joint {i + 1}: {c.failures[0]}" for i, c in enumerate(f.shorter_checks) if c is not None and c.failures]
    if why:
        out.append("  1 % shorter fails: " + "; ".join(why))
    if f.reason:
        out.append(f"  ({f.reason})")
    return out


def _render_payload(result, robot):
    """The largest payload the chosen drives carry: a point mass at the tool on top of the robot's own payload
    (said, with its mass, when it has one)."""
    p = result.payload
    a, b, step = result.spec.payload
    own = robot.payload.mass if robot.payload is not None else 0.0
    per = []
    for i, v in enumerate(p.per_joint):
        per.append(f"joint {i + 1} " + ("none" if v is None else f"> {b:g}" if math.isinf(v) else f"{v:.4g}"))
    if own > 0:
        head = ("no more (a joint fails at the lightest mass checked)" if p.mass is None
                else f"more than {b:g} kg more" if math.isinf(p.mass) else
                f"{p.mass:.4g} kg more ({own + p.mass:.4g} kg in all)")
        what = (f"Largest payload added (point mass at the tool, on top of the robot's own {own:g} kg payload; "
                f"checked {a:g} to {b:g} kg more in steps of {step:g} kg)")
    else:
        head = ("no payload (a joint fails at the lightest mass checked)" if p.mass is None
                else f"more than {b:g} kg" if math.isinf(p.mass) else f"{p.mass:.4g} kg")
        what = (f"Largest payload (point mass at the tool; the robot carries none of its own; checked {a:g} to "
                f"{b:g} kg in steps of {step:g} kg)")
    return [f"{what}: {head}", "  per joint" + (", added" if own > 0 else "") + ": " + ", ".join(per) + " kg"]


# --- JSON --------------------------------------------------------------------------------------------

def _check_json(c):
    if c is None:
        return None
    return {"motor": c.motor.name, "gearbox": c.gearbox.name if c.gearbox else None, "ratio": c.ratio,
            "efficiency": c.efficiency, "feasible": c.feasible, "margin": c.margin, "margins": c.margins,
            "rms_torque": c.rms_torque, "peak_torque": c.peak_torque, "holding_torque": c.holding_torque,
            "peak_speed": c.peak_speed, "inertia_ratio": c.inertia_ratio, "current_rms": c.current_rms,
            "current_peak": c.current_peak, "copper_loss": c.copper_loss, "mass": c.mass, "price": c.price,
            "failures": list(c.failures), "extra": dict(c.motor.extra)}


def _screw_json(sc):
    if sc is None:
        return None
    return {"screw": sc.transmission.as_dict(), "feasible": sc.feasible, "margin": sc.margin, "margins": sc.margins,
            "peak_speed": sc.peak_speed, "critical_speed": sc.critical_speed, "allowed_speed": sc.allowed_speed,
            "peak_force": sc.peak_force, "buckling_load": sc.buckling_load, "allowed_force": sc.allowed_force,
            "mean_load": sc.mean_load, "revolutions": sc.revolutions, "life_revolutions": sc.life_revolutions,
            "life_hours": sc.life_hours, "failures": list(sc.failures), "unchecked": list(sc.unchecked)}


def _clean(x):
    if isinstance(x, float) and math.isinf(x):
        return None
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_clean(v) for v in x]
    return x


def as_json(study, result) -> dict:
    spec = result.spec
    cyc = result.cycle
    data = {"study": study.title, "robot": study.robot.name, **JSON_ANGLE_UNIT, "feasible": result.feasible,
            "cycle": {"duration": cyc.duration, "parts": [{"name": nm, "kind": kind,
                                                           "duration": float(cyc.t[b - 1] - cyc.t[a])}
                                                          for nm, kind, a, b in cyc.parts]},
            "options": {"safety": spec.safety, "efficiency": spec.efficiency, "gear_inertia": spec.gear_inertia,
                        "objective": spec.objective, "ratios": spec.ratios, "max_ratio": spec.max_ratio,
                        "catalog": result.catalog_label,
                        "gearboxes": None if spec.gearboxes is None else str(spec.gearboxes),
                        "transmissions": [{"joint": j, **t.as_dict()} for j, t in spec.transmissions],
                        "screws": [{"joint": j, "catalog": str(path), **mount} for j, path, mount in spec.screws]},
            "requirements": result.requirements.as_dict()}
    use = _rated_use(study.robot, result.requirements)
    if use is not None:
        data["rated_limits"] = [{"joint": i + 1, "effort_limit": lk.effort_limit, "torque_use": ut,
                                 "velocity_limit": lk.velocity_limit, "speed_use": uv}
                                for i, (lk, (ut, uv)) in enumerate(zip(study.robot.links, use, strict=True))]
    shafts = shaft_needs(result)
    if shafts:  # N m, rad/s, kg m^2 on each slider's screw (pinion) shaft
        data["shafts"] = [{"joint": i + 1, "peak_torque": peak, "rms_torque": rms, "holding_torque": hold,
                           "peak_speed": w, "load_inertia": J} for i, _, peak, rms, hold, w, J in shafts]
    screws = result.screw_checks()
    if screws:  # each slider's screw (or its catalogue's) against its own limits
        data["screws"] = [{"joint": i + 1, **_screw_json(sc)} for i, scs in screws.items() for sc in scs]
    if result.selection is None:
        data["example_intervals"] = [{m.name: None if S is None else [list(iv) for iv in S.intervals]
                                      for m, S in joint} for joint in result.example_intervals]
    else:
        data["joints"] = [{"joint": js.joint + 1, "best": _check_json(js.best),
                           "feasible_ratios": None if js.interval is None
                           else [list(iv) for iv in js.interval.intervals],
                           "runners_up": [_check_json(r) for r in js.runners_up],
                           "feasible_count": js.feasible_count, "candidate_count": js.candidate_count,
                           "rejected": [{"motor": nm, "why": why} for nm, why in js.rejected],
                           "not_sized": js.note, "screw": _screw_json(js.screw),
                           "screw_runners_up": [{"screw": sc.transmission.label, "drive": _check_json(d)}
                                                for sc, d in js.screw_runners_up]}
                          for js in result.selection.joints]
    if result.fastest is not None:
        f = result.fastest
        data["fastest"] = {"factor": f.factor, "durations": list(f.durations), "cycle_duration": f.cycle_duration,
                           "reason": f.reason}
    if result.payload is not None:
        p = result.payload
        own = study.robot.payload.mass if study.robot.payload is not None else 0.0
        data["payload"] = {"mass": p.mass, "per_joint": list(p.per_joint), "grid": p.grid,
                           "feasible": p.feasible, "added_to": own}  # mass: kg on top of the robot's own
    return _clean(data)
