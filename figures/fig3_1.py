"""Figure 3.1: error trajectories e_y, e_1 of the §3.4 observer (Γ1 = −0.3)."""
from __future__ import annotations

import numpy as np

from figures import style


def make(result, path: str) -> None:
    sim = result.data["error"]
    t, ey, e1 = sim.t, sim.x[:, 0], sim.x[:, 1]
    ts = sim.reaching_times[0]
    fig, ax = style.figure(1, 3, figsize=(9.5, 3.0))
    ax[0].plot(t, ey)
    ax[0].set(xlabel="t [s]", ylabel=r"$e_y(t)$", title=r"$e_y$: reaches $e_y=0$ at $t_s$")
    ax[1].plot(t, e1, color="C1")
    ax[1].set(xlabel="t [s]", ylabel=r"$e_1(t)$", title=r"$e_1$: converges while sliding")
    ax[2].plot(ey, e1, color="C2")
    ax[2].set(xlabel=r"$e_y$", ylabel=r"$e_1$", title=r"phase plane $(e_y, e_1)$")
    i = int(np.argmin(np.abs(t - ts)))
    for a, (xv, yv) in zip(ax, [(ts, ey[i]), (ts, e1[i]), (ey[i], e1[i])]):
        a.plot([xv], [yv], "o", color="k", ms=4)
    ax[0].annotate(f"$t_s$ = {ts:.4f} s", (ts, 0), textcoords="offset points", xytext=(5, 12))
    fig.tight_layout()
    style.save(fig, path)
