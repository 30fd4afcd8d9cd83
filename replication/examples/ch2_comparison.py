"""§2.3.5: the comparison of advanced state observers after the thesis' reference [48]
(W. Wang and Z. Gao, "A comparison study of advanced state observer design techniques",
ACC 2003), regenerated on *substitute data* (Figures 2.6–2.8 and 2.10–2.12).

The plant, the observer gains, the noise level and the test signals of [48] could not be
found (only its abstract is available), so this is a **replication on different data**:

* plant: the mechanical part of the MathWorks DC-motor example (J = 0.02 kg·m²,
  Kf = 0.2 N·m·s/rad, load-torque input T_d), torque-commanded:
  ÿ = −a ẏ + b (u + d), a = Kf/J, b = 1/J, u and d in N·m;
* Coulomb friction −0.5 sgn(ẏ) N·m enters like T_d (set-valued at ẏ = 0: sticking);
* observers: Khalil's high-gain observer (HGO, §2.3.2), Utkin's sliding-mode observer
  (SMO, (2.67)–(2.72) of §2.3.3), Han's nonlinear extended state observer with fal() gains
  (NESO, §2.3.4), and (beyond the thesis) the linear ESO (LESO);
* the rule of [48] "the parameters of the observers are adjusted so that their
  sensitivities to the measurement noise are roughly the same" is made exact: each
  observer's one bandwidth parameter is solved for so that its steady-state RMS
  velocity-estimation error under the noise alone equals that of the HGO (ε = 0.01 s);
* closed loop (Fig. 2.9): trapezoidal profile → state feedback (separation principle)
  with the SMO estimates, or ADRC with the NESO estimates and its disturbance estimate.

Sign terms are handled consistently with Filippov solutions (the sign taken implicitly at
the end of each step, as in :mod:`replication.simulate.sliding`): the SMO injection and the
Coulomb friction, including sticking.  Linear loops with sign terms use the exact
discretization of the linear part (:func:`simulate_linear_sign`); loops with the NESO use
classical RK4 for the smooth part with the friction sign solved implicitly by a
fixed-point iteration (:func:`simulate_neso`).  Every threshold that turns a measured
number into a verdict is fixed below, with its reason, before any run.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg

from ..claims import Recomputed
from ..formatting import fmt_num
from ..simulate.sliding import solve_sign_inclusion
from ..tolerances import SIGN_INTERIOR, TIME_RTOL
from ._common import Assumption, ChapterResult, FigureSpec

__all__ = ["run", "Plant", "PLANTS", "noise_record", "trapezoid", "disturbance", "hgo", "leso", "smo",
           "neso_gains", "fal", "simulate_linear_sign", "simulate_neso", "open_loop_run", "noise_only_rms",
           "open_loop_run_at_rest", "tune_equal_noise", "closed_loop_run", "settling_time", "rms", "LinearObserver"]

CHAPTER = "ch2_comparison"
SUBSTITUTE = ("Replication on substitute data: the plant, gains, noise and test signals of [48] are not available "
              "(only its abstract), so the plant is the MathWorks DC-motor example and every other value is an "
              "assumption of this suite; a DIFFERS verdict here is not an erratum of the thesis.")

# ------------------------------------------------------------------ substitute plant (see ASSUMPTIONS)
J_NOM = 0.02  # kg·m², MathWorks DC-motor example
KF = 0.2  # N·m·s/rad, viscous friction of the same example
COULOMB = 0.5  # N·m, the thesis' "0.5N-m coulomb friction"
INERTIA_FACTOR = 2.0  # "100% increase in inertia"
U_STEP = 1.0  # N·m, open-loop step input (twice the Coulomb level, so the motor breaks away)

# ------------------------------------------------------------------ noise and integration
NOISE_STD = 1e-3  # rad, white measurement noise (standard deviation of each held sample)
NOISE_TS = 1e-3  # s, noise sample (and hold) period: a 1 kHz sensor
NOISE_SEED = 2003
STEPS_PER_SAMPLE = 2  # integration steps per noise sample
H = NOISE_TS / STEPS_PER_SAMPLE
T_OPEN = 1.5  # s, open-loop horizon
SS_WINDOW = (1.0, 1.5)  # s, "steady state": after ten plant time constants J/Kf (five with doubled J)
NOISE_WINDOW = (0.5, T_OPEN)  # s, where the noise-only RMS of the equal-noise rule is measured

# ------------------------------------------------------------------ observers and controller
OMEGA_HGO = 100.0  # rad/s, HGO bandwidth 1/ε: the anchor of the equal-noise rule
OMEGA_C = 20.0  # rad/s, closed-loop bandwidth (PD poles at −ω_c, double); observer 5× faster
SMO_M = 10.0  # rad/s, SMO gain M of (2.69): twice the largest plant speed of the tests
FAL_ALPHAS = (1.0, 0.5, 0.25)  # Han's exponents for z1, z2, z3
FAL_DELTA = NOISE_STD  # rad, width of fal's linear segment: one noise standard deviation
TUNE_BRACKET = (0.2, 5.0)  # searched bandwidths, as multiples of OMEGA_HGO
TUNE_XTOL = 1e-3  # log-bandwidth tolerance of the equal-noise solve (0.1 % in the bandwidth)
TUNE_MAX_ITER = 30  # secant iterations (about five are needed: log RMS is nearly linear in the log gain)

# ------------------------------------------------------------------ closed-loop tests
PROFILE = dict(t0=0.1, distance=5.0, speed=5.0, accel=25.0)  # rad, rad/s, rad/s²; corners on the step grid
T_CLOSED = 2.0  # s
DIST_AMP, DIST_FREQ = 0.5, 1.0  # N·m, Hz: sinusoidal load torque of Fig. 2.12

# ------------------------------------------------------------------ thresholds (fixed before any run)
#: "roughly the same" / "similar": the largest of the compared errors is at most 1.5 times
#: the smallest (±50 %), strictly less than the factor that defines "much".
ROUGHLY_SAME = 1.5
#: "much more robust" / "much better" / "much superior": the error ratio exceeds 2.
MUCH = 2.0
#: "very closely followed": the runner-up's error is within 25 % of the best one's.
VERY_CLOSE = 1.25
#: "perform well in steady state": the steady-state error is noise: the part of it that the
#: noise does not explain (noisy run minus the noise-only run, same noise record) has an RMS
#: below 10 % of the noise-only RMS.
NOISE_EXPLAINED = 0.1
#: "takes longer to reach steady state": the NESO's settling time exceeds the others' by more
#: than ten noise samples (10 ms), the time scale below which the noise hides differences.
SETTLE_MARGIN = 10 * NOISE_TS
#: the equal-noise rule is met when the tuned RMS is within 1 % of the HGO's
EQUAL_NOISE_RTOL = 1e-2

OBSERVERS = ("HGO", "SMO", "NESO", "LESO")
THESIS_OBSERVERS = ("HGO", "SMO", "NESO")
OPEN_CONDITIONS = ("nominal", "friction", "inertia")
CLOSED_CONDITIONS = ("nominal", "friction", "sinusoid")


@dataclass(frozen=True)
class Plant:
    """J θ̈ = −Kf θ̇ + u + d − F_c Sgn(θ̇): ÿ = −a ẏ + b (u + d) − b F_c σ, σ ∈ Sgn(ẏ)."""

    J: float = J_NOM
    Kf: float = KF
    coulomb: float = 0.0

    @property
    def a(self) -> float:
        return self.Kf / self.J

    @property
    def b(self) -> float:
        return 1.0 / self.J


NOMINAL = Plant()
PLANTS = {"nominal": NOMINAL, "friction": replace(NOMINAL, coulomb=COULOMB),
          "inertia": replace(NOMINAL, J=INERTIA_FACTOR * J_NOM), "sinusoid": NOMINAL}

ASSUMPTIONS = [
    Assumption(f"{CHAPTER}.plant",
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
               "the three observers are designed for."),
    Assumption(f"{CHAPTER}.friction",
               f"Coulomb friction -{COULOMB:g} Sgn(y') N m, set-valued at y' = 0 (the motor sticks while |u + d| <= "
               f"{COULOMB:g} N m); in plant units b*{COULOMB:g} = {NOMINAL.b * COULOMB:g} rad/s^2.",
               "The thesis gives only '0.5N-m coulomb friction'. A torque enters the plant like T_d, so the conversion "
               "is division by J. Sgn is the Filippov (set-valued) sign, so sticking is modelled correctly."),
    Assumption(f"{CHAPTER}.inertia",
               f"'100% increase in inertia': J = {INERTIA_FACTOR * J_NOM:g} kg m^2 (a = {PLANTS['inertia'].a:g}, "
               f"b = {PLANTS['inertia'].b:g}), Kf unchanged; the observers keep the nominal model (a, b).",
               "Only the inertia is said to change; the observers are not told."),
    Assumption(f"{CHAPTER}.noise",
               f"White measurement noise on y: independent N(0, ({NOISE_STD:g} rad)^2) samples held for "
               f"{NOISE_TS:g} s, seed {NOISE_SEED}; one record, the same for every observer and test.",
               "The thesis says only 'white noise'. A sample-and-hold sequence is how band-limited white noise is "
               "simulated (a 1 kHz sensor); 1 mrad (0.057 deg) is small against the motion (several rad) but gives "
               "velocity-estimation noise well above the integration error. The same record makes the comparison "
               "paired."),
    Assumption(f"{CHAPTER}.step",
               f"Open-loop tests: a step u = {U_STEP:g} N m at t = 0 with the plant at rest, over [0, {T_OPEN:g}] s; "
               f"'steady state' is [{SS_WINDOW[0]:g}, {SS_WINDOW[1]:g}] s.",
               "The step amplitude is twice the Coulomb level, so the motor breaks away in the friction test (steady "
               "speed 5 rad/s nominal, 2.5 rad/s with friction). The window starts after ten plant time constants "
               "J/Kf = 0.1 s (five with doubled inertia)."),
    Assumption(f"{CHAPTER}.initial",
               "Every observer starts at the plant's initial state (at rest, zero extended state).",
               "Unknown initial conditions are 'beyond the scope of this thesis' (§2.3.5)."),
    Assumption(f"{CHAPTER}.hgo",
               f"HGO (Khalil's form, model-based): xh1' = xh2 + (2/eps)(y_m - xh1), xh2' = -a xh2 + b u + "
               f"(1/eps^2)(y_m - xh1), eps = 1/{OMEGA_HGO:g} s.",
               f"The standard high-gain observer with the nominal model and alpha1 = 2, alpha2 = 1 (double pole at "
               f"-1/eps). Its bandwidth 1/eps = {OMEGA_HGO:g} rad/s, five times the closed-loop bandwidth, anchors the "
               "equal-noise rule; the other observers are matched to it."),
    Assumption(f"{CHAPTER}.smo",
               f"SMO (Utkin, (2.67)-(2.72), measured block y = position): yh' = wh - v, wh' = -a wh + b u + L1 v, "
               f"v = M sgn(yh - y_m), M = {SMO_M:g} rad/s, L1 = a - lambda, so the sliding dynamics (2.74) have the "
               "pole -lambda; lambda is set by the equal-noise rule.",
               f"The thesis' own Utkin observer. M must exceed |A21 xbar1| = |velocity error| for sliding ('high but "
               f"finite'); {SMO_M:g} rad/s is twice the largest plant speed of the tests. The sliding fraction is "
               "measured."),
    Assumption(f"{CHAPTER}.neso",
               f"NESO (Han): e = z1 - y_m, z1' = z2 - beta1 fal(e, 1, d), z2' = z3 - beta2 fal(e, 1/2, d) + b0 u, "
               f"z3' = -beta3 fal(e, 1/4, d), fal(e, alpha, d) = |e|^alpha sgn e for |e| > d, e/d^(1-alpha) "
               f"otherwise; d = {FAL_DELTA:g} rad; beta1 = 3 w, beta2 = 3 w^2 d^(1/2), beta3 = w^3 d^(3/4); b0 = b "
               "nominal; w set by the equal-noise rule.",
               "Han's ESO with the fal exponents 1, 1/2, 1/4 (J. Han, 'From PID to active disturbance rejection "
               "control', IEEE Trans. Ind. Electron. 56(3), 2009). The beta's are scaled so that inside the linear segment the NESO is "
               "the linear ESO with all poles at -w, so w is a bandwidth comparable with the HGO's. The linear segment "
               "exists to bound the gain where the error is dominated by noise, so its width is the noise level. Only "
               "b0 is known: 'it does not assume the knowledge of the plant dynamics'."),
    Assumption(f"{CHAPTER}.leso",
               "Beyond the thesis: the linear ESO (fal replaced by e, gains 3w, 3w^2, w^3), tuned by the same rule.",
               "It separates what the extended state does from what the fal nonlinearity does (bandwidth "
               "parameterization of Gao's linear ADRC, as in G. Herbst, Electronics 2(3) 246-279, 2013)."),
    Assumption(f"{CHAPTER}.equal_noise",
               "Equal-noise rule: with the plant at rest and the noise alone, each observer's RMS velocity-estimation "
               f"error on [{NOISE_WINDOW[0]:g}, {NOISE_WINDOW[1]:g}] s is made equal (to {TUNE_XTOL:g} in log bandwidth) to "
               "the HGO's, by solving for the SMO's lambda and the ESOs' w (secant iteration on log RMS vs the log of the correction gain).",
               "'To make the comparison fair, the parameters of the observers are adjusted so that their sensitivities "
               "to the measurement noise are roughly the same' (§2.3.5). Velocity is the estimated (unmeasured) state; "
               "the SMO passes the position noise through while sliding, whatever lambda, so position cannot be "
               "equalised with one parameter per observer. The rule does not look at any test result."),
    Assumption(f"{CHAPTER}.controller",
               f"Closed loop: PD poles at -{OMEGA_C:g} (double), kp = wc^2, kd = 2 wc, with the profile's acceleration "
               "fed forward. SMO loop: u = (r'' + a wh + kp (r - yh) + kd (r' - wh))/b (model-based cancellation of the "
               "viscous term with the estimate). NESO loop (ADRC): u = (r'' + kp (r - z1) + kd (r' - z2) - z3)/b0.",
               "'Based on the separation principle, the controller is designed independently, assuming all states are "
               "accessible'. Both laws give the same error dynamics when the estimates are exact; each uses what its "
               "observer provides (the SMO has no disturbance estimate; the NESO's z3 is cancelled as ADRC does)."),
    Assumption(f"{CHAPTER}.profile",
               f"Trapezoidal profile: start {PROFILE['t0']:g} s, distance {PROFILE['distance']:g} rad, speed "
               f"{PROFILE['speed']:g} rad/s, acceleration {PROFILE['accel']:g} rad/s^2; horizon {T_CLOSED:g} s.",
               "'An industry standard trapezoidal profile' with no numbers; this one needs at most 1.5 N m, three times "
               "the Coulomb level, and stops early enough to show the behaviour at rest."),
    Assumption(f"{CHAPTER}.disturbance",
               f"Sinusoidal disturbance of Fig. 2.12: d(t) = {DIST_AMP:g} sin(2 pi {DIST_FREQ:g} t) N m.",
               "Not given; the amplitude equals the Coulomb level so that Figs 2.11 and 2.12 test disturbances of the "
               "same size, and 1 Hz lies inside the control bandwidth."),
    Assumption(f"{CHAPTER}.integration",
               f"Step h = {H:g} s ({STEPS_PER_SAMPLE} per noise sample). Linear loops: exact discretization of the linear "
               "part, inputs by 3-point Gauss-Legendre quadrature, signs implicit (Acary-Brogliato). NESO loops: "
               "classical RK4, friction sign implicit by fixed-point iteration.",
               "Sign terms must be treated as Filippov inclusions (no explicit sign in an ODE solver); the tests "
               "compare both integrators with the suite's reference integrator and with each other."),
    Assumption(f"{CHAPTER}.metrics",
               "Errors are estimate minus plant state. Open loop: RMS of the position and of the velocity error over "
               f"[0, {T_OPEN:g}] s (whole run) and over the steady window; aggregate over the three conditions = RMS "
               "of the three. Settling time: the last time the velocity error of the noise-free run exceeds the common "
               f"noise RMS. Closed loop: RMS of r - y over [0, {T_CLOSED:g}] s. Thresholds: roughly the same <= "
               f"{ROUGHLY_SAME:g}x, much > {MUCH:g}x, very close <= {VERY_CLOSE:g}x, slightly = between 1x and "
               f"{MUCH:g}x, settling margin {SETTLE_MARGIN:g} s.",
               "Fixed before any simulation and not changed after; each claim's statement is quoted and its test is "
               "written in its note."),
]


# ------------------------------------------------------------------ signals
def noise_record(n_samples: int, std: float | None = None, seed: int | None = None) -> np.ndarray:
    """The held white-noise samples v_j (one per NOISE_TS), seeded.

    Parameters
    ----------
    n_samples : int
    std : float, optional
        Default NOISE_STD.
    seed : int, optional
        Default NOISE_SEED.

    Returns
    -------
    ndarray
    """
    std = NOISE_STD if std is None else std
    return std * np.random.default_rng(NOISE_SEED if seed is None else seed).standard_normal(n_samples)


def _noise_per_step(noise: np.ndarray, n_steps: int) -> np.ndarray:
    """Noise seen on each integration step: sample j on [j Ts, (j+1) Ts)."""
    return noise[np.arange(n_steps) // STEPS_PER_SAMPLE]


def trapezoid(t, t0=None, distance=None, speed=None, accel=None):
    """Trapezoidal motion profile (r, r', r'') at the times ``t`` (vectorised).

    Parameters
    ----------
    t : array_like
    t0, distance, speed, accel : float, optional
        Start time, travel, cruise speed and acceleration (default: PROFILE).

    Returns
    -------
    (ndarray, ndarray, ndarray)
    """
    t0, distance, speed, accel = (PROFILE[k] if v is None else v for k, v in
                                  (("t0", t0), ("distance", distance), ("speed", speed), ("accel", accel)))
    t = np.asarray(t, dtype=float)
    ta = speed / accel
    tc = distance / speed - ta  # cruise duration
    s = t - t0
    t1, t2, t3 = ta, ta + tc, 2 * ta + tc
    acc = np.select([s < 0, s < t1, s < t2, s < t3], [0.0, accel, 0.0, -accel], 0.0)
    vel = np.select([s < 0, s < t1, s < t2, s < t3], [0.0, accel * s, speed, speed - accel * (s - t2)], 0.0)
    d1 = 0.5 * accel * t1 ** 2
    pos = np.select([s < 0, s < t1, s < t2, s < t3],
                    [0.0, 0.5 * accel * s ** 2, d1 + speed * (s - t1),
                     d1 + speed * tc + speed * (s - t2) - 0.5 * accel * (s - t2) ** 2], distance)
    return pos, vel, acc


def disturbance(t, kind: str):
    """The load torque d(t) of a closed-loop test (N m): zero, or the sinusoid of Fig. 2.12.

    Parameters
    ----------
    t : array_like
    kind : str
        A closed-loop condition name.

    Returns
    -------
    ndarray
    """
    t = np.asarray(t, dtype=float)
    return DIST_AMP * np.sin(2 * np.pi * DIST_FREQ * t) if kind == "sinusoid" else np.zeros_like(t)


# ------------------------------------------------------------------ observers (linear form)
@dataclass(frozen=True)
class LinearObserver:
    """x̂' = F x̂ + G_u u + G_y y_m + Γ_o σ, σ ∈ Sgn(x̂_0 − y_m) when ``sliding``; x̂_0, x̂_1 estimate y, y'."""

    name: str
    F: np.ndarray
    Gu: np.ndarray
    Gy: np.ndarray
    Gamma: np.ndarray | None = None  # SMO injection direction times M
    params: dict | None = None


def hgo(eps: float | None = None, plant: Plant = NOMINAL) -> LinearObserver:
    """Khalil's high-gain observer with the nominal model (§2.3.2): gains 2/ε, 1/ε².

    Parameters
    ----------
    eps : float, optional
        Default 1/OMEGA_HGO.
    plant : Plant
        The model the observer assumes.

    Returns
    -------
    LinearObserver
    """
    eps = 1.0 / OMEGA_HGO if eps is None else eps
    a, b = plant.a, plant.b
    return LinearObserver("HGO", np.array([[-2 / eps, 1.0], [-1 / eps ** 2, -a]]), np.array([0.0, b]),
                          np.array([2 / eps, 1 / eps ** 2]), params={"eps": eps, "h1": 2 / eps, "h2": 1 / eps ** 2})


def leso(omega: float, plant: Plant = NOMINAL) -> LinearObserver:
    """The linear extended state observer, all poles at −ω (gains 3ω, 3ω², ω³), b0 = b.

    Parameters
    ----------
    omega : float
    plant : Plant
        Supplies b0 only.

    Returns
    -------
    LinearObserver
    """
    b1, b2, b3 = 3 * omega, 3 * omega ** 2, omega ** 3
    F = np.array([[-b1, 1.0, 0.0], [-b2, 0.0, 1.0], [-b3, 0.0, 0.0]])
    return LinearObserver("LESO", F, np.array([0.0, plant.b, 0.0]), np.array([b1, b2, b3]),
                          params={"omega": omega, "beta1": b1, "beta2": b2, "beta3": b3})


def smo(lam: float, M: float | None = None, plant: Plant = NOMINAL) -> LinearObserver:
    """Utkin's observer (2.67)–(2.69) for y = position: ŷ' = ŵ − v, ŵ' = −a ŵ + b u + L1 v, v = M sgn(ŷ − y_m).

    L1 = a − λ puts the pole of the sliding dynamics (2.74), A11 + L1 A21 = −a + L1, at −λ.

    Parameters
    ----------
    lam : float
    M : float, optional
        Default SMO_M.
    plant : Plant
        The model the observer assumes.

    Returns
    -------
    LinearObserver
    """
    M = SMO_M if M is None else M
    a, b = plant.a, plant.b
    L1 = a - lam
    return LinearObserver("SMO", np.array([[0.0, 1.0], [0.0, -a]]), np.array([0.0, b]), np.zeros(2),
                          Gamma=np.array([-M, L1 * M]), params={"lambda": lam, "L1": L1, "M": M})


def neso_gains(omega: float, delta: float | None = None) -> tuple[float, float, float]:
    """β1, β2, β3 of the NESO: inside |e| ≤ δ it equals the LESO with poles at −ω.

    Parameters
    ----------
    omega : float
    delta : float, optional
        Default FAL_DELTA.

    Returns
    -------
    tuple of float
    """
    delta = FAL_DELTA if delta is None else delta
    return (3 * omega / delta ** (1 - FAL_ALPHAS[0]), 3 * omega ** 2 * delta ** (1 - FAL_ALPHAS[1]),
            omega ** 3 * delta ** (1 - FAL_ALPHAS[2]))


def fal(e: float, alpha: float, delta: float) -> float:
    """Han's fal(e, α, δ): e/δ^(1−α) for |e| ≤ δ, |e|^α sgn(e) beyond (continuous at |e| = δ).

    Parameters
    ----------
    e, alpha, delta : float

    Returns
    -------
    float
    """
    if abs(e) <= delta:
        return e / delta ** (1.0 - alpha)
    return math.copysign(abs(e) ** alpha, e)


# ------------------------------------------------------------------ integrators
_GL_C, _GL_W = np.polynomial.legendre.leggauss(3)
_GL_C, _GL_W = (_GL_C + 1) / 2, _GL_W / 2  # on [0, 1]
#: the implicit friction sign of :func:`simulate_neso` is iterated until |Δσ| ≤ this (σ ∈ [−1, 1];
#: the map contracts by O(h² × loop gains) ≈ 1e-2 per pass, so a few passes reach it)
SIGMA_TOL = 1e-13
SIGMA_MAX_ITER = 30
#: in the one-step sign solve, |s_i| ≤ SURFACE_RTOL·max(1, |a|) counts as s_i = 0 (the solve's
#: rounding is ~1e-16 relative; four decades of room)
SURFACE_RTOL = 1e-12
#: ratios below this are rounding (superposition holds exactly for the linear observers): shown as a bound
DISPLAY_FLOOR = 1e-6


def _check_p_matrix(B: np.ndarray) -> None:
    """The one-step inclusion σ ∈ Sgn(a + Bσ) has a unique solution for every a when −B is a P-matrix."""
    k = B.shape[0]
    minors = [-B[i, i] for i in range(k)] + ([float(np.linalg.det(B))] if k == 2 else [])
    if k > 2 or min(minors, default=1.0) <= 0:
        raise ValueError(f"one-step sign inclusion not uniquely solvable: -B = {(-B).tolist()} is not a P-matrix")


_PATTERNS2 = [(q0, q1) for q0 in (0, 1, -1) for q1 in (0, 1, -1)]


def _sign2(a0, a1, b00, b01, b10, b11, first):
    """σ ∈ Sgn(a + Bσ) for two sliding variables (−B a P-matrix: unique), in floats.

    Each pattern (q_i = ±1: σ_i = q_i, off the surface; q_i = 0: s_i = 0, σ_i interior) is checked
    in turn, the previous step's pattern ``first`` first.
    """
    tol = SURFACE_RTOL * max(1.0, abs(a0), abs(a1))
    lim = 1.0 + SIGN_INTERIOR
    for q0, q1 in (first, *_PATTERNS2):
        if q0 and q1:
            if (a0 + b00 * q0 + b01 * q1) * q0 >= -tol and (a1 + b10 * q0 + b11 * q1) * q1 >= -tol:
                return float(q0), float(q1)
        elif q1:
            s0 = -(a0 + b01 * q1) / b00
            if abs(s0) <= lim and (a1 + b10 * s0 + b11 * q1) * q1 >= -tol:
                return max(-1.0, min(1.0, s0)), float(q1)
        elif q0:
            s1 = -(a1 + b10 * q0) / b11
            if abs(s1) <= lim and (a0 + b00 * q0 + b01 * s1) * q0 >= -tol:
                return float(q0), max(-1.0, min(1.0, s1))
        else:
            det = b00 * b11 - b01 * b10
            s0, s1 = (-a0 * b11 + a1 * b01) / det, (-a1 * b00 + a0 * b10) / det
            if abs(s0) <= lim and abs(s1) <= lim:
                return max(-1.0, min(1.0, s0)), max(-1.0, min(1.0, s1))
    sig = solve_sign_inclusion(np.array([a0, a1]), np.array([[b00, b01], [b10, b11]]))
    return float(sig[0]), float(sig[1])


def _pattern(sig: float) -> int:
    return int(math.copysign(1, sig)) if abs(sig) >= 1.0 else 0


def simulate_linear_sign(A, Gamma, K, x0, h: float, w_nodes, c_end):
    """x' = A x + w(t) + Γσ, σ ∈ Sgn(K x + c(t)) on a fixed grid of step h (Filippov, implicit sign).

    One step (Acary–Brogliato, linear part exact as in :mod:`replication.simulate.sliding`):
    x_{k+1} = e^{Ah} x_k + ∫₀ʰ e^{A(h−s)} w ds + Φ(h)Γ σ_{k+1}, σ_{k+1} ∈ Sgn(K x_{k+1} + c_{k+1}),
    Φ(h) = ∫₀ʰ e^{As} ds; the integral of w by 3-point Gauss–Legendre quadrature (exact for
    inputs constant over a step).  Arrivals on a surface are not located inside the step (the
    trajectory reaches it at the end of the step), which the reference integrator does.

    Parameters
    ----------
    A : (n, n) array
    Gamma : (n, k) array
    K : (k, n) array
    x0 : (n,) array
    h : float
    w_nodes : (N, 3, n) array
        w at the quadrature nodes t_i + c_j h of each of the N steps.
    c_end : (N, k) array
        c at the end of each step (its value on the step, for a held signal).

    Returns
    -------
    X : (N+1, n) array
    sigma : (N+1, k) array
        The selection of Sgn used on the step ending at each grid time (row 0: zeros).

    Raises
    ------
    ValueError
        When the one-step inclusion is not uniquely solvable (−KΦΓ not a P-matrix).
    """
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    K = np.asarray(K, dtype=float).reshape(-1, n)
    k = K.shape[0]
    Gamma = np.asarray(Gamma, dtype=float).reshape(n, k)
    aug = np.zeros((2 * n, 2 * n))
    aug[:n, :n], aug[:n, n:] = A * h, np.eye(n) * h
    big = scipy.linalg.expm(aug)
    Phi, Gd = big[:n, :n], big[:n, n:] @ Gamma
    kernels = [scipy.linalg.expm(A * h * (1 - c)) * (wq * h) for c, wq in zip(_GL_C, _GL_W)]
    q = sum(np.asarray(w_nodes)[:, j, :] @ Kj.T for j, Kj in enumerate(kernels))
    N = q.shape[0]
    B = K @ Gd
    if k:
        _check_p_matrix(B)
    c_end = np.asarray(c_end, dtype=float).reshape(N, k)
    # s_{i+1} = K Φ x_i + (K q_i + c_{i+1}) + B σ: the parts that do not depend on x, all steps at once
    KPhi, off = K @ Phi, q @ K.T + c_end
    X = np.empty((N + 1, n))
    S = np.zeros((N + 1, k))
    x = np.asarray(x0, dtype=float).copy()
    X[0] = x
    if k == 1:
        b, kp, g = float(B[0, 0]), KPhi[0], Gd[:, 0]
        for i in range(N):
            a = float(kp @ x) + off[i, 0]
            sg = -a / b if abs(a) <= -b else math.copysign(1.0, a)
            x = Phi @ x + q[i] + g * sg
            X[i + 1] = x
            S[i + 1, 0] = sg
    elif k == 2:
        (b00, b01), (b10, b11) = B.tolist()
        s0 = s1 = 0.0
        for i in range(N):
            a0, a1 = (KPhi @ x + off[i]).tolist()
            s0, s1 = _sign2(a0, a1, b00, b01, b10, b11, (_pattern(s0), _pattern(s1)))
            x = Phi @ x + q[i] + Gd @ np.array([s0, s1])
            X[i + 1] = x
            S[i + 1] = (s0, s1)
    else:
        for i in range(N):
            x = Phi @ x + q[i]
            X[i + 1] = x
    return X, S


def simulate_neso(plant: Plant, omega: float, v_step, *, u=None, ref=None, dist=None, delta: float | None = None,
                  b0: float | None = None, h: float | None = None, x0=None):
    """The plant (with Coulomb friction) and the NESO together, open loop or in the ADRC loop.

    State (θ, ω, z1, z2, z3).  Plant: θ' = ω, ω' = −a ω + b (u + d) − b F_c σ, σ ∈ Sgn(ω);
    NESO (§2.3.4, Han): e = z1 − y_m, z1' = z2 − β1 fal(e, 1, δ), z2' = z3 − β2 fal(e, ½, δ) + b0 u,
    z3' = −β3 fal(e, ¼, δ).  Open loop u is given; in the loop u = (r'' + kp (r − z1) + kd (r' − z2) − z3)/b0.
    Classical RK4 with σ held over the step; σ_{k+1} ∈ Sgn(ω_{k+1}) solved implicitly by a
    fixed-point iteration on the affine model ω_{k+1}(σ) ≈ ω_{k+1}(σ_g) + B_f (σ − σ_g),
    B_f = −b F_c (1 − e^{−a h})/a (the plant's exact sensitivity).

    Parameters
    ----------
    plant : Plant
    omega : float
        NESO bandwidth (gains from :func:`neso_gains`).
    v_step : (N,) array
        Measurement noise on each step.
    u : float, optional
        Open-loop input (N m), constant.  Exactly one of ``u`` and ``ref`` is given.
    ref : (N, 3, 3) array, optional
        (r, r', r'') at the start, middle and end (left limit) of each step: closed loop.
    dist : (N, 3) array, optional
        Load torque d at the same three points (default zero).
    delta, b0 : float, optional
        fal's linear segment and the input gain (default FAL_DELTA and the nominal b).
    h : float, optional
        Step (default: the module's H at call time).
    x0 : (5,) array, optional

    Returns
    -------
    X : (N+1, 5) array
    sigma : (N+1,) array
        Friction selection on the step ending at each grid time.

    Raises
    ------
    ValueError
        When the friction sign iteration does not converge.
    """
    h = H if h is None else h
    delta = FAL_DELTA if delta is None else delta
    b0 = NOMINAL.b if b0 is None else b0
    a, b, fc = plant.a, plant.b, plant.coulomb
    b1, b2, b3 = neso_gains(omega, delta)
    dl2, dl3 = delta ** (1 - FAL_ALPHAS[1]), delta ** (1 - FAL_ALPHAS[2])
    al2, al3 = FAL_ALPHAS[1], FAL_ALPHAS[2]
    kp, kd = OMEGA_C ** 2, 2 * OMEGA_C
    N = len(v_step)
    if (u is None) == (ref is None):
        raise ValueError("give exactly one of u (open loop) and ref (closed loop)")
    dist = np.zeros((N, 3)) if dist is None else np.asarray(dist, dtype=float)
    ref = None if ref is None else np.asarray(ref, dtype=float)
    closed = ref is not None

    def field(th, om, z1, z2, z3, rr, dd, v, sig):
        uu = (rr[2] + kp * (rr[0] - z1) + kd * (rr[1] - z2) - z3) / b0 if closed else u
        e = z1 - th - v
        ae = abs(e)
        if ae <= delta:
            f2, f3 = e / dl2, e / dl3
        else:
            f2, f3 = math.copysign(ae ** al2, e), math.copysign(ae ** al3, e)
        return (om, -a * om + b * (uu + dd) - b * fc * sig, z2 - b1 * e, z3 - b2 * f2 + b0 * uu, -b3 * f3)

    hh, h6 = 0.5 * h, h / 6.0

    def rk4(x, rs, ds, v, sig):
        x0, x1, x2, x3, x4 = x
        p0, p1, p2, p3, p4 = field(x0, x1, x2, x3, x4, rs[0], ds[0], v, sig)
        q0, q1, q2, q3, q4 = field(x0 + hh * p0, x1 + hh * p1, x2 + hh * p2, x3 + hh * p3, x4 + hh * p4,
                                   rs[1], ds[1], v, sig)
        r0, r1, r2, r3, r4 = field(x0 + hh * q0, x1 + hh * q1, x2 + hh * q2, x3 + hh * q3, x4 + hh * q4,
                                   rs[1], ds[1], v, sig)
        w0, w1, w2, w3, w4 = field(x0 + h * r0, x1 + h * r1, x2 + h * r2, x3 + h * r3, x4 + h * r4,
                                   rs[2], ds[2], v, sig)
        return (x0 + h6 * (p0 + 2 * q0 + 2 * r0 + w0), x1 + h6 * (p1 + 2 * q1 + 2 * r1 + w1),
                x2 + h6 * (p2 + 2 * q2 + 2 * r2 + w2), x3 + h6 * (p3 + 2 * q3 + 2 * r3 + w3),
                x4 + h6 * (p4 + 2 * q4 + 2 * r4 + w4))

    Bf = -b * fc * (-math.expm1(-a * h)) / a
    x = (0.0,) * 5 if x0 is None else tuple(float(c) for c in x0)
    out, sigs = [x], [0.0]
    sig = 0.0
    no_ref = ((0.0, 0.0, 0.0),) * 3
    ref_l = ref.tolist() if closed else None
    dist_l, v_l = dist.tolist(), [float(c) for c in v_step]
    for i in range(N):
        rs = ref_l[i] if closed else no_ref
        ds, v = dist_l[i], v_l[i]
        if fc == 0.0:
            xn = rk4(x, rs, ds, v, 0.0)
        else:
            for _ in range(SIGMA_MAX_ITER):
                xn = rk4(x, rs, ds, v, sig)
                aa = xn[1] - Bf * sig
                new = -aa / Bf if abs(aa) <= -Bf else math.copysign(1.0, aa)
                if abs(new - sig) <= SIGMA_TOL:
                    break
                sig = new
            else:
                raise ValueError(f"friction sign iteration did not converge at step {i}")
        x = xn
        out.append(x)
        sigs.append(sig)
    return np.array(out), np.array(sigs)


# ------------------------------------------------------------------ runs
def _n_steps(t_end: float) -> int:
    return int(round(t_end / H))


def _joint_linear(plant: Plant, obs: LinearObserver, fb=None):
    """(A, Γ, K) of plant + linear observer; ``fb`` = state-feedback row on x̂ (closed loop)."""
    no = obs.F.shape[0]
    n = 2 + no
    A = np.zeros((n, n))
    A[0, 1], A[1, 1] = 1.0, -plant.a
    A[2:, 0] = obs.Gy  # y_m = θ + v: the θ part
    A[2:, 2:] = obs.F
    if fb is not None:
        A[1, 2:] += plant.b * fb
        A[2:, 2:] += np.outer(obs.Gu, fb)
    cols, rows = [], []
    if plant.coulomb > 0:
        g = np.zeros(n)
        g[1] = -plant.b * plant.coulomb
        cols.append(g)
        rows.append(np.eye(n)[1])
    if obs.Gamma is not None:
        g = np.zeros(n)
        g[2:4] = obs.Gamma
        kr = np.zeros(n)
        kr[0], kr[2] = -1.0, 1.0  # s = ŷ − θ − v
        cols.append(g)
        rows.append(kr)
    Gam = np.array(cols).T if cols else np.zeros((n, 0))
    return A, Gam, np.array(rows).reshape(len(rows), n)


def _c_end(plant: Plant, obs: LinearObserver, v: np.ndarray) -> np.ndarray:
    parts = ([np.zeros_like(v)] if plant.coulomb > 0 else []) + ([-v] if obs.Gamma is not None else [])
    return np.stack(parts, axis=1) if parts else np.zeros((len(v), 0))


def _linear_observer(name: str, bandwidth: float) -> LinearObserver:
    return {"HGO": lambda w: hgo(1.0 / w), "LESO": leso, "SMO": smo}[name](bandwidth)


def open_loop_run(name: str, bandwidth: float, plant: Plant, noise: np.ndarray | None, t_end: float = T_OPEN) -> dict:
    """The step test of Figs 2.6–2.8: u = U_STEP from rest, observer ``name`` beside the plant.

    Parameters
    ----------
    name : str
        "HGO", "SMO", "LESO" (bandwidth 1/ε, λ, ω) or "NESO" (ω).
    bandwidth : float
    plant : Plant
        The true plant (the observers keep the nominal model).
    noise : ndarray or None
        Held noise samples (None: noise-free run).
    t_end : float

    Returns
    -------
    dict
        ``t``, ``x`` (plant θ, ω), ``est`` (θ̂, ω̂), ``e_pos``, ``e_vel`` (estimate − plant),
        ``sigma`` (the sign selections), ``sliding`` (fraction of steps with the SMO on its surface).
    """
    N = _n_steps(t_end)
    v = np.zeros(N) if noise is None else _noise_per_step(noise, N)
    t = H * np.arange(N + 1)
    if name == "NESO":
        X, sig = simulate_neso(plant, bandwidth, v, u=U_STEP)
        est, sigma, sliding = X[:, 2:4], sig[:, None], float("nan")
    else:
        obs = _linear_observer(name, bandwidth)
        A, Gam, K = _joint_linear(plant, obs)
        w = np.zeros((N, A.shape[0]))
        w[:, 1] = plant.b * U_STEP
        w[:, 2:] = np.outer(np.full(N, U_STEP), obs.Gu) + np.outer(v, obs.Gy)
        X, sigma = simulate_linear_sign(A, Gam, K, np.zeros(A.shape[0]), H, np.repeat(w[:, None, :], 3, axis=1),
                                        _c_end(plant, obs, v))
        est = X[:, 2:4]
        sliding = float(np.mean(np.abs(sigma[1:, -1]) < 1.0 - SIGN_INTERIOR)) if obs.Gamma is not None else float("nan")
    return dict(t=t, x=X[:, :2], est=est, e_pos=est[:, 0] - X[:, 0], e_vel=est[:, 1] - X[:, 1], sigma=sigma,
                sliding=sliding)


def rms(t: np.ndarray, e: np.ndarray, window=None) -> float:
    """Root mean square of ``e`` on the grid points of ``window`` (all points when None).

    Parameters
    ----------
    t, e : ndarray
    window : (float, float), optional

    Returns
    -------
    float
    """
    m = np.ones_like(t, dtype=bool) if window is None else (t >= window[0] - TIME_RTOL) & (t <= window[1] + TIME_RTOL)
    return float(np.sqrt(np.mean(np.asarray(e)[m] ** 2)))


def noise_only_rms(name: str, bandwidth: float, noise: np.ndarray) -> tuple[float, float]:
    """Steady-state RMS estimation errors (position, velocity) under the noise alone (plant at rest).

    Parameters
    ----------
    name : str
    bandwidth : float
    noise : ndarray

    Returns
    -------
    (float, float)
    """
    run = open_loop_run_at_rest(name, bandwidth, noise)
    return rms(run["t"], run["e_pos"], NOISE_WINDOW), rms(run["t"], run["e_vel"], NOISE_WINDOW)


def open_loop_run_at_rest(name: str, bandwidth: float, noise: np.ndarray) -> dict:
    """Observer ``name`` with the plant at rest (u = 0, y = 0), driven by the noise alone.

    Parameters
    ----------
    name : str
    bandwidth : float
    noise : ndarray

    Returns
    -------
    dict
        ``t``, ``e_pos``, ``e_vel`` (the estimates, the plant being at zero).
    """
    N = _n_steps(T_OPEN)
    v = _noise_per_step(noise, N)
    t = H * np.arange(N + 1)
    if name == "NESO":
        X, _ = simulate_neso(NOMINAL, bandwidth, v, u=0.0)
        est = X[:, 2:4]
    else:
        obs = _linear_observer(name, bandwidth)
        no = obs.F.shape[0]
        w = np.outer(v, obs.Gy)
        if obs.Gamma is not None:
            Gam, K, c = obs.Gamma.reshape(no, 1), np.eye(no)[:1], -v[:, None]
        else:
            Gam, K, c = np.zeros((no, 0)), np.zeros((0, no)), np.zeros((N, 0))
        X, _ = simulate_linear_sign(obs.F, Gam, K, np.zeros(no), H, np.repeat(w[:, None, :], 3, axis=1), c)
        est = X[:, :2]
    return dict(t=t, e_pos=est[:, 0], e_vel=est[:, 1])


def tune_equal_noise(name: str, target: float, noise: np.ndarray) -> tuple[float, float]:
    """The bandwidth at which observer ``name``'s noise-only RMS velocity error equals ``target``.

    The noise RMS grows like a power of the observer's correction gain: the bandwidth for the
    HGO and the ESOs, |L1| = λ − a for the SMO (its velocity estimate takes in the noise through
    L1 v only).  So log RMS is nearly linear in x = log(gain), and a secant iteration on it from
    the gains of OMEGA_HGO and OMEGA_HGO/2, kept inside TUNE_BRACKET × OMEGA_HGO, converges in a
    few runs.

    Parameters
    ----------
    name : str
    target : float
    noise : ndarray

    Returns
    -------
    (float, float)
        The bandwidth and the RMS it achieves.

    Raises
    ------
    ValueError
        When the target is not reached inside TUNE_BRACKET, or the iteration does not converge.
    """
    off = NOMINAL.a if name == "SMO" else 0.0
    bw = lambda x: off + math.exp(x)
    g = lambda x: math.log(noise_only_rms(name, bw(x), noise)[1] / target)
    # the SMO's sliding pole must lie beyond the plant's own (λ > a, L1 < 0) for the log gain to exist
    lo, hi = (math.log(max(f * OMEGA_HGO, off * (1 + TUNE_XTOL)) - off) for f in TUNE_BRACKET)
    x0, x1 = math.log(OMEGA_HGO - off), math.log(OMEGA_HGO / 2 - off)
    g0, g1 = g(x0), g(x1)
    for _ in range(TUNE_MAX_ITER):
        x2 = min(hi, max(lo, x1 - g1 * (x1 - x0) / (g1 - g0) if g1 != g0 else x1))
        if x2 in (lo, hi) and x1 == x2:  # pushed against a bound twice: the target lies beyond it
            raise ValueError(f"{name}: the noise RMS target {target:.4g} is not reached for bandwidths "
                             f"{bw(lo):.4g}..{bw(hi):.4g}")
        x0, g0, x1 = x1, g1, x2
        g1 = g(x1)
        if abs(x1 - x0) <= TUNE_XTOL:
            return bw(x1), target * math.exp(g1)
    raise ValueError(f"{name}: the equal-noise solve did not converge in {TUNE_MAX_ITER} iterations")


def _stage_times(N: int) -> np.ndarray:
    """Start, middle and end (left limit) of each step: the RK4 stage times, (N, 3)."""
    t = H * np.arange(N)
    return np.stack([t, t + H / 2, np.nextafter(t + H, -np.inf)], axis=1)


def closed_loop_run(name: str, bandwidth: float, condition: str, noise: np.ndarray, t_end: float = T_CLOSED) -> dict:
    """The closed-loop test of Figs 2.10–2.12 with the SMO (state feedback) or the NESO (ADRC).

    Parameters
    ----------
    name : str
        "SMO" or "NESO" ("HGO", "LESO" also work: state feedback like the SMO loop).
    bandwidth : float
    condition : str
        "nominal", "friction" or "sinusoid".
    noise : ndarray
    t_end : float

    Returns
    -------
    dict
        ``t``, ``r`` (reference), ``y`` (plant position), ``e`` = r − y, ``u`` (control at the grid
        times), ``x`` (plant state), ``est``.
    """
    plant = PLANTS[condition]
    N = _n_steps(t_end)
    v = _noise_per_step(noise, N)
    t = H * np.arange(N + 1)
    r_grid = np.stack(trapezoid(t), axis=1)
    kp, kd = OMEGA_C ** 2, 2 * OMEGA_C
    if name == "NESO":
        ts = _stage_times(N)
        ref = np.stack(trapezoid(ts), axis=2)
        X, _ = simulate_neso(plant, bandwidth, v, ref=ref, dist=disturbance(ts, condition))
        est = X[:, 2:5]
        u = (r_grid[:, 2] + kp * (r_grid[:, 0] - est[:, 0]) + kd * (r_grid[:, 1] - est[:, 1]) - est[:, 2]) / NOMINAL.b
    else:
        obs = _linear_observer(name, bandwidth)
        a, b = NOMINAL.a, NOMINAL.b
        fb = np.zeros(obs.F.shape[0])
        fb[:2] = np.array([-kp, a - kd]) / b
        A, Gam, K = _joint_linear(plant, obs, fb)
        tn = (H * np.arange(N))[:, None] + H * _GL_C[None, :]
        rn = trapezoid(tn)
        uff = (rn[2] + kp * rn[0] + kd * rn[1]) / b
        w = np.zeros((N, 3, A.shape[0]))
        w[:, :, 1] = plant.b * (uff + disturbance(tn, condition))
        w[:, :, 2:] = uff[:, :, None] * obs.Gu + (v[:, None, None] * obs.Gy)
        X, _ = simulate_linear_sign(A, Gam, K, np.zeros(A.shape[0]), H, w, _c_end(plant, obs, v))
        est = X[:, 2:]
        u = (r_grid[:, 2] + kp * r_grid[:, 0] + kd * r_grid[:, 1]) / b + est[:, :2] @ fb[:2]
    return dict(t=t, r=r_grid[:, 0], y=X[:, 0], e=r_grid[:, 0] - X[:, 0], u=u, x=X[:, :2], est=est)


def settling_time(t: np.ndarray, e: np.ndarray, band: float) -> float:
    """The last time |e| exceeds ``band`` (0 if never): after it the error stays inside.

    Parameters
    ----------
    t, e : ndarray
    band : float

    Returns
    -------
    float
    """
    out = np.nonzero(np.abs(e) > band)[0]
    return 0.0 if not out.size else float(t[min(out[-1] + 1, len(t) - 1)])


# ------------------------------------------------------------------ measurements
def _tuning(noise: np.ndarray) -> dict:
    """The equal-noise rule: HGO at OMEGA_HGO, the others solved to its noise-only velocity RMS."""
    target = noise_only_rms("HGO", OMEGA_HGO, noise)[1]
    bw = {"HGO": OMEGA_HGO}
    achieved = {"HGO": target}
    for name in ("SMO", "NESO", "LESO"):
        bw[name], achieved[name] = tune_equal_noise(name, target, noise)
    pos = {name: noise_only_rms(name, bw[name], noise)[0] for name in OBSERVERS}
    return dict(target=target, bandwidth=bw, vel_rms=achieved, pos_rms=pos)


def _open_metrics(runs: dict, quiet: dict, clean: dict, tune: dict) -> dict:
    """RMS errors per observer and condition (whole run, steady window), the part the noise does not
    explain, settling times of the noise-free nominal runs."""
    out = {}
    for cond, by in runs.items():
        for name, r in by.items():
            t = r["t"]
            out[(cond, name)] = dict(
                pos=rms(t, r["e_pos"]), vel=rms(t, r["e_vel"]),
                pos_ss=rms(t, r["e_pos"], SS_WINDOW), vel_ss=rms(t, r["e_vel"], SS_WINDOW),
                pos_peak=float(np.max(np.abs(r["e_pos"]))), vel_peak=float(np.max(np.abs(r["e_vel"]))),
                sliding=r["sliding"])
    for name, q in quiet.items():
        r = runs["nominal"][name]
        m = out[("nominal", name)]
        m["pos_unexplained"] = rms(r["t"], r["e_pos"] - q["e_pos"], SS_WINDOW) / rms(q["t"], q["e_pos"], SS_WINDOW)
        m["vel_unexplained"] = rms(r["t"], r["e_vel"] - q["e_vel"], SS_WINDOW) / rms(q["t"], q["e_vel"], SS_WINDOW)
        c = clean[name]
        m["t_settle"] = settling_time(c["t"], c["e_vel"], tune["target"])
    for name in OBSERVERS:
        out[("aggregate", name)] = {k: float(np.sqrt(np.mean([out[(c, name)][k] ** 2 for c in OPEN_CONDITIONS])))
                                    for k in ("pos", "vel")}
    return out


def _neso_fal_activity(noise: np.ndarray, omega: float) -> dict:
    """Fraction of steps on which the NESO's error |e| = |z1 − y_m| exceeds δ (fal nonlinear), per condition."""
    N = _n_steps(T_OPEN)
    v = _noise_per_step(noise, N)
    out = {}
    for cond in OPEN_CONDITIONS:
        X, _ = simulate_neso(PLANTS[cond], omega, v, u=U_STEP)
        e = X[1:, 2] - X[1:, 0] - v
        out[cond] = float(np.mean(np.abs(e) > FAL_DELTA))
    return out


def _closed_metrics(cl: dict) -> dict:
    return {(cond, name): dict(rms=rms(r["t"], r["e"]), peak=float(np.max(np.abs(r["e"]))),
                               final=float(np.mean(np.abs(r["e"][r["t"] >= T_CLOSED - 0.5]))),
                               u_peak=float(np.max(np.abs(r["u"]))))
            for cond, by in cl.items() for name, r in by.items()}


# ------------------------------------------------------------------ claims
_OL_DEPS = tuple(f"{CHAPTER}.{k}" for k in ("plant", "noise", "step", "initial", "hgo", "smo", "neso",
                                             "equal_noise", "integration", "metrics"))
_CL_DEPS = tuple(f"{CHAPTER}.{k}" for k in ("plant", "noise", "initial", "smo", "neso", "equal_noise", "controller",
                                             "profile", "integration", "metrics"))
_COMPS = ("pos", "vel")


def _claim(ok: bool, display: str, test: str, deps) -> Recomputed:
    return Recomputed(bool(ok), display=display, depends_on=tuple(deps), note=f"Test: {test} {SUBSTITUTE}")


def _small(x: float) -> str:
    """A ratio that is zero up to rounding for the linear observers (superposition) is shown as a bound,
    so that the text does not depend on the BLAS build."""
    return fmt_num(x, 2) if x >= DISPLAY_FLOOR else f"<{DISPLAY_FLOOR:g}"


def _spread(values) -> float:
    values = list(values)
    return max(values) / min(values)


def _ratios(m, cond, num, den) -> dict:
    return {c: m[(cond, num)][c] / m[(cond, den)][c] for c in _COMPS}


def _fmt_ratios(label: str, r: dict) -> str:
    return f"{label}: position {fmt_num(r['pos'], 3)}, velocity {fmt_num(r['vel'], 3)}"


def _open_claims(m: dict, tune: dict) -> dict:
    P = f"{CHAPTER}."
    obs3 = THESIS_OBSERVERS
    # Fig. 2.6, nominal plant
    well = all(m[("nominal", o)][f"{c}_unexplained"] <= NOISE_EXPLAINED for o in obs3 for c in _COMPS)
    acc = {c: _spread(m[("nominal", o)][f"{c}_ss"] for o in obs3) for c in _COMPS}
    sens = {"pos": _spread(tune["pos_rms"][o] for o in obs3), "vel": _spread(tune["vel_rms"][o] for o in obs3)}
    steady_ok = well and all(v <= ROUGHLY_SAME for v in (*acc.values(), *sens.values()))
    unexpl = ", ".join(f"{o} {_small(m[('nominal', o)]['pos_unexplained'])}/{_small(m[('nominal', o)]['vel_unexplained'])}"
                       for o in obs3)
    rc = {P + "ol_nominal_steady": _claim(
        steady_ok,
        f"unexplained/noise RMS (position/velocity): {unexpl}; spread of steady RMS errors: position "
        f"{fmt_num(acc['pos'], 3)}, velocity {fmt_num(acc['vel'], 3)}; spread of noise-only RMS: position "
        f"{fmt_num(sens['pos'], 3)}, velocity {fmt_num(sens['vel'], 3)} (velocity equalised by the tuning rule)",
        f"in steady state ({SS_WINDOW[0]:g}-{SS_WINDOW[1]:g} s) the error not explained by the noise is below "
        f"{NOISE_EXPLAINED:g} of the noise-only RMS for every observer and both states ('perform well'), and the largest "
        f"over smallest steady RMS error and noise-only RMS are at most {ROUGHLY_SAME:g} for both states ('roughly the "
        "same'). The velocity noise-only RMS is equal by the tuning rule, so the independent content is the rest.",
        _OL_DEPS)}
    ts = {o: m[("nominal", o)]["t_settle"] for o in obs3}
    rc[P + "ol_nominal_neso_slower"] = _claim(
        ts["NESO"] > max(ts["HGO"], ts["SMO"]) + SETTLE_MARGIN,
        "settling times (noise-free runs, band = common noise RMS " + fmt_num(tune["target"], 3) + " rad/s): "
        + ", ".join(f"{o} {fmt_num(ts[o], 4)} s" for o in obs3),
        f"the NESO's velocity-error settling time exceeds the HGO's and the SMO's by more than {SETTLE_MARGIN:g} s.",
        _OL_DEPS)
    # Fig. 2.7, Coulomb friction
    fr = {o: _ratios(m, "friction", "HGO", o) for o in ("NESO", "SMO")}
    rc[P + "ol_friction_much_more_robust"] = _claim(
        all(v > MUCH for r in fr.values() for v in r.values()),
        "; ".join(_fmt_ratios(f"HGO/{o} RMS error", fr[o]) for o in fr),
        f"with the friction, the HGO's RMS position and velocity errors over the run exceed both the NESO's and the "
        f"SMO's by more than a factor {MUCH:g} ('much more robust').", _OL_DEPS + (f"{CHAPTER}.friction",))
    # Fig. 2.8, doubled inertia
    ine = {c: {o: m[("inertia", o)][c] for o in obs3} for c in _COMPS}
    close = {c: ine[c]["SMO"] / ine[c]["NESO"] for c in _COMPS}
    best = all(ine[c]["NESO"] < min(ine[c]["SMO"], ine[c]["HGO"]) and ine[c]["SMO"] < ine[c]["HGO"] for c in _COMPS)
    shown = "; ".join(f"{c}: " + ", ".join(f"{o} {fmt_num(ine[c][o], 3)}" for o in obs3) for c in _COMPS)
    rc[P + "ol_inertia_neso_best"] = _claim(
        best and all(v <= VERY_CLOSE for v in close.values()),
        f"RMS errors (rad, rad/s) {shown}; SMO/NESO: position {fmt_num(close['pos'], 3)}, velocity "
        f"{fmt_num(close['vel'], 3)}",
        f"with doubled inertia the NESO has the smallest RMS position and velocity error, the SMO the second smallest, "
        f"and the SMO's is within a factor {VERY_CLOSE:g} of the NESO's ('very closely followed').",
        _OL_DEPS + (f"{CHAPTER}.inertia",))
    spread_i = {c: _spread(ine[c].values()) for c in _COMPS}
    rc[P + "ol_inertia_similar"] = _claim(
        all(v <= ROUGHLY_SAME for v in spread_i.values()),
        f"largest/smallest RMS error: position {fmt_num(spread_i['pos'], 3)}, velocity {fmt_num(spread_i['vel'], 3)}",
        f"with doubled inertia the largest over smallest RMS error of the three is at most {ROUGHLY_SAME:g} for both "
        "states ('very similar trajectories').", _OL_DEPS + (f"{CHAPTER}.inertia",))
    agg = {o: _ratios(m, "aggregate", "HGO", o) for o in ("NESO", "SMO")}
    rc[P + "ol_smo_neso_better"] = _claim(
        all(v > 1.0 for r in agg.values() for v in r.values()),
        "; ".join(_fmt_ratios(f"HGO/{o} aggregate RMS", agg[o]) for o in agg),
        "over the three open-loop tests (RMS of the three RMS errors) the HGO's position and velocity errors exceed "
        "both the NESO's and the SMO's ('better').", _OL_DEPS + (f"{CHAPTER}.friction", f"{CHAPTER}.inertia"))
    rc[P + "concl_much_better"] = _claim(
        all(v > MUCH for r in agg.values() for v in r.values()),
        "; ".join(_fmt_ratios(f"HGO/{o} aggregate RMS", agg[o]) for o in agg),
        f"over the three open-loop tests the HGO's aggregate position and velocity errors exceed both the NESO's and the "
        f"SMO's by more than a factor {MUCH:g} ('much better').", _OL_DEPS + (f"{CHAPTER}.friction", f"{CHAPTER}.inertia"))
    rc[P + "concl_slightly_stronger"] = _claim(
        all(1.0 < v <= MUCH for r in fr.values() for v in r.values()),
        "; ".join(_fmt_ratios(f"HGO/{o} RMS error with friction", fr[o]) for o in fr),
        f"with the friction (the open-loop external disturbance; the HGO is not in the closed-loop tests) the HGO's "
        f"position and velocity errors exceed the NESO's and the SMO's by a factor between 1 and {MUCH:g} ('slightly "
        "stronger'). This and ol_friction_much_more_robust test the same ratios against exclusive ranges: at most one "
        "can be REPRODUCED.", _OL_DEPS + (f"{CHAPTER}.friction",))
    sup = {(cond, o): _ratios(m, cond, o, "NESO") for cond in ("friction", "inertia") for o in ("HGO", "SMO")}
    rc[P + "abstract_eso_superior"] = _claim(
        all(v > MUCH for r in sup.values() for v in r.values()),
        "; ".join(_fmt_ratios(f"{o}/NESO ({cond})", r) for (cond, o), r in sup.items()),
        f"in the dynamic-uncertainty (inertia) and disturbance (friction) tests, the HGO's and the SMO's RMS position "
        f"and velocity errors exceed the NESO's by more than {MUCH:g} ('much superior'). 'Sensor noise' cannot be "
        "tested: the comparison makes the noise sensitivities equal by design, as the thesis says it did.",
        _OL_DEPS + (f"{CHAPTER}.friction", f"{CHAPTER}.inertia"))
    return rc


def _data_entries() -> dict:
    """The test data the thesis prints, as used (uncounted entries)."""
    P = f"{CHAPTER}."
    return {
        P + "data_coulomb": Recomputed(
            PLANTS["friction"].coulomb,
            display=f"{fmt_num(PLANTS['friction'].coulomb)} N m, i.e. b F_c = {fmt_num(NOMINAL.b * COULOMB)} rad/s^2 "
                    f"with J = {fmt_num(J_NOM)} kg m^2", depends_on=(f"{CHAPTER}.plant", f"{CHAPTER}.friction"),
            note=f"Used as printed, on the substitute plant. {SUBSTITUTE}"),
        P + "data_inertia": Recomputed(
            PLANTS["inertia"].J / J_NOM - 1.0,
            display=f"J = {fmt_num(PLANTS['inertia'].J)} kg m^2 = {fmt_num(PLANTS['inertia'].J / J_NOM)} x nominal",
            depends_on=(f"{CHAPTER}.plant", f"{CHAPTER}.inertia"),
            note=f"Used as printed, on the substitute plant. {SUBSTITUTE}"),
    }


def _closed_claims(cm: dict) -> dict:
    P = f"{CHAPTER}."
    nom = _spread(cm[("nominal", o)]["rms"] for o in ("SMO", "NESO"))
    rc = {P + "cl_nominal_similar": _claim(
        nom <= ROUGHLY_SAME,
        f"RMS tracking error: SMO loop {fmt_num(cm[('nominal', 'SMO')]['rms'], 3)} rad, NESO loop "
        f"{fmt_num(cm[('nominal', 'NESO')]['rms'], 3)} rad (larger/smaller {fmt_num(nom, 3)})",
        f"for the nominal plant the larger over the smaller RMS tracking error r - y of the two loops is at most "
        f"{ROUGHLY_SAME:g} ('similar output responses').", _CL_DEPS)}
    for cond, cid, dep in (("friction", "cl_friction_neso_robust", "friction"),
                           ("sinusoid", "cl_disturbance_neso_robust", "disturbance")):
        ratio = cm[(cond, "SMO")]["rms"] / cm[(cond, "NESO")]["rms"]
        rc[P + cid] = _claim(
            ratio > ROUGHLY_SAME,
            f"RMS tracking error: SMO loop {fmt_num(cm[(cond, 'SMO')]['rms'], 3)} rad, NESO loop "
            f"{fmt_num(cm[(cond, 'NESO')]['rms'], 3)} rad (SMO/NESO {fmt_num(ratio, 3)})",
            f"with the {'Coulomb friction' if cond == 'friction' else 'sinusoidal disturbance'} the SMO loop's RMS "
            f"tracking error exceeds the NESO loop's by more than {ROUGHLY_SAME:g} (no longer 'similar': the "
            "differences 'become apparent', in the NESO's favour).", _CL_DEPS + (f"{CHAPTER}.{dep}",))
    return rc


# ------------------------------------------------------------------ figures, findings, run
_SUB_CAPTION = ("Regenerated on substitute data, not the data of [48] (which could not be found): MathWorks DC-motor "
                "plant, 1 mrad white noise, observers tuned to equal noise sensitivity (see the assumptions).")


def _figures() -> list[FigureSpec]:
    ol = (f"{CHAPTER}.plant", f"{CHAPTER}.noise", f"{CHAPTER}.step", f"{CHAPTER}.initial", f"{CHAPTER}.hgo",
          f"{CHAPTER}.smo", f"{CHAPTER}.neso", f"{CHAPTER}.leso", f"{CHAPTER}.equal_noise", f"{CHAPTER}.integration")
    cl = (f"{CHAPTER}.plant", f"{CHAPTER}.noise", f"{CHAPTER}.smo", f"{CHAPTER}.neso", f"{CHAPTER}.equal_noise",
          f"{CHAPTER}.controller", f"{CHAPTER}.profile", f"{CHAPTER}.integration")
    P = f"{CHAPTER}."
    what = ("(a) position and (b) velocity estimation errors (estimate minus plant) of the HGO, SMO and NESO "
            f"(and, beyond the thesis, the linear ESO, grey) for the step u = {U_STEP:g} N m")
    loops = ("closed-loop responses with the SMO (state feedback) and the NESO (ADRC) on the trapezoidal profile: "
             "(a) position and reference, (b) tracking error r - y, (c) control torque")
    return [
        FigureSpec("fig2_6", f"Figure 2.6 (estimation error, nominal plant). {_SUB_CAPTION} Shown: {what}, nominal plant.",
                   (P + "ol_nominal_steady", P + "ol_nominal_neso_slower", P + "ol_smo_neso_better"), ol),
        FigureSpec("fig2_7", f"Figure 2.7 (estimation error with {COULOMB:g} N m Coulomb friction). {_SUB_CAPTION} "
                   f"Shown: {what}, with Coulomb friction.",
                   (P + "ol_friction_much_more_robust", P + "concl_slightly_stronger", P + "abstract_eso_superior"),
                   ol + (P + "friction",)),
        FigureSpec("fig2_8", f"Figure 2.8 (estimation error with 100 % more inertia). {_SUB_CAPTION} Shown: {what}, "
                   "inertia doubled (the observers keep the nominal model).",
                   (P + "ol_inertia_neso_best", P + "ol_inertia_similar", P + "abstract_eso_superior"),
                   ol + (P + "inertia",)),
        FigureSpec("fig2_10", f"Figure 2.10 (nominal responses of the control systems). {_SUB_CAPTION} Shown: {loops}, "
                   "nominal plant.", (P + "cl_nominal_similar",), cl),
        FigureSpec("fig2_11", f"Figure 2.11 (with {COULOMB:g} N m Coulomb friction). {_SUB_CAPTION} Shown: {loops}, with "
                   "Coulomb friction.", (P + "cl_friction_neso_robust",), cl + (P + "friction",)),
        FigureSpec("fig2_12", f"Figure 2.12 (with a sinusoidal disturbance). {_SUB_CAPTION} Shown: {loops}, with the "
                   f"load torque {DIST_AMP:g} sin(2 pi {DIST_FREQ:g} t) N m.", (P + "cl_disturbance_neso_robust",),
                   cl + (P + "disturbance",)),
    ]


def _gains_text(tune: dict) -> str:
    bw = tune["bandwidth"]
    s, n, l = smo(bw["SMO"]).params, neso_gains(bw["NESO"]), leso(bw["LESO"]).params
    return (f"HGO eps = {fmt_num(1 / bw['HGO'], 4)} s (h1 = {fmt_num(2 * bw['HGO'], 4)}, h2 = {fmt_num(bw['HGO'] ** 2, 4)}); "
            f"SMO lambda = {fmt_num(s['lambda'], 4)} rad/s (L1 = {fmt_num(s['L1'], 4)}, M = {fmt_num(s['M'], 3)} rad/s); "
            f"NESO w = {fmt_num(bw['NESO'], 4)} rad/s (beta1 = {fmt_num(n[0], 4)}, beta2 = {fmt_num(n[1], 4)}, "
            f"beta3 = {fmt_num(n[2], 4)}, delta = {fmt_num(FAL_DELTA, 3)} rad, b0 = {fmt_num(NOMINAL.b, 3)}); "
            f"LESO w = {fmt_num(l['omega'], 4)} rad/s")


def _near_thresholds(m: dict, cm: dict, margin: float = 0.1) -> list[str]:
    """The measured ratios that lie within ``margin`` (relative) of the threshold they are compared with."""
    pairs = []
    for o in ("NESO", "SMO"):
        for c in _COMPS:
            pairs += [(f"HGO/{o} {c} (friction)", m[("friction", "HGO")][c] / m[("friction", o)][c], (MUCH, 1.0)),
                      (f"HGO/{o} {c} (aggregate)", m[("aggregate", "HGO")][c] / m[("aggregate", o)][c], (MUCH, 1.0))]
    for c in _COMPS:
        pairs.append((f"SMO/NESO {c} (inertia)", m[("inertia", "SMO")][c] / m[("inertia", "NESO")][c], (VERY_CLOSE, 1.0)))
    for cond in CLOSED_CONDITIONS:
        pairs.append((f"SMO/NESO tracking ({cond})", cm[(cond, "SMO")]["rms"] / cm[(cond, "NESO")]["rms"],
                      (ROUGHLY_SAME, 1 / ROUGHLY_SAME)))
    return [f"{lab} = {fmt_num(r, 3)} (threshold {fmt_num(th, 3)})" for lab, r, ths in pairs for th in ths
            if abs(r / th - 1.0) <= margin]


def _findings(tune, m, cm, fal_active) -> list[str]:
    obs = OBSERVERS
    noise_tab = ", ".join(f"{o} {fmt_num(tune['vel_rms'][o], 4)} rad/s / {fmt_num(tune['pos_rms'][o], 3)} rad" for o in obs)
    rows = []
    for cond in OPEN_CONDITIONS:
        rows.append(f"{cond}: " + ", ".join(f"{o} {fmt_num(m[(cond, o)]['pos'], 3)}/{fmt_num(m[(cond, o)]['vel'], 3)}"
                                            for o in obs))
    cl = "; ".join(f"{c}: SMO {fmt_num(cm[(c, 'SMO')]['rms'], 3)} (peak {fmt_num(cm[(c, 'SMO')]['peak'], 3)}), NESO "
                   f"{fmt_num(cm[(c, 'NESO')]['rms'], 3)} (peak {fmt_num(cm[(c, 'NESO')]['peak'], 3)})"
                   for c in CLOSED_CONDITIONS)
    slid = ", ".join(f"{c} {fmt_num(100 * m[(c, 'SMO')]['sliding'], 4)} %" for c in OPEN_CONDITIONS)
    return [
        f"**§2.3.5 on substitute data.** {SUBSTITUTE} The equal-noise rule of [48] ('parameters adjusted so that "
        f"their sensitivities to the measurement noise are roughly the same') was applied exactly, on velocity: "
        f"{_gains_text(tune)}. Noise-only steady RMS errors (velocity / position): {noise_tab}. The SMO slides on "
        f"y_m, so its position estimate carries the measurement noise ({fmt_num(NOISE_STD, 3)} rad RMS) whatever "
        f"lambda; fraction of steps on the sliding surface in the open-loop tests: {slid}.",
        "**Open-loop RMS errors over the run** (position rad / velocity rad/s): " + "; ".join(rows) + ". Settling times "
        "of the noise-free nominal runs: " + ", ".join(f"{o} {fmt_num(m[('nominal', o)]['t_settle'], 4)} s" for o in obs)
        + ". The fal nonlinearity of the NESO is active (|z1 - y_m| > delta) on "
        + ", ".join(f"{fmt_num(100 * v, 3)} % ({c})" for c, v in fal_active.items())
        + " of the steps. NESO/LESO RMS velocity error: "
        + ", ".join(f"{c} {fmt_num(m[(c, 'NESO')]['vel'] / m[(c, 'LESO')]['vel'], 3)}" for c in OPEN_CONDITIONS)
        + ": with gains that equal the linear ESO's inside the linear segment (and the same noise sensitivity), fal "
        "lowers the gain on larger errors, so here it lengthens the transients instead of shortening them.",
        f"**Closed loop** (RMS and peak of r - y, rad): {cl}. The SMO loop has no estimate of the disturbance, so a "
        "load torque or friction is rejected only by the PD gains (static error of order b d/kp); the NESO's extended "
        "state z3 estimates it and the ADRC law cancels it. The advantage therefore comes from the structures "
        "compared (observer with vs without an extended state); its size depends on how fast the NESO is against the "
        f"loop (here w = {fmt_num(tune['bandwidth']['NESO'], 3)} rad/s against wc = {OMEGA_C:g} rad/s), and in the "
        "nominal case the NESO's lag in tracking f = -a y' costs it what the SMO loop gets from the exact model.",
        "**Output responses vs tracking errors.** Largest |y_SMO - y_NESO| over the closed-loop runs: "
        + ", ".join(f"{c} {fmt_num(cm['output_gap'][c], 3)} rad" for c in CLOSED_CONDITIONS)
        + f" against a travel of {PROFILE['distance']:g} rad (at most "
        f"{fmt_num(100 * max(cm['output_gap'].values()) / PROFILE['distance'], 2)} % of it): plotted outputs are close "
        "even where the tracking errors (the claims' measure, fixed in advance) differ by large factors. Ratios within "
        "10 % of the "
        "threshold they are compared with (verdicts that a small change of data could flip): "
        + ("; ".join(_near_thresholds(m, cm)) or "none") + ".",
        "**The two conclusions differ in strength.** Conclusion 1 says NESO and SMO are 'much better' state estimators "
        "than the HGO; conclusion 2 says that, with disturbances, they 'appeared to perform slightly stronger'. Both "
        "were tested with the same ratios (claims concl_much_better, concl_slightly_stronger, "
        "ol_friction_much_more_robust); on one data set at most one of 'much' (> 2) and 'slightly' (1 to 2) can hold.",
    ]


def run() -> ChapterResult:
    """§2.3.5 regenerated on substitute data: tuning, open- and closed-loop tests, claims.

    Returns
    -------
    ChapterResult
        chapter ``"ch2_comparison"``; ``data`` holds what Figs 2.6–2.8 and 2.10–2.12 draw.
    """
    noise = noise_record(int(round(max(T_OPEN, T_CLOSED) / NOISE_TS)))
    tune = _tuning(noise)
    bw = tune["bandwidth"]
    runs = {c: {o: open_loop_run(o, bw[o], PLANTS[c], noise) for o in OBSERVERS} for c in OPEN_CONDITIONS}
    quiet = {o: open_loop_run_at_rest(o, bw[o], noise) for o in OBSERVERS}
    clean = {o: open_loop_run(o, bw[o], NOMINAL, None) for o in OBSERVERS}
    m = _open_metrics(runs, quiet, clean, tune)
    cl = {c: {o: closed_loop_run(o, bw[o], c, noise) for o in ("SMO", "NESO")} for c in CLOSED_CONDITIONS}
    cm = _closed_metrics(cl)
    fal_active = _neso_fal_activity(noise, bw["NESO"])
    rc = {**_open_claims(m, tune), **_closed_claims(cm), **_data_entries()}
    cm["output_gap"] = {c: float(np.max(np.abs(cl[c]["SMO"]["y"] - cl[c]["NESO"]["y"]))) for c in CLOSED_CONDITIONS}
    k = slice(None, None, STEPS_PER_SAMPLE)  # the figures get one point per noise sample
    data = dict(
        open={c: dict(t=runs[c]["HGO"]["t"][k], **{o: dict(e_pos=runs[c][o]["e_pos"][k], e_vel=runs[c][o]["e_vel"][k])
                                                     for o in OBSERVERS}) for c in OPEN_CONDITIONS},
        closed={c: dict(t=cl[c]["SMO"]["t"][k], r=cl[c]["SMO"]["r"][k],
                        **{o: dict(y=cl[c][o]["y"][k], e=cl[c][o]["e"][k], u=cl[c][o]["u"][k]) for o in ("SMO", "NESO")})
                for c in CLOSED_CONDITIONS},
        tuning=tune, metrics=m, closed_metrics=cm, fal_active=fal_active, gains=_gains_text(tune),
        observers=THESIS_OBSERVERS, extra_observers=("LESO",), noise_std=NOISE_STD)
    return ChapterResult(CHAPTER, "§2.3.5: comparison of advanced observers (after [48]), on substitute data", rc,
                         ASSUMPTIONS, _figures(), _findings(tune, m, cm, fal_active), data=data)
