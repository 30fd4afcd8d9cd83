"""Figure 4.8 (§4.4.5), drawn by :func:`replication.figures.pmsm_plots.fig4_8`."""

from .pmsm_plots import fig4_8 as make  # noqa: F401

__all__ = ["make"]
