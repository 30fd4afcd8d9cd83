"""Beyond the thesis: the published robot (g = 3.33), where Condition C fails."""

from __future__ import annotations

import numpy as np

from . import style
from .fig5_robot_errors import LOG_FLOOR

__all__ = ["make"]


def make(result, out_root, name: str) -> None:
    """(a) ‖e‖ of the detectability-only observer under a linear f (‖Δ‖ = 3.33) and under the
    robot's own f; (b) e_y and ‖e‖ of the sliding observer from the structured LMI.

    Parameters
    ----------
    result : ChapterResult
        From :func:`replication.examples.ch5_lipschitz.run` (draws ``result.data["published"]`` only).
    out_root : path-like
    name : str
        File stem.
    """
    d = result.data["published"]
    fig, ax = style.figure(1, 2, figsize=(9.0, 3.3))
    ax[0].semilogy(
        d["lin_t"],
        np.linalg.norm(d["lin_e"], axis=1),
        color="C1",
        label=r"linear $f = (0, 0, \Delta z)$, $\|\Delta\| = 3.33$",
    )
    own = d["own"]
    ax[0].semilogy(
        own["t"],
        np.maximum(np.linalg.norm(own["e"], axis=1), LOG_FLOOR),
        color="C0",
        label=r"robot's $f = (0, 0, 0, -3.33 \sin x_3)$",
    )
    ax[0].set(
        xlabel="t [s]",
        ylabel=r"$\|z - \hat z\|$ [rad, rad/s]",
        ylim=(LOG_FLOOR, 1e7),
        title=r"(a) $z = (x_3, x_4)$, $N_{22}$ placed at $\{-1, -2\}$",
    )
    ax[0].legend(loc="lower left")
    st = d["structured"]
    ax[1].plot(st["t"], st["ey"][:, 0], color="C2", label=r"$e_y$")
    ax[1].semilogy(st["t"], np.maximum(np.linalg.norm(st["e"], axis=1), LOG_FLOOR), color="C0", label=r"$\|e\|$")
    ax[1].set_yscale("symlog", linthresh=1e-6)
    ax[1].axvline(st["reaching"], color="k", lw=0.6, ls=":")
    ax[1].set(
        xlabel="t [s]",
        ylabel=r"$e_y$ [rad/s], $\|e\|$ [rad, rad/s]",
        title=r"(b) $z = (x_2, x_3, x_4)$, structured LMI, $\Gamma_1 = 1$",
    )
    ax[1].legend(loc="upper right")
    style.tight_layout(fig)
    style.save(fig, out_root, name)
