"""Figure 2.8: estimation errors of the HGO, SMO and NESO, with the inertia doubled (§2.3.5,
after [48]), regenerated on substitute data (see ``examples/ch2_comparison/``)."""

from __future__ import annotations

from .fig2_6 import draw_open_loop

__all__ = ["make", "THESIS_CAPTION"]

THESIS_CAPTION = "Estimated error with 100% change of inertia"


def make(result, out_root, name: str) -> None:
    """Draw Figure 2.8 (inertia test) and write it with ``style.save``.

    Parameters
    ----------
    result : ChapterResult
        From :func:`replication.examples.ch2_comparison.run` (draws ``result.data`` only).
    out_root : path-like
    name : str
    """
    draw_open_loop(result, out_root, name, "inertia", THESIS_CAPTION)
