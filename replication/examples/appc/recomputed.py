"""The claims of Appendix C recomputed: the constants of §C.1.2, the Lyapunov argument along the
trajectory, the reaching time, the equivalent control, discretization and actuator chattering."""

from __future__ import annotations

import numpy as np
import sympy as sp

from ... import claims
from ...claims import Recomputed
from ...formatting import fmt_num
from ...simulate.sliding import SlidingResult
from ...tolerances import GRID_ROUNDING, SLIDING_ZERO
from .data import (
    A_PLANT,
    B_PLANT,
    CHATTER_FLOOR,
    FOLLOW_MAJORITY,
    H_CHECK,
    H_STEP,
    M_GAIN,
    MIN_CYCLES,
    OMEGA,
    ORDER_OF_MAGNITUDE,
    REFINEMENT_SHARE,
    SETTLING_BAND,
    STEP_AGREEMENT,
    WEQ_AVG_TOL,
    WINDOW_BW,
    X0,
)
from .derivations import derivation_checks, exact_bounds
from .loops import disturbance, g_function
from .reaching import reaching_arc

__all__ = [
    "below",
    "constants",
    "bound_claims",
    "lyapunov_claims",
    "reaching_claims",
    "weq_claims",
    "euler_claims",
    "actuator_claims",
    "bandwidth_claims",
    "derivation_claims",
]


def below(value: float, limit: float) -> str:
    """'< limit' when a rounding-level value is below it (keeps the report stable across BLAS
    builds), else the value to two digits.

    Parameters
    ----------
    value, limit : float

    Returns
    -------
    str
    """
    return f"< {limit:g}" if value < limit else fmt_num(value, 2)


def _printed(cid: str) -> float:
    """The printed number of a claim, read from the registry (transcribed once, in appc.toml)."""
    return float(next(c.printed for c in claims.load("appc") if c.id == cid))


def constants() -> dict:
    """g⁺ (C.10), α (from M ≥ g⁺ + α/√(2b⁻)), V(0) (C.6), the bound 2V^{1/2}(0)/α, exactly where possible.

    Returns
    -------
    dict
        ``ex`` (:func:`~.derivations.exact_bounds`), ``g_plus``, ``alpha``, ``v0``, ``bound`` (sympy numbers).
    """
    ex = exact_bounds()
    a_plus, b_minus = sp.nsimplify(A_PLANT), sp.nsimplify(B_PLANT)
    g_plus = (ex["vd_plus"] + a_plus * ex["xd_plus"] + ex["d_sup"]) / b_minus
    alpha = (sp.nsimplify(M_GAIN) - g_plus) * sp.sqrt(2 * b_minus)
    v0 = sp.Rational(1, 2) * (0 - sp.nsimplify(X0)) ** 2 / sp.nsimplify(B_PLANT)  # s(0) = sin 0 - x(0)
    bound = 2 * sp.sqrt(v0) / alpha
    return dict(ex=ex, g_plus=sp.nsimplify(g_plus), alpha=sp.nsimplify(alpha), v0=v0, bound=sp.nsimplify(bound))


def bound_claims(k: dict) -> dict[str, Recomputed]:
    """The printed bounds of §C.1.2 (d⁺, x_d⁺, v_d⁺, ε, g⁺, α), exactly.

    Parameters
    ----------
    k : dict
        :func:`constants`.

    Returns
    -------
    dict of str to Recomputed
    """
    ex = k["ex"]
    num = lambda v, **kw: Recomputed(float(v), exact=sp.Matrix([[v]]), **kw)
    return {
        "appc.d_bound": Recomputed(
            bool(ex["identity"] and ex["d_sup"] <= sp.Rational(1, 2)),
            display=f"sup|d| = {ex['d_sup']} exactly (min d = {ex['d_min']} where sin 10t = "
            f"{ex['v_min']}, max d = {ex['d_max']} where sin 10t = {ex['v_max']})",
        ),
        "appc.xd_plus": num(ex["xd_plus"]),
        "appc.vd_plus": num(ex["vd_plus"]),
        "appc.epsilon": Recomputed(1.0 / OMEGA, exact=sp.Matrix([[1 / sp.nsimplify(OMEGA)]])),
        "appc.g_plus": num(
            k["g_plus"],
            display=f"(v_d+ + a+ x_d+ + d+)/b- = ({ex['vd_plus']} + {sp.nsimplify(A_PLANT)}*"
            f"{ex['xd_plus']} + {ex['d_sup']})/{sp.nsimplify(B_PLANT)} = {k['g_plus']}",
        ),
        "appc.alpha": Recomputed(
            float(k["alpha"]),
            display=f"alpha = (M - g+) sqrt(2 b-) = {k['alpha']} = "
            f"{fmt_num(float(k['alpha']))} (largest alpha allowed)",
        ),
    }


def lyapunov_claims(k: dict, ideal: SlidingResult, ts: float, sup_weq: float) -> dict[str, Recomputed]:
    """(C.10)-(C.12) and the reaching-time bound, checked along the computed trajectory.

    Parameters
    ----------
    k : dict
        :func:`constants`.
    ideal : SlidingResult
        The ideal loop.
    ts : float
        Its reaching time.
    sup_weq : float
        sup |w_eq| (:func:`~.measurements.sup_abs_weq`).

    Returns
    -------
    dict of str to Recomputed
    """
    alpha, g_plus, bound = float(k["alpha"]), float(k["g_plus"]), float(k["bound"])
    g_traj = np.abs(g_function(ideal.x[:, 0], ideal.t))
    before = ideal.t < ts
    s = ideal.s[before, 0]
    sdot = np.cos(ideal.t[before]) - (
        A_PLANT * ideal.x[before, 0] + disturbance(ideal.t[before]) + B_PLANT * M_GAIN * np.sign(s)
    )
    V, Vdot = s**2 / (2 * B_PLANT), s * sdot / B_PLANT
    margin = float(np.max(Vdot + alpha * np.sqrt(V)))
    sdot_lo, sdot_hi = float(np.min(sdot)), float(np.max(sdot))
    ratio = ts / bound
    return {
        "appc.g_bound": Recomputed(
            bool(g_traj.max() <= g_plus and sup_weq <= g_plus),
            display=f"max |g| along the computed trajectory = {fmt_num(g_traj.max())}; on the "
            f"surface sup |g| = {fmt_num(sup_weq)}; g+ = {fmt_num(g_plus)}; "
            f"|x| <= {fmt_num(np.abs(ideal.x[:, 0]).max())} = x_d+ throughout",
        ),
        "appc.C11_along": Recomputed(
            bool(margin <= 0),
            display=f"max over the reaching phase of V' + alpha V^(1/2) = {fmt_num(margin)} (alpha = {fmt_num(alpha)})",
        ),
        "appc.tsm_sign": Recomputed(
            bool(ts >= bound),
            display=f"t_sm = {fmt_num(ts)} s vs 2 V^(1/2)(0)/alpha = {fmt_num(bound)} s (V(0) = {k['v0']})",
            counterexample=None
            if ts >= bound
            else f"the example itself: x(0) = {X0:g} reaches s = 0 at t = {fmt_num(ts)} s < "
            f"2 V^(1/2)(0)/alpha = {fmt_num(bound)} s",
            note="Integrating (C.11) gives V^(1/2)(t) <= V^(1/2)(0) - alpha t/2: an upper bound, as "
            "the next sentence ('a conservative estimate of the maximum time') says.",
            correction="t_sm <= (2/alpha) V^(1/2)(0)",
        ),
        "appc.tsm_conservative": Recomputed(
            bool(ts <= bound and ratio < ORDER_OF_MAGNITUDE),
            display=f"t_s = {fmt_num(ts)} s <= bound {fmt_num(bound)} s (ratio {fmt_num(ratio, 3)})",
        ),
        "appc.slow_convergence": Recomputed(
            bool(ratio >= ORDER_OF_MAGNITUDE),
            display=f"guaranteed reaching time {fmt_num(bound)} s; actual {fmt_num(ts)} s "
            f"({fmt_num(bound / ts, 3)} times faster)",
            note="Only the guarantee is slow; the motion is fast.",
            evidence=f"alpha = {k['alpha']} gives 2 V^(1/2)(0)/alpha "
            f"= {fmt_num(bound)} s, but along the trajectory |g| stays well below g+ (at most "
            f"{fmt_num(float(np.max(g_traj[before])), 3)} before reaching), so s' = b(g - w) "
            f"= g + M stays between {fmt_num(sdot_lo, 3)} and {fmt_num(sdot_hi, 3)} and "
            f"s = 0 is reached at {fmt_num(ts, 4)} s. Read as a statement on the bound it "
            "holds; read as a statement on the motion it does not.",
        ),
    }


def reaching_claims(
    ideal: SlidingResult, ideal2: SlidingResult, ts: float, ts_closed: float, sens: dict[str, float]
) -> dict[str, Recomputed]:
    """The reaching time of Fig. C.2 and exact tracking after it.

    Parameters
    ----------
    ideal, ideal2 : SlidingResult
        The ideal loop with the two steps.
    ts, ts_closed : float
        Reaching time simulated and in closed form.
    sens : dict of str to float
        :func:`~.reaching.reaching_sensitivity`.

    Returns
    -------
    dict of str to Recomputed
    """
    printed = _printed("appc.reaching_time")
    lo, hi = min(sens, key=sens.get), max(sens, key=sens.get)
    key = "s(t_s) = 0 on the reaching arc (closed form of (C.1) with w = -M)"
    s_after = max(float(np.max(np.abs(sim.s[sim.t > ts, 0]))) for sim in (ideal, ideal2))
    return {
        "appc.reaching_time": Recomputed(
            ts,
            display=f"t_s = {fmt_num(ts)} s (closed form {fmt_num(ts_closed)} s; h = {H_CHECK:g}: "
            f"{fmt_num(ideal2.reaching_times[0])} s)",
            residual_printed={key: float(abs(reaching_arc(printed)))},
            residual_recomputed={key: float(abs(reaching_arc(ts_closed)))},
            checked_by=(
                f"the closed form of (C.1) with w = -M on the reaching arc: t_s = {fmt_num(ts_closed)} s, "
                f"s(0.45 s) = {fmt_num(float(reaching_arc(printed)), 3)}",
                f"the sliding-mode integrator (exact linear part, implicit sign) with h = {H_STEP:g} and "
                f"{H_CHECK:g}: t_s = {fmt_num(ts)} s and {fmt_num(ideal2.reaching_times[0])} s",
            ),
            note="Every input of t_s is printed and no choice is left; three computations agree, and at the printed "
            "0.45 s the reaching arc has already crossed s = 0.",
            evidence=(
                "Every input of this number is printed (a, b, d, x_d, M, x(0)) and no choice "
                "is left: before reaching, w = -M and (C.1) is a linear ODE whose solution is computed in closed form "
                "and by the sliding-mode integrator with two steps; all give the same t_s. At the printed 0.45 s the "
                "reaching arc has already crossed s = 0. The example is taken from [6] (§C.1.1), whose figure may rest on "
                "other data. Moving any one printed "
                f"datum by one unit of its last digit ({len(sens)} changes) gives t_s from {fmt_num(sens[lo], 3)} s "
                f"({lo}) to {fmt_num(sens[hi], 3)} s ({hi}), never 0.45 s. A similar delay appears in Fig. C.4 "
                "(claim appc.figC4_onset)."
            ),
        ),
        "appc.exact_tracking": Recomputed(
            bool(np.isfinite(ts) and s_after <= SLIDING_ZERO),
            display=f"max |x - x_d| after t_s: {below(s_after, SLIDING_ZERO)} (h = {H_STEP:g} and {H_CHECK:g})",
        ),
    }


def weq_claims(ideal: SlidingResult, ideal2: SlidingResult, ts: float, sup_weq: float, t_sup: float) -> dict:
    """The equivalent control (C.15): the step average of Mσ, and sup |w_eq| < M.

    Parameters
    ----------
    ideal, ideal2 : SlidingResult
    ts : float
    sup_weq, t_sup : float
        sup |w_eq| and where it is attained.

    Returns
    -------
    dict of str to Recomputed
    """

    def avg_err(sim, h):
        i = np.nonzero((sim.t > ts + h) & (np.abs(np.diff(sim.t, prepend=0.0) - h) < GRID_ROUNDING * h))[0]
        mid = sim.t[i] - h / 2
        return float(np.max(np.abs(M_GAIN * sim.sigma[i, 0] - g_function(np.sin(mid), mid))))

    e1, e2 = avg_err(ideal, H_STEP), avg_err(ideal2, H_CHECK)
    return {
        "appc.weq_average": Recomputed(
            bool(e1 <= WEQ_AVG_TOL and e2 < e1),
            display=f"max |M sigma_k - w_eq(midpoint of step k)| while sliding: {e1:.2e} "
            f"(h = {H_STEP:g}), {e2:.2e} (h = {H_CHECK:g}): ratio {fmt_num(e1 / e2, 3)}, "
            "O(h^2)",
        ),
        "appc.weq_in_band": Recomputed(
            bool(sup_weq < M_GAIN),
            display=f"sup_t |w_eq(t)| = {fmt_num(sup_weq)} (at t = {fmt_num(t_sup, 4)} mod 2pi) "
            f"< M = {M_GAIN:g}: the equivalent control lies inside the switching band, "
            "so sliding persists for all t",
        ),
    }


def euler_claims(eul: dict) -> dict[str, Recomputed]:
    """Discretization chatter of the sampled relay under step refinement.

    Parameters
    ----------
    eul : dict
        step -> :func:`~.measurements.euler_stats`.

    Returns
    -------
    dict of str to Recomputed
    """
    (h1, s1), (h2, s2) = sorted(eul.items(), reverse=True)
    rate_gain, band_gain = s2["switch_rate"] / s1["switch_rate"], s1["band"] / s2["band"]
    factor = h1 / h2
    shown = (
        f"forward Euler: h = {h1:g}: {fmt_num(s1['switch_rate'], 4)} switches/s, band max|s| = "
        f"{fmt_num(s1['band'], 3)}; h = {h2:g}: {fmt_num(s2['switch_rate'], 4)} switches/s, band "
        f"{fmt_num(s2['band'], 3)}"
    )
    return {
        "appc.figC2_switching": Recomputed(
            bool(rate_gain >= REFINEMENT_SHARE * factor),
            display=f"{shown}: the switch rate grows like 1/h (x{fmt_num(rate_gain, 3)} for h "
            f"/ {factor:g}), i.e. without bound as h -> 0",
        ),
        "appc.discretization_chatter": Recomputed(
            bool(s2["band"] > CHATTER_FLOOR and band_gain >= REFINEMENT_SHARE * factor),
            display=f"{shown}: s chatters in a band O(h) (x1/{fmt_num(band_gain, 3)} for h / {factor:g}); the implicit "
            f"scheme holds s = 0 to below {SLIDING_ZERO:g}",
        ),
    }


def actuator_claims(
    sim: SlidingResult, stats: dict, stats_fine: dict, lag: dict, onsets: dict
) -> dict[str, Recomputed]:
    """Fig. C.4: onset, oscillation, no sliding, finite frequency, the lag of w behind u.

    Parameters
    ----------
    sim : SlidingResult
        The actuator loop.
    stats, stats_fine : dict
        :func:`~.measurements.switching_stats` with the two steps.
    lag : dict
        :func:`~.measurements.actuator_lags`.
    onsets : dict
        w(0) -> first arrival.

    Returns
    -------
    dict of str to Recomputed
    """
    t1 = sim.reaching_times[0]
    same_freq = (
        stats_fine["n_switches"] == stats["n_switches"]
        and abs(stats_fine["frequency"] - stats["frequency"]) <= STEP_AGREEMENT * stats["frequency"]
    )
    after = stats["switch_times"][stats["switch_times"] >= 0.5]
    cycles = (len(after) - 1) / 2
    return {
        "appc.figC4_onset": Recomputed(
            t1,
            display=f"first x = x_d at t = {fmt_num(t1, 4)} s (actuator at rest); {fmt_num(onsets[-M_GAIN], 4)} s "
            f"(w(0) = -M) to {fmt_num(onsets[M_GAIN], 4)} s (w(0) = +M)",
            depends_on=("appc.actuator_ic",),
            note="The onset depends on the actuator's initial state, which the thesis does not give.",
            evidence=(
                "The onset depends on the actuator's initial state, which the thesis does not give: from rest it is "
                f"{fmt_num(t1, 3)} s; with the actuator settled at w(0) = -M (the first command) it equals the ideal "
                f"t_s = {fmt_num(onsets[-M_GAIN], 3)} s; with w(0) = +M (the actuator pushing the wrong way at t = 0) "
                f"it is {fmt_num(onsets[M_GAIN], 3)} s, inside the printed digit's tolerance (0.45 to 0.55 s). Like "
                "the 0.45 s of Fig. C.2, the printed value is later than the computed one."
            ),
        ),
        "appc.figC4_oscillation": Recomputed(
            bool(cycles >= MIN_CYCLES and stats["amplitude"] > CHATTER_FLOOR),
            display=f"after 0.5 s s = x_d - x changes sign {len(after)} times "
            f"({fmt_num(cycles, 3)} periods) with max |s| = "
            f"{fmt_num(stats['amplitude'], 3)} on the window",
        ),
        "appc.no_sliding_actuator": Recomputed(
            bool(stats["interior"] == 0 and stats["amplitude"] > CHATTER_FLOOR),
            display=f"no step with an interior selection of Sgn(s) ({stats['interior']} "
            "sliding steps): s = 0 only at isolated switching instants",
        ),
        "appc.figC4_finite_freq": Recomputed(
            bool(0 < stats["frequency"] < np.inf and stats["half_period_min"] > 0 and same_freq),
            display=f"omega = {OMEGA:g}: {fmt_num(stats['frequency'], 4)} Hz (half-periods "
            f"{fmt_num(stats['half_period_min'], 3)} to {fmt_num(stats['half_period_max'], 3)} s); the same "
            f"{stats['n_switches']} switches with h = {H_CHECK:g} ({'same' if same_freq else 'DIFFERENT'} frequency): "
            "a property of the loop, not of the step (unlike discretization chatter)",
        ),
        "appc.figC4_w_lags": Recomputed(
            bool(lag["lag"] > 0 and lag["settled"] < FOLLOW_MAJORITY * lag["switches"]),
            display=f"w lags u by {fmt_num(1e3 * lag['lag'], 3)} ms (cross-correlation; mean half-period "
            f"{fmt_num(1e3 * lag['half_period'], 3)} ms); w had settled within {SETTLING_BAND:.0%} of the step "
            f"before only {lag['settled']} of {lag['switches']} switches; RMS(w)/RMS(u) = "
            f"{fmt_num(lag['rms_ratio'], 3)}",
        ),
    }


def bandwidth_claims(all_stats: dict) -> dict[str, Recomputed]:
    """The bandwidth statement: frequency grows with ω, the oscillation stays.

    Parameters
    ----------
    all_stats : dict
        ω -> :func:`~.measurements.switching_stats`.

    Returns
    -------
    dict of str to Recomputed
    """
    oms = sorted(all_stats)
    f = [all_stats[w]["frequency"] for w in oms]
    amp = [all_stats[w]["amplitude"] for w in oms]
    table = f"on [{WINDOW_BW[0]:g}, {WINDOW_BW[1]:g}] s: " + "; ".join(
        f"omega = {w:g}: {fmt_num(all_stats[w]['frequency'], 4)} Hz, max|s| = {fmt_num(all_stats[w]['amplitude'], 3)}"
        for w in oms
    )
    return {
        "appc.bandwidth_frequency": Recomputed(bool(np.all(np.diff(f) > 0)), display=table),
        "appc.bandwidth_oscillations_remain": Recomputed(
            bool(min(amp) > CHATTER_FLOOR and all(all_stats[w]["interior"] == 0 for w in oms)),
            display=f"{table}; omega max|s| = {', '.join(fmt_num(w * a, 3) for w, a in zip(oms, amp))}: the amplitude "
            "shrinks like 1/omega but stays finite",
        ),
    }


def derivation_claims(k: dict) -> dict[str, Recomputed]:
    """Every sympy derivation check as a claim, with its note and correction.

    Parameters
    ----------
    k : dict
        :func:`constants`.

    Returns
    -------
    dict of str to Recomputed
    """
    chk = derivation_checks(float(k["alpha"]), float(k["v0"]))
    notes = {
        "appc.plant_unstable": (
            "With a < 0 the free motion decays; the example has a = 0.5 > 0 and is unstable.",
            "Note that with a > 0, the example plant (C.1) is unstable.",
        ),
        "appc.C3": (
            "The printed right side is first order; (C.2) is second order. (The text is an extraction; the square "
            "may have lost its bracket there.)",
            "w(t) = 1/(eps p + 1)^2 u(t)",
        ),
        "appc.C12": (
            "Read literally, V^(1/2)(0)^2 = V(0) and (C.12) is linear in t, which does not solve "
            "V' = -alpha V^(1/2) (a bracket is missing).",
            "V(t) = (V^(1/2)(0) - (alpha/2) t)^2 for 0 <= t <= (2/alpha) V^(1/2)(0), and V = 0 after",
        ),
    }
    out = {}
    for cid, c in chk.items():
        note, corr = notes.get(cid, (None, None))
        out[cid] = Recomputed(c.holds, display=c.detail, counterexample=c.counterexample, note=note, correction=corr)
    return out
