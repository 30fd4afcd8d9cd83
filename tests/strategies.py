"""Shared hypothesis strategies: random systems of each chapter's class.

They draw sizes and a seed and delegate the construction to
``replication.random_systems`` (the same builders the report's seeded campaigns use),
so that a failing example is reproducible from its printed seed.
"""
from __future__ import annotations

import numpy as np
from hypothesis import assume
from hypothesis import strategies as st

from replication import random_systems


@st.composite
def neutral_systems(draw, n_max: int = 3):
    n = draw(st.integers(2, n_max))
    r = draw(st.integers(1, n))
    p = draw(st.integers(1, n))
    rt = draw(st.integers(0, min(r, p)))
    seed = draw(st.integers(0, 2**32 - 1))
    singular = draw(st.booleans())
    sys_ = random_systems.neutral(np.random.default_rng(seed), n, r, p, rt, singular_E=singular)
    assume(sys_ is not None)
    return sys_, rt


@st.composite
def descriptor_systems(draw, N_max: int = 5):
    N = draw(st.integers(2, N_max))
    n = draw(st.integers(1, N))
    r = draw(st.integers(1, N))
    p = draw(st.integers(1, N))
    rt = draw(st.integers(0, min(r, p)))
    seed = draw(st.integers(0, 2**32 - 1))
    sys_ = random_systems.descriptor(np.random.default_rng(seed), n, N, r, p, rt)
    assume(sys_ is not None)
    return sys_, rt


@st.composite
def int_matrices(draw, rows, cols, lo=-3, hi=3):
    flat = draw(st.lists(st.integers(lo, hi), min_size=rows * cols, max_size=rows * cols))
    return np.array(flat, dtype=float).reshape(rows, cols)


@st.composite
def stable_poles(draw, k: int):
    """k poles in the open left half-plane, complex ones in conjugate pairs, distinct."""
    poles: list[complex] = []
    while len(poles) < k:
        re = -draw(st.floats(0.5, 6.0))
        if k - len(poles) >= 2 and draw(st.booleans()):
            im = draw(st.floats(0.3, 4.0))
            poles += [complex(re, im), complex(re, -im)]
        else:
            poles.append(complex(re, 0))
    assume(min((abs(a - b) for i, a in enumerate(poles) for b in poles[i + 1:]), default=1.0) > 0.2)
    return poles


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
