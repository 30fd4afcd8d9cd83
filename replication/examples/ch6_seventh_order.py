"""§6.4: the 7th-order descriptor example, the Theorem 2 / Corollary claims of §6.3, and
(beyond the thesis) a simulation of the descriptor system itself with unknown inputs.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from .. import direct, random_systems
from ..claims import Recomputed
from ..conditions import Form, Role
from ..errors import InvalidSystem
from ..families import FAMILIES
from ..formatting import fmt_complex, fmt_exact, fmt_num
from ..observers import descriptor
from ..observers import descriptor_corollaries as cor
from ..simulate.sliding import simulate_sliding
from ..systems import DescriptorSystem
from ..tolerances import ODE_ATOL, ODE_RTOL, SAME_VALUE_TOL
from ._common import (
    Assumption,
    ChapterResult,
    FigureSpec,
    campaign_line,
    cond_claim,
    error_simulation,
    exact_agreement_finding,
    fmt_matrix,
    free_choice_dependencies,
    matrix_claim,
    n_block_claims,
    p_rank_finding,
    sliding_claims,
)
from ._iff import TheoremConditions, theorem_record

__all__ = [
    "GAMMA1",
    "E0",
    "u",
    "d_unknown",
    "system",
    "theorem_campaign",
    "corollary_campaign",
    "fmt_system",
    "plant_simulation",
    "thesis_design",
    "run",
    "design_claims",
    "theorem_claims",
    "corollary_claims",
    "findings",
    "standing_counterexample",
]


#: §6.4: A, B, C, E, L as printed
DATA = dict(
    A=[[-2, 4, -1, 7, 0, -1, -3], [1, -5, 0, -3, -1, -2, -1], [-1, -7, 0, -8, -1, 1, 3], [0, -6, -2, -4, -2, -2, -1]],
    B=[[1], [-1], [2], [3]],
    C=[[1, 0, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0, 0], [0, 0, 1, 0, 0, 0, 0]],
    E=[[0, -1, 1, -2, -1, 0, 1], [0, 0, -2, 1, 0, 1, 1], [1, 0, -2, 3, 2, 0, -1], [-3, -2, -2, 1, 2, 1, 0]],
    L=[[1, 3, 5, 0, 0, 0, 0], [2, 0, -1, 1, 1, 0, 0]],
)
GAMMA1 = 0.3
E0 = np.array([1.0, 1.0])
T_END, H_STEP = 10.0, 1e-3
CAMPAIGN_SEED, CAMPAIGN_SIZE = 2008, 250
AU_SEEDS = (1, 2, 3)


def u(t):
    return np.array([np.sin(0.5 * t)])


def d_unknown(t):
    """The free (unknown-input) coordinates ξ2 of the descriptor variable: a sinusoid, a
    step at t = 2 s and a slow cosine (assumption ch6.plant)."""
    return np.array([np.sin(2.0 * t), 1.0 if t >= 2.0 else 0.0, 0.5 * np.cos(0.7 * t)])


ASSUMPTIONS = [
    Assumption(
        "ch6.Au",
        "A_u = E⁺A, the minimum-norm solution of A = E A_u (6.25).",
        "Every solution is E⁺A + (I − E⁺E)Y. The solution set of (6.16)–(6.18) does not depend on Y; the report "
        "recomputes the example with three random Y (see Beyond the thesis) to show whether the printed "
        "intermediate quantities do.",
    ),
    Assumption(
        "ch6.pinv",
        "L⁺ and Σ⁺ are Moore–Penrose inverses.",
        "The thesis says only 'generalized matrix inverse'; F11…F22, G1, G2 belong to the parametrization "
        "X = ΨΣ⁺ + Z(I − ΣΣ⁺) and depend on it.",
    ),
    Assumption(
        "ch6.Z1",
        "Z1 = 0 (the thesis' choice, §6.4).",
        "Which printed quantities Z1 moves is computed over the whole solution set of (6.16)–(6.18).",
    ),
    Assumption(
        "ch6.Z2",
        "Z2 = 0 (printed in §6.4).",
        "G2 = 0, so N22 = F22 = −1 for every Z2; other blocks may move (computed).",
    ),
    Assumption(
        "ch6.e0",
        "Fig. 6.1 starts from e(0) = (1, 1) and runs 10 s with step 1 ms.",
        "The thesis gives neither the initial error nor the horizon.",
    ),
    Assumption(
        "ch6.plant",
        "Full simulation: x = V1 ξ1 + V2 ξ2 with V1, V2 orthonormal bases of the row space and the "
        "null space of E (SVD); ξ2(t) = (sin 2t, step at 2 s, 0.5 cos 0.7t) is the unknown input; u(t) = sin(t/2); "
        "ξ1(0) = (1, −1, 0.5, 0); observer started so that e(0) = (1, 1).",
        "E is 4×7, so E x' = A x + B u fixes only the component of x' in the row space of E; the 3 free "
        "directions (the null space of E) are where the unknown input enters. The thesis does not simulate "
        "the plant, so every signal here is a declared choice.",
    ),
]

#: A counterexample to the printed Theorem 2 that satisfies the standing assumptions of §6.2
#: (E = [I_n 0], Rank W = q, Rank C = r, minimum phase): found in the transcription audit of
#: this suite; every property is recomputed in ``standing_counterexample``.
STANDING_CEX = dict(
    Abar=[[0, 0, -3], [-3, -2, 1], [2, 3, -2]],
    D=[[0], [-3], [3]],
    Cbar=[[2, 3, 2], [3, -2, -2]],
    W=[[2], [0]],
    L=[[3, -1, -1, 3]],
    B=[[1], [0], [0]],
)


def system() -> DescriptorSystem:
    return DescriptorSystem.from_matrices(**DATA)


# ------------------------------------------------------------- campaigns
def theorem_campaign(seed=CAMPAIGN_SEED, count=CAMPAIGN_SIZE) -> dict:
    """Theorem 2 on random descriptor systems: printed (6.23), (6.24), (6.48) against
    the solvability / detectability the algorithm needs and a direct vectorized solution."""
    rng = np.random.default_rng(seed)
    S, D = Role.SOLVABILITY, Role.DETECTABILITY
    tally = {"systems": 0, "observer exists": 0, "no observer": 0}
    bad = {"equiv_1": [], "equiv_1_derived": [], "equiv_2": [], "equiv_2_corrected": [], "iff": [], "iff_literal": []}
    while tally["systems"] < count:
        N = int(rng.integers(2, 6))
        n = int(rng.integers(1, N + 1))
        r = int(rng.integers(1, N + 1))
        p = int(rng.integers(1, N + 1))
        rt = int(rng.integers(0, min(r, p) + 1))
        s = random_systems.descriptor(rng, n, N, r, p, rt)
        if s is None:
            continue
        tally["systems"] += 1
        named = TheoremConditions.of(descriptor.SPEC, s)
        dd = FAMILIES[descriptor.SPEC.kind].direct(s, rt)
        rec = theorem_record(named, dd, rt)
        solvable, detectable = named.printed(S).holds, named.printed(D).holds  # (6.23), (6.24)
        exists = named.deciding(S).holds and named.deciding(D).holds
        tally["observer exists" if exists else "no observer"] += 1
        if solvable != named.other(S, Form.PRINTED).holds:  # (6.48) as printed
            bad["equiv_1"].append(s)
        if not rec["solvability"]:
            bad["equiv_1_derived"].append(s)
        if solvable:
            if not rec["detectability"]:
                bad["equiv_2"].append(s)
            if named.other(D, Form.CORRECTED).holds != named.deciding(D).holds:
                bad["equiv_2_corrected"].append(s)
        if (solvable and detectable) != dd.solvable:  # Theorem 2 as printed: solvability only
            bad["iff_literal"].append(s)
        if rec["iff"] is False:
            bad["iff"].append(s)
    return dict(tally=tally, bad=bad)


def corollary_campaign(case: int, seed=CAMPAIGN_SEED, count=120) -> dict:
    """A special case of §6.3 on random systems (6.1): printed corollary vs existence
    (solvability (6.48) and detectability (6.52)) vs the corrected statement."""
    rng = np.random.default_rng([seed, case])
    S, D = Role.SOLVABILITY, Role.DETECTABILITY
    tally = {"systems": 0, "observer exists": 0, "no observer": 0}
    bad_printed, bad_corrected = [], []
    while tally["systems"] < count:
        n = int(rng.integers(1, 4))
        q = int(rng.integers(1, 3))
        r = int(rng.integers(q, n + q + 1))
        s = random_systems.unknown_input(rng, n, q, r, case, w_deficient=case < 3 and rng.random() < 0.25)
        if s is None:
            continue
        tally["systems"] += 1
        named = TheoremConditions.of(descriptor.SPEC, s)
        exists = named.deciding(S).holds and named.deciding(D).holds
        tally["observer exists" if exists else "no observer"] += 1
        printed = {1: cor.corollary1_printed, 2: cor.corollary2_printed, 3: cor.corollary3_printed}[case](s)
        if all(x.holds for x in printed) != exists:
            bad_printed.append(s)
        if case < 3 and all(x.holds for x in cor.corrected_special_case_1_2(s)) != exists:
            bad_corrected.append(s)
    return dict(
        tally=tally, bad_printed=_smallest(bad_printed), bad_corrected=bad_corrected, n_bad_printed=len(bad_printed)
    )


def _smallest(systems):
    return sorted(systems, key=lambda s: (s.N, s.r, s.p, int(np.count_nonzero(s.A))))


def fmt_system(s: DescriptorSystem) -> str:
    return f"E = {fmt_matrix(s.E)}, A = {fmt_matrix(s.A)}, C = {fmt_matrix(s.C)}, L = {fmt_matrix(s.L)}"


# ------------------------------------------------------------- simulation
def plant_simulation(des, t_end=T_END, h=H_STEP) -> dict:
    """E x' = A x + B u with x = V1 ξ1 + V2 ξ2(t) (ξ2 = the unknown input), and the observer (6.3)."""
    s = des.system
    _, _, Vt = np.linalg.svd(s.E)
    V1, V2 = Vt[: s.n].T, Vt[s.n :].T
    EV1inv = np.linalg.inv(s.E @ V1)
    F1, F2 = EV1inv @ s.A @ V1, EV1inv @ s.A @ V2
    B1 = EV1inv @ s.B
    rhs = lambda t, x1: F1 @ x1 + F2 @ d_unknown(t) + B1 @ u(t)
    segs = []
    x1 = np.array([1.0, -1.0, 0.5, 0.0])
    for a, b in ((0.0, 2.0), (2.0, t_end)):  # the step of ξ2 at t = 2 s
        sol = solve_ivp(rhs, (a, b), x1, method="DOP853", rtol=ODE_RTOL, atol=ODE_ATOL, dense_output=True)
        segs.append((a, b, sol.sol))
        x1 = sol.y[:, -1]

    def x_of(t):
        for a, b, f in segs:
            if t <= b or b == t_end:
                return V1 @ f(min(max(t, a), b)) + V2 @ d_unknown(t)
        raise ValueError(t)

    def x_many(ts):
        return np.array([x_of(t) for t in np.atleast_1d(ts)])

    y = lambda t: s.C @ x_of(t)
    KM_G = des.K @ des.M - des.G
    xi0 = s.L @ x_of(0.0) - des.M @ y(0.0) + des.Q.T @ E0
    w_many = lambda ts: x_many(ts) @ s.C.T @ des.J.T + np.array([u(t) for t in ts]).reshape(len(ts), -1) @ des.H.T
    obs = simulate_sliding(
        des.N,
        des.Gamma,
        des.K,
        xi0,
        t_end,
        h,
        w=lambda t: w_many([t])[0],
        c=lambda t: KM_G @ y(t),
        w_many=w_many,
        c_many=lambda ts: x_many(ts) @ s.C.T @ KM_G.T,
    )
    X = x_many(obs.t)
    Z, Y = X @ s.L.T, X @ s.C.T
    zhat = obs.x + Y @ des.M.T
    return dict(t=obs.t, z=Z, zhat=zhat, e=zhat - Z, obs=obs, eig_plant=np.linalg.eigvals(F1), V2=V2)


# ------------------------------------------------------------------ run
def thesis_design(sys_=None):
    """The design with the thesis' choices (its Z1, its sliding gain), for the system as printed."""
    sys_ = system() if sys_ is None else sys_
    return descriptor.design(sys_, Z1=np.zeros((1, 10)), sliding_gain=GAMMA1)


def run() -> ChapterResult:
    """Every claim of Chapter 6, its assumptions, figures and findings."""
    sys_ = system()
    des = thesis_design(sys_)
    ex = descriptor.exact_design(sys_)
    conds = {c.label: c for c in descriptor.conditions(sys_, exact=True)}
    sim = error_simulation(des, E0, T_END, H_STEP)
    rc = design_claims(sys_, des, ex, conds)
    rc.update(sliding_claims("ch6", "fig61", des, sim, E0, T_END, "ch6.e0"))
    rc.update(theorem_claims(conds))
    rc.update(corollary_claims())
    full = plant_simulation(des)
    return ChapterResult(
        "ch6",
        "Chapter 6: descriptor systems (§6.3, §6.4)",
        rc,
        ASSUMPTIONS,
        FIGURES,
        findings(sys_, des, ex, conds, full),
        data=dict(error=sim, full=full, design=des),
    )


def design_claims(sys_, des, ex, conds) -> dict[str, Recomputed]:
    """Every quantity printed in §6.4, recomputed (float and exact)."""
    rc: dict[str, Recomputed] = {}
    rc["ch6.order"] = Recomputed(
        np.array([[float(sys_.N)]]),
        display=f"{sys_.N}: descriptor variable of dimension n + q = {sys_.N}, with only "
        f"rank E = {np.linalg.matrix_rank(sys_.E)} differential equations and "
        f"{sys_.N - np.linalg.matrix_rank(sys_.E)} free directions",
    )
    rc["ch6.G"] = matrix_claim(des.G, ex["G"])
    rc["ch6.K"] = matrix_claim(des.K)
    rc["ch6.cond_6_23"] = cond_claim(conds["(6.23)"])
    rc["ch6.cond_6_24"] = cond_claim(conds["(6.24)"])
    for k in ("F22", "G2", "F21", "G1"):
        rc[f"ch6.{k}"] = matrix_claim(getattr(des, k), ex[k], depends_on=("ch6.Au", "ch6.pinv"))
    rc["ch6.Z1"] = matrix_claim(des.Z1, ex["Z1"])
    rc["ch6.Z2"] = matrix_claim(des.Z2, ex["Z2"])
    rc["ch6.cond_6_52"] = cond_claim(conds["(6.52)"])
    dep = free_choice_dependencies(direct.descriptor_direct(sys_, des.r_tilde), des.r_tilde, sys_.B, "ch6.Z1", "ch6.Z2")
    nclaims, unique = n_block_claims("ch6", des, ex, dep)
    rc.update(nclaims)
    for k in ("J", "H"):
        rc[f"ch6.{k}"] = matrix_claim(getattr(des, k), ex[k], depends_on=dep[k], note=None if dep[k] else unique)
    rc["ch6.dim_e"] = matrix_claim([[des.r_tilde, sys_.p - des.r_tilde]])
    return rc


def theorem_claims(conds) -> dict[str, Recomputed]:
    """Theorem 2 and its proof, on the §6.4 system and on random systems."""
    rc: dict[str, Recomputed] = {}
    camp = theorem_campaign()
    tl = campaign_line(camp["tally"])
    b = camp["bad"]
    named = TheoremConditions(descriptor.SPEC, tuple(conds.values()))
    c623, c648 = (
        named.printed(Role.SOLVABILITY),
        named.other(Role.SOLVABILITY, Form.PRINTED),
    )  # (6.23), (6.48) as printed
    rc["ch6.equiv_6_23_6_48"] = Recomputed(
        c623.holds == c648.holds and not b["equiv_1"],
        display=f"§6.4: (6.23) {'holds' if c623.holds else 'fails'}, (6.48) as printed "
        f"{'holds' if c648.holds else 'fails'} (rank {c648.lhs_rank} vs {c648.rhs_rank}); random systems: "
        f"{len(b['equiv_1'])} disagreements",
        counterexample=(
            "the thesis' own §6.4 system: (6.23) holds, (6.48) as printed fails"
            if c623.holds != c648.holds
            else (fmt_system(b["equiv_1"][0]) if b["equiv_1"] else None)
        ),
        note=(
            "(6.48) as printed has a row [L2 0] in its left-hand side, which the rank test of the line before it "
            "(Rank [Psi2; Sigma] = Rank Sigma) does not have. In that form the equivalence holds: "
            f"{len(b['equiv_1_derived'])} disagreement(s) between (6.23), Rank [Psi2; Sigma] = Rank Sigma and a "
            f"direct vectorized solution of (6.16)-(6.18) on {camp['tally']['systems']} random systems ({tl})."
        ),
    )
    cex2 = _smallest(b["equiv_2"])
    std = standing_counterexample()
    std_text = (
        f"{std['text']} (it satisfies the standing assumptions of §6.2: E = [I 0], Rank W = q, "
        f"Rank [sE - A; C] = n + q for Re s >= 0: {'yes' if std['standing'] else 'NO'}; the direct solution of "
        f"(6.16)-(6.18) is unique with N = {std['N_direct']}). Smallest random one: "
    )
    checks = _standing_checks(std)
    rc["ch6.equiv_6_24_6_52"] = Recomputed(
        not b["equiv_2"],
        display=f"{len(b['equiv_2'])} of the random systems with (6.23) have (6.24) != (6.52)",
        counterexample=(std_text + _describe_cex(cex2[0])) if cex2 and checks else None,
        checked_by=checks,
        witness=_system_witness(std["system"]),
        note=(
            "(6.24) as printed contains the row [L2 0] in its left-hand side; subtracting s times it from the first "
            "row removes s, so its rank does not depend on s and the condition is equivalent to (6.23): it does not "
            "test detectability. Without that row (the corrected (6.24), as in (3.25)) it agrees with (6.52) on all "
            f"random systems ({len(b['equiv_2_corrected'])} disagreements). The design uses the corrected form."
        ),
    )
    rc["ch6.thm2_iff"] = Recomputed.by_reading(
        {
            "ch6.reading.thm2_solvability": _thm2_solvability(camp),
            "ch6.reading.thm2_hurwitz": _thm2_hurwitz(camp, std_text, checks, std),
        }
    )
    return rc


def _thm2_solvability(camp: dict) -> Recomputed:
    """Theorem 2 read as printed: (6.23) and (6.24) against a direct solution of (6.16)-(6.18), any N22."""
    b, n = camp["bad"], camp["tally"]["systems"]
    return Recomputed(
        not b["iff_literal"],
        display=f"(6.23) and (6.24) as printed against a direct vectorized solution of (6.16)-(6.18): "
        f"{len(b['iff_literal'])} disagreement(s) on {n} random systems",
        counterexample=_describe_cex(_smallest(b["iff_literal"])[0]) if b["iff_literal"] else None,
        note="(6.24) as printed is equivalent to (6.23) (see ch6.equiv_6_24_6_52), which is the solvability "
        "condition; solvability is decided independently by replication.direct.",
    )


def _thm2_hurwitz(camp: dict, std_text: str, checks: tuple, std: dict) -> Recomputed:
    """Theorem 2 read with N22 Hurwitz (6.15), as its proof uses it, against a direct solution."""
    b, n = camp["bad"], camp["tally"]["systems"]
    cex3 = _smallest(b["iff"])
    return Recomputed(
        not b["iff"],
        display=f"{len(b['iff'])} random systems (p - r~ = 1) where (6.23) and (6.24) hold but no Hurwitz N22 exists"
        if b["iff"]
        else "printed conditions agree with a direct solution on all random systems",
        counterexample=(std_text + _describe_cex(cex3[0])) if cex3 and checks else None,
        checked_by=checks,
        witness=_system_witness(std["system"]),
        note="The proof says Condition 2 'provides the necessary and sufficient condition for matrix N22 to be "
        "Hurwitz', as the Ch. 3 twin's 'while ensuring (3.15)'. Existence checked independently by a direct "
        "vectorized solution of (6.16)-(6.18) (replication.direct), whose attainable N22 (p - r~ = 1) is either a "
        "constant or any real number. With the corrected (6.24) (no row [L2 0]), Theorem 2 has "
        f"{len(b['equiv_2_corrected'])} disagreement(s) on the same {n} random systems (see ch6.equiv_6_24_6_52).",
    )


def corollary_claims() -> dict[str, Recomputed]:
    """Corollaries 1-3 (the special cases of §6.3) as printed, against existence."""
    rc: dict[str, Recomputed] = {}
    for case, cid, names in (
        (1, "ch6.cor1", "(6.58), (6.59)"),
        (2, "ch6.cor2", "(6.65), (6.66)"),
        (3, "ch6.cor3", "(6.72), (6.73)"),
    ):
        cc = corollary_campaign(case)
        cex = cc["bad_printed"][0] if cc["bad_printed"] else None
        corrected = (
            ""
            if case == 3
            else f" Corrected statement (derived with the corrected (6.24)): Rank W = q and Rank [sE - A; C] = n + q "
            f"for all Re s >= 0; it agrees with the existence of the observer on all {cc['tally']['systems']} "
            f"systems ({len(cc['bad_corrected'])} disagreements)."
        )
        why = {
            1: "(6.59) asks Rank(sI - A_u) = Rank(W) - q <= 0, which a nonzero pencil never satisfies, so as printed "
            "Corollary 1 says no observer ever exists.",
            2: "(6.66) asks a rank to equal Rank(W) - q <= 0, impossible: as printed it says no observer ever exists.",
            3: "Corollary 3's Condition 2 (after (6.72)) has no [L2 0] row: it is what the corrected (6.24) reduces "
            "to, not the printed one; the printed (6.24) would add that row.",
        }[case]
        built = _constructive_check(cex) if cex is not None else None
        rc[cid] = Recomputed(
            cc["n_bad_printed"] == 0,
            checked_by=()
            if not built
            else (
                f"the printed {names} and the existence conditions (6.48), (6.52) decided on the counterexample "
                "(floating point and exact)",
                f"a self-verified design for it (replication.observers.descriptor.design: residuals and N22 checked; "
                f"eig N22 = {built})",
            ),
            display=f"printed {names} vs existence: {cc['n_bad_printed']} disagreement(s) on {cc['tally']['systems']} "
            f"random systems of Special Case {case} ({campaign_line(cc['tally'])})",
            counterexample=_describe_cex(cex) if cex is not None and built else None,
            note=why + corrected,
            witness=_system_witness(cex) if cex is not None else None,
            correction=None
            if case != 3
            else (
                "(6.73) as printed contains Q_u2 − Q1⁻¹Q_u1, which does not conform "
                "(Q_u2 is (r−q)×(n+q), Q1⁻¹Q_u1 is (n+q)×(n+q)); evaluated with "
                "Q_u2 − Q2 Q1⁻¹ Q_u1 as in (6.72)"
            ),
        )
    return rc


def _system_witness(s: DescriptorSystem) -> dict:
    """A counterexample system as data (E, A, B, C, L) for an independent re-check."""
    return {k: np.asarray(getattr(s, k), dtype=float) for k in ("E", "A", "B", "C", "L")}


def _constructive_check(s: DescriptorSystem):
    """A second computation of 'an observer exists' for a corollary's counterexample: the design
    itself, which verifies its Theorem 1 residuals and N22 (its eigenvalues as text), or False when
    it is refused (then the two computations disagree and nothing is shown)."""
    from ..errors import NumericallyUnreliable, ObserverDoesNotExist

    try:
        d = descriptor.design(s)
    except (ObserverDoesNotExist, NumericallyUnreliable):
        return False
    return "{" + ", ".join(fmt_complex(z) for z in sorted(d.n22_eigenvalues, key=lambda z: (z.real, z.imag))) + "}"


def findings(sys_, des, ex, conds, full) -> list[str]:
    """The paragraphs 'beyond the thesis' (computed numbers only)."""
    return [
        _au_finding(sys_, des),
        _unprinted_finding(des, ex),
        f"**Full simulation with unknown inputs.** The descriptor variable is x = V1 ξ1 + V2 ξ2 with V1, V2 "
        f"orthonormal bases of the row space and the null space of E (dimensions 4 and 3); E x' = A x + B u fixes "
        f"ξ1' = (E V1)⁻¹(A V1 ξ1 + A V2 ξ2 + B u) and leaves ξ2 free: it is the unknown input. With the declared "
        f"ξ2(t), the observer (6.3) sees only y and u; sliding starts at t = {fmt_num(full['obs'].reaching_times[0])} s "
        f"and ||ẑ − z|| at 10 s is {np.linalg.norm(full['e'][-1]):.1e} (max |z| over the run: "
        f"{fmt_num(np.abs(full['z']).max(), 3)}; eigenvalues of the ξ1 dynamics: "
        f"{', '.join(fmt_complex(z) for z in sorted(full['eig_plant'], key=lambda z: (z.real, z.imag)))}). "
        f"The functional z = L x contains unknown-input components (L V2 = {fmt_matrix(sys_.L @ full['V2'])}).",
        p_rank_finding(des, "§6.4", direct.descriptor_direct(sys_, des.r_tilde)),
        _e_form_finding(sys_),
        exact_agreement_finding(conds.values(), "§6.4"),
    ]


FIGURES = [
    FigureSpec(
        "fig6_1",
        "Figure 6.1 regenerated: error trajectories e_y(t), e_1(t) of the §6.4 observer with "
        "Γ1 = −0.3, against time and in the (e_y, e_1) plane; the dot marks the reaching time.",
        ("ch6.fig61_finite_time", "ch6.thm1_reaching_bound", "ch6.fig61_convergence", "ch6.N_not_hurwitz"),
        ("ch6.e0",),
    ),
    FigureSpec(
        "fig6_plant",
        "Beyond the thesis: the descriptor system of §6.4 driven by unknown inputs in the null "
        "space of E, with the observer (6.3): z(t), ẑ(t) and the estimation error.",
        ("ch6.fig61_convergence",),
        ("ch6.plant",),
    ),
]


def _describe_cex(s: DescriptorSystem) -> str:
    """A counterexample with its matrices and, where the exact design applies, the exact
    F22 and G2 (G2 = 0 means N22 = F22 for every Z2)."""
    named = TheoremConditions.of(descriptor.SPEC, s, exact=True)
    c623, c624 = named.printed(Role.SOLVABILITY), named.printed(Role.DETECTABILITY)
    c652 = named.deciding(Role.DETECTABILITY)
    text = (
        f"{fmt_system(s)}: {c623.label} {'holds' if c623.holds else 'fails'}, {c624.label} as printed "
        f"{'holds' if c624.holds else 'fails'}"
        + (" (exactly)" if c624.exact_holds else "")
        + f", {c652.label} {'holds' if c652.holds else 'fails'}"
    )
    try:
        ex = descriptor.exact_design(s)
    except (InvalidSystem, ValueError):
        return text + f" ({c652.detail})"
    g2_zero = all(x == 0 for x in ex["G2"])
    f22 = fmt_exact(ex["F22"])
    return text + (
        f": exactly F22 = {f22} and G2 = 0, so N22 = F22 for every Z2"
        if g2_zero
        else f": exactly F22 = {f22}, G2 = {fmt_exact(ex['G2'].T)}^T ({c652.detail})"
    )


def standing_counterexample() -> dict:
    """Recompute every property of :data:`STANDING_CEX` (nothing about it is asserted)."""
    from .. import linalg

    s = DescriptorSystem.from_unknown_input(**STANDING_CEX)
    n, q = s.n, s.N - s.n
    W = s.C[:, n:]
    mp = linalg.crhp_pencil_rank(np.vstack([s.E, np.zeros_like(s.C)]), np.vstack([s.A, -s.C]), n + q)
    standing = linalg.rank_decision(W).rank == q and linalg.rank_decision(s.C).rank == s.r and mp.holds
    from ..observers.partition import partition_L

    rt = partition_L(s.L, s.C).r_tilde
    dd = direct.descriptor_direct(s, rt)
    ex = descriptor.exact_design(s)
    N_exact = fmt_exact(ex["N"])
    unique = not dd.null.size or all(
        np.max(np.abs(dd.direction(i)["N"])) < SAME_VALUE_TOL * dd.scale for i in range(dd.null.shape[0])
    )
    return dict(
        system=s,
        standing=standing,
        text=_describe_cex(s),
        N_direct=(N_exact if unique else "not unique"),
        direct_hurwitz=dd.hurwitz_n22_exists(rt),
        conds=TheoremConditions.of(descriptor.SPEC, s, exact=True),
    )


def _standing_checks(std: dict) -> tuple[str, ...]:
    """The two computations behind the counterexample of the printed Theorem 2 (they must agree)."""
    c = std["conds"]
    c624, c652 = c.printed(Role.DETECTABILITY), c.deciding(Role.DETECTABILITY)
    sigma = bool(
        c.printed(Role.SOLVABILITY).holds
        and c624.holds
        and c624.exact_holds
        and not c652.holds
        and c652.exact_holds is not True
    )
    if not (sigma and std["direct_hurwitz"] is False):
        return ()
    return (
        "(6.23), (6.24) as printed and (6.52) decided on Σ in floating point and in exact rationals (sympy; "
        "the exact design gives G2 = 0, so N22 = F22 for every Z2)",
        f"a direct vectorized solve of (6.16)-(6.18) that uses no Σ (replication.direct): no solution has a "
        f"Hurwitz N22 (N = {std['N_direct']})",
    )


def _au_finding(sys_, des) -> str:
    """Do the printed quantities depend on the choice of A_u?  Recompute with three random
    solutions of A = E A_u."""
    keys = ("F22", "G2", "F21", "G1", "N", "J", "H", "M", "P")
    diffs = {k: 0.0 for k in keys}
    for seed in AU_SEEDS:
        Y = np.random.default_rng(seed).standard_normal((sys_.N, sys_.N))
        d2 = descriptor.design(sys_, Z1=np.zeros((1, 10)), sliding_gain=GAMMA1, Au_free=Y)
        for k in keys:
            diffs[k] = max(diffs[k], float(np.max(np.abs(getattr(d2, k) - getattr(des, k)))))
    same = [k for k in keys if diffs[k] <= SAME_VALUE_TOL]
    moved = [f"{k} (by up to {diffs[k]:.2g})" for k in keys if diffs[k] > SAME_VALUE_TOL]
    return (
        f"**Choice of A_u.** Recomputing §6.4 with A_u = E⁺A + (I − E⁺E)Y for {len(AU_SEEDS)} random Y: "
        + (f"unchanged (to {SAME_VALUE_TOL:g}): {', '.join(same)}. " if same else "")
        + (f"Changed: {', '.join(moved)}." if moved else "No printed quantity depends on the choice.")
    )


def _e_form_finding(sys_) -> str:
    n, N = sys_.E.shape
    is_I0 = np.allclose(sys_.E, np.hstack([np.eye(n), np.zeros((n, N - n))]))
    return (
        "**The example is not of the form (6.1).** §6.2 builds E = [I_n 0], A = [Ā D], C = [C̄ W] from (6.1), but "
        f"the §6.4 data give a general {n}×{N} E{'' if not is_I0 else ' (which here is [I 0])'}, so the Special "
        "Cases (stated in terms of W) do not apply to it; the design itself needs only A = E A_u (6.25), which "
        f"holds because E has full row rank {np.linalg.matrix_rank(sys_.E)}."
    )


def _unprinted_finding(des, ex) -> str:
    r = des.residuals()
    return (
        "**Quantities §6.4 does not print** (exact, with Z1 = Z2 = 0): "
        f"M = {fmt_exact(ex['M'])}, T = {fmt_exact(ex['T'])}, P = {fmt_exact(ex['P'])}. Residuals of Theorem 1 in floating "
        "point: " + ", ".join(f"{k} {v:.1e}" for k, v in r.items()) + "; in exact arithmetic N P E + J C − P A, "
        f"H − P B and P E + M C − L are {'all exactly zero' if _exact_residuals_zero(ex) else 'NOT zero'}."
    )


def _exact_residuals_zero(ex) -> bool:
    s = system()
    E, A, B, C, L = (s.exact[k] for k in ("E", "A", "B", "C", "L"))
    R = [ex["N"] * ex["P"] * E + ex["J"] * C - ex["P"] * A, ex["H"] - ex["P"] * B, ex["P"] * E + ex["M"] * C - L]
    return all(all(x == 0 for x in M) for M in R)
