"""Benchmark section: the sliding-mode integrator against scipy.integrate.solve_ivp (RK45
with np.sign in the right-hand side) on the §3.4 error system over 10 s
(``replication.bench`` assembles BENCH.md).

This is a benchmark, not a test: timings depend on the machine and vary run to run.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.integrate import solve_ivp

from .sliding import simulate_sliding

__all__ = ["bench_ours", "bench_solve_ivp", "markdown"]


N = np.array([[0.0, 0.0], [4.5, -4.0]])
GAM = np.array([[-0.3], [0.0]])
K = np.array([[1.0, 0.0]])
E0 = np.array([1.0, 1.0])
T_END = 10.0
TS_EXACT = 1.0 / 0.3
BUDGET_S = 20.0
#: e_y is measured from this long after the exact reaching time (RK45 crosses late)
AFTER_REACHING_S = 1e-6


class _OutOfTime(Exception):
    pass


def bench_ours(h: float) -> dict:
    """One timed run of the sliding integrator (:func:`~replication.simulate.sliding.simulate_sliding`)
    on the §3.4 error system.

    Parameters
    ----------
    h : float
        The step.

    Returns
    -------
    dict
        A row of the benchmark table (method, steps, matrix exponentials, wall time, reaching time,
        max |e_y| after reaching, status).
    """
    t0 = time.perf_counter()
    r = simulate_sliding(N, GAM, K, E0, T_END, h)
    dt = time.perf_counter() - t0
    after = r.t > r.reaching_times[0]
    return dict(
        method=f"sliding integrator, h = {h:g} s",
        rhs=0,
        steps=r.n_steps,
        expm=r.n_expm,
        wall=dt,
        ey_after=float(np.max(np.abs(r.s[after]))),
        ts=r.reaching_times[0],
        status="done",
    )


def bench_solve_ivp(rtol: float) -> dict:
    """One timed run of ``solve_ivp`` (RK45, np.sign in the right-hand side) on the §3.4 error system,
    stopped after BUDGET_S seconds of wall time.

    Parameters
    ----------
    rtol : float
        solve_ivp's relative tolerance (atol = rtol·1e-3).

    Returns
    -------
    dict
        A row of the benchmark table, as for :func:`bench_ours`.
    """
    calls = {"n": 0, "t": 0.0}
    start = time.perf_counter()

    def rhs(t, e):
        calls["n"] += 1
        calls["t"] = max(calls["t"], t)
        if calls["n"] % 1000 == 0 and time.perf_counter() - start > BUDGET_S:
            raise _OutOfTime
        return N @ e + GAM[:, 0] * np.sign(e[0])

    status = "done"
    try:
        sol = solve_ivp(rhs, (0, T_END), E0, method="RK45", rtol=rtol, atol=rtol * 1e-3, dense_output=False)
        t, y = sol.t, sol.y
        if not sol.success:
            status = f"failed: {sol.message}"
    except _OutOfTime:
        t, y = None, None
        status = f"gave up after {BUDGET_S:g} s, at t = {calls['t']:.6g} s"
    dt = time.perf_counter() - start
    if t is None:
        return dict(
            method=f"solve_ivp RK45, rtol = {rtol:g}",
            rhs=calls["n"],
            steps=None,
            expm=0,
            wall=dt,
            ey_after=None,
            ts=None,
            status=status,
        )
    after = t > TS_EXACT + AFTER_REACHING_S
    cross = np.nonzero(np.diff(np.sign(y[0])) != 0)[0]
    return dict(
        method=f"solve_ivp RK45, rtol = {rtol:g}",
        rhs=calls["n"],
        steps=len(t) - 1,
        expm=0,
        wall=dt,
        ey_after=float(np.max(np.abs(y[0, after]))) if after.any() else None,
        ts=float(t[cross[0] + 1]) if len(cross) else None,
        status=status,
    )


def markdown() -> str:
    """The integrator benchmark as a markdown section (for BENCH.md).

    Returns
    -------
    str
    """
    rows = [bench_ours(1e-3), bench_ours(1e-2)] + [bench_solve_ivp(r) for r in (1e-3, 1e-6, 1e-9)]
    lines = [
        "## Sliding-mode integrator vs solve_ivp (linear error equation of §3.4)",
        "",
        "Problem: the §3.4 error system e' = [0 0; 4.5 -4] e + [-0.3; 0] sgn(e_y), e(0) = (1, 1), over 10 s. "
        f"Exact reaching time |e_y(0)|/0.3 = {TS_EXACT:.15g} s. solve_ivp gets np.sign in its right-hand side "
        f"and a budget of {BUDGET_S:g} s wall time per run.",
        "",
        "| method | RHS evaluations | steps | matrix exponentials | wall time [s] | reaching time [s] | max abs(e_y) after reaching | status |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        f = lambda v, fmt: "—" if v is None else format(v, fmt)
        lines.append(
            f"| {r['method']} | {r['rhs']} | {f(r['steps'], 'd')} | {r['expm']} | {r['wall']:.3f} | "
            f"{f(r['ts'], '.12g')} | {f(r['ey_after'], '.2e')} | {r['status']} |"
        )
    lines += [
        "",
        "The sliding-mode integrator evaluates no right-hand side: the linear part is propagated exactly "
        "(matrix exponentials, computed once per step length) and the sign implicitly; after reaching, e_y is "
        "zero to rounding. RK45 with np.sign chatters across e_y = 0: its step size collapses to the tolerance "
        "band and e_y stays of the order of the tolerance.",
        "",
    ]
    return "\n".join(lines)
