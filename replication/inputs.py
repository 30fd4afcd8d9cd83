"""Reading a user's system file: strict JSON, exact decimals, one-line errors.

Every problem with the input becomes :class:`~replication.errors.InvalidSystem` with one
line naming the key and the problem (the CLI exits 2 with it).  In particular:

* the file must be a regular, readable UTF-8 file of at most ``MAX_BYTES``;
* it must be one JSON object; duplicate keys are an error (a user cannot know which one
  counted), ``NaN``/``Infinity`` literals are not numbers here, nesting is bounded;
* matrices are lists of rows of numbers (booleans, strings and ``null`` are not
  numbers); every entry must be finite in double precision;
* numbers are read as doubles; with ``exact=True`` (``--exact``) they are also kept exactly
  as typed (decimal text → exact rational), so that conditions are decided for the data the
  user wrote, not for its binary rounding.  Reading exactly costs a ``Fraction`` per number
  (seconds for 10⁵ numbers), so it is done only when asked.
"""

from __future__ import annotations

import itertools
import json
import math
import os
from decimal import Decimal, InvalidOperation
from fractions import Fraction

import numpy as np

from .errors import InvalidSystem
from .lazy import lazy_import
from .tolerances import DATA_RANGE

sp = lazy_import("sympy")

__all__ = ["read_json_object", "matrix", "number", "number_list", "in_range", "show_key", "MAX_BYTES"]

#: the largest system file accepted (a 1000 × 1000 matrix in decimal text is ~20 MB)
MAX_BYTES = 64 * 1024 * 1024
#: the longest integer literal accepted (Python's own int/str limit is 4300 digits)
MAX_INT_DIGITS = 400


class _Number:
    """A JSON number as typed: its exact value and its double-precision value.

    A literal that is no usable number (NaN, Infinity, 1e400, an integer of thousands of
    digits) keeps its ``error`` instead of raising while the JSON is parsed, so that the
    reader that meets it (:func:`in_range`) can name the key it stands under.
    """

    __slots__ = ("exact", "value", "text", "error")

    def __init__(self, text: str, error: str | None = None):
        self.text, self.error, self.exact, self.value = text, error, None, None
        if error is not None:
            return
        try:
            self.exact = Fraction(Decimal(text))
        except (InvalidOperation, ValueError, OverflowError):
            self.error = f"number {show_key(text)} cannot be read"
            return
        self.value = _to_float(self.exact)
        if self.value is None:
            self.error = f"number {show_key(text)} is too large for double precision"


def _to_float(q: Fraction) -> float | None:
    try:
        v = float(q)
    except OverflowError:
        return None
    return v if math.isfinite(v) else None


def _parse_int(text: str) -> _Number:
    if len(text.lstrip("-")) > MAX_INT_DIGITS:
        return _Number(text, f"an integer literal with {len(text)} digits is too long (at most {MAX_INT_DIGITS})")
    return _Number(text)


def _reject_constant(name: str) -> _Number:
    return _Number(name, f"{name} is not a valid number in a system file (JSON has no NaN or Infinity)")


def _no_duplicates(pairs):
    out = {}
    for k, v in pairs:
        if k in out:
            raise InvalidSystem(f"duplicate key {show_key(k)}: a key may appear only once")
        out[k] = v
    return out


def show_key(text, limit: int = 60) -> str:
    """A key or value shown safely on one line (escaped, shortened).

    Parameters
    ----------
    text : object
    limit : int, optional
        Longest result (characters).

    Returns
    -------
    str
    """
    s = json.dumps(str(text), ensure_ascii=True)
    return s if len(s) <= limit else s[: limit - 4] + '..."'


def read_json_object(path, *, exact: bool = False) -> dict:
    """Parse ``path`` as one JSON object (module docstring for the rules).

    Parameters
    ----------
    path : str or os.PathLike
    exact : bool, optional
        Keep every number exactly as typed too (needed for ``matrix(..., exact=True)``).

    Returns
    -------
    dict
        Keys to values; numbers are doubles, or exact-and-float pairs with ``exact`` (use
        :func:`matrix`, :func:`number`).

    Raises
    ------
    InvalidSystem
    """
    name = show_key(os.fspath(path))
    data = _read_bytes(path, name)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InvalidSystem(f"{name}: not UTF-8 text (byte {exc.start})") from None
    if not text.strip():
        raise InvalidSystem(f"{name}: the file is empty")
    try:
        bad = []  # literals that are no usable number: looked up under their key below

        def track(x):
            if isinstance(x, _Number) and x.error is not None:
                bad.append(x)
            return x

        def double(t):  # an integer literal as a double, or the error under its literal
            v = float(t)
            return v if v - v == 0 else track(_Number(t, f"number {show_key(t)} is too large for double precision"))

        if exact:
            number = (lambda t: track(_Number(t)), lambda t: track(_parse_int(t)))
        else:  # the fast path: the decoder's own float(); a literal beyond double range (inf) is named later
            number = (float, double)
        obj = json.loads(
            text,
            object_pairs_hook=_no_duplicates,
            parse_float=number[0],
            parse_int=number[1],
            parse_constant=lambda t: track(_reject_constant(t)),
        )
    except json.JSONDecodeError as exc:
        raise InvalidSystem(f"{name}: not valid JSON ({exc.msg} at line {exc.lineno}, column {exc.colno})") from None
    except RecursionError:
        raise InvalidSystem(f"{name}: JSON nested too deeply") from None
    if not isinstance(obj, dict):
        kind = "a number" if _is_number(obj) else type(obj).__name__
        raise InvalidSystem(f'{name}: expected a JSON object {{"A": [[...]], ...}}, got {kind}')
    for k, v in obj.items() if bad else ():  # a literal that is no number is reported first, under its key
        first = _first_bad_literal(v)
        if first is not None:
            raise InvalidSystem(f"{show_key(k)}: {first.error}")
    return obj


def _first_bad_literal(v):
    stack = [v]
    while stack:  # iterative: the nesting depth is only bounded by the parser
        x = stack.pop()
        if isinstance(x, _Number) and x.error is not None:
            return x
        if isinstance(x, list):
            stack.extend(reversed(x))
        elif isinstance(x, dict):
            stack.extend(reversed(list(x.values())))
    return None


def _read_bytes(path, name: str) -> bytes:
    try:
        if os.path.isdir(path):
            raise InvalidSystem(f"{name}: is a directory, not a system file")
        size = os.path.getsize(path)
        if size > MAX_BYTES:
            raise InvalidSystem(f"{name}: {size} bytes, more than the {MAX_BYTES} a system file may have")
        with open(path, "rb") as fh:
            return fh.read(MAX_BYTES + 1)
    except InvalidSystem:
        raise
    except FileNotFoundError:
        raise InvalidSystem(f"{name}: no such file") from None
    except NotADirectoryError:
        raise InvalidSystem(f"{name}: a component of the path is not a directory") from None
    except PermissionError:
        raise InvalidSystem(f"{name}: permission denied") from None
    except (OSError, ValueError) as exc:
        raise InvalidSystem(
            f"{name}: cannot be read ({type(exc).__name__}: {getattr(exc, 'strerror', None) or exc})".replace("\n", " ")
        ) from None


def _is_number(v) -> bool:
    return type(v) is float or isinstance(v, _Number)


def _text(v) -> str:
    """A number as the user wrote it (exact mode) or as its shortest repr (double mode)."""
    return v.text if isinstance(v, _Number) else repr(v)


def matrix(value, key: str, *, exact: bool = False):
    """A matrix from a JSON value: a list of rows (lists) of numbers.

    Parameters
    ----------
    value : object
        The parsed JSON value.
    key : str
        Its key, for messages.
    exact : bool
        Also return the exact rational matrix.

    Returns
    -------
    ndarray, or (ndarray, sympy.Matrix) when ``exact``

    Raises
    ------
    InvalidSystem
        Not a list of rows, ragged rows, or a non-number entry.
    """
    k = show_key(key)
    if not isinstance(value, list) or not all(isinstance(r, list) for r in value):
        raise InvalidSystem(f"{k}: must be a matrix given as a list of rows, e.g. [[1, 0], [0, 1]]")
    widths = {len(r) for r in value}
    if len(widths) > 1:
        raise InvalidSystem(f"{k}: rows of different lengths {sorted(widths)}")
    rows, cols = len(value), (widths.pop() if widths else 0)
    if not set(map(type, itertools.chain.from_iterable(value))) <= {float}:  # the fast path: doubles only
        for r in value:
            for v in r:
                if not _is_number(v):
                    raise InvalidSystem(f"{k}: entry {show_key(_describe(v))} is not a number")
                in_range(v, k)
        a = np.array([[_double(v) for v in r] for r in value], dtype=float).reshape(rows, cols)
    else:
        a = np.array(value, dtype=float).reshape(rows, cols)
        _check_range(a, value, k)
    if not exact:
        return a
    if not all(isinstance(v, _Number) for r in value for v in r):
        raise InvalidSystem(f"{k}: exact values were not kept (read the file with exact=True)")
    return a, sp.Matrix(rows, cols, [sp.Rational(v.exact.numerator, v.exact.denominator) for r in value for v in r])


def _double(v) -> float:
    return v.value if isinstance(v, _Number) else v


def _check_range(a: np.ndarray, value, key: str) -> None:
    """:func:`in_range` for a whole matrix of doubles at once (the first offending entry is named)."""
    lo, hi = DATA_RANGE
    x = np.abs(a)
    bad = (x != 0) & ~((x >= lo) & (x <= hi))  # inf (a literal beyond double range) included
    if np.any(bad):
        i, j = np.argwhere(bad)[0]
        in_range(value[i][j], key)


def number(value, key: str, *, positive: bool = False) -> float:
    """A single finite number (optionally > 0) from a JSON value.

    Parameters
    ----------
    value : object
        The parsed JSON value.
    key : str
    positive : bool, optional
        Require value > 0.

    Returns
    -------
    float

    Raises
    ------
    InvalidSystem
    """
    k = show_key(key)
    if not _is_number(value):
        raise InvalidSystem(f"{k}: must be a number, got {show_key(_describe(value))}")
    x = in_range(value, k)
    if positive and not x > 0:
        raise InvalidSystem(f"{k}: must be positive, got {_text(value)}")
    return x


def number_list(value, key: str):
    """A list of numbers or [re, im] pairs (poles).

    Parameters
    ----------
    value : object
    key : str

    Returns
    -------
    list of float or [float, float]

    Raises
    ------
    InvalidSystem
    """
    k = show_key(key)
    if not isinstance(value, list):
        raise InvalidSystem(f"{k}: must be a list of numbers or [re, im] pairs")
    out = []
    for v in value:
        if _is_number(v):
            out.append(in_range(v, k))
        elif isinstance(v, list) and len(v) == 2 and all(_is_number(x) for x in v):
            out.append([in_range(v[0], k), in_range(v[1], k)])
        else:
            raise InvalidSystem(
                f"{k}: entry {show_key(_describe(v))} is neither a number nor an [re, im] pair of numbers"
            )
    return out


def in_range(v, key: str) -> float:
    """The number's value, if zero or of a magnitude in ``DATA_RANGE`` (else InvalidSystem).

    The algorithms multiply pairs of data matrices (C A, L A, Kronecker products), so a
    nonzero entry outside [1e-150, 1e150] can overflow or fall into the subnormal range,
    where rank decisions lose their meaning; such data are refused, not silently rounded.

    Parameters
    ----------
    v : float or _Number
        A parsed JSON number.
    key : str
        Its key, for the message.

    Returns
    -------
    float

    Raises
    ------
    InvalidSystem
        The literal is no usable number, or its magnitude is outside ``tolerances.DATA_RANGE``.
    """
    if isinstance(v, _Number) and v.error is not None:
        raise InvalidSystem(f"{key}: {v.error}")
    value = _double(v)
    if not math.isfinite(value):  # a literal such as 1e400, read by the decoder as inf
        raise InvalidSystem(f"{key}: a number is too large for double precision")
    lo, hi = DATA_RANGE
    x = abs(value)
    if x != 0 and not lo <= x <= hi:
        raise InvalidSystem(
            f"{key}: entry {show_key(_text(v))} is outside the range {lo:g} ≤ |x| ≤ {hi:g}, where "
            "double products and rank decisions are meaningful (rescale the system)"
        )
    return value


def _describe(v) -> str:
    if _is_number(v):
        return _text(v)
    try:
        return json.dumps(v, default=lambda x: x.text if isinstance(x, _Number) else str(x))
    except (TypeError, ValueError, RecursionError):
        return type(v).__name__
