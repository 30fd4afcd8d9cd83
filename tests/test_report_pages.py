"""The report's pages (issue 20): REPORT.md a front page of at most 300 lines, one page per part,
links within and between pages that resolve, no table cell cut short, no long line outside
``<details>``, every headline one whole sentence, the same bytes on a second render.

The committed pages are checked as they are (they are what a reviewer reads and what CI
compares with a fresh ``make replicate``); the rendering rules on a chapter run and on
synthetic text.
"""
from __future__ import annotations

import re
import tomllib
from pathlib import Path

import pytest

from replication import report
from replication.report_links import dangling_links, resolve_links
from replication.report_text import MAX_LINE, sentence_end_ok, whole_sentences, wrap_prose

ROOT = Path(__file__).resolve().parent.parent
CLAIMS = ROOT / "replication" / "claims"


def committed_pages() -> dict[str, str]:
    pages = {"REPORT.md": (ROOT / "REPORT.md").read_text(encoding="utf-8")}
    pages |= {f"report/{p.name}": p.read_text(encoding="utf-8") for p in sorted((ROOT / "report").glob("*.md"))}
    return pages


def _outside_details(text: str) -> list[str]:
    out, depth = [], 0
    for line in text.split("\n"):
        if not depth and "<details>" not in line:
            out.append(line)
        depth += line.count("<details>") - line.count("</details>")
    return out


def _table_cells(text: str) -> list[str]:
    cells = []
    for line in _outside_details(text):
        if line.startswith("|") and not re.fullmatch(r"\|(?:-+:?\|)+", line.replace("---:", "---")):
            cells += [c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
    return cells


# ------------------------------------------------------------------ the committed pages
def test_every_part_has_its_page_and_the_front_page_links_them():
    pages = committed_pages()
    expected = {report.page_of(pid) for pid, _, _ in report.PARTS} | {report.ERRATA_PAGE, report.FIGURES_PAGE,
                                                                        report.CAMPAIGN_PAGE}
    assert expected <= set(pages)
    front = pages["REPORT.md"]
    for page in expected:
        assert f"]({page})" in front, page


def test_front_page_has_at_most_300_lines_and_at_most_10_headlines():
    front = committed_pages()["REPORT.md"]
    assert len(front.split("\n")) <= 300
    head = front.split("## Headline findings")[1].split("\n## ")[0]
    assert 0 < sum(line.startswith("- ") for line in head.split("\n")) <= report.MAX_HEADLINES


def test_links_within_and_between_committed_pages_resolve():
    pages = committed_pages()
    assert dangling_links(pages) == []
    # and the figures they show exist
    for path, text in pages.items():
        for target in re.findall(r"\]\(((?:\.\./)?figures/[^)#]+)\)", text):
            assert (ROOT / Path(path).parent / target).resolve().is_file(), (path, target)


def _claim_texts() -> set[str]:
    """Every printed text, statement and short of the claims files, as a cell shows it."""
    out = set()
    for f in CLAIMS.glob("*.toml"):
        for c in tomllib.loads(f.read_text(encoding="utf-8")).get("claim", []):
            out |= {report._cell(c[k]).strip() for k in ("printed", "statement", "short") if c.get(k)}
    return out


def test_no_table_cell_ends_cut_short():
    """No cell ends with an ellipsis unless it is a claim's whole text (the thesis' own "...")."""
    whole = _claim_texts()
    for path, text in committed_pages().items():
        for cell in _table_cells(text):
            assert not cell.endswith(("…", "...")) or cell in whole, (path, cell)
            assert not re.search(r"\((?:e\.g|i\.e)\.?$", cell), (path, cell)


def test_no_line_over_the_limit_outside_details():
    for path, text in committed_pages().items():
        long = [line[:80] for line in _outside_details(text) if len(line) > MAX_LINE]
        assert not long, (path, long)


def test_every_headline_is_one_whole_sentence():
    """A headline of a claims file is a sentence of its own (not the printed text cut), and the
    front page shows it whole."""
    front = committed_pages()["REPORT.md"]
    heads = []
    for f in sorted(CLAIMS.glob("*.toml")):
        for c in tomllib.loads(f.read_text(encoding="utf-8")).get("claim", []):
            if c.get("headline"):
                heads.append((c["id"], c["headline"]))
    assert heads and len(heads) <= report.MAX_HEADLINES
    for cid, h in heads:
        assert isinstance(h, str), f"{cid}: headline = true without its sentence"
        assert len(h) <= report.HEADLINE_CHARS and h[0].isupper() and h.endswith("."), cid
        inner = [m.end() for m in re.finditer(r"[.!?]\s", h) if sentence_end_ok(h, m.end() - 1)]
        assert not inner, f"{cid}: more than one sentence"
        assert h in front.replace("\n", " ") or _wrapped_in(h, front), cid


def _wrapped_in(sentence: str, page: str) -> bool:
    return sentence in " ".join(line.strip() for line in page.split("\n"))


# ------------------------------------------------------------------ rendering
def test_pages_are_byte_identical_on_a_second_render(ch3_chapter):
    a = report.render_pages([ch3_chapter], None)
    b = report.render_pages([ch3_chapter], None)
    assert a == b and set(a) >= {"REPORT.md", "report/ch3.md", "report/errata.md"}
    assert not any("/work/" in t or "/tmp/" in t for t in a.values())
    assert "REPRODUCED" in a["report/ch3.md"] and "](report/ch3.md)" in a["REPORT.md"]


def test_rendered_claim_rows_fit_and_link_their_evidence(ch3_chapter):
    page = report.render_pages([ch3_chapter], None)["report/ch3.md"]
    rows = [line for line in page.split("\n") if line.startswith("| <a id=")]
    assert rows and all(len(r) <= MAX_LINE for r in rows)
    for v in ch3_chapter.verdicts:
        assert f'<a id="c-{v.id.lower().replace(".", "-").replace("_", "-")}"></a>' in page, v.id


def test_a_cell_holds_whole_sentences_or_a_link():
    t = "Transform with the output (e.g. T = [C; V]). Then x1' = A11 x1 holds. Fig. 3 shows 0.45 s. End."
    assert whole_sentences(t, 200) == t
    assert whole_sentences(t, 50) == "Transform with the output (e.g. T = [C; V])."
    assert whole_sentences(t, 20) is None  # no whole sentence fits: the caller links instead
    assert whole_sentences("A value 0.45 s. And (open. Not closed) here. X.", 30) == "A value 0.45 s."
    assert report._fit(t, 80) == "Transform with the output (e.g. T = [C; V]). (more in the evidence)"
    assert report._fit(t, 10) == "(in the evidence)"


def test_a_row_is_never_longer_than_the_limit():
    long = "A sentence of some length that explains a point. " * 20
    row = report._row(["<a id=\"c-x-row\"></a>[`x`](@#c-x)", "§1", "REPRODUCED"], [long, "[1 2; 3 4]", long],
                      [2, 3, 5])
    # the printed text first, whole sentences; the note what is left (here too little for a sentence)
    assert report._shown_len(row) <= MAX_LINE and "[1 2; 3 4]" in row
    assert "explains a point. (more in the evidence) |" in row and row.endswith("| (in the evidence) |")


def test_wrapped_prose_reads_the_same_and_opens_no_block():
    line = "- " + " ".join(["word"] * 60 + ["- x", "1. y", "|", "<b>", "# z"] + ["w"] * 90)
    out = wrap_prose(line + "\n| " + "c | " * 200 + "\n<details>\n" + "d " * 300 + "\n</details>")
    lines = out.split("\n")
    assert " ".join(x.strip() for x in lines[: lines.index(next(x for x in lines if x.startswith("| ")))]) == line
    assert all(not re.match(r"\s*(?:[-+*#>|<]|\d+\.\s)", x) for x in lines[1:4])
    assert any(len(x) > MAX_LINE for x in lines)  # the table row and the details are left alone


def test_links_are_resolved_per_page_and_dangling_ones_refused():
    pages = resolve_links({"REPORT.md": "[a](@#c-a-row) [f](@figures/svg/x.svg)",
                           "report/ch3.md": '<a id="c-a-row"></a> [back](@REPORT.md) [self](@#c-a-row)'})
    assert pages["REPORT.md"] == "[a](report/ch3.md#c-a-row) [f](figures/svg/x.svg)"
    assert pages["report/ch3.md"].endswith("[back](../REPORT.md) [self](#c-a-row)")
    with pytest.raises(ValueError, match="no page defines"):
        resolve_links({"REPORT.md": "[a](@#c-b-row)"})
    assert dangling_links({"REPORT.md": "[a](report/ch3.md#c-nope)", "report/ch3.md": '<a id="c-a"></a>'}) == [
        "REPORT.md: report/ch3.md#c-nope"]
    assert dangling_links({"REPORT.md": "[a](report/ch9.md)"}) == ["REPORT.md: report/ch9.md"]
