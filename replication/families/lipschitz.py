"""The family of KIND lipschitz (Chapter 5): x' = A x + f + B u (5.1) whose linear part has
the observer (5.2) by construction, its own construction ``lmi-gamma`` (the derived LMI
fails by construction), and its oracle (the linear part's Theorem 1 equations vectorised).
"""

from __future__ import annotations

import numpy as np

from .. import direct
from ..planted import Planted, as_matrix, check_partition, normal_blocks, observer_rows
from .base import Family
from .blocks import ode_blocks

#: the Lipschitz constant of :func:`sized`: small against N22's decay (eigenvalues in
#: [−3, −0.5]), so the derived LMI is feasible
BENCH_GAMMA = 1e-3

__all__ = ["FAMILY", "LipschitzFamily", "BENCH_GAMMA", "LMI_GAMMA_FACTOR", "lmi_gamma", "from_blocks", "sized"]


def from_blocks(C, Eg, N22, J2, A_rest, B, gamma, redundant=None) -> Planted:
    """x' = A x + f + B u (5.1) whose linear part has the observer (5.2) by construction.

    As :func:`replication.families.unknown_input.from_blocks` with D = 0.  The derived LMI of Condition C
    holds for γ small enough (N22 is Hurwitz), not for every γ.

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
    gamma : float
        The Lipschitz constant of (5.19).
    """
    from ..systems import LipschitzSystem

    C, L, A, rt = observer_rows(C, Eg, N22, J2, A_rest, redundant)
    check_partition(C, L, rt)
    return Planted(LipschitzSystem.from_matrices(A, np.array(B, dtype=float), C, L, gamma), rt, as_matrix(N22))


def sized(rng: np.random.Generator, n: int, r: int, p: int, r_tilde: int) -> Planted:
    """A system (5.1) of size n, γ = BENCH_GAMMA, whose linear part has the observer (5.2)
    by construction.

    Parameters
    ----------
    rng : numpy.random.Generator
    n, r, p, r_tilde : int

    Returns
    -------
    Planted

    Raises
    ------
    ValueError
        Sizes for which the construction does not apply.
    """
    return from_blocks(gamma=BENCH_GAMMA, **normal_blocks(rng, n, r, p, r_tilde))


#: the Lipschitz constants of a planted draw (one of them, drawn)
PLANTED_GAMMAS = (1e-3, 1e-2, 1e-1)
#: the large Lipschitz constant of the ``lmi-gamma`` construction, relative to ‖N22‖ of the planted
#: observer: on the unobservable subspace U of (F22, G2) (not empty: a fixed mode is planted)
#: the LMI's (1,1) block gives 2γ²t ≤ 2‖F22|U‖ ≤ 2‖N22‖ (R ≼ I), so t ≤ ‖N22‖/γ² = 1e-8 <
#: LMI_MARGIN: infeasible by construction
LMI_GAMMA_FACTOR = 1e4


def lmi_gamma(src, family, name: str):
    """``lmi-gamma``: ``hidden-stable`` drawn with γ = 1, then given γ = LMI_GAMMA_FACTOR ‖N22‖
    (at least LMI_GAMMA_FACTOR), for which the derived LMI fails by construction.

    Parameters
    ----------
    src : source
    family : Family
    name : str

    Returns
    -------
    Case
    """
    from ..systems import LipschitzSystem
    from .violations import hidden_stable

    case = hidden_stable(src, family, name, base=family.draw_planted(src, gamma=1.0))
    s = case.system
    g = LMI_GAMMA_FACTOR * max(1.0, float(np.linalg.norm(case.planted_N22, 2)))
    case.system = LipschitzSystem.from_matrices(s.A, s.B, s.C, s.L, g)
    case.expect = "lmi"
    return case


class LipschitzFamily(Family):
    """KIND lipschitz (see the module docstring)."""

    kind = "lipschitz"
    extra_constructions = {"lmi-gamma": lmi_gamma}

    def planted_blocks(self, src, d, redundant, N22, B, C, Mg, gamma):
        J2, A_rest, rel = ode_blocks(src, d, redundant)
        g = gamma if gamma is not None else PLANTED_GAMMAS[src.integer(0, 2)]
        return from_blocks(C, Mg, N22, J2, A_rest, B, g, rel)

    def sized(self, rng, n, r, p, r_tilde):
        return sized(rng, n, r, p, r_tilde)

    def direct(self, system, r_tilde):
        return direct.linear_direct(system, r_tilde)


FAMILY = LipschitzFamily()
