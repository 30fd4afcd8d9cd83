"""Chapter 1, Figures 1.3 and 1.4: Luenberger vs Utkin observer error trajectories
(e2 against e1) for a second-order system.

The thesis gives neither the system nor the observers of these figures ("Let us assume
that there is a 2nd Order system with two state variables", §1.3.1; "Assuming the exact
same system characteristics and equations as the Luenberger Observer", §1.4).  The
choices below are declared assumptions (``ASSUMPTIONS``), standard ones, not tuned to
any picture; the claims are computed from the runs.
"""

from __future__ import annotations

import numpy as np

from ..claims import Recomputed
from ..figures.data import ErrorPortrait, SlidingPortrait
from ..formatting import fmt_modes, fmt_num
from ..observers import luenberger, utkin
from ..tolerances import ENVELOPE_SLACK, MIN_ORDER, SLIDING_ZERO
from ._common import Assumption, ChapterResult, FigureSpec

__all__ = [
    "E0",
    "T_END",
    "luenberger_design",
    "winding",
    "winding_form",
    "spiral_stats",
    "observed_plant_check",
    "utkin_design",
    "utkin_errors",
    "closed_form_reaching_time",
    "sign_changes",
    "explicit_euler",
    "utkin_stats",
    "run",
]


#: the double integrator θ'' = u: position θ = x1 measured, velocity ω = x2 estimated
A = np.array([[0.0, 1.0], [0.0, 0.0]])
B = np.array([[0.0], [1.0]])
C = np.array([[1.0, 0.0]])
ZETA, OMEGA = 1 / np.sqrt(2.0), 1.0  # Luenberger poles: s^2 + 2 ζ ω s + ω^2
LUENBERGER_POLES = [
    complex(-ZETA * OMEGA, OMEGA * np.sqrt(1 - ZETA**2)),
    complex(-ZETA * OMEGA, -OMEGA * np.sqrt(1 - ZETA**2)),
]
UTKIN_POLE, UTKIN_M = -OMEGA, 2.0  # eig(A11 + L1 A21) and the sliding gain of (2.69)
E0 = np.array([1.0, 1.0])  # e(0) = x(0) − x̂(0)
T_END, H = 10.0, 1e-3
RING = 24  # initial errors on the unit circle for "starting at an arbitrary point"
# "the norm decays" up to ENVELOPE_SLACK; the sliding motion converges to (2.74) at order ≥ MIN_ORDER in h
# (both in replication.tolerances, with their reasons)
#: a component "oscillates" when it changes sign at least this often (a spiral or a
#: ringing transient does; a monotone approach changes sign at most once)
OSCILLATION_SIGN_CHANGES = 2

ASSUMPTIONS = [
    Assumption(
        "ch1.plant",
        "The second-order system of Figs. 1.3 and 1.4 is the double integrator x1' = x2, x2' = u "
        "(position x1 measured, y = x1; velocity x2 estimated), i.e. the motion equations (1.4)-(1.5) with D = 0, "
        "J = 1 and the torque as input.",
        "The thesis gives no system. §1.3.1 discusses observers for position and velocity control, and the "
        "double integrator is the standard model of that problem; it has no time scale of its own, so nothing "
        "in it is tuned. e1 is the measured error, as §1.4 requires (e1 reaches zero in finite time).",
    ),
    Assumption(
        "ch1.luenberger_poles",
        "Luenberger poles at s^2 + 2 zeta omega s + omega^2 with zeta = 1/sqrt(2), "
        "omega = 1 rad/s: -0.7071 +- 0.7071i, K = [sqrt(2); 1].",
        "The thesis gives no gain. zeta = 1/sqrt(2) is the textbook (Butterworth) choice for a second-order "
        "observer; for the double integrator omega only rescales time. Any zeta < 1 gives complex poles, which "
        "in two dimensions is exactly what makes the error spiral (claim ch1.fig13_arbitrary_start).",
    ),
    Assumption(
        "ch1.utkin_gains",
        "Utkin observer (2.67)-(2.69) with eig(A11 + L1 A21) = -1 (= -omega, L1 = -1) and M = 2.",
        "Same time scale as the Luenberger observer. M must exceed |A21 xbar1 + A22 ybar| on the reaching "
        "phase; from e(0) = (1, 1) that is at most 1 here (measured along the run), and M = 2 is the round "
        "value with a factor 2 of margin.",
    ),
    Assumption(
        "ch1.e0",
        "Both figures start from e(0) = (1, 1) and run 10 s; the Utkin observer is integrated with "
        "the implicit sliding-mode scheme at h = 1 ms, the Luenberger error exactly on the same grid.",
        "The thesis says only 'starting at an arbitrary point in the error space'; the claim "
        "ch1.fig13_arbitrary_start checks 24 starts on the unit circle as well.",
    ),
]


# ------------------------------------------------------------------ Figure 1.3
def luenberger_design():
    """The Luenberger observer of Fig. 1.3 (assumptions ch1.plant, ch1.luenberger_poles)."""
    return luenberger.design(A, C, B=B, poles=LUENBERGER_POLES)


def winding(e, F) -> dict:
    """Winding of a planar error trajectory: the sign of e × e' (e' = F e) at every sample
    and the total unwrapped angle.

    Parameters
    ----------
    e : ndarray of shape (k, 2)
        The error at the samples.
    F : ndarray of shape (2, 2)
        The error matrix.

    Returns
    -------
    dict
        ``monotone`` (e × e' keeps one sign), ``sense`` (its sign) and ``angle`` (the total angle).
    """
    live = np.linalg.norm(e, axis=1) > 1e-300
    ed = e @ F.T
    cross = e[:, 0] * ed[:, 1] - e[:, 1] * ed[:, 0]
    angle = np.unwrap(np.arctan2(e[:, 1], e[:, 0]))
    monotone = bool(np.all(cross[live] < 0) or np.all(cross[live] > 0))
    return dict(monotone=monotone, sense=float(np.sign(cross[0])), angle=float(angle[-1] - angle[0]))


def winding_form(F) -> tuple[bool, float]:
    """e × F e = eᵀ Q e with Q = [[F21, (F22 − F11)/2], [(F22 − F11)/2, −F12]].

    Q definite means the angle of e' = F e turns in one sense at a rate of at least
    ω_min = min |eig Q| for every e ≠ 0, so the trajectory winds around the origin without
    end (a spiral) from every start; det Q > 0 is (F11 − F22)² + 4 F12 F21 < 0, i.e.
    complex eigenvalues.  Returns (definite, ω_min).

    Parameters
    ----------
    F : ndarray of shape (2, 2)
        The error matrix.

    Returns
    -------
    (bool, float)
        Whether Q is definite, and ω_min.
    """
    Q = np.array([[F[1, 0], (F[1, 1] - F[0, 0]) / 2], [(F[1, 1] - F[0, 0]) / 2, -F[0, 1]]])
    w = np.linalg.eigvalsh(Q)
    return bool(w[0] * w[1] > 0), float(np.min(np.abs(w)))


def spiral_stats(obs, e0, t) -> dict:
    """Fig. 1.3's 'spiral trajectory before reaching the origin', measured.

    Parameters
    ----------
    obs : LuenbergerObserver
        The observer of Fig. 1.3.
    e0 : ndarray of shape (2,)
        The initial error.
    t : ndarray
        The sample times.

    Returns
    -------
    dict
        The error, its winding (:func:`winding`, :func:`winding_form`) and its envelope
        κ(V) exp(α t) ‖e(0)‖.
    """
    e = luenberger.error_trajectory(obs, e0, t)
    F = obs.F
    definite, omega_min = winding_form(F)
    w, V = np.linalg.eig(F)
    alpha, kappa = float(np.max(w.real)), float(np.linalg.cond(V))
    norm = np.linalg.norm(e, axis=1)
    envelope = kappa * np.exp(alpha * t) * norm[0]
    return dict(
        e=e,
        **winding(e, F),
        definite=definite,
        omega_min=omega_min,
        alpha=alpha,
        kappa=kappa,
        n0=float(norm[0]),
        nT=float(norm[-1]),
        enveloped=bool(np.all(norm <= envelope * (1 + ENVELOPE_SLACK))),
        norm_monotone=bool(np.all(np.diff(norm) <= 0)),
        complex_poles=bool(np.all(np.abs(w.imag) > 0)),
    )


def observed_plant_check(obs, t) -> float:
    """The observer on the plant (u = sin t, first-order hold) gives the same error as the
    error equation: max |e_sim − e_exact|.

    Parameters
    ----------
    obs : LuenbergerObserver
        The observer of Fig. 1.3.
    t : ndarray
        The sample times.

    Returns
    -------
    float
        max |e_sim − e_exact| over the samples.
    """
    run = luenberger.simulate(obs, E0 + np.array([0.5, -0.25]), np.array([0.5, -0.25]), t, np.sin(t)[:, None])
    return float(np.max(np.abs(run.e - luenberger.error_trajectory(obs, run.e[0], t))))


# ------------------------------------------------------------------ Figure 1.4
def utkin_design():
    """The Utkin observer of Fig. 1.4 (assumptions ch1.plant, ch1.utkin_gains)."""
    return utkin.design(A, B, C, M=UTKIN_M, poles=[UTKIN_POLE])


def utkin_errors(obs, e0, h: float = H, t_end: float = T_END):
    """Run (2.70)–(2.72) from e(0) and return (sim, e) with e = x − x̂ in the plant's
    coordinates: the mismatch of §2.3.3 is x̂ − x in the coordinates T x, so e = −T⁻¹ X̄.

    Parameters
    ----------
    obs : replication.observers.utkin.UtkinObserver
    e0 : (2,) array_like
    h, t_end : float

    Returns
    -------
    tuple (SlidingResult, ndarray of shape (k, 2))
    """
    X0 = -obs.T @ np.asarray(e0, dtype=float)
    sim = utkin.simulate_error(obs, X0[:1], X0[1:], t_end, h)
    return sim, -sim.x @ np.linalg.inv(obs.T).T


def closed_form_reaching_time(obs, e0) -> float:
    """For the double integrator in Utkin's coordinates (A11 = A12 = A22 = 0, A21 = 1), with
    σ = sgn ȳ(0) fixed: ȳ(t) = ȳ0 + (x̄1(0) − σM) t + L1 σ M t²/2; its first positive root.

    Parameters
    ----------
    obs : replication.observers.utkin.UtkinObserver
    e0 : (2,) array_like

    Returns
    -------
    float
    """
    X0 = -obs.T @ np.asarray(e0, dtype=float)
    x10, y0 = X0
    sg = np.sign(y0)
    coeffs = [obs.L1[0, 0] * sg * obs.M / 2, x10 - sg * obs.M, y0]
    roots = np.roots(coeffs)
    return float(min(r.real for r in roots if abs(r.imag) < 1e-12 and r.real > 0))


def sign_changes(x, floor: float = SLIDING_ZERO) -> int:
    """How often a sampled signal changes sign; samples with |x| <= floor (rounding of an
    exact zero, e.g. e1 on the sliding surface) are skipped.

    Parameters
    ----------
    x : ndarray
        The samples.
    floor : float
        Magnitudes at most this count as zero (``tolerances.SLIDING_ZERO``).

    Returns
    -------
    int
    """
    s = np.sign(x[np.abs(x) > floor])
    return int(np.count_nonzero(s[1:] != s[:-1]))


def explicit_euler(obs, e0, h: float = H, t_end: float = T_END):
    """The error equation with forward Euler and sgn(0) = 0: how a fixed-step simulation
    (the usual Simulink setting) sees the switching.

    Parameters
    ----------
    obs : replication.observers.utkin.UtkinObserver
    e0 : (2,) array_like
    h, t_end : float

    Returns
    -------
    tuple (t, e) of ndarray
    """
    X = -obs.T @ np.asarray(e0, dtype=float)
    steps = int(round(t_end / h))
    out = np.empty((steps + 1, 2))
    out[0] = X
    Ab, Gm, K = obs.Abar, obs.Gamma, obs.K  # properties: build once
    for j in range(steps):
        X = X + h * (Ab @ X + Gm @ np.sign(K @ X))
        out[j + 1] = X
    return np.arange(steps + 1) * h, -out @ np.linalg.inv(obs.T).T


def utkin_stats(obs, e0) -> dict:
    """Fig. 1.4's statements, measured: reaching, e1 ≡ 0 after, e2 at the rate of (2.74).

    Parameters
    ----------
    obs : UtkinObserver
        The observer of Fig. 1.4.
    e0 : ndarray of shape (2,)
        The initial error.

    Returns
    -------
    dict
        The run, the reaching time (simulated and in closed form), the drift before it, the order of
        convergence to (2.74) and the explicit-Euler comparison.
    """
    sim, e = utkin_errors(obs, e0)
    ts = sim.reaching_times[0]
    after = sim.t > ts
    drift = np.abs(sim.x[:, :1] @ obs.A21.T + sim.x[:, 1:] @ obs.A22.T)[sim.t < ts]
    lam = float(obs.sliding_matrix[0, 0])
    order, dev = _decay_order(obs, e0, ts, lam)
    te, ee = explicit_euler(obs, e0)
    late = te > ts + 0.1
    return dict(
        sim=sim,
        e=e,
        ts=ts,
        ts_closed=closed_form_reaching_time(obs, e0),
        e1_after=float(np.max(np.abs(e[after, 0]))),
        drift=float(np.max(drift, initial=0.0)),
        lam=lam,
        decay_dev=dev,
        decay_order=order,
        e2_min_after=float(np.min(np.abs(e[after, 1]))),
        e2_monotone=bool(np.all(np.diff(np.abs(e[after, 1])) < 0)),
        nT=float(np.linalg.norm(e[-1])),
        changes=(sign_changes(e[:, 0]), sign_changes(e[:, 1])),
        euler_t=te,
        euler_e=ee,
        euler_changes=sign_changes(ee[late, 0]),
        euler_amp=float(np.max(np.abs(ee[late, 0]))),
    )


def _decay_order(obs, e0, ts, lam) -> tuple[float, float]:
    """e2(t) against e2(t0) exp(λ (t − t0)), t0 = t_s + 2h, at steps h and h/2: observed order and
    the deviation at h (relative to max |e2|)."""
    devs = []
    for h in (H, H / 2):
        sim, e = utkin_errors(obs, e0, h)
        on = sim.t >= sim.reaching_times[0] + 2 * h
        t0, e2 = sim.t[on][0], e[on, 1]
        devs.append(float(np.max(np.abs(e2 - e2[0] * np.exp(lam * (sim.t[on] - t0)))) / np.max(np.abs(e2))))
    order = float(np.log2(devs[0] / devs[1])) if devs[1] > 0 else float("inf")
    return order, devs[0]


# ------------------------------------------------------------------ claims
def _fig13_claims(obs, t) -> tuple[dict, ErrorPortrait]:
    st = spiral_stats(obs, E0, t)
    sim_dev = observed_plant_check(obs, t)
    turns = abs(st["angle"]) / (2 * np.pi)
    sense = "clockwise" if st["sense"] < 0 else "counter-clockwise"
    ring = [spiral_stats(obs, np.array([np.cos(a), np.sin(a)]), t) for a in 2 * np.pi * np.arange(RING) / RING]
    same = all(r["monotone"] and r["sense"] == st["sense"] and r["enveloped"] and r["nT"] < r["n0"] for r in ring)
    rc = {
        "ch1.fig13_spiral": Recomputed(
            st["definite"]
            and st["monotone"]
            and abs(st["angle"]) >= st["omega_min"] * T_END
            and st["enveloped"]
            and st["nT"] < st["n0"],
            display=f"e x e' = e'Qe is {'definite' if st['definite'] else 'indefinite'}, so the angle turns at a rate of "
            f"at least {fmt_num(st['omega_min'], 4)} rad/s without end; e(0) = (1, 1): it winds monotonically "
            f"({sense}) through {fmt_num(abs(st['angle']), 4)} rad "
            f"({fmt_num(turns, 3)} turns) in {T_END:g} s while ||e|| falls from {fmt_num(st['n0'], 4)} to "
            f"{st['nT']:.2e} inside kappa exp({fmt_num(st['alpha'], 4)} t) ||e(0)|| (kappa = {fmt_num(st['kappa'], 4)}); "
            f"||e(t)|| is {'non-increasing' if st['norm_monotone'] else 'not monotone (A - K C is not normal)'}. "
            f"The observer simulated on the plant (u = sin t) reproduces the error equation to {sim_dev:.1e}.",
            depends_on=("ch1.plant", "ch1.luenberger_poles", "ch1.e0"),
        ),
        "ch1.fig13_arbitrary_start": Recomputed(
            same and st["definite"] and st["complex_poles"],
            display=f"{'all' if same else 'not all'} {RING} starts on the unit circle wind monotonically in the same "
            f"sense and decay inside the same envelope; eig(A - K C) = {fmt_modes(obs.achieved_poles)}",
            note=(
                "In two dimensions e' = F e winds monotonically about the origin from every start exactly when F has "
                "non-real eigenvalues (then no real eigenvector exists, so e x F e never vanishes for e != 0); the "
                "spiral is a property of the gain (zeta < 1), not of the start or the plant."
            ),
            depends_on=("ch1.plant", "ch1.luenberger_poles"),
        ),
    }
    return rc, ErrorPortrait(t, st["e"], tuple(r["e"] for r in ring[:: RING // 8]))


def _fig14_claims(obs) -> tuple[dict, SlidingPortrait]:
    st = utkin_stats(obs, E0)
    dep = ("ch1.plant", "ch1.utkin_gains", "ch1.e0")
    ts = st["ts"]
    rc = {
        "ch1.fig14_e1_finite_time": Recomputed(
            bool(np.isfinite(ts) and ts < T_END and st["e1_after"] <= SLIDING_ZERO and st["drift"] < obs.M),
            display=f"t_s = {fmt_num(ts, 8)} s (closed form for this plant: {fmt_num(st['ts_closed'], 8)} s); "
            f"max |e1| after t_s = {st['e1_after']:.1e}; reaching condition max |A21 xbar1 + A22 ybar| = "
            f"{fmt_num(st['drift'], 4)} {'<' if st['drift'] < obs.M else '>='} M = {fmt_num(obs.M)} before t_s",
            depends_on=dep,
        ),
        "ch1.fig14_e2_asymptotic": Recomputed(
            bool(st["decay_order"] >= MIN_ORDER and st["e2_min_after"] > 0 and st["e2_monotone"]),
            display=f"after t_s, e2(t) = e2(t0) exp({fmt_num(st['lam'])} (t - t0)) (eig(A11 + L1 A21), (2.74)) to "
            f"{st['decay_dev']:.1e} relative at h = {H:g} s, converging at order {st['decay_order']:.2f} in h; "
            f"|e2| decreases strictly and is still {st['e2_min_after']:.2e} at t = {T_END:g} s (no finite-time zero)",
            depends_on=dep,
        ),
        "ch1.fig14_origin": Recomputed(
            bool(st["e2_monotone"] and st["e1_after"] <= SLIDING_ZERO and st["nT"] < np.linalg.norm(E0)),
            display=f"||e(t)|| = |e2(t)| decreases strictly after t_s, ||e({T_END:g} s)|| = {st['nT']:.2e}",
            depends_on=dep,
        ),
        "ch1.fig14_oscillatory": Recomputed(
            bool(max(st["changes"]) >= OSCILLATION_SIGN_CHANGES),
            display=f"sign changes over the run: e1 {st['changes'][0]}, e2 {st['changes'][1]} (an oscillation needs "
            f">= {OSCILLATION_SIGN_CHANGES}); explicit Euler at the same step: e1 changes sign "
            f"{st['euler_changes']} times after t_s + 0.1 s, amplitude {st['euler_amp']:.1e}",
            note=(
                "For any second-order plant with one measured state the sliding motion (2.74) is scalar, "
                "e2' = lambda e2, so it cannot oscillate, and under the reaching condition |e1| decreases strictly to "
                "0; here e1 reaches 0 without crossing and e2 crosses zero once during reaching. An oscillatory "
                "look can come from the discrete-time implementation: forward Euler at the same step chatters about "
                "e1 = 0 (counts in the recomputed column). Which one the thesis plotted is not known (no system, "
                "gains or solver are given)."
            ),
            depends_on=dep,
        ),
    }
    return rc, SlidingPortrait(st["sim"].t, st["e"], ts, st["euler_t"], st["euler_e"])


def run() -> ChapterResult:
    """Figures 1.3 and 1.4 regenerated and their described behaviour checked.

    Returns
    -------
    ChapterResult
        Chapter ``"ch1"``; ``data["fig1_3"]`` (an ``ErrorPortrait``) and ``data["fig1_4"]`` (a
        ``SlidingPortrait``) hold what the figures draw (:mod:`replication.figures.data`).
    """
    t = np.linspace(0.0, T_END, int(round(T_END / H)) + 1)
    lu, ut = luenberger_design(), utkin_design()
    rc13, d13 = _fig13_claims(lu, t)
    rc14, d14 = _fig14_claims(ut)
    figures = [
        FigureSpec(
            "fig1_3",
            "Figure 1.3 regenerated: Luenberger observer error trajectory e2 against e1 for the double "
            "integrator (poles -0.7071 +- 0.7071i) from e(0) = (1, 1), with further starts on the unit circle "
            "(thin), and e1(t), e2(t).",
            ("ch1.fig13_spiral", "ch1.fig13_arbitrary_start"),
            ("ch1.plant", "ch1.luenberger_poles", "ch1.e0"),
        ),
        FigureSpec(
            "fig1_4",
            "Figure 1.4 regenerated: Utkin observer error trajectory e2 against e1 for the same plant "
            "(eig(A11 + L1 A21) = -1, M = 2) from e(0) = (1, 1): e1 reaches 0 at t_s (dot) and stays, e2 then "
            "decays as exp(-(t - t_s)); the last panel shows e1 near t_s for the implicit scheme and for forward "
            "Euler at the same step (chattering).",
            ("ch1.fig14_e1_finite_time", "ch1.fig14_e2_asymptotic", "ch1.fig14_origin", "ch1.fig14_oscillatory"),
            ("ch1.plant", "ch1.utkin_gains", "ch1.e0"),
        ),
    ]
    findings = [
        "**Figure 1.4 cannot be oscillatory in sliding.** With two states and one measurement, Utkin's sliding motion "
        "(2.74) is one scalar exponential: after t_s the error decays monotonically along e1 = 0 for every plant and "
        "gain. Oscillation can only come from the reaching phase or from a fixed-step simulation that chatters "
        "(claim `ch1.fig14_oscillatory`).",
    ]
    return ChapterResult(
        "ch1",
        "Chapter 1: Luenberger and sliding-mode error trajectories (Figs. 1.3, 1.4)",
        {**rc13, **rc14},
        ASSUMPTIONS,
        figures,
        findings,
        data=dict(fig1_3=d13, fig1_4=d14, luenberger=lu, utkin=ut),
    )
