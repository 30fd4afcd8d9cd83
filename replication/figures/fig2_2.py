"""Figure 2.2: the feedback law Lx realised by a functional observer, (2.8)-(2.13)."""

from __future__ import annotations

from . import schematic, style

__all__ = ["THESIS_CAPTION", "NOTE", "make"]


THESIS_CAPTION = "Feedback Control Law $Lx$ Implemented by a Functional Observer"
NOTE = (
    "The plant (2.8)-(2.9) and the functional observer (2.11)-(2.12), driven by u and y, whose output "
    "z\u0302 estimates Lx (2.10), (2.13) and is fed straight back as u = z\u0302, the law u = Lx "
    "behind (2.27)-(2.29) ((2.26) prints u = -(Dw + Ey), against the signs of (2.27)-(2.29)). "
    "Drawn from the equations and the text."
)


def make(result, out_root, name: str) -> None:
    """Draw Figure 2.2 (``result`` is unused) and write it with ``style.save``."""
    d = schematic.Diagram(6.5, 2.75)
    yt, yb, yo, yr, xl = 2.25, 1.58, 0.82, 0.22, 0.4
    plant = d.block(3.0, yt, "Plant (2.8)-(2.9)\n" r"$\dot x = Ax + Bu,\ \ y = Cx$", w=2.2, h=0.6)
    dyn = d.block(2.3, yo, r"$\dot w = Nw + Jy + Hu$" "\n(2.11)", w=1.5, h=0.5)
    out = d.block(4.15, yo, r"$\hat z = Dw + Ey$" "\n(2.12)", w=1.2, h=0.5)
    su, sy, sz = d.dot(1.0, yt), d.dot(4.95, yt), d.dot(5.25, yo)
    d.wire(su.c, plant.w)
    d.wire(plant.e, sy.c, arrow=False)
    d.wire(sy.c, (6.35, yt), label=r"$y$", pos=0.6)
    d.wire(su.c, (su.x, yo), dyn.w, label=r"$u$", seg=1, pos=0.45)
    dyb = d.dot(out.x, yb)
    d.wire(sy.c, (sy.x, yb), dyb.c, arrow=False, label=r"$y$", seg=1, pos=0.3)
    d.wire(dyb.c, (dyn.x, yb), dyn.n)
    d.wire(dyb.c, out.n)
    d.wire(dyn.e, out.w, label=r"$w$", pos=0.5)
    d.wire(out.e, sz.c, arrow=False)
    d.wire(sz.c, (6.35, yo), label=r"$\hat z \to Lx$", pos=0.55)
    d.wire(
        sz.c, (sz.x, yr), (xl, yr), (xl, yt), su.c, arrow=False, label=r"$u = \hat z$", seg=2, side="right", pos=0.55
    )
    d.frame(1.45, 0.42, 4.9, 1.4, label="functional observer", loc="nw")
    style.save(d.fig, out_root, name)
