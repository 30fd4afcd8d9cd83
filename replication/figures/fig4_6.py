"""Figure 4.6 (§4.4.5), drawn by :func:`replication.figures.pmsm_plots.fig4_6`."""

from .pmsm_plots import fig4_6 as make  # noqa: F401

__all__ = ["make"]
