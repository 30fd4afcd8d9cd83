"""Sliding-mode integrator for nonlinear loops, consistent with Filippov solutions.

It integrates

    x'(t) = f(t, x) + Γ σ(t),   σ(t) ∈ Sgn(s(t)),   s(t) = K x(t) + c(t),

with f smooth and nonlinear (here the closed-loop PMSM drive of §4.4.5: the ω·i
cross-coupling products, the decoupling (4.55) with the *estimated* speed, PI
integrators and the observer (4.4)–(4.6)), Sgn the set-valued sign (Sgn(0) = [−1, 1],
componentwise), Γ and K constant and c smooth.

One step of length h from (t_k, x_k) integrates the smooth field F_σ(x) = f(t, x) + Γσ(τ),
with σ(τ) = σ_c + (τ − h/2) σ' affine in time on the step (σ' = 0 off the surface and on the
first steps of a sliding phase, else extrapolated from the two previous steps), by the
exponential Rosenbrock method of order 3 ``exprb32`` (Hochbruck, Ostermann & Schweitzer,
*SIAM J. Numer. Anal.* 47 (2009) 786–803) with J_k = ∂f/∂x(t_k, x_k):

    U       = x_k + h φ1(hJ_k) (f(x_k) + Γσ_c) + h² (φ2 − φ1/2)(hJ_k) Γσ'
    x_{k+1} = U + 2h φ3(hJ_k) D(U),      D(U) = f(U) − f(x_k) − J_k (U − x_k)

(the embedded exponential Euler step, order 2, gives the error estimate 2h φ3 D).  The
linear part is integrated exactly, so for a linear f and σ' = 0 the step is exactly the one
of ``sliding.simulate_sliding``: x_{k+1} = e^{hA} x_k + Φ(h) Γ σ_c (``sigma_model="constant"``
keeps σ' = 0 throughout and reproduces that scheme).  Because Γσ enters linearly it cancels
in D, and x_{k+1} = a + B σ_c with B = h φ1(hJ_k) Γ is affine in σ_c once D is fixed.
The sign is taken implicitly (Acary & Brogliato): σ_c ∈ Sgn(K x_{k+1} + c(t_{k+1})) is
solved exactly by :func:`replication.simulate.sliding.solve_sign_inclusion`; D depends on
σ_c only through the stage U (a term O(h² ‖f''‖ ‖Γ‖)), so a short fixed-point iteration
(re-evaluate D with the new σ_c, solve again) converges in one or two passes.  On the
surface the solve returns the discrete equivalent control, which puts s_{k+1} on zero to
rounding: the trajectory stays on s = 0 without numerical chattering, and the step length
is chosen by the error estimate of the smooth dynamics alone.

Order: 3 off the surface; on the surface 3 with the affine σ (2 with σ held constant, as in
``sliding.py``: holding σ_eq over a step costs O(h³ σ_eq') per step).  The step control adds
(h³/12)(I − Γ(KΓ)⁺K) J Γ Δσ' to the error estimate while sliding, Δσ' being the slope of σ
realised over the step minus the slope integrated.

The first arrival on each surface is located inside the step as in ``sliding.py``: with
σ held at its value before the step, s_i(τ) is a smooth function of the sub-step length
τ (one exprb32 sub-step of length τ), and its root is found by ``scipy.optimize.brentq``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
import scipy.optimize

from ..tolerances import EPS, ON_SURFACE_RTOL, SIGN_INTERIOR, TIME_RTOL
from .sliding import hold_off_surfaces, solve_sign_inclusion

__all__ = ["NonlinearSlidingResult", "simulate_nonlinear_sliding", "phi_functions"]

#: The fixed-point iteration on σ stops when |σ_new − σ_old| ≤ SIGMA_ITER_TOL.  σ lies in
#: [−1, 1]; the map σ → σ_new contracts by O(h² ‖f''‖ ‖Γ‖/|KΓ|) per pass, so a few passes
#: reach rounding; 1e-13 is three decades above the rounding of the one-step solve.
SIGMA_ITER_TOL = 1e-13
#: At most this many passes of the σ iteration before the step is retried with h/2
#: (two passes suffice on every case tried; eight leaves room for large steps).
SIGMA_MAX_ITER = 8
#: Step-size controller: safety factor and bounds of the change per step (the usual
#: values of embedded Runge–Kutta codes, e.g. Hairer & Wanner, §II.4).
STEP_SAFETY, STEP_GROW_MAX, STEP_SHRINK_MIN = 0.9, 5.0, 0.2
#: Relative perturbation of the finite-difference Jacobian when none is supplied:
#: √eps balances truncation and rounding for forward differences.
FD_REL_STEP = float(np.sqrt(EPS))
#: A step that keeps failing below this fraction of the span means the problem is not
#: integrable as posed (a non-smooth f, or an inclusion with no solution): raise.
H_MIN_FRACTION = 1e-14


@dataclass(frozen=True)
class NonlinearSlidingResult:
    """The discrete trajectory (one row per accepted step end) and what it cost.

    The first fields mirror :class:`replication.simulate.sliding.SlidingResult`.
    """

    t: np.ndarray  # (steps+1,)
    x: np.ndarray  # (steps+1, n)
    s: np.ndarray  # (steps+1, k) sliding variables K x + c
    sigma: np.ndarray  # (steps+1, k) selection of Sgn(s) used on the step ending at t
    reaching_times: tuple[float, ...]  # first arrival on s_i = 0 (nan if never)
    # start of the first step on s_i = 0 with σ_i interior to (−1, 1) (nan if never)
    sliding_onset: tuple[float, ...]
    # (steps+1, k) bool: on s_i = 0 at t (σ_i interior on the step ending there, or s_i = 0 to rounding)
    on_surface: np.ndarray
    n_steps: int  # accepted steps (including event sub-steps)
    n_rejected: int
    n_rhs: int  # evaluations of f
    n_jac: int  # evaluations of the Jacobian (analytic or finite-difference)
    n_expm: int  # matrix exponentials (the φ-functions)
    n_events: int  # arrivals located inside a step
    n_sigma_passes: int  # passes of the σ fixed-point iteration, all steps
    stats: dict = field(default_factory=dict)


def phi_functions(M: np.ndarray, kmax: int = 3) -> list[np.ndarray]:
    """[e^M, φ1(M), …, φ_kmax(M)], φ_k(M) = ∫_0^1 e^{(1−θ)M} θ^{k−1}/(k−1)! dθ.

    One matrix exponential of the block matrix [[M, I, 0, …], [0, 0, I, …], …, [0, …, 0]]
    ((kmax+1)m square), whose first block row is [e^M, φ1(M), …, φ_kmax(M)] (Saad 1992;
    Al-Mohy & Higham 2011, Thm 2.1).

    Parameters
    ----------
    M : (m, m) array
    kmax : int, optional

    Returns
    -------
    list of (m, m) arrays
    """
    m = M.shape[0]
    big = _phi_block(m, kmax).copy()
    big[:m, :m] = M
    E = scipy.linalg.expm(big)
    return [E[:m, k * m : (k + 1) * m] for k in range(kmax + 1)]


def _phi_block(m: int, kmax: int) -> np.ndarray:
    """The constant part of :func:`phi_functions`' block matrix (its identity blocks), built once
    per size: a step then only copies it and writes M into the corner."""
    key = (m, kmax)
    if key not in _PHI_BLOCKS:
        big = np.zeros(((kmax + 1) * m, (kmax + 1) * m))
        for k in range(kmax):
            big[k * m : (k + 1) * m, (k + 1) * m : (k + 2) * m] = np.eye(m)
        _PHI_BLOCKS[key] = big
    return _PHI_BLOCKS[key]


_PHI_BLOCKS: dict = {}


class _Problem:
    """f, its Jacobian and the surface; time-dependent f is made autonomous by t' = 1."""

    def __init__(self, f, jac, Gamma, K, c, time_dependent, dfdt, n):
        self.f_user, self.jac_user, self.dfdt = f, jac, dfdt
        self.timed = bool(time_dependent)
        self.n = n
        m = n + 1 if self.timed else n
        self.Gamma = np.zeros((m, Gamma.shape[1]))
        self.Gamma[:n] = Gamma
        self.K = np.zeros((K.shape[0], m))
        self.K[:, :n] = K
        self.c = c
        self._c_zero = np.zeros(K.shape[0])
        self.count = {"rhs": 0, "jac": 0, "expm": 0}

    def c_at(self, t):
        if self.c is None:
            return self._c_zero  # never written to: callers only add it
        return np.asarray(self.c(t), dtype=float).reshape(-1)

    def F(self, t, X):
        """The (augmented) smooth field at X; t is the time f sees (segment-consistent)."""
        self.count["rhs"] += 1
        if not self.timed:
            return np.asarray(self.f_user(t, X), dtype=float).reshape(self.n)
        return np.append(np.asarray(self.f_user(t, X[: self.n]), dtype=float).reshape(self.n), 1.0)

    def J(self, t, X, F0):
        n = self.n
        self.count["jac"] += 1
        if self.jac_user is not None:
            Jx = np.asarray(self.jac_user(t, X[:n]), dtype=float).reshape(n, n)
        else:
            Jx = np.empty((n, n))
            for j in range(n):
                d = FD_REL_STEP * max(1.0, abs(X[j]))
                Xp = X.copy()
                Xp[j] += d
                Jx[:, j] = (self.F(t, Xp)[:n] - F0[:n]) / d
        if not self.timed:
            return Jx
        Ja = np.zeros((n + 1, n + 1))
        Ja[:n, :n] = Jx
        if self.dfdt is not None:
            Ja[:n, n] = np.asarray(self.dfdt(t, X[:n]), dtype=float).reshape(n)
        else:
            d = FD_REL_STEP * max(1.0, abs(t))
            Ja[:n, n] = (self.F(t + d, X)[:n] - F0[:n]) / d
        return Ja

    def phis(self, M):
        self.count["expm"] += 1
        _, p1, p2, p3 = phi_functions(M, 3)
        return p1, p2, p3


class _Step:
    """One exprb32 step of length h from X with the Jacobian J0, σ still to be chosen."""

    def __init__(self, prob: _Problem, t, X, F0, J0, h, t_stage):
        self.prob, self.X, self.F0, self.J0, self.h, self.t_stage = prob, X, F0, J0, h, t_stage
        p1, p2, p3 = prob.phis(h * J0)
        self._p1, self._p2 = p1, p2
        self.hP1, self.h2P3 = h * p1, 2 * h * p3
        self.base0 = X + self.hP1 @ F0  # exponential Euler without σ
        self.base = self.base0
        self.B = self.hP1 @ prob.Gamma  # x_{k+1} depends on σ through B σ (+ the stage)
        self.KB = prob.K @ self.B

    def add_slope(self, slope):
        """Let σ vary linearly over the step with the known slope (sliding components only):
        σ(τ) = σ_c + (τ − h/2) σ' adds ∫_0^h e^{J(h−τ)} Γ (τ − h/2) dτ σ' = h² (φ2 − φ1/2)(hJ) Γ σ'."""
        h = self.h
        slopeB = (h * h) * (self._p2 - 0.5 * self._p1) @ self.prob.Gamma
        self.base = self.base0 + slopeB @ slope

    def drop_slope(self):
        """Back to σ constant over the step (the same φ-functions: no new exponential)."""
        self.base = self.base0

    def correction(self, sigma):
        """2h φ3(hJ) D(U): the third-order correction, for the stage computed with σ."""
        U = self.base + self.B @ sigma
        # time-dependent f: the stage sits at the step's end, taken as a left limit so that
        # a step ending on a breakpoint still sees its own segment
        ts = np.nextafter(U[-1], self.X[-1]) if self.prob.timed else self.t_stage
        D = self.prob.F(ts, U) - self.F0 - self.J0 @ (U - self.X)
        return self.h2P3 @ D

    def end(self, sigma):
        cr = self.correction(sigma)
        return self.base + cr + self.B @ sigma, cr


def _validate(Gamma, K, x0):
    Gamma = np.atleast_2d(np.asarray(Gamma, dtype=float))
    K = np.atleast_2d(np.asarray(K, dtype=float))
    x = np.asarray(x0, dtype=float).reshape(-1)
    n = x.size
    if Gamma.shape[0] != n or K.shape[1] != n or Gamma.shape[1] != K.shape[0]:
        raise ValueError(f"shapes do not match: x0 {x.shape}, Gamma {Gamma.shape}, K {K.shape} (need Gamma n×k, K k×n)")
    if not (np.all(np.isfinite(Gamma)) and np.all(np.isfinite(K)) and np.all(np.isfinite(x))):
        raise ValueError("non-finite entries in Gamma, K or x0")
    return Gamma, K, x


def _rms(v, scale):
    w = v / scale
    return float(np.sqrt(np.dot(w, w) / w.size)) if w.size else 0.0


class _Integrator:
    """The step loop; one instance per call of :func:`simulate_nonlinear_sliding`."""

    def __init__(self, prob: _Problem, rtol, atol, fixed):
        self.prob, self.rtol, self.atol, self.fixed = prob, rtol, atol, fixed
        self.n_events = self.n_passes = self.n_unconverged = 0
        k = prob.K.shape[0]
        KG = prob.K @ prob.Gamma
        # projector onto the surface's tangent along Γ (for the sliding error estimate)
        self.KG_pinv = np.linalg.pinv(KG) if k else np.zeros((0, 0))

    def err_norm(self, X, Xn, v):
        n = self.prob.n
        scale = self.atol + self.rtol * np.maximum(np.abs(X[:n]), np.abs(Xn[:n]))
        return _rms(v[:n], scale)

    def sliding_error(self, J0, dsig, hk):
        """(h³/12) (I − Γ (KΓ)⁺ K) J Γ σ': the cost of holding σ_eq constant over a step."""
        G, K = self.prob.Gamma, self.prob.K
        v = J0 @ (G @ dsig)
        return hk**3 / 12.0 * (v - G @ (self.KG_pinv @ (K @ v)))

    def attempt(self, t, X, F0, J0, hk, t_seg, on, sigma, s_now, prev, st=None):
        """One trial step; returns a dict with kind 'reject' | 'event' | 'step'.

        ``prev`` = (mask of components that slid on the previous step, its length, the slope
        of σ to apply on this step or None); ``st``: this step's φ-functions when already computed.
        """
        prob = self.prob
        K = prob.K
        if st is None:
            st = _Step(prob, t, X, F0, J0, hk, t_seg)
        slid, h_prev, slope = prev
        if slope is not None:
            st.add_slope(slope)
        else:
            st.drop_slope()
        c_end = prob.c_at(t + hk)
        sig_hold, x_hold, cr_hold = _held(st, on, sigma, np.sign(s_now), K, c_end)
        err = self.err_norm(X, x_hold, cr_hold)
        if not self.fixed and err > 1.0:
            return {"kind": "reject", "err": err}
        s_hold = K @ x_hold + c_end
        crossing = [i for i in range(K.shape[0]) if not on[i] and np.sign(s_hold[i]) != np.sign(s_now[i])]
        if crossing:
            ev = self.locate(t, X, F0, J0, hk, t_seg, (on, sigma, np.sign(s_now)), crossing, slope)
            if ev is not None:
                return ev
        sig_try, cr, passes = sig_hold, cr_hold, 1
        converged = False
        for _ in range(SIGMA_MAX_ITER):
            a = st.base + cr
            sig_new = solve_sign_inclusion(K @ a + c_end, st.KB)
            if _max_abs(sig_new - sig_try) <= SIGMA_ITER_TOL:
                converged = True
                break
            sig_try = sig_new
            cr = st.correction(sig_try)
            passes += 1
        self.n_passes += passes
        if not converged:
            if not self.fixed:
                return {"kind": "reject", "err": 2.0**3}  # halve the step
            self.n_unconverged += 1
        interior = np.abs(sig_new) < 1 - SIGN_INTERIOR
        if slope is not None and np.any((slope != 0) & ~interior):
            # a component leaves the surface: its σ is ±1 on this step, not σ_c + (τ − h/2) σ'
            return self.attempt(t, X, F0, J0, hk, t_seg, on, sigma, s_now, (slid, h_prev, None), st)
        x_new = a + st.B @ sig_new
        v = cr.copy()
        both = slid & on & interior
        if h_prev is not None and np.any(both):
            # σ's slope realised over this step, minus the slope already integrated
            rate = (sig_new - sigma) / (0.5 * (h_prev + hk))
            v = v + self.sliding_error(J0, np.where(both, rate - (0.0 if slope is None else slope), 0.0), hk)
        err = self.err_norm(X, x_new, v)
        if not self.fixed and err > 1.0:
            return {"kind": "reject", "err": err}
        return {"kind": "step", "x": x_new, "sigma": sig_new, "err": err, "c_end": c_end, "slope": slope}

    def locate(self, t, X, F0, J0, hk, t_seg, hold, crossing, slope=None):
        """First arrival on a surface inside the step: the root of s_i(τ) with σ_i held at
        its sign and the surfaces already reached kept at zero (``hold`` = (on, σ, signs);
        components already sliding keep their slope)."""
        prob = self.prob

        def sub(tau):
            st = _Step(prob, t, X, F0, J0, tau, t_seg)
            if slope is not None:
                st.add_slope(slope)
            sig, x_end, _ = _held(st, *hold, prob.K, prob.c_at(t + tau))
            return x_end, sig

        def s_at(tau, i):
            return (prob.K @ sub(tau)[0] + prob.c_at(t + tau))[i]

        xtol = TIME_RTOL * 1e-2 * max(1.0, abs(t))
        taus = [(scipy.optimize.brentq(s_at, 0.0, hk, args=(i,), xtol=xtol, rtol=4 * EPS), i) for i in crossing]
        tau, i = min(taus)
        if tau >= hk * (1 - TIME_RTOL):
            return None
        self.n_events += 1
        xs, sig = (X, np.where(hold[0], hold[1], hold[2])) if tau <= 0 else sub(tau)
        return {"kind": "event", "tau": tau, "i": i, "x": xs, "sigma": sig}


def _held(st, on, sigma, sign_off, K, c_end):
    """(σ, x_end, correction) of a step with the components off their surface held at their
    sign and those on it at the selection that keeps them at zero (iterated with the step's
    correction, as the step's own σ is; starts from the previous σ)."""
    sig = np.where(on, sigma, sign_off)
    cr = st.correction(sig)
    if np.any(on):
        for _ in range(SIGMA_MAX_ITER):
            new = hold_off_surfaces(K @ (st.base + cr) + c_end, st.KB, on, sign_off)
            done = _max_abs(new - sig) <= SIGMA_ITER_TOL
            sig, cr = new, st.correction(new)
            if done:
                break
    return sig, st.base + cr + st.B @ sig, cr


def _stops(t0, t_end, h, breakpoints, t_eval=()):
    """Times at which a step must end: t_end, breakpoints, output times and, for fixed steps, the grid."""
    pts = {float(t_end)} | {float(b) for b in breakpoints if t0 < b < t_end}
    pts |= {float(b) for b in np.asarray(t_eval, dtype=float).ravel() if t0 < b < t_end}
    if h is not None:
        n_grid = max(1, int(np.ceil((t_end - t0) / h - 1e-9)))
        pts |= {float(min(t0 + h * j, t_end)) for j in range(1, n_grid + 1)}
    return np.array(sorted(pts))


def simulate_nonlinear_sliding(
    f,
    Gamma,
    K,
    x0,
    t_end: float,
    *,
    jac=None,
    c=None,
    t0: float = 0.0,
    h: float | None = None,
    rtol: float = 1e-6,
    atol: float = 1e-9,
    h0: float | None = None,
    h_max: float = np.inf,
    breakpoints=(),
    t_eval=(),
    time_dependent: bool = False,
    dfdt=None,
    stop_when=None,
    sigma_model: str = "linear",
    max_steps: int = 1_000_000,
) -> NonlinearSlidingResult:
    """Integrate x' = f(t, x) + Γσ, σ ∈ Sgn(Kx + c(t)) from t0 to t_end (see the module).

    Parameters
    ----------
    f : callable f(t, x) -> (n,) array
        The smooth part.  Unless ``time_dependent``, f may depend on t only through
        values that are constant between ``breakpoints`` (reference and load steps); f is
        then evaluated at the start time of each step, and at a breakpoint it must give
        the new segment's value (right-continuous).
    Gamma : (n, k) array
        Constant gain of the switching term (the observer's Γ = [Γ1; 0] in the
        thesis' (4.4), in the coordinates of x).
    K : (k, n) array
        Sliding variables s = K x + c(t) (the thesis' e_y, (4.12)).
    x0 : (n,) array
    t_end : float
    jac : callable jac(t, x) -> (n, n) array, optional
        ∂f/∂x; forward differences (n evaluations of f, counted) when omitted.
    c : callable c(t) -> (k,) array, optional
        Known smooth offset of the sliding variables (default 0).
    t0 : float, optional
    h : float, optional
        Fixed step: steps end on the grid t0 + j h (as in ``simulate_sliding``), plus
        breakpoints and located arrivals; no error control.  Default: adaptive steps.
    rtol, atol : float, optional
        Adaptive mode: per-step error (embedded exponential Euler, plus the sliding term)
        in the weighted RMS norm with weights atol + rtol·|x|.
    h0, h_max : float, optional
        First trial step (default 1e-3 of the span) and the largest step allowed.
    breakpoints : sequence of float, optional
        Times at which f jumps in t; steps end exactly there.
    t_eval : sequence of float, optional
        Output times: steps also end exactly there (the linear part being integrated
        exactly, the adaptive steps can be far longer than a plot's resolution; these
        stops cost one step each, not an interpolation).
    time_dependent : bool, optional
        f depends smoothly on t: t is added as a state (t' = 1) so the method keeps its
        order; ``dfdt(t, x)`` gives ∂f/∂t (forward differences when omitted).  Stages at
        a step's end are evaluated at the left limit in time (``np.nextafter``).
    dfdt : callable, optional
    sigma_model : {"linear", "constant"}, optional
        While sliding, σ on a step is σ_c + (τ − h/2) σ' with σ' extrapolated from the two
        previous steps ("linear", the default: third order on the surface), or held
        constant ("constant": exactly the scheme of ``simulate_sliding``, second order on
        the surface).  σ_c is always solved implicitly, so s_{k+1} = 0 either way.
    stop_when : callable stop_when(t, x) -> bool, optional
        Checked after every accepted step; the run ends there when it returns True
        (``stats["stopped_at"]`` records the time), e.g. when a closed loop diverges.
    max_steps : int, optional

    Returns
    -------
    NonlinearSlidingResult

    Raises
    ------
    ValueError
        Mismatched shapes or non-finite data; a step that cannot be completed (the
        one-step inclusion has no solution: Γ does not point back to the surface, or f
        is not smooth between breakpoints); more than ``max_steps`` steps.
    """
    Gamma, K, x = _validate(Gamma, K, x0)
    n, k = x.size, K.shape[0]
    if sigma_model not in ("linear", "constant"):
        raise ValueError(f"sigma_model must be 'linear' or 'constant', not {sigma_model!r}")
    if not t_end > t0:
        raise ValueError(f"t_end = {t_end} must exceed t0 = {t0}")
    prob = _Problem(f, jac, Gamma, K, c, time_dependent, dfdt, n)
    integ = _Integrator(prob, rtol, atol, h is not None)
    stops = _stops(t0, t_end, h, breakpoints, t_eval)
    span = t_end - t0
    h_try = min(h_max, 1e-3 * span) if h0 is None else min(h0, h_max)
    t = float(t0)
    X = np.append(x, t0) if prob.timed else x.copy()
    s_now = prob.K @ X + prob.c_at(t)
    on = np.abs(s_now) <= ON_SURFACE_RTOL * _s_scale(prob.K, X)
    reach = [t if on[i] else np.nan for i in range(k)]
    onset = [np.nan] * k
    sigma = np.where(on, 0.0, np.sign(s_now))
    rec = _Recorder(t, X[:n], s_now, sigma, on)
    n_rejected, j_stop, stopped = 0, 0, np.nan
    slid, h_prev, slope = np.zeros(k, bool), None, None  # the previous step's sliding components
    while t < t_end - TIME_RTOL * max(1.0, abs(t_end)):
        while stops[j_stop] <= t + TIME_RTOL * max(1.0, abs(t)):
            j_stop += 1
        t_stop = stops[j_stop]
        t_seg = t  # f's time on this step (constant between breakpoints unless time_dependent)
        F0 = prob.F(t_seg, X)
        J0 = prob.J(t_seg, X, F0)
        while True:
            hk = t_stop - t if h is not None else min(h_try, t_stop - t)
            if h is None and t_stop - t < 1.05 * hk:
                hk = t_stop - t  # no sliver step before a stop
            out = integ.attempt(t, X, F0, J0, hk, t_seg, on, sigma, s_now, (slid, h_prev, slope))
            if out["kind"] != "reject":
                break
            n_rejected += 1
            h_try = hk * max(STEP_SHRINK_MIN, STEP_SAFETY * out["err"] ** (-1.0 / 3.0))
            if h_try < H_MIN_FRACTION * span:
                raise ValueError(
                    f"step size underflow at t = {t:.17g} (h = {h_try:.3g}): f is not smooth "
                    "between breakpoints, or the one-step problem has no solution"
                )
        if out["kind"] == "event":
            i = out["i"]
            t = t + out["tau"]
            X = out["x"]
            on = on.copy()
            on[i] = True
            reach[i] = t if np.isnan(reach[i]) else reach[i]
            sigma = out["sigma"]
            s_now = prob.K @ X + prob.c_at(t)
            slid, h_prev, slope = np.zeros(k, bool), None, None
        else:
            t_start = t
            t = t_stop if abs(t + hk - t_stop) <= TIME_RTOL * max(1.0, abs(t_stop)) else t + hk
            X = out["x"]
            sig_new = out["sigma"]
            s_now = prob.K @ X + out["c_end"]
            interior = np.abs(sig_new) < 1 - SIGN_INTERIOR
            new_on = interior | (np.abs(s_now) <= ON_SURFACE_RTOL * _s_scale(prob.K, X))
            for i in range(k):
                if new_on[i] and np.isnan(reach[i]):
                    reach[i] = t
                if interior[i] and np.isnan(onset[i]):
                    onset[i] = t_start if on[i] else t  # sliding from the step's start
            valid = slid & on & interior  # σ slid on this step and the one before: its slope is known
            if sigma_model == "linear" and h_prev is not None and np.any(valid):
                slope = np.where(valid, (sig_new - sigma) / (0.5 * (h_prev + hk)), 0.0)
            else:
                slope = None
            slid, h_prev = on & interior, hk
            on, sigma = new_on, sig_new
            if h is None:
                fac = STEP_GROW_MAX if out["err"] == 0 else STEP_SAFETY * out["err"] ** (-1.0 / 3.0)
                h_try = min(h_max, hk * min(STEP_GROW_MAX, max(STEP_SHRINK_MIN, fac)))
        rec.add(t, X[:n], s_now, sigma, on)
        if stop_when is not None and stop_when(t, X[:n]):
            stopped = t
            break
        if rec.n > max_steps:
            raise ValueError(f"more than max_steps = {max_steps} steps (t = {t:.6g} of {t_end:.6g})")
    cnt = prob.count
    T, Xs, S, SG, ON = rec.arrays()
    return NonlinearSlidingResult(
        T,
        Xs,
        S,
        SG,
        reaching_times=tuple(reach),
        on_surface=ON,
        sliding_onset=tuple(onset),
        n_steps=rec.n,
        n_rejected=n_rejected,
        n_rhs=cnt["rhs"],
        n_jac=cnt["jac"],
        n_expm=cnt["expm"],
        n_events=integ.n_events,
        n_sigma_passes=integ.n_passes,
        stats={"sigma_unconverged": integ.n_unconverged, "stopped_at": stopped},
    )


def _max_abs(v) -> float:
    """max |v_i| (0 for an empty v); the one-surface case without the reduction's overhead."""
    return abs(float(v[0])) if v.size == 1 else float(np.max(np.abs(v), initial=0.0))


def _s_scale(K, X):
    """Size of the terms that cancel in K x: rounding of s is eps times this."""
    return max(1.0, float(np.max(np.abs(K) @ np.abs(X), initial=0.0)))


class _Recorder:
    def __init__(self, t, x, s, sigma, on):
        self.T, self.X, self.S, self.SG, self.ON = [t], [x.copy()], [s.copy()], [sigma.copy()], [on.copy()]
        self.n = 0

    def add(self, t, x, s, sigma, on):
        self.T.append(t)
        self.X.append(x.copy())
        self.S.append(s.copy())
        self.SG.append(np.array(sigma, dtype=float))
        self.ON.append(on.copy())
        self.n += 1

    def arrays(self):
        return (np.array(self.T), np.array(self.X), np.array(self.S), np.array(self.SG), np.array(self.ON))
