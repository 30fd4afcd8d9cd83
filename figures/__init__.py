"""One script per thesis figure (and per beyond-the-thesis figure), sharing ``style``.

Each module has ``make(result, path)`` that draws from a chapter's
:class:`replication.examples._common.ChapterResult` (no recomputation) and writes a PDF.
"""
from __future__ import annotations

import importlib

#: figure name -> (chapter, module)
REGISTRY = {
    "fig3_1": ("ch3", "figures.fig3_1"),
    "fig3_plant": ("ch3", "figures.fig3_plant"),
    "fig6_1": ("ch6", "figures.fig6_1"),
    "fig6_plant": ("ch6", "figures.fig6_plant"),
}


def make(name: str, result, out_dir) -> str:
    mod = importlib.import_module(REGISTRY[name][1])
    path = f"{out_dir}/{name}.pdf"
    mod.make(result, path)
    return path
