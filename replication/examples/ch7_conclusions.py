"""Chapter 7: the conclusions, checked against what the earlier chapters showed.

A summary statement about an earlier chapter is judged by the verdicts of the claims it
summarises (``derived_from`` in ``claims/ch7.toml``, rule :func:`replication.claims.derive`),
so it is evaluated after those chapters (:data:`SOURCES`); it is shown with them and not
counted.  The two statements about the observers' structure are checked on the designs of
§3.4 and §6.4, the description of Chapter 6's special cases on its claims registry.
"""

from __future__ import annotations

import re

from ..claims import Recomputed, derive, load
from . import ch3_neutral, ch6_seventh_order
from ._common import ChapterResult

__all__ = ["run", "SOURCES", "structure_claims"]

#: the chapters whose verdicts Chapter 7's summaries are judged by
SOURCES = ("ch3", "ch4", "ch5", "ch6")
#: names of the observer's input channels that would be derivatives of the output
_DERIVATIVE_CHANNELS = ("ydot", "dy", "y_dot")


def structure_claims() -> dict[str, Recomputed]:
    """Order and inputs of the §3.4 and §6.4 observers, read off the designs.

    Returns
    -------
    dict[str, Recomputed]
        Claim id -> its recomputed value.
    """
    designs = {
        "§3.4": (ch3_neutral.system(), ch3_neutral.thesis_design()),
        "§6.4": (ch6_seventh_order.system(), ch6_seventh_order.thesis_design()),
    }
    orders = {k: (d.N.shape, s.p, s.n) for k, (s, d) in designs.items()}
    inputs = {k: [name for name, _ in d.spec.input_channels] for k, (_, d) in designs.items()}
    square_p = all(shape == (p, p) for shape, p, _ in orders.values())
    no_derivative = not any(c in _DERIVATIVE_CHANNELS for chans in inputs.values() for c in chans)
    ch3_shape, ch3_p, ch3_n = orders["§3.4"]
    return {
        "ch7.ch3_low_order": Recomputed(
            bool(ch3_p <= ch3_n and no_derivative),
            display=f"§3.4: observer order p = {ch3_p} (the dimension of z) with n = {ch3_n}, so no reduction on the "
            f"example itself; inputs {', '.join(inputs['§3.4'])} (no derivative of y)",
            note="The order is that of the functional, p ≤ n; on the thesis' example p = n.",
        ),
        "ch7.order_equals_p": Recomputed(
            bool(square_p),
            display="; ".join(f"{k}: N is {shape[0]}×{shape[1]}, p = {p}" for k, (shape, p, _) in orders.items()),
        ),
        "ch7.ch6_special_cases": special_cases_claim(),
    }


def special_cases_claim() -> Recomputed:
    """'Three special cases ... were also investigated': the special cases of §6.3 as transcribed
    in Chapter 6's claims (each with its corollary, judged there)."""
    cases = sorted({m for c in load("ch6") for m in re.findall(r"Special Case (\d+)", c.where)})
    claims_of = {k: [c.id for c in load("ch6") if f"Special Case {k}" in c.where] for k in cases}
    return Recomputed(
        len(cases) == 3,
        display=f"§6.3 has {len(cases)} special cases: "
        + "; ".join(f"Special Case {k} ({', '.join(v)})" for k, v in claims_of.items()),
        note="Whether their conditions are correct is judged by the corollaries themselves, not here.",
    )


def run(verdicts: dict) -> ChapterResult:
    """Chapter 7's claims, given the verdicts of the chapters in :data:`SOURCES`.

    Parameters
    ----------
    verdicts : dict[str, Verdict]
        Claim id → verdict, for at least every claim a summary is derived from.

    Returns
    -------
    ChapterResult
    """
    rc = structure_claims()
    for claim in load("ch7"):
        if claim.derived_from:
            rc[claim.id] = derive(claim, verdicts)
    return ChapterResult("ch7", "Chapter 7: conclusions", rc, [], [])
