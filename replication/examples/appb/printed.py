"""The appendix' constructions as printed: T of (B.10) (read with A^{r-1}B, and literally), T of (B.14),
and the zero blocks (B.13a) prints."""

from __future__ import annotations

from sympy.polys.matrices import DomainMatrix

from ...realisation import Realisation, complement, krylov, obsv

__all__ = ["B13A_ZERO_BLOCKS", "b10_printed", "b10_literal_columns", "b14_printed"]

#: (B.13a) as printed: the zero blocks of Ā (the corrected form has only the upper right one)
B13A_ZERO_BLOCKS = ("upper right", "lower left")


def b10_printed(R: Realisation, r: int) -> DomainMatrix:
    """T of (B.10) as printed, with its "A^{r−1}" read as A^{r−1}B: [B AB … A^{r−1}B v_1 … v_{n−r}],
    the v_i independent of the Krylov columns.  It has r·m + n − r columns, so it is square only
    for m = 1 (or r = 0).

    Parameters
    ----------
    R : Realisation
    r : int
        rank C(A, B) (B.7).

    Returns
    -------
    DomainMatrix
        n × (r m + n − r).
    """
    K = krylov(R.A, R.B, r)
    return K.hstack(complement(K))


def b10_literal_columns(R: Realisation, r: int) -> int:
    """Columns of (B.10) read literally, [B AB … A^{r−2}B A^{r−1} v_1 … v_{n−r}]: the last
    Krylov block A^{r−1} is n × n.

    Parameters
    ----------
    R : Realisation
    r : int

    Returns
    -------
    int
    """
    n = R.A.shape[0]
    if r == 0:
        return n
    last = DomainMatrix.eye(n, R.A.domain)
    for _ in range(r - 1):
        last = R.A * last
    return krylov(R.A, R.B, r - 1).hstack(last).shape[1] + n - r


def b14_printed(R: Realisation, r: int) -> DomainMatrix:
    """T of (B.14) as printed: the rows C, CA, …, CA^{r−1}, then rows v_i spanning the orthogonal
    complement of their row space; (r p + n − r) × n, square only for p = 1 (or r = 0).

    Parameters
    ----------
    R : Realisation
    r : int
        rank O(C, A) (B.11).

    Returns
    -------
    DomainMatrix
    """
    O = obsv(R.A, R.C, r)
    return O.vstack(complement(O.transpose()).transpose())
