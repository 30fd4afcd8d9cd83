"""Chapter 6, Special Cases 1-3 and their Corollaries (6.58)-(6.76).

All instances have E = [I_n 0], A = [Abar D] = E A_u, C = [Cbar W] (the form (6.2)); Condition 2
is the corrected (6.24) (without the row [L2 0], see ch6.cond2_printed).
"""

from __future__ import annotations

from functools import cache

import sympy as sp
from sympy import Matrix, MatrixSymbol, zeros

from ._core import (
    Outcome,
    make_step,
    mlist,
    rand_full_row_rank,
    rand_mat,
    rand_rank,
    rank_function,
    rank_holds_closed_rhp,
    rng,
    s,
    shape_errors,
)
from .ch6_theorem2 import family

__all__ = [
    "special_case_1",
    "special_case_1_literal",
    "special_case_2",
    "sc1",
    "sc2",
    "corollary_1",
    "corollary_1_printed",
    "corollary_2",
    "sc3",
    "corollary_3",
    "steps",
]


CH = "ch6"


def _system(seed, n_, q_, r_, rank_w):
    R = rng(seed)
    Nn = n_ + q_
    E = Matrix.hstack(sp.eye(n_), zeros(n_, q_))
    Au = rand_mat(R, Nn, Nn)
    while True:
        C = Matrix.hstack(rand_mat(R, r_, n_), rand_rank(R, r_, q_, rank_w))
        if C.rank() == r_:
            return R, E, Au, C


def special_case_1(seed, n_, q_, r_, rank_w):
    """L = [C; L2] invertible with L1 = C (G = I): L = I_(n+q) after the change of coordinates x -> L x."""
    R, E, Au, C = _system(seed, n_, q_, r_, rank_w)
    while True:
        L2 = rand_mat(R, n_ + q_ - r_, n_ + q_)
        if Matrix.vstack(C, L2).rank() == n_ + q_:
            break
    F = family(E, Au, C, sp.eye(r_), L2, f"SC1 seed {seed}, (n,q,r,rank W)=({n_},{q_},{r_},{rank_w})")
    F.data["W"] = C[:, n_:]
    return F


def special_case_1_literal(seed, n_, q_, r_):
    """The thesis's literal setting: L = I_(n+q), C = [I_r 0], E any full-row-rank n x (n+q)."""
    R = rng(seed)
    Nn = n_ + q_
    E, Au = rand_full_row_rank(R, n_, Nn), rand_mat(R, Nn, Nn)
    C = Matrix.hstack(sp.eye(r_), zeros(r_, Nn - r_))
    F = family(
        E,
        Au,
        C,
        sp.eye(r_),
        Matrix.hstack(zeros(Nn - r_, r_), sp.eye(Nn - r_)),
        f"SC1 literal L=I, C=[I 0], seed {seed}, (n,q,r)=({n_},{q_},{r_})",
    )
    return F


def special_case_2(seed, n_, q_, r_, rt_, rank_w):
    """rank [C; L] = n + q with L1 = G C, r~ < r."""
    R, E, Au, C = _system(seed, n_, q_, r_, rank_w)
    G = rand_full_row_rank(R, rt_, r_)
    while True:
        L2 = rand_mat(R, n_ + q_ - r_, n_ + q_)
        if Matrix.vstack(C, L2).rank() == n_ + q_:
            break
    F = family(E, Au, C, G, L2, f"SC2 seed {seed}, (n,q,r,r~,rank W)=({n_},{q_},{r_},{rt_},{rank_w})")
    F.data["W"] = C[:, n_:]
    return F


@cache
def sc1():
    return (
        special_case_1(0, 2, 1, 1, 1),
        special_case_1(1, 2, 1, 1, 1),
        special_case_1(0, 2, 1, 2, 1),
        special_case_1(0, 2, 2, 2, 2),
        special_case_1(2, 2, 2, 2, 1),
        special_case_1(0, 3, 1, 2, 0),
    )


@cache
def sc2():
    return (
        special_case_2(0, 2, 1, 2, 1, 1),
        special_case_2(1, 2, 1, 2, 1, 1),
        special_case_2(0, 3, 1, 2, 1, 1),
        special_case_2(0, 2, 2, 2, 1, 1),
        special_case_2(3, 2, 1, 2, 1, 0),
        special_case_2(0, 2, 2, 2, 1, 2),
    )


def _sEA(F):
    E, A = F.data["E"], F.data["E"] * F.data["Au"]
    return Matrix.vstack(s * E - A, F.data["C"])


def _corollary_checks(o: Outcome, fams, tag):
    rows = []
    for F in fams:
        Nq, E, C = F.L.cols, F.data["E"], F.data["C"]
        rank_CE = Matrix.vstack(C, E).rank()
        o.require(F.cond1_lhs().rank() == 2 * Nq, f"LHS(6.23) = 2(n+q) [{F.name}]")
        o.require(F.cond1_rhs().rank() == rank_CE + Nq, f"RHS(6.23) = rank[C;E] + (n+q) [{F.name}]")
        o.require(F.condition1 == (rank_CE == Nq), f"Condition 1 <=> rank[C;E] = n+q [{F.name}]")
        if "W" in F.data:
            W = F.data["W"]
            o.require(rank_CE == E.rows + W.rank(), f"rank[Cbar W; I 0] = n + rank W [{F.name}]")
            o.require(F.condition1 == (W.rank() == W.cols), f"(6.58)/(6.65) [{F.name}]")
        rf = rank_function(F.cond2_lhs())
        o.require(rf == rank_function(_sEA(F)).shifted(Nq), f"LHS(6.24 corr)(s) = (n+q) + rank[sE-A; C](s) [{F.name}]")
        hold = F.condition2[0]
        if F.condition1:
            o.require(hold == rank_holds_closed_rhp(_sEA(F), Nq)[0], f"corrected Condition 2 [{F.name}]")
        rows.append(
            f"[{F.name}] C1={F.condition1}, C2={hold}, rank[sE-A;C]=n+q on Re>=0: "
            f"{rank_holds_closed_rhp(_sEA(F), Nq)[0]}"
        )
    o.require({F.condition1 for F in fams} == {True, False}, f"{tag}: both outcomes of Condition 1")
    o.require({F.condition2[0] for F in fams if F.condition1} == {True, False}, f"{tag}: both outcomes of Condition 2")
    return rows


def corollary_1():
    """Special Case 1, Corollary 1, (6.58)-(6.64): L = I: Conditions 1-2 reduce to rank W = q and rank[sE - A; C] =
    n + q (the derivation step ``ch6.cor1``)."""
    o = Outcome()
    rows = _corollary_checks(o, sc1(), "SC1")
    for F in (special_case_1_literal(0, 2, 1, 1), special_case_1_literal(1, 2, 2, 2)):
        Nq = F.L.cols
        o.require(F.condition1 == (Matrix.vstack(F.data["C"], F.data["E"]).rank() == Nq), f"literal [{F.name}]")
        o.require(rank_function(F.cond2_lhs()) == rank_function(_sEA(F)).shifted(Nq), f"literal C2 [{F.name}]")
    F = sc1()[0]
    W = F.data["W"]
    n_ = F.data["E"].rows
    return make_step(
        id="ch6.cor1",
        chapter=CH,
        labels="Special Case 1, Corollary 1, (6.58)-(6.64)",
        title="L = I: Conditions 1-2 reduce to rank W = q and rank[sE - A; C] = n + q",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Instances with E = [I 0], C = [Cbar W], L = [C; L2] invertible, L1 = C (L = I after x -> L x, which "
            "makes C = [I_r 0] as the thesis assumes), plus two literal L = I, C = [I_r 0] instances: exact ranks "
            "LHS(6.23) = 2(n+q), RHS(6.23) = rank[C;E] + (n+q) with rank[C;E] = n + rank W; exact rank "
            "functions: LHS of the corrected (6.24) equals (n+q) + rank[sE - A; C] for every s (row operations "
            "[sL - L A_u, -L; C 0; 0 E] -> [0 -I; C 0; E(sI - A_u) 0], E A_u = A). " + "; ".join(rows) + "."
        ),
        correction=(
            "Proof of (6.61)-(6.62): rank[Cbar W; I_n 0] = n + rank(W) (printed (2n+q) + rank(W)); Condition 1 "
            "<=> rank W = q as stated. Condition 2 (corrected (6.24)): rank[sE - A; C] = rank[sI_n - Abar, -D; "
            "Cbar, W] = n + q for all Re(s) >= 0 (replacing (6.59)); (6.63) should read rank[sI - A_u, -I; 0, E] "
            "= (n+q) + rank(sE - A)."
        ),
        counterexample=(
            f"[{F.name}] W={mlist(W)}: rank[Cbar W; I 0] = {Matrix.vstack(F.data['C'], F.data['E']).rank()} "
            f"= n + rank W = {n_ + W.rank()}, printed (2n+q)+rank W = {2 * n_ + W.cols + W.rank()}."
        ),
        related=("ch6.cor1",),
    )


def _printed_59_fails(fams):
    o = Outcome()
    for F in fams:
        W = F.data.get("W")
        Au = F.data["Au"]
        Nq = Au.rows
        s0 = next(k for k in range(0, 40) if (k * sp.eye(Nq) - Au).det() != 0)
        lhs = (s0 * sp.eye(Nq) - Au).rank()
        o.require(W is None or lhs != W.rank() - W.cols, f"(6.59) fails at s={s0} [{F.name}]")
        # (6.63) as printed: rank[sI - Au, -I; 0, E] = rank(sI - Au) + (n+q): compare with the true (n+q) + rank(sE - A)
        M = Matrix.vstack(
            Matrix.hstack(s * sp.eye(Nq) - Au, -sp.eye(Nq)), Matrix.hstack(zeros(F.data["E"].rows, Nq), F.data["E"])
        )
        o.require(rank_function(M) == rank_function(s * F.data["E"] - F.data["E"] * Au).shifted(Nq), "(6.63) corrected")
        o.require(rank_function(M) != rank_function(s * sp.eye(Nq) - Au).shifted(Nq), "(6.63) printed differs")
    return o


def corollary_1_printed():
    """(6.59), (6.63): printed Condition 2 of Corollary 1 is impossible (the derivation step ``ch6.cor1_printed``)."""
    o = _printed_59_fails(sc1())
    F = sc1()[0]
    Au, W = F.data["Au"], F.data["W"]
    return make_step(
        id="ch6.cor1_printed",
        chapter=CH,
        labels="(6.59), (6.63)",
        title="printed Condition 2 of Corollary 1 is impossible",
        expected="fails",
        outcome=o,
        detail=(
            "Rank(W) - q <= 0 while Rank(sI - A_u) = n + q at every s that is not an eigenvalue of A_u, so (6.59) "
            "cannot hold for all Re s >= 0; the proof's last step of (6.63) is also wrong: exact rank functions of "
            "[sI - A_u, -I; 0, E] equal (n+q) + rank(sE - A), not (n+q) + rank(sI - A_u)."
        ),
        correction="See ch6.cor1: rank[sE - A; C] = n + q for all Re(s) >= 0.",
        counterexample=(
            f"[{F.name}] A_u={mlist(Au)}, W={mlist(W)}: at s=0 rank(sI - A_u) = {(-Au).rank()} but "
            f"Rank(W) - q = {W.rank() - W.cols}."
        ),
        related=("ch6.cor1",),
    )


def corollary_2():
    """Special Case 2, 'Corollary 1' (second), (6.65)-(6.69): rank[C; L] = n + q: Conditions reduce to rank W = q
    and rank[sE - A; C] = n + q (the derivation step ``ch6.cor2``)."""
    o = Outcome()
    rows = _corollary_checks(o, sc2(), "SC2")
    for F in sc2():
        Nq = F.L.cols
        V = Matrix.vstack(F.L2, F.data["C"])
        o.require(V.rows == Nq and V.rank() == Nq, f"[L2; C] square invertible [{F.name}]")
        s0 = next(k for k in range(0, 40) if (k * V - V * F.data["Au"]).det() != 0)
        o.require(
            (s0 * V - V * F.data["Au"]).rank() != F.data["W"].rank() - F.data["W"].cols, f"(6.66) fails [{F.name}]"
        )
    return make_step(
        id="ch6.cor2",
        chapter=CH,
        labels="Special Case 2, 'Corollary 1' (second), (6.65)-(6.69)",
        title="rank[C; L] = n + q: Conditions reduce to rank W = q and rank[sE - A; C] = n + q",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Instances with rank[C; L] = r + p - r~ = n + q and r~ < r ([L2; C] square invertible): exact ranks "
            "as in ch6.cor1 (LHS(6.23) = 2(n+q), RHS = rank[C;E] + (n+q)) and rank functions of the corrected "
            "(6.24) = (n+q) + rank[sE - A; C]; the printed (6.66) fails at any s where s[L2; C] - [L2; C]A_u is "
            "invertible. " + "; ".join(rows) + "."
        ),
        correction=(
            "The second 'Corollary 1' is Corollary 2; Special Case 2 should read rank[C; L] = r + p - r~ = n + q "
            "(the printed '= n + q - r~' contradicts it unless r~ = 0). (6.66) is impossible (rank W - q <= 0); "
            "with the corrected (6.24): rank[sE - A; C] = n + q for all Re(s) >= 0. (6.69): the LHS equals "
            "(n+q) + rank[sE - A; C], not rank(s[L2;C] - [L2;C]A_u) + 2(n+q)."
        ),
        counterexample=("(6.66) at generic s: rank(s[L2;C] - [L2;C]A_u) = n + q > 0 >= rank W - q."),
        related=("ch6.cor2",),
    )


def _Q_data(F):
    """Q (a row permutation) with Q W = [W1; G W1], W1 invertible; Q1, Q2, Qu1, Qu2 of (6.71)."""
    E, C, Au = F.data["E"], F.data["C"], F.data["Au"]
    n_, W = E.rows, F.data["W"]
    q_, r_ = W.cols, W.rows
    rows = next(
        list(c) + [i for i in range(r_) if i not in c]
        for c in __import__("itertools").combinations(range(r_), q_)
        if W.extract(list(c), list(range(q_))).det() != 0
    )
    Q = sp.eye(r_).extract(rows, list(range(r_)))
    QC, QCA = Q * C, Q * C * Au
    Q1 = Matrix.vstack(E, QC[:q_, :])
    Q2 = QC[q_:, :]
    Qu1 = Matrix.vstack(zeros(n_, n_ + q_), QCA[:q_, :])
    Qu2 = QCA[q_:, :]
    return Q, Q1, Q2, Qu1, Qu2


@cache
def sc3():
    out = []
    for seed, (n_, q_, r_, p_, rt_) in [
        (0, (2, 1, 2, 2, 1)),
        (1, (2, 1, 2, 2, 1)),
        (0, (3, 1, 2, 2, 1)),
        (0, (3, 1, 3, 2, 1)),
        (2, (3, 1, 2, 2, 0)),
    ]:
        R, E, Au, C = _system(seed, n_, q_, r_, q_)
        G = rand_full_row_rank(R, rt_, r_) if rt_ else zeros(0, r_)
        while True:
            L2 = rand_mat(R, p_ - rt_, n_ + q_)
            if Matrix.vstack(C, L2).rank() == r_ + p_ - rt_:
                break
        F = family(E, Au, C, G, L2, f"SC3 seed {seed}, (n,q,r,p,r~)=({n_},{q_},{r_},{p_},{rt_})")
        F.data["W"] = C[:, n_:]
        out.append(F)
    return tuple(out)


def corollary_3():
    """Special Case 3, Corollary 3, (6.70)-(6.76): rank[E; C] = n + q: Conditions via Q_1, Q_2, Q_u1, Q_u2 (the
    derivation step ``ch6.cor3``)."""
    o = Outcome()
    n, q, r, p, rt = sp.symbols("n q r p rt", positive=True, integer=True)
    Qu2, Q1, Qu1, Q2 = (
        MatrixSymbol("Q_u2", r - q, n + q),
        MatrixSymbol("Q_1", n + q, n + q),
        MatrixSymbol("Q_u1", n + q, n + q),
        MatrixSymbol("Q_2", r - q, n + q),
    )
    errs = shape_errors(Qu2 - Q1.inv() * Qu1)
    o.require(errs and not shape_errors(Qu2 - Q2 * Q1.inv() * Qu1), "Q_u2 - Q1^-1 Q_u1 non-conformable")
    rows = []
    for F in sc3():
        Q, Q1_, Q2_, Qu1_, Qu2_ = _Q_data(F)
        Nq, C, L2, Au = F.L.cols, F.data["C"], F.L2, F.data["Au"]
        o.require(Q.det() != 0 and Q1_.det() != 0, f"Q, Q1 nonsingular [{F.name}]")
        X = Qu2_ - Q2_ * Q1_.inv() * Qu1_
        Y = L2 * (Au - Q1_.inv() * Qu1_)
        o.require(F.cond1_rhs().rank() == Nq + Matrix.vstack(X, C, L2).rank(), f"(6.73) [{F.name}]")
        o.require(F.cond1_lhs().rank() == Nq + Matrix.vstack(X, Y, C, L2).rank(), f"(6.75) [{F.name}]")
        lhs2 = Matrix.vstack(s * L2 - Y, X, C)
        o.require(rank_function(F.cond2_lhs()) == rank_function(lhs2).shifted(Nq), f"Condition 2 of Cor. 3 [{F.name}]")
        rows.append(f"[{F.name}] C1={F.condition1}, C2={F.condition2[0]}")
    o.require({F.condition2[0] for F in sc3()} == {True, False}, "both outcomes of Condition 2")
    return make_step(
        id="ch6.cor3",
        chapter=CH,
        labels="Special Case 3, Corollary 3, (6.70)-(6.76)",
        title="rank[E; C] = n + q: Conditions via Q_1, Q_2, Q_u1, Q_u2",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Q is a row permutation with Q W = [W1; G W1], W1 invertible; Q1 = [E; C1] is invertible; exact on all "
            "instances: RHS(6.23) = (n+q) + rank[Q_u2 - Q2 Q1^-1 Q_u1; C; L2], LHS(6.23) = (n+q) + rank[Q_u2 - Q2 "
            "Q1^-1 Q_u1; L2(A_u - Q1^-1 Q_u1); C; L2] ((6.72) as printed), and the corrected (6.24) has rank "
            "function (n+q) + rank[sL2 - L2(A_u - Q1^-1 Q_u1); Q_u2 - Q2 Q1^-1 Q_u1; C]. Shape check of "
            "the printed (6.73)/(6.75): " + "; ".join(errs) + ". " + "; ".join(rows) + "."
        ),
        correction=(
            "(6.73), (6.75): Q_u2 - Q2 Q1^-1 Q_u1 (printed Q_u2 - Q1^-1 Q_u1, not conformable; (6.72) has it "
            "right); the pre-multiplier's last block is I_(r+p-r~), not I_(r+p); the equality for the LHS "
            "of Condition 2 holds with '(n+q) +' on the right and for the corrected (6.24); 'rewritten as "
            "(6.73)' refers to the unnumbered Condition 2 of Corollary 3; the G of (6.70) is not the G of "
            "(6.10)."
        ),
        counterexample="Q_u2 is (r-q) x (n+q) and Q1^-1 Q_u1 is (n+q) x (n+q): their difference is undefined for r - q != n + q.",
        related=("ch6.cor3",),
    )


def steps():
    return [corollary_1(), corollary_1_printed(), corollary_2(), corollary_3()]
