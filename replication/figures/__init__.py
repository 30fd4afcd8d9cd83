"""One script per thesis figure (and per beyond-the-thesis figure), sharing ``style``.

Each module has ``make(result, out_root, name)`` that draws from a chapter's
:class:`replication.examples._common.ChapterResult` (no recomputation) and writes a PDF and an SVG (``style.save``).
"""

from __future__ import annotations

import importlib

__all__ = ["REGISTRY", "SCHEMATICS", "make"]


#: figure name -> (chapter, module)
REGISTRY = {
    "fig1_3": ("ch1", "replication.figures.fig1_3"),
    "fig1_4": ("ch1", "replication.figures.fig1_4"),
    "fig2_6": ("ch2_comparison", "replication.figures.fig2_6"),
    "fig2_7": ("ch2_comparison", "replication.figures.fig2_7"),
    "fig2_8": ("ch2_comparison", "replication.figures.fig2_8"),
    "fig2_10": ("ch2_comparison", "replication.figures.fig2_10"),
    "fig2_11": ("ch2_comparison", "replication.figures.fig2_11"),
    "fig2_12": ("ch2_comparison", "replication.figures.fig2_12"),
    "figC_2": ("appc", "replication.figures.figC_2"),
    "figC_4": ("appc", "replication.figures.figC_4"),
    "fig3_1": ("ch3", "replication.figures.fig3_1"),
    "fig3_plant": ("ch3", "replication.figures.fig3_plant"),
    "fig6_1": ("ch6", "replication.figures.fig6_1"),
    "fig5_robot_errors": ("ch5", "replication.figures.fig5_robot_errors"),
    "fig5_gamma_margin": ("ch5", "replication.figures.fig5_gamma_margin"),
    "fig5_thm2_counterexample": ("ch5", "replication.figures.fig5_thm2_counterexample"),
    "fig5_published_robot": ("ch5", "replication.figures.fig5_published_robot"),
    "fig5_theorem1": ("ch5", "replication.figures.fig5_theorem1"),
    "fig4_2": ("ch4", "replication.figures.fig4_2"),
    "fig4_3": ("ch4", "replication.figures.fig4_3"),
    "fig4_4": ("ch4", "replication.figures.fig4_4"),
    "fig4_5": ("ch4", "replication.figures.fig4_5"),
    "fig4_6": ("ch4", "replication.figures.fig4_6"),
    "fig4_7": ("ch4", "replication.figures.fig4_7"),
    "fig4_8": ("ch4", "replication.figures.fig4_8"),
    "fig6_plant": ("ch6", "replication.figures.fig6_plant"),
    "fig_beyond_sampled": ("beyond", "replication.figures.fig_beyond_sampled"),
    "fig_beyond_band": ("beyond", "replication.figures.fig_beyond_band"),
    "fig_beyond_perf_neutral": ("beyond", "replication.figures.fig_beyond_perf_neutral"),
    "fig_beyond_perf_unknown_input": ("beyond", "replication.figures.fig_beyond_perf_unknown_input"),
    "fig_beyond_perf_lipschitz": ("beyond", "replication.figures.fig_beyond_perf_lipschitz"),
    "fig_beyond_perf_descriptor": ("beyond", "replication.figures.fig_beyond_perf_descriptor"),
}


#: the schematic (block-diagram) figures: drawn from their description, no computation
SCHEMATICS = (
    "fig1_1",
    "fig1_2",
    "fig1_5",
    "fig1_6",
    "fig2_1",
    "fig2_2",
    "fig2_3",
    "fig2_4",
    "fig2_5",
    "fig2_9",
    "fig4_1",
    "figC_1",
    "figC_3",
)
for _name in SCHEMATICS:
    REGISTRY[_name] = ("schematic", f"replication.figures.{_name}")


def make(name: str, result, out_root) -> None:
    """Draw figure ``name`` from ``result`` into ``<out_root>/figures/{pdf,svg}/``."""
    mod = importlib.import_module(REGISTRY[name][1])
    mod.make(result, out_root, name)
