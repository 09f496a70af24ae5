"""Section "Engineering read-out: branches, profiles, holding".

Each motion beside its alternatives, from :mod:`kinedyn.planning.compare` (computed in
``compute_study``, ``data.readout``): the same motion on every IK branch, with every time profile, and
the torque that holds its end poses. Every sentence here is made from the computed numbers
(:func:`branch_sentence`, :func:`profile_sentence`, :func:`holding_sentence`), so another arm or
motion gets other statements; none of them picks an option for the reader.
"""

from __future__ import annotations

import math

import numpy as np

from ..._text import tidy, torque_scale
from ..document import Table, Text, tex
from ._page import Page, Units, num

TITLE = "Engineering read-out: branches, profiles, holding"

_PROFILE_NAMES = {"cubic": "cubic", "quintic": "quintic", "trapezoidal": "trapezoid"}


def build(page: Page) -> None:
    robot = page.robot
    readout = page.data.readout
    if not readout:
        page.add(Text("The study has no motions to compare.", kind="note"))
        return
    page.add(Text(tex("Each motion beside what it could have been: the same hand points on the other IK branches, "
                      "the same joint values with the other time profiles of the same duration, and the gravity "
                      "torque $g(q)$ that holds the arm still at each end, next to the motion's RMS torque. Every "
                      "alternative is planned and run through inverse dynamics as the motion itself is, sampled "
                      f"every {page.study.dt:g} s. The statements below are computed from these tables.")))
    for j, c in enumerate(readout, 1):
        page.add(Text((f"**Motion {j}: ", c.motion, "**")))  # the name as given, never read as maths
        for note in c.notes:  # whole sentences, under the motion's heading
            page.add(Text(note, kind="note"))
        if c.branches is not None:
            page.add(*_branch_blocks(robot, c.branches))
        if c.profiles is not None:
            page.add(*_profile_blocks(robot, c.profiles, page.units))
        page.add(*_holding_blocks(robot, c.holding))


# ------------------------------------------------------------------------------------ words
def short(x, scale: float = 1.0) -> str:
    """A number in a sentence: 2 decimals (2 significant digits below 0.1, in fixed notation down to 1e-6:
    0.000016, not 1.6e-05; 3e-09 below that); rounding noise (within 1e-12 of
    ``scale``, the size of its quantity: :func:`~kinedyn._text.torque_scale` for torques, 1 for lengths in
    m) as 0, by the rule of :func:`kinedyn._text.tidy` that the tables follow."""
    x = tidy(float(x), scale) if math.isfinite(float(x)) else float(x)
    if x == 0 or not math.isfinite(x):
        return "0" if x == 0 else str(x)
    if abs(x) >= 0.095:
        return f"{x:.2f}"
    if abs(x) < 1e-6:  # a micro-scale quantity: more zeros than a reader counts
        return f"{x:.2g}"
    return f"{x:.{1 - math.floor(math.log10(abs(float(f'{x:.2g}'))))}f}"  # 2 digits, fixed: 0.000016


def _and(items) -> str:
    items = list(items)
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def _unit(robot, i) -> str:
    return "N m" if robot.revolute[i] else "N"


def _per_s(robot, i, power, units=None) -> str:
    """The unit of a joint's acceleration (power 2) or jerk (3), as maths: ``$\\mathrm{rad/s^2}$``, or in
    the report's angle unit (``units``, a :class:`~._page.Units`)."""
    return (units or Units()).rate_tex(bool(robot.revolute[i]), power)


def _torque(robot, x, i) -> str:
    """A joint torque in a sentence, with its unit: ``3.19 N m`` (noise against the arm's torque scale as 0)."""
    return f"{short(x, torque_scale(robot))} {_unit(robot, i)}"


def _textbook(label: str) -> str:
    """The textbook name of a branch label, as the IK section defines it (elbow up / elbow down)."""
    from .ik import textbook_name

    return textbook_name(label)


def _elbow_where(z, base_z) -> str:
    lo, hi = float(z[0]), float(z[1])
    if hi < base_z:
        return "stays below the base"
    if lo > base_z:
        return "stays above the base"
    return "passes the base's height"


def _same(a, b) -> bool:
    return all(np.allclose(getattr(a, k), getattr(b, k), rtol=1e-9, atol=1e-12)
               for k in ("peak_torque", "rms_torque", "elbow_z"))


def branch_sentence(robot, cmp) -> str:
    """One sentence on where the elbow goes and what the most loaded joint needs on each branch that
    reaches the motion's points (branches with the same numbers, mirror images, said together)."""
    runs = list(cmp.runs)
    own = cmp.run(cmp.branch) or runs[0]
    J = int(np.argmax(own.peak_torque))
    groups: list[list] = []
    for r in runs:
        g = next((g for g in groups if _same(g[0], r)), None)
        if g is None:
            groups.append([r])
        else:
            g.append(r)
    groups.sort(key=lambda g: (own not in g, float(g[0].peak_torque[J])))
    def finding(r):
        lo, hi = short(r.elbow_z[0]), short(r.elbow_z[1])
        z = f"$z$ from {lo} to {hi} m" if lo != hi else f"$z$ = {lo} m throughout"
        return (f"the elbow {_elbow_where(r.elbow_z, cmp.base_z)} ({z}) and joint {J + 1} needs "
                f"{_torque(robot, r.peak_torque[J], J)} at its peak")

    if len(runs) == 1:
        return f"Only {own.branch} reaches every point of the motion; on it {finding(own)}."
    if len(groups) > MAX_LISTED:  # a 6-axis arm's eight branches: the motion's, then the range of the others
        return _branches_summary(robot, cmp, own, J, finding)
    parts = []
    for g in groups:
        names = _and(f"{b.branch} (the motion's branch)" if b.branch == cmp.branch else b.branch for b in g)
        parts.append(f"on {names} {finding(g[0])}")
    text = "; ".join(parts)
    return text[0].upper() + text[1:] + "."


#: Up to this many branches (groups of equal numbers) are each said in the branch sentence; more (a 6-axis
#: arm's eight) are summed up: the motion's branch, then the others' range (the table lists them all).
MAX_LISTED = 4


def _branches_summary(robot, cmp, own, J, finding) -> str:
    """The branch sentence for many branches: the motion's own, the least and most the others need at joint
    ``J``, and where their elbows go, each kind of elbow path said once."""
    others = [r for r in cmp.runs if r is not own]
    need = [_torque(robot, r.peak_torque[J], J) for r in others]
    lo = min(range(len(others)), key=lambda k: float(others[k].peak_torque[J]))
    hi = max(range(len(others)), key=lambda k: float(others[k].peak_torque[J]))
    named = lambda k: _and(r.branch for r, x in zip(others, need, strict=True) if x == need[k])  # noqa: E731
    text = (f"On {own.branch} (the motion's branch) {finding(own)}. On the other {len(others)} branches joint "
            f"{J + 1} needs from {need[lo]} ({named(lo)}) to {need[hi]} ({named(hi)}) at its peak")
    where: dict[str, list[str]] = {}
    for r in others:
        where.setdefault(_elbow_where(r.elbow_z, cmp.base_z), []).append(r.branch)
    if len(where) == 1:
        return text + f", and the elbow {next(iter(where))} on every one of them."
    common = max(where, key=lambda w: len(where[w]))
    rest = "; ".join(f"it {w} on {_and(b)}" for w, b in where.items() if w != common)
    return text + f". The elbow {common} on {len(where[common])} of them; {rest}."


def profile_sentence(robot, cmp, units=None) -> str:
    """Where the cubic's acceleration jumps and where its peak torques sit (said only where true), and
    the other profiles of the same duration beside the motion's own, at its most loaded joint; rates in
    ``units`` (a :class:`~._page.Units`, default rad)."""
    units = units or Units()
    T = cmp.duration
    own = cmp.run(cmp.profile)
    J = int(np.argmax(own.peak_torque))
    rate = units.joints(robot, np.ones(robot.dof))  # shown per SI unit, per joint
    out = []
    cub = cmp.run("cubic")
    if cub is not None:
        starts, stops = bool(np.any(cub.jump_start > 0)), bool(np.any(cub.jump_end > 0))
        if starts or stops:
            what = "starts and stops" if starts and stops else "starts" if starts else "stops"
            jump = np.maximum(cub.jump_start, cub.jump_end)
            k = J if jump[J] > 0 else int(np.argmax(jump))  # the most loaded joint, where it jumps
            s = (f"The cubic {what} with a jump in acceleration (joint {k + 1}'s jumps by "
                 f"{short(rate[k] * max(cub.jump_start[k], cub.jump_end[k]))} {_per_s(robot, k, 2, units)}), so "
                 "its jerk is unbounded")
            eps = 1e-9 * max(T, 1.0)
            at0 = [i + 1 for i in range(robot.dof) if cub.peak_time[i] <= eps and cub.jump_start[i] > 0]
            atT = [i + 1 for i in range(robot.dof) if cub.peak_time[i] >= T - eps and cub.jump_end[i] > 0]
            inside = [i for i in range(robot.dof) if i + 1 not in at0 + atT]
            where = []
            if at0:
                where.append(f"at $t = 0$ ({_joints(at0)})")
            if atT:
                where.append(f"at $t = t_f$ = {T:g} s ({_joints(atT)})")
            if where:
                s += ", and its peak torques sit where it jumps, " + " and ".join(where)
            if len(inside) == 1:
                i = inside[0]
                s += ("; " if where else ", yet ") + (f"joint {i + 1}'s peak is inside the motion, at $t$ = "
                                                      f"{cub.peak_time[i]:.2f} s")
            elif inside:
                s += (("; " if where else ", yet ") + "the peaks of joints " + _and(str(i + 1) for i in inside)
                      + " are inside the motion, at $t$ = " + _and(f"{cub.peak_time[i]:.2f}" for i in inside)
                      + " s")
            out.append(s + ".")
    others = [r for r in cmp.runs if r.profile != cmp.profile]
    if others:
        parts = []
        for r in others:
            if math.isfinite(r.peak_jerk[J]):
                jerk = f"whose jerk stays finite (peak {short(rate[J] * r.peak_jerk[J])} {_per_s(robot, J, 3, units)})"
            elif np.any(r.jump_inside > 0):
                jerk = "whose acceleration also jumps between its pieces"
            else:
                jerk = "whose acceleration jumps too"
            mine = _PROFILE_NAMES[own.profile]
            peak, peak_own = _torque(robot, r.peak_torque[J], J), _torque(robot, own.peak_torque[J], J)
            rms, rms_own = _torque(robot, r.rms_torque[J], J), _torque(robot, own.rms_torque[J], J)
            # values that print alike are said once ("as the cubic does"), not "3.19 N m against 3.19 N m"
            than = (f"as the {mine} does" if peak == peak_own
                    else f"{'more' if r.peak_torque[J] > own.peak_torque[J] else 'less'} than the {mine}'s {peak_own}")
            rms = f"with RMS {rms} against {rms_own}" if rms != rms_own else f"with the same RMS, {rms}"
            parts.append(f"the {_PROFILE_NAMES[r.profile]}, {jerk}, needs {peak} at joint {J + 1}, {than}, {rms}")
        out.append(f"With the same duration ({T:g} s) and end points, " + "; ".join(parts) + ".")
    return " ".join(out)


def _joints(ks) -> str:
    return ("joint " if len(ks) == 1 else "joints ") + _and(str(k) for k in ks)


def holding_sentence(robot, h) -> str:
    """Which joints need more torque to hold an end pose than the motion's RMS, or that none does."""
    hold = np.maximum(np.abs(h.start), np.abs(h.end))
    which = ["end" if abs(e) >= abs(s) else "start" for s, e in zip(h.start, h.end, strict=True)]
    over = [i for i in range(robot.dof) if hold[i] > h.rms_torque[i] * (1 + 1e-9) and hold[i] > 1e-12]
    if over:
        parts = []
        for pose in dict.fromkeys(which[i] for i in over):  # each pose once, in the joints' order
            idx = [i for i in over if which[i] == pose]
            def against(i):  # the holding torque beside the RMS, said once where the two print alike
                a, b = _torque(robot, hold[i], i), _torque(robot, h.rms_torque[i], i)
                return f"{a} against {b}" if a != b else f"{a}, just over its RMS"

            if len(idx) == 1:
                i = idx[0]
                a, b = _torque(robot, hold[i], i), _torque(robot, h.rms_torque[i], i)
                than = f"more than the motion's {b} RMS" if a != b else "just over the motion's RMS"
                parts.append(f"holding the {pose} pose needs {a} at joint {i + 1}, {than}")
            else:
                parts.append(f"holding the {pose} pose needs more than the motion's RMS at joints "
                             + _and(str(i + 1) for i in idx) + ": " + _and(against(i) for i in idx))
        text = "; ".join(parts)
        return text[0].upper() + text[1:] + "."
    ratio = np.divide(hold, h.rms_torque, out=np.zeros(robot.dof), where=h.rms_torque > 0)
    i = int(np.argmax(ratio))
    if tidy(hold, torque_scale(robot))[i] == 0:
        return "Gravity needs no torque to hold either end pose."
    a, b = _torque(robot, hold[i], i), _torque(robot, h.rms_torque[i], i)
    return (f"Holding either end pose needs less than the motion's RMS at every joint (nearest: joint {i + 1}, "
            + (f"{a} to hold the {which[i]} pose against {b} RMS)." if a != b
               else f"{a} to hold the {which[i]} pose, just under its RMS)."))


# ------------------------------------------------------------------------------------ tables
def _peak_label(robot, i):
    return tex(rf"peak $\lvert\tau\rvert$, joint {i + 1} ({_unit(robot, i)})")


def _rms_label(robot, i):
    return tex(rf"RMS $\tau$, joint {i + 1} ({_unit(robot, i)})")


def _branch_blocks(robot, cmp):
    """The sentence, and a table with a column per branch (the options side by side), a row per number."""
    runs, n = cmp.runs, robot.dof
    own = {cmp.branch: ", the motion's"}
    named = len(runs) <= MAX_LISTED  # a 6-axis arm's eight columns stay narrow: labels only
    head = [""] + [f"{r.branch}{own.get(r.branch, '')}" + (f" ({_textbook(r.branch)})" if named else "")
                   for r in runs]
    rows = [[_peak_label(robot, i), *(num(r.peak_torque[i]) for r in runs)] for i in range(n)]
    rows += [[_rms_label(robot, i), *(num(r.rms_torque[i]) for r in runs)] for i in range(n)]
    rows += [[tex(f"elbow $z$, {w} (m)"), *(num(r.elbow_z[k]) for r in runs)]
             for k, w in enumerate(("lowest", "highest"))]
    blocks = [Text(tex("**IK branches.** " + branch_sentence(robot, cmp))),
              Table(head, rows, caption=tex("The motion on every IK branch that reaches its points ("
                    + ("textbook names in brackets; " if named else "")
                    + f"elbow $z$: the height of joint {cmp.elbow_joint}'s origin, the base at "
                    f"$z$ = {num(cmp.base_z)} m)"))]
    if cmp.unreached:
        blocks.append(Text(("Not reached: " + "; ".join(f"{b}: {why}" for b, why in cmp.unreached) + ".",),
                           kind="note"))
    return blocks


def _profile_blocks(robot, cmp, units=None):
    """The sentences, and a table with a column per profile, a row per number (rates in ``units``)."""
    units = units or Units()
    runs, n = cmp.runs, robot.dof
    rate = units.joints(robot, np.ones(n))  # shown per SI unit, per joint
    digits = [units.decimals(bool(r)) for r in robot.revolute]

    def jump(r, i):
        where = [w for w, a in (("$t = 0$", r.jump_start), ("$t_f$", r.jump_end), ("between pieces", r.jump_inside))
                 if a[i] > 0]
        size = max(r.jump_start[i], r.jump_end[i], r.jump_inside[i]) * rate[i]
        return tex(f"{num(size, digits[i])} at {_and(where)}") if where else "none"

    head = [""] + [_PROFILE_NAMES[r.profile] + (", the motion's" if r.profile == cmp.profile else "") for r in runs]
    # "at t = 1.00 s" kept on one line (no-break spaces): a narrow column breaks the cell before "at" only
    rows = [[_peak_label(robot, i), *(tex(f"{num(r.peak_torque[i])} at $t$\u00a0=\u00a0{r.peak_time[i]:.2f}\u00a0s")
                                      for r in runs)]
            for i in range(n)]
    rows += [[_rms_label(robot, i), *(num(r.rms_torque[i]) for r in runs)] for i in range(n)]
    rows += [[tex(f"peak jerk, joint {i + 1} ({_per_s(robot, i, 3, units)})"),
              *(tex(r"$\infty$") if not math.isfinite(r.peak_jerk[i]) else num(r.peak_jerk[i] * rate[i], digits[i])
                for r in runs)]
             for i in range(n)]
    rows += [[tex(f"jump in acceleration, joint {i + 1} ({_per_s(robot, i, 2, units)})"),
              *(jump(r, i) for r in runs)] for i in range(n)]
    return [Text(tex("**Time profiles.** " + profile_sentence(robot, cmp, units))),
            Table(head, rows, caption=f"The same end joint values in the same {cmp.duration:g} s with each profile "
                  "(∞: the acceleration jumps, so the jerk is an impulse there)")]


def _holding_blocks(robot, h):
    rows = [[str(i + 1), num(abs(h.start[i])), num(abs(h.end[i])), num(h.rms_torque[i]), num(h.peak_torque[i]),
             _unit(robot, i)] for i in range(robot.dof)]
    return [Text(tex("**At rest.** " + holding_sentence(robot, h))),
            Table(["joint", tex(r"$\lvert g(q_0)\rvert$, to hold the start pose"),
                   tex(r"$\lvert g(q_f)\rvert$, to hold the end pose"), tex(r"motion's RMS $\tau$"),
                   tex(r"motion's peak $\lvert\tau\rvert$"), "unit"], rows,
                  caption="The gravity torque that holds each end pose still, beside the motion's torque")]
