"""Running the independent tasks of ``replicate`` and ``claims`` (a chapter's run and its figures,
a symbolic module, a schematic figure) in worker processes, with :mod:`concurrent.futures`.

Every task is deterministic and self-contained (seeded, no shared state; a figure is written to
its own files), so the results — and REPORT.md and the figures made from them — do not depend
on the number of workers or on the order in which tasks finish; only the order of the progress
lines on stderr does.  Results come back in task order.
"""

from __future__ import annotations

import time
from contextlib import contextmanager

__all__ = ["run_example", "run_symbolic", "draw_schematic", "default_jobs", "in_parallel", "executor", "MAX_JOBS"]

#: more workers than this gains nothing: the longest single task bounds the wall time
MAX_JOBS = 4


def run_example(modname: str, draw=None):
    """One chapter's ``run()``, and its figures when ``draw`` = (out_root, review) is given.

    Parameters
    ----------
    modname : str
        The chapter's module (a value of ``examples.CHAPTERS``).
    draw : (path, bool), optional
        Where to draw its figures and whether to keep them for the review PDF; None: no figures.

    Returns
    -------
    ((ChapterResult, list of (str, bytes or None), float), float)
        The result, each figure's name with the pickled figure kept for the review PDF (None
        without review), the seconds spent drawing; then the seconds of the whole task.
    """
    import importlib

    t0 = time.perf_counter()
    res = importlib.import_module(modname).run()
    t1 = time.perf_counter()
    drawn = [_draw(f.name, res, *draw) for f in res.figures] if draw is not None else []
    t2 = time.perf_counter()
    return (res, drawn, t2 - t1), t2 - t0


def draw_schematic(name: str, out_root, review: bool):
    """A block-diagram figure (drawn from its description, no chapter result).

    Parameters
    ----------
    name : str
        The figure's name (``fig1_1``, …).
    out_root : path
        The output directory (``figures/pdf``, ``figures/svg`` below it).
    review : bool
        Keep the pickled figure for the review PDF.

    Returns
    -------
    ((str, bytes or None), float)
        As for :func:`run_example`'s figures; then the seconds of the task.
    """
    t0 = time.perf_counter()
    return _draw(name, None, out_root, review), time.perf_counter() - t0


def _draw(name: str, result, out_root, review: bool):
    """Draw figure ``name`` into ``out_root``; (name, the pickled figure for the review PDF or None)."""
    import pickle

    from . import figures
    from .figures import style

    if review:
        style.collect_for_review()
    figures.make(name, result, out_root)
    kept = style.take_collected() if review else {}
    blob = pickle.dumps(kept[name]) if name in kept else None
    for fig in kept.values():
        style.plt.close(fig)
    return name, blob


def run_symbolic(modules=None):
    """The symbolic re-derivations of ``modules`` (default: all) as ``Step.as_dict()`` records
    (``symbolic`` package; None when it is not installed).

    Parameters
    ----------
    modules : list of str, optional
        Modules of ``symbolic.MODULES``; None: all of them.

    Returns
    -------
    (list of dict or None, float)
        The steps' records and the seconds spent.
    """
    t0 = time.perf_counter()
    try:
        import symbolic
    except ImportError:
        return None, 0.0
    names = symbolic.MODULES if modules is None else modules
    return [s.as_dict() for s in symbolic.run_modules(names)], time.perf_counter() - t0


def default_jobs() -> int:
    """Worker processes for ``replicate``: the machine's cores, at most MAX_JOBS.

    Returns
    -------
    int
    """
    import os

    return max(1, min(MAX_JOBS, os.cpu_count() or 1))


def in_parallel(tasks, jobs: int, progress=None) -> list:
    """Run ``[(label, fn, args)]`` in ``jobs`` worker processes (inline when 1); results in task order.

    Each ``fn(*args)`` returns ``(value, seconds)``; ``progress(text, seconds)`` is called as each
    task finishes (``label`` is a string or a function of the value; nothing is reported for a
    label or a value of None).  Tasks are submitted in the order given, so the longest should come first.
    Workers are forked where the platform allows it (they inherit the imported modules), else
    spawned; every argument and value is pickled either way.

    Parameters
    ----------
    tasks : list of (label, callable, tuple)
        The tasks.
    jobs : int
        Worker processes (1: run inline).
    progress : callable, optional
        ``progress(text, seconds)``, called as each task finishes.

    Returns
    -------
    list
        The tasks' values, in task order.
    """
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    def report(label, out):
        if progress and label is not None and out[0] is not None:
            progress(label(out[0]) if callable(label) else label, out[1])

    outs = [None] * len(tasks)
    if jobs <= 1:
        for i, (label, fn, arg) in enumerate(tasks):
            outs[i] = fn(*arg)
            report(label, outs[i])
        return [o[0] for o in outs]
    method = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
    with ProcessPoolExecutor(max_workers=jobs, mp_context=multiprocessing.get_context(method)) as pool:
        futures = {pool.submit(fn, *arg): i for i, (_, fn, arg) in enumerate(tasks)}
        for fut in as_completed(futures):
            i = futures[fut]
            outs[i] = fut.result()
            report(tasks[i][0], outs[i])
    return [o[0] for o in outs]


#: what a Dask worker process must see before numpy loads: single-threaded BLAS, as the Makefile sets
#: for this process (results then do not depend on the thread count, so neither does CAMPAIGN.json)
WORKER_ENV = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


@contextmanager
def executor(jobs: int = 1, scheduler: str | None = None, local_cluster: int | None = None):
    """A :class:`concurrent.futures.Executor` for independent seeded tasks, or None (run inline).

    Parameters
    ----------
    jobs : int, optional
        Worker processes on this machine (``ProcessPoolExecutor``); 1: None, run inline.
    scheduler : str, optional
        Address of a running Dask ``distributed`` scheduler (e.g. ``tcp://host:8786``): the tasks
        run on its workers, which must have this package installed (``pip install .[distributed]``).
    local_cluster : int, optional
        Start a Dask ``LocalCluster`` of this many single-threaded worker processes (with
        :data:`WORKER_ENV`) for the duration of the block.

    Yields
    ------
    concurrent.futures.Executor or None

    Raises
    ------
    ImportError
        ``scheduler`` or ``local_cluster`` without the ``distributed`` package (one line).
    """
    if scheduler is None and local_cluster is None:
        if jobs <= 1:
            yield None
            return
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        method = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
        with ProcessPoolExecutor(max_workers=jobs, mp_context=multiprocessing.get_context(method)) as pool:
            yield pool
        return
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise ImportError("--scheduler/--local-cluster need Dask distributed: pip install .[distributed]") from None
    if scheduler is not None:
        with Client(scheduler) as client:
            yield client.get_executor()
        return
    with (
        LocalCluster(
            n_workers=local_cluster, threads_per_worker=1, processes=True, dashboard_address=None, env=dict(WORKER_ENV)
        ) as cluster,
        Client(cluster) as client,
    ):
        yield client.get_executor()
