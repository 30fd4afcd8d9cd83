"""§4.4.4's data errors checked a second time, by interval arithmetic over the printed digits.

Every printed entry stands for the interval of values that round to it (half a unit of its
last printed digit either side; entries printed as integers, and n_d = n_q = 0.0001, which
§4.4.4 gives exactly, are exact).  A relation among printed values is *inconsistent whatever
the rounding* when, evaluated in interval arithmetic (``mpmath.iv``, outward rounding, the
bounds built from the printed decimal strings), some entry of its residual is an interval
that excludes 0.  This is independent of the first-order rounding allowance of
:func:`replication.examples.ch4_design.consistency` and of the least-squares attainability
certificates, and rigorous where they are estimates.

The second rows of E, P and H are fixed by Theorem 1's equations whatever Z1, Z2 and the
generalised inverses (for the PMSM's L, C, D): the third column of (4.17) gives
E22 = (A22 − N22)/A12 and (4.19) gives E21 = (D2 − E22 D1)/D0, so P2 = [−E21, −E22, 1] and
H2 = P2 B.  Evaluated on the printed A, B, D (and the printed N22 = −0.15) as intervals, they
are a closed-form second computation of the attainability of the printed E, P, H.
"""

from __future__ import annotations

from decimal import Decimal

import numpy as np

from ..claims import load, parse_matrix

__all__ = ["printed_box", "excluding_zero", "relation_excludes_zero", "second_row_intervals", "table43_intervals"]

CH = "ch4"


def _iv():
    from mpmath import iv

    return iv


def _tokens(claim_id: str) -> list[list[str]]:
    claim = next(c for c in load(CH) if c.id == claim_id)
    text = claim.printed if claim.printed.strip().startswith("[") else f"[{claim.printed}]"
    return parse_matrix(text)[3]


def _interval(token: str, exact: bool):
    """The interval of values that round to ``token`` (exact for integers and when ``exact``)."""
    iv = _iv()
    t = token.strip()
    if exact or not any(ch in t for ch in ".eE"):
        return iv.mpf(t)
    v = Decimal(t)
    h = Decimal(5).scaleb(v.as_tuple().exponent - 1)
    return iv.mpf([str(v - h), str(v + h)])


def printed_box(name: str) -> np.ndarray:
    """``ch4.<name>`` as printed, as an object array of intervals (D's n_d, n_q exact).

    Parameters
    ----------
    name : str
        The printed matrix (``A``, ``B``, ``D``, ``N``, …).

    Returns
    -------
    ndarray
        An object array of intervals: each printed entry ± half a unit of its last digit.
    """
    rows = _tokens(f"{CH}.{name}")
    return np.array([[_interval(t, name == "D" and i < 2) for t in row] for i, row in enumerate(rows)], dtype=object)


def excluding_zero(R) -> list[tuple[tuple[int, ...], float]]:
    """Entries of an interval array whose interval excludes 0, with the distance of 0 from it.

    Parameters
    ----------
    R : ndarray of intervals
        An object array of intervals.

    Returns
    -------
    list of (index, float)
        Each such entry's index and the distance of 0 from its interval.
    """
    out = []
    for idx in np.ndindex(R.shape):
        lo, hi = float(R[idx].a), float(R[idx].b)
        if lo > 0 or hi < 0:
            out.append((idx, min(abs(lo), abs(hi))))
    return out


def relation_excludes_zero(relation, names: tuple[str, ...]) -> dict:
    """Evaluate ``relation`` (numpy code on matrices) on the printed boxes of ``names``.

    Parameters
    ----------
    relation : callable
        A function of the matrices (as interval arrays) returning the residual of a relation.
    names : tuple of str
        The printed matrices it is evaluated on, passed to it by name.

    Returns
    -------
    dict
        entries (the residual entries whose interval excludes 0, with 0's distance from it),
        inconsistent (some does), worst (the largest such distance, 0 if none).
    """
    R = np.asarray(relation(**{k: printed_box(k) for k in names}), dtype=object)
    bad = excluding_zero(R)
    return dict(entries=bad, inconsistent=bool(bad), worst=max((d for _, d in bad), default=0.0))


def second_row_intervals() -> dict:
    """The closed form of the second rows of E, P, H (module docstring) on the printed A, B, D and
    N22, against the printed E, P, H as intervals.

    Returns
    -------
    dict
        For E, P, H: the closed-form interval of each second-row entry, the printed one, and
        whether they are disjoint (the printed entry is not attainable by any solution).
    """
    A, B, D, N22 = (printed_box(k) for k in ("A", "B", "D", "N22"))
    E22 = (A[2, 2] - N22[0, 0]) / A[1, 2]
    E21 = (D[2, 0] - E22 * D[1, 0]) / D[0, 0]
    rows = {"E": [E21, E22], "P": [-E21, -E22], "H": [-E21 * B[0, 0], -E22 * B[1, 1]]}
    out = {}
    for k, closed in rows.items():
        pr = printed_box(k)[1, :2]
        disjoint = [float(c.b) < float(p.a) or float(p.b) < float(c.a) for c, p in zip(closed, pr)]
        out[k] = dict(
            closed=[(float(c.a), float(c.b)) for c in closed],
            printed=[(float(p.a), float(p.b)) for p in pr],
            disjoint=disjoint,
            unattainable=any(disjoint),
        )
    return out


def table43_intervals() -> dict:
    """(4.57a)'s entries 1/L_d, 1/L_q, R_s/L_d, R_s/L_q, ψ_m/L_q from Table 4.3 as intervals, against
    the printed A, B.

    Returns
    -------
    dict
        Entry → (interval from Table 4.3, printed interval, disjoint).
    """
    iv = _iv()
    t = {k: _interval(v, False) for k, v in ((k, _table43_token(k)) for k in ("Rs", "Ld", "Lq", "psim"))}
    A, B = printed_box("A"), printed_box("B")
    pairs = {
        "B[0,0] = 1/L_d": (1 / t["Ld"], B[0, 0]),
        "B[1,1] = 1/L_q": (1 / t["Lq"], B[1, 1]),
        "A[0,0] = -R_s/L_d": (-t["Rs"] / t["Ld"], A[0, 0]),
        "A[1,1] = -R_s/L_q": (-t["Rs"] / t["Lq"], A[1, 1]),
        "A[1,2] = -psi_m/L_q": (-t["psim"] / t["Lq"], A[1, 2]),
    }
    out = {}
    for k, (c, p) in pairs.items():
        c, p = iv.mpf(c), iv.mpf(p)
        out[k] = (
            (float(c.a), float(c.b)),
            (float(p.a), float(p.b)),
            float(c.b) < float(p.a) or float(p.b) < float(c.a),
        )
    return out


def _table43_token(key: str) -> str:
    return next(c.printed for c in load(CH) if c.id == f"{CH}.table43_{key}")
