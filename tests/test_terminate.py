"""``kinedyn analyze`` stopped by SIGTERM or Ctrl-C (SIGINT) at any moment exits promptly, with its exit
code, and leaves the output folder as it was: no temporary folder, no half report, a report that was
there before (replaced with --force) untouched, no worker process left.

The suite runs a few stops at spread delays; run this file as a script for many random ones:

    PYTHONPATH=src python tests/test_terminate.py --runs 30
"""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

SRC = Path(__file__).parents[1] / "src"
PROMPT = 30.0  # seconds from the signal to the exit: a loaded 2-core machine is slow, a hang is forever
EXIT = {signal.SIGTERM: 128 + signal.SIGTERM, signal.SIGINT: 130}


def _tree(folder: Path) -> dict:
    """Every path under ``folder`` with a digest of each file."""
    return {p.relative_to(folder).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest() if p.is_file() else "dir"
            for p in sorted(folder.rglob("*"))}


def _running_in(folder: Path) -> list[int]:
    """The live processes whose working folder is ``folder``."""
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                here = os.readlink(entry / "cwd")
                state = (entry / "stat").read_text().rsplit(")", 1)[1].split()[0]
            except OSError:
                continue
            if here == os.fspath(folder) and state != "Z":
                found.append(int(entry.name))
    return found


def _running(out: Path) -> list[int]:
    """The live processes whose command line names ``out``: the run and its forked workers (from /proc)."""
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                argv = (entry / "cmdline").read_bytes().split(b"\0")
                state = (entry / "stat").read_text().rsplit(")", 1)[1].split()[0]
            except OSError:
                continue
            if os.fsencode(out) in argv and state != "Z":
                found.append(int(entry.name))
    return found


def _reap(running) -> list[int]:
    """The processes ``running()`` still finds 10 s on (killed, so that none outlives the test)."""
    deadline = time.monotonic() + 10
    while running() and time.monotonic() < deadline:
        time.sleep(0.05)
    left = running()
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    return left


def stop_analyze(folder: Path, signum: int, delay: float, *, group: bool = False, prior: dict | None = None,
                 animation: bool = False, src: Path = SRC) -> tuple[str, float]:
    """Run ``kinedyn analyze -o folder/r``, send ``signum`` ``delay`` seconds after its temporary folder
    appears, to the process or (``group``) to its whole process group as a terminal's Ctrl-C does, and
    check what it left. ``prior``: the tree of a report already at ``folder/r`` (the run replaces it
    with --force). Returns what happened ("stopped", or "finished" before the signal) and the seconds
    from the signal to the exit."""
    out = folder / "r"
    argv = [sys.executable, "-m", "kinedyn", "analyze", "-o", str(out), "--quiet"]
    argv += ["--force"] if prior is not None else []
    argv += [] if animation else ["--no-animation"]
    env = dict(os.environ, PYTHONPATH=str(src))
    with tempfile.TemporaryFile("w+") as stderr:  # a file, not a pipe: a worker left behind cannot block reading it
        proc = subprocess.Popen(argv, env=env, stderr=stderr, text=True, cwd=folder, start_new_session=True)
        code, took = _stop(proc, folder, out, signum, delay, group)
        stderr.seek(0)
        err = stderr.read()
    return _check_left(folder, out, signum, code, err, prior), took


def _stop(proc, folder, out, signum, delay, group):
    """Signal ``proc`` once it writes; its exit code and the seconds it took to exit. No process of
    the run is left (a failed check if one was)."""
    start = time.monotonic()
    while proc.poll() is None and not any(folder.glob(".r.*")):
        assert time.monotonic() - start < 180, "analyze never started writing"
        time.sleep(0.002)
    time.sleep(delay)
    if group:
        os.killpg(proc.pid, signum)
    else:
        proc.send_signal(signum)
    sent = time.monotonic()
    try:
        code = proc.wait(timeout=PROMPT)
    except subprocess.TimeoutExpired:
        for pid in _running(out):
            os.kill(pid, signal.SIGKILL)
        proc.wait()
        pytest.fail(f"analyze still running {PROMPT:g} s after signal {signum} at {delay:.3f} s")
    took = time.monotonic() - sent
    assert not _reap(lambda: _running(out)), f"a worker outlived analyze (signal {signum} at {delay:.3f} s)"
    return code, took


def _check_left(folder, out, signum, code, err, prior) -> str:
    """What a stopped run left: "finished" (a whole report) or "stopped" (as it was before)."""
    left = sorted(p.name for p in folder.iterdir())
    if code == 0:  # it had finished (or published) before the signal came: a whole report
        assert err == "" and left == ["r"] and (out / "report.html").exists(), (err, left)
        return "finished"
    # stopped: by its handler (143 or 130, one line for Ctrl-C), or before the handler was installed
    # (killed by the signal: nothing had been written yet)
    assert code in (EXIT[signum], -signum), (code, err)
    assert "Traceback" not in err, err
    if signum == signal.SIGINT and code == 130:
        assert err == "kinedyn: interrupted\n", err
    if prior is None:
        assert left in ([], ["r"]), left
        if left == ["r"]:  # published before the signal was handled: the whole report
            assert (out / "report.html").exists() and (out / ".kinedyn-report").exists()
    else:
        assert left == ["r"], left
        now = _tree(out)
        if now != prior:  # the new report was published before the signal: whole, not a mix
            assert (out / ".kinedyn-report").exists() and (out / "report.html").exists()
            listed = set((out / ".kinedyn-report").read_text().splitlines()[1:])
            assert listed == {k for k, v in now.items() if v != "dir" and k != ".kinedyn-report"}
    return "stopped"


def a_prior_report(out: Path) -> dict:
    """A small report folder kinedyn may replace (its marker lists its files); returns its tree."""
    from kinedyn.report.writer import MARKER, MARKER_HEADER

    (out / "figures").mkdir(parents=True)
    (out / "report.html").write_text("<p>the old report</p>\n")
    (out / "figures" / "fk_sweep.png").write_bytes(b"old png")
    (out / MARKER).write_text(f"{MARKER_HEADER}\nfigures/fk_sweep.png\nreport.html\n")
    return _tree(out)


# spread over the run: the temporary folder just made (the workers starting), the sections being built;
# SIGTERM to the process (`kill`), SIGINT to the process group (Ctrl-C at a terminal) or the process;
# some over a report already there
STOPS = [(signal.SIGTERM, 0.0, False, False), (signal.SIGTERM, 0.03, False, True),
         (signal.SIGINT, 0.1, True, False), (signal.SIGTERM, 0.5, False, True), (signal.SIGINT, 0.9, True, True)]


@pytest.mark.parametrize("signum, delay, group, over", STOPS,
                         ids=[f"{s.name}-{d}s-{'group' if g else 'pid'}-{'over' if o else 'new'}"
                              for s, d, g, o in STOPS])
def test_a_stopped_analyze_exits_promptly_and_leaves_the_folder_as_it_was(tmp_path, signum, delay, group, over):
    prior = a_prior_report(tmp_path / "r") if over else None
    what, _ = stop_analyze(tmp_path, signum, delay, group=group, prior=prior)
    assert what == "stopped"  # the sections take longer than the delay: the signal came while it wrote


_AT_THE_FORK = {  # the signal sent by the process to itself exactly where the pool forks a worker
    "after-fork": ("import os, signal\n"
                   "real = os.fork\n"
                   "def fork():\n"
                   "    pid = real()\n"
                   "    if pid:\n"
                   "        os.fork = real\n"
                   "        SEND\n"
                   "    return pid\n"
                   "os.fork = fork\n"),
    "after-start": ("import os, signal\n"
                    "import multiprocessing.process as mpp\n"
                    "real = mpp.BaseProcess.start\n"
                    "def start(self):\n"
                    "    real(self)\n"
                    "    mpp.BaseProcess.start = real\n"
                    "    SEND\n"
                    "mpp.BaseProcess.start = start\n"),
}
_SEND = {"kill": "os.kill(os.getpid(), SIGNUM)",
         # the Python handler run right there, as when another thread (numpy's BLAS thread) took the signal
         "handler": "signal.getsignal(SIGNUM)(SIGNUM, None)"}


@pytest.mark.parametrize("where", sorted(_AT_THE_FORK))
@pytest.mark.parametrize("how", sorted(_SEND))
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT], ids=lambda s: s.name)
def test_a_signal_while_the_workers_start_stops_the_run(tmp_path, where, how, signum):
    """The signal comes while the pool forks its first worker (in the parent, just after the fork, or
    after the worker process has started): the run stops at once with its exit code, leaving no file
    and no process. (It used to hang in the exit, waiting for a worker never told to stop, or to leave
    a worker running forever, or to lose the Ctrl-C in an after-fork hook and finish the report.)"""
    code = (_AT_THE_FORK[where].replace("SEND", _SEND[how]).replace("SIGNUM", str(int(signum)))
            + "import sys\nfrom kinedyn.cli import main\n"
            + "sys.exit(main(['analyze', '-o', 'r', '--quiet', '--no-animation']))\n")
    env = dict(os.environ, PYTHONPATH=str(SRC))
    proc = subprocess.Popen([sys.executable, "-c", code], cwd=tmp_path, env=env, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    try:
        rc = proc.wait(timeout=120)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        pytest.fail(f"still running 120 s after {signum.name} {where}")
    err = proc.stderr.read()
    proc.stderr.close()
    assert rc == EXIT[signum], (rc, err)
    assert err == ("kinedyn: interrupted\n" if signum == signal.SIGINT else ""), err
    assert list(tmp_path.iterdir()) == []
    assert not _reap(lambda: _running_in(tmp_path)), "a worker outlived the run"


def main(argv=None) -> int:
    """The stress run: many stops at random delays, SIGTERM and SIGINT, new folder or over a report."""
    import argparse
    import random
    import shutil

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=30)
    ap.add_argument("--max-delay", type=float, default=3.0, help="longest delay after the temporary folder appears")
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("--animation", action="store_true", help="with the animations (a longer run)")
    ap.add_argument("--src", type=Path, default=SRC, help="the kinedyn source tree to run (default this one's)")
    args = ap.parse_args(argv)
    rnd = random.Random(args.seed)
    base = Path(tempfile.mkdtemp(prefix="kinedyn-stop-"))
    counts, failed, slowest = {}, 0, 0.0
    for i in range(args.runs):
        signum = rnd.choice([signal.SIGTERM, signal.SIGINT])
        delay = rnd.choice([0.0, rnd.uniform(0, 0.2), rnd.uniform(0, args.max_delay)])
        over = rnd.random() < 0.5
        group = rnd.random() < (0.7 if signum == signal.SIGINT else 0.3)
        folder = base / f"run{i}"
        folder.mkdir()
        prior = a_prior_report(folder / "r") if over else None
        how = f"{signal.Signals(signum).name} to the {'group' if group else 'process'} at {delay:.3f} s, over={over}"
        try:
            what, took = stop_analyze(folder, signum, delay, group=group, prior=prior, animation=args.animation,
                                      src=args.src)
            slowest = max(slowest, took)
        except (AssertionError, pytest.fail.Exception) as exc:
            failed += 1
            what = "FAILED"
            print(f"run {i}: {how}: {exc}", flush=True)
        counts[what] = counts.get(what, 0) + 1
        print(f"run {i}: {how}: {what}", flush=True)
        if what != "FAILED":
            shutil.rmtree(folder)
    print(f"{args.runs} runs: {counts}; the slowest exit {slowest:.2f} s after its signal")
    if not failed:
        shutil.rmtree(base)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
