"""Figure C.3: the sliding mode loop with the actuator dynamics (C.2) between u and w."""

from __future__ import annotations

from . import schematic, style
from .figC_1 import draw_loop

__all__ = ["THESIS_CAPTION", "NOTE", "make"]


THESIS_CAPTION = (
    "Control loop with actuator dynamics in ideal control design. Sliding mode does not occur "
    "since the actuator dynamics are excited by the fast switching of the discontinuous "
    "controller, leading to chattering in the loop"
)
NOTE = (
    "The loop of Figure C.1 (C.1), (C.4), (C.5) with the second-order actuator "
    "w = ω²/(p² + 2ωp + ω²) u (C.2), p the Laplace variable, between the controller output u and "
    "the plant input w (§C.1.3). Drawn from these equations."
)


def make(result, out_root, name: str) -> None:
    """Draw Figure C.3 (``result`` is unused) and write it with ``style.save``."""
    d = schematic.Diagram(6.5, 2.2)
    draw_loop(d, 4.35, actuator=True)
    style.save(d.fig, out_root, name)
