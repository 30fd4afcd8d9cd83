"""Chapter 6, Theorem 2 and its proof (6.23)-(6.57): the descriptor-system observer.

Standing data: E in R^{n x (n+q)} of full row rank, A = E A_u, C in R^{r x (n+q)} of full row
rank, L = [L1; L2] in R^{p x (n+q)} of full row rank with L1 = G C (r~ rows),
S = [S1 S2] = [L^+  I - L^+L], S1 = [S11 S12], Sigma of (6.36a) in R^{(n+2r) x 2(n+q)}.
"""

from __future__ import annotations

from functools import cache

import sympy as sp
from sympy import Identity, Matrix, MatrixSymbol, ZeroMatrix, zeros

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
    rank_function,
    rank_holds_closed_rhp,
    rng,
    s,
    shape_errors,
    zero_test,
)
from ._reductions import Family

__all__ = [
    "family",
    "random_family",
    "counterexample_family",
    "instances",
    "printed_cond2_lhs",
    "printed_6_48_lhs",
    "eq_6_25",
    "eq_6_26_to_6_29",
    "eq_6_30_to_6_41",
    "eq_6_42_to_6_47",
    "equiv_6_23_6_48",
    "eq_6_49_to_6_51",
    "cond2_equiv",
    "cond2_printed",
    "eq_6_55_to_6_57",
    "thm2_iff",
    "steps",
]


CH = "ch6"
n, q, r, p, rt = sp.symbols("n q r p rt", positive=True, integer=True)
Nq = n + q
Au = MatrixSymbol("Au", Nq, Nq)
E = MatrixSymbol("E", n, Nq)
Ep = MatrixSymbol("E+", Nq, n)
A = MatrixSymbol("A", n, Nq)
C = MatrixSymbol("C", r, Nq)
L = MatrixSymbol("L", p, Nq)
L1, L2 = MatrixSymbol("L1", rt, Nq), MatrixSymbol("L2", p - rt, Nq)
G = MatrixSymbol("G", rt, r)
S1, S2 = MatrixSymbol("S1", Nq, p), MatrixSymbol("S2", Nq, Nq)
S11, S12 = MatrixSymbol("S11", Nq, rt), MatrixSymbol("S12", Nq, p - rt)
N_ = MatrixSymbol("N", p, p)
M_ = MatrixSymbol("M", p, r)
T_ = MatrixSymbol("T", p, r)  # T = J - N M
J_ = MatrixSymbol("J", p, r)
P_ = MatrixSymbol("P", p, n)
Sig = MatrixSymbol("Sigma", n + 2 * r, 2 * Nq)
Sigp = MatrixSymbol("Sigma+", 2 * Nq, n + 2 * r)
Psi2 = MatrixSymbol("Psi2", p - rt, 2 * Nq)
Phi = MatrixSymbol("Phi", n + 2 * r, p - rt)
N22p = MatrixSymbol("N'22", p - rt, p - rt)
Z0 = lambda a, b: ZeroMatrix(a, b)  # noqa: E731


# ----------------------------------------------------------------------------------------
# exact instances
# ----------------------------------------------------------------------------------------
def family(E_, Au_, C_, G_, L2_, name):
    Nn = E_.cols
    return Family(
        name,
        G_ * C_,
        L2_,
        [[C_ * Au_, C_], [C_, zeros(C_.rows, Nn)], [zeros(E_.rows, Nn), E_]],
        [L2_ * Au_, L2_],
        dict(E=E_, Au=Au_, C=C_, G=G_),
    )


def random_family(seed, n_, q_, r_, p_, rt_, e_form=False):
    """Seeded exact instance; e_form=True uses E = [I_n 0] (the form (6.2))."""
    R = rng(seed)
    Nn = n_ + q_
    E_ = Matrix.hstack(sp.eye(n_), zeros(n_, q_)) if e_form else rand_full_row_rank(R, n_, Nn)
    Au_ = rand_mat(R, Nn, Nn)
    C_ = rand_full_row_rank(R, r_, Nn)
    G_ = rand_full_row_rank(R, rt_, r_) if rt_ else zeros(0, r_)
    while True:
        L2_ = rand_mat(R, p_ - rt_, Nn)
        if Matrix.vstack(C_, L2_).rank() == r_ + p_ - rt_:
            break
    return family(
        E_, Au_, C_, G_, L2_, f"seed {seed}, (n,q,r,p,r~)=({n_},{q_},{r_},{p_},{rt_})" + (", E=[I 0]" if e_form else "")
    )


def counterexample_family():
    """The smallest system where (6.23) and the printed (6.24) hold but N22 cannot be Hurwitz:
    n=q=1, E=[1 0], A=[1 0] (w' = w), C=[0 1] (y = d), L=[1 0] (z = w), r~=0."""
    return family(
        Matrix([[1, 0]]),
        Matrix([[1, 0], [0, 0]]),
        Matrix([[0, 1]]),
        zeros(0, 1),
        Matrix([[1, 0]]),
        "counterexample n=q=r=p=1, r~=0",
    )


@cache
def instances():
    fams = [
        random_family(0, 3, 1, 2, 2, 1),
        random_family(1, 3, 1, 2, 2, 1),
        random_family(2, 3, 1, 2, 2, 1),
        random_family(0, 2, 1, 2, 2, 1),
        random_family(0, 3, 1, 3, 2, 1),
        random_family(0, 2, 1, 1, 1, 0),
        random_family(0, 2, 2, 2, 2, 1),
        random_family(0, 3, 2, 2, 3, 1),
        random_family(1, 3, 1, 1, 2, 0),
        random_family(3, 3, 1, 2, 2, 1, e_form=True),
        counterexample_family(),
    ]
    return tuple(fams)


def printed_cond2_lhs(F: Family):
    """LHS of (6.24) as printed: the corrected matrix plus the row [L2 0]."""
    return Matrix.vstack(F.cond2_lhs(), Matrix.hstack(F.L2, zeros(F.L2.rows, F.L2.cols)))


def printed_6_48_lhs(F: Family):
    return Matrix.vstack(F.Psi2, F.Sigma, Matrix.hstack(F.L2, zeros(F.L2.rows, F.L2.cols)))


def _mats(F: Family) -> str:
    d = F.data
    return f"E={mlist(d['E'])}, A_u={mlist(d['Au'])}, C={mlist(d['C'])}, L1={mlist(F.L1)}, L2={mlist(F.L2)}"


def _summary(fams):
    return "; ".join(f"[{F.name}] C1={F.condition1} det={F.detectable[0]}" for F in fams)


# ----------------------------------------------------------------------------------------
# steps
# ----------------------------------------------------------------------------------------
def eq_6_25():
    """(6.25): A = E A_u exists (the derivation step ``ch6.Au``)."""
    o = Outcome()
    o.zero(zero_test(E * (Ep * A) - A, [Rule.of("E E+ = I (E full row rank)", E * Ep, Identity(n))]), "E (E+ A) = A")
    for F in instances()[:3]:
        E_, A_ = F.data["E"], F.data["E"] * F.data["Au"]
        o.require(E_ * (E_.pinv() * A_) == A_, "exact E E+ A = A")
    return make_step(
        id="ch6.Au",
        chapter=CH,
        labels="(6.25)",
        title="A = E A_u exists",
        expected="verified as printed",
        outcome=o,
        detail=(
            "A_u = E^+ A solves E A_u = A because E E^+ = I_n for E of full row rank (zero test; "
            "exact check with Matrix.pinv on three instances). A_u is not unique (add (I - E^+E)W)."
        ),
    )


def eq_6_26_to_6_29():
    """(6.26)-(6.29): N L = L A_u - [M T][C A_u; C] and its post-multiplication by S (the derivation step
    ``ch6.eq_6_26_6_29``)."""
    o = Outcome()
    rules = [
        Rule.of("(6.18): P E = L - M C", P_ * E, L - M_ * C),
        Rule.of("(6.25): A = E Au", A, E * Au),
        Rule.of("T = J - N M", J_, T_ + N_ * M_),
    ]
    o.zero(zero_test((N_ * P_ * E + J_ * C - P_ * A) - (N_ * L - (L * Au - M_ * C * Au - T_ * C)), rules), "(6.26)")
    rhs26 = L * Au - M_ * C * Au - T_ * C
    lp = [Rule.of("L L+ = I (L full row rank)", L * S1, Identity(p)), Rule.of("L (I - L+L) = 0", L * S2, Z0(p, Nq))]
    o.zero(zero_test((N_ * L - rhs26) * S1 - (N_ - rhs26 * S1), lp), "(6.28)")
    o.zero(zero_test((N_ * L - rhs26) * S2 + rhs26 * S2, lp), "(6.29)")
    o.zero(red.symbolic_right_inverse(), "S = [L+ I-L+L] has right inverse [L; I-L+L]")
    return make_step(
        id="ch6.eq_6_26_6_29",
        chapter=CH,
        labels="(6.26)-(6.29)",
        title="N L = L A_u - [M T][C A_u; C] and its post-multiplication by S",
        expected="verified as printed",
        outcome=o,
        detail=(
            "Substituting (6.18), (6.25) into (6.16) gives (6.26) with T = J - N M; multiplying by "
            "S1 = L+ and S2 = I - L+L gives (6.28), (6.29); S has the right inverse [L; I - L+L], so "
            "(6.26) <=> (6.28) & (6.29)."
        ),
    )


def eq_6_30_to_6_41():
    """(6.30)-(6.41): augmented equations [M_i T_i P_i] Sigma = Psi_i and the blocks N_ij (the derivation step
    ``ch6.eq_6_30_6_41``)."""
    o = Outcome()
    M1 = MatrixSymbol("M1", rt, r)
    T1, P1 = MatrixSymbol("T1", rt, r), MatrixSymbol("P1", rt, n)
    sig = [[C * Au * S2, C], [C * S2, Z0(r, Nq)], [Z0(n, Nq), E]]
    o.require(not grid_shape_errors(sig), "Sigma (6.36a) is (n+2r) x 2(n+q)")
    got = bmul([[M1, T1, P1]], sig)
    want = [[M1 * C * Au * S2 + T1 * C * S2, M1 * C + P1 * E]]
    o.zero(grid_zero_test([[g - w for g, w in zip(got[0], want[0])]]), "(6.34) = (6.30) & (6.32)")
    # (6.34) always solvable: [G 0 0] Sigma = Psi1 because L1 = G C
    sol = bmul([[G, Z0(rt, r), Z0(rt, n)]], sig)
    o.zero(
        grid_zero_test([[sol[0][0] - L1 * Au * S2, sol[0][1] - L1]], [Rule.of("L1 = G C", G * C, L1)]),
        "[G 0 0] Sigma = Psi1",
    )
    # (6.38)-(6.41): blocks of (6.28) by rows (L1, L2) and columns (S11, S12)
    Ms = [MatrixSymbol(f"Mi{i}", h, r) for i, h in ((1, rt), (2, p - rt))]
    Ts = [MatrixSymbol(f"Ti{i}", h, r) for i, h in ((1, rt), (2, p - rt))]
    Ps = [MatrixSymbol(f"Pi{i}", h, n) for i, h in ((1, rt), (2, p - rt))]
    Ls = [L1, L2]
    col = [[C * Au], [C], [Z0(n, Nq)]]
    for i in range(2):
        for j, Sj in enumerate((S11, S12)):
            lhs = Ls[i] * Au * Sj - bmul([[Ms[i], Ts[i], Ps[i]]], col)[0][0] * Sj
            o.zero(zero_test(lhs - (Ls[i] * Au * Sj - (Ms[i] * C * Au + Ts[i] * C) * Sj)), f"N{i + 1}{j + 1}")
    # declared shape of S12 in (6.37)
    declared = (Nq, r - rt)
    o.require(not sp.simplify(S12.shape[1] - declared[1]) == 0, "S12 width p - r~ differs from the printed r - r~")
    return make_step(
        id="ch6.eq_6_30_6_41",
        chapter=CH,
        labels="(6.30)-(6.41)",
        title="augmented equations [M_i T_i P_i] Sigma = Psi_i and the blocks N_ij",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Block products with symbolic shapes: [M1 T1 P1] Sigma reproduces (6.30) and (6.32); "
            "Sigma of (6.36a) has consistent blocks (n+2r) x 2(n+q); [G 0 0] solves (6.34) since L1 = G C; "
            "the (i,j) blocks of (6.28) with L = [L1; L2], S1 = [S11 S12] are (6.38)-(6.41)."
        ),
        correction=(
            "(6.37): S1 = [S11 S12] (printed S22) with S12 in R^((n+q) x (p - r~)), not (r - r~): S1 = L+ has "
            "p columns."
        ),
        related=("ch6.cond_6_23",),
    )


def eq_6_42_to_6_47():
    """(6.42)-(6.47): general solution of (6.34) and N11, N12 (the derivation step ``ch6.eq_6_42_6_47``)."""
    o = Outcome()
    Psi1 = MatrixSymbol("Psi1", rt, 2 * Nq)
    Z1 = MatrixSymbol("Z1", rt, n + 2 * r)
    Ik = Identity(n + 2 * r)
    printed = {
        "(6.34) text: L1 Au S1 (I - Sigma+ Sigma)": L1 * Au * S1 * (Identity(2 * Nq) - Sigp * Sig),
        "(6.42): L1 Au S1 Sigma+": L1 * Au * S1 * Sigp,
        "(6.44)/(6.45): L1 Au S2 Sigma+ [..]": L1 * Au * S2 * Sigp * Phi,
    }
    errs = {k: shape_errors(v) for k, v in printed.items()}
    for k, v in errs.items():
        o.require(v, f"{k} should be non-conformable")
    corrected = Psi1 * (Identity(2 * Nq) - Sigp * Sig)
    o.require(not shape_errors(corrected) and not shape_errors(Psi1 * Sigp * Phi), "corrected forms conformable")
    pen = [Rule.of("Penrose: Sigma Sigma+ Sigma = Sigma", Sig * Sigp * Sig, Sig)]
    sol = (Psi1 * Sigp + Z1 * (Ik - Sig * Sigp)) * Sig - Psi1
    o.zero(
        zero_test(sol, pen + [Rule.of("(6.34) solvable: Psi1 Sigma+ Sigma = Psi1", Psi1 * Sigp * Sig, Psi1)]),
        "(6.42) corrected solves (6.34)",
    )
    for F in instances():
        Psi1_ = Matrix.hstack(F.L1 * F.data["Au"] * F.S2, F.L1)
        o.require(Psi1_ * F.Sigma_pinv * F.Sigma == Psi1_, f"Psi1 in rowspace of Sigma [{F.name}]")
    return make_step(
        id="ch6.eq_6_42_6_47",
        chapter=CH,
        labels="(6.42)-(6.47)",
        title="general solution of (6.34) and N11, N12",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Shape check: "
            + " | ".join(f"{k}: {'; '.join(v)}" for k, v in errs.items())
            + ". With Psi1 = [L1 Au S2, L1] the solution Psi1 Sigma+ + Z1 (I - Sigma Sigma+) solves (6.34) "
            "(Penrose), and Psi1 Sigma+ Sigma = Psi1 holds exactly on the instances (L1 = G C)."
        ),
        correction=(
            "Read Psi1 for L1 Au S1 and L1 Au S2: (6.34) is solvable because Psi1 (I - Sigma+ Sigma) = 0; "
            "(6.42) [M1 T1 P1] = Psi1 Sigma+ + Z1 (I - Sigma Sigma+); (6.44)-(6.45) F1j = L1 Au S1j - "
            "Psi1 Sigma+ [C Au S1j; C S1j; 0]."
        ),
    )


def equiv_6_23_6_48():
    """(6.23), (6.35), (6.48), NOTE: Condition 1 <=> solvability of (6.35) (the derivation step
    ``ch6.equiv_6_23_6_48``)."""
    o = Outcome()
    o.zero(red.symbolic_right_inverse(), "post-multiplier has full row rank")
    o.zero(red.symbolic_G_row(), "S11 columns eliminated by G (L1 = G C)")
    cex = None
    for F in instances():
        o.require(F.check_cond1_accounting(), f"rank LHS(6.23) = p + rank[Psi2;Sigma], RHS = p + rank Sigma [{F.name}]")
        o.require(F.condition1 == F.solvable, f"(6.23) <=> rank[Psi2;Sigma] = rank Sigma [{F.name}]")
        pr = printed_6_48_lhs(F).rank() == F.rank_Sigma
        o.require(not pr or F.L2.rows == 0, f"printed (6.48) never holds for p > r~ [{F.name}]")
        if F.condition1 and cex is None and F.rt:
            cex = F
    o.require(cex is not None, "an instance with (6.23) true")
    both = {F.condition1 for F in instances()}
    o.require(both == {True, False}, "instances include (6.23) true and false")
    c = cex
    return make_step(
        id="ch6.equiv_6_23_6_48",
        chapter=CH,
        labels="(6.23), (6.35), (6.48), NOTE",
        title="Condition 1 <=> solvability of (6.35)",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Post-multiplier blkdiag([S1 S2], I) has a right inverse (zero test); its product with the LHS of "
            "(6.23) has the row [L2 S1, 0, 0] = [0 I 0 0] and the S11 columns are removed by G (C S11, C S12, "
            "C S2) = (I, 0, 0) (rule L1 = G C), so rank LHS = p + rank[Psi2; Sigma], rank RHS = p + rank Sigma. "
            f"Exact instances: {_summary(instances())}."
        ),
        correction=(
            "(6.48) must read rank[Psi2; Sigma] = rank Sigma: its printed LHS carries an extra row [L2 0] "
            "(copied from (6.23)) that is never in the row space of Sigma (L2 L+ = [0 I] while "
            "(I - L+L)L+ = 0), so the printed (6.48) fails whenever p > r~. The NOTE's reduction also "
            "needs L1 = G C for the S11 columns (the printed argument only eliminates S12)."
        ),
        counterexample=(
            f"{c.name}: {_mats(c)}: (6.23) holds, rank Sigma={c.rank_Sigma}, "
            f"rank of printed (6.48) LHS={printed_6_48_lhs(c).rank()}."
        ),
        related=("ch6.equiv_6_23_6_48", "ch6.cond_6_23"),
    )


def eq_6_49_to_6_51():
    """(6.49)-(6.51): general solution of (6.35) and N22 = N'22 - Z2 N''22 (the derivation step
    ``ch6.eq_6_49_6_51``)."""
    o = Outcome()
    o.zero(red.symbolic_general_solution(True), "(6.49) solves (6.35) under Condition 1")
    o.nonzero(red.symbolic_general_solution(False), "(6.49) needs Condition 1")
    o.zero(red.symbolic_N22_substitution(), "(6.50)")
    Z2_printed = MatrixSymbol("Z2", p, n + 2 * r)
    errs = shape_errors(Psi2 * Sigp + Z2_printed * (Identity(n + 2 * r) - Sig * Sigp))
    o.require(errs, "printed Z2 in R^(p x (n+2r)) non-conformable")
    for F in instances():
        o.require(F.G2.rows == F.Sigma.rows and F.F22.shape == (F.L2.rows, F.L2.rows), f"shapes [{F.name}]")
    return make_step(
        id="ch6.eq_6_49_6_51",
        chapter=CH,
        labels="(6.49)-(6.51)",
        title="general solution of (6.35) and N22 = N'22 - Z2 N''22",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Zero tests: (Psi2 Sigma+ + Z2 (I - Sigma Sigma+)) Sigma = Psi2 using Penrose and "
            "Condition 1 (without the Condition-1 rule the residual Psi2 Sigma+ Sigma - Psi2 stays); "
            "substituting into (6.41) gives (6.50) with (6.51). Shape check of the printed Z2: " + "; ".join(errs) + "."
        ),
        correction="Z2 in R^((p - r~) x (n+2r)), not R^(p x (n+2r)).",
    )


def cond2_equiv():
    """(6.24), (6.52)-(6.54): Condition 2 (corrected) <=> (N'22, N''22) detectable (the derivation step
    ``ch6.cond2_equiv``)."""
    o = Outcome()
    o.zero(red.symbolic_srow_times_T(), "[sL2 - L2Au, -L2] T")
    o.zero(red.symbolic_G_row(), "S11 columns")
    o.zero(red.symbolic_left_inverse_Q(), "Q has full column rank")
    o.zero(red.symbolic_Q_X_U(True), "Q X U with Condition 1")
    o.nonzero(red.symbolic_Q_X_U(False), "Q X U needs Condition 1")
    printed_grid = [[s * Identity(p) - MatrixSymbol("L2AuS12", p - rt, p - rt), -Psi2], [Phi, Sig]]
    errs = grid_shape_errors(printed_grid) + shape_errors(s * Identity(p) - N22p)
    o.require(errs, "printed I_p blocks non-conformable")
    needs_c1 = None
    for F in instances():
        o.require(F.check_S11_elimination(), f"S11 elimination as rank functions [{F.name}]")
        if F.condition1:
            o.require(
                F.check_cond2_identity(), f"rank LHS(6.24 corr)(s) = r~ + rank Sigma + rank[sI-F22;G2](s) [{F.name}]"
            )
            o.require(F.condition2[0] == F.detectable[0], f"(6.24 corr) <=> (6.52 corr) [{F.name}]")
        elif F.condition2[0] != F.detectable[0] and needs_c1 is None:
            needs_c1 = F
    o.require(needs_c1 is not None, "an instance without Condition 1 where the equivalence breaks")
    o.require({F.detectable[0] for F in instances() if F.condition1} == {True, False}, "both outcomes with Condition 1")
    c = needs_c1
    return make_step(
        id="ch6.cond2_equiv",
        chapter=CH,
        labels="(6.24), (6.52)-(6.54)",
        title="Condition 2 (corrected) <=> (N'22, N''22) detectable",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Zero tests: [sL2 - L2Au, -L2] blkdiag(S, I) = [-L2AuS11, sI - L2AuS12, -Psi2]; G-row removes the S11 "
            "columns; Q has a left inverse; Q [sI - L2AuS12, -Psi2; Phi, Sigma] U = [sI - N'22, 0; N''22, 0; 0, "
            "Sigma] needs Condition 1 (residual Psi2 Sigma+ Sigma - Psi2 otherwise). Printed shapes: "
            + "; ".join(errs[:3])
            + ". Exact rank functions over Q(s) (Smith form; drop points counted in "
            "Re s >= 0 with count_roots): rank LHS(s) = r~ + rank Sigma + rank[sI - F22; G2](s) for all s on "
            f"every instance with Condition 1. Instances: {_summary(instances())}."
        ),
        correction=(
            "(6.24) without the row [L2 0] in its LHS (as in (3.25)/(3.52)); (6.52): rank[sI_(p-r~) - N'22; "
            "N''22] = p - r~; (6.54): the post-multiplied LHS is [-L2AuS11, sI_(p-r~) - L2AuS12, -Psi2; "
            "Phi1, Phi, Sigma] whose S11 columns are eliminated by G C S11 = I (adding r~ to the rank), the "
            "zero block needs Condition 1 (Psi2 Sigma+ Sigma = Psi2), and the identities are I_(p-r~); "
            "'(6.53) and (6.55)' means (6.53) and (6.54)."
        ),
        counterexample=(
            f"Without Condition 1 the equivalence fails: [{c.name}] {_mats(c)}: (6.23) fails, corrected "
            f"(6.24) {'holds' if c.condition2[0] else 'fails'}, (6.52) {'holds' if c.detectable[0] else 'fails'}."
        ),
        related=("ch6.equiv_6_24_6_52", "ch6.cond_6_24"),
    )


def cond2_printed():
    """(6.24) as printed: printed Condition 2 does not test detectability (the derivation step
    ``ch6.cond2_printed``)."""
    o = Outcome()
    o.zero(zero_test((s * L2 - L2 * Au) - s * L2 + L2 * Au), "[sL2 - L2Au, -L2] - s[L2, 0] = -[L2Au, L2]")
    for F in instances():
        rf = rank_function(printed_cond2_lhs(F))
        o.require(
            rf.drop.degree() == 0 and rf.normal_rank == F.cond1_lhs().rank(),
            f"printed (6.24) LHS constant = rank LHS(6.23) [{F.name}]",
        )
    c = instances()[-1]
    ok24, _ = rank_holds_closed_rhp(printed_cond2_lhs(c), c.cond1_rhs().rank())
    okc, wit = c.condition2
    o.require(c.condition1 and ok24, "counterexample satisfies (6.23) and printed (6.24)")
    o.require(not c.detectable[0] and not okc, "counterexample: (F22, G2) not detectable, corrected (6.24) fails")
    o.require(c.F22 == Matrix([[1]]) and c.G2.is_zero_matrix, "F22 = [1], G2 = 0")
    return make_step(
        id="ch6.cond2_printed",
        chapter=CH,
        labels="(6.24) as printed",
        title="printed Condition 2 does not test detectability",
        expected="fails",
        outcome=o,
        detail=(
            "Row operation: subtracting s times the LHS row [L2 0] from [sL2 - L2Au, -L2] leaves -[L2Au, L2], so "
            "the printed LHS of (6.24) equals the LHS of (6.23) for every s. Exact rank functions confirm "
            "it (no drop points, normal rank = rank LHS(6.23)) on all instances; printed (6.24) <=> (6.23)."
        ),
        correction="Drop the row [L2 0] from the LHS of (6.24); see ch6.cond2_equiv.",
        counterexample=(
            "n=q=r=p=1, r~=0: E=[[1,0]], A=[[1,0]] (A_u=[[1,0],[0,0]]), C=[[0,1]], L=[[1,0]] (w'=w, "
            f"y=d, z=w). (6.23) holds (both ranks {c.cond1_rhs().rank()}), printed (6.24) holds for all s, "
            f"but F22=N'22={mlist(c.F22)}, G2=N''22={mlist(c.G2.T)}^T, so N22 = 1 for every Z2; the "
            f"corrected (6.24) fails: {wit}."
        ),
        related=("ch6.cond_6_24", "ch6.equiv_6_24_6_52"),
    )


def eq_6_55_to_6_57():
    """(6.55)-(6.57): N21, N22 = F2j - Z2 Gj (the derivation step ``ch6.eq_6_55_6_57``)."""
    o = Outcome()
    errs = shape_errors(L2 * Au * S2 * Sigp * Phi) + shape_errors(L2 * Au * S2 * Sigp)
    o.require(errs, "printed L2 Au S2 Sigma+ non-conformable")
    for F in instances():
        F22 = F.top[0] * F.S12 - F.Psi2 * F.Sigma_pinv * F.Phi
        o.require(F22 == F.F22, "F22 (6.57b, corrected) = N'22")
    return make_step(
        id="ch6.eq_6_55_6_57",
        chapter=CH,
        labels="(6.55)-(6.57)",
        title="N21, N22 = F2j - Z2 Gj",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Shape check: " + "; ".join(errs) + ". With Psi2 the corrected F22 equals N'22 of (6.50) exactly on "
            "every instance, G2 = N''22."
        ),
        correction=(
            "(6.55): [M2 T2 P2] = Psi2 Sigma+ + Z2 (I - Sigma Sigma+) (= (6.49)); (6.57a,b): "
            "F2j = L2 Au S1j - Psi2 Sigma+ [C Au S1j; C S1j; 0]; 'using (6.55) in (6.38) and (6.39)' means "
            "(6.40) and (6.41)."
        ),
    )


def thm2_iff():
    """Theorem 2: (6.16)-(6.18) solvable with N22 Hurwitz iff (6.23) and corrected (6.24) (the derivation step
    ``ch6.thm2_iff``)."""
    o = Outcome()
    rows = []
    for F in instances():
        both = F.condition1 and F.condition2[0]
        o.require(both == (F.solvable and F.detectable[0]), f"Theorem 2 [{F.name}]")
        rows.append(
            f"[{F.name}] (6.23)={F.condition1}, (6.24 corr)={F.condition2[0]}, solvable={F.solvable}, "
            f"detectable={F.detectable[0]}"
        )
    return make_step(
        id="ch6.thm2_iff",
        chapter=CH,
        labels="Theorem 2",
        title="(6.16)-(6.18) solvable with N22 Hurwitz iff (6.23) and corrected (6.24)",
        expected="verified after correction",
        outcome=o,
        detail="Exact instances (solvable: rank[Psi2;Sigma] = rank Sigma; detectable: exact PBH test): "
        + "; ".join(rows),
        correction="Condition 2 is the corrected (6.24) (no row [L2 0]); with the printed (6.24) the 'if' fails (ch6.cond2_printed).",
        related=("ch6.thm2_iff", "ch6.cond_6_23", "ch6.cond_6_24"),
    )


def steps():
    return [
        eq_6_25(),
        eq_6_26_to_6_29(),
        eq_6_30_to_6_41(),
        eq_6_42_to_6_47(),
        equiv_6_23_6_48(),
        eq_6_49_to_6_51(),
        cond2_equiv(),
        cond2_printed(),
        eq_6_55_to_6_57(),
        thm2_iff(),
    ]
