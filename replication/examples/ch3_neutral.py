"""§3.4: the 2nd-order neutral-delay example — thesis data → design → simulations →
recomputed quantities for every printed claim.

Beyond the thesis (which simulates only the error equation) the plant (3.1) itself is
simulated with the observer (3.2), with a declared delay, input and initial function.
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from .. import direct, random_systems
from ..claims import ChoiceCheck, Recomputed, printed_matrix
from ..conditions import Role
from ..families import FAMILIES
from ..formatting import fmt_num
from ..observers import neutral
from ..simulate.neutral_dde import difference_operator_radius, simulate_neutral
from ..simulate.sliding import simulate_sliding
from ..systems import NeutralSystem
from ..tolerances import ROOT_TOL
from ._common import (
    Assumption,
    ChapterResult,
    FigureSpec,
    campaign_line,
    error_simulation,
    exact_agreement_finding,
    fmt_matrix,
    free_choice_dependencies,
    matrix_claim,
    n_block_claims,
    p_rank_finding,
    sliding_claims,
)
from ._common import cond_claim as shared_cond_claim
from ._iff import TheoremConditions, theorem_record

__all__ = [
    "DATA",
    "GAMMA1",
    "E0",
    "TAU",
    "PHI",
    "u",
    "system",
    "plant_simulation",
    "neutral_chain_root",
    "theorem_campaign",
    "thesis_design",
    "run",
    "design_claims",
    "theorem_claims",
    "rho_of",
    "findings",
]


#: §3.4, p. 78: Ẽ, Ã, Ã_d, F̃, B, C̃, L̃ as printed
DATA = dict(
    E=[[1, 0], [0, 1]],
    A=[[-2, 3], [0.5, -4]],
    Ad=[[1, -0.5], [0, 0]],
    F=[[2, 1], [0, 0]],
    B=[[1], [1]],
    C=[[1, 0]],
    L=[[1, 0], [1, 1]],
)
GAMMA1 = 0.3  # Γ1 = −0.3 (§3.4, p. 79)

# Choices the thesis leaves open (see ASSUMPTIONS)
E0 = np.array([1.0, 1.0])  # initial error (e_y(0), e_1(0)) of Fig. 3.1
T_END = 10.0
H_STEP = 1e-3
TAU = 1.0
PHI = np.array([1.0, 0.5])  # constant initial function on [−τ, 0]
CAMPAIGN_SEED, CAMPAIGN_SIZE = 2008, 200


def u(t):
    return np.array([np.sin(t)])


ASSUMPTIONS = [
    Assumption(
        "ch3.Au",
        "A_u = [Ã 0; 0 0] in A = (E − Ē) A_u (3.26).",
        "(3.26) fixes only the first n rows of A_u (they equal A); the others never enter, because C, Ē and L "
        "vanish on the second block of x = [x̃; x̃'] (checked in tests: random lower rows give the same design).",
    ),
    Assumption(
        "ch3.pinv",
        "L⁺ and Σ⁺ are Moore–Penrose inverses.",
        "The thesis says only 'generalized matrix inverse'. F11…F22, G1, G2 are quantities of the "
        "parametrization X = ΨΣ⁺ + Z(I − ΣΣ⁺) and depend on the inverse chosen; the observer matrices "
        "range over the same solution set whatever the inverse.",
    ),
    Assumption(
        "ch3.Z1",
        "Z1 = 0 (the thesis' own choice, §3.4).",
        "Z1 is free ((3.55)); which printed quantities it moves is computed over the whole solution set of "
        "(3.16)–(3.19) (replication.direct), not assumed.",
    ),
    Assumption(
        "ch3.Z2",
        "Z2 = 0 (printed in §3.4).",
        "G2 = 0, so N22 = F22 = −4 for every Z2; Z2 can still move other blocks (computed as for Z1).",
    ),
    Assumption(
        "ch3.e0",
        "Fig. 3.1 starts from e(0) = (e_y(0), e_1(0)) = (1, 1) and runs 10 s with step 1 ms.",
        "The thesis gives neither the initial error nor the horizon of Fig. 3.1.",
    ),
    Assumption(
        "ch3.plant",
        "Full-plant simulation: τ = 1 s, u(t) = sin t, x̃(t) = φ = (1, 0.5) on [−1, 0], "
        "ξ(0) chosen so that e(0) = (1, 1).",
        "The thesis gives no delay, input or initial function; τ = 1 s is of the order of the plant's time "
        "constants, the input is smooth and persistent, and the same e(0) as Fig. 3.1 lets the full simulation "
        "be checked against the error equation.",
    ),
]


def system() -> NeutralSystem:
    return NeutralSystem.from_matrices(**DATA)


def plant_simulation(design, tau=TAU, t_end=T_END, h=H_STEP):
    """Plant (3.1) by the method of steps, observer (3.2) by the sliding-mode integrator."""
    s = design.system
    sol = simulate_neutral(s.E, s.A, s.Ad, s.F, s.B, u, lambda t: PHI, lambda t: np.zeros(2), tau, t_end)
    y = lambda t: s.C @ sol.x(t)
    z = lambda t: s.L @ sol.x(t)
    xi0 = z(0.0) - design.M @ y(0.0) + design.Q.T @ E0  # so that e(0) = E0 in the coordinates of (3.13)
    w = lambda t: design.J @ y(t) + design.Jd @ y(t - tau) + design.H @ u(t)
    KM_G = design.K @ design.M - design.G  # K e = K ξ + (K M − G) y: the switching uses y only
    c = lambda t: KM_G @ y(t)

    def w_many(ts):
        ys, yd = sol.x_many(ts) @ s.C.T, sol.x_many(ts - tau) @ s.C.T
        us = np.array([u(t) for t in ts]).reshape(len(ts), -1)
        return ys @ design.J.T + yd @ design.Jd.T + us @ design.H.T

    obs = simulate_sliding(
        design.N,
        design.Gamma,
        design.K,
        xi0,
        t_end,
        h,
        w=w,
        c=c,
        w_many=w_many,
        c_many=lambda ts: sol.x_many(ts) @ s.C.T @ KM_G.T,
    )
    X = sol.x_many(obs.t)
    Z, Y = X @ s.L.T, X @ s.C.T
    zhat = obs.x + Y @ design.M.T
    return dict(t=obs.t, z=Z, zhat=zhat, e=zhat - Z, obs=obs, sol=sol)


def neutral_chain_root(sys_: NeutralSystem, tau: float, k: int = 10) -> tuple[complex, int]:
    """A characteristic root of (3.1), det(sẼ − Ã − Ã_d e^{−sτ} − s F̃ e^{−sτ}) = 0, found by
    Newton's method (scipy.optimize.newton) from the asymptote s = (ln ρ + i 2πk)/τ of the
    neutral chain (ρ = spectral radius of Ẽ⁻¹F̃)."""
    from scipy.optimize import newton

    rho = difference_operator_radius(sys_.E, sys_.F)

    def char(s):
        return np.linalg.det(s * sys_.E - sys_.A - sys_.Ad * np.exp(-s * tau) - s * sys_.F * np.exp(-s * tau))

    s0 = complex(np.log(rho), 2 * np.pi * k) / tau
    return complex(newton(char, s0, tol=ROOT_TOL, maxiter=100)), k


def theorem_campaign(seed=CAMPAIGN_SEED, count=CAMPAIGN_SIZE) -> dict:
    """Theorem 2 on random systems: printed (3.24)/(3.25) vs reduced (3.41)/(3.51) vs a
    direct vectorized solution of (3.16)–(3.19) (``replication.direct``)."""
    rng = np.random.default_rng(seed)
    c1, c2 = (neutral.SPEC.thesis_labels[role] for role in (Role.SOLVABILITY, Role.DETECTABILITY))
    tally = {
        "systems": 0,
        f"{c1} holds": 0,
        f"{c1} fails": 0,
        f"{c2} holds (given {c1})": 0,
        f"{c2} fails (given {c1})": 0,
    }
    bad = {"equiv_1": [], "equiv_2": [], "iff": []}
    while tally["systems"] < count:
        n = int(rng.integers(2, 4))
        r = int(rng.integers(1, n + 1))
        p = int(rng.integers(1, n + 1))
        rt = int(rng.integers(0, min(r, p) + 1))
        sysr = random_systems.neutral(rng, n, r, p, rt, singular_E=bool(rng.random() < 0.2))
        if sysr is None:
            continue
        tally["systems"] += 1
        named = TheoremConditions.of(neutral.SPEC, sysr)
        rec = theorem_record(named, FAMILIES[neutral.SPEC.kind].direct(sysr, rt), rt)
        solvable = named.printed(Role.SOLVABILITY).holds
        tally[f"{c1} holds" if solvable else f"{c1} fails"] += 1
        if not rec["solvability"]:
            bad["equiv_1"].append(sysr)
        if solvable:
            tally[f"{c2} {'holds' if named.printed(Role.DETECTABILITY).holds else 'fails'} (given {c1})"] += 1
            if not rec["detectability"]:
                bad["equiv_2"].append(sysr)
        if rec["iff"] is False:
            bad["iff"].append(sysr)
    return dict(tally=tally, bad=bad)


def _fmt_system(s: NeutralSystem) -> str:
    f = fmt_matrix
    return f"E={f(s.E)}, A={f(s.A)}, Ad={f(s.Ad)}, F={f(s.F)}, C={f(s.C)}, L={f(s.L)}"


def thesis_design(sys_=None):
    """The design with the thesis' choices (its Z1, its sliding gain), for the system as printed."""
    sys_ = system() if sys_ is None else sys_
    return neutral.design(sys_, poles=None, Z1=np.zeros((1, 5)), sliding_gain=GAMMA1)


def run() -> ChapterResult:
    """Every claim of Chapter 3, its assumptions, figures and findings."""
    sys_ = system()
    des = thesis_design(sys_)
    ex = neutral.exact_design(sys_)
    conds = {c.label: c for c in neutral.conditions(sys_, exact=True)}
    rc = design_claims(sys_, des, ex, conds)
    sim = error_simulation(des, E0, T_END, H_STEP)
    rc.update(sliding_claims("ch3", "fig31", des, sim, E0, T_END, "ch3.e0"))
    rc.update(theorem_claims())
    full = plant_simulation(des)
    return ChapterResult(
        "ch3",
        "Chapter 3: neutral-delay systems (§3.4)",
        rc,
        ASSUMPTIONS,
        FIGURES,
        findings(sys_, des, conds, sim, full),
        data=dict(error=sim, full={k: full[k] for k in ("t", "z", "zhat", "e")}, design=des, rho=rho_of(sys_)),
    )


def design_claims(sys_, des, ex, conds) -> dict[str, Recomputed]:
    """Every quantity printed in §3.4, recomputed (float and exact), with the printed P substituted."""
    rc: dict[str, Recomputed] = {}

    def cond_claim(label):
        return shared_cond_claim(conds[label])

    rc["ch3.cond_3_24"] = cond_claim("(3.24)")
    rc["ch3.observer_exists"] = Recomputed(
        des.verification.ok and bool(np.all(des.n22_eigenvalues.real < 0)),
        display=f"designed: max residual of (3.16)-(3.19) {max(des.residuals().values()):.1e}, eig N22 = "
        f"{{{', '.join(fmt_num(x.real) for x in des.n22_eigenvalues)}}}",
    )
    rc["ch3.G"] = matrix_claim(des.G, ex["G"])
    for k in ("F22", "G2", "F21", "G1"):
        rc[f"ch3.{k}"] = matrix_claim(getattr(des, k), ex[k], depends_on=("ch3.pinv",))
    rc["ch3.Z1"] = matrix_claim(des.Z1, ex["Z1"])
    rc["ch3.Z2"] = matrix_claim(des.Z2, ex["Z2"])
    rc["ch3.cond_3_25"] = cond_claim("(3.25)")
    family = direct.neutral_direct(sys_, des.r_tilde)
    dep = free_choice_dependencies(family, des.r_tilde, sys_.B, "ch3.Z1", "ch3.Z2")
    nclaims, unique = n_block_claims("ch3", des, ex, dep)
    rc.update(nclaims)
    own = des.residuals()
    for k in ("M", "T", "Jd", "J", "H"):
        rc[f"ch3.{k}"] = matrix_claim(getattr(des, k), ex[k], depends_on=dep[k], note=None if dep[k] else unique)
    PRINTED_P = printed_matrix("ch3", "ch3.P")  # substituted into (3.16)-(3.19)
    with_printed_P = des.with_matrices(P=PRINTED_P).residuals()
    col2 = PRINTED_P[:, 1]
    # the closed form of (3.19) with E = [I 0], C~ = [1 0]: P's second column is L~'s for every M (exact)
    col_fixed = sys_.exact["L"][:, 1]
    col_ok = [a == sp.Rational(repr(float(b))) for a, b in zip(col_fixed, col2)]
    rc["ch3.P"] = matrix_claim(
        des.P,
        ex["P"],
        residual_printed=with_printed_P,
        residual_recomputed=own,
        depends_on=dep["P"],
        checked_by=(
            (
                "Theorem 1's residuals (3.16)-(3.19) with the printed P (floating point): "
                + ", ".join(f"{k} {fmt_num(v, 3)}" for k, v in sorted(with_printed_P.items()))
            ),
            f"the closed form of (3.19) in exact rationals: P's second column equals "
            f"L~'s, [{', '.join(str(x) for x in col_fixed)}], for every M; printed "
            f"[{fmt_num(col2[0])}, {fmt_num(col2[1])}]",
        )
        if not all(col_ok)
        else (),
        choices=ChoiceCheck(
            "Z1, Z2 and the generalised inverses",
            "P is fixed by (3.17), (3.19): the same for every solution",
            analytic=True,
        ),
        note=(
            "(3.19) P E + M C = L reads P + M C~ = L~ (E = [I 0]); C~ = [1 0], so the second "
            f"column of P must equal that of L~, [0; 1], for every M; the printed P has "
            f"[{fmt_num(col2[0])}; {fmt_num(col2[1])}]. (3.17) then fixes M = [1 1]^T, so "
            "P = L~ - M C~ = [0 0; 0 1] is the only solution; the printed P would also give "
            f"H = P B = [{fmt_num((PRINTED_P @ sys_.B)[0, 0])}; {fmt_num((PRINTED_P @ sys_.B)[1, 0])}], "
            "not the printed H = [0; 1], which the correct P does give." + ("" if dep["P"] else f" {unique}")
        ),
    )
    rc["ch3.dim_e"] = matrix_claim(
        [[des.r_tilde, sys_.p - des.r_tilde]],
        display=f"dim e_y = r~ = {des.r_tilde}, dim e_1 = p - r~ = {sys_.p - des.r_tilde}",
    )
    return rc


def theorem_claims() -> dict[str, Recomputed]:
    """Theorem 2 and its proof on random systems."""
    rc: dict[str, Recomputed] = {}
    camp = theorem_campaign()
    tl = campaign_line(camp["tally"])
    for cid, key, what in (
        ("ch3.equiv_3_24_3_41", "equiv_1", "(3.24), (3.41), (3.42) and the direct solvability test agree"),
        ("ch3.equiv_3_25_3_51", "equiv_2", "(3.25), (3.52) and detectability (3.51) agree whenever (3.24) holds"),
        (
            "ch3.thm2_iff",
            "iff",
            "Conditions 1 and 2 hold exactly when a direct solution with Hurwitz N22 exists (p - r~ = 1)",
        ),
    ):
        b = camp["bad"][key]
        rc[cid] = Recomputed(
            not b,
            display=f"{what} on all of {camp['tally']['systems']} random systems"
            if not b
            else f"{len(b)} disagreement(s)",
            counterexample=_fmt_system(b[0]) if b else None,
            note=f"Seeded campaign ({tl})." if not b else None,
        )
    return rc


def rho_of(sys_) -> float:
    """Spectral radius of the difference operator (Ẽ⁻¹F̃)."""
    return difference_operator_radius(sys_.E, sys_.F)


def findings(sys_, des, conds, sim, full) -> list[str]:
    """The paragraphs 'beyond the thesis' (computed numbers only)."""
    rho = rho_of(sys_)
    e_full_vs_err = (
        float(np.max(np.abs(full["e"] - (sim.x @ des.Q.T)))) if len(full["t"]) == len(sim.t) else float("nan")
    )
    sol = full["sol"]
    jumps = [
        float(np.linalg.norm(sol.dx(float(k) * TAU) - sol.dx_left(float(k) * TAU))) for k in range(int(T_END / TAU))
    ]
    root, k_chain = neutral_chain_root(sys_, TAU, k=10)
    return [
        f"**The example plant is not stable as a neutral system.** The difference operator x̃(t) − Ẽ⁻¹F̃ x̃(t − τ) has "
        f"spectral radius ρ(Ẽ⁻¹F̃) = {fmt_num(rho)} > 1, so for every delay τ > 0 the characteristic roots of (3.1) form a "
        f"chain with Re s → ln({fmt_num(rho)})/τ > 0: the open-loop plant is unstable for every τ. "
        f"With τ = {fmt_num(TAU)} s, Newton's method started on the asymptote finds the characteristic root "
        f"s = {fmt_num(root.real)} {'+' if root.imag >= 0 else '-'} {fmt_num(abs(root.imag))}i (chain index {k_chain}; "
        f"ln 2/τ = {fmt_num(np.log(rho) / TAU)}). In the simulation the jump of x̃' at t = 0 "
        f"({fmt_num(jumps[0], 3)}) reappears at every multiple of τ, multiplied by F̃: "
        f"|Δx̃'(kτ)| = {', '.join(fmt_num(x, 3) for x in jumps)} for k = 0…{len(jumps) - 1}. The thesis does not say so. "
        "The observer is unaffected: its error equation (3.21) does not involve the plant, so ẑ − z → 0 while z grows.",
        f"**Full simulation agrees with the error equation.** Simulating (3.1) by the method of steps and the observer (3.2) "
        f"with J_d y(t − τ) and the sgn term, the error ẑ − z coincides with the solution of (3.21) from the same e(0) to "
        f"{fmt_num(e_full_vs_err, 2)} (max abs over 10 s), and sliding starts at t = {fmt_num(full['obs'].reaching_times[0])} s.",
        p_rank_finding(des, "§3.4", direct.neutral_direct(sys_, des.r_tilde)),
        exact_agreement_finding(conds.values(), "§3.4"),
    ]


FIGURES = [
    FigureSpec(
        "fig3_1",
        "Figure 3.1 regenerated: error trajectories e_y(t), e_1(t) of the §3.4 observer with "
        "Γ1 = −0.3, against time and in the (e_y, e_1) plane; the dot marks the reaching time.",
        ("ch3.fig31_finite_time", "ch3.thm1_reaching_bound", "ch3.fig31_convergence", "ch3.N_not_hurwitz"),
        ("ch3.e0",),
    ),
    FigureSpec(
        "fig3_plant",
        "Beyond the thesis: the neutral plant (3.1) with the observer (3.2): z(t) and ẑ(t) "
        "(both components) and the estimation error, which converges although the plant diverges.",
        ("ch3.fig31_convergence",),
        ("ch3.plant",),
    ),
]
