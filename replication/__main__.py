"""Command line interface (stable contract; the README's "Designing an observer" and each
command's --help describe it):

    python -m replication replicate [--only ch3,ch6] [--stage all|figures|report] [--out DIR] [--jobs N]
    python -m replication design KIND --system FILE.json [--exact] [--format json|text] [--printed-forms]
    python -m replication conditions KIND --system FILE.json [--exact] [--format json|text]
    python -m replication claims [--chapter chN] [--format table|json] [--no-cache]

Exit status: 0 success / designed; 1 the observer does not exist (JSON still printed);
2 invalid input (one line on stderr naming the problem); 3 internal error (a bug: please
report it); 4 numerically unreliable (no trustworthy answer in floating point; JSON still
printed); 5 not certified (Chapter 5: the necessary conditions hold, the sufficient LMI
fails; JSON still printed).  No traceback reaches the user.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from .errors import InvalidSystem, NotCertified, NumericallyUnreliable, ObserverDoesNotExist
from .formatting import to_json


# ------------------------------------------------------------ design, conditions
def cmd_design(args) -> int:
    from .design_cli import design_outcome, load_system

    spec, system, opts = load_system(args.kind, args.system, exact=args.exact)
    return _emit(design_outcome(args.kind, spec, system, opts, exact=args.exact, printed_forms=args.printed_forms),
                 args.format)


def cmd_conditions(args) -> int:
    from .design_cli import conditions_outcome, load_system

    spec, system, opts = load_system(args.kind, args.system, exact=args.exact)
    return _emit(conditions_outcome(args.kind, spec, system, opts, exact=args.exact), args.format)


def _emit(out, fmt: str) -> int:
    """Print the outcome (stdout) and its one line (stderr); return its exit status."""
    from .design_cli import render

    sys.stdout.write(render(out, fmt) + ("\n" if fmt == "json" else ""))
    if out.message:
        print(out.message, file=sys.stderr)
    return out.status


def _one_line(exc) -> str:
    return " ".join(str(exc).split())


# ----------------------------------------------------------------- replicate
def _chapters(only):
    """The chapters to run, in registry order, with the chapters a derived one needs added."""
    from .examples import CHAPTERS, DERIVED

    ids = list(CHAPTERS) if not only else [c.strip() for c in only.split(",") if c.strip()]
    bad = [c for c in ids if c not in CHAPTERS]
    if bad:
        raise InvalidSystem(f"--only/--chapter: unknown chapter(s) {', '.join(bad)}; available: {', '.join(CHAPTERS)}")
    need = set(ids) | {s for c in ids for s in DERIVED.get(c, ())}
    return [(c, CHAPTERS[c]) for c in CHAPTERS if c in need]


def run_chapters(only=None, progress=None, jobs: int = 1, symbolic=False):
    """Run the chapters (and optionally symbolic checks) and evaluate their claims.

    Parameters
    ----------
    only : str, optional
        Comma-separated chapter ids (default: all); the chapters a derived one needs are added.
    progress : callable(label, seconds), optional
    jobs : int, optional
        Worker processes; the chapters and the symbolic modules are independent tasks.
    symbolic : bool or iterable of str, optional
        True: every symbolic step; chapter ids: only the steps of those chapters' modules.

    Returns
    -------
    list of dict, or (list of dict, steps) when ``symbolic``
        Per chapter ``{"result", "verdicts"}``; steps as ``symbolic.Step.as_dict()`` (None when the
        ``symbolic`` package is not installed).
    """
    chapters, steps, _ = _run(only, progress, jobs, symbolic)
    return (chapters, steps) if symbolic is not False else chapters


#: submitted first, longest first (CPU seconds of a task with its figures, measured one by one): the short
#: tasks left at the end (the other symbolic modules, the schematics) fill in, so that the workers finish together
LONGEST_FIRST = ("ch4", "ch5", "beyond", "ch2", "ch6", "appc", "ch2_comparison", "ch3", "ch1", "appb", "ch3_theorem2",
                 "ch6_theorem2", "ch6_corollaries", "ch4_theorems")


def _run(only, progress, jobs, symbolic, draw=None):
    """The tasks of ``replicate``/``claims`` in worker processes: each chapter's run (and, with
    ``draw`` = (out_root, review), its figures), the symbolic modules, the schematic figures.
    Returns (chapters as :func:`run_chapters` gives them, steps, [(figure name, pickled figure)])."""
    from . import claims, figures
    from .examples import DERIVED
    from .parallel import draw_schematic, in_parallel, run_example, run_symbolic

    todo = _chapters(only)
    direct = [(cid, m) for cid, m in todo if cid not in DERIVED]
    modules = _symbolic_modules(symbolic)
    tasks = [(cid, (_chapter_label(cid, draw), run_example, (modname, draw))) for cid, modname in direct]
    tasks += [(m, (lambda steps, m=m: f"symbolic {m}: {len(steps)} derivation steps", run_symbolic, ((m,),)))
              for m in modules or ()]
    tasks.sort(key=lambda t: LONGEST_FIRST.index(t[0]) if t[0] in LONGEST_FIRST else len(LONGEST_FIRST))
    if draw is not None:
        tasks += [(name, (None, draw_schematic, (name, *draw))) for name in figures.SCHEMATICS]
    keys = [k for k, _ in tasks]
    outs = dict(zip(keys, in_parallel([t for _, t in tasks], jobs, progress)))
    results = {cid: outs[cid][0] for cid, _ in direct}
    drawn = [fig for cid, _ in direct for fig in outs[cid][1]]
    drawn += [outs[name] for name in (figures.SCHEMATICS if draw is not None else ())]
    parts = [outs[m] for m in modules or ()]
    steps = None if modules is None or any(p is None for p in parts) else [st for p in parts for st in p]
    by_id = {}
    for cid, modname in todo:  # registry order; a derived chapter comes after the ones it needs
        if cid in DERIVED:
            import importlib

            results[cid] = importlib.import_module(modname).run(by_id)
            if draw is not None:  # drawn here: a derived chapter runs in this process
                from .parallel import _draw

                drawn += [_draw(f.name, results[cid], *draw) for f in results[cid].figures]
        ver = claims.evaluate(cid, results[cid].recomputed)
        by_id.update({v.id: v for v in ver})
    out = []
    for cid, _ in todo:
        out.append({"result": results[cid], "verdicts": [by_id[c.id] for c in claims.load(cid)]})
    return out, steps, drawn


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


def write_review(results, drawn, out_root) -> None:
    """The review PDF ``figures/pdf/review.pdf``: every figure drawn (pickled by the workers) with
    its caption, in thesis order."""
    import pickle

    from .figures import index, style

    for name, blob in drawn:
        style.add_collected(name, pickle.loads(blob))
    rows = index.entries(results) + index.extra_figures(results)
    pages = [(e.name, (f"Figure {e.number}. Thesis: {e.thesis_caption}. " if e.number else "Beyond the thesis. ")
              + f"Here ({e.status}): {e.note}") for e in rows]
    style.write_review(out_root / "figures" / "pdf" / "review.pdf", pages)


def _progress(msg, dt) -> None:
    print(f"[{dt:6.2f} s] {msg}", file=sys.stderr, flush=True)


def cmd_replicate(args) -> int:
    from . import report
    from .outputs import write_text
    from .parallel import default_jobs

    out_root = Path(args.out).resolve() if args.out else Path.cwd()
    progress = _progress
    t_all = time.perf_counter()
    want_steps = args.stage in ("all", "report")
    jobs = args.jobs or default_jobs()
    review = args.only is None
    draw = (out_root, review) if args.stage in ("all", "figures") else None
    # the figures are drawn by the task that ran their chapter, as soon as it has run
    chapters, steps, drawn = _run(args.only, progress, jobs, True if want_steps else False, draw)
    if draw is not None:
        t0 = time.perf_counter()
        if review:
            write_review([ch["result"] for ch in chapters], drawn, out_root)
        progress(f"figures: {len(drawn)} figures in figures/pdf/ and figures/svg/"
                 + (" and the review figures/pdf/review.pdf" if review else ""), time.perf_counter() - t0)
    if want_steps:
        t0 = time.perf_counter()
        from .campaign_report import load_campaign

        pages = report.render_pages(chapters, steps, campaign=load_campaign(out_root))
        for rel, text in pages.items():  # REPORT.md and report/*.md
            write_text(out_root / rel, text)
        progress(f"report: REPORT.md and {len(pages) - 1} pages in report/ written", time.perf_counter() - t0)
        _store_claims(_claims_cache_key(), _complete_rows(chapters, steps), whole_run=args.only is None)
    progress(f"replicate: done ({jobs} worker process{'es' if jobs > 1 else ''})", time.perf_counter() - t_all)
    return 0


def cmd_claims(args) -> int:
    from .examples import CHAPTERS
    from .parallel import default_jobs

    wanted = [c.strip() for c in args.chapter.split(",") if c.strip()] if args.chapter else None
    if wanted:
        _chapters(args.chapter)  # an unknown chapter is refused before the cache is asked
    order = [c for c in CHAPTERS if c in wanted] if wanted else None  # the order claims_rows gives
    key = None if args.no_cache else _claims_cache_key()
    rows = None if key is None else _cached_rows(key, order)
    if rows is None:
        # only the chapters asked for (and those a derived one needs) and their derivation steps are
        # computed; the progress lines on stderr say what has finished
        chapters, steps = run_chapters(args.chapter, _progress, jobs=default_jobs(), symbolic=wanted or True)
        by_chapter = claims_rows_by_chapter(chapters, steps, wanted)
        rows = [r for part in by_chapter.values() for r in part]
        if key is not None:
            _store_claims(key, by_chapter, whole_run=not wanted)
    if args.format == "json":
        print(json.dumps(rows, indent=1, ensure_ascii=False, allow_nan=False))
    else:
        w = max(len(r["id"]) for r in rows) if rows else 10
        for r in rows:
            kind = r["erratum_kind"] or r["differs_kind"]
            print(f"{r['id']:<{w}}  {r['verdict'] + (f' ({kind})' if kind else ''):<13}  printed {r['printed']}  "
                  f"recomputed {r['recomputed']}" + (f"\n{'':<{w}}  note: {r['note']}" if r["note"] else "")
                  + "".join(f"\n{'':<{w}}  under {o['reading']}: {o['verdict']}" for o in r["readings"]))
    return 0


def _claims_cache_key() -> str:
    from .claims_cache import cache_key

    t0 = time.perf_counter()
    key = cache_key()
    _progress(f"claims cache: key {_shown(key)} (package files, installed versions)", time.perf_counter() - t0)
    return key


def _shown(key: str) -> str:
    from .claims_cache import KEY_SHOWN

    return key[:KEY_SHOWN]


def _cached_rows(key, order):
    from .claims_cache import cache_dir, load_rows

    t0 = time.perf_counter()
    rows = load_rows(key, order)
    what = ", ".join(order) if order else "every chapter"
    if rows is None:
        _progress(f"claims cache: miss for {what} (key {_shown(key)}): computing", time.perf_counter() - t0)
    else:
        _progress(f"claims cache: {len(rows)} rows of {what} read from {cache_dir()} (key {_shown(key)}; "
                  "--no-cache recomputes)", time.perf_counter() - t0)
    return rows


def _store_claims(key, by_chapter, whole_run) -> None:
    """Store the rows; a cache that cannot be written is said on stderr and does not fail the command."""
    from .claims_cache import cache_dir, store_rows

    t0 = time.perf_counter()
    try:
        store_rows(key, by_chapter, whole_run=whole_run)
    except OSError as exc:
        _progress(f"claims cache: not written to {cache_dir()} ({_one_line(exc)})", time.perf_counter() - t0)
        return
    _progress(f"claims cache: {len(by_chapter)} chapter(s) stored (key {_shown(key)})", time.perf_counter() - t0)


def _complete_rows(chapters, steps) -> dict[str, list[dict]]:
    """The rows of replicate's run that ``claims`` would print for their chapter: every derivation step
    was computed, so a chapter whose example ran is complete, and so is one with only derivation steps
    (Appendix A); the derivation rows of a chapter left out by --only are not."""
    from .examples import CHAPTERS

    ran = {ch["result"].chapter for ch in chapters}
    return {cid: rows for cid, rows in claims_rows_by_chapter(chapters, steps).items()
            if cid in ran or cid not in CHAPTERS}


def claims_rows(chapters, steps, wanted=None) -> list[dict]:
    """The rows ``claims`` prints (JSON-ready): for each chapter in ``wanted`` (default: all run) the
    claims the report counts — its own, then its derivation steps (Appendix A has only derivation steps)."""
    return [r for part in claims_rows_by_chapter(chapters, steps, wanted).values() for r in part]


def claims_rows_by_chapter(chapters, steps, wanted=None) -> dict[str, list[dict]]:
    """:func:`claims_rows` grouped by chapter id, in the order printed (what the ``claims`` cache
    stores, one entry a chapter)."""
    from .report import all_verdicts

    if wanted:  # the chapters a derived one needs were run, but only those asked for are listed
        chapters = [ch for ch in chapters if ch["result"].chapter in wanted]
    return {cid: to_json([v.as_dict() for v in ver]) for cid, ver in all_verdicts(chapters, steps).items()
            if not wanted or cid in wanted}


# ------------------------------------------------------------------ parser
def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {value}")
    return value


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit 2), as the contract requires."""

    def error(self, message):
        print(f"invalid input: {' '.join(message.split())} (see python -m replication --help)", file=sys.stderr)
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    from .design_cli import help_epilog

    p = _Parser(prog="python -m replication", formatter_class=argparse.RawDescriptionHelpFormatter,
                description="Replication suite and observer design tool for N. Nikraz (2008), Sliding Mode Functional "
                            "Observers.\nEach command has its own --help (design --help lists the kinds, the keys of "
                            "a system file and the exit statuses).")
    sub = p.add_subparsers(dest="cmd", required=True, parser_class=_Parser, metavar="COMMAND")
    r = sub.add_parser("replicate", help="recompute every chapter, figures and REPORT.md")
    r.add_argument("--only", help="comma-separated chapters, e.g. ch3,ch6")
    r.add_argument("--stage", choices=("all", "figures", "report"), default="all",
                   help="all (default): chapters, figures and REPORT.md; figures: figures only; report: REPORT.md "
                        "without drawing figures")
    r.add_argument("--out", help="directory to write REPORT.md and figures/ into (default: the current directory)")
    r.add_argument("--jobs", type=_positive_int, help="worker processes (default: the number of cores, at most 4); "
                   "the output does not depend on it")
    for name, what in (("design", "design an observer for your own system (a JSON file)"),
                       ("conditions", "evaluate every existence condition for your own system (a JSON file)")):
        d = sub.add_parser(name, help=what, description=what[0].upper() + what[1:] + ".",
                           epilog=help_epilog(name), formatter_class=argparse.RawDescriptionHelpFormatter)
        d.add_argument("kind", metavar="KIND", help="the system class: darouach, neutral, unknown-input, lipschitz "
                                                    "or descriptor (below)")
        d.add_argument("--system", required=True, metavar="FILE.json",
                       help="JSON object with the matrices under the thesis' letters (keys below)")
        d.add_argument("--exact", action="store_true", help="read the numbers exactly as typed and decide every "
                       "condition in exact rational arithmetic too; the exact decision decides")
        d.add_argument("--format", choices=("json", "text"), default="json",
                       help="json (default): the machine format, every key; text: a summary of about 60 lines")
        if name == "design":
            d.add_argument("--printed-forms", action="store_true",
                           help="also evaluate the thesis' printed and equivalent condition forms (printed_forms)")
    c = sub.add_parser("claims", help="list the claims with computed verdicts")
    c.add_argument("--chapter", help="comma-separated chapters, e.g. ch4 (default: all)")
    c.add_argument("--format", choices=("table", "json"), default="table",
                   help="table (default): one line a claim; json: every field")
    c.add_argument("--no-cache", action="store_true",
                   help="recompute even if the claims cache holds rows for this package and environment (the "
                        "cache is keyed on a hash of the package files and installed versions, so it is never "
                        "stale; replicate and claims write it)")
    return p


def main(argv=None) -> int:
    import warnings

    # the contract is one line on stderr: numerical warnings are not shown (every result
    # is checked for finiteness and verified before it is reported)
    warnings.simplefilter("ignore")
    parser = build_parser()
    args = parser.parse_args(argv)
    handlers = {"replicate": cmd_replicate, "design": cmd_design, "conditions": cmd_conditions, "claims": cmd_claims}
    try:
        return handlers[args.cmd](args)
    except InvalidSystem as exc:
        print(f"invalid input: {_one_line(exc)}", file=sys.stderr)
        return 2
    except NotCertified as exc:  # raised outside design (should not happen) — still no traceback
        print(_one_line(exc), file=sys.stderr)
        return 5
    except ObserverDoesNotExist as exc:  # raised outside design (should not happen) — still no traceback
        print(f"observer does not exist: {_one_line(exc)}", file=sys.stderr)
        return 1
    except NumericallyUnreliable as exc:
        print(f"numerically unreliable: {_one_line(exc)}", file=sys.stderr)
        return 4
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # stdout closed early (e.g. piped into head): not an error of ours
        return 0
    except Exception as exc:  # noqa: BLE001 — the contract: never a traceback to the user
        print(f"internal error (please report): {type(exc).__name__}: {_one_line(exc)}", file=sys.stderr)
        return 3


if __name__ == "__main__":
    sys.exit(main())
