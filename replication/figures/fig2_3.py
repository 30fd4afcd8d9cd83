"""Figure 2.3: exploded view of Darouach's functional observer (2.44)-(2.45) on the plant (2.8)-(2.9)."""

from __future__ import annotations

from . import schematic, style

__all__ = ["THESIS_CAPTION", "NOTE", "make"]


THESIS_CAPTION = "Exploded View of Darouach Functional Observer"
NOTE = (
    "The three areas the text of §2.2.3 names: blue, the system dynamics x' = Ax + Bu, y = Cx "
    "(2.8)-(2.9); red, the observer state w' = Nw + Jy + Hu (2.44); and the summing junction at the "
    "bottom left forming z\u0302 = w + Ey (2.45) (D = I in Darouach's method), which estimates Lx. "
    "Drawn from these equations; the grey of the output area is our choice (the text names no colour)."
)


def make(result, out_root, name: str) -> None:
    """Draw Figure 2.3 (``result`` is unused) and write it with ``style.save``."""
    d = schematic.Diagram(5.6, 3.45)
    ys, ya, yj, yr, yn, yz, ye = 2.85, 2.37, 1.8, 1.42, 1.0, 0.5, 0.2
    d.area(0.95, 2.07, 5.5, 3.3, "blue", "system dynamics\n(2.8)-(2.9)", loc="ne")
    d.area(0.95, 0.74, 5.5, 1.99, "red", "constructs\n" r"$w(t)$: (2.44)", loc="ne")
    d.area(0.3, 0.03, 5.5, 0.67, "grey", r"$\hat z = w + Ey$" "\n(2.45)", loc="ne")
    # system: x' = A x + B u, y = C x
    du = d.dot(0.6, ys)
    B = d.block(1.3, ys, r"$B$", w=0.45, h=0.34)
    s1 = d.sum(1.85, ys, {"w": "+", "s": "+"})
    i1 = d.integrator(2.4, ys)
    dx = d.dot(2.95, ys)
    C = d.block(3.5, ys, r"$C$", w=0.45, h=0.34)
    A = d.block(2.4, ya, r"$A$", w=0.45, h=0.32)
    dy = d.dot(4.25, ys)
    d.wire((0.05, ys), du.c, arrow=False, label=r"$u$", pos=0.4)
    d.wire(du.c, B.w)
    d.wire(B.e, s1.w)
    d.wire(s1.e, i1.w)
    d.wire(i1.e, dx.c, arrow=False, label=r"$x$")
    d.wire(dx.c, C.w)
    d.wire(dx.c, (dx.x, ya), A.e)
    d.wire(A.w, (s1.x, ya), s1.s)
    d.wire(C.e, dy.c, arrow=False, label=r"$y$")
    # observer state: w' = N w + J y + H u
    H = d.block(1.3, yr, r"$H$", w=0.45, h=0.34)
    s2 = d.sum(1.85, yr, {"w": "+", "n": "+", "s": "+"})
    i2 = d.integrator(2.4, yr)
    dw1, dw2 = d.dot(2.95, yr), d.dot(3.35, yr)
    J = d.block(3.5, yj, r"$J$", w=0.45, h=0.3)
    N = d.block(2.4, yn, r"$N$", w=0.45, h=0.32)
    dyj = d.dot(dy.x, yj)
    d.wire(du.c, (du.x, yr), H.w)
    d.wire(H.e, s2.w)
    d.wire(s2.e, i2.w)
    d.wire(i2.e, dw2.c, arrow=False, label=r"$w$", pos=0.3)
    d.wire(dy.c, dyj.c, arrow=False)
    d.wire(dyj.c, J.e)
    d.wire(J.w, (s2.x, yj), s2.n)
    d.wire(dw1.c, (dw1.x, yn), N.e)
    d.wire(N.w, (s2.x, yn), s2.s)
    # output: z^ = w + E y (bottom-left junction)
    sz = d.sum(0.75, yz, {"e": "+", "s": "+"})
    E = d.block(2.4, ye, r"$E$", w=0.45, h=0.28)
    d.wire(dw2.c, (dw2.x, yz), sz.e, label=r"$w$", seg=1, pos=0.3)
    d.wire(dyj.c, (dyj.x, ye), E.e, label=r"$y$", seg=1, pos=0.35)
    d.wire(E.w, (sz.x, ye), sz.s)
    d.wire(sz.w, (0.05, yz), label=r"$\hat z$", pos=0.5)
    style.save(d.fig, out_root, name)
