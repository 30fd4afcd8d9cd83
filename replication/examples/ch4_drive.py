"""§4.4.5: the closed-loop speed-sensorless PMSM drive, its tuning rules, and what the text says
Figs. 4.2–4.8 show.

The drive (plant (4.53), decoupling (4.55), PI current and speed controllers, the observer of
§4.4.4) is :mod:`replication.simulate.pmsm`; this module designs the observer it runs, runs
the scenarios of §4.4.5 and turns each statement of the text into a computed claim.

The text admits three consistent readings of what is simulated (question ``ch4.drive`` of
:mod:`replication.claims.readings`), and every claim about the runs is computed under each:
:data:`SENSORLESS` — the sensorless drive the text describes ("controlled in closed loop using
the measured d and q axis currents and estimated speed as feedbacks"), (4.55) fed by ω̂;
:data:`MEASURED` — (4.55) as printed, with the machine's ω (a simulation-only idealisation that
keeps the linear model (4.56) exact up to the reluctance torque); :data:`DESIGN_MODEL` — the
simulated plant is the design model (4.57a) with the D the observer is designed for.  The
verdict rules combine them (a split is DIFFERS, reading-dependent).

The words "approximately", "negligible" and "in the neighbourhood of" are read with the
thresholds of :mod:`replication.tolerances` (fixed before any run).
"""

from __future__ import annotations

import dataclasses
from fractions import Fraction
from itertools import product

import numpy as np

from ..claims import ChoiceCheck, Recomputed
from ..formatting import fmt_num
from ..observers import unknown_input
from ..simulate import pmsm
from ..systems import UnknownInputSystem
from ..tolerances import (
    APPROXIMATELY_RTOL,
    BOUND_SLACK,
    DECADE,
    NEGLIGIBLE_FRACTION,
    NEIGHBOURHOOD_FACTOR,
    SAWTOOTH_SCALING_RTOL,
    SLIDING_ZERO,
    TIME_RTOL,
)
from .ch4_design import GAMMA1, POLE

__all__ = [
    "drive_design",
    "drive_observer",
    "decoupling_instability",
    "sensorless_threshold",
    "viability_study",
    "physical_load_conditions",
    "run_scenarios",
    "reading_runs",
    "until",
    "sensorless_instability_text",
    "tuning_claims",
    "behaviour_claims",
    "sawtooth_claim",
    "sampled_relay_sawtooth",
    "PRIMARY",
    "VARIANT",
    "SENSORLESS",
    "MEASURED",
    "DESIGN_MODEL",
    "DRIVE_READINGS",
    "ALPHA",
    "ALPHA_S",
]

#: the bandwidths of "Guidelines for Tuning" (per unit; choices of the thesis)
ALPHA, ALPHA_S = 2.0, 0.02
#: the speed in the decoupling (4.55): the observer's ω̂ or the machine's ω
PRIMARY, VARIANT = "estimate", "true"
#: the readings of what is simulated (module docstring), in the order the report shows them
SENSORLESS, MEASURED, DESIGN_MODEL = "ch4.reading.sensorless", "ch4.reading.measured_speed", "ch4.reading.design_model"
DRIVE_READINGS = (SENSORLESS, MEASURED, DESIGN_MODEL)
#: the design's n_d = n_q of §4.4.4: the load's path into the currents in the design model's D
DESIGN_LEAK = (1e-4, 1e-4)
#: the plant under each reading: (speed in (4.55), load coefficients in i_d', i_q', reluctance torque kept)
PLANT = {
    SENSORLESS: (PRIMARY, (0.0, 0.0), True),
    MEASURED: (VARIANT, (0.0, 0.0), True),
    DESIGN_MODEL: (VARIANT, DESIGN_LEAK, False),
}
#: the scenarios of §4.4.5: speed step (pu), load step (T_l, time s), horizon (s)
STEP, LOAD, T_LOAD_S, T_END_S = 1.0, 0.2, 1.5, 3.0
#: Fig. 4.2's initial estimation errors (§4.4.5) and the horizon drawn
EY0, E10, T_FIG42_S = 0.005, 0.0055, 0.3
#: "±10 % deviations ... to L_d, L_q and R_s used in the observer model"; the text does not
#: say which sign each gets, so every one of the 2³ sign patterns is run (horizon: the 200 ms
#: Fig. 4.8 shows, plus margin); the figure shows +10 % on all three over the full 3 s.
PARAM_ERROR, SWEEP_T_END_S = 0.10, 0.5
#: "low speed region": a set speed of 5 % of rated, started from Fig. 4.2's initial errors
LOW_SPEED, LOW_SPEED_T_END_S = 0.05, 1.0
#: how the load enters the machine in the runs (the primary one and the design-load variant)
MACHINE_LOAD = "the machine's load (D of (4.57a), no n_d, n_q)"
DESIGN_LOAD = "the design's load direction D = [n_d; n_q; −1/J_m] in the machine"
#: the window of Figs. 4.4 and 4.8 ("only the first 200ms is shown")
WINDOW_S = 0.2
#: sampling period of the sampled-relay illustration of Fig. 4.6's saw-tooth (an assumption:
#: 10 kHz, a common current-loop rate of PMSM drives; the thesis' Simulink step is not given)
SAMPLE_S = 1e-4
#: the viability study of the sensorless loop (viability_study): set speeds held from steady state
#: (around ω* = 0.055 pu and the limit-cycle bound near 0.1 pu), the perturbation e_1(0) that starts
#: the instability, and the horizon (the runs that leave diverge within 0.2 s)
HOLD_SPEEDS, HOLD_E10, HOLD_T_END_S = (0.05, 0.08, 0.1, 0.11, 0.12), 1e-6, 0.6
#: a design that passes: n_d = n_q a hundred times larger, the same pole (i_q* grows in proportion)
VIABLE_LEAK, VIABLE_T_END_S = (1e-2, 1e-2), 1.0
#: Theorem 1 tested where (4.20) holds: switching gains above sup |N11 e_y + N12 e_1| ≈ 0.008 on
#: the approach from Fig. 4.2's errors, output step and horizon (per unit) of the exact runs
REACHING_GAMMAS, REACHING_H, REACHING_T_END = (0.01, 0.02, 0.05), 0.01, 20.0


# ---------------------------------------------------------------- the observer the drive runs
def drive_design(
    params: pmsm.PMSMParams = pmsm.NOMINAL, n_d: float = DESIGN_LEAK[0], n_q: float = DESIGN_LEAK[1], pole: float = POLE
):
    """The §4.3 Design Algorithm for the machine model ``params`` (pole −0.15, Γ1 = 0.0001).

    The model is (4.57a) with D = [n_d; n_q; −1/J_m], n_d = n_q = 0.0001 (§4.4.4), built from
    the parameters themselves rather than from the 4-digit matrices printed in §4.4.4, so that
    observer and simulated machine agree exactly when the parameters do (assumption
    ``ch4.drive_model``).  ``n_d``, ``n_q``, ``pole`` are the design's free parameters (the
    viability study varies them).

    Parameters
    ----------
    params : PMSMParams
        The machine's parameters (default: ``pmsm.NOMINAL``).
    n_d, n_q : float
        The load direction's first two entries.
    pole : float
        The requested pole of N22.

    Returns
    -------
    ObserverDesign
    """
    m = pmsm.linear_model(params, n_d, n_q)
    sys_ = UnknownInputSystem.from_matrices(m["A"], m["B"], m["C"], m["D"], m["L"])
    return unknown_input.design(sys_, poles=[pole], sliding_gain=GAMMA1)


def drive_observer(des) -> dict:
    """The design as the mapping :class:`replication.simulate.pmsm.DriveSetup` takes.

    Parameters
    ----------
    des : ObserverDesign
        The drive's design (:func:`drive_design`).

    Returns
    -------
    dict
        N, J, H, E, G, the sliding surface's K and the gain, by name.

    Raises
    ------
    ValueError
        The design's error equation is not ė_y = … − Γ1 sgn(e_y) in the coordinates z = [i_q, ω]
        the drive model uses ((4.21) with Q = I).
    """
    Nb, B = des.error_equation()
    gamma1 = float(des.matrices["Gamma"][0, 0])
    if not (np.allclose(des.Q, np.eye(2)) and np.allclose(B, [[-gamma1], [0.0]]) and np.allclose(Nb, des.N)):
        raise ValueError("the drive model needs (4.21) in the coordinates z = [i_q, ω] (Q = I, Γ = [Γ1; 0])")
    M = des.matrices
    return {
        "N": M["N"],
        "J": M["J"],
        "H": M["H"],
        "E": M["E"],
        "G": des.G,
        "K_surface": M["K_surface"],
        "Gamma1": gamma1,
    }


def decoupling_instability(E, N22: float, params: pmsm.PMSMParams = pmsm.NOMINAL) -> dict:
    """What (4.55) with ω̂ does to the error dynamics, independently of the controllers.

    With u_d = u'_d − L_q ω̂ i_q, u_q = u'_q + L_d ω̂ i_d the machine obeys (4.56) plus
    d = e_1 [(L_q/L_d) i_q; −(L_d/L_q) i_d; 0] (e_1 = ω − ω̂), so (4.13) gains P d:
    ė_1 = N21 e_y + (N22 − E21 (L_q/L_d) i_q + E22 (L_d/L_q) i_d) e_1.  On the surface e_y = 0
    (i_d = 0, as the d-current controller holds it) e_1 grows whenever i_q > i_q* = N22/(E21 L_q/L_d)
    — and holding a speed ω against the damping alone takes i_q = B_m ω/k_T, so no speed above
    ω* = k_T i_q*/B_m can be held, whatever the gains.

    Parameters
    ----------
    E : ndarray
        The design's E.
    N22 : float
        The design's N22.
    params : PMSMParams
        The machine's parameters (default: ``pmsm.NOMINAL``).

    Returns
    -------
    dict
        The coefficient of e_1, N22, i_q* and ω*.
    """
    E, N22 = np.asarray(E, dtype=float), float(N22)
    c = -float(E[1, 0]) * params.Lq / params.Ld  # coefficient of i_q e_1 in ė_1
    iq_star = -N22 / c if c > 0 else np.inf
    iq_rated = params.Bm * STEP / params.k_T
    return {
        "coefficient": c,
        "N22": N22,
        "iq_star": iq_star,
        "omega_star": params.k_T * iq_star / params.Bm,
        "iq_at_set_speed": iq_rated,
        "growth_at_set_speed": N22 + c * iq_rated,
        "growth_time_s": pmsm.T_BASE_S / (N22 + c * iq_rated) if N22 + c * iq_rated > 0 else np.inf,
    }


def sensorless_threshold(pole: float, n_d: float, n_q: float, params: pmsm.PMSMParams = pmsm.NOMINAL) -> dict:
    """The instability threshold of the ω̂-decoupled loop as a formula in the design parameters.

    For the PMSM design (L = [0 1 0; 0 0 1], C = [I 0], D = [n_d; n_q; −1/J_m]) Theorem 1's
    equations fix the second row of E whatever Z1, Z2 and the generalised inverses: the third
    column of (4.17) gives E22 = (p + B_m/J_m) L_q/ψ_m (p = N22, the pole), and (4.19) gives
    E21 = −(1/J_m + E22 n_q)/n_d.  With ė_1 = (N22 − E21 (L_q/L_d) i_q) e_1 on e_y = 0
    (:func:`decoupling_instability`) e_1 grows once

        i_q > i_q* = |p| n_d L_d / (L_q (1/J_m + E22 n_q)) ≈ |p| n_d J_m L_d / L_q,

    and holding ω against the damping takes i_q = B_m ω/k_T, so sliding holds no speed above
    ω* = k_T i_q*/B_m.  Neither depends on α, α_s, Γ1, Z1 (N11, N21): only on p, n_d, n_q and
    the machine.

    Parameters
    ----------
    pole, n_d, n_q : float
    params : PMSMParams, optional

    Returns
    -------
    dict
        E21, E22, iq_star, omega_star, and the approximation |p| n_d J_m L_d/L_q.
    """
    P = params
    E22 = (pole + P.Bm / P.Jm) * P.Lq / P.psi_m
    E21 = -(1.0 / P.Jm + E22 * n_q) / n_d
    iq_star = -pole / (-E21 * P.Lq / P.Ld)
    return {
        "E21": E21,
        "E22": E22,
        "iq_star": iq_star,
        "omega_star": P.k_T * iq_star / P.Bm,
        "iq_star_approx": abs(pole) * n_d * P.Jm * P.Ld / P.Lq,
    }


def viability_study(des) -> dict:
    """The project's finding on the sensorless loop: the threshold of :func:`sensorless_threshold`
    for the printed design's p, n_d, n_q against the design algorithm's own E; the speeds the loop
    holds from steady state with e_1(0) = HOLD_E10 (sliding below ω*, a bounded relay limit cycle
    above it, divergence beyond); and a design with other n_d, n_q (same p) run through the
    1 pu speed step of §4.4.5 with (4.55) fed by ω̂.

    Parameters
    ----------
    des : ObserverDesign
        The drive's design (:func:`drive_design`).

    Returns
    -------
    dict
        The threshold, the design's E, the speeds held, and the alternative design with its
        threshold and run.
    """
    th = sensorless_threshold(POLE, *DESIGN_LEAK)
    ob = drive_observer(des)
    holds = []
    for w in HOLD_SPEEDS:
        r = pmsm.hold_speed(ob, speed=w, e10=HOLD_E10, t_end_s=HOLD_T_END_S)
        late = r.t_s >= r.t_s[-1] / 2
        holds.append(
            dict(
                speed=w,
                diverged_at_s=r.diverged_at_s,
                sliding=bool(np.all(r.on_surface[late])),
                e1_late=_max_abs(r, "e_1", late),
                ey_late=_max_abs(r, "e_y", late),
            )
        )
    alt = drive_design(n_d=VIABLE_LEAK[0], n_q=VIABLE_LEAK[1])
    alt_th = sensorless_threshold(POLE, *VIABLE_LEAK)
    run = pmsm.speed_step_fig4_3(drive_observer(alt), step=STEP, t_end_s=VIABLE_T_END_S, decouple_with=PRIMARY)
    return dict(
        threshold=th,
        design_E=des.matrices["E"],
        holds=holds,
        alt_design=alt,
        alt_threshold=alt_th,
        alt_run=run,
        alt_metrics=pmsm.speed_step_metrics(run, STEP),
    )


def physical_load_conditions(params: pmsm.PMSMParams = pmsm.NOMINAL) -> dict:
    """Theorem 2's (4.45) for the load direction of (4.57a), D = [0; 0; −1/J_m], without the
    n_d = n_q of §4.4.4: does any observer of this chapter decouple the real load torque?

    Parameters
    ----------
    params : PMSMParams
        The machine's parameters (default: ``pmsm.NOMINAL``).

    Returns
    -------
    dict
        The condition (4.45) and the product P D.
    """
    m = pmsm.linear_model(params, 0.0, 0.0)
    sys_ = UnknownInputSystem.from_matrices(m["A"], m["B"], m["C"], m["D"], m["L"])
    by = {c.label: c for c in unknown_input.conditions(sys_, exact=True)}
    return {"(4.45)": by["(4.45)"], "PD": m["L"][1] @ m["D"]}


# ---------------------------------------------------------------- the runs
def _load_run(reading: str):
    dec, leak, rel = PLANT[reading]
    return pmsm.load_step_fig4_5(
        drive_observer(drive_design()),
        step=STEP,
        load=LOAD,
        t_load_s=T_LOAD_S,
        t_end_s=T_END_S,
        decouple_with=dec,
        load_leak=leak,
        reluctance=rel,
    )


def run_scenarios(decouple_with: str) -> dict:
    """Every run §4.4.5 describes, on the machine with (4.55) fed by ω̂ (``"estimate"``) or by
    ω (``"true"``), the load entering the speed equation only.

    Figs. 4.3/4.4 are the first 1.5 s of the Fig. 4.5 run (the same 1 pu step; the load comes
    at 1.5 s), and the +10 % pattern of the sign sweep is the start of the Fig. 4.7 run.

    Parameters
    ----------
    decouple_with : str
        ``"estimate"`` (ω̂ in (4.55)) or ``"true"`` (ω).

    Returns
    -------
    dict
        Run name -> :class:`~replication.simulate.pmsm.DriveRun` (for the sign sweep, a dict of them by sign
        pattern).
    """
    ob = drive_observer(drive_design())
    kw = {"decouple_with": decouple_with}
    runs = {
        "fig42": pmsm.convergence_fig4_2(ob, ey0=EY0, e10=E10, t_end_s=T_FIG42_S, **kw),
        "fig45": _load_run(SENSORLESS if decouple_with == PRIMARY else MEASURED),
        "low_speed": pmsm.speed_step_fig4_3(
            ob, step=LOW_SPEED, t_end_s=LOW_SPEED_T_END_S, initial_errors=(EY0, E10), **kw
        ),
    }
    runs["fig43"] = until(runs["fig45"], T_LOAD_S)
    runs["fig47"] = _parameter_run((1, 1, 1), T_END_S, decouple_with)
    runs["fig47_signs"] = {
        signs: (
            until(runs["fig47"], SWEEP_T_END_S)
            if signs == (1, 1, 1)
            else _parameter_run(signs, SWEEP_T_END_S, decouple_with)
        )
        for signs in product((1, -1), repeat=3)
    }
    return runs


def reading_runs() -> dict:
    """The runs of every reading: reading id → the runs of :func:`run_scenarios`.

    Under :data:`DESIGN_MODEL` only the load run is its own: every other run has no load, and
    with (4.55) fed by ω and i_d(0) = 0 the d current stays 0 (to rounding, ~1e-18: its loop sees
    neither ω nor ω̂), so the reluctance torque (L_q − L_d) i_d i_q vanishes and the machine is
    the design model — those runs are the :data:`MEASURED` ones (a test checks they agree to
    rounding).

    Returns
    -------
    dict
        Reading id -> its runs.
    """
    runs = {SENSORLESS: run_scenarios(PRIMARY), MEASURED: run_scenarios(VARIANT)}
    own = {"fig45": _load_run(DESIGN_MODEL)}
    own["fig43"] = until(own["fig45"], T_LOAD_S)
    runs[DESIGN_MODEL] = {**runs[MEASURED], **own}
    return runs


def _parameter_run(signs, t_end_s: float, decouple_with: str):
    return pmsm.parameter_errors_fig4_7(
        lambda p: drive_observer(drive_design(p)),
        factors=_factors(signs),
        step=STEP,
        t_end_s=t_end_s,
        decouple_with=decouple_with,
    )


def until(run, t_s: float):
    """The part of a :class:`~replication.simulate.pmsm.DriveRun` up to ``t_s`` (inclusive).

    Parameters
    ----------
    run : DriveRun
        A run.
    t_s : float
        The end [s].

    Returns
    -------
    DriveRun
    """
    keep = run.t_s <= t_s * (1 + TIME_RTOL)
    return dataclasses.replace(
        run,
        t_s=run.t_s[keep],
        t_pu=run.t_pu[keep],
        sigma=run.sigma[keep],
        on_surface=run.on_surface[keep],
        signals={k: v[keep] for k, v in run.signals.items()},
    )


def _factors(signs) -> dict:
    return {k: 1 + s * PARAM_ERROR for k, s in zip(("Rs", "Ld", "Lq"), signs)}


def _signs_label(signs) -> str:
    return ", ".join(f"{k} {'+' if s > 0 else '−'}10 %" for k, s in zip(("R_s", "L_d", "L_q"), signs))


# ---------------------------------------------------------------- tuning (no simulation)
def tuning_claims() -> dict[str, Recomputed]:
    """The tuning values and rules of "Guidelines for Tuning", in exact rationals.

    Returns
    -------
    dict[str, Recomputed]
        Claim id -> its recomputed value.
    """
    a, p, a_s, g = (Fraction(str(v)) for v in (ALPHA, POLE, ALPHA_S, GAMMA1))
    rc = {
        "ch4.tuning_alpha": Recomputed(ALPHA),
        "ch4.tuning_p": Recomputed(POLE),
        "ch4.tuning_alpha_s": Recomputed(ALPHA_S),
        "ch4.tuning_gamma1": Recomputed(GAMMA1),
    }
    rc["ch4.tuning_order"] = Recomputed(
        bool(a > abs(p) > a_s),
        display=f"α > p > α_s is {a > p > a_s} with p = {p}; with the bandwidth |p|: "
        f"{a} > {abs(p)} > {a_s} is {a > abs(p) > a_s}",
        correction="read p as the observer's bandwidth |p| = 0.15 (the printed p = −0.15 is a pole, and −0.15 < α_s)",
    )
    r1, r2 = a / abs(p), abs(p) / a_s
    rc["ch4.tuning_decades"] = Recomputed(
        bool(r1 >= DECADE and r2 >= DECADE),
        display=f"α/|p| = {float(r1):.4g}, |p|/α_s = {float(r2):.4g}",
        counterexample=f"|p|/α_s = 0.15/0.02 = {float(r2):g} < {DECADE}: the observer and speed bandwidths chosen are "
        "less than a decade apart"
        if r2 < DECADE
        else None,
    )
    one_pct = abs(p) / 100
    ratio = one_pct / g
    near = bool(1 / NEIGHBOURHOOD_FACTOR <= ratio <= NEIGHBOURHOOD_FACTOR)
    rc["ch4.tuning_gamma_rule"] = Recomputed(
        near,
        display=f"1 % of |p| = {float(one_pct):g}; Γ1 = {float(g):g} is 1/{float(ratio):.4g} of it (neighbourhood: "
        f"within a factor √10 = {NEIGHBOURHOOD_FACTOR:.3g})",
        counterexample=None
        if near
        else f"the Γ1 = {float(g):g} used is {float(ratio):g} times smaller than 1 % of |p| = "
        f"{float(one_pct):g}, more than half a decade away",
    )
    return rc


# ---------------------------------------------------------------- measurements
def _diverged(run) -> bool:
    return bool(np.isfinite(run.diverged_at_s))


def _approx(measured: float, printed: float) -> bool:
    return bool(np.isfinite(measured) and abs(measured - printed) <= APPROXIMATELY_RTOL * abs(printed))


def _run_state(run) -> str:
    return (
        f"stopped at {fmt_num(run.diverged_at_s * 1e3, 4)} ms when |ω̂| or |e_1| passed {pmsm.DIVERGENCE_BOUND:g} pu"
        if _diverged(run)
        else f"ran {fmt_num(run.t_s[-1], 4)} s"
    )


def _max_abs(run, key: str, mask=None) -> float:
    v = np.abs(run[key] if mask is None else run[key][mask])
    return float(np.max(v)) if v.size else np.nan


def sampled_relay_sawtooth(des, h_s: float = SAMPLE_S, t_end_s: float = WINDOW_S) -> dict:
    """The error equation (4.21) with the sign term sampled every ``h_s`` (zero-order hold,
    the linear part exact: :func:`scipy.signal.cont2discrete`): the saw-tooth a fixed-step or
    digital implementation of Γ1 sgn(e_y) produces, and its size after reaching.

    Parameters
    ----------
    des : ObserverDesign
        The drive's design (:func:`drive_design`).
    h_s : float
        The sampling period [s].
    t_end_s : float
        The horizon [s].

    Returns
    -------
    dict
        The sample times, the error, h_s, the first sign flip, the band after reaching and Γ1 h.
    """
    from scipy.signal import cont2discrete

    Nb, B = des.error_equation()
    h = h_s / pmsm.T_BASE_S
    Ad, Bd, *_ = cont2discrete((Nb, B, np.eye(2), np.zeros((2, 1))), h, method="zoh")
    n = int(round(t_end_s / h_s))
    e = np.empty((n + 1, 2))
    e[0] = (EY0, E10)
    for k in range(n):
        e[k + 1] = Ad @ e[k] + Bd[:, 0] * np.sign(e[k, 0])
    flips = np.flatnonzero(np.diff(np.sign(e[:, 0])) != 0)
    tail = e[n // 2 :, 0]
    return {
        "t_s": np.arange(n + 1) * h_s,
        "e": e,
        "h_s": h_s,
        "first_flip_s": float(flips[0] * h_s) if flips.size else np.nan,
        "band": float(np.max(np.abs(tail))),
        "gamma_h": float(-B[0, 0] * h),
    }


# ---------------------------------------------------------------- the behaviour claims
#: the computations behind a run that the sensorless loop stops: the closed form of the
#: instability and the event-located simulation (they agree: tests/test_ch4.py)
SENSORLESS_CHECKS = (
    "closed form: ė_1 = (N22 − E21 (L_q/L_d) i_q) e_1 on e_y = 0 grows once i_q > i_q* (decoupling_instability)",
    "event-located simulation of the closed loop (simulate_nonlinear_sliding): the run stops when "
    "|ω̂| or |e_1| passes 10 pu",
)


def behaviour_claims(runs: dict, des, reading: str) -> dict[str, Recomputed]:
    """Every behaviour of §4.4.5 measured on the runs of one reading (:data:`DRIVE_READINGS`).

    Parameters
    ----------
    runs : dict
        The runs of the reading (:func:`run_scenarios`).
    des : ObserverDesign
        The drive's design (:func:`drive_design`).
    reading : str
        The reading's id.

    Returns
    -------
    dict[str, Recomputed]
        Claim id -> its recomputed value.
    """
    cex = _sensorless_counterexample(des) if reading == SENSORLESS else None
    rc = {}
    rc.update(fig42_claims(runs["fig42"], des))
    rc.update(speed_step_claims(runs["fig43"], cex, sensorless_instability_text(des) if cex else None))
    rc.update(load_claims(runs["fig45"], cex, DESIGN_LOAD if reading == DESIGN_MODEL else MACHINE_LOAD))
    rc.update(parameter_claims(runs["fig47"], runs["fig47_signs"], runs["fig43"], cex))
    rc["ch4.low_speed"] = low_speed_claim(runs["low_speed"], cex)
    sampled = _controller_structures() if cex else {}
    for cid, v in rc.items():
        if not (v.counterexample and v.counterexample == cex):
            continue
        v.checked_by = SENSORLESS_CHECKS
        if cid in sampled:  # below ω* (or before the speed matters) the controllers could matter: sampled
            v.choices = ChoiceCheck(
                "the speed controller's structure (the thesis gives only its bandwidth α_s)",
                "the IMC rule of the assumption ch4.controllers and the 1-DOF PI 'pi_2alpha'",
                (("IMC", False), ("pi_2alpha", sampled[cid])),
            )
        else:
            v.choices = ChoiceCheck(
                "the controller structure and gains and the sliding gain Γ1",
                "the threshold i_q* depends on p, n_d, n_q only (sensorless_threshold), and "
                "holding 1 pu needs i_q ≥ B_m/k_T > i_q* whatever the controllers",
                analytic=True,
            )
    return rc


def _controller_structures() -> dict[str, bool]:
    """The sensorless claims that do not rest on holding 1 pu — the low-speed run and the current rise
    time — rerun with the other speed-controller structure: does the claim then hold?"""
    ob = drive_observer(drive_design())
    g = pmsm.controller_gains(pmsm.NOMINAL, speed_rule="pi_2alpha")
    low = pmsm.simulate_drive(
        pmsm.DriveSetup(ob, gains=g, speed_ref=((0.0, LOW_SPEED),), decouple_with=PRIMARY),
        LOW_SPEED_T_END_S,
        initial_errors=(EY0, E10),
    )
    step = pmsm.simulate_drive(pmsm.DriveSetup(ob, gains=g, speed_ref=((0.0, STEP),), decouple_with=PRIMARY), T_LOAD_S)
    return {
        "ch4.low_speed": low_speed_claim(low, None).value,
        "ch4.current_rise_time": speed_step_claims(step, None)["ch4.current_rise_time"].value,
    }


def sensorless_instability_text(des) -> str:
    """The derivation and numbers behind the primary configuration's failures (the evidence).

    Parameters
    ----------
    des : ObserverDesign
        The drive's design (:func:`drive_design`).

    Returns
    -------
    str
    """
    d = decoupling_instability(des.matrices["E"], des.N_blocks[1, 1])
    return (
        f"With (4.55) evaluated with ω̂, the machine obeys (4.56) plus e_1 [(L_q/L_d) i_q; −(L_d/L_q) i_d; 0], and the "
        f"error equation gains P times it: ė_1 = N21 e_y + (N22 − E21 (L_q/L_d) i_q + E22 (L_d/L_q) i_d) e_1 (N22 = "
        f"{d['N22']:.4g}, −E21 L_q/L_d = {d['coefficient']:.4g}). On e_y = 0 (i_d = 0) e_1 grows for every i_q > "
        f"{d['iq_star']:.3g} pu, and holding any speed above {d['omega_star']:.3g} pu takes more than that (at 1 pu: "
        f"i_q ≥ B_m/k_T = {d['iq_at_set_speed']:.3g} pu, e_1 growing at {d['growth_at_set_speed']:.3g}/pu, e-folding "
        f"in {d['growth_time_s'] * 1e3:.3g} ms), for the printed design's p and n_d whatever the controller gains "
        "(the project's finding on the sensorless loop gives the threshold in the design parameters)."
    )


def _sensorless_counterexample(des) -> str:
    d = decoupling_instability(des.matrices["E"], des.N_blocks[1, 1])
    return (
        f"the sensorless loop ((4.55) with ω̂) makes e_1 unstable on the surface for every i_q > {d['iq_star']:.3g} pu "
        f"and cannot slide at any speed above {d['omega_star']:.3g} pu with the printed design (p = −0.15, "
        f"n_d = n_q = 0.0001), whatever the controller gains (derivation: evidence of ch4.speed_rise_time)"
    )


def fig42_claims(run, des) -> dict[str, Recomputed]:
    """Fig. 4.2 (machine at rest, speed reference 0): first arrival on e_y = 0, sustained
    sliding, decay of e_1 on the surface, and Theorem 1's reaching-time bound."""
    ts = pmsm.sustained_sliding_from(run)
    first = run.reaching_time_s
    after = run.t_s >= ts if np.isfinite(ts) else np.zeros(run.t_s.shape, bool)
    ey_after = _max_abs(run, "e_y", after)
    rcc = pmsm.reaching_condition_check(des.N_blocks, GAMMA1, EY0, E10)
    shown = (
        f"first arrival on e_y = 0 at {fmt_num(first * 1e3, 4)} ms (a crossing: sliding needs |e_1| ≤ Γ1/|N12| = "
        f"{rcc['e1_bound_for_sliding']:.3g}, e_1(0) is {rcc['decay_factor_needed']:.3g} times larger); "
        f"sliding without interruption from {fmt_num(ts * 1e3, 4)} ms; max |e_y| after = {ey_after:.1e}"
    )
    out = {
        "ch4.fig42_finite_time": Recomputed(
            bool(np.isfinite(ts) and ey_after <= SLIDING_ZERO), display=shown, depends_on=("ch4.fig42_operating_point",)
        ),
        "ch4.fig42_sliding": Recomputed(
            bool(np.isfinite(ts)), display=shown, depends_on=("ch4.fig42_operating_point",)
        ),
    }
    out["ch4.fig42_convergence"] = _fig42_convergence(run, des, ts, after, ey_after)
    out["ch4.thm1_reaching_bound"] = _reaching_bound(run, des, first, ts)
    return out


def _fig42_convergence(run, des, ts, after, ey_after) -> Recomputed:
    """e → 0 along the surface: e_y ≡ 0 after t_s, |e_1| never increasing there, and zero (to
    SLIDING_ZERO) at the end of the run.  (No exponential envelope: in the drive, the terms
    (4.56) omits — the reluctance torque — perturb the reduced dynamics ė_1 = N22 e_1.)"""
    if not np.isfinite(ts):
        return Recomputed(False, display="never slides", depends_on=("ch4.fig42_operating_point",))
    e1, tt = np.abs(run["e_1"][after]), run.t_s[after]
    rise = float(np.max(np.diff(e1), initial=0.0))
    ok = bool(ey_after <= SLIDING_ZERO and rise <= SLIDING_ZERO and e1[-1] <= SLIDING_ZERO)
    return Recomputed(
        ok,
        display=f"on the surface |e_1| falls from {e1[0]:.3g} at {fmt_num(ts * 1e3, 4)} ms to "
        f"{e1[-1]:.2g} at {fmt_num(tt[-1], 3)} s without increasing (largest step up "
        f"{rise:.1e}); e_y ≡ 0 meanwhile",
        depends_on=("ch4.fig42_operating_point",),
    )


def reaching_condition_runs(des, gammas=REACHING_GAMMAS) -> list[dict]:
    """Theorem 1 where its hypothesis holds: the error equation (4.21) of ``des`` from Fig. 4.2's
    initial errors with switching gains Γ1 large enough for (4.20) along the whole approach,
    integrated exactly (:func:`replication.simulate.sliding.simulate_sliding`, time in per unit).

    Returns
    -------
    list of dict
        Per Γ1: eta (the largest constant with e_y ė_y ≤ −η |e_y| until the onset, from (4.21a)
        on the run), first arrival and onset of sustained sliding (per unit), the bound
        |e_y(0)|/η, and whether (4.20) held on every sample before the onset.
    """
    from ..simulate.sliding import simulate_sliding
    from ._common import sliding_events

    N = des.N_blocks
    out = []
    for g in gammas:
        r = simulate_sliding(N, np.array([[-g], [0.0]]), np.array([[1.0, 0.0]]), [EY0, E10], REACHING_T_END, REACHING_H)
        first, onset = sliding_events(r.t, r.s, r.reaching_times[0])
        ey, e1 = r.x[:, 0], r.x[:, 1]
        before = (r.t < onset) & (ey != 0)
        dey = N[0, 0] * ey + N[0, 1] * e1 - g * np.sign(ey)
        eta = float(np.min(-np.sign(ey[before]) * dey[before])) if before.any() else np.nan
        out.append(
            dict(
                gamma1=g,
                eta=eta,
                first=first,
                onset=onset,
                bound=abs(EY0) / eta if eta > 0 else np.inf,
                hypothesis=bool(eta > 0),
            )
        )
    return out


def _reaching_bound(run, des, first, ts) -> Recomputed:
    """Theorem 1: t_s ≤ ‖e_y(0)‖/η, with t_s the onset of sustained sliding ("e(t) slide along the
    surface, t ≥ t_s").  Tested on :func:`reaching_condition_runs`, where (4.20) holds; Fig. 4.2's
    run (Γ1 = 0.0001) is reported with its first crossing and its onset: there (4.20) stops holding
    after the first crossing, so the theorem says nothing about that run."""
    tests = reaching_condition_runs(des)
    holds = all(t["hypothesis"] and t["onset"] <= t["bound"] * (1 + BOUND_SLACK) for t in tests)
    N, ey, e1 = des.N_blocks, run["e_y"], run["e_1"]
    before = run.t_s < first
    dey = N[0, 0] * ey + N[0, 1] * e1 - GAMMA1 * np.sign(ey)
    eta = float(np.min(-np.sign(ey[before]) * dey[before])) if before.any() else np.nan
    bound_s = abs(EY0) / eta * pmsm.T_BASE_S if eta > 0 else np.inf
    runs = "; ".join(
        f"Γ1 = {t['gamma1']:g}: η = {t['eta']:.3g}/pu, t_s = {fmt_num(t['onset'] * pmsm.T_BASE_S * 1e3, 4)} "
        f"ms (first arrival {fmt_num(t['first'] * pmsm.T_BASE_S * 1e3, 4)} ms) ≤ "
        f"{fmt_num(t['bound'] * pmsm.T_BASE_S * 1e3, 4)} ms"
        for t in tests
    )
    return Recomputed(
        holds,
        depends_on=("ch4.fig42_operating_point",),
        display=f"where (4.20) holds along the approach ((4.21) from Fig. 4.2's errors): {runs}. Fig. 4.2's run "
        f"(Γ1 = {GAMMA1:g}): first crossing {fmt_num(first * 1e3, 4)} ms (bound with η = {eta:.3g}/pu up to it: "
        f"{fmt_num(bound_s * 1e3, 4)} ms), sustained sliding from {fmt_num(ts * 1e3, 4)} ms",
        checked_by=(
            "exact integration of (4.21) (simulate_sliding, event-located arrivals)",
            "η from (4.21a) on every sample before the onset",
        ),
        note=(
            "Timed at the onset of sustained sliding (Theorem 1's t_s), the bound holds on every run where its "
            "hypothesis (4.20) holds. On Fig. 4.2's run (Γ1 = 0.0001) (4.20) fails after the first crossing "
            f"(|N12 e_1| > Γ1), the onset ({fmt_num(ts * 1e3, 4)} ms) exceeds the bound computed up to the crossing, "
            "and the theorem does not apply: that run neither confirms nor refutes it."
        ),
    )


def speed_step_claims(run, cex, evidence: str | None = None) -> dict[str, Recomputed]:
    """Figs. 4.3/4.4: current and speed rise times, overshoot (1 pu step at t = 0)."""
    m = pmsm.speed_step_metrics(run, STEP)
    state = _run_state(run)
    ok = not _diverged(run)
    ideal_speed = np.log(9.0) / ALPHA_S * pmsm.T_BASE_S
    rc = {
        "ch4.current_rise_time": Recomputed(
            bool(ok and 1e-3 <= m["current_rise_s"] <= 2e-3),
            display=f"10–90 % rise of i_q: {fmt_num(m['current_rise_s'] * 1e3, 4)} ms ({state})",
            counterexample=None if ok else cex,
            depends_on=("ch4.controllers",),
        ),
        "ch4.speed_rise_time": Recomputed(
            bool(ok and _approx(m["speed_rise_s"], 0.1)),
            display=f"10–90 % rise of ω: {fmt_num(m['speed_rise_s'] * 1e3, 4)} ms (ideal first-order loop α_s/(s + α_s): "
            f"{fmt_num(ideal_speed * 1e3, 4)} ms; {state})",
            counterexample=None if ok else cex,
            depends_on=("ch4.controllers",),
            evidence=evidence,
            note=None
            if not ok
            else "The rise time depends on the speed and current controllers, which the thesis does "
            "not give beyond their bandwidths.",
        ),
        "ch4.speed_overshoot": Recomputed(
            bool(ok and _approx(m["overshoot_pct"], 10.0)),
            display=f"overshoot of ω: {fmt_num(m['overshoot_pct'], 3)} % ({state})",
            counterexample=None if ok else cex,
            depends_on=("ch4.controllers",),
            note=None
            if not ok
            else "A PI loop tuned for a first-order closed loop has little overshoot; 10 % needs "
            "a controller structure the thesis does not give.",
        ),
    }
    return rc


def load_claims(run, cex, load_label: str = MACHINE_LOAD) -> dict[str, Recomputed]:
    """Figs. 4.5/4.6: recovery of the speed and the errors after the 0.2 load step at 1.5 s
    (``load_label`` says how the load enters the plant in ``run``)."""
    t, w = run.t_s, run["omega"]
    after = t > T_LOAD_S
    ok = not _diverged(run) and after.any()
    rc = {}
    if ok:
        i_min = int(np.argmin(np.where(after, w, np.inf)))
        gap = np.abs(STEP - w[i_min:])
        monotone = bool(np.all(np.diff(gap) <= SLIDING_ZERO))
        recovered = bool(monotone and gap[-1] < 0.5 * gap[0])
        shown = (
            f"ω dips to {w[i_min]:.4g} at {fmt_num(t[i_min], 4)} s and returns monotonically to {w[-1]:.4g} at "
            f"{fmt_num(t[-1], 3)} s ({100 * (1 - gap[-1] / gap[0]):.3g} % of the dip recovered)"
        )
    else:
        recovered, shown = False, _run_state(run)
    rc["ch4.fig45_recovery"] = Recomputed(
        recovered, display=shown, counterexample=None if ok else cex, depends_on=("ch4.controllers", "ch4.load_units")
    )
    rc.update(_load_error_claims(run, cex, load_label))
    return rc


def set_speed_claim() -> Recomputed:
    """'recovers ... back to the set speed 0.1 pu' after the 1 pu step of the same run."""
    return Recomputed(
        True,
        display=f"the reference applied before the load is {STEP:g} pu",
        correction="the set speed is the 1 pu of the step applied at t = 0; 0.1 pu is a slip for 1 pu",
    )


def _load_error_claims(run, cex, load_label: str) -> dict[str, Recomputed]:
    if _diverged(run):
        state = _run_state(run)
        return {
            k: Recomputed(False, display=state, counterexample=cex)
            for k in ("ch4.fig46_e1_negligible", "ch4.fig46_load_no_effect")
        }
    lm = pmsm.load_step_metrics(run, T_LOAD_S)
    after = run.t_s > T_LOAD_S
    p2p = float(np.ptp(run["e_1"][after]))
    phys = physical_load_conditions()
    c = phys["(4.45)"]
    no_effect = bool(
        lm["after"]["sliding_fraction"] == 1.0
        and abs(lm["tail"]["mean_e1"] - lm["before"]["mean_e1"]) <= NEGLIGIBLE_FRACTION * STEP
    )
    return {
        "ch4.fig46_e1_negligible": Recomputed(
            bool(p2p <= NEGLIGIBLE_FRACTION * STEP),
            display=f"peak-to-peak e_1 after the load step: {p2p:.3g} pu ({100 * p2p / STEP:.3g} % of the set speed)",
            depends_on=("ch4.load_units",),
        ),
        "ch4.fig46_load_no_effect": Recomputed(
            no_effect,
            depends_on=("ch4.load_units",),
            display=(
                f"{load_label}: sliding {100 * lm['after']['sliding_fraction']:.3g} % of the time after the step, "
                f"max |e_y| {lm['after']['max_abs_ey']:.3g}, e_1 settles at {lm['tail']['mean_e1']:.3g} pu "
                f"(before: {lm['before']['mean_e1']:.1e})"
            ),
            counterexample=None
            if no_effect
            else (
                f"the load enters the machine as in (4.57a), D = [0; 0; −1/J_m]; for it Theorem 2's (4.45) fails "
                f"(rank {c.lhs_rank} vs {c.rhs_rank}, margin {c.margin:.3g}), so no observer of this chapter decouples "
                f"it: the design decouples n_d = n_q = 0.0001 (§4.4.4), which the machine does not have"
            ),
            checked_by=()
            if no_effect
            else (
                "exact rank test of (4.45) for D = [0; 0; −1/J_m] (sympy rationals)",
                f"the simulated run: sliding {100 * lm['after']['sliding_fraction']:.3g} % of the time after the step",
            ),
            note=None
            if no_effect
            else "Only the design's load direction [n_d; n_q; −1/J_m] is rejected (reading "
            "ch4.reading.design_model): the machine's load moves the error off the surface.",
        ),
    }


def low_speed_claim(run, cex) -> Recomputed:
    """'capable of estimating the rotor speed even at low speed region': a 0.05 pu set speed,
    started from Fig. 4.2's initial errors; |e_1| ≤ 1 % of the set speed over the last half second."""
    if _diverged(run):
        return Recomputed(
            False,
            display=f"set speed {LOW_SPEED:g} pu: {_run_state(run)}",
            counterexample=cex,
            depends_on=("ch4.controllers",),
        )
    tail = run.t_s >= run.t_s[-1] - 0.5
    worst = _max_abs(run, "e_1", tail)
    return Recomputed(
        bool(worst <= NEGLIGIBLE_FRACTION * LOW_SPEED),
        depends_on=("ch4.controllers",),
        display=f"set speed {LOW_SPEED:g} pu: max |e_1| over the last 0.5 s {worst:.2g} pu "
        f"({100 * worst / LOW_SPEED:.2g} % of it), sliding from "
        f"{fmt_num(pmsm.sustained_sliding_from(run) * 1e3, 4)} ms",
    )


def sawtooth_claim(des) -> Recomputed:
    """Fig. 4.6's saw-tooth 'is due to the sliding mode term in the error dynamics': in continuous
    time (4.21) slides with e_y ≡ 0 from Fig. 4.2's errors (exact integration), so the saw-tooth a
    simulation shows is the sliding-mode term as a fixed-step or digital implementation samples it
    (zero-order hold every ``SAMPLE_S``): its band is of the order of Γ1 h and halves with h.

    Parameters
    ----------
    des : ObserverDesign
        The drive's design (:func:`drive_design`).

    Returns
    -------
    Recomputed
    """
    from ..simulate.sliding import simulate_sliding
    from ._common import sliding_events

    saw, half = sampled_relay_sawtooth(des), sampled_relay_sawtooth(des, h_s=SAMPLE_S / 2)
    Nb, B = des.error_equation()
    cont = simulate_sliding(Nb, B, np.array([[1.0, 0.0]]), [EY0, E10], WINDOW_S / pmsm.T_BASE_S, REACHING_H)
    onset = sliding_events(cont.t, cont.s, cont.reaching_times[0])[1]
    after = cont.t >= onset
    ey_cont = float(np.max(np.abs(cont.s[after]))) if after.any() else np.nan
    scales = bool(saw["band"] <= saw["gamma_h"] and abs(saw["band"] / half["band"] - 2) <= SAWTOOTH_SCALING_RTOL * 2)
    return Recomputed(
        bool(scales and ey_cont <= SLIDING_ZERO),
        depends_on=("ch4.sampling",),
        display=f"continuous time: e_y ≡ 0 once sliding (from {fmt_num(onset * pmsm.T_BASE_S * 1e3, 4)} ms, "
        f"max |e_y| after {ey_cont:.1e}); the sign "
        f"term sampled every {saw['h_s'] * 1e6:g} µs: saw-tooth of amplitude {saw['band']:.2g} "
        f"≤ Γ1 h = {saw['gamma_h']:.2g}, {half['band']:.2g} at h/2",
        checked_by=(
            "exact integration of (4.21) with the set-valued sign (simulate_sliding)",
            "zero-order-hold discretisation of (4.21) (scipy.signal.cont2discrete) at h and h/2",
        ),
        note="The saw-tooth is the sliding-mode term as sampled (its size scales with the sampling "
        "period); the continuous-time error dynamics themselves slide with e_y ≡ 0.",
    )


def parameter_claims(run, signs_runs: dict, nominal, cex) -> dict[str, Recomputed]:
    """Figs. 4.7/4.8: the observer designed for R_s, L_d, L_q off by ±10 %."""
    keys = (
        "ch4.fig48_switching_160ms",
        "ch4.fig47_no_control_impact",
        "ch4.fig47_speed_negligible",
        "ch4.fig47_robust",
    )
    bad = [s for s, r in signs_runs.items() if _diverged(r)]
    if _diverged(run) or bad:
        state = f"+10 % on all three: {_run_state(run)}; {len(bad)} of {len(signs_runs)} sign patterns stopped"
        return {k: Recomputed(False, display=state, counterexample=cex, depends_on=("ch4.param_signs",)) for k in keys}
    onsets = {s: pmsm.sustained_sliding_from(r) for s, r in signs_runs.items()}
    lo, hi = min(onsets.values()), max(onsets.values())
    n_t = nominal.t_s
    dw = np.abs(np.interp(n_t, run.t_s, run["omega"]) - nominal["omega"])
    e1_win = {s: _max_abs(r, "e_1", r.t_s <= WINDOW_S) for s, r in signs_runs.items()}
    e1_tail = {s: abs(float(r["e_1"][-1])) for s, r in signs_runs.items()}
    worst = max(e1_win, key=e1_win.get)
    return {
        "ch4.fig48_switching_160ms": Recomputed(
            bool(_approx(lo, 0.16) and _approx(hi, 0.16)),
            depends_on=("ch4.param_signs", "ch4.controllers"),
            display=f"sustained sliding from {fmt_num(lo * 1e3, 3)}–{fmt_num(hi * 1e3, 3)} ms over the 8 sign patterns "
            f"(+10 % on all three: {fmt_num(pmsm.sustained_sliding_from(run) * 1e3, 3)} ms)",
            note="The onset depends on the controllers and on the signs of the deviations, neither given.",
        ),
        "ch4.fig47_no_control_impact": Recomputed(
            bool(np.max(dw) <= NEGLIGIBLE_FRACTION * STEP),
            depends_on=("ch4.param_signs", "ch4.controllers"),
            display=f"max |ω − ω_nominal observer| = {np.max(dw):.2g} pu over 3 s (+10 % on all three)",
        ),
        "ch4.fig47_speed_negligible": Recomputed(
            bool(e1_win[worst] <= NEGLIGIBLE_FRACTION * STEP),
            depends_on=("ch4.param_signs",),
            display=f"max |ω − ω̂| over the first {WINDOW_S * 1e3:g} ms: {e1_win[worst]:.2g} pu at worst "
            f"({_signs_label(worst)})",
        ),
        "ch4.fig47_robust": Recomputed(
            bool(all(np.isfinite(v) for v in onsets.values()) and max(e1_tail.values()) <= NEGLIGIBLE_FRACTION * STEP),
            depends_on=("ch4.param_signs",),
            display=f"all 8 sign patterns slide and end with |ω − ω̂| ≤ {max(e1_tail.values()):.2g} pu at "
            f"{SWEEP_T_END_S:g} s",
        ),
    }
