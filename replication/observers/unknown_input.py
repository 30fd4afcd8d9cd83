"""Chapter 4: sliding mode functional observer for systems with unknown inputs.

System (4.1)–(4.3): x' = A x + B u + D v, y = C x, z = L x (v unknown).  Observer
(4.4)–(4.6):

    w' = N w + J y + H u + Γ sgn(K e),   ẑ = w + E y,   e = z − ẑ,

with P = L − E C (4.13).  Theorem 1 asks for (4.16)–(4.20); Theorem 2 (4.45) for their
solvability, Theorem 3 (4.48) for a Hurwitz N22.  On the design core the chapter is:
unknowns X = [E K] (4.29c)/(4.38c) with K = J − N E (4.30)/(4.39); Σ = [C Ā, C D; C̄, 0]
(4.31) with Ā = A(I − L⁺L), C̄ = C(I − L⁺L) (4.32)–(4.33); Ψ = [L Ā, L D]; Φ = [C A L⁺; C L⁺]
and Λ = L A L⁺ ((4.29a,b), (4.38a,b)); then J = K + N E, P = L − E C (4.24), H = P B (4.25).

Notation: Chapter 4 uses K twice — for the sliding-surface selector [I 0] (4.11) and for
J − N E (4.30).  The design's ``K`` is the latter (it is what §4.4.4 prints); the selector
is ``K_surface``.  The observer (4.4) writes sgn(M e) with M ∈ R^{p̃×p}, which is the same
selector.  The sign convention is the chapter's: e = z − ẑ, so a stabilising Γ1 is
positive ((4.21a): ė_y = N11 e_y + N12 e_1 − Γ1 sgn e_y); Γ1 = +sliding_gain · I.

Special cases stated after the Design Algorithm (checked, not assumed, by the
Chapter 4 example): with L = I and D = 0 the observer is Utkin's; with L = I, D ≠ 0 and
no sliding part (L2 = L), Theorem 2 becomes the matching condition (4.51) and Theorem 3
the condition (4.52) — printed with "n + m", which :func:`special_case_conditions`
evaluates as printed and with n + q.
"""

from __future__ import annotations

import numpy as np

from .. import linalg
from ..conditions import Condition, Form, Role, crhp_rank_equality, rank_equality, region_text, theorem2_conditions
from ..lazy import lazy_import
from ..systems import UnknownInputSystem
from . import core
from .backends import ExactOps, FloatOps, block
from .record import Residual, unit
from .spec import Skeleton, Spec

sp = lazy_import("sympy")

__all__ = ["SPEC", "UnknownInputSpec", "design", "conditions", "exact_design", "special_case_conditions"]


class UnknownInputSpec(Spec):
    """Chapter 4 on the design core (module docstring)."""

    kind = "unknown-input"
    chapter = "ch4"
    title = "sliding mode functional observer for the unknown-input system (4.1)"
    system_class = UnknownInputSystem
    error_sign, gamma_sign = -1, +1
    thesis_labels = {Role.SOLVABILITY: "(4.45)", Role.DETECTABILITY: "(4.48)"}
    deciding_labels = {Role.SOLVABILITY: "(4.41)", Role.DETECTABILITY: "(4.43b)"}
    n22_label = "N22 = F22 - Z2 G2 (4.43b)"
    observer_names = ("N", "J", "H", "E", "P", "K")
    feedthrough = "E"
    input_channels = (("y", "J"), ("u", "H"), ("sgn", "Gamma"))
    input_forms = ((("A", "B", "C", "D", "L"), "from_matrices"),)
    error_definition = "e = z - z^, z = L x   (4.6)"
    observer_equations = ("w' = N w + J y + H u + Gamma sgn(e_y)   (4.4)", "z^ = w + E y   (4.5)")
    surface_equation = "e_y = K_surface e = G y - K_surface z^; sliding surface e_y = 0   (4.7), (4.12)"
    error_dynamics = (
        "[e_y; e_1] = Q e: e_y' = N11 e_y + N12 e_1 - Gamma1 sgn(e_y), e_1' = N21 e_y + N22 e_1, "
        "N_ij the blocks of Q N Q^T; Gamma1 = +sliding_gain I is stabilising   (4.21)"
    )
    reaching_label = "(4.20)"
    legend_entries = {
        "N": ("observer state matrix (p x p)", "(4.4); P A - N P - J C = 0 (4.17)"),
        "J": ("gain on the output y", "(4.4); J = K + N E (4.30), (4.39)"),
        "H": ("gain on the known input u", "(4.4); H = P B (4.18)"),
        "E": ("feedthrough of y into the estimate (an observer matrix, not a plant matrix)", "(4.5) z^ = w + E y"),
        "P": ("P = L - E C: w -> P x; P D = 0 decouples the unknown input", "(4.13), (4.17)-(4.19)"),
        "K": (
            "K = J - N E, an unknown of (4.29c)/(4.38c); NOT the sliding-surface selector (that is K_surface)",
            "(4.30), (4.39)",
        ),
    }

    def unknowns(self, s):
        """[E K] of (4.29c)/(4.38c): column widths r, r."""
        return [("E", s.r), ("K", s.r)]

    def disturbance(self, s, ops):
        """D of (4.1) (Chapter 5 and §2.2.3 have none)."""
        return ops.asmatrix(ops.matrices(s)["D"])

    def skeleton(self, s, L, ops):
        """Σ (4.31), Ψ = [L Ā, L D] ((4.29c), (4.38c)), Φ = [C A L⁺; C L⁺], Λ = L A L⁺."""
        m = ops.matrices(s)
        A, C = ops.asmatrix(m["A"]), ops.asmatrix(m["C"])
        D = self.disturbance(s, ops)
        Lx = ops.asmatrix(L)
        n, r, q = A.shape[0], C.shape[0], D.shape[1]
        Lp = ops.pinv(Lx)  # L⁺ = [M1 M2] (4.28)
        S2 = ops.eye(n) - Lp @ Lx
        Abar, Cbar = A @ S2, C @ S2  # (4.32), (4.33)
        Sigma = block(ops, [[C @ Abar, C @ D], [Cbar, ops.zeros(r, q)]])  # (4.31)
        Psi = ops.hstack(Lx @ Abar, Lx @ D)
        Phi = ops.vstack(C @ A @ Lp, C @ Lp)
        return Skeleton(Sigma, Psi, Lx @ A @ Lp, Phi, dict(B=ops.asmatrix(m["B"]), C=C))

    def sigma_scale(self, s, sk):
        """‖[C A, C D; C, 0]‖₂: Σ (4.31) is this matrix times diag(I − L⁺L, I)."""
        D = self.disturbance(s, FloatOps())
        core_ = np.block([[s.C @ s.A, s.C @ D], [s.C, np.zeros((s.r, D.shape[1]))]])
        return float(np.linalg.norm(core_, 2)) if core_.size else 0.0

    def sigma_blocks(self, s):
        """C A, C D and C: Σ (4.31) stacks C A over C (their ratio is the time unit's) next to
        C D (the unknown input's unit)."""
        D = self.disturbance(s, FloatOps())
        blocks = (("C A", s.C @ s.A), ("C D", s.C @ D), ("C", s.C))
        return tuple((name, float(np.linalg.norm(M, 2)) if M.size else 0.0) for name, M in blocks)

    def assemble(self, s, N, X, ops, sk, L):
        """J = K + N E ((4.30), (4.39)), P = L − E C (4.24), H = P B (4.25)."""
        P = ops.asmatrix(L) - X["E"] @ sk.extras["C"]
        return dict(J=X["K"] + N @ X["E"], P=P, H=P @ sk.extras["B"])

    def residual_terms(self, s, m):
        """Theorem 1's (4.17)–(4.19), and P = L − E C (4.13) itself."""
        N, J, H, E, P = (m[k] for k in ("N", "J", "H", "E", "P"))
        D = self.disturbance(s, FloatOps())
        u = unit(s.L, np.hstack([s.A, s.B, D]))  # the size of P·(data): L times the data
        return {
            "(4.17)": Residual(((P, s.A), (-N, P), (-J, s.C)), u),
            "(4.18)": Residual(((H,), (-P, s.B)), u),
            "(4.19)": Residual(((P, D),), u),
            "(4.13)": Residual(((P,), (-s.L,), (E, s.C)), unit(s.L)),
        }

    def printed_conditions(self, s, part, *, exact, rtol):
        """Theorem 2 (4.45) and Theorem 3 (4.48) as printed."""
        L2x = _exact_L2(s, part) if exact else None
        bx = None if L2x is None else self.theorem_blocks(s, L2x, ExactOps)
        return theorem2_conditions(
            self.theorem_blocks(s, part.L2, FloatOps()),
            bx,
            (self.thesis_labels[Role.SOLVABILITY], self.thesis_labels[Role.DETECTABILITY]),
            "as printed",
            rtol=rtol,
            domain=s.domain,
        )

    def theorem_blocks(self, s, L2, ops):
        """Row blocks of (4.45)/(4.48): core [CA CD; C 0], [L2 A, L2 D], [L2 0] and the pencil row."""
        m = ops.matrices(s)
        A, C = ops.asmatrix(m["A"]), ops.asmatrix(m["C"])
        D = self.disturbance(s, ops)
        L2 = ops.asmatrix(L2)
        k, r, q = L2.shape[0], C.shape[0], D.shape[1]
        Z = ops.zeros
        return dict(
            core=block(ops, [[C @ A, C @ D], [C, Z(r, q)]]),
            L2A=ops.hstack(L2 @ A, L2 @ D),
            L2row=ops.hstack(L2, Z(k, q)),
            sX=ops.hstack(L2, Z(k, q)),
            s0=ops.hstack(-L2 @ A, -L2 @ D),
        )


def _exact_L2(s, part):
    Lx = core.exact_functional(s, part)
    return None if Lx is None else Lx[part.r_tilde :, :]


SPEC = UnknownInputSpec()


def design(
    system: UnknownInputSystem,
    *,
    poles=None,
    Z1=None,
    Z2=None,
    tol=None,
    sliding_gain=None,
    Gamma1=None,
    exact: bool = False,
):
    """The 11-step Design Algorithm of §4.3 (see :func:`replication.observers.core.design`).

    Parameters
    ----------
    system : UnknownInputSystem
    poles, Z1, Z2, tol, sliding_gain, Gamma1, exact
        As in :func:`replication.observers.core.design`; Γ1 = +sliding_gain·I (step 11).

    Returns
    -------
    ObserverDesign
        With N, J, H, E, P, K (= J − N E), Gamma, K_surface and F11 … Z2.

    Raises
    ------
    ObserverDoesNotExist
        (4.41) (the solvable form of (4.45)) or (4.43b) (detectability of (F22, G2), the
        content of (4.48)) fails.
    InvalidSystem, NumericallyUnreliable
    """
    return core.design(
        SPEC, system, poles=poles, Z1=Z1, Z2=Z2, tol=tol, sliding_gain=sliding_gain, Gamma1=Gamma1, exact=exact
    )


def conditions(system: UnknownInputSystem, *, exact: bool = False, rtol=None) -> list[Condition]:
    """Theorem 2 (4.45) and Theorem 3 (4.48) as printed, and the deciding forms (4.41)
    and (4.43b) (detectability of (F22, G2)).

    Parameters
    ----------
    system : UnknownInputSystem
    exact : bool
    rtol : float, optional

    Returns
    -------
    list of Condition
    """
    return core.conditions(SPEC, system, exact=exact, rtol=rtol)


def exact_design(system: UnknownInputSystem, Z1=None, Z2=None) -> dict:
    """The algorithm over the rationals (Z1 = 0 and Z2 = 0 by default).

    Parameters
    ----------
    system : UnknownInputSystem
        Rational data, L in the form (4.9).
    Z1, Z2 : matrix, optional

    Returns
    -------
    dict
        Exact F11 … G2, Z1, Z2, N, E, K, J, P, H, G.
    """
    return core.exact_design(SPEC, system, Z1, Z2)


def special_case_conditions(system: UnknownInputSystem, rtol=None) -> list[Condition]:
    """The special case L = I, D ≠ 0 without sliding part (L2 = L) of §4.3.

    Evaluates (4.45) and (4.48) with L2 = L = I (all of L as the non-sliding part), the
    matching condition (4.51) Rank(CD) = Rank(D), and (4.52)
    Rank [sI − A, D; C, 0] = target for all Re s ≥ 0 both as printed (target n + m, m
    the number of known inputs) and with n + q (q the number of unknown inputs).

    Parameters
    ----------
    system : UnknownInputSystem
        With L = I_n.
    rtol : float, optional

    Returns
    -------
    list of Condition
        "(4.45) with L2 = I", "(4.48) with L2 = I", "(4.51)", "(4.52) as printed",
        "(4.52) with n + q".

    Raises
    ------
    InvalidSystem
        L is not the identity.
    """
    from ..errors import InvalidSystem

    n, m, q = system.n, system.B.shape[1], system.q
    if system.L.shape != (n, n) or not np.array_equal(system.L, np.eye(n)):
        raise InvalidSystem("the special case of (4.51)-(4.52) is stated for L = I_n")
    b = SPEC.theorem_blocks(system, np.eye(n), FloatOps())
    bx = SPEC.theorem_blocks(system, sp.eye(n), ExactOps) if system.exact is not None else None
    out = theorem2_conditions(
        b, bx, ("(4.45) with L2 = I", "(4.48) with L2 = I"), "special case L = L2 = I", rtol=rtol, domain=system.domain
    )
    C, D, A = system.C, system.D, system.A
    out.append(rank_equality("(4.51)", "matching condition Rank(CD) = Rank(D)", C @ D, D, rtol=rtol))
    X = np.block([[np.eye(n), np.zeros((n, q))], [np.zeros((system.r, n + q))]])
    Y = np.block([[A, -D], [-C, np.zeros((system.r, q))]])
    for label, target in (("(4.52) as printed", n + m), ("(4.52) with n + q", n + q)):
        ref = np.eye(target)  # a constant matrix of the target rank
        kw = dict(rtol=rtol, form=Form.PRINTED if "printed" in label else Form.CORRECTED, domain=system.domain)
        text = region_text(f"Rank [sI - A, D; C, 0] = {target} for all Re s >= 0", system.domain)
        c = crhp_rank_equality(label, text, X, Y, ref, **kw)
        if not c.reliable:  # settle it over the rationals (the float data, exactly)
            Xe, Ye, Re = (
                sp.Matrix(M.shape[0], M.shape[1], [sp.Rational(float(v)) for v in M.flat]) for M in (X, Y, ref)
            )
            c = crhp_rank_equality(label, text, X, Y, ref, X_exact=Xe, Y_exact=Ye, rhs_exact=Re, **kw)
        out.append(c)
    return out
