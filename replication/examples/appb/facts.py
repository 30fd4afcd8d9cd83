"""What is computed for each drawn system: every decomposition of the appendix (as printed, corrected,
and with a random transformation of the same shape) applied exactly, the minimal order and a minimal
realisation, a random similarity, and the float rank decisions against the exact ones."""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from sympy.polys.matrices import DomainMatrix

from ... import linalg
from ...realisation import (
    QQ,
    Realisation,
    block_diagonal_pair,
    ctrb_form,
    ctrb_pivot_T,
    dual,
    exact_rank,
    hankel_rank,
    krylov,
    leading,
    markov,
    minimal_realisation,
    obsv,
    obsv_form,
    obsv_pivot_P,
    siso_degree,
    submatrix,
    tf_matches,
    transform,
    zz,
)
from .draws import Drawn, integers, random_nonsingular
from .printed import b10_literal_columns, b10_printed, b14_printed

__all__ = ["Decomp", "Facts", "ctrb_random_T", "analyse", "smallest", "ranks_text", "drawn_witness", "drawn_witness_of"]


def ctrb_random_T(rng, R: Realisation) -> tuple[DomainMatrix, int]:
    """Another T giving the form (B.9): [Kp G, V + Kp Q] with Kp, V as in :func:`ctrb_pivot_T`,
    G a random nonsingular integer r×r and Q a random integer r×(n − r).

    Parameters
    ----------
    rng : numpy.random.Generator
    R : Realisation

    Returns
    -------
    (T, r) : (DomainMatrix, int)
    """
    T, r = ctrb_pivot_T(R)
    n = T.shape[0]
    Kp, V = submatrix(T, range(n), range(r)), submatrix(T, range(n), range(r, n))
    G = zz(integers(rng, (r, r), zero_p=0)).convert_to(T.domain)
    while r and exact_rank(G) < r:
        G = zz(integers(rng, (r, r), zero_p=0)).convert_to(T.domain)
    return (Kp * G).hstack(V + Kp * zz(integers(rng, (r, n - r))).convert_to(T.domain)), r


class Decomp(NamedTuple):
    """One transformation T applied to one system."""

    square: bool  # T is n×n
    nonsingular: bool
    form: bool  # the realisation has the stated block form
    sub: bool  # its leading r×r subsystem is controllable (observable)
    tf: bool  # and has the transfer function of the original


def _decomp(
    T: DomainMatrix,
    R: Realisation,
    r: int,
    kind: str,
    ref,
    zero_blocks=("upper right",),
    full: bool = True,
    Ti: DomainMatrix | None = None,
) -> Decomp:
    """T applied to R; ``ref``: the first 2n Markov parameters of R; ``full``: also the two
    properties of the leading subsystem (only meaningful, and only computed, when the form holds);
    ``Ti``: T^{-1} when T is built as an inverse (then nonsingular by construction)."""
    n = R.A.shape[0]
    if T.shape != (n, n):
        return Decomp(False, False, False, False, False)
    if Ti is None and exact_rank(T) < n:
        return Decomp(True, False, False, False, False)
    Rb = transform(T, R, Ti)
    form = ctrb_form(Rb, r) if kind == "ctrb" else obsv_form(Rb, r, zero_blocks)
    if not (form and full):
        return Decomp(True, True, form, False, False)
    S = leading(Rb, r)
    sub = exact_rank(krylov(S.A, S.B, r) if kind == "ctrb" else obsv(S.A, S.C, r)) == r
    return Decomp(True, True, form, sub, tf_matches(S, ref[: n + r]))


@dataclass(frozen=True)
class Facts:
    """What was computed for one drawn system (every rank exact)."""

    drawn: Drawn
    rc: int  # rank C(A, B)
    ro: int  # rank O(C, A)
    order: int  # minimal order (Hankel rank)
    siso_degree: int | None
    # the decompositions, computed only under their hypothesis rank < n ((B.7), (B.11)); else None
    ctrb: Decomp | None  # corrected (B.10): pivot columns
    ctrb_random: Decomp | None  # another T of the form (B.9)
    b10: Decomp | None  # (B.10) as printed (read with A^{r−1}B)
    b10_literal_columns: int | None
    obsv: Decomp | None  # corrected (B.14): dual of the pivot construction, lower block-triangular form
    obsv_random: Decomp | None
    block_diagonal: bool | None  # does (B.13a) as printed exist?
    b14: Decomp | None  # (B.14) used as T in (B.12) (zero blocks of the corrected (B.13))
    b14_inverse: Decomp | None  # (B.14) used as T^{-1}, corrected form
    minimal: tuple[int, bool, bool]  # (order of the reduced realisation, controllable and observable, same TF)
    similar: tuple[bool, bool, bool]  # after a random similarity: ranks kept, TF kept, A changed
    float_rank: tuple[bool, float]  # linalg.rank_decision agrees with the exact ranks; its smallest margin


def _observable_facts(R: Realisation, ro: int, rng, ref) -> dict:
    n = R.A.shape[0]
    inverse = lambda P: P.convert_to(QQ).inv()
    Po, _ = obsv_pivot_P(R)
    Pr = ctrb_random_T(rng, dual(R))[0].transpose()
    P = b14_printed(R, ro)
    square = P.shape == (n, n) and exact_rank(P) == n
    pair = block_diagonal_pair(R)
    bd = pair is not None and obsv_form(transform(pair[0], R, pair[1]), ro, ("upper right", "lower left"))
    return dict(
        obsv=_decomp(inverse(Po), R, ro, "obsv", ref, Ti=Po),
        obsv_random=_decomp(inverse(Pr), R, ro, "obsv", ref, Ti=Pr),
        block_diagonal=bd,
        b14=_decomp(P, R, ro, "obsv", ref, full=False),
        b14_inverse=_decomp(inverse(P), R, ro, "obsv", ref, full=False, Ti=P)
        if square
        else Decomp(P.shape == (n, n), False, False, False, False),
    )


def _similarity_facts(R: Realisation, rc: int, ro: int, rng, ref) -> tuple[bool, bool, bool]:
    n = R.A.shape[0]
    Rs = transform(random_nonsingular(rng, n), R)
    kept = exact_rank(krylov(Rs.A, Rs.B, n)) == rc and exact_rank(obsv(Rs.A, Rs.C)) == ro
    return kept, tf_matches(Rs, ref), Rs.A != R.A.convert_to(QQ)


def _float_rank_facts(R: Realisation, rc: int, ro: int) -> tuple[bool, float]:
    n = R.A.shape[0]
    ds = [linalg.rank_decision(np.array(M.to_Matrix(), dtype=float)) for M in (krylov(R.A, R.B, n), obsv(R.A, R.C))]
    return (ds[0].rank, ds[1].rank) == (rc, ro), min(d.margin for d in ds)


def analyse(sys: Drawn, rng) -> Facts:
    """Every decomposition of the appendix applied to one system, exactly.

    Parameters
    ----------
    sys : Drawn
    rng : numpy.random.Generator
        For the random transformations.

    Returns
    -------
    Facts
    """
    R = sys.realisation()
    n, m, p = sys.dims
    ref = markov(R, 2 * n)
    rc, ro, order = exact_rank(krylov(R.A, R.B, n)), exact_rank(obsv(R.A, R.C)), hankel_rank(R, ref)
    mini, rmin = minimal_realisation(R)
    co = exact_rank(krylov(mini.A, mini.B, rmin)) == rmin and exact_rank(obsv(mini.A, mini.C)) == rmin
    ctrb = dict(ctrb=None, ctrb_random=None, b10=None, b10_literal_columns=None)
    if rc < n:  # the hypothesis (B.7)
        ctrb = dict(
            ctrb=_decomp(ctrb_pivot_T(R)[0], R, rc, "ctrb", ref),
            ctrb_random=_decomp(ctrb_random_T(rng, R)[0], R, rc, "ctrb", ref),
            b10=_decomp(b10_printed(R, rc), R, rc, "ctrb", ref),
            b10_literal_columns=b10_literal_columns(R, rc),
        )
    obs = (
        _observable_facts(R, ro, rng, ref)
        if ro < n
        else dict(obsv=None, obsv_random=None, block_diagonal=None, b14=None, b14_inverse=None)
    )
    return Facts(
        sys,
        rc,
        ro,
        order,
        siso_degree(R) if m == p == 1 else None,
        **ctrb,
        **obs,
        minimal=(rmin, co, tf_matches(mini, ref[: n + rmin])),
        similar=_similarity_facts(R, rc, ro, rng, ref),
        float_rank=_float_rank_facts(R, rc, ro),
    )


def smallest(facts: list[Facts]) -> Facts | None:
    """The smallest system among ``facts`` (by n, m, p, nonzero entries, sum of |entries|).

    Parameters
    ----------
    facts : list of Facts

    Returns
    -------
    Facts or None
    """
    return min(facts, key=lambda f: f.drawn.size(), default=None)


def ranks_text(f: Facts) -> str:
    """The dimensions and the two exact ranks of a draw, as text.

    Parameters
    ----------
    f : Facts

    Returns
    -------
    str
    """
    n, m, p = f.drawn.dims
    return f"n = {n}, m = {m}, p = {p}, rank C(A, B) = {f.rc}, rank O(C, A) = {f.ro}"


def drawn_witness_of(d: Drawn) -> dict:
    """A drawn system as float data (A, B, C): a counterexample's witness.

    Parameters
    ----------
    d : Drawn

    Returns
    -------
    dict
    """
    return {"A": np.asarray(d.A, dtype=float), "B": np.asarray(d.B, dtype=float), "C": np.asarray(d.C, dtype=float)}


def drawn_witness(f: Facts | None) -> dict | None:
    """A counterexample draw as data (A, B, C) for an independent re-check.

    Parameters
    ----------
    f : Facts or None

    Returns
    -------
    dict or None
    """
    return None if f is None else drawn_witness_of(f.drawn)
