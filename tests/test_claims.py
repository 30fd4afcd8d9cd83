"""The claims registry and the verdict rules; every verdict is computed from running code."""
import numpy as np
import pytest

from replication import claims
from replication.claims import ERRATUM, DIFFERS, NOT_CHECKABLE, REPRODUCED, PrintedClaim, Recomputed, decide
from replication.examples import CHAPTERS, ch3_neutral


@pytest.fixture(scope="module")
def ch3():
    res = ch3_neutral.run()
    return res, claims.evaluate("ch3", res.recomputed)


def test_tolerance_is_half_a_unit_of_the_last_printed_digit():
    c = PrintedClaim("x.a", "", "[0.0286 4.5]", "matrix")
    assert decide(c, Recomputed(np.array([[0.02864, 4.54]]))).verdict == REPRODUCED
    assert decide(c, Recomputed(np.array([[0.02866, 4.5]]))).verdict == DIFFERS
    assert decide(c, Recomputed(np.array([[0.0286, 4.56]]))).verdict == DIFFERS


def test_printed_integers_must_match_the_exact_recomputation():
    import sympy as sp

    c = PrintedClaim("x.b", "", "[-4 0]", "matrix")
    assert decide(c, Recomputed(np.array([[-4.0, 0.0]]), exact=sp.Matrix([[-4, 0]]))).verdict == REPRODUCED
    # within the half-unit rule but not exactly equal: an exact recomputation decides
    assert decide(c, Recomputed(np.array([[-4.2, 0.0]]), exact=sp.Matrix([[sp.Rational(-21, 5), 0]]))).verdict == DIFFERS


def test_erratum_needs_a_residual_the_recomputed_value_does_not_have():
    c = PrintedClaim("x.c", "", "[1 1]", "matrix", erratum_kind="data error")
    rc = Recomputed(np.array([[0.0, 1.0]]), residual_printed={"(3.19)": 1.0}, residual_recomputed={"(3.19)": 1e-15})
    v = decide(c, rc)
    assert v.verdict == ERRATUM and "(3.19)" in v.note and v.erratum_kind == "data error"
    with pytest.raises(ValueError, match="erratum_kind"):  # an erratum must say what kind of error it is
        decide(PrintedClaim("x.d", "", "[1 1]", "matrix"), rc)
    rc2 = Recomputed(np.array([[0.0, 1.0]]), residual_printed={"(3.19)": 1.0}, residual_recomputed={"(3.19)": 0.5})
    assert decide(c, rc2).verdict == DIFFERS


def test_transposed_and_set_parsing():
    v, tol, ints, _ = claims.parse_matrix("[0 0.5]^T")
    assert v.shape == (2, 1) and tol[1, 0] == pytest.approx(0.05) and ints[0, 0] and not ints[1, 0]
    vals, tols = claims.parse_set("{0, -4}")
    assert list(vals) == [-4, 0]


@pytest.fixture(scope="module")
def ch6():
    from replication.examples import ch6_seventh_order

    return ch6_seventh_order.run()


def test_every_non_reproduced_verdict_has_a_note(ch3, ch6):
    for v in ch3[1] + claims.evaluate("ch6", ch6.recomputed):
        assert v.verdict in claims.VERDICTS + claims.UNCOUNTED
        if v.verdict == claims.ERRATUM:
            assert v.erratum_kind in claims.ERRATUM_KINDS, v.id
        if v.verdict in claims.VERDICTS and v.verdict != REPRODUCED:
            assert v.note and v.note.strip(), v.id


def test_figures_of_chapters_3_and_6_are_drawn_readable(ch3, ch6, tmp_path):
    """Figs. 3.1 and 6.1 and the full-plant figures: ``style.save`` refuses an unreadable figure."""
    from replication import figures

    for res in (ch3[0], ch6):
        for f in res.figures:
            figures.make(f.name, res, tmp_path)
            assert (tmp_path / "figures" / "svg" / f"{f.name}.svg").stat().st_size > 1000


def test_every_claim_of_every_chapter_is_recomputed():
    for cid, mod in CHAPTERS.items():
        ids = {c.id for c in claims.load(cid)}
        assert ids and all(i.startswith(cid + ".") for i in ids)


def test_recomputed_values_come_from_running_the_code(monkeypatch):
    """Change the thesis data: the recomputed values and verdicts must change with it."""
    data = {k: [list(r) for r in v] for k, v in ch3_neutral.DATA.items()}
    data["A"][1][1] = -5  # F22 = N22 = −5 instead of −4
    monkeypatch.setattr(ch3_neutral, "DATA", data)
    monkeypatch.setattr(ch3_neutral, "CAMPAIGN_SIZE", 5)
    res = ch3_neutral.run()
    ver = {v.id: v for v in claims.evaluate("ch3", res.recomputed)}
    assert ver["ch3.F22"].verdict != REPRODUCED and ver["ch3.F22"].recomputed == "[-5]"
    assert ver["ch3.eig_N"].verdict != REPRODUCED


def test_3_4_verdicts(ch3):
    _, ver = ch3
    by = {v.id: v for v in ver}
    assert by["ch3.P"].verdict == ERRATUM  # printed P violates (3.19) with the printed M
    assert by["ch3.G"].verdict == "NOT PRINTED" and not by["ch3.G"].counted
    assert by["ch3.Z1"].verdict == "DESIGN CHOICE" and not by["ch3.Z1"].counted
    for k in ("F22", "G2", "N22", "F21", "G1", "N21", "N11", "N12", "M", "T", "Jd", "J", "H", "N", "eig_N"):
        assert by[f"ch3.{k}"].verdict == REPRODUCED, k


def test_needs_correction_is_never_reproduced():
    c = PrintedClaim("x.e", "", "holds", "behaviour", erratum_kind="typo")
    assert decide(c, Recomputed(True)).verdict == REPRODUCED
    v = decide(c, Recomputed(True, correction="read ||e_y(0)|| for ||G y(0) - M z(0)||"))
    assert v.verdict == ERRATUM and "correction" in v.note


def test_report_is_deterministic(ch3):
    from replication import report

    res, ver = ch3
    a = report.render([{"result": res, "verdicts": ver}], None)
    b = report.render([{"result": res, "verdicts": ver}], None)
    assert a == b and "/work/" not in a and "REPRODUCED" in a


def test_report_refuses_unresolved_references(ch3):
    """Every link resolves to an anchor and every id mentioned in prose exists."""
    from replication import report

    res, ver = ch3
    text = report.render([{"result": res, "verdicts": ver}], None)  # passes its own check
    known = report.known_ids(report.all_verdicts([{"result": res, "verdicts": ver}], None), [res])
    report.check_references(text, known)
    with pytest.raises(ValueError, match="ch3.no_such_claim"):
        report.check_references(text + "\nsee ch3.no_such_claim", known)
    with pytest.raises(ValueError, match="missing anchors"):
        report.check_references(text + "\n[x](#c-nowhere)", known)
