"""Shared figure style: headless (Agg), mathtext (no LaTeX), deterministic PDFs."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

RC = {
    "font.family": "DejaVu Sans",
    "font.size": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "lines.linewidth": 1.3,
    "figure.dpi": 100,
    "savefig.bbox": "standard",
    "pdf.fonttype": 42,
    "axes.prop_cycle": matplotlib.cycler(color=["#1f4e9c", "#c0392b", "#2e8b57", "#7d3c98"]),
}
#: no creation date, no producer version: two runs give byte-identical files
PDF_METADATA = {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None}


def figure(*args, **kw):
    plt.rcParams.update(RC)
    return plt.subplots(*args, **kw)


def save(fig, path: str) -> None:
    fig.savefig(path, format="pdf", metadata=PDF_METADATA)
    plt.close(fig)
