"""The reader's robot file: its robot, gains, reference and start, read from TOML.

A robot file has four tables, each optional; a key left out takes the paper's value (Table I
for the robot and the gains, Sec. V's scenario for the reference and the start)::

    [robot]                 # SI units; any of m_a m_w I_a I_m I_w L d R
    m_a = 18.0
    R = 0.05

    [gains]                 # 1/s; any of k1 k2 k3 k4
    k1 = 3.0

    [reference]             # both or neither: numbers (a line, a circle) or expressions of t
    v_r = 1.0
    omega_r = "0.5 + 0.2*sin(t)"

    [start]                 # any of x y phi v omega x_r y_r phi_r t_final; mu, torque_limit
    phi = 0.5
    mu = 0.6

An expression is never evaluated as Python: ddmr.expressions parses it with a whitelist
grammar into a SymPy expression, so that v_r' and omega_r' are derived, not typed.  A bad file
raises RobotFileError, whose message is one line naming the file, the table, the key and what is
wrong.
"""
from __future__ import annotations

import dataclasses
import datetime
import difflib
import pathlib
import tomllib
import types

from .checks import real
from .expressions import ExpressionError, Reference, constant, not_finite, parse_expression
from .parameters import TABLE_I, RobotParameters
from .scenario import POSE0, REFERENCE_POSE0, T_FINAL, VELOCITY0
from .simulation import MAX_OUTPUT_POINTS, OUTPUT_STEP

__all__ = ["ROBOT_KEYS", "GAIN_KEYS", "REFERENCE_KEYS", "START_KEYS", "OPTIONAL_KEYS", "TABLES",
           "MAX_T_FINAL", "RobotFileError", "RobotFile", "read_robot_file", "robot_from_tables"]

GAIN_KEYS = ("k1", "k2", "k3", "k4")
ROBOT_KEYS = tuple(name for name in TABLE_I.as_dict() if name not in GAIN_KEYS)
REFERENCE_KEYS = ("v_r", "omega_r")
#: The start's keys, with the paper's values (Sec. V as ddmr.scenario reads it, erratum E44).
START_KEYS = dict(zip(("x", "y", "phi", "v", "omega", "x_r", "y_r", "phi_r", "t_final"),
                      (*POSE0, *VELOCITY0, *REFERENCE_POSE0, T_FINAL)))
#: Keys of [start] with no default: what the verdicts compare against when they are given.
OPTIONAL_KEYS = ("mu", "torque_limit")
TABLES = {"robot": ROBOT_KEYS, "gains": GAIN_KEYS, "reference": REFERENCE_KEYS,
          "start": (*START_KEYS, *OPTIONAL_KEYS)}
_UNITS = {"x": "m", "y": "m", "phi": "rad", "v": "m/s", "omega": "rad/s", "x_r": "m",
          "y_r": "m", "phi_r": "rad", "t_final": "s", "mu": "1", "torque_limit": "N m",
          "v_r": "m/s", "omega_r": "rad/s"}
#: The longest run (s): what ddmr.simulation's output grid holds at its step.
MAX_T_FINAL = (MAX_OUTPUT_POINTS - 1) * OUTPUT_STEP

class RobotFileError(ValueError):
    """A robot file that cannot be used: one line naming the file, the table, the key and what is
    wrong (raised by read_robot_file() and robot_from_tables())."""


# --- the file ------------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class RobotFile:
    """What a robot file says, every value checked, with the paper's values where it says nothing.

    Attributes
    ----------
    name : str
        The file's name as given (messages and the report name it).
    params : RobotParameters
        The robot and the gains.
    reference : Reference
        The reference (Sec. V's when the file has no [reference]).
    start : mapping
        START_KEYS' values (floats), each the file's or the paper's.
    mu, torque_limit : float or None
        The floor's friction coefficient and the wheels' torque limit (N m), if given.
    given : frozenset of str
        The keys the file gave, as "table.key".

    Examples
    --------
    >>> robot = robot_from_tables({"robot": {"m_a": 20}, "start": {"mu": 0.5}})
    >>> robot.params.m_a, robot.source("robot", "m_a"), robot.source("robot", "R"), robot.mu
    (20.0, 'file', 'Table I', 0.5)
    >>> robot.is_paper, robot_from_tables({}).is_paper
    (False, True)
    """

    name: str
    params: RobotParameters
    reference: Reference
    start: types.MappingProxyType
    mu: float | None
    torque_limit: float | None
    given: frozenset

    def source(self, table, key):
        """Where a value came from: "file", or "Table I" ([robot], [gains]) or "Sec. V"."""
        if f"{table}.{key}" in self.given:
            return "file"
        return "Table I" if table in ("robot", "gains") else "Sec. V"

    @property
    def is_paper(self):
        """Whether robot, gains, reference and start are all the paper's (by value)."""
        return (self.params == TABLE_I and self.reference.is_paper
                and dict(self.start) == START_KEYS)

    @staticmethod
    def unit(key):
        """The unit of a key of [reference] or [start] (of [robot], [gains]: RobotParameters')."""
        return _UNITS[key] if key in _UNITS else RobotParameters.unit(key)


def read_robot_file(path):
    """Read and check a robot file (TOML).

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    RobotFile

    Raises
    ------
    RobotFileError
        One line naming the file, the table and the key, and what is wrong: a file that cannot
        be read or is not TOML (with its line), an unknown table or key (with the closest valid
        one), a key in the wrong table, a value of the wrong type, not finite or out of its
        range, an expression the grammar refuses, or a reference not finite on [0, t_final].

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "robot.toml"
    >>> _ = path.write_text("[robot]\\nm_a = 18.0\\n\\n[gains]\\nk1 = 3\\n")
    >>> robot = read_robot_file(path)
    >>> robot.params.m_a, robot.params.k1, sorted(robot.given)
    (18.0, 3.0, ['gains.k1', 'robot.m_a'])
    >>> _ = path.write_text("[robot]\\nma = 18.0\\n")
    >>> read_robot_file(path)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ddmr.robot_file.RobotFileError: .../robot.toml: [robot] ma: unknown key; did you mean m_a?
    """
    path = pathlib.Path(path)
    try:
        with open(path, "rb") as file:
            tables = tomllib.load(file)
    except tomllib.TOMLDecodeError as error:
        raise RobotFileError(f"{path}: not a TOML file: {error}") from None
    except UnicodeDecodeError as error:
        raise RobotFileError(f"{path}: not a TOML file: not UTF-8 text (byte {error.start})") \
            from None
    except OSError as error:
        raise RobotFileError(f"{path}: cannot be read: {error.strerror or error}") from None
    return robot_from_tables(tables, str(path))


def robot_from_tables(tables, name="<robot file>"):
    """A RobotFile from a robot file's tables, as tomllib reads them (a dict of dicts).

    Parameters
    ----------
    tables : dict
        {"robot": {...}, "gains": {...}, "reference": {...}, "start": {...}}, each optional.
    name : str, optional
        What messages call the file.

    Returns
    -------
    RobotFile

    Raises
    ------
    RobotFileError
        As read_robot_file().
    """
    def fail(where, what):
        raise RobotFileError(f"{name}: {where}: {what}")

    for table, body in tables.items():
        if table not in TABLES:
            home = _table_of(table)
            if home:
                fail(table, f"outside any table; it belongs in [{home}]")
            if not isinstance(body, dict):
                fail(table, f"a key outside any table (the tables: "
                            f"{', '.join(f'[{name}]' for name in TABLES)})")
            fail(f"[{table}]", f"unknown table{_closest(table, TABLES, '[{}]')}")
        if not isinstance(body, dict):
            fail(f"[{table}]", f"must be a table ([{table}] on a line of its own), got "
                               f"{_kind(body)}")
        for key in body:
            if key not in TABLES[table]:
                home = _table_of(key)
                if home:
                    fail(f"[{table}] {key}", f"belongs in [{home}], not [{table}]")
                fail(f"[{table}] {key}", f"unknown key{_closest(key, TABLES[table])}")

    def number(table, key, low=None, strict=True):
        value = tables[table][key]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            fail(f"[{table}] {key}", f"must be a number, got {_kind(value)}")
        try:
            return real(key, value, low=low, strict=strict)
        except ValueError as error:
            fail(f"[{table}] {key}", _without_name(error, key))

    given = frozenset(f"{table}.{key}" for table, body in tables.items() for key in body)
    fields = {key: number(table, key) for table in ("robot", "gains")
              for key in tables.get(table, {})}
    try:
        params = dataclasses.replace(TABLE_I, **fields)
    except ValueError as error:
        key = str(error).split()[0]
        if key in fields:
            fail(f"[{'gains' if key in GAIN_KEYS else 'robot'}] {key}", _without_name(error, key))
        fail("[robot]", str(error))

    start = dict(START_KEYS)
    for key in tables.get("start", {}):
        if key in START_KEYS:
            start[key] = number("start", key, low=0.0 if key == "t_final" else None)
    if start["t_final"] > MAX_T_FINAL:
        fail("[start] t_final", f"must be at most {MAX_T_FINAL:g} s, got {start['t_final']!r}")
    optional = {key: number("start", key, low=0.0) if key in tables.get("start", {}) else None
                for key in OPTIONAL_KEYS}
    reference = _reference(tables.get("reference", {}), start["t_final"], fail)
    return RobotFile(name, params, reference, types.MappingProxyType(start), optional["mu"],
                     optional["torque_limit"], given)


def _reference(table, t_final, fail):
    if not table:
        return Reference.paper()
    for key in REFERENCE_KEYS:
        if key not in table:
            fail(f"[reference] {key}", "missing: give both v_r and omega_r (numbers or "
                                       "expressions of t), or no [reference] for Sec. V's")
    expressions = {}
    for key in REFERENCE_KEYS:
        value = table[key]
        if isinstance(value, bool) or not isinstance(value, (int, float, str)):
            fail(f"[reference] {key}", f"must be a number or an expression of t in quotes, got "
                                       f"{_kind(value)}")
        try:
            if isinstance(value, str):
                expressions[key] = parse_expression(value)
            else:
                expressions[key] = constant(real(key, value, low=None))
        except (ExpressionError, ValueError) as error:
            fail(f"[reference] {key}", _without_name(error, key))
        problem = not_finite(expressions[key], t_final)
        if problem:
            fail(f"[reference] {key}", f"{problem}, inside [0, t_final = {t_final:g} s]")
    return Reference.from_expressions(expressions["v_r"], expressions["omega_r"])


def _table_of(key):
    """The table a key belongs in, or None."""
    return next((table for table, keys in TABLES.items() if key in keys), None)


def _closest(key, valid, form="{}"):
    match = difflib.get_close_matches(key, list(valid), n=1, cutoff=0.6)
    if match:
        return f"; did you mean {form.format(match[0])}?"
    return f" (valid: {', '.join(form.format(k) for k in valid)})"


def _kind(value):
    """What a TOML value is, for a message."""
    if isinstance(value, bool):
        return f"{str(value).lower()} (a boolean)"
    if isinstance(value, str):
        return f"the string {value!r}"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list):
        return "an array"
    if isinstance(value, (datetime.date, datetime.time)):
        return f"the date or time {value.isoformat()}"
    return "a number" if isinstance(value, (int, float)) else repr(value)


def _without_name(error, key):
    """A check's message without the name it starts with ("m_a must be > 0, got -1" -> "must
    be > 0, got -1")."""
    text = str(error)
    return text[len(key) + 1:] if text.startswith(f"{key} ") else text
