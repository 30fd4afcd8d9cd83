"""Utkin's sliding-mode observer, §2.3.3 (2.60)–(2.74).

Coordinates.  The observer (2.67)–(2.68) needs the plant with its measured part as a
block of the state, x̄ = T x = [x1; y] (x1 unmeasured, n − l entries; y = C x, l):

    x1' = A11 x1 + A12 y + B1 u,     y' = A21 x1 + A22 y + B2 u,

with Aij, Bi the blocks of T A T⁻¹ and T B.  The thesis instead builds T from the input
matrix, (2.61)–(2.64), which gives the control regular form (2.65)–(2.66) (T B = [0; I],
no output); read literally, that form does not make (2.70)–(2.71) follow from
(2.67)–(2.68) (claim ``ch2.utkin_2_67_68``).  Here T = [R; C] with R the complement rows
of :func:`replication.observers.reduced_order.complement_rows` (any T whose last block
row is C would do, e.g. Utkin's [I 0; C1 C2] when det C2 ≠ 0).  The thesis'
transformation (2.64) is available as :func:`regular_form_transform`.

Observer (2.67)–(2.69), in those coordinates,

    x̂1' = A11 x̂1 + A12 ŷ + B1 u + L1 v,   ŷ' = A21 x̂1 + A22 ŷ + B2 u − v,
    v = M sgn(ŷ − y),  M > 0,

and the mismatches x̄1 = x̂1 − x1, ȳ = ŷ − y obey (2.70)–(2.72)

    x̄1' = A11 x̄1 + A12 ȳ + L1 v,   ȳ' = A21 x̄1 + A22 ȳ − v,   v = M sgn(ȳ).

On ȳ = 0 the equivalent control is v_eq = A21 x̄1 (2.73) and x̄1' = (A11 + L1 A21) x̄1
(2.74): the reduced-order observer of §2.2.5 with the blocks renamed (its unmeasured
block is the second one) and L = −L1 (:meth:`UtkinObserver.as_reduced_order`).
Simulation uses :func:`replication.simulate.sliding.simulate_sliding` (implicit,
Filippov-consistent), so ȳ stays at zero after the reaching time.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .. import linalg
from ..conditions import Condition
from ..errors import InvalidSystem, ObserverDoesNotExist
from ..simulate.sliding import SlidingResult, simulate_sliding
from .luenberger import _verify_hurwitz_and_poles, check_lti, detectability_condition
from .reduced_order import complement_rows
from .reduced_order import conditions as _ro_conditions

__all__ = [
    "UtkinObserver",
    "observer_form_transform",
    "regular_form_transform",
    "conditions",
    "design",
    "from_blocks",
    "simulate_error",
    "simulate_observer",
]


def observer_form_transform(C, rtol: float | None = None) -> np.ndarray:
    """T = [R; C] with x̄ = T x = [x1; y] (module docstring).

    Parameters
    ----------
    C : (l, n) array_like, full row rank
    rtol : float, optional
        Relative rank tolerance.

    Returns
    -------
    ndarray of shape (n, n)

    Raises
    ------
    InvalidSystem
        C not of full row rank.
    """
    C = np.asarray(C, dtype=float)
    return np.vstack([complement_rows(C, rtol), C])


def regular_form_transform(B, rtol: float | None = None) -> np.ndarray:
    """The thesis' transformation (2.64), T = [I −B1 B2⁻¹; 0 B2⁻¹] for B = [B1; B2]
    (2.61) with B2 the last m rows, which gives T B = [0; I_m] (the regular form
    (2.65)–(2.66)).

    Parameters
    ----------
    B : (n, m) array_like, rank m, with det B2 ≠ 0
    rtol : float, optional
        Relative rank tolerance.

    Returns
    -------
    ndarray of shape (n, n)

    Raises
    ------
    InvalidSystem
        rank B < m or B2 singular ((2.60), (2.61)).
    """
    B = linalg.as_float_matrix(B, "B (2.61)")
    n, m = B.shape
    if linalg.rank_decision(B, rtol).rank != m:
        raise InvalidSystem(
            f"(2.60): rank(B) = m = {m} is assumed; measured {linalg.rank_decision(B, rtol).describe()}"
        )
    B1, B2 = B[: n - m], B[n - m :]
    d = linalg.rank_decision(B2, rtol)
    if d.rank != m:
        raise InvalidSystem(f"(2.61): det(B2) != 0 is assumed; B2 has {d.describe()}")
    B2i = np.linalg.inv(B2)
    return np.block([[np.eye(n - m), -B1 @ B2i], [np.zeros((m, n - m)), B2i]])


def conditions(A, C, rtol: float | None = None) -> list[Condition]:
    """Existence conditions: (A21, A11) observable / detectable in the coordinates of the
    module docstring, which are those of the reduced-order observer ((2.55), the lemma).

    Parameters
    ----------
    A : (n, n) array_like
    C : (l, n) array_like
    rtol : float, optional
        Relative rank tolerance.

    Returns
    -------
    list of replication.conditions.Condition (labels ``(2.74)``)

    Raises
    ------
    InvalidSystem
        Bad input.
    """
    out = []
    for c in _ro_conditions(A, C, rtol):
        desc = c.description.replace("(A12, A22)", "(A21, A11)").replace("A22 - L A12", "A11 + L1 A21")
        out.append(dataclasses.replace(c, label="(2.74)", description=desc))
    return out


@dataclass(frozen=True)
class UtkinObserver:
    """(2.67)–(2.69) in the coordinates x̄ = T x = [x1; y], with L1 placing
    eig(A11 + L1 A21) (2.74) and the sliding gain M > 0 (2.69)."""

    T: np.ndarray
    l: int  # measured outputs
    A11: np.ndarray
    A12: np.ndarray
    A21: np.ndarray
    A22: np.ndarray
    B1: np.ndarray
    B2: np.ndarray
    L1: np.ndarray
    M: float
    requested_poles: tuple[complex, ...]
    achieved_poles: tuple[complex, ...]
    fixed_modes: tuple[complex, ...]
    conditions: tuple[Condition, ...]
    method: str

    @property
    def Abar(self) -> np.ndarray:
        """T A T⁻¹ = [A11 A12; A21 A22]."""
        return np.block([[self.A11, self.A12], [self.A21, self.A22]])

    @property
    def Bbar(self) -> np.ndarray:
        """T B = [B1; B2]."""
        return np.vstack([self.B1, self.B2])

    @property
    def Gamma(self) -> np.ndarray:
        """Coefficient of σ ∈ Sgn(ȳ) in (2.67)–(2.68): v = M σ enters as [L1; −I] M σ."""
        return self.M * np.vstack([self.L1, -np.eye(self.l)])

    @property
    def K(self) -> np.ndarray:
        """Selects the sliding variable: ȳ = [0 I] [x̄1; ȳ]."""
        k = self.A11.shape[0]
        return np.hstack([np.zeros((self.l, k)), np.eye(self.l)])

    @property
    def sliding_matrix(self) -> np.ndarray:
        """A11 + L1 A21, the matrix of the sliding-mode equation (2.74)."""
        return self.A11 + self.L1 @ self.A21

    def equivalent_control(self, x1bar) -> np.ndarray:
        """v_eq = A21 x̄1 (2.73): the v that keeps ȳ' = 0 on ȳ = 0 in (2.71).

        Parameters
        ----------
        x1bar : (n − l,) or (k, n − l) array_like

        Returns
        -------
        ndarray
        """
        return np.asarray(x1bar, dtype=float) @ self.A21.T

    def as_reduced_order(self) -> dict[str, np.ndarray]:
        """The sliding-mode equation as the reduced-order observer of §2.2.5.

        §2.2.5 orders the state [measured; unknown], so its A22 and A12 are this
        observer's A11 and A21, and its gain is L = −L1: F = A22 − L A12 (2.54a)
        = A11 + L1 A21.

        Returns
        -------
        dict with keys ``A22, A12, L, F`` (in §2.2.5's names)
        """
        L = -self.L1
        return dict(A22=self.A11, A12=self.A21, L=L, F=self.A11 - L @ self.A21)

    def estimate(self, xhat1, yhat) -> np.ndarray:
        """x̂ = T⁻¹ [x̂1; ŷ] (original coordinates; in sliding mode ŷ = y).

        Parameters
        ----------
        xhat1 : (k, n − l) array_like
        yhat : (k, l) array_like

        Returns
        -------
        ndarray of shape (k, n)
        """
        return np.hstack([np.atleast_2d(xhat1), np.atleast_2d(yhat)]) @ np.linalg.inv(self.T).T


def _check_gain(M) -> float:
    try:
        M = float(M)
    except (TypeError, ValueError):
        raise InvalidSystem(f"(2.69): the sliding gain M must be a number, got {M!r}") from None
    if not (np.isfinite(M) and M > 0):
        raise InvalidSystem(f"(2.69): the sliding gain must satisfy M = const > 0, got {M!r}")
    return M


def from_blocks(A11, A12, A21, A22, B1, B2, *, M, poles=None, rtol: float | None = None, T=None) -> UtkinObserver:
    """Utkin observer from the blocks of the plant in the coordinates [x1; y] (T = I).

    Parameters
    ----------
    A11, A12, A21, A22, B1, B2 : array_like
        Blocks as in the module docstring (B1, B2 may have zero columns).
    M : float
        Sliding gain of (2.69), M > 0.
    poles : sequence of complex, optional
        The n − l wanted eigenvalues of A11 + L1 A21 (2.74); default −1, −2, …
        (unobservable modes of (A21, A11) kept).
    rtol : float, optional
    T : (n, n) array_like, optional
        The coordinate change these blocks come from (default identity).

    Returns
    -------
    UtkinObserver

    Raises
    ------
    InvalidSystem
        Bad blocks, gain or pole request.
    ObserverDoesNotExist
        (A21, A11) not detectable, or the achieved poles miss the request.
    """
    M = _check_gain(M)
    mat = lambda X: (lambda a: a if a.ndim == 2 else np.atleast_2d(a))(np.asarray(X, dtype=float))
    A11, A12, A21, A22 = mat(A11), mat(A12), mat(A21), mat(A22)
    k, l = A11.shape[0], A22.shape[0]
    A12, A21 = A12.reshape(k, l), A21.reshape(l, k)  # (0, l) / (l, 0) when nothing is unmeasured
    B2 = np.asarray(B2, dtype=float).reshape(l, -1)
    Ab = np.block([[A11, A12], [A21, A22]])
    Bb = np.vstack([np.asarray(B1, dtype=float).reshape(k, B2.shape[1]), B2])
    Cb = np.hstack([np.zeros((l, k)), np.eye(l)])
    Ab, Bb, Cb = check_lti(Ab, Bb, Cb, "(2.67)-(2.68)")
    conds = tuple(conditions(Ab, Cb, rtol))
    det = detectability_condition(conds)
    if not det.holds:
        raise ObserverDoesNotExist(
            f"(2.74): no L1 makes A11 + L1 A21 Hurwitz: (A21, A11) is not detectable ({det.detail})", det
        )
    A11, A21 = Ab[:k, :k], Ab[k:, :k]
    pl = linalg.place_output_injection(A11, A21, None if poles is None else list(poles), "A11 + L1 A21 (2.74)", rtol)
    T = np.eye(k + l) if T is None else np.asarray(T, dtype=float)
    obs = UtkinObserver(
        T,
        l,
        A11,
        Ab[:k, k:],
        A21,
        Ab[k:, k:],
        Bb[:k],
        Bb[k:],
        -pl.Z,
        M,
        pl.requested,
        pl.achieved,
        pl.fixed_modes,
        conds,
        pl.method,
    )
    _verify_hurwitz_and_poles(obs.sliding_matrix, obs.achieved_poles, obs.requested_poles, "(2.74) A11 + L1 A21")
    return obs


def design(A, B, C, *, M, poles=None, rtol: float | None = None) -> UtkinObserver:
    """Utkin observer for ẋ = A x + B u, y = C x (C of full row rank l).

    Parameters
    ----------
    A : (n, n) array_like
    B : (n, q) array_like or None
    C : (l, n) array_like
    M : float
        Sliding gain (2.69).  Sliding on ȳ = 0 is reached and kept while
        M > |A21 x̄1 + A22 ȳ| componentwise (the condition behind "M takes a high but
        finite value"); the design does not know the initial error, so it cannot check it.
    poles : sequence of complex, optional
        Eigenvalues of A11 + L1 A21 (2.74).
    rtol : float, optional

    Returns
    -------
    UtkinObserver

    Raises
    ------
    InvalidSystem
        Bad input (shapes, entries, rank C, M).
    ObserverDoesNotExist
        (C, A) not detectable.
    """
    A, B, C = check_lti(A, B, C, "(2.60)")
    T = observer_form_transform(C, rtol)
    Ti = np.linalg.inv(T)
    Ab, Bb = T @ A @ Ti, T @ B
    k = A.shape[0] - C.shape[0]
    return from_blocks(Ab[:k, :k], Ab[:k, k:], Ab[k:, :k], Ab[k:, k:], Bb[:k], Bb[k:], M=M, poles=poles, rtol=rtol, T=T)


def simulate_error(obs: UtkinObserver, x1bar0, ybar0, t_end: float, h: float) -> SlidingResult:
    """The mismatch equations (2.70)–(2.72) from (x̄1(0), ȳ(0)).

    Parameters
    ----------
    obs : UtkinObserver
    x1bar0 : (n − l,) array_like
    ybar0 : (l,) array_like
    t_end, h : float
        Horizon and step of the implicit sliding-mode integrator.

    Returns
    -------
    replication.simulate.sliding.SlidingResult
        ``x`` holds [x̄1, ȳ]; ``s`` is ȳ; M·``sigma`` is the (discrete equivalent) v.
    """
    X0 = np.concatenate([np.asarray(x1bar0, dtype=float).reshape(-1), np.asarray(ybar0, dtype=float).reshape(-1)])
    return simulate_sliding(obs.Abar, obs.Gamma, obs.K, X0, t_end, h)


def simulate_observer(
    obs: UtkinObserver, y, u, xhat1_0, yhat0, t_end: float, h: float, *, y_many=None, u_many=None
) -> SlidingResult:
    """The observer (2.67)–(2.69) driven by measured y(t) and known u(t).

    Parameters
    ----------
    obs : UtkinObserver
    y : callable t -> (l,) array
        The plant output (in the observer's coordinates y = C x it is the same signal).
    u : callable t -> (q,) array, or None
    xhat1_0, yhat0 : array_like
        Initial observer state.
    t_end, h : float
    y_many, u_many : callable, optional
        Vectorised versions (rows = times), used for speed when given.

    Returns
    -------
    replication.simulate.sliding.SlidingResult
        ``x`` holds [x̂1, ŷ]; ``s`` is ŷ − y.
    """
    q = obs.B1.shape[1]
    w = None if (u is None or q == 0) else (lambda t: obs.Bbar @ np.asarray(u(t), dtype=float).reshape(q))
    w_many = (
        None if (w is None or u_many is None) else (lambda ts: np.asarray(u_many(ts)).reshape(len(ts), q) @ obs.Bbar.T)
    )
    c = lambda t: -np.asarray(y(t), dtype=float).reshape(obs.l)
    c_many = None if y_many is None else (lambda ts: -np.asarray(y_many(ts)).reshape(len(ts), obs.l))
    X0 = np.concatenate([np.asarray(xhat1_0, dtype=float).reshape(-1), np.asarray(yhat0, dtype=float).reshape(-1)])
    return simulate_sliding(obs.Abar, obs.Gamma, obs.K, X0, t_end, h, w=w, c=c, w_many=w_many, c_many=c_many)
