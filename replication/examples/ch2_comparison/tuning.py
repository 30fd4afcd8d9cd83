"""The equal-noise rule of [48] made exact: each observer's one bandwidth parameter solved for so that
its steady RMS velocity-estimation error under the noise alone equals the HGO's."""

from __future__ import annotations

import math

import numpy as np

from .data import NOISE_WINDOW, NOMINAL, OBSERVERS, OMEGA_HGO, STEPS_PER_SAMPLE, TUNE_BRACKET, TUNE_MAX_ITER, TUNE_XTOL
from .metrics import rms
from .runs import open_loop_run_at_rest

__all__ = ["noise_only_rms", "tune_equal_noise", "equal_noise_rule"]


def noise_only_rms(
    name: str, bandwidth: float, noise: np.ndarray, *, steps: int = STEPS_PER_SAMPLE
) -> tuple[float, float]:
    """Steady-state RMS estimation errors (position, velocity) under the noise alone (plant at rest).

    Parameters
    ----------
    name : str
    bandwidth : float
    noise : ndarray
    steps : int
        Integration steps per noise sample.

    Returns
    -------
    (float, float)
    """
    run = open_loop_run_at_rest(name, bandwidth, noise, steps=steps)
    return rms(run["t"], run["e_pos"], NOISE_WINDOW), rms(run["t"], run["e_vel"], NOISE_WINDOW)


def tune_equal_noise(
    name: str, target: float, noise: np.ndarray, *, steps: int = STEPS_PER_SAMPLE
) -> tuple[float, float]:
    """The bandwidth at which observer ``name``'s noise-only RMS velocity error equals ``target``.

    The noise RMS grows like a power of the observer's correction gain: the bandwidth for the
    HGO and the ESOs, |L1| = λ − a for the SMO (its velocity estimate takes in the noise through
    L1 v only).  So log RMS is nearly linear in x = log(gain), and a secant iteration on it from
    the gains of OMEGA_HGO and OMEGA_HGO/2, kept inside TUNE_BRACKET × OMEGA_HGO, converges in a
    few runs.

    Parameters
    ----------
    name : str
    target : float
    noise : ndarray
    steps : int
        Integration steps per noise sample.

    Returns
    -------
    (float, float)
        The bandwidth and the RMS it achieves.

    Raises
    ------
    ValueError
        When the target is not reached inside TUNE_BRACKET, or the iteration does not converge.
    """
    off = NOMINAL.a if name == "SMO" else 0.0
    bw = lambda x: off + math.exp(x)
    g = lambda x: math.log(noise_only_rms(name, bw(x), noise, steps=steps)[1] / target)
    # the SMO's sliding pole must lie beyond the plant's own (λ > a, L1 < 0) for the log gain to exist
    lo, hi = (math.log(max(f * OMEGA_HGO, off * (1 + TUNE_XTOL)) - off) for f in TUNE_BRACKET)
    x0, x1 = math.log(OMEGA_HGO - off), math.log(OMEGA_HGO / 2 - off)
    g0, g1 = g(x0), g(x1)
    for _ in range(TUNE_MAX_ITER):
        x2 = min(hi, max(lo, x1 - g1 * (x1 - x0) / (g1 - g0) if g1 != g0 else x1))
        if x2 in (lo, hi) and x1 == x2:  # pushed against a bound twice: the target lies beyond it
            raise ValueError(
                f"{name}: the noise RMS target {target:.4g} is not reached for bandwidths {bw(lo):.4g}..{bw(hi):.4g}"
            )
        x0, g0, x1 = x1, g1, x2
        g1 = g(x1)
        if abs(x1 - x0) <= TUNE_XTOL:
            return bw(x1), target * math.exp(g1)
    raise ValueError(f"{name}: the equal-noise solve did not converge in {TUNE_MAX_ITER} iterations")


def equal_noise_rule(noise: np.ndarray, *, steps: int = STEPS_PER_SAMPLE) -> dict:
    """The equal-noise rule: HGO at OMEGA_HGO, the others solved to its noise-only velocity RMS.

    Parameters
    ----------
    noise : ndarray
    steps : int
        Integration steps per noise sample.

    Returns
    -------
    dict
        ``target`` (the HGO's RMS), ``bandwidth``, ``vel_rms`` (achieved), ``pos_rms`` per observer.
    """
    target = noise_only_rms("HGO", OMEGA_HGO, noise, steps=steps)[1]
    bw = {"HGO": OMEGA_HGO}
    achieved = {"HGO": target}
    for name in ("SMO", "NESO", "LESO"):
        bw[name], achieved[name] = tune_equal_noise(name, target, noise, steps=steps)
    pos = {name: noise_only_rms(name, bw[name], noise, steps=steps)[0] for name in OBSERVERS}
    return dict(target=target, bandwidth=bw, vel_rms=achieved, pos_rms=pos)
