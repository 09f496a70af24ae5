"""`kinedyn analyze`: the report folder, its numbers, its HTML in a real browser, and study-file errors."""

from __future__ import annotations

import json
import math
import shutil

import numpy as np
import pytest
from report_checks import cited_references

import kinedyn as kd
from kinedyn.cli import main
from kinedyn.dynamics import rnea
from kinedyn.io.study import default_study, load_study
from kinedyn.io.study_template import study_template


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """The default study, full (with animations), run once from an empty folder like a new user."""
    folder = tmp_path_factory.mktemp("user")
    import os

    cwd = os.getcwd()
    os.chdir(folder)
    try:
        code = main(["analyze", "--quiet"])
    finally:
        os.chdir(cwd)
    assert code == 0
    return folder / "kinedyn-report"


EXPECTED = [
    "report.html", "report.md", "data/results.json", "data/motion1.csv",
    "figures/arm_q0.png", "figures/arm_q0.svg", "figures/workspace.png", "figures/workspace.svg",
    "figures/fk_sweep.gif", "figures/ik_branches.png", "figures/ik_point1.png", "figures/ik_point2.png",
    "figures/ik_circle.gif",
    "figures/motion1_joints.png", "figures/motion1_joints.svg", "figures/motion1_path.png",
    "figures/motion1_torques.png", "figures/motion1_torques.svg", "figures/motion1_power.png",
]


def test_every_file_is_written(report):
    for name in EXPECTED:
        path = report / name
        assert path.is_file() and path.stat().st_size > 0, name
    assert not list(report.parent.glob(".kinedyn-report*")), "a temporary folder was left behind"
    from PIL import Image

    with Image.open(report / "figures" / "ik_circle.gif") as im:
        assert im.n_frames > 10
    md = (report / "report.md").read_text()
    assert md.count("only 2 different arm shapes") == 2  # both IK points of the report's arm
    for ref in __import__("re").findall(r"\]\((figures/[^)]+)\)", md):
        assert (report / ref).is_file(), ref


def cubic(q0, qf, t, T=1.0):
    """The report's rest-to-rest cubic, written out: q0 + 3 d (t/T)^2 - 2 d (t/T)^3."""
    d = qf - q0
    s = t / T
    return q0 + d * (3 * s**2 - 2 * s**3), d * (6 * s - 6 * s**2) / T, d * (6 - 12 * s) / T**2


def test_results_json_matches_the_library(report):
    data = json.loads((report / "data" / "results.json").read_text())
    mot = data["motions"][0]
    robot = kd.rrr()
    q0, qf = np.array(mot["q0"]), np.array(mot["qf"])
    # The corrected joint angles (DESIGN.md errata 5), checked by FK against the study's points.
    np.testing.assert_allclose(q0, [0.7854, -2.6642, 2.5102], atol=5e-5)
    np.testing.assert_allclose(qf, [0.8961, -2.0733, 1.8813], atol=5e-5)
    np.testing.assert_allclose(kd.fk(robot, q0)[:3, 3], [1.3, 1.3, 1.3], atol=1e-12)
    np.testing.assert_allclose(kd.fk(robot, qf)[:3, 3], [2.0, 2.5, 2.5], atol=1e-12)
    # The joint-2 cubic of the errata: -2.6642 + 1.7726 t^2 - 1.1817 t^3.
    np.testing.assert_allclose(np.array(mot["coefficients"])[1], [-2.6642, 0, 1.7726, -1.1817], atol=5e-5)
    # Torques at t = 0.5 s: rnea on the cubic written out here.
    t = np.array(mot["t"])
    k = int(np.argmin(abs(t - 0.5)))
    assert t[k] == pytest.approx(0.5)
    q, qd, qdd = cubic(q0, qf, 0.5)
    np.testing.assert_allclose(mot["torque"]["total"][k], rnea(robot, q, qd, qdd), rtol=1e-12, atol=1e-14)
    parts = mot["torque"]
    np.testing.assert_allclose(np.sum([parts[p][k] for p in ("inertial", "coriolis", "gravity", "friction")],
                                      axis=0), parts["total"][k], atol=1e-14)
    # Peak speed of a rest-to-rest cubic is 1.5 |qf - q0| / T at t = T/2, and peak |q''| is 6 |qf - q0| / T^2.
    np.testing.assert_allclose(mot["peak_qd"], 1.5 * np.abs(qf - q0), rtol=1e-12)
    np.testing.assert_allclose(mot["peak_qdd"], 6 * np.abs(qf - q0), rtol=1e-12)
    # Requirements are the peaks of the motion's own samples.
    tau = np.array(parts["total"])
    np.testing.assert_allclose(data["requirements"]["peak_torque"], np.abs(tau).max(axis=0))
    # The errata, computed: theta2 of the report beside ours, its mass matrix asymmetric.
    e = data["errata"]
    th = {p["point"]: p for p in e["theta2"]["points"]}
    assert th["start"]["report_theta2"] == 3.1416 and th["start"]["theta2"] == pytest.approx(-2.6642, abs=5e-5)
    assert e["mass_matrix"]["report_M23"] != pytest.approx(e["mass_matrix"]["report_M32"])
    assert e["mass_matrix"]["asymmetry"] == 0.0
    np.testing.assert_allclose(e["matlab_d_on_joint2"]["matlab_hand"], [0, -1, 3], atol=1e-12)
    np.testing.assert_allclose(e["matlab_d_on_joint2"]["hand"], [0, 0, 4], atol=1e-12)
    # CSV has the same numbers as the JSON.
    csv = np.genfromtxt(report / "data" / "motion1.csv", delimiter=",", names=True)
    np.testing.assert_allclose(csv["tau2"], tau[:, 1], rtol=0, atol=0)


def test_html_equation_uses_the_shorthand_and_a_math_font(report):
    html = (report / "report.html").read_text()
    fk = html[html.index('<section id="fk">'):html.index('<section id="ik">')]
    matrix = fk[fk.index('<div class="eq">'):]
    matrix = matrix[:matrix.index("</div>")]  # the pose (the words beside it say s23 = sin(q2 + q3))
    assert "<msub><mi>s</mi><mi>23</mi></msub>" in matrix and "<mi>sin</mi>" not in matrix
    assert '"DejaVu Math TeX Gyre"' in html  # a font with a MATH table: the brackets stretch


def _browser_wait_ms() -> float:
    """How long the browser may take to start, load the page and draw its plots: Playwright's 30 s,
    stretched by the machine's load (runnable processes per core, up to 10 times). The page is one
    offline file (file://, nothing fetched), so a wait is CPU time only: unpacking 2 MB of plotly and
    drawing the plots, which a 2-core machine at load 13 does six times slower. Still bounded: a page
    that never loads or never draws fails."""
    import os

    busy = os.getloadavg()[0] / (os.cpu_count() or 1)
    return 30_000 * min(max(1.0, busy), 10.0)


def _chromium(playwright):
    """Debian's headless Chromium, started as this closed, root-run machine needs it."""
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    assert exe, "Debian's chromium is needed for this test (apt-get install chromium; .ci/run installs it)"
    return playwright.chromium.launch(executable_path=exe, timeout=_browser_wait_ms(), args=[
        "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
        "--no-first-run", "--disable-sync"])


def _open(browser, url, width, requests=None):
    """A new page of ``width`` px with the report at ``url``: loaded (the "load" event: the page and the
    images in it) and its first plotly view drawn, each within :func:`_browser_wait_ms`, as every later
    wait on the page. Returns the page and the errors its console and scripts reported; ``requests``
    (a list) gets every URL the page asked for."""
    page = browser.new_page(viewport={"width": width, "height": 900})
    wait = _browser_wait_ms()
    page.set_default_timeout(wait)
    page.set_default_navigation_timeout(wait)
    errors = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    if requests is not None:
        page.on("request", lambda r: requests.append(r.url))
    page.goto(url, wait_until="load")
    page.wait_for_selector(".js-plotly-plot .main-svg")
    return page, errors


def test_html_report_in_headless_chromium(report, tmp_path):
    from playwright.sync_api import sync_playwright

    url = (report / "report.html").resolve().as_uri()
    with sync_playwright() as p:
        browser = _chromium(p)
        try:
            requests = []
            page, errors = _open(browser, url, 1280, requests)
            assert errors == []
            assert [u for u in requests if not u.startswith(("file:", "data:", "blob:"))] == []
            assert page.locator(".js-plotly-plot").count() >= 1
            assert page.locator(".slider-container").count() >= 1  # the time slider
            assert page.get_by_text("Play").count() >= 1 and page.get_by_text("Pause").count() >= 1
            from kinedyn.planning.study import SECTIONS

            assert page.locator("section").count() == len(SECTIONS)
            assert "Where the original report differs" in page.inner_text("nav")
            page.locator(".js-plotly-plot").first.scroll_into_view_if_needed()
            shot = tmp_path / "report.png"
            page.screenshot(path=str(shot))
        finally:
            browser.close()
    from PIL import Image

    pixels = np.asarray(Image.open(shot).convert("L"), dtype=float)
    assert pixels.shape == (900, 1280)
    # A blank page is one flat colour; the report's view has text, axes and the arm drawn on it.
    assert pixels.std() > 5 and (pixels < 160).mean() > 0.005, "the screenshot is blank"


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_no_animation_and_force(capsys, tmp_path):
    out = tmp_path / "r"
    code, _, err = run(capsys, "analyze", "--no-animation", "-o", str(out), "--quiet")
    assert code == 0 and err == ""
    assert not list(out.glob("figures/*.gif"))
    assert (out / "figures" / "fk_sweep.png").is_file()
    code, _, err = run(capsys, "analyze", "--no-animation", "-o", str(out))
    assert code == 2 and err.count("\n") == 1 and "use --force" in err
    (out / "figures" / "fk_sweep.png").write_bytes(b"old")
    code, text, _ = run(capsys, "analyze", "--no-animation", "-o", str(out), "--force")
    assert code == 0 and "Report written to" in text
    assert (out / "figures" / "fk_sweep.png").read_bytes()[:4] == b"\x89PNG"  # replaced
    assert ".kinedyn-report" not in text  # the marker is not one of the files the summary lists


def test_a_crash_leaves_no_half_report(capsys, tmp_path, monkeypatch):
    from kinedyn.report.sections import dynamics

    def boom(page):
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(dynamics, "build", boom)
    with pytest.raises(RuntimeError):
        main(["analyze", "--no-animation", "-o", str(tmp_path / "r"), "--quiet"])
    assert list(tmp_path.iterdir()) == []


def test_init_study_round_trip(capsys, tmp_path):
    path = tmp_path / "study.toml"
    code, out, _ = run(capsys, "init-study", str(path))
    assert code == 0 and path.read_text() == study_template()
    study = load_study(path)
    assert study.robot == default_study().robot
    assert study.motions == default_study().motions and study.circle == default_study().circle
    code, _, err = run(capsys, "init-study", str(path))
    assert code == 2 and "--force" in err


def test_study_with_its_own_arm_and_motions(capsys, tmp_path):
    (tmp_path / "arm.toml").write_text(kd.io.robot_to_toml(kd.rrr(1.0, 2.0, 1.5, inertia="rod")))
    (tmp_path / "s.toml").write_text('''
title = "my arm"
robot = "arm.toml"
dt = 0.02
[ik]
points = [[1.0, 1.0, 1.5]]
[[motion]]
name = "line"
kind = "line"
from = [1.0, 1.0, 1.5]
to = [1.5, 0.5, 2.0]
duration = 1.0
[[motion]]
name = "via"
kind = "via"
points_q = [[0.0, -0.5, 1.0], [0.5, -0.8, 1.2], [1.0, -0.5, 0.8]]
durations = [0.5, 0.5]
[sections]
include = ["arm", "trajectory", "dynamics", "requirements"]
[output]
formats = ["html", "json"]
''')
    out = tmp_path / "out"
    code, text, err = run(capsys, "analyze", str(tmp_path / "s.toml"), "-o", str(out), "--no-animation")
    assert code == 0, err
    data = json.loads((out / "data" / "results.json").read_text())
    assert [m["name"] for m in data["motions"]] == ["line", "via"]
    line = data["motions"][0]
    hand = np.array(line["hand"])
    # FK of every sample of the line lies on the segment.
    a, b = np.array([1.0, 1.0, 1.5]), np.array([1.5, 0.5, 2.0])
    s = (hand - a) @ (b - a) / ((b - a) @ (b - a))
    np.testing.assert_allclose(hand, a + np.outer(s, b - a), atol=1e-9)
    assert data["errata"] is None and not (out / "report.md").exists()
    assert "Where the original" not in (out / "report.html").read_text()
    # The requirements' RMS torque is over both motions done one after the other (2 s in all), which
    # lies between the two motions' own RMS values; the peak is the larger of the two peaks.
    req, (m1, m2) = data["requirements"], data["motions"]
    sq = sum(np.trapezoid(np.array(m["torque"]["total"]) ** 2, m["t"], axis=0) for m in (m1, m2))
    np.testing.assert_allclose(req["rms_torque"], np.sqrt(sq / 2.0), rtol=1e-12)
    lo, hi = np.minimum(m1["rms_tau"], m2["rms_tau"]), np.maximum(m1["rms_tau"], m2["rms_tau"])
    assert np.all(lo <= np.array(req["rms_torque"]) + 1e-12) and np.all(np.array(req["rms_torque"]) <= hi + 1e-12)
    np.testing.assert_allclose(req["peak_torque"], np.maximum(m1["peak_tau"], m2["peak_tau"]))


BAD = [
    ("titel = 'x'\n", "unknown top-level key 'titel'"),
    ("dt = -1\n", "dt must be > 0"),
    ("robot = 'missing.toml'\n", "robot: file 'missing.toml' not found"),
    ("[sections]\ninclude = ['arm', 'dinamics']\n", "unknown section"),
    ("[[motion]]\nkind = 'spiral'\nduration = 1\n", "motion 1: kind must be one of"),
    ("[[motion]]\nfrom = [1, 1, 1]\nto = [2, 2, 2]\n", "motion 1: missing required key 'duration'"),
    ("[[motion]]\nfrom = [1, 1]\nto = [2, 2, 2]\nduration = 1\n", "motion 1: from must be a list of 3 numbers"),
    ("[output]\ndpi = 'high'\n", "output: dpi must be a whole number"),
    ("[[motion]]\nkind = 'line'\nfrom = [1, 1, 1]\nto = [2, 2, 2]\nduration = 1\nradius = 2\n",
     "key 'radius' does not apply"),
    ("title = \n", "TOML syntax error"),
    ("[ik.circle]\nbranches = ['elbow-upp']\n", "ik.circle: branches: unknown branch \"elbow-upp\""),
    ("[[motion]]\nfrom = [1.3, 1.3, 1.3]\nto = [2, 2.5, 2.5]\nduration = 1\nbranch = 'front-dwn'\n",
     "motion 1: branch: unknown branch \"front-dwn\" (did you mean \"front-down\"?)"),
    ("dt = 5.0\n", "dt = 5 s is too coarse for the fk sweep"),
    ("[[motion]]\nkind = 'via'\npoints_q = [[0, 0, 0], [1, 1, 1]]\ndurations = [1, 2]\n",
     "durations must be 1 number > 0"),
    ("[robot]\nname = 'mine'\n", "robot: no [[robot.link]] tables"),  # spelled as in a study file
]


@pytest.mark.parametrize(("text", "message"), BAD)
def test_study_file_mistakes_are_one_line_errors(capsys, tmp_path, text, message):
    path = tmp_path / "s.toml"
    path.write_text(text)
    code, out, err = run(capsys, "analyze", str(path), "-o", str(tmp_path / "out"))
    assert code == 2 and out == ""
    assert err.startswith("kinedyn: error: ") and err.count("\n") == 1 and "Traceback" not in err
    assert message in err and str(path) in err
    assert not (tmp_path / "out").exists()


def test_unreachable_motion_exits_1_without_output(capsys, tmp_path):
    path = tmp_path / "s.toml"
    path.write_text("[[motion]]\nfrom = [1.3, 1.3, 1.3]\nto = [9, 9, 9]\nduration = 1\n")
    code, out, err = run(capsys, "analyze", str(path), "-o", str(tmp_path / "out"))
    assert code == 1 and out == "" and err.count("\n") == 1
    assert "out of reach" in err and "end" in err
    assert err.startswith(f"kinedyn: error: {path}: motion 1: ")  # where, as the other study errors say
    assert not (tmp_path / "out").exists()


def test_same_shape_groups_follow_the_geometry():
    from kinedyn.report.kinematics import ik_table
    from kinedyn.report.sections.ik import _same_shapes

    robot = kd.rrr()
    sols = [r for r in ik_table(robot, (1.3, 1.3, 1.3)).solutions if r.valid]
    assert sorted(map(sorted, _same_shapes(robot, sols))) == [["back-down", "front-down"], ["back-up", "front-up"]]
    # With a shoulder offset (d2 != 0) the waist-turned solutions are really different shapes.
    offset = robot.replace(links=(robot.links[0], robot.links[1].replace(d=0.4), robot.links[2]))
    sols = [r for r in ik_table(offset, (1.3, 1.3, 1.3)).solutions if r.valid]
    assert len(sols) == 4 and len(_same_shapes(offset, sols)) == 4


def test_parallel_rendering_writes_the_same_figures(tmp_path):
    from kinedyn.report.build import build_report

    study = default_study()
    one = build_report(study, tmp_path / "one", animation=False, parallel=False)
    two = build_report(study, tmp_path / "two", animation=False, parallel=True)
    names = sorted(p.name for p in (one / "figures").iterdir())
    assert names == sorted(p.name for p in (two / "figures").iterdir()) and len(names) >= 20
    for name in names:
        if name.endswith(".png"):
            assert (one / "figures" / name).read_bytes() == (two / "figures" / name).read_bytes(), name
    for name in ("report.md", "report.html", "data/results.json"):
        assert (one / name).read_bytes() == (two / name).read_bytes(), name


def test_a_worker_that_dies_is_made_up_for(tmp_path, monkeypatch):
    """A section whose worker process dies (the pool breaks) is built here instead: the report is whole
    and the same as one built without workers."""
    import os

    from kinedyn.report.build import build_report
    from kinedyn.report.sections import fk

    parent, real = os.getpid(), fk.build

    def dies_in_a_worker(page):
        if os.getpid() != parent:
            os._exit(1)
        real(page)

    monkeypatch.setattr(fk, "build", dies_in_a_worker)
    out = build_report(default_study(), tmp_path / "r", animation=False, parallel=True)
    monkeypatch.setattr(fk, "build", real)
    serial = build_report(default_study(), tmp_path / "s", animation=False, parallel=False)
    for name in ("report.md", "report.html", "figures/fk_sweep.png", "figures/ik_point1.png"):
        assert (out / name).read_bytes() == (serial / name).read_bytes(), name


def test_the_html_page_sets_italic_and_bold_as_the_markdown_marks_them(report):
    """*elbow up* in a sentence is italic on the HTML page (was shown with its asterisks); a product in code or
    between word characters (m3*L3) keeps its asterisks."""
    from kinedyn.report.document import _inline

    html = (report / "report.html").read_text()
    assert "textbooks call front-up and front-down <i>elbow up</i> and <i>elbow down</i>" in html
    assert "*elbow up*" not in html and "<b>front</b> or <b>back</b>" in html
    assert _inline("`M[2,3] = m3*L3*(L2*c3/2)` and m3*L3 and 2 * 3") == \
        "<code>M[2,3] = m3*L3*(L2*c3/2)</code> and m3*L3 and 2 * 3"


def test_markdown_tables_render_as_tables(report):
    from markdown_it import MarkdownIt

    md = (report / "report.md").read_text()
    tables = md.count("\n| ---")
    html = MarkdownIt("commonmark").enable("table").render(md)
    assert tables >= 10 and html.count("<table>") == tables
    assert r"peak $\lvert\tau\rvert$" in html  # the maths stays LaTeX for a viewer that renders it
    import re

    for table in re.findall(r"<table>.*?</table>", html, flags=re.S):
        head = len(re.findall(r"<th[ >]", table.split("</thead>")[0]))
        for row in re.findall(r"<tr>(.*?)</tr>", table.split("<tbody>")[-1], flags=re.S):
            assert len(re.findall(r"<td[ >]", row)) == head


def test_terminated_analyze_leaves_nothing(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    proc = subprocess.Popen([sys.executable, "-m", "kinedyn", "analyze", "-o", str(tmp_path / "r"), "--quiet"],
                            stderr=subprocess.PIPE)
    deadline = time.time() + 180  # generous: a loaded 2-core machine starts Python slowly
    while time.time() < deadline and not any(tmp_path.glob(".r.*")):  # wait until it writes
        time.sleep(0.05)
    assert any(tmp_path.glob(".r.*")), "analyze never started writing"
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=180) == 128 + signal.SIGTERM
    assert list(tmp_path.iterdir()) == []


def test_output_that_is_a_file_is_a_usage_error(capsys, tmp_path):
    (tmp_path / "f").write_text("x")
    code, out, err = run(capsys, "analyze", "-o", str(tmp_path / "f"), "--force")
    assert code == 2 and "is not a folder" in err and (tmp_path / "f").read_text() == "x"


def test_a_section_failing_in_a_worker_is_raised_and_leaves_nothing(tmp_path, monkeypatch):
    from kinedyn.report.build import build_report
    from kinedyn.report.sections import trajectory

    def boom(page):
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(trajectory, "build", boom)
    with pytest.raises(RuntimeError, match="disk on fire"):
        build_report(default_study(), tmp_path / "r", animation=False, parallel=True)
    assert list(tmp_path.iterdir()) == []


def test_a_joint_motion_between_ik_answers_takes_the_short_way():
    """With L2 = 2 the front-down answers are q2 = 3.10 at the start and -2.14 at the end: the motion
    must turn q2 by +1.04 rad (the same end pose, a whole turn on), not -5.24 rad over the arm's head."""
    from kinedyn.io.study import study_from_toml
    from kinedyn.report.compute import compute_study

    text = study_template().replace("a = 3.0                   # L2", "a = 2.0                   # L2", 1)
    assert text != study_template()
    study = study_from_toml(text, "short.toml")
    robot = study.robot
    m = compute_study(study).motions[0]
    q = np.asarray(m.q)
    ends = [kd.ik(robot, p).branch("front-down")[0] for p in ([1.3, 1.3, 1.3], [2.0, 2.5, 2.5])]
    assert ends[0][1] > 3.0 and ends[1][1] < -2.0  # the IK angles are a turn apart, as described
    np.testing.assert_allclose(q[0], ends[0], atol=1e-12)
    np.testing.assert_allclose(q[-1], ends[1] + [0, 2 * np.pi, 0], atol=1e-12)  # a whole turn on
    np.testing.assert_allclose(kd.fk(robot, q[-1])[:3, 3], [2.0, 2.5, 2.5], atol=1e-9)  # same pose
    assert np.max(np.abs(q[-1] - q[0])) < 1.1 and m.peak_qd[1] < 1.6


def test_nearest_turn_respects_limits_and_prismatic_joints():
    robot = kd.Robot([kd.Link(), kd.Link(alpha=np.pi / 2, limits=(-np.pi, np.pi)), kd.Link(joint="prismatic")])
    q = np.array([[3.0, 3.0, 3.0], [-3.0, 0.1, 7.0]])
    ref = np.array([-3.0, -3.0, 0.0])
    out = kd.kinematics.nearest_turn(robot, q, ref)
    np.testing.assert_allclose(out[0], [3.0 - 2 * np.pi, 3.0, 3.0])  # joint 2 would leave its limits
    np.testing.assert_allclose(out[1], [-3.0, 0.1, 7.0])  # already nearest; prismatic untouched
    np.testing.assert_allclose(kd.fk(robot, out), kd.fk(robot, q), atol=1e-12)  # the same poses


def test_a_changed_study_says_what_it_leaves_out_and_describes_its_motions(capsys, tmp_path):
    """Another arm: the IK still shows in the terminal, the errata section is left out, and
    each motion is described by its profile (cubic, spline...), as the study file names it."""
    text = study_template().replace("a = 3.0                   # L2", "a = 2.0                   # L2", 1)
    text += """
[[motion]]
name = "through"
kind = "via"
points_q = [[0.0, -0.5, 1.0], [0.5, -0.8, 1.2], [1.0, -0.5, 0.8]]
durations = [0.5, 0.5]
"""
    path = tmp_path / "s.toml"
    path.write_text(text)
    code, out, err = run(capsys, "analyze", str(path), "-o", str(tmp_path / "out"), "--no-animation")
    assert code == 0, err
    assert "Inverse kinematics of the study's points" in out and "front-down" in out
    md = (tmp_path / "out" / "report.md").read_text()
    assert "## Where the original report differs" not in md and "original report" not in md  # not its study
    assert "cubic in joint space" in md and "C2 cubic spline through 3 points in joint space" in md
    assert "exact, from the polynomial pieces" in md
    code, out, _ = run(capsys, "analyze", str(path), "-o", str(tmp_path / "out"), "--no-animation", "--force", "-q")
    assert code == 0 and out == ""  # -q is --quiet


def test_interactive_views_step_their_slider_in_round_times(report):
    from kinedyn.report.sections._page import slider_frames as _slider_frames

    for T, dt, step in ((1.0, 0.01, 0.05), (4.0, 0.01, 0.1), (2.0, 0.01, 0.05), (3.0, 0.01, 0.1)):
        t = np.linspace(0.0, T, round(T / dt) + 1)
        assert T / (_slider_frames(t) - 1) == pytest.approx(step)
    assert _slider_frames(np.linspace(0, 1, 98)) == 31  # 97 steps: no whole division, as before
    html = (report / "report.html").read_text()
    assert '"label":"0.05"' in html.replace(" ", "") and '"label":"0.03"' not in html.replace(" ", "")


def test_study_motion_ends_are_taken_inside_the_joint_limits():
    from kinedyn.io.study import study_from_toml
    from kinedyn.report.compute import compute_study

    text = study_template().replace("a = 3.0                   # L2", "a = 2.0                   # L2", 1)
    text = text.replace("offset = 1.5707963267948966\n", "offset = 1.5707963267948966\nlimits = [-4.0, 0.5]\n", 1)
    study = study_from_toml(text, "limited.toml")
    assert study.robot.links[1].limits == (-4.0, 0.5)
    q = np.asarray(compute_study(study).motions[0].q)
    np.testing.assert_allclose(q[0, 1], 3.096537734046164 - 2 * np.pi, atol=1e-9)  # moved into the limits
    assert np.all((q[:, 1] >= -4.0) & (q[:, 1] <= 0.5)) and np.max(np.abs(q[-1] - q[0])) < 1.1


def test_a_cartesian_motion_on_a_six_joint_arm_without_its_orientation_is_refused_when_read(capsys, tmp_path):
    (tmp_path / "puma.toml").write_text(kd.io.robot_to_toml(kd.puma560()))
    path = tmp_path / "s.toml"
    path.write_text('robot = "puma.toml"\n[[motion]]\nkind = "line"\nfrom = [0.5, 0.1, 0.4]\nto = [0.3, 0.4, 0.6]\n'
                    'duration = 1.0\n')
    code, out, err = run(capsys, "analyze", str(path), "-o", str(tmp_path / "out"))
    lines = err.splitlines()
    assert code == 2 and out == "" and not (tmp_path / "out").exists()
    assert lines[-1].startswith(f"kinedyn: error: {path}: motion 1: a line on this 6-joint arm holds the tool's "
                                "orientation too: give rpy = [roll, pitch, yaw]")
    # the PUMA file's inertia warnings come first, one line each, in kinedyn's own form
    assert all(line.startswith("kinedyn: warning: ") for line in lines[:-1]) and "UserWarning" not in err


def test_a_line_timed_by_its_hand_speed_in_a_study(capsys, tmp_path):
    from kinedyn.io.study import study_from_toml
    from kinedyn.report.compute import compute_study

    text = ('[[motion]]\nname = "slow line"\nkind = "line"\nfrom = [1.3, 1.3, 1.3]\nto = [2.0, 2.5, 2.5]\n'
            'hand_speed = 0.5\n')
    m = compute_study(study_from_toml(text, "s.toml")).motions[0]
    L = float(np.linalg.norm(np.array([2.0, 2.5, 2.5]) - 1.3))
    assert m.duration == pytest.approx(1.5 * L / 0.5, rel=1e-9)  # cubic: peak speed 1.5 L / T
    assert m.branch == "front-down"  # no branch named: the report's, as `kinedyn traj --line` takes
    hand, t = np.asarray(m.hand), np.asarray(m.t)
    assert np.linalg.norm(np.gradient(hand, t, axis=0), axis=1).max() <= 0.5 * (1 + 1e-5)
    path = tmp_path / "s.toml"
    path.write_text(text + "duration = 2.0\n")
    code, out, err = run(capsys, "analyze", str(path), "-o", str(tmp_path / "out"))
    assert code == 2 and "give duration or hand_speed" in err and "motion 1" in err


@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")  # the ignored exit, on purpose
def test_a_termination_swallowed_by_a_finalizer_still_leaves_nothing(tmp_path, monkeypatch, capsys):
    """Python ignores an exception raised in a __del__: a SIGTERM landing in one while the report is built
    must still end the run with 143 and no report."""
    import gc
    import signal

    from kinedyn.report import build

    real = build.write_files

    class Finalized:
        def __del__(self):  # as if the signal arrived here; Python prints and ignores the exit
            signal.getsignal(signal.SIGTERM)(signal.SIGTERM, None)

    def write_then_swallow(*args):
        real(*args)
        Finalized()
        gc.collect()

    monkeypatch.setattr(build, "write_files", write_then_swallow)
    with pytest.raises(SystemExit) as stop:
        main(["analyze", "--no-animation", "-o", str(tmp_path / "r"), "--quiet"])
    assert stop.value.code == 143 and list(tmp_path.iterdir()) == []
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL  # and the next run is not taken for terminated
    monkeypatch.setattr(build, "write_files", real)
    assert main(["analyze", "--no-animation", "-o", str(tmp_path / "r2"), "--quiet"]) == 0


def test_the_original_report_is_named_first_and_the_methods_have_references(report):
    from kinedyn.report.sections.references import ORIGINAL_REPORT

    md = (report / "report.md").read_text()
    title = "Forward and Inverse kinematics, Dynamics, Trajectory Analysis for an RRR 3 DOF Manipulator"
    assert title in ORIGINAL_REPORT and "course project report" in ORIGINAL_REPORT
    first = md.index("original report")
    assert md.index(title) - first < 40  # named where it is first mentioned, in the header
    refs = md[md.index("## References"):]
    for ref in ("[1] " + ORIGINAL_REPORT, "J. J. Craig, Introduction to Robotics", "Featherstone, Rigid Body "
                "Dynamics Algorithms", "Siciliano", "Modified (Craig) DH", "cubic", "recursive Newton-Euler"):
        assert ref in refs, ref
    body = md[:md.index("## References")]
    assert len(cited_references(md)) == 5  # exactly the works cited, in the order of first citation
    assert "Lagrangian route (Siciliano et al. [4], chapter 7)" in body
    html = (report / "report.html").read_text()
    assert '<section id="references">' in html and "RRR arm of the report (waist, shoulder, elbow)" in html


def test_html_report_fits_narrow_windows_and_prints_without_nav(report, tmp_path):
    """At 800 px and 390 px the page does not scroll sideways (the nav wraps, wide tables and equations
    scroll in their own box, figures scale); print media hides the nav and the sliders."""
    from playwright.sync_api import sync_playwright

    url = (report / "report.html").resolve().as_uri()
    with sync_playwright() as p:
        browser = _chromium(p)
        try:
            for width in (800, 390):
                page, errors = _open(browser, url, width)
                assert errors == []
                assert page.evaluate("document.documentElement.scrollWidth") <= width
                if width == 800:  # the maths is laid out as maths: a fraction's numerator above its denominator
                    assert page.evaluate("[...document.querySelectorAll('math')].every(e => e instanceof "
                                         "MathMLElement)")
                    frac = page.evaluate("""(() => { const f = document.querySelector('section#trajectory mfrac');
                        f.scrollIntoView(); const [n, d] = [...f.children].map(c => c.getBoundingClientRect());
                        return [n.bottom, d.top, n.height, f.getBoundingClientRect().height]; })()""")
                    assert frac[0] <= frac[1] + 1 and frac[3] > 1.8 * frac[2] > 0, frac
                nav = page.locator("nav").bounding_box()
                assert nav["width"] <= width and nav["height"] > 40  # wrapped onto several lines
                plot = page.locator(".js-plotly-plot").first.bounding_box()
                assert 0 < plot["width"] <= width
                assert page.evaluate("getComputedStyle(document.querySelector('nav')).display") != "none"
                page.emulate_media(media="print")
                assert page.evaluate("getComputedStyle(document.querySelector('nav')).display") == "none"
                assert page.evaluate("[...document.querySelectorAll('.slider-container')].every("
                                     "e => getComputedStyle(e).display == 'none')")
                assert page.evaluate("getComputedStyle(document.querySelector('figure')).breakInside") == "avoid"
                page.close()
        finally:
            browser.close()


def _md_tables(md):
    """Every Markdown table of ``md`` as (header cells, rows of cells)."""
    import re

    tables, lines = [], md.splitlines()
    for i, line in enumerate(lines):
        if line.startswith("| ") and i + 1 < len(lines) and re.match(r"^\| -", lines[i + 1]):
            cells = lambda s: [c.strip() for c in re.split(r"(?<!\\)\|", s)[1:-1]]  # noqa: E731
            rows = []
            for row in lines[i + 2:]:
                if not row.startswith("| "):
                    break
                rows.append(cells(row))
            tables.append((cells(line), rows))
    return tables


def test_errata_columns_hold_the_original_reports_numbers_and_the_what_if_its_own_table(report):
    """The errata table's "original report" column holds only what the report printed or its code gives;
    the what-if (kinedyn's dynamics with the report's wrong lengths) is its own table, each number under
    the lengths it was computed with."""
    md = (report / "report.md").read_text()
    tables = _md_tables(md)
    errata = next(rows for head, rows in tables if head == ["what", "original report", "kinedyn"])
    assert errata and not any("what-if" in r[0].lower() or "kinedyn" in r[1] for r in errata)
    # the solution count row says what is counted on each side: the closed form's valid solutions here
    count = next(r for r in errata if r[0].startswith("IK solutions for each of the"))
    points = json.loads((report / "data" / "results.json").read_text())["ik"]
    n_valid = {sum(s["valid"] for s in t["solutions"]) for t in points}
    assert count[0] == f"IK solutions for each of the {len(points)} points" and n_valid == {4}
    assert count[1] == "2 (one waist angle, elbow up and down)"
    assert count[2] == "4 at each (waist front and back, each with the elbow up and down)"
    head, rows = next((h, r) for h, r in tables if h[0] == "what-if (kinedyn's dynamics)")
    assert head[1].startswith("L = (1, 1, 1)") and head[2].startswith("L = (1, 3, 3)") and len(rows) == 1
    # the numbers, recomputed here: RNEA along the report's corrected motion with each set of lengths
    mot = json.loads((report / "data" / "results.json").read_text())["motions"][0]
    q, qd, qdd = (np.array(mot[k]) for k in ("q", "qd", "qdd"))
    for col, lengths in ((1, (1.0, 1.0, 1.0)), (2, (1.0, 3.0, 3.0))):
        peak = np.abs(rnea(kd.rrr(*lengths), q, qd, qdd)).max(axis=0)
        shown = np.array([float(x) for x in rows[0][col].removesuffix(" N m").strip("()").split(",")])
        np.testing.assert_allclose(shown, peak, atol=5e-4)
    assert not np.allclose(np.abs(rnea(kd.rrr(1.0, 1.0, 1.0), q, qd, qdd)).max(axis=0),
                           np.abs(rnea(kd.rrr(), q, qd, qdd)).max(axis=0), rtol=0.1)


#: The default report's size limits: report.html (plotly.js inlined once, gzip-compressed, about 2.3 MB,
#: and every image) and the whole folder (the HTML, figures as PNG, SVG and GIF, the data).
HTML_LIMIT, FOLDER_LIMIT = 4_000_000, 8_000_000


def test_the_default_report_stays_small(report):
    html = (report / "report.html").read_text()
    folder = sum(p.stat().st_size for p in report.rglob("*") if p.is_file())
    assert (report / "report.html").stat().st_size < HTML_LIMIT and folder < FOLDER_LIMIT
    assert html.count("DecompressionStream") == 1  # the library once, offline (gzip in base64: unpacked there)
    assert "<script src" not in html and '<img src="http' not in html
    from PIL import Image

    # the figures are palette PNGs; the animations store only what changes from frame to frame
    for png in (report / "figures").glob("*.png"):
        with Image.open(png) as im:
            assert im.mode == "P", png.name
    with Image.open(report / "figures" / "ik_circle.gif") as im:  # every frame of 0.05 s, in 0.6 MB (was 2.6)
        assert im.n_frames == 81 and (report / "figures" / "ik_circle.gif").stat().st_size < 600_000
    # no image inlined twice; the views that play in the page are not also inlined as GIFs
    import base64

    inlined = [p.name for p in sorted((report / "figures").iterdir())
               if html.count(base64.b64encode(p.read_bytes()).decode()) > 0]
    assert all(html.count(base64.b64encode((report / "figures" / n).read_bytes()).decode()) == 1 for n in inlined)
    assert "ik_point1.png" in inlined and not [n for n in inlined if n.endswith(".gif")]


def test_captions_say_what_the_html_shows(report):
    """A still of several instants is described as such in Markdown; the HTML page shows a plotly view with
    a slider in its place, and its caption says so."""
    md = (report / "report.md").read_text()
    html = (report / "report.html").read_text()
    import re

    figures = re.findall(r"<figure>(.*?)</figure>", html, re.S)
    for body in figures:
        cap = re.search(r"<figcaption>(.*?)</figcaption>", body, re.S).group(1)
        live = "js-plotly-plot" in body or "Plotly.newPlot" in body
        assert ("slider" in cap) == live, cap
        assert "instants" not in cap or not live, cap
    assert sum("Plotly.newPlot" in b for b in figures) == 3  # the sweep, the circle, the motion
    assert "six instants of the motion" in md and "side by side" in md


def test_branch_labels_are_defined_where_they_first_appear(report):
    from kinedyn.kinematics.inverse_analytic import BRANCHES, canonical_branch
    from kinedyn.report.sections.ik import textbook_name

    md = (report / "report.md").read_text()
    first = min(md.index(label) for label in BRANCHES)
    assert md.index("Branch labels:") < first < md.index("figures/ik_branches.png") < md.index("| front-up |")
    # the figure names each shape by its labels and the textbook's name, which is an alias of the label
    assert "front-up = back-up (elbow up); front-down = back-down (elbow down)" in md
    for label in BRANCHES:
        name = textbook_name(label)
        alias = ("" if label.startswith("front") else "back-") + "elbow-" + label.split("-")[1]
        assert canonical_branch(alias) == label and name.startswith("elbow " + label.split("-")[1])
    assert textbook_name("back-down") == "elbow down, shoulder back"


# --- maths: typeset in both documents, and the equations' numbers are the computed ones ---------------

RAW_MATHS = ("_{", "^2", "''", "pi/", "|tau|", "alpha", "theta_", "q'")


def _visible_words(html_text: str) -> str:
    """The page's text as a reader sees it, without scripts, styles and the typeset maths."""
    import re

    body = html_text[html_text.index("<body"):]
    body = re.sub(r"<(script|style|math)\b.*?</\1>", " ", body, flags=re.S)
    return __import__("html").unescape(re.sub(r"<[^>]+>", " ", body))


def test_html_has_no_raw_ascii_maths_and_typesets_it(report):
    import re

    page = (report / "report.html").read_text()
    assert page.count("<math") > 100
    words = _visible_words(page)
    for pattern in RAW_MATHS:
        hits = [words[max(0, m.start() - 60):m.end() + 20] for m in re.finditer(re.escape(pattern), words)]
        assert not hits, (pattern, hits[:3])
    # the DH table's header and the offset of joint 2, typeset
    assert "<math><msub><mi>α</mi><mrow><mi>i</mi><mo>−</mo><mn>1</mn></mrow></msub></math>" in page
    assert ('<math><mrow><msub><mi>q</mi><mn>2</mn></msub><mo>+</mo><mi>π</mi><mo lspace="0" rspace="0">/</mo>'
            "<mn>2</mn></mrow></math>") in page
    assert len(re.findall(r'<th class="r">peak <math><mrow><mo', page)) > 8  # peak |tau|, |q'| ... in headers


def test_markdown_keeps_the_maths_as_latex(report):
    import re

    md = (report / "report.md").read_text()
    for latex in (r"| $i$ | $\alpha_{i-1}$ | $a_{i-1}$ | $d_i$ | $\theta_i$ |", r"| $q_{2} + \pi/2$ |",
                  r"peak $\lvert\tau\rvert$", r"peak $\lvert\dot{q}\rvert$", r"$\mathrm{rad/s^2}$",
                  "$$\n\\tau = M(q)\\,\\ddot{q} + C(q, \\dot{q})\\,\\dot{q} + g(q)\n$$",
                  "$$\nc_3 = \\frac{x^2 + y^2 + (z - L_1)^2 - L_2^2 - L_3^2}{2 L_2 L_3},"):
        assert latex in md, latex
    # outside the $...$ maths and code, no ASCII maths in tables and headings
    prose = re.sub(r"\$\$.*?\$\$|\$[^$\n]+\$|```.*?```|`[^`]*`", " ", md, flags=re.S)
    lines = [line for line in prose.splitlines() if line.startswith(("|", "#", "*", "**"))]
    for pattern in RAW_MATHS:
        assert not [line for line in lines if pattern in line], pattern


def _md_polynomials(md: str) -> dict:
    """{joint: {power: coefficient}} of the trajectory section's per-joint polynomials, as printed."""
    import re

    polys = {}
    for j, body in re.findall(r"\$q_\{(\d+)\}\(t\) = ([^$]+)\$", md):
        coef = {}
        for term in body.replace(" - ", " + -").split(" + "):
            c, has_t, power = re.fullmatch(r"(-?[0-9.]+)( t(?:\^\{(\d+)\})?)?", term).groups()
            coef[int(power or 1) if has_t else 0] = float(c)
        polys.setdefault(int(j), coef)
    return polys


def _poly_values(coef: dict, t):
    return sum(c * t**k for k, c in coef.items())


def test_the_trajectory_polynomials_give_the_sampled_motion(report):
    import re

    md = (report / "report.md").read_text()
    traj = md[md.index("## Trajectory"):md.index("## Dynamics")]
    assert "rest-to-rest cubic" in traj and r"a_{i2} = \frac{3(q_{i,f} - q_{i,0})}{t_f^2}" in traj
    data = json.loads((report / "data" / "results.json").read_text())["motions"][0]
    t, q = np.array(data["t"]), np.array(data["q"])
    q0, qf, T = np.array(data["q0"]), np.array(data["qf"]), data["duration"]
    # the coefficients are the formula's: a0 = q0, a1 = 0, a2 = 3 (qf - q0) / tf^2, a3 = -2 (qf - q0) / tf^3
    np.testing.assert_allclose(data["coefficients"], np.stack([q0, 0 * q0, 3 * (qf - q0) / T**2,
                                                               -2 * (qf - q0) / T**3], axis=1), atol=1e-12)
    polys = _md_polynomials(traj)
    assert sorted(polys) == [1, 2, 3]
    for j, coef in polys.items():  # printed to 4 decimals: each term is off by at most 5e-5 t^k
        bound = 5e-5 * sum(t**k for k in range(4)) + 1e-12
        assert np.all(np.abs(_poly_values(coef, t) - q[:, j - 1]) <= bound), j
    assert re.search(r"\$q_\{2\}\(t\) = -2\.6642 \+ 1\.7726 t\^\{2\} - 1\.1817 t\^\{3\}\$", traj)


def test_the_closed_form_ik_equations_give_the_table(report):
    from kinedyn.report.sections.ik import rrr_closed_form, rrr_lengths

    robot = kd.rrr()
    assert rrr_lengths(robot) == pytest.approx((1.0, 3.0, 3.0))
    assert rrr_lengths(kd.rrr(1.0, 2.0, 1.5, inertia="rod")) == pytest.approx((1.0, 2.0, 1.5))
    assert rrr_lengths(kd.puma560()) is None and rrr_lengths(kd.planar_2r()) is None
    data = json.loads((report / "data" / "results.json").read_text())
    md = (report / "report.md").read_text()
    for table in data["ik"]:
        target = np.array(table["target"])
        cf = rrr_closed_form(target, (1.0, 3.0, 3.0))
        sols = list(cf["solutions"].values())
        assert len(sols) == 4
        # every formula answer reaches the target (FK), and is one of the IK table's rows, and back
        np.testing.assert_allclose(kd.fk(robot, np.array(sols))[:, :3, 3], np.tile(target, (4, 1)), atol=1e-12)
        rows = [np.array(r["q"]) for r in table["solutions"] if r["valid"]]
        for q in rows:
            assert min(np.max(np.abs(np.angle(np.exp(1j * (q - s))))) for s in sols) < 1e-9
        assert abs(abs(rows[0][2]) - cf["q3"]) < 1e-12
        shown = (f"$r = \\sqrt{{x^2 + y^2}} = {cf['r']:.4f}$ m, $c_3 = {cf['c3']:.4f}$, so $q_3 = \\pm "
                 f"{cf['q3']:.4f}$ rad; $q_1 = {cf['q1_front']:.4f}$ rad (front) or ${cf['q1_back']:.4f}$ rad (back)")
        assert shown in md, shown


def test_the_dynamics_table_shows_the_parts_of_the_equation(report):
    """Each joint's torque at its peak and its parts there, which add up to it; the report's arm has no
    friction or rotors, so the table and the equation have no such parts."""
    md = (report / "report.md").read_text()
    dyn = md[md.index("## Dynamics"):md.index("## Equations of motion")]
    m = json.loads((report / "data" / "results.json").read_text())["motions"][0]
    tau = {k: np.array(v) for k, v in m["torque"].items()}
    np.testing.assert_allclose(tau["inertial"] + tau["coriolis"] + tau["gravity"] + tau["friction"] + tau["rotor"],
                               tau["total"], atol=1e-12)
    assert not np.any(tau["friction"]) and not np.any(tau["rotor"])
    assert "dashed $M(q)\\,\\ddot{q}$, dotted $C(q, \\dot{q})\\,\\dot{q}$, grey $g(q)$;" in dyn
    assert "$$\n\\tau = M(q)\\,\\ddot{q} + C(q, \\dot{q})\\,\\dot{q} + g(q)\n$$" in dyn
    header = ("| joint | at $t$ (s) | $M\\ddot{q}$ | $C\\dot{q}$ | $g$ | $= \\tau$ | RMS $\\tau$ | peak "
              "$\\lvert\\tau\\dot{q}\\rvert$ (W) | unit |")
    assert header in dyn
    t = np.array(m["t"])
    for i in range(3):
        k = int(np.argmax(np.abs(tau["total"][:, i])))
        cells = [f"{tau[p][k, i]:.4f}" if abs(tau[p][k, i]) >= 1e-12 else "0"
                 for p in ("inertial", "coriolis", "gravity", "total")]
        row = f"| {i + 1} | {t[k]:.2f} | " + " | ".join(cells) + " | "
        assert row in dyn, row
    peaks = dyn[dyn.index("*The peak magnitude of each part"):]
    for i in range(3):
        cells = [f"{np.max(np.abs(tau[p][:, i])):.4f}".replace("0.0000", "0")
                 for p in ("inertial", "coriolis", "gravity")]
        assert f"| {i + 1} | " + " | ".join(cells) + " | N m |" in peaks


def test_another_arm_and_a_quintic_say_which_equations_they_use(capsys, tmp_path):
    """A family arm not laid out as the report's (a shoulder offset) and a quintic: the report names
    the family's closed form instead of the report's equations, and writes the quintic's formula and
    polynomials, which give the sampled motion."""
    from kinedyn import Link, Robot

    arm = Robot([Link(d=0.5), Link(alpha=math.pi / 2, d=0.2, offset=math.pi / 2), Link(a=1.0)],
                tool=kd.Frame.from_dh(0.0, 0.8, 0.0, 0.0), name="offset arm")
    (tmp_path / "arm.toml").write_text(kd.io.robot_to_toml(arm))
    (tmp_path / "s.toml").write_text('''
title = "offset arm"
robot = "arm.toml"
dt = 0.05
[ik]
points = [[0.6, 0.7, 1.2]]
[[motion]]
name = "swing"
from_q = [0.0, -0.5, 1.0]
to_q = [0.8, -0.2, 0.6]
profile = "quintic"
duration = 2.0
[sections]
include = ["arm", "ik", "trajectory"]
[output]
formats = ["md", "json", "csv"]
''')
    out = tmp_path / "out"
    code, _, err = run(capsys, "analyze", str(tmp_path / "s.toml"), "-o", str(out), "--no-animation")
    assert code == 0, err
    md = (out / "report.md").read_text()
    assert "closed form is the family's general one" in md and "q_1 = \\operatorname{atan2}(y, x)" not in md
    assert "solved in closed form" in md and "report's arm" not in md
    assert "rest-to-rest quintic" in md and r"a_{i5} = \frac{6(q_{i,f} - q_{i,0})}{t_f^5}" in md
    data = json.loads((out / "data" / "results.json").read_text())["motions"][0]
    t, q = np.array(data["t"]), np.array(data["q"])
    q0, qf, T = np.array(data["q0"]), np.array(data["qf"]), 2.0
    d = qf - q0
    np.testing.assert_allclose(data["coefficients"], np.stack([q0, 0 * d, 0 * d, 10 * d / T**3, -15 * d / T**4,
                                                               6 * d / T**5], axis=1), atol=1e-12)
    polys = _md_polynomials(md)
    assert sorted(polys) == [1, 2, 3]
    for j, coef in polys.items():
        bound = 5e-5 * sum(t**k for k in range(6)) + 1e-12
        assert np.all(np.abs(_poly_values(coef, t) - q[:, j - 1]) <= bound), j
