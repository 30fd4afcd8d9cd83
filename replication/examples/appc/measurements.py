"""What is measured on the simulated loops: switching statistics and the actuator's lag (Fig. C.4),
discretization chatter (forward Euler), the supremum of the equivalent control, grid values."""

from __future__ import annotations

import numpy as np
import scipy.optimize

from ...simulate.sliding import SlidingResult
from ...tolerances import GRID_ROUNDING, SIGN_INTERIOR
from .data import M_GAIN, SETTLING_BAND, WINDOW
from .loops import g_function

__all__ = ["switch_indices", "switching_stats", "actuator_lags", "euler_stats", "sup_abs_weq", "grid_values"]


def switch_indices(sim: SlidingResult) -> np.ndarray:
    """Rows i after which the selection changes: t[i] is the located switching instant.

    Parameters
    ----------
    sim : SlidingResult

    Returns
    -------
    ndarray of int
    """
    return np.nonzero(np.diff(sim.sigma[:, 0]))[0]


def switching_stats(sim: SlidingResult, window=WINDOW) -> dict:
    """Chattering of s = x_d − x on ``window``: amplitude max|s|, time-RMS, switching frequency.

    Parameters
    ----------
    sim : SlidingResult
        From :func:`actuator_loop`.
    window : tuple of float

    Returns
    -------
    dict
        ``amplitude``, ``rms``, ``frequency`` (Hz: half the switches per second),
        ``half_period_min``/``max`` (s), ``n_switches``, ``switch_times`` (all), ``interior``
        (steps whose selection lies inside (−1, 1): sliding).
    """
    idx = switch_indices(sim)
    ts = sim.t[idx]
    tw = ts[(ts >= window[0]) & (ts <= window[1])]
    inw = (sim.t >= window[0]) & (sim.t <= window[1])
    t, s = sim.t[inw], sim.s[inw, 0]
    half = np.diff(tw)
    return dict(
        amplitude=float(np.max(np.abs(s))),
        rms=float(np.sqrt(np.trapezoid(s**2, t) / (t[-1] - t[0]))),
        frequency=float((len(tw) - 1) / (2.0 * (tw[-1] - tw[0]))) if len(tw) > 1 else 0.0,
        half_period_min=float(half.min()) if half.size else float("nan"),
        half_period_max=float(half.max()) if half.size else float("nan"),
        n_switches=int(len(tw)),
        switch_times=ts,
        interior=int(np.sum(np.abs(sim.sigma[1:, 0]) < 1 - SIGN_INTERIOR)),
    )


def actuator_lags(sim: SlidingResult, window=WINDOW, dt: float = 1e-4) -> dict:
    """How w follows u in Fig. C.4(b): the delay of w behind u, and how often w settles.

    Parameters
    ----------
    sim : SlidingResult
        From :func:`actuator_loop` (x[:, 1] = w, sigma = u/M).
    window : tuple of float
    dt : float
        Uniform resampling step for the cross-correlation.

    Returns
    -------
    dict
        ``lag`` (s): the shift τ ≥ 0 maximising the correlation of u(t) and w(t + τ) (zero
        means removed), searched up to one mean half-period; ``settled``/``switches``: at how
        many of the switches w was within SETTLING_BAND of the step height 2M of the command
        it had been given; ``rms_ratio``: RMS of w over RMS of u (means removed).
    """
    t, sig, w = sim.t, sim.sigma[:, 0], sim.x[:, 1]
    sw = [i for i in switch_indices(sim) if window[0] <= t[i] <= window[1]]
    gap = np.array([abs(M_GAIN * sig[i] - w[i]) for i in sw]) / (2 * M_GAIN)
    tu = np.arange(window[0], window[1], dt)
    u = M_GAIN * sig[np.minimum(np.searchsorted(t, tu, side="right"), len(t) - 1)]
    u0, w0 = u - u.mean(), np.interp(tu, t, w)
    w0 = w0 - w0.mean()
    n_lag = int(np.mean(np.diff(t[sw])) / dt) if len(sw) > 1 else 1
    corr = [float(np.dot(u0[: len(u0) - k], w0[k:])) for k in range(n_lag)]
    return dict(
        lag=float(np.argmax(corr) * dt),
        settled=int(np.sum(gap <= SETTLING_BAND)),
        switches=len(sw),
        rms_ratio=float(w0.std() / u0.std()),
        half_period=float(np.mean(np.diff(t[sw]))) if len(sw) > 1 else 0.0,
    )


def euler_stats(run: dict, window=WINDOW) -> dict:
    """Discretization chatter of :func:`euler_loop` on ``window``: band max|s| and switches per second.

    Parameters
    ----------
    run : dict
    window : tuple of float

    Returns
    -------
    dict
        ``band``, ``switch_rate`` (1/s).
    """
    t, s, u = run["t"], run["s"], run["u"]
    inw = (t >= window[0]) & (t <= window[1])
    switches = np.count_nonzero(np.diff(np.sign(u[inw])))
    return dict(band=float(np.max(np.abs(s[inw]))), switch_rate=float(switches / (window[1] - window[0])))


def sup_abs_weq() -> tuple[float, float]:
    """sup over t of |w_eq(t)| = |g(sin t, t)| (C.15) on the surface; w_eq is 2π-periodic, so one
    period on a 20 µrad grid, refined by a bounded scalar search, gives the global value.

    Returns
    -------
    (float, float)
        The supremum and where it is attained.
    """
    t = np.linspace(0.0, 2 * np.pi, 314160)
    f = np.abs(g_function(np.sin(t), t))
    i = int(np.argmax(f))
    dt = t[1] - t[0]
    r = scipy.optimize.minimize_scalar(
        lambda tt: -abs(float(g_function(np.sin(tt), tt))),
        bounds=(t[i] - dt, t[i] + dt),
        method="bounded",
        options={"xatol": 1e-12},
    )
    return float(-r.fun), float(r.x)


def grid_values(sim: SlidingResult, h: float) -> dict[int, float]:
    """x at the grid points k h of the step (event sub-steps left out), keyed by k.

    Parameters
    ----------
    sim : SlidingResult
    h : float

    Returns
    -------
    dict of int to float
    """
    q = sim.t / h
    on = np.abs(q - np.round(q)) < GRID_ROUNDING
    return dict(zip(np.round(q[on]).astype(np.int64).tolist(), sim.x[on, 0].tolist()))
