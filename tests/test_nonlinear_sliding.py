"""The nonlinear sliding-mode integrator: exact agreement with the linear integrator on linear
systems, third order on smooth nonlinear flows, agreement with an exact piecewise (Filippov)
reference and with a fine explicit reference on a nonlinear sliding case, and no chattering."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from replication.simulate.nonlinear_sliding import phi_functions, simulate_nonlinear_sliding
from replication.simulate.sliding import simulate_sliding
from replication.tolerances import SLIDING_ZERO

#: Both integrators propagate linear systems exactly (same formula, different evaluation of
#: e^{hA} and Φ(h)): they agree to rounding, a few ulps of O(1) states times the step count.
LINEAR_AGREEMENT = 1e-12
#: Reaching times on linear systems: both locate the root of the same smooth s(τ) by brentq
#: to ~1e-15; allow rounding of the propagators.
REACHING_AGREEMENT = 1e-11
#: Against the exact piecewise reference (DOP853 at rtol 1e-13 up to the event, closed form on
#: the surface) at rtol = 1e-10: the global error of the adaptive run is about rtol.
FILIPPOV_AGREEMENT = 1e-8
#: Against RK4 with np.sign at h_ref = 1e-4: the reference chatters in a band ~h_ref·|Γ| = 1e-4
#: about the surface and its tangential motion is first-order accurate there; 1e-3 is ten times
#: that band.
EXPLICIT_AGREEMENT = 1e-3

N34 = np.array([[0.0, 0.0], [4.5, -4.0]])  # §3.4 error dynamics
GAM34 = np.array([[-0.3], [0.0]])
K1 = np.array([[1.0, 0.0]])


def lin(A):
    return (lambda t, x: A @ x), (lambda t, x: A)


@pytest.mark.parametrize("x0,h", [([1.0, 1.0], 1e-2), ([1.0, 1.0], 0.1), ([-0.4, 2.0], 0.05), ([0.02, -1.0], 1e-3)])
def test_same_trajectory_as_linear_integrator_on_3_4(x0, h):
    f, jac = lin(N34)
    r = simulate_sliding(N34, GAM34, K1, x0, 4.0, h)
    q = simulate_nonlinear_sliding(f, GAM34, K1, x0, 4.0, jac=jac, h=h)
    assert r.t.shape == q.t.shape and np.max(np.abs(r.t - q.t)) <= 1e-12
    assert np.max(np.abs(r.x - q.x)) <= LINEAR_AGREEMENT
    assert abs(r.reaching_times[0] - q.reaching_times[0]) <= REACHING_AGREEMENT
    assert abs(q.reaching_times[0] - abs(x0[0]) / 0.3) <= REACHING_AGREEMENT  # e_y' = −0.3 sgn(e_y)
    assert q.sliding_onset[0] == pytest.approx(q.reaching_times[0], abs=1e-12)
    assert np.max(np.abs(q.s[q.t > q.reaching_times[0]]), initial=0) <= SLIDING_ZERO


def test_same_trajectory_two_coupled_surfaces():
    """σ_eq varies on the surface here: with σ held per step the scheme is sliding.py's, to
    rounding; with σ linear over the step (the default) it is closer to a much finer run."""
    A = np.array([[0.1, 0.2, 0.0], [-0.3, 0.0, 0.5], [1.0, 1.0, -2.0]])
    Gam = np.vstack([-np.eye(2), np.zeros((1, 2))])
    K = np.hstack([np.eye(2), np.zeros((2, 1))])
    f, jac = lin(A)
    x0 = [1.0, -0.5, 0.3]
    r = simulate_sliding(A, Gam, K, x0, 5.0, 1e-2)
    q = simulate_nonlinear_sliding(f, Gam, K, x0, 5.0, jac=jac, h=1e-2, sigma_model="constant")
    assert np.max(np.abs(r.x - q.x)) <= LINEAR_AGREEMENT
    assert np.max(np.abs(np.subtract(r.reaching_times, q.reaching_times))) <= REACHING_AGREEMENT
    assert np.max(np.abs(q.s[q.t > max(q.reaching_times)])) <= SLIDING_ZERO
    lin_ = simulate_nonlinear_sliding(f, Gam, K, x0, 5.0, jac=jac, h=1e-2)
    fine = simulate_sliding(A, Gam, K, x0, 5.0, 5e-4)  # second order: its own error ~ 4e-12
    err_const, err_lin = (np.max(np.abs(z.x[-1] - fine.x[-1])) for z in (q, lin_))
    print("end-state error vs h = 5e-4: sigma constant", err_const, "sigma linear", err_lin)
    assert err_lin < err_const / 10
    assert np.max(np.abs(lin_.s[lin_.t > max(lin_.reaching_times)])) <= SLIDING_ZERO


def test_adaptive_steps_exact_on_linear_system():
    """The error estimate of a linear flow is zero: few steps, same reaching time and end state."""
    f, jac = lin(N34)
    q = simulate_nonlinear_sliding(f, GAM34, K1, [1.0, 1.0], 6.0, jac=jac, rtol=1e-9)
    r = simulate_sliding(N34, GAM34, K1, [1.0, 1.0], 6.0, 1e-2)
    assert q.n_steps < 20
    assert abs(q.reaching_times[0] - 1 / 0.3) <= REACHING_AGREEMENT
    assert np.max(np.abs(q.x[-1] - r.x[-1])) <= LINEAR_AGREEMENT


def test_time_dependent_input_matches_linear_integrator():
    """x' = 0.3 sin t − 0.5 sgn(x): exact reaching time from 1 + 0.3 (1 − cos t) − 0.5 t = 0."""
    Gam, K = np.array([[-0.5]]), np.eye(1)
    w = lambda t: np.array([0.3 * np.sin(t)])
    ts = brentq(lambda t: 1 + 0.3 * (1 - np.cos(t)) - 0.5 * t, 0.1, 6)
    q = simulate_nonlinear_sliding(lambda t, x: w(t), Gam, K, [1.0], 6.0, jac=lambda t, x: np.zeros((1, 1)),
                                   time_dependent=True, dfdt=lambda t, x: np.array([0.3 * np.cos(t)]), rtol=1e-10,
                                   atol=1e-12)
    r = simulate_sliding(np.zeros((1, 1)), Gam, K, [1.0], 6.0, 1e-2, w=w)
    assert abs(q.reaching_times[0] - ts) <= 1e-9 and abs(r.reaching_times[0] - ts) <= 1e-9
    assert np.max(np.abs(q.x[q.t > ts + 1e-9])) <= SLIDING_ZERO


def test_breakpoint_step_input():
    """x' = u(t) − σ with u = 0.5 before the breakpoint t = 1 and −0.8 after, x(0) = 1: slope −0.5
    to x(1) = 0.5, then −1.8, arrival at 1 + 0.5/1.8, then sliding with σ_eq = u = −0.8."""
    f = lambda t, x: np.array([0.5 if t < 1.0 else -0.8])
    q = simulate_nonlinear_sliding(f, np.array([[-1.0]]), np.eye(1), [1.0], 3.0, jac=lambda t, x: np.zeros((1, 1)),
                                   breakpoints=[1.0])
    assert np.any(np.isclose(q.t, 1.0, atol=0, rtol=1e-15))
    assert q.reaching_times[0] == pytest.approx(1 + 0.5 / 1.8, abs=1e-12)
    assert np.max(np.abs(q.x[q.t > q.reaching_times[0]])) <= SLIDING_ZERO
    assert np.allclose(q.sigma[q.t > q.reaching_times[0] + 1e-9], -0.8)  # equivalent control: σ = u


# ------------------------------------------------------------------ nonlinear cases

def f_nl(t, x):
    return np.array([x[1] - 0.2 * x[0] * x[1], -np.sin(x[0]) - 0.3 * x[1] - 0.4 * x[1] ** 2])


def jac_nl(t, x):
    return np.array([[-0.2 * x[1], 1 - 0.2 * x[0]], [-np.cos(x[0]), -0.3 - 0.8 * x[1]]])


GAM_NL = np.array([[-1.0], [0.0]])


def test_third_order_on_smooth_nonlinear_flow():
    """Off the surface (s = x1 + 100 > 0, σ = 1): halving h divides the error by ≈ 8."""
    c = lambda t: np.array([100.0])
    x0, T = [0.5, 0.3], 4.0
    ref = solve_ivp(lambda t, x: f_nl(t, x) + GAM_NL[:, 0], (0, T), x0, method="DOP853", rtol=1e-13,
                    atol=1e-14).y[:, -1]
    errs = [np.max(np.abs(simulate_nonlinear_sliding(f_nl, GAM_NL, K1, x0, T, jac=jac_nl, c=c, h=h).x[-1] - ref))
            for h in (0.1, 0.05, 0.025)]
    ratios = [errs[0] / errs[1], errs[1] / errs[2]]
    print("errors", errs, "ratios", ratios)
    assert all(6.0 < q < 10.0 for q in ratios)
    # the finite-difference Jacobian gives the same result to its own accuracy
    fd = simulate_nonlinear_sliding(f_nl, GAM_NL, K1, x0, T, c=c, h=0.05)
    assert np.max(np.abs(fd.x[-1] - ref)) <= 2 * errs[1]


def filippov_reference(x0, T):
    """Reaching phase by DOP853 up to x1 = 0 (σ = sign x1(0)); on the surface x2' = −0.3 x2 − 0.4 x2²
    in closed form (σ_eq = x2, |x2| < 1 keeps sliding)."""
    sig = np.sign(x0[0])
    ev = lambda t, x: x[0]
    ev.terminal = True
    sol = solve_ivp(lambda t, x: f_nl(t, x) + GAM_NL[:, 0] * sig, (0, T), x0, method="DOP853", rtol=1e-13,
                    atol=1e-15, events=ev)
    ts, x2s = sol.t_events[0][0], sol.y_events[0][0][1]
    a, b = 0.3, 0.4

    def x2(t):
        e = np.exp(-a * (t - ts))
        return a * x2s * e / (a + b * x2s * (1 - e))
    return ts, x2


@pytest.mark.parametrize("x0", [[0.5, 0.3], [-0.8, 0.6], [0.3, -0.5], [-1.2, 0.2]])
def test_nonlinear_sliding_matches_filippov_reference(x0):
    T = 8.0
    ts, x2 = filippov_reference(x0, T)
    assert -0.7 < x2(ts) < 1.0  # sliding exists at arrival (|σ_eq| = |x2| < 1) and x2 stays bounded
    q = simulate_nonlinear_sliding(f_nl, GAM_NL, K1, x0, T, jac=jac_nl, rtol=1e-10, atol=1e-12)
    print("reaching", ts, q.reaching_times[0], "steps", q.n_steps, "rhs", q.n_rhs, "events", q.n_events)
    assert abs(q.reaching_times[0] - ts) <= FILIPPOV_AGREEMENT
    after = q.t > ts + 1e-6
    assert np.max(np.abs(q.x[after, 1] - x2(q.t[after]))) <= FILIPPOV_AGREEMENT
    assert np.max(np.abs(q.s[q.t > q.reaching_times[0]])) <= SLIDING_ZERO  # no chattering
    # σ of a step is the equivalent control σ_eq = x2 averaged over it: compare with the step's mean x2
    i = np.flatnonzero(after)
    i = i[i > 0]
    assert np.max(np.abs(q.sigma[i, 0] - 0.5 * (q.x[i, 1] + q.x[i - 1, 1]))) <= 1e-6


def rk4_sign(f, Gam, K, x0, T, h):
    x = np.array(x0, dtype=float)
    out = [x.copy()]
    F = lambda x: f(0.0, x) + Gam @ np.sign(K @ x)
    for _ in range(int(round(T / h))):
        k1 = F(x)
        k2 = F(x + h / 2 * k1)
        k3 = F(x + h / 2 * k2)
        k4 = F(x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(x.copy())
    return np.array(out)


def test_nonlinear_sliding_matches_fine_explicit_reference():
    """RK4 with np.sign and a step 1000× shorter than the output spacing chatters about x1 = 0;
    the implicit scheme stays on it, and the two agree within the chattering band."""
    x0, T, h_ref = [0.5, 0.3], 4.0, 1e-4
    grid = np.arange(1, 41) * 0.1
    q = simulate_nonlinear_sliding(f_nl, GAM_NL, K1, x0, T, jac=jac_nl, rtol=1e-9, atol=1e-11, t_eval=grid)
    ref = rk4_sign(f_nl, GAM_NL, K1, x0, T, h_ref)
    idx = np.round(q.t / h_ref).astype(int)
    on_grid = np.isclose(q.t, idx * h_ref, atol=1e-12)
    err = np.max(np.abs(q.x[on_grid] - ref[idx[on_grid]]))
    tail = ref[int(3.0 / h_ref):, 0]
    print("max difference", err, "RK4 chattering amplitude", np.max(np.abs(tail)))
    assert err <= EXPLICIT_AGREEMENT
    assert np.max(np.abs(tail)) > 1e-8  # the explicit reference chatters …
    assert np.max(np.abs(q.s[q.t > 3.0])) <= SLIDING_ZERO  # … the implicit scheme does not


def test_phi_functions_scalar():
    for z in (-3.0, -1e-3, 0.0, 0.5):
        e, p1, p2, p3 = (float(m[0, 0]) for m in phi_functions(np.array([[z]])))
        # φ1 = (e^z − 1)/z, φ2 = (e^z − 1 − z)/z², φ3 = (e^z − 1 − z − z²/2)/z³ (series at 0)
        ex = [np.exp(z), 1, 0.5, 1 / 6] if z == 0 else [np.exp(z), np.expm1(z) / z, (np.expm1(z) - z) / z ** 2,
                                                       (np.expm1(z) - z - z ** 2 / 2) / z ** 3]
        assert np.allclose([e, p1, p2, p3], ex, rtol=1e-6 if abs(z) < 1e-2 else 1e-12)


def test_rejects_bad_input():
    f, jac = lin(N34)
    with pytest.raises(ValueError, match="shapes"):
        simulate_nonlinear_sliding(f, np.ones((3, 1)), K1, [1.0, 1.0], 1.0, jac=jac)
    with pytest.raises(ValueError, match="t_end"):
        simulate_nonlinear_sliding(f, GAM34, K1, [1.0, 1.0], 0.0, jac=jac)
    with pytest.raises(ValueError, match="non-finite"):
        simulate_nonlinear_sliding(f, GAM34, K1, [np.nan, 1.0], 1.0, jac=jac)
