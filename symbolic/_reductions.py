"""The block eliminations that Chapters 2-6 share, proved once and instantiated per chapter.

Every existence theorem of the thesis has the same skeleton (Lemma 1 of Ch. 2; Theorems 2 of
Chs. 3 and 6; Theorems 2-3 of Ch. 4): a constant block matrix ``R`` whose first block column
acts on the state, a row ``top = [L2 X, *rest]`` and

    Condition 1:  rank [top; R; L2 0] = rank [R; L2 0]                    (3.42) (4.45) (6.23) (2.36)
    Condition 2:  rank [s[L2 0] - top; R] = rank [R; L2 0]  for Re s >= 0  (3.52) (4.48) (6.24) (2.37)

The proof post-multiplies by ``T = blkdiag([S1 S2], I)`` with ``S1 = L^+ = [S11 S12]``,
``S2 = I - L^+ L``, which gives ``Sigma``, ``Psi2`` and ``Phi``; then it pre-multiplies by
``Q = [I Psi2 Sigma^+; 0 I - Sigma Sigma^+; 0 Sigma Sigma^+]`` and post-multiplies by
``U = [I 0; -Sigma^+ Phi I]``. This module holds
* the symbolic proofs of those block identities (``symbolic_*``), with named rewrite rules;
* ``Family``: one exact rational instance of the skeleton, with the exact rank checks.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import sympy as sp
from sympy import Identity, Matrix, MatrixSymbol, ZeroMatrix

from ._core import Rule, bmul, grid_zero_test, rank_function, rank_holds_closed_rhp, s, stack, zero_test

# symbolic dimensions: N state width, p rows of L, rt rows of L1, k rows of Sigma, c extra columns
N, p, rt, k, c, r = sp.symbols("N p rt k c r", positive=True, integer=True)


def _syms():
    d = dict(
        L=MatrixSymbol("L", p, N),
        S1=MatrixSymbol("S1", N, p),
        S2=MatrixSymbol("S2", N, N),
        L1=MatrixSymbol("L1", rt, N),
        L2=MatrixSymbol("L2", p - rt, N),
        S11=MatrixSymbol("S11", N, rt),
        S12=MatrixSymbol("S12", N, p - rt),
        Au=MatrixSymbol("Au", N, N),
        C=MatrixSymbol("C", r, N),
        G=MatrixSymbol("G", rt, r),
        Sig=MatrixSymbol("Sigma", k, N + c),
        Sigp=MatrixSymbol("Sigma+", N + c, k),
        Psi2=MatrixSymbol("Psi2", p - rt, N + c),
        Phi=MatrixSymbol("Phi", k, p - rt),
        F0=MatrixSymbol("L2AuS12", p - rt, p - rt),
    )
    return d


SYM = _syms()
_ = SYM
RULES_LPINV = [
    Rule.of("L L+ = I (L full row rank)", _["L"] * _["S1"], Identity(p)),
    Rule.of("L1 S11 = I", _["L1"] * _["S11"], Identity(rt)),
    Rule.of("L1 S12 = 0", _["L1"] * _["S12"], ZeroMatrix(rt, p - rt)),
    Rule.of("L2 S11 = 0", _["L2"] * _["S11"], ZeroMatrix(p - rt, rt)),
    Rule.of("L2 S12 = I", _["L2"] * _["S12"], Identity(p - rt)),
    Rule.of("L1 (I - L+L) = 0", _["L1"] * _["S2"], ZeroMatrix(rt, N)),
    Rule.of("L2 (I - L+L) = 0", _["L2"] * _["S2"], ZeroMatrix(p - rt, N)),
]
RULE_S2_DEF = Rule.of("S2 = I - L+ L", _["S1"] * _["L"], Identity(N) - _["S2"])
RULE_S2_IDEM = Rule.of("(I - L+L)^2 = I - L+L", _["S2"] * _["S2"], _["S2"])
RULE_L1_GC = Rule.of("L1 = G C", _["G"] * _["C"], _["L1"])
RULES_PENROSE = [
    Rule.of("Penrose: Sigma Sigma+ Sigma = Sigma", _["Sig"] * _["Sigp"] * _["Sig"], _["Sig"]),
    Rule.of("Penrose: Sigma+ Sigma Sigma+ = Sigma+", _["Sigp"] * _["Sig"] * _["Sigp"], _["Sigp"]),
]
RULE_COND1 = Rule.of("Condition 1: Psi2 Sigma+ Sigma = Psi2", _["Psi2"] * _["Sigp"] * _["Sig"], _["Psi2"])


def symbolic_right_inverse():
    """[S1 S2] [L; S2] = I: the post-multiplier [L^+  I - L^+L] (and blkdiag with I) has full row rank."""
    S1, S2, L = _["S1"], _["S2"], _["L"]
    expr = S1 * L + S2 * S2 - Identity(N)
    return zero_test(expr, [RULE_S2_IDEM, RULE_S2_DEF])


def symbolic_left_inverse_Q():
    """Q = [I Psi2 Sig+; 0 I-Sig Sig+; 0 Sig Sig+] has the left inverse [I -Psi2 Sig+ -Psi2 Sig+; 0 I I]."""
    Sig, Sigp, Psi2 = _["Sig"], _["Sigp"], _["Psi2"]
    Ik, Ip = Identity(k), Identity(p - rt)
    Q = [[Ip, Psi2 * Sigp], [ZeroMatrix(k, p - rt), Ik - Sig * Sigp], [ZeroMatrix(k, p - rt), Sig * Sigp]]
    Linv = [[Ip, -Psi2 * Sigp, -Psi2 * Sigp], [ZeroMatrix(k, p - rt), Ik, Ik]]
    prod = bmul(Linv, Q)
    target = [[Ip, ZeroMatrix(p - rt, k)], [ZeroMatrix(k, p - rt), Ik]]
    return grid_zero_test([[a - b for a, b in zip(ra, rb)] for ra, rb in zip(prod, target)], RULES_PENROSE)


def symbolic_srow_times_T():
    """[s L2 - L2 Au, -rest] * blkdiag([S11 S12 S2], I) = [-L2 Au S11, sI - L2 Au S12, -L2 Au S2, -rest].

    The first block is the S11 column block that the printed (3.54)/(6.54) omit.
    """
    L2, Au, S11, S12, S2 = _["L2"], _["Au"], _["S11"], _["S12"], _["S2"]
    srow = s * L2 - L2 * Au
    got = [srow * S11, srow * S12, srow * S2]
    want = [-L2 * Au * S11, s * Identity(p - rt) - L2 * Au * S12, -L2 * Au * S2]
    return grid_zero_test([[g - w for g, w in zip(got, want)]], RULES_LPINV)


def symbolic_G_row():
    """G (C S11, C S12, C S2) = (I, 0, 0): with L1 = G C the S11 columns are eliminated exactly."""
    G, C, S11, S12, S2 = _["G"], _["C"], _["S11"], _["S12"], _["S2"]
    got = [G * C * S11 - Identity(rt), G * C * S12, G * C * S2]
    return grid_zero_test([got], [RULE_L1_GC] + RULES_LPINV)


def symbolic_Q_X_U(with_condition1: bool):
    """Q [sI - F0, -Psi2; Phi, Sigma] U = [sI - N'22, 0; N''22, 0; 0, Sigma]  (3.54), (4.48), (6.54).

    Returns the zero test of the difference; without Condition 1 the (1,2) block
    Psi2 Sigma+ Sigma - Psi2 is left over.
    """
    Sig, Sigp, Psi2, Phi, F0 = _["Sig"], _["Sigp"], _["Psi2"], _["Phi"], _["F0"]
    Ip, Ik, IN = Identity(p - rt), Identity(k), Identity(N + c)
    Q = [[Ip, Psi2 * Sigp], [ZeroMatrix(k, p - rt), Ik - Sig * Sigp], [ZeroMatrix(k, p - rt), Sig * Sigp]]
    X = [[s * Ip - F0, -Psi2], [Phi, Sig]]
    U = [[Ip, ZeroMatrix(p - rt, N + c)], [-Sigp * Phi, IN]]
    got = bmul(bmul(Q, X), U)
    Np = F0 - Psi2 * Sigp * Phi
    Npp = (Ik - Sig * Sigp) * Phi
    want = [[s * Ip - Np, ZeroMatrix(p - rt, N + c)], [Npp, ZeroMatrix(k, N + c)], [ZeroMatrix(k, p - rt), Sig]]
    rules = RULES_PENROSE + ([RULE_COND1] if with_condition1 else [])
    return grid_zero_test([[a - b for a, b in zip(ra, rb)] for ra, rb in zip(got, want)], rules)


def symbolic_general_solution(with_condition1: bool = True):
    """(Psi2 Sigma+ + Z (I - Sigma Sigma+)) Sigma = Psi2 given Psi2 Sigma+ Sigma = Psi2  (3.48) (4.42) (6.49)."""
    Sig, Sigp, Psi2 = _["Sig"], _["Sigp"], _["Psi2"]
    Z = MatrixSymbol("Z2", p - rt, k)
    expr = (Psi2 * Sigp + Z * (Identity(k) - Sig * Sigp)) * Sig - Psi2
    return zero_test(expr, RULES_PENROSE + ([RULE_COND1] if with_condition1 else []))


def symbolic_N22_substitution():
    """N22 = L2AuS12 - X Phi with X = Psi2 Sig+ + Z2 (I - Sig Sig+) gives N'22 - Z2 N''22  (3.49) (4.43b) (6.50)."""
    Sig, Sigp, Psi2, Phi, F0 = _["Sig"], _["Sigp"], _["Psi2"], _["Phi"], _["F0"]
    Z = MatrixSymbol("Z2", p - rt, k)
    X = Psi2 * Sigp + Z * (Identity(k) - Sig * Sigp)
    expr = (F0 - X * Phi) - ((F0 - Psi2 * Sigp * Phi) - Z * ((Identity(k) - Sig * Sigp) * Phi))
    return zero_test(expr, [])


# ----------------------------------------------------------------------------------------
# exact instances of the skeleton
# ----------------------------------------------------------------------------------------
@dataclass
class Family:
    """One exact instance: rows ``R`` (list of block rows of Matrices, first block acts on x),
    ``top = [L2 X, *rest]``; ``L = [L1; L2]`` with ``L1 = G C``."""

    name: str
    L1: Matrix
    L2: Matrix
    R: list
    top: list
    data: dict = field(default_factory=dict)  # the chapter's own matrices (E, Au, C, G, ...)

    @cached_property
    def L(self):
        return Matrix.vstack(self.L1, self.L2)

    @property
    def p(self):
        return self.L.rows

    @property
    def rt(self):
        return self.L1.rows

    @cached_property
    def S1(self):
        return self.L.pinv()

    @cached_property
    def S11(self):
        return self.S1[:, : self.rt]

    @cached_property
    def S12(self):
        return self.S1[:, self.rt :]

    @cached_property
    def S2(self):
        return sp.eye(self.L.cols) - self.S1 * self.L

    def _zeros_row(self, first):
        return [first] + [sp.zeros(self.L2.rows, blk.cols) for blk in self.R[0][1:]]

    @cached_property
    def Sigma(self):
        return stack(*[[row[0] * self.S2, *row[1:]] for row in self.R])

    @cached_property
    def Sigma_pinv(self):
        return self.Sigma.pinv()

    @cached_property
    def Psi2(self):
        return Matrix.hstack(self.top[0] * self.S2, *self.top[1:])

    @cached_property
    def Phi(self):
        return Matrix.vstack(*[row[0] * self.S12 for row in self.R])

    @cached_property
    def Phi1(self):
        return Matrix.vstack(*[row[0] * self.S11 for row in self.R])

    @cached_property
    def F22(self):
        """N'22 = F22 = L2 X S12 - Psi2 Sigma+ Phi  (3.49) (4.44b) (6.50)."""
        return self.top[0] * self.S12 - self.Psi2 * self.Sigma_pinv * self.Phi

    @cached_property
    def G2(self):
        """N''22 = G2 = (I - Sigma Sigma+) Phi  (3.49) (4.36d) (6.50)."""
        return (sp.eye(self.Sigma.rows) - self.Sigma * self.Sigma_pinv) * self.Phi

    # the matrices of the two conditions
    def cond1_lhs(self):
        return stack(self.top, *self.R, self._zeros_row(self.L2))

    def cond1_rhs(self):
        return stack(*self.R, self._zeros_row(self.L2))

    def cond2_lhs(self):
        srow = [s * self.L2 - self.top[0]] + [-b for b in self.top[1:]]
        return stack(srow, *self.R)

    def cond2_lhs_without_S11(self):
        """[sI - L2 X S12, -Psi2; Phi, Sigma]: the printed second line of (3.54)/(6.54), corrected size."""
        m = self.L2.rows
        return stack([s * sp.eye(m) - self.top[0] * self.S12, -self.Psi2], [self.Phi, self.Sigma])

    def detect_matrix(self):
        m = self.L2.rows
        return Matrix.vstack(s * sp.eye(m) - self.F22, self.G2)

    @cached_property
    def rank_Sigma(self):
        return self.Sigma.rank()

    @cached_property
    def condition1(self) -> bool:
        return self.cond1_lhs().rank() == self.cond1_rhs().rank()

    @cached_property
    def solvable(self) -> bool:
        """rank [Psi2; Sigma] = rank Sigma: (3.41) (4.41) (6.48 corrected)."""
        return Matrix.vstack(self.Psi2, self.Sigma).rank() == self.rank_Sigma

    @cached_property
    def condition2(self):
        return rank_holds_closed_rhp(self.cond2_lhs(), self.cond1_rhs().rank())

    @cached_property
    def detectable(self):
        return rank_holds_closed_rhp(self.detect_matrix(), self.L2.rows)

    def check_cond1_accounting(self):
        """rank LHS1 = p + rank[Psi2; Sigma] and rank RHS1 = p + rank Sigma  (3.53) (4.46)-(4.47) (6.53)."""
        lhs = self.cond1_lhs().rank() == self.p + Matrix.vstack(self.Psi2, self.Sigma).rank()
        rhs = self.cond1_rhs().rank() == self.p + self.rank_Sigma
        return lhs and rhs

    def check_S11_elimination(self) -> bool:
        """rank LHS2(s) = rt + rank [sI - L2XS12, -Psi2; Phi, Sigma](s) for all s (exact rank functions)."""
        return rank_function(self.cond2_lhs()) == rank_function(self.cond2_lhs_without_S11()).shifted(self.rt)

    def check_cond2_identity(self) -> bool:
        """rank LHS2(s) = rt + rank Sigma + rank [sI - F22; G2](s) for all s (exact rank functions)."""
        return rank_function(self.cond2_lhs()) == rank_function(self.detect_matrix()).shifted(self.rt + self.rank_Sigma)
