"""The text and the JSON of ``kinedyn size``: each joint's needs, its drive and margins, the screws, the
payload and speed sweeps (:func:`render`, :func:`as_json`, :func:`no_drive_line`). The command itself,
its options and the sizing spec they make, are in :mod:`kinedyn.cli.cmd_size`."""

from __future__ import annotations

import math
from functools import partial

from .._text import text_table
from ._units import JSON_ANGLE_UNIT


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
