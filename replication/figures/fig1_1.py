"""Figure 1.1: the open-loop state reconstruction configuration (§1.1)."""

from __future__ import annotations

from . import schematic, style

__all__ = ["THESIS_CAPTION", "NOTE", "make"]


THESIS_CAPTION = "Open-Loop System Configuration"
NOTE = (
    "The plant (2.8)-(2.9) driven by u(t) with output y(t), and an observer (state reconstructor) "
    "driven by both u(t) and y(t) producing the estimate x\u0302(t), as §1.1 describes; the text "
    "gives no equations for this figure, so we drew what it describes."
)


def make(result, out_root, name: str) -> None:
    """Draw Figure 1.1 (``result`` is unused) and write it with ``style.save``."""
    d = schematic.Diagram(6.5, 2.4)
    ys, yo = 1.75, 0.6
    plant = d.block(2.9, ys, "System\n" r"$\dot x = Ax + Bu,\ \ y = Cx$", w=2.2, h=0.62)
    obs = d.block(3.3, yo, "Observer (state reconstructor)\n" r"estimate $\hat x(t)$ of $x(t)$", w=2.3, h=0.62)
    su, sy = d.dot(1.0, ys), d.dot(4.15, ys)
    d.wire((0.25, ys), su.c, arrow=False, label=r"$u(t)$", pos=0.45)
    d.wire(su.c, plant.w)
    d.wire(plant.e, sy.c, arrow=False)
    d.wire(sy.c, (6.25, ys), label=r"$y(t)$", pos=0.6)
    d.wire(su.c, (su.x, yo), obs.w)
    d.wire(sy.c, (sy.x, obs.n[1]))
    d.wire(obs.e, (6.25, yo), label=r"$\hat x(t)$", pos=0.6)
    style.save(d.fig, out_root, name)
