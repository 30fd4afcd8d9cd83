"""The figure index: every one of the thesis' 32 figures, what became of it here, and the
beyond-the-thesis figures — for REPORT.md's index and the review PDF.

Status of a thesis figure:

* ``regenerated from computation`` — drawn from a run of the suite on the thesis' own data
  (possibly with declared assumptions for what the thesis leaves out, e.g. controller gains);
* ``regenerated on declared substitute data`` — the thesis gives no data for it (Figs 1.3,
  1.4) or its source's data could not be found (Figs 2.6–2.8, 2.10–2.12);
* ``redrawn schematic`` — a block diagram redrawn from what the caption and text describe;
* ``not regenerable`` — with the reason (none at present: every figure is covered).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

from . import REGISTRY, SCHEMATICS
from .catalogue import THESIS_FIGURES, figure_name

__all__ = ["IndexEntry", "SUBSTITUTE", "entries", "extra_figures", "status_of"]

#: thesis figures regenerated on data the thesis does not give (declared assumptions)
SUBSTITUTE = ("fig1_3", "fig1_4", "fig2_6", "fig2_7", "fig2_8", "fig2_10", "fig2_11", "fig2_12")


@dataclass(frozen=True)
class IndexEntry:
    """One row of the figure index."""

    number: str  # thesis number, or "" for a figure beyond the thesis
    name: str
    thesis_caption: str
    status: str
    script: str  # repository path of the module that draws it, or ""
    note: str  # what ours shows / why not regenerable
    claims: tuple
    assumptions: tuple


def status_of(name: str, produced: set) -> str:
    """The status of figure ``name`` given the names produced in this run."""
    if name not in produced:
        return "not regenerable"
    if name in SCHEMATICS:
        return "redrawn schematic"
    if name in SUBSTITUTE:
        return "regenerated on declared substitute data"
    return "regenerated from computation"


def _script(name: str) -> str:
    mod = REGISTRY.get(name, (None, None))[1]
    return mod.replace(".", "/") + ".py" if mod else ""


def entries(results) -> list[IndexEntry]:
    """The 32 thesis figures in thesis order.

    Parameters
    ----------
    results : list of ChapterResult
        The chapters run (their FigureSpecs say which claims each data figure supports).

    Returns
    -------
    list of IndexEntry
    """
    specs = {f.name: f for r in results for f in r.figures}
    produced = set(specs) | set(SCHEMATICS)
    out = []
    for number, caption, _page in THESIS_FIGURES:
        name = figure_name(number)
        f = specs.get(name)
        if name in SCHEMATICS:
            mod = importlib.import_module(f"replication.figures.{name}")
            note, claims, assumptions = mod.NOTE, (), ()
        elif f is not None:
            note, claims, assumptions = f.caption, tuple(f.claims), tuple(f.assumptions)
        else:
            note, claims, assumptions = "no chapter in this run produces it", (), ()
        out.append(
            IndexEntry(number, name, caption, status_of(name, produced), _script(name), note, claims, assumptions)
        )
    return out


def extra_figures(results) -> list[IndexEntry]:
    """The figures beyond the thesis (full-plant simulations, LMI margins, …), in chapter order.

    Parameters
    ----------
    results : list of ChapterResult

    Returns
    -------
    list of IndexEntry
    """
    thesis = {figure_name(n) for n, _, _ in THESIS_FIGURES}
    return [
        IndexEntry(
            "", f.name, "", "beyond the thesis", _script(f.name), f.caption, tuple(f.claims), tuple(f.assumptions)
        )
        for r in results
        for f in r.figures
        if f.name not in thesis
    ]
