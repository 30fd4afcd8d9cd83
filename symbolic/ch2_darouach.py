"""Chapter 2, Section 2.2.3: Darouach's functional observer, (2.32)-(2.43) and Lemma 1 (2.36)-(2.37).

D = I; P = L - E C, K = J - N E; Abar = A(I - L^+L), Cbar = C(I - L^+L), Sigma = [C Abar; Cbar].
Lemma 1 is the common skeleton of ``_reductions`` with L2 = L (no L1) and R = [C A; C].
"""

from __future__ import annotations

from functools import cache

import sympy as sp
from sympy import Identity, Matrix, MatrixSymbol, zeros

from . import _reductions as red
from ._core import Outcome, Rule, make_step, rand_full_row_rank, rand_mat, rng, shape_errors, zero_test
from ._reductions import Family

__all__ = ["family", "instances", "eq_2_32_to_2_35", "eq_2_36_to_2_43", "steps"]


CH = "ch2"
n, p, r, m = sp.symbols("n p r m", positive=True, integer=True)
A, C, L, Lp = MatrixSymbol("A", n, n), MatrixSymbol("C", p, n), MatrixSymbol("L", r, n), MatrixSymbol("L+", n, r)
N, E, K, B = MatrixSymbol("N", r, r), MatrixSymbol("E", r, p), MatrixSymbol("K", r, p), MatrixSymbol("B", n, m)
RL = Rule.of("L L+ = I (L full row rank)", L * Lp, Identity(r))


def family(seed, n_, p_, r_):
    R = rng(seed)
    A_ = rand_mat(R, n_, n_)
    C_ = rand_full_row_rank(R, p_, n_)
    while True:
        L_ = rand_mat(R, r_, n_)
        if Matrix.vstack(C_, L_).rank() == p_ + r_:
            break
    return Family(
        f"seed {seed}, (n,p,r)=({n_},{p_},{r_})", zeros(0, n_), L_, [[C_ * A_], [C_]], [L_ * A_], dict(A=A_, C=C_)
    )


@cache
def instances():
    return (
        family(0, 3, 1, 1),
        family(1, 3, 1, 1),
        family(0, 4, 2, 1),
        family(1, 4, 2, 1),
        family(0, 4, 1, 2),
        family(2, 3, 1, 1),
        family(3, 4, 1, 1),
    )


def eq_2_32_to_2_35():
    """(2.32)-(2.35), (2.41): N = P A L+ - K C L+ and P Abar = K Cbar (the derivation step
    ``ch2.darouach_2_32_2_35``)."""
    o = Outcome()
    S = Identity(n) - Lp * L
    J = K + N * E
    P = L - E * C
    X = P * A - N * P - J * C
    o.zero(zero_test(X * Lp - (P * A * Lp - K * C * Lp - N), [RL]), "(2.34)")
    o.zero(zero_test(X * S - (P * A * S - K * C * S), [RL]), "(2.35)")
    o.zero(red.symbolic_right_inverse(), "[L+ I-L+L] full row rank")
    printed = shape_errors(C - (Identity(n) - Lp * L))
    o.require(printed, "printed Cbar = C - (I - L+L) non-conformable")
    return make_step(
        id="ch2.darouach_2_32_2_35",
        chapter=CH,
        labels="(2.32)-(2.35), (2.41)",
        title="N = P A L+ - K C L+ and P Abar = K Cbar",
        expected="verified after correction",
        outcome=o,
        detail=(
            "With P = L - E C, J = K + N E: (P A - N P - J C) L+ = P A L+ - K C L+ - N and (P A - N P - J C)(I - L+L) "
            "= P Abar - K Cbar (zero tests, L L+ = I); [L+, I - L+L] has the right inverse [L; I - L+L], so (2.32) "
            "<=> (2.34) & (2.35). Shape check of the definitions printed under (2.41): " + "; ".join(printed) + "."
        ),
        correction=(
            "(2.33): the post-multiplier is [L+, I - L+L]; under (2.41): Abar = A(I - L+L), Cbar = C(I - L+L) "
            "(printed A - (I - L+L), C - (I - L+L), the latter not conformable)."
        ),
        counterexample="p=1, n=2: C is 1 x 2 and I - L+L is 2 x 2, so C - (I - L+L) is undefined.",
    )


def eq_2_36_to_2_43():
    """Lemma 1, (2.36)-(2.43): (2.36) <=> solvability, (2.37) <=> (F, G) detectable (the derivation step
    ``ch2.darouach_lemma1``)."""
    o = Outcome()
    o.zero(red.symbolic_general_solution(True), "(2.41) solves [E K] Sigma = L Abar under (2.36)")
    o.zero(red.symbolic_N22_substitution(), "N = F - Z G (2.38)-(2.40)")
    o.zero(red.symbolic_Q_X_U(True), "Lemma 1 block reduction")
    for F in instances():
        o.require(F.check_cond1_accounting(), f"(2.36) sides = r + rank[L Abar; Sigma], r + rank Sigma [{F.name}]")
        o.require(F.condition1 == F.solvable, f"(2.36) <=> L Abar Sigma+ Sigma = L Abar [{F.name}]")
        if F.condition1:
            o.require(F.check_cond2_identity(), f"rank LHS(2.37)(s) = rank Sigma + rank[sI - F; G](s) [{F.name}]")
            o.require(F.condition2[0] == F.detectable[0], f"(2.37) <=> (F, G) detectable [{F.name}]")
    o.require({F.condition1 for F in instances()} == {True, False}, "both outcomes of (2.36)")
    o.require({F.detectable[0] for F in instances() if F.condition1} == {True, False}, "both outcomes of (2.37)")
    summary = "; ".join(f"[{F.name}] (2.36)={F.condition1} det={F.detectable[0]}" for F in instances())
    return make_step(
        id="ch2.darouach_lemma1",
        chapter=CH,
        labels="Lemma 1, (2.36)-(2.43)",
        title="(2.36) <=> solvability, (2.37) <=> (F, G) detectable",
        expected="verified as printed",
        outcome=o,
        detail=(
            "Same skeleton as Chs. 3, 4, 6 with L2 = L, R = [C A; C]: F of (2.38) and G of (2.39) are N'22, N''22; "
            "zero tests for (2.41) (Penrose and (2.36)) and N = F - Z G; exact ranks and rank functions over Q(s) on "
            f"instances: {summary}. (2.42) J = K + N E and (2.43) H = (L - E C) B restate K = J - N E and (2.14b)."
        ),
    )


def steps():
    return [eq_2_32_to_2_35(), eq_2_36_to_2_43()]
