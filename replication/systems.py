"""Validated system descriptions, one class per chapter's system class.

Each class checks shapes, finiteness and the chapter's standing assumptions when it is
built, and raises :class:`InvalidSystem` with a message naming the assumption, the
measured value and the tolerance.  Matrices are kept in floating point and, because
thesis data and typed JSON numbers are decimals, also as exact rationals (the decimal
that was written), so that the examples can be decided in exact arithmetic too.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from . import linalg
from .errors import InvalidSystem
from .lazy import is_sympy_matrix, lazy_import

sp = lazy_import("sympy")

__all__ = ["NeutralSystem", "DescriptorSystem", "UnknownInputSystem", "LinearSystem", "LipschitzSystem"]


class _LazyExact(dict):
    """Exact rational copies of a system's matrices, converted on first use (random
    campaigns never need them; the thesis examples do)."""

    def __init__(self, floats: dict, given: dict):
        super().__init__()
        self._floats, self._given = floats, given

    def __missing__(self, key):
        g = self._given.get(key)
        a = self._floats[key]
        val = g if g is not None else (linalg.exact_matrix(a) if a.size else sp.zeros(*a.shape))
        self[key] = val
        return val

    def copy_with(self, key, floats_value, exact_value=None):
        floats = dict(self._floats)
        floats[key] = floats_value
        given = {k: v for k, v in self._given.items() if k != key}
        if exact_value is not None:
            given[key] = exact_value
        return _LazyExact(floats, given)


class _ScaledExact(_LazyExact):
    """The exact matrices of a system whose floats were scaled by powers of two
    (:meth:`_SystemMixin.rescaled`): each is the original's exact matrix with the same
    (exact) row and column factors, computed on first use."""

    def __init__(self, floats: dict, base, scalings: dict):
        super().__init__(floats, {})
        self._base, self._scalings = base, scalings

    def __missing__(self, key):
        if key not in self._scalings:
            val = self._base[key]
        else:
            rows, cols = self._scalings[key]
            val = sp.Matrix(self._base[key])
            if rows is not None:
                val = sp.diag(*[sp.Rational(float(x)) for x in rows]) * val
            if cols is not None:
                val = val * sp.diag(*[sp.Rational(float(x)) for x in cols])
        self[key] = val
        return val


class _BinaryExact(_LazyExact):
    """The exact values of the doubles themselves (each entry's binary value, not the shortest
    decimal that rounds to it): the data a file read without ``--exact`` holds.  Exact data
    that were given (typed with ``--exact``, or sympy matrices) are kept."""

    def __missing__(self, key):
        if self._given.get(key) is not None:
            self[key] = self._given[key]
            return self[key]
        a = self._floats[key]
        val = sp.Matrix(a.shape[0], a.shape[1], [sp.Rational(*Fraction(float(x)).as_integer_ratio()) for x in a.flat])
        self[key] = val
        return val


def _mat(
    M, name: str, rows: int | None = None, cols: int | None = None, why: str = "n, the size of A"
) -> tuple[np.ndarray, sp.Matrix | None]:
    if is_sympy_matrix(M):
        exact = sp.Matrix(M)
        a = np.array(exact.evalf(), dtype=float).reshape(exact.shape)
    else:
        if isinstance(M, (list, tuple)) and len(M) and all(isinstance(r, (list, tuple)) and len(r) == 0 for r in M):
            a = np.zeros((len(M), 0))  # an n×0 matrix written as [[], [], …]
        else:
            a = linalg.as_float_matrix(M, name)
        exact = None
    if rows is not None and a.shape[0] != rows:
        raise InvalidSystem(f"{name}: expected {rows} rows ({why}), got {a.shape[0]} (shape {a.shape[0]}x{a.shape[1]})")
    if cols is not None and a.shape[1] != cols:
        raise InvalidSystem(
            f"{name}: expected {cols} columns ({why}), got {a.shape[1]} (shape {a.shape[0]}x{a.shape[1]})"
        )
    if not np.all(np.isfinite(a)):
        raise InvalidSystem(f"{name}: contains NaN or Inf entries")
    return a, exact


def _full_row_rank(a: np.ndarray, name: str, where: str) -> None:
    if a.shape[0] == 0:
        raise InvalidSystem(f"{name}: has no rows")
    d = linalg.rank_decision(a)
    if d.rank != a.shape[0]:
        raise InvalidSystem(
            f"{name}: standing assumption {where} Rank({name}) = {a.shape[0]} violated: numerical rank {d.rank} "
            f"({d.describe()}, {a.shape[0]} rows)"
        )


class _SystemMixin:
    """What every system class shares: output and functional sizes, and a copy with
    another functional (used when L is brought to the form (3.9)/(6.9))."""

    @property
    def n(self) -> int:
        return self.E.shape[0]

    @property
    def floats(self) -> dict:
        """The system's matrices (floating point) by their thesis letters."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name not in ("exact", "dt")}

    def as_doubles(self):
        """The same system with its exact data the binary values of its doubles (a decision
        escalated to exact arithmetic without ``--exact`` must also hold for them).

        Returns
        -------
        system of the same class
        """
        return dataclasses.replace(self, exact=_BinaryExact(self.floats, getattr(self.exact, "_given", {})))

    @property
    def r(self) -> int:
        return self.C.shape[0]

    @property
    def p(self) -> int:
        return self.L.shape[0]

    @property
    def is_discrete(self) -> bool:
        """x[k+1] = … with sample time ``dt`` (python-control's dt > 0), not x' = …"""
        return self.dt is not None

    @property
    def domain(self):
        """The system's time domain (:class:`replication.domain.Domain`): continuous, or
        discrete with sample time ``dt`` (stable means Schur, |z| < 1)."""
        from .domain import Domain

        return Domain(self.dt)

    def in_discrete_time(self, dt):
        """The same matrices read as the discrete-time system x[k+1] = … with sample time ``dt``
        (the matrices are taken as they are: to sample a continuous system use
        :func:`replication.domain.sample_system`).

        Parameters
        ----------
        dt : float
            > 0 and finite (python-control's convention).

        Returns
        -------
        system of the same class

        Raises
        ------
        InvalidSystem
            A bad ``dt``.
        """
        from .domain import check_dt

        return dataclasses.replace(self, dt=check_dt(dt))

    def with_L(self, L):
        L_, Lx = _mat(L, "L", None, self.C.shape[1], why="the columns of C")
        _full_row_rank(L_, "L", "of the chapter's problem statement")
        return dataclasses.replace(self, L=L_, exact=self.exact.copy_with("L", L_, Lx))

    def rescaled(self, scalings: dict, **fields):
        """The same system with matrices scaled by powers of two, exactly (an exact equivalence:
        ``replication.observers.normalisation``), and its exact data scaled alike.

        Parameters
        ----------
        scalings : dict
            Matrix name → (row factors or None, column factors or None), each factor a power of two.
        **fields
            Other fields replaced as given (e.g. the Lipschitz constant ``gamma``).

        Returns
        -------
        system of the same class
        """
        floats = dict(self.floats)
        for key, (rows, cols) in scalings.items():
            M = floats[key]
            if rows is not None:
                M = M * np.asarray(rows, dtype=float)[:, None]
            if cols is not None:
                M = M * np.asarray(cols, dtype=float)[None, :]
            floats[key] = M
        return dataclasses.replace(self, **floats, **fields, exact=_ScaledExact(floats, self.exact, scalings))


@dataclass(frozen=True)
class NeutralSystem(_SystemMixin):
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
    dt: float | None = None

    @classmethod
    def from_matrices(cls, E, A, Ad, F, B, C, L) -> NeutralSystem:
        A_, Ax = _square(A, "A")
        n = A_.shape[0]
        E_, Ex = _mat(E, "E", n, n)
        Ad_, Adx = _mat(Ad, "Ad", n, n)
        F_, Fx = _mat(F, "F", n, n)
        B_, Bx = _mat(B, "B", n)
        C_, Cx = _mat(C, "C", None, n)
        L_, Lx = _mat(L, "L", None, n)
        _full_row_rank(C_, "C", "of Section 3.2")
        _full_row_rank(L_, "L", "of Section 3.2")
        floats = dict(E=E_, A=A_, Ad=Ad_, F=F_, B=B_, C=C_, L=L_)
        return cls(E_, A_, Ad_, F_, B_, C_, L_, _LazyExact(floats, dict(E=Ex, A=Ax, Ad=Adx, F=Fx, B=Bx, C=Cx, L=Lx)))

    @property
    def m(self) -> int:
        return self.B.shape[1]


@dataclass(frozen=True)
class DescriptorSystem(_SystemMixin):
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
    dt: float | None = None

    @classmethod
    def from_matrices(cls, E, A, B, C, L) -> DescriptorSystem:
        E_, Ex = _mat(E, "E")
        _has_states(E_, "E")
        n, N = E_.shape
        A_, Ax = _mat(A, "A", n, N, why="E is n x N")
        B_, Bx = _mat(B, "B", n, why="n, the rows of E")
        C_, Cx = _mat(C, "C", None, N, why="N, the columns of E")
        L_, Lx = _mat(L, "L", None, N, why="N, the columns of E")
        _full_row_rank(E_, "E", "of (6.2)/(6.25)")
        _full_row_rank(C_, "C", "of Section 6.2")
        _full_row_rank(L_, "L", "of Section 6.2")
        floats = dict(E=E_, A=A_, B=B_, C=C_, L=L_)
        return cls(E_, A_, B_, C_, L_, _LazyExact(floats, dict(E=Ex, A=Ax, B=Bx, C=Cx, L=Lx)))

    @classmethod
    def from_unknown_input(cls, Abar, B, D, Cbar, W, L) -> DescriptorSystem:
        """(6.1) → (6.2): x = [ω; d], E = [I_n 0], A = [Ā D], C = [C̄ W]."""
        Ab, Abx = _square(Abar, "Abar")
        n = Ab.shape[0]
        D_, Dx = _mat(D, "D", n)
        q = D_.shape[1]
        Cb, Cbx = _mat(Cbar, "Cbar", None, n)
        W_, Wx = _mat(W, "W", Cb.shape[0], q, why="r x q: the rows of Cbar, the columns of D")
        _full_row_rank(Cb, "Cbar", "of (6.1)")
        if Cb.shape[0] < q:
            raise InvalidSystem(f"(6.1) assumes r >= q: r = {Cb.shape[0]} outputs, q = {q} unknown inputs")
        B_, Bx = _mat(B, "B", n)
        L_, Lx = _mat(L, "L", None, n + q, why=f"n + q = {n} + {q}: L acts on x = [omega; d] of (6.2)")
        E = np.hstack([np.eye(n), np.zeros((n, q))])
        sysd = cls.from_matrices(E, np.hstack([Ab, D_]), B_, np.hstack([Cb, W_]), L_)
        given = {"B": Bx, "L": Lx}
        if all(x is not None for x in (Abx, Dx, Cbx, Wx)):
            given.update(A=sp.Matrix.hstack(Abx, Dx), C=sp.Matrix.hstack(Cbx, Wx), E=sp.Matrix(E.astype(int)))
        return cls(sysd.E, sysd.A, sysd.B, sysd.C, sysd.L, _LazyExact(sysd.exact._floats, given))

    @property
    def N(self) -> int:
        """Dimension n + q of the descriptor variable."""
        return self.E.shape[1]


def _square(M, name: str):
    a, ax = _mat(M, name)
    if a.shape[0] != a.shape[1]:
        raise InvalidSystem(f"{name}: must be square (n x n), got {a.shape[0]}x{a.shape[1]}")
    _has_states(a, name)
    return a, ax


def _has_states(a: np.ndarray, name: str) -> None:
    """The state matrix must not be empty (n ≥ 1): otherwise every later size message would
    blame another matrix."""
    if a.size == 0:
        raise InvalidSystem(f"{name}: is empty ({a.shape[0]}x{a.shape[1]}); the system needs at least one state")


@dataclass(frozen=True)
class UnknownInputSystem(_SystemMixin):
    """Linear system with unknown inputs (4.1)–(4.3):

        x' = A x + B u + D v,   y = C x,   z = L x,

    with v the unknown input.  Standing assumptions checked (§4.2): Rank(C) = r and
    Rank(L) = p.  C need not be [I_r 0] (the thesis' "otherwise the system can always be
    transformed into this form": the algorithm does not need it).  The pair (C, A)
    detectable and (A, B) controllable are also assumed in §4.2; neither enters the
    existence conditions or the algorithm, so they are not enforced.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    L: np.ndarray
    exact: dict
    dt: float | None = None

    @property
    def n(self) -> int:
        return self.A.shape[0]

    @property
    def q(self) -> int:
        """Number of unknown inputs (columns of D)."""
        return self.D.shape[1]

    @classmethod
    def from_matrices(cls, A, B, C, D, L) -> UnknownInputSystem:
        """Validate (4.1)–(4.3); matrices as nested lists, arrays or exact sympy matrices."""
        A_, Ax = _square(A, "A")
        n = A_.shape[0]
        B_, Bx = _mat(B, "B", n)
        C_, Cx = _mat(C, "C", None, n)
        D_, Dx = _mat(D, "D", n)
        L_, Lx = _mat(L, "L", None, n)
        _full_row_rank(C_, "C", "of Section 4.2")
        _full_row_rank(L_, "L", "of Section 4.2")
        floats = dict(A=A_, B=B_, C=C_, D=D_, L=L_)
        return cls(A_, B_, C_, D_, L_, _LazyExact(floats, dict(A=Ax, B=Bx, C=Cx, D=Dx, L=Lx)))


@dataclass(frozen=True)
class LinearSystem(_SystemMixin):
    """Linear time-invariant system (2.8)–(2.10): x' = A x + B u, y = C x, z = L x.

    Standing assumptions checked (§2.2.2): Rank(C) = r (C of full rank) and Rank(L) = p.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    L: np.ndarray
    exact: dict
    dt: float | None = None

    @property
    def n(self) -> int:
        return self.A.shape[0]

    @classmethod
    def from_matrices(cls, A, B, C, L) -> LinearSystem:
        """Validate (2.8)–(2.10)."""
        A_, Ax = _square(A, "A")
        n = A_.shape[0]
        B_, Bx = _mat(B, "B", n)
        C_, Cx = _mat(C, "C", None, n)
        L_, Lx = _mat(L, "L", None, n)
        _full_row_rank(C_, "C", "of Section 2.2.2")
        _full_row_rank(L_, "L", "of Section 2.2.2")
        floats = dict(A=A_, B=B_, C=C_, L=L_)
        return cls(A_, B_, C_, L_, _LazyExact(floats, dict(A=Ax, B=Bx, C=Cx, L=Lx)))


@dataclass(frozen=True)
class LipschitzSystem(_SystemMixin):
    """Lipschitz nonlinear system (5.1): x' = A x + f(x, u) + B u, y = C x, z = L x.

    The observer (5.2) evaluates f at ξ̂ = [y; ẑ], so f must be a function of ξ = [y; z]
    ("f(ξ, u)" of Condition B, (5.19)), Lipschitz in ξ with constant ``gamma``.  Only
    γ enters the design; ``f`` (optional, a callable ``f(xi, u) -> R^n``) is used by
    simulations.  Standing assumptions checked (§5.2): Rank(C) = r, Rank(L) = p, γ > 0
    finite.  The thesis also assumes rank [C; L] = p + r, which leaves no row of L in the
    row space of C (p̃ = 0, no sliding part) — it contradicts the sliding observer the
    chapter builds, so it is not enforced; the Chapter 5 example reports it.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    L: np.ndarray
    gamma: float
    exact: dict
    f: object = dataclasses.field(default=None, repr=False, compare=False)
    dt: float | None = None

    @property
    def n(self) -> int:
        return self.A.shape[0]

    @property
    def floats(self) -> dict:
        return dict(A=self.A, B=self.B, C=self.C, L=self.L)

    @classmethod
    def from_matrices(cls, A, B, C, L, gamma, f=None) -> LipschitzSystem:
        """Validate (5.1) and Condition B's constant γ (5.19)."""
        A_, Ax = _square(A, "A")
        n = A_.shape[0]
        B_, Bx = _mat(B, "B", n)
        C_, Cx = _mat(C, "C", None, n)
        L_, Lx = _mat(L, "L", None, n)
        _full_row_rank(C_, "C", "of Section 5.2")
        _full_row_rank(L_, "L", "of Section 5.2")
        g = float(gamma) if isinstance(gamma, (int, float, np.floating)) and not isinstance(gamma, bool) else None
        if g is None or not (np.isfinite(g) and g > 0):
            raise InvalidSystem(
                f"gamma: the Lipschitz constant of Condition B (5.19) must be a positive finite number, got {gamma!r}"
            )
        floats = dict(A=A_, B=B_, C=C_, L=L_)
        return cls(A_, B_, C_, L_, g, _LazyExact(floats, dict(A=Ax, B=Bx, C=Cx, L=Lx)), f)
