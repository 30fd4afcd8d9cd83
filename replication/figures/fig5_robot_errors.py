"""Beyond the thesis (Chapter 5 has no example): the flexible-joint robot with g = 0.333,
z = (x2, x3, x4): errors of the Condition C observer with and without the sliding term,
and of a Luenberger-type functional observer (Γ = 0, N Hurwitz, N22 unstable)."""

from __future__ import annotations

import numpy as np

from . import style

__all__ = ["make", "LOG_FLOOR", "RUN_STYLE"]

#: floor of the log-scale error plots: exact zeros (e_y after reaching) are drawn there
LOG_FLOOR = 1e-12
#: colour and dash of each run, shared by the Chapter 5 figures
RUN_STYLE = {"slide": ("C0", "-"), "plain": ("C1", "--"), "nec": ("C2", "-.")}


def make(result, out_root, name: str) -> None:
    """(a) e_y, (b) the link-angle error e_x3, (c) ‖e‖ on a log scale, for the three runs.

    Parameters
    ----------
    result : ChapterResult
        From :func:`replication.examples.ch5_lipschitz.run` (draws ``result.data["robot"]`` only).
    out_root : path-like
        Figures go to ``<out_root>/figures/{pdf,svg}/<name>``.
    name : str
        File stem.
    """
    runs = result.data["robot"]
    fig, ax = style.figure(1, 3, figsize=(10.5, 3.2))
    for key, sim in runs.items():
        color, ls = RUN_STYLE[key]
        t = sim["t"]
        ax[0].plot(t, sim["ey"][:, 0], color=color, ls=ls, label=sim["label"])
        ax[1].plot(t, sim["e"][:, 1], color=color, ls=ls)
        ax[2].semilogy(t, np.maximum(np.linalg.norm(sim["e"], axis=1), LOG_FLOOR), color=color, ls=ls)
    ts = runs["slide"]["reaching"]
    ax[0].plot([ts], [0.0], "o", color="k", ms=4)
    ax[0].annotate(f"$t_s$ = {ts:.3f} s", (ts, 0.0), textcoords="offset points", xytext=(14, -12))
    ax[0].set(xlabel="t [s]", ylabel=r"$e_y = x_2 - \hat z_1$ [rad/s]", title="(a) sliding variable")

    ax[1].set(xlabel="t [s]", ylabel=r"$e_{x_3} = x_3 - \hat z_2$ [rad]", title="(b) link-angle error")
    ax[2].set(
        xlabel="t [s]", ylabel=r"$\|z - \hat z\|$ [rad, rad/s]", title="(c) estimation error", ylim=(LOG_FLOOR, 10)
    )
    style.tight_layout_legend_below(fig, ax[0].get_lines()[: len(runs)], ncol=len(runs))
    style.save(fig, out_root, name)
