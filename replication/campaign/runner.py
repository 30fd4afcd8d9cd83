"""The campaign as independent seeded tasks (:func:`tasks`), each run anywhere (:func:`run_task`),
merged as one serial run would count them (:func:`merge`), and the command line (:func:`main`).
"""

from __future__ import annotations

import json
import sys

import numpy as np

from ..families import CONSTRUCTIONS, FAMILIES
from .draw import ENTRY, KINDS, Reject, RngSource, draw_case
from .evaluate import evaluate_case
from .special import draw_identity_functional, draw_unknown_input_form, evaluate_corollary, evaluate_identity_functional
from .tally import Tally

__all__ = ["SEED", "COUNT", "COUNT_SPECIAL", "CHUNK", "tasks", "run_task", "merge", "run", "main"]


#: seed of every draw (any fixed value: only reproducibility matters)
SEED = 20081101
#: systems per (KIND, family) and per special case: about five minutes on one core
COUNT = 600
COUNT_SPECIAL = 1000


def _draw(kind_index: int, family_index: int, i: int, draw):
    """Draw with a seed of its own; a rejected draw continues from the same generator."""
    rng = np.random.default_rng([SEED, kind_index, family_index, i])
    for _ in range(200):
        try:
            return draw(RngSource(rng))
        except Reject:
            continue
    return None


#: draws per task: a few seconds of work, so that a cluster's workers share the campaign evenly
#: while a task's overhead (pickling, scheduling) stays negligible
CHUNK = 50


def tasks(count: int = COUNT, count_special: int = COUNT_SPECIAL, chunk: int = CHUNK) -> list[tuple]:
    """The campaign as independent tasks, in the order a serial run visits the draws.

    Each task is ``(what, a, b, start, stop)``: draws ``start … stop-1`` of the family ``b`` of
    KIND ``a`` (``what`` = "family"), of the identity-functional special case (a = with D), or of
    Corollary ``a`` (b = W deficient).  Every draw is seeded by its own indices (:func:`_draw`),
    so a task's result does not depend on where or with which others it runs.

    Parameters
    ----------
    count, count_special : int
        Draws per (KIND, construction) and per special case.
    chunk : int, optional
        Draws per task.

    Returns
    -------
    list of tuple
    """
    out = []

    def add(what, a, b, n):
        out.extend((what, a, b, i, min(i + chunk, n)) for i in range(0, n, chunk))

    for ki, kind in enumerate(KINDS):
        for fi, fam in enumerate(CONSTRUCTIONS):
            if fam in FAMILIES[kind].constructions:
                add("family", ki, fi, count)
    for with_D in (False, True):
        add("identity", with_D, None, count_special)
    for case_no in (1, 2, 3):
        for deficient in (False, True) if case_no < 3 else (False,):
            add("corollary", case_no, deficient, count_special // 2)
    return out


def run_task(task: tuple) -> tuple[dict, dict]:
    """One task of :func:`tasks`: (the tally's claims, the counters of what was drawn).

    Parameters
    ----------
    task : tuple

    Returns
    -------
    (dict, dict)
    """
    import warnings

    what, a, b, start, stop = task
    tally, dist = Tally(), {"drawn": 0, "rejected draws": 0}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for i in range(start, stop):
            if what == "family":
                kind, fam = KINDS[a], CONSTRUCTIONS[b]
                case = _draw(a, b, i, lambda src: draw_case(src, kind, fam))
                if case is None:
                    dist["rejected draws"] += 1
                    continue
                dist["drawn"] += 1
                evaluate_case(case, tally, dist)
            elif what == "identity":
                s = _draw(100, int(a), i, lambda src: draw_identity_functional(src, a))
                if s is not None:
                    evaluate_identity_functional(s, tally)
            else:
                s = _draw(200 + a, int(b), i, lambda src: draw_unknown_input_form(src, a, b))
                if s is not None:
                    evaluate_corollary(s, a, tally)
    return tally.claims, dist


def merge(todo, parts) -> tuple[Tally, dict]:
    """The tasks' results combined as one serial run would have counted them: counts added, and
    of equally small counterexamples the first in task order kept (the serial rule).

    Parameters
    ----------
    todo : list of tuple
        The tasks, in :func:`tasks` order.
    parts : list of (dict, dict)
        Their :func:`run_task` results, in the same order.

    Returns
    -------
    (Tally, dict)
    """
    tally = Tally()
    dists = {
        kind: {fam: {"drawn": 0, "rejected draws": 0} for fam in CONSTRUCTIONS if fam in FAMILIES[kind].constructions}
        for kind in KINDS
    }
    for task, (claims, dist) in zip(todo, parts):
        for cid, c in claims.items():
            m = tally.claims.setdefault(
                cid, dict(id=cid, statement=c["statement"], tried=0, agreed=0, undecided=0, counterexample=None)
            )
            for k in ("tried", "agreed", "undecided"):
                m[k] += c[k]
            cand, old = c["counterexample"], m["counterexample"]
            if cand is not None and (old is None or cand["size"] < old["size"]):
                m["counterexample"] = cand
        if task[0] == "family":
            into = dists[KINDS[task[1]]][CONSTRUCTIONS[task[2]]]
            for k, v in dist.items():
                into[k] = into.get(k, 0) + v
    return tally, dists


def run(count: int = COUNT, count_special: int = COUNT_SPECIAL, executor=None, chunk: int = CHUNK) -> dict:
    """Draw every family of every KIND ``count`` times and the special cases ``count_special``
    times (fixed seeds) and evaluate every claim.

    Parameters
    ----------
    count, count_special : int
    executor : concurrent.futures.Executor, optional
        Where the tasks run (:func:`replication.parallel.executor`: worker processes or a Dask
        cluster); default: in this process.  The result is the same whatever runs them.
    chunk : int, optional
        Draws per task (:func:`tasks`); the result does not depend on it either.

    Returns
    -------
    dict
        JSON-ready: seed, counts, claims (id, statement, tried, agreed, undecided,
        counterexample), and the distribution of what was drawn.
    """
    todo = tasks(count, count_special, chunk)
    if executor is None:
        parts = [run_task(t) for t in todo]
    else:
        futures = [executor.submit(run_task, t) for t in todo]
        parts = [f.result() for f in futures]
    tally, dists = merge(todo, parts)
    return {
        "generated_by": "python -m replication.campaign",
        "seed": SEED,
        "count_per_family": count,
        "count_per_special_case": count_special,
        "entries": f"integers in [-{ENTRY}, {ENTRY}]",
        "claims": tally.as_list(),
        "drawn": dists,
    }


def main(argv=None) -> int:
    """``python -m replication.campaign [--out CAMPAIGN.json] [--count N] [--count-special N]
    [--jobs N | --local-cluster N | --scheduler ADDRESS]``.

    Parameters
    ----------
    argv : list of str, optional

    Returns
    -------
    int
        0 (disagreements are findings, recorded in the file, not failures of the run); 2 for
        unusable arguments (e.g. --scheduler without the ``distributed`` extra).
    """
    import argparse

    from ..outputs import write_text
    from ..parallel import executor

    ap = argparse.ArgumentParser(
        prog="python -m replication.campaign", description=sys.modules[__package__].__doc__.split("\n\n")[0]
    )
    ap.add_argument("--out", default="CAMPAIGN.json", help="where to write the counts (default ./CAMPAIGN.json)")
    ap.add_argument("--count", type=int, default=COUNT, help=f"systems per KIND and family (default {COUNT})")
    ap.add_argument(
        "--count-special", type=int, default=COUNT_SPECIAL, help=f"systems per special case (default {COUNT_SPECIAL})"
    )
    where = ap.add_mutually_exclusive_group()
    where.add_argument("--jobs", type=int, default=1, help="worker processes on this machine (default 1)")
    where.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run on the Dask distributed cluster whose scheduler is at ADDRESS (e.g. tcp://host:8786; "
        "pip install .[distributed])",
    )
    where.add_argument(
        "--local-cluster",
        type=int,
        metavar="N",
        help="start a Dask LocalCluster of N single-threaded worker processes and run on it",
    )
    args = ap.parse_args(argv)
    try:
        with executor(jobs=args.jobs, scheduler=args.scheduler, local_cluster=args.local_cluster) as ex:
            result = run(args.count, args.count_special, executor=ex)
    except ImportError as exc:
        print(f"invalid input: {exc}", file=sys.stderr)
        return 2
    write_text(args.out, json.dumps(result, indent=1, sort_keys=True, allow_nan=False) + "\n")
    bad = [c for c in result["claims"] if c["tried"] != c["agreed"]]
    for c in result["claims"]:
        print(
            f"{c['id']}: {c['agreed']}/{c['tried']} agree" + (f", {c['undecided']} undecided" if c["undecided"] else "")
        )
    print(f"{len(result['claims'])} claims, {len(bad)} with disagreements; written to {args.out}", file=sys.stderr)
    return 0
