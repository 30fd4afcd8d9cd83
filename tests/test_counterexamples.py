"""Issue 16, item 9: every counted false statement and data error names two independent
computations that agree, and every false statement's counterexample is re-checked here, from
the data of its witness, by code that does not go through the example that found it.

The chapters that have such errata are run once for this module (Chapters 3 and 6 and the
symbolic steps are the session's, tests/conftest.py); a slow test checks on the whole report that
no other chapter has any.
"""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from replication import claims, direct
from replication.claims.derivations import agreements

#: the chapters that have counted false statements or data errors (the slow test checks that no other
#: chapter has any); their verdicts are the session's (tests/conftest.py), shared with each chapter's tests
CHECKED = ("ch3", "ch4", "ch5", "ch6", "appb", "appc")


@pytest.fixture(scope="module")
def verdicts(ch3_chapter, ch4_chapter, ch5_chapter, ch6_chapter, appb_chapter, appc_chapter, symbolic_steps):
    from replication.claims.derivations import derivation_verdicts

    runs = {"ch3": ch3_chapter, "ch4": ch4_chapter, "ch5": ch5_chapter, "ch6": ch6_chapter, "appb": appb_chapter,
            "appc": appc_chapter}
    out = {}
    for cid in CHECKED:
        out.update({v.id: v for v in runs[cid].verdicts})
    for ver in derivation_verdicts([st.as_dict() for st in symbolic_steps]).values():
        out.update({v.id: v for v in ver})
    return out


def _counted(verdicts, kind):
    return [v for v in verdicts.values() if v.counted and v.verdict == claims.ERRATUM and v.erratum_kind == kind]


def test_every_false_statement_and_data_error_names_two_computations(verdicts):
    errs = _counted(verdicts, "false statement") + _counted(verdicts, "data error")
    assert errs
    missing = [v.id for v in errs if len(set(v.checked_by)) < 2]
    assert not missing, missing


def test_derivation_errata_agree_with_their_numerical_twin(verdicts):
    for cid, twin in agreements().items():
        assert verdicts[cid].verdict == claims.ERRATUM, cid
        assert verdicts[twin].verdict == claims.ERRATUM and verdicts[twin].erratum_kind == verdicts[cid].erratum_kind, \
            (cid, twin)


def test_every_false_statement_has_its_counterexample_rechecked(verdicts):
    """Each counted false statement (other than a derivation step, whose twin is re-checked) has a
    re-check below, and the re-check confirms its witness."""
    done = []
    for v in _counted(verdicts, "false statement"):
        if v.kind == "derivation":
            assert v.id in agreements(), v.id
            continue
        check = RECHECKS.get(v.id)
        assert check is not None, f"{v.id}: no independent re-check of its counterexample"
        assert v.witness, f"{v.id}: no witness data"
        check(v.witness)
        done.append(v.id)
    assert set(done) == set(RECHECKS), sorted(set(RECHECKS) ^ set(done))


@pytest.mark.slow
def test_no_other_chapter_has_a_false_statement_or_data_error():
    """The whole report (every chapter, run as ``replicate`` runs them): its counted false statements and
    data errors all belong to the chapters the tests above check."""
    from replication.pipeline import run_chapters
    from replication.report import all_verdicts

    run = run_chapters(None, symbolic=True)
    found = {cid for cid, ver in all_verdicts(run.chapters, run.steps).items() for v in ver
             if v.counted and v.verdict == claims.ERRATUM and v.erratum_kind in ("false statement", "data error")}
    assert found <= set(CHECKED), sorted(found - set(CHECKED))


# ---------------------------------------------------------------- the re-checks
def _ch5_necessity(w):
    """Γ = 0, N22 unstable, yet one quadratic Lyapunov function X for every vertex of the error dynamics."""
    X = (w["X"] + w["X"].T) / 2
    assert np.min(np.linalg.eigvalsh(X)) > 0
    for V in w["vertices"]:
        assert np.max(np.linalg.eigvalsh(X @ V + V.T @ X)) < 0
    assert np.max(np.linalg.eigvals(w["N"][1:, 1:]).real) > 0 and not np.any(w["Gamma"])


def _ch5_thm2(w):
    """The witness observer on the robot, integrated by scipy (Radau) with sgn(e_y) frozen at +1:
    e_y stays positive (so the frozen sign is the right one) and ||e|| passes 1000 near the same time."""
    from scipy.integrate import solve_ivp

    from replication.examples import ch5_lipschitz as ex

    s = ex.robot("z234", w["gain"])
    N, J, E, P, H, G, K = (np.asarray(w[k], dtype=float) for k in ("N", "J", "E", "P", "H", "G", "K_surface"))
    n = s.n
    M = np.linalg.pinv(np.vstack([s.C, s.L]))

    def f_state(x):
        return np.array([0.0, 0.0, 0.0, -w["gain"] * np.sin(x[2])])

    def rhs(t, X):
        x, om = X[:n], X[n:]
        y = s.C @ x
        zhat = om + E @ y
        xi_hat = M @ np.concatenate([y, zhat])
        u = np.sin(t)
        return np.concatenate([s.A @ x + s.B[:, 0] * u + f_state(x),
                               N @ om + J @ y + P @ f_state(xi_hat) + H[:, 0] * u + np.r_[w["Gamma1"], 0.0, 0.0]])

    x0 = np.ones(4)
    X0 = np.concatenate([x0, -E @ (s.C @ x0)])  # ẑ(0) = 0
    err = lambda t, X: np.linalg.norm(s.L @ X[:n] - X[n:] - E @ (s.C @ X[:n])) - 1e3  # noqa: E731
    ey = lambda t, X: float((G @ (s.C @ X[:n]) - K @ (X[n:] + E @ (s.C @ X[:n])))[0])  # noqa: E731
    err.terminal = ey.terminal = True
    r = solve_ivp(rhs, (0.0, 10.0), X0, method="Radau", rtol=1e-8, atol=1e-10, events=(err, ey))
    assert r.t_events[0].size and not r.t_events[1].size
    assert abs(r.t_events[0][0] - w["diverged_at"]) < 0.1


def _printed_lmi(w):
    """Each conformable form of the printed (5.20): negative definite at the witness point, N22 not Hurwitz."""
    for form, d in w.items():
        R, T = (np.array(sp.Matrix(d[k]).applyfunc(sp.Rational).evalf(), dtype=float) for k in ("R", "T"))
        b1, b2, g = float(d["beta1"]), float(d["beta2"]), float(sp.Rational(d["gamma"]))
        F22, G2, P1, P2 = (np.asarray(d[k], dtype=float) for k in ("F22", "G2", "P1", "P2"))
        m = F22.shape[0]
        X = R @ F22 - T @ G2 - G2.T @ T.T + g * g * (b1 + b2) * np.eye(m) + (G2.T @ R if form == "kept" else 0)
        n1, n2 = P1.shape[1], P2.shape[1]
        Mx = np.block([[X, R @ P1, T @ P2], [P1.T @ R, -b1 * np.eye(n1), np.zeros((n1, n2))],
                       [P2.T @ T.T, np.zeros((n2, n1)), -b2 * np.eye(n2)]])
        assert np.max(np.linalg.eigvalsh((Mx + Mx.T) / 2)) < 0, form
        assert np.max(np.linalg.eigvals(F22 - np.linalg.solve(R, T) @ G2).real) >= 0, form


def _descriptor(w):
    from replication.systems import DescriptorSystem

    return DescriptorSystem.from_matrices(**{k: w[k] for k in ("E", "A", "B", "C", "L")})


def _ch6_theorem2(w):
    """The printed (6.23), (6.24) hold, yet no solution of (6.16)-(6.18) (direct solve) has a Hurwitz N22."""
    from replication.observers import descriptor
    from replication.observers.partition import partition_L

    s = _descriptor(w)
    c = {x.label: x.holds for x in descriptor.conditions(s)}
    assert c["(6.23)"] and c["(6.24)"]
    assert direct.descriptor_direct(s, partition_L(s.L, s.C).r_tilde).hurwitz_n22_exists(
        partition_L(s.L, s.C).r_tilde) is False


def test_the_extra_row_of_6_24_is_rechecked(verdicts):
    """(6.24)'s extra row [L2 0] is a typo (ch6.equiv_6_24_6_52), and Theorem 2 is reading-dependent through it
    (ch6.thm2_iff): both rest on a counterexample to the printed condition, re-checked here all the same."""
    v = verdicts["ch6.equiv_6_24_6_52"]
    assert v.verdict == claims.ERRATUM and v.erratum_kind == "typo" and v.witness
    _ch6_theorem2(v.witness)
    t = verdicts["ch6.thm2_iff"]
    assert t.verdict == claims.DIFFERS and {o.reading: o.verdict for o in t.readings} == {
        "ch6.reading.thm2_solvability": claims.REPRODUCED, "ch6.reading.thm2_hurwitz": claims.ERRATUM}


def _ch6_corollary(printed):
    def check(w):
        """The printed corollary says no observer; the design exists and verifies itself."""
        from replication.observers import descriptor
        from replication.observers import descriptor_corollaries as cor

        s = _descriptor(w)
        assert not all(x.holds for x in getattr(cor, printed)(s))
        d = descriptor.design(s)
        assert d.verification.ok and np.max(np.real(d.n22_eigenvalues)) < 0
    return check


def _appb_observer(w):
    A, B, C = (np.asarray(w[k], dtype=float) for k in ("A", "B", "C"))
    n = A.shape[0]
    ctrb = np.hstack([np.linalg.matrix_power(A, k) @ B for k in range(n)])
    assert np.linalg.matrix_rank(ctrb) < n  # not controllable, so not minimal
    from scipy.signal import place_poles

    K = place_poles(A.T, C.T, [-1.0] * 1 if n == 1 else np.arange(-1.0, -n - 1, -1)).gain_matrix.T
    assert np.max(np.linalg.eigvals(A - K @ C).real) < 0


def _krylov_count(which):
    def check(w):
        """A > 1-port system with 0 < r < n: the printed T has r m + n - r columns (rows), not n."""
        A, B, C = (sp.Matrix(np.asarray(w[k], dtype=int).tolist()) for k in ("A", "B", "C"))
        n = A.rows
        if which == "B":
            r, k = sp.Matrix.hstack(*[A ** i * B for i in range(n)]).rank(), B.cols
        else:
            r, k = sp.Matrix.vstack(*[C * A ** i for i in range(n)]).rank(), C.rows
        assert k > 1 and 0 < r < n and r * k + n - r != n
    return check


def _appb_block_diagonal(w):
    """The unobservable subspace has no A-invariant complement: in a basis [W, V] (V = ker O, W its
    orthogonal complement, computed here with sympy) the Sylvester equation of Roth's theorem is unsolvable."""
    A, C = (sp.Matrix(np.asarray(w[k], dtype=int).tolist()) for k in ("A", "C"))
    n = A.rows
    O = sp.Matrix.vstack(*[C * A ** i for i in range(n)])
    V = O.nullspace()
    W = sp.Matrix.hstack(*V).T.nullspace()  # the orthogonal complement of ker O
    T = sp.Matrix.hstack(*W, *V)
    Ab = T.inv() * A * T
    r = len(W)
    Ao, A21, Au = Ab[:r, :r], Ab[r:, :r], Ab[r:, r:]
    assert Ab[:r, r:] == sp.zeros(r, n - r)
    Mk = sp.kronecker_product(sp.eye(r), Au) - sp.kronecker_product(Ao.T, sp.eye(n - r))
    rhs = -A21.T.reshape((n - r) * r, 1)
    assert Mk.row_join(rhs).rank() > Mk.rank()


def test_the_printed_lmi_misprint_is_a_typo_whose_counterexample_is_real(verdicts):
    """(5.20) fails as a certificate only through its misprinted G2^T R (ch5.lmi_F22T_R), so it is a typo, like
    ch5.lmi_F22T_R itself; its counterexample (the misprint matters) is re-checked all the same."""
    v, typo = verdicts["ch5.lmi_printed_sufficient"], verdicts["ch5.lmi_F22T_R"]
    assert (v.verdict, v.erratum_kind) == (typo.verdict, typo.erratum_kind) == (claims.ERRATUM, "typo")
    assert v.witness
    _printed_lmi(v.witness)
    assert verdicts["ch5.cond_C_hurwitz"].verdict == claims.REPRODUCED  # the corrected form is sufficient


RECHECKS = {
    "ch5.thm1_necessity": _ch5_necessity,
    "ch5.thm2": _ch5_thm2,
    "ch6.cor1": _ch6_corollary("corollary1_printed"),
    "ch6.cor2": _ch6_corollary("corollary2_printed"),
    "appb.observer_requires_minimality": _appb_observer,
    "appb.B10_multi_input": _krylov_count("B"),
    "appb.B14_multi_output": _krylov_count("C"),
    "appb.B11_B13": _appb_block_diagonal,
}
