"""Method-of-steps integrator for the neutral delay system (3.1a), keeping x'(t − τ).

    Ẽ x'(t) = Ã x(t) + Ã_d x(t − τ) + F̃ x'(t − τ) + B u(t),   x = φ on [−τ, 0].

On each delay interval [kτ, (k+1)τ] the delayed terms are known functions of the
previous interval, so (3.1a) is an ODE there; it is solved by ``scipy.integrate.
solve_ivp`` (DOP853, tight tolerances), split into ``pieces`` sub-intervals per delay.
On each sub-interval the solution x and its derivative x' (from the equation itself,
not by differencing) are stored as Chebyshev interpolants at Chebyshev points
(``numpy.polynomial.chebyshev``), which is what the next interval reads as history.
Integration restarts at every multiple of τ because x' is in general discontinuous
there (at t = 0 the equation's x'(0+) differs from φ'(0−), and a neutral system does
not smooth the jump: it reappears at τ, 2τ, … multiplied by Ẽ⁻¹F̃).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import chebyshev as cheb
from scipy.integrate import solve_ivp

from ..errors import InvalidSystem
from ..tolerances import DDE_ATOL, DDE_RTOL, TIME_RTOL

__all__ = ["NeutralSolution", "simulate_neutral", "difference_operator_radius"]


@dataclass
class _Piece:
    a: float
    b: float
    cx: np.ndarray  # Chebyshev coefficients of x, shape (deg+1, n)
    cdx: np.ndarray  # Chebyshev coefficients of x'

    def _u(self, t):
        return (2 * np.asarray(t) - (self.a + self.b)) / (self.b - self.a)


class NeutralSolution:
    """Piecewise-Chebyshev solution; ``x(t)`` and ``dx(t)`` accept t ∈ [−τ, t_end]."""

    def __init__(self, tau, phi, dphi, pieces: list[_Piece], t_end):
        self.tau, self.phi, self.dphi, self.pieces, self.t_end = tau, phi, dphi, pieces, t_end
        self._starts = np.array([p.a for p in pieces])

    def _piece(self, t):
        i = int(np.searchsorted(self._starts, t, side="right") - 1)
        return self.pieces[max(i, 0)]

    def x(self, t):
        if t < 0:
            return np.asarray(self.phi(t), dtype=float)
        p = self._piece(t)
        return cheb.chebval(p._u(t), p.cx)

    def x_many(self, ts) -> np.ndarray:
        """x at an array of times (rows), evaluated piece by piece (vectorized)."""
        ts = np.asarray(ts, dtype=float)
        out = np.empty((ts.size, self.pieces[0].cx.shape[1]))
        idx = np.clip(np.searchsorted(self._starts, ts, side="right") - 1, 0, len(self.pieces) - 1)
        neg = ts < 0
        for i in np.unique(idx[~neg]):
            sel = (idx == i) & ~neg
            p = self.pieces[i]
            out[sel] = cheb.chebval(p._u(ts[sel]), p.cx).T
        for j in np.nonzero(neg)[0]:
            out[j] = self.phi(ts[j])
        return out

    def dx(self, t):
        """x'(t); at a multiple of τ this is the right derivative x'(t+)."""
        if t < 0:
            return np.asarray(self.dphi(t), dtype=float)
        p = self._piece(t)
        return cheb.chebval(p._u(t), p.cdx)

    def dx_left(self, t):
        """x'(t−), the left derivative (differs from x'(t+) at the multiples of τ)."""
        if t <= 0:
            return np.asarray(self.dphi(t), dtype=float)
        i = int(np.searchsorted(self._starts, t, side="left") - 1)
        p = self.pieces[max(i, 0)]
        return cheb.chebval(p._u(t), p.cdx)


def simulate_neutral(
    E,
    A,
    Ad,
    F,
    B,
    u,
    phi,
    dphi,
    tau: float,
    t_end: float,
    *,
    pieces: int = 8,
    degree: int = 24,
    rtol: float = DDE_RTOL,
    atol: float = DDE_ATOL,
) -> NeutralSolution:
    """Solve (3.1a) on [0, t_end] by the method of steps (module docstring).

    Parameters
    ----------
    E, A, Ad, F, B : array_like
        Ẽ, Ã, Ã_d, F̃, B of (3.1a); Ẽ must be invertible.
    u : callable
        The input u(t).
    phi, dphi : callable
        The initial function φ on [−τ, 0] and its derivative.
    tau : float
        The delay τ > 0.
    t_end : float
        The horizon.
    pieces : int
        Sub-intervals per delay interval, each stored as one Chebyshev interpolant.
    degree : int
        Degree of the interpolants.
    rtol, atol : float
        Tolerances of the DOP853 steps (``tolerances.DDE_RTOL``, ``DDE_ATOL``).

    Returns
    -------
    NeutralSolution
        x(t) and x'(t) on [−τ, t_end] (φ before 0).

    Raises
    ------
    InvalidSystem
        τ not a positive finite number, or Ẽ singular.
    RuntimeError
        solve_ivp failed on a sub-interval.
    """
    E, A, Ad, F, B = (np.asarray(M, dtype=float) for M in (E, A, Ad, F, B))
    n = A.shape[0]
    if not (np.isfinite(tau) and tau > 0):
        raise InvalidSystem("tau: the delay must be a positive finite number ((3.1), tau >= 0; tau = 0 is not neutral)")
    try:
        Einv = np.linalg.inv(E)
    except np.linalg.LinAlgError:
        raise InvalidSystem("E: simulating (3.1a) by the method of steps needs E invertible (Rank E = n)") from None
    nodes = np.cos(np.pi * (np.arange(degree + 1) + 0.5) / (degree + 1))  # Chebyshev points of the first kind
    out: list[_Piece] = []
    hist_x, hist_dx = phi, dphi
    x0 = np.asarray(phi(0.0), dtype=float).reshape(n)
    k = 0
    while k * tau < t_end - TIME_RTOL * max(1.0, t_end):
        a0, b0 = k * tau, min((k + 1) * tau, t_end)
        prev_sol = NeutralSolution(tau, phi, dphi, out, t_end) if out else None

        def hx(s, prev_sol=prev_sol):  # x(s) for s in the previous interval (or the initial function)
            return np.asarray(hist_x(s) if prev_sol is None or s < 0 else prev_sol.x(s), dtype=float)

        def hdx(s, prev_sol=prev_sol):
            return np.asarray(hist_dx(s) if prev_sol is None or s < 0 else prev_sol.dx(s), dtype=float)

        def rhs(t, x):
            return Einv @ (A @ x + Ad @ hx(t - tau) + F @ hdx(t - tau) + B @ np.atleast_1d(u(t)))

        edges = np.linspace(a0, b0, pieces + 1)
        new = []
        for a, b in zip(edges[:-1], edges[1:]):
            sol = solve_ivp(rhs, (a, b), x0, method="DOP853", rtol=rtol, atol=atol, dense_output=True)
            if not sol.success:
                raise RuntimeError(f"method of steps: solve_ivp failed on [{a}, {b}]: {sol.message}")
            tn = (a + b) / 2 + (b - a) / 2 * nodes
            xs = np.array([sol.sol(t) for t in tn])
            dxs = np.array([rhs(t, xv) for t, xv in zip(tn, xs)])
            new.append(_Piece(a, b, cheb.chebfit(nodes, xs, degree), cheb.chebfit(nodes, dxs, degree)))
            x0 = sol.y[:, -1]
        out.extend(new)
        k += 1
    return NeutralSolution(tau, phi, dphi, out, t_end)


def difference_operator_radius(E, F) -> float:
    """Spectral radius of Ẽ⁻¹F̃.  The difference operator x(t) − Ẽ⁻¹F̃ x(t − τ) is stable
    iff this is < 1, which is necessary for any neutral system (3.1) to be stable: for
    ρ > 1 the characteristic roots form chains with Re s → ln(ρ)/τ > 0.

    Parameters
    ----------
    E, F : array_like
        Ẽ (invertible) and F̃ of (3.1a).

    Returns
    -------
    float
        ρ(Ẽ⁻¹F̃).
    """
    return float(max(abs(np.linalg.eigvals(np.linalg.solve(np.asarray(E, float), np.asarray(F, float))))))
