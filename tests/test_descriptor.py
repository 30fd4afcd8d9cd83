"""Chapter 6: the design on random descriptor systems, Theorem 2 as printed vs corrected,
the Corollaries, the choice of A_u, and §6.4."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from replication import direct, random_systems
from replication.errors import InvalidSystem, ObserverDoesNotExist
from replication.examples import ch6_seventh_order as ch6
from replication.observers import descriptor
from replication.observers import descriptor_corollaries as cor
from replication.systems import DescriptorSystem

from strategies import descriptor_systems, same_spectrum, stable_poles


def theorem1_residuals(s, d):
    """(6.16)–(6.18) recomputed here, independently of residuals()."""
    return [d.N @ d.P @ s.E + d.J @ s.C - d.P @ s.A, d.H - d.P @ s.B, d.P @ s.E + d.M @ s.C - s.L]


@given(descriptor_systems(), st.data())
def test_design_satisfies_theorem1_or_no_observer_exists(case, data):
    s, rt = case
    c = {x.label: x.holds for x in descriptor.conditions(s)}
    dd = direct.descriptor_direct(s, rt)
    k = s.p - rt
    poles = data.draw(stable_poles(k)) if k and data.draw(st.booleans()) else None
    try:
        d = descriptor.design(s, poles=poles)
    except ObserverDoesNotExist as exc:
        # the design names the deciding condition it evaluated, which fails, and conditions() agrees
        assert exc.condition.decides and not exc.condition.holds and exc.condition.label in ("(6.48)", "(6.52)")
        assert not c[exc.condition.label]
        assert not (c["(6.48)"] and c["(6.52)"])
        assert dd.hurwitz_n22_exists(rt) in (False, None)
        return
    except InvalidSystem as exc:
        assert "fixed modes" in str(exc) or "place_poles" in str(exc)
        return
    scale = max(1.0, np.abs(s.A).max(), np.abs(s.L).max(), np.abs(d.N).max())
    for R in theorem1_residuals(s, d):
        assert np.max(np.abs(R), initial=0) <= 1e-9 * scale
    assert np.all(np.real(d.n22_eigenvalues) < 0)
    if poles is not None:
        assert same_spectrum(d.n22_eigenvalues, poles, 1e-6)
    assert dd.solvable and dd.hurwitz_n22_exists(rt) in (True, None)


@given(descriptor_systems())
def test_reduced_forms_agree_and_the_printed_ones_do_not_always(case):
    """(6.23) ⇔ rank [Σ; Ψ2] = rank Σ ⇔ direct solvability; given (6.23), the corrected
    (6.24) ⇔ (6.52).  The printed (6.24) implies nothing beyond (6.23): it holds iff (6.23) does."""
    s, rt = case
    c = {x.label: x.holds for x in descriptor.conditions(s)}
    assert c["(6.23)"] == c["(6.48)"] == direct.descriptor_direct(s, rt).solvable
    assert c["(6.24)"] == c["(6.23)"]  # the [L2 0] row removes s: (6.24) as printed is (6.23)
    if c["(6.23)"]:
        assert c["(6.24) corrected"] == c["(6.52)"]


def test_printed_theorem2_counterexample_from_the_report_is_genuine():
    """Every printed condition holds, yet no Hurwitz N22 exists (checked directly)."""
    camp = ch6.theorem_campaign(count=80)
    cex = ch6._smallest(camp["bad"]["iff"])
    assert cex, "the campaign should find systems where printed Theorem 2 is wrong"
    s = cex[0]
    c = {x.label: x.holds for x in descriptor.conditions(s)}
    assert c["(6.23)"] and c["(6.24)"] and not c["(6.52)"]
    from replication.observers.partition import partition_L

    rt = partition_L(s.L, s.C).r_tilde
    assert direct.descriptor_direct(s, rt).hurwitz_n22_exists(rt) is False
    with pytest.raises(ObserverDoesNotExist, match=r"\(6\.24\)") as exc:
        descriptor.design(s)
    assert exc.value.condition.label == "(6.52)"


def test_a_hand_made_counterexample_to_printed_theorem2():
    """w' = w (unstable, unmeasured), y = d (the unknown input), z = w: nothing can estimate w,
    but (6.23) and (6.24) as printed hold."""
    s = DescriptorSystem.from_matrices(E=[[1, 0]], A=[[1, 0]], B=[[0]], C=[[0, 1]], L=[[1, 0]])
    c = {x.label: x for x in descriptor.conditions(s, exact=True)}
    assert c["(6.23)"].holds and c["(6.24)"].holds and c["(6.24)"].exact_holds
    assert not c["(6.24) corrected"].holds and not c["(6.52)"].holds
    with pytest.raises(ObserverDoesNotExist) as exc:
        descriptor.design(s)
    assert "(6.24) holds as printed" in str(exc.value) and exc.value.condition.label == "(6.52)"


@settings(max_examples=25)
@given(st.integers(1, 3), st.integers(1, 2), st.integers(0, 2**31), st.sampled_from([1, 2, 3]), st.booleans())
def test_corollaries_printed_and_corrected_against_existence(n, q, seed, case, deficient):
    rng = np.random.default_rng(seed)
    r = int(rng.integers(q, n + q + 1))
    s = random_systems.unknown_input(rng, n, q, r, case, w_deficient=deficient and case < 3)
    if s is None:
        return
    c = {x.label: x.holds for x in descriptor.conditions(s)}
    exists = c["(6.48)"] and c["(6.52)"]
    if case == 1:
        assert not cor.corollary1_printed(s)[1].holds  # (6.59) can never hold
    if case == 2:
        assert not cor.corollary2_printed(s)[1].holds  # (6.66) can never hold
    if case < 3:
        assert all(x.holds for x in cor.corrected_special_case_1_2(s)) == exists
    else:
        assert all(x.holds for x in cor.corollary3_printed(s)) == exists


def test_special_case_1_counterexample_has_an_observer():
    """Corollary 1 as printed says no observer; one exists and satisfies Theorem 1."""
    s = DescriptorSystem.from_unknown_input(Abar=[[-1]], B=[[1]], D=[[0]], Cbar=[[2]], W=[[2]], L=np.eye(2))
    assert cor.applies(s)["case1"]
    assert not all(x.holds for x in cor.corollary1_printed(s))
    assert all(x.holds for x in cor.corrected_special_case_1_2(s))
    d = descriptor.design(s)
    assert max(d.residuals().values()) < 1e-12 and np.all(d.n22_eigenvalues.real < 0)


def test_design_does_not_depend_on_the_solution_of_A_equals_E_Au():
    s = ch6.system()
    d0 = descriptor.design(s, sliding_gain=0.3)
    for seed in (5, 6):
        Y = np.random.default_rng(seed).standard_normal((7, 7))
        d1 = descriptor.design(s, sliding_gain=0.3, Au_free=Y)
        assert np.allclose(s.E @ d1.Au, s.A, atol=1e-12)
        for k in ("N", "J", "H", "M", "P", "F22", "G2", "F21", "G1"):
            assert np.allclose(getattr(d0, k), getattr(d1, k), atol=1e-9), k


def test_6_4_design_and_exact_values():
    s = ch6.system()
    d = descriptor.design(s, sliding_gain=0.3)
    assert np.allclose(d.N_blocks, [[0, 0], [-4 / 7, -1]], atol=1e-12)
    assert max(d.residuals().values()) < 1e-12
    ex = descriptor.exact_design(s)
    import sympy as sp

    assert ex["F21"] == sp.Matrix([[sp.Rational(-4, 7)]]) and ex["J"] == sp.Matrix([[0, 0, 0], [-2, -4, -2]])
    # §6.4 uses a general 4×7 E, not [I 0]: the special cases do not apply to it
    with pytest.raises(InvalidSystem, match=r"E = \[I_n 0\]"):
        cor.applies(s)


def test_descriptor_standing_assumptions():
    with pytest.raises(InvalidSystem, match="Rank\\(E\\)"):
        DescriptorSystem.from_matrices(E=[[1, 0], [2, 0]], A=[[1, 0], [0, 1]], B=[[1], [0]], C=[[1, 0]], L=[[0, 1]])
    with pytest.raises(InvalidSystem, match="r >= q"):
        DescriptorSystem.from_unknown_input(Abar=[[1]], B=[[1]], D=[[1, 0]], Cbar=[[1]], W=[[1, 1]], L=[[1, 0, 0]])
