"""§2.3.5 on substitute data (examples/ch2_comparison/): integrators against the suite's reference
integrator and against each other, Filippov sticking, the equal-noise rule, step-size independence
of the verdicts, the claim logic, the figures."""
import math

import numpy as np
import pytest

from replication import claims
from replication.examples import ch2_comparison as cmp
from replication.simulate.sliding import simulate_sliding

#: two implementations of the same implicit step (same grid, no arrival inside a step) agree to
#: rounding of the exact propagators: 1e-9 relative leaves four decades for the Taylor/Padé difference
SAME_SCHEME = 1e-9
#: RK4 (NESO integrator) against the exact discretization (linear ESO): local error ~ (h ω)^5/120 ≈ 1e-10
#: at h ω ≈ 0.03, summed over 3000 steps; 1e-6 relative to the signal is three decades above that
RK4_VS_EXACT = 1e-6
#: the simulated noise-only RMS is a 1 s sample of a process with ~10 ms correlation time (about 100
#: independent values): its relative standard error is ~7 %, so 20 % is a 3-sigma check of the scaling
NOISE_STAT = 0.2
#: a stuck plant (|u| below the Coulomb level) must keep exactly zero speed: rounding only
STUCK = 1e-12
#: break-away from rest against constant friction has a closed form; the exact scheme reproduces it to
#: rounding (1e-9 relative), RK4 to its truncation error ((a h)^5/120 ≈ 3e-14 per step) plus rounding (1e-8)
CLOSED_FORM_EXACT, CLOSED_FORM_RK4 = 1e-9, 1e-8


@pytest.fixture(scope="module")
def result():
    return cmp.run()


@pytest.fixture(scope="module")
def verdicts(result):
    return {v.id: v for v in claims.evaluate(cmp.CHAPTER, result.recomputed)}


def _noise(n=2000, std=cmp.NOISE_STD):
    return cmp.noise_record(n, std)


# ------------------------------------------------------------------ integrators
def test_linear_scheme_equals_the_reference_integrator():
    """simulate_linear_sign and replication.simulate.sliding.simulate_sliding on plant + SMO with friction:
    the same implicit step, so the same trajectory when no arrival falls inside a step (the SMO starts on its
    surface; the noise is small enough for it to stay there)."""
    plant, obs = cmp.PLANTS["friction"], cmp.smo(40.0)
    noise = _noise(200, std=1e-5)
    N = 300
    v = noise[np.arange(N) // cmp.STEPS_PER_SAMPLE]
    A, Gam, K = cmp.joint_linear(plant, obs)
    x0 = np.array([0.0, 0.0, noise[0], 0.0])
    w = np.zeros((N, 4))
    w[:, 1] = plant.b * cmp.U_STEP
    w[:, 3] = obs.Gu[1] * cmp.U_STEP
    X, S = cmp.simulate_linear_sign(A, Gam, K, x0, cmp.H, np.repeat(w[:, None, :], 3, axis=1),
                                    cmp.sign_offsets(plant, obs, v))
    Ts = cmp.NOISE_TS
    # the noise value on (jTs, (j+1)Ts]
    left = lambda t: noise[np.clip(np.ceil(np.asarray(t) / Ts - 1e-9).astype(int) - 1, 0, None)]
    ref = simulate_sliding(A, Gam, K, x0, N * cmp.H, cmp.H,
                           w=lambda t: w[0], w_many=lambda ts: np.tile(w[0], (len(ts), 1)),
                           c=lambda t: np.array([0.0, -float(left(t))]),
                           c_many=lambda ts: np.stack([np.zeros(len(ts)), -left(ts)], axis=1))
    print(f"reference: {ref.n_steps} steps for {N}; "
          f"SMO on its surface on {np.mean(np.abs(S[1:, 1]) < 1):.3f} of the steps")
    assert ref.n_steps == N, "an arrival inside a step: the test premise does not hold"
    assert np.max(np.abs(X - ref.x)) <= SAME_SCHEME * np.max(np.abs(ref.x))
    assert np.all(np.abs(S[1:, 1]) < 1)  # sliding throughout: the case tests the implicit selection


def test_rk4_scheme_equals_the_exact_scheme_on_the_linear_eso():
    """With δ very large, fal is linear on every error reached and the NESO is the linear ESO: the RK4
    integrator (with its implicit friction sign) and the exact discretization must agree."""
    noise = _noise()
    for cond in ("nominal", "friction"):
        lin = cmp.open_loop_run("LESO", 60.0, cmp.PLANTS[cond], noise)
        N = len(lin["t"]) - 1
        X, _ = cmp.simulate_neso(cmp.PLANTS[cond], 60.0, noise[np.arange(N) // cmp.STEPS_PER_SAMPLE], u=cmp.U_STEP,
                                 delta=1e3)
        err = np.max(np.abs(X[:, :4] - np.hstack([lin["x"], lin["est"]])), axis=0)
        scale = np.max(np.abs(X[:, :4]), axis=0)
        print(cond, "max |RK4 - exact| / scale per state:", err / scale)
        assert np.all(err <= RK4_VS_EXACT * scale)


@pytest.mark.parametrize("u", [0.3, -0.45])
def test_friction_below_breakaway_sticks_in_both_integrators(u):
    """|u| < F_c from rest: the Filippov solution stays at rest (σ interior, ω ≡ 0)."""
    plant = cmp.PLANTS["friction"]
    N = 400
    A, Gam, K = cmp.joint_linear(plant, cmp.hgo())
    w = np.zeros((N, 4))
    w[:, 1], w[:, 3] = plant.b * u, plant.b * u
    X, S = cmp.simulate_linear_sign(A, Gam, K, np.zeros(4), cmp.H, np.repeat(w[:, None, :], 3, axis=1),
                                    np.zeros((N, 1)))
    assert np.max(np.abs(X[:, :2])) <= STUCK
    assert np.allclose(S[1:, 0], u / plant.coulomb)  # the friction torque balances u exactly
    Xn, sn = cmp.simulate_neso(plant, 55.0, np.zeros(N), u=u)
    assert np.max(np.abs(Xn[:, :2])) <= STUCK
    assert np.allclose(sn[1:], u / plant.coulomb)


def test_friction_above_breakaway_follows_the_closed_form():
    """u > F_c from rest: ω(t) = b (u − F_c)(1 − e^{−a t})/a exactly (both integrators)."""
    plant = cmp.PLANTS["friction"]
    run = cmp.open_loop_run("HGO", 100.0, plant, None)
    t = run["t"]
    exact = plant.b * (cmp.U_STEP - plant.coulomb) * -np.expm1(-plant.a * t) / plant.a
    assert np.max(np.abs(run["x"][:, 1] - exact)) <= CLOSED_FORM_EXACT * np.max(exact)
    neso = cmp.open_loop_run("NESO", 55.0, plant, None)
    assert np.max(np.abs(neso["x"][:, 1] - exact)) <= CLOSED_FORM_RK4 * np.max(exact)


# ------------------------------------------------------------------ the equal-noise rule
def test_equal_noise_rule_is_met(result):
    tune = result.data["tuning"]
    print("bandwidths:", tune["bandwidth"], "velocity noise RMS:", tune["vel_rms"])
    for o in cmp.OBSERVERS:
        assert abs(tune["vel_rms"][o] / tune["target"] - 1) <= cmp.EQUAL_NOISE_RTOL, o


def test_hgo_noise_rms_matches_its_stationary_covariance(result):
    """Independent check of the noise handling: the HGO error driven by held white noise is a linear
    system; its stationary variance (discrete Lyapunov equation, sampled at the grid) must match the
    simulated RMS to within the statistical error of a 1 s record."""
    import scipy.linalg

    obs = cmp.hgo()
    Ts, h, sd = cmp.NOISE_TS, cmp.H, cmp.NOISE_STD

    def zoh(T):
        n = obs.F.shape[0]
        big = scipy.linalg.expm(np.block([[obs.F * T, obs.Gy[:, None] * T], [np.zeros((1, n + 1))]]))
        return big[:n, :n], big[:n, n:]

    PhiT, GT = zoh(Ts)
    P = scipy.linalg.solve_discrete_lyapunov(PhiT, sd ** 2 * GT @ GT.T)
    var = [P]
    for j in range(1, cmp.STEPS_PER_SAMPLE):
        Ph, Gh = zoh(j * h)
        var.append(Ph @ P @ Ph.T + sd ** 2 * Gh @ Gh.T)
    predicted = math.sqrt(np.mean([V[1, 1] for V in var]))
    measured = result.data["tuning"]["target"]
    print(f"HGO velocity noise RMS: predicted {predicted:.5g}, simulated {measured:.5g}")
    assert abs(measured / predicted - 1) <= NOISE_STAT


def test_tuning_refuses_an_unreachable_target():
    with pytest.raises(ValueError, match="not reached"):
        cmp.tune_equal_noise("SMO", 1e3, _noise())


# ------------------------------------------------------------------ verdicts
def test_every_claim_has_a_verdict_and_is_labelled_as_substitute(result, verdicts):
    ids = {c.id for c in claims.load(cmp.CHAPTER)}
    assert ids == set(verdicts) and all(i.startswith(cmp.CHAPTER + ".") for i in ids)
    known = {a.id for a in result.assumptions}
    tally = {}
    for v in verdicts.values():
        assert v.verdict in claims.VERDICTS + claims.UNCOUNTED
        assert v.note and "substitute data" in v.note, v.id
        assert set(v.depends_on) <= known, v.id
        tally[v.verdict] = tally.get(v.verdict, 0) + 1
    print("verdicts:", tally)
    # the two conclusions test the same ratios against exclusive ranges
    assert not (verdicts[f"{cmp.CHAPTER}.concl_slightly_stronger"].verdict == claims.REPRODUCED
                and verdicts[f"{cmp.CHAPTER}.ol_friction_much_more_robust"].verdict == claims.REPRODUCED)


def test_verdicts_do_not_depend_on_the_step(result, verdicts):
    """Half the integration step (four steps per noise sample): every verdict stays the same."""
    fine = {v.id: v for v in claims.evaluate(cmp.CHAPTER, cmp.run(steps=4).recomputed)}
    changed = {k: (verdicts[k].recomputed, fine[k].recomputed) for k in fine if fine[k].verdict != verdicts[k].verdict}
    assert not changed


def _metrics(hgo, smo, neso, leso=None):
    """Synthetic open-loop metrics: each observer's (pos, vel) RMS errors, the same in every condition."""
    m = {}
    for cond in (*cmp.OPEN_CONDITIONS, "aggregate"):
        for o, (p, v) in zip(cmp.OBSERVERS, (hgo, smo, neso, leso or neso)):
            m[(cond, o)] = dict(pos=p, vel=v, pos_ss=p, vel_ss=v, pos_unexplained=0.0, vel_unexplained=0.0,
                                t_settle=0.0)
    return m


def test_claim_logic_follows_the_thresholds():
    tune = dict(target=1.0, pos_rms={o: 1.0 for o in cmp.OBSERVERS}, vel_rms={o: 1.0 for o in cmp.OBSERVERS})
    P = cmp.CHAPTER + "."
    much = cmp.open_claims(_metrics((3, 3), (1, 1), (1, 1)), tune)
    assert much[P + "ol_friction_much_more_robust"].value and much[P + "concl_much_better"].value
    assert not much[P + "concl_slightly_stronger"].value
    slight = cmp.open_claims(_metrics((1.5, 1.5), (1, 1), (1, 1)), tune)
    assert slight[P + "concl_slightly_stronger"].value and not slight[P + "ol_friction_much_more_robust"].value
    # "very closely followed": SMO within 25 % of the best (NESO), both states
    close = cmp.open_claims(_metrics((2, 2), (1.2, 1.2), (1, 1)), tune)
    far = cmp.open_claims(_metrics((2, 2), (1.3, 1.2), (1, 1)), tune)
    assert close[P + "ol_inertia_neso_best"].value and not far[P + "ol_inertia_neso_best"].value
    cm = {(c, o): dict(rms=r) for c, (s, n) in {"nominal": (1, 1.4), "friction": (1.6, 1), "sinusoid": (1.4, 1)}.items()
          for o, r in (("SMO", s), ("NESO", n))}
    cl = cmp.closed_claims(cm)
    assert cl[P + "cl_nominal_similar"].value and cl[P + "cl_friction_neso_robust"].value
    assert not cl[P + "cl_disturbance_neso_robust"].value


# ------------------------------------------------------------------ signals and helpers
def test_profile_and_fal():
    t = np.linspace(0, cmp.T_CLOSED, 40001)
    r, rd, rdd = cmp.trapezoid(t)
    assert r[0] == 0 and r[-1] == pytest.approx(cmp.PROFILE["distance"])
    assert np.max(np.abs(np.gradient(r, t) - rd)) < 1e-3 and np.max(np.abs(rd)) == pytest.approx(cmp.PROFILE["speed"])
    assert np.max(np.abs(np.diff(rd))) < 1e-2  # velocity continuous
    d = cmp.FAL_DELTA
    for alpha in cmp.FAL_ALPHAS:
        assert cmp.fal(d, alpha, d) == pytest.approx(cmp.fal(d * (1 + 1e-12), alpha, d))
        assert cmp.fal(-3 * d, alpha, d) == -cmp.fal(3 * d, alpha, d)
    # inside the linear segment the NESO gains are the LESO's
    b = cmp.neso_gains(50.0)
    assert b[1] * cmp.fal(d / 2, 0.5, d) == pytest.approx(3 * 50.0 ** 2 * d / 2)
    assert b[2] * cmp.fal(d / 2, 0.25, d) == pytest.approx(50.0 ** 3 * d / 2)


# ------------------------------------------------------------------ figures and text
def test_figures_are_written_deterministically(result, tmp_path):
    import importlib

    from replication.figures import style

    for spec in result.figures:
        importlib.import_module(f"replication.figures.{spec.name}").make(result, tmp_path, spec.name)
        assert style.pdf_path(tmp_path, spec.name).stat().st_size > 0
        assert style.svg_path(tmp_path, spec.name).stat().st_size > 0
        assert "substitute data" in spec.caption
    first = style.svg_path(tmp_path, "fig2_7").read_bytes()
    importlib.import_module("replication.figures.fig2_7").make(result, tmp_path, "fig2_7")
    assert style.svg_path(tmp_path, "fig2_7").read_bytes() == first


def test_no_machine_paths_in_the_text(result, verdicts):
    text = " ".join([*result.findings, *(f.caption for f in result.figures),
                     *(a.text + a.why for a in result.assumptions),
                     *(v.note or "" for v in verdicts.values()), *(v.recomputed for v in verdicts.values())])
    assert "/work" not in text and "/tmp" not in text and "/home" not in text
