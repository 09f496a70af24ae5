"""The ``kinedyn`` command: parse -> load -> call the library -> format.

Each sub-command lives in its own module ``kinedyn.cli.cmd_<name>`` with two functions:
``add_parser(subparsers)`` (registers its arguments, imports nothing heavy) and ``run(args) -> int``.
Commands raise, they do not choose exit codes: :func:`main` maps every error once. A
:class:`~kinedyn.errors.KinedynError` ends as one line ``kinedyn: error: ...`` on stderr with its
``exit_code``: 2 for bad input (:class:`~kinedyn.errors.InputError`, e.g. :class:`UsageError`), 1 for a
result that was computed but cannot be had (:class:`~kinedyn.errors.InfeasibleError`, e.g. an
unreachable target). Any other ``ValueError`` and an ``OSError`` (a file that cannot be read or
written) are bad input too, exit 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from ..errors import KinedynError
from ._common import (
    UsageError,
    allow_negative_numbers,
    count_error,
    json_value_first,
    one_line,
    parse_number,
    parse_whole_number,
)
from ._help import HelpFormatter, examples_epilog, top_epilog

# Order is the order shown in --help.
COMMANDS = ["analyze", "init-study", "robot", "fk", "ik", "traj", "dynamics", "torques", "size", "simulate",
            "equations", "check-derivation", "urdf", "init"]


class _Parser(argparse.ArgumentParser):
    """argparse with kinedyn's rules: errors are one line (exit 2); ``type=float`` and ``type=int``
    accept what a person types (ASCII digits, sign, point, exponent: no ``1_0``, no Arabic-Indic or
    mathematical digits, no ``inf``/``nan``); values such as ``-1e-3`` are numbers, not options."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.register("type", float, parse_number)
        self.register("type", int, parse_whole_number)
        allow_negative_numbers(self)

    def error(self, message):  # argparse's own errors: one line, exit 2
        raise UsageError(message)

    def parse_known_args(self, args=None, namespace=None):
        """``--json VALUE`` where ``--json`` takes FILE only as ``*.json`` (``fk``, ``ik``, ``robot``,
        ``analyze``): VALUE stays the command's argument (:func:`~._common.json_value_first`)."""
        if args is not None:
            args = json_value_first(self, list(args))
        return super().parse_known_args(args, namespace)

    def _match_argument(self, action, arg_strings_pattern):
        """An option of a fixed count (``--from X Y Z``) given too few values: the message every count
        check gives (:func:`~._common.count_error`), not argparse's "expected 3 arguments"."""
        try:
            return super()._match_argument(action, arg_strings_pattern)
        except argparse.ArgumentError:
            if not isinstance(action.nargs, int) or not action.option_strings:
                raise
            got = len(arg_strings_pattern) - len(arg_strings_pattern.lstrip("A"))  # the values before the next option
            names = action.metavar if isinstance(action.metavar, tuple) else ()
            what = f"values ({' '.join(names)})" if names else "values"
            raise count_error(max(action.option_strings, key=len), action.nargs, got, what) from None


def build_parser() -> argparse.ArgumentParser:
    from .. import __version__

    parser = _Parser(prog="kinedyn", description="Kinematics, dynamics and trajectory analysis of "
                     "robot arms. With no command, runs `kinedyn analyze` (the built-in study).",
                     epilog=top_epilog(), formatter_class=HelpFormatter)
    parser.add_argument("--version", action="version", version=f"kinedyn {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMANDS:
        importlib.import_module(f".cmd_{name.replace('-', '_')}", __name__).add_parser(sub)
        command = sub.choices[name]
        command.epilog, command.formatter_class = examples_epilog(name), HelpFormatter
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit code (0 ok, 1 computed but failed, 2 bad input)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    import warnings

    _safe_streams()
    shown = warnings.showwarning
    warnings.showwarning = _warning_line  # one "kinedyn: warning:" line each, not Python's two-line form
    try:
        parser = build_parser()
        args = parser.parse_args(argv or ["analyze"])
        if args.command is None:
            args = parser.parse_args(["analyze", *argv])
        import numpy as np

        # Overflow and 0/0 inside the maths never reach the terminal as numpy warnings: the checks on
        # the results (finite values, reach, residuals) turn them into one error line naming the input.
        with np.errstate(all="ignore"):
            return int(args.run(args) or 0)
    except BrokenPipeError:
        # The reader went away (e.g. `kinedyn analyze | head`): stop quietly, as Unix tools do.
        import os

        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except KinedynError as exc:  # the one place an error becomes an exit code
        print(f"kinedyn: error: {one_line(exc)}", file=sys.stderr)
        return exc.exit_code
    except (ValueError, OSError) as exc:
        print(f"kinedyn: error: {one_line(exc)}", file=sys.stderr)
        return 2
    except (OverflowError, RecursionError, MemoryError) as exc:  # a last net: a check was missed somewhere
        what = {MemoryError: "out of memory", RecursionError: "nested too deep"}.get(type(exc), "a number overflowed")
        print(f"kinedyn: error: {what} ({one_line(exc)}); the input holds a value too large for it", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("kinedyn: interrupted", file=sys.stderr)
        return 130
    finally:
        warnings.showwarning = shown


def _safe_streams() -> None:
    """A terminal whose encoding cannot show a name (LC_ALL=C and a robot called "ü") gets ``\\xfc``
    instead of an encoding error. Files are always written in UTF-8, whatever the locale."""
    import codecs

    for stream in (sys.stdout, sys.stderr):
        enc = getattr(stream, "encoding", None) or "utf-8"
        try:
            utf = codecs.lookup(enc).name == "utf-8"
        except LookupError:
            utf = False
        if not utf and hasattr(stream, "reconfigure"):
            try:
                stream.reconfigure(errors="backslashreplace")
            except (ValueError, OSError):  # a stream that cannot be reconfigured: leave it
                pass


def _warning_line(message, category, filename, lineno, file=None, line=None):
    print(f"kinedyn: warning: {one_line(message)}", file=sys.stderr if file is None else file)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
