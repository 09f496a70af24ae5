"""Atomic writes: every file and folder kinedyn writes goes through here.

A file is written to a temporary file beside it and renamed over it; a folder (a report) is built in a
temporary folder beside it and renamed into place. A crash leaves the old file or folder, or none, never
half of one; an error, Ctrl-C or SIGTERM removes the temporary file or folder before the exception goes
on (SIGTERM unwinds like Ctrl-C while a write is under way, see :class:`_TerminationUnwinds`).

- :func:`atomic_path` yields a temporary path for code that writes a file itself (matplotlib, Pillow);
  :func:`replace_atomically` writes a string or bytes.
- :func:`atomic_folder` yields a temporary folder and publishes it at ``out``. It never replaces what
  it did not write: the folder gets a marker file listing its files, and ``force`` replaces only a
  folder with that marker and nothing else in it (or an empty folder). Without ``force`` the path is
  reserved (an empty folder made at once), so two runs into one path cannot both publish.

Temporary names are short (``.NAME.xxxxxxxx.tmp`` with NAME cut to 32 characters), so a long file name
does not fail because of them; errors name the path the caller gave, never the temporary one.
"""

from __future__ import annotations

import errno
import os
import secrets
import shutil
from contextlib import contextmanager
from pathlib import Path

from ..errors import InputError


class OutputError(InputError):
    """An output path that cannot or may not be written (exit code 2): the message names the path and
    what is in the way."""


# --- SIGTERM unwinds like Ctrl-C while something is being written --------------------------------


class _TerminationUnwinds:
    """While active, SIGTERM raises ``SystemExit(128 + 15)`` like Ctrl-C raises KeyboardInterrupt, so the
    temporary files are removed on the way out; the previous handlers come back at the end.

    Installed only in the main thread and only over the default handlers (a program with its own
    SIGTERM or SIGINT handler keeps it). Nested uses share the outermost one. Both signals are also
    remembered: if Python swallows the exception (raised inside a finalizer or an after-fork hook,
    which only print "Exception ignored"), :meth:`check` raises it again before anything is published.
    Inside :func:`signals_held` the handler only remembers the signal, raised when the held steps end.
    """

    def __init__(self):
        self.signum = None
        self.held = 0  # how many signals_held() blocks are open
        self.pending = None  # a signal that came while held
        self._previous = {}
        self._owner = None

    def _handler(self, signum, frame):
        self.signum = signum
        if self.held:
            self.pending = signum
            return
        _raise_for(signum)

    def __enter__(self):
        import signal
        import threading

        if threading.current_thread() is not threading.main_thread():
            return self
        current = _active()
        if current is not None:
            self._owner = current
            return self
        for signum, default in ((signal.SIGTERM, (signal.SIG_DFL, None)),
                                (signal.SIGINT, (signal.default_int_handler,))):
            if signal.getsignal(signum) in default:
                self._previous[signum] = signal.signal(signum, self._handler)
        return self

    def check(self) -> None:
        """Raise the termination or interruption if one arrived (and was swallowed)."""
        got = self.signum if self._owner is None else self._owner.signum
        if got is not None:
            _raise_for(got)

    def __exit__(self, *exc):
        import signal

        while self._previous:
            signum, previous = self._previous.popitem()
            signal.signal(signum, previous)
        return False


def _raise_for(signum):
    import signal

    if signum == signal.SIGINT:
        raise KeyboardInterrupt
    raise SystemExit(128 + signum)


def _active():
    """The :class:`_TerminationUnwinds` whose handler is installed, or None."""
    import signal

    for signum in (signal.SIGTERM, signal.SIGINT):
        owner = getattr(signal.getsignal(signum), "__self__", None)
        if isinstance(owner, _TerminationUnwinds):
            return owner
    return None


@contextmanager
def signals_held():
    """Hold SIGINT and SIGTERM back for a few steps that must not be cut apart; a signal that arrives
    meanwhile is raised at the end (when the block ends without an exception of its own; else it is
    remembered, for :meth:`_TerminationUnwinds.check`).

    Under :class:`_TerminationUnwinds` (every write here) its handler only remembers the signal while
    held: that works whichever thread the system delivers the signal to (numpy's BLAS threads take it
    as well as the main thread). The signals are also blocked in this thread, so that processes and
    threads started meanwhile begin with them blocked (a worker unblocks them when it is set up).
    """
    import signal

    owner = _active()
    held = {signal.SIGINT, signal.SIGTERM}
    if owner is not None:
        owner.held += 1
    try:
        previous = signal.pthread_sigmask(signal.SIG_BLOCK, held)
        try:
            yield
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, previous)
    finally:
        if owner is not None:
            owner.held -= 1
    if owner is not None and not owner.held and owner.pending is not None:
        got, owner.pending = owner.pending, None
        _raise_for(got)


# --- names and errors ----------------------------------------------------------------------------


def _temp_name(path: Path, kind: str) -> str:
    """``.NAME.xxxxxxxx.KIND`` plus the file's extension (some writers pick the format from it)."""
    suffix = path.suffix if 1 < len(path.suffix) <= 8 else ""
    stem = path.name[: len(path.name) - len(suffix)] if suffix else path.name
    return f".{stem[:32]}.{secrets.token_hex(4)}.{kind}{suffix}"


def _named(exc: OSError, path: Path, temps=()) -> OSError:
    """The same error, naming ``path`` where it named a temporary file or nothing."""
    if exc.errno is None or (exc.filename is not None and os.fspath(exc.filename) not in
                             {os.fspath(t) for t in temps}):
        return exc
    new = type(exc)(exc.errno, exc.strerror or os.strerror(exc.errno), os.fspath(path))
    new.__traceback__ = exc.__traceback__
    return new


def _make_beside(path: Path, kind: str, folder: bool) -> Path:
    """Create a new temporary file or folder in ``path``'s own folder (not a symlink's target), with
    the ordinary permissions of a new file (0666) or folder (0777) less the umask."""
    parent = path.parent
    for _ in range(100):
        tmp = parent / _temp_name(path, kind)
        try:
            if folder:
                os.mkdir(tmp, 0o777)
            else:
                os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
            return tmp
        except FileExistsError:
            continue
        except OSError as exc:
            raise _named(exc, path, [tmp]) from None
    raise FileExistsError(errno.EEXIST, "cannot make a temporary name beside it", os.fspath(path))


def _remove(p: Path) -> None:
    try:
        if p.is_dir() and not p.is_symlink():
            shutil.rmtree(p, onerror=_writable_then_retry)
        else:
            p.unlink(missing_ok=True)
    except OSError:
        pass


def _writable_then_retry(func, name, _info):
    """Delete what kinedyn moved aside or made, even where a sub-folder was made read-only."""
    os.chmod(os.path.dirname(name) or ".", 0o700)
    func(name)


# --- files ---------------------------------------------------------------------------------------


@contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; when the block ends without error it is renamed to
    ``path``, otherwise (an error, Ctrl-C, SIGTERM) removed. The temporary file exists (empty) and
    keeps ``path``'s extension."""
    path = Path(os.fspath(path))
    with _TerminationUnwinds() as term:
        tmp = _make_beside(path, "tmp", folder=False)
        try:
            try:
                yield tmp
                term.check()
                os.replace(tmp, path)
            except OSError as exc:
                raise _named(exc, path, [tmp]) from None
        except BaseException:
            with signals_held():  # a second Ctrl-C does not cut the removal short
                _remove(tmp)
            raise


def replace_atomically(path, data: str | bytes) -> Path:
    """Write ``data`` (text as UTF-8 with ``\\n`` line ends, or bytes) to ``path`` atomically.

    The file gets the permissions an ordinary ``open(path, "w")`` would give (0666 less the umask).
    Returns the path.
    """
    path = Path(os.fspath(path))
    with atomic_path(path) as tmp:
        if isinstance(data, bytes):
            tmp.write_bytes(data)
        else:
            with open(tmp, "w", encoding="utf-8", newline="\n") as fh:
                fh.write(data)
    return path


# --- folders -------------------------------------------------------------------------------------


def _listing(folder: Path, skip: str) -> list[str]:
    """Every file (and empty folder, as ``name/``) under ``folder``, relative, sorted."""
    out = []
    for root, dirs, files in os.walk(folder):
        rel = Path(root).relative_to(folder)
        out += [(rel / f).as_posix() for f in files if not (rel == Path(".") and f == skip)]
        if not dirs and not files and rel != Path("."):
            out.append(rel.as_posix() + "/")
    return sorted(out)


def _shown(names, limit=4) -> str:
    names = sorted(names)
    return ", ".join(names[:limit]) + (f" and {len(names) - limit} more" if len(names) > limit else "")


def check_folder_output(out, *, force: bool, marker: str, what: str = "folder") -> None:
    """Refuse, with one line (:class:`OutputError`), an output folder that may not be written.

    Refused always: ``.``, ``..``, the current folder or any folder above it, the home folder, a
    symbolic link, a file. Without ``force``: anything that exists. With ``force``: a folder that is
    not empty unless it holds ``marker`` and only the files the marker lists, all writable.
    """
    out = Path(os.fspath(out))
    given = os.fspath(out)
    if out.name in ("", ".", ".."):
        raise OutputError(f"{given}: refusing to write a {what} over the current folder or one above it; "
                          "give a new folder name")
    real = out.resolve()
    here, home = Path.cwd().resolve(), Path.home().resolve()
    if here.is_relative_to(real):
        raise OutputError(f"{given}: refusing to write a {what} over the current folder or one above it; "
                          "give a new folder name")
    if home.is_relative_to(real):
        raise OutputError(f"{given}: refusing to write a {what} over the home folder; give a new folder name")
    if out.is_symlink():
        raise OutputError(f"{given} is a symbolic link; give the folder itself (or a new name)")
    if not out.exists():
        parent = out.parent
        if not parent.is_dir():
            raise OutputError(f"{given}: folder {parent} does not exist")
        return
    if not out.is_dir():
        raise OutputError(f"{given} exists and is not a folder; give another name")
    if not force:
        raise OutputError(f"{given} exists; use --force to replace it")
    try:
        top = os.listdir(out)
        if not top:
            return
        if marker not in top:
            raise OutputError(f"{given} is not a {what} kinedyn wrote (it holds {_shown(top)}); --force "
                              "replaces only such a folder: give another name or remove it yourself")
        present = _listing(out, skip="")
    except OSError as exc:
        raise OutputError(f"{given}: cannot read it to check what it holds ({exc.strerror})") from None
    try:
        listed = set((out / marker).read_text(encoding="utf-8").splitlines()[1:])
    except (OSError, UnicodeDecodeError):
        listed = set()
    extra = [p for p in present if p != marker and p not in listed]
    if extra:
        raise OutputError(f"{given} holds files kinedyn did not write ({_shown(extra)}); --force replaces "
                          "only what kinedyn wrote: move them out or give another name")
    locked = [Path(root).relative_to(out).as_posix() + "/" for root, _, _ in os.walk(out)
              if not os.access(root, os.W_OK | os.X_OK)]
    if locked:
        inside = [p for p in locked if p != "./"]  # the folder itself needs no "(./)"
        raise OutputError(f"{given} is read-only" + (f" ({_shown(inside)})" if inside else "")
                          + "; --force does not override that: make it writable or give another name")


@contextmanager
def atomic_folder(out, *, force: bool = False, marker: str = ".kinedyn", header: str = "written by kinedyn",
                  what: str = "folder"):
    """Yield a new, empty temporary folder beside ``out``; when the block ends without error it is
    published as ``out``, otherwise (an error, Ctrl-C, SIGTERM) removed with nothing else touched.

    The published folder holds ``marker``: ``header`` on its first line, then every file it holds, so
    that a later ``force`` replaces it only while it holds nothing else (see :func:`check_folder_output`,
    which runs first). Without ``force``, or when ``out`` does not exist, ``out`` is reserved at once as
    an empty folder, so a second writer into the same path is refused (FileExistsError -> OutputError)
    instead of silently replacing the first.
    """
    out = Path(os.fspath(out))
    given = os.fspath(out)
    check_folder_output(out, force=force, marker=marker, what=what)
    with _TerminationUnwinds() as term:
        reserved = False
        if not out.exists():
            try:
                os.mkdir(out, 0o777)
                reserved = True
            except FileExistsError:
                raise OutputError(f"{given} exists (made meanwhile by another run); use --force to replace "
                                  "it") from None
            except OSError as exc:
                raise _named(exc, out) from None
        tmp = None
        try:
            tmp = _make_beside(out, "tmp", folder=True)
            yield tmp
            (tmp / marker).write_text("\n".join([header, *_listing(tmp, skip=marker)]) + "\n",
                                      encoding="utf-8", newline="\n")
            term.check()
            try:
                os.rename(tmp, out)  # onto our reservation or an empty folder: atomic, replaces nothing
                tmp = None
            except OSError as exc:
                if exc.errno not in (errno.ENOTEMPTY, errno.EEXIST):
                    raise _named(exc, out, [tmp]) from None
                if reserved or not force:
                    raise OutputError(f"{given} was filled by another run meanwhile; nothing was replaced") \
                        from None
                check_folder_output(out, force=True, marker=marker, what=what)  # still only ours?
                old = out.parent / _temp_name(out, "old")  # beside out: its file system, its parent
                with signals_held():  # no Ctrl-C or SIGTERM between the two renames
                    os.rename(out, old)
                    try:
                        os.rename(tmp, out)
                        tmp = None
                    except OSError as exc2:
                        os.rename(old, out)  # put the old folder back
                        raise _named(exc2, out, [tmp]) from None
                _remove(old)
        except BaseException:
            with signals_held():  # a second Ctrl-C does not cut the removal short
                if tmp is not None:
                    _remove(tmp)
                if reserved:
                    try:
                        os.rmdir(out)  # our reservation, if still empty
                    except OSError:
                        pass
            raise
