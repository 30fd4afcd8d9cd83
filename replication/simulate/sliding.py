"""Sliding-mode integrator, consistent with Filippov solutions.

It integrates systems of the form of the observers and error equations of the thesis,

    x'(t) = A x(t) + w(t) + Γ σ(t),   σ(t) ∈ Sgn(s(t)),   s(t) = K x(t) + c(t),

where Sgn is the set-valued sign (Sgn(0) = [−1, 1], componentwise), w and c are smooth
known signals (the plant's y, u in an observer; zero for the error equations (3.21),
(6.20)), and s is the vector of sliding variables (e_y).

One step of length h (Acary & Brogliato's implicit discretization, with the linear part
integrated exactly):

    x_{k+1} = e^{Ah} x_k + ∫_0^h e^{A(h−s)} w(t_k + s) ds + Φ(h) Γ σ_{k+1},
    σ_{k+1} ∈ Sgn(K x_{k+1} + c(t_{k+1})),      Φ(h) = ∫_0^h e^{As} ds.

The sign is taken at the end of the step (implicitly), so when the surface is reachable
within the step σ_{k+1} is the discrete equivalent control that puts s_{k+1} on zero:
the trajectory reaches s = 0 and stays there, with no numerical chattering.  The
first arrival on each surface is located exactly inside the step (a root of the smooth
function s(τ) with σ fixed, by ``scipy.optimize.brentq``), so reaching times are exact
to rounding.  The step length is set by the smooth dynamics (w, the accuracy wanted for
plots), not by the switching.  The integral of w uses Gauss–Legendre quadrature; for
w = 0 the scheme is exact apart from rounding.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.optimize

from ..tolerances import (
    ARRIVAL_XTOL,
    EPS,
    GRID_ROUNDING,
    ON_SURFACE_RTOL,
    SIGN_INTERIOR,
    START_ON_SURFACE_RTOL,
    TIME_RTOL,
)

__all__ = ["SlidingResult", "solve_sign_inclusion", "hold_off_surfaces", "simulate_sliding"]


_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(6)
_GL_NODES = (_GL_NODES + 1) / 2  # on [0, 1]
_GL_WEIGHTS = _GL_WEIGHTS / 2


@dataclass(frozen=True)
class SlidingResult:
    t: np.ndarray  # (steps+1,)
    x: np.ndarray  # (steps+1, n)
    s: np.ndarray  # (steps+1, k) sliding variables K x + c
    sigma: np.ndarray  # (steps+1, k) the selection of Sgn(s) used on the step ending at t
    reaching_times: tuple[float, ...]  # first arrival on s_i = 0 (nan if never)
    n_steps: int
    n_expm: int  # matrix exponentials computed (the cost driver)
    n_w_evals: int


class _Step:
    """Exact propagators of one step length h, cached: e^{Ah}, Φ(h) Γ, quadrature kernels."""

    def __init__(self, A, Gamma, h, with_w: bool):
        n = A.shape[0]
        aug = np.zeros((2 * n, 2 * n))
        aug[:n, :n] = A * h
        aug[:n, n:] = np.eye(n) * h
        big = scipy.linalg.expm(aug)  # Van Loan: [[e^{Ah}, Φ(h)], [0, I]]
        self.eAh = big[:n, :n]
        self.PhiGamma = big[:n, n:] @ Gamma
        self.h = h
        self.kernels = (
            [scipy.linalg.expm(A * (h * (1 - c))) * (wq * h) for c, wq in zip(_GL_NODES, _GL_WEIGHTS)] if with_w else []
        )
        self.n_expm = 1 + len(self.kernels)

    def free(self, x, t, w):
        out = self.eAh @ x
        for c, Kj in zip(_GL_NODES, self.kernels):
            out = out + Kj @ w(t + c * self.h)
        return out


def solve_sign_inclusion(a, B) -> np.ndarray:
    """σ with σ ∈ Sgn(a + B σ) componentwise (the implicit step's one-step problem).

    Solved exactly by enumerating the 3^k patterns (s_i < 0, s_i = 0, s_i > 0), k being
    the number of sliding variables (1 or 2 in the thesis).  For B with negative diagonal
    dominant part (a stable sliding gain) the solution exists and is unique; otherwise
    the step is not well posed and a ValueError says so.
    """
    a = np.asarray(a, dtype=float)
    k = a.size
    if k == 1:  # the scalar case without array overhead (it is most of the steps)
        b = B[0, 0]
        if b < 0 and abs(a[0]) <= -b:
            return np.array([-a[0] / b])
        if b <= 0:
            return np.array([np.sign(a[0]) or 1.0])
    return _enumerate(a, B, SIGN_INTERIOR * max(1.0, np.max(np.abs(a)) if k else 1.0))


def _patterns(k: int) -> tuple:
    """The 3^k sign patterns in enumeration order, each with its free and fixed index arrays."""
    if k not in _PATTERNS:
        _PATTERNS[k] = tuple(
            (
                pattern,
                np.array([i for i in range(k) if pattern[i] == 0], dtype=np.intp),
                np.array([i for i in range(k) if pattern[i] != 0], dtype=np.intp),
            )
            for pattern in itertools.product((0, 1, -1), repeat=k)
        )
    return _PATTERNS[k]


_PATTERNS: dict = {}


def _enumerate(a, B, tol):
    for pattern, free, fixed in _patterns(a.size):
        sig = np.array(pattern, dtype=float)
        if free.size:
            # B[free[:, None], fixed] is B[np.ix_(free, fixed)]: the same entries, without building index grids
            rhs = -(a[free] + B[free[:, None], fixed] @ sig[fixed]) if fixed.size else -a[free]
            try:
                sig[free] = np.linalg.solve(B[free[:, None], free], rhs)
            except np.linalg.LinAlgError:
                continue
            if np.any(np.abs(sig[free]) > 1 + SIGN_INTERIOR):
                continue
        s = a + B @ sig
        if all(s[i] * pattern[i] > -tol for i in fixed) and all(abs(s[i]) <= tol * 10 for i in free):
            return sig
    raise ValueError("sliding step not well posed: no sigma in Sgn(a + B sigma); is the sliding gain Gamma1 stable?")


def hold_off_surfaces(a, B, on, sign_off) -> np.ndarray:
    """σ for a step on which the sliding variables not yet on their surface keep their sign.

    The components off the surface are held at ``sign_off``; those on it get the selection
    of Sgn that keeps them at zero (the sign inclusion restricted to them, given the held
    ones).  Used to locate an arrival inside a step without pushing a surface already
    reached off it.
    """
    on = np.asarray(on, dtype=bool)
    if on.size == 1 and on[0]:  # one surface, reached: the inclusion alone (a + 0.0 as the general rhs below)
        return solve_sign_inclusion(np.asarray(a, dtype=float) + 0.0, B)
    sig = np.where(on, 0.0, sign_off).astype(float)
    if on.any():
        idx, off = on.nonzero()[0], (~on).nonzero()[0]
        rhs = a[idx] + B[idx[:, None], off] @ sig[off]  # B[np.ix_(idx, off)], as in _enumerate
        sig[idx] = solve_sign_inclusion(rhs, B[idx[:, None], idx])
    return sig


def simulate_sliding(
    A, Gamma, K, x0, t_end: float, h: float, *, w=None, c=None, t0: float = 0.0, w_many=None, c_many=None
) -> SlidingResult:
    """Integrate x' = A x + w(t) + Γ σ, σ ∈ Sgn(K x + c(t)) from t0 to t_end (see module).

    Steps end on the grid t0 + k h; an arrival on a surface splits one step in two.
    ``w_many`` (optional) evaluates w at an array of times at once (rows = times); it is
    used for the quadrature nodes of all grid steps, which is much faster than calling
    ``w`` point by point when w comes from an interpolated plant solution; ``c_many``
    likewise evaluates c at all grid points.
    """
    A = np.asarray(A, dtype=float)
    Gamma = np.asarray(Gamma, dtype=float)
    K = np.asarray(K, dtype=float)
    n, k = A.shape[0], K.shape[0]
    x = np.asarray(x0, dtype=float).reshape(n)
    zero_n, zero_k = np.zeros(n), np.zeros(k)
    counters = {"w": 0}

    def w_(t):
        if w is None:
            return zero_n
        counters["w"] += 1
        return np.asarray(w(t), dtype=float).reshape(n)

    def c_(t):
        return zero_k if c is None else np.asarray(c(t), dtype=float).reshape(k)

    cache: dict[float, _Step] = {}
    n_expm = 0

    def step_of(hk):
        nonlocal n_expm
        # grid steps differ from h only by rounding of t0 + k h: share their propagators
        key = round(hk / h, 10)
        if key not in cache:
            st = _Step(A, Gamma, hk, w is not None)
            n_expm += st.n_expm
            if len(cache) > 8:  # odd step lengths (events, the last step) are not reused
                cache.clear()
            cache[key] = st
        return cache[key]

    n_grid = max(1, int(np.ceil((t_end - t0) / h - GRID_ROUNDING)))
    grid = np.minimum(t0 + h * np.arange(n_grid + 1), t_end)
    grid[-1] = t_end
    pre = None
    if w is not None and w_many is not None:
        nodes = (grid[:-1, None] + (grid[1:] - grid[:-1])[:, None] * _GL_NODES[None, :]).ravel()
        pre = np.asarray(w_many(nodes), dtype=float).reshape(n_grid, len(_GL_NODES), n)
        counters["w"] += nodes.size
    c_grid = None if c is None or c_many is None else np.asarray(c_many(grid), dtype=float).reshape(len(grid), k)
    t = float(t0)
    g = 0  # index of the next grid point
    s_now = K @ x + c_(t)
    scale = max(1.0, float(np.max(np.abs(s_now))) if k else 1.0)
    on = np.abs(s_now) <= START_ON_SURFACE_RTOL * scale
    reach = [t if on[i] else np.nan for i in range(k)]
    sigma = np.where(on, 0.0, np.sign(s_now))
    T, X, S, SG = [t], [x.copy()], [s_now.copy()], [sigma.copy()]
    steps = 0
    while t < t_end - TIME_RTOL * max(1.0, abs(t_end)):
        while grid[g] <= t + TIME_RTOL * max(1.0, abs(t)):
            g += 1
        hk = grid[g] - t
        on_grid = g >= 1 and abs(t - grid[g - 1]) <= TIME_RTOL * max(1.0, abs(t))
        st = step_of(hk)
        if pre is not None and on_grid:
            free = st.eAh @ x + sum(Kj @ pre[g - 1, j] for j, Kj in enumerate(st.kernels))
        else:
            free = st.free(x, t, w_)
        Bm = K @ st.PhiGamma
        c_end = c_grid[g] if c_grid is not None else c_(t + hk)
        a = K @ free + c_end
        # arrival on a surface inside the step: s_i changes sign with σ_i held at sign(s_i(t))
        # (and the surfaces already reached kept at zero by their equivalent control)
        off = [i for i in range(k) if not on[i]]
        sig_hold = hold_off_surfaces(a, Bm, on, np.sign(s_now))
        s_end_hold = a + Bm @ sig_hold
        crossing = [i for i in off if np.sign(s_end_hold[i]) != np.sign(s_now[i])]
        if crossing:

            def sub_step(tau):
                sub = _Step(A, Gamma, tau, w is not None)
                free_tau = sub.free(x, t, w_)
                sg = hold_off_surfaces(K @ free_tau + c_(t + tau), K @ sub.PhiGamma, on, np.sign(s_now))
                return sub, free_tau, sg

            def s_at(tau, i):
                sub, free_tau, sg = sub_step(tau)
                return (K @ (free_tau + sub.PhiGamma @ sg) + c_(t + tau))[i]

            taus = []
            for i in crossing:
                taus.append((scipy.optimize.brentq(s_at, 0.0, hk, args=(i,), xtol=ARRIVAL_XTOL, rtol=4 * EPS), i))
            tau, i = min(taus)
            if tau < hk * (1 - TIME_RTOL):
                if tau > 0:
                    sub, free_tau, sig_hold = sub_step(tau)
                    n_expm += sub.n_expm
                    x = free_tau + sub.PhiGamma @ sig_hold
                    t = t + tau
                on[i] = True
                reach[i] = t if np.isnan(reach[i]) else reach[i]
                s_now = K @ x + c_(t)
                sigma = sig_hold
                T.append(t)
                X.append(x.copy())
                S.append(s_now.copy())
                SG.append(sigma.copy())
                steps += 1
                continue
        sigma = solve_sign_inclusion(a, Bm)
        x = free + st.PhiGamma @ sigma
        t = grid[g]
        s_now = K @ x + c_end
        # on the surface: the selection is interior to [−1, 1], or s landed on zero (to rounding)
        new_on = (np.abs(sigma) < 1 - SIGN_INTERIOR) | (np.abs(s_now) <= ON_SURFACE_RTOL * scale)
        for i in range(k):
            if new_on[i] and np.isnan(reach[i]):
                reach[i] = t
        on = new_on
        T.append(t)
        X.append(x.copy())
        S.append(s_now.copy())
        SG.append(sigma.copy())
        steps += 1
    return SlidingResult(
        np.array(T), np.array(X), np.array(S), np.array(SG), tuple(reach), steps, n_expm, counters["w"]
    )
