"""Validated system descriptions, one class per chapter's system class.

Each class checks shapes, finiteness and the chapter's standing assumptions when it is
built, and raises :class:`InvalidSystem` with a message naming the assumption, the
measured value and the tolerance.  Matrices are kept in floating point and, because
thesis data and typed JSON numbers are decimals, also as exact rationals (the decimal
that was written), so that the examples can be decided in exact arithmetic too.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from . import linalg
from .errors import InvalidSystem


def _mat(M, name: str, rows: int | None = None, cols: int | None = None) -> tuple[np.ndarray, sp.Matrix]:
    if isinstance(M, sp.MatrixBase):
        exact = sp.Matrix(M)
        a = np.array(exact.evalf(), dtype=float).reshape(exact.shape)
    else:
        if isinstance(M, (list, tuple)) and len(M) and all(isinstance(r, (list, tuple)) and len(r) == 0 for r in M):
            a = np.zeros((len(M), 0))  # an n×0 matrix written as [[], [], …]
        else:
            a = linalg.as_float_matrix(M, name)
        exact = None
    if rows is not None and a.shape[0] != rows:
        raise InvalidSystem(f"{name}: expected {rows} rows, got {a.shape[0]} (shape {a.shape[0]}x{a.shape[1]})")
    if cols is not None and a.shape[1] != cols:
        raise InvalidSystem(f"{name}: expected {cols} columns, got {a.shape[1]} (shape {a.shape[0]}x{a.shape[1]})")
    if not np.all(np.isfinite(a)):
        raise InvalidSystem(f"{name}: contains NaN or Inf entries")
    if exact is None:
        exact = linalg.exact_matrix(a) if a.size else sp.zeros(*a.shape)
    return a, exact


def _full_row_rank(a: np.ndarray, name: str, where: str) -> None:
    if a.shape[0] == 0:
        raise InvalidSystem(f"{name}: has no rows")
    d = linalg.rank_decision(a)
    if d.rank != a.shape[0]:
        raise InvalidSystem(
            f"{name}: standing assumption {where} Rank({name}) = {a.shape[0]} violated: numerical rank {d.rank} "
            f"(smallest singular value counted {d.sigma_kept:.3g}, next {d.sigma_dropped:.3g}, tol {d.tol:.2g})")


@dataclass(frozen=True)
class NeutralSystem:
    """Neutral-type delay system (3.1):

        Ẽ x̃'(t) = Ã x̃(t) + Ã_d x̃(t − τ) + F̃ x̃'(t − τ) + B u(t),  y = C̃ x̃,  z = L̃ x̃.

    Standing assumptions of §3.2: Rank(C̃) = r, Rank(L̃) = p (Ẽ may be singular for the
    design; simulating the plant needs Ẽ invertible).
    """

    E: np.ndarray
    A: np.ndarray
    Ad: np.ndarray
    F: np.ndarray
    B: np.ndarray
    C: np.ndarray
    L: np.ndarray
    exact: dict

    @classmethod
    def from_matrices(cls, E, A, Ad, F, B, C, L) -> "NeutralSystem":
        A_, Ax = _mat(A, "A")
        n = A_.shape[0]
        if A_.shape != (n, n):
            raise InvalidSystem(f"A: must be square (n x n), got {A_.shape[0]}x{A_.shape[1]}")
        E_, Ex = _mat(E, "E", n, n)
        Ad_, Adx = _mat(Ad, "Ad", n, n)
        F_, Fx = _mat(F, "F", n, n)
        B_, Bx = _mat(B, "B", n)
        C_, Cx = _mat(C, "C", None, n)
        L_, Lx = _mat(L, "L", None, n)
        _full_row_rank(C_, "C", "of Section 3.2")
        _full_row_rank(L_, "L", "of Section 3.2")
        return cls(E_, A_, Ad_, F_, B_, C_, L_, dict(E=Ex, A=Ax, Ad=Adx, F=Fx, B=Bx, C=Cx, L=Lx))

    @property
    def n(self) -> int:
        return self.A.shape[0]

    @property
    def r(self) -> int:
        return self.C.shape[0]

    @property
    def p(self) -> int:
        return self.L.shape[0]

    @property
    def m(self) -> int:
        return self.B.shape[1]

    def with_L(self, L) -> "NeutralSystem":
        """The same plant with another functional (used when L is brought to the form (3.9))."""
        L_, Lx = _mat(L, "L", None, self.n)
        ex = dict(self.exact)
        ex["L"] = Lx
        return NeutralSystem(self.E, self.A, self.Ad, self.F, self.B, self.C, L_, ex)


@dataclass(frozen=True)
class DescriptorSystem:
    """Descriptor system (6.2):  E x' = A x + B u,  y = C x,  z = L x,
    with E ∈ R^{n×(n+q)} of full row rank (so that A = E A_u, (6.25), is solvable).
    Built directly, or from the unknown-input system (6.1) by :meth:`from_unknown_input`.
    """

    E: np.ndarray
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    L: np.ndarray
    exact: dict

    @classmethod
    def from_matrices(cls, E, A, B, C, L) -> "DescriptorSystem":
        E_, Ex = _mat(E, "E")
        n, N = E_.shape
        A_, Ax = _mat(A, "A", n, N)
        B_, Bx = _mat(B, "B", n)
        C_, Cx = _mat(C, "C", None, N)
        L_, Lx = _mat(L, "L", None, N)
        _full_row_rank(E_, "E", "of (6.2)/(6.25)")
        _full_row_rank(C_, "C", "of Section 6.2")
        _full_row_rank(L_, "L", "of Section 6.2")
        return cls(E_, A_, B_, C_, L_, dict(E=Ex, A=Ax, B=Bx, C=Cx, L=Lx))

    @classmethod
    def from_unknown_input(cls, Abar, B, D, Cbar, W, L) -> "DescriptorSystem":
        """(6.1) → (6.2): x = [ω; d], E = [I_n 0], A = [Ā D], C = [C̄ W]."""
        Ab, Abx = _mat(Abar, "Abar")
        n = Ab.shape[0]
        if Ab.shape != (n, n):
            raise InvalidSystem(f"Abar: must be square, got {Ab.shape[0]}x{Ab.shape[1]}")
        D_, Dx = _mat(D, "D", n)
        q = D_.shape[1]
        Cb, Cbx = _mat(Cbar, "Cbar", None, n)
        W_, Wx = _mat(W, "W", Cb.shape[0], q)
        _full_row_rank(Cb, "Cbar", "of (6.1)")
        if Cb.shape[0] < q:
            raise InvalidSystem(f"(6.1) assumes r >= q: r = {Cb.shape[0]} outputs, q = {q} unknown inputs")
        E = sp.Matrix.hstack(sp.eye(n), sp.zeros(n, q))
        A = sp.Matrix.hstack(Abx, Dx)
        C = sp.Matrix.hstack(Cbx, Wx)
        _, Bx = _mat(B, "B", n)
        _, Lx = _mat(L, "L", None, n + q)
        return cls.from_matrices(E, A, Bx, C, Lx)

    @property
    def n(self) -> int:
        return self.E.shape[0]

    @property
    def N(self) -> int:
        """Dimension n + q of the descriptor variable."""
        return self.E.shape[1]

    @property
    def r(self) -> int:
        return self.C.shape[0]

    @property
    def p(self) -> int:
        return self.L.shape[0]

    def with_L(self, L) -> "DescriptorSystem":
        L_, Lx = _mat(L, "L", None, self.N)
        ex = dict(self.exact)
        ex["L"] = Lx
        return DescriptorSystem(self.E, self.A, self.B, self.C, L_, ex)
