"""Shared hypothesis strategies: systems of every chapter's class, built from hypothesis
primitives so that a failing example shrinks entry by entry to small integers.

* :func:`cases` — the families of ``replication.campaign`` (planted systems with an
  observer by construction, systems violating exactly one condition, modes on or near the
  imaginary axis, changes of basis) for every KIND: the campaign draws the same
  generators from a seed, the tests draw them here through :class:`DrawSource`;
* :func:`neutral_systems`, :func:`descriptor_systems` — general random systems (no
  construction: an observer may or may not exist), entries drawn one by one;
* :func:`requested_poles` — a request for N22 that contains its fixed modes;
* :func:`same_spectrum` — multiset comparison of spectra.
"""
from __future__ import annotations

import numpy as np
from hypothesis import assume, reject
from hypothesis import strategies as st

from replication import campaign

ENTRY = campaign.ENTRY


class DrawSource:
    """The source protocol of ``replication.campaign`` (integer, matrix, reject) on a
    hypothesis ``draw``: every entry is its own ``st.integers`` draw (shrinks to 0)."""

    def __init__(self, draw):
        self.draw = draw

    def integer(self, lo: int, hi: int) -> int:
        return self.draw(st.integers(lo, hi))

    def matrix(self, rows: int, cols: int, lo: int = -ENTRY, hi: int = ENTRY) -> np.ndarray:
        flat = self.draw(st.lists(st.integers(lo, hi), min_size=rows * cols, max_size=rows * cols))
        return np.array(flat, dtype=float).reshape(rows, cols)

    def reject(self):
        reject()


@st.composite
def cases(draw, kind: str, families=("planted",), transform=None):
    """A ``replication.families.Case`` of KIND from one of ``families`` (drawn)."""
    family = draw(st.sampled_from(families))
    return campaign.draw_case(DrawSource(draw), kind, family, transform)


@st.composite
def requested_poles(draw, fixed, k: int):
    """All k wanted eigenvalues of N22: the fixed modes (which no Z2 moves) and k − #fixed
    drawn ones (``campaign.draw_poles``: −a/2 and −a/2 ± i b/2, distinct)."""
    return [complex(z) for z in fixed] + campaign.draw_poles(DrawSource(draw), k - len(fixed))


@st.composite
def int_matrices(draw, rows, cols, lo=-3, hi=3):
    flat = draw(st.lists(st.integers(lo, hi), min_size=rows * cols, max_size=rows * cols))
    return np.array(flat, dtype=float).reshape(rows, cols)


def _functional(draw, C, p: int, rt: int):
    """L = [G C; L2] with rank L = p and rank [C; L] = r + p − r̃ (the form (3.9)/(6.9))."""
    from replication import linalg

    r, cols = C.shape
    G = draw(int_matrices(rt, r, -2, 2))
    L2 = draw(int_matrices(p - rt, cols, -2, 2))
    L = np.vstack([G @ C, L2])
    assume(linalg.rank_decision(L).rank == p and linalg.rank_decision(np.vstack([C, L])).rank == r + p - rt)
    return L


@st.composite
def neutral_systems(draw, n_max: int = 3):
    """A general neutral system (3.1), L in the form (3.9), and its r̃ (no construction)."""
    from replication import linalg
    from replication.errors import InvalidSystem
    from replication.systems import NeutralSystem

    n = draw(st.integers(2, n_max))
    r = draw(st.integers(1, n))
    p = draw(st.integers(1, n))
    rt = draw(st.integers(0, min(r, p)))
    assume(r + p - rt <= n)
    C = draw(int_matrices(r, n, -2, 2))
    assume(linalg.rank_decision(C).rank == r)
    L = _functional(draw, C, p, rt)
    E = np.eye(n) if not draw(st.booleans()) else np.diag([1.0] * (n - 1) + [0.0])
    A, Ad, F = (draw(int_matrices(n, n, -2, 2)) for _ in range(3))
    B = draw(int_matrices(n, 1, -2, 2))
    try:
        return NeutralSystem.from_matrices(E, A, Ad, F, B, C, L), rt
    except InvalidSystem:
        reject()


@st.composite
def descriptor_systems(draw, N_max: int = 5):
    """A general descriptor system (6.2), L in the form (6.9), and its r̃ (no construction)."""
    from replication import linalg
    from replication.errors import InvalidSystem
    from replication.systems import DescriptorSystem

    N = draw(st.integers(2, N_max))
    n = draw(st.integers(1, N))
    r = draw(st.integers(1, N))
    p = draw(st.integers(1, N))
    rt = draw(st.integers(0, min(r, p)))
    assume(r + p - rt <= N)
    E = draw(int_matrices(n, N, -2, 2))
    C = draw(int_matrices(r, N, -2, 2))
    assume(linalg.rank_decision(E).rank == n and linalg.rank_decision(C).rank == r)
    L = _functional(draw, C, p, rt)
    A, B = draw(int_matrices(n, N, -2, 2)), draw(int_matrices(n, 1, -2, 2))
    try:
        return DescriptorSystem.from_matrices(E, A, B, C, L), rt
    except InvalidSystem:
        reject()


@st.composite
def stable_poles(draw, k: int):
    """k poles in the open left half-plane, complex ones in conjugate pairs, distinct."""
    return campaign.draw_poles(DrawSource(draw), k)


def same_spectrum(a, b, tol: float = 1e-6) -> bool:
    """Multiset equality of two lists of complex numbers up to tol (greedy matching)."""
    rest = [complex(x) for x in b]
    if len(rest) != len(a):
        return False
    for x in a:
        j = min(range(len(rest)), key=lambda i: abs(rest[i] - complex(x)))
        if abs(rest[j] - complex(x)) > tol * max(1.0, abs(complex(x))):
            return False
        rest.pop(j)
    return True
