"""Figure C.2: ideal sliding mode in the first-order example of Appendix C (w = u)."""

from __future__ import annotations

from . import style

__all__ = ["make"]


def make(result, out_root, name: str) -> None:
    """(a) x and x_d; (b) sampled relay control (black band) with w_eq (C.15) dashed; (c) s.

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
    sim, eul, ts = d["ideal"], d["euler"], d["t_s"]
    t, x = sim.t, sim.x[:, 0]
    fig, ax = style.figure(1, 3, figsize=(10.5, 3.1))
    ax[0].plot(t, d["ideal_xd"], "--", color="C1", label=r"$x_d(t)=\sin t$")
    ax[0].plot(t, x, color="C0", label=r"$x(t)$")
    ax[0].set(xlabel="t [s]", ylabel=r"$x$, $x_d$ [-]", title="(a) output and desired output", ylim=(-1.15, 1.75))
    ax[0].legend(loc="upper center", ncol=2)
    ax[1].plot(eul["t"], eul["u"], color="k", lw=0.4, label=rf"$u(t)$, sampled every {eul['t'][1]:g} s")
    ax[1].plot(t, d["weq"], "--", color="w", lw=1.4, label=r"$w_{eq}(t)=g$ (C.15)")
    ax[1].set(xlabel="t [s]", ylabel=r"$u$, $w_{eq}$ [-]", title="(b) control and equivalent control", ylim=(-2.6, 3.9))
    leg = ax[1].legend(loc="upper center", facecolor="0.85")
    leg.get_lines()[1].set_color("0.3")
    ax[2].plot(t, sim.s[:, 0], color="C2")
    ax[2].plot([ts], [0.0], "o", color="k", ms=4)
    ax[2].annotate(f"$t_s$ = {ts:.4f} s", (ts, 0.0), textcoords="offset points", xytext=(8, -16))
    ax[2].set(xlabel="t [s]", ylabel=r"$s=x_d-x$ [-]", title="(c) sliding variable")
    style.tight_layout(fig)
    style.save(fig, out_root, name)
