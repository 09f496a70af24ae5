"""Long but allowed work shows a progress line on stderr, only on a terminal and only once it takes a
while, never on stdout; the JSON and CSV writers behind it write what they wrote before, faster."""

from __future__ import annotations

import io
import json
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinedyn.cli import _progress, main
from kinedyn.cli._common import csv_text, dumps, to_jsonable
from kinedyn.cli._progress import Progress, in_blocks


class Clock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def test_the_line_waits_for_the_delay_is_throttled_and_ends_with_a_newline():
    out, clock = io.StringIO(), Clock()
    show = Progress("writing t.csv", enabled=True, stream=out, delay=2.0, clock=clock)
    show(1, 10)
    clock.now = 1.9
    show(2, 10)
    assert out.getvalue() == ""  # quick work: nothing at all
    clock.now = 2.0
    show(3, 10, "(t = 3 of 10 s)")
    clock.now = 2.2
    show(4, 10)  # within EVERY of the last update: skipped
    clock.now = 2.2 + _progress.EVERY
    show(5, 10)
    show(10, 10)  # the last one is always shown
    show.close()
    first = "writing t.csv:  30% (t = 3 of 10 s)"
    assert out.getvalue() == ("\r" + first + "\r" + "writing t.csv:  50%".ljust(len(first))
                              + "\rwriting t.csv: 100%\n")  # spaces over the longer line before
    show.close()  # once
    assert out.getvalue().count("\n") == 1


def test_nothing_when_disabled_or_not_a_terminal():
    out, clock = io.StringIO(), Clock()
    for show in (Progress("x", enabled=False, stream=out, clock=clock), Progress("x", stream=out, clock=clock)):
        clock.now = 100.0
        show(1, 2)
        show.close()
    assert out.getvalue() == ""


def test_blocks_cover_the_range():
    assert in_blocks(5, 2) == [(0, 2), (2, 4), (4, 5)] and in_blocks(0) == [(0, 0)] and in_blocks(4, 4) == [(0, 4)]


@pytest.fixture
def terminal(monkeypatch):
    """stderr counted as a terminal and no delay: every progress line shows."""
    monkeypatch.setattr(_progress, "_is_terminal", lambda stream: True)
    monkeypatch.setattr(_progress, "DELAY", 0.0)
    monkeypatch.setattr(_progress, "EVERY", 0.0)


@pytest.mark.parametrize("argv, lines", [
    (["traj", "--duration", "3", "--csv", "{tmp}/t.csv", "--json", "{tmp}/t.json"],
     ["writing {tmp}/t.csv: 100%", "writing {tmp}/t.json: 100%"]),
    (["torques", "--duration", "3", "--csv", "{tmp}/t.csv"],
     ["computing the torques: 100%", "writing {tmp}/t.csv: 100%"]),
    (["simulate", "--q0", "0", "0", "0", "--duration", "0.2", "--csv", "{tmp}/s.csv"],
     ["simulating: 100% (t = 0.2 of 0.2 s)", "writing {tmp}/s.csv: 100%"]),
])
def test_long_commands_show_progress_on_stderr_only(capsys, tmp_path, terminal, argv, lines):
    assert main([a.format(tmp=tmp_path) for a in argv]) == 0
    out, err = capsys.readouterr()
    shown = [part.split("\r")[-1].rstrip() for part in err.split("\n") if part]
    assert shown == [w.format(tmp=tmp_path) for w in lines], err
    assert err.endswith("\n") and "\r" not in out


def test_json_on_stdout_stays_clean_while_progress_shows(capsys, terminal):
    assert main(["traj", "--duration", "2", "--json"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)["duration"] == 2.0 and "writing -: 100%" in err


def test_quiet_simulation_shows_nothing(capsys, terminal):
    assert main(["simulate", "--q0", "0", "0", "0", "--duration", "0.1", "--quiet"]) == 0
    assert capsys.readouterr().err == ""


# ------------------------------------------------------------------------------ the writers
_leaves = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6), st.text(max_size=5),
                    st.floats(allow_nan=False, allow_infinity=False))
_arrays = st.one_of(
    st.lists(st.floats(-1e300, 1e300), max_size=4).map(np.array),
    st.integers(0, 3).flatmap(lambda n: st.lists(st.lists(st.floats(-1e9, 1e9), min_size=n, max_size=n), max_size=4)
                              ).map(lambda x: np.array(x, dtype=float)),
    st.lists(st.integers(-5, 5), max_size=4).map(lambda x: np.array(x, dtype=int)),
    st.lists(st.booleans(), max_size=3).map(lambda x: np.array(x, dtype=bool)))
_objects = st.recursive(st.one_of(_leaves, _arrays), lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=4), inner, max_size=4)), max_leaves=12)


@settings(max_examples=150, deadline=None)
@given(_objects)
def test_dumps_is_json_of_the_same_values(obj):
    text = dumps({"x": obj})
    assert json.loads(text) == {"x": to_jsonable(obj)}
    assert not re.search(r"-0\.0(?![0-9e])", text)  # no negative zero


def test_dumps_layout_and_refusals():
    a = np.array([[1.0, -0.0], [2.5, 3e-7]])
    assert dumps({"q": a, "n": [1, 2, True, None], "s": ["a", "b"], "e": {}, "l": []}) == (
        '{\n  "q": [\n    [1.0, 0.0],\n    [2.5, 3e-07]\n  ],\n  "n": [1, 2, true, null],\n'
        '  "s": [\n    "a",\n    "b"\n  ],\n  "e": {},\n  "l": []\n}')
    for bad in (np.array([1.0, np.nan]), float("inf"), [np.float64("-inf")]):
        with pytest.raises(ValueError, match="Out of range float values are not JSON compliant"):
            dumps({"x": bad})
    calls = []
    dumps({"t": np.zeros((45_000, 2)), "u": np.zeros((5_000, 3))}, progress=lambda d, n: calls.append((d, n)))
    assert calls == [(20_000, 50_000), (40_000, 50_000), (45_000, 50_000), (50_000, 50_000)]


def test_csv_text_is_savetxt_in_blocks():
    data = np.random.default_rng(0).normal(size=(45_001, 3)) * 1e5
    buf = io.StringIO()
    np.savetxt(buf, data, delimiter=",", header="a,b,c", comments="", fmt="%.10g")
    calls = []
    assert csv_text(data, ["a", "b", "c"], lambda d, n: calls.append(d)) == buf.getvalue()
    assert calls == [20_000, 40_000, 45_001]
