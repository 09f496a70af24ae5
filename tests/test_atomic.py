"""Atomic writes (kinedyn.io._atomic): nothing half-written, nothing lost, nothing left behind.

`analyze --force` replaces only a folder kinedyn wrote; every failure path (an error, a failing rename,
Ctrl-C, SIGTERM) leaves the file system as it was; two writers into one path cannot both publish.
"""

from __future__ import annotations

import errno
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from kinedyn.cli import main
from kinedyn.io._atomic import OutputError, atomic_folder, atomic_path, replace_atomically

MARK = ".kinedyn-report"


def tree(root: Path) -> dict:
    """Every entry under ``root`` (hidden ones too) with its kind and content: what must not change."""
    out = {}
    for dirpath, dirs, files in os.walk(root):
        for name in dirs + files:
            p = Path(dirpath, name)
            rel = p.relative_to(root).as_posix()
            if p.is_symlink():
                out[rel] = ("link", os.readlink(p))
            elif p.is_dir():
                out[rel] = ("dir",)
            else:
                out[rel] = ("file", p.read_bytes())
    return out


def a_report(folder: Path, *extra: str) -> Path:
    """A folder as kinedyn writes it (its marker lists its files), plus ``extra`` files it did not list."""
    (folder / "figures").mkdir(parents=True)
    (folder / "report.md").write_text("# old report\n")
    (folder / "figures" / "a.png").write_bytes(b"png")
    (folder / MARK).write_text("kinedyn report\nfigures/a.png\nreport.md\n")
    for name in extra:
        (folder / name).write_text("mine\n")
    return folder


def _thesis(w):
    (w / "thesis" / ".git").mkdir(parents=True)
    (w / "thesis" / "chapter1.tex").write_text("\\chapter{One}\n")
    (w / "thesis" / ".git" / "HEAD").write_text("ref: refs/heads/main\n")
    return "thesis"


def _report_plus_notes(w):
    a_report(w / "rep", "notes.txt")
    return "rep"


def _report_plus_folder(w):
    a_report(w / "rep")
    (w / "rep" / "mine").mkdir()
    return "rep"


def _a_file(w):
    (w / "f").write_text("x")
    return "f"


def _link_to_report(w):
    a_report(w / "rep")
    os.symlink("rep", w / "lnk")
    return "lnk"


def _dangling_link(w):
    os.symlink("nowhere", w / "lnk")
    return "lnk"


def _cwd_by_full_path(w):
    return str(w)


def _parent_by_full_path(w):
    return str(w.parent)


def _home(w):
    return str(Path.home())


def _missing_parent(w):
    return "no/such/folder"


REFUSED = [  # (what is there, -o given, --force, words in the one line)
    (_thesis, True, ["thesis is not a report kinedyn wrote", ".git", "chapter1.tex"]),
    (_report_plus_notes, True, ["did not write", "notes.txt"]),
    (_report_plus_folder, True, ["did not write", "mine/"]),
    (_a_file, True, ["exists and is not a folder"]),
    (_link_to_report, True, ["symbolic link"]),
    (_dangling_link, False, ["symbolic link"]),
    (lambda w: ".", True, ["current folder or one above it"]),
    (lambda w: "..", True, ["current folder or one above it"]),
    (lambda w: "./", True, ["current folder or one above it"]),
    (lambda w: "sub/..", True, ["current folder or one above it"]),
    (_cwd_by_full_path, True, ["current folder or one above it"]),
    (_parent_by_full_path, True, ["current folder or one above it"]),
    (_home, True, ["home folder"]),
    (_thesis, False, ["thesis exists; use --force"]),
    (_missing_parent, False, ["folder no/such does not exist"]),
]


@pytest.mark.parametrize("make, force, words", REFUSED, ids=lambda x: getattr(x, "__name__", None))
def test_analyze_refuses_to_touch_what_it_did_not_write(capsys, tmp_path, monkeypatch, make, force, words):
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    (tmp_path / "home").mkdir()
    if make is _home:
        monkeypatch.chdir(tmp_path)
    target = make(work)
    before = tree(tmp_path)
    code = main(["analyze", "-o", target, "--no-animation", "-q"] + (["--force"] if force else []))
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and err.startswith("kinedyn: error: ") and err.count("\n") == 1, err
    assert "Traceback" not in err
    for w in words:
        assert w in err, (w, err)
    assert tree(tmp_path) == before  # every file in place, nothing left beside it


def _write(folder: Path, text="new"):
    (folder / "report.md").write_text(text)
    (folder / "figures").mkdir()
    (folder / "figures" / "b.png").write_bytes(b"new png")


@pytest.mark.parametrize("existing", ["none", "empty", "report"])
def test_force_replaces_a_report_or_an_empty_folder_and_marks_the_new_one(tmp_path, existing):
    out = tmp_path / "rep"
    if existing == "empty":
        out.mkdir()
    elif existing == "report":
        a_report(out)
    with atomic_folder(out, force=True, marker=MARK, header="kinedyn report") as tmp:
        assert tmp.parent == tmp_path and tmp.name.startswith(".rep.") and list(tmp.iterdir()) == []
        _write(tmp)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]  # no temporary or old folder left
    assert (out / MARK).read_text() == "kinedyn report\nfigures/b.png\nreport.md\n"
    assert (out / "report.md").read_text() == "new" and not (out / "figures" / "a.png").exists()
    with atomic_folder(out, force=True, marker=MARK) as tmp:  # what kinedyn wrote, it may replace again
        _write(tmp, "newer")
    assert (out / "report.md").read_text() == "newer"


class Boom(Exception):
    pass


def _raise(tmp):
    raise Boom("disk on fire")


def _sigterm(tmp):
    os.kill(os.getpid(), signal.SIGTERM)


def _sigint(tmp):
    os.kill(os.getpid(), signal.SIGINT)


def _swallowed_sigterm(tmp):
    try:
        signal.getsignal(signal.SIGTERM)(signal.SIGTERM, None)  # as a finalizer that swallows the exit
    except SystemExit:
        pass


def _swallowed_sigint(tmp):
    try:
        signal.getsignal(signal.SIGINT)(signal.SIGINT, None)  # as an after-fork hook that swallows it
    except KeyboardInterrupt:
        pass


FAILURES = [(_raise, Boom), (_sigterm, SystemExit), (_sigint, KeyboardInterrupt), (_swallowed_sigterm, SystemExit),
            (_swallowed_sigint, KeyboardInterrupt)]


@pytest.mark.parametrize("existing", ["none", "report"])
@pytest.mark.parametrize("fail, exc", FAILURES, ids=lambda x: getattr(x, "__name__", None))
def test_a_failing_folder_write_leaves_everything_as_it_was(tmp_path, existing, fail, exc):
    out = tmp_path / "rep"
    if existing == "report":
        a_report(out)
    before = tree(tmp_path)
    with pytest.raises(exc) as info:
        with atomic_folder(out, force=True, marker=MARK) as tmp:
            _write(tmp)
            fail(tmp)
    if exc is SystemExit:
        assert info.value.code == 128 + signal.SIGTERM
    assert tree(tmp_path) == before
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL  # the handlers are given back
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


@pytest.mark.parametrize("existing, which", [("none", 0), ("report", 0), ("report", 1)])
def test_a_failing_rename_leaves_everything_as_it_was(tmp_path, monkeypatch, existing, which):
    """The publishing rename fails (e.g. EXDEV, EBUSY), the first one or the one after the old report was
    moved aside: the temporary folder goes, the old report is back in place."""
    out = tmp_path / "rep"
    if existing == "report":
        a_report(out)
    before = tree(tmp_path)
    real, calls = os.rename, []

    def rename(src, dst):
        calls.append((src, dst))
        if Path(dst) == out and len([c for c in calls if Path(c[1]) == out]) == which + 1:
            raise OSError(errno.EXDEV, "Invalid cross-device link", str(src))
        return real(src, dst)

    monkeypatch.setattr(os, "rename", rename)
    with pytest.raises(OSError) as info:
        with atomic_folder(out, force=True, marker=MARK) as tmp:
            _write(tmp)
    monkeypatch.setattr(os, "rename", real)
    assert tree(tmp_path) == before
    assert info.value.errno == errno.EXDEV and info.value.filename == str(out)  # the path given, not a temporary


def test_a_second_writer_into_the_same_path_is_refused(tmp_path):
    out = tmp_path / "rep"
    with atomic_folder(out, marker=MARK) as tmp:
        _write(tmp, "first")
        with pytest.raises(OutputError, match="exists"):  # the path was reserved at the start
            with atomic_folder(out, marker=MARK) as tmp2:
                _write(tmp2, "second")
    assert (out / "report.md").read_text() == "first"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]


def test_a_folder_filled_meanwhile_is_not_replaced(tmp_path):
    """Our reservation filled by someone else while we build: we publish nothing and touch nothing."""
    out = tmp_path / "rep"
    with pytest.raises(OutputError, match="filled by another run"):
        with atomic_folder(out, force=True, marker=MARK) as tmp:
            _write(tmp)
            (out / "theirs.txt").write_text("theirs")
    assert tree(tmp_path) == {"rep": ("dir",), "rep/theirs.txt": ("file", b"theirs")}


def test_two_analyses_at_once_give_one_report_and_one_refusal(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).parents[1] / "src"))
    argv = [sys.executable, "-m", "kinedyn", "analyze", "-o", "same", "--no-animation", "-q"]
    procs = [subprocess.Popen(argv, cwd=tmp_path, env=env, stderr=subprocess.PIPE, text=True) for _ in range(2)]
    results = sorted((p.wait(timeout=300), p.stderr.read()) for p in procs)
    for p in procs:
        p.stderr.close()
    assert [code for code, _ in results] == [0, 2], results
    # the loser is refused either at the start (the path is reserved) or at publishing, when the winner
    # took the empty reservation first: both are one line and exit 2
    refusal = results[1][1]
    assert results[0][1] == "" and refusal.count("\n") == 1, results
    assert "same exists" in refusal or "same was filled by another run meanwhile" in refusal, refusal
    assert sorted(p.name for p in tmp_path.iterdir()) == ["same"]
    listed = (tmp_path / "same" / MARK).read_text().splitlines()[1:]
    files = sorted(p.relative_to(tmp_path / "same").as_posix() for p in (tmp_path / "same").rglob("*")
                   if p.is_file() and p.name != MARK)
    assert listed == files and "report.html" in files and len(files) > 20  # one whole report


@pytest.mark.parametrize("fail, exc", FAILURES, ids=lambda x: getattr(x, "__name__", None))
def test_a_failing_file_write_leaves_the_old_file(tmp_path, fail, exc):
    path = tmp_path / "big.csv"
    path.write_text("old\n")
    with pytest.raises(exc):
        with atomic_path(path) as tmp:
            assert tmp.parent == tmp_path and tmp.name.startswith(".big.") and tmp.suffix == ".csv"
            tmp.write_text("half of the new")
            fail(tmp)
    assert tree(tmp_path) == {"big.csv": ("file", b"old\n")}
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL


def test_sigterm_while_traj_writes_its_csv_leaves_no_temporary(tmp_path):
    """A real process terminated in the middle of writing: exit 143 and no `.big.csv.*.tmp` left."""
    code = ("import os, signal, sys\n"
            "from kinedyn.cli import main\n"
            "import builtins\n"
            "opened = builtins.open\n"
            "def open_(f, *a, **k):\n"
            "    fh = opened(f, *a, **k)\n"
            "    if str(f).endswith('.csv'):\n"
            "        fh.write('t,q1\\n0,')\n"
            "        fh.flush()\n"
            "        os.kill(os.getpid(), signal.SIGTERM)\n"
            "    return fh\n"
            "builtins.open = open_\n"
            "sys.exit(main(['traj', '--csv', 'big.csv']))\n")
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).parents[1] / "src"))
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 128 + signal.SIGTERM, proc.stderr
    assert list(tmp_path.iterdir()) == []


def test_file_errors_name_the_path_given_and_long_names_fit(tmp_path, monkeypatch):
    long = tmp_path / ("a" * 250 + ".csv")
    replace_atomically(long, "x\n")  # the temporary name is short, whatever the file's
    assert long.read_text() == "x\n" and sorted(p.name for p in tmp_path.iterdir()) == [long.name]
    with pytest.raises(FileNotFoundError) as info:
        replace_atomically(tmp_path / "missing" / "f.csv", "x")
    assert info.value.filename == str(tmp_path / "missing" / "f.csv")

    def full(self, data):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(Path, "write_bytes", full)
    with pytest.raises(OSError) as info:
        replace_atomically(tmp_path / "f.bin", b"x")
    assert info.value.errno == errno.ENOSPC and info.value.filename == str(tmp_path / "f.bin")
    assert sorted(p.name for p in tmp_path.iterdir()) == [long.name]


def test_a_long_report_name_is_not_refused_for_its_temporary(tmp_path):
    out = tmp_path / ("r" * 250)
    with atomic_folder(out, marker=MARK) as tmp:
        assert len(tmp.name) < 60
        _write(tmp)
    assert sorted(p.name for p in tmp_path.iterdir()) == [out.name]


@pytest.mark.parametrize("where", ["create", "write", "rename"])
@pytest.mark.parametrize("code, words", [(errno.EACCES, "Permission denied"), (errno.EROFS, "Read-only file system"),
                                         (errno.ENOSPC, "No space left on device"),
                                         (errno.EDQUOT, "Disk quota exceeded")])
def test_file_errors_on_the_command_line_name_the_path_given(capsys, tmp_path, monkeypatch, where, code, words):
    """A file that cannot be written (permission, read-only disk, full disk, quota), whether opening the
    temporary, writing it or renaming it fails: one line naming the path the user gave, nothing left."""
    out = tmp_path / "t.csv"
    real_open, real_rename = open, os.rename

    def fail(*a):
        raise OSError(code, os.strerror(code), *a[:1])

    if where == "create":
        monkeypatch.setattr("builtins.open", lambda f, *a, **k: fail(f) if str(f).endswith(".csv") else
                            real_open(f, *a, **k))
    elif where == "write":
        class Full:
            def __init__(self, fh):
                self.fh = fh

            def __enter__(self):
                return self

            def __exit__(self, *exc):
                self.fh.close()

            def write(self, data):
                fail()

        monkeypatch.setattr("builtins.open", lambda f, *a, **k: Full(real_open(f, *a, **k)) if str(f).endswith(".csv")
                            else real_open(f, *a, **k))
    else:
        monkeypatch.setattr(os, "rename", lambda src, dst: fail(src) if str(dst).endswith(".csv") else
                            real_rename(src, dst))
        monkeypatch.setattr(os, "replace", lambda src, dst: fail(src) if str(dst).endswith(".csv") else
                            real_rename(src, dst))
    assert main(["traj", "--csv", str(out)]) == 2
    _, err = capsys.readouterr()
    assert err.startswith("kinedyn: error: ") and err.count("\n") == 1 and "Traceback" not in err, err
    assert str(out) in err and words in err and ".tmp" not in err and "/.t." not in err, err
    assert list(tmp_path.iterdir()) == []


def test_a_250_character_output_name_is_written_from_the_command_line(capsys, tmp_path):
    name = tmp_path / ("a" * 246 + ".csv")  # 250 characters, the longest most file systems take is 255
    assert main(["traj", "--csv", str(name)]) == 0, capsys.readouterr().err
    assert name.read_text().startswith("t,q1,") and [p.name for p in tmp_path.iterdir()] == [name.name]


def test_force_on_a_read_only_report_is_refused_and_leaves_no_old_folder(capsys, tmp_path, monkeypatch):
    """The issue's read-only report folder (it left `.rorep.old.*`): refused before any work, nothing
    moved. os.access stands in for the permission bits, which do not bind the root user tests may run as."""
    rep = a_report(tmp_path / "rorep")
    real = os.access
    monkeypatch.setattr(os, "access", lambda p, mode, **k: False if Path(p).resolve() == rep else real(p, mode, **k))
    monkeypatch.chdir(tmp_path)
    before = tree(tmp_path)
    assert main(["analyze", "-o", "rorep", "--force", "-q", "--no-animation"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("kinedyn: error: rorep is read-only; --force does not override") and err.count("\n") == 1, err
    assert tree(tmp_path) == before
