"""The text of Appendix C: findings beyond the thesis and the figure specifications."""

from __future__ import annotations

import numpy as np

from ...formatting import fmt_num
from ...tolerances import SLIDING_ZERO
from .._common import FigureSpec
from .data import EULER_STEPS, H_CHECK, H_STEP, OMEGA, OMEGAS_MORE, STEP_AGREEMENT, WINDOW_BW
from .measurements import grid_values, switch_indices
from .recomputed import below

__all__ = ["findings", "figures"]


def findings(ideal, ideal2, ts, ts_closed, act, act2, all_stats, eul) -> list[str]:
    """The findings beyond the thesis: step independence, discretization chatter, bandwidth, text not counted.

    Parameters
    ----------
    ideal, ideal2 : SlidingResult
    ts, ts_closed : float
    act, act2 : SlidingResult
        The actuator loop with the two steps.
    all_stats : dict
    eul : dict

    Returns
    -------
    list of str
    """
    g1, g2 = grid_values(ideal, H_STEP), grid_values(ideal2, H_STEP)
    dx = max(abs(g1[key] - g2[key]) for key in g1.keys() & g2.keys())
    sw1, sw2 = switch_indices(act), switch_indices(act2)
    same = len(sw1) == len(sw2)
    dsw = float(np.max(np.abs(act.t[sw1] - act2.t[sw2]))) if same else float("nan")
    oms = sorted(all_stats)
    return [
        f"**Step size does not matter.** Ideal loop: t_s = {fmt_num(ts, 10)} s with h = {H_STEP:g} and "
        f"{fmt_num(ideal2.reaching_times[0], 10)} s with h = {H_CHECK:g}; the closed form of the reaching arc gives "
        f"{fmt_num(ts_closed, 10)} s; x agrees to {below(dx, SLIDING_ZERO)} on the common grid. Actuator loop "
        f"(omega = {OMEGA:g}): {len(sw1)} and {len(sw2)} switching instants, equal to {below(dsw, STEP_AGREEMENT)} s.",
        "**Discretization chatter (the appendix' second cause).** A sampled relay (forward Euler) of the ideal loop "
        + "; ".join(
            f"h = {h:g} s: band max|s| = {fmt_num(s['band'], 3)}, {fmt_num(s['switch_rate'], 4)} switches/s"
            for h, s in sorted(eul.items(), reverse=True)
        )
        + ": the band shrinks and the switch rate grows in proportion to 1/h, whereas the implicit scheme keeps s = 0 "
        "exactly. The 'black area' of Fig. C.2 is this switching at the sampling rate.",
        f"**Chattering against bandwidth** (on [{WINDOW_BW[0]:g}, {WINDOW_BW[1]:g}] s). "
        + "; ".join(
            f"omega = {w:g}: {fmt_num(all_stats[w]['frequency'], 4)} Hz = {fmt_num(2 * np.pi * all_stats[w]['frequency'] / w, 3)} "
            f"omega/(2pi), max|s| = {fmt_num(all_stats[w]['amplitude'], 3)}, RMS {fmt_num(all_stats[w]['rms'], 3)}"
            for w in oms
        )
        + ". The frequency grows in proportion to omega and the amplitude falls like 1/omega: a faster actuator reduces "
        "chattering but never removes it.",
        "**Text not counted as claims.** §C.1.1 prints the parameter bounds as 'a^-1 <= a <= a^+' and '0 < b^-1 <= b' "
        "(read: a^-, b^-); §C.1.3 says Fig. C.4 shows 'system (C.15)' under control (C.5), but (C.15) is the equivalent "
        "control, the system is (C.1); (C.10) bounds |a x| by a^+ x_d^+, which needs |x| <= x_d^+ (here x stays in "
        "[0, 1] before reaching and equals x_d after).",
    ]


def figures() -> list[FigureSpec]:
    """Figs C.2 and C.4: captions, the claims each shows, the assumptions it rests on.

    Returns
    -------
    list of FigureSpec
    """
    return [
        FigureSpec(
            "figC_2",
            "Figure C.2 regenerated: ideal sliding mode, w = u. (a) x(t) and x_d(t) = sin t; (b) the relay "
            f"control of a sampled implementation (forward Euler, h = {EULER_STEPS[0]:g} s), which switches at the "
            "sampling rate (the black area), with the equivalent control w_eq = g (C.15) of the Filippov solution "
            "dashed; (c) s(t), zero after t_s.",
            ("appc.reaching_time", "appc.exact_tracking", "appc.weq_in_band", "appc.figC2_switching"),
            ("appc.horizon", "appc.step", "appc.euler"),
        ),
        FigureSpec(
            "figC_4",
            f"Figure C.4 regenerated: the same loop with the actuator (C.2), omega = {OMEGA:g}. (a) x(t) and "
            "x_d(t); (b) control u(t) (solid) and actuator output w(t) (dotted) on [0, 2] s; (c) s(t); (d) s(t) on "
            f"[3, 3.5] s for omega = {', '.join(f'{w:g}' for w in (OMEGA,) + OMEGAS_MORE)}.",
            (
                "appc.figC4_oscillation",
                "appc.figC4_finite_freq",
                "appc.figC4_w_lags",
                "appc.bandwidth_frequency",
                "appc.bandwidth_oscillations_remain",
            ),
            ("appc.horizon", "appc.step", "appc.actuator_ic", "appc.omegas"),
        ),
    ]
