"""Chapter 4, (4.24)-(4.44), Theorem 2 (4.45)-(4.47), Theorem 3 (4.48) and the reductions (4.51), (4.52).

Standing data: C = [I_r 0] in R^{r x n}, L = [L1; L2] in R^{p x n} of full row rank, L1 = G C (p~ rows),
L^+ = [M1 M2], Abar = A(I - L^+L), Cbar = C(I - L^+L), Sigma = [C Abar, C D; Cbar, 0] (4.31).
"""

from __future__ import annotations

from functools import cache

import sympy as sp
from sympy import Identity, Matrix, MatrixSymbol, ZeroMatrix, zeros

from . import _reductions as red
from ._core import (
    Outcome,
    Rule,
    make_step,
    mlist,
    rand_full_row_rank,
    rand_mat,
    rand_rank,
    rank_function,
    rank_holds_closed_rhp,
    rng,
    s,
    zero_test,
)
from ._reductions import Family

__all__ = [
    "family",
    "random_family",
    "constructed",
    "instances",
    "eq_4_24_to_4_44",
    "theorem2",
    "theorem3",
    "uio_instances",
    "reduction_4_51",
    "reduction_4_52",
    "steps",
]


CH = "ch4"
n, r, p, pt, q = sp.symbols("n r p pt q", positive=True, integer=True)


def family(A, D, C, G, L2, name):
    return Family(
        name, G * C, L2, [[C * A, C * D], [C, zeros(C.rows, D.cols)]], [L2 * A, L2 * D], dict(A=A, D=D, C=C, G=G)
    )


def random_family(seed, n_, q_, r_, p_, pt_, rank_d=None):
    R = rng(seed)
    A = rand_mat(R, n_, n_)
    D = rand_rank(R, n_, q_, q_ if rank_d is None else rank_d)
    C = Matrix.hstack(sp.eye(r_), zeros(r_, n_ - r_))
    G = rand_full_row_rank(R, pt_, r_) if pt_ else zeros(0, r_)
    while True:
        L2 = rand_mat(R, p_ - pt_, n_)
        if Matrix.vstack(C, L2).rank() == r_ + p_ - pt_:
            break
    return family(A, D, C, G, L2, f"seed {seed}, (n,q,r,p,p~)=({n_},{q_},{r_},{p_},{pt_})")


def constructed():
    """(a) C D = 0 but L2 D != 0, so (4.45) fails; (b) x3' = x3 is unobservable and z = [x1; x3]: (4.45) holds,
    (F22, G2) is not detectable."""
    e3 = Matrix([[0], [0], [1]])
    A = Matrix([[-1, 2, 0], [1, -3, 0], [0, 0, 1]])
    C = Matrix([[1, 0, 0]])
    return (
        family(
            A + Matrix([[0, 0, 1], [0, 0, 0], [1, 0, 0]]),
            e3,
            C,
            zeros(0, 1),
            Matrix([[1, 1, 1]]),
            "constructed: C D = 0, L2 D != 0",
        ),
        family(
            A,
            Matrix([[1], [0], [0]]),
            C,
            Matrix([[1]]),
            Matrix([[0, 0, 1]]),
            "constructed: unobservable unstable x3, z = [x1; x3]",
        ),
    )


@cache
def instances():
    return constructed() + tuple(
        random_family(sd, *shp)
        for sd, shp in [
            (0, (3, 1, 2, 2, 1)),
            (1, (3, 1, 2, 2, 1)),
            (2, (3, 1, 2, 2, 1)),
            (0, (4, 1, 3, 2, 1)),
            (1, (4, 1, 3, 2, 1)),
            (0, (4, 2, 3, 2, 1)),
            (0, (4, 1, 2, 2, 0)),
            (0, (4, 1, 2, 3, 1)),
            (3, (4, 1, 3, 2, 1)),
        ]
    )


def _summary():
    return "; ".join(f"[{F.name}] (4.45)={F.condition1} det={F.detectable[0]}" for F in instances())


def eq_4_24_to_4_44():
    """(4.24)-(4.44): N_ij, [E_i K_i] Sigma = [L_i Abar, L_i D] and their solutions (the derivation step
    ``ch4.eq_4_24_4_44``)."""
    o = Outcome()
    A, C, D, L1, L2 = (
        MatrixSymbol("A", n, n),
        MatrixSymbol("C", r, n),
        MatrixSymbol("D", n, q),
        MatrixSymbol("L1", pt, n),
        MatrixSymbol("L2", p - pt, n),
    )
    M1, M2, S = MatrixSymbol("M1", n, pt), MatrixSymbol("M2", n, p - pt), MatrixSymbol("I-L+L", n, n)
    E = [MatrixSymbol("E1", pt, r), MatrixSymbol("E2", p - pt, r)]
    K = [MatrixSymbol("K1", pt, r), MatrixSymbol("K2", p - pt, r)]
    Ls = [L1, L2]
    facts = [
        Rule.of("L1 M1 = I", L1 * M1, Identity(pt)),
        Rule.of("L1 M2 = 0", L1 * M2, ZeroMatrix(pt, p - pt)),
        Rule.of("L2 M1 = 0", L2 * M1, ZeroMatrix(p - pt, pt)),
        Rule.of("L2 M2 = I", L2 * M2, Identity(p - pt)),
        Rule.of("L1 (I - L+L) = 0", L1 * S, ZeroMatrix(pt, n)),
        Rule.of("L2 (I - L+L) = 0", L2 * S, ZeroMatrix(p - pt, n)),
    ]
    for i in range(2):
        h = pt if i == 0 else p - pt
        Ni = [MatrixSymbol(f"N{i + 1}1", h, pt), MatrixSymbol(f"N{i + 1}2", h, p - pt)]
        P = [Ls[0] - E[0] * C, Ls[1] - E[1] * C]  # (4.24a,b)
        Ji = K[i] + Ni[0] * E[0] + Ni[1] * E[1]  # (4.30), (4.39)
        X = P[i] * A - Ni[0] * P[0] - Ni[1] * P[1] - Ji * C  # (4.26a/b)
        o.zero(
            zero_test(X * M1 + Ni[0] - (Ls[i] * A * M1 - E[i] * C * A * M1 - K[i] * C * M1), facts),
            f"(4.29a/4.38a) row {i + 1}",
        )
        o.zero(
            zero_test(X * M2 + Ni[1] - (Ls[i] * A * M2 - E[i] * C * A * M2 - K[i] * C * M2), facts),
            f"(4.29b/4.38b) row {i + 1}",
        )
        o.zero(
            zero_test(X * S - (Ls[i] * A * S - E[i] * C * A * S - K[i] * C * S), facts),
            f"(4.29c) first block row {i + 1}",
        )
        o.zero(zero_test(P[i] * D - (Ls[i] * D - E[i] * C * D)), f"(4.29c) second block (4.19) row {i + 1}")
    o.zero(red.symbolic_general_solution(True), "(4.42) under (4.41)")
    o.zero(red.symbolic_N22_substitution(), "(4.43b)")
    for F in instances():
        Psi1 = Matrix.hstack(F.L1 * F.data["A"] * F.S2, F.L1 * F.data["D"])
        o.require(Psi1 * F.Sigma_pinv * F.Sigma == Psi1, f"(4.34) always solvable [{F.name}]")
        o.require(F.condition1 == F.solvable, f"(4.41) [{F.name}]")
    return make_step(
        id="ch4.eq_4_24_4_44",
        chapter=CH,
        labels="(4.24)-(4.44)",
        title="N_ij, [E_i K_i] Sigma = [L_i Abar, L_i D] and their solutions",
        expected="verified as printed",
        outcome=o,
        detail=(
            "With P_i = L_i - E_i C (4.24), J_i = K_i + N_i1 E1 + N_i2 E2 ((4.30), (4.39)) the products of (4.26a/b) "
            "with M1, M2 and I - L+L, and (4.19), give (4.29a-c) and (4.38a-c) (zero tests with the facts L1 M1 = I, "
            "L1 M2 = 0, L2 M1 = 0, L2 M2 = I of L full row rank); [L1 Abar, L1 D] Sigma+ Sigma = [L1 Abar, L1 D] "
            "exactly on all instances (L1 = G C), so (4.34) always solves (4.29c); (4.42)-(4.44) by Penrose and "
            "substitution. (M1 in R^(n x p-bar) means p~.)"
        ),
    )


def theorem2():
    """Theorem 2, (4.45)-(4.47): (4.45) <=> (4.41) (the derivation step ``ch4.thm2``)."""
    o = Outcome()
    cex = None
    for F in instances():
        o.require(
            F.check_cond1_accounting(), f"LHS(4.45) = p + rank[[L2Abar L2D]; Sigma], RHS = p + rank Sigma [{F.name}]"
        )
        # the printed multiplier [M2, I - M2 L2, 0; 0, 0, I_q]
        n_, q_ = F.L.cols, F.data["D"].cols
        M2 = F.S12
        Pi = sp.eye(n_) - M2 * F.L2
        T = Matrix.vstack(Matrix.hstack(M2, Pi, zeros(n_, q_)), Matrix.hstack(zeros(q_, M2.cols + n_), sp.eye(q_)))
        o.require(T.rank() == T.rows, f"printed multiplier full row rank [{F.name}]")
        o.require((F.cond1_lhs() * T).rank() == F.cond1_lhs().rank(), "rank preserved")
        if F.rt and cex is None and F.L2 * F.data["A"] * Pi != F.L2 * F.data["A"] * F.S2:
            cex = F
    o.require(cex is not None, "printed identity L2 A (I - M2 L2) = L2 Abar fails somewhere")
    o.require({F.condition1 for F in instances()} == {True, False}, "both outcomes of (4.45)")
    F = cex
    Pi = sp.eye(F.L.cols) - F.S12 * F.L2
    return make_step(
        id="ch4.thm2",
        chapter=CH,
        labels="Theorem 2, (4.45)-(4.47)",
        title="(4.45) <=> (4.41)",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Exact on all instances: rank LHS(4.45) = p + rank[[L2 Abar, L2 D]; Sigma] and rank RHS(4.45) = p + "
            "rank Sigma, so (4.45) <=> (4.41). The printed multiplier [M2, I - M2 L2, 0; 0, 0, I_q] has full row rank "
            "(right inverse [L2 0; I 0; 0 I]) but I - M2 L2 != I - L+L when p~ > 0. " + _summary() + "."
        ),
        correction=(
            "Post-multiply by [L+, I - L+L, 0; 0, 0, I_q] (or keep I - M2 L2 and note range(I - M2 L2) = "
            "range(I - L+L) + range(M1)): the L2 L+ = [0 I] row removes the M2 columns (rank p - p~) and, via "
            "L1 = G C (G C M1 = I, G Cbar = 0), the M1 columns add p~, giving p + rank[...] in (4.46) and "
            "p + rank Sigma in (4.47); the printed intermediate 'L2 A (I - M2 L2) = L2 Abar, C(I - M2 L2) = "
            "Cbar' and the final 'I' row (which is I_(p-p~)) do not hold as written."
        ),
        counterexample=(
            f"[{F.name}] A={mlist(F.data['A'])}, L1={mlist(F.L1)}, L2={mlist(F.L2)}: L2 A (I - M2 L2) = "
            f"{mlist(F.L2 * F.data['A'] * Pi)} but L2 Abar = {mlist(F.L2 * F.data['A'] * F.S2)}."
        ),
        related=("ch4.cond_4_45",),
    )


def theorem3():
    """Theorem 3, (4.48): (4.48) <=> (F22, G2) detectable (the derivation step ``ch4.thm3``)."""
    o = Outcome()
    o.zero(red.symbolic_Q_X_U(True), "Q X U with -Sigma+ Phi")
    Sig, Sigp, Phi = red.SYM["Sig"], red.SYM["Sigp"], red.SYM["Phi"]
    # printed post-multiplier [I 0; +Sigma+ Phi, I]: leaves 2 Sigma Sigma+ Phi in the last block row
    o.nonzero(zero_test(Sig * Sigp * Phi + Sig * (Sigp * Phi), red.RULES_PENROSE), "printed +Sigma+ Phi")
    for F in instances():
        o.require(F.check_S11_elimination(), f"M1 columns [{F.name}]")
        if F.condition1:
            o.require(
                F.check_cond2_identity(), f"rank LHS(4.48)(s) = p~ + rank Sigma + rank[sI - F22; G2](s) [{F.name}]"
            )
            o.require(F.condition2[0] == F.detectable[0], f"(4.48) <=> detectable [{F.name}]")
    o.require({F.detectable[0] for F in instances() if F.condition1} == {True, False}, "both outcomes")
    return make_step(
        id="ch4.thm3",
        chapter=CH,
        labels="Theorem 3, (4.48)",
        title="(4.48) <=> (F22, G2) detectable",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Symbolic block identities as in ch6.cond2_equiv (same skeleton with R = [C A, C D; C, 0]); exact rank "
            "functions: rank LHS(4.48)(s) = p~ + rank Sigma + rank[sI - F22; G2](s) for all s on every instance "
            "with (4.45); " + _summary() + "."
        ),
        correction=(
            "(4.48) holds for all Re(s) >= 0 iff (F22, G2) is detectable, given (4.45) (needed for the zero "
            "block: [L2 Abar, L2 D] Sigma+ Sigma = [L2 Abar, L2 D]); the last post-multiplier is [I 0; "
            "-Sigma+ [C A M2; C M2], I] (printed +); the M1 columns are eliminated via L1 = G C (adding p~), "
            "and the conclusion is LHS = p~ + rank[sI_(p-p~) - F22; G2] + rank Sigma = p + rank Sigma."
        ),
        related=("ch4.cond_4_48",),
    )


def _uio(seed, n_, q_, m_, r_):
    """L = I_n, L2 = L (no sliding, p~ = 0), D of full column rank q, known-input dimension m."""
    R = rng(seed)
    A, D = rand_mat(R, n_, n_), rand_rank(R, n_, q_, q_)
    C = Matrix.hstack(sp.eye(r_), zeros(r_, n_ - r_))
    F = family(A, D, C, zeros(0, r_), sp.eye(n_), f"UIO seed {seed}, (n,q,m,r)=({n_},{q_},{m_},{r_})")
    F.data["m"] = m_
    return F


@cache
def uio_instances():
    bad = family(
        Matrix([[-1, 2, 0], [1, -3, 0], [0, 1, 2]]),
        Matrix([[0], [0], [1]]),
        Matrix([[1, 0, 0], [0, 1, 0]]),
        zeros(0, 2),
        sp.eye(3),
        "UIO constructed: C D = 0",
    )
    bad.data["m"] = 1
    return (
        _uio(0, 3, 1, 1, 2),
        _uio(1, 3, 1, 2, 2),
        _uio(0, 3, 2, 1, 2),
        _uio(0, 3, 2, 1, 3),
        _uio(2, 4, 2, 1, 3),
        bad,
    )


def reduction_4_51():
    """(4.51): Theorem 2 with L = L2 = I_n: matching condition (the derivation step ``ch4.reduction_4_51``)."""
    o = Outcome()
    for F in uio_instances():
        D, C = F.data["D"], F.data["C"]
        o.require(F.condition1 == ((C * D).rank() == D.rank()), f"(4.45) <=> rank CD = rank D [{F.name}]")
    o.require({F.condition1 for F in uio_instances()} == {True, False}, "both outcomes")
    return make_step(
        id="ch4.reduction_4_51",
        chapter=CH,
        labels="(4.51)",
        title="Theorem 2 with L = L2 = I_n: matching condition",
        expected="verified as printed",
        outcome=o,
        detail=(
            "With L = L2 = I_n the I rows eliminate the A-columns: LHS(4.45) = n + rank D, RHS = n + rank CD; exact on "
            "instances: " + "; ".join(f"[{F.name}] (4.45)={F.condition1}" for F in uio_instances()) + "."
        ),
        related=("ch4.reduction_4_51",),
    )


def reduction_4_52():
    """(4.52): Theorem 3 with L = L2 = I_n: UIO observability (the derivation step ``ch4.reduction_4_52``)."""
    o = Outcome()
    cex = None
    for F in uio_instances():
        A, D, C = F.data["A"], F.data["D"], F.data["C"]
        n_, q_ = A.rows, D.cols
        pencil = Matrix.vstack(Matrix.hstack(s * sp.eye(n_) - A, D), Matrix.hstack(C, zeros(C.rows, q_)))
        o.require(
            rank_function(F.cond2_lhs()) == rank_function(pencil), f"LHS(4.48) = rank[sI - A, D; C, 0] [{F.name}]"
        )
        o.require(F.cond1_rhs().rank() == n_ + (C * D).rank(), f"RHS(4.48) = n + rank CD [{F.name}]")
        if F.condition1:
            good = rank_holds_closed_rhp(pencil, n_ + q_)[0]
            o.require(F.condition2[0] == good, f"(4.48) <=> (4.52 with n + q) [{F.name}]")
            if F.data["m"] != q_ and good and cex is None:
                cex = F
    o.require(cex is not None, "an instance where n + q holds and n + m fails")
    F = cex
    return make_step(
        id="ch4.reduction_4_52",
        chapter=CH,
        labels="(4.52)",
        title="Theorem 3 with L = L2 = I_n: UIO observability",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Exact rank functions: with L2 = I the row [C A, C D] = C [A, D] - ... is removed by s[C 0] - C[sI - A, -D] "
            "so rank LHS(4.48)(s) = rank[sI - A, D; C, 0](s) for all s; RHS(4.48) = n + rank CD = n + q under (4.51) "
            "with D of full column rank."
        ),
        correction="(4.52): Rank[sI_n - A, D; C, 0] = n + q (q = number of unknown inputs, D in R^(n x q)), not n + m.",
        counterexample=(
            f"[{F.name}] A={mlist(F.data['A'])}, D={mlist(F.data['D'])}, C={mlist(F.data['C'])}, m={F.data['m']}: "
            f"the rank is n + q = {F.L.cols + F.data['D'].cols} on Re s >= 0 (Theorem 3 holds) but n + m = "
            f"{F.L.cols + F.data['m']}."
        ),
        related=("ch4.reduction_4_52",),
    )


def steps():
    return [eq_4_24_to_4_44(), theorem2(), theorem3(), reduction_4_51(), reduction_4_52()]
