"""The runs of §2.3.5: plant and observer together in the open-loop step tests (Figs 2.6–2.8), at rest
under the noise alone (the equal-noise rule), and in the closed loops of Fig. 2.9 (Figs 2.10–2.12).

Linear observers (HGO, SMO, LESO) run with the plant as one linear system with sign terms
(:func:`replication.simulate.fixed_step_sign.simulate_linear_sign`); the NESO loops by RK4 with the
friction sign implicit (:func:`replication.simulate.fixed_step_sign.simulate_rk4_sign`).  Every run
takes ``steps``, the integration steps per noise sample (step h = NOISE_TS / steps).
"""

from __future__ import annotations

import math

import numpy as np

from ...simulate.fixed_step_sign import GL3_NODES, simulate_linear_sign, simulate_rk4_sign
from ...tolerances import SIGN_INTERIOR
from .data import (
    FAL_ALPHAS,
    FAL_DELTA,
    NOISE_TS,
    NOMINAL,
    OMEGA_C,
    PLANTS,
    STEPS_PER_SAMPLE,
    T_CLOSED,
    T_OPEN,
    U_STEP,
    Plant,
)
from .observers import LinearObserver, linear_observer, neso_gains
from .signals import disturbance, noise_per_step, trapezoid

__all__ = [
    "simulate_neso",
    "joint_linear",
    "sign_offsets",
    "open_loop_run",
    "open_loop_run_at_rest",
    "closed_loop_run",
    "step_of",
    "n_steps",
]


def step_of(steps: int) -> float:
    """The integration step h for ``steps`` steps per noise sample.

    Parameters
    ----------
    steps : int

    Returns
    -------
    float
    """
    return NOISE_TS / steps


def n_steps(t_end: float, steps: int) -> int:
    """The number of integration steps on [0, t_end].

    Parameters
    ----------
    t_end : float
    steps : int
        Integration steps per noise sample.

    Returns
    -------
    int
    """
    return int(round(t_end / step_of(steps)))


def simulate_neso(
    plant: Plant,
    omega: float,
    v_step,
    *,
    u=None,
    ref=None,
    dist=None,
    delta: float | None = None,
    b0: float | None = None,
    h: float | None = None,
    x0=None,
):
    """The plant (with Coulomb friction) and the NESO together, open loop or in the ADRC loop.

    State (θ, ω, z1, z2, z3).  Plant: θ' = ω, ω' = −a ω + b (u + d) − b F_c σ, σ ∈ Sgn(ω);
    NESO (§2.3.4, Han): e = z1 − y_m, z1' = z2 − β1 fal(e, 1, δ), z2' = z3 − β2 fal(e, ½, δ) + b0 u,
    z3' = −β3 fal(e, ¼, δ).  Open loop u is given; in the loop u = (r'' + kp (r − z1) + kd (r' − z2) − z3)/b0.
    Classical RK4 with σ held over the step, σ_{k+1} ∈ Sgn(ω_{k+1}) implicit
    (:func:`replication.simulate.fixed_step_sign.simulate_rk4_sign`) with the plant's exact
    sensitivity B_f = −b F_c (1 − e^{−a h})/a.

    Parameters
    ----------
    plant : Plant
    omega : float
        NESO bandwidth (gains from :func:`neso_gains`).
    v_step : (N,) array
        Measurement noise on each step.
    u : float, optional
        Open-loop input (N m), constant.  Exactly one of ``u`` and ``ref`` is given.
    ref : (N, 3, 3) array, optional
        (r, r', r'') at the start, middle and end (left limit) of each step: closed loop.
    dist : (N, 3) array, optional
        Load torque d at the same three points (default zero).
    delta, b0 : float, optional
        fal's linear segment and the input gain (default FAL_DELTA and the nominal b).
    h : float, optional
        Step (default: that of STEPS_PER_SAMPLE).
    x0 : (5,) array, optional

    Returns
    -------
    X : (N+1, 5) array
    sigma : (N+1,) array
        Friction selection on the step ending at each grid time.

    Raises
    ------
    ValueError
        When the friction sign iteration does not converge.
    """
    h = step_of(STEPS_PER_SAMPLE) if h is None else h
    delta = FAL_DELTA if delta is None else delta
    b0 = NOMINAL.b if b0 is None else b0
    a, b, fc = plant.a, plant.b, plant.coulomb
    b1, b2, b3 = neso_gains(omega, delta)
    dl2, dl3 = delta ** (1 - FAL_ALPHAS[1]), delta ** (1 - FAL_ALPHAS[2])
    al2, al3 = FAL_ALPHAS[1], FAL_ALPHAS[2]
    kp, kd = OMEGA_C**2, 2 * OMEGA_C
    N = len(v_step)
    if (u is None) == (ref is None):
        raise ValueError("give exactly one of u (open loop) and ref (closed loop)")
    dist = np.zeros((N, 3)) if dist is None else np.asarray(dist, dtype=float)
    closed = ref is not None

    def field(x, p, sig):
        th, om, z1, z2, z3 = x
        rr, dd, v = p
        uu = (rr[2] + kp * (rr[0] - z1) + kd * (rr[1] - z2) - z3) / b0 if closed else u
        e = z1 - th - v
        ae = abs(e)
        if ae <= delta:
            f2, f3 = e / dl2, e / dl3
        else:
            f2, f3 = math.copysign(ae**al2, e), math.copysign(ae**al3, e)
        return (om, -a * om + b * (uu + dd) - b * fc * sig, z2 - b1 * e, z3 - b2 * f2 + b0 * uu, -b3 * f3)

    ref = np.asarray(ref, dtype=float) if closed else np.zeros((N, 3, 3))
    v = [float(c) for c in v_step]
    # p = (r, d, v) at the start, middle and end of each step
    stage_args = list(zip(*(zip(ref[:, j].tolist(), dist[:, j].tolist(), v) for j in range(3))))
    Bf = -b * fc * (-math.expm1(-a * h)) / a
    X, sig = simulate_rk4_sign(
        field, (0.0,) * 5 if x0 is None else x0, stage_args, h, sign_index=None if fc == 0.0 else 1, sensitivity=Bf
    )
    return X, sig


def joint_linear(plant: Plant, obs: LinearObserver, fb=None):
    """(A, Γ, K) of plant + linear observer as one system x' = A x + w + Γσ, σ ∈ Sgn(K x + c).

    The state is (θ, ω, x̂); the sign terms are the Coulomb friction (σ ∈ Sgn(ω)) and the SMO
    injection (σ ∈ Sgn(ŷ − θ − v)), each when present.

    Parameters
    ----------
    plant : Plant
        The true plant.
    obs : LinearObserver
    fb : ndarray, optional
        State-feedback row on x̂ (closed loop).

    Returns
    -------
    (ndarray, ndarray, ndarray)
    """
    no = obs.F.shape[0]
    n = 2 + no
    A = np.zeros((n, n))
    A[0, 1], A[1, 1] = 1.0, -plant.a
    A[2:, 0] = obs.Gy  # y_m = θ + v: the θ part
    A[2:, 2:] = obs.F
    if fb is not None:
        A[1, 2:] += plant.b * fb
        A[2:, 2:] += np.outer(obs.Gu, fb)
    cols, rows = [], []
    if plant.coulomb > 0:
        g = np.zeros(n)
        g[1] = -plant.b * plant.coulomb
        cols.append(g)
        rows.append(np.eye(n)[1])
    if obs.Gamma is not None:
        g = np.zeros(n)
        g[2:4] = obs.Gamma
        kr = np.zeros(n)
        kr[0], kr[2] = -1.0, 1.0  # s = ŷ − θ − v
        cols.append(g)
        rows.append(kr)
    Gam = np.array(cols).T if cols else np.zeros((n, 0))
    return A, Gam, np.array(rows).reshape(len(rows), n)


def sign_offsets(plant: Plant, obs: LinearObserver, v: np.ndarray) -> np.ndarray:
    """c of the sign terms of :func:`joint_linear` on each step: 0 for the friction, −v for the SMO.

    Parameters
    ----------
    plant : Plant
    obs : LinearObserver
    v : (N,) array
        Measurement noise on each step.

    Returns
    -------
    (N, k) array
    """
    parts = ([np.zeros_like(v)] if plant.coulomb > 0 else []) + ([-v] if obs.Gamma is not None else [])
    return np.stack(parts, axis=1) if parts else np.zeros((len(v), 0))


def open_loop_run(
    name: str,
    bandwidth: float,
    plant: Plant,
    noise: np.ndarray | None,
    t_end: float = T_OPEN,
    *,
    steps: int = STEPS_PER_SAMPLE,
) -> dict:
    """The step test of Figs 2.6–2.8: u = U_STEP from rest, observer ``name`` beside the plant.

    Parameters
    ----------
    name : str
        "HGO", "SMO", "LESO" (bandwidth 1/ε, λ, ω) or "NESO" (ω).
    bandwidth : float
    plant : Plant
        The true plant (the observers keep the nominal model).
    noise : ndarray or None
        Held noise samples (None: noise-free run).
    t_end : float
    steps : int
        Integration steps per noise sample.

    Returns
    -------
    dict
        ``t``, ``x`` (plant θ, ω), ``est`` (θ̂, ω̂), ``e_pos``, ``e_vel`` (estimate − plant),
        ``sigma`` (the sign selections), ``sliding`` (fraction of steps with the SMO on its surface).
    """
    h = step_of(steps)
    N = n_steps(t_end, steps)
    v = np.zeros(N) if noise is None else noise_per_step(noise, N, steps)
    t = h * np.arange(N + 1)
    if name == "NESO":
        X, sig = simulate_neso(plant, bandwidth, v, u=U_STEP, h=h)
        est, sigma, sliding = X[:, 2:4], sig[:, None], float("nan")
    else:
        obs = linear_observer(name, bandwidth)
        A, Gam, K = joint_linear(plant, obs)
        w = np.zeros((N, A.shape[0]))
        w[:, 1] = plant.b * U_STEP
        w[:, 2:] = np.outer(np.full(N, U_STEP), obs.Gu) + np.outer(v, obs.Gy)
        X, sigma = simulate_linear_sign(
            A, Gam, K, np.zeros(A.shape[0]), h, np.repeat(w[:, None, :], 3, axis=1), sign_offsets(plant, obs, v)
        )
        est = X[:, 2:4]
        sliding = float(np.mean(np.abs(sigma[1:, -1]) < 1.0 - SIGN_INTERIOR)) if obs.Gamma is not None else float("nan")
    return dict(
        t=t, x=X[:, :2], est=est, e_pos=est[:, 0] - X[:, 0], e_vel=est[:, 1] - X[:, 1], sigma=sigma, sliding=sliding
    )


def open_loop_run_at_rest(name: str, bandwidth: float, noise: np.ndarray, *, steps: int = STEPS_PER_SAMPLE) -> dict:
    """Observer ``name`` with the plant at rest (u = 0, y = 0), driven by the noise alone.

    Parameters
    ----------
    name : str
    bandwidth : float
    noise : ndarray
    steps : int
        Integration steps per noise sample.

    Returns
    -------
    dict
        ``t``, ``e_pos``, ``e_vel`` (the estimates, the plant being at zero).
    """
    h = step_of(steps)
    N = n_steps(T_OPEN, steps)
    v = noise_per_step(noise, N, steps)
    t = h * np.arange(N + 1)
    if name == "NESO":
        X, _ = simulate_neso(NOMINAL, bandwidth, v, u=0.0, h=h)
        est = X[:, 2:4]
    else:
        obs = linear_observer(name, bandwidth)
        no = obs.F.shape[0]
        w = np.outer(v, obs.Gy)
        if obs.Gamma is not None:
            Gam, K, c = obs.Gamma.reshape(no, 1), np.eye(no)[:1], -v[:, None]
        else:
            Gam, K, c = np.zeros((no, 0)), np.zeros((0, no)), np.zeros((N, 0))
        X, _ = simulate_linear_sign(obs.F, Gam, K, np.zeros(no), h, np.repeat(w[:, None, :], 3, axis=1), c)
        est = X[:, :2]
    return dict(t=t, e_pos=est[:, 0], e_vel=est[:, 1])


def _stage_times(N: int, h: float) -> np.ndarray:
    """Start, middle and end (left limit) of each step: the RK4 stage times, (N, 3)."""
    t = h * np.arange(N)
    return np.stack([t, t + h / 2, np.nextafter(t + h, -np.inf)], axis=1)


def closed_loop_run(
    name: str,
    bandwidth: float,
    condition: str,
    noise: np.ndarray,
    t_end: float = T_CLOSED,
    *,
    steps: int = STEPS_PER_SAMPLE,
) -> dict:
    """The closed-loop test of Figs 2.10–2.12 with the SMO (state feedback) or the NESO (ADRC).

    Parameters
    ----------
    name : str
        "SMO" or "NESO" ("HGO", "LESO" also work: state feedback like the SMO loop).
    bandwidth : float
    condition : str
        "nominal", "friction" or "sinusoid".
    noise : ndarray
    t_end : float
    steps : int
        Integration steps per noise sample.

    Returns
    -------
    dict
        ``t``, ``r`` (reference), ``y`` (plant position), ``e`` = r − y, ``u`` (control at the grid
        times), ``x`` (plant state), ``est``.
    """
    plant = PLANTS[condition]
    h = step_of(steps)
    N = n_steps(t_end, steps)
    v = noise_per_step(noise, N, steps)
    t = h * np.arange(N + 1)
    r_grid = np.stack(trapezoid(t), axis=1)
    kp, kd = OMEGA_C**2, 2 * OMEGA_C
    if name == "NESO":
        ts = _stage_times(N, h)
        ref = np.stack(trapezoid(ts), axis=2)
        X, _ = simulate_neso(plant, bandwidth, v, ref=ref, dist=disturbance(ts, condition), h=h)
        est = X[:, 2:5]
        u = (r_grid[:, 2] + kp * (r_grid[:, 0] - est[:, 0]) + kd * (r_grid[:, 1] - est[:, 1]) - est[:, 2]) / NOMINAL.b
    else:
        obs = linear_observer(name, bandwidth)
        a, b = NOMINAL.a, NOMINAL.b
        fb = np.zeros(obs.F.shape[0])
        fb[:2] = np.array([-kp, a - kd]) / b
        A, Gam, K = joint_linear(plant, obs, fb)
        tn = (h * np.arange(N))[:, None] + h * GL3_NODES[None, :]
        rn = trapezoid(tn)
        uff = (rn[2] + kp * rn[0] + kd * rn[1]) / b
        w = np.zeros((N, 3, A.shape[0]))
        w[:, :, 1] = plant.b * (uff + disturbance(tn, condition))
        w[:, :, 2:] = uff[:, :, None] * obs.Gu + (v[:, None, None] * obs.Gy)
        X, _ = simulate_linear_sign(A, Gam, K, np.zeros(A.shape[0]), h, w, sign_offsets(plant, obs, v))
        est = X[:, 2:]
        u = (r_grid[:, 2] + kp * r_grid[:, 0] + kd * r_grid[:, 1]) / b + est[:, :2] @ fb[:2]
    return dict(t=t, r=r_grid[:, 0], y=X[:, 0], e=r_grid[:, 0] - X[:, 0], u=u, x=X[:, :2], est=est)
