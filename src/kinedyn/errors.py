"""kinedyn's exceptions: one family, two branches.

Every exception kinedyn raises on purpose is a :class:`KinedynError`. It has two branches, and the
command line maps each to one exit code (``kinedyn.cli.main``, the only place that does):

- :class:`InputError` (exit code 2): the input is wrong, e.g. a robot file with a negative mass, a
  joint vector of the wrong length, a sample step of 0. It is also a ``ValueError``, so code that
  catches ``ValueError`` keeps working.
- :class:`InfeasibleError` (exit code 1): the input is valid, but what it asks for cannot be done:
  a target out of reach, a path that leaves the workspace, no feasible drive, a simulation that fails.

The classes users catch keep their names and their homes; each sits under one branch::

    KinedynError
    +-- InputError (ValueError)            exit 2
    |   +-- ModelError                     kinedyn.model        a robot description
    |   +-- ConfigError                    kinedyn.io           a robot or study file
    |   +-- NotInFamilyError               kinedyn.kinematics   no closed-form IK for this arm
    |   +-- SingularMassMatrixError        kinedyn.dynamics     M(q) cannot be inverted
    |   +-- WorkLimitError                 kinedyn.errors       more samples than the limit
    |   +-- OutputError                    kinedyn.io._atomic   an output path that may not be written
    |   +-- UsageError                     kinedyn.cli          a command-line argument
    |   +-- PlanError                      kinedyn.planning     arguments the motion planner cannot use
    +-- InfeasibleError                    exit 1
        +-- PathError (ValueError)         kinedyn.trajectory   a point or path out of reach
        +-- StudyError (ValueError)        kinedyn.planning     a study that cannot be computed (also kinedyn.report)
        +-- SimulationError (RuntimeError) kinedyn.dynamics     the integration failed

``PathError`` and ``StudyError`` were ``ValueError`` subclasses and ``SimulationError`` a
``RuntimeError`` before the family existed; they still are.
"""

from __future__ import annotations

__all__ = ["InfeasibleError", "InputError", "KinedynError", "WorkLimitError"]


class KinedynError(Exception):
    """Base class of every exception kinedyn raises on purpose.

    ``exit_code`` is what the command line exits with when the error reaches it (2: bad input,
    1: computed but impossible).
    """

    exit_code = 2


class InputError(KinedynError, ValueError):
    """The input is wrong (a file, an argument, an array): the message names it and what arrived."""

    exit_code = 2


class InfeasibleError(KinedynError):
    """The input is valid but asks for something that cannot be done (out of reach, no feasible
    drive, a failed simulation): the message gives the reason."""

    exit_code = 1


class WorkLimitError(InputError):
    """More work was asked for than the limit allows (samples x joints, joints per robot).

    The message says how much was asked for, the limit, and how to raise it (see
    docs/conventions.md, "Limits").
    """
