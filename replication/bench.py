"""`make bench`: writes BENCH.md — timings, machine-dependent, never part of REPORT.md.

Sections: the wall and CPU time of ``replicate`` itself (one and two worker processes), ``claims``
of each chapter served by the cache those runs wrote, the design's
cost against three thin SVDs of Σ on planted systems of growing size (every kind), the
sliding-mode integrator against ``solve_ivp``, and (when present) the PMSM closed-loop run
and the Chapter 5 LMI solves.
"""
from __future__ import annotations

import importlib
import platform
import sys
import time

import numpy as np

from . import planted
from .observers import SPECS
from .observers.backends import FloatOps
from .outputs import write_text

#: sizes n of the design-scaling table
SIZES = (8, 16, 32, 64, 128, 256, 512)
#: seed of the planted systems (any fixed value: only reproducibility matters)
SEED = 20081101


def _planted(kind: str, rng, n: int):
    """A planted system of size n for KIND, or None when the kind has no planted builder."""
    p, rt, r = 3, 1, max(2, n // 2)
    if kind == "neutral":
        return planted.neutral(rng, n, r, p, rt)
    if kind == "descriptor":
        return planted.descriptor(rng, n, n + max(1, n // 4), r, p, rt)
    builder = getattr(planted, kind.replace("-", "_"), None)
    return builder(rng, n, r, p, rt) if builder else None


def _best_of(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def _design_or_refusal(core, spec, system):
    """The design, or the first clause of the reason it was refused (a refusal is a result)."""
    from .errors import NotCertified, NumericallyUnreliable, ObserverDoesNotExist

    try:
        return core.design(spec, system)
    except (NumericallyUnreliable, ObserverDoesNotExist, NotCertified) as exc:
        return " ".join(str(exc).split())[:160].replace("|", "/")


def design_scaling() -> str:
    """Design time vs three thin SVDs of Σ, per kind and size (best of a few runs)."""
    from .observers import core

    lines = ["## Design cost against three SVDs of Σ", "",
             "Planted systems with an observer by construction (`replication.planted`: p = 3, r~ = 1 (0 for darouach), "
             "r = n/2; lipschitz with gamma = 1e-3). "
             "Design: `replication.observers.core.design` with the chapter's spec (existence conditions in their "
             "deciding form, Z2 by pole placement or, for lipschitz, the LMI; self-verification). Reference: three `numpy.linalg.svd(Sigma, "
             "full_matrices=False)` of the same Σ. Best of 3 runs (1 for n ≥ 256).", "",
             "| kind | n | Σ | design [s] | 3 SVDs of Σ [s] | ratio | verified |", "|---|---|---|---|---|---|---|"]
    for kind, spec in SPECS.items():
        rng = np.random.default_rng([SEED, len(kind)])
        for n in SIZES:
            pl = _planted(kind, rng, n)
            if pl is None:
                break
            S = np.asarray(spec.skeleton(pl.system, pl.system.L, FloatOps()).Sigma)
            rep = 1 if n >= 256 else 3
            holder = {}
            t_design = _best_of(lambda: holder.update(d=_design_or_refusal(core, spec, pl.system)), rep)
            t_svd = _best_of(lambda: [np.linalg.svd(S, full_matrices=False) for _ in range(3)], rep)
            d = holder["d"]
            ok = "yes" if not isinstance(d, str) and d.verification.ok else f"NO: {d}"
            lines.append(f"| {kind} | {n} | {S.shape[0]}×{S.shape[1]} | {t_design:.3f} | {t_svd:.3f} | "
                         f"{t_design / t_svd:.2f} | {ok} |")
    lines += ["", "Target (issue 7): within 5× of three SVDs of Σ at n = 256 and 512.", ""]
    return "\n".join(lines)


#: sizes n and functional counts p of the CLI design-path table (issue 18, item 3)
CLI_SIZES = (256, 512)


def _cli_planted(kind: str, n: int, p: int):
    """A planted system of size n with p functionals (r = n/2, r~ = 1; 0 for darouach)."""
    rng = np.random.default_rng([SEED, len(kind), n, p])
    r, rt = max(2, n // 2), 1
    if kind == "neutral":
        return planted.neutral(rng, n, r, p, rt)
    if kind == "descriptor":
        return planted.descriptor(rng, n, n + max(1, n // 4), r, p, rt)
    return getattr(planted, kind.replace("-", "_"))(rng, n, r, p, rt)


#: a CLI run of the table is stopped after this long (the Lipschitz LMI with p = n/4 is a large
#: semidefinite program: Clarabel alone takes ~100 s at n = 128, p = 32)
CLI_TIMEOUT = 300.0


def _cli_seconds(kind: str, path: str, repeat: int = 1) -> tuple[float, object]:
    """Best wall time of ``python -m replication design KIND --system path`` (stdout discarded)
    and its exit status ("timeout" when stopped after CLI_TIMEOUT)."""
    import subprocess

    best, rc = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        try:
            rc = subprocess.run([sys.executable, "-m", "replication", "design", kind, "--system", path],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=CLI_TIMEOUT).returncode
        except subprocess.TimeoutExpired:
            return float("inf"), "timeout"
        best = min(best, time.perf_counter() - t0)
    return best, rc


def cli_design_scaling() -> str:
    """The design through the CLI (reading the JSON, deciding, designing, verifying, the reaching
    region, writing the JSON) against three thin SVDs of Σ, at n = 256 and 512 with p = 3 and
    p = n/4, every kind; and the CLI's start-up."""
    import json
    import tempfile

    from . import campaign

    lines = ["## The design through the command line", "",
             "`python -m replication design KIND --system FILE.json` as a user runs it (a fresh process, the system "
             "file written as JSON, the answer written as JSON to /dev/null), on planted systems (r = n/2, r~ = 1, "
             "0 for darouach; lipschitz with gamma = 1e-3). *Beyond start-up* is its wall time minus that of the same "
             "command on a planted system of the same kind with n = 8, p = 3 (best of 3: interpreter, imports of the "
             "kind's path); reference: three `numpy.linalg.svd(Sigma, full_matrices=False)` of the same Σ in "
             "process. One run each.", "",
             "| kind | n | p | Σ | file [MB] | CLI [s] | beyond start-up [s] | 3 SVDs of Σ [s] | ratio | exit |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as tmp:
        def write(pl, name):
            data = campaign.system_data(pl.system)
            data.pop("class")
            path = f"{tmp}/{name}.json"
            with open(path, "w") as fh:
                json.dump(data, fh)
            return path
        startup = {}
        for kind, spec in SPECS.items():
            startup[kind], _ = _cli_seconds(kind, write(_cli_planted(kind, 8, 3), f"{kind}-small"), repeat=3)
            for n in CLI_SIZES:
                for p in (3, n // 4):
                    pl = _cli_planted(kind, n, p)
                    path = write(pl, f"{kind}-{n}-{p}")
                    S = np.asarray(spec.skeleton(pl.system, pl.system.L, FloatOps()).Sigma)
                    t_svd = _best_of(lambda: [np.linalg.svd(S, full_matrices=False) for _ in range(3)], 1)
                    t_cli, rc = _cli_seconds(kind, path)
                    beyond = t_cli - startup[kind]
                    mb = __import__("os").path.getsize(path) / 1e6
                    shown = (f"{t_cli:.2f} | {beyond:.2f}" if rc != "timeout" else
                             f"> {CLI_TIMEOUT:g} | > {CLI_TIMEOUT - startup[kind]:.0f}")
                    ratio = f"{beyond / t_svd:.2f}" if rc != "timeout" else f"> {(CLI_TIMEOUT - startup[kind]) / t_svd:.0f}"
                    lines.append(f"| {kind} | {n} | {p} | {S.shape[0]}×{S.shape[1]} | {mb:.1f} | {shown} | {t_svd:.2f} | "
                                 f"{ratio} | {rc} |")
    lines += ["", "Start-up (the same command on n = 8, p = 3, best of 3): " +
              ", ".join(f"{k} {v:.2f} s" for k, v in startup.items()) + ". Target (issue 18, items 3 and 4): "
              "beyond start-up within 5× three SVDs of Σ; start-up within 0.6 s (sympy, cvxpy, scipy.signal are "
              "imported only when used: cvxpy for lipschitz, scipy.signal when poles are placed).", ""]
    return "\n".join(lines)


def _load() -> str:
    import os

    return "load average {:.2f} {:.2f} {:.2f} (1, 5, 15 min)".format(*os.getloadavg())


def _timed_run(argv) -> tuple[float, float, object]:
    """Wall seconds, user+sys CPU seconds of the child (and its children) and the completed process."""
    import resource
    import subprocess

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "replication", *argv], capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), p


def replicate_timing(jobs=(1, 2)) -> str:
    """Wall and CPU time of ``python -m replication replicate`` into a temporary directory, with its
    per-stage progress lines (what `make replicate` costs once .venv exists) and the machine's load."""
    import os
    import tempfile

    lines = ["## `make replicate`", "",
             f"`python -m replication replicate --out DIR --jobs N` on this machine ({os.cpu_count()} cores), .venv "
             "already installed. Per-stage times are the progress lines the command prints (a stage's time is the "
             "task's own run time; with N > 1 the tasks overlap). CPU is user + system of every process of the run: "
             "the figure that does not depend on the load; the wall time does.", ""]
    for n in jobs:
        with tempfile.TemporaryDirectory() as d:
            load = _load()
            wall, cpu, p = _timed_run(["replicate", "--out", d, "--jobs", str(n)])
        status = "ok" if p.returncode == 0 else f"exit {p.returncode}"
        lines += [f"**--jobs {n}: {wall:.1f} s wall, {cpu:.1f} s CPU ({status}; {load} at the start).**", "",
                  "```", p.stderr.strip(), "```", ""]
    return "\n".join(lines)


def claims_timing() -> str:
    """``claims --chapter X --format json`` for every chapter, served by the claims cache that the
    ``replicate`` runs above have just written (replication/claims_cache.py)."""
    from .examples import CHAPTERS

    lines = ["## `claims --chapter X` from the cache", "",
             "Each chapter's rows as the replicate runs above stored them (`replication/claims_cache.py`; the key is "
             "a hash of the package files and installed versions, so a hit is the rows this code computes). A miss "
             "costs the chapter's run (its line above) plus its derivation steps.", "",
             f"{_load()} at the start.", "", "| chapter | wall s | CPU s | served from the cache |", "|---|---|---|---|"]
    for cid in CHAPTERS:
        wall, cpu, p = _timed_run(["claims", "--chapter", cid, "--format", "json"])
        hit = "yes" if p.returncode == 0 and "read from" in p.stderr else f"no (exit {p.returncode})"
        lines.append(f"| {cid} | {wall:.2f} | {cpu:.2f} | {hit} |")
    return "\n".join(lines + [""])


def _optional_section(module: str) -> str | None:
    try:
        mod = importlib.import_module(module)
    except ModuleNotFoundError:
        return None
    return mod.markdown() if hasattr(mod, "markdown") else None


def main() -> int:
    from .simulate import bench as integrator

    parts = ["# Benchmarks", "",
             "Generated by `make bench` (`python -m replication.bench`). Machine-dependent; not part of REPORT.md.", "",
             f"Machine: {platform.platform()}, Python {platform.python_version()}, {time.strftime('%Y-%m-%d')}.", "",
             replicate_timing(), claims_timing(), design_scaling(), cli_design_scaling(), integrator.markdown()]
    for module in ("replication.simulate.bench_pmsm", "replication.observers.lipschitz_bench"):
        sec = _optional_section(module)
        if sec:
            parts.append(sec)
    text = "\n".join(parts)
    write_text("BENCH.md", text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
