"""Chapter 3: sliding mode functional observer for neutral-type delay systems.

System (3.1), observer (3.2):

    ξ' = N ξ + J y + J_d y(t − τ) + H u + Γ sgn(K e),   ẑ = ξ + M y,   e = ẑ − z.

The plant is first written in the descriptor form (3.5) with x = [x̃; x̃'] ∈ R^{2n}:
E = [Ẽ 0], A = [Ã 0], A_d = [Ã_d F̃], C = [C̃ 0], L = [L̃ 0].  Theorem 1 asks for
(3.15)–(3.19); Theorem 2 states when they are solvable.  This module is the chapter's
:class:`~replication.observers.spec.Spec`: Σ, Ψ of (3.40), Φ of (3.50), Λ = L A_u S1 of
(3.29); unknowns X = [M T P J_d] (3.38)/(3.39); J = T + N M (3.33), H = P B (3.18).
Choices the thesis leaves open:

* A_u with A = (E − Ē) A_u (3.26): only its first n rows are fixed (= A); the remaining
  rows never enter (C, Ē and L vanish on the second block), so we take them zero.
* L⁺ and Σ⁺: Moore–Penrose inverses.
* Γ1 = −sliding_gain · I (step 10); sliding_gain = 1 unless given.
"""

from __future__ import annotations

import numpy as np

from ..conditions import Condition, Form, Role, theorem2_conditions
from ..systems import NeutralSystem
from . import core
from .backends import ExactOps, FloatOps, block
from .record import Residual, unit
from .spec import Skeleton, Spec

__all__ = ["SPEC", "NeutralSpec", "design", "conditions", "exact_design", "descriptor_form"]


def descriptor_form(sys: NeutralSystem, ops, L=None) -> dict:
    """The descriptor form (3.5) and the matrices of the proof of Theorem 2:
    Ē = E − I_u with I_u = [I_n 0], and A_u with A = (E − Ē) A_u (3.26).

    Parameters
    ----------
    sys : NeutralSystem
    ops : FloatOps or ExactOps
    L : (p, n) matrix, optional
        The functional L̃ to use (default the system's).

    Returns
    -------
    dict
        E, A, Ad, C, L (descriptor form, 2n columns), Iu, Ebar, Au, B.
    """
    m = ops.matrices(sys)
    n, r = sys.n, sys.r
    L_ = ops.asmatrix(m["L"] if L is None else L)
    p = L_.shape[0]
    Z = ops.zeros
    E = ops.hstack(ops.asmatrix(m["E"]), Z(n, n))
    A = ops.hstack(ops.asmatrix(m["A"]), Z(n, n))
    Ad = ops.hstack(ops.asmatrix(m["Ad"]), ops.asmatrix(m["F"]))
    C = ops.hstack(ops.asmatrix(m["C"]), Z(r, n))
    Lx = ops.hstack(L_, Z(p, n))
    Iu = ops.hstack(ops.eye(n), Z(n, n))
    Au = ops.vstack(A, Z(n, 2 * n))  # assumption ch3.Au: lower rows zero (they never enter)
    return dict(E=E, A=A, Ad=Ad, C=C, L=Lx, Iu=Iu, Ebar=E - Iu, Au=Au, B=ops.asmatrix(m["B"]))


class NeutralSpec(Spec):
    """Chapter 3 on the design core (module docstring)."""

    kind = "neutral"
    chapter = "ch3"
    title = "sliding mode functional observer for the neutral system (3.1)"
    system_class = NeutralSystem
    error_sign, gamma_sign = +1, -1
    thesis_labels = {Role.SOLVABILITY: "(3.24)", Role.DETECTABILITY: "(3.25)"}
    deciding_labels = {Role.SOLVABILITY: "(3.41)", Role.DETECTABILITY: "(3.51)"}
    n22_label = "N22 = F22 - Z2 G2 (3.61b)"
    observer_names = ("N", "J", "Jd", "H", "M", "P", "T", "K")
    feedthrough = "M"
    input_channels = (("y", "J"), ("y_delayed", "Jd"), ("u", "H"), ("sgn", "Gamma"))
    surface_name = "K"
    input_forms = ((("E", "A", "Ad", "F", "B", "C", "L"), "from_matrices"),)
    error_definition = "e = z^ - z, z = L x (the tilde L of (3.1d))   (3.2d)"
    observer_equations = ("xi' = N xi + J y + Jd y(t - tau) + H u + Gamma sgn(e_y)   (3.2a)", "z^ = xi + M y   (3.2c)")
    surface_equation = (
        "e_y = K_surface e = K_surface z^ - G y; sliding surface e_y = 0   (3.3), (3.12) with e of (3.2d)"
    )
    error_dynamics = (
        "[e_y; e_1] = Q e: e_y' = N11 e_y + N12 e_1 + Gamma1 sgn(e_y), e_1' = N21 e_y + N22 e_1, "
        "N_ij the blocks of Q N Q^T; Gamma1 = -sliding_gain I is stabilising   (3.21)"
    )
    no_discrete_form = (
        "the design works on the descriptor form (3.5), whose variable contains the derivative "
        "x~'(t), and the delay tau is not a number of samples; with a delay of d samples the discrete "
        "system is delay-free of order (d + 1) n: give that as KIND descriptor or darouach"
    )
    reaching_label = "(3.20)"
    legend_entries = {
        "N": ("observer state matrix (p x p)", "(3.2a); N P E + J C - P A = 0 (3.16)"),
        "J": ("gain on the output y", "(3.2a); J = T + N M (3.33)"),
        "Jd": ("gain on the delayed output y(t - tau)", "(3.2a); Jd C = P Ad (3.17)"),
        "H": ("gain on the known input u", "(3.2a); H = P B (3.18)"),
        "M": ("feedthrough of y into the estimate", "(3.2c) z^ = xi + M y; P E + M C = L (3.19)"),
        "P": ("Theorem 1's P: xi - P E x -> 0 (descriptor form (3.5), x = [x~; x~'])", "(3.6a), (3.16)-(3.19)"),
        "T": ("T = J - N M, an unknown of (3.38)/(3.39)", "(3.33)"),
        "K": (
            "the thesis' K: the sliding-surface selector [I 0] of (3.11), mapped to z (= K_surface)",
            "(3.3), (3.11)",
        ),
    }

    def unknowns(self, s):
        """[M T P J_d] of (3.38)/(3.39): column widths r, r, n, r."""
        return [("M", s.r), ("T", s.r), ("P", s.n), ("Jd", s.r)]

    def skeleton(self, s, L, ops):
        """Σ, Ψ of (3.40), Φ of (3.50) for all p columns, Λ = L A_u S1 of (3.29)."""
        d = descriptor_form(s, ops, L)
        n, r = s.n, s.r
        C, Au, Ebar, Ad, E, Lx = d["C"], d["Au"], d["Ebar"], d["Ad"], d["E"], d["L"]
        p = Lx.shape[0]
        S1 = ops.pinv(Lx)  # (3.28): S = [L⁺, I − L⁺L]
        S2 = ops.eye(2 * n) - S1 @ Lx
        Z = ops.zeros
        Sigma = block(
            ops,
            [
                [C @ Au @ S2, Z(r, 2 * n), C],
                [C @ S2, Z(r, 2 * n), Z(r, 2 * n)],
                [Ebar @ Au @ S2, -Ad, E],
                [Z(r, 2 * n), C, Z(r, 2 * n)],
            ],
        )  # (3.40a)
        Psi = ops.hstack(Lx @ Au @ S2, Z(p, 2 * n), Lx)  # (3.40b), (3.40c) stacked
        Phi = ops.vstack(C @ Au @ S1, C @ S1, Ebar @ Au @ S1, Z(r, p))  # (3.50) for S1 = [S11 S12]
        return Skeleton(Sigma, Psi, Lx @ Au @ S1, Phi, dict(B=d["B"]))

    def assemble(self, s, N, X, ops, sk, L):
        """J = T + N M (3.33), H = P B (3.18), K = [I 0] (3.11) in the coordinates of z."""
        return dict(J=X["T"] + N @ X["M"], H=X["P"] @ sk.extras["B"])

    def residual_terms(self, s, m):
        """Theorem 1's (3.16)–(3.19) in the descriptor form (3.5)."""
        d = descriptor_form(s, FloatOps())
        E, A, Ad, C, L = d["E"], d["A"], d["Ad"], d["C"], d["L"]
        N, J, Jd, H, M, P = (m[k] for k in ("N", "J", "Jd", "H", "M", "P"))
        u = unit(s.L, np.hstack([s.A, s.Ad, s.F, s.B]), over=s.E)  # the size of P·(data): L/E times the data
        return {
            "(3.16)": Residual(((N, P, E), (J, C), (-P, A)), u),
            "(3.17)": Residual(((Jd, C), (-P, Ad)), u),
            "(3.18)": Residual(((H,), (-P, s.B)), u),
            "(3.19)": Residual(((P, E), (M, C), (-L,)), unit(s.L)),
        }

    def printed_conditions(self, s, part, *, exact, rtol):
        """Theorem 2 as printed ((3.24), (3.25), tilde matrices) and its descriptor forms
        ((3.42), (3.52))."""
        L2 = part.L2
        L2x = _exact_L2(s, part) if exact else None
        out = theorem2_conditions(
            _tilde_blocks(s, L2, FloatOps()),
            None if L2x is None else _tilde_blocks(s, L2x, ExactOps),
            ("(3.24)", "(3.25)"),
            "as printed, tilde matrices",
            rtol=rtol,
        )
        out += theorem2_conditions(
            _descriptor_blocks(s, L2, FloatOps()),
            None if L2x is None else _descriptor_blocks(s, L2x, ExactOps),
            ("(3.42)", "(3.52)"),
            "descriptor form",
            rtol=rtol,
            forms=(Form.EQUIVALENT, Form.EQUIVALENT),
        )
        return out


def _exact_L2(s, part):
    Lx = core.exact_functional(s, part)
    return None if Lx is None else Lx[part.r_tilde :, :]


def _tilde_blocks(s: NeutralSystem, L2, ops):
    """Row blocks of (3.24)/(3.25) in the tilde matrices of (3.1)."""
    m = ops.matrices(s)
    E, A, Ad, F, C = (ops.asmatrix(m[k]) for k in ("E", "A", "Ad", "F", "C"))
    L2 = ops.asmatrix(L2)
    n, r, k = s.n, s.r, L2.shape[0]
    Z = ops.zeros
    I = ops.eye(n)
    core_ = block(
        ops,
        [
            [C @ A, Z(r, n), Z(r, n), C],
            [C, Z(r, n), Z(r, n), Z(r, n)],
            [(E - I) @ A, -Ad, -F, E],
            [Z(r, n), C, Z(r, n), Z(r, n)],
        ],
    )
    return dict(
        core=core_,
        L2A=block(ops, [[L2 @ A, Z(k, n), Z(k, n), L2]]),
        L2row=block(ops, [[L2, Z(k, n), Z(k, n), Z(k, n)]]),
        # (3.25) LHS first row: s·[L̃2 0 0 0] + [−L̃2Ã 0 0 −L̃2]
        sX=block(ops, [[L2, Z(k, n), Z(k, n), Z(k, n)]]),
        s0=block(ops, [[-L2 @ A, Z(k, n), Z(k, n), -L2]]),
    )


def _descriptor_blocks(s: NeutralSystem, L2t, ops):
    """Rows of (3.42)/(3.52) in the 2n-dimensional descriptor form."""
    d = descriptor_form(s, ops)
    n, r = s.n, s.r
    C, Au, Ebar, Ad, E = d["C"], d["Au"], d["Ebar"], d["Ad"], d["E"]
    L2 = ops.hstack(ops.asmatrix(L2t), ops.zeros(ops.asmatrix(L2t).shape[0], n))
    k = L2.shape[0]
    Z = ops.zeros
    core_ = block(
        ops,
        [[C @ Au, Z(r, 2 * n), C], [C, Z(r, 2 * n), Z(r, 2 * n)], [Ebar @ Au, -Ad, E], [Z(r, 2 * n), C, Z(r, 2 * n)]],
    )
    return dict(
        core=core_,
        L2A=block(ops, [[L2 @ Au, Z(k, 2 * n), L2]]),
        L2row=block(ops, [[L2, Z(k, 2 * n), Z(k, 2 * n)]]),
        sX=block(ops, [[L2, Z(k, 2 * n), Z(k, 2 * n)]]),
        s0=block(ops, [[-L2 @ Au, Z(k, 2 * n), -L2]]),
    )


SPEC = NeutralSpec()


def design(
    system: NeutralSystem,
    *,
    poles=None,
    Z1=None,
    Z2=None,
    tol=None,
    sliding_gain=None,
    Gamma1=None,
    exact: bool = False,
):
    """The 10-step Design Algorithm of §3.3 (see :func:`replication.observers.core.design`).

    Parameters
    ----------
    system : NeutralSystem
    poles, Z1, Z2, tol, sliding_gain, Gamma1, exact
        As in :func:`replication.observers.core.design`; Γ1 = −sliding_gain·I.

    Returns
    -------
    ObserverDesign
        With N, J, Jd, H, M, P, T, K, Gamma and F11 … Z2.

    Raises
    ------
    ObserverDoesNotExist
        (3.41) (the solvable form of (3.24)) or (3.51) (of (3.25)) fails.
    InvalidSystem, NumericallyUnreliable
    """
    d = core.design(
        SPEC, system, poles=poles, Z1=Z1, Z2=Z2, tol=tol, sliding_gain=sliding_gain, Gamma1=Gamma1, exact=exact
    )
    return d


def conditions(system: NeutralSystem, *, exact: bool = False, rtol=None) -> list[Condition]:
    """Theorem 2 as printed ((3.24), (3.25)), its descriptor forms ((3.42), (3.52)) and
    the deciding forms ((3.41), (3.51) with dimension p − r̃).

    Parameters
    ----------
    system : NeutralSystem
    exact : bool
        Also decide each condition in exact rational arithmetic.
    rtol : float, optional

    Returns
    -------
    list of Condition
    """
    return core.conditions(SPEC, system, exact=exact, rtol=rtol)


def exact_design(system: NeutralSystem, Z1=None, Z2=None) -> dict:
    """The algorithm in exact rational arithmetic (Z1 = Z2 = 0 by default, as in §3.4).

    Returns
    -------
    dict
        Exact F11 … G2, Z1, Z2, N, M, T, P, Jd, J, H, G.

    Parameters
    ----------
    system : object
        Rational data, L in the thesis' form.
    Z1, Z2 : matrix, optional
        Default zero.
    """
    return core.exact_design(SPEC, system, Z1, Z2)
