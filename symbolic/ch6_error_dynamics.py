"""Chapter 6, Section 6.3: error dynamics (6.6)-(6.8), sliding surface (6.12), (6.14), (6.20)
and the reaching-time bound of Theorem 1 (descriptor form E xdot = A x + B u, no delay)."""

from __future__ import annotations

from sympy import Matrix, eye

from . import _sliding_error as se
from ._core import Outcome, make_step

__all__ = ["eq_6_6_to_6_8", "eq_6_12", "eq_6_14", "eq_6_20", "theorem1_bound", "steps"]


CH = "ch6"


def eq_6_6_to_6_8():
    """(6.6)-(6.8): error dynamics eps_dot and e = eps + (PE + MC - L)x (the derivation step ``ch6.error_dynamics``)."""
    o = Outcome()
    o.zero(se.descriptor_eps_dot(delay=False), "(6.7)")
    o.zero(se.descriptor_e(), "(6.8)")
    return make_step(
        id="ch6.error_dynamics",
        chapter=CH,
        labels="(6.6)-(6.8)",
        title="error dynamics eps_dot and e = eps + (PE + MC - L)x",
        expected="verified as printed",
        outcome=o,
        detail=(
            "Matrix words with symbolic shapes (N p x p, P p x n, E, A n x (n+q), C r x (n+q), "
            "L p x (n+q)): xi_dot - P E xdot minus the printed (6.7), and zhat - z minus (6.8), reduce to 0."
        ),
    )


def eq_6_12():
    """(6.5), (6.11)-(6.12): sliding surface K e = e_y (the derivation step ``ch6.sliding_surface``)."""
    o = Outcome()
    o.zero(se.sliding_surface(-1, e_is_zhat_minus_z=True), "K e = K zhat - G y")
    o.nonzero(se.sliding_surface(+1, e_is_zhat_minus_z=True), "K e = G y - K zhat")
    printed, corrected = se.printed_bound_shape_errors()
    o.require(printed and not corrected, "G y - M zhat is not conformable, K zhat - G y is")
    K, L, G, C = Matrix([[1, 0]]), eye(2), Matrix([[1]]), Matrix([[1, 0]])
    x, zhat = Matrix([0, 0]), Matrix([1, 0])
    o.require(
        K * L == G * C and (K * (zhat - L * x))[0] == 1 and (G * C * x - K * zhat)[0] == -1, "counterexample values"
    )
    return make_step(
        id="ch6.sliding_surface",
        chapter=CH,
        labels="(6.5), (6.11)-(6.12)",
        title="sliding surface K e = e_y",
        expected="verified after correction",
        outcome=o,
        detail=(
            "With e = zhat - z (6.6b), K = [I 0], L1 = G C, y = C x the zero test gives K e = K zhat - G y; "
            "the printed G y - M zhat is not conformable: " + "; ".join(printed) + "."
        ),
        correction=(
            "K e(t) = e_y(t) = K zhat(t) - G y(t) (K for M and reversed sign); in (6.5) e_1(t) is in "
            "R^(p - r~), not R^(r - r~)."
        ),
        counterexample=(
            "p=2, r~=1, K=[[1,0]], L=[[1,0],[0,1]], G=[[1]], C=[[1,0]], x=[[0],[0]], zhat=[[1],[0]]: "
            "K e = 1, G y - K zhat = -1."
        ),
    )


def eq_6_14():
    """(6.13), (6.14): partitioned error dynamics (the derivation step ``ch6.error_partition``)."""
    o = Outcome()
    o.nonzero(se.sign_typo_residual(), "(6.14) vs (6.7)")
    return make_step(
        id="ch6.error_partition",
        chapter=CH,
        labels="(6.13), (6.14)",
        title="partitioned error dynamics",
        expected="verified after correction",
        outcome=o,
        detail=(
            "(6.14) is (6.7) partitioned; its printed N P E - J C - P A differs from (6.7)'s "
            "N P E + J C - P A by -2 J C (residual of the zero test)."
        ),
        correction="(6.14): (N P E + J C - P A) x(t), as in (6.7) and (6.16).",
        counterexample="p=r=n=1, n+q=2: N=[[0]], P=[[0]], J=[[1]], C=[[1,0]]: -J C=[[-1,0]] vs J C=[[1,0]].",
    )


def eq_6_20():
    """(6.15)-(6.22): error dynamics under (6.16)-(6.18) (the derivation step ``ch6.sliding_dynamics``)."""
    o = Outcome()
    first, second = se.sliding_partition(delay=False)
    o.zero(first, "eps_dot = N e + Gamma sgn")
    o.zero(second, "(6.20a)-(6.20b) block rows")
    return make_step(
        id="ch6.sliding_dynamics",
        chapter=CH,
        labels="(6.15)-(6.22)",
        title="error dynamics under (6.16)-(6.18)",
        expected="verified as printed",
        outcome=o,
        detail=(
            "Under (6.16)-(6.18) (rules below) (6.7) becomes e_dot = N e + Gamma sgn(e_y); with "
            "N = [N11 N12; N21 N22], Gamma = [Gamma1; 0] the block rows are (6.20a), (6.20b). "
            "(The text's 'If (6.14) is satisfied' before (6.21) means (6.19).)"
        ),
    )


def theorem1_bound():
    """Theorem 1, (6.19): reaching-time bound t_s <= ||e_y(0)||/eta (the derivation step
    ``ch6.thm1_reaching_bound``)."""
    o = Outcome()
    o.require(se.reaching_time_identity(), "d||e_y||/dt = e_y^T e_y'/||e_y||")
    printed, corrected = se.printed_bound_shape_errors()
    o.require(printed and not corrected, "shape errors of the printed bound")
    return make_step(
        id="ch6.thm1_reaching_bound",
        chapter=CH,
        labels="Theorem 1, (6.19)",
        title="reaching-time bound t_s <= ||e_y(0)||/eta",
        expected="verified after correction",
        outcome=o,
        detail=(
            "d/dt sqrt(e^T e) = e^T e'/sqrt(e^T e) (sympy), so (6.19) gives t_s <= ||e_y(0)||/eta; "
            "the printed ||G y(0) - M zhat(0)|| is not conformable: " + "; ".join(printed) + "."
        ),
        correction="t_s <= ||K zhat(0) - G y(0)||/eta = ||e_y(0)||/eta.",
        counterexample="p=2, r=1: M is 2 x 1 and zhat(0) is a 2-vector, so M zhat(0) is undefined.",
    )


def steps():
    return [eq_6_6_to_6_8(), eq_6_12(), eq_6_14(), eq_6_20(), theorem1_bound()]
