"""Chapter 5: sliding mode functional observer for Lipschitz nonlinear systems.

System (5.1): x' = A x + f(x, u) + B u, y = C x, z = L x, with f(ξ, u) Lipschitz in
ξ = [y; z] with constant γ (Condition B, (5.19)).  Observer (5.2):

    ω' = N ω + J y + P f([y; ẑ], u) + P B u + Γ sgn(K e),   ẑ = ω + E y,   e = z − ẑ,

with P = L − E C.  Its linear part is the Chapter 4 design without unknown input
(Σ = [C Ā; C̄], Ψ = L Ā, (5.25), (5.38)); what is new is how Z2 is chosen: on the
sliding surface e_y = 0 the error obeys (5.43)

    e_1' = (F22 − Z2 G2) e_1 + (P1 − Z2 P2) f̃,   ‖f̃‖ ≤ γ ‖e_1‖,

with P1 = L2 − Ψ2 Σ⁺ Ω, P2 = (I − ΣΣ⁺) Ω, Ω = [C; 0] ((5.24), (5.28)), and V = e_1ᵀ R e_1
decreases if Θ < 0 (5.51).  Derived here (and in ``symbolic/ch5_lmi.py``): by
2xᵀy ≤ xᵀx/β + β yᵀy on each of R P1 f̃ and R Z2 P2 f̃ and the Schur complement, with
T = R Z2,

    [R F22 + F22ᵀ R − T G2 − G2ᵀ Tᵀ + γ²(β1 + β2) I_(p−p̃),  R P1,   T P2  ]
    [P1ᵀ R,                                                −β1 I_n,  0    ]  < 0,   R > 0.
    [P2ᵀ Tᵀ,                                                0,     −β2 I_n]

The printed (5.20) has G2ᵀ R for F22ᵀ R and I_r for I_(p−p̃): it is not conformable for
any r ≥ 1 (:func:`printed_lmi_conforms`).  The LMI is solved with cvxpy and Clarabel,
strictly, with an explicit margin t: maximise t subject to R ≼ I (normalisation: the
LMI is homogeneous), R ≽ t I and M ≼ −t I; feasible iff t > ``LMI_MARGIN``.  The solver's
word is never taken: the assembled M and R are re-checked by their eigenvalues.

The certificate is not unique, and the maximum-margin point is not either: an interior-point
solver returns some point of the optimal face, whose T can be huge (‖Z2‖ ~ 1e11 at n = 512).
The certificate is therefore chosen by a stated criterion (:func:`least_norm_certificate`):
among the solutions with margin at least ``CERTIFICATE_MARGIN_FRACTION`` of the optimum, the one
of least ‖T‖_F + tr R — strictly convex in T, so T is unique, and R is the least one that
certifies it (Z2 = R⁻¹T then stays bounded: ‖Z2‖ ≈ 11 at n = 512, BENCH.md).
"""

from __future__ import annotations

from functools import partial

import numpy as np

from ..conditions import Condition, Form, Role
from ..errors import NotCertified, NumericallyUnreliable
from ..formatting import fmt_num
from ..systems import LipschitzSystem
from ..tolerances import EPS, LMI_MARGIN, LMI_RECHECK_RTOL, LMI_RELIABLE_FACTOR
from . import core
from .backends import FloatOps
from .record import Residual, unit
from .stabilisation import Stabilisation, StabilisationContext
from .unknown_input import UnknownInputSpec

__all__ = [
    "compressed",
    "reduced_blocks",
    "infeasibility_depth",
    "lmi_conditions",
    "SPEC",
    "LipschitzSpec",
    "LipschitzLMI",
    "design",
    "conditions",
    "lmi_blocks",
    "lmi_matrix",
    "lmi_condition",
    "solve_lmi",
    "solve_lmi_for_gamma",
    "least_norm_certificate",
    "certificate_margin",
    "printed_lmi_conforms",
    "max_feasible_gamma",
    "CERTIFICATE_MARGIN_FRACTION",
    "omega",
    "lmi_data",
    "lmi_variables",
    "margin_constraints",
    "margin_problem",
    "solve_clarabel",
    "recheck",
    "lmi_decision",
    "SOLVER_ERROR",
]

LMI_LABEL = "(5.20) derived"
#: When the solver gives no answer at γ (Clarabel fails for γ of 1e8 on the robot), the LMI is
#: solved again at γ/LMI_GAMMA_STEP, γ/LMI_GAMMA_STEP², … (at most LMI_GAMMA_STEPS times): an
#: infeasibility found at a smaller γ holds at γ, since M(γ) grows with γ.
LMI_GAMMA_STEP = 100.0
LMI_GAMMA_STEPS = 8
#: the certificate is the least-norm solution with at least this fraction of the optimal margin
#: (:func:`least_norm_certificate`): far enough inside for a well-conditioned R and a bounded T,
#: close enough to keep half the robustness of the optimum
CERTIFICATE_MARGIN_FRACTION = 0.5


def lmi_matrix(R, T, beta1, beta2, F22, G2, P1, P2, gamma):
    """The derived LMI matrix M(R, T, β1, β2) of the module docstring (numpy or cvxpy).

    Parameters
    ----------
    R, T : matrix or cvxpy expression
        R ((p−p̃) × (p−p̃), symmetric), T = R Z2 ((p−p̃) × k).
    beta1, beta2 : float or cvxpy expression
    F22, G2, P1, P2 : ndarray
    gamma : float
        Lipschitz constant of (5.19).

    Returns
    -------
    matrix or cvxpy expression
        Square, of size (p − p̃) + 2n.
    """
    import cvxpy as cp

    m, n1, n2 = F22.shape[0], P1.shape[1], P2.shape[1]  # n1 = n2 = n unless P1, P2 are compressed()
    expr = isinstance(R, cp.Expression) or isinstance(T, cp.Expression)
    eye, zeros = (lambda k: np.eye(k)), (lambda a, b: np.zeros((a, b)))
    X = R @ F22 + F22.T @ R - T @ G2 - G2.T @ T.T + gamma**2 * (beta1 + beta2) * eye(m)
    rows = [
        [X, R @ P1, T @ P2],
        [P1.T @ R, -beta1 * eye(n1), zeros(n1, n2)],
        [P2.T @ T.T, zeros(n2, n1), -beta2 * eye(n2)],
    ]
    return cp.bmat(rows) if expr else np.block(rows)


def lmi_blocks(sk, factor, part, Omega, ops=None) -> dict:
    """F11 … G2 from the core and P1 = L2 − Ψ2 Σ⁺ Ω, P2 = (I − ΣΣ⁺) Ω of (5.24): P_q = P1 − Z2 P2 (5.28).

    Parameters
    ----------
    sk : Skeleton
    factor : linalg.SVDFactor or None
        The SVD of Σ (floating point), None in exact arithmetic.
    part : Partition
    Omega : matrix
        [C; 0], so that [E K] Ω = E C (:func:`omega`).
    ops : FloatOps or ExactOps, optional
        The arithmetic of ``sk`` (default floating point).

    Returns
    -------
    dict
        F11, F12, F21, F22, G1, G2 (the blocks of N = F − Z G, (5.41)) and Condition C's P1, P2.
    """
    rt = part.r_tilde
    F, G, Sp, Pr = core.fg_blocks(sk, factor, rt, FloatOps() if ops is None else ops)
    L2, Psi2 = sk.extras["L"][rt:, :], sk.Psi[rt:, :]
    return dict(
        F11=F[0][0], F12=F[0][1], F21=F[1][0], F22=F[1][1], G1=G[0], G2=G[1], P1=L2 - Psi2 @ Sp @ Omega, P2=Pr @ Omega
    )


def solve_lmi(
    F22,
    G2,
    P1,
    P2,
    gamma,
    *,
    depth: bool = True,
    certificate: str = "least-norm",
    fraction: float = CERTIFICATE_MARGIN_FRACTION,
) -> dict:
    """Solve the derived LMI with cvxpy + Clarabel (module docstring); re-check by eigenvalues.

    Parameters
    ----------
    F22, G2, P1, P2 : ndarray
    gamma : float
    depth : bool, optional
        For an infeasible LMI also compute :func:`infeasibility_depth` (a second solve), which
        decides whether the failure is reliable; a bisection does not need it.
    certificate : {"least-norm", "max-margin"}, optional
        Which solution to return when feasible: the stated criterion of
        :func:`least_norm_certificate` (a second solve; the default), or the solver's point of
        the maximum-margin problem (enough to decide feasibility, as a bisection does).
    fraction : float, optional
        The fraction of the optimal margin the least-norm certificate keeps (the stated
        criterion uses :data:`CERTIFICATE_MARGIN_FRACTION`; other values sample the
        certificates for choice-invariance checks).

    Returns
    -------
    dict
        status, margin t (the optimum), R, T, beta1, beta2, Z2 = R⁻¹T, max_eig_M, min_eig_R
        (re-checked), feasible (bool: t > LMI_MARGIN and the re-check holds), criterion (how
        the certificate was chosen) and certificate_margin (its own margin).

    Raises
    ------
    ValueError
        ``certificate`` is neither "least-norm" nor "max-margin".
    """
    m, k = F22.shape[0], G2.shape[0]
    if m == 0:  # p − r̃ = 0: no e_1, so Condition C has nothing to constrain (Z2 is empty)
        return dict(
            status="vacuous (p - r~ = 0: no e_1)",
            feasible=True,
            margin=float("inf"),
            vacuous=True,
            R=np.zeros((0, 0)),
            T=np.zeros((0, k)),
            beta1=1.0,
            beta2=1.0,
            Z2=np.zeros((0, k)),
            max_eig_M=None,
            min_eig_R=None,
            criterion="vacuous (no e_1)",
            certificate_margin=None,
        )
    G2r, P1c, P2c, U = reduced_blocks(G2, P1, P2)
    reduced = partial(lmi_matrix, F22=F22, G2=G2r, P1=P1c, P2=P2c, gamma=gamma)
    prob, R, Tr, (b1, b2), t = margin_problem(reduced, m, U.shape[1], 2)
    failure = solve_clarabel(prob, t)
    if failure is not None:
        out = dict(status=failure, feasible=False, margin=None)
        if not failure.startswith(SOLVER_ERROR):  # (no second solve after the solver raised)
            out["depth"] = infeasibility_depth(F22, G2, P1, P2, gamma) if depth else None
        return out
    t_opt, point, criterion = float(t.value), (R.value, Tr.value, float(b1.value), float(b2.value)), "maximum margin"
    if certificate == "least-norm" and t_opt > LMI_MARGIN:
        chosen = least_norm_certificate(F22, G2r, P1c, P2c, gamma, fraction * t_opt)
        if chosen is None:
            criterion = "maximum margin (the least-norm solve gave no solution)"
        else:
            point, criterion = chosen, f"least ||T||_F + tr R at {fraction:g} of the optimal margin"
    elif certificate not in ("least-norm", "max-margin"):
        raise ValueError(f"certificate must be 'least-norm' or 'max-margin', not {certificate!r}")
    Rv, Tv, bv1, bv2 = point
    full = partial(lmi_matrix, F22=F22, G2=G2, P1=P1, P2=P2, gamma=gamma)
    sol = recheck(full, prob.status, t_opt, Rv, Tv @ U.T, dict(beta1=bv1, beta2=bv2))
    sol["criterion"] = criterion
    sol["certificate_margin"] = certificate_margin(sol) if sol.get("Z2") is not None else None
    if not sol["feasible"] and depth:
        sol["depth"] = infeasibility_depth(F22, G2, P1, P2, gamma)
    return sol


def least_norm_certificate(F22, G2, P1, P2, gamma, margin: float):
    """The certificate of the stated criterion: among the solutions with R ≼ I, R ≽ s I,
    M ≼ −s I, β1, β2 ≥ s (s = ``margin``), the one of least ‖T‖_F + tr R.

    The objective is strictly convex in T, so T is unique (unlike on the maximum-margin
    problem's optimal face, where the solver's T can be arbitrarily large), and R is the
    smallest (in trace) that certifies it.  (A sum of squares of R, T, β is not used: Clarabel
    fails on it at n = 512.)

    Parameters
    ----------
    F22, G2, P1, P2 : ndarray
        The LMI's data (as reduced by :func:`reduced_blocks`).
    gamma : float
    margin : float
        s > 0, a fraction of the optimal margin.

    Returns
    -------
    (R, T, beta1, beta2) or None
        None when the solver returns no solution.
    """
    import cvxpy as cp

    m = F22.shape[0]
    R, T, (b1, b2) = lmi_variables(m, G2.shape[0], 2)
    M = lmi_matrix(R, T, b1, b2, F22, G2, P1, P2, gamma)
    prob = cp.Problem(cp.Minimize(cp.norm(T, "fro") + cp.trace(R)), margin_constraints(R, M, (b1, b2), margin))
    if solve_clarabel(prob, T) is not None:
        return None
    return R.value, T.value, float(b1.value), float(b2.value)


def certificate_margin(sol: dict) -> float:
    """The margin a certificate itself has: min(λ_min(R), −λ_max(M), β1, β2) (re-checked values).

    Parameters
    ----------
    sol : dict
        From :func:`solve_lmi` (min_eig_R, max_eig_M, beta1, beta2).

    Returns
    -------
    float
    """
    return float(min(sol["min_eig_R"], -sol["max_eig_M"], sol["beta1"], sol["beta2"]))


def compressed(P: np.ndarray) -> np.ndarray:
    """Q = U S from the thin SVD P = U S Wᵀ: Q Qᵀ = P Pᵀ with min(rows, columns) columns.

    P enters the LMI only through the blocks [X, R P; Pᵀ R, −β I], whose Schur complement
    X + R P Pᵀ R/β (also with −t I added to the whole matrix, β > t) depends on P Pᵀ alone:
    with Q for P the solver's matrix has size p − p̃ + rows instead of p − p̃ + n, the same
    feasible set and the same optimal margin t.  The returned certificate is re-checked on
    the full matrix with P itself (:func:`_recheck`).

    Parameters
    ----------
    P : ndarray

    Returns
    -------
    ndarray
    """
    if P.shape[1] <= P.shape[0]:
        return P
    U, S, _ = np.linalg.svd(P, full_matrices=False)
    return U * S


def reduced_blocks(G2, P1, P2):
    """The LMI's data in the smallest equivalent form: (U ᵀG2, compressed(P1), compressed(Uᵀ P2), U).

    T enters the LMI only through T G2 and T P2, so only T U matters, U an orthonormal
    basis of the column space of [G2, P2] (numerical rank, as a pseudo-inverse): the LMI in
    T̃ = T U has the same feasible products and the same optimal margin, and T = T̃ Uᵀ is a
    solution of the original one.  With :func:`compressed` the solver's matrix no longer
    grows with n (Σ's k rows and the state's n columns), which it otherwise does as n³ in
    the solver's set-up.

    Parameters
    ----------
    G2, P1, P2 : ndarray

    Returns
    -------
    tuple of ndarray
    """
    GP = np.hstack([G2, P2])
    if GP.size == 0:
        U = np.zeros((G2.shape[0], 0))
    else:
        W, sv, _ = np.linalg.svd(GP, full_matrices=False)
        keep = sv > max(GP.shape) * EPS * (sv[0] if sv.size else 0.0)
        U = W[:, keep]
    return U.T @ G2, compressed(P1), compressed(U.T @ P2), U


def infeasibility_depth(F22, G2, P1, P2, gamma) -> float | None:
    """How far the LMI is from feasible, scale-free: −max t with M ≤ −t I over the
    normalised set tr R + β1 + β2 = 1, R ⪰ 0, β ⪰ 0 (the LMI is homogeneous, so the margin
    of :func:`solve_lmi` tends to 0⁻ for every infeasible problem and cannot tell a clear
    failure from a borderline one), divided by the size of the data.

    Parameters
    ----------
    F22, G2, P1, P2 : ndarray
    gamma : float

    Returns
    -------
    float or None
        > 0 for an infeasible LMI (its depth), ≤ 0 when the normalised problem is feasible,
        None when the solver gives no answer.
    """
    import cvxpy as cp

    m = F22.shape[0]
    G2r, P1c, P2c, U = reduced_blocks(G2, P1, P2)
    R, Tr, (b1, b2) = lmi_variables(m, U.shape[1], 2)
    t = cp.Variable()
    M = lmi_matrix(R, Tr, b1, b2, F22, G2r, P1c, P2c, gamma)
    cons = [R >> 0, cp.trace(R) + b1 + b2 == 1, (M + M.T) / 2 << -t * np.eye(M.shape[0])]
    prob = cp.Problem(cp.Maximize(t), cons)
    if solve_clarabel(prob, t) is not None:
        return None
    scale = max(1.0, *(float(np.linalg.norm(X, 2)) for X in (F22, G2, P1, P2) if X.size))
    return float(-t.value) / scale


# ---------------------------------------------- the LMI machinery (also of the Stein form)
#: how :func:`solve_clarabel` reports that the solver raised
SOLVER_ERROR = "solver error: "


def lmi_variables(m: int, k: int, multipliers: int):
    """The unknowns of Condition C's LMIs, created in this order: R ((m × m), symmetric), T = R Z2
    (m × k) and the nonnegative S-procedure multipliers β.

    Parameters
    ----------
    m, k : int
    multipliers : int
        The number of β.

    Returns
    -------
    (R, T, tuple of β) : cvxpy variables
    """
    import cvxpy as cp

    return (
        cp.Variable((m, m), symmetric=True),
        cp.Variable((m, k)),
        tuple(cp.Variable(nonneg=True) for _ in range(multipliers)),
    )


def margin_constraints(R, M, multipliers, s) -> list:
    """The LMI with margin s (a variable t or a number): R ≼ I (the LMI is homogeneous), R ≽ s I,
    sym(M) ≼ −s I and every β ≥ s.

    Parameters
    ----------
    R : cvxpy variable
    M : cvxpy expression
        The LMI matrix.
    multipliers : sequence of cvxpy variables
        The β.
    s : cvxpy variable or float

    Returns
    -------
    list of cvxpy constraints
    """
    m = R.shape[0]
    cons = [R << np.eye(m), R >> s * np.eye(m), (M + M.T) / 2 << -s * np.eye(M.shape[0])]
    return cons + [b >= s for b in multipliers]


def margin_problem(matrix, m: int, k: int, multipliers: int):
    """Maximise t subject to :func:`margin_constraints` for the LMI ``matrix(R, T, *β)``: feasible
    iff the optimal t > ``LMI_MARGIN``.

    Parameters
    ----------
    matrix : callable
        (R, T, β…) → the LMI matrix (cvxpy expression).
    m, k : int
        The sizes of R (m × m) and T (m × k).
    multipliers : int
        The number of β.

    Returns
    -------
    (problem, R, T, tuple of β, t)
    """
    import cvxpy as cp

    R, T, betas = lmi_variables(m, k, multipliers)
    t = cp.Variable()
    M = matrix(R, T, *betas)
    return cp.Problem(cp.Maximize(t), margin_constraints(R, M, betas, t)), R, T, betas, t


def solve_clarabel(prob, *required) -> str | None:
    """Solve ``prob`` with Clarabel: None when it has a solution (status optimal or optimal
    inaccurate, and every variable of ``required`` has a value), otherwise why not — cvxpy's
    status, or ``SOLVER_ERROR`` and the message when the solver raised.

    Parameters
    ----------
    prob : cvxpy.Problem
    *required : cvxpy variables

    Returns
    -------
    str or None
    """
    import cvxpy as cp

    try:
        prob.solve(solver=cp.CLARABEL)
    except cp.error.SolverError as exc:
        return f"{SOLVER_ERROR}{exc}"
    if prob.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) or any(v.value is None for v in required):
        return prob.status
    return None


def recheck(matrix, status, t: float, R, T, multipliers: dict) -> dict:
    """The solver's point re-checked by eigenvalues, never taken on its word: feasible iff
    t > ``LMI_MARGIN``, λ_max(sym M) < −``LMI_RECHECK_RTOL``·max(1, ‖M‖), λ_min(R) >
    ``LMI_RECHECK_RTOL`` and every β > 0, with M = ``matrix(R, T, *β)`` assembled in numpy
    on the full (unreduced) data.

    Parameters
    ----------
    matrix : callable
        (R, T, β…) → the LMI matrix.
    status : str
        The solver's status.
    t : float
        The optimal margin.
    R, T : ndarray
    multipliers : dict
        name → β (in the LMI's order).

    Returns
    -------
    dict
        status, feasible, margin t, R (symmetrised), T, the β by name, Z2 = R⁻¹ T (None unless
        R > 0), max_eig_M, min_eig_R.
    """
    Rs = (R + R.T) / 2
    Mn = matrix(Rs, T, *multipliers.values())
    eig_M = float(np.max(np.linalg.eigvalsh((Mn + Mn.T) / 2)))
    eig_R = float(np.min(np.linalg.eigvalsh(Rs)))
    scale = max(1.0, float(np.linalg.norm(Mn, 2)))
    ok = (
        t > LMI_MARGIN
        and eig_M < -LMI_RECHECK_RTOL * scale
        and eig_R > LMI_RECHECK_RTOL
        and min(multipliers.values()) > 0
    )
    Z2 = np.linalg.solve(Rs, T) if eig_R > 0 else None
    return dict(
        status=status, feasible=bool(ok), margin=t, R=Rs, T=T, **multipliers, Z2=Z2, max_eig_M=eig_M, min_eig_R=eig_R
    )


def lmi_decision(sol: dict, label: str, text: str, multipliers, extra=(), *, depth: bool = True) -> Condition:
    """A solved LMI of Condition C as a Condition (role LMI, deciding form).

    The detail gives the solver's status and margin and the re-checked eigenvalues and
    multipliers (and ``extra``).  The margin is t / ``LMI_MARGIN`` when feasible; when not, with
    ``depth`` it is the scale-free :func:`infeasibility_depth` / ``LMI_MARGIN`` (reliable when
    ≥ ``LMI_RELIABLE_FACTOR``), without it t / ``LMI_MARGIN`` (reliable when its magnitude is).

    Parameters
    ----------
    sol : dict
        From :func:`solve_lmi` or ``lipschitz_discrete.solve_stein_lmi``.
    label, text : str
        The Condition's label and statement.
    multipliers : sequence of str
        The keys of the β in ``sol``.
    extra : sequence of (str, str), optional
        (name, key of ``sol``) of further re-checked numbers.
    depth : bool, optional

    Returns
    -------
    Condition
    """
    if sol.get("vacuous"):
        detail = "vacuous: p - r~ = 0, so there is no e_1 and no N22 for the LMI to constrain"
    elif sol.get("margin") is None:
        detail = f"solver status {sol['status']}: no solution"
    else:
        shown = [("max eig M", "max_eig_M"), ("min eig R", "min_eig_R")] + [(b, b) for b in multipliers] + list(extra)
        detail = f"solver status {sol['status']}, margin t = {fmt_num(sol['margin'], 3)}; re-checked: " + ", ".join(
            f"{name} = {fmt_num(sol[key], 3)}" for name, key in shown
        )
    if not depth:
        margin = None if sol.get("margin") is None else sol["margin"] / LMI_MARGIN
        reliable = margin is not None and abs(margin) >= LMI_RELIABLE_FACTOR
    elif sol["feasible"]:  # margin t against the threshold LMI_MARGIN
        margin = sol["margin"] / LMI_MARGIN
        reliable = margin >= LMI_RELIABLE_FACTOR
    else:  # the scale-free depth of infeasibility against the same threshold
        d = sol.get("depth")
        margin = None if d is None else d / LMI_MARGIN
        detail += "; infeasibility depth " + ("unknown (solver)" if d is None else fmt_num(d, 3))
        reliable = margin is not None and margin >= LMI_RELIABLE_FACTOR
    return Condition(
        label, text, bool(sol["feasible"]), None, None, margin, detail, None, Role.LMI, Form.DECIDING, reliable
    )


def lmi_condition(sol: dict, gamma: float) -> Condition:
    """The derived LMI as a Condition (role LMI, deciding form).

    Parameters
    ----------
    sol : dict
        From :func:`solve_lmi`.
    gamma : float

    Returns
    -------
    Condition
    """
    return lmi_decision(
        sol, LMI_LABEL, f"LMI of Condition C for the Lipschitz constant gamma = {fmt_num(gamma)}", ("beta1", "beta2")
    )


def solve_lmi_for_gamma(F22, G2, P1, P2, gamma) -> dict:
    """:func:`solve_lmi` at γ, or, when the solver gives no answer there, the proof of
    infeasibility found at a smaller γ.

    Feasibility is monotone in γ: M(R, T, β1, β2) grows with γ (the only γ-term is
    γ²(β1 + β2) I ⪰ 0), so a problem infeasible (with margin) at γ0 < γ is infeasible at γ.
    For very large γ (1e8 on the robot) Clarabel fails outright; the LMI is then solved at
    γ/LMI_GAMMA_STEP, γ/LMI_GAMMA_STEP², …, and the first answer that is a reliable
    infeasibility decides γ too (``decided_at`` records γ0).  A feasible answer at γ0 says
    nothing about γ: the solver's failure at γ is returned unchanged (unreliable).

    Parameters
    ----------
    F22, G2, P1, P2 : ndarray
    gamma : float

    Returns
    -------
    dict
        As :func:`solve_lmi`, plus ``decided_at`` (γ0) when the decision was taken at γ0 < γ.
    """
    sol = solve_lmi(F22, G2, P1, P2, gamma)
    if sol.get("margin") is not None or sol.get("depth") is not None:
        return sol
    g0 = gamma
    for _ in range(LMI_GAMMA_STEPS):
        g0 /= LMI_GAMMA_STEP
        low = solve_lmi(F22, G2, P1, P2, g0)
        if low.get("margin") is None and low.get("depth") is None:
            continue
        if not low["feasible"] and lmi_condition(low, g0).reliable:
            return {
                **low,
                "decided_at": g0,
                "status": f"infeasible at gamma0 = {fmt_num(g0, 3)} <= gamma (the solver failed at gamma; "
                f"infeasibility grows with gamma): {low['status']}",
            }
        break
    return sol


class LipschitzLMI:
    """Z2 = R⁻¹ T from the derived LMI (Condition C of Theorem 2), for a given γ.

    Parameters
    ----------
    gamma : float
        Lipschitz constant of (5.19).
    """

    def __init__(self, gamma: float):
        self.gamma = float(gamma)

    def stabilise(self, ctx: StabilisationContext) -> Stabilisation:
        """Solve the LMI (:func:`solve_lmi_for_gamma`); :func:`refuse_uncertified` when it fails."""
        P1, P2 = ctx.extras["P1"], ctx.extras["P2"]
        sol = solve_lmi_for_gamma(ctx.F22, ctx.G2, P1, P2, self.gamma)
        cond = lmi_condition(sol, self.gamma)
        refuse_uncertified(cond, self.gamma)
        N22 = ctx.F22 - sol["Z2"] @ ctx.G2
        cert = {
            k: sol[k] for k in ("R", "T", "beta1", "beta2", "max_eig_M", "min_eig_R", "criterion", "certificate_margin")
        }
        return Stabilisation(
            "LMI (5.20) derived, cvxpy + Clarabel, re-checked by eigenvalues",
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


def refuse_uncertified(cond: Condition, gamma: float) -> None:
    """The outcome of the LMI decision: continue when it holds reliably, otherwise refuse.

    The LMI is only *sufficient* (Theorem 2 of Chapter 5): when it fails with margin while
    Condition A holds (the design reaches step 4 only then), no observer is certified but
    none is shown not to exist — :class:`NotCertified` (exit 5), never "does not exist".
    A decision too narrow to trust either way is :class:`NumericallyUnreliable` (exit 4).

    Parameters
    ----------
    cond : Condition
        From :func:`lmi_condition`.
    gamma : float

    Raises
    ------
    NotCertified
        The LMI fails reliably.
    NumericallyUnreliable
        The LMI fails or holds by too small a margin.
    """
    if not cond.holds and not cond.reliable:
        raise NumericallyUnreliable(f"the LMI {LMI_LABEL} fails, but too narrowly to decide either way", cond)
    if not cond.holds:
        raise NotCertified(
            f"not certified: (5.18a) and (5.18b) hold, but the LMI {LMI_LABEL} (sufficient only) has "
            f"no solution with margin for gamma = {fmt_num(gamma, 4)}",
            cond,
        )
    if not cond.reliable:
        raise NumericallyUnreliable(f"the LMI {LMI_LABEL} is feasible only by a margin too small to trust", cond)


class LipschitzSpec(UnknownInputSpec):
    """Chapter 5 on the design core (module docstring)."""

    kind = "lipschitz"
    chapter = "ch5"
    title = "sliding mode functional observer for the Lipschitz system (5.1)"
    system_class = LipschitzSystem
    thesis_labels = {Role.SOLVABILITY: "(5.18a)", Role.DETECTABILITY: "(5.18b)", Role.LMI: "(5.20)"}
    deciding_labels = {Role.SOLVABILITY: "(5.39)", Role.DETECTABILITY: "(5.44)", Role.LMI: LMI_LABEL}
    n22_label = "N22 = F22 - Z2 G2 (5.27), (5.41)"
    observer_names = ("N", "J", "H", "E", "P", "K")
    input_channels = (("y", "J"), ("u", "H"), ("f", "P"), ("sgn", "Gamma"))
    input_forms = ((("A", "B", "C", "L"), "from_matrices"),)
    scalar_keys = ("gamma",)
    error_definition = "e = z - z^, z = L x   (5.12)"
    observer_equations = (
        "omega' = N omega + J y + P f([y; z^], u) + H u + Gamma sgn(e_y), H = P B   (5.2a)",
        "z^ = omega + E y   (5.2b)",
    )
    surface_equation = "e_y = K_surface e = G y - K_surface z^; sliding surface e_y = 0   (5.3), (5.8)"
    error_dynamics = (
        "[e_y; e_1] = Q e: e_y' = N11 e_y + N12 e_1 - Gamma1 sgn(e_y) + P_p f~, e_1' = N21 e_y + "
        "N22 e_1 + P_q f~, f~ = f([y; z]) - f([y; z^]), |f~| <= gamma |e|; Gamma1 = +sliding_gain I   (5.13)"
    )
    reaching_label = "Condition 2 of Theorem 1 (Ch. 5)"
    legend_entries = {
        "N": ("observer state matrix (p x p)", "(5.2a); P A - N P - J C = 0 (Theorem 1, Condition 3)"),
        "J": ("gain on the output y", "(5.2a); J = K + N E (5.30), (5.32)"),
        "H": ("gain on the known input u: H = P B", "(5.2a)"),
        "E": ("feedthrough of y into the estimate (an observer matrix)", "(5.2b) z^ = omega + E y"),
        "P": ("P = L - E C: the gain on the nonlinearity P f([y; z^], u)", "(5.2a), Theorem 1 Condition 3"),
        "K": ("K = J - N E; NOT the sliding-surface selector (that is K_surface)", "(5.32)"),
    }

    def disturbance(self, s, ops):
        """No unknown input: D = 0 (n × 0)."""
        return ops.zeros(s.n, 0)

    def skeleton(self, s, L, ops):
        sk = super().skeleton(s, L, ops)
        sk.extras["L"] = ops.asmatrix(L)
        return sk

    def residual_terms(self, s, m):
        """Theorem 1's Condition 3: P A − N P − J C = 0 and P − L + E C = 0; H = P B by (5.2a)."""
        N, J, H, E, P = (m[k] for k in ("N", "J", "H", "E", "P"))
        u = unit(s.L, np.hstack([s.A, s.B]))
        return {
            "Condition 3a": Residual(((P, s.A), (-N, P), (-J, s.C)), u),
            "Condition 3b": Residual(((P,), (-s.L,), (E, s.C)), unit(s.L)),
            "(5.2a) H = P B": Residual(((H,), (-P, s.B)), u),
        }

    def strategy(self, system, *, poles=None, **options):
        """Condition C's LMI (pole placement does not account for the nonlinearity)."""
        from ..errors import InvalidSystem

        if poles is not None:
            raise InvalidSystem(
                "poles: the Lipschitz design chooses Z2 by the LMI of Condition C, not by placement "
                "(give Z2 to fix it yourself)"
            )
        if system.dt is not None:  # discrete time: the Stein form of the same Lyapunov argument
            from .lipschitz_discrete import SteinLMI

            return SteinLMI(system.gamma)
        return LipschitzLMI(system.gamma)

    def strategy_conditions(self, system, *, rtol=None):
        """Condition C: (5.20) as printed and the derived LMI (:func:`lmi_conditions`); for a
        discrete-time system the Stein-form LMI instead (:mod:`.lipschitz_discrete`)."""
        if system.dt is not None:
            from .lipschitz_discrete import stein_conditions

            return stein_conditions(system, rtol)
        return lmi_conditions(system, rtol)

    def stabilisation_extras(self, system, sk, factor, part, **options):
        b = lmi_blocks(sk, factor, part, omega(system))
        return dict(P1=b["P1"], P2=b["P2"])


SPEC = LipschitzSpec()


def printed_lmi_conforms(p_minus_pt: int, r: int) -> tuple[bool, str]:
    """Is the printed (5.20) conformable?  Its (1,1) block adds R F22 ((p−p̃)²), G2ᵀ R
    (needs 2r = p − p̃) and γ²(β1+β2) I_r (needs r = p − p̃).

    Parameters
    ----------
    p_minus_pt : int
        p − p̃ (the size of R and F22).
    r : int
        Number of outputs (G2 has 2r rows).

    Returns
    -------
    (bool, str)
    """
    ok = 2 * r == p_minus_pt and r == p_minus_pt
    why = (
        f"R F22 is {p_minus_pt}×{p_minus_pt}; G2ᵀ R needs G2ᵀ ({p_minus_pt}×{2 * r}) times R ({p_minus_pt}×{p_minus_pt}), "
        f"conformable only if 2r = p − p̃; the identity is I_r = I_{r}, which needs r = p − p̃"
    )
    return ok, why


def design(system: LipschitzSystem, *, Z1=None, Z2=None, tol=None, sliding_gain=None, Gamma1=None, exact: bool = False):
    """The design of §5.3: Chapter 4's algorithm with D = 0 and Z2 from Condition C's LMI.

    Parameters
    ----------
    system : LipschitzSystem
    Z1, Z2, tol, sliding_gain, Gamma1, exact
        As in :func:`replication.observers.core.design`; Γ1 = +sliding_gain·I.  A given
        Z2 replaces the LMI (then only N22 Hurwitz is verified, not the LMI).

    Returns
    -------
    ObserverDesign
        With N, J, H (= P B), E, P, K and, in ``stabilisation.certificate``, R, T, β1, β2
        and the re-checked eigenvalues.

    Raises
    ------
    ObserverDoesNotExist
        (5.39) (solvability, (5.18a)) or (5.44) (detectability, (5.18b)) fails.
    NotCertified
        Both hold, but the derived LMI ((5.20) corrected, sufficient only) has no solution
        with margin.
    InvalidSystem, NumericallyUnreliable
    """
    return core.design(SPEC, system, Z1=Z1, Z2=Z2, tol=tol, sliding_gain=sliding_gain, Gamma1=Gamma1, exact=exact)


def conditions(system: LipschitzSystem, *, exact: bool = False, rtol=None) -> list[Condition]:
    """Condition A (5.18a), (5.18b) as printed, the deciding forms (5.39), (5.44), and the
    derived LMI of Condition C for the system's γ ((5.20) as printed is not conformable).

    Parameters
    ----------
    system : LipschitzSystem
    exact : bool
    rtol : float, optional

    Returns
    -------
    list of Condition
    """
    return core.conditions(SPEC, system, exact=exact, rtol=rtol)


def lmi_conditions(system: LipschitzSystem, rtol=None) -> list[Condition]:
    """(5.20) as printed (conformable or not) and the derived LMI of Condition C, solved.

    Parameters
    ----------
    system : LipschitzSystem
    rtol : float, optional

    Returns
    -------
    list of Condition
    """
    b, rt = lmi_data(system, rtol)
    ok, why = printed_lmi_conforms(system.p - rt, system.r)
    printed = Condition(
        "(5.20) as printed",
        "LMI of Condition C as printed",
        False,
        None,
        None,
        None,
        ("not conformable: " if not ok else "") + why,
        None,
        Role.LMI,
        Form.PRINTED,
    )
    sol = solve_lmi_for_gamma(b["F22"], b["G2"], b["P1"], b["P2"], system.gamma)
    return [printed, lmi_condition(sol, system.gamma)]


def lmi_data(system: LipschitzSystem, rtol=None) -> tuple[dict, int]:
    """The blocks of :func:`lmi_blocks` of the system, as the design computes them, and r̃.

    Parameters
    ----------
    system : LipschitzSystem
    rtol : float, optional

    Returns
    -------
    (dict, int)
    """
    part, sk, factor = core.prepare(SPEC, system, rtol)
    return lmi_blocks(sk, factor, part, omega(system)), part.r_tilde


def omega(system: LipschitzSystem, ops=None):
    """Ω = [C; 0] of (5.24), so that [E K] Ω = E C.

    Parameters
    ----------
    system : LipschitzSystem
    ops : FloatOps or ExactOps, optional
        The arithmetic (default floating point).

    Returns
    -------
    matrix
    """
    if ops is None:
        return np.vstack([system.C, np.zeros_like(system.C)])
    C = ops.asmatrix(ops.matrices(system)["C"])
    return ops.vstack(C, ops.zeros(*C.shape))


def max_feasible_gamma(system: LipschitzSystem, *, hi: float = 1e3, rel: float = 1e-3) -> tuple[float, int]:
    """γ* = the largest Lipschitz constant for which the derived LMI is feasible (bisection).

    Feasibility is monotone in γ (a solution for γ is one for every smaller γ), so
    bisection on [0, hi] finds γ* to relative accuracy ``rel``.

    Parameters
    ----------
    system : LipschitzSystem
    hi : float
        Upper end of the search.
    rel : float
        Relative accuracy.

    Returns
    -------
    (float, int)
        γ* (0 when no γ > 0 is feasible) and the number of LMI solves.
    """
    b, _ = lmi_data(system)
    feasible = lambda g: solve_lmi(
        b["F22"],
        b["G2"],
        b["P1"],
        b["P2"],
        g,
        depth=False,  # noqa: E731
        certificate="max-margin",
    )["feasible"]
    lo, solves = 0.0, 0
    if feasible(hi):
        return hi, 1
    while hi - lo > rel * max(hi, 1e-12):
        mid = (lo + hi) / 2
        solves += 1
        lo, hi = (mid, hi) if feasible(mid) else (lo, mid)
    return lo, solves + 1
