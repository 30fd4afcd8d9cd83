"""The performance evaluation (issue 21 item 5) and the sampled-data study (item 4): the full-order
UIO against the exact error flow, the evaluation's metrics and noise against their definitions,
decoupling of the unknown input by every UI observer, and the sampled-data thresholds against
simulations."""
import numpy as np
import pytest
import scipy.linalg
from hypothesis import given
from hypothesis import strategies as st

from replication import evaluation as ev
from replication.errors import ObserverDoesNotExist
from replication.families import FAMILIES
from replication.observers import uio
from replication.simulate.sampled_data import euler_divergence_step


def _pmsm():
    from replication.examples import beyond_evaluation

    return beyond_evaluation.setups()["unknown-input"]


# ------------------------------------------------------------------ UIO
def test_uio_error_is_the_flow_of_F_whatever_the_unknown_input():
    """ζ' = F ζ + T B u + K y, x̂ = ζ + H y on a plant with a step unknown input: e = x − x̂ must be
    exp(F t) e(0) exactly (oracle: the joint linear system propagated by expm)."""
    rng = np.random.default_rng(3)
    pl = FAMILIES["unknown-input"].sized(rng, 4, 2, 2, 1)
    s = pl.system
    o = uio.design(s.A, s.B, s.C, s.D, poles=[-1.0, -1.5, -2.0, -2.5])
    assert max(o.residuals().values()) < 1e-9
    n, m, q = 4, s.B.shape[1], s.D.shape[1]
    # joint state [x; ζ], inputs u, v held constant: exact by the exponential of the augmented matrix
    Aj = np.block([[s.A, np.zeros((n, n))], [o.K @ s.C, o.F]])
    Bj = np.vstack([np.hstack([s.B, s.D]), np.hstack([o.T @ s.B, np.zeros((n, q))])])
    aug = np.zeros((2 * n + m + q, 2 * n + m + q))
    aug[:2 * n, :2 * n], aug[:2 * n, 2 * n:] = Aj, Bj
    x0, zeta0 = rng.standard_normal(n), rng.standard_normal(n)
    w = np.concatenate([x0, zeta0, np.ones(m), 3.0 * np.ones(q)])
    for t in (0.5, 2.0):
        X = scipy.linalg.expm(aug * t) @ w
        x, zeta = X[:n], X[n:2 * n]
        e0 = x0 - (zeta0 + o.H @ s.C @ x0)
        assert np.allclose(x - (zeta + o.H @ s.C @ x), scipy.linalg.expm(o.F * t) @ e0, atol=1e-9)


def test_uio_needs_the_matching_condition():
    A, C = np.diag([-1.0, -2.0, -3.0]), np.array([[1.0, 0, 0]])
    with pytest.raises(ObserverDoesNotExist, match="matching"):
        uio.design(A, None, C, np.array([[0.0], [1.0], [0.0]]))  # C D = 0, D ≠ 0


# ------------------------------------------------------------------ metrics, noise, poles
def test_metrics_follow_their_definitions():
    t = np.linspace(0, 10, 1001)
    err = np.exp(-t)
    m = ev.metrics(t, err, 1.0, 5.0)
    assert m.settling == pytest.approx(-np.log(0.02), abs=0.011)  # first time below 2 %, for good
    assert m.peak == pytest.approx(np.exp(-5.0), rel=1e-12) and m.overshoot == 1.0 and not m.diverged
    assert m.rms == pytest.approx(np.sqrt((np.exp(-10) - np.exp(-20)) / 2 / 5), rel=1e-4)
    grow = ev.metrics(t, np.exp(2 * t), 1.0, 5.0)  # e^20 / e^10 > PERF_DIVERGED over the second half
    assert grow.diverged and np.isinf(grow.rms)
    bounded = ev.metrics(t, 1e4 * np.abs(np.sin(7 * t)), 1.0, 5.0)  # large but not growing: not diverged
    assert not bounded.diverged and bounded.overshoot > 1e3


@given(st.floats(1e-3, 1.0), st.integers(0, 2 ** 31))
def test_band_limited_noise_has_the_requested_std_and_is_reproducible(std, seed):
    n = ev.band_limited_noise(std, 2, 5.0, seed)
    ts = np.linspace(0, 2000, 40001)
    v = n(ts)
    assert v.shape == (ts.size, 2) and np.array_equal(v, ev.band_limited_noise(std, 2, 5.0, seed)(ts))
    assert np.allclose(v.std(axis=0), std, rtol=0.1)


def test_baseline_poles_are_no_slower_than_the_smfo_and_keep_fixed_modes():
    got = ev.baseline_poles([-0.15], 3, fixed=[-2.0])
    assert got[0] == -2.0 and all(z.real <= -0.15 for z in got) and len(set(got)) == 3


def test_without_sliding_is_the_same_algebra_with_r_tilde_zero():
    from replication.examples import ch3_neutral
    from replication.observers import SPECS, core

    s = ch3_neutral.system()
    d = core.design(ev.without_sliding(SPECS["neutral"]), s, poles=[-4.0, -6.0])
    assert d.r_tilde == 0 and d.N.shape == (2, 2) and max(d.relative_residuals().values()) < 1e-10
    assert sorted(np.linalg.eigvals(d.N).real) == pytest.approx([-6.0, -4.0])


# ------------------------------------------------------------------ compare
@pytest.fixture(scope="module")
def pmsm_comparison():
    s, setup = _pmsm()
    short = ev.Setup(**{**setup.__dict__, "t_end": 60.0, "window": 30.0, "breaks": (15.0,),
                        "disturbance": lambda ts: np.where(np.atleast_1d(ts)[:, None] >= 15.0, 0.2, 0.0)})
    return ev.compare(s, short, scenarios=ev.SCENARIOS[:3])


def test_every_unknown_input_observer_is_decoupled_from_the_load(pmsm_comparison):
    """P D = 0 (SMFO, functional Luenberger) and T D = 0 (UIO): the load step changes no error."""
    c = pmsm_comparison
    assert not c.missing
    for o in ("SMFO", "functional Luenberger", "full order"):
        a, b = c.runs[(o, "initial error")][1], c.runs[(o, "unknown input")][1]
        assert np.allclose(a, b, rtol=1e-6, atol=1e-9 * max(1.0, a.max()))


def test_compare_reports_the_errors_it_measured(pmsm_comparison):
    c = pmsm_comparison
    for (o, sc), m in c.table.items():
        t, err = c.runs[(o, sc)]
        assert m == ev.metrics(t, err, float(np.linalg.norm(c.setup.e0)), c.setup.window)
    assert c.table[("SMFO", "noise")].rms > 10 * c.table[("SMFO", "initial error")].rms


def test_the_neutral_full_order_observer_is_refused_with_its_reason():
    from replication.examples import ch3_neutral

    s = ch3_neutral.system()
    setup = ev.Setup(u=lambda ts: np.zeros((np.atleast_1d(ts).size, 1)), disturbance=None, x0=ch3_neutral.PHI,
                     e0=[1.0, 1.0], t_end=1.0, h=0.05, window=0.5, noise_std=0.0, noise_band=1.0, sliding_gain=0.3)
    cands, missing = ev.candidates(s, setup)
    assert [c.name for c in cands] == ["SMFO", "functional Luenberger"]
    assert "spectral radius 2 >= 1" in missing["full order"]


# ------------------------------------------------------------------ sampled data
def test_euler_divergence_step_is_where_the_spectral_radius_reaches_one():
    N = np.array([[-0.05, -1.4], [0.036, -0.15]])
    h = euler_divergence_step(N)
    rho = lambda hh: max(abs(np.linalg.eigvals(np.eye(2) + hh * N)))  # noqa: E731
    assert rho(h * (1 - 1e-9)) < 1 < rho(h * (1 + 1e-6))
    assert euler_divergence_step([[0.1]]) == 0.0


def test_sampled_study_thresholds_against_simulations():
    """h_chatter < h_div; below h_div the naive Euler observer is bounded, beyond it the error grows;
    the discrete design's steady error stays at the decayed initial error at every h; the naive
    e_y obeys the band theorem with its own disturbance."""
    from replication.examples import beyond_sampled as bs
    from replication.examples.ch4_drive import drive_design

    st = bs.sampled_study()
    assert st["h_chatter"] < st["h_div"]
    assert all(b["holds"] for b in st["band_check"] if b.get("checked"))
    assert max(st["runs"]["discrete"]["e1_pp"]) < 1e-6
    des = drive_design()
    over = bs.study_runs(1.5 * st["h_div"], des, ("euler",))["euler"]
    assert np.isfinite(over.diverged_at)  # beyond h_div the naive observer's error runs away


def test_law_study_meets_its_proved_bands():
    from replication.examples import beyond_sampled as bs

    ls = bs.law_study()
    for key, v in ls["laws"].items():
        assert v["in_band"] and v["e1_ok"], key
        assert v["reached"] is not None and v["reached"] <= 5
    saw = bs.sawtooth_band()
    assert saw["measured"] <= saw["predicted"] and saw["measured_pp"] == pytest.approx(saw["sigma"], rel=0.05)
