"""Figure 4.2 (§4.4.5), drawn by :func:`replication.figures.pmsm_plots.fig4_2`."""

from .pmsm_plots import fig4_2 as make  # noqa: F401

__all__ = ["make"]
