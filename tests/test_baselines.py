"""The classical baselines of Chapters 1-2: Luenberger (2.2)-(2.6), the reduced-order
observer (2.46)-(2.55), Utkin's observer (2.60)-(2.74), the derivation checks, the claims
of ch1.toml / ch2.toml and Figures 1.3, 1.4.  Every property is checked independently
of the function that computes it (own eigenvalues, own residuals, own exact ranks)."""
import collections
import dataclasses

import numpy as np
import pytest
import scipy.linalg
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from replication import InvalidSystem, ObserverDoesNotExist, claims
from replication.examples import _baseline_derivations as der
from replication.examples import ch1_trajectories, ch2_baselines
from replication.examples.ch2_baselines import random_plant
from replication.observers import luenberger, reduced_order, utkin

from strategies import same_spectrum, stable_poles

DRAWN = collections.defaultdict(collections.Counter)


def teardown_module(module):
    for what, c in sorted(DRAWN.items()):
        print(f"\n[test_baselines] {what}: {dict(sorted(c.items()))}")


def exact_observable(A, C) -> bool:
    """Observability over the rationals, by sympy (independent of replication.linalg)."""
    n = A.shape[0]
    A_, C_ = sp.Matrix(A.astype(int).tolist()), sp.Matrix(C.astype(int).tolist())
    return sp.Matrix.vstack(*[C_ * A_ ** k for k in range(n)]).rank() == n




# ------------------------------------------------------------------ Luenberger (2.2)-(2.6)
@st.composite
def observable_plants(draw, n_max=4, general_C=True):
    n = draw(st.integers(2, n_max))
    p = draw(st.integers(1, n - 1))
    A, B, C = random_plant(np.random.default_rng(draw(st.integers(0, 2**32 - 1))), n, p, zero_p=0.3)
    if not general_C:
        C = np.hstack([np.eye(p), np.zeros((p, n - p))])
    obs = exact_observable(A, C)
    DRAWN["observable_plants (n, p, observable)"][(n, p, obs)] += 1
    return A, B, C, obs


@settings(max_examples=30)
@given(observable_plants(), st.data())
def test_luenberger_design_meets_2_5_and_theorem_2(plant, data):
    A, B, C, obs = plant
    if not obs:
        return
    poles = data.draw(stable_poles(A.shape[0]))
    o = luenberger.design(A, C, B=B, poles=poles)
    F = A - o.K @ C
    assert same_spectrum(np.linalg.eigvals(F), poles, 1e-6)
    assert np.max(np.abs(np.eye(len(A)) @ A - F - o.K @ C)) < 1e-12  # (2.5) with T = I, B := F, b a' := K C
    f = o.as_functional_observer()  # Theorem 2 (2.14a)-(2.14c) with L = I, residuals computed here
    assert np.max(np.abs(f["J"] @ C - (f["P"] @ A - f["N"] @ f["P"]))) < 1e-12
    assert np.max(np.abs(f["H"] - f["P"] @ B)) < 1e-15
    assert np.max(np.abs(np.eye(len(A)) - (f["D"] @ f["P"] + f["E"] @ C))) < 1e-15


def test_unobservable_stable_mode_is_kept_and_must_be_requested():
    A, C = np.diag([-3.0, 1.0]), np.array([[0.0, 1.0]])  # -3 is unobservable, stable
    o = luenberger.design(A, C)
    assert same_spectrum(o.achieved_poles, [-3.0, -1.0]) and same_spectrum(o.fixed_modes, [-3.0])
    conds = {c.label: c for c in o.conditions}
    assert not conds["(2.7)"].holds and conds["(2.6)"].holds
    with pytest.raises(InvalidSystem, match="fixed modes"):
        luenberger.design(A, C, poles=[-1.0, -2.0])


def test_undetectable_plant_is_refused_with_its_condition():
    with pytest.raises(ObserverDoesNotExist, match=r"\(2\.6\)") as exc:
        luenberger.design(np.diag([1.0, -1.0]), [[0.0, 1.0]])
    assert exc.value.condition.label == "(2.6)" and not exc.value.condition.holds
    assert "1" in exc.value.condition.detail  # names the unobservable unstable mode


def test_invalid_input_names_the_equation():
    with pytest.raises(InvalidSystem, match=r"\(2\.1\).*NaN"):
        luenberger.design([[np.nan, 0], [0, 1]], [[1, 0]])
    with pytest.raises(InvalidSystem, match=r"C \(2\.1\)"):
        luenberger.design(np.eye(2), [[1, 0, 0]])
    with pytest.raises(InvalidSystem, match="B \\(2\\.1\\)"):
        luenberger.design(np.eye(2), [[1, 0]], B=[[1], [0], [0]])
    with pytest.raises(InvalidSystem, match="left half-plane"):
        luenberger.design([[0, 1], [0, 0]], [[1, 0]], poles=[-1.0, 0.5])
    with pytest.raises(InvalidSystem, match="2 poles"):
        luenberger.design([[0, 1], [0, 0]], [[1, 0]], poles=[-1.0])


def test_simulated_observer_error_is_the_error_equation_and_linear_flow_is_exact():
    o = ch1_trajectories.luenberger_design()
    t = np.r_[np.linspace(0, 3, 301), 3.05, 3.3, np.linspace(3.5, 6, 26)]  # a non-uniform grid
    run = luenberger.simulate(o, [1.0, 2.0], [0.0, 0.0], t, np.cos(t)[:, None])
    every = slice(None, None, 7)  # scipy's expm costs ~ms per call: a sample of the grid suffices
    want = np.array([scipy.linalg.expm(o.F * tk) @ run.e[0] for tk in t[every]])
    assert np.max(np.abs(run.e[every] - want)) < 1e-12
    assert np.max(np.abs(luenberger.linear_flow(o.F, t, run.e[0])[every] - want)) < 1e-12


# ------------------------------------------------------------------ reduced order (2.46)-(2.55)
@settings(max_examples=25)
@given(observable_plants(n_max=5), st.booleans(), st.data())
def test_reduced_order_error_obeys_2_55(plant, selection, data):
    A, B, C, obs = plant
    m = C.shape[0]
    if selection:
        C = np.hstack([np.eye(m), np.zeros((m, A.shape[0] - m))])
        obs = exact_observable(A, C)
    if not obs:
        return
    poles = data.draw(stable_poles(A.shape[0] - m))
    o = reduced_order.design(A, B, C, poles=poles)
    P = o.partition
    T = P.T
    assert np.allclose(C @ np.linalg.inv(T), np.hstack([np.eye(m), np.zeros((m, A.shape[0] - m))]), atol=1e-12)
    if selection:
        assert np.array_equal(T, np.eye(A.shape[0]))  # y = [I 0] x needs no change of coordinates
    Ab, Bb = T @ A @ np.linalg.inv(T), T @ B
    A11, A12, A21, A22, B1, B2 = Ab[:m, :m], Ab[:m, m:], Ab[m:, :m], Ab[m:, m:], Bb[:m], Bb[m:]
    F = A22 - o.L @ A12
    assert same_spectrum(np.linalg.eigvals(F), poles, 1e-6)
    assert np.allclose(o.G, A21 - o.L @ A11 + F @ o.L, atol=1e-10) and np.allclose(o.H, B2 - o.L @ B1, atol=1e-12)
    t = np.linspace(0, 4, 201)
    run = reduced_order.simulate(o, A, B, np.arange(1.0, A.shape[0] + 1), np.zeros(A.shape[0] - m), t,
                                 np.sin(2 * t)[:, None])
    want = np.array([scipy.linalg.expm(F * tk) @ run.e[0] for tk in t[::10]])
    # e is a difference of numbers of the size of x̂2 = ξ + L y: plant-sized (the plant may diverge) times the gain
    scale = max(1.0, np.max(np.abs(run.x))) * (1.0 + np.max(np.abs(o.L)))
    assert np.max(np.abs(run.e[::10] - want)) < 1e-11 * scale
    # the estimate's error lies in the unmeasured coordinates only: x − x̂ = T⁻¹ [0; e]
    pad = np.hstack([np.zeros((len(t), m)), run.e])
    assert np.max(np.abs((run.x - run.xhat) - pad @ np.linalg.inv(T).T)) < 1e-11 * scale


@settings(max_examples=60)
@given(st.integers(2, 5), st.integers(0, 2**32 - 1), st.data())
def test_lemma_after_2_55_and_its_converse(n, seed, data):
    m = data.draw(st.integers(1, n - 1))
    A, _, _ = random_plant(np.random.default_rng(seed), n, m, zero_p=0.5)
    C = np.hstack([np.eye(m), np.zeros((m, n - m))])
    full, pair = exact_observable(A, C), exact_observable(A[m:, m:], A[:m, m:])
    DRAWN["lemma (n, m, (C,A) observable)"][(n, m, full)] += 1
    assert full == pair  # lemma (=>) and converse (<=)
    cond = reduced_order.conditions(A, C)[0]
    assert cond.holds == pair


def test_complement_rows_and_rank_deficient_C():
    assert np.array_equal(reduced_order.complement_rows([[0.0, 1.0, 0.0]]), np.eye(3)[[0, 2]])
    C = np.array([[1.0, 2.0, 0.0], [0.0, 1.0, 1.0]])
    R = reduced_order.complement_rows(C)
    assert np.allclose(R @ C.T, 0) and np.allclose(R @ R.T, np.eye(1)) and R[0, np.argmax(np.abs(R[0]))] > 0
    with pytest.raises(InvalidSystem, match=r"\(2\.46b\).*full row rank"):
        reduced_order.design(np.eye(3), None, [[1.0, 0, 0], [2.0, 0, 0]])


def test_reduced_order_refuses_undetectable_pair():
    A = np.array([[0.0, 0.0], [0.0, 1.0]])  # A12 = 0, A22 = 1: unstable and invisible
    with pytest.raises(ObserverDoesNotExist, match=r"\(2\.55\)"):
        reduced_order.design(A, None, [[1.0, 0.0]])


# ------------------------------------------------------------------ Utkin (2.60)-(2.74)
def _random_utkin(seed):
    rng = np.random.default_rng(seed)
    return ch2_baselines._utkin_random(rng)


def test_utkin_blocks_signs_and_reduced_order_form():
    obs, _ = _random_utkin(7)
    A = np.linalg.inv(obs.T) @ obs.Abar @ obs.T
    C = obs.K @ obs.T
    Ab = obs.T @ A @ np.linalg.inv(obs.T)
    k = obs.A11.shape[0]
    assert np.allclose(obs.T[k:], C)  # y is the last block of T x
    assert np.allclose(Ab[:k, :k] + obs.L1 @ Ab[k:, :k], obs.sliding_matrix)
    assert np.allclose(obs.Gamma, obs.M * np.vstack([obs.L1, -np.eye(obs.l)]))  # L1 v and -v of (2.67)-(2.68)
    ro = obs.as_reduced_order()
    assert np.allclose(ro["L"], -obs.L1) and np.allclose(ro["F"], obs.sliding_matrix)
    assert same_spectrum(np.linalg.eigvals(obs.sliding_matrix), obs.requested_poles, 1e-6)
    x1 = np.arange(1.0, k + 1)
    assert np.allclose(obs.equivalent_control(x1), obs.A21 @ x1)  # (2.73)


@pytest.mark.parametrize("seed", [3, 11])
def test_utkin_sliding_motion_converges_to_2_74(seed):
    """After reaching, ȳ ≡ 0 and x̄1 follows (2.74); the integrator's deviation from it
    is O(h²) (σ is held over a step), so halving h divides it by about 4."""
    obs, e0 = _random_utkin(seed)
    k, devs = obs.A11.shape[0], []
    for h in (2e-3, 1e-3):
        sim = utkin.simulate_error(obs, e0[:k], e0[k:], 2.0, h)
        ts = max(sim.reaching_times)
        assert np.isfinite(ts) and np.max(np.abs(sim.s[sim.t > ts])) <= 1e-12
        on = np.flatnonzero(sim.t >= ts + 2 * h)
        x1 = sim.x[on, :k]
        want = np.array([scipy.linalg.expm(obs.sliding_matrix * (sim.t[j] - sim.t[on[0]])) @ x1[0] for j in on[::50]])
        devs.append(np.max(np.abs(x1[::50] - want)) / np.max(np.abs(x1)))
    DRAWN["utkin convergence (seed: h, h/2 deviation)"][seed] = tuple(f"{d:.1e}" for d in devs)
    assert devs[1] < devs[0] / 2.8


def test_utkin_observer_on_the_plant_gives_the_mismatch_equations():
    r = ch2_baselines.utkin_observer_vs_error(np.random.default_rng(5))
    assert r["dev"] < 1e-7 and abs(r["ts_obs"] - r["ts_err"]) < 1e-9


def test_reaching_time_against_an_explicit_reference_with_a_much_smaller_step():
    obs = ch1_trajectories.utkin_design()
    sim, e = ch1_trajectories.utkin_errors(obs, ch1_trajectories.E0, 1e-3, 1.0)
    ts = sim.reaching_times[0]
    assert abs(ts - ch1_trajectories.closed_form_reaching_time(obs, ch1_trajectories.E0)) < 1e-12
    h = 1e-5  # 100 times smaller than the implicit step
    te, ee = ch1_trajectories.explicit_euler(obs, ch1_trajectories.E0, h, 0.65)
    first = te[np.argmax(ee[:, 0] <= 0)]  # e1 > 0 at the start, reaches 0 from above
    assert abs(first - ts) < 10 * h
    assert np.max(np.abs(ee[te > ts + 0.01, 0])) < 3 * obs.M * h  # the explicit run chatters at O(M h) only


def test_utkin_validation():
    A, B, C = np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]]), np.array([[1.0, 0.0]])
    for M in (0.0, -1.0, np.inf, "big"):
        with pytest.raises(InvalidSystem, match=r"\(2\.69\)"):
            utkin.design(A, B, C, M=M)
    Bb = np.array([[1.0], [2.0]])
    T = utkin.regular_form_transform(Bb)
    assert np.allclose(T @ Bb, [[0.0], [1.0]])  # (2.64): T B = [0; I]
    with pytest.raises(InvalidSystem, match=r"\(2\.61\)"):
        utkin.regular_form_transform([[1.0], [0.0]])
    with pytest.raises(ObserverDoesNotExist, match=r"\(2\.74\)"):
        utkin.design(np.diag([1.0, -1.0]), None, [[0.0, 1.0]], M=1.0)


# ------------------------------------------------------------------ derivations
EXPECTED_AS_PRINTED = {
    "luenberger_2_5": True, "luenberger_2_6": True, "obs_matrix_2_7": False,
    "ro_2_46_text": False, "ro_2_47": True, "ro_2_48": False, "ro_2_49": False, "ro_2_50": False, "ro_2_51": False,
    "ro_2_52": True, "ro_2_53": True, "ro_2_54": True, "ro_2_55": True,
    "utkin_2_60": False, "utkin_2_62": False, "utkin_2_64": True, "utkin_2_65_66": True, "utkin_2_67_68": False,
    "utkin_2_70_72": True, "utkin_2_73": True, "utkin_2_74": True,
}


def test_derivation_checks_decide_as_expected():
    for name, want in EXPECTED_AS_PRINTED.items():
        d = getattr(der, name)()
        assert d.holds_as_printed is want, name
        if not want:
            assert d.kind in (der.TYPO, der.PROOF_GAP, der.FALSE) and d.correction and d.counterexample, name
            assert d.corrected_holds is True, name  # the correction itself is verified
    # the zero test can say no
    assert not der.is_zero(der.A12 * der.xu - der.A12 * der.xuh)


def test_reduced_order_steps_on_a_numeric_instance():
    """(2.50) corrected, (2.51) corrected, (2.52b), (2.53), (2.54), (2.55c) with random numbers;
    and the printed (2.51) fails."""
    r = np.random.default_rng(1)
    m, k, q = 2, 3, 1
    A11, A12, A21, A22 = r.standard_normal((m, m)), r.standard_normal((m, k)), r.standard_normal((k, m)), r.standard_normal((k, k))
    B1, B2, L = r.standard_normal((m, q)), r.standard_normal((k, q)), r.standard_normal((k, m))
    xm, xu, xuh, u = r.standard_normal(m), r.standard_normal(k), r.standard_normal(k), r.standard_normal(q)
    xm_dot = A11 @ xm + A12 @ xu + B1 @ u
    xuh_dot = A22 @ xuh + A21 @ xm + B2 @ u + L @ (xm_dot - A11 @ xm - B1 @ u - A12 @ xuh)  # (2.50) corrected
    z, z_dot = xuh - L @ xm, xuh_dot - L @ xm_dot  # (2.51) corrected and its derivative (2.52a)
    F, G, H = A22 - L @ A12, A21 - L @ A11 + (A22 - L @ A12) @ L, B2 - L @ B1
    assert np.allclose(z_dot, (A22 - L @ A12) @ xuh + (A21 - L @ A11) @ xm + (B2 - L @ B1) @ u)  # (2.52b)
    assert np.allclose(z_dot, F @ z + G @ xm + H @ u)  # (2.53d), (2.54)
    xu_dot = A21 @ xm + A22 @ xu + B2 @ u
    assert np.allclose(xu_dot - xuh_dot, F @ (xu - xuh))  # (2.55c)
    assert not np.allclose(xuh_dot, z_dot)  # printed z = xhat_u would need z' = xhat_u'


def test_utkin_regular_form_leaves_input_terms_in_the_mismatch():
    """(2.67)-(2.68) with B1, B2 of (2.61) on the regular form (2.65)-(2.66): the mismatch
    derivative misses B1 u and (B2 - I) u; in output coordinates it is (2.70)-(2.71)."""
    r = np.random.default_rng(2)
    k, l = 2, 1
    A = r.standard_normal((k + l, k + l))
    B = r.standard_normal((k + l, l))
    T = utkin.regular_form_transform(B)
    Ab = T @ A @ np.linalg.inv(T)
    A11, A12, A21, A22 = Ab[:k, :k], Ab[:k, k:], Ab[k:, :k], Ab[k:, k:]
    B1, B2 = B[:k], B[k:]
    L1, v, u = r.standard_normal((k, l)), r.standard_normal(l), r.standard_normal(l)
    x1, x2, x1h, yh = r.standard_normal(k), r.standard_normal(l), r.standard_normal(k), r.standard_normal(l)
    x1_dot, x2_dot = A11 @ x1 + A12 @ x2, A21 @ x1 + A22 @ x2 + u  # (2.65)-(2.66), y = x2
    r70 = (A11 @ x1h + A12 @ yh + B1 @ u + L1 @ v - x1_dot) - (A11 @ (x1h - x1) + A12 @ (yh - x2) + L1 @ v)
    r71 = (A21 @ x1h + A22 @ yh + B2 @ u - v - x2_dot) - (A21 @ (x1h - x1) + A22 @ (yh - x2) - v)
    assert np.allclose(r70, B1 @ u) and np.allclose(r71, (B2 - np.eye(l)) @ u) and np.linalg.norm(r70) > 1e-3


def test_observability_index_as_printed_and_corrected():
    A = np.array([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [1, 0, 0, 0]], dtype=float)
    C = np.array([[1.0, 0, 0, 0]])
    assert ch2_baselines.observability_index(A, C) == 4
    printed = np.hstack([C.T, A.T @ C.T, A.T @ A.T])  # [C' A'C' (A')^2] as printed in (2.7)
    assert np.linalg.matrix_rank(printed) == 4  # already rank n at v = 3


# ------------------------------------------------------------------ claims and figures
@pytest.fixture(scope="module")
def ch1_result():
    return ch1_trajectories.run()


@pytest.fixture(scope="module")
def ch2_recomputed():
    with pytest.MonkeyPatch.context() as mp:  # smaller campaigns: the verdict logic is what is tested here
        for name, value in (("LEMMA_COUNT", 40), ("PLACEMENT_COUNT", 20), ("INDEX_COUNT", 30), ("UTKIN_COUNT", 1)):
            mp.setattr(ch2_baselines, name, value)
        return ch2_baselines.ch2_baseline_recomputed()


EXPECTED_VERDICTS = {
    "ch1.fig14_oscillatory": claims.DIFFERS, "ch2.utkin_kalman": claims.NOT_CHECKABLE,
    **{f"ch2.{k}": claims.ERRATUM for k, v in EXPECTED_AS_PRINTED.items() if not v},
}
BASELINE_SECTIONS = ("§2.2.1", "§2.2.2", "§2.2.5", "§2.3.3")
#: claims of those sections recomputed elsewhere: the closed loop (2.31) with Darouach's observer (ch2_darouach)
ELSEWHERE = {"ch2.closed_loop_2_31"}


def test_every_baseline_claim_is_recomputed_and_verdicts_are_as_found(ch1_result, ch2_recomputed):
    ch1_claims = claims.load("ch1")
    assert {c.id for c in ch1_claims} == set(ch1_result.recomputed)
    ch2_claims = [c for c in claims.load("ch2") if c.where.startswith(BASELINE_SECTIONS) and c.id not in ELSEWHERE]
    assert {c.id for c in ch2_claims} == set(ch2_recomputed)
    tally = collections.Counter()
    for c in ch1_claims + ch2_claims:
        rc = ch1_result.recomputed.get(c.id) or ch2_recomputed[c.id]
        v = claims.decide(c, rc)
        tally[v.verdict] += 1
        assert v.verdict == EXPECTED_VERDICTS.get(c.id, claims.REPRODUCED), (c.id, v.recomputed, v.note)
        if v.verdict != claims.REPRODUCED:
            assert v.note and v.note.strip(), c.id
        if v.verdict == claims.ERRATUM:  # every erratum here holds after a correction the code verified
            assert v.correction and "Holds only after correction" in v.note, c.id
            assert v.erratum_kind == getattr(der, c.id.removeprefix("ch2."))().kind, c.id
    DRAWN["verdicts"].update(tally)


def test_ch1_verdicts_follow_the_data(monkeypatch):
    """Real Luenberger poles (no spiral) and a sliding gain below the reaching bound must
    change the recomputed values: the claims come from the runs."""
    monkeypatch.setattr(ch1_trajectories, "LUENBERGER_POLES", [-1.0, -2.0])
    t = np.linspace(0, ch1_trajectories.T_END, 2001)
    rc, _ = ch1_trajectories._fig13_claims(ch1_trajectories.luenberger_design(), t)
    assert rc["ch1.fig13_spiral"].value is False and rc["ch1.fig13_arbitrary_start"].value is False
    monkeypatch.setattr(ch1_trajectories, "UTKIN_M", 0.5)
    monkeypatch.setattr(ch1_trajectories, "T_END", 3.0)
    rc, _ = ch1_trajectories._fig14_claims(ch1_trajectories.utkin_design())
    # M = 0.5 is below |A21 xbar1| = 1 at the start: the reaching condition fails, and so does the claim
    assert rc["ch1.fig14_e1_finite_time"].value is False and ">= M = 0.5" in rc["ch1.fig14_e1_finite_time"].display


def _thinned(result, every=10):
    """The Chapter 1 result with every figure array subsampled (same drawing code, less ink)."""
    def thin(v):
        if isinstance(v, np.ndarray) and v.ndim >= 1 and v.shape[0] > 100:
            return v[::every]
        if isinstance(v, tuple):
            return tuple(thin(x) for x in v)
        return v

    def thinned(d):  # a figure's data contract (replication.figures.data), every field thinned
        return dataclasses.replace(d, **{f.name: thin(getattr(d, f.name)) for f in dataclasses.fields(d)})
    data = {k: thinned(d) if k in ("fig1_3", "fig1_4") else d for k, d in result.data.items()}
    return dataclasses.replace(result, data=data)


def test_figures_1_3_and_1_4_are_deterministic(ch1_result, tmp_path):
    from replication.figures import fig1_3, fig1_4

    light = _thinned(ch1_result)
    for mod, name in ((fig1_3, "fig1_3"), (fig1_4, "fig1_4")):
        outs = []
        for sub in ("a", "b"):
            mod.make(light, tmp_path / sub, name)
            outs.append([(tmp_path / sub / "figures" / kind / f"{name}.{kind}").read_bytes() for kind in ("pdf", "svg")])
        assert outs[0] == outs[1] and all(len(b) > 1000 for b in outs[0])
