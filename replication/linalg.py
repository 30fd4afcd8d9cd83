"""Numerics kernel: rank decisions with margins, exact rank, the general solution of
X Σ = Ψ, detectability and closed-right-half-plane rank tests, output-injection pole
placement.

Conventions (used by every chapter):

* **Rank tolerance.**  A singular value σ counts when σ > tol, with the absolute
  threshold ``tol = rtol · σ_max`` and ``rtol = RANK_RTOL`` (``replication.tolerances``,
  where the reason for its value is given).  A caller may pass ``rtol``.  Every decision
  keeps the singular values on either side of the threshold, so a reader sees how safe
  it was, and the thesis examples are decided in exact arithmetic as well.
* **Margin** of a rank decision: ``min(σ_r / tol, tol / σ_{r+1})``, where σ_r is the
  smallest singular value counted and σ_{r+1} the largest one not counted (a missing
  side counts as infinitely far).  It is the factor by which the tolerance could be
  multiplied or divided before the decision changes; ≥ 1 by construction, and a
  decision with margin below ``RELIABLE_MARGIN`` is flagged as fragile.
* **Closed right half-plane.**  An eigenvalue λ is treated as having Re λ ≥ 0 when
  Re λ ≥ −``EIG_RTOL`` · max(1, ‖F‖), because eigenvalues of defective matrices are
  only accurate to about eps^(1/k); a mode on the imaginary axis is never missed.
  Decision points within ``NEAR_AXIS_RTOL`` of the axis make a decision *unreliable*.
* **Pencil rank-drop points** are decided at a finite set of points that provably
  contains all of them (see :func:`pencil_rank_drop_candidates`), never on a grid.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from .errors import InvalidSystem, NumericallyUnreliable
from .formatting import fmt_modes
from .lazy import is_sympy_matrix, lazy_import
from .tolerances import (
    CONJ_RTOL,
    EIG_RTOL,
    EPS,
    FIXED_MODE_RTOL,
    NEAR_AXIS_RTOL,
    PENCIL_RTOL,
    PINV_CUTOFF_FACTOR,
    PLACE_POLES_LARGE_MAXITER,
    PLACE_POLES_SMALL,
    POLE_RTOL,
    RANK_RTOL,
    RELIABLE_MARGIN,
    TINY,
)

sp = lazy_import("sympy")
_scipy_linalg = lazy_import("scipy.linalg")  # pencil eigenvalues only
_scipy_signal = lazy_import("scipy.signal", via="_ltisys")  # place_poles only (without scipy.signal's __init__)

__all__ = [
    "RankDecision",
    "SVDFactor",
    "spectrum_errors",
    "rank_decision",
    "svd_factor",
    "exact_matrix",
    "exact_rank",
    "pinv",
    "as_float_matrix",
    "GeneralSolution",
    "general_solution",
    "closed_rhp",
    "near_axis",
    "DetectabilityDecision",
    "detectability",
    "observability_split",
    "PencilDecision",
    "crhp_pencil_rank",
    "pencil_normal_rank",
    "pencil_rank_drop_candidates",
    "exact_pencil_rank_drops",
    "exact_detectability",
    "hurwitz_polynomial",
    "region_detectability",
    "region_pencil_rank",
    "unobservable_polynomial",
    "exact_rank_drop_polynomial",
    "check_pole_count",
    "check_conjugate_pairs",
    "Placement",
    "parse_poles",
    "default_poles",
    "place_output_injection",
    "sorted_spectrum",
]
#: fixed seed of the random projections used for pencils (results do not depend on it
#: except through rounding; the seed only makes the output byte-reproducible)
_PROJECTION_SEED = 20081101


# --------------------------------------------------------------------------- ranks
@dataclass(frozen=True)
class RankDecision:
    """Numerical rank of a matrix and how safely it was decided."""

    rank: int
    shape: tuple[int, int]
    tol: float
    sigma_kept: float  # smallest singular value counted (nan when rank == 0)
    sigma_dropped: float  # largest singular value not counted (nan when rank == min(shape))

    @property
    def margin(self) -> float:
        """min(σ_r / tol, tol / σ_{r+1}): how far the threshold is from the nearest singular
        value on either side (module docstring); inf when there is nothing on either side."""
        up = self.sigma_kept / self.tol if self.rank > 0 and self.tol > 0 else float("inf")
        below = self.sigma_dropped if self.sigma_dropped == self.sigma_dropped else 0.0
        down = self.tol / below if below > 0 else float("inf")
        return min(up, down)

    @property
    def reliable(self) -> bool:
        """The margin clears ``RELIABLE_MARGIN`` (the decision survives a change of tolerance)."""
        return self.margin >= RELIABLE_MARGIN

    def describe(self) -> str:
        lo = "none" if self.sigma_dropped != self.sigma_dropped else f"{self.sigma_dropped:.3g}"
        hi = "none" if self.sigma_kept != self.sigma_kept else f"{self.sigma_kept:.3g}"
        return f"rank {self.rank} of {self.shape[0]}x{self.shape[1]} (sigma_r={hi}, sigma_r+1={lo}, tol={self.tol:.2g})"


def as_float_matrix(M, name: str = "matrix") -> np.ndarray:
    """A finite 2-D float array, or :class:`InvalidSystem` naming ``name``.

    Parameters
    ----------
    M : array_like
    name : str
        For messages.

    Returns
    -------
    ndarray

    Raises
    ------
    InvalidSystem
        Not numeric, not 2-D, or non-finite entries.
    """
    try:
        a = np.array(M, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidSystem(f"{name}: not a numeric matrix ({exc})") from None
    if a.ndim == 1:
        a = a.reshape(1, -1) if a.size else a.reshape(0, 0)
    if a.ndim != 2:
        raise InvalidSystem(f"{name}: expected a 2-D matrix, got an array with {a.ndim} dimensions")
    if not np.all(np.isfinite(a)):
        raise InvalidSystem(f"{name}: contains NaN or Inf entries")
    return a


def rank_decision(M, rtol: float | None = None, *, shape: tuple[int, int] | None = None) -> RankDecision:
    """Numerical rank by SVD with the documented tolerance (module docstring).

    Parameters
    ----------
    M : array_like
        Real or complex.
    rtol : float, optional
        Relative tolerance (default ``RANK_RTOL``).
    shape : tuple of int, optional
        The shape of the matrix M stands for, when M is an orthogonal compression of it with
        the same singular values (:func:`_row_compressed`): the tolerance and the reported
        shape are those of the original.

    Returns
    -------
    RankDecision
    """
    a = np.asarray(M, dtype=complex if np.iscomplexobj(M) else float)
    m, n = a.shape if shape is None else shape
    if a.size == 0:
        return RankDecision(0, (m, n), 0.0, float("nan"), float("nan"))
    s = np.linalg.svd(a, compute_uv=False)
    rel = max(RANK_RTOL, max(m, n) * EPS) if rtol is None else rtol
    tol = rel * s[0] if s[0] > 0 else 0.0
    r = int(np.sum(s > tol)) if s[0] > 0 else 0
    kept = float(s[r - 1]) if r > 0 else float("nan")
    dropped = float(s[r]) if r < len(s) else float("nan")
    return RankDecision(r, (m, n), float(tol), kept, dropped)


def exact_matrix(M) -> sp.Matrix:
    """A sympy matrix of exact rationals.  Floats are converted through their shortest
    decimal representation (``repr``), which recovers the printed decimals of thesis
    data such as 0.5 or -0.0091 exactly.

    Parameters
    ----------
    M : array_like or sympy.Matrix

    Returns
    -------
    sympy.Matrix
    """
    if is_sympy_matrix(M):
        return sp.Matrix(M)
    a = np.atleast_2d(np.asarray(M, dtype=object))
    return sp.Matrix(
        a.shape[0],
        a.shape[1],
        [
            sp.Rational(Fraction(repr(float(x)))) if isinstance(x, (float, np.floating)) else sp.Rational(x)
            for x in a.flat
        ],
    )


def exact_rank(M) -> int:
    """Rank over the rationals (sympy DomainMatrix over QQ, exact).

    Parameters
    ----------
    M : array_like or sympy.Matrix

    Returns
    -------
    int
    """
    from sympy.polys.matrices import DomainMatrix

    if isinstance(M, np.ndarray) and M.dtype.kind in "fiu" and np.all(M == np.round(M)):
        a = np.atleast_2d(M)  # integer data (random systems): straight to ZZ, no string round trip
        if 0 in a.shape:
            return 0
        return int(DomainMatrix([[sp.ZZ(int(x)) for x in r] for r in a], a.shape, sp.ZZ).convert_to(sp.QQ).rank())
    E = exact_matrix(M)
    if 0 in E.shape:
        return 0
    return int(DomainMatrix.from_Matrix(E).convert_to(sp.QQ).rank())


def pinv(M, rtol: float | None = None) -> np.ndarray:
    """Moore-Penrose inverse consistent with :func:`rank_decision` (same threshold).

    Parameters
    ----------
    M : array_like
    rtol : float, optional

    Returns
    -------
    ndarray
    """
    d = rank_decision(M, rtol)
    a = np.asarray(M, dtype=float)
    if d.rank == 0:
        return np.zeros((a.shape[1], a.shape[0]))
    return np.linalg.pinv(a, rtol=d.tol / max(np.linalg.norm(a, 2), TINY) * PINV_CUTOFF_FACTOR)


# ------------------------------------------------------------------ X Σ = Ψ
class SVDFactor:
    """One thin SVD of a matrix Σ and everything the design needs from it.

    Σ = U diag(s) Vᵀ is computed once; its rank decision, Σ⁺ (consistent with that
    decision), the projector I − ΣΣ⁺ onto the complement of its column space and the
    test "the rows of Ψ lie in the row space of Σ" are all read off the same factors, so
    that the design costs one SVD of Σ.
    """

    def __init__(self, Sigma, rtol: float | None = None, scale: float | None = None):
        S = np.asarray(Sigma, dtype=float)
        self.shape = S.shape
        self.rtol = rtol
        if S.size == 0:
            self.U, self.s, self.Vt = np.zeros((S.shape[0], 0)), np.zeros(0), np.zeros((0, S.shape[1]))
        else:
            self.U, self.s, self.Vt = np.linalg.svd(S, full_matrices=False)
        self.scale = max(float(self.s[0]) if self.s.size else 0.0, scale or 0.0)
        self.decision = _decision_from_singular_values(self.s, S.shape, rtol, self.scale)
        r = self.decision.rank
        self.Ur, self.Vr = self.U[:, :r], self.Vt[:r].T

    @property
    def rank(self) -> int:
        return self.decision.rank

    def pinv(self) -> np.ndarray:
        """Σ⁺ with the singular values below the rank tolerance treated as zero."""
        r = self.rank
        return (self.Vr / self.s[:r]) @ self.Ur.T

    def left_projector(self) -> np.ndarray:
        """I − ΣΣ⁺: projector onto the orthogonal complement of the column space of Σ."""
        return np.eye(self.shape[0]) - self.Ur @ self.Ur.T

    def off_row_space(self, Psi) -> np.ndarray:
        """Ψ (I − Σ⁺Σ): the part of the rows of Ψ outside the row space of Σ."""
        Psi = np.asarray(Psi, dtype=float)
        return Psi - (Psi @ self.Vr) @ self.Vr.T

    def cond(self) -> float:
        """σ_1/σ_r of the retained part (1 for an empty or zero matrix)."""
        r = self.rank
        return float(self.s[0] / self.s[r - 1]) if r else 1.0


def svd_factor(Sigma, rtol: float | None = None, scale: float | None = None) -> SVDFactor:
    """Factorise Σ once (see :class:`SVDFactor`).

    ``scale`` is the size of the data Σ is built from (e.g. ‖[C A, C D; C, 0]‖ for
    Σ = [C A, C D; C, 0]·diag(I − L⁺L, I)): the rank tolerance is rtol·max(σ_1(Σ), scale),
    so that a Σ that is zero up to rounding (a projector that vanishes) has rank 0 instead
    of having its rounding noise judged relative to itself.

    Parameters
    ----------
    Sigma : array_like
    rtol : float, optional
    scale : float, optional

    Returns
    -------
    SVDFactor
    """
    return SVDFactor(Sigma, rtol, scale)


def _decision_from_singular_values(s, shape, rtol, scale=0.0) -> RankDecision:
    m, n = shape
    ref = max(float(s[0]) if len(s) else 0.0, scale)
    if ref == 0:
        return RankDecision(0, (m, n), 0.0, float("nan"), float(s[0]) if len(s) else float("nan"))
    rel = max(RANK_RTOL, max(m, n) * EPS) if rtol is None else rtol
    tol = rel * ref
    r = int(np.sum(s > tol))
    kept = float(s[r - 1]) if r > 0 else float("nan")
    dropped = float(s[r]) if r < len(s) else float("nan")
    return RankDecision(r, (m, n), float(tol), kept, dropped)


@dataclass(frozen=True)
class GeneralSolution:
    """The general solution X = Ψ Σ⁺ + Z (I − Σ Σ⁺) of X Σ = Ψ and its solvability."""

    X: np.ndarray
    solvable: bool  # rank [Σ; Ψ] == rank Σ
    rank_sigma: RankDecision
    rank_augmented: RankDecision
    residual: float  # max |X Σ − Ψ|


def general_solution(Sigma, Psi, Z=None, rtol: float | None = None) -> GeneralSolution:
    """General solution of ``X Σ = Ψ``.

    X = Ψ Σ⁺ + Z (I − Σ Σ⁺) solves the equation for every Z exactly when
    rank [Σ; Ψ] = rank Σ (the rows of Ψ lie in the row space of Σ); otherwise it is the
    least-squares solution and ``residual`` says by how much it misses.

    Parameters
    ----------
    Sigma : (k, m) array_like
    Psi : (p, m) array_like
    Z : (p, k) array_like, optional
        The free parameter (zero when omitted).
    rtol : float, optional
        Relative rank tolerance (default ``RANK_RTOL``).

    Returns
    -------
    GeneralSolution

    Raises
    ------
    ValueError
        Σ and Ψ with different numbers of columns.
    """
    S = np.asarray(Sigma, dtype=float)
    P = np.asarray(Psi, dtype=float)
    if P.shape[1] != S.shape[1]:
        raise ValueError(f"X Sigma = Psi: Psi has {P.shape[1]} columns, Sigma {S.shape[1]}")
    f = SVDFactor(S, rtol)
    X = P @ f.pinv()
    if Z is not None:
        X = X + np.asarray(Z, dtype=float) @ f.left_projector()
    ra = rank_decision(np.vstack([S, P]), rtol)
    res = float(np.max(np.abs(X @ S - P))) if X.size and S.size else 0.0
    return GeneralSolution(X, ra.rank == f.rank, f.decision, ra, res)


# --------------------------------------------------------- closed RHP decisions
def closed_rhp(eigs, scale: float = 1.0) -> list[complex]:
    """The eigenvalues with Re λ ≥ −EIG_RTOL·max(1, scale), sorted for reproducibility.

    Parameters
    ----------
    eigs : iterable of complex
    scale : float, optional
        ‖F‖, for the relative threshold.

    Returns
    -------
    list of complex
    """
    thr = -EIG_RTOL * max(1.0, scale)
    return sorted((complex(l) for l in eigs if np.real(l) >= thr), key=lambda z: (round(z.real, 12), round(z.imag, 12)))


def near_axis(points, scale: float = 1.0) -> list[complex]:
    """The points within NEAR_AXIS_RTOL·max(1, scale) of the imaginary axis: there a
    floating-point decision about the sign of Re λ cannot be trusted.

    Parameters
    ----------
    points : iterable of complex
    scale : float, optional

    Returns
    -------
    list of complex
    """
    thr = NEAR_AXIS_RTOL * max(1.0, scale)
    return [complex(z) for z in points if abs(np.real(z)) <= thr]


@dataclass(frozen=True)
class DetectabilityDecision:
    """PBH test of the pair (F, G) at the eigenvalues of F in the closed right half-plane."""

    detectable: bool
    closed_rhp_eigenvalues: tuple[complex, ...]
    unobservable: tuple[complex, ...]  # closed-RHP modes that G does not see
    checks: tuple[RankDecision, ...]
    near_axis: tuple[complex, ...] = ()  # unobservable-looking modes too close to the axis to decide

    @property
    def margin(self) -> float:
        """Smallest rank margin of the PBH matrices [λI − F; G] (inf when F is Hurwitz)."""
        return min((c.margin for c in self.checks), default=float("inf"))

    @property
    def reliable(self) -> bool:
        return not self.near_axis and all(c.reliable for c in self.checks)


def detectability(F, G, rtol: float | None = None) -> DetectabilityDecision:
    """Is the pair (F, G) detectable, i.e. rank [sI − F; G] = dim F for all Re s ≥ 0?

    Deciding it at the eigenvalues of F with Re λ ≥ 0 is sufficient: for any other s,
    sI − F is invertible, so the stacked matrix already has full column rank.  Modes the
    PBH test finds unobservable and that lie within ``NEAR_AXIS_RTOL`` of the imaginary
    axis (on either side) are reported in ``near_axis``: there the decision is not
    trustworthy in floating point.

    Parameters
    ----------
    F : (k, k) array_like
    G : (m, k) array_like
    rtol : float, optional
        Relative rank tolerance of the PBH rank tests.

    Returns
    -------
    DetectabilityDecision
    """
    return region_detectability(F, G, rtol)


def region_detectability(
    F, G, rtol: float | None = None, *, unstable=closed_rhp, near=near_axis
) -> DetectabilityDecision:
    """PBH test of (F, G) at the eigenvalues of F in a closed instability region.

    :func:`detectability` is the continuous-time case (the closed right half-plane);
    ``replication.domain`` passes the region |z| ≥ 1 of a discrete-time system.  The
    argument is the same for any region: outside the eigenvalues of F, sI − F is
    invertible, so only the eigenvalues in the region can make [sI − F; G] lose rank.
    ``closed_rhp_eigenvalues`` of the result are the eigenvalues in the region.

    Parameters
    ----------
    F : (k, k) array_like
    G : (m, k) array_like
    rtol : float, optional
        Relative rank tolerance of the PBH rank tests.
    unstable : callable
        ``unstable(points, scale)`` → the points in the closed region (as :func:`closed_rhp`).
    near : callable
        ``near(points, scale)`` → the points too close to the region's boundary to decide
        (as :func:`near_axis`).

    Returns
    -------
    DetectabilityDecision
    """
    F = np.asarray(F, dtype=float)
    k = F.shape[0]
    G = np.asarray(G, dtype=float).reshape(-1, k) if k else np.zeros((0, 0))
    if k == 0:
        return DetectabilityDecision(True, (), (), ())
    scale = np.linalg.norm(F, 2)
    eigs = np.linalg.eigvals(F)
    crhp = unstable(eigs, scale)
    close = [z for z in near(eigs, scale) if z not in crhp]
    checks, bad, fragile = [], [], []
    Gc, shape = _row_compressed(G), (k + G.shape[0], k)
    for lam in crhp + close:
        d = rank_decision(np.vstack([lam * np.eye(k) - F, Gc.astype(complex)]), rtol, shape=shape)
        if lam in crhp:
            checks.append(d)
            if d.rank < k:
                bad.append(lam)
        if d.rank < k and near([lam], scale):
            fragile.append(lam)
    return DetectabilityDecision(not bad, tuple(crhp), tuple(bad), tuple(checks), tuple(fragile))


def _row_compressed(G: np.ndarray) -> np.ndarray:
    """R of the thin QR G = Q R when G has more rows than columns, else G itself.

    [λI − F; G] = diag(I, Q) [λI − F; R] with diag(I, Q) of orthonormal columns, so both have
    the same singular values: the PBH test at each of many eigenvalues then decomposes a
    matrix of 2k rows instead of k + m (m = the rows of Σ, up to 6n for Chapter 3).
    """
    if G.shape[0] <= G.shape[1]:
        return G
    return np.linalg.qr(G, mode="r")


def observability_split(F, G, rtol: float | None = None):
    """Orthogonal V = [V_o V_u] with span V_u the unobservable subspace of (F, G).

    In these coordinates Vᵀ F V = [[F_oo, 0], [F_uo, F_uu]] and G V = [G_o, 0]; the
    eigenvalues of F_uu are the modes no output injection can move.  The observable subspace
    span{Gᵀ, FᵀGᵀ, (Fᵀ)²Gᵀ, …} is built one block at a time with orthonormal rows (the
    staircase form): each new block W F is projected off the rows found so far and its rank
    decided relative to ‖F‖ (its rows have norm at most ‖F‖).  Forming the observability
    matrix [G; G F; …; G F^(k−1)] instead would mix blocks of sizes up to ‖F‖^(k−1), beyond
    any rank tolerance when k is large (N22 of 64 modes: ‖F‖⁶³).

    Parameters
    ----------
    F : (k, k) array_like
    G : (m, k) array_like
    rtol : float, optional

    Returns
    -------
    (V_o, V_u, RankDecision)
        Orthonormal bases, and a rank decision whose rank is dim V_o and whose kept / dropped
        singular values are the smallest kept and the largest dropped over the steps (so its
        margin is the smallest margin of the steps).
    """
    F = np.asarray(F, dtype=float)
    k = F.shape[0]
    G = np.asarray(G, dtype=float).reshape(-1, k)
    rel = max(RANK_RTOL, max(G.shape + (k,)) * EPS) if rtol is None else rtol
    if G.size == 0 or k == 0:
        return np.zeros((k, 0)), np.eye(k), RankDecision(0, (G.shape[0], k), 0.0, float("nan"), float("nan"))
    d0 = rank_decision(G, rtol)
    _, s0, Vt0 = np.linalg.svd(G, full_matrices=False)
    W = Vt0[: d0.rank]
    kept = [float(s0[d0.rank - 1])] if d0.rank else []
    dropped = [float(s0[d0.rank])] if d0.rank < len(s0) else []
    tols = [d0.tol]
    new, nF = W, float(np.linalg.norm(F, 2))
    tol = rel * nF
    while new.shape[0] and W.shape[0] < k and nF > 0:
        X = new @ F
        X = X - (X @ W.T) @ W
        X = X - (X @ W.T) @ W  # twice: orthogonality to working accuracy
        _, sx, Vx = np.linalg.svd(X, full_matrices=False)
        r = int(np.sum(sx > tol))
        kept += [float(sx[r - 1])] if r else []
        dropped += [float(sx[r])] if r < len(sx) else []
        tols.append(tol)
        new = Vx[:r]
        W = np.vstack([W, new])
    ko = W.shape[0]
    if ko == 0:
        Vo, Vu = np.zeros((k, 0)), np.eye(k)
    else:
        _, _, Vt = np.linalg.svd(W, full_matrices=True)  # W has orthonormal rows: complete them
        Vo, Vu = W.T, Vt[ko:].T
    dec = RankDecision(
        ko,
        (G.shape[0] * k, k),
        float(max(tols)),
        min(kept) if kept else float("nan"),
        max(dropped) if dropped else float("nan"),
    )
    return Vo, Vu, dec


# ------------------------------------------------------------- pencil tests
def _projection(rows: int, cols: int, salt: int) -> np.ndarray:
    rng = np.random.default_rng([_PROJECTION_SEED, rows, cols, salt])
    return rng.standard_normal((rows, cols))


def _pencil_scale(X, Y) -> float:
    """max(1, ‖Y‖/‖X‖): the magnitude at which sX and Y balance (1 when X = 0, a constant pencil)."""
    nx, ny = np.linalg.norm(X, 2) if X.size else 0.0, np.linalg.norm(Y, 2) if Y.size else 0.0
    return max(1.0, ny / nx) if nx > 0 and np.isfinite(ny / nx) else 1.0


def pencil_normal_rank(X, Y) -> int:
    """Normal rank of s X − Y: the rank at three fixed pseudo-random complex points.

    The rank equals the normal rank except at the finitely many rank-drop points, which
    a point drawn from a continuous distribution misses with probability one; taking
    the maximum over three points guards against an unlucky draw.

    Parameters
    ----------
    X, Y : array_like

    Returns
    -------
    int
    """
    X = np.asarray(X, dtype=float)
    Y = np.asarray(Y, dtype=float)
    rng = np.random.default_rng(_PROJECTION_SEED)
    scale = _pencil_scale(X, Y)
    pts = scale * (rng.standard_normal(3) + 1j * rng.standard_normal(3))
    return max(rank_decision(s * X - Y).rank for s in pts)


def pencil_rank_drop_candidates(X, Y, rho: int) -> np.ndarray:
    """Finite set that contains every s with rank(sX − Y) < ρ (ρ = normal rank).

    With U (ρ × m) and V (n × ρ) fixed pseudo-random matrices, rank(U M V) ≤ rank(M),
    so at every rank-drop point of sX − Y the ρ × ρ pencil U(sX − Y)V is singular, i.e.
    s is one of its generalized eigenvalues.  The projection is checked to be a regular
    pencil (nonsingular at a generic point), so it has at most ρ finite eigenvalues: the
    candidate set is finite and provably complete.  Candidates that are not rank-drop
    points of the original pencil are discarded by the caller's rank test.  Eigenvalues
    with |λ| > scale/sqrt(eps) are the pencil's infinite eigenvalues (X rank deficient)
    moved by rounding and are not candidates; a genuine finite zero that large cannot be
    told apart from infinity in floating point (the exact test of
    :func:`exact_pencil_rank_drops` has no such limit).

    Parameters
    ----------
    X, Y : array_like
    rho : int
        The normal rank.

    Returns
    -------
    ndarray of complex

    Raises
    ------
    NumericallyUnreliable
        No regular projection found (the normal rank was misjudged in floating point).
    """
    X = np.asarray(X, dtype=float)
    Y = np.asarray(Y, dtype=float)
    m, n = X.shape
    if rho == 0:
        return np.zeros(0, dtype=complex)
    for salt in range(5):
        U, V = _projection(rho, m, salt), _projection(n, rho, salt + 100)
        a, b = U @ Y @ V, U @ X @ V
        s0 = 0.7071 + 0.5j
        if rank_decision(s0 * b - a).rank == rho:
            w = _scipy_linalg.eigvals(a, b, homogeneous_eigvals=True)
            alpha, beta = w[0], w[1]
            # |λ| beyond 1/sqrt(eps) times the pencil's scale is an infinite eigenvalue
            # perturbed by rounding (where X is rank deficient), not a finite zero
            scale = _pencil_scale(X, Y)
            finite = np.abs(alpha) < np.abs(beta) * scale / np.sqrt(EPS)
            return np.sort_complex(alpha[finite] / beta[finite])
    raise NumericallyUnreliable(
        "no regular projection of the pencil sX - Y was found: its normal rank "
        f"({rho}) is not decided reliably in floating point (the data may be badly scaled)"
    )


@dataclass(frozen=True)
class PencilDecision:
    """Does rank(sX − Y) equal ``target`` for every s with Re s ≥ 0?"""

    holds: bool
    normal_rank: int
    target: int
    candidates: tuple[complex, ...]  # closed-RHP candidates examined
    drops: tuple[complex, ...]  # closed-RHP points where the rank is below the normal rank
    margin: float  # smallest (σ_ρ/σ_1)/PENCIL_RTOL at examined candidates that were not drops (inf if none)
    near_axis: tuple[complex, ...] = ()  # rank-drop points too close to the imaginary axis to decide


def crhp_pencil_rank(X, Y, target: int) -> PencilDecision:
    """rank(sX − Y) = target ∀ s ∈ ℂ, Re s ≥ 0, decided at a finite sufficient set.

    Fails outright if the normal rank differs from ``target`` (then the equality fails
    for all s but finitely many).  Otherwise it fails exactly at the rank-drop points in
    the closed right half-plane, all of which lie among
    :func:`pencil_rank_drop_candidates`.  Rank-drop points within ``NEAR_AXIS_RTOL`` of
    the imaginary axis, on either side, are returned in ``near_axis``: the floating-point
    decision there is not trustworthy.

    Parameters
    ----------
    X, Y : (m, n) array_like
    target : int

    Returns
    -------
    PencilDecision
    """
    return region_pencil_rank(X, Y, target)


def region_pencil_rank(X, Y, target: int, *, unstable=closed_rhp, near=near_axis) -> PencilDecision:
    """rank(sX − Y) = target for every s of a closed region, decided at a finite sufficient set.

    :func:`crhp_pencil_rank` is the closed right half-plane; ``replication.domain`` passes
    |z| ≥ 1.  The candidate set of :func:`pencil_rank_drop_candidates` contains every
    rank-drop point of the pencil wherever it lies, so filtering it by the region is
    sufficient for any region.  ``candidates`` and ``drops`` of the result are those in the
    region; ``near_axis`` the drops too close to its boundary to decide.

    Parameters
    ----------
    X, Y : (m, n) array_like
    target : int
    unstable : callable
        ``unstable(points, scale)`` → the points in the closed region (as :func:`closed_rhp`).
    near : callable
        ``near(points, scale)`` → the points too close to its boundary (as :func:`near_axis`).

    Returns
    -------
    PencilDecision
    """
    X = np.asarray(X, dtype=float)
    Y = np.asarray(Y, dtype=float)
    rho = pencil_normal_rank(X, Y)
    cands = pencil_rank_drop_candidates(X, Y, rho)
    scale = _pencil_scale(X, Y)
    rhp = unstable(cands, scale)
    close = [z for z in near(cands, scale) if z not in rhp]
    drops, margins, fragile = [], [], []
    # beyond this modulus a candidate may be an infinite eigenvalue of a Jordan block of size
    # up to ρ, moved by rounding to |λ| ~ scale·eps^(−1/k): a drop there is not decidable
    far = scale * EPS ** (-1.0 / max(rho, 2))
    nX, nY = (np.linalg.norm(M, 2) if M.size else 0.0 for M in (X, Y))
    for lam in rhp + close:
        s = np.linalg.svd(lam * X - Y, compute_uv=False)
        ratio = _pencil_ratio(s, rho, abs(lam) * nX + nY)
        dropped = ratio <= PENCIL_RTOL
        if dropped and (near([lam], scale) or abs(lam) > far):
            fragile.append(lam)
        if lam not in rhp:
            continue
        if dropped:
            drops.append(lam)
        else:
            margins.append(ratio / PENCIL_RTOL)
    holds = rho == target and not drops
    return PencilDecision(
        holds, rho, target, tuple(rhp), tuple(drops), min(margins, default=float("inf")), tuple(fragile)
    )


def _pencil_ratio(s, rho: int, terms: float) -> float:
    """σ_ρ/σ_1 of λX − Y at a candidate (≤ PENCIL_RTOL: the rank drops there).

    When the whole matrix vanishes to working accuracy relative to its terms |λ|‖X‖ + ‖Y‖
    (e.g. λI − cI at λ = c), its rank is 0, not judged by σ_ρ/σ_1 of rounding noise
    (which can be 1): the ratio is then σ_1/terms."""
    if rho == 0:
        return 1.0
    if s[0] <= PENCIL_RTOL * terms:
        return float(s[0] / terms) if terms > 0 else 0.0
    return float(s[rho - 1] / s[0])


def hurwitz_polynomial(poly: sp.Poly) -> bool:
    """Exact Routh–Hurwitz test: are all roots of ``poly`` (rational coefficients) in the
    open left half-plane?  True iff, with a positive leading coefficient, all leading
    principal minors of the Hurwitz matrix are positive.

    Parameters
    ----------
    poly : sympy.Poly
        Rational coefficients.

    Returns
    -------
    bool
    """
    c = [sp.Rational(x) for x in poly.all_coeffs()]
    if c[0] < 0:
        c = [-x for x in c]
    deg = len(c) - 1
    if deg == 0:
        return True
    H = sp.zeros(deg, deg)
    for i in range(deg):
        for j in range(deg):
            k = 2 * (j + 1) - (i + 1)  # Hurwitz matrix H_ij = a_{2j−i} (1-based), a_k = c[k]
            if 0 <= k <= deg:
                H[i, j] = c[k]
    return all(H[:m, :m].det() > 0 for m in range(1, deg + 1))


def exact_detectability(F_exact: sp.Matrix, G_exact: sp.Matrix) -> tuple[bool, sp.Poly]:
    """Detectability of (F, G) over the rationals, decided exactly.

    The unobservable subspace V = ker [G; G F; …; G F^(k−1)] is F-invariant; the modes no
    output injection can move are the eigenvalues of F restricted to V, F V = V F_uu.
    (F, G) is detectable iff the characteristic polynomial of F_uu is Hurwitz, decided by
    the exact Routh–Hurwitz test :func:`hurwitz_polynomial`.  No floating point is used.

    Parameters
    ----------
    F_exact, G_exact : sympy.Matrix

    Returns
    -------
    (bool, sympy.Poly)
        The decision and the characteristic polynomial of the unobservable part
        (1 when (F, G) is observable).
    """
    poly = unobservable_polynomial(F_exact, G_exact)
    return hurwitz_polynomial(poly), poly


def unobservable_polynomial(F_exact: sp.Matrix, G_exact: sp.Matrix) -> sp.Poly:
    """The characteristic polynomial of F restricted to the unobservable subspace of (F, G), exactly.

    V = ker [G; G F; …; G F^(k−1)] is F-invariant and F V = V F_uu; the roots of
    det(sI − F_uu) are the modes no output injection moves.  The pair is detectable iff
    this polynomial is stable in the time domain's sense (Hurwitz: :func:`exact_detectability`;
    Schur: ``replication.domain``).

    Parameters
    ----------
    F_exact, G_exact : sympy.Matrix

    Returns
    -------
    sympy.Poly
        In the variable s over QQ; 1 when (F, G) is observable.
    """
    s = sp.Symbol("s")
    k = F_exact.rows
    if k == 0:
        return sp.Poly(1, s)
    blocks, Gi = [], G_exact
    for _ in range(k):
        blocks.append(Gi)
        Gi = Gi * F_exact
    O = sp.Matrix.vstack(*blocks) if G_exact.rows else sp.zeros(0, k)
    V = sp.Matrix.hstack(*O.nullspace()) if O.rows else sp.eye(k)
    if V.cols == 0:
        return sp.Poly(1, s)
    Fuu = (V.T * V).inv() * V.T * F_exact * V
    return sp.Poly(Fuu.charpoly(s).as_expr(), s, domain=sp.QQ)


def exact_pencil_rank_drops(X_exact: sp.Matrix, Y_exact: sp.Matrix):
    """Exact normal rank of sX − Y over Q(s) and an exact polynomial whose roots contain
    every point where the rank drops; returns (ρ, g, crhp_free).

    For fixed rational U (ρ × m), V (n × ρ), rank(U M V) ≤ rank M, so every rank-drop
    point of M = sX − Y is a root of det(U M V); g is the gcd of two such determinants
    (two independent projections, so spurious roots of one rarely survive).  If g has
    no root with Re s ≥ 0 (exact Routh–Hurwitz, :func:`hurwitz_polynomial`), the
    rank equals ρ on the whole closed right half-plane — a proof.  If g has such roots,
    ``crhp_free`` is False: either a genuine rank drop or a spurious common root, and
    the caller's floating-point decision at the candidates tells which.

    Parameters
    ----------
    X_exact, Y_exact : sympy.Matrix
        The pencil sX − Y.

    Returns
    -------
    (int, sympy.Poly, bool)

    Raises
    ------
    RuntimeError
        Both projections singular (cannot happen for a correctly computed normal rank).
    """
    rho, g = exact_rank_drop_polynomial(X_exact, Y_exact)
    return rho, g, g.degree() <= 0 or hurwitz_polynomial(g)


def exact_rank_drop_polynomial(X_exact: sp.Matrix, Y_exact: sp.Matrix) -> tuple[int, sp.Poly]:
    """(ρ, g): the exact normal rank of sX − Y and a polynomial whose roots contain every
    rank-drop point (see :func:`exact_pencil_rank_drops`, which asks whether g has roots in
    the closed right half-plane; ``replication.domain`` asks about |z| ≥ 1).

    Parameters
    ----------
    X_exact, Y_exact : sympy.Matrix
        The pencil sX − Y.

    Returns
    -------
    (int, sympy.Poly)
        g is monic, or 1 when no rank drop is possible.

    Raises
    ------
    RuntimeError
        Both projections singular (cannot happen for a correctly computed normal rank).
    """
    from sympy.polys.matrices import DomainMatrix

    s = sp.Symbol("s")
    M = s * X_exact - Y_exact
    dM = DomainMatrix.from_Matrix(M).convert_to(sp.QQ.frac_field(s))
    rho = int(dM.rank())
    if rho == 0:
        return 0, sp.Poly(1, s)
    rows, cols = M.shape
    g = None
    for salt in range(2):
        rng = np.random.default_rng([_PROJECTION_SEED, rows, cols, 7 + salt])
        U = sp.Matrix(rng.integers(-5, 6, (rho, rows)).tolist())
        V = sp.Matrix(rng.integers(-5, 6, (cols, rho)).tolist())
        d = DomainMatrix.from_Matrix(U * M * V).convert_to(sp.QQ[s]).det()
        p = sp.Poly(sp.QQ[s].to_sympy(d), s, domain=sp.QQ)
        if p.is_zero:
            continue  # an unlucky projection: the other one decides
        g = p if g is None else sp.gcd(g, p)
    if g is None:
        raise RuntimeError("exact pencil test: both projections singular (normal rank misjudged)")
    if g.degree() <= 0:
        return rho, sp.Poly(1, s)
    return rho, g.monic()


# ------------------------------------------------------------- pole placement
@dataclass(frozen=True)
class Placement:
    """Output injection N = F − Z G with requested and achieved spectrum."""

    Z: np.ndarray
    requested: tuple[complex, ...]
    achieved: tuple[complex, ...]
    fixed_modes: tuple[complex, ...]  # eigenvalues of F that no Z can move
    rank_G: RankDecision
    method: str


def sorted_spectrum(vals) -> tuple[complex, ...]:
    """Eigenvalues as a tuple of complex numbers in a reproducible order.

    Parameters
    ----------
    vals : iterable of complex

    Returns
    -------
    tuple of complex
    """
    return tuple(sorted((complex(v) for v in vals), key=lambda z: (round(z.real, 9), round(z.imag, 9))))


def parse_poles(poles) -> list[complex]:
    """Poles as given in the input JSON: numbers, or [re, im] pairs (a pair stands for
    the conjugate pair re ± i·im when im ≠ 0).

    Parameters
    ----------
    poles : sequence of float or [float, float]

    Returns
    -------
    list of complex

    Raises
    ------
    InvalidSystem
        A pole that is not a finite number or a two-element [re, im] pair.
    """
    out: list[complex] = []
    for p in poles:
        if isinstance(p, (list, tuple)):
            if len(p) != 2 or not all(_is_number(x) for x in p):
                raise InvalidSystem(f"poles: a complex pole must be given as [re, im] with two numbers, got {p!r}")
            re, im = float(p[0]), float(p[1])
            if not (np.isfinite(re) and np.isfinite(im)):
                raise InvalidSystem("poles: contains NaN or Inf")
            out.extend([complex(re, im), complex(re, -im)] if im != 0 else [complex(re, 0)])
        else:
            if not _is_number(p):
                raise InvalidSystem(f"poles: each pole must be a number or an [re, im] pair, got {p!r}")
            z = complex(float(p), 0.0)
            if not np.isfinite(z):
                raise InvalidSystem("poles: contains NaN or Inf")
            out.append(z)
    return out


def _is_number(x) -> bool:
    return isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, (bool, np.bool_))


def default_poles(count: int) -> list[complex]:
    """Documented default for movable modes when no poles are requested: −1, −2, …

    Parameters
    ----------
    count : int

    Returns
    -------
    list of complex
    """
    return [complex(-(i + 1), 0) for i in range(count)]


def spectrum_errors(reference, achieved, rtol: float, scale: float = 1.0) -> list[float]:
    """Relative error of each ``reference`` value's match in ``achieved``, multiple values handled.

    Each value is first matched on its own (nearest unused achieved value, error |a − r|/ρ,
    ρ = max(|r|, scale)).  If one of them misses ``rtol``, a value repeated m times in
    ``reference`` (equal to ``rtol``) is matched by the m nearest achieved values as a
    cluster: an eigenvalue of multiplicity m whose eigenvectors coalesce (a Jordan block) is
    computed only to about eps^(1/m), but the cluster's mean to about eps.  The cluster's
    error is max(|mean − r|, spread^m / ρ^(m−1))/ρ: ≤ rtol iff the mean is within rtol and
    every member within rtol^(1/m) (how far a relative perturbation rtol moves a Jordan block
    of size m).

    Parameters
    ----------
    reference, achieved : sequence of complex
    rtol : float
    scale : float
        A floor for ρ (e.g. 1, or ‖F‖ for values of a matrix F).

    Returns
    -------
    list of float
        One error per reference value (in the order of ``reference`` when matched one by one,
        cluster by cluster otherwise); inf where ``achieved`` has too few values.
    """
    ref, rest = [complex(z) for z in reference], [complex(z) for z in achieved]
    single = []
    for r in ref:
        if not rest:
            single.append(float("inf"))
            continue
        j = min(range(len(rest)), key=lambda i: abs(rest[i] - r))
        single.append(abs(rest.pop(j) - r) / max(abs(r), scale, TINY))
    if all(e <= rtol for e in single):
        return single
    rest, out = [complex(z) for z in achieved], []
    for r, m in _clusters(ref, rtol):
        rho = max(abs(r), scale, TINY)
        if len(rest) < m:
            out += [float("inf")] * m
            rest = []
            continue
        near = set(sorted(range(len(rest)), key=lambda i: abs(rest[i] - r))[:m])
        vals = [rest[i] for i in near]
        rest = [z for i, z in enumerate(rest) if i not in near]
        spread = max(abs(v - r) for v in vals)
        out += [float(max(abs(np.mean(vals) - r), spread**m / rho ** (m - 1)) / rho)] * m
    return out


def _clusters(values: list[complex], rtol: float) -> list[tuple[complex, int]]:
    """(mean, multiplicity) of a multiset, values equal to ``rtol`` (relative) counted together."""
    groups: list[list[complex]] = []
    for v in values:
        for g in groups:
            if abs(g[0] - v) <= rtol * max(1.0, abs(v)):
                g.append(v)
                break
        else:
            groups.append([v])
    return [(complex(np.mean(g)), len(g)) for g in groups]


def _match_fixed(requested: list[complex], fixed: list[complex], scale: float, what: str) -> list[complex]:
    """Remove the fixed modes from the requested list (each once); raise if one is missing.

    Each fixed mode is first matched on its own (FIXED_MODE_RTOL); failing that, fixed modes
    of a multiple eigenvalue are compared as a cluster (:func:`spectrum_errors`): the request
    holds them when it holds the cluster's value m times.
    """
    rho = max(1.0, scale)
    rest = _match_individually(requested, fixed, FIXED_MODE_RTOL * rho)
    if rest is not None:
        return rest
    rest = list(requested)
    for f, m in _fixed_clusters(fixed, rho):
        near = sorted(range(len(rest)), key=lambda i: abs(rest[i] - f))[:m]
        errs = spectrum_errors([rest[i] for i in near], [f] * m, FIXED_MODE_RTOL, rho) if len(near) == m else []
        if not errs or not max(errs) <= FIXED_MODE_RTOL:
            raise InvalidSystem(
                f"poles: the requested spectrum of {what} must contain its fixed modes {fmt_modes(fixed)} "
                "(eigenvalues that no output injection can move)"
            )
        rest = [z for i, z in enumerate(rest) if i not in set(near)]
    return rest


def _match_individually(requested: list[complex], fixed: list[complex], tol: float) -> list[complex] | None:
    """The request without the fixed modes, each matched to ``tol``; None if one is missing."""
    rest = list(requested)
    for f in fixed:
        j = min(range(len(rest)), key=lambda i: abs(rest[i] - f), default=None)
        if j is None or abs(rest[j] - f) > tol:
            return None
        rest.pop(j)
    return rest


def _fixed_clusters(fixed: list[complex], rho: float) -> list[tuple[complex, int]]:
    """Computed fixed modes grouped into clusters of a multiple eigenvalue: values within
    FIXED_MODE_RTOL^(1/m)·ρ of the cluster's mean (m its size), each cluster as (mean, m)."""
    vals = sorted((complex(z) for z in fixed), key=lambda z: (z.real, z.imag))
    groups: list[list[complex]] = []
    for v in vals:
        for g in groups:
            cand = g + [v]
            mu = np.mean(cand)
            if max(abs(z - mu) for z in cand) <= FIXED_MODE_RTOL ** (1.0 / len(cand)) * rho:
                g.append(v)
                break
        else:
            groups.append([v])
    return [(complex(np.mean(g)), len(g)) for g in groups]


def _check_request(requested: list[complex], k: int, what: str, scale: float) -> None:
    check_pole_count(requested, k, what)
    for z in requested:
        if not z.real < 0:
            raise InvalidSystem(
                f"poles: requested pole {z:.6g} is not in the open left half-plane; {what} must be Hurwitz"
            )
        if near_axis([z], scale):
            raise InvalidSystem(
                f"poles: requested pole {z:.6g} is within {NEAR_AXIS_RTOL:g}·max(1, |F|) of the imaginary "
                f"axis; {what} could not be certified Hurwitz in floating point"
            )
    check_conjugate_pairs(requested)


def check_pole_count(requested, k: int, what: str) -> None:
    """A request for a k × k matrix must have k poles.

    Parameters
    ----------
    requested : sequence of complex
    k : int
    what : str
        The matrix as messages name it.

    Raises
    ------
    InvalidSystem
        Wrong count.
    """
    if len(requested) != k:
        raise InvalidSystem(f"poles: {what} is {k}x{k}, so {k} poles are needed, got {len(requested)}")


def check_conjugate_pairs(requested) -> None:
    """Complex requested poles must come in conjugate pairs (to CONJ_RTOL).

    Parameters
    ----------
    requested : sequence of complex

    Raises
    ------
    InvalidSystem
        An unpaired complex pole.
    """
    conj_ok = all(any(abs(w - z.conjugate()) <= CONJ_RTOL * max(1, abs(z)) for w in requested) for z in requested)
    if not conj_ok:
        raise InvalidSystem("poles: complex poles must come in conjugate pairs")


def place_output_injection(
    F, G, poles=None, what: str = "F - Z G", rtol: float | None = None, *, check_request=None, defaults=None
) -> Placement:
    """Z with eig(F − Z G) at the requested poles, via ``scipy.signal.place_poles`` on the
    dual pair (Fᵀ, Gᵀ) restricted to the observable part of (F, G).

    * Unobservable modes of (F, G) (all of them when G = 0) are fixed: the request must
      contain them; when ``poles`` is None they are kept and the movable ones go to
      :func:`default_poles`.  Whether the result is Hurwitz is the caller's check.
    * rank-deficient G: G is replaced by an orthonormal basis of its row space, so
      place_poles sees a full-rank input matrix; Z is mapped back.
    * complex poles must come in conjugate pairs.

    Parameters
    ----------
    F : (k, k) array_like
    G : (m, k) array_like
    poles : sequence of complex, optional
        All k wanted eigenvalues of F − Z G (fixed modes included).
    what : str
        How the caller names F − Z G in messages (e.g. "N22 = F22 - Z2 G2").
    rtol : float, optional
        Relative rank tolerance of the observability split.
    check_request : callable, optional
        ``check_request(requested, k, what, scale)`` validates a request (default: k poles
        in the open left half-plane, off the near-axis band, in conjugate pairs);
        ``replication.domain`` passes the discrete-time check (inside the unit disk).
    defaults : callable, optional
        ``defaults(count)`` → the poles for the movable modes when none are requested
        (default :func:`default_poles`).

    Returns
    -------
    Placement

    Raises
    ------
    InvalidSystem
        A request with the wrong count, a pole with Re ≥ 0, unpaired complex poles, a
        request that omits a fixed mode, or one ``place_poles`` cannot place.
    """
    F = np.asarray(F, dtype=float)
    k = F.shape[0]
    if k == 0:
        if poles:
            raise InvalidSystem(
                f"poles: {what} is empty (nothing to place), so no poles can be requested, got {len(poles)}"
            )
        m = np.asarray(G).shape[0] if np.asarray(G).ndim == 2 else 0
        return Placement(np.zeros((0, m)), (), (), (), rank_decision(np.zeros((m, 0))), "none (empty)")
    G = np.asarray(G, dtype=float).reshape(-1, k)
    Vo, Vu, _ = observability_split(F, G, rtol)
    V = np.hstack([Vo, Vu])
    Fh = V.T @ F @ V
    ko = Vo.shape[1]
    fixed = list(sorted_spectrum(np.linalg.eigvals(Fh[ko:, ko:]))) if k - ko else []
    scale = max(1.0, np.linalg.norm(F, 2))
    if poles is None:
        requested = fixed + (defaults or default_poles)(ko)
    else:
        requested = list(poles)
        (check_request or _check_request)(requested, k, what, scale)
    movable = _match_fixed(requested, fixed, scale, what)
    Z, method = np.zeros((k, G.shape[0])), "none (no movable modes)"
    if ko:
        Z, method = _place_observable_part(Fh[:ko, :ko], G @ Vo, movable, rtol)
        Z = Vo @ Z
    achieved = sorted_spectrum(np.linalg.eigvals(F - Z @ G))
    return Placement(Z, sorted_spectrum(requested), achieved, tuple(fixed), rank_decision(G, rtol), method)


def _place_observable_part(Fo, Go, movable, rtol):
    """Z_o with eig(Fo − Z_o Go) = movable, Go replaced by an orthonormal basis of its rows."""
    U, sv, Wt = np.linalg.svd(Go, full_matrices=False)
    kr = rank_decision(Go, rtol).rank
    Gr = Wt[:kr]  # kr x ko, orthonormal rows, Go = U_r diag(sv_r) Gr
    if kr == 1 and _max_multiplicity(movable) > 1:
        # place_poles refuses a pole repeated more than rank(B) times; one output reaches any
        # spectrum (Ackermann), and verify() checks what was achieved
        W, method = _ackermann_observer(Fo, Gr, movable), "Ackermann's formula (one output, repeated poles)"
    else:
        try:
            with warnings.catch_warnings():  # capped robustness iterations do not "converge": expected
                warnings.filterwarnings("ignore", message="Convergence was not reached", category=UserWarning)
                res = _scipy_signal.place_poles(Fo.T, Gr.T, np.array(movable), **_place_poles_options(movable))
        except ValueError as exc:
            raise InvalidSystem(f"poles: scipy.signal.place_poles cannot place {fmt_modes(movable)}: {exc}") from None
        W, method = res.gain_matrix.T, "scipy.signal.place_poles on the dual observable part"
    # eig(Fo − W Gr) = movable; W Gr = W diag(1/sv) U_rᵀ Go
    Zo = W @ np.diag(1.0 / sv[:kr]) @ U[:, :kr].T
    return Zo, method + (" (rank-deficient G reduced)" if kr < Go.shape[0] else "")


def _place_poles_options(poles) -> dict:
    """scipy's defaults for up to PLACE_POLES_SMALL poles; beyond, one robustness iteration, and
    KNV0 (rank-1 updates, k per iteration instead of YT's k²/2 rank-2 updates) when every pole
    is real (KNV0 places real poles only).  The iterations improve the eigenvectors'
    conditioning, not the placement; the design verifies what was placed either way."""
    if len(poles) <= PLACE_POLES_SMALL:
        return {}
    real = all(complex(z).imag == 0 for z in poles)
    return {"method": "KNV0" if real else "YT", "maxiter": PLACE_POLES_LARGE_MAXITER}


def _max_multiplicity(poles) -> int:
    vals = [complex(p) for p in poles]
    return max((sum(abs(v - w) <= POLE_RTOL * max(1.0, abs(v)) for w in vals) for v in vals), default=0)


def _ackermann_observer(F, g, poles) -> np.ndarray:
    """w with eig(F − w g) = poles for one output row g (Ackermann's formula on the dual):
    w = φ(F) O⁻¹ e_k, O = [g; g F; …; g F^(k−1)], φ the monic polynomial with the poles as roots."""
    k = F.shape[0]
    O = np.vstack([g @ np.linalg.matrix_power(F, i) for i in range(k)])
    coeffs = np.real(np.poly(np.array(poles, dtype=complex)))
    phi = sum(c * np.linalg.matrix_power(F, k - i) for i, c in enumerate(coeffs))
    return phi @ np.linalg.solve(O, np.eye(k)[:, -1:])
