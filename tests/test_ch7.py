"""Chapter 7: summaries judged by the verdicts of the claims they summarise."""
from __future__ import annotations

import pytest

from replication import claims
from replication.examples import ch7_conclusions
from replication.pipeline import chapters_to_run


def _verdict(cid, verdict, kind=None):
    return claims.Verdict(cid, "", "holds", "", verdict, None if verdict == claims.REPRODUCED else "why",
                          erratum_kind=kind)


def _sources():
    return {cid for c in claims.load("ch7") for cid in c.derived_from}


@pytest.mark.parametrize("bad", [None, claims.ERRATUM, claims.DIFFERS])
def test_summaries_follow_their_sources(bad):
    src = sorted(_sources())
    verdicts = {c: _verdict(c, claims.REPRODUCED) for c in src}
    if bad:
        verdicts[src[0]] = _verdict(src[0], bad, "typo" if bad == claims.ERRATUM else None)
    res = ch7_conclusions.run(verdicts)
    ver = {v.id: v for v in claims.evaluate("ch7", res.recomputed)}
    for c in claims.load("ch7"):
        if not c.derived_from:
            continue
        want = claims.REPRODUCED if (bad is None or src[0] not in c.derived_from) else bad
        assert ver[c.id].verdict == want, c.id
        assert not ver[c.id].counted  # a summary never counts its sources' errors again
        if want == claims.ERRATUM:
            assert src[0] in ver[c.id].note and ver[c.id].erratum_kind == "typo"  # the source's kind


def test_every_source_exists():
    ids = {c.id for ch in ("ch3", "ch4", "ch5", "ch6") for c in claims.load(ch)}
    assert _sources() <= ids


def test_structure_claims_read_the_designs():
    rc = ch7_conclusions.structure_claims()
    assert rc["ch7.order_equals_p"].value is True and rc["ch7.ch3_low_order"].value is True
    assert "y_delayed" in rc["ch7.ch3_low_order"].display
    assert rc["ch7.ch6_special_cases"].value is True and "ch6.cor3" in rc["ch7.ch6_special_cases"].display


def test_only_the_direct_claims_of_chapter_7_are_counted():
    direct = {c.id for c in claims.load("ch7") if not c.derived_from}
    assert direct == {"ch7.ch3_low_order", "ch7.order_equals_p", "ch7.ch6_special_cases"}


def test_a_derived_chapter_brings_its_sources():
    assert [c for c, _ in chapters_to_run("ch7")] == ["ch3", "ch4", "ch5", "ch6", "ch7"]
