"""The text of Appendix B: its title, what was drawn, the findings beyond the thesis."""

from __future__ import annotations

from collections import Counter

from .facts import Facts

__all__ = ["TITLE", "distribution", "findings"]

TITLE = "Appendix B: similarity transformations, controllable and observable decompositions, minimal realisations"


def distribution(facts: list[Facts]) -> dict[str, dict]:
    """What was drawn: counts by family, by (m, rank C(A, B)) and by (p, rank O(C, A)).

    Parameters
    ----------
    facts : list of Facts

    Returns
    -------
    dict[str, dict]
    """
    count = lambda key: dict(sorted(Counter(key(f) for f in facts).items()))
    return {
        "family": count(lambda f: f.drawn.family),
        "(m, rank C)": count(lambda f: (f.drawn.dims[1], f.rc)),
        "(p, rank O)": count(lambda f: (f.drawn.dims[2], f.ro)),
        "n": count(lambda f: f.drawn.dims[0]),
    }


def findings(facts: list[Facts]) -> list[str]:
    """The 'beyond the thesis' paragraphs (computed from the draws).

    Parameters
    ----------
    facts : list of Facts

    Returns
    -------
    list of str
    """
    agree = all(f.float_rank[0] for f in facts)
    margin = min(f.float_rank[1] for f in facts)
    sel = [f for f in facts if f.obsv]
    bd = sum(bool(f.block_diagonal) for f in sel)
    remedy = all(f.ctrb.form for f in facts if f.ctrb) and all(f.obsv.form for f in sel)
    return [
        "**(B.5) mixes the two conventions of §B.1.1.** Its x-coefficient T1 A T1^-1 belongs to x_hat = T2 x, its "
        "u-coefficient T1^-1 B to x = T1 x_hat; the realisation as printed changes the transfer function (claim "
        "`appb.B5`). The similar realisation printed a paragraph later is the right one.",
        "**(B.10) and (B.14) are single-input / single-output constructions.** With m inputs the Krylov part "
        "[B AB ... A^(r-1)B] has r m columns of rank r, so T is not square; the standard remedy (r independent "
        "columns of C(A, B), dually r independent rows of O(C, A)) gives (B.9) and (B.13) for "
        f"{'every' if remedy else 'NOT every'} draw.",
        f"**(B.13a) is not the dual of (B.9a).** Transposing (B.9a) gives Ā = [Ā_o 0; Ā_21 Ā_ō]; the block-diagonal "
        f"form printed needs an A-invariant complement of the unobservable subspace, which exists for {bd} of the "
        f"{len(sel)} unobservable draws (decided exactly); by Roth's theorem it can be missing only when the observable "
        "and unobservable parts share an eigenvalue (claim `appb.B11_B13`).",
        f"**Floating point agrees with exact arithmetic.** linalg.rank_decision gives the exact rank of every "
        f"controllability and observability matrix of the {len(facts)} draws: {'yes' if agree else 'NO'} "
        f"(smallest margin {margin:.3g}).",
        "**An observer does not need minimality.** The introduction's requirement is stronger than what is used: "
        "the Luenberger observer of a system that is observable but not controllable exists (claim "
        "`appb.observer_requires_minimality`); the functional observers of Chapters 2-6 are designed under their own "
        "rank and detectability conditions, not under minimality.",
    ]
