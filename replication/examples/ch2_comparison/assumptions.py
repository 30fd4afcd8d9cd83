"""The assumptions of the comparison study: the substitute data, every choice and its reason."""

from __future__ import annotations

from .._common import Assumption
from .data import (
    CHAPTER,
    COULOMB,
    DIST_AMP,
    DIST_FREQ,
    FAL_DELTA,
    INERTIA_FACTOR,
    J_NOM,
    KF,
    MUCH,
    NOISE_SEED,
    NOISE_STD,
    NOISE_TS,
    NOISE_WINDOW,
    NOMINAL,
    OMEGA_C,
    OMEGA_HGO,
    PLANTS,
    PROFILE,
    ROUGHLY_SAME,
    SETTLE_MARGIN,
    SMO_M,
    SS_WINDOW,
    STEPS_PER_SAMPLE,
    T_CLOSED,
    T_OPEN,
    TUNE_XTOL,
    U_STEP,
    VERY_CLOSE,
    H,
)

__all__ = ["ASSUMPTIONS"]

ASSUMPTIONS = [
    Assumption(
        f"{CHAPTER}.plant",
        f"Substitute plant: the mechanical part of the MathWorks Control System Toolbox DC-motor example "
        f"(J = {J_NOM:g} kg m^2, Kf = {KF:g} N m s/rad, load torque T_d), driven in torque: "
        f"y'' = -a y' + b (u + d) with a = Kf/J = {NOMINAL.a:g} 1/s, b = 1/J = {NOMINAL.b:g} 1/(kg m^2); "
        "u, d in N m; position y in rad is measured.",
        "Source: MathWorks Control System Toolbox example 'DC Motor Control' (R = 2 ohm, L = 0.5 H, "
        "Km = Kb = 0.1, Kf = 0.2 N m s, J = 0.02 kg m^2, load-torque input Td); the toolbox's sys_dc model "
        "('Response from Initial Conditions', A(2,2) = -10 = -Kf/J) agrees. "
        "The 'industrial motion control test bed' of [48] is not available. This example is a documented, "
        "physical motion plant with a load-torque input, so the thesis' 0.5 N m friction and 100 % inertia "
        "change are defined in its own units. The armature circuit is left out (torque-commanded drive, as "
        "through the current amplifier of a motion test bed), which gives the second-order motion dynamics "
        "the three observers are designed for.",
    ),
    Assumption(
        f"{CHAPTER}.friction",
        f"Coulomb friction -{COULOMB:g} Sgn(y') N m, set-valued at y' = 0 (the motor sticks while |u + d| <= "
        f"{COULOMB:g} N m); in plant units b*{COULOMB:g} = {NOMINAL.b * COULOMB:g} rad/s^2.",
        "The thesis gives only '0.5N-m coulomb friction'. A torque enters the plant like T_d, so the conversion "
        "is division by J. Sgn is the Filippov (set-valued) sign, so sticking is modelled correctly.",
    ),
    Assumption(
        f"{CHAPTER}.inertia",
        f"'100% increase in inertia': J = {INERTIA_FACTOR * J_NOM:g} kg m^2 (a = {PLANTS['inertia'].a:g}, "
        f"b = {PLANTS['inertia'].b:g}), Kf unchanged; the observers keep the nominal model (a, b).",
        "Only the inertia is said to change; the observers are not told.",
    ),
    Assumption(
        f"{CHAPTER}.noise",
        f"White measurement noise on y: independent N(0, ({NOISE_STD:g} rad)^2) samples held for "
        f"{NOISE_TS:g} s, seed {NOISE_SEED}; one record, the same for every observer and test.",
        "The thesis says only 'white noise'. A sample-and-hold sequence is how band-limited white noise is "
        "simulated (a 1 kHz sensor); 1 mrad (0.057 deg) is small against the motion (several rad) but gives "
        "velocity-estimation noise well above the integration error. The same record makes the comparison "
        "paired.",
    ),
    Assumption(
        f"{CHAPTER}.step",
        f"Open-loop tests: a step u = {U_STEP:g} N m at t = 0 with the plant at rest, over [0, {T_OPEN:g}] s; "
        f"'steady state' is [{SS_WINDOW[0]:g}, {SS_WINDOW[1]:g}] s.",
        "The step amplitude is twice the Coulomb level, so the motor breaks away in the friction test (steady "
        "speed 5 rad/s nominal, 2.5 rad/s with friction). The window starts after ten plant time constants "
        "J/Kf = 0.1 s (five with doubled inertia).",
    ),
    Assumption(
        f"{CHAPTER}.initial",
        "Every observer starts at the plant's initial state (at rest, zero extended state).",
        "Unknown initial conditions are 'beyond the scope of this thesis' (§2.3.5).",
    ),
    Assumption(
        f"{CHAPTER}.hgo",
        f"HGO (Khalil's form, model-based): xh1' = xh2 + (2/eps)(y_m - xh1), xh2' = -a xh2 + b u + "
        f"(1/eps^2)(y_m - xh1), eps = 1/{OMEGA_HGO:g} s.",
        f"The standard high-gain observer with the nominal model and alpha1 = 2, alpha2 = 1 (double pole at "
        f"-1/eps). Its bandwidth 1/eps = {OMEGA_HGO:g} rad/s, five times the closed-loop bandwidth, anchors the "
        "equal-noise rule; the other observers are matched to it.",
    ),
    Assumption(
        f"{CHAPTER}.smo",
        f"SMO (Utkin, (2.67)-(2.72), measured block y = position): yh' = wh - v, wh' = -a wh + b u + L1 v, "
        f"v = M sgn(yh - y_m), M = {SMO_M:g} rad/s, L1 = a - lambda, so the sliding dynamics (2.74) have the "
        "pole -lambda; lambda is set by the equal-noise rule.",
        f"The thesis' own Utkin observer. M must exceed |A21 xbar1| = |velocity error| for sliding ('high but "
        f"finite'); {SMO_M:g} rad/s is twice the largest plant speed of the tests. The sliding fraction is "
        "measured.",
    ),
    Assumption(
        f"{CHAPTER}.neso",
        f"NESO (Han): e = z1 - y_m, z1' = z2 - beta1 fal(e, 1, d), z2' = z3 - beta2 fal(e, 1/2, d) + b0 u, "
        f"z3' = -beta3 fal(e, 1/4, d), fal(e, alpha, d) = |e|^alpha sgn e for |e| > d, e/d^(1-alpha) "
        f"otherwise; d = {FAL_DELTA:g} rad; beta1 = 3 w, beta2 = 3 w^2 d^(1/2), beta3 = w^3 d^(3/4); b0 = b "
        "nominal; w set by the equal-noise rule.",
        "Han's ESO with the fal exponents 1, 1/2, 1/4 (J. Han, 'From PID to active disturbance rejection "
        "control', IEEE Trans. Ind. Electron. 56(3), 2009). The beta's are scaled so that inside the linear segment the NESO is "
        "the linear ESO with all poles at -w, so w is a bandwidth comparable with the HGO's. The linear segment "
        "exists to bound the gain where the error is dominated by noise, so its width is the noise level. Only "
        "b0 is known: 'it does not assume the knowledge of the plant dynamics'.",
    ),
    Assumption(
        f"{CHAPTER}.leso",
        "Beyond the thesis: the linear ESO (fal replaced by e, gains 3w, 3w^2, w^3), tuned by the same rule.",
        "It separates what the extended state does from what the fal nonlinearity does (bandwidth "
        "parameterization of Gao's linear ADRC, as in G. Herbst, Electronics 2(3) 246-279, 2013).",
    ),
    Assumption(
        f"{CHAPTER}.equal_noise",
        "Equal-noise rule: with the plant at rest and the noise alone, each observer's RMS velocity-estimation "
        f"error on [{NOISE_WINDOW[0]:g}, {NOISE_WINDOW[1]:g}] s is made equal (to {TUNE_XTOL:g} in log bandwidth) to "
        "the HGO's, by solving for the SMO's lambda and the ESOs' w (secant iteration on log RMS vs the log of the correction gain).",
        "'To make the comparison fair, the parameters of the observers are adjusted so that their sensitivities "
        "to the measurement noise are roughly the same' (§2.3.5). Velocity is the estimated (unmeasured) state; "
        "the SMO passes the position noise through while sliding, whatever lambda, so position cannot be "
        "equalised with one parameter per observer. The rule does not look at any test result.",
    ),
    Assumption(
        f"{CHAPTER}.controller",
        f"Closed loop: PD poles at -{OMEGA_C:g} (double), kp = wc^2, kd = 2 wc, with the profile's acceleration "
        "fed forward. SMO loop: u = (r'' + a wh + kp (r - yh) + kd (r' - wh))/b (model-based cancellation of the "
        "viscous term with the estimate). NESO loop (ADRC): u = (r'' + kp (r - z1) + kd (r' - z2) - z3)/b0.",
        "'Based on the separation principle, the controller is designed independently, assuming all states are "
        "accessible'. Both laws give the same error dynamics when the estimates are exact; each uses what its "
        "observer provides (the SMO has no disturbance estimate; the NESO's z3 is cancelled as ADRC does).",
    ),
    Assumption(
        f"{CHAPTER}.profile",
        f"Trapezoidal profile: start {PROFILE['t0']:g} s, distance {PROFILE['distance']:g} rad, speed "
        f"{PROFILE['speed']:g} rad/s, acceleration {PROFILE['accel']:g} rad/s^2; horizon {T_CLOSED:g} s.",
        "'An industry standard trapezoidal profile' with no numbers; this one needs at most 1.5 N m, three times "
        "the Coulomb level, and stops early enough to show the behaviour at rest.",
    ),
    Assumption(
        f"{CHAPTER}.disturbance",
        f"Sinusoidal disturbance of Fig. 2.12: d(t) = {DIST_AMP:g} sin(2 pi {DIST_FREQ:g} t) N m.",
        "Not given; the amplitude equals the Coulomb level so that Figs 2.11 and 2.12 test disturbances of the "
        "same size, and 1 Hz lies inside the control bandwidth.",
    ),
    Assumption(
        f"{CHAPTER}.integration",
        f"Step h = {H:g} s ({STEPS_PER_SAMPLE} per noise sample). Linear loops: exact discretization of the linear "
        "part, inputs by 3-point Gauss-Legendre quadrature, signs implicit (Acary-Brogliato). NESO loops: "
        "classical RK4, friction sign implicit by fixed-point iteration.",
        "Sign terms must be treated as Filippov inclusions (no explicit sign in an ODE solver); the tests "
        "compare both integrators with the suite's reference integrator and with each other.",
    ),
    Assumption(
        f"{CHAPTER}.metrics",
        "Errors are estimate minus plant state. Open loop: RMS of the position and of the velocity error over "
        f"[0, {T_OPEN:g}] s (whole run) and over the steady window; aggregate over the three conditions = RMS "
        "of the three. Settling time: the last time the velocity error of the noise-free run exceeds the common "
        f"noise RMS. Closed loop: RMS of r - y over [0, {T_CLOSED:g}] s. Thresholds: roughly the same <= "
        f"{ROUGHLY_SAME:g}x, much > {MUCH:g}x, very close <= {VERY_CLOSE:g}x, slightly = between 1x and "
        f"{MUCH:g}x, settling margin {SETTLE_MARGIN:g} s.",
        "Fixed before any simulation and not changed after; each claim's statement is quoted and its test is "
        "written in its note.",
    ),
]
