"""How numbers and matrices are written: one formatter for the report, the claims and the CLI.

Two audiences, two functions:

* :func:`fmt_num`, :func:`fmt_complex`, :func:`fmt_matrix`, :func:`fmt_value`, :func:`fmt_modes`
  write text for humans (REPORT.md, notes, error messages) with a fixed number of
  significant digits, no negative zero and tiny values shown as 0, so that the text is
  stable across BLAS builds.
* :func:`to_json` turns results into JSON values with one type per key: matrices are
  nested lists of numbers, complex numbers are ``[re, im]`` pairs, and a non-finite float
  (an unbounded margin) becomes ``null``, because JSON has no infinity.
"""

from __future__ import annotations

import math
import re
from fractions import Fraction

import numpy as np

from .lazy import is_sympy_matrix
from .tolerances import DISPLAY_REAL, DISPLAY_ZERO

__all__ = ["fmt_num", "fmt_complex", "fmt_matrix", "fmt_value", "fmt_modes", "fmt_exact", "to_json", "unicode_math"]


def fmt_num(x, sig: int = 6) -> str:
    """``x`` to ``sig`` significant digits; |x| below :data:`DISPLAY_ZERO` and −0 as ``0``.

    Parameters
    ----------
    x : float
        The number.
    sig : int, optional
        Significant digits (default 6).

    Returns
    -------
    str
    """
    x = float(x)
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if abs(x) < DISPLAY_ZERO:
        return "0"
    s = f"{x:.{sig}g}"
    return "0" if s in ("-0", "0") else s


def fmt_complex(z, sig: int = 6) -> str:
    """A complex number as ``a`` (real within :data:`DISPLAY_REAL`) or ``a+bi``.

    Parameters
    ----------
    z : complex
    sig : int, optional
        Significant digits of each part.

    Returns
    -------
    str
    """
    z = complex(z)
    if abs(z.imag) <= DISPLAY_REAL * max(1.0, abs(z)):
        return fmt_num(z.real, sig)
    return f"{fmt_num(z.real, sig)}{'+' if z.imag > 0 else '-'}{fmt_num(abs(z.imag), sig)}i"


def fmt_modes(modes, sig: int = 6) -> str:
    """A set of eigenvalues as ``{a, b±ci}``-style text.

    Parameters
    ----------
    modes : iterable of complex
    sig : int, optional

    Returns
    -------
    str
    """
    return "{" + ", ".join(fmt_complex(m, sig) for m in modes) + "}"


def fmt_matrix(M, sig: int = 6) -> str:
    """A real matrix as ``[a b; c d]`` (the notation the claims files use).

    Parameters
    ----------
    M : array_like
    sig : int, optional

    Returns
    -------
    str
    """
    M = np.atleast_2d(np.asarray(M, dtype=float))
    return "[" + "; ".join(" ".join(fmt_num(x, sig) for x in r) for r in M) + "]"


def fmt_exact(M) -> str:
    """An exact (sympy) matrix as ``[a b; c d]`` with rationals written ``p/q``.

    Parameters
    ----------
    M : sympy.Matrix

    Returns
    -------
    str
    """
    rows = [" ".join(str(e) for e in M.row(i)) for i in range(M.rows)]
    return "[" + "; ".join(rows) + "]"


def fmt_value(v, sig: int = 6) -> str:
    """Any recomputed value as text: matrices, spectra, booleans, numbers, exact matrices.

    Parameters
    ----------
    v : object
    sig : int, optional

    Returns
    -------
    str
    """
    if v is None:
        return "—"
    if isinstance(v, (bool, np.bool_)):
        return "holds" if v else "fails"
    if is_sympy_matrix(v):
        return fmt_exact(v)
    if isinstance(v, np.ndarray):
        if v.ndim == 2:
            return fmt_matrix(v, sig)
        return fmt_modes(v, sig)
    if isinstance(v, (list, tuple)):
        return fmt_modes(v, sig)
    if isinstance(v, (float, int, np.floating, np.integer)):
        return fmt_num(v, sig)
    return str(v)


def to_json(x):
    """A JSON-ready copy of ``x`` with one type per key (module docstring).

    Parameters
    ----------
    x : object
        Arrays, sympy matrices, complex numbers, dicts, lists, enums of this package.

    Returns
    -------
    object
        Built from dict, list, str, int, float, bool and None only.
    """
    if isinstance(x, np.ndarray):
        if np.iscomplexobj(x):
            return [[_json_float(z.real), _json_float(z.imag)] for z in x.ravel()]
        if x.ndim == 1:
            return [_json_float(v) for v in x]
        return [[_json_float(v) for v in row] for row in np.atleast_2d(x)]
    if is_sympy_matrix(x):
        return [[_json_exact(v) for v in x.row(i)] for i in range(x.rows)]
    if isinstance(x, (complex, np.complexfloating)):
        return [_json_float(x.real), _json_float(x.imag)]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return _json_float(x)
    if isinstance(x, Fraction):
        return _json_exact(x)
    if isinstance(x, dict):
        return {str(k): to_json(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [to_json(v) for v in x]
    if hasattr(x, "value") and hasattr(x, "name") and x.__class__.__module__.startswith("replication"):
        return x.name.lower()  # an enum member of this package
    return x


def _json_float(v):
    v = float(v)
    return v if math.isfinite(v) else None


def _json_exact(v):
    """An exact rational as a JSON number when it is an integer, else as the string 'p/q'."""
    q = Fraction(str(v)) if not isinstance(v, Fraction) else v
    return int(q) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"


#: ASCII spellings used in notes and logs → the Unicode the thesis uses (word-bounded)
_UNICODE = [
    (r"\bSigma\+", "Σ⁺"),
    (r"\bSigma\b", "Σ"),
    (r"\bPsi(?=\d|\b)", "Ψ"),
    (r"\bGamma(?=\d|\b)", "Γ"),
    (r"\bLambda\b", "Λ"),
    (r"\bPhi(?=\d|\b)", "Φ"),
    (r"\bOmega\+", "Ω⁺"),
    (r"\bOmega\b", "Ω"),
    (r"\beta\b", "η"),
    (r"\bgamma\b", "γ"),
    (r"\bbeta(?=\d|\b)", "β"),
    (r"\bepsilon\b", "ε"),
    (r"\br~", "r̃"),
    (r"\bp~", "p̃"),
    (r"\bz\^", "ẑ"),
    (r"\bzhat\b", "ẑ"),
    (r"\bxhat\b", "x̂"),
    (r"\bL\+", "L⁺"),
    (r"\bE\+", "E⁺"),
    (r"(?<=[\w\]\)])\^T\b", "ᵀ"),
    (r"<=>", "⇔"),
    (r">=", "≥"),
    (r"<=", "≤"),
    (r"!=", "≠"),
    (r"(?<=\s)->(?=\s)", "→"),
]


def unicode_math(text: str) -> str:
    """Write the ASCII math spellings of notes and logs (``Sigma+``, ``r~``, ``>=``, ``^T``)
    in the Unicode the thesis uses (``Σ⁺``, ``r̃``, ``≥``, ``ᵀ``), leaving `code` spans alone.

    Parameters
    ----------
    text : str

    Returns
    -------
    str
    """
    parts = str(text).split("`")
    for i in range(0, len(parts), 2):  # even parts are outside backticks
        for pat, rep in _UNICODE:
            parts[i] = re.sub(pat, rep, parts[i])
    return "`".join(parts)
