"""Appendix B: similarity transformations, the controllable and observable decompositions
and minimal realisations ((B.1)-(B.14), §B.1).

Every statement is checked independently of the appendix' own argument:

* the substitution of (B.4) into (B.1)-(B.2), compared with (B.5)-(B.6) and with the two
  "similar realisations" symbol by symbol (sympy, n = 2 with symbolic entries), and on
  exact integer instances;
* the decompositions (B.7)-(B.14) on ``N_SYSTEMS`` seeded integer systems
  (``numpy.random.default_rng(SEED)``) with up to three inputs and outputs: general ones,
  and uncontrollable, unobservable, both, or with an unobservable mode shared by the
  observable part, built by construction and hidden by unimodular changes of basis.
  Everything is exact (sympy ``DomainMatrix`` over QQ; every rank by
  :func:`replication.linalg.exact_rank`);
* transfer functions are compared exactly through their Markov parameters C A^k B: two
  strictly proper transfer functions of orders n1 and n2 are equal iff their first
  n1 + n2 Markov parameters are (their difference has a realisation of order n1 + n2,
  Cayley-Hamilton);
* "minimal" is read off the transfer function alone (assumption ``appb.minimal``): the
  degree of the reduced SISO transfer function (sympy gcd) and the rank of the block
  Hankel matrix of the Markov parameters (Ho-Kalman), never from the rank tests the
  appendix' statements are about.
"""
from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

import numpy as np
import scipy.linalg
import sympy as sp
from scipy.integrate import solve_ivp
from sympy.polys.matrices import DomainMatrix

from .. import linalg
from ..claims import Recomputed
from ..formatting import fmt_exact, fmt_matrix, fmt_num
from ..observers import luenberger
from ..tolerances import GRAMIAN_COND_MAX, ODE_ATOL, ODE_RTOL, SILENT_RTOL, STEER_RTOL
from ._common import Assumption, ChapterResult

__all__ = ["run", "Drawn", "Realisation", "Decomp", "Facts", "draw_systems", "draw_system", "unimodular", "analyse",
           "qq", "zz", "exact_rank", "krylov", "obsv", "markov", "same_tf", "tf_matches", "transform", "complement",
           "dual", "hankel_rank", "siso_degree", "printed_b5", "printed_b6", "printed_similar", "substitution_b4",
           "b10_printed", "b10_literal_columns", "b14_printed", "ctrb_pivot_T", "ctrb_random_T", "obsv_pivot_T",
           "obsv_pivot_P", "ctrb_form", "obsv_form", "leading", "block_diagonal_T", "minimal_realisation",
           "B13A_ZERO_BLOCKS", "smallest", "gramian", "steer_miss", "reconstruction_error", "symbolic_claims",
           "decomposition_claims", "minimality_claims", "distribution", "findings"]

QQ, ZZ = sp.QQ, sp.ZZ
#: integers below this magnitude are exact in int64 (linalg.exact_rank's integer fast path)
_INT64_SAFE = 2 ** 62
SEED = 20080213
N_SYSTEMS = 200
ENTRY, ZERO_P = 2, 0.4  # entries in −ENTRY..ENTRY, each zero with probability ZERO_P
ZERO_P_A, ZERO_P_BC = 0.3, 0.2  # the same for A and for B, C of the drawn systems (before their structure)
SIZES = ((1, 2, 3, 4, 5), (0.1, 0.3, 0.25, 0.2, 0.15))  # n and its probabilities
PORTS = ((1, 2, 3), (0.45, 0.35, 0.2))  # m (inputs) and p (outputs)
FAMILIES = (("generic", "uncontrollable", "unobservable", "shared_mode", "hidden_both"), (0.3, 0.2, 0.2, 0.2, 0.1))
#: (B.13a) as printed: the zero blocks of Ā (the corrected form has only the upper right one)
B13A_ZERO_BLOCKS = ("upper right", "lower left")
#: the systems of the behaviour checks of the introduction's gloss (Definitions B 2.1-2.3)
GLOSS_SYSTEMS, GLOSS_N_MAX, T1_STEER = 4, 3, 1.0

ASSUMPTIONS = [
    Assumption("appb.random_systems",
               f"The statements about all systems are checked on {N_SYSTEMS} integer systems (B.1)-(B.2) drawn with "
               f"numpy.random.default_rng({SEED}): n = 1..5, m, p = 1..3 inputs and outputs, entries in "
               f"-{ENTRY}..{ENTRY} (zero with probability {ZERO_P_A} in A, {ZERO_P_BC} in B and C); general ones and "
               "ones built to be uncontrollable, unobservable, both, or with an unobservable mode equal to an "
               "observable one, hidden by unimodular changes of basis.",
               "The appendix states its results for all (A, B, C). Integer data make every decision exact; the "
               "constructed families make each hypothesis (rank < n) occur often, with every rank from 0 to n - 1."),
    Assumption("appb.minimal",
               "'Minimal' means: no realisation of lower state dimension has the same transfer function. Its order is "
               "computed from the transfer function alone (degree of the reduced SISO transfer function; rank of the "
               "block Hankel matrix of the Markov parameters, Ho-Kalman).",
               "The appendix defines minimality by its characterisation ('that is the system must be controllable and "
               "observable'), which would make §B.1's first statement circular; the standard definition is used."),
    Assumption("appb.feedthrough",
               "The similar realisations {A, B, C, D} of §B.1.1 are read with y = Cx + Du; (B.1)-(B.2) have D = 0.",
               "(B.2) has no D, but (B.6) and both similar realisations carry one."),
]


# ------------------------------------------------------------------ exact linear algebra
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


def _submatrix(M: DomainMatrix, rows, cols) -> DomainMatrix:
    return M.extract(list(rows), list(cols))


# ------------------------------------------------------------------ seeded integer systems
@dataclass(frozen=True)
class Drawn:
    """One seeded integer system (B.1)-(B.2) and the family it was built in.

    Attributes
    ----------
    family : str
        generic | uncontrollable | unobservable | shared_mode | hidden_both.
    A, B, C : ndarray of int
    """

    family: str
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray

    @property
    def dims(self) -> tuple[int, int, int]:
        """(n, m, p)."""
        return self.A.shape[0], self.B.shape[1], self.C.shape[0]

    def size(self) -> tuple:
        """(n, m, p, nonzero entries, sum of |entries|): the order in which "smallest" is meant."""
        M = np.concatenate([self.A.ravel(), self.B.ravel(), self.C.ravel()])
        return (*self.dims, int(np.count_nonzero(M)), int(np.abs(M).sum()))

    def realisation(self) -> Realisation:
        """The exact realisation {A, B, C} (over the integers)."""
        return Realisation(zz(self.A), zz(self.B), zz(self.C))

    def describe(self) -> str:
        """A, B, C as printed matrices."""
        return f"A = {fmt_matrix(self.A)}, B = {fmt_matrix(self.B)}, C = {fmt_matrix(self.C)}"


def _ints(rng, shape, zero_p: float = ZERO_P) -> np.ndarray:
    a = rng.integers(-ENTRY, ENTRY + 1, size=shape)
    a[rng.random(shape) < zero_p] = 0
    return a.astype(np.int64)


def unimodular(rng, n: int) -> tuple[np.ndarray, np.ndarray]:
    """S = L U with unit-triangular integer L and U, so det S = 1 and S^{-1} is an integer matrix.

    Parameters
    ----------
    rng : numpy.random.Generator
    n : int

    Returns
    -------
    (S, S^{-1}) : ndarrays of int

    Raises
    ------
    ArithmeticError
        The rounded inverse is not exact (cannot happen for these sizes; checked).
    """
    L = np.tril(rng.integers(-1, 2, (n, n)), -1) + np.eye(n, dtype=np.int64)
    U = np.triu(rng.integers(-1, 2, (n, n)), 1) + np.eye(n, dtype=np.int64)
    inv = lambda M, lower: np.rint(scipy.linalg.solve_triangular(M, np.eye(n), lower=lower, unit_diagonal=True))
    S, Si = L @ U, (inv(U, False) @ inv(L, True)).astype(np.int64)
    if not np.array_equal(S @ Si, np.eye(n, dtype=np.int64)):
        raise ArithmeticError("unimodular inverse is not exact")
    return S, Si


def _blocks(rng, family: str, n: int, m: int, p: int):
    """(A0, B0, C0) in the coordinates where the family's structure is visible, and the split k."""
    A0, B0, C0 = _ints(rng, (n, n), ZERO_P_A), _ints(rng, (n, m), ZERO_P_BC), _ints(rng, (p, n), ZERO_P_BC)
    if family == "generic" or n == 1 and family == "shared_mode":
        return A0, B0, C0
    k = int(rng.integers(1, n)) if family == "shared_mode" else int(rng.integers(0, n))
    if family == "uncontrollable":
        A0[k:, :k], B0[k:] = 0, 0
    elif family in ("unobservable", "shared_mode"):
        A0[:k, k:], C0[:, k:] = 0, 0
        if family == "shared_mode":  # triangular diagonal blocks with a common eigenvalue, coupled
            A0[:k, :k], A0[k:, k:] = np.triu(A0[:k, :k]), np.triu(A0[k:, k:])
            A0[0, 0] = A0[n - 1, n - 1] = int(rng.integers(-ENTRY, ENTRY + 1))
            A0[n - 1, 0] = 1
    else:  # hidden_both: the last n − k states neither controllable nor observable
        A0[k:, :k], A0[:k, k:], B0[k:], C0[:, k:] = 0, 0, 0, 0
    return A0, B0, C0


def draw_system(rng) -> Drawn:
    """One system of a family drawn with the probabilities of ``FAMILIES``.

    Parameters
    ----------
    rng : numpy.random.Generator

    Returns
    -------
    Drawn
    """
    family = str(rng.choice(FAMILIES[0], p=FAMILIES[1]))
    n = int(rng.choice(SIZES[0], p=SIZES[1]))
    m, p = (int(rng.choice(PORTS[0], p=PORTS[1])) for _ in range(2))
    A0, B0, C0 = _blocks(rng, family, n, m, p)
    if family == "generic":
        return Drawn(family, A0, B0, C0)
    S, Si = unimodular(rng, n)
    return Drawn(family, S @ A0 @ Si, S @ B0, C0 @ Si)


def draw_systems(seed: int = SEED, count: int = N_SYSTEMS) -> list[Drawn]:
    """The seeded sample of assumption ``appb.random_systems``.

    Parameters
    ----------
    seed, count : int

    Returns
    -------
    list of Drawn
    """
    rng = np.random.default_rng(seed)
    return [draw_system(rng) for _ in range(count)]


# ------------------------------------------------------------------ the appendix' constructions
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
    Kp = _submatrix(K, range(K.shape[0]), piv)
    return Kp.hstack(complement(Kp)), len(piv)


def ctrb_random_T(rng, R: Realisation) -> tuple[DomainMatrix, int]:
    """Another T giving the form (B.9): [Kp G, V + Kp Q] with Kp, V as in :func:`ctrb_pivot_T`,
    G a random nonsingular integer r×r and Q a random integer r×(n − r).

    Parameters
    ----------
    rng : numpy.random.Generator
    R : Realisation

    Returns
    -------
    (T, r) : (DomainMatrix, int)
    """
    T, r = ctrb_pivot_T(R)
    n = T.shape[0]
    Kp, V = _submatrix(T, range(n), range(r)), _submatrix(T, range(n), range(r, n))
    G = zz(_ints(rng, (r, r), zero_p=0)).convert_to(T.domain)
    while r and exact_rank(G) < r:
        G = zz(_ints(rng, (r, r), zero_p=0)).convert_to(T.domain)
    return (Kp * G).hstack(V + Kp * zz(_ints(rng, (r, n - r))).convert_to(T.domain)), r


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
    return _submatrix(R.A, range(r, n), range(r)).is_zero_matrix and \
        _submatrix(R.B, range(r, n), range(R.B.shape[1])).is_zero_matrix


def obsv_form(R: Realisation, r: int, zero_blocks=("upper right",)) -> bool:
    """(B.13) with Ā_o r×r: C̄ = [C̄_o 0] and the named blocks of Ā zero (as printed, (B.13a) has
    both off-diagonal blocks zero; see ``B13A_ZERO_BLOCKS``).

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
    ok = _submatrix(R.C, range(p), range(r, n)).is_zero_matrix
    if "upper right" in zero_blocks:
        ok = ok and _submatrix(R.A, range(r), range(r, n)).is_zero_matrix
    if "lower left" in zero_blocks:
        ok = ok and _submatrix(R.A, range(r, n), range(r)).is_zero_matrix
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
    return Realisation(_submatrix(R.A, range(r), range(r)), _submatrix(R.B, range(r), range(R.B.shape[1])),
                       _submatrix(R.C, range(R.C.shape[0]), range(r)))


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
    pair = _block_diagonal(R)
    return None if pair is None else pair[0]


def _block_diagonal(R: Realisation):
    """(T, T^{-1}) of :func:`block_diagonal_T`, or None."""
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
    E = lambda Y: qq(sp.Matrix.vstack(sp.Matrix.hstack(sp.eye(r), sp.zeros(r, n - r)), sp.Matrix.hstack(Y, sp.eye(n - r))))
    return To * E(X), E(-X) * P.convert_to(QQ)


# ------------------------------------------------------------------ per-system facts
class Decomp(NamedTuple):
    """One transformation T applied to one system."""

    square: bool  # T is n×n
    nonsingular: bool
    form: bool  # the realisation has the stated block form
    sub: bool  # its leading r×r subsystem is controllable (observable)
    tf: bool  # and has the transfer function of the original


def _decomp(T: DomainMatrix, R: Realisation, r: int, kind: str, ref, zero_blocks=("upper right",),
            full: bool = True, Ti: DomainMatrix | None = None) -> Decomp:
    """T applied to R; ``ref``: the first 2n Markov parameters of R; ``full``: also the two
    properties of the leading subsystem (only meaningful, and only computed, when the form holds);
    ``Ti``: T^{-1} when T is built as an inverse (then nonsingular by construction)."""
    n = R.A.shape[0]
    if T.shape != (n, n):
        return Decomp(False, False, False, False, False)
    if Ti is None and exact_rank(T) < n:
        return Decomp(True, False, False, False, False)
    Rb = transform(T, R, Ti)
    form = ctrb_form(Rb, r) if kind == "ctrb" else obsv_form(Rb, r, zero_blocks)
    if not (form and full):
        return Decomp(True, True, form, False, False)
    S = leading(Rb, r)
    sub = exact_rank(krylov(S.A, S.B, r) if kind == "ctrb" else obsv(S.A, S.C, r)) == r
    return Decomp(True, True, form, sub, tf_matches(S, ref[:n + r]))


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
    rows = [M[i].hstack(*M[i + 1:i + n]) for i in range(n)]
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


def _random_nonsingular(rng, n: int) -> DomainMatrix:
    while True:
        T = zz(_ints(rng, (n, n), zero_p=0))
        if exact_rank(T) == n:
            return T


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


@dataclass(frozen=True)
class Facts:
    """What was computed for one drawn system (every rank exact)."""

    drawn: Drawn
    rc: int  # rank C(A, B)
    ro: int  # rank O(C, A)
    order: int  # minimal order (Hankel rank)
    siso_degree: int | None
    # the decompositions, computed only under their hypothesis rank < n ((B.7), (B.11)); else None
    ctrb: Decomp | None  # corrected (B.10): pivot columns
    ctrb_random: Decomp | None  # another T of the form (B.9)
    b10: Decomp | None  # (B.10) as printed (read with A^{r−1}B)
    b10_literal_columns: int | None
    obsv: Decomp | None  # corrected (B.14): dual of the pivot construction, lower block-triangular form
    obsv_random: Decomp | None
    block_diagonal: bool | None  # does (B.13a) as printed exist?
    b14: Decomp | None  # (B.14) used as T in (B.12) (zero blocks of the corrected (B.13))
    b14_inverse: Decomp | None  # (B.14) used as T^{-1}, corrected form
    minimal: tuple[int, bool, bool]  # (order of the reduced realisation, controllable and observable, same TF)
    similar: tuple[bool, bool, bool]  # after a random similarity: ranks kept, TF kept, A changed
    float_rank: tuple[bool, float]  # linalg.rank_decision agrees with the exact ranks; its smallest margin


def _observable_facts(R: Realisation, ro: int, rng, ref) -> dict:
    n = R.A.shape[0]
    inverse = lambda P: P.convert_to(QQ).inv()
    Po, _ = obsv_pivot_P(R)
    Pr = ctrb_random_T(rng, dual(R))[0].transpose()
    P = b14_printed(R, ro)
    square = P.shape == (n, n) and exact_rank(P) == n
    pair = _block_diagonal(R)
    bd = pair is not None and obsv_form(transform(pair[0], R, pair[1]), ro, ("upper right", "lower left"))
    return dict(obsv=_decomp(inverse(Po), R, ro, "obsv", ref, Ti=Po),
                obsv_random=_decomp(inverse(Pr), R, ro, "obsv", ref, Ti=Pr), block_diagonal=bd,
                b14=_decomp(P, R, ro, "obsv", ref, full=False),
                b14_inverse=_decomp(inverse(P), R, ro, "obsv", ref, full=False, Ti=P) if square else
                Decomp(P.shape == (n, n), False, False, False, False))


def _similarity_facts(R: Realisation, rc: int, ro: int, rng, ref) -> tuple[bool, bool, bool]:
    n = R.A.shape[0]
    Rs = transform(_random_nonsingular(rng, n), R)
    kept = exact_rank(krylov(Rs.A, Rs.B, n)) == rc and exact_rank(obsv(Rs.A, Rs.C)) == ro
    return kept, tf_matches(Rs, ref), Rs.A != R.A.convert_to(QQ)


def _float_rank_facts(R: Realisation, rc: int, ro: int) -> tuple[bool, float]:
    n = R.A.shape[0]
    ds = [linalg.rank_decision(np.array(M.to_Matrix(), dtype=float)) for M in (krylov(R.A, R.B, n), obsv(R.A, R.C))]
    return (ds[0].rank, ds[1].rank) == (rc, ro), min(d.margin for d in ds)


def analyse(sys: Drawn, rng) -> Facts:
    """Every decomposition of the appendix applied to one system, exactly.

    Parameters
    ----------
    sys : Drawn
    rng : numpy.random.Generator
        For the random transformations.

    Returns
    -------
    Facts
    """
    R = sys.realisation()
    n, m, p = sys.dims
    ref = markov(R, 2 * n)
    rc, ro, order = exact_rank(krylov(R.A, R.B, n)), exact_rank(obsv(R.A, R.C)), hankel_rank(R, ref)
    mini, rmin = minimal_realisation(R)
    co = exact_rank(krylov(mini.A, mini.B, rmin)) == rmin and exact_rank(obsv(mini.A, mini.C)) == rmin
    ctrb = dict(ctrb=None, ctrb_random=None, b10=None, b10_literal_columns=None)
    if rc < n:  # the hypothesis (B.7)
        ctrb = dict(ctrb=_decomp(ctrb_pivot_T(R)[0], R, rc, "ctrb", ref),
                    ctrb_random=_decomp(ctrb_random_T(rng, R)[0], R, rc, "ctrb", ref),
                    b10=_decomp(b10_printed(R, rc), R, rc, "ctrb", ref), b10_literal_columns=b10_literal_columns(R, rc))
    obs = _observable_facts(R, ro, rng, ref) if ro < n else \
        dict(obsv=None, obsv_random=None, block_diagonal=None, b14=None, b14_inverse=None)
    return Facts(sys, rc, ro, order, siso_degree(R) if m == p == 1 else None, **ctrb, **obs,
                 minimal=(rmin, co, tf_matches(mini, ref[:n + rmin])), similar=_similarity_facts(R, rc, ro, rng, ref),
                 float_rank=_float_rank_facts(R, rc, ro))


# ------------------------------------------------------------------ §B.1.1 symbolically
def _symbolic_system():
    """n = 2, m = p = 1 with symbolic entries: A, B, C, D, a transformation T, x̂, x̂', u."""
    A = sp.Matrix(2, 2, sp.symbols("a11 a12 a21 a22"))
    B, C = sp.Matrix(2, 1, sp.symbols("b1 b2")), sp.Matrix(1, 2, sp.symbols("c1 c2"))
    T = sp.Matrix(2, 2, sp.symbols("t11 t12 t21 t22"))
    return A, B, C, sp.Matrix([[sp.Symbol("d")]]), T, sp.Matrix(sp.symbols("xh1 xh2")), \
        sp.Matrix(sp.symbols("xhd1 xhd2")), sp.Symbol("u")


@lru_cache(maxsize=None)
def substitution_b4(feedthrough: bool = False, inverse: bool = False) -> dict:
    """Substitute x = T x̂ (B.4) (``inverse``: x̂ = T x, i.e. x = T^{-1} x̂) into ẋ = Ax + Bu (B.1)
    and y = Cx (B.2) (``feedthrough``: y = Cx + Du), solve for x̂' (sympy), and read off the
    coefficients of x̂ and u: the realisation the substitution actually gives (cached: it does not
    depend on anything printed).

    Parameters
    ----------
    feedthrough, inverse : bool

    Returns
    -------
    dict
        "A", "B", "C", "D": sympy matrices in the symbols of the generic n = 2 system, and
        "system": (A, B, C, D, T) themselves.
    """
    A, B, C, D, T, xh, xhd, u = _symbolic_system()
    S = T.inv() if inverse else T
    sol = sp.solve(list(S * xhd - (A * S * xh + B * u)), list(xhd), dict=True)[0]
    rhs = xhd.subs(sol)
    y = C * S * xh + (D if feedthrough else sp.zeros(1, 1)) * u
    return dict(A=rhs.jacobian(xh), B=rhs.jacobian([u]), C=y.jacobian(xh), D=y.jacobian([u]), system=(A, B, C, D, T))


def _same(M1: sp.Matrix, M2: sp.Matrix) -> bool:
    return M1.shape == M2.shape and all(sp.cancel(e) == 0 for e in (M1 - M2))


def printed_b5(A, B, T1):
    """(B.5) as printed: x̂' = (T1 A T1^{-1}) x̂ + (T1^{-1} B) u.

    Parameters
    ----------
    A, B, T1 : sympy.Matrix

    Returns
    -------
    (sympy.Matrix, sympy.Matrix)
        The coefficient of x̂ and of u.
    """
    return T1 * A * T1.inv(), T1.inv() * B


def printed_b6(C, D, T1):
    """(B.6) as printed: y = (C T1) x̂ + (D) u.

    Parameters
    ----------
    C, D, T1 : sympy.Matrix

    Returns
    -------
    (sympy.Matrix, sympy.Matrix)
        The coefficient of x̂ and of u.
    """
    return C * T1, D


def printed_similar(A, B, C, D, T, which: str):
    """The similar realisations of §B.1.1 as printed: {T1^{-1}AT1, T1^{-1}B, CT1, D} for x = T1 x̂
    (``which`` = "T1") and {T2AT2^{-1}, T2B, CT2^{-1}, D} for x̂ = T2 x ("T2").

    Parameters
    ----------
    A, B, C, D, T : sympy.Matrix
    which : str

    Returns
    -------
    tuple of sympy.Matrix
    """
    Ti = T.inv()
    return (Ti * A * T, Ti * B, C * T, D) if which == "T1" else (T * A * Ti, T * B, C * Ti, D)


def _tf(A, B, C) -> sp.Expr:
    s = sp.Symbol("s")
    return sp.factor(sp.cancel((C * (s * sp.eye(A.shape[0]) - A).inv() * B)[0]))


#: an integer instance of (B.4)-(B.5): A = diag(1, 2), B = [1; 1], C = [1 0], T1 = [1 1; 0 1]
WITNESS_B5 = (sp.diag(1, 2), sp.Matrix([1, 1]), sp.Matrix([[1, 0]]), sp.Matrix([[1, 1], [0, 1]]))


def _b5_claim() -> Recomputed:
    """(B.5) against the substitution of (B.4) into (B.1), symbol by symbol."""
    got = substitution_b4()
    A, B, _, _, T = got["system"]
    pA, pB = printed_b5(A, B, T)
    a_ok, b_ok = _same(got["A"], pA), _same(got["B"], pB)
    Aw, Bw, Cw, Tw = WITNESS_B5
    wA, wB = printed_b5(Aw, Bw, Tw)
    shown = (f"substituting x = T1 x̂ into (B.1) gives x̂' = (T1^-1 A T1) x̂ + (T1^-1 B) u (sympy, n = 2, symbolic "
             f"entries): the coefficient of u {'agrees' if b_ok else 'differs'}, that of x̂ "
             f"{'agrees' if a_ok else 'differs'} (T1 A T1^-1 as printed)")
    ev = (f"With A = diag(1, 2), T1 = [1 1; 0 1]: T1 A T1^-1 = {fmt_exact(Tw * Aw * Tw.inv())}, T1^-1 A T1 = "
          f"{fmt_exact(Tw.inv() * Aw * Tw)}. With B = [1; 1], C = [1 0] the system has C(sI-A)^-1 B = {_tf(Aw, Bw, Cw)}; "
          f"the realisation (B.5)-(B.6) as printed has {_tf(wA, wB, Cw * Tw)}, so it would not even keep the "
          "input/output behaviour §B.1.1 promises. The printed T1 A T1^-1 is the A-term of the other convention "
          "x̂ = T2 x.")
    return Recomputed(a_ok and b_ok, display=shown, evidence=ev,
                      correction=None if a_ok else "x̂'(t) = (T1^-1 A T1) x̂(t) + (T1^-1 B) u(t).",
                      note="The x̂-coefficient of (B.5) is printed T1 A T1^-1; the substitution gives T1^-1 A T1.")


def _b6_claim() -> Recomputed:
    """(B.6) against the substitution of (B.4) into (B.2) (no D term)."""
    got = substitution_b4()
    _, _, C, D, T = got["system"]
    pC, pD = printed_b6(C, D, T)
    c_ok, d_ok = _same(got["C"], pC), _same(got["D"], pD)
    shown = (f"substituting x = T1 x̂ into (B.2) y = Cx gives y = (C T1) x̂ (sympy): the coefficient of x̂ "
             f"{'agrees' if c_ok else 'differs'}; the printed (D) u has no counterpart (coefficient of u: "
             f"{fmt_exact(got['D'])} vs {fmt_exact(pD)})")
    return Recomputed(c_ok and d_ok, display=shown, depends_on=("appb.feedthrough",),
                      correction=None if d_ok else "y(t) = (C T1) x̂(t), since (B.2) has no feedthrough; "
                      "(B.6) as printed needs (B.2) y(t) = Cx(t) + Du(t).",
                      note="D appears nowhere in (B.1)-(B.2); it holds with D = 0.")


def _similar_claim(which: str) -> Recomputed:
    """A similar realisation of §B.1.1 against the substitution, with y = Cx + Du."""
    got = substitution_b4(feedthrough=True, inverse=which == "T2")
    A, B, C, D, T = got["system"]
    printed = printed_similar(A, B, C, D, T, which)
    ok = [_same(g, p) for g, p in zip((got[k] for k in "ABCD"), printed)]
    law = "x = T1 x̂ (B.4)" if which == "T1" else "x̂ = T2 x"
    return Recomputed(all(ok), depends_on=("appb.feedthrough",),
                      display=f"substituting {law} into x' = Ax + Bu, y = Cx + Du (sympy, n = 2, symbolic entries): "
                              f"{sum(ok)} of 4 matrices agree with the printed realisation",
                      note="This contradicts (B.5) as printed, whose x̂-coefficient T1 A T1^-1 belongs to the T2 "
                           "convention." if which == "T1" else None)


def symbolic_claims() -> dict[str, Recomputed]:
    """(B.5), (B.6) and the two similar realisations of §B.1.1.

    Returns
    -------
    dict[str, Recomputed]
    """
    return {"appb.B5": _b5_claim(), "appb.B6": _b6_claim(), "appb.similar_T1": _similar_claim("T1"),
            "appb.similar_T2": _similar_claim("T2")}


# ------------------------------------------------------------------ §B.1.2-B.1.3 on the draws
_RS = ("appb.random_systems",)
_NONE = "No drawn system satisfies the hypothesis."


def smallest(facts: list[Facts]) -> Facts | None:
    """The smallest system among ``facts`` (by n, m, p, nonzero entries, sum of |entries|).

    Parameters
    ----------
    facts : list of Facts

    Returns
    -------
    Facts or None
    """
    return min(facts, key=lambda f: f.drawn.size(), default=None)


def _ranks(f: Facts) -> str:
    n, m, p = f.drawn.dims
    return f"n = {n}, m = {m}, p = {p}, rank C(A, B) = {f.rc}, rank O(C, A) = {f.ro}"


def _b7_b9_claim(facts: list[Facts]) -> Recomputed:
    """(B.7)-(B.9): a T giving the controllable form exists whenever rank C(A, B) = r < n."""
    sel = [f for f in facts if f.ctrb]
    ok = [f for f in sel if f.ctrb.form and f.ctrb_random.form]
    return Recomputed(len(ok) == len(sel) > 0, depends_on=_RS,
                      display=f"(B.9) holds exactly for all {len(ok)} of {len(sel)} drawn systems with r < n "
                              f"(r = {min(f.rc for f in sel)}..{max(f.rc for f in sel)}, "
                              f"m = 1..{max(f.drawn.dims[1] for f in sel)}) "
                              "with T = [r independent columns of C(A, B), a basis of their complement], and with a "
                              "second, random T of that shape")


def _b10_structure_claim(facts: list[Facts]) -> Recomputed:
    """(B.10) for single-input systems: square, nonsingular, gives (B.9)."""
    sel = [f for f in facts if f.ctrb and f.drawn.dims[1] == 1]
    ok = [f for f in sel if f.b10.square and f.b10.nonsingular and f.b10.form]
    nontrivial = [f for f in sel if f.rc > 0]
    literal_square = [f for f in nontrivial if f.b10_literal_columns == f.drawn.dims[0]]
    cols = sorted({(f.drawn.dims[0], f.rc, f.b10_literal_columns) for f in nontrivial})[:3]
    return Recomputed(len(ok) == len(sel) > 0, depends_on=_RS,
                      display=f"m = 1: T = [b Ab ... A^(r-1)b v1 ... v(n-r)] is square and nonsingular and gives "
                              f"(B.9) for {len(ok)} of {len(sel)} draws; read literally (last Krylov block A^(r-1), "
                              f"n x n) it is square for {len(literal_square)} of the {len(nontrivial)} with r >= 1 "
                              "(n, r, columns: "
                              f"{', '.join(map(str, cols))})",
                      correction=None if len(literal_square) == len(nontrivial) else
                      "the last Krylov block of (B.10) is A^(r-1)B: T = [B AB ... A^(r-1)B v1 ... v(n-r)].",
                      note="(B.10) prints A^(r-1) where A^(r-1)B is meant.")


def _b10_multi_input_claim(facts: list[Facts]) -> Recomputed:
    """(B.10) for multi-input systems: T has r m + n − r columns."""
    sel = [f for f in facts if f.ctrb and f.drawn.dims[1] > 1 and f.rc > 0]
    bad = [f for f in sel if not (f.b10.square and f.b10.nonsingular and f.b10.form)]
    shape = lambda f: (f"T = [B ... A^(r-1)B v1 ... v(n-r)] is {f.drawn.dims[0]} x "
                       f"{f.rc * f.drawn.dims[1] + f.drawn.dims[0] - f.rc}")
    text = _smallest_two(bad, "B", shape, "so T^-1 in (B.8) does not exist")
    return Recomputed(not bad and bool(sel), depends_on=_RS, counterexample=text, note=None if sel else _NONE,
                      checked_by=_shape_checks(smallest(bad), "B") if bad else (),
                      witness=_drawn_witness(smallest(bad)),
                      display=f"m > 1, 0 < r < n: T as printed is square for {len(sel) - len(bad)} of {len(sel)} draws "
                              "(it has r m + n - r columns; its r m Krylov columns have rank r)",
                      correction=None if not bad else "take r linearly independent columns of C(A, B) = "
                      "[B AB ... A^(n-1)B] as the first r columns of T (claim appb.B7_B9 uses its pivot columns).")


def _drawn_witness_of(d: Drawn) -> dict:
    return {"A": np.asarray(d.A, dtype=float), "B": np.asarray(d.B, dtype=float), "C": np.asarray(d.C, dtype=float)}


def _drawn_witness(f: Facts | None) -> dict | None:
    """A counterexample draw as data (A, B, C) for an independent re-check."""
    return None if f is None else _drawn_witness_of(f.drawn)


def _shape_checks(f: Facts, which: str) -> tuple[str, str]:
    """The two computations behind a (B.10)/(B.14) counterexample: the matrix built as printed, and the
    count of its columns (rows) from the exact rank r of the controllability (observability) matrix."""
    n, m, p = f.drawn.dims
    d, r, k = (f.b10, f.rc, m) if which == "B" else (f.b14_inverse, f.ro, p)
    return (f"the matrix built as printed for {f.drawn.describe()}: square {d.square}, nonsingular {d.nonsingular}",
            f"the count r {'m' if which == 'B' else 'p'} + n - r = {r * k + n - r} != n = {n} from the exact rank "
            f"r = {r} (sympy) of the {'controllability' if which == 'B' else 'observability'} matrix")


def _smallest_two(bad: list[Facts], which: str, shape, consequence: str) -> str | None:
    """The smallest failing draw, and the smallest whose inputs (``which`` = "B": rank B = m) or
    outputs ("C": rank C = p) are independent, so that the failure is not a redundant port."""
    cex = smallest(bad)
    if cex is None:
        return None
    full = lambda f: linalg.exact_rank(getattr(f.drawn, which)) == min(getattr(f.drawn, which).shape)
    text = f"{cex.drawn.describe()} ({_ranks(cex)}): {shape(cex)}, {consequence}"
    ind = smallest([f for f in bad if full(f)])
    if ind is not None and ind is not cex:
        kind = "inputs, rank B = m" if which == "B" else "outputs, rank C = p"
        text += f"; with independent {kind}: {ind.drawn.describe()} ({_ranks(ind)}): {shape(ind)}"
    return text


def _property_claims(facts: list[Facts], kind: str) -> tuple[Recomputed, Recomputed]:
    """Properties 1 and 2 of §B.1.2 (kind "ctrb") or §B.1.3 ("obsv") over every T that gave the form."""
    if kind == "ctrb":
        ds = [d for f in facts if f.ctrb for d in (f.ctrb, f.ctrb_random, f.b10) if d.form]
        word, sub = "controllable", "{A_c, B_c, C_c}"
    else:
        ds = [d for f in facts if f.obsv for d in (f.obsv, f.obsv_random) if d.form]
        word, sub = "observable", "{A_o, B_o, C_o}"
    n_sub, n_tf = sum(d.sub for d in ds), sum(d.tf for d in ds)
    where = f"over {len(ds)} decompositions of the drawn systems with r < n (exact)"
    return (Recomputed(n_sub == len(ds) > 0, depends_on=_RS,
                       display=f"the r x r subsystem {sub} is {word} (exact rank r) in {n_sub} of {len(ds)} cases, {where}"),
            Recomputed(n_tf == len(ds) > 0, depends_on=_RS,
                       display=f"C_sub (sI - A_sub)^-1 B_sub = C (sI - A)^-1 B (the first n + r Markov parameters agree "
                               f"exactly) in {n_tf} of {len(ds)} cases, {where}"))


def _dual_claim(facts: list[Facts]) -> Recomputed:
    """§B.1.3 "a dual statement": the controllable decomposition of (Aᵀ, Cᵀ, Bᵀ), transposed."""
    sel = [f for f in facts if f.obsv]
    ok = [f for f in sel if f.obsv.form]
    return Recomputed(len(ok) == len(sel) > 0, depends_on=_RS,
                      display=f"the controllable decomposition of the dual (A^T, C^T, B^T), transposed, gives "
                              f"A = [A_o 0; A_21 A_obar], C = [C_o 0] for {len(ok)} of {len(sel)} draws with "
                              "rank O(C, A) < n",
                      note="The dual of (B.9a) is lower block-triangular; (B.13a) prints a block-diagonal matrix "
                           "(claim appb.B11_B13).")


def _observable_blocks(d: Drawn) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """(Ā_o, Ā_21, Ā_ō) of the corrected observable decomposition of one system."""
    R = d.realisation()
    P, r = obsv_pivot_P(R)
    Ab = transform(P.convert_to(QQ).inv(), R, P).A.to_Matrix()
    return Ab[:r, :r], Ab[r:, :r], Ab[r:, r:]


def _common_eigenvalue(d: Drawn) -> bool:
    """Do Ā_o and Ā_ō share an eigenvalue (the only case in which (B.13a) can fail, Roth)?"""
    Ao, _, Au = _observable_blocks(d)
    s = sp.Symbol("s")
    return sp.gcd(Ao.charpoly(s).as_expr(), Au.charpoly(s).as_expr()).has(s)


def _b11_b13_claim(facts: list[Facts]) -> Recomputed:
    """(B.11)-(B.13): a T giving Ā = diag(Ā_o, Ā_ō), C̄ = [C̄_o 0] whenever rank O(C, A) < n."""
    sel = [f for f in facts if f.obsv]
    possible = (lambda f: f.block_diagonal) if "lower left" in B13A_ZERO_BLOCKS else (lambda f: f.obsv.form)
    bad = [f for f in sel if not possible(f)]
    cex, text = smallest(bad), None
    if cex is not None:
        Ao, A21, Au = _observable_blocks(cex.drawn)
        text = (f"{cex.drawn.describe()} ({_ranks(cex)}): in observable coordinates A_o = {fmt_exact(Ao)}, A_21 = "
                f"{fmt_exact(A21)}, A_obar = {fmt_exact(Au)}; A_obar X - X A_o = -A_21 has no solution, so the unobservable "
                "subspace ker O(C, A) has no A-invariant complement and no nonsingular T gives (B.13a)"
                + ("" if sp.Matrix(cex.drawn.A.tolist()).is_diagonalizable() else "; A is not even diagonalisable"))
    shared = sum(_common_eigenvalue(f.drawn) for f in bad)
    checks = ()
    if cex is not None:
        Ao, A21, Au = _observable_blocks(cex.drawn)
        split = sp.diag(Ao, Au)
        whole = sp.Matrix(sp.BlockMatrix([[Ao, sp.zeros(Ao.rows, Au.cols)], [A21, Au]]))
        same = whole.jordan_form(calc_transform=False) == split.jordan_form(calc_transform=False)
        checks = ("Roth's theorem: the Sylvester equation A_obar X - X A_o = -A_21 has no solution (exact ranks of its "
                  "Kronecker form, sympy)",
                  f"the Jordan forms of [A_o 0; A_21 A_obar] and diag(A_o, A_obar) (sympy) "
                  f"{'agree' if same else 'differ'}: {'they are similar' if same else 'no T makes A block-diagonal'}")
        if same:  # the two computations disagree: not shown
            text, checks = None, ()
    return Recomputed(not bad and bool(sel), depends_on=_RS, counterexample=text, checked_by=checks,
                      witness=_drawn_witness(cex) if checks else None,
                      display=f"(B.13) with (B.13a) as printed is attainable for {len(sel) - len(bad)} of {len(sel)} "
                              f"draws with rank O(C, A) < n (decided exactly by Roth's theorem); (B.13b), (B.13c) with "
                              f"a lower block-triangular A for {sum(f.obsv.form for f in sel)} of {len(sel)}",
                      correction=None if not bad else "A = [A_o 0; A_21 A_obar] (B.13a, lower block-triangular, the "
                                 "dual of (B.9a)); "
                                 "A_21 can be made zero only when the Sylvester equation A_obar X - X A_o = -A_21 is "
                                 "solvable, e.g. when A_o and A_obar have no common eigenvalue.",
                      note=f"{shared} of the {len(bad)} failing draws have an eigenvalue shared by the observable and "
                           "unobservable parts (with disjoint spectra the block-diagonal form always exists). (B.13a) "
                           "also labels the unobservable block A_oo for A_obar." if sel else _NONE)


def _b14_structure_claim(facts: list[Facts]) -> Recomputed:
    """(B.14) for single-output systems, used as T in (B.12), and as T^{-1}."""
    sel = [f for f in facts if f.obsv and f.drawn.dims[2] == 1]
    as_T = [f for f in sel if f.b14.square and f.b14.nonsingular and f.b14.form]
    as_inv = [f for f in sel if f.b14_inverse.form]
    nontrivial = sum(f.ro > 0 for f in sel)
    as_T_nontrivial = sum(f.ro > 0 for f in as_T)
    return Recomputed(len(as_inv) == len(sel) > 0 or len(as_T) == len(sel) > 0, depends_on=_RS,
                      display=f"p = 1, r < n: with T = (B.14) in (B.12), C T = [C_o 0] and A_12 = 0 hold for "
                              f"{len(as_T)} of {len(sel)} draws ({as_T_nontrivial} of the {nontrivial} with r >= 1); "
                              "with T^-1 = (B.14) for "
                              f"{len(as_inv)} of {len(sel)}",
                      correction=None if len(as_T) == len(sel) else
                      "(B.14) is T^-1, not T: with T^-1 = [C; CA; ...; CA^(r-1); v1; ...; v(n-r)] (rows v_i "
                      "independent of the first r rows), {T^-1 A T, T^-1 B, C T} has the form (B.13) (with the lower "
                      "block-triangular A of claim appb.B11_B13).",
                      note="Stacking the rows C, CA, ... builds x_bar = T^-1 x, i.e. (B.14) is the inverse of the T "
                           "of (B.12).")


def _b14_multi_output_claim(facts: list[Facts]) -> Recomputed:
    """(B.14) for multi-output systems: T has r p + n − r rows."""
    sel = [f for f in facts if f.obsv and f.drawn.dims[2] > 1 and f.ro > 0]
    bad = [f for f in sel if not (f.b14_inverse.square and f.b14_inverse.nonsingular and f.b14_inverse.form)]
    shape = lambda f: (f"[C; ...; CA^(r-1); v1; ...; v(n-r)] is {f.ro * f.drawn.dims[2] + f.drawn.dims[0] - f.ro} x "
                       f"{f.drawn.dims[0]}")
    text = _smallest_two(bad, "C", shape, "not square")
    return Recomputed(not bad and bool(sel), depends_on=_RS, counterexample=text, note=None if sel else _NONE,
                      checked_by=_shape_checks(smallest(bad), "C") if bad else (),
                      witness=_drawn_witness(smallest(bad)),
                      display=f"p > 1, 0 < r < n: (B.14) is square for {len(sel) - len(bad)} of {len(sel)} draws "
                              "(it has r p + n - r rows)",
                      correction=None if not bad else "take r linearly independent rows of O(C, A) = "
                      "[C; CA; ...; CA^(n-1)] as the first r rows of T^-1.")


# ------------------------------------------------------------------ §B.1: minimality
_MIN = ("appb.random_systems", "appb.minimal")


def _is_minimal(f: Facts) -> bool:
    """Minimal in the sense of assumption ``appb.minimal``: order of the transfer function = n."""
    return f.order == f.drawn.dims[0]


def _co(f: Facts) -> bool:
    n = f.drawn.dims[0]
    return f.rc == n and f.ro == n


def _minimal_iff_claim(facts: list[Facts]) -> Recomputed:
    """§B.1: minimal iff controllable and observable."""
    agree = [f for f in facts if _is_minimal(f) == _co(f)]
    siso = [f for f in facts if f.siso_degree is not None]
    siso_ok = all(f.siso_degree == f.order for f in siso)
    n_min = sum(_is_minimal(f) for f in facts)
    return Recomputed(len(agree) == len(facts) and siso_ok, depends_on=_MIN,
                      display=f"{len(agree)} of {len(facts)} draws: minimal (order of the transfer function = n; "
                              f"{n_min} minimal, {len(facts) - n_min} not) exactly when rank C(A, B) = rank O(C, A) = n; "
                              f"the order by the Hankel rank equals the degree of the reduced transfer function for "
                              f"{'all' if siso_ok else 'not all'} {len(siso)} SISO draws")


def _minimality_invariant_claim(facts: list[Facts]) -> Recomputed:
    """§B.1: similarity transformations keep controllability and observability (and so minimality)."""
    mins = [f for f in facts if _is_minimal(f)]
    kept = [f for f in facts if f.similar[0]]
    return Recomputed(len(kept) == len(facts) and bool(mins), depends_on=_MIN,
                      display=f"after a random nonsingular integer T (rational T^-1), rank C and rank O are unchanged "
                              f"for {len(kept)} of {len(facts)} draws, {len(mins)} of them minimal (which stay "
                              "controllable and observable)")


def _not_all_minimal_claim(facts: list[Facts]) -> Recomputed:
    """§B.1: "not all the systems are minimal"."""
    non = [f for f in facts if not _is_minimal(f)]
    ex = smallest(non)
    return Recomputed(bool(non), depends_on=_MIN,
                      display=f"{len(non)} of {len(facts)} draws are not minimal; the smallest: "
                              f"{ex.drawn.describe()} ({_ranks(ex)}, transfer-function order {ex.order})" if ex else
                              f"all {len(facts)} draws are minimal")


def _separation_claim(facts: list[Facts]) -> Recomputed:
    """§B.1: the uncontrollable / unobservable states are separated by similarity transformations."""
    non = [f for f in facts if not _co(f)]
    ok = [f for f in non if (f.ctrb is None or f.ctrb.form) and (f.obsv is None or f.obsv.form)]
    return Recomputed(len(ok) == len(non) > 0, depends_on=_RS,
                      display=f"for {len(ok)} of {len(non)} non-minimal draws a T separates the uncontrollable states "
                              "(B.9) and a T separates the unobservable ones (B.13 with A lower block-triangular)")


def _io_claim(facts: list[Facts]) -> Recomputed:
    """§B.1.1: similar realisations differ but have the same input/output behaviour."""
    same = [f for f in facts if f.similar[1]]
    differ = [f for f in facts if f.similar[2]]
    got = substitution_b4(feedthrough=True)
    A, B, C, D, T = got["system"]
    sym = sp.cancel(_tf(got["A"], got["B"], got["C"]) - _tf(A, B, C)) == 0
    return Recomputed(len(same) == len(facts) and bool(differ) and sym, depends_on=_RS,
                      display=f"after a random similarity the transfer function is unchanged (Markov parameters, exact) "
                              f"for {len(same)} of {len(facts)} draws while A changed in {len(differ)}; symbolically "
                              f"(n = 2) C T1 (sI - T1^-1 A T1)^-1 T1^-1 B {'=' if sym else '!='} C (sI - A)^-1 B")


def _minimal_from_any_claim(facts: list[Facts]) -> Recomputed:
    """§B.1.3: a minimal realisation can be produced from any realisation."""
    ok = [f for f in facts if f.minimal[0] == f.order and f.minimal[1] and f.minimal[2]]
    reduced = sum(f.minimal[0] < f.drawn.dims[0] for f in facts)
    return Recomputed(len(ok) == len(facts), depends_on=_MIN,
                      display=f"the controllable part (B.9) of each draw, then the observable part (B.13) of that, is "
                              f"controllable and observable, of the order of the transfer function, with the same "
                              f"transfer function, for {len(ok)} of {len(facts)} draws ({reduced} of them reduced)",
                      note="With the corrected constructions of (B.10) and (B.14) (claims appb.B10_multi_input, "
                           "appb.B14_structure).")


# ------------------------------------------------------------------ the introduction
#: the smallest non-minimal system: x' = x, y = x, no input
TRIVIAL = Drawn("example", np.array([[1]]), np.array([[0]]), np.array([[1]]))


def _observer_claim(facts: list[Facts]) -> Recomputed:
    """Introduction: "to construct an observer we require that the system be minimal"."""
    cands = [TRIVIAL] + [f.drawn for f in facts if f.ro == f.drawn.dims[0] and f.rc < f.drawn.dims[0]]
    built = []
    for d in cands:
        obs = luenberger.design(d.A.astype(float), d.C.astype(float), B=d.B.astype(float))
        built.append(bool(np.all(np.real(obs.achieved_poles) < 0)))
    obs0 = luenberger.design(TRIVIAL.A.astype(float), TRIVIAL.C.astype(float), B=TRIVIAL.B.astype(float), poles=[-1.0])
    text = (f"{TRIVIAL.describe()}: not controllable, so not minimal (its transfer function is 0), yet the Luenberger "
            f"observer x_hat' = A x_hat + B u + K (y - C x_hat) with K = {fmt_num(obs0.K[0, 0])} has error dynamics "
            f"A - K C = {fmt_num(obs0.F[0, 0])} (replication.observers.luenberger.design); observers were built for "
            f"{sum(built[1:])} of {len(cands) - 1} drawn systems that are observable but not controllable")
    minimal = linalg.exact_rank(sp.Matrix(TRIVIAL.B.tolist())) == TRIVIAL.dims[0]
    return Recomputed(False, counterexample=text, depends_on=_MIN, witness=_drawn_witness_of(TRIVIAL),
                      checked_by=(f"exact rank of the controllability matrix [B] of A = [1], B = [0] (sympy): "
                                  f"{'full' if minimal else 'zero'}, so the system is not minimal",
                                  f"the Luenberger design (scipy.signal.place_poles) and the eigenvalue of A - K C = "
                                  f"{fmt_num(obs0.F[0, 0])} (numpy): an observer with Hurwitz error dynamics"),
                      display=f"an observer with Hurwitz error dynamics exists for {sum(built)} of {len(cands)} "
                              "non-minimal (observable, uncontrollable) systems",
                      note="Observability (detectability, for an asymptotic observer) is what an observer needs; "
                           "controllability is not.")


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


def steer_miss(A: np.ndarray, B: np.ndarray, x0, xf, t1: float = T1_STEER) -> float:
    """Definitions B 2.1/2.2: the input u = Bᵀ λ, λ' = −Aᵀλ, λ(t1) = W(t1)^{-1}(xf − e^{At1}x0) steers
    x(0) = x0 to x(t1) = xf; integrated with solve_ivp, the miss ‖x(t1) − xf‖ / max(‖x0‖, ‖xf‖).

    Parameters
    ----------
    A, B : ndarray
    x0, xf : array_like
    t1 : float, optional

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


def reconstruction_error(A: np.ndarray, C: np.ndarray, x0, t1: float = T1_STEER) -> float:
    """x(0) from output samples y(t_k) of the free motion (solve_ivp), by least squares on
    [C e^{A t_k}]: ‖x̂0 − x0‖ / ‖x0‖.

    Parameters
    ----------
    A, C : ndarray
    x0 : array_like
    t1 : float, optional

    Returns
    -------
    float
    """
    n = A.shape[0]
    times = np.linspace(0.0, t1, 2 * n)
    sol = solve_ivp(lambda t, x: A @ x, (0.0, t1), np.asarray(x0, float), method="DOP853", t_eval=times,
                    rtol=ODE_RTOL, atol=ODE_ATOL)
    y = (C @ sol.y).T.ravel()
    Phi = np.vstack([C @ scipy.linalg.expm(A * t) for t in times])
    return float(np.linalg.norm(np.linalg.lstsq(Phi, y, rcond=None)[0] - x0) / np.linalg.norm(x0))


def _silent_output(d: Drawn, t1: float = T1_STEER) -> float:
    """Definition B 2.3: max |y(t)| at samples for a unit x(0) ∈ ker O(C, A) (an unobservable state),
    relative to ‖C‖ max_t ‖e^{At}‖."""
    R = d.realisation()
    x0 = np.array(obsv(R.A, R.C).to_Matrix().nullspace()[0], dtype=float).ravel()
    x0 /= np.linalg.norm(x0)
    A, C = d.A.astype(float), d.C.astype(float)
    flows = [scipy.linalg.expm(A * t) for t in np.linspace(0.0, t1, 8)]
    scale = max(np.linalg.norm(C, 2), 1.0) * max(np.linalg.norm(E, 2) for E in flows)
    return max(float(np.max(np.abs(C @ E @ x0))) for E in flows) / scale


def _gloss_claim(facts: list[Facts]) -> Recomputed:
    """The introduction's reading of controllability and observability, on a few draws."""
    rng = np.random.default_rng([SEED, 2])
    small = [f for f in facts if 2 <= f.drawn.dims[0] <= GLOSS_N_MAX]
    ctl = [f.drawn for f in small if f.rc == f.drawn.dims[0]][:GLOSS_SYSTEMS]
    obs = [f.drawn for f in small if f.ro == f.drawn.dims[0]][:GLOSS_SYSTEMS]
    unobs = [f.drawn for f in small if f.ro < f.drawn.dims[0]][:GLOSS_SYSTEMS]
    miss = []
    for d in ctl:  # x(0) -> 0 (Definition B 2.2) and 0 -> x (Definition B 2.1)
        x, z = rng.standard_normal(d.dims[0]), np.zeros(d.dims[0])
        miss += [steer_miss(d.A.astype(float), d.B.astype(float), x, z),
                 steer_miss(d.A.astype(float), d.B.astype(float), z, x)]
    cond = max(np.linalg.cond(gramian(d.A.astype(float), d.B.astype(float), T1_STEER)) for d in ctl)
    rec = [reconstruction_error(d.A.astype(float), d.C.astype(float), rng.standard_normal(d.dims[0])) for d in obs]
    silent = [_silent_output(d) for d in unobs]
    ok = cond <= GRAMIAN_COND_MAX and max(miss) <= STEER_RTOL and max(rec) <= STEER_RTOL and max(silent) <= SILENT_RTOL
    return Recomputed(ok, depends_on=_RS,
                      display=f"{len(ctl)} controllable draws: an input (controllability Gramian, cond <= {cond:.1e}) "
                              f"steers a random x(0) to 0 and 0 to a random x in 1 s, miss <= {max(miss):.1e} "
                              f"(solve_ivp); {len(obs)} observable draws: x(0) recovered from {2}n output samples to "
                              f"{max(rec):.1e}; {len(unobs)} unobservable draws: x(0) in ker O gives max |y| = "
                              f"{max(silent):.1e} relative (Definition B 2.3)")


# ------------------------------------------------------------------ the chapter
TITLE = "Appendix B: similarity transformations, controllable and observable decompositions, minimal realisations"


def decomposition_claims(facts: list[Facts]) -> dict[str, Recomputed]:
    """§B.1.2-B.1.3: (B.7)-(B.14) and their properties, over the drawn systems.

    Parameters
    ----------
    facts : list of Facts

    Returns
    -------
    dict[str, Recomputed]
    """
    c1, c2 = _property_claims(facts, "ctrb")
    o1, o2 = _property_claims(facts, "obsv")
    return {"appb.B7_B9": _b7_b9_claim(facts), "appb.B10_structure": _b10_structure_claim(facts),
            "appb.B10_multi_input": _b10_multi_input_claim(facts), "appb.ctrb_subsystem_controllable": c1,
            "appb.ctrb_subsystem_tf": c2, "appb.dual_statement": _dual_claim(facts),
            "appb.B11_B13": _b11_b13_claim(facts), "appb.B14_structure": _b14_structure_claim(facts),
            "appb.B14_multi_output": _b14_multi_output_claim(facts), "appb.obsv_subsystem_observable": o1,
            "appb.obsv_subsystem_tf": o2}


def minimality_claims(facts: list[Facts]) -> dict[str, Recomputed]:
    """The introduction and §B.1: observers, the gloss, minimality, separation, input/output behaviour.

    Parameters
    ----------
    facts : list of Facts

    Returns
    -------
    dict[str, Recomputed]
    """
    return {"appb.observer_requires_minimality": _observer_claim(facts), "appb.gloss": _gloss_claim(facts),
            "appb.minimal_iff_co": _minimal_iff_claim(facts),
            "appb.minimality_invariant": _minimality_invariant_claim(facts),
            "appb.not_all_minimal": _not_all_minimal_claim(facts), "appb.separation": _separation_claim(facts),
            "appb.io_behaviour": _io_claim(facts), "appb.minimal_from_any": _minimal_from_any_claim(facts)}


def distribution(facts: list[Facts]) -> dict[str, dict]:
    """What was drawn: counts by family, by (m, rank C(A, B)) and by (p, rank O(C, A)).

    Parameters
    ----------
    facts : list of Facts

    Returns
    -------
    dict[str, dict]
    """
    count = lambda key: dict(sorted(Counter(key(f) for f in facts).items()))
    return {"family": count(lambda f: f.drawn.family), "(m, rank C)": count(lambda f: (f.drawn.dims[1], f.rc)),
            "(p, rank O)": count(lambda f: (f.drawn.dims[2], f.ro)), "n": count(lambda f: f.drawn.dims[0])}


def findings(facts: list[Facts]) -> list[str]:
    """The 'beyond the thesis' paragraphs (computed from the draws).

    Parameters
    ----------
    facts : list of Facts

    Returns
    -------
    list of str
    """
    agree = all(f.float_rank[0] for f in facts)
    margin = min(f.float_rank[1] for f in facts)
    sel = [f for f in facts if f.obsv]
    bd = sum(bool(f.block_diagonal) for f in sel)
    remedy = all(f.ctrb.form for f in facts if f.ctrb) and all(f.obsv.form for f in sel)
    return [
        "**(B.5) mixes the two conventions of §B.1.1.** Its x-coefficient T1 A T1^-1 belongs to x_hat = T2 x, its "
        "u-coefficient T1^-1 B to x = T1 x_hat; the realisation as printed changes the transfer function (claim "
        "`appb.B5`). The similar realisation printed a paragraph later is the right one.",
        "**(B.10) and (B.14) are single-input / single-output constructions.** With m inputs the Krylov part "
        "[B AB ... A^(r-1)B] has r m columns of rank r, so T is not square; the standard remedy (r independent "
        "columns of C(A, B), dually r independent rows of O(C, A)) gives (B.9) and (B.13) for "
        f"{'every' if remedy else 'NOT every'} draw.",
        f"**(B.13a) is not the dual of (B.9a).** Transposing (B.9a) gives Ā = [Ā_o 0; Ā_21 Ā_ō]; the block-diagonal "
        f"form printed needs an A-invariant complement of the unobservable subspace, which exists for {bd} of the "
        f"{len(sel)} unobservable draws (decided exactly); by Roth's theorem it can be missing only when the observable "
        "and unobservable parts share an eigenvalue (claim `appb.B11_B13`).",
        f"**Floating point agrees with exact arithmetic.** linalg.rank_decision gives the exact rank of every "
        f"controllability and observability matrix of the {len(facts)} draws: {'yes' if agree else 'NO'} "
        f"(smallest margin {margin:.3g}).",
        "**An observer does not need minimality.** The introduction's requirement is stronger than what is used: "
        "the Luenberger observer of a system that is observable but not controllable exists (claim "
        "`appb.observer_requires_minimality`); the functional observers of Chapters 2-6 are designed under their own "
        "rank and detectability conditions, not under minimality.",
    ]


def run() -> ChapterResult:
    """Appendix B: every statement recomputed (symbolic steps, the seeded draws, the observer example).

    Returns
    -------
    ChapterResult
    """
    facts = [analyse(s, np.random.default_rng([SEED, 1, i])) for i, s in enumerate(draw_systems())]
    rc = {**minimality_claims(facts), **symbolic_claims(), **decomposition_claims(facts)}
    return ChapterResult("appb", TITLE, rc, ASSUMPTIONS, [], findings(facts),
                         data=dict(distribution=distribution(facts), facts=facts))
