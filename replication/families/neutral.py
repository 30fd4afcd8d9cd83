"""The family of KIND neutral (Chapter 3): neutral-delay systems (3.1) with the observer (3.2)
by construction, and its oracle ((3.16)–(3.19) vectorised).
"""

from __future__ import annotations

import numpy as np

from .. import direct
from ..planted import Planted, as_matrix, check_partition, free_rows, implicit_observer_blocks
from ..systems import NeutralSystem
from .base import Family
from .blocks import implicit_relation, state_rows

__all__ = ["FAMILY", "NeutralFamily", "from_blocks", "sized"]


def from_blocks(E, C, M, N21, N22, T2, Jd2, A_rest, Ad_rest, F_rest, B, redundant=None) -> Planted:
    """A neutral system (3.1) with an observer (3.2) by construction, from given blocks.

    In the tilde matrices, with P = [0; P2], P2 = [I_k 0]: L = [M1 C; E[:k] + M2 C],
    A[:k] = N21 L1 + N22 L2 + T2 C, A_d[:k] = J_d2 C, F[:k] = 0 solve (3.16)–(3.19).

    Parameters
    ----------
    E : (n, n) array_like
    C : (r, n) array_like
    M : (p, r) array_like
    N21, N22, T2 : array_like
        (k × r̃), (k × k), (k × r).
    Jd2 : (k, r) array_like
    A_rest, Ad_rest, F_rest : (n − k, n) array_like
    B : (n, m) array_like
    redundant : (g, alpha, beta, delta), optional
        Equation k becomes (g C) x' = (alpha L + beta C) x + (delta C) x(t − τ) + B[k] u
        with F[k] = 0 (a measured relation).

    Returns
    -------
    Planted

    Raises
    ------
    ValueError, InvalidSystem
        As :func:`replication.families.descriptor.from_blocks`.
    """
    E, C, M = (np.array(x, dtype=float) for x in (E, C, M))
    N22 = as_matrix(N22)
    k, p, n, r = N22.shape[0], M.shape[0], E.shape[0], C.shape[0]
    rt = p - k
    if not (0 <= k <= n and rt >= 0):
        raise ValueError("planted neutral: need 0 <= p - r~ <= n")
    L = np.vstack([M[:rt] @ C, E[:k] + M[rt:] @ C])
    A = np.vstack(
        [as_matrix(N21, k, rt) @ L[:rt] + N22 @ L[rt:] + as_matrix(T2, k, r) @ C, as_matrix(A_rest, n - k, n)]
    )
    Ad = np.vstack([as_matrix(Jd2, k, r) @ C, as_matrix(Ad_rest, n - k, n)])
    F = np.vstack([np.zeros((k, n)), as_matrix(F_rest, n - k, n)])
    if redundant is not None:
        g, alpha, beta, delta = (np.asarray(v, dtype=float) for v in redundant)
        if k >= n:
            raise ValueError("planted neutral: a redundant measurement needs p - r~ < n")
        E[k], A[k], Ad[k], F[k] = g @ C, alpha @ L + beta @ C, delta @ C, 0.0
    check_partition(C, L, rt)
    return Planted(NeutralSystem.from_matrices(E, A, Ad, F, np.array(B, dtype=float), C, L), rt, N22)


def sized(rng: np.random.Generator, n: int, r: int, p: int, r_tilde: int) -> Planted:
    """A neutral system (3.1) with an observer (3.2) by construction (p − r̃ ≤ n).

    In the tilde matrices: P Ẽ + M C̃ = L̃, N L̃ + T C̃ = P Ã, P Ã_d = J_d C̃, P F̃ = 0
    ((3.16)–(3.19) with T = J − N M), solved for Ã, Ã_d, F̃ with P1 = 0 as in
    :func:`replication.families.descriptor.sized`.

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
    k = p - r_tilde
    if not (1 <= k <= n and r_tilde <= r and r + k <= n):
        raise ValueError("planted neutral: need 1 <= p - r~ <= n, r~ <= r, r + p - r~ <= n")
    E = np.eye(n) + 0.1 * rng.standard_normal((n, n))
    b = implicit_observer_blocks(rng, E, r, p, r_tilde)
    C, P2 = b["C"], b["P2"]
    Ad = b["P2_pinv"] @ rng.standard_normal((k, r)) @ C + free_rows(rng, P2, n)
    F = 0.3 * free_rows(rng, P2, n) / max(1.0, n**0.5)
    B = rng.standard_normal((n, 1))
    return Planted(NeutralSystem.from_matrices(E, b["A"], Ad, F, B, C, b["L"]), r_tilde, b["N22"])


class NeutralFamily(Family):
    """KIND neutral (see the module docstring)."""

    kind = "neutral"
    implicit = True
    state_sizes = (2, 4)

    def planted_blocks(self, src, d, redundant, N22, B, C, Mg, gamma):
        n, r, k, rt = d["n"], d["r"], d["k"], d["rt"]
        rel = implicit_relation(src, redundant, r, rt + k, rt)
        E = np.eye(n) if src.integer(0, 1) else state_rows(src, k, n, n, r)
        return from_blocks(
            E,
            C,
            Mg,
            src.matrix(k, rt),
            N22,
            src.matrix(k, r),
            src.matrix(k, r),
            src.matrix(n - k, n),
            src.matrix(n - k, n),
            src.matrix(n - k, n),
            B,
            rel + (src.matrix(1, r)[0],) if redundant else None,
        )

    def sized(self, rng, n, r, p, r_tilde):
        return sized(rng, n, r, p, r_tilde)

    def direct(self, system, r_tilde):
        return direct.neutral_direct(system, r_tilde)


FAMILY = NeutralFamily()
