"""Exact realisation theory of x' = A x + B u, y = C x over the rationals (Appendix B, (B.1)-(B.14)).

Realisations are sympy ``DomainMatrix`` triples (over ZZ for integer data, QQ after a transformation);
every rank is decided by :func:`replication.linalg.exact_rank`.  Here: the controllability and
observability matrices (B.7), (B.11), Markov parameters and exact transfer-function equality,
similarity transformations (B.4), (B.8), (B.12), the controllable and observable decompositions
(B.9), (B.13) with the standard (pivot-column) transformations, Roth's theorem for the
block-diagonal form, the minimal order (Ho-Kalman Hankel rank; SISO degree) and a minimal
realisation; and in floats the controllability Gramian, steering and state reconstruction of
Definitions B 2.1-2.3.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.linalg
import sympy as sp
from scipy.integrate import solve_ivp
from sympy.polys.matrices import DomainMatrix

from . import linalg
from .tolerances import ODE_ATOL, ODE_RTOL

__all__ = [
    "QQ",
    "Realisation",
    "qq",
    "zz",
    "exact_rank",
    "krylov",
    "obsv",
    "markov",
    "same_tf",
    "tf_matches",
    "transform",
    "complement",
    "submatrix",
    "dual",
    "ctrb_form",
    "obsv_form",
    "leading",
    "ctrb_pivot_T",
    "obsv_pivot_T",
    "obsv_pivot_P",
    "block_diagonal_T",
    "block_diagonal_pair",
    "hankel_rank",
    "siso_degree",
    "minimal_realisation",
    "gramian",
    "steer_miss",
    "reconstruction_error",
]

QQ, ZZ = sp.QQ, sp.ZZ
#: integers below this magnitude are exact in int64 (linalg.exact_rank's integer fast path)
_INT64_SAFE = 2**62


class Realisation(NamedTuple):
    """{A, B, C} of (B.1)-(B.2) as exact matrices (sympy DomainMatrix over ZZ for the drawn systems,
    over QQ after a transformation)."""

    A: DomainMatrix
    B: DomainMatrix
    C: DomainMatrix


def qq(M) -> DomainMatrix:
    """An exact rational matrix.

    Parameters
    ----------
    M : ndarray of int, nested list, sympy.Matrix or DomainMatrix

    Returns
    -------
    DomainMatrix over QQ
    """
    if isinstance(M, DomainMatrix):
        return M.convert_to(QQ)
    if isinstance(M, sp.MatrixBase):
        return DomainMatrix.from_Matrix(M).convert_to(QQ)
    return zz(M).convert_to(QQ)


def zz(M) -> DomainMatrix:
    """An exact integer matrix (the drawn systems: integer arithmetic is much faster than rational).

    Parameters
    ----------
    M : ndarray of int or nested list

    Returns
    -------
    DomainMatrix over ZZ
    """
    a = np.asarray(M)
    if a.size == 0:
        return DomainMatrix.zeros(a.shape, ZZ)
    return DomainMatrix([[ZZ(int(x)) for x in row] for row in a.tolist()], a.shape, ZZ)


def exact_rank(M: DomainMatrix) -> int:
    """Rank over the rationals, decided by :func:`replication.linalg.exact_rank` (denominators
    cleared first, which does not change the rank; integer data go through its fast path).

    Parameters
    ----------
    M : DomainMatrix

    Returns
    -------
    int
    """
    Z = M.clear_denoms(convert=True)[1] if M.domain == QQ else M
    ints = Z.to_list()
    if all(abs(x) < _INT64_SAFE for row in ints for x in row):
        return linalg.exact_rank(np.array(ints, dtype=np.int64).reshape(M.shape))
    return linalg.exact_rank(M.to_Matrix())


def krylov(A: DomainMatrix, B: DomainMatrix, k: int) -> DomainMatrix:
    """[B AB … A^{k−1}B]: the controllability matrix C(A, B) of (B.7) for k = n.

    Parameters
    ----------
    A, B : DomainMatrix
    k : int
        Number of blocks (0 gives an n×0 matrix).

    Returns
    -------
    DomainMatrix
    """
    blocks, X = [], B
    for _ in range(k):
        blocks.append(X)
        X = A * X
    return DomainMatrix.zeros((A.shape[0], 0), A.domain).hstack(*blocks)


def obsv(A: DomainMatrix, C: DomainMatrix, k: int | None = None) -> DomainMatrix:
    """[C; CA; …; CA^{k−1}]: the observability matrix O(C, A) of (B.11) for k = n.

    Parameters
    ----------
    A, C : DomainMatrix
    k : int, optional
        Number of blocks (default n).

    Returns
    -------
    DomainMatrix
    """
    return krylov(A.transpose(), C.transpose(), A.shape[0] if k is None else k).transpose()


def markov(R: Realisation, k: int) -> list[DomainMatrix]:
    """The Markov parameters C A^i B, i = 0..k−1 (the Laurent coefficients of C(sI − A)^{-1}B).

    Parameters
    ----------
    R : Realisation
    k : int

    Returns
    -------
    list of DomainMatrix
    """
    out, X = [], R.B
    for _ in range(k):
        out.append(R.C * X)
        X = R.A * X
    return out


def same_tf(R1: Realisation, R2: Realisation) -> bool:
    """C1(sI − A1)^{-1}B1 = C2(sI − A2)^{-1}B2 exactly: the first n1 + n2 Markov parameters agree
    (the difference is realised by an order-(n1 + n2) system, so these determine it).

    Parameters
    ----------
    R1, R2 : Realisation

    Returns
    -------
    bool
    """
    k = R1.A.shape[0] + R2.A.shape[0]
    return tf_matches(R1, markov(R2, k))


def tf_matches(R: Realisation, ref: list[DomainMatrix]) -> bool:
    """:func:`same_tf` against precomputed Markov parameters ``ref`` of the other system (at
    least n + n_ref of them, n_ref its order).

    Parameters
    ----------
    R : Realisation
    ref : list of DomainMatrix

    Returns
    -------
    bool
    """
    return all((a.convert_to(QQ) - b.convert_to(QQ)).is_zero_matrix for a, b in zip(markov(R, len(ref)), ref))


def transform(T: DomainMatrix, R: Realisation, Ti: DomainMatrix | None = None) -> Realisation:
    """{T^{-1}AT, T^{-1}B, CT} of (B.8)/(B.12).

    Parameters
    ----------
    T : DomainMatrix
        Nonsingular n×n.
    R : Realisation
    Ti : DomainMatrix, optional
        T^{-1} when it is known (it is then not recomputed).

    Returns
    -------
    Realisation
    """
    Tq = T.convert_to(QQ)
    Ti = Tq.inv() if Ti is None else Ti.convert_to(QQ)
    return Realisation(Ti * R.A.convert_to(QQ) * Tq, Ti * R.B.convert_to(QQ), R.C.convert_to(QQ) * Tq)


def complement(K: DomainMatrix) -> DomainMatrix:
    """Columns spanning the orthogonal complement of the column space of K (the nullspace of
    Kᵀ): together with independent columns of K they make a nonsingular matrix.

    Parameters
    ----------
    K : DomainMatrix

    Returns
    -------
    DomainMatrix
    """
    return K.transpose().nullspace().transpose() if K.shape[1] else DomainMatrix.eye(K.shape[0], K.domain)


def submatrix(M: DomainMatrix, rows, cols) -> DomainMatrix:
    """The rows and columns of M with the given indices.

    Parameters
    ----------
    M : DomainMatrix
    rows, cols : iterable of int

    Returns
    -------
    DomainMatrix
    """
    return M.extract(list(rows), list(cols))


def ctrb_pivot_T(R: Realisation) -> tuple[DomainMatrix, int]:
    """The corrected (B.10): r linearly independent columns of C(A, B) (its pivot columns, sympy
    rref), then a basis of their orthogonal complement.

    Parameters
    ----------
    R : Realisation

    Returns
    -------
    (T, r) : (DomainMatrix, int)
    """
    K = krylov(R.A, R.B, R.A.shape[0])
    _, piv = K.rref()
    Kp = submatrix(K, range(K.shape[0]), piv)
    return Kp.hstack(complement(Kp)), len(piv)


def obsv_pivot_T(R: Realisation) -> tuple[DomainMatrix, int]:
    """T with T^{-1} = [r independent rows of O(C, A); rows spanning their orthogonal complement]:
    the dual of :func:`ctrb_pivot_T`, giving Ā = [Ā_o 0; Ā_21 Ā_ō], C̄ = [C̄_o 0].

    Parameters
    ----------
    R : Realisation

    Returns
    -------
    (T, r) : (DomainMatrix, int)
    """
    P, r = obsv_pivot_P(R)
    return P.convert_to(QQ).inv(), r


def obsv_pivot_P(R: Realisation) -> tuple[DomainMatrix, int]:
    """T^{-1} of :func:`obsv_pivot_T` (Td^T, Td the controllable-decomposition T of the dual
    system (Aᵀ, Cᵀ, Bᵀ)).

    Parameters
    ----------
    R : Realisation

    Returns
    -------
    (P, r) : (DomainMatrix, int)
    """
    Td, r = ctrb_pivot_T(dual(R))
    return Td.transpose(), r


def dual(R: Realisation) -> Realisation:
    """The dual system {Aᵀ, Cᵀ, Bᵀ}: controllability of one is observability of the other.

    Parameters
    ----------
    R : Realisation

    Returns
    -------
    Realisation
    """
    return Realisation(R.A.transpose(), R.C.transpose(), R.B.transpose())


def ctrb_form(R: Realisation, r: int) -> bool:
    """(B.9): Ā = [Ā_c Ā_cc̄; 0 Ā_c̄], B̄ = [B̄_c; 0] with Ā_c r×r.

    Parameters
    ----------
    R : Realisation
    r : int

    Returns
    -------
    bool
    """
    n = R.A.shape[0]
    return (
        submatrix(R.A, range(r, n), range(r)).is_zero_matrix
        and submatrix(R.B, range(r, n), range(R.B.shape[1])).is_zero_matrix
    )


def obsv_form(R: Realisation, r: int, zero_blocks=("upper right",)) -> bool:
    """(B.13) with Ā_o r×r: C̄ = [C̄_o 0] and the named blocks of Ā zero (as printed, (B.13a) has
    both off-diagonal blocks zero).

    Parameters
    ----------
    R : Realisation
    r : int
    zero_blocks : tuple of str
        "upper right" and/or "lower left".

    Returns
    -------
    bool
    """
    n, p = R.A.shape[0], R.C.shape[0]
    ok = submatrix(R.C, range(p), range(r, n)).is_zero_matrix
    if "upper right" in zero_blocks:
        ok = ok and submatrix(R.A, range(r), range(r, n)).is_zero_matrix
    if "lower left" in zero_blocks:
        ok = ok and submatrix(R.A, range(r, n), range(r)).is_zero_matrix
    return ok


def leading(R: Realisation, r: int) -> Realisation:
    """The r×r subsystem {Ā_c, B̄_c, C̄_c} (or {Ā_o, B̄_o, C̄_o}): leading blocks.

    Parameters
    ----------
    R : Realisation
    r : int

    Returns
    -------
    Realisation
    """
    return Realisation(
        submatrix(R.A, range(r), range(r)),
        submatrix(R.B, range(r), range(R.B.shape[1])),
        submatrix(R.C, range(R.C.shape[0]), range(r)),
    )


def block_diagonal_T(R: Realisation) -> DomainMatrix | None:
    """A T giving (B.13) as printed (Ā block diagonal), or None when none exists.

    With T_o of :func:`obsv_pivot_T`, Ā = [Ā_o 0; Ā_21 Ā_ō].  A block-diagonal form with
    C̄ = [C̄_o 0] needs the unobservable subspace (the last n − r columns of any such T) to have an
    A-invariant complement, the graph of some X: Ā_ō X − X Ā_o = −Ā_21 (Roth's theorem).  The
    Sylvester equation is solved exactly as (I ⊗ Ā_ō − Ā_oᵀ ⊗ I) vec X = −vec Ā_21, its
    solvability decided by exact ranks.

    Parameters
    ----------
    R : Realisation

    Returns
    -------
    DomainMatrix or None
    """
    pair = block_diagonal_pair(R)
    return None if pair is None else pair[0]


def block_diagonal_pair(R: Realisation):
    """(T, T^{-1}) of :func:`block_diagonal_T`, or None.

    Parameters
    ----------
    R : Realisation

    Returns
    -------
    (DomainMatrix, DomainMatrix) or None
    """
    P, r = obsv_pivot_P(R)
    n = P.shape[0]
    To = P.convert_to(QQ).inv()
    if r in (0, n):
        return To, P
    Ab = transform(To, R, P).A.to_Matrix()
    Ao, A21, Au = Ab[:r, :r], Ab[r:, :r], Ab[r:, r:]
    M = sp.kronecker_product(sp.eye(r), Au) - sp.kronecker_product(Ao.T, sp.eye(n - r))
    rhs = -A21.T.reshape((n - r) * r, 1)  # column-major vec
    if linalg.exact_rank(M.row_join(rhs)) > linalg.exact_rank(M):
        return None
    x, params = M.gauss_jordan_solve(rhs)
    X = x.subs({t: 0 for t in params}).reshape(r, n - r).T
    E = lambda Y: qq(
        sp.Matrix.vstack(sp.Matrix.hstack(sp.eye(r), sp.zeros(r, n - r)), sp.Matrix.hstack(Y, sp.eye(n - r)))
    )
    return To * E(X), E(-X) * P.convert_to(QQ)


def hankel_rank(R: Realisation, ref=None) -> int:
    """Rank of the block Hankel matrix [C A^{i+j} B], i, j = 0..n−1, of the Markov parameters: the
    order of a minimal realisation of the transfer function (Ho-Kalman).

    Parameters
    ----------
    R : Realisation
    ref : list of DomainMatrix, optional
        At least 2n − 1 Markov parameters of R, if already computed.

    Returns
    -------
    int
    """
    n = R.A.shape[0]
    M = markov(R, 2 * n - 1) if ref is None else ref
    rows = [M[i].hstack(*M[i + 1 : i + n]) for i in range(n)]
    return exact_rank(rows[0].vstack(*rows[1:]))


def siso_degree(R: Realisation) -> int:
    """Degree of the reduced transfer function of a single-input single-output system:
    G(s) = (χ_{A−BC}(s) − χ_A(s))/χ_A(s) (matrix determinant lemma), cancelled by the gcd.

    Parameters
    ----------
    R : Realisation
        m = p = 1.

    Returns
    -------
    int
    """
    s = sp.Symbol("s")
    den = sp.Poly([sp.Rational(int(c.numerator), int(c.denominator)) for c in R.A.charpoly()], s)
    num = sp.Poly([sp.Rational(int(c.numerator), int(c.denominator)) for c in (R.A - R.B * R.C).charpoly()], s) - den
    return 0 if num.is_zero else sp.div(den, sp.gcd(num, den))[0].degree()


def minimal_realisation(R: Realisation) -> tuple[Realisation, int]:
    """The controllable part (B.9) of R, then the observable part (B.13) of that, with the
    corrected transformations of :func:`ctrb_pivot_T` and :func:`obsv_pivot_P`.

    Parameters
    ----------
    R : Realisation

    Returns
    -------
    (Realisation, int)
        The reduced realisation and its order.
    """
    T1, r1 = ctrb_pivot_T(R)
    S1 = leading(transform(T1, R), r1)
    P2, r2 = obsv_pivot_P(S1)
    return leading(transform(P2.convert_to(QQ).inv(), S1, P2), r2), r2


def gramian(A: np.ndarray, B: np.ndarray, t1: float) -> np.ndarray:
    """W(t1) = ∫_0^t1 e^{Aτ} B Bᵀ e^{Aᵀτ} dτ by Van Loan's block exponential (scipy.linalg.expm).

    Parameters
    ----------
    A, B : ndarray
    t1 : float

    Returns
    -------
    ndarray
    """
    n = A.shape[0]
    E = scipy.linalg.expm(np.block([[-A, B @ B.T], [np.zeros((n, n)), A.T]]) * t1)
    return E[n:, n:].T @ E[:n, n:]


def steer_miss(A: np.ndarray, B: np.ndarray, x0, xf, t1: float) -> float:
    """Definitions B 2.1/2.2: the input u = Bᵀ λ, λ' = −Aᵀλ, λ(t1) = W(t1)^{-1}(xf − e^{At1}x0) steers
    x(0) = x0 to x(t1) = xf; integrated with solve_ivp, the miss ‖x(t1) − xf‖ / max(‖x0‖, ‖xf‖).

    Parameters
    ----------
    A, B : ndarray
    x0, xf : array_like
    t1 : float
        The horizon.

    Returns
    -------
    float
    """
    n = A.shape[0]
    x0, xf = np.asarray(x0, float), np.asarray(xf, float)
    eta = np.linalg.solve(gramian(A, B, t1), xf - scipy.linalg.expm(A * t1) @ x0)
    lam0 = scipy.linalg.expm(A.T * t1) @ eta
    rhs = lambda t, z: np.concatenate([A @ z[:n] + B @ (B.T @ z[n:]), -A.T @ z[n:]])
    sol = solve_ivp(rhs, (0.0, t1), np.concatenate([x0, lam0]), method="DOP853", rtol=ODE_RTOL, atol=ODE_ATOL)
    return float(np.linalg.norm(sol.y[:n, -1] - xf) / max(np.linalg.norm(x0), np.linalg.norm(xf)))


def reconstruction_error(A: np.ndarray, C: np.ndarray, x0, t1: float) -> float:
    """x(0) from output samples y(t_k) of the free motion (solve_ivp), by least squares on
    [C e^{A t_k}]: ‖x̂0 − x0‖ / ‖x0‖.

    Parameters
    ----------
    A, C : ndarray
    x0 : array_like
    t1 : float
        The horizon.

    Returns
    -------
    float
    """
    n = A.shape[0]
    times = np.linspace(0.0, t1, 2 * n)
    sol = solve_ivp(
        lambda t, x: A @ x,
        (0.0, t1),
        np.asarray(x0, float),
        method="DOP853",
        t_eval=times,
        rtol=ODE_RTOL,
        atol=ODE_ATOL,
    )
    y = (C @ sol.y).T.ravel()
    Phi = np.vstack([C @ scipy.linalg.expm(A * t) for t in times])
    return float(np.linalg.norm(np.linalg.lstsq(Phi, y, rcond=None)[0] - x0) / np.linalg.norm(x0))
