"""Render the report: REPORT.md, the front page, and one page per part under ``report/``.

Layout (as a reviewer reads it): REPORT.md holds the scoreboard (a row for every part of the
thesis), at most :data:`MAX_HEADLINES` headline findings (each one sentence), the errata by
kind, the page list, a compact figure index and the verdict rules.  Each part's page
(``report/ch1.md`` … ``report/appc.md``, ``report/beyond.md``) holds its reproduction,
replication and derivation tables, the readings, the design choices and values the thesis does
not print (never counted), assumptions, figures (inline SVG, PDF for print) and the evidence of
every claim (the full printed text, recomputed value and notes, in ``<details>``);
``report/errata.md`` the full errata table with its audit columns and the readings,
``report/figures.md`` the full figure index, ``report/campaign.md`` the campaign's counts.

Table cells are never cut short (:mod:`replication.report_text`): a cell holds its text whole,
the claim's ``short`` statement, its leading whole sentences, or a link to the evidence.  Links
are written page-independently and resolved per page (:mod:`replication.report_links`).

The pages hold no timings, dates, host names or absolute paths, so two runs in the pinned
environment give byte-identical files.  Timings live in BENCH.md.
"""

from __future__ import annotations

import platform
import re
import sys
from importlib import metadata
from pathlib import Path

from .campaign_report import campaign_section
from .claims import DIFFERS, DIFFERS_KINDS, ERRATUM, ERRATUM_KINDS, NOT_CHECKABLE, REPRODUCED, Verdict
from .claims import load as load_claims
from .claims.derivations import derivation_verdicts
from .formatting import unicode_math
from .report_links import check_references, resolve_links
from .report_text import MAX_LINE, whole_sentences, wrap_prose

__all__ = [
    "PARTS",
    "render",
    "render_pages",
    "pinned_versions",
    "all_verdicts",
    "check_references",
    "known_ids",
    "page_of",
    "MAX_HEADLINES",
    "HEADLINE_CHARS",
]

PACKAGES = ("numpy", "scipy", "sympy", "cvxpy", "clarabel", "matplotlib", "hypothesis", "pytest")
ROOT = Path(__file__).resolve().parent.parent
#: every part of the thesis, in order: (part id, title, chapter ids of claims that belong to it);
#: the last, the project's own work beyond the thesis, is never counted
PARTS = (
    ("ch1", "Chapter 1: motivation (Luenberger and Utkin observers)", ("ch1",)),
    (
        "ch2",
        "Chapter 2: observers review (functional, Darouach, reduced-order, Utkin; the comparison study)",
        ("ch2", "ch2_comparison"),
    ),
    ("ch3", "Chapter 3: neutral-delay systems", ("ch3",)),
    ("ch4", "Chapter 4: unknown inputs and the PMSM drive", ("ch4",)),
    ("ch5", "Chapter 5: Lipschitz nonlinear systems", ("ch5",)),
    ("ch6", "Chapter 6: descriptor systems", ("ch6",)),
    ("ch7", "Chapter 7: conclusions", ("ch7",)),
    ("appa", "Appendix A: SRM observer error dynamics", ("appa",)),
    ("appb", "Appendix B: controllability, observability and minimal realisations", ("appb",)),
    ("appc", "Appendix C: the chattering problem", ("appc",)),
    ("beyond", "Beyond the thesis: §7.2's future work (discrete time, performance evaluation)", ("beyond",)),
)
#: parts that are the project's own work, not the thesis' (not in the scoreboard)
OWN_PARTS = ("beyond",)
COUNTED = (REPRODUCED, ERRATUM, DIFFERS, NOT_CHECKABLE)
FRONT = "REPORT.md"
ERRATA_PAGE, FIGURES_PAGE, CAMPAIGN_PAGE = "report/errata.md", "report/figures.md", "report/campaign.md"
#: the front page's limits (issue 20): headline findings, and characters of each one's sentence
MAX_HEADLINES = 10
HEADLINE_CHARS = 300
#: erratum kinds from the most to the least serious (the order of the errata by kind)
KIND_ORDER = ("false statement", "data error", "proof gap", "inconsistency", "typo")


def page_of(part_id: str) -> str:
    """The page of a part, relative to REPORT.md's directory.

    Parameters
    ----------
    part_id : str
        A chapter or appendix id (``ch4``, ``appb``, …) or a page name (``errata``).

    Returns
    -------
    str
        ``report/<part_id>.md``.
    """
    return f"report/{part_id}.md"


# ------------------------------------------------------------------ helpers
def _cell(text) -> str:
    s = "" if text is None else unicode_math(str(text))
    return s.replace("|", "\\|").replace("\n", " ")


def _anchor(claim_id: str) -> str:
    return "c-" + re.sub(r"[^a-z0-9]+", "-", claim_id.lower()).strip("-")


def _fig_anchor(name: str) -> str:
    return "f-" + re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")


def _link(claim_id: str) -> str:
    """A link to the claim's row (every claim has one in its part's table), on whatever page."""
    return f"[`{claim_id}`](@#{_anchor(claim_id)}-row)"


#: what a marked link ``(@…)`` grows by at most when resolved (``(@#a)`` → ``(report/ch2_x.md#a)``)
_LINK_GROWTH = 16


def _shown_len(text: str) -> int:
    return len(text) + _LINK_GROWTH * text.count("](@")


#: what a cell says when the rest of its text, or all of it, is in the claim's evidence (the claim's
#: id in the row links there)
MORE, ONLY_IN_EVIDENCE = " (more in the evidence)", "(in the evidence)"


def _fit(s: str, limit: int) -> str:
    """A table cell (``s`` as :func:`_cell` gives it) of at most about ``limit`` characters that
    never ends cut short: the whole text, its leading whole sentences and :data:`MORE`, or
    :data:`ONLY_IN_EVIDENCE`."""
    s = s.strip()
    if _shown_len(s) <= limit:
        return s
    head = whole_sentences(s, limit - len(MORE))
    return head + MORE if head else ONLY_IN_EVIDENCE


def _row(fixed: list[str], flexible: list[str | None], order: list[int]) -> str:
    """A table row of at most :data:`MAX_LINE` characters: ``fixed`` cells whole, ``flexible``
    (at their positions ``order``) served in turn — each as much as it needs of the room left
    while the ones after it keep room to say that they are in the evidence."""
    texts = [_cell(t).strip() if t else "" for t in flexible]
    room = MAX_LINE - sum(_shown_len(c) for c in fixed) - 3 * (len(fixed) + len(flexible)) - 2
    floor = [min(_shown_len(t), len(ONLY_IN_EVIDENCE)) for t in texts]
    cells = []
    for k, t in enumerate(texts):
        budget = room - sum(_shown_len(c) for c in cells) - sum(floor[k + 1 :])
        cells.append(_fit(t, budget) if t else "—")
    out = list(fixed)
    for pos, c in sorted(zip(order, cells)):
        out.insert(pos, c)
    return "| " + " | ".join(out) + " |"


# -------------------------------------------------------------- the claims
def all_verdicts(chapters, symbolic_steps) -> dict[str, list[Verdict]]:
    """Chapter id → its verdicts: the example's claims, then its derivation steps.

    Parameters
    ----------
    chapters : list of replication.pipeline.ChapterRun
        Per example its ``result`` (ChapterResult) and ``verdicts``.
    symbolic_steps : list of dict or None

    Returns
    -------
    dict[str, list of Verdict]
    """
    out: dict[str, list[Verdict]] = {}
    for ch in chapters:
        out.setdefault(ch.result.chapter, []).extend(ch.verdicts)
    for cid, ver in derivation_verdicts(symbolic_steps or []).items():
        out.setdefault(cid, []).extend(ver)
    return out


def _part_verdicts(by_chapter, chapter_ids) -> list[Verdict]:
    return [v for c in chapter_ids for v in by_chapter.get(c, [])]


def _thesis_verdicts(by_chapter) -> list[Verdict]:
    return [v for pid, _, ids in PARTS if pid not in OWN_PARTS for v in _part_verdicts(by_chapter, ids)]


def scoreboard(by_chapter) -> list[str]:
    """One row per part of the thesis (linked to its page); ERRATUM split by kind, DIFFERS by
    reading/choice dependence; uncounted entries (choices, data, derived summaries) apart."""
    ekinds, dkinds = list(ERRATUM_KINDS), list(DIFFERS_KINDS)
    cols = [REPRODUCED, ERRATUM] + [("e", k) for k in ekinds] + [DIFFERS] + [("d", k) for k in dkinds] + [NOT_CHECKABLE]
    head = "| part | claims | " + " | ".join(_score_head(c) for c in cols) + " |"
    rows = [head, "|" + "---|" * (2 + len(cols))]
    total = dict.fromkeys(cols, 0)
    for pid, title, chapter_ids in PARTS:
        if pid in OWN_PARTS:
            continue
        ver = [v for v in _part_verdicts(by_chapter, chapter_ids) if v.counted]
        if not ver:
            rows.append(f"| [{title}](@{page_of(pid)}) | not covered in this run |" + " |" * len(cols))
            continue
        c = {col: sum(_score_hit(v, col) for v in ver) for col in cols}
        for k in total:
            total[k] += c[k]
        rows.append(f"| [{title}](@{page_of(pid)}) | {len(ver)} | " + " | ".join(str(c[k]) for k in cols) + " |")
    n = sum(total[k] for k in COUNTED)
    rows.append(f"| **all** | **{n}** | " + " | ".join(f"**{total[k]}**" for k in cols) + " |")
    return rows


def _score_head(col) -> str:
    return f"of which {col[1]}" if isinstance(col, tuple) else str(col)


def _score_hit(v: Verdict, col) -> bool:
    if isinstance(col, tuple):
        return (v.erratum_kind if col[0] == "e" else v.differs_kind) == col[1]
    return v.verdict == col


def _kind_rank(v: Verdict) -> int:
    kind = v.erratum_kind or v.differs_kind or ""
    return KIND_ORDER.index(kind) if kind in KIND_ORDER else len(KIND_ORDER)


def headlines(by_chapter) -> list[str]:
    """One line per claim marked as a headline: its verdict, where, its headline sentence and a
    link to its row, the most serious kinds first.  A headline sentence is written for the
    verdict it was marked under: if the claim now REPRODUCES, the sentence is withheld."""
    marked = [v for v in _thesis_verdicts(by_chapter) if v.headline and v.counted]
    out = []
    for v in sorted(marked, key=_kind_rank):  # stable: thesis order within a kind
        if not isinstance(v.headline, str):
            raise ValueError(f'claim {v.id}: a headline needs its sentence (headline = "..." in its claims file)')
        said = (
            _cell(v.headline)
            if v.verdict != REPRODUCED
            else "marked as a headline erratum, it now REPRODUCES: its headline sentence is withheld."
        )
        out.append(f"- **{v.label}** {_cell(v.where)}: {said} ({_link(v.id)})")
    return out


def own_findings(results) -> list[str]:
    """The project's own findings marked as headlines (beyond the thesis, never counted), linked."""
    return [
        f"- **{_cell(f.title)}** ([`{f.id}`](@#{_anchor(f.id)}))"
        for r in results
        for f in r.findings
        if getattr(f, "headline", False)
    ]


def errata_by_kind(by_chapter) -> list[str]:
    """The front page's errata: per kind its count and its most important case (its first
    headline, else its first in thesis order), one line each; a headline is only named (its
    sentence is among the headlines), another case is shown in its short form."""
    errata = [v for v in _thesis_verdicts(by_chapter) if v.verdict == ERRATUM and v.counted]
    out = []
    for kind in KIND_ORDER:
        of = [v for v in errata if v.erratum_kind == kind]
        if not of:
            continue
        top = next((v for v in of if v.headline), of[0])
        head = f"- **{kind}**: [{len(of)}](@{ERRATA_PAGE}#{_kind_anchor(kind)}), the most important {_link(top.id)}"
        if top.headline:
            out.append(f"{head} ({_cell(top.where)}), a headline above.")
            continue
        said = _fit(_cell(top.short or top.statement or top.printed), 160)
        fix = top.correction and _fit(_cell(top.correction), 120)
        out.append(f"{head} ({_cell(top.where)}): printed “{said}”" + (f", corrected “{fix}”." if fix else "."))
    return out or ["- none"]


def _kind_anchor(kind: str) -> str:
    return "k-" + kind.replace(" ", "-")


def errata_table(verdicts: list[Verdict]) -> list[str]:
    """Every counted ERRATUM of ``verdicts`` once: claim (linked to its evidence), where, printed,
    corrected, the readings it was judged under, the computations that checked it (the audit view)."""
    rows = ["| claim | where | printed | corrected / shown | readings | checked by |", "|---|---|---|---|---|---|"]
    for v in verdicts:
        printed = v.short or (v.printed if v.kind == "number" else v.statement)
        corrected = v.correction or (v.recomputed if v.kind == "number" else v.note)
        rows.append(
            _row(
                [f"[`{v.id}`](@#{_anchor(v.id)})", _cell(v.where)],
                [printed, corrected, readings_cell(v), "; ".join(v.checked_by)],
                [2, 3, 4, 5],
            )
        )
    return rows


def readings_cell(v: Verdict) -> str:
    """The readings a verdict was computed under, compactly ("—" when the text is unambiguous)."""
    from .claims.readings import reading

    return ", ".join(f"{reading(o.reading).label}: {o.verdict}" for o in v.readings) or "—"


def claims_table(verdicts: list[Verdict]) -> list[str]:
    """One row per claim (at most :data:`MAX_LINE` characters, no cell cut short); the id links
    to the claim's evidence on the same page, which has its full text."""
    rows = ["| id | where | printed | recomputed | verdict | note |", "|---|---|---|---|---|---|"]
    for v in verdicts:
        dep = f" Depends on: {', '.join(v.depends_on)}." if v.depends_on else ""
        printed = v.short or (v.printed if v.kind in ("number", "choice", "data") else v.statement)
        rows.append(
            _row(
                [f'<a id="{_anchor(v.id)}-row"></a>[`{v.id}`](@#{_anchor(v.id)})', _cell(v.where), _mark(v)],
                [printed, v.recomputed, (v.note or "") + dep],
                [2, 3, 5],
            )
        )
    return rows


def _mark(v: Verdict) -> str:
    """The verdict as a table cell: bold unless REPRODUCED, with its kind."""
    mark = v.verdict if v.verdict == REPRODUCED else f"**{v.verdict}**"
    kind = v.erratum_kind or v.differs_kind
    return mark + (f" ({kind})" if kind else "") + (" (derived, not counted)" if v.derived_from else "")


def evidence(verdicts: list[Verdict]) -> list[str]:
    """An anchored paragraph per claim with everything its table row leaves out: the printed
    text and statement in full, the recomputed value and the note (wrapped prose), then the
    correction, evidence, choices and the computations that checked it (in ``<details>``)."""
    out = []
    for v in verdicts:
        shown = [
            f"*Printed:* {v.printed}" + ("" if v.printed.endswith(".") else "."),
            v.statement and f"*Statement:* {v.statement}",
            v.recomputed and f"*Recomputed:* {v.recomputed}" + ("" if v.recomputed.endswith(".") else "."),
            v.note,
        ]
        out.append(
            f'<a id="{_anchor(v.id)}"></a>**`{v.id}`** ({_cell(v.where)}; {v.label}; '
            f"[row](@#{_anchor(v.id)}-row)). " + _cell(" ".join(x for x in shown if x))
        )
        out.append("")
        body = [
            x
            for x in (
                v.correction and f"Correction: {v.correction}",
                v.evidence,
                v.choices and f"Checked over the choices: {v.choices}.",
                v.checked_by and f"Checked by: {'; '.join(v.checked_by)}.",
            )
            if x
        ]
        if body:
            out.append("<details><summary>evidence</summary>\n\n" + _cell(" ".join(body)) + "\n\n</details>")
            out.append("")
    return out


# --------------------------------------------------------------- sections
def _nav() -> str:
    return (
        f"[Front page](@{FRONT}) · [errata](@{ERRATA_PAGE}) · [figures](@{FIGURES_PAGE}) · "
        f"[campaign](@{CAMPAIGN_PAGE}) · parts: " + " · ".join(f"[{pid}](@{page_of(pid)})" for pid, _, _ in PARTS)
    )


def part_page(pid, title, chapter_ids, by_chapter, results) -> list[str]:
    """The page of one part of the thesis: everything about it."""
    ver = _part_verdicts(by_chapter, chapter_ids)
    L = [f'<a id="part-{pid}"></a>', f"# {title}", "", _nav(), ""]
    if not ver and not any(r.chapter in chapter_ids for r in results):
        return L + ["Not covered in this run.", ""] + schematics_of(pid, results)
    L += [_counts_line(ver, pid), ""]
    groups = (
        ("Reproduction: printed values", ("number",)),
        ("Replication: behaviours and theorems", ("behaviour", "theorem")),
        ("Derivations (symbolic re-derivation of each step)", ("derivation",)),
    )
    for head, kinds in groups:
        sub = [v for v in ver if v.kind in kinds and v.counted]
        if sub:
            L += [f"## {head}", ""] + claims_table(sub) + [""]
    derived = [v for v in ver if v.derived_from]
    if derived:
        L += ["## Derived verdicts (summaries judged by the claims they summarise; not counted)", ""]
        L += claims_table(derived) + [""]
    L += readings_section(ver)
    apart = [v for v in ver if not v.counted and not v.derived_from]
    if apart:
        head = (
            "Values computed here (the thesis prints none of them; not counted)"
            if pid in OWN_PARTS
            else "Design choices, given data and values the thesis does not print (not counted)"
        )
        L += [f"## {head}", ""] + claims_table(apart) + [""]
    for res in (r for r in results if r.chapter in chapter_ids):
        L += _result_sections(res, ver)
    L += schematics_of(pid, results)
    if ver:
        L += ["## Evidence", ""] + evidence(ver)
    return L


def _counts_line(ver: list[Verdict], pid: str) -> str:
    counted = [v for v in ver if v.counted]
    if pid in OWN_PARTS or not counted:
        return (
            "The project's own results: the thesis prints none of these values, so nothing here is counted."
            if pid in OWN_PARTS
            else "No counted claim in this part."
        )
    by = {k: sum(v.verdict == k for v in counted) for k in COUNTED}
    return (
        f"{len(counted)} claims counted: "
        + ", ".join(f"{n} {k}" for k, n in by.items())
        + f"; {len(ver) - len(counted)} entries not counted."
    )


def _result_sections(res, ver) -> list[str]:
    L = []
    if res.assumptions:
        L += ["## Assumptions", ""]
        for a in res.assumptions:
            using = [v.id for v in ver if a.id in v.depends_on]
            dep = f" Claims depending on it: {', '.join(_link(c) for c in using)}." if using else ""
            L.append(f"- `{a.id}`: {_cell(a.text)} *Why:* {_cell(a.why)}{dep}")
        L.append("")
    if res.figures:
        L += ["## Figures", ""]
        for f in res.figures:
            L += _figure_block(f)
    if res.findings:
        L += ["## Beyond the thesis (this project's findings; never counted)", ""]
        L += [f"- {_finding_line(x)}" for x in res.findings] + [""]
    return L


def _finding_line(x) -> str:
    """A 'beyond the thesis' paragraph; a project finding (``Finding``) gets an anchor of its id."""
    if hasattr(x, "id"):
        return f'<a id="{_anchor(x.id)}"></a>**{_cell(x.title)}** {_cell(x.text)}'
    return _cell(x)


def readings_section(ver: list[Verdict]) -> list[str]:
    """Every claim of the part judged under readings: one table per question, the claim's
    verdict under each reading beside its combined verdict (readings defined once, in
    :func:`readings_definitions`)."""
    from .claims.readings import QUESTIONS, reading

    judged = [v for v in ver if v.readings]
    if not judged:
        return []
    L = ["## Readings (each claim judged under every reading; a split verdict is DIFFERS, reading-dependent)", ""]
    for q in dict.fromkeys(reading(v.readings[0].reading).question for v in judged):
        rows = [v for v in judged if reading(v.readings[0].reading).question == q]
        used = [o.reading for o in rows[0].readings]
        L += [
            f"*{_cell(QUESTIONS[q])}*",
            "",
            "| id | verdict | " + " | ".join(f"[{_cell(reading(r).label)}](@#{_anchor(r)})" for r in used) + " |",
            "|---|---|" + "---|" * len(used),
        ]
        for v in rows:
            by = {o.reading: o for o in v.readings}
            L.append(f"| {_link(v.id)} | {_mark(v)} | " + " | ".join(_mark_outcome(by[r]) for r in used) + " |")
        L.append("")
    return L


def readings_definitions(by_chapter) -> list[str]:
    """Every reading any claim was judged under, grouped by the question it answers, with the
    claims judged under it (each reading defined once, anchored)."""
    from .claims.readings import QUESTIONS, READINGS

    users: dict[str, list[str]] = {}
    for ver in by_chapter.values():
        for v in ver:
            for o in v.readings:
                users.setdefault(o.reading, []).append(v.id)
    if not users:
        return []
    L = [
        "## Readings",
        "",
        "Where the thesis admits more than one consistent reading, each is a named object shared by every claim it "
        "affects; a claim is computed and judged under all the readings of its question.",
        "",
    ]
    for q, text in QUESTIONS.items():
        rs = [r for r in READINGS.values() if r.question == q and r.id in users]
        if not rs:
            continue
        L.append(f"- *{_cell(text)}*")
        L += [
            f'  - <a id="{_anchor(r.id)}"></a>`{r.id}` ({_cell(r.label)}): {_cell(r.text)} *Why:* {_cell(r.why)} '
            f"Claims: {', '.join(_link(c) for c in users[r.id])}."
            for r in rs
        ]
    return L + [""]


def _mark_outcome(o) -> str:
    return (o.verdict if o.verdict == REPRODUCED else f"**{o.verdict}**") + (
        f" ({o.erratum_kind})" if o.erratum_kind else ""
    )


def _figure_block(f) -> list[str]:
    from .figures.catalogue import text_quote, thesis_caption

    number = _thesis_number(f.name)
    head = f"**Figure {number}**" if number else f"**{f.name}** (beyond the thesis)"
    quote = f" Thesis caption: *{_cell(thesis_caption(number))}*" if number else ""
    text = f.quote or (text_quote(number) if number else "")
    said = f" The text says: “{_cell(text)}”" if text else ""
    return [
        f'<a id="{_fig_anchor(f.name)}"></a>',
        "",
        f"![{f.name}](@figures/svg/{f.name}.svg)",
        "",
        f"{head} ([PDF](@figures/pdf/{f.name}.pdf)).{quote}{said} Ours: {_cell(f.caption)} Supports: "
        + ", ".join(_link(c) for c in f.claims)
        + ". Assumptions: "
        + (", ".join(f"`{a}`" for a in f.assumptions) or "none")
        + ".",
        "",
    ]


def _thesis_number(name: str) -> str | None:
    m = re.fullmatch(r"fig([0-9C])_(\d+)", name)
    return f"{m.group(1)}.{m.group(2)}" if m else None


def _part_of_number(number: str) -> str:
    """The part a thesis figure number belongs to: "4.1" → ch4, "C.2" → appc."""
    head = number.split(".")[0]
    return f"ch{head}" if head.isdigit() else f"app{head.lower()}"


def schematics_of(pid: str, results) -> list[str]:
    """The redrawn schematic figures of a part."""
    from .figures import index

    schem = [e for e in index.entries(results) if e.status == "redrawn schematic" and _part_of_number(e.number) == pid]
    L = ["## Schematic figures (redrawn)", ""] if schem else []
    for e in schem:
        L += [
            f'<a id="{_fig_anchor(e.name)}"></a>',
            "",
            f"![{e.name}](@figures/svg/{e.name}.svg)",
            "",
            f"**Figure {e.number}** ([PDF](@figures/pdf/{e.name}.pdf)). Thesis caption: *{_cell(e.thesis_caption)}* "
            f"Drawn: {_cell(e.note)}",
            "",
        ]
    return L


# ---------------------------------------------------------------- pages
def front_page(by_chapter, results, bench_link: str) -> list[str]:
    """REPORT.md: what a reviewer reads first (at most 300 lines)."""
    own, marked = own_findings(results), headlines(by_chapter)
    if len(own) + len(marked) > MAX_HEADLINES:
        raise ValueError(
            f"{len(own) + len(marked)} headline findings (at most {MAX_HEADLINES} on the front page): "
            "unmark some (headline in the claims files, Finding.headline)"
        )
    L = [
        "# Replication report",
        "",
        "N. Nikraz, *Sliding Mode Functional Observers for Classes of Linear and Non-Linear Systems*, PhD thesis, 2008.",
        "",
        "Generated by `make replicate` (`python -m replication replicate`); do not edit by hand. Every recomputed value "
        "was produced by running the code when these pages were written; every verdict was computed by the rules "
        "at the end of this page, none was written by hand. This page is the summary; each part of the thesis has "
        "its own page with the claim tables, figures and the evidence of every claim (links below).",
        "",
        "## Scoreboard",
        "",
    ]
    L += scoreboard(by_chapter) + [
        "",
        "Design choices, given data and values the thesis does not print are listed in "
        "each part's page but not counted.",
        "",
        "## Headline findings",
        "",
    ]
    if own:
        L += ["This project's own findings (beyond the thesis; not verdicts on it, never counted):", ""] + own + [""]
    L += ["Errata marked as headlines:", ""] + (marked or ["- (none marked)"]) + [""]
    L += [
        "## Errata by kind",
        "",
        f"Counts of every claim that does not hold as printed, each with its most important case; all of them, with "
        f"the readings and the computations that checked them, are on [the errata page](@{ERRATA_PAGE}).",
        "",
    ]
    L += errata_by_kind(by_chapter) + ["", "## Pages", ""]
    L += [
        f"- [{title}](@{page_of(pid)})"
        + (" — the project's own results on the thesis' future work, never counted" if pid in OWN_PARTS else "")
        for pid, title, _ in PARTS
    ]
    L += [
        f"- [Errata](@{ERRATA_PAGE}): the full table (audit view) and the readings",
        f"- [Figure index](@{FIGURES_PAGE}): every figure with its thesis caption, script and the claims it supports",
        f'- [Campaign](@{CAMPAIGN_PAGE}): every "iff" and special case on many seeded systems (`make campaign`)',
        f"- [Benchmark]({bench_link}): timings are kept out of the report (`make bench`)",
        "",
    ]
    L += compact_figure_index(results) + _rules() + ["## Environment", ""] + environment_lines() + [""]
    return L


def errata_page(by_chapter) -> list[str]:
    """report/errata.md: every counted erratum, by kind, with its audit columns; the readings."""
    errata = [v for v in _thesis_verdicts(by_chapter) if v.verdict == ERRATUM and v.counted]
    L = [
        "# Errata",
        "",
        _nav(),
        "",
        f"Every claim that does not hold as printed, once ({len(errata)} in all), by kind from the most serious; "
        "*readings* gives the verdict under each reading the claim was judged under, *checked by* the independent "
        "computations that agree on it. The verdict rules are on [the front page](@REPORT.md#rules).",
        "",
    ]
    for kind in KIND_ORDER:
        of = [v for v in errata if v.erratum_kind == kind]
        if of:
            L += [f'<a id="{_kind_anchor(kind)}"></a>', "", f"## {kind} ({len(of)})", ""] + errata_table(of) + [""]
    return L + readings_definitions(by_chapter)


def compact_figure_index(results) -> list[str]:
    """The front page's figure index: number, status, where it is shown, files."""
    from .figures import index

    shown = {f.name for r in results for f in r.figures}
    shown |= {e.name for e in index.entries(results) if e.status == "redrawn schematic"}
    rows = [
        "## Figure index",
        "",
        f"Every figure of the thesis and beyond it; captions, scripts and claims in [the full index](@{FIGURES_PAGE}),"
        " all figures in one PDF: [figures/pdf/review.pdf](@figures/pdf/review.pdf).",
        "",
        "| figure | status | files |",
        "|---|---|---|",
    ]
    for e in index.entries(results) + index.extra_figures(results):
        name = e.number or e.name
        label = f"[{name}](@#{_fig_anchor(e.name)})" if e.name in shown else name
        files = (
            "—"
            if e.status == "not regenerable"
            else f"[PDF](@figures/pdf/{e.name}.pdf), [SVG](@figures/svg/{e.name}.svg)"
        )
        rows.append(f"| {label} | {e.status} | {files} |")
    return rows + [""]


def figures_page(results) -> list[str]:
    """report/figures.md: every thesis figure with its caption, status, script, files and claims;
    then the figures beyond the thesis."""
    from .figures import index

    shown = {f.name for r in results for f in r.figures}
    shown |= {e.name for e in index.entries(results) if e.status == "redrawn schematic"}
    L = [
        "# Figure index",
        "",
        _nav(),
        "",
        "Every figure of the thesis (its List of Figures), what became of it here, and the review PDF with all of "
        "them: [figures/pdf/review.pdf](@figures/pdf/review.pdf).",
        "",
    ]
    for e in index.entries(results) + index.extra_figures(results):
        head = f"**Figure {e.number}**" if e.number else f"**{e.name}** (beyond the thesis)"
        where = f" Shown [in its part](@#{_fig_anchor(e.name)})." if e.name in shown else ""
        files = (
            ""
            if e.status == "not regenerable"
            else f" Files: [PDF](@figures/pdf/{e.name}.pdf), [SVG](@figures/svg/{e.name}.svg)."
        )
        caption = f" Thesis caption: *{_cell(e.thesis_caption)}*" if e.thesis_caption else ""
        script = f" Script: `{e.script}`." if e.script else ""
        claims = f" Supports: {', '.join(_link(c) for c in e.claims)}." if e.claims else ""
        L.append(f"- {head} ({e.status}).{caption} Here: {_cell(e.note)}{where}{files}{script}{claims}")
    return L + [""]


def campaign_page(campaign) -> list[str]:
    """report/campaign.md: the counts of CAMPAIGN.json (nothing recomputed here)."""
    body = campaign_section(campaign)
    return ["# Campaign", "", _nav(), ""] + body[1:]


# ---------------------------------------------------------------- render
def render_pages(
    chapters, symbolic_steps, bench_link: str = "BENCH.md", campaign: dict | None = None
) -> dict[str, str]:
    """Every page of the report, its links resolved and checked.

    Parameters
    ----------
    chapters : list of replication.pipeline.ChapterRun
        Per example its ``result`` (ChapterResult) and ``verdicts``.
    symbolic_steps : list of dict or None
        The symbolic re-derivation steps (``symbolic.Step.as_dict()``).
    bench_link : str
    campaign : dict, optional
        The counts of ``CAMPAIGN.json`` (``make campaign``); None when it was not run.

    Returns
    -------
    dict[str, str]
        Page path relative to the output directory (``REPORT.md``, ``report/ch3.md``, …) → text.

    Raises
    ------
    ValueError
        More than :data:`MAX_HEADLINES` headlines, a headline without its sentence, or a
        reference that does not resolve (:func:`check_references`).
    """
    by_chapter = all_verdicts(chapters, symbolic_steps)
    results = [ch.result for ch in chapters]
    raw = {FRONT: front_page(by_chapter, results, bench_link)}
    for pid, title, chapter_ids in PARTS:
        raw[page_of(pid)] = part_page(pid, title, chapter_ids, by_chapter, results)
    raw[ERRATA_PAGE] = errata_page(by_chapter)
    raw[FIGURES_PAGE] = figures_page(results)
    raw[CAMPAIGN_PAGE] = campaign_page(campaign)
    pages = {path: wrap_prose(text) for path, text in resolve_links({p: "\n".join(L) for p, L in raw.items()}).items()}
    check_references(pages, known_ids(by_chapter, results))
    return pages


def render(chapters, symbolic_steps, bench_link: str = "BENCH.md", campaign: dict | None = None) -> str:
    """REPORT.md alone (the front page of :func:`render_pages`, which checks every page).

    Parameters
    ----------
    chapters, symbolic_steps, bench_link, campaign
        As for :func:`render_pages`.

    Returns
    -------
    str
        The text of REPORT.md.
    """
    return render_pages(chapters, symbolic_steps, bench_link, campaign)[FRONT]


def known_ids(by_chapter, results) -> set[str]:
    """Every id a report may mention: claims (all chapters' files and the derivation steps),
    assumptions of the chapters run, and the readings.

    Parameters
    ----------
    by_chapter : dict
        Chapter id -> the verdicts of its claims.
    results : list of ChapterResult
        The chapters run (their assumptions and findings).

    Returns
    -------
    set of str
    """
    ids = {v.id for ver in by_chapter.values() for v in ver}
    from .claims.readings import READINGS

    ids |= {a.id for r in results for a in r.assumptions} | set(READINGS)
    ids |= {f.id for r in results for f in r.findings if hasattr(f, "id")}
    from .claims.derivations import agreements

    for cid in {r.chapter for r in results}:
        ids |= {c.id for c in load_claims(cid)}
    ids |= set(agreements().values())  # a derivation step names the numerical claim it agrees with
    return ids


def _rules() -> list[str]:
    return [
        '<a id="rules"></a>',
        "",
        "## How to read a verdict",
        "",
        "- **REPRODUCED**: the recomputed value agrees with the printed one within half a unit of the last printed "
        "digit (a printed integer must equal the exact rational recomputation), and the printed statement needs no "
        "correction; a behaviour or theorem is confirmed as printed by an independent test; a derivation step is "
        "verified as printed by sympy.",
        "- **ERRATUM**: the printed value or statement is shown wrong: substituted into a constraint the theorem "
        "requires it leaves a residual the recomputed value does not (both residuals are shown); a counterexample "
        "to a theorem; or a statement or derivation that holds only after a correction (shown). Each erratum has a "
        "kind: typo, proof gap, false statement, data error, inconsistency.",
        "- **DIFFERS**: they disagree and neither is shown wrong; the note says what was tried.",
        "- **NOT CHECKABLE**: the thesis lacks what is needed; the note says what is missing.",
        "",
        "Erratum kinds: *typo* (a slip of notation, sign, index or dimension; the statement holds once it is "
        "fixed), *proof gap* (the argument does not establish the step; it holds for another reason or with "
        "another hypothesis), *false statement* (wrong as stated under every reading: a counterexample exists), "
        "*data error* (a printed number of a worked example is wrong), *inconsistency* (the text's own choice "
        "departs from its own stated rule or recommendation; nothing mathematical is false).",
        "",
        "- **Readings.** Where the text admits more than one consistent reading, a claim is computed and judged "
        "under every one: the same verdict under all is the verdict; a split is **DIFFERS (reading-dependent)** "
        "with every result in its part's readings table. A false statement fails under every reading.",
        "- **Choice invariance.** A verdict resting on a non-unique object (an LMI certificate, Z2, a generalised "
        "inverse, a controller structure, a horizon) records the choices it was checked over; if the outcome "
        "changes with the choice it is **DIFFERS (choice-dependent)** with the range.",
        "- **Derived verdicts.** A summary judged by the claims it summarises is shown with them and not counted.",
        "- **Checked by.** Every counted false statement and data error names two independent computations that "
        "agree (errata page).",
        "",
        "*Reproduction* (same data and computation: the printed numbers) is kept apart from *replication* (the "
        "claim tested independently: simulations, random systems, exact arithmetic), as ReScience does. Choices the "
        "thesis leaves open are listed as assumptions, with the claims that depend on them.",
        "",
    ]


def pinned_versions() -> dict[str, str]:
    """Package → pinned version from constraints.txt (empty outside a source checkout).

    Returns
    -------
    dict[str, str]
    """
    out = {}
    path = ROOT / "constraints.txt"
    if path.exists():
        for line in path.read_text().splitlines():
            if "==" in line and not line.startswith("#"):
                k, v = line.split("==", 1)
                out[k.strip().lower()] = v.strip()
    return out


def environment_lines() -> list[str]:
    pins = pinned_versions()
    lines = [f"- Python {sys.version_info.major}.{sys.version_info.minor}, {platform.system()} {platform.machine()}"]
    for p in PACKAGES:
        try:
            v = metadata.version(p)
        except metadata.PackageNotFoundError:
            v = "not installed"
        pin = pins.get(p)
        flag = "" if pin is None or pin == v else f" (**pinned {pin}: this run used a different version**)"
        lines.append(f"- {p} {v}{flag}")
    return lines
