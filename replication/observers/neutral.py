"""Chapter 3: sliding mode functional observer for neutral-type delay systems.

System (3.1), observer (3.2):

    ξ' = N ξ + J y + J_d y(t − τ) + H u + Γ sgn(K e),   ẑ = ξ + M y,   e = ẑ − z.

The plant is first written in the descriptor form (3.5) with x = [x̃; x̃'] ∈ R^{2n}:
E = [Ẽ 0], A = [Ã 0], A_d = [Ã_d F̃], C = [C̃ 0], L = [L̃ 0].  Theorem 1 asks for
(3.15)–(3.19); Theorem 2 states when they are solvable.  Choices the thesis leaves open:

* A_u with A = (E − Ē) A_u (3.26): only its first n rows are fixed (= A); the remaining
  rows never enter (C, Ē and L vanish on the second block), so we take them zero.
* L⁺ and Σ⁺: Moore–Penrose inverses.
* Γ1 = −γ I (step 10); γ = 1 unless given.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import linalg
from ..conditions import Condition
from ..errors import InvalidSystem, ObserverDoesNotExist
from ..systems import NeutralSystem
from ._skeleton import (DesignBase, ExactOps, FloatOps, Partition, SkeletonInput, assemble, block, partition_L,
                        reduced_conditions, solve_skeleton, theorem2_conditions)

KIND = "neutral"


# ------------------------------------------------------------ (3.5) and (3.26)
def descriptor_form(sys: NeutralSystem, ops, L=None) -> dict:
    """The descriptor form (3.5) and the matrices of the proof of Theorem 2:
    Ē = E − I_u with I_u = [I_n 0], and A_u with A = (E − Ē) A_u (3.26)."""
    m = sys.exact if ops.exact else dict(E=sys.E, A=sys.A, Ad=sys.Ad, F=sys.F, B=sys.B, C=sys.C, L=sys.L)
    n, r = sys.n, sys.r
    L_ = ops.asmatrix(m["L"] if L is None else L)
    p = L_.shape[0]
    Z = ops.zeros
    E = ops.hstack(ops.asmatrix(m["E"]), Z(n, n))
    A = ops.hstack(ops.asmatrix(m["A"]), Z(n, n))
    Ad = ops.hstack(ops.asmatrix(m["Ad"]), ops.asmatrix(m["F"]))
    C = ops.hstack(ops.asmatrix(m["C"]), Z(r, n))
    Lx = ops.hstack(L_, Z(p, n))
    Iu = ops.hstack(ops.eye(n), Z(n, n))
    Au = ops.vstack(A, Z(n, 2 * n))  # assumption ch3.Au: lower rows zero (they never enter)
    return dict(E=E, A=A, Ad=Ad, C=C, L=Lx, Iu=Iu, Ebar=E - Iu, Au=Au, B=ops.asmatrix(m["B"]))


def skeleton_input(sys: NeutralSystem, r_tilde: int, ops, L=None) -> tuple[SkeletonInput, dict]:
    """Σ, Ψ of (3.40), Φ of (3.50) for all p columns, Λ = L A_u S1 of (3.29)."""
    d = descriptor_form(sys, ops, L)
    n, r = sys.n, sys.r
    C, Au, Ebar, Ad, E, Lx = d["C"], d["Au"], d["Ebar"], d["Ad"], d["E"], d["L"]
    p = Lx.shape[0]
    S1 = ops.pinv(Lx)  # (3.28): S = [L⁺, I − L⁺L]
    S2 = ops.eye(2 * n) - S1 @ Lx
    Z = ops.zeros
    Sigma = block(ops, [[C @ Au @ S2, Z(r, 2 * n), C],
                        [C @ S2, Z(r, 2 * n), Z(r, 2 * n)],
                        [Ebar @ Au @ S2, -Ad, E],
                        [Z(r, 2 * n), C, Z(r, 2 * n)]])  # (3.40a)
    Psi = ops.hstack(Lx @ Au @ S2, Z(p, 2 * n), Lx)  # (3.40b), (3.40c) stacked
    Phi = ops.vstack(C @ Au @ S1, C @ S1, Ebar @ Au @ S1, Z(r, p))  # (3.50) for S1 = [S11 S12]
    Lam = Lx @ Au @ S1  # (3.29)
    d.update(S1=S1, S2=S2)
    return SkeletonInput(Sigma, Psi, Lam, Phi, r_tilde), d


# ------------------------------------------------------- Theorem 2 conditions
def _tilde_blocks(sys: NeutralSystem, L2, ops):
    m = sys.exact if ops.exact else dict(E=sys.E, A=sys.A, Ad=sys.Ad, F=sys.F, C=sys.C)
    E, A, Ad, F, C = (ops.asmatrix(m[k]) for k in ("E", "A", "Ad", "F", "C"))
    L2 = ops.asmatrix(L2)
    n, r, k = sys.n, sys.r, L2.shape[0]
    Z = ops.zeros
    I = ops.eye(n)
    core = block(ops, [[C @ A, Z(r, n), Z(r, n), C],
                       [C, Z(r, n), Z(r, n), Z(r, n)],
                       [(E - I) @ A, -Ad, -F, E],
                       [Z(r, n), C, Z(r, n), Z(r, n)]])
    return dict(core=core, L2A=block(ops, [[L2 @ A, Z(k, n), Z(k, n), L2]]),
                L2row=block(ops, [[L2, Z(k, n), Z(k, n), Z(k, n)]]),
                # (3.25) LHS first row: s·[L̃2 0 0 0] + [−L̃2Ã 0 0 −L̃2]
                sX=block(ops, [[L2, Z(k, n), Z(k, n), Z(k, n)]]),
                s0=block(ops, [[-L2 @ A, Z(k, n), Z(k, n), -L2]]), k=k, cols=4 * n)


def _descriptor_blocks(sys: NeutralSystem, L2t, ops):
    """Rows of (3.42)/(3.52) in the 2n-dimensional descriptor form."""
    d = descriptor_form(sys, ops)
    n, r = sys.n, sys.r
    C, Au, Ebar, Ad, E = d["C"], d["Au"], d["Ebar"], d["Ad"], d["E"]
    L2 = ops.hstack(ops.asmatrix(L2t), ops.zeros(ops.asmatrix(L2t).shape[0], n))
    k = L2.shape[0]
    Z = ops.zeros
    core = block(ops, [[C @ Au, Z(r, 2 * n), C], [C, Z(r, 2 * n), Z(r, 2 * n)],
                       [Ebar @ Au, -Ad, E], [Z(r, 2 * n), C, Z(r, 2 * n)]])
    return dict(core=core, L2A=block(ops, [[L2 @ Au, Z(k, 2 * n), L2]]),
                L2row=block(ops, [[L2, Z(k, 2 * n), Z(k, 2 * n)]]),
                sX=block(ops, [[L2, Z(k, 2 * n), Z(k, 2 * n)]]),
                s0=block(ops, [[-L2 @ Au, Z(k, 2 * n), -L2]]))


def conditions(sys: NeutralSystem, *, exact: bool = False, rtol=None) -> list[Condition]:
    """Theorem 2 as printed ((3.24), (3.25)), its descriptor forms ((3.42), (3.52)) and
    the reduced forms the algorithm uses ((3.41), (3.51) with dimension p − r̃)."""
    part = partition_L(sys.L, sys.C, rtol)
    fops = FloatOps(rtol)
    out = []
    bt = _tilde_blocks(sys, part.L2, fops)
    btx = _tilde_blocks(sys, _exact_L2(sys, part), ExactOps) if exact else None
    out += theorem2_conditions(bt, btx, ("(3.24)", "(3.25)"), "as printed, tilde matrices")
    bd = _descriptor_blocks(sys, part.L2, fops)
    bdx = _descriptor_blocks(sys, _exact_L2(sys, part), ExactOps) if exact else None
    out += theorem2_conditions(bd, bdx, ("(3.42)", "(3.52)"), "descriptor form")
    inp, _ = skeleton_input(sys, part.r_tilde, fops, L=part.Q @ sys.L)
    out += list(reduced_conditions(inp, ("(3.41)", "(3.51)"), rtol))
    return out


def _exact_L2(sys, part: Partition):
    if part.transformed:
        return linalg.exact_matrix(part.L2)
    return sys.exact["L"][part.r_tilde:, :]


# --------------------------------------------------------------- the design
@dataclass(frozen=True)
class NeutralDesign(DesignBase):
    """A designed observer (3.2) for z = L̃ x̃ (see :class:`DesignBase`), with J_d."""

    Jd: np.ndarray = None

    kind = KIND

    def residuals(self) -> dict[str, float]:
        """Theorem 1's equations (3.16)–(3.19), evaluated from the matrices (not stored)."""
        s = self.system
        n = s.n
        E = np.hstack([s.E, np.zeros((n, n))])
        A = np.hstack([s.A, np.zeros((n, n))])
        Ad = np.hstack([s.Ad, s.F])
        C = np.hstack([s.C, np.zeros((s.r, n))])
        L = np.hstack([s.L, np.zeros((s.p, n))])
        P = self.P
        return {
            "(3.16)": _maxabs(self.N @ P @ E + self.J @ C - P @ A),
            "(3.17)": _maxabs(self.Jd @ C - P @ Ad),
            "(3.18)": _maxabs(self.H - P @ s.B),
            "(3.19)": _maxabs(P @ E + self.M @ C - L),
        }

    def observer_matrices(self) -> dict:
        return {**super().observer_matrices(), "Jd": self.Jd}


def _maxabs(M) -> float:
    M = np.asarray(M)
    return float(np.max(np.abs(M))) if M.size else 0.0


def split_X(X, n: int, r: int) -> dict:
    """[M T P J_d] of (3.38)/(3.39): column widths r, r, n, r."""
    return dict(M=X[:, :r], T=X[:, r:2 * r], P=X[:, 2 * r:2 * r + n], Jd=X[:, 2 * r + n:])


def design(sys: NeutralSystem, *, poles=None, Z1=None, tol=None, gamma: float = 1.0) -> NeutralDesign:
    """The 10-step Design Algorithm of §3.3.

    Steps 2–3 check the conditions before anything is solved; a failure raises
    :class:`ObserverDoesNotExist` naming (3.24) or (3.25) (with their reduced forms
    (3.41), (3.51), which are what the algorithm actually needs).
    """
    if not (np.isfinite(gamma) and gamma > 0):
        raise InvalidSystem("gamma: the sliding gain Gamma1 = -gamma I needs gamma > 0 (step 10, (3.20))")
    conds = conditions(sys, rtol=tol)
    by = {c.label: c for c in conds}
    part = partition_L(sys.L, sys.C, tol)  # step 1
    for printed, reduced, what in (("(3.24)", "(3.41)", "X2 Sigma = Psi2 has no solution"),
                                   ("(3.25)", "(3.51)", "N22 cannot be made Hurwitz")):
        cp, cr = by[printed], by[reduced]
        if not cr.holds:
            also = ("" if not cp.holds else
                    f"; NB the printed {printed} holds although its reduced form fails, see the report")
            raise ObserverDoesNotExist(
                f"no sliding mode functional observer: Theorem 2 condition {printed} fails, {what} "
                f"({reduced}: {cr.detail}){also}", cp if not cp.holds else cr)
    ops = FloatOps(tol)
    inp, d = skeleton_input(sys, part.r_tilde, ops, L=part.Q @ sys.L)
    res = solve_skeleton(inp, ops, poles=poles, Z1=Z1, rtol=tol, labels=("(3.41)", "(3.51)"))
    X = np.vstack([res.X1, res.X2])
    common, extra = assemble(part, res, split_X(X, sys.n, sys.r), sys.B, gamma, sys.p)
    return NeutralDesign(**common, system=sys, Jd=extra["Jd"], conditions=tuple(conds),
                         Sigma=np.asarray(inp.Sigma), Psi=np.asarray(inp.Psi))


def exact_design(sys: NeutralSystem, Z1=None, Z2=None) -> dict:
    """The same algorithm in exact rational arithmetic (sympy), for thesis data.

    Z1 and Z2 default to zero (the thesis' choice in §3.4); returns the exact F's, G's,
    N and the named matrices.  Requires L̃ already in the form (3.9).
    """
    import sympy as sp

    part = partition_L(sys.L, sys.C)
    if part.transformed:
        raise InvalidSystem("exact design needs L with its first r~ rows in the row space of C (form (3.9))")
    ops = ExactOps
    inp, d = skeleton_input(sys, part.r_tilde, ops)
    res = solve_skeleton(inp, ops, Z1=Z1, Z2=Z2)
    X = sp.Matrix.vstack(res.X1, res.X2)
    b = split_X(X, sys.n, sys.r)
    N = res.N
    out = dict(F11=res.F11, F12=res.F12, F21=res.F21, F22=res.F22, G1=res.G1, G2=res.G2, Z1=res.Z1, Z2=res.Z2,
               N=N, M=b["M"], T=b["T"], P=b["P"], Jd=b["Jd"], J=b["T"] + N @ b["M"], H=b["P"] @ d["B"],
               G=sys.exact["L"][: part.r_tilde, :] @ sys.exact["C"].pinv())
    return out
