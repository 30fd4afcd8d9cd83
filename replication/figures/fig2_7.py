"""Figure 2.7: estimation errors of the HGO, SMO and NESO, with 0.5 N m Coulomb friction (§2.3.5,
after [48]), regenerated on substitute data (see ``examples/ch2_comparison/``)."""

from __future__ import annotations

from .fig2_6 import draw_open_loop

__all__ = ["make", "THESIS_CAPTION"]

THESIS_CAPTION = "Estimation error of the plant with 0.5N-m coulomb friction"


def make(result, out_root, name: str) -> None:
    """Draw Figure 2.7 (friction test) and write it with ``style.save``.

    Parameters
    ----------
    result : ChapterResult
        From :func:`replication.examples.ch2_comparison.run` (draws ``result.data`` only).
    out_root : path-like
    name : str
    """
    draw_open_loop(result, out_root, name, "friction", THESIS_CAPTION)
