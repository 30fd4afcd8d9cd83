"""The cache of ``claims`` (replication/claims_cache.py): it serves the same bytes as a recomputation,
it is written by ``claims`` and by ``replicate``, and a change of the package source, of a claims
file or of the environment gives another key, so that a stale entry is never read.

Every test points the cache at its own empty directory (conftest.py points the whole session at a
temporary one, so that no test reads or writes the user's cache)."""
import json
import shutil

import pytest

from replication import claims_cache, pipeline

from test_cli import CLAIM_KEYS, run


@pytest.fixture
def cache(tmp_path, monkeypatch):
    d = tmp_path / "cache"
    monkeypatch.setenv("NIKRAZ_REPLICATION_CACHE", str(d))
    return d


class Recomputed(Exception):
    """Raised by a stand-in for the chapter runs: the command did not serve the cache."""


def refuse_to_compute(*args, **kwargs):
    raise Recomputed("claims recomputed")


def test_claims_is_served_from_the_cache_with_the_bytes_of_a_recomputation(cache, monkeypatch):
    """``claims --chapter ch2_comparison`` (a short chapter) computes and stores; the second call reads
    (no chapter run: the runs are replaced by one that raises), the table from the cache equals the
    table of ``--no-cache``, and the key is in the progress lines."""
    key = claims_cache.cache_key()
    first = run("claims", "--chapter", "ch2_comparison", "--format", "json")
    assert first.returncode == 0, first.stderr
    assert "ch2_comparison: run" in first.stderr and "miss" in first.stderr and key[:16] in first.stderr
    assert (cache / f"claims-{key}" / "ch2_comparison.json").is_file()
    fresh_table = run("claims", "--chapter", "ch2_comparison", "--no-cache")
    assert fresh_table.returncode == 0 and "ch2_comparison: run" in fresh_table.stderr
    monkeypatch.setattr(pipeline, "run_chapters", refuse_to_compute)
    again = run("claims", "--chapter", "ch2_comparison", "--format", "json")
    assert again.returncode == 0, again.stderr
    assert again.stdout == first.stdout and "read from" in again.stderr and key[:16] in again.stderr
    table = run("claims", "--chapter", "ch2_comparison")
    assert table.returncode == 0 and table.stdout == fresh_table.stdout
    rows = json.loads(again.stdout)
    assert rows and all(set(r) == CLAIM_KEYS for r in rows) and all(r["id"].startswith("ch2_comparison.") for r in rows)
    assert all(r["id"] in table.stdout for r in rows)
    # --no-cache never reads it
    assert run("claims", "--chapter", "ch2_comparison", "--no-cache").returncode == 3


def copy_of_the_packages(tmp_path):
    roots = []
    for root in claims_cache._package_roots():
        dst = tmp_path / "src" / root.name
        shutil.copytree(root, dst, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        roots.append(dst)
    return roots


@pytest.mark.parametrize("edit", ["replication/claims/ch4.toml", "replication/linalg.py", "symbolic/ch3_theorem2.py"])
def test_a_change_of_source_or_claims_file_changes_the_key_and_is_a_miss(cache, tmp_path, monkeypatch, edit):
    """The key hashes exactly the package files: an identical copy has the installed key; one
    byte more in a claims file or a module gives another key, and ``claims`` does not serve the
    entry stored under the old one."""
    roots = copy_of_the_packages(tmp_path)
    key = claims_cache.cache_key()
    assert claims_cache.cache_key(roots) == key
    claims_cache.store_rows(key, {"ch2_comparison": [{"id": "ch2_comparison.x"}]})
    assert claims_cache.load_rows(key, ["ch2_comparison"]) == [{"id": "ch2_comparison.x"}]
    f = tmp_path / "src" / edit
    f.write_bytes(f.read_bytes() + b"\n")
    assert claims_cache.cache_key(roots) != key
    monkeypatch.setattr(claims_cache, "_package_roots", lambda: roots)
    monkeypatch.setattr(pipeline, "run_chapters", refuse_to_compute)
    p = run("claims", "--chapter", "ch2_comparison")
    assert p.returncode == 3 and "miss for ch2_comparison" in p.stderr and "claims recomputed" in p.stderr


def test_another_environment_changes_the_key(monkeypatch):
    key = claims_cache.cache_key()
    text = claims_cache._environment_text()
    assert "numpy==" in text and "scipy==" in text  # the installed versions are hashed
    monkeypatch.setattr(claims_cache, "_environment_text", lambda: text.replace("numpy==", "numpy==0"))
    assert claims_cache.cache_key() != key


def test_an_unreadable_or_foreign_entry_is_a_miss(cache):
    key = claims_cache.cache_key()
    claims_cache.store_rows(key, {"ch1": [{"id": "ch1.a"}], "ch2": [{"id": "ch2.b"}]}, whole_run=True)
    assert claims_cache.load_rows(key) == [{"id": "ch1.a"}, {"id": "ch2.b"}]
    entry = cache / f"claims-{key}" / "ch2.json"
    entry.write_text(entry.read_text()[:-3])  # cut short
    assert claims_cache.load_rows(key) is None and claims_cache.load_rows(key, ["ch1"]) == [{"id": "ch1.a"}]
    other = "0" * 64  # an entry copied under another key's directory is not read
    (cache / f"claims-{other}").mkdir()
    shutil.copy(cache / f"claims-{key}" / "ch1.json", cache / f"claims-{other}" / "ch1.json")
    assert claims_cache.load_rows(other, ["ch1"]) is None


def test_replicate_stores_the_rows_claims_prints(cache, tmp_path, monkeypatch, ch3_chapter, symbolic_steps):
    """``replicate --stage report`` (its chapter runs replaced by the shared Chapter 3 run and every
    derivation step) stores each chapter's rows; ``claims --chapter ch3`` then prints exactly
    ``claims_rows`` of that run, without computing."""
    steps = [s.as_dict() for s in symbolic_steps]
    monkeypatch.setattr(pipeline, "run_chapters",
                        lambda only, progress, jobs, symbolic, draw=None: pipeline.Run([ch3_chapter], steps, []))
    p = run("replicate", "--only", "ch3", "--stage", "report", "--out", str(tmp_path / "out"))
    assert p.returncode == 0, p.stderr
    assert "stored" in p.stderr and (tmp_path / "out" / "REPORT.md").is_file()
    monkeypatch.setattr(pipeline, "run_chapters", refuse_to_compute)
    q = run("claims", "--chapter", "ch3", "--format", "json")
    assert q.returncode == 0, q.stderr
    assert json.loads(q.stdout) == pipeline.claims_rows([ch3_chapter], steps, ["ch3"])
    assert any(r["id"].startswith("ch3.proof.") for r in json.loads(q.stdout))
