"""Beyond the thesis (§7.2, discrete time): the continuous PMSM observer run at sample time h
against the discrete design of its ZOH model; h_chatter and h_div; e_y's band (Fig. 4.6)."""

from __future__ import annotations

import numpy as np

from . import style

__all__ = ["make"]


def _finite(h, v):
    v = np.asarray(v, dtype=float)
    keep = np.isfinite(v) & (v > 0)
    return np.asarray(h)[keep], v[keep]


def make(result, out_root, name: str) -> None:
    """(a) steady peak-to-peak speed error against h; (b) e_y's band against the band theorem.

    Parameters
    ----------
    result : ChapterResult
        From :func:`replication.examples.beyond_future_work.run` (draws ``result.data["sampled"]``).
    out_root : path-like
    name : str
        File stem.
    """
    st = result.data["sampled"]
    h, runs = st["h"], st["runs"]
    fig, ax = style.figure(1, 2, figsize=(10.5, 3.8))
    labels = {
        "euler": "naive: forward Euler",
        "hold": "naive: held inputs (c2d)",
        "discrete": "discrete design (ZOH model)",
    }
    for key, mk in (("euler", "o-"), ("hold", "s--"), ("discrete", "^-")):
        ax[0].loglog(*_finite(h, runs[key]["e1_pp"]), mk, ms=4, label=labels[key])
    ax[0].axhline(st["threshold"], color="0.3", ls=":", lw=1.0)
    ax[0].annotate(
        "1 % of the speed reference",
        (h[0], st["threshold"]),
        textcoords="offset points",
        xytext=(2, 3),
        fontsize=style.NOTE_FS,
    )
    for val, lab, ls in ((st["h_chatter"], r"$h_{chatter}$", "--"), (st["h_div"], r"$h_{div}$", "-")):
        ax[0].axvline(val, color="C1", ls=ls, lw=0.9)
        ax[0].annotate(
            f"{lab} = {val:.3g} pu",
            (val, st["threshold"] * 1e-4),
            textcoords="offset points",
            xytext=(-4, 0),
            rotation=90,
            fontsize=style.NOTE_FS,
            ha="right",
        )
    ax[0].set(
        xlabel="sample time h [pu] (1 pu = 1.06 ms)",
        ylabel=r"steady peak-to-peak of $e_1$ [pu]",
        title="(a) speed error after the load step",
    )
    style.legend_outside(ax[0])
    checked = [(hh, b) for hh, b in zip(h, st["band_check"]) if b.get("checked")]
    hb = [x for x, _ in checked]
    ax[1].loglog(hb, [2 * b["max_ey"] for _, b in checked], "o-", ms=4, label=r"naive Euler: $2\max|e_y|$")
    ax[1].loglog(hb, [2 * b["band"] for _, b in checked], "k--", lw=0.9, label=r"band theorem: $2\Delta$")
    ax[1].loglog(hb, [b["sigma"] for _, b in checked], ":", color="C2", label=r"$\sigma = \Gamma_1 h$")
    ax[1].set(xlabel="sample time h [pu]", ylabel=r"$e_y$ band [pu]", title=r"(b) quasi-sliding band of $e_y$")
    ax[1].legend()
    style.tight_layout(fig)
    style.save(fig, out_root, name)
