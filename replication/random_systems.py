"""Random systems of each chapter's class, from a numpy Generator (exact small integers).

Shared by the report's deterministic campaigns (seeded) and by the hypothesis strategies
of ``tests/strategies.py`` (which draw the seed and the sizes).  Entries are small
integers, so every system is also exact rational data; zero entries are frequent so that
conditions fail often enough to exercise both sides of every "iff".
"""
from __future__ import annotations

import numpy as np

from . import linalg
from .systems import DescriptorSystem, NeutralSystem


def _ints(rng: np.random.Generator, shape, lo=-2, hi=2, zero_p=0.4) -> np.ndarray:
    a = rng.integers(lo, hi + 1, size=shape).astype(float)
    a[rng.random(shape) < zero_p] = 0.0
    return a


def full_row_rank(rng, rows: int, cols: int, tries: int = 50) -> np.ndarray:
    for _ in range(tries):
        M = _ints(rng, (rows, cols), zero_p=0.3)
        if linalg.exact_rank(M) == rows:
            return M
    raise RuntimeError("could not draw a full-row-rank matrix")


def functional(rng, C: np.ndarray, p: int, r_tilde: int, N: int, tries: int = 50) -> np.ndarray | None:
    """L = [G C; L2] with rank L = p and rank [C; L] = r + p − r̃ (form (3.9)/(6.9))."""
    r = C.shape[0]
    for _ in range(tries):
        G = full_row_rank(rng, r_tilde, r) if r_tilde else np.zeros((0, r))
        L2 = _ints(rng, (p - r_tilde, N), zero_p=0.3)
        L = np.vstack([G @ C, L2])
        if linalg.exact_rank(L) == p and linalg.exact_rank(np.vstack([C, L])) == r + p - r_tilde:
            return L
    return None


def neutral(rng: np.random.Generator, n: int, r: int, p: int, r_tilde: int, singular_E: bool = False) -> NeutralSystem | None:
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
