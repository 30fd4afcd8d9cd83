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

from .families import FAMILIES
from .observers import SPECS
from .observers.backends import FloatOps
from .outputs import write_text

__all__ = [
    "SIZES",
    "SEED",
    "design_scaling",
    "cli_design_scaling",
    "replicate_timing",
    "claims_timing",
    "SECTIONS",
    "replace_section",
    "main",
]


#: sizes n of the design-scaling table
SIZES = (8, 16, 32, 64, 128, 256, 512)
#: seed of the planted systems (any fixed value: only reproducibility matters)
SEED = 20081101


def _planted(kind: str, rng, n: int):
    """A planted system of size n for KIND (its family's sized builder: p = 3, r~ = 1, r = n/2)."""
    return FAMILIES[kind].sized(rng, n, max(2, n // 2), 3, 1)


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

    lines = [
        "## Design cost against three SVDs of Σ",
        "",
        "Planted systems with an observer by construction (`replication.families`: p = 3, r~ = 1 (0 for darouach), "
        "r = n/2; lipschitz with gamma = 1e-3). "
        "Design: `replication.observers.core.design` with the chapter's spec (existence conditions in their "
        "deciding form, Z2 by pole placement or, for lipschitz, the LMI; self-verification). Reference: three `numpy.linalg.svd(Sigma, "
        "full_matrices=False)` of the same Σ. Best of 3 runs (1 for n ≥ 256).",
        "",
        "| kind | n | Σ | design [s] | 3 SVDs of Σ [s] | ratio | verified |",
        "|---|---|---|---|---|---|---|",
    ]
    for kind, spec in SPECS.items():
        rng = np.random.default_rng([SEED, len(kind)])
        for n in SIZES:
            pl = _planted(kind, rng, n)
            S = np.asarray(spec.skeleton(pl.system, pl.system.L, FloatOps()).Sigma)
            rep = 1 if n >= 256 else 3
            holder = {}
            t_design = _best_of(lambda: holder.update(d=_design_or_refusal(core, spec, pl.system)), rep)
            t_svd = _best_of(lambda: [np.linalg.svd(S, full_matrices=False) for _ in range(3)], rep)
            d = holder["d"]
            ok = "yes" if not isinstance(d, str) and d.verification.ok else f"NO: {d}"
            lines.append(
                f"| {kind} | {n} | {S.shape[0]}×{S.shape[1]} | {t_design:.3f} | {t_svd:.3f} | "
                f"{t_design / t_svd:.2f} | {ok} |"
            )
    lines += ["", "Target (issue 7): within 5× of three SVDs of Σ at n = 256 and 512.", ""]
    return "\n".join(lines)


#: sizes n of the CLI design-path table (issue 18, item 3); p = 3 and p = n/4 at each
CLI_SIZES = (256, 512)
#: further (kind, n, p) rows: the issue's own case (a planted neutral system, n = 256, p = 65)
CLI_EXTRA = (("neutral", 256, 65),)


def _cli_planted(kind: str, n: int, p: int):
    """A planted system of size n with p functionals (r = n/2, r~ = 1; 0 for darouach)."""
    rng = np.random.default_rng([SEED, len(kind), n, p])
    return FAMILIES[kind].sized(rng, n, max(2, n // 2), p, 1)


#: CLI runs of a row, each paired with a run of the kind's n = 8 start-up right before it (the
#: pairs' median difference is the row's cost beyond start-up: drift of the machine's load
#: between the pairs cancels, within a pair mostly too); ``design --help`` is run as often
CLI_REPEAT = 3
#: a CLI run of the table is stopped after this long (a refusal to wait is a row of the table:
#: the Lipschitz LMI with p = n/4 is a semidefinite program with a cone of order 3(p - r~))
CLI_TIMEOUT = 120.0


def _cli_once(args: list, out=None) -> tuple[float, float, object]:
    """Wall time and CPU time (user + sys of the child process) of one run of
    ``python -m replication ARGS`` (stdout to the file ``out``, else discarded), and its exit
    status ("timeout" when stopped after CLI_TIMEOUT). CPU time is what a loaded machine
    inflates least."""
    import os
    import resource
    import subprocess

    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    try:
        with open(out or os.devnull, "w") as sink:
            rc = subprocess.run(
                [sys.executable, "-m", "replication", *args],
                stdout=sink,
                stderr=subprocess.DEVNULL,
                timeout=CLI_TIMEOUT,
            ).returncode
    except subprocess.TimeoutExpired:
        return float("inf"), float("inf"), "timeout"
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime), rc


def _cli_paired(args: list, small: list, repeat: int, out=None) -> dict:
    """``repeat`` runs of ARGS, each right after a run of SMALL (the start-up): the medians of
    both (wall, CPU) and the median of the paired CPU differences; stops at a timeout."""
    big, base, diff, rc = [], [], [], None
    for _ in range(repeat):
        b = _cli_once(small)
        w, c, rc = _cli_once(args, out)
        if rc == "timeout":
            return {"rc": rc}
        big.append((w, c))
        base.append(b[:2])
        diff.append(c - b[1])
    med = lambda xs: float(np.median(xs))  # noqa: E731
    return {
        "rc": rc,
        "wall": med([w for w, _ in big]),
        "cpu": med([c for _, c in big]),
        "start_cpu": med([c for _, c in base]),
        "beyond": med(diff),
    }


def _svd_seconds(S, repeat: int) -> tuple[float, float]:
    """Best wall and best CPU time of three thin SVDs of S in this process."""
    wall, cpu = float("inf"), float("inf")
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        for _ in range(3):
            np.linalg.svd(S, full_matrices=False)
        wall, cpu = min(wall, time.perf_counter() - t0), min(cpu, time.process_time() - c0)
    return wall, cpu


def _write_system(pl, path: str) -> str:
    """The planted system as the JSON file a user gives ``design`` (the thesis' letters)."""
    import json

    from . import campaign

    data = campaign.system_data(pl.system)
    data.pop("class")
    with open(path, "w") as fh:
        json.dump(data, fh)
    return path


def _in_process(kind: str, path: str) -> tuple[float, float, float]:
    """CPU seconds, in this process, of the CLI's three steps on the system file: reading and
    checking it (``design_cli.load_system``), the design (``design_outcome``: conditions,
    design, verification, reaching region) and writing the answer (``render``); best of 2."""
    from .design_cli import design_outcome, load_system, render

    best = [float("inf")] * 3
    for _ in range(2):
        c0 = time.process_time()
        spec, system, opts = load_system(kind, path)
        c1 = time.process_time()
        out = design_outcome(kind, spec, system, opts)
        c2 = time.process_time()
        render(out)
        c3 = time.process_time()
        best = [min(b, t) for b, t in zip(best, (c1 - c0, c2 - c1, c3 - c2))]
    return tuple(best)


def _cli_row(kind: str, spec, n: int, p: int, tmp: str, small: list) -> str:
    """One row of the CLI table: the design of a planted (kind, n, p) through the CLI."""
    import os

    pl = _cli_planted(kind, n, p)
    path, answer = _write_system(pl, f"{tmp}/{kind}-{n}-{p}.json"), f"{tmp}/answer.json"
    S = np.asarray(spec.skeleton(pl.system, pl.system.L, FloatOps()).Sigma)
    svd_wall, svd_cpu = _svd_seconds(S, 2)
    r = _cli_paired(["design", kind, "--system", path], small, CLI_REPEAT, out=answer)
    head = f"| {kind} | {n} | {p} | {S.shape[0]}×{S.shape[1]} | {os.path.getsize(path) / 1e6:.1f} |"
    if r["rc"] == "timeout":
        return (
            head
            + f" — | — | — | — | > {CLI_TIMEOUT:g} | — | — | {svd_cpu:.2f} | > {CLI_TIMEOUT / svd_wall:.0f} (wall) | timeout |"
        )
    read, design, write = _in_process(kind, path)
    return (
        head + f" {os.path.getsize(answer) / 1e6:.1f} | {read:.2f} | {design:.2f} | {write:.2f} | {r['wall']:.2f} | "
        f"{r['cpu']:.2f} | {r['beyond']:.2f} | {svd_cpu:.2f} | {r['beyond'] / svd_cpu:.2f} | {r['rc']} |"
    )


def cli_design_scaling(kinds=None) -> str:
    """The design through the CLI (reading the JSON, deciding, designing, verifying, the reaching
    region, writing the JSON) against three thin SVDs of Σ, at n = 256 and 512 with p = 3 and
    p = n/4, every kind; and the CLI's start-up."""
    import os
    import tempfile

    kinds = kinds or tuple(SPECS)
    lines = [
        "## The design through the command line",
        "",
        "`python -m replication design KIND --system FILE.json` as a user runs it (a fresh process, the system "
        "file written as JSON by the benchmark, the answer's JSON written to a file), on planted systems "
        "(r = n/2, r~ = 1, 0 for darouach; lipschitz with gamma = 1e-3); single-threaded BLAS. Times are CPU "
        "seconds (user + sys of the process), which other load on the machine inflates less than the wall time "
        f"(shown beside). Each row is {CLI_REPEAT} runs, each right after a run of the same command on a planted "
        "system of the same kind with n = 8, p = 3 (*start-up*: interpreter, the imports of the kind's path, a "
        "design that costs milliseconds); *beyond start-up* is the median of the pairs' CPU differences, *CPU* "
        "the median of the row's runs. Reference: three `numpy.linalg.svd(Sigma, full_matrices=False)` of the "
        "same Σ in this process (best of 2, CPU); *ratio* = beyond start-up / that. *read*, *design* and "
        "*write* are the CLI's three steps timed in this process (CPU, best of 2): `design_cli.load_system` "
        "(parse and check the file), `design_outcome` (deciding conditions, design, self-verification, reaching "
        "region) and `render` (the answer's JSON). Reading and writing grow with the data and the answer "
        "(n² and p·n numbers: parsing and printing a double costs about 0.4 µs each), the SVDs of Σ as n³: "
        "at n = 256 with p = n/4 they alone are several times three SVDs of an n × n Σ.",
        "",
        "| kind | n | p | Σ | file [MB] | answer [MB] | read [s] | design [s] | write [s] | wall [s] | CPU [s] "
        "| CPU beyond start-up [s] | 3 SVDs of Σ, CPU [s] | ratio | exit |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    startup, load0 = {}, os.getloadavg()
    with tempfile.TemporaryDirectory() as tmp:
        bare = [_cli_once(["design", "--help"]) for _ in range(CLI_REPEAT)]
        for kind in kinds:
            spec = SPECS[kind]
            small = ["design", kind, "--system", _write_system(_cli_planted(kind, 8, 3), f"{tmp}/{kind}-small.json")]
            runs = [_cli_once(small) for _ in range(CLI_REPEAT)]
            startup[kind] = (float(np.median([w for w, _, _ in runs])), float(np.median([c for _, c, _ in runs])))
            rows = [(n, p) for n in CLI_SIZES for p in (3, n // 4)] + [(n, p) for k, n, p in CLI_EXTRA if k == kind]
            for n, p in rows:
                lines.append(_cli_row(kind, spec, n, p, tmp, small))
    help_wall, help_cpu = (float(np.median([r[i] for r in bare])) for i in (0, 1))
    lines += [
        "",
        f"Start-up, CPU (wall) [s], median of {CLI_REPEAT} runs: `design --help` {help_cpu:.2f} "
        f"({help_wall:.2f}); the n = 8 design: "
        + ", ".join(f"{k} {v[1]:.2f} ({v[0]:.2f})" for k, v in startup.items())
        + ". Target (issue 18, items 3 "
        "and 4): beyond start-up within 5× three SVDs of Σ; start-up within 0.6 s. sympy, cvxpy, matplotlib "
        "and scipy.signal are imported only when used (tests/test_cli_speed.py): `scipy.signal.place_poles` "
        "is imported from its submodule without the rest of scipy.signal (`lazy.import_deferring_package`: "
        "scipy.stats and the windows alone cost about 0.4 s of CPU), and cvxpy (about 1 s with the scipy.stats "
        "it imports) only by the Lipschitz LMI, which the lipschitz start-up includes.",
        "",
        f"A row that exceeds {CLI_TIMEOUT:g} s is stopped. Lipschitz with p = n/4 is the Condition C LMI, "
        "already in its smallest equivalent form (`lipschitz.reduced_blocks`): a semidefinite program in R "
        "((p - r~) × (p - r~)), T (p - r~ columns by rank [G2 P2]) and β1, β2, whose matrix has order "
        "2(p - r~) + rank [G2 P2], solved twice (the maximum margin, then the least-norm certificate); its "
        "interior-point steps, not the CLI path, are the cost there.",
        "",
        f"Measured {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} on {os.cpu_count()} cores, in one run "
        f"of `python -m replication.bench --only cli`; 1-minute load average {load0[0]:.1f} at the start, "
        f"{os.getloadavg()[0]:.1f} at the end (other sessions share the machine: the wall times are inflated "
        "by it, the CPU times less).",
        "",
    ]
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

    lines = [
        "## `make replicate`",
        "",
        f"`python -m replication replicate --out DIR --jobs N` on this machine ({os.cpu_count()} cores), .venv "
        "already installed. Per-stage times are the progress lines the command prints (a stage's time is the "
        "task's own run time; with N > 1 the tasks overlap). CPU is user + system of every process of the run: "
        "the figure that does not depend on the load; the wall time does.",
        "",
    ]
    for n in jobs:
        with tempfile.TemporaryDirectory() as d:
            load = _load()
            wall, cpu, p = _timed_run(["replicate", "--out", d, "--jobs", str(n)])
        status = "ok" if p.returncode == 0 else f"exit {p.returncode}"
        lines += [
            f"**--jobs {n}: {wall:.1f} s wall, {cpu:.1f} s CPU ({status}; {load} at the start).**",
            "",
            "```",
            p.stderr.strip(),
            "```",
            "",
        ]
    return "\n".join(lines)


def claims_timing() -> str:
    """``claims --chapter X --format json`` for every chapter, served by the claims cache that the
    ``replicate`` runs above have just written (replication/claims_cache.py)."""
    from .examples import CHAPTERS

    lines = [
        "## `claims --chapter X` from the cache",
        "",
        "Each chapter's rows as the replicate runs above stored them (`replication/claims_cache.py`; the key is "
        "a hash of the package files and installed versions, so a hit is the rows this code computes). A miss "
        "costs the chapter's run (its line above) plus its derivation steps.",
        "",
        f"{_load()} at the start.",
        "",
        "| chapter | wall s | CPU s | served from the cache |",
        "|---|---|---|---|",
    ]
    for cid in CHAPTERS:
        wall, cpu, p = _timed_run(["claims", "--chapter", cid, "--format", "json"])
        hit = "yes" if p.returncode == 0 and "read from" in p.stderr else f"no (exit {p.returncode})"
        lines.append(f"| {cid} | {wall:.2f} | {cpu:.2f} | {hit} |")
    return "\n".join(lines + [""])


#: the modules whose ``markdown()`` is a section of BENCH.md after the integrator's, in order
SECTION_MODULES = ("replication.simulate.bench_pmsm", "replication.observers.lipschitz_bench")


def _module_section(module: str) -> str:
    """``module.markdown()``: a module of :data:`SECTION_MODULES` that is missing (renamed or removed)
    or has no ``markdown`` is an error, never a section silently left out of BENCH.md."""
    mod = importlib.import_module(module)
    if not callable(getattr(mod, "markdown", None)):
        raise AttributeError(f"{module}: a BENCH.md section module without markdown()")
    return mod.markdown()


#: sections `make bench` can also regenerate alone (``python -m replication.bench --only NAME``),
#: replacing that section of the existing BENCH.md and keeping the others as they are
SECTIONS = {"cli": ("## The design through the command line", cli_design_scaling)}


def replace_section(text: str, heading: str, section: str) -> str:
    """``text`` with the section under ``heading`` (up to the next heading of the same level)
    replaced by ``section``, or ``section`` appended when there is none.

    Parameters
    ----------
    text : str
        The Markdown document (BENCH.md).
    heading : str
        The section's heading line, e.g. "## The design through the command line".
    section : str
        The new section, its heading included.

    Returns
    -------
    str
    """
    lines = text.split("\n")
    if heading not in lines:
        return text.rstrip("\n") + "\n\n" + section
    start = lines.index(heading)
    end = next((i for i in range(start + 1, len(lines)) if lines[i].startswith("## ")), len(lines))
    return "\n".join(lines[:start] + section.rstrip("\n").split("\n") + [""] + lines[end:])


def main(argv=None) -> int:
    import argparse

    parser = argparse.ArgumentParser(prog="python -m replication.bench", description="write BENCH.md")
    parser.add_argument("--only", choices=sorted(SECTIONS), help="regenerate only this section of BENCH.md")
    args = parser.parse_args(argv)
    if args.only:
        from pathlib import Path

        heading, build = SECTIONS[args.only]
        section = build()
        write_text("BENCH.md", replace_section(Path("BENCH.md").read_text(), heading, section))
        print(section)
        return 0
    from .simulate import bench as integrator

    parts = [
        "# Benchmarks",
        "",
        "Generated by `make bench` (`python -m replication.bench`). Machine-dependent; not part of REPORT.md.",
        "",
        f"Machine: {platform.platform()}, Python {platform.python_version()}, {time.strftime('%Y-%m-%d')}.",
        "",
        replicate_timing(),
        claims_timing(),
        design_scaling(),
        cli_design_scaling(),
        integrator.markdown(),
    ]
    parts += [_module_section(module) for module in SECTION_MODULES]
    text = "\n".join(parts)
    write_text("BENCH.md", text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
