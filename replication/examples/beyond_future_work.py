"""Beyond the thesis: §7.2's future work, built (issue 21).

§7.2 names two extensions this suite can carry out: "re-formulate all of the theories in the
discrete-time domain" and the "performance evaluation" of the sliding mode observers against
"standard Luenberger observers".  This part runs them and reports *findings* — the project's
own results, not thesis claims: nothing here is counted in the scoreboard (the entries of
``claims/beyond.toml`` are values the thesis does not print).

* **Discrete time** (:mod:`replication.domain`, :mod:`replication.observers.discrete`): the
  PMSM's ZOH model designed in discrete time; §6.4 sampled.
* **The discrete switching term** (:mod:`replication.simulate.discrete_sliding`): the reaching
  law's quasi-sliding band, proved and checked on the sampled PMSM (:mod:`.beyond_sampled`).
* **Sampled data**: the continuous observer run naively at sample time h against the discrete
  design of the ZOH model; where the naive one stops being accurate and where it diverges;
  Fig. 4.6's saw-tooth and App. C's "discretization chatter" as the band of Gao's law.
* **Performance evaluation** (:func:`replication.evaluation.compare`, :mod:`.beyond_evaluation`):
  SMFO, the functional Luenberger observer of the same order and the full-order Luenberger /
  unknown input observer on each class's example, under unknown inputs, noise and ±10 %
  parameter errors.
"""

from __future__ import annotations

import numpy as np

from ..claims import Recomputed
from ..errors import ObserverDoesNotExist
from ..evaluation import SCENARIOS
from ..formatting import fmt_num
from ..simulate import pmsm
from ..tolerances import NEGLIGIBLE_FRACTION, PERF_COMPARABLE_RATIO
from . import beyond_evaluation, beyond_sampled
from ._common import Assumption, ChapterResult, FigureSpec
from .ch4_design import GAMMA1

__all__ = ["CHAPTER", "ASSUMPTIONS", "FIGURES", "run", "sampled_descriptor", "comparison_table"]

CHAPTER = "beyond"
#: sample times at which §6.4's ZOH model is designed in discrete time
DESCRIPTOR_H = (0.01, 0.1, 1.0)
#: the evaluation's observers in table order
OBSERVERS = ("SMFO", "functional Luenberger", "full order")

ASSUMPTIONS = [
    Assumption(
        "beyond.plant",
        "Sampled-data and discrete-law studies: the PMSM's design model (4.57a) itself is the "
        "plant (per unit, t_base = 1.06 ms), held at the steady state of 1 pu speed with no load, the load "
        "step 0.2 pu at 80 pu; inputs held over each sample (a digital drive), Fig. 4.2's initial errors.",
        "With plant = model the discrete design's error is the reaching law's alone and every difference "
        "between the observers is due to sampling; the closed sensorless loop of Chapter 4 would mix in the "
        "controller's sampling.",
    ),
    Assumption(
        "beyond.naive",
        "The continuous observer 'implemented naively at sample time h' is its forward-Euler "
        "step, with its inputs held (also shown: the exact discretisation of the observer with held inputs).",
        "Forward Euler is the plain digital implementation of an ODE; the held-input discretisation is what "
        "c2d of the observer gives. Both keep the continuous sign term sgn(e_y[k]) over a sample.",
    ),
    Assumption(
        "beyond.law",
        "Discrete switching law: the equivalent-control step a = 0 (and Gao's a = 1/2 in the "
        "law study) with switching part sigma = Gamma1 h, Gamma1 = 0.0001 (§4.4.5); N22 of the discrete "
        "design at exp(-0.15 h), the ZOH image of the thesis' pole.",
        "sigma = Gamma1 h is what the continuous gain moves e_y in one sample; the ZOH image of -0.15 keeps the "
        "continuous design's speed of convergence.",
    ),
    Assumption(
        "beyond.eval",
        "Evaluation: each class's chapter example with its own inputs and initial conditions "
        "(§3.4: tau = 1, u = sin t; PMSM as above, load 0.2 pu at T/4; robot z = (x2, x3, x4) with g = 0.333; "
        "§6.4: its unknown input); noise band-limited (64 sinusoids up to 5 rad per time unit, seeded), "
        "std 0.01 (1e-3 pu for the PMSM's currents); a disturbance of 10 % of the input amplitude where the "
        "class has no unknown input; parameters: every state matrix (and g) scaled by 1 +- 10 %, for the "
        "PMSM R_s, L_d, L_q (§4.4.5's test).",
        "The thesis gives no evaluation protocol; these are the signals its own simulations use, and "
        "disturbances of a size that leaves every observer in its linear range.",
    ),
    Assumption(
        "beyond.poles",
        "Baselines: the functional Luenberger observer is the chapter's algebra without "
        "sliding part (all of N placed); its and the full-order observer's poles are their fixed modes and "
        "-rho (1, 1.5, 2, ...), rho the decay rate of the SMFO's slowest N22 mode; in Chapter 5 the LMI "
        "chooses them.",
        "No baseline is slower than the SMFO, so a comparison of accuracy is not one of bandwidth.",
    ),
]


# ------------------------------------------------------------------ discrete designs
def sampled_descriptor() -> dict:
    """§6.4's system sampled (ZOH) at DESCRIPTOR_H and designed in discrete time: h → outcome.

    Returns
    -------
    dict
        Each sample time h -> the outcome of the discrete-time design.
    """
    from ..domain import Domain, sample_system
    from ..observers import SPECS, discrete
    from .ch6_seventh_order import system

    out = {}
    for h in DESCRIPTOR_H:
        ds, _ = sample_system(system(), h)
        try:
            dd = discrete.design(SPECS["descriptor"], ds, Domain(h))
            out[h] = f"designed, N22 eigenvalues {fmt_num(abs(dd.design.n22_eigenvalues[0]))}"
        except ObserverDoesNotExist as exc:
            out[h] = f"no observer: {exc.condition.label} fails ({exc.condition.detail.split(';')[1].strip()})"
    return out


# ------------------------------------------------------------------ tables
def _fmt(x: float) -> str:
    return "diverges" if not np.isfinite(x) else fmt_num(x, 3)


def comparison_table(c) -> list[list[str]]:
    """Rows (observer, scenario, RMS, peak, settling, transient peak) of one Comparison.

    Parameters
    ----------
    c : Comparison

    Returns
    -------
    list of list of str
        The header first; a missing observer has one row saying why.
    """
    rows = [["observer", "scenario", "RMS", "peak", "settling", "max/|e(0)|"]]
    for o in OBSERVERS:
        if o in c.missing:
            rows.append([o, "does not exist", "", "", "", ""])
            continue
        for sc in SCENARIOS:
            m = c.table[(o, sc.name)]
            if m.diverged:
                rows.append([o, sc.name] + ["diverges"] * 4)
                continue
            settle = fmt_num(m.settling, 3) if np.isfinite(m.settling) else "never"
            rows.append([o, sc.name, _fmt(m.rms), _fmt(m.peak), settle, _fmt(m.overshoot)])
    return rows


# ------------------------------------------------------------------ findings
def _ratio_word(a: float, b: float) -> str:
    """How observer a's error compares with b's, by PERF_COMPARABLE_RATIO."""
    if not (np.isfinite(a) and np.isfinite(b)):
        return "diverges" if not np.isfinite(a) else "does not diverge"
    if b == 0 or a == 0:
        return "exact" if a == 0 else "larger"
    r = a / b
    if r > PERF_COMPARABLE_RATIO:
        return f"{fmt_num(r, 2)} times larger"
    if r < 1 / PERF_COMPARABLE_RATIO:
        return f"{fmt_num(1 / r, 2)} times smaller"
    return "comparable"


def evaluation_findings(comparisons: dict) -> list[str]:
    """One paragraph per class: the SMFO's RMS error in each scenario against each baseline."""
    out = []
    for kind, c in comparisons.items():
        parts = []
        for sc in SCENARIOS:
            sm = c.table[("SMFO", sc.name)].rms
            rel = "; ".join(
                f"{o}: {_ratio_word(sm, c.table[(o, sc.name)].rms)}" for o in OBSERVERS[1:] if (o, sc.name) in c.table
            )
            parts.append(f"{sc.name}: RMS {_fmt(sm)} ({rel})")
        miss = "".join(f" The {o} observer does not exist: {why}" for o, why in c.missing.items())
        out.append(
            f"**Evaluation, {beyond_evaluation.CLASSES[kind]}.** SMFO's steady RMS error and how it compares "
            f"(ratio beyond {PERF_COMPARABLE_RATIO:g} counts as better or worse) — " + "; ".join(parts) + "." + miss
        )
    pm = comparisons["unknown-input"]
    s_noise, f_noise = pm.table[("SMFO", "noise")].rms, pm.table[("functional Luenberger", "noise")].rms
    out.append(
        f"**Noise on the PMSM.** With current noise of {fmt_num(pm.noise_std)} pu the SMFO's speed estimate errs by "
        f"{_fmt(s_noise)} pu RMS ({fmt_num(s_noise / pm.noise_std, 3)} times the noise) and the functional Luenberger "
        f"observer's by {_fmt(f_noise)}: the design matches the unknown input through D = [n_d; n_q; −1/J_m] with "
        "n_d = n_q = 0.0001, which makes E of §4.4.4 (|E21| ≈ 100) feed the measured currents into the speed "
        f"estimate almost undamped; the full-order UIO (H = D (C D)⁺) peaks at "
        f"{_fmt(pm.table[('full order', 'initial error')].overshoot)} times its initial error for the same reason."
    )
    return out


def sampled_findings(st: dict, law: dict, saw: dict, desc: dict) -> list[str]:
    """The discrete-time and sampled-data paragraphs."""
    tb = st["t_base_s"] * 1e3
    h = st["h"]
    i1 = h.index(1.0)
    eu, ho, di = (st["runs"][k]["e1_pp"][i1] for k in ("euler", "hold", "discrete"))
    dd = law["design"]
    l0, l1 = law["laws"][("deadbeat", False)], law["laws"][("deadbeat", True)]
    g0 = law["laws"][("gao", False)]
    out = [
        f"**Discrete-time design (ZOH model of the PMSM, h = {fmt_num(law['h'])} pu = {fmt_num(law['h'] * tb, 3)} ms).** "
        f"The Design Algorithm with N22 Schur: N22 = {fmt_num(dd.design.n22_eigenvalues[0].real, 6)} = "
        f"exp(−0.15 h), margin 1 − |λ| = {fmt_num(dd.n22.margin, 3)}, Theorem 1's residuals "
        f"{fmt_num(max(dd.design.residuals().values()), 2)} (the equations of Chapter 4 with the sampled A, B, D).",
        "**§6.4 sampled.** The descriptor example's ZOH model (E = [I 0] after x = V [ω; d]) designed in discrete time: "
        + "; ".join(f"h = {fmt_num(k)}: {v}" for k, v in desc.items())
        + ". In continuous time the unknown input d(t) and y(t) = C̄ ω + W d enter the same instant; sampled, d[k] moves "
        "ω[k+1] through ∫ e^{Ās} ds D, and Theorem 1's equations lose their solution.",
        f"**Discrete switching law (proved band).** e_y[k+1] = a e_y − σ sgn e_y + d with σ = Γ1 h = "
        f"{fmt_num(GAMMA1 * law['h'], 3)}: the equivalent-control step "
        f"(a = 0) reaches the band in {l0['reached']} steps, Gao's a = 1/2 in {g0['reached']}; after reaching |e_y| ≤ "
        f"Δ = σ + δ = {fmt_num(l0['band'], 4)} "
        f"({'holds' if all(v['in_band'] for v in law['laws'].values()) else 'VIOLATED'} in every run). With the "
        f"injection −N21 e_y into e_1, e_1[k] = N22^k e_1[0] exactly "
        f"({'checked' if l1['e1_ok'] else 'VIOLATED'}); with the thesis' Γ = [Γ1; 0] only, the small-gain bound "
        f"(κ = {fmt_num(l0['bound'].kappa, 3)} < 1 − a) gives limsup ‖e_1‖ ≤ g Δ∞ = {fmt_num(l0['bound'].e1, 3)}, met "
        f"({'checked' if l0['e1_ok'] else 'VIOLATED'}; e_1 at the end {fmt_num(l0['e1_end'], 3)}). The switching part "
        "only widens the band against an unknown d: its use is reaching from far away.",
        f"**Sampled data (naive vs discrete design).** At h = 1 pu ({fmt_num(tb, 3)} ms) the steady peak-to-peak speed "
        f"error after the load step is {fmt_num(eu, 3)} pu for the forward-Euler observer, {fmt_num(ho, 3)} for the held-input "
        f"discretisation and {fmt_num(di, 3)} for the discrete design (only the decayed initial error: the ZOH model is "
        f"exact at the samples). The Euler observer's error stops being negligible ({fmt_num(NEGLIGIBLE_FRACTION * 100)} % "
        f"of the 1 pu reference, the reading of Fig. 4.6's 'negligible') at h = {fmt_num(st['h_chatter'], 4)} pu = "
        f"{fmt_num(st['h_chatter'] * tb, 3)} ms (bisection) and diverges beyond h_div = min 2|Re λ|/|λ|² over eig N = "
        f"{fmt_num(st['h_div'], 4)} pu = {fmt_num(st['h_div'] * tb, 3)} ms (computed: the spectral radius of I + h N "
        "reaches 1); the held-input one never diverges (e^{N h} is Schur) but its error grows ∝ h, because the "
        "continuous equations of Theorem 1 do not make the sampled ones hold.",
        f"**Fig. 4.6's saw-tooth and App. C's discretization chatter.** Sampled, Γ1 sgn(e_y) is Gao's law with "
        f"a = 1 + h N11 and σ = Γ1 h: on Chapter 4's illustration (sign held every {fmt_num(saw['h_s'] * 1e6)} µs) the "
        f"saw-tooth's peak-to-peak is {fmt_num(saw['measured_pp'], 3)} against σ = {fmt_num(saw['sigma'], 3)}, and its "
        f"amplitude {fmt_num(saw['measured'], 3)} lies within the band theorem's Δ = {fmt_num(saw['predicted'], 3)}. The "
        "naive Euler observer's e_y stays within the band computed from its own disturbance at every h of the grid "
        f"where 0 ≤ a ≤ 1 ({sum(b.get('holds', False) for b in st['band_check'])} of "
        f"{sum(b.get('checked', False) for b in st['band_check'])}): the saw-tooth is the quasi-sliding band of the "
        "sampled switching term, of width ∝ h, and the 'chattering' of a digital implementation without unmodelled "
        "dynamics is exactly this band.",
    ]
    return out


# ------------------------------------------------------------------ claims (uncounted)
def recomputed(st: dict, law: dict, saw: dict, comparisons: dict) -> dict[str, Recomputed]:
    """The values of ``claims/beyond.toml`` (none is printed in the thesis: never counted)."""
    tb = st["t_base_s"] * 1e3
    return {
        "beyond.h_div": Recomputed(
            st["h_div"], display=f"{fmt_num(st['h_div'], 4)} pu ({fmt_num(st['h_div'] * tb, 3)} ms)"
        ),
        "beyond.h_chatter": Recomputed(
            st["h_chatter"], display=f"{fmt_num(st['h_chatter'], 4)} pu ({fmt_num(st['h_chatter'] * tb, 3)} ms)"
        ),
        "beyond.sawtooth_band": Recomputed(
            saw["measured_pp"],
            display=f"peak-to-peak {fmt_num(saw['measured_pp'], 3)}, σ = Γ1 h = {fmt_num(saw['sigma'], 3)}",
        ),
        "beyond.discrete_band": Recomputed(
            law["laws"][("deadbeat", False)]["band"],
            display=f"Δ = {fmt_num(law['laws'][('deadbeat', False)]['band'], 4)}",
        ),
        "beyond.pmsm_noise_gain": Recomputed(
            comparisons["unknown-input"].table[("SMFO", "noise")].rms / comparisons["unknown-input"].noise_std,
            display=fmt_num(
                comparisons["unknown-input"].table[("SMFO", "noise")].rms / comparisons["unknown-input"].noise_std, 3
            ),
        ),
    }


#: figure name → (caption, data key)
FIGURES = [
    FigureSpec(
        "fig_beyond_sampled",
        "The continuous PMSM observer run at sample time h: steady peak-to-peak speed "
        "error against h for forward Euler, held inputs and the discrete design of the ZOH model, with the "
        "1 % threshold, h_chatter (bisection) and h_div (spectral radius of I + h N); e_y's band against the "
        "band theorem and σ = Γ1 h.",
        (),
        ("beyond.plant", "beyond.naive", "beyond.law"),
    ),
    FigureSpec(
        "fig_beyond_band",
        "The discrete switching law on the ZOH PMSM (h = 1 pu): e_y in its proved band "
        "after reaching; e_1 with the injection into e_1 (→ 0) and without (within g·Δ∞).",
        (),
        ("beyond.plant", "beyond.law"),
    ),
] + [
    FigureSpec(
        f"fig_beyond_perf_{k.replace('-', '_')}",
        f"Performance evaluation, {label}: ‖ẑ − z‖ of the SMFO, the "
        f"functional Luenberger observer and the full-order observer in each scenario, and the table of RMS, "
        "peak (steady window), settling time and transient peak.",
        (),
        ("beyond.eval", "beyond.poles"),
    )
    for k, label in beyond_evaluation.CLASSES.items()
]


def run() -> ChapterResult:
    """The studies of §7.2's future work, as findings (nothing counted).

    Returns
    -------
    ChapterResult
    """
    st = beyond_sampled.sampled_study()
    law = beyond_sampled.law_study()
    saw = beyond_sampled.sawtooth_band()
    desc = sampled_descriptor()
    comparisons = beyond_evaluation.evaluate()
    findings = sampled_findings(st, law, saw, desc) + evaluation_findings(comparisons)
    tables = {k: comparison_table(c) for k, c in comparisons.items()}
    data = dict(
        sampled=st,
        law={k: dict(v, run=v["run"]) for k, v in law["laws"].items()},
        law_h=law["h"],
        perf={k: dict(runs=c.runs, table=tables[k], missing=c.missing) for k, c in comparisons.items()},
        tables=tables,
        labels=beyond_evaluation.CLASSES,
        t_base_s=pmsm.T_BASE_S,
    )
    return ChapterResult(
        CHAPTER,
        "Beyond the thesis: §7.2's future work (discrete time, performance evaluation)",
        recomputed(st, law, saw, comparisons),
        ASSUMPTIONS,
        FIGURES,
        findings,
        data=data,
    )
