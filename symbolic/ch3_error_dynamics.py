"""Chapter 3, Section 3.3: error dynamics (3.6)-(3.8), sliding surface (3.12), (3.14a), (3.21)
and the reaching-time bound of Theorem 1."""

from __future__ import annotations

from sympy import Matrix, eye

from . import _sliding_error as se
from ._core import Outcome, make_step

__all__ = ["eq_3_6_to_3_8", "eq_3_12", "eq_3_14a", "eq_3_21", "theorem1_bound", "steps"]


CH = "ch3"


def eq_3_6_to_3_8():
    """(3.6)-(3.8): eps_dot and e from the observer (3.2) and the descriptor system (3.5)."""
    o = Outcome()
    o.zero(se.descriptor_eps_dot(delay=True), "(3.7)")
    o.zero(se.descriptor_e(), "(3.8)")
    return make_step(
        id="ch3.error_dynamics",
        chapter=CH,
        labels="(3.6)-(3.8)",
        title="error dynamics eps_dot and e = eps + (PE + MC - L)x",
        expected="verified after correction",
        outcome=o,
        detail=(
            "Matrix words with symbolic shapes (N p x p, P p x n, E, A, Ad n x 2n, C r x 2n, L p x 2n): "
            "xi_dot - P E xdot minus the printed right-hand side of (3.7), and zhat - z minus (3.8), "
            "reduce to 0."
        ),
        correction=(
            "(3.6a) and the first line of (3.7) write P E xhat(t); no xhat is defined and the "
            "derivation needs x(t) (as in (6.6a)): eps(t) = xi(t) - P E x(t)."
        ),
    )


def eq_3_12():
    """(3.12): K e = K zhat - G y for e = zhat - z; the printed G y - K zhat has the wrong sign."""
    o = Outcome()
    o.zero(se.sliding_surface(-1, e_is_zhat_minus_z=True), "K e = K zhat - G y")
    o.nonzero(se.sliding_surface(+1, e_is_zhat_minus_z=True), "K e = G y - K zhat (printed)")
    # the exact counterexample below
    K, L, G, C = Matrix([[1, 0]]), eye(2), Matrix([[1]]), Matrix([[1, 0]])
    x, zhat = Matrix([0, 0]), Matrix([1, 0])
    o.require(K * L == G * C, "counterexample has L1 = G C")
    o.require((K * (zhat - L * x))[0] == 1 and (G * C * x - K * zhat)[0] == -1, "counterexample values")
    return make_step(
        id="ch3.sliding_surface",
        chapter=CH,
        labels="(3.4), (3.11)-(3.12)",
        title="sliding surface K e = e_y",
        expected="verified after correction",
        outcome=o,
        detail=(
            "With e = zhat - z (3.6b), K = [I 0] (K L = L1), L1 = G C, y = C x: K e - (K zhat - G y) "
            "reduces to 0 while K e - (G y - K zhat) leaves 2(K zhat - G y)."
        ),
        correction=(
            "K e(t) = e_y(t) = K zhat(t) - G y(t) (sign of (3.12) reversed); in (3.4) e_1(t) is in "
            "R^(p - r~), not R^(r - r~)."
        ),
        counterexample=(
            "p=2, r~=1, K=[[1,0]], L=[[1,0],[0,1]] (L1=G C with G=[[1]], C=[[1,0]]), x=[[0],[0]], "
            "zhat=[[1],[0]]: K e = 1, printed G y - K zhat = -1."
        ),
    )


def eq_3_14a():
    """(3.13), (3.14a): partitioned error dynamics (the derivation step ``ch3.error_partition``)."""
    o = Outcome()
    o.nonzero(se.sign_typo_residual(), "(3.14a) vs (3.7)")
    J, C = Matrix([[1]]), Matrix([[1, 0]])
    o.require(-J * C != J * C, "counterexample J C != 0")
    return make_step(
        id="ch3.error_partition",
        chapter=CH,
        labels="(3.13), (3.14a)",
        title="partitioned error dynamics",
        expected="verified after correction",
        outcome=o,
        detail=(
            "(3.14a) is (3.7) with N and eps partitioned; the printed coefficient N P E - J C - P A "
            "differs from (3.7)'s N P E + J C - P A by -2 J C (residual left by the zero test)."
        ),
        correction="(3.14a): (N P E + J C - P A) x(t), as in (3.7) and (3.16).",
        counterexample="p=r=n=1, 2n=2: N=[[0]], P=[[0]], J=[[1]], C=[[1,0]]: printed J-term -J C=[[-1,0]] vs +J C=[[1,0]].",
    )


def eq_3_21():
    """(3.15)-(3.21): error dynamics under (3.16)-(3.19) (the derivation step ``ch3.sliding_dynamics``)."""
    o = Outcome()
    first, second = se.sliding_partition(delay=True)
    o.zero(first, "eps_dot = N e + Gamma sgn")
    o.zero(second, "(3.21a)-(3.21b) block rows")
    return make_step(
        id="ch3.sliding_dynamics",
        chapter=CH,
        labels="(3.15)-(3.21)",
        title="error dynamics under (3.16)-(3.19)",
        expected="verified as printed",
        outcome=o,
        detail=(
            "Under (3.16)-(3.19) (rules below) (3.7) becomes e_dot = N e + Gamma sgn(e_y); with "
            "N = [N11 N12; N21 N22], Gamma = [Gamma1; 0] the block rows are (3.21a) and (3.21b)."
        ),
    )


def theorem1_bound():
    """Theorem 1, (3.20): reaching-time bound t_s <= ||e_y(0)||/eta (the derivation step
    ``ch3.thm1_reaching_bound``)."""
    o = Outcome()
    o.require(se.reaching_time_identity(), "d||e_y||/dt = e_y^T e_y'/||e_y||")
    printed, corrected = se.printed_bound_shape_errors()
    o.require(printed, "printed bound should be non-conformable")
    o.require(not corrected, f"corrected bound conformable: {corrected}")
    return make_step(
        id="ch3.thm1_reaching_bound",
        chapter=CH,
        labels="Theorem 1, (3.20)",
        title="reaching-time bound t_s <= ||e_y(0)||/eta",
        expected="verified after correction",
        outcome=o,
        detail=(
            "sympy: d/dt sqrt(e^T e) - e^T e'/sqrt(e^T e) simplifies to 0, so (3.20) gives "
            "d||e_y||/dt < -eta and t_s <= ||e_y(0)||/eta. Shape check of the printed numerator: "
            + "; ".join(printed)
            + "."
        ),
        correction="t_s <= ||e_y(0)||/eta = ||K zhat(0) - G y(0)||/eta (K, not M in R^(p x r)).",
        counterexample="p=2, r=1: M zhat(0) multiplies a 2 x 1 matrix M by a 2-vector; not defined.",
        related=("ch3.thm1_reaching_bound",),
    )


def steps():
    return [eq_3_6_to_3_8(), eq_3_12(), eq_3_14a(), eq_3_21(), theorem1_bound()]
