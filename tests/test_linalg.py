"""Numerics kernel: ranks, X Σ = Ψ, detectability, pencils, pole placement."""
import warnings

import cvxpy as cp
import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from replication import linalg
from replication.errors import InvalidSystem
from replication.tolerances import RANK_RTOL

from strategies import int_matrices, same_spectrum, stable_poles


def planted_rank(rng, m, n, r):
    return rng.integers(-3, 4, (m, r)).astype(float) @ rng.integers(-3, 4, (r, n)).astype(float)


@given(st.integers(1, 6), st.integers(1, 6), st.integers(0, 6), st.integers(0, 2**31))
def test_rank_invariant_under_invertible_transforms(m, n, r, seed):
    rng = np.random.default_rng(seed)
    M = planted_rank(rng, m, n, min(r, m, n))
    T1 = np.eye(m) + np.triu(rng.integers(-2, 3, (m, m)), 1)  # unimodular
    T2 = np.eye(n) + np.tril(rng.integers(-2, 3, (n, n)), -1)
    d = linalg.rank_decision(M)
    assert linalg.rank_decision(T1 @ M @ T2).rank == d.rank
    assert d.rank == linalg.exact_rank(M)  # float and exact agree on integer data
    assert d.margin >= 1


def test_rank_decision_reports_both_sides_of_the_gap():
    M = np.diag([3.0, 1.0, 1e-17])
    d = linalg.rank_decision(M)
    assert d.rank == 2 and d.sigma_kept == pytest.approx(1.0) and d.sigma_dropped == pytest.approx(1e-17)
    assert d.tol == pytest.approx(RANK_RTOL * 3.0)  # the documented threshold RANK_RTOL * sigma_1
    # two-sided margin: the threshold (3e-10) is 3.3e9 below sigma_r = 1 but only 3e7 above sigma_r+1 = 1e-17
    assert d.margin == pytest.approx(min(1.0 / d.tol, d.tol / 1e-17))
    assert d.reliable
    full = linalg.rank_decision(np.eye(3))
    assert full.rank == 3 and np.isnan(full.sigma_dropped)


def test_exact_matrix_keeps_printed_decimals():
    E = linalg.exact_matrix([[0.5, -0.0091, 3]])
    assert list(E) == [sp.Rational(1, 2), sp.Rational(-91, 10000), 3]


@given(int_matrices(3, 5), int_matrices(2, 3), int_matrices(2, 3), st.booleans())
def test_general_solution_solves_exactly_when_rank_test_says_so(Sigma, Y, Z, make_solvable):
    Psi = Y @ Sigma if make_solvable else Y @ Sigma + np.array([[1.0, 0, 0, 0, 0], [0, 0, 0, 0, 0]])
    sol = linalg.general_solution(Sigma, Psi, Z=Z)
    exact_solvable = linalg.exact_rank(np.vstack([Sigma, Psi])) == linalg.exact_rank(Sigma)
    assert sol.solvable == exact_solvable
    if sol.solvable:
        assert sol.residual <= 1e-9 * max(1, np.abs(Psi).max())
        assert np.allclose(sol.X @ Sigma, Psi, atol=1e-9)
    else:
        assert sol.residual > 1e-6


def planted_pair(rng, k_obs, k_unobs, unobs_eigs, outputs=1):
    """(F, G) whose unobservable modes are exactly unobs_eigs (Kalman form, then a similarity)."""
    Fo = rng.standard_normal((k_obs, k_obs))
    Go = rng.standard_normal((outputs, k_obs))
    Fu = np.diag(unobs_eigs) + np.triu(rng.standard_normal((k_unobs, k_unobs)), 1) if k_unobs else np.zeros((0, 0))
    F = np.block([[Fo, np.zeros((k_obs, k_unobs))], [rng.standard_normal((k_unobs, k_obs)), Fu]])
    G = np.hstack([Go, np.zeros((outputs, k_unobs))])
    T = rng.standard_normal((k_obs + k_unobs,) * 2) + 3 * np.eye(k_obs + k_unobs)
    return np.linalg.solve(T, F @ T), G @ T


def lmi_detectable(F, G) -> bool:
    """Independent test: the largest t with FᵀP + PF − YG − GᵀYᵀ ≼ −t I, I ≼ P ≼ 1000 I,
    ‖Y‖ ≤ 1e5 is positive iff (F, G) is detectable (cvxpy + Clarabel; always feasible)."""
    k = F.shape[0]
    P = cp.Variable((k, k), symmetric=True)
    Y = cp.Variable((k, G.shape[0]))
    t = cp.Variable()
    M = F.T @ P + P @ F - Y @ G - G.T @ Y.T
    prob = cp.Problem(cp.Maximize(t), [P >> np.eye(k), P << 1e3 * np.eye(k), cp.norm(Y, "fro") <= 1e5, t <= 1,
                                       (M + M.T) / 2 << -t * np.eye(k)])
    with warnings.catch_warnings():  # an inaccurate solve is re-checked below instead
        warnings.simplefilter("ignore", UserWarning)
        prob.solve(solver=cp.CLARABEL)
    assert prob.status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE), prob.status
    if t.value <= 1e-4:
        return False
    # re-check the certificate ourselves, not the solver's word
    Pv, Yv = P.value, Y.value
    Mv = F.T @ Pv + Pv @ F - Yv @ G - G.T @ Yv.T
    assert np.linalg.eigvalsh(Pv).min() > 0 and np.linalg.eigvalsh((Mv + Mv.T) / 2).max() < 0
    return True


@given(st.integers(1, 3), st.integers(0, 2), st.lists(st.sampled_from([-2.0, -0.5, 0.0, 0.7, 1.5]), min_size=2, max_size=2),
       st.integers(0, 2**31))
def test_detectability_agrees_with_kalman_form_and_lmi(k_obs, k_unobs, eigs, seed):
    rng = np.random.default_rng(seed)
    F, G = planted_pair(rng, k_obs, k_unobs, eigs[:k_unobs])
    expected = all(e < 0 for e in eigs[:k_unobs])
    d = linalg.detectability(F, G)
    assert d.detectable == expected
    # the bounded LMI can only certify pairs that are not nearly undetectable
    weakest = min((c.sigma_kept for c in d.checks if c.rank == F.shape[0]), default=np.inf)
    if not expected or weakest >= 0.1 * max(1.0, np.linalg.norm(F, 2)):
        assert d.detectable == lmi_detectable(F, G)
    if not expected:
        assert any(abs(u.real - e) < 1e-6 for e in eigs[:k_unobs] if e >= 0 for u in d.unobservable)


def test_detectability_catches_a_mode_exactly_on_the_axis():
    F = np.array([[0.0, 0.0], [1.0, -4.0]])
    assert not linalg.detectability(F, np.zeros((5, 2))).detectable
    assert linalg.detectability(F, np.array([[1.0, 0.0]])).detectable


@given(st.integers(1, 4), st.integers(1, 3), st.integers(0, 2**31), st.data())
def test_placed_poles_are_achieved(k, outputs, seed, data):
    rng = np.random.default_rng(seed)
    F, G = planted_pair(rng, k, 0, [], outputs=min(outputs, k))
    poles = data.draw(stable_poles(k))
    pl = linalg.place_output_injection(F, G, poles)
    achieved = np.linalg.eigvals(F - pl.Z @ G)
    assert same_spectrum(achieved, poles)
    assert pl.fixed_modes == ()


def test_placement_g_zero_keeps_a_hurwitz_spectrum_and_refuses_others():
    F = np.array([[-4.0]])
    pl = linalg.place_output_injection(F, np.zeros((5, 1)))
    assert pl.achieved == ((-4 + 0j),) and pl.fixed_modes == ((-4 + 0j),)
    with pytest.raises(InvalidSystem, match="fixed modes"):
        linalg.place_output_injection(F, np.zeros((5, 1)), [-2.0])
    # an unstable fixed mode is kept and reported; deciding that N22 cannot be Hurwitz is the design's job
    pl = linalg.place_output_injection(np.array([[0.5]]), np.zeros((2, 1)))
    assert pl.fixed_modes == ((0.5 + 0j),) and pl.achieved == ((0.5 + 0j),)


def test_placement_with_rank_deficient_g_and_partial_observability():
    rng = np.random.default_rng(7)
    F, G = planted_pair(rng, 2, 1, [-3.0], outputs=1)
    G = np.vstack([G, 2 * G, -G])  # rank 1, three rows
    pl = linalg.place_output_injection(F, G, [-1.0, -2.0, -3.0])
    assert np.allclose(np.sort(np.linalg.eigvals(F - pl.Z @ G).real), [-3, -2, -1], atol=1e-8)
    assert len(pl.fixed_modes) == 1 and abs(pl.fixed_modes[0] + 3) < 1e-8
    assert pl.rank_G.rank == 1


def test_placement_rejects_bad_requests():
    F, G = np.array([[1.0, 1.0], [0.0, 2.0]]), np.array([[1.0, 0.0]])
    with pytest.raises(InvalidSystem, match="open left half-plane"):
        linalg.place_output_injection(F, G, [-1.0, 0.5])
    with pytest.raises(InvalidSystem, match="conjugate"):
        linalg.place_output_injection(F, G, [complex(-1, 1), complex(-2, 1)])
    with pytest.raises(InvalidSystem, match="2 poles"):
        linalg.place_output_injection(F, G, [-1.0])


def test_parse_poles_expands_complex_pairs():
    assert linalg.parse_poles([-1, [-2, 3]]) == [-1, complex(-2, 3), complex(-2, -3)]
    with pytest.raises(InvalidSystem):
        linalg.parse_poles([[1, 2, 3]])


@given(st.lists(st.sampled_from([-3, -1, 0, 1, 2]), min_size=1, max_size=3), st.integers(0, 2**31))
def test_pencil_rank_drops_found_at_planted_points_float_and_exact(zeros, seed):
    """sX − Y = T1 [diag(s − z_i) 0; 0 I] T2 drops rank exactly at the z_i."""
    rng = np.random.default_rng(seed)
    k = len(zeros)
    X0 = np.zeros((k + 2, k + 2))
    X0[:k, :k] = np.eye(k)
    Y0 = np.zeros((k + 2, k + 2))
    Y0[:k, :k] = np.diag(zeros)
    Y0[k:, k:] = -np.eye(2)
    T1 = np.eye(k + 2) + np.triu(rng.integers(-2, 3, (k + 2, k + 2)), 1)
    T2 = np.eye(k + 2) + np.tril(rng.integers(-2, 3, (k + 2, k + 2)), -1)
    X, Y = T1 @ X0 @ T2, T1 @ Y0 @ T2
    d = linalg.crhp_pencil_rank(X, Y, k + 2)
    rhp = sorted({z for z in zeros if z >= 0})
    assert sorted({round(z.real, 6) for z in d.drops}) == rhp
    assert d.holds == (not rhp)
    rho, g, crhp_free = linalg.exact_pencil_rank_drops(sp.Matrix(X.astype(int)), sp.Matrix(Y.astype(int)))
    assert rho == k + 2 and crhp_free == (not rhp)
    for z in zeros:  # every planted zero is a root of the exact candidate polynomial
        assert g.eval(z) == 0


@given(st.lists(st.integers(-4, 4), min_size=1, max_size=5))
def test_routh_hurwitz_agrees_with_roots(roots):
    s = sp.Symbol("s")
    poly = sp.Poly(sp.prod([s - r for r in roots]) * (s**2 + s + 1), s)
    assert linalg.hurwitz_polynomial(poly) == all(r < 0 for r in roots)


def test_pencil_with_deficient_normal_rank_fails_everywhere():
    X = np.array([[1.0, 0.0], [0.0, 0.0]])
    Y = np.array([[0.0, 0.0], [0.0, 0.0]])
    d = linalg.crhp_pencil_rank(X, Y, 2)
    assert d.normal_rank == 1 and not d.holds


@given(st.lists(st.integers(-3, 3), min_size=4, max_size=4))
def test_as_float_matrix_rejects_non_finite(entries):
    bad = np.array(entries, dtype=float).reshape(2, 2)
    bad[0, 0] = np.nan
    with pytest.raises(InvalidSystem, match="NaN or Inf"):
        linalg.as_float_matrix(bad, "A")


# ------------------------------------------------- multiple eigenvalues (clusters)
def test_a_perturbed_jordan_block_matches_its_multiple_eigenvalue_as_a_cluster():
    J = np.array([[-1.0, 1, 0], [0, -1, 1], [0, 0, -1]])
    E = np.zeros((3, 3))
    E[2, 0] = 1e-12  # moves the eigenvalues by (1e-12)^(1/3) = 1e-4: far beyond 1e-6 one by one
    eig = np.linalg.eigvals(J + E)
    assert max(abs(eig + 1)) > 1e-5
    errs = linalg.spectrum_errors([-1, -1, -1], eig, 1e-6)
    assert len(errs) == 3 and max(errs) <= 1e-6


@pytest.mark.parametrize("achieved", [[-1.0, -1.01], [-1.001, -1.001], [-1.0]])
def test_a_different_multiset_does_not_match_a_double_value(achieved):
    # spread 1e-2 > 1e-6^(1/2); mean off by 1e-3; one value missing
    assert max(linalg.spectrum_errors([-1, -1], achieved, 1e-6)) > 1e-6


def test_close_but_distinct_fixed_modes_are_matched_one_by_one():
    # -1 and -1.0005 are distinct (each accurate to eps): a request naming them exactly holds them
    assert linalg._match_fixed([-1.0, -1.0005, -3.0], [-1.0005, -1.0], 1.0, "N22") == [-3.0]
    with pytest.raises(InvalidSystem):
        linalg._match_fixed([-1.0, -1.0, -3.0], [-1.0005, -1.0], 1.0, "N22")


def test_observability_split_is_right_for_many_modes():
    """64 modes with ||F|| ~ 3 and exactly two unobservable ones (at -0.5 and -0.25, chosen):
    the staircase finds exactly those two (the observability matrix [G; G F; ...; G F^63] mixes
    blocks of size up to 3^63 and loses most of the observable modes); the placement then moves
    every other mode where asked."""
    rng = np.random.default_rng(64)
    k, m = 64, 40
    T = np.linalg.qr(rng.standard_normal((k, k)))[0] @ np.diag(rng.uniform(0.5, 2.0, k))
    Fo = rng.standard_normal((k - 2, k - 2)) / np.sqrt(k) * 3
    Fb = np.block([[Fo, np.zeros((k - 2, 2))], [rng.standard_normal((2, k - 2)), np.diag([-0.5, -0.25])]])
    Gb = np.hstack([rng.standard_normal((m, k - 2)), np.zeros((m, 2))])
    F, G = T @ Fb @ np.linalg.inv(T), Gb @ np.linalg.inv(T)
    Vo, Vu, d = linalg.observability_split(F, G)
    assert Vu.shape[1] == 2 and d.rank == k - 2 and d.reliable
    assert np.allclose(np.sort(np.linalg.eigvals(Vu.T @ F @ Vu).real), [-0.5, -0.25], atol=1e-8)
    assert np.allclose(Vo.T @ Vu, 0, atol=1e-10) and np.allclose(Vo.T @ Vo, np.eye(k - 2), atol=1e-10)
    with pytest.raises(InvalidSystem, match="fixed modes"):  # -0.25 is fixed: a request must contain it
        linalg.place_output_injection(F, G, [-(i + 1.0) for i in range(k)])
    poles = [-0.5, -0.25] + [-(i + 1.0) for i in range(k - 2)]
    pl = linalg.place_output_injection(F, G, poles)
    assert pl.method.startswith("scipy.signal.place_poles") and len(pl.fixed_modes) == 2
    got = np.sort(np.linalg.eigvals(F - pl.Z @ G).real)
    assert np.allclose(got, np.sort(np.real(poles)), rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("c,holds", [(1.25, False), (-1.25, True), (0.0, False)])
def test_a_pencil_that_vanishes_entirely_at_a_candidate_loses_rank_there(c, holds):
    """s I − c I drops to rank 0 at s = c: the ratio σ_ρ/σ_1 of the rounding noise left there
    (1 for a multiple of I) must not hide the drop (found by the discrete-domain tests)."""
    for n in (1, 2, 3):
        d = linalg.crhp_pencil_rank(np.eye(n), c * np.eye(n), n)
        assert d.holds == holds and len(d.drops) == (0 if holds else n)


@pytest.mark.parametrize("seed", range(6))
def test_pbh_on_the_row_compressed_output_block_is_the_pbh_on_the_original(seed):
    """detectability decides [sI - F; G] through the R of G = Q R (same singular values): its
    ranks, reported shapes, kept and dropped singular values are those of the original matrix,
    with an unobservable unstable mode planted in half of the cases."""
    rng = np.random.default_rng(seed)
    k, m = 6, 40
    F = rng.standard_normal((k, k))
    G = rng.standard_normal((m, 3)) @ rng.standard_normal((3, k))
    if seed % 2:  # F v = 1.5 v with G v = 0: an unstable mode no output sees
        T = rng.standard_normal((k, k))
        J = np.triu(rng.standard_normal((k, k)))
        J[0, 0] = 1.5
        F = T @ J @ np.linalg.inv(T)
        v = T[:, 0]
        G = G @ (np.eye(k) - np.outer(v, v) / (v @ v))
    dec = linalg.detectability(F, G)
    assert len(dec.checks) == len(dec.closed_rhp_eigenvalues)
    for lam, d in zip(dec.closed_rhp_eigenvalues, dec.checks):
        full = linalg.rank_decision(np.vstack([lam * np.eye(k) - F, G.astype(complex)]))
        assert (d.rank, d.shape, d.tol > 0) == (full.rank, full.shape, full.tol > 0)
        assert d.sigma_kept == pytest.approx(full.sigma_kept, rel=1e-10)
        if full.rank < k:
            assert d.sigma_dropped == pytest.approx(full.sigma_dropped, rel=1e-6, abs=1e-13 * np.linalg.norm(F, 2))
    assert dec.detectable is not bool(seed % 2)
