"""The claims of §2.3.5 recomputed on the substitute data: each statement's test against the
thresholds fixed in :mod:`.data`, and the printed test data as used."""

from __future__ import annotations

from ...claims import Recomputed
from ...formatting import fmt_num
from .data import (
    CHAPTER,
    COULOMB,
    J_NOM,
    MUCH,
    NOISE_EXPLAINED,
    NOMINAL,
    PLANTS,
    ROUGHLY_SAME,
    SETTLE_MARGIN,
    SS_WINDOW,
    SUBSTITUTE,
    THESIS_OBSERVERS,
    VERY_CLOSE,
)

__all__ = ["open_claims", "closed_claims", "data_entries", "COMPONENTS"]

#: ratios below this are rounding (superposition holds exactly for the linear observers): shown as a bound
DISPLAY_FLOOR = 1e-6
# ------------------------------------------------------------------ claims
_OL_DEPS = tuple(
    f"{CHAPTER}.{k}"
    for k in ("plant", "noise", "step", "initial", "hgo", "smo", "neso", "equal_noise", "integration", "metrics")
)
_CL_DEPS = tuple(
    f"{CHAPTER}.{k}"
    for k in (
        "plant",
        "noise",
        "initial",
        "smo",
        "neso",
        "equal_noise",
        "controller",
        "profile",
        "integration",
        "metrics",
    )
)
COMPONENTS = ("pos", "vel")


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
    return {c: m[(cond, num)][c] / m[(cond, den)][c] for c in COMPONENTS}


def _fmt_ratios(label: str, r: dict) -> str:
    return f"{label}: position {fmt_num(r['pos'], 3)}, velocity {fmt_num(r['vel'], 3)}"


def open_claims(m: dict, tune: dict) -> dict:
    """The open-loop claims (Figs 2.6–2.8 and the conclusions), each tested against its threshold.

    Parameters
    ----------
    m : dict
        :func:`~.metrics.open_metrics` result.
    tune : dict
        :func:`~.tuning.equal_noise_rule` result.

    Returns
    -------
    dict
        claim id -> Recomputed.
    """
    P = f"{CHAPTER}."
    obs3 = THESIS_OBSERVERS
    # Fig. 2.6, nominal plant
    well = all(m[("nominal", o)][f"{c}_unexplained"] <= NOISE_EXPLAINED for o in obs3 for c in COMPONENTS)
    acc = {c: _spread(m[("nominal", o)][f"{c}_ss"] for o in obs3) for c in COMPONENTS}
    sens = {"pos": _spread(tune["pos_rms"][o] for o in obs3), "vel": _spread(tune["vel_rms"][o] for o in obs3)}
    steady_ok = well and all(v <= ROUGHLY_SAME for v in (*acc.values(), *sens.values()))
    unexpl = ", ".join(
        f"{o} {_small(m[('nominal', o)]['pos_unexplained'])}/{_small(m[('nominal', o)]['vel_unexplained'])}"
        for o in obs3
    )
    rc = {
        P + "ol_nominal_steady": _claim(
            steady_ok,
            f"unexplained/noise RMS (position/velocity): {unexpl}; spread of steady RMS errors: position "
            f"{fmt_num(acc['pos'], 3)}, velocity {fmt_num(acc['vel'], 3)}; spread of noise-only RMS: position "
            f"{fmt_num(sens['pos'], 3)}, velocity {fmt_num(sens['vel'], 3)} (velocity equalised by the tuning rule)",
            f"in steady state ({SS_WINDOW[0]:g}-{SS_WINDOW[1]:g} s) the error not explained by the noise is below "
            f"{NOISE_EXPLAINED:g} of the noise-only RMS for every observer and both states ('perform well'), and the largest "
            f"over smallest steady RMS error and noise-only RMS are at most {ROUGHLY_SAME:g} for both states ('roughly the "
            "same'). The velocity noise-only RMS is equal by the tuning rule, so the independent content is the rest.",
            _OL_DEPS,
        )
    }
    ts = {o: m[("nominal", o)]["t_settle"] for o in obs3}
    rc[P + "ol_nominal_neso_slower"] = _claim(
        ts["NESO"] > max(ts["HGO"], ts["SMO"]) + SETTLE_MARGIN,
        "settling times (noise-free runs, band = common noise RMS "
        + fmt_num(tune["target"], 3)
        + " rad/s): "
        + ", ".join(f"{o} {fmt_num(ts[o], 4)} s" for o in obs3),
        f"the NESO's velocity-error settling time exceeds the HGO's and the SMO's by more than {SETTLE_MARGIN:g} s.",
        _OL_DEPS,
    )
    # Fig. 2.7, Coulomb friction
    fr = {o: _ratios(m, "friction", "HGO", o) for o in ("NESO", "SMO")}
    rc[P + "ol_friction_much_more_robust"] = _claim(
        all(v > MUCH for r in fr.values() for v in r.values()),
        "; ".join(_fmt_ratios(f"HGO/{o} RMS error", fr[o]) for o in fr),
        f"with the friction, the HGO's RMS position and velocity errors over the run exceed both the NESO's and the "
        f"SMO's by more than a factor {MUCH:g} ('much more robust').",
        _OL_DEPS + (f"{CHAPTER}.friction",),
    )
    # Fig. 2.8, doubled inertia
    ine = {c: {o: m[("inertia", o)][c] for o in obs3} for c in COMPONENTS}
    close = {c: ine[c]["SMO"] / ine[c]["NESO"] for c in COMPONENTS}
    best = all(ine[c]["NESO"] < min(ine[c]["SMO"], ine[c]["HGO"]) and ine[c]["SMO"] < ine[c]["HGO"] for c in COMPONENTS)
    shown = "; ".join(f"{c}: " + ", ".join(f"{o} {fmt_num(ine[c][o], 3)}" for o in obs3) for c in COMPONENTS)
    rc[P + "ol_inertia_neso_best"] = _claim(
        best and all(v <= VERY_CLOSE for v in close.values()),
        f"RMS errors (rad, rad/s) {shown}; SMO/NESO: position {fmt_num(close['pos'], 3)}, velocity "
        f"{fmt_num(close['vel'], 3)}",
        f"with doubled inertia the NESO has the smallest RMS position and velocity error, the SMO the second smallest, "
        f"and the SMO's is within a factor {VERY_CLOSE:g} of the NESO's ('very closely followed').",
        _OL_DEPS + (f"{CHAPTER}.inertia",),
    )
    spread_i = {c: _spread(ine[c].values()) for c in COMPONENTS}
    rc[P + "ol_inertia_similar"] = _claim(
        all(v <= ROUGHLY_SAME for v in spread_i.values()),
        f"largest/smallest RMS error: position {fmt_num(spread_i['pos'], 3)}, velocity {fmt_num(spread_i['vel'], 3)}",
        f"with doubled inertia the largest over smallest RMS error of the three is at most {ROUGHLY_SAME:g} for both "
        "states ('very similar trajectories').",
        _OL_DEPS + (f"{CHAPTER}.inertia",),
    )
    agg = {o: _ratios(m, "aggregate", "HGO", o) for o in ("NESO", "SMO")}
    rc[P + "ol_smo_neso_better"] = _claim(
        all(v > 1.0 for r in agg.values() for v in r.values()),
        "; ".join(_fmt_ratios(f"HGO/{o} aggregate RMS", agg[o]) for o in agg),
        "over the three open-loop tests (RMS of the three RMS errors) the HGO's position and velocity errors exceed "
        "both the NESO's and the SMO's ('better').",
        _OL_DEPS + (f"{CHAPTER}.friction", f"{CHAPTER}.inertia"),
    )
    rc[P + "concl_much_better"] = _claim(
        all(v > MUCH for r in agg.values() for v in r.values()),
        "; ".join(_fmt_ratios(f"HGO/{o} aggregate RMS", agg[o]) for o in agg),
        f"over the three open-loop tests the HGO's aggregate position and velocity errors exceed both the NESO's and the "
        f"SMO's by more than a factor {MUCH:g} ('much better').",
        _OL_DEPS + (f"{CHAPTER}.friction", f"{CHAPTER}.inertia"),
    )
    rc[P + "concl_slightly_stronger"] = _claim(
        all(1.0 < v <= MUCH for r in fr.values() for v in r.values()),
        "; ".join(_fmt_ratios(f"HGO/{o} RMS error with friction", fr[o]) for o in fr),
        f"with the friction (the open-loop external disturbance; the HGO is not in the closed-loop tests) the HGO's "
        f"position and velocity errors exceed the NESO's and the SMO's by a factor between 1 and {MUCH:g} ('slightly "
        "stronger'). This and ol_friction_much_more_robust test the same ratios against exclusive ranges: at most one "
        "can be REPRODUCED.",
        _OL_DEPS + (f"{CHAPTER}.friction",),
    )
    sup = {(cond, o): _ratios(m, cond, o, "NESO") for cond in ("friction", "inertia") for o in ("HGO", "SMO")}
    rc[P + "abstract_eso_superior"] = _claim(
        all(v > MUCH for r in sup.values() for v in r.values()),
        "; ".join(_fmt_ratios(f"{o}/NESO ({cond})", r) for (cond, o), r in sup.items()),
        f"in the dynamic-uncertainty (inertia) and disturbance (friction) tests, the HGO's and the SMO's RMS position "
        f"and velocity errors exceed the NESO's by more than {MUCH:g} ('much superior'). 'Sensor noise' cannot be "
        "tested: the comparison makes the noise sensitivities equal by design, as the thesis says it did.",
        _OL_DEPS + (f"{CHAPTER}.friction", f"{CHAPTER}.inertia"),
    )
    return rc


def data_entries() -> dict:
    """The test data the thesis prints, as used (uncounted entries).

    Returns
    -------
    dict
        claim id -> Recomputed.
    """
    P = f"{CHAPTER}."
    return {
        P + "data_coulomb": Recomputed(
            PLANTS["friction"].coulomb,
            display=f"{fmt_num(PLANTS['friction'].coulomb)} N m, i.e. b F_c = {fmt_num(NOMINAL.b * COULOMB)} rad/s^2 "
            f"with J = {fmt_num(J_NOM)} kg m^2",
            depends_on=(f"{CHAPTER}.plant", f"{CHAPTER}.friction"),
            note=f"Used as printed, on the substitute plant. {SUBSTITUTE}",
        ),
        P + "data_inertia": Recomputed(
            PLANTS["inertia"].J / J_NOM - 1.0,
            display=f"J = {fmt_num(PLANTS['inertia'].J)} kg m^2 = {fmt_num(PLANTS['inertia'].J / J_NOM)} x nominal",
            depends_on=(f"{CHAPTER}.plant", f"{CHAPTER}.inertia"),
            note=f"Used as printed, on the substitute plant. {SUBSTITUTE}",
        ),
    }


def closed_claims(cm: dict) -> dict:
    """The closed-loop claims (Figs 2.10–2.12), each tested against its threshold.

    Parameters
    ----------
    cm : dict
        :func:`~.metrics.closed_metrics` result.

    Returns
    -------
    dict
        claim id -> Recomputed.
    """
    P = f"{CHAPTER}."
    nom = _spread(cm[("nominal", o)]["rms"] for o in ("SMO", "NESO"))
    rc = {
        P + "cl_nominal_similar": _claim(
            nom <= ROUGHLY_SAME,
            f"RMS tracking error: SMO loop {fmt_num(cm[('nominal', 'SMO')]['rms'], 3)} rad, NESO loop "
            f"{fmt_num(cm[('nominal', 'NESO')]['rms'], 3)} rad (larger/smaller {fmt_num(nom, 3)})",
            f"for the nominal plant the larger over the smaller RMS tracking error r - y of the two loops is at most "
            f"{ROUGHLY_SAME:g} ('similar output responses').",
            _CL_DEPS,
        )
    }
    for cond, cid, dep in (
        ("friction", "cl_friction_neso_robust", "friction"),
        ("sinusoid", "cl_disturbance_neso_robust", "disturbance"),
    ):
        ratio = cm[(cond, "SMO")]["rms"] / cm[(cond, "NESO")]["rms"]
        rc[P + cid] = _claim(
            ratio > ROUGHLY_SAME,
            f"RMS tracking error: SMO loop {fmt_num(cm[(cond, 'SMO')]['rms'], 3)} rad, NESO loop "
            f"{fmt_num(cm[(cond, 'NESO')]['rms'], 3)} rad (SMO/NESO {fmt_num(ratio, 3)})",
            f"with the {'Coulomb friction' if cond == 'friction' else 'sinusoidal disturbance'} the SMO loop's RMS "
            f"tracking error exceeds the NESO loop's by more than {ROUGHLY_SAME:g} (no longer 'similar': the "
            "differences 'become apparent', in the NESO's favour).",
            _CL_DEPS + (f"{CHAPTER}.{dep}",),
        )
    return rc
