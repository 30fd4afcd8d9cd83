"""Figure 6.1: error trajectories e_y, e_1 of the §6.4 observer (Γ1 = −0.3)."""

from .error_trajectories import plot_error_trajectories as make  # noqa: F401

__all__ = ["make"]
