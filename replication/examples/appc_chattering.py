"""Appendix C (after the thesis' reference [6]): the chattering example.

Plant (C.1) ẋ = a x + d(t) + b w tracks x_d(t) = sin t through the sliding variable
s = x_d − x (C.4) and the relay w = M sign(s) (C.5).  Figure C.2: ideal loop, w = u.
Figure C.4: the same relay drives the "unmodelled" second-order actuator (C.2),
w = ω²/(p² + 2ωp + ω²) u, and the loop chatters.

Both loops are linear systems with inputs and one relay, x' = A x + w(t) + Γ σ,
σ ∈ Sgn(K x + c(t)), so both are integrated by
:func:`replication.simulate.sliding.simulate_sliding` (Filippov solutions: linear part
exact, sign implicit, arrivals on s = 0 located inside the step).  In the ideal loop the
implicit sign yields the equivalent control while sliding; with the actuator the relative
degree from u to s is three, no selection of Sgn(s) can hold s at zero, and the
integrator switches at the located zero crossings of s.

Beyond the thesis: the reaching arc is also computed in closed form, the results are
shown to be independent of the step, and a forward-Euler (sampled) implementation of the
ideal loop shows the discretization chatter that the appendix names as its second cause.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize
import sympy as sp
from sympy.calculus.util import maximum, minimum

from .. import claims
from ..claims import Recomputed
from ..formatting import fmt_num
from ..simulate.sliding import SlidingResult, simulate_sliding
from ..tolerances import SIGN_INTERIOR, SLIDING_ZERO
from ._common import Assumption, ChapterResult, FigureSpec

__all__ = ["run", "disturbance", "g_function", "ideal_loop", "actuator_loop", "euler_loop", "reaching_arc",
           "reaching_time_closed_form", "reaching_sensitivity", "switching_stats", "actuator_lags", "euler_stats",
           "sup_abs_weq", "exact_bounds", "derivation_checks", "Check"]

# ------------------------------------------------------------------ §C.1.1-C.1.2 as printed
A_PLANT, B_PLANT = 0.5, 1.0  # a, b of (C.1); a^- = a^+ = a, b^- = b^+ = b (§C.1.2)
#: d(t) = 0.2 sin(10 t) + 0.3 cos(20 t): (amplitude, angular frequency, sin|cos)
D_TERMS = ((0.2, 10.0, "sin"), (0.3, 20.0, "cos"))
OMEGA = 50.0  # actuator bandwidth of (C.2)
M_GAIN = 2.01  # M of (C.5), Fig. C.2 ("M = 2.01"); also the control bound ||u|| <= 2.01
X0 = 1.0  # x(0)

# ------------------------------------------------------------------ choices (see ASSUMPTIONS)
T_END = 10.0
H_STEP, H_CHECK = 1e-3, 5e-4
W0 = (0.0, 0.0)  # actuator state (w(0), w'(0))
WINDOW = (2.0, T_END)  # chattering statistics "after transients"
OMEGAS_MORE = (100.0, 200.0, 400.0)
T_BW, WINDOW_BW = 4.0, (2.0, 4.0)  # horizon and window of the bandwidth comparison
EULER_STEPS = (1e-3, 1e-4)

# ------------------------------------------------------------------ named thresholds
#: "slow" convergence / "much earlier" are read as a factor of ten between the actual
#: reaching time and the guaranteed one: same order of magnitude vs. an order below it.
ORDER_OF_MAGNITUDE = 0.1
#: Mσ over a step is the e^{a(h−τ)}-weighted average of g (C.15) over it; its distance to
#: g at the step's midpoint is O(h²) (≈ h²/24·max|g''| ≈ 6e-6 at h = 1e-3), while an O(h)
#: error would be ≈ h·max|g'| ≈ 1e-2: 1e-4 separates the two.
WEQ_AVG_TOL = 1e-4
#: An oscillation of s with amplitude above this is not numerical: it is 10⁶ times the
#: level (SLIDING_ZERO) at which the implicit integrator holds s on the surface.
CHATTER_FLOOR = 1e6 * SLIDING_ZERO
#: "oscillating" needs at least this many switching periods in the analysis window.
MIN_CYCLES = 10
#: Refining the Euler step by a factor q must raise the switch rate (and shrink the
#: chattering band) by at least half of q, as 1/h (resp. O(h)) predicts, before "infinite
#: frequency as h → 0" (resp. "band O(h)") is accepted.
REFINEMENT_SHARE = 0.5
#: A signal "follows a step" once it is within the conventional 5 % settling band of
#: the step height; w "cannot follow" u when that happens before fewer than half the switches.
SETTLING_BAND = 0.05
FOLLOW_MAJORITY = 0.5
#: Two step sizes give "the same" switching instants when they agree to this (s): the
#: instants are roots of the exact step propagation located to ~1e-15 s; what depends on h
#: is the 6-point Gauss quadrature of d(t) (relative error of order (20 h)^12) and rounding
#: accumulated over 10^4 steps (~1e-12).
STEP_AGREEMENT = 1e-9

ASSUMPTIONS = [
    Assumption("appc.horizon", f"Figures C.2 and C.4 are simulated over [0, {T_END:g}] s.",
               "The thesis gives no horizon; 10 s covers the reaching phase (< 0.5 s) and more than one period of "
               "x_d = sin t."),
    Assumption("appc.step", f"Implicit sliding-mode integrator with step h = {H_STEP:g} s, checked with h = {H_CHECK:g} s.",
               "The linear part is exact and switching instants are located inside the step, so h only sets the "
               "quadrature of d(t) (period 0.31 s) and the plotting density; the results are compared for both steps."),
    Assumption("appc.actuator_ic", "The actuator (C.2) starts at rest: w(0) = w'(0) = 0.",
               "The thesis gives no initial state of the 'unmodelled' actuator; at rest and unloaded is the neutral "
               "choice.  The onset of chattering depends on it (computed for w(0) = -M and +M as well)."),
    Assumption("appc.window", f"Chattering amplitude and frequency are measured on [{WINDOW[0]:g}, {WINDOW[1]:g}] s.",
               "'After transients': reaching ends before 0.5 s and the actuator's own modes decay like e^(-omega t), "
               "omega >= 50, i.e. by e^(-75) or more within 1.5 s of reaching."),
    Assumption("appc.omegas", f"The bandwidth statement is tested with omega = {', '.join(f'{w:g}' for w in OMEGAS_MORE)} "
               f"besides omega = {OMEGA:g}, all compared on [{WINDOW_BW[0]:g}, {WINDOW_BW[1]:g}] s (runs of {T_BW:g} s).",
               "The thesis names no values; doubling steps span a factor 8. The window holds at least 27 periods at "
               "omega = 50; a shorter run keeps the cost (one located root per switch) low."),
    Assumption("appc.euler", f"The digital implementation is forward Euler with the relay sampled every h = "
               f"{', '.join(f'{h:g}' for h in EULER_STEPS)} s.",
               "The thesis names discretization chatter as the second cause but gives no sampling rate; forward Euler "
               "with sample-and-hold is the simplest fixed-rate implementation."),
]


# ------------------------------------------------------------------ model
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


def actuator_loop(omega: float = OMEGA, h: float = H_STEP, t_end: float = T_END, x0: float = X0,
                  w0=W0) -> SlidingResult:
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
    A = [[A_PLANT, B_PLANT, 0.0], [0.0, 0.0, 1.0], [0.0, -omega ** 2, -2.0 * omega]]
    Gam = [[0.0], [0.0], [omega ** 2 * M_GAIN]]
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


def reaching_arc(t, x0: float = X0, a: float = A_PLANT, b: float = B_PLANT, M: float = M_GAIN, d_terms=D_TERMS):
    """s(t) before the first arrival, in closed form: (C.1) with w ≡ M sign(s(0)).

    x(t) = e^{at} x0 + b w (e^{at} − 1)/a + ∫₀ᵗ e^{a(t−τ)} d(τ) dτ, each harmonic of d from
    ∫₀ᵗ e^{a(t−τ)} e^{ikτ} dτ = (e^{ikt} − e^{at})/(ik − a).

    Parameters
    ----------
    t : float or ndarray
    x0, a, b, M : float
        x(0) and the data of (C.1), (C.5) (default: as printed).
    d_terms : tuple
        The harmonics of d(t) as (amplitude, angular frequency, "sin" | "cos").

    Returns
    -------
    float or ndarray
        s(t) = sin t − x(t).
    """
    t = np.asarray(t, dtype=float)
    w = M * np.sign(np.sin(0.0) - x0)
    x = np.exp(a * t) * x0 + b * w * np.expm1(a * t) / a
    for amp, k, kind in d_terms:
        z = (np.exp(1j * k * t) - np.exp(a * t)) / (1j * k - a)
        x = x + amp * (z.imag if kind == "sin" else z.real)
    return np.sin(t) - x


def reaching_time_closed_form(x0: float = X0, t_max: float = 2.0, **data) -> float:
    """First root of :func:`reaching_arc` (scanned on a 1 ms grid, refined by brentq).

    Parameters
    ----------
    x0, t_max : float
    **data
        Passed to :func:`reaching_arc` (a, b, M, d_terms).

    Returns
    -------
    float
        The reaching time t_s of the ideal loop (nan if none before ``t_max``).
    """
    grid = np.linspace(0.0, t_max, int(t_max * 1000) + 1)
    sa = reaching_arc(grid, x0, **data)
    change = np.nonzero(np.sign(sa[1:]) != np.sign(sa[:-1]))[0]
    if not change.size:
        return float("nan")
    i = int(change[0])
    return float(scipy.optimize.brentq(lambda t: float(reaching_arc(t, x0, **data)), grid[i], grid[i + 1], xtol=1e-15))


def reaching_sensitivity() -> dict[str, float]:
    """t_s with one printed datum moved by one unit of its last printed digit (both ways).

    Returns
    -------
    dict of str to float
        Label of the change -> reaching time (closed form).
    """
    (a1, k1, f1), (a2, k2, f2) = D_TERMS
    cases = {}
    for sgn in (-1, 1):
        cases[f"a = {A_PLANT + 0.1 * sgn:g}"] = dict(a=A_PLANT + 0.1 * sgn)
        cases[f"b = {B_PLANT + 0.1 * sgn:g}"] = dict(b=B_PLANT + 0.1 * sgn)
        cases[f"M = {M_GAIN + 0.01 * sgn:g}"] = dict(M=M_GAIN + 0.01 * sgn)
        cases[f"x(0) = {X0 + 0.1 * sgn:g}"] = dict(x0=X0 + 0.1 * sgn)
        cases[f"{a1 + 0.1 * sgn:g} sin {k1:g}t"] = dict(d_terms=((a1 + 0.1 * sgn, k1, f1), (a2, k2, f2)))
        cases[f"{a2 + 0.1 * sgn:g} cos {k2:g}t"] = dict(d_terms=((a1, k1, f1), (a2 + 0.1 * sgn, k2, f2)))
        cases[f"sin {k1 + sgn:g}t"] = dict(d_terms=((a1, k1 + sgn, f1), (a2, k2, f2)))
        cases[f"cos {k2 + sgn:g}t"] = dict(d_terms=((a1, k1, f1), (a2, k2 + sgn, f2)))
    return {lab: reaching_time_closed_form(**kw) for lab, kw in cases.items()}


# ------------------------------------------------------------------ measurements
def _switch_indices(sim: SlidingResult) -> np.ndarray:
    """Rows i after which the selection changes: t[i] is the located switching instant."""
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
    idx = _switch_indices(sim)
    ts = sim.t[idx]
    tw = ts[(ts >= window[0]) & (ts <= window[1])]
    inw = (sim.t >= window[0]) & (sim.t <= window[1])
    t, s = sim.t[inw], sim.s[inw, 0]
    half = np.diff(tw)
    return dict(amplitude=float(np.max(np.abs(s))),
                rms=float(np.sqrt(np.trapezoid(s ** 2, t) / (t[-1] - t[0]))),
                frequency=float((len(tw) - 1) / (2.0 * (tw[-1] - tw[0]))) if len(tw) > 1 else 0.0,
                half_period_min=float(half.min()) if half.size else float("nan"),
                half_period_max=float(half.max()) if half.size else float("nan"),
                n_switches=int(len(tw)), switch_times=ts,
                interior=int(np.sum(np.abs(sim.sigma[1:, 0]) < 1 - SIGN_INTERIOR)))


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
    sw = [i for i in _switch_indices(sim) if window[0] <= t[i] <= window[1]]
    gap = np.array([abs(M_GAIN * sig[i] - w[i]) for i in sw]) / (2 * M_GAIN)
    tu = np.arange(window[0], window[1], dt)
    u = M_GAIN * sig[np.minimum(np.searchsorted(t, tu, side="right"), len(t) - 1)]
    u0, w0 = u - u.mean(), np.interp(tu, t, w)
    w0 = w0 - w0.mean()
    n_lag = int(np.mean(np.diff(t[sw])) / dt) if len(sw) > 1 else 1
    corr = [float(np.dot(u0[:len(u0) - k], w0[k:])) for k in range(n_lag)]
    return dict(lag=float(np.argmax(corr) * dt), settled=int(np.sum(gap <= SETTLING_BAND)), switches=len(sw),
                rms_ratio=float(w0.std() / u0.std()), half_period=float(np.mean(np.diff(t[sw]))) if len(sw) > 1 else 0.0)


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
    r = scipy.optimize.minimize_scalar(lambda tt: -abs(float(g_function(np.sin(tt), tt))),
                                       bounds=(t[i] - dt, t[i] + dt), method="bounded", options={"xatol": 1e-12})
    return float(-r.fun), float(r.x)


# ------------------------------------------------------------------ exact bounds and derivations
def exact_bounds() -> dict:
    """x_d⁺, v_d⁺ and sup|d| exactly: cos 20t = 1 − 2 sin² 10t turns d into the quadratic
    0.2 v + 0.3 (1 − 2 v²) in v = sin 10t ∈ [−1, 1] (identity checked by sympy).

    Returns
    -------
    dict
        ``xd_plus``, ``vd_plus``, ``d_max``, ``d_min``, ``d_sup`` (sympy Rationals), ``identity`` (bool).
    """
    t, v = sp.symbols("t v", real=True)
    one_period = sp.Interval(0, 2 * sp.pi)
    xd_plus = sp.Max(maximum(sp.sin(t), t, one_period), -minimum(sp.sin(t), t, one_period))
    vd_plus = sp.Max(maximum(sp.cos(t), t, one_period), -minimum(sp.cos(t), t, one_period))
    (c1, k1, _), (c2, k2, _) = ((sp.nsimplify(x), sp.nsimplify(k), kind) for x, k, kind in D_TERMS)
    d_t = c1 * sp.sin(k1 * t) + c2 * sp.cos(k2 * t)  # as printed: sin first, cos second
    f = c1 * v + c2 * (1 - 2 * v ** 2)  # the identity below fails unless k2 = 2 k1
    identity = sp.simplify(sp.expand_trig(d_t - f.subs(v, sp.sin(k1 * t)))) == 0
    dmax, dmin = maximum(f, v, sp.Interval(-1, 1)), minimum(f, v, sp.Interval(-1, 1))
    where = {x: [p for p in [*sp.solve(sp.diff(f, v), v), -1, 1] if f.subs(v, p) == x] for x in (dmax, dmin)}
    return dict(xd_plus=xd_plus, vd_plus=vd_plus, d_max=dmax, d_min=dmin, d_sup=sp.Max(dmax, -dmin),
                v_max=where[dmax][0], v_min=where[dmin][0], identity=bool(identity))


@dataclass(frozen=True)
class Check:
    """One sympy check of a printed equation: does it hold, what was done, a counterexample."""

    holds: bool
    detail: str
    counterexample: str | None = None


def _check_c3() -> Check:
    """(C.2) = (C.3)?  ω²/(p² + 2ωp + ω²) against the printed 1/(εp + 1²), ε = 1/ω."""
    p, w = sp.symbols("p omega", positive=True)
    c2 = w ** 2 / (p ** 2 + 2 * w * p + w ** 2)
    printed, corrected = 1 / (p / w + 1 ** 2), 1 / (p / w + 1) ** 2
    ok_p, ok_c = sp.simplify(c2 - printed) == 0, sp.simplify(c2 - corrected) == 0
    at = {p: 1, w: 50}
    return Check(bool(ok_p), f"sympy: (C.2) - 1/(eps p + 1)^2 = 0 ({'holds' if ok_c else 'FAILS'}); "
                             f"(C.2) - printed 1/(eps p + 1^2) = {sp.factor(sp.simplify(c2 - printed))}",
                 None if ok_p else f"p = 1, omega = 50: (C.2) = {c2.subs(at)}, printed (C.3) = {printed.subs(at)}, "
                                   f"1/(eps p + 1)^2 = {corrected.subs(at)}")


def _sdot_and_g():
    xdd, a, x, d, w = sp.symbols("xd_dot a x d w", real=True)
    b = sp.Symbol("b", positive=True)
    sdot = xdd - (a * x + d + b * w)  # (C.13) with (C.1)
    g = (xdd - a * x - d) / b  # (C.9)
    return sdot, g, w, b, (xdd, a, x, d)


def _check_c8() -> Check:
    """(C.6)-(C.8): V = s²/(2b), V' = s s'/b = g s − M|s| under w = M sign(s)."""
    sdot, g, w, b, _ = _sdot_and_g()
    M, r = sp.Symbol("M", real=True), sp.Symbol("r", positive=True)
    s = sp.Symbol("s", real=True)
    Vdot = sp.diff(s ** 2 / (2 * b), s) * sdot  # chain rule, (C.7)
    res = [sp.simplify(Vdot.subs(w, M * sp.sign(s)).subs(s, sg * r) - (g * s - M * sp.Abs(s)).subs(s, sg * r))
           for sg in (1, -1)]
    ok = all(x == 0 for x in res)
    return Check(ok, f"sympy: V' - (g s - M|s|) for s > 0 and s < 0: {res}")


def _check_c11() -> Check:
    """(C.11) from M ≥ g⁺ + α/√(2b⁻), |g| ≤ g⁺, b ≥ b⁻: V' ≤ (|g| − M)|s| ≤ −α|s|/√(2b⁻) =
    −α √(b/b⁻) V^{1/2} ≤ −α V^{1/2}; sympy checks the identities of the chain."""
    s = sp.Symbol("s", real=True)
    b, bm, al, V = sp.symbols("b b_minus alpha V", positive=True)
    ident1 = sp.simplify(sp.sqrt(2 * b * (s ** 2 / (2 * b))) - sp.Abs(s)) == 0  # |s| = √(2bV)
    ident2 = sp.simplify(al / sp.sqrt(2 * bm) * sp.sqrt(2 * b * V) - al * sp.sqrt(b / bm) * sp.sqrt(V)) == 0
    ok = bool(ident1 and ident2)
    return Check(ok, f"sympy: |s| = sqrt(2 b V) ({ident1}), alpha/sqrt(2 b-) sqrt(2 b V) = alpha sqrt(b/b-) V^(1/2) "
                     f"({ident2}); sqrt(b/b-) >= 1 since b >= b-")


def _check_c12(alpha: float, v0: float) -> Check:
    """(C.12) as printed, V = −(α/2) t + V^{1/2}(0)² = V(0) − αt/2, against V' = −α V^{1/2}."""
    t, V0, al, u = sp.symbols("t V0 alpha u", positive=True)
    printed = -al / 2 * t + sp.sqrt(V0) ** 2
    corrected = (sp.sqrt(V0) - al * t / 2) ** 2
    res_p = sp.simplify(sp.diff(printed, t) + al * sp.sqrt(printed))
    # for 0 <= t < 2 V0^(1/2)/alpha write t = 2 (V0^(1/2) - u)/alpha with u > 0
    res_c = sp.simplify((sp.diff(corrected, t) + al * sp.sqrt(corrected)).subs(t, 2 * (sp.sqrt(V0) - u) / al))
    t_zero = sp.solve(sp.Eq(sp.sqrt(V0) - al * t / 2, 0), t)
    ok_p = res_p == 0
    a0 = sp.nsimplify(alpha)
    r0 = (sp.diff(printed, t) + al * sp.sqrt(printed)).subs({t: 0, V0: sp.nsimplify(v0), al: a0})
    return Check(bool(ok_p), f"sympy: printed V' + alpha V^(1/2) = {res_p}; corrected V = (V^(1/2)(0) - alpha t/2)^2 "
                             f"gives {res_c} and vanishes at t = {t_zero}",
                 None if ok_p else f"V(0) = {sp.nsimplify(v0)}, alpha = {a0}: at t = 0 the printed V' + alpha V^(1/2) "
                                   f"= {sp.nsimplify(r0)} = {fmt_num(float(r0))}, not 0")


def _check_c14_c15() -> tuple[Check, Check]:
    """(C.13)-(C.14): s' = b(g − w); (C.15): s' = 0 gives w = g, and w = g in (C.1) gives ẋ = ẋ_d."""
    sdot, g, w, b, (xdd, a, x, d) = _sdot_and_g()
    r14 = sp.simplify(sdot - b * (g - w))
    sol = sp.solve(sp.Eq(sdot, 0), w)
    xdot_eq = sp.simplify((a * x + d + b * w).subs(w, g) - xdd)
    ok15 = len(sol) == 1 and sp.simplify(sol[0] - g) == 0 and xdot_eq == 0
    return (Check(r14 == 0, f"sympy: s' - b (g - w) = {r14}"),
            Check(bool(ok15), f"sympy: s' = 0 solved for w gives {sol} (= g: {ok15}); w = g in (C.1): x' - xd' = {xdot_eq}"))


def _check_stability_remark() -> Check:
    """'with a < 0 the plant (C.1) is unstable': the free response x0 e^{at} for every a < 0, and for the example's a."""
    t = sp.Symbol("t", positive=True)
    a_neg = sp.Symbol("a", negative=True)
    lim_neg = sp.limit(sp.exp(a_neg * t), t, sp.oo)
    lim_ex = sp.limit(sp.exp(sp.nsimplify(A_PLANT) * t), t, sp.oo)
    holds = lim_neg != 0  # the statement holds only if a < 0 gave a non-decaying response
    return Check(bool(holds), f"sympy: x' = a x has x0 e^(a t); for every a < 0 the limit is {lim_neg} (stable); for "
                              f"the example's a = {A_PLANT:g} it is {lim_ex} (unstable)",
                 None if holds else "a = -1/2: x(t) = x0 e^(-t/2) -> 0, asymptotically stable")


def derivation_checks(alpha: float, v0: float) -> dict[str, Check]:
    """Every sympy check of Appendix C, keyed by claim id.

    Parameters
    ----------
    alpha : float
        α of (C.11).
    v0 : float
        V(0) of (C.6).

    Returns
    -------
    dict of str to Check
    """
    c14, c15 = _check_c14_c15()
    return {"appc.plant_unstable": _check_stability_remark(), "appc.C3": _check_c3(), "appc.C8": _check_c8(),
            "appc.C11": _check_c11(), "appc.C12": _check_c12(alpha, v0), "appc.C14": c14, "appc.C15": c15}


# ------------------------------------------------------------------ claims
def _below(value: float, limit: float) -> str:
    """'< limit' when a rounding-level value is below it (keeps the report stable across BLAS
    builds), else the value to two digits."""
    return f"< {limit:g}" if value < limit else fmt_num(value, 2)


def _printed(cid: str) -> float:
    """The printed number of a claim, read from the registry (transcribed once, in appc.toml)."""
    return float(next(c.printed for c in claims.load("appc") if c.id == cid))


def _constants() -> dict:
    """g⁺ (C.10), α (from M ≥ g⁺ + α/√(2b⁻)), V(0) (C.6), the bound 2V^{1/2}(0)/α, exactly where possible."""
    ex = exact_bounds()
    a_plus, b_minus = sp.nsimplify(A_PLANT), sp.nsimplify(B_PLANT)
    g_plus = (ex["vd_plus"] + a_plus * ex["xd_plus"] + ex["d_sup"]) / b_minus
    alpha = (sp.nsimplify(M_GAIN) - g_plus) * sp.sqrt(2 * b_minus)
    v0 = sp.Rational(1, 2) * (0 - sp.nsimplify(X0)) ** 2 / sp.nsimplify(B_PLANT)  # s(0) = sin 0 - x(0)
    bound = 2 * sp.sqrt(v0) / alpha
    return dict(ex=ex, g_plus=sp.nsimplify(g_plus), alpha=sp.nsimplify(alpha), v0=v0, bound=sp.nsimplify(bound))


def _bound_claims(k: dict) -> dict[str, Recomputed]:
    ex = k["ex"]
    num = lambda v, **kw: Recomputed(float(v), exact=sp.Matrix([[v]]), **kw)
    return {
        "appc.d_bound": Recomputed(bool(ex["identity"] and ex["d_sup"] <= sp.Rational(1, 2)),
                                   display=f"sup|d| = {ex['d_sup']} exactly (min d = {ex['d_min']} where sin 10t = "
                                           f"{ex['v_min']}, max d = {ex['d_max']} where sin 10t = {ex['v_max']})"),
        "appc.xd_plus": num(ex["xd_plus"]),
        "appc.vd_plus": num(ex["vd_plus"]),
        "appc.epsilon": Recomputed(1.0 / OMEGA, exact=sp.Matrix([[1 / sp.nsimplify(OMEGA)]])),
        "appc.g_plus": num(k["g_plus"], display=f"(v_d+ + a+ x_d+ + d+)/b- = ({ex['vd_plus']} + {sp.nsimplify(A_PLANT)}*"
                                                 f"{ex['xd_plus']} + {ex['d_sup']})/{sp.nsimplify(B_PLANT)} = {k['g_plus']}"),
        "appc.alpha": Recomputed(float(k["alpha"]), display=f"alpha = (M - g+) sqrt(2 b-) = {k['alpha']} = "
                                                            f"{fmt_num(float(k['alpha']))} (largest alpha allowed)"),
    }


def _lyapunov_claims(k: dict, ideal: SlidingResult, ts: float, sup_weq: float) -> dict[str, Recomputed]:
    """(C.10)-(C.12) and the reaching-time bound, checked along the computed trajectory."""
    alpha, g_plus, bound = float(k["alpha"]), float(k["g_plus"]), float(k["bound"])
    g_traj = np.abs(g_function(ideal.x[:, 0], ideal.t))
    before = ideal.t < ts
    s = ideal.s[before, 0]
    sdot = np.cos(ideal.t[before]) - (A_PLANT * ideal.x[before, 0] + disturbance(ideal.t[before])
                                      + B_PLANT * M_GAIN * np.sign(s))
    V, Vdot = s ** 2 / (2 * B_PLANT), s * sdot / B_PLANT
    margin = float(np.max(Vdot + alpha * np.sqrt(V)))
    sdot_lo, sdot_hi = float(np.min(sdot)), float(np.max(sdot))
    ratio = ts / bound
    return {
        "appc.g_bound": Recomputed(bool(g_traj.max() <= g_plus and sup_weq <= g_plus),
                                   display=f"max |g| along the computed trajectory = {fmt_num(g_traj.max())}; on the "
                                           f"surface sup |g| = {fmt_num(sup_weq)}; g+ = {fmt_num(g_plus)}; "
                                           f"|x| <= {fmt_num(np.abs(ideal.x[:, 0]).max())} = x_d+ throughout"),
        "appc.C11_along": Recomputed(bool(margin <= 0),
                                     display=f"max over the reaching phase of V' + alpha V^(1/2) = {fmt_num(margin)} "
                                             f"(alpha = {fmt_num(alpha)})"),
        "appc.tsm_sign": Recomputed(bool(ts >= bound), display=f"t_sm = {fmt_num(ts)} s vs 2 V^(1/2)(0)/alpha = "
                                                               f"{fmt_num(bound)} s (V(0) = {k['v0']})",
                                    counterexample=None if ts >= bound else
                                    f"the example itself: x(0) = {X0:g} reaches s = 0 at t = {fmt_num(ts)} s < "
                                    f"2 V^(1/2)(0)/alpha = {fmt_num(bound)} s",
                                    note="Integrating (C.11) gives V^(1/2)(t) <= V^(1/2)(0) - alpha t/2: an upper bound, as "
                                         "the next sentence ('a conservative estimate of the maximum time') says.",
                                    correction="t_sm <= (2/alpha) V^(1/2)(0)"),
        "appc.tsm_conservative": Recomputed(bool(ts <= bound and ratio < ORDER_OF_MAGNITUDE),
                                            display=f"t_s = {fmt_num(ts)} s <= bound {fmt_num(bound)} s (ratio "
                                                    f"{fmt_num(ratio, 3)})"),
        "appc.slow_convergence": Recomputed(bool(ratio >= ORDER_OF_MAGNITUDE),
                                            display=f"guaranteed reaching time {fmt_num(bound)} s; actual {fmt_num(ts)} s "
                                                    f"({fmt_num(bound / ts, 3)} times faster)",
                                            note="Only the guarantee is slow; the motion is fast.",
                                            evidence=f"alpha = {k['alpha']} gives 2 V^(1/2)(0)/alpha "
                                                 f"= {fmt_num(bound)} s, but along the trajectory |g| stays well below g+ (at most "
                                                 f"{fmt_num(float(np.max(g_traj[before])), 3)} before reaching), so s' = b(g - w) "
                                                 f"= g + M stays between {fmt_num(sdot_lo, 3)} and {fmt_num(sdot_hi, 3)} and "
                                                 f"s = 0 is reached at {fmt_num(ts, 4)} s. Read as a statement on the bound it "
                                                 "holds; read as a statement on the motion it does not."),
    }


def _reaching_claims(ideal: SlidingResult, ideal2: SlidingResult, ts: float, ts_closed: float,
                     sens: dict[str, float]) -> dict[str, Recomputed]:
    printed = _printed("appc.reaching_time")
    lo, hi = min(sens, key=sens.get), max(sens, key=sens.get)
    key = "s(t_s) = 0 on the reaching arc (closed form of (C.1) with w = -M)"
    s_after = max(float(np.max(np.abs(sim.s[sim.t > ts, 0]))) for sim in (ideal, ideal2))
    return {
        "appc.reaching_time": Recomputed(
            ts, display=f"t_s = {fmt_num(ts)} s (closed form {fmt_num(ts_closed)} s; h = {H_CHECK:g}: "
                        f"{fmt_num(ideal2.reaching_times[0])} s)",
            residual_printed={key: float(abs(reaching_arc(printed)))},
            residual_recomputed={key: float(abs(reaching_arc(ts_closed)))},
            checked_by=(f"the closed form of (C.1) with w = -M on the reaching arc: t_s = {fmt_num(ts_closed)} s, "
                        f"s(0.45 s) = {fmt_num(float(reaching_arc(printed)), 3)}",
                        f"the sliding-mode integrator (exact linear part, implicit sign) with h = {H_STEP:g} and "
                        f"{H_CHECK:g}: t_s = {fmt_num(ts)} s and {fmt_num(ideal2.reaching_times[0])} s"),
            note="Every input of t_s is printed and no choice is left; three computations agree, and at the printed "
                 "0.45 s the reaching arc has already crossed s = 0.",
            evidence=("Every input of this number is printed (a, b, d, x_d, M, x(0)) and no choice "
                  "is left: before reaching, w = -M and (C.1) is a linear ODE whose solution is computed in closed form "
                  "and by the sliding-mode integrator with two steps; all give the same t_s. At the printed 0.45 s the "
                  "reaching arc has already crossed s = 0. The example is taken from [6] (§C.1.1), whose figure may rest on "
                  "other data. Moving any one printed "
                  f"datum by one unit of its last digit ({len(sens)} changes) gives t_s from {fmt_num(sens[lo], 3)} s "
                  f"({lo}) to {fmt_num(sens[hi], 3)} s ({hi}), never 0.45 s. A similar delay appears in Fig. C.4 "
                  "(claim appc.figC4_onset).")),
        "appc.exact_tracking": Recomputed(bool(np.isfinite(ts) and s_after <= SLIDING_ZERO),
                                          display=f"max |x - x_d| after t_s: {_below(s_after, SLIDING_ZERO)} "
                                                  f"(h = {H_STEP:g} and {H_CHECK:g})"),
    }


def _weq_claims(ideal: SlidingResult, ideal2: SlidingResult, ts: float, sup_weq: float, t_sup: float) -> dict:
    def avg_err(sim, h):
        i = np.nonzero((sim.t > ts + h) & (np.abs(np.diff(sim.t, prepend=0.0) - h) < 1e-9 * h))[0]
        mid = sim.t[i] - h / 2
        return float(np.max(np.abs(M_GAIN * sim.sigma[i, 0] - g_function(np.sin(mid), mid))))

    e1, e2 = avg_err(ideal, H_STEP), avg_err(ideal2, H_CHECK)
    return {
        "appc.weq_average": Recomputed(bool(e1 <= WEQ_AVG_TOL and e2 < e1),
                                       display=f"max |M sigma_k - w_eq(midpoint of step k)| while sliding: {e1:.2e} "
                                               f"(h = {H_STEP:g}), {e2:.2e} (h = {H_CHECK:g}): ratio {fmt_num(e1 / e2, 3)}, "
                                               "O(h^2)"),
        "appc.weq_in_band": Recomputed(bool(sup_weq < M_GAIN),
                                       display=f"sup_t |w_eq(t)| = {fmt_num(sup_weq)} (at t = {fmt_num(t_sup, 4)} mod 2pi) "
                                               f"< M = {M_GAIN:g}: the equivalent control lies inside the switching band, "
                                               "so sliding persists for all t"),
    }


def _euler_claims(eul: dict) -> dict[str, Recomputed]:
    (h1, s1), (h2, s2) = sorted(eul.items(), reverse=True)
    rate_gain, band_gain = s2["switch_rate"] / s1["switch_rate"], s1["band"] / s2["band"]
    factor = h1 / h2
    shown = (f"forward Euler: h = {h1:g}: {fmt_num(s1['switch_rate'], 4)} switches/s, band max|s| = "
             f"{fmt_num(s1['band'], 3)}; h = {h2:g}: {fmt_num(s2['switch_rate'], 4)} switches/s, band "
             f"{fmt_num(s2['band'], 3)}")
    return {
        "appc.figC2_switching": Recomputed(bool(rate_gain >= REFINEMENT_SHARE * factor),
                                           display=f"{shown}: the switch rate grows like 1/h (x{fmt_num(rate_gain, 3)} for h "
                                                   f"/ {factor:g}), i.e. without bound as h -> 0"),
        "appc.discretization_chatter": Recomputed(
            bool(s2["band"] > CHATTER_FLOOR and band_gain >= REFINEMENT_SHARE * factor),
            display=f"{shown}: s chatters in a band O(h) (x1/{fmt_num(band_gain, 3)} for h / {factor:g}); the implicit "
                    f"scheme holds s = 0 to below {SLIDING_ZERO:g}"),
    }


def _actuator_claims(sim: SlidingResult, stats: dict, stats_fine: dict, lag: dict, onsets: dict) -> dict[str, Recomputed]:
    t1 = sim.reaching_times[0]
    same_freq = (stats_fine["n_switches"] == stats["n_switches"]
                 and abs(stats_fine["frequency"] - stats["frequency"]) <= STEP_AGREEMENT * stats["frequency"])
    after = stats["switch_times"][stats["switch_times"] >= 0.5]
    cycles = (len(after) - 1) / 2
    return {
        "appc.figC4_onset": Recomputed(
            t1, display=f"first x = x_d at t = {fmt_num(t1, 4)} s (actuator at rest); {fmt_num(onsets[-M_GAIN], 4)} s "
                        f"(w(0) = -M) to {fmt_num(onsets[M_GAIN], 4)} s (w(0) = +M)",
            depends_on=("appc.actuator_ic",),
            note="The onset depends on the actuator's initial state, which the thesis does not give.",
            evidence=("The onset depends on the actuator's initial state, which the thesis does not give: from rest it is "
                  f"{fmt_num(t1, 3)} s; with the actuator settled at w(0) = -M (the first command) it equals the ideal "
                  f"t_s = {fmt_num(onsets[-M_GAIN], 3)} s; with w(0) = +M (the actuator pushing the wrong way at t = 0) "
                  f"it is {fmt_num(onsets[M_GAIN], 3)} s, inside the printed digit's tolerance (0.45 to 0.55 s). Like "
                  "the 0.45 s of Fig. C.2, the printed value is later than the computed one.")),
        "appc.figC4_oscillation": Recomputed(bool(cycles >= MIN_CYCLES and stats["amplitude"] > CHATTER_FLOOR),
                                             display=f"after 0.5 s s = x_d - x changes sign {len(after)} times "
                                                     f"({fmt_num(cycles, 3)} periods) with max |s| = "
                                                     f"{fmt_num(stats['amplitude'], 3)} on the window"),
        "appc.no_sliding_actuator": Recomputed(bool(stats["interior"] == 0 and stats["amplitude"] > CHATTER_FLOOR),
                                               display=f"no step with an interior selection of Sgn(s) ({stats['interior']} "
                                                       "sliding steps): s = 0 only at isolated switching instants"),
        "appc.figC4_finite_freq": Recomputed(
            bool(0 < stats["frequency"] < np.inf and stats["half_period_min"] > 0 and same_freq),
            display=f"omega = {OMEGA:g}: {fmt_num(stats['frequency'], 4)} Hz (half-periods "
                    f"{fmt_num(stats['half_period_min'], 3)} to {fmt_num(stats['half_period_max'], 3)} s); the same "
                    f"{stats['n_switches']} switches with h = {H_CHECK:g} ({'same' if same_freq else 'DIFFERENT'} frequency): "
                    "a property of the loop, not of the step (unlike discretization chatter)"),
        "appc.figC4_w_lags": Recomputed(
            bool(lag["lag"] > 0 and lag["settled"] < FOLLOW_MAJORITY * lag["switches"]),
            display=f"w lags u by {fmt_num(1e3 * lag['lag'], 3)} ms (cross-correlation; mean half-period "
                    f"{fmt_num(1e3 * lag['half_period'], 3)} ms); w had settled within {SETTLING_BAND:.0%} of the step "
                    f"before only {lag['settled']} of {lag['switches']} switches; RMS(w)/RMS(u) = "
                    f"{fmt_num(lag['rms_ratio'], 3)}"),
    }


def _bandwidth_claims(all_stats: dict) -> dict[str, Recomputed]:
    oms = sorted(all_stats)
    f = [all_stats[w]["frequency"] for w in oms]
    amp = [all_stats[w]["amplitude"] for w in oms]
    table = f"on [{WINDOW_BW[0]:g}, {WINDOW_BW[1]:g}] s: " + "; ".join(f"omega = {w:g}: {fmt_num(all_stats[w]['frequency'], 4)} Hz, max|s| = "
                      f"{fmt_num(all_stats[w]['amplitude'], 3)}" for w in oms)
    return {
        "appc.bandwidth_frequency": Recomputed(bool(np.all(np.diff(f) > 0)), display=table),
        "appc.bandwidth_oscillations_remain": Recomputed(
            bool(min(amp) > CHATTER_FLOOR and all(all_stats[w]["interior"] == 0 for w in oms)),
            display=f"{table}; omega max|s| = {', '.join(fmt_num(w * a, 3) for w, a in zip(oms, amp))}: the amplitude "
                    "shrinks like 1/omega but stays finite"),
    }


def _derivation_claims(k: dict) -> dict[str, Recomputed]:
    chk = derivation_checks(float(k["alpha"]), float(k["v0"]))
    notes = {
        "appc.plant_unstable": ("With a < 0 the free motion decays; the example has a = 0.5 > 0 and is unstable.",
                                "Note that with a > 0, the example plant (C.1) is unstable."),
        "appc.C3": ("The printed right side is first order; (C.2) is second order. (The text is an extraction; the square "
                    "may have lost its bracket there.)", "w(t) = 1/(eps p + 1)^2 u(t)"),
        "appc.C12": ("Read literally, V^(1/2)(0)^2 = V(0) and (C.12) is linear in t, which does not solve "
                     "V' = -alpha V^(1/2) (a bracket is missing).",
                     "V(t) = (V^(1/2)(0) - (alpha/2) t)^2 for 0 <= t <= (2/alpha) V^(1/2)(0), and V = 0 after"),
    }
    out = {}
    for cid, c in chk.items():
        note, corr = notes.get(cid, (None, None))
        out[cid] = Recomputed(c.holds, display=c.detail, counterexample=c.counterexample, note=note, correction=corr)
    return out


def _grid_values(sim: SlidingResult, h: float) -> dict[int, float]:
    """x at the grid points k h of the step (event sub-steps left out), keyed by k."""
    q = sim.t / h
    on = np.abs(q - np.round(q)) < 1e-9
    return dict(zip(np.round(q[on]).astype(np.int64).tolist(), sim.x[on, 0].tolist()))


def _findings(ideal, ideal2, ts, ts_closed, act, act2, all_stats, eul) -> list[str]:
    g1, g2 = _grid_values(ideal, H_STEP), _grid_values(ideal2, H_STEP)
    dx = max(abs(g1[key] - g2[key]) for key in g1.keys() & g2.keys())
    sw1, sw2 = _switch_indices(act), _switch_indices(act2)
    same = len(sw1) == len(sw2)
    dsw = float(np.max(np.abs(act.t[sw1] - act2.t[sw2]))) if same else float("nan")
    oms = sorted(all_stats)
    return [
        f"**Step size does not matter.** Ideal loop: t_s = {fmt_num(ts, 10)} s with h = {H_STEP:g} and "
        f"{fmt_num(ideal2.reaching_times[0], 10)} s with h = {H_CHECK:g}; the closed form of the reaching arc gives "
        f"{fmt_num(ts_closed, 10)} s; x agrees to {_below(dx, SLIDING_ZERO)} on the common grid. Actuator loop "
        f"(omega = {OMEGA:g}): {len(sw1)} and {len(sw2)} switching instants, equal to {_below(dsw, STEP_AGREEMENT)} s.",
        "**Discretization chatter (the appendix' second cause).** A sampled relay (forward Euler) of the ideal loop "
        + "; ".join(f"h = {h:g} s: band max|s| = {fmt_num(s['band'], 3)}, {fmt_num(s['switch_rate'], 4)} switches/s"
                    for h, s in sorted(eul.items(), reverse=True))
        + ": the band shrinks and the switch rate grows in proportion to 1/h, whereas the implicit scheme keeps s = 0 "
          "exactly. The 'black area' of Fig. C.2 is this switching at the sampling rate.",
        f"**Chattering against bandwidth** (on [{WINDOW_BW[0]:g}, {WINDOW_BW[1]:g}] s). " + "; ".join(
            f"omega = {w:g}: {fmt_num(all_stats[w]['frequency'], 4)} Hz = {fmt_num(2 * np.pi * all_stats[w]['frequency'] / w, 3)} "
            f"omega/(2pi), max|s| = {fmt_num(all_stats[w]['amplitude'], 3)}, RMS {fmt_num(all_stats[w]['rms'], 3)}"
            for w in oms)
        + ". The frequency grows in proportion to omega and the amplitude falls like 1/omega: a faster actuator reduces "
          "chattering but never removes it.",
        "**Text not counted as claims.** §C.1.1 prints the parameter bounds as 'a^-1 <= a <= a^+' and '0 < b^-1 <= b' "
        "(read: a^-, b^-); §C.1.3 says Fig. C.4 shows 'system (C.15)' under control (C.5), but (C.15) is the equivalent "
        "control, the system is (C.1); (C.10) bounds |a x| by a^+ x_d^+, which needs |x| <= x_d^+ (here x stays in "
        "[0, 1] before reaching and equals x_d after).",
    ]


def _figures() -> list[FigureSpec]:
    return [
        FigureSpec("figC_2", "Figure C.2 regenerated: ideal sliding mode, w = u. (a) x(t) and x_d(t) = sin t; (b) the relay "
                   f"control of a sampled implementation (forward Euler, h = {EULER_STEPS[0]:g} s), which switches at the "
                   "sampling rate (the black area), with the equivalent control w_eq = g (C.15) of the Filippov solution "
                   "dashed; (c) s(t), zero after t_s.",
                   ("appc.reaching_time", "appc.exact_tracking", "appc.weq_in_band", "appc.figC2_switching"),
                   ("appc.horizon", "appc.step", "appc.euler")),
        FigureSpec("figC_4", f"Figure C.4 regenerated: the same loop with the actuator (C.2), omega = {OMEGA:g}. (a) x(t) and "
                   "x_d(t); (b) control u(t) (solid) and actuator output w(t) (dotted) on [0, 2] s; (c) s(t); (d) s(t) on "
                   f"[3, 3.5] s for omega = {', '.join(f'{w:g}' for w in (OMEGA,) + OMEGAS_MORE)}.",
                   ("appc.figC4_oscillation", "appc.figC4_finite_freq", "appc.figC4_w_lags", "appc.bandwidth_frequency",
                    "appc.bandwidth_oscillations_remain"),
                   ("appc.horizon", "appc.step", "appc.actuator_ic", "appc.omegas")),
    ]


def run() -> ChapterResult:
    """Appendix C: both loops, every claim of appc.toml recomputed.

    Returns
    -------
    ChapterResult
        chapter ``"appc"``; ``data`` holds the simulations the figures draw.
    """
    k = _constants()
    ideal, ideal2 = ideal_loop(H_STEP), ideal_loop(H_CHECK)
    ts, ts_closed = float(ideal.reaching_times[0]), reaching_time_closed_form()
    sup_weq, t_sup = sup_abs_weq()
    act, act2 = actuator_loop(OMEGA, H_STEP), actuator_loop(OMEGA, H_CHECK)
    sims = {OMEGA: act, **{w: actuator_loop(w, H_STEP, t_end=T_BW) for w in OMEGAS_MORE}}
    all_stats = {w: switching_stats(s, WINDOW_BW) for w, s in sims.items()}
    stats50 = switching_stats(act)
    onsets = {w0: float(actuator_loop(OMEGA, H_STEP, t_end=1.0, w0=(w0, 0.0)).reaching_times[0])
              for w0 in (-M_GAIN, M_GAIN)}
    eul_runs = {h: euler_loop(h) for h in EULER_STEPS}
    eul = {h: euler_stats(r) for h, r in eul_runs.items()}

    rc: dict[str, Recomputed] = {}
    rc.update(_bound_claims(k))
    rc.update(_derivation_claims(k))
    lyap = _lyapunov_claims(k, ideal, ts, sup_weq)
    along = lyap.pop("appc.C11_along")
    c11 = rc["appc.C11"]
    rc["appc.C11"] = Recomputed(bool(c11.value and along.value), display=f"{c11.display}; {along.display}")
    rc.update(lyap)
    rc.update(_reaching_claims(ideal, ideal2, ts, ts_closed, reaching_sensitivity()))
    rc.update(_weq_claims(ideal, ideal2, ts, sup_weq, t_sup))
    rc.update(_euler_claims(eul))
    rc.update(_actuator_claims(act, stats50, switching_stats(act2), actuator_lags(act), onsets))
    rc.update(_bandwidth_claims(all_stats))
    findings = _findings(ideal, ideal2, ts, ts_closed, act, act2, all_stats, eul)
    weq = np.where(ideal.t >= ts, g_function(ideal.x[:, 0], ideal.t), np.nan)
    data = dict(ideal=ideal, ideal_xd=np.sin(ideal.t), act_xd=np.sin(act.t), weq=weq, t_s=ts, euler=eul_runs[EULER_STEPS[0]], actuator=act, bandwidth=sims,
                stats=all_stats, stats50=stats50, M=M_GAIN, omega=OMEGA, zoom=(3.0, 3.5))
    return ChapterResult("appc", "Appendix C: the chattering example", rc, ASSUMPTIONS, _figures(), findings, data=data)
