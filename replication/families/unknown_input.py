"""The family of KIND unknown-input (Chapter 4): x' = A x + B u + D v (4.1) with the observer
(4.4) by construction, and its oracle ((4.17), (4.19) vectorised).
"""

from __future__ import annotations

import numpy as np

from .. import direct
from ..planted import Planted, as_matrix, check_partition, normal_blocks, observer_rows
from .base import Family
from .blocks import ode_blocks

__all__ = ["FAMILY", "UnknownInputFamily", "from_blocks", "sized"]


def from_blocks(C, Eg, N22, J2, A_rest, D_rest, B, redundant=None) -> Planted:
    """x' = A x + B u + D v (4.1) with an observer (4.4) by construction, from given blocks.

    P = L − E C = [0; P2] with P2 = [I_k 0], L = [E1 C; P2 + E2 C], A[:k] = N22 P2 + J2 C,
    D = [0; D_rest] (so P D = 0): (4.17)–(4.19) hold with N12 = 0, J1 = 0.

    Parameters
    ----------
    C : (r, n) array_like
    Eg : (p, r) array_like
        The observer's E (rows E1: r̃, E2: k).
    N22 : (k, k) array_like
    J2 : (k, r) array_like
    A_rest : (n − k, n) array_like
    D_rest : (n − k, q) array_like
    B : (n, m) array_like
    redundant : (alpha, beta), optional
        State k is measured (C[0] = e_k) and x_k' = (alpha L + beta C) x + B[k] u, D[k] = 0.

    Returns
    -------
    Planted

    Raises
    ------
    ValueError, InvalidSystem
    """
    from ..systems import UnknownInputSystem

    C, L, A, rt = observer_rows(C, Eg, N22, J2, A_rest, redundant)
    k = L.shape[0] - rt
    D_rest = np.asarray(D_rest, dtype=float)
    D = np.vstack([np.zeros((k, D_rest.shape[1] if D_rest.ndim == 2 else 0)), as_matrix(D_rest, A.shape[0] - k)])
    if redundant is not None:
        D[k] = 0.0
    check_partition(C, L, rt)
    return Planted(UnknownInputSystem.from_matrices(A, np.array(B, dtype=float), C, D, L), rt, as_matrix(N22))


def sized(rng: np.random.Generator, n: int, r: int, p: int, r_tilde: int) -> Planted:
    """A system (4.1) of size n with one unknown input and an observer by construction
    (:func:`replication.families.unknown_input.from_blocks` on standard normal blocks).

    Parameters
    ----------
    rng : numpy.random.Generator
    n, r, p, r_tilde : int
        State, outputs, functionals, sliding variables.

    Returns
    -------
    Planted

    Raises
    ------
    ValueError
        Sizes for which the construction does not apply.
    """
    b = normal_blocks(rng, n, r, p, r_tilde)
    return from_blocks(D_rest=rng.standard_normal((n - (p - r_tilde), 1)), **b)


class UnknownInputFamily(Family):
    """KIND unknown-input (see the module docstring)."""

    kind = "unknown-input"

    def planted_blocks(self, src, d, redundant, N22, B, C, Mg, gamma):
        J2, A_rest, rel = ode_blocks(src, d, redundant)
        return from_blocks(C, Mg, N22, J2, A_rest, src.matrix(d["n"] - d["k"], d["q"]), B, rel)

    def sized(self, rng, n, r, p, r_tilde):
        return sized(rng, n, r, p, r_tilde)

    def direct(self, system, r_tilde):
        return direct.unknown_input_direct(system, r_tilde)


FAMILY = UnknownInputFamily()
