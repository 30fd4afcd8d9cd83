"""The performance-evaluation figure shared by the four classes (``fig_beyond_perf_*``)."""

from __future__ import annotations

import numpy as np

from . import style

__all__ = ["plot_comparison"]

#: the scenarios drawn (the table lists all)
PANELS = ("initial error", "unknown input", "noise", "parameters +10%")
COLORS = {"SMFO": "C0", "functional Luenberger": "C1", "full order": "C2"}
#: KIND → the units of time and of the functional's error (the PMSM is per unit, the robot's
#: error mixes angles and rates, §3.4 and §6.4 are dimensionless)
UNITS = {
    "neutral": ("s", "-"),
    "unknown-input": ("pu", "pu"),
    "lipschitz": ("s", "rad, rad/s"),
    "descriptor": ("s", "-"),
}
#: points drawn per curve (a panel is about 400 pixels wide)
MAX_POINTS = 200


def plot_comparison(result, out_root, name: str) -> None:
    """‖ẑ − z‖(t) of each observer in four scenarios, and the table of metrics below them.

    Parameters
    ----------
    result : ChapterResult
        From :func:`replication.examples.beyond_future_work.run` (``result.data["perf"][kind]``).
    out_root : path-like
    name : str
        ``fig_beyond_perf_<kind>`` (the KIND with ``_`` for ``-``): which class is drawn.
    """
    kind = name.removeprefix("fig_beyond_perf_").replace("_", "-")
    d = result.data["perf"][kind]
    rows = d["table"]
    fig = style.empty_figure(figsize=(9.6, 6.9))  # with its caption, fits an A4 landscape page of review.pdf
    gs = fig.add_gridspec(3, 2, height_ratios=(1, 1, 1.3))
    axes = [fig.add_subplot(gs[i // 2, i % 2]) for i in range(4)]
    for ax, sc in zip(axes, PANELS):
        for (obs, scen), (t, err) in d["runs"].items():
            if scen == sc:
                k = max(1, len(t) // MAX_POINTS)  # the runs' grids are finer than the panel resolves
                ax.semilogy(t[::k], np.maximum(err[::k], 1e-16), color=COLORS[obs], lw=1.0, label=obs)
        ax.set_title(f"({'abcd'[PANELS.index(sc)]}) {sc}", fontsize=9)
        ax.set_xlabel(f"t [{UNITS[kind][0]}]")
        ax.set_ylabel(rf"$\|\hat z - z\|$ [{UNITS[kind][1]}]")
    style.legend_outside(axes[1])
    tab = fig.add_subplot(gs[2, :])
    tab.axis("off")
    table = tab.table(cellText=rows[1:], colLabels=rows[0], loc="center", cellLoc="center")
    table.auto_set_font_size(False)
    table.set_fontsize(6.5)
    table.scale(1.0, 0.95)
    fig.suptitle(
        result.data["labels"][kind]
        + (": " + "; ".join(f"{o} does not exist" for o in d["missing"]) if d["missing"] else ""),
        fontsize=9,
    )
    style.tight_layout(fig)
    style.save(fig, out_root, name)
