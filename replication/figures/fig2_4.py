"""Figure 2.4: state feedback through the reduced-order observer (2.46)-(2.54)."""

from __future__ import annotations

from . import schematic, style

__all__ = ["THESIS_CAPTION", "NOTE", "make"]


THESIS_CAPTION = "Schematic of a Reduced-Order Observer"
NOTE = (
    "The partitioned plant (2.46) with y = x_m (2.47) and the reduced-order observer "
    "z' = Fz + Gy + Hu (2.53d), F, G, H from (2.54); the unmeasured states are read off as "
    "x\u0302_u = z + Ly, the relation (2.52a) and (2.53a) use (the printed (2.51), 'z = x\u0302_u = Ly', "
    "is garbled), and the controller receives y together with x\u0302_u. The text does not give "
    "the control law, so the controller is drawn as a block."
)


def make(result, out_root, name: str) -> None:
    """Draw Figure 2.4 (``result`` is unused) and write it with ``style.save``."""
    d = schematic.Diagram(6.5, 3.4)
    yt, yg, yl, yo, yf, yc, yr, xl = 3.0, 2.45, 2.12, 1.8, 1.33, 1.2, 0.25, 0.3
    plant = d.block(2.6, yt, "Plant (2.46)\n" r"$y = x_m$ (2.47)", w=1.9, h=0.55)
    du, dy = d.dot(0.75, yt), d.dot(4.1, yt)
    d.wire(du.c, plant.w)
    d.wire(plant.e, dy.c, arrow=False)
    # observer (2.53d) and x_u^ = z + L y
    H = d.block(1.3, yo, r"$H$", w=0.42, h=0.32)
    s = d.sum(1.85, yo, {"w": "+", "n": "+", "s": "+"})
    iz = d.integrator(2.4, yo)
    dz = d.dot(2.95, yo)
    F = d.block(2.4, yf, r"$F$", w=0.42, h=0.3)
    G = d.block(2.95, yg, r"$G$", w=0.42, h=0.3)
    L = d.block(dy.x, yl, r"$L$", w=0.42, h=0.28)
    sx = d.sum(dy.x, yo, {"w": "+", "n": "+"})
    dg = d.dot(dy.x, yg)
    d.wire(du.c, (du.x, yo), H.w, label=r"$u$", seg=1, pos=0.5)
    d.wire(H.e, s.w)
    d.wire(s.e, iz.w)
    d.wire(iz.e, dz.c, arrow=False, label=r"$z$", pos=0.5)
    d.wire(dz.c, sx.w)
    d.wire(dz.c, (dz.x, yf), F.e)
    d.wire(F.w, (s.x, yf), s.s)
    d.wire(dy.c, dg.c, arrow=False)
    d.wire(dg.c, G.e)
    d.wire(G.w, (s.x, yg), s.n)
    d.wire(dg.c, L.n)
    d.wire(L.s, sx.n)
    d.frame(1.0, 0.95, 4.42, 2.68, label=r"reduced-order observer (2.53d), $\hat x_u = z + Ly$", loc="sw")
    # controller fed with the measured y and the estimated x_u
    ctl = d.block(5.6, yc, "Controller\n" r"$[\,y;\ \hat x_u\,]$", w=1.2, h=0.6)
    d.wire(dy.c, (ctl.x, yt), ctl.n, label=r"$y = x_m$", pos=0.45)
    d.wire(sx.e, (4.7, yo), (4.7, yc), ctl.w, label=r"$\hat x_u$", seg=1, pos=0.5)
    d.wire(ctl.s, (ctl.x, yr), (xl, yr), (xl, yt), du.c, arrow=False, label=r"$u$", seg=2, side="right")
    style.save(d.fig, out_root, name)
