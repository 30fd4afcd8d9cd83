"""Chapter 5 on the flexible-joint robot: the LMI certificates re-checked by eigenvalues,
Condition 3 of every observer used, γ* bracketed, every counterexample really doing what its
claim says, the figures drawn, the verdicts computed."""
import numpy as np
import pytest

from replication import claims
from replication.examples import ch5_lipschitz as ex
from replication.observers import lipschitz as lp
from replication.tolerances import LMI_RECHECK_RTOL, SLIDING_ZERO

#: Condition 3 to this relative accuracy for every observer built (the design's own VERIFY_RTOL is
#: 1e-8; the designs reach ~1e-13)
COND3_RTOL = 1e-8
#: random Z2 drawn for the σ_min(N22) ≤ 1 bound, and their scale
SIGMA_DRAWS, SIGMA_SCALE = 200, 100.0


@pytest.fixture(scope="module")
def res(ch5_chapter):
    return ch5_chapter.result  # the session's run (tests/conftest.py), shared with test_counterexamples


@pytest.fixture(scope="module")
def verdicts(res):
    return {v.id: v for v in claims.evaluate("ch5", res.recomputed)}


def test_verdicts_are_computed_and_explained(verdicts):
    expected = {"ch5.rank_assumption": "ERRATUM", "ch5.thm1_sufficiency": "ERRATUM", "ch5.thm1_necessity": "ERRATUM",
                "ch5.thm2": "ERRATUM", "ch5.cond_C_hurwitz": "REPRODUCED",
                # false for "N22 is Hurwitz" read literally, true for "can be made": the same readings as ch4's wording
                "ch5.n22_hurwitz_from_5_18b": "DIFFERS",
                "ch5.not_sufficient_5_18b": "REPRODUCED", "ch5.lmi_printed_conformable": "ERRATUM",
                "ch5.lmi_printed_sufficient": "ERRATUM",
                "ch5.lmi_F22T_R": "ERRATUM", "ch5.lmi_I_r": "ERRATUM", "ch5.eq_5_29": "ERRATUM",
                "ch5.eq_5_27_5_28": "REPRODUCED"}
    assert {k: v.verdict for k, v in verdicts.items()} == expected
    for v in verdicts.values():
        if v.verdict != claims.REPRODUCED:
            assert v.note and v.note.strip(), v.id
        if v.verdict == claims.ERRATUM:
            assert v.erratum_kind in claims.ERRATUM_KINDS, v.id
        assert "/work/" not in (v.note or "") + v.recomputed


def test_lmi_certificates_recheck_by_eigenvalues(res):
    for fn, entry in res.data["lmi"].items():
        d, bl = entry["design"], entry["blocks"]
        c = d.stabilisation.certificate
        M = lp.lmi_matrix(c["R"], c["T"], c["beta1"], c["beta2"], bl["F22"], bl["G2"], bl["P1"], bl["P2"], ex.GAIN_SMALL)
        assert np.max(np.linalg.eigvalsh((M + M.T) / 2)) < -LMI_RECHECK_RTOL * np.linalg.norm(M, 2), fn
        assert np.min(np.linalg.eigvalsh(c["R"])) > LMI_RECHECK_RTOL and min(c["beta1"], c["beta2"]) > 0, fn
        rt = d.r_tilde
        N22 = bl["F22"] - np.linalg.solve(c["R"], c["T"]) @ bl["G2"]  # (5.27)
        assert np.allclose(N22, d.N_blocks[rt:, rt:], atol=1e-12) and np.max(np.linalg.eigvals(N22).real) < 0


def _observers(res):
    th1, th2, pub = res.data["th1"], res.data["th2"], res.data["published_study"]
    lmi = res.data["lmi"]
    yield lmi["z234"]["small"], th1["nec"], "necessity"
    yield lmi["z234"]["small"], th1["lit"], "literal"
    for fn in ex.FUNCTIONALS:
        yield lmi[fn]["small"], lmi[fn]["design"], fn
    for run in th2["runs"].values():
        yield lmi["z234"]["small"], run["design"], "thm2"
    yield lmi["z34"]["pub"], pub["placed"], "placed"
    yield lmi["z234"]["pub"], pub["d_structured"], "structured"


def test_condition3_holds_for_every_observer_used(res):
    n = 0
    for s, obs, label in _observers(res):
        R = obs.P @ s.A - obs.N @ obs.P - obs.J @ s.C
        assert np.max(np.abs(R)) <= COND3_RTOL * max(1.0, np.linalg.norm(s.A, 2)), label
        assert np.allclose(obs.P, s.L - obs.E @ s.C, atol=1e-12) and np.allclose(obs.H, obs.P @ s.B, atol=1e-12)
        assert ex.condition3_residual(s, obs) <= COND3_RTOL, label
        n += 1
    assert n == 8


def test_free_parameter_observer_matches_the_design(res):
    """core.assemble with the design's own Z1, Z2, Γ1 gives the design's observer, verified or not;
    unverified it accepts what the design refuses (Γ1 = 0, N22 not Hurwitz)."""
    from replication.errors import InvalidSystem, NumericallyUnreliable
    from replication.observers import core

    s, d = res.data["lmi"]["z234"]["small"], res.data["lmi"]["z234"]["design"]
    for verified in (True, False):
        o = core.assemble(lp.SPEC, s, Z1=d.Z1, Z2=d.Z2, Gamma1=d.Gamma[:d.r_tilde], verified=verified)
        for k in ("N", "J", "H", "E", "P", "Gamma", "K_surface", "G"):
            assert np.allclose(getattr(o, k), getattr(d, k), atol=1e-12), k
    zh, y = np.array([0.3, -1.0, 2.0]), np.array([0.5, 1.5])
    sim = ex.closed_loop(s, d, "same", t_end=0.05)
    assert np.allclose(sim["ey"][-1], d.sliding_variable(sim["zhat"][-1], sim["x"][-1] @ s.C.T))
    nec = res.data["th1"]["nec"]  # Γ = 0 and an unstable N22: only unverified
    o = core.assemble(lp.SPEC, s, Z1=nec.Z1, Z2=nec.Z2, Gamma1=np.zeros((1, 1)), verified=False)
    assert np.array_equal(o.N, nec.N) and not o.verification.ok
    with pytest.raises(NumericallyUnreliable, match="not Hurwitz"):
        core.verify(o)
    with pytest.raises(InvalidSystem, match="stabilising"):
        core.assemble(lp.SPEC, s, Z1=nec.Z1, Z2=nec.Z2, Gamma1=np.zeros((1, 1)))


def test_gamma_star_is_bracketed_by_a_feasible_and_an_infeasible_solve(res):
    for fn, entry in res.data["lmi"].items():
        b, g = entry["blocks"], entry["gstar"]
        solve = lambda gam, b=b: lp.solve_lmi(b["F22"], b["G2"], b["P1"], b["P2"], gam)["feasible"]  # noqa: E731
        assert 0.97 < g < 0.99, (fn, g)
        assert solve(g) and not solve(g * (1 + 2 * ex.BISECTION_REL)), fn
        assert not solve(1.0) and not solve(ex.GAIN_PUBLISHED) and solve(ex.GAIN_SMALL), fn
        assert not entry["conds"][lp.LMI_LABEL].holds and entry["conds"]["(5.18b)"].holds


def test_sigma_min_of_N22_is_at_most_one_for_every_Z2(res):
    """The structural bound behind γ* < 1: the second column of N22 is (1, 0) whatever Z2."""
    rng = np.random.default_rng(7)
    for fn, entry in res.data["lmi"].items():
        F22, G2 = entry["blocks"]["F22"], entry["blocks"]["G2"]
        sig = [np.linalg.svd(F22 - SIGMA_SCALE * rng.standard_normal((2, G2.shape[0])) @ G2, compute_uv=False)[-1]
               for _ in range(SIGMA_DRAWS)]
        print(f"{fn}: sigma_min(N22) over {SIGMA_DRAWS} random Z2: min {min(sig):.3g}, median {np.median(sig):.3g}, "
              f"max {max(sig):.3g}")
        assert max(sig) <= 1 + 1e-12 and entry["fixed_column"]


def test_sliding_run_reaches_and_stays_and_converges(res):
    """At the horizon its design gives (t_s + 2 ln(1e5)/σ, σ the slowest mode of N22), not at a fixed
    10 s: the certificate of the stated criterion has a slower N22 than the solver's maximum-margin point."""
    run, plain = res.data["th1"]["sufficiency"][0], res.data["th1"]["plain"]
    sl, ts = run["sim"], run["onset"]
    assert 0 < ts < 2 and run["first"] == ts and np.max(np.abs(sl["ey"][sl["t"] > ts])) <= SLIDING_ZERO
    at = np.flatnonzero(sl["t"] >= run["horizon"] * (1 - 1e-9))[0]
    assert np.linalg.norm(sl["e"][at]) < 1e-5 * np.linalg.norm(sl["e"][0])
    assert np.linalg.norm(plain["e"][-1]) > 0.3 * np.linalg.norm(plain["e"][0])  # Γ = 0 with N11 ≈ 0: slow


def test_theorem1_necessity_counterexample(res):
    th1 = res.data["th1"]
    nec, cert, run = th1["nec"], th1["nec_cert"], th1["nec_run"]
    assert np.allclose(np.sort(np.linalg.eigvals(nec.N).real), sorted(ex.NEC_POLES), atol=1e-6)
    assert np.max(np.linalg.eigvals(nec.N[1:, 1:]).real) > 0.4 and np.allclose(nec.Gamma, 0)
    X = cert["X"]
    b, c, _ = ex._f_direction(res.data["lmi"]["z234"]["small"], 1)
    for th in (-ex.GAIN_SMALL, ex.GAIN_SMALL):
        Av = nec.N + th * np.outer(nec.P @ b, c)
        assert np.max(np.linalg.eigvalsh(X @ Av + Av.T @ X)) < -1e-3
    assert np.min(np.linalg.eigvalsh(X)) > 1e-3
    assert np.linalg.norm(run["e"][-1]) < 1e-2 * np.linalg.norm(run["e"][0])
    after = run["t"] > run["reaching"]
    assert np.max(np.abs(run["ey"][after])) > 0.05  # crosses e_y = 0 and leaves it: no sliding


def test_literal_condition1_counterexample(res):
    lit, lr = res.data["th1"]["lit"], res.data["th1"]["lit_run"]
    assert abs(lr.reaching_times[0] - np.log(2.0)) < 1e-9  # e_y' = -e_y - 1 from 1
    e1 = lr.x[-1, 1:]
    assert np.allclose(e1, [1.0, 1.0], atol=1e-12) and np.allclose(lit.N[1:, 1:] @ e1, 0, atol=1e-12)


def test_theorem2_counterexample_diverges_and_larger_gain_converges(res):
    runs = res.data["th2"]["runs"]
    bad, good = runs[ex.THM2_GAMMA1_SMALL], runs[ex.THM2_GAMMA1_LARGE]
    for r in (bad, good):
        assert abs(r["design"].N_blocks[0, 0] - ex.THM2_N11) < 1e-9 and r["design"].stabilisation.margin > 0.1
    assert np.isfinite(bad["sim"]["stopped"]) and np.linalg.norm(bad["sim"]["e"][-1]) > ex.DIVERGED
    assert not np.isfinite(bad["sim"]["reaching"])
    assert np.isfinite(good["sim"]["reaching"]) and good["converged"]["ok"]  # 1e-5 of ||e(0)|| at its design's horizon
    assert bad["smooth"]["valid"] and abs(bad["smooth"]["diverged_at"] - bad["sim"]["stopped"]) < 0.1  # two integrators
    ly = res.data["th2"]["lyap"]
    assert ly["on_surface_violations"] == 0 and ly["off_exceeds"] > 0 and ly["off_vdot_positive"] > 0


def test_5_18b_counterexample_really_diverges(res):
    pub = res.data["published_study"]
    assert np.linalg.norm(pub["Delta"], 2) <= ex.GAIN_PUBLISHED * (1 + 1e-12)
    assert np.max(np.linalg.eigvals(pub["A_err"]).real) > 2.0
    e = pub["lin_e"]
    assert np.linalg.norm(e[-1]) > 1e3 * np.linalg.norm(e[0])
    # the linear f has exactly that Lipschitz constant, and f̃ = (0, 0, Δ e) as used
    f = pub["lin_system"].f
    xi, d = np.array([1.0, 2.0, 0.3, -0.7]), np.array([0.0, 0.0, 0.4, 0.1])
    assert np.allclose(f(xi) - f(xi - d), np.concatenate([[0, 0], pub["Delta"] @ d[2:]]))
    # placed N22 is Hurwitz and the robot's own f converges with it
    assert np.max(np.linalg.eigvals(pub["placed"].N).real) < 0 and np.linalg.norm(pub["own"]["e"][-1]) < 1e-3


def test_structured_certificate_for_the_published_robot(res):
    st, run = res.data["published_study"]["structured"], res.data["published_study"]["structured_run"]
    assert st["holds"]
    R = st["R"]
    for Av in st["vertices"]:
        assert np.max(np.linalg.eigvalsh(R @ Av + Av.T @ R)) < 0
    assert np.isfinite(run["reaching"]) and np.max(np.abs(run["ey"][run["t"] > run["reaching"]])) <= SLIDING_ZERO
    assert np.linalg.norm(run["e"][-1]) < 1e-4


def test_lipschitz_estimate_is_a_tight_lower_bound(res):
    for key, g in (("small", ex.GAIN_SMALL), ("published", ex.GAIN_PUBLISHED)):
        est = res.data["lipschitz"][key]
        print(f"{key}: sampled Lipschitz estimate {est['estimate']:.6g} (g = {g}), quartiles {est['quartiles']}")
        assert 0.99 * g <= est["estimate"] <= g * (1 + 1e-9)


def test_campaigns():
    t = ex.rank_campaign(count=100)["tally"]
    print("rank campaign:", t)
    assert t["identity fails"] == 0 and t["assumption holds and p~ > 0"] == 0 and t["assumption holds"] > 20
    c = ex.lmi_campaign(count=8)
    print("LMI campaign:", c["tally"], c["sizes"])
    assert c["tally"]["feasible"] >= 4 and not c["bad"] and c["worst"] < 0


def test_figures_are_drawn(res, tmp_path):
    import importlib

    from replication.figures import style

    for spec in res.figures:
        assert spec.name.startswith("fig5_") and spec.claims and spec.assumptions  # the report lists both
        assert set(spec.claims) <= set(res.recomputed) and {a.id for a in res.assumptions} >= set(spec.assumptions)
        importlib.import_module(f"replication.figures.{spec.name}").make(res, tmp_path, spec.name)
        assert style.pdf_path(tmp_path, spec.name).stat().st_size > 1000
        assert style.svg_path(tmp_path, spec.name).stat().st_size > 1000


def test_bench_table():
    from replication.observers import lipschitz_bench

    text = lipschitz_bench.markdown(repeat=1, bisections=1)
    assert text.count("| z34 |") == 5 and text.count("| z234 |") == 5 and "Targets" in text


def test_the_reduced_lmi_has_the_margin_of_the_full_one():
    """lipschitz.reduced_blocks: T only through T [G2 P2], P only through P Pᵀ; the solver's
    smaller LMI has the optimal margin of the full (p − p̃ + 2n)-sized one, and its
    certificate passes the re-check on the full matrix."""
    import cvxpy as cp

    from replication.observers import lipschitz as lp

    rng = np.random.default_rng(5)
    m, k, n = 2, 6, 9
    F22 = -np.eye(m) + 0.3 * rng.standard_normal((m, m))
    G2, P1, P2 = rng.standard_normal((k, m)), 0.3 * rng.standard_normal((m, n)), 0.3 * rng.standard_normal((k, n))
    G2[3:], P2[3:] = G2[:3], P2[:3]  # rows 3..5 repeat rows 0..2: [G2 P2] has rank 3 < k
    assert lp.reduced_blocks(G2, P1, P2)[3].shape == (k, 3)
    sol = lp.solve_lmi(F22, G2, P1, P2, 0.05)
    R, T = cp.Variable((m, m), symmetric=True), cp.Variable((m, k))
    b1, b2, t = cp.Variable(nonneg=True), cp.Variable(nonneg=True), cp.Variable()
    M = lp.lmi_matrix(R, T, b1, b2, F22, G2, P1, P2, 0.05)
    cons = [R << np.eye(m), R >> t * np.eye(m), (M + M.T) / 2 << -t * np.eye(M.shape[0]), b1 >= t, b2 >= t]
    cp.Problem(cp.Maximize(t), cons).solve(solver=cp.CLARABEL)
    assert sol["feasible"] and abs(sol["margin"] - t.value) <= 1e-6 * max(1.0, abs(t.value))
    assert sol["max_eig_M"] < 0 and sol["T"].shape == (m, k)


def test_verdicts_resting_on_the_certificate_do_not_depend_on_it(verdicts, res):
    """Choice invariance: Theorem 1's sufficiency and Theorem 2's counterexample hold over every
    certificate of CERTIFICATE_SAMPLES, each run to the horizon its design gives."""
    for cid in ("ch5.thm1_sufficiency", "ch5.thm2"):
        v = verdicts[cid]
        assert v.differs_kind is None and v.choices and f"of {len(ex.CERTIFICATE_SAMPLES)} choices" in v.choices, cid
    runs = res.data["th1"]["sufficiency"]
    assert len(runs) == len(ex.CERTIFICATE_SAMPLES) and all(r["ok"] for r in runs)
    for r in runs:  # the horizon follows from the design's slowest mode, not a fixed T_END
        assert r["horizon"] == pytest.approx(r["onset"] + ex.HORIZON_FACTOR * np.log(1 / ex.CONVERGED) / r["sigma"])


def test_the_stated_certificate_criterion_is_bounded_and_reproducible():
    """The least ||T||_F + tr R certificate at half the optimal margin: the same on two solves, with its
    own margin half the optimum, and a bounded Z2 (the maximum-margin point's T is not bounded)."""
    b, _ = lp.lmi_data(ex.robot("z234", ex.GAIN_SMALL))
    a = lp.solve_lmi(b["F22"], b["G2"], b["P1"], b["P2"], ex.GAIN_SMALL)
    c = lp.solve_lmi(b["F22"], b["G2"], b["P1"], b["P2"], ex.GAIN_SMALL)
    assert a["feasible"] and "least" in a["criterion"]
    np.testing.assert_allclose(a["Z2"], c["Z2"], rtol=1e-6, atol=1e-9)
    assert a["certificate_margin"] == pytest.approx(lp.CERTIFICATE_MARGIN_FRACTION * a["margin"], rel=1e-3)


def test_the_printed_lmi_is_no_certificate():
    """Item 8: each conformable form of the printed (5.20) has a feasible point with a non-Hurwitz N22,
    found exactly and confirmed in floating point."""
    for w in ex.PRINTED_LMI_WITNESSES:
        c = ex.printed_lmi_counterexample(w)
        assert c["counterexample"], w["form"]
        assert c["exact"]["negative_definite"] and not c["exact"]["n22_hurwitz"]
        assert c["floats"]["max_eig_M"] < 0 <= c["floats"]["max_re_n22"]
        # the corrected LMI at the same point is not satisfied (it is sufficient: N22 would be Hurwitz)
        d = c["data"]
        import sympy as sp
        R, T = sp.Matrix(w["R"]).applyfunc(sp.Rational), sp.Matrix(w["T"]).applyfunc(sp.Rational)
        N22 = d["F22"] - R.inv() @ T @ d["G2"]
        assert not (-(R @ N22 + N22.T @ R)).is_positive_definite
