"""Chapter 5's Lyapunov LMI in discrete time (Stein form), beside the continuous one.

For x[k+1] = A x[k] + f(x[k], u[k]) + B u[k] the observer ω[k+1] = N ω[k] + J y[k] +
P f([y; ẑ], u) + P B u[k] + (switching) has the error of (5.11) with the shift for the
derivative; on the sliding surface e_y ≡ 0 (discrete equivalent control) it reduces to the
analogue of (5.43),

    e_1[k+1] = N22 e_1[k] + Pq f̃[k],    N22 = F22 − Z2 G2,  Pq = P1 − Z2 P2,
    ‖f̃[k]‖ ≤ γ ‖e_1[k]‖                 (Condition B (5.19): ‖ξ − ξ̂‖ = ‖e‖ = ‖e_1‖ there).

**Derivation.**  With V = e_1ᵀ R e_1, R = Rᵀ > 0, the difference along the error is

    ΔV = (N22 e + Pq f̃)ᵀ R (N22 e + Pq f̃) − eᵀ R e.

Since β(γ²‖e‖² − ‖f̃‖²) ≥ 0 for every β ≥ 0 under (5.19), ΔV < 0 for every admissible f̃
and e ≠ 0 if (S-procedure; lossless for one quadratic constraint)

    [N22 Pq]ᵀ R [N22 Pq] − diag(R − βγ² I, β I) < 0.

By the Schur complement with respect to R > 0 and with T = R Z2 (so R N22 = R F22 − T G2,
R Pq = R P1 − T P2), this is linear in (R, T, β):

    M = [ −R + βγ² I_(p−p̃)     0           (R F22 − T G2)ᵀ ]
        [  0                  −β I_n       (R P1 − T P2)ᵀ  ]  < 0,    R > 0.
        [  R F22 − T G2        R P1 − T P2   −R            ]

The continuous (5.20) (derived form, :mod:`replication.observers.lipschitz`) splits the
cross terms with two multipliers β1, β2; the Stein form cannot (the cross term is
quadratic in Pq), and needs none: one multiplier is exact here.  For γ = 0 the LMI is
feasible iff (F22, G2) is detectable in discrete time (take β large), the discrete
counterpart of (5.44).  As in the continuous case the LMI is solved with cvxpy and
Clarabel, strictly, with an explicit margin t — maximise t subject to R ≼ I, R ≽ t I,
β ≥ t, M ≼ −t I — feasible iff t > ``LMI_MARGIN``, and re-checked by eigenvalues.  The
problem is reduced first without changing its feasible set or its optimal t: T enters only
through T [G2 P2] (T ↦ T U, U a basis of their column space) and [P1; Uᵀ P2] only through
its Gram matrix (``lipschitz.compressed``), so the solver's matrix does not grow with n.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from ..conditions import Condition
from ..errors import NotCertified, NumericallyUnreliable
from ..formatting import fmt_num
from .lipschitz import compressed, lmi_decision, margin_problem, recheck, reduced_blocks, solve_clarabel
from .stabilisation import Stabilisation, StabilisationContext

__all__ = [
    "STEIN_LABEL",
    "stein_lmi_matrix",
    "solve_stein_lmi",
    "stein_condition",
    "stein_conditions",
    "SteinLMI",
    "difference_bound",
]

STEIN_LABEL = "(5.20) Stein form"


def stein_lmi_matrix(R, T, beta, F22, G2, P1, P2, gamma):
    """The Stein-form LMI matrix M(R, T, β) of the module docstring (numpy or cvxpy).

    Parameters
    ----------
    R : matrix or cvxpy expression
        (p − p̃) × (p − p̃), symmetric.
    T : matrix or cvxpy expression
        T = R Z2, (p − p̃) × k.
    beta : float or cvxpy expression
        The S-procedure multiplier.
    F22, G2, P1, P2 : ndarray
        (5.22)–(5.24): N22 = F22 − Z2 G2, Pq = P1 − Z2 P2.
    gamma : float
        Lipschitz constant of (5.19).

    Returns
    -------
    matrix or cvxpy expression
        Square, of size 2 (p − p̃) + (columns of P1).
    """
    import cvxpy as cp

    m, n = F22.shape[0], P1.shape[1]
    expr = isinstance(R, cp.Expression) or isinstance(T, cp.Expression) or isinstance(beta, cp.Expression)
    RN, RP = R @ F22 - T @ G2, R @ P1 - T @ P2
    rows = [
        [-R + gamma**2 * beta * np.eye(m), np.zeros((m, n)), RN.T],
        [np.zeros((n, m)), -beta * np.eye(n), RP.T],
        [RN, RP, -R],
    ]
    return cp.bmat(rows) if expr else np.block(rows)


def _reduced(G2, P1, P2):
    """(Uᵀ G2 … as G2, P1 and Uᵀ P2 compressed jointly, U): the Stein LMI's data in its
    smallest equivalent form (module docstring)."""
    G2r, _, _, U = reduced_blocks(G2, P1, P2)
    W = compressed(np.vstack([P1, U.T @ P2]))
    m = P1.shape[0]
    return G2r, W[:m], W[m:], U


def solve_stein_lmi(F22, G2, P1, P2, gamma) -> dict:
    """Solve the Stein-form LMI with cvxpy + Clarabel (module docstring); re-check by eigenvalues.

    Parameters
    ----------
    F22, G2, P1, P2 : ndarray
    gamma : float

    Returns
    -------
    dict
        status, feasible (t > LMI_MARGIN and the re-check holds), margin t, R, T, beta,
        Z2 = R⁻¹ T, max_eig_M, min_eig_R (re-checked on the full matrix), n22_radius
        (spectral radius of F22 − Z2 G2).
    """
    m, k = F22.shape[0], G2.shape[0]
    if m == 0:
        return dict(
            status="vacuous (p - r~ = 0: no e_1)",
            feasible=True,
            margin=float("inf"),
            vacuous=True,
            R=np.zeros((0, 0)),
            T=np.zeros((0, k)),
            beta=1.0,
            Z2=np.zeros((0, k)),
            max_eig_M=None,
            min_eig_R=None,
            n22_radius=0.0,
        )
    G2r, P1c, P2c, U = _reduced(G2, P1, P2)
    reduced = partial(stein_lmi_matrix, F22=F22, G2=G2r, P1=P1c, P2=P2c, gamma=gamma)
    prob, R, Tr, (beta,), t = margin_problem(reduced, m, U.shape[1], 1)
    failure = solve_clarabel(prob, t)
    if failure is not None:
        return dict(status=failure, feasible=False, margin=None)
    full = partial(stein_lmi_matrix, F22=F22, G2=G2, P1=P1, P2=P2, gamma=gamma)
    sol = recheck(full, prob.status, float(t.value), R.value, Tr.value @ U.T, dict(beta=float(beta.value)))
    Z2 = sol["Z2"]
    sol["n22_radius"] = float(np.max(np.abs(np.linalg.eigvals(F22 - Z2 @ G2)))) if Z2 is not None else None
    return sol


def difference_bound(sol: dict, F22, G2, P1, P2, e, f) -> float:
    """ΔV = (N22 e + Pq f)ᵀ R (N22 e + Pq f) − eᵀ R e at the certificate (for checks by sampling).

    Parameters
    ----------
    sol : dict
        From :func:`solve_stein_lmi` (feasible).
    F22, G2, P1, P2 : ndarray
    e : (p − p̃,) array_like
    f : (n,) array_like
        A nonlinearity difference f̃ (admissible when ‖f‖ ≤ γ‖e‖).

    Returns
    -------
    float
    """
    R, Z2 = sol["R"], sol["Z2"]
    nxt = (F22 - Z2 @ G2) @ np.asarray(e, dtype=float) + (P1 - Z2 @ P2) @ np.asarray(f, dtype=float)
    e = np.asarray(e, dtype=float)
    return float(nxt @ R @ nxt - e @ R @ e)


def stein_condition(sol: dict, gamma: float) -> Condition:
    """The Stein-form LMI as a Condition (role LMI, deciding form).

    Parameters
    ----------
    sol : dict
        From :func:`solve_stein_lmi`.
    gamma : float

    Returns
    -------
    Condition
    """
    return lmi_decision(
        sol,
        STEIN_LABEL,
        f"Stein-form LMI of Condition C (discrete time) for gamma = {fmt_num(gamma)}",
        ("beta",),
        (("spectral radius of N22", "n22_radius"),),
        depth=False,
    )


class SteinLMI:
    """Z2 = R⁻¹ T from the Stein-form LMI: the discrete-time stabilisation strategy of Ch. 5.

    The counterpart of ``lipschitz.LipschitzLMI`` with the same interface, so that a
    domain-aware core can pick it for a discrete-time Lipschitz system.

    Parameters
    ----------
    gamma : float
        Lipschitz constant of (5.19).
    """

    def __init__(self, gamma: float):
        self.gamma = float(gamma)

    def stabilise(self, ctx: StabilisationContext) -> Stabilisation:
        """Solve the LMI; refuse if it is infeasible or too narrow to trust.

        Parameters
        ----------
        ctx : StabilisationContext
            With ``extras`` P1, P2 (as for the continuous LMI).

        Returns
        -------
        Stabilisation

        Raises
        ------
        NotCertified
            The LMI has no solution with margin: no Lyapunov certificate, which is sufficient
            only, so existence stays open (as for the continuous LMI: exit 5, never "does not
            exist").
        NumericallyUnreliable
            Feasible only by a margin too small to trust.
        """
        sol = solve_stein_lmi(ctx.F22, ctx.G2, ctx.extras["P1"], ctx.extras["P2"], self.gamma)
        cond = stein_condition(sol, self.gamma)
        if not cond.holds:
            raise NotCertified(
                f"not certified: (5.39) and (5.44) hold on |z| >= 1, but the Stein-form LMI "
                f"({STEIN_LABEL}, sufficient only) has no solution with margin for gamma = "
                f"{fmt_num(self.gamma)}: {cond.detail}",
                cond,
            )
        if not cond.reliable:
            raise NumericallyUnreliable(
                f"the LMI {STEIN_LABEL} is feasible only by a margin too small to trust: {cond.detail}", cond
            )
        N22 = ctx.F22 - sol["Z2"] @ ctx.G2
        cert = {k: sol[k] for k in ("R", "T", "beta", "max_eig_M", "min_eig_R")}
        return Stabilisation(
            "LMI (5.20) in Stein form, cvxpy + Clarabel, re-checked by eigenvalues",
            sol["Z2"],
            N22,
            (),
            tuple(complex(z) for z in np.linalg.eigvals(N22)),
            (),
            str(sol["status"]),
            float(sol["margin"]),
            cert,
            cond,
        )


def stein_conditions(system, rtol=None) -> list[Condition]:
    """Condition C of a discrete-time Lipschitz system: the Stein-form LMI for its γ, solved
    on the blocks the design computes (``lipschitz.lmi_data``); the deciding form (the printed
    (5.20) is continuous-time and not evaluated).

    Parameters
    ----------
    system : LipschitzSystem
        With ``dt``.
    rtol : float, optional

    Returns
    -------
    list of Condition
    """
    from .lipschitz import lmi_data

    b, _ = lmi_data(system, rtol)
    return [stein_condition(solve_stein_lmi(b["F22"], b["G2"], b["P1"], b["P2"], system.gamma), system.gamma)]
