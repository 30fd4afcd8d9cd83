"""Figure 2.1: observation of the entire state vector, (2.2)-(2.6)."""

from __future__ import annotations

from . import schematic, style

__all__ = ["THESIS_CAPTION", "NOTE", "make"]


THESIS_CAPTION = "Observation of the Entire State Vector"
NOTE = (
    "The free plant x' = Ax with the single output y = a'x (2.2) (printed garbled as "
    "'x' = Ax - ay = a'x') drives the observer z' = Bz + by (2.3); with B = A - ba' (2.6), i.e. T = I "
    "in (2.5), the observer state z equals the plant state x after the initial transient."
)


def make(result, out_root, name: str) -> None:
    """Draw Figure 2.1 (``result`` is unused) and write it with ``style.save``."""
    d = schematic.Diagram(6.5, 2.75)
    yp, ypf, yo, yof = 2.05, 1.5, 0.95, 0.42
    # plant (2.2): x' = A x, y = a' x
    ip = d.integrator(1.3, yp)
    dx = d.dot(1.95, yp)
    ap = d.block(2.4, yp, r"$a'$", w=0.5, h=0.36)
    A = d.block(1.3, ypf, r"$A$", w=0.5, h=0.34)
    d.wire(ip.e, dx.c, arrow=False, label=r"$x$", pos=0.5)
    d.wire(dx.c, ap.w)
    d.wire(dx.c, (dx.x, ypf), A.e)
    d.wire(A.w, (0.7, ypf), (0.7, yp), ip.w, label=r"$\dot x$", seg=2, pos=0.5)
    d.frame(0.45, 1.2, 2.85, 2.6, label="plant (2.2)", loc="nw")
    # observer (2.3): z' = B z + b y
    dy = d.dot(3.6, yp)
    b = d.block(4.1, yo, r"$b$", w=0.45, h=0.36)
    s = d.sum(4.65, yo, {"w": "+", "s": "+"})
    io = d.integrator(5.1, yo)
    dz = d.dot(5.65, yo)
    B = d.block(5.1, yof, r"$B = A - ba'$", w=0.95, h=0.34)
    d.wire(ap.e, dy.c, arrow=False, label=r"$y = a'x$", pos=0.58)
    d.wire(dy.c, (6.35, yp), label=r"$y$", pos=0.7)
    d.wire(dy.c, (dy.x, yo), b.w)
    d.wire(b.e, s.w)
    d.wire(s.e, io.w, label=r"$\dot z$", pos=0.45)
    d.wire(io.e, dz.c, arrow=False)
    d.wire(dz.c, (6.35, yo), label=r"$z \to x$", pos=0.72)
    d.wire(dz.c, (dz.x, yof), B.e)
    d.wire(B.w, (s.x, yof), s.s)
    d.frame(3.8, 0.12, 5.88, 1.32, label="observer (2.3), (2.6)", loc="nw")
    style.save(d.fig, out_root, name)
