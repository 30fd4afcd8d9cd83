"""Chapter 6: sliding mode functional observer for descriptor systems (unknown inputs).

System (6.2): E x' = A x + B u, y = C x, z = L x with E ∈ R^{n×(n+q)} of full row rank
(from (6.1): x = [ω; d], E = [I 0], A = [Ā D], C = [C̄ W]).  Observer (6.3):

    ξ' = N ξ + J y + H u + Γ sgn(K e),   ẑ = ξ + M y,   e = ẑ − z.

Theorem 1 asks for (6.15)–(6.18).  Choices the thesis leaves open:

* A_u with A = E A_u (6.25): we take the minimum-norm solution A_u = E⁺A.  Every
  solution is E⁺A + (I − E⁺E)Y; the solution *set* of (6.16)–(6.18) does not depend on
  Y (the extra terms are P E (I − E⁺E) Y = 0), but the particular solution with
  Z1 = Z2 = 0 may; the Chapter 6 example reports whether it does.
* L⁺, Σ⁺: Moore–Penrose inverses; Γ1 = −γ I.

Theorem 2 as printed is evaluated ((6.23), (6.24)); (6.24) carries a row [L2 0] in its
left-hand side that makes it independent of s (it then says the same as (6.23) and does
not test detectability).  The design uses what the algorithm needs: solvability of
X2 Σ = Ψ2 ("(6.48)", in the form rank [Σ; Ψ2] = rank Σ of the text before (6.48)) and
detectability of (F22, G2) ((6.52), with the dimension p − r̃); the corrected (6.24),
without the [L2 0] row, is equivalent to the latter given (6.23).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import linalg
from ..conditions import Condition, rank_equality
from ..errors import InvalidSystem, ObserverDoesNotExist
from ..systems import DescriptorSystem
from ._skeleton import (DesignBase, ExactOps, FloatOps, SkeletonInput, assemble, block, partition_L,
                        reduced_conditions, solve_skeleton, theorem2_conditions)

KIND = "descriptor"


def _mats(sys: DescriptorSystem, ops, L=None):
    m = sys.exact if ops.exact else dict(E=sys.E, A=sys.A, B=sys.B, C=sys.C, L=sys.L)
    out = {k: ops.asmatrix(m[k]) for k in ("E", "A", "B", "C")}
    out["L"] = ops.asmatrix(m["L"] if L is None else L)
    return out


def solve_Au(E, A, ops, Y=None):
    """A_u with A = E A_u (6.25): E⁺A, plus (I − E⁺E) Y when a Y is given."""
    Ep = ops.pinv(E)
    Au = Ep @ A
    if Y is not None:
        Au = Au + (ops.eye(E.shape[1]) - Ep @ E) @ ops.asmatrix(Y)
    return Au


def skeleton_input(sys: DescriptorSystem, r_tilde: int, ops, L=None, Au_free=None) -> tuple[SkeletonInput, dict]:
    """Σ (6.36a), Ψ = [Ψ1; Ψ2] (6.36b,d), Φ = [C A_u; C; 0] S1 (6.51), Λ = L A_u S1 (6.28)."""
    d = _mats(sys, ops, L)
    E, A, C, Lx = d["E"], d["A"], d["C"], d["L"]
    n, Nn = E.shape
    r, p = C.shape[0], Lx.shape[0]
    Au = solve_Au(E, A, ops, Au_free)
    S1 = ops.pinv(Lx)  # (6.27): S = [L⁺, I − L⁺L]
    S2 = ops.eye(Nn) - S1 @ Lx
    Z = ops.zeros
    Sigma = block(ops, [[C @ Au @ S2, C], [C @ S2, Z(r, Nn)], [Z(n, Nn), E]])
    Psi = ops.hstack(Lx @ Au @ S2, Lx)
    Phi = ops.vstack(C @ Au @ S1, C @ S1, Z(n, p))
    Lam = Lx @ Au @ S1
    d.update(Au=Au, S1=S1, S2=S2)
    return SkeletonInput(Sigma, Psi, Lam, Phi, r_tilde), d


def _theorem2_blocks(sys: DescriptorSystem, L2, ops):
    d = _mats(sys, ops)
    E, A, C = d["E"], d["A"], d["C"]
    Au = solve_Au(E, A, ops)
    n, Nn = E.shape
    r = C.shape[0]
    L2 = ops.asmatrix(L2)
    k = L2.shape[0]
    Z = ops.zeros
    core = block(ops, [[C @ Au, C], [C, Z(r, Nn)], [Z(n, Nn), E]])
    return dict(core=core, L2A=ops.hstack(L2 @ Au, L2), L2row=ops.hstack(L2, Z(k, Nn)),
                sX=ops.hstack(L2, Z(k, Nn)), s0=ops.hstack(-L2 @ Au, -L2))


def conditions(sys: DescriptorSystem, *, exact: bool = False, rtol=None) -> list[Condition]:
    """Theorem 2 as printed ((6.23), (6.24)), the corrected (6.24), the reduced forms
    (6.48) (as printed and as derived) and (6.52)."""
    part = partition_L(sys.L, sys.C, rtol)
    fops = FloatOps(rtol)
    L2x = (linalg.exact_matrix(part.L2) if part.transformed else sys.exact["L"][part.r_tilde:, :]) if exact else None
    b = _theorem2_blocks(sys, part.L2, fops)
    bx = _theorem2_blocks(sys, L2x, ExactOps) if exact else None
    printed = theorem2_conditions(b, bx, ("(6.23)", "(6.24)"), "as printed", l2row_in_condition2=True)
    corrected = theorem2_conditions(b, bx, ("(6.23)", "(6.24) corrected"), "corrected: no [L2 0] row in the LHS")[1]
    inp, _ = skeleton_input(sys, part.r_tilde, fops, L=part.Q @ sys.L)
    S = np.asarray(inp.Sigma)
    P2 = np.asarray(inp.Psi)[part.r_tilde:]
    Nn = sys.N
    # (6.48) as printed: its LHS carries an extra row [L2 0] (cf. rank [Ψ2; Σ] = rank Σ in the text before it)
    L2row = np.hstack([part.L2, np.zeros((part.L2.shape[0], Nn))])
    c648p = rank_equality("(6.48) as printed", "rank [Psi2; Sigma; L2 0] = rank Sigma", np.vstack([P2, S, L2row]), S, rtol=rtol)
    red = reduced_conditions(inp, ("(6.48)", "(6.52)"), rtol)
    return printed + [corrected, c648p] + list(red)


@dataclass(frozen=True)
class DescriptorDesign(DesignBase):
    """A designed observer (6.3) for z = L x (see :class:`DesignBase`)."""

    Au: np.ndarray = None

    kind = KIND

    def residuals(self) -> dict[str, float]:
        """Theorem 1's equations (6.16)–(6.18), evaluated from the matrices (not stored)."""
        s = self.system
        P = self.P
        return {
            "(6.16)": _maxabs(self.N @ P @ s.E + self.J @ s.C - P @ s.A),
            "(6.17)": _maxabs(self.H - P @ s.B),
            "(6.18)": _maxabs(P @ s.E + self.M @ s.C - s.L),
        }


def _maxabs(M) -> float:
    M = np.asarray(M)
    return float(np.max(np.abs(M))) if M.size else 0.0


def split_X(X, n: int, r: int) -> dict:
    """[M T P] of (6.34)/(6.35): column widths r, r, n."""
    return dict(M=X[:, :r], T=X[:, r:2 * r], P=X[:, 2 * r:2 * r + n])


def design(sys: DescriptorSystem, *, poles=None, Z1=None, tol=None, gamma: float = 1.0, Au_free=None) -> DescriptorDesign:
    """The 10-step Design Algorithm of §6.3 (checks first; see the module docstring for
    which conditions decide).  ``Au_free`` selects another solution of A = E A_u."""
    if not (np.isfinite(gamma) and gamma > 0):
        raise InvalidSystem("gamma: the sliding gain Gamma1 = -gamma I needs gamma > 0 (step 10, (6.19))")
    conds = conditions(sys, rtol=tol)
    by = {c.label: c for c in conds}
    if not by["(6.48)"].holds:
        c = by["(6.23)"]
        also = "" if not c.holds else "; NB the printed (6.23) holds although the solvability test fails, see the report"
        raise ObserverDoesNotExist("no sliding mode functional observer: Theorem 2 condition (6.23) fails, "
                                   f"X2 Sigma = Psi2 has no solution ((6.48): {by['(6.48)'].detail}){also}",
                                   c if not c.holds else by["(6.48)"])
    if not by["(6.52)"].holds:
        c = by["(6.24) corrected"]
        note = ("" if not by["(6.24)"].holds else
                "; NB the printed (6.24) holds: as printed it does not depend on s and does not test detectability")
        raise ObserverDoesNotExist("no stable sliding mode functional observer: Theorem 2 condition (6.24) (corrected) "
                                   f"fails, N22 cannot be made Hurwitz ((6.52): {by['(6.52)'].detail}){note}", c)
    part = partition_L(sys.L, sys.C, tol)
    ops = FloatOps(tol)
    inp, d = skeleton_input(sys, part.r_tilde, ops, L=part.Q @ sys.L, Au_free=Au_free)
    res = solve_skeleton(inp, ops, poles=poles, Z1=Z1, rtol=tol, labels=("(6.48)", "(6.52)"))
    X = np.vstack([res.X1, res.X2])
    common, _ = assemble(part, res, split_X(X, sys.n, sys.r), sys.B, gamma, sys.p)
    return DescriptorDesign(**common, system=sys, Au=np.asarray(d["Au"]), conditions=tuple(conds),
                            Sigma=np.asarray(inp.Sigma), Psi=np.asarray(inp.Psi))


def exact_design(sys: DescriptorSystem, Z1=None, Z2=None) -> dict:
    """The algorithm over the rationals (Z1 = Z2 = 0 by default), for thesis data."""
    import sympy as sp

    part = partition_L(sys.L, sys.C)
    if part.transformed:
        raise InvalidSystem("exact design needs L with its first r~ rows in the row space of C (form (6.9))")
    inp, d = skeleton_input(sys, part.r_tilde, ExactOps)
    res = solve_skeleton(inp, ExactOps, Z1=Z1, Z2=Z2)
    X = sp.Matrix.vstack(res.X1, res.X2)
    b = split_X(X, sys.n, sys.r)
    N = res.N
    return dict(F11=res.F11, F12=res.F12, F21=res.F21, F22=res.F22, G1=res.G1, G2=res.G2, Z1=res.Z1, Z2=res.Z2,
                N=N, M=b["M"], T=b["T"], P=b["P"], J=b["T"] + N @ b["M"], H=b["P"] @ d["B"], Au=d["Au"],
                G=sys.exact["L"][: part.r_tilde, :] @ sys.exact["C"].pinv())
