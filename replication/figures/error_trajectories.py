"""The plots shared by Figures 3.1 and 6.1 (error equation) and by the full-plant figures."""

from __future__ import annotations

import numpy as np

from . import style

__all__ = ["plot_error_trajectories", "plot_full_simulation"]


#: floor of the log-scale error plots: exact zeros (e_y after reaching) are drawn there
LOG_FLOOR = 1e-17


def plot_error_trajectories(result, out_root, name: str) -> None:
    """e_y(t), e_1(t) and the (e_y, e_1) plane, with the reaching time marked."""
    sim = result.data["error"]
    t, ey, e1 = sim.t, sim.x[:, 0], sim.x[:, 1]
    ts = sim.reaching_times[0]
    fig, ax = style.figure(1, 3, figsize=(9.5, 3.0))
    ax[0].plot(t, ey)
    ax[0].set(xlabel="t [s]", ylabel=r"$e_y(t)$ [-]", title=r"(a) $e_y$: reaches $e_y=0$ at $t_s$")
    ax[1].plot(t, e1, color="C1")
    ax[1].set(xlabel="t [s]", ylabel=r"$e_1(t)$ [-]", title=r"(b) $e_1$: converges while sliding")
    ax[2].plot(ey, e1, color="C2")
    ax[2].set(xlabel=r"$e_y$ [-]", ylabel=r"$e_1$ [-]", title=r"(c) phase plane $(e_y, e_1)$")
    i = int(np.argmin(np.abs(t - ts)))
    for a, (xv, yv) in zip(ax, [(ts, ey[i]), (ts, e1[i]), (ey[i], e1[i])]):
        a.plot([xv], [yv], "o", color="k", ms=4)
    ax[0].annotate(f"$t_s$ = {ts:.4f} s", (ts, 0), textcoords="offset points", xytext=(5, 12))
    style.tight_layout(fig)
    style.save(fig, out_root, name)


def plot_full_simulation(result, out_root, name: str) -> None:
    """z and ẑ per component, and |ẑ − z| on a log scale."""
    full = result.data["full"]
    t, z, zh, e = full["t"], full["z"], full["zhat"], full["e"]
    fig, ax = style.figure(1, 3, figsize=(9.5, 3.0))
    for j, a in enumerate(ax[:2]):
        a.plot(t, z[:, j], label=f"$z_{j + 1}$")
        a.plot(t, zh[:, j], "--", label=rf"$\hat z_{j + 1}$")
        a.set(
            xlabel="t [s]",
            ylabel=rf"$z_{j + 1}$, $\hat z_{j + 1}$ [-]",
            title=f"({'ab'[j]}) functional component {j + 1}",
        )
        a.legend(loc="best")
    ax[2].semilogy(t, np.maximum(np.abs(e[:, 0]), LOG_FLOOR), label=r"$|e_y|$ (0 after $t_s$)")
    ax[2].semilogy(t, np.maximum(np.abs(e[:, 1]), LOG_FLOOR), label=r"$|e_1|$")
    ax[2].set(xlabel="t [s]", ylabel=r"$|e_y|$, $|e_1|$ [-]", title=r"(c) error $\hat z - z$", ylim=(LOG_FLOOR, 10))
    style.legend_outside(ax[2])
    style.tight_layout(fig)
    style.save(fig, out_root, name)
