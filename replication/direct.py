"""Independent tests of the Theorem 2 claims by direct vectorization (Kronecker products).

The thesis reduces Theorem 1's equations to X Σ = Ψ through a chain of substitutions
(A = (E − Ē) A_u, post-multiplication by S = [L⁺, I − L⁺L], …).  This module does not
use any of that: it writes the equations themselves as one linear system in the
unknown observer matrices and solves it with ``numpy.linalg.lstsq``.  With T = J − N M
(3.33) and (3.19)/(6.18), equation (3.16)/(6.16) becomes linear:

    N P E + J C − P A = N (P E + M C) + T C − P A = N L + T C − P A.

So the unknowns (N, T, M, P[, J_d]) satisfy, in the descriptor coordinates,

    N L + T C − P A = 0,   P E + M C − L = 0   [,  J_d C − P A_d = 0  (Ch. 3)].

The solution set is an affine space; its N22 block (rows and columns r̃: of N) is the
family of attainable N22.  For p − r̃ = 1 the existence of a Hurwitz member is then
decided directly (a scalar affine function is either constant or takes every value).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import linalg
from .tolerances import DIRECT_RTOL

__all__ = [
    "DirectSolution",
    "solve_direct",
    "fixed_residual_certificate",
    "neutral_direct",
    "descriptor_direct",
    "unknown_input_equations",
    "unknown_input_direct",
    "linear_direct",
]


@dataclass(frozen=True)
class DirectSolution:
    solvable: bool
    residual: float  # least-squares residual of the stacked equations (0 when solvable)
    N0: np.ndarray  # N of a particular solution
    N22_directions: list  # basis of the directions in which N22 can move
    scale: float
    particular: np.ndarray = None  # stacked unknowns of the least-squares solution
    null: np.ndarray = None  # rows: a basis of the homogeneous solutions
    layout: dict = None  # unknown name -> (offset, shape)

    def member(self, theta) -> dict[str, np.ndarray]:
        """The solution particular + θ·null, split into the named unknowns."""
        v = self.particular + (np.asarray(theta) @ self.null if self.null.size else 0)
        return {k: v[o : o + sh[0] * sh[1]].reshape(sh, order="F") for k, (o, sh) in self.layout.items()}

    def direction(self, i: int) -> dict[str, np.ndarray]:
        """The i-th homogeneous solution, split into the named unknowns."""
        v = self.null[i]
        return {k: v[o : o + sh[0] * sh[1]].reshape(sh, order="F") for k, (o, sh) in self.layout.items()}

    def generic_rank(self, name: str, seed: int = 0) -> int:
        """Rank of unknown ``name`` at a random member of the solution set (its generic rank)."""
        th = np.random.default_rng(seed).standard_normal(self.null.shape[0])
        return linalg.rank_decision(self.member(th)[name]).rank

    def hurwitz_n22_exists(self, r_tilde: int) -> bool | None:
        """True/False when p − r̃ = 1 (decided directly), None otherwise."""
        return self._n22_exists(r_tilde, lambda v: v < -DIRECT_RTOL * self.scale)

    def schur_n22_exists(self, r_tilde: int) -> bool | None:
        """:meth:`hurwitz_n22_exists` with the discrete region: an attainable N22 inside the
        open unit disk.  For p − r̃ = 1 the attainable N22 form an affine line (or a point),
        which meets the disk iff it moves or its fixed value has modulus < 1."""
        return self._n22_exists(r_tilde, lambda v: abs(v) < 1 - DIRECT_RTOL * self.scale)

    def _n22_exists(self, r_tilde: int, stable_fixed) -> bool | None:
        """p − r̃ = 1: a moving scalar N22 takes every value; a fixed one is judged by ``stable_fixed``."""
        k = self.N0.shape[0] - r_tilde
        if not self.solvable:
            return False
        if k == 0:
            return True
        if k > 1:
            return None
        if any(np.max(np.abs(B)) > DIRECT_RTOL * self.scale for B in self.N22_directions):
            return True
        return bool(stable_fixed(float(self.N0[r_tilde:, r_tilde:][0, 0])))


def solve_direct(p: int, equations, unknown_shapes: dict[str, tuple[int, int]], r_tilde: int) -> DirectSolution:
    """Solve Σ_j X_{u_j} Y_j = R for each equation (list of (terms, R)), terms = [(name, Y)].

    Unknowns are p-row matrices; vec is column-major.  Returns solvability, the
    particular N and the null-space directions of its N22 block.

    Parameters
    ----------
    p : int
        Rows of every unknown.
    equations : list of (terms, R)
        Each equation Σ_j X_{u_j} Y_j = R, with ``terms`` a list of (unknown's name, Y_j).
    unknown_shapes : dict[str, (int, int)]
        Every unknown's shape (one of them ``"N"``).
    r_tilde : int
        r̃: N22 is the block of N below and right of row and column r̃.

    Returns
    -------
    DirectSolution
        Solvability (least-squares residual at most DIRECT_RTOL relative to the stacked system), the
        particular solution, N and the null-space directions of its N22 block.
    """
    names = list(unknown_shapes)
    Amat, b, offs = _assemble(p, equations, unknown_shapes)
    sol, *_ = np.linalg.lstsq(Amat, b, rcond=None)
    scale = max(1.0, np.linalg.norm(Amat, 2), np.linalg.norm(b))
    res = float(np.max(np.abs(Amat @ sol - b))) if b.size else 0.0
    solvable = bool(res <= DIRECT_RTOL * scale)
    d = linalg.rank_decision(Amat)
    _, _, Vt = np.linalg.svd(Amat)
    null = Vt[d.rank :]
    pN = unknown_shapes["N"]

    def N_of(v):
        return v[offs["N"] : offs["N"] + pN[0] * pN[1]].reshape(pN, order="F")

    dirs = [N_of(v)[r_tilde:, r_tilde:] for v in null]
    layout = {nm: (offs[nm], unknown_shapes[nm]) for nm in names}
    return DirectSolution(solvable, res, N_of(sol), dirs, scale, sol, null, layout)


def _assemble(p: int, equations, unknown_shapes):
    """The stacked Kronecker system (matrix, right-hand side, column offsets)."""
    offs, o = {}, 0
    for nm in unknown_shapes:
        offs[nm] = o
        o += int(np.prod(unknown_shapes[nm]))
    rows, rhs = [], []
    for terms, R in equations:
        R = np.asarray(R, dtype=float)
        block = np.zeros((R.size, o))
        for nm, Y in terms:
            c = unknown_shapes[nm][1]
            block[:, offs[nm] : offs[nm] + p * c] += np.kron(np.asarray(Y, dtype=float).T, np.eye(p))
        rows.append(block)
        rhs.append(R.reshape(-1, order="F"))
    return np.vstack(rows), np.concatenate(rhs), offs


def fixed_residual_certificate(
    p: int, equations, unknown_shapes: dict[str, tuple[int, int]], fixed: dict, halves: dict
) -> tuple[float, float]:
    """Is there *no* solution of the equations whose ``fixed`` unknowns round to the given values?

    With the fixed unknowns at their printed values the other unknowns are solved by
    least squares, leaving the residual r (2-norm ρ = ‖r‖).  For w = r/ρ, wᵀ annihilates
    every column of the free unknowns, so for any free values and any perturbation δ of
    the fixed entries with |δ_j| ≤ h_j the residual along w is at least
    ρ − Σ_j |wᵀ a_j| h_j, a_j the columns multiplying the fixed entries.  Hence
    ρ > allowance := Σ_j |wᵀ a_j| h_j proves that no solution has values within the
    printed rounding ``halves`` (a certificate; the converse need not hold).

    Parameters
    ----------
    p : int
        Rows of every unknown.
    equations : list of (terms, R)
        As for :func:`solve_direct`.
    unknown_shapes : dict[str, (int, int)]
    fixed : dict[str, ndarray]
        Unknowns held at printed values.
    halves : dict[str, ndarray]
        Half-units of their printed digits (0 where exact).

    Returns
    -------
    (float, float)
        (ρ, allowance).
    """
    M, b, offs = _assemble(p, equations, unknown_shapes)
    cols = {nm: np.arange(offs[nm], offs[nm] + int(np.prod(sh))) for nm, sh in unknown_shapes.items()}
    for nm, X in fixed.items():
        b = b - M[:, cols[nm]] @ np.asarray(X, dtype=float).reshape(-1, order="F")
    free = [cols[nm] for nm in unknown_shapes if nm not in fixed]
    Mr = M[:, np.concatenate(free)] if free else np.zeros((M.shape[0], 0))
    r = b - Mr @ np.linalg.lstsq(Mr, b, rcond=None)[0] if Mr.size else b
    rho = float(np.linalg.norm(r))
    if rho == 0.0:
        return 0.0, 0.0
    w = r / rho
    allowance = sum(
        float(np.abs(w @ M[:, cols[nm]]) @ np.asarray(halves[nm], dtype=float).reshape(-1, order="F")) for nm in fixed
    )
    return rho, allowance


def neutral_direct(sys, r_tilde: int) -> DirectSolution:
    """Ch. 3: N L + T C − P A = 0, J_d C − P A_d = 0, P E + M C − L = 0 in the form (3.5)."""
    n, r, p = sys.n, sys.r, sys.p
    Z = np.zeros
    E = np.hstack([sys.E, Z((n, n))])
    A = np.hstack([sys.A, Z((n, n))])
    Ad = np.hstack([sys.Ad, sys.F])
    C = np.hstack([sys.C, Z((r, n))])
    L = np.hstack([sys.L, Z((p, n))])
    shapes = {"N": (p, p), "T": (p, r), "M": (p, r), "P": (p, n), "Jd": (p, r)}
    eqs = [
        ([("N", L), ("T", C), ("P", -A)], Z((p, 2 * n))),
        ([("Jd", C), ("P", -Ad)], Z((p, 2 * n))),
        ([("P", E), ("M", C)], L),
    ]
    return solve_direct(p, eqs, shapes, r_tilde)


def descriptor_direct(sys, r_tilde: int) -> DirectSolution:
    """Ch. 6: N L + T C − P A = 0, P E + M C − L = 0."""
    N_, r, p, n = sys.N, sys.r, sys.p, sys.n
    shapes = {"N": (p, p), "T": (p, r), "M": (p, r), "P": (p, n)}
    eqs = [([("N", sys.L), ("T", sys.C), ("P", -sys.A)], np.zeros((p, N_))), ([("P", sys.E), ("M", sys.C)], sys.L)]
    return solve_direct(p, eqs, shapes, r_tilde)


def unknown_input_equations(sys):
    """Ch. 4: with P = L − E C and K = J − N E, (4.17) and (4.19) are linear in (N, E, K):
    N L + E C A + K C = L A and E C D = L D.  Returns (equations, unknown shapes)."""
    p, r = sys.p, sys.r
    shapes = {"N": (p, p), "E": (p, r), "K": (p, r)}
    eqs = [([("N", sys.L), ("E", sys.C @ sys.A), ("K", sys.C)], sys.L @ sys.A), ([("E", sys.C @ sys.D)], sys.L @ sys.D)]
    return eqs, shapes


def unknown_input_direct(sys, r_tilde: int) -> DirectSolution:
    """Ch. 4 by direct vectorization (:func:`unknown_input_equations`; J = K + N E afterwards)."""
    eqs, shapes = unknown_input_equations(sys)
    return solve_direct(sys.p, eqs, shapes, r_tilde)


def linear_direct(sys, r_tilde: int = 0) -> DirectSolution:
    """§2.2.3 (Darouach): (2.14a), (2.14c) with D = I are N L + E C A + K C = L A
    (K = J − N E, P = L − E C) — the Chapter 4 equations without unknown input."""
    p, r = sys.p, sys.r
    shapes = {"N": (p, p), "E": (p, r), "K": (p, r)}
    eqs = [([("N", sys.L), ("E", sys.C @ sys.A), ("K", sys.C)], sys.L @ sys.A)]
    return solve_direct(p, eqs, shapes, r_tilde)
