"""Figure 1.3: Luenberger observer error trajectory, e2 against e1 (§1.3.1)."""

from __future__ import annotations

from . import style
from .data import figure_data

__all__ = ["THESIS_CAPTION", "make"]


THESIS_CAPTION = "Luenberger Observer Error Trajectory"


def make(result, out_root, name: str) -> None:
    """Draw Figure 1.3 from ``result.data["fig1_3"]`` (Chapter 1; an :class:`~replication.figures.data.ErrorPortrait`)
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
    d = figure_data(result, "fig1_3")
    t, e = d.t, d.e
    fig, ax = style.figure(1, 2, figsize=(8.0, 3.3), gridspec_kw={"width_ratios": [1.1, 1.4]})
    for other in d.ring:
        ax[0].plot(other[:, 0], other[:, 1], color="0.75", lw=0.7)
    ax[0].plot(e[:, 0], e[:, 1], color="C0")
    ax[0].plot([e[0, 0]], [e[0, 1]], "o", color="C0", ms=4)
    ax[0].plot([0], [0], "+", color="k", ms=8)
    ax[0].set(
        xlabel=r"$e_1 = x_1 - \hat x_1$ [-]",
        ylabel=r"$e_2 = x_2 - \hat x_2$ [-]",
        aspect="equal",
        title="(a) error trajectory from $e(0) = (1, 1)$\n(grey: from other $e(0)$)",
    )
    ax[1].plot(t, e[:, 0], label=r"$e_1(t)$")
    ax[1].plot(t, e[:, 1], color="C1", label=r"$e_2(t)$")
    ax[1].axhline(0, color="k", lw=0.6)
    ax[1].set(xlabel="t [s]", ylabel=r"$e_1$, $e_2$ [-]", title="(b) both errors decay asymptotically")
    ax[1].legend(loc="upper right")
    style.tight_layout(fig)
    style.save(fig, out_root, name)
