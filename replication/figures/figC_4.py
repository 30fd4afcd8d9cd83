"""Figure C.4: chattering of the Appendix C example with the second-order actuator (C.2)."""

from __future__ import annotations

from . import style

__all__ = ["make"]

U_WINDOW = (0.0, 2.0)  # panel (b): long enough to show several switches, short enough to see the lag


def make(result, out_root, name: str) -> None:
    """(a) x and x_d; (b) u (solid) and w (dotted) on [0, 2] s; (c) s; (d) s for several ω.

    Parameters
    ----------
    result : ChapterResult
        From :func:`replication.examples.appc.run` (draws ``result.data`` only).
    out_root : path-like
        Figures go to ``<out_root>/figures/{pdf,svg}/<name>``.
    name : str
        File stem.
    """
    d = result.data
    sim, M = d["actuator"], d["M"]
    t = sim.t
    fig, ax = style.figure(2, 2, figsize=(10.0, 6.0))
    ax = ax.ravel()
    ax[0].plot(t, d["act_xd"], "--", color="C1", label=r"$x_d(t)$")
    ax[0].plot(t, sim.x[:, 0], color="C0", lw=0.9, label=r"$x(t)$")
    ax[0].set(
        xlabel="t [s]",
        ylabel=r"$x$, $x_d$ [-]",
        ylim=(-1.15, 1.75),
        title=rf"(a) output and desired output, $\omega$ = {d['omega']:g}",
    )
    ax[0].legend(loc="upper center", ncol=2)
    win = (t >= U_WINDOW[0]) & (t <= U_WINDOW[1])
    ax[1].step(t[win], M * sim.sigma[win, 0], where="pre", color="k", lw=1.0, label=r"control $u(t)$")
    ax[1].plot(t[win], sim.x[win, 1], ":", color="C3", lw=1.6, label=r"actuator output $w(t)$")
    ax[1].set(xlabel="t [s]", ylabel=r"$u$, $w$ [-]", title="(b) control and actuator output", ylim=(-2.6, 3.4))
    ax[1].legend(loc="upper center", ncol=2)
    ax[2].plot(t, sim.s[:, 0], color="C2", lw=0.8)
    ax[2].set(
        xlabel="t [s]",
        ylabel=r"$s=x_d-x$ [-]",
        title="(c) sliding variable: no sliding, chattering",
        ylim=(-0.15, 0.15),
    )
    z0, z1 = d["zoom"]
    for i, (om, bsim) in enumerate(sorted(d["bandwidth"].items())):
        sel = (bsim.t >= z0) & (bsim.t <= z1)
        st = d["stats"][om]
        ax[3].plot(
            bsim.t[sel],
            bsim.s[sel, 0],
            color=f"C{i}",
            lw=1.0,
            label=rf"$\omega$ = {om:g}:" "\n" rf"{st['frequency']:.3g} Hz, max|s| = {st['amplitude']:.2g}",
        )
    ax[3].set(xlabel="t [s]", ylabel=r"$s$ [-]", title=r"(d) larger bandwidth: faster, smaller, not removed")
    style.legend_outside(ax[3])
    style.tight_layout(fig)
    style.save(fig, out_root, name)
