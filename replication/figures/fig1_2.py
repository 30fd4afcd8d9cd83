"""Figure 1.2: observer-based state feedback u = F x̂ (§1.1)."""

from __future__ import annotations

from . import schematic, style

__all__ = ["THESIS_CAPTION", "NOTE", "make"]


THESIS_CAPTION = "Closed-Loop Observer-based Control System"
NOTE = (
    "The loop of §1.1: the plant (2.8)-(2.9) driven by u(t); the observer, driven by u(t) and y(t), "
    "gives x\u0302(t), and the gain F closes the loop with u(t) = F x\u0302(t) in place of the "
    "unavailable u(t) = F x(t); observer and F together form the feedback compensator (dashed). "
    "The text gives no equations for this figure, so we drew what it describes."
)


def make(result, out_root, name: str) -> None:
    """Draw Figure 1.2 (``result`` is unused) and write it with ``style.save``."""
    d = schematic.Diagram(6.5, 2.9)
    yt, yo, yf, xl = 2.4, 1.25, 0.45, 0.45
    plant = d.block(3.25, yt, "System\n" r"$\dot x = Ax + Bu,\ \ y = Cx$", w=2.2, h=0.62)
    obs = d.block(3.25, yo, "Observer\n" r"$\hat x(t) \to x(t)$", w=1.7, h=0.56)
    gain = d.block(3.25, yf, r"$F$", w=0.6, h=0.38)
    su, sy = d.dot(1.35, yt), d.dot(4.75, yt)
    d.wire(gain.w, (xl, yf), (xl, yt), su.c, arrow=False, label=r"$u(t) = F\hat x(t)$", seg=1, side="right")
    d.wire(su.c, plant.w)
    d.wire(plant.e, sy.c, arrow=False)
    d.wire(sy.c, (6.25, yt), label=r"$y(t)$", pos=0.6)
    d.wire(su.c, (su.x, yo), obs.w, label=r"$u(t)$", seg=1, pos=0.3)
    d.wire(sy.c, (sy.x, yo), obs.e, label=r"$y(t)$", seg=1, pos=0.45)
    d.wire(obs.s, gain.n, label=r"$\hat x(t)$")
    d.frame(2.0, 0.1, 5.3, 1.72, label="linear feedback compensator", loc="nw")
    style.save(d.fig, out_root, name)
