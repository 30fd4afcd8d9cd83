"""The test signals of the comparison study: held white measurement noise, the trapezoidal profile
and the load-torque disturbance."""

from __future__ import annotations

import numpy as np

from .data import DIST_AMP, DIST_FREQ, NOISE_SEED, NOISE_STD, PROFILE, STEPS_PER_SAMPLE

__all__ = ["noise_record", "noise_per_step", "trapezoid", "disturbance"]


def noise_record(n_samples: int, std: float | None = None, seed: int | None = None) -> np.ndarray:
    """The held white-noise samples v_j (one per NOISE_TS), seeded.

    Parameters
    ----------
    n_samples : int
    std : float, optional
        Default NOISE_STD.
    seed : int, optional
        Default NOISE_SEED.

    Returns
    -------
    ndarray
    """
    std = NOISE_STD if std is None else std
    return std * np.random.default_rng(NOISE_SEED if seed is None else seed).standard_normal(n_samples)


def noise_per_step(noise: np.ndarray, n_steps: int, steps: int = STEPS_PER_SAMPLE) -> np.ndarray:
    """Noise seen on each integration step: sample j on [j Ts, (j+1) Ts).

    Parameters
    ----------
    noise : ndarray
        Held samples (:func:`noise_record`).
    n_steps : int
    steps : int
        Integration steps per noise sample.

    Returns
    -------
    ndarray
    """
    return noise[np.arange(n_steps) // steps]


def trapezoid(t, t0=None, distance=None, speed=None, accel=None):
    """Trapezoidal motion profile (r, r', r'') at the times ``t`` (vectorised).

    Parameters
    ----------
    t : array_like
    t0, distance, speed, accel : float, optional
        Start time, travel, cruise speed and acceleration (default: PROFILE).

    Returns
    -------
    (ndarray, ndarray, ndarray)
    """
    t0, distance, speed, accel = (
        PROFILE[k] if v is None else v
        for k, v in (("t0", t0), ("distance", distance), ("speed", speed), ("accel", accel))
    )
    t = np.asarray(t, dtype=float)
    ta = speed / accel
    tc = distance / speed - ta  # cruise duration
    s = t - t0
    t1, t2, t3 = ta, ta + tc, 2 * ta + tc
    acc = np.select([s < 0, s < t1, s < t2, s < t3], [0.0, accel, 0.0, -accel], 0.0)
    vel = np.select([s < 0, s < t1, s < t2, s < t3], [0.0, accel * s, speed, speed - accel * (s - t2)], 0.0)
    d1 = 0.5 * accel * t1**2
    pos = np.select(
        [s < 0, s < t1, s < t2, s < t3],
        [
            0.0,
            0.5 * accel * s**2,
            d1 + speed * (s - t1),
            d1 + speed * tc + speed * (s - t2) - 0.5 * accel * (s - t2) ** 2,
        ],
        distance,
    )
    return pos, vel, acc


def disturbance(t, kind: str):
    """The load torque d(t) of a closed-loop test (N m): zero, or the sinusoid of Fig. 2.12.

    Parameters
    ----------
    t : array_like
    kind : str
        A closed-loop condition name.

    Returns
    -------
    ndarray
    """
    t = np.asarray(t, dtype=float)
    return DIST_AMP * np.sin(2 * np.pi * DIST_FREQ * t) if kind == "sinusoid" else np.zeros_like(t)
