"""Performance evaluation (§7.2: "very little emphasis placed on performance evaluation"):
the sliding mode functional observer against a Luenberger-type functional observer of the
same order and a full-order Luenberger / unknown input observer, on one system.

:func:`compare` runs, for a system of any KIND the design core knows, three observers

* **SMFO** — the chapter's sliding mode functional observer (:func:`replication.observers.core.design`);
* **functional Luenberger** — the same chapter's algebra without a sliding part (r̃ = 0,
  L2 = L: the whole N placed by output injection, as Darouach's §2.2.3 observer is; in Ch. 5
  by the LMI over the whole error), an observer ẇ = N w + J y + H u of the same order p,
  with no switching term (:func:`without_sliding`);
* **full order** — the full-order unknown input observer of :mod:`replication.observers.uio`
  (Luenberger's when there is no unknown input; with the copy of f for Ch. 5), or for a
  neutral system Luenberger's observer of the delayed plant, Ẽ x̂' = Ã x̂ + Ã_d x̂(t − τ) +
  F̃ x̂'(t − τ) + B u + K (y − C x̂); for a descriptor system the chapter's algebra with L = I
  and no sliding part — each where it exists (when it does not, the comparison says why),

under five scenarios (:data:`SCENARIOS`): the initial error alone, an unknown input (the
system's own for Ch. 4 and 6, otherwise a disturbance entering with the known input, which
no observer is designed to reject), band-limited measurement noise (seeded), and the plant's
parameters 10 % above and below the observers' model.  Each run gives the RMS and the peak of
‖ẑ − z‖ over the steady window and, for the initial error, the settling time to
``SETTLING_FRACTION`` of ‖e(0)‖, and the transient peak relative to ‖e(0)‖; a run whose error
ends ``PERF_DIVERGED`` times above both ‖e(0)‖ and its largest value over the first half of the
run is marked diverged (growth, not a large but bounded response to noise).  Every threshold is named in :mod:`replication.tolerances` and fixed
before any run; the signals, sizes and poles are the caller's (:class:`Setup`), recorded with
the result.

The plants are simulated on their own (the observers do not act on them): linear and
descriptor plants and the Lipschitz plant by ``scipy.integrate.solve_ivp`` (DOP853, split at
the input's jumps), the neutral plant by the method of steps
(:func:`replication.simulate.neutral_dde.simulate_neutral`).  The observers run on the
measured output y + n: linear ones by the exact sliding-mode integrator
(:func:`replication.simulate.sliding.simulate_sliding`), the Lipschitz ones by
:func:`replication.simulate.nonlinear_sliding.simulate_nonlinear_sliding`, the delayed
full-order one by the method of steps.  Noise is a sum of sinusoids with seeded random
frequencies in [0, band] and phases (smooth, so the integrators keep their order), scaled
to the requested standard deviation.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from scipy.integrate import solve_ivp

from .errors import InvalidSystem, NotCertified, NumericallyUnreliable, ObserverDoesNotExist
from .observers import SPECS, core
from .observers import uio as uio_mod
from .simulate.nonlinear_sliding import simulate_nonlinear_sliding
from .simulate.sliding import simulate_sliding
from .tolerances import ODE_ATOL, ODE_RTOL, PERF_DIVERGED, SETTLING_FRACTION

__all__ = [
    "Scenario",
    "SCENARIOS",
    "Setup",
    "Candidate",
    "Metrics",
    "Comparison",
    "compare",
    "without_sliding",
    "baseline_poles",
    "band_limited_noise",
    "metrics",
    "kind_of",
]

#: sinusoids in the band-limited noise (enough for a Gaussian-looking amplitude distribution)
NOISE_TERMS = 64
#: Chebyshev pieces per delay and degree of the method of steps: 4 pieces of degree 16 per
#: τ = 1 interpolate the smooth solution of §3.4 to ~1e-13 (the integrator's default 8 × 24 is
#: for the thesis' figure at a finer resolution), at a third of the cost
DDE_PIECES = dict(pieces=4, degree=16)
#: the Lipschitz observers are integrated with the fixed step ``Setup.h`` (order 3, exprb32);
#: the examples' h·(largest plant frequency) ≈ 0.1
#: spline nodes per observer step of the plants' dense outputs (see ``_ode``)
SPLINE_PER_STEP = 4


@dataclass(frozen=True)
class Scenario:
    """One test condition.

    Attributes
    ----------
    name : str
    disturbance : bool
        The unknown input (or disturbance) is active.
    noise : bool
        Band-limited noise is added to y.
    parameter : float
        Relative change of the plant's parameters against the observers' model.
    """

    name: str
    disturbance: bool = False
    noise: bool = False
    parameter: float = 0.0


#: the scenarios of §7.2's evaluation, in table order
SCENARIOS = (
    Scenario("initial error"),
    Scenario("unknown input", disturbance=True),
    Scenario("noise", noise=True),
    Scenario("parameters +10%", parameter=0.10),
    Scenario("parameters -10%", parameter=-0.10),
)


@dataclass(frozen=True)
class Setup:
    """What a comparison runs: signals, initial conditions, horizon, step, noise, perturbation.

    Attributes
    ----------
    u : callable
        u(ts) → (len(ts), m): the known input at an array of times.
    disturbance : callable
        d(ts) → (len(ts), q): the unknown input (Ch. 4: D v; Ch. 6: the free coordinates of
        the descriptor variable) or, for other kinds, a disturbance added to u.
    x0 : array_like
        The plant's initial state (Ch. 3: the constant initial function; Ch. 6: the
        coordinates ξ1 of the row space of E).
    e0 : array_like
        ẑ(0) − z(0), the same for every observer.
    t_end, h : float
        Horizon and step of the observers' integrators (also the output grid).
    window : float
        Start of the steady window of the RMS and peak.
    noise_std : float
        Standard deviation of the noise on each output channel.
    noise_band : float
        Highest angular frequency of the noise.
    seed : int
    breaks : tuple of float
        Times where u or d jump (on the grid t = k h).
    tau : float
        The delay (neutral systems only).
    poles : sequence of complex or None
        N22 of the SMFO (default: the chapter's default); the baselines follow it
        (:func:`baseline_poles`).
    sliding_gain : float
    perturb : callable or None
        perturb(plant: dict, delta) → dict: the plant's matrices with parameters changed by
        the relative amount delta (default: every state matrix scaled by 1 + delta, and f's
        gain for Ch. 5).
    """

    u: object
    disturbance: object
    x0: object
    e0: object
    t_end: float
    h: float
    window: float
    noise_std: float
    noise_band: float
    seed: int = 0
    breaks: tuple = ()
    tau: float = 1.0
    poles: object = None
    sliding_gain: float = 1.0
    perturb: object = None


@dataclass(frozen=True)
class Candidate:
    """An observer as the evaluation runs it: ξ' = F ξ + Jy y + Ju u + Jyd y(t − τ) + Γ σ
    (+ Pf f(Sx ξ + Sy y, u) for Ch. 5), σ ∈ Sgn(Ks ξ + Ds y), ẑ = Cz ξ + Dz y.

    Attributes
    ----------
    name : str
    order : int
    F, Jy, Ju, Jyd, Gamma, Ks, Ds, Cz, Dz : ndarray
        Jyd has zero columns unless the observer uses y(t − τ); Γ zero columns without switching.
    Pf, Sx, Sy : ndarray or None
        The nonlinearity's gain and argument (None: linear observer).
    delayed : dict or None
        For the neutral full-order observer: its delayed-copy matrices (E, A, Ad, F, B, L, K).
    """

    name: str
    order: int
    F: np.ndarray
    Jy: np.ndarray
    Ju: np.ndarray
    Jyd: np.ndarray
    Gamma: np.ndarray
    Ks: np.ndarray
    Ds: np.ndarray
    Cz: np.ndarray
    Dz: np.ndarray
    Pf: np.ndarray | None = None
    Sx: np.ndarray | None = None
    Sy: np.ndarray | None = None
    delayed: dict | None = None


@dataclass(frozen=True)
class Metrics:
    """RMS and peak of ‖ẑ − z‖ over the steady window, settling time (to SETTLING_FRACTION of
    ‖e(0)‖, for good), the transient peak max ‖ẑ − z‖/‖e(0)‖ over the whole run, and whether
    the run diverged (:func:`metrics`; then the rest are inf)."""

    rms: float
    peak: float
    settling: float
    overshoot: float
    diverged: bool = False


@dataclass
class Comparison:
    """The result of :func:`compare`.

    Attributes
    ----------
    kind : str
    candidates : list of Candidate
    missing : dict
        Observer name → why it does not exist for this system.
    table : dict
        (observer name, scenario name) → Metrics.
    runs : dict
        (observer name, scenario name) → (t, ‖ẑ − z‖(t)) for the figures.
    setup : Setup
    noise_std : float
    """

    kind: str
    candidates: list
    missing: dict
    table: dict
    runs: dict
    setup: Setup
    noise_std: float = 0.0
    observers: tuple = field(default=("SMFO", "functional Luenberger", "full order"))

    def best(self, scenario: str, key: str = "rms") -> str | None:
        """The observer with the smallest ``key`` in ``scenario`` (None if every run diverged)."""
        vals = {
            o: getattr(m, key) for (o, s), m in self.table.items() if s == scenario and np.isfinite(getattr(m, key))
        }
        return min(vals, key=vals.get) if vals else None


# ------------------------------------------------------------------ the observers
def without_sliding(spec):
    """The chapter's spec with no sliding part (r̃ = 0, L2 = L), as Darouach's §2.2.3 is Chapter 4's.

    Parameters
    ----------
    spec : Spec

    Returns
    -------
    Spec
        An instance of a subclass with ``sliding = False``.
    """
    cls = type(
        f"{type(spec).__name__}WithoutSliding",
        (type(spec),),
        {"sliding": False, "title": f"{spec.title} without sliding part"},
    )
    return cls()


def baseline_poles(smfo_n22, count: int, fixed=()) -> list[complex]:
    """The spectrum a baseline is given: its fixed modes, then −ρ·(1, 1.5, 2, …) with ρ the decay
    rate of the SMFO's slowest N22 mode, so that no baseline is slower than the SMFO.

    Parameters
    ----------
    smfo_n22 : sequence of complex
        The SMFO's N22 eigenvalues.
    count : int
        The size of the baseline's observer matrix.
    fixed : sequence of complex
        Modes no injection moves (kept).

    Returns
    -------
    list of complex
    """
    rho = min((-complex(z).real for z in smfo_n22), default=1.0)
    rho = rho if rho > 0 else 1.0
    out = [complex(z) for z in fixed]
    j = 0
    while len(out) < count:
        cand = complex(-rho * (1 + j / 2), 0)
        if all(abs(cand - z) > 1e-9 * max(1.0, abs(z)) for z in out):
            out.append(cand)
        j += 1
    return out


def kind_of(system) -> str:
    """The KIND of a system of the suite.

    Parameters
    ----------
    system : object

    Returns
    -------
    str

    Raises
    ------
    InvalidSystem
        Not a system class of :mod:`replication.systems`.
    """
    for k, spec in SPECS.items():
        if spec.system_class is not None and type(system) is spec.system_class:
            return k
    raise InvalidSystem(f"compare: {type(system).__name__} is not a system of the suite")


def _from_design(d, name: str) -> Candidate:
    """A functional design (any chapter) as a Candidate."""
    m, spec = d.matrices, d.spec
    p = m["N"].shape[0]
    Fy = m[spec.feedthrough]
    Ks, sign = m["K_surface"], spec.error_sign
    Jd = m.get("Jd", np.zeros((p, 0)))
    lip = spec.kind == "lipschitz"
    r = d.system.C.shape[0]
    return Candidate(
        name,
        p,
        m["N"],
        m["J"],
        m["H"],
        Jd,
        m["Gamma"],
        sign * Ks,
        sign * (Ks @ Fy - d.G),
        np.eye(p),
        Fy,
        Pf=m["P"] if lip else None,
        Sx=np.vstack([np.zeros((r, p)), np.eye(p)]) if lip else None,
        Sy=np.vstack([np.eye(r), Fy]) if lip else None,
    )


def _from_uio(o, L, lip: bool, name: str) -> Candidate:
    n, r = o.F.shape[0], o.C.shape[0]
    CL = np.vstack([o.C, L])
    return Candidate(
        name,
        n,
        o.F,
        o.K,
        o.T @ o.B,
        np.zeros((n, 0)),
        np.zeros((n, 0)),
        np.zeros((0, n)),
        np.zeros((0, r)),
        L,
        L @ o.H,
        Pf=o.T if lip else None,
        Sx=CL if lip else None,
        Sy=CL @ o.H if lip else None,
    )


def candidates(system, setup: Setup) -> tuple[list, dict]:
    """The three observers for ``system`` (those that exist) and why the others do not.

    Parameters
    ----------
    system : object
    setup : Setup

    Returns
    -------
    (list of Candidate, dict)
    """
    kind = kind_of(system)
    spec = SPECS[kind]
    lip = kind == "lipschitz"
    smfo = core.design(spec, system, sliding_gain=setup.sliding_gain, **({} if lip else {"poles": setup.poles}))
    n22 = smfo.n22_eigenvalues
    out, missing = [_from_design(smfo, "SMFO")], {}
    try:
        flat = without_sliding(spec)
        fl = core.design(flat, system) if lip else _placed(flat, system, n22)
        out.append(_from_design(fl, "functional Luenberger"))
    except (ObserverDoesNotExist, NotCertified, NumericallyUnreliable) as exc:
        missing["functional Luenberger"] = str(exc)
    try:
        out.append(_full_order(system, kind, n22))
    except (ObserverDoesNotExist, NumericallyUnreliable) as exc:
        missing["full order"] = f"{_FULL_ORDER[kind]}: {exc}"
    return out, missing


#: what the full-order baseline is, per KIND (named when it does not exist)
_FULL_ORDER = {
    "neutral": "Luenberger's observer of the delayed plant",
    "unknown-input": "the full-order UIO",
    "darouach": "Luenberger's observer",
    "lipschitz": "Luenberger's observer with the copy of f",
    "descriptor": "the chapter's algebra with L = I (a full-order descriptor observer)",
}


def _placed(spec, system, n22):
    """core.design with baseline_poles (the fixed modes first found by a default design)."""
    probe = core.design(spec, system)
    return core.design(spec, system, poles=baseline_poles(n22, probe.N.shape[0], probe.fixed_modes))


def _full_order(system, kind: str, n22) -> Candidate:
    if kind == "descriptor":
        full = system.with_L(np.eye(system.N))
        d = _placed(without_sliding(SPECS[kind]), full, n22)
        c = _from_design(d, "full order")
        return replace(c, Cz=system.L @ c.Cz, Dz=system.L @ c.Dz)
    if kind == "neutral":
        from .linalg import place_output_injection
        from .simulate.neutral_dde import difference_operator_radius

        s = system
        if np.linalg.matrix_rank(s.E) < s.n:
            raise ObserverDoesNotExist("full order: the delayed-copy observer needs E invertible")
        rho = difference_operator_radius(s.E, s.F)
        if rho >= 1:
            raise ObserverDoesNotExist(
                f"no stable full-order observer without output derivatives: its error obeys a neutral "
                f"equation with the plant's difference operator e(t) - E^-1 F e(t - tau), of spectral radius "
                f"{rho:.4g} >= 1, which output injection of y cannot change (its roots approach Re s = ln({rho:.4g})/tau)"
            )
        EiA, EiC = np.linalg.solve(s.E, s.A), s.C
        pl = place_output_injection(EiA, EiC, baseline_poles(n22, s.n, ()), "E^-1 A - K C")
        K = s.E @ pl.Z
        n, r = s.n, s.r
        return Candidate(
            "full order",
            n,
            np.zeros((n, n)),
            np.zeros((n, r)),
            np.zeros((n, s.B.shape[1])),
            np.zeros((n, 0)),
            np.zeros((n, 0)),
            np.zeros((0, n)),
            np.zeros((0, r)),
            s.L,
            np.zeros((s.p, r)),
            delayed=dict(E=s.E, A=s.A - K @ s.C, Ad=s.Ad, F=s.F, B=np.hstack([s.B, K])),
        )
    D = system.D if kind == "unknown-input" else np.zeros((system.n, 0))
    probe = uio_mod.design(system.A, system.B, system.C, D)
    o = uio_mod.design(system.A, system.B, system.C, D, poles=baseline_poles(n22, system.n, probe.fixed_modes))
    return _from_uio(o, system.L, kind == "lipschitz", "full order")


# ------------------------------------------------------------------ signals
def band_limited_noise(std: float, channels: int, band: float, seed: int):
    """n(ts) → (len(ts), channels): a sum of NOISE_TERMS cosines per channel with seeded
    frequencies uniform in [0, band] and uniform phases, standard deviation ``std``.

    Parameters
    ----------
    std, band : float
    channels : int
    seed : int

    Returns
    -------
    callable
    """
    rng = np.random.default_rng(seed)
    w = rng.uniform(0.0, band, (channels, NOISE_TERMS))
    ph = rng.uniform(0.0, 2 * np.pi, (channels, NOISE_TERMS))
    amp = std * np.sqrt(2.0 / NOISE_TERMS)

    def n(ts):
        ts = np.atleast_1d(np.asarray(ts, dtype=float))
        return amp * np.cos(ts[:, None, None] * w[None] + ph[None]).sum(axis=2)

    return n


def _zero(width: int):
    return lambda ts: np.zeros((np.atleast_1d(ts).size, width))


# ------------------------------------------------------------------ plants
def _plant_matrices(system, kind: str) -> dict:
    m = {k: np.asarray(v, dtype=float) for k, v in system.floats.items()}
    if kind == "lipschitz":
        m["f"], m["f_gain"] = system.f, 1.0
    return m


def _default_perturb(plant: dict, delta: float) -> dict:
    out = dict(plant)
    for k in ("A", "Ad", "F", "Abar"):
        if k in out:
            out[k] = plant[k] * (1 + delta)
    if "f_gain" in out:
        out["f_gain"] = plant["f_gain"] * (1 + delta)
    return out


@dataclass(frozen=True)
class _PlantRun:
    y: object  # ts -> (k, r)
    z: object  # ts -> (k, p)


def _ode(rhs, x0, t_end, breaks, h):
    """Dense solution of x' = rhs(t, x), restarted at the jumps of the inputs.

    Each segment is solved by DOP853 (ODE_RTOL) and then represented by a cubic spline through
    its dense output at SPLINE_PER_STEP points per observer step (error of order (h/4)^4 times
    the fourth derivative, far below the integrator's tolerance for the examples): the
    observers evaluate y(t) thousands of times, and a spline costs a fraction of an
    ``OdeSolution`` call."""
    from scipy.interpolate import CubicSpline

    edges = [0.0] + sorted(b for b in breaks if 0 < b < t_end) + [t_end]
    segs, x = [], np.asarray(x0, dtype=float)
    for a, b in zip(edges[:-1], edges[1:]):
        sol = solve_ivp(rhs, (a, b), x, method="DOP853", rtol=ODE_RTOL, atol=ODE_ATOL, dense_output=True)
        if not sol.success:
            raise RuntimeError(f"plant simulation failed on [{a}, {b}]: {sol.message}")
        nodes = np.linspace(a, b, max(4, int(np.ceil((b - a) / h * SPLINE_PER_STEP)) + 1))
        segs.append((a, b, CubicSpline(nodes, sol.sol(nodes), axis=1)))
        x = sol.y[:, -1]

    def x_many(ts):
        ts = np.atleast_1d(np.asarray(ts, dtype=float))
        out = np.empty((ts.size, x.size))
        for i, (a, b, f) in enumerate(segs):
            sel = (ts >= a) & ((ts < b) | (i == len(segs) - 1))
            if sel.any():
                out[sel] = f(np.clip(ts[sel], a, b)).T
        return out

    return x_many


def _simulate_plant(kind: str, plant: dict, setup: Setup, d) -> _PlantRun:
    u = setup.u
    if kind == "neutral":
        from .simulate.neutral_dde import simulate_neutral

        phi = np.asarray(setup.x0, dtype=float)
        uu = lambda t: np.asarray(u(np.array([t]))[0]) + np.asarray(d(np.array([t]))[0])  # noqa: E731
        sol = simulate_neutral(
            plant["E"],
            plant["A"],
            plant["Ad"],
            plant["F"],
            plant["B"],
            uu,
            lambda t: phi,
            lambda t: np.zeros_like(phi),
            setup.tau,
            setup.t_end,
            **DDE_PIECES,
        )
        return _PlantRun(lambda ts: sol.x_many(ts) @ plant["C"].T, lambda ts: sol.x_many(ts) @ plant["L"].T)
    if kind == "descriptor":
        return _descriptor_plant(plant, setup, d)
    A, B = plant["A"], plant["B"]
    if kind == "unknown-input":
        Dm = plant["D"]
        rhs = lambda t, x: A @ x + B @ u(np.array([t]))[0] + Dm @ d(np.array([t]))[0]  # noqa: E731
    elif kind == "lipschitz":
        CL, f, g = np.vstack([plant["C"], plant["L"]]), plant["f"], plant["f_gain"]
        rhs = lambda t, x: A @ x + g * f(CL @ x) + B @ (u(np.array([t]))[0] + d(np.array([t]))[0])  # noqa: E731
    else:
        rhs = lambda t, x: A @ x + B @ (u(np.array([t]))[0] + d(np.array([t]))[0])  # noqa: E731
    xm = _ode(rhs, setup.x0, setup.t_end, setup.breaks, setup.h)
    return _PlantRun(lambda ts: xm(ts) @ plant["C"].T, lambda ts: xm(ts) @ plant["L"].T)


def _descriptor_plant(plant: dict, setup: Setup, d) -> _PlantRun:
    """E x' = A x + B u with x = V1 ξ1 + V2 d(t) (V1, V2: row and null space of E)."""
    E, A, B = plant["E"], plant["A"], plant["B"]
    n = E.shape[0]
    _, _, Vt = np.linalg.svd(E)
    V1, V2 = Vt[:n].T, Vt[n:].T
    T = np.linalg.inv(E @ V1)
    F1, F2, B1 = T @ A @ V1, T @ A @ V2, T @ B
    rhs = lambda t, x1: F1 @ x1 + F2 @ d(np.array([t]))[0] + B1 @ setup.u(np.array([t]))[0]  # noqa: E731
    xm = _ode(rhs, setup.x0, setup.t_end, setup.breaks, setup.h)
    X = lambda ts: xm(ts) @ V1.T + d(ts) @ V2.T  # noqa: E731
    return _PlantRun(lambda ts: X(ts) @ plant["C"].T, lambda ts: X(ts) @ plant["L"].T)


# ------------------------------------------------------------------ observers in time
def _run_candidate(c: Candidate, plant: _PlantRun, setup: Setup, noise, f=None):
    """(t, ẑ(t)) of one observer on the measured output y + n."""
    ym = lambda ts: plant.y(ts) + noise(ts)  # noqa: E731
    t0 = np.array([0.0])
    z0 = plant.z(t0)[0] + np.asarray(setup.e0, dtype=float)
    if c.delayed is not None:
        return _run_delayed(c, ym, z0, setup)
    xi0 = _initial_state(c, ym(t0)[0], z0)
    if c.Pf is not None:
        return _run_nonlinear(c, ym, xi0, setup, f, getattr(f, "xi_jacobian", None))

    def w_many(ts):
        ts = np.asarray(ts, dtype=float)
        w = ym(ts) @ c.Jy.T + setup.u(ts) @ c.Ju.T
        return w + (ym(ts - setup.tau) @ c.Jyd.T if c.Jyd.shape[1] else 0.0)

    obs = simulate_sliding(
        c.F,
        c.Gamma,
        c.Ks,
        xi0,
        setup.t_end,
        setup.h,
        w=lambda t: w_many([t])[0],
        c=lambda t: c.Ds @ ym(np.array([t]))[0],
        w_many=w_many,
        c_many=lambda ts: ym(ts) @ c.Ds.T,
    )
    return obs.t, obs.x @ c.Cz.T + ym(obs.t) @ c.Dz.T


def _initial_state(c: Candidate, y0, z0) -> np.ndarray:
    """ξ(0) with ẑ(0) = Cz ξ(0) + Dz y(0) = z0 (minimum norm for a full-order observer)."""
    return np.linalg.lstsq(c.Cz, z0 - c.Dz @ y0, rcond=None)[0]


def _run_nonlinear(c: Candidate, ym, xi0, setup: Setup, f, f_jac=None):
    def rhs(t, x):
        tt = np.array([t])
        y = ym(tt)[0]
        return c.F @ x + c.Jy @ y + c.Ju @ setup.u(tt)[0] + c.Pf @ f(c.Sx @ x + c.Sy @ y)

    def jac(t, x):
        return c.F + c.Pf @ f_jac(c.Sx @ x + c.Sy @ ym(np.array([t]))[0]) @ c.Sx

    r = simulate_nonlinear_sliding(
        rhs,
        c.Gamma,
        c.Ks,
        xi0,
        setup.t_end,
        c=lambda t: c.Ds @ ym(np.array([t]))[0],
        jac=None if f_jac is None else jac,
        time_dependent=True,
        h=setup.h,
    )
    return r.t, r.x @ c.Cz.T + ym(r.t) @ c.Dz.T


def _run_delayed(c: Candidate, ym, z0, setup: Setup):
    from .simulate.neutral_dde import simulate_neutral

    dl = c.delayed
    phi_hat = (
        np.asarray(setup.x0, dtype=float)
        + np.linalg.lstsq(c.Cz, z0 - c.Cz @ np.asarray(setup.x0, dtype=float), rcond=None)[0]
    )
    uu = lambda t: np.concatenate([setup.u(np.array([t]))[0], ym(np.array([t]))[0]])  # noqa: E731
    sol = simulate_neutral(
        dl["E"],
        dl["A"],
        dl["Ad"],
        dl["F"],
        dl["B"],
        uu,
        lambda t: phi_hat,
        lambda t: np.zeros_like(phi_hat),
        setup.tau,
        setup.t_end,
        **DDE_PIECES,
    )
    t = np.linspace(0.0, setup.t_end, int(round(setup.t_end / setup.h)) + 1)
    return t, sol.x_many(t) @ c.Cz.T


# ------------------------------------------------------------------ metrics
def metrics(t, err, e0_norm: float, window: float) -> Metrics:
    """RMS and peak of ‖e‖ on [window, t_end], settling time to SETTLING_FRACTION·‖e(0)‖,
    transient peak max ‖e‖/‖e(0)‖; diverged when ‖e(t_end)‖ exceeds PERF_DIVERGED times both ‖e(0)‖
    and the largest ‖e‖ of the first half of the run.

    Parameters
    ----------
    t : (k,) ndarray
    err : (k,) ndarray
        ‖ẑ − z‖ at t.
    e0_norm : float
    window : float

    Returns
    -------
    Metrics
    """
    first = err[t <= t[-1] / 2]
    if not np.all(np.isfinite(err)) or err[-1] > PERF_DIVERGED * max(e0_norm, float(np.max(first))):
        return Metrics(float("inf"), float("inf"), float("inf"), float("inf"), True)
    w = t >= window
    tw, ew = t[w], err[w]
    rms = float(np.sqrt(np.trapezoid(ew**2, tw) / (tw[-1] - tw[0]))) if tw.size > 1 else float(ew[-1])
    above = np.flatnonzero(err > SETTLING_FRACTION * e0_norm)
    settle = 0.0 if above.size == 0 else (float(t[above[-1] + 1]) if above[-1] + 1 < t.size else float("inf"))
    return Metrics(rms, float(np.max(ew)), settle, float(np.max(err) / e0_norm) if e0_norm > 0 else float("inf"))


# ------------------------------------------------------------------ the comparison
def compare(system, setup: Setup, *, scenarios=SCENARIOS) -> Comparison:
    """Run the evaluation of the module docstring on ``system``.

    Parameters
    ----------
    system : object
        A NeutralSystem, UnknownInputSystem, LinearSystem, LipschitzSystem or DescriptorSystem
        of :mod:`replication.systems`: the observers' model (and, unperturbed, the plant).  A LipschitzSystem needs its ``f``.
    setup : Setup
    scenarios : sequence of Scenario, optional

    Returns
    -------
    Comparison

    Raises
    ------
    InvalidSystem
        A system of no known KIND, a Lipschitz system without f, or a discrete-time system
        (the evaluation simulates continuous plants and observers).
    ObserverDoesNotExist
        The SMFO itself does not exist (the baselines may be missing: see ``missing``).
    """
    if getattr(system, "dt", None) is not None:
        raise InvalidSystem(
            "compare: the evaluation simulates continuous time; give the continuous system (a "
            "discrete design of its ZOH model is compared in replication.simulate.sampled_data)"
        )
    kind = kind_of(system)
    if kind == "lipschitz" and system.f is None:
        raise InvalidSystem("compare: a LipschitzSystem needs its nonlinearity f to be simulated")
    cands, missing = candidates(system, setup)
    base = _plant_matrices(system, kind)
    perturb = setup.perturb or _default_perturb
    table, runs = {}, {}
    e0n = float(np.linalg.norm(setup.e0))
    r = system.C.shape[0]
    q = _disturbance_width(system, kind)
    plants = {}
    for sc in scenarios:
        key = (sc.disturbance, sc.parameter)  # noise does not change the plant: its run is shared
        if key not in plants:
            plant = perturb(base, sc.parameter) if sc.parameter else base
            plants[key] = _simulate_plant(kind, plant, setup, setup.disturbance if sc.disturbance else _zero(q))
        pr = plants[key]
        noise = band_limited_noise(setup.noise_std, r, setup.noise_band, setup.seed) if sc.noise else _zero(r)
        f = _observer_nonlinearity(system) if kind == "lipschitz" else None
        for c in cands:
            t, zhat = _run_candidate(c, pr, setup, noise, f)
            err = np.linalg.norm(zhat - pr.z(t), axis=1)
            table[(c.name, sc.name)] = metrics(t, err, e0n, setup.window)
            runs[(c.name, sc.name)] = (t, err)
    return Comparison(kind, cands, missing, table, runs, setup, setup.noise_std)


def _disturbance_width(system, kind: str) -> int:
    if kind == "unknown-input":
        return system.D.shape[1]
    if kind == "descriptor":
        return system.N - system.E.shape[0]
    return system.B.shape[1]


def _observer_nonlinearity(system):
    """The observers' f, a function of ξ = [y; z] (Condition B) with the model's gain (and its
    Jacobian ``xi_jacobian`` when the system's f has one)."""
    return system.f
