"""Figure 4.7 (§4.4.5), drawn by :func:`replication.figures.pmsm_plots.fig4_7`."""

from .pmsm_plots import fig4_7 as make  # noqa: F401

__all__ = ["make"]
