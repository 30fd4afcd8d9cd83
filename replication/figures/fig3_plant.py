"""Beyond the thesis: the neutral plant (3.1) of §3.4 with the observer (3.2), ẑ → z."""

from .error_trajectories import plot_full_simulation as make  # noqa: F401

__all__ = ["make"]
