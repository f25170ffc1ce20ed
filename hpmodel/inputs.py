"""What enters hpmodel: the arguments of its public functions, numbers typed by a person, CSV and TOML files.

Everything is checked at the boundary, once, and refused with the package's own error naming the
argument (and the file and line) and what is valid, before any work: never an internal ``TypeError``,
``AttributeError`` or ``KeyError`` from deep inside, never a value silently altered.

* :func:`number`, :func:`integer`, :func:`flag`, :func:`numbers`, :func:`choice`, :func:`instance`,
  :func:`mapping`: an argument of the type and range a function needs (a string is not a number, a
  boolean is neither a number nor an integer, a flag is a boolean only).
* :func:`parse_number`, :func:`parse_integer`: text a person typed (``--duration``, ``--set``, a CSV
  cell): decimal digits with an optional point, sign and exponent, or ``inf``/``nan`` for the range
  checks to refuse by name. Python's ``float()`` is not strict enough: it reads ``"1_5"`` as 15,
  ``" 3 "`` as 3 and other scripts' digits as numbers.
* :func:`read_csv`: a CSV file as spreadsheets export it: UTF-8 with or without a byte-order mark (or
  UTF-16 with one), comma, semicolon or tab delimited, CRLF or LF line ends, spaces after the
  delimiters; a repeated or unknown column, a row with a missing or an extra field, an empty cell, a
  decimal comma or another encoding is refused naming the file, the line and the real problem.
* :func:`read_toml`: a TOML file, UTF-8 with or without a byte-order mark; a syntax error names the
  file and its line (TOML's own number syntax holds: there ``1_000`` is 1000 by the specification).
"""

from __future__ import annotations

import codecs
import csv
import io
import math
import numbers as _numbers
import re
import tomllib
from collections.abc import Collection
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

import numpy as np

if TYPE_CHECKING:  # inputs is imported by the modules these come from
    from hpmodel.circuit import Circuit
    from hpmodel.params import Parameters
    from hpmodel.valves import Valve

_T = TypeVar("_T")

__all__ = [
    "choice",
    "DELIMITERS",
    "flag",
    "InputError",
    "instance",
    "integer",
    "INTEGER",
    "mapping",
    "model_arguments",
    "number",
    "NUMBER",
    "numbers",
    "parameters",
    "parse_integer",
    "parse_number",
    "read_csv",
    "read_toml",
]


class InputError(ValueError):
    """An argument, a typed number or a file that cannot be taken as it is."""


def _kind(value) -> str:
    return f"{value!r} ({type(value).__name__})"


def _range(low: float, high: float, low_open: bool, high_open: bool) -> str:
    opening = "(" if low_open or math.isinf(low) else "["
    closing = ")" if high_open or math.isinf(high) else "]"
    return f"{opening}{low:g}, {high:g}{closing}"


def number(
    value: object,
    what: str,
    error: type[Exception] = InputError,
    low: float = -math.inf,
    high: float = math.inf,
    low_open: bool = False,
    high_open: bool = False,
    unit: str = "",
) -> float:
    """``value`` as a finite float within ``[low, high]`` (open ends with ``low_open``, ``high_open``).
    Integers and floats (also NumPy's) are numbers; a boolean, a string (even ``"3"``) or None is not."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, _numbers.Real):
        raise error(f"{what} must be a number{f' [{unit}]' if unit else ''}, got {_kind(value)}")
    value = float(value)
    inside = (value > low if low_open else value >= low) and (value < high if high_open else value <= high)
    if not math.isfinite(value) and math.isinf(low) and math.isinf(high):
        raise error(f"{what} = {value!r}{f' {unit}' if unit else ''} is not finite: give a number")
    if not (math.isfinite(value) and inside):
        raise error(
            f"{what} = {value!r}{f' {unit}' if unit else ''} is out of range: valid range is "
            f"{_range(low, high, low_open, high_open)}"
        )
    return value


def integer(
    value: object, what: str, error: type[Exception] = InputError, low: int = -(2**63), high: int = 2**63 - 1
) -> int:
    """``value`` as an int within ``[low, high]``; a float (even ``2.0``), a boolean or a string is refused."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, _numbers.Integral):
        raise error(f"{what} must be a whole number (int), got {_kind(value)}")
    if not low <= int(value) <= high:
        raise error(f"{what} = {int(value)} is out of range: valid range is [{low}, {high}]")
    return int(value)


def flag(value: object, what: str, error: type[Exception] = InputError) -> bool:
    """``value`` as a flag: True or False only (``"no"``, 0 or None are refused: ``"no"`` would be true)."""
    if not isinstance(value, (bool, np.bool_)):
        raise error(f"{what} must be True or False, got {_kind(value)}")
    return bool(value)


def numbers(
    values: object,
    what: str,
    error: type[Exception] = InputError,
    low: float = -math.inf,
    high: float = math.inf,
    low_open: bool = False,
    high_open: bool = False,
    unit: str = "",
    scalar: bool = False,
) -> np.ndarray:
    """``values`` (a list, tuple or array of numbers; with ``scalar`` also one number) as a 1-D float array,
    each finite and within the range of :func:`number`; a string, a mapping or an empty sequence is refused."""
    if isinstance(values, _numbers.Real) and not isinstance(values, (bool, np.bool_)) and scalar:
        values = [values]
    if isinstance(values, (str, bytes, dict)) or not isinstance(values, (list, tuple, np.ndarray, range)):
        raise error(f"{what} must be a sequence of numbers{f' [{unit}]' if unit else ''}, got {_kind(values)}")
    array = np.asarray(values)
    if array.ndim != 1 or array.size == 0:
        raise error(f"{what} must be a non-empty 1-D sequence of numbers, got shape {array.shape}")
    if array.dtype == bool or not np.issubdtype(array.dtype, np.number):
        bad = next((v for v in values if isinstance(v, (bool, np.bool_)) or not isinstance(v, _numbers.Real)), None)
        raise error(f"{what} must hold numbers only, got {_kind(bad)}")
    array = array.astype(float)
    outside = (
        ~np.isfinite(array)
        | ((array <= low) if low_open else (array < low))
        | ((array >= high) if high_open else (array > high))
    )
    if outside.any():
        number(float(array[np.argmax(outside)]), what, error, low, high, low_open, high_open, unit)
    return array


def choice(value: object, what: str, valid: Collection[str], error: type[Exception] = InputError) -> str:
    """``value``, one of ``valid`` (compared exactly)."""
    if not isinstance(value, str) or value not in valid:
        raise error(f"unknown {what} {value!r}; valid: {', '.join(map(str, valid))}")
    return value


def instance(
    value: _T, what: str, kind: type | tuple[type, ...], error: type[Exception] = InputError, hint: str = ""
) -> _T:
    """``value`` if it is a ``kind`` (a class or a tuple of classes), else refused naming what it is."""
    if not isinstance(value, kind):
        names = " or ".join(k.__name__ for k in (kind if isinstance(kind, tuple) else (kind,)))
        article = "an" if names[0] in "AEIOU" else "a"
        raise error(f"{what} must be {article} {names}{f' ({hint})' if hint else ''}, got {_kind(value)}")
    return value


def mapping(value: object, what: str, error: type[Exception] = InputError) -> dict:
    """``value`` as a dict with string keys (``{"group.field": value}``)."""
    if not isinstance(value, dict) or not all(isinstance(k, str) for k in value):
        raise error(f"{what} must be a dict of names to values, got {_kind(value)}")
    return value


def model_arguments(
    config: Circuit | str,
    params: Parameters,
    model: str,
    valve: Valve | None = None,
    error: type[Exception] = InputError,
) -> tuple[Circuit, Parameters, str, Valve | None]:
    """The arguments most public functions begin with, checked: ``config`` a
    :class:`~hpmodel.circuit.Circuit` (or the name of a preset or circuit file), ``params`` a
    :class:`~hpmodel.params.Parameters`, ``model`` "derived" or "published", ``valve`` None or a valve of
    :mod:`hpmodel.valves` (not its name). Returns them, the configuration looked up by name."""
    from hpmodel import configs, valves
    from hpmodel import params as hp
    from hpmodel.circuit import Circuit
    from hpmodel.model import MODELS

    if isinstance(config, str):
        config = configs.get(config)
    instance(config, "config", Circuit, error, "configs.get(name), or a preset's name")
    instance(params, "params", hp.Parameters, error, "hpmodel.params.Parameters()")
    choice(model, "model", MODELS, error)
    if valve is not None:
        instance(
            valve,
            "valve",
            (valves.DampingValve, valves.InterconnectionValve),
            error,
            "valves.DampingValve() or valves.InterconnectionValve(), or None",
        )
        if not config.published:
            raise error(
                f"{config.source}: the thesis' valves are set for its own circuits (their thresholds follow the "
                "presets' orifice flows); this circuit takes none (a valve of its own is a branch of its file: "
                "damping_valve, normally_open_valve)"
            )
    return config, params, model, valve


def parameters(params: Parameters | None, error: type[Exception] = InputError) -> Parameters:
    """``params``, a :class:`~hpmodel.params.Parameters`, or the thesis' own where it is None."""
    from hpmodel.params import Parameters

    return (
        Parameters()
        if params is None
        else instance(params, "params", Parameters, error, "hpmodel.params.Parameters(), or None")
    )


#: a number as a person types it: optional sign, digits with an optional point (or a point and digits),
#: an optional exponent; or inf/nan, which range checks then refuse by name
NUMBER = re.compile(r"[+-]?(?:(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?|inf|infinity|nan)", re.IGNORECASE)
INTEGER = re.compile(r"[+-]?[0-9]+")


def parse_number(text: str, what: str, error: type[Exception] = InputError) -> float:
    """The number ``text`` (see :data:`NUMBER`), or ``error`` naming ``what``, the text and, for a
    decimal comma or a digit separator, the fix."""
    if not isinstance(text, str) or not NUMBER.fullmatch(text):
        hint = ""
        if isinstance(text, str) and re.fullmatch(r"[+-]?[0-9]+,[0-9]+", text.strip()):
            hint = ": a decimal comma? use a decimal point"
        elif isinstance(text, str) and "_" in text:
            hint = ": no digit separators (1_5 is not 15)"
        elif isinstance(text, str) and text != text.strip():
            hint = ": spaces around it"
        raise error(f"{what}: {text!r} is not a number{hint} (digits, a decimal point, an exponent such as 1e-5)")
    return float(text)


def parse_integer(text: str, what: str, error: type[Exception] = InputError) -> int:
    """The whole number ``text`` (digits with an optional sign), or ``error`` naming ``what``."""
    if not isinstance(text, str) or not INTEGER.fullmatch(text):
        raise error(f"{what}: {text!r} is not a whole number (digits only)")
    return int(text)


#: delimiters :func:`read_csv` recognises, in the order spreadsheets use them
DELIMITERS = (",", ";", "\t")


def _text(path: Path) -> str:
    """The text of ``path``: UTF-8 (a byte-order mark dropped) or UTF-16 with its byte-order mark."""
    data = path.read_bytes()
    if data.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        return data.decode("utf-16")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        line = data[: err.start].count(b"\n") + 1
        raise InputError(
            f"{path}, line {line}: not UTF-8 text (byte 0x{data[err.start]:02x}); save the file as "
            'UTF-8 ("CSV UTF-8" in a spreadsheet)'
        ) from None


def read_csv(
    path: str | Path, required: tuple[str, ...], optional: tuple[str, ...] = (), numeric: tuple[str, ...] | None = None
) -> tuple[dict[str, list], list[int]]:
    """The columns of the CSV file ``path`` (module docstring): a header naming every column once, all of
    ``required`` and any of ``optional``, then one row per line with one field per column. Returns
    ``(columns, lines)``: each column's values (floats for the ``numeric`` columns, default every column;
    stripped strings otherwise) and the line number of each row, for messages."""
    path = Path(path)
    text = _text(path)
    lines = text.splitlines()
    header_line = next((i for i, line in enumerate(lines) if line.strip()), None)
    if header_line is None:
        raise InputError(f"{path}: empty file; need a header naming the columns {', '.join(required)}")
    first = lines[header_line]
    known = set(required) | set(optional)
    found = [d for d in DELIMITERS if d in first]
    delimiter = max(found, key=lambda d: len(known & {c.strip() for c in first.split(d)})) if found else ","
    rows = list(csv.reader(io.StringIO(text, newline=""), delimiter=delimiter))
    numbered = [(n + 1, r) for n, r in enumerate(rows)]
    numbered = [(n, r) for n, r in numbered if any(c.strip() for c in r)]  # blank lines carry nothing
    (_, header), body = numbered[0], numbered[1:]
    header = [c.strip() for c in header]
    named = f"{path}, line {header_line + 1}"
    if "" in header:
        raise InputError(
            f"{named}: column {header.index('') + 1} has no name (a trailing delimiter?); the "
            f"header must name every column: {', '.join(required + optional)}"
        )
    repeated = [c for c in dict.fromkeys(header) if header.count(c) > 1]
    if repeated:
        raise InputError(
            f"{named}: column {repeated[0]!r} appears {header.count(repeated[0])} times; name each column once"
        )
    unknown = [c for c in header if c not in known]
    missing = [c for c in required if c not in header]
    if unknown or missing:
        problems = [f"missing column(s) {', '.join(missing)}"] if missing else []
        if unknown:
            problems.append(f"unknown column(s) {', '.join(map(repr, unknown))}")
        raise InputError(
            f"{named}: {'; '.join(problems)}; valid: {', '.join(required + optional)} (delimiter "
            f"{delimiter!r}, read from the header)"
        )
    if not body:
        raise InputError(f"{path}: no data rows after the header")
    numeric = tuple(header) if numeric is None else numeric
    columns = {c: [] for c in header}
    for line, row in body:
        if len(row) != len(header):
            raise InputError(
                f"{path}, line {line}: {len(row)} field(s) where the header has {len(header)} "
                f"({', '.join(header)}; delimiter {delimiter!r})"
            )
        for name, cell in zip(header, row):
            cell = cell.strip()
            if not cell:
                raise InputError(f"{path}, line {line}: column {name} is empty")
            columns[name].append(parse_number(cell, f"{path}, line {line}, column {name}") if name in numeric else cell)
    return columns, [line for line, _ in body]


def read_toml(path: str | Path) -> dict:
    """The tables of the TOML file ``path`` (UTF-8, a byte-order mark dropped); a syntax error names the
    file and TOML's own position of it."""
    path = Path(path)
    try:
        return tomllib.loads(_text(path))
    except tomllib.TOMLDecodeError as err:
        raise InputError(f"{path}: not valid TOML: {err}") from None
