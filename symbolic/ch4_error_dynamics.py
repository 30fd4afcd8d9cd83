"""Chapter 4, Sections 4.2-4.3: error dynamics (4.13), (4.15), (4.21) of the unknown-input observer."""

from __future__ import annotations

from sympy import MatrixSymbol, ZeroMatrix

from . import _sliding_error as se
from ._core import Outcome, Rule, make_step, shape_errors, zero_test

__all__ = ["eq_4_13", "eq_4_15_4_21", "steps"]


CH = "ch4"


def eq_4_13():
    """(4.1)-(4.13): error dynamics e_dot = N e + (PA - NP - JC)x + (PB - H)u + PDv - Gamma sgn (the derivation
    step ``ch4.error_dynamics``)."""
    o = Outcome()
    o.zero(se.unknown_input_e_dot(nonlinear=False), "(4.13)")
    o.zero(se.sliding_surface(+1, e_is_zhat_minus_z=False), "(4.12) K e = G y - K zhat")
    # (4.2) printed C in R^(p x n), L in R^(r x n) with y in R^r, z in R^p
    Cp, Lp = MatrixSymbol("C_printed", se.p, se.n), MatrixSymbol("L_printed", se.r, se.n)
    y, z = MatrixSymbol("y", se.r, 1), MatrixSymbol("z", se.p, 1)
    errs = shape_errors(y - Cp * se.x45) + shape_errors(z - Lp * se.x45)
    o.require(errs, "printed dimensions of C and L inconsistent with y, z")
    return make_step(
        id="ch4.error_dynamics",
        chapter=CH,
        labels="(4.1)-(4.13)",
        title="error dynamics e_dot = N e + (PA - NP - JC)x + (PB - H)u + PDv - Gamma sgn",
        expected="verified after correction",
        outcome=o,
        detail=(
            "With e = z - zhat = P x - w (P = L - E C) the zero test of e_dot minus the printed (4.13) gives 0; "
            "(4.12) K e = G y - K zhat holds (K L = L1 = G C) for this sign convention. Shape check of (4.2): "
            + "; ".join(errs)
            + "."
        ),
        correction=(
            "Section 4.2: C in R^(r x n) and L in R^(p x n) (printed C in R^(p x n), L in R^(r x n)); "
            "(4.8): e_y in R^(p~), not R^(r~); the observer (4.4) switches on sgn(K e) (printed M e, while "
            "M also names the blocks of L+ in (4.28))."
        ),
    )


def eq_4_15_4_21():
    """(4.14)-(4.23): partitioned error dynamics under (4.17)-(4.19) (the derivation step ``ch4.sliding_dynamics``)."""
    o = Outcome()
    N, P, A, J, C, H, B, D = se.N, se.P45, se.A45, se.J, se.C45, se.H, se.B45, se.D45
    rules = [
        Rule.of("(4.17): P A = N P + J C", P * A, N * P + J * C),
        Rule.of("(4.18): H = P B", H, P * B),
        Rule.of("(4.19): P D = 0", P * D, ZeroMatrix(se.p, se.q)),
    ]
    e_dot = N * se.e + (P * A - N * P - J * C) * se.x45 + (P * B - H) * se.u + P * D * se.v45 - se.Gam * se.sgy
    o.zero(zero_test(e_dot - (N * se.e - se.Gam * se.sgy), rules), "e_dot = N e - Gamma sgn")
    _, blocks = se.sliding_partition(delay=False, gamma_sign=-1)
    o.zero(blocks, "(4.21) block rows")
    return make_step(
        id="ch4.sliding_dynamics",
        chapter=CH,
        labels="(4.14)-(4.23)",
        title="partitioned error dynamics under (4.17)-(4.19)",
        expected="verified as printed",
        outcome=o,
        detail=(
            "(4.15) is (4.13) with N = [N11 N12; N21 N22], Gamma = [Gamma1; 0]; under (4.17)-(4.19) "
            "e_dot = N e - Gamma sgn(e_y), whose block rows are (4.21a), (4.21b) (zero tests)."
        ),
    )


def steps():
    return [eq_4_13(), eq_4_15_4_21()]
