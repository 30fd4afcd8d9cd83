"""Figure 2.9: observer-based state feedback with the NESO and a profile generator (§2.3.5)."""

from __future__ import annotations

from . import schematic, style

__all__ = ["THESIS_CAPTION", "NOTE", "make"]


THESIS_CAPTION = "Observer Based State Feedback Control Configuration"
NOTE = (
    "The closed-loop test of §2.3.5 (after its reference [48]): a profile generator gives the desired "
    "state trajectory (trapezoidal profile), the state feedback controller (designed by the separation "
    "principle) acts on the reference minus the NESO estimates, and the NESO is driven by the control u "
    "and the noisy measured output; friction or a sinusoidal disturbance enters the plant (Figs 2.11, "
    "2.12). The text gives no equations, so we drew what it describes; whether the original also feeds "
    "back an extended-state (disturbance) estimate is not known."
)


def make(result, out_root, name: str) -> None:
    """Draw Figure 2.9 (``result`` is unused) and write it with ``style.save``."""
    d = schematic.Diagram(6.5, 2.8)
    yt, yo = 1.95, 0.8
    prof = d.block(0.75, yt, "Profile\ngenerator\n(trapezoidal)", w=1.05, h=0.72)
    s = d.sum(1.75, yt, {"w": "+", "s": "-"})
    ctl = d.block(2.6, yt, "State feedback\ncontroller", w=1.15, h=0.55)
    du = d.dot(3.45, yt)
    plant = d.block(4.3, yt, "Plant\n(motion\ntest bed)", w=0.95, h=0.72)
    sn = d.sum(5.25, yt, {"w": "+", "n": "+"})
    dy = d.dot(5.75, yt)
    neso = d.block(4.6, yo, "NESO (nonlinear extended\nstate observer)", w=1.9, h=0.55)
    d.wire(prof.e, s.w, label=r"$r$", pos=0.45)
    d.wire(s.e, ctl.w)
    d.wire(ctl.e, du.c, arrow=False, label=r"$u$")
    d.wire(du.c, plant.w)
    d.wire((plant.x, 2.6), plant.n, label="friction /\ndisturbance", side="right", pos=0.1)
    d.wire(plant.e, sn.w, label=r"$y$", pos=0.45)
    d.wire((sn.x, 2.6), sn.n, label="noise", side="right", pos=0.2)
    d.wire(sn.e, dy.c, arrow=False)
    d.wire(dy.c, (6.4, yt), label=r"$y_m$", pos=0.5)
    d.wire(du.c, (du.x, yo + 0.12), (neso.w[0], yo + 0.12))
    d.wire(dy.c, (dy.x, yo), neso.e)
    d.wire((neso.w[0], yo - 0.12), (s.x, yo - 0.12), s.s, label=r"$\hat x$ (estimated states)", pos=0.45, side="below")
    style.save(d.fig, out_root, name)
