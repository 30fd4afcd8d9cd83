"""§4.3: Theorems 2 and 3, their equivalences, the special cases (4.51)–(4.52) and the
reduction to Utkin's observer, tested on seeded random systems; and the PMSM model
steps (4.53)–(4.57a) re-derived with sympy.

Independent oracles: ``replication.direct`` solves Theorem 1's equations (4.17), (4.19)
by Kronecker vectorization, using none of Σ, Ψ or the rank conditions; for p − r̃ = 1 it
decides the existence of a Hurwitz N22 directly.
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from .. import linalg, random_systems
from ..claims import Recomputed
from ..claims.readings import READINGS
from ..conditions import Role
from ..families import FAMILIES
from ..formatting import fmt_matrix
from ..observers import unknown_input
from ..observers.partition import partition_L
from ..systems import UnknownInputSystem
from ..tolerances import DIRECT_RTOL
from ._common import campaign_line
from ._iff import TheoremConditions

__all__ = ["theorem_campaign", "theorem_claims", "special_case_claims", "model_claims"]

SEED, COUNT = 2008, 200
#: the two readings of "N22 is Hurwitz iff ..." (replication.claims.readings, question n22_hurwitz)
N22_ANY, N22_SOME = "n22.for_any_z2", "n22.some_z2"
assert {N22_ANY, N22_SOME} <= set(READINGS)


def _fmt(s: UnknownInputSystem) -> str:
    return f"A = {fmt_matrix(s.A)}, B = {fmt_matrix(s.B)}, C = {fmt_matrix(s.C)}, D = {fmt_matrix(s.D)}, L = {fmt_matrix(s.L)}"


def _draw(rng):
    n = int(rng.integers(2, 5))
    r = int(rng.integers(1, n + 1))
    p = int(rng.integers(1, n + 1))
    q = int(rng.integers(0, 3))
    rt = int(rng.integers(0, min(r, p) + 1))
    return random_systems.unknown_input_system(rng, n, q, r, p, rt), rt


def theorem_campaign(seed: int = SEED, count: int = COUNT) -> dict:
    """Theorem 2 and 3 on random systems (4.1): printed (4.45), (4.48) against the
    deciding forms (4.41), (4.43b) and the direct solution of (4.17), (4.19)."""
    rng = np.random.default_rng(seed)
    c1 = unknown_input.SPEC.thesis_labels[Role.SOLVABILITY]
    tally = {"systems": 0, f"{c1} holds": 0, f"{c1} fails": 0, "p - r~ = 1": 0}
    bad = {k: [] for k in ("first_rows", "equiv_2", "equiv_3", "thm2", "thm3", "n22", "thm3_any", "n22_any")}
    while tally["systems"] < count:
        s, rt = _draw(rng)
        if s is None:
            continue
        tally["systems"] += 1
        named = TheoremConditions.of(unknown_input.SPEC, s)
        d = FAMILIES[unknown_input.SPEC.kind].direct(s, rt)
        tally[f"{c1} {'holds' if named.printed(Role.SOLVABILITY).holds else 'fails'}"] += 1
        tally["p - r~ = 1"] += s.p - rt == 1
        _check_pair(s, rt, named, d, bad)
    return dict(tally=tally, bad=bad)


def _check_pair(s, rt, named, d, bad) -> None:
    """Theorems 2 and 3 ((4.45), (4.48)) against their deciding forms ((4.41), (4.43b)) and the oracle."""
    solvable = named.printed(Role.SOLVABILITY).holds
    thm3, detectable = named.printed(Role.DETECTABILITY).holds, named.deciding(Role.DETECTABILITY).holds
    if solvable != named.deciding(Role.SOLVABILITY).holds:
        bad["equiv_2"].append(s)
    if solvable != d.solvable:
        bad["thm2"].append(s)
    if _first_rows_fail(s):
        bad["first_rows"].append(s)
    if solvable and thm3 != detectable:
        bad["equiv_3"].append(s)
    hur = d.hurwitz_n22_exists(rt)
    if hur is not None and solvable:
        if thm3 != hur:
            bad["thm3"].append(s)
        if detectable != hur:
            bad["n22"].append(s)
        unstable = unstable_member(d, rt)  # read literally, "N22 is Hurwitz" must hold for every solution
        if unstable is not None:
            if thm3:
                bad["thm3_any"].append((s, unstable))
            if detectable:
                bad["n22_any"].append((s, unstable))


def unstable_member(d, rt: int) -> float | None:
    """For p − r̃ = 1: the N22 of a solution of (4.17), (4.19) (direct solve) that is not
    Hurwitz, or None when every solution has N22 < 0: N22 = N0_22 + Σ θ_i d_i is constant
    (then it is the particular one) or takes every value (then θ along the largest direction
    gives N22 = 1 · scale)."""
    if not d.solvable or d.N0.shape[0] - rt != 1:
        return None
    n0 = float(d.N0[rt:, rt:][0, 0])
    moving = [float(B.ravel()[0]) for B in d.N22_directions if np.max(np.abs(B)) > DIRECT_RTOL * d.scale]
    if moving:
        return float(d.scale)  # a member with N22 = +scale exists
    return n0 if n0 >= -DIRECT_RTOL * d.scale else None


def _first_rows_fail(s) -> bool:
    """(4.29c) unsolvable, i.e. rank [[L1 Ā, L1 D]; Σ] > rank Σ (the text says it never is)."""
    from ..observers.backends import FloatOps

    part = partition_L(s.L, s.C)
    sk = unknown_input.SPEC.skeleton(s, part.Q @ s.L, FloatOps())
    S, P1 = np.asarray(sk.Sigma), np.asarray(sk.Psi)[: part.r_tilde]
    return linalg.rank_decision(np.vstack([S, P1])).rank != linalg.rank_decision(S).rank


def theorem_claims(camp: dict) -> dict[str, Recomputed]:
    """The §4.3 theorem claims from one campaign; "N22 is Hurwitz iff" under both readings."""
    t, b = camp["tally"], camp["bad"]
    line = campaign_line(t)
    out = _theorem_claims(t, b, line)
    spec = unknown_input.SPEC
    for cid, cond, what, key in (
        ("ch4.thm3_iff", spec.thesis_labels[Role.DETECTABILITY], None, "thm3_any"),
        (
            "ch4.n22_iff_detectable",
            spec.deciding_labels[Role.DETECTABILITY],
            "the detectability of (F22, G2)",
            "n22_any",
        ),
    ):
        out[cid] = Recomputed.by_reading({N22_SOME: out[cid], N22_ANY: _literal_n22(b[key], cond, t, what or cond)})
    return out


def _literal_n22(witnesses, cond: str, tally, what: str) -> Recomputed:
    """'N22 is Hurwitz iff <cond>' read literally (for whichever solution, i.e. Z2): a system where
    <cond> holds and a solution of Theorem 1's equations has a non-Hurwitz N22 refutes it; ``what``
    names <cond> in the display."""
    if not witnesses:
        return Recomputed(True, display=f"no system where {what} holds has a solution with a non-Hurwitz N22")
    s, n22 = min(witnesses, key=lambda w: (w[0].n, w[0].p))
    return Recomputed(
        False,
        display=f"{len(witnesses)} of {tally['systems']} random systems: {what} holds (given (4.45)) and a "
        f"solution of (4.17), (4.19) has N22 = {n22:.3g} ≥ 0",
        counterexample=f"{_fmt(s)}: {what} holds, yet the solution of (4.17), (4.19) with N22 = {n22:.3g} (another Z2 "
        "in (4.43b)) is not Hurwitz: N22 is a function of the free Z2",
        checked_by=(
            f"{cond} decided on Σ (replication.observers.unknown_input.conditions)",
            "direct vectorized solve of (4.17), (4.19) (replication.direct): the affine family of N22",
        ),
        witness={"A": s.A, "B": s.B, "C": s.C, "D": s.D, "L": s.L, "condition": cond, "n22": n22},
    )


def _theorem_claims(t, b, line) -> dict[str, Recomputed]:
    spec = {
        "ch4.always_solvable_4_29c": ("first_rows", "(4.29c) solvable on every random system"),
        "ch4.equiv_4_45_4_41": ("equiv_2", "(4.45) and (4.41) agree"),
        "ch4.thm2_iff": ("thm2", "(4.45) holds exactly when (4.17), (4.19) have a solution (direct vectorized solve)"),
        "ch4.equiv_4_48_detectability": ("equiv_3", "given (4.45), (4.48) agrees with detectability of (F22, G2)"),
        "ch4.thm3_iff": ("thm3", "given (4.45), (4.48) holds exactly when a Hurwitz N22 exists (direct, p - r~ = 1)"),
        "ch4.n22_iff_detectable": ("n22", "given (4.45), (F22, G2) is detectable exactly when a Hurwitz N22 exists"),
    }
    out = {}
    for cid, (key, what) in spec.items():
        fails = b[key]
        out[cid] = Recomputed(
            not fails,
            display=f"{what}: {len(fails)} disagreement(s) on {t['systems']} random systems ({line})",
            counterexample=_fmt(fails[0]) if fails else None,
            note=None if not fails else f"{len(fails)} counterexample(s) among {t['systems']}.",
        )
    return out


# ------------------------------------------------------------ special cases
def _special_systems(rng, with_D: bool, count: int = 60):
    out = []
    while len(out) < count:
        n = int(rng.integers(2, 5))
        r = int(rng.integers(1, n + 1))
        q = int(rng.integers(1, 3)) if with_D else 0
        m = int(rng.integers(1, 4))
        A = rng.integers(-2, 3, (n, n)).astype(float)
        B = rng.integers(-2, 3, (n, m)).astype(float)
        C = np.hstack([np.eye(r), np.zeros((r, n - r))])
        D = rng.integers(-2, 3, (n, q)).astype(float) * (rng.random((n, q)) < 0.6)
        if with_D and not np.any(D):
            continue
        out.append(UnknownInputSystem.from_matrices(A, B, C, D, np.eye(n)))
    return out


def special_case_claims(seed: int = SEED) -> dict[str, Recomputed]:
    """L = I: (4.45)/(4.48) with L2 = I against (4.51) and (4.52) as printed and with n + q;
    L = I, D = 0: Theorems 2 and 3 and the Utkin reduction."""
    rng = np.random.default_rng([seed, 4])
    sys_d = _special_systems(rng, with_D=True)
    bad51, bad52, bad52q, tried52, undecided = [], [], [], 0, 0
    for s in sys_d:
        c = {x.label: _decision(x) for x in unknown_input.special_case_conditions(s)}
        if None in c.values():  # a side not decided reliably: not counted either way
            undecided += 1
            continue
        if c["(4.45) with L2 = I"] != c["(4.51)"]:
            bad51.append(s)
        # (4.52) is the observability condition of [25], [65], stated there for D of full
        # column rank (redundant unknown inputs removed); Chapter 4 does not assume it
        if c["(4.51)"] and np.linalg.matrix_rank(s.D) == s.q:
            tried52 += 1
            if c["(4.48) with L2 = I"] != c["(4.52) as printed"]:
                bad52.append(s)
            if c["(4.48) with L2 = I"] != c["(4.52) with n + q"]:
                bad52q.append(s)
    out = {"ch4.matching_4_51": _special(bad51, len(sys_d) - undecided, "(4.45) with L2 = L = I agrees with (4.51)")}
    smallest = sorted(bad52, key=lambda s: (s.n, s.B.shape[1]))
    out["ch4.observability_4_52"] = Recomputed(
        not bad52,
        display=f"given (4.51) and rank D = q, on {tried52} of {len(sys_d)} random systems ({undecided} "
        f"not decided reliably): (4.48) with L2 = I agrees with (4.52) as printed ('= n + m') on "
        f"{tried52 - len(bad52)}, with n + q on {tried52 - len(bad52q)}",
        counterexample=_fmt(smallest[0]) + f" (m = {smallest[0].B.shape[1]} known inputs, q = {smallest[0].q})"
        if smallest
        else None,
        correction=None
        if bad52q
        else "(4.52) reads Rank [sI - A, D; C, 0] = n + q (q unknown inputs, D of full "
        "column rank as in [25], [65]), not n + m",
        note="As printed the target rank n + m counts the known inputs; the condition holds with n + q for D of full "
        "column rank, which Chapter 4 does not assume (with rank D < q the normal rank is at most n + rank D, "
        "so '= n + q' fails although an observer may exist).",
    )
    out["ch4.utkin_reduction"] = utkin_reduction_claim(rng)
    return out


def _decision(c):
    """A condition's decision: exact when there is one, floating point when reliable, else None."""
    return c.exact_holds if c.exact_holds is not None else c.holds if c.reliable else None


def _special(bad, total, what) -> Recomputed:
    return Recomputed(
        not bad,
        display=f"{what}: {len(bad)} disagreement(s) on {total} random systems with L = I",
        counterexample=_fmt(bad[0]) if bad else None,
    )


def utkin_reduction_claim(rng) -> Recomputed:
    """L = I, D = 0, C = [I 0], (C, A) detectable: Theorems 2 and 3 hold, and the attainable
    N22 are those of the reduced-order (Utkin in sliding mode) observer A22 − K A12: the
    same fixed modes, the rest placeable."""
    systems = [
        s
        for s in _special_systems(rng, with_D=False, count=80)
        if linalg.detectability(s.A, s.C).detectable and s.r < s.n
    ]
    bad = []
    for s in systems:
        named = TheoremConditions.of(unknown_input.SPEC, s)
        exists = named.deciding(Role.SOLVABILITY).holds and named.deciding(Role.DETECTABILITY).holds
        d = unknown_input.design(s) if exists else None
        r = s.r
        pl = linalg.place_output_injection(s.A[r:, r:], s.A[:r, r:])
        if d is None or not _same_modes(d.fixed_modes, pl.fixed_modes):
            bad.append(s)
    return Recomputed(
        not bad,
        display=f"{len(systems) - len(bad)} of {len(systems)} random systems (L = I, D = 0, "
        "C = [I 0], (C, A) detectable): both theorems hold and N22's fixed modes equal "
        "those of A22 - K A12",
        counterexample=_fmt(bad[0]) if bad else None,
    )


def _same_modes(a, b) -> bool:
    a, b = sorted(a, key=lambda z: (z.real, z.imag)), sorted(b, key=lambda z: (z.real, z.imag))
    return len(a) == len(b) and all(abs(x - y) <= 1e-8 * max(1, abs(x)) for x, y in zip(a, b))


# ----------------------------------------------------------- the PMSM model
def model_claims() -> dict[str, Recomputed]:
    """(4.53) → (4.54) → (4.56) → (4.57a) with sympy, term by term."""
    Rs, Ld, Lq, psi, J, B, n_p = sp.symbols("R_s L_d L_q psi_m J_m B_m n_p", positive=True)
    i_d, i_q, w, u_d, u_q, ud1, uq1, Tl = sp.symbols("i_d i_q omega u_d u_q u1_d u1_q T_l")
    e453 = [-Rs / Ld * i_d + w * Lq / Ld * i_q + u_d / Ld, -Rs / Lq * i_q + w * Ld / Lq * i_d - w * psi / Lq + u_q / Lq]
    e454 = [-Rs / Ld * i_d + Lq / Ld * w * i_q + u_d / Ld, -Ld / Lq * w * i_d - Rs / Lq * i_q - psi / Lq * w + u_q / Lq]
    diff = [sp.simplify(a - b) for a, b in zip(e453, e454)]
    out = {
        "ch4.eq_4_54_from_4_53": Recomputed(
            all(x == 0 for x in diff),
            display=f"(4.54a) - (4.53a) = {diff[0]}, (4.54b) - (4.53b) = {diff[1]}",
            counterexample=None
            if all(x == 0 for x in diff)
            else "(4.53b) carries +ω L_d i_d/L_q, (4.54b) -(L_d/L_q) ω i_d",
            note="The ω i_d term changes sign between (4.53b) and (4.54b) (the standard model has the minus sign of (4.54b)).",
        )
    }
    dec = [
        sp.simplify(e454[0].subs(u_d, ud1 - Lq * w * i_q) - (-Rs / Ld * i_d + ud1 / Ld)),
        sp.simplify(e454[1].subs(u_q, uq1 + Ld * w * i_d) - (-Rs / Lq * i_q - psi / Lq * w + uq1 / Lq)),
    ]
    out["ch4.decoupling_4_55"] = Recomputed(
        all(x == 0 for x in dec), display=f"(4.54) with (4.55) minus (4.56a,b): {dec[0]}, {dec[1]}"
    )
    Tm = sp.Rational(3, 2) * n_p * psi * i_q
    w_dot = -B / J * w + Tm / J - Tl / J
    row3 = [sp.simplify(w_dot.diff(v)) for v in (i_d, i_q, w)]
    ok = row3 == [0, sp.Rational(3, 2) * n_p * psi / J, -B / J] and sp.simplify(w_dot.diff(Tl) + 1 / J) == 0
    out["ch4.eq_4_57a_from_4_56"] = Recomputed(
        ok, display=f"third row of (4.57a) from (4.56c,d): {row3}, T_l: {w_dot.diff(Tl)}"
    )
    return out
