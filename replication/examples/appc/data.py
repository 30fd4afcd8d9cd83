"""The data of Appendix C as printed, the choices of this suite (see ``ASSUMPTIONS``) and the
thresholds that turn measured numbers into verdicts, each with its reason."""

from __future__ import annotations

from ...tolerances import SLIDING_ZERO

__all__ = [
    "A_PLANT",
    "B_PLANT",
    "D_TERMS",
    "OMEGA",
    "M_GAIN",
    "X0",
    "T_END",
    "H_STEP",
    "H_CHECK",
    "W0",
    "WINDOW",
    "OMEGAS_MORE",
    "T_BW",
    "WINDOW_BW",
    "EULER_STEPS",
    "CHATTER_FLOOR",
    "STEP_AGREEMENT",
]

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
