"""Section "Inverse kinematics"."""

from __future__ import annotations

import math

import numpy as np

from ..document import Equation, Table, Text, tex
from ._page import Page, num, num_tex, vec
from .references import cite

TITLE = "Inverse kinematics"

#: The closed form of the report's arm layout (Craig, chapter 4), in its joint variables q_i and
#: lengths L1 (pedestal), L2 (upper arm), L3 (forearm): waist, then elbow (two signs), then shoulder.
RRR_EQUATIONS = (
    r"q_1 = \operatorname{atan2}(y, x)\ \text{(front)}\quad\text{or}\quad "
    r"q_1 = \operatorname{atan2}(y, x) + \pi\ \text{(back)}",
    r"c_3 = \frac{x^2 + y^2 + (z - L_1)^2 - L_2^2 - L_3^2}{2 L_2 L_3},\qquad q_3 = \pm\arccos c_3",
    r"q_2 = \operatorname{atan2}(u, w) - \operatorname{atan2}(L_3 \sin q_3, L_2 + L_3 \cos q_3)",
    r"u = -(x \cos q_1 + y \sin q_1),\qquad w = z - L_1",
)


def rrr_lengths(robot, tol=1e-9):
    """(L1, L2, L3) when ``robot`` places its hand as ``kinedyn.rrr(L1, L2, L3)`` does for every q (the
    report's layout, whatever its file's DH table or base looks like), else None."""
    from ...kinematics import fk
    from ...kinematics.inverse_analytic import NotInFamilyError, family_geometry
    from ...model import rrr

    try:
        g = family_geometry(robot)
    except NotInFamilyError:
        return None
    L = (float(g.S[2]), g.l2, g.rt)
    if min(L) <= 0:
        return None
    q = np.random.default_rng(0).uniform(-math.pi, math.pi, (16, 3))
    ref = rrr(*L, masses=None)
    same = np.max(np.abs(fk(robot, q)[:, :3, 3] - fk(ref, q)[:, :3, 3]))
    return L if same <= tol * max(1.0, sum(L)) else None


def rrr_closed_form(target, lengths) -> dict:
    """:data:`RRR_EQUATIONS` evaluated for one target: ``r``, ``c3``, ``q3`` (= arccos c3, None out
    of reach), the two waist angles ``q1_front``, ``q1_back`` and ``solutions``, the four (front/back,
    +-) joint vectors (each (3,), rad; none when out of reach)."""
    x, y, z = (float(v) for v in target)
    L1, L2, L3 = lengths
    r = math.hypot(x, y)
    c3 = (x * x + y * y + (z - L1) ** 2 - L2 * L2 - L3 * L3) / (2 * L2 * L3)
    q1f = math.atan2(y, x)
    q1b = math.atan2(-y, -x)  # atan2(y, x) + pi, wrapped to (-pi, pi]
    out = {"r": r, "c3": c3, "q1_front": q1f, "q1_back": q1b, "q3": None, "solutions": {}}
    if abs(c3) > 1:
        return out
    out["q3"] = math.acos(c3)
    for side, q1 in (("front", q1f), ("back", q1b)):
        for sign in (1, -1):
            q3 = sign * out["q3"]
            u, w = -(x * math.cos(q1) + y * math.sin(q1)), z - L1
            q2 = math.atan2(u, w) - math.atan2(L3 * math.sin(q3), L2 + L3 * math.cos(q3))
            q2 = math.atan2(math.sin(q2), math.cos(q2))
            out["solutions"][(side, sign)] = np.array([q1, q2, q3])
    return out


def closed_form(method: str) -> bool:
    """Whether an IK table's ``method`` is one of kinedyn's closed forms (else a numeric search)."""
    return method.startswith("analytic") or "closed" in method


def solved_how(table) -> str:
    """How one target was solved, from its table's ``method`` (and the solver's note: a numeric search's,
    a pitch arm's pitch and roll; a redundant arm's is said once above the tables, :func:`redundant_sentence`,
    not in every caption)."""
    if closed_form(table.method):
        return "solved in closed form" + (f" ({table.note})" if table.note else "")
    if table.redundant:
        return "solved numerically (the solution nearest the reference)"
    return "solved numerically" + (f" ({table.note})" if table.note else "")


def redundant_sentence(robot, tables) -> str:
    """What a redundant arm's IK tables show, said once: "" when no table is of a redundant arm."""
    red = [t for t in tables if t.redundant]
    if not red:
        return ""
    what = ("a tool pose (6 numbers)" if all(t.pose for t in red) else
            "a hand position (3 numbers)" if not any(t.pose for t in red) else "these targets")
    return (f"The arm has {robot.dof} joints, more than {what} fixes, so each target is reached by a continuum of "
            "joint solutions. Each table gives the one within the joint limits nearest the reference, q = 0 "
            "(moved into the joint limits where 0 lies outside them).")


#: A numerically solved joint value is only as exact as the search that found it: its exact zeros come out
#: within about 1e-11 rad of 0 (the Panda's symmetric poses). Below this (rad, or m for a prismatic joint)
#: a numeric table prints 0, the report's rule for rounding noise (:func:`~._page.num`).
NUMERIC_JOINT_NOISE = 1e-9


def joint_cells(robot, row, units, numeric: bool) -> list[str]:
    """One IK row's joint values as the table prints them, in ``units``: a numeric solver's noise about 0
    (:data:`NUMERIC_JOINT_NOISE`) as 0."""
    q = np.where(np.abs(row.q) <= NUMERIC_JOINT_NOISE, 0.0, row.q) if numeric else row.q
    return units.cells(robot, q)


def _equations(page: Page) -> tuple | None:
    """How the targets were solved, as they were (each table's ``method``): the report's layout, solved
    in closed form, gets its equations with its lengths; another arm is told which closed form or the
    numeric method solved it. Returns the lengths of the report's layout when its equations are shown
    (else None)."""
    robot = page.robot
    tables = page.data.ik
    if not tables:
        return None
    closed = [closed_form(t.method) for t in tables]
    L = rrr_lengths(robot) if all(closed) else None
    if L is not None:
        page.add(Text(tex(f"The closed form for this arm (the waist-shoulder-elbow arm of Craig"
                          f"{cite('craig')}, chapter 4), "
                          f"with $L_1 = {L[0]:g}$ m, $L_2 = {L[1]:g}$ m, $L_3 = {L[2]:g}$ m and the target "
                          "$(x, y, z)$: the waist turns the arm's plane onto the target, facing it (front) or "
                          "turned half a turn to reach over the back; the law of cosines in the triangle "
                          "shoulder-elbow-hand gives the elbow, with its two signs (elbow up and down); the "
                          "shoulder follows from the hand's position in the arm's plane, $u$ across and $w$ up "
                          "from the shoulder:")),
                 *(Equation(latex=e) for e in RRR_EQUATIONS))
        return L
    if all(closed) and robot.dof == 3 and robot.ik_geometry.position is not None:
        text = ("This arm is of the waist-shoulder-elbow family but with offsets or a layout the plain arm "
                "(`kinedyn.rrr`) does not have, so its closed form is the family's general one "
                "(`kinedyn.kinematics.inverse_analytic`): the law of cosines on the distance from the shoulder "
                "point to the target gives the elbow angle with its two signs, then the shoulder and the waist "
                "angles follow by atan2.")
    elif all(closed):
        text = "Every target was solved in closed form, the one kinedyn finds for this arm's geometry."
    elif not any(closed):
        text = ("kinedyn has no closed form for these targets on this arm, so they were solved numerically "
                "(Levenberg-Marquardt)" + (". " + redundant_sentence(robot, tables)
                                           if all(t.redundant for t in tables)
                                           else "; each table says how the search went."))
    else:
        text = ("Some targets were solved in closed form and the others numerically (Levenberg-Marquardt); each "
                "table says which.")
    page.add(Text(text))
    if any(t.redundant for t in tables) and not all(t.redundant for t in tables):
        page.add(Text(redundant_sentence(robot, tables)))
    return None


def _substituted(table, L, units) -> Text:
    """The closed form's numbers for one target, beside its table (angles in ``units``)."""
    cf = rrr_closed_form(table.target, L)
    u, a = units.angle, units.text
    words = (f"Here $r = \\sqrt{{x^2 + y^2}} = {num_tex(cf['r'])}$ m, $c_3 = {num_tex(cf['c3'])}$")
    if cf['q3'] is None:
        words += r", so $\lvert c_3\rvert > 1$: out of reach (the table's angles are for the nearest reachable point)."
    else:
        words += (f", so $q_3 = \\pm {a(cf['q3'])}$ {u}; $q_1 = {a(cf['q1_front'])}$ {u} (front) "
                  f"or ${a(cf['q1_back'])}$ {u} (back)")
        words += (": on the waist axis ($r = 0$) $q_1$ is free and the table uses the value given."
                  if cf['r'] <= 1e-9 * max(1.0, sum(L)) else ".")
        signs = {"+": [], "-": []}
        for row in table.solutions:
            if row.valid and abs(row.q[2]) > 1e-12:
                signs["+" if row.q[2] > 0 else "-"].append(row.branch)
        if signs["+"] and signs["-"]:
            words += (f" In the table {' and '.join(signs['-'])} take $q_3 = -\\arccos c_3$, "
                      f"{' and '.join(signs['+'])} $q_3 = +\\arccos c_3$.")
    return Text(tex(words))


def build(page: Page) -> None:
    from ...viz import plot_arm

    robot = page.robot
    tables = page.data.ik
    which = ("The inverse kinematics of each target, its solution" if tables and all(t.redundant for t in tables)
             else "Every solution of the inverse kinematics, each")
    residuals = ("the FK residual is the distance from the tool point to the target, the orientation residual "
                 "the angle between the tool frame and the target's" if any(t.pose for t in tables)
                 else "residual = distance from the hand to the target")
    page.add(Text(f"{which} checked by putting it back through forward kinematics ({residuals})."))
    branch_labels(page)  # what the tables' labels mean, before the first table
    L = _equations(page)
    if page.study.points_scale is not None and page.data.ik:
        page.add(Text(f"The study gives no points, so these are the built-in study's two points scaled to "
                      f"this arm's reach ({page.robot.reach:.3g} m against the built-in RRR arm's 7 m: "
                      f"× {page.study.points_scale:.3g}, to the millimetre) and placed on its base.", kind="note"))
    if page.study.points_posed and page.data.ik:
        page.add(Text("The study gives no points, so these are two tool poses chosen for this arm: in front of "
                      "it (the side it reaches to at q = 0), the tool's z axis pointing down and its x axis away "
                      "from the base, where the most IK solutions are valid.", kind="note"))
    for j, table in enumerate(page.data.ik, 1):
        p = np.asarray(table.target)[:3, 3] if table.pose else table.target  # the tool point
        units = page.units
        turn = [] if not table.pose else \
            ["-" if r.orientation_residual is None else f"{r.orientation_residual:.1e}" for r in table.solutions]
        numeric = not closed_form(table.method)
        rows = [[r.branch, *joint_cells(robot, r, units, numeric), r.verdict,
                 "-" if r.residual is None else f"{r.residual:.1e}", *turn[k:k + 1]]
                for k, r in enumerate(table.solutions)]
        head = ["branch", *(tex(f"$q_{{{i}}}$ ({units.of(robot.revolute[i - 1])})") for i in range(1, robot.dof + 1)),
                "valid", "FK residual (m)", *(["orientation residual (rad)"] if table.pose else [])]
        what = f"Target {vec(p, 3)} m"
        if table.pose:
            from ...transforms import matrix_to_rpy

            rpy = matrix_to_rpy(np.asarray(table.target)[:3, :3])
            what = (f"Target pose: the tool at {vec(p, 3)} m, roll, pitch, yaw "
                    f"({', '.join(units.given(x) for x in rpy)}) {units.angle}")
        cap = f"{what}, {solved_how(table)}" + (f": {table.reason}" if table.reason else "")
        page.add(Table(head, rows, caption=cap))
        if L is not None and np.shape(p) == (3,):
            page.add(_substituted(table, L, page.units))
        valid = [r for r in table.solutions if r.valid]
        if valid:
            groups = _same_shapes(robot, valid)
            note = ""
            if table.boundary or table.waist_axis:
                note = f" {table.reason[:1].upper()}{table.reason[1:]}." if table.reason else ""
            elif len(groups) < len(valid):
                pairs = "; ".join(" = ".join(g) for g in groups if len(g) > 1)
                note = (f" These {len(valid)} joint solutions are only {len(groups)} different arm shapes "
                        f"({pairs}): turning the waist by π and mirroring shoulder and elbow puts every "
                        "link in the same place, as it does for any arm without a shoulder offset.")
            fig = plot_arm(robot, np.array([r.q for r in valid]), frames=False,
                           title=page.titled(f"{'every IK solution' if len(valid) > 1 else 'the IK solution'} for "
                                             f"{vec(p, 3)} m"))
            _label_shapes(fig.axes[0], robot, valid, groups, p)
            solid = next(" = ".join(g) for g in groups if valid[-1].branch in g)
            what = (f"The {len(valid)} IK solutions for {vec(p, 3)} m (the last, {solid}, drawn solid; "
                    if len(valid) > 1 else f"The IK solution for {vec(p, 3)} m ({solid}; ")
            page.add(page.figure(fig, f"ik_point{j}", f"{what}the target ringed in red).{note}"))
    runs = page.data.circle
    if runs:
        c = page.study.circle
        ok = [r for r in runs if r.error is None]
        for r in runs:
            if r.error is not None:
                page.add(Text(f"Circle on branch {r.branch}: {r.error}", kind="note"))
        if ok:
            rows = [[r.branch, f"{r.path_error:.1e}", num(r.min_manipulability)] for r in ok]
            unit = tex(r"$\mathrm{m^3/rad^3}$") if robot.dof == 3 and all(robot.revolute) else ("translational",)
            page.add(Text(f"The hand on a circle: centre {vec(c.center, 3)} m, radius {c.radius:g} m, normal "
                          f"{vec(c.normal, 3)}, {c.duration:g} s, solved by IK at every sample and kept on "
                          f"one branch."),
                     Table(["branch", "max distance from the circle (m)", ("min manipulability (", *unit, ")")],
                           rows))
            phi = np.linspace(0, 2 * math.pi, 120)
            from ...trajectory.cartesian import plane_basis

            _, e1, e2 = plane_basis(c.normal)
            ring = np.array(c.center) + c.radius * (np.outer(np.cos(phi), e1) + np.outer(np.sin(phi), e2))
            qs, titles = [r.q for r in ok], [r.branch for r in ok]
            view = page.interactive_arms("ik_circle", qs, ok[0].t, titles, hand_path=ring)
            theirs = " (the original report's figures 3 and 4)" if page.study.is_report_study else ""
            live = f"The hand following the circle on each branch, side by side{theirs}; press Play or move the slider."
            if page.animations:
                from ...viz import animate_side_by_side

                anim = animate_side_by_side(robot, qs, titles=titles, t=ok[0].t, fps=page.study.fps,
                                            frames=page.nframes(ok[0].t), reference=ring,
                                            title=page.titled("the hand on the circle"))
                fig = page.animation(anim, "ik_circle", "The hand following the circle on each branch, "
                                     f"side by side{theirs}.")
                if fig is not None:
                    fig.interactive, fig.interactive_caption = view, live
                    page.add(fig)
            else:
                from ...viz import plot_arms_side_by_side

                t = ok[0].t
                k = (np.arange(4) * (len(t) - 1) / 4).round().astype(int)  # the end is the start again
                when = ", ".join(f"{t[i]:g}" for i in k)
                fig = plot_arms_side_by_side(robot, [q[k] for q in qs], titles=titles, path=ring,
                                             title=page.titled("the hand on the circle"))
                page.add(page.figure(fig, "ik_circle", f"The arm on the circle at t = {when} s (the last drawn "
                                     f"solid) on each branch, side by side{theirs}.", interactive=view,
                                     interactive_caption=live))


def textbook_name(label: str) -> str:
    """The textbook's name of a waist-shoulder-elbow branch: ``front-down`` -> "elbow down",
    ``back-up`` -> "elbow up, shoulder back" (the aliases of
    :data:`kinedyn.kinematics.inverse_analytic.BRANCH_ALIASES`, in words)."""
    side, elbow, *wrist = label.split("-")
    return (f"elbow {elbow}" + ("" if side == "front" else ", shoulder back")
            + (", wrist flipped" if wrist == ["flip"] else ""))


def branch_labels(page: Page) -> None:
    """Define the branch labels where the report first uses them: one sentence, and a side view of the
    solutions for the study's first IK point, each named by its label and its textbook name."""
    robot = page.robot
    if robot.ik_geometry.position is None:  # not a waist-shoulder-elbow arm: no such labels
        return
    page.add(Text("Branch labels: such an arm reaches a point in up to four ways, named by two choices, "
                  "**front** or **back** (the waist facing the target, or turned half a turn away with the "
                  "arm leaning back over the shoulder) and **up** or **down** (the elbow above or below the "
                  "line from the shoulder to the target); textbooks call front-up and front-down "
                  "*elbow up* and *elbow down*, and either name is accepted wherever a branch is given."))
    table = next((t for t in page.data.ik if any(r.valid for r in t.solutions)), None)
    if table is None:
        return
    from ...viz import plot_branches

    valid = [r for r in table.solutions if r.valid]
    groups = _same_shapes(robot, valid)
    by_label = {r.branch: r.q for r in valid}
    names = [" = ".join(g) + f" ({textbook_name(g[0])})" for g in groups]
    fig = plot_branches(robot, np.array([by_label[g[0]] for g in groups]),
                        [x.replace(" (", "\n(") for x in names], table.target,
                        title=page.titled(f"the IK branches for {vec(table.target, 3)} m"))
    same = (" For this arm a back solution has the same shape as a front one (the waist turned by π, "
            "shoulder and elbow mirrored), so each shape carries two labels." if len(groups) < len(valid) else "")
    page.add(page.figure(fig, "ik_branches", f"The IK solutions for {vec(table.target, 3)} m, seen in the "
                         f"plane through the waist axis and the target: {'; '.join(names)}. The elbow of an "
                         f"up branch lies above the dashed line from the shoulder to the target.{same}"))


def _label_shapes(ax, robot, solutions, groups, target) -> None:
    """Name each drawn arm shape by its branch labels (at its elbow) and mark the target."""
    from ...kinematics import fk_frames

    by_label = {r.branch: r.q for r in solutions}
    # the elbow: the frame at joint 3 (modified DH), or at link 2's far end (standard DH)
    k = min(3 if robot.convention == "mdh" else 2, robot.dof)
    at: list[tuple[np.ndarray, list[str]]] = []  # the shapes whose elbows coincide share one label
    for names in groups:
        elbow = fk_frames(robot, by_label[names[0]])[k, :3, 3]
        for p, labels in at:
            if np.max(np.abs(p - elbow)) <= 1e-6 * max(1.0, robot.reach):
                labels.append(" = ".join(names))
                break
        else:
            at.append((elbow, [" = ".join(names)]))
    for elbow, text in _apart(ax, [(p, shared_label(labels)) for p, labels in at]):
        ax.text(*elbow, text, fontsize=9, color="#333333", zorder=10, linespacing=1.3,
                bbox={"facecolor": "white", "alpha": 0.75, "edgecolor": "none", "pad": 1.5})
    # a ring around the tool point, which every solution puts on the target: both stay visible
    ax.scatter(*np.asarray(target, dtype=float), marker="o", s=420, facecolors="none", edgecolors="#C62828",
               linewidths=2.2, zorder=11, label="target")
    ax.legend(loc="upper left", fontsize=9)


def _apart(ax, labels, near_px: float = 16.0, wide_px: float = 170.0):
    """Labels ``(point (3,), text)`` whose points the 3-D view draws so close that their texts would
    overlap (within ``near_px`` up or down and ``wide_px`` across, on the figure as drawn), as one label of
    several lines at the first point; the others as they are. Each text starts with a space."""
    from mpl_toolkits.mplot3d import proj3d

    M = ax.get_proj()
    screen = []
    for p, _ in labels:
        x, y, _z = proj3d.proj_transform(*p, M)
        screen.append(ax.transData.transform((x, y)))
    out: list[tuple[np.ndarray, list[str], np.ndarray]] = []
    for (p, text), xy in zip(labels, screen, strict=True):
        for _q, texts, qxy in out:
            if abs(xy[1] - qxy[1]) < near_px and abs(xy[0] - qxy[0]) < wide_px:
                texts.append(text)
                break
        else:
            out.append((p, [text], xy))
    return [(p, "\n".join(" " + t for t in texts)) for p, texts, _ in out]


def shared_label(labels) -> str:
    """One label for arm shapes drawn with the same elbow: ``front-up (noflip, flip)`` for branches that
    differ only in their last part (the wrist), else the labels joined by commas."""
    if len(labels) == 1:
        return labels[0]
    heads = {x.rpartition("-")[0] for x in labels}
    if len(heads) == 1 and "" not in heads and not any("=" in x for x in labels):
        return f"{heads.pop()} ({', '.join(x.rpartition('-')[2] for x in labels)})"
    return ", ".join(labels)


def _same_shapes(robot, solutions, tol=1e-9) -> list[list[str]]:
    """Group IK solutions whose joint frames' origins coincide (the same physical arm shape)."""
    from ...kinematics import fk_frames

    origins = fk_frames(robot, np.array([r.q for r in solutions]))[:, :, :3, 3]
    scale = tol * max(1.0, robot.reach)
    groups: list[list[int]] = []
    for k in range(len(solutions)):
        for g in groups:
            if np.max(np.abs(origins[k] - origins[g[0]])) < scale:
                g.append(k)
                break
        else:
            groups.append([k])
    return [[solutions[k].branch for k in g] for g in groups]
