"""Appendix B (similarity transformations, the controllable and observable decompositions,
minimal realisations): every claim recomputed and decided, the verdicts shown to follow the
formulas and the data (monkeypatched corrections flip them), the counterexamples re-checked
by hand, and hypothesis properties of the decompositions checked with tools independent of
the module's own (sympy Matrix algebra, numpy transfer functions at complex points,
diagonalisability)."""
import collections

import numpy as np
import pytest
import sympy as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from replication import claims, linalg
from replication import realisation as rl
from replication.claims import ERRATUM, REPRODUCED
from replication.examples import appb
from replication.examples.appb import decompositions as dclaims
from replication.examples.appb import draws, printed, substitution
from replication.examples.appb import facts as appb_facts
from replication.examples.appb import minimality as mclaims
from replication.observers import luenberger
from replication.tolerances import SILENT_RTOL, STEER_RTOL

EXPECTED = {
    "appb.observer_requires_minimality": ERRATUM, "appb.gloss": REPRODUCED, "appb.minimal_iff_co": REPRODUCED,
    "appb.minimality_invariant": REPRODUCED, "appb.not_all_minimal": REPRODUCED, "appb.separation": REPRODUCED,
    "appb.io_behaviour": REPRODUCED, "appb.B5": ERRATUM, "appb.B6": ERRATUM, "appb.similar_T1": REPRODUCED,
    "appb.similar_T2": REPRODUCED, "appb.B7_B9": REPRODUCED, "appb.B10_structure": ERRATUM,
    "appb.B10_multi_input": ERRATUM, "appb.ctrb_subsystem_controllable": REPRODUCED,
    "appb.ctrb_subsystem_tf": REPRODUCED, "appb.dual_statement": REPRODUCED, "appb.B11_B13": ERRATUM,
    "appb.B14_structure": ERRATUM, "appb.B14_multi_output": ERRATUM, "appb.obsv_subsystem_observable": REPRODUCED,
    "appb.obsv_subsystem_tf": REPRODUCED, "appb.minimal_from_any": REPRODUCED,
}
KINDS = {"appb.observer_requires_minimality": "false statement", "appb.B5": "typo", "appb.B6": "typo",
         "appb.B10_structure": "typo", "appb.B10_multi_input": "false statement", "appb.B11_B13": "false statement",
         "appb.B14_structure": "typo", "appb.B14_multi_output": "false statement"}
#: transfer functions evaluated in floating point at |s| ~ 1 agree to this relative accuracy
#: (integer data of size <= 2 hidden by unimodular bases: condition numbers of sI - A stay below
#: ~1e6, so rounding gives ~1e-10 at worst; a genuinely different transfer function differs by O(1))
TF_RTOL = 1e-8
DRAWN = collections.defaultdict(collections.Counter)


def teardown_module(module):
    for what, c in sorted(DRAWN.items()):
        print(f"\n[test_appb] {what}: {dict(sorted(c.items()))}")


@pytest.fixture(scope="module")
def appb_run(appb_chapter):
    res = appb_chapter.result  # the session's run (tests/conftest.py), shared with test_counterexamples
    print(f"\n[test_appb] seeded sample: {res.data['distribution']}")
    return res, {v.id: v for v in appb_chapter.verdicts}


def _decide(claim_id: str, rc) -> str:
    claim = next(c for c in claims.load("appb") if c.id == claim_id)
    return claims.decide(claim, rc).verdict


# ------------------------------------------------------------------ the claims
def test_every_claim_is_recomputed_and_decided_as_expected(appb_run):
    res, ver = appb_run
    assert res.chapter == "appb" and set(ver) == set(EXPECTED) == set(res.recomputed)
    assert {k: v.verdict for k, v in ver.items()} == EXPECTED
    assert {k: v.erratum_kind for k, v in ver.items() if v.verdict == ERRATUM} == KINDS


def test_non_reproduced_verdicts_carry_notes_and_every_claim_an_erratum_kind(appb_run):
    _, ver = appb_run
    for c in claims.load("appb"):
        assert c.id.startswith("appb.") and c.printed == "holds" and c.erratum_kind in claims.ERRATUM_KINDS, c.id
    for v in ver.values():
        if v.verdict != REPRODUCED:
            assert v.note and v.note.strip(), v.id


def test_the_seeded_sample_covers_every_hypothesis(appb_run):
    """Multi-input and multi-output systems with 0 < r < n, every rank 0..n-1, and both outcomes of (B.13a)."""
    res, _ = appb_run
    facts = res.data["facts"]
    assert len(facts) == draws.N_SYSTEMS
    ranks = {(f.drawn.dims[0], f.rc) for f in facts}
    assert all((n, r) in ranks for n in range(1, 6) for r in range(n)), ranks
    assert sum(1 for f in facts if f.drawn.dims[1] > 1 and 0 < f.rc < f.drawn.dims[0]) >= 20
    assert sum(1 for f in facts if f.drawn.dims[2] > 1 and 0 < f.ro < f.drawn.dims[0]) >= 20
    outcomes = collections.Counter(f.block_diagonal for f in facts if f.obsv)
    assert outcomes[True] >= 20 and outcomes[False] >= 20, outcomes
    again = appb.draw_systems()
    assert all(np.array_equal(getattr(f.drawn, k), getattr(g, k)) for f, g in zip(facts, again) for k in "ABC")


# ------------------------------------------------------------------ (B.4)-(B.6), by simulation
def test_b5_by_simulation_not_by_algebra():
    """x(t) of (B.1) by solve_ivp; x_hat = T1^-1 x must satisfy the corrected (B.5), not the printed one."""
    from scipy.integrate import solve_ivp

    A = np.array([[0.0, 1, 0], [0, 0, 1], [-1, -2, -3]])
    B = np.array([[0.0], [1], [2]])
    T = np.array([[1.0, 2, 0], [0, 1, 1], [1, 0, 1]])
    Ti = np.linalg.inv(T)
    u = lambda t: np.array([np.sin(t)])
    sol = solve_ivp(lambda t, x: A @ x + B @ u(t), (0, 1), [1.0, -1.0, 0.5], rtol=1e-12, atol=1e-12, dense_output=True)
    t = 0.6
    xhat, xhat_dot = Ti @ sol.sol(t), Ti @ (A @ sol.sol(t) + B @ u(t))  # d/dt (T1^-1 x)
    corrected = Ti @ A @ T @ xhat + Ti @ B @ u(t)
    printed = T @ A @ Ti @ xhat + Ti @ B @ u(t)
    assert np.allclose(xhat_dot, corrected, rtol=1e-12, atol=1e-12)
    assert np.max(np.abs(xhat_dot - printed)) > 0.1


def test_b5_and_b6_verdicts_follow_the_printed_formulas(monkeypatch):
    assert _decide("appb.B5", appb.symbolic_claims()["appb.B5"]) == ERRATUM
    monkeypatch.setattr(substitution, "printed_b5", lambda A, B, T: (T.inv() * A * T, T.inv() * B))
    monkeypatch.setattr(substitution, "printed_b6", lambda C, D, T: (C * T, sp.zeros(1, 1)))
    rc = appb.symbolic_claims()
    assert _decide("appb.B5", rc["appb.B5"]) == REPRODUCED and _decide("appb.B6", rc["appb.B6"]) == REPRODUCED
    # a wrong u-coefficient is caught too
    monkeypatch.setattr(substitution, "printed_b5", lambda A, B, T: (T.inv() * A * T, T * B))
    assert _decide("appb.B5", appb.symbolic_claims()["appb.B5"]) == ERRATUM


def test_similar_realisations_verdicts_follow_the_formulas(monkeypatch):
    swapped = lambda A, B, C, D, T, which: (T * A * T.inv(), T.inv() * B, C * T, D) if which == "T1" else \
        (T.inv() * A * T, T * B, C * T.inv(), D)
    monkeypatch.setattr(substitution, "printed_similar", swapped)
    rc = appb.symbolic_claims()
    assert rc["appb.similar_T1"].value is False and rc["appb.similar_T2"].value is False


# ------------------------------------------------------------------ the verdicts follow the data
def test_b13_verdict_follows_the_printed_block_pattern(appb_run, monkeypatch):
    res, _ = appb_run
    facts = res.data["facts"]
    assert _decide("appb.B11_B13", dclaims._b11_b13_claim(facts)) == ERRATUM
    monkeypatch.setattr(dclaims, "B13A_ZERO_BLOCKS", ("upper right",))  # the corrected, lower block-triangular form
    assert _decide("appb.B11_B13", dclaims._b11_b13_claim(facts)) == REPRODUCED
    # only draws whose parts share no eigenvalue: (B.13a) as printed is then always attainable (Roth)
    monkeypatch.setattr(dclaims, "B13A_ZERO_BLOCKS", ("upper right", "lower left"))
    disjoint = [f for f in facts if f.obsv and not dclaims._common_eigenvalue(f.drawn)]
    assert len(disjoint) >= 20 and _decide("appb.B11_B13", dclaims._b11_b13_claim(disjoint)) == REPRODUCED


def test_b10_verdicts_follow_the_construction_and_the_inputs(appb_run, monkeypatch):
    res, _ = appb_run
    facts = res.data["facts"]
    single = [f for f in facts if f.drawn.dims[1] == 1]
    assert _decide("appb.B10_multi_input", dclaims._b10_multi_input_claim(facts)) == ERRATUM
    # no multi-input draws: nothing is shown, and the claim cannot be reproduced either
    assert _decide("appb.B10_multi_input", dclaims._b10_multi_input_claim(single)) not in (REPRODUCED, ERRATUM)
    # the corrected construction (r independent Krylov columns) in place of the printed one
    sample = [f.drawn for f in facts if f.drawn.dims[1] > 1 and 0 < f.rc < f.drawn.dims[0]][:12]
    monkeypatch.setattr(appb_facts, "b10_printed", lambda R, r: rl.ctrb_pivot_T(R)[0])
    refacts = [appb.analyse(d, np.random.default_rng(i)) for i, d in enumerate(sample)]
    assert _decide("appb.B10_multi_input", dclaims._b10_multi_input_claim(refacts)) == REPRODUCED


def test_b14_verdict_follows_the_printed_matrix(appb_run, monkeypatch):
    res, _ = appb_run
    sample = [f.drawn for f in res.data["facts"] if f.drawn.dims[2] == 1 and 0 < f.ro < f.drawn.dims[0]][:12]
    facts = [appb.analyse(d, np.random.default_rng(i)) for i, d in enumerate(sample)]
    assert _decide("appb.B14_structure", dclaims._b14_structure_claim(facts)) == ERRATUM
    as_printed = printed.b14_printed
    monkeypatch.setattr(appb_facts, "b14_printed", lambda R, r: as_printed(R, r).convert_to(rl.QQ).inv())
    facts = [appb.analyse(d, np.random.default_rng(i)) for i, d in enumerate(sample)]
    assert _decide("appb.B14_structure", dclaims._b14_structure_claim(facts)) == REPRODUCED


def test_minimality_verdict_follows_the_order(appb_run):
    """A wrong minimal order (n for every system) must break 'minimal iff controllable and observable'."""
    res, _ = appb_run
    import dataclasses

    lied = [dataclasses.replace(f, order=f.drawn.dims[0]) for f in res.data["facts"]]
    assert mclaims._minimal_iff_claim(lied).value is False


# ------------------------------------------------------------------ the counterexamples, by hand
def test_b13_counterexample_is_a_jordan_block(appb_run):
    res, _ = appb_run
    text = res.recomputed["appb.B11_B13"].counterexample
    bad = appb_facts.smallest([f for f in res.data["facts"] if f.obsv and not f.block_diagonal])
    A = sp.Matrix(bad.drawn.A.tolist())
    assert bad.drawn.dims[0] == 2 and not A.is_diagonalizable() and "not even diagonalisable" in text
    # n = 2, rank O = 1: a block-diagonal form with 1x1 blocks would diagonalise A
    assert bad.ro == 1


def test_observer_counterexample_really_observes():
    d = draws.TRIVIAL
    obs = luenberger.design(d.A.astype(float), d.C.astype(float), B=d.B.astype(float), poles=[-1.0])
    assert np.allclose(obs.F, [[-1.0]]) and not d.B.any()


def test_gloss_tolerances_are_not_vacuous():
    """An unreachable target is missed by O(1): the steering check can fail."""
    A = np.array([[-1.0, 0.0], [0.0, -2.0]])
    B = np.array([[1.0], [1.0]])
    assert rl.steer_miss(A, B, np.zeros(2), np.array([1.0, -1.0]), mclaims.T1_STEER) <= STEER_RTOL
    A2 = np.array([[-1.0, 0.0], [0.0, -1.0]])  # two equal modes, one input: not controllable
    assert linalg.rank_decision(rl.gramian(A2, B, 1.0)).rank == 1
    # Definition B 2.3: x(0) = e1 spans ker O(C, A) of this double integrator seen through its velocity
    d = appb.Drawn("x", np.array([[0, 1], [0, 0]]), np.array([[0], [1]]), np.array([[0, 1]]))
    assert mclaims.silent_output(d) <= SILENT_RTOL


# ------------------------------------------------------------------ hypothesis: the decompositions
@st.composite
def small_systems(draw):
    """(A, B, C) with small integer entries, n <= 4, m, p <= 3; three quarters of them built
    uncontrollable or unobservable (a zero block; "shared mode": with an observable and an unobservable
    diagonal entry equal) and hidden by a unit-triangular change of basis."""
    n, m, p = draw(st.integers(1, 4)), draw(st.integers(1, 3)), draw(st.integers(1, 3))
    ints = lambda r, c, lo=-2, hi=2: np.array(draw(st.lists(st.integers(lo, hi), min_size=r * c, max_size=r * c)),
                                              dtype=np.int64).reshape(r, c)
    A, B, C = ints(n, n), ints(n, m), ints(p, n)
    shape = draw(st.sampled_from(["generic", "uncontrollable", "unobservable", "shared mode"]))
    k = draw(st.integers(0, n - 1))
    if shape == "uncontrollable":
        A[k:, :k], B[k:] = 0, 0
    elif shape == "unobservable":
        A[:k, k:], C[:, k:] = 0, 0
    elif shape == "shared mode" and n >= 2:  # unobservable, with a mode of the observable block repeated
        k = max(k, 1)
        A[:k, k:], C[:, k:] = 0, 0
        A[n - 1, n - 1] = A[0, 0]
        A[k:, :k] = np.tril(A[k:, :k])
    L = np.tril(ints(n, n, -1, 1), -1) + np.eye(n, dtype=np.int64)
    Li = np.rint(np.linalg.inv(L)).astype(np.int64)
    assert np.array_equal(L @ Li, np.eye(n, dtype=np.int64))
    return appb.Drawn(shape, L @ A @ Li, L @ B, C @ Li)


def _sym(M) -> sp.Matrix:
    return M.to_Matrix() if hasattr(M, "to_Matrix") else sp.Matrix(np.asarray(M).tolist())


def _ctrb_rank(A: sp.Matrix, B: sp.Matrix) -> int:
    n = A.shape[0]
    return sp.Matrix.hstack(*[A ** k * B for k in range(n)]).rank() if n else 0


def _tf_at(A, B, C, s) -> np.ndarray:
    A, B, C = (np.array(M.tolist(), dtype=float).reshape(M.shape) for M in (A, B, C))
    return C @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B) if A.size else np.zeros((C.shape[0], B.shape[1]))


def _same_tf_numeric(R1, R2) -> bool:
    for s in (0.37 + 1.1j, -0.8 + 0.45j, 1.3 - 0.6j):
        g1, g2 = _tf_at(*R1, s), _tf_at(*R2, s)
        if not np.allclose(g1, g2, rtol=TF_RTOL, atol=TF_RTOL * max(1.0, np.abs(g1).max(initial=0))):
            return False
    return True


@settings(max_examples=40, deadline=None)
@given(small_systems())
def test_controllable_decomposition(d):
    """(B.7)-(B.10) corrected: T^-1 A T has a zero lower-left block, T^-1 B a zero lower block, the
    leading r x r subsystem is controllable and has the transfer function of (A, B, C)."""
    A, B, C = (sp.Matrix(M.tolist()) for M in (d.A, d.B, d.C))
    T, r = rl.ctrb_pivot_T(d.realisation())
    T = _sym(T)
    DRAWN["(m, rank C(A, B)) drawn"][(d.dims[1], r)] += 1
    assert r == _ctrb_rank(A, B) and T.det() != 0
    Ab, Bb, Cb = T.inv() * A * T, T.inv() * B, C * T
    assert Ab[r:, :r].is_zero_matrix and Bb[r:, :].is_zero_matrix
    assert _ctrb_rank(Ab[:r, :r], Bb[:r, :]) == r
    assert _same_tf_numeric((Ab[:r, :r], Bb[:r, :], Cb[:, :r]), (A, B, C))


@settings(max_examples=40, deadline=None)
@given(small_systems())
def test_printed_b10_is_square_only_for_one_input(d):
    """(B.10) as printed has r m + n - r columns; for m = 1 it is nonsingular and gives (B.9)."""
    R = d.realisation()
    n, m, _ = d.dims
    r = _ctrb_rank(*(sp.Matrix(M.tolist()) for M in (d.A, d.B)))
    T = _sym(printed.b10_printed(R, r))
    DRAWN["(m, rank C(A, B)) for (B.10)"][(m, r)] += 1
    assert T.shape == (n, r * m + n - r)
    assert (T.shape[0] == T.shape[1]) == (m == 1 or r == 0)
    if m == 1:
        A, B = sp.Matrix(d.A.tolist()), sp.Matrix(d.B.tolist())
        assert T.det() != 0 and (T.inv() * A * T)[r:, :r].is_zero_matrix and (T.inv() * B)[r:, :].is_zero_matrix


@settings(max_examples=40, deadline=None)
@given(small_systems())
def test_observable_decomposition(d):
    """(B.11)-(B.14) corrected: T^-1 A T has a zero upper-right block, C T a zero right block, the leading
    subsystem is observable with the same transfer function; for p = 1, (B.14) is T^-1."""
    A, B, C = (sp.Matrix(M.tolist()) for M in (d.A, d.B, d.C))
    T, r = rl.obsv_pivot_T(d.realisation())
    T = _sym(T)
    DRAWN["(p, rank O(C, A)) drawn"][(d.dims[2], r)] += 1
    assert r == _ctrb_rank(A.T, C.T)
    Ab, Bb, Cb = T.inv() * A * T, T.inv() * B, C * T
    assert Ab[:r, r:].is_zero_matrix and Cb[:, r:].is_zero_matrix
    assert _ctrb_rank(Ab[:r, :r].T, Cb[:, :r].T) == r
    assert _same_tf_numeric((Ab[:r, :r], Bb[:r, :], Cb[:, :r]), (A, B, C))
    if d.dims[2] == 1:
        P = _sym(printed.b14_printed(d.realisation(), r))
        Ap, Cp = P * A * P.inv(), C * P.inv()
        assert Ap[:r, r:].is_zero_matrix and Cp[:, r:].is_zero_matrix


def _shared_mode(A: sp.Matrix, C: sp.Matrix) -> bool:
    """Do the unobservable modes (A restricted to ker O) and the others share an eigenvalue?"""
    n, s = A.shape[0], sp.Symbol("s")
    O = sp.Matrix.vstack(*[C * A ** k for k in range(n)])
    N = sp.Matrix.hstack(*O.nullspace())
    M = (N.T * N).inv() * N.T * A * N  # A N = N M
    chi_u = M.charpoly(s).as_expr()
    chi_o = sp.cancel(A.charpoly(s).as_expr() / chi_u)
    return sp.gcd(chi_o, chi_u).has(s)


@settings(max_examples=40, deadline=None)
@given(small_systems())
def test_block_diagonal_form_exists_exactly_when_roth_allows(d):
    """block_diagonal_T: a returned T really block-diagonalises; None only with a shared eigenvalue;
    for n = 2 and rank O = 1, it exists iff A is diagonalisable (an independent criterion)."""
    A, C = sp.Matrix(d.A.tolist()), sp.Matrix(d.C.tolist())
    r = _ctrb_rank(A.T, C.T)
    T = rl.block_diagonal_T(d.realisation())
    DRAWN["(n, rank O, block-diagonal (B.13a) exists)"][(d.dims[0], r, T is not None)] += 1
    if T is not None:
        T = _sym(T)
        Ab = T.inv() * A * T
        assert Ab[:r, r:].is_zero_matrix and Ab[r:, :r].is_zero_matrix and (C * T)[:, r:].is_zero_matrix
    else:
        assert r < d.dims[0] and _shared_mode(A, C)
    if d.dims[0] == 2 and r == 1:
        assert (T is not None) == A.is_diagonalizable()


@st.composite
def two_state_unobservable(draw):
    """n = 2 with rank O(C, A) = 1 by construction (C = [c 0], A lower triangular in hidden
    coordinates), entries drawn so that repeated eigenvalues are frequent."""
    a, b, c = (draw(st.integers(-2, 2)) for _ in range(3))
    a2 = draw(st.sampled_from([a, a, draw(st.integers(-2, 2))]))
    cc = draw(st.sampled_from([-2, -1, 1, 2]))
    q = draw(st.integers(-2, 2))
    A0, C0 = np.array([[a, 0], [b, a2]]), np.array([[cc, 0]])
    L, Li = np.array([[1, 0], [q, 1]]), np.array([[1, 0], [-q, 1]])
    return appb.Drawn("2x2", L @ A0 @ Li, L @ np.array([[1], [c]]), C0 @ Li)


@settings(max_examples=60, deadline=None)
@given(two_state_unobservable())
def test_b13a_for_two_states_is_diagonalisability(d):
    """n = 2, rank O = 1: (B.13a) with 1x1 blocks needs T^-1 A T diagonal, so it exists iff A is
    diagonalisable (and then an eigenvector outside ker O completes the unobservable one)."""
    A, C = sp.Matrix(d.A.tolist()), sp.Matrix(d.C.tolist())
    assert _ctrb_rank(A.T, C.T) == 1
    T = rl.block_diagonal_T(d.realisation())
    DRAWN["n = 2, rank O = 1: (diagonalisable, block-diagonal (B.13a) found)"][(A.is_diagonalizable(), T is not None)] += 1
    assert (T is not None) == A.is_diagonalizable()


@settings(max_examples=30, deadline=None)
@given(small_systems())
def test_minimal_realisation_order_and_transfer_function(d):
    """The reduced realisation has the order of the transfer function (Hankel rank), is controllable and
    observable, and has the same transfer function; for SISO the order is the reduced degree."""
    R = d.realisation()
    mini, k = rl.minimal_realisation(R)
    Am, Bm, Cm = (_sym(M) for M in mini)
    A, B, C = (sp.Matrix(M.tolist()) for M in (d.A, d.B, d.C))
    n = d.dims[0]
    markov = [C * A ** i * B for i in range(2 * n)]
    H = sp.Matrix.vstack(*[sp.Matrix.hstack(*markov[i:i + n]) for i in range(n)])
    DRAWN["(n, minimal order)"][(n, k)] += 1
    assert k == H.rank() == rl.hankel_rank(R)
    assert _ctrb_rank(Am, Bm) == k and _ctrb_rank(Am.T, Cm.T) == k
    assert _same_tf_numeric((Am, Bm, Cm), (A, B, C))
    if d.dims[1] == d.dims[2] == 1:
        s = sp.Symbol("s")
        G = sp.cancel((C * (s * sp.eye(n) - A).inv() * B)[0])
        assert sp.degree(sp.denom(G), s) == k == rl.siso_degree(R)


@settings(max_examples=30, deadline=None)
@given(small_systems(), st.lists(st.integers(-2, 2), min_size=16, max_size=16))
def test_similarity_keeps_ranks_and_transfer_function(d, entries):
    n = d.dims[0]
    T = sp.Matrix(n, n, entries[: n * n]) + 3 * sp.eye(n)
    assume(T.det() != 0)
    DRAWN["similarity: (n, rank C, rank O)"][(n, _ctrb_rank(sp.Matrix(d.A.tolist()), sp.Matrix(d.B.tolist())),
                                              _ctrb_rank(sp.Matrix(d.A.tolist()).T, sp.Matrix(d.C.tolist()).T))] += 1
    A, B, C = (sp.Matrix(M.tolist()) for M in (d.A, d.B, d.C))
    Rs = rl.transform(rl.qq(T), d.realisation())
    As, Bs, Cs = (_sym(M) for M in Rs)
    assert _ctrb_rank(As, Bs) == _ctrb_rank(A, B) and _ctrb_rank(As.T, Cs.T) == _ctrb_rank(A.T, C.T)
    assert rl.same_tf(Rs, d.realisation()) and _same_tf_numeric((As, Bs, Cs), (A, B, C))


def test_same_tf_detects_a_different_transfer_function():
    d = appb.Drawn("x", np.array([[0, 1], [-2, -3]]), np.array([[0], [1]]), np.array([[1, 0]]))
    e = appb.Drawn("x", np.array([[0, 1], [-2, -3]]), np.array([[0], [1]]), np.array([[1, 1]]))
    assert rl.same_tf(d.realisation(), d.realisation()) and not rl.same_tf(d.realisation(), e.realisation())
