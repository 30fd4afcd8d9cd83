"""Full-order unknown input observer (§2.2.4's "linear systems" baseline), after Darouach,
Zasadzinski & Xu (IEEE TAC 39, 1994) and Chen, Patton & Zhang (Int. J. Control 63, 1996).

For x' = A x + B u + D v, y = C x with v unknown (Chapter 4's (4.1)–(4.2)), the observer

    ζ' = F ζ + T B u + K y,     x̂ = ζ + H y,

with H C D = D, T = I − H C, F = T A − K1 C and K = K1 + F H, has the error e = x − x̂
obeying e' = F e whatever v (T D = 0 removes the unknown input, and
F T + K C − T A = 0 by the choice of K).  It exists iff

* rank(C D) = rank D (the matching condition; then H = D (C D)⁺), and
* (C, T A) is detectable (K1 by output injection, ``scipy.signal.place_poles`` through
  :func:`replication.linalg.place_output_injection`),

the conditions (4.51)–(4.52) of Chapter 4's special case L = I without sliding part.  With
D = 0 it is the full-order Luenberger observer of §2.2.1 (H = 0, T = I, F = A − K C).  It is
the full-order baseline of the performance evaluation (:mod:`replication.evaluation`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import linalg
from ..conditions import Condition, Form, Role
from ..errors import ObserverDoesNotExist
from ..formatting import fmt_modes
from ..tolerances import RELIABLE_MARGIN
from .luenberger import _verify_hurwitz_and_poles, check_lti

__all__ = ["UnknownInputObserver", "conditions", "design"]


@dataclass(frozen=True)
class UnknownInputObserver:
    """ζ' = F ζ + T B u + K y, x̂ = ζ + H y (module docstring).

    Attributes
    ----------
    A, B, C, D : ndarray
        The plant.
    F, T, K, H : ndarray
    requested_poles, achieved_poles, fixed_modes : tuple of complex
        Of F (fixed: the unobservable modes of (C, T A)).
    conditions : tuple of Condition
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    F: np.ndarray
    T: np.ndarray
    K: np.ndarray
    H: np.ndarray
    requested_poles: tuple
    achieved_poles: tuple
    fixed_modes: tuple
    conditions: tuple

    def residuals(self) -> dict[str, float]:
        """Max-abs residuals of the equations the error e' = F e needs.

        Returns
        -------
        dict of str to float
            ``T D`` (unknown input removed), ``F T + K C − T A`` (the state term), ``H C D − D``.
        """
        n = self.A.shape[0]
        return {
            "T D": float(np.max(np.abs(self.T @ self.D), initial=0.0)),
            "F T + K C - T A": float(np.max(np.abs(self.F @ self.T + self.K @ self.C - self.T @ self.A))),
            "H C D - D": float(np.max(np.abs(self.H @ self.C @ self.D - self.D), initial=0.0)) if n else 0.0,
        }


def conditions(A, C, D, rtol: float | None = None) -> list[Condition]:
    """The existence conditions: rank(C D) = rank D, and (C, T A) detectable.

    Parameters
    ----------
    A : (n, n) array_like
    C : (p, n) array_like
    D : (n, q) array_like
        The unknown-input matrix (q may be 0).
    rtol : float, optional

    Returns
    -------
    list of Condition
    """
    A, D, C = check_lti(A, D, C, "(4.1)")
    dD, dCD = linalg.rank_decision(D, rtol), linalg.rank_decision(C @ D, rtol)
    margin = min(dD.margin, dCD.margin)
    match = Condition(
        "(4.51) matching",
        "rank(C D) = rank D (the unknown input can be removed)",
        dCD.rank == dD.rank,
        dCD.rank,
        dD.rank,
        margin,
        f"C D {dCD.describe()}; D {dD.describe()}",
        role=Role.SOLVABILITY,
        form=Form.DECIDING,
        reliable=margin >= RELIABLE_MARGIN,
    )
    T = _projector(C, D, rtol)
    det = linalg.detectability(T @ A, C, rtol)
    bad = f"; unobservable closed-RHP modes {fmt_modes(det.unobservable)}" if det.unobservable else ""
    detect = Condition(
        "(4.52) detectability",
        "(C, T A) detectable, T = I - D (C D)^+ C",
        det.detectable,
        None,
        None,
        det.margin,
        f"closed-RHP eigenvalues of T A: {fmt_modes(det.closed_rhp_eigenvalues)}{bad}",
        role=Role.DETECTABILITY,
        form=Form.DECIDING,
        reliable=det.reliable,
    )
    return [match, detect]


def _projector(C, D, rtol):
    """T = I − H C with H = D (C D)⁺."""
    n = D.shape[0]
    if D.shape[1] == 0:
        return np.eye(n)
    return np.eye(n) - D @ linalg.pinv(C @ D, rtol) @ C


def design(A, B, C, D, *, poles=None, rtol: float | None = None) -> UnknownInputObserver:
    """The full-order unknown input observer (module docstring).

    Parameters
    ----------
    A : (n, n) array_like
    B : (n, m) array_like or None
    C : (p, n) array_like
    D : (n, q) array_like
        Unknown-input matrix (an (n, 0) matrix: the Luenberger observer).
    poles : sequence of complex, optional
        All n eigenvalues of F (the unobservable modes of (C, T A) included); default: those
        modes kept and the others at −1, −2, …
    rtol : float, optional

    Returns
    -------
    UnknownInputObserver

    Raises
    ------
    ObserverDoesNotExist
        The matching condition fails, (C, T A) is not detectable, or the achieved spectrum
        misses the request.
    InvalidSystem
        Bad shapes or pole request.
    """
    A, B, C = check_lti(A, B, C, "(4.1)")
    D = np.zeros((A.shape[0], 0)) if D is None or np.size(D) == 0 else linalg.as_float_matrix(D, "D (4.1)")
    conds = tuple(conditions(A, C, D, rtol))
    for c in conds:
        if not c.holds:
            raise ObserverDoesNotExist(f"no full-order unknown input observer: {c.label} fails ({c.detail})", c)
    H = D @ linalg.pinv(C @ D, rtol) if D.shape[1] else np.zeros((A.shape[0], C.shape[0]))
    T = np.eye(A.shape[0]) - H @ C
    TA = T @ A
    pl = linalg.place_output_injection(TA, C, None if poles is None else list(poles), "F = T A - K1 C", rtol)
    F = TA - pl.Z @ C
    obs = UnknownInputObserver(A, B, C, D, F, T, pl.Z + F @ H, H, pl.requested, pl.achieved, pl.fixed_modes, conds)
    _verify_hurwitz_and_poles(F, pl.achieved, pl.requested, "F = T A - K1 C")
    return obs
