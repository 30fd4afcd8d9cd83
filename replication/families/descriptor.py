"""The family of KIND descriptor (Chapter 6): descriptor systems E x' = A x + B u (6.2) with
the observer (6.3) by construction, and its oracle ((6.16)–(6.18) vectorised).
"""

from __future__ import annotations

import numpy as np

from .. import direct
from ..planted import Planted, as_matrix, check_partition, implicit_observer_blocks
from ..systems import DescriptorSystem
from .base import Family
from .blocks import implicit_relation, state_rows

__all__ = ["FAMILY", "DescriptorFamily", "from_blocks", "sized"]


def from_blocks(E, C, M, N21, N22, T2, A_rest, B, redundant=None) -> Planted:
    """E x' = A x + B u (6.2) with an observer (6.3) by construction, from given blocks.

    With P = [0; P2], P2 = [I_k 0], N12 = 0, T1 = −N11 M1: L = [M1 C; E[:k] + M2 C] and
    A[:k] = N21 L1 + N22 L2 + T2 C solve (6.16)–(6.18) (T = J − N M); the rows A[k:] are
    ``A_rest``.

    Parameters
    ----------
    E : (n, N) array_like
    C : (r, N) array_like
    M : (p, r) array_like
        Rows M1 (r̃) and M2 (k = p − r̃).
    N21 : (k, r̃) array_like
    N22 : (k, k) array_like
        The planted N22 (Hurwitz for a system with an observer).
    T2 : (k, r) array_like
    A_rest : (n − k, N) array_like
    B : (n, m) array_like
    redundant : (g, alpha, beta), optional
        Replace equation k by the measured relation (g C) x' = (alpha L + beta C) x:
        E[k] = g C, A[k] = alpha L + beta C (g: r, alpha: p, beta: r); needs k < n.

    Returns
    -------
    Planted

    Raises
    ------
    ValueError
        Inconsistent sizes, or rank [C; L] ≠ r + k (the planted r̃ would not be the partition's).
    InvalidSystem
        A standing assumption of (6.2) fails (rank of E, C or L).
    """
    E, C, M = (np.array(x, dtype=float) for x in (E, C, M))
    N22 = as_matrix(N22)
    k, p = N22.shape[0], M.shape[0]
    rt, n = p - k, E.shape[0]
    if not (0 <= k <= n and rt >= 0):
        raise ValueError("planted descriptor: need 0 <= p - r~ <= n")
    L = np.vstack([M[:rt] @ C, E[:k] + M[rt:] @ C])
    A = np.vstack(
        [
            as_matrix(N21, k, rt) @ L[:rt] + N22 @ L[rt:] + as_matrix(T2, k, C.shape[0]) @ C,
            as_matrix(A_rest, n - k, E.shape[1]),
        ]
    )
    if redundant is not None:
        g, alpha, beta = (np.asarray(v, dtype=float) for v in redundant)
        if k >= n:
            raise ValueError("planted descriptor: a redundant measurement needs p - r~ < n")
        E[k] = g @ C
        A[k] = alpha @ L + beta @ C
    check_partition(C, L, rt)
    return Planted(DescriptorSystem.from_matrices(E, A, np.array(B, dtype=float), C, L), rt, N22)


def sized(rng: np.random.Generator, n: int, N: int, r: int, p: int, r_tilde: int) -> Planted:
    """E x' = A x + B u (6.2) with an observer (6.3) by construction (p − r̃ ≤ n).

    Chosen: E (n × N), C, P2, M, N11, N21, N22 (Hurwitz), T2; then P1 = 0, N12 = 0,
    T1 = −N11 M1, L = [M1 C; P2 E + M2 C] and A = P2⁺(N21 L1 + N22 L2 + T2 C) + (I − P2⁺P2) Y
    solve (6.16)–(6.18) with T = J − N M.

    Parameters
    ----------
    rng : numpy.random.Generator
    n, N : int
        E is n × N.
    r, p, r_tilde : int
        Outputs, functionals, sliding variables.

    Returns
    -------
    Planted

    Raises
    ------
    ValueError
        Sizes for which the construction does not apply.
    """
    k = p - r_tilde
    if not (1 <= k <= n <= N and r_tilde <= r and r + k <= N):
        raise ValueError("planted descriptor: need 1 <= p - r~ <= n <= N, r~ <= r, r + p - r~ <= N")
    E = rng.standard_normal((n, N))
    b = implicit_observer_blocks(rng, E, r, p, r_tilde)
    B = rng.standard_normal((n, 1))
    return Planted(DescriptorSystem.from_matrices(E, b["A"], B, b["C"], b["L"]), r_tilde, b["N22"])


class DescriptorFamily(Family):
    """KIND descriptor (see the module docstring)."""

    kind = "descriptor"
    implicit = True

    def sizes(self, src):
        N = src.integer(2, 5)
        return src.integer(min(2, N), N), N  # n >= 2 leaves room for a redundant equation

    def planted_blocks(self, src, d, redundant, N22, B, C, Mg, gamma):
        n, N, r, k, rt = d["n"], d["N"], d["r"], d["k"], d["rt"]
        rel = implicit_relation(src, redundant, r, rt + k, rt)
        return from_blocks(
            state_rows(src, k, n, N, r), C, Mg, src.matrix(k, rt), N22, src.matrix(k, r), src.matrix(n - k, N), B, rel
        )

    def sized(self, rng, n, r, p, r_tilde):
        """E of n × (n + max(1, n/4)): the benchmark's rectangular descriptor system."""
        return sized(rng, n, n + max(1, n // 4), r, p, r_tilde)

    def direct(self, system, r_tilde):
        return direct.descriptor_direct(system, r_tilde)


FAMILY = DescriptorFamily()
