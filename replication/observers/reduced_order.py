"""Reduced-order (Luenberger) observer, §2.2.5 (2.46)–(2.55).

For y = [I_m 0] x the state splits as x = [x_m; x_u] (measured, unknown) and the
plant reads (2.46a)/(2.48):

    x_m' = A11 x_m + A12 x_u + B1 u,     x_u' = A21 x_m + A22 x_u + B2 u.

The observer has order n − m.  Its state is z = x̂_u − L y ((2.51) as corrected: the
thesis prints "z = x̂_u = L y"), and

    z' = F z + G y + H u,   F = A22 − L A12,  G = A21 − L A11 + F L,  H = B2 − L B1
    x̂_u = z + L y                                                  ((2.53), (2.54))

so that e = x_u − x̂_u obeys e' = (A22 − L A12) e (2.55).  L is placed by output
injection on the pair (A22, A12), which is observable exactly when (C, A) is (the lemma
after (2.55), and its converse; see claim ``ch2.ro_lemma``).

**General C.**  For y = C x with C of full row rank m, the coordinates
x̄ = T x = [C; R] x, with R a basis of the complement of the row space of C (the
remaining unit vectors when C selects states, else an orthonormal basis of ker C,
signs normalised), give C T⁻¹ = [I_m 0]; the blocks above are those of T A T⁻¹ and T B,
and the state estimate is x̂ = T⁻¹ [y; z + L y].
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
from ..tolerances import RELIABLE_MARGIN
from .luenberger import _spectrum_distance, _verify_hurwitz_and_poles, check_lti, detectability_condition

__all__ = [
    "Partition",
    "ReducedOrderObserver",
    "complement_rows",
    "partition",
    "conditions",
    "design",
    "simulate",
    "ReducedRun",
]


def complement_rows(C, rtol: float | None = None) -> np.ndarray:
    """Rows R such that [C; R] is invertible (the coordinate change of the module docstring).

    When C's rows are distinct unit vectors (C selects states, as [I_m 0] of (2.46b)),
    R is made of the other unit vectors in increasing order, so [I_m 0] gives T = I.
    Otherwise R is an orthonormal basis of ker C (transposed), each row's entry of
    largest magnitude made positive so that the result is reproducible.

    Parameters
    ----------
    C : (m, n) array_like, full row rank
    rtol : float, optional

    Returns
    -------
    ndarray of shape (n − m, n)

    Raises
    ------
    InvalidSystem
        C is not of full row rank (the standing assumption of (2.46b)).
    """
    C = np.asarray(C, dtype=float)
    m, n = C.shape
    d = linalg.rank_decision(C, rtol)
    if d.rank != m:
        raise InvalidSystem(
            f"(2.46b): C must have full row rank m = {m} so that y = [I_m 0] x in new coordinates; "
            f"measured {d.describe()}"
        )
    picked = [int(np.flatnonzero(r)[0]) for r in C if np.count_nonzero(r) == 1 and r[np.flatnonzero(r)[0]] == 1.0]
    if len(picked) == m and len(set(picked)) == m:
        rest = [j for j in range(n) if j not in picked]
        return np.eye(n)[rest]
    N = scipy.linalg.null_space(C).T
    for i, row in enumerate(N):
        if row[np.argmax(np.abs(row))] < 0:
            N[i] = -row
    return N


@dataclass(frozen=True)
class Partition:
    """The plant in the coordinates of (2.46): x̄ = T x = [x_m; x_u], y = x_m (2.47)."""

    T: np.ndarray
    m: int  # measured states (outputs)
    A11: np.ndarray
    A12: np.ndarray
    A21: np.ndarray
    A22: np.ndarray
    B1: np.ndarray
    B2: np.ndarray

    @property
    def Tinv(self) -> np.ndarray:
        """T⁻¹ (x = T⁻¹ x̄)."""
        return np.linalg.inv(self.T)


def partition(A, B, C, rtol: float | None = None) -> Partition:
    """Blocks of (2.46a) for y = C x, C of full row rank (module docstring).

    Parameters
    ----------
    A : (n, n) array_like
    B : (n, q) array_like or None
    C : (m, n) array_like
    rtol : float, optional
        Relative rank tolerance (full row rank of C).

    Returns
    -------
    Partition

    Raises
    ------
    InvalidSystem
        Bad shapes or entries, or C not of full row rank.
    """
    A, B, C = check_lti(A, B, C, "(2.46)")
    m = C.shape[0]
    T = np.vstack([C, complement_rows(C, rtol)])
    Ti = np.linalg.inv(T)
    Ab, Bb = T @ A @ Ti, T @ B
    return Partition(T, m, Ab[:m, :m], Ab[:m, m:], Ab[m:, :m], Ab[m:, m:], Bb[:m], Bb[m:])


def conditions(A, C, rtol: float | None = None) -> list[Condition]:
    """Existence conditions of the reduced-order observer, evaluated without designing.

    * ``(2.55)`` observability: the pair (A12, A22) (output matrix A12) is observable,
      i.e. eig(A22 − L A12) can be placed arbitrarily ("must be completely observable");
    * ``(2.55)`` detectability: some L makes A22 − L A12 Hurwitz (e → 0).

    Parameters
    ----------
    A : (n, n) array_like
    C : (m, n) array_like
    rtol : float, optional

    Returns
    -------
    list of replication.conditions.Condition

    Raises
    ------
    InvalidSystem
        Bad shapes or entries, or C not of full row rank.
    """
    from .luenberger import observability

    P = partition(A, None, C, rtol)
    k = P.A22.shape[0]
    if k == 0:
        return [
            Condition("(2.55)", "(A12, A22) observable (nothing unmeasured)", True, 0, 0, float("inf")),
            Condition(
                "(2.55)",
                "(A12, A22) detectable (nothing unmeasured)",
                True,
                None,
                None,
                float("inf"),
                role=Role.DETECTABILITY,
                form=Form.DECIDING,
            ),
        ]
    obs = observability(P.A22, P.A12, rtol)
    det = linalg.detectability(P.A22, P.A12, rtol)
    bad = f"; unobservable closed-RHP modes {fmt_modes(det.unobservable)}" if det.unobservable else ""
    return [
        Condition(
            "(2.55)",
            "(A12, A22) observable: eig(A22 - L A12) assignable",
            obs.rank == k,
            obs.rank,
            k,
            obs.margin,
            obs.describe(),
            reliable=obs.margin >= RELIABLE_MARGIN,
        ),
        Condition(
            "(2.55)",
            "(A12, A22) detectable: some L makes A22 - L A12 Hurwitz",
            det.detectable,
            None,
            None,
            det.margin,
            f"closed-RHP eigenvalues of A22: {fmt_modes(det.closed_rhp_eigenvalues)}{bad}",
            role=Role.DETECTABILITY,
            form=Form.DECIDING,
            reliable=det.reliable,
        ),
    ]


@dataclass(frozen=True)
class ReducedOrderObserver:
    """z' = F z + G y + H u, x̂_u = z + L y ((2.51) corrected, (2.53d), (2.54a)–(2.54c))."""

    partition: Partition
    L: np.ndarray
    requested_poles: tuple[complex, ...]
    achieved_poles: tuple[complex, ...]
    fixed_modes: tuple[complex, ...]
    conditions: tuple[Condition, ...]
    method: str

    @property
    def F(self) -> np.ndarray:
        """F = A22 − L A12 (2.54a), also the error matrix of (2.55c)."""
        P = self.partition
        return P.A22 - self.L @ P.A12

    @property
    def G(self) -> np.ndarray:
        """G = A21 − L A11 + F L (2.54b)."""
        P = self.partition
        return P.A21 - self.L @ P.A11 + self.F @ self.L

    @property
    def H(self) -> np.ndarray:
        """H = B2 − L B1 (2.54c)."""
        P = self.partition
        return P.B2 - self.L @ P.B1

    def derivative(self, z, y, u=None) -> np.ndarray:
        """z' = F z + G y + H u (2.53d).

        Parameters
        ----------
        z : (n − m,) array_like
        y : (m,) array_like
        u : (q,) array_like, optional

        Returns
        -------
        ndarray
        """
        du = self.H @ np.asarray(u, dtype=float) if u is not None and self.H.shape[1] else 0.0
        return self.F @ np.asarray(z, dtype=float) + self.G @ np.asarray(y, dtype=float) + du

    def estimate(self, z, y) -> np.ndarray:
        """x̂ = T⁻¹ [y; z + L y] (y = x_m (2.47); x̂_u = z + L y, (2.51) corrected).

        Parameters
        ----------
        z : (n − m,) or (k, n − m) array_like
        y : (m,) or (k, m) array_like

        Returns
        -------
        ndarray, the state estimate in the original coordinates
        """
        z, y = np.atleast_2d(z), np.atleast_2d(y)
        xbar = np.hstack([y, z + y @ self.L.T])
        out = xbar @ self.partition.Tinv.T
        return out[0] if out.shape[0] == 1 else out

    def residuals(self) -> dict[str, float]:
        """Max-abs residuals, from the matrices: (2.55c) F = A22 − L A12 against the error
        equation, (2.46b) C T⁻¹ = [I 0] is implied by construction, and the poles.

        Returns
        -------
        dict of str to float
        """
        P = self.partition
        # the error equation (2.55a)-(2.55c) requires x_u' − x̂_u' = F e for every state: with
        # x̂_u = z + L y this is A22 − L A12 − F = 0 and A21 − L A11 − G + F L = 0
        return {
            "(2.55c)": float(np.max(np.abs(P.A22 - self.L @ P.A12 - self.F), initial=0.0)),
            "(2.54b)": float(np.max(np.abs(P.A21 - self.L @ P.A11 + self.F @ self.L - self.G), initial=0.0)),
            "poles": _spectrum_distance(self.achieved_poles, self.requested_poles),
        }


def design(A, B, C, *, poles=None, rtol: float | None = None) -> ReducedOrderObserver:
    """Reduced-order observer (2.53)/(2.54) with eig(A22 − L A12) at ``poles``.

    Parameters
    ----------
    A : (n, n) array_like
    B : (n, q) array_like or None
    C : (m, n) array_like, full row rank ((2.46b) after the coordinate change)
    poles : sequence of complex, optional
        All n − m wanted eigenvalues of F = A22 − L A12 (unobservable modes of
        (A12, A22) included).  Default: those kept, the others at −1, −2, …
    rtol : float, optional

    Returns
    -------
    ReducedOrderObserver

    Raises
    ------
    InvalidSystem
        Bad input or an impossible pole request.
    ObserverDoesNotExist
        (A12, A22) not detectable, or the achieved poles miss the request.
    """
    P = partition(A, B, C, rtol)
    conds = tuple(conditions(A, C, rtol))
    det = detectability_condition(conds)
    if not det.holds:
        raise ObserverDoesNotExist(
            f"(2.55): no L makes A22 - L A12 Hurwitz: (A12, A22) is not detectable ({det.detail})", det
        )
    pl = linalg.place_output_injection(
        P.A22, P.A12, None if poles is None else list(poles), "A22 - L A12 (2.55c)", rtol
    )
    obs = ReducedOrderObserver(P, pl.Z, pl.requested, pl.achieved, pl.fixed_modes, conds, pl.method)
    _verify_hurwitz_and_poles(obs.F, obs.achieved_poles, obs.requested_poles, "(2.55c) A22 - L A12")
    return obs


@dataclass(frozen=True)
class ReducedRun:
    """Plant and reduced-order observer on a time grid."""

    t: np.ndarray
    x: np.ndarray  # plant state (original coordinates)
    z: np.ndarray  # observer state
    xhat: np.ndarray  # state estimate T⁻¹ [y; z + L y]
    e: np.ndarray  # x_u − x̂_u (the error of (2.55))


def simulate(obs: ReducedOrderObserver, A, B, x0, z0, t, u=None) -> ReducedRun:
    """Plant ẋ = A x + B u (original coordinates) with the observer (2.53d), jointly and
    exactly for an input linear between samples (first-order hold).

    Parameters
    ----------
    obs : ReducedOrderObserver
    A, B : array_like
        The plant (normally the one the observer was designed for).
    x0 : (n,) array_like
    z0 : (n − m,) array_like
    t : (k,) array_like, increasing
    u : (k, q) array_like, optional

    Returns
    -------
    ReducedRun

    Raises
    ------
    InvalidSystem
        Bad plant matrices, or times not increasing.
    """
    P = obs.partition
    A, B, _ = check_lti(A, B, P.T[: P.m])
    n, k, q = A.shape[0], obs.F.shape[0], B.shape[1]
    t = np.asarray(t, dtype=float).reshape(-1)
    Cm = P.T[: P.m]  # y = C x
    Acl = np.block([[A, np.zeros((n, k))], [obs.G @ Cm, obs.F]])
    Bcl = np.vstack([B, obs.H if q else np.zeros((k, 0))])
    X = simulate_foh(Acl, Bcl, np.concatenate([np.asarray(x0, dtype=float), np.asarray(z0, dtype=float)]), t, u)
    x, z = X[:, :n], X[:, n:]
    y = x @ Cm.T
    xhat = np.atleast_2d(obs.estimate(z, y)).reshape(t.size, n)
    xu = (x @ P.T.T)[:, P.m :]
    return ReducedRun(t, x, z, xhat, xu - (z + y @ obs.L.T))
