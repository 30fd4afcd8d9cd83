"""Chapter 3, Theorem 2 and its proof (3.24)-(3.62), and the numerical example of Section 3.4.

Standing data: E = [E~ 0], A = [A~ 0], A_d = [A~_d F~], C = [C~ 0], L = [L~ 0] (n x 2n, r x 2n,
p x 2n), I_u = [I_n 0], Ebar = E - I_u, A = (E - Ebar) A_u, L = [L1; L2] with L1 = G C,
Sigma of (3.40a) in R^{(n+3r) x 6n}.
"""

from __future__ import annotations

from functools import cache

import sympy as sp
from sympy import Identity, Matrix, MatrixSymbol, Rational, ZeroMatrix, zeros

from . import _reductions as red
from ._core import (
    Outcome,
    Rule,
    bmul,
    grid_shape_errors,
    grid_zero_test,
    make_step,
    mlist,
    rand_full_row_rank,
    rand_mat,
    rand_rank,
    rank_function,
    rng,
    s,
    zero_test,
)
from ._reductions import Family

__all__ = [
    "family",
    "random_family",
    "example_family",
    "instances",
    "tilde_cond1",
    "eq_3_26_to_3_30",
    "eq_3_31_to_3_40",
    "equiv_3_24_3_41",
    "eq_3_43_to_3_50",
    "equiv_3_25_3_51",
    "eq_3_55_to_3_62",
    "example",
    "steps",
]


CH = "ch3"
n, r, p, rt = sp.symbols("n r p rt", positive=True, integer=True)
W2 = 2 * n
Z0 = ZeroMatrix


def _lift(M):
    """[M 0]: the 2n-column form of an n-column matrix."""
    return Matrix.hstack(M, zeros(M.rows, M.cols))


def family(Et, At, Adt, Ft, Ct, G_, L2t, W_, name):
    """Exact instance from the tilde matrices; A_u = [A~ 0; W] with an arbitrary W (bottom rows)."""
    n_ = Et.rows
    E_, C_, L2_ = _lift(Et), _lift(Ct), _lift(L2t)
    Iu = Matrix.hstack(sp.eye(n_), zeros(n_, n_))
    Ebar = E_ - Iu
    Au = Matrix.vstack(_lift(At), W_)
    Ad = Matrix.hstack(Adt, Ft)
    Z = lambda a: zeros(a.rows, 2 * n_)  # noqa: E731
    R = [[C_ * Au, Z(C_), C_], [C_, Z(C_), Z(C_)], [Ebar * Au, -Ad, E_], [Z(C_), C_, Z(C_)]]
    return Family(
        name,
        G_ * C_,
        L2_,
        R,
        [L2_ * Au, Z(L2_), L2_],
        dict(Et=Et, At=At, Adt=Adt, Ft=Ft, Ct=Ct, L1t=G_ * Ct, L2t=L2t, Au=Au, G=G_),
    )


def random_family(seed, n_, qE, r_, p_, rt_, undelayed=0):
    """Seeded instance; rank E~ = qE; the last ``undelayed`` rows of A~_d and F~ are zero (states the
    delay does not act on, as in the example of Section 3.4), which makes Condition 1 attainable."""
    R = rng(seed)
    Et = sp.eye(n_) if qE == n_ and undelayed else rand_rank(R, n_, n_, qE)
    At, Adt, Ft = rand_mat(R, n_, n_), rand_mat(R, n_, n_), rand_mat(R, n_, n_)
    if undelayed:
        Adt[n_ - undelayed :, :] = zeros(undelayed, n_)
        Ft[n_ - undelayed :, :] = zeros(undelayed, n_)
    Ct = rand_full_row_rank(R, r_, n_)
    G_ = rand_full_row_rank(R, rt_, r_) if rt_ else zeros(0, r_)
    while True:
        L2t = rand_mat(R, p_ - rt_, n_)
        if Matrix.vstack(Ct, L2t).rank() == r_ + p_ - rt_:
            break
    return family(
        Et,
        At,
        Adt,
        Ft,
        Ct,
        G_,
        L2t,
        rand_mat(R, n_, 2 * n_),
        f"seed {seed}, (n,rank E~,r,p,r~)=({n_},{qE},{r_},{p_},{rt_})"
        + (f", {undelayed} undelayed rows" if undelayed else ""),
    )


def example_family():
    """Section 3.4: E~ = I, A~ = [-2 3; 1/2 -4], A~_d = [1 -1/2; 0 0], F~ = [2 1; 0 0], C~ = [1 0], L~ = [1 0; 1 1]."""
    h = Rational(1, 2)
    return family(
        sp.eye(2),
        Matrix([[-2, 3], [h, -4]]),
        Matrix([[1, -h], [0, 0]]),
        Matrix([[2, 1], [0, 0]]),
        Matrix([[1, 0]]),
        Matrix([[1]]),
        Matrix([[1, 1]]),
        zeros(2, 4),
        "Section 3.4 example",
    )


@cache
def instances():
    return (
        random_family(0, 2, 2, 1, 2, 1, 1),
        random_family(2, 2, 2, 1, 2, 1, 1),
        random_family(0, 3, 2, 2, 2, 1, 1),
        random_family(3, 3, 2, 2, 2, 1, 1),
        random_family(5, 3, 2, 1, 2, 0, 2),
        random_family(0, 3, 2, 1, 2, 0, 2),
        random_family(0, 2, 2, 1, 2, 1),
        random_family(0, 2, 0, 1, 1, 0),
        random_family(0, 3, 3, 2, 2, 1),
        example_family(),
    )


def tilde_cond1(F: Family):
    """Both sides of (3.24) from the tilde matrices."""
    d = F.data
    Et, At, Adt, Ft, Ct, L2t = d["Et"], d["At"], d["Adt"], d["Ft"], d["Ct"], d["L2t"]
    n_, z = Et.rows, lambda a: zeros(a.rows, Et.rows)
    rows = [
        [Ct * At, z(Ct), z(Ct), Ct],
        [Ct, z(Ct), z(Ct), z(Ct)],
        [(Et - sp.eye(n_)) * At, -Adt, -Ft, Et],
        [z(Ct), Ct, z(Ct), z(Ct)],
    ]
    l2a, l2 = [L2t * At, z(L2t), z(L2t), L2t], [L2t, z(L2t), z(L2t), z(L2t)]
    lhs = Matrix.vstack(*[Matrix.hstack(*x) for x in rows + [l2a, l2]])
    rhs = Matrix.vstack(*[Matrix.hstack(*x) for x in rows + [l2]])
    lhs2 = Matrix.vstack(Matrix.hstack(s * L2t - L2t * At, z(L2t), z(L2t), -L2t), *[Matrix.hstack(*x) for x in rows])
    return lhs, rhs, lhs2


def _summary():
    return "; ".join(f"[{F.name}] C1={F.condition1} det={F.detectable[0]}" for F in instances())


def eq_3_26_to_3_30():
    """(3.26)-(3.30): A = (E - Ebar) A_u, (3.27) and post-multiplication by S (the derivation step
    ``ch3.eq_3_26_3_30``)."""
    o = Outcome()
    E, Ebar, Iu = MatrixSymbol("E", n, W2), MatrixSymbol("Ebar", n, W2), MatrixSymbol("I_u", n, W2)
    Au, A, C, L = (
        MatrixSymbol("Au", W2, W2),
        MatrixSymbol("A", n, W2),
        MatrixSymbol("C", r, W2),
        MatrixSymbol("L", p, W2),
    )
    N, M, T, J, P = (
        MatrixSymbol("N", p, p),
        MatrixSymbol("M", p, r),
        MatrixSymbol("T", p, r),
        MatrixSymbol("J", p, r),
        MatrixSymbol("P", p, n),
    )
    rules = [
        Rule.of("(3.19): P E = L - M C", P * E, L - M * C),
        Rule.of("(3.26): A = (E - Ebar) Au", A, (E - Ebar) * Au),
        Rule.of("T = J - N M", J, T + N * M),
    ]
    rhs27 = L * Au - M * C * Au - T * C - P * Ebar * Au
    o.zero(zero_test((N * P * E + J * C - P * A) - (N * L - rhs27), rules), "(3.27)")
    o.zero(zero_test(E - (E - Iu) - Iu), "E - Ebar = I_u")
    o.zero(red.symbolic_right_inverse(), "S = [L+ I-L+L] full row rank")
    for F in instances():
        n_ = F.data["Et"].rows
        Iu_ = Matrix.hstack(sp.eye(n_), zeros(n_, n_))
        o.require(Iu_ * F.data["Au"] == _lift(F.data["At"]), f"(E - Ebar) Au = A [{F.name}]")
    return make_step(
        id="ch3.eq_3_26_3_30",
        chapter=CH,
        labels="(3.26)-(3.30)",
        title="A = (E - Ebar) A_u, (3.27) and post-multiplication by S",
        expected="verified as printed",
        outcome=o,
        detail=(
            "Ebar = E - I_u so E - Ebar = I_u and A = I_u A_u for A_u = [A~ 0; W] with any W (exact, all instances: "
            "the bottom rows of A_u never enter, every product is [X~ 0] A_u). Substituting (3.19), (3.26) into "
            "(3.16) gives (3.27) with T = J - N M (zero test); S = [L+ I - L+L] has the right inverse [L; I - L+L], "
            "and L S1 = I, L S2 = 0 give (3.29), (3.30) exactly as in ch6.eq_6_26_6_29."
        ),
    )


def eq_3_31_to_3_40():
    """(3.31)-(3.40): augmented equations [M_i T_i P_i J_di] Sigma = Psi_i (the derivation step
    ``ch3.eq_3_31_3_40``)."""
    o = Outcome()
    C, Au, S2 = MatrixSymbol("C", r, W2), MatrixSymbol("Au", W2, W2), MatrixSymbol("S2", W2, W2)
    Ebar, Ad, E = MatrixSymbol("Ebar", n, W2), MatrixSymbol("Ad", n, W2), MatrixSymbol("E", n, W2)
    G, L1 = MatrixSymbol("G", rt, r), MatrixSymbol("L1", rt, W2)
    M1, T1, P1, Jd1 = (
        MatrixSymbol("M1", rt, r),
        MatrixSymbol("T1", rt, r),
        MatrixSymbol("P1", rt, n),
        MatrixSymbol("Jd1", rt, r),
    )
    sig = [
        [C * Au * S2, Z0(r, W2), C],
        [C * S2, Z0(r, W2), Z0(r, W2)],
        [Ebar * Au * S2, -Ad, E],
        [Z0(r, W2), C, Z0(r, W2)],
    ]
    o.require(not grid_shape_errors(sig), "Sigma blocks consistent")
    o.require(
        sum(b[0].shape[0] for b in sig) == n + 3 * r and sum(b.shape[1] for b in sig[0]) == 6 * n,
        "Sigma is (n+3r) x 6n",
    )
    got = bmul([[M1, T1, P1, Jd1]], sig)[0]
    want = [M1 * C * Au * S2 + T1 * C * S2 + P1 * Ebar * Au * S2, -P1 * Ad + Jd1 * C, M1 * C + P1 * E]
    o.zero(grid_zero_test([[g - w for g, w in zip(got, want)]]), "(3.38) = (3.31), (3.36), (3.34)")
    sol = bmul([[G, Z0(rt, r), Z0(rt, n), Z0(rt, r)]], sig)[0]
    o.zero(
        grid_zero_test([[sol[0] - L1 * Au * S2, sol[1], sol[2] - L1]], [Rule.of("L1 = G C", G * C, L1)]),
        "[G 0 0 0] Sigma = Psi1",
    )
    for F in instances():
        o.require(F.Sigma.shape == (F.data["Et"].rows + 3 * F.data["Ct"].rows, 6 * F.data["Et"].rows), "exact shape")
    return make_step(
        id="ch3.eq_3_31_3_40",
        chapter=CH,
        labels="(3.31)-(3.40)",
        title="augmented equations [M_i T_i P_i J_di] Sigma = Psi_i",
        expected="verified as printed",
        outcome=o,
        detail=(
            "Block product with symbolic shapes: [M1 T1 P1 Jd1] Sigma = [(3.31) LHS, Jd1 C - P1 Ad, M1 C + P1 E], "
            "i.e. (3.31), (3.36), (3.34); Sigma is (n+3r) x 6n as printed in (3.40a) (symbolic and on all "
            "instances); [G 0 0 0] Sigma = Psi1 by L1 = G C, so (3.38) is always solvable."
        ),
    )


def equiv_3_24_3_41():
    """(3.24), (3.41), (3.42), NOTE: Condition 1 <=> (3.41) <=> (3.42) (the derivation step ``ch3.equiv_3_24_3_41``)."""
    o = Outcome()
    o.zero(red.symbolic_right_inverse(), "post-multiplier full row rank")
    o.zero(red.symbolic_G_row(), "S11 columns removed by G")
    for F in instances():
        o.require(F.check_cond1_accounting(), f"rank LHS(3.42) = p + rank[Sigma;Psi2], RHS = p + rank Sigma [{F.name}]")
        o.require(F.condition1 == F.solvable, f"(3.42) <=> (3.41) [{F.name}]")
        lhs, rhs, _ = tilde_cond1(F)
        o.require(
            lhs.rank() == F.cond1_lhs().rank() and rhs.rank() == F.cond1_rhs().rank(),
            f"(3.24) sides = (3.42) sides [{F.name}]",
        )
    o.require({F.condition1 for F in instances()} == {True, False}, "both outcomes")
    return make_step(
        id="ch3.equiv_3_24_3_41",
        chapter=CH,
        labels="(3.24), (3.41), (3.42), NOTE",
        title="Condition 1 <=> (3.41) <=> (3.42)",
        expected="verified as printed",
        outcome=o,
        detail=(
            "NOTE: the post-multiplier blkdiag([S1 S2], I, I) has a right inverse; the product has the row "
            "[L2 S1, 0, 0, 0] = [0 I 0 0 0] (removing the S12 columns) and, which the NOTE does not say, the S11 "
            "columns are removed by G (C S11, C S12, C S2) = (I, 0, 0) because L1 = G C; hence rank LHS(3.42) = "
            "p + rank[Sigma; Psi2] and rank RHS(3.42) = p + rank Sigma. Substituting the standing data, (3.42) and "
            "(3.24) have equal ranks side by side (they differ by zero columns; exact, all instances). "
            f"Instances: {_summary()}."
        ),
        related=("ch3.equiv_3_24_3_41", "ch3.cond_3_24"),
    )


def eq_3_43_to_3_50():
    """(3.43)-(3.50): blocks N_ij and N22 = N'22 - Z2 N''22 (the derivation step ``ch3.eq_3_43_3_50``)."""
    o = Outcome()
    o.zero(red.symbolic_general_solution(True), "(3.48) solves (3.39) under (3.24)")
    o.nonzero(red.symbolic_general_solution(False), "(3.48) needs (3.24)")
    o.zero(red.symbolic_N22_substitution(), "(3.49)")
    for F in instances():
        o.require(F.S11.cols == F.rt and F.S12.cols == F.L2.rows, "S11 2n x r~, S12 2n x (p - r~)")
    return make_step(
        id="ch3.eq_3_43_3_50",
        chapter=CH,
        labels="(3.43)-(3.50)",
        title="blocks N_ij and N22 = N'22 - Z2 N''22",
        expected="verified after correction",
        outcome=o,
        detail=(
            "(3.44)-(3.47) are the (i,j) blocks of (3.29) (block product as in ch6.eq_6_30_6_41, the J_di column "
            "multiplying 0); (3.48) solves (3.39) by Penrose and Condition 1 (zero test; without it the residual "
            "Psi2 Sigma+ Sigma - Psi2 stays); (3.49)-(3.50) by substitution. Z2 in R^((p-r~) x (n+3r)) and "
            "I_(n+3r) are consistent."
        ),
        correction="(3.43): S1 = [S11 S12] (printed S22).",
    )


def equiv_3_25_3_51():
    """(3.25), (3.51)-(3.54): Condition 2 <=> (N'22, N''22) detectable (the derivation step ``ch3.equiv_3_25_3_51``)."""
    o = Outcome()
    o.zero(red.symbolic_srow_times_T(), "[sL2 - L2Au, 0, -L2] T")
    o.zero(red.symbolic_G_row(), "S11 columns")
    o.zero(red.symbolic_left_inverse_Q(), "Q full column rank")
    o.zero(red.symbolic_Q_X_U(True), "Q X U under Condition 1")
    o.nonzero(red.symbolic_Q_X_U(False), "needs Condition 1")
    L2AuS12 = MatrixSymbol("L2AuS12", p - rt, p - rt)
    Psi2, Phi, Sig = (
        MatrixSymbol("Psi2", p - rt, 6 * n),
        MatrixSymbol("Phi", n + 3 * r, p - rt),
        MatrixSymbol("Sigma", n + 3 * r, 6 * n),
    )
    errs = grid_shape_errors([[s * Identity(p) - L2AuS12, -Psi2], [Phi, Sig]])
    o.require(errs, "printed I_p non-conformable")
    needs_c1 = None
    for F in instances():
        o.require(F.check_S11_elimination(), f"S11 elimination [{F.name}]")
        _, _, lhs2 = tilde_cond1(F)
        o.require(rank_function(lhs2) == rank_function(F.cond2_lhs()), f"(3.25) = (3.52) as rank functions [{F.name}]")
        if F.condition1:
            o.require(F.check_cond2_identity(), f"(3.54) corrected as rank functions [{F.name}]")
            o.require(F.condition2[0] == F.detectable[0], f"(3.52) <=> (3.51) [{F.name}]")
        elif F.condition2[0] != F.detectable[0] and needs_c1 is None:
            needs_c1 = F
    o.require(
        {F.detectable[0] for F in instances() if F.condition1} == {True, False}, "both outcomes under Condition 1"
    )
    cx = (
        f"[{needs_c1.name}] C~={mlist(needs_c1.data['Ct'])}, A~={mlist(needs_c1.data['At'])}, "
        f"E~={mlist(needs_c1.data['Et'])}, A~_d={mlist(needs_c1.data['Adt'])}, F~={mlist(needs_c1.data['Ft'])}, "
        f"L~2={mlist(needs_c1.data['L2t'])}: (3.24) fails, (3.25) {needs_c1.condition2[0]}, (3.51) "
        f"{needs_c1.detectable[0]}."
        if needs_c1
        else None
    )
    return make_step(
        id="ch3.equiv_3_25_3_51",
        chapter=CH,
        labels="(3.25), (3.51)-(3.54)",
        title="Condition 2 <=> (N'22, N''22) detectable",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Zero tests as in ch6.cond2_equiv (post-multiplied s-row [-L2AuS11, sI - L2AuS12, -Psi2]; G-row; "
            "left inverse of Q; Q X U needs Condition 1). Printed (3.54) second line: "
            + "; ".join(errs[:2])
            + ". Exact rank functions: (3.25) and (3.52) have equal rank for every s (they differ by zero "
            "columns); rank LHS(3.52)(s) = r~ + rank Sigma + rank[sI - N'22; N''22](s) for every s on each "
            f"instance with Condition 1; RHS = p + rank Sigma (3.53). Instances: {_summary()}."
        ),
        correction=(
            "(3.51): rank[sI_(p-r~) - N'22; N''22] = p - r~ (N'22 is (p-r~) x (p-r~)); (3.54): after "
            "post-multiplication the LHS is [-L2AuS11, sI_(p-r~) - L2AuS12, -Psi2; Phi1, Phi, Sigma]; its S11 "
            "columns are eliminated with G (G C S11 = I, G C S12 = 0, G C S2 = 0), contributing r~ to the "
            "rank, and the zero block after pre-multiplication requires Condition 1 (Psi2 Sigma+ Sigma = Psi2); "
            "all I_p in (3.54) are I_(p-r~). Then LHS(3.52) = r~ + rank[sI - N'22; N''22] + rank Sigma and "
            "(3.52) <=> (3.51) given (3.24)."
        ),
        counterexample=("Without Condition 1: " + cx) if cx else None,
        related=("ch3.equiv_3_25_3_51", "ch3.cond_3_25"),
    )


def eq_3_55_to_3_62():
    """(3.55)-(3.62): F_ij, G_j and N_ij = F_ij - Z_i G_j (the derivation step ``ch3.eq_3_55_3_62``)."""
    o = Outcome()
    for F in instances():
        F22 = F.top[0] * F.S12 - F.Psi2 * F.Sigma_pinv * F.Phi
        o.require(F22 == F.F22 and F.G2 == (sp.eye(F.Sigma.rows) - F.Sigma * F.Sigma_pinv) * F.Phi, "F22, G2")
    o.zero(red.symbolic_general_solution(True), "(3.55) analogue")
    return make_step(
        id="ch3.eq_3_55_3_62",
        chapter=CH,
        labels="(3.55)-(3.62)",
        title="F_ij, G_j and N_ij = F_ij - Z_i G_j",
        expected="verified as printed",
        outcome=o,
        detail=(
            "(3.55) solves (3.38) (Psi1 in the row space of Sigma since L1 = G C); (3.56)-(3.62) follow by the "
            "substitution of ch3.eq_3_43_3_50; F22 of (3.62b) equals N'22 and G2 of (3.60) equals N''22 exactly "
            "on all instances."
        ),
    )


def example():
    """Section 3.4, (3.16)-(3.19): numerical example: P, F22, G2, F21, G1 (the derivation step ``ch3.example_P``)."""
    o = Outcome()
    F = example_family()
    d = F.data
    Pp, M, N, J, H = (
        Matrix([[1, 1], [0, 0]]),
        Matrix([1, 1]),
        Matrix([[0, 0], [Rational(9, 2), -4]]),
        Matrix([0, Rational(1, 2)]),
        Matrix([0, 1]),
    )
    Et, Ct, Lt = d["Et"], d["Ct"], Matrix.vstack(d["L1t"], d["L2t"])
    B = Matrix([1, 1])
    res_printed = Pp * Et + M * Ct - Lt
    Pc = Lt - M * Ct
    o.require(res_printed != zeros(2, 2), "printed P violates (3.19)")
    o.require(Pc == Matrix([[0, 0], [0, 1]]) and Pc.rank() == 1, "corrected P")
    o.require(N * Pc * Et + J * Ct - Pc * d["At"] == zeros(2, 2), "(3.16) with corrected P")
    o.require(Pc * Matrix.hstack(d["Adt"], d["Ft"]) == zeros(2, 4), "(3.17) with J_d = 0")
    o.require(Pc * B == H, "(3.18) H = P B")
    o.require(F.F22 == Matrix([[-4]]) and F.G2.is_zero_matrix and F.G2.rows == 5, "F22 = -4, G2 = 0 (5 x 1)")
    F21 = F.top[0] * F.S11 - F.Psi2 * F.Sigma_pinv * F.Phi1
    G1 = (sp.eye(F.Sigma.rows) - F.Sigma * F.Sigma_pinv) * F.Phi1
    o.require(F21 == Matrix([[Rational(9, 2)]]), "F21 = 4.5")
    o.require(G1 == Matrix([0, 1, 0, 0, 0]), "G1 = [0 1 0 0 0]^T")
    o.require(F.condition1 and F.detectable[0], "Conditions hold")
    return make_step(
        id="ch3.example_P",
        chapter=CH,
        labels="Section 3.4, (3.16)-(3.19)",
        title="numerical example: P, F22, G2, F21, G1",
        expected="fails",
        outcome=o,
        detail=(
            f"Exact: (3.24) holds, (F22, G2) detectable; F22={mlist(F.F22)}, G2={mlist(F.G2.T)}^T, "
            f"F21={mlist(F21)}, G1={mlist(G1.T)}^T as printed. But the printed P=[[1,1],[0,0]] with M=[1,1]^T "
            f"gives P E + M C - L = {mlist(res_printed)} != 0, violating (3.19)."
        ),
        correction=(
            "P = L~ - M C~ = [[0,0],[0,1]] (E~ = I); with it (3.16), (3.17) (J_d = 0), (3.18) (H = [0 1]^T as "
            "printed) hold exactly with the printed N, J, M. This P has rank 1, so the standing assumption "
            "'P in R^(p x n) of full row rank' is not met by the thesis's own example (it is not used "
            "by the derivation)."
        ),
        counterexample="P=[[1,1],[0,0]], M=[[1],[1]], C~=[[1,0]], L~=[[1,0],[1,1]]: P + M C~ - L~ = "
        + mlist(res_printed),
        related=("ch3.P",),
    )


def steps():
    return [
        eq_3_26_to_3_30(),
        eq_3_31_to_3_40(),
        equiv_3_24_3_41(),
        eq_3_43_to_3_50(),
        equiv_3_25_3_51(),
        eq_3_55_to_3_62(),
        example(),
    ]
