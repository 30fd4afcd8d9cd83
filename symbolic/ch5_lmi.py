"""Chapter 5, Condition C of Theorem 2: the LMI (5.20) derived from (5.48)-(5.51) by the Schur complement."""

from __future__ import annotations

import sympy as sp
from sympy import Identity, Matrix, MatrixSymbol, ZeroMatrix

from ._core import Outcome, Rule, bmul, grid_shape_errors, grid_zero_test, make_step, mlist, shape_errors

__all__ = ["lyapunov_bound", "lyapunov_step", "lmi_step", "steps"]


CH = "ch5"
m, n, k = sp.symbols("m n k", positive=True, integer=True)  # m = p - p~, n states, k = 2r rows of G2, P2


def lyapunov_bound():
    """(5.49)-(5.51): e1^T Theta e1 - Vdot = b1|f - P1^T R e1/b1|^2 + b2|f + P2^T Z2^T R e1/b2|^2
    + (b1 + b2)(gamma^2 |e1|^2 - |f|^2), an exact polynomial identity (sizes m = 2, n = 2, k = 2)."""
    b1, b2, g = sp.symbols("beta1 beta2 gamma", positive=True)
    sym = lambda name, a, b: Matrix(a, b, lambda i, j: sp.Symbol(f"{name}{i}{j}"))  # noqa: E731
    Rm = sym("r", 2, 2)
    R = (Rm + Rm.T) / 2
    F22, G2, P1, P2, Z2 = sym("f", 2, 2), sym("g", 2, 2), sym("p", 2, 2), sym("q", 2, 2), sym("z", 2, 2)
    e1, f = sym("e", 2, 1), sym("w", 2, 1)
    N22, Pq = F22 - Z2 * G2, P1 - Z2 * P2
    Vdot = (e1.T * (R * N22 + N22.T * R) * e1 + e1.T * R * Pq * f + f.T * Pq.T * R * e1)[0]
    Theta = (
        R * N22 + N22.T * R + R * P1 * P1.T * R / b1 + R * Z2 * P2 * P2.T * Z2.T * R / b2 + g**2 * (b1 + b2) * sp.eye(2)
    )
    u1, u2 = f - P1.T * R * e1 / b1, f + P2.T * Z2.T * R * e1 / b2
    sos = b1 * (u1.T * u1)[0] + b2 * (u2.T * u2)[0] + (b1 + b2) * (g**2 * (e1.T * e1)[0] - (f.T * f)[0])
    return sp.expand((e1.T * Theta * e1)[0] - Vdot - sos) == 0


def lyapunov_step():
    """(5.48)-(5.51): Vdot <= e1^T Theta e1 (the derivation step ``ch5.lyapunov``)."""
    o = Outcome()
    o.require(lyapunov_bound(), "e1^T Theta e1 - Vdot = sum of squares + Lipschitz slack")
    return make_step(
        id="ch5.lyapunov",
        chapter=CH,
        labels="(5.48)-(5.51)",
        title="Vdot <= e1^T Theta e1",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Exact polynomial identity (commutative entries, R symmetric): e1^T Theta e1 - Vdot = beta1 |f~ - P1^T R "
            "e1/beta1|^2 + beta2 |f~ + P2^T Z2^T R e1/beta2|^2 + (beta1 + beta2)(gamma^2 |e1|^2 - |f~|^2); the last "
            "term is >= 0 by (5.19) because xi - xihat = [0; z - zhat] and e_y = 0 on the sliding surface, so "
            "|f~| <= gamma |e1|."
        ),
        correction=(
            "(5.48)-(5.49): the Lyapunov matrix is R = R^T > 0 (printed P, which already names L - E C); "
            "(5.51): gamma^2 (beta1 + beta2) I_(p-p~) (printed I_r); the bound uses e_y = 0, i.e. it holds "
            "after the sliding time."
        ),
    )


def lmi_step():
    """(5.20), (5.48)-(5.51): LMI (5.20) from Theta < 0 by the Schur complement (the derivation step
    ``ch5.lmi_5_20``)."""
    o = Outcome()
    R, F22, T = MatrixSymbol("R", m, m), MatrixSymbol("F22", m, m), MatrixSymbol("T", m, k)
    G2, P1, P2, Z2 = (
        MatrixSymbol("G2", k, m),
        MatrixSymbol("P1", m, n),
        MatrixSymbol("P2", k, n),
        MatrixSymbol("Z2", m, k),
    )
    b1, b2, g = sp.symbols("beta1 beta2 gamma", positive=True)
    Im, In = Identity(m), Identity(n)
    X = R * F22 + F22.T * R - T * G2 - G2.T * T.T + g**2 * (b1 + b2) * Im
    Mgrid = [[X, R * P1, T * P2], [P1.T * R, -b1 * In, ZeroMatrix(n, n)], [P2.T * T.T, ZeroMatrix(n, n), -b2 * In]]
    o.require(not grid_shape_errors(Mgrid), "corrected LMI blocks conformable")
    U = [
        [Im, R * P1 / b1, T * P2 / b2],
        [ZeroMatrix(n, m), In, ZeroMatrix(n, n)],
        [ZeroMatrix(n, m), ZeroMatrix(n, n), In],
    ]
    UT = [
        [Im, ZeroMatrix(m, n), ZeroMatrix(m, n)],
        [P1.T * R / b1, In, ZeroMatrix(n, n)],
        [P2.T * T.T / b2, ZeroMatrix(n, n), In],
    ]
    got = bmul(bmul(U, Mgrid), UT)
    schur = X + R * P1 * P1.T * R / b1 + T * P2 * P2.T * T.T / b2
    want = [
        [schur, ZeroMatrix(m, n), ZeroMatrix(m, n)],
        [ZeroMatrix(n, m), -b1 * In, ZeroMatrix(n, n)],
        [ZeroMatrix(n, m), ZeroMatrix(n, n), -b2 * In],
    ]
    sym_rules = [Rule.of("R = R^T", R.T, R)]
    o.zero(
        grid_zero_test([[a - b for a, b in zip(ra, rb)] for ra, rb in zip(got, want)], sym_rules),
        "congruence U M U^T = blkdiag(Schur complement, -beta1 I, -beta2 I)",
    )
    Theta = (
        R * (F22 - Z2 * G2)
        + (F22 - Z2 * G2).T * R
        + R * P1 * P1.T * R / b1
        + R * Z2 * P2 * P2.T * Z2.T * R / b2
        + g**2 * (b1 + b2) * Im
    )
    from ._core import zero_test

    o.zero(zero_test(schur.subs(T, R * Z2) - Theta, sym_rules), "Schur complement with T = R Z2 equals Theta (5.51)")
    printed11 = (
        R * F22
        + G2.T * R
        - T * G2
        - G2.T * T.T
        + g**2 * (b1 + b2) * Identity(sp.Symbol("r", positive=True, integer=True))
    )
    errs = shape_errors(printed11)
    o.require(errs, "printed (1,1) block non-conformable")
    # when 2r = p - p~ the printed block is conformable but not symmetric
    Rx, Fx, Gx, Tx = sp.eye(2), Matrix([[0, 1], [0, 0]]), Matrix([[1, 0], [0, 0]]), sp.zeros(2, 2)
    blk = Rx * Fx + Gx.T * Rx - Tx * Gx - Gx.T * Tx.T
    o.require(blk != blk.T, "printed block not symmetric")
    return make_step(
        id="ch5.lmi_5_20",
        chapter=CH,
        labels="(5.20), (5.48)-(5.51)",
        title="LMI (5.20) from Theta < 0 by the Schur complement",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Noncommutative block identity (zero test): with U = [I, R P1/b1, T P2/b2; 0 I 0; 0 0 I] (unit upper "
            "triangular, invertible), U M U^T = blkdiag(X + R P1 P1^T R/b1 + T P2 P2^T T^T/b2, -b1 I_n, -b2 I_n), so "
            "M < 0 <=> that Schur complement < 0 (b1, b2 > 0); with T = R Z2 it equals Theta of (5.51). Shape check "
            "of the printed (1,1) block: " + "; ".join(errs) + "."
        ),
        correction=(
            "(5.20): [R F22 + F22^T R - T G2 - G2^T T^T + gamma^2 (beta1 + beta2) I_(p-p~), R P1, T P2; P1^T R, "
            "-beta1 I_n, 0; P2^T T^T, 0, -beta2 I_n] < 0 (printed G2^T R for F22^T R and I_r for I_(p-p~)); "
            "'Schur decomposition' means the Schur complement; N22 = F22 - R^-1 T G2 (5.27)."
        ),
        counterexample=(
            f"2r = p - p~ = 2: R=I, F22={mlist(Fx)}, G2={mlist(Gx)}, T=0: the printed (1,1) block "
            f"R F22 + G2^T R = {mlist(blk)} is not symmetric, so '< 0' is undefined; for 2r != p - p~, "
            "G2^T R is not conformable."
        ),
        related=("ch5.lmi_5_20",),
    )


def steps():
    return [lyapunov_step(), lmi_step()]
