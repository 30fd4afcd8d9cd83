"""The one design algorithm shared by Chapters 3, 4, 5 and 6 (and §2.2.3).

Every chapter reduces its Theorem 1 equations to the same shape:

    X Σ = Ψ                (the constraints: (3.38)/(3.39), (4.29c)/(4.38c), (6.34)/(6.35))
    N = Λ − X Φ            (the observer matrix: (3.29), (4.29a,b)/(4.38a,b), (6.28))

where X collects the unknown gains row-wise, Ψ and Λ carry L, and Φ = (stacked rows)·S1.
Partitioning rows by (r̃, p − r̃) as in (3.13b)/(6.13b) and taking the general solution
X_i = Ψ_i Σ⁺ + Z_i (I − Σ Σ⁺) gives

    N_ij = F_ij − Z_i G_j,   F_ij = Λ_ij − Ψ_i Σ⁺ Φ_j,   G_j = (I − Σ Σ⁺) Φ_j

((3.56)–(3.62), (4.35)–(4.44), (6.43)–(6.57)).  A chapter module only builds its Σ, Ψ,
Λ, Φ and names the blocks of X.  The same code runs in floating point (NumPy) and, for
the rational thesis data, in exact arithmetic (sympy), through the two ``Ops`` below.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from .. import linalg
from ..conditions import Condition, detectable
from ..errors import InvalidSystem


# ----------------------------------------------------------------- backends
class FloatOps:
    """NumPy backend; Σ⁺ uses the rank tolerance of :mod:`replication.linalg`."""

    exact = False

    def __init__(self, rtol=None):
        self.rtol = rtol

    def pinv(self, M):
        return linalg.pinv(M, self.rtol)

    eye = staticmethod(lambda n: np.eye(n))
    zeros = staticmethod(lambda m, n: np.zeros((m, n)))
    hstack = staticmethod(lambda *Ms: np.hstack(Ms))
    vstack = staticmethod(lambda *Ms: np.vstack(Ms))
    asmatrix = staticmethod(lambda M: np.asarray(M, dtype=float))

    @staticmethod
    def rank(M) -> int:
        return linalg.rank_decision(M).rank


class ExactOps:
    """sympy backend over the rationals (Moore-Penrose inverse exact)."""

    exact = True
    rtol = None
    eye = staticmethod(lambda n: sp.eye(n))
    zeros = staticmethod(lambda m, n: sp.zeros(m, n))
    hstack = staticmethod(lambda *Ms: sp.Matrix.hstack(*Ms))
    vstack = staticmethod(lambda *Ms: sp.Matrix.vstack(*Ms))
    asmatrix = staticmethod(linalg.exact_matrix)

    @staticmethod
    def pinv(M):
        if 0 in M.shape:
            return sp.zeros(M.shape[1], M.shape[0])
        return M.pinv()

    @staticmethod
    def rank(M) -> int:
        return 0 if 0 in M.shape else int(M.rank())


def block(ops, rows):
    """Assemble a block matrix from a list of rows of blocks."""
    return ops.vstack(*[ops.hstack(*r) for r in rows])


# -------------------------------------------------------------- partition of L
@dataclass(frozen=True)
class Partition:
    """Q L = [L1; L2] with L1 = G C, (3.9)–(3.10) / (6.9)–(6.10).

    Q is orthogonal; it is the identity when the first r̃ rows of L already lie in the
    row space of C (the thesis' convention), otherwise the design is carried out for
    the functional Q z and mapped back to z.
    """

    L1: np.ndarray
    L2: np.ndarray
    G: np.ndarray
    Q: np.ndarray
    r_tilde: int
    transformed: bool
    rank_CL: linalg.RankDecision


def partition_L(L, C, rtol=None) -> Partition:
    L = np.asarray(L, dtype=float)
    C = np.asarray(C, dtype=float)
    p, r = L.shape[0], C.shape[0]
    d = linalg.rank_decision(np.vstack([C, L]), rtol)
    rt = r + p - d.rank
    head_in_C = rt == 0 or linalg.rank_decision(np.vstack([C, L[:rt]]), rtol).rank == r
    if head_in_C:
        Q = np.eye(p)
        transformed = False
    else:
        # rows a with aᵀ L ∈ rowspace(C): null space of [Lᵀ, −Cᵀ] projected on its first p entries
        K = np.hstack([L.T, -C.T])
        _, s, Vt = np.linalg.svd(K)
        nk = K.shape[1] - linalg.rank_decision(K, rtol).rank
        A_int = Vt[K.shape[1] - nk:, :p]
        U, _, Wt = np.linalg.svd(A_int)
        Q = Wt  # first rt rows span the intersection coefficients, the rest its complement
        transformed = True
    QL = Q @ L
    L1, L2 = QL[:rt], QL[rt:]
    G = L1 @ np.linalg.pinv(C) if rt else np.zeros((0, r))
    return Partition(L1, L2, G, Q, rt, transformed, d)


# ------------------------------------------------------------------ skeleton
@dataclass(frozen=True)
class SkeletonInput:
    Sigma: object  # k × m
    Psi: object  # p × m
    Lam: object  # p × p
    Phi: object  # k × p
    r_tilde: int


@dataclass(frozen=True)
class SkeletonResult:
    F11: object
    F12: object
    F21: object
    F22: object
    G1: object
    G2: object
    Z1: object
    Z2: object
    X1: object
    X2: object
    N: object
    Sigma_pinv: object
    placement: linalg.Placement | None


def reduced_conditions(inp: SkeletonInput, labels: tuple[str, str], rtol=None) -> tuple[Condition, Condition]:
    """The two conditions the algorithm itself needs (floating point):

    * solvability of X2 Σ = Ψ2: rank [Σ; Ψ2] = rank Σ  ((3.41), (6.48));
    * detectability of (F22, G2)  ((3.51), (6.52) with the dimension p − r̃).
    """
    from ..conditions import rank_equality

    S = np.asarray(inp.Sigma, dtype=float)
    P2 = np.asarray(inp.Psi, dtype=float)[inp.r_tilde:]
    c1 = rank_equality(labels[0], "rank [Sigma; Psi2] = rank Sigma (solvability of X2 Sigma = Psi2)", np.vstack([S, P2]), S, rtol=rtol)
    F, G = fg_blocks(inp, FloatOps(rtol))
    c2 = detectable(labels[1], "pair (F22, G2) detectable (N22 = F22 - Z2 G2 can be made Hurwitz)", F[1][1], G[1], rtol)
    return c1, c2


def fg_blocks(inp: SkeletonInput, ops):
    """F_ij = Λ_ij − Ψ_i Σ⁺ Φ_j and G_j = (I − ΣΣ⁺) Φ_j ((3.57)–(3.62), (6.44)–(6.57))."""
    rt = inp.r_tilde
    S = ops.asmatrix(inp.Sigma)
    Sp = ops.pinv(S)
    Pr = ops.eye(S.shape[0]) - S @ Sp
    Psi, Lam, Phi = ops.asmatrix(inp.Psi), ops.asmatrix(inp.Lam), ops.asmatrix(inp.Phi)
    p = Lam.shape[0]
    rows = [(0, rt), (rt, p)]
    F = [[Lam[a:b, c:d] - Psi[a:b, :] @ Sp @ Phi[:, c:d] for (c, d) in rows] for (a, b) in rows]
    G = [Pr @ Phi[:, c:d] for (c, d) in rows]
    if not ops.exact:
        G = [_drop_rounding(Gj, S, Sp, Phi) for Gj in G]
    return F, G


def _drop_rounding(Gj, S, Sp, Phi):
    """Set to zero the singular values of G_j = (I − ΣΣ⁺)Φ_j that are rounding noise.

    In floating point (I − ΣΣ⁺)Φ carries an error of about eps·cond(Σ)·‖Φ‖ even when it
    is exactly zero (as G2 in §3.4 and §6.4).  Singular values below
    ``max(DEFAULT_RTOL, 100 · eps · cond(Σ)) · max(‖Φ‖, 1)`` are therefore taken as
    rounding (the same relative level as the rank tolerance); the exact computation for
    the thesis data confirms these zeros.
    """
    if Gj.size == 0:
        return Gj
    s_sig = np.linalg.svd(S, compute_uv=False) if S.size else np.zeros(1)
    cond = s_sig[0] * np.linalg.norm(Sp, 2) if S.size and s_sig[0] > 0 else 1.0
    thr = max(linalg.DEFAULT_RTOL, 100 * linalg.EPS * max(cond, 1.0)) * max(np.linalg.norm(Phi, 2), 1.0)
    U, sv, Vt = np.linalg.svd(Gj, full_matrices=False)
    sv = np.where(sv > thr, sv, 0.0)
    return (U * sv) @ Vt


def solve_skeleton(inp: SkeletonInput, ops, *, poles=None, Z1=None, Z2=None, rtol=None,
                   labels: tuple[str, str] = ("(3.41)", "(3.51)")) -> SkeletonResult:
    """Steps 3–7 of the Design Algorithm: F22, G2 → Z2 (pole placement) → N21 → Z1 →
    N11, N12 → X1, X2 via the general solutions.

    In floating point Z2 comes from :func:`linalg.place_output_injection` unless given;
    in exact arithmetic it must be given (or G2 must be exactly zero, then Z2 = 0).
    """
    rt = inp.r_tilde
    S = ops.asmatrix(inp.Sigma)
    k = S.shape[0]
    Sp = ops.pinv(S)
    Pr = ops.eye(k) - S @ Sp
    Psi = ops.asmatrix(inp.Psi)
    p = Psi.shape[0]
    F, G = fg_blocks(inp, ops)
    placement = None
    if Z2 is None:
        if ops.exact:
            if any(x != 0 for x in G[1]):
                raise ValueError("exact skeleton: G2 is not zero, so Z2 must be given")
            Z2 = ops.zeros(p - rt, k)
        else:
            placement = linalg.place_output_injection(F[1][1], G[1], poles, label=labels[1], rtol=rtol)
            Z2 = placement.Z
    else:
        Z2 = ops.asmatrix(Z2)
    Z1 = ops.zeros(rt, k) if Z1 is None else ops.asmatrix(Z1)
    if Z1.shape != (rt, k) or Z2.shape != (p - rt, k):
        raise InvalidSystem(f"Z1 must be {rt}x{k} and Z2 {p - rt}x{k} (the row count of Sigma)")
    X1 = Psi[:rt, :] @ Sp + Z1 @ Pr
    X2 = Psi[rt:, :] @ Sp + Z2 @ Pr
    N = block(ops, [[F[0][0] - Z1 @ G[0], F[0][1] - Z1 @ G[1]],
                    [F[1][0] - Z2 @ G[0], F[1][1] - Z2 @ G[1]]])
    return SkeletonResult(F[0][0], F[0][1], F[1][0], F[1][1], G[0], G[1], Z1, Z2, X1, X2, N, Sp, placement)


def theorem2_conditions(b, bx, labels, what, *, l2row_in_condition2: bool = False) -> list[Condition]:
    """Theorem 2's Conditions 1 and 2 in the printed shape ((3.24)/(3.25), (3.42)/(3.52),
    (6.23)/(6.24)), from row blocks ``core``, ``L2A`` = [L2 A_u …], ``L2row`` = [L2 0 …] and
    the pencil row s·``sX`` + ``s0`` = [sL2 − L2 A_u … −L2]:

        rank [L2A; core; L2row] = rank [core; L2row]
        rank [s·sX + s0; core (; L2row)] = rank [core; L2row]   for all Re s ≥ 0.

    ``l2row_in_condition2`` reproduces (6.24), whose printed LHS also contains the row
    [L2 0]; (3.25) does not.  ``bx`` holds the same blocks in exact arithmetic (or None).
    """
    from ..conditions import crhp_rank_equality, rank_equality

    def parts(bb, V, Z):
        rhs = V(bb["core"], bb["L2row"])
        lhs1 = V(bb["core"], bb["L2A"], bb["L2row"])
        rows2 = [bb["core"], bb["L2row"]] if l2row_in_condition2 else [bb["core"]]
        X = V(bb["sX"], *[Z(*r.shape) for r in rows2])
        Y = -V(bb["s0"], *rows2)
        return rhs, lhs1, X, Y

    rhs, lhs1, X, Y = parts(b, lambda *M: np.vstack(M), lambda m, n: np.zeros((m, n)))
    kw1, kw2 = {}, {}
    if bx is not None:
        erhs, elhs1, eX, eY = parts(bx, sp.Matrix.vstack, sp.zeros)
        kw1 = dict(lhs_exact=elhs1, rhs_exact=erhs)
        kw2 = dict(X_exact=eX, Y_exact=eY, rhs_exact=erhs)
    c1 = rank_equality(labels[0], f"Theorem 2 Condition 1 ({what})", lhs1, rhs, **kw1)
    c2 = crhp_rank_equality(labels[1], f"Theorem 2 Condition 2 ({what}), for all Re s >= 0", X, Y, rhs, **kw2)
    return [c1, c2]


@dataclass(frozen=True)
class DesignBase:
    """What every sliding mode functional observer design holds (Ch. 3 and Ch. 6 names).

    The observer matrices refer to the functional z = L x as given; when L had to be
    brought to the form (3.9)/(6.9) (``Q`` ≠ I), the thesis' block quantities (F11 … G2,
    Z1, Z2 and the blocks of N) refer to Q z and the observer matrices are mapped back.
    """

    Q: np.ndarray
    G: np.ndarray
    r_tilde: int
    N: np.ndarray
    J: np.ndarray
    H: np.ndarray
    M: np.ndarray
    P: np.ndarray
    T: np.ndarray
    K: np.ndarray
    Gamma: np.ndarray
    F11: np.ndarray
    F12: np.ndarray
    F21: np.ndarray
    F22: np.ndarray
    G1: np.ndarray
    G2: np.ndarray
    Z1: np.ndarray
    Z2: np.ndarray
    requested_poles: tuple
    achieved_poles: tuple
    fixed_modes: tuple
    placement_method: str
    system: object = field(default=None, repr=False)
    conditions: tuple = ()
    Sigma: np.ndarray = field(default=None, repr=False)
    Psi: np.ndarray = field(default=None, repr=False)

    @property
    def N_blocks(self) -> np.ndarray:
        """N in the partitioned coordinates of (3.13b)/(6.13b): Q N Qᵀ."""
        return self.Q @ self.N @ self.Q.T

    @property
    def n22_eigenvalues(self) -> np.ndarray:
        rt = self.r_tilde
        return np.linalg.eigvals(self.N_blocks[rt:, rt:])

    def observer_matrices(self) -> dict:
        names = ("N", "J", "H", "M", "P", "K", "Gamma", "G", "Q", "F11", "F12", "F21", "F22", "G1", "G2", "Z1", "Z2")
        return {k: getattr(self, k) for k in names}


def assemble(part: Partition, res: SkeletonResult, X: dict, B, gamma: float, p: int) -> dict:
    """Steps 8–10: J from T = J − N M ((3.33), (6.36c,e)), H = P B ((3.18), (6.17)),
    K = [I 0] ((3.11), (6.11)), Γ = [Γ1; 0] with Γ1 = −γ I; everything mapped back by Qᵀ.
    ``X`` holds the named column blocks of [X1; X2] (at least M, T, P)."""
    N = res.N
    J = X["T"] + N @ X["M"]
    H = X["P"] @ B
    rt = part.r_tilde
    K = np.hstack([np.eye(rt), np.zeros((rt, p - rt))])
    Gamma = np.vstack([-gamma * np.eye(rt), np.zeros((p - rt, rt))])
    Q, back = part.Q, part.Q.T
    pl = res.placement
    out = dict(Q=Q, G=part.G, r_tilde=rt, N=back @ N @ Q, J=back @ J, H=back @ H, M=back @ X["M"], P=back @ X["P"],
               T=back @ X["T"], K=K @ Q, Gamma=back @ Gamma, F11=res.F11, F12=res.F12, F21=res.F21, F22=res.F22,
               G1=res.G1, G2=res.G2, Z1=res.Z1, Z2=res.Z2, requested_poles=pl.requested, achieved_poles=pl.achieved,
               fixed_modes=pl.fixed_modes, placement_method=pl.method)
    extra = {k: back @ v for k, v in X.items() if k not in ("M", "T", "P")}
    return out, extra
