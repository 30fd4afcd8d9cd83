"""The registries of modules (chapters, symbolic derivations, BENCH.md sections) fail loudly: a
registered module that is missing is an error, never a chapter, derivation or section left out
in silence (figures: tests/test_figures.py)."""
from __future__ import annotations

import importlib
from pathlib import Path

import pytest

import symbolic
from replication import bench
from replication.examples import CHAPTERS, DERIVED


def test_every_chapter_entry_is_a_module_with_run():
    for cid, modname in CHAPTERS.items():
        assert callable(importlib.import_module(modname).run), cid
    assert set(DERIVED) <= set(CHAPTERS) and all(set(need) <= set(CHAPTERS) for need in DERIVED.values())


def test_every_symbolic_module_is_registered_and_every_entry_exists():
    on_disk = {p.stem for p in Path(symbolic.__file__).parent.glob("*.py") if not p.stem.startswith("_")}
    assert on_disk == set(symbolic.MODULES)


def test_a_missing_symbolic_module_raises(monkeypatch):
    """A module of MODULES that was renamed or removed is an import error (it used to be skipped as
    "not written yet", so its derivation steps vanished from the report); a name outside MODULES is
    refused before anything runs."""
    monkeypatch.setattr(symbolic, "MODULES", symbolic.MODULES + ("ch9_renamed",))
    with pytest.raises(ModuleNotFoundError, match="ch9_renamed"):
        symbolic.run_modules(["ch9_renamed"])
    monkeypatch.undo()
    with pytest.raises(KeyError, match="no module ch9_renamed in MODULES"):
        symbolic.run_modules(["ch2_darouach", "ch9_renamed"])


def test_every_bench_section_module_has_markdown_and_a_missing_one_raises(monkeypatch):
    for module in bench.SECTION_MODULES:
        assert callable(importlib.import_module(module).markdown), module
    with pytest.raises(ModuleNotFoundError):
        bench._module_section("replication.simulate.no_such_bench")
    with pytest.raises(AttributeError, match="without markdown"):
        bench._module_section("replication.tolerances")


def test_a_figure_reads_its_data_contract_and_refuses_anything_else():
    """``figures.data.figure_data``: the entry of ``ChapterResult.data`` a figure draws from must be its
    contract's dataclass; a missing entry or a plain dict is one TypeError naming the figure."""
    import numpy as np

    from replication import figures
    from replication.examples._common import ChapterResult
    from replication.figures.data import CONTRACTS, ErrorPortrait, figure_data

    assert set(CONTRACTS) <= set(figures.REGISTRY)
    portrait = ErrorPortrait(np.zeros(3), np.zeros((3, 2)), ())
    result = ChapterResult("ch1", "", {}, [], [], data={"fig1_3": portrait, "fig1_4": {"t": np.zeros(3)}})
    assert figure_data(result, "fig1_3") is portrait
    with pytest.raises(TypeError, match="fig1_4: chapter ch1's data\\['fig1_4'\\] must be a SlidingPortrait, got dict"):
        figure_data(result, "fig1_4")
    with pytest.raises(TypeError, match="got NoneType"):
        figure_data(ChapterResult("ch1", "", {}, [], []), "fig1_3")
    with pytest.raises(KeyError):
        figure_data(result, "fig9_9")
