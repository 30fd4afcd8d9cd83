"""Full-order Luenberger observer, §2.2.1 (2.2)–(2.6), the classical baseline.

The thesis writes the single-output case: the free plant ẋ = A x, y = a'x (2.2) and the
observer ż = B z + b y (2.3); the error z − T x obeys ė = B e exactly when
T A − B T = b a' (2.5), and T = I gives the observer matrix B = A − b a' (2.6).
Here the plant has an input and several outputs (2.1), ẋ = A x + B u, y = C x, and the
observer is

    x̂' = A x̂ + B u + K (y − C x̂) = (A − K C) x̂ + B u + K y,

i.e. (2.3)/(2.6) with b → K, a' → C, plus the input term; its error e = x − x̂ obeys
e' = (A − K C) e.  To avoid the thesis' double use of the letter B (input matrix in
(2.1), observer matrix in (2.3)), the observer matrix A − K C is called ``F`` here.

The gain is found by output injection, i.e. ``scipy.signal.place_poles`` on the dual
pair (Aᵀ, Cᵀ) (through :func:`replication.linalg.place_output_injection`); like
``place_poles``' result, the design keeps requested and achieved poles.  Observability
is decided by the rank of the observability matrix (the corrected (2.7)), detectability
by the PBH test at the closed-right-half-plane eigenvalues of A.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .. import linalg
from ..conditions import Condition, Form, Role
from ..errors import InvalidSystem, ObserverDoesNotExist
from ..formatting import fmt_modes
from ..simulate.first_order_hold import simulate_foh
from ..tolerances import NEAR_AXIS_RTOL, POLE_RTOL, RELIABLE_MARGIN

__all__ = [
    "LuenbergerObserver",
    "check_lti",
    "observability_matrix",
    "observability",
    "conditions",
    "design",
    "error_trajectory",
    "linear_flow",
    "simulate",
    "ObservedRun",
    "detectability_condition",
]


# ------------------------------------------------------------------ input checking
def check_lti(A, B, C, where: str = "(2.1)") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Validated float copies of the plant ẋ = A x + B u, y = C x.

    Parameters
    ----------
    A : (n, n) array_like
    B : (n, m) array_like or None
        None means a free plant (no input, as in (2.2)); an (n, 0) matrix is returned.
    C : (p, n) array_like
    where : str
        The thesis equation the plant comes from, named in error messages.

    Returns
    -------
    A, B, C : ndarray

    Raises
    ------
    InvalidSystem
        Not numeric, not finite, non-conformable shapes, or C without rows.
    """
    A = linalg.as_float_matrix(A, f"A {where}")
    n = A.shape[0]
    if A.shape != (n, n) or n == 0:
        raise InvalidSystem(f"A {where}: must be square and non-empty, got shape {A.shape}")
    B = np.zeros((n, 0)) if B is None else linalg.as_float_matrix(B, f"B {where}")
    if B.size == 0:
        B = np.zeros((n, 0))
    if B.shape[0] != n:
        raise InvalidSystem(f"B {where}: must have n = {n} rows (as A), got shape {B.shape}")
    C = linalg.as_float_matrix(C, f"C {where}")
    if C.ndim != 2 or C.shape[1] != n or C.shape[0] == 0:
        raise InvalidSystem(f"C {where}: must be p x n with p >= 1 and n = {n}, got shape {C.shape}")
    return A, B, C


def observability_matrix(A, C) -> np.ndarray:
    """[C; C A; …; C A^(n−1)], the transpose of the matrix (2.7) with v = n.

    The thesis prints (2.7) as [C' A'C' (A')² … (A')^(v−1) C']; the third block lacks
    its C' (see claim ``ch2.obs_matrix_2_7``).  This is the corrected matrix, transposed.

    Parameters
    ----------
    A : (n, n) array_like
    C : (p, n) array_like

    Returns
    -------
    ndarray of shape (n p, n)
    """
    A = np.asarray(A, dtype=float)
    C = np.asarray(C, dtype=float)
    blocks, Ck = [], C
    for _ in range(A.shape[0]):
        blocks.append(Ck)
        Ck = Ck @ A
    return np.vstack(blocks)


def observability(A, C, rtol: float | None = None) -> linalg.RankDecision:
    """Rank decision of the observability matrix (corrected (2.7)), with its margin.

    A and C are scaled by 1/max(1, ‖A‖) and 1/‖C‖ first: that changes no rank but keeps
    the powers A^k from spreading the singular values over many decades.

    Parameters
    ----------
    A : (n, n) array_like
    C : (p, n) array_like
    rtol : float, optional
        Relative rank tolerance (default :data:`replication.tolerances.RANK_RTOL`).

    Returns
    -------
    replication.linalg.RankDecision
        ``rank == n`` means (C, A) is observable.
    """
    A = np.asarray(A, dtype=float)
    C = np.asarray(C, dtype=float)
    a = A / max(1.0, np.linalg.norm(A, 2))
    c = C / max(np.linalg.norm(C, 2), np.finfo(float).tiny)
    return linalg.rank_decision(observability_matrix(a, c), rtol)


def conditions(A, C, rtol: float | None = None) -> list[Condition]:
    """Existence conditions of the Luenberger observer, evaluated without designing.

    * ``(2.7)``: (C, A) observable, i.e. every eigenvalue of A − K C can be chosen
      ("the time constants of the observer can be chosen arbitrarily", §2.2.1);
    * ``(2.6)``: (C, A) detectable, i.e. some K makes the observer matrix
      A − K C of (2.6) Hurwitz (necessary and sufficient for e → 0).

    Parameters
    ----------
    A : (n, n) array_like
    C : (p, n) array_like
    rtol : float, optional
        Relative rank tolerance.

    Returns
    -------
    list of replication.conditions.Condition

    Raises
    ------
    InvalidSystem
        Bad shapes or entries.
    """
    A, _, C = check_lti(A, None, C)
    n = A.shape[0]
    obs = observability(A, C, rtol)
    det = linalg.detectability(A, C, rtol)
    bad = f"; unobservable closed-RHP modes {fmt_modes(det.unobservable)}" if det.unobservable else ""
    # (2.7) is printed with a typo (its third block lacks C'), hence Form.CORRECTED; the role
    # enum has no "pole assignability" member, so observability keeps the default role
    return [
        Condition(
            "(2.7)",
            "(C, A) observable: rank [C; CA; ...; CA^(n-1)] = n",
            obs.rank == n,
            obs.rank,
            n,
            obs.margin,
            obs.describe(),
            form=Form.CORRECTED,
            reliable=obs.margin >= RELIABLE_MARGIN,
        ),
        Condition(
            "(2.6)",
            "(C, A) detectable: some K makes A - K C Hurwitz",
            det.detectable,
            None,
            None,
            det.margin,
            f"closed-RHP eigenvalues of A: {fmt_modes(det.closed_rhp_eigenvalues)}{bad}",
            role=Role.DETECTABILITY,
            form=Form.DECIDING,
            reliable=det.reliable,
        ),
    ]


def detectability_condition(conds) -> Condition:
    """The condition of role DETECTABILITY in ``conds`` (never looked up by label).

    Parameters
    ----------
    conds : iterable of Condition

    Returns
    -------
    Condition
    """
    return next(c for c in conds if c.role is Role.DETECTABILITY)


# ------------------------------------------------------------------ the design
@dataclass(frozen=True)
class LuenbergerObserver:
    """x̂' = A x̂ + B u + K (y − C x̂) ((2.3), (2.6) with b → K, a' → C), with the
    requested and achieved spectrum of F = A − K C."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    K: np.ndarray
    requested_poles: tuple[complex, ...]
    achieved_poles: tuple[complex, ...]
    fixed_modes: tuple[complex, ...]  # unobservable eigenvalues of A: no K moves them
    conditions: tuple[Condition, ...]
    method: str

    @property
    def F(self) -> np.ndarray:
        """The observer matrix A − K C, the thesis' B = A − b a' of (2.6)."""
        return self.A - self.K @ self.C

    def derivative(self, xhat, y, u=None) -> np.ndarray:
        """x̂' = A x̂ + B u + K (y − C x̂).

        Parameters
        ----------
        xhat : (n,) array_like
        y : (p,) array_like
        u : (m,) array_like, optional

        Returns
        -------
        ndarray of shape (n,)
        """
        xhat = np.asarray(xhat, dtype=float)
        du = self.B @ np.asarray(u, dtype=float) if u is not None and self.B.shape[1] else 0.0
        return self.A @ xhat + du + self.K @ (np.asarray(y, dtype=float) - self.C @ xhat)

    def observer_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The observer as an LTI system with input [u; y] and output x̂:
        (A − K C, [B K], I, 0).

        Returns
        -------
        tuple of ndarray
        """
        n = self.A.shape[0]
        Bo = np.hstack([self.B, self.K])
        return self.F, Bo, np.eye(n), np.zeros((n, Bo.shape[1]))

    def as_functional_observer(self) -> dict[str, np.ndarray]:
        """The observer in the form (2.11)–(2.12) of Theorem 2 with L = I (q = n):
        N = A − K C, J = K, H = B, D = I, E = 0, P = I.

        Returns
        -------
        dict of ndarray
            Keys ``N, J, H, D, E, P``.
        """
        n, p = self.A.shape[0], self.C.shape[0]
        return dict(N=self.F, J=self.K, H=self.B, D=np.eye(n), E=np.zeros((n, p)), P=np.eye(n))

    def residuals(self) -> dict[str, float]:
        """Max-abs residuals of the constraints the design must meet, from the matrices.

        ``(2.5)``: T A − F T − K C with T = I, which is (2.6) F = A − K C.
        ``poles``: max distance of achieved to requested poles, relative to each pole.

        Returns
        -------
        dict of str to float
        """
        T = np.eye(self.A.shape[0])
        r25 = T @ self.A - self.F @ T - self.K @ self.C
        return {
            "(2.5) with T = I": float(np.max(np.abs(r25))),
            "poles": _spectrum_distance(self.achieved_poles, self.requested_poles),
        }


def _spectrum_distance(achieved, requested) -> float:
    """Largest |a − r|/max(1, |r|) after greedy matching (inf if the counts differ)."""
    rest = [complex(r) for r in requested]
    if len(rest) != len(achieved):
        return float("inf")
    worst = 0.0
    for a in achieved:
        j = min(range(len(rest)), key=lambda i: abs(rest[i] - a))
        worst = max(worst, abs(rest[j] - a) / max(1.0, abs(rest[j])))
        rest.pop(j)
    return worst


def design(A, C, *, B=None, poles=None, rtol: float | None = None) -> LuenbergerObserver:
    """Luenberger observer (2.3)/(2.6) by pole placement on the dual pair.

    Parameters
    ----------
    A : (n, n) array_like
    C : (p, n) array_like
    B : (n, m) array_like, optional
        Input matrix (2.1); None for the free plant (2.2).
    poles : sequence of complex, optional
        All n wanted eigenvalues of A − K C (complex ones in conjugate pairs), including
        the unobservable modes of A, which no K moves.  Default: unobservable modes
        kept, movable ones at −1, −2, … (:func:`replication.linalg.default_poles`).
    rtol : float, optional
        Relative rank tolerance of the decisions.

    Returns
    -------
    LuenbergerObserver

    Raises
    ------
    InvalidSystem
        Bad shapes or entries, or a pole request that cannot be met (wrong count, a pole
        with Re >= 0, unpaired complex poles, an unobservable mode left out).
    ObserverDoesNotExist
        (C, A) is not detectable (condition ``(2.6)``), or the achieved spectrum misses
        the requested one by more than ``POLE_RTOL``.
    """
    A, B, C = check_lti(A, B, C)
    conds = tuple(conditions(A, C, rtol))
    det = detectability_condition(conds)
    if not det.holds:
        raise ObserverDoesNotExist(f"(2.6): no K makes A - K C Hurwitz: (C, A) is not detectable ({det.detail})", det)
    pl = linalg.place_output_injection(A, C, None if poles is None else list(poles), "A - K C (2.6)", rtol)
    obs = LuenbergerObserver(A, B, C, pl.Z, pl.requested, pl.achieved, pl.fixed_modes, conds, pl.method)
    _verify(obs)
    return obs


def _verify(obs: LuenbergerObserver) -> None:
    """Refuse a design whose achieved spectrum is not the requested one or not Hurwitz."""
    _verify_hurwitz_and_poles(obs.F, obs.achieved_poles, obs.requested_poles, "(2.6) A - K C")


def _verify_hurwitz_and_poles(F, achieved, requested, what: str) -> None:
    """ObserverDoesNotExist unless eig(F) = request (POLE_RTOL) and F is Hurwitz with margin
    (max Re eig < −NEAR_AXIS_RTOL·max(1, ‖F‖), as the design core requires of N22).
    Shared by the baseline observers (Luenberger, reduced-order, Utkin)."""
    miss = _spectrum_distance(achieved, requested)
    if miss > POLE_RTOL:
        raise ObserverDoesNotExist(
            f"{what}: achieved eigenvalues {fmt_modes(achieved)} miss the request {fmt_modes(requested)} "
            f"by {miss:.2g} (relative; tolerance {POLE_RTOL:g})"
        )
    if F.shape[0] == 0:
        return
    worst = max(np.linalg.eigvals(F).real)
    if not worst < -NEAR_AXIS_RTOL * max(1.0, np.linalg.norm(F, 2)):
        raise ObserverDoesNotExist(f"{what} is not Hurwitz (max Re eig = {worst:.3g})")


# ------------------------------------------------------------------ error dynamics
def error_trajectory(obs: LuenbergerObserver, e0, t) -> np.ndarray:
    """e(t) = exp((A − K C) t) e(0), exactly (one matrix exponential per time).

    Parameters
    ----------
    obs : LuenbergerObserver
    e0 : (n,) array_like
        Initial error x(0) − x̂(0).
    t : (k,) array_like
        Times.

    Returns
    -------
    ndarray of shape (k, n)
    """
    return linear_flow(obs.F, t, e0)


def linear_flow(F, t, x0) -> np.ndarray:
    """x(t_j) = exp(F (t_j − t_0)) x0 along increasing times, one exact step at a time.

    Each step multiplies by exp(F Δ) (cached per distinct Δ), so a uniform grid costs one
    matrix exponential; the rounding grows like j·eps, far below every tolerance used.

    Parameters
    ----------
    F : (n, n) array_like
    t : (k,) array_like, non-decreasing
    x0 : (n,) array_like
        The state at t[0].

    Returns
    -------
    ndarray of shape (k, n)
    """
    F = np.asarray(F, dtype=float)
    t = np.asarray(t, dtype=float).reshape(-1)
    X = np.empty((t.size, F.shape[0]))
    if t.size == 0:
        return X
    X[0] = np.asarray(x0, dtype=float)
    steps, which = np.unique(np.round(np.diff(t), 13), return_inverse=True)
    props = [scipy.linalg.expm(F * d) for d in steps]
    for j, w in enumerate(which, start=1):
        X[j] = props[w] @ X[j - 1]
    return X


@dataclass(frozen=True)
class ObservedRun:
    """Plant and observer sampled on a time grid."""

    t: np.ndarray
    x: np.ndarray  # plant state
    xhat: np.ndarray  # observer state
    y: np.ndarray  # plant output

    @property
    def e(self) -> np.ndarray:
        """Estimation error x − x̂."""
        return self.x - self.xhat


def simulate(obs: LuenbergerObserver, x0, xhat0, t, u=None, plant=None) -> ObservedRun:
    """Plant ẋ = A x + B u, y = C x and observer x̂' = A x̂ + B u + K (y − C x̂), jointly.

    The input is linear between the samples (first-order hold, the convention of
    ``control.forced_response``), so the propagation is exact up to rounding
    (:func:`replication.simulate.first_order_hold.simulate_foh`).

    Parameters
    ----------
    obs : LuenbergerObserver
    x0, xhat0 : (n,) array_like
        Initial plant and observer states.
    t : (k,) array_like
        Increasing sample times.
    u : (k, m) array_like, optional
        Input samples (zero if omitted).
    plant : tuple (A, B, C), optional
        A plant different from the observer's model (default: the model itself).

    Returns
    -------
    ObservedRun

    Raises
    ------
    InvalidSystem
        Non-increasing times or inputs of the wrong shape.
    """
    Ap, Bp, Cp = (obs.A, obs.B, obs.C) if plant is None else check_lti(*plant)
    n = obs.A.shape[0]
    t = np.asarray(t, dtype=float).reshape(-1)
    Acl = np.block([[Ap, np.zeros((Ap.shape[0], n))], [obs.K @ Cp, obs.F]])
    Bcl = np.vstack([Bp, obs.B])
    X = simulate_foh(Acl, Bcl, np.concatenate([np.asarray(x0, dtype=float), np.asarray(xhat0, dtype=float)]), t, u)
    x, xhat = X[:, : Ap.shape[0]], X[:, Ap.shape[0] :]
    return ObservedRun(t, x, xhat, x @ Cp.T)
