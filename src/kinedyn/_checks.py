"""The argument checks of the whole package, in one place.

Each check returns the value in the form the code needs (a float, a read-only array) or raises an
:class:`~kinedyn.errors.InputError` (a ``ValueError``) whose one-line message names the argument,
says what was expected and shows what arrived (cut short when it is long). Callers that want their own
error class (the model's :class:`~kinedyn.model.ModelError`) pass it as ``error``.

Also here: the work limits (:func:`check_work`, :data:`MAX_JOINTS`), checked before anything large is
allocated, and :func:`text` for names that end up in terminals and reports.
"""

from __future__ import annotations

import math
import os

import numpy as np

from .errors import InputError, WorkLimitError

__all__ = ["MAX_JOINTS", "MODEL_BOUND", "as_vector", "check_work", "finite_array", "finite_float", "joint_array",
           "max_values", "point_array", "positive_number", "printable", "readonly", "shown", "text"]


def shown(value, limit: int = 80) -> str:
    """``repr(value)`` for an error message, cut to about ``limit`` characters."""
    if isinstance(value, np.ndarray) and value.size > 12:
        return f"an array of shape {value.shape}"
    s = repr(value.tolist() if isinstance(value, np.ndarray) else value)
    return s if len(s) <= limit else f"{s[:limit - 20]}...{s[-12:]} ({len(s)} characters)"


def _as_float(value, refuse):
    """float(value) for a real number (int, float, numpy scalar, 0-d array); ``refuse(note)`` raises
    for text, booleans and anything else, and for an integer beyond the float range."""
    if isinstance(value, str | bytes | bool | np.bool_):  # "12" is text, True is not a length
        refuse("")
    try:
        return float(value)
    except OverflowError:
        refuse(" (beyond the range of a float, about 1.8e308)")
    except (TypeError, ValueError):
        refuse("")


def finite_float(value, name: str, error: type[Exception] = InputError, bound: float | None = None) -> float:
    """``value`` as a finite float (with ``|value| <= bound`` if given), or ``error`` naming ``name``.

    Strings and booleans are refused; an integer beyond the float range is refused as such, not
    as an OverflowError.
    """
    def refuse(note):
        raise error(f"{name} must be a number, got {shown(value, 40 if note else 80)}{note}") from None

    x = _as_float(value, refuse)
    if not math.isfinite(x):
        raise error(f"{name} must be finite, got {x}")
    if bound is not None and abs(x) > bound:
        raise error(f"{name} must be within +-{bound:g}{_BOUND_WHY.get(bound, '')}, got {x:g}")
    return x


#: The largest magnitude of a number in a robot description (SI units). Squares and products of a few
#: such numbers (reach, inertia, torques) stay far inside the float range; an arm 1e12 m long or
#: 1e12 kg heavy is a unit mistake.
MODEL_BOUND = 1e12
_BOUND_WHY = {MODEL_BOUND: " (SI units: m, kg, kg m^2; larger values overflow the kinematics and dynamics)"}


def positive_number(value, name: str, what: str = "a positive number", error: type[Exception] = InputError,
                    integer: bool = False):
    """``value`` as a finite float > 0 (an int > 0 with ``integer``), or ``error``
    ``"{name} must be {what}, got {value!r}"``."""
    def refuse(note=""):
        raise error(f"{name} must be {what}, got {shown(value, 40 if note else 80)}{note}") from None

    x = _as_float(value, refuse)
    if not math.isfinite(x) or x <= 0 or (integer and x != int(x)):
        refuse()
    return int(x) if integer else x


def _float_array(value, name: str, expected: str, error) -> np.ndarray:
    try:
        with np.errstate(all="ignore"):
            return np.array(value, dtype=float)
    except OverflowError:
        raise error(f"{name} holds a number beyond the range of a float (about 1.8e308)") from None
    except (TypeError, ValueError):
        raise error(f"{name} must be {expected}, got {shown(value)}") from None


def _first_bad(arr: np.ndarray) -> str:
    bad = tuple(np.argwhere(~np.isfinite(arr))[0].tolist())
    return f"{arr[bad]} at index {bad}" if arr.ndim else f"{float(arr)}"


def finite_array(value, shape: tuple[int, ...], name: str, error: type[Exception] = InputError,
                 bound: float | None = None) -> np.ndarray:
    """A read-only float array of exactly ``shape``, finite (and within ``+-bound`` if given), or
    ``error`` naming ``name``."""
    arr = _float_array(value, name, f"an array of numbers of shape {shape}", error)
    if arr.shape != shape:
        raise error(f"{name} must have shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise error(f"{name} must be finite, got {shown(arr)}")
    if bound is not None and np.any(np.abs(arr) > bound):
        raise error(f"{name} must be within +-{bound:g}{_BOUND_WHY.get(bound, '')}, got {shown(arr)}")
    arr.setflags(write=False)
    return arr


def as_vector(x, name: str, n: int | None = None, per: str = "joint") -> np.ndarray:
    """``x`` as a finite 1-D float array (of length ``n`` if given; a scalar broadcasts to n).

    ``per`` names what each value belongs to in the length error ("one per joint")."""
    arr = _float_array(x, name, "numbers", InputError)
    if arr.ndim == 0 and n is not None:
        arr = np.full(n, float(arr))
    if arr.ndim != 1:
        raise InputError(f"{name} must be a 1-D array of values (one per {per}), got shape {arr.shape}")
    if n is not None and arr.shape[0] != n:
        count = f"{n} value" if n == 1 else f"{n} values"
        raise InputError(f"{name} must have {count} (one per {per}), got {arr.shape[0]}")
    if arr.shape[0] == 0:
        raise InputError(f"{name} must not be empty")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} must be finite, got {shown(arr)}")
    return arr


def joint_array(robot, q, name: str = "q") -> np.ndarray:
    """``q`` as a float array of shape (..., n), finite; InputError naming ``name`` otherwise."""
    arr = _float_array(q, name, f"an array of numbers of shape (..., {robot.dof})", InputError)
    if arr.ndim == 0 or arr.shape[-1] != robot.dof:
        raise InputError(f"{name} must have shape (..., {robot.dof}) for this {robot.dof}-joint "
                         f"robot, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} must be finite, got {_first_bad(arr)}")
    return arr


def point_array(p, name: str = "position") -> np.ndarray:
    """``p`` as a float array of shape (..., 3), finite."""
    arr = _float_array(p, name, "an array of numbers of shape (..., 3)", InputError)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise InputError(f"{name} must have shape (..., 3), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} must be finite, got {arr.tolist() if arr.size < 10 else 'NaN/inf'}")
    return arr


def readonly(a, dtype=float, copy: bool = True) -> np.ndarray:
    """``a`` as a read-only array: a float copy by default; ``copy=False`` freezes ``a`` itself
    (its dtype kept), for large results handed out once."""
    arr = np.array(a, dtype=dtype) if copy else np.asarray(a)
    if arr.flags.writeable:
        arr.setflags(write=False)
    return arr


def text(value, name: str, error: type[Exception] = InputError) -> str:
    """A name or title: a string without control or format characters other than tab and newline (no
    terminal escape codes, no carriage return, no bidi overrides), as it will be printed in terminals
    and reports."""
    import unicodedata

    if not isinstance(value, str):
        raise error(f"{name} must be a string, got {shown(value)}")
    if not value.isprintable():
        for ch in value:
            if ch not in "\t\n" and (unicodedata.category(ch)[0] == "C" or unicodedata.category(ch) in ("Zl", "Zp")):
                raise error(f"{name} must be printable text (no control characters such as "
                            f"{ch.encode('unicode_escape').decode('ascii')}), got {shown(value)}")
    return value


def printable(text: str) -> str:
    """``text`` with control and format characters (ESC, bidi overrides, ...) written as escapes, so
    that a name from a file cannot move the cursor or recolour the terminal. Newlines and tabs stay."""
    import unicodedata

    if text.isprintable():
        return text
    return "".join(ch if ch.isprintable() or ch in "\n\t" or unicodedata.category(ch) == "Zs"
                   else ch.encode("unicode_escape").decode("ascii") for ch in text)


# ------------------------------------------------------------------------------------------- limits
#: The most joints a robot may have. Real arms have 3 to 7, snake robots some dozens; a chain of
#: thousands is a mistake (and would make every per-state algorithm slow and large).
MAX_JOINTS = 200

#: Default of :func:`max_values`: samples x values per sample one request may ask for (8e7 bytes per array).
DEFAULT_MAX_VALUES = 10_000_000

LIMIT_ENV = "KINEDYN_MAX_VALUES"


def max_values() -> int:
    """The most samples x joints one trajectory, torque history or simulation may hold:
    ``$KINEDYN_MAX_VALUES`` if set (a whole number), else :data:`DEFAULT_MAX_VALUES`."""
    raw = os.environ.get(LIMIT_ENV)
    if raw is None or not raw.strip():
        return DEFAULT_MAX_VALUES
    try:
        value = float(raw) if raw.strip().isascii() else math.nan
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value >= 1 and value == int(value)):
        raise InputError(f"{LIMIT_ENV} must be a whole number >= 1 (such as 1e8), got {raw!r}")
    return int(value)


def check_work(samples: float, per_sample: int, what: str) -> int:
    """Refuse (WorkLimitError, before anything is allocated) ``samples`` samples of ``per_sample``
    values each when that is more than :func:`max_values`; return the sample count.

    ``what`` says what asked for them, e.g. ``"a 1e+07 s trajectory at dt = 0.01 s"``.
    """
    limit = max_values()
    total = samples * max(1, per_sample)
    if not total <= limit:  # also inf and nan
        count = (f"{samples:.3g}" if samples < 1e18 else
                 "more than 1e18" if math.isfinite(samples) else "infinitely many")
        gb = total * 8 / 1e9
        size = f" (about {gb:.3g} GB)" if math.isfinite(gb) and gb >= 0.1 else ""
        raise WorkLimitError(f"{what} asks for {count} samples x {per_sample} values{size}, more than the "
                             f"limit of {limit:.3g} values; use a larger step or a shorter time, or raise the "
                             f"limit with the environment variable {LIMIT_ENV} (docs/conventions.md, Limits)")
    return int(samples)
