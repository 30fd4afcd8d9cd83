"""Chapter 2, the classical baselines: Luenberger (§2.2.1, (2.2)–(2.7)), the reduced-order
observer (§2.2.5, (2.46)–(2.55)) and Utkin's sliding-mode observer (§2.3.3, (2.60)–(2.74)).

:func:`ch2_baseline_recomputed` returns a recomputed value for every baseline claim of
``claims/ch2.toml``; the Chapter 2 example (Darouach, §2.2.3) merges it with its own.
Derivation steps are decided by the sympy checks of :mod:`._baseline_derivations`;
theorems by seeded campaigns on random integer systems (decided in exact arithmetic
where the data are integers); the sliding-mode statements by the implicit
(Filippov-consistent) integrator.
"""

from __future__ import annotations

import numpy as np
import scipy.integrate
import scipy.linalg

from .. import linalg
from ..claims import Recomputed
from ..errors import ObserverDoesNotExist
from ..formatting import fmt_modes, fmt_num
from ..observers import luenberger, reduced_order, utkin
from ..tolerances import (
    MIN_ORDER,
    ODE_RTOL,
    POLE_RTOL,
    REFERENCE_ATOL,
    ROUNDING_FLOOR,
    SAME_VALUE_TOL,
    SIM_AGREE,
    SLIDING_ZERO,
    VEQ_SLACK,
)
from . import _baseline_derivations as der
from ._common import Assumption, campaign_line

__all__ = [
    "MIN_ORDER",
    "ASSUMPTIONS",
    "random_plant",
    "random_poles",
    "exact_observable",
    "observability_index",
    "derivation_claim",
    "placement_campaign",
    "lemma_campaign",
    "index_campaign",
    "reduced_order_run",
    "utkin_check",
    "utkin_campaign",
    "utkin_observer_vs_error",
    "ch2_baseline_recomputed",
    "ch2_baseline_findings",
]


#: seed and sizes of the campaigns (deterministic report)
CAMPAIGN_SEED = 2008
LEMMA_COUNT, PLACEMENT_COUNT, INDEX_COUNT, UTKIN_COUNT = 300, 80, 200, 12
# A11 + L1 A21 and the independently designed reduced-order F agree to SAME_VALUE_TOL (both come from
# the same placement, so only rounding separates them); MIN_ORDER, ROUNDING_FLOOR, VEQ_SLACK, SIM_AGREE:
# replication.tolerances, with their reasons
UTKIN_T_END, UTKIN_H = 5.0, 1e-3

ASSUMPTIONS = [
    Assumption(
        "ch2.campaigns",
        f"Seeded campaigns (seed {CAMPAIGN_SEED}) on random integer systems with entries in "
        "[-2, 2] and about half of them zero: n = 2..5, outputs 1..n-1.",
        "Zero entries are frequent so that observability fails often enough to test both directions of each "
        "statement; integer data let the ranks be decided exactly as well.",
    ),
    Assumption(
        "ch2.utkin_gain",
        f"Utkin campaign: {UTKIN_COUNT} random observable systems (n = 2..4, l = 1..2), "
        "poles of A11 + L1 A21 drawn in [-3, -0.5], initial mismatch of unit norm, "
        "M = 5 (1 + ||A||)(1 + ||L1||), horizon 5 s, step 1 ms.",
        "The thesis gives no system, gain or initial condition; M follows a fixed rule (no per-system tuning), "
        "and whether it satisfies the reaching condition M > |A21 xbar1 + A22 ybar| along each run is measured, "
        "not assumed.",
    ),
]


# ------------------------------------------------------------------ random systems
def random_plant(rng, n: int, p: int, q: int = 1, zero_p: float = 0.5):
    """A random integer plant (A, B, C) with C of full row rank p (entries in [−2, 2]).

    Parameters
    ----------
    rng : numpy.random.Generator
    n, p, q : int
        States, outputs, inputs.
    zero_p : float
        Probability that an entry is zero.

    Returns
    -------
    A, B, C : ndarray
    """

    def ints(shape):
        a = rng.integers(-2, 3, size=shape).astype(float)
        a[rng.random(shape) < zero_p] = 0.0
        return a

    while True:
        C = ints((p, n))
        if linalg.exact_rank(C) == p:
            return ints((n, n)), ints((n, q)), C


def random_poles(rng, k: int) -> list[complex]:
    """k distinct stable poles with real parts in [−3, −0.5] (some complex pairs).

    Parameters
    ----------
    rng : numpy.random.Generator
    k : int

    Returns
    -------
    list of complex
    """
    while True:
        out: list[complex] = []
        while len(out) < k:
            re = -float(rng.uniform(0.5, 3.0))
            if k - len(out) >= 2 and rng.random() < 0.4:
                im = float(rng.uniform(0.3, 2.0))
                out += [complex(re, im), complex(re, -im)]
            else:
                out.append(complex(re, 0.0))
        if min((abs(a - b) for i, a in enumerate(out) for b in out[i + 1 :]), default=1.0) > 0.3:
            return out


def exact_observable(A, C) -> tuple[int, int]:
    """(exact rank of the observability matrix, n) for integer data.

    Parameters
    ----------
    A : (n, n) ndarray of integers
    C : (p, n) ndarray of integers

    Returns
    -------
    tuple of int
    """
    return linalg.exact_rank(luenberger.observability_matrix(A, C)), A.shape[0]


def observability_index(A, C) -> int:
    """Least v with rank [C; CA; …; CA^(v−1)] = n (corrected (2.7)), exactly.

    Parameters
    ----------
    A : (n, n) ndarray of integers
    C : (p, n) ndarray of integers

    Returns
    -------
    int
        The observability index, or n + 1 if (C, A) is not observable.
    """
    n = A.shape[0]
    O = luenberger.observability_matrix(A, C)
    p = C.shape[0]
    for v in range(1, n + 1):
        if linalg.exact_rank(O[: v * p]) == n:
            return v
    return n + 1


# ------------------------------------------------------------------ derivations
def derivation_claim(d: der.Derivation, depends_on=()) -> Recomputed:
    """A derivation step as a claim: value = holds as printed; the note carries the
    erratum kind and the correction.

    Parameters
    ----------
    d : Derivation
    depends_on : tuple of str
        Assumption ids.

    Returns
    -------
    replication.claims.Recomputed
    """
    if d.holds_as_printed:
        return Recomputed(True, display="holds as printed: " + d.checked, depends_on=tuple(depends_on))
    why = d.counterexample.rstrip(".") + "." if d.counterexample else None
    fixed = bool(d.corrected_holds)
    # holds after correction: value True with the correction (-> ERRATUM "holds only after
    # correction"); a correction that does not verify either keeps the counterexample
    return Recomputed(
        fixed,
        display=f"does not hold as printed; {'holds' if fixed else 'FAILS'} as corrected: " + d.checked,
        correction=d.correction,
        counterexample=None if fixed else why,
        note=why if fixed else None,
        depends_on=tuple(depends_on),
    )


# ------------------------------------------------------------------ campaigns
def _fixed_modes_stay(A, C, rng) -> bool:
    """The unobservable modes of (C, A) are eigenvalues of A − K C for random K."""
    Vo, Vu, _ = linalg.observability_split(A, C)
    if Vu.shape[1] == 0:
        return True
    fixed = np.linalg.eigvals(Vu.T @ A @ Vu)
    for _ in range(3):
        K = rng.integers(-3, 4, size=(A.shape[0], C.shape[0])).astype(float)
        eig = np.linalg.eigvals(A - K @ C)
        if any(np.min(np.abs(eig - f)) > 1e-6 * max(1.0, np.linalg.norm(A, 2)) for f in fixed):
            return False
    return True


def placement_campaign(rng, count: int, make_pair) -> dict:
    """Arbitrary assignability: observable pairs get any requested spectrum (designed),
    unobservable ones keep their unobservable modes for every gain (converse).

    ``make_pair(rng)`` returns (design_fn(poles), A_pair, C_pair): the pair (C_pair, A_pair)
    whose output injection the design places.

    Parameters
    ----------
    rng : numpy.random.Generator
        The campaign's seeded generator.
    count : int
        Systems to draw.
    make_pair : callable
        As above.

    Returns
    -------
    dict
        ``tally`` (systems per outcome) and ``bad`` (the counterexamples).
    """
    tally = {"observable, placed": 0, "unobservable, modes fixed": 0}
    bad = []
    while sum(tally.values()) + len(bad) < count:
        design_fn, Ap, Cp = make_pair(rng)
        r, k = exact_observable(Ap, Cp)
        if r == k:
            req = random_poles(rng, k)
            try:
                obs = design_fn(req)
                ok = luenberger._spectrum_distance(obs.achieved_poles, req) <= POLE_RTOL
            except ObserverDoesNotExist:
                ok = False
            (
                bad.append((Ap, Cp, "observable pair not placed"))
                if not ok
                else tally.__setitem__("observable, placed", tally["observable, placed"] + 1)
            )
        else:
            ok = _fixed_modes_stay(Ap, Cp, rng)
            (
                bad.append((Ap, Cp, "an unobservable mode moved"))
                if not ok
                else tally.__setitem__("unobservable, modes fixed", tally["unobservable, modes fixed"] + 1)
            )
    return dict(tally=tally, bad=bad)


def _luenberger_pair(rng):
    n = int(rng.integers(2, 5))
    A, B, C = random_plant(rng, n, 1)
    return (lambda poles: luenberger.design(A, C, B=B, poles=poles)), A, C


def _reduced_pair(rng):
    n = int(rng.integers(2, 6))
    m = int(rng.integers(1, n))
    A, B, _ = random_plant(rng, n, m)
    C = np.hstack([np.eye(m), np.zeros((m, n - m))])
    return (lambda poles: reduced_order.design(A, B, C, poles=poles)), A[m:, m:], A[:m, m:]


def lemma_campaign(rng, count: int = LEMMA_COUNT) -> dict:
    """(C, A) observable ⇒ (A12, A22) observable for C = [I_m 0] (the lemma after (2.55)),
    and the converse, decided exactly (integer data) and in floating point.

    Parameters
    ----------
    rng : numpy.random.Generator
        The campaign's seeded generator.
    count : int
        Systems to draw.

    Returns
    -------
    dict
        ``tally``, the counterexamples to the lemma and to its converse, and how often the
        floating-point decision disagreed with the exact one.
    """
    tally = {"both observable": 0, "both unobservable": 0}
    lemma_bad, converse_bad, float_disagree = [], [], 0
    for _ in range(count):
        n = int(rng.integers(2, 6))
        m = int(rng.integers(1, n))
        A, _, _ = random_plant(rng, n, m)
        C = np.hstack([np.eye(m), np.zeros((m, n - m))])
        full = exact_observable(A, C)[0] == n
        pair = exact_observable(A[m:, m:], A[:m, m:])[0] == n - m
        flo = (luenberger.observability(A, C).rank == n, luenberger.observability(A[m:, m:], A[:m, m:]).rank == n - m)
        float_disagree += flo != (full, pair)
        if full and not pair:
            lemma_bad.append(A)
        elif pair and not full:
            converse_bad.append(A)
        else:
            tally["both observable" if full else "both unobservable"] += 1
    return dict(tally=tally, lemma_bad=lemma_bad, converse_bad=converse_bad, float_disagree=float_disagree)


def index_campaign(rng, count: int = INDEX_COUNT) -> dict:
    """v − 1 ≤ n − p for every observable (C, A) with p = rank C outputs (§2.2.2).

    Parameters
    ----------
    rng : numpy.random.Generator
        The campaign's seeded generator.
    count : int
        Observable systems to check.

    Returns
    -------
    dict
        ``count``, the ``worst`` v − 1 − (n − p), how often it is ``equal`` to 0, and the ``bad`` systems.
    """
    worst, equal, bad, seen = -np.inf, 0, [], 0
    while seen < count:
        n = int(rng.integers(2, 6))
        p = int(rng.integers(1, n))
        A, _, C = random_plant(rng, n, p)
        if exact_observable(A, C)[0] < n:
            continue
        seen += 1
        v = observability_index(A, C)
        gap = (v - 1) - (n - p)
        worst, equal = max(worst, gap), equal + (gap == 0)
        if gap > 0:
            bad.append((A, C))
    return dict(count=seen, worst=int(worst), equal=equal, bad=bad)


# ------------------------------------------------------------------ reduced-order simulation
def reduced_order_run(rng) -> dict:
    """Plant + reduced-order observer (2.53) on a random observable plant (n = 4, m = 2):
    e(t) against exp(F t) e(0) (2.55c).

    Parameters
    ----------
    rng : numpy.random.Generator
        The campaign's seeded generator.

    Returns
    -------
    dict
        ``dev`` (max |e(t) − exp(F t) e(0)|), ‖e(0)‖, ‖e(t_end)‖ and the achieved poles.
    """
    while True:
        A, B, _ = random_plant(rng, 4, 2, zero_p=0.3)
        C = np.hstack([np.eye(2), np.zeros((2, 2))])
        if exact_observable(A, C)[0] == 4:
            break
    obs = reduced_order.design(A, B, C, poles=[-1.0, -2.0])
    t = np.linspace(0.0, 5.0, 501)
    run = reduced_order.simulate(obs, A, B, [1.0, -1.0, 0.5, 2.0], [0.0, 0.0], t, np.sin(t)[:, None])
    pred = luenberger.linear_flow(obs.F, t, run.e[0])
    return dict(
        dev=float(np.max(np.abs(run.e - pred))),
        e0=float(np.linalg.norm(run.e[0])),
        eT=float(np.linalg.norm(run.e[-1])),
        poles=obs.achieved_poles,
    )


# ------------------------------------------------------------------ Utkin
def _utkin_random(rng):
    """A random observable system and its Utkin observer (assumption ch2.utkin_gain)."""
    while True:
        n = int(rng.integers(2, 5))
        l = int(rng.integers(1, min(2, n - 1) + 1))
        A, B, C = random_plant(rng, n, l, zero_p=0.4)
        if exact_observable(A, C)[0] == n:
            break
    poles = random_poles(rng, n - l)
    probe = utkin.design(A, B, C, M=1.0, poles=poles)
    M = 5.0 * (1 + np.linalg.norm(A, 2)) * (1 + np.linalg.norm(probe.L1, 2))
    e0 = rng.standard_normal(n)
    return utkin.design(A, B, C, M=M, poles=poles), e0 / np.linalg.norm(e0)


def _sliding_run(obs: utkin.UtkinObserver, X0, t_end: float, h: float) -> dict:
    """One run of (2.70)–(2.72) at step h and what it shows (see :func:`utkin_check`)."""
    k = obs.A11.shape[0]
    sim = utkin.simulate_error(obs, X0[:k], X0[k:], t_end, h)
    ts = max(sim.reaching_times)
    reached = bool(np.isfinite(ts) and ts < t_end)
    drift = sim.x[:, :k] @ obs.A21.T + sim.x[:, k:] @ obs.A22.T
    # the reaching condition behind "M takes a high but finite value": M > |A21 xbar1 + A22 ybar|, along the run
    out = dict(ts=ts, reached=reached, sim=sim, condition=bool(np.all(np.abs(drift) < obs.M)))
    if not reached:
        return out
    after = sim.t > ts
    out["ybar_after"] = float(np.max(np.abs(sim.s[after])))
    # With l > 1, at the arrival of the last surface inside a step the integrator holds the
    # selection of the components already sliding over the partial step, so they leave their
    # surface by O(h) there (ybar_event) and return at the next grid point.  The sliding
    # motion is compared from two steps after t_s on, past that transient.
    out["ybar_event"] = float(np.max(np.abs(sim.s[sim.t == ts])))
    on = sim.t >= ts + 2 * h
    S, x1 = obs.sliding_matrix, sim.x[on][:, :k]
    pred = luenberger.linear_flow(S, sim.t[on], x1[0])
    out["reduction_dev"] = float(np.max(np.abs(x1 - pred)) / max(np.max(np.abs(x1)), 1e-300))
    late = sim.t > ts + 2 * h
    rate = float(np.max(np.abs(sim.x[late][:, :k] @ (obs.A21 @ S).T))) if late.any() else 0.0
    out["veq_dev"] = float(
        np.max(np.abs(obs.M * sim.sigma[late] - obs.equivalent_control(sim.x[late][:, :k])), initial=0.0)
    )
    out["veq_bound"] = VEQ_SLACK * 0.5 * h * rate + 1e-12 * obs.M
    Ti = np.linalg.inv(obs.T)  # the plant in its original coordinates, for an independent design
    ro = reduced_order.design(Ti @ obs.Abar @ obs.T, None, obs.K @ obs.T, poles=list(obs.achieved_poles))
    ero = luenberger.linear_flow(ro.F, sim.t[on], -x1[0])
    out["ro_F_dev"] = float(np.max(np.abs(ro.F - S)) / max(1.0, np.linalg.norm(S, 2)))
    out["ro_traj_dev"] = float(np.max(np.abs(-x1 - ero)) / max(np.max(np.abs(x1)), 1e-300))
    return out


def utkin_check(obs: utkin.UtkinObserver, X0, t_end=UTKIN_T_END, h=UTKIN_H) -> dict:
    """Simulate (2.70)–(2.72) at steps h and h/2 and measure: reaching, ȳ ≡ 0 after, the
    reaching condition, x̄1 against (2.74) and its convergence order in h (the implicit
    scheme holds σ constant over a step, so the sliding motion is exact only as h → 0),
    the discrete equivalent control against (2.73), and x̄1 against the reduced-order
    observer of §2.2.5 designed independently for the same poles.

    Parameters
    ----------
    obs : UtkinObserver
        The observer.
    X0 : array_like
        The initial mismatch [x̄1; ȳ].
    t_end : float
        The horizon.
    h : float
        The step (the run is repeated at h/2).

    Returns
    -------
    dict
        The measurements at step h (``reached`` first; if it did not reach, nothing else is
        measured), the deviation at h/2, the convergence ``order`` and whether it ``converges``.
    """
    a = _sliding_run(obs, X0, t_end, h)
    if not a["reached"]:
        return a
    b = _sliding_run(obs, X0, t_end, h / 2)
    a["reduction_dev_half"] = b.get("reduction_dev", float("nan"))
    a["order"] = (
        float(np.log2(a["reduction_dev"] / b["reduction_dev"])) if b.get("reduction_dev", 0) > 0 else float("inf")
    )
    a["converges"] = bool(b.get("reached") and (a["order"] >= MIN_ORDER or b["reduction_dev"] <= ROUNDING_FLOOR))
    return a


def utkin_campaign(rng, count: int = UTKIN_COUNT) -> dict:
    """:func:`utkin_check` on random systems (assumption ch2.utkin_gain).

    Parameters
    ----------
    rng : numpy.random.Generator
        The campaign's seeded generator.
    count : int
        Systems to draw.

    Returns
    -------
    dict
        ``rows``: one :func:`utkin_check` result per system.
    """
    rows = []
    for _ in range(count):
        obs, e0 = _utkin_random(rng)
        r = utkin_check(obs, e0)
        r.pop("sim")
        rows.append(dict(r, n=obs.Abar.shape[0], l=obs.l, M=obs.M))
    return dict(rows=rows)


def utkin_observer_vs_error(rng) -> dict:
    """The observer (2.67)–(2.69) driven by a simulated plant (u = sin t) against the
    mismatch equations (2.70)–(2.72) from the same initial mismatch.

    Parameters
    ----------
    rng : numpy.random.Generator
        The campaign's seeded generator.

    Returns
    -------
    dict
        ``dev`` (max deviation of the observer's mismatch from the mismatch equations, nan when
        the two runs' time grids differ) and both runs' reaching times.
    """
    while True:
        A, B, C = random_plant(rng, 3, 1, zero_p=0.3)
        if exact_observable(A, C)[0] == 3:
            break
    probe = utkin.design(A, B, C, M=1.0, poles=[-1.0, -2.0])
    obs = utkin.design(
        A, B, C, M=5.0 * (1 + np.linalg.norm(A, 2)) * (1 + np.linalg.norm(probe.L1, 2)), poles=[-1.0, -2.0]
    )
    x0, t_end = np.array([1.0, -0.5, 0.25]), 3.0
    plant = scipy.integrate.solve_ivp(
        lambda t, x: A @ x + B[:, 0] * np.sin(t),
        (0, t_end),
        x0,
        method="DOP853",
        rtol=ODE_RTOL,
        atol=REFERENCE_ATOL,
        dense_output=True,
    )
    xbar_plant = lambda ts: (obs.T @ plant.sol(ts)).T  # [x1; y] of the plant
    X0 = xbar_plant(np.array([0.0]))[0] + np.array([0.3, -0.2, 0.1])  # observer starts off by a fixed mismatch
    k = obs.A11.shape[0]
    run = utkin.simulate_observer(
        obs,
        lambda t: C @ plant.sol(t),
        lambda t: np.array([np.sin(t)]),
        X0[:k],
        X0[k:],
        t_end,
        1e-3,
        y_many=lambda ts: plant.sol(ts).T @ C.T,
        u_many=lambda ts: np.sin(ts)[:, None],
    )
    err = utkin.simulate_error(obs, [0.3, -0.2], [0.1], t_end, 1e-3)
    mism = run.x - xbar_plant(run.t)
    n_common = min(len(run.t), len(err.t))
    same_grid = np.allclose(run.t[:n_common], err.t[:n_common], rtol=0, atol=1e-9)
    dev = float(np.max(np.abs(mism[:n_common] - err.x[:n_common]))) if same_grid else float("nan")
    return dict(dev=dev, ts_obs=run.reaching_times[0], ts_err=err.reaching_times[0])


# ------------------------------------------------------------------ the claims
def _theorem(ok: bool, display: str, counterexample=None, note=None, depends_on=("ch2.campaigns",)) -> Recomputed:
    return Recomputed(bool(ok), display=display, counterexample=counterexample, note=note, depends_on=depends_on)


def _fmt(M) -> str:
    from ..formatting import fmt_matrix

    return fmt_matrix(M)


def _luenberger_claims(rng) -> dict:
    camp = placement_campaign(rng, PLACEMENT_COUNT, _luenberger_pair)
    b = camp["bad"]
    idx = index_campaign(rng, INDEX_COUNT)
    return {
        "ch2.luenberger_2_5": derivation_claim(der.luenberger_2_5()),
        "ch2.luenberger_2_6": derivation_claim(der.luenberger_2_6()),
        "ch2.luenberger_arbitrary_poles": _theorem(
            not b,
            f"single-output (a', A), n = 2..4: {campaign_line(camp['tally'])}",
            counterexample=f"A = {_fmt(b[0][0])}, a' = {_fmt(b[0][1])} ({b[0][2]})" if b else None,
            note="Holds for observable (a', A) (the text leaves the hypothesis implicit); for unobservable pairs the "
            "unobservable modes are eigenvalues of A - b a' for every b (checked for 3 random b each).",
        ),
        "ch2.obs_matrix_2_7": derivation_claim(der.obs_matrix_2_7()),
        "ch2.obs_index_bound": _theorem(
            not idx["bad"],
            f"v - 1 <= n - p on all {idx['count']} observable random systems (p = rank C outputs; "
            f"max (v - 1) - (n - p) = {idx['worst']}, equality in {idx['equal']})",
            counterexample=f"A = {_fmt(idx['bad'][0][0])}, C = {_fmt(idx['bad'][0][1])}" if idx["bad"] else None,
            note="Read with m = number of outputs, as in the order n - m of the reduced-order observer it is compared "
            "with (§2.2.5). With the notation of (2.8)-(2.9) that follows (u in R^m, y in R^p) it must read "
            "v - 1 <= n - p: the chain A = [0 1 0; 0 0 1; 0 0 0], C = [1 0 0] with m = 2 inputs has "
            "v - 1 = 2 > n - m = 1.",
        ),
    }


def _reduced_claims(rng) -> dict:
    out = {
        f"ch2.{name}": derivation_claim(getattr(der, name)())
        for name in (
            "ro_2_46_text",
            "ro_2_47",
            "ro_2_48",
            "ro_2_49",
            "ro_2_50",
            "ro_2_51",
            "ro_2_52",
            "ro_2_53",
            "ro_2_54",
        )
    }
    d55, run = der.ro_2_55(), reduced_order_run(rng)
    out["ch2.ro_2_55"] = Recomputed(
        d55.holds_as_printed and run["dev"] < SIM_AGREE,
        display=f"holds as printed: {d55.checked} Simulation (n = 4, m = 2, u = sin t, eig F = "
        f"{fmt_modes(run['poles'])}): max |e(t) - exp(F t) e(0)| = {run['dev']:.1e} over 5 s "
        f"(||e(0)|| = {fmt_num(run['e0'], 3)}, ||e(5)|| = {run['eT']:.1e}).",
        depends_on=("ch2.campaigns",),
    )
    lem = lemma_campaign(rng, LEMMA_COUNT)
    out["ch2.ro_lemma"] = _theorem(
        not lem["lemma_bad"],
        f"{LEMMA_COUNT} random (A, C = [I_m 0]), exact ranks: {campaign_line(lem['tally'])}; "
        f"lemma violations {len(lem['lemma_bad'])}, converse violations {len(lem['converse_bad'])}; "
        f"float and exact decisions disagree in {lem['float_disagree']}",
        counterexample=f"A = {_fmt(lem['lemma_bad'][0])}" if lem["lemma_bad"] else None,
        note="The converse also holds (no violation): with C = [I 0], [sI - A; C] v = 0 iff v = (0, w) with "
        "(sI - A22) w = 0 and A12 w = 0, so the unobservable modes of (C, A) and (A12, A22) coincide.",
    )
    camp = placement_campaign(rng, PLACEMENT_COUNT, _reduced_pair)
    b = camp["bad"]
    out["ch2.ro_arbitrary_placement"] = _theorem(
        not b,
        f"(A12, A22) from random plants with C = [I_m 0], n = 2..5: {campaign_line(camp['tally'])}",
        counterexample=f"A22 = {_fmt(b[0][0])}, A12 = {_fmt(b[0][1])} ({b[0][2]})" if b else None,
        note="Observability of (A12, A22) is what lets eig(A22 - L A12) be placed arbitrarily; for e -> 0 alone, "
        "detectability suffices (A12 = 0, A22 = -1: not observable, yet F = -1 for every L).",
    )
    return out


def _utkin_claims(rng) -> dict:
    out = {
        f"ch2.{name}": derivation_claim(getattr(der, name)())
        for name in ("utkin_2_60", "utkin_2_62", "utkin_2_64", "utkin_2_65_66", "utkin_2_67_68")
    }
    d, sim = der.utkin_2_70_72(), utkin_observer_vs_error(rng)
    out["ch2.utkin_2_70_72"] = Recomputed(
        d.holds_as_printed and sim["dev"] < SIM_AGREE,
        display=f"holds as printed (in output coordinates): {d.checked} Simulation (n = 3, l = 1, u = sin t): the "
        f"observer (2.67)-(2.69) on the plant minus the plant gives the solution of (2.70)-(2.72) from the same "
        f"mismatch to {sim['dev']:.1e}; reaching at t = {fmt_num(sim['ts_obs'])} s vs {fmt_num(sim['ts_err'])} s.",
        depends_on=("ch2.campaigns",),
    )
    rows = utkin_campaign(rng, UTKIN_COUNT)["rows"]
    met = [r for r in rows if r["condition"]]
    failed = [r for r in met if not r["reached"] or r["ybar_after"] > SLIDING_ZERO]
    ok_rows = [r for r in met if r not in failed]
    worst = lambda key: max((r[key] for r in ok_rows), default=float("nan"))
    desc = (
        f"{len(met)} of {len(rows)} random systems met the reaching condition M > |A21 xbar1 + A22 ybar| along "
        f"the run; {len(ok_rows)} of them reached ybar = 0 (t_s in [{fmt_num(min((r['ts'] for r in ok_rows), default=np.nan), 3)}, "
        f"{fmt_num(max((r['ts'] for r in ok_rows), default=np.nan), 3)}] s) and stayed (max |ybar| after t_s "
        f"{worst('ybar_after'):.1e}); the coefficient of v in (2.71) is -I. Integrator note: at the arrival "
        f"instant of the last surface (l = 2) an already-sliding component is off its surface by up to "
        f"{worst('ybar_event'):.1e} (held selection over the partial step), back to 0 at the next grid point"
    )
    out["ch2.utkin_sliding_condition"] = Recomputed(
        bool(ok_rows) and not failed,
        display=desc,
        depends_on=("ch2.utkin_gain",),
        counterexample=f"n = {failed[0]['n']}, l = {failed[0]['l']}, M = {fmt_num(failed[0]['M'])}" if failed else None,
    )
    d73 = der.utkin_2_73()
    veq_ok = all(r["veq_dev"] <= r["veq_bound"] for r in ok_rows)
    out["ch2.utkin_2_73"] = Recomputed(
        d73.holds_as_printed and veq_ok,
        display=f"holds as printed: {d73.checked} Simulation: |M sigma_k - A21 xbar1(t_k)| <= "
        f"{VEQ_SLACK:g} (h/2) max|A21 (A11 + L1 A21) xbar1| on every run "
        f"(largest ratio {max(r['veq_dev'] / r['veq_bound'] for r in ok_rows):.2f}).",
        depends_on=("ch2.utkin_gain",),
    )
    d74 = der.utkin_2_74()
    orders = [r["order"] for r in ok_rows]
    out["ch2.utkin_2_74"] = Recomputed(
        d74.holds_as_printed and bool(ok_rows) and all(r["converges"] for r in ok_rows),
        display=f"holds as printed: {d74.checked} Simulation, from t0 = t_s + 2h on: max |xbar1(t) - exp((A11 + L1 A21)"
        f"(t - t0)) xbar1(t0)| / max|xbar1| = {worst('reduction_dev'):.1e} at h = {UTKIN_H:g} s (worst of "
        f"{len(ok_rows)} runs), and it shrinks with h at observed order {min(orders):.2f} to {max(orders):.2f} "
        f"(h -> h/2): the discrete sliding motion converges to (2.74).",
        depends_on=("ch2.utkin_gain",),
    )
    out["ch2.utkin_equiv_reduced"] = Recomputed(
        bool(ok_rows) and worst("ro_F_dev") <= SAME_VALUE_TOL and all(r["converges"] for r in ok_rows),
        display=f"A11 + L1 A21 equals F = A22 - L A12 of the reduced-order observer designed independently (from the "
        f"original coordinates) for the same poles, to {worst('ro_F_dev'):.1e} relative; §2.2.5's blocks are the "
        f"Utkin blocks renamed and L = -L1. In sliding, -xbar1(t) follows that observer's error from the same "
        f"start to {worst('ro_traj_dev'):.1e} (relative, the O(h^2) of the integrator).",
        depends_on=("ch2.utkin_gain",),
    )
    out["ch2.utkin_kalman"] = Recomputed(
        None,
        note=(
            "Needs a noise model (process and measurement covariances) and a rule for extracting v_eq from the switching "
            "signal (a low-pass filter), none of which the thesis gives; the statement cites [33] without conditions."
        ),
    )
    return out


def ch2_baseline_recomputed() -> dict[str, Recomputed]:
    """Recomputed values for every baseline claim of ``claims/ch2.toml`` (Luenberger,
    observability index, reduced-order observer, Utkin observer).

    Returns
    -------
    dict of str to replication.claims.Recomputed
    """
    rng = np.random.default_rng(CAMPAIGN_SEED)
    out = {}
    out.update(_luenberger_claims(rng))
    out.update(_reduced_claims(rng))
    out.update(_utkin_claims(rng))
    return out


def ch2_baseline_findings() -> list[str]:
    """Beyond-the-thesis paragraphs of the baseline part (markdown).

    Returns
    -------
    list of str
    """
    return [
        "**Utkin's observer is written on the wrong regular form.** §2.3.3 builds its coordinate change from the input "
        "matrix ((2.61)-(2.64), T B = [0; I]: the regular form of sliding-mode *control*), but the observer "
        "(2.67)-(2.68) needs the measured output as a block of the state. Read literally, the mismatch equations "
        "(2.70)-(2.71) keep the terms B1 u and (B2 - I) u (claim `ch2.utkin_2_67_68`). With the output-based change "
        "[x1; y] = T x every later step, signs included, holds (claims `ch2.utkin_2_70_72` to `ch2.utkin_2_74`).",
        "**The lemma after (2.55) is an equivalence.** For C = [I_m 0], (C, A) is observable exactly when (A12, A22) is, "
        "and their unobservable modes coincide (PBH); a campaign on random integer systems found no exception in "
        "either direction (claim `ch2.ro_lemma`).",
    ]
