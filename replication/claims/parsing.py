"""Reading a printed value: a matrix '[a b; c d]' or a set '{a, b}', each entry with half a unit
of its last printed digit as its tolerance (the rule of :mod:`replication.claims.verdicts`)."""

from __future__ import annotations

import re

import numpy as np

__all__ = ["parse_matrix", "parse_set"]

_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def _token_tol(tok: str) -> tuple[float, bool]:
    """(half a unit of the last printed digit, printed as an integer?)"""
    t = tok.lstrip("+-")
    if "e" in t.lower():
        mant, exp = re.split("[eE]", t)
        dec = len(mant.split(".")[1]) if "." in mant else 0
        return 0.5 * 10.0 ** (int(exp) - dec), False
    if "." in t:
        return 0.5 * 10.0 ** (-len(t.split(".")[1])), False
    return 0.5, True


def parse_matrix(text: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[list[str]]]:
    """'[1 1; 0 0]', '[0 0.5]^T' → (values, half-unit tolerances, integer mask, tokens).

    Parameters
    ----------
    text : str

    Returns
    -------
    (ndarray, ndarray, ndarray, list of list of str)

    Raises
    ------
    ValueError
        Not of the form [a b; c d] or ragged.
    """
    s = text.strip()
    transpose = s.endswith("^T")
    if transpose:
        s = s[:-2].strip()
    if not (s.startswith("[") and s.endswith("]")):
        raise ValueError(f"printed matrix must look like [a b; c d], got {text!r}")
    rows = [r.split() for r in s[1:-1].split(";")]
    if len({len(r) for r in rows}) != 1:
        raise ValueError(f"ragged printed matrix {text!r}")
    vals = np.array([[float(x) for x in r] for r in rows])
    tt = [[_token_tol(x) for x in r] for r in rows]
    tol = np.array([[a for a, _ in r] for r in tt])
    intmask = np.array([[b for _, b in r] for r in tt])
    if transpose:
        vals, tol, intmask = vals.T, tol.T, intmask.T
        rows = [list(x) for x in zip(*rows)]
    return vals, tol, intmask, rows


def parse_set(text: str) -> tuple[np.ndarray, np.ndarray]:
    """'{0, -4}' → sorted values and tolerances.

    Parameters
    ----------
    text : str

    Returns
    -------
    (ndarray, ndarray)

    Raises
    ------
    ValueError
        Not of the form {a, b}.
    """
    s = text.strip()
    if not (s.startswith("{") and s.endswith("}")):
        raise ValueError(f"printed set must look like {{a, b}}, got {text!r}")
    toks = [t.strip() for t in s[1:-1].split(",")]
    pairs = sorted(((float(t), _token_tol(t)[0]) for t in toks), key=lambda p: p[0])
    return np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])
