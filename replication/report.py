"""Render REPORT.md from the verdicts, the derivation steps, assumptions and figures.

Layout (as a reviewer reads it): the scoreboard (a row for every part of the thesis,
"not covered yet" where nothing is checked), the headline findings, one errata table;
then each part with its reproduction, replication and derivation tables, the design
choices and values the thesis does not print (never counted), assumptions, figures
(inline SVG, PDF for print) and the evidence, each finding stated once in an anchored
paragraph and linked from everywhere else.

The report holds no timings, dates, host names or absolute paths, so two runs in the
pinned environment give byte-identical files.  Timings live in BENCH.md.
"""
from __future__ import annotations

import platform
import re
import sys
from importlib import metadata
from pathlib import Path

from .claims import DIFFERS, DIFFERS_KINDS, ERRATUM, ERRATUM_KINDS, NOT_CHECKABLE, REPRODUCED, Verdict
from .claims import load as load_claims
from .claims.derivations import derivation_verdicts
from .campaign_report import campaign_section
from .formatting import unicode_math

__all__ = ["PARTS", "render", "pinned_versions", "all_verdicts"]

PACKAGES = ("numpy", "scipy", "sympy", "cvxpy", "clarabel", "matplotlib", "hypothesis", "pytest")
ROOT = Path(__file__).resolve().parent.parent
#: every part of the thesis, in order: (part id, title, chapter ids of claims that belong to it)
PARTS = (
    ("ch1", "Chapter 1: motivation (Luenberger and Utkin observers)", ("ch1",)),
    ("ch2", "Chapter 2: observers review (functional, Darouach, reduced-order, Utkin; the comparison study)",
     ("ch2", "ch2_comparison")),
    ("ch3", "Chapter 3: neutral-delay systems", ("ch3",)),
    ("ch4", "Chapter 4: unknown inputs and the PMSM drive", ("ch4",)),
    ("ch5", "Chapter 5: Lipschitz nonlinear systems", ("ch5",)),
    ("ch6", "Chapter 6: descriptor systems", ("ch6",)),
    ("ch7", "Chapter 7: conclusions", ("ch7",)),
    ("appa", "Appendix A: SRM observer error dynamics", ("appa",)),
    ("appb", "Appendix B: controllability, observability and minimal realisations", ("appb",)),
    ("appc", "Appendix C: the chattering problem", ("appc",)),
)
COUNTED = (REPRODUCED, ERRATUM, DIFFERS, NOT_CHECKABLE)


# ------------------------------------------------------------------ helpers
def _cell(text) -> str:
    s = "" if text is None else unicode_math(str(text))
    return s.replace("|", "\\|").replace("\n", " ")


def _anchor(claim_id: str) -> str:
    return "c-" + re.sub(r"[^a-z0-9]+", "-", claim_id.lower()).strip("-")


def _part_anchor(part_id: str) -> str:
    return f"part-{part_id}"


def _link(claim_id: str) -> str:
    """A link to the claim's row (every claim has one in its part's table)."""
    return f"[`{claim_id}`](#{_anchor(claim_id)}-row)"


def _short(text, limit: int = 220) -> str:
    s = unicode_math(str(text or "")).strip()
    if len(s) <= limit:
        return s
    cut = s.rfind(". ", 0, limit)
    return (s[: cut + 1] if cut > 60 else s[:limit].rstrip() + "…")


# -------------------------------------------------------------- the claims
def all_verdicts(chapters, symbolic_steps) -> dict[str, list[Verdict]]:
    """Chapter id → its verdicts: the example's claims, then its derivation steps.

    Parameters
    ----------
    chapters : list of dict
        ``{"result": ChapterResult, "verdicts": [Verdict]}`` per example.
    symbolic_steps : list of dict or None

    Returns
    -------
    dict[str, list of Verdict]
    """
    out: dict[str, list[Verdict]] = {}
    for ch in chapters:
        out.setdefault(ch["result"].chapter, []).extend(ch["verdicts"])
    for cid, ver in derivation_verdicts(symbolic_steps or []).items():
        out.setdefault(cid, []).extend(ver)
    return out


def _part_verdicts(by_chapter, chapter_ids) -> list[Verdict]:
    return [v for c in chapter_ids for v in by_chapter.get(c, [])]


def scoreboard(by_chapter) -> list[str]:
    """One row per part of the thesis; ERRATUM split by kind, DIFFERS by reading/choice
    dependence; uncounted entries (choices, data, derived summaries) apart."""
    ekinds, dkinds = list(ERRATUM_KINDS), list(DIFFERS_KINDS)
    cols = ([REPRODUCED, ERRATUM] + [("e", k) for k in ekinds] + [DIFFERS] + [("d", k) for k in dkinds]
            + [NOT_CHECKABLE])
    head = "| part | claims | " + " | ".join(_score_head(c) for c in cols) + " |"
    rows = [head, "|" + "---|" * (2 + len(cols))]
    total = dict.fromkeys(cols, 0)
    for pid, title, chapter_ids in PARTS:
        ver = [v for v in _part_verdicts(by_chapter, chapter_ids) if v.counted]
        if not ver:
            rows.append(f"| {title} | not covered yet |" + " |" * len(cols))
            continue
        c = {col: sum(_score_hit(v, col) for v in ver) for col in cols}
        for k in total:
            total[k] += c[k]
        rows.append(f"| [{title}](#{_part_anchor(pid)}) | {len(ver)} | " + " | ".join(str(c[k]) for k in cols) + " |")
    n = sum(total[k] for k in COUNTED)
    rows.append(f"| **all** | **{n}** | " + " | ".join(f"**{total[k]}**" for k in cols) + " |")
    return rows


def _score_head(col) -> str:
    return f"of which {col[1]}" if isinstance(col, tuple) else str(col)


def _score_hit(v: Verdict, col) -> bool:
    if isinstance(col, tuple):
        return (v.erratum_kind if col[0] == "e" else v.differs_kind) == col[1]
    return v.verdict == col


def headlines(by_chapter) -> list[str]:
    """One line per claim marked as a headline finding, linked to its evidence."""
    out = []
    for _, _, chapter_ids in PARTS:
        for v in _part_verdicts(by_chapter, chapter_ids):
            if v.headline and v.counted:
                what = v.correction or v.note or v.recomputed
                out.append(f"- **{v.verdict}{' (' + v.erratum_kind + ')' if v.erratum_kind else ''}** "
                           f"{_cell(v.where)}: {_cell(_short(v.statement, 140))} — {_cell(_short(what, 260))} "
                           f"({_link(v.id)})")
    return out or ["- (none marked)"]


def errata_table(by_chapter) -> list[str]:
    """Every counted ERRATUM once: where, printed, corrected, kind, the readings it was
    judged under, the computations that checked it, evidence link (the audit view)."""
    rows = ["| where | printed | corrected / shown | kind | readings | checked by | evidence |",
            "|---|---|---|---|---|---|---|"]
    for _, _, chapter_ids in PARTS:
        for v in _part_verdicts(by_chapter, chapter_ids):
            if v.verdict != ERRATUM or not v.counted:
                continue
            printed = v.printed if v.kind == "number" else v.statement
            corrected = v.correction or (v.recomputed if v.kind == "number" else v.note)
            rows.append(f"| {_cell(v.where)} | {_cell(_short(printed, 160))} | {_cell(_short(corrected, 260))} | "
                        f"{v.erratum_kind} | {_cell(readings_cell(v))} | {_cell('; '.join(v.checked_by)) or '—'} | "
                        f"{_link(v.id)} |")
    return rows


def readings_cell(v: Verdict) -> str:
    """The readings a verdict was computed under, compactly ("—" when the text is unambiguous)."""
    from .claims.readings import reading

    return ", ".join(f"{reading(o.reading).label}: {o.verdict}" for o in v.readings) or "—"


def claims_table(verdicts: list[Verdict]) -> list[str]:
    """One row per claim, short notes; the full evidence is linked."""
    rows = ["| id | where | printed | recomputed | verdict | note |", "|---|---|---|---|---|---|"]
    for v in verdicts:
        mark = _mark(v)
        dep = f" Depends on: {', '.join(v.depends_on)}." if v.depends_on else ""
        more = f" [evidence](#{_anchor(v.id)})" if (v.evidence or len(unicode_math(v.note or "")) > 220) else ""
        printed = v.printed if v.kind in ("number", "choice", "data") else _short(v.statement, 120)
        rows.append(f"| <a id=\"{_anchor(v.id)}-row\"></a>`{v.id}` | {_cell(v.where)} | {_cell(printed)} | "
                    f"{_cell(_short(v.recomputed, 200))} | {mark} | {_cell(_short(v.note))}{_cell(dep)}{more} |")
    return rows


def _mark(v: Verdict) -> str:
    """The verdict as a table cell: bold unless REPRODUCED, with its kind."""
    mark = v.verdict if v.verdict == REPRODUCED else f"**{v.verdict}**"
    kind = v.erratum_kind or v.differs_kind
    return mark + (f" ({kind})" if kind else "") + (" (derived, not counted)" if v.derived_from else "")


def evidence(verdicts: list[Verdict]) -> list[str]:
    """Anchored paragraphs with the full evidence of each claim that has more to say."""
    out = []
    for v in verdicts:
        long_note = len(unicode_math(v.note or "")) > 220
        if not (v.evidence or long_note or v.verdict == ERRATUM or v.checked_by or v.choices):
            continue
        out.append(f"<a id=\"{_anchor(v.id)}\"></a>**`{v.id}`** ({_cell(v.where)}; {v.verdict}"
                   + (f", {v.erratum_kind}" if v.erratum_kind else "") + f"). {_cell(v.statement)}")
        out.append("")
        body = [x for x in (v.note, v.correction and f"Correction: {v.correction}", v.evidence,
                            v.choices and f"Checked over the choices: {v.choices}.",
                            v.checked_by and f"Checked by: {'; '.join(v.checked_by)}.") if x]
        out.append("<details><summary>evidence</summary>\n\n" + _cell(" ".join(body)) + "\n\n</details>")
        out.append("")
    return out


# --------------------------------------------------------------- sections
def part_section(pid, title, chapter_ids, by_chapter, results) -> list[str]:
    """Everything about one part of the thesis."""
    ver = _part_verdicts(by_chapter, chapter_ids)
    L = [f"<a id=\"{_part_anchor(pid)}\"></a>", f"## {title}", ""]
    if not ver and not any(r.chapter in chapter_ids for r in results):
        return L + ["Not covered yet.", ""]
    groups = (("Reproduction: printed values", ("number",)), ("Replication: behaviours and theorems", ("behaviour", "theorem")),
              ("Derivations (symbolic re-derivation of each step)", ("derivation",)))
    for head, kinds in groups:
        sub = [v for v in ver if v.kind in kinds and v.counted]
        if sub:
            L += [f"### {head}", ""] + claims_table(sub) + [""]
    derived = [v for v in ver if v.derived_from]
    if derived:
        L += ["### Derived verdicts (summaries judged by the claims they summarise; not counted)", ""]
        L += claims_table(derived) + [""]
    L += readings_section(ver)
    apart = [v for v in ver if not v.counted and not v.derived_from]
    if apart:
        L += ["### Design choices, given data and values the thesis does not print (not counted)", ""]
        L += claims_table(apart) + [""]
    for res in (r for r in results if r.chapter in chapter_ids):
        L += _result_sections(res, ver)
    ev = evidence(ver)
    if ev:
        L += ["### Evidence", ""] + ev
    return L


def _result_sections(res, ver) -> list[str]:
    L = []
    if res.assumptions:
        L += ["### Assumptions", ""]
        for a in res.assumptions:
            using = [v.id for v in ver if a.id in v.depends_on]
            dep = f" Claims depending on it: {', '.join(_link(c) for c in using)}." if using else ""
            L.append(f"- `{a.id}`: {_cell(a.text)} *Why:* {_cell(a.why)}{dep}")
        L.append("")
    if res.figures:
        L += ["### Figures", ""]
        for f in res.figures:
            L += _figure_block(f)
    if res.findings:
        L += ["### Beyond the thesis", ""] + [f"- {_finding_line(x)}" for x in res.findings] + [""]
    return L


def _finding_line(x) -> str:
    """A 'beyond the thesis' paragraph; a project finding (``Finding``) gets an anchor of its id."""
    if hasattr(x, "id"):
        return f"<a id=\"{_anchor(x.id)}\"></a>**{_cell(x.title)}** {_cell(x.text)}"
    return _cell(x)


def own_findings(results) -> list[str]:
    """The project's own findings marked as headlines (beyond the thesis, never counted), linked."""
    return [f"- **{_cell(f.title)}** ([`{f.id}`](#{_anchor(f.id)}))" for r in results for f in r.findings
            if getattr(f, "headline", False)]


def readings_section(ver: list[Verdict]) -> list[str]:
    """Every claim of the part judged under readings: one table per question, the claim's
    verdict under each reading beside its combined verdict (readings defined once, in
    :func:`readings_definitions`)."""
    from .claims.readings import QUESTIONS, reading

    judged = [v for v in ver if v.readings]
    if not judged:
        return []
    L = ["### Readings (each claim judged under every reading; a split verdict is DIFFERS, reading-dependent)", ""]
    for q in dict.fromkeys(reading(v.readings[0].reading).question for v in judged):
        rows = [v for v in judged if reading(v.readings[0].reading).question == q]
        used = [o.reading for o in rows[0].readings]
        L += [f"*{_cell(QUESTIONS[q])}*", "",
              "| id | verdict | " + " | ".join(f"[{_cell(reading(r).label)}](#{_anchor(r)})" for r in used) + " |",
              "|---|---|" + "---|" * len(used)]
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
    L = ["## Readings", "",
         "Where the thesis admits more than one consistent reading, each is a named object shared by every claim it "
         "affects; a claim is computed and judged under all the readings of its question.", ""]
    for q, text in QUESTIONS.items():
        rs = [r for r in READINGS.values() if r.question == q and r.id in users]
        if not rs:
            continue
        L.append(f"- *{_cell(text)}*")
        L += [f"  - <a id=\"{_anchor(r.id)}\"></a>`{r.id}` ({_cell(r.label)}): {_cell(r.text)} *Why:* {_cell(r.why)} "
              f"Claims: {', '.join(_link(c) for c in users[r.id])}." for r in rs]
    return L + [""]


def _mark_outcome(o) -> str:
    return (o.verdict if o.verdict == REPRODUCED else f"**{o.verdict}**") + (f" ({o.erratum_kind})" if o.erratum_kind
                                                                          else "")


def _figure_block(f) -> list[str]:
    from .figures.catalogue import text_quote, thesis_caption

    number = _thesis_number(f.name)
    head = f"**Figure {number}**" if number else f"**{f.name}** (beyond the thesis)"
    quote = f" Thesis caption: *{_cell(thesis_caption(number))}*" if number else ""
    text = f.quote or (text_quote(number) if number else "")
    said = f" The text says: “{_cell(text)}”" if text else ""
    return [f"![{f.name}](figures/svg/{f.name}.svg)", "",
            f"{head} ([PDF](figures/pdf/{f.name}.pdf)).{quote}{said} Ours: {_cell(f.caption)} Supports: "
            + ", ".join(_link(c) for c in f.claims) + ". Assumptions: " + (", ".join(f"`{a}`" for a in f.assumptions)
                                                                          or "none") + ".", ""]


def _thesis_number(name: str) -> str | None:
    m = re.fullmatch(r"fig([0-9C])_(\d+)", name)
    return f"{m.group(1)}.{m.group(2)}" if m else None


# ---------------------------------------------------------------- render
def render(chapters, symbolic_steps, bench_link: str = "BENCH.md", campaign: dict | None = None) -> str:
    """The whole REPORT.md.

    Parameters
    ----------
    chapters : list of dict
        ``{"result": ChapterResult, "verdicts": [Verdict]}`` per example.
    symbolic_steps : list of dict or None
        The symbolic re-derivation steps (``symbolic.Step.as_dict()``).
    bench_link : str
    campaign : dict, optional
        The counts of ``CAMPAIGN.json`` (``make campaign``); None when it was not run.

    Returns
    -------
    str
    """
    by_chapter = all_verdicts(chapters, symbolic_steps)
    results = [ch["result"] for ch in chapters]
    L = ["# Replication report", "",
         "N. Nikraz, *Sliding Mode Functional Observers for Classes of Linear and Non-Linear Systems*, PhD thesis, 2008.",
         "",
         "Generated by `make replicate` (`python -m replication replicate`); do not edit by hand. Every recomputed value "
         "was produced by running the code when this file was written; every verdict was computed by the rules at the "
         "end of this page, none was written by hand.", "", "## Scoreboard", ""]
    L += scoreboard(by_chapter) + ["", "Design choices, given data and values the thesis does not print are listed in "
                                   "each part but not counted.", "", "## Headline findings", ""]
    own = own_findings(results)
    if own:
        L += ["### This project's own findings (beyond the thesis; not verdicts on it, never counted)", ""] + own + [""]
        L += ["### Errata marked as headlines", ""]
    L += headlines(by_chapter) + ["", "## Errata", "", "Every claim that does not hold as printed, once.", ""]
    L += errata_table(by_chapter) + [""] + readings_definitions(by_chapter)
    for pid, title, chapter_ids in PARTS:
        L += part_section(pid, title, chapter_ids, by_chapter, results)
    L += figure_index(results) + campaign_section(campaign) + _rules() + ["## Benchmark", "",
                     f"Timings are kept out of this report: see [{bench_link}]({bench_link}) (`make bench`).", "",
                     "## Environment", ""] + environment_lines() + [""]
    text = "\n".join(L)
    check_references(text, known_ids(by_chapter, results))
    return text


#: a mention of an id in prose: chapter prefix, a dot, an identifier (dots allowed inside)
_MENTION = re.compile(r"\b((?:ch\d|app[a-c]|ch2_comparison)\.[A-Za-z0-9_.]*[A-Za-z0-9_])")


def known_ids(by_chapter, results) -> set[str]:
    """Every id a report may mention: claims (all chapters' files and the derivation steps),
    assumptions of the chapters run, and the readings."""
    ids = {v.id for ver in by_chapter.values() for v in ver}
    from .claims.readings import READINGS

    ids |= {a.id for r in results for a in r.assumptions} | set(READINGS)
    ids |= {f.id for r in results for f in r.findings if hasattr(f, "id")}
    from .claims.derivations import agreements

    for cid in {r.chapter for r in results}:
        ids |= {c.id for c in load_claims(cid)}
    ids |= set(agreements().values())  # a derivation step names the numerical claim it agrees with
    return ids


def check_references(text: str, known: set[str]) -> None:
    """Refuse a report that links to an anchor it does not define or mentions an id nothing
    defines (a renamed claim, a typo in a note): every reference must resolve.

    Raises
    ------
    ValueError
        Naming the dangling links and unknown ids.
    """
    anchors = set(re.findall(r'<a id="([^"]+)"></a>', text))
    dangling = sorted(set(re.findall(r"\]\(#([^)]+)\)", text)) - anchors)
    unknown = sorted(set(_MENTION.findall(text)) - known)
    if dangling or unknown:
        raise ValueError(f"REPORT.md has unresolved references: links to missing anchors {dangling[:10]}, "
                         f"unknown ids {unknown[:10]}")


def figure_index(results) -> list[str]:
    """Every thesis figure: caption, status, script, PDF, claims; then the figures beyond the thesis."""
    from .figures import index

    rows = ["## Figure index", "",
            "Every figure of the thesis (its List of Figures), what became of it here, and the review PDF with all of "
            "them: [figures/pdf/review.pdf](figures/pdf/review.pdf).", "",
            "| figure | thesis caption | status | script | files | supports |", "|---|---|---|---|---|---|"]
    for e in index.entries(results) + index.extra_figures(results):
        files = (f"[PDF](figures/pdf/{e.name}.pdf), [SVG](figures/svg/{e.name}.svg)" if e.status != "not regenerable"
                 else _cell(e.note))
        rows.append(f"| {e.number or e.name} | {_cell(_short(e.thesis_caption, 120)) or '—'} | {e.status} | "
                    f"`{e.script}` | {files} | {', '.join(_link(c) for c in e.claims) or '—'} |")
    schem = [e for e in index.entries(results) if e.status == "redrawn schematic"]
    rows += ["", "### Schematic figures (redrawn)", ""]
    for e in schem:
        rows += [f"![{e.name}](figures/svg/{e.name}.svg)", "",
                 f"**Figure {e.number}** ([PDF](figures/pdf/{e.name}.pdf)). Thesis caption: *{_cell(e.thesis_caption)}* "
                 f"Drawn: {_cell(e.note)}", ""]
    return rows + [""]


def _rules() -> list[str]:
    return ["## How to read a verdict", "",
            "- **REPRODUCED**: the recomputed value agrees with the printed one within half a unit of the last printed "
            "digit (a printed integer must equal the exact rational recomputation), and the printed statement needs no "
            "correction; a behaviour or theorem is confirmed as printed by an independent test; a derivation step is "
            "verified as printed by sympy.",
            "- **ERRATUM**: the printed value or statement is shown wrong: substituted into a constraint the theorem "
            "requires it leaves a residual the recomputed value does not (both residuals are shown); a counterexample "
            "to a theorem; or a statement or derivation that holds only after a correction (shown). Each erratum has a "
            "kind: typo, proof gap, false statement, data error.",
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
            "agree (errata table).",
            "",
            "*Reproduction* (same data and computation: the printed numbers) is kept apart from *replication* (the "
            "claim tested independently: simulations, random systems, exact arithmetic), as ReScience does. Choices the "
            "thesis leaves open are listed as assumptions, with the claims that depend on them.", ""]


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
