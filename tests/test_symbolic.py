"""Tests of the symbolic package: interface, coverage of the equation ranges, determinism,
and independent re-checks of the errata counterexamples (plain sympy, not the package's helpers)."""
from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
import sympy as sp
from sympy import Matrix, eye, zeros

from symbolic import STATUSES, Step

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def steps(symbolic_steps):
    """``run_all()``, computed once a session (tests/conftest.py)."""
    return symbolic_steps


def test_statuses_and_fields(steps):
    assert steps and all(isinstance(st, Step) for st in steps)
    ids = [st.id for st in steps]
    assert len(ids) == len(set(ids))
    for st in steps:
        assert st.status in STATUSES
        assert st.chapter in ("ch2", "ch3", "ch4", "ch5", "ch6", "appa", "appc") and st.id.startswith(st.chapter + ".")
        assert st.detail and st.labels and st.title
        if st.status == "verified after correction":
            assert st.correction
        if st.status == "fails":
            assert st.counterexample and not st.asserted
        d = st.as_dict()
        assert set(d) == {"id", "chapter", "labels", "title", "status", "detail", "correction", "counterexample",
                          "related_claims", "asserted"}
        json.dumps(d)


def test_no_asserted_step_failed(steps):
    assert [st.id for st in steps if st.failed_assertion] == []


def test_ordered_by_chapter(steps):
    order = ("ch2", "ch3", "ch4", "ch5", "ch6", "appa", "appc")  # thesis order
    chapters = [order.index(st.chapter) for st in steps]
    assert chapters == sorted(chapters)


def _covered(steps, chapter):
    nums = set()
    for st in steps:
        if st.chapter != chapter:
            continue
        for a, b in re.findall(r"\((\d\.\d+)[a-z]?\)(?:-\((\d\.\d+)[a-z]?\))?", st.labels):
            lo = int(a.split(".")[1])
            hi = int(b.split(".")[1]) if b else lo
            nums.update(range(lo, hi + 1))
    return nums


@pytest.mark.parametrize("chapter,required", [
    ("ch2", list(range(15, 32)) + list(range(32, 44))),
    ("ch3", [6, 7, 8, 14, 21] + list(range(26, 55))),
    ("ch4", [13, 15, 21] + list(range(24, 45)) + [45, 46, 47, 48, 51, 52]),
    ("ch5", [9, 11, 13, 20] + list(range(31, 52))),
    ("ch6", [6, 7, 8, 14, 20] + list(range(23, 77))),
])
def test_equation_ranges_covered(steps, chapter, required):
    missing = sorted(set(required) - _covered(steps, chapter))
    assert not missing, f"{chapter}: equations not covered {missing}"


def test_related_claims(steps):
    rel = {c for st in steps for c in st.related_claims}
    for c in ["ch3.cond_3_24", "ch3.cond_3_25", "ch3.equiv_3_24_3_41", "ch3.equiv_3_25_3_51", "ch3.thm1_reaching_bound",
              "ch3.P", "ch6.cond_6_23", "ch6.cond_6_24", "ch6.equiv_6_23_6_48", "ch6.equiv_6_24_6_52", "ch6.thm2_iff",
              "ch6.cor1", "ch6.cor2", "ch6.cor3", "ch4.cond_4_45", "ch4.cond_4_48", "ch4.reduction_4_51",
              "ch4.reduction_4_52", "ch5.lmi_5_20"]:
        assert c in rel, c


def test_known_errata_detected(steps):
    by = {st.id: st for st in steps}
    assert by["ch3.error_partition"].status == "verified after correction"
    assert by["ch6.error_partition"].status == "verified after correction"
    assert by["ch3.sliding_surface"].status == "verified after correction"
    assert by["ch6.cond2_printed"].status == "fails"
    assert by["ch6.cor1_printed"].status == "fails"
    assert by["ch3.example_P"].status == "fails"
    assert "I_(p-r~)" in by["ch3.equiv_3_25_3_51"].correction
    assert "Condition 1" in by["ch6.cond2_equiv"].correction
    assert "Q2 Q1^-1" in by["ch6.cor3"].correction
    assert "n + rank(W)" in by["ch6.cor1"].correction
    assert "F22^T R" in by["ch5.lmi_5_20"].correction


# ---- independent re-checks of the counterexamples (plain sympy) -----------------------
s = sp.Symbol("s")


def _pencil_rank(M, s0):
    return Matrix(M.subs(s, s0)).rank()


def test_cex_6_24_printed_independent():
    """E=[1 0], A=[1 0], C=[0 1], L=[1 0]: (6.23) and printed (6.24) hold, corrected (6.24) fails at s=1,
    and no N22 = F22 - Z2 G2 is Hurwitz."""
    E, Au, C, L2 = Matrix([[1, 0]]), Matrix([[1, 0], [0, 0]]), Matrix([[0, 1]]), Matrix([[1, 0]])
    assert E * Au == Matrix([[1, 0]])
    z = zeros(1, 2)
    rhs = Matrix.vstack(Matrix.hstack(C * Au, C), Matrix.hstack(C, z), Matrix.hstack(z, E), Matrix.hstack(L2, z))
    lhs1 = Matrix.vstack(Matrix.hstack(L2 * Au, L2), rhs)
    assert lhs1.rank() == rhs.rank() == 4
    srow = Matrix.hstack(s * L2 - L2 * Au, -L2)
    printed = Matrix.vstack(srow, rhs)
    corrected = Matrix.vstack(srow, rhs[:3, :])
    for s0 in [0, 1, 2, sp.Rational(1, 3), 5 + 2 * sp.I]:
        assert _pencil_rank(printed, s0) == 4
    assert _pencil_rank(corrected, 1) == 3 and _pencil_rank(corrected, 2) == 4
    # F22, G2 by the formulas of (6.50)/(6.57b), computed directly
    L = L2
    S1 = L.pinv()
    S2 = eye(2) - S1 * L
    Sig = Matrix.vstack(Matrix.hstack(C * Au * S2, C), Matrix.hstack(C * S2, z), Matrix.hstack(z, E))
    Psi2 = Matrix.hstack(L2 * Au * S2, L2)
    Phi = Matrix.vstack(C * Au * S1, C * S1, zeros(1, 1))
    F22 = L2 * Au * S1 - Psi2 * Sig.pinv() * Phi
    G2 = (eye(3) - Sig * Sig.pinv()) * Phi
    assert F22 == Matrix([[1]]) and G2 == zeros(3, 1)  # N22 = 1 for every Z2


def test_cex_6_59_independent():
    """Rank(W) - q <= 0 < Rank(sI - A_u) at any non-eigenvalue s: (6.59) cannot hold."""
    Au = Matrix([[3, 0, 3], [0, -3, -1], [1, 0, 0]])
    W = Matrix([[-1]])
    assert (0 * eye(3) - Au).rank() == 3 and W.rank() - W.cols == 0


def test_cex_cor1_rank_CE_independent():
    Cbar, W = Matrix([[2, -1]]), Matrix([[-1]])
    M = Matrix.vstack(Matrix.hstack(Cbar, W), Matrix.hstack(eye(2), zeros(2, 1)))
    assert M.rank() == 2 + W.rank() != (2 * 2 + 1) + W.rank()


def test_cex_example_P_independent():
    Lt, M, Ct = Matrix([[1, 0], [1, 1]]), Matrix([1, 1]), Matrix([[1, 0]])
    P_printed = Matrix([[1, 1], [0, 0]])
    assert P_printed + M * Ct - Lt != zeros(2, 2)
    P = Lt - M * Ct
    A = Matrix([[-2, 3], [sp.Rational(1, 2), -4]])
    N, J = Matrix([[0, 0], [sp.Rational(9, 2), -4]]), Matrix([0, sp.Rational(1, 2)])
    assert N * P + J * Ct - P * A == zeros(2, 2) and P.rank() == 1 and P * Matrix([1, 1]) == Matrix([0, 1])


def test_cex_3_14a_sign_independent():
    N, P, J = Matrix([[0]]), Matrix([[0]]), Matrix([[1]])
    E, A, C = Matrix([[1, 0]]), Matrix([[0, 0]]), Matrix([[1, 0]])
    assert N * P * E - J * C - P * A != N * P * E + J * C - P * A


def test_cex_lmi_printed_nonsymmetric_independent():
    R, F, G = eye(2), Matrix([[0, 1], [0, 0]]), Matrix([[1, 0], [0, 0]])
    blk = R * F + G.T * R
    assert blk != blk.T


@pytest.mark.slow
def test_cli_json_byte_identical(tmp_path, steps):
    """A fresh process's ``--json`` output is byte-identical to this process's run_all() in the same format
    (so two runs agree: run_all() is deterministic)."""
    path = tmp_path / "s0.json"
    proc = subprocess.run([sys.executable, "-m", "symbolic", "--json", str(path)], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert re.match(r"\[(verified as printed|verified after correction|fails|not verified)\] ch2\.", proc.stdout)
    here = (json.dumps([st.as_dict() for st in steps], sort_keys=True, indent=1) + "\n").encode()
    assert path.read_bytes() == here
    assert "/work" not in here.decode()


def test_symbolic_imports_nothing_from_replication():
    for f in (ROOT / "symbolic").glob("*.py"):
        assert "replication" not in re.sub(r'""".*?"""', "", f.read_text(), flags=re.S), f.name


def test_the_step_registry_lists_every_step_in_order(steps):
    """symbolic.STEP_IDS (what lets ``claims --chapter`` run only some modules and still write
    mentions of other chapters' steps as a full run does) is exactly what the modules return."""
    from symbolic import MODULES, STEP_IDS, modules_of

    assert tuple(STEP_IDS) == MODULES
    assert [i for m in MODULES for i in STEP_IDS[m]] == [st.id for st in steps]
    assert all(i.startswith(m.split("_", 1)[0] + ".") for m in MODULES for i in STEP_IDS[m])
    assert modules_of(["ch6", "appa"]) == ("ch6_error_dynamics", "ch6_theorem2", "ch6_corollaries", "appa_srm")


def test_a_chapter_s_steps_alone_give_the_verdicts_of_a_full_run(steps):
    """derivation_verdicts on ch3's steps alone equals its ch3 part of the full run, although
    ch3's steps mention ch6's (the registry supplies their ids)."""
    from replication.claims.derivations import derivation_verdicts

    full = derivation_verdicts([st.as_dict() for st in steps])
    alone = derivation_verdicts([st.as_dict() for st in steps if st.chapter == "ch3"])
    assert [v.as_dict() for v in alone["ch3"]] == [v.as_dict() for v in full["ch3"]]
    assert any("ch6.proof." in (v.evidence or "") + (v.note or "") for v in alone["ch3"])
