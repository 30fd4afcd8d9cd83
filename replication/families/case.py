"""A drawn system and what its construction guarantees (:class:`Case`)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["Case"]


@dataclass
class Case:
    """A drawn system and what its construction guarantees.

    Attributes
    ----------
    kind : str
        The KIND.
    family : str
        The construction that drew it ("planted", "hidden-mode", ...: :mod:`.violations`).
    system : object
    r_tilde : int
        r̃ of the construction (the partition's, checked when built).
    expect : str
        "exists", "solvability" (fails), "detectability" (fails), "unreliable" (a mode on or
        near the axis: must not be decided in floating point), "lmi" (fails), or "any"
        (a KIND whose LMI decides).
    planted_N22 : ndarray or None
        An attainable N22 (its spectrum contains every fixed mode).
    redundant : bool
        The construction has a redundant measurement.
    transforms : tuple of str
        Which changes of basis were applied.
    base : object
        The system before the changes of basis.
    extra : dict
        What else was drawn (the shape class, the block of a hidden mode).
    """

    kind: str
    family: str
    system: object
    r_tilde: int
    expect: str
    planted_N22: np.ndarray | None = None
    redundant: bool = False
    transforms: tuple = ()
    base: object = None
    extra: dict = field(default_factory=dict)
