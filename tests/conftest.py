import os

# small dense matrices (3x3 expm, 10x20 SVDs) are far faster single-threaded on this 2-core machine,
# and single-threaded BLAS makes results independent of the thread count
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
# the claims cache (replication/claims_cache.py) of this test session: its own empty directory, so that
# no test reads an entry of the user's cache or of another session (worker processes inherit it)
import atexit  # noqa: E402
import shutil  # noqa: E402
import sys
import tempfile
from pathlib import Path

os.environ["NIKRAZ_REPLICATION_CACHE"] = tempfile.mkdtemp(prefix="claims-cache-")
atexit.register(shutil.rmtree, os.environ["NIKRAZ_REPLICATION_CACHE"], ignore_errors=True)

from hypothesis import HealthCheck, settings

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

# default: derandomized, so that CI sees the same examples every run; `make campaign` explores afresh
settings.register_profile("default", max_examples=40, deadline=None, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("campaign", max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


# ------------------------------------------------------------ shared runs (computed once a session)
import pytest  # noqa: E402

#: session fixtures that share one worker under xdist (fixture name -> group): the symbolic steps and
#: the chapter runs that tests/test_counterexamples.py needs all together (Chapters 3-6, Appendices B
#: and C), each computed once for that module and for the chapter's own test module
SESSION_GROUPS = {name: "proofs" for name in ("symbolic_steps", "ch3_chapter", "ch4_chapter", "ch5_chapter",
                                              "ch6_chapter", "appb_chapter", "appc_chapter")}


def _chapter(cid: str):
    """One chapter as ``run_chapters`` gives it: a ``pipeline.ChapterRun`` (result, verdicts)."""
    import importlib

    from replication import claims
    from replication.examples import CHAPTERS
    from replication.pipeline import ChapterRun

    res = importlib.import_module(CHAPTERS[cid]).run()
    return ChapterRun(res, claims.evaluate(cid, res.recomputed))


@pytest.fixture(scope="session")
def symbolic_steps():
    """Every step of the symbolic package (``symbolic.run_all()``)."""
    from symbolic import run_all

    return run_all()


def _session_chapter(cid: str):
    """The session fixture ``<cid>_chapter``: :func:`_chapter` of ``cid``, computed once."""
    @pytest.fixture(scope="session", name=f"{cid}_chapter")
    def chapter():
        """The chapter's run and verdicts (a ``pipeline.ChapterRun``), once per session."""
        return _chapter(cid)

    return chapter


ch3_chapter, ch4_chapter, ch5_chapter, ch6_chapter, appb_chapter, appc_chapter = (
    _session_chapter(cid) for cid in ("ch3", "ch4", "ch5", "ch6", "appb", "appc"))


def pytest_collection_modifyitems(config, items):
    """Under ``pytest -n N --dist loadgroup`` (``make test``), the tests that share an expensive
    module- or session-scoped fixture of this suite (a chapter run, the symbolic steps) go to one
    worker, so that each such fixture is computed once; every other test is distributed freely.
    The group is the fixture's module for module scope and SESSION_GROUPS' entry (else the
    fixture's name) for session scope."""
    tests_dir = str(Path(__file__).resolve().parent)
    for item in items:
        info = getattr(item, "_fixtureinfo", None)
        if info is None:
            continue
        groups = set()
        for name in item.fixturenames:
            defs = info.name2fixturedefs.get(name)
            if not defs:
                continue
            fd = defs[-1]
            if fd.scope not in ("module", "package", "session") or not _defined_here(fd.func, tests_dir):
                continue
            groups.add(item.module.__name__ if fd.scope == "module" else SESSION_GROUPS.get(name, name))
        for g in sorted(groups):
            item.add_marker(pytest.mark.xdist_group(g))


def _defined_here(func, tests_dir: str) -> bool:
    code = getattr(func, "__code__", None)
    return code is not None and str(Path(code.co_filename).resolve()).startswith(tests_dir)
