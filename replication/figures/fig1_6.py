"""Figure 1.6: the SRM sliding mode observer (1.6)-(1.8) with the error function (A.9)-(A.12)."""

from __future__ import annotations

from . import schematic, style

__all__ = ["THESIS_CAPTION", "NOTE", "make"]


THESIS_CAPTION = "Block Diagram of the SRM Sliding Mode Observer"
NOTE = (
    "The observer (1.7)-(1.8): the phase flux λ_n from the measured v_n, i_n by (1.6) is compared "
    "with the model flux λ\u0302_n(i_n, θ\u0302) of (A.11); the error function e_f of (A.9), with "
    "f_n = cos θ (A.12) and f'_n its derivative (A.10) at θ\u0302, is switched by sgn and scaled by "
    "K_θ and K_ω, and two integrators give ω\u0302 and θ\u0302, which is fed back to the flux model "
    "and the error function. Drawn from these equations; the layout of the original is not known."
)


def make(result, out_root, name: str) -> None:
    """Draw Figure 1.6 (``result`` is unused) and write it with ``style.save``."""
    d = schematic.Diagram(7.0, 3.35)
    yfb, ytop, ym, yc, yo = 3.1, 2.62, 1.8, 0.85, 0.3
    flux = d.block(1.25, ym, r"$\lambda_n=\int_0^t (v_n - R_n i_n)\,d\xi$" "\n(1.6)", w=1.3, h=0.6)
    model = d.block(2.35, ytop, r"$\hat\lambda_n(i_n, \hat\theta)$" "\n(A.11)", w=1.1, h=0.5)
    s2 = d.sum(2.35, ym, {"w": "+", "n": "-"})
    ef = d.block(
        3.4,
        ym,
        r"$\Sigma_n\, f_n'(\hat\theta)\,(\lambda_n-\hat\lambda_n)$"
        "\n"
        r"(A.9), $f_n=\cos\theta$",
        w=1.25,
        h=0.6,
    )
    sg = d.block(4.62, ym, r"$\mathrm{sgn}$", w=0.46, h=0.38)
    dsg = d.dot(5.0, ym)
    kth = d.block(5.45, ym, r"$K_\theta$", w=0.42, h=0.36)
    kom = d.block(dsg.x, 1.3, r"$K_\omega$", w=0.42, h=0.36)
    iom = d.integrator(5.35, yc)
    dom = d.dot(5.7, yc)
    s3 = d.sum(6.0, yc, {"w": "+", "n": "+"})
    ith = d.integrator(6.33, yc)
    dth = d.dot(6.68, yc)
    dfb = d.dot(ef.x, yfb)
    # measurements and flux comparison
    d.wire((0.05, ym - 0.12), (flux.w[0], ym - 0.12), label=r"$v_n$", pos=0.25)
    din = d.dot(0.42, ytop)
    d.wire((0.05, ytop), din.c, arrow=False, label=r"$i_n$", pos=0.45)
    d.wire(din.c, (din.x, ym + 0.1), (flux.w[0], ym + 0.1))
    d.wire(din.c, model.w)
    d.wire(flux.e, s2.w, label=r"$\lambda_n$", pos=0.45)
    d.wire(model.s, s2.n, label=r"$\hat\lambda_n$", side="right")
    d.wire(s2.e, ef.w)
    d.wire(ef.e, sg.w, label=r"$e_f$", pos=0.45)
    d.wire(sg.e, dsg.c, arrow=False)
    # gains and integrators (1.7)-(1.8)
    d.wire(dsg.c, kth.w)
    d.wire(kth.e, (s3.x, ym), s3.n)
    d.wire(dsg.c, kom.n)
    d.wire(kom.s, (kom.x, yc), iom.w, label=r"$\dot{\hat\omega}$", seg=1, pos=0.4)
    d.wire(iom.e, dom.c, arrow=False, label=r"$\hat\omega$", pos=0.45)
    d.wire(dom.c, s3.w)
    d.wire(s3.e, ith.w)
    d.wire(ith.e, dth.c, arrow=False)
    d.wire(dth.c, (6.95, yc), label=r"$\hat\theta$", pos=0.55)
    d.wire(dom.c, (dom.x, yo), (6.95, yo), label=r"$\hat\omega$", seg=1, pos=0.85)
    # position estimate fed back to the flux model and the error function
    d.wire(dth.c, (dth.x, yfb), dfb.c, arrow=False, label=r"$\hat\theta$ fed back", seg=1, pos=0.45)
    d.wire(dfb.c, (model.x, yfb), model.n)
    d.wire(dfb.c, ef.n)
    style.save(d.fig, out_root, name)
