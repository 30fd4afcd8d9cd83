"""Beyond the thesis: the margin of the derived LMI of Condition C against the Lipschitz
constant γ for the robot's two functionals, with γ* (bisection) marked."""

from __future__ import annotations

from . import style

__all__ = ["make"]


def make(result, out_root, name: str) -> None:
    """Margin t(γ) (0: infeasible) for z = (x3, x4) and z = (x2, x3, x4); γ*, 0.333, 3.33 and γ = 1.

    Parameters
    ----------
    result : ChapterResult
        From :func:`replication.examples.ch5_lipschitz.run` (draws ``result.data["margin"]`` only).
    out_root : path-like
    name : str
        File stem.
    """
    d = result.data["margin"]
    g = d["grid"]
    fig, ax = style.figure(1, 1, figsize=(6.4, 3.6))
    ax.semilogx(g, d["z34"], "o-", color="C0", label=r"$z = (x_3, x_4)$, $\tilde p = 0$")
    ax.semilogx(g, d["z234"], "s--", color="C1", ms=4, label=r"$z = (x_2, x_3, x_4)$, $\tilde p = 1$")
    top = max(max(d["z34"]), max(d["z234"]))
    for key, color in (("z34", "C0"), ("z234", "C1")):
        ax.axvline(d["gstar"][key], color=color, lw=0.8)
    ax.annotate(
        rf"$\gamma^*$ = {d['gstar']['z34']:.4f} / {d['gstar']['z234']:.4f}",
        (d["gstar"]["z34"], 0.01 * top),
        textcoords="offset points",
        xytext=(-150, 45),
        fontsize=8,
        arrowprops=dict(arrowstyle="->", lw=0.6),
    )
    ax.axvline(1.0, color="0.4", ls=":", lw=1.0)
    ax.annotate(
        r"$\gamma > 1$: no $Z_2$" "\n" r"works for every $f$",
        (1.0, 0.3 * top),
        textcoords="offset points",
        xytext=(4, 0),
        fontsize=style.NOTE_FS,
    )
    for val, lab in ((d["small"], "second system"), (d["published"], "published")):
        ax.axvline(val, color="C2", ls="--", lw=0.8)
        ax.annotate(
            f"{lab}: {val:g}",
            (val, 0.98 * top),
            textcoords="offset points",
            xytext=(-4, 0),
            fontsize=style.NOTE_FS,
            va="top",
            ha="right",
        )
    ax.set(
        xlabel=r"Lipschitz constant $\gamma$ [1/s$^2$]",
        ylabel="LMI margin $t$ [-]",
        title=r"Condition C (derived LMI): margin vs $\gamma$",
    )
    ax.legend(loc="center left")
    style.tight_layout(fig)
    style.save(fig, out_root, name)
