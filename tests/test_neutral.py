"""Chapter 3: the design on random neutral systems, Theorem 2's equivalences, and §3.4."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from replication import direct
from replication.errors import InvalidSystem, ObserverDoesNotExist
from replication.examples import ch3_neutral
from replication.observers import neutral
from replication.systems import NeutralSystem

from strategies import neutral_systems, same_spectrum, stable_poles


def theorem1_residuals(sys_, d):
    """(3.16)–(3.19) recomputed here from the definitions (3.5), independently of residuals()."""
    n = sys_.n
    E = np.hstack([sys_.E, np.zeros((n, n))])
    A = np.hstack([sys_.A, np.zeros((n, n))])
    Ad = np.hstack([sys_.Ad, sys_.F])
    C = np.hstack([sys_.C, np.zeros((sys_.r, n))])
    L = np.hstack([sys_.L, np.zeros((sys_.p, n))])
    return [d.N @ d.P @ E + d.J @ C - d.P @ A, d.Jd @ C - d.P @ Ad, d.H - d.P @ sys_.B, d.P @ E + d.M @ C - L]


@given(neutral_systems(), st.data())
def test_design_satisfies_theorem1_or_no_observer_exists(case, data):
    sys_, rt = case
    conds = {c.label: c for c in neutral.conditions(sys_)}
    dsol = direct.neutral_direct(sys_, rt)
    k = sys_.p - rt
    poles = data.draw(stable_poles(k)) if k and data.draw(st.booleans()) else None
    try:
        d = neutral.design(sys_, poles=poles)
    except ObserverDoesNotExist as exc:
        # the design names the deciding condition it evaluated, which fails, and conditions() agrees
        assert exc.condition.decides and not exc.condition.holds and exc.condition.label in ("(3.41)", "(3.51)")
        assert not conds[exc.condition.label].holds
        assert not (conds["(3.41)"].holds and conds["(3.51)"].holds)
        assert dsol.hurwitz_n22_exists(rt) in (False, None)
        return
    except InvalidSystem as exc:  # a request the fixed modes cannot meet
        assert "fixed modes" in str(exc) or "place_poles" in str(exc)
        return
    scale = max(1.0, *(np.abs(M).max() for M in (sys_.A, sys_.Ad, sys_.F, sys_.L)))
    for R in theorem1_residuals(sys_, d):
        assert np.max(np.abs(R), initial=0) <= 1e-9 * scale * max(1, np.abs(d.N).max())
    assert np.all(np.real(d.n22_eigenvalues) < 0)
    if poles is not None:
        assert same_spectrum(d.n22_eigenvalues, poles, 1e-6)
    assert dsol.solvable and dsol.hurwitz_n22_exists(rt) in (True, None)


@given(neutral_systems())
def test_printed_conditions_agree_with_their_reduced_forms(case):
    """Theorem 2's proof: (3.24) ⇔ (3.42) ⇔ (3.41) ⇔ direct solvability; given those,
    (3.25) ⇔ (3.52) ⇔ (3.51)."""
    sys_, rt = case
    c = {x.label: x.holds for x in neutral.conditions(sys_)}
    assert c["(3.24)"] == c["(3.42)"] == c["(3.41)"] == direct.neutral_direct(sys_, rt).solvable
    if c["(3.41)"]:
        assert c["(3.25)"] == c["(3.52)"] == c["(3.51)"]


@settings(max_examples=15)
@given(neutral_systems(n_max=2))
def test_float_and_exact_decisions_agree(case):
    sys_, _ = case
    for c in neutral.conditions(sys_, exact=True):
        if c.exact_holds is not None:
            assert c.exact_holds == c.holds, c.one_line()


def test_design_does_not_depend_on_the_free_rows_of_Au(monkeypatch):
    sys_ = ch3_neutral.system()
    d0 = neutral.design(sys_, sliding_gain=0.3)
    real = neutral.descriptor_form

    def random_lower_rows(s, ops, L=None):
        out = real(s, ops, L)
        n = s.n
        out["Au"] = out["Au"].copy()
        out["Au"][n:] = np.random.default_rng(3).standard_normal((n, 2 * n))
        return out

    monkeypatch.setattr(neutral, "descriptor_form", random_lower_rows)
    d1 = neutral.design(sys_, sliding_gain=0.3)
    for k in ("N", "J", "Jd", "H", "M", "P", "F22", "G2"):
        assert np.allclose(getattr(d0, k), getattr(d1, k), atol=1e-12), k


def test_functional_not_in_form_3_9_is_transformed_and_mapped_back():
    base = ch3_neutral.system()
    L = np.array([[1.0, 1.0], [2.0, 1.0]])  # no row in the row space of C = [1 0], but [2 1] - [1 1] = [1 0] is
    sys_ = base.with_L(L)
    d = neutral.design(sys_, sliding_gain=0.3)
    assert d.r_tilde == 1 and not np.allclose(d.Q, np.eye(2))
    for R in theorem1_residuals(sys_, d):
        assert np.max(np.abs(R)) < 1e-12
    # the sliding variable K e is a combination of z that the output measures: K Qᵀ … = G C
    assert np.allclose(d.K @ sys_.L, d.G @ sys_.C)


def test_3_4_design_reproduces_the_printed_error_dynamics():
    d = neutral.design(ch3_neutral.system(), sliding_gain=0.3)
    assert np.allclose(d.N_blocks, [[0, 0], [4.5, -4]], atol=1e-12)
    assert d.fixed_modes == ((-4 + 0j),) or abs(d.fixed_modes[0] + 4) < 1e-12
    assert max(d.residuals().values()) < 1e-13


def test_no_observer_names_the_condition():
    # N22 fixed at an unstable value: change Ã so that F22 = +1 (p − r̃ = 1, G2 = 0)
    data = dict(ch3_neutral.DATA)
    data["A"] = [[-2, 3], [0.5, 1]]
    sys_ = NeutralSystem.from_matrices(**data)
    with pytest.raises(ObserverDoesNotExist, match=r"\(3\.25\)") as exc:
        neutral.design(sys_)
    assert exc.value.condition.label == "(3.51)" and not exc.value.condition.holds


def test_invalid_systems_are_refused_with_the_assumption():
    data = dict(ch3_neutral.DATA)
    with pytest.raises(InvalidSystem, match="Rank\\(C\\)"):
        NeutralSystem.from_matrices(**{**data, "C": [[0, 0]]})
    with pytest.raises(InvalidSystem, match="columns"):
        NeutralSystem.from_matrices(**{**data, "L": [[1, 0, 0]]})
    with pytest.raises(InvalidSystem, match="NaN"):
        NeutralSystem.from_matrices(**{**data, "A": [[float("nan"), 0], [0, 1]]})
    with pytest.raises(InvalidSystem, match="sliding_gain"):
        neutral.design(ch3_neutral.system(), sliding_gain=-1.0)
