"""The integer blocks every family's seeded draw is assembled from.

Each function draws from a *source* — :class:`replication.campaign.RngSource` (a numpy
Generator, the campaign) or the hypothesis source of ``tests/strategies.py`` — with the
methods ``integer(lo, hi)``, ``matrix(rows, cols)`` and ``reject()``.  Entries are small
integers, so every drawn system is exact data and a counterexample is readable.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "draw_hurwitz",
    "output_matrix",
    "full_rank_rows",
    "functional_gain",
    "state_rows",
    "coefficients",
    "ode_blocks",
    "implicit_relation",
    "draw_unstable_block",
    "draw_axis_block",
    "blockdiag",
]


def draw_hurwitz(src, k: int) -> np.ndarray:
    """A k × k integer block upper-triangular matrix with eigenvalues in the open left
    half-plane: 1×1 blocks −d (d = 1..4, repeats allowed) and 2×2 blocks [[a, b], [−c, a]]
    (a = −1, −2; b, c = 1, 2: eigenvalues a ± i√(bc)); integers above the blocks.

    Parameters
    ----------
    src : source
    k : int

    Returns
    -------
    ndarray
    """
    N = np.triu(src.matrix(k, k), 1) if k else np.zeros((0, 0))
    i = 0
    while i < k:
        if i + 1 < k and src.integer(0, 2) == 0:
            a, b, c = -src.integer(1, 2), src.integer(1, 2), src.integer(1, 2)
            N[i : i + 2, i : i + 2] = [[a, b], [-c, a]]
            i += 2
        else:
            N[i, i] = -src.integer(1, 4)
            N[i + 1 :, i] = 0.0
            i += 1
    return N


def output_matrix(src, r: int, n: int) -> np.ndarray:
    """C = [X I_r] (full row rank by construction; the changes of basis mix it).

    Parameters
    ----------
    src : source
    r, n : int

    Returns
    -------
    ndarray
    """
    return np.hstack([src.matrix(r, n - r), np.eye(r)])


def full_rank_rows(src, rows: int, cols: int) -> np.ndarray:
    """[I_rows Y]: full row rank by construction (the changes of basis mix it).

    Parameters
    ----------
    src : source
    rows, cols : int

    Returns
    -------
    ndarray
    """
    return np.hstack([np.eye(rows), src.matrix(rows, cols - rows)]) if rows else np.zeros((0, cols))


def functional_gain(src, rt: int, k: int, r: int) -> np.ndarray:
    """The observer's gain on y (M of (3.19)/(6.18), E of (4.13)): its first r̃ rows
    [I Y] (so that L1 = G C has full row rank r̃), the other k rows free.

    Parameters
    ----------
    src : source
    rt, k, r : int
        r̃, p − r̃ and the number of outputs.

    Returns
    -------
    ndarray
    """
    return np.vstack([full_rank_rows(src, rt, r), src.matrix(k, r)])


def state_rows(src, k: int, n: int, N: int, r: int) -> np.ndarray:
    """E of (3.1)/(6.2): its first k rows [I_k Z 0] (independent of C = [X I_r] by
    construction, so rank [C; L] = r + k), the others free.

    Parameters
    ----------
    src : source
    k, n, N, r : int

    Returns
    -------
    ndarray
    """
    head = np.hstack([np.eye(k), src.matrix(k, N - k - r), np.zeros((k, r))])
    return np.vstack([head, src.matrix(n - k, N)])


def coefficients(src, width: int, nonzero_from: int) -> np.ndarray:
    """A row of integers with an entry ≠ 0 at or after ``nonzero_from`` (the L2 part of a
    redundant relation must be nonzero for it to move a mode).

    Parameters
    ----------
    src : source
    width, nonzero_from : int

    Returns
    -------
    ndarray
    """
    v = src.matrix(1, width)[0]
    if nonzero_from < width and not np.any(v[nonzero_from:]):
        v[nonzero_from] = 1.0
    return v


def draw_unstable_block(src) -> np.ndarray:
    """A block that is not Hurwitz: λ = 1, 2; the pair 1 ± i b; or a Jordan block at 1.

    Parameters
    ----------
    src : source

    Returns
    -------
    ndarray
    """
    which = src.integer(0, 2)
    if which == 0:
        return np.array([[float(src.integer(1, 2))]])
    if which == 1:
        b = float(src.integer(1, 2))
        return np.array([[1.0, b], [-b, 1.0]])
    return np.array([[1.0, 1.0], [0.0, 1.0]])


def draw_axis_block(src) -> np.ndarray:
    """A block with eigenvalues on the imaginary axis: 0, or ± i b.

    Parameters
    ----------
    src : source

    Returns
    -------
    ndarray
    """
    if src.integer(0, 1) == 0:
        return np.zeros((1, 1))
    b = float(src.integer(1, 2))
    return np.array([[0.0, b], [-b, 0.0]])


def blockdiag(X, Y) -> np.ndarray:
    """diag(X, Y).

    Parameters
    ----------
    X, Y : ndarray

    Returns
    -------
    ndarray
    """
    return np.block([[X, np.zeros((X.shape[0], Y.shape[1]))], [np.zeros((Y.shape[0], X.shape[1])), Y]])


def ode_blocks(src, d: dict, redundant: bool) -> tuple:
    """The blocks of an ODE construction (Chapters 2, 4, 5) after the common ones: J2, the free
    rows A_rest and, with a redundant measurement, its coefficients (alpha, beta).

    Parameters
    ----------
    src : source
    d : dict
        The shape (:meth:`.base.Family.shape`).
    redundant : bool

    Returns
    -------
    (ndarray, ndarray, tuple or None)
    """
    n, r, k, rt = d["n"], d["r"], d["k"], d["rt"]
    J2, A_rest = src.matrix(k, r), src.matrix(n - k, n)
    return J2, A_rest, ((coefficients(src, rt + k, rt), src.matrix(1, r)[0]) if redundant else None)


def implicit_relation(src, redundant: bool, r: int, p: int, rt: int) -> tuple | None:
    """The measured relation (g, alpha, beta) of an implicit construction ((3.1), (6.2)) with a
    redundant measurement, else None.

    Parameters
    ----------
    src : source
    redundant : bool
    r, p, rt : int

    Returns
    -------
    tuple or None
    """
    g = coefficients(src, r, 0) if redundant else None
    return (g, coefficients(src, p, rt), src.matrix(1, r)[0]) if redundant else None
