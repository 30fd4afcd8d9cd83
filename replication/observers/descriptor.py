"""Chapter 6: sliding mode functional observer for descriptor systems (unknown inputs).

System (6.2): E x' = A x + B u, y = C x, z = L x with E ∈ R^{n×(n+q)} of full row rank
(from (6.1): x = [ω; d], E = [I 0], A = [Ā D], C = [C̄ W]).  Observer (6.3):

    ξ' = N ξ + J y + H u + Γ sgn(K e),   ẑ = ξ + M y,   e = ẑ − z.

Theorem 1 asks for (6.15)–(6.18).  This module is the chapter's spec on the design core:
Σ (6.36a), Ψ (6.36b,d), Φ = [C A_u; C; 0] S1 (6.51), Λ = L A_u S1 (6.28); unknowns
X = [M T P] (6.34)/(6.35); J = T + N M (6.36c,e), H = P B (6.17).  Choices the thesis
leaves open:

* A_u with A = E A_u (6.25): we take the minimum-norm solution A_u = E⁺A.  Every
  solution is E⁺A + (I − E⁺E)Y; the solution *set* of (6.16)–(6.18) does not depend on
  Y (the extra terms are P E (I − E⁺E) Y = 0), but the particular solution with
  Z1 = Z2 = 0 may; the Chapter 6 example reports whether it does (option ``Au_free``).
* L⁺, Σ⁺: Moore–Penrose inverses; Γ1 = −sliding_gain · I.

Theorem 2 as printed is evaluated ((6.23), (6.24)); (6.24) carries a row [L2 0] in its
left-hand side that makes it independent of s (it then says the same as (6.23) and does
not test detectability).  The corrected (6.24), without that row, is evaluated too; the
design uses the deciding forms: solvability of X2 Σ = Ψ2 ("(6.48)", in the form
rank [Σ; Ψ2] = rank Σ of the text before (6.48)) and detectability of (F22, G2)
((6.52), with the dimension p − r̃).
"""

from __future__ import annotations

import numpy as np

from ..conditions import Condition, Form, Role, rank_equality, theorem2_conditions
from ..systems import DescriptorSystem
from . import core
from .backends import ExactOps, FloatOps, block
from .record import Residual, unit
from .spec import Skeleton, Spec

__all__ = ["SPEC", "DescriptorSpec", "design", "conditions", "exact_design", "solve_Au"]


def solve_Au(E, A, ops, Y=None):
    """A_u with A = E A_u (6.25): E⁺A, plus (I − E⁺E) Y when a Y is given.

    Parameters
    ----------
    E : (n, N) matrix
    A : (n, N) matrix
    ops : FloatOps or ExactOps
    Y : (N, N) matrix, optional
        Selects another solution.

    Returns
    -------
    (N, N) matrix
    """
    Ep = ops.pinv(E)
    Au = Ep @ A
    if Y is not None:
        Au = Au + (ops.eye(E.shape[1]) - Ep @ E) @ ops.asmatrix(Y)
    return Au


class DescriptorSpec(Spec):
    """Chapter 6 on the design core (module docstring)."""

    kind = "descriptor"
    chapter = "ch6"
    title = "sliding mode functional observer for the descriptor system (6.2)"
    system_class = DescriptorSystem
    error_sign, gamma_sign = +1, -1
    thesis_labels = {Role.SOLVABILITY: "(6.23)", Role.DETECTABILITY: "(6.24)"}
    deciding_labels = {Role.SOLVABILITY: "(6.48)", Role.DETECTABILITY: "(6.52)"}
    n22_label = "N22 = F22 - Z2 G2 (6.56b)"
    observer_names = ("N", "J", "H", "M", "P", "T", "K")
    feedthrough = "M"
    input_channels = (("y", "J"), ("u", "H"), ("sgn", "Gamma"))
    surface_name = "K"
    input_forms = (
        (("E", "A", "B", "C", "L"), "from_matrices"),
        (("Abar", "B", "D", "Cbar", "W", "L"), "from_unknown_input"),
    )
    exposed_extras = ("Au",)
    error_definition = "e = z^ - z, z = L x   (6.3c)"
    observer_equations = ("xi' = N xi + J y + H u + Gamma sgn(e_y)   (6.3a)", "z^ = xi + M y   (6.3b)")
    surface_equation = (
        "e_y = K_surface e = K_surface z^ - G y; sliding surface e_y = 0   (6.4), (6.12) with e of (6.3c)"
    )
    error_dynamics = (
        "[e_y; e_1] = Q e: e_y' = N11 e_y + N12 e_1 + Gamma1 sgn(e_y), e_1' = N21 e_y + N22 e_1, "
        "N_ij the blocks of Q N Q^T; Gamma1 = -sliding_gain I is stabilising   (6.20)"
    )
    reaching_label = "(6.19)"
    legend_entries = {
        "N": ("observer state matrix (p x p)", "(6.3a); N P E + J C - P A = 0 (6.16)"),
        "J": ("gain on the output y", "(6.3a); J = T + N M (6.36c,e)"),
        "H": ("gain on the known input u", "(6.3a); H = P B (6.17)"),
        "M": ("feedthrough of y into the estimate", "(6.3b) z^ = xi + M y; P E + M C = L (6.18)"),
        "P": (
            "Theorem 1's P: xi - P E x -> 0 (E is the plant's E of (6.2), not an observer matrix)",
            "(6.6a), (6.16)-(6.18)",
        ),
        "T": ("T = J - N M, an unknown of (6.34)/(6.35)", "(6.36c), (6.36e)"),
        "K": (
            "the thesis' K: the sliding-surface selector [I 0] of (6.11), mapped to z (= K_surface)",
            "(6.4), (6.11)",
        ),
    }

    def unknowns(self, s):
        """[M T P] of (6.34)/(6.35): column widths r, r, n."""
        return [("M", s.r), ("T", s.r), ("P", s.n)]

    def design_options(self):
        return ("Au_free",)

    def skeleton(self, s, L, ops, Au_free=None):
        """Σ (6.36a), Ψ = [Ψ1; Ψ2] (6.36b,d), Φ = [C A_u; C; 0] S1 (6.51), Λ = L A_u S1 (6.28)."""
        m = ops.matrices(s)
        E, A, C = (ops.asmatrix(m[k]) for k in ("E", "A", "C"))
        Lx = ops.asmatrix(L)
        n, Nn = E.shape
        r, p = C.shape[0], Lx.shape[0]
        Au = solve_Au(E, A, ops, Au_free)
        S1 = ops.pinv(Lx)  # (6.27): S = [L⁺, I − L⁺L]
        S2 = ops.eye(Nn) - S1 @ Lx
        Z = ops.zeros
        Sigma = block(ops, [[C @ Au @ S2, C], [C @ S2, Z(r, Nn)], [Z(n, Nn), E]])
        Psi = ops.hstack(Lx @ Au @ S2, Lx)
        Phi = ops.vstack(C @ Au @ S1, C @ S1, Z(n, p))
        return Skeleton(Sigma, Psi, Lx @ Au @ S1, Phi, dict(Au=Au, B=ops.asmatrix(m["B"])))

    def assemble(self, s, N, X, ops, sk, L):
        """J = T + N M (6.36c,e), H = P B (6.17)."""
        return dict(J=X["T"] + N @ X["M"], H=X["P"] @ sk.extras["B"])

    def residual_terms(self, s, m):
        """Theorem 1's (6.16)–(6.18)."""
        N, J, H, M, P = (m[k] for k in ("N", "J", "H", "M", "P"))
        u = unit(s.L, np.hstack([s.A, s.B]), over=s.E)  # the size of P·(data): L/E times the data
        return {
            "(6.16)": Residual(((N, P, s.E), (J, s.C), (-P, s.A)), u),
            "(6.17)": Residual(((H,), (-P, s.B)), u),
            "(6.18)": Residual(((P, s.E), (M, s.C), (-s.L,)), unit(s.L)),
        }

    def printed_conditions(self, s, part, *, exact, rtol):
        """(6.23) and (6.24) as printed, the corrected (6.24) and (6.48) as printed."""
        L2x = _exact_L2(s, part) if exact else None
        b = _theorem2_blocks(s, part.L2, FloatOps())
        bx = None if L2x is None else _theorem2_blocks(s, L2x, ExactOps)
        printed = theorem2_conditions(
            b, bx, ("(6.23)", "(6.24)"), "as printed", l2row_in_condition2=True, rtol=rtol, domain=s.domain
        )
        corrected = theorem2_conditions(
            b,
            bx,
            ("(6.23)", "(6.24) corrected"),
            "corrected: no [L2 0] row in the LHS",
            rtol=rtol,
            forms=(Form.CORRECTED, Form.CORRECTED),
            domain=s.domain,
        )[1]
        return printed + [corrected, _printed_6_48(s, part, rtol)]


def _printed_6_48(s, part, rtol) -> Condition:
    """(6.48) as printed: its LHS carries an extra row [L2 0] (cf. rank [Ψ2; Σ] = rank Σ
    in the text before it)."""
    sk = SPEC.skeleton(s, part.Q @ s.L, FloatOps(rtol))
    S = np.asarray(sk.Sigma)
    P2 = np.asarray(sk.Psi)[part.r_tilde :]
    L2row = np.hstack([part.L2, np.zeros((part.L2.shape[0], s.N))])
    return rank_equality(
        "(6.48) as printed",
        "rank [Psi2; Sigma; L2 0] = rank Sigma",
        np.vstack([P2, S, L2row]),
        S,
        rtol=rtol,
        role=Role.SOLVABILITY,
        form=Form.PRINTED,
    )


def _exact_L2(s, part):
    Lx = core.exact_functional(s, part)
    return None if Lx is None else Lx[part.r_tilde :, :]


def _theorem2_blocks(s: DescriptorSystem, L2, ops):
    m = ops.matrices(s)
    E, A, C = (ops.asmatrix(m[k]) for k in ("E", "A", "C"))
    Au = solve_Au(E, A, ops)
    n, Nn = E.shape
    r = C.shape[0]
    L2 = ops.asmatrix(L2)
    k = L2.shape[0]
    Z = ops.zeros
    core_ = block(ops, [[C @ Au, C], [C, Z(r, Nn)], [Z(n, Nn), E]])
    return dict(
        core=core_,
        L2A=ops.hstack(L2 @ Au, L2),
        L2row=ops.hstack(L2, Z(k, Nn)),
        sX=ops.hstack(L2, Z(k, Nn)),
        s0=ops.hstack(-L2 @ Au, -L2),
    )


SPEC = DescriptorSpec()


def design(
    system: DescriptorSystem,
    *,
    poles=None,
    Z1=None,
    Z2=None,
    tol=None,
    sliding_gain=None,
    Gamma1=None,
    exact: bool = False,
    Au_free=None,
):
    """The 10-step Design Algorithm of §6.3 (see :func:`replication.observers.core.design`).

    Parameters
    ----------
    system : DescriptorSystem
    poles, Z1, Z2, tol, sliding_gain, Gamma1, exact
        As in :func:`replication.observers.core.design`; Γ1 = −sliding_gain·I.
    Au_free : (N, N) array_like, optional
        Selects the solution A_u = E⁺A + (I − E⁺E) Au_free of A = E A_u (6.25).

    Returns
    -------
    ObserverDesign
        With N, J, H, M, P, T, K, Gamma, Au and F11 … Z2.

    Raises
    ------
    ObserverDoesNotExist
        (6.48) (solvability, the form of (6.23)) or (6.52) (detectability, the corrected
        (6.24)) fails.
    InvalidSystem, NumericallyUnreliable
    """
    opts = {} if Au_free is None else dict(Au_free=Au_free)
    return core.design(
        SPEC, system, poles=poles, Z1=Z1, Z2=Z2, tol=tol, sliding_gain=sliding_gain, Gamma1=Gamma1, exact=exact, **opts
    )


def conditions(system: DescriptorSystem, *, exact: bool = False, rtol=None) -> list[Condition]:
    """Theorem 2 as printed ((6.23), (6.24)), the corrected (6.24), (6.48) as printed and
    the deciding forms (6.48) and (6.52).

    Parameters
    ----------
    system : DescriptorSystem
    exact : bool
    rtol : float, optional

    Returns
    -------
    list of Condition
    """
    return core.conditions(SPEC, system, exact=exact, rtol=rtol)


def exact_design(system: DescriptorSystem, Z1=None, Z2=None) -> dict:
    """The algorithm over the rationals (Z1 = Z2 = 0 by default, as in §6.4).

    Returns
    -------
    dict
        Exact F11 … G2, Z1, Z2, N, M, T, P, J, H, Au, G.

    Parameters
    ----------
    system : object
        Rational data, L in the thesis' form.
    Z1, Z2 : matrix, optional
        Default zero.
    """
    return core.exact_design(SPEC, system, Z1, Z2)
