"""Issue 12, continued: the sliding motion of Theorem 1, the Lyapunov certificate of Chapter 5,
the special cases of Chapters 4 (L = I) and 6 (the corollaries), and the library bugs the
properties found (strict xfail tests with the exact data, for the lead to fix).

Systems are drawn by ``strategies`` (entry by entry) from the generators of
``replication.campaign``; each test prints what it drew (``-s``) and asserts both sides of
its claims were exercised.
"""
from __future__ import annotations

import collections

import numpy as np
import pytest
from hypothesis import assume, event, given, settings
from hypothesis import strategies as st

from replication import campaign, linalg
from replication.errors import InvalidSystem, NotCertified
from replication.families import FAMILIES
from replication.observers import SPECS, core, darouach, lipschitz, unknown_input
from replication.observers import descriptor_corollaries as cor
from replication.observers.partition import partition_L
from replication.simulate.sliding import simulate_sliding
from replication.systems import LinearSystem, LipschitzSystem
from replication.tolerances import BOUND_SLACK, SLIDING_ZERO

from strategies import DrawSource, cases, requested_poles, same_spectrum
from test_properties import defective

SLIDING_KINDS = [k for k in campaign.KINDS if k != "darouach"]  # Darouach's observer has no sliding part
#: steps per estimated reaching time in the reaching phase (the integrator locates the arrival
#: exactly; the step only sets how finely sup ‖N11 e_y + N12 e_1‖ is sampled, and the sampling
#: error is bounded explicitly below)
STEPS_TO_REACH = 200
#: e(T) counts as vanished when ‖e(T)‖ ≤ DECAY · max(1, ‖e(t_s)‖), T = t_s + DECAY_HORIZON / |α|
#: with α the slowest N22 eigenvalue (e^-30 ≈ 1e-13 leaves seven decades for transients)
DECAY, DECAY_HORIZON = 1e-6, 30.0
#: step of the sliding phase, relative to 1/‖N‖: the implicit step keeps e_y = 0 when the one-step
#: equivalent control fits in [−1, 1], i.e. for h‖N‖ small (the reaching condition is for h → 0)
TAIL_STEP = 0.2
#: at most this many steps for the decay phase (0.2 s of integration)
MAX_TAIL_STEPS = 20000


def summary(title: str, stats) -> None:
    print(f"\n[{title}] " + ", ".join(f"{k}: {v}" for k, v in sorted(stats.items(), key=str)))


def stratified(kind, families, prop, transform=None, budget=1.0):
    """As in test_properties: each family in turn, ``budget`` times the profile's examples."""
    per = max(6, int(settings().max_examples * budget) // len(families))
    for fam in families:
        settings(max_examples=per)(given(case=cases(kind, (fam,), transform), data=st.data())(prop))()


# ------------------------------------------------------------------ the sliding motion
def reaching_bound(Nb, B, rt, sim, g):
    """η = g − ρ with ρ ≥ sup_{t ≤ t_s} ‖N11 e_y + N12 e_1‖ (the samples plus the most the
    drift can change between two samples), and the Theorem 1 bound ‖e_y(0)‖/η.

    With Γ1 = −g I in the error equation, e_yᵀ ė_y = e_yᵀ(N11 e_y + N12 e_1) − g‖e_y‖₁
    ≤ −(g − ρ)‖e_y‖₂, which is the reaching condition (3.20)/(4.20)/(6.19) with η = g − ρ."""
    ts = max(sim.reaching_times)
    before = sim.t <= ts
    drift = np.linalg.norm(sim.x[before] @ Nb[:rt].T, axis=1)
    h = float(np.max(np.diff(sim.t[before]), initial=0.0))
    xmax = float(np.max(np.linalg.norm(sim.x[before], axis=1)))
    rate = np.linalg.norm(Nb[:rt], 2) * (np.linalg.norm(Nb, 2) * xmax + np.linalg.norm(B, 2) * np.sqrt(rt))
    rho = float(drift.max()) + h * rate
    eta = g - rho
    return eta, float(np.linalg.norm(sim.x[0, :rt])) / eta if eta > 0 else np.inf


@pytest.mark.parametrize("kind", SLIDING_KINDS)
def test_sliding_reaches_the_surface_within_the_theorem1_bound_and_the_error_vanishes(kind):
    """With Γ1 = −g I satisfying the reaching condition, the error equation ((3.21), (4.21),
    (6.20); ``d.error_equation()``) integrated by ``simulate_sliding`` reaches e_y = 0 no later
    than ‖e_y(0)‖/η, stays there, and e → 0."""
    spec = SPECS[kind]
    stats, ratios = collections.Counter(), []

    def prop(case, data):
        s = case.system
        assume(case.r_tilde >= 1 and s.p > case.r_tilde)  # (for lipschitz, p - r~ = 0 crashes: xfail below)
        d0 = core.design(spec, s)
        k = s.p - case.r_tilde
        poles = None if FAMILIES[kind].lmi else data.draw(requested_poles([complex(z) for z in d0.fixed_modes], k))
        assume(poles is None or not defective(d0.fixed_modes))
        e0 = np.array(data.draw(st.lists(st.integers(-2, 2), min_size=s.p, max_size=s.p)), dtype=float)
        assume(np.any(e0[:case.r_tilde]))
        Nb0 = d0.error_equation()[0]
        # g far above the drift: reaching takes t ~ |e_y(0)|/g <= 1/(4|N|), during which e grows by e^(1/4) at most
        g = 4.0 * (1.0 + np.linalg.norm(Nb0, 2) * np.linalg.norm(e0))
        d = core.design(spec, s, sliding_gain=g, **({} if FAMILIES[kind].lmi else {"poles": poles}))
        Nb, B = d.error_equation()
        rt = d.r_tilde
        K = np.hstack([np.eye(rt), np.zeros((rt, s.p - rt))])
        t_guess = np.linalg.norm(e0[:rt]) / (g / 2)
        sim = simulate_sliding(Nb, B, K, e0, 2 * t_guess, t_guess / STEPS_TO_REACH)
        assert all(np.isfinite(sim.reaching_times))
        eta, bound = reaching_bound(Nb, B, rt, sim, g)
        if eta <= 0:  # the reaching condition (3.20)/(4.20)/(6.19) does not hold along this trajectory
            stats["reaching condition not met"] += 1
            return
        ts = max(sim.reaching_times)
        assert ts <= bound * (1 + BOUND_SLACK)
        # one step after the last arrival: at the arrival sample itself an earlier surface can be off by
        # O(g h) (see test_an_earlier_surface_stays_reached_when_a_later_one_is_reached_in_the_same_step)
        after = sim.t > ts + sim.t[1] - sim.t[0]
        assert np.max(np.abs(sim.s[after]), initial=0.0) <= SLIDING_ZERO * max(1.0, np.abs(e0).max())
        stats.update(simulated=1)
        ratios.append(ts / bound)
        stats[f"r~={rt}"] += 1
        event(f"r~ = {rt}, t_s/bound = {ts / bound:.1f}")
        alpha = float(np.max(np.linalg.eigvals(Nb[rt:, rt:]).real))
        h = TAIL_STEP / max(1.0, np.linalg.norm(Nb, 2))
        if DECAY_HORIZON / -alpha / h > MAX_TAIL_STEPS:  # LMI designs can have |N| ~ 1e3: recorded, not run
            stats["decay not simulated (|N| too large)"] += 1
            return
        tail = simulate_sliding(Nb, B, K, sim.x[-1], DECAY_HORIZON / -alpha, h)
        assert np.max(np.abs(tail.s)) <= SLIDING_ZERO * max(1.0, np.abs(e0).max())
        assert np.linalg.norm(tail.x[-1]) <= DECAY * max(1.0, np.linalg.norm(sim.x[-1]))
        stats["decay simulated"] += 1

    stratified(kind, ("planted", "hidden-stable"), prop, budget=0.5)
    summary(f"sliding {kind}: t_s / bound in [{min(ratios, default=0):.3g}, {max(ratios, default=0):.3g}]", stats)
    assert stats["simulated"] >= 8 and stats["reaching condition not met"] <= 0.2 * stats["simulated"]
    assert stats["decay simulated"] >= 0.5 * stats["simulated"]


# ----------------------------------------------------------- Chapter 5: the certificate
def test_the_lmi_certificate_makes_the_lyapunov_function_decrease_for_every_admissible_nonlinearity():
    """Chapter 5: when the derived LMI is feasible, V = e_1ᵀ R e_1 decreases on the surface for
    every f with ‖f̃‖ ≤ γ‖e_1‖: from (5.13b) ė_1 = N22 e_1 + P_q f̃, and with β = β1 + β2
    the matrix R N22 + N22ᵀ R + R P_q P_qᵀ R / β + γ² β I (N22 and P_q = rows of Q P from the
    returned observer, R, β1, β2 from the certificate) must be negative definite; and the LMI
    stays feasible at γ/2 (feasibility is monotone in γ)."""
    spec = SPECS["lipschitz"]
    stats = collections.Counter()

    def prop(case, data):
        s = case.system
        assume(s.p > case.r_tilde)  # p - r~ = 0: no e_1, no certificate (test_lipschitz_without_n22_is_designed)
        d = core.design(spec, s)
        assert campaign.lyapunov_decreases(d, s)
        assert np.min(np.linalg.eigvalsh(np.asarray(d.stabilisation.certificate["R"]))) > 0
        half = LipschitzSystem.from_matrices(s.A, s.B, s.C, s.L, s.gamma / 2)
        assert [c for c in lipschitz.conditions(half) if c.label == "(5.20) derived"][0].holds
        stats.update(certified=1)
        event(f"gamma = {s.gamma:g}")

    stratified("lipschitz", ("planted", "hidden-stable"), prop)
    summary("lipschitz certificate", stats)
    assert stats["certified"] >= 10


# -------------------------------------------------------- Chapter 4: L = I special cases
def pbh_detectable(A, C) -> bool:
    """(C, A) detectable, by PBH at the eigenvalues of A with Re ≥ 0 (written here)."""
    n = A.shape[0]
    for lam in np.linalg.eigvals(A):
        if lam.real >= -1e-9 * max(1.0, np.linalg.norm(A, 2)):
            sv = np.linalg.svd(np.vstack([lam * np.eye(n) - A, C.astype(complex)]), compute_uv=False)
            if sv[-1] <= 1e-9 * sv[0]:
                return False
    return True


def test_chapter4_special_cases_with_the_identity_functional():
    """§4.3 after the Design Algorithm, L = I_n: with D = 0 an observer exists iff (C, A) is
    detectable; with D ≠ 0, Theorem 2 with L2 = I is the matching condition (4.51), and an
    observer exists iff Theorems 2 and 3 hold with L2 = I.  (Theorem 3 with L2 = I is (4.52)
    with n + q, not the printed n + m: see test_pencil_with_infinite_zeros_is_decided_right and
    the campaign for the comparison with (4.52).)"""
    spec = SPECS["unknown-input"]
    stats = collections.Counter()

    @given(data=st.data(), with_D=st.booleans())
    def prop(data, with_D):
        s = campaign.draw_identity_functional(DrawSource(data.draw), with_D)
        conds = {c.label: c for c in core.conditions(spec, s)}
        exists = conds["(4.41)"].holds and conds["(4.43b)"].holds
        assume(conds["(4.41)"].reliable and conds["(4.43b)"].reliable)
        sc = {c.label: c for c in unknown_input.special_case_conditions(s)}
        if s.q == 0:
            assert exists == pbh_detectable(s.A, s.C)
        assert sc["(4.45) with L2 = I"].holds == sc["(4.51)"].holds
        assert exists == (sc["(4.45) with L2 = I"].holds and sc["(4.48) with L2 = I"].holds)
        stats.update(drawn=1, exists=exists, with_D=s.q > 0, matching=sc["(4.51)"].holds)
        event(f"D: {s.q} columns, exists: {exists}")

    prop()
    summary("chapter 4, L = I", stats)
    assert 0.2 <= stats["exists"] / stats["drawn"] <= 0.9 and 0.2 <= stats["with_D"] / stats["drawn"] <= 0.8
    assert 1 <= stats["drawn"] - stats["matching"]  # (4.51) fails for some: both sides of the "iff"


# ------------------------------------------------------------- Chapter 6: the corollaries
def test_chapter6_corollaries_as_printed_and_as_corrected():
    """§6.3: Corollary 1's (6.59) and the second Corollary 1's (6.66) never hold (they ask a
    nonzero pencil to have rank Rank(W) − q ≤ 0); the corrected statement (Rank W = q and
    [sE − A; C] of full column rank on Re s ≥ 0) holds iff an observer exists (cases 1, 2);
    Corollary 3 as printed holds iff an observer exists (case 3); existence is the direct
    oracle's."""
    spec = SPECS["descriptor"]
    stats = collections.Counter()

    @given(data=st.data(), case_no=st.sampled_from([1, 2, 3]), deficient=st.booleans())
    def prop(data, case_no, deficient):
        s = campaign.draw_unknown_input_form(DrawSource(data.draw), case_no, deficient)
        part = partition_L(s.L, s.C)
        rt = part.r_tilde
        ds = FAMILIES["descriptor"].direct(s.with_L(part.Q @ s.L), rt)  # the oracle needs L in the form (6.9)
        ind = campaign.independent_detectability(ds, rt)
        assume(ind["reliable"])
        exists = ind["exists"]
        conds = {c.label: c for c in core.conditions(spec, s)}
        assert exists == (conds["(6.48)"].holds and conds["(6.52)"].holds)
        if case_no == 1:
            assert not cor.corollary1_printed(s)[1].holds
        if case_no == 2:
            assert not cor.corollary2_printed(s)[1].holds
        if case_no < 3:
            assert all(c.holds for c in cor.corrected_special_case_1_2(s)) == exists
        else:
            assert all(c.holds for c in cor.corollary3_printed(s)) == exists
        stats.update(drawn=1, exists=exists)
        stats[f"case {case_no}"] += 1

    prop()
    summary("chapter 6 corollaries", stats)
    assert 0.2 <= stats["exists"] / stats["drawn"] <= 0.8


# ----------------------------------------------------------------- bugs found (xfail)
def test_lipschitz_without_n22_is_designed():
    s = LipschitzSystem.from_matrices([[-1, 0], [0, -2]], [[1], [0]], [[1, 0]], [[1, 0]], 0.1)
    d = lipschitz.design(s)  # L = C: r~ = 1 = p, nothing to stabilise
    assert d.r_tilde == 1 and d.n22_eigenvalues.size == 0
    assert lipschitz.conditions(s)


def test_a_clearly_infeasible_lmi_is_a_reliable_decision():
    # x2' = -x2 unmeasured (a fixed mode), gamma = 1e4: t <= ||N22||/gamma^2 = 2e-8, infeasible by construction;
    # the LMI is sufficient only, so the answer is "not certified" (exit 5), not "does not exist"
    s = LipschitzSystem.from_matrices([[-2.0, 0], [0, -1.0]], [[1], [0]], [[1.0, 0]], np.eye(2), 1e4)
    with pytest.raises(NotCertified) as info:
        lipschitz.design(s)
    assert info.value.condition.label == "(5.20) derived" and info.value.condition.reliable


def test_a_near_axis_fixed_mode_fails_the_lmi_reliably():
    # an unmeasured mode at -5e-9: N22 = -5e-9 whatever Z2 is; the LMI's (1,1) block needs
    # 2 R 5e-9 > R^2 P1^2/beta1 + gamma^2 beta1 >= 2 R |P1| gamma (AM-GM), false for gamma = 0.01 and
    # |P1| ~ 1: infeasible, and its scale-free depth (not the vanishing margin t) says so clearly
    s = LipschitzSystem.from_matrices([[-2.0, 0], [0, -5e-9]], [[1], [0]], [[1.0, 0]], np.eye(2), 0.01)
    with pytest.raises(NotCertified) as info:
        lipschitz.design(s)
    assert info.value.condition.reliable and "depth" in info.value.condition.detail


@pytest.mark.parametrize("A,C,D,det", [
    ([[2, 2, -2], [2, -2, -1], [0, 0, -1]], [[0, 1, 0], [-2, 0, 1]], [[2, 1], [0, -2], [0, 1]], "-8(s + 1)"),
    ([[-2, -1], [0, 0]], [[1, 0], [0, 1]], [[0, -1], [-1, 1]], "-1 (a constant: no finite zero at all)"),  # the campaign's
])
def test_pencil_with_infinite_zeros_is_decided_right(A, C, D, det):
    from replication.systems import UnknownInputSystem

    n = len(A)
    s = UnknownInputSystem.from_matrices(A, np.zeros((n, 1)), C, D, np.eye(n))
    sc = {c.label: c for c in unknown_input.special_case_conditions(s)}
    # [sI - A, D; C, 0] is square with determinant `det` (exact): of rank n + q on Re s >= 0
    assert sc["(4.51)"].holds and sc["(4.48) with L2 = I"].holds
    assert sc["(4.52) with n + q"].holds


def test_an_earlier_surface_stays_reached_when_a_later_one_is_reached_in_the_same_step():
    # the error equation of a planted neutral design (found by the sliding property), Gamma1 = -113.26 I
    Nb = np.array([[0.0, -0.5, 0.5, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 4.5, -5.5, 1.0, 0.0],
                   [0.0, -12.5, 12.5, -3.0, 0.0], [0.0, 0.0, 0.0, 0.0, -1.0]])
    g = 113.25514965809953
    B = np.vstack([-g * np.eye(2), np.zeros((3, 2))])
    K = np.hstack([np.eye(2), np.zeros((2, 3))])
    e0 = np.array([1.0, 1.0, 0.0, 0.0, 0.0])
    t_guess = np.sqrt(2) / (g / 2)
    sim = simulate_sliding(Nb, B, K, e0, 2 * t_guess, t_guess / 200)
    t1 = min(sim.reaching_times)
    assert np.max(np.abs(sim.s[sim.t > t1 + 1e-12, 0])) <= SLIDING_ZERO


def test_a_repeated_requested_pole_is_placed():
    A = [[0, 1, 0], [0, 0, 1], [-1, -2, -3]]
    s = LinearSystem.from_matrices(A, [[0], [0], [1]], [[1, 0, 0]], [[0, 1, 0], [0, 0, 1]])
    assert darouach.design(s).fixed_modes == ()  # both modes movable, G of rank 1
    d = darouach.design(s, poles=[-1, -1])
    assert same_spectrum(d.n22_eigenvalues, [-1, -1], 1e-6)


def test_exact_repeated_fixed_modes_are_accepted_in_a_request():
    from replication.systems import UnknownInputSystem

    A = [[-1, -1, 2, 7, -2, 0], [0, -1, 1, 2, 0, 0], [0, 0, -1, 4, -1, 0], [0, 0, 0, -5, 2, 0],
         [-1, -1, 2, 1, 2, 0], [0, 0, 0, 0, 0, -2]]
    L = [[0, 0, 0, -2, 1, 0], [1, 0, -2, 4, -2, 0], [0, 1, 0, 4, -2, 0], [0, 0, 1, 0, 0, 0], [0, 0, 0, -1, 1, 0],
         [0, 0, 0, 0, 0, 1]]
    s = UnknownInputSystem.from_matrices(A, [[4, -2], [2, -2], [0, 0], [3, -1], [-3, 2], [0, 0]],
                                         [[0, 0, 0, -2, 1, 0]], [[0], [0], [0], [0], [2], [0]], L)
    d = core.design(SPECS["unknown-input"], s)  # found by the campaign: N22 has -2 and a Jordan block of size 4 at -1
    assert len(d.fixed_modes) == 5
    d = core.design(SPECS["unknown-input"], s, poles=[-2, -1, -1, -1, -1])
    assert same_spectrum(d.n22_eigenvalues, [-2, -1, -1, -1, -1], 1e-3)


def test_a_jordan_block_of_fixed_modes_is_designed():
    s = LinearSystem.from_matrices([[-1, 1, 0], [0, -1, -1], [0, 0, -1]], np.zeros((3, 2)), [[0, 0, 1]],
                                   [[1, 0, -1], [0, 1, 1], [0, 0, 1]])
    d = darouach.design(s)
    assert same_spectrum(d.n22_eigenvalues, [-1, -1, -1], 1e-4)


def test_the_lipschitz_design_reports_no_fixed_modes_even_when_there_are():
    """Recorded behaviour (not a wrong answer): the LMI strategy leaves ``fixed_modes`` empty,
    so the design's JSON says [] although N22 has a mode no Z2 can move (here the unmeasured,
    decoupled x2' = −x2)."""
    s = LipschitzSystem.from_matrices([[-2.0, 0], [0, -1.0]], [[1], [0]], [[1.0, 0]], np.eye(2), 0.01)
    d = lipschitz.design(s)
    assert d.fixed_modes == ()
    ind = campaign.independent_detectability(FAMILIES["lipschitz"].direct(s, d.r_tilde), d.r_tilde)
    assert ind["fixed"] == 1 and abs(ind["fixed_modes"][0] + 1) < 1e-9
    assert np.any(np.abs(d.n22_eigenvalues + 1) < 1e-9)


def test_a_request_next_to_the_axis_is_refused_not_guessed():
    """A requested pole of −1e-320 is refused as invalid input (N22 could not be certified
    Hurwitz), not placed."""
    s = LinearSystem.from_matrices([[0, 1], [-2, -3]], [[0], [1]], [[1, 0]], [[0, 1]])
    with pytest.raises(InvalidSystem, match="imaginary"):
        darouach.design(s, poles=[-1e-320])
    assert linalg.near_axis([-1e-320])


# ------------------------------------------------------------------------ the campaign
def test_the_campaign_is_deterministic_and_counts_every_claim(tmp_path):
    """`make campaign` on a few systems: the same JSON twice, in this process and in 2 worker
    processes (fixed seeds, no timings), every claim with tried >= agreed, a counterexample
    exactly where they differ, written atomically."""
    out1, out2 = tmp_path / "a.json", tmp_path / "b.json"
    for out, where in ((out1, []), (out2, ["--jobs", "2"])):
        assert campaign.main(["--out", str(out), "--count", "2", "--count-special", "4", *where]) == 0
    assert out1.read_bytes() == out2.read_bytes()
    import json

    res = json.loads(out1.read_text())
    assert res["seed"] == campaign.SEED and res["claims"]
    for c in res["claims"]:
        assert 0 <= c["agreed"] <= c["tried"]
        assert (c["counterexample"] is None) == (c["agreed"] == c["tried"]), c["id"]
    assert set(res["drawn"]) == set(campaign.KINDS)
    assert not list(tmp_path.glob(".*.tmp"))
