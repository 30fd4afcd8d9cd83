"""Figure 4.5 (§4.4.5), drawn by :func:`replication.figures.pmsm_plots.fig4_5`."""

from .pmsm_plots import fig4_5 as make  # noqa: F401

__all__ = ["make"]
