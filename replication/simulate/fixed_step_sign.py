"""Fixed-step integrators for systems with sign terms, consistent with Filippov solutions.

The family of :mod:`replication.simulate.sliding` on a fixed grid with no arrival located inside
a step (the trajectory reaches a surface at the end of a step), for long runs driven by sampled
signals (measurement noise held over a sample), where the step is set by the signals:

* :func:`simulate_linear_sign`: x' = A x + w(t) + Γσ, σ ∈ Sgn(K x + c(t)), the linear part
  integrated exactly and the sign taken implicitly (Acary & Brogliato), as in ``sliding.py``;
  one or two sliding variables (the one-step inclusion solved in closed form);
* :func:`simulate_rk4_sign`: x' = f(x, p(t), σ) with one set-valued sign σ ∈ Sgn(x_j) of a state
  component entering affinely (a Coulomb friction), classical RK4 with σ held over the step and
  σ_{k+1} solved implicitly by a fixed-point iteration on an affine model of x_j at the step's end.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg

from ..tolerances import SIGN_INTERIOR
from .sliding import solve_sign_inclusion

__all__ = [
    "GL3_NODES",
    "GL3_WEIGHTS",
    "SURFACE_RTOL",
    "SIGMA_TOL",
    "SIGMA_MAX_ITER",
    "check_p_matrix",
    "solve_sign2",
    "sign_pattern",
    "simulate_linear_sign",
    "simulate_rk4_sign",
]

_nodes, _weights = np.polynomial.legendre.leggauss(3)
#: 3-point Gauss-Legendre nodes and weights on [0, 1] (the quadrature of w over a step)
GL3_NODES, GL3_WEIGHTS = (_nodes + 1) / 2, _weights / 2
#: the implicit sign of :func:`simulate_rk4_sign` is iterated until |Δσ| ≤ this (σ ∈ [−1, 1];
#: the map contracts by O(h² × loop gains) ≈ 1e-2 per pass, so a few passes reach it)
SIGMA_TOL = 1e-13
SIGMA_MAX_ITER = 30
#: in the one-step sign solve, |s_i| ≤ SURFACE_RTOL·max(1, |a|) counts as s_i = 0 (the solve's
#: rounding is ~1e-16 relative; four decades of room)
SURFACE_RTOL = 1e-12


def check_p_matrix(B: np.ndarray) -> None:
    """Refuse a one-step inclusion σ ∈ Sgn(a + Bσ) that is not uniquely solvable for every a.

    It is when −B is a P-matrix (all principal minors positive); checked for one or two sliding
    variables, the cases :func:`simulate_linear_sign` solves.

    Parameters
    ----------
    B : (k, k) array

    Raises
    ------
    ValueError
        When −B is not a P-matrix, or k > 2.
    """
    k = B.shape[0]
    minors = [-B[i, i] for i in range(k)] + ([float(np.linalg.det(B))] if k == 2 else [])
    if k > 2 or min(minors, default=1.0) <= 0:
        raise ValueError(f"one-step sign inclusion not uniquely solvable: -B = {(-B).tolist()} is not a P-matrix")


_PATTERNS2 = [(q0, q1) for q0 in (0, 1, -1) for q1 in (0, 1, -1)]


def solve_sign2(a0, a1, b00, b01, b10, b11, first):
    """σ ∈ Sgn(a + Bσ) for two sliding variables (−B a P-matrix: unique), in floats.

    Each pattern (q_i = ±1: σ_i = q_i, off the surface; q_i = 0: s_i = 0, σ_i interior) is checked
    in turn, the previous step's pattern ``first`` first; the general solver
    :func:`replication.simulate.sliding.solve_sign_inclusion` is the fallback.

    Parameters
    ----------
    a0, a1 : float
        a, the sliding variables at the end of the step with σ = 0.
    b00, b01, b10, b11 : float
        B, their sensitivity to σ.
    first : (int, int)
        The pattern tried first (:func:`sign_pattern` of the previous selection).

    Returns
    -------
    (float, float)
    """
    tol = SURFACE_RTOL * max(1.0, abs(a0), abs(a1))
    lim = 1.0 + SIGN_INTERIOR
    for q0, q1 in (first, *_PATTERNS2):
        if q0 and q1:
            if (a0 + b00 * q0 + b01 * q1) * q0 >= -tol and (a1 + b10 * q0 + b11 * q1) * q1 >= -tol:
                return float(q0), float(q1)
        elif q1:
            s0 = -(a0 + b01 * q1) / b00
            if abs(s0) <= lim and (a1 + b10 * s0 + b11 * q1) * q1 >= -tol:
                return max(-1.0, min(1.0, s0)), float(q1)
        elif q0:
            s1 = -(a1 + b10 * q0) / b11
            if abs(s1) <= lim and (a0 + b00 * q0 + b01 * s1) * q0 >= -tol:
                return float(q0), max(-1.0, min(1.0, s1))
        else:
            det = b00 * b11 - b01 * b10
            s0, s1 = (-a0 * b11 + a1 * b01) / det, (-a1 * b00 + a0 * b10) / det
            if abs(s0) <= lim and abs(s1) <= lim:
                return max(-1.0, min(1.0, s0)), max(-1.0, min(1.0, s1))
    sig = solve_sign_inclusion(np.array([a0, a1]), np.array([[b00, b01], [b10, b11]]))
    return float(sig[0]), float(sig[1])


def sign_pattern(sig: float) -> int:
    """The pattern of a selection σ of Sgn: ±1 off the surface (|σ| = 1), 0 on it.

    Parameters
    ----------
    sig : float

    Returns
    -------
    int
    """
    return int(math.copysign(1, sig)) if abs(sig) >= 1.0 else 0


def simulate_linear_sign(A, Gamma, K, x0, h: float, w_nodes, c_end):
    """x' = A x + w(t) + Γσ, σ ∈ Sgn(K x + c(t)) on a fixed grid of step h (Filippov, implicit sign).

    One step (Acary–Brogliato, linear part exact as in :mod:`replication.simulate.sliding`):
    x_{k+1} = e^{Ah} x_k + ∫₀ʰ e^{A(h−s)} w ds + Φ(h)Γ σ_{k+1}, σ_{k+1} ∈ Sgn(K x_{k+1} + c_{k+1}),
    Φ(h) = ∫₀ʰ e^{As} ds; the integral of w by 3-point Gauss–Legendre quadrature (exact for
    inputs constant over a step).  Arrivals on a surface are not located inside the step (the
    trajectory reaches it at the end of the step), which the reference integrator does.

    Parameters
    ----------
    A : (n, n) array
    Gamma : (n, k) array
    K : (k, n) array
    x0 : (n,) array
    h : float
    w_nodes : (N, 3, n) array
        w at the quadrature nodes t_i + c_j h (:data:`GL3_NODES`) of each of the N steps.
    c_end : (N, k) array
        c at the end of each step (its value on the step, for a held signal).

    Returns
    -------
    X : (N+1, n) array
    sigma : (N+1, k) array
        The selection of Sgn used on the step ending at each grid time (row 0: zeros).

    Raises
    ------
    ValueError
        When the one-step inclusion is not uniquely solvable (−KΦΓ not a P-matrix).
    """
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    K = np.asarray(K, dtype=float).reshape(-1, n)
    k = K.shape[0]
    Gamma = np.asarray(Gamma, dtype=float).reshape(n, k)
    aug = np.zeros((2 * n, 2 * n))
    aug[:n, :n], aug[:n, n:] = A * h, np.eye(n) * h
    big = scipy.linalg.expm(aug)
    Phi, Gd = big[:n, :n], big[:n, n:] @ Gamma
    kernels = [scipy.linalg.expm(A * h * (1 - c)) * (wq * h) for c, wq in zip(GL3_NODES, GL3_WEIGHTS)]
    q = sum(np.asarray(w_nodes)[:, j, :] @ Kj.T for j, Kj in enumerate(kernels))
    N = q.shape[0]
    B = K @ Gd
    if k:
        check_p_matrix(B)
    c_end = np.asarray(c_end, dtype=float).reshape(N, k)
    # s_{i+1} = K Φ x_i + (K q_i + c_{i+1}) + B σ: the parts that do not depend on x, all steps at once
    KPhi, off = K @ Phi, q @ K.T + c_end
    X = np.empty((N + 1, n))
    S = np.zeros((N + 1, k))
    x = np.asarray(x0, dtype=float).copy()
    X[0] = x
    if k == 1:
        b, kp, g = float(B[0, 0]), KPhi[0], Gd[:, 0]
        for i in range(N):
            a = float(kp @ x) + off[i, 0]
            sg = -a / b if abs(a) <= -b else math.copysign(1.0, a)
            x = Phi @ x + q[i] + g * sg
            X[i + 1] = x
            S[i + 1, 0] = sg
    elif k == 2:
        (b00, b01), (b10, b11) = B.tolist()
        s0 = s1 = 0.0
        for i in range(N):
            a0, a1 = (KPhi @ x + off[i]).tolist()
            s0, s1 = solve_sign2(a0, a1, b00, b01, b10, b11, (sign_pattern(s0), sign_pattern(s1)))
            x = Phi @ x + q[i] + Gd @ np.array([s0, s1])
            X[i + 1] = x
            S[i + 1] = (s0, s1)
    else:
        for i in range(N):
            x = Phi @ x + q[i]
            X[i + 1] = x
    return X, S


def _rk4_step(field, x, h, stage_args, sig):
    """One classical RK4 step of x' = field(x, p, σ) with σ held; ``stage_args`` = p at t, t + h/2, t + h."""
    hh, h6 = 0.5 * h, h / 6.0
    p_start, p_mid, p_end = stage_args
    k1 = field(x, p_start, sig)
    k2 = field([xi + hh * ki for xi, ki in zip(x, k1)], p_mid, sig)
    k3 = field([xi + hh * ki for xi, ki in zip(x, k2)], p_mid, sig)
    k4 = field([xi + h * ki for xi, ki in zip(x, k3)], p_end, sig)
    return [xi + h6 * (a + 2 * b + 2 * c + d) for xi, a, b, c, d in zip(x, k1, k2, k3, k4)]


def simulate_rk4_sign(field, x0, stage_args, h: float, *, sign_index: int | None = None, sensitivity: float = 0.0):
    """x' = f(x, p(t), σ), σ ∈ Sgn(x_j) entering affinely, by classical RK4 with an implicit sign.

    σ is held over each step; σ_{k+1} ∈ Sgn(x_j(t_{k+1})) is solved by a fixed-point iteration on
    the affine model x_j(t_{k+1})(σ) ≈ x_j(t_{k+1})(σ_g) + b (σ − σ_g), b = ``sensitivity`` (< 0:
    the sign opposes its variable, as a friction), so that a variable held at zero (sticking)
    gets the interior selection that keeps it there.

    Parameters
    ----------
    field : callable
        ``field(x, p, sigma)`` -> sequence of floats (x' at x, a sequence of floats).
    x0 : sequence of float
    stage_args : sequence
        One entry per step: (p at the start, middle, end (left limit) of the step).
    h : float
    sign_index : int, optional
        j; None when there is no sign term (σ = 0 throughout).
    sensitivity : float
        b, ∂x_j(t_{k+1})/∂σ of one step.

    Returns
    -------
    X : (N+1, n) array
    sigma : (N+1,) array
        The selection of Sgn on the step ending at each grid time (row 0: zero).

    Raises
    ------
    ValueError
        When the sign iteration does not converge.
    """
    b = sensitivity
    x = tuple(float(c) for c in x0)
    out, sigs = [x], [0.0]
    sig = 0.0
    for i, args in enumerate(stage_args):
        if sign_index is None:
            xn = _rk4_step(field, x, h, args, 0.0)
        else:
            for _ in range(SIGMA_MAX_ITER):
                xn = _rk4_step(field, x, h, args, sig)
                aa = xn[sign_index] - b * sig
                new = -aa / b if abs(aa) <= -b else math.copysign(1.0, aa)
                if abs(new - sig) <= SIGMA_TOL:
                    break
                sig = new
            else:
                raise ValueError(f"sign iteration did not converge at step {i}")
        x = xn
        out.append(x)
        sigs.append(sig)
    return np.array(out), np.array(sigs)
