"""Beyond the thesis (§7.2, performance evaluation), lipschitz class: SMFO, functional Luenberger and full order."""

from .perf_plots import plot_comparison as make  # noqa: F401

__all__ = ["make"]
