"""Nothing half-written (issue 12, part 5): interrupted writers leave every output either
absent, the previous one, or the new one whole.

* ``python -m replication replicate --only ch3 --out DIR`` (REPORT.md, the figures' PDF and
  SVG) is interrupted with SIGINT and with SIGKILL at random moments (fixed seed) among its
  writes, once into a directory holding the previous outputs and once into an empty one, and
  every file is compared byte for byte with an uninterrupted reference run;
* each writer (REPORT.md's ``outputs.write_text``, ``style.save`` for a figure, ``bench.main`` for
  BENCH.md, ``symbolic``'s ``--json`` writer) runs in a loop in a subprocess that is killed in the
  middle of its writing (SIGINT and SIGKILL), and its output is compared with the same writer's
  uninterrupted output;
* a control: a plain ``open(path, "w")`` writer interrupted the same way *is* caught half-written,
  so the comparison can fail.

Signals go to the process group of the run this test started (``start_new_session``), as Ctrl-C
does for a ``make replicate`` in a terminal.  Everything is written under pytest's tmp_path.
"""
from __future__ import annotations

import os
import random
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
#: fixed seed of the kill delays (reproducible "random" interruption points)
SEED = 20081101
#: a subprocess must be gone this long after its signal (SIGINT lets atomic_path clean up)
EXIT_TIMEOUT = 60


def env(first=None) -> dict:
    path = os.pathsep.join([str(first)] * (first is not None) + [str(ROOT)])
    return {**os.environ, "PYTHONPATH": path, "OPENBLAS_NUM_THREADS": "1", "PYTHONWARNINGS": "ignore"}


def start(args, cwd=None, first=None) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, *args], cwd=cwd or ROOT, env=env(first), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)


def interrupt(p: subprocess.Popen, sig: int) -> None:
    """Send ``sig`` to the process group of ``p`` (a run this test started) and wait for it."""
    if p.poll() is None:
        os.killpg(p.pid, sig)
    try:
        p.wait(timeout=EXIT_TIMEOUT)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        pytest.fail(f"the run did not stop within {EXIT_TIMEOUT} s of signal {sig}")


def outputs(root: Path) -> dict[str, bytes]:
    """Every file under ``root`` that is not a writer's temporary file, by relative path."""
    return {str(f.relative_to(root)): f.read_bytes() for f in root.rglob("*")
            if f.is_file() and not (f.name.startswith(".") and f.name.endswith(".tmp"))}


def temporaries(root: Path) -> list[str]:
    return [f.name for f in root.rglob(".*.tmp")]


def assert_whole(found: dict, new: dict, previous: dict) -> tuple[int, int]:
    """Each output is the previous one or the new one, byte for byte; returns (new, previous) counts."""
    n_new = n_prev = 0
    for name, data in found.items():
        if data == new.get(name):
            n_new += 1
        elif data == previous.get(name):
            n_prev += 1
        else:
            raise AssertionError(f"{name}: neither the previous nor the new file ({len(data)} bytes; new "
                                 f"{len(new.get(name, b''))}, previous {len(previous.get(name, b''))})")
    return n_new, n_prev


# ----------------------------------------------------------------------- replicate
@pytest.mark.slow
def test_an_interrupted_replicate_leaves_no_half_written_output(tmp_path):
    """A whole reference run and two interrupted runs start together; each interrupted run is
    stopped a random moment after its first new output appeared (so the signal lands among
    the writes, not before them), and its outputs are compared with the reference's.

    The runs see no ``symbolic`` package (a stub that fails to import, which replicate handles
    as for an installation without it): its ten seconds of derivations write nothing and would
    only lengthen the test."""
    rng = random.Random(SEED)
    stub = tmp_path / "no-symbolic" / "symbolic"
    stub.mkdir(parents=True)
    (stub / "__init__.py").write_text("raise ImportError('left out to keep the interruption test short')\n")
    argv = ["-m", "replication", "replicate", "--only", "ch3", "--jobs", "1", "--out"]
    ref = tmp_path / "reference"

    def run(out):
        return start(argv + [str(out)], cwd=tmp_path, first=stub.parent)

    p_ref = run(ref)
    names = ["REPORT.md"] + [f"figures/{ext}/{n}.{ext}" for n in ("fig3_1", "fig3_plant") for ext in ("pdf", "svg")]
    previous = {k: b"previous " + k.encode() + b"\n" for k in names}  # an older run's outputs (some of them)
    runs = []
    for sig, seeded in ((signal.SIGINT, True), (signal.SIGKILL, False)):
        d = tmp_path / f"run-{sig.name}"
        for k, v in (previous.items() if seeded else ()):
            (d / k).parent.mkdir(parents=True, exist_ok=True)
            (d / k).write_bytes(v)
        d.mkdir(exist_ok=True)
        runs.append((sig, d, seeded, run(d)))
    snapshots = []
    for sig, d, seeded, p in runs:
        base = previous if seeded else {}
        wait_for(lambda d=d, base=base: any(v != base.get(k) for k, v in outputs(d).items()), p)
        delay = rng.uniform(0.0, 1.5)
        time.sleep(delay)
        interrupt(p, sig)
        snapshots.append((sig, d, seeded, delay, outputs(d), len(temporaries(d))))
    assert p_ref.wait(timeout=600) == 0
    new = outputs(ref)
    assert set(names) <= set(new)
    for sig, _d, seeded, delay, found, tmp_left in snapshots:
        base = previous if seeded else {}
        n_new, n_prev = assert_whole(found, new, base)
        print(f"\n[replicate, {sig.name} {delay:.2f} s after its first output] {n_new} new, {n_prev} previous, "
              f"{len(new) - n_new - n_prev} absent of {len(new)}; temporary files left: {tmp_left}")
        assert n_new >= 1 and set(found) <= set(new)
        if seeded:
            assert set(previous) <= set(found)  # nothing the previous run had is lost


def wait_for(cond, p: subprocess.Popen, timeout: float = 120) -> None:
    t0 = time.perf_counter()
    while not cond():
        assert p.poll() is None, "the run ended before the condition"
        assert time.perf_counter() - t0 < timeout, "timed out"
        time.sleep(0.02)


# --------------------------------------------------------------- each writer, in a loop
BIG = 4_000_000  # characters per write: long enough that a kill lands inside a write

DRIVERS = {
    "REPORT.md": """
        from replication.outputs import write_text
        text = "".join(f"line {i} of a long report\\n" for i in range(BIG // 26))
        while True:
            write_text(OUT / "REPORT.md", text)
    """,
    "figure": """
        from replication.figures import style
        fig, ax = style.figure()
        for i in range(20):
            ax.plot(range(2000), [((j * (i + 3)) % 97) / 97 for j in range(2000)])
        ax.set(xlabel="j [-]", ylabel="y [-]")  # style.save refuses a figure without axis labels
        while True:
            style.save(fig, OUT, "loop")
    """,
    "BENCH.md": """
        import os, types
        import replication.bench as bench
        import replication.simulate.bench as integrator
        for name, obj in list(vars(bench).items()):  # every section of bench.main (the timings) is stubbed:
            if isinstance(obj, types.FunctionType) and obj.__module__ == bench.__name__ and name != "main":
                setattr(bench, name, lambda *a, **k: "")  # only its assembly and writing of BENCH.md run
        bench.design_scaling = lambda *a, **k: "".join(f"| row {i} |\\n" for i in range(BIG // 12))
        integrator.markdown = lambda *a, **k: "integrator section\\n"
        os.chdir(OUT)
        import contextlib, io
        while True:
            with contextlib.redirect_stdout(io.StringIO()):
                bench.main()
    """,
    "symbolic --json": """
        from symbolic.__main__ import write_json
        data = [{"id": f"step{i}", "detail": "x" * 60, "status": "holds"} for i in range(BIG // 100)]
        while True:
            write_json(str(OUT / "symbolic.json"), data)
    """,
    "control: plain open()": """
        import time
        text = "".join(f"line {i}\\n" for i in range(BIG // 12))
        while True:
            with open(OUT / "plain.txt", "w") as fh:
                for k in range(0, len(text), 200_000):
                    fh.write(text[k:k + 200_000])
                    fh.flush()
                    time.sleep(0.002)
    """,
}


def driver(name: str, out: Path, once: bool) -> list[str]:
    body = textwrap.dedent(DRIVERS[name])
    if once:  # the reference: the loop body exactly once
        body = body.replace("while True:", "for _ in range(1):")
    head = f"import sys\nfrom pathlib import Path\nBIG = {BIG}\nOUT = Path({str(out)!r})\n"
    return ["-c", head + body]


def wait_for_first_output(d: Path, p: subprocess.Popen) -> None:
    wait_for(lambda: bool(outputs(d)), p)


@pytest.mark.parametrize("name", [n for n in DRIVERS if not n.startswith("control")])
def test_each_writer_interrupted_mid_write_leaves_a_whole_file(tmp_path, name):
    ref = tmp_path / "reference"
    ref.mkdir()
    p_ref = start(driver(name, ref, once=True))  # the reference: one uninterrupted write, at the same time
    rng = random.Random(f"{SEED}-{name}")
    runs = []
    for sig in (signal.SIGINT, signal.SIGKILL):
        d = tmp_path / sig.name
        d.mkdir()
        runs.append((sig, d, start(driver(name, d, once=False))))
    snapshots = []
    for sig, d, p in runs:  # both loops run at once; each is stopped a random moment after its first write
        wait_for_first_output(d, p)
        time.sleep(rng.uniform(0.05, 0.6))
        interrupt(p, sig)
        snapshots.append((sig, outputs(d), temporaries(d)))
    assert p_ref.wait(timeout=300) == 0
    new = outputs(ref)
    assert new
    for sig, found, tmp_left in snapshots:
        assert set(found) == set(new)
        assert_whole(found, new, {})
        if sig == signal.SIGINT:  # KeyboardInterrupt: atomic_path removes its temporary file
            assert not tmp_left, tmp_left
        print(f"\n[{name}, {sig.name}] whole; temporary files left: {len(tmp_left)}")


def test_the_check_catches_a_plain_writer_half_way(tmp_path):
    """The control: a writer that truncates and rewrites in place is found half-written."""
    ref = tmp_path / "reference"
    ref.mkdir()
    subprocess.run([sys.executable, *driver("control: plain open()", ref, once=True)], env=env(), timeout=300,
                   check=True)
    new = outputs(ref)
    rng = random.Random(SEED)
    caught = 0
    for i in range(3):
        d = tmp_path / f"run{i}"
        d.mkdir()
        p = start(driver("control: plain open()", d, once=False))
        wait_for_first_output(d, p)
        time.sleep(rng.uniform(0.05, 0.3))
        interrupt(p, signal.SIGKILL)
        try:
            assert_whole(outputs(d), new, {})
        except AssertionError:
            caught += 1
        shutil.rmtree(d)
    print(f"\n[control] plain writer caught half-written in {caught} of 3 interruptions")
    assert caught >= 1
