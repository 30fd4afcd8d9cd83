"""The cache of ``claims``: each chapter's claim rows, keyed so that it never serves a stale result.

``replicate`` (when it computes every derivation step) and ``claims`` store the rows ``claims``
prints (``claims_rows``, JSON-ready) per chapter; a later ``claims`` prints them from here in a
fraction of a second instead of recomputing the chapter.  ``claims --no-cache`` recomputes.

The key is a SHA-256 over everything a row can depend on:

- every file of the ``replication`` and ``symbolic`` packages (source, the claims TOML files,
  data), by path relative to the package and content;
- the installed distributions and their versions (the pinned versions of constraints.txt after
  ``make venv``; the versions actually imported are what decides a number), and
  constraints.txt itself when the package runs from a source checkout;
- the Python version and the machine architecture.

Any change to one of them gives another key, hence a miss: an entry can only be read by the
code and environment that wrote it.  Entries live in ``$NIKRAZ_REPLICATION_CACHE`` (default
``$XDG_CACHE_HOME/nikraz-replication``, else ``~/.cache/nikraz-replication``), one directory a key,
one JSON file a chapter; entries of other keys are left alone (another checkout may use them)
and can be deleted at any time.  An unreadable entry counts as a miss and is rewritten.
"""

from __future__ import annotations

import hashlib
import json
import os
import platform
import sys
from importlib import metadata
from pathlib import Path

from .outputs import write_text

__all__ = ["cache_key", "cache_dir", "load_rows", "store_rows", "KEY_SHOWN"]

#: hex digits of the key shown in the progress lines (64 bits: enough to tell keys apart by eye)
KEY_SHOWN = 16

#: the packages whose files the key hashes
_PACKAGES = ("replication", "symbolic")


def _package_roots() -> list[Path]:
    import importlib.util

    roots = []
    for name in _PACKAGES:
        spec = importlib.util.find_spec(name)
        if spec is not None and spec.submodule_search_locations:
            roots.append(Path(next(iter(spec.submodule_search_locations))))
    return roots


def _hash_tree(h, root: Path) -> None:
    """Every file under ``root`` but compiled bytecode, in sorted path order, path and content."""
    for path in sorted(
        p for p in root.rglob("*") if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".pyc"
    ):
        rel = path.relative_to(root.parent).as_posix().encode()
        data = path.read_bytes()
        h.update(b"%d:%s%d:" % (len(rel), rel, len(data)))
        h.update(data)


def _environment_text() -> str:
    dists = sorted({f"{(d.metadata['Name'] or '').lower()}=={d.version}" for d in metadata.distributions()})
    constraints = Path(__file__).resolve().parent.parent / "constraints.txt"
    pins = constraints.read_text(encoding="utf-8") if constraints.is_file() else ""
    return "\n".join([sys.version, platform.machine(), *dists, "constraints.txt:", pins])


def cache_key(roots=None) -> str:
    """The SHA-256 (hex) of the package files and the environment (module docstring).

    Parameters
    ----------
    roots : list of pathlib.Path, optional
        Package directories to hash (default: the installed ``replication`` and ``symbolic``).

    Returns
    -------
    str
    """
    h = hashlib.sha256()
    for root in roots if roots is not None else _package_roots():
        _hash_tree(h, Path(root))
    env = _environment_text().encode()
    h.update(b"env%d:" % len(env))
    h.update(env)
    return h.hexdigest()


def cache_dir() -> Path:
    """Where the entries live (module docstring).

    Returns
    -------
    pathlib.Path
        ``$NIKRAZ_REPLICATION_CACHE``, else ``$XDG_CACHE_HOME/nikraz-replication``, else
        ``~/.cache/nikraz-replication`` (created when the first entry is written).
    """
    if os.environ.get("NIKRAZ_REPLICATION_CACHE"):
        return Path(os.environ["NIKRAZ_REPLICATION_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "nikraz-replication"


def _entry(key: str, name: str) -> Path:
    return cache_dir() / f"claims-{key}" / f"{name}.json"


#: the entry listing the chapters of a whole run, in the order ``claims`` without --chapter prints them
_ALL = "_all"


def load_rows(key: str, chapters=None):
    """The cached rows of ``chapters`` (default: every chapter of a whole run), or None on a miss.

    Parameters
    ----------
    key : str
        :func:`cache_key`.
    chapters : list of str, optional
        Chapter ids in the order to print them.

    Returns
    -------
    list of dict or None
        The rows of each chapter in turn; None if any chapter (or, for all, the list of chapters)
        is missing or unreadable.
    """
    if chapters is None:
        chapters = _read(key, _ALL)
        if not isinstance(chapters, list):
            return None
    rows = []
    for cid in chapters:
        part = _read(key, cid)
        if not isinstance(part, list):
            return None
        rows += part
    return rows


def _read(key: str, name: str):
    try:
        entry = json.loads(_entry(key, name).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(entry, dict) or entry.get("key") != key or entry.get("name") != name:
        return None
    return entry.get("value")


def store_rows(key: str, rows_by_chapter: dict, whole_run: bool = False) -> None:
    """Store each chapter's rows (written atomically, so a concurrent reader never sees half a file).

    Parameters
    ----------
    key : str
    rows_by_chapter : dict[str, list of dict]
        Chapter id → its JSON-ready rows, complete (its example's claims and every derivation step).
    whole_run : bool, optional
        The chapters are every chapter, in the order of ``claims`` without --chapter: stored too.
    """
    items = dict(rows_by_chapter)
    if whole_run:
        items[_ALL] = list(rows_by_chapter)
    for name, value in items.items():
        write_text(
            _entry(key, name),
            json.dumps({"key": key, "name": name, "value": value}, ensure_ascii=False, allow_nan=False),
        )
