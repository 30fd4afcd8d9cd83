"""Benchmark: the nonlinear sliding-mode integrator against ``scipy.integrate.solve_ivp`` on the
closed-loop speed-sensorless PMSM drive of §4.4.5 (the 1 pu speed-reference step, 3 s).

:func:`markdown` returns a markdown section (it writes nothing).  This is a benchmark, not a
test: wall times depend on the machine and its load; run it with single-threaded BLAS
(``OPENBLAS_NUM_THREADS=1``, as the Makefile exports) — multi-threaded BLAS on these 8×8 and
32×32 matrices is several times slower.

solve_ivp gets the same right-hand side with ``np.sign`` for the set-valued sign, the analytic
Jacobian of the smooth part for the implicit methods, the same divergence stop as a terminal
event, the same output grid (``t_eval``), and a wall-time budget enforced inside its
right-hand side, so the benchmark cannot hang.
"""

from __future__ import annotations

import os
import platform
import time
from collections.abc import Mapping

import numpy as np
from scipy.integrate import solve_ivp

from ..tolerances import ODE_RTOL, REFERENCE_ATOL
from .pmsm import (
    DIVERGENCE_BOUND,
    PRINTED_OBSERVER,
    T_BASE_S,
    DriveModel,
    DriveSetup,
    output_times,
    simulate_drive,
    sustained_sliding_from,
)

__all__ = ["markdown", "run_case", "integrator_markdown", "own_steps_rows", "sliding_rows"]

#: Wall-time budget of one solve_ivp run (s): 10× the target of 2 s for a 3-s run.
BUDGET_S = 20.0
#: The reference: the same integrator with per-step tolerances far below those benchmarked.
REF_RTOL, REF_ATOL = 1e-11, 1e-13
#: Tolerances handed to solve_ivp (the same as the scenarios' default, and a tighter pair).
IVP_TOLS = ((1e-7, 1e-9),)
T_END_S = 3.0


class _OutOfTime(Exception):
    pass


def _ours(setup, initial_errors, rtol, atol):
    t0 = time.perf_counter()
    run = simulate_drive(setup, T_END_S, initial_errors=initial_errors, rtol=rtol, atol=atol)
    wall = time.perf_counter() - t0
    I = run.integration
    return {
        "t": run.t_pu,
        "omega": run["omega"],
        "e_y": run["e_y"],
        "steps": I.n_steps,
        "rhs": I.n_rhs,
        "jac": I.n_jac,
        "wall": wall,
        "status": "done" if np.isnan(run.diverged_at_s) else f"stopped: diverged at {run.diverged_at_s * 1e3:.4g} ms",
        "run": run,
    }


def _ivp(setup, initial_errors, method, rtol, atol, grid):
    model = DriveModel(setup)
    x0 = model.initial_state(*initial_errors)
    G, K = model.Gamma[:, 0], model.K[0]
    calls = {"n": 0, "t": 0.0}
    start = time.perf_counter()

    def rhs(t, x):
        calls["n"] += 1
        calls["t"] = max(calls["t"], t)
        if calls["n"] % 200 == 0 and time.perf_counter() - start > BUDGET_S:
            raise _OutOfTime
        return model.rhs(t, x) + G * np.sign(K @ x)

    def diverged(t, x):
        wh = x[7] + model.E[1, 0] * x[0] + model.E[1, 1] * x[1]
        return DIVERGENCE_BOUND - max(abs(wh), abs(x[2] - wh))

    diverged.terminal = True
    kw = {} if method == "RK45" else {"jac": model.jac}
    try:
        sol = solve_ivp(
            rhs, (0.0, grid[-1]), x0, method=method, rtol=rtol, atol=atol, t_eval=grid, events=diverged, **kw
        )
    except _OutOfTime:
        return {
            "t": None,
            "steps": None,
            "rhs": calls["n"],
            "jac": None,
            "wall": time.perf_counter() - start,
            "status": f"gave up after {BUDGET_S:g} s at t = {calls['t'] * T_BASE_S * 1e3:.4g} ms",
        }
    wall = time.perf_counter() - start
    y = sol.y
    sig = model.signals(sol.t, y.T)
    status = (
        "done"
        if sol.status == 0
        else (
            f"stopped: diverged at {sol.t_events[0][0] * T_BASE_S * 1e3:.4g} ms"
            if sol.status == 1
            else f"failed at t = {sol.t[-1] * T_BASE_S * 1e3:.4g} ms: {sol.message}"
        )
    )
    # solve_ivp does not report its step count; with t_eval, sol.t are the output points
    return {
        "t": sol.t,
        "omega": y[2],
        "e_y": sig["e_y"],
        "steps": None,
        "rhs": sol.nfev,
        "jac": sol.njev,
        "wall": wall,
        "status": status,
    }


def run_case(observer: Mapping | None = None, *, decouple_with: str = "true", initial_errors=(0.005, 0.0055)) -> dict:
    """All methods on one configuration of the 1 pu speed step; rows of the table.

    Parameters
    ----------
    observer : mapping, optional
        Observer matrices (default: :data:`replication.simulate.pmsm.PRINTED_OBSERVER`).
    decouple_with : {"estimate", "true"}, optional
    initial_errors : (float, float), optional
        e_y(0), e_1(0).

    Returns
    -------
    dict with ``rows`` (one dict per method) and the reference run's sliding times
    """
    observer = PRINTED_OBSERVER if observer is None else observer
    setup = DriveSetup(observer, speed_ref=((0.0, 1.0),), decouple_with=decouple_with)
    ref = _ours(setup, initial_errors, REF_RTOL, REF_ATOL)
    grid = output_times(T_END_S / T_BASE_S, (0.0,))
    t_slide = sustained_sliding_from(ref["run"]) / T_BASE_S
    rows = [dict(method=f"ours, rtol = {REF_RTOL:g} (reference)", **ref)]
    rows.append(dict(method="ours, rtol = 1e-7 (scenario default)", **_ours(setup, initial_errors, 1e-7, 1e-9)))
    for method in ("RK45", "Radau", "BDF"):
        for rtol, atol in IVP_TOLS:
            rows.append(
                dict(
                    method=f"solve_ivp {method}, rtol = {rtol:g}",
                    **_ivp(setup, initial_errors, method, rtol, atol, grid),
                )
            )
    for r in rows:
        _compare(r, ref, t_slide)
    return {
        "rows": rows,
        "t_sliding_pu": t_slide,
        "ref_status": ref["status"],
        "decouple_with": decouple_with,
        "initial_errors": tuple(initial_errors),
    }


def _compare(r, ref, t_slide):
    """Max |ω − ω_ref| on the output grid both runs reached, max |e_y| after the reference's sliding start."""
    if r.get("t") is None:
        r["domega"] = r["ey_after"] = None
        return
    t_common = min(r["t"][-1], ref["t"][-1])
    g = output_times(T_END_S / T_BASE_S, (0.0,))
    g = g[g <= t_common]
    r["domega"] = float(np.max(np.abs(np.interp(g, r["t"], r["omega"]) - np.interp(g, ref["t"], ref["omega"]))))
    after = r["t"] > t_slide if np.isfinite(t_slide) else np.zeros(len(r["t"]), bool)
    r["ey_after"] = float(np.max(np.abs(r["e_y"][after]))) if after.any() else None


# ------------------------------------------------- the integrator at its own steps (issue 18 item 6)
# The tight reference of the non-sliding run: Radau at ODE_RTOL, REFERENCE_ATOL (replication.tolerances),
# far below the tolerances compared.
#: Tolerances tried for RK45 with np.sign on the sliding run, loosest first; the first that holds
#: |e_y| <= EY_TARGET after the sliding onset is the one compared.
RK45_SLIDING_TOLS = ((1e-6, 1e-8), (1e-8, 1e-10), (1e-10, 1e-12))
EY_TARGET = 1e-6
#: runs per row (median wall time)
REPEAT = 3


def _drive(observer, initial_errors):
    setup = DriveSetup(observer, speed_ref=((0.0, 1.0),), decouple_with="true")
    model = DriveModel(setup)
    return model, model.initial_state(*initial_errors), T_END_S / T_BASE_S


def _ours_own_steps(model, x0, t_end, rtol, atol):
    from .nonlinear_sliding import simulate_nonlinear_sliding

    return simulate_nonlinear_sliding(
        model.rhs,
        model.Gamma,
        model.K,
        x0,
        t_end,
        jac=model.jac,
        rtol=rtol,
        atol=atol,
        breakpoints=[b for b in model.breakpoints if b > 0],
    )


def _median_wall(fn):
    walls, out = [], None
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        out = fn()
        walls.append(time.perf_counter() - t0)
    return out, float(np.median(walls))


def own_steps_rows(observer: Mapping | None = None, initial_errors=(0.005, 0.0055), rtol=1e-7, atol=1e-9) -> dict:
    """The non-sliding run (printed observer, true-speed decoupling): every method at its own steps
    (no output grid), its error at its own output points against one tight Radau reference.

    Parameters
    ----------
    observer : mapping, optional
        The drive's observer matrices (default: PRINTED_OBSERVER, the observer as printed).
    initial_errors : (float, float)
        e_y(0) and e_1(0), as in Fig. 4.2.
    rtol, atol : float
        The tolerances every method is run at.

    Returns
    -------
    dict with ``rows`` and the reference's cost
    """
    observer = PRINTED_OBSERVER if observer is None else observer
    model, x0, t_end = _drive(observer, initial_errors)
    G, K = model.Gamma[:, 0], model.K[0]

    def rhs(t, x):
        return model.rhs(t, x) + G * np.sign(K @ x)

    ref = solve_ivp(
        rhs, (0.0, t_end), x0, method="Radau", rtol=ODE_RTOL, atol=REFERENCE_ATOL, jac=model.jac, dense_output=True
    )
    rows = []
    res, wall = _median_wall(lambda: _ours_own_steps(model, x0, t_end, rtol, atol))
    rows.append(
        {
            "method": f"ours, rtol = {rtol:g}",
            "steps": res.n_steps,
            "rhs": res.n_rhs,
            "jac": res.n_jac,
            "wall": wall,
            "error": _max_error(res.t, res.x.T, ref),
        }
    )
    for method in ("RK45", "Radau", "BDF", "LSODA"):
        kw = {} if method == "RK45" else {"jac": model.jac}
        sol, wall = _median_wall(
            lambda method=method, kw=kw: solve_ivp(rhs, (0.0, t_end), x0, method=method, rtol=rtol, atol=atol, **kw)
        )
        rows.append(
            {
                "method": f"solve_ivp {method}, rtol = {rtol:g}",
                "steps": len(sol.t) - 1,
                "rhs": sol.nfev,
                "jac": sol.njev,
                "wall": wall,
                "error": _max_error(sol.t, sol.y, ref),
            }
        )
    return {"rows": rows, "ref_rhs": ref.nfev, "ref_status": ref.status}


def _max_error(t, y, ref) -> float:
    """Largest |x - x_ref| over the states at the method's own output times."""
    return float(np.max(np.abs(y - ref.sol(t))))


def sliding_rows(observer: Mapping | None = None, initial_errors=(0.005, 0.0055)) -> dict:
    """A run that slides (the Chapter 4 design's observer, true-speed decoupling): ours against
    RK45 with np.sign at tolerances tightened until |e_y| <= EY_TARGET after the sliding onset.

    Parameters
    ----------
    observer : mapping, optional
        The drive's observer matrices (default: the Chapter 4 design's, from ``examples.ch4_drive``).
    initial_errors : (float, float)
        e_y(0) and e_1(0), as in Fig. 4.2.

    Returns
    -------
    dict with ``rows``, the onset time (pu) and the RK45 row compared
    """
    if observer is None:
        from ..examples import ch4_drive

        observer = ch4_drive.drive_observer(ch4_drive.drive_design())
    model, x0, t_end = _drive(observer, initial_errors)
    G, K = model.Gamma[:, 0], model.K[0]
    res, wall = _median_wall(lambda: _ours_own_steps(model, x0, t_end, 1e-7, 1e-9))
    onset = res.sliding_onset[0]
    after = res.t > onset
    rows = [
        {
            "method": "ours, rtol = 1e-07",
            "steps": res.n_steps,
            "rhs": res.n_rhs,
            "wall": wall,
            "ey_after": float(np.max(np.abs(res.s[after, 0]))) if after.any() else None,
            "status": "done",
        }
    ]
    chosen = None
    for rtol, atol in RK45_SLIDING_TOLS:
        calls = {"n": 0}
        start = time.perf_counter()

        def rhs(t, x, calls=calls, start=start):
            calls["n"] += 1
            if calls["n"] % 200 == 0 and time.perf_counter() - start > BUDGET_S:
                raise _OutOfTime
            return model.rhs(t, x) + G * np.sign(K @ x)

        try:
            sol = solve_ivp(rhs, (0.0, t_end), x0, method="RK45", rtol=rtol, atol=atol)
        except _OutOfTime:
            rows.append(
                {
                    "method": f"solve_ivp RK45, rtol = {rtol:g}",
                    "steps": None,
                    "rhs": calls["n"],
                    "wall": time.perf_counter() - start,
                    "ey_after": None,
                    "status": f"gave up after {BUDGET_S:g} s",
                }
            )
            continue
        ey = np.abs(K @ sol.y)
        ey_after = float(np.max(ey[sol.t > onset])) if np.any(sol.t > onset) else None
        rows.append(
            {
                "method": f"solve_ivp RK45, rtol = {rtol:g}",
                "steps": len(sol.t) - 1,
                "rhs": sol.nfev,
                "wall": time.perf_counter() - start,
                "ey_after": ey_after,
                "status": "done",
            }
        )
        if chosen is None and ey_after is not None and ey_after <= EY_TARGET:
            chosen = rows[-1]
    return {"rows": rows, "onset_pu": onset, "chosen": chosen, "ours": rows[0]}


def integrator_markdown() -> str:
    """The two runs of issue 18 item 6: the non-sliding one at every method's own steps, and one that slides.

    Returns
    -------
    str
        The markdown section for BENCH.md.
    """
    a = own_steps_rows()
    lines = [
        "### The integrator at its own steps: the non-sliding run",
        "",
        "Printed observer, true-speed decoupling, e_y(0) = 0.005, e_1(0) = 0.0055, 3 s. No output grid: every "
        "method at the steps it chooses; its error is the largest |x − x_ref| over the states at its own output "
        f"times, against one tight reference (solve_ivp Radau, rtol = {ODE_RTOL:g}, atol = {REFERENCE_ATOL:g}: "
        f"{a['ref_rhs']} RHS evaluations). Wall time: median of {REPEAT} runs. With true-speed decoupling the "
        "loop is linear between the sign's switchings, which the exponential integrator propagates exactly, so its "
        "steps grow by the controller's largest factor.",
        "",
        "| method | steps | RHS evaluations | Jacobians | wall time [s] | max abs(x − x_ref) |",
        "|---|---|---|---|---|---|",
    ]
    for r in a["rows"]:
        lines.append(
            f"| {r['method']} | {r['steps']} | {r['rhs']} | {_fmt(r['jac'], 'd')} | {r['wall']:.4f} | "
            f"{r['error']:.2e} |"
        )
    b = sliding_rows()
    ours, chosen = b["ours"], b["chosen"]
    lines += [
        "",
        "### A run that slides",
        "",
        "The Chapter 4 design's observer (`ch4_drive.drive_observer`), true-speed decoupling, e_y(0) = 0.005, "
        f"e_1(0) = 0.0055, 3 s: it reaches e_y = 0 and slides from t = {b['onset_pu'] * T_BASE_S * 1e3:.4g} ms "
        f"to the end. RK45 gets np.sign and tolerances tightened until |e_y| ≤ {EY_TARGET:g} after the onset "
        f"({BUDGET_S:g} s of wall time per run). Our e_y after the onset is the rounding of K x.",
        "",
        "| method | steps | RHS evaluations | wall time [s] | max abs(e_y) after the onset | status |",
        "|---|---|---|---|---|---|",
    ]
    for r in b["rows"]:
        lines.append(
            f"| {r['method']} | {_fmt(r['steps'], 'd')} | {r['rhs']} | {r['wall']:.3f} | "
            f"{_fmt(r['ey_after'], '.2e')} | {r['status']} |"
        )
    if chosen is not None:
        lines += [
            "",
            f"RHS evaluations, RK45 at |e_y| ≤ {EY_TARGET:g} after the onset / ours: "
            f"{chosen['rhs'] / ours['rhs']:.1f} (target ≥ 10).",
        ]
    else:
        lines += [
            "",
            f"No RK45 tolerance tried held |e_y| ≤ {EY_TARGET:g} after the onset within its budget; the "
            f"largest count it spent is {max(r['rhs'] for r in b['rows'][1:])} evaluations, "
            f"{max(r['rhs'] for r in b['rows'][1:]) / ours['rhs']:.1f} times ours.",
        ]
    return "\n".join(lines + [""])


def _fmt(v, spec):
    return "—" if v is None else format(v, spec)


def markdown(
    observer: Mapping | None = None,
    *,
    observer_label: str = "printed in §4.4.4",
    cases=(("true", (0.005, 0.0055)), ("estimate", (0.005, 0.0055))),
) -> str:
    """The benchmark section: one table per configuration (decoupling, initial errors).

    Parameters
    ----------
    observer : mapping, optional
        Observer matrices (default: the printed ones).
    observer_label : str, optional
        How the section names the observer.
    cases : sequence of (decouple_with, (e_y(0), e_1(0))), optional
        Default: both decouplings from the initial errors of Fig. 4.2 (a nonzero e_1(0)
        also seeds the instability of the estimated-speed decoupling, whose onset would
        otherwise be set by rounding noise and differ from method to method).

    Returns
    -------
    str
    """
    load0 = os.getloadavg()[0]
    lines = [
        "## Benchmark: PMSM drive, 1 pu speed step over 3 s (§4.4.5)",
        "",
        f"Machine: {platform.platform()}, Python {platform.python_version()}, load average {load0:.1f} (1 min) "
        f"at the start: other sessions sharing the machine inflate the wall times. Observer: {observer_label}. "
        f"solve_ivp gets np.sign in the right-hand side and {BUDGET_S:g} s of wall time per run. "
        f"Reference: this integrator with rtol = {REF_RTOL:g}, atol = {REF_ATOL:g}. Δω is the largest "
        "difference of the speed from the reference on the common output grid; max |e_y| is taken after "
        "the reference run's last arrival on e_y = 0 (from which it slides to the end).",
        "",
    ]
    for dec, e0 in cases:
        res = run_case(observer, decouple_with=dec, initial_errors=e0)
        ts = res["t_sliding_pu"]
        lines += [
            f"### Decoupling with the {'estimated' if dec == 'estimate' else 'true'} speed, "
            f"e_y(0) = {e0[0]:g}, e_1(0) = {e0[1]:g}",
            "",
            f"Reference run: {res['ref_status']}; sustained sliding from "
            f"{'never' if not np.isfinite(ts) else format(ts * T_BASE_S * 1e3, '.4g') + ' ms'}.",
            "",
            "| method | steps | RHS evaluations | Jacobians | wall time [s] | max abs(e_y) after sliding starts "
            "| max abs(Δω) [pu] | status |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for r in res["rows"]:
            lines.append(
                f"| {r['method']} | {_fmt(r['steps'], 'd')} | {r['rhs']} | {_fmt(r['jac'], 'd')} | "
                f"{r['wall']:.3f} | {_fmt(r['ey_after'], '.2e')} | {_fmt(r['domega'], '.2e')} | "
                f"{r['status']} |"
            )
        lines.append("")
    lines += [
        "Steps of solve_ivp are not reported by scipy (with t_eval its output points are the grid). "
        "Our integrator's steps include one stop at every output point of the grid "
        "(``pmsm.output_times``), which dominates its step count.",
        "",
        integrator_markdown(),
    ]
    return "\n".join(lines)
