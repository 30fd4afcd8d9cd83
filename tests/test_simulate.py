"""Sliding-mode integrator (exactness on the surface, reaching times, explicit reference)
and the method-of-steps neutral integrator (exponential solutions, jump propagation)."""
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from replication.errors import InvalidSystem
from replication.simulate.neutral_dde import difference_operator_radius, simulate_neutral
from replication.simulate.sliding import simulate_sliding, solve_sign_inclusion

N34 = np.array([[0.0, 0.0], [4.5, -4.0]])  # §3.4 error dynamics
GAM = np.array([[-0.3], [0.0]])
K1 = np.array([[1.0, 0.0]])


def explicit_reference(A, Gam, K, x0, t_end, h):
    """Forward Euler with np.sign, the naive scheme (chatters in a band O(h))."""
    x = np.array(x0, dtype=float)
    xs = [x.copy()]
    for _ in range(int(round(t_end / h))):
        x = x + h * (A @ x + Gam @ np.sign(K @ x))
        xs.append(x.copy())
    return np.array(xs)


@given(st.floats(0.05, 2.0), st.floats(-2.0, 2.0), st.sampled_from([1e-3, 1e-2, 0.1]))
def test_reaching_time_exact_and_no_chattering_on_3_4(ey0, e10, h):
    r = simulate_sliding(N34, GAM, K1, [ey0, e10], ey0 / 0.3 + 3.0, h)
    ts = r.reaching_times[0]
    assert abs(ts - ey0 / 0.3) <= 1e-12 * max(1, ts)  # e_y' = -0.3 sgn(e_y) exactly
    after = r.t > ts
    assert np.max(np.abs(r.s[after])) <= 1e-14  # stays on the surface
    # closed form of e_1 on the surface: e_1(ts) e^{-4 (t - ts)}, with e_1(ts) from the reaching phase
    a, b = 4.5, -4.0
    e1_ts = e10 * np.exp(b * ts) + a * (ey0 * (np.exp(b * ts) - 1) / b - 0.3 * (np.exp(b * ts) - 1 - b * ts) / b**2)
    i = np.argmin(np.abs(r.t - ts))
    assert r.x[i, 1] == pytest.approx(e1_ts, abs=1e-10)
    assert r.x[-1, 1] == pytest.approx(e1_ts * np.exp(b * (r.t[-1] - ts)), abs=1e-10)


def test_matches_explicit_reference_with_much_smaller_step():
    r = simulate_sliding(N34, GAM, K1, [1.0, 1.0], 5.0, 1e-2)
    h_ref = 1e-5
    ref = explicit_reference(N34, GAM, K1, [1.0, 1.0], 5.0, h_ref)
    idx = np.round(r.t / h_ref).astype(int)
    err = np.max(np.abs(r.x - ref[idx]))
    assert err < 5e-4  # Euler's own O(h_ref) error and chattering band
    # the reference chatters around e_y = 0, the implicit scheme does not
    tail = ref[int(4.0 / h_ref):, 0]
    assert np.max(np.abs(tail)) > 1e-7 and np.max(np.abs(r.s[r.t > 4.0])) <= 1e-14


def test_two_sliding_variables_with_coupling():
    A = np.array([[0.1, 0.2, 0.0], [-0.3, 0.0, 0.5], [1.0, 1.0, -2.0]])
    Gam = np.vstack([-np.eye(2), np.zeros((1, 2))])
    K = np.hstack([np.eye(2), np.zeros((2, 1))])
    r = simulate_sliding(A, Gam, K, [1.0, -0.5, 0.3], 5.0, 1e-2)
    assert all(np.isfinite(t) and t < 3 for t in r.reaching_times)
    t_last = max(r.reaching_times)
    assert np.max(np.abs(r.s[r.t > t_last])) <= 1e-13
    # equivalent control on the surface: σ = −Γ1⁻¹ (A x)_y = (A x)_y  (componentwise, |σ| ≤ 1)
    late = r.t > t_last + 0.1
    assert np.allclose(r.sigma[late], (r.x[late] @ A.T)[:, :2], atol=1e-2)


def test_with_exogenous_input_against_fine_reference():
    """x' = sin t − 0.5 sgn(x): reaches 0 and slides (|sin t| < 0.5 is not needed on average, but at
    the reaching time the input is below the gain); compare with RK-like fine explicit reference."""
    A = np.zeros((1, 1))
    Gam = np.array([[-0.5]])
    K = np.eye(1)
    w = lambda t: np.array([0.3 * np.sin(t)])
    r = simulate_sliding(A, Gam, K, [1.0], 6.0, 1e-2, w=w)
    # exact reaching: 1 + 0.3 (1 − cos t) − 0.5 t = 0
    from scipy.optimize import brentq
    ts = brentq(lambda t: 1 + 0.3 * (1 - np.cos(t)) - 0.5 * t, 0.1, 6)
    assert abs(r.reaching_times[0] - ts) < 1e-9
    assert np.max(np.abs(r.x[r.t > ts + 1e-9])) < 1e-12


def test_sign_inclusion_solver():
    assert solve_sign_inclusion(np.array([0.1]), np.array([[-0.5]]))[0] == pytest.approx(0.2)
    assert solve_sign_inclusion(np.array([2.0]), np.array([[-0.5]]))[0] == 1.0
    B = np.array([[-1.0, 0.2], [0.1, -1.0]])
    a = np.array([0.3, -2.0])
    sig = solve_sign_inclusion(a, B)
    s = a + B @ sig
    assert abs(s[0]) < 1e-12 and sig[1] == -1.0 and s[1] < 0


# --------------------------------------------------------------- neutral DDE
@settings(max_examples=12)  # each example integrates up to 17 delay intervals
@given(st.floats(-1.5, -0.1), st.floats(0.3, 2.0), st.floats(-0.5, 0.5), st.floats(-0.6, 0.6))
def test_exponential_solution_of_a_neutral_equation(lam, tau, b, c):
    """x = e^{λt} solves x' = a x + b x(t−τ) + c x'(t−τ) when a = λ − (b + cλ) e^{−λτ}."""
    a = lam - (b + c * lam) * np.exp(-lam * tau)
    # an unstable x' = a x part amplifies rounding by e^{a t}; keep the problem well conditioned
    assume(a <= 1.0)
    sol = simulate_neutral([[1]], [[a]], [[b]], [[c]], [[0]], lambda t: [0.0], lambda t: [np.exp(lam * t)],
                           lambda t: [lam * np.exp(lam * t)], tau, 5.0)
    ts = np.linspace(0, 5, 41)
    amp = np.exp(max(a, 0.0) * 5.0)  # rounding is amplified by the ODE's own growth over the horizon
    assert max(abs(sol.x(t)[0] - np.exp(lam * t)) for t in ts) < 1e-10 * amp
    assert max(abs(sol.dx(t)[0] - lam * np.exp(lam * t)) for t in ts) < 1e-9 * amp


def test_derivative_jumps_propagate_with_F_on_the_3_4_plant():
    """x'(0+) ≠ φ'(0−) = 0; a neutral system carries the jump J_k = F̃ J_{k−1} to every kτ."""
    A = np.array([[-2, 3], [0.5, -4]])
    Ad = np.array([[1, -0.5], [0, 0]])
    F = np.array([[2.0, 1.0], [0, 0]])
    phi = np.array([1.0, 0.5])
    sol = simulate_neutral(np.eye(2), A, Ad, F, np.zeros((2, 1)), lambda t: [0.0], lambda t: phi,
                           lambda t: np.zeros(2), 1.0, 4.0)
    J = sol.dx(0.0) - 0.0
    for k in (1, 2, 3):
        J = F @ J
        assert np.allclose(sol.dx(float(k)) - sol.dx_left(float(k)), J, atol=1e-7)
    assert difference_operator_radius(np.eye(2), F) == pytest.approx(2.0)


def test_neutral_integrator_rejects_singular_E_and_bad_delay():
    with pytest.raises(InvalidSystem, match="E invertible"):
        simulate_neutral(np.zeros((1, 1)), [[1]], [[0]], [[0]], [[0]], lambda t: [0], lambda t: [1], lambda t: [0],
                         1, 1)
    with pytest.raises(InvalidSystem, match="delay"):
        simulate_neutral([[1]], [[1]], [[0]], [[0]], [[0]], lambda t: [0], lambda t: [1], lambda t: [0], 0.0, 1)
