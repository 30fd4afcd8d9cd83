"""Figure 2.12: responses of the SMO- and NESO-based control systems with a sinusoidal load torque (§2.3.5,
after [48]), regenerated on substitute data (see ``examples/ch2_comparison/``)."""

from __future__ import annotations

from .fig2_10 import draw_closed_loop

__all__ = ["make", "THESIS_CAPTION"]

THESIS_CAPTION = "Simulation results with sinusoid disturbance"


def make(result, out_root, name: str) -> None:
    """Draw Figure 2.12 (sinusoid test) and write it with ``style.save``.

    Parameters
    ----------
    result : ChapterResult
        From :func:`replication.examples.ch2_comparison.run` (draws ``result.data`` only).
    out_root : path-like
    name : str
    """
    draw_closed_loop(result, out_root, name, "sinusoid", THESIS_CAPTION)
