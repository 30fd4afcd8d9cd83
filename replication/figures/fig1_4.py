"""Figure 1.4: Utkin (sliding-mode) observer error trajectory, e2 against e1 (§1.4)."""

from __future__ import annotations

import numpy as np

from . import style
from .data import figure_data

__all__ = ["THESIS_CAPTION", "make"]


THESIS_CAPTION = "The Utkin Observer Error Trajectory"
#: the zoom of the last panel: from this long before t_s to this long after (s), and its
#: height in units of the forward-Euler chattering amplitude after t_s
ZOOM_BEFORE, ZOOM_AFTER, ZOOM_HEIGHT = 0.02, 0.1, 3.0


def make(result, out_root, name: str) -> None:
    """Draw Figure 1.4 from ``result.data["fig1_4"]`` (Chapter 1; a :class:`~replication.figures.data.SlidingPortrait`)
    and write it with ``style.save``.

    Parameters
    ----------
    result : replication.examples._common.ChapterResult
        The Chapter 1 result (``replication.examples.ch1_trajectories.run``).
    out_root : path-like
        Root under which ``figures/pdf`` and ``figures/svg`` are written.
    name : str
        File stem.
    """
    d = figure_data(result, "fig1_4")
    t, e, ts = d.t, d.e, d.ts
    i = int(np.argmin(np.abs(t - ts)))
    fig, ax = style.figure(1, 3, figsize=(10.0, 3.2))
    ax[0].plot(e[:, 0], e[:, 1], color="C0")
    ax[0].plot([e[0, 0]], [e[0, 1]], "o", color="C0", ms=4)
    ax[0].plot([e[i, 0]], [e[i, 1]], "o", color="k", ms=4)
    ax[0].plot([0], [0], "+", color="k", ms=8)
    ax[0].set(
        xlabel=r"$e_1 = x_1 - \hat x_1$ (measured) [-]",
        ylabel=r"$e_2 = x_2 - \hat x_2$ [-]",
        title=r"(a) trajectory: reaches $e_1 = 0$, then slides",
    )
    ax[1].plot(t, e[:, 0], label=r"$e_1(t)$")
    ax[1].plot(t, e[:, 1], color="C1", label=r"$e_2(t)$")
    ax[1].axvline(ts, color="k", lw=0.6, ls=":")
    ax[1].annotate(f"$t_s$ = {ts:.4f} s", (ts, 0), textcoords="offset points", xytext=(6, 14))
    ax[1].set(
        xlabel="t [s]",
        ylabel=r"$e_1$, $e_2$ [-]",
        title=r"(b) $e_1 \equiv 0$ after $t_s$; $e_2 \to 0$ as $t \to \infty$",
    )
    ax[1].legend(loc="upper right")
    te, ee = d.euler_t, d.euler_e
    zi = (t > ts - ZOOM_BEFORE) & (t < ts + ZOOM_AFTER)
    ze = (te > ts - ZOOM_BEFORE) & (te < ts + ZOOM_AFTER)
    ax[2].plot(te[ze], ee[ze, 0], color="C3", lw=0.6, label="forward Euler (same h)")
    ax[2].plot(t[zi], e[zi, 0], color="C0", label="implicit (Filippov)")
    amp = float(np.max(np.abs(ee[ze & (te > ts + ZOOM_BEFORE), 0]), initial=0.0)) or 1.0
    ax[2].set(
        xlabel="t [s]",
        ylabel=r"$e_1$ [-]",
        title=r"(c) zoom near $t_s$: Euler chatters",
        ylim=(-ZOOM_HEIGHT * amp, ZOOM_HEIGHT * amp),
    )
    ax[2].legend(loc="lower right")
    style.tight_layout(fig)
    style.save(fig, out_root, name)
