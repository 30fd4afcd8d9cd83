"""The loops of Appendix C: the ideal sliding mode of Fig. C.2 and the loop with the actuator (C.2) of
Fig. C.4, both by :func:`replication.simulate.sliding.simulate_sliding`, and the forward-Euler (sampled
relay) implementation of the ideal loop."""

from __future__ import annotations

import math

import numpy as np

from ...simulate.sliding import SlidingResult, simulate_sliding
from .data import A_PLANT, B_PLANT, D_TERMS, H_STEP, M_GAIN, OMEGA, T_END, W0, X0

__all__ = ["disturbance", "g_function", "ideal_loop", "actuator_loop", "euler_loop"]


def disturbance(t):
    """d(t) = 0.2 sin(10 t) + 0.3 cos(20 t) of §C.1.1.

    Parameters
    ----------
    t : float or ndarray

    Returns
    -------
    float or ndarray
    """
    t = np.asarray(t, dtype=float)
    return sum(amp * (np.sin(k * t) if kind == "sin" else np.cos(k * t)) for amp, k, kind in D_TERMS)


def g_function(x, t):
    """g(x, x_d, t) = (ẋ_d − a x − d(t))/b of (C.9), with x_d = sin t; on s = 0 it is w_eq (C.15).

    Parameters
    ----------
    x, t : float or ndarray

    Returns
    -------
    float or ndarray
    """
    return (np.cos(t) - A_PLANT * np.asarray(x) - disturbance(t)) / B_PLANT


def _inputs(n: int):
    """w(t) (d enters the first state) and c(t) = x_d(t) for simulate_sliding, pointwise and vectorised."""

    def w(t):
        out = np.zeros(n)
        out[0] = disturbance(t)
        return out

    def w_many(ts):
        out = np.zeros((len(ts), n))
        out[:, 0] = disturbance(ts)
        return out

    return dict(w=w, c=lambda t: np.array([np.sin(t)]), w_many=w_many, c_many=lambda ts: np.sin(ts)[:, None])


def ideal_loop(h: float = H_STEP, t_end: float = T_END, x0: float = X0) -> SlidingResult:
    """(C.1), (C.4), (C.5) with w = u (Fig. C.2): x' = a x + d + b M σ, σ ∈ Sgn(sin t − x).

    Parameters
    ----------
    h : float
        Step of the implicit integrator.
    t_end : float
    x0 : float
        x(0).

    Returns
    -------
    SlidingResult
        State x; ``s`` is s = x_d − x; ``sigma`` the selection of Sgn(s) (M σ is the control,
        the equivalent control while sliding).
    """
    return simulate_sliding([[A_PLANT]], [[B_PLANT * M_GAIN]], [[-1.0]], [x0], t_end, h, **_inputs(1))


def actuator_loop(
    omega: float = OMEGA, h: float = H_STEP, t_end: float = T_END, x0: float = X0, w0=W0
) -> SlidingResult:
    """(C.1), (C.2), (C.4), (C.5) (Fig. C.4): state (x, w, w'), w'' = ω²(u − w) − 2ω w', u = M σ.

    Parameters
    ----------
    omega : float
        Actuator bandwidth ω = 1/ε.
    h, t_end, x0 : float
    w0 : tuple of float
        (w(0), w'(0)).

    Returns
    -------
    SlidingResult
        ``sigma`` is u/M; ``x[:, 1]`` the actuator output w.
    """
    A = [[A_PLANT, B_PLANT, 0.0], [0.0, 0.0, 1.0], [0.0, -(omega**2), -2.0 * omega]]
    Gam = [[0.0], [0.0], [omega**2 * M_GAIN]]
    return simulate_sliding(A, Gam, [[-1.0, 0.0, 0.0]], [x0, *w0], t_end, h, **_inputs(3))


def euler_loop(h: float, t_end: float = T_END, x0: float = X0) -> dict:
    """Forward Euler of (C.1), (C.5) with the relay sampled and held (a digital implementation).

    Parameters
    ----------
    h : float
        Sampling period.
    t_end, x0 : float

    Returns
    -------
    dict
        ``t``, ``x``, ``s`` = x_d − x and ``u`` (held over [t_k, t_k + h)).
    """
    n = int(round(t_end / h))
    t = h * np.arange(n + 1)
    dd, xd = disturbance(t).tolist(), np.sin(t).tolist()
    x, u = [x0] * (n + 1), [0.0] * (n + 1)
    a, b, M = A_PLANT, B_PLANT, M_GAIN
    for k in range(n):
        s = xd[k] - x[k]
        u[k] = M if s > 0 else (-M if s < 0 else 0.0)
        x[k + 1] = x[k] + h * (a * x[k] + dd[k] + b * u[k])
    u[n] = math.copysign(M, xd[n] - x[n])
    x = np.array(x)
    return dict(t=t, x=x, s=np.sin(t) - x, u=np.array(u))
