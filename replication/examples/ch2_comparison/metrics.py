"""The measurements of §2.3.5: RMS errors and settling times of the runs, the part of the steady error
that the noise does not explain, the activity of the NESO's fal nonlinearity, closed-loop tracking."""

from __future__ import annotations

import numpy as np

from ...tolerances import TIME_RTOL
from .data import FAL_DELTA, OBSERVERS, OPEN_CONDITIONS, PLANTS, SS_WINDOW, STEPS_PER_SAMPLE, T_CLOSED, T_OPEN, U_STEP
from .runs import n_steps, simulate_neso, step_of
from .signals import noise_per_step

__all__ = ["rms", "settling_time", "open_metrics", "neso_fal_activity", "closed_metrics"]


def rms(t: np.ndarray, e: np.ndarray, window=None) -> float:
    """Root mean square of ``e`` on the grid points of ``window`` (all points when None).

    Parameters
    ----------
    t, e : ndarray
    window : (float, float), optional

    Returns
    -------
    float
    """
    m = np.ones_like(t, dtype=bool) if window is None else (t >= window[0] - TIME_RTOL) & (t <= window[1] + TIME_RTOL)
    return float(np.sqrt(np.mean(np.asarray(e)[m] ** 2)))


def settling_time(t: np.ndarray, e: np.ndarray, band: float) -> float:
    """The last time |e| exceeds ``band`` (0 if never): after it the error stays inside.

    Parameters
    ----------
    t, e : ndarray
    band : float

    Returns
    -------
    float
    """
    out = np.nonzero(np.abs(e) > band)[0]
    return 0.0 if not out.size else float(t[min(out[-1] + 1, len(t) - 1)])


def open_metrics(runs: dict, quiet: dict, clean: dict, tune: dict) -> dict:
    """RMS errors per observer and condition (whole run, steady window), the part the noise does not
    explain, settling times of the noise-free nominal runs.

    Parameters
    ----------
    runs : dict
        condition -> observer -> :func:`~.runs.open_loop_run` result (with noise).
    quiet : dict
        observer -> :func:`~.runs.open_loop_run_at_rest` result (the same noise).
    clean : dict
        observer -> noise-free nominal run.
    tune : dict
        :func:`~.tuning.equal_noise_rule` result (its ``target`` is the settling band).

    Returns
    -------
    dict
        (condition, observer) -> metrics; ("aggregate", observer) -> RMS over the conditions.
    """
    out = {}
    for cond, by in runs.items():
        for name, r in by.items():
            t = r["t"]
            out[(cond, name)] = dict(
                pos=rms(t, r["e_pos"]),
                vel=rms(t, r["e_vel"]),
                pos_ss=rms(t, r["e_pos"], SS_WINDOW),
                vel_ss=rms(t, r["e_vel"], SS_WINDOW),
                pos_peak=float(np.max(np.abs(r["e_pos"]))),
                vel_peak=float(np.max(np.abs(r["e_vel"]))),
                sliding=r["sliding"],
            )
    for name, q in quiet.items():
        r = runs["nominal"][name]
        m = out[("nominal", name)]
        m["pos_unexplained"] = rms(r["t"], r["e_pos"] - q["e_pos"], SS_WINDOW) / rms(q["t"], q["e_pos"], SS_WINDOW)
        m["vel_unexplained"] = rms(r["t"], r["e_vel"] - q["e_vel"], SS_WINDOW) / rms(q["t"], q["e_vel"], SS_WINDOW)
        c = clean[name]
        m["t_settle"] = settling_time(c["t"], c["e_vel"], tune["target"])
    for name in OBSERVERS:
        out[("aggregate", name)] = {
            k: float(np.sqrt(np.mean([out[(c, name)][k] ** 2 for c in OPEN_CONDITIONS]))) for k in ("pos", "vel")
        }
    return out


def neso_fal_activity(noise: np.ndarray, omega: float, *, steps: int = STEPS_PER_SAMPLE) -> dict:
    """Fraction of steps on which the NESO's error |e| = |z1 − y_m| exceeds δ (fal nonlinear), per condition.

    Parameters
    ----------
    noise : ndarray
    omega : float
        The NESO's bandwidth.
    steps : int
        Integration steps per noise sample.

    Returns
    -------
    dict
        Open-loop condition -> fraction.
    """
    N = n_steps(T_OPEN, steps)
    v = noise_per_step(noise, N, steps)
    out = {}
    for cond in OPEN_CONDITIONS:
        X, _ = simulate_neso(PLANTS[cond], omega, v, u=U_STEP, h=step_of(steps))
        e = X[1:, 2] - X[1:, 0] - v
        out[cond] = float(np.mean(np.abs(e) > FAL_DELTA))
    return out


def closed_metrics(cl: dict) -> dict:
    """RMS, peak and final tracking error and peak control of each closed-loop run.

    Parameters
    ----------
    cl : dict
        condition -> observer -> :func:`~.runs.closed_loop_run` result.

    Returns
    -------
    dict
        (condition, observer) -> metrics.
    """
    return {
        (cond, name): dict(
            rms=rms(r["t"], r["e"]),
            peak=float(np.max(np.abs(r["e"]))),
            final=float(np.mean(np.abs(r["e"][r["t"] >= T_CLOSED - 0.5]))),
            u_peak=float(np.max(np.abs(r["u"]))),
        )
        for cond, by in cl.items()
        for name, r in by.items()
    }
