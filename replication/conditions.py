"""Existence conditions as evaluated, comparable objects.

A :class:`Condition` is one rank equality of the thesis, decided numerically (and,
where the data are rational, exactly), with the ranks of both sides and the margin of
the decision.  Builders below evaluate the three shapes that occur in the thesis:
a constant rank equality ((3.24), (6.23)), a rank equality for all s with Re s ≥ 0
((3.25), (6.24)), and detectability of a pair ((3.51), (6.52)).
"""
from __future__ import annotations

from dataclasses import dataclass, asdict

import numpy as np

from . import linalg


@dataclass(frozen=True)
class Condition:
    label: str  # thesis equation, e.g. "(3.24)"
    description: str
    holds: bool
    lhs_rank: int | None
    rhs_rank: int | None
    margin: float | None  # see linalg.RankDecision.margin / DetectabilityDecision.margin
    detail: str = ""
    exact_holds: bool | None = None  # same decision in exact arithmetic (None: not evaluated)

    def as_dict(self) -> dict:
        d = asdict(self)
        if d["margin"] is not None and not np.isfinite(d["margin"]):
            d["margin"] = None if d["margin"] != d["margin"] else "inf"
        return d

    def one_line(self) -> str:
        verdict = "holds" if self.holds else "fails"
        ranks = f" (rank {self.lhs_rank} vs {self.rhs_rank})" if self.lhs_rank is not None else ""
        extra = f"; {self.detail}" if self.detail else ""
        return f"{self.label} {self.description}: {verdict}{ranks}{extra}"


def rank_equality(label: str, description: str, lhs, rhs, *, lhs_exact=None, rhs_exact=None, rtol=None) -> Condition:
    """rank(lhs) = rank(rhs), with margin = the smaller of the two rank margins."""
    dl = linalg.rank_decision(lhs, rtol)
    dr = linalg.rank_decision(rhs, rtol)
    exact = None
    detail = f"LHS {dl.describe()}; RHS {dr.describe()}"
    if lhs_exact is not None and rhs_exact is not None:
        el, er = linalg.exact_rank(lhs_exact), linalg.exact_rank(rhs_exact)
        exact = el == er
        agree = "agree" if (el, er) == (dl.rank, dr.rank) else "DISAGREE"
        detail += f"; exact ranks {el} vs {er} ({agree} with float)"
    return Condition(label, description, dl.rank == dr.rank, dl.rank, dr.rank, min(dl.margin, dr.margin), detail, exact)


def crhp_rank_equality(label: str, description: str, X, Y, rhs, *, X_exact=None, Y_exact=None, rhs_exact=None, rtol=None) -> Condition:
    """rank(sX − Y) = rank(rhs) for all s with Re s ≥ 0 (rhs constant in s).

    Decided at the finite candidate set of :func:`linalg.pencil_rank_drop_candidates`
    (provably containing every point where the rank of sX − Y drops), never on a grid.
    """
    dr = linalg.rank_decision(rhs, rtol)
    pd = linalg.crhp_pencil_rank(X, Y, dr.rank)
    parts = [f"normal rank of LHS {pd.normal_rank}, RHS {dr.describe()}"]
    if pd.drops:
        parts.append("LHS rank drops at s = " + ", ".join(_fmt_c(z) for z in pd.drops))
    parts.append(f"{len(pd.candidates)} closed-RHP candidate point(s) examined")
    exact = None
    if X_exact is not None and Y_exact is not None and rhs_exact is not None:
        rho, dpoly, crhp_free = linalg.exact_pencil_rank_drops(X_exact, Y_exact)
        er = linalg.exact_rank(rhs_exact)
        if rho != er:
            exact = False
        elif crhp_free:
            exact = True  # proof: no candidate point in the closed RHP
        else:
            exact = None  # candidates in the closed RHP: decided in floating point only (see detail)
        parts.append(f"exact: normal rank {rho}, RHS rank {er}, "
                     + ("no possible rank drop with Re s >= 0 (Routh-Hurwitz on the exact candidate polynomial)"
                        if crhp_free else f"candidate polynomial of degree {dpoly.degree()} has roots with Re s >= 0"))
    margin = min(dr.margin, pd.margin)
    return Condition(label, description, pd.holds, pd.normal_rank, dr.rank, margin, "; ".join(parts), exact)


def detectable(label: str, description: str, F, G, rtol=None) -> Condition:
    """Detectability of (F, G) by PBH at the closed-RHP eigenvalues of F."""
    d = linalg.detectability(F, G, rtol)
    k = np.asarray(F).shape[0]
    if d.unobservable:
        detail = "unobservable modes with Re >= 0: " + ", ".join(_fmt_c(z) for z in d.unobservable)
    elif d.closed_rhp_eigenvalues:
        detail = "closed-RHP eigenvalues " + ", ".join(_fmt_c(z) for z in d.closed_rhp_eigenvalues) + " are observable"
    else:
        detail = "F is Hurwitz"
    rk = min((c.rank for c in d.checks), default=k)
    return Condition(label, description, d.detectable, rk, k, d.margin, detail)


def _fmt_c(z: complex) -> str:
    z = complex(z)
    if abs(z.imag) < 1e-12 * max(1.0, abs(z)):
        return f"{z.real:.6g}"
    return f"{z.real:.6g}{z.imag:+.6g}i"
