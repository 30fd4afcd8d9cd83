"""Benchmark section (BENCH.md): the Chapter 5 LMI of Condition C on the robot-sized system.

Each derived-LMI solve (``replication.observers.lipschitz.solve_lmi``: cvxpy + Clarabel,
re-checked by eigenvalues) for the flexible-joint robot of
``replication.examples.ch5_lipschitz`` (n = 4, r = 2, p − p̃ = 2: a 10 × 10 LMI), at a
feasible, a near-critical and an infeasible γ; the γ* bisection
(``max_feasible_gamma``) as the library defaults it and as the Chapter 5 example runs it.
Targets: ≤ 50 ms per solve and ≤ 1 s per bisection on the benchmark machine.

This is a benchmark, not a test: timings depend on the machine and vary run to run.
"""

from __future__ import annotations

import time

import numpy as np

__all__ = ["markdown", "TARGET_SOLVE_S", "TARGET_BISECTION_S"]

#: the targets of the task (wall time on the benchmark machine)
TARGET_SOLVE_S, TARGET_BISECTION_S = 0.050, 1.0


def _times(fn, repeat: int) -> list[float]:
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def _clarabel_share(b, gamma) -> float:
    """Clarabel's own solve time for the maximum-margin problem ``solve_lmi`` builds (the reduced
    data, ``lipschitz.margin_problem``; cvxpy's stats)."""
    from functools import partial

    from .lipschitz import lmi_matrix, margin_problem, reduced_blocks, solve_clarabel

    G2r, P1c, P2c, U = reduced_blocks(b["G2"], b["P1"], b["P2"])
    matrix = partial(lmi_matrix, F22=b["F22"], G2=G2r, P1=P1c, P2=P2c, gamma=gamma)
    prob, *_ = margin_problem(matrix, b["F22"].shape[0], U.shape[1], 2)
    solve_clarabel(prob)
    return float(prob.solver_stats.solve_time or 0.0)


def markdown(repeat: int = 10, bisections: int = 3) -> str:
    """The LMI timing table (markdown) for BENCH.md.

    Parameters
    ----------
    repeat : int
        Solves per row (the table shows min, median and max).
    bisections : int
        Runs per bisection row.

    Returns
    -------
    str
    """
    from ..examples import ch5_lipschitz as ex
    from . import lipschitz as lp

    lines = [
        "## Chapter 5: the LMI of Condition C",
        "",
        "`replication.observers.lipschitz.solve_lmi` (derived LMI, cvxpy + Clarabel, margin formulation, "
        "re-check by eigenvalues) on the flexible-joint robot of the Chapter 5 example (n = 4, r = 2, p - p~ = 2: "
        f"the LMI is 10 × 10 with 3 + 8 + 2 scalar unknowns). {repeat} solves per row; wall times in ms. "
        "'Clarabel' is the solver's own time for one solve of the same problem (cvxpy's solver_stats): the "
        "rest is cvxpy's canonicalisation.",
        "",
        "| functional | gamma | feasible | margin t | min | median | max | Clarabel | target |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    worst_solve = 0.0
    for fn in ex.FUNCTIONALS:
        b, _ = lp.lmi_data(ex.robot(fn, ex.GAIN_PUBLISHED))
        for g in (ex.GAIN_SMALL, 0.97, ex.GAIN_PUBLISHED):
            holder = {}
            ts = _times(lambda: holder.update(sol=lp.solve_lmi(b["F22"], b["G2"], b["P1"], b["P2"], g)), repeat)
            sol = holder["sol"]
            worst_solve = max(worst_solve, float(np.median(ts)))
            lines.append(
                f"| {fn} | {g:g} | {'yes' if sol['feasible'] else 'no'} | {sol['margin']:.3g} | "
                f"{1e3 * min(ts):.1f} | {1e3 * float(np.median(ts)):.1f} | {1e3 * max(ts):.1f} | "
                f"{1e3 * _clarabel_share(b, g):.1f} | ≤ {1e3 * TARGET_SOLVE_S:.0f} |"
            )
    lines += [
        "",
        f"Bisection for gamma* (`max_feasible_gamma`), {bisections} runs per row; wall times in s.",
        "",
        "| functional | search | gamma* | LMI solves | min | max | target |",
        "|---|---|---|---|---|---|---|",
    ]
    worst_bis = 0.0
    for fn in ex.FUNCTIONALS:
        s = ex.robot(fn, ex.GAIN_PUBLISHED)
        for label, kw in (
            ("library default [0, 1000], rel 1e-3", {}),
            (
                f"as in the example [0, {ex.BISECTION_HI:g}], rel {ex.BISECTION_REL:g}",
                dict(hi=ex.BISECTION_HI, rel=ex.BISECTION_REL),
            ),
        ):
            holder = {}
            ts = _times(lambda: holder.update(r=lp.max_feasible_gamma(s, **kw)), bisections)
            g, n = holder["r"]
            worst_bis = max(worst_bis, max(ts))
            lines.append(
                f"| {fn} | {label} | {g:.4f} | {n} | {min(ts):.3f} | {max(ts):.3f} | ≤ {TARGET_BISECTION_S:g} |"
            )
    ok = worst_solve <= TARGET_SOLVE_S and worst_bis <= TARGET_BISECTION_S
    lines += [
        "",
        f"Targets {'met' if ok else 'NOT met'} on this machine: worst median solve "
        f"{1e3 * worst_solve:.1f} ms (target {1e3 * TARGET_SOLVE_S:.0f} ms), slowest bisection {worst_bis:.3f} s "
        f"(target {TARGET_BISECTION_S:g} s).",
        "",
    ]
    return "\n".join(lines + certificate_scale())


#: the sizes of the certificate-at-scale table (the planted systems of the design-cost table)
SCALE_SIZES = (128, 256, 512)


def certificate_scale() -> list[str]:
    """The certificate criterion at scale: the planted Lipschitz systems of the design-cost table
    (same seed and sizes), designed with the stated criterion (least ||T||_F + tr R at half the
    optimal margin) and with the solver's maximum-margin point: self-verification and ||Z2||."""
    from .. import bench
    from ..errors import NumericallyUnreliable
    from . import SPECS, core
    from . import lipschitz as lp

    spec = SPECS["lipschitz"]
    rng = np.random.default_rng([bench.SEED, len("lipschitz")])
    lines = [
        "### The LMI certificate at scale",
        "",
        "Planted Lipschitz systems of the design-cost table (same seed, p = 3, r~ = 1, r = n/2, gamma = 1e-3). "
        "`core.design` with the certificate of the stated criterion (`lipschitz.least_norm_certificate`: least "
        f"||T||_F + tr R among the solutions with {lp.CERTIFICATE_MARGIN_FRACTION:g} of the optimal margin), and "
        "the maximum-margin point an interior-point solver returns (Z2 = R^-1 T given to the design). Verified: "
        "the design's self-verification (residuals relative to the data, N22 Hurwitz).",
        "",
        "| n | criterion | verified | ‖Z2‖₂ | certificate margin | LMI solve [s] |",
        "|---|---|---|---|---|---|",
    ]
    for n in bench.SIZES:
        pl = bench._planted("lipschitz", rng, n)
        if n not in SCALE_SIZES:
            continue
        b, _ = lp.lmi_data(pl.system)
        for how in ("least-norm", "max-margin"):
            t0 = time.perf_counter()
            sol = lp.solve_lmi(b["F22"], b["G2"], b["P1"], b["P2"], pl.system.gamma, certificate=how)
            dt = time.perf_counter() - t0
            try:  # the design tool's own path for the criterion; the solver's point given as Z2 for comparison
                d = core.design(spec, pl.system) if how == "least-norm" else core.design(spec, pl.system, Z2=sol["Z2"])
                ok = "yes" if d.verification.ok else "NO"
            except NumericallyUnreliable as exc:
                ok = "NO: " + " ".join(str(exc).split())[:90]
            lines.append(
                f"| {n} | {sol['criterion']} | {ok} | {np.linalg.norm(sol['Z2'], 2):.3g} | "
                f"{sol['certificate_margin']:.3g} | {dt:.2f} |"
            )
    return lines + [""]


if __name__ == "__main__":
    print(markdown())
