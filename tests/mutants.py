"""``make mutants``: does ``make test`` notice when a gate the answers depend on is broken?

Each mutant below is a small edit a sceptical reviewer would try: a gate loosened, a tolerance
made 1000x looser, two verdicts swapped.  For each, the working tree's tracked files are copied
into a temporary directory, the edit is applied there (never here), and ``make test`` runs in
the copy with this checkout's ``.venv``.  A mutant is *killed* when ``make test`` fails, and
*survives* when it passes; the script exits 1 if any survives or no longer applies.

A mutant names the file, the function whose body it edits and the exact text it replaces (once,
inside that function).  When the code changes, a pattern that no longer matches is reported as
"does not apply": update it here.  CI does not run this (it takes a fast-tier run per mutant).

    python tests/mutants.py               # every mutant, `make test` each (-x: stops at the first failure)
    python tests/mutants.py --list        # what would be applied
    python tests/mutants.py --only NAME   # one mutant
"""
from __future__ import annotations

import argparse
import ast
import os
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Mutant:
    name: str
    path: str  # file in the repository
    function: str  # the function whose body is edited
    old: str  # exact text, found once in that function
    new: str
    why: str


MUTANTS = (
    Mutant("verify-relative-gate", "replication/observers/core.py", "verify",
           "if not v <= VERIFY_RTOL}", "if not v <= VERIFY_RTOL * 1e6}",
           "verify() accepts relative residuals a million times larger"),
    Mutant("verify-forward-gate", "replication/observers/core.py", "verify",
           "if not v <= VERIFY_FORWARD_RTOL}", "if not v <= VERIFY_FORWARD_RTOL * 1e6}",
           "verify() accepts residuals a million times the size of the data"),
    Mutant("verify-pole-gate", "replication/observers/core.py", "verify",
           "bad = [e for e in errs if not e <= POLE_RTOL]", "bad = [e for e in errs if not e <= POLE_RTOL * 1e6]",
           "verify() accepts poles far from the requested ones"),
    Mutant("rank-tolerance-1000x", "replication/linalg.py", "rank_decision",
           "tol = rel * s[0] if s[0] > 0 else 0.0", "tol = 1000 * rel * s[0] if s[0] > 0 else 0.0",
           "rank decisions with a 1000x looser tolerance"),
    # the statement branch's last rule: a failing statement with a residual the recomputed value
    # does not have is an ERRATUM, without evidence it DIFFERS (claims/verdicts.py; update the
    # pattern when those rules are rewritten)
    Mutant("statement-erratum-differs-swapped", "replication/claims/verdicts.py", "_decide_statement",
           'return (ERRATUM, why) if err else (DIFFERS, "")', 'return (DIFFERS, why) if err else (ERRATUM, "")',
           "ERRATUM and DIFFERS swapped for failing statements"),
)


def apply(m: Mutant, root: Path) -> str | None:
    """Edit ``root/m.path`` in place; None on success, else why the mutant does not apply."""
    f = root / m.path
    text = f.read_text(encoding="utf-8")
    fn = next((node for node in ast.walk(ast.parse(text)) if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
               and node.name == m.function), None)
    if fn is None:
        return f"no function {m.function} in {m.path}"
    lines = text.splitlines(keepends=True)
    start = sum(len(x) for x in lines[:fn.lineno - 1])
    end = sum(len(x) for x in lines[:fn.end_lineno])
    body = text[start:end]
    if body.count(m.old) != 1:
        return f"{m.old!r} occurs {body.count(m.old)} times in {m.path}:{m.function} (needs exactly 1)"
    f.write_text(text[:start] + body.replace(m.old, m.new) + text[end:], encoding="utf-8")
    return None


def copy_tree(dst: Path) -> None:
    """The files of this working tree git does not ignore (uncommitted changes too) and its .venv as a link."""
    files = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=ROOT,
                           capture_output=True, check=True).stdout
    for name in filter(None, files.decode().split("\0")):
        src = ROOT / name
        if src.is_file():
            (dst / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst / name)
    os.symlink(ROOT / ".venv", dst / ".venv")


def run_tests(root: Path) -> int:
    # the copy's own package comes first on the path (the .venv's editable install points here);
    # STAMP= : the linked .venv is used as it is, never reinstalled from the copy
    env = {**os.environ, "PYTHONPATH": str(root)}
    return subprocess.run(["make", "test", "STAMP=", "PYTEST_ARGS=-x -p no:cacheprovider"], cwd=root, env=env,
                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", action="append", help="run only this mutant (repeatable)")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    args = ap.parse_args(argv)
    chosen = [m for m in MUTANTS if not args.only or m.name in args.only]
    if args.list or not chosen:
        for m in MUTANTS:
            print(f"{m.name}: {m.why} ({m.path}:{m.function})")
        return 0 if chosen else 2
    if not (ROOT / ".venv" / "bin" / "python").exists():
        print("mutants: run `make venv` first", file=sys.stderr)
        return 2
    bad = 0
    for m in chosen:
        with tempfile.TemporaryDirectory(prefix="mutant-") as tmp:
            root = Path(tmp)
            copy_tree(root)
            problem = apply(m, root)
            if problem:
                print(f"{m.name}: DOES NOT APPLY: {problem}", flush=True)
                bad += 1
                continue
            rc = run_tests(root)
        killed = rc != 0
        bad += not killed
        print(f"{m.name}: {'killed' if killed else 'SURVIVED'} ({m.why}; make test exit {rc})", flush=True)
    print(f"{len(chosen) - bad} of {len(chosen)} mutants killed", flush=True)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
