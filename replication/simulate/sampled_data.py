"""A continuous plant observed at sample time h: the continuous observer implemented naively,
and the discrete design of the plant's ZOH model (issue 21 item 4).

The plant x' = A x + B u + D v (Chapter 4's (4.1)) is driven by inputs held over each sample
(the known u by a digital controller, the unknown v a step on the sample grid), so its
states at the sampling instants are *exactly* those of the ZOH model
x[k+1] = A_d x[k] + B_d u[k] + D_d v[k] (:func:`replication.domain.sample_zoh`): what an
observer running at h sees is y[k] = C x[k], nothing else.  Three observers run on those
samples:

* **naive, forward Euler** — the continuous observer (4.4), w' = N w + J y + H u + Γ sgn(e_y),
  executed as w[k+1] = w[k] + h (N w[k] + J y[k] + H u[k] + Γ sgn(e_y[k])).  Its error obeys
  e[k+1] = (I + h N) e[k] ∓ h Γ sgn(e_y[k]) + P (x[k+1] − x[k] − h x'(t_k)) (the Theorem 1
  equations cancel the rest), so it diverges for large errors once the spectral radius of
  I + h N reaches 1 — for a Hurwitz N at h_div = min over eig(N) of 2|Re λ|/|λ|²
  (:func:`euler_divergence_step`) — and its sign term switches at the sample rate: e_y moves
  in the band of Gao's law with a = 1 + h N11, σ = h Γ1 (:mod:`.discrete_sliding`), the
  saw-tooth of Fig. 4.6;
* **naive, held inputs** — the same observer discretised exactly with y, u and sgn(e_y) held
  over the sample (``scipy.signal.cont2discrete``, ZOH): stable whenever N is Hurwitz, but its
  error is forced by the plant state, because e^{N h} P − P A_d + Φ(h) J C ≠ 0 in general (the
  continuous equations do not make the sampled ones hold);
* **discrete design** — the Design Algorithm on the ZOH model (:mod:`replication.observers.discrete`),
  N22 Schur, with the discrete reaching law (:func:`replication.simulate.discrete_sliding.error_injection`):
  exact at the samples, its error is the reaching law's alone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..domain import sample_zoh
from .discrete_sliding import ReachingLaw, error_injection

__all__ = ["SampledRun", "plant_samples", "euler_divergence_step", "naive_euler", "naive_hold", "discrete_observer"]


@dataclass(frozen=True)
class SampledRun:
    """An observer's estimate at the samples.

    Attributes
    ----------
    t : ndarray
        (K + 1,) sampling instants.
    zhat : ndarray
        (K + 1, p).
    e : ndarray
        (K + 1, p) z − ẑ (Chapter 4's sign).
    ey : ndarray
        (K + 1, r̃) the sliding variable the observer computes, G y − K ẑ.
    diverged_at : float
        First time ‖e‖ exceeded the divergence bound (nan if never; the run stops there).
    """

    t: np.ndarray
    zhat: np.ndarray
    e: np.ndarray
    ey: np.ndarray
    diverged_at: float = float("nan")


def plant_samples(A, B, D, x0, u, v, h: float, steps: int) -> np.ndarray:
    """x[k] of x' = A x + B u + D v with u, v held over each sample: exact (the ZOH model).

    Parameters
    ----------
    A, B, D : array_like
    x0 : (n,) array_like
    u : callable
        u(t_k) → (m,) held on [t_k, t_{k+1}).
    v : callable
        v(t_k) → (q,), likewise.
    h : float
    steps : int

    Returns
    -------
    ndarray of shape (steps + 1, n)
    """
    B, D = np.asarray(B, dtype=float), np.asarray(D, dtype=float)
    m = B.shape[1]
    zs = sample_zoh(A, np.hstack([B, D]), h)
    Ad, Bd, Dd = zs.Ad, zs.Bd[:, :m], zs.Bd[:, m:]
    X = np.empty((steps + 1, Ad.shape[0]))
    X[0] = np.asarray(x0, dtype=float)
    for k in range(steps):
        t = k * h
        X[k + 1] = Ad @ X[k] + Bd @ np.atleast_1d(u(t)) + Dd @ np.atleast_1d(v(t))
    return X


def euler_divergence_step(N) -> float:
    """The sample time beyond which I + h N has spectral radius ≥ 1 (forward Euler of x' = N x).

    |1 + h λ| < 1 iff 0 < h < 2|Re λ|/|λ|² for Re λ < 0; none for Re λ ≥ 0.

    Parameters
    ----------
    N : (p, p) array_like

    Returns
    -------
    float
        min over the eigenvalues of 2|Re λ|/|λ|² (0 when N has an eigenvalue with Re λ ≥ 0,
        inf for N = 0).
    """
    ev = np.linalg.eigvals(np.asarray(N, dtype=float))
    out = float("inf")
    for lam in ev:
        if abs(lam) == 0:
            continue
        if lam.real >= 0:
            return 0.0
        out = min(out, 2 * abs(lam.real) / abs(lam) ** 2)
    return out


def _output(des, y, w, ey_of):
    zhat = w + des.matrices[des.spec.feedthrough] @ y
    return zhat, ey_of(zhat, y)


def _run(des, Y, U, Z, w0, h, step, bound) -> SampledRun:
    """Iterate w[k+1] = step(k, w[k], y[k], u[k], e_y[k]); stop when ‖z − ẑ‖ > bound."""
    K = Y.shape[0] - 1
    p = w0.shape[0]
    zh, E, EY = np.full((K + 1, p), np.nan), np.full((K + 1, p), np.nan), np.full((K + 1, des.r_tilde), np.nan)
    w, div = np.asarray(w0, dtype=float), float("nan")
    for k in range(K + 1):
        zhat = w + des.matrices[des.spec.feedthrough] @ Y[k]
        zh[k], E[k], EY[k] = zhat, Z[k] - zhat, des.sliding_variable(zhat, Y[k])
        if not np.all(np.abs(E[k]) <= bound):
            div = k * h
            break
        if k < K:
            w = step(k, w, Y[k], U[k], EY[k])
    return SampledRun(h * np.arange(K + 1), zh, E, EY, div)


def naive_euler(des, Y, U, Z, w0, h: float, bound: float) -> SampledRun:
    """The continuous observer by forward Euler at sample time h (module docstring).

    Parameters
    ----------
    des : ObserverDesign
        A continuous design with channels y, u, sgn (Ch. 4, Ch. 6).
    Y, U, Z : ndarray
        (K + 1, ·) samples of y, u and the true z.
    w0 : (p,) array_like
    h : float
    bound : float
        The run stops as diverged when some |z − ẑ| exceeds it.

    Returns
    -------
    SampledRun
    """
    N, J, H, Gam = (des.matrices[k] for k in ("N", "J", "H", "Gamma"))

    def step(k, w, y, u, ey):
        return w + h * (N @ w + J @ y + H @ u + Gam @ np.sign(ey))

    return _run(des, Y, U, Z, w0, h, step, bound)


def naive_hold(des, Y, U, Z, w0, h: float, bound: float) -> SampledRun:
    """The continuous observer discretised exactly with its inputs held (ZOH) at sample time h.

    Parameters
    ----------
    des : ObserverDesign
    Y, U, Z : ndarray
    w0 : (p,) array_like
    h : float
    bound : float

    Returns
    -------
    SampledRun
    """
    N, J, H, Gam = (des.matrices[k] for k in ("N", "J", "H", "Gamma"))
    p = N.shape[0]
    big = scipy.linalg.expm(np.block([[N * h, np.eye(p) * h], [np.zeros((p, 2 * p))]]))
    eNh, Phi = big[:p, :p], big[:p, p:]
    PJ, PH, PG = Phi @ J, Phi @ H, Phi @ Gam

    def step(k, w, y, u, ey):
        return eNh @ w + PJ @ y + PH @ u + PG @ np.sign(ey)

    return _run(des, Y, U, Z, w0, h, step, bound)


def discrete_observer(
    des, law: ReachingLaw, Y, U, Z, w0, h: float, bound: float, *, decouple: bool = False
) -> SampledRun:
    """A discrete design (N22 Schur) with the reaching law's injection computed from e_y alone.

    w[k+1] = N w + J y + H u + ι[k], ι = error_sign · Qᵀ v with v the law's input in the
    partitioned error coordinates (:func:`replication.simulate.discrete_sliding.error_injection`).

    Parameters
    ----------
    des : ObserverDesign
        From :func:`replication.observers.discrete.design` (``.design``).
    law : ReachingLaw
    Y, U, Z : ndarray
    w0 : (p,) array_like
    h : float
    bound : float
    decouple : bool, optional
        Also inject −N21 e_y into e_1.

    Returns
    -------
    SampledRun
    """
    N, J, H = (des.matrices[k] for k in ("N", "J", "H"))
    Nb, Q, rt, sign = des.N_blocks, des.Q, des.r_tilde, des.spec.error_sign

    def step(k, w, y, u, ey):
        return N @ w + J @ y + H @ u + sign * Q.T @ error_injection(Nb, rt, law, decouple, ey)

    return _run(des, Y, U, Z, w0, h, step, bound)
