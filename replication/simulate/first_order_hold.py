"""Exact simulation of a linear system x' = A x + B u whose input is linear between samples.

The first-order hold is the convention of ``control.forced_response``: with u linear on each
step the propagation is exact up to rounding (Van Loan's block exponential), so an observer
and its plant, simulated jointly, show the error dynamics of the thesis without integration
error.  Used by the classical baselines of Chapters 1–2 (``observers/luenberger.py``,
``observers/reduced_order.py``).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from ..errors import InvalidSystem

__all__ = ["foh_step", "simulate_foh"]


def foh_step(A, B, h: float):
    """Φ, Γa, Γb of x_{k+1} = Φ x_k + Γa u_k + Γb (u_{k+1} − u_k) for u linear on a step of length h.

    Van Loan: the exponential of [[A, B, 0], [0, 0, I/h], [0, 0, 0]] h.

    Parameters
    ----------
    A : (n, n) array
    B : (n, m) array
    h : float

    Returns
    -------
    (ndarray, ndarray, ndarray)
        Φ = e^{Ah}, Γa, Γb.
    """
    n, m = B.shape
    M = np.zeros((n + 2 * m, n + 2 * m))
    M[:n, :n], M[:n, n : n + m], M[n : n + m, n + m :] = A * h, B * h, np.eye(m)
    E = scipy.linalg.expm(M)
    return E[:n, :n], E[:n, n : n + m], E[:n, n + m :]


def simulate_foh(A, B, x0, t, u=None) -> np.ndarray:
    """x' = A x + B u sampled at the times ``t``, u linear between its samples (first-order hold).

    Steps of equal length (to 1e-12) share their propagators.

    Parameters
    ----------
    A : (n, n) array
    B : (n, m) array
    x0 : (n,) array_like
    t : (k,) array_like
        Increasing sample times.
    u : (k, m) array_like, optional
        Input samples (zero if omitted).

    Returns
    -------
    (k, n) ndarray
        The state at the times ``t``.

    Raises
    ------
    InvalidSystem
        Times not increasing, or fewer than two.
    """
    t = np.asarray(t, dtype=float).reshape(-1)
    if t.size < 2 or np.any(np.diff(t) <= 0):
        raise InvalidSystem("simulate: t must be increasing with at least two samples")
    m = B.shape[1]
    U = np.zeros((t.size, m)) if u is None else np.asarray(u, dtype=float).reshape(t.size, m)
    X = np.empty((t.size, A.shape[0]))
    X[0] = x0
    cache = {}
    for k in range(t.size - 1):
        h = t[k + 1] - t[k]
        key = round(h, 12)
        if key not in cache:
            cache[key] = foh_step(A, B, h)
        Phi, Ga, Gb = cache[key]
        X[k + 1] = Phi @ X[k] + Ga @ U[k] + Gb @ (U[k + 1] - U[k])
    return X
