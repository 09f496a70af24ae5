"""Section "Motor selection": the duty cycle, what each joint's drive must deliver (holding included),
and the drive chosen per joint from a catalogue with its margins and torque-speed figure."""

from __future__ import annotations

import math

from ..document import Table, Text, tex
from ._page import Page, no_torques, num
from .references import cite

TITLE = "Motor selection"


def build(page: Page) -> None:
    if no_torques(page):
        page.add(Text(no_torques(page).replace("no torques are computed", "there is nothing to size"),
                      kind="note"))
        return
    from ...io.catalog import EXAMPLE_GEARBOXES, EXAMPLE_MOTORS, SizingSpec, example_path
    from ...sizing.study import size_study

    spec = page.study.sizing or SizingSpec()
    result = size_study(page.study, spec)
    _cycle(page, result)
    _requirements(page, result)
    if result.selection is None:
        _intervals(page, result)
        from dataclasses import replace

        spec = replace(spec, catalog=example_path(EXAMPLE_MOTORS), gearboxes=example_path(EXAMPLE_GEARBOXES),
                       ratios=None)
        result = size_study(page.study, spec, workspace=False)
        page.add(Text("With the illustrative example catalogues (motors and gearboxes shipped with kinedyn, "
                      "invented values, not any vendor's) the selection would be as follows; give your own "
                      "with `catalog = \"motors.csv\"` in the study's `[sizing]` table or `kinedyn size "
                      "--catalog`.", kind="note"))
    _selection(page, result)


def _cycle(page, result):
    cyc = result.cycle
    parts = ", ".join(f"{name} ({float(cyc.t[b - 1] - cyc.t[a]):.3g} s)" for name, kind, a, b in cyc.parts)
    s = result.spec
    holds = ("with the holds of its `[sizing]` table" if any(kind == "hold" for _, kind, _, _ in cyc.parts)
             else "with no hold between them (`dwell` in the study's `[sizing]` table adds one)")
    page.add(Text(f"The duty cycle is the study's motions done one after another, {holds}: {parts}; "
                  f"{cyc.duration:.4g} s in all. Load torques come from the inverse "
                  f"dynamics without the robot file's rotor inertias (each candidate motor adds its own)."
                  + (f" Every torque need is multiplied by the safety factor {s.safety:g}." if s.safety != 1 else "")))


def _requirements(page, result):
    """What each joint's drive must deliver, in two tables that fit the page: the torques, then the speed,
    power and energy. The units go in the headers where every joint is revolute (else a units column)."""
    req = result.requirements
    units = page.units
    speed = units.cells(page.robot, req.peak_speed)
    mixed = not all(req.revolute)
    tq = "" if mixed else " (N m)"
    torques = [[str(i + 1), num(req.peak_torque[i]), num(req.rms_torque[i]), num(req.holding_torque[i]),
                num(req.continuous_torque[i]),
                "-" if req.gravity_workspace is None else num(req.gravity_workspace[i]),
                *(["N m" if req.revolute[i] else "N"] if mixed else [])] for i in range(req.n)]
    motion = [[str(i + 1), speed[i], f"{req.peak_speed[i] * 30 / math.pi:.1f}" if req.revolute[i] else "-",
               num(req.peak_power[i]), num(req.mean_power[i]), num(req.energy[i]), num(req.regenerated[i]),
               *([units.rate(bool(req.revolute[i]))] if mixed else [])] for i in range(req.n)]
    text = ("What each joint's drive must deliver, joint side, in the units a vendor asks for. The continuous "
            "need is the larger of the RMS torque over the cycle and the holding torque: a joint that stops at a "
            "rest pose must carry its gravity torque indefinitely, which the RMS over a move does not show. "
            "\"Gravity, worst pose\" is the largest gravity torque anywhere in the joint limits.")
    held = [i for i in range(req.n) if req.holding_torque[i] > req.rms_motion[i]]
    if held:
        i = max(held, key=lambda k: req.holding_torque[k] / max(req.rms_motion[k], 1e-300))
        text += (f" Here joint {i + 1} holds a rest pose with {num(req.holding_torque[i])} N m, more than the "
                 f"{num(req.rms_motion[i])} N m RMS over the motions.")
    rate = "" if mixed else f" ({units.rate(True)})"
    page.add(Text(text),
             Table(["joint", *(tex(h + tq) for h in (r"peak $\lvert\tau\rvert$", r"RMS $\tau$")), "holding" + tq,
                    "continuous" + tq, "gravity, worst pose" + tq, *(["unit"] if mixed else [])], torques,
                   caption="Torque per joint over the duty cycle"),
             Table(["joint", tex(r"peak $\lvert\dot{q}\rvert$" + rate), "rpm", "peak power (W)", "mean power (W)",
                    "energy (J)", "regenerated (J)", *(["speed unit"] if mixed else [])], motion,
                   caption="Speed, power and energy per joint over the duty cycle"))


def _intervals(page, result):
    rows = [[m.name, num(m.rated_torque), num(m.peak_torque)] + [
        "-" if result.example_intervals[i][k][1] is None else str(result.example_intervals[i][k][1])
        for i in range(result.cycle.n)]
            for k, m in enumerate(result.example_motors)]
    page.add(Text(tex(f"No motor catalogue is named in the study. For each motor of the example catalogue "
                      f"(illustrative values), the exact set of gear ratios at which it can do each joint's job "
                      f"(efficiency {result.spec.efficiency:g}; van de Straete et al.{cite('straete')}: the RMS "
                      "condition is "
                      f"quadratic in $N^2$, the peak, envelope, speed and holding checks bound $N$ further):")),
             Table(["motor", "rated (N m)", "peak (N m)"] + [f"joint {i + 1}" for i in range(result.cycle.n)],
                   rows, caption="Feasible gear ratios per motor and joint"))


def _selection(page, result):
    from ...viz.sizing import plot_drives

    sel = result.selection
    req = result.requirements
    rows = []
    for js in sel.joints:
        c = js.best
        if c is None:  # no motor fits, or a slider without a screw or pinion (its note says what to give)
            why = js.note if js.note is not None else js.rejected[0][1] if js.rejected else ""
            rows.append([str(js.joint + 1), "none", "-", "-", "-", "-", "-", "-", why])
            continue
        m = c.margins
        drive = f"{c.motor.name} + " + (f"{c.gearbox.name} (N = {c.ratio:g})" if c.gearbox
                                        else f"N = {c.ratio:.4g}")
        if js.screw is not None:  # a slider's screw: the catalogue's chosen one, or the study's
            drive += f" on {js.screw.transmission.label}"
        g = lambda x: "-" if math.isinf(x) else f"{x:.3g}"  # noqa: E731  (inf: nothing to hold)
        # a need the requirements table shows as 0 (rounding noise of an exact zero, e.g. a joint whose
        # axis is vertical holds nothing) has no margin to speak of, not rating / 1e-17
        hold = "-" if num(req.holding_torque[js.joint]) == "0" else g(m["holding"])
        rows.append([str(js.joint + 1), drive, f"{c.mass:.3g}", g(m["rms"]), hold, g(m["peak"]),
                     g(m["speed"]), g(m["thermal"]), str(js.interval)])
    how = {"gearboxes": "each motor with each gearbox of the catalogue",
           "ratios": "each motor at the listed ratios", "continuous": "each motor at its best ratio"}[sel.mode]
    page.add(Text(f"The best drive per joint by {sel.objective} ({how}). Margins are rating / need "
                  "(thermal: the RMS margin squared); the feasible ratios are the chosen motor's exact set."),
             Table(["joint", "drive", "mass (kg)", "RMS", "holding", "peak", "speed", "thermal", "feasible ratios"],
                   rows, caption="Chosen drives and their margins"))
    screws = [js for js in sel.joints if js.screw is not None]
    if screws:  # the screw's own limits (critical speed, buckling, load rating), in one sentence each
        page.add(Text(" ".join(f"Joint {js.joint + 1}'s screw, {js.screw.transmission.describe()}: "
                               f"{js.screw.summary() if js.screw.feasible else '; '.join(js.screw.failures)}."
                               for js in screws)))
    drives = [(f"Joint {js.joint + 1}: {js.best.motor.name}", result.drive_load(js.joint), js.best)
              for js in sel.joints if js.best is not None]
    if drives:
        fig = plot_drives(drives, title=page.titled("the chosen drives"))
        page.add(page.figure(fig, "sizing_drives", "Each joint's chosen motor: its torque-speed "
                             "envelope (grey: intermittent, green: continuous) and the cycle's operating points, "
                             "blue where the motor drives, orange where the load drives back; the star holds the "
                             "heaviest rest pose."))
