"""The claims registry and the verdict rules; every verdict is computed from running code."""
import numpy as np
import pytest

from replication import claims
from replication.claims import DIFFERS, ERRATUM, NOT_CHECKABLE, REPRODUCED, PrintedClaim, Recomputed, decide
from replication.examples import CHAPTERS, ch3_neutral
from replication.pipeline import ChapterRun


@pytest.fixture
def ch3(ch3_chapter):
    """The §3.4 run and its verdicts, computed once a session (tests/conftest.py)."""
    return ch3_chapter.result, ch3_chapter.verdicts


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


def test_every_non_reproduced_verdict_has_a_note(ch3, ch6_chapter):
    for v in ch3[1] + ch6_chapter.verdicts:
        assert v.verdict in claims.VERDICTS + claims.UNCOUNTED
        if v.verdict == claims.ERRATUM:
            assert v.erratum_kind in claims.ERRATUM_KINDS, v.id
        if v.verdict in claims.VERDICTS and v.verdict != REPRODUCED:
            assert v.note and v.note.strip(), v.id


def test_figures_of_chapters_3_and_6_are_drawn_readable(ch3, ch6_chapter, tmp_path):
    """Figs. 3.1 and 6.1 and the full-plant figures: ``style.save`` refuses an unreadable figure."""
    from replication import figures

    for res in (ch3[0], ch6_chapter.result):
        for f in res.figures:
            figures.make(f.name, res, tmp_path)
            assert (tmp_path / "figures" / "svg" / f"{f.name}.svg").stat().st_size > 1000


@pytest.mark.slow
def test_every_claim_of_every_chapter_is_recomputed():
    """Every chapter run as ``replicate`` runs it (each in its own process) gives every entry of its
    claims file, in file order, a verdict decided from a value that run recomputed; nothing is
    recomputed without a claim.  (The fast tier checks the same chapter by chapter in each
    chapter's test file, on that file's shared run.)"""
    from replication.pipeline import run_chapters

    chapters = run_chapters(None, jobs=2).chapters
    assert [ch.result.chapter for ch in chapters] == list(CHAPTERS)
    for ch in chapters:
        cid, res = ch.result.chapter, ch.result
        ids = [c.id for c in claims.load(cid)]
        assert ids and all(i.startswith(cid + ".") for i in ids)
        assert set(res.recomputed) == set(ids), cid
        assert [v.id for v in ch.verdicts] == ids
        for v in ch.verdicts:
            assert v.verdict in claims.VERDICTS + claims.UNCOUNTED, v.id
            assert v.recomputed is not None and str(v.recomputed).strip(), v.id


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
    a = report.render_pages([ChapterRun(res, ver)], None)
    b = report.render_pages([ChapterRun(res, ver)], None)
    assert a == b and not any("/work/" in t for t in a.values()) and "REPRODUCED" in a["REPORT.md"]


def test_report_refuses_unresolved_references(ch3):
    """Every link resolves to an anchor of the page it names and every id mentioned in prose exists."""
    from replication import report

    res, ver = ch3
    pages = report.render_pages([ChapterRun(res, ver)], None)  # passes its own check
    known = report.known_ids(report.all_verdicts([ChapterRun(res, ver)], None), [res])
    report.check_references(pages, known)
    with pytest.raises(ValueError, match="ch3.no_such_claim"):
        report.check_references({**pages, "report/ch3.md": pages["report/ch3.md"] + "\nsee ch3.no_such_claim"}, known)
    with pytest.raises(ValueError, match="missing anchors"):
        report.check_references({**pages, "REPORT.md": pages["REPORT.md"] + "\n[x](#c-nowhere)"}, known)
    with pytest.raises(ValueError, match="missing anchors"):  # an anchor of another page
        report.check_references({**pages, "REPORT.md": pages["REPORT.md"] + "\n[x](report/ch4.md#c-ch3-p-row)"},
                                known)


# ---------------------------------------------------------------- every branch of the verdict rules
def _stmt(printed="holds", kind="theorem", ek="false statement", **kw):
    return PrintedClaim("x.s", "", printed, kind, erratum_kind=ek, **kw)


def test_statement_branch_holds_as_printed_is_reproduced():
    assert decide(_stmt(), Recomputed(True)).verdict == REPRODUCED
    # a statement the thesis says fails (declared by the claim, not read from its text) that fails
    assert decide(_stmt("fails", printed_holds=False), Recomputed(False)).verdict == REPRODUCED
    assert decide(_stmt("fails", printed_holds=False), Recomputed(True)).verdict == DIFFERS


def test_what_a_statement_asserts_is_declared_not_read_from_its_printed_text():
    """The verdict depends on ``printed_holds`` alone; a printed 'fails' that does not declare it is refused
    (it would otherwise be judged as asserting that the statement holds)."""
    said_fails = _stmt("the observer exists", printed_holds=False)
    assert decide(said_fails, Recomputed(False)).verdict == REPRODUCED
    assert decide(_stmt("the observer exists"), Recomputed(False)).verdict == DIFFERS
    for text in ("fails", "False", " does not hold "):
        with pytest.raises(ValueError, match="printed_holds = false"):
            _stmt(text)
    with pytest.raises(ValueError, match="is for a statement"):
        PrintedClaim("x.m", "", "[1 2]", "matrix", printed_holds=False)


def test_verdict_fields_are_enums_and_unknown_strings_are_refused():
    v = claims.Verdict("x.v", "", "holds", "", "ERRATUM", "why", erratum_kind="typo")
    assert v.verdict is claims.Outcome.ERRATUM and v.erratum_kind is claims.ErratumKind.TYPO
    assert claims.Verdict("x.c", "", "0", "", "DESIGN CHOICE", None).verdict is claims.Uncounted.DESIGN_CHOICE
    with pytest.raises(ValueError):
        claims.Verdict("x.w", "", "holds", "", "REPRODUCED?", None)
    with pytest.raises(ValueError):
        claims.Verdict("x.k", "", "holds", "", ERRATUM, "why", erratum_kind="slip")


def test_statement_branch_holds_after_correction_is_an_erratum():
    v = decide(_stmt(ek="typo"), Recomputed(True, correction="read |p|"))
    assert (v.verdict, v.erratum_kind) == (ERRATUM, "typo") and "read |p|" in v.note


def test_statement_branch_counterexample_is_an_erratum_and_its_absence_is_differs():
    """The branch an ERRATUM/DIFFERS swap would invert: a counterexample shows the statement
    wrong (ERRATUM); failing without one (no residual either) shows nothing (DIFFERS)."""
    shown = decide(_stmt(), Recomputed(False, counterexample="A = [1]"))
    assert (shown.verdict, shown.erratum_kind) == (ERRATUM, "false statement") and "A = [1]" in shown.note
    open_ = decide(_stmt(), Recomputed(False, note="depends on the controllers"))
    assert open_.verdict == DIFFERS and open_.erratum_kind is None and open_.counted


def test_statement_branch_failing_derivation_is_an_erratum():
    assert decide(_stmt(kind="derivation", ek="typo"), Recomputed(False)).verdict == ERRATUM


def test_statement_branch_residual_decides_without_a_counterexample():
    rc = Recomputed(False, residual_printed={"(4.17)": 2.0}, residual_recomputed={"(4.17)": 0.0})
    assert decide(_stmt(kind="holds", ek="data error"), rc).verdict == ERRATUM
    rc_both = Recomputed(False, residual_printed={"(4.17)": 2.0}, residual_recomputed={"(4.17)": 1.0})
    assert decide(_stmt(kind="holds", ek="data error"), rc_both).verdict == DIFFERS


def test_matrix_shape_mismatch_and_sets_and_not_checkable():
    c = PrintedClaim("x.m", "", "[1 2]", "matrix", erratum_kind="data error")
    assert decide(c, Recomputed(np.array([[1.0], [2.0]]))).verdict == DIFFERS
    s = PrintedClaim("x.set", "", "{0, -4}", "set")
    assert decide(s, Recomputed([-4.0, 0.0])).verdict == REPRODUCED
    assert decide(s, Recomputed([-4.0, 0.7])).verdict == DIFFERS
    assert decide(_stmt(), Recomputed(None)).verdict == NOT_CHECKABLE


def test_uncounted_entries_are_never_counted():
    assert decide(PrintedClaim("x.c", "", "0", "choice"), Recomputed(0.0)).counted is False
    assert decide(PrintedClaim("x.d", "", "3", "data"), Recomputed(3.0)).counted is False
    assert decide(PrintedClaim("x.n", "", "not printed", "matrix"), Recomputed(np.eye(2))).counted is False


# ---------------------------------------------------------------- readings
_N22 = ("n22.for_any_z2", "n22.some_z2")


def test_a_statement_false_under_one_reading_only_is_differs_reading_dependent():
    c = _stmt(readings=_N22)
    rc = Recomputed.by_reading({"n22.for_any_z2": Recomputed(False, counterexample="Z2 = 0"),
                                "n22.some_z2": Recomputed(True)})
    v = decide(c, rc)
    assert (v.verdict, v.differs_kind, v.erratum_kind) == (DIFFERS, "reading-dependent", None)
    assert {o.reading: o.verdict for o in v.readings} == {"n22.for_any_z2": ERRATUM, "n22.some_z2": REPRODUCED}
    assert "Z2 = 0" in v.evidence and v.counted


def test_false_under_every_reading_is_a_false_statement_and_true_under_all_is_reproduced():
    c = _stmt(readings=_N22)
    bad = decide(c, Recomputed.by_reading({r: Recomputed(False, counterexample=f"cex {r}") for r in _N22}))
    assert (bad.verdict, bad.erratum_kind, bad.differs_kind) == (ERRATUM, "false statement", None)
    good = decide(c, Recomputed.by_reading({r: Recomputed(True) for r in _N22}))
    assert good.verdict == REPRODUCED and len(good.readings) == 2


def test_readings_must_be_declared_and_complete():
    with pytest.raises(ValueError, match="siblings"):
        _stmt(readings=("n22.some_z2",))
    with pytest.raises(KeyError, match="unknown reading"):
        _stmt(readings=("n22.no_such",))
    with pytest.raises(ValueError, match="declares readings"):
        decide(_stmt(readings=_N22), Recomputed.by_reading({"n22.some_z2": Recomputed(True)}))
    with pytest.raises(ValueError, match="declares readings"):
        decide(_stmt(), Recomputed.by_reading({r: Recomputed(True) for r in _N22}))


def test_the_same_wording_gets_the_same_readings_everywhere():
    """A reading that interprets a wording is declared by exactly the claims whose statement has
    those words (e.g. ch4.n22_iff_detectable, ch4.thm3_iff and ch5.n22_hurwitz_from_5_18b)."""
    from replication.claims.readings import READINGS, wording_matches

    seen = {}
    for cid in CHAPTERS:
        for c in claims.load(cid):
            has = set(wording_matches(c.statement))
            declared = {r for r in c.readings if READINGS[r].wording}
            assert has == declared, (c.id, has, declared)
            for r in has:
                seen.setdefault(r, []).append(c.id)
    assert {"ch4.n22_iff_detectable", "ch4.thm3_iff", "ch5.n22_hurwitz_from_5_18b"} <= set(seen["n22.some_z2"])
    assert seen["n22.some_z2"] == seen["n22.for_any_z2"]


# ---------------------------------------------------------------- choice invariance
def test_an_outcome_that_changes_with_a_free_choice_is_differs_choice_dependent():
    ch = claims.ChoiceCheck("the certificate", "3 certificates", (("a", True), ("b", False), ("c", True)))
    v = decide(_stmt(), Recomputed(True, choices=ch))
    assert (v.verdict, v.differs_kind) == (DIFFERS, "choice-dependent") and "2 of 3" in v.note
    same = claims.ChoiceCheck("the certificate", "3 certificates", (("a", True), ("b", True), ("c", True)))
    ok = decide(_stmt(), Recomputed(True, choices=same))
    assert ok.verdict == REPRODUCED and "3 of 3" in ok.choices
    proof = claims.ChoiceCheck("Z2", "N22 does not enter the identity", analytic=True)
    assert decide(_stmt(), Recomputed(False, counterexample="x", choices=proof)).verdict == ERRATUM


# ---------------------------------------------------------------- derived summaries
def _src(cid, verdict, ek=None, dk=None):
    return claims.Verdict(cid, "", "holds", "", verdict, None if verdict == REPRODUCED else "why", erratum_kind=ek,
                          differs_kind=dk)


def test_derived_verdicts_are_not_counted_and_inherit_the_worst_kind():
    summary = PrintedClaim("x.sum", "", "holds", "theorem", derived_from=("x.a", "x.b"))
    srcs = {"x.a": _src("x.a", ERRATUM, "typo"), "x.b": _src("x.b", ERRATUM, "false statement")}
    v = decide(summary, claims.derive(summary, srcs))
    assert (v.verdict, v.erratum_kind, v.counted) == (ERRATUM, "false statement", False)
    srcs = {"x.a": _src("x.a", REPRODUCED), "x.b": _src("x.b", DIFFERS, dk="reading-dependent")}
    v = decide(summary, claims.derive(summary, srcs))
    assert (v.verdict, v.differs_kind, v.counted) == (DIFFERS, "reading-dependent", False)
    srcs = {"x.a": _src("x.a", REPRODUCED), "x.b": _src("x.b", REPRODUCED)}
    assert decide(summary, claims.derive(summary, srcs)).verdict == REPRODUCED


def test_json_rows_carry_readings_and_checked_by():
    v = decide(_stmt(readings=_N22), Recomputed.by_reading(
        {"n22.for_any_z2": Recomputed(False, counterexample="Z2 = 0", checked_by=("eigenvalues", "trace")),
         "n22.some_z2": Recomputed(True)}))
    d = v.as_dict()
    assert d["verdict"] == "DIFFERS" and d["differs_kind"] == "reading-dependent" and d["counted"] is True
    assert [r["reading"] for r in d["readings"]] == list(_N22) and d["checked_by"] == ["eigenvalues", "trace"]
    import json

    assert json.loads(json.dumps(d))["readings"][0]["verdict"] == "ERRATUM"
