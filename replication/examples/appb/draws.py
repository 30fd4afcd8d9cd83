"""The seeded integer systems of Appendix B's checks (assumption ``appb.random_systems``): general ones
and ones built uncontrollable, unobservable, both, or with a shared unobservable mode, hidden by
unimodular changes of basis."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from sympy.polys.matrices import DomainMatrix

from ...formatting import fmt_matrix
from ...realisation import Realisation, exact_rank, zz

__all__ = [
    "SEED",
    "N_SYSTEMS",
    "ON_DRAWS",
    "Drawn",
    "integers",
    "unimodular",
    "draw_system",
    "draw_systems",
    "random_nonsingular",
    "TRIVIAL",
]

SEED = 20080213
N_SYSTEMS = 200
ENTRY, ZERO_P = 2, 0.4  # entries in −ENTRY..ENTRY, each zero with probability ZERO_P
ZERO_P_A, ZERO_P_BC = 0.3, 0.2  # the same for A and for B, C of the drawn systems (before their structure)
SIZES = ((1, 2, 3, 4, 5), (0.1, 0.3, 0.25, 0.2, 0.15))  # n and its probabilities
PORTS = ((1, 2, 3), (0.45, 0.35, 0.2))  # m (inputs) and p (outputs)
FAMILIES = (("generic", "uncontrollable", "unobservable", "shared_mode", "hidden_both"), (0.3, 0.2, 0.2, 0.2, 0.1))
#: the assumption every claim on the draws rests on
ON_DRAWS = ("appb.random_systems",)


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


def integers(rng, shape, zero_p: float = ZERO_P) -> np.ndarray:
    """Integer entries in −ENTRY..ENTRY, each zero with probability ``zero_p``.

    Parameters
    ----------
    rng : numpy.random.Generator
    shape : tuple of int
    zero_p : float, optional

    Returns
    -------
    ndarray of int64
    """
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
    A0, B0, C0 = integers(rng, (n, n), ZERO_P_A), integers(rng, (n, m), ZERO_P_BC), integers(rng, (p, n), ZERO_P_BC)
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


def random_nonsingular(rng, n: int) -> DomainMatrix:
    """A random nonsingular integer n×n matrix (drawn until its exact rank is n).

    Parameters
    ----------
    rng : numpy.random.Generator
    n : int

    Returns
    -------
    DomainMatrix
    """
    while True:
        T = zz(integers(rng, (n, n), zero_p=0))
        if exact_rank(T) == n:
            return T


#: the smallest non-minimal system: x' = x, y = x, no input
TRIVIAL = Drawn("example", np.array([[1]]), np.array([[0]]), np.array([[1]]))
