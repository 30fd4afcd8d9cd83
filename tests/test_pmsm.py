"""The PMSM drive of §4.4: parameters against the printed matrices, the printed observer against
Theorem 1, the closed-loop model (Jacobian, IMC current loop, exact error dynamics with a
consistent observer), the instability of decoupling with ω̂, the load step, the metrics."""
import numpy as np
import pytest

from replication.simulate import pmsm
from replication.simulate.pmsm import (
    NOMINAL,
    PRINTED_OBSERVER,
    T_BASE_S,
    TABLE_4_3,
    DriveModel,
    DriveSetup,
    controller_gains,
    linear_model,
    observer_residuals,
)
from replication.tolerances import SLIDING_ZERO

#: Printed 4-decimal entries: half a unit of the last digit.
PRINTED_HALF_UNIT = 5e-5
#: A consistent design satisfies (4.17)–(4.19) to rounding (entries up to ~300).
DESIGN_RESIDUAL = 1e-10
#: With the consistent observer and the true speed in the decoupling the plant is exactly
#: (4.56) (i_d ≡ 0 removes the reluctance term), so the closed-loop estimation error obeys
#: (4.21) exactly: the two integrations agree to their tolerances (rtol 1e-10 here).
ERROR_DYNAMICS_AGREEMENT = 1e-9
#: Default scenario tolerance vs a run at rtol 1e-11 on the nonlinear loop (ω̂ decoupling):
#: the adaptive runs' global error is ~100× their per-step rtol (1e-7) on the O(1e-2) speed.
DEFAULT_TOL_SPEED_ERROR = 1e-7
#: RK4 with np.sign at h = 1e-3 pu chatters on e_y = 0 with amplitude ~h Γ1 = 1e-7 and is
#: first-order accurate across the switching; 1e-5 pu of speed is a hundred times that.
EXPLICIT_SPEED_AGREEMENT = 1e-5

C = np.array([[1.0, 0, 0], [0, 1.0, 0]])


def design_oracle(p, n_d=1e-4, n_q=1e-4, pole=-0.15):
    """§4.3's algorithm (4.29)–(4.44) with Z1 = 0 and the minimum-norm Z2, written out here as an
    independent test oracle (the package's design lives in the observers module)."""
    m = linear_model(p, n_d, n_q)
    A, B, D, L = m["A"], m["B"], m["D"], m["L"]
    L1, L2 = L[:1], L[1:]
    Lp = np.linalg.pinv(L)
    M1, M2 = Lp[:, :1], Lp[:, 1:]
    Q = np.eye(3) - Lp @ L
    Ab, Cb = A @ Q, C @ Q
    S = np.block([[C @ Ab, C @ D], [Cb, np.zeros((2, 1))]])
    Sp = np.linalg.pinv(S)
    R = np.eye(4) - S @ Sp
    X1, X2 = np.vstack([C @ A @ M1, C @ M1]), np.vstack([C @ A @ M2, C @ M2])
    Psi1, Psi2 = np.hstack([L1 @ Ab, L1 @ D]), np.hstack([L2 @ Ab, L2 @ D])
    F11, F12 = L1 @ A @ M1 - Psi1 @ Sp @ X1, L1 @ A @ M2 - Psi1 @ Sp @ X2
    F21, F22 = L2 @ A @ M1 - Psi2 @ Sp @ X1, L2 @ A @ M2 - Psi2 @ Sp @ X2
    G1, G2 = R @ X1, R @ X2
    Z2 = (F22 - pole) @ np.linalg.pinv(G2)
    N = np.block([[F11, F12], [F21 - Z2 @ G1, F22 - Z2 @ G2]])
    EK = np.vstack([Psi1 @ Sp, Psi2 @ Sp + Z2 @ R])
    E, Kk = EK[:, :2], EK[:, 2:]
    P = L - E @ C
    return {"N": N, "E": E, "J": Kk + N @ E, "H": P @ B, "G": np.array([[0.0, 1.0]]),
            "K_surface": np.array([[1.0, 0.0]]), "Gamma1": 1e-4}


ORACLE = design_oracle(NOMINAL)


# ------------------------------------------------------------------ data and printed matrices

def test_nominal_parameters_reproduce_printed_A_B_D_but_table_4_3_does_not():
    A = np.array([[-0.1121, 0, 0], [0, -0.1057, -2.8571], [0, 0.0412, -0.0011]])
    B = np.array([[3.0303, 0], [0, 2.8571], [0, 0]])
    m = linear_model(NOMINAL)
    assert np.max(np.abs(m["A"] - A)) <= PRINTED_HALF_UNIT
    assert np.max(np.abs(m["B"] - B)) <= PRINTED_HALF_UNIT
    assert abs(m["D"][2, 0] - (-0.0091)) <= PRINTED_HALF_UNIT
    t = linear_model(TABLE_4_3)  # L_d = 0.033, L_q = 0.035 as Table 4.3 prints them
    assert t["A"][0, 0] == pytest.approx(-1.1212, abs=1e-4) and t["B"][0, 0] == pytest.approx(30.303, abs=1e-3)
    # Tables 4.1/4.2: 1.6 mH per phase, ω_base = 942 rad/s, Z_base = 103 V / 23.1 A
    assert 0.5 * 3.2e-3 * 942 / (103 / 23.1) == pytest.approx(0.338, abs=1e-3)


def test_printed_observer_violates_theorem1():
    """Printed P = L − E C, but (4.17) and (4.18) fail by far more than rounding, and (4.19) holds
    only for D3 = −0.01 (E2 sums to −100), not for the printed −0.0091 = −1/J_m."""
    res = observer_residuals(PRINTED_OBSERVER, NOMINAL)
    P_printed = np.array([[-0.4969, 0.4969, 0], [99.9811, 0.0189, 1.0]])
    assert np.max(np.abs(res["P"] - P_printed)) <= PRINTED_HALF_UNIT
    r17, r18 = res["(4.17)"], res["(4.18)"]
    print("(4.17)", r17, "(4.18)", r18, "(4.19)", res["(4.19)"].ravel())
    assert r17[0, 2] == pytest.approx(2.4912, abs=1e-3) and np.max(np.abs(r17)) > 1
    assert r18[1, 0] == pytest.approx(-33.664, abs=1e-2)
    assert res["(4.19)"][1, 0] == pytest.approx(8.5e-4, abs=1e-4)  # with D3 = −1/109.3
    r_printed_D = observer_residuals(PRINTED_OBSERVER, NOMINAL, D=[[1e-4], [1e-4], [-0.0091]])["(4.19)"]
    assert r_printed_D[1, 0] == pytest.approx(9.0e-4, abs=1e-8)
    assert np.max(np.abs(observer_residuals(PRINTED_OBSERVER, NOMINAL, D=[[1e-4], [1e-4], [-0.01]])["(4.19)"])) < 1e-12


def test_printed_H_is_P_B_of_the_perturbed_model():
    """H = P B holds with the printed P for L_d = 0.9·0.33, L_q = 1.1·0.35 (the −10 %/+10 % model
    of Fig. 4.7), not for the nominal one; the ω-column of (4.17) needs A[1,2] = N12/P[0,1] ≈ −7.87
    (printed A: −2.8571)."""
    P = observer_residuals(PRINTED_OBSERVER, NOMINAL)["P"]
    B_pert = linear_model(NOMINAL.scaled(Ld=0.9, Lq=1.1))["B"]
    rel = np.abs(P @ B_pert - PRINTED_OBSERVER["H"]) / np.abs(PRINTED_OBSERVER["H"])
    assert np.max(rel) < 2e-4
    assert np.max(np.abs(P @ linear_model(NOMINAL)["B"] - PRINTED_OBSERVER["H"]) / np.abs(PRINTED_OBSERVER["H"])) > 0.09
    assert PRINTED_OBSERVER["N"][0, 1] / P[0, 1] == pytest.approx(-7.8706, abs=1e-3)


def test_oracle_design_is_consistent_and_has_the_printed_structure():
    res = observer_residuals(ORACLE, NOMINAL)
    for key in ("(4.17)", "(4.18)", "(4.19)"):
        assert np.max(np.abs(res[key])) <= DESIGN_RESIDUAL, key
    assert ORACLE["N"][1, 1] == pytest.approx(-0.15)
    # E1 agrees with the printed one; E2 ∝ D3/n: sum E2 = D3/n_q = −91.5 (printed: −100)
    assert np.max(np.abs(ORACLE["E"][0] - PRINTED_OBSERVER["E"][0])) <= PRINTED_HALF_UNIT
    assert ORACLE["E"][1].sum() == pytest.approx(-1 / 109.3 / 1e-4, rel=1e-9)


# ------------------------------------------------------------------ the closed-loop model

@pytest.mark.parametrize("dec", ["estimate", "true"])
@pytest.mark.parametrize("obs", [PRINTED_OBSERVER, ORACLE], ids=["printed", "oracle"])
def test_jacobian_matches_finite_differences(dec, obs):
    m = DriveModel(DriveSetup(obs, plant=TABLE_4_3, decouple_with=dec))  # L_q ≠ L_d: reluctance term on
    rng = np.random.default_rng(7)
    for _ in range(3):
        x = rng.standard_normal(8)
        J = m.jac(0.0, x)
        Jfd = np.array([(m.rhs(0.0, x + 1e-6 * e) - m.rhs(0.0, x - 1e-6 * e)) / 2e-6 for e in np.eye(8)]).T
        assert np.max(np.abs(J - Jfd)) <= 1e-8 * np.max(np.abs(J))


def test_imc_gains():
    g = controller_gains(NOMINAL)
    assert (g.kp_d, g.ki_d, g.kp_q, g.ki_q) == pytest.approx((0.66, 0.074, 0.70, 0.074))
    assert (g.kp_s, g.ki_s) == pytest.approx((0.02 * 109.3 / 4.5, 0.02 * 0.1256 / 4.5))
    g2 = controller_gains(NOMINAL, speed_rule="pi_2alpha")
    assert (g2.kp_s, g2.ki_s) == pytest.approx((0.04 * 109.3 / 4.5, 0.02 ** 2 * 109.3 / 4.5))
    with pytest.raises(ValueError, match="speed_rule"):
        controller_gains(NOMINAL, speed_rule="fast")


def test_current_loop_is_first_order_with_locked_rotor():
    """IMC cancels the RL pole: with ω held at 0 (huge inertia) and ω̂ = ω = 0 the speed PI gives the
    ramp i_q,ref = K_p,s + K_i,s t, and i_q = α/(s + α) i_q,ref exactly:
    i_q(t) = K_p,s (1 − e^{−αt}) + K_i,s (t − (1 − e^{−αt})/α)."""
    plant = NOMINAL.__class__(Jm=1e12)
    g = controller_gains(NOMINAL)
    setup = DriveSetup(design_oracle(plant), plant=plant, gains=g, decouple_with="true")
    run = pmsm.simulate_drive(setup, 0.01)
    assert np.max(np.abs(run["omega"])) < 1e-9
    t, a = run.t_pu, g.alpha
    iq = g.kp_s * (1 - np.exp(-a * t)) + g.ki_s * (t - (1 - np.exp(-a * t)) / a)
    assert np.max(np.abs(run["i_q"] - iq)) <= 1e-9
    t_rise = pmsm.rise_time(run.t_s, run["i_q"], run["iq_ref"][0])
    print("rise time", t_rise, "ideal", np.log(9) / a * T_BASE_S)
    assert t_rise == pytest.approx(np.log(9) / a * T_BASE_S, rel=5e-3)  # the ramp shortens it slightly


def test_closed_loop_error_is_exactly_4_21_with_consistent_observer():
    """At standstill with the true speed in the decoupling, e = z − ẑ obeys (4.21) exactly: the
    nonlinear integrator on the 8-state loop and the linear one on (4.21) agree, including the
    first arrival (a crossing) and the later start of sliding."""
    run = pmsm.convergence_fig4_2(ORACLE, t_end_s=0.06, decouple_with="true", rtol=1e-10, atol=1e-13)
    t_lin, lin = pmsm.error_dynamics_fig4_2(ORACLE, t_end_s=0.06, h_s=1e-5)
    lin_onset = t_lin[np.argmax(np.abs(lin.sigma[:, 0]) < 1 - 1e-12)]
    print("arrival", run.reaching_time_s, lin.reaching_times[0] * T_BASE_S, "sliding", run.sliding_onset_s, lin_onset)
    assert run.reaching_time_s == pytest.approx(lin.reaching_times[0] * T_BASE_S, abs=1e-12)
    assert run.sliding_onset_s < run.reaching_time_s + 0.05 and run.reaching_time_s < 1e-3  # crossing first
    assert abs(pmsm.sustained_sliding_from(run) - lin_onset) <= 1e-5  # lin's onset is on its 10-µs grid
    e1_lin = np.interp(run.t_s, t_lin, lin.x[:, 1])
    assert np.max(np.abs(run["e_1"] - e1_lin)) <= ERROR_DYNAMICS_AGREEMENT + 1e-5 * 0.01  # + interpolation
    slide = run.t_s > pmsm.sustained_sliding_from(run)
    assert np.max(np.abs(run["e_y"][slide])) <= SLIDING_ZERO


def test_reaching_condition_check_for_printed_gains():
    c = pmsm.reaching_condition_check(PRINTED_OBSERVER["N"], 1e-4, 0.005, 0.0055)
    assert c["dey0"] == pytest.approx(-0.043 * 0.005 - 3.9109 * 0.0055 - 1e-4, abs=1e-15)
    assert c["holds_initially"] and not c["holds_by_switching_alone"]
    assert c["e1_bound_for_sliding"] == pytest.approx(1e-4 / 3.9109)
    assert not c["sliding_possible_at_e10"] and c["decay_factor_needed"] == pytest.approx(215.1, abs=0.1)


# ------------------------------------------------------------------ findings of the closed loop

@pytest.mark.parametrize("obs", [PRINTED_OBSERVER, ORACLE], ids=["printed", "oracle"])
def test_decoupling_with_estimated_speed_diverges(obs):
    """ė_1 ⊃ P[1,0] (L_q/L_d) i_q e_1 with P[1,0] = −E[1,0] ≈ 91–100: unstable for i_q > 0."""
    run = pmsm.speed_step_fig4_3(obs, t_end_s=0.02, initial_errors=(0.0, 1e-6))
    print("diverged at", run.diverged_at_s)
    assert run.diverged_at_s < 0.005


def test_true_speed_decoupling_with_consistent_observer_keeps_e_zero():
    run = pmsm.speed_step_fig4_3(ORACLE, t_end_s=0.5, decouple_with="true")
    assert np.isnan(run.diverged_at_s) and run.sliding_onset_s == 0.0
    assert np.max(np.abs(run["e_y"])) <= SLIDING_ZERO and np.max(np.abs(run["e_1"])) <= 1e-11
    m = pmsm.speed_step_metrics(run)
    print(m)
    assert 0.1 < m["speed_rise_s"] < 0.3 and m["sliding_fraction"] == 1.0


def test_printed_observer_biases_speed_threefold():
    """With the printed (inconsistent) matrices the loop regulates ω̂ to 1 pu while ω runs near 3 pu."""
    run = pmsm.speed_step_fig4_3(PRINTED_OBSERVER, t_end_s=1.0, decouple_with="true")
    ratio = run["omega"][-1] / run["omega_hat"][-1]
    print("omega", run["omega"][-1], "omega_hat", run["omega_hat"][-1])
    assert 2.5 < ratio < 3.5


def test_load_step_moves_the_estimation_error_unless_the_plant_has_the_design_D():
    kw = dict(t_load_s=0.2, t_end_s=0.4, decouple_with="true")
    leak = pmsm.load_step_fig4_5(ORACLE, load_leak=(1e-4, 1e-4), **kw)
    phys = pmsm.load_step_fig4_5(ORACLE, **kw)
    ml, mp = pmsm.load_step_metrics(leak, 0.2, 0.1), pmsm.load_step_metrics(phys, 0.2, 0.1)
    print("as designed", ml, "physical", mp)
    assert ml["after"]["max_abs_e1"] <= 1e-8 and ml["after"]["sliding_fraction"] == 1.0
    assert mp["before"]["max_abs_ey"] <= SLIDING_ZERO
    assert mp["after"]["max_abs_ey"] > 1e-2 and mp["after"]["sliding_fraction"] < 0.1


def test_parameter_error_scenario_uses_the_perturbed_design_only_in_the_observer():
    calls = []

    def design(p):
        calls.append(p)
        return design_oracle(p)

    run = pmsm.parameter_errors_fig4_7(design, factors={"Rs": 1.1, "Ld": 0.9, "Lq": 1.1}, t_end_s=0.05,
                                       decouple_with="true")
    assert calls == [NOMINAL.scaled(Rs=1.1, Ld=0.9, Lq=1.1)] and run.setup.plant == NOMINAL
    assert np.max(np.abs(run["e_y"])) > 1e-4  # the model error drives e off the surface


# ------------------------------------------------------------------ integration accuracy

def test_default_tolerance_on_the_nonlinear_loop():
    """Estimated-speed decoupling at standstill (the nonlinear case that does not diverge)."""
    kw = dict(t_end_s=0.05)
    a = pmsm.convergence_fig4_2(PRINTED_OBSERVER, **kw)
    b = pmsm.convergence_fig4_2(PRINTED_OBSERVER, rtol=1e-11, atol=1e-13, **kw)
    g = pmsm.output_times(0.05 / T_BASE_S)
    d = np.max(np.abs(np.interp(g, a.t_pu, a["omega"]) - np.interp(g, b.t_pu, b["omega"])))
    print("max speed difference", d, "steps", a.integration.n_steps, b.integration.n_steps)
    assert d <= DEFAULT_TOL_SPEED_ERROR


def test_nonlinear_loop_against_fine_explicit_reference():
    """RK4 with np.sign and h = 1e-3 pu (500× below the output spacing) on the same right-hand side."""
    obs = PRINTED_OBSERVER
    setup = DriveSetup(obs, speed_ref=((0.0, 0.0),))
    model = DriveModel(setup)
    x = model.initial_state(0.005, 0.0055)
    T, h = 10.0, 1e-3
    G, K = model.Gamma[:, 0], model.K[0]
    F = lambda x: model.rhs(0.0, x) + G * np.sign(K @ x)
    xs = [x.copy()]
    for _ in range(int(round(T / h))):
        k1 = F(x); k2 = F(x + h / 2 * k1); k3 = F(x + h / 2 * k2); k4 = F(x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        xs.append(x.copy())
    ref = model.signals(np.arange(len(xs)) * h, np.array(xs))
    run = pmsm.convergence_fig4_2(obs, t_end_s=T * T_BASE_S, rtol=1e-10, atol=1e-13)
    tr = np.arange(len(xs)) * h
    for key in ("omega", "omega_hat", "e_1"):
        d = np.max(np.abs(run[key] - np.interp(run.t_pu, tr, ref[key])))
        print(key, d)
        assert d <= EXPLICIT_SPEED_AGREEMENT


# ------------------------------------------------------------------ metrics and input checking

def test_metrics_on_known_signals():
    t = np.linspace(0, 10, 100001)
    y = 1 - np.exp(-2 * t)
    assert pmsm.rise_time(t, y, 1.0) == pytest.approx(np.log(9) / 2, rel=1e-6)
    assert pmsm.overshoot(1 + 0.1 * np.sin(t), 1.0) == pytest.approx(10.0, rel=1e-6)
    assert pmsm.crossing_time(np.array([0.0, 1.0]), np.array([0.0, 2.0]), 0.5) == pytest.approx(0.25)
    assert np.isnan(pmsm.crossing_time(t, y, 2.0))


def test_rejects_bad_setups():
    with pytest.raises(ValueError, match="G must be"):
        DriveModel(DriveSetup({**PRINTED_OBSERVER, "G": np.array([[1.0, 0.0]])}))
    with pytest.raises(ValueError, match="decouple_with"):
        DriveModel(DriveSetup(PRINTED_OBSERVER, decouple_with="measured"))
    with pytest.raises(ValueError, match="increase"):
        DriveModel(DriveSetup(PRINTED_OBSERVER, speed_ref=((0.5, 1.0), (0.2, 0.0))))
