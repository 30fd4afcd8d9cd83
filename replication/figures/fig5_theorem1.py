"""Beyond the thesis: Theorem 1 tested on the robot (z = (x2, x3, x4))."""

from __future__ import annotations

import numpy as np

from . import style
from .fig5_robot_errors import LOG_FLOOR

__all__ = ["make"]


def make(result, out_root, name: str) -> None:
    """(a) Γ = 0, N Hurwitz, N22 unstable: |e_y|, ‖e‖ and the solution of (5.17) with f̃ = 0;
    (b) Condition 1 read literally (f = 0, N22 singular): e_y, e_1.

    Parameters
    ----------
    result : ChapterResult
        From :func:`replication.examples.ch5_lipschitz.run` (draws ``result.data["theorem1"]`` only).
    out_root : path-like
    name : str
        File stem.
    """
    d = result.data["theorem1"]
    nec, lit = d["nec"], d["lit"]
    fig, ax = style.figure(1, 2, figsize=(9.0, 3.3))
    ax[0].semilogy(nec["t"], np.maximum(np.abs(nec["ey"][:, 0]), LOG_FLOOR), color="C2", lw=0.9, label=r"$|e_y|$")
    ax[0].semilogy(nec["t"], np.maximum(np.linalg.norm(nec["e"], axis=1), LOG_FLOOR), color="C0", label=r"$\|e\|$")
    ax[0].semilogy(
        d["sol517_t"],
        np.linalg.norm(d["sol517"], axis=1),
        color="C1",
        ls="--",
        label=r"(5.17), $\tilde f = 0$: $\|e^{N_{22}t} e_1(0)\|$",
    )
    ax[0].set(
        xlabel="t [s]",
        ylabel=r"$|e_y|$ [rad/s], $\|e\|$ [rad, rad/s]",
        title=r"(a) $\Gamma = 0$: converges without sliding",
        ylim=(1e-6, 1e3),
    )
    style.legend_outside(ax[0])
    ax[1].plot(lit["t"], lit["e"][:, 0], color="C2", label=r"$e_y$")
    ax[1].plot(lit["t"], lit["e"][:, 1], color="C0", label=r"$e_{1,1}$")
    ax[1].plot(lit["t"], lit["e"][:, 2], color="C1", ls="--", label=r"$e_{1,2}$")
    ax[1].axvline(lit["reaching"], color="k", lw=0.6, ls=":")
    ax[1].set(
        xlabel="t [s]",
        ylabel=r"$e_y$, $e_{1,1}$, $e_{1,2}$ [rad/s, rad, rad/s]",
        title=r"(b) $\dot e_1 \to 0$ but $e_1 \not\to 0$ ($f = 0$)",
        ylim=(-0.2, 1.3),
    )
    style.legend_outside(ax[1])
    style.tight_layout(fig)
    style.save(fig, out_root, name)
