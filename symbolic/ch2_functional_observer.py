"""Chapter 2, Section 2.2.2: the functional observer derivation (2.15)-(2.31) (Theorem 2, (2.14a-c))."""

from __future__ import annotations

import sympy as sp
from sympy import Matrix, MatrixSymbol

from ._core import Outcome, Rule, make_step, zero_test

__all__ = ["eq_2_15_to_2_22", "eq_2_23_to_2_25", "eq_2_26_to_2_31", "steps"]


CH = "ch2"
n, m, p, q, r = sp.symbols("n m p q r", positive=True, integer=True)
A, B, C = MatrixSymbol("A", n, n), MatrixSymbol("B", n, m), MatrixSymbol("C", p, n)
L, N, J, H = MatrixSymbol("L", r, n), MatrixSymbol("N", q, q), MatrixSymbol("J", q, p), MatrixSymbol("H", q, m)
P, D, E = MatrixSymbol("P", q, n), MatrixSymbol("D", r, q), MatrixSymbol("E", r, p)
x, w, u = MatrixSymbol("x", n, 1), MatrixSymbol("w", q, 1), MatrixSymbol("u", m, 1)
R14a = Rule.of("(2.14a): J C = P A - N P", J * C, P * A - N * P)
R14b = Rule.of("(2.14b): H = P B", H, P * B)
R14c = Rule.of("(2.14c): E C = L - D P", E * C, L - D * P)


def eq_2_15_to_2_22():
    """(2.15)-(2.22): e = w - P x satisfies e' = N e (the derivation step ``ch2.error_dynamics``)."""
    o = Outcome()
    e_dot = (N * w + J * C * x + H * u) - P * (A * x + B * u)
    o.zero(zero_test(e_dot - N * (w - P * x), [R14a, R14b]), "(2.17)-(2.20)")
    # (2.21) as printed e(t) = e^{Nt} is a q x q matrix, not the vector e(t); e(t) = e^{Nt} e(0) solves (2.20)
    t = sp.Symbol("t")
    Nx = Matrix([[-1, 1], [0, -2]])
    X = (Nx * t).exp()
    o.require(
        sp.simplify(X.diff(t) - Nx * X) == sp.zeros(2, 2) and X.subs(t, 0) == sp.eye(2), "e^{Nt} e(0) solves e' = N e"
    )
    return make_step(
        id="ch2.error_dynamics",
        chapter=CH,
        labels="(2.15)-(2.22)",
        title="e = w - P x satisfies e' = N e",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Zero test: (N w + J C x + H u) - P(A x + B u) - N(w - P x) reduces to 0 with (2.14a), (2.14b); exact "
            "check that e^{Nt} e(0) solves e' = N e (Matrix.exp on N = [[-1,1],[0,-2]])."
        ),
        correction="(2.21): e(t) = e^{Nt} e(0) (the printed e^{Nt} is a q x q matrix, not the vector e(t)).",
        counterexample="q=2: e^{Nt} is 2 x 2 while e(t) is 2 x 1.",
    )


def eq_2_23_to_2_25():
    """(2.23)-(2.25): e_z = D(w - P x) (the derivation step ``ch2.functional_error``)."""
    o = Outcome()
    o.zero(zero_test(D * w + E * C * x - L * x - D * (w - P * x), [R14c]), "(2.24)-(2.25)")
    return make_step(
        id="ch2.functional_error",
        chapter=CH,
        labels="(2.23)-(2.25)",
        title="e_z = D(w - P x)",
        expected="verified as printed",
        outcome=o,
        detail="Zero test: D w + E C x - L x - D(w - P x) reduces to 0 with (2.14c).",
    )


def eq_2_26_to_2_31():
    """(2.26)-(2.31): closed loop with u = D w + E y (the derivation step ``ch2.closed_loop``)."""
    o = Outcome()
    xdot = A * x + B * (D * w + E * C * x)  # u = zhat = D w + E y
    o.zero(zero_test(xdot - ((A + B * L) * x + B * D * (w - P * x)), [R14c]), "(2.27)-(2.29)")
    o.nonzero(zero_test(A * x - B * (D * w + E * C * x) - xdot), "(2.26) middle expression")
    Ax, Bx, Dx, Ex, Cx = Matrix([[0]]), Matrix([[1]]), Matrix([[1]]), Matrix([[0]]), Matrix([[1]])
    wx, xx = Matrix([[1]]), Matrix([[0]])
    o.require(Ax * xx + Bx * (Dx * wx + Ex * Cx * xx) != Ax * xx - Bx * (Dx * wx + Ex * Cx * xx), "counterexample")
    return make_step(
        id="ch2.closed_loop",
        chapter=CH,
        labels="(2.26)-(2.31)",
        title="closed loop with u = D w + E y",
        expected="verified after correction",
        outcome=o,
        detail=(
            "With u = zhat = D w + E y: A x + B(D w + E C x) - [(A + B L) x + B D (w - P x)] reduces to 0 with (2.14c) "
            "(zero test), which with e' = N e is the composite system (2.31); the printed middle of (2.26), "
            "A x - B(D w + E y), differs from A x + B u by -2 B u."
        ),
        correction="(2.26): x' = A x + B u = A x + B(D w(t) + E y(t)) (sign).",
        counterexample="n=m=q=r=p=1: A=0, B=1, D=1, E=0, C=1, w=1, x=0: A x + B u = 1 but A x - B(D w + E y) = -1.",
    )


def steps():
    return [eq_2_15_to_2_22(), eq_2_23_to_2_25(), eq_2_26_to_2_31()]
