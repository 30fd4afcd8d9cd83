"""Random systems of each chapter's class, from a numpy Generator (exact small integers).

Shared by the report's deterministic campaigns (seeded) and by the hypothesis strategies
of ``tests/strategies.py`` (which draw the seed and the sizes).  Entries are small
integers, so every system is also exact rational data; zero entries are frequent so that
conditions fail often enough to exercise both sides of every "iff".
"""

from __future__ import annotations

import numpy as np

from . import linalg
from .errors import InvalidSystem
from .systems import DescriptorSystem, NeutralSystem

__all__ = ["full_row_rank", "functional", "neutral", "descriptor", "unknown_input", "unknown_input_system"]


def _ints(rng: np.random.Generator, shape, lo=-2, hi=2, zero_p=0.4) -> np.ndarray:
    a = rng.integers(lo, hi + 1, size=shape).astype(float)
    a[rng.random(shape) < zero_p] = 0.0
    return a


def _rank(M: np.ndarray) -> int:
    """Rank of a small integer matrix (floating point is exact enough at these sizes and
    entries; the systems themselves are analysed exactly where it matters)."""
    return linalg.rank_decision(M).rank


def full_row_rank(rng, rows: int, cols: int, tries: int = 50) -> np.ndarray:
    for _ in range(tries):
        M = _ints(rng, (rows, cols), zero_p=0.3)
        if _rank(M) == rows:
            return M
    raise RuntimeError("could not draw a full-row-rank matrix")


def functional(rng, C: np.ndarray, p: int, r_tilde: int, N: int, tries: int = 50) -> np.ndarray | None:
    """L = [G C; L2] with rank L = p and rank [C; L] = r + p − r̃ (form (3.9)/(6.9))."""
    r = C.shape[0]
    for _ in range(tries):
        G = full_row_rank(rng, r_tilde, r) if r_tilde else np.zeros((0, r))
        L2 = _ints(rng, (p - r_tilde, N), zero_p=0.3)
        L = np.vstack([G @ C, L2])
        if _rank(L) == p and _rank(np.vstack([C, L])) == r + p - r_tilde:
            return L
    return None


def neutral(
    rng: np.random.Generator, n: int, r: int, p: int, r_tilde: int, singular_E: bool = False
) -> NeutralSystem | None:
    """A random neutral system (3.1) with L in the form (3.9); None if the sizes are infeasible."""
    if not (1 <= r <= n and 1 <= p and 0 <= r_tilde <= min(r, p) and r + p - r_tilde <= n):
        return None
    C = full_row_rank(rng, r, n)
    L = functional(rng, C, p, r_tilde, n)
    if L is None:
        return None
    E = np.eye(n) if not singular_E else np.diag([1.0] * (n - 1) + [0.0])
    A = _ints(rng, (n, n), zero_p=0.3)
    Ad = _ints(rng, (n, n), zero_p=0.6)
    F = _ints(rng, (n, n), zero_p=0.7)
    B = _ints(rng, (n, 1), zero_p=0.2)
    return NeutralSystem.from_matrices(E, A, Ad, F, B, C, L)


def descriptor(rng: np.random.Generator, n: int, N: int, r: int, p: int, r_tilde: int) -> DescriptorSystem | None:
    """A random descriptor system (6.2) with E ∈ R^{n×N} of full row rank."""
    if not (1 <= n <= N and 1 <= r <= N and 1 <= p and 0 <= r_tilde <= min(r, p) and r + p - r_tilde <= N):
        return None
    E = full_row_rank(rng, n, N)
    C = full_row_rank(rng, r, N)
    L = functional(rng, C, p, r_tilde, N)
    if L is None:
        return None
    A = _ints(rng, (n, N), zero_p=0.3)
    B = _ints(rng, (n, 1), zero_p=0.2)
    return DescriptorSystem.from_matrices(E, A, B, C, L)


def unknown_input(rng: np.random.Generator, n: int, q: int, r: int, case: int, w_deficient: bool = False):
    """A random system (6.1) → (6.2) for the special cases of §6.3.

    case 1: L = I_{n+q}; case 2: Rank [C; L] = n + q; case 3: W of full column rank and a
    general functional.  ``w_deficient`` makes W rank deficient (cases 1, 2), so that (6.58)
    fails.
    """
    N = n + q
    if not (1 <= q <= r <= N):
        return None
    for _ in range(30):
        Ab = _ints(rng, (n, n), zero_p=0.3)
        D = _ints(rng, (n, q), zero_p=0.3)
        Cb = _ints(rng, (r, n), zero_p=0.3)
        W = full_row_rank(rng, q, r).T if not w_deficient else np.zeros((r, q))
        if w_deficient and q >= 1 and r >= 1:
            W[:, 0] = _ints(rng, (r,), zero_p=0.3)
        C = np.hstack([Cb, W])
        if _rank(C) != r:
            continue
        if case == 1:
            L = np.eye(N)
        elif case == 2:
            rt = int(rng.integers(0, r + 1))
            G = full_row_rank(rng, rt, r) if rt else np.zeros((0, r))
            L2 = None
            for _ in range(30):
                cand = _ints(rng, (N - r, N), zero_p=0.3)
                if _rank(np.vstack([C, cand])) == N:
                    L2 = cand
                    break
            if L2 is None:
                continue
            L = np.vstack([G @ C, L2])
        else:
            p = int(rng.integers(1, N + 1))
            rt = int(rng.integers(max(0, r + p - N), min(r, p) + 1)) if max(0, r + p - N) <= min(r, p) else None
            L = None if rt is None else functional(rng, C, p, rt, N)
            if L is None:
                continue
        try:
            return DescriptorSystem.from_unknown_input(Ab, np.ones((n, 1)), D, Cb, W, L)
        except InvalidSystem:  # a draw violating a standing assumption (e.g. rank Cbar): draw again
            continue
    return None


def unknown_input_system(rng: np.random.Generator, n: int, q: int, r: int, p: int, r_tilde: int):
    """A random system (4.1)–(4.3) with L in the form (4.9); None if the sizes are infeasible."""
    from .systems import UnknownInputSystem

    if not (1 <= r <= n and 1 <= p and 0 <= r_tilde <= min(r, p) and r + p - r_tilde <= n and q >= 0):
        return None
    C = full_row_rank(rng, r, n)
    L = functional(rng, C, p, r_tilde, n)
    if L is None:
        return None
    A = _ints(rng, (n, n), zero_p=0.3)
    B = _ints(rng, (n, 1), zero_p=0.2)
    D = _ints(rng, (n, q), zero_p=0.4)
    return UnknownInputSystem.from_matrices(A, B, C, D, L)
