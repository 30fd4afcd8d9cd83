"""The family of KIND darouach (§2.2.3): x' = A x + B u (2.8) with Darouach's functional
observer (2.44) by construction, and its oracle ((2.14a), (2.14c) vectorised).

The construction is Chapter 4's (:mod:`.unknown_input`) with D = 0 and no sliding part
(r̃ = 0: the whole L is L2, so N = N22).
"""

from __future__ import annotations

import numpy as np

from .. import direct
from ..planted import Planted, as_matrix, check_partition, normal_blocks, observer_rows
from .base import Family
from .blocks import ode_blocks

__all__ = ["FAMILY", "DarouachFamily", "from_blocks", "sized"]


def from_blocks(C, Eg, N22, J2, A_rest, B, redundant=None) -> Planted:
    """x' = A x + B u (2.8) with a functional observer (2.44) by construction (Darouach, §2.2.3).

    As :func:`replication.families.unknown_input.from_blocks` with D = 0; for Darouach's observer (no sliding
    part) pass ``Eg`` with k = p rows (r̃ = 0), so that N = N22.

    Returns
    -------
    Planted

    Raises
    ------
    ValueError, InvalidSystem

    Parameters
    ----------
    C, Eg, N22, J2, A_rest, B, redundant
        As in :func:`replication.families.unknown_input.from_blocks`.
    """
    from ..systems import LinearSystem

    C, L, A, rt = observer_rows(C, Eg, N22, J2, A_rest, redundant)
    if rt:
        check_partition(C, L, rt)
    return Planted(LinearSystem.from_matrices(A, np.array(B, dtype=float), C, L), rt, as_matrix(N22))


def sized(rng: np.random.Generator, n: int, r: int, p: int, r_tilde: int = 0) -> Planted:
    """A system (2.8) of size n with Darouach's functional observer (§2.2.3) by construction
    (no sliding part: r̃ = 0 whatever ``r_tilde`` says).

    Parameters
    ----------
    rng : numpy.random.Generator
    n, r, p : int
    r_tilde : int, optional
        Ignored (kept for the common signature of the sized builders).

    Returns
    -------
    Planted

    Raises
    ------
    ValueError
        Sizes for which the construction does not apply.
    """
    return from_blocks(**normal_blocks(rng, n, r, p, 0))


class DarouachFamily(Family):
    """KIND darouach (see the module docstring)."""

    kind = "darouach"

    def planted_blocks(self, src, d, redundant, N22, B, C, Mg, gamma):
        J2, A_rest, rel = ode_blocks(src, d, redundant)
        return from_blocks(C, Mg, N22, J2, A_rest, B, rel)

    def sized(self, rng, n, r, p, r_tilde):
        return sized(rng, n, r, p, r_tilde)

    def direct(self, system, r_tilde):
        return direct.linear_direct(system, r_tilde)


FAMILY = DarouachFamily()
