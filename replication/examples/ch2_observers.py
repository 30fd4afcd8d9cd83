"""Chapter 2: the classical observers the thesis reviews — Luenberger (2.2)–(2.6),
functional observers and Theorem 2 (2.14), Darouach's design (§2.2.3), the reduced-order
observer (2.46)–(2.55) and Utkin's sliding-mode observer (2.60)–(2.74).

The baselines' claims come from :mod:`replication.examples.ch2_baselines`, Darouach's from
:mod:`replication.examples.ch2_darouach`; this module only assembles the chapter.
"""

from __future__ import annotations

from . import ch2_baselines, ch2_darouach
from ._common import ChapterResult

__all__ = ["run"]


def run() -> ChapterResult:
    """Every Chapter 2 claim recomputed (baselines, Darouach, the closed loop).

    Returns
    -------
    ChapterResult
    """
    rc = ch2_baselines.ch2_baseline_recomputed()
    rc.update(ch2_darouach.example_claims())
    rc.update(ch2_darouach.lemma_claims(ch2_darouach.lemma_campaign()))
    rc["ch2.closed_loop_2_31"] = ch2_darouach.closed_loop_claim()
    return ChapterResult(
        "ch2",
        "Chapter 2: observers review",
        rc,
        list(ch2_baselines.ASSUMPTIONS) + ch2_darouach.ASSUMPTIONS,
        [],
        ch2_baselines.ch2_baseline_findings(),
    )
