"""Beyond the thesis: Theorem 2 tested on the robot (g = 0.333, z = (x2, x3, x4)):
Conditions A, B, C hold, yet with N11 = +1 and Γ1 = 0.5 the error diverges."""

from __future__ import annotations

import numpy as np

from . import style
from .fig5_robot_errors import LOG_FLOOR

__all__ = ["make"]


def make(result, out_root, name: str) -> None:
    """(a) e_y and (b) ‖e‖ (log scale) for Z1 = 0, Γ1 = 1 and for N11 = +1 with the two Γ1.

    Parameters
    ----------
    result : ChapterResult
        From :func:`replication.examples.ch5_lipschitz.run` (draws ``result.data["thm2"]`` only).
    out_root : path-like
    name : str
        File stem.
    """
    d = result.data["thm2"]
    fig, ax = style.figure(1, 2, figsize=(9.0, 3.3))
    for key, color, ls in (("base", "C0", "-"), ("good", "C2", "--"), ("bad", "C1", "-")):
        sim = d[key]
        ax[0].plot(sim["t"], sim["ey"][:, 0], color=color, ls=ls, label=sim["label"])
        ax[1].semilogy(sim["t"], np.maximum(np.linalg.norm(sim["e"], axis=1), LOG_FLOOR), color=color, ls=ls)
    bad = d["bad"]
    if np.isfinite(bad["stopped"]):
        ax[1].annotate(
            f"stopped at {bad['stopped']:.2f} s",
            (bad["stopped"], np.linalg.norm(bad["e"][-1])),
            textcoords="offset points",
            xytext=(0, -8),
            ha="center",
            va="top",
            fontsize=style.NOTE_FS,
        )
    ax[0].set(xlabel="t [s]", ylabel=r"$e_y$ [rad/s]", title="(a) sliding variable", ylim=(-2, 6))
    style.legend_outside(ax[1], handles=ax[0].get_lines())
    ax[1].set(
        xlabel="t [s]", ylabel=r"$\|z - \hat z\|$ [rad, rad/s]", title="(b) estimation error", ylim=(LOG_FLOOR, 1e4)
    )
    style.tight_layout(fig)
    style.save(fig, out_root, name)
