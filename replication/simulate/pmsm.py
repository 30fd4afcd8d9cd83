"""The speed-sensorless PMSM drive of §4.4.5 in per unit: plant, controllers, observer, scenarios.

Plant (§4.4.1), per unit, time in units of t_base = 1/ω_base = 0.00106 s (Table 4.2), with
the nonlinear terms kept:

    L_d i_d' = −R_s i_d + ω L_q i_q + u_d                                   (4.54a)
    L_q i_q' = −R_s i_q − ω L_d i_d − ψ_m ω + u_q                           (4.54b)
    T_m      = (3/2) n_p [ψ_m i_q − (L_q − L_d) i_d i_q]                     (4.53c)
    J_m ω'   = T_m − T_l − B_m ω                                            (4.53d)

(4.53b) prints +ω L_d i_d/L_q; (4.54b), the standard dq model and the decoupling (4.55b)
all have −ω L_d i_d, which is used here.  (4.54c) prints an extra factor ψ_m in the
reluctance term (harmless at ψ_m = 1 pu).

Control (Fig. 4.1, §4.4.5): the decoupling (4.55) with the *estimated* speed ω̂,

    u_d = u'_d − L_q ω̂ i_q,        u_q = u'_q + L_d ω̂ i_d,

so the linear model (4.56) holds only up to (ω − ω̂) terms; PI current controllers (d and
q, i_d reference 0) and a PI speed controller fed by ω̂, no anti-windup and no limits
(the thesis has none).  Gains by the internal-model-control rule of L. Harnefors and
H.-P. Nee, "Model-based current control of AC machines using the internal model control
method", IEEE Trans. Ind. Appl. 34(1):133–141, 1998, eq. (19): K_p = α L, K_i = α R for
the plant 1/(Ls + R), giving i/i_ref = α/(s + α).  The same rule applied to the mechanical
plant k_T/(J s + B) (k_T = (3/2) n_p ψ_m, ideal current loop) gives K_p = α_s J/k_T,
K_i = α_s B/k_T and ω/ω_ref = α_s/(s + α_s) (``speed_rule="imc"``, the default).
``speed_rule="pi_2alpha"`` is the 1-DOF PI with K_p = 2α_s J/k_T, K_i = α_s² J/k_T (the
gains of Harnefors' 2-DOF speed controller with integral bandwidth α_i = α_s, as
documented in the motulator project, used as a 1-DOF PI); it is offered for sensitivity
only.  Bandwidths α = 2, α_s = 0.02 pu (§4.4.5 "Guidelines for tuning").

Observer (4.4)–(4.6): ẇ = N w + J y + H u + Γ sgn(K e), ẑ = w + E y, y = [i_d, i_q],
u = [u'_d, u'_q], z = [i_q, ω], K e = e_y = G y − K_s ẑ = i_q − î_q with G = [0 1],
K_s = [1 0], Γ = [Γ1; 0], Γ1 = 0.0001 > 0 (error dynamics (4.21a):
ė_y = N11 e_y + N12 e1 − Γ1 sgn(e_y)).  The observer is a plain mapping of matrices
``{"N", "J", "H", "E", "G", "K_surface", "Gamma1"}`` so recomputed designs plug in;
:data:`PRINTED_OBSERVER` holds the ones printed in §4.4.4.

Assumptions (the thesis leaves these open or is inconsistent):

* Parameters: Table 4.3 prints L_d = 0.033, L_q = 0.035 pu, but the printed A and B
  (R_s/L_d = 0.1121, 1/L_d = 3.0303, 1/L_q = 2.8571, ψ_m/L_q = 2.8571) need L_d = 0.33,
  L_q = 0.35, as do Tables 4.1/4.2 (1.6 mH per phase × 942 rad/s / (103 V / 23.1 A)
  = 0.338 pu).  :data:`NOMINAL` (the default) uses 0.33/0.35; :data:`TABLE_4_3` keeps
  the printed 0.033/0.035 for callers who want them.
* Load torque in the units of (4.53d) (the thesis' "0.2 pu" taken as T_l = 0.2, i.e.
  0.2/k_T = 0.044 pu of q current in steady state); in the physical plant it enters the
  speed equation only (the n_d, n_q of the design's D are sensor-noise directions, not
  load paths); ``load_leak`` adds them to the plant for "as designed" runs.
* The controller's model (gains, decoupling) is the plant's unless ``control_model`` is
  given; in the parameter-error scenario only the observer's model is perturbed
  ("deviations ... used in the observer model", §4.4.5).
* Initial state: machine at rest, controllers' integrators zero, observer started with
  the requested estimation errors (zero unless stated; Figs 4.3–4.8 give none).  Fig. 4.2's
  operating point is not given: the machine at rest with speed reference 0 ("startup").
* Decoupling with ω̂ by default (a sensorless drive has no ω); ``decouple_with="true"``
  runs (4.55) literally, with the plant's ω, for comparison.
* The divergence stop (:data:`DIVERGENCE_BOUND`) is checked at step ends: the recorded stop
  time is the first step end past the bound, not an interpolated crossing.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np

from .nonlinear_sliding import NonlinearSlidingResult, simulate_nonlinear_sliding

__all__ = [
    "T_BASE_S",
    "PMSMParams",
    "NOMINAL",
    "TABLE_4_3",
    "PRINTED_OBSERVER",
    "ControllerGains",
    "controller_gains",
    "linear_model",
    "observer_residuals",
    "DriveSetup",
    "DriveModel",
    "DriveRun",
    "simulate_drive",
    "output_times",
    "convergence_fig4_2",
    "speed_step_fig4_3",
    "load_step_fig4_5",
    "parameter_errors_fig4_7",
    "steady_state",
    "hold_speed",
    "rise_time",
    "overshoot",
    "sustained_sliding_from",
    "reaching_condition_check",
    "crossing_time",
    "speed_step_metrics",
    "load_step_metrics",
    "error_dynamics_fig4_2",
    "sliding_fraction",
]

#: Table 4.2: the time base, seconds per per-unit time (1/ω_base, ω_base = 942 rad/s).
T_BASE_S = 0.00106

#: Integration accuracy of the scenarios: relative/absolute per-step error of the smooth
#: dynamics.  Currents and speed are O(0.01–1) pu and the estimation errors O(1e-3);
#: atol = 1e-9 resolves e_1 six decades below its initial size; rtol = 1e-7 keeps the
#: speed within 1e-7 pu of a run at rtol = 1e-11 (tests; measured 2e-10 to 3e-9).
SCENARIO_RTOL, SCENARIO_ATOL = 1e-7, 1e-9
#: Output grid (per-unit time): right after each reference or load step the samples are
#: OUTPUT_DT_MIN apart (1/100 of the current loop's time constant 1/α = 0.5 pu, so a
#: 10–90 % rise of ln 9/α = 1.1 pu is resolved to ~1 %), the spacing growing by
#: OUTPUT_GROWTH per unit time since the step up to OUTPUT_DT_MAX (≈ 0.5 ms, 1/18 of the
#: observer's oscillation period 2π/0.69 pu, enough to draw Figs 4.2–4.8).  Linear
#: interpolation between samples is then accurate to < 1e-3 of the rise times.
OUTPUT_DT_MIN, OUTPUT_GROWTH, OUTPUT_DT_MAX = 0.005, 0.05, 0.5
#: A run stops as diverged when |ω̂| or |e_1| exceeds this (pu): ten times rated speed,
#: far outside any physical operating point of the machine (Table 4.1: 1 pu = rated).
DIVERGENCE_BOUND = 10.0


@dataclass(frozen=True)
class PMSMParams:
    """Machine parameters in per unit (Table 4.3), all as the plant model (4.53) uses them.

    Parameters
    ----------
    Rs, Ld, Lq, psi_m, Jm, Bm : float
        Stator resistance, d/q inductances, magnet flux, inertia, damping (per unit).
    n_p : int
        Pole pairs (6 poles, Table 4.1), inside the torque (4.53c).
    """

    Rs: float = 0.037
    Ld: float = 0.33
    Lq: float = 0.35
    psi_m: float = 1.0
    Jm: float = 109.3
    Bm: float = 0.1256
    n_p: int = 3

    @property
    def k_T(self) -> float:
        """Torque per q current, (3/2) n_p ψ_m (4.53c)."""
        return 1.5 * self.n_p * self.psi_m

    def scaled(self, *, Rs: float = 1.0, Ld: float = 1.0, Lq: float = 1.0) -> PMSMParams:
        """The same machine with R_s, L_d, L_q multiplied by the given factors (§4.4.5 ±10 %)."""
        return dataclasses.replace(self, Rs=self.Rs * Rs, Ld=self.Ld * Ld, Lq=self.Lq * Lq)


#: Default: the parameters consistent with the printed A, B of §4.4.4 (L_d = 0.33, L_q = 0.35).
NOMINAL = PMSMParams()
#: Table 4.3 exactly as printed (L_d = 0.033, L_q = 0.035): inconsistent with the printed A, B.
TABLE_4_3 = PMSMParams(Ld=0.033, Lq=0.035)

#: The observer printed in §4.4.4 (G, K_s from (4.10)–(4.12), Γ1 from "Guidelines for tuning").
PRINTED_OBSERVER = {
    "N": np.array([[-0.0430, -3.9109], [0.1231, -0.15]]),
    "E": np.array([[0.4969, 0.5031], [-99.9811, -0.0189]]),
    "J": np.array([[391.0480, 0.0523], [3.8483, 0.0648]]),
    "H": np.array([[-1.6730, 1.2906], [336.6367, 0.0491]]),
    "G": np.array([[0.0, 1.0]]),
    "K_surface": np.array([[1.0, 0.0]]),
    "Gamma1": 0.0001,
}


def linear_model(p: PMSMParams, n_d: float = 1e-4, n_q: float = 1e-4):
    """A, B, C, D, L of (4.57a), (4.58) and §4.4.4 (D = [n_d, n_q, −1/J_m]ᵀ, L picks i_q, ω).

    Parameters
    ----------
    p : PMSMParams
    n_d, n_q : float, optional
        The current-sensor noise entries of D (§4.4.4: 0.0001).

    Returns
    -------
    dict of numpy arrays with keys ``A, B, C, D, L``
    """
    A = np.array([[-p.Rs / p.Ld, 0.0, 0.0], [0.0, -p.Rs / p.Lq, -p.psi_m / p.Lq], [0.0, p.k_T / p.Jm, -p.Bm / p.Jm]])
    B = np.array([[1 / p.Ld, 0.0], [0.0, 1 / p.Lq], [0.0, 0.0]])
    C = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    D = np.array([[n_d], [n_q], [-1 / p.Jm]])
    L = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    return {"A": A, "B": B, "C": C, "D": D, "L": L}


def observer_residuals(
    observer: Mapping, p: PMSMParams, n_d: float = 1e-4, n_q: float = 1e-4, D: np.ndarray | None = None
) -> dict:
    """Theorem 1's constraints on a given observer: (4.17) PA − NP − JC, (4.18) PB − H, (4.19) PD.

    P = L − E C (4.13).  ``D`` overrides the model's D (e.g. the printed −0.0091).

    Parameters
    ----------
    observer : mapping with N, J, H, E
    p : PMSMParams
    n_d, n_q : float, optional
    D : (3, 1) array, optional

    Returns
    -------
    dict with P and the three residual matrices, keyed ``"P"``, ``"(4.17)"``, ``"(4.18)"``, ``"(4.19)"``
    """
    m = linear_model(p, n_d, n_q)
    Dm = m["D"] if D is None else np.asarray(D, dtype=float).reshape(3, 1)
    N, J, H, E = (np.asarray(observer[k], dtype=float) for k in ("N", "J", "H", "E"))
    P = m["L"] - E @ m["C"]
    return {"P": P, "(4.17)": P @ m["A"] - N @ P - J @ m["C"], "(4.18)": P @ m["B"] - H, "(4.19)": P @ Dm}


@dataclass(frozen=True)
class ControllerGains:
    """PI gains: current loops (d, q) and speed loop (output: q current reference)."""

    kp_d: float
    ki_d: float
    kp_q: float
    ki_q: float
    kp_s: float
    ki_s: float
    alpha: float
    alpha_s: float
    speed_rule: str


def controller_gains(
    model: PMSMParams, alpha: float = 2.0, alpha_s: float = 0.02, speed_rule: str = "imc"
) -> ControllerGains:
    """IMC PI gains (Harnefors & Nee 1998, eq. (19)) for the bandwidths of §4.4.5.

    Parameters
    ----------
    model : PMSMParams
        The controller's machine model.
    alpha, alpha_s : float, optional
        Closed-loop bandwidths of the current and speed loops (pu; thesis: 2 and 0.02).
    speed_rule : {"imc", "pi_2alpha"}, optional
        ``"imc"``: K_p = α_s J/k_T, K_i = α_s B/k_T; ``"pi_2alpha"``: K_p = 2α_s J/k_T,
        K_i = α_s² J/k_T (see the module docstring).

    Returns
    -------
    ControllerGains

    Raises
    ------
    ValueError
        Unknown ``speed_rule`` or non-positive bandwidths.
    """
    if not (alpha > 0 and alpha_s > 0):
        raise ValueError(f"bandwidths must be positive (alpha = {alpha}, alpha_s = {alpha_s})")
    kT = model.k_T
    if speed_rule == "imc":
        kp_s, ki_s = alpha_s * model.Jm / kT, alpha_s * model.Bm / kT
    elif speed_rule == "pi_2alpha":
        kp_s, ki_s = 2 * alpha_s * model.Jm / kT, alpha_s**2 * model.Jm / kT
    else:
        raise ValueError(f"unknown speed_rule {speed_rule!r} (use 'imc' or 'pi_2alpha')")
    return ControllerGains(
        alpha * model.Ld, alpha * model.Rs, alpha * model.Lq, alpha * model.Rs, kp_s, ki_s, alpha, alpha_s, speed_rule
    )


@dataclass(frozen=True, eq=False)
class DriveSetup:
    """Everything a closed-loop run needs.

    Parameters
    ----------
    observer : mapping
        ``{"N", "J", "H", "E", "G", "K_surface", "Gamma1"}`` (2×2, 2×2, 2×2, 2×2, 1×2, 1×2, scalar).
    plant : PMSMParams, optional
        The simulated machine (default :data:`NOMINAL`).
    control_model : PMSMParams, optional
        The controllers' model (gains, decoupling); default: the plant's.
    gains : ControllerGains, optional
        Default: :func:`controller_gains` of the control model (α = 2, α_s = 0.02, IMC).
    speed_ref, load : tuple of (time_s, value)
        Step signals: the value holds from its time on (0 before the first); speed in pu,
        load torque T_l in the units of (4.53d).
    load_leak : (float, float)
        Coefficients of T_l in i_d' and i_q' of the *plant* (the first two entries of its
        D; 0 physically; (1e-4, 1e-4) reproduces the design's D of §4.4.4).
    decouple_with : {"estimate", "true"}
        The speed in the decoupling (4.55): the observer's ω̂ (a sensorless drive; the
        default) or the plant's ω (as (4.55) is printed; a simulation-only idealisation).
        With ω̂ the estimation error feeds back through the decoupling: ė_1 gains
        −E[1,0] (L_q/L_d) i_q e_1, and with E[1,0] ≈ −91…−100 (§4.4.4's designs) the loop
        diverges within milliseconds once i_q > 0 (tests/test_pmsm.py).
    reluctance : bool
        Keep the reluctance torque −(3/2) n_p (L_q − L_d) i_d i_q of (4.53c) (the machine); False
        drops it, as (4.56d) does, so that with ``decouple_with="true"`` and ``load_leak`` = the
        design's (n_d, n_q) the plant is exactly the design model (4.57a) with its D.
    """

    observer: Mapping
    plant: PMSMParams = NOMINAL
    control_model: PMSMParams | None = None
    gains: ControllerGains | None = None
    speed_ref: tuple = ((0.0, 1.0),)
    load: tuple = ()
    load_leak: tuple = (0.0, 0.0)
    decouple_with: str = "estimate"
    reluctance: bool = True


def _steps(spec):
    times = np.array([float(t) / T_BASE_S for t, _ in spec])
    vals = [float(v) for _, v in spec]
    if np.any(np.diff(times) <= 0):
        raise ValueError(f"step times must increase: {spec}")
    return times, vals


def _step_value(times, vals, t):
    v = 0.0
    for tj, vj in zip(times, vals):
        if t >= tj:
            v = vj
    return v


class DriveModel:
    """The closed loop as x' = f(x) + Γσ, σ ∈ Sgn(K x), x = [i_d, i_q, ω, ξ_d, ξ_q, ξ_s, w1, w2].

    ξ_d, ξ_q, ξ_s are the integrator states of the d, q and speed PI controllers; w the
    observer state (4.4).  K x = e_y = G y − K_s (w + E y) (4.12); Γ = [0, …, 0, Γ1, 0]ᵀ,
    so that ė_y = … − Γ1 sgn(e_y) as in (4.21a).
    """

    def __init__(self, setup: DriveSetup):
        self.setup = setup
        p = setup.plant
        cm = setup.control_model or p
        g = setup.gains or controller_gains(cm)
        ob = setup.observer
        N, J, H, E = (np.asarray(ob[k], dtype=float).reshape(2, 2) for k in ("N", "J", "H", "E"))
        G = np.asarray(ob["G"], dtype=float).reshape(1, 2)
        Ks = np.asarray(ob["K_surface"], dtype=float).reshape(1, 2)
        self.Gamma1 = float(ob["Gamma1"])
        if not (np.allclose(G, [[0, 1]]) and np.allclose(Ks, [[1, 0]])):
            raise ValueError("this drive model estimates z = [i_q, ω] (§4.4.4): G must be [0 1] and K_s [1 0]")
        self.N, self.J, self.H, self.E = N, J, H, E
        self.p, self.cm, self.g = p, cm, g
        self.ref_t, self.ref_v = _steps(setup.speed_ref)
        self.load_t, self.load_v = _steps(setup.load) if setup.load else (np.array([]), [])
        self.leak = tuple(float(v) for v in setup.load_leak)
        if setup.decouple_with not in ("estimate", "true"):
            raise ValueError(f"decouple_with must be 'estimate' or 'true', not {setup.decouple_with!r}")
        self.true_dec = setup.decouple_with == "true"
        self.rel = 1.0 if setup.reluctance else 0.0
        self.breakpoints = tuple(sorted(set(self.ref_t.tolist()) | set(self.load_t.tolist())))
        # e_y = i_q − (w1 + E11 i_d + E12 i_q)
        self.K = np.array([[-E[0, 0], 1 - E[0, 1], 0, 0, 0, 0, -1, 0]])
        self.Gamma = np.zeros((8, 1))
        self.Gamma[6, 0] = self.Gamma1
        self._Nl, self._Jl, self._Hl, self._El = N.tolist(), J.tolist(), H.tolist(), E.tolist()
        self._build_jac_const()

    def inputs(self, t):
        """(ω_ref, T_l) at per-unit time t (right-continuous steps)."""
        return _step_value(self.ref_t, self.ref_v, t), _step_value(self.load_t, self.load_v, t)

    def rhs(self, t, x):
        """f(t, x): plant (4.54a,b), (4.53c,d), decoupling (4.55) with ω̂, PIs, observer without Γσ."""
        idd, iq, w, xd, xq, xs, w1, w2 = x.tolist()
        r, Tl = self.inputs(t)
        p, cm, g = self.p, self.cm, self.g
        (N11, N12), (N21, N22) = self._Nl
        (J11, J12), (J21, J22) = self._Jl
        (H11, H12), (H21, H22) = self._Hl
        (_, _), (E21, E22) = self._El
        wh = w2 + E21 * idd + E22 * iq
        es = r - wh
        iqr = g.kp_s * es + xs
        udp = -g.kp_d * idd + xd
        uqp = g.kp_q * (iqr - iq) + xq
        wd = w if self.true_dec else wh
        ud = udp - cm.Lq * wd * iq
        uq = uqp + cm.Ld * wd * idd
        return np.array(
            [
                (-p.Rs * idd + w * p.Lq * iq + ud) / p.Ld + self.leak[0] * Tl,
                (-p.Rs * iq - w * p.Ld * idd - p.psi_m * w + uq) / p.Lq + self.leak[1] * Tl,
                (1.5 * p.n_p * (p.psi_m * iq - self.rel * (p.Lq - p.Ld) * idd * iq) - Tl - p.Bm * w) / p.Jm,
                -g.ki_d * idd,
                g.ki_q * (iqr - iq),
                g.ki_s * es,
                N11 * w1 + N12 * w2 + J11 * idd + J12 * iq + H11 * udp + H12 * uqp,
                N21 * w1 + N22 * w2 + J21 * idd + J22 * iq + H21 * udp + H22 * uqp,
            ]
        )

    def jac(self, t, x):
        """∂f/∂x, analytic: a constant part plus the products ω i, ω̂ i and i_d i_q of rows 0–2."""
        idd, iq, w = float(x[0]), float(x[1]), float(x[2])
        p, cm = self.p, self.cm
        Jm = self._jac_const.copy()
        wd = w if self.true_dec else float(x[7] + self.E[1, 0] * idd + self.E[1, 1] * iq)
        # row 0: (ω L_q i_q − L_q ŵ i_q)/L_d
        Jm[0, 1] += (p.Lq * w - cm.Lq * wd) / p.Ld
        Jm[0, 2] += p.Lq * iq / p.Ld
        Jm[0] -= cm.Lq * iq / p.Ld * self._d_wd
        # row 1: (−ω L_d i_d + L_d ŵ i_d)/L_q
        Jm[1, 0] += (-p.Ld * w + cm.Ld * wd) / p.Lq
        Jm[1, 2] -= p.Ld * idd / p.Lq
        Jm[1] += cm.Ld * idd / p.Lq * self._d_wd
        # row 2: reluctance torque −(3/2) n_p (L_q − L_d) i_d i_q / J_m
        c = 1.5 * p.n_p * (p.Lq - p.Ld) / p.Jm * self.rel
        Jm[2, 0] -= c * iq
        Jm[2, 1] -= c * idd
        return Jm

    def _build_jac_const(self):
        """The state-independent part of ∂f/∂x (PI laws and observer are linear in x)."""
        p, g, E = self.p, self.g, self.E
        I8 = np.eye(8)
        d_wh = np.array([E[1, 0], E[1, 1], 0, 0, 0, 0, 0, 1.0])
        self._d_wd = I8[2] if self.true_dec else d_wh
        d_iqr = -g.kp_s * d_wh + I8[5]
        d_udp = -g.kp_d * I8[0] + I8[3]
        d_uqp = g.kp_q * (d_iqr - I8[1]) + I8[4]
        Jc = np.zeros((8, 8))
        Jc[0] = (-p.Rs * I8[0] + d_udp) / p.Ld
        Jc[1] = (-p.Rs * I8[1] - p.psi_m * I8[2] + d_uqp) / p.Lq
        Jc[2] = (1.5 * p.n_p * p.psi_m * I8[1] - p.Bm * I8[2]) / p.Jm
        Jc[3] = -g.ki_d * I8[0]
        Jc[4] = g.ki_q * (d_iqr - I8[1])
        Jc[5] = -g.ki_s * d_wh
        Jc[6:8, 6:8] = self.N
        Jc[6:8, 0:2] += self.J
        Jc[6:8] += np.outer(self.H[:, 0], d_udp) + np.outer(self.H[:, 1], d_uqp)
        self._jac_const = Jc

    def initial_state(
        self, ey0: float = 0.0, e10: float = 0.0, plant_state=(0.0, 0.0, 0.0), controller_state=(0.0, 0.0, 0.0)
    ) -> np.ndarray:
        """x(0): the machine in ``plant_state``, the PI integrators ξ_d, ξ_q, ξ_s in
        ``controller_state`` (zero by default), ẑ(0) = z(0) − [e_y(0), e_1(0)]."""
        idd, iq, w = (float(v) for v in plant_state)
        y = np.array([idd, iq])
        z = np.array([iq, w])
        wv = z - np.array([ey0, e10]) - self.E @ y
        return np.array([idd, iq, w, *(float(v) for v in controller_state), wv[0], wv[1]])

    def signals(self, t_pu: np.ndarray, X: np.ndarray) -> dict:
        """Everything a figure or claim needs, from the recorded states (vectorised)."""
        idd, iq, w, xd, xq, xs, w1, w2 = X.T
        g, cm, E = self.g, self.cm, self.E
        inp = np.array([self.inputs(tt) for tt in t_pu]).reshape(-1, 2)
        r, Tl = inp[:, 0], inp[:, 1]
        wh = w2 + E[1, 0] * idd + E[1, 1] * iq
        iqh = w1 + E[0, 0] * idd + E[0, 1] * iq
        iqr = g.kp_s * (r - wh) + xs
        udp = -g.kp_d * idd + xd
        uqp = g.kp_q * (iqr - iq) + xq
        p = self.p
        wd = w if self.true_dec else wh
        return {
            "i_d": idd,
            "i_q": iq,
            "omega": w,
            "omega_hat": wh,
            "iq_hat": iqh,
            "e_y": iq - iqh,
            "e_1": w - wh,
            "iq_ref": iqr,
            "ud_p": udp,
            "uq_p": uqp,
            "ud": udp - cm.Lq * wd * iq,
            "uq": uqp + cm.Ld * wd * idd,
            "torque": 1.5 * p.n_p * (p.psi_m * iq - self.rel * (p.Lq - p.Ld) * idd * iq),
            "speed_ref": r,
            "load": Tl,
        }


@dataclass(frozen=True, eq=False)
class DriveRun:
    """A closed-loop run: time in seconds and in per unit, every signal, and the integration record.

    ``signals`` holds i_d, i_q, omega, omega_hat, iq_hat, e_y, e_1, iq_ref, ud_p, uq_p
    (the decoupled voltages u'), ud, uq, torque, speed_ref, load (arrays over ``t_s``).
    ``reaching_time_s`` is the first arrival on e_y = 0, ``sliding_onset_s`` the start of
    the first step that slides (σ interior), both nan if never.  ``diverged_at_s`` is the
    time the run was stopped because |ω̂| or |e_1| passed :data:`DIVERGENCE_BOUND` (nan if
    it was not).
    """

    t_s: np.ndarray
    t_pu: np.ndarray
    signals: dict
    sigma: np.ndarray
    on_surface: np.ndarray
    reaching_time_s: float
    sliding_onset_s: float
    integration: NonlinearSlidingResult
    setup: DriveSetup
    diverged_at_s: float = np.nan

    def __getitem__(self, name):
        return self.signals[name]


def output_times(t_end: float, events=(0.0,)) -> np.ndarray:
    """The output grid (per-unit time): dense after each event, coarser later (see OUTPUT_DT_*).

    Parameters
    ----------
    t_end : float
        End time (pu).
    events : sequence of float
        Times of the reference and load steps (pu).

    Returns
    -------
    numpy.ndarray
    """
    ev = sorted({float(e) for e in events if 0 <= e < t_end})
    out = []
    for j, e in enumerate(ev):
        stop = ev[j + 1] if j + 1 < len(ev) else t_end
        t = e
        while t < stop:
            out.append(t)
            t += min(OUTPUT_DT_MAX, OUTPUT_DT_MIN + OUTPUT_GROWTH * (t - e))
    out.append(t_end)
    return np.array(out)


def simulate_drive(
    setup: DriveSetup,
    t_end_s: float,
    *,
    initial_errors=(0.0, 0.0),
    plant_state=(0.0, 0.0, 0.0),
    controller_state=(0.0, 0.0, 0.0),
    rtol: float = SCENARIO_RTOL,
    atol: float = SCENARIO_ATOL,
    h_max: float = np.inf,
    h: float | None = None,
    divergence_bound: float = DIVERGENCE_BOUND,
) -> DriveRun:
    """Run the closed loop of Fig. 4.1 from t = 0 to ``t_end_s`` seconds.

    Parameters
    ----------
    setup : DriveSetup
    t_end_s : float
        End time in seconds.
    initial_errors : (float, float), optional
        e_y(0), e_1(0) of the observer (4.8).
    plant_state : (float, float, float), optional
        i_d(0), i_q(0), ω(0).
    controller_state : (float, float, float), optional
        ξ_d(0), ξ_q(0), ξ_s(0), the PI integrators (see :func:`steady_state`).
    rtol, atol, h_max, h : optional
        Integration controls (see :func:`simulate_nonlinear_sliding`); ``h`` in per unit
        gives fixed steps.  Steps also end on the output grid :func:`output_times`.
    divergence_bound : float, optional
        Stop when |ω̂| or |e_1| exceeds it (pu).

    Returns
    -------
    DriveRun
    """
    model = DriveModel(setup)
    x0 = model.initial_state(*initial_errors, plant_state=plant_state, controller_state=controller_state)
    E2 = model.E[1]

    def diverged(t, x):
        wh = x[7] + E2[0] * x[0] + E2[1] * x[1]
        return abs(wh) > divergence_bound or abs(x[2] - wh) > divergence_bound

    t_end = t_end_s / T_BASE_S
    res = simulate_nonlinear_sliding(
        model.rhs,
        model.Gamma,
        model.K,
        x0,
        t_end,
        jac=model.jac,
        h=h,
        rtol=rtol,
        atol=atol,
        h_max=h_max,
        stop_when=diverged,
        breakpoints=[b for b in model.breakpoints if b > 0],
        t_eval=output_times(t_end, (0.0,) + model.breakpoints),
    )
    sig = model.signals(res.t, res.x)
    return DriveRun(
        res.t * T_BASE_S,
        res.t,
        sig,
        res.sigma[:, 0],
        res.on_surface[:, 0],
        res.reaching_times[0] * T_BASE_S,
        res.sliding_onset[0] * T_BASE_S,
        res,
        setup,
        res.stats["stopped_at"] * T_BASE_S,
    )


# ---------------------------------------------------------------- scenarios (§4.4.5)


def steady_state(speed: float, plant: PMSMParams = NOMINAL) -> tuple[tuple, tuple]:
    """(plant state, controller state) of the decoupled loop holding ``speed`` without load:
    i_d = 0, i_q = B_m ω/k_T (the damping alone), the speed PI's integrator ξ_s = i_q (zero
    speed error), the q PI's ξ_q = u'_q = R_s i_q + ψ_m ω ((4.56b) at rest), ξ_d = 0.

    Parameters
    ----------
    speed : float
        ω (pu).
    plant : PMSMParams, optional

    Returns
    -------
    ((i_d, i_q, ω), (ξ_d, ξ_q, ξ_s))
    """
    iq = plant.Bm * speed / plant.k_T
    return (0.0, iq, speed), (0.0, plant.Rs * iq + plant.psi_m * speed, iq)


def hold_speed(
    observer: Mapping,
    *,
    speed: float,
    e10: float,
    t_end_s: float,
    plant: PMSMParams = NOMINAL,
    decouple_with: str = "estimate",
    **kwargs,
) -> DriveRun:
    """The loop started in :func:`steady_state` at ``speed`` with the reference there, and the
    observer off by e_1(0) = ``e10`` only: does the drive hold the speed?

    Parameters
    ----------
    observer : mapping
    speed, e10, t_end_s : float
    plant : PMSMParams, optional
    decouple_with : {"estimate", "true"}, optional
    **kwargs
        Passed to :func:`simulate_drive`.

    Returns
    -------
    DriveRun
    """
    x_plant, x_ctrl = steady_state(speed, plant)
    setup = DriveSetup(observer, plant=plant, speed_ref=((0.0, speed),), decouple_with=decouple_with)
    return simulate_drive(
        setup, t_end_s, initial_errors=(0.0, e10), plant_state=x_plant, controller_state=x_ctrl, **kwargs
    )


def convergence_fig4_2(
    observer: Mapping,
    *,
    ey0: float = 0.005,
    e10: float = 0.0055,
    t_end_s: float = 0.3,
    plant: PMSMParams = NOMINAL,
    decouple_with: str = "estimate",
    **kwargs,
) -> DriveRun:
    """Fig. 4.2: the observer started with e_y(0) = 0.005, e_1(0) = 0.0055.

    Operating point (an assumption: the thesis does not give one; "startup" is the
    context it names): the machine at rest, speed reference 0, no load.

    Parameters
    ----------
    observer : mapping
        Observer matrices (see :class:`DriveSetup`).
    ey0, e10 : float, optional
        Initial estimation errors of i_q and ω (§4.4.5).
    t_end_s : float, optional
    plant : PMSMParams, optional
    decouple_with : {"estimate", "true"}, optional
    **kwargs
        Passed to :func:`simulate_drive`.

    Returns
    -------
    DriveRun
    """
    setup = DriveSetup(observer, plant=plant, speed_ref=((0.0, 0.0),), decouple_with=decouple_with)
    return simulate_drive(setup, t_end_s, initial_errors=(ey0, e10), **kwargs)


def error_dynamics_fig4_2(
    observer: Mapping, *, ey0: float = 0.005, e10: float = 0.0055, t_end_s: float = 0.3, h_s: float = 1e-5
):
    """The linear error system (4.21) alone from the same initial errors (what Fig. 3.1 shows for Ch. 3).

    ė_y = N11 e_y + N12 e_1 − Γ1 sgn(e_y), ė_1 = N21 e_y + N22 e_1, integrated exactly by
    :func:`replication.simulate.sliding.simulate_sliding` (time in per unit inside).

    Parameters
    ----------
    observer : mapping with N, Gamma1
    ey0, e10, t_end_s : float, optional
    h_s : float, optional
        Output step in seconds.

    Returns
    -------
    (t_s, SlidingResult)
    """
    from .sliding import simulate_sliding

    N = np.asarray(observer["N"], dtype=float)
    Gam = np.array([[-float(observer["Gamma1"])], [0.0]])
    r = simulate_sliding(N, Gam, np.array([[1.0, 0.0]]), [ey0, e10], t_end_s / T_BASE_S, h_s / T_BASE_S)
    return r.t * T_BASE_S, r


def speed_step_fig4_3(
    observer: Mapping,
    *,
    step: float = 1.0,
    t_end_s: float = 3.0,
    plant: PMSMParams = NOMINAL,
    initial_errors=(0.0, 0.0),
    decouple_with: str = "estimate",
    **kwargs,
) -> DriveRun:
    """Figs 4.3/4.4: a speed-reference step of ``step`` pu at t = 0 (sensorless, ω̂ fed back).

    Parameters
    ----------
    observer : mapping
    step : float, optional
        Speed reference (pu).
    t_end_s : float, optional
    plant : PMSMParams, optional
    initial_errors : (float, float), optional
        e_y(0), e_1(0); the thesis does not say, zero is assumed.
    decouple_with : {"estimate", "true"}, optional
    **kwargs
        Passed to :func:`simulate_drive`.

    Returns
    -------
    DriveRun
    """
    setup = DriveSetup(observer, plant=plant, speed_ref=((0.0, step),), decouple_with=decouple_with)
    return simulate_drive(setup, t_end_s, initial_errors=initial_errors, **kwargs)


def load_step_fig4_5(
    observer: Mapping,
    *,
    step: float = 1.0,
    load: float = 0.2,
    t_load_s: float = 1.5,
    t_end_s: float = 3.0,
    plant: PMSMParams = NOMINAL,
    decouple_with: str = "estimate",
    load_leak=(0.0, 0.0),
    reluctance: bool = True,
    **kwargs,
) -> DriveRun:
    """Figs 4.5/4.6: the 1 pu speed step, then a load-torque step ``load`` at ``t_load_s``.

    The text says the speed "recovers back to the set speed 0.1 pu" although the step is
    1 pu; this runs the 1 pu reference (the measured recovery is reported, not assumed).

    Parameters
    ----------
    observer : mapping
    step, load, t_load_s, t_end_s : float, optional
        Speed reference (pu), load torque T_l (units of (4.53d)), its time and the end (s).
    plant : PMSMParams, optional
    decouple_with : {"estimate", "true"}, optional
    load_leak : (float, float), optional
    reluctance : bool, optional
        See :class:`DriveSetup`.
    **kwargs
        Passed to :func:`simulate_drive`.

    Returns
    -------
    DriveRun
    """
    setup = DriveSetup(
        observer,
        plant=plant,
        speed_ref=((0.0, step),),
        load=((t_load_s, load),),
        decouple_with=decouple_with,
        load_leak=tuple(load_leak),
        reluctance=reluctance,
    )
    return simulate_drive(setup, t_end_s, **kwargs)


def parameter_errors_fig4_7(
    design_observer: Callable[[PMSMParams], Mapping],
    *,
    factors: Mapping | None = None,
    plant: PMSMParams = NOMINAL,
    step: float = 1.0,
    t_end_s: float = 3.0,
    decouple_with: str = "estimate",
    **kwargs,
) -> DriveRun:
    """Figs 4.7/4.8: the speed step with the observer designed for a machine model with
    R_s, L_d, L_q off by the given factors (§4.4.5: ±10 %); the plant and the controllers
    keep the true parameters.

    Parameters
    ----------
    design_observer : callable PMSMParams -> mapping
        Designs the observer (§4.3 algorithm) for the given model; the caller supplies it.
    factors : mapping, optional
        ``{"Rs": f, "Ld": f, "Lq": f}`` (default all 1.1).
    plant : PMSMParams, optional
    step, t_end_s : float, optional
    decouple_with : {"estimate", "true"}, optional
    **kwargs
        Passed to :func:`simulate_drive`.

    Returns
    -------
    DriveRun
    """
    factors = dict(factors or {"Rs": 1.1, "Ld": 1.1, "Lq": 1.1})
    observer = design_observer(plant.scaled(**factors))
    setup = DriveSetup(observer, plant=plant, speed_ref=((0.0, step),), decouple_with=decouple_with)
    return simulate_drive(setup, t_end_s, **kwargs)


# ---------------------------------------------------------------- measurements


def crossing_time(t: np.ndarray, y: np.ndarray, level: float) -> float:
    """First time y reaches ``level`` (from below if it starts below), by linear interpolation; nan if never.

    Parameters
    ----------
    t, y : arrays
    level : float

    Returns
    -------
    float
    """
    above = (y >= level) if y[0] < level else (y <= level)
    idx = np.flatnonzero(above)
    if idx.size == 0:
        return np.nan
    i = int(idx[0])
    if i == 0:
        return float(t[0])
    y0, y1 = y[i - 1], y[i]
    return float(t[i - 1] + (t[i] - t[i - 1]) * (level - y0) / (y1 - y0))


def rise_time(
    t: np.ndarray, y: np.ndarray, final: float, initial: float = 0.0, lo: float = 0.1, hi: float = 0.9
) -> float:
    """10–90 % rise time (default) of y from ``initial`` towards ``final``; nan if not reached.

    Parameters
    ----------
    t, y : arrays
    final, initial, lo, hi : float, optional

    Returns
    -------
    float
    """
    a = crossing_time(t, y, initial + lo * (final - initial))
    b = crossing_time(t, y, initial + hi * (final - initial))
    return b - a


def overshoot(y: np.ndarray, final: float, initial: float = 0.0) -> float:
    """Peak overshoot in per cent of the step (negative: the peak stays below ``final``).

    Parameters
    ----------
    y : array
    final, initial : float, optional

    Returns
    -------
    float
    """
    return float(100.0 * (np.max(y) - final) / (final - initial))


def sustained_sliding_from(run: DriveRun) -> float:
    """Start (s) of the last uninterrupted stretch on e_y = 0 that lasts to the end (the last
    arrival, located inside its step); nan if the run ends off the surface.

    Parameters
    ----------
    run : DriveRun

    Returns
    -------
    float
    """
    on = run.on_surface
    if not on[-1]:
        return np.nan
    off = np.flatnonzero(~on)
    return float(run.t_s[0] if off.size == 0 else run.t_s[off[-1] + 1])


def sliding_fraction(run: DriveRun, mask=None) -> float:
    """Fraction of the time (within ``mask`` of the samples) spent sliding on e_y = 0.

    A step counts as sliding when it starts and ends on the surface.

    Parameters
    ----------
    run : DriveRun
    mask : bool array over the samples, optional

    Returns
    -------
    float
    """
    dt = np.diff(run.t_s)
    slid = run.on_surface[1:] & run.on_surface[:-1]
    m = np.ones_like(slid) if mask is None else np.asarray(mask)[1:]
    total = float(np.sum(dt[m]))
    return float(np.sum(dt[m & slid]) / total) if total > 0 else np.nan


def speed_step_metrics(run: DriveRun, step: float = 1.0) -> dict:
    """The numbers §4.4.5 states for the speed step, measured on ``run``.

    current_rise_s: 10–90 % rise of i_q towards its reference at t = 0+ (the speed PI's
    first output; the speed loop is 100× slower, so this is the current loop's step
    response); speed_rise_s / speed_hat_rise_s: 10–90 % of ``step`` for ω and ω̂;
    overshoot_pct (ω) and overshoot_hat_pct (ω̂); sliding times; max |e_y| while sliding.

    Parameters
    ----------
    run : DriveRun
    step : float, optional

    Returns
    -------
    dict
    """
    t, s = run.t_s, run.signals
    sliding = run.on_surface
    return {
        "current_rise_s": rise_time(t, s["i_q"], s["iq_ref"][0]),
        "current_rise_ideal_s": float(
            np.log(9.0)
            / (run.setup.gains or controller_gains(run.setup.control_model or run.setup.plant)).alpha
            * T_BASE_S
        ),
        "speed_rise_s": rise_time(t, s["omega"], step),
        "speed_hat_rise_s": rise_time(t, s["omega_hat"], step),
        "overshoot_pct": overshoot(s["omega"], step),
        "overshoot_hat_pct": overshoot(s["omega_hat"], step),
        "omega_end": float(s["omega"][-1]),
        "omega_hat_end": float(s["omega_hat"][-1]),
        "reaching_time_s": run.reaching_time_s,
        "sliding_onset_s": run.sliding_onset_s,
        "sustained_sliding_s": sustained_sliding_from(run),
        "sliding_fraction": sliding_fraction(run),
        "max_abs_ey_sliding": float(np.max(np.abs(s["e_y"][sliding]), initial=0.0)),
        "max_abs_ey": float(np.max(np.abs(s["e_y"]))),
        "max_abs_e1": float(np.max(np.abs(s["e_1"]))),
        "diverged_at_s": run.diverged_at_s,
        "t_end_s": float(t[-1]),
    }


def load_step_metrics(run: DriveRun, t_load_s: float = 1.5, window_s: float = 0.5) -> dict:
    """Do e_y and e_1 change after the load step?  Windows of ``window_s`` before the step
    and at the end of the run; the speed dip and the final speed (true and estimated).

    Parameters
    ----------
    run : DriveRun
    t_load_s, window_s : float, optional

    Returns
    -------
    dict
    """
    t, s = run.t_s, run.signals
    before = (t >= t_load_s - window_s) & (t < t_load_s)
    after = t > t_load_s
    tail = t >= t[-1] - window_s

    def stats(mask):
        if not mask.any():
            return {"max_abs_ey": np.nan, "max_abs_e1": np.nan, "mean_e1": np.nan, "sliding_fraction": np.nan}
        return {
            "max_abs_ey": float(np.max(np.abs(s["e_y"][mask]))),
            "max_abs_e1": float(np.max(np.abs(s["e_1"][mask]))),
            "mean_e1": float(np.mean(s["e_1"][mask])),
            "sliding_fraction": sliding_fraction(run, mask),
        }

    return {
        "before": stats(before),
        "after": stats(after),
        "tail": stats(tail),
        "omega_min_after": float(np.min(s["omega"][after])) if after.any() else np.nan,
        "omega_end": float(s["omega"][-1]),
        "omega_hat_end": float(s["omega_hat"][-1]),
        "speed_ref": float(s["speed_ref"][-1]),
    }


def reaching_condition_check(N, Gamma1: float, ey0: float, e10: float) -> dict:
    """Can (4.20), e_y ė_y < −η |e_y|, hold at t = 0 under (4.21a), and can sliding exist on e_y = 0?

    ė_y(0) = N11 e_y(0) + N12 e_1(0) − Γ1 sgn(e_y(0)).  (4.20) holds for 0 < η < η_max with
    η_max = −sgn(e_y) ė_y.  On the surface, ė_y = N12 e_1 − Γ1 σ = 0 needs |σ| ≤ 1, i.e.
    |e_1| ≤ Γ1/|N12|: the switching gain can hold the surface only once e_1 is that small.

    Parameters
    ----------
    N : (2, 2) array
    Gamma1, ey0, e10 : float

    Returns
    -------
    dict
    """
    N = np.asarray(N, dtype=float)
    lin = N[0, 0] * ey0 + N[0, 1] * e10
    sw = -Gamma1 * np.sign(ey0)
    dey = lin + sw
    eta_max = float(-np.sign(ey0) * dey)
    bound = Gamma1 / abs(N[0, 1]) if N[0, 1] != 0 else np.inf
    return {
        "dey0": float(dey),
        "linear_part": float(lin),
        "switching_part": float(sw),
        "ey_dey": float(ey0 * dey),
        "eta_max": eta_max,
        "holds_initially": eta_max > 0,
        "holds_by_switching_alone": bool(Gamma1 > abs(lin)),
        "e1_bound_for_sliding": float(bound),
        "sliding_possible_at_e10": bool(abs(e10) <= bound),
        "decay_factor_needed": float(abs(e10) / bound) if bound > 0 else np.inf,
        "theorem1_ts_bound_pu": float(abs(ey0) / eta_max) if eta_max > 0 else np.nan,
    }
