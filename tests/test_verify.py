"""The gates that protect every answer, tested directly: ``core.verify`` on corrupted designs and
``linalg.rank_decision`` on gaps just inside and just outside its tolerance.  Each test puts the
quantity on both sides of the named threshold, so loosening or tightening the gate fails it
(``tests/mutants.py`` applies such mutants and checks that ``make test`` kills them)."""
import dataclasses
import re

import numpy as np
import pytest

from replication import linalg
from replication.errors import NumericallyUnreliable
from replication.observers import core, lipschitz, neutral, unknown_input
from replication.systems import LipschitzSystem, NeutralSystem, UnknownInputSystem
from replication.tolerances import EPS, RANK_RTOL, VERIFY_FORWARD_RTOL, VERIFY_RTOL

NEUTRAL = dict(E=np.eye(3), A=[[0, 2, 0], [-2, 0, 2], [2, 2, 0]], Ad=[[2, 0, 0], [0, -1, 1], [0, 0, 0]],
               F=[[0.5, 0, 0.5], [0, 0, 0], [0, 0, 0]], B=[[-1], [2], [0]], C=[[-1, -2, 0], [-1, -1, -1]],
               L=[[0, -2, 0], [1, -1, 1]])
UI = dict(A=[[-1, 2, 0, 1], [0, -3, 1, 0], [1, 0, -2, 1], [0, 1, 0, -1]], B=[[1], [0], [0], [1]],
          C=[[1, 1, 0, 0], [0, 0, 1, 0], [0, 1, 0, 1]], D=[[1, 0], [0, 0], [0, 1], [0, 0]],
          L=[[1, 2, 1, 1], [0, 1, 0, 0]])
ROBOT = dict(A=[[0, 1, 0, 0], [-48.6, -1.25, 48.6, 0], [0, 0, 0, 1], [19.5, 0, -19.5, 0]], B=[[0], [21.6], [0], [0]],
             C=[[1, 0, 0, 0], [0, 1, 0, 0]], L=[[0, 0, 1, 0], [0, 0, 0, 1]])


def designs():
    return [neutral.design(NeutralSystem.from_matrices(**NEUTRAL), poles=[-2.5]),
            unknown_input.design(UnknownInputSystem.from_matrices(**UI), sliding_gain=1e-4),
            lipschitz.design(LipschitzSystem.from_matrices(**ROBOT, gamma=0.5))]


def corrupted(d, target: float, measure="relative_residuals"):
    """``d`` with J moved along a fixed direction so that the relative (or forward) residual of the
    equation J enters reaches ``target`` (J enters linearly, so one rescaling lands on it)."""
    J = d.matrices["J"]
    direction = np.random.default_rng(7).standard_normal(J.shape)
    direction *= np.linalg.norm(J, 2) / np.linalg.norm(direction, 2)

    def with_step(step):
        return dataclasses.replace(d, matrices={**d.matrices, "J": J + step * direction})

    base = getattr(d, measure)()
    got = getattr(with_step(1e-3), measure)()
    key = max(got, key=lambda k: got[k] - base[k])
    step = 1e-3 * target / got[key]
    bad = with_step(step)
    return bad, key


@pytest.mark.parametrize("d", designs(), ids=lambda d: d.kind)
def test_verify_refuses_a_relative_residual_just_above_its_gate_and_keeps_one_below(d):
    """A residual 10x above VERIFY_RTOL is refused, naming the equation and the gate, while the
    forward gate and the spectrum of N22 alone would have let it through; 10x below passes."""
    assert core.verify(d).verification.ok
    bad, key = corrupted(d, 10 * VERIFY_RTOL)
    assert bad.relative_residuals()[key] == pytest.approx(10 * VERIFY_RTOL, rel=0.05)
    assert max(bad.forward_residuals().values()) < VERIFY_FORWARD_RTOL  # only the relative gate can refuse it
    with pytest.raises(NumericallyUnreliable, match=re.escape(f"{key}: relative residual 1e-07 > {VERIFY_RTOL:g}")):
        core.verify(bad)
    fine, key2 = corrupted(d, 0.1 * VERIFY_RTOL)
    assert key2 == key and fine.relative_residuals()[key] == pytest.approx(0.1 * VERIFY_RTOL, rel=0.05)
    v = core.verify(fine).verification
    assert v.ok and v.residual_threshold == VERIFY_RTOL


def test_verify_refuses_a_forward_residual_above_its_gate_and_keeps_one_below():
    """The forward gate alone: with N22 at -1000 the gains make the terms 1e5 times the data, so a
    residual 10x above VERIFY_FORWARD_RTOL of the data is still far below VERIFY_RTOL of the terms."""
    d = neutral.design(NeutralSystem.from_matrices(**NEUTRAL), poles=[-1e3])
    bad, key = corrupted(d, 10 * VERIFY_FORWARD_RTOL, "forward_residuals")
    assert bad.forward_residuals()[key] == pytest.approx(10 * VERIFY_FORWARD_RTOL, rel=0.05)
    assert max(bad.relative_residuals().values()) < VERIFY_RTOL  # only the forward gate can refuse it
    with pytest.raises(NumericallyUnreliable, match=re.escape(f"{key}: residual 1e-05 of the size of the equation's "
                                                              f"data (> {VERIFY_FORWARD_RTOL:g}")):
        core.verify(bad)
    fine, _ = corrupted(d, 0.1 * VERIFY_FORWARD_RTOL, "forward_residuals")
    assert core.verify(fine).verification.ok


def test_verify_refuses_n22_moved_off_the_requested_poles():
    """N22 scaled by 1 + 10 POLE_RTOL (still Hurwitz): the refusal names the pole check among the
    failures (the residuals fail too, since N no longer matches P)."""
    d = designs()[0]
    rt, Q = d.r_tilde, d.Q
    Nb = d.N_blocks.copy()
    Nb[rt:, rt:] *= 1 + 10 * core.POLE_RTOL
    moved = dataclasses.replace(d, matrices={**d.matrices, "N": Q.T @ Nb @ Q})
    with pytest.raises(NumericallyUnreliable) as exc:
        core.verify(moved)
    assert any("differ from the requested" in f for f in exc.value.checks["failures"])


# ------------------------------------------------------------------ rank decisions
@pytest.mark.parametrize("s1", [1.0, 3.0, 1e6])
def test_rank_decision_on_a_gap_just_inside_and_just_outside_the_tolerance(s1):
    """σ2 = 1.5 RANK_RTOL σ1 is kept, σ2 = RANK_RTOL σ1 / 1.5 dropped, and the decision reports
    the threshold RANK_RTOL σ1 and both singular values beside it."""
    rng = np.random.default_rng(3)
    U, _ = np.linalg.qr(rng.standard_normal((4, 4)))
    V, _ = np.linalg.qr(rng.standard_normal((3, 3)))
    for factor, rank in ((1.5, 2), (1 / 1.5, 1)):
        s2 = factor * RANK_RTOL * s1
        M = U[:, :3] @ np.diag([s1, s2, 0.0]) @ V.T
        d = linalg.rank_decision(M)
        assert d.rank == rank, (factor, d)
        assert d.tol == pytest.approx(RANK_RTOL * s1, rel=1e-6)
        kept, dropped = (s2, 0.0) if rank == 2 else (s1, s2)
        assert d.sigma_kept == pytest.approx(kept, rel=1e-4)
        assert d.sigma_dropped == pytest.approx(dropped, rel=1e-4, abs=10 * EPS * s1)
        assert d.margin == pytest.approx(min(d.sigma_kept / d.tol, d.tol / max(d.sigma_dropped, 1e-300)), rel=1e-9)
        assert d.margin == pytest.approx(1.5, rel=1e-4)


def test_rank_decision_honours_an_explicit_tolerance():
    M = np.diag([1.0, 1e-6])
    assert linalg.rank_decision(M, rtol=1e-7).rank == 2
    assert linalg.rank_decision(M, rtol=1e-5).rank == 1
    assert linalg.rank_decision(M, rtol=1e-5).tol == pytest.approx(1e-5)
