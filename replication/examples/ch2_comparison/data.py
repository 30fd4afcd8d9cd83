"""Every number of the §2.3.5 comparison study, fixed before any run (see ``ASSUMPTIONS``): the
substitute plant, noise and integration grid, observer and controller choices, test signals and the
thresholds that turn measured numbers into verdicts; the plant model itself."""

from __future__ import annotations

from dataclasses import dataclass, replace

__all__ = [
    "CHAPTER",
    "SUBSTITUTE",
    "Plant",
    "NOMINAL",
    "PLANTS",
    "OBSERVERS",
    "THESIS_OBSERVERS",
    "OPEN_CONDITIONS",
    "CLOSED_CONDITIONS",
    "H",
    "STEPS_PER_SAMPLE",
    "NOISE_TS",
    "NOISE_STD",
    "ROUGHLY_SAME",
    "MUCH",
    "VERY_CLOSE",
]

CHAPTER = "ch2_comparison"
SUBSTITUTE = (
    "Replication on substitute data: the plant, gains, noise and test signals of [48] are not available "
    "(only its abstract), so the plant is the MathWorks DC-motor example and every other value is an "
    "assumption of this suite; a DIFFERS verdict here is not an erratum of the thesis."
)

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
PLANTS = {
    "nominal": NOMINAL,
    "friction": replace(NOMINAL, coulomb=COULOMB),
    "inertia": replace(NOMINAL, J=INERTIA_FACTOR * J_NOM),
    "sinusoid": NOMINAL,
}
