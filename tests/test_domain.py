"""The time domain (issue 21, phase 1): discrete-time counterparts of the closed-RHP machinery,
tested against direct oracles — the unobservable spectrum, planted pencil zeros, polynomial
roots and an independent Schur–Cohn recursion, Van Loan's exponential, random sampling of the
Stein LMI's Lyapunov difference — and exact against float."""
import numpy as np
import pytest
import scipy.linalg
import sympy as sp
from hypothesis import assume, given
from hypothesis import strategies as st

from replication import linalg
from replication.conditions import crhp_rank_equality, detectable
from replication.domain import CONTINUOUS, Domain, bilinear_image, sample_system, sample_zoh, schur_polynomial
from replication.errors import InvalidSystem, NotCertified
from replication.observers.lipschitz_discrete import SteinLMI, difference_bound, solve_stein_lmi, stein_condition
from replication.observers.stabilisation import StabilisationContext

from strategies import int_matrices

DISCRETE = Domain(0.1)
#: oracles compare only where the decision is not within this distance of the unit circle
CLEAR = 1e-6


def quarter(M):
    """Integer data scaled by 1/4: entries k/4, exactly representable, spectra around the unit circle."""
    return np.asarray(M, dtype=float) / 4


def unobservable_modes(F, G):
    """Oracle: the eigenvalues of F on the unobservable subspace (Kalman decomposition)."""
    Vo, Vu, _ = linalg.observability_split(F, G)
    return np.linalg.eigvals(Vu.T @ F @ Vu) if Vu.shape[1] else np.zeros(0)


# ---------------------------------------------------------------- the domain itself
def test_dt_is_read_with_python_controls_convention():
    assert not Domain().is_discrete and not Domain(0).is_discrete and Domain(0.5).dt == 0.5
    for bad in (-1, float("nan"), float("inf"), True, "0.1"):
        with pytest.raises(InvalidSystem, match="dt: the sample time must be a positive finite number"):
            Domain(bad)
    assert DISCRETE.stable_name == "Schur" and CONTINUOUS.stable_name == "Hurwitz"


def test_default_spectrum_is_the_zoh_image_of_the_continuous_one():
    h = 0.25
    assert np.allclose(Domain(h).default_poles(3), np.exp(np.array([-1, -2, -3]) * h))
    assert CONTINUOUS.default_poles(2) == linalg.default_poles(2)


@pytest.mark.parametrize("poles,match", [([1.0, 0.2], "inside the unit disk"), ([-1.0 + 1e-9, 0.2], "inside the unit disk"),
                                         ([0.5j, -0.5j, 0.1], "2x2"), ([0.5j, 0.3], "conjugate pairs")])
def test_a_discrete_request_outside_the_open_unit_disk_is_refused(poles, match):
    F, G = np.diag([0.5, 0.2]), np.eye(2)
    with pytest.raises(InvalidSystem, match=match):
        DISCRETE.place(F, G, poles)


@given(int_matrices(3, 3), int_matrices(1, 3), st.floats(0.05, 0.95), st.floats(0.0, 3.1))
def test_discrete_placement_reaches_any_request_inside_the_disk(F, G, rho, phi):
    F = quarter(F)
    assume(linalg.observability_split(F, G)[2].rank == 3)
    want = [rho * np.exp(1j * phi), rho * np.exp(-1j * phi), rho / 2]
    pl = DISCRETE.place(F, G, want)
    assert linalg.spectrum_errors(want, np.linalg.eigvals(F - pl.Z @ G), 1e-6, 1.0) == pytest.approx([0, 0, 0], abs=1e-6)
    assert DISCRETE.stability(F - pl.Z @ G).stable


@given(int_matrices(3, 3), int_matrices(1, 3))
def test_discrete_detectability_is_the_unobservable_spectrum_inside_the_disk(F, G):
    """PBH at |z| ≥ 1 (the domain) against the Kalman decomposition (oracle), and exact
    (characteristic polynomial + bilinear map + Routh–Hurwitz) against float."""
    F = quarter(F)
    modes = unobservable_modes(F, G)
    assume(np.all(np.abs(np.abs(modes) - 1) > CLEAR))
    oracle = bool(np.all(np.abs(modes) < 1))
    d = DISCRETE.detectability(F, G)
    assert d.detectable == oracle
    assert all(abs(z) >= 1 - 1e-9 for z in d.closed_rhp_eigenvalues)
    exact, poly = DISCRETE.exact_detectability(linalg.exact_matrix(F), linalg.exact_matrix(G))
    assert exact == oracle
    c = detectable("(x)", "pair detectable", F, G, domain=DISCRETE, F_exact=linalg.exact_matrix(F),
                   G_exact=linalg.exact_matrix(G))
    assert c.holds == c.exact_holds == oracle and ("|z| >= 1" in c.detail or "Schur" in c.detail)


@given(int_matrices(3, 3), int_matrices(1, 3))
def test_detectable_iff_some_injection_makes_it_schur(F, G):
    """The decision against its meaning: a detectable pair is made Schur by the default
    placement; an undetectable one keeps a fixed mode with |z| ≥ 1 under every injection."""
    F = quarter(F)
    modes = unobservable_modes(F, G)
    assume(np.all(np.abs(np.abs(modes) - 1) > CLEAR))
    pl = DISCRETE.place(F, G)
    schur = DISCRETE.stability(F - pl.Z @ G).stable
    assert schur == DISCRETE.detectability(F, G).detectable
    if not schur:
        assert any(abs(z) >= 1 for z in pl.fixed_modes)


@given(int_matrices(3, 3), int_matrices(1, 3))
def test_the_continuous_domain_is_the_existing_closed_rhp_machinery(F, G):
    a, b = CONTINUOUS.detectability(F, G), linalg.detectability(F, G)
    assert (a.detectable, a.closed_rhp_eigenvalues, a.unobservable, a.near_axis) == \
        (b.detectable, b.closed_rhp_eigenvalues, b.unobservable, b.near_axis)
    assert [c.rank for c in a.checks] == [c.rank for c in b.checks]
    c = detectable("(x)", "d", F, G, domain=CONTINUOUS)
    assert c.holds == detectable("(x)", "d", F, G).holds


@st.composite
def planted_pencils(draw):
    """(X, Y, zeros): λX − Y = S (λI − diag(zeros)) T with integer unimodular S, T, so the rank
    drops exactly at the planted (real) zeros k/4."""
    n = draw(st.integers(1, 3))
    zs = [draw(st.integers(-8, 8)) / 4 for _ in range(n)]
    S = np.eye(n) + np.triu(draw(int_matrices(n, n, -2, 2)), 1)
    T = np.eye(n) + np.tril(draw(int_matrices(n, n, -2, 2)), -1)
    return S @ T, S @ np.diag(zs) @ T, zs


@given(planted_pencils())
def test_discrete_pencil_rank_fails_exactly_when_a_zero_lies_on_or_outside_the_circle(pencil):
    X, Y, zeros = pencil
    assume(all(abs(abs(z) - 1) > CLEAR for z in zeros))
    n = X.shape[0]
    pd = DISCRETE.pencil_rank(X, Y, n)
    assert pd.holds == all(abs(z) < 1 for z in zeros)
    assert sorted(round(z.real, 9) for z in pd.drops) == sorted(round(z, 9) for z in zeros if abs(z) >= 1)
    rho, g, free = DISCRETE.exact_pencil_rank_drops(linalg.exact_matrix(X), linalg.exact_matrix(Y))
    assert rho == n and free == pd.holds
    c = crhp_rank_equality("(x)", "d", X, Y, np.eye(n), X_exact=linalg.exact_matrix(X), Y_exact=linalg.exact_matrix(Y),
                           rhs_exact=sp.eye(n), domain=DISCRETE)
    assert c.holds == pd.holds and "|z| >= 1" in c.detail


# ------------------------------------------------------------------- Schur test
def schur_cohn(coeffs) -> bool:
    """Independent oracle: the Schur–Cohn–Jury recursion in exact rationals.  For
    p(z) = a_n z^n + … + a_0 with |a_0| < |a_n|, the reduced polynomial
    (a_n p(z) − a_0 p*(z))/z (p* the reversed polynomial) has the same number of roots in
    the disk minus none; p is Schur iff |a_0| < |a_n| at every stage."""
    c = [sp.Rational(x) for x in coeffs]  # highest first
    while len(c) > 1:
        an, a0 = c[0], c[-1]
        if not abs(a0) < abs(an):
            return False
        rev = c[::-1]
        c = [an * x - a0 * y for x, y in zip(c, rev)][:-1]
    return True


@given(st.lists(st.integers(-6, 6), min_size=1, max_size=4), st.integers(1, 6))
def test_schur_polynomial_agrees_with_schur_cohn_and_with_the_roots(tail, lead):
    coeffs = [lead] + tail
    s = sp.Symbol("s")
    poly = sp.Poly([sp.Rational(x, 4) for x in coeffs], s)
    got = schur_polynomial(poly)
    assert got == schur_cohn(coeffs)
    roots = np.roots(coeffs)
    if np.all(np.abs(np.abs(roots) - 1) > CLEAR):
        assert got == bool(np.all(np.abs(roots) < 1))


def test_bilinear_image_drops_degree_exactly_for_a_root_at_minus_one():
    s = sp.Symbol("s")
    assert bilinear_image(sp.Poly((s + 1) * (s - sp.Rational(1, 2)), s)).degree() == 1
    assert not schur_polynomial(sp.Poly((s + 1) * (s - sp.Rational(1, 2)), s))
    assert not schur_polynomial(sp.Poly(s - 1, s)) and schur_polynomial(sp.Poly(2 * s + 1, s))


# ------------------------------------------------------------------- ZOH sampling
@given(int_matrices(3, 3), int_matrices(3, 2), st.floats(0.01, 2.0))
def test_zoh_sampling_is_van_loans_exponential_and_maps_eigenvalues(A, B, h):
    A = quarter(A)
    zs = sample_zoh(A, B, h)
    aug = np.zeros((5, 5))
    aug[:3, :3], aug[:3, 3:] = A * h, B * h
    big = scipy.linalg.expm(aug)
    assert np.allclose(zs.Ad, big[:3, :3], atol=1e-12) and np.allclose(zs.Bd, big[:3, 3:], atol=1e-12)
    assert zs.map_error <= 1e-6 and zs.domain.dt == h
    assert zs.report()[0].startswith("sampled with a zero-order hold")


def test_pathological_sampling_is_reported():
    """x'' = −ω² x sampled at h = π/ω: both modes map to −1 and position sampling loses the velocity."""
    w = 2.0
    zs = sample_zoh([[0, 1], [-w ** 2, 0]], [[0], [1]], np.pi / w)
    assert zs.aliased and "PATHOLOGICAL SAMPLING" in zs.report()[-1]
    assert linalg.observability_split(zs.Ad, np.array([[1.0, 0.0]]))[2].rank == 1  # unobservable after sampling
    assert not sample_zoh([[0, 1], [-w ** 2, 0]], [[0], [1]], 0.1).aliased


def test_sampled_systems_keep_their_class_and_the_unknown_input():
    from replication.examples import ch4_design, ch6_seventh_order

    pm = ch4_design.system()
    ds, zs = sample_system(pm, 0.5)
    assert type(ds) is type(pm) and np.allclose(ds.A, scipy.linalg.expm(pm.A * 0.5))
    assert np.allclose(np.hstack([ds.B, ds.D]), zs.Bd) and np.array_equal(ds.C, pm.C)
    d6, _ = sample_system(ch6_seventh_order.system(), 0.1)
    assert np.allclose(d6.E, np.hstack([np.eye(4), np.zeros((4, 3))]))
    from replication.examples import ch3_neutral

    with pytest.raises(InvalidSystem, match="has no ZOH model"):
        sample_system(ch3_neutral.system(), 0.1)


# ------------------------------------------------------------------- Stein LMI
@st.composite
def lmi_data(draw):
    F22 = quarter(draw(int_matrices(2, 2, -6, 6)))
    G2 = draw(int_matrices(2, 2, -2, 2))
    P1 = quarter(draw(int_matrices(2, 3, -2, 2)))
    P2 = quarter(draw(int_matrices(2, 3, -2, 2)))
    return F22, G2, P1, P2


@given(lmi_data())
def test_stein_lmi_without_nonlinearity_is_discrete_detectability(data):
    """γ = 0: the LMI is feasible iff some Z2 makes F22 − Z2 G2 Schur (the discrete (5.44))."""
    F22, G2, P1, P2 = data
    modes = unobservable_modes(F22, G2)
    assume(np.all(np.abs(np.abs(modes) - 1) > 1e-2))
    sol = solve_stein_lmi(F22, G2, P1, P2, 0.0)
    assert sol["feasible"] == DISCRETE.detectability(F22, G2).detectable
    if sol["feasible"]:
        assert sol["n22_radius"] < 1


@given(lmi_data(), st.sampled_from([0.05, 0.2, 0.5]), st.integers(0, 2 ** 31))
def test_a_stein_certificate_makes_the_lyapunov_difference_negative(data, gamma, seed):
    """At a feasible certificate, ΔV < 0 for random e and every admissible f̃ (‖f̃‖ ≤ γ‖e‖, sampled
    with ‖f̃‖ = γ‖e‖), N22 is Schur, and the LMI stays feasible for every smaller γ."""
    F22, G2, P1, P2 = data
    sol = solve_stein_lmi(F22, G2, P1, P2, gamma)
    assume(sol["feasible"])
    rng = np.random.default_rng(seed)
    for _ in range(200):
        e, f = rng.standard_normal(2), rng.standard_normal(3)
        f *= gamma * np.linalg.norm(e) / np.linalg.norm(f)
        assert difference_bound(sol, F22, G2, P1, P2, e, f) < 0
    assert sol["n22_radius"] < 1 and sol["max_eig_M"] < 0
    assert solve_stein_lmi(F22, G2, P1, P2, gamma / 2)["feasible"]


def test_stein_strategy_refuses_an_uncertifiable_gamma():
    F22, G2 = np.array([[0.9]]), np.zeros((1, 1))  # nothing to inject: N22 = 0.9 whatever Z2
    P1, P2 = np.array([[1.0]]), np.zeros((1, 1))
    ok = SteinLMI(0.01).stabilise(StabilisationContext(F22, G2, "N22", extras=dict(P1=P1, P2=P2)))
    assert abs(ok.N22[0, 0] - 0.9) < 1e-9 and ok.solver_status
    with pytest.raises(NotCertified, match="Stein-form LMI"):  # 0.9 + γ > 1: V cannot decrease (sufficient only)
        SteinLMI(0.5).stabilise(StabilisationContext(F22, G2, "N22", extras=dict(P1=P1, P2=P2)))
    assert not stein_condition(solve_stein_lmi(F22, G2, P1, P2, 0.5), 0.5).holds
