"""Figure C.1: the ideal sliding mode loop (C.1), (C.4), (C.5); also the loop drawn by Figure C.3."""

from __future__ import annotations

from . import schematic, style

__all__ = ["THESIS_CAPTION", "NOTE", "draw_loop", "make"]


THESIS_CAPTION = (
    "Block Diagram of ideal sliding mode control loop. A discontinuous controller forces the "
    "output $x(t)$ of the plant to exactly track the desired trajectory $x_d(t)$. No "
    "chattering occurs since the control loop is free of unmodelled dynamics"
)
NOTE = (
    "The loop of §C.1.2: the sliding variable s = x_d − x (C.4) drives the discontinuous controller "
    "w = M sign(s) (C.5), which acts directly (w = u, no actuator) on the plant "
    "x' = ax + d + bw (C.1). Drawn from these equations."
)


def draw_loop(d, x0: float, actuator: bool, y=1.2, yfb=0.25) -> None:
    """The sliding mode loop on diagram ``d``: controller, optional actuator (C.2), plant (C.1) from ``x0``.

    Parameters
    ----------
    d : schematic.Diagram
        Where to draw.
    x0 : float
        x position [in] of the plant's input gain b.
    actuator : bool
        Insert the actuator dynamics (C.2) between u and w (Figure C.3).
    """
    s = d.sum(0.6, y, {"w": "+", "s": "-"})
    ctl = d.block(1.45, y, "controller (C.5)\n" r"$M\,\mathrm{sign}(s)$", w=1.0, h=0.55)
    d.wire((0.05, y), s.w, label=r"$x_d$", pos=0.4)
    d.wire(s.e, ctl.w, label=r"$s$", pos=0.5)
    b = d.block(x0, y, r"$b$", w=0.4, h=0.32)
    if actuator:
        act = d.block(2.92, y, r"$\dfrac{\omega^2}{p^2 + 2\omega p + \omega^2}$", w=1.3, h=0.6)
        d.frame(2.17, 0.6, 3.67, 1.8, label="actuator (C.2)", loc="nw")
        d.wire(ctl.e, act.w, label=r"$u$", pos=0.5)
        d.wire(act.e, b.w, label=r"$w$", pos=0.45)
    else:
        d.wire(ctl.e, b.w, label=r"$w = u$", pos=0.5)
    sp = d.sum(x0 + 0.5, y, {"w": "+", "n": "+", "s": "+"})
    ip = d.integrator(x0 + 1.0, y)
    dx, do = d.dot(x0 + 1.4, y), d.dot(x0 + 1.72, y)
    a = d.block(ip.x, 0.72, r"$a$", w=0.4, h=0.3)
    d.wire(b.e, sp.w)
    d.wire((sp.x, 2.12), sp.n, label=r"$d(x,t)$", side="right", pos=0.08)
    d.wire(sp.e, ip.w)
    d.wire(ip.e, dx.c, arrow=False)
    d.wire(dx.c, (dx.x, a.y), a.e)
    d.wire(a.w, (sp.x, a.y), sp.s)
    d.wire(dx.c, do.c, arrow=False)
    d.wire(do.c, (do.x + 0.4, y), label=r"$x(t)$", pos=0.45)
    d.wire(do.c, (do.x, yfb), (s.x, yfb), s.s)
    d.frame(x0 - 0.35, 0.45, x0 + 1.56, 1.8, label="plant (C.1)", loc="nw")


def make(result, out_root, name: str) -> None:
    """Draw Figure C.1 (``result`` is unused) and write it with ``style.save``."""
    d = schematic.Diagram(5.35, 2.2)
    draw_loop(d, 2.9, actuator=False)
    style.save(d.fig, out_root, name)
