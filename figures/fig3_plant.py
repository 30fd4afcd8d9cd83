"""Beyond the thesis: the neutral plant (3.1) with the observer (3.2), ẑ → z."""
from __future__ import annotations

import numpy as np

from figures import style


def make(result, path: str) -> None:
    full = result.data["full"]
    t, z, zh, e = full["t"], full["z"], full["zhat"], full["e"]
    fig, ax = style.figure(1, 3, figsize=(9.5, 3.0))
    for j, a in enumerate(ax[:2]):
        a.plot(t, z[:, j], label=f"$z_{j + 1}$")
        a.plot(t, zh[:, j], "--", label=rf"$\hat z_{j + 1}$")
        a.set(xlabel="t [s]", title=f"functional component {j + 1}")
        a.legend(loc="best")
    ax[2].semilogy(t, np.maximum(np.abs(e[:, 0]), 1e-17), label=r"$|e_y|$ (zero after $t_s$)")
    ax[2].semilogy(t, np.maximum(np.abs(e[:, 1]), 1e-17), label=r"$|e_1|$")
    ax[2].set(xlabel="t [s]", title=r"error $\hat z - z$", ylim=(1e-17, 10))
    ax[2].legend(loc="best")
    fig.tight_layout()
    style.save(fig, path)
