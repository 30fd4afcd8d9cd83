"""Beyond the thesis: the descriptor system of §6.4 with unknown inputs and the observer (6.3)."""

from .error_trajectories import plot_full_simulation as make  # noqa: F401

__all__ = ["make"]
