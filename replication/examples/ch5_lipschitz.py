"""Chapter 5 (§5.2–§5.3) has no numerical example: the single-link flexible-joint robot,
the Lipschitz benchmark of Raghavan & Hedrick (1994) and Rajamani (1998), is used here,
with its numbers as found second-hand (public code citing Ibrir et al. 2005; see the
assumptions).  This module designs the observer (5.2) on the shared core
(``replication.observers.lipschitz``), simulates plant + observer with the nonlinearity,
and tests Theorems 1 and 2 and the steps around the LMI (5.20) by computed examples and
counterexamples.

Sign convention (Ch. 4/5): e = z − ẑ; the observer is

    ω' = N ω + J y + P f([y; ẑ], u) + H u + Γ sgn(e_y),   ẑ = ω + E y,
    e_y = K e = G y − K ẑ  (``ObserverDesign.sliding_variable``),   Γ = [Γ1; 0], Γ1 > 0,

so the error obeys e' = N e − Γ sgn(e_y) + P f̃ (5.11) when Condition 3 holds.  Every
run is integrated by ``replication.simulate.nonlinear_sliding`` (implicit in the sign,
exact arrival on e_y = 0); the linear counterexamples by the exact propagators of
``replication.simulate.sliding`` or by matrix exponentials.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .. import linalg
from ..claims import ChoiceCheck, Recomputed
from ..formatting import fmt_complex, fmt_matrix, fmt_num, fmt_value
from ..observers import core
from ..observers import lipschitz as lp
from ..observers.partition import partition_L
from ..simulate.nonlinear_sliding import simulate_nonlinear_sliding
from ..simulate.sliding import simulate_sliding
from ..systems import LipschitzSystem
from ..tolerances import LMI_MARGIN, LMI_RECHECK_RTOL, SLIDING_ZERO, TIME_RTOL, VERIFY_RTOL
from ._common import Assumption, ChapterResult, FigureSpec, campaign_line

__all__ = [
    "ROBOT",
    "FUNCTIONALS",
    "LinkNonlinearity",
    "robot",
    "condition3_residual",
    "without_switching",
    "closed_loop",
    "polytope_certificate",
    "structured_lmi",
    "lipschitz_estimate",
    "run",
]

# ------------------------------------------------------------------ data (assumptions ch5.robot, ch5.functionals)
#: the flexible-joint robot, x = (motor angle, motor rate, link angle, link rate), y = (x1, x2)
ROBOT = dict(
    A=[[0, 1, 0, 0], [-48.6, -1.25, 48.6, 0], [0, 0, 0, 1], [19.5, 0, -19.5, 0]],
    B=[[0], [21.6], [0], [0]],
    C=[[1, 0, 0, 0], [0, 1, 0, 0]],
)
#: link gravity coefficient m g l / J_l of f = (0, 0, 0, −g sin x3): the published γ = 3.33
GAIN_PUBLISHED = 3.33
#: the second system: the same robot with a ten times lighter link (assumption ch5.small_gain)
GAIN_SMALL = 0.333
#: the two functionals: z = (x3, x4) (p~ = 0) and z = (x2, x3, x4) (p~ = 1, e_y = x2 − ẑ1)
FUNCTIONALS = {"z34": [[0, 0, 1, 0], [0, 0, 0, 1]], "z234": [[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}
X0 = np.array([1.0, 1.0, 1.0, 1.0])  # plant initial state; ẑ(0) = 0, so e(0) = z(0)
T_END = 10.0
GAMMA1 = 1.0
#: Theorem 2 counterexample: Z1 gives N11 = +1 (N12 as for Z1 = 0); Γ1 = 0.5 fails, 2 succeeds
THM2_N11, THM2_GAMMA1_SMALL, THM2_GAMMA1_LARGE = 1.0, 0.5, 2.0
#: Theorem 1 necessity: Γ = 0, eig N = {-1, -2, -3}, N22 = [1 1; -1 0] (unstable), N12 = [1 0]
NEC_POLES, NEC_N22_COL, NEC_N12 = (-1.0, -2.0, -3.0), (1.0, -1.0), 1.0
#: Theorem 1 read literally (ė1 → 0): N11 = −1, N12 = 0, N21 = 0, N22 = [-1 1; 0 0], f = 0; the linear
#: error equation is propagated exactly, so the step only sets the output resolution
LIT_N11, LIT_N22_COL, LIT_STEP = -1.0, (-1.0, 0.0), 1e-2
#: the Γ = 0 run of the necessity counterexample must have decayed by two decades in T_END (its
#: convergence is certified by the LMI; the run only illustrates it)
NEC_DECAY = 1e-2
#: detectability-only Z2 for z = (x3, x4) at γ = 3.33: N22 placed at {-1, -2} ignoring f
PLACED_POLES = (-1.0, -2.0)
#: the γ grid of the LMI-margin figure
GAMMA_GRID = (0.05, 0.333, 0.5, 0.65, 0.8, 0.9, 0.95, 1.0, 3.33)
#: upper end of the γ* bisection: three times the published γ (the LMI is infeasible there)
BISECTION_HI = 10.0
#: its relative accuracy (γ* is reported to four digits)
BISECTION_REL = 1e-4
#: a run is stopped as diverged when ‖e‖ exceeds this (about 600 × ‖e(0)‖ of the runs here)
DIVERGED = 1.0e3
#: a run "converges" when ‖e(T_END)‖ ≤ CONVERGED·‖e(0)‖: five decades, far above the integrator's
#: error (rtol 1e-7) and far below the slow-mode residue of the Γ = 0 run (about 0.6)
CONVERGED = 1e-5
#: the linear counterexample "diverges" when ‖e(5 s)‖ > GROWTH·‖e(0)‖ (its rate is ≈ 2.9/s: e^14.6)
GROWTH = 1e3
#: identities that hold exactly (Schur complement = Θ, (5.28), (5.29)) computed in floating point on
#: data of size O(1)–O(100): rounding is ~1e-13, structure errors O(1)
IDENTITY_TOL = 1e-10
#: assigned entries of N (counterexamples) must match to this (least-squares solves of 2 × 4 systems)
ASSIGN_TOL = 1e-9
#: integrator tolerances of the plant + observer runs (the figures resolve ~1e-4 of the signals;
#: the reaching times and e_y = 0 are exact to rounding regardless, by the event location)
SIM_RTOL, SIM_ATOL = 1e-7, 1e-10
#: random instances of the LMI (Condition C ⇒ N22 Hurwitz) and of rank [C; L] (p~ = 0)
CAMPAIGN_SEED, LMI_CAMPAIGN, RANK_CAMPAIGN = 2005, 24, 300
#: Lipschitz estimate: pairs sampled in the box |ξ_i| ≤ π, differences of scale 10^U(-4, 0)
LIP_SEED, LIP_SAMPLES = 1994, 20000
#: Lyapunov-bound sampling at the certificate: on and off the surface; V' ≤ e1ᵀΘe1 is judged
#: to the rounding of the scalar quadratic forms
LYAP_SEED, LYAP_SAMPLES, LYAP_SLACK = 1998, 4000, 1e-12
#: the LMI certificates a certificate-dependent verdict is checked over (choice invariance): the
#: stated criterion (least ||T||_F + tr R at half the optimal margin, the design's own), the same
#: criterion at a quarter and at three quarters of the margin, and the solver's maximum-margin point
CERTIFICATE_SAMPLES = (("least-norm", 0.5), ("least-norm", 0.25), ("least-norm", 0.75), ("max-margin", 0.5))
#: two integrators agree on a divergence time to within this fraction of T_END (the sliding
#: integrator checks the divergence at the output samples, T_END/200 apart)
OUTPUT_SPACING_FRACTION = 1 / 100
#: the convergence horizon of a run is taken from its design, not fixed: t_s + HORIZON_FACTOR times
#: the time the slowest mode of N22 (the linear part of (5.17)) needs to decay by CONVERGED
HORIZON_FACTOR = 2.0


ASSUMPTIONS = [
    Assumption(
        "ch5.robot",
        "The plant is the single-link flexible-joint robot x' = A x + B u + f(x), y = (x1, x2), "
        "A = [0 1 0 0; -48.6 -1.25 48.6 0; 0 0 0 1; 19.5 0 -19.5 0], B = (0, 21.6, 0, 0), "
        "f = (0, 0, 0, -g sin x3), g = 3.33.",
        "The thesis has no numerical example. These numbers are the form that circulates in public code "
        "(one file cites Ibrir, Xie & Su, Int. J. Control 78 (2005) 385-395; others agree); they were NOT "
        "checked against Raghavan & Hedrick (1994) or Rajamani (1998), whose text was not available.",
    ),
    Assumption(
        "ch5.gamma",
        "gamma = g: f is Lipschitz in xi = (y, z) with constant g in the 2-norm.",
        "|sin a - sin b| <= |a - b| and only x3 enters; x3 is a row of xi for both functionals. A sampled "
        "estimate checks it (Beyond the thesis).",
    ),
    Assumption(
        "ch5.functionals",
        "z = (x3, x4) (p~ = 0: no sliding part) and z = (x2, x3, x4) (p~ = 1: e_y = x2 - "
        "zhat1); f(xi) = f(M xi) with M = [C; L]^+.",
        "The observer evaluates f at (y, zhat), so x3 must be in z; (x3, x4) is the smallest such functional "
        "and the only kind the standing assumption rank [C; L] = p + r allows; adding the measured x2 gives "
        "one sliding variable.",
    ),
    Assumption(
        "ch5.small_gain",
        "Second system: the same robot with g = 0.333 (a link ten times lighter).",
        "At the published g = 3.33 Condition C has no solution for either functional, so no design of the "
        "thesis exists; one tenth of it lies well inside the feasible range found by bisection, with the "
        "same structure, so that a full design and simulation exist.",
    ),
    Assumption(
        "ch5.lmi",
        "Condition C is the derived LMI (the printed (5.20) is not conformable), solved with a "
        "margin t (R <= I, R >= tI, M <= -tI) by Clarabel; the certificate is the one of least ||T||_F + tr R "
        "among those with half the optimal margin (replication.observers.lipschitz.least_norm_certificate), "
        "and Z2 = R^-1 T. Verdicts resting on it are checked over the certificates of CERTIFICATE_SAMPLES.",
        "The LMI has many solutions and the thesis gives no rule to pick one; the criterion makes the "
        "certificate unique and bounded, and the verdicts are shown not to depend on it. The certificate is "
        "re-checked by eigenvalues.",
    ),
    Assumption(
        "ch5.sim",
        "u(t) = sin t, x(0) = (1, 1, 1, 1), zhat(0) = 0 (so e(0) = z(0)), Z1 = 0, Gamma1 = 1, 10 s.",
        "The thesis simulates nothing in Chapter 5. Z1 = 0 follows the other chapters' examples; the input "
        "drives the link through all angles, so the run exercises the whole range of sin.",
    ),
    Assumption(
        "ch5.counterexamples",
        "Counterexamples use declared free parameters: Theorem 2: N11 = +1 with "
        "Gamma1 = 0.5 (and 2); Theorem 1 necessity: Gamma = 0, eig N = {-1, -2, -3}, N22 = [1 1; -1 0]; "
        "Theorem 1 literal: N22 = [-1 1; 0 0], f = 0; (5.18b): N22 placed at {-1, -2} and a linear f of "
        "Lipschitz constant 3.33.",
        "Each is a legitimate instance of the observer (5.2) (Condition 3 holds to rounding, re-checked); "
        "a counterexample needs only to exist, and each is verified by its own computation (certificate, "
        "eigenvalues, run). Tried first and dropped: for the necessity design a triple eigenvalue -1 (no common "
        "quadratic Lyapunov function with margin); for the structured LMI a maximum-margin normalisation "
        "(unbounded gain; the smallest ||T|| is taken instead).",
    ),
]


# ------------------------------------------------------------------ the robot
@dataclass(frozen=True)
class LinkNonlinearity:
    """f(x) = (0, 0, 0, −g sin x3) (``delta`` None), or the linear f(x) = (0, 0, Δ (x3, x4))
    of the (5.18b) counterexample; as a function of ξ = [y; z]: f(M ξ), M = [C; L]⁺.

    Parameters
    ----------
    gain : float
        g (the Lipschitz constant).
    M : ndarray
        n × (r + p), x = M ξ for ξ in the range of [C; L].
    delta : ndarray, optional
        2 × 2 Δ of the linear variant.
    """

    gain: float
    M: np.ndarray
    delta: np.ndarray | None = None

    def state(self, x):
        x = np.asarray(x, dtype=float)
        if self.delta is not None:
            return np.concatenate([[0.0, 0.0], self.delta @ x[2:4]])
        return np.array([0.0, 0.0, 0.0, -self.gain * np.sin(x[2])])

    def state_jacobian(self, x):
        Jm = np.zeros((4, 4))
        if self.delta is not None:
            Jm[2:4, 2:4] = self.delta
        else:
            Jm[3, 2] = -self.gain * np.cos(x[2])
        return Jm

    def __call__(self, xi, u=None):
        return self.state(self.M @ np.asarray(xi, dtype=float))

    def xi_jacobian(self, xi):
        return self.state_jacobian(self.M @ np.asarray(xi, dtype=float)) @ self.M


def robot(functional: str, gain: float, delta=None) -> LipschitzSystem:
    """The robot (assumption ch5.robot) with functional ``functional`` and link gain ``gain``.

    Parameters
    ----------
    functional : str
        A key of :data:`FUNCTIONALS`.
    gain : float
        g of f = (0, 0, 0, −g sin x3); also Condition B's γ (5.19).
    delta : ndarray, optional
        Replace f by the linear (0, 0, Δ (x3, x4)) (then γ = ‖Δ‖ must equal ``gain``).

    Returns
    -------
    LipschitzSystem
        With ``f`` a :class:`LinkNonlinearity`.
    """
    L = np.array(FUNCTIONALS[functional], dtype=float)
    M = np.linalg.pinv(np.vstack([np.array(ROBOT["C"], dtype=float), L]))
    return LipschitzSystem.from_matrices(
        ROBOT["A"],
        ROBOT["B"],
        ROBOT["C"],
        L,
        gain,
        f=LinkNonlinearity(gain, M, None if delta is None else np.asarray(delta)),
    )


# ------------------------------------------------------------------ observers
def condition3_residual(s: LipschitzSystem, d) -> float:
    """Relative residual of Condition 3, ‖P A − N P − J C‖ / (‖P‖‖A‖ + ‖N‖‖P‖ + ‖J‖‖C‖), of an observer
    (an ``ObserverDesign``) on ``s``."""
    R = d.P @ s.A - d.N @ d.P - d.J @ s.C
    n2 = lambda M: float(np.linalg.norm(M, 2))  # noqa: E731
    return n2(R) / (n2(d.P) * n2(s.A) + n2(d.N) * n2(d.P) + n2(d.J) * n2(s.C))


def without_switching(d):
    """The same observer with Γ = 0 (no sliding term)."""
    return d.with_matrices(Gamma=np.zeros_like(d.Gamma))


def _assign(s: LipschitzSystem, n11, n12, n21, n22_col, Gamma1, label: str):
    """The observer (5.2) with N11 = n11, N12 = [n12 0], N21 = n21, N22 = [n22_col, (1, 0)] on the robot
    with z = (x2, x3, x4), without the design's Hurwitz/LMI checks (``core.assemble``, unverified):
    Z1, Z2 of least norm, since Z1 G and Z2 G move only N11, N12[0, 0], N21 and N22[:, 0] (checked:
    the other entries are fixed by the data); Condition 3 re-checked."""
    bl, _ = lp.lmi_data(s)
    W = np.column_stack([bl["G1"][:, 0], bl["G2"][:, 0]])  # the two moving directions
    Z1 = np.linalg.lstsq(W.T, np.array([bl["F11"][0, 0] - n11, bl["F12"][0, 0] - n12]), rcond=None)[0][None, :]
    rhs = np.column_stack([bl["F21"][:, 0] - np.asarray(n21), bl["F22"][:, 0] - np.asarray(n22_col)])
    Z2 = np.linalg.lstsq(W.T, rhs.T, rcond=None)[0].T
    obs = core.assemble(lp.SPEC, s, Z1=Z1, Z2=Z2, Gamma1=Gamma1, verified=False)
    if not condition3_residual(s, obs) <= VERIFY_RTOL:
        raise ValueError(f"{label}: Condition 3 fails (relative residual {condition3_residual(s, obs):.2g})")
    want = np.array([[n11, n12, 0.0], [n21[0], n22_col[0], 1.0], [n21[1], n22_col[1], 0.0]])
    if not np.allclose(obs.N, want, atol=ASSIGN_TOL):
        raise ValueError(f"{label}: the blocks of N cannot be assigned: got {fmt_matrix(obs.N)}")
    return obs


# ------------------------------------------------------------------ simulation
def loop_equations(s: LipschitzSystem, obs, x0=X0, zhat0=None) -> dict:
    """Plant (5.1) + observer (5.2) with u = sin t as X' = f(X) + Γσ, σ ∈ Sgn(K X), X = [x; ω; sin t; cos t].

    Returns
    -------
    dict
        rhs, jac (of f), Gam, K, X0, and error(X) = z − ẑ.
    """
    n, p, rt = s.n, s.p, obs.r_tilde
    C, f = s.C, s.f
    dxi = np.block([[C, np.zeros((s.r, p))], [obs.E @ C, np.eye(p)]])  # ξ̂ = dxi [x; ω]
    b, h = s.B[:, 0], obs.H[:, 0]

    def rhs(t, X):
        x, w, q = X[:n], X[n : n + p], X[n + p :]
        xi = dxi @ X[: n + p]
        return np.concatenate(
            [s.A @ x + b * q[0] + f.state(x), obs.N @ w + obs.J @ (C @ x) + obs.P @ f(xi) + h * q[0], [q[1], -q[0]]]
        )

    def jac(t, X):
        Jm = np.zeros((n + p + 2, n + p + 2))
        Jm[:n, :n] = s.A + f.state_jacobian(X[:n])
        Jm[n : n + p, :n] = obs.J @ C
        Jm[n : n + p, n : n + p] = obs.N
        Jm[n : n + p, : n + p] += obs.P @ f.xi_jacobian(dxi @ X[: n + p]) @ dxi
        Jm[:n, n + p], Jm[n : n + p, n + p] = b, h
        Jm[n + p, n + p + 1], Jm[n + p + 1, n + p] = 1.0, -1.0
        return Jm

    zh0 = np.zeros(p) if zhat0 is None else np.asarray(zhat0, dtype=float)
    X0_ = np.concatenate([x0, zh0 - obs.E @ C @ x0, [0.0, 1.0]])  # q = (sin t, cos t)
    Gam = np.vstack([np.zeros((n, rt)), obs.Gamma, np.zeros((2, rt))])
    K = np.hstack([obs.G @ C - obs.K_surface @ obs.E @ C, -obs.K_surface, np.zeros((rt, 2))])
    return dict(rhs=rhs, jac=jac, Gam=Gam, K=K, X0=X0_, error=lambda X: s.L @ X[:n] - X[n : n + p] - obs.E @ C @ X[:n])


def closed_loop(s: LipschitzSystem, obs, label: str, t_end: float = T_END, x0=X0, zhat0=None) -> dict:
    """Plant (5.1) + observer (5.2) with u = sin t (:func:`loop_equations`), integrated by the
    implicit nonlinear sliding-mode integrator; stops early when ‖e‖ > DIVERGED.

    Parameters
    ----------
    s : LipschitzSystem
        With ``s.f`` a :class:`LinkNonlinearity`.
    obs : ObserverDesign
        The observer (5.2) (its N, J, H, E, P, Γ, K_surface, G).
    label : str
        The run's name (figure legends).
    t_end : float
    x0 : array_like
    zhat0 : array_like, optional
        ẑ(0) (default 0).

    Returns
    -------
    dict
        t, x, z, zhat, e (= z − ẑ), ey, reaching (first arrival on e_y = 0, nan if none),
        stopped (time the run was stopped as diverged, nan if not), steps.
    """
    n, p, rt = s.n, s.p, obs.r_tilde
    eq = loop_equations(s, obs, x0, zhat0)
    r = simulate_nonlinear_sliding(
        eq["rhs"],
        eq["Gam"],
        eq["K"],
        eq["X0"],
        t_end,
        jac=eq["jac"],
        rtol=SIM_RTOL,
        atol=SIM_ATOL,
        t_eval=np.linspace(0.0, t_end, 201),
        stop_when=lambda t, X: np.linalg.norm(eq["error"](X)) > DIVERGED,
    )
    x, w = r.x[:, :n], r.x[:, n : n + p]
    y = x @ s.C.T
    zhat = w + y @ obs.E.T
    z = x @ s.L.T
    ey = y @ obs.G.T - zhat @ obs.K_surface.T  # e_y = G y − K ẑ (4.12)/(5.8), rows: times
    return dict(
        t=r.t,
        x=x,
        z=z,
        zhat=zhat,
        e=z - zhat,
        ey=ey,
        reaching=float(r.reaching_times[0]) if rt else float("nan"),
        stopped=float(r.stats.get("stopped_at", np.nan)),
        steps=r.n_steps,
        label=label,
    )


def off_surface_divergence(s: LipschitzSystem, obs, t_end: float = T_END) -> dict:
    """A second integrator for a run that never reaches e_y = 0: with sgn(e_y) frozen at its
    initial sign the loop is a smooth ODE, integrated by ``scipy.integrate.solve_ivp`` (LSODA)
    with events at ‖e‖ = DIVERGED and at e_y = 0 (the latter would make the frozen sign invalid).

    Returns
    -------
    dict
        diverged_at (time ‖e‖ reaches DIVERGED, nan if not), crossed (e_y reached 0 first), valid.
    """
    from scipy.integrate import solve_ivp

    eq = loop_equations(s, obs)
    sign = np.sign(eq["K"] @ eq["X0"])
    push = eq["Gam"] @ sign
    grow = lambda t, X: np.linalg.norm(eq["error"](X)) - DIVERGED  # noqa: E731
    cross = lambda t, X: float((eq["K"] @ X)[0])  # noqa: E731
    grow.terminal = cross.terminal = True
    r = solve_ivp(
        lambda t, X: eq["rhs"](t, X) + push,
        (0.0, t_end),
        eq["X0"],
        method="LSODA",
        rtol=SIM_RTOL,
        atol=SIM_ATOL,
        events=(grow, cross),
        jac=eq["jac"],
    )
    hit, crossed = r.t_events
    return dict(diverged_at=float(hit[0]) if hit.size else np.nan, crossed=bool(crossed.size), valid=not crossed.size)


def _after(sim: dict, t0: float) -> np.ndarray:
    return sim["t"] > t0


def _ey_after_reaching(sim: dict) -> float:
    m = _after(sim, sim["reaching"]) if np.isfinite(sim["reaching"]) else np.zeros(sim["t"].shape, bool)
    return float(np.max(np.abs(sim["ey"][m]))) if m.any() else float("nan")


def _enorm(sim: dict, i: int = -1) -> float:
    return float(np.linalg.norm(sim["e"][i]))


def _converged(sim: dict) -> bool:
    return bool(sim["t"][-1] >= T_END * (1 - TIME_RTOL) and _enorm(sim) <= CONVERGED * _enorm(sim, 0))


# ------------------------------------------------------------------ LMIs beyond the thesis
def polytope_certificate(vertices) -> dict:
    """A common quadratic Lyapunov function X for e' = A_v e at every vertex A_v (then for
    their convex hull): maximise t s.t. tI ≼ X ≼ I, X A_v + A_vᵀ X ≼ −tI; re-checked by
    eigenvalues.

    Parameters
    ----------
    vertices : sequence of ndarray

    Returns
    -------
    dict
        X, margin t, max_eig (largest eigenvalue of X A_v + A_vᵀ X over the vertices,
        recomputed), holds (t > LMI_MARGIN and the re-check is strict).
    """
    import cvxpy as cp

    m = vertices[0].shape[0]
    X, t = cp.Variable((m, m), symmetric=True), cp.Variable()
    cons = [X << np.eye(m), X >> t * np.eye(m)] + [(X @ Av + Av.T @ X) << -t * np.eye(m) for Av in vertices]
    cp.Problem(cp.Maximize(t), cons).solve(solver=cp.CLARABEL)
    return _recheck_polytope(X.value, float(t.value), vertices)


def _recheck_polytope(X, t, vertices) -> dict:
    X = (X + X.T) / 2
    worst = max(float(np.max(np.linalg.eigvalsh(X @ Av + Av.T @ X))) for Av in vertices)
    ok = (
        t > LMI_MARGIN
        and worst < -LMI_RECHECK_RTOL * max(1.0, max(np.linalg.norm(Av, 2) for Av in vertices))
        and float(np.min(np.linalg.eigvalsh(X))) > LMI_RECHECK_RTOL
    )
    return dict(X=X, margin=t, max_eig=worst, holds=bool(ok))


def structured_lmi(F22, G2, P1, P2, b, c, gain) -> dict:
    """Condition C for the robot's own f̃ = b·φ, |φ| ≤ g |cᵀe1| (φ = −g(sin x3 − sin x̂3) =
    θ cᵀe1 with θ ∈ [−g, g]), instead of an arbitrary f̃ with ‖f̃‖ ≤ γ‖e1‖: on e_y = 0,
    e1' = (N22 + θ P_q b cᵀ) e1 with P_q b = P1 b − Z2 P2 b; with T = R Z2 the vertex
    inequalities are linear in (R, T).

    Parameters
    ----------
    F22, G2, P1, P2 : ndarray
        As in Condition C.
    b : ndarray
        n-vector: the direction of f.
    c : ndarray
        (p − p̃)-vector: cᵀe1 = x3 − x̂3 on the surface.
    gain : float

    Returns
    -------
    dict
        Z2, R, margin (of R/λmax(R), as in :func:`polytope_certificate`), the vertices of
        N22 + θ P_q b cᵀ, and the re-check (holds, max_eig).  The smallest ‖T‖ with R ≽ I
        and every vertex inequality ≼ −I is taken (the problem is homogeneous).
    """
    import cvxpy as cp

    m, k = F22.shape[0], G2.shape[0]
    R, T = cp.Variable((m, m), symmetric=True), cp.Variable((m, k))
    cons = [R >> np.eye(m)]
    for th in (-gain, gain):
        W = R @ F22 - T @ G2 + th * (R @ (P1 @ b)[:, None] - T @ (P2 @ b)[:, None]) @ c[None, :]
        cons.append((W + W.T) / 2 << -np.eye(m))
    # the inequalities are homogeneous in (R, T): fix the scale by R ≽ I, margin I, and take the
    # smallest T (an unbounded gain would otherwise be "optimal")
    prob = cp.Problem(cp.Minimize(cp.norm(T, "fro")), cons)
    prob.solve(solver=cp.CLARABEL)
    if T.value is None:
        return dict(Z2=None, holds=False, margin=None, status=prob.status)
    Rv = (R.value + R.value.T) / 2
    Z2 = np.linalg.solve(Rv, T.value)
    Pqb = P1 @ b - Z2 @ P2 @ b
    verts = [F22 - Z2 @ G2 + th * np.outer(Pqb, c) for th in (-gain, gain)]
    scale = float(np.max(np.linalg.eigvalsh(Rv)))
    chk = _recheck_polytope(Rv / scale, 1.0 / scale, verts)  # normalised as in polytope_certificate
    return dict(
        Z2=Z2, R=Rv, margin=1.0 / scale, vertices=verts, holds=chk["holds"], max_eig=chk["max_eig"], status=prob.status
    )


def lipschitz_estimate(f, dim: int, seed: int = LIP_SEED, count: int = LIP_SAMPLES) -> dict:
    """Sampled Lipschitz constant of f over the box |ξ_i| ≤ π (a lower bound on the true
    one): max ‖f(ξ) − f(ξ̂)‖/‖ξ − ξ̂‖ over random pairs, ξ uniform in the box, ξ̂ = ξ + δ with
    δ Gaussian or (half of the pairs) along one coordinate, of scale 10^U(−4, 0).

    Parameters
    ----------
    f : callable
        f(ξ) -> R^n.
    dim : int
        Dimension of ξ (r + p).
    seed, count : int

    Returns
    -------
    dict
        estimate (the largest ratio), count, and the quartiles of the ratio.
    """
    rng = np.random.default_rng(seed)
    xi = rng.uniform(-np.pi, np.pi, (count, dim))
    d = rng.standard_normal((count, dim))
    axis = rng.random(count) < 0.5  # half of the differences along one coordinate of ξ
    d[axis] = np.eye(dim)[rng.integers(0, dim, int(axis.sum()))] * np.sign(d[axis][:, :1])
    d *= 10.0 ** rng.uniform(-4, 0, (count, 1))
    num = np.array([np.linalg.norm(f(a + da) - f(a)) for a, da in zip(xi, d)])
    ratio = num / np.linalg.norm(d, axis=1)
    quartiles = tuple(float(q) for q in np.quantile(ratio, [0.25, 0.5, 0.75]))
    return dict(estimate=float(ratio.max()), count=count, quartiles=quartiles)


# ------------------------------------------------------------------ the computations
def _lmi_study() -> dict:
    """Condition C on the robot: designs at g = 0.333, infeasibility at 3.33, γ* by bisection,
    the margin on GAMMA_GRID, and the structure that bounds γ* by 1 (σ_min(N22) ≤ 1)."""
    out = {}
    for fn in FUNCTIONALS:
        pub, small = robot(fn, GAIN_PUBLISHED), robot(fn, GAIN_SMALL)
        bl, _ = lp.lmi_data(pub)
        conds = {c.label: c for c in lp.conditions(pub)}
        gstar, solves = lp.max_feasible_gamma(pub, hi=BISECTION_HI, rel=BISECTION_REL)
        margins = [
            lp.solve_lmi(bl["F22"], bl["G2"], bl["P1"], bl["P2"], g, depth=False).get("margin") for g in GAMMA_GRID
        ]
        fixed = bool(np.allclose(bl["F22"][:, 1], [1.0, 0.0]) and np.allclose(bl["G2"][:, 1], 0.0))
        out[fn] = dict(
            pub=pub,
            small=small,
            blocks=bl,
            conds=conds,
            gstar=gstar,
            solves=solves,
            margins=[0.0 if m is None else max(m, 0.0) for m in margins],
            fixed_column=fixed,
            design=lp.design(small, sliding_gain=GAMMA1),
            above=lp.solve_lmi(bl["F22"], bl["G2"], bl["P1"], bl["P2"], gstar * (1 + 2 * BISECTION_REL)),
        )
    return out


#: the label of the necessity counterexample's observer and run
NEC_LABEL = "Gamma = 0, N Hurwitz, N22 unstable"


def _necessity_observer(s: LipschitzSystem):
    """Γ = 0, eig N = NEC_POLES, N22 = [NEC_N22_COL, (1, 0)] unstable: the char. polynomial
    s³ + k2 s² + k1 s + k0 of N = [n11 c 0; d1 −a 1; d2 −b 0] fixes n11, d1, d2."""
    k2, k1, k0 = np.poly(NEC_POLES)[1:]
    a, b = -NEC_N22_COL[0], -NEC_N22_COL[1]
    c = NEC_N12
    n11 = a - k2
    n21 = ((b - a * n11 - k1) / c, -(k0 + b * n11) / c)
    return _assign(s, n11, c, n21, NEC_N22_COL, np.zeros((1, 1)), NEC_LABEL)


def _f_direction(s: LipschitzSystem, rt: int):
    """b (f = b φ) and c with cᵀ e = x3 − x̂3 (ξ − ξ̂ = [0; e]); c1 its e1 part."""
    b = np.array([0.0, 0.0, 0.0, 1.0])
    c = s.f.M[2, s.r :]
    return b, c, c[rt:]


def certificate_choices(s: LipschitzSystem, blocks: dict, gamma: float) -> list[tuple[str, np.ndarray]]:
    """(label, Z2) for each certificate of :data:`CERTIFICATE_SAMPLES` (each re-checked by eigenvalues)."""
    out = []
    for how, frac in CERTIFICATE_SAMPLES:
        sol = lp.solve_lmi(
            blocks["F22"], blocks["G2"], blocks["P1"], blocks["P2"], gamma, certificate=how, fraction=frac
        )
        if not sol["feasible"]:
            raise ValueError(f"certificate {how} {frac}: the LMI is not feasible")
        label = sol["criterion"] + (" (the stated criterion)" if (how, frac) == CERTIFICATE_SAMPLES[0] else "")
        out.append((label, sol["Z2"]))
    return out


def convergence_horizon(d, onset: float) -> float:
    """The horizon by which the design's run must have converged: t_s + HORIZON_FACTOR ln(1/CONVERGED)/σ,
    σ = −max Re eig N22 (the slowest mode of the reduced dynamics (5.17))."""
    rt = d.r_tilde
    sigma = -float(np.max(np.real(np.linalg.eigvals(d.N_blocks[rt:, rt:]))))
    return onset + HORIZON_FACTOR * np.log(1.0 / CONVERGED) / sigma if sigma > 0 else np.inf


def sufficiency_run(s: LipschitzSystem, d, label: str) -> dict:
    """The robot run of Theorem 1's sufficiency for one design, judged at the design's own horizon
    (:func:`convergence_horizon`): e_y ≡ 0 from the onset of sustained sliding t_s (first arrival also
    reported), and ‖e‖ ≤ CONVERGED ‖e(0)‖ at the horizon."""
    from ._common import sliding_events

    rt = d.r_tilde
    sigma = -float(np.max(np.real(np.linalg.eigvals(d.N_blocks[rt:, rt:]))))
    t_sim = convergence_horizon(d, T_END)
    sim = closed_loop(s, d, label, t_end=t_sim)
    first, onset = sliding_events(sim["t"], sim["ey"], sim["reaching"])
    horizon = convergence_horizon(d, onset) if np.isfinite(onset) else np.inf
    at = np.flatnonzero(sim["t"] >= horizon * (1 - TIME_RTOL))
    after = sim["t"] >= onset if np.isfinite(onset) else np.zeros(sim["t"].shape, bool)
    ey_after = float(np.max(np.abs(sim["ey"][after]))) if after.any() else np.nan
    e_h = _enorm(sim, int(at[0])) if at.size else np.nan
    ok = bool(np.isfinite(onset) and ey_after <= SLIDING_ZERO and at.size and e_h <= CONVERGED * _enorm(sim, 0))
    return dict(
        label=label,
        first=first,
        onset=onset,
        horizon=horizon,
        sigma=sigma,
        e_horizon=e_h,
        ey_after=ey_after,
        e0=_enorm(sim, 0),
        ok=ok,
        sim=sim,
    )


def _theorem1(lmi: dict) -> dict:
    """Sufficiency (the robot run, and Condition 1 read literally) and necessity (Γ = 0)."""
    s = lmi["z234"]["small"]
    d = lmi["z234"]["design"]
    slide = closed_loop(s, d, "sliding, Gamma1 = 1")
    plain = closed_loop(s, without_switching(d), "same N, Gamma = 0")
    nec = _necessity_observer(s)
    b, c, _ = _f_direction(s, 1)
    vertices = [nec.N + th * np.outer(nec.P @ b, c) for th in (-GAIN_SMALL, GAIN_SMALL)]
    cert = polytope_certificate(vertices)
    nec_run = closed_loop(s, nec, NEC_LABEL)
    lit = _assign(s, LIT_N11, 0.0, (0.0, 0.0), LIT_N22_COL, np.array([[GAMMA1]]), "Condition 1 read literally, f = 0")
    lit_run = simulate_sliding(lit.N, -lit.Gamma, lit.K_surface, X0[1:], T_END, LIT_STEP)
    suff = [
        sufficiency_run(s, d if i == 0 else lp.design(s, Z2=Z2, sliding_gain=GAMMA1), label)
        for i, (label, Z2) in enumerate(certificate_choices(s, lmi["z234"]["blocks"], GAIN_SMALL))
    ]
    return dict(
        slide=slide,
        plain=plain,
        nec=nec,
        nec_cert=cert,
        nec_vertices=vertices,
        nec_run=nec_run,
        lit=lit,
        lit_run=lit_run,
        eydot=_reaching_sup(s, nec, nec_run),
        sufficiency=suff,
    )


def _reaching_sup(s: LipschitzSystem, obs, sim: dict) -> float:
    """sup over the second half of the run of e_y ė_y / |e_y| (Condition 2 needs it ≤ −η < 0)."""
    K = obs.K_surface
    y = sim["x"] @ s.C.T
    xi = np.hstack([y, sim["z"]])
    xih = np.hstack([y, sim["zhat"]])
    ft = np.array([s.f(a) - s.f(bb) for a, bb in zip(xi, xih)])
    eyd = (sim["e"] @ obs.N.T + ft @ obs.P.T) @ K.T  # Γ = 0
    m = (sim["t"] >= sim["t"][-1] / 2) & (np.abs(sim["ey"][:, 0]) > 0)
    return float(np.max(np.sign(sim["ey"][m, 0]) * eyd[m, 0]))


def _theorem2(lmi: dict) -> dict:
    """Conditions A, B, C hold; Z1 gives N11 = +1: Γ1 = 0.5 diverges, Γ1 = 2 converges."""
    s = lmi["z234"]["small"]
    bl = lmi["z234"]["blocks"]
    W = np.column_stack([bl["G1"][:, 0], bl["G2"][:, 0]])
    Z1 = np.linalg.lstsq(W.T, np.array([bl["F11"][0, 0] - THM2_N11, 0.0]), rcond=None)[0][None, :]
    runs = {}
    for g1 in (THM2_GAMMA1_SMALL, THM2_GAMMA1_LARGE):
        d = lp.design(s, Z1=Z1, sliding_gain=g1)
        label = f"N11 = +1, Gamma1 = {g1:g}"
        if g1 == THM2_GAMMA1_LARGE:  # converges: judged at the horizon its design gives
            run = sufficiency_run(s, d, label)
            runs[g1] = dict(design=d, sim=run["sim"], converged=run)
        else:
            runs[g1] = dict(design=d, sim=closed_loop(s, d, label))
    bad = runs[THM2_GAMMA1_SMALL]
    bad["smooth"] = off_surface_divergence(s, bad["design"])
    others = []
    for label, Z2 in certificate_choices(s, bl, GAIN_SMALL)[1:]:
        d = lp.design(s, Z1=Z1, Z2=Z2, sliding_gain=THM2_GAMMA1_SMALL)
        sim = closed_loop(s, d, f"N11 = +1, Gamma1 = {THM2_GAMMA1_SMALL:g}, {label}")
        others.append((label, bool(np.isfinite(sim["stopped"]) and _enorm(sim) > DIVERGED)))
    return dict(Z1=Z1, runs=runs, lyap=_lyapunov_sampling(lmi["z234"]), other_certificates=others)


def _lyapunov_sampling(entry: dict) -> dict:
    """(5.49)–(5.50) at the certificate of the g = 0.333 design: V̇ ≤ e1ᵀΘe1 for f̃ with
    ‖f̃‖ ≤ γ‖e1‖ (the surface, e_y = 0), and how often Condition B's ‖f̃‖ ≤ γ‖e‖ exceeds γ‖e1‖
    and gives V̇ > 0 when e_y ≠ 0 (f̃ of norm γ‖e‖ in random directions)."""
    d, bl = entry["design"], entry["blocks"]
    cert = d.stabilisation.certificate
    R, b1, b2, g = cert["R"], cert["beta1"], cert["beta2"], GAIN_SMALL
    N22, Z2 = d.N_blocks[1:, 1:], d.Z2
    Pq = bl["P1"] - Z2 @ bl["P2"]
    Theta = (
        R @ N22
        + N22.T @ R
        + R @ bl["P1"] @ bl["P1"].T @ R / b1
        + R @ Z2 @ bl["P2"] @ bl["P2"].T @ Z2.T @ R / b2
        + g**2 * (b1 + b2) * np.eye(2)
    )
    rng = np.random.default_rng(LYAP_SEED)
    on_bad = off_cond = off_pos = 0
    for _ in range(LYAP_SAMPLES):
        e = rng.standard_normal(3)
        w = rng.standard_normal(4)
        for surface in (True, False):
            e1 = e[1:]
            norm = g * (np.linalg.norm(e1) if surface else np.linalg.norm(e)) * rng.uniform(0, 1) ** 0.25
            ft = w / np.linalg.norm(w) * norm
            coupling = 0.0 if surface else 2 * e1 @ R @ d.N_blocks[1:, :1] @ e[:1]  # N21 e_y of (5.13b)
            vdot = e1 @ (R @ N22 + N22.T @ R) @ e1 + 2 * e1 @ R @ Pq @ ft + coupling
            if surface:
                on_bad += vdot > e1 @ Theta @ e1 + LYAP_SLACK * (1 + abs(vdot))
            else:
                off_cond += np.linalg.norm(ft) > g * np.linalg.norm(e1)
                off_pos += vdot > 0
    return dict(
        samples=LYAP_SAMPLES,
        on_surface_violations=int(on_bad),
        off_exceeds=int(off_cond),
        off_vdot_positive=int(off_pos),
        max_eig_theta=float(np.max(np.linalg.eigvalsh((Theta + Theta.T) / 2))),
    )


def _published(lmi: dict) -> dict:
    """The robot at the published g = 3.33: (5.18b) holds, Condition C fails; a detectability-only
    Z2 diverges under a linear f of Lipschitz constant 3.33 but converges under the robot's own
    f; the structured LMI gives a certified sliding observer."""
    e34 = lmi["z34"]
    s, bl = e34["pub"], e34["blocks"]
    Z2 = linalg.place_output_injection(bl["F22"], bl["G2"], PLACED_POLES, lp.SPEC.n22_label).Z
    d_placed = lp.design(s, Z2=Z2)
    N = d_placed.N
    v = np.linalg.svd(N)[2][-1]  # right singular vector of σ_min(N)
    Nv = N @ v
    q = v @ Nv
    delta = q + np.sqrt(q**2 - Nv @ Nv + GAIN_PUBLISHED**2)  # ‖δ v − N v‖ = 3.33
    Delta = np.outer(delta * v - Nv, v)
    lin = robot("z34", GAIN_PUBLISHED, delta=Delta)
    A_err = N + d_placed.P[:, 2:4] @ Delta  # f̃ = (0, 0, Δ e): e' = (N + P Δ) e exactly
    tt = np.linspace(0.0, 5.0, 101)
    e_lin = np.array([scipy.linalg.expm(A_err * t) @ X0[2:] for t in tt])
    own = closed_loop(s, d_placed, "N22 placed at {-1, -2}, robot's own f")
    e234 = lmi["z234"]
    s2, bl2 = e234["pub"], e234["blocks"]
    b, _, c1 = _f_direction(s2, 1)
    st = structured_lmi(bl2["F22"], bl2["G2"], bl2["P1"], bl2["P2"], b, c1, GAIN_PUBLISHED)
    d_st = lp.design(s2, Z2=st["Z2"], sliding_gain=GAMMA1)
    st_run = closed_loop(s2, d_st, "structured LMI, sliding, Gamma1 = 1")
    return dict(
        placed=d_placed,
        sigma_min=float(np.linalg.svd(N)[1][-1]),
        Delta=Delta,
        delta=float(delta),
        lin_system=lin,
        A_err=A_err,
        lin_t=tt,
        lin_e=e_lin,
        own=own,
        structured=st,
        d_structured=d_st,
        structured_run=st_run,
        lip_lin=float(np.linalg.norm(Delta, 2)),
    )


def _random_lmi_instance(rng):
    m, r = int(rng.integers(1, 4)), int(rng.integers(1, 3))
    n = int(rng.integers(m + r, m + r + 3))
    return (
        rng.standard_normal((m, m)),
        rng.standard_normal((2 * r, m)),
        rng.standard_normal((m, n)),
        rng.standard_normal((2 * r, n)),
        float(10 ** rng.uniform(-2, 0)),
    )


def lmi_campaign(seed: int = CAMPAIGN_SEED, count: int = LMI_CAMPAIGN) -> dict:
    """Condition C ⇒ N22 = F22 − R⁻¹T G2 Hurwitz, on random (F22, G2, P1, P2, γ): for every
    feasible instance, R N22 + N22ᵀR < 0 and eig N22 in the open left half-plane, hence
    (F22, G2) detectable.

    Parameters
    ----------
    seed, count : int

    Returns
    -------
    dict
        tally (instances, feasible, infeasible), bad (feasible but N22 not Hurwitz), worst
        (largest max Re eig N22 over the feasible ones), sizes drawn.
    """
    rng = np.random.default_rng(seed)
    tally = {"instances": 0, "feasible": 0, "infeasible": 0}
    bad, worst, sizes = [], -np.inf, {}
    for _ in range(count):
        F22, G2, P1, P2, g = _random_lmi_instance(rng)
        sol = lp.solve_lmi(F22, G2, P1, P2, g, depth=False)
        tally["instances"] += 1
        key = f"m={F22.shape[0]}"
        sizes[key] = sizes.get(key, 0) + 1
        if not sol["feasible"]:
            tally["infeasible"] += 1
            continue
        tally["feasible"] += 1
        N22 = F22 - sol["Z2"] @ G2
        lyap = float(np.max(np.linalg.eigvalsh(sol["R"] @ N22 + N22.T @ sol["R"])))
        mx = float(np.max(np.linalg.eigvals(N22).real))
        worst = max(worst, mx)
        if not (mx < 0 and lyap < 0):
            bad.append((F22, G2, g))
    return dict(tally=tally, bad=bad, worst=worst, sizes=sizes)


def rank_campaign(seed: int = CAMPAIGN_SEED, count: int = RANK_CAMPAIGN) -> dict:
    """p̃ (rows of L in the row space of C) on random C, L with rank [C; L] = p + r (§5.2),
    and on random L with p̃ rows G C: p̃ = p + r − rank [C; L] in every case.

    Parameters
    ----------
    seed, count : int

    Returns
    -------
    dict
        tally (with the assumption, of them with p~ > 0; planted p~ >= 1, of them meeting the
        assumption) and the distribution of (n, r, p) drawn.
    """
    rng = np.random.default_rng([seed, 1])
    t = {
        "assumption holds": 0,
        "assumption holds and p~ > 0": 0,
        "planted p~ >= 1": 0,
        "planted p~ >= 1 and assumption holds": 0,
        "identity fails": 0,
    }
    for _ in range(count):
        n = int(rng.integers(3, 8))
        r = int(rng.integers(1, n))
        p = int(rng.integers(1, n - r + 1))
        pt = int(rng.integers(0, min(p, r) + 1))
        C = rng.standard_normal((r, n))
        L = np.vstack([rng.standard_normal((pt, r)) @ C, rng.standard_normal((p - pt, n))])
        rank = np.linalg.matrix_rank(np.vstack([C, L]))
        rt = partition_L(L, C).r_tilde
        t["identity fails"] += int(rt != p + r - rank)
        if rank == p + r:
            t["assumption holds"] += 1
            t["assumption holds and p~ > 0"] += int(rt > 0)
        if pt >= 1:
            t["planted p~ >= 1"] += 1
            t["planted p~ >= 1 and assumption holds"] += int(rank == p + r)
    return dict(tally=t)


# ------------------------------------------------------------------ claims
def _f3(x) -> str:
    return fmt_num(x, 4)


def _modes(M) -> str:
    ev = sorted(np.linalg.eigvals(M), key=lambda z: (z.real, z.imag))
    return "{" + ", ".join(fmt_complex(z, 4) for z in ev) + "}"


def _rank_claim(lmi: dict) -> Recomputed:
    camp = rank_campaign()
    t = camp["tally"]
    s = lmi["z234"]["small"]
    rank = int(np.linalg.matrix_rank(np.vstack([s.C, s.L])))
    return Recomputed(
        t["assumption holds and p~ > 0"] > 0,
        display=(
            f"p~ = p + r - rank [C; L] ({t['identity fails']} failures of the identity on {RANK_CAMPAIGN} random "
            f"(C, L)); with rank [C; L] = p + r, p~ = 0 in all {t['assumption holds']} such pairs; none of the "
            f"{t['planted p~ >= 1']} pairs with p~ >= 1 meets the assumption ({campaign_line(t)})"
        ),
        counterexample=(
            f"the chapter's own sliding case: the robot with z = (x2, x3, x4) has L1 = x2 = [0 1] C (p~ = 1) "
            f"and rank [C; L] = {rank} = p + r - 1, not p + r = {s.p + s.r}; every L that meets the "
            "assumption, such as z = (x3, x4), has no sliding variable at all"
        ),
        correction="rank [C; L] = p + r - p~ <= n (p~ = 0 only for an observer without a sliding part)",
        note=(
            "dim(row space L ∩ row space C) = rank C + rank L - rank [C; L] = r + p - rank [C; L], so the standing "
            "assumption forces p~ = 0: no L1 = G C, no e_y, no sliding term, while §5.3 builds the surface "
            "e_y = G y - K ẑ on p~ >= 1 rows. The design code does not enforce the assumption (LipschitzSystem)."
        ),
    )


def _thm1_claims(lmi: dict, th1: dict) -> dict:
    s = lmi["z234"]["small"]
    sl, lit, lr = th1["slide"], th1["lit"], th1["lit_run"]
    e1_end = lr.x[-1, 1:]
    e1dot_end = lit.N[1:, 1:] @ e1_end
    runs = th1["sufficiency"]
    crit = runs[0]
    events = (
        f"e_y reaches 0 at t_s = {_f3(crit['onset'])} s and stays"
        if crit["first"] == crit["onset"]
        else f"first arrival on e_y = 0 at {_f3(crit['first'])} s, sliding without interruption from "
        f"t_s = {_f3(crit['onset'])} s"
    )
    suff = Recomputed(
        crit["ok"],
        display=(
            f"robot, z = (x2, x3, x4), g = {GAIN_SMALL}, Gamma1 = {GAMMA1:g}, certificate of the stated criterion: "
            f"{events} (max |e_y| after t_s = {crit['ey_after']:.1e}); at the design's horizon t_s + "
            f"{HORIZON_FACTOR:g} ln(1/{CONVERGED:g})/σ = {_f3(crit['horizon'])} s (σ = {_f3(crit['sigma'])}, "
            f"the slowest mode of N22) ||e|| = {crit['e_horizon']:.1e} from ||e(0)|| = {crit['e0']:.3g}"
        ),
        depends_on=("ch5.robot", "ch5.small_gain", "ch5.sim", "ch5.lmi"),
        choices=ChoiceCheck(
            "the LMI certificate (R, T, β1, β2), hence Z2 = R⁻¹T, and with it the convergence horizon",
            f"the {len(runs)} certificates of CERTIFICATE_SAMPLES, each run to its own horizon",
            tuple((r["label"], r["ok"]) for r in runs),
        ),
        correction=(
            "Condition 1 must say that the solution e_1(t) of (5.17) tends to 0 (as the proof reads it); as "
            "printed, 'ė_1(t) = N22 e_1(t) + P_q(f̃) → 0', it asks only ė_1 → 0, which does not give e_1 → 0"
        ),
        note=(
            f"With Condition 1 read as the proof reads it (e_1 → 0), sufficiency holds: e_y = 0 after t_s and e_1 → 0 "
            f"give e → 0, as the run shows. Read literally it fails: with f = 0 (the robot's linear part) and the free parameters giving "
            f"N = {fmt_matrix(lit.N, 3)}, Gamma1 = {GAMMA1:g} (Condition 3: relative residual "
            f"{condition3_residual(s, lit):.1e}; "
            f"Condition 2 with eta = Gamma1 for every e(0), since N12 = 0), from e(0) = (1, 1, 1) e_y reaches 0 at "
            f"t_s = {_f3(lr.reaching_times[0])} s, after which ė_1 = N22 e_1 = {fmt_matrix(e1dot_end[None, :], 3)} "
            f"(→ 0, Condition 1 as printed) while e_1 = {fmt_matrix(e1_end[None, :], 3)} ↛ 0 "
            f"(N22 = {fmt_matrix(lit.N[1:, 1:], 3)} has the eigenvalue 0 with eigenvector (1, 1)). "
            "Condition 1 is moreover the conclusion restricted to e_1, not a condition on the design: "
            "the theorem reduces convergence to itself plus the reaching condition."
        ),
    )
    return {"ch5.thm1_sufficiency": suff, "ch5.thm1_necessity": _necessity_claim(lmi, th1)}


def _necessity_claim(lmi: dict, th1: dict) -> Recomputed:
    s = lmi["z234"]["small"]
    nec, cert, nr = th1["nec"], th1["nec_cert"], th1["nec_run"]
    e1_0 = nr["e"][0, 1:]
    sol517 = scipy.linalg.expm(nec.N[1:, 1:] * T_END) @ e1_0
    cex = bool(
        cert["holds"]
        and np.max(np.linalg.eigvals(nec.N[1:, 1:]).real) > 0
        and np.allclose(nec.Gamma, 0)
        and _enorm(nr) < _enorm(nr, 0) * NEC_DECAY
    )
    return Recomputed(
        not cex,
        checked_by=(
            f"a common quadratic Lyapunov function for the polytope of error dynamics (LMI, cvxpy + Clarabel, "
            f"re-checked by eigenvalues: max {cert['max_eig']:.2e}): e → 0 for every x(0), ẑ(0), u",
            f"the simulated plant + observer (simulate_nonlinear_sliding): ||e({T_END:g} s)|| = {_enorm(nr):.1e}, "
            f"and the matrix exponential of N22 (the solution of (5.17) with f̃ = 0 grows to "
            f"{np.linalg.norm(sol517):.3g})",
        ),
        witness={"N": nec.N, "Gamma": nec.Gamma, "X": cert["X"], "vertices": th1["nec_vertices"]},
        display=(
            f"Gamma = 0, eig N = {_modes(nec.N)}, eig N22 = {_modes(nec.N[1:, 1:])}: ||e({T_END:g} s)|| = "
            f"{_enorm(nr):.1e} (||e(0)|| = {_enorm(nr, 0):.3g}) although Conditions 1 and 2 fail"
        ),
        counterexample=(
            f"robot, z = (x2, x3, x4), g = {GAIN_SMALL} (Conditions A, B hold), observer (5.2) with Gamma = 0 "
            f"and N = {fmt_matrix(nec.N, 3)} (Condition 3 relative residual "
            f"{condition3_residual(s, nec):.1e}): a common "
            f"quadratic Lyapunov function for e' = (N + theta P b c^T) e, theta in [-g, g] (f̃ = b phi, "
            f"phi = theta c^T e by the mean value theorem) exists with margin {_f3(cert['margin'])} "
            f"(re-checked: max eigenvalue {cert['max_eig']:.2e}), so e → 0 for every x(0), ẑ(0), u; "
            f"Condition 1 fails (N22 is unstable: the solution of (5.17) with f̃ = 0 from e_1(0) has norm "
            f"{np.linalg.norm(sol517):.3g} at {T_END:g} s), Condition 2 fails (no switching: e_y first "
            f"crosses 0 at {_f3(nr['reaching'])} s and leaves it again, max |e_y| afterwards "
            f"{_ey_after_reaching(nr):.3g}; sup of e_y ė_y/|e_y| over the second half of the run = "
            f"{th1['eydot']:.2e}, which tends to 0, so no eta > 0 exists)"
        ),
        depends_on=("ch5.robot", "ch5.small_gain", "ch5.sim", "ch5.counterexamples"),
        note=(
            "The necessity argument proves only that e → 0 forces e_1 → 0 and e_y → 0 when the observer slides; an "
            "observer (5.2) that never slides (Gamma = 0, a Luenberger-type functional observer with N Hurwitz) "
            "converges without Condition 2, and off the surface e_1 is driven by N21 e_y, so (5.17) and Condition 1 "
            "need not hold either. 'If Condition 2 is not satisfied, then Ke(t) ≠ 0, t ≥ t_s' contradicts nothing: "
            "e_y → 0 asymptotically suffices. The Condition 3 argument needs (A, B) controllable and all u "
            "(assumed in §5.2); it is not tested here."
        ),
    )


def _thm2_claim(lmi: dict, th2: dict, th1: dict) -> Recomputed:
    bad, good = th2["runs"][THM2_GAMMA1_SMALL], th2["runs"][THM2_GAMMA1_LARGE]
    bs, gs, sl = bad["sim"], good["sim"], th1["slide"]
    ly = th2["lyap"]
    d = bad["design"]
    sm = bad["smooth"]
    agree = bool(
        sm["valid"]
        and np.isfinite(sm["diverged_at"])
        and abs(sm["diverged_at"] - bs["stopped"]) <= OUTPUT_SPACING_FRACTION * T_END
    )
    cex = bool(
        np.isfinite(bs["stopped"])
        and _enorm(bs) > DIVERGED
        and d.stabilisation.margin > LMI_MARGIN
        and all(c.holds for c in d.conditions)
        and agree
    )
    others = th2["other_certificates"]
    return Recomputed(
        not cex,
        choices=ChoiceCheck(
            "the LMI certificate (R, T, β1, β2), hence Z2 = R⁻¹T",
            f"the {len(others) + 1} certificates of CERTIFICATE_SAMPLES: the counterexample (Z1 giving "
            f"N11 = +1, Gamma1 = {THM2_GAMMA1_SMALL:g}) diverges with each",
            (("least ||T||_F + tr R at 0.5 of the optimal margin (the stated criterion)", not cex),)
            + tuple((lab, not div) for lab, div in others),
        ),
        checked_by=(
            f"the implicit sliding-mode integrator on plant + observer (simulate_nonlinear_sliding): ||e|| "
            f"> {DIVERGED:g} at {_f3(bs['stopped'])} s (first output sample past it)",
            f"scipy solve_ivp (LSODA) with sgn(e_y) frozen at +1, valid since e_y never reaches 0: ||e|| = "
            f"{DIVERGED:g} at {_f3(sm['diverged_at'])} s",
        ),
        witness={
            "Gamma1": THM2_GAMMA1_SMALL,
            "N": d.N,
            "J": d.J,
            "E": d.E,
            "P": d.P,
            "H": d.H,
            "G": d.G,
            "K_surface": d.K_surface,
            "gain": GAIN_SMALL,
            "diverged_at": float(bs["stopped"]),
        },
        display=(
            f"Conditions A, B, C hold (g = {GAIN_SMALL}); Z1 = 0, Gamma1 = {GAMMA1:g}: converges (t_s = "
            f"{_f3(sl['reaching'])} s, ||e({T_END:g} s)|| = {_enorm(sl):.1e}); N11 = +{THM2_N11:g}: Gamma1 = "
            f"{THM2_GAMMA1_LARGE:g} converges (t_s = {_f3(good['converged']['onset'])} s, ||e|| = "
            f"{good['converged']['e_horizon']:.1e} at its horizon {_f3(good['converged']['horizon'])} s), Gamma1 = "
            f"{THM2_GAMMA1_SMALL:g} diverges (||e|| > {DIVERGED:g} at t = {_f3(bs['stopped'])} s, e_y never 0)"
        ),
        counterexample=(
            f"robot, z = (x2, x3, x4), g = {GAIN_SMALL}: (5.18a), (5.18b), Condition B (gamma = g) and the "
            f"LMI (margin {_f3(d.stabilisation.margin)}) hold; with Z1 = {fmt_matrix(th2['Z1'], 3)} "
            f"(N11 = {_f3(d.N_blocks[0, 0])}, N12 = {fmt_matrix(d.N_blocks[:1, 1:], 3)}), Gamma1 = "
            f"{THM2_GAMMA1_SMALL:g}, e(0) = (1, 1, 1), u = sin t: e_y' = N11 e_y + N12 e_1 - Gamma1 "
            f"sgn(e_y) > 0 at t = 0, e_y grows and ||e(t)|| exceeds {DIVERGED:g} at t = "
            f"{_f3(bs['stopped'])} s"
        ),
        correction=(
            "add the reaching condition (Theorem 1's Condition 2) for the chosen Gamma1, Z1 and e(0), e.g. "
            "Gamma1 > sup ||N11 e_y + N12 e_1 + P_p(f̃)|| along the trajectory; the Lyapunov bound "
            "||f̃|| <= gamma ||e_1|| of (5.50) holds only on e_y = 0"
        ),
        depends_on=("ch5.robot", "ch5.small_gain", "ch5.sim", "ch5.lmi", "ch5.counterexamples"),
        note=(
            f"Theorem 2 states no condition on Gamma1, Z1 (N11, N12) or e(0), but its proof uses ||f̃|| <= gamma ||e_1||, "
            f"which Condition B gives only when e_y = 0 (xi - xihat = [0; e]). Sampled at the certificate "
            f"({ly['samples']} draws each): on the surface V' <= e_1^T Theta e_1 held in all draws "
            f"({ly['on_surface_violations']} violations; max eig Theta = {_f3(ly['max_eig_theta'])}); off it, "
            f"f̃ with ||f̃|| <= gamma ||e|| exceeded gamma ||e_1|| in {ly['off_exceeds']} draws and gave V' > 0 "
            f"(with N21 e_y) in {ly['off_vdot_positive']}."
        ),
    )


#: the identities of (5.20)/(5.27)-(5.29) hold for whichever certificate (they are algebra in R, T, β)
_IDENTITY_CHOICE = ChoiceCheck(
    "the LMI certificate (R, T, β1, β2)",
    "an algebraic identity in R, T, β1, β2 (Z2 = R⁻¹T), true for every certificate",
    analytic=True,
)


def _lmi_claims(lmi: dict) -> dict:
    e234 = lmi["z234"]
    s, d, bl = e234["small"], e234["design"], e234["blocks"]
    cert = d.stabilisation.certificate
    R, T, b1, b2 = cert["R"], cert["T"], cert["beta1"], cert["beta2"]
    m, n, k = R.shape[0], s.n, bl["G2"].shape[0]
    M = lp.lmi_matrix(R, T, b1, b2, bl["F22"], bl["G2"], bl["P1"], bl["P2"], GAIN_SMALL)
    schur = M[:m, :m] - M[:m, m:] @ np.linalg.solve(M[m:, m:], M[m:, :m])
    Z2 = np.linalg.solve(R, T)
    N22 = bl["F22"] - Z2 @ bl["G2"]
    Theta = (
        R @ N22
        + N22.T @ R
        + R @ bl["P1"] @ bl["P1"].T @ R / b1
        + R @ Z2 @ bl["P2"] @ bl["P2"].T @ Z2.T @ R / b2
        + GAIN_SMALL**2 * (b1 + b2) * np.eye(m)
    )
    rel = float(np.linalg.norm(schur - Theta) / np.linalg.norm(Theta))
    z23 = LipschitzSystem.from_matrices(ROBOT["A"], ROBOT["B"], ROBOT["C"], [[0, 1, 0, 0], [0, 0, 1, 0]], GAIN_SMALL)
    pt23 = partition_L(z23.L, z23.C).r_tilde
    ok_print, why = lp.printed_lmi_conforms(m, s.r)
    out = {}
    out["ch5.lmi_printed_conformable"] = Recomputed(
        ok_print,
        display=f"not conformable on the robot: {why}",
        counterexample=(
            f"robot, z = (x2, x3, x4): R and F22 are {m}x{m}, G2 is {k}x{m}, so G2^T R = ({m}x{k})({m}x{m}) "
            f"is undefined; for any r >= 1, G2^T R needs 2r = p - p~ and I_r needs r = p - p~"
        ),
        note="The derived LMI (module replication.observers.lipschitz) is used instead; see ch5.lmi_F22T_R, ch5.lmi_I_r.",
    )
    out["ch5.lmi_F22T_R"] = Recomputed(
        rel < IDENTITY_TOL,
        choices=_IDENTITY_CHOICE,
        display=(
            f"at the g = {GAIN_SMALL} certificate the Schur complement of the corrected LMI equals Theta (5.51) with "
            f"Z2 = R^-1 T to {rel:.1e} (relative)"
        ),
        correction="(5.20), block (1,1): R F22 + F22^T R - T G2 - G2^T T^T + ... (printed G2^T R for F22^T R)",
        note=(
            "The (1,1) block must be symmetric and come from R N22 + N22^T R with N22 = F22 - Z2 G2; G2^T R is "
            f"{m}x{k} times {m}x{m} on the robot. The same correction as the symbolic step ch5.proof.lmi_5_20."
        ),
    )
    out["ch5.lmi_I_r"] = Recomputed(
        m == s.r and z23.p - pt23 != z23.r,
        display=(
            f"on the robot r = p - p~ = {m}, so I_r conforms by coincidence; for z = (x2, x3) (p~ = {pt23}) R is "
            f"{z23.p - pt23}x{z23.p - pt23} and I_r = I_{z23.r} does not conform"
        ),
        correction="gamma^2 (beta1 + beta2) I_(p-p~) in (5.20) and (5.51) (printed I_r)",
        note="The Lipschitz slack multiplies e_1^T e_1, e_1 in R^(p-p~); the same correction as ch5.proof.lyapunov.",
    )
    E2C = d.E[1:] @ s.C
    res29 = float(np.max(np.abs(E2C - (s.L[1:] - bl["P1"] + Z2 @ bl["P2"]))))
    out["ch5.eq_5_29"] = Recomputed(
        res29 < IDENTITY_TOL,
        choices=_IDENTITY_CHOICE,
        display=(
            f"the design's E2 satisfies E2 C = L2 - P1 + R^-1 T P2, i.e. E2 = {{Psi Sigma^+ + R^-1 T (I - Sigma "
            f"Sigma^+)}}[I_r; 0], to {res29:.1e}; R^-1 G is ({m}x{m})({d.G.shape[0]}x{s.r}): not conformable"
        ),
        correction="(5.29): E2 = {Psi Sigma^+ + R^-1 T (I_2r - Sigma Sigma^+)}[I_r; 0] (printed R^-1 G; Z2 = R^-1 T)",
        note="G is the p~ x r matrix of L1 = G C (5.6); K2 below (5.30) has R^-1 T, as (5.40) with Z2 = R^-1 T requires.",
    )
    Pq = d.P[1:]
    res28 = float(np.max(np.abs(Pq - (bl["P1"] - Z2 @ bl["P2"]))))
    res27 = float(np.max(np.abs(d.N_blocks[1:, 1:] - N22)))
    out["ch5.eq_5_27_5_28"] = Recomputed(
        res28 < IDENTITY_TOL and res27 < IDENTITY_TOL and d.relative_residuals()["Condition 3a"] < VERIFY_RTOL,
        choices=_IDENTITY_CHOICE,
        display=(
            f"on the g = {GAIN_SMALL} design: P_q = L2 - E2 C equals P1 - R^-1 T P2 to {res28:.1e}, N22 equals "
            f"F22 - R^-1 T G2 to {res27:.1e}, and P A - N P - J C = 0 to {d.residuals()['Condition 3a']:.1e}"
        ),
        depends_on=("ch5.robot", "ch5.small_gain", "ch5.lmi"),
    )
    return out


# ------------------------------------------------------------------ (5.20) as printed, as a certificate
#: witnesses that (5.20) made conformable is no sufficient condition: the two ways the printed (1,1)
#: block R F22 + G2ᵀ R − T G2 − G2ᵀ Tᵀ + γ²(β1 + β2) I can be made conformable — "dropped": G2ᵀ R (which
#: conforms for no system with p − p̃ = 1) left out; "kept": on a system where it conforms (2r = p − p̃),
#: with I_r read as I_(p−p̃) — each with a system (f = 0: Lipschitz for every γ), γ and a rational point
#: (R, T, β1, β2); "M < 0" is read on the symmetric part (the printed block is not symmetric)
PRINTED_LMI_WITNESSES = (
    dict(
        form="dropped",
        A=[[0, 1], [0, 1]],
        B=[[0], [1]],
        C=[[1, 0]],
        L=[[0, 1]],
        gamma="1/100",
        R=[[1]],
        T=[["3/4", 0]],
        beta1=10,
        beta2=10,
    ),
    dict(
        form="kept",
        A=[[2, -2, 1], [0, -2, -1], [0, -1, 0]],
        B=[[0], [0], [1]],
        C=[[1, 0, 0]],
        L=[[0, 1, 0], [0, 0, 1]],
        gamma="1/100",
        R=[[1, 0], [0, 1]],
        T=[[0, 0], [0, 0]],
        beta1=10,
        beta2=1,
    ),
)


def exact_lmi_data(s: LipschitzSystem) -> dict:
    """F22, G2, P1, P2 of Condition C over the rationals (the design's route, ``lipschitz.lmi_blocks``,
    with ExactOps)."""
    from ..observers.backends import ExactOps

    part = partition_L(s.L, s.C, None, lp.SPEC.sliding)
    sk = lp.SPEC.skeleton(s, s.exact["L"], ExactOps)
    return dict(lp.lmi_blocks(sk, None, part, lp.omega(s, ExactOps), ExactOps), r_tilde=part.r_tilde)


def printed_lmi_matrix(form: str, R, T, b1, b2, F22, G2, P1, P2, gamma):
    """The symmetric part of (5.20) as printed, made conformable as ``form`` says (sympy matrices)."""
    import sympy as sp

    m = F22.shape[0]
    X = R @ F22 - T @ G2 - G2.T @ T.T + gamma**2 * (b1 + b2) * sp.eye(m)
    if form == "kept":
        X = X + G2.T @ R  # conformable because 2r = p − p̃
    n1, n2 = P1.shape[1], P2.shape[1]
    M = sp.BlockMatrix(
        [
            [X, R @ P1, T @ P2],
            [P1.T @ R, -b1 * sp.eye(n1), sp.zeros(n1, n2)],
            [P2.T @ T.T, sp.zeros(n2, n1), -b2 * sp.eye(n2)],
        ]
    ).as_explicit()
    return (M + M.T) / 2


def printed_lmi_counterexample(w: dict) -> dict:
    """Check one witness of :data:`PRINTED_LMI_WITNESSES` twice: exactly (the symmetric part of the
    printed form negative definite by sympy's Cholesky test; N22 = F22 − R⁻¹T G2 not Hurwitz by
    Routh–Hurwitz on its characteristic polynomial) and in floating point (eigenvalues)."""
    import sympy as sp

    s = LipschitzSystem.from_matrices(w["A"], w["B"], w["C"], w["L"], float(sp.Rational(w["gamma"])))
    d = exact_lmi_data(s)
    R, T = sp.Matrix(w["R"]).applyfunc(sp.Rational), sp.Matrix(w["T"]).applyfunc(sp.Rational)
    b1, b2, g = sp.Rational(w["beta1"]), sp.Rational(w["beta2"]), sp.Rational(w["gamma"])
    M = printed_lmi_matrix(w["form"], R, T, b1, b2, d["F22"], d["G2"], d["P1"], d["P2"], g)
    N22 = d["F22"] - R.inv() @ T @ d["G2"]
    lam = sp.symbols("lambda")
    exact = dict(
        negative_definite=bool((-M).is_positive_definite),
        R_positive=bool(R.is_positive_definite),
        n22_hurwitz=linalg.hurwitz_polynomial(sp.Poly((lam * sp.eye(N22.rows) - N22).det(), lam)),
    )
    Mf = np.array(M.evalf(), dtype=float)
    floats = dict(
        max_eig_M=float(np.max(np.linalg.eigvalsh(Mf))),
        max_re_n22=float(np.max(np.linalg.eigvals(np.array(N22.evalf(), dtype=float)).real)),
    )
    holds = exact["negative_definite"] and exact["R_positive"] and not exact["n22_hurwitz"]
    agree = (floats["max_eig_M"] < 0) == exact["negative_definite"] and (floats["max_re_n22"] >= 0) == (
        not exact["n22_hurwitz"]
    )
    conds = {c.label: c.holds for c in lp.conditions(s)}
    return dict(
        form=w["form"],
        system=s,
        data=d,
        M=M,
        N22=N22,
        exact=exact,
        floats=floats,
        witness=w,
        counterexample=bool(holds and agree and conds["(5.18a)"] and conds["(5.18b)"]),
        conditions=conds,
    )


def printed_lmi_claim() -> Recomputed:
    """'(5.20) is satisfied' as a sufficient condition (Theorem 2): refuted when, in every conformable
    form of the printed LMI, a feasible point has a non-Hurwitz N22 (with f = 0, e_1 then does not
    converge on the surface, whatever Condition B's γ)."""
    cx = [printed_lmi_counterexample(w) for w in PRINTED_LMI_WITNESSES]
    parts = []
    for c in cx:
        w, d = c["witness"], c["data"]
        parts.append(
            f"form '{c['form']}': A = {fmt_matrix(np.array(c['system'].A))}, C = {fmt_matrix(np.array(c['system'].C))}, "
            f"L = {fmt_matrix(np.array(c['system'].L))}, f = 0, γ = {w['gamma']}: (5.18a), (5.18b) hold, F22 = "
            f"{fmt_value(d['F22'])}, G2 = {fmt_value(d['G2'])}; at R = {sp_str(w['R'])}, T = {sp_str(w['T'])}, "
            f"β1 = {w['beta1']}, β2 = {w['beta2']} the printed LMI holds (exactly; largest eigenvalue "
            f"{c['floats']['max_eig_M']:.3g}), yet N22 = F22 − R⁻¹T G2 = {fmt_value(c['N22'])} is not Hurwitz "
            f"(max Re eig {c['floats']['max_re_n22']:.3g})"
        )
    refuted = all(c["counterexample"] for c in cx)
    return Recomputed(
        not refuted,
        display="; ".join(
            f"form '{c['form']}': feasible with N22 {'not ' if not c['exact']['n22_hurwitz'] else ''}Hurwitz"
            for c in cx
        ),
        counterexample="; ".join(parts) if refuted else None,
        correction="(5.20) with F22ᵀ R for G2ᵀ R and I_(p−p̃) (ch5.lmi_F22T_R, ch5.lmi_I_r) is sufficient: every "
        "solution gives R N22 + N22ᵀ R < 0 (ch5.cond_C_hurwitz)",
        checked_by=(
            "exact rationals (sympy): the symmetric part of the printed LMI negative definite (Cholesky) and "
            "N22's characteristic polynomial not Hurwitz (Routh–Hurwitz)",
            "floating point (numpy): the eigenvalues of the same matrices",
        ),
        witness={
            c["form"]: dict(
                c["witness"], **{k: np.array(c["data"][k].evalf(), dtype=float) for k in ("F22", "G2", "P1", "P2")}
            )
            for c in cx
        },
        note=(
            "The printed (1,1) block is not symmetric and G2ᵀ R does not conform when p − p̃ ≠ 2r; made conformable "
            "either way (G2ᵀ R left out, or kept where it conforms), the printed LMI admits solutions whose N22 is "
            "not Hurwitz, so it does not deliver the stability Theorem 2 claims from it. The failure is the misprint's "
            "(G2ᵀ R for F22ᵀ R, ch5.lmi_F22T_R): with it fixed the LMI is sufficient, so this is a typo that matters."
        ),
    )


def sp_str(M) -> str:
    return "[" + "; ".join(" ".join(str(x) for x in row) for row in M) + "]"


def _detectability_claims(lmi: dict, pub: dict) -> dict:
    camp = lmi_campaign()
    t = camp["tally"]
    robots = [lmi[fn]["design"] for fn in FUNCTIONALS]
    rob_ok = all(np.max(np.linalg.eigvals(d.N_blocks[d.r_tilde :, d.r_tilde :]).real) < 0 for d in robots)
    out = {
        "ch5.cond_C_hurwitz": Recomputed(
            not camp["bad"] and rob_ok,
            choices=ChoiceCheck(
                "the LMI certificate",
                "for every feasible point Θ − (R N22 + N22ᵀR) ⪰ 0 (the note), so "
                "Θ < 0 gives a Lyapunov inequality for N22",
                analytic=True,
            ),
            display=(
                f"{t['feasible']} feasible of {t['instances']} random LMI instances ({campaign_line(camp['sizes'])}): "
                f"N22 = F22 - R^-1 T G2 Hurwitz in every one ({len(camp['bad'])} exceptions; largest max Re eig "
                f"N22 = {_f3(camp['worst'])}); the robot designs at g = {GAIN_SMALL}: eig N22 = "
                + ", ".join(_modes(d.N_blocks[d.r_tilde :, d.r_tilde :]) for d in robots)
            ),
            note=(
                "Theta - (R N22 + N22^T R) = R P1 P1^T R/beta1 + T P2 P2^T T^T/beta2 + gamma^2(beta1 + beta2) I >= 0, so "
                "Theta < 0 gives R N22 + N22^T R < 0 with R > 0: N22 is Hurwitz and (F22, G2) detectable. Hence, given "
                "(5.18a), Condition C implies (5.44) and so (5.18b) (ch5.proof.eq_5_43_5_47): (5.18b) is redundant in "
                "Theorem 2."
            ),
        )
    }
    out["ch5.n22_hurwitz_from_5_18b"] = _n22_readings(lmi, pub)
    e34 = lmi["z34"]
    pl, lin_e = pub["placed"], pub["lin_e"]
    c = e34["conds"]
    out["ch5.not_sufficient_5_18b"] = Recomputed(
        bool(
            c["(5.18b)"].holds
            and not c[lp.LMI_LABEL].holds
            and np.linalg.norm(lin_e[-1]) > GROWTH * np.linalg.norm(lin_e[0])
        ),
        display=(
            f"robot, z = (x3, x4), gamma = {GAIN_PUBLISHED}: (5.18b) holds, the LMI fails (gamma* = "
            f"{_f3(e34['gstar'])}); N22 placed at {_modes(pl.N)} ignoring f diverges under a linear f of "
            f"Lipschitz constant {_f3(pub['lip_lin'])}: ||e(5 s)|| = {np.linalg.norm(lin_e[-1]):.2e}"
        ),
        depends_on=("ch5.robot", "ch5.gamma", "ch5.functionals", "ch5.counterexamples"),
        note=(
            f"f(xi) = (0, 0, Delta z) with Delta = {fmt_matrix(pub['Delta'], 4)} (||Delta|| = {_f3(pub['lip_lin'])}) "
            f"gives f̃ = (0, 0, Delta e) and e' = (N + Delta) e with eigenvalues {_modes(pub['A_err'])}. For every Z2 "
            f"the second column of N22 is (1, 0) (F22 and G2 have it fixed: {'yes' if e34['fixed_column'] else 'NO'}), "
            f"so sigma_min(N22) <= 1 and such a Delta with ||Delta|| <= sigma_min + delta exists for every gamma > 1: "
            f"no Z2 at all gives convergence for every f of Lipschitz constant 3.33. With the robot's own f "
            f"(-3.33 sin x3) the same placed observer converges on the run: ||e({T_END:g} s)|| = "
            f"{_enorm(pub['own']):.1e}."
        ),
    )
    return out


def _n22_readings(lmi: dict, pub: dict) -> Recomputed:
    """'N22 is Hurwitz if and only if (F22, G2) is detectable ... if (5.18b) holds ... hence N22 is
    Hurwitz' under both readings of "N22 is Hurwitz" (question n22_hurwitz): for whichever Z2
    (refuted by Z2 = 0 on the robot), or for some Z2 (the placed Z2 of the same robot)."""
    e34 = lmi["z34"]
    F22 = e34["blocks"]["F22"]
    c518b = e34["conds"]["(5.18b)"]
    unstable = bool(c518b.holds and np.max(np.linalg.eigvals(F22).real) >= 0)
    placed = pub["placed"].N_blocks
    literal = Recomputed(
        not unstable,
        display=f"(5.18b) {'holds' if c518b.holds else 'fails'}; with Z2 = 0, N22 = F22 has eigenvalues {_modes(F22)}",
        counterexample=(
            f"robot, z = (x3, x4): (5.18b) holds, yet with Z2 = 0 N22 = F22 = {fmt_matrix(F22, 4)} has "
            f"eigenvalues {_modes(F22)} (not Hurwitz): N22 is a function of the free Z2"
        ),
        checked_by=(
            "(5.18b) decided through its deciding form (5.44) (replication.observers.lipschitz.conditions)",
            f"eigenvalues of F22 (numpy) and its trace {float(np.trace(F22)):.3g} = sum of their real parts "
            "(≥ 0: not Hurwitz)",
        ),
        witness={"F22": F22, "G2": e34["blocks"]["G2"]},
    )
    some = Recomputed(
        bool(c518b.holds and np.max(np.linalg.eigvals(placed).real) < 0),
        display=(
            f"(5.18b) {'holds' if c518b.holds else 'fails'} on the robot, z = (x3, x4), and the placed Z2 gives "
            f"eig N22 = {_modes(placed)}; in general (5.18b) ⇔ (5.44) ⇔ some Z2 makes N22 Hurwitz "
            "(ch5.proof.eq_5_43_5_47)"
        ),
    )
    return Recomputed.by_reading({"n22.for_any_z2": literal, "n22.some_z2": some})


def _findings(lmi: dict, th1: dict, pub: dict, lips: dict) -> list[str]:
    e34, e234 = lmi["z34"], lmi["z234"]
    st, sr = pub["structured"], pub["structured_run"]
    sl, pl = th1["slide"], th1["plain"]
    return [
        (
            f"**The published benchmark (g = {GAIN_PUBLISHED}) has no design by Theorem 2.** Condition C (the derived LMI) "
            f"is infeasible for z = (x3, x4) and z = (x2, x3, x4); bisection gives gamma* = {_f3(e34['gstar'])} and "
            f"{_f3(e234['gstar'])} ({e34['solves']} and {e234['solves']} LMI solves on [0, {BISECTION_HI:g}], relative "
            f"accuracy {BISECTION_REL:g}; infeasible at (1 + {2 * BISECTION_REL:g}) gamma*: "
            f"{'yes' if not e34['above']['feasible'] and not e234['above']['feasible'] else 'NO'}). "
            "The two functionals give almost the same gamma* because their e_1 = (e_x3, e_x4) obey the same structure: "
            "the second "
            "column of N22 is (1, 0) for every Z2, so sigma_min(N22) <= 1 and, for gamma > 1, a linear f of Lipschitz "
            "constant gamma destabilises (5.43) whatever Z2 is (ch5.not_sufficient_5_18b): the unstructured problem the LMI "
            f"solves has its threshold in [{_f3(e34['gstar'])}, 1], and the LMI is nearly tight for it."
        ),
        (
            f"**A certified observer for the benchmark exists nonetheless.** The robot's f̃ = (0, 0, 0, phi) with "
            f"|phi| <= g |x3 - x̂3| is structured; the LMI of Condition C with f̃ replaced by this polytope (vertices "
            f"theta = ±{GAIN_PUBLISHED}) is feasible for z = (x2, x3, x4): Z2 = {fmt_matrix(st['Z2'], 3)}, eig N22 = "
            f"{_modes(pub['d_structured'].N_blocks[1:, 1:])}, certificate margin {_f3(st['margin'])} (re-checked: "
            f"{'holds' if st['holds'] else 'FAILS'}, max eigenvalue {st['max_eig']:.2e}). Simulated with Gamma1 = {GAMMA1:g}: "
            f"e_y = 0 from t_s = {_f3(sr['reaching'])} s (max |e_y| after: {_ey_after_reaching(sr):.1e}), ||e({T_END:g} s)|| = "
            f"{_enorm(sr):.1e}. Condition C is sufficient only, and conservative for structured nonlinearities."
        ),
        (
            f"**Sliding versus no sliding (the comparison §7.2 asks for).** With the same N (Z1 = 0, Z2 from the LMI at "
            f"g = {GAIN_SMALL}), the sliding observer reaches e_y = 0 at {_f3(sl['reaching'])} s and ||e({T_END:g} s)|| = "
            f"{_enorm(sl):.1e}; without the switching term (Gamma = 0) ||e({T_END:g} s)|| = {_enorm(pl):.3g}, because "
            f"N11 = F11 = {_f3(e234['design'].N_blocks[0, 0])} leaves N a slow mode ({_modes(e234['design'].N)}): the "
            "sliding term, not N, makes this design converge. A Luenberger-type functional observer with Z1, Z2 chosen "
            f"for eig N = {{-1, -2, -3}} converges too (||e({T_END:g} s)|| = {_enorm(th1['nec_run']):.1e}; "
            "ch5.thm1_necessity)."
        ),
        (
            f"**Condition B on the example (sampled).** Over {lips['small']['count']} pairs in the box |xi_i| <= pi, the "
            f"largest ratio ||f(xi) - f(xihat)||/||xi - xihat|| is {_f3(lips['small']['estimate'])} for g = {GAIN_SMALL} "
            f"and {_f3(lips['published']['estimate'])} for g = {GAIN_PUBLISHED} (z = (x2, x3, x4); median ratio "
            f"{lips['small']['quartiles'][1]:.3g} and {lips['published']['quartiles'][1]:.3g}): a lower bound that reaches "
            "gamma = g, consistent with Condition B."
        ),
        (
            f"**LMI margin against gamma.** The margin t of the derived LMI "
            + ("decreases monotonically" if np.all(np.diff(e234["margins"]) <= LMI_MARGIN) else "is NOT monotone")
            + " on the grid, from "
            f"{_f3(e234['margins'][0])} at gamma = {GAMMA_GRID[0]:g} to 0 at gamma*; it is 0 (infeasible) at "
            + ", ".join(f"{g:g}" for g, mm in zip(GAMMA_GRID, e234["margins"]) if mm <= LMI_MARGIN)
            + " (fig5_gamma_margin)."
        ),
    ]


def _figures() -> list[FigureSpec]:
    def spec(name, text, claims, assumptions):  # the report lists the claims and assumptions itself
        return FigureSpec(name, text, tuple(claims), tuple(assumptions))

    base = ("ch5.robot", "ch5.small_gain", "ch5.functionals", "ch5.sim")
    return [
        spec(
            "fig5_robot_errors",
            "Beyond the thesis (Chapter 5 has no example): the robot with g = 0.333, z = (x2, x3, "
            "x4), u = sin t. The sliding variable e_y, the link-angle error e_x3 and ||e|| (log scale) for the observer "
            "designed by Condition C with the switching term (Gamma1 = 1), the same observer without it (Gamma = 0), and "
            "a Luenberger-type functional observer (Gamma = 0, eig N = {-1, -2, -3}, N22 unstable).",
            ("ch5.thm1_sufficiency", "ch5.thm1_necessity", "ch5.eq_5_27_5_28"),
            base + ("ch5.lmi", "ch5.counterexamples"),
        ),
        spec(
            "fig5_gamma_margin",
            "The margin t of the derived LMI of Condition C (R <= I, R >= tI, M <= -tI) against the "
            "Lipschitz constant gamma, for both functionals of the robot; gamma* (bisection) marked, with the published "
            "gamma = 3.33, the second system's 0.333 and the bound gamma = 1 above which no Z2 can work for every f.",
            ("ch5.not_sufficient_5_18b", "ch5.cond_C_hurwitz"),
            ("ch5.robot", "ch5.gamma", "ch5.functionals", "ch5.lmi"),
        ),
        spec(
            "fig5_thm2_counterexample",
            "Theorem 2 tested: Conditions A, B, C hold (g = 0.333, z = (x2, x3, x4)); e_y(t) "
            "and ||e(t)|| for Z1 = 0, Gamma1 = 1 and for Z1 giving N11 = +1 with Gamma1 = 2 (converge) and Gamma1 = 0.5 "
            "(diverges; the run stops at ||e|| = 1000).",
            ("ch5.thm2",),
            base + ("ch5.lmi", "ch5.counterexamples"),
        ),
        spec(
            "fig5_published_robot",
            "The published robot (g = 3.33), where Condition C fails: ||e(t)|| for z = (x3, x4) "
            "with N22 placed at {-1, -2} ignoring f, under a linear f of Lipschitz constant 3.33 (diverges) and under the "
            "robot's own f (converges); and the sliding observer for z = (x2, x3, x4) designed by the structured LMI "
            "(e_y and ||e||).",
            ("ch5.not_sufficient_5_18b",),
            ("ch5.robot", "ch5.gamma", "ch5.functionals", "ch5.sim", "ch5.counterexamples"),
        ),
        spec(
            "fig5_theorem1",
            "Theorem 1 tested: (a) Gamma = 0 with N Hurwitz and N22 unstable: e_y crosses zero and never "
            "slides, ||e|| -> 0, while the solution of (5.17) with f~ = 0 diverges; (b) Condition 1 read literally: f = 0, "
            "N22 with eigenvalue 0: after t_s, e_1' = 0 but e_1 stays (1, 1).",
            ("ch5.thm1_necessity", "ch5.thm1_sufficiency"),
            base + ("ch5.counterexamples",),
        ),
    ]


def _figure_data(lmi, th1, th2, pub) -> dict:
    keep = ("t", "e", "ey", "reaching", "stopped", "label")
    sim = lambda d: {k: d[k] for k in keep}  # noqa: E731
    nec = th1["nec"]
    e1_0 = th1["nec_run"]["e"][0, 1:]
    tt = th1["nec_run"]["t"]
    sol517 = np.array([scipy.linalg.expm(nec.N[1:, 1:] * t) @ e1_0 for t in tt[::4]])
    lr = th1["lit_run"]
    return dict(
        margin=dict(
            grid=np.array(GAMMA_GRID),
            z34=np.array(lmi["z34"]["margins"]),
            z234=np.array(lmi["z234"]["margins"]),
            gstar=dict(z34=lmi["z34"]["gstar"], z234=lmi["z234"]["gstar"]),
            published=GAIN_PUBLISHED,
            small=GAIN_SMALL,
        ),
        robot=dict(slide=sim(th1["slide"]), plain=sim(th1["plain"]), nec=sim(th1["nec_run"])),
        thm2=dict(
            base=sim(th1["slide"]),
            good=sim(th2["runs"][THM2_GAMMA1_LARGE]["sim"]),
            bad=sim(th2["runs"][THM2_GAMMA1_SMALL]["sim"]),
            gammas=(THM2_GAMMA1_LARGE, THM2_GAMMA1_SMALL),
        ),
        published=dict(
            lin_t=pub["lin_t"], lin_e=pub["lin_e"], own=sim(pub["own"]), structured=sim(pub["structured_run"])
        ),
        theorem1=dict(
            nec=sim(th1["nec_run"]),
            sol517_t=tt[::4],
            sol517=sol517,
            lit=dict(t=lr.t, e=lr.x, reaching=lr.reaching_times[0]),
        ),
    )


# ------------------------------------------------------------------ run
def run() -> ChapterResult:
    """Everything Chapter 5 is checked by: designs, simulations, campaigns, claims, findings.

    Returns
    -------
    ChapterResult
    """
    lmi = _lmi_study()
    th1 = _theorem1(lmi)
    th2 = _theorem2(lmi)
    pub = _published(lmi)
    lips = {
        "small": lipschitz_estimate(lmi["z234"]["small"].f, 5),
        "published": lipschitz_estimate(lmi["z234"]["pub"].f, 5),
    }
    rc: dict[str, Recomputed] = {"ch5.rank_assumption": _rank_claim(lmi)}
    rc.update(_thm1_claims(lmi, th1))
    rc["ch5.thm2"] = _thm2_claim(lmi, th2, th1)
    rc.update(_detectability_claims(lmi, pub))
    rc.update(_lmi_claims(lmi))
    rc["ch5.lmi_printed_sufficient"] = printed_lmi_claim()
    data = _figure_data(lmi, th1, th2, pub)
    data.update(lmi=lmi, th1=th1, th2=th2, published_study=pub, lipschitz=lips)
    return ChapterResult(
        "ch5",
        "Chapter 5: Lipschitz nonlinear systems (§5.2, §5.3), tested on the flexible-joint robot",
        rc,
        ASSUMPTIONS,
        _figures(),
        _findings(lmi, th1, pub, lips),
        data=data,
    )
