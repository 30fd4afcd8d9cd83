"""The replication pipeline behind ``replicate`` and ``claims``: which chapters run, the tasks in
worker processes (each chapter's run and figures, the symbolic derivations, the schematic
figures), the claims evaluated, the review PDF, the report pages and the claims cache.  The
command line (:mod:`replication.__main__`) only parses its arguments and calls these.

Each stage returns a dataclass: :class:`ChapterRun` (one chapter's result and verdicts),
:class:`Run` (every chapter run, the symbolic steps, the figures drawn), :class:`Replicated`
(what ``replicate`` wrote).
"""

from __future__ import annotations

import importlib
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from .errors import InvalidSystem
from .formatting import to_json

__all__ = [
    "ChapterRun",
    "Run",
    "Replicated",
    "LONGEST_FIRST",
    "chapters_to_run",
    "run_chapters",
    "replicate",
    "write_review",
    "claims",
    "claims_rows",
    "claims_rows_by_chapter",
    "claims_cache_key",
    "cached_rows",
    "store_claims",
    "progress_line",
]

#: submitted first, longest first (CPU seconds of a task with its figures, measured one by one): the short
#: tasks left at the end (the other symbolic modules, the schematics) fill in, so that the workers finish together
LONGEST_FIRST = (
    "ch4",
    "ch5",
    "beyond",
    "ch2",
    "ch6",
    "appc",
    "ch2_comparison",
    "ch3",
    "ch1",
    "appb",
    "ch3_theorem2",
    "ch6_theorem2",
    "ch6_corollaries",
    "ch4_theorems",
)


@dataclass(frozen=True)
class ChapterRun:
    """One chapter as the pipeline gives it to the report and to ``claims``.

    Attributes
    ----------
    result : replication.examples._common.ChapterResult
        What the chapter's ``run()`` returned.
    verdicts : list of replication.claims.Verdict
        Its claims file's verdicts, in file order.
    """

    result: object
    verdicts: list


@dataclass(frozen=True)
class Run:
    """The tasks of one ``replicate``/``claims`` run.

    Attributes
    ----------
    chapters : list of ChapterRun
        In registry order (a derived chapter after the ones it needs).
    steps : list of dict or None
        The symbolic steps (``symbolic.Step.as_dict()``); None when none were asked for or the
        ``symbolic`` package is not installed.
    drawn : list of (str, bytes or None)
        (figure name, the pickled figure for the review PDF) for every figure drawn.
    """

    chapters: list
    steps: list | None = None
    drawn: list = ()


@dataclass(frozen=True)
class Replicated:
    """What ``replicate`` did: the run, the report pages written (path → text, empty for
    ``--stage figures``) and the worker processes used."""

    run: Run
    pages: dict
    jobs: int


def progress_line(msg, dt) -> None:
    """The progress line on stderr: ``[  1.23 s] what finished``.

    Parameters
    ----------
    msg : str
        What finished.
    dt : float
        How long it took (s).
    """
    print(f"[{dt:6.2f} s] {msg}", file=sys.stderr, flush=True)


# ------------------------------------------------------------------ chapters
def chapters_to_run(only) -> list[tuple[str, str]]:
    """The chapters to run, in registry order, with the chapters a derived one needs added.

    Parameters
    ----------
    only : str or None
        Comma-separated chapter ids (``--only``/``--chapter``); None or empty: all.

    Returns
    -------
    list of (str, str)
        (chapter id, module name).

    Raises
    ------
    InvalidSystem
        An unknown chapter id (the CLI's exit 2).
    """
    from .examples import CHAPTERS, DERIVED

    ids = list(CHAPTERS) if not only else [c.strip() for c in only.split(",") if c.strip()]
    bad = [c for c in ids if c not in CHAPTERS]
    if bad:
        raise InvalidSystem(f"--only/--chapter: unknown chapter(s) {', '.join(bad)}; available: {', '.join(CHAPTERS)}")
    need = set(ids) | {s for c in ids for s in DERIVED.get(c, ())}
    return [(c, CHAPTERS[c]) for c in CHAPTERS if c in need]


def run_chapters(only=None, progress=None, jobs: int = 1, symbolic=False, draw=None) -> Run:
    """Run the chapters (and optionally the symbolic checks and the figures) and evaluate their claims.

    The chapters and the symbolic modules are independent tasks in worker processes; a derived
    chapter (``examples.DERIVED``) runs afterwards in this process, from the verdicts of the ones
    it needs.

    Parameters
    ----------
    only : str, optional
        Comma-separated chapter ids (default: all); the chapters a derived one needs are added.
    progress : callable(label, seconds), optional
    jobs : int, optional
        Worker processes.
    symbolic : bool or iterable of str, optional
        True: every symbolic step; chapter ids: only the steps of those chapters' modules.
    draw : (Path, bool), optional
        (output root, review): each chapter's task also draws its figures, and the schematic
        figures are drawn; ``review`` keeps them for the review PDF.

    Returns
    -------
    Run
    """
    from .examples import DERIVED
    from .parallel import in_parallel

    todo = chapters_to_run(only)
    direct = [(cid, m) for cid, m in todo if cid not in DERIVED]
    modules = _symbolic_modules(symbolic)
    tasks = _tasks(direct, modules, draw)
    outs = dict(zip([k for k, _ in tasks], in_parallel([t for _, t in tasks], jobs, progress)))
    results = {cid: outs[cid][0] for cid, _ in direct}
    drawn = [fig for cid, _ in direct for fig in outs[cid][1]] + [outs[name] for name in _schematics(draw)]
    parts = [outs[m] for m in modules or ()]
    steps = None if modules is None or any(p is None for p in parts) else [st for p in parts for st in p]
    verdicts = _evaluate(todo, results, drawn, draw)
    return Run([ChapterRun(results[cid], verdicts[cid]) for cid, _ in todo], steps, drawn)


def _tasks(direct, modules, draw) -> list:
    """(key, (label, function, arguments)) for :func:`replication.parallel.in_parallel`, the longest first."""
    from .parallel import draw_schematic, run_example, run_symbolic

    tasks = [(cid, (_chapter_label(cid, draw), run_example, (modname, draw))) for cid, modname in direct]
    tasks += [
        (m, (lambda steps, m=m: f"symbolic {m}: {len(steps)} derivation steps", run_symbolic, ((m,),)))
        for m in modules or ()
    ]
    tasks.sort(key=lambda t: LONGEST_FIRST.index(t[0]) if t[0] in LONGEST_FIRST else len(LONGEST_FIRST))
    return tasks + [(name, (None, draw_schematic, (name, *draw))) for name in _schematics(draw)]


def _schematics(draw) -> tuple:
    from . import figures

    return figures.SCHEMATICS if draw is not None else ()


def _evaluate(todo, results, drawn, draw) -> dict:
    """Chapter id → its verdicts in file order; a derived chapter is run here first (and its figures
    drawn here: it runs in this process), from the verdicts of the chapters before it."""
    from . import claims
    from .examples import DERIVED

    by_id = {}
    for cid, modname in todo:  # registry order; a derived chapter comes after the ones it needs
        if cid in DERIVED:
            results[cid] = importlib.import_module(modname).run(by_id)
            if draw is not None:
                from .parallel import _draw

                drawn += [_draw(f.name, results[cid], *draw) for f in results[cid].figures]
        by_id.update({v.id: v for v in claims.evaluate(cid, results[cid].recomputed)})
    return {cid: [by_id[c.id] for c in claims.load(cid)] for cid, _ in todo}


def _chapter_label(cid, draw):
    if draw is None:
        return f"{cid}: run"
    return lambda out: f"{cid}: run and {len(out[1])} figures ({out[2]:.2f} s of them drawing)"


def _symbolic_modules(symbolic):
    """The symbolic modules to run for ``run_chapters``' ``symbolic`` (None: none, or the package is absent)."""
    if symbolic is False:
        return None
    try:
        import symbolic as sym
    except ImportError:
        return None
    return sym.MODULES if symbolic is True else sym.modules_of(symbolic)


# ----------------------------------------------------------------- replicate
def replicate(
    only=None, stage: str = "all", out_root: Path | None = None, jobs: int | None = None, progress=progress_line
) -> Replicated:
    """``python -m replication replicate``: the chapters, their figures, the review PDF, REPORT.md and
    report/*.md, and the claims cache.

    Parameters
    ----------
    only : str, optional
        Comma-separated chapters (``--only``); the review PDF is written only for a whole run.
    stage : {"all", "figures", "report"}
        all: chapters, figures and the report; figures: no report; report: no figures.
    out_root : Path, optional
        Where REPORT.md, report/ and figures/ are written (default: the current directory).
    jobs : int, optional
        Worker processes (default: :func:`replication.parallel.default_jobs`).
    progress : callable(label, seconds), optional

    Returns
    -------
    Replicated
    """
    from .parallel import default_jobs

    out_root = Path.cwd() if out_root is None else Path(out_root)
    t_all = time.perf_counter()
    jobs = jobs or default_jobs()
    want_steps, review = stage in ("all", "report"), only is None
    draw = (out_root, review) if stage in ("all", "figures") else None
    # the figures are drawn by the task that ran their chapter, as soon as it has run
    run = run_chapters(only, progress, jobs, True if want_steps else False, draw)
    if draw is not None:
        t0 = time.perf_counter()
        if review:
            write_review([ch.result for ch in run.chapters], run.drawn, out_root)
        progress(
            f"figures: {len(run.drawn)} figures in figures/pdf/ and figures/svg/"
            + (" and the review figures/pdf/review.pdf" if review else ""),
            time.perf_counter() - t0,
        )
    pages = _write_report(run, out_root, progress, whole_run=only is None) if want_steps else {}
    progress(f"replicate: done ({jobs} worker process{'es' if jobs > 1 else ''})", time.perf_counter() - t_all)
    return Replicated(run, pages, jobs)


def _write_report(run: Run, out_root: Path, progress, whole_run: bool) -> dict:
    """REPORT.md and report/*.md written; the claims rows of the run stored in the claims cache."""
    from . import report
    from .campaign_report import load_campaign
    from .outputs import write_text

    t0 = time.perf_counter()
    pages = report.render_pages(run.chapters, run.steps, campaign=load_campaign(out_root))
    for rel, text in pages.items():  # REPORT.md and report/*.md
        write_text(out_root / rel, text)
    progress(f"report: REPORT.md and {len(pages) - 1} pages in report/ written", time.perf_counter() - t0)
    store_claims(claims_cache_key(progress), _complete_rows(run), whole_run=whole_run, progress=progress)
    return pages


def write_review(results, drawn, out_root) -> None:
    """The review PDF ``figures/pdf/review.pdf``: every figure drawn (pickled by the workers) with
    its caption, in thesis order.

    Parameters
    ----------
    results : list of ChapterResult
        The chapters run (their figure specs give the captions).
    drawn : list of (str, bytes)
        (figure name, pickled figure), as :attr:`Run.drawn`.
    out_root : Path
        The output directory.
    """
    import pickle

    from .figures import index, style

    for name, blob in drawn:
        style.add_collected(name, pickle.loads(blob))
    rows = index.entries(results) + index.extra_figures(results)
    pages = [
        (
            e.name,
            (f"Figure {e.number}. Thesis: {e.thesis_caption}. " if e.number else "Beyond the thesis. ")
            + f"Here ({e.status}): {e.note}",
        )
        for e in rows
    ]
    style.write_review(out_root / "figures" / "pdf" / "review.pdf", pages)


# -------------------------------------------------------------- claims rows
def claims(chapter=None, use_cache: bool = True, progress=progress_line) -> list[dict]:
    """``python -m replication claims``: the rows of the chapters asked for, from the claims cache when
    it holds them, else computed (only those chapters, the ones a derived one needs, and their
    derivation steps) and stored.

    Parameters
    ----------
    chapter : str, optional
        Comma-separated chapter ids (``--chapter``); default: every chapter.
    use_cache : bool
        False for ``--no-cache``: recompute, neither read nor write the cache.
    progress : callable(label, seconds), optional

    Returns
    -------
    list of dict
        :func:`claims_rows`.

    Raises
    ------
    InvalidSystem
        An unknown chapter (refused before the cache is asked).
    """
    from .examples import CHAPTERS
    from .parallel import default_jobs

    wanted = [c.strip() for c in chapter.split(",") if c.strip()] if chapter else None
    if wanted:
        chapters_to_run(chapter)  # an unknown chapter is refused before the cache is asked
    order = [c for c in CHAPTERS if c in wanted] if wanted else None  # the order claims_rows gives
    key = claims_cache_key(progress) if use_cache else None
    rows = None if key is None else cached_rows(key, order, progress)
    if rows is None:
        # the progress lines on stderr say what has finished
        run = run_chapters(chapter, progress, jobs=default_jobs(), symbolic=wanted or True)
        by_chapter = claims_rows_by_chapter(run.chapters, run.steps, wanted)
        rows = [r for part in by_chapter.values() for r in part]
        if key is not None:
            store_claims(key, by_chapter, whole_run=not wanted, progress=progress)
    return rows


def claims_rows(chapters, steps, wanted=None) -> list[dict]:
    """The rows ``claims`` prints (JSON-ready): for each chapter in ``wanted`` (default: all run) the
    claims the report counts — its own, then its derivation steps (Appendix A has only derivation steps).

    Parameters
    ----------
    chapters : list of ChapterRun
    steps : list of dict or None
        The symbolic steps (``symbolic.Step.as_dict()``).
    wanted : list of str, optional
        Chapter ids to list (the chapters a derived one needs were run but are not listed).

    Returns
    -------
    list of dict
    """
    return [r for part in claims_rows_by_chapter(chapters, steps, wanted).values() for r in part]


def claims_rows_by_chapter(chapters, steps, wanted=None) -> dict[str, list[dict]]:
    """:func:`claims_rows` grouped by chapter id, in the order printed (what the ``claims`` cache
    stores, one entry a chapter).

    Parameters
    ----------
    chapters, steps, wanted
        As for :func:`claims_rows`.

    Returns
    -------
    dict[str, list of dict]
    """
    from .report import all_verdicts

    if wanted:  # the chapters a derived one needs were run, but only those asked for are listed
        chapters = [ch for ch in chapters if ch.result.chapter in wanted]
    return {
        cid: to_json([v.as_dict() for v in ver])
        for cid, ver in all_verdicts(chapters, steps).items()
        if not wanted or cid in wanted
    }


def _complete_rows(run: Run) -> dict[str, list[dict]]:
    """The rows of replicate's run that ``claims`` would print for their chapter: every derivation step
    was computed, so a chapter whose example ran is complete, and so is one with only derivation steps
    (Appendix A); the derivation rows of a chapter left out by --only are not."""
    from .examples import CHAPTERS

    ran = {ch.result.chapter for ch in run.chapters}
    return {
        cid: rows
        for cid, rows in claims_rows_by_chapter(run.chapters, run.steps).items()
        if cid in ran or cid not in CHAPTERS
    }


# -------------------------------------------------------------- claims cache
def claims_cache_key(progress=progress_line) -> str:
    """The claims cache's key for this package and environment (:func:`replication.claims_cache.cache_key`).

    Parameters
    ----------
    progress : callable(label, seconds), optional

    Returns
    -------
    str
    """
    from .claims_cache import cache_key

    t0 = time.perf_counter()
    key = cache_key()
    progress(f"claims cache: key {_shown(key)} (package files, installed versions)", time.perf_counter() - t0)
    return key


def _shown(key: str) -> str:
    from .claims_cache import KEY_SHOWN

    return key[:KEY_SHOWN]


def cached_rows(key, order, progress=progress_line):
    """The cached rows of the chapters ``order`` (None: every chapter), or None on a miss.

    Parameters
    ----------
    key : str
        :func:`claims_cache_key`.
    order : list of str or None
        The chapters, in the order printed.
    progress : callable(label, seconds), optional

    Returns
    -------
    list of dict or None
    """
    from .claims_cache import cache_dir, load_rows

    t0 = time.perf_counter()
    rows = load_rows(key, order)
    what = ", ".join(order) if order else "every chapter"
    if rows is None:
        progress(f"claims cache: miss for {what} (key {_shown(key)}): computing", time.perf_counter() - t0)
    else:
        progress(
            f"claims cache: {len(rows)} rows of {what} read from {cache_dir()} (key {_shown(key)}; "
            "--no-cache recomputes)",
            time.perf_counter() - t0,
        )
    return rows


def store_claims(key, by_chapter, whole_run, progress=progress_line) -> None:
    """Store the rows; a cache that cannot be written is said on stderr and does not fail the command.

    Parameters
    ----------
    key : str
        :func:`claims_cache_key`.
    by_chapter : dict[str, list of dict]
        :func:`claims_rows_by_chapter`.
    whole_run : bool
        Every chapter was run, in the order of ``claims`` without --chapter (stored as the whole table too).
    progress : callable(label, seconds), optional
    """
    from .claims_cache import cache_dir, store_rows

    t0 = time.perf_counter()
    try:
        store_rows(key, by_chapter, whole_run=whole_run)
    except OSError as exc:
        why = " ".join(str(exc).split())
        progress(f"claims cache: not written to {cache_dir()} ({why})", time.perf_counter() - t0)
        return
    progress(f"claims cache: {len(by_chapter)} chapter(s) stored (key {_shown(key)})", time.perf_counter() - t0)
