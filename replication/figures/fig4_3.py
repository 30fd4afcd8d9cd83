"""Figure 4.3 (§4.4.5), drawn by :func:`replication.figures.pmsm_plots.fig4_3`."""

from .pmsm_plots import fig4_3 as make  # noqa: F401

__all__ = ["make"]
