"""``kinedyn size``: what each joint's drive must do over a study's duty cycle, and which catalogue
motor (+ gear ratio or gearbox) does it."""

from __future__ import annotations

import math

from ._common import UsageError, add_output_option, check_count, check_outputs, dumps, emit, output_formats
from ._size_text import as_json, no_drive_line, render
from ._units import add_deg_option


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
