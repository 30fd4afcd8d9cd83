"""Discrete-time sliding (issue 21 item 3) and the phase-1 discrete design: the band theorem of
``replication.simulate.discrete_sliding`` against adversarial disturbance sequences, the
coupled error equations against their proved limits, and discrete designs of planted systems
against the direct (Kronecker-vectorised) oracle with the unit-disk region."""
import numpy as np
import pytest
from hypothesis import assume, given, reject
from hypothesis import strategies as st

from replication import direct
from replication.domain import CONTINUOUS, Domain, sample_system
from replication.errors import InvalidSystem, ObserverDoesNotExist
from replication.families import unknown_input
from replication.observers import SPECS, discrete
from replication.simulate.discrete_sliding import (
    ReachingLaw,
    ell1_gain,
    error_injection,
    quasi_sliding_band,
    reaching_steps,
    simulate_error,
    ultimate_bound,
)

from strategies import int_matrices

SLACK = 1e-12  # rounding of one step of the law on O(1) data


@st.composite
def laws(draw):
    a = draw(st.sampled_from([0.0, 0.25, 0.5, 0.9, 1.0]))
    step = draw(st.sampled_from([0.0, 0.01, 0.1, 1.0]))
    delta = draw(st.sampled_from([0.0, 0.005, 0.05, 0.5, 2.0]))
    assume(np.isfinite(quasi_sliding_band(a, step, delta)))
    return ReachingLaw(a, step), delta


@given(laws(), st.floats(-10, 10), st.integers(0, 2 ** 31), st.booleans())
def test_the_band_is_invariant_and_reached_as_the_theorem_says(law_delta, s0, seed, extreme):
    """For every disturbance sequence |d| ≤ δ (random, or always at ±δ): inside the band stays
    inside; outside, the excess shrinks as (a·excess − c_Δ)₊; the reaching bound holds."""
    law, delta = law_delta
    D = law.band(delta)
    rng = np.random.default_rng(seed)
    d = delta * (np.sign(rng.standard_normal(400)) if extreme else rng.uniform(-1, 1, 400))
    s = [s0]
    for k in range(400):
        s.append(float(law.next(s[-1], d[k])))
    s = np.abs(np.array(s))
    c = (1 - law.a) * D + law.step - delta
    for k in range(400):
        if s[k] <= D:
            assert s[k + 1] <= D * (1 + SLACK) + SLACK
        else:
            assert s[k + 1] - D <= max(law.a * (s[k] - D) - c, 0.0) + SLACK * (1 + s[k])
    bound = reaching_steps(s0, law.a, law.step, delta)
    if np.isfinite(bound) and bound < 400:
        assert np.all(s[int(bound):] <= D * (1 + SLACK) + SLACK)


@pytest.mark.parametrize("a,step,delta", [(0.5, 0.1, 0.05), (1.0, 0.1, 0.0), (0.0, 0.2, 0.1)])
def test_the_band_is_tight(a, step, delta):
    """d = −δ just after a crossing puts s at −(step + δ): the band cannot be narrower."""
    law = ReachingLaw(a, step)
    assert abs(law.next(1e-15, -delta)) == pytest.approx(law.band(delta), rel=1e-9)


def test_gao_law_and_its_checks():
    assert ReachingLaw.gao(2.0, 0.5, 0.1) == ReachingLaw(0.8, 0.05)
    with pytest.raises(ValueError, match="0 <= a <= 1"):
        ReachingLaw(1.5, 0.1)
    assert quasi_sliding_band(1.0, 0.1, 0.2) == float("inf")


@given(st.floats(-0.95, 0.95), st.floats(-2, 2))
def test_ell1_gain_bounds_the_impulse_response(a, b):
    """Scalar oracle: Σ |a|^j |b| = |b|/(1 − |a|); the bound is above it and within a factor 2."""
    exact = abs(b) / (1 - abs(a))
    g = ell1_gain([[a]], [[b]])
    assert exact * (1 - 1e-12) <= g <= 2 * exact + 1e-300


@st.composite
def error_blocks(draw):
    """N in partitioned coordinates with r̃ = 1 and a Schur N22 (2 × 2, radius ≤ 0.9)."""
    rho = draw(st.sampled_from([0.3, 0.6, 0.9]))
    th = draw(st.floats(0, 3))
    R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    N22 = rho * R if draw(st.booleans()) else np.diag([rho, -rho / 2])
    n11, n12, n21 = (draw(int_matrices(*sh, -2, 2)) / 8 for sh in ((1, 1), (1, 2), (2, 1)))
    return np.block([[n11, n12], [n21, N22]])


@given(error_blocks(), st.sampled_from([0.0, 0.5]), st.sampled_from([0.0, 1e-3, 1e-2]))
def test_decoupled_law_drives_e1_to_zero_and_ey_into_the_band(N, a, step):
    """c = 1: e_1[k] = N22^k e_1[0] exactly; after reaching |e_y| ≤ step + |N12 e_1| (with no
    switching part, step = 0, the band is 0 and is only approached: then e_y → 0)."""
    law = ReachingLaw(a, step)
    run = simulate_error(N, 1, law, [0.5, 1.0, -1.0], 300, decouple=True)
    e1 = np.array([1.0, -1.0])
    for k in range(0, 301, 50):
        assert np.allclose(run.e1[k], e1, atol=1e-12)
        e1 = np.linalg.matrix_power(N[1:, 1:], 50) @ e1
    if step == 0:
        assert np.max(np.abs(run.ey[250:])) <= 1e-10
        return
    assert run.reached is not None
    band = law.band(np.max(run.delta[run.reached:]))  # δ = sup of |d| from reaching on
    assert np.max(np.abs(run.ey[run.reached:])) <= band * (1 + 1e-9) + SLACK
    assert np.max(np.abs(run.ey[250:])) <= law.band(np.max(run.delta[249:])) * (1 + 1e-9) + SLACK


@given(error_blocks(), st.sampled_from([0.0, 0.3]), st.sampled_from([1e-3, 1e-2]))
def test_coupled_law_ends_in_the_proved_ultimate_bounds(N, a, step):
    """c = 0 (the thesis' Γ = [Γ1; 0]): under small gain, the tail of a long run lies within
    limsup |e_y| ≤ step/(1 − κ) and limsup ‖e_1‖∞ ≤ g·that."""
    law = ReachingLaw(a, step)
    ub = ultimate_bound(N, 1, law, decouple=False)
    assume(ub.small_gain)
    run = simulate_error(N, 1, law, [0.3, 0.2, -0.1], 3000)
    tail = slice(2700, None)
    assert np.max(np.abs(run.ey[tail])) <= ub.band * (1 + 1e-6) + 1e-12
    assert np.max(np.abs(run.e1[tail])) <= ub.e1 * (1 + 1e-6) + 1e-12


@given(error_blocks(), st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1))
def test_the_injection_realises_the_law_on_e_y(N, ey, e1a, e1b):
    law = ReachingLaw(0.4, 0.01)
    e = np.array([ey, e1a, e1b])
    nxt = N @ e + error_injection(N, 1, law, False, e[:1])
    assert nxt[0] == pytest.approx(float(law.next(ey, N[0, 1:] @ e[1:])), abs=1e-12)
    assert np.allclose(nxt[1:], N[1:] @ e, atol=1e-12)


# ------------------------------------------------------------------ discrete designs
@st.composite
def planted_unknown_input(draw):
    """A planted system (4.1) with r̃ = 1, p = 2 and a scalar planted N22 = k/4 (inside or
    outside the unit disk), integer blocks (``replication.families.unknown_input.from_blocks``)."""
    n22 = draw(st.integers(-6, 6)) / 4
    C = np.hstack([np.zeros((2, 1)), np.eye(2)])  # x1 (the planted P2 = [1 0 0]) is not measured
    blocks = dict(C=C, Eg=draw(int_matrices(2, 2, -2, 2)), N22=[[n22]], J2=draw(int_matrices(1, 2, -2, 2)) / 4,
                  A_rest=draw(int_matrices(2, 3, -2, 2)) / 4, D_rest=draw(int_matrices(2, 1, -2, 2)),
                  B=draw(int_matrices(3, 1, -2, 2)))
    try:
        return unknown_input.from_blocks(**blocks)
    except (ValueError, InvalidSystem):
        reject()


@given(planted_unknown_input())
def test_discrete_designs_agree_with_the_direct_oracle(pl):
    s = pl.system
    sol = direct.unknown_input_direct(s, pl.r_tilde)
    n22_fixed = not any(np.max(np.abs(B)) > 1e-9 * sol.scale for B in sol.N22_directions)
    assume(not (n22_fixed and abs(abs(float(sol.N0[1:, 1:][0, 0])) - 1) < 1e-6))
    dom = Domain(0.1)
    try:
        dd = discrete.design(SPECS["unknown-input"], s, dom)
    except ObserverDoesNotExist:
        assert sol.schur_n22_exists(pl.r_tilde) is False  # the direct oracle with the discrete region
        return
    assert sol.schur_n22_exists(pl.r_tilde) is True
    d = dd.design
    # Theorem 1's equations recomputed here (not by residuals()): P A − N P − J C, P D, H − P B
    P = s.L - d.E @ s.C
    for R in (P @ s.A - d.N @ P - d.J @ s.C, P @ s.D, d.H - P @ s.B):
        assert np.max(np.abs(R)) <= 1e-8 * max(1.0, np.max(np.abs(s.A)), np.max(np.abs(d.J)))
    assert np.max(np.abs(d.n22_eigenvalues)) < 1 and dd.n22.stable


def test_discrete_design_of_the_sampled_pmsm_places_n22_inside_the_disk():
    from replication.examples import ch4_design

    h = 0.5
    ds, zs = sample_system(ch4_design.system(), h)
    dd = discrete.design(SPECS["unknown-input"], ds, Domain(h), poles=[np.exp(-0.15 * h)])
    assert dd.design.n22_eigenvalues[0] == pytest.approx(np.exp(-0.15 * h), rel=1e-9)
    assert max(dd.design.residuals().values()) < 1e-10 and dd.domain.dt == h


def test_discrete_design_refuses_what_has_no_discrete_form():
    from replication.examples import ch3_neutral, ch4_design

    with pytest.raises(InvalidSystem, match="no discrete form"):
        discrete.design(SPECS["neutral"], ch3_neutral.system(), Domain(0.1))
    with pytest.raises(InvalidSystem, match="continuous"):
        discrete.design(SPECS["unknown-input"], ch4_design.system(), CONTINUOUS)
    with pytest.raises(InvalidSystem, match="inside the unit disk"):
        discrete.design(SPECS["unknown-input"], sample_system(ch4_design.system(), 0.5)[0], Domain(0.5), poles=[-1.15])
