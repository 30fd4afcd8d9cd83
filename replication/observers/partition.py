"""Step 1 of every Design Algorithm: L = [L1; L2] with L1 = G C ((3.9)–(3.10),
(4.9)–(4.10), (5.5)–(5.6), (6.9)–(6.10)).

The thesis assumes the first r̃ rows of L already lie in the row space of C.  For any
other L an orthogonal Q is found such that the first r̃ rows of Q L do; the design is then
carried out for the functional Q z and mapped back to z (``replication.observers.core``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import linalg

__all__ = ["Partition", "partition_L"]


@dataclass(frozen=True)
class Partition:
    """Q L = [L1; L2] with L1 = G C and r̃ = rank C + rank L − rank [C; L].

    Attributes
    ----------
    L1, L2 : ndarray
        The rows of Q L in and (generically) outside the row space of C.
    G : ndarray
        r̃ × r with L1 = G C.
    Q : ndarray
        Orthogonal; the identity when L is already in the thesis' form.
    r_tilde : int
        The number of sliding variables (dim e_y).
    transformed : bool
        Q ≠ I.
    rank_CL : RankDecision
        The decision rank [C; L] that fixes r̃, with its margin.
    """

    L1: np.ndarray
    L2: np.ndarray
    G: np.ndarray
    Q: np.ndarray
    r_tilde: int
    transformed: bool
    rank_CL: linalg.RankDecision


def partition_L(L, C, rtol=None, sliding: bool = True) -> Partition:
    """Partition L as in step 1 of the Design Algorithms.

    Parameters
    ----------
    L : (p, N) array_like
    C : (r, N) array_like
    rtol : float, optional
        Relative rank tolerance.
    sliding : bool
        False for an observer without a sliding part (Darouach, §2.2.3): r̃ = 0, L2 = L.

    Returns
    -------
    Partition
    """
    L = np.asarray(L, dtype=float)
    C = np.asarray(C, dtype=float)
    p, r = L.shape[0], C.shape[0]
    # C and L carry different units: each is scaled to norm 1 before they are stacked (the
    # rank does not change), so that a C of 1e-100 is not judged against an L of 1
    Cn, Ln = _unit(C), _unit(L)
    d = linalg.rank_decision(np.vstack([Cn, Ln]), rtol)
    rt = r + p - d.rank if sliding else 0
    head_in_C = rt == 0 or linalg.rank_decision(np.vstack([Cn, Ln[:rt]]), rtol).rank == r
    Q = np.eye(p) if head_in_C else _rows_into_row_space(Ln, Cn, rtol)
    QL = Q @ L
    L1, L2 = QL[:rt], QL[rt:]
    G = L1 @ np.linalg.pinv(C) if rt else np.zeros((0, r))
    return Partition(L1, L2, G, Q, rt, not head_in_C, d)


def _unit(M: np.ndarray) -> np.ndarray:
    s = np.linalg.norm(M, 2) if M.size else 0.0
    return M / s if s > 0 else M


def _rows_into_row_space(L, C, rtol):
    """Orthogonal Q whose first rows a satisfy aᵀ L ∈ rowspace(C).

    The coefficient vectors a with aᵀ L = bᵀ C form the null space of [Lᵀ, −Cᵀ]
    projected on its first p entries; Q's first rows span them, the rest complete Q.
    """
    p = L.shape[0]
    K = np.hstack([L.T, -C.T])
    _, _, Vt = np.linalg.svd(K)
    nk = K.shape[1] - linalg.rank_decision(K, rtol).rank
    _, _, Wt = np.linalg.svd(Vt[K.shape[1] - nk :, :p])
    return Wt
