"""The text of the §2.3.5 chapter: figure specifications, the tuned gains, the findings."""

from __future__ import annotations

from ...formatting import fmt_num
from .._common import FigureSpec
from .claims import COMPONENTS
from .data import (
    CHAPTER,
    CLOSED_CONDITIONS,
    COULOMB,
    DIST_AMP,
    DIST_FREQ,
    FAL_DELTA,
    MUCH,
    NOISE_STD,
    NOMINAL,
    OBSERVERS,
    OMEGA_C,
    OPEN_CONDITIONS,
    PROFILE,
    ROUGHLY_SAME,
    SUBSTITUTE,
    U_STEP,
    VERY_CLOSE,
)
from .observers import leso, neso_gains, smo

__all__ = ["figures", "gains_text", "findings"]

# ------------------------------------------------------------------ figures, findings, run
_SUB_CAPTION = (
    "Regenerated on substitute data, not the data of [48] (which could not be found): MathWorks DC-motor "
    "plant, 1 mrad white noise, observers tuned to equal noise sensitivity (see the assumptions)."
)


def figures() -> list[FigureSpec]:
    """Figs 2.6–2.8 and 2.10–2.12: captions, the claims each shows, the assumptions it rests on.

    Returns
    -------
    list of FigureSpec
    """
    ol = (
        f"{CHAPTER}.plant",
        f"{CHAPTER}.noise",
        f"{CHAPTER}.step",
        f"{CHAPTER}.initial",
        f"{CHAPTER}.hgo",
        f"{CHAPTER}.smo",
        f"{CHAPTER}.neso",
        f"{CHAPTER}.leso",
        f"{CHAPTER}.equal_noise",
        f"{CHAPTER}.integration",
    )
    cl = (
        f"{CHAPTER}.plant",
        f"{CHAPTER}.noise",
        f"{CHAPTER}.smo",
        f"{CHAPTER}.neso",
        f"{CHAPTER}.equal_noise",
        f"{CHAPTER}.controller",
        f"{CHAPTER}.profile",
        f"{CHAPTER}.integration",
    )
    P = f"{CHAPTER}."
    what = (
        "(a) position and (b) velocity estimation errors (estimate minus plant) of the HGO, SMO and NESO "
        f"(and, beyond the thesis, the linear ESO, grey) for the step u = {U_STEP:g} N m"
    )
    loops = (
        "closed-loop responses with the SMO (state feedback) and the NESO (ADRC) on the trapezoidal profile: "
        "(a) position and reference, (b) tracking error r - y, (c) control torque"
    )
    return [
        FigureSpec(
            "fig2_6",
            f"Figure 2.6 (estimation error, nominal plant). {_SUB_CAPTION} Shown: {what}, nominal plant.",
            (P + "ol_nominal_steady", P + "ol_nominal_neso_slower", P + "ol_smo_neso_better"),
            ol,
        ),
        FigureSpec(
            "fig2_7",
            f"Figure 2.7 (estimation error with {COULOMB:g} N m Coulomb friction). {_SUB_CAPTION} "
            f"Shown: {what}, with Coulomb friction.",
            (P + "ol_friction_much_more_robust", P + "concl_slightly_stronger", P + "abstract_eso_superior"),
            ol + (P + "friction",),
        ),
        FigureSpec(
            "fig2_8",
            f"Figure 2.8 (estimation error with 100 % more inertia). {_SUB_CAPTION} Shown: {what}, "
            "inertia doubled (the observers keep the nominal model).",
            (P + "ol_inertia_neso_best", P + "ol_inertia_similar", P + "abstract_eso_superior"),
            ol + (P + "inertia",),
        ),
        FigureSpec(
            "fig2_10",
            f"Figure 2.10 (nominal responses of the control systems). {_SUB_CAPTION} Shown: {loops}, nominal plant.",
            (P + "cl_nominal_similar",),
            cl,
        ),
        FigureSpec(
            "fig2_11",
            f"Figure 2.11 (with {COULOMB:g} N m Coulomb friction). {_SUB_CAPTION} Shown: {loops}, with "
            "Coulomb friction.",
            (P + "cl_friction_neso_robust",),
            cl + (P + "friction",),
        ),
        FigureSpec(
            "fig2_12",
            f"Figure 2.12 (with a sinusoidal disturbance). {_SUB_CAPTION} Shown: {loops}, with the "
            f"load torque {DIST_AMP:g} sin(2 pi {DIST_FREQ:g} t) N m.",
            (P + "cl_disturbance_neso_robust",),
            cl + (P + "disturbance",),
        ),
    ]


def gains_text(tune: dict) -> str:
    """The tuned observer parameters as one line of text.

    Parameters
    ----------
    tune : dict
        :func:`~.tuning.equal_noise_rule` result.

    Returns
    -------
    str
    """
    bw = tune["bandwidth"]
    s, n, l = smo(bw["SMO"]).params, neso_gains(bw["NESO"]), leso(bw["LESO"]).params
    return (
        f"HGO eps = {fmt_num(1 / bw['HGO'], 4)} s (h1 = {fmt_num(2 * bw['HGO'], 4)}, h2 = {fmt_num(bw['HGO'] ** 2, 4)}); "
        f"SMO lambda = {fmt_num(s['lambda'], 4)} rad/s (L1 = {fmt_num(s['L1'], 4)}, M = {fmt_num(s['M'], 3)} rad/s); "
        f"NESO w = {fmt_num(bw['NESO'], 4)} rad/s (beta1 = {fmt_num(n[0], 4)}, beta2 = {fmt_num(n[1], 4)}, "
        f"beta3 = {fmt_num(n[2], 4)}, delta = {fmt_num(FAL_DELTA, 3)} rad, b0 = {fmt_num(NOMINAL.b, 3)}); "
        f"LESO w = {fmt_num(l['omega'], 4)} rad/s"
    )


def _near_thresholds(m: dict, cm: dict, margin: float = 0.1) -> list[str]:
    """The measured ratios that lie within ``margin`` (relative) of the threshold they are compared with."""
    pairs = []
    for o in ("NESO", "SMO"):
        for c in COMPONENTS:
            pairs += [
                (f"HGO/{o} {c} (friction)", m[("friction", "HGO")][c] / m[("friction", o)][c], (MUCH, 1.0)),
                (f"HGO/{o} {c} (aggregate)", m[("aggregate", "HGO")][c] / m[("aggregate", o)][c], (MUCH, 1.0)),
            ]
    for c in COMPONENTS:
        pairs.append(
            (f"SMO/NESO {c} (inertia)", m[("inertia", "SMO")][c] / m[("inertia", "NESO")][c], (VERY_CLOSE, 1.0))
        )
    for cond in CLOSED_CONDITIONS:
        pairs.append(
            (
                f"SMO/NESO tracking ({cond})",
                cm[(cond, "SMO")]["rms"] / cm[(cond, "NESO")]["rms"],
                (ROUGHLY_SAME, 1 / ROUGHLY_SAME),
            )
        )
    return [
        f"{lab} = {fmt_num(r, 3)} (threshold {fmt_num(th, 3)})"
        for lab, r, ths in pairs
        for th in ths
        if abs(r / th - 1.0) <= margin
    ]


def findings(tune, m, cm, fal_active) -> list[str]:
    """The chapter's findings: the tuning, open- and closed-loop numbers, thresholds nearly met.

    Parameters
    ----------
    tune, m, cm, fal_active : dict
        :func:`~.tuning.equal_noise_rule`, :func:`~.metrics.open_metrics`, :func:`~.metrics.closed_metrics` and
        :func:`~.metrics.neso_fal_activity` results.

    Returns
    -------
    list of str
    """
    obs = OBSERVERS
    noise_tab = ", ".join(
        f"{o} {fmt_num(tune['vel_rms'][o], 4)} rad/s / {fmt_num(tune['pos_rms'][o], 3)} rad" for o in obs
    )
    rows = []
    for cond in OPEN_CONDITIONS:
        rows.append(
            f"{cond}: "
            + ", ".join(f"{o} {fmt_num(m[(cond, o)]['pos'], 3)}/{fmt_num(m[(cond, o)]['vel'], 3)}" for o in obs)
        )
    cl = "; ".join(
        f"{c}: SMO {fmt_num(cm[(c, 'SMO')]['rms'], 3)} (peak {fmt_num(cm[(c, 'SMO')]['peak'], 3)}), NESO "
        f"{fmt_num(cm[(c, 'NESO')]['rms'], 3)} (peak {fmt_num(cm[(c, 'NESO')]['peak'], 3)})"
        for c in CLOSED_CONDITIONS
    )
    slid = ", ".join(f"{c} {fmt_num(100 * m[(c, 'SMO')]['sliding'], 4)} %" for c in OPEN_CONDITIONS)
    return [
        f"**§2.3.5 on substitute data.** {SUBSTITUTE} The equal-noise rule of [48] ('parameters adjusted so that "
        f"their sensitivities to the measurement noise are roughly the same') was applied exactly, on velocity: "
        f"{gains_text(tune)}. Noise-only steady RMS errors (velocity / position): {noise_tab}. The SMO slides on "
        f"y_m, so its position estimate carries the measurement noise ({fmt_num(NOISE_STD, 3)} rad RMS) whatever "
        f"lambda; fraction of steps on the sliding surface in the open-loop tests: {slid}.",
        "**Open-loop RMS errors over the run** (position rad / velocity rad/s): "
        + "; ".join(rows)
        + ". Settling times "
        "of the noise-free nominal runs: "
        + ", ".join(f"{o} {fmt_num(m[('nominal', o)]['t_settle'], 4)} s" for o in obs)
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
        + ("; ".join(_near_thresholds(m, cm)) or "none")
        + ".",
        "**The two conclusions differ in strength.** Conclusion 1 says NESO and SMO are 'much better' state estimators "
        "than the HGO; conclusion 2 says that, with disturbances, they 'appeared to perform slightly stronger'. Both "
        "were tested with the same ratios (claims concl_much_better, concl_slightly_stronger, "
        "ol_friction_much_more_robust); on one data set at most one of 'much' (> 2) and 'slightly' (1 to 2) can hold.",
    ]
