"""The report of studies other than the built-in one, read as their reader would: a 4-axis desktop arm
with a wrist pitch and two motions, and a UR5e with no motions. What a section says must fit the study's
own arm and what it has (no sentence, number or time that only the 3-joint study gives sense to)."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from report_checks import cited_references

DATA = Path(__file__).parent / "data"

#: A 4-axis arm (waist, shoulder, elbow, wrist pitch; 0.5 kg payload): a vertical line down onto a
#: pick point holding the gripper pointing down, then a joint move over to a place point.
ARM4_STUDY = """\
robot = "engineer_arm.toml"
angle_unit = "deg"
dt = 0.02
[ik]
points = [[0.35, 0.05, 0.25]]
[[motion]]
name = "pick down"
kind = "line"
from = [0.35, 0.05, 0.25]
to = [0.35, 0.05, 0.10]
pitch = -90
duration = 1.5
[[motion]]
name = "move over"
kind = "joint"
from = [0.35, 0.05, 0.25]
to = [0.2, 0.3, 0.25]
pitch = -90
duration = 1.0
"""


#: Every figure's text (title, panel titles, legend heading), by file name, of each report built here.
TITLES: dict[str, dict[str, str]] = {}
#: Every figure's axis labels (y, then x, per panel), by file name.
LABELS: dict[str, dict[str, list[str]]] = {}


def _figure_text(fig) -> str:
    texts = [fig._suptitle.get_text()] if fig._suptitle is not None else []
    for ax in fig.axes:
        texts += [ax.get_title(loc=loc) for loc in ("left", "center", "right")]
    texts += [lg.get_title().get_text() for lg in fig.legends]
    return " | ".join(t for t in texts if t)


def _analyze(folder: Path, name: str, text: str) -> Path:
    """Run the study in ``folder`` (no animations, in this process) and record its figures' text."""
    from kinedyn.io.study import load_study
    from kinedyn.report.build import build_report
    from kinedyn.report.sections._page import Page

    (folder / f"{name}.toml").write_text(text)
    out = folder / f"out_{name}"
    seen = TITLES.setdefault(name, {})
    labels = LABELS.setdefault(name, {})
    figure = Page.figure

    def recording(page, fig, file, *args, **kw):
        seen[file] = _figure_text(fig)
        labels[file] = [lab for ax in fig.axes for lab in (ax.get_ylabel(), ax.get_xlabel()) if lab]
        return figure(page, fig, file, *args, **kw)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(Page, "figure", recording)
        build_report(load_study(folder / f"{name}.toml"), out, animation=False, parallel=False)
    return out


@pytest.fixture(scope="module")
def arm4(tmp_path_factory):
    folder = tmp_path_factory.mktemp("arm4")
    shutil.copy(DATA / "engineer_arm.toml", folder / "engineer_arm.toml")
    return _analyze(folder, "arm4", ARM4_STUDY)


@pytest.fixture(scope="module")
def ur5e(tmp_path_factory):
    """The UR5e alone: every default, no motions."""
    return _analyze(tmp_path_factory.mktemp("ur5e"), "ur5e", 'robot = "ur5e"\n')


def _section(md: str, title: str) -> str:
    start = md.index(f"## {title}\n")
    end = md.find("\n## ", start + 1)
    return md[start:end if end > 0 else None]


def _rows(section: str, caption: str) -> list[list[str]]:
    """The body rows of the Markdown table under ``*caption*`` in ``section``."""
    lines = section[section.index(f"*{caption}"):].splitlines()[2:]
    head = lines.index(next(ln for ln in lines if ln.startswith("| ")))
    rows = []
    for ln in lines[head + 2:]:
        if not ln.startswith("|"):
            break
        rows.append([c.strip() for c in ln.strip("|").split("|")])
    return rows


def test_a_joint_that_does_not_move_has_no_time_of_its_peak(arm4):
    """The vertical line keeps the waist still: its peak speed is 0, at no instant (not "at 0.90 s")."""
    md = (arm4 / "report.md").read_text()
    traj = _section(md, "Trajectory")
    rows = _rows(traj, "Peak joint velocity and acceleration")  # motion 1's table comes first
    assert rows[0][:5] == ["1", "0", "-", "0", "-"]
    assert all(r[2] != "-" and r[4] != "-" for r in rows[1:])  # the moving joints keep their times
    for r in rows[1:]:
        assert float(r[1]) > 0 and 0 <= float(r[2]) <= 1.5


def test_a_holding_need_of_zero_has_no_margin(arm4):
    """The wrist holds a gripper pointing straight down (g = 0 up to rounding): its holding margin is
    "-", as the waist's, not rated / 1e-17 = 5e14."""
    sizing = _section((arm4 / "report.md").read_text(), "Motor selection")
    need = {r[0]: r[3] for r in _rows(sizing, "Torque per joint over the duty cycle")}  # holding
    chosen = {r[0]: r for r in _rows(sizing, "Chosen drives and their margins")}
    assert need["1"] == need["4"] == "0"
    for joint, row in chosen.items():
        margins = row[3:8]
        assert all(m == "-" or 0 < float(m) < 1e6 for m in margins), row
        assert (row[4] == "-") == (need[joint] == "0"), row


def test_sections_without_motions_say_so_not_what_their_figures_would_show(ur5e):
    md = (ur5e / "report.md").read_text()
    for title in ("Dynamics: joint torques", "Requirements per joint", "Motor selection"):
        text = _section(md, title)
        assert "The study has no motions" in text, title
        assert "mass properties" not in text, title  # the UR5e has them; that is not the reason
    assert "torque figure" not in _section(md, "Dynamics: joint torques")
    assert not re.search(r"\bor no mass\b|no motions, or", md)


def test_a_six_joint_arm_is_told_what_its_equations_of_motion_take_as_measured(ur5e):
    """The 6-joint UR5e's section is a note: the entries run to pages, `kinedyn equations` derives them in
    about 15 s (13 s of CPU measured, docs/equations.md's table), not "minutes"; no RNEA sentence without
    motions."""
    from kinedyn.report.sections.equations import MAX_JOINTS

    eq = _section((ur5e / "report.md").read_text(), "Equations of motion")
    assert "> Not shown: the closed forms of a 6-joint arm run to pages per entry" in eq
    assert f"for arms of up to {MAX_JOINTS} joints" in eq and "`kinedyn equations --robot FILE`" in eq
    assert "in about 15 s for the UR5e, 3 minutes for the Panda" in eq and "take minutes" not in eq
    assert "Newton-Euler" not in eq  # the study has no motions
    doc = (Path(__file__).parents[1] / "docs" / "equations.md").read_text()
    assert "| UR5e | 6 | 13 s | 58 kB | 13,000 characters |" in doc and "| Panda | 7 | 164 s |" in doc


@pytest.mark.parametrize("name", ["arm4", "ur5e"])
def test_every_figure_names_its_arm_and_the_ik_title_gives_the_target_as_the_text_does(name, arm4, ur5e):
    """A figure is also read on its own (a PNG out of the folder): its title names the arm. The IK
    figure's title gives the target to the millimetre, as its caption and table do (not (0.38, ...) for
    (0.375, ...)), and says "the" solution when it shows one, "every" when it shows several (the UR5e's
    default points are tool poses, each with its 8 solutions; the 4-axis arm's are positions alone, each
    with its 4 at the default tool pitch)."""
    folder = {"arm4": arm4, "ur5e": ur5e}[name]
    arm = {"arm4": "4-axis desktop arm", "ur5e": "UR5e"}[name]
    titles = TITLES[name]
    files = {p.stem for p in (folder / "figures").glob("*.png")}
    assert files == set(titles) and len(files) >= 5
    for file, text in titles.items():
        assert arm in text, (file, text)
    md = (folder / "report.md").read_text()
    for file in (f for f in titles if f.startswith("ik_point")):
        target = re.search(r"for (\([-0-9., ]+\)) m", titles[file]).group(1)
        if name == "arm4":
            assert f"Target {target} m" in md, (file, titles[file])
            assert "every IK solution" in titles[file]  # a position alone: the 4 at the default pitch
        else:
            assert f"Target pose: the tool at {target} m" in md, (file, titles[file])
            assert "every IK solution" in titles[file]


#: Sentences that fit only the built-in 3-joint study (its arm's shells, its figures, its mistakes).
THREE_JOINT_ONLY = ("stretched or folded", "drawn again", "original report", "only 2 different arm shapes",
                    "Where the original report differs")


@pytest.mark.parametrize("name", ["arm4", "ur5e"])
def test_no_sentence_of_the_three_joint_study_in_another_arms_report(name, arm4, ur5e):
    folder = {"arm4": arm4, "ur5e": ur5e}[name]
    md = (folder / "report.md").read_text()
    for words in THREE_JOINT_ONLY:
        if name == "arm4" and words == "only 2 different arm shapes":   # true of it too: no shoulder offset,
            continue                                                    # its back solutions mirror the front ones
        assert words not in md, words
    assert "near-singular sampled poses marked in red" in md  # what these arms' workspace figure marks
    for bad in ("nan", "inf"):
        assert not re.search(rf"\b{bad}\b", md, re.I), bad


def test_a_pitch_motion_says_the_pitch_it_holds_and_is_compared_on_its_branches(arm4):
    """The pitch arm solves a point with a pitch in closed form, with branch labels: the motion says the
    pitch, and the read-out compares the motion on its four branches instead of calling its IK numeric."""
    md = (arm4 / "report.md").read_text()
    traj = _section(md, "Trajectory")
    assert "IK branch front-up; the tool's pitch held at -90 deg), 1.5 s" in traj  # the study's unit
    assert "the tool's pitch -90 deg at every hand point), 1 s" in traj
    readout = _section(md, "Engineering read-out: branches, profiles, holding")
    assert "numeric" not in readout and "no branch labels" not in readout
    assert readout.count("*The motion on every IK branch that reaches its points") == 2
    head = next(ln for ln in readout.splitlines() if ln.startswith("|  | front-up, the motion's"))
    assert [c.strip() for c in head.strip("|").split("|")][1:] == [
        "front-up, the motion's (elbow up)", "front-down (elbow down)", "back-up (elbow up, shoulder back)",
        "back-down (elbow down, shoulder back)"]


def test_a_study_of_two_motions_stays_well_under_the_page_limit(arm4):
    """plotly.js goes in gzip-compressed (2.3 MB, not 4.8): a study with motions of its own has room
    (this one's page was 5.9 MB, and a third motion took it over 6 MB)."""
    size = (arm4 / "report.html").stat().st_size
    assert size < 4_000_000, size


def test_a_pose_two_joints_must_hold_is_said_once():
    """Motion 2 of the 4-axis study ends in a pose that joints 2 and 3 hold with more than their RMS:
    one clause for the pose, not "holding the end pose needs ...; holding the end pose needs ..."."""
    import numpy as np

    import kinedyn as kd
    from kinedyn.planning.compare import Holding
    from kinedyn.report.sections.readout import holding_sentence

    arm = kd.load_robot(DATA / "engineer_arm.toml")
    h = Holding(motion="move over", start=np.array([0.0, 3.1424, 1.4416, 0.0]),
                end=np.array([0.0, 3.2101, 1.4586, 0.0]),
                rms_torque=np.array([0.2958, 3.1935, 1.4003, 0.02]), peak_torque=np.array([0.52, 3.22, 1.45, 0.03]))
    assert holding_sentence(arm, h) == ("Holding the end pose needs more than the motion's RMS at joints 2 and 3: "
                                        "3.21 N m against 3.19 N m and 1.46 N m against 1.40 N m.")
    h = Holding(motion="m", start=np.array([0.0, 3.5, 0.0, 0.0]), end=np.array([0.0, 3.0, 1.5, 0.0]),
                rms_torque=np.array([0.1, 3.2, 1.4, 0.0]), peak_torque=np.array([0.2, 3.6, 1.6, 0.0]))
    assert holding_sentence(arm, h) == ("Holding the start pose needs 3.50 N m at joint 2, more than the motion's "
                                        "3.20 N m RMS; holding the end pose needs 1.50 N m at joint 3, more than the "
                                        "motion's 1.40 N m RMS.")


def test_the_references_are_exactly_the_works_cited(arm4, ur5e):
    """The UR5e alone computes no torques and has no closed-form equations or cubic: it cites nothing, so
    it lists nothing and has no References section (nor a sentence pointing at one). The 4-axis study
    cites Craig for its cubic first, then Featherstone, ... and van de Straete for the gear ratios."""
    md = (ur5e / "report.md").read_text()
    assert cited_references(md) == [] and "References" not in md
    assert '<section id="references">' not in (ur5e / "report.html").read_text()
    md = (arm4 / "report.md").read_text()
    refs = cited_references(md)
    assert refs[0].startswith("J. J. Craig") and refs[1].startswith("R. Featherstone")
    assert refs[-1].startswith("H.-J. van de Straete") and "van de Straete et al. [" in md
    assert "The methods and their sources are under References." in md


def test_a_four_joint_arm_gets_its_equations_of_motion_checked_along_its_motions(arm4):
    """Four joints are within the budget: the closed forms are shown (the payload's mass as m_p) and
    evaluate to the RNEA torques along both motions."""
    eq = _section((arm4 / "report.md").read_text(), "Equations of motion")
    assert "Not shown" not in eq and "Skipped" not in eq
    # an entry opens its display ($$) or its aligned block (long entries are broken into lines)
    starts = re.findall(r"^([MVU])_\{(\w+)\} = ", eq, flags=re.M)
    assert sorted(set(starts)) == sorted(starts), starts
    assert sum(k == "M" for k, _ in starts) == 10 and sum(k == "V" for k, _ in starts) == 4
    assert ("U", "p") in starts and "m_{p} = 0.5" in eq
    rows = _rows(eq, "The closed forms evaluated along each motion")
    assert [r[0] for r in rows] == ["pick down", "move over"]
    assert all(float(r[2]) < 1e-9 and float(r[3]) > 1 for r in rows), rows


def test_a_degree_study_is_reported_in_degrees_and_its_data_files_in_si(arm4):
    """angle_unit = "deg": the text, the tables and the figure axes give joint values, pitches and rates in
    deg (-90 deg, not -1.5708 rad); results.json and the CSVs stay SI (rad), as the header says."""
    import json
    import math

    md = (arm4 / "report.md").read_text()
    assert "Units: m, deg, s, kg, N m (the data files: SI, angles in rad)." in md.splitlines()[2]
    assert "**4-axis desktop arm**: 4 joints, modified (Craig) DH. Units: m, deg, kg." in md
    assert "| 2 | 90 | 0 | 0 | $q_{2}$ | R | [-180, 180] |" in md  # alpha = 90 deg, the limits in deg
    assert r"Sweep: $q(t) = (60, 60, 60, 60)\,\mathrm{deg} \cdot t / (1\,\mathrm{s})$, from $q = 0$" in md
    eq = _section(md, "Equations of motion")  # the closed forms take q in rad, and say so
    assert r"Here $q$ is in rad and $\dot{q}$ in rad/s, whatever unit" in eq
    rest = md.replace(eq, "").replace("angles in rad", "")
    assert not re.search(r"\brad\b(?!ius)", rest), re.search(r".{60}\brad\b(?!ius).{20}", rest).group(0)
    ik = _rows(_section(md, "Inverse kinematics"), "Target (0.350, 0.050, 0.250) m")
    data = json.loads((arm4 / "data" / "results.json").read_text())
    q_rad = data["ik"][0]["solutions"][0]["q"]
    # degrees to 2 decimals (0.01 deg = 1.7e-4 rad, the 4 decimals of a radian report), read back
    assert all(re.fullmatch(r"-?\d+\.\d\d", x) for r in ik for x in r[1:5]), ik
    assert [float(x) for x in ik[0][1:5]] == pytest.approx([math.degrees(x) for x in q_rad], abs=0.005 + 1e-9)
    assert "| branch | $q_{1}$ (deg) |" in md
    traj = _section(md, "Trajectory")
    peaks = _rows(traj, "Peak joint velocity and acceleration")
    assert all(r[5] == r"$\mathrm{deg/s}$, $\mathrm{deg/s^2}$" for r in peaks)
    t, qd = data["motions"][0]["t"], data["motions"][0]["qd"]
    assert float(peaks[1][1]) == pytest.approx(math.degrees(max(abs(r[1]) for r in qd)), rel=1e-3)
    assert all(re.fullmatch(r"\d+\.\d\d", r[k]) or r[k] == "0" for r in peaks for k in (1, 3)), peaks
    assert len(t) == len(qd)
    readout = _section(md, "Engineering read-out: branches, profiles, holding")
    assert r"jumps by 6.36 $\mathrm{deg/s^2}$" in readout and r"($\mathrm{deg/s^3}$)" in readout
    assert "| 2 | 3.5729 | 3.2551 | 23.42 | 1.3633 |\n" in _section(md, "Requirements per joint")  # units in the head
    assert ("| joint | peak $\\lvert\\tau\\rvert$ (N m) | RMS $\\tau$ (N m) | peak $\\lvert\\dot{q}\\rvert$ (deg/s) |"
            in md)
    assert LABELS["arm4"]["motion1_joints"] == ["q (deg)", "q̇ (deg/s)", "q̈ (deg/s²)", "t (s)"]
    assert data["units"] == "SI: m, rad, s, kg, N m"
    csv = (arm4 / "data" / "motion1.csv").read_text().splitlines()
    assert csv[0].startswith("t,q1,q2,q3,q4,qd1,")
    q4 = data["motions"][0]["q"][0][3]
    assert float(csv[1].split(",")[4]) == pytest.approx(q4, abs=1e-9) and -math.pi < q4 < 0  # q4 at t = 0, in rad


def test_tiny_values_print_in_fixed_notation_and_small_inertias_in_kg_cm2(arm4):
    """No e-notation but for the residual columns (errors near 1e-16, written so on purpose): a torque part of
    -9.9e-05 N m among 4-decimal values is -0.0001, an energy of 2.2e-07 J is 0.0000 (not zero, below the last
    decimal); the desktop arm's inertias (at most 0.0034 kg m^2) are in kg cm^2, read back to the link's."""
    import kinedyn as kd

    md = (arm4 / "report.md").read_text()
    shown = re.sub(r"\| (\d\.\de-\d\d) \|", "| r |", md)  # the residual columns (FK, closed forms)
    assert not re.search(r"\d[eE][-+]?\d", shown), re.search(r".{80}\d[eE][-+]?\d.{20}", shown).group(0)
    dyn = _section(md, "Dynamics: joint torques")
    rows = _rows(dyn, "Each joint's torque at its peak")
    assert rows[2][3] == "-0.0001"  # joint 3's C qd at its peak, -9.9e-05 N m
    for r in rows:
        parts = [float(x) for x in r[2:6]]
        assert sum(parts[:3]) == pytest.approx(parts[3], abs=2.5e-4)  # the parts still add up to tau, to print
    energy = _rows(_section(md, "Motor selection"), "Speed, power and energy per joint")
    assert energy[3][-1] == "0.0000"
    mass = _rows(_section(md, "The arm"), "Mass properties")
    assert "(inertia about the centre of mass, $\\mathrm{kg\\,cm^2}$)" in md
    robot = kd.load_robot(DATA / "engineer_arm.toml")
    for r, lk in zip(mass, robot.links, strict=True):
        assert [float(x) for x in r[4:7]] == pytest.approx(np.diag(lk.inertial.inertia) * 1e4, abs=0.005 + 1e-9)
    assert mass[3][4] == "0.05"  # 5e-6 kg m^2, the hand about its own axis


def test_numbers_that_print_alike_are_said_once(arm4):
    """Move over's trapezoid has the cubic's RMS at joint 2 to the shown digits: "the same RMS, 3.19 N m",
    not "RMS 3.19 N m against 3.19 N m"; no sentence of the read-out sets two equal numbers against each other."""
    readout = _section((arm4 / "report.md").read_text(), "Engineering read-out: branches, profiles, holding")
    assert "with the same RMS, 3.19 N m" in readout
    assert "the peaks of joints 2 and 4 are inside the motion, at $t$ = 0.72 and 0.52 s" in readout  # one clause
    assert not re.search(r"(\d[\d.]*) (N m|m) against \1 \2", readout)
    assert not re.search(r"from (\d[\d.]*) to \1 m", readout)  # an elbow height that does not change


def test_noise_in_a_sentence_prints_as_zero():
    """The rule of the tables (kinedyn._text.tidy) holds in the read-out's sentences: a value within 1e-12 of
    its quantity's scale is 0, a small value of a small quantity keeps its digits."""
    import numpy as np

    import kinedyn as kd
    from kinedyn.planning.compare import Holding
    from kinedyn.report.sections.readout import holding_sentence, short

    assert short(3e-17) == "0" and short(-2e-13, scale=1.0) == "0" and short(3e-9) == "3e-09"
    assert short(2.5e-13, scale=1e-13) == "2.5e-13"
    assert [short(x) for x in (1.592e-05, -0.0031, 0.0949, 0.095, 1.5e-6)] == ["0.000016", "-0.0031", "0.095",
                                                                             "0.10", "0.0000015"]
    arm = kd.load_robot(DATA / "engineer_arm.toml")
    h = Holding(motion="m", start=np.array([0.0, 4e-16, 0.0, 1e-17]), end=np.array([0.0, -3e-16, 0.0, 0.0]),
                rms_torque=np.array([0.1, 1e-17, 0.2, 0.0]), peak_torque=np.array([0.2, 0.3, 0.4, 0.0]))
    assert holding_sentence(arm, h) == "Gravity needs no torque to hold either end pose."
