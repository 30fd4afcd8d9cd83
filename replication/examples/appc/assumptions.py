"""The assumptions of Appendix C's simulations."""

from __future__ import annotations

from .._common import Assumption
from .data import EULER_STEPS, H_CHECK, H_STEP, OMEGA, OMEGAS_MORE, T_BW, T_END, WINDOW, WINDOW_BW

__all__ = ["ASSUMPTIONS"]
ASSUMPTIONS = [
    Assumption(
        "appc.horizon",
        f"Figures C.2 and C.4 are simulated over [0, {T_END:g}] s.",
        "The thesis gives no horizon; 10 s covers the reaching phase (< 0.5 s) and more than one period of "
        "x_d = sin t.",
    ),
    Assumption(
        "appc.step",
        f"Implicit sliding-mode integrator with step h = {H_STEP:g} s, checked with h = {H_CHECK:g} s.",
        "The linear part is exact and switching instants are located inside the step, so h only sets the "
        "quadrature of d(t) (period 0.31 s) and the plotting density; the results are compared for both steps.",
    ),
    Assumption(
        "appc.actuator_ic",
        "The actuator (C.2) starts at rest: w(0) = w'(0) = 0.",
        "The thesis gives no initial state of the 'unmodelled' actuator; at rest and unloaded is the neutral "
        "choice.  The onset of chattering depends on it (computed for w(0) = -M and +M as well).",
    ),
    Assumption(
        "appc.window",
        f"Chattering amplitude and frequency are measured on [{WINDOW[0]:g}, {WINDOW[1]:g}] s.",
        "'After transients': reaching ends before 0.5 s and the actuator's own modes decay like e^(-omega t), "
        "omega >= 50, i.e. by e^(-75) or more within 1.5 s of reaching.",
    ),
    Assumption(
        "appc.omegas",
        f"The bandwidth statement is tested with omega = {', '.join(f'{w:g}' for w in OMEGAS_MORE)} "
        f"besides omega = {OMEGA:g}, all compared on [{WINDOW_BW[0]:g}, {WINDOW_BW[1]:g}] s (runs of {T_BW:g} s).",
        "The thesis names no values; doubling steps span a factor 8. The window holds at least 27 periods at "
        "omega = 50; a shorter run keeps the cost (one located root per switch) low.",
    ),
    Assumption(
        "appc.euler",
        f"The digital implementation is forward Euler with the relay sampled every h = "
        f"{', '.join(f'{h:g}' for h in EULER_STEPS)} s.",
        "The thesis names discretization chatter as the second cause but gives no sampling rate; forward Euler "
        "with sample-and-hold is the simplest fixed-rate implementation.",
    ),
]
