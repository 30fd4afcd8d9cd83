"""Chapter 4: the unknown-input sliding mode functional observer and the speed-sensorless PMSM.

One claim per checkable statement of the chapter, assembled from the modules that compute
them: :mod:`.ch4_theorems` (§4.3 on random systems, the model steps with sympy),
:mod:`.ch4_tables` (Tables 4.1–4.3 and the matrices of (4.57a)), :mod:`.ch4_design`
(every quantity printed in §4.4.4, with attainability and consistency certificates) and
:mod:`.ch4_drive` (the tuning rules and the closed-loop runs of §4.4.5).
"""

from __future__ import annotations

import numpy as np

from ..claims import Recomputed
from ..formatting import fmt_matrix, fmt_num
from ..simulate import pmsm
from . import ch4_design, ch4_drive, ch4_tables, ch4_theorems
from . import pmsm_data as pm
from ._common import Assumption, ChapterResult, FigureSpec, Finding, by_reading

__all__ = ["run", "ASSUMPTIONS"]

ASSUMPTIONS = [
    Assumption(
        "ch4.pinv",
        "L⁺ and Σ⁺ are Moore–Penrose inverses; Z2 is the minimum-norm gain of pole placement.",
        "The thesis says only 'generalized inverse'; F11…F22, G1, G2, Z2 belong to the parametrization and "
        "depend on it, so they are compared but cannot be shown wrong (the attainability certificates can).",
    ),
    Assumption(
        "ch4.per_unit",
        "Per-unit bases from Table 4.1 with a star connection and peak phase quantities "
        "(U_base = √2 U_rated/√3, I_base = √2 I_rated, ω_base = n_p ω_rated).",
        "Table 4.2 prints the bases without their definitions; this convention reproduces its entries and "
        "R_s, ψ_m of Table 4.3.",
    ),
    Assumption(
        "ch4.drive_model",
        f"The simulated machine has Table 4.3's R_s, ψ_m, J_m, B_m with L_d = "
        f"{pmsm.NOMINAL.Ld:g}, L_q = {pmsm.NOMINAL.Lq:g} pu (the values the printed A, B imply, see "
        "ch4.table43_vs_4_57a), and the observer it runs is designed by the same algorithm from these "
        "parameters (D with n_d = n_q = 0.0001), not from the 4-digit matrices printed in §4.4.4.",
        "Table 4.3's L_d = 0.033, L_q = 0.035 contradict the printed A, B and the data sheet; a design from "
        "rounded matrices would not match the simulated machine and the mismatch would drive e_y off the "
        "surface in every run.",
    ),
    Assumption(
        "ch4.controllers",
        f"PI current controllers K_p = αL, K_i = αR_s (α = {ch4_drive.ALPHA:g}) and a PI "
        f"speed controller K_p = α_s J_m/k_T, K_i = α_s B_m/k_T (α_s = {ch4_drive.ALPHA_S:g}), the internal-model "
        "rule of Harnefors and Nee (IEEE Trans. Ind. Appl. 34(1), 1998, eq. (19)); i_d reference 0; no limits "
        "and no anti-windup ('without using any integrator anti-windup mechanism').",
        "§4.4.5 gives only the bandwidths; this is the standard rule that realises them (first-order closed "
        "loops α/(s + α), α_s/(s + α_s)).",
    ),
    Assumption(
        "ch4.decoupling",
        "Every claim about the drive's runs is computed under the three readings of what "
        "is simulated: (4.55) fed by the observer's ω̂ (ch4.reading.sensorless), by the machine's ω "
        "(ch4.reading.measured_speed), and the design model (4.57a) with its D as the plant "
        "(ch4.reading.design_model).",
        "§4.4.5: 'controlled in closed loop using the measured d and q axis currents and estimated speed as "
        "feedbacks'; (4.55) as printed has ω, which only a simulation can supply; the load-insensitivity remark "
        "holds only for the design model's D. The text does not settle which was simulated.",
    ),
    Assumption(
        "ch4.initial_state",
        "Every run starts with the machine at rest, the controllers' integrators at 0 "
        "and no estimation error, except where the text gives initial errors (Fig. 4.2; the low-speed run "
        "reuses them).",
        "Figs. 4.3–4.8 give no initial state.",
    ),
    Assumption(
        "ch4.fig42_operating_point",
        f"Fig. 4.2: machine at rest, speed reference 0, no load, e_y(0) = "
        f"{ch4_drive.EY0:g}, e_1(0) = {ch4_drive.E10:g}, {ch4_drive.T_FIG42_S * 1e3:g} ms.",
        "The text gives the initial errors only; 'startup' is the context it names.",
    ),
    Assumption(
        "ch4.load_units",
        f"The load step is T_l = {ch4_drive.LOAD:g} in the units of (4.53d) at "
        f"{ch4_drive.T_LOAD_S:g} s; it enters the machine through the speed equation only, D = [0; 0; −1/J_m] "
        "as in (4.57a), except under the design-model reading, where it enters through the design's "
        "D = [n_d; n_q; −1/J_m].",
        "(4.53) has no load term in the current equations; §4.4.2 calls n_d, n_q sensor noise and drift.",
    ),
    Assumption(
        "ch4.param_signs",
        "±10 % on R_s, L_d, L_q of the observer's model: all 8 sign patterns are run over "
        f"{ch4_drive.SWEEP_T_END_S:g} s; Figs. 4.7/4.8 show +10 % on all three over 3 s. The machine and the "
        "controllers keep the true parameters.",
        "The text does not say which sign each parameter gets ('deviations ... used in the observer model').",
    ),
    Assumption(
        "ch4.sampling",
        f"The saw-tooth illustration samples the sign term every {ch4_drive.SAMPLE_S * 1e6:g} µs (zero-order hold).",
        "A common current-loop rate of PMSM drives; the thesis' Simulink step is not given.",
    ),
]


def run() -> ChapterResult:
    """Every claim of Chapter 4 (the drive's under each reading), assumptions, figures and findings.

    Returns
    -------
    ChapterResult
    """
    sys_ = ch4_design.system()
    des = ch4_design.design(sys_)
    rc: dict[str, Recomputed] = {}
    rc.update(ch4_theorems.theorem_claims(ch4_theorems.theorem_campaign()))
    rc.update(ch4_theorems.special_case_claims())
    rc.update(ch4_theorems.model_claims())
    rc.update(data_claims())
    rc.update(ch4_tables.table_claims())
    rc.update(ch4_tables.matrix_claims())
    rc.update(ch4_design.design_claims(sys_, des))
    rc.update(ch4_design.consistency_claims(des))
    rc.update(choice_claims(des))
    rc.update(ch4_drive.tuning_claims())
    drive_des = ch4_drive.drive_design()
    runs = ch4_drive.reading_runs()
    rc.update(
        by_reading({rid: ch4_drive.behaviour_claims(runs[rid], drive_des, rid) for rid in ch4_drive.DRIVE_READINGS})
    )
    rc["ch4.fig45_set_speed"] = ch4_drive.set_speed_claim()
    rc["ch4.fig46_sawtooth"] = ch4_drive.sawtooth_claim(drive_des)
    primary, variant = runs[ch4_drive.SENSORLESS], runs[ch4_drive.MEASURED]
    # the figures read the measured-speed runs as "variant", with the design model's load run beside them
    variant = {**variant, "fig45_design_load": runs[ch4_drive.DESIGN_MODEL]["fig45"]}
    viability = ch4_drive.viability_study(drive_des)
    return ChapterResult(
        "ch4",
        "Chapter 4: unknown-input observer and the speed-sensorless PMSM",
        rc,
        ASSUMPTIONS,
        FIGURES,
        findings(des, drive_des, primary, variant, viability, ch4_design.printed_model_fit()),
        data={
            "primary": primary,
            "variant": variant,
            "drive_design": drive_des,
            "sawtooth": ch4_drive.sampled_relay_sawtooth(drive_des),
            "viability": viability,
            "sliding_from": {
                "fig42": pmsm.sustained_sliding_from(primary["fig42"]),
                "signs": {s: pmsm.sustained_sliding_from(r) for s, r in variant["fig47_signs"].items()},
            },
        },
    )


def data_claims() -> dict[str, Recomputed]:
    """Table 4.1 (the data sheet) as the code uses it."""
    return {f"ch4.table41_{k}": Recomputed(v) for k, v in pm.printed_table("4.1").items()}


def choice_claims(des) -> dict[str, Recomputed]:
    """The choices of §4.4.4 echoed with what the code used."""
    s = des.system
    return {
        "ch4.C": Recomputed(s.C),
        "ch4.L": Recomputed(s.L),
        "ch4.Z1": Recomputed(des.blocks["Z1"]),
        "ch4.nd_nq": Recomputed(float(s.D[0, 0]), display=f"n_d = {fmt_num(s.D[0, 0])}, n_q = {fmt_num(s.D[1, 0])}"),
    }


def findings(des, drive_des, primary: dict, variant: dict, viability: dict, fit: dict) -> list:
    """The results beyond the thesis (computed numbers only): the project's two findings first
    (headlined), then the remarks."""
    phys = ch4_drive.physical_load_conditions()["(4.45)"]
    rcc = pmsm.reaching_condition_check(drive_des.N_blocks, ch4_design.GAMMA1, ch4_drive.EY0, ch4_drive.E10)
    rcp = pmsm.reaching_condition_check(ch4_design.printed("N"), ch4_design.GAMMA1, ch4_drive.EY0, ch4_drive.E10)
    return [
        viability_finding(drive_des, primary, viability),
        printed_model_finding(fit),
        f"**The machine's own load direction admits no observer.** For D = [0; 0; −1/J_m] of (4.57a), Theorem 2's "
        f"(4.45) fails (rank {phys.lhs_rank} vs {phys.rhs_rank}, margin {phys.margin:.3g}; the design refuses). The design "
        f"of §4.4.4 exists only because D gets n_d = n_q = 0.0001 in the current equations, which (4.53) does not "
        f"have; with the physical load the observer leaves the surface after the load step "
        f"(run with (4.55) fed by ω: max |e_y| {pmsm.load_step_metrics(variant['fig45'])['after']['max_abs_ey']:.3g}).",
        f"**Reaching condition (4.20) with Γ1 = 0.0001.** On e_y = 0, sliding needs |e_1| ≤ Γ1/|N12| = "
        f"{rcc['e1_bound_for_sliding']:.3g} (printed N12: {rcp['e1_bound_for_sliding']:.3g}); Fig. 4.2's e_1(0) = "
        f"{ch4_drive.E10:g} is {rcc['decay_factor_needed']:.3g} times larger. (4.20) holds at t = 0 (η up to "
        f"{rcc['eta_max']:.3g}/pu, mostly from N12 e_1, not from Γ1); the first arrival at "
        f"{primary['fig42'].reaching_time_s * 1e3:.4g} ms is a crossing, and sliding lasts only from "
        f"{pmsm.sustained_sliding_from(primary['fig42']) * 1e3:.4g} ms, once e_1 has decayed through the linear dynamics.",
        f"**The observer the drive runs** is designed from the machine's parameters: E = "
        f"{fmt_matrix(drive_des.matrices['E'], 4)}, N = {fmt_matrix(drive_des.matrices['N'], 4)} (from the printed "
        f"matrices: E = {fmt_matrix(des.matrices['E'], 4)}, N = {fmt_matrix(des.matrices['N'], 4)}).",
    ]


def viability_finding(drive_des, primary: dict, v: dict) -> Finding:
    """The printed design with sensorless decoupling: threshold formula, sliding and limit-cycle bounds, a
    design that passes (:func:`replication.examples.ch4_drive.viability_study`)."""
    th, alt, m = v["threshold"], v["alt_threshold"], v["alt_metrics"]
    E = v["design_E"]
    bounded = [h for h in v["holds"] if not np.isfinite(h["diverged_at_s"]) and not h["sliding"]]
    lost = [h for h in v["holds"] if np.isfinite(h["diverged_at_s"])]
    cycle = max((h["speed"] for h in bounded), default=np.nan)
    first_lost = min((h["speed"] for h in lost), default=np.nan)
    f43 = primary["fig43"]
    held = "; ".join(
        f"{h['speed']:g} pu: "
        + (
            f"diverges at {h['diverged_at_s'] * 1e3:.3g} ms"
            if np.isfinite(h["diverged_at_s"])
            else ("slides" if h["sliding"] else f"relay limit cycle, |e_1| ≤ {h['e1_late']:.2g}")
        )
        for h in v["holds"]
    )
    text = (
        f"With (4.55) fed by ω̂ the estimation error e_1 = ω − ω̂ enters the machine and, through P = L − E C, the "
        f"error equation: on e_y = 0 (i_d = 0), ė_1 = (N22 − E21 (L_q/L_d) i_q) e_1 (derivation: evidence of "
        f"ch4.speed_rise_time; the coefficient agrees with the simulator's Jacobian). Theorem 1's equations fix the "
        f"second row of E whatever Z1, Z2 and the generalised inverses: E22 = (p + B_m/J_m) L_q/ψ_m and E21 = "
        f"−(1/J_m + E22 n_q)/n_d, so e_1 grows on the surface once i_q > i_q* = |p| n_d L_d/(L_q (1/J_m + E22 n_q)) "
        f"≈ |p| n_d J_m L_d/L_q, and sliding holds no speed above ω* = k_T i_q*/B_m. The threshold depends on the "
        f"design parameters p, n_d, n_q only, not on α, α_s, Γ1 or Z1. **Scope.** For the printed design (p = −0.15, "
        f"n_d = n_q = 0.0001): E21 = {th['E21']:.5g}, E22 = {th['E22']:.4g} by the formula (the design algorithm: "
        f"{E[1, 0]:.5g}, {E[1, 1]:.4g}), i_q* = {th['iq_star']:.3g} pu, ω* = {th['omega_star']:.3g} pu (the bound for "
        f"sliding). Started at steady state with e_1(0) = {ch4_drive.HOLD_E10:g} and held for "
        f"{ch4_drive.HOLD_T_END_S:g} s: {held}; so a bounded relay limit cycle (not sliding) holds up to "
        f"{cycle:g} pu and the loop is lost from {first_lost:g} pu (the limit-cycle bound). The 1 pu step of §4.4.5 "
        f"accelerates with i_q ≫ i_q* and stops at {f43.diverged_at_s * 1e3:.4g} ms. **A design that passes.** With "
        f"n_d = n_q = {ch4_drive.VIABLE_LEAK[0]:g} and the same p, i_q* = {alt['iq_star']:.3g} pu and ω* = "
        f"{alt['omega_star']:.3g} pu; the sensorless drive (ω̂ in (4.55)) then runs the 1 pu step: current rise "
        f"{m['current_rise_s'] * 1e3:.3g} ms, speed rise {m['speed_rise_s'] * 1e3:.3g} ms, overshoot "
        f"{m['overshoot_pct']:.2g} %, ω({ch4_drive.VIABLE_T_END_S:g} s) = {m['omega_end']:.4g} pu, sliding "
        f"{100 * m['sliding_fraction']:.3g} % of the time, max |e_1| {m['max_abs_e1']:.1e} pu (simulated)."
    )
    return Finding(
        "ch4.finding.sensorless_viability",
        f"The printed observer design is not viable with sensorless decoupling: sliding holds no speed above "
        f"{th['omega_star']:.3g} pu, a relay limit cycle none above about {cycle:g} pu (this project's "
        "finding, beyond the thesis).",
        text,
        headline=True,
    )


def printed_model_finding(fit: dict) -> Finding:
    """The model the printed intermediate quantities of §4.4.4 come from
    (:func:`replication.examples.ch4_design.printed_model_fit`)."""
    t = fit["theta"]
    worst = max(fit["worst"].values())
    ratio = {"R_s": t["R_s"] / 0.037, "L_d": t["L_d"] / 0.33, "L_q": t["L_q"] / 0.35}
    t43 = "; ".join(
        f"{k} {a:.4g} ({'printed D' if k == 'd3' else 'Table 4.3'}: {b:g})" for k, (a, b) in fit["table43"].items()
    )
    m = fit["model"]
    found = (
        f"every printed group ({', '.join(ch4_design.FIT_GROUPS)}; {fit['entries']} entries) reproduces within "
        f"half a unit of its last printed digit (largest error {worst:.2f} of a half unit)"
        if fit["reproduces"]
        else f"no model was found: the best fit leaves errors up to {worst:.3g} half units"
    )
    text = (
        f"The same design algorithm and choices (pole −0.15, Z1 = 0, Moore–Penrose inverses, minimum-norm Z2), "
        f"run on (4.57a) with the seven parameters {', '.join(ch4_design.FIT_PARAMS)} fitted to all printed "
        f"intermediate quantities at once (least squares on the errors in half-units, {fit['nfev']} designs; "
        f"n_p = 3 and n_d = n_q = 0.0001 as printed): {found}. The fit is locally unique (Jacobian rank "
        f"{fit['rank']} of {len(ch4_design.FIT_PARAMS)}, condition {fit['condition']:.2g}). The parameters: {t43}. "
        f"R_s, L_d, L_q are {ratio['R_s']:.3f}, {ratio['L_d']:.3f}, {ratio['L_q']:.3f} times (0.037, 0.33, 0.35), "
        f"the values the printed A and B imply — one of the ±10 % patterns of §4.4.5 — with ψ_m = "
        f"{t['psi_m']:.4g} and D's third entry {t['d3']:.4g} (printed −0.0091 = −1/J_m). Its A = "
        f"{fmt_matrix(m['A'], 4)}, B = {fmt_matrix(m['B'], 4)} differ from the printed A, B by up to "
        f"{100 * fit['ABD']['A']:.3g} % and {100 * fit['ABD']['B']:.3g} % of their largest entry: the printed "
        "F22 … J belong to this model, not to the printed (4.57a), which is why they do not reproduce from it "
        "(ch4.F22, ch4.G2, ch4.Z2, ch4.F21, ch4.G1)."
    )
    return Finding(
        "ch4.finding.printed_model",
        "The printed intermediate quantities of §4.4.4 come from another model than the printed A, B, D "
        f"(this project's search): R_s, L_d, L_q at {ratio['R_s']:.2f}, {ratio['L_d']:.2f}, "
        f"{ratio['L_q']:.2f} times the printed matrices' values, ψ_m = {t['psi_m']:.3g}, d3 = {t['d3']:.3g}.",
        text,
        headline=True,
    )


_FIG_CLAIMS = {
    "fig4_2": ("ch4.fig42_sliding", "ch4.fig42_finite_time", "ch4.fig42_convergence", "ch4.thm1_reaching_bound"),
    "fig4_3": ("ch4.current_rise_time", "ch4.speed_rise_time", "ch4.speed_overshoot"),
    "fig4_4": ("ch4.current_rise_time", "ch4.speed_rise_time"),
    "fig4_5": ("ch4.fig45_recovery", "ch4.fig45_set_speed"),
    "fig4_6": ("ch4.fig46_sawtooth", "ch4.fig46_e1_negligible", "ch4.fig46_load_no_effect"),
    "fig4_7": ("ch4.fig47_no_control_impact", "ch4.fig47_speed_negligible", "ch4.fig47_robust"),
    "fig4_8": ("ch4.fig48_switching_160ms", "ch4.fig47_robust"),
}
_COMMON = ("ch4.drive_model", "ch4.controllers", "ch4.decoupling", "ch4.initial_state")
FIGURES = [
    FigureSpec(
        "fig4_2",
        "e_y(t), e_1(t) and the phase plane from e_y(0) = 0.005, e_1(0) = 0.0055 (machine at rest), "
        "under the readings ω̂ and ω in (4.55) (ch4.reading.sensorless, ch4.reading.measured_speed); first arrival and the start of sustained sliding marked.",
        _FIG_CLAIMS["fig4_2"],
        _COMMON + ("ch4.fig42_operating_point",),
        quote="It can be seen that sliding occurs on the plane e_y(t) = 0.",
    ),
    FigureSpec(
        "fig4_3",
        "1 pu speed step: i_q (with its reference) and ω, ω̂. Top, (a)-(b): ω̂ in (4.55) (stops within "
        "milliseconds); bottom, (c)-(d): ω in (4.55), 1.5 s (the Fig. 4.5 run before its load).",
        _FIG_CLAIMS["fig4_3"],
        _COMMON,
        quote="The resulting q-axis current variation and the speed response is shown in Fig 4.3.",
    ),
    FigureSpec(
        "fig4_4",
        "e_y(t), e_1(t) over the first 200 ms of the speed step: (a)-(b) ω̂ in (4.55), (c)-(d) ω in (4.55).",
        _FIG_CLAIMS["fig4_4"],
        _COMMON,
        quote="(only the first 200ms is shown)",
    ),
    FigureSpec(
        "fig4_5",
        "Load step T_l = 0.2 at 1.5 s, ω in (4.55), the machine's load (solid) and the design model's D "
        "(dashed, ch4.reading.design_model) overlaid: (a) i_q, (b) ω, (c) the speed estimation error ω − ω̂, "
        "(d) the difference of the two speeds.",
        _FIG_CLAIMS["fig4_5"],
        _COMMON + ("ch4.load_units",),
        quote="motor speed gradually recovers after this load disturbance back to the set speed 0.1 pu.",
    ),
    FigureSpec(
        "fig4_6",
        "e_y(t), e_1(t) around the load step, ω in (4.55): machine's load vs the design model's D; inset: the "
        "saw-tooth of a sampled sign term.",
        _FIG_CLAIMS["fig4_6"],
        _COMMON + ("ch4.load_units", "ch4.sampling"),
        quote="Both e_y(t) and e_1(t) do not show any significant change due to the load torque disturbance.",
    ),
    FigureSpec(
        "fig4_7",
        "Observer model with R_s, L_d, L_q +10 % (ω in (4.55)): i_q, î_q and ω, ω̂, against the nominal observer's run.",
        _FIG_CLAIMS["fig4_7"],
        _COMMON + ("ch4.param_signs",),
        quote="the proposed observer shows robust behavior even under parameter variations.",
    ),
    FigureSpec(
        "fig4_8",
        "(a) e_y(t), (b) e_1(t) over the first 200 ms for all 8 sign patterns of ±10 % on R_s, L_d, "
        "L_q (ω in (4.55); eight colours, dashed where the L_d error is negative, so that runs which coincide "
        "stay visible), (c) the onset of sustained sliding of each, against the text's 'about 160 ms'.",
        _FIG_CLAIMS["fig4_8"],
        _COMMON + ("ch4.param_signs",),
        quote="showing the typical sliding mode switching after about 160ms.",
    ),
]
