"""Beyond the thesis (§7.2, discrete time): the switching term sampled, on the PMSM of §4.4.

Two studies on the PMSM's design model (4.57a) in per unit (time unit t_base = 1.06 ms):

* **the discrete switching law** (issue 21 item 3) — the ZOH model at one sample time, the
  Design Algorithm in discrete time (:mod:`replication.observers.discrete`, N22 at the ZOH
  image e^{−0.15 h} of the thesis' pole), and the reaching law of
  :mod:`replication.simulate.discrete_sliding` with and without the injection into e_1;
  the proved bands against the run;
* **the sampled-data study** (item 4) — the plant held at sample time h, observed by the
  continuous design run naively (forward Euler; inputs held), and by the discrete design of
  its ZOH model: errors against h, the h at which the naive observer's speed error stops
  being "negligible" (the thesis' own reading of Fig. 4.6, 1 % of the speed reference,
  found by bisection) and at which it diverges (the spectral radius of I + h N reaches 1,
  computed), and the saw-tooth of Fig. 4.6 as the band of Gao's law.
"""

from __future__ import annotations

import numpy as np

from ..domain import Domain, sample_system
from ..observers import SPECS, discrete
from ..simulate import pmsm
from ..simulate.discrete_sliding import ReachingLaw, quasi_sliding_band, simulate_error, ultimate_bound
from ..simulate.sampled_data import discrete_observer, euler_divergence_step, naive_euler, naive_hold, plant_samples
from ..systems import UnknownInputSystem
from ..tolerances import BISECT_REL, NEGLIGIBLE_FRACTION
from .ch4_design import GAMMA1, POLE
from .ch4_drive import E10, EY0, LOAD, STEP, drive_design, sampled_relay_sawtooth

__all__ = [
    "H_GRID",
    "H_LAW",
    "operating_point",
    "study_runs",
    "sampled_study",
    "chatter_step",
    "law_study",
    "sawtooth_band",
]

#: sample times of the study (per unit; 0.05 pu = 53 µs … 5 pu = 5.3 ms)
H_GRID = (0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0)
#: the load step (0.2 pu, §4.4.5) comes at T_LOAD, after the initial errors (Fig. 4.2's) have
#: decayed (e^{−0.15·80} ≈ 6e-6); the steady window is [T_LOAD, T_END]
T_LOAD, T_END = 80.0, 160.0
#: a naive run is stopped as diverged when |e| exceeds this (pu): ten times the speed reference
DIVERGED = 10.0
#: the sample time of the discrete-law study: 1 pu ≈ 1.06 ms, a 1 kHz observer
H_LAW = 1.0
#: the reaching laws of the study: the equivalent-control step (a = 0) with the switching part
#: σ = Γ1 h (the continuous gain over one sample), and Gao's law with a = 1/2
LAWS = {"deadbeat": 0.0, "gao": 0.5}
#: steps of the error-equation runs of the law study (e_1 decays as e^{−0.15 k h})
LAW_STEPS = 200


def operating_point(p: pmsm.PMSMParams = pmsm.NOMINAL):
    """(x0, u0): the steady state of (4.57a) at the speed reference STEP (1 pu), no load.

    Parameters
    ----------
    p : PMSMParams
        The machine's parameters (default: ``pmsm.NOMINAL``).

    Returns
    -------
    (ndarray, ndarray)
        x0 and u0.
    """
    iq = p.Bm * STEP / p.k_T
    return np.array([0.0, iq, STEP]), np.array([0.0, p.Rs * iq + p.psi_m * STEP])


def _plant_system():
    m = pmsm.linear_model(pmsm.NOMINAL)
    return m, UnknownInputSystem.from_matrices(m["A"], m["B"], m["C"], m["D"], m["L"])


def study_runs(h: float, des, which=("euler", "hold", "discrete")) -> dict:
    """The plant held at h and the observers of the study on its samples.

    Parameters
    ----------
    h : float
        Sample time (pu).
    des : ObserverDesign
        The continuous design (§4.4.4's algorithm for the machine model).
    which : tuple of str
        Observers to run: "euler", "hold" (naive), "discrete" (the discrete design, deadbeat
        law, with the injection into e_1) and "discrete_c0" (without it).

    Returns
    -------
    dict
        name → SampledRun; "t_load" the first sample at or after T_LOAD.
    """
    m, sysc = _plant_system()
    x0, u0 = operating_point()
    K = int(round(T_END / h))
    X = plant_samples(m["A"], m["B"], m["D"], x0, lambda t: u0, lambda t: [LOAD if t >= T_LOAD - 1e-9 else 0.0], h, K)
    Y, Z, U = X @ m["C"].T, X @ m["L"].T, np.tile(u0, (K + 1, 1))
    e0 = np.array([EY0, E10])  # Fig. 4.2's initial errors, z − ẑ
    out = {}
    if "euler" in which:
        out["euler"] = naive_euler(des, Y, U, Z, Z[0] - e0 - des.E @ Y[0], h, DIVERGED)
    if "hold" in which:
        out["hold"] = naive_hold(des, Y, U, Z, Z[0] - e0 - des.E @ Y[0], h, DIVERGED)
    if {"discrete", "discrete_c0"} & set(which):
        dd = discrete_design(h)
        law = ReachingLaw(LAWS["deadbeat"], GAMMA1 * h)
        for key, dec in (("discrete", True), ("discrete_c0", False)):
            if key in which:
                out[key] = discrete_observer(
                    dd.design, law, Y, U, Z, Z[0] - e0 - dd.design.E @ Y[0], h, DIVERGED, decouple=dec
                )
    out["t_load"] = float(np.ceil(T_LOAD / h - 1e-9) * h)
    return out


def discrete_design(h: float):
    """The Design Algorithm on the ZOH model at h, N22 at e^{POLE·h} (the ZOH image of −0.15)."""
    _, sysc = _plant_system()
    ds, _ = sample_system(sysc, h)
    return discrete.design(SPECS["unknown-input"], ds, Domain(h), poles=[np.exp(POLE * h)], sliding_gain=GAMMA1)


def _steady(run, t_load: float) -> dict:
    """Peak-to-peak of e_1 (speed) and e_y on the steady window; inf when the run diverged."""
    if np.isfinite(run.diverged_at):
        return {"e1_pp": float("inf"), "ey_pp": float("inf"), "e1_peak": float("inf")}
    w = run.t >= t_load - 1e-9
    return {
        "e1_pp": float(np.ptp(run.e[w, 1])),
        "ey_pp": float(np.ptp(run.ey[w, 0])),
        "e1_peak": float(np.max(np.abs(run.e[w, 1]))),
    }


def sampled_study() -> dict:
    """Errors against h for the naive observers and the discrete design; h_div and h_chatter.

    Returns
    -------
    dict
        h (grid), per observer the lists e1_pp, ey_pp, e1_peak; h_div (computed), h_chatter
        (bisection, naive Euler), rho_euler (spectral radius of I + h N on the grid), the
        threshold, and the band check of the naive Euler runs.
    """
    des = drive_design()
    names = ("euler", "hold", "discrete")
    res = {k: {"e1_pp": [], "ey_pp": [], "e1_peak": []} for k in names}
    band_ok = []
    for h in H_GRID:
        runs = study_runs(h, des, names)
        for k in names:
            for q, v in _steady(runs[k], runs["t_load"]).items():
                res[k][q].append(v)
        band_ok.append(_euler_band_check(runs["euler"], des, h))
    h_div = euler_divergence_step(des.N)
    rho = [float(np.max(np.abs(np.linalg.eigvals(np.eye(2) + h * des.N)))) for h in H_GRID]
    return {
        "h": list(H_GRID),
        "runs": res,
        "h_div": h_div,
        "rho_euler": rho,
        "h_chatter": chatter_step(des, h_div),
        "threshold": NEGLIGIBLE_FRACTION * STEP,
        "band_check": band_ok,
        "t_base_s": pmsm.T_BASE_S,
    }


def chatter_step(des, h_div: float) -> float:
    """The smallest h at which the naive (Euler) speed error's steady peak-to-peak reaches
    NEGLIGIBLE_FRACTION of the speed reference, by bisection on (0, h_div).

    Parameters
    ----------
    des : ObserverDesign
    h_div : float

    Returns
    -------
    float
        inf when it stays negligible up to h_div (then divergence comes first).
    """
    thr = NEGLIGIBLE_FRACTION * STEP
    f = lambda h: _steady(study_runs(h, des, ("euler",))["euler"], T_LOAD)["e1_pp"] - thr  # noqa: E731
    lo, hi = H_GRID[0], h_div * (1 - BISECT_REL)
    if f(hi) < 0:
        return float("inf")
    if f(lo) >= 0:
        return lo
    while hi - lo > BISECT_REL * hi:
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if f(mid) < 0 else (lo, mid)
    return hi


def _euler_band_check(run, des, h: float) -> dict:
    """The naive Euler e_y is Gao's law with a = 1 + h N11, σ = h Γ1 and d[k] what remains of
    e_y[k+1] (h N12 e_1 and the Euler truncation of the plant): after the load step |e_y| must
    stay within the band theorem's Δ for δ = sup |d| (when 0 ≤ a ≤ 1)."""
    Nb = des.N_blocks
    a, sigma = 1 + h * Nb[0, 0], h * float((des.Q @ des.Gamma)[0, 0])
    if np.isfinite(run.diverged_at) or not 0 <= a <= 1:
        return {"checked": False}
    ey = run.ey[:, 0]
    d = ey[1:] - a * ey[:-1] + sigma * np.sign(ey[:-1])
    w = run.t[:-1] >= T_LOAD - 1e-9
    band = quasi_sliding_band(a, sigma, float(np.max(np.abs(d[w]))))
    return {
        "checked": True,
        "band": band,
        "max_ey": float(np.max(np.abs(ey[1:][w]))),
        "sigma": sigma,
        "holds": bool(np.max(np.abs(ey[1:][w])) <= band * (1 + 1e-9)),
    }


def law_study() -> dict:
    """The discrete switching law on the ZOH PMSM at H_LAW: bands proved vs runs (item 3).

    Returns
    -------
    dict
        design, per law and coupling: the run of the error equations, the ultimate bound, the
        reaching step, whether e_y stayed in its band after reaching and e_1 within its bound.
    """
    dd = discrete_design(H_LAW)
    Nb = dd.design.N_blocks
    e0 = dd.design.Q @ np.array([EY0, E10])
    out = {"design": dd, "h": H_LAW, "laws": {}}
    for name, a in LAWS.items():
        law = ReachingLaw(a, GAMMA1 * H_LAW)
        for dec in (False, True):
            run = simulate_error(Nb, 1, law, e0, LAW_STEPS, decouple=dec)
            ub = ultimate_bound(Nb, 1, law, dec)
            k0 = run.reached
            band = law.band(float(np.max(run.delta[k0:]))) if k0 is not None else float("inf")
            out["laws"][(name, dec)] = dict(
                run=run,
                bound=ub,
                reached=k0,
                band=band,
                in_band=bool(k0 is not None and np.max(np.abs(run.ey[k0:])) <= band * (1 + 1e-9)),
                e1_end=float(np.max(np.abs(run.e1[-1]))),
                e1_ok=_e1_check(run, Nb, ub, dec),
            )
    return out


def _e1_check(run, Nb, ub, decoupled: bool) -> bool:
    """Decoupled: e_1[k] = N22^k e_1[0] exactly (to rounding).  Coupled: e_1 at the end of the run
    within the ultimate bound g·Δ∞ (the initial error's part, ρ(N22)^k |e_1(0)|, has decayed by
    then: e^{−0.15·200} ≈ 1e-13)."""
    N22, e1 = Nb[1:, 1:], run.e1
    if decoupled:
        pred = np.array([np.linalg.matrix_power(N22, k) @ e1[0] for k in range(len(e1))])
        return bool(np.max(np.abs(e1 - pred)) <= 1e-12 * max(1.0, float(np.max(np.abs(e1[0])))))
    return bool(np.max(np.abs(e1[-1])) <= ub.e1 * (1 + 1e-6))


def sawtooth_band() -> dict:
    """Fig. 4.6's saw-tooth (Chapter 4's illustration: the error equation with the sign sampled
    every 100 µs, linear part exact) against the band theorem: there e_y[k+1] = a e_y − σ sgn e_y
    + d with a, σ from the exact step (e^{N h}, Φ(h) Γ) and d = (e^{N h})_12 e_1.

    Returns
    -------
    dict
        The measured band, the theorem's band and the quantities they are computed from.
    """
    from scipy.signal import cont2discrete

    des = drive_design()
    saw = sampled_relay_sawtooth(des)
    Nb, B = des.error_equation()
    h = saw["h_s"] / pmsm.T_BASE_S
    Ad, Bd, *_ = cont2discrete((Nb, B, np.eye(2), np.zeros((2, 1))), h, method="zoh")
    e = saw["e"]
    tail = slice(len(e) // 2, None)
    delta = float(np.max(np.abs(Ad[0, 1] * e[tail, 1])))
    band = quasi_sliding_band(Ad[0, 0], -Bd[0, 0], delta)
    return {
        "h_s": saw["h_s"],
        "measured": saw["band"],
        "measured_pp": float(np.ptp(e[tail, 0])),
        "predicted": band,
        "sigma": float(-Bd[0, 0]),
        "a": float(Ad[0, 0]),
        "delta": delta,
    }
