"""Figure 4.1: the speed-sensorless PMSM drive with the sliding mode functional observer, as simulated here."""

from __future__ import annotations

from . import schematic, style

__all__ = ["THESIS_CAPTION", "NOTE", "make"]


THESIS_CAPTION = "Complete simulation model in block diagram form"
NOTE = (
    "The closed loop as this project simulates it (§4.4.5): a PI speed controller acting on "
    "ω_ref − ω\u0302 gives i_q,ref (i_d,ref = 0); PI current controllers give u'_d, u'_q; the decoupling "
    "(4.55), evaluated with ω\u0302 and the measured currents, gives u_d, u_q for the nonlinear PMSM "
    "(4.54a,b), (4.53c,d) (the sign of (4.53b)'s ωL_d i_d term corrected, as in replication/simulate/pmsm.py) with "
    "load torque T_l; the sliding mode functional observer (4.4)-(4.5), driven by y = [i_d, i_q] and "
    "u' = [u'_d, u'_q], returns z\u0302 = [î_q, ω\u0302] with the switching term Γ sgn(e_y), "
    "e_y = Gy − Kz\u0302 (4.12). The labelled variant of the report feeds the machine's ω to the "
    "decoupling instead. The thesis' figure is missing from the text, so this is our model, "
    "not a copy of the original."
)


def _controllers(d, yd, yq):
    """Speed and current loops (top rows); returns the PI output blocks and the speed junction."""
    sw = d.sum(0.55, yq, {"w": "+", "s": "-"})
    piw = d.block(1.3, yq, "PI speed", w=0.85, h=0.38)
    sd, sq = d.sum(2.35, yd, {"w": "+", "s": "-"}), d.sum(2.35, yq, {"w": "+", "s": "-"})
    pid, piq = d.block(3.0, yd, r"PI $d$", w=0.7, h=0.38), d.block(3.0, yq, r"PI $q$", w=0.7, h=0.38)
    d.wire((0.05, yq), sw.w, label=r"$\omega_{ref}$", pos=0.35)
    d.wire(sw.e, piw.w)
    d.wire(piw.e, sq.w, label=r"$i_{q,ref}$", pos=0.5)
    d.wire((1.65, yd), sd.w, label=r"$i_{d,ref} = 0$", pos=0.3)
    d.wire(sd.e, pid.w)
    d.wire(sq.e, piq.w)
    d.wire((sd.x, yd - 0.36), sd.s, label=r"$i_d$", side="left", pos=0.3)
    d.wire((sq.x, yq - 0.36), sq.s, label=r"$i_q$", side="left", pos=0.3)
    return sw, pid, piq


def make(result, out_root, name: str) -> None:
    """Draw Figure 4.1 (``result`` is unused) and write it with ``style.save``."""
    d = schematic.Diagram(7.0, 4.2)
    yd, yq, yc, yo, yg, ye = 3.65, 3.05, 3.35, 1.62, 1.02, 0.42
    sw, pid, piq = _controllers(d, yd, yq)
    dec = d.block(
        4.75,
        yc,
        "Decoupling (4.55)\n"
        r"$u_d = u_d' - L_q\hat\omega i_q$"
        "\n"
        r"$u_q = u_q' + L_d\hat\omega i_d$",
        w=1.5,
        h=0.95,
    )
    pm = d.block(6.2, yc, "PMSM\n(4.54a,b),\n(4.53c,d)", w=0.8, h=0.95)
    dud, duq = d.dot(3.5, yd), d.dot(3.7, yq)
    d.wire(pid.e, dud.c, arrow=False)
    d.wire(dud.c, (dec.w[0], yd))
    d.wire(piq.e, duq.c, arrow=False)
    d.wire(duq.c, (dec.w[0], yq))
    d.wire((dec.e[0], yd), (pm.w[0], yd), label=r"$u_d$", pos=0.5)
    d.wire((dec.e[0], yq), (pm.w[0], yq), label=r"$u_q$", pos=0.5)
    d.wire((pm.x, 4.15), pm.n, label=r"$T_l$", side="right", pos=0.2)
    # sliding mode functional observer (4.4)-(4.5) with e_y = G y - K z^ (4.12)
    d.frame(1.5, 0.04, 6.62, 2.25, label="sliding mode functional observer (4.4)-(4.6)", loc="sw")
    obs = d.block(
        3.7,
        yo,
        r"$\dot w = Nw + Jy + Hu' + \Gamma\,\mathrm{sgn}(e_y)$  (4.4)"
        "\n"
        r"$\hat z = w + Ey$  (4.5)",
        w=2.75,
        h=0.6,
    )
    d.wire(dud.c, (dud.x, obs.n[1]), label=r"$u_d'$", side="left", pos=0.9)
    d.wire(duq.c, (duq.x, obs.n[1]), label=r"$u_q'$", side="right", pos=0.85)
    dy = d.dot(6.0, yo)
    d.wire(pm.e, (6.85, yc), (6.85, yo), dy.c, arrow=False)
    d.wire(dy.c, obs.e, label=r"$y = [i_d,\ i_q]$", pos=0.5)
    dz = d.dot(1.85, yo)
    d.wire(obs.w, dz.c, arrow=False, label=r"$\hat z$", pos=0.5)
    d.wire(dz.c, (sw.x, yo), sw.s, label=r"$\hat\omega$", seg=1, side="right", pos=0.5)
    # the decoupling (4.55) is evaluated with ω̂ (from the observer) and the measured currents (from y)
    yw, yi = 2.45, 2.62
    dw_, di_ = d.dot(sw.x, yw), d.dot(6.85, yi)
    d.wire(dw_.c, (dec.x - 0.3, yw), (dec.x - 0.3, dec.s[1]), label=r"$\hat\omega$", seg=1, side="left", pos=0.35)
    d.wire(di_.c, (dec.x + 0.3, yi), (dec.x + 0.3, dec.s[1]), label=r"$i_d,\ i_q$", seg=0, side="below", pos=0.5)
    se = d.sum(4.3, ye, {"w": "-", "e": "+"})
    K = d.block(2.75, ye, r"$K$ (4.11)", w=0.75, h=0.3)
    G = d.block(5.25, ye, r"$G$ (4.10)", w=0.75, h=0.3)
    gam = d.block(se.x, yg, r"$\Gamma\,\mathrm{sgn}(\cdot)$", w=0.85, h=0.3)
    d.wire(dz.c, (dz.x, ye), K.w, label=r"$\hat z = [\hat i_q,\ \hat\omega]$", side="right", pos=0.4)
    d.wire(K.e, se.w)
    d.wire(dy.c, (dy.x, ye), G.e)
    d.wire(G.w, se.e)
    d.wire(se.n, gam.s, label=r"$e_y = Gy - K\hat z$ (4.12)", side="left", pos=0.55)
    d.wire(gam.n, (gam.x, obs.s[1]))
    style.save(d.fig, out_root, name)
