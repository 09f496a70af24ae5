"""Build the study's report: numbers first (:mod:`.compute`), then figures, tables and files.

:func:`build_report` writes, into a new folder, ``report.html`` (one offline file), ``report.md`` (with
the PNGs beside it), ``figures/`` (PNG, SVG, GIF, MP4 when ffmpeg exists) and ``data/`` (every number as
CSV and JSON). Everything is written into a temporary folder first and renamed at the end, so a crash
leaves no half report and an existing report is replaced only with ``force``.

Sections register themselves in :data:`SECTION_BUILDERS` (key -> function(ctx)); a later feature adds a
section by adding a function there and its key to :data:`kinedyn.io.study.SECTIONS`.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .compute import compute_study
from .document import Document, Equation, Figure, Section, Table, Text, render_html, render_markdown


@dataclass
class _Ctx:
    study: object
    data: dict
    folder: Path
    doc: Document
    animation: bool
    progress: object = None
    files: list = field(default_factory=list)
    plotly_used: bool = False
    pending: list = field(default_factory=list)  # figures drawn, to be rendered to files

    def note_progress(self, label, i, n):
        if self.progress is not None:
            self.progress(label, i, n)


def _f(x, d=4) -> str:
    x = float(x)
    if abs(x) < 1e-12:  # rounding noise of an exact zero (e.g. cos(pi/2) in a pose)
        return "0"
    if abs(x) >= 1e5 or abs(x) < 10 ** (-d):
        return f"{x:.{d - 1}e}"
    return f"{x:.{d}f}"


def _vec(v, d=4) -> str:
    return "(" + ", ".join(_f(x, d) for x in v) + ")"


# --- figures -------------------------------------------------------------------------------------


def _save(ctx: _Ctx, fig, name: str, caption: str, interactive: str = "") -> Figure:
    """Queue a drawn figure for writing (see :func:`_write_figures`) and describe it in the document."""
    formats = ctx.study.formats
    files = {ext: f"figures/{name}.{ext}" for ext in ("png", "svg")
             if ext in formats or (ext == "png" and ("md" in formats or "html" in formats))}
    if files:
        ctx.pending.append((fig, [ctx.folder / rel for rel in files.values()], ctx.study.dpi))
    return Figure(name=name, caption=caption, files=files, interactive=interactive)


def _can_fork() -> bool:
    """A second process helps only with a second core, and forking is safe only without other threads
    (in a notebook kernel or a threaded server everything stays in this process)."""
    import threading

    return hasattr(os, "fork") and (os.cpu_count() or 1) > 1 and threading.active_count() == 1


def _write_figures(jobs, parallel: bool = True) -> None:
    """Render the queued figures to their files, on two processes where the system can fork.

    Rendering (Agg, SVG) is most of a report's time and uses one core; a forked copy of this process
    renders every other figure (the figures are inherited, nothing is pickled). If the copy fails, its
    share is rendered here, so the result never depends on the second process.
    """
    from ..viz import save_figure

    def render(part):
        for fig, paths, dpi in part:
            save_figure(fig, paths, dpi=dpi)

    if not parallel or len(jobs) < 4 or not _can_fork():
        render(jobs)
        return
    mine, theirs = jobs[0::2], jobs[1::2]
    import sys

    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:  # the copy: render its share, leave without running any exit handler
        code = 1
        try:
            render(theirs)
            code = 0
        finally:
            os._exit(code)
    try:
        render(mine)
    finally:
        _, status = os.waitpid(pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        render(theirs)


def _animation(ctx: _Ctx, anim, name: str, caption: str) -> Figure | None:
    from ..viz import save_animation

    files = {}
    exts = ["gif"] if "gif" in ctx.study.formats or "html" in ctx.study.formats else []
    from ..viz.animation import find_ffmpeg

    if "mp4" in ctx.study.formats and find_ffmpeg():
        exts.append("mp4")
    for ext in exts:
        rel = f"figures/{name}.{ext}"

        def step(i, n, _name=f"{name}.{ext}"):
            ctx.note_progress(_name, i, n)

        save_animation(anim, ctx.folder / rel, fps=ctx.study.fps, progress=step)
        files[ext] = rel
    return Figure(name=name, caption=caption, files=files) if files else None


def _interactive_arm(ctx: _Ctx, name: str, q, t, title, hand_path=None) -> str:
    if "html" not in ctx.study.formats:
        return ""
    from ..viz import arm_figure_dict, html_fragment

    ctx.plotly_used = True
    fig = arm_figure_dict(ctx.study.robot, q, t=t, hand_path=hand_path, title=title, frames=_slider_frames(t))
    return html_fragment(fig, div_id=f"plot-{name}")  # a fixed id: the same study gives the same page


def _slider_frames(t) -> int:
    """How many animation frames the interactive view gets: 21 to 41, on samples a round step apart
    where the time grid allows (t = 0, 0.05, 0.10, ... s on the slider, not 0.07, 0.13, ...)."""
    steps = len(t) - 1
    fits = [d for d in range(20, 41) if steps % d == 0]
    if not fits:
        return 31
    for d in sorted(fits, reverse=True):
        step = float(t[-1] - t[0]) / d
        mantissa = step / 10 ** math.floor(math.log10(step)) if step > 0 else 0.0
        if any(abs(mantissa - m) < 1e-9 for m in (1.0, 2.0, 2.5, 5.0)):
            return d + 1
    return fits[-1] + 1


# --- sections ------------------------------------------------------------------------------------


def section_arm(ctx: _Ctx, sec: Section):
    from ..viz import plot_arm, plot_workspace

    robot = ctx.study.robot
    lines = robot._table_lines()
    head = [c for c in lines[0].split("  ") if c.strip()]
    rows = [[c.strip() for c in ln.split("  ") if c.strip()] for ln in lines[2:]]
    conv = "modified (Craig) DH" if robot.convention == "mdh" else "standard DH"
    sec.add(Text(f"**{robot.name}**: {robot.dof} joints, {conv}. Units: m, rad, kg. "
                 f"Gravity {_vec(robot.gravity, 3)} m/s^2 in the world frame."),
            Table([h.strip() for h in head], rows, caption="DH table (the joint variables are q1..qn)"))
    if robot.has_inertia:
        inert = []
        for i, lk in enumerate(robot.links, 1):
            I = lk.inertial.inertia
            model = lk.inertial.model + (f" r = {lk.inertial.radius:g} m" if lk.inertial.model == "cylinder" else "")
            inert.append([str(i), f"{lk.inertial.mass:g}", _vec(lk.inertial.com, 3), model,
                          _f(I[0, 0], 5), _f(I[1, 1], 5), _f(I[2, 2], 5)])
        sec.add(Table(["link", "mass (kg)", "com in link frame (m)", "inertia model", "Ixx", "Iyy", "Izz"],
                      inert, caption="Mass properties (inertia about the centre of mass, kg m^2)"),
                Text(_inertia_note(robot), kind="note"))
    h = ctx.data["hand_at_q0"]
    fig = plot_arm(robot, np.zeros(robot.dof), title="The arm at q = 0")
    sec.add(_save(ctx, fig, "arm_q0", f"The arm at q = 0 with every joint frame; the hand is at {_vec(h, 3)} m."))
    fig = plot_workspace(robot)
    sec.add(_save(ctx, fig, "workspace", "Reachable region of the hand: side section (r, z) and top view, "
                  "with the boundary singularities (arm stretched or folded) marked."))


def _inertia_note(robot) -> str:
    models = sorted({lk.inertial.model for lk in robot.links})
    text = f"Inertia model used: {', '.join(models)}."
    if "isotropic" in models:
        text += (" \"isotropic\" is the original report's choice, m L^2/12 about every axis of each link; a "
                 "thin rod really has none about its own axis (the \"rod\" model).")
    return text


def section_fk(ctx: _Ctx, sec: Section):
    robot = ctx.study.robot
    if robot.dof <= 4:
        from ..symbolic import REPORT_NAMES, short_latex, symbolic_fk

        names = REPORT_NAMES if ctx.study.is_report_study else None
        T, _ = symbolic_fk(robot, names)
        import sympy as sp

        lhs = "{}^{0}T_{\\mathrm{tool}}"
        sec.add(Text("The tool pose in the world frame, from the DH table, simplified (c1 = cos q1, s23 = "
                     "sin(q2 + q3)):"),
                Equation(latex=f"{lhs} = {short_latex(T)}",
                         mathml=_mathml(T, sp)))
        if ctx.study.is_report_study:
            sec.add(Text("So the hand is at x = -c1 (L2 s2 + L3 s23), y = -s1 (L2 s2 + L3 s23), "
                         "z = L1 + L2 c2 + L3 c23."))
    sw = ctx.data["sweep"]
    to = ctx.study.sweep_to
    sec.add(Text(f"Sweep: q(t) = {_vec(to, 4)} t / {ctx.study.sweep_duration:g} s, from q = 0; the hand "
                 f"moves from {_vec(sw['hand'][0], 3)} to {_vec(sw['hand'][-1], 3)} m."))
    if ctx.animation:
        from ..viz import animate

        anim = animate(robot, sw["q"], t=sw["t"], fps=ctx.study.fps, frames=_nframes(ctx, sw["t"]),
                       title="Forward kinematics sweep")
        fig = _animation(ctx, anim, "fk_sweep", "The arm under the sweep, hand path traced.")
        if fig is not None:
            fig.interactive = _interactive_arm(ctx, "fk_sweep", sw["q"], sw["t"], "Forward kinematics sweep")
            sec.add(fig)
    else:
        from ..viz import plot_arm

        k = np.linspace(0, len(sw["t"]) - 1, 6).round().astype(int)
        fig = plot_arm(robot, sw["q"][k], path=sw["hand"], frames=False, title="Forward kinematics sweep")
        sec.add(_save(ctx, fig, "fk_sweep", "The arm at six instants of the sweep, hand path traced.",
                      interactive=_interactive_arm(ctx, "fk_sweep", sw["q"], sw["t"], "Forward kinematics sweep")))


def _mathml(T, sp) -> str:
    try:
        from sympy.printing.mathml import mathml

        from ..symbolic import short_form

        body = mathml(short_form(T), printer="presentation")  # c1, s23 as in the text and the LaTeX
        return f'<math display="block">{body}</math>'
    except Exception:  # pragma: no cover - printer variations across sympy versions
        return ""


def _nframes(ctx, t) -> int:
    return int(min(len(t), max(2, round((t[-1] - t[0]) * ctx.study.fps) + 1)))


def section_ik(ctx: _Ctx, sec: Section):
    from ..viz import plot_arm

    robot = ctx.study.robot
    sec.add(Text("Every solution of the closed-form inverse kinematics, each checked by putting it back "
                 "through forward kinematics (residual = distance from the hand to the target)."))
    for j, table in enumerate(ctx.data["ik"], 1):
        p = table["target"]
        rows = [[r["branch"], *(_f(x) for x in r["q"]), "yes" if r["valid"] else "no",
                 "-" if r["residual"] is None else f"{r['residual']:.1e}"] for r in table["solutions"]]
        head = ["branch", *(f"q{i} (rad)" for i in range(1, robot.dof + 1)), "valid", "FK residual (m)"]
        cap = f"Target {_vec(p, 3)} m" + (f": {table['reason']}" if table["reason"] else "")
        sec.add(Table(head, rows, caption=cap))
        valid = [r for r in table["solutions"] if r["valid"]]
        if valid:
            groups = _same_shapes(robot, valid)
            note = ""
            if table["boundary"] or table["waist_axis"]:
                note = f" {table['reason'][:1].upper()}{table['reason'][1:]}." if table["reason"] else ""
            elif len(groups) < len(valid):
                pairs = "; ".join(" = ".join(g) for g in groups if len(g) > 1)
                note = (f" These {len(valid)} joint solutions are only {len(groups)} different arm shapes "
                        f"({pairs}): turning the waist by pi and mirroring shoulder and elbow puts every "
                        "link in the same place, as it does for any arm without a shoulder offset.")
            fig = plot_arm(robot, np.array([r["q"] for r in valid]), frames=False,
                           title=f"Every IK solution for {_vec(p, 2)} m")
            _label_shapes(fig.axes[0], robot, valid, groups, p)
            solid = next(" = ".join(g) for g in groups if valid[-1]["branch"] in g)
            sec.add(_save(ctx, fig, f"ik_point{j}", f"The {len(valid)} IK solutions for {_vec(p, 3)} m "
                          f"(the last, {solid}, drawn solid; the target ringed in red).{note}"))
    runs = ctx.data["circle"]
    if runs:
        c = ctx.study.circle
        ok = [r for r in runs if "error" not in r]
        for r in runs:
            if "error" in r:
                sec.add(Text(f"Circle on branch {r['branch']}: {r['error']}", kind="note"))
        if ok:
            rows = [[r["branch"], f"{r['path_error']:.1e}", _f(r["min_manipulability"])] for r in ok]
            unit = "m^3/rad^3" if robot.dof == 3 and all(robot.revolute) else "translational"
            sec.add(Text(f"The hand on a circle: centre {_vec(c.center, 3)} m, radius {c.radius:g} m, normal "
                         f"{_vec(c.normal, 3)}, {c.duration:g} s, solved by IK at every sample and kept on "
                         f"one branch."),
                    Table(["branch", "max distance from the circle (m)", f"min manipulability ({unit})"], rows))
            phi = np.linspace(0, 2 * math.pi, 120)
            from ..trajectory.cartesian import plane_basis

            _, e1, e2 = plane_basis(c.normal)
            ring = np.array(c.center) + c.radius * (np.outer(np.cos(phi), e1) + np.outer(np.sin(phi), e2))
            if ctx.animation:
                from ..viz import animate_side_by_side

                anim = animate_side_by_side(robot, [r["q"] for r in ok], titles=[r["branch"] for r in ok],
                                            t=ok[0]["t"], fps=ctx.study.fps, frames=_nframes(ctx, ok[0]["t"]),
                                            reference=ring)
                fig = _animation(ctx, anim, "ik_circle", "The hand following the circle on each branch, "
                                 "side by side (the original report's figures 3 and 4).")
                if fig is not None:
                    sec.add(fig)
            else:
                for r in ok:
                    k = np.linspace(0, len(r["t"]) - 1, 5).round().astype(int)
                    fig = plot_arm(robot, r["q"][k], path=ring, frames=False, title=f"Circle, {r['branch']}")
                    sec.add(_save(ctx, fig, f"ik_circle_{r['branch']}", f"The circle on branch {r['branch']}."))


def _label_shapes(ax, robot, solutions, groups, target) -> None:
    """Name each drawn arm shape by its branch labels (at its elbow) and mark the target."""
    from ..kinematics import fk_frames

    by_label = {r["branch"]: r["q"] for r in solutions}
    for names in groups:
        frames = fk_frames(robot, by_label[names[0]])
        elbow = frames[min(3, robot.dof), :3, 3]
        ax.text(*elbow, " " + " = ".join(names), fontsize=9, color="#333333", zorder=10,
                bbox={"facecolor": "white", "alpha": 0.75, "edgecolor": "none", "pad": 1.5})
    # a ring around the tool point, which every solution puts on the target: both stay visible
    ax.scatter(*np.asarray(target, dtype=float), marker="o", s=420, facecolors="none", edgecolors="#C62828",
               linewidths=2.2, zorder=11, label="target")
    ax.legend(loc="upper left", fontsize=9)


def _same_shapes(robot, solutions, tol=1e-9) -> list[list[str]]:
    """Group IK solutions whose joint frames' origins coincide (the same physical arm shape)."""
    from ..kinematics import fk_frames

    origins = fk_frames(robot, np.array([r["q"] for r in solutions]))[:, :, :3, 3]
    scale = tol * max(1.0, robot.reach)
    groups: list[list[int]] = []
    for k in range(len(solutions)):
        for g in groups:
            if np.max(np.abs(origins[k] - origins[g[0]])) < scale:
                g.append(k)
                break
        else:
            groups.append([k])
    return [[solutions[k]["branch"] for k in g] for g in groups]


def section_trajectory(ctx: _Ctx, sec: Section):
    from ..viz import plot_arm, plot_joints

    robot = ctx.study.robot
    if not ctx.data["motions"]:
        sec.add(Text("The study has no motions."))
        return
    for j, m in enumerate(ctx.data["motions"], 1):
        sec.add(Text(f"**Motion {j}: {m['name']}** ({_describe(m)}), {m['duration']:g} s, sampled every "
                     f"{ctx.study.dt:g} s."))
        if m["coefficients"] is not None:
            c = m["coefficients"]
            head = ["joint", *(f"a_i{k}" for k in range(c.shape[1]))]
            sec.add(Table(head, [[str(i + 1), *(_f(x) for x in row)] for i, row in enumerate(c)],
                          caption="q_i(t) = a_i0 + a_i1 t + a_i2 t^2 + ... (t in s, rad)"))
        unit = ["rad/s, rad/s^2" if r else "m/s, m/s^2" for r in robot.revolute]
        rows = [[str(i + 1), _f(m["peak_qd"][i]), f"{m['peak_qd_t'][i]:.2f}", _f(m["peak_qdd"][i]),
                 f"{m['peak_qdd_t'][i]:.2f}", unit[i]] for i in range(robot.dof)]
        exact = m["kind"] in ("joint", "via")
        sec.add(Table(["joint", "peak |q'|", "at t (s)", "peak |q''|", "at t (s)", "units"], rows,
                      caption="Peak joint velocity and acceleration (" + (
                          "exact, from the polynomial pieces)" if exact else "sampled, then refined)")))
        fig = plot_joints(m["t"], m["q"], m["qd"], m["qdd"], title=f"Motion {j}: joint angles, velocities and "
                          "accelerations")
        sec.add(_save(ctx, fig, f"motion{j}_joints", "q, q' and q'' against time (q' is the velocity, "
                      "not q2 drawn again as in the original report)."))
        k = np.linspace(0, len(m["t"]) - 1, 6).round().astype(int)
        fig = plot_arm(robot, m["q"][k], path=m["hand"], frames=False, title=f"Motion {j}: the hand path")
        sec.add(_save(ctx, fig, f"motion{j}_path", "The arm at six instants and the path of the hand.",
                      interactive=_interactive_arm(ctx, f"motion{j}_path", m["q"], m["t"], f"Motion {j}: {m['name']}")))


_PROFILE_NAMES = {"cubic": "cubic", "quintic": "quintic", "trapezoidal": "trapezoidal (LSPB)",
                  "spline": "C2 cubic spline", "quintic-blend": "quintic blend"}


def _describe(m) -> str:
    profile = _PROFILE_NAMES.get(m.get("profile"), m.get("profile"))
    if m["kind"] == "joint":
        parts = []
        for end, b in (("start", "branch_start"), ("end", "branch_end")):
            if m.get(end) is not None:
                parts.append(f"{end} hand {_vec(m[end], 3)} m (IK branch {m.get(b)})")
        parts.append(f"{profile} in joint space")
        return "; ".join(parts) + f", q0 = {_vec(m['q0'])}, qf = {_vec(m['qf'])} rad"
    if m["kind"] == "via":
        pts = m["points_q"]
        how = f", hand points solved on IK branch {m['branch']}" if m.get("branch") else ""
        return (f"{profile} through {len(pts)} points in joint space{how}: "
                + ", ".join(_vec(p, 3) for p in pts) + " rad")
    law = f"the distance along it a {profile} in time"
    limits = []
    if m.get("hand_speed"):
        limits.append(f"speed {m['hand_speed']:g} m/s")
    if m.get("hand_acc"):
        limits.append(f"acceleration {m['hand_acc']:g} m/s^2")
    if limits:
        law += ", timed so that the hand's peak " + " and ".join(limits) + " are not exceeded"
    if m["kind"] == "line":
        return (f"hand on a straight line from {_vec(m['start'], 3)} to {_vec(m['end'], 3)} m, {law}, "
                f"IK branch {m['branch']}")
    return (f"hand on a circle, centre {_vec(m['center'], 3)} m, radius {m['radius']:g} m, {law}, "
            f"IK branch {m['branch']}")


def section_dynamics(ctx: _Ctx, sec: Section):
    from ..viz import plot_power, plot_torques

    robot = ctx.study.robot
    if not robot.has_inertia:
        sec.add(Text("The robot has no mass properties, so no torques are computed. Add mass, com and "
                     "inertia to every link to get this section.", kind="note"))
        return
    sec.add(Text("tau = M(q) q'' + C(q, q') q' + g(q): inertial, Coriolis/centrifugal and gravity parts "
                 "(g is the torque that holds the arm still). Computed by recursive Newton-Euler. "
                 + _inertia_note(robot)))
    for j, m in enumerate(ctx.data["motions"], 1):
        pk = m["part_peaks"]
        unit = ["N m" if r else "N" for r in robot.revolute]
        rows = [[str(i + 1), _f(pk["inertial"][i]), _f(pk["coriolis"][i]), _f(pk["gravity"][i]),
                 _f(m["peak_tau"][i]), f"{m['peak_tau_t'][i]:.2f}", _f(m["rms_tau"][i]),
                 _f(m["peak_power"][i]), unit[i]] for i in range(robot.dof)]
        sec.add(Text(f"**Motion {j}: {m['name']}**"),
                Table(["joint", "peak |M q''|", "peak |C q'|", "peak |g|", "peak |tau|", "at t (s)", "RMS tau",
                       "peak |power| (W)", "unit"], rows, caption="Torque per joint and its parts"))
        fig = plot_torques(m["t"], m["torque"], title=f"Motion {j}: joint torques and their parts")
        sec.add(_save(ctx, fig, f"motion{j}_torques", "Joint torques against time, each split into its "
                      "inertial, Coriolis/centrifugal and gravity parts."))
        fig = plot_power(m["t"], m["power"], title=f"Motion {j}: power per joint")
        sec.add(_save(ctx, fig, f"motion{j}_power", "Mechanical power per joint, tau q' (negative: the joint "
                      "brakes, the motor absorbs power)."))


def section_requirements(ctx: _Ctx, sec: Section):
    req = ctx.data["requirements"]
    if req is None:
        sec.add(Text("No torques were computed (no motions, or no mass properties).", kind="note"))
        return
    rows = [[str(i + 1), _f(req["peak_torque"][i]), _f(req["rms_torque"][i]), _f(req["peak_speed"][i]),
             _f(req["peak_power"][i]), f"{req['unit_torque'][i]}, {req['unit_speed'][i]}"]
            for i in range(ctx.study.robot.dof)]
    sec.add(Text("What each joint's motor (through its gearbox) must deliver over all the study's motions. "
                 "Peaks are the largest over the motions; the RMS torque is over all of them done one after "
                 "another, and sets the motor's continuous rating; peak torque and speed set its peak ratings."),
            Table(["joint", "peak |tau|", "RMS tau", "peak |q'|", "peak |power| (W)", "units"], rows,
                  caption="Requirements per joint"))


def _poly(c) -> str:
    """a0 + a2 t^2 + a3 t^3 with signs written once: '-2.6642 + 1.7726 t^2 - 1.1817 t^3'."""
    text = f"{c[0]:.4f}"
    for k in range(1, len(c)):
        if round(c[k], 4) != 0:
            text += f" {'-' if c[k] < 0 else '+'} {abs(c[k]):.4f} t" + (f"^{k}" if k > 1 else "")
    return text


def section_errata(ctx: _Ctx, sec: Section):
    e = ctx.data["errata"]
    if e is None:
        sec.add(Text("This section compares kinedyn with the original report's own study: its arm, L = (1, 3, "
                     "3) m, its points and its motion. This study differs from it, so there is nothing to "
                     "compare; run `kinedyn analyze` with no study file to see the comparison.", kind="note"))
        return
    sec.add(Text("The original report's numbers beside ours, recomputed here from the report's own formulas "
                 "or code (the row marked what-if shows the effect of one of its mistakes, with correct dynamics)."))
    rows = []
    m1 = e["matlab_d_on_joint2"]
    rows.append(["FK at q = 0, L = (1, 1.5, 1.5) (its MATLAB code puts d = L1 on joint 2)",
                 f"hand at {_vec(m1['matlab_hand'], 3)} m", f"hand at {_vec(m1['hand'], 3)} m"])
    rows.append(["Number of IK solutions per point", "2", ", ".join(str(c) for c in e["solution_count"])])
    x = e["x_over_c1"]
    rows.append([f"IK at {_vec(x['target'], 1)} m: dividing by c1 = {x['c1']:.1e}",
                 f"x / c1 = {x['x_over_c1']:.3g} (should be r = {x['r']:g})",
                 f"{sum(s['valid'] for s in x['ik']['solutions'])} solutions, r = +-sqrt(x^2 + y^2)"])
    for p in e["theta2"]["points"]:
        rows.append([f"theta2 at the {p['point']} point {_vec(p['target'], 2)} m",
                     f"{p['report_theta2']:.4f} (puts the hand {p['report_miss']:.2f} m from the target)",
                     f"{p['theta2']:.4f} (branch {p['branch']})"])
    if "coefficients" in e:
        r, o = e["coefficients"]["report"][1], e["coefficients"]["ours"][1]
        rows.append(["Joint 2 cubic", _poly(r), _poly(o)])
    mm = e["mass_matrix"]
    rows.append([f"Mass matrix at q = {_vec(mm['q'], 1)}: M23 vs M32",
                 f"{mm['report_M23']:.4f} vs {mm['report_M32']:.4f} (not symmetric)",
                 f"{mm['ours'][1, 2]:.4f} vs {mm['ours'][2, 1]:.4f} (symmetric, smallest eigenvalue "
                 f"{mm['min_eig']:.2e} > 0)"])
    if "torque_lengths" in e:
        tl = e["torque_lengths"]
        rows.append(["What-if: peak |tau| along the corrected motion with the lengths its torque script uses, "
                     "L = (1, 1, 1), instead of the L = (1, 3, 3) the motion was planned for",
                     _vec(tl["peak_wrong"], 3) + " N m (kinedyn's dynamics, L = (1, 1, 1))",
                     _vec(tl["peak_right"], 3) + " N m with L = (1, 3, 3)"])
    sec.add(Table(["what", "original report", "kinedyn"], rows, align="lll"))
    for w in e["theta2"]["why"]:
        sec.add(Text(w))
    sec.add(Text("Also: its printed 0T1 has 0 where the (3,3) entry must be 1; its printed 0T4 has c1 where s1 "
                 "belongs in entry (2,1) and wrong signs in (2,4) and (3,4) (section 2 gives the correct "
                 "matrix); the angular velocity of link 2 is written with q2' + q3' where it is q2'; the "
                 "torque script uses g without defining it; its velocity plot draws q2 instead of q2'; "
                 "\"singularity occurs when c3 > 0\" should read: |c3| > 1 is out of reach, |c3| = 1 is "
                 "the stretched or folded boundary, and r = 0 (hand on the waist axis) leaves theta1 free."))


SECTION_BUILDERS = {
    "arm": ("The arm", section_arm),
    "fk": ("Forward kinematics", section_fk),
    "ik": ("Inverse kinematics", section_ik),
    "trajectory": ("Trajectory", section_trajectory),
    "dynamics": ("Dynamics: joint torques", section_dynamics),
    "requirements": ("Requirements per joint", section_requirements),
    "errata": ("Where the original report differs", section_errata),
}


# --- data files ----------------------------------------------------------------------------------


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items() if k not in ("traj", "study", "robot")}
    if isinstance(x, list | tuple):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, float):
        return x + 0.0 if math.isfinite(x) else None  # + 0.0: no "-0.0" in the file
    return x


def results_dict(ctx: _Ctx) -> dict:
    from .. import __version__
    from ..io.config import robot_to_dict

    d = ctx.data
    return _jsonable({
        "kinedyn_version": __version__, "title": ctx.study.title, "source": ctx.study.source,
        "units": "SI: m, rad, s, kg, N m", "robot": robot_to_dict(ctx.study.robot),
        "hand_at_q0": d["hand_at_q0"], "ik": d["ik"], "circle": d["circle"], "motions": d["motions"],
        "requirements": d["requirements"], "errata": _errata_json(d["errata"]),
    })


def _errata_json(e):
    if e is None:
        return None
    e = dict(e)
    e["theta2"] = {"points": [{k: v for k, v in p.items() if k != "cramer"} | {"cramer": p["cramer"]}
                              for p in e["theta2"]["points"]], "why": e["theta2"]["why"]}
    return e


def _motion_csv(robot, m) -> str:
    n = robot.dof
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    head = ["t"] + [f"q{i}" for i in range(1, n + 1)] + [f"qd{i}" for i in range(1, n + 1)] + \
        [f"qdd{i}" for i in range(1, n + 1)] + ["x", "y", "z"]
    cols = [m["t"][:, None], m["q"], m["qd"], m["qdd"], m["hand"]]
    if "torque" in m:
        for part in ("total", "inertial", "coriolis", "gravity", "friction"):
            head += [f"tau{i}" if part == "total" else f"tau{i}_{part}" for i in range(1, n + 1)]
            cols.append(m["torque"][part])
        head += [f"power{i}" for i in range(1, n + 1)]
        cols.append(m["power"])
    w.writerow(head)
    for row in np.hstack(cols):
        w.writerow([repr(float(v)) for v in row])
    return buf.getvalue()


# --- the whole report ----------------------------------------------------------------------------


#: The file that marks a folder as a kinedyn report: ``kinedyn analyze --force`` replaces only a folder
#: that holds it and the files it lists (see :func:`kinedyn.io._atomic.atomic_folder`).
MARKER = ".kinedyn-report"
MARKER_HEADER = "kinedyn report: written by kinedyn analyze, which may replace this folder (--force)"


def build_report(study, out, *, animation: bool | None = None, force: bool = False, progress=None,
                 data: dict | None = None, parallel: bool = True) -> Path:
    """Compute the study and write its report folder ``out``. Returns the folder.

    Parameters
    ----------
    study : kinedyn.io.study.Study
    out : path
        The report folder; must not exist unless ``force``, which replaces only a report folder (or an
        empty one), atomically: never a folder with other files in it, ``.``, a folder above the current
        one or the home folder (:class:`kinedyn.io._atomic.OutputError`).
    animation : bool, optional
        Render the GIF/MP4 animations (slow part); default from the study's output options.
    progress : callable(label, i, n), optional
        Called while animations render.
    parallel : bool
        Render the still figures on two processes where the system can fork (the files are the same
        either way).
    """
    from ..io._atomic import atomic_folder, check_folder_output

    out = Path(os.fspath(out))
    check_folder_output(out, force=force, marker=MARKER, what="report")  # before the work
    data = compute_study(study) if data is None else data  # StudyError before any file is made
    with atomic_folder(out, force=force, marker=MARKER, header=MARKER_HEADER, what="report") as tmp:
        (tmp / "figures").mkdir()
        (tmp / "data").mkdir()
        ctx = _Ctx(study=study, data=data, folder=tmp, doc=Document(study.title, _subtitle(study)),
                   animation=study.animation if animation is None else animation, progress=progress)
        from ..viz import style

        keys = list(study.sections)
        with style.mpl_style():
            ctx.doc.sections = _build_sections(ctx, keys, parallel)
        if "json" in study.formats:
            (tmp / "data" / "results.json").write_text(json.dumps(results_dict(ctx), indent=1,
                                                                  allow_nan=False), encoding="utf-8")
        if "csv" in study.formats:
            for j, m in enumerate(data["motions"], 1):
                (tmp / "data" / f"motion{j}.csv").write_text(_motion_csv(study.robot, m), encoding="utf-8")
        if "md" in study.formats:
            (tmp / "report.md").write_text(render_markdown(ctx.doc), encoding="utf-8")
        if "html" in study.formats:
            js = None
            if ctx.plotly_used:
                from ..viz import plotlyjs_script

                js = plotlyjs_script()
            (tmp / "report.html").write_text(render_html(ctx.doc, tmp, head_script=js), encoding="utf-8")
        for sub in ("figures", "data"):
            if not any((tmp / sub).iterdir()):
                (tmp / sub).rmdir()
    return out


#: Sections a forked helper builds (and renders) while this process does the others, when there are no
#: animations: they hold about half of the work (the symbolic algebra, the IK figures) and need nothing
#: from the others.
HELPER_SECTIONS = ("fk", "ik")


def _build_sections(ctx: _Ctx, keys: list, parallel: bool) -> list[Section]:
    """Build every section, render its figures, and return the sections in ``keys`` order.

    Without animations (the fast path) and where the system can fork, a copy of this process builds
    :data:`HELPER_SECTIONS` and renders their figures, then sends the finished sections (plain text,
    tables and file names) back through a pipe. If the copy fails, those sections are built here, so
    the report never depends on it. With animations, the sections are built here in turn and their
    still figures are rendered on two processes by :func:`_write_figures`.
    """
    import pickle

    def build(which, sub):
        built = {}
        for key in which:
            title, fn = SECTION_BUILDERS[key]
            built[key] = Section(key, title)
            fn(sub, built[key])
        return built

    helper = [k for k in keys if k in HELPER_SECTIONS]
    if not (parallel and not ctx.animation and helper and _can_fork()):
        built = build(keys, ctx)
        _write_figures(ctx.pending, parallel=parallel)
        return [built[k] for k in keys]
    import sys

    sys.stdout.flush()
    sys.stderr.flush()
    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:  # the helper: build and render its sections, send them, leave without exit handlers
        code = 1
        try:
            os.close(read_end)
            sub = _Ctx(study=ctx.study, data=ctx.data, folder=ctx.folder, doc=ctx.doc, animation=False)
            done = build(helper, sub)
            _write_figures(sub.pending, parallel=False)
            with os.fdopen(write_end, "wb") as fh:
                pickle.dump((done, sub.plotly_used), fh)
            code = 0
        finally:
            os._exit(code)
    os.close(write_end)
    reader = os.fdopen(read_end, "rb")
    try:
        built = build([k for k in keys if k not in helper], ctx)
        _write_figures(ctx.pending, parallel=False)
        payload = reader.read()  # read before waiting: the helper blocks on a full pipe
    finally:
        reader.close()  # on an error here, this also ends a helper still writing (broken pipe)
        _, status = os.waitpid(pid, 0)
    try:
        if os.waitstatus_to_exitcode(status) != 0:
            raise RuntimeError("the helper failed")
        done, used = pickle.loads(payload)
        built.update(done)
        ctx.plotly_used |= used
    except Exception:  # build the helper's share here instead
        ctx.pending.clear()
        built.update(build(helper, ctx))
        _write_figures(ctx.pending, parallel=False)
    return [built[k] for k in keys]


def _subtitle(study) -> str:
    from .. import __version__

    src = study.source
    return f"Made by kinedyn {__version__} from {src}. Units: m, rad, s, kg, N m."
