"""Motor and gearbox catalogues (CSV) and the ``[sizing]`` table of a study file.

Motor catalogue, a public contract (docs/sizing.md)::

    name,rated_torque,peak_torque,rated_speed,no_load_speed,rotor_inertia,mass
    M40,0.1,0.35,300,420,1.2e-5,0.35

SI units: N m, N m, rad/s, rad/s, kg m^2, kg. Optional columns: ``price``, ``torque_constant``
(N m/A), ``resistance`` (ohm, winding), ``max_ratio``, ``max_speed`` (rad/s), ``friction_torque``
(N m) and ``viscous_friction`` (N m s/rad) of the motor itself, and ``curve``, the intermittent
torque-speed limit as ``speed:torque`` pairs separated by spaces (``0:0.35 300:0.3 420:0``). Any
other column is kept as text and shown beside the motor. Lines that start with ``#`` are comments;
an empty cell of an optional column means "not given".

Gearbox catalogue: ``name,ratio,efficiency,max_torque,inertia,mass`` (-, 0..1, N m at the output,
kg m^2 at the input, kg), optional ``price``, others kept.

Screw catalogue: ``name,diameter,lead,root_diameter`` (m: nominal diameter, lead per revolution, root
diameter), optional ``efficiency`` or ``friction`` (coefficient mu; one of the two, default efficiency 0.9),
``inertia_per_length`` (kg m^2/m), ``mass_per_length`` (kg/m), ``max_length`` (m), ``load_rating`` (N, the
dynamic axial load rating C_a), ``price``, others kept.

Every error is a :class:`CatalogError` of one line naming the file, the row and the column.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError

__all__ = ["CatalogError", "EXAMPLE_GEARBOXES", "EXAMPLE_MOTORS", "EXAMPLE_SCREWS", "SizingSpec", "example_path",
           "read_gearboxes", "read_motors", "read_screws", "sizing_spec"]

MOTOR_COLUMNS = ("name", "rated_torque", "peak_torque", "rated_speed", "no_load_speed", "rotor_inertia", "mass")
MOTOR_OPTIONAL = ("price", "torque_constant", "resistance", "max_ratio", "max_speed", "friction_torque",
                  "viscous_friction", "curve")
GEARBOX_COLUMNS = ("name", "ratio", "efficiency", "max_torque", "inertia", "mass")
GEARBOX_OPTIONAL = ("price",)
SCREW_COLUMNS = ("name", "diameter", "lead", "root_diameter")
SCREW_OPTIONAL = ("efficiency", "friction", "inertia_per_length", "mass_per_length", "max_length", "load_rating",
                  "price")
_ZERO_OK = {"rotor_inertia", "mass", "price", "resistance", "friction_torque", "viscous_friction", "inertia",
            "friction", "inertia_per_length", "mass_per_length"}

EXAMPLE_MOTORS = "motors_example.csv"
EXAMPLE_GEARBOXES = "gearboxes_example.csv"
EXAMPLE_SCREWS = "screws_example.csv"


class CatalogError(InputError):
    """A catalogue file that cannot be read; the message names the file, row and column."""


def example_path(name: str) -> Path:
    """Path of a catalogue shipped with kinedyn (``EXAMPLE_MOTORS`` or ``EXAMPLE_GEARBOXES``)."""
    from importlib.resources import files

    return Path(str(files("kinedyn") / "data" / name))


def _rows(path, required, optional):
    """(line number, {column: text}) per data row, after checking the header."""
    path = Path(path)
    label = str(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise CatalogError(f"{label}: file not found") from None
    except UnicodeDecodeError:
        raise CatalogError(f"{label}: not a text (UTF-8) CSV file") from None
    lines = [(i, line) for i, line in enumerate(text.splitlines(), 1)
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise CatalogError(f"{label}: empty file: expected a header line {','.join(required)}")
    reader = csv.reader(io.StringIO("\n".join(line for _, line in lines)))
    records = list(reader)
    header = [h.strip() for h in records[0]]
    hline = lines[0][0]
    for col in required:
        if col not in header:
            raise CatalogError(f"{label}: line {hline} (header): missing column '{col}' (required: "
                               f"{','.join(required)})")
    seen = set()
    for h in header:
        if not h:
            raise CatalogError(f"{label}: line {hline} (header): an empty column name")
        if h in seen:
            raise CatalogError(f"{label}: line {hline} (header): column '{h}' appears twice")
        seen.add(h)
    if len(records) == 1:
        raise CatalogError(f"{label}: no rows after the header")
    out = []
    for row_no, ((lineno, _), rec) in enumerate(zip(lines[1:], records[1:], strict=True), 1):
        where = f"{label}: row {row_no} (line {lineno})"
        if len(rec) != len(header):
            raise CatalogError(f"{where}: {len(rec)} cells, the header has {len(header)} columns")
        out.append((where, {h: c.strip() for h, c in zip(header, rec, strict=True)}))
    return label, header, out


def _num(where, col, text, optional=False):
    if text == "":
        if optional:
            return None
        raise CatalogError(f"{where}, column {col}: empty cell")
    try:
        x = float(text)
    except ValueError:
        raise CatalogError(f"{where}, column {col}: not a number: {text!r}") from None
    if not math.isfinite(x):
        raise CatalogError(f"{where}, column {col}: must be finite, got {text!r}")
    if x < 0 or (x == 0 and col not in _ZERO_OK):
        raise CatalogError(f"{where}, column {col}: must be {'>= 0' if col in _ZERO_OK else '> 0'}, got {text}")
    return x


def _curve(where, text):
    if text == "":
        return None
    pts = []
    for item in text.split():
        try:
            w, t = item.split(":")
            pts.append((float(w), float(t)))
        except ValueError:
            raise CatalogError(f"{where}, column curve: expected speed:torque pairs such as '0:0.3 400:0', "
                               f"got {item!r}") from None
    return tuple(pts)


def _names(where, name, seen):
    if not name:
        raise CatalogError(f"{where}, column name: empty name")
    if name in seen:
        raise CatalogError(f"{where}, column name: duplicate name {name!r} (first in {seen[name]})")
    seen[name] = where.split(": ", 1)[1]


def read_motors(path) -> tuple:
    """The motors of a catalogue CSV, in file order (see the module docstring for the columns).

    Returns
    -------
    tuple of :class:`kinedyn.sizing.Motor`
    """
    from ..sizing.drive import Motor

    label, header, rows = _rows(path, MOTOR_COLUMNS, MOTOR_OPTIONAL)
    extra_cols = [h for h in header if h not in MOTOR_COLUMNS + MOTOR_OPTIONAL]
    seen: dict = {}
    motors = []
    for where, r in rows:
        _names(where, r["name"], seen)
        kw = {c: _num(where, c, r[c]) for c in MOTOR_COLUMNS[1:]}
        for c in MOTOR_OPTIONAL[:-1]:
            if c in r:
                v = _num(where, c, r[c], optional=True)
                if v is not None:
                    kw[c] = v
        if "curve" in r:
            kw["curve"] = _curve(where, r["curve"])
        kw["extra"] = tuple((c, r[c]) for c in extra_cols)
        try:
            motors.append(Motor(name=r["name"], **kw))
        except InputError as exc:
            msg = str(exc).split(": ", 1)[-1]
            col = next((c for c in MOTOR_COLUMNS + MOTOR_OPTIONAL if msg.startswith(c)), "?")
            raise CatalogError(f"{where}, column {col}: {msg}") from None
    return tuple(motors)


def read_gearboxes(path) -> tuple:
    """The gearboxes of a catalogue CSV, in file order.

    Returns
    -------
    tuple of :class:`kinedyn.sizing.Gearbox`
    """
    from ..sizing.drive import Gearbox

    label, header, rows = _rows(path, GEARBOX_COLUMNS, GEARBOX_OPTIONAL)
    extra_cols = [h for h in header if h not in GEARBOX_COLUMNS + GEARBOX_OPTIONAL]
    seen: dict = {}
    out = []
    for where, r in rows:
        _names(where, r["name"], seen)
        kw = {c: _num(where, c, r[c]) for c in GEARBOX_COLUMNS[1:]}
        if kw["efficiency"] > 1:
            raise CatalogError(f"{where}, column efficiency: must be in (0, 1], got {r['efficiency']}")
        if "price" in r:
            kw["price"] = _num(where, "price", r["price"], optional=True)
        out.append(Gearbox(name=r["name"], extra=tuple((c, r[c]) for c in extra_cols), **kw))
    return tuple(out)


def read_screws(path) -> tuple:
    """The screws of a catalogue CSV, in file order (see the module docstring for the columns).

    Returns
    -------
    tuple of :class:`kinedyn.sizing.transmission.Screw`
    """
    from ..sizing.transmission import Screw

    label, header, rows = _rows(path, SCREW_COLUMNS, SCREW_OPTIONAL)
    extra_cols = [h for h in header if h not in SCREW_COLUMNS + SCREW_OPTIONAL]
    seen: dict = {}
    out = []
    for where, r in rows:
        _names(where, r["name"], seen)
        kw = {c: _num(where, c, r[c]) for c in SCREW_COLUMNS[1:]}
        for c in SCREW_OPTIONAL:
            if c in r:
                v = _num(where, c, r[c], optional=True)
                if v is not None:
                    kw[c] = v
        if "efficiency" in kw and "friction" in kw:
            raise CatalogError(f"{where}, column friction: give efficiency or friction, not both")
        try:
            out.append(Screw(name=r["name"], extra=tuple((c, r[c]) for c in extra_cols), **kw))
        except InputError as exc:
            msg = str(exc).removeprefix("transmission ")
            col = next((c for c in SCREW_COLUMNS + SCREW_OPTIONAL if msg.startswith(c + " ")), "?")
            raise CatalogError(f"{where}, column {col}: {msg}") from None
    return tuple(out)


# --- the [sizing] table of a study file ---------------------------------------------------------------

SIZING_KEYS = ("catalog", "gearboxes", "ratios", "efficiency", "gear_inertia", "safety", "objective", "dwell",
               "max_ratio", "inertia_ratio_limit", "payload", "fastest", "transmission")
TRANSMISSION_KEYS = ("joint", "lead", "radius", "efficiency", "inertia", "friction", "diameter", "root_diameter",
                     "length", "fixity", "load_rating", "min_life", "speed_factor", "buckling_factor", "screws")
_SCREW_DATA = ("efficiency", "inertia", "friction", "diameter", "root_diameter", "load_rating")


@dataclass(frozen=True)
class SizingSpec:
    """What a study's ``[sizing]`` table asks for (paths resolved from the study file's folder).

    Schema::

        [sizing]
        catalog = "motors.csv"        # motor catalogue (default: none, the requirements only)
        gearboxes = "gears.csv"       # or ratios = [5, 10, 20, 50, 100], or neither: continuous
        efficiency = 0.9              # of the gearbox, with ratios or continuous (default 0.9)
        gear_inertia = 0.0            # kg m^2 at the gearbox input, with ratios or continuous
        safety = 1.5                  # factor on every torque need (default 1)
        objective = "mass"            # "mass" | "price" | "margin"
        dwell = [0.5]                 # s, the hold after each motion (one number: after every one)
        max_ratio = 200               # upper end of continuous ratios
        inertia_ratio_limit = 10      # load-to-rotor inertia ratio above which a drive is flagged
        payload = [0.0, 2.0, 0.25]    # kg: start, stop, step of the payload search
        fastest = true                # also find the shortest duration the chosen drives can do

        [[sizing.transmission]]       # what turns a prismatic joint's motor, one table per slider
        joint = 3                     # 1-based, a prismatic joint
        lead = 0.02                   # m per revolution of a ball or lead screw; or radius = 0.015 (m) of a
                                      # belt pulley or rack pinion
        efficiency = 0.9              # of the screw (pulley, pinion), default 0.9; or friction = 0.1 (mu,
                                      # with diameter)
        inertia = 2.0e-5              # kg m^2 of the screw shaft (pulley, pinion) about its axis, default 0
        diameter = 0.016              # a screw's limits (docs/sizing.md): nominal and root diameter (m),
        root_diameter = 0.0135        # unsupported length (m), end fixity, dynamic load rating (N),
        length = 1.0                  # the L10 life asked (h), the shares of the critical speed and
        fixity = "fixed-supported"    # of the Euler load allowed (0.8, 0.5)
        load_rating = 7500
        # or screws = "screws.csv" (a screw catalogue, "example": the shipped one) with length and fixity

    ``transmissions`` holds them as (joint, :class:`kinedyn.sizing.Transmission`) pairs, joint 1-based;
    ``screws`` the screw catalogues as (joint, path, mount) with mount a dict of
    :data:`kinedyn.sizing.transmission.MOUNT_KEYS`.
    """

    catalog: Path | None = None
    gearboxes: Path | None = None
    ratios: tuple | None = None
    efficiency: float = 0.9
    gear_inertia: float = 0.0
    safety: float = 1.0
    objective: str = "mass"
    dwell: tuple | float = 0.0
    max_ratio: float = 200.0
    inertia_ratio_limit: float = 10.0
    payload: tuple | None = None
    fastest: bool = False
    transmissions: tuple = ()
    screws: tuple = ()

    def transmission_list(self, n: int, source="") -> tuple | None:
        """The transmissions as one entry per joint of an ``n``-joint arm (None where none), or None when
        there are none; a joint number past the arm is an InputError naming ``source``."""
        if not self.transmissions:
            return None
        out = [None] * n
        for j, t in self.transmissions:
            if not 1 <= j <= n:
                raise InputError(f"{source}{': ' if source else ''}transmission: joint {j}: the arm has joints "
                                 f"1 to {n}")
            out[j - 1] = t
        return tuple(out)

    def screw_catalogs(self, n: int, source="") -> dict:
        """The screw catalogues as {joint (0-based): the catalogue's screws mounted as the study says}
        (:func:`kinedyn.sizing.transmission.mounted`); a joint number past the arm is an InputError."""
        from ..sizing.transmission import mounted

        out = {}
        for j, path, mount in self.screws:
            if not 1 <= j <= n:
                raise InputError(f"{source}{': ' if source else ''}transmission: joint {j}: the arm has joints "
                                 f"1 to {n}")
            out[j - 1] = mounted(read_screws(path), mount)
        return out


#: The values a sizing option may take, (lowest, highest), both included: beyond them the sizing's
#: sums overflow or its numbers mean a unit mistake (an efficiency of 1e-300, a gear ratio of 1e300).
SIZING_RANGES = {"efficiency": (0.01, 1.0), "gear_inertia": (0.0, 1e12), "safety": (1e-3, 1e3),
                 "max_ratio": (1e-3, 1e6), "inertia_ratio_limit": (1e-6, 1e12), "ratios": (1e-3, 1e6),
                 "dwell": (0.0, 1e9)}


def in_range(key, v) -> bool:
    """Whether ``v`` is a number within ``SIZING_RANGES[key]``."""
    from .config import _is_number

    lo, hi = SIZING_RANGES[key]
    return _is_number(v) and math.isfinite(v) and lo <= v <= hi


def range_text(key) -> str:
    lo, hi = SIZING_RANGES[key]
    return f"from {lo:g} to {hi:g}"


def sizing_spec(ctx, table: dict, folder, motions: int) -> SizingSpec:
    """Parse a study's ``[sizing]`` table (``ctx`` is the study reader's error context)."""
    from .config import _check_keys, _choice, _is_number, _show

    where = "sizing"
    if not isinstance(table, dict):
        ctx.fail(None, f"sizing must be a table, got {_show(table)}")
    _check_keys(ctx, table, SIZING_KEYS, where)
    kw: dict = {}
    for key in ("catalog", "gearboxes"):
        if key in table:
            v = table[key]
            if not isinstance(v, str) or not v:
                ctx.fail(where, f"{key} must be a file name, got {_show(v)}")
            p = Path(v)
            kw[key] = p if p.is_absolute() else Path(folder) / p
    if "ratios" in table:
        if "gearboxes" in table:
            ctx.fail(where, "give ratios or gearboxes, not both")
        v = table["ratios"]
        if not isinstance(v, list) or not v or not all(in_range("ratios", x) for x in v):
            ctx.fail(where, f"ratios must be a list of numbers {range_text('ratios')}, got {_show(v)}")
        kw["ratios"] = tuple(float(x) for x in v)

    for key in ("efficiency", "gear_inertia", "safety", "max_ratio", "inertia_ratio_limit"):
        if key in table:
            if not in_range(key, table[key]):
                ctx.fail(where, f"{key} must be a number {range_text(key)}, got {_show(table[key])}")
            kw[key] = float(table[key])
    if "objective" in table:
        kw["objective"] = _choice(ctx, table, "objective", where, ("mass", "price", "margin"), "mass")
    if "dwell" in table:
        v = table["dwell"]
        if in_range("dwell", v):
            kw["dwell"] = float(v)
        elif isinstance(v, list) and len(v) == motions and all(in_range("dwell", x) for x in v):
            kw["dwell"] = tuple(float(x) for x in v)
        else:
            ctx.fail(where, f"dwell must be a number >= 0 s or a list of {motions} (one per motion), each at "
                            f"most 1e+09 s, got {_show(v)}")
    if "payload" in table:
        v = table["payload"]
        ok = isinstance(v, list) and len(v) == 3 and all(_is_number(x) and math.isfinite(x) for x in v)
        if not ok or v[0] < 0 or v[1] <= v[0] or v[2] <= 0:
            ctx.fail(where, f"payload must be [start, stop, step] in kg with 0 <= start < stop and step > 0, "
                            f"got {_show(v)}")
        kw["payload"] = tuple(float(x) for x in v)
    if "fastest" in table:
        if not isinstance(table["fastest"], bool):
            ctx.fail(where, f"fastest must be true or false, got {_show(table['fastest'])}")
        kw["fastest"] = table["fastest"]
    if "transmission" in table:
        kw["transmissions"], kw["screws"] = _transmissions(ctx, table["transmission"], folder)
    return SizingSpec(**kw)


def _transmissions(ctx, items, folder=".") -> tuple:
    """``[[sizing.transmission]]`` tables as (joint, Transmission) pairs and (joint, path, mount) screw
    catalogues, joint 1-based."""
    from ..sizing.transmission import Transmission
    from .config import _check_keys, _is_number, _show

    if isinstance(items, dict):
        items = [items]
    if not isinstance(items, list) or not all(isinstance(t, dict) for t in items):
        ctx.fail("sizing", f"transmission must be tables ([[sizing.transmission]]), got {_show(items)}")
    out, cats, seen = [], [], set()
    for k, t in enumerate(items, 1):
        where = f"sizing.transmission {k}"
        _check_keys(ctx, t, TRANSMISSION_KEYS, where)
        j = t.get("joint")
        if not (isinstance(j, int) and not isinstance(j, bool) and j >= 1):
            ctx.fail(where, f"joint must be a joint number from 1, got {_show(j)}")
        if j in seen:
            ctx.fail(where, f"joint {j} has two transmissions")
        seen.add(j)
        for key in ("length", "min_life", "speed_factor", "buckling_factor", "load_rating", "diameter",
                    "root_diameter", "friction"):
            if key in t and not _is_number(t[key]):
                ctx.fail(where, f"{key} must be a number, got {_show(t[key])}")
        if "fixity" in t and not isinstance(t["fixity"], str):
            ctx.fail(where, f"fixity must be a text such as \"fixed-supported\", got {_show(t['fixity'])}")
        if "screws" in t:
            v = t["screws"]
            if not isinstance(v, str) or not v:
                ctx.fail(where, f"screws must be a screw catalogue's file name (or \"example\"), got {_show(v)}")
            clash = [key for key in ("lead", "radius", *_SCREW_DATA) if key in t]
            if clash:
                ctx.fail(where, f"{clash[0]} comes from the screw catalogue (screws = ...): give only joint, length, "
                                "fixity, min_life, speed_factor, buckling_factor")
            if "length" not in t:
                ctx.fail(where, "screws needs length (m, the screw's unsupported length between its bearings)")
            from ..sizing.transmission import MOUNT_KEYS

            mount = {key: t[key] for key in MOUNT_KEYS if key in t}
            try:  # the mount checked once on a made-up screw, so that a bad one is said here
                Transmission(lead=0.01, **mount)
            except InputError as exc:
                ctx.fail(where, str(exc).removeprefix("transmission "))
            if v == "example":
                path = example_path(EXAMPLE_SCREWS)
            else:
                path = Path(v) if Path(v).is_absolute() else Path(folder) / v
            cats.append((j, path, mount))
            continue
        if ("lead" in t) == ("radius" in t):
            ctx.fail(where, "give lead (m per revolution of a screw) or radius (m, of a belt pulley or rack pinion), "
                            "one of the two")
        for key in ("lead", "radius", "efficiency", "inertia"):
            if key in t and not _is_number(t[key]):
                ctx.fail(where, f"{key} must be a number, got {_show(t[key])}")
        try:
            out.append((j, Transmission(**{key: t[key] if key == "fixity" else float(t[key])
                                            for key in TRANSMISSION_KEYS[1:] if key in t})))
        except InputError as exc:
            ctx.fail(where, str(exc).removeprefix("transmission "))
    return tuple(out), tuple(cats)
