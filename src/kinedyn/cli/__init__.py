"""The ``kinedyn`` command: parse -> load -> call the library -> format.

Each sub-command lives in its own module ``kinedyn.cli.cmd_<name>`` with two functions:
``add_parser(subparsers)`` (registers its arguments, imports nothing heavy) and ``run(args) -> int``.
Errors in the user's input raise :class:`UsageError` or ``ValueError`` and end as one line on
stderr with exit code 2; a result that was computed but failed (e.g. an unreachable target)
returns 1.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from ._common import UsageError

# Order is the order shown in --help.
COMMANDS = ["analyze", "init-study", "robot", "fk", "ik", "traj", "dynamics", "torques", "simulate", "urdf", "init"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse's own errors: one line, exit 2
        raise UsageError(message)


def build_parser() -> argparse.ArgumentParser:
    from .. import __version__

    parser = _Parser(prog="kinedyn", description="Kinematics, dynamics and trajectory analysis of "
                     "robot arms. With no command, runs `kinedyn analyze` (the built-in study).")
    parser.add_argument("--version", action="version", version=f"kinedyn {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMANDS:
        importlib.import_module(f".cmd_{name.replace('-', '_')}", __name__).add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit code (0 ok, 1 computed but failed, 2 bad input)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    import warnings

    shown = warnings.showwarning
    warnings.showwarning = _warning_line  # one "kinedyn: warning:" line each, not Python's two-line form
    try:
        parser = build_parser()
        args = parser.parse_args(argv or ["analyze"])
        if args.command is None:
            args = parser.parse_args(["analyze", *argv])
        return int(args.run(args) or 0)
    except BrokenPipeError:
        # The reader went away (e.g. `kinedyn analyze | head`): stop quietly, as Unix tools do.
        import os

        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except UsageError as exc:
        print(f"kinedyn: error: {exc}", file=sys.stderr)
        return 2
    except (ValueError, OSError) as exc:
        print(f"kinedyn: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("kinedyn: interrupted", file=sys.stderr)
        return 130
    finally:
        warnings.showwarning = shown


def _warning_line(message, category, filename, lineno, file=None, line=None):
    print(f"kinedyn: warning: {' '.join(str(message).split())}", file=sys.stderr if file is None else file)


def _one_line(exc: BaseException) -> str:
    text = str(exc) or type(exc).__name__
    if isinstance(exc, OSError) and exc.filename and exc.strerror:
        text = f"{exc.filename}: {exc.strerror}"
    return " ".join(text.split())


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
