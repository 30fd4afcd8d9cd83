"""What every worked example returns: recomputed claims, assumptions, figures, findings."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..claims import Recomputed
from ..formatting import fmt_matrix  # noqa: F401  (re-exported for the examples)
from ..tolerances import BOUND_SLACK, ENVELOPE_ATOL, ENVELOPE_RTOL, SAME_VALUE_TOL, SLIDING_ZERO


@dataclass(frozen=True)
class Assumption:
    """A choice the thesis leaves open.  Which claims depend on it is not written here:
    the report collects it from the claims' computed ``depends_on``."""

    id: str
    text: str
    why: str


@dataclass(frozen=True)
class FigureSpec:
    name: str  # file stem in figures/pdf/
    caption: str
    claims: tuple[str, ...]
    assumptions: tuple[str, ...]
    quote: str = ""  # what the thesis' text says the figure shows (verbatim)


@dataclass(frozen=True)
class Finding:
    """A result of this project beyond the thesis, stated as the project's own finding (not a
    verdict on the thesis, never counted); ``headline`` puts it on the report's first screen.

    Attributes
    ----------
    id : str
        ``<chapter>.finding.<name>`` (an anchor of the report).
    title : str
        One sentence: the finding with its scope.
    text : str
        The evidence (computed numbers only; markdown).
    headline : bool
    """

    id: str
    title: str
    text: str
    headline: bool = False

    def __str__(self) -> str:
        return f"**{self.title}** {self.text}"


@dataclass
class ChapterResult:
    chapter: str
    title: str
    recomputed: dict[str, Recomputed]
    assumptions: list[Assumption]
    figures: list[FigureSpec]
    findings: list = field(default_factory=list)  # "beyond the thesis": Finding, or paragraphs (markdown)
    data: dict = field(default_factory=dict)  # simulation results the figure scripts plot


def by_reading(per_reading: dict[str, dict[str, Recomputed]]) -> dict[str, Recomputed]:
    """Claim id → :meth:`Recomputed.by_reading`, from reading id → (claim id → Recomputed).

    Raises
    ------
    KeyError
        A claim recomputed under some of the readings only.
    """
    ids = [set(rc) for rc in per_reading.values()]
    if any(x != ids[0] for x in ids):
        raise KeyError(f"claims not recomputed under every reading: {sorted(set.union(*ids) - set.intersection(*ids))}")
    return {cid: Recomputed.by_reading({rid: rc[cid] for rid, rc in per_reading.items()}) for cid in sorted(ids[0])}


def matrix_claim(value, exact=None, **kw) -> Recomputed:
    return Recomputed(value=np.atleast_2d(np.asarray(value, dtype=float)), exact=exact, **kw)


def campaign_line(tally: dict) -> str:
    return ", ".join(f"{k}: {v}" for k, v in sorted(tally.items()))


# ------------------------------------------------ shared by the worked examples
def cond_claim(c) -> Recomputed:
    """A 'condition holds' claim from an evaluated Condition (float and exact)."""
    ex = "" if c.exact_holds is None else f"; exact: {'holds' if c.exact_holds else 'fails'}"
    shown = f"{'holds' if c.holds else 'fails'} (rank {c.lhs_rank} vs {c.rhs_rank}{ex})"
    agree = c.exact_holds is None or c.exact_holds == c.holds
    return Recomputed(
        bool(c.holds) and c.exact_holds is not False,
        display=shown,
        note=None if agree else "float and exact decisions disagree",
    )


def error_simulation(design, e0, t_end: float, h: float):
    """The error equations (3.21)/(6.20) in the partitioned coordinates: e' = N e + Γ sgn(e_y)."""
    from ..simulate.sliding import simulate_sliding

    rt = design.r_tilde
    K = np.hstack([np.eye(rt), np.zeros((rt, design.N.shape[0] - rt))])
    return simulate_sliding(design.N_blocks, design.Q @ design.Gamma, K, e0, t_end, h)


def sliding_events(t, s, first: float) -> tuple[float, float]:
    """(first arrival on the surface, onset of sustained sliding) of a run: the onset is the
    last arrival after which every sliding variable stays on the surface (|s| ≤ SLIDING_ZERO)
    to the end of the run — the t_s of Theorem 1, "the time after which e slides".

    Parameters
    ----------
    t : ndarray
        Sample times.
    s : ndarray
        Sliding variables (samples × k).
    first : float
        The integrator's first arrival (located inside its step; nan if none).

    Returns
    -------
    (float, float)
        nan for the onset when the run ends off the surface; the onset equals ``first`` when
        the run never leaves the surface after it, else it is the first sample after the last
        departure (resolved to one step).
    """
    off = np.flatnonzero(np.max(np.abs(np.atleast_2d(np.asarray(s).T).T), axis=1) > SLIDING_ZERO)
    if off.size and off[-1] == len(t) - 1:
        return float(first), float("nan")
    if not off.size or not np.isfinite(first) or t[off[-1]] < first:
        return float(first), float(first if np.isfinite(first) else t[0])
    return float(first), float(t[off[-1] + 1])


def reaching_time_bound(design, sim) -> tuple[float, float]:
    """Theorem 1 (Ch. 3 and 6): t_s ≤ ‖e_y(0)‖/η, with η from the reaching condition
    e_yᵀ e_y' = e_yᵀ(N11 e_y + N12 e_1) − γ‖e_y‖₁ ≤ −(γ − sup‖N11 e_y + N12 e_1‖)‖e_y‖ along
    the computed trajectory before t_s (the onset of sustained sliding)."""
    rt = design.r_tilde
    gamma = -(design.Q @ design.Gamma)[0, 0]
    ts = sliding_events(sim.t, sim.s, sim.reaching_times[0])[1]
    before = sim.t <= (ts if np.isfinite(ts) else sim.t[-1])
    drift = np.abs(sim.x[before] @ design.N_blocks[:rt].T).max() if before.any() else 0.0
    eta = gamma - drift
    ey0 = float(np.linalg.norm(sim.x[0, :rt]))
    return eta, (ey0 / eta if eta > 0 else np.inf)


def sliding_claims(ch: str, fig: str, design, sim, e0, t_end: float, assumption: str) -> dict:
    """The three behaviour claims of Figs. 3.1/6.1: finite-time reaching, Theorem 1's
    bound, convergence of e while N is not Hurwitz."""
    from ..formatting import fmt_num

    first, ts = sliding_events(sim.t, sim.s, sim.reaching_times[0])
    after = sim.t > ts
    ey_after = float(np.max(np.abs(sim.s[after]))) if after.any() else float("nan")
    eta, bound = reaching_time_bound(design, sim)
    events = (
        f"first arrival on e_y = 0 at {fmt_num(first)} s, sliding without interruption from {fmt_num(ts)} s"
        if first != ts
        else f"e_y reaches 0 at {fmt_num(ts)} s (first arrival) and stays"
    )
    p, r = design.N.shape[0], design.G.shape[1]
    # Theorem 1 of Ch. 3 and 6 prints ||G y(0) - M ẑ(0)||; M is p × r, so M ẑ(0) does not conform
    correction = (
        f"the bound ||G y(0) − M ẑ(0)||/η does not conform (M is {p}×{r}, ẑ has {p} entries); read as "
        "||e_y(0)||/η = ||K ẑ(0) − G y(0)||/η (K the surface selector), which holds"
    )
    return {
        f"{ch}.{fig}_finite_time": Recomputed(
            bool(np.isfinite(ts) and ts < t_end and ey_after <= SLIDING_ZERO),
            display=f"from e(0) = ({fmt_num(e0[0])}, {fmt_num(e0[1])}): {events}; max |e_y| after t_s = {ey_after:.1e}",
            depends_on=(assumption,),
        ),
        f"{ch}.thm1_reaching_bound": Recomputed(
            bool(ts <= bound * (1 + BOUND_SLACK)),
            display=f"t_s = {fmt_num(ts)} s (onset of sustained sliding; {events}) ≤ ||e_y(0)||/η = {fmt_num(bound)} s "
            f"(η = {fmt_num(eta)}, from the reaching condition along the trajectory)",
            depends_on=(assumption,),
            correction=correction if p != r else None,
            note="The printed bound is dimensionally wrong; with ||e_y(0)|| it holds on the run.",
        ),
        f"{ch}.{fig}_convergence": _convergence_claim(design, sim, ts, ey_after, t_end, assumption),
    }


def _convergence_claim(design, sim, ts, ey_after, t_end, assumption) -> Recomputed:
    """e → 0 while sliding: e_y ≡ 0 after t_s, and ‖e_1‖ decays at least as fast as
    exp(α (t − t_s)) with α = max Re eig(N22) < 0 (the reduced dynamics (3.23)/(6.22))."""
    rt = design.r_tilde
    alpha = float(np.max(np.real(design.n22_eigenvalues))) if design.N.shape[0] > rt else -np.inf
    after = sim.t >= ts
    if not after.any() or not np.isfinite(ts):
        return Recomputed(False, display="never reaches the surface", depends_on=(assumption,))
    e1 = np.linalg.norm(sim.x[after][:, rt:], axis=1)
    tt = sim.t[after]
    envelope = e1[0] * np.exp(alpha * (tt - tt[0])) * (1 + ENVELOPE_RTOL) + ENVELOPE_ATOL
    ok = bool(alpha < 0 and ey_after <= SLIDING_ZERO and np.all(e1 <= envelope))
    return Recomputed(
        ok,
        display=f"||e({t_end:g} s)|| = {np.linalg.norm(sim.x[-1]):.1e}; on the surface ||e_1|| <= "
        f"||e_1(t_s)|| exp({alpha:.4g} (t - t_s)), alpha = max Re eig(N22)",
        depends_on=(assumption,),
    )


def exact_agreement_finding(conds, where: str) -> str:
    """One paragraph on float vs exact decisions of the conditions (computed, not asserted)."""
    done = [c for c in conds if c.exact_holds is not None]
    bad = [c.label for c in done if c.exact_holds != c.holds]
    undecided = [c.label for c in conds if c.exact_holds is None]
    text = (
        f"**Exact arithmetic.** The quantities of {where} were also computed over the rationals (sympy); "
        f"{len(done)} condition(s) ({', '.join(c.label for c in done)}) were decided exactly: "
        + (
            "all agree with the floating-point decision."
            if not bad
            else f"DISAGREEMENT with floating point for {', '.join(bad)}."
        )
    )
    if undecided:
        text += f" Decided in floating point only: {', '.join(undecided)}."
    return text


def p_rank_finding(design, label: str, family) -> str:
    """Theorem 1 lets P ∈ R^{p×n} be 'a full-row rank matrix' ((3.6), (6.6)); say whether the
    example's P is, and whether any solution of (3.16)–(3.19)/(6.16)–(6.18) has one
    (``family``: the direct solution set of ``replication.direct``)."""
    from .. import linalg

    d = linalg.rank_decision(design.P)
    p = design.P.shape[0]
    generic = family.generic_rank("P")
    if d.rank == p:
        return f"**P has full row rank** ({label}): rank P = {d.rank} = p."
    return (
        f"**P is not of full row rank** ({label}): rank P = {d.rank} < p = {p}, although Theorem 1 starts from "
        f"'Let P be a full-row rank matrix'. Over the whole solution set of Theorem 1's equations (solved directly "
        f"by vectorization) the generic rank of P is {generic}"
        + (
            ", so no solution satisfies the assumption: the thesis' own example violates it. "
            if generic < p
            else ": other solutions satisfy it. "
        )
        + "The proof of Theorem 1 never uses it, and the observer works (see the simulations)."
    )


def free_choice_dependencies(
    family, r_tilde: int, B, z1: str, z2: str, tol: float = SAME_VALUE_TOL
) -> dict[str, tuple]:
    """Which printed quantities are fixed by Theorem 1's equations, and which move with the
    free choices (rows 1..r̃ of the solution ↔ Z1, the others ↔ Z2)?

    Computed over the whole solution set of (3.16)–(3.19)/(6.16)–(6.18) (``family`` from
    :mod:`replication.direct`), not from the particular Z1 = Z2 = 0: a quantity whose
    block does not move along any homogeneous solution is unique.  J = T + N M is
    bilinear in the solution, so first- and second-order variations are both checked.
    """
    rt = r_tilde
    dirs = [family.direction(i) for i in range(family.null.shape[0])]
    base = family.member(np.zeros(family.null.shape[0]))

    def rows_moving(get):
        mv = set()
        for d in dirs:
            Dq = get(d)
            for i in range(Dq.shape[0]):
                if np.max(np.abs(Dq[i]), initial=0) > tol * family.scale:
                    mv.add(i)
        return mv

    def deps(rows, offset=0):
        out = []
        if any(r + offset < rt for r in rows):
            out.append(z1)
        if any(r + offset >= rt for r in rows):
            out.append(z2)
        return tuple(out)

    N = lambda d, a, b, c, e: d["N"][a:b, c:e]
    p = base["N"].shape[0]
    out = {
        "N11": deps(rows_moving(lambda d: N(d, 0, rt, 0, rt))),
        "N12": deps(rows_moving(lambda d: N(d, 0, rt, rt, p))),
        "N21": deps(rows_moving(lambda d: N(d, rt, p, 0, rt)), rt),
        "N22": deps(rows_moving(lambda d: N(d, rt, p, rt, p)), rt),
        "N": deps(rows_moving(lambda d: d["N"])),
    }
    for k in ("M", "T", "P", "Jd"):
        if k in base:
            out[k] = deps(rows_moving(lambda d, k=k: d[k]))
    out["H"] = deps(rows_moving(lambda d: d["P"] @ B))
    # J = T + N M: first order ΔT + ΔN M0 + N0 ΔM, second order ΔN_i ΔM_j
    first = rows_moving(lambda d: d["T"] + d["N"] @ base["M"] + base["N"] @ d["M"])
    second = set()
    for di in dirs:
        for dj in dirs:
            Dq = di["N"] @ dj["M"]
            second |= {i for i in range(Dq.shape[0]) if np.max(np.abs(Dq[i]), initial=0) > tol * family.scale}
    out["J"] = deps(first | second)
    return out


def n_block_claims(ch: str, des, ex, dep: dict) -> dict:
    """The claims on N of §3.4/§6.4: its blocks N11 … N22 and N itself (exact alongside),
    eig(N), and 'N22 Hurwitz but N not', with dependencies computed by
    :func:`free_choice_dependencies`."""
    from ..formatting import fmt_num

    law = "(3.16)-(3.19)" if ch == "ch3" else "(6.16)-(6.18)"
    unique = f"Unique: every solution of {law} has this value (computed over the whole solution set)."
    rt = des.r_tilde
    Nb, NX = des.N_blocks, ex["N"]
    blocks = {
        "N11": (slice(0, rt), slice(0, rt)),
        "N12": (slice(0, rt), slice(rt, None)),
        "N21": (slice(rt, None), slice(0, rt)),
        "N22": (slice(rt, None), slice(rt, None)),
        "N": (slice(None), slice(None)),
    }
    out = {
        f"{ch}.{k}": matrix_claim(Nb[r, c], NX[r, c], depends_on=dep[k], note=None if dep[k] else unique)
        for k, (r, c) in blocks.items()
    }
    eigN = np.linalg.eigvals(Nb)
    n12_fixed_zero = not dep["N12"] and np.allclose(Nb[:rt, rt:], 0)
    out[f"{ch}.eig_N"] = Recomputed(
        list(eigN), depends_on=tuple(dict.fromkeys(dep["N11"] + dep["N22"])) if n12_fixed_zero else dep["N"]
    )
    n22 = des.n22_eigenvalues
    out[f"{ch}.N_not_hurwitz"] = Recomputed(
        bool(np.all(n22.real < 0) and not np.all(eigN.real < 0)),
        display=f"eig N22 = {{{', '.join(fmt_num(x.real) for x in n22)}}}, max Re eig(N) = {fmt_num(max(eigN.real))}",
    )
    return out, unique
